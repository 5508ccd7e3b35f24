"""Bad input to the indices: each raises ConfigError naming the argument, whether a record, a
setting of the Sperling index or a value to assess; valid edge values pass."""

import numpy as np
import pytest

import railwind
from railwind import indices

INF, NAN = float("inf"), float("nan")


def named(name: str) -> str:
    return rf"(?<![\w.]){name}(?!\w)"


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: indices.sperling_weight([1.0, NAN], "lateral"), r"f\[1\]"),
        (lambda: indices.sperling_weight([-1.0], "vertical"), r"f\[0\]"),
        (
            lambda: indices.sperling(np.ones(2000), fs=200.0, direction="lateral", segment=INF),
            "segment",
        ),
        (lambda: indices.sperling(np.ones(2000), fs=INF, direction="lateral"), "fs"),
        (
            lambda: indices.sperling(np.ones(2000), fs=200.0, direction="lateral", band=(0.5,)),
            "band",
        ),
        (
            lambda: indices.sperling(np.ones(2000), fs=200.0, direction="lateral", band=(0.5, NAN)),
            r"band\[1\]",
        ),
        (lambda: indices.sperling_grade(NAN), "Sperling index"),
        (lambda: indices.sperling_grade("2.4"), "Sperling index"),
        (lambda: indices.assess({"sperling": NAN}), "sperling"),
        (lambda: indices.assess({"carbody_lateral_acc": INF}), "carbody_lateral_acc"),
        (lambda: indices.derailment_coefficient([0.1], [1e4], min_vertical=INF), "min_vertical"),
        (lambda: indices.wheel_load_reduction([1e4], [1e4], static=NAN), "static"),
        (lambda: indices.wheelset_lateral_force_limit(INF), "axle_load"),
        (lambda: indices.rms([1.0, INF]), r"x\[1\]"),
    ],
)
def test_bad_index_arguments_are_named(call, name):
    with pytest.raises(railwind.ConfigError, match=named(name)):
        call()


def test_an_index_at_its_limit_passes():
    assert indices.assess({"sperling": 2.5})["sperling"]["pass"] is True
    assert indices.sperling_grade(np.float64(0.0)) == "excellent"
