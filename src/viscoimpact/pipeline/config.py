"""Config checks: the file (bounded, plain YAML), its size, the messages of schema errors,
the checks the JSON Schema cannot express (each naming the key), the keys a rule reads."""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from .datafiles import check_data_files, data_path
from .errors import ConfigError


def _looks_numeric(x: Any) -> bool:
    try:
        return isinstance(x, str) and float(x) == float(x)
    except ValueError:
        return False


_YAML11_EXPONENT = re.compile(r"[+-]?[0-9]+[eE][+-]?[0-9]+")


def config_message(err: BaseException) -> str | None:
    """A short message naming the config key, from snakemake.utils.validate's error (whose
    text would otherwise be dominated by a dump of the schema); None if it has no key."""
    cause = err.__context__
    if cause is None or not hasattr(cause, "absolute_path"):
        return None
    if getattr(cause, "context", None):  # oneOf/anyOf: the deepest error of an alternative
        subs = [e for e in cause.context if e.validator not in ("const", "type", "enum")]
        if subs:
            cause = max(subs, key=lambda e: len(e.absolute_path))
    key = ".".join(str(p) for p in cause.absolute_path) or "(top level)"
    text = cause.message if len(cause.message) <= 300 else cause.message[:300] + "..."
    msg = f"invalid config: {key}: {text}"
    if cause.validator == "type" and _looks_numeric(cause.instance):
        x = cause.instance
        if _YAML11_EXPONENT.fullmatch(x) and "number" in str(cause.validator_value):
            msg += f" (YAML reads {x} as a string: write it with a decimal point, 1.0e-4)"
        else:
            msg += (f" (the string {x!r}: `--config section={{key: value}}` passes the values "
                    "of a nested mapping as strings; give nested settings in a --configfile)")
    return msg


# --- config files: bounded, plain YAML ------------------------------------------------------

#: bounds on a config file, checked before validation: its size, the YAML aliases in it, and
#: the number of nodes (mappings, sequences, scalars) of the loaded config, aliases expanded
MAX_CONFIG_BYTES = 1 << 20
MAX_CONFIG_ALIASES = 100
MAX_CONFIG_NODES = 100_000


def check_config_file(path: str | Path) -> None:
    """A config file must be a regular file of at most MAX_CONFIG_BYTES, plain YAML (no
    ``!!python`` or other tags that construct objects; at most MAX_CONFIG_ALIASES aliases) and
    must not ask for YTE templating (``__use_yte__``: Snakemake would evaluate Python in it).
    Cheap (the YAML is scanned, not expanded); raises ConfigError naming file and line."""
    p = Path(path)
    if not p.is_file():
        return  # Snakemake reports a missing config file itself
    size = p.stat().st_size
    if size > MAX_CONFIG_BYTES:
        raise ConfigError(f"config file {p}: {size} bytes, above the limit of "
                          f"{MAX_CONFIG_BYTES} (viscoimpact.pipeline.MAX_CONFIG_BYTES)")
    text = p.read_bytes()[:MAX_CONFIG_BYTES].decode("utf-8", errors="replace")
    aliases = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.AliasEvent):
                aliases += 1
                if aliases > MAX_CONFIG_ALIASES:
                    line = event.start_mark.line + 1
                    raise ConfigError(
                        f"config file {p}:{line}: more than {MAX_CONFIG_ALIASES} YAML aliases "
                        "(*name), the limit (viscoimpact.pipeline.MAX_CONFIG_ALIASES)")
            tag = getattr(event, "tag", None)
            if tag and not tag.startswith("tag:yaml.org,2002:") or (
                    tag and tag.startswith("tag:yaml.org,2002:python")):
                line = event.start_mark.line + 1
                raise ConfigError(
                    f"config file {p}:{line}: the YAML tag {tag[:60]!r} is not allowed: a "
                    "config file holds plain values (numbers, strings, lists, mappings)")
            if (isinstance(event, yaml.ScalarEvent) and event.value == "__use_yte__"):
                line = event.start_mark.line + 1
                raise ConfigError(
                    f"config file {p}:{line}: __use_yte__ is refused: Snakemake would run it "
                    "as a YTE template (Python code) before any check; give plain values")
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err)
        raise ConfigError(f"config file {p}{where}: not valid YAML: {str(problem)[:200]}"
                          ) from None


def check_config_size(cfg: Any, limit: int = MAX_CONFIG_NODES) -> None:
    """At most ``limit`` nodes in the loaded config, counting a node reached through several
    aliases each time (what validation would walk): a few KB of nested YAML aliases (a
    "billion laughs") expand to 10^7 nodes, which validation would take gigabytes for.
    Stops counting at the limit, so it costs at most ``limit`` steps."""
    n = 0
    todo = [cfg]
    while todo:
        node = todo.pop()
        n += 1
        if n > limit:
            raise ConfigError(
                f"invalid config: more than {limit} values (YAML aliases expanded), the limit "
                "(viscoimpact.pipeline.MAX_CONFIG_NODES): a config file with nested aliases?")
        if isinstance(node, Mapping):
            todo.extend(node.values())
        elif isinstance(node, list | tuple):
            todo.extend(node)


def fill_config_defaults(cfg: dict, basedir: str | Path) -> dict:
    """Fill in, in place, the keys ``cfg`` leaves out from the shipped ``config/config.yaml``
    (nested mappings key by key; a given value, list or not, is kept).  A no-op when Snakemake
    has read that file (``configfile:``); what lets the workflow, as a ``module`` given
    ``config: config``, take only the keys the outer workflow sets."""
    shipped = yaml.safe_load((Path(basedir) / "config" / "config.yaml").read_text())

    def fill(dest: dict, src: Mapping) -> None:
        for k, v in src.items():
            if k not in dest:
                dest[k] = v
            elif isinstance(dest[k], dict) and isinstance(v, Mapping):
                fill(dest[k], v)

    fill(cfg, shipped)
    return cfg


def config_subset(cfg: Mapping, section: str, keys: Sequence[str]) -> dict:
    """The entries ``keys`` of ``cfg[section]`` (dotted for nested ones, ``"limits.max_nfev"``),
    as a nested dict of the same shape: a rule's params, so that the rule reruns when one of
    these changes and not for the section's other keys."""
    out: dict = {}
    missing = []
    for key in keys:
        node, dest = cfg[section], out
        parts = key.split(".")
        for i, part in enumerate(parts):
            if not isinstance(node, Mapping) or part not in node:
                missing.append(key)
                break
            node = node[part]
            if i < len(parts) - 1:
                dest = dest.setdefault(part, {})
            else:
                dest[part] = node
    if missing:
        raise ConfigError(f"config_subset: {section} has no key(s) {missing}")
    return out


def _non_finite(node: Any, key: str = "") -> Iterator[tuple[str, float]]:
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(
        node, list) else ()
    for k, v in items:
        sub = f"{key}.{k}" if key else str(k)
        if isinstance(v, float) and not math.isfinite(v):
            yield sub, v
        else:
            yield from _non_finite(v, sub)


def check_finite(cfg: Mapping) -> None:
    """NaN passes every JSON Schema bound (all comparisons with it are false): reject it, and
    infinities, anywhere in the config, naming the key."""
    for key, value in _non_finite(cfg):
        raise ConfigError(f"invalid config: {key}: must be a finite number; got {value!r}")



def check_grid(cfg: Mapping, section: str, lo: str, hi: str, n: str) -> None:
    """``cfg[section][lo] < cfg[section][hi]`` and ``cfg[section][n]`` an integer."""
    sec = cfg[section]
    if not sec[lo] < sec[hi]:
        raise ConfigError(
            f"invalid config: {section}.{lo} must be smaller than {section}.{hi}; got "
            f"{section}.{lo}={sec[lo]!r}, {section}.{hi}={sec[hi]!r}"
        )
    if not isinstance(sec[n], int):  # JSON Schema counts 9.0 as an integer
        raise ConfigError(f"invalid config: {section}.{n} must be an integer; got {sec[n]!r}")


def check_materials_config(cfg: Mapping, basedir: str | Path) -> None:
    """Grids of fig3/fig4, and every data file present and well formed, before any job."""
    check_grid(cfg, "fig3", "u0_min", "u0_max", "n_u0")
    check_grid(cfg, "fig4", "t_min", "t_max", "n_t")
    from ..materials import MaterialsError, load_materials, read_ed_csv
    from ..replication.table import load_paper_numbers

    def read(section, key, reader, *args):
        try:
            return reader(data_path(cfg, basedir, section, key), *args)
        except MaterialsError as err:
            raise ConfigError(f"invalid data file {section}.{key}: {err}") from None

    data = read("materials", "data_file", load_materials)
    table = read("materials", "ed_table", read_ed_csv)
    read("replication", "paper_numbers", load_paper_numbers, data)
    check_fig3_speeds(cfg, data, table)


def check_fig3_speeds(cfg: Mapping, data: dict, table) -> None:
    """fig3.u0_min no smaller than the speed at which the Fig. 3 line leaves the solver's s
    range (replication.fig3.min_speed), naming the key and the bound."""
    from ..replication.fig3 import min_speed

    lo = min_speed(data, table, float(cfg["materials"]["poisson_ratio_glassy"]))
    u = cfg["fig3"]["u0_min"]
    if u < lo:
        raise ConfigError(
            f"invalid config: fig3.u0_min: must be >= {lo:.3g} m/s for these materials (below "
            f"it the similarity parameter s of some sphere falls under 1e-9, outside the "
            f"solver's range); got {u!r}"
        )


def check_bench_config(cfg: Mapping) -> None:
    """Checks of config['bench'] the schema cannot express, naming the key."""
    b = cfg["bench"]
    for part in ("work_precision", "speed", "stability", "peers"):
        lo, hi = b[part]["s_min"], b[part]["s_max"]
        if not lo < hi:
            raise ConfigError(
                f"invalid config: bench.{part}.s_min must be smaller than bench.{part}.s_max;"
                f" got bench.{part}.s_min={lo!r}, bench.{part}.s_max={hi!r}"
            )
    for part in ("work_precision", "stability"):
        for method, values in b[part]["settings"].items():
            if list(values) != sorted(values, reverse=True) or len(set(values)) != len(values):
                raise ConfigError(
                    f"invalid config: bench.{part}.settings.{method} must be strictly "
                    f"decreasing (loose to tight); got {values!r}"
                )
    from ..bench.peers import PEER_METHODS, TIGHTEST

    wp = b["work_precision"]
    for peer in wp["peers"]:
        if peer not in wp["settings"]:
            raise ConfigError(f"invalid config: bench.work_precision.peers lists {peer!r} but "
                              f"bench.work_precision.settings.{peer} is missing")
        tight = TIGHTEST[PEER_METHODS[peer]]
        if min(wp["settings"][peer]) < tight:
            raise ConfigError(f"invalid config: bench.work_precision.settings.{peer} goes "
                              f"below its tightest tolerance {tight:g}; got "
                              f"{wp['settings'][peer]!r}")
    ints = [("reference_dps",), ("seed",), ("limits", "max_steps"), ("limits", "max_nfev")]
    ints += [("work_precision", k) for k in ("n_s", "repeats", "vector_n")]
    ints += [("speed", k) for k in ("batch_n", "repeats", "dop853_n", "fresh_n", "fresh_runs")]
    ints += [("stability", "n_s")]
    ints += [("peers", k) for k in ("n", "rounds", "n_ref")]
    for path in ints:
        v = b
        for k in path:
            v = v[k]
        if not isinstance(v, int) or isinstance(v, bool):  # JSON Schema counts 9.0 as integer
            raise ConfigError(
                f"invalid config: bench.{'.'.join(path)} must be an integer; got {v!r}"
            )


def check_config(cfg: Mapping, basedir: str | Path) -> None:
    """Every check the schema cannot express; raises ConfigError naming the offending keys."""
    check_finite(cfg)
    check_data_files(cfg, basedir)
    fig2 = cfg["fig2"]
    if not fig2["beta_min"] < fig2["beta_max"]:
        raise ConfigError(
            "invalid config: fig2.beta_min must be smaller than fig2.beta_max; got "
            f"fig2.beta_min={fig2['beta_min']!r}, fig2.beta_max={fig2['beta_max']!r}"
        )
    if not isinstance(fig2["n_beta"], int):  # JSON Schema counts 9.0 as an integer
        raise ConfigError(
            f"invalid config: fig2.n_beta must be an integer; got {fig2['n_beta']!r}"
        )
    check_grid(cfg, "models", "s_min", "s_max", "n_s")
    her = cfg["hereditary"]
    check_grid(cfg, "hereditary", "lam_min", "lam_max", "n_speeds")
    check_grid(cfg, "hereditary", "one_mode_lam_min", "one_mode_lam_max", "one_mode_n_lam")
    for key in ("per_decade",):
        if not isinstance(her[key], int):
            raise ConfigError(f"invalid config: hereditary.{key} must be an integer; got "
                              f"{her[key]!r}")
    check_grid(cfg, "br_full", "t_min", "t_max", "n_t")
    if not isinstance(cfg["br_full"]["n_speeds"], int):
        raise ConfigError("invalid config: br_full.n_speeds must be an integer; got "
                          f"{cfg['br_full']['n_speeds']!r}")
    check_materials_config(cfg, basedir)
    check_bench_config(cfg)
