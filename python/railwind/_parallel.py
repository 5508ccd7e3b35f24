"""How many threads the Rust core may use in this process.

Defaults to every core; ``RAILWIND_THREADS`` overrides it, and the workers of a study's
process pool set it to 1 so that workers × threads never exceeds the machine. Results do not
depend on it: every random stream is tied to a unit, not to a thread.
"""

import os


def threads() -> int:
    """Thread count for the next native call (>= 1)."""
    value = os.environ.get("RAILWIND_THREADS")
    if value:
        try:
            return max(1, int(value))
        except ValueError:
            pass
    return max(
        1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    )
