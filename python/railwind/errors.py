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


class OutputError(RailwindError, OSError):
    """An output folder or file that could not be written or moved into place, or that was
    refused (it holds another run's files); says where a new result is kept, if anywhere."""


class RailwindWarning(UserWarning):
    """A result that was computed but deserves a look (a synthesis that had to clip a
    coherence matrix that is not positive definite)."""
