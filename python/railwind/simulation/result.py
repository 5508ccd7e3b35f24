"""The result of one run (:class:`Result`): its channels, units, summary and the leading car's
applied wind loads, and the files it writes (``summary.json``, ``timeseries.h5``,
``scenario.toml``, figures) through :mod:`railwind.output`."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind.output import staged_folder, write_all
from railwind.scenario import Scenario

#: Units of the applied car-body loads, in the order of the core's car-load arrays.
LOAD_UNITS = {"side": "N", "lift": "N", "roll": "N m", "pitch": "N m", "yaw": "N m"}


@dataclass
class Result:
    """Channels (name → array, with ``time``), their units, the summary and the run facts."""

    scenario: Scenario
    channels: dict[str, NDArray[np.float64]]
    units: dict[str, str]
    summary: dict[str, Any]
    window: tuple[float, float]
    info: dict[str, Any] = field(default_factory=dict)
    #: The wind loads applied to the leading car body (track axes, about its CG, before the
    #: fade-in): ``time`` (s, every ``wind.dt_w``), ``side``, ``lift`` (N), ``roll`` (N·m), and
    #: ``pitch``, ``yaw`` (N·m) with point loads; empty without wind.
    loads: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    @property
    def status(self) -> str:
        return self.summary["status"]

    def save(
        self, out: str | Path, *, figures: bool | None = None, overwrite: bool = False
    ) -> Path:
        """Writes ``summary.json``, ``timeseries.h5`` (every channel with its unit),
        ``scenario.toml`` and, unless disabled, the figures, as the folder ``out``.

        The files are written to a temporary folder beside ``out`` and moved into place
        (:mod:`railwind.output`). A folder ``out`` that holds files is refused unless
        ``overwrite``, and then replaced whole, so that nothing of an earlier run is left beside
        the new one. Raises :class:`~railwind.errors.OutputError` if the folder is refused or a
        write or the move fails; ``out`` is then left as it was, and the message names the
        temporary folder in which the new result is kept."""
        with staged_folder(out, overwrite=overwrite) as folder:
            self.write_files(folder, figures=figures)
        return Path(out)

    def write_files(self, folder: Path, *, figures: bool | None = None) -> None:
        """Writes the files of :meth:`save` into the existing ``folder``, in place; each one is
        attempted even if another failed, then :class:`~railwind.errors.OutputError` names the
        failed ones."""
        import h5py

        def write_h5() -> None:
            with h5py.File(folder / "timeseries.h5", "w") as h5:
                h5.attrs["status"] = self.status
                h5.attrs["window_start"], h5.attrs["window_end"] = self.window
                _write_series(h5, self.channels, self.units)
                if self.loads:
                    _write_series(h5.create_group("car_loads"), self.loads, LOAD_UNITS)

        summary = json.dumps(self.summary, indent=2, sort_keys=True)
        scenario = self.scenario.to_toml()
        steps: list[tuple[str, Callable[[], object]]] = [
            ("summary.json", lambda: (folder / "summary.json").write_text(summary)),
            ("scenario.toml", lambda: (folder / "scenario.toml").write_text(scenario)),
            ("timeseries.h5", write_h5),
        ]
        if self.scenario.output.figures if figures is None else figures:
            from railwind.plotting import run_figures

            steps.append(("figures", lambda: run_figures(self, folder)))
        write_all(steps)


def leading_car_loads(
    arrays: Sequence[ArrayLike] | None, dt_w: float
) -> dict[str, NDArray[np.float64]]:
    """The applied loads of the leading car by name, with their time axis (s), from the core's
    car-load arrays (one row per car, or one array for a single car)."""
    if arrays is None:
        return {}
    rows = [np.asarray(a)[0] if np.ndim(a) == 2 else np.asarray(a) for a in arrays]
    out = {"time": np.arange(rows[0].size) * dt_w}
    return out | dict(zip(LOAD_UNITS, rows, strict=False))


def _write_series(
    group: Any, series: dict[str, NDArray[np.float64]], units: dict[str, str]
) -> None:
    """Time series into an HDF5 group (or file): ``time`` (s) as the dimension scale, every
    other array with its unit attached to it."""
    t = group.create_dataset("time", data=series["time"])
    t.attrs["units"] = "s"
    t.make_scale("time")
    for name, values in series.items():
        if name != "time":
            d = group.create_dataset(name, data=values)
            d.attrs["units"] = units.get(name, "")
            d.dims[0].attach_scale(t)
