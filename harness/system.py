"""Where the harness finds the built-in system (``dist/EVCompressor.ssp``),
built on demand and rebuilt when ``dist/`` was built from other sources.
The system itself is described in ``builtin_system``."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from .errors import HarnessError
from .builtin_system import COMPONENTS, CONNECTIONS, DEFAULT_STOP_TIME, FMU_SRC, PARAMETERS, SSP_NAME  # noqa: F401
from .builtin_system import builtin_system  # noqa: F401  (part of the harness's interface)

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_STEP = 1e-4


def dist_dir() -> Path:
    return Path(os.environ.get("ROTORBEARING_DIST", ROOT / "dist"))


def _stale(path: Path) -> bool:
    """Whether the FMUs in ``path`` carry another core than the sources here."""
    import json
    import zipfile
    sys.path.insert(0, str(FMU_SRC))
    try:
        import fmu_bundle
        expected = fmu_bundle.core_module_name()
    except Exception:
        return False            # no sources beside the package (an installed copy): nothing to compare
    finally:
        sys.path.remove(str(FMU_SRC))
    try:
        with zipfile.ZipFile(path) as ssp, zipfile.ZipFile(ssp.open("resources/RotorBearing.fmu")) as fmu:
            return json.loads(fmu.read("resources/core.json"))["module"] != expected
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return True


def default_ssp(build_if_missing: bool = True, native: bool = False) -> Path:
    """dist/EVCompressor.ssp (with ``native``: dist/native/EVCompressor.ssp, the
    same system on the native FMI 2.0 FMUs), built (with the FMUs) when it is
    missing or was built from other sources than these."""
    python_ssp = dist_dir() / SSP_NAME
    path = dist_dir() / "native" / SSP_NAME if native else python_ssp
    # one build writes both systems: the native one is stale when it is older than the other
    stale = not path.is_file() or _stale(python_ssp) or (
        native and python_ssp.is_file() and path.stat().st_mtime < python_ssp.stat().st_mtime)
    if build_if_missing and stale:
        run = subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--dest", str(dist_dir())],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise HarnessError(f"building the FMUs failed: {run.stderr.strip()}")
    if not path.is_file():
        raise HarnessError(f"{path} does not exist: run `python build_fmu.py` first")
    return path
