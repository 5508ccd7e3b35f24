"""The local process pool of a study: workers that finish their case on Ctrl-C and die with
their leader.

* **Start method** ``spawn``: each worker is a child of the leader (with ``forkserver`` it is
  a child of the fork server, which outlives a killed leader because every worker holds its
  "alive" pipe open), and nothing is forked from a process that runs threads.
* **Ctrl-C**: the terminal sends SIGINT to the whole foreground process group, but only the
  leader decides what stops (:mod:`railwind.study`). A worker ignores SIGINT from its first
  instruction: it is started (in :func:`submit`) while the leader ignores SIGINT, and an
  ignored signal stays ignored across ``exec``; its initializer ignores it again. (A Ctrl-C
  in the instant of a submission is lost: the user presses it again.)
* **A leader that dies** (SIGKILL, a crash): on Linux the kernel kills each worker at once
  (``PR_SET_PDEATHSIG``); elsewhere a watchdog thread sees the parent pid change and exits
  the worker. The pool's resource tracker then exits by itself: it stops when the leader and
  the workers, who hold its pipe, are gone.
* **Threads**: one native thread per worker, so that workers × threads fits the machine.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor

#: Seconds between two looks of the watchdog at the parent pid (where the kernel cannot kill
#: the worker itself).
WATCHDOG_INTERVAL = 0.5

_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def start(workers: int) -> ProcessPoolExecutor:
    """A pool of ``workers`` processes set up as the module says. The calling thread must
    outlive the workers (the kernel signals them when their parent *thread* ends): create,
    use and shut the pool down in one thread."""
    return ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_start_worker,
        initargs=(os.getpid(),),
    )


def submit(pool: ProcessPoolExecutor, fn: Callable, *args) -> Future:
    """``pool.submit(fn, *args)``, with SIGINT ignored while the pool may start a worker."""
    with _sigint_ignored():
        return pool.submit(fn, *args)


def kill(pool: ProcessPoolExecutor) -> None:
    """Ends the pool now: its workers are killed, their cases lost, and pending calls
    cancelled."""
    # the executor has no public way to end running calls; its workers are in _processes
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        with contextlib.suppress(OSError, ValueError):
            process.kill()
    pool.shutdown(wait=True, cancel_futures=True)


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield  # signal handlers can only be set in the main thread
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _start_worker(leader: int) -> None:
    """Initializer of each worker."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ["RAILWIND_THREADS"] = "1"
    if not _die_with_parent():
        threading.Thread(target=_watch_parent, args=(leader,), daemon=True).start()
    if os.getppid() != leader:  # the leader died before the worker got here
        os._exit(1)


def _die_with_parent() -> bool:
    """Asks the kernel to kill this process when its parent ends; ``False`` where it cannot
    (not Linux)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(leader: int, interval: float = WATCHDOG_INTERVAL) -> None:
    """Exits the process once its parent is no longer ``leader``: a process whose parent
    dies is handed to another, so the parent pid changes (a zombie leader included)."""
    while os.getppid() == leader:
        time.sleep(interval)
    os._exit(1)
