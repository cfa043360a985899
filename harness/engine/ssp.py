"""System Structure and Parameterization (SSP 1.0): the system as a file.

``write_ssp`` packs a ``System`` (components, connections, parameter values)
into an .ssp archive: ``SystemStructure.ssd`` plus the FMUs under
``resources/``.  ``read_system`` reads an .ssp or a bare .ssd back, safely:
the XML may carry no DOCTYPE (so no entities of any kind), and only the
FMUs the SSD names are taken from the archive, by plain relative paths.
"""
from __future__ import annotations

import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from xml.etree import ElementTree as ET

from harness.errors import UserError

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)
FMU_TYPE = "application/x-fmu-sharedlibrary"
MAX_SSD_BYTES = 10 * 2 ** 20


@dataclass
class Connector:
    name: str
    kind: str                 # "input", "output" or "parameter"
    type: str = "Real"        # "Real" or "Integer"
    unit: str | None = None


@dataclass
class Component:
    name: str
    source: str               # path of the FMU inside the SSP (or relative to the SSD)
    connectors: list[Connector] = field(default_factory=list)
    parameters: dict[str, float | int] = field(default_factory=dict)
    fmu_path: Path | None = None   # where the FMU is on disk once read


@dataclass(frozen=True)
class Connection:
    start_element: str
    start_connector: str
    end_element: str
    end_connector: str

    def __str__(self):
        return f"{self.start_element}.{self.start_connector} -> {self.end_element}.{self.end_connector}"


@dataclass
class System:
    name: str
    components: list[Component]
    connections: list[Connection]
    start_time: float = 0.0
    stop_time: float | None = None
    units: dict[str, dict[str, float]] = field(default_factory=dict)

    def component(self, name: str) -> Component:
        for c in self.components:
            if c.name == name:
                return c
        raise UserError(f"unknown component {name!r}; the system has {', '.join(self.names)}")

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.components]


# -- writing -----------------------------------------------------------------------
def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _format(value) -> str:
    return str(value) if isinstance(value, int) and not isinstance(value, bool) else repr(float(value))


def ssd_xml(system: System) -> bytes:
    root = ET.Element(_q("ssd", "SystemStructureDescription"), version="1.0", name=system.name)
    sys_el = ET.SubElement(root, _q("ssd", "System"), name=system.name)
    elements = ET.SubElement(sys_el, _q("ssd", "Elements"))
    for comp in system.components:
        c = ET.SubElement(elements, _q("ssd", "Component"), name=comp.name, type=FMU_TYPE, source=comp.source)
        if comp.connectors:
            conns = ET.SubElement(c, _q("ssd", "Connectors"))
            for con in comp.connectors:
                el = ET.SubElement(conns, _q("ssd", "Connector"), name=con.name, kind=con.kind)
                typed = ET.SubElement(el, _q("ssc", con.type))
                if con.unit and con.type == "Real":
                    typed.set("unit", con.unit)
        if comp.parameters:
            bindings = ET.SubElement(c, _q("ssd", "ParameterBindings"))
            binding = ET.SubElement(bindings, _q("ssd", "ParameterBinding"))
            values = ET.SubElement(binding, _q("ssd", "ParameterValues"))
            pset = ET.SubElement(values, _q("ssv", "ParameterSet"), version="1.0", name=f"{comp.name}_parameters")
            params = ET.SubElement(pset, _q("ssv", "Parameters"))
            for name, value in comp.parameters.items():
                p = ET.SubElement(params, _q("ssv", "Parameter"), name=name)
                kind = "Integer" if isinstance(value, int) and not isinstance(value, bool) else "Real"
                ET.SubElement(p, _q("ssv", kind), value=_format(value))
    connections = ET.SubElement(sys_el, _q("ssd", "Connections"))
    for con in system.connections:
        ET.SubElement(connections, _q("ssd", "Connection"), startElement=con.start_element,
                      startConnector=con.start_connector, endElement=con.end_element,
                      endConnector=con.end_connector)
    if system.units:
        units = ET.SubElement(root, _q("ssd", "Units"))
        for name, exponents in sorted(system.units.items()):
            u = ET.SubElement(units, _q("ssc", "Unit"), name=name)
            ET.SubElement(u, _q("ssc", "BaseUnit"), {k: _format(v) for k, v in exponents.items()})
    experiment = {"startTime": _format(system.start_time)}
    if system.stop_time is not None:
        experiment["stopTime"] = _format(system.stop_time)
    ET.SubElement(root, _q("ssd", "DefaultExperiment"), experiment)
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def write_ssp(system: System, path: Path) -> Path:
    """Write ``system`` with its FMUs (each component's ``fmu_path``) atomically."""
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd_xml(system))
        for comp in system.components:
            z.write(comp.fmu_path, comp.source)
    os.replace(partial, path)
    return path


# -- reading -----------------------------------------------------------------------
def _parse(data: bytes, where: str) -> ET.Element:
    if len(data) > MAX_SSD_BYTES:
        raise UserError(f"{where}: the SSD is larger than {MAX_SSD_BYTES} bytes")
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise UserError(f"{where}: a DOCTYPE or ENTITY declaration is not allowed in an SSD")
    try:
        return ET.fromstring(data)
    except ET.ParseError as error:
        raise UserError(f"{where}: not well-formed XML: {error}") from None


def _float(text, what):
    try:
        return float(text)
    except (TypeError, ValueError):
        raise UserError(f"{what} = {text!r} is not a number") from None


def _parse_ssd(root: ET.Element, where: str) -> System:
    if root.tag != _q("ssd", "SystemStructureDescription"):
        raise UserError(f"{where}: not an SSP 1.0 SystemStructureDescription (root element {root.tag!r})")
    sys_el = root.find("ssd:System", NS)
    if sys_el is None:
        raise UserError(f"{where}: the SSD has no System")
    components = []
    for c in sys_el.findall("ssd:Elements/ssd:Component", NS):
        name, source = c.get("name"), c.get("source")
        if not name or not source:
            raise UserError(f"{where}: a Component lacks its name or source")
        if c.get("type", FMU_TYPE) != FMU_TYPE:
            raise UserError(f"{where}: component {name!r} is of type {c.get('type')!r}; only FMUs are supported")
        connectors = []
        for con in c.findall("ssd:Connectors/ssd:Connector", NS):
            typed = next(iter(con), None)
            kind = typed.tag.split("}")[-1] if typed is not None else "Real"
            connectors.append(Connector(con.get("name"), con.get("kind"), kind,
                                        typed.get("unit") if typed is not None else None))
        parameters = {}
        for p in c.findall("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                           "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", NS):
            real, integer = p.find("ssv:Real", NS), p.find("ssv:Integer", NS)
            what = f"{where}: parameter {name}.{p.get('name')}"
            if real is not None:
                parameters[p.get("name")] = _float(real.get("value"), what)
            elif integer is not None:
                value = _float(integer.get("value"), what)
                if not value.is_integer():
                    raise UserError(f"{what} = {integer.get('value')!r} is not an integer")
                parameters[p.get("name")] = int(value)
            else:
                raise UserError(f"{what}: only Real and Integer values are supported")
        components.append(Component(name, source, connectors, parameters))
    if not components:
        raise UserError(f"{where}: the system has no FMU components")
    names = [c.name for c in components]
    if len(set(names)) != len(names):
        raise UserError(f"{where}: component names are not unique: {names}")
    connections = []
    for c in sys_el.findall("ssd:Connections/ssd:Connection", NS):
        con = Connection(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for element in (con.start_element, con.end_element):
            if element not in names:
                raise UserError(f"{where}: connection {con} names the unknown component {element!r} "
                                f"(system-level connectors are not supported)")
        connections.append(con)
    experiment = root.find("ssd:DefaultExperiment", NS)
    start = _float(experiment.get("startTime", "0"), "startTime") if experiment is not None else 0.0
    stop = experiment.get("stopTime") if experiment is not None else None
    return System(root.get("name") or sys_el.get("name") or "system", components, connections, start,
                  _float(stop, "stopTime") if stop is not None else None)


def _safe_member(source: str, where: str) -> str:
    path = PurePosixPath(source.replace("\\", "/"))
    if path.is_absolute() or ".." in path.parts or ":" in source or not path.parts:
        raise UserError(f"{where}: component source {source!r} is not a relative path inside the SSP")
    return path.as_posix()


def read_system(path, workdir: Path | None = None) -> System:
    """Read an .ssp (extracting its FMUs into ``workdir``) or an .ssd."""
    path = Path(path)
    where = str(path)
    if not path.is_file():
        raise UserError(f"system file {where!r} does not exist")
    if path.suffix.lower() == ".ssd":
        system = _parse_ssd(_parse(path.read_bytes(), where), where)
        for comp in system.components:
            comp.fmu_path = (path.parent / _safe_member(comp.source, where)).resolve()
            if not comp.fmu_path.is_file():
                raise UserError(f"{where}: the FMU of component {comp.name!r} ({comp.fmu_path}) does not exist")
        return system
    if not zipfile.is_zipfile(path):
        raise UserError(f"{where}: not an SSP archive (zip) nor an .ssd file")
    workdir = Path(workdir if workdir is not None else tempfile.mkdtemp(prefix="ssp-"))
    with zipfile.ZipFile(path) as z:
        try:
            data = z.read("SystemStructure.ssd")
        except KeyError:
            raise UserError(f"{where}: the SSP has no SystemStructure.ssd") from None
        system = _parse_ssd(_parse(data, where), where)
        members = set(z.namelist())
        for comp in system.components:
            member = _safe_member(comp.source, where)
            if member not in members:
                raise UserError(f"{where}: the FMU of component {comp.name!r} ({member}) is not in the SSP")
            target = workdir / f"{comp.name}.fmu"
            with z.open(member) as src, open(target, "wb") as dst:
                shutil.copyfileobj(src, dst)
            comp.fmu_path = target
    return system
