"""How railwind writes its output, so that a failure never leaves half a result or mixes two.

A **result folder** (:meth:`railwind.Result.save`, ``railwind run``, ``wind``, ``contact``) is
written whole into a fresh temporary folder beside the target (``.<name>.tmp-XXXXXXXX``, in the
same parent, so that the move is a rename) and then moved into place: renamed if the target is
absent or empty; if the target holds an earlier run and may be replaced, the old folder is
renamed aside, the new one renamed in, and the old one removed. A folder holding files is
refused unless replacing it is allowed, and a folder railwind did not write (one without
:data:`MARKER`) is never replaced. If anything fails, the old folder is left as it was and the
:class:`~railwind.errors.OutputError` names the temporary folder, which is kept with what was
written: nothing computed is lost.

A **file in a live folder** (a study's tables and figures, beside its resumable ``cases/``) is
written to a temporary file in the same folder and renamed over the old one
(:func:`replaced_file`), so a reader sees the old file or the new, never a part.
"""

from __future__ import annotations

import os
import secrets
import shutil
import tempfile
import warnings
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

from railwind.errors import OutputError

#: The file every result folder holds; a folder without it was not written by railwind.
MARKER = "summary.json"

#: How many of a refused folder's files its message names.
LISTED = 3


def check_target(
    target: str | Path,
    *,
    overwrite: bool,
    force: str = "overwrite=True",
    elsewhere: str = "another folder",
) -> None:
    """Raises :class:`OutputError` unless a result folder may be written at ``target``: it must
    be absent, an empty folder, or, with ``overwrite``, a folder railwind wrote. ``force`` and
    ``elsewhere`` name, in the message, how to allow the replacement and where else to write."""
    target = Path(target)
    if not (target.exists() or target.is_symlink()):
        return
    if not target.is_dir():
        raise OutputError(f"{target} exists and is not a folder; choose {elsewhere}")
    try:
        names = sorted(entry.name for entry in os.scandir(target))
    except OSError as error:
        raise OutputError(f"cannot read {target}: {reason(error)}") from None
    if not names:
        return
    listed = ", ".join(names[:LISTED]) + (", …" if len(names) > LISTED else "")
    if MARKER not in names:
        raise OutputError(
            f"{target} holds files railwind did not write ({listed}; no {MARKER}) and is "
            f"never replaced; choose {elsewhere} or empty it"
        )
    if not overwrite:
        raise OutputError(
            f"{target} holds another run's files ({listed}); pass {force} to replace it, "
            f"or choose {elsewhere}"
        )


def prepare(
    target: str | Path,
    *,
    overwrite: bool,
    force: str = "overwrite=True",
    elsewhere: str = "another folder",
) -> Path:
    """Checks, before anything is computed, that a result folder can be written at ``target``
    (:func:`check_target`, and a writable parent, created if missing); returns ``target``."""
    target = Path(target)
    check_target(target, overwrite=overwrite, force=force, elsewhere=elsewhere)
    parent = _place(target).parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        _new_folder(parent, f".{target.name}.tmp-").rmdir()
    except OSError as error:
        raise OutputError(f"cannot write to {parent}: {reason(error)}") from None
    return target


@contextmanager
def staged_folder(
    target: str | Path, *, overwrite: bool = False, staging: Path | None = None
) -> Iterator[Path]:
    """Yields an empty temporary folder to write a result into; when the block ends, moves it
    to ``target`` (see the module). ``staging``: a folder to use instead of a fresh one beside
    ``target``; it must be on the same file system.

    Raises :class:`OutputError` when writing or moving fails, or the target is refused, naming
    the temporary folder, which is then kept. Another exception from the block passes through,
    with a note naming the temporary folder if anything was written to it."""
    target = Path(target)
    place = _place(target)
    stuck = None
    if staging is None:
        staging, stuck = _staging_for(place, target)
    try:
        yield staging
    except OSError as error:
        raise OutputError(f"cannot write {target}: {reason(error)}; {_kept(staging)}") from error
    except BaseException as error:
        if _is_empty(staging):
            with suppress(OSError):
                staging.rmdir()
        else:
            error.add_note(_kept(staging))
        raise
    if stuck is not None:
        raise OutputError(f"cannot write beside {target}: {stuck}; {_kept(staging)}")
    try:
        check_target(target, overwrite=overwrite)
        _move_into_place(staging, place, target)
    except OutputError as error:
        raise OutputError(f"{error}; {_kept(staging)}") from None
    except OSError as error:
        raise OutputError(
            f"cannot move the new result to {target}: {reason(error)}; {_kept(staging)}"
        ) from error


def write_all(steps: Iterable[tuple[str, Callable[[], object]]]) -> None:
    """Runs each ``(name, write)`` step, carrying on after a failed one so that as much as
    possible is written; then raises :class:`OutputError` naming every failed step and why."""
    failures = []
    for name, write in steps:
        try:
            write()
        except OSError as error:
            failures.append(f"{name}: {reason(error)}")
    if failures:
        raise OutputError("; ".join(failures))


@contextmanager
def replaced_file(path: str | Path) -> Iterator[Path]:
    """Yields a temporary path in ``path``'s folder to write to; when the block ends, it
    replaces ``path`` in one rename. On failure the temporary file is removed and ``path`` is
    left as it was."""
    path = Path(path)
    temporary = _new_file(path.parent, f".{path.name}.tmp-", path.suffix)
    try:
        yield temporary
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> Path:
    """Writes ``text`` (UTF-8) to ``path`` through :func:`replaced_file`."""
    path = Path(path)
    with replaced_file(path) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return path


def reason(error: OSError) -> str:
    """One line saying why ``error`` happened (h5py's messages run over several lines)."""
    if error.errno is not None:
        return os.strerror(error.errno)
    return " ".join(str(error).split())


# -- the pieces ----------------------------------------------------------------------------------


def _place(target: Path) -> Path:
    """Where ``target`` really is: a symbolic link is followed, so that it still points at
    the new folder, and the move stays within one file system."""
    return Path(os.path.realpath(target))


def _kept(staging: Path) -> str:
    return f"the new result is kept in {staging}"


def _staging_for(place: Path, target: Path) -> tuple[Path, str | None]:
    """A fresh folder beside ``place``; if none can be made there, one in the system's
    temporary folder and why (the result is then kept there, not moved)."""
    try:
        place.parent.mkdir(parents=True, exist_ok=True)
        return _new_folder(place.parent, f".{place.name}.tmp-"), None
    except OSError as error:
        stuck = reason(error)
    try:
        return _new_folder(Path(tempfile.gettempdir()), f"railwind-{place.name}-"), stuck
    except OSError as error:
        raise OutputError(
            f"cannot write {target} ({stuck}) nor a temporary folder in "
            f"{tempfile.gettempdir()} ({reason(error)}); nothing was written"
        ) from None


def _move_into_place(staging: Path, place: Path, target: Path) -> None:
    if _is_empty(place):
        os.rename(staging, place)  # replaces an empty folder
        return
    aside = _new_folder(place.parent, f".{place.name}.old-")
    try:
        os.rename(place, aside)  # onto the empty ``aside``: one rename
    except OSError:
        aside.rmdir()
        raise
    try:
        os.rename(staging, place)
    except OSError as error:
        _restore(aside, place, target, error)
        raise
    try:
        shutil.rmtree(aside)
    except OSError as error:
        warnings.warn(
            f"the new result is in {target}, but the old folder could not be removed and is "
            f"left in {aside}: {reason(error)}",
            RuntimeWarning,
            stacklevel=2,
        )


def _restore(aside: Path, place: Path, target: Path, error: OSError) -> None:
    """Puts the old folder back after the new one could not be moved in."""
    try:
        os.rename(aside, place)
    except OSError:
        raise OutputError(
            f"cannot move the new result to {target} ({reason(error)}) nor put the old folder "
            f"back: it is in {aside}"
        ) from error


def _is_empty(folder: Path) -> bool:
    """True for an empty folder or none at all."""
    try:
        with os.scandir(folder) as entries:
            return next(entries, None) is None
    except FileNotFoundError:
        return True


def _new_folder(parent: Path, prefix: str) -> Path:
    """A new empty folder ``parent/prefix<random>``, with the permissions of ``mkdir`` (the
    user's umask, not the private ones of :func:`tempfile.mkdtemp`)."""
    while True:
        folder = parent / f"{prefix}{secrets.token_hex(4)}"
        with suppress(FileExistsError):
            folder.mkdir()
            return folder


def _new_file(parent: Path, prefix: str, suffix: str) -> Path:
    """A new empty file ``parent/prefix<random>suffix``, with the permissions of ``open``."""
    while True:
        path = parent / f"{prefix}{secrets.token_hex(4)}{suffix}"
        with suppress(FileExistsError):
            path.open("x").close()
            return path
