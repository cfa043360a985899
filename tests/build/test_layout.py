"""The layout says what may use what, and the imports keep to it: walked with ast, every
import of the product's own modules (at the top of a module or inside a function)."""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("harness", "rotorbearing")
#: harness's floors: a module may import its own floor's and those below, never above
FLOORS = {"base": 0, "engine": 1, "analysis": 1, "methods": 2, "studies": 3, "top": 4}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for package in PACKAGES for p in (ROOT / package).rglob("*.py")
            if "__pycache__" not in p.parts}


def imports(name: str, path: Path, known: dict) -> list[tuple[str, list[str], int]]:
    """(imported module, names taken from it, line) of each import of a product module."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(a.name, [], node.lineno) for a in node.names if a.name in known]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([node.module] if node.module else []))
            if base not in known:
                continue
            for alias in node.names:          # "from package import module" imports that module
                sub = f"{base}.{alias.name}"
                found.append((sub, [], node.lineno) if sub in known else (base, [alias.name], node.lineno))
    return found


#: the core's floors, lowest first: what every part uses (errors, units, the step split, what drives a rotor),
#: one bearing and the drive, then each rotor model's own files (parameters, kernel, the compiled FMU step, the
#: steppable model), the analyses and the references that use the models, and the package's front
CORE_FLOORS = {"rotorbearing._jit": 0, "rotorbearing.errors": 0, "rotorbearing.units": 0,
               "rotorbearing.stepping": 1, "rotorbearing.loads": 1,
               "rotorbearing.bearing": 2, "rotorbearing.drive": 2,
               "rotorbearing.analysis": 8, "rotorbearing.reference": 8, "rotorbearing.interface": 8}
ROTOR_MODELS = ("rotorbearing.one_bearing", "rotorbearing.two_bearing")
ROTOR_MODEL_FLOORS = {"parameters": 3, "kernel": 4, "kernel_3d": 4, "kernel_quasi_static": 4, "fmu_step": 5,
                      "model": 6, "fmu_run": 7, "": 7}


def core_floor(name: str) -> int | None:
    """The floor of a module of the core (None outside it)."""
    if name == "rotorbearing":
        return 9
    if not name.startswith("rotorbearing."):
        return None
    for model in ROTOR_MODELS:
        if name == model or name.startswith(model + "."):
            return ROTOR_MODEL_FLOORS[name[len(model) + 1:]]
    package = ".".join(name.split(".")[:2])
    return CORE_FLOORS[package]


def core_group(name: str) -> str:
    """The sub-package (or top-level module) of the core that ``name`` belongs to."""
    return ".".join(name.split(".")[:2])


def floor(name: str) -> int | None:
    parts = name.split(".")
    if parts[0] != "harness":
        return None
    if len(parts) == 1 or parts[1] in ("cli", "bench", "__main__"):
        return FLOORS["top"]
    return FLOORS.get(parts[1], FLOORS["base"])


@pytest.fixture(scope="module")
def graph():
    known = modules()
    return {name: imports(name, path, known) for name, path in known.items()}


def find_circle(edges: dict) -> list[str] | None:
    """One import circle of ``edges`` (module -> modules it imports), or None."""
    state, path = {}, []

    def visit(m):
        state[m] = "open"
        path.append(m)
        for n in sorted(edges.get(m, ())):
            if state.get(n) == "open":
                return path[path.index(n):] + [n]
            if n not in state and (circle := visit(n)):
                return circle
        path.pop()
        state[m] = "done"
        return None

    for m in sorted(edges):
        if m not in state and (circle := visit(m)):
            return circle
    return None


def test_no_import_circle(graph):
    edges = {m: {target for target, _, _ in found if target != m} for m, found in graph.items()}
    circle = find_circle(edges)
    assert circle is None, "import circle: " + " -> ".join(circle)


def test_no_module_takes_another_modules_private_names(graph):
    taken = [f"{m}:{line} takes {target}.{n}" for m, found in graph.items() for target, names, line in found
             for n in names if n.startswith("_") and not n.startswith("__") and target != m]
    assert taken == []


def test_each_floor_uses_only_the_floors_below_it(graph):
    wrong = []
    for m, found in graph.items():
        for target, _, line in found:
            if floor(m) is None or floor(target) is None or target == "harness":
                continue
            if floor(target) > floor(m) or (floor(m) == floor(target) and m.split(".")[1:2] != target.split(".")[1:2]
                                            and floor(m) != FLOORS["top"]):
                wrong.append(f"{m}:{line} imports {target}")
    assert wrong == []


def core_floor_violations(graph) -> list[str]:
    """Each import of the core that goes up a floor, or sideways out of its sub-package."""
    wrong = []
    for m, found in graph.items():
        if core_floor(m) is None:
            continue
        for target, _, line in found:
            if core_floor(target) is None or target == m:
                continue
            same_group = core_group(m) == core_group(target)
            if core_floor(target) > core_floor(m) or (core_floor(target) == core_floor(m) and not same_group):
                wrong.append(f"{m}:{line} imports {target}")
    return wrong


def test_each_floor_of_the_core_uses_only_the_floors_below_it(graph):
    """Bearing physics below the rotor models, below their FMU steps; a module may also use its own
    sub-package's modules of its floor (one bearing's contact from its interval outputs, say)."""
    assert core_floor_violations(graph) == []


def test_a_rotor_model_never_uses_another(graph):
    wrong = [f"{m}:{line} imports {target}" for m, found in graph.items() for target, _, line in found
             if core_group(m) in ROTOR_MODELS and core_group(target) in ROTOR_MODELS
             and core_group(m) != core_group(target)]
    assert wrong == []


def test_one_bearing_uses_no_rotor_model(graph):
    wrong = [f"{m}:{line} imports {target}" for m, found in graph.items() for target, _, line in found
             if m.startswith("rotorbearing.bearing") and core_group(target) in ROTOR_MODELS + ("rotorbearing.drive",)]
    assert wrong == []


def test_every_module_of_the_core_has_a_floor():
    assert [m for m in modules() if m.startswith("rotorbearing") and core_floor(m) is None] == []


def test_a_study_never_uses_another_study(graph):
    studies = [m for m in graph if m.startswith("harness.studies.")]
    wrong = [f"{m}:{line} imports {target}" for m in studies for target, _, line in graph[m]
             if target.startswith("harness.studies.") and target != m]
    assert wrong == []


def test_the_core_does_not_use_the_harness(graph):
    assert [f"{m} imports {t}" for m, found in graph.items() if m.startswith("rotorbearing")
            for t, _, _ in found if t.startswith("harness")] == []


def test_the_core_floors_would_see_a_bearing_using_a_rotor_model_and_a_model_under_its_step():
    upward = {"rotorbearing.bearing.interval_outputs": [("rotorbearing.one_bearing.parameters", [], 28)],
              "rotorbearing.two_bearing.fmu_step": [("rotorbearing.two_bearing.model", [], 9)],
              "rotorbearing.bearing.hertz": [("rotorbearing.bearing.life", [], 3)],          # same floor, allowed
              "rotorbearing.drive.motor": [("rotorbearing.bearing.friction", [], 4)]}         # sideways
    assert core_floor_violations(upward) == [
        "rotorbearing.bearing.interval_outputs:28 imports rotorbearing.one_bearing.parameters",
        "rotorbearing.two_bearing.fmu_step:9 imports rotorbearing.two_bearing.model",
        "rotorbearing.drive.motor:4 imports rotorbearing.bearing.friction"]


def test_the_checks_would_see_a_circle_and_a_private_name(tmp_path):
    # the circle the layout broke: paper -> bifurcation -> sweep -> figures -> robustness -> paper
    edges = {"paper": {"bifurcation"}, "bifurcation": {"sweep"}, "sweep": {"figures"}, "figures": {"robustness"},
             "robustness": {"paper"}}
    assert find_circle(edges) == ["bifurcation", "sweep", "figures", "robustness", "paper", "bifurcation"]
    assert find_circle({**edges, "robustness": set()}) is None
    (tmp_path / "m.py").write_text("def f():\n    from harness.studies.sweep import _figure\n")
    found = imports("harness.m", tmp_path / "m.py", {"harness.studies.sweep": None})
    assert found == [("harness.studies.sweep", ["_figure"], 2)]      # inside a function too


# -- fmu_src/: the FMUs' sources ----------------------------------------------------------------------
FMU_SRC = ROOT / "fmu_src"


MACHINERY = "fmu_src.build_machinery"


def fmu_src_modules() -> dict[str, Path]:
    """fmu_src's modules by the names they are imported by: the slaves', the loader's and the launcher's
    bare (pythonfmu and the launcher run them from their folders), the build machinery's as the package
    fmu_src.build_machinery, the FMI layer's as rotorbearing_fmi.<name> (in an FMU it is bundled into the
    core's package)."""
    found = {p.stem: p for folder in (FMU_SRC, FMU_SRC / "launcher") for p in folder.glob("*.py")}
    found.update({f"{MACHINERY}.{p.stem}": p for p in (FMU_SRC / "build_machinery").glob("*.py")
                  if p.stem != "__init__"})
    for p in (FMU_SRC / "rotorbearing_fmi").glob("*.py"):
        found["rotorbearing_fmi" + ("" if p.stem == "__init__" else f".{p.stem}")] = p
    return found


def fmu_src_imports(name: str, path: Path, local: dict) -> list[tuple[str, int]]:
    """(imported project module, line) of each import in ``path``: of fmu_src, the core or the harness.
    A relative import of the FMI layer resolves in the package it shares with the core in an FMU."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level and name.startswith(MACHINERY):
            targets = [f"{MACHINERY}.{node.module or a.name}" for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level:
            targets = [f"{node.module}" if node.module else a.name for a in node.names]
            targets = [t if f"rotorbearing_fmi.{t}" not in local else f"rotorbearing_fmi.{t}" for t in targets]
            targets = [t if t.startswith("rotorbearing_fmi.") or t.startswith("__") else f"rotorbearing.{t}"
                       for t in targets]
        elif isinstance(node, ast.ImportFrom):
            targets = [node.module]
        else:
            continue
        for t in targets:
            if t in local or t.split(".")[0] in ("rotorbearing", "harness"):
                found.append((t, node.lineno))
    return found


@pytest.fixture(scope="module")
def fmu_src_graph():
    local = fmu_src_modules()
    return {name: fmu_src_imports(name, path, local) for name, path in local.items()}


def test_fmu_src_never_uses_the_harness(fmu_src_graph):
    assert [f"{m}:{line} imports {t}" for m, found in fmu_src_graph.items() for t, line in found
            if t.split(".")[0] == "harness"] == []


def test_a_slave_reaches_the_core_only_through_its_loader(fmu_src_graph):
    from conftest import MODELS
    assert set(MODELS) <= set(fmu_src_graph)
    assert {m: [t for t, _ in fmu_src_graph[m]] for m in MODELS} == {m: ["rotorbearing_fmu_loader"] for m in MODELS}


def test_the_fmi_layer_uses_only_the_core_and_itself(fmu_src_graph):
    layer = [m for m in fmu_src_graph if m.startswith("rotorbearing_fmi")]
    assert "rotorbearing_fmi.fmi_slave" in layer
    wrong = [f"{m}:{line} imports {t}" for m in layer for t, line in fmu_src_graph[m]
             if not (t.startswith("rotorbearing_fmi") or t.split(".")[0] == "rotorbearing")]
    assert wrong == []
    # what it takes of the core: the step split (stepping.py) and the variables' declaration (no model)
    assert {t for m in layer for t, _ in fmu_src_graph[m] if t.startswith("rotorbearing.")} == {
        "rotorbearing.stepping", "rotorbearing.interface.variables"}


def test_the_build_machinery_has_no_circle_and_builds_from_tables_not_from_slaves(fmu_src_graph):
    machinery = {m for m in fmu_src_graph if m.startswith(MACHINERY)}
    edges = {m: {t for t, _ in fmu_src_graph[m] if t in machinery and t != m} for m in machinery}
    circle = find_circle(edges)
    assert circle is None, "import circle: " + " -> ".join(circle)
    from conftest import MODELS
    assert [f"{m} imports {t}" for m in machinery for t, _ in fmu_src_graph[m] if t in MODELS] == []


def test_the_core_uses_nothing_of_fmu_src():
    """Every import of the core, by name (the product graph knows only the core's and the harness's modules)."""
    local = set(fmu_src_modules())
    wrong = []
    for m, path in modules().items():
        if not m.startswith("rotorbearing"):
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module] if isinstance(node, ast.ImportFrom) and not node.level and node.module else []
            wrong += [f"{m}:{node.lineno} imports {n}" for n in names if n in local or n.startswith("rotorbearing_fmi")]
    assert wrong == []


def test_the_fmu_src_checks_would_see_a_slave_importing_the_core(tmp_path):
    (tmp_path / "Slave.py").write_text("from rotorbearing_fmu_loader import load_core\n"
                                       "from rotorbearing.one_bearing.model import RotorBearingModel\n")
    assert fmu_src_imports("Slave", tmp_path / "Slave.py", {"rotorbearing_fmu_loader": None}) == [
        ("rotorbearing_fmu_loader", 1), ("rotorbearing.one_bearing.model", 2)]
    (tmp_path / "layer.py").write_text("from .stepping import step_count_problem\nfrom . import fmi_variables\n")
    assert fmu_src_imports("rotorbearing_fmi.layer", tmp_path / "layer.py",
                           {"rotorbearing_fmi.fmi_variables": None}) == [
        ("rotorbearing.stepping", 1), ("rotorbearing_fmi.fmi_variables", 2)]


def test_no_product_code_edits_the_import_path():
    """Product code imports by package (the build machinery is fmu_src.build_machinery, the tables are the
    core's): nothing inserts into, appends to or removes from sys.path."""
    files = [p for package in ("rotorbearing", "harness", "fmu_src", "benchmarks") for p in (ROOT / package).rglob("*.py")
             if "__pycache__" not in p.parts] + [ROOT / "build_fmu.py"]
    edits = []
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and \
                    ast.unparse(node.func.value) == "sys.path" and node.func.attr in ("insert", "append", "remove", "extend"):
                edits.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert edits == []


# -- the native C in rooms ------------------------------------------------------------------------
NATIVE_ROOMS = ("fmi", "models", "physics", "system")


def _c_includes(path: Path) -> list[str]:
    return re.findall(r'^#include "([^"]+)"', path.read_text(encoding="utf-8"), flags=re.MULTILINE)


def test_the_native_sources_live_in_their_rooms():
    """fmu_src/native/: fmi/ (the FMI glue and the instance), models/ (one file per model), physics/ (the
    kernels, the bearing, the envelope, the drive, the stepping), system/ (the system FMUs' composite, which
    loads the model FMUs and includes none of their sources); physics uses no model, a model no other
    model, and each registered C model is in models/."""
    from rotorbearing.interface import registry
    native = FMU_SRC / "native"
    assert sorted(p.name for p in native.iterdir()) == sorted(NATIVE_ROOMS)
    room_of = {p.name: p.parent.name for p in native.glob("*/*.[ch]")}
    assert len(room_of) == len(list(native.glob("*/*.[ch]")))          # each name in one room
    models = {m.native for m in registry.NATIVE}
    assert {name.rpartition(".")[0] for name, room in room_of.items() if room == "models"} == models
    wrong = []
    for path in native.glob("*/*.[ch]"):
        own = path.name.rpartition(".")[0]
        for header in _c_includes(path):
            room = room_of.get(header)          # None: written by the build (model_config.h, bearing_config.h)
            if room is not None and path.parent.name == "system":
                wrong.append(f"{path.relative_to(native)} includes {header}")
            if room == "models" and (path.parent.name == "physics"
                                     or (path.parent.name == "models" and header.rpartition(".")[0] != own)):
                wrong.append(f"{path.relative_to(native)} includes {header}")
    assert wrong == []


#: physics/ files that mirror several core modules: the operating envelope (ratings, clearance,
#: lubrication, friction, Hertz, life: the C keeps them in one file)
SEVERAL_CORE_MODULES = {"envelope"}


def _first_comment(path: Path) -> str:
    text = path.read_text(encoding="utf-8")
    assert text.startswith("/*"), f"{path.name} opens with no comment"
    return text[:text.index("*/")]


def test_each_native_physics_file_is_named_as_its_core_counterpart():
    """physics/<stem>.h's first comment names the core module it mirrors (rotorbearing/<path>.py), which
    exists, and <stem> is that module's name: <module>, <folder>_<module> where the name alone would be
    ambiguous (one_bearing_kernel for one_bearing/kernel.py), or <folder> for a folder's modules (drive)."""
    wrong = []
    for header in sorted((FMU_SRC / "native" / "physics").glob("*.h")):
        stem = header.stem
        named = re.findall(r"rotorbearing/([\w/]+)\.py", _first_comment(header))
        missing = [n for n in named if not (ROOT / "rotorbearing" / f"{n}.py").is_file()]
        if not named or missing:
            wrong.append(f"{header.name} names {named or 'no core module'}" + (f", missing {missing}" if missing else ""))
            continue
        folder, _, module = named[0].rpartition("/")
        if stem not in {module, f"{folder}_{module}", folder} and stem not in SEVERAL_CORE_MODULES:
            wrong.append(f"{header.name} mirrors rotorbearing/{named[0]}.py under another name")
    assert wrong == []
    sources = {p.stem for p in (FMU_SRC / "native" / "physics").glob("*.c")}
    assert sources <= {p.stem for p in (FMU_SRC / "native" / "physics").glob("*.h")}   # each source has its header


#: the tests' folders, one a layer: the core, the FMUs (pythonfmu, the contract batteries), the native
#: FMUs and their hosts, the harness and its studies, the build and the docs
TEST_LAYERS = ("core", "fmus", "native", "harness", "build")


def test_the_tests_live_in_folders_by_layer():
    """Every test module is in its layer's folder of tests/ (the helpers stay in tests/), and pytest
    puts each folder on the path (pyproject.toml), so a layer may use another's helpers."""
    import tomllib
    tests = ROOT / "tests"
    assert sorted(p.name for p in tests.glob("test_*.py")) == []
    assert {p.parent.name for p in tests.glob("*/test_*.py")} == set(TEST_LAYERS)
    options = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert {f"tests/{layer}" for layer in TEST_LAYERS} <= set(options["pythonpath"])
    assert "build" not in options["norecursedirs"]        # pytest's default would skip tests/build/


def test_each_studys_own_figure_is_beside_it():
    """harness/analysis/figures.py draws only what more than one study draws; a figure one study draws
    is in that study's module, and no other module takes it from there."""
    known = modules()
    users: dict[tuple[str, str], set[str]] = {}
    for name, path in known.items():
        for module, names, _ in imports(name, path, known):
            for taken in names:
                users.setdefault((module, taken), set()).add(name)
    shared = ast.parse((ROOT / "harness" / "analysis" / "figures.py").read_text(encoding="utf-8"))
    drawn_once = [f.name for f in shared.body if isinstance(f, ast.FunctionDef) and f.name.endswith("_figure")
                  and len({m for m in users.get(("harness.analysis.figures", f.name), ())
                           if m.startswith("harness.studies.")}) < 2]
    assert drawn_once == []
    taken_from_a_study = sorted(f"{module}.{taken} (by {', '.join(sorted(by))})"
                                for (module, taken), by in users.items()
                                if module.startswith("harness.studies.") and taken.endswith("_figure"))
    assert taken_from_a_study == []
