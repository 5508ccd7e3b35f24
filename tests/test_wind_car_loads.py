"""Wind loads on the running car: mean loads of the cosine rule, buffeting variance against the
synthesized target, the SCF reducing it, shared phases, and the moment transfer to the CG."""

import numpy as np
import pytest

import railwind.wind as w
from railwind import ConfigError

from conftest import BASE

CASE = dict(U=BASE["U"], V=BASE["V"], z=BASE["z"], dt_w=0.05, duration=300.0, seed=11)


@pytest.fixture(scope="module")
def loads():
    return {scf: w.car_wind_loads(**CASE, scf=scf) for scf in (True, False)}


def test_mean_loads_follow_the_cosine_rule(loads):
    car = w.CarAerodynamics()
    q = 0.5 * car.air_density * BASE["U"] ** 2 * car.area
    assert q * car.side == pytest.approx(37.2e3, rel=0.01)  # physics §16: F̄_y ≈ 37 kN
    mean = w.static_loads(car, BASE["U"])
    for name in ("side", "lift", "roll"):
        # the synthesized processes have zero mean over their period: exact to round-off
        assert loads[False][name].mean() == pytest.approx(mean[name], rel=0.02)


def test_buffeting_is_the_quasi_steady_combination_of_the_targeted_processes(loads):
    processes = w.car_load_processes(**CASE, scf=False)
    dn = processes["n"][1] - processes["n"][0]
    for comp in ("u", "w"):
        # over the synthesis period the sample variance is the line sum exactly (no Nyquist line)
        target = np.sum(processes[f"psd_{comp}"]) * dn
        assert np.var(loads[False][comp]) == pytest.approx(target, rel=1e-6)
    car, u, v = w.CarAerodynamics(), loads[False]["u"], loads[False]["w"]
    mean = w.static_loads(car, BASE["U"])
    for name, (g_u, g_w) in w.buffeting_gains(car, BASE["U"]).items():
        expected = mean[name] + g_u * u + g_w * v
        np.testing.assert_allclose(loads[False][name], expected, rtol=1e-12)
    # ũ and w̃ are independent: the target variance holds within their chance covariance
    target = w.car_wind_load_variance(processes, U=BASE["U"])
    assert np.var(loads[False]["side"]) == pytest.approx(target["side"], rel=0.1)
    # physics §16 order of magnitude: std of the side force without SCF ≈ ρ A C_y U σ_u ≈ 12 kN
    assert 8e3 < np.std(loads[False]["side"]) < 16e3


def test_scf_reduces_buffeting_with_the_same_phases(loads):
    with_scf, without = loads[True]["side"], loads[False]["side"]
    assert np.std(with_scf) < np.std(without)
    # same phases: the low-frequency content (J² ≈ 1) is shared, so the records correlate
    assert np.corrcoef(with_scf, without)[0, 1] > 0.9


def test_rolling_moment_is_carried_to_the_cg():
    ref = w.car_wind_loads(**CASE, scf=False)
    cg = w.car_wind_loads(**CASE, scf=False, reference_height=0.0, cg_height=1.75)
    np.testing.assert_allclose(cg["roll"], ref["roll"] - 1.75 * ref["side"], rtol=1e-12)


def test_bad_car_load_input_is_rejected_by_name():
    with pytest.raises(ConfigError, match="V"):
        w.car_wind_loads(**{**CASE, "V": -1.0})
    with pytest.raises(ConfigError, match="axes"):
        w.car_wind_loads(**CASE, axes="stability")


def test_form_and_fit_reach_the_load_spectra():
    args = dict(U=25.0, V=60.0, z=20.0, dt_w=0.05, duration=60.0, seed=1)
    default = w.car_load_processes(**args)
    n = default["n"][::97]
    for form, fit in [("magnitude", "cospectrum"), ("exponential", "magnitude")]:
        other = w.car_load_processes(**args, form=form, fit=fit)
        ratio = np.interp(n, other["n"], other["psd_u"]) / np.interp(
            n, default["n"], default["psd_u"]
        )
        expected = w.scf("u", n, U=25.0, V=60.0, z=20.0, form=form, fit=fit) / w.scf(
            "u", n, U=25.0, V=60.0, z=20.0
        )
        np.testing.assert_allclose(ratio, expected, rtol=0.02)
        assert expected.max() > 2.0  # the forms differ far beyond the interpolation error
    with pytest.raises(ConfigError, match="form 'exact' was renamed"):
        w.car_wind_loads(**CASE, form="exact")
