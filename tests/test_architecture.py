"""The layout is a map of the architecture: layers import downwards only, no circles, no
private names across modules, the integer core imports nothing else of foon_opt."""
from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

SRC = Path(__file__).resolve().parents[1] / "src" / "foon_opt"

#: The layers, lowest first: a module may import its own layer and the layers below it.
LAYERS = [
    {"errors", "identity", "model", "defaults", "timing", "wording"},
    {"semantics", "profile", "foon", "goals", "goal_patterns", "datachecks"},
    {"io"},
    {"planning"},
    {"validate"},
    {"retrieval"},
    {"analysis"},
    {"present", "export", "lab"},
    {"workspace", "arguments", "parts"},
    {"cli"},
    {"__init__"},
]
RANK = {name: i for i, layer in enumerate(LAYERS) for name in layer}


def _modules() -> dict[str, Path]:
    return {".".join(p.relative_to(SRC.parent).with_suffix("").parts): p for p in SRC.rglob("*.py")}


def _imports(name: str, path: Path) -> list[tuple[str, list[str]]]:
    """(imported module, names imported from it) for every import in a module, lazy ones too."""
    package = name.split(".")[:-1] if path.name != "__init__.py" else name.split(".")
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            mod = ".".join(base + (node.module.split(".") if node.module else []))
            out.append((mod, [a.name for a in node.names]))
        elif isinstance(node, ast.Import):
            out += [(a.name, []) for a in node.names]
    return [(m, names) for m, names in out if m == "foon_opt" or m.startswith("foon_opt.")]


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_module_has_a_layer():
    assert {_layer(m) for m in _modules()} <= set(RANK)


def test_layers_import_downwards_only():
    bad = []
    for name, path in _modules().items():
        for mod, _ in _imports(name, path):
            if RANK[_layer(mod)] > RANK[_layer(name)]:
                bad.append(f"{name} imports {mod}")
    assert not bad, bad


def test_planning_imports_nothing_else_of_foon_opt():
    bad = [f"{name} imports {mod}" for name, path in _modules().items() if _layer(name) == "planning"
           for mod, _ in _imports(name, path) if _layer(mod) != "planning"]
    assert not bad, bad


def test_no_import_circles_between_modules():
    mods = _modules()
    index = {m: i for i, m in enumerate(mods)}
    edges = []
    for name, path in mods.items():
        for mod, names in _imports(name, path):
            # "from pkg import module" imports the module, not the package's __init__
            targets = [f"{mod}.{n}" for n in names if f"{mod}.{n}" in index] or [mod]
            edges += [(index[name], index[t]) for t in targets if t in index and t != name]
    rows, cols = zip(*edges)
    g = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(mods), len(mods)))
    _, labels = connected_components(g, directed=True, connection="strong")
    sizes = np.bincount(labels)
    circles = [[m for m, i in index.items() if labels[i] == c] for c in np.flatnonzero(sizes > 1)]
    # a package's __init__ re-exporting its own modules is not a circle of ideas
    circles = [c for c in circles if not all(m.endswith("__init__") or len(c) == 2 and
                                             any(x.endswith("__init__") for x in c) for m in c)]
    assert not circles, circles


def test_no_private_name_is_imported_across_modules():
    bad = [f"{name}: from {mod} import {n}" for name, path in _modules().items()
           for mod, names in _imports(name, path) for n in names if n.startswith("_")]
    assert not bad, bad


def test_nothing_is_planted_through_dunder_dict():
    bad = [str(p.relative_to(SRC)) for p in SRC.rglob("*.py") if ".__dict__[" in p.read_text()
           or ".__dict__.setdefault" in p.read_text()]
    assert not bad, bad
