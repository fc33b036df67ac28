# Beyond the paper (issue 23): the BR relaxation spectrum from the stand-in impacts without
# Eq. (10): a regularised non-negative Prony inversion through the full hereditary model
# (viscoimpact.measurements.prony_fit), beside the paper's Eq. (10) and the full-model Eq. (10)
# fit of results/models/br_full.nc; the GCV criterion and the window the impacts sense.
# n_speeds: the stand-in data's (as br_full); tolerance: the table's rule for the rows
SPECTRUM_BR_FULL_KEYS = ("n_speeds", "tolerance")
SPECTRUM_MATERIALS_KEYS = ("poisson_ratio_rubber", "density_steel")


rule spectrum_compute:
    """Invert the stand-in K and t_i for a Prony spectrum (GCV penalty, bootstrap band,
    resolution window); write it (viscoimpact.read_prony reads it back)."""
    input:
        br_full=rules.br_full_compute.output.nc,
        materials=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.br_prony", "materials", "io"),
    output:
        nc="results/models/br_prony.nc",
        csv="results/models/br_prony_rows.csv",
    params:
        br_full=config_keys("br_full", SPECTRUM_BR_FULL_KEYS),
        materials=config_keys("materials", SPECTRUM_MATERIALS_KEYS),
    log:
        "logs/spectrum_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/spectrum_compute.py"


rule spectrum_plot:
    """Draw the Prony spectrum with its band and window beside the Eq. (10) spectra (no
    re-fit)."""
    input:
        nc=rules.spectrum_compute.output.nc,
        src=pkg_deps("plots.br_prony", "io"),
    output:
        png=report(
            "results/models/br_prony.png",
            caption="../report/br_prony.rst",
            category="Beyond the paper",
        ),
        pdf=report(
            "results/models/br_prony.pdf",
            caption="../report/br_prony.rst",
            category="Beyond the paper",
        ),
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/spectrum_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/spectrum_plot.py"


ALL.extend([*rules.spectrum_compute.output, *rules.spectrum_plot.output])
