"""Hertz normal contact and tangential creep forces of one elliptic contact (physics
§14.1–§14.3), evaluated in the Rust core: Hertz with complete elliptic integrals, Kalker's
C11/C22/C23 (Kalker 1990 Table E.3; linear in a/b, quadratic in ν), the linear law with
Shen–Hedrick–Elkins saturation (default) or FASTSIM.

Frame of the creep forces: x rolling direction, y lateral, n the normal into the wheel
(right-handed); creepages are wheel-minus-rail slip over the rolling speed, spin in 1/m;
forces act on the wheel (N), the spin moment about n (N·m).
"""

from __future__ import annotations

from railwind import _railcore
from railwind._checks import choice, native

#: Steel, physics §14.1 [literature, unchecked].
E_STEEL = 2.06e11
NU_STEEL = 0.3
#: Friction coefficient, physics §14.3 (0.3–0.4) [default, assumed].
MU_DEFAULT = 0.3
LAWS = ("shen_hedrick_elkins", "linear", "fastsim")


def hertz(N: float, A: float, B: float, *, E: float = E_STEEL, nu: float = NU_STEEL) -> dict:
    """Hertz contact under normal force ``N`` (N) for the gap ``h = A x² + B y²`` (A, B in 1/m).

    Returns ``a`` (semi-axis along x, m), ``b`` (along y, m), ``p0`` (peak pressure, Pa) and
    ``approach`` (normal approach δ, m); both bodies have Young's modulus ``E`` (Pa) and
    Poisson's ratio ``nu``.
    """
    a, b, p0, approach = native(_railcore.hertz, N, A, B, E, nu)
    return {"a": a, "b": b, "p0": p0, "approach": approach}


def kalker_coefficients(a_over_b: float, nu: float) -> tuple[float, float, float]:
    """Kalker's (C11, C22, C23) for ``0.1 <= a_over_b <= 10`` and ``0 <= nu <= 0.5``."""
    return native(_railcore.kalker_coefficients, a_over_b, nu)


def creep_forces(
    a: float,
    b: float,
    N: float,
    *,
    xi_x: float = 0.0,
    xi_y: float = 0.0,
    spin: float = 0.0,
    mu: float = MU_DEFAULT,
    E: float = E_STEEL,
    nu: float = NU_STEEL,
    law: str = "shen_hedrick_elkins",
    grid: int = 40,
) -> dict:
    """Creep forces of an elliptic contact with semi-axes ``a`` (rolling) and ``b`` (m) under
    normal force ``N`` (N), for creepages ``xi_x``, ``xi_y`` (–) and ``spin`` (1/m).

    ``law`` is "shen_hedrick_elkins" (Kalker linear + saturation, default), "linear" or
    "fastsim" (on a ``grid`` × ``grid`` strip mesh). Returns ``fx``, ``fy`` (N, on the wheel)
    and ``mz`` (N·m).
    """
    choice("law", law, LAWS)
    fx, fy, mz = native(_railcore.creep_forces, a, b, N, xi_x, xi_y, spin, mu, E, nu, law, grid)
    return {"fx": fx, "fy": fy, "mz": mz}
