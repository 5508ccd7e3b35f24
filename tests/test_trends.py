"""The trends of the paper (physics.md §2) on small but real coupled runs: two spans, a short
approach, Δt = 2e-4 s, the relative errors averaged over four seeds. Each pair with and without
SCF shares its turbulence, so the car's differences are the SCFs' own; the bridge's vertical
error of one short crossing scatters by a few per cent either way (the deck's own buffeting and
the car's passage dominate it), hence the mean over seeds. The full-size numbers are in
docs/reproduction.md.

The SCF here is the paper's (exponential, fitted to the magnitude coherence). With the
co-spectrum these two-span runs do not resolve two of the trends: one seed's car error comes
out negative and the bridge vertical error is −5.2 % at V = 40 (mean of four seeds); the
ten-span studies with three seeds show both (docs/reproduction.md)."""

import numpy as np
import pytest

import railwind

SMALL = {
    "bridge.spans": 2,
    "track.approach_before": 30.0,
    "track.approach_after": 5.0,
    "solver.dt": 2e-4,
    "wind.scf_form": "exponential",
    "wind.scf_fit": "magnitude",  # the paper's SCF: its trends are the ones checked here
    "output.figures": False,
}


SEEDS = range(4)

pytestmark = pytest.mark.slow  # 34 short runs, about half a minute


def _summary(seed=0, **values):
    base = railwind.Scenario.default().with_values(SMALL)
    return railwind.simulate(base.with_values(values), seed=seed).summary


def _errors(seed, **values):
    """Relative errors (%) without vs with SCF: car lateral, car vertical, bridge vertical."""
    with_scf = _summary(seed, **values, **{"wind.scf": True})
    without = _summary(seed, **values, **{"wind.scf": False})
    keys = [
        ("vehicle", "carbody_lateral_acc_rms"),
        ("vehicle", "carbody_vertical_acc_rms"),
        ("bridge", "midspan_vertical_acc_rms"),
    ]
    return [(without[s][k] - with_scf[s][k]) / with_scf[s][k] * 100.0 for s, k in keys]


@pytest.fixture(scope="module")
def by_seed():
    """Per case, the errors of every seed: an array seeds × (lateral, vertical, bridge)."""
    cases = {
        "V40": {"run.speed": 40.0},
        "V80": {"run.speed": 80.0},
        "U20": {"wind.U": 20.0},
        "U30": {"wind.U": 30.0},
    }
    return {
        name: np.array([_errors(seed, **values) for seed in SEEDS])
        for name, values in cases.items()
    }


@pytest.fixture(scope="module")
def errors(by_seed):
    """The mean over seeds of each error."""
    return {name: e.mean(axis=0) for name, e in by_seed.items()}


def test_with_scfs_the_car_accelerations_are_smaller(by_seed):
    for name, e in by_seed.items():
        assert (e[:, 0] > 0.0).all() and (e[:, 1] > 0.0).all(), (name, e)


def test_the_gap_closes_as_the_vehicle_speed_rises(errors):
    assert errors["V40"][0] > errors["V80"][0], errors
    assert errors["V40"][1] > 2.0 * errors["V80"][1], errors


def test_the_gap_widens_as_the_wind_speed_rises(errors):
    assert errors["U30"][1] > errors["U20"][1] + 0.5, errors


def test_the_bridge_vertical_acceleration_barely_changes(errors):
    for name, (_, _, bridge) in errors.items():
        assert abs(bridge) < 2.5, (name, bridge)
    # while the car's vertical error is clearly positive at every case
    assert min(e[1] for e in errors.values()) > 1.0, errors


def test_the_car_vertical_acceleration_falls_as_the_discrete_length_grows():
    fine = _summary(**{"run.speed": 80.0, "wind.dt_w": 0.01})
    coarse = _summary(**{"run.speed": 80.0, "wind.dt_w": 0.2})  # Δs = 0.8 m → 16 m
    ratio = (
        coarse["vehicle"]["carbody_vertical_acc_rms"] / fine["vehicle"]["carbody_vertical_acc_rms"]
    )
    assert ratio < 0.99, ratio
