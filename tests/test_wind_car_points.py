"""Load points along a car (physics §7.2–§7.3): the discrete double sum converges to J², and
point loads reduce to the car-body CG with their yaw and pitch couples."""

import numpy as np
import pytest

import railwind.wind as w
from railwind import ConfigError
from railwind.wind.car_points import point_resultant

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


def test_bad_point_count_is_rejected():
    with pytest.raises(ConfigError, match="points"):
        w.load_points(0, 25.0)


def test_resultant_of_point_loads_about_the_cg():
    # two segments at x = ∓5 m, only the front one loaded: the CG sees a couple
    loads = {
        "time": np.array([0.0]),
        "x": np.array([-5.0, 5.0]),
        "side": np.array([[0.0], [100.0]]),
        "lift": np.array([[0.0], [40.0]]),
        "roll": np.array([[3.0], [7.0]]),
    }
    r = point_resultant(loads, reference_height=0.5, cg_height=2.0, cg_x=1.0)
    assert r["side"][0] == pytest.approx(100.0)
    assert r["lift"][0] == pytest.approx(40.0)
    assert r["roll"][0] == pytest.approx(10.0 - 1.5 * 100.0)  # M_CG = ΣM − (h_CG − h_ref)ΣF_y
    assert r["yaw"][0] == pytest.approx(4.0 * 100.0)  # nose to leeward
    assert r["pitch"][0] == pytest.approx(4.0 * 40.0)  # nose up
