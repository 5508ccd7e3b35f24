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


def fails_at_70(case):
    if case.values.get("run.speed") == 70.0:
        raise RuntimeError("solver diverged at t = 1.25 s")
    return car_load_stats(case)
