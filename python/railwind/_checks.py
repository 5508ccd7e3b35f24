"""Validation at the edge of the public API: scalars, names and arrays are checked here, once,
with messages that name the argument and its value. Owns no physics."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railwind.errors import ConfigError


def positive(name: str, value: float) -> float:
    """``value`` as a float, if finite and > 0."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ConfigError(f"{name} must be finite and > 0, got {value!r}")
    return v


def choice(name: str, value: str, allowed: Iterable[str]) -> str:
    """``value`` if it is one of ``allowed``."""
    allowed = tuple(allowed)
    if value not in allowed:
        raise ConfigError(
            f"unknown {name} {value!r}; expected one of {', '.join(map(repr, allowed))}"
        )
    return value


def finite_array(
    name: str, values: ArrayLike, *, non_negative: bool = False
) -> NDArray[np.float64]:
    """``values`` as a contiguous float64 array, if every element is finite (and >= 0)."""
    try:
        arr = np.asarray(values, dtype=np.float64, order="C")
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be an array of numbers, got {values!r}") from None
    bad = ~np.isfinite(arr) | ((arr < 0.0) if non_negative else False)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        what = "finite and >= 0" if non_negative else "finite"
        raise ConfigError(
            f"{name} must be {what}; {name}[{', '.join(map(str, index))}] = {float(arr[index])!r}"
        )
    return arr


def native(call, *args, **kwargs):
    """Calls the Rust core, turning its ``ValueError`` into :class:`ConfigError`."""
    try:
        return call(*args, **kwargs)
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(str(error)) from None
