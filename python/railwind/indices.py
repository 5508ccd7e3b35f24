"""Ride-comfort and running-safety indices of a record (physics §15), usable on simulated and on
measured channels alike: RMS and maxima, the Sperling index (GB 5599 FFT-line form), the
derailment coefficient Q/P, the wheel-load reduction rate ΔP/P̄, the wheelset lateral-force
limit, the relative error "with / without SCFs", and the limits with their pass/fail verdict.

Every function takes plain arrays in SI units (m/s², N) and returns floats or arrays; nothing
here knows how the record was made.

>>> import numpy as np
>>> from railwind import indices
>>> fs = 200.0
>>> t = np.arange(0, 20, 1 / fs)
>>> acc = 0.3 * np.sin(2 * np.pi * 1.0 * t)          # 0.3 m/s² at 1 Hz
>>> round(indices.sperling(acc, fs=fs, direction="lateral"), 3)
2.433
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind._checks import choice, finite_array, number, pair, positive
from railwind.errors import ConfigError

SPERLING_BAND = (0.5, 40.0)
"""Frequency band (Hz) of the spectral lines summed in the Sperling index (GB 5599)."""

DEFAULT_SEGMENT = 5.0
"""Segment length (s) of the Sperling FFT: GB/T 5599-2019 uses 5 s (the 1985 edition 18–20 s)."""


def rms(x: ArrayLike, *, remove_mean: bool = False) -> float:
    """Root mean square of ``x`` (its standard deviation if ``remove_mean``)."""
    a = _record("x", x)
    if remove_mean:
        a = a - a.mean()
    return float(np.sqrt(np.mean(a * a)))


def peak(x: ArrayLike) -> float:
    """Largest absolute value of ``x``."""
    return float(np.max(np.abs(_record("x", x))))


def sperling_weight(f: ArrayLike, direction: str) -> NDArray[np.float64]:
    """Frequency-correction factor F(f) of the Sperling index (GB 5599), ``f`` in Hz.

    vertical: 0.325 f² (0.5–5.9 Hz), 400/f² (5.9–20 Hz), 1 (> 20 Hz);
    lateral: 0.8 f² (0.5–5.4 Hz), 650/f² (5.4–26 Hz), 1 (> 26 Hz).
    """
    choice("direction", direction, ("lateral", "vertical"))
    f = finite_array("f", f, non_negative=True)
    low, gain_low, mid = (5.9, 0.325, 20.0) if direction == "vertical" else (5.4, 0.8, 26.0)
    # the standard's rounded constants: near-continuous at the corners (11.3 vs 11.5, 23.3 vs 22.3)
    gain_mid = 400.0 if direction == "vertical" else 650.0
    return np.where(f <= low, gain_low * f**2, np.where(f <= mid, gain_mid / f**2, 1.0))


def sperling_segments(
    acc: ArrayLike,
    *,
    fs: float,
    direction: str,
    segment: float = DEFAULT_SEGMENT,
    band: tuple[float, float] = SPERLING_BAND,
) -> NDArray[np.float64]:
    """Sperling index of each full ``segment`` (s) of the acceleration record ``acc`` (m/s²).

    Each segment's one-sided FFT amplitudes ``A_k`` (m/s², rectangular window) at the lines
    ``f_k`` inside ``band`` give ``W = 3.57 (Σ_k A_k³ F(f_k) / f_k)^{1/10}``, i.e. the sum
    ``W = (Σ W_k¹⁰)^{1/10}`` of the single-line indices ``W_k = 3.57 (A_k³ F(f_k)/f_k)^{1/10}``
    (physics §15; 3.57 is 0.896 for amplitudes in cm/s²). The mean of each segment is removed.
    """
    a = _record("acc", acc)
    fs = positive("fs", fs)
    choice("direction", direction, ("lateral", "vertical"))
    n_seg = round(positive("segment", segment) * fs)
    if n_seg < 2 or n_seg > a.size:
        raise ConfigError(
            f"segment = {segment!r} s must hold between 2 samples and the whole record "
            f"({a.size} samples at fs = {fs} Hz)"
        )
    low, high = pair("band", band, ("low", "high"))
    f_lo, f_hi = positive("band[0]", low), positive("band[1]", high)
    if f_hi <= f_lo:
        raise ConfigError(f"band = {band!r} must be increasing")
    count = a.size // n_seg
    segments = a[: count * n_seg].reshape(count, n_seg)
    segments = segments - segments.mean(axis=1, keepdims=True)
    freqs = np.fft.rfftfreq(n_seg, d=1.0 / fs)
    amplitude = 2.0 * np.abs(np.fft.rfft(segments, axis=1)) / n_seg
    inside = (freqs >= f_lo) & (freqs <= f_hi) & (freqs < fs / 2)
    f = freqs[inside]
    terms = amplitude[:, inside] ** 3 * sperling_weight(f, direction) / f
    return 3.57 * np.sum(terms, axis=1) ** 0.1


def sperling(
    acc: ArrayLike,
    *,
    fs: float,
    direction: str,
    segment: float = DEFAULT_SEGMENT,
    band: tuple[float, float] = SPERLING_BAND,
) -> float:
    """Sperling index of an acceleration record ``acc`` (m/s², sampled at ``fs`` Hz): the mean
    over its full segments of :func:`sperling_segments`."""
    per_segment = sperling_segments(acc, fs=fs, direction=direction, segment=segment, band=band)
    return float(np.mean(per_segment))


def derailment_coefficient(
    Q: ArrayLike, P: ArrayLike, *, min_vertical: float = 1.0e3
) -> NDArray[np.float64]:
    """Derailment coefficient Q/P of a wheel: lateral over vertical wheel–rail force (N).

    While the wheel unloads towards lift-off the ratio loses its meaning and would blow up, so
    P is floored at ``min_vertical`` (N, default 1 kN); a lifted wheel is judged by the
    wheel-load reduction rate instead.
    """
    q, p = _pair("Q", Q, "P", P)
    return q / np.maximum(p, positive("min_vertical", min_vertical))


def wheel_load_reduction(
    P_left: ArrayLike, P_right: ArrayLike, *, static: float | None = None
) -> NDArray[np.float64]:
    """Wheel-load reduction rate of a wheelset from its two vertical wheel–rail forces (N).

    Default form ``|P_L − P_R| / (P_L + P_R)`` (physics §15); with ``static`` (the static wheel
    load P̄, N) the per-wheel form ``(P̄ − min(P_L, P_R)) / P̄``. A wheel off the rail has
    P = 0: the rate is then 1, also when both wheels of the wheelset are off at once.
    """
    left, right = _pair("P_left", P_left, "P_right", P_right)
    for name, p in (("P_left", left), ("P_right", right)):
        if np.any(p < 0.0):
            index = int(np.argmax(p < 0.0))
            raise ConfigError(
                f"{name} must be ≥ 0 (contact pushes); at index {index} it is {p[index]!r}"
            )
    if static is not None:
        p0 = positive("static", static)
        return (p0 - np.minimum(left, right)) / p0
    total = left + right
    airborne = total == 0.0
    return np.where(airborne, 1.0, np.abs(left - right) / np.where(airborne, 1.0, total))


def wheelset_lateral_force_limit(axle_load: float) -> float:
    """Limit of the wheelset lateral force, ``10 kN + P0/3`` (N), ``axle_load`` P0 in N."""
    return 10.0e3 + positive("axle_load", axle_load) / 3.0


def relative_error(without_scf: ArrayLike, with_scf: ArrayLike, *, reference: str = "scf"):
    """Relative error (%) of a response computed without SCFs against the one with them:
    ``(R_noSCF − R_SCF) / R_ref × 100`` with ``R_ref = R_SCF`` (default) or ``R_noSCF``."""
    choice("reference", reference, ("scf", "noscf"))
    r_no, r_scf = _pair("without_scf", without_scf, "with_scf", with_scf)
    ref = r_scf if reference == "scf" else r_no
    if np.any(ref == 0.0):
        raise ConfigError("relative_error: the reference response is zero")
    out = (r_no - r_scf) / ref * 100.0
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class Limit:
    """A limit on an index: ``value`` in the index's unit, ``kind`` ``"max"``; its source."""

    value: float
    source: str


LIMITS: dict[str, Limit] = {
    "sperling": Limit(2.5, "GB 5599 / TB 10621-2014: < 2.5 excellent (2.75 good, 3.0 acceptable)"),
    "derailment_coefficient": Limit(0.8, "TB 10621-2014 (GB 5599-85: 1.0 safety, 1.2 allowable)"),
    "wheel_load_reduction": Limit(0.6, "TB 10621-2014 (GB 5599-85: 0.60 / 0.65)"),
    "carbody_vertical_acc": Limit(1.3, "TB 10621-2014, m/s²"),
    "carbody_lateral_acc": Limit(1.0, "TB 10621-2014, m/s²"),
    "deck_vertical_acc": Limit(5.0, "ballastless track, m/s² (3.5 ballasted)"),
}
"""Limits for reporting (physics §15, literature unchecked); the paper itself checks none."""


def sperling_grade(w: float) -> str:
    """Ride quality of a passenger car from its Sperling index (GB 5599)."""
    w = number("Sperling index", w, ge=0.0)
    if w < 2.5:
        return "excellent"
    if w < 2.75:
        return "good"
    if w < 3.0:
        return "acceptable"
    return "unacceptable"


def assess(values: dict[str, float]) -> dict[str, dict[str, object]]:
    """Pass/fail of each index in ``values`` (names of :data:`LIMITS`) against its limit."""
    out: dict[str, dict[str, object]] = {}
    for name, value in values.items():
        if name not in LIMITS:
            raise ConfigError(f"no limit for index {name!r}; known: {', '.join(LIMITS)}")
        limit = LIMITS[name]
        v = number(name, value)
        out[name] = {"value": v, "limit": limit.value, "pass": v <= limit.value}
    return out


def _record(name: str, x: ArrayLike) -> NDArray[np.float64]:
    a = finite_array(name, x)
    if a.ndim != 1 or a.size == 0:
        raise ConfigError(f"{name} must be a non-empty 1-D array, got shape {a.shape}")
    return a


def _pair(name_a: str, a: ArrayLike, name_b: str, b: ArrayLike):
    x, y = finite_array(name_a, a), finite_array(name_b, b)
    if x.shape != y.shape:
        raise ConfigError(f"{name_a} has shape {x.shape} but {name_b} has shape {y.shape}")
    return x, y
