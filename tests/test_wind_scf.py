"""Spanwise correlation functions and buffeting-force spectra of the car (physics §7)."""

import numpy as np
import pytest
from scipy import integrate

import railwind.wind as w

from conftest import BASE

L = 25.0


def brute_force_scf(coherence, L):
    value, _ = integrate.quad(lambda d: (L - d) * coherence(d), 0.0, L, epsabs=1e-13, epsrel=1e-12)
    return 2.0 * value / L**2


@pytest.mark.parametrize("a", [1e-3, 0.05, 0.3, 2.0])
def test_exponential_closed_form_matches_brute_force(a):
    assert w.scf_exponential(a * L) == pytest.approx(
        brute_force_scf(lambda d: np.exp(-a * d), L), abs=1e-6
    )


def test_polynomial_closed_form_matches_brute_force():
    poly = w.fit_polynomial("u", U=25.0, V=60.0, z=20.0, x_max=20.0)
    for n in (0.3, 2.0, 15.0):
        # the closed form integrates the polynomial itself, before any clamping
        raw = lambda d: np.polynomial.polynomial.polyval(n * d / 25.0, poly.coefficients)  # noqa: B023, E731
        expected = brute_force_scf(raw, L)
        got = float(w.scf("u", n, **BASE, form="polynomial", x_max=20.0))
        assert got == pytest.approx(expected, abs=1e-6)


def test_exact_scfs_match_the_reference_table():
    n = np.array([0.1, 0.5, 1, 2, 5, 10, 20, 30])
    # physics §7.3 [computed], L = 25 m
    np.testing.assert_allclose(
        w.scf("u", n, **BASE, L=L),
        [0.991, 0.954, 0.904, 0.814, 0.627, 0.479, 0.361, 0.306],
        atol=0.01,
    )
    np.testing.assert_allclose(
        w.scf("w", n[:6], **BASE, L=L), [0.962, 0.900, 0.836, 0.732, 0.541, 0.401], atol=0.01
    )
    np.testing.assert_allclose(
        w.scf("u", n[:6], **BASE, L=L, form="ground"),
        [0.802, 0.413, 0.245, 0.133, 0.056, 0.028],
        atol=0.005,
    )


def test_exact_scf_quadrature_is_converged():
    n = np.array([0.5, 5.0, 30.0])
    coarse = w.scf("u", n, **BASE, nodes=24)
    fine = w.scf("u", n, **BASE, nodes=96)
    np.testing.assert_allclose(coarse, fine, atol=1e-4)


def test_cospectrum_scf_matches_the_reference_values():
    # physics §6.6: with the convective phase, 0.576 / 0.154 / 0.033 at 1 / 2 / 5 Hz
    got = w.scf("u", np.array([1.0, 2.0, 5.0]), **BASE, form="exact_cospectrum")
    np.testing.assert_allclose(got, [0.576, 0.154, 0.033], atol=0.01)


@pytest.mark.parametrize(
    ("U", "V", "expected"),
    [
        (25, 40, (0.895, 0.647)),
        (25, 50, (0.932, 0.746)),
        (25, 70, (0.967, 0.861)),
        (25, 80, (0.976, 0.894)),
        (20, 60, (0.964, 0.850)),
        (22.5, 60, (0.959, 0.832)),
        (27.5, 60, (0.948, 0.797)),
        (30, 60, (0.943, 0.781)),
    ],
)
def test_scfs_approach_one_as_v_rises_and_fall_as_u_rises(U, V, expected):
    got = w.scf("u", np.array([0.5, 2.0]), U=U, V=V, z=20.0, L=L)
    np.testing.assert_allclose(got, expected, atol=0.01)


def test_scfs_fall_with_frequency():
    n = np.geomspace(0.05, 30, 40)
    for component in ("u", "w"):
        assert np.all(np.diff(w.scf(component, n, **BASE)) < 0)


def test_fitted_forms_stay_close_to_the_exact_scf():
    n = np.linspace(0.1, 10, 25)
    exact = w.scf("u", n, **BASE)
    assert np.max(np.abs(w.scf("u", n, **BASE, form="polynomial") - exact)) < 0.02
    assert np.max(np.abs(w.scf("u", n, **BASE, form="exponential") - exact)) < 0.05


def test_side_force_variance_without_scf_matches_the_quasi_steady_estimate():
    # physics §16: σ ≈ ρ A C_y U σ_u ≈ 12 kN from u, plus the w term through C_y' − C_L.
    car = w.CarAerodynamics()
    n = np.geomspace(1e-5, 1e3, 3000)
    s = w.car_force_spectra(n, **BASE, car=car, scf=False)
    g_u, g_w = w.buffeting_gains(car, 25.0)["side"]
    expected = g_u**2 * np.trapezoid(s["S_uM"], n) + g_w**2 * np.trapezoid(s["S_wM"], n)
    assert np.trapezoid(s["side"], n) == pytest.approx(expected, rel=1e-12)
    sigma_u_only = (
        car.air_density * car.area * car.side * 25.0 * np.sqrt(6) * w.friction_velocity(25.0, 20.0)
    )
    assert sigma_u_only == pytest.approx(12e3, rel=0.05)
    assert np.sqrt(np.trapezoid(s["side"], n)) == pytest.approx(
        np.hypot(sigma_u_only, g_w * np.sqrt(1.5) * w.friction_velocity(25.0, 20.0)), rel=0.02
    )


def test_scf_lowers_every_force_spectrum():
    n = np.geomspace(0.1, 10, 12)
    with_scf = w.car_force_spectra(n, **BASE)
    without = w.car_force_spectra(n, **BASE, scf=False)
    for name in ("side", "lift", "roll"):
        assert np.all(with_scf[name] < without[name])
    np.testing.assert_allclose(without["side"] * 0 + 1, without["J_u2"])


def test_body_axes_drop_the_cross_terms():
    car = w.CarAerodynamics()
    gains = w.buffeting_gains(car, 25.0, axes="body")
    assert gains["side"][1] == 0.0 and gains["lift"][1] == 0.0
    n = np.array([1.0])
    s = w.car_force_spectra(n, **BASE, axes="body")
    assert s["lift"][0] == pytest.approx(
        gains["lift"][0] ** 2 * s["S_uM"][0] * s["J_u2"][0], rel=1e-12
    )


def test_admittance_multiplies_the_spectra():
    n = np.array([0.5, 2.0])
    base = w.car_force_spectra(n, **BASE)
    half = w.car_force_spectra(n, **BASE, admittance=np.array([0.5, 0.5]))
    np.testing.assert_allclose(half["roll"], 0.5 * base["roll"], rtol=1e-12)
