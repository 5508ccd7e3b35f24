"""Bad input to the track irregularities: each raises ConfigError naming the argument; the seed
and the wavelength band take the scenario's ranges; valid edge values pass."""

import numpy as np
import pytest

import railwind
from railwind import track as tr

INF, NAN = float("inf"), float("nan")


def named(name: str) -> str:
    return rf"(?<![\w.]){name}(?!\w)"


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"seed": 1.9}, "seed"),
        ({"seed": 2.0}, "seed"),
        ({"seed": -1}, "seed"),
        ({"seed": True}, "seed"),
        ({"seed": 2**64}, "seed"),
        ({"x_start": NAN}, "x_start"),
        ({"x_end": INF}, "x_end"),
        ({"x_end": -10.0}, "x_end"),
        ({"lambda_min": 0.0}, "lambda_min"),
        ({"lambda_max": INF}, "lambda_max"),
        ({"lambda_min": 50.0, "lambda_max": 10.0}, "lambda_max"),
        ({"level": "medium"}, "level"),
        ({"dx": 0.0}, "dx"),
        ({"dx": NAN}, "dx"),
        ({"dx": 0.6}, "dx"),  # above lambda_min / 2 the shortest wavelengths alias
        ({"period": -5.0}, "period"),
        ({"period": INF}, "period"),
    ],
)
def test_bad_irregularity_arguments_are_named(kwargs, name):
    args = {"x_start": 0.0, "x_end": 50.0, "seed": 1} | kwargs
    with pytest.raises(railwind.ConfigError, match=named(name)):
        tr.irregularities(args.pop("x_start"), args.pop("x_end"), **args)


@pytest.mark.parametrize("seed", [np.int64(3), np.uint64(3), np.int16(3)])
def test_numpy_integer_seeds_give_the_same_track(seed):
    a = tr.irregularities(0.0, 50.0, seed=seed)
    b = tr.irregularities(0.0, 50.0, seed=3)
    np.testing.assert_array_equal(a.left_vertical, b.left_vertical)


def test_the_band_edges_are_valid():
    # dx at its limit, lambda_min / 2; the largest seed
    irr = tr.irregularities(0.0, 50.0, seed=2**64 - 1, lambda_min=2.0, dx=1.0)
    assert np.all(np.isfinite(irr.left_vertical))


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda irr: irr.at([0.0, NAN]), r"x\[1\]"),
        (lambda irr: irr.components(b=0.0), "b"),
        (lambda irr: irr.components(b=INF), "b"),
    ],
)
def test_bad_evaluation_arguments_are_named(call, name):
    irr = tr.irregularities(0.0, 50.0, seed=1)
    with pytest.raises(railwind.ConfigError, match=named(name)):
        call(irr)
