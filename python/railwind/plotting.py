"""Figures of railwind, drawn with matplotlib's Agg backend into PNG files. Reads results,
computes nothing physical."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from railwind.wind.report import WindReport, coherence_curves


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def scf_figure(report: WindReport, path: Path) -> Path:
    """The SCFs against frequency, like the paper's Fig. 6."""
    c = report.columns
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.semilogx(c["n"], c["J_u2"], "C0-", label=r"$J_u^2$ exact")
    ax.semilogx(c["n"], c["J_w2"], "C1-", label=r"$J_w^2$ exact")
    ax.semilogx(c["n"], c["J_u2_polynomial"], "C0--", label=r"$J_u^2$ polynomial")
    ax.semilogx(c["n"], c["J_w2_polynomial"], "C1--", label=r"$J_w^2$ polynomial")
    ax.semilogx(c["n"], c["J_u2_ground"], "k:", label="fixed-point Davenport")
    case = report.case
    ax.set(
        xlabel="frequency n (Hz)",
        ylabel="SCF",
        ylim=(0, 1.05),
        title=f"SCFs, U = {case.U:g} m/s, V = {case.V:g} m/s, L = {case.L:g} m",
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return _save(fig, path)


def spectra_figure(report: WindReport, path: Path) -> Path:
    """Ground spectra against the spectra relative to the running vehicle, and the force spectra."""
    c = report.columns
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    for comp, colour in (("u", "C0"), ("w", "C1")):
        ax1.loglog(c["n"], c["n"] * c[f"S_{comp}"], colour + ":", label=f"$S_{comp}$ ground")
        ax1.loglog(c["n"], c["n"] * c[f"S_{comp}M"], colour + "-", label=f"$S_{{{comp}M}}$ running")
    ax1.set(xlabel="n (Hz)", ylabel=r"$n S(n)$ (m$^2$/s$^2$)", title="wind spectra")
    for name, colour in (("side", "C0"), ("lift", "C1")):
        ax2.loglog(c["n"], c[f"S_{name}_no_scf"], colour + ":", label=f"{name}, no SCF")
        ax2.loglog(c["n"], c[f"S_{name}_scf"], colour + "-", label=f"{name}, with SCF")
    ax2.set(xlabel="n (Hz)", ylabel=r"$S_F$ (N$^2$/Hz)", title="buffeting forces on the car")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    return _save(fig, path)


def coherence_figure(report: WindReport, path: Path) -> Path:
    """Coherence relative to the running vehicle in its forms, at Δ = L/3."""
    x = np.linspace(0.0, 10.0, 201)
    curves = coherence_curves(report.case, x)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for comp, colour in (("u", "C0"), ("w", "C1")):
        ax.plot(x, curves[f"{comp}_exact"], colour + "-", label=f"Coh$_{{{comp}M}}$ exact")
        ax.plot(x, curves[f"{comp}_polynomial"], colour + "--", label="8th-order polynomial")
        ax.plot(x, curves[f"{comp}_exponential"], colour + ":", label=r"exp($-\alpha_0 x$)")
    ax.plot(x, curves["ground"], "k-", lw=0.8, label="ground Davenport")
    ax.set(
        xlabel=r"$x = n\Delta/U$",
        ylabel="coherence",
        ylim=(0, 1.02),
        title=f"running-vehicle coherence, Δ = L/3 = {report.case.L / 3:.2f} m",
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def run_figures(result, out: Path) -> list[Path]:
    """Time histories of one run like the paper's Fig. 9 (car-body accelerations, wheel–rail
    forces, mid-span accelerations), with the window on the bridge shaded."""
    ch, (t0, t1) = result.channels, result.window
    t = ch["time"]
    panels = [
        ("carbody_lateral_acc", "car-body lateral acc., m/s²"),
        ("carbody_vertical_acc", "car-body vertical acc., m/s²"),
        ("Q_w0_left", "Q, leading left wheel, N"),
        ("P_w0_left", "P, leading left wheel, N"),
        ("midspan_lateral_acc", "mid-span lateral acc., m/s²"),
        ("midspan_vertical_acc", "mid-span vertical acc., m/s²"),
    ]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 11), sharex=True)
    for ax, (name, label) in zip(axes, panels, strict=True):
        ax.plot(t, ch[name], lw=0.7)
        ax.axvspan(t0, t1, color="0.9", zorder=0)
        ax.set_ylabel(label, fontsize=8)
    axes[-1].set_xlabel("time, s")
    axes[0].set_title(f"status: {result.status}; shaded: car on the bridge")
    return [_save(fig, Path(out) / "timeseries.png")]
