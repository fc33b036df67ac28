# The replication table: each number the paper prints beside the pipeline's recomputed value.
# The BR (T, q, C) refitted through the full model (br_full) is judged here, at its tolerance:
# a changed tolerance reruns this rule only, not the fit.
REPLICATION_BR_FULL_KEYS = ("tolerance",)


rule replication:
    """Read the results of Figs. 2-4, recompute every printed number and judge it."""
    input:
        validity=rules.fig2_compute.output.csv,
        fig3=rules.fig3_compute.output.nc,
        spectrum=rules.fig4_compute.output.spectrum,
        impact=rules.fig4_compute.output.impact,
        approx7=rules.approx7_compute.output.rows,
        br_full=rules.br_full_compute.output.nc,
        br_prony=rules.spectrum_compute.output.csv,
        paper_numbers=data_path(config, "replication", "paper_numbers"),
        data=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.table", "replication.br_full", "replication.captions",
                     "materials", "io"),
    output:
        csv=report("results/replication.csv", caption="../report/replication.rst",
                   category="Replication"),
        md="results/replication.md",
        table="results/replication_table.rst",
    params:
        br_full=config_keys("br_full", REPLICATION_BR_FULL_KEYS),
    log:
        "logs/replication.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/replication.py"


ALL.extend([*rules.replication.output])
