"""What one request may cost: the memory limit and the step limit, and the checks that refuse a
request above them before anything is allocated or integrated.

Both limits are read from the environment on every check, so that they reach the workers of a
study (which inherit it) and can be raised for one command:

- ``RAILWIND_MEMORY_LIMIT``: bytes one buffer (a synthesized field, an irregularity grid, the
  recorded channels) may take, as a number of bytes or with a unit (``8GiB``, ``500MB``);
  default :data:`MEMORY_SHARE` of the machine's physical memory.
- ``RAILWIND_MAX_STEPS``: integration steps of one run; default :data:`DEFAULT_MAX_STEPS`.
- ``RAILWIND_MAX_WORK``: terms of one direct sum (the sum of cosines of an irregularity grid:
  lines × samples × components); default :data:`DEFAULT_MAX_WORK`.

A refusal is a :class:`~railwind.errors.ConfigError` that names the buffer, the inputs that set
its size, what it would need and how to raise the limit. The Rust core's fallible allocations
(``railcore::memory``) are the backstop for what these estimates miss.
"""

from __future__ import annotations

import os
import re

from railwind.errors import ConfigError

#: Share of the physical memory one buffer may take unless ``RAILWIND_MEMORY_LIMIT`` is set.
MEMORY_SHARE = 0.5

#: Steps of one run unless ``RAILWIND_MAX_STEPS`` is set: about 10 min of integration for one
#: car at Δt = 1e-4 s (30 µs per step), 2000 s of simulated time; the paper's crossings take
#: 7e4–1.5e5 steps.
DEFAULT_MAX_STEPS = 20_000_000

#: Terms of one direct sum unless ``RAILWIND_MAX_WORK`` is set: about two minutes at 1 ns per
#: term; the default track (1–80 m over 600 m) takes 4.5e7.
DEFAULT_MAX_WORK = 1e11

MEMORY_ENV = "RAILWIND_MEMORY_LIMIT"
STEPS_ENV = "RAILWIND_MAX_STEPS"
WORK_ENV = "RAILWIND_MAX_WORK"

_UNITS = {"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12}
_UNITS |= {"kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}


def parse_bytes(text: str) -> int:
    """``"8GiB"``, ``"500 MB"`` or ``"1e9"`` as a positive number of bytes."""
    match = re.fullmatch(r"\s*([0-9.eE+]+)\s*([a-zA-Z]*)\s*", str(text))
    unit = match and _UNITS.get(match.group(2).lower())
    try:
        value = float(match.group(1)) * unit if match and unit else float("nan")
    except ValueError:
        value = float("nan")
    if not (value >= 1 and value < float("inf")):
        raise ConfigError(
            f"{MEMORY_ENV} = {text!r} is not a size: give bytes, e.g. 8GiB, 500MB or 1e9"
        )
    return int(value)


def physical_memory() -> int:
    """The machine's physical memory, bytes."""
    return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def memory_limit() -> int:
    """Bytes one buffer may take."""
    text = os.environ.get(MEMORY_ENV)
    return parse_bytes(text) if text else int(MEMORY_SHARE * physical_memory())


def step_limit() -> int:
    """Integration steps one run may take."""
    return _count(STEPS_ENV, DEFAULT_MAX_STEPS)


def work_limit() -> int:
    """Terms one direct sum may take."""
    return _count(WORK_ENV, DEFAULT_MAX_WORK)


def _count(env: str, default: float) -> int:
    text = os.environ.get(env)
    if not text:
        return int(default)
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (1 <= value < float("inf")) or value != int(value):
        raise ConfigError(f"{env} = {text!r} is not a whole number ≥ 1")
    return int(value)


def gib(nbytes: float) -> str:
    """``nbytes`` for a message: ``"3.2 GiB"``, ``"120 MiB"``."""
    if nbytes >= 2**30:
        return f"{nbytes / 2**30:.3g} GiB"
    return f"{nbytes / 2**20:.3g} MiB"


def check_memory(what: str, nbytes: float, inputs: str) -> None:
    """Refuses a buffer ``what`` of ``nbytes`` above :func:`memory_limit`; ``inputs`` names
    the values that set its size (``"track.wavelength_min = 1e-09 m over 480 m"``)."""
    limit = memory_limit()
    if nbytes > limit:
        raise ConfigError(
            f"the {what} would need {gib(nbytes)} ({inputs}), above the memory limit of "
            f"{gib(limit)}; change those inputs, or raise the limit with {MEMORY_ENV}"
        )


def check_steps(steps: float, inputs: str) -> None:
    """Refuses a run of more than :func:`step_limit` integration steps; ``inputs`` names the
    values that set the count."""
    limit = step_limit()
    if steps > limit:
        raise ConfigError(
            f"the run would take {steps:.3g} integration steps ({inputs}), above the step "
            f"limit of {limit:.3g}; change those inputs, or raise the limit with {STEPS_ENV}"
        )


def check_work(what: str, terms: float, inputs: str) -> None:
    """Refuses a direct sum ``what`` of more than :func:`work_limit` terms; ``inputs`` names
    the values that set the count."""
    limit = work_limit()
    if terms > limit:
        raise ConfigError(
            f"the {what} would take {terms:.3g} terms ({inputs}), above the work limit of "
            f"{limit:.3g}; change those inputs, or raise the limit with {WORK_ENV}"
        )
