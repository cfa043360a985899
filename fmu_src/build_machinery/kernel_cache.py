"""The compiled kernels an FMU's first start needs, compiled at build time and carried in the FMU.

numba keeps a function's machine code in ``__pycache__`` beside its module,
in an index keyed by the source's content hash, the signature and the CPU
(target triple, CPU name and features).  The build starts the FMU once in a
fresh process, as a host would (instantiate, initialize, one doStep), with an
empty core cache; what numba wrote there goes into the FMU beside the bundled
core (each ``__pycache__`` of ``resources/core/<module>/``).  On a machine with the build's
CPU the first start then loads the kernels instead of compiling them; on any
other CPU numba finds no entry for it and compiles, as without them.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

#: what numba writes: the index and the data of each compiled function
SUFFIXES = (".nbi", ".nbc")

_FIRST_START = """
import sys
import fmpy
from fmpy.fmi2 import FMU2Slave
path, name = sys.argv[1], sys.argv[2]
md = fmpy.read_model_description(path)
fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(path, sys.argv[3]), modelIdentifier=name,
                instanceName="build")
fmu.instantiate()
fmu.setupExperiment(startTime=0.0)
fmu.enterInitializationMode()
fmu.exitInitializationMode()
fmu.doStep(0.0, float(md.defaultExperiment.stepSize))
fmu.getReal([v.valueReference for v in md.modelVariables if v.type == "Real"])
fmu.terminate()
fmu.freeInstance()
"""


class KernelCacheError(Exception):
    pass


def first_start_kernels(fmu: Path, name: str) -> dict[str, bytes]:
    """{path inside the core package: content} of what numba compiles at the first start of ``fmu`` (model
    ``name``)."""
    with zipfile.ZipFile(fmu) as z:
        module = json.loads(z.read("resources/core.json"))["module"]
    with tempfile.TemporaryDirectory(prefix=f"kernels-{name}-") as temp:
        temp = Path(temp)
        env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "ROTORBEARING_DISABLE_JIT")}
        env.update(ROTORBEARING_CACHE_DIR=str(temp / "cores"), ROTORBEARING_FMU_QUIET="1")
        run = subprocess.run([sys.executable, "-c", _FIRST_START, str(fmu), name, str(temp / "unzipped")],
                             capture_output=True, text=True, timeout=900, env=env)
        if run.returncode != 0:
            raise KernelCacheError(f"the first start of {fmu.name} failed: {run.stderr.strip()[-2000:]}")
        package = temp / "cores" / module
        if not package.is_dir():
            return {}
        # each sub-package of the core keeps its kernels in its own __pycache__
        return {p.relative_to(package).as_posix(): p.read_bytes() for p in sorted(package.rglob("__pycache__/*"))
                if p.suffix in SUFFIXES}


def add_kernels(fmu: Path, name: str) -> int:
    """Put the first start's compiled kernels into ``fmu`` (rewritten in place); their number."""
    kernels = first_start_kernels(fmu, name)
    if not kernels:
        return 0
    with zipfile.ZipFile(fmu) as z:
        module = json.loads(z.read("resources/core.json"))["module"]
    with zipfile.ZipFile(fmu, "a", zipfile.ZIP_DEFLATED) as z:
        for inside, data in kernels.items():
            z.writestr(f"resources/core/{module}/{inside}", data)
    return len(kernels)
