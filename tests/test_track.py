"""Track irregularities: periodogram against the German spectrum in three bands, same seed
same track, measured CSV files and their bad input."""

import numpy as np
import pytest

import railwind
import railwind.track as rt


def band_power(y, dx, w_lo, w_hi):
    spec = np.fft.rfft(y)
    w = 2 * np.pi * np.fft.rfftfreq(y.size, dx)
    sel = (w >= w_lo) & (w < w_hi) & (w > 0)
    return float((2 * np.abs(spec[sel]) ** 2 / y.size**2).sum())


@pytest.mark.parametrize("level", ["low", "high"])
def test_sample_psd_matches_the_spectrum_in_three_bands(level):
    dx, length = 0.125, 2000.0
    irr = rt.irregularities(0.0, length - dx, seed=3, level=level, dx=dx, period=length)
    comps = irr.components()
    for name in rt.COMPONENTS:
        for lam_hi, lam_lo in ((80.0, 25.0), (25.0, 5.0), (5.0, 1.0)):
            w_lo, w_hi = 2 * np.pi / lam_hi, 2 * np.pi / lam_lo
            grid = np.linspace(w_lo, w_hi, 20001)
            target = np.trapezoid(rt.psd(name, grid, level=level), grid)
            assert band_power(comps[name], dx, w_lo, w_hi) == pytest.approx(target, rel=0.10)


def test_same_seed_same_track():
    a = rt.irregularities(0.0, 300.0, seed=9)
    b = rt.irregularities(0.0, 300.0, seed=9)
    c = rt.irregularities(0.0, 300.0, seed=10)
    np.testing.assert_array_equal(a.left_vertical, b.left_vertical)
    assert not np.array_equal(a.left_vertical, c.left_vertical)


def test_measured_csv_round_trip_and_derivative(tmp_path):
    x = np.linspace(0.0, 10.0, 41)
    cols = [np.sin(x), np.cos(x), 0.1 * x, -0.1 * x]
    path = tmp_path / "irr.csv"
    np.savetxt(
        path,
        np.column_stack([x, *cols]),
        delimiter=",",
        header=",".join(["x", *rt.RAILS]),
        comments="",
    )
    irr = rt.read_csv(path)
    at = irr.at([2.0, 50.0])
    assert at["left_vertical"][0] == pytest.approx(np.sin(2.0), abs=1e-4)
    # Centred-difference slopes on a 0.25 m grid: error ≈ h²/6·|f‴| ≈ 4e-3.
    assert at["d_left_vertical"][0] == pytest.approx(np.cos(2.0), abs=5e-3)
    assert at["left_vertical"][1] == 0.0  # perfect track outside the table


@pytest.mark.parametrize(
    ("row", "match"),
    [
        ("1.0,0,0,0,0", r"\bx\b.*increasing"),
        ("3.0,0,nan,0,0", "right_vertical"),
    ],
)
def test_bad_measured_files_are_named(tmp_path, row, match):
    path = tmp_path / "bad.csv"
    path.write_text(
        "x,left_vertical,right_vertical,left_lateral,right_lateral\n0,0,0,0,0\n1,0,0,0,0\n"
        + row
        + "\n"
    )
    with pytest.raises(railwind.ConfigError, match=match):
        rt.read_csv(path)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"lambda_min": 0.0}, "lambda_min"),
        ({"lambda_min": 90.0}, "lambda_max"),
        ({"level": "medium"}, "level"),
        ({"dx": -0.1}, "dx"),
    ],
)
def test_bad_generation_arguments_are_named(kwargs, match):
    with pytest.raises(railwind.ConfigError, match=match):
        rt.irregularities(0.0, 100.0, seed=1, **kwargs)
