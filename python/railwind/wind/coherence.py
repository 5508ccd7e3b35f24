"""Coherence of the turbulence between two points on the running vehicle (physics §6).

Four forms of ``Coh_M(n, Δ)`` for points ``Δ`` apart along the car:

* ``"exact"``: ``|S_AB(n; Δ)| / S_M(n)``, the magnitude (root-coherence) of the cross-spectrum
  relative to the vehicle (§6.1) — monotone in ``nΔ/U``, as the paper describes it;
* ``"exact_cospectrum"``: ``Re S_AB / S_M``, keeping the convective phase (§6.6), for study;
* ``"exponential"``: ``exp(−α0 nΔ/U)`` with α0 fitted to the exact form (§6.2);
* ``"polynomial"``: the paper's eighth-order polynomial in ``x = nΔ/U``, refitted to the
  exact form at a reference separation (§6.4–§6.5).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind._checks import choice, finite_array, positive
from railwind.errors import ConfigError
from railwind.wind.spectra import DEFAULT_DECAY, running_cross_spectrum

FORMS = ("exact", "exact_cospectrum", "exponential", "polynomial")

#: Car length used for the reference separations when none is given, m [default, assumed].
DEFAULT_CAR_LENGTH = 25.0


def exact_coherence(
    component: str,
    n: ArrayLike,
    dx: ArrayLike,
    *,
    U: float,
    V: float,
    z: float,
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    cospectrum: bool = False,
    model: str | None = None,
) -> NDArray[np.float64]:
    """Exact coherence on the grid ``n × dx``: shape ``(len(n), len(dx))``, dimensionless."""
    s_m, s_ab = running_cross_spectrum(
        component, n, dx, U=U, V=V, z=z, terrain=terrain, C=C, model=model
    )
    part = s_ab.real if cospectrum else np.abs(s_ab)
    with np.errstate(invalid="ignore", divide="ignore"):
        coh = np.where(s_m[:, None] > 0.0, part / s_m[:, None], 0.0)
    return coh


@lru_cache(maxsize=256)
def fit_alpha0(
    component: str,
    *,
    U: float,
    V: float,
    z: float,
    dx_ref: float = DEFAULT_CAR_LENGTH / 2,
    x_range: tuple[float, float] = (0.05, 5.0),
    points: int = 200,
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    model: str | None = None,
) -> float:
    """α0 of ``Coh_M ≈ exp(−α0 nΔ/U)``: least squares on ``ln Coh`` over ``x = nΔ/U`` in
    ``x_range`` at the separation ``dx_ref`` (physics §6.2; the table there uses Δ = L/2)."""
    positive("dx_ref", dx_ref)
    x = np.linspace(*x_range, points)
    n = x * U / dx_ref
    coh = exact_coherence(component, n, [dx_ref], U=U, V=V, z=z, terrain=terrain, C=C, model=model)[
        :, 0
    ]
    log_coh = np.log(np.clip(coh, 1e-300, None))
    return float(-(x @ log_coh) / (x @ x))


@dataclass(frozen=True)
class PolynomialCoherence:
    """``Coh_M(x) ≈ Σ a_k x^k`` for ``0 ≤ x = nΔ/U ≤ x_max``, clamped to [0, 1] (physics §6.4)."""

    coefficients: tuple[float, ...]
    """``a_0 … a_8`` in powers of ``x``."""
    x_max: float
    """Upper end of the fitted range; the polynomial is never extrapolated beyond it."""
    max_error: float
    """Largest ``|fit − exact|`` over the fitted range."""

    def __call__(self, x: ArrayLike) -> NDArray[np.float64]:
        x = np.asarray(x, dtype=np.float64)
        if np.any(x > self.x_max * (1 + 1e-9)):
            raise ConfigError(
                f"x = nΔ/U = {float(np.max(x)):.4g} lies beyond the polynomial's range "
                f"x_max = {self.x_max:.4g}; refit with a larger x_max"
            )
        s = x / self.x_max
        scaled = [a * self.x_max**k for k, a in enumerate(self.coefficients)]
        return np.clip(np.polynomial.polynomial.polyval(s, scaled), 0.0, 1.0)


@lru_cache(maxsize=256)
def fit_polynomial(
    component: str,
    *,
    U: float,
    V: float,
    z: float,
    x_max: float,
    dx_ref: float = DEFAULT_CAR_LENGTH / 3,
    degree: int = 8,
    points: int = 300,
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    model: str | None = None,
) -> PolynomialCoherence:
    """Refits the paper's polynomial coherence (physics §6.5).

    The exact coherence at the reference separation ``dx_ref`` (default L/3, the centroid of the
    SCF's triangular weight) is sampled on ``points`` values of ``x`` in ``[0, x_max]`` and fitted
    by least squares in the scaled variable ``s = x/x_max``, which keeps the fit well conditioned.
    """
    positive("x_max", x_max)
    positive("dx_ref", dx_ref)
    x = np.linspace(0.0, x_max, points)
    coh = exact_coherence(
        component, x * U / dx_ref, [dx_ref], U=U, V=V, z=z, terrain=terrain, C=C, model=model
    )[:, 0]
    s = x / x_max
    b = np.polynomial.polynomial.polyfit(s, coh, degree)
    coefficients = tuple(float(bk / x_max**k) for k, bk in enumerate(b))
    fit = np.polynomial.polynomial.polyval(s, b)
    return PolynomialCoherence(coefficients, float(x_max), float(np.max(np.abs(fit - coh))))


def running_coherence(
    component: str,
    n: ArrayLike,
    dx: ArrayLike,
    *,
    U: float,
    V: float,
    z: float,
    form: str = "exact",
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    L: float = DEFAULT_CAR_LENGTH,
    dx_ref: float | None = None,
    alpha0: float | None = None,
    x_max: float | None = None,
    model: str | None = None,
) -> NDArray[np.float64]:
    """Coherence relative to the running vehicle, ``Coh_uM`` or ``Coh_wM`` (physics §6).

    ``n`` (Hz) and ``dx`` (m) broadcast against each other; the result has their broadcast
    shape. ``form`` is one of ``"exact"``, ``"exact_cospectrum"``, ``"exponential"``,
    ``"polynomial"``. For the fitted forms, ``dx_ref`` defaults to ``L/2`` (exponential) or
    ``L/3`` (polynomial); ``alpha0`` skips the exponential fit; ``x_max`` (default
    ``max(n)·max(L, dx)/U``) is the polynomial's range.
    """
    choice("form", form, FORMS)
    U, V, z, C, L = (positive(k, v) for k, v in (("U", U), ("V", V), ("z", z), ("C", C), ("L", L)))
    n_arr = finite_array("n", n, non_negative=True)
    dx_arr = np.abs(finite_array("dx", dx))
    try:
        n_b, dx_b = np.broadcast_arrays(n_arr, dx_arr)
    except ValueError:
        raise ConfigError(
            f"n and dx cannot be broadcast: shapes {n_arr.shape} and {dx_arr.shape}"
        ) from None
    flow = dict(U=U, V=V, z=z, terrain=terrain, C=C, model=model)
    if form in ("exact", "exact_cospectrum"):
        n_u, n_i = np.unique(n_b, return_inverse=True)
        d_u, d_i = np.unique(dx_b, return_inverse=True)
        grid = exact_coherence(component, n_u, d_u, cospectrum=form == "exact_cospectrum", **flow)
        return grid[n_i.reshape(n_b.shape), d_i.reshape(n_b.shape)]
    x = n_b * dx_b / U
    if form == "exponential":
        a0 = alpha0 if alpha0 is not None else fit_alpha0(component, dx_ref=dx_ref or L / 2, **flow)
        return np.exp(-positive("alpha0", a0) * x)
    top = (
        x_max
        if x_max is not None
        else float(np.max(n_b, initial=0.0)) * max(L, float(np.max(dx_b, initial=0.0))) / U
    )
    poly = fit_polynomial(component, x_max=positive("x_max", top), dx_ref=dx_ref or L / 3, **flow)
    return poly(x)
