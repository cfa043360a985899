"""Co-simulation harness on fmpy: couples the FMUs, runs studies, post-processes.

The layout says what may use what: ``engine`` (FMU instances, SSP, the built-in system, the
master, results) and ``analysis`` (signals, diagnosis, figures) stand on the core and the base
modules (errors, progress, timing); ``methods`` (what studies share) stands on those; each of
``studies`` on all of them but no other study; the CLI and the bench on top.
"""
from __future__ import annotations

from harness.engine.master import ALGORITHMS, co_simulate  # noqa: F401
from harness.engine.run import ENGINES, simulate
from harness.engine.ssp import read_system
from harness.engine.system import DEFAULT_STEP, DEFAULT_STOP_TIME, default_ssp  # noqa: F401
from harness.errors import FMUCallError, HarnessError, UserError

__all__ = ["ALGORITHMS", "ENGINES", "FMUCallError", "HarnessError", "UserError", "read_system", "simulate"]
