"""The one place that decides how the kernels are compiled.

``ROTORBEARING_DISABLE_JIT=1`` runs every kernel as plain Python (for a
traceback, a debugger or coverage); numba is then not imported at all.
Otherwise kernels are compiled by numba with ``cache=True``, so a second
process loads the machine code instead of compiling again.
"""
import os

JIT_DISABLED = os.environ.get("ROTORBEARING_DISABLE_JIT", "0").strip().lower() not in ("", "0", "false", "no")

if JIT_DISABLED:
    def njit(*args, **kwargs):
        if len(args) == 1 and callable(args[0]) and not kwargs:
            return args[0]
        return lambda func: func
else:
    import numba

    def njit(*args, **kwargs):
        kwargs.setdefault("cache", True)
        kwargs.setdefault("nogil", True)
        kwargs.setdefault("error_model", "numpy")
        return numba.njit(*args, **kwargs)
