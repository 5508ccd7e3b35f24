"""The indices of physics §15 against closed forms and against numpy on the same arrays."""

import doctest

import numpy as np
import pytest

import railwind.indices as ix
from railwind import ConfigError

FS = 400.0


def _sine(amplitude, f, duration=20.0, fs=FS):
    t = np.arange(0.0, duration, 1.0 / fs)
    return amplitude * np.sin(2 * np.pi * f * t + 0.3)


@pytest.mark.parametrize(
    ("direction", "f", "weight"),
    [
        ("lateral", 2.0, 0.8 * 2.0**2),
        ("lateral", 10.0, 650.0 / 10.0**2),
        ("lateral", 30.0, 1.0),
        ("vertical", 1.4, 0.325 * 1.4**2),
        ("vertical", 8.0, 400.0 / 8.0**2),
        ("vertical", 25.0, 1.0),
    ],
)
def test_sperling_of_a_sinusoid_is_the_closed_form(direction, f, weight):
    # A sine on an FFT line puts its whole amplitude A on that line: W = 3.57 (A³F(f)/f)^0.1.
    amplitude = 0.4
    expected = 3.57 * (amplitude**3 * weight / f) ** 0.1
    w = ix.sperling(_sine(amplitude, f), fs=FS, direction=direction)
    assert w == pytest.approx(expected, rel=1e-9)


def test_sperling_lines_add_in_the_tenth_power():
    a, b = _sine(0.3, 1.0), _sine(0.2, 12.0)
    wa = ix.sperling(a, fs=FS, direction="vertical")
    wb = ix.sperling(b, fs=FS, direction="vertical")
    wab = ix.sperling(a + b, fs=FS, direction="vertical")
    assert wab == pytest.approx((wa**10 + wb**10) ** 0.1, rel=1e-9)


def test_sperling_ignores_lines_outside_the_band_and_the_mean():
    quiet = ix.sperling(_sine(1.0, 0.2) + 5.0 + _sine(1e-6, 3.0), fs=FS, direction="lateral")
    assert quiet == pytest.approx(3.57 * (1e-18 * 0.8 * 9.0 / 3.0) ** 0.1, rel=0.05)


def test_sperling_segments_split_the_record():
    seg = ix.sperling_segments(_sine(0.3, 2.0, duration=21.0), fs=FS, direction="lateral")
    assert seg.shape == (4,)  # 21 s holds four full 5 s segments
    assert np.ptp(seg) < 1e-9
    long = ix.sperling_segments(_sine(0.3, 2.0), fs=FS, direction="lateral", segment=20.0)
    assert long[0] == pytest.approx(seg[0], rel=1e-9)


def test_sperling_grade_follows_the_limits():
    assert [ix.sperling_grade(w) for w in (2.0, 2.6, 2.8, 3.2)] == [
        "excellent",
        "good",
        "acceptable",
        "unacceptable",
    ]


def test_rms_and_peak_match_numpy():
    x = np.random.default_rng(4).normal(1.0, 2.0, 5000)
    assert ix.rms(x) == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-12)
    assert ix.rms(x, remove_mean=True) == pytest.approx(np.std(x), rel=1e-12)
    assert ix.peak(x) == np.max(np.abs(x))


def test_derailment_coefficient_and_its_floor():
    q = np.array([10e3, 20e3, 5e3])
    p = np.array([80e3, 40e3, 0.0])
    np.testing.assert_allclose(ix.derailment_coefficient(q, p), [0.125, 0.5, 5.0])


def test_a_wheel_off_the_rail_unloads_fully():
    # one wheel lifted, then both: the rate is 1 in each, never an error
    np.testing.assert_allclose(ix.wheel_load_reduction([0.0, 0.0], [50e3, 0.0]), [1.0, 1.0])


def test_wheel_load_reduction_both_forms():
    left, right = np.array([80e3, 60e3]), np.array([80e3, 100e3])
    np.testing.assert_allclose(ix.wheel_load_reduction(left, right), [0.0, 0.25])
    np.testing.assert_allclose(ix.wheel_load_reduction(left, right, static=80e3), [0.0, 0.25])


def test_relative_error_and_limits():
    assert ix.relative_error(1.406, 1.0) == pytest.approx(40.6)
    assert ix.relative_error(1.406, 1.0, reference="noscf") == pytest.approx(40.6 / 1.406)
    assert ix.wheelset_lateral_force_limit(170e3) == pytest.approx(10e3 + 170e3 / 3)
    verdict = ix.assess({"derailment_coefficient": 0.3, "carbody_lateral_acc": 1.2})
    assert verdict["derailment_coefficient"]["pass"] and not verdict["carbody_lateral_acc"]["pass"]


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: ix.sperling(np.ones(10), fs=-1.0, direction="lateral"), "fs"),
        (lambda: ix.sperling([0.0, np.nan, 1.0], fs=10.0, direction="lateral"), "acc"),
        (lambda: ix.sperling(np.ones(100), fs=10.0, direction="sideways"), "direction"),
        (lambda: ix.sperling(np.ones(100), fs=10.0, direction="lateral", segment=60), "segment"),
        (lambda: ix.derailment_coefficient([1.0, 2.0], [1.0]), "Q"),
        (lambda: ix.wheel_load_reduction([-1.0], [0.0]), "P_left"),
        (lambda: ix.assess({"comfort": 1.0}), "comfort"),
    ],
)
def test_bad_index_input_is_rejected_by_name(call, name):
    with pytest.raises(ConfigError, match=name):
        call()


def test_module_example_runs():
    failures, _ = doctest.testmod(ix)
    assert failures == 0
