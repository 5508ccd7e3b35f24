"""The flow that a running vehicle sees, as one value (:class:`Flow`): the mean wind, the
vehicle's speed, the height, the terrain, the coherence decay and the spectrum model. The
wind functions pass it between each other; the public ones take its fields as keywords
(``U=``, ``V=``, ``z=``, ``terrain=``, ``C=``, ``model=``), which :meth:`Flow.keywords` gives
back, typed."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypedDict

from railwind.wind.spectra import DEFAULT_DECAY


class FlowKeywords(TypedDict):
    """The keyword arguments of a :class:`Flow`, as the public wind functions take them."""

    U: float
    V: float
    z: float
    terrain: str
    C: float
    model: str | None


@dataclass(frozen=True)
class Flow:
    """Mean wind ``U`` (m/s) at the height ``z`` (m), vehicle speed ``V`` (m/s), terrain
    category, coherence decay ``C`` and spectrum model (``None``: the component's default).
    Frozen and hashable, so that cached fits can take it as their key."""

    U: float
    V: float
    z: float
    terrain: str = "B"
    C: float = DEFAULT_DECAY
    model: str | None = None

    def keywords(self) -> FlowKeywords:
        """The flow as keyword arguments of :func:`~railwind.wind.scf.scf` and the others."""
        return FlowKeywords(
            U=self.U, V=self.V, z=self.z, terrain=self.terrain, C=self.C, model=self.model
        )
