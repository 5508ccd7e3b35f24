"""Shared settings of the test suite: a non-interactive plotting backend and the base case."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

#: The paper's base case: U = 25 m/s at z = 20 m, terrain B, V = 60 m/s.
BASE = {"U": 25.0, "V": 60.0, "z": 20.0}
