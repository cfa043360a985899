"""A per-user cache of computed results, keyed by everything that determines them.

A result is stored under the SHA-256 of its inputs and of the code that
computes it: the sources of the core package and of the harness modules
named by the caller, and the versions of Python, numpy and numba and the
platform (the same sources may round differently on another machine or
library).  Editing the core or those modules therefore misses the cache
instead of returning a stale result.

Files are written to a temporary name in the same folder and renamed into
place, so concurrent writers (each writing the same bytes for the same key)
and a process killed while writing never leave a partial file under a
key's name.  A file that still does not read back (a disk full, a hand
edit) is a miss: the caller's ``check`` validates every field before the
result is used, and the result is computed again and rewritten.

``ROTORBEARING_RESULT_CACHE`` names the folder (``off``: no cache); else
``$XDG_CACHE_HOME/rotorbearing/results``, else ``~/.cache/rotorbearing/results``.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import platform
import sys
from pathlib import Path

CACHE_ENV = "ROTORBEARING_RESULT_CACHE"
#: the layout of the stored files; a change of it misses every older entry
FORMAT = 1


def cache_dir() -> Path | None:
    """The cache folder, or None when the cache is off."""
    chosen = os.environ.get(CACHE_ENV, "").strip()
    if chosen.lower() == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rotorbearing" / "results"


@functools.lru_cache(maxsize=None)
def code_version(modules: tuple[str, ...]) -> str:
    """SHA-256 of the core package's sources, of ``modules``' sources (module names)
    and of the interpreter, libraries and platform that run them."""
    import importlib

    import numpy

    import rotorbearing
    from rotorbearing._jit import JIT_DISABLED
    digest = hashlib.sha256()
    core = Path(rotorbearing.__file__).parent
    files = sorted(core.rglob("*.py")) + [Path(importlib.import_module(m).__file__) for m in modules]
    for path in files:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    numba_version = "none"
    if not JIT_DISABLED:
        import numba
        numba_version = numba.__version__
    runtime = [sys.version, platform.machine(), sys.platform, numpy.__version__, numba_version, str(JIT_DISABLED)]
    digest.update("\0".join(runtime).encode())
    return digest.hexdigest()


def key(kind: str, inputs, modules: tuple[str, ...]) -> str | None:
    """The cache key of a ``kind`` of result computed from ``inputs`` (JSON-able) by ``modules``,
    or None for inputs that JSON cannot hold exactly (a NaN, an infinity: never cached, so
    the computation itself refuses them by name)."""
    try:
        text = json.dumps({"format": FORMAT, "kind": kind, "code": code_version(tuple(modules)), "inputs": inputs},
                          sort_keys=True, allow_nan=False)
    except (TypeError, ValueError):
        return None
    return hashlib.sha256(text.encode()).hexdigest()


def _path(kind: str, name: str | None) -> Path | None:
    folder = cache_dir()
    return None if folder is None or name is None else folder / kind / f"{name}.json"


def load(kind: str, name: str | None, check):
    """``check(payload)`` of the entry ``name`` (a ``key``), or None when it is missing,
    unreadable or refused by ``check`` (which raises ValueError, TypeError or KeyError)."""
    path = _path(kind, name)
    if path is None:
        return None
    try:
        document = json.loads(path.read_bytes())
        if document["format"] != FORMAT or document["key"] != name:
            return None
        return check(document["payload"])
    except (OSError, ValueError, TypeError, KeyError, IndexError):
        return None


def store(kind: str, name: str | None, payload) -> None:
    """Keep ``payload`` (JSON-able; floats are written exactly) as the entry ``name``.
    A cache that cannot be written is no error: the result was computed anyway."""
    path = _path(kind, name)
    if path is None:
        return
    from harness.files import atomic_write
    try:
        data = json.dumps({"format": FORMAT, "key": name, "payload": payload}, allow_nan=False).encode()
        atomic_write(path, lambda f: f.write(data))
    except (OSError, ValueError):       # not writable, or a figure that JSON cannot hold exactly
        pass
