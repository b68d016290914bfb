"""The import graph of ``biosim``: no circle, and no import from a lower layer to a higher one.

Layers, lowest first (a module may import its own layer and the ones below):

0. ``biosim._gl``, ``biosim._version``, ``biosim.errors``
1. ``biosim.core.*`` (schema, spec helpers, loop, record, contact, inverse, plots, ...)
2. ``biosim.common.*`` (anthropometry, gait tables, shared segment builders)
3. ``biosim.registry``
4. ``biosim.systems.<name>.*`` (a system imports no other system)
5. ``biosim.config`` (the loader), ``biosim.runner``, ``biosim.models``, ``biosim.envs.*``,
   ``biosim.cli``, the package ``biosim`` itself

Imports are read statically (``ast``), including those inside functions and under
``TYPE_CHECKING``; test modules are not part of the graph.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "biosim"


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    out = {}
    for path in PKG.rglob("*.py"):
        if "tests" in path.relative_to(PKG).parts:
            continue
        out[_module_name(path)] = path
    return out


def _imports(path: Path, known: set[str]) -> set[str]:
    """biosim modules imported by ``path`` (``from a.b import c`` counts a.b.c if a module)."""
    tree = ast.parse(path.read_text())
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        for name in names:
            if name in known:
                found.add(name)
    return found


def _layer(module: str) -> int:
    if module in ("biosim._gl", "biosim._version", "biosim.errors"):
        return 0
    if module.startswith("biosim.core"):
        return 1
    if module.startswith("biosim.common"):
        return 2
    if module == "biosim.registry":
        return 3
    if module.startswith("biosim.systems"):
        return 4
    return 5


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    known = set(mods)
    # Importing the package `biosim` itself from inside it would load the whole API.
    return {m: _imports(p, known) - {m} for m, p in mods.items()}


def test_no_import_from_a_lower_layer_to_a_higher_one() -> None:
    bad = [
        f"{m} (layer {_layer(m)}) imports {d} (layer {_layer(d)})"
        for m, deps in _graph().items()
        for d in sorted(deps)
        if _layer(d) > _layer(m)
    ]
    assert not bad, "\n".join(bad)


def test_systems_do_not_import_each_other() -> None:
    bad = []
    for m, deps in _graph().items():
        if m.startswith("biosim.systems.") and m.count(".") >= 2:
            own = ".".join(m.split(".")[:3])
            bad += [
                f"{m} imports {d}"
                for d in deps
                if d.startswith("biosim.systems.")
                and not (d == "biosim.systems" or d.startswith(own))
            ]
    assert not bad, "\n".join(bad)


def test_no_import_circle() -> None:
    graph = _graph()
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for d in sorted(graph.get(m, ())):
            # A package's __init__ that re-exports from its own submodules is not a circle.
            if d.startswith(m + "."):
                continue
            if state.get(d) == 1:
                cycles.append(" -> ".join([*stack[stack.index(d) :], d]))
            elif d not in state:
                visit(d)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)
    assert not cycles, "\n".join(cycles)


def test_the_graph_is_not_empty() -> None:
    """Guard against a walker that finds nothing (and so passes every rule)."""
    graph = _graph()
    assert "biosim.core.schema" in graph["biosim.config"]
    assert "biosim.registry" in graph["biosim.config"]
    assert "biosim.core.contact" in graph["biosim.systems.quadruped.builder"]
