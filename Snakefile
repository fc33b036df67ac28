# viscoimpact: Snakemake pipeline reproducing the figures of "Collision of polymer particle with
# rigid barrier" (Inzh.-Fiz. Zh. 51(6), 909-916, 1986).  Thin on purpose: the rules live in
# workflow/rules/, the science in src/viscoimpact/.
import os

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version, validate

from viscoimpact import pipeline as _pipeline

min_version("9.0")

# this Snakefile's folder: workflow.current_basedir is the folder of the file being parsed, so
# it is this one also when the workflow is a `module` of another (whose folder workflow.basedir
# then is); common.smk finds schemas, package sources and shipped data from it (docs/paths.md)
VISCOIMPACT_DIR = str(workflow.current_basedir)

# config files: plain, bounded YAML (docs/reliability.md).  The workflow's own file is checked
# before Snakemake loads it; a --configfile has been loaded (and a YTE template in it run) by
# Snakemake before this Snakefile starts, so its check can only stop the run, not undo that.
_CONFIGFILE = os.path.join(VISCOIMPACT_DIR, "config", "config.yaml")
try:
    for _f in [_CONFIGFILE, *workflow.overwrite_configfiles]:
        _pipeline.check_config_file(_f)
except _pipeline.ConfigError as err:
    raise WorkflowError(str(err)) from None


# the workflow's own config, found beside this Snakefile whatever the working directory
# (--directory); --configfile and --config override its values.  As a module given `config:`,
# Snakemake skips this line: the keys that config leaves out are filled in from this file.
configfile: _CONFIGFILE


include: "workflow/rules/common.smk"


fill_config_defaults(config)


# stop on a bad config before any job, with a message naming the key
try:
    _pipeline.check_config_size(config)
    validate(config, "workflow/schemas/config.schema.yaml")
except _pipeline.ConfigError as err:
    raise WorkflowError(str(err)) from None
except WorkflowError as err:
    raise config_error(err) from None
check_config(config)
if workflow.is_main_process:
    # a run killed with SIGKILL leaves Snakemake's lock behind: drop it if no other run is
    # alive; each run shares the run lock while it lives, and removes only its own lock files
    clear_stale_locks()
    _pipeline.protect_other_runs_locks()
    # the jobs' outputs move into place only while this process is alive (io.atomic_path)
    _pipeline.mark_run()


# each figure's rule file appends its final outputs to ALL (common.smk)
include: "workflow/rules/fig1.smk"
include: "workflow/rules/fig2.smk"
include: "workflow/rules/measurements.smk"
include: "workflow/rules/fig3.smk"
include: "workflow/rules/fig4.smk"
include: "workflow/rules/models.smk"
include: "workflow/rules/br_full.smk"
include: "workflow/rules/spectrum.smk"
include: "workflow/rules/material.smk"
include: "workflow/rules/replication.smk"
include: "workflow/rules/report.smk"

# speed against accuracy: `snakemake bench`, not part of rule all
include: "workflow/rules/bench.smk"


# the report's front page (snakemake --report results/report.html)
report: "workflow/report/workflow.rst"


rule all:
    default_target: True
    input:
        ALL,
