"""Evaluators for the study tests: module-level, so that pool and Dask workers import them."""

import numpy as np

import railwind.wind as w


def car_load_stats(case):
    """Buffeting statistics of the car loads of one case (a small but real wind computation)."""
    flow = {"U": 25.0, "V": 60.0, **{k.split(".")[-1]: v for k, v in case.values.items()}}
    loads = w.car_wind_loads(
        U=flow["U"],
        V=flow["speed"] if "speed" in flow else flow["V"],
        z=20.0,
        dt_w=0.05,
        duration=60.0,
        seed=case.seed,
        scf=case.scf,
        form="exponential",
    )
    return {"side_std": float(np.std(loads["side"])), "roll_std": float(np.std(loads["roll"]))}


def derails_at_80(case):
    """The synthetic summary, except that the run at 80 m/s without SCF derails (and keeps
    what it computed)."""
    summary = synthetic_summary(case)
    if case.values.get("run.speed") == 80.0 and not case.scf:
        summary |= {"status": "derailed", "detail": "wheel 3 lifted 0.0270 m at t = 0.6000 s"}
    return summary


def fails_at_70(case):
    if case.values.get("run.speed") == 70.0:
        raise RuntimeError("solver diverged at t = 1.25 s")
    return car_load_stats(case)


INDICES = (
    "vehicle.carbody_lateral_acc_rms",
    "vehicle.carbody_vertical_acc_rms",
    "vehicle.derailment_coefficient_rms",
    "vehicle.wheel_load_reduction_rms",
    "vehicle.sperling_lateral",
    "vehicle.sperling_vertical",
    "vehicle.wheel_rail_vertical_force_rms",
    "vehicle.wheel_rail_lateral_force_rms",
    "bridge.midspan_vertical_acc_rms",
    "bridge.midspan_lateral_acc_rms",
)


def synthetic_summary(case):
    """A flattened run summary made up from the case (no simulation): every index is
    ``(1 + k) · f(U, V, Δt_w) · (1.2 without SCF) · (1 + 0.05·seed)``, with f falling with
    Δs = V·Δt_w, so that tables and figures have known values."""
    v = case.values
    U, V, dt_w = v.get("wind.U", 25.0), v.get("run.speed", 60.0), v.get("wind.dt_w", 0.05)
    level = (U / 25.0) ** 2 * (V / 60.0) / (1.0 + 0.1 * V * dt_w)
    factor = (1.0 if case.scf else 1.2) * (1.0 + 0.05 * case.seed)
    return {name: (1 + k) * level * factor for k, name in enumerate(INDICES)}


def synthetic_case(base, case):
    """Stands in for :func:`railwind.study.simulate_case` in CLI tests."""
    return synthetic_summary(case)


def derailing_case(base, case):
    """:func:`synthetic_case` with the derailment of :func:`derails_at_80`."""
    return derails_at_80(case)
