"""Where the harness finds the built-in systems (``dist/EVCompressor.ssp``, ``dist/EVCompressor2B.ssp``),
built on demand and rebuilt when ``dist/`` was built from other sources.
The systems themselves are described in ``builtin_system``."""
from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import tempfile
import time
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
    source = FMU_SRC / "build_machinery" / "build_inputs.py"
    if not source.is_file():
        return False            # no sources beside the package (an installed copy): nothing to compare
    spec = importlib.util.spec_from_file_location("rotorbearing_build_inputs", source)
    build_inputs = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(build_inputs)     # the build's own module, not a copy: one digest
    return build_inputs.recorded_digest(dist) != build_inputs.inputs_digest()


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
        errors = build_dist(dist_dir())
        notes = " ".join(line for line in errors.splitlines() if ssp_name in line)
    if not path.is_file():
        raise HarnessError(f"{path} does not exist: " + (notes or "run `python build_fmu.py` first"))
    return path


#: what the first build takes on a 2-core machine, as the message says it [min]
FIRST_BUILD_MINUTES = 2


def build_dist(dist: Path, stream=None) -> str:
    """Build every FMU and system into ``dist`` (``build_fmu.py --if-stale``: a build running beside
    this one is waited for, not repeated), saying on ``stream`` (stderr) what it builds while it
    builds it; its warnings (stderr) are returned, a failure raised as HarnessError."""
    stream = stream if stream is not None else sys.stderr
    start = time.perf_counter()
    print(f"building the FMUs and systems into {dist} (on the first run, or after the sources changed: about "
          f"{FIRST_BUILD_MINUTES} minutes)", file=stream, flush=True)
    with tempfile.TemporaryFile("w+", encoding="utf-8") as errors:
        with subprocess.Popen([sys.executable, "-u", str(ROOT / "build_fmu.py"), "--dest", str(dist), "--if-stale"],
                              stdout=subprocess.PIPE, stderr=errors, text=True) as build:
            for line in build.stdout:
                print(f"  {line.rstrip()}", file=stream, flush=True)
        errors.seek(0)
        said = errors.read().strip()
    if build.returncode != 0:
        raise HarnessError(f"building the FMUs failed: {said}")
    print(f"built in {time.perf_counter() - start:.0f} s", file=stream, flush=True)
    return said
