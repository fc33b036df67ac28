# Bindings of the workflow to viscoimpact.pipeline (all logic lives there, unit-tested):
# the workflow's folder and config are passed in, ConfigError becomes Snakemake's WorkflowError.
import functools
import os
from pathlib import Path

from snakemake.exceptions import WorkflowError

from viscoimpact import pipeline as _pl

#: final outputs of `rule all` (each figure's rule file extends it; bench targets do not), and
#: report(...) outputs of other targets (bench) that `make report` shows once they exist
ALL, REPORT_IF_PRESENT = [], []
#: this workflow's folder, also as a module of another workflow (workflow.current_basedir is
#: the folder of the file being parsed: this one's parent's parent)
BASEDIR = str(Path(str(workflow.current_basedir)).resolve().parents[1])
#: the package sources beside the Snakefile, declared as inputs of the rules that use them
PKG_DIR = _pl.package_dir(BASEDIR)


def _workflow_error(fn):
    @functools.wraps(fn)
    def wrapped(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except _pl.ConfigError as err:
            raise WorkflowError(str(err)) from None

    return wrapped


# a path given to a rule: one with braces (a project folder x{name}) relative to the working
# directory, since Snakemake would read the braces as wildcards
rule_path = _workflow_error(_pl.rule_path)


def pinned_env(name):
    """The conda environment of workflow/envs/<name>.yaml, pinned to requirements.lock.
    Snakemake formats a conda path with the job's wildcards after joining it to the rule
    file's folder, so inside a project folder with braces (x{name}) the path is given whole,
    its braces doubled (str.format's escape, which that formatting honours)."""
    if "{" not in BASEDIR and "}" not in BASEDIR:
        return f"../envs/{name}.yaml"
    path = os.path.join(BASEDIR, "workflow", "envs", f"{name}.yaml")
    return path.replace("{", "{{").replace("}", "}}")


# a rule's `src` input: the modules (dotted names) its script imports, and theirs
@_workflow_error
def pkg_deps(*names):
    return [rule_path(p) for p in _pl.pkg_deps(PKG_DIR, *names)]


# a rule's params: only the keys of config[section] that it reads
config_keys = _workflow_error(functools.partial(_pl.config_subset, config))
check_config = _workflow_error(functools.partial(_pl.check_config, basedir=BASEDIR))
checked_measurements = _workflow_error(functools.partial(_pl.checked_measurements, basedir=BASEDIR))
approx7_sizes = _workflow_error(functools.partial(_pl.approx7_sizes, basedir=BASEDIR))
clear_stale_locks = _pl.clear_stale_locks
fill_config_defaults = functools.partial(_pl.fill_config_defaults, basedir=BASEDIR)


@_workflow_error
def data_path(cfg, section, key):  # viscoimpact:NAME is shipped, else as given (docs/paths.md)
    return rule_path(_pl.data_path(cfg, BASEDIR, section, key))


@_workflow_error
def measurement_file(entry):
    return rule_path(_pl.data_file(BASEDIR, entry["file"]))  # the CSV of an entry, as data_path


def config_error(err):  # a short WorkflowError naming the key, from validate's error
    msg = _pl.config_message(err)
    return err if msg is None else WorkflowError(msg)


def all_cores():  # every core of a local run; 1 where a cluster executor leaves it undefined
    try:
        return workflow.cores
    except WorkflowError:
        return 1
