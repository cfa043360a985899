"""Where a computation's time goes: seconds added up under a name, when asked for."""
from __future__ import annotations

import time
from contextlib import contextmanager


@contextmanager
def timed(timing: dict | None, part: str):
    """Add the wall time of the block to ``timing[part]`` (nothing without a dict)."""
    if timing is None:
        yield
        return
    start = time.perf_counter()
    try:
        yield
    finally:
        timing[part] = timing.get(part, 0.0) + time.perf_counter() - start
