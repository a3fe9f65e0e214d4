"""The package's import graph: no circles, no arrow up the floors, the families' walls.

Every module under ``src/primitives`` is parsed (``ast``); every ``import`` counts, also the
ones inside functions (a lazy import is still an arrow), except those under
``if TYPE_CHECKING:`` (names for annotations, never executed). The floors, from the bottom:

0. base utilities: ``errors``, ``_validation``, ``_io``, ``_algebra``, ``_factories``,
   ``_deprecation``, ``_version``, ``_startup`` (cold-start settings, read by the package's
   ``__init__``)
1. ``robots``
2. ``trajectory``, ``actions``, ``orientation``, ``rotations``
3. the families ``dmp``, ``eda``, ``promp`` (and ``demonstrations``)
4. ``control``
5. ``simulation``, ``native`` and ``plotting``. ``native`` is another engine of the same loop:
   ``Simulation.run(engine="native")`` calls its core (``native._program``, ``native._runner``,
   which import ``simulation.record`` and nothing above), and its public ``run``/``run_batch``
   fall back to ``Simulation``: one floor, and the modules form no circle. ``plotting`` draws
   records and arms (``Record.plot`` uses it); it knows nothing of the paper, whose figures
   (``paper.figures``) are built from it.
6. ``learn``
7. ``paper``
8. ``cli``, ``__main__`` and the package's ``__init__`` (the composition root)

An arrow may point to its own floor or lower. A new top-level module needs a line in
:data:`FLOORS` (the test says so) and in docs/architecture.rst.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "src"

FLOORS = {
    "errors": 0, "_validation": 0, "_io": 0, "_algebra": 0, "_factories": 0, "_version": 0,
    "_deprecation": 0, "_startup": 0, "_cache": 0,
    "robots": 1,
    "trajectory": 2, "actions": 2, "orientation": 2, "rotations": 2,
    "dmp": 3, "eda": 3, "promp": 3, "demonstrations": 3,
    "control": 4,
    "simulation": 5, "native": 5, "plotting": 5,
    "learn": 6,
    "paper": 7,
    "cli": 8, "__main__": 8, "": 8,
}
FAMILIES = ("dmp", "eda", "promp")
BACKENDS = ("mujoco", "pinocchio")


def _modules() -> dict[str, tuple[Path, bool]]:
    mods = {}
    for path in (SRC / "primitives").rglob("*.py"):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        mods[".".join(parts)] = (path, is_pkg)
    return mods


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def _imports(path: Path, package: str, mods: dict) -> list[tuple[str, int, bool]]:
    """``(imported module, line, at module level)`` for every runtime import in ``path``."""
    out: list[tuple[str, int, bool]] = []

    def visit(node: ast.AST, top: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                for stmt in child.orelse:
                    visit_stmt(stmt, top)
                continue
            visit_stmt(child, top)

    def visit_stmt(c: ast.AST, top: bool) -> None:
        if isinstance(c, ast.Import):
            out.extend((a.name, c.lineno, top) for a in c.names)
        elif isinstance(c, ast.ImportFrom):
            if c.level:
                base = package.split(".")[:len(package.split(".")) - c.level + 1]
                target = ".".join(base + ([c.module] if c.module else []))
            else:
                target = c.module or ""
            subs = [f"{target}.{a.name}" for a in c.names if f"{target}.{a.name}" in mods]
            if len(subs) < len(c.names):  # names from the module itself, not submodules
                out.append((target, c.lineno, top))
            out.extend((s, c.lineno, top) for s in subs)
        inner = top and not isinstance(c, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
        visit(c, inner)

    visit(ast.parse(path.read_text()), True)
    return out


MODS = _modules()
#: module -> [(imported, line, at module level)], every import (ours and third-party).
IMPORTS = {
    name: _imports(path, name if is_pkg else name.rpartition(".")[0], MODS)
    for name, (path, is_pkg) in MODS.items()
}
#: module -> our modules it imports.
GRAPH = {name: sorted({m for m, _, _ in imps if m in MODS and m != name})
         for name, imps in IMPORTS.items()}


def _room(module: str) -> str:
    """``primitives.dmp.rollout`` -> ``dmp``; ``primitives`` -> ``""``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _cycles(graph: dict[str, list[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, []):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return found


def test_the_parser_sees_imports_at_every_level():
    # guards the test itself: a lazy import inside a method and a TYPE_CHECKING import
    lib = IMPORTS["primitives.robots.library"]
    assert ("primitives.robots.mujoco_model", True) not in {(m, t) for m, _, t in lib}
    assert any(m == "primitives.robots.mujoco_model" and not top for m, _, top in lib)
    assert "primitives.simulation" not in {m for m, _, _ in lib}  # only under TYPE_CHECKING
    assert "primitives.dmp.rollout" in GRAPH["primitives.dmp.dmp"]
    assert len(MODS) > 50


def test_no_import_circles():
    assert _cycles(GRAPH) == [], "import circles (each list is one strongly connected set)"


def test_every_module_has_a_floor():
    unknown = sorted({_room(m) for m in MODS} - set(FLOORS))
    assert not unknown, (f"add {unknown} to FLOORS in tests/test_architecture.py and to "
                         "docs/architecture.rst")


def test_no_arrow_points_up():
    up = []
    for src, imps in IMPORTS.items():
        for dst, line, _ in imps:
            if dst in MODS and FLOORS[_room(dst)] > FLOORS[_room(src)]:
                up.append(f"{src}:{line} -> {dst} (floor {FLOORS[_room(src)]} -> "
                          f"{FLOORS[_room(dst)]})")
    assert up == []


@pytest.mark.parametrize("family", FAMILIES)
def test_families_keep_their_walls(family):
    bad = []
    for src, imps in IMPORTS.items():
        if _room(src) != family:
            continue
        for dst, line, _ in imps:
            top = dst.split(".")[0]
            room = _room(dst) if top == "primitives" else ""
            if top in BACKENDS:
                bad.append(f"{src}:{line} imports the backend {dst}")
            elif room in FAMILIES and room != family:
                private = any(p.startswith("_") for p in dst.split(".")[2:])
                if family in ("dmp", "eda") and room in ("dmp", "eda"):
                    bad.append(f"{src}:{line} imports the other family {dst}")
                elif private:
                    bad.append(f"{src}:{line} imports the private module {dst}")
            elif room == "learn":
                bad.append(f"{src}:{line} imports learn ({dst})")
    assert bad == []


@pytest.mark.parametrize("family", [f for f in FAMILIES if f"primitives.{f}" in MODS])
def test_importing_a_family_loads_no_backend(family):
    # the modules executed by `import primitives.<family>`: module-level imports, followed
    # through our modules (and the packages that hold them)
    start = f"primitives.{family}"
    seen, todo, backends = set(), [start], set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        parts = m.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)))  # parent packages
        for dst, _, top in IMPORTS.get(m, []):
            if not top:
                continue
            if dst.split(".")[0] in BACKENDS:
                backends.add(f"{m} -> {dst}")
            elif dst in MODS:
                todo.append(dst)
    assert backends == set()
