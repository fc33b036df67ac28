# Fig. 4 and Eq. (10): butyl rubber relaxation from beta(t_i), NR by Eq. (11), steel balls on
# rubber (duration against (M^2/(R U0))^(1/5), K against duration).

FIG4_MATERIALS_KEYS = ("poisson_ratio_rubber", "density_steel", "nr_duration_for_H")
FIG4_FIG2_KEYS = ("validity_tolerance",)


rule fig4_compute:
    """G_i, eta_i, H of BR two ways (closed form, quadrature), NR estimates, the Fig. 4 curves."""
    input:
        data=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.fig4", "materials", "io"),
    output:
        spectrum="results/fig4/br_spectrum.nc",
        impact="results/fig4/fig4_impact.nc",
    params:
        fig4=config["fig4"],
        materials=config_keys("materials", FIG4_MATERIALS_KEYS),
        # where Eq. (11) is valid, for the NR lines of Fig. 4b
        fig2=config_keys("fig2", FIG4_FIG2_KEYS),
    log:
        "logs/fig4_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig4_compute.py"


rule fig4_plot:
    """Draw Fig. 4 and the BR spectrum from the computed data, and write the numbers their
    caption (one for both figures) quotes."""
    input:
        spectrum=rules.fig4_compute.output.spectrum,
        impact=rules.fig4_compute.output.impact,
        src=pkg_deps("plots.fig4", "replication.captions", "io"),
    output:
        png=report("results/fig4/fig4_impact.png", caption="../report/fig4.rst",
                   category="Fig. 4"),
        pdf=report("results/fig4/fig4_impact.pdf", caption="../report/fig4.rst",
                   category="Fig. 4"),
        spectrum_png=report("results/fig4/br_spectrum.png", caption="../report/fig4.rst",
                            category="Fig. 4"),
        spectrum_pdf=report("results/fig4/br_spectrum.pdf", caption="../report/fig4.rst",
                            category="Fig. 4"),
        numbers="results/fig4/fig4_numbers.rst",
    params:
        fig4_stem=lambda wildcards, output: output.png.removesuffix(".png"),
        spectrum_stem=lambda wildcards, output: output.spectrum_png.removesuffix(".png"),
    log:
        "logs/fig4_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/fig4_plot.py"


ALL.extend([*rules.fig4_compute.output, *rules.fig4_plot.output])
