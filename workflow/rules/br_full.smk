# Beyond the paper: the BR spectrum through the full hereditary model.  The Southern-Thomas
# measurements are not available; the paper's own Fig. 4 curves stand in for them (stand-in
# data).  The (T, q, C) of Eq. (10) for which the full model, Eqs. (1)-(6), reproduces them,
# with the Newtonian part C T kept and dropped, against the paper's (approximation 7).
BR_FULL_KEYS = ("n_speeds", "n_t", "t_min", "t_max", "rtol")
BR_FULL_MATERIALS_KEYS = ("poisson_ratio_rubber", "density_steel")


rule br_full_compute:
    """Fit (T, q, C) through the full model to the stand-in K and t_i (both readings of C T);
    write the spectra and the fitted parameters with standard errors."""
    input:
        materials=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.br_full", "materials", "io"),
    output:
        nc="results/models/br_full.nc",
        csv="results/models/br_full_params.csv",
    params:
        br_full=config_keys("br_full", BR_FULL_KEYS),
        materials=config_keys("materials", BR_FULL_MATERIALS_KEYS),
    log:
        "logs/br_full_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/br_full_compute.py"


rule br_full_plot:
    """Draw the paper's and the full-model spectra and the fits to the stand-in data (no
    re-fit), and write the numbers its caption quotes."""
    input:
        nc=rules.br_full_compute.output.nc,
        src=pkg_deps("plots.br_full", "replication.captions", "io"),
    output:
        png=report(
            "results/models/br_full.png",
            caption="../report/br_full.rst",
            category="Beyond the paper",
        ),
        pdf=report(
            "results/models/br_full.pdf",
            caption="../report/br_full.rst",
            category="Beyond the paper",
        ),
        numbers="results/models/br_full_numbers.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/br_full_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/br_full_plot.py"


ALL.extend([*rules.br_full_compute.output, *rules.br_full_plot.output])
