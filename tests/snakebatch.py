"""Run many snakemake command lines for the price of one Snakemake import: a fork per run.

Usage: ``python snakebatch.py < jobs.json``, where the JSON is ``{"parallel": n, "jobs": [...]}``
and each job is ``{"argv": [...], "cwd": dir, "stdout": file, "stderr": file}``.  Prints the
JSON list of the runs' exit codes.  Each run is ``snakemake.cli.main(argv)`` in a forked
child, so the runs share no state; only the import (most of a short run's time) is shared.
Used by tests/conftest.py:run_snakemake_many.
"""

from __future__ import annotations

import json
import os
import sys
import traceback

import jsonschema  # noqa: F401 - imported here once, not in each fork
import smart_open  # noqa: F401
import snakemake.api  # noqa: F401
import snakemake.cli
import snakemake.dag  # noqa: F401
import snakemake.parser  # noqa: F401
import snakemake.utils  # noqa: F401
import snakemake.workflow  # noqa: F401

import viscoimpact.materials  # noqa: F401, E402
import viscoimpact.measurements.read  # noqa: F401, E402

# what the rule files import at parse time (about 1.2 s of each short run: numba, scipy,
# xarray); imported once, before the forks
import viscoimpact.replication.approx7  # noqa: F401, E402
import viscoimpact.replication.table  # noqa: F401, E402

# the slow part of a short run, done once before the forks: imports, plugin discovery
snakemake.cli.get_argument_parser()


def _child(job: dict) -> None:
    """Run one snakemake command line in this (forked) process and exit with its code."""
    code = 1
    try:
        os.makedirs(job["cwd"], exist_ok=True)
        os.chdir(job["cwd"])
        for fd, name in ((1, job["stdout"]), (2, job["stderr"])):
            f = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(f, fd)
            os.close(f)
        sys.argv = ["snakemake", *job["argv"]]
        try:
            snakemake.cli.main(job["argv"])
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
    except BaseException:
        traceback.print_exc()
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)


def main() -> None:
    spec = json.load(sys.stdin)
    jobs, parallel = spec["jobs"], max(1, int(spec.get("parallel", 1)))
    codes: list[int | None] = [None] * len(jobs)
    running: dict[int, int] = {}
    todo = list(range(len(jobs)))
    while todo or running:
        while todo and len(running) < parallel:
            i = todo.pop(0)
            sys.stdout.flush()
            sys.stderr.flush()
            pid = os.fork()
            if pid == 0:
                _child(jobs[i])
            running[pid] = i
        pid, status = os.wait()
        codes[running.pop(pid)] = os.waitstatus_to_exitcode(status)
    json.dump(codes, sys.stdout)


if __name__ == "__main__":
    main()
