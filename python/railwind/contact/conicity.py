"""Equivalent conicity tan γe(ŷ) from a tabulated rolling-radius difference Δr(y).

Two methods:

* ``"en15302"`` (default) — EN 15302 Annex B, integration of the nonlinear kinematic
  equation of the wheelset, ``y'' = −Δr(y)/(2 e r0)``. Its first integral is an energy: with
  the potential ``S(y) = ∫ Δr dy`` the yaw angle is ``ψ² = (C − S(y))/(e r0)``; the motion
  oscillates in the well of ``S`` between the two turning points ``S(y_min) = S(y_max) = C``
  with amplitude ``ŷ = (y_max − y_min)/2``, and its wavelength
  ``λ = 2 √(e r0) ∫ dy/√(C − S)`` put into Klingel's ``λ = 2π √(e r0 / tan γe)`` gives
  ``tan γe = (π / ∫ dy/√(C − S))²`` — e and r0 cancel. The well's bottom is the rolling
  line, where Δr changes sign from − to + (y = 0 for a symmetric wheelset; shifted by unequal
  wheel radii or profiles: EN 15302 cases E5–E9), and the oscillation is not symmetric about
  it when S is not. This is the method behind the benchmark's reference conicities
  (``tests/test_contact_geometry.py`` reproduces them from the reference Δr within 0.007).
* ``"harmonic"`` — harmonic linearisation of Δr over ``y = y0 + ŷ sin φ`` about the rolling
  centre ``y0``: ``tan γe = Σ Δr·ŷ sin φ / (2 Σ (ŷ sin φ)²)`` (the method of
  ``../shared/data/lma_60n/README.md``). Same value for a linear Δr; it differs where Δr
  jumps or the well is lopsided.

Δr is interpolated linearly between the tabulated points, so ``S`` is piecewise quadratic
and evaluated exactly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind._checks import choice, finite_array, integer
from railwind.errors import ConfigError

METHODS = ("en15302", "harmonic")

#: Bisection steps for the turning points and the energy level: 2⁻⁶⁰ of the bracket.
_BISECTIONS = 60


def equivalent_conicity(
    y: ArrayLike,
    delta_r: ArrayLike,
    amplitudes: ArrayLike,
    *,
    method: str = "en15302",
    points: int = 2000,
) -> NDArray[np.float64]:
    """Equivalent conicity tan γe at each amplitude ŷ (m) from a tabulated Δr(y) (m, m).

    ``method``: ``"en15302"`` (Annex B integration, default) or ``"harmonic"`` (module
    docstring). ``points``: quadrature points over one half-wave. Amplitudes whose motion
    leaves the tabulated y are rejected.
    """
    choice("method", method, METHODS)
    points = integer("points", points, ge=1)
    ys, dr = finite_array("y", y), finite_array("delta_r", delta_r)
    if ys.shape != dr.shape or ys.ndim != 1 or ys.size < 3 or np.any(np.diff(ys) <= 0):
        raise ConfigError("y and delta_r must be 1-D of equal length, y strictly increasing")
    amps = np.atleast_1d(finite_array("amplitudes", amplitudes)).astype(float)
    bad = (amps <= 0) | (2.0 * amps > ys[-1] - ys[0])
    if bad.any():
        raise ConfigError(
            f"amplitudes must be > 0 and within the tabulated y; amplitudes = {amps[bad][0]!r}"
        )
    if method == "harmonic":
        return _harmonic(ys, dr, amps, points)
    return _en15302(ys, dr, amps, points)


def _harmonic(ys, dr, amps, points):
    y0 = _rolling_centre(ys, dr)
    bad = amps > min(y0 - ys[0], ys[-1] - y0)
    if bad.any():
        raise ConfigError(f"amplitudes must be within the tabulated y; amplitudes = {amps[bad][0]}")
    phase = 2.0 * np.pi * (np.arange(points) + 0.5) / points
    s = amps[:, None] * np.sin(phase)[None, :]
    d = np.interp(y0 + s, ys, dr)
    return (d * s).sum(axis=1) / (2.0 * (s * s).sum(axis=1))


def _en15302(ys, dr, amps, points):
    well = _Well(ys, dr)
    level = well.level_for(amps)
    lo, hi = well.turning_points(level)
    # Where the width jumps past 2ŷ as the level rises, S is flat there (Δr ≡ 0, e.g. a worn
    # tread, EN 15302 E4): the motion drifts across it ever more slowly as the energy tends to
    # the shelf's, the wavelength grows without bound and tan γe → 0.
    flat = np.abs((hi - lo) - 2.0 * amps) > 1e-6 * amps
    # y = mid − h cos θ takes the 1/√ singularities at the turning points out of the integrand.
    h, mid = 0.5 * (hi - lo), 0.5 * (hi + lo)
    theta = np.pi * (np.arange(points) + 0.5) / points
    yq = mid[:, None] - h[:, None] * np.cos(theta)[None, :]
    depth = np.maximum(level[:, None] - well.potential(yq), np.finfo(float).tiny)
    integral = (h[:, None] * np.sin(theta)[None, :] / np.sqrt(depth)).sum(axis=1) * np.pi / points
    conicity = np.zeros_like(amps)
    np.divide(np.pi**2, integral**2, out=conicity, where=~flat)
    return conicity


class _Well:
    """The potential S(y) = ∫ Δr dy of the tabulated Δr, its bottom (the rolling line) and the
    turning points of a motion of given energy level."""

    def __init__(self, ys: NDArray[np.float64], dr: NDArray[np.float64]):
        self.ys, self.dr = ys, dr
        self.slope = np.diff(dr) / np.diff(ys)
        self.nodes = np.concatenate([[0.0], np.cumsum(0.5 * (dr[1:] + dr[:-1]) * np.diff(ys))])
        self.y0 = self._bottom()
        self.s0 = float(self.potential(np.array(self.y0)))
        # The motion turns where S first reaches the level going outwards: running maxima.
        right = ys > self.y0
        self.right_max = np.maximum.accumulate(self.nodes[right])
        self.left_max = np.maximum.accumulate(self.nodes[~right][::-1])
        self.top = min(self.right_max[-1], self.left_max[-1])

    def _bottom(self) -> float:
        """The rolling line: of the crossings of Δr from − to +, the one lowest in S; among
        those level within rounding (a flat Δr ≡ 0 stretch has many), the nearest to y = 0."""
        ys, dr = self.ys, self.dr
        i = np.flatnonzero((dr[:-1] < 0) & (dr[1:] >= 0))
        if i.size == 0:
            raise ConfigError("delta_r never changes sign from - to +: no rolling line in y")
        y = ys[i] - dr[i] * (ys[i + 1] - ys[i]) / (dr[i + 1] - dr[i])
        s = self.potential(y)
        scale = np.abs(self.nodes).max() + np.finfo(float).tiny
        low = s <= s.min() + 1e-9 * scale
        return float(y[low][np.argmin(np.abs(y[low]))])

    def potential(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        i = np.clip(np.searchsorted(self.ys, y, side="right") - 1, 0, self.ys.size - 2)
        u = y - self.ys[i]
        return self.nodes[i] + self.dr[i] * u + 0.5 * self.slope[i] * u * u

    def turning_points(self, level: NDArray[np.float64]):
        """(y_min, y_max) where S first reaches ``level`` left and right of the bottom."""
        n_left = self.left_max.size
        j = np.searchsorted(self.right_max, level)  # first right node at or above the level
        hi_node = self.ys[n_left + j]
        lo_node = np.where(j == 0, self.y0, self.ys[n_left + j - 1])
        k = np.searchsorted(self.left_max, level)
        lo_left = self.ys[n_left - 1 - k]
        hi_left = np.where(k == 0, self.y0, self.ys[np.minimum(n_left - k, self.ys.size - 1)])
        return (
            self._bisect(lo_left, hi_left, level, rising=False),
            self._bisect(lo_node, hi_node, level, rising=True),
        )

    def _bisect(self, a, b, level, *, rising):
        a, b = np.array(a, float), np.array(b, float)
        for _ in range(_BISECTIONS):
            m = 0.5 * (a + b)
            above = self.potential(m) >= level
            inner = ~above if rising else above
            a, b = np.where(inner, m, a), np.where(inner, b, m)
        return 0.5 * (a + b)

    def level_for(self, amps: NDArray[np.float64]) -> NDArray[np.float64]:
        """The energy level whose turning points are 2ŷ apart (the width grows with it)."""
        lo, hi = self.turning_points(np.array([self.top]))
        bad = 2.0 * amps > (hi - lo)[0]
        if bad.any():
            raise ConfigError(
                f"amplitudes must keep the motion within the tabulated y; "
                f"amplitudes = {amps[bad][0]!r}"
            )
        a, b = np.full(amps.shape, self.s0), np.full(amps.shape, self.top)
        for _ in range(_BISECTIONS):
            m = 0.5 * (a + b)
            y_lo, y_hi = self.turning_points(m)
            narrow = (y_hi - y_lo) < 2.0 * amps
            a, b = np.where(narrow, m, a), np.where(narrow, b, m)
        return 0.5 * (a + b)


def _rolling_centre(ys: NDArray[np.float64], dr: NDArray[np.float64]) -> float:
    """The shift where Δr changes sign (linear interpolation), nearest to y = 0."""
    crossings = np.flatnonzero(np.sign(dr[:-1]) * np.sign(dr[1:]) <= 0)
    if crossings.size == 0:
        raise ConfigError("delta_r never changes sign: no rolling centre in the tabulated y")
    i = crossings[np.argmin(np.abs(ys[crossings]))]
    if dr[i] == dr[i + 1]:
        return float(ys[i])
    return float(ys[i] - dr[i] * (ys[i + 1] - ys[i]) / (dr[i + 1] - dr[i]))
