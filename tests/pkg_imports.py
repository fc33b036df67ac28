"""The package's modules and the imports between them, read with ast (every import
statement at any depth of a file), independently of the regular expression of the
workflow's pkg_deps: shared by the layer, pipeline and rerun tests."""

from __future__ import annotations

import ast
from pathlib import Path

import viscoimpact

PKG = Path(viscoimpact.__file__).resolve().parent
LAYER = {"replication": 1, "measurements": 1, "bench": 1, "plots": 2, "pipeline": 3,
         "reportpage": 3,
         "cli": 3, "__main__": 3,
         # fit_full fits through measurements.fit, the one fitting path; runs orchestrates
         # an inversion (read, fit, write, draw) for the CLI and the workflow
         "fit_full": 1, "runs": 3}


def _modules() -> dict[str, Path]:
    out = {}
    for p in PKG.rglob("*.py"):
        if "__pycache__" in p.parts:
            continue
        parts = list(p.relative_to(PKG).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


MODULES = _modules()


def _layer(mod: str) -> int:
    return LAYER.get(mod.split(".")[0], 0) if mod else 0


def _imports(mod: str, path: Path) -> set[str]:
    """Package modules imported by ``mod`` (dotted), by ast."""
    tree = ast.parse(path.read_text())
    is_pkg = path.name == "__init__.py"
    package = mod.split(".") if is_pkg else mod.split(".")[:-1]
    if not mod or mod == "__script__":
        package = []
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                target = [*base, *(node.module.split(".") if node.module else [])]
            elif node.module and node.module.split(".")[0] == "viscoimpact":
                target = node.module.split(".")[1:]
            else:
                continue
            t = ".".join(target)
            if t in MODULES:
                found.add(t)
            for a in node.names:
                sub = ".".join([*target, a.name])
                if sub in MODULES:
                    found.add(sub)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "viscoimpact":
                    t = ".".join(a.name.split(".")[1:])
                    if t in MODULES:
                        found.add(t)
    found.discard(mod)
    return found


GRAPH = {m: _imports(m, p) for m, p in MODULES.items()}


def closure(names) -> set[str]:
    """``names`` and every package module they import, transitively, with the package's
    __init__ and those of the subpackages on the way (importing a.b runs a first)."""
    todo, seen = ["", *names], set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        parts = m.split(".")
        todo += [".".join(parts[:k]) for k in range(1, len(parts))]
        todo += sorted(GRAPH[m] - seen)
    return seen


def script_imports(path: Path) -> set[str]:
    """Package modules a workflow script imports (``from viscoimpact.x import ...``)."""
    return _imports("__script__", path) - {"__script__"}
