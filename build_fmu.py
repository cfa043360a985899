"""Build the project's FMUs (FMI 2.0 co-simulation, pythonfmu) into dist/.

    python build_fmu.py [--dest DIR] [NAME ...]

Each FMU carries the model core under a name unique to its content, plus
the small loader that imports it (see fmu_src/rotorbearing_fmu_loader.py).
Its binary is the project's launcher, which starts the Python recorded at
build time in a host that has none (see fmu_src/launcher_build.py).
pythonfmu writes a bare modelDescription.xml; this script completes it from
the slave's variable table: units and their definitions, min/max of the
parameters, and a full ModelStructure (Outputs, InitialUnknowns).
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

ROOT = Path(__file__).resolve().parent
FMU_SRC = ROOT / "fmu_src"
sys.path.insert(0, str(FMU_SRC))
from fmu_bundle import stage_bundle  # noqa: E402  (fmu_src/ is not a package)
from launcher_build import with_launcher  # noqa: E402
from rotorbearing_fmi.fmi_variables import UNITS  # noqa: E402

#: FMU name -> slave script; the class in the script has the FMU's name
FMUS = {name: FMU_SRC / f"{name}.py" for name in ("RotorBearing", "MotorLoad", "Unbalance")}


class BuildError(Exception):
    pass


# -- modelDescription completion -----------------------------------------------
def _format(value) -> str:
    return str(value) if isinstance(value, int) else f"{value:.16g}"


def _unit_definitions(units) -> ET.Element:
    node = ET.Element("UnitDefinitions")
    for unit in sorted(units):
        exponents = dict(UNITS[unit])
        element = ET.SubElement(node, "Unit", name=unit)
        # BaseUnit exponents are integers in FMI 2.0; N/m^1.5 has none, so it stays bare
        if all(float(v).is_integer() for k, v in exponents.items() if k != "factor"):
            ET.SubElement(element, "BaseUnit", {k: _format(v if k == "factor" else int(v))
                                                for k, v in exponents.items()})
    return node


def complete_model_description(xml_text: bytes, variables, parameter_bounds) -> bytes:
    """Add units, bounds and ModelStructure to pythonfmu's modelDescription.xml."""
    root = ET.fromstring(xml_text)
    spec = {v.name: v for v in variables}
    model_variables = root.find("ModelVariables")
    index = {}
    for i, sv in enumerate(model_variables.findall("ScalarVariable"), start=1):
        name = sv.get("name")
        if name not in spec:
            raise BuildError(f"variable {name!r} is not in the slave's variable table")
        index[name] = i
        var = spec[name]
        typed = sv[0]
        if var.unit and typed.tag == "Real":
            typed.set("unit", var.unit)
        if name in parameter_bounds:
            lo, hi = parameter_bounds[name]
            typed.set("min", _format(lo))
            typed.set("max", _format(hi))
    missing = set(spec) - set(index)
    if missing:
        raise BuildError(f"variables {sorted(missing)} are in the table but not in the FMU")

    units = {v.unit for v in variables if v.unit and not v.integer}
    if units:
        position = list(root).index(root.find("CoSimulation")) + 1
        root.insert(position, _unit_definitions(units))

    structure = root.find("ModelStructure")
    for child in list(structure):
        structure.remove(child)
    outputs = [v for v in variables if v.causality == "output"]
    if outputs:
        node = ET.SubElement(structure, "Outputs")
        for v in outputs:
            # most outputs come from the state at the last communication point (no feedthrough)
            deps = " ".join(str(index[d]) for d in sorted(v.output_dependencies, key=index.get))
            ET.SubElement(node, "Unknown", index=str(index[v.name]), dependencies=deps)
        node = ET.SubElement(structure, "InitialUnknowns")
        for v in sorted(outputs, key=lambda v: index[v.name]):
            deps = " ".join(str(index[d]) for d in sorted(v.initial_dependencies, key=index.get))
            ET.SubElement(node, "Unknown", index=str(index[v.name]), dependencies=deps)
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def _load_slave_module(script: Path):
    sys.path.insert(0, str(script.parent))
    try:
        return importlib.import_module(script.stem)
    finally:
        sys.path.remove(str(script.parent))


def build(name: str, dest: Path) -> Path:
    from pythonfmu.builder import FmuBuilder
    from rotorbearing import parameters

    if not FmuBuilder.has_binary():
        import pythonfmu
        raise BuildError(f"pythonfmu at {Path(pythonfmu.__file__).parent} has no export library for this "
                         f"platform (is it the copy embedded in an FMU, loaded by this process?)")
    script = FMUS[name]
    module = _load_slave_module(script)
    variables = getattr(module, name).VARIABLES
    bounds = {}
    from rotorbearing.motor import MOTOR_RANGES
    from rotorbearing.unbalance import UNBALANCE_RANGES
    ranges = {"RotorBearing": parameters.RANGES, "MotorLoad": MOTOR_RANGES, "Unbalance": UNBALANCE_RANGES}[name]
    for v in variables:
        if v.bounds is not None:
            bounds[v.name] = v.bounds
        elif v.causality == "parameter" and v.name in ranges:
            lo, _, hi, _ = ranges[v.name]
            bounds[v.name] = (lo, hi)
        elif v.causality == "parameter" and v.name in ("n_balls", "use_speed_command"):
            bounds[v.name] = (1, parameters.MAX_BALLS) if v.name == "n_balls" else (0, 1)

    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"build-{name}-") as temp:
        temp = Path(temp)
        staging = temp / "staging"
        staging.mkdir()
        project_files = stage_bundle(staging)
        raw = FmuBuilder.build_FMU(script, dest=temp / "raw", project_files=project_files,
                                   canGetAndSetFMUstate=True, canSerializeFMUstate=True,
                                   canHandleVariableCommunicationStepSize=True)
        final = dest / f"{name}.fmu"
        partial = dest / f".{name}.fmu.partial"
        with zipfile.ZipFile(raw) as source, zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as target:
            for item, data in with_launcher(source, name):   # the launcher in front of pythonfmu's binary
                if item.filename == "modelDescription.xml":
                    data = complete_model_description(data, variables, bounds)
                target.writestr(item, data, compress_type=zipfile.ZIP_DEFLATED)
        os.replace(partial, final)   # atomic: never a half-written FMU in dist/
    return final


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Build the project's FMUs into a folder.")
    parser.add_argument("names", nargs="*", metavar="NAME", help=f"FMUs to build (default: all of {', '.join(FMUS)})")
    parser.add_argument("--dest", type=Path, default=ROOT / "dist", help="output folder (default: dist/)")
    args = parser.parse_args(argv)
    names = args.names or list(FMUS)
    unknown = [n for n in names if n not in FMUS]
    if unknown:
        print(f"build_fmu: unknown FMU {unknown[0]!r}; known: {', '.join(FMUS)}", file=sys.stderr)
        return 2
    sys.path.insert(0, str(ROOT))
    for name in names:
        try:
            path = build(name, args.dest)
        except Exception as error:  # one line for the user, not a traceback
            print(f"build_fmu: building {name} failed: {type(error).__name__}: {error}", file=sys.stderr)
            return 1
        print(f"built {path}")
    if set(names) == set(FMUS):
        try:
            path = build_system(args.dest)
        except Exception as error:
            print(f"build_fmu: building the SSP failed: {type(error).__name__}: {error}", file=sys.stderr)
            return 1
        print(f"built {path}")
    return 0


def build_system(dest: Path) -> Path:
    """dist/EVCompressor.ssp: the built-in system with its three FMUs."""
    from harness.builtin_system import SSP_NAME, builtin_system
    from harness.ssp import write_ssp
    return write_ssp(builtin_system(dest), dest / SSP_NAME)


if __name__ == "__main__":
    sys.exit(main())
