"""The ``railwind contact`` analysis: a named or read wheel/rail pair, its rigid geometry
over a sweep of lateral shifts, the equivalent conicity, and the files written for it
(``geometry.csv``, ``summary.json``, ``geometry.png``). The CLI only parses options."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railwind.contact.conicity import equivalent_conicity
from railwind.contact.geometry import geometry
from railwind.contact.profiles import Profile
from railwind.errors import ConfigError
from railwind.output import staged_folder, write_all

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


@dataclass
class ContactReport:
    """The geometry sweep of one pair (:func:`railwind.contact.geometry`), the conicity at
    ``amplitudes`` (m) and the summary written as ``summary.json``."""

    geometry: dict
    amplitudes: np.ndarray
    conicity: np.ndarray
    summary: dict
    title: str


def analyse(
    wheel: str,
    rail: str,
    *,
    y_max: float = 0.012,
    step: float = 1e-4,
    rolled: bool = True,
    **params,
) -> ContactReport:
    """The contact geometry of ``wheel`` on ``rail`` over lateral shifts within ±``y_max``."""
    w, r = load(wheel, WHEELS, "wheel"), load(rail, RAILS, "rail")
    y = np.round(np.arange(-y_max, y_max + 0.5 * step, step), 9)
    g = geometry(w, r, y, roll=None if rolled else 0.0, **params)
    amplitudes = np.array([1, 2, 3, 4, 5, 6, 8]) * 1e-3
    amplitudes = amplitudes[amplitudes < 0.9 * y_max]
    conicity = equivalent_conicity(y, g["delta_r"], amplitudes)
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
    return ContactReport(g, amplitudes, conicity, summary, f"{w.name} on {r.name}")


def write_files(report: ContactReport, folder: Path) -> None:
    """Writes ``geometry.csv``, ``summary.json`` and ``geometry.png`` into ``folder``, in
    place; each is attempted even if another failed (:func:`railwind.output.write_all`)."""
    from railwind.contact.plots import geometry_figure

    g = report.geometry
    keys = [k for k in g if k != "y"]

    def write_csv() -> None:
        np.savetxt(
            folder / "geometry.csv",
            np.column_stack([g["y"], *(g[k] for k in keys)]),
            delimiter=",",
            header=",".join(["y_m", *keys]),
            comments="",
        )

    summary = json.dumps(report.summary, indent=2)
    write_all(
        [
            ("geometry.csv", write_csv),
            ("summary.json", lambda: (folder / "summary.json").write_text(summary)),
            (
                "geometry.png",
                lambda: geometry_figure(
                    g, report.amplitudes, report.conicity, folder / "geometry.png", report.title
                ),
            ),
        ]
    )


def run(wheel: str, rail: str, out: Path, *, overwrite: bool = False, **options) -> dict:
    """Computes the contact geometry of ``wheel`` on ``rail`` (:func:`analyse`, with its
    ``options``) and writes it as the folder ``out`` in one move
    (:func:`railwind.output.staged_folder`: a folder holding files is refused unless
    ``overwrite``, then replaced whole); returns the summary."""
    report = analyse(wheel, rail, **options)
    with staged_folder(out, overwrite=overwrite) as folder:
        write_files(report, folder)
    return report.summary
