"""Type stubs of the native module built from crates/railwind-py (a translation table of
railcore). Errors arrive as ValueError; the Python wrappers turn them into ConfigError."""

import numpy as np
from numpy.typing import NDArray

def friction_velocity(u_mean: float, z: float, z0: float) -> float: ...
def terrain(name: str) -> tuple[float, float, float]: ...
def ground_spectrum(
    component: str,
    n: NDArray[np.float64],
    u_mean: float,
    z: float,
    z0: float,
    model: str | None = None,
) -> NDArray[np.float64]: ...
def ground_variance(
    component: str, u_mean: float, z: float, z0: float, model: str | None = None
) -> float | None: ...
def running_spectrum(
    component: str,
    n: NDArray[np.float64],
    u_mean: float,
    speed: float,
    z: float,
    z0: float,
    decay: float,
    model: str | None = None,
    n_low: float = 1e-6,
    n_high: float = 1e3,
    cells: int = 20000,
    threads: int = 1,
) -> NDArray[np.float64]: ...
def running_cross_spectrum(
    component: str,
    n: NDArray[np.float64],
    dx: NDArray[np.float64],
    u_mean: float,
    speed: float,
    z: float,
    z0: float,
    decay: float,
    model: str | None = None,
    n_low: float = 1e-6,
    n_high: float = 1e3,
    cells: int = 20000,
    threads: int = 1,
) -> tuple[NDArray[np.float64], NDArray[np.complex128]]: ...
def synthesis_grid(dt: float, duration: float) -> tuple[int, int, float, int]: ...
def synthesize(
    n: NDArray[np.float64],
    psd: NDArray[np.float64],
    dt: float,
    duration: float,
    seed: int,
    unit: int = 0,
) -> NDArray[np.float64]: ...
def hold(
    samples: NDArray[np.float64], dt_w: float, h: float, n_out: int, mode: str
) -> NDArray[np.float64]: ...
def synthesize_field(
    x: NDArray[np.float64],
    n: NDArray[np.float64],
    psd: NDArray[np.float64],
    dt: float,
    duration: float,
    seed: int,
    decay: float | None = None,
    coherence_n: NDArray[np.float64] | None = None,
    coherence: NDArray[np.float64] | None = None,
    factorization: str = "auto",
    indexing: str = "single",
    threads: int = 1,
    coarse_frequencies: int = 64,
) -> tuple[NDArray[np.float64], dict[str, object]]: ...

# -- vehicle -------------------------------------------------------------------------------------

def vehicle_keys() -> list[str]: ...
def vehicle_crh3() -> dict[str, float]: ...
def vehicle_matrices(
    values: dict[str, float], dofs: int = 42
) -> tuple[
    NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], list[str]
]: ...
def vehicle_modes(
    values: dict[str, float], dofs: int = 42, support: str = "rigid", hold: list[str] = ...
) -> tuple[NDArray[np.float64], list[str], NDArray[np.float64], NDArray[np.float64], list[str]]: ...
