import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    """The project's FMUs, built once per test session into a temporary folder."""
    import build_fmu
    dest = tmp_path_factory.mktemp("dist")
    assert build_fmu.main(["--dest", str(dest)]) == 0
    return dest


@pytest.fixture(scope="session")
def rotor_bearing_fmu(fmu_dir):
    return str(fmu_dir / "RotorBearing.fmu")
