# Fig. 3: specific dissipated energy E_d(U0) of PMMA and PS; Eq. (13) and the full solver.

FIG3_MATERIALS_KEYS = ("poisson_ratio_glassy",)


rule fig3_compute:
    """Eq. (13) coefficient from the solver, fits of E_d(U0) with standard errors, eta_i by
    inverting Eq. (13), and the full-solver prediction (cheapest model meeting the tolerance)."""
    input:
        data=data_path(config, "materials", "data_file"),
        table=data_path(config, "materials", "ed_table"),
        src=pkg_deps("replication.fig3", "materials", "io"),
    output:
        nc="results/fig3/fig3_energy.nc",
        csv="results/fig3/eta_i.csv",
    params:
        fig3=config["fig3"],
        materials=config_keys("materials", FIG3_MATERIALS_KEYS),
    log:
        "logs/fig3_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig3_compute.py"


rule fig3_plot:
    """Draw Fig. 3 from the computed data (restyling reruns only this rule), and write the
    numbers its caption quotes."""
    input:
        nc=rules.fig3_compute.output.nc,
        src=pkg_deps("plots.fig3", "replication.captions", "io"),
    output:
        png=report("results/fig3/fig3_energy.png", caption="../report/fig3.rst",
                   category="Fig. 3"),
        pdf=report("results/fig3/fig3_energy.pdf", caption="../report/fig3.rst",
                   category="Fig. 3"),
        numbers="results/fig3/fig3_numbers.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
        # the tolerance of the asymptotes, applied to Eq. (13) in panel (c) and the caption
        validity_tolerance=config["fig2"]["validity_tolerance"],
    log:
        "logs/fig3_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig3_plot.py"


ALL.extend([*rules.fig3_compute.output, *rules.fig3_plot.output])
