# Speed against accuracy: the work-precision chart, the speed measurements and the stability
# map (`snakemake bench`, `make bench`).  Not part of `rule all`: nothing here is added to ALL.
# The work-precision timing runs in ONE job that takes every core, so that no other job of
# this workflow runs beside it and the ratios between methods hold on a noisy machine; the
# stability sweep is one job per method (wildcard), gathered afterwards.

BENCH = config["bench"]
BENCH_SRC = pkg_deps("bench", "io")


def check_bench_config(cfg):
    """Checks of config['bench'] the schema cannot express; WorkflowError naming the key."""
    b = cfg["bench"]
    for part in ("work_precision", "speed", "stability"):
        lo, hi = b[part]["s_min"], b[part]["s_max"]
        if not lo < hi:
            raise WorkflowError(
                f"invalid config: bench.{part}.s_min must be smaller than bench.{part}.s_max;"
                f" got bench.{part}.s_min={lo!r}, bench.{part}.s_max={hi!r}"
            )
    for part in ("work_precision", "stability"):
        for method, values in b[part]["settings"].items():
            if list(values) != sorted(values, reverse=True) or len(set(values)) != len(values):
                raise WorkflowError(
                    f"invalid config: bench.{part}.settings.{method} must be strictly "
                    f"decreasing (loose to tight); got {values!r}"
                )
    ints = [("reference_dps",), ("seed",), ("limits", "max_steps"), ("limits", "max_nfev")]
    ints += [("work_precision", k) for k in ("n_s", "repeats", "vector_n")]
    ints += [("speed", k) for k in ("batch_n", "repeats", "dop853_n", "fresh_n", "fresh_runs")]
    ints += [("stability", "n_s")]
    for path in ints:
        v = b
        for k in path:
            v = v[k]
        if not isinstance(v, int) or isinstance(v, bool):  # JSON Schema counts 9.0 as integer
            raise WorkflowError(
                f"invalid config: bench.{'.'.join(path)} must be an integer; got {v!r}"
            )


check_bench_config(config)


def _all_cores():
    """Every core of a local run (--cores); 1 where a cluster executor leaves the total
    undefined: there each job has its own allocation (set-threads or cpus_per_task to widen)."""
    try:
        return workflow.cores
    except WorkflowError:
        return 1


BENCH_TIMING_THREADS = _all_cores()


rule bench_reference:
    """The 30-digit mpmath reference at every point of the benchmark, computed once."""
    input:
        src=pkg_deps("reference", "bench", "io"),
    output:
        "results/bench/reference.nc",
    params:
        bench=BENCH,
    log:
        "logs/bench_reference.log",
    script:
        "../scripts/bench_reference.py"


rule bench_work_precision:
    """Every method at every setting on the same points, timed in one process; the batch and
    fresh-process timings of solve_impact and its ratio to DOP853."""
    input:
        ref=rules.bench_reference.output[0],
        src=BENCH_SRC + pkg_deps("model", "universal", "asymptotics"),
    output:
        "results/bench/work_precision.nc",
    params:
        bench=BENCH,
    # all cores: no other job runs beside the timing
    threads: BENCH_TIMING_THREADS
    log:
        "logs/bench_work_precision.log",
    script:
        "../scripts/bench_work_precision.py"


rule bench_stability_method:
    """Status of one method over the s grid and its settings (NaN, wrong or missed events,
    did not finish, error above tolerance)."""
    input:
        ref=rules.bench_reference.output[0],
        src=BENCH_SRC + pkg_deps("model", "universal", "asymptotics"),
    output:
        "results/bench/stability/{method}.nc",
    wildcard_constraints:
        method="|".join(BENCH["stability"]["methods"]),
    params:
        bench=BENCH,
    log:
        "logs/bench_stability_method/{method}.log",
    script:
        "../scripts/bench_stability.py"


rule bench_stability:
    """Gather the per-method stability sweeps into one file."""
    input:
        parts=expand(rules.bench_stability_method.output[0],
                     method=BENCH["stability"]["methods"]),
        src=BENCH_SRC,
    output:
        "results/bench/stability.nc",
    params:
        methods=BENCH["stability"]["methods"],
        bench=BENCH,
    log:
        "logs/bench_stability.log",
    script:
        "../scripts/bench_gather.py"


rule bench_plot_work_precision:
    """Work-precision chart: error against time per solve, one line per method."""
    input:
        nc=rules.bench_work_precision.output[0],
        src=pkg_deps("benchplots", "plotting"),
    output:
        png=report("results/bench/work_precision.png", caption="../report/bench.rst",
                   category="Benchmark"),
        pdf="results/bench/work_precision.pdf",
    params:
        kind="work_precision",
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/bench_plot_work_precision.log",
    script:
        "../scripts/bench_plot.py"


rule bench_plot_stability:
    """Stability map: status of every method over s and its settings."""
    input:
        nc=rules.bench_stability.output[0],
        src=pkg_deps("benchplots", "plotting"),
    output:
        png=report("results/bench/stability.png", caption="../report/bench_stability.rst",
                   category="Benchmark"),
        pdf="results/bench/stability.pdf",
    params:
        kind="stability",
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/bench_plot_stability.log",
    script:
        "../scripts/bench_plot.py"


rule bench_summary:
    """Speed ratios at equal accuracy, the timings, the work-precision table and where each
    method fails, as text."""
    input:
        wp=rules.bench_work_precision.output[0],
        stab=rules.bench_stability.output[0],
        src=BENCH_SRC,
    output:
        "results/bench/summary.txt",
    params:
        target=BENCH["work_precision"]["target_error"],
    log:
        "logs/bench_summary.log",
    script:
        "../scripts/bench_summary.py"


rule bench:
    """`snakemake bench`: every benchmark output (not part of `rule all`)."""
    input:
        rules.bench_reference.output,
        rules.bench_work_precision.output,
        rules.bench_stability.output,
        rules.bench_plot_work_precision.output,
        rules.bench_plot_stability.output,
        rules.bench_summary.output,
