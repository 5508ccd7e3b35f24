"""Wheel and rail profiles as data with provenance: readers for SIMPACK ``.prw``/``.prr`` and
plain two-column text/CSV files (parsed in the Rust core, so every error names the file and
line), the packaged Manchester-benchmark S1002 wheel and UIC60 rail, and the LMA wheel and
60N rail built from their arcs-and-lines definitions.

Canonical orientation after reading (CONTACT's right-side convention), SI units: ``y`` (m)
strictly increasing towards the field side (wheel: origin at the taping line, flange at
negative y; rail: gauge side at negative y); ``z`` (m) positive downward (wheel: rolling
radius ``r0 + z``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib.resources import as_file, files
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from railwind import _railcore
from railwind._checks import choice, finite_array, flag, number, positive
from railwind.errors import ConfigError

KINDS = ("wheel", "rail")

#: Inclination built into the Manchester UIC60 file ("already canted", its header says).
MBENCH_RAIL_INCLINATION = 1.0 / 40.0


@dataclass(frozen=True, eq=False)
class Profile:
    """A wheel or rail profile (see the module docstring for the orientation)."""

    kind: str
    y: NDArray[np.float64] = field(repr=False)
    """Lateral coordinate, m, increasing towards the field side."""
    z: NDArray[np.float64] = field(repr=False)
    """Height, m, positive downward."""
    inclination: float = 0.0
    """Rail only: tangent of the inclination already built into the points."""
    name: str = ""
    """Where the points came from."""

    def __post_init__(self) -> None:
        choice("kind", self.kind, KINDS)
        y, z = finite_array("y", self.y), finite_array("z", self.z)
        if y.ndim != 1 or y.shape != z.shape:
            raise ConfigError(f"y and z must be 1-D of equal length, got {y.shape} and {z.shape}")
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        object.__setattr__(self, "inclination", number("inclination", self.inclination, ge=0.0))

    @classmethod
    def _from_native(cls, data) -> Profile:
        kind, y, z, inclination, name = data
        return cls(kind, np.asarray(y), np.asarray(z), float(inclination), str(name))

    @classmethod
    def from_file(
        cls,
        path: str | Path,
        *,
        kind: str | None = None,
        scale: float = 1e-3,
        z_up: bool = False,
        mirror_y: bool = False,
        inclination: float = 0.0,
    ) -> Profile:
        """Reads a profile file.

        SIMPACK ``.prw`` (wheel) and ``.prr`` (rail) files carry their kind and units. Plain
        two-column files (``y z`` per line, blanks, tabs, commas or semicolons; ``#``/``!``/``%``
        comments; one optional header line) need ``kind`` ("wheel" or "rail"); ``scale`` is
        metres per file unit (1e-3: mm), ``z_up`` flips a file whose z points upward,
        ``mirror_y`` one whose y points to the track centre, and ``inclination`` is the
        tangent of a rail inclination already built into the points.
        """
        if kind is not None:
            choice("kind", kind, KINDS)
        return cls._from_native(
            _railcore.profile_read(
                str(path),
                kind,
                positive("scale", scale),
                flag("z_up", z_up),
                flag("mirror_y", mirror_y),
                number("inclination", inclination, ge=0.0),
            )
        )

    @classmethod
    def s1002(cls) -> Profile:
        """S1002 wheel (EN 13715), the Manchester contact benchmark points (CONTACT,
        Apache-2.0; python/railwind/data/profiles/). The CRH3's S1002CN is S1002."""
        return cls._packaged("MBench_S1002_v3.prw", 0.0, "S1002 (Manchester benchmark v3)")

    @classmethod
    def uic60(cls) -> Profile:
        """UIC60 rail head, already inclined 1:40 in the points (Manchester benchmark v3).

        Stands in for the Chinese 60 kg/m (CHN60) rail, of the same R300/R80/R13 head family,
        for which no point data could be had [default, assumed; ../shared/data/README.md].
        """
        return cls._packaged(
            "MBench_UIC60_v3.prr", MBENCH_RAIL_INCLINATION, "UIC60 1:40 (Manchester benchmark v3)"
        )

    @classmethod
    def lma(cls) -> Profile:
        """LMA wheel (TB/T 449; CRH2/CRH380A/CR400AF) from its arcs-and-lines definition
        (../shared/data/lma_60n/LMA_wheel_analytic.md)."""
        return cls._from_native(_railcore.profile_builtin("lma"))

    @classmethod
    def rail_60n(cls) -> Profile:
        """60N rail head, upright, from its arcs-and-lines definition
        (../shared/data/lma_60n/60N_rail_head_analytic.md)."""
        return cls._from_native(_railcore.profile_builtin("rail_60n"))

    @classmethod
    def _packaged(cls, filename: str, inclination: float, name: str) -> Profile:
        with as_file(files("railwind.data") / "profiles" / filename) as path:
            p = cls.from_file(path, inclination=inclination)
        return cls(p.kind, p.y, p.z, p.inclination, name)

    def _native(self) -> tuple:
        return (self.kind, self.y, self.z, self.inclination, self.name)
