# Speed against accuracy: the work-precision chart, the speed measurements and the stability
# map (`snakemake bench`, `make bench`).  Not part of `rule all`: nothing here is added to ALL.
# The work-precision timing runs in ONE job that takes every core, so that no other job of
# this workflow runs beside it and the ratios between methods hold on a noisy machine; the
# stability sweep is one job per method (wildcard), gathered afterwards.

BENCH = config["bench"]
# the keys each rule reads (dotted: nested), so that e.g. bench.speed.repeats reruns only the
# timing job, not the 30-digit reference
REFERENCE_KEYS = ("reference_dps", "seed", "work_precision.n_s", "work_precision.s_min",
                  "work_precision.s_max", "stability.n_s", "stability.s_min", "stability.s_max")
WORK_PRECISION_KEYS = ("limits", "seed", "tolerance_factor", "speed", "work_precision.settings",
                       "work_precision.peers",
                       "work_precision.repeats", "work_precision.repeat_below",
                       "work_precision.vector_n")
STABILITY_KEYS = ("limits", "tolerance_factor", "stability.settings")
PEERS_KEYS = ("seed", "peers")
HEREDITARY_KEYS = ("hereditary",)
# all cores: no other job runs beside the timing (1 on a cluster executor)
BENCH_TIMING_THREADS = all_cores()


rule bench_reference:
    """The 30-digit mpmath reference at every point of the benchmark, computed once."""
    input:
        src=pkg_deps("bench.points", "bench.reference_set", "io"),
    output:
        "results/bench/reference.nc",
    params:
        bench=config_keys("bench", REFERENCE_KEYS),
    log:
        "logs/bench_reference.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_reference.py"


rule bench_work_precision:
    """Every method at every setting on the same points, timed in one process; the batch and
    fresh-process timings of solve_impact and its ratio to DOP853."""
    input:
        ref=rules.bench_reference.output[0],
        src=pkg_deps("bench.reference_set", "bench.work_precision", "bench.summary", "io"),
    output:
        "results/bench/work_precision.nc",
    params:
        bench=config_keys("bench", WORK_PRECISION_KEYS),
    # all cores: no other job runs beside the timing
    threads: BENCH_TIMING_THREADS
    log:
        "logs/bench_work_precision.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_work_precision.py"


rule bench_stability_method:
    """Status of one method over the s grid and its settings (NaN, wrong or missed events,
    did not finish, error above tolerance)."""
    input:
        ref=rules.bench_reference.output[0],
        src=pkg_deps("bench.methods", "bench.reference_set", "bench.stability", "io"),
    output:
        "results/bench/stability/{method}.nc",
    wildcard_constraints:
        method="|".join(BENCH["stability"]["methods"]),
    params:
        bench=config_keys("bench", STABILITY_KEYS),
    log:
        "logs/bench_stability_method/{method}.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_stability.py"


rule bench_stability:
    """Gather the per-method stability sweeps into one file."""
    input:
        parts=expand(rules.bench_stability_method.output[0],
                     method=BENCH["stability"]["methods"]),
        src=pkg_deps("bench.stability", "io"),
    output:
        "results/bench/stability.nc",
    params:
        methods=BENCH["stability"]["methods"],
        bench=config_keys("bench", STABILITY_KEYS),
    log:
        "logs/bench_stability.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_gather.py"


rule bench_plot_work_precision:
    """Work-precision chart: error against time per solve, one line per method."""
    input:
        nc=rules.bench_work_precision.output[0],
        src=pkg_deps("plots.bench", "io"),
    output:
        png=report("results/bench/work_precision.png", caption="../report/bench.rst",
                   category="Benchmark"),
        pdf=report("results/bench/work_precision.pdf", caption="../report/bench.rst",
                   category="Benchmark"),
    params:
        kind="work_precision",
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/bench_plot_work_precision.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_plot.py"


rule bench_plot_stability:
    """Stability map: status of every method over s and its settings."""
    input:
        nc=rules.bench_stability.output[0],
        src=pkg_deps("plots.bench", "io"),
    output:
        png=report("results/bench/stability.png", caption="../report/bench_stability.rst",
                   category="Benchmark"),
        pdf=report("results/bench/stability.pdf", caption="../report/bench_stability.rst",
                   category="Benchmark"),
    params:
        kind="stability",
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/bench_plot_stability.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_plot.py"


rule bench_hereditary:
    """Work-precision of the fast hereditary solver (BR Prony series over modes per decade and
    rtol), Radau at rtol 1e-8 timed in the same process, both against Radau at
    rtol 1e-11."""
    input:
        src=pkg_deps("bench.hereditary", "io"),
    output:
        "results/bench/hereditary.nc",
    params:
        bench=config_keys("bench", HEREDITARY_KEYS),
    # all cores: no other job runs beside the timing
    threads: BENCH_TIMING_THREADS
    log:
        "logs/bench_hereditary.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_hereditary.py"


rule bench_plot_hereditary:
    """Hereditary work-precision chart: error in K and t_i against CPU time per impact."""
    input:
        nc=rules.bench_hereditary.output[0],
        src=pkg_deps("plots.bench", "io"),
    output:
        png=report("results/bench/hereditary.png", caption="../report/bench_hereditary.rst",
                   category="Benchmark"),
        pdf=report("results/bench/hereditary.pdf", caption="../report/bench_hereditary.rst",
                   category="Benchmark"),
    params:
        kind="hereditary",
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/bench_plot_hereditary.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_plot.py"


rule bench_peers:
    """ours against heyoka (scalar, batch) and numbalsoda (LSODA, DOP853) at equal accuracy,
    timed interleaved in one process; missing peers are skipped and named."""
    input:
        src=pkg_deps("bench.peers", "io"),
    output:
        nc="results/bench/peers.nc",
        txt="results/bench/peers.txt",
    params:
        bench=config_keys("bench", PEERS_KEYS),
    # all cores: no other job runs beside the timing
    threads: BENCH_TIMING_THREADS
    log:
        "logs/bench_peers.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_peers.py"


rule bench_summary:
    """Speed ratios at equal accuracy, the timings, the work-precision table and where each
    method fails, and the hereditary solver's lines, as text."""
    input:
        wp=rules.bench_work_precision.output[0],
        stab=rules.bench_stability.output[0],
        her=rules.bench_hereditary.output[0],
        src=pkg_deps("bench.summary", "bench.hereditary", "io"),
    output:
        "results/bench/summary.txt",
    params:
        target=BENCH["work_precision"]["target_error"],
    log:
        "logs/bench_summary.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_summary.py"


rule bench_invert_scale:
    """viscoimpact invert of 1e3, 1e4 and 1e5 impacts through (7): wall time and peak memory
    of each run in a fresh process (target at 1e5: <= 30 s, <= 500 MiB)."""
    input:
        src=pkg_deps("bench.invert_scale", "runs", "cli", "io"),
    output:
        nc="results/bench/invert_scale.nc",
        txt="results/bench/invert_scale.txt",
    params:
        sizes=[1000, 10000, 100000],
        model="approx7",
    # all cores: no other job runs beside the timing
    threads: BENCH_TIMING_THREADS
    log:
        "logs/bench_invert_scale.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_invert_scale.py"


rule bench:
    """`snakemake bench`: every benchmark output (not part of `rule all`)."""
    input:
        rules.bench_reference.output,
        rules.bench_work_precision.output,
        rules.bench_stability.output,
        rules.bench_plot_work_precision.output,
        rules.bench_plot_stability.output,
        rules.bench_summary.output,
        rules.bench_hereditary.output,
        rules.bench_plot_hereditary.output,
        rules.bench_peers.output,
        rules.bench_invert_scale.output,


# `make report` (rule report_targets) shows the charts once `make bench` has made them
REPORT_IF_PRESENT.extend([*rules.bench_plot_work_precision.output,
                          *rules.bench_plot_stability.output,
                          *rules.bench_plot_hereditary.output])
