"""One run of the wind–vehicle–bridge system from a :class:`~railwind.scenario.Scenario`: the
car (or the train of ``vehicle.cars`` cars) starts on the approach track, crosses the bridge and
leaves it; the result holds every channel, the summary indices over the window in which each
car is on the bridge, and writes ``summary.json``, ``timeseries.h5``, ``scenario.toml`` and
figures.

Builds the parts in Python (vehicle parameters, bridge, profiles, irregularities, wind loads of
:mod:`railwind.wind`), runs the coupled system of railcore (``railcore::system``) in one native
call, and computes the indices with :mod:`railwind.indices`.

Trains. Car 0 leads, its centre starts ``track.approach_before + L/2`` before the bridge; car
``k`` follows ``k·vehicle.car_spacing`` behind, and the run lasts until the last car has left
the bridge by ``track.approach_after``. The channels of car 0 keep their names, those of car
``k ≥ 1`` carry the prefix ``car{k}_`` (``car1_carbody_lateral_acc``). Each car's indices are
taken over its own window on the bridge. Summary layout:

* ``vehicle.*``: the leading car (car 0), the same keys as for a single car;
* ``train`` (only with two cars or more): ``cars``, ``car_spacing`` (m), ``car1`` …
  ``car{n−1}`` with the keys of ``vehicle`` for each following car, ``max`` with the train-wide
  maximum of every ``*_max`` index of the cars (``max.derailment_coefficient_max`` …) and
  ``worst_car`` with the car (0-based) at which each of these maxima occurs.
* ``timing``: ``wall_s`` of the native call and its ``real_time_factor``; the split into
  ``wind_s`` (load synthesis, SCF integrals), ``build_s`` (bridge modes, contact tables),
  ``static_s``, ``integration_s`` and ``summary_s`` (indices), all s; step and Newton counts.
* ``window``: the window (s) over which the leading car's indices were taken, beside its
  window on the bridge, and its ``basis`` (on the bridge, cut where the run stopped, or the
  whole record of a run that stopped before the bridge).
* ``unavailable``: for each index that is null (it could not be computed over the window, e.g.
  a Sperling index over less than 2 s), its dotted name and the reason.

>>> import railwind
>>> s = railwind.Scenario.default().with_values({"bridge.spans": 1, "run.speed": 80.0})
>>> result = railwind.simulate(s)                                     # doctest: +SKIP
>>> result.summary["vehicle"]["carbody_lateral_acc_rms"]             # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railwind import _railcore, budget, indices
from railwind._checks import native
from railwind.bridge import Bridge
from railwind.contact import Profile
from railwind.errors import ConfigError, RailwindWarning
from railwind.output import staged_folder, write_all
from railwind.scenario import Scenario
from railwind.track import irregularities, read_csv
from railwind.vehicle import VehicleParams
from railwind.wind.car_loads import car_wind_loads
from railwind.wind.deck_loads import deck_loads, deck_wind_loads
from railwind.wind.line_field import field_car_loads, sample_line_field
from railwind.wind.synthesis import SynthesisGrid
from railwind.wind.train_loads import train_wind_loads

PROFILE_PAIRS = {"s1002_uic60": ("s1002", "uic60"), "lma_60n": ("lma", "rail_60n")}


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
        steps = [
            ("summary.json", lambda: (folder / "summary.json").write_text(summary)),
            ("scenario.toml", lambda: (folder / "scenario.toml").write_text(scenario)),
            ("timeseries.h5", write_h5),
        ]
        if self.scenario.output.figures if figures is None else figures:
            from railwind.plotting import run_figures

            steps.append(("figures", lambda: run_figures(self, folder)))
        write_all(steps)


def simulate(scenario: Scenario, *, seed: int | None = None, progress=None) -> Result:
    """Runs ``scenario`` (seed: ``scenario.run.seed`` unless given). ``progress``, if given, is
    called with a message before and after the native run."""
    s = scenario if seed is None else scenario.with_values({"run.seed": int(seed)})
    vehicle = _vehicle(s)
    flat = vehicle.flat()
    bridge = Bridge(**{k: v for k, v in s.bridge.model_dump().items() if v is not None})
    spec = bridge.resolved()
    length = spec["spans"] * spec["span_length"]
    car_length = flat["carbody.length"]
    tail = _train_tail(s, car_length)
    speed = s.run.speed
    x_start = -(s.track.approach_before + car_length / 2)
    x_end = length + s.track.approach_after + car_length / 2 + tail
    duration = (x_end - x_start) / speed
    n_steps = round(duration / s.solver.dt)
    record_every = max(1, round(1.0 / (s.output.sample_rate * s.solver.dt)))
    _check_cost(s, duration, n_steps, record_every)
    report_span = spec["spans"] // 2 if s.output.report_span is None else s.output.report_span
    if report_span >= spec["spans"]:
        raise ConfigError(f"output.report_span = {report_span} but the bridge has {spec['spans']}")
    wheel, rail = (getattr(Profile, name)() for name in PROFILE_PAIRS[s.track.profiles])
    kwargs: dict[str, Any] = {}
    irr = _irregularity(s, x_start - tail - car_length, x_end + car_length)
    if irr is not None:
        kwargs["irregularity"] = [
            irr.x,
            irr.left_vertical,
            irr.right_vertical,
            irr.left_lateral,
            irr.right_lateral,
        ]
    clock = time.perf_counter()
    wind_facts: dict[str, Any] = {}
    if s.wind.enabled:
        kwargs |= _wind(s, bridge, flat, duration, x_start, wind_facts)
    wind_s = time.perf_counter() - clock
    if progress:
        progress(f"running {duration:.1f} s of simulated time ({n_steps} steps)")
    started = time.perf_counter()
    raw = native(
        _railcore.simulate_coupled,
        {k: float(v) for k, v in flat.items()},
        s.vehicle.dofs,
        spec,
        wheel._native(),
        rail._native(),
        {
            "gauge": s.track.gauge,
            "inclination": s.track.inclination,
            "friction": s.track.friction,
            "creep_law": s.track.creep_law,
            "r0": flat["wheelset.radius"],
        },
        {
            "speed": speed,
            "x_start": x_start,
            "derailment_lift": s.solver.derailment_lift,
            "report_span": report_span,
            "cars": s.vehicle.cars,
            "car_spacing": s.vehicle.car_spacing,
            **_rail_pads(s),
        },
        {
            "dt": s.solver.dt,
            "rho_inf": s.solver.rho_inf,
            "rel_tol": s.solver.tolerance,
            "max_iterations": s.solver.max_iterations,
            "matrix_reuse_steps": s.solver.matrix_reuse_steps,
            "n_steps": n_steps,
            "record_every": record_every,
        },
        **kwargs,
    )
    wall = time.perf_counter() - started
    if progress:
        progress(f"done in {wall:.1f} s")
    offset = flat["geometry.bogie_centre_distance"] / 2 + flat["geometry.wheelbase"] / 2
    window = ((-x_start - offset) / speed, (length - x_start + offset) / speed)
    clock = time.perf_counter()
    summary = summarize(raw, window, s, wall=wall, simulated=duration)
    summary |= wind_facts  # the line field's sampling, or a train's synthesis report
    summary["timing"] |= {
        "wind_s": wind_s,
        "build_s": raw["build_s"],
        "static_s": raw["static_s"],
        "integration_s": raw["integration_s"],
        "summary_s": time.perf_counter() - clock,
        "factorizations": raw["factorizations"],
    }
    loads = _leading_car_loads(kwargs.get("car_loads"), s.wind.dt_w)
    return Result(s, raw["channels"], raw["units"], summary, window, info=raw, loads=loads)


LOAD_UNITS = {"side": "N", "lift": "N", "roll": "N m", "pitch": "N m", "yaw": "N m"}


def _leading_car_loads(arrays, dt_w: float) -> dict[str, NDArray[np.float64]]:
    """The applied loads of the leading car by name, with their time axis (s)."""
    if arrays is None:
        return {}
    rows = [np.asarray(a)[0] if np.ndim(a) == 2 else np.asarray(a) for a in arrays]
    out = {"time": np.arange(rows[0].size) * dt_w}
    return out | dict(zip(LOAD_UNITS, rows, strict=False))


def _write_series(group, series: dict[str, NDArray[np.float64]], units: dict[str, str]) -> None:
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


def _rail_pads(s: Scenario) -> dict[str, Any]:
    """The rail-pad layer's settings for the core (none when it is off; unset values take the
    core's defaults, railcore::system::rail_pads)."""
    t = s.track
    if not t.rail_pads:
        return {}
    names = [n for n in type(t).model_fields if n.startswith(("rail_pad_", "rail_mass_"))]
    return {"rail_pads": True} | {n: getattr(t, n) for n in names if getattr(t, n) is not None}


#: Recorded channels per car and of the bridge, besides time (railcore::system::channels).
CHANNELS_PER_CAR, BRIDGE_CHANNELS = 38, 4


def _check_cost(s: Scenario, duration: float, n_steps: int, record_every: int) -> None:
    """Refuses, before anything is built, a run whose step count or recorded channels exceed
    the limits of :mod:`railwind.budget` (the channels are held twice: by the core, then as
    arrays)."""
    inputs = (
        f"{duration:.4g} s of travel from the track and bridge lengths at run.speed = "
        f"{s.run.speed:g} m/s, vehicle.cars = {s.vehicle.cars}, vehicle.car_spacing = "
        f"{s.vehicle.car_spacing:g} m, solver.dt = {s.solver.dt:g} s"
    )
    budget.check_steps(n_steps, inputs)
    samples = n_steps // record_every + 1
    channels = CHANNELS_PER_CAR * s.vehicle.cars + BRIDGE_CHANNELS + 1
    budget.check_memory(
        "recorded channels",
        2 * 8 * samples * channels,
        f"{samples} samples at output.sample_rate = {s.output.sample_rate:g} Hz × {channels} "
        f"channels; {inputs}",
    )


def _train_tail(s: Scenario, car_length: float) -> float:
    """Distance (m) from the leading car's centre back to the last car's; the cars must not
    overlap (the scenario checks the aerodynamic length, this the car body's)."""
    v = s.vehicle
    if v.cars > 1 and v.car_spacing < car_length:
        raise ConfigError(
            f"vehicle.car_spacing = {v.car_spacing} m is shorter than the car body, "
            f"carbody.length = {car_length} m of vehicle.params = {v.params!r}"
        )
    return (v.cars - 1) * v.car_spacing


def summarize(
    raw: dict, window: tuple[float, float], s: Scenario, *, wall: float, simulated: float
) -> dict:
    """The summary of a run (SI units): RMS and maxima of every index over ``window`` (the
    leading car's; each following car's is later by its distance behind over the speed),
    laid out as the module docstring describes."""
    ch = raw["channels"]
    t = ch["time"]
    lag = s.vehicle.car_spacing / s.run.speed
    cars = [
        car_indices(ch, _prefix(k), (window[0] + k * lag, window[1] + k * lag), s)
        for k in range(s.vehicle.cars)
    ]
    # the bridge carries some car from the leading car's entry to the last car's exit
    train_window = (window[0], window[1] + (len(cars) - 1) * lag)
    on = _on(t, train_window)
    bridge = {}
    for axis in ("vertical", "lateral"):
        st = _stats(ch[f"midspan_{axis}_acc"], on)
        bridge[f"midspan_{axis}_acc_rms"], bridge[f"midspan_{axis}_acc_max"] = st["rms"], st["max"]
        bridge[f"midspan_{axis}_disp_max"] = _stats(ch[f"midspan_{axis}_disp"], on)["max"]
    train = {} if len(cars) == 1 else {"train": _train_summary(cars, s, train_window)}
    summary = _finite_or_none(
        {
            "status": raw["status"],
            "detail": raw["detail"],
            "vehicle": cars[0],
            **train,
            "bridge": bridge,
            "equilibrium": {"residual_acceleration": raw["residual_acceleration"]},
            "timing": {
                "wall_s": wall,
                "simulated_s": simulated,
                "real_time_factor": wall / simulated,
                "steps": raw["steps"],
                "newton_iterations": raw["newton_iterations"],
            },
            "window": _window_used(t, window),
            "seed": s.run.seed,
        }
    )
    return summary | {"unavailable": _unavailable(summary)}


def _prefix(car: int) -> str:
    """Channel-name prefix of car ``car``: none for the leading car, ``car{k}_`` behind it."""
    return f"car{car}_" if car else ""


def _window_used(t: NDArray[np.float64], window: tuple[float, float]) -> dict[str, Any]:
    """The window (s) over which the leading car's indices were taken: the time it is on the
    bridge, cut at the end of the record if the run stopped on it, or the whole record if it
    stopped before the car reached the bridge (``basis`` says which)."""
    inside = (t >= window[0]) & (t <= window[1])
    if inside.sum() < 2:
        basis = "whole record: the run stopped before the car reached the bridge"
    elif t[-1] < window[1]:
        basis = "on the bridge until the run stopped"
    else:
        basis = "on the bridge"
    used = t[_on(t, window)]
    return {
        "start_s": float(used[0]),
        "end_s": float(used[-1]),
        "on_bridge_start_s": window[0],
        "on_bridge_end_s": window[1],
        "basis": basis,
    }


def _on(t: NDArray[np.float64], window: tuple[float, float]) -> NDArray[np.bool_]:
    on = (t >= window[0]) & (t <= window[1])
    if on.sum() < 2:
        on = np.ones_like(t, dtype=bool)  # a run stopped before the bridge: the whole record
    return on


def _stats(x: NDArray[np.float64], on: NDArray[np.bool_]) -> dict[str, float]:
    x = x[on]
    return {
        "rms": indices.rms(x),
        "max": indices.peak(x),
        "std": indices.rms(x, remove_mean=True),
    }


def car_indices(
    ch: dict[str, NDArray[np.float64]], prefix: str, window: tuple[float, float], s: Scenario
) -> dict[str, float]:
    """RMS, maxima (and for forces standard deviations) of the indices of the car whose
    channels carry ``prefix``, over ``window`` (s), and its Sperling indices; SI units."""
    t = ch["time"]
    on = _on(t, window)
    fs = 1.0 / (t[1] - t[0]) if t.size > 1 else 1.0

    def c(name):
        return ch[prefix + name]

    def worst(series):
        per = [_stats(x, on) for x in series]
        return {k: max(p[k] for p in per) for k in ("rms", "max", "std")}

    wheels = [(w, side) for w in range(4) for side in ("left", "right")]
    groups = {
        "carbody_lateral_acc": _stats(c("carbody_lateral_acc"), on),
        "carbody_vertical_acc": _stats(c("carbody_vertical_acc"), on),
        "derailment_coefficient": worst(
            indices.derailment_coefficient(c(f"Q_w{w}_{side}"), c(f"P_w{w}_{side}"))
            for w, side in wheels
        ),
        "wheel_load_reduction": worst(
            indices.wheel_load_reduction(c(f"P_w{w}_left"), c(f"P_w{w}_right")) for w in range(4)
        ),
        "wheel_rail_vertical_force": worst(c(f"P_w{w}_{side}") for w, side in wheels),
        "wheel_rail_lateral_force": worst(c(f"Q_w{w}_{side}") for w, side in wheels),
        "wheelset_lateral_force": worst(c(f"wheelset_lateral_force_w{w}") for w in range(4)),
    }
    out: dict[str, float] = {}
    for name, st in groups.items():
        out[f"{name}_rms"], out[f"{name}_max"] = st["rms"], st["max"]
        if "force" in name:
            out[f"{name}_std"] = st["std"]
    for direction in ("lateral", "vertical"):
        # the Sperling sum starts at 0.5 Hz: a window shorter than 2 s has no such line
        acc = c(f"carbody_{direction}_acc")[on]
        duration = acc.size / fs
        out[f"sperling_{direction}"] = (
            indices.sperling(
                acc, fs=fs, direction=direction, segment=min(s.output.sperling_segment, duration)
            )
            if duration >= 2.0
            else float("nan")
        )
    return out


def _train_summary(
    cars: list[dict[str, float]], s: Scenario, window: tuple[float, float]
) -> dict[str, Any]:
    """The ``train`` section: each following car's indices, and the train-wide maxima."""
    peaks = [key for key in cars[0] if key.endswith("_max")]
    worst_car = {key: int(np.argmax([car[key] for car in cars])) for key in peaks}
    return {
        "cars": len(cars),
        "car_spacing": s.vehicle.car_spacing,
        **{f"car{k}": car for k, car in enumerate(cars) if k},
        "max": {key: cars[worst_car[key]][key] for key in peaks},
        "worst_car": worst_car,
        "window": {"start_s": window[0], "end_s": window[1]},
    }


def _unavailable(summary: dict[str, Any]) -> dict[str, str]:
    """Why each null index of ``summary`` could not be computed, by dotted name."""
    window = summary["window"]
    duration = window["end_s"] - window["start_s"]
    reasons = {}
    for name, value in _leaves(summary):
        if value is None and name.rsplit(".", 1)[-1].startswith("sperling_"):
            reasons[name] = (
                f"the window of {duration:.3g} s ({window['basis']}) is shorter than 2 s, "
                "the period of the Sperling sum's lowest line (0.5 Hz)"
            )
        elif value is None:
            reasons[name] = f"not finite over the window of {duration:.3g} s"
    return reasons


def _leaves(node: dict[str, Any], prefix: str = ""):
    for key, value in node.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _finite_or_none(node):
    """JSON has no NaN: a value that could not be computed (a record too short) is null."""
    if isinstance(node, dict):
        return {k: _finite_or_none(v) for k, v in node.items()}
    if isinstance(node, float) and not np.isfinite(node):
        return None
    return node


def _vehicle(s: Scenario) -> VehicleParams:
    name = s.vehicle.params
    if name == "crh3":
        return VehicleParams.crh3()
    if name == "ice3_cn":
        return VehicleParams.ice3_cn()
    return VehicleParams.from_toml(name)


def _irregularity(s: Scenario, x0: float, x1: float):
    kind = s.track.irregularity
    if kind == "none":
        return None
    if kind in ("german_low", "german_high"):
        try:
            return irregularities(
                x0,
                x1,
                seed=s.run.seed,
                level=kind.removeprefix("german_"),
                lambda_min=s.track.wavelength_min,
                lambda_max=s.track.wavelength_max,
            )
        except ConfigError as error:
            raise ConfigError(
                f"track.wavelength_min = {s.track.wavelength_min:g} m: {error}"
            ) from None
    return read_csv(kind)


def car_body_loads(
    s: Scenario, flat: dict[str, float], duration: float, facts: dict[str, Any] | None = None
) -> list[NDArray[np.float64]]:
    """The wind loads of ``car_load_model = "scf"`` on the car body about its CG in track axes
    (x forward, y left = leeward, z up), one sample every ``wind.dt_w`` (s) over ``duration``
    (s): ``[side (N), lift (N), roll (N·m)]``. One car: each array has shape ``(samples,)``; a
    train (``vehicle.cars ≥ 2``): ``(cars, samples)``, car 0 leading, from
    :func:`railwind.wind.train_loads.train_wind_loads`, whose synthesis report ``facts``
    receives (see :func:`synthesis_facts`)."""
    w = s.wind
    common = dict(
        U=w.U,
        V=s.run.speed,
        z=w.z,
        dt_w=w.dt_w,
        duration=duration,
        seed=s.run.seed,
        car=w.car,
        axes=w.axes,
        terrain=w.terrain,
        C=w.decay,
        scf=w.scf,
        form=w.scf_form,
        fit=w.scf_fit,
        reference_height=w.moment_reference_height,
        cg_height=flat["carbody.cg_height"],
    )
    # Track axes: wind along +y, so overturning to leeward is −M_x.
    if s.vehicle.cars > 1:
        train = train_wind_loads(**common, cars=s.vehicle.cars, spacing=s.vehicle.car_spacing)
        if facts is not None:
            facts |= synthesis_facts(train["report"])
        return [np.ascontiguousarray(x) for x in (train["side"], train["lift"], -train["roll"])]
    car = car_wind_loads(**common)
    return [car["side"], car["lift"], -car["roll"]]


#: Share of a coherence matrix's eigenvalue mass that the synthesis may clip (a matrix that is
#: not positive definite) before the run warns; the paper's trains clip none.
CLIPPED_WARNING = 0.01


def synthesis_facts(report: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The ``wind_synthesis`` facts of a train's synthesis report (per component: the
    frequencies factored, the eigen fallbacks, the largest clipped share), with a
    :class:`~railwind.errors.RailwindWarning` when a share exceeds :data:`CLIPPED_WARNING`."""
    facts = {
        comp: {k: r[k] for k in ("frequencies_factored", "eigen_fallbacks", "max_clipped")}
        for comp, r in report.items()
    }
    for comp, r in facts.items():
        if r["max_clipped"] > CLIPPED_WARNING:
            warnings.warn(
                f"the train's {comp} synthesis clipped up to {r['max_clipped']:.1%} of a coherence "
                f"matrix's eigenvalues at {r['eigen_fallbacks']} of {r['frequencies_factored']} "
                "frequencies (not positive definite): the cars' cross-correlation is approximate",
                RailwindWarning,
                stacklevel=3,
            )
    return {"wind_synthesis": facts}


def load_period(duration: float) -> float:
    """The length (s) over which a run's wind loads are synthesized: the smallest even,
    7-smooth whole number of seconds ≥ ``duration`` (the FFT-length rule of the synthesis
    grid, applied to whole seconds). It is then also the FFT period of every Δt_w that
    divides 1 s (0.01, 0.02, 0.05, 0.1, 0.2 s …), so runs that differ only in Δt_w share
    their frequency lines (Δn = 1/period) and phases: the coarser interval only cuts the
    lines above its Nyquist frequency, and the discretization study compares the same
    turbulence."""
    return float(SynthesisGrid.of(1.0, math.ceil(duration)).fft_len)


def _wind(
    s: Scenario,
    bridge: Bridge,
    flat: dict[str, float],
    duration: float,
    x_start: float,
    facts: dict[str, Any],
) -> dict:
    """The core's wind arguments: car loads (and deck loads) every ``wind.dt_w`` over the load
    period. With ``car_load_model = "field"`` the cars and the deck sample one line field and
    ``facts`` receives its sampling (spacing, points, nodes)."""
    w = s.wind
    period = load_period(duration + w.dt_w)
    out: dict[str, Any] = {"wind_dt": w.dt_w, "wind_hold": w.hold}
    deck_x = bridge.deck_nodes() if w.bridge_loads else None
    if w.car_load_model == "field":
        samples = sample_line_field(
            U=w.U,
            V=s.run.speed,
            z=w.z,
            dt_w=w.dt_w,
            duration=period,
            seed=s.run.seed,
            x_start=x_start,
            L=w.car.length,
            cars=s.vehicle.cars,
            car_spacing=s.vehicle.car_spacing,
            deck_x=deck_x,
            spacing=w.field_spacing,
            scf=w.scf,
            terrain=w.terrain,
            C=w.decay,
        )
        cars = field_car_loads(
            samples,
            U=w.U,
            car=w.car,
            axes=w.axes,
            reference_height=w.moment_reference_height,
            cg_height=flat["carbody.cg_height"],
        )
        # Track axes: wind along +y, so overturning to leeward is −M_x; a nose-up pitch is −M_y.
        signs = {"side": 1.0, "lift": 1.0, "roll": -1.0, "pitch": -1.0, "yaw": 1.0}
        rows = [np.array([sign * car[name] for car in cars]) for name, sign in signs.items()]
        out["car_loads"] = [np.ascontiguousarray(r[0] if len(cars) == 1 else r) for r in rows]
        deck = deck_loads(samples.deck_u, samples.deck_w, U=w.U) if deck_x is not None else None
        facts["wind_field"] = {
            "spacing_m": samples.sampling.spacing,
            "points": int(samples.sampling.offsets.size),
            "nodes": samples.nodes,
        }
    else:
        out["car_loads"] = car_body_loads(s, flat, period, facts)
        deck = None
        if deck_x is not None:
            deck = deck_wind_loads(
                deck_x,
                U=w.U,
                z=w.z,
                dt_w=w.dt_w,
                duration=period,
                seed=s.run.seed,
                terrain=w.terrain,
                C=w.decay,
            )
    if deck is not None:
        # windward edge up (nose-up) is a negative rotation about +x in track axes
        out["deck_loads"] = [
            np.ascontiguousarray(deck["drag"].T),
            np.ascontiguousarray(deck["lift"].T),
            np.ascontiguousarray(-deck["moment"].T),
        ]
    return out
