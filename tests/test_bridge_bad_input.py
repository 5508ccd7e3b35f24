"""Bad input to the bridge API: each raises ConfigError (a ValueError) naming the field."""

import pytest

import railwind
import railwind.bridge as rb


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"spans": 0}, "spans"),
        ({"spans": -2}, "spans"),
        ({"span_length": 0.0}, "span_length"),
        ({"span_length": -32.0}, "span_length"),
        ({"E": -1.0}, "E"),
        ({"I_vertical": 0.0}, "I_vertical"),
        ({"mass_per_length": float("nan")}, "mass_per_length"),
        ({"J_torsion": -5.0}, "J_torsion"),
        ({"damping_ratio": -0.01}, "damping_ratio"),
        ({"pier_stiffness": (1e9, -1.0)}, "pier_stiffness.lateral"),
    ],
)
def test_non_physical_parameters_are_named(kwargs, name):
    with pytest.raises(railwind.ConfigError, match=rf"\b{name}\b"):
        rb.Bridge(**kwargs)


def test_cutoff_below_the_first_mode_is_named():
    with pytest.raises(railwind.ConfigError, match="cutoff_hz"):
        rb.Bridge(spans=1, cutoff_hz=2.0).modes()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"dt": 0.0}, "dt"),
        ({"dt": -1e-3}, "dt"),
        ({"speed": 0.0}, "speed"),
        ({"duration": -1.0}, "duration"),
        ({"loads": [float("nan")]}, "loads"),
        ({"loads": [1.0, 2.0]}, "axle_offsets"),
        ({"rho_inf": 1.5}, "rho_inf"),
        ({"span": 3}, "span"),
    ],
)
def test_bad_run_arguments_are_named(kwargs, name):
    args = {"loads": [1e5], "speed": 50.0, "dt": 1e-3, "duration": 0.01} | kwargs
    with pytest.raises(railwind.ConfigError, match=name):
        rb.moving_load_response(rb.Bridge(spans=1), **args)


def test_unknown_config_key_is_named():
    with pytest.raises(railwind.ConfigError, match="span_lenght"):
        rb.Bridge.from_config({"span_lenght": 32.0})
