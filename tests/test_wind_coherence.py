"""Coherence relative to the running vehicle (physics §6)."""

import numpy as np
import pytest

import railwind.wind as w

from conftest import BASE

DX = 25.0 / 3.0


def test_exact_coherence_matches_the_reference_table():
    x = np.array([0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 30])
    n = x * BASE["U"] / DX
    # physics §6.5 [computed], Δ = L/3
    u = [0.9762, 0.9491, 0.8612, 0.7227, 0.5174, 0.2825, 0.2045, 0.1547, 0.1322]
    v = [0.9351, 0.8941, 0.7824, 0.6272, 0.4147, 0.1879, 0.1312, 0.1041, 0.0930]
    np.testing.assert_allclose(w.running_coherence("u", n, DX, **BASE), u, atol=0.01)
    np.testing.assert_allclose(w.running_coherence("w", n, DX, **BASE), v, atol=0.01)


@pytest.mark.parametrize("component", ["u", "w"])
def test_coherence_is_monotone_in_reduced_frequency_and_above_the_ground(component):
    x = np.linspace(0.02, 20, 120)
    coh = w.running_coherence(component, x * 25.0 / DX, DX, **BASE)
    assert np.all(np.diff(coh) < 0)
    assert np.all(coh > np.exp(-7.0 * x))


@pytest.mark.parametrize("component", ["u", "w"])
def test_coherence_rises_towards_one_as_the_vehicle_speeds_up(component):
    speeds = [20.0, 40.0, 80.0, 160.0, 2000.0]
    coh = [float(w.running_coherence(component, 2.0, DX, U=25.0, V=V, z=20.0)) for V in speeds]
    assert np.all(np.diff(coh) > 0)
    assert coh[-1] > 0.9


def test_alpha0_matches_the_reference_table():
    # physics §6.2 [computed]: Δ = L/2, fitted on x in [0.05, 5]
    cases = {(25, 40): 0.490, (25, 50): 0.390, (25, 60): 0.306, (25, 70): 0.239, (25, 80): 0.188}
    cases |= {(30, 60): 0.390, (20, 60): 0.212}
    for (U, V), alpha0 in cases.items():
        assert w.fit_alpha0("u", U=U, V=V, z=20.0) == pytest.approx(alpha0, abs=0.01)


@pytest.mark.parametrize(("component", "bound"), [("u", 0.03), ("w", 0.02)])
def test_polynomial_refit_stays_within_tolerance(component, bound):
    poly = w.fit_polynomial(component, U=25.0, V=60.0, z=20.0, x_max=30.0)
    assert len(poly.coefficients) == 9
    assert poly.max_error < bound
    x = np.linspace(0, 30, 97)
    exact = w.running_coherence(component, x * 25.0 / DX, DX, **BASE)
    assert np.max(np.abs(poly(x) - exact)) < bound


def test_polynomial_is_never_extrapolated():
    poly = w.fit_polynomial("u", U=25.0, V=60.0, z=20.0, x_max=10.0)
    with pytest.raises(ValueError, match="x_max"):
        poly(np.array([10.5]))


def test_cospectrum_form_oscillates_with_the_convective_delay():
    # Re S_AB carries cos(2πnΔ/V): it goes negative where the magnitude form stays positive.
    n = np.linspace(0.5, 8, 60)
    co = w.running_coherence("u", n, 12.5, form="exact_cospectrum", **BASE)
    mag = w.running_coherence("u", n, 12.5, **BASE)
    assert co.min() < -0.05 and mag.min() > 0
    assert np.all(np.abs(co) <= mag + 1e-12)


def test_coherence_broadcasts_n_against_dx():
    n = np.array([[0.5], [1.0], [2.0]])
    dx = np.array([1.0, 5.0, 10.0, 20.0])
    for form in ("exact", "exponential", "polynomial"):
        assert w.running_coherence("u", n, dx, form=form, **BASE).shape == (3, 4)
