"""The ``railwind contact`` analysis: a named or read wheel/rail pair, its rigid geometry
over a sweep of lateral shifts, the equivalent conicity, and the files written for it
(``geometry.csv``, ``summary.json``, ``geometry.png``). The CLI only parses options."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from railwind.contact.conicity import equivalent_conicity
from railwind.contact.geometry import geometry
from railwind.contact.profiles import Profile
from railwind.errors import ConfigError

WHEELS = {"s1002": Profile.s1002, "lma": Profile.lma}
RAILS = {"uic60": Profile.uic60, "60n": Profile.rail_60n}


def load(name: str, table: dict, kind: str) -> Profile:
    """A built-in profile by name, or a profile file (SIMPACK, or two columns of ``kind``)."""
    if name.lower() in table:
        return table[name.lower()]()
    path = Path(name)
    if not path.exists():
        raise ConfigError(f"--{kind} {name!r}: neither a built-in ({', '.join(table)}) nor a file")
    suffix = path.suffix.lower()
    return Profile.from_file(path, kind=None if suffix in (".prw", ".prr") else kind)


def run(
    wheel: str,
    rail: str,
    out: Path,
    *,
    y_max: float = 0.012,
    step: float = 1e-4,
    rolled: bool = True,
    **params,
) -> dict:
    """Computes and writes the contact geometry of ``wheel`` on ``rail``; returns the summary."""
    w, r = load(wheel, WHEELS, "wheel"), load(rail, RAILS, "rail")
    y = np.round(np.arange(-y_max, y_max + 0.5 * step, step), 9)
    g = geometry(w, r, y, roll=None if rolled else 0.0, **params)
    amplitudes = np.array([1, 2, 3, 4, 5, 6, 8]) * 1e-3
    amplitudes = amplitudes[amplitudes < 0.9 * y_max]
    conicity = equivalent_conicity(y, g["delta_r"], amplitudes)
    keys = [k for k in g if k != "y"]
    np.savetxt(
        out / "geometry.csv",
        np.column_stack([g["y"], *(g[k] for k in keys)]),
        delimiter=",",
        header=",".join(["y_m", *keys]),
        comments="",
    )
    flange = np.abs(g["y"][(g["left_angle"] > 1.0) & (g["y"] > 0)])
    summary = {
        "wheel": w.name,
        "rail": r.name,
        "parameters": params,
        "rolled": rolled,
        "equivalent_conicity": dict(
            zip([f"{a * 1e3:g} mm" for a in amplitudes], map(float, conicity), strict=True)
        ),
        "flange_contact_from_y_m": float(flange.min()) if flange.size else None,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    from railwind.contact.plots import geometry_figure

    geometry_figure(g, amplitudes, conicity, out / "geometry.png", f"{w.name} on {r.name}")
    return summary
