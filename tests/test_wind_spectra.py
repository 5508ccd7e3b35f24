"""Ground spectra and spectra relative to the running vehicle (physics §3, §5)."""

import numpy as np
import pytest
from scipy import integrate

import railwind.wind as w

from conftest import BASE


def log_integral(f, lo=1e-12, hi=1e10):
    """∫ f(n) dn by quadrature in ln n (the spectra span many decades)."""
    value, _ = integrate.quad(lambda s: f(np.exp(s)) * np.exp(s), np.log(lo), np.log(hi), limit=400)
    return value


def test_friction_velocity_matches_the_terrain_b_table():
    # physics §3.2: u* = 0.06677 U at z = 20 m over terrain B.
    for U, expected in [(20, 1.335), (25, 1.669), (30, 2.003)]:
        assert w.friction_velocity(U, 20.0) == pytest.approx(expected, abs=6e-4)


@pytest.mark.parametrize(("component", "factor"), [("u", 6.0), ("w", 1.5)])
def test_ground_spectrum_integrates_to_the_variance_of_the_model(component, factor):
    u_star = w.friction_velocity(25.0, 20.0)
    f = lambda n: float(w.ground_spectrum(component, np.array([n]), U=25.0, z=20.0)[0])  # noqa: E731
    assert log_integral(f) == pytest.approx(factor * u_star**2, rel=1e-5)


@pytest.mark.parametrize("component", ["u", "w"])
def test_von_karman_spectrum_integrates_to_sigma_squared(component):
    f = lambda n: float(  # noqa: E731
        w.ground_spectrum(component, np.array([n]), U=25.0, z=20.0, model="von_karman")[0]
    )
    expected = w.ground_variance(component, U=25.0, z=20.0, model="von_karman")
    # the published constants (70.8, 755.2, 283.2) are rounded: the integral is 0.99986 σ²
    assert log_integral(f) == pytest.approx(expected, rel=3e-4)


def test_simiu_two_branch_matches_the_single_form_below_f_02():
    n = np.array([0.01, 0.1, 0.2])  # f = n z / U <= 0.16
    a = w.ground_spectrum("u", n, U=25.0, z=20.0)
    b = w.ground_spectrum("u", n, U=25.0, z=20.0, model="simiu_two_branch")
    np.testing.assert_allclose(a, b, rtol=1e-14)


def test_running_spectra_match_the_reference_table():
    n = np.array([0.01, 0.1, 0.5, 1, 2, 5, 10])
    # physics §5 [computed], base case
    np.testing.assert_allclose(
        w.running_spectrum("u", n, **BASE),
        [147.2, 27.97, 4.514, 1.795, 0.6730, 0.1724, 0.05939],
        rtol=5e-3,
    )
    np.testing.assert_allclose(
        w.running_spectrum("w", n, **BASE),
        [10.20, 4.347, 1.478, 0.7701, 0.3548, 0.1070, 0.03873],
        rtol=5e-3,
    )
    np.testing.assert_allclose(
        w.ground_spectrum("u", n, U=25.0, z=20.0),
        [254.4, 30.49, 2.788, 0.9143, 0.2939, 0.06462, 0.02044],
        rtol=2e-3,
    )


@pytest.mark.parametrize("component", ["u", "w"])
def test_running_spectrum_preserves_the_variance(component):
    n = np.geomspace(1e-6, 1e4, 4001)
    s = w.running_spectrum(component, n, **BASE)
    variance = w.ground_variance(component, U=25.0, z=20.0)
    assert np.trapezoid(s, n) == pytest.approx(variance, rel=1e-2)


def test_running_spectrum_tends_to_the_ground_spectrum_as_v_goes_to_zero():
    n = np.array([0.02, 0.2, 2.0, 20.0])
    slow = w.running_spectrum("u", n, U=25.0, V=1e-3, z=20.0)
    np.testing.assert_allclose(slow, w.ground_spectrum("u", n, U=25.0, z=20.0), rtol=2e-3)


def test_running_shifts_energy_to_high_frequencies_as_v_rises():
    n = np.array([0.01, 5.0])
    s40, s80 = (w.running_spectrum("u", n, U=25.0, V=V, z=20.0) for V in (40.0, 80.0))
    assert s80[0] < s40[0] and s80[1] > s40[1]


def test_spectra_keep_the_shape_of_n():
    n = np.geomspace(0.1, 1, 6).reshape(2, 3)
    assert w.running_spectrum("u", n, **BASE).shape == (2, 3)
    assert w.ground_spectrum("w", n, U=25.0, z=20.0).shape == (2, 3)
