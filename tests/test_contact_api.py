"""The contact API: profiles, Hertz, Kalker coefficients and creep forces against closed
forms and the reference values of physics §14."""

import numpy as np
import pytest

from railwind import contact


def test_packaged_and_generated_profiles_have_their_defining_features():
    w, r = contact.Profile.s1002(), contact.Profile.uic60()
    assert w.kind == "wheel" and r.kind == "rail" and r.inclination == pytest.approx(1 / 40)
    assert np.all(np.diff(w.y) > 0) and w.z.max() == pytest.approx(0.028, abs=1e-4)  # flange
    lma, n60 = contact.Profile.lma(), contact.Profile.rail_60n()
    assert lma.z.max() == pytest.approx(0.028, abs=1e-6)  # flange height 28.000 mm
    assert n60.z[np.argmin(np.abs(n60.y))] == pytest.approx(0.0, abs=1e-12)


def test_hertz_sphere_limit():
    N, R, E, nu = 10e3, 0.46, 2.06e11, 0.3
    h = contact.hertz(N, 0.5 / R, 0.5 / R, E=E, nu=nu)
    a = (3 * N * R / (4 * E / (2 * (1 - nu**2)))) ** (1 / 3)
    assert h["a"] == pytest.approx(a, rel=1e-12) and h["b"] == pytest.approx(a, rel=1e-12)
    assert h["approach"] == pytest.approx(a * a / R, rel=1e-12)


def test_kalker_coefficients_at_a_node():
    assert contact.kalker_coefficients(1.0, 0.25) == pytest.approx((4.12, 3.67, 1.47))


def test_creep_laws_agree_at_small_creepage_and_saturate():
    a, b, N = 6e-3, 12e-3, 70e3
    small = {law: contact.creep_forces(a, b, N, xi_x=1e-5, law=law) for law in contact.creep.LAWS}
    assert small["fastsim"]["fx"] == pytest.approx(small["linear"]["fx"], rel=0.05)
    assert small["shen_hedrick_elkins"]["fx"] == pytest.approx(small["linear"]["fx"], rel=5e-3)
    big = contact.creep_forces(a, b, N, xi_x=0.05, xi_y=0.02, law="fastsim", mu=0.3)
    assert np.hypot(big["fx"], big["fy"]) == pytest.approx(0.3 * N, rel=3e-3)
