"""The package modules a rule's script imports, transitively: a rule's ``src`` input.

A regular-expression import scanner (not ast: the rules ask for some 200 modules at each start;
tests check the result against an ast reading, tests/pkg_imports.py)."""

from __future__ import annotations

import functools
import re
from pathlib import Path

from .errors import ConfigError


def package_dir(basedir: str | Path) -> Path:
    """The package sources beside the Snakefile (``<basedir>/src/viscoimpact``)."""
    return Path(basedir).resolve() / "src" / "viscoimpact"


def module_path(pkg: Path, name: str) -> Path:
    """Path of the module ``name`` (dotted, relative to the package; ``""`` is the package's
    ``__init__``): ``replication.fig2`` -> ``<pkg>/replication/fig2.py``; a subpackage is its
    ``__init__.py``."""
    parts = [p for p in name.split(".") if p]
    base = pkg.joinpath(*parts)
    if base.is_dir():
        return base / "__init__.py"
    return base.with_suffix(".py")


def _is_module(pkg: Path, name: str) -> bool:
    return module_path(pkg, name).is_file()


_FROM_IMPORT = re.compile(
    r"^[ \t]*from[ \t]+(\.+[\w.]*|viscoimpact(?:\.[\w.]+)?)[ \t]+import[ \t]+(\([^)]*\)|.*)$",
    re.MULTILINE)
_IMPORT = re.compile(r"^[ \t]*import[ \t]+(.*)$", re.MULTILINE)


def _resolve(current: str, spec: str) -> str:
    """Dotted module (relative to the package) named by ``spec`` in module ``current``."""
    if spec.startswith("viscoimpact"):
        return spec.removeprefix("viscoimpact").lstrip(".")
    level = len(spec) - len(spec.lstrip("."))
    here = current.split(".")[:-1] if current else []  # the package holding ``current``
    if level > 1:
        here = here[: len(here) - (level - 1)]
    tail = spec[level:]
    return ".".join([*here, *([tail] if tail else [])])


@functools.cache
def _imports(pkg: Path, name: str) -> frozenset[str]:
    """Package modules that module ``name`` imports (relative or absolute, at any depth of the
    file, as dotted names).  A regular expression, not ast: the rules ask for some 200
    modules at each start (tests check the result against an ast reading)."""
    text = module_path(pkg, name).read_text()
    current = name if not module_path(pkg, name).name == "__init__.py" else f"{name}.__init__"
    current = current.lstrip(".")
    found = set()
    for spec, names in _FROM_IMPORT.findall(text):
        mod = _resolve(current, spec)
        found.add(mod)
        listed = re.findall(r"\w+", names if "(" in names else names.split("#")[0])
        found |= {f"{mod}.{n}" if mod else n for n in listed}
    for names in _IMPORT.findall(text):
        found |= {m.removeprefix("viscoimpact.") for m in re.findall(r"viscoimpact\.[\w.]+", names)}
    out = set()
    for m in found:
        if _is_module(pkg, m):
            out.add(m)
            # importing a.b.c runs the __init__ of a and of a.b first
            parts = m.split(".")
            out |= {".".join(parts[:k]) for k in range(1, len(parts)) if _is_module(
                pkg, ".".join(parts[:k]))}
    return frozenset(out)


def pkg_deps(pkg: str | Path, *names: str) -> list[str]:
    """The modules ``names`` (dotted, e.g. ``"replication.fig2"``) and every package module
    they import, transitively, with the package's ``__init__`` and those of the subpackages
    on the way, as sorted paths: a rule's ``src`` input."""
    pkg = Path(pkg)
    todo, seen = ["", *names], set()
    for n in names:
        parts = n.split(".")
        todo += [".".join(parts[:k]) for k in range(1, len(parts))]
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        if not _is_module(pkg, m):
            raise ConfigError(f"pkg_deps: no module {m!r} in {pkg}")
        seen.add(m)
        todo.extend(_imports(pkg, m) - seen)
    return sorted(str(module_path(pkg, m)) for m in seen)


def rule_path(path: str | Path) -> str:
    """``path`` as a rule's input may give it: Snakemake reads every ``{...}`` in an input
    path as a wildcard (and has no escape for it in file paths: ``{{`` is no escape there),
    so a project folder named ``x{name}`` would make every rule fail with WildcardError.  A
    path with braces is given relative to the working directory, which drops the braced
    folders the two share (a clone inside ``x{name}``, run from the clone); ConfigError if
    braces remain (the working directory outside the braced folder)."""
    s = str(path)
    if "{" not in s and "}" not in s:
        return s
    import os

    rel = os.path.relpath(s)
    if "{" in rel or "}" in rel:
        raise ConfigError(
            f"{s}: a path with braces {{ }}, which Snakemake reads as wildcards: run "
            "snakemake from a working directory inside the braced folder (the paths then "
            "given relative to it have none), or rename the folder")
    return rel
