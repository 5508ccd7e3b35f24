"""The bridge API against closed forms: frequencies of one span, Frýba's moving force, the
sprung mass' static preload, defaults with provenance, and the solver failure as
SolverError."""

import math

import numpy as np
import pytest

import railwind
import railwind.bridge as rb

L, E, I_V, M = 32.0, 3.45e10, 10.947, 3.2e4


def closed_form_hz(n: int, ei: float, m: float, length: float = L) -> float:
    return n * n * math.pi / (2.0 * length**2) * math.sqrt(ei / m)


@pytest.fixture(scope="module")
def one_span() -> rb.Bridge:
    return rb.Bridge(
        spans=1, span_length=L, E=E, I_vertical=I_V, mass_per_length=M, damping_ratio=0.0
    )


def test_vertical_and_lateral_frequencies_match_the_closed_form(one_span):
    modes = one_span.with_(cutoff_hz=200.0).modes()
    f = modes.frequency_hz
    for kind, inertia in (("vertical", I_V), ("lateral", 86.216)):
        found = [f[j] for j, k in enumerate(modes.kind) if k == kind][:3]
        for n, fn in enumerate(found, start=1):
            assert fn == pytest.approx(closed_form_hz(n, E * inertia, M), rel=0.01), (kind, n)
    table = modes.table()
    assert table[0]["type"] == "vertical bending" and table[0]["half_waves"] == 1
    assert modes.shapes.shape == (17, 3, len(table))


def fryba_midspan(t, p, v, ei, m, modes=49):
    """Frýba's undamped modal solution under the force (m, up), t ≤ L/v."""
    w = np.zeros_like(t)
    for n in range(1, modes + 1, 2):
        omega = n * n * math.pi**2 / L**2 * math.sqrt(ei / m)
        big = n * math.pi * v / L
        y = (
            2
            * p
            / (m * L)
            / (omega**2 - big**2)
            * (np.sin(big * t) - big / omega * np.sin(omega * t))
        )
        w -= y * math.sin(n * math.pi / 2)
    return w


@pytest.mark.parametrize("speed", [30.0, 80.0])
def test_moving_force_matches_fryba(one_span, speed):
    r = rb.moving_load_response(one_span, loads=[1.7e5], speed=speed, dt=5e-4, duration=L / speed)
    ref = fryba_midspan(r["time"], 1.7e5, speed, E * I_V, M)
    peak = np.abs(ref).max()
    assert np.abs(r["midspan_vertical_disp"] - ref).max() < 0.02 * peak
    assert set(r) >= {
        "time",
        "midspan_vertical_disp",
        "midspan_vertical_acc",
        "midspan_lateral_disp",
    }


def test_sprung_mass_starts_in_static_equilibrium_and_deflects_the_span(one_span):
    m, k = 5750.0, 1.595e6
    r = rb.moving_sprung_mass_response(
        one_span, mass=m, stiffness=k, speed=25.0, dt=1e-3, duration=L / 25.0
    )
    assert r["vehicle_disp"][0] == pytest.approx(-m * 9.81 / k, rel=1e-9)
    assert abs(r["vehicle_acc"][0]) < 0.01
    static = m * 9.81 * L**3 / (48 * E * I_V)
    assert static < -r["midspan_vertical_disp"].min() < 1.5 * static


def test_defaults_carry_their_provenance_and_give_about_5_hz():
    d = rb.defaults()
    assert all("provenance" in entry for entry in d.values())
    f1 = rb.Bridge(spans=1).modes().frequency_hz[0]
    assert f1 == pytest.approx(5.08, abs=0.02)
    b = rb.Bridge.from_config({"spans": 2, "span_length": {"value": 24.0}})
    assert b.resolved()["span_length"] == 24.0 and len(set(b.modes().span)) == 2


def test_diverging_integration_raises_solver_error_with_its_state(one_span):
    # Forces near the float limit overflow the state: the run must stop with SolverError
    # (time, iterations, residual = inf), never hand NaN back.
    with pytest.raises(railwind.SolverError, match="non-finite") as info:
        rb.moving_load_response(one_span, loads=[1e305], speed=60.0, dt=1e-3, duration=0.1)
    err = info.value
    assert 0.0 < err.time <= 0.1 and err.iterations >= 0 and math.isinf(err.residual)


def test_derived_parameters_follow_the_set_ones():
    # G = E/(2(1 + ν)) of the E that is set: the first torsion mode f = (1/2L) sqrt(GJ/I_p)
    base = rb.Bridge(spans=1).resolved()
    stiff = rb.Bridge(spans=1, E=2.0 * base["E"], cutoff_hz=200.0)
    spec = stiff.resolved()
    assert spec["G"] == pytest.approx(2.0 * base["G"], rel=1e-12)
    modes = stiff.modes()
    torsion = min(f for f, k in zip(modes.frequency_hz, modes.kind, strict=True) if k == "torsion")
    expected = math.sqrt(spec["G"] * spec["J_torsion"] / spec["polar_mass_per_length"])
    assert torsion == pytest.approx(expected / (2 * spec["span_length"]), rel=0.01)
    # the polar mass ρ(I_v + I_l) + dead-load share follows a set I_vertical
    deeper = rb.Bridge(spans=1, I_vertical=base["I_vertical"] + 1.0).resolved()
    density = rb.defaults()["density"]["value"]
    polar_gain = deeper["polar_mass_per_length"] - base["polar_mass_per_length"]
    assert polar_gain == pytest.approx(density, rel=1e-12)
