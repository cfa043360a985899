"""EVCompressor.fmu: the built-in system as one FMI 2.0 co-simulation FMU.

The packer is fmu-manipulation-toolbox's FMU container (its own C loop, with
linux64 and win64 binaries): a tool that imports FMUs but not SSPs drops in
the whole drivetrain.  The container steps its FMUs at a fixed inner step;
a communication step is a whole number of inner steps.

The coupling is the harness's Jacobi scheme (harness/master.py), bit for bit.
The container's parallel mode sets every input from the outputs of the last
inner step, so the Unbalance force (direct feedthrough, current within the
step in the harness) would reach RotorBearing one step late.  So the
components after the first in dependency order (Unbalance, RotorBearing) go
into an inner container stepped sequentially, and that one steps in
parallel with the first (MotorLoad, which takes the friction of t_n).  This
holds while the inner links start at feedthrough components, as here.
"""
from __future__ import annotations

import logging
import os
import shutil
import tempfile
import zipfile
from contextlib import contextmanager
from pathlib import Path
from xml.etree import ElementTree as ET

CONTAINER_NAME = "EVCompressor"
INNER_NAME = "Rotor"
INNER_STEP = 1e-4      # s, the harness's default step
#: MotorLoad's parameters exposed with its one unconnected input, speed_command: the switch that
#: makes the drive follow it, and the compressor's load torque T0 + k*omega^2
EXPOSED_PARAMETERS = ("use_speed_command", "load_torque_constant", "load_torque_coefficient")
#: the packer writes license="Proprietary" and the builder's login as the author
ATTRIBUTES = {"author": "rotorbearing project",
              "license": "MIT (the models); BSD-2-Clause (the container runtime, Renault SAS)"}


class ContainerBuildError(Exception):
    pass


@contextmanager
def _quiet_packer():
    """The packer logs every unconnected port; those of RotorBearing keep their defaults by design,
    as in the harness.  Its real failures are exceptions."""
    log = logging.getLogger("fmu_manipulation_toolbox")
    level, propagate = log.level, log.propagate
    log.setLevel(logging.CRITICAL)
    log.propagate = False
    try:
        yield
    finally:
        log.setLevel(level)
        log.propagate = propagate


def _start_values(container, component, starts):
    for name, value in {**component.parameters, **starts.get(component.name, {})}.items():
        container.add_start_value(f"{component.name}.fmu", name, repr(value))


def _packer_licence() -> str:
    from importlib.metadata import distribution
    dist = distribution("fmu-manipulation-toolbox")
    for name in dist.files or ():
        if Path(name).name.upper().startswith("LICENSE"):
            return name.read_text()
    raise ContainerBuildError("fmu-manipulation-toolbox is installed without its licence file")


def _write_with_attributes(packed: Path, target: Path):
    """The packed FMU with ATTRIBUTES, and the packer's licence beside its binaries (BSD-2-Clause
    asks that a binary redistribution carries it)."""
    with zipfile.ZipFile(packed) as source, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as out:
        out.writestr("documentation/licenses/fmu-manipulation-toolbox.txt", _packer_licence())
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                root = ET.fromstring(data)
                root.attrib.update(ATTRIBUTES)
                data = ET.tostring(root, encoding="UTF-8", xml_declaration=True)
            out.writestr(item, data, compress_type=zipfile.ZIP_DEFLATED)


def build_container(system, order, outputs_of: str, path: Path, step: float = INNER_STEP,
                    starts: dict | None = None) -> Path:
    """Pack ``system`` (its components' ``fmu_path`` set) into ``path``.

    ``order`` is the harness's dependency order; the container's inputs are the first
    component's unconnected inputs (and EXPOSED_PARAMETERS), its outputs every output of
    ``outputs_of`` under the same names.  ``starts`` ({component: {variable: value}}) adds
    start values to the system's own."""
    from fmpy import read_model_description
    from fmu_manipulation_toolbox.container import FMUContainer, FMUContainerError

    if not step > 0.0:
        raise ContainerBuildError(f"step = {step!r} is not allowed: must be > 0 [s]")
    starts = starts or {}
    drive, inner = order[0], list(order[1:])
    if outputs_of not in inner:
        raise ContainerBuildError(f"outputs_of = {outputs_of!r} is not allowed: must be one of {', '.join(inner)}")
    components = {c.name: c for c in system.components}
    connected = {(c.end_element, c.end_connector) for c in system.connections}
    path = Path(path)
    with tempfile.TemporaryDirectory(prefix="container-") as work, _quiet_packer():
        work = Path(work)
        for name in order:
            shutil.copy2(components[name].fmu_path, work / f"{name}.fmu")
        variables = {name: read_model_description(str(work / f"{name}.fmu")).modelVariables for name in order}
        outputs = [v.name for v in variables[outputs_of] if v.causality == "output"]
        try:
            rotor = FMUContainer(INNER_NAME, work, fmi_version=2)
            for name in inner:
                rotor.get_fmu(f"{name}.fmu")
            container = FMUContainer(CONTAINER_NAME, work, fmi_version=2)
            container.get_fmu(f"{drive}.fmu")
            for con in system.connections:
                start, end = f"{con.start_element}.fmu", f"{con.end_element}.fmu"
                if con.start_element == drive:      # drive -> rotor: an input of the rotor, fanned out
                    port = f"{drive}.{con.start_connector}"
                    rotor.add_input(port, end, con.end_connector)
                elif con.end_element == drive:      # rotor -> drive: the friction feedback
                    rotor.add_output(start, con.start_connector, f"{con.start_element}.{con.start_connector}")
                else:
                    rotor.add_link(start, con.start_connector, end, con.end_connector)
            for name in outputs:
                rotor.add_output(f"{outputs_of}.fmu", name, name)
            for name in inner:
                _start_values(rotor, components[name], starts)
            rotor.make_fmu(f"{INNER_NAME}.fmu", step_size=step, sequential=True)

            container.get_fmu(f"{INNER_NAME}.fmu")
            linked = set()
            for con in system.connections:
                if con.start_element == drive and con.start_connector not in linked:
                    linked.add(con.start_connector)
                    container.add_link(f"{drive}.fmu", con.start_connector, f"{INNER_NAME}.fmu",
                                       f"{drive}.{con.start_connector}")
                elif con.end_element == drive:
                    container.add_link(f"{INNER_NAME}.fmu", f"{con.start_element}.{con.start_connector}",
                                       f"{drive}.fmu", con.end_connector)
            for v in variables[drive]:
                if (v.causality == "input" and (drive, v.name) not in connected) or v.name in EXPOSED_PARAMETERS:
                    container.add_input(v.name, f"{drive}.fmu", v.name)
            for name in outputs:
                container.add_output(f"{INNER_NAME}.fmu", name, name)
            _start_values(container, components[drive], starts)
            container.make_fmu(f"{CONTAINER_NAME}.fmu", step_size=step, mt=False, profiling=False,
                               sequential=False)
        except FMUContainerError as error:
            raise ContainerBuildError(f"packing {CONTAINER_NAME}.fmu failed: {error}") from None
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_name(f".{path.name}.partial")
        _write_with_attributes(work / f"{CONTAINER_NAME}.fmu", partial)
        os.replace(partial, path)     # atomic: never a half-written FMU in dist/
    return path
