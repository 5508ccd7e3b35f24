"""railwind: rail vehicles running over bridges in turbulent crosswind.

The numerical core is the Rust crate ``railcore`` (module :mod:`railwind._railcore`); this
package holds the typed API, configuration, the spanwise-correlation integrals and the
post-processing.

>>> import numpy as np, railwind
>>> n = np.geomspace(0.1, 10, 5)
>>> j2 = railwind.wind.scf("u", n, U=25.0, V=60.0, z=20.0, L=25.0)
"""

from importlib.metadata import PackageNotFoundError, version

from railwind import wind
from railwind.errors import ConfigError, RailwindError, SolverError
from railwind.scenario import Scenario
from railwind.simulation import Result, simulate

try:
    __version__ = version("railwind")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = [
    "ConfigError",
    "RailwindError",
    "Result",
    "Scenario",
    "SolverError",
    "__version__",
    "simulate",
    "wind",
]
