"""Rigid contact geometry of a wheelset on two rails against its lateral shift: contact
positions on wheel and rail, contact angle, rolling radius and rolling-radius difference Δr
(the equivalent conicity made of it: :mod:`railwind.contact.conicity`).

Track axes: y to the left (a shift y > 0 moves the wheelset towards the left rail), so
``delta_r = r_left − r_right`` grows with y. Defaults: gauge 1.435 m measured 14 mm below the
rail top, rail inclination 1:40, flange-back distance 1.360 m, flange back 70 mm from the
taping line, r0 = 0.46 m (see ``railcore::contact::ContactParams`` for their provenance).
Gauge and inclination take the ranges of the scenario's ``track.gauge`` and
``track.inclination``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind import _railcore
from railwind._checks import finite_array, like_scenario, number, positive
from railwind.contact.conicity import equivalent_conicity
from railwind.contact.profiles import Profile
from railwind.errors import ConfigError

#: The geometric defaults of railcore::contact::ContactParams, where their provenance is.
_CORE = _railcore.param_defaults("contact")
GAUGE: float = _CORE["gauge"]
GAUGE_DEPTH: float = _CORE["gauge_depth"]
INCLINATION: float = _CORE["inclination"]
FLANGE_BACK_DISTANCE: float = _CORE["flange_back_distance"]
FLANGE_BACK_POSITION: float = _CORE["flange_back_position"]
R0: float = _CORE["r0"]

__all__ = ["equivalent_conicity", "geometry"]


def _profile(name: str, value: object, kind: str) -> Profile:
    if not isinstance(value, Profile):
        raise ConfigError(f"{name} must be a railwind.contact.Profile, got {value!r}")
    if value.kind != kind:
        raise ConfigError(f"{name} must be a {kind} profile, got a {value.kind} ({value.name})")
    return value


def geometry(
    wheel: Profile,
    rail: Profile,
    y: ArrayLike,
    *,
    roll: float | None = 0.0,
    gauge: float = GAUGE,
    gauge_depth: float = GAUGE_DEPTH,
    inclination: float = INCLINATION,
    flange_back_distance: float = FLANGE_BACK_DISTANCE,
    flange_back_position: float = FLANGE_BACK_POSITION,
    r0: float = R0,
    r0_right: float | None = None,
    wheel_right: Profile | None = None,
) -> dict[str, NDArray[np.float64]]:
    """Rigid contact of the wheelset at each lateral shift ``y`` (m, array).

    ``roll`` (rad) is prescribed (default 0: each wheel lowered onto its rail on its own), or
    ``None``: the wheelset is rolled until both wheels touch. ``wheel_right``/``r0_right``
    give the right wheel another profile or radius (EN 15302 cases E5–E9).

    Returns arrays of the shape of ``y``: ``y``, ``roll``, ``delta_r`` (m) and per wheel
    (``left_…``, ``right_…``) ``s_wheel`` and ``s_rail`` (contact position on the wheel and
    rail profiles, m), ``angle`` (contact angle, rad, positive towards the track centre),
    ``radius`` (rolling radius, m) and ``gap`` (vertical gap at the wheelset height where the
    first wheel touches, m; 0 for both when the roll is solved).
    """
    wheel = _profile("wheel", wheel, "wheel")
    right = wheel if wheel_right is None else _profile("wheel_right", wheel_right, "wheel")
    rail = _profile("rail", rail, "rail")
    ys = finite_array("y", y)
    if roll is not None:
        roll = number("roll", roll)
    out = _railcore.geometry_sweep(
        wheel._native(),
        right._native(),
        rail._native(),
        ys.ravel(),
        roll,
        like_scenario("gauge", gauge, "track.gauge"),
        positive("gauge_depth", gauge_depth),
        like_scenario("inclination", inclination, "track.inclination"),
        positive("flange_back_distance", flange_back_distance),
        number("flange_back_position", flange_back_position),
        positive("r0", r0),
        positive("r0_right", r0 if r0_right is None else r0_right),
    )
    height = np.maximum(out["left_z"], out["right_z"])
    result = {"y": ys.ravel()}
    for key, value in out.items():
        if not key.endswith("_z"):
            result[key] = np.asarray(value)
    for side in ("left", "right"):
        result[f"{side}_gap"] = height - out[f"{side}_z"]
    return {k: v.reshape(ys.shape) for k, v in result.items()}
