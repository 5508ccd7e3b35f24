"""Load points along a car: their positions, the SCF that a finite set of them realises, and
the reduction of their loads to the car-body CG (physics §7.2–§7.3).

The total side force of N equally weighted points has the spectrum ``(ρAC_yU)² S_uM ·
(1/N²) Σ_ij Coh_uM(n, |x_i − x_j|)``, whose double sum is the midpoint rule of J² (eq 16).
Distributed loading also gives the car body yaw and pitch moments that the single-point model
of the paper does not have; :func:`point_resultant` reduces point loads to the five car-body
loads about its centre of gravity. The line field (:mod:`railwind.wind.line_field`) samples
the wind at such points.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind._checks import finite_array, integer, number
from railwind.errors import ConfigError
from railwind.wind.coherence import running_coherence
from railwind.wind.flow import Flow
from railwind.wind.spectra import DEFAULT_DECAY, flow_value


def load_points(count: int, L: float) -> NDArray[np.float64]:
    """Positions (m, from the car's centre, + forward) of ``count`` segment centres of a car of
    length ``L``."""
    count = integer("points", count, ge=1)
    L = flow_value("L", L)
    return (np.arange(count) + 0.5) * L / count - L / 2


def discrete_scf(
    component: str,
    n: ArrayLike,
    *,
    points: int,
    U: float,
    V: float,
    z: float,
    L: float = 25.0,
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    form: str = "cospectrum",
    fit: str = "cospectrum",
    model: str | None = None,
) -> NDArray[np.float64]:
    """``(1/N²) Σ_ij Coh_M(n, |x_i − x_j|)`` for N = ``points`` segment centres: the SCF that N
    discrete load points realise (→ J² of eq 16 as N → ∞). ``form``, ``fit``: the coherence,
    as in :func:`railwind.wind.coherence.running_coherence`."""
    x = load_points(points, L)
    gaps = np.abs(x[:, None] - x[None, :])
    n_arr = np.atleast_1d(finite_array("n", n, non_negative=True))
    flow = Flow(U=U, V=V, z=z, terrain=terrain, C=C, model=model).keywords()
    coh = running_coherence(
        component, n_arr[:, None, None], gaps[None], L=L, form=form, fit=fit, **flow
    )
    return coh.mean(axis=(1, 2))


def point_resultant(
    loads: dict[str, NDArray[np.float64]],
    *,
    reference_height: float = 0.0,
    cg_height: float = 0.0,
    cg_x: float = 0.0,
) -> dict[str, NDArray[np.float64]]:
    """Point loads (``side``, ``lift``, ``roll`` per point, shape ``(points, steps)``, at the
    positions ``x``) reduced to the car-body CG, sampled as they are: ``side`` (N, + leeward),
    ``lift`` (N, + up), ``roll`` (N·m, + overturning to leeward), ``yaw`` (N·m, + nose turned
    to leeward) and ``pitch`` (N·m, + nose up), plus ``time``.

    The points lie on the car's centre line at ``x_i`` (m from the car centre, + forward); the
    CG is at ``cg_x`` (m, same axis) and ``cg_height`` (m above rail top), the coefficients'
    moment reference at ``reference_height``. Moments about the CG: ``roll = Σ M_i −
    (h_CG − h_ref) Σ F_y,i`` (physics §7.1), ``yaw = Σ (x_i − x_CG) F_y,i``, ``pitch = Σ (x_i −
    x_CG) F_z,i``.
    """
    arm = number("cg_height", cg_height) - number("reference_height", reference_height)
    missing = sorted({"x", "time", "side", "lift", "roll"} - set(loads))
    if missing:
        raise ConfigError(f"loads lacks {missing}")
    lever = (finite_array("loads['x']", loads["x"]) - number("cg_x", cg_x))[:, None]
    side, lift = loads["side"].sum(axis=0), loads["lift"].sum(axis=0)
    return {
        "time": loads["time"],
        "side": side,
        "lift": lift,
        "roll": loads["roll"].sum(axis=0) - arm * side,
        "yaw": (lever * loads["side"]).sum(axis=0),
        "pitch": (lever * loads["lift"]).sum(axis=0),
    }
