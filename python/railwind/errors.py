"""The exceptions railwind raises. Every message names the offending argument or field and
its value; each class also derives from the built-in exception a caller would expect."""


class RailwindError(Exception):
    """Base class of every railwind error."""


class ConfigError(RailwindError, ValueError):
    """An input outside its valid range, of the wrong shape, or with an unknown name."""


class SolverError(RailwindError, RuntimeError):
    """A time integration or equilibrium solve that failed; carries time and state."""

    #: Time reached when the step failed, s (set by the Rust core).
    time: float | None = None
    #: Newton iterations spent on the failed step.
    iterations: int | None = None
    #: Last residual norm (inf if it was not finite).
    residual: float | None = None
