"""What the Snakemake workflow needs, in Python: unit-testable, no Snakemake import.

``workflow/rules/common.smk`` binds the workflow's folder and ``config`` to these functions and
turns :class:`ConfigError` into Snakemake's WorkflowError; nothing else of the workflow layer
holds logic.

* :func:`pkg_deps`: the package modules a rule's script imports, transitively, as paths: the
  rule's ``src`` input, so that editing a module reruns exactly the rules that use it.
* :func:`check_config` and its parts: the checks the JSON Schema cannot express, before any
  job, each naming the key; :func:`config_message` shortens a schema error to the key.
* :func:`config_subset`: the keys a rule reads, for its params (a setting reruns exactly its
  readers).
* :func:`clear_stale_locks`: recovery of a run killed with SIGKILL.
"""

from __future__ import annotations

import fcntl
import functools
import math
import os
import re
import shutil
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml


class ConfigError(ValueError):
    """A bad setting or data file, found before any job; the message names the key."""


# --- the package modules of a rule ----------------------------------------------------------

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


# --- config: messages, subsets, checks ------------------------------------------------------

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


def schema_dir(basedir: str | Path) -> Path:
    """The JSON Schemas of the config (``<basedir>/workflow/schemas``)."""
    return Path(basedir).resolve() / "workflow" / "schemas"


def _load_schema(schemas: Path, name: str) -> dict:
    return yaml.safe_load((schemas / name).read_text())


def data_file_keys(schemas: Path, schema: dict | None = None, key: tuple = (),
                   root: dict | None = None) -> Iterator[tuple]:
    """Keys (tuples) that a schema marks ``x-data-file: true``: a path to a file that must
    exist, resolved as :func:`data_file`."""
    if schema is None:
        schema = _load_schema(schemas, "config.schema.yaml")
    ref = schema.get("$ref")
    if ref and ref.startswith("#/"):  # a definition inside the same schema file
        schema = root
        for part in ref[2:].split("/"):
            schema = schema[part]
    elif ref:
        schema = root = _load_schema(schemas, ref)
    if schema.get("x-data-file"):
        yield key
    for name, sub in schema.get("properties", {}).items():
        yield from data_file_keys(schemas, sub, key + (name,),
                                  root if root is not None else schema)


#: prefix of a data-file setting that names a file shipped with the package, in
#: ``viscoimpact/data/`` beside the Snakefile (``viscoimpact:materials.yaml``)
SHIPPED = "viscoimpact:"


def shipped_data_dir(basedir: str | Path) -> Path:
    """The data files shipped with the workflow's package sources (``<basedir>/src/viscoimpact/
    data``): what a ``viscoimpact:NAME`` setting names."""
    return package_dir(basedir) / "data"


def data_file(basedir: str | Path, path: str | Path) -> str:
    """A path setting resolved by the one rule of docs/paths.md: ``viscoimpact:NAME`` is the
    shipped data file NAME (:func:`shipped_data_dir`), an absolute path is itself, and a
    relative path is relative to the working directory (``--directory``, where ``results/``
    goes), returned unchanged since Snakemake reads it there too."""
    s = str(path)
    if s.startswith(SHIPPED):
        return str(shipped_data_dir(basedir) / s.removeprefix(SHIPPED))
    return s


def missing_data_file(basedir: str | Path, key: str, path: str | Path) -> str | None:
    """None if the path setting ``key`` names an existing file, else a message naming the key,
    the value, the base it was looked up in (and a likely fix)."""
    full = Path(data_file(basedir, path))
    if full.is_file():
        return None
    s = str(path)
    if s.startswith(SHIPPED):
        names = sorted(str(p.relative_to(shipped_data_dir(basedir)))
                       for p in shipped_data_dir(basedir).rglob("*") if p.is_file())
        return (f"{key}: data file {s!r} not found: no {s.removeprefix(SHIPPED)!r} among the "
                f"shipped data files in {shipped_data_dir(basedir)} ({', '.join(names)})")
    if full.is_absolute():
        return f"{key}: data file {s!r} not found"
    msg = (f"{key}: data file {s!r} not found: relative paths are relative to the working "
           f"directory {Path.cwd()} (docs/paths.md); looked for {full.resolve()}")
    shipped = shipped_data_dir(basedir) / Path(s).name
    if shipped.is_file():
        msg += f"; the shipped file of that name is {SHIPPED}{Path(s).name}"
    elif (Path(basedir) / s).is_file():
        msg += (f"; {Path(basedir).resolve() / s} exists beside the Snakefile: give it as an "
                "absolute path")
    return msg


def data_path(cfg: Mapping, basedir: str | Path, section: str, key: str) -> str:
    """The data file ``cfg[section][key]``, resolved as :func:`data_file`."""
    return data_file(basedir, cfg[section][key])


def check_data_files(cfg: Mapping, basedir: str | Path) -> None:
    """Every data-file setting (see :func:`data_file_keys`) names an existing file."""
    for key in data_file_keys(schema_dir(basedir)):
        node: Any = cfg
        for k in key:
            node = node.get(k) if isinstance(node, dict) else None
        if node is None:
            continue  # an optional setting left out
        msg = missing_data_file(basedir, ".".join(key), node)
        if msg is not None:
            raise ConfigError(f"invalid config: {msg}")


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
    from .materials import MaterialsError, load_materials, read_ed_csv
    from .replication.table import load_paper_numbers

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
    from .replication.fig3 import min_speed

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
    from .bench.peers import PEER_METHODS, TIGHTEST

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


# --- measurements and scatter widths --------------------------------------------------------

def measurement_defaults(basedir: str | Path) -> dict:
    """The defaults of the optional keys of a measurements entry, from its schema (validate
    does not fill them in through the $ref)."""
    props = _load_schema(schema_dir(basedir), "measurements.schema.yaml")["items"]["properties"]
    return {k: v["default"] for k, v in props.items() if "default" in v}


#: files that passed the measurement checks, by SHA-256, so that an unchanged file is not
#: parsed again at every start (relative to the working directory)
CHECKED_CACHE = Path(".snakemake") / "viscoimpact" / "measurements_checked.json"


def _checker_stamp() -> str:
    """What the cache of checked files depends on: the checking code and its limits."""
    import hashlib

    from . import __version__, universal
    from .measurements import entries, identify, read

    h = hashlib.sha256(__version__.encode())
    for mod in (read, entries, identify, universal):
        h.update(Path(mod.__file__).read_bytes())
    return h.hexdigest()


def _load_checked(path: Path, stamp: str) -> dict[str, list[str]]:
    import json

    try:
        if path.stat().st_size > 2**20:
            return {}
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict) or data.get("stamp") != stamp:
        return {}
    good = data.get("good")
    ok = isinstance(good, dict) and all(
        isinstance(v, list) and all(isinstance(m, str) for m in v) for v in good.values())
    return dict(good) if ok else {}


def _save_checked(path: Path, stamp: str, good: dict[str, list[str]]) -> None:
    import json

    from .io import write_text

    try:
        # keep the cache small: the most recent files only
        items = list(good.items())[-256:]
        write_text(json.dumps({"stamp": stamp, "good": dict(items)}), path)
    except OSError:  # a read-only working directory: no cache, nothing else changes
        pass


def checked_measurements(cfg: Mapping, basedir: str | Path,
                         cache: str | Path | None = CHECKED_CACHE) -> dict[str, dict]:
    """name -> config entry (schema defaults filled in), after checking every file at parse
    time: a malformed file stops the run before any job, naming file, line and column.

    A file that passed before (same SHA-256 of its bytes, same checking code) is not parsed
    again: the file ``cache`` (None: no cache) records them, so that ``snakemake -n`` does not
    pay for parsing a large measurement file at every start."""
    entries = cfg.get("measurements") or []
    if not entries:
        return {}
    defaults = measurement_defaults(basedir)
    entries = [{**defaults, **e} for e in entries]
    from .measurements.entries import check_entries
    from .measurements.read import MeasurementsError

    stamp = _checker_stamp() if cache is not None else ""
    good = _load_checked(Path(cache), stamp) if cache is not None else None
    before = dict(good) if good is not None else None
    try:
        checked = check_entries(entries, known_good=good,
                                resolve=lambda f: Path(data_file(basedir, f)))
    except MeasurementsError as err:
        raise ConfigError(f"invalid config: {err}") from None
    if cache is not None and good != before:
        _save_checked(Path(cache), stamp, good)
    return {e["name"]: e for e in checked}


def approx7_sizes(cfg: Mapping, basedir: str | Path) -> tuple[int, int]:
    """Number of BR diameters and of one-mode G_1 values: the scatter widths of approx7."""
    from .materials import load_materials
    from .replication.approx7 import br_grid, one_mode_grid

    materials = load_materials(data_path(cfg, basedir, "materials", "data_file"))
    diameters, _ = br_grid(cfg["hereditary"], materials)
    g1, _ = one_mode_grid(cfg["hereditary"])
    return diameters.size, g1.size


# --- recovery after a killed run ------------------------------------------------------------

#: held (flock) by every snakemake process running this workflow, for the process's lifetime:
#: shared by each live run, exclusive only for the instant in which a run that found no other
#: alive clears the lock files a dead run left behind
RUN_FLOCK = Path(".snakemake") / "viscoimpact.flock"
_run_flock = None


def clear_stale_locks(workdir: str | Path = ".", wait: float = 30.0) -> bool:
    """Remove Snakemake's directory lock when it is provably stale; return whether it did.

    Snakemake locks a working directory with files under .snakemake/locks/ and deletes them on
    exit, but a run killed with SIGKILL (or a power loss) leaves them behind, and every later
    run stops with LockException until `snakemake --unlock`.  Each run of this workflow holds
    a shared OS lock (flock) on RUN_FLOCK while it lives; the kernel drops it when the process
    dies, however it dies.  Getting it *exclusively* thus proves that no other run of this
    workflow is alive in this directory, so lock files there are left over from dead runs:
    they are removed, and the lock is turned into a shared one.  If another run is alive,
    nothing is touched (whichever run came first) and Snakemake's own lock check applies.
    """
    global _run_flock
    if _run_flock is not None:
        return False
    flock = Path(workdir) / RUN_FLOCK
    flock.parent.mkdir(exist_ok=True)
    fh = open(flock, "a")  # not inherited by the jobs' processes (PEP 446)
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:  # another live run holds it: share it
        import time

        deadline = time.monotonic() + wait
        while True:
            try:
                fcntl.flock(fh, fcntl.LOCK_SH | fcntl.LOCK_NB)
                break
            except OSError:  # a run is clearing stale locks (an instant) or flock unsupported
                if time.monotonic() > deadline:
                    fh.close()
                    return False
                time.sleep(0.05)
        _run_flock = fh
        return False
    _run_flock = fh  # kept open, so the lock lasts as long as this process
    locks = Path(workdir) / ".snakemake" / "locks"
    cleared = False
    if locks.is_dir() and any(locks.iterdir()):
        shutil.rmtree(locks)
        cleared = True
    fcntl.flock(fh, fcntl.LOCK_SH)  # let other runs start beside this one
    return cleared


#: environment variable naming the run (host, pid, process start time) that started a job:
#: viscoimpact.io.atomic_path refuses to move a job's output into place once that run is gone
RUN_ENV = "VISCOIMPACT_RUN"


def mark_run(environ: dict | None = None) -> str:
    """Record this process as the run of its jobs (``RUN_ENV`` in the environment the jobs
    inherit); returns the value.  Called by the Snakefile in the main snakemake process."""
    from .io import run_identity

    env = os.environ if environ is None else environ
    env[RUN_ENV] = run_identity(os.getpid())
    return env[RUN_ENV]


def protect_other_runs_locks() -> bool:
    """Make Snakemake remove only its own lock files on exit, not the whole locks directory
    with the lock files of other runs beside it (Snakemake 9: FilePersistence._delete_locks
    ends with shutil.rmtree of .snakemake/locks).  Returns whether the patch applied."""
    try:
        from snakemake.persistence.file import FilePersistence
    except ImportError:  # pragma: no cover - another Snakemake layout: nothing to patch
        return False
    if getattr(FilePersistence._delete_locks, "_viscoimpact", False):
        return True

    def _delete_locks(self) -> None:
        for lockfile in self._lockfile.values():
            try:
                os.remove(lockfile)
            except FileNotFoundError:
                pass
        self._lockfile.clear()
        try:
            os.rmdir(self._lockdir)  # only if no other run's lock file is left in it
        except OSError:
            pass

    _delete_locks._viscoimpact = True
    FilePersistence._delete_locks = _delete_locks
    return True
