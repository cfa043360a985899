"""Load the model core that an FMU of this project carries.

Each FMU bundles the core package under a name unique to its content
(``resources/core/rotorbearing_<hash>``, named in ``resources/core.json``),
so FMUs of different versions never share a module in one process.  The
package is copied once to a per-user folder that survives re-extraction of
the FMU, and imported from there: numba then keeps its compiled kernels
beside it and a second run does not compile again.

Where no bundle is present (the slave run from the source tree) the
installed ``rotorbearing`` package is used.

The interface, ``load_core(slave_file)``, must stay stable: FMUs of
different versions may share this module in one process.
"""
import importlib
import importlib.util
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

CACHE_ENV = "ROTORBEARING_CACHE_DIR"


def cache_root() -> Path:
    """Where bundled cores (and their numba caches) are kept."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rotorbearing" / "fmu-cores"


def _stable_copy(source: Path, name: str):
    """The folder holding a stable copy of package ``name``, or None if it cannot be made."""
    root = cache_root()
    target = root / name
    if (target / "__init__.py").is_file():
        return root
    try:
        root.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=root))
        shutil.copytree(source, staging / name)
        try:
            os.rename(staging / name, target)    # atomic; loses a race harmlessly
        except OSError:
            pass
        shutil.rmtree(staging, ignore_errors=True)
    except OSError:
        return None
    return root if (target / "__init__.py").is_file() else None


def load_core(slave_file):
    """The core package for the slave defined in ``slave_file``, with its
    ``fmi_slave`` module loaded."""
    resources = Path(slave_file).resolve().parent
    manifest = resources / "core.json"
    if not manifest.is_file():
        name = "rotorbearing"
    else:
        name = json.loads(manifest.read_text(encoding="utf-8"))["module"]
        if name not in sys.modules:
            bundled = resources / "core"
            folder = _stable_copy(bundled / name, name) or bundled
            spec = importlib.util.spec_from_file_location(
                name, folder / name / "__init__.py", submodule_search_locations=[str(folder / name)])
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            try:
                spec.loader.exec_module(module)
            except BaseException:
                del sys.modules[name]
                raise
    core = importlib.import_module(name)
    importlib.import_module(name + ".fmi_slave")
    return core
