"""The package's architecture: no import cycle, imports only go down the layers, and the
public API table names what exists.

Layers, lowest first: the library (physics, no figures), then replication / measurements /
bench, then plots, then pipeline (what the workflow needs).  A module may import its own
layer's modules and those below, never above.  The imports are read with ast (every import
statement, at any depth of the file), independently of the regular expression that the
workflow's pkg_deps uses.
"""

from __future__ import annotations

import ast

import pytest
from pkg_imports import GRAPH, MODULES, _layer

import viscoimpact


def test_no_import_cycle():
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in sorted(GRAPH[m]):
            if state.get(n) == 1:
                cycle = stack[stack.index(n):] + [n]
                raise AssertionError("import cycle: " + " -> ".join(x or "viscoimpact"
                                                                   for x in cycle))
            if n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(GRAPH):
        if m not in state:
            visit(m)


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_imports_go_down_the_layers(mod):
    up = {n for n in GRAPH[mod] if n and _layer(n) > _layer(mod)}
    assert not up, f"{mod or 'viscoimpact'} (layer {_layer(mod)}) imports upward: {sorted(up)}"


def test_the_check_can_fail():
    """The layer rule flags an import from plots into the library (a made-up edge)."""
    assert _layer("plots.fig2") > _layer("universal")
    assert _layer("replication.fig2") > _layer("model")


def test_the_library_does_not_import_plotting_or_snakemake():
    for mod, path in MODULES.items():
        if _layer(mod) == 0:
            tree = ast.parse(path.read_text())
            names = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import)
                     for a in n.names}
            names |= {n.module.split(".")[0] for n in ast.walk(tree)
                      if isinstance(n, ast.ImportFrom) and n.module and not n.level}
            assert not names & {"matplotlib", "snakemake"}, (mod, names)


def test_public_api_names_exist_and_are_listed():
    assert set(viscoimpact.__all__) <= set(dir(viscoimpact))
    for name in viscoimpact.API:
        obj = getattr(viscoimpact, name)
        assert obj is getattr(__import__(f"viscoimpact.{viscoimpact.API[name]}",
                                         fromlist=[name]), name)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        viscoimpact.nope  # noqa: B018


def test_api_issue_names():
    wanted = {"solve_impact", "ImpactResult", "trajectory", "k_of_beta", "s_of_beta", "k_of_s",
              "tau_i_of_s", "s_of_k", "k_to_tolerance", "impact", "solve_kelvin_voigt",
              "solve_hereditary", "Prony", "read_impacts", "invert_impacts"}
    assert wanted <= set(viscoimpact.__all__)
