"""The system FMUs, EVCompressor.fmu and EVCompressor2B.fmu: each built-in system as one FMI 2.0 co-simulation FMU.

The FMU is the project's own composite (fmu_src/native/system/system_fmu.c): a small C master that loads the
native FMI 2.0 FMUs of the system's components from its resources and couples them as the harness's master
does, Jacobi at the inner step ``coupling_step`` (a parameter, 1e-4 s by default), bit for bit
``python -m harness simulate --native`` at that step.  A host may step it at any step: the composite takes
whole inner steps (and one shorter one where the host's step is not a whole number of them) and sets the
rotor's ``accumulate_interval`` so that its interval outputs cover the host's whole step.  A packer's
container (fmu-manipulation-toolbox's) can do neither: its inner step is fixed at packing, and nothing in it
tells the rotor where the host's step begins.

What it couples is data, ``resources/system.txt``, written here from the harness's system: the components
(their GUIDs, direct feedthrough), their start values, the connections by value reference, the dependency
order, the rotor's accumulate_interval and the variables the FMU exposes, by the value references of the lock
(rotorbearing/interface/value_references.json: those EVCompressor.fmu has released keep theirs).
"""
from __future__ import annotations

import dataclasses
import tempfile
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from rotorbearing import __version__
from rotorbearing.interface import references, registry
from rotorbearing.interface.variables import AUTHOR, PARAMETER, Variable

from . import model_description as md
from .fmu_documentation import extra_files
from .native_build import (LINUX_CC, NATIVE, PLATFORMS, WINDOWS_CC, NativeBuildError, _compile, compilers, fmi_headers,
                           pack_fmu, write_files)

SOURCE = NATIVE / "system" / "system_fmu.c"
DEFAULT_COUPLING_STEP = 1e-4      # s, the harness's default step
#: MotorLoad's parameters exposed with its one unconnected input, speed_command: the switch that makes the
#: drive follow it, and the compressor's load torque T0 + k*omega^2
EXPOSED_PARAMETERS = ("use_speed_command", "load_torque_constant", "load_torque_coefficient")
#: the rotor's parameters exposed, where it has them: the quasi-static fidelity for long drive cycles
ROTOR_PARAMETERS = ("fidelity",)
#: RotorBearing's outputs of the contact in three dimensions: the built-in system keeps contact_model 0 (its
#: RotorBearing's parameters are not exposed), where they are always 0, so the system leaves them out
THREE_DIMENSIONAL_OUTPUTS = ("z", "vz", "az", "bearing_force_z", "bearing_moment_x", "bearing_moment_y",
                             "contact_angle_min", "contact_angle_max")
#: what each system FMU's reference results replay (harness/engine/reference_results.py): the drive following a
#: speed command that rises, stepped at 2 ms, twenty inner steps a step
REFERENCE_EXPERIMENT = {"stop_time": 0.04, "step": 2e-3, "starts": {"use_speed_command": 1},
                        "inputs": {"speed_command": ((0.0, 300.0), (0.04, 400.0))}}
DEFAULT_EXPERIMENT = (0.0, 0.5, 1e-2)
#: the rotor's output the friction feedback takes inside the system FMU: friction_torque over each inner step,
#: which friction_torque itself is only when the rotor's interval is that step (accumulate_interval 0)
STEP_FRICTION = "friction_torque_step"     # start, stop, communication step [s]: a system tool's step

COUPLING_STEP = Variable("coupling_step", PARAMETER, "s", "the inner step at which the system's FMUs are coupled "
                         "(Jacobi, as the harness's master); the host's step may be any, and is taken in whole inner "
                         "steps and, where it is not a whole number of them, one shorter step last",
                         DEFAULT_COUPLING_STEP)


TIME = Variable("time", "independent", "s", "the system's time")
#: the connections' signals EVCompressor.fmu released as local variables (its first packing named them so):
#: name -> (component, output); read, never set
RELEASED_SIGNALS = {"motorload.omega": ("MotorLoad", "omega"), "motorload.alpha": ("MotorLoad", "alpha"),
                    "motorload.rotor_angle": ("MotorLoad", "rotor_angle"),
                    "rotor.RotorBearing.friction_torque": ("RotorBearing", "friction_torque")}


def _description(system: str, rotor: str) -> str:
    return (f"The EV e-compressor's drivetrain as one FMU: MotorLoad (drive, speed control, load), Unbalance and "
            f"{rotor} with the friction fed back, coupled as the harness couples them at the inner step "
            f"coupling_step, at any communication step")


def _notes(rotor: str) -> dict:
    return {
        "summary": f"The built-in system as one FMU: MotorLoad (the drive: inertia, PI speed control, the compressor's "
                   f"load torque), Unbalance and {rotor}, with {rotor}'s friction torque fed back to MotorLoad, each "
                   f"the native FMU of the same name (in resources/), coupled by the project's own composite at the "
                   f"inner step coupling_step.",
        "equations": [
            f"the equations of MotorLoad, Unbalance and {rotor} (see their documentation)",
            "coupling: Jacobi, as the harness's master: every FMU steps from t_n; the drive and the rotor's outputs "
            "at t_n+1 are read; then, in dependency order, each FMU's inputs are set and Unbalance's outputs (direct "
            "feedthrough) read: the friction torque reaches the drive one inner step later",
            "bit for bit `python -m harness simulate --native` at the step coupling_step",
            f"a host's step h: whole inner steps and, where h is not a whole number of them, one shorter last; "
            f"{rotor}'s accumulate_interval is 0 on the first inner step of h and 1 on the others, so its interval "
            f"outputs (x_p2p, displacement_rms, max_ball_load_peak, the friction torque and power means, film, kappa, "
            f"a_ISO, the minimum-load ratio) cover the whole of h",
        ],
        "sources": ["fmu_src/native/system/system_fmu.c (sources/): the composite"],
        "limits": [
            "No FMU state get/set or serialization.",
            f"{rotor}'s and Unbalance's parameters are those of the built-in system; only MotorLoad's speed command, "
            "its switch and the load torque's are exposed" + (", and RotorBearing's fidelity (1: quasi-static, for "
                                                             "long drive cycles at long steps)." if rotor == "RotorBearing"
                                                             else "."),
            "The totals (energy_loss, the lives) cover the whole run and do not depend on the host's step.",
            "EVCompressor.fmu's local variables motorload.omega, motorload.alpha, motorload.rotor_angle and "
            "rotor.RotorBearing.friction_torque (the drive's signals and the rotor's friction, as its first packing "
            "named them) are read-only and kept for the hosts that stored them.",
        ] + (["RotorBearing's contact is the paper's radial one (contact_model 0): the three-dimensional contact's "
              "parameters and outputs are not part of the system FMU."] if rotor == "RotorBearing" else []),
    }


def _exposed(system, order, rotor: str, tables: dict) -> list[tuple[str, Variable]]:
    """(component, variable) of each variable the system FMU exposes beside coupling_step and time, in order."""
    drive = order[0]
    released = references.read_lock().get(system.name, {}).get("variables", {})
    signals = [(component, dataclasses.replace(next(v for v in tables[component] if v.name == output), name=name,
                                               causality="local", initial_dependencies=()))
               for name, (component, output) in RELEASED_SIGNALS.items() if name in released]
    connected = {(c.end_element, c.end_connector) for c in system.connections}
    exposed = [(drive, v) for v in tables[drive]
               if (v.causality == "input" and (drive, v.name) not in connected) or v.name in EXPOSED_PARAMETERS]
    exposed += [(rotor, v) for v in tables[rotor] if v.causality == "parameter" and v.name in ROTOR_PARAMETERS]
    exposed += [(rotor, v) for v in tables[rotor] if v.causality == "output" and not (
        rotor == "RotorBearing" and v.name in THREE_DIMENSIONAL_OUTPUTS)]
    return signals + exposed


def system_text(system, order, rotor: str, descriptions: dict, exposed, own) -> str:
    """resources/system.txt (read by system_fmu.c's read_description)."""
    # as the harness's FMUInstance reads it: an output that depends directly on inputs
    feedthrough = {name: any(u.dependencies for u in md_.outputs) for name, md_ in descriptions.items()}
    variables = {name: {v.name: v for v in md_.modelVariables} for name, md_ in descriptions.items()}

    def ref(component, name):
        v = variables[component][name]
        return v.type, v.valueReference

    lines = [f"# the system {system.name}, written by build_fmu.py: what system_fmu.c couples"]
    lines += [f"component {c.name} {descriptions[c.name].guid} {int(feedthrough[c.name])}" for c in system.components]
    lines += [f"order {name}" for name in order]
    for c in system.components:
        for name, value in c.parameters.items():
            kind, vr = ref(c.name, name)
            lines.append(f"start {c.name} {kind} {vr} {value!r}")
    for con in system.connections:
        # the drive takes the friction of each inner step, whatever interval the rotor's outputs gather
        source = STEP_FRICTION if con.start_connector == "friction_torque" else con.start_connector
        kind, start = ref(con.start_element, source)
        _, end = ref(con.end_element, con.end_connector)
        lines.append(f"connect {kind} {con.start_element} {start} {con.end_element} {end}")
    lines.append(f"accumulate {rotor} {ref(rotor, 'accumulate_interval')[1]}")
    lines.append(f"coupling_step {own.of(COUPLING_STEP.name)}")
    lines.append(f"time {own.of(TIME.name)}")
    for component, v in exposed:
        kind, vr = ref(component, RELEASED_SIGNALS.get(v.name, (component, v.name))[1])
        lines.append(f"variable {v.name} {kind} {v.causality} {component} {vr} {own.of(v.name)}")
    return "\n".join(lines) + "\n"


def interface_of(name: str, rotor: str, exposed) -> md.Interface:
    """What the system FMU declares: coupling_step, then the exposed variables, each as its component declares it;
    every output's initial value depends on every parameter and input (the system's are all its components')."""
    settable = tuple(v.name for _, v in exposed if v.causality in ("input", "parameter")) + (COUPLING_STEP.name,)
    variables = [TIME, COUPLING_STEP] + [dataclasses.replace(v, initial_dependencies=settable, output_dependencies=())
                                         if v.causality == "output" else v for _, v in exposed]
    own = references.assign(name, [v.name for v in variables])
    ranges = {COUPLING_STEP.name: (0.0, False, 1.0, True)}
    for component in {c for c, _ in exposed}:
        declared = md.declared_ranges(registry.interface_of(component))
        ranges.update({v.name: declared[v.name] for c, v in exposed if c == component and v.name in declared
                       and v.causality == PARAMETER})
    return md.Interface(name, references.in_reference_order(variables, own), ranges, _description(name, rotor),
                        AUTHOR, __version__, DEFAULT_EXPERIMENT, "", references=own, notes=_notes(rotor))


def _model_description(interface: md.Interface) -> bytes:
    """The native models' FMI 2.0 modelDescription of ``interface``, with no FMU state, and the time and the
    signals, which are computed, without a start value."""
    root = ET.fromstring(md.fmi2_native(interface, [SOURCE.name]))
    cs = root.find("CoSimulation")
    cs.set("canGetAndSetFMUstate", "false")
    cs.set("canSerializeFMUstate", "false")
    for sv in root.find("ModelVariables"):
        if sv.get("causality") in ("local", "independent"):
            sv[0].attrib.pop("start", None)
            if sv.get("causality") == "independent":
                sv.attrib.pop("variability", None)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def build_system_fmu(system, order, rotor: str, path: Path, toolchains=None) -> Path:
    """``system`` (its components' ``fmu_path``: native FMI 2.0 FMUs), coupled in dependency ``order``, as the FMU
    ``path``; its outputs ``rotor``'s."""
    from fmpy import read_model_description

    toolchains = compilers() if toolchains is None else toolchains
    if not toolchains.get("linux") and not toolchains.get("windows"):
        raise NativeBuildError(f"no C compiler found (looked for {LINUX_CC!r} and {WINDOWS_CC!r})")
    components = {c.name: c for c in system.components}
    descriptions = {name: read_model_description(str(components[name].fmu_path)) for name in order}
    tables = {name: registry.interface_of(name).VARIABLES for name in order}
    exposed = _exposed(system, order, rotor, tables)
    interface = interface_of(system.name, rotor, exposed)
    token = f"{{{descriptions[rotor].guid.strip('{}')[:8]}-{system.name}}}"
    interface = dataclasses.replace(interface, token=token)
    path = Path(path)
    with tempfile.TemporaryDirectory(prefix=f"system-{system.name}-") as temp:
        root = Path(temp) / "fmu"
        (root / "sources").mkdir(parents=True)
        (root / "sources" / SOURCE.name).write_bytes(SOURCE.read_bytes())
        (root / "resources").mkdir()
        (root / "resources" / "system.txt").write_text(
            system_text(system, order, rotor, descriptions, exposed, interface.references), encoding="utf-8")
        for name in order:
            with zipfile.ZipFile(components[name].fmu_path) as z:
                for item in z.namelist():
                    if item == "modelDescription.xml" or item.startswith(("binaries/", "resources/")):
                        target = root / "resources" / name / item
                        if not item.endswith("/"):
                            target.parent.mkdir(parents=True, exist_ok=True)
                            target.write_bytes(z.read(item))
        (root / "modelDescription.xml").write_bytes(_model_description(interface))
        documented = dataclasses.replace(interface, variables=tuple(    # as every FMU's page: no time, no locals
            v for v in interface.variables if v.causality not in ("local", "independent")))
        write_files(root, extra_files(documented, 2, "native C: the project's composite over the native FMUs in "
                                      "resources/ (no Python needed)"))
        for platform, folder, suffix in PLATFORMS[2]:
            if toolchains.get(platform):
                _compile(toolchains[platform], platform, root / "sources", fmi_headers(),
                         root / "binaries" / folder / f"{system.name}{suffix}", [SOURCE.name],
                         libraries=("dl", "m"))
        return pack_fmu(root, path)
