"""The parameter contract at the boundary: for every parameter set that railcore and Python
both hold, the Python side knows the same names, in the same order, with the same defaults
as railcore's ``param_keys``/``param_defaults``."""

from collections.abc import Callable

import pytest

from railwind import _railcore
from railwind.bridge import PAIRS, Bridge
from railwind.errors import ConfigError
from railwind.vehicle import VehicleParams


def _bridge() -> dict[str, float]:
    # The optional pairs (Rayleigh frequencies, pier springs) are off by default and are not
    # scalar parameters of the core.
    return {k: v for k, v in Bridge().resolved().items() if k not in PAIRS}


#: The Python side's defaults of each kind, as ``{name: value}``.
PYTHON_DEFAULTS: dict[str, Callable[[], dict[str, float]]] = {
    "vehicle": lambda: VehicleParams.crh3().flat(),
    "bridge": _bridge,
}


@pytest.mark.parametrize("kind", sorted(PYTHON_DEFAULTS))
def test_python_knows_the_core_names_in_order(kind: str) -> None:
    assert list(PYTHON_DEFAULTS[kind]()) == _railcore.param_keys(kind)


@pytest.mark.parametrize("kind", sorted(PYTHON_DEFAULTS))
def test_python_defaults_equal_the_core_key_for_key(kind: str) -> None:
    python, core = PYTHON_DEFAULTS[kind](), _railcore.param_defaults(kind)
    differ = {k: (python.get(k), v) for k, v in core.items() if python.get(k) != v}
    assert not differ, f"{kind}: (python, core) differ for {differ}"


def test_an_unknown_kind_names_the_known_ones() -> None:
    with pytest.raises(ConfigError, match="vehicle"):
        _railcore.param_defaults("vehicel")
