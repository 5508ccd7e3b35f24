"""Wind loads on one car at N load points along its length, driven by a multi-point field with
the running-vehicle coherence (physics §6.1, §7.2, §8.3): the physical check of the SCF
approach. The total side force of the N points has the spectrum
``(ρAC_yU)² S_uM · (1/N²) Σ_ij Coh_uM(n, |x_i − x_j|)``, whose double sum is the midpoint-rule
approximation of J_u² (eq 16): it converges to the SCF spectrum as N grows.

The points sit at the centres of N equal segments of the car and move with it; each carries the
loads of its segment (N, N·m), so that distributed loading also gives the car body yaw and pitch
moments that the single-point model of the paper does not have. :func:`point_resultant`
reduces them to the five car-body loads about its centre of gravity.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railwind._checks import positive
from railwind.errors import ConfigError
from railwind.wind.coherence import running_coherence
from railwind.wind.forces import AXES, CarAerodynamics, buffeting_gains, static_loads
from railwind.wind.spectra import DEFAULT_DECAY, running_spectrum
from railwind.wind.synthesis import SynthesisGrid, derive_seed, on_lines, synthesize_points


def load_points(count: int, L: float) -> NDArray[np.float64]:
    """Positions (m, from the car's centre, + forward) of ``count`` segment centres of a car of
    length ``L``."""
    if int(count) != count or count < 1:
        raise ConfigError(f"points must be a positive integer, got {count!r}")
    L = positive("L", L)
    return (np.arange(count) + 0.5) * L / count - L / 2


def discrete_scf(
    component: str, n, *, points: int, U: float, V: float, z: float, L: float = 25.0, **flow
) -> NDArray[np.float64]:
    """``(1/N²) Σ_ij Coh_M(n, |x_i − x_j|)`` for N = ``points`` segment centres: the SCF that N
    discrete load points realise (→ J² of eq 16 as N → ∞). ``flow``: terrain, C, form."""
    x = load_points(points, L)
    gaps = np.abs(x[:, None] - x[None, :])
    n_arr = np.atleast_1d(np.asarray(n, dtype=np.float64))
    coh = running_coherence(component, n_arr[:, None, None], gaps[None], U=U, V=V, z=z, L=L, **flow)
    return coh.mean(axis=(1, 2))


def car_point_processes(
    component: str,
    *,
    points: int,
    U: float,
    V: float,
    z: float,
    dt_w: float,
    duration: float,
    seed: int,
    L: float = 25.0,
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    car: int = 0,
    coherence_frequencies: int = 40,
) -> dict[str, NDArray[np.float64]]:
    """Turbulence ``component`` (m/s) seen at the N load points of a running car, sampled every
    ``dt_w`` (s): spectrum S_uM (or S_wM) at every point, exact running-vehicle coherence between
    them, tabulated at ``coherence_frequencies`` log-spaced frequencies and interpolated in
    between. Returns ``time``, ``x`` (point positions, m), ``values`` (points, steps)."""
    grid = SynthesisGrid.of(dt_w, duration)
    lines = grid.frequencies
    x = load_points(points, L)
    flow = dict(U=U, V=V, z=z, terrain=terrain, C=C)
    psd = on_lines(lambda n: running_spectrum(component, n, **flow), lines)
    coh_n = np.geomspace(lines[0], lines[-1], int(coherence_frequencies))
    gaps = np.abs(x[:, None] - x[None, :])
    coh = running_coherence(component, coh_n[:, None, None], gaps[None], L=L, **flow)
    values = synthesize_points(
        lines,
        psd,
        coherence_n=coh_n,
        coherence=coh,
        dt=grid.dt,
        duration=grid.n_steps * grid.dt,
        seed=derive_seed(seed, "car-points", car, component),
    )
    return {"time": grid.time, "x": x, "values": values}


def car_point_wind_loads(
    *,
    points: int,
    U: float,
    V: float,
    z: float,
    dt_w: float,
    duration: float,
    seed: int,
    car: CarAerodynamics | None = None,
    axes: str = "wind",
    terrain: str = "B",
    C: float = DEFAULT_DECAY,
    car_index: int = 0,
) -> dict[str, NDArray[np.float64]]:
    """Side force, lift (N) and rolling moment (N·m, about the coefficients' reference point)
    on each of the N segments of a car, shape (points, steps), sampled every ``dt_w`` (s), plus
    ``time`` and the point positions ``x`` (m from the car centre, + forward). Summed over the
    points they are the car's total loads; their spectra converge to the SCF ones."""
    if axes not in AXES:
        raise ConfigError(f"unknown axes {axes!r}; expected one of {AXES}")
    car = CarAerodynamics() if car is None else car
    common = dict(points=points, U=U, V=V, z=z, dt_w=dt_w, duration=duration, seed=seed)
    flow = dict(L=car.length, terrain=terrain, C=C, car=car_index)
    u = car_point_processes("u", **common, **flow)
    w = car_point_processes("w", **common, **flow)
    share = 1.0 / u["x"].size
    mean = static_loads(car, U)
    out = {"time": u["time"], "x": u["x"]}
    for name, (g_u, g_w) in buffeting_gains(car, U, axes).items():
        out[name] = share * (mean[name] + g_u * u["values"] + g_w * w["values"])
    return out


def point_resultant(
    loads: dict[str, NDArray[np.float64]],
    *,
    reference_height: float = 0.0,
    cg_height: float = 0.0,
    cg_x: float = 0.0,
) -> dict[str, NDArray[np.float64]]:
    """The point loads of :func:`car_point_wind_loads` reduced to the car-body CG, sampled as
    they are: ``side`` (N, + leeward), ``lift`` (N, + up), ``roll`` (N·m, + overturning to
    leeward), ``yaw`` (N·m, + nose turned to leeward) and ``pitch`` (N·m, + nose up), plus
    ``time``.

    The points lie on the car's centre line at ``x_i`` (m from the car centre, + forward); the
    CG is at ``cg_x`` (m, same axis) and ``cg_height`` (m above rail top), the coefficients'
    moment reference at ``reference_height``. Moments about the CG: ``roll = Σ M_i −
    (h_CG − h_ref) Σ F_y,i`` (physics §7.1), ``yaw = Σ (x_i − x_CG) F_y,i``, ``pitch = Σ (x_i −
    x_CG) F_z,i``.
    """
    arm = float(cg_height) - float(reference_height)
    if not np.isfinite(arm) or not np.isfinite(cg_x):
        raise ConfigError(
            f"cg_height − reference_height and cg_x must be finite, got {arm!r}, {cg_x!r}"
        )
    lever = (np.asarray(loads["x"], dtype=np.float64) - float(cg_x))[:, None]
    side, lift = loads["side"].sum(axis=0), loads["lift"].sum(axis=0)
    return {
        "time": loads["time"],
        "side": side,
        "lift": lift,
        "roll": loads["roll"].sum(axis=0) - arm * side,
        "yaw": (lever * loads["side"]).sum(axis=0),
        "pitch": (lever * loads["lift"]).sum(axis=0),
    }
