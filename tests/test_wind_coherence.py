"""Coherence relative to the running vehicle (physics §6): the co-spectrum and magnitude forms,
the fitted forms, and the names."""

import numpy as np
import pytest

import railwind.wind as w
from railwind import ConfigError
from railwind.wind.coherence import FORMS

from conftest import BASE

DX = 25.0 / 3.0
X_TABLE = np.array([0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 30])


def test_magnitude_coherence_matches_the_reference_table():
    n = X_TABLE * BASE["U"] / DX
    # physics §6.5 [computed], Δ = L/3
    u = [0.9762, 0.9491, 0.8612, 0.7227, 0.5174, 0.2825, 0.2045, 0.1547, 0.1322]
    v = [0.9351, 0.8941, 0.7824, 0.6272, 0.4147, 0.1879, 0.1312, 0.1041, 0.0930]
    mag = dict(BASE, form="magnitude")
    np.testing.assert_allclose(w.running_coherence("u", n, DX, **mag), u, atol=0.01)
    np.testing.assert_allclose(w.running_coherence("w", n, DX, **mag), v, atol=0.01)


def test_cospectrum_coherence_is_the_default_and_matches_the_reference_table():
    n = X_TABLE * BASE["U"] / DX
    # physics §6.5 [computed], Δ = L/3
    u = [0.9492, 0.8427, 0.2993, -0.5636, 0.1585, 0.2618, 0.1114, -0.0740, -0.1322]
    v = [0.9125, 0.8048, 0.3115, -0.4532, 0.0736, 0.1823, 0.0784, -0.0470, -0.0930]
    np.testing.assert_allclose(w.running_coherence("u", n, DX, **BASE), u, atol=1e-3)
    np.testing.assert_allclose(w.running_coherence("w", n, DX, **BASE), v, atol=1e-3)
    np.testing.assert_array_equal(
        w.running_coherence("u", n, DX, **BASE),
        w.running_coherence("u", n, DX, **BASE, form="cospectrum"),
    )


def test_exact_coherence_parts_are_the_real_part_and_the_magnitude_of_the_cross_spectrum():
    n, dx = np.array([0.3, 2.0, 7.0]), np.array([0.0, 4.0, 12.5])
    s_m, s_ab = w.running_cross_spectrum("u", n, dx, **BASE)
    np.testing.assert_allclose(
        w.exact_coherence("u", n, dx, **BASE), s_ab.real / s_m[:, None], rtol=1e-14
    )
    np.testing.assert_allclose(
        w.exact_coherence("u", n, dx, **BASE, part="magnitude"),
        np.abs(s_ab) / s_m[:, None],
        rtol=1e-14,
    )
    with pytest.raises(ConfigError, match="part"):
        w.exact_coherence("u", n, dx, **BASE, part="phase")


@pytest.mark.parametrize("component", ["u", "w"])
def test_magnitude_is_monotone_in_reduced_frequency_and_above_the_ground(component):
    x = np.linspace(0.02, 20, 120)
    coh = w.running_coherence(component, x * 25.0 / DX, DX, **BASE, form="magnitude")
    assert np.all(np.diff(coh) < 0)
    assert np.all(coh > np.exp(-7.0 * x))


@pytest.mark.parametrize("component", ["u", "w"])
def test_coherence_rises_towards_one_as_the_vehicle_speeds_up(component):
    speeds = [20.0, 40.0, 80.0, 160.0, 2000.0]
    coh = [
        float(w.running_coherence(component, 2.0, DX, U=25.0, V=V, z=20.0, form="magnitude"))
        for V in speeds
    ]
    assert np.all(np.diff(coh) > 0)
    assert coh[-1] > 0.9
    # the convective phase 2πnΔ/V vanishes too, so the co-spectrum joins the magnitude
    co = float(w.running_coherence(component, 2.0, DX, U=25.0, V=2000.0, z=20.0))
    assert co == pytest.approx(coh[-1], abs=0.01)


def test_alpha0_fitted_to_the_magnitude_matches_the_reference_table():
    # physics §6.2 [computed]: Δ = L/2, fitted on x in [0.05, 5]
    cases = {(25, 40): 0.490, (25, 50): 0.390, (25, 60): 0.306, (25, 70): 0.239, (25, 80): 0.188}
    cases |= {(30, 60): 0.390, (20, 60): 0.212}
    for (U, V), alpha0 in cases.items():
        got = w.fit_alpha0("u", U=U, V=V, z=20.0, fit="magnitude")
        assert got == pytest.approx(alpha0, abs=0.01)


def test_alpha0_fitted_to_the_cospectrum_scf_matches_the_reference_table():
    # physics §6.2 [computed]: J² over L = 25 m, fitted on y = nL/U in [0.1, 10]
    cases = {(25, 40): 4.869, (25, 50): 4.167, (25, 60): 3.609, (25, 70): 3.161, (25, 80): 2.798}
    cases |= {(30, 60): 4.167, (20, 60): 2.970}
    for (U, V), alpha0 in cases.items():
        assert w.fit_alpha0("u", U=U, V=V, z=20.0) == pytest.approx(alpha0, abs=0.005)


@pytest.mark.parametrize(("component", "bound"), [("u", 0.03), ("w", 0.02)])
def test_polynomial_refit_to_the_magnitude_stays_within_tolerance(component, bound):
    poly = w.fit_polynomial(component, U=25.0, V=60.0, z=20.0, x_max=30.0, fit="magnitude")
    assert len(poly.coefficients) == 9
    assert poly.fit == "magnitude"
    assert poly.max_error < bound
    x = np.linspace(0, 30, 97)
    exact = w.running_coherence(component, x * 25.0 / DX, DX, **BASE, form="magnitude")
    assert np.max(np.abs(poly(x) - exact)) < bound


def test_polynomial_is_never_extrapolated():
    for fit in ("cospectrum", "magnitude"):
        poly = w.fit_polynomial("u", U=25.0, V=60.0, z=20.0, x_max=10.0, fit=fit)
        with pytest.raises(ValueError, match="x_max"):
            poly(np.array([10.5]))


def test_cospectrum_form_oscillates_with_the_convective_delay():
    # Re S_AB carries cos(2πnΔ/V): it goes negative where the magnitude form stays positive.
    n = np.linspace(0.5, 8, 60)
    co = w.running_coherence("u", n, 12.5, form="cospectrum", **BASE)
    mag = w.running_coherence("u", n, 12.5, form="magnitude", **BASE)
    assert co.min() < -0.05 and mag.min() > 0
    assert np.all(np.abs(co) <= mag + 1e-12)


def test_coherence_broadcasts_n_against_dx():
    n = np.array([[0.5], [1.0], [2.0]])
    dx = np.array([1.0, 5.0, 10.0, 20.0])
    for form in FORMS:
        for fit in ("cospectrum", "magnitude"):
            got = w.running_coherence("u", n, dx, form=form, fit=fit, **BASE)
            assert got.shape == (3, 4)


@pytest.mark.parametrize(("old", "new"), [("exact", "'magnitude'"), ("exact_cospectrum", "")])
def test_old_form_names_are_rejected_naming_the_replacement(old, new):
    with pytest.raises(ConfigError, match=f"form '{old}' was renamed: use {new}") as error:
        w.running_coherence("u", 1.0, 5.0, form=old, **BASE)
    assert "'cospectrum' (Re S_AB/S_M, the default)" in str(error.value)


def test_fit_settings_of_the_other_fit_are_rejected():
    with pytest.raises(ConfigError, match="dx_ref"):
        w.fit_alpha0("u", **BASE, dx_ref=5.0)
    with pytest.raises(ConfigError, match="y_range"):
        w.fit_alpha0("u", **BASE, fit="magnitude", y_range=(0.1, 5.0))
    with pytest.raises(ConfigError, match="unknown fit"):
        w.running_coherence("u", 1.0, 5.0, form="exponential", fit="ln", **BASE)
