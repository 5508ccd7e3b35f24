"""Contact-geometry figures engineers look at: contact positions on wheel and rail, rolling-
radius difference and contact angle against the lateral shift, equivalent conicity against
amplitude. Owns drawing only; the numbers come from :mod:`railwind.contact.geometry`."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def geometry_figure(g: dict, amplitudes, conicity, path: Path, title: str = "") -> None:
    """Four panels from :func:`railwind.contact.geometry` output and the conicity (mm, –)."""
    y = g["y"] * 1e3
    fig, ax = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    for side, style in (("left", "-"), ("right", "--")):
        ax[0, 0].plot(y, g[f"{side}_s_wheel"] * 1e3, style, label=f"{side} wheel")
        ax[0, 0].plot(y, g[f"{side}_s_rail"] * 1e3, style, label=f"{side} rail")
        ax[1, 0].plot(y, np.degrees(g[f"{side}_angle"]), style, label=side)
    ax[0, 0].set(xlabel="lateral shift y, mm", ylabel="contact position (profile), mm")
    ax[0, 0].set_title("contact points (field side > 0)")
    ax[0, 1].plot(y, g["delta_r"] * 1e3)
    ax[0, 1].set(xlabel="lateral shift y, mm", ylabel="Δr = r_left − r_right, mm")
    ax[1, 0].set(xlabel="lateral shift y, mm", ylabel="contact angle, deg")
    ax[1, 1].plot(np.asarray(amplitudes) * 1e3, conicity, "o-")
    ax[1, 1].set(xlabel="amplitude, mm", ylabel="equivalent conicity tan γe")
    for a in ax.flat:
        a.grid(alpha=0.3)
    ax[0, 0].legend(fontsize=8)
    ax[1, 0].legend(fontsize=8)
    fig.suptitle(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)
