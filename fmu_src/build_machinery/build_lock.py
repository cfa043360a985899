"""One build of a dist/ folder at a time.

Two commands started at once on a fresh checkout (``harness paper`` beside ``pytest``, say) both
find dist/ missing and build it; without a lock they write the same files.  The lock is an
exclusive lock on ``DEST/.build.lock`` (flock on POSIX, msvcrt on Windows), held for the whole
build and released by the operating system if the process dies; whoever waited for it then finds
dist/ built and need not build again (``build_fmu.py --if-stale``).
"""
from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path

LOCK_NAME = ".build.lock"


@contextlib.contextmanager
def build_lock(dest: Path, on_wait=None):
    """Hold the build lock of ``dest`` (created if missing); ``on_wait()`` is called once if another
    process holds it, before waiting for it."""
    dest.mkdir(parents=True, exist_ok=True)
    with open(dest / LOCK_NAME, "a+b") as handle:
        _acquire(handle, on_wait)
        try:
            yield
        finally:
            _release(handle)


def _acquire(handle, on_wait) -> None:
    if os.name == "nt":
        import msvcrt
        told = False
        while True:
            try:
                handle.seek(0)
                msvcrt.locking(handle.fileno(), msvcrt.LK_NBLCK, 1)
                return
            except OSError:
                if not told and on_wait is not None:
                    on_wait()
                told = True
                time.sleep(0.5)
    import fcntl
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        if on_wait is not None:
            on_wait()
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)


def _release(handle) -> None:
    if os.name == "nt":
        import msvcrt
        handle.seek(0)
        msvcrt.locking(handle.fileno(), msvcrt.LK_UNLCK, 1)
    else:
        import fcntl
        fcntl.flock(handle.fileno(), fcntl.LOCK_UN)
