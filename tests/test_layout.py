"""The layout says what may use what, and the imports keep to it: walked with ast, every
import of the product's own modules (at the top of a module or inside a function)."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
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


def test_a_study_never_uses_another_study(graph):
    studies = [m for m in graph if m.startswith("harness.studies.")]
    wrong = [f"{m}:{line} imports {target}" for m in studies for target, _, line in graph[m]
             if target.startswith("harness.studies.") and target != m]
    assert wrong == []


def test_the_core_does_not_use_the_harness(graph):
    assert [f"{m} imports {t}" for m, found in graph.items() if m.startswith("rotorbearing")
            for t, _, _ in found if t.startswith("harness")] == []


def test_the_checks_would_see_a_circle_and_a_private_name(tmp_path):
    # the circle the layout broke: paper -> bifurcation -> sweep -> figures -> robustness -> paper
    edges = {"paper": {"bifurcation"}, "bifurcation": {"sweep"}, "sweep": {"figures"}, "figures": {"robustness"},
             "robustness": {"paper"}}
    assert find_circle(edges) == ["bifurcation", "sweep", "figures", "robustness", "paper", "bifurcation"]
    assert find_circle({**edges, "robustness": set()}) is None
    (tmp_path / "m.py").write_text("def f():\n    from harness.studies.sweep import _figure\n")
    found = imports("harness.m", tmp_path / "m.py", {"harness.studies.sweep": None})
    assert found == [("harness.studies.sweep", ["_figure"], 2)]      # inside a function too
