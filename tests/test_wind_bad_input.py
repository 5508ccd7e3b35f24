"""Bad input to the wind API: each raises ConfigError (a ValueError) naming the argument."""

import numpy as np
import pytest

import railwind
import railwind.wind as w

from conftest import BASE

N = np.array([0.1, 1.0])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"U": -1.0}, "U"),
        ({"U": float("nan")}, "U"),
        ({"V": 0.0}, "V"),
        ({"V": float("inf")}, "V"),
        ({"z": -5.0}, "z"),
        ({"z": 0.04}, "z"),  # below z0 = 0.05 m of terrain B
        ({"L": 0.0}, "L"),
        ({"C": -7.0}, "C"),
    ],
)
def test_non_physical_scalars_are_rejected_by_name(kwargs, name):
    args = BASE | {"L": 25.0} | kwargs
    with pytest.raises(railwind.ConfigError, match=rf"\b{name}\b"):
        w.scf("u", N, **args)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: w.ground_spectrum("v", N, U=25.0, z=20.0), "component"),
        (lambda: w.ground_spectrum("u", N, U=25.0, z=20.0, terrain="E"), "terrain"),
        (lambda: w.ground_spectrum("u", N, U=25.0, z=20.0, model="karman"), "model"),
        (lambda: w.ground_spectrum("w", N, U=25.0, z=20.0, model="simiu"), "simiu"),
        (lambda: w.scf("u", N, **BASE, form="cubic"), "form"),
        (lambda: w.car_force_spectra(N, **BASE, axes="stability"), "axes"),
    ],
)
def test_unknown_names_are_rejected(call, name):
    with pytest.raises(railwind.ConfigError, match=name):
        call()


def test_nan_or_negative_frequencies_are_rejected_with_their_index():
    with pytest.raises(railwind.ConfigError, match=r"n\[1\] = nan"):
        w.running_spectrum("u", [0.1, np.nan], **BASE)
    with pytest.raises(railwind.ConfigError, match=r"n\[0\] = -1"):
        w.ground_spectrum("u", [-1.0], U=25.0, z=20.0)


def test_mismatched_shapes_are_rejected():
    with pytest.raises(railwind.ConfigError, match="broadcast"):
        w.running_coherence("u", np.ones(3), np.ones(4), **BASE)


def test_config_errors_are_value_errors():
    assert issubclass(railwind.ConfigError, ValueError)
    assert issubclass(railwind.ConfigError, railwind.RailwindError)
