# Fig. 2: the restitution coefficient K(beta) and the validity ranges of Eqs. (11), (12).


rule fig2_compute:
    """Solve Eqs. (8)-(9) on the beta grid, evaluate the asymptotes (11), (12), check the
    paper's validity claims."""
    input:
        # the validity verdicts are judged by the rules of the replication rows
        paper_numbers=data_path(config, "replication", "paper_numbers"),
        data=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.fig2", "materials", "io"),
    output:
        nc="results/fig2/k_beta.nc",
        csv=report(
            "results/fig2/asymptote_validity.csv",
            caption="../report/asymptote_validity.rst",
            category="Fig. 2",
        ),
    params:
        fig2=config["fig2"],
    log:
        "logs/fig2_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig2_compute.py"


rule fig2_plot:
    """Draw Fig. 2 from the computed curve (restyling reruns only this rule), and write the
    numbers its caption quotes."""
    input:
        nc=rules.fig2_compute.output.nc,
        csv=rules.fig2_compute.output.csv,
        src=pkg_deps("plots.fig2", "replication.captions", "io"),
    output:
        png=report(
            "results/fig2/fig2_k_beta.png",
            caption="../report/fig2.rst",
            category="Fig. 2",
        ),
        pdf=report(
            "results/fig2/fig2_k_beta.pdf",
            caption="../report/fig2.rst",
            category="Fig. 2",
        ),
        numbers="results/fig2/fig2_numbers.rst",
        # the validity table as the report shows it (the CSV's caption includes it)
        table="results/fig2/asymptote_validity.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/fig2_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig2_plot.py"


ALL.extend([*rules.fig2_compute.output, *rules.fig2_plot.output])
