"""The exceptions railwind raises. Every message names the offending argument or field and
its value; each class also derives from the built-in exception a caller would expect."""


class RailwindError(Exception):
    """Base class of every railwind error."""


class ConfigError(RailwindError, ValueError):
    """An input outside its valid range, of the wrong shape, with an unknown name, or a
    request too large to allocate. Raised by the Rust core, it names the argument (or the
    profile file, or what the allocation was for) and its value."""

    #: The argument, the kind of name ("creep law"), the profile file or what the
    #: allocation was for (None when the message is all there is).
    name: str | None = None
    #: The offending value: a number, the unknown name, the length found or the bytes
    #: asked for.
    value: object = None
    #: What was expected: the valid names, or the length.
    expected: object = None
    #: Why the value was refused (its valid range, or what is wrong with a profile).
    reason: str | None = None
    #: Index of the bad element of an array, or the line of a profile file (0: no line).
    index: int | None = None


class NumericalError(RailwindError, RuntimeError):
    """A computation the inputs allowed but the numerics could not finish: a singular or
    indefinite matrix, a factorization that failed, or a solve that did not converge."""

    #: What was being solved or factored (set by the Rust core).
    what: str | None = None
    #: Frequency of a failed factorization, Hz (None for other failures).
    frequency: float | None = None


class SolverError(NumericalError):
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
