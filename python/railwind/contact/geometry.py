"""Rigid contact geometry of a wheelset on two rails against its lateral shift: contact
positions on wheel and rail, contact angle, rolling radius, rolling-radius difference Δr,
and the equivalent conicity by the harmonic linearisation of Δr (EN 15302 / UIC 519 style).

Track axes: y to the left (a shift y > 0 moves the wheelset towards the left rail), so
``delta_r = r_left − r_right`` grows with y. Defaults: gauge 1.435 m measured 14 mm below the
rail top, rail inclination 1:40, flange-back distance 1.360 m, flange back 70 mm from the
taping line, r0 = 0.46 m (see ``railcore::contact::ContactParams`` for their provenance).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind import _railcore
from railwind._checks import finite_array, native, positive
from railwind.contact.profiles import Profile
from railwind.errors import ConfigError

GAUGE = 1.435
GAUGE_DEPTH = 0.014
INCLINATION = 1.0 / 40.0
FLANGE_BACK_DISTANCE = 1.360
FLANGE_BACK_POSITION = -0.070
R0 = 0.46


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
        roll = float(finite_array("roll", roll))
    out = native(
        _railcore.geometry_sweep,
        wheel._native(),
        right._native(),
        rail._native(),
        ys.ravel(),
        roll,
        positive("gauge", gauge),
        positive("gauge_depth", gauge_depth),
        float(finite_array("inclination", inclination)),
        positive("flange_back_distance", flange_back_distance),
        float(finite_array("flange_back_position", flange_back_position)),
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


def equivalent_conicity(
    y: ArrayLike, delta_r: ArrayLike, amplitudes: ArrayLike, *, points: int = 2000
) -> NDArray[np.float64]:
    """Equivalent conicity tan γe at each amplitude (m) from a tabulated Δr(y) (m, m).

    Harmonic linearisation of Δr over one cycle of ``y = y0 + A sin φ``:
    ``tan γe(A) = Σ Δr(y0 + A sin φ) A sin φ / (2 Σ (A sin φ)²)`` (the linear regression of
    Δr on y weighted as a sinusoid samples it; ../shared/data/lma_60n/README.md), about the
    rolling centre ``y0`` where Δr = 0 (nearest to y = 0; it is 0 for a symmetric wheelset and
    moves for unequal wheel radii). Δr is interpolated linearly; amplitudes that leave the
    tabulated range are rejected.
    """
    ys, dr = finite_array("y", y), finite_array("delta_r", delta_r)
    if ys.shape != dr.shape or ys.ndim != 1 or ys.size < 3 or np.any(np.diff(ys) <= 0):
        raise ConfigError("y and delta_r must be 1-D of equal length, y strictly increasing")
    amps = np.atleast_1d(finite_array("amplitudes", amplitudes))
    y0 = _rolling_centre(ys, dr)
    bad = (amps <= 0) | (amps > min(y0 - ys[0], ys[-1] - y0))
    if bad.any():
        raise ConfigError(
            f"amplitudes must be > 0 and within the tabulated y; amplitudes = {amps[bad][0]!r}"
        )
    phase = 2.0 * np.pi * (np.arange(points) + 0.5) / points
    s = amps[:, None] * np.sin(phase)[None, :]
    d = np.interp(y0 + s, ys, dr)
    return (d * s).sum(axis=1) / (2.0 * (s * s).sum(axis=1))


def _rolling_centre(ys: NDArray[np.float64], dr: NDArray[np.float64]) -> float:
    """The shift where Δr changes sign (linear interpolation), nearest to y = 0."""
    crossings = np.flatnonzero(np.sign(dr[:-1]) * np.sign(dr[1:]) <= 0)
    if crossings.size == 0:
        raise ConfigError("delta_r never changes sign: no rolling centre in the tabulated y")
    i = crossings[np.argmin(np.abs(ys[crossings]))]
    if dr[i] == dr[i + 1]:
        return float(ys[i])
    return float(ys[i] - dr[i] * (ys[i + 1] - ys[i]) / (dr[i + 1] - dr[i]))
