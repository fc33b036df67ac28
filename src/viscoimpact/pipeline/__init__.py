"""What the Snakemake workflow needs, in Python: unit-testable, no Snakemake import.

``workflow/rules/common.smk`` binds the workflow's folder and ``config`` to these functions and
turns :class:`ConfigError` into Snakemake's WorkflowError; nothing else of the workflow layer
holds logic.  One module per concern; every name stays importable from
``viscoimpact.pipeline``:

* :mod:`.deps`: :func:`pkg_deps`, the package modules a rule's script imports, transitively,
  as paths: the rule's ``src`` input, so that editing a module reruns exactly the rules that
  use it (a regular-expression import scanner).
* :mod:`.config`: :func:`check_config` and its parts, the checks the JSON Schema cannot
  express, before any job, each naming the key; :func:`config_message` shortens a schema
  error to the key; :func:`config_subset`, the keys a rule reads, for its params.
* :mod:`.datafiles`: data-file settings, resolved (``viscoimpact:NAME`` confined to the
  package's data folder) and checked through the guarded reader (:mod:`viscoimpact.files`).
* :mod:`.checked`: the measurement files checked at parse time, with the cache of checked
  files.
* :mod:`.locks`: recovery of a run killed with SIGKILL, the run identity of jobs, and the
  isolated patch of Snakemake's lock removal (pinned to one Snakemake version).
"""

from __future__ import annotations

from .checked import (
    CHECKED_CACHE,
    _checker_stamp,
    _load_checked,
    _save_checked,
    approx7_sizes,
    checked_measurements,
    measurement_defaults,
)
from .config import (
    MAX_CONFIG_ALIASES,
    MAX_CONFIG_BYTES,
    MAX_CONFIG_NODES,
    check_bench_config,
    check_config,
    check_config_file,
    check_config_size,
    check_fig3_speeds,
    check_finite,
    check_grid,
    check_materials_config,
    config_message,
    config_subset,
    fill_config_defaults,
)
from .datafiles import (
    SHIPPED,
    _load_schema,
    check_data_files,
    data_file,
    data_file_keys,
    data_path,
    missing_data_file,
    schema_dir,
    shipped_data_dir,
)
from .deps import _imports, _is_module, _resolve, module_path, package_dir, pkg_deps, rule_path
from .errors import ConfigError
from .locks import (
    RUN_ENV,
    RUN_FLOCK,
    SNAKEMAKE_PINNED,
    clear_stale_locks,
    mark_run,
    protect_other_runs_locks,
)

__all__ = [
    "CHECKED_CACHE", "MAX_CONFIG_ALIASES", "MAX_CONFIG_BYTES", "MAX_CONFIG_NODES", "RUN_ENV",
    "RUN_FLOCK", "SHIPPED", "SNAKEMAKE_PINNED", "ConfigError", "approx7_sizes",
    "check_bench_config", "check_config", "check_config_file", "check_config_size",
    "check_data_files", "check_fig3_speeds", "check_finite", "check_grid",
    "check_materials_config", "checked_measurements", "config_message", "config_subset",
    "clear_stale_locks", "data_file", "data_file_keys", "data_path", "fill_config_defaults",
    "mark_run", "measurement_defaults", "missing_data_file", "module_path", "package_dir",
    "pkg_deps", "protect_other_runs_locks", "rule_path", "schema_dir", "shipped_data_dir",
    "_checker_stamp", "_imports", "_is_module", "_load_checked", "_load_schema", "_resolve",
    "_save_checked",
]
