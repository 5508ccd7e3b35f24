"""One run of the wind–vehicle–bridge system from a :class:`~railwind.scenario.Scenario`: the
car starts on the approach track, crosses the bridge and leaves it; the result holds every
channel, the summary indices over the window in which the car is on the bridge, and writes
``summary.json``, ``timeseries.h5``, ``scenario.toml`` and figures.

Builds the parts in Python (vehicle parameters, bridge, profiles, irregularities, wind loads of
:mod:`railwind.wind`), runs the coupled system of railcore (``railcore::system``) in one native
call, and computes the indices with :mod:`railwind.indices`.

>>> import railwind
>>> s = railwind.Scenario.default().with_values({"bridge.spans": 1, "run.speed": 80.0})
>>> result = railwind.simulate(s)                                     # doctest: +SKIP
>>> result.summary["vehicle"]["carbody_lateral_acc_rms"]             # doctest: +SKIP
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railwind import _railcore, indices
from railwind._checks import native
from railwind.bridge import Bridge
from railwind.contact import Profile
from railwind.errors import ConfigError
from railwind.scenario import Scenario
from railwind.track import irregularities, read_csv
from railwind.vehicle import VehicleParams
from railwind.wind.car_loads import car_wind_loads
from railwind.wind.car_points import car_point_wind_loads, point_resultant
from railwind.wind.deck_loads import deck_wind_loads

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

    @property
    def status(self) -> str:
        return self.summary["status"]

    def save(self, out: str | Path, *, figures: bool | None = None) -> Path:
        """Writes ``summary.json``, ``timeseries.h5`` (every channel with its unit),
        ``scenario.toml`` and, unless disabled, the figures, into ``out``."""
        import h5py

        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(json.dumps(self.summary, indent=2, sort_keys=True))
        (out / "scenario.toml").write_text(self.scenario.to_toml())
        with h5py.File(out / "timeseries.h5", "w") as h5:
            h5.attrs["status"] = self.status
            h5.attrs["window_start"], h5.attrs["window_end"] = self.window
            t = h5.create_dataset("time", data=self.channels["time"])
            t.attrs["units"] = "s"
            t.make_scale("time")
            for name, values in self.channels.items():
                if name == "time":
                    continue
                d = h5.create_dataset(name, data=values)
                d.attrs["units"] = self.units.get(name, "")
                d.dims[0].attach_scale(t)
        if self.scenario.output.figures if figures is None else figures:
            from railwind.plotting import run_figures

            run_figures(self, out)
        return out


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
    speed = s.run.speed
    x_start = -(s.track.approach_before + car_length / 2)
    x_end = length + s.track.approach_after + car_length / 2
    duration = (x_end - x_start) / speed
    n_steps = round(duration / s.solver.dt)
    record_every = max(1, round(1.0 / (s.output.sample_rate * s.solver.dt)))
    report_span = spec["spans"] // 2 if s.output.report_span is None else s.output.report_span
    if report_span >= spec["spans"]:
        raise ConfigError(f"output.report_span = {report_span} but the bridge has {spec['spans']}")
    wheel, rail = (getattr(Profile, name)() for name in PROFILE_PAIRS[s.track.profiles])
    kwargs: dict[str, Any] = {}
    irr = _irregularity(s, x_start - car_length, x_end + car_length)
    if irr is not None:
        kwargs["irregularity"] = [
            irr.x,
            irr.left_vertical,
            irr.right_vertical,
            irr.left_lateral,
            irr.right_lateral,
        ]
    if s.wind.enabled:
        kwargs |= _wind(s, bridge, flat, duration)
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
        },
        {
            "dt": s.solver.dt,
            "rho_inf": s.solver.rho_inf,
            "max_iterations": s.solver.max_iterations,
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
    summary = summarize(raw, window, s, wall=wall, simulated=duration)
    return Result(s, raw["channels"], raw["units"], summary, window, info=raw)


def summarize(
    raw: dict, window: tuple[float, float], s: Scenario, *, wall: float, simulated: float
) -> dict:
    """The summary of a run (SI units): RMS and maxima of every index over ``window``."""
    ch = raw["channels"]
    t = ch["time"]
    on = (t >= window[0]) & (t <= window[1])
    if on.sum() < 2:
        on = np.ones_like(t, dtype=bool)  # a run stopped before the bridge: the whole record
    fs = 1.0 / (t[1] - t[0]) if t.size > 1 else 1.0

    def stats(x):
        x = x[on]
        std = indices.rms(x, remove_mean=True)
        return {"rms": indices.rms(x), "max": indices.peak(x), "std": std}

    def worst(names, fn=lambda x: x):
        per = [stats(fn(name)) for name in names]
        return {k: max(p[k] for p in per) for k in ("rms", "max", "std")}

    wheels = [(w, side) for w in range(4) for side in ("left", "right")]
    q_over_p = {
        f"w{w}_{side}": indices.derailment_coefficient(ch[f"Q_w{w}_{side}"], ch[f"P_w{w}_{side}"])
        for w, side in wheels
    }
    reduction = {
        f"w{w}": indices.wheel_load_reduction(ch[f"P_w{w}_left"], ch[f"P_w{w}_right"])
        for w in range(4)
    }
    vehicle: dict[str, float] = {}
    groups = {
        "carbody_lateral_acc": stats(ch["carbody_lateral_acc"]),
        "carbody_vertical_acc": stats(ch["carbody_vertical_acc"]),
        "derailment_coefficient": worst(list(q_over_p), lambda k: q_over_p[k]),
        "wheel_load_reduction": worst(list(reduction), lambda k: reduction[k]),
        "wheel_rail_vertical_force": worst([f"P_w{w}_{s_}" for w, s_ in wheels], lambda k: ch[k]),
        "wheel_rail_lateral_force": worst([f"Q_w{w}_{s_}" for w, s_ in wheels], lambda k: ch[k]),
        "wheelset_lateral_force": worst(
            [f"wheelset_lateral_force_w{w}" for w in range(4)], lambda k: ch[k]
        ),
    }
    for name, st in groups.items():
        vehicle[f"{name}_rms"], vehicle[f"{name}_max"] = st["rms"], st["max"]
        if "force" in name:
            vehicle[f"{name}_std"] = st["std"]
    for direction in ("lateral", "vertical"):
        # the Sperling sum starts at 0.5 Hz: a window shorter than 2 s has no such line
        acc = ch[f"carbody_{direction}_acc"][on]
        duration = acc.size / fs
        vehicle[f"sperling_{direction}"] = (
            indices.sperling(
                acc, fs=fs, direction=direction, segment=min(s.output.sperling_segment, duration)
            )
            if duration >= 2.0
            else float("nan")
        )
    bridge = {}
    for axis in ("vertical", "lateral"):
        st = stats(ch[f"midspan_{axis}_acc"])
        bridge[f"midspan_{axis}_acc_rms"], bridge[f"midspan_{axis}_acc_max"] = st["rms"], st["max"]
        bridge[f"midspan_{axis}_disp_max"] = stats(ch[f"midspan_{axis}_disp"])["max"]
    return _finite_or_none(
        {
            "status": raw["status"],
            "detail": raw["detail"],
            "vehicle": vehicle,
            "bridge": bridge,
            "equilibrium": {"residual_acceleration": raw["residual_acceleration"]},
            "timing": {
                "wall_s": wall,
                "simulated_s": simulated,
                "real_time_factor": wall / simulated,
                "steps": raw["steps"],
                "newton_iterations": raw["newton_iterations"],
            },
            "window": {"start_s": window[0], "end_s": window[1]},
            "seed": s.run.seed,
        }
    )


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
        return irregularities(
            x0,
            x1,
            seed=s.run.seed,
            level=kind.removeprefix("german_"),
            lambda_min=s.track.wavelength_min,
            lambda_max=s.track.wavelength_max,
        )
    return read_csv(kind)


def car_body_loads(
    s: Scenario, flat: dict[str, float], duration: float
) -> list[NDArray[np.float64]]:
    """The wind loads on the car body about its CG in track axes (x forward, y left = leeward,
    z up), one sample every ``wind.dt_w`` (s) over ``duration`` (s): ``[side (N), lift (N),
    roll (N·m)]`` with ``car_load_model = "scf"``, and ``[side, lift, roll, pitch, yaw]``
    (moments in N·m, right-handed about y and z) with ``"points"``."""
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
    )
    # Track axes: wind along +y, so overturning to leeward is −M_x; a nose-up pitch is −M_y.
    if w.car_load_model == "scf":
        car = car_wind_loads(
            **common,
            scf=w.scf,
            form=w.scf_form,
            reference_height=w.moment_reference_height,
            cg_height=flat["carbody.cg_height"],
        )
        return [car["side"], car["lift"], -car["roll"]]
    car = point_resultant(
        car_point_wind_loads(**common, points=w.load_points),
        reference_height=w.moment_reference_height,
        cg_height=flat["carbody.cg_height"],
    )
    return [car["side"], car["lift"], -car["roll"], -car["pitch"], car["yaw"]]


def _wind(s: Scenario, bridge: Bridge, flat: dict[str, float], duration: float) -> dict:
    w = s.wind
    out = {
        "wind_dt": w.dt_w,
        "wind_hold": w.hold,
        "car_loads": car_body_loads(s, flat, duration + w.dt_w),
    }
    if w.bridge_loads:
        deck = deck_wind_loads(
            bridge.deck_nodes(),
            U=w.U,
            z=w.z,
            dt_w=w.dt_w,
            duration=duration + w.dt_w,
            seed=s.run.seed,
            terrain=w.terrain,
            C=w.decay,
        )
        # windward edge up (nose-up) is a negative rotation about +x in track axes
        out["deck_loads"] = [
            np.ascontiguousarray(deck["drag"].T),
            np.ascontiguousarray(deck["lift"].T),
            np.ascontiguousarray(-deck["moment"].T),
        ]
    return out
