"""The multi-point car loads as the physical check of the SCF approach (physics §7.2–§7.3):
the discrete double sum converges to J², and the simulated total force has the SCF spectrum."""

import numpy as np
import pytest
from scipy.signal import welch

import railwind.wind as w
from railwind import ConfigError

from conftest import BASE

FLOW = dict(U=BASE["U"], V=BASE["V"], z=BASE["z"])
N_CHECK = np.array([0.5, 2.0, 5.0])


def test_discrete_scf_converges_to_the_continuous_one():
    j2 = w.scf("u", N_CHECK, L=25.0, **FLOW)
    errors = [
        np.max(np.abs(w.discrete_scf("u", N_CHECK, points=p, **FLOW) - j2)) for p in (2, 4, 16)
    ]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.01  # midpoint rule, second order: 16 points are within 0.01 of J²


def test_simulated_total_force_has_the_scf_spectrum():
    case = dict(points=8, dt_w=0.05, duration=600.0, seed=3, **FLOW)
    processes = w.car_point_processes("u", **case)
    mean_u = processes["values"].mean(axis=0)
    f, s = welch(mean_u, fs=20.0, nperseg=1024)
    target = w.running_spectrum("u", f[1:], **FLOW) * w.discrete_scf("u", f[1:], points=8, **FLOW)
    for lo, hi in [(0.2, 0.5), (0.5, 1.0), (1.0, 2.0), (2.0, 4.0)]:
        band = (f[1:] > lo) & (f[1:] < hi)
        assert s[1:][band].mean() == pytest.approx(target[band].mean(), rel=0.1), (lo, hi)


def test_point_loads_sum_to_the_mean_car_loads():
    loads = w.car_point_wind_loads(points=4, dt_w=0.05, duration=120.0, seed=1, **FLOW)
    assert loads["side"].shape[0] == 4
    np.testing.assert_allclose(loads["x"], [-9.375, -3.125, 3.125, 9.375])
    mean = w.static_loads(w.CarAerodynamics(), BASE["U"])
    assert loads["side"].sum(axis=0).mean() == pytest.approx(mean["side"], rel=0.05)


def test_bad_point_count_is_rejected():
    with pytest.raises(ConfigError, match="points"):
        w.load_points(0, 25.0)
