"""Where the harness finds the built-in systems (``dist/EVCompressor.ssp``, ``dist/EVCompressor2B.ssp``),
built on demand and rebuilt when ``dist/`` was built from other sources.
The systems themselves are described in ``builtin_system``."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from harness.errors import HarnessError
from harness.engine.builtin_system import COMPONENTS, CONNECTIONS, DEFAULT_STOP_TIME, FMU_SRC, PARAMETERS, SSP_NAME  # noqa: F401
from harness.engine.builtin_system import SYSTEMS, builtin_system  # noqa: F401  (part of the harness's interface)

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_STEP = 1e-4


def dist_dir() -> Path:
    return Path(os.environ.get("ROTORBEARING_DIST", ROOT / "dist"))


def is_stale(dist: Path) -> bool:
    """Whether ``dist`` was built from other sources than these (any file that goes into an
    FMU: the core, the C sources, the launcher, the build machinery; see fmu_src/build_machinery/build_inputs.py)."""
    sys.path.insert(0, str(FMU_SRC / "build_machinery"))
    try:
        import build_inputs
        expected = build_inputs.inputs_digest()
    except Exception:
        return False            # no sources beside the package (an installed copy): nothing to compare
    finally:
        sys.path.remove(str(FMU_SRC / "build_machinery"))
    return build_inputs.recorded_digest(dist) != expected


def default_ssp(build_if_missing: bool = True, native: bool = False, name: str = "EVCompressor") -> Path:
    """dist/EVCompressor.ssp (with ``native``: dist/native/EVCompressor.ssp, the
    same system on the native FMI 2.0 FMUs), built (with the FMUs) when it is
    missing or was built from other sources than these; ``name`` another of
    the built-in systems (``builtin_system.SYSTEMS``), e.g. EVCompressor2B."""
    ssp_name = SYSTEMS[name].ssp_name
    path = dist_dir() / "native" / ssp_name if native else dist_dir() / ssp_name
    stale = not path.is_file() or is_stale(dist_dir())
    notes = ""
    if build_if_missing and stale:
        run = subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--dest", str(dist_dir())],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise HarnessError(f"building the FMUs failed: {run.stderr.strip()}")
        notes = " ".join(line for line in run.stderr.splitlines() if ssp_name in line)
    if not path.is_file():
        raise HarnessError(f"{path} does not exist: " + (notes or "run `python build_fmu.py` first"))
    return path
