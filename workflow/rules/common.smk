# Helpers shared by the Snakefile and the rule files.
import functools
import re
from pathlib import Path

from snakemake.exceptions import WorkflowError

#: final outputs of `rule all`: each figure's rule file extends it (bench targets do not)
ALL = []

#: outputs marked with report(...) of targets outside `rule all` (bench): the report of
#: `rule report_targets` (make report) shows those that exist; each such rule file extends it
REPORT_IF_PRESENT = []

#: the package sources, resolved beside the Snakefile (not the working directory)
PKG_DIR = Path(workflow.basedir).resolve() / "src" / "viscoimpact"


def pkg_module(name):
    """Path of src/viscoimpact/<name>.py, to declare as an input of the rules that use it,
    so that editing the module reruns them."""
    return str(PKG_DIR / f"{name}.py")


_FROM_IMPORT = re.compile(
    r"^[ \t]*from[ \t]+(\.[\w.]*|viscoimpact(?:\.[\w.]+)?)[ \t]+import[ \t]+(\([^)]*\)|.*)$",
    re.MULTILINE)
_IMPORT = re.compile(r"^[ \t]*import[ \t]+(.*)$", re.MULTILINE)


@functools.cache
def _pkg_imports(name):
    """Modules of the package that src/viscoimpact/<name>.py imports (relative or absolute),
    at any depth of the file; read once per parse.  A regular expression, not ast: 22 rules
    ask for some 170 modules at each start (tests/test_reproducibility.py checks the result
    against an ast reading)."""
    text = (PKG_DIR / f"{name}.py").read_text()
    found = set()
    for mod, names in _FROM_IMPORT.findall(text):
        mod = mod.removeprefix("viscoimpact").lstrip(".")
        if mod:
            found.add(mod.split(".")[0])
        found |= set(re.findall(r"\w+", names.split("#")[0] if "(" not in names else names))
    for names in _IMPORT.findall(text):
        found |= {m.split(".")[1] for m in re.findall(r"viscoimpact\.\w+", names)}
    return {m for m in found if (PKG_DIR / f"{m}.py").is_file()}


def pkg_deps(*names):
    """The modules ``names`` and every package module they import, transitively (and the
    package's __init__), as paths: a rule's ``src`` input, so that editing any module its
    script runs reruns it, and only those."""
    todo, seen = ["__init__", *names], set()
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(_pkg_imports(m) - seen)
    return sorted(pkg_module(m) for m in seen)


def config_keys(section, keys):
    """The entries ``keys`` of config[section], for a rule's params: the rule then reruns when
    one of these changes and not for the section's other keys (tests/test_reproducibility.py
    reads the call and the ``*_KEYS`` tuple it names)."""
    missing = [k for k in keys if k not in config[section]]
    if missing:
        raise WorkflowError(f"config_keys: {section} has no key(s) {missing}")
    return {k: config[section][k] for k in keys}


def _looks_numeric(x):
    try:
        return isinstance(x, str) and float(x) == float(x)
    except ValueError:
        return False


def config_error(err):
    """A short WorkflowError naming the config key, from snakemake.utils.validate's error
    (whose message would otherwise be dominated by a dump of the schema)."""
    cause = err.__context__
    if cause is None or not hasattr(cause, "absolute_path"):
        return err
    key = ".".join(str(p) for p in cause.absolute_path) or "(top level)"
    msg = f"invalid config: {key}: {cause.message}"
    if cause.validator == "type" and _looks_numeric(cause.instance):
        msg += f" (YAML reads {cause.instance} as a string: write it with a decimal point, 1.0e-4)"
    return WorkflowError(msg)


def check_config(cfg):
    """Checks the schema cannot express; raises WorkflowError naming the offending keys."""
    check_finite(cfg)
    check_data_files(cfg)
    fig2 = cfg["fig2"]
    if not fig2["beta_min"] < fig2["beta_max"]:
        raise WorkflowError(
            "invalid config: fig2.beta_min must be smaller than fig2.beta_max; got "
            f"fig2.beta_min={fig2['beta_min']!r}, fig2.beta_max={fig2['beta_max']!r}"
        )
    if not isinstance(fig2["n_beta"], int):  # JSON Schema counts 9.0 as an integer
        raise WorkflowError(
            f"invalid config: fig2.n_beta must be an integer; got {fig2['n_beta']!r}"
        )
    _check_grid(cfg, "models", "s_min", "s_max", "n_s")
    her = cfg["hereditary"]
    _check_grid(cfg, "hereditary", "lam_min", "lam_max", "n_speeds")
    _check_grid(cfg, "hereditary", "one_mode_lam_min", "one_mode_lam_max", "one_mode_n_lam")
    for key in ("per_decade", "n_steps"):
        if not isinstance(her[key], int):
            raise WorkflowError(f"invalid config: hereditary.{key} must be an integer; got "
                                f"{her[key]!r}")
    check_materials_config(cfg)


# --- recovery after a killed run ------------------------------------------------------------
import fcntl
import shutil

#: held (flock) by every snakemake process running this workflow, for the process's lifetime
RUN_FLOCK = Path(".snakemake") / "viscoimpact.flock"
_run_flock = None


def clear_stale_locks():
    """Remove Snakemake's directory lock when it is provably stale; return whether it did.

    Snakemake locks a working directory with files under .snakemake/locks/ and deletes them on
    exit, but a run killed with SIGKILL (or a power loss) leaves them behind, and every later
    run stops with LockException until `snakemake --unlock`.  Each run of this workflow holds
    an OS lock (flock) on RUN_FLOCK while it lives; the kernel drops it when the process dies,
    however it dies.  Getting it thus proves that no other run of this workflow is active in
    this directory, so lock files there are left over from a dead run.  If another run holds
    it, nothing is touched and Snakemake's own lock check applies as usual.
    """
    global _run_flock
    if _run_flock is not None:
        return False
    RUN_FLOCK.parent.mkdir(exist_ok=True)
    fh = open(RUN_FLOCK, "a")  # not inherited by the jobs' processes (PEP 446)
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:  # another live run holds it (or flock is unsupported here)
        fh.close()
        return False
    _run_flock = fh  # kept open, so the lock lasts as long as this process
    locks = Path(".snakemake") / "locks"
    if locks.is_dir() and any(locks.iterdir()):
        shutil.rmtree(locks)
        return True
    return False


# --- checks of every section, driven by the schemas --------------------------------------------
import math

import yaml

SCHEMA_DIR = Path(workflow.basedir).resolve() / "workflow" / "schemas"


def _non_finite(node, key=""):
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(
        node, list) else ()
    for k, v in items:
        sub = f"{key}.{k}" if key else str(k)
        if isinstance(v, float) and not math.isfinite(v):
            yield sub, v
        else:
            yield from _non_finite(v, sub)


def check_finite(cfg):
    """NaN passes every JSON Schema bound (all comparisons with it are false): reject it, and
    infinities, anywhere in the config, naming the key."""
    for key, value in _non_finite(cfg):
        raise WorkflowError(f"invalid config: {key}: must be a finite number; got {value!r}")


def _load_schema(name):
    return yaml.safe_load((SCHEMA_DIR / name).read_text())


def data_file_keys(schema=None, key=(), root=None):
    """Keys (tuples) that a schema marks ``x-data-file: true``: a path to a file that must
    exist, relative to the workflow directory (beside the Snakefile) unless absolute."""
    if schema is None:
        schema = _load_schema("config.schema.yaml")
    ref = schema.get("$ref")
    if ref and ref.startswith("#/"):  # a definition inside the same schema file
        schema = root
        for part in ref[2:].split("/"):
            schema = schema[part]
    elif ref:
        schema = root = _load_schema(ref)
    if schema.get("x-data-file"):
        yield key
    for name, sub in schema.get("properties", {}).items():
        yield from data_file_keys(sub, key + (name,), root if root is not None else schema)


def data_file(path):
    """A data-file setting resolved as check_data_files does (use it for the rule's input)."""
    return str(Path(workflow.basedir).resolve() / path)


def check_data_files(cfg):
    """Every data-file setting (see data_file_keys) names an existing file."""
    for key in data_file_keys():
        node = cfg
        for k in key:
            node = node.get(k) if isinstance(node, dict) else None
        if node is None:
            continue  # an optional setting left out
        if not Path(data_file(node)).is_file():
            raise WorkflowError(
                f"invalid config: {'.'.join(key)}: data file {node!r} not found "
                f"(looked for {data_file(node)})"
            )


def data_path(cfg, section, key):
    """The data file config[section][key], resolved against the workflow directory if
    relative (like the configfile, whatever the working directory)."""
    p = Path(cfg[section][key])
    return str(p if p.is_absolute() else Path(workflow.basedir).resolve() / p)


def _check_grid(cfg, section, lo, hi, n):
    sec = cfg[section]
    if not sec[lo] < sec[hi]:
        raise WorkflowError(
            f"invalid config: {section}.{lo} must be smaller than {section}.{hi}; got "
            f"{section}.{lo}={sec[lo]!r}, {section}.{hi}={sec[hi]!r}"
        )
    if not isinstance(sec[n], int):  # JSON Schema counts 9.0 as an integer
        raise WorkflowError(f"invalid config: {section}.{n} must be an integer; got {sec[n]!r}")


def check_materials_config(cfg):
    """Grids of fig3/fig4, and every data file present and well formed, before any job."""
    _check_grid(cfg, "fig3", "u0_min", "u0_max", "n_u0")
    _check_grid(cfg, "fig4", "t_min", "t_max", "n_t")
    from viscoimpact.materials import MaterialsError, load_materials, read_ed_csv
    from viscoimpact.replication import load_paper_numbers

    def read(section, key, reader, *args):
        try:
            return reader(data_path(cfg, section, key), *args)
        except MaterialsError as err:
            raise WorkflowError(f"invalid data file {section}.{key}: {err}") from None

    data = read("materials", "data_file", load_materials)
    read("materials", "ed_table", read_ed_csv)
    read("replication", "paper_numbers", load_paper_numbers, data)
