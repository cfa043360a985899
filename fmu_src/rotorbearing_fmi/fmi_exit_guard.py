"""Keep a Python host from crashing at exit after using a pythonfmu FMU.

pythonfmu 0.7's export library holds a static ``shared_ptr``; if the library
is still loaded when the process exits (a host that never unloads it, or a
library that glibc cannot unload once numba's LLVM has bound to its unique
C++ symbols), its destructor function resets that pointer *after* the C++
runtime has already destroyed it, and the process aborts with heap
corruption.  Calling the library's own ``finalizePythonInterpreter`` from a
Python ``atexit`` handler resets the pointer while it is still alive, so the
late reset finds nothing to do.

Only where the process's main thread started Python (a Python host): in a
C host pythonfmu's own thread runs Py_Finalize, and must be left alone.

FMUs built with the project's launcher (fmu_src/launcher/) need none of
this: their binary is the launcher, which exports no
``finalizePythonInterpreter`` and clears pythonfmu's state itself at exit, so
the hook finds nothing to call.  It stays for FMUs built without a C compiler.
"""
import atexit
import ctypes
import os
import sys
import threading
from pathlib import Path

_libraries: set[str] = set()


def _library_path(resources: str, model_identifier: str):
    folder = {"linux": "linux64", "darwin": "darwin64"}.get(sys.platform)
    if folder is None:
        return None   # Windows unloads DLLs in another order; no such crash there
    suffix = ".dylib" if folder == "darwin64" else ".so"
    path = Path(resources).resolve().parent / "binaries" / folder / f"{model_identifier}{suffix}"
    return str(path) if path.is_file() else None


def _finalize_libraries():
    if threading.main_thread().native_id != os.getpid():
        return
    for path in sorted(_libraries):
        try:
            library = ctypes.CDLL(path, mode=os.RTLD_NOLOAD | os.RTLD_LAZY)
        except OSError:
            continue  # already unloaded: nothing can go wrong any more
        finalize = getattr(library, "finalizePythonInterpreter", None)
        if finalize is not None:
            finalize()


def guard(resources, model_identifier: str) -> None:
    """Register this FMU's export library for the exit-time reset."""
    if not resources:
        return
    path = _library_path(resources, model_identifier)
    if path is None or path in _libraries:
        return
    if not _libraries:
        atexit.register(_finalize_libraries)
    _libraries.add(path)
