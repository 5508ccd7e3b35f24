"""Bad input to the bridge API: each raises ConfigError (a ValueError) naming the argument, with
the scenario's ranges for the parameters it also holds; valid edge values pass."""

import numpy as np
import pytest

import railwind
import railwind.bridge as rb

INF, NAN = float("inf"), float("nan")


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"spans": 0}, "spans"),
        ({"spans": -2}, "spans"),
        ({"span_length": 0.0}, "span_length"),
        ({"span_length": -32.0}, "span_length"),
        ({"E": -1.0}, "E"),
        ({"I_vertical": 0.0}, "I_vertical"),
        ({"mass_per_length": NAN}, "mass_per_length"),
        ({"J_torsion": -5.0}, "J_torsion"),
        ({"damping_ratio": -0.01}, "damping_ratio"),
        ({"pier_stiffness": (1e9, -1.0)}, "pier_stiffness.lateral"),
        # the scenario caps the damping ratio below 1, and so does the API
        ({"damping_ratio": 5.0}, "damping_ratio"),
        ({"damping_ratio": 1.0}, "damping_ratio"),
        ({"elements_per_span": 1}, "elements_per_span"),
        # finite numbers only
        ({"span_length": INF}, "span_length"),
        ({"E": INF}, "E"),
        ({"G": NAN}, "G"),
        ({"cutoff_hz": INF}, "cutoff_hz"),
        ({"track_offset": INF}, "track_offset"),
        ({"rail_height": NAN}, "rail_height"),
        ({"polar_mass_per_length": INF}, "polar_mass_per_length"),
        ({"rayleigh_frequencies": (1.0, INF)}, "rayleigh_frequencies.f2"),
        ({"rayleigh_frequencies": (1.0, 2.0, 3.0)}, "rayleigh_frequencies"),
        ({"pier_stiffness": 1e9}, "pier_stiffness"),
        # integers that are integers
        ({"spans": 2.0}, "spans"),
        ({"spans": 1.9}, "spans"),
        ({"spans": True}, "spans"),
        ({"elements_per_span": "8"}, "elements_per_span"),
        ({"damping_ratio": True}, "damping_ratio"),
        ({"E": "3.45e10"}, "E"),
    ],
)
def test_non_physical_parameters_are_named(kwargs, name):
    with pytest.raises(railwind.ConfigError, match=rf"(?<![\w.]){name}(?!\w)"):
        rb.Bridge(**kwargs)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"spans": np.int64(2)},
        {"spans": np.uint8(1), "elements_per_span": np.int32(2)},
        {"damping_ratio": 0.0},
        {"damping_ratio": 0.999},
        {"damping_ratio": np.float32(0.02)},
        {"rayleigh_frequencies": [1.0, 5.0]},
    ],
)
def test_valid_edge_parameters_are_accepted(kwargs):
    b = rb.Bridge(**kwargs)
    for name, value in kwargs.items():
        got = getattr(b, name)
        assert np.allclose(got, value)
    assert type(b.resolved()["spans"]) is int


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
        # negative integers are named before they reach the core (no OverflowError)
        ({"span": -1}, "span"),
        ({"max_iterations": -1}, "max_iterations"),
        ({"max_iterations": 0}, "max_iterations"),
        ({"max_iterations": 20.0}, "max_iterations"),
        ({"span": 0.0}, "span"),
        # finite numbers, ranges of the solver section
        ({"speed": INF}, "speed"),
        ({"dt": NAN}, "dt"),
        ({"duration": INF}, "duration"),
        ({"x0": INF}, "x0"),
        ({"rel_tol": 1.0}, "rel_tol"),
        ({"rel_tol": 0.0}, "rel_tol"),
        ({"rho_inf": NAN}, "rho_inf"),
        ({"axle_offsets": [INF]}, "axle_offsets"),
        # a run shorter than one step was run as one step
        ({"duration": 1e-4}, "duration"),
    ],
)
def test_bad_run_arguments_are_named(kwargs, name):
    args = {"loads": [1e5], "speed": 50.0, "dt": 1e-3, "duration": 0.01} | kwargs
    with pytest.raises(railwind.ConfigError, match=rf"(?<![\w.]){name}(?!\w)"):
        rb.moving_load_response(rb.Bridge(spans=1), **args)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"mass": INF}, "mass"),
        ({"stiffness": NAN}, "stiffness"),
        ({"damping": -1.0}, "damping"),
        ({"damping": INF}, "damping"),
        ({"unsprung_mass": 0.0}, "unsprung_mass"),
    ],
)
def test_bad_sprung_mass_arguments_are_named(kwargs, name):
    args = {"mass": 4e4, "stiffness": 1e6, "speed": 50.0, "dt": 1e-3, "duration": 0.01}
    with pytest.raises(railwind.ConfigError, match=rf"(?<![\w.]){name}(?!\w)"):
        rb.moving_sprung_mass_response(rb.Bridge(spans=1), **(args | kwargs))


def test_a_bridge_that_is_not_a_bridge_is_named():
    with pytest.raises(railwind.ConfigError, match="bridge"):
        rb.moving_load_response({"spans": 1}, loads=[1e5], speed=50.0, dt=1e-3, duration=0.01)


def test_numpy_integers_are_valid_run_arguments():
    bridge = rb.Bridge(spans=1)
    args = {"loads": [1e5], "speed": 50.0, "dt": 1e-3, "duration": 0.01}
    plain = rb.moving_load_response(bridge, **args, span=0, max_iterations=20)
    numpy = rb.moving_load_response(bridge, **args, span=np.int64(0), max_iterations=np.int32(20))
    np.testing.assert_array_equal(plain["midspan_vertical_disp"], numpy["midspan_vertical_disp"])


def test_unknown_config_key_is_named():
    with pytest.raises(railwind.ConfigError, match="span_lenght"):
        rb.Bridge.from_config({"span_lenght": 32.0})
