"""The built-in EV e-compressor system: MotorLoad -> Unbalance -> RotorBearing.

    MotorLoad ──omega, alpha────────────────────────────► RotorBearing
        │                                                    ▲
        └──omega, alpha, rotor_angle──► Unbalance ──F_rot, F_rot_phase
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from .errors import HarnessError
from .ssp import Component, Connection, Connector, System

ROOT = Path(__file__).resolve().parents[1]
SSP_NAME = "EVCompressor.ssp"
COMPONENTS = ("MotorLoad", "Unbalance", "RotorBearing")

CONNECTIONS = [
    Connection("MotorLoad", "omega", "Unbalance", "omega"),
    Connection("MotorLoad", "alpha", "Unbalance", "alpha"),
    Connection("MotorLoad", "rotor_angle", "Unbalance", "rotor_angle"),
    Connection("MotorLoad", "omega", "RotorBearing", "omega"),
    Connection("MotorLoad", "alpha", "RotorBearing", "alpha"),
    Connection("Unbalance", "F_rot", "RotorBearing", "F_rot"),
    Connection("Unbalance", "F_rot_phase", "RotorBearing", "F_rot_phase"),
]
#: values the system sets (beyond each FMU's own defaults)
PARAMETERS = {
    "RotorBearing": {"unbalance": 0.0},     # the unbalance is the Unbalance FMU's
    "Unbalance": {"unbalance": 0.0, "rotor_mass": 1.2},
}
DEFAULT_STOP_TIME = 0.5
DEFAULT_STEP = 1e-4


def dist_dir() -> Path:
    return Path(os.environ.get("ROTORBEARING_DIST", ROOT / "dist"))


def builtin_system(fmu_dir: Path) -> System:
    """The system description, with connectors typed from the FMUs' own tables."""
    sys.path.insert(0, str(ROOT / "fmu_src"))
    try:
        import importlib
        components = []
        for name in COMPONENTS:
            table = importlib.import_module(name).VARIABLES
            connected = {c.start_connector for c in CONNECTIONS if c.start_element == name} | \
                        {c.end_connector for c in CONNECTIONS if c.end_element == name}
            connectors = [Connector(v.name, v.causality, "Integer" if v.integer else "Real", v.unit or None)
                          for v in table if v.name in connected]
            components.append(Component(name, f"resources/{name}.fmu", connectors, dict(PARAMETERS.get(name, {})),
                                        fmu_path=Path(fmu_dir) / f"{name}.fmu"))
    finally:
        sys.path.remove(str(ROOT / "fmu_src"))
    from rotorbearing.fmi_variables import UNITS
    units = {c.unit for comp in components for c in comp.connectors if c.unit}
    return System("EVCompressor", components, list(CONNECTIONS), 0.0, DEFAULT_STOP_TIME,
                  {u: UNITS[u] for u in units})


def _stale(path: Path) -> bool:
    """Whether the FMUs in ``path`` carry another core than the sources here."""
    import json
    import zipfile
    try:
        sys.path.insert(0, str(ROOT))
        import build_fmu
        expected = build_fmu.core_module_name()
    except Exception:
        return False            # no sources beside the package (an installed copy): nothing to compare
    finally:
        sys.path.remove(str(ROOT))
    try:
        with zipfile.ZipFile(path) as ssp, zipfile.ZipFile(ssp.open("resources/RotorBearing.fmu")) as fmu:
            return json.loads(fmu.read("resources/core.json"))["module"] != expected
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return True


def default_ssp(build_if_missing: bool = True) -> Path:
    """dist/EVCompressor.ssp, built (with the FMUs) when it is missing or was
    built from other sources than these."""
    path = dist_dir() / SSP_NAME
    if build_if_missing and (not path.is_file() or _stale(path)):
        run = subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--dest", str(dist_dir())],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise HarnessError(f"building the FMUs failed: {run.stderr.strip()}")
    if not path.is_file():
        raise HarnessError(f"{path} does not exist: run `python build_fmu.py` first")
    return path
