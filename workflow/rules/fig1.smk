# Fig. 1: the contact radius a(t) through loading and unloading, and t_1(t).


rule fig1_compute:
    """Trajectories of Eqs. (8)-(9) for a few s, resampled on t/t_i, with t_1(t)."""
    input:
        src=pkg_deps("replication.fig1", "io"),
    output:
        nc="results/fig1/contact_radius.nc",
    params:
        fig1=config["fig1"],
    log:
        "logs/fig1_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig1_compute.py"


rule fig1_plot:
    """Draw Fig. 1 from the computed trajectories, and write the numbers its caption quotes."""
    input:
        nc=rules.fig1_compute.output.nc,
        src=pkg_deps("plots.fig1", "replication.captions", "io"),
    output:
        png=report("results/fig1/fig1_contact_radius.png", caption="../report/fig1.rst",
                   category="Fig. 1"),
        pdf=report("results/fig1/fig1_contact_radius.pdf", caption="../report/fig1.rst",
                   category="Fig. 1"),
        numbers="results/fig1/fig1_numbers.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/fig1_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig1_plot.py"


ALL.extend([*rules.fig1_compute.output, *rules.fig1_plot.output])
