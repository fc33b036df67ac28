# Run the workflow on a Slurm cluster: `snakemake --workflow-profile profiles/slurm`.
# snakemake-executor-plugin-slurm (installed by requirements.lock) submits each job with sbatch
# (--export=ALL); on the node the job runs `python -m snakemake` of the same virtual
# environment, so the repository and .venv must be on a file system the nodes share.
# For a real cluster see README.md, "Running on a Slurm cluster": partition, account, and
# resources per rule (set-resources below).  Options on the command line override these.
executor: slurm
# at most this many jobs queued or running at once (sweeps are split into many small jobs)
jobs: 50
# a shared file system may show a job's outputs to the submitting host late
latency-wait: 60
slurm-init-seconds-before-status-checks: 5
# squeue works without an accounting database (slurmdbd); where sacct works, delete this line
slurm-status-command: squeue
# clusters that charge an account: delete this line and set slurm_account below
slurm-no-account: true
slurm-logdir: logs/slurm
# resources of every job unless a rule has its own (set-resources); runtime in minutes
default-resources:
  slurm_partition: debug
  # slurm_account: my_project
  mem_mb: 1000
  runtime: 30
  cpus_per_task: 1
# per rule, e.g. a heavy sweep's jobs, and the work-precision timing (which runs on one core
# of its own allocation unless given more, here a whole 8-core node):
# set-resources:
#   bench_stability_method:
#     runtime: 120
#     mem_mb: 4000
#   bench_work_precision:
#     cpus_per_task: 8
# set-threads:
#   bench_work_precision: 8
