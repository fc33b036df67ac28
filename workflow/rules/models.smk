# Beyond the paper: the Kelvin-Voigt Hertz impact of DEM codes against the paper's two-stage
# model (Eqs. 8-9), K against s and beta, and where they differ.

# the keys of config["models"] that models_compute reads (the laws_* keys are the plot's)
MODELS_COMPUTE_KEYS = ("s_min", "s_max", "n_s", "rtol", "thresholds")


rule models_compute:
    """Solve the paper's model and both Kelvin-Voigt variants on the s grid; locate where they
    first differ by each threshold, at equal s and at equal beta."""
    input:
        src=pkg_deps("replication.kv_compare", "io"),
    output:
        nc="results/models/kv_vs_paper.nc",
        csv="results/models/kv_vs_paper_differences.csv",
    params:
        models=config_keys("models", MODELS_COMPUTE_KEYS),
    log:
        "logs/models_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/models_compute.py"


rule models_plot:
    """Draw K of the three models against s and beta and their ratios (no re-solve)."""
    input:
        nc=rules.models_compute.output.nc,
        src=pkg_deps("plots.models", "io"),
    output:
        png=report(
            "results/models/kv_vs_paper.png",
            caption="../report/models.rst",
            category="Beyond the paper",
        ),
        pdf=report(
            "results/models/kv_vs_paper.pdf",
            caption="../report/models.rst",
            category="Beyond the paper",
        ),
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/models_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/models_plot.py"


ALL.extend([*rules.models_compute.output, *rules.models_plot.output])


# The hereditary grids are scattered: one job per BR ball diameter and one per one-mode G_1
# (a few seconds each), gathered by approx7_compute; each job's params hold only the keys it
# uses, so that changing the one-mode grid does not re-solve the BR balls and vice versa.
# The BR balls are solved with both readings of Eq. (10)'s viscosity at t -> 0 (the Newtonian
# part C T kept or dropped): hereditary.dashpot picks the one of the figure, the other one
# tells whether the verdict on approximation (7) depends on that choice.
BR_KEYS = ("diameters", "n_speeds", "lam_min", "lam_max", "per_decade", "rtol")
NEWTONIAN = {True: "kept", False: "dropped"}
BR_MATERIALS_KEYS = ("poisson_ratio_rubber", "density_steel")
# the gather: the verdicts' tolerance, and which reading of the Newtonian part is the figure's
GATHER_KEYS = ("tolerance", "dashpot")
ONE_MODE_KEYS = ("one_mode_g1", "one_mode_lam_min", "one_mode_lam_max", "one_mode_n_lam",
                 "rtol")


N_DIAMETERS, N_G1 = approx7_sizes(config)


rule approx7_br_part:
    """Full hereditary impact, Eqs. (1)-(6), and approximation (7) for one steel ball (the
    {i}-th diameter) on the paper's butyl rubber at every speed, the Newtonian part C T of
    Eq. (10) {newtonian}."""
    input:
        materials=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.approx7", "materials", "io"),
    output:
        "results/models/approx7/br_{newtonian}_{i}.nc",
    wildcard_constraints:
        newtonian="kept|dropped",
        i=r"\d+",
    params:
        hereditary=config_keys("hereditary", BR_KEYS),
        materials=config_keys("materials", BR_MATERIALS_KEYS),
    log:
        "logs/approx7_br_part/{newtonian}_{i}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/approx7_br_part.py"


rule approx7_one_mode_part:
    """Full hereditary impact against approximation (7) for the one-mode solid with the {j}-th
    G_1/G_inf over the lambda grid."""
    input:
        src=pkg_deps("replication.approx7", "io"),
    output:
        "results/models/approx7/one_mode_{j}.nc",
    wildcard_constraints:
        j=r"\d+",
    params:
        hereditary=config_keys("hereditary", ONE_MODE_KEYS),
    log:
        "logs/approx7_one_mode_part/{j}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/approx7_one_mode_part.py"


rule approx7_compute:
    """Gather the scattered hereditary grids (BR balls with the configured and the other
    reading of the Newtonian part, one-mode solids) and write the rows for the replication
    table."""
    input:
        br=expand(rules.approx7_br_part.output[0], i=range(N_DIAMETERS),
                  newtonian=NEWTONIAN[config["hereditary"]["dashpot"]]),
        br_alt=expand(rules.approx7_br_part.output[0], i=range(N_DIAMETERS),
                      newtonian=NEWTONIAN[not config["hereditary"]["dashpot"]]),
        one=expand(rules.approx7_one_mode_part.output[0], j=range(N_G1)),
        src=pkg_deps("replication.approx7", "io"),
    output:
        br="results/models/approx7_br.nc",
        br_alt="results/models/approx7_br_alt.nc",
        one="results/models/approx7_one_mode.nc",
        rows="results/models/approx7_rows.csv",
    params:
        hereditary=config_keys("hereditary", GATHER_KEYS),
    log:
        "logs/approx7_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/approx7_compute.py"


rule approx7_plot:
    """Draw approximation (7) against the full model (no re-solve), and write the numbers its
    caption quotes."""
    input:
        br=rules.approx7_compute.output.br,
        br_alt=rules.approx7_compute.output.br_alt,
        one=rules.approx7_compute.output.one,
        src=pkg_deps("plots.models", "replication.captions", "io"),
    output:
        png=report(
            "results/models/approx7.png",
            caption="../report/approx7.rst",
            category="Beyond the paper",
        ),
        pdf=report(
            "results/models/approx7.pdf",
            caption="../report/approx7.rst",
            category="Beyond the paper",
        ),
        numbers="results/models/approx7_numbers.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/approx7_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/approx7_plot.py"


ALL.extend([*rules.approx7_compute.output, *rules.approx7_plot.output])


# Where (7) is adequate at 1 % and 10 %: its error against the full model and the bound of the
# ladder (viscoimpact.restitution), for BR over ball and speed and over the spectrum's breadth.

rule adequacy7_compute:
    """The error of (7) and the ladder's bound over the BR balls/speeds and spectrum breadths."""
    input:
        materials=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.adequacy7", "materials", "io"),
    output:
        "results/models/approx7_adequacy.nc",
    params:
        materials=config_keys("materials", BR_MATERIALS_KEYS),
    log:
        "logs/adequacy7_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/adequacy7_compute.py"


rule adequacy7_plot:
    """Chart of where (7) is adequate at 1 % and 10 %."""
    input:
        nc=rules.adequacy7_compute.output[0],
        src=pkg_deps("plots.models", "io"),
    output:
        png=report("results/models/approx7_adequacy.png", caption="../report/adequacy7.rst",
                   category="Beyond the paper"),
        pdf=report("results/models/approx7_adequacy.pdf", caption="../report/adequacy7.rst",
                   category="Beyond the paper"),
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/adequacy7_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/adequacy7_plot.py"


ALL.extend([*rules.adequacy7_compute.output, *rules.adequacy7_plot.output])


# Which contact law should a DEM or multibody user pick?  The laws of the codes calibrated as
# their users calibrate them, against the paper's model for the paper's materials and balls.
LAWS_KEYS = ("laws_materials", "laws_n_speeds", "laws_tolerances")
LAWS_MATERIALS_KEYS = ("poisson_ratio_glassy", "poisson_ratio_rubber", "density_steel")


rule contact_laws_compute:
    """e(U0), t_c(U0) of each DEM/multibody contact law and of the paper's model for the
    paper's materials with their balls and speeds; where each law is within each tolerance."""
    input:
        materials=data_path(config, "materials", "data_file"),
        src=pkg_deps("replication.contact_laws", "materials", "io"),
    output:
        nc="results/models/contact_laws.nc",
        csv="results/models/contact_laws_adequacy.csv",
    params:
        models=config_keys("models", LAWS_KEYS),
        materials=config_keys("materials", LAWS_MATERIALS_KEYS),
    log:
        "logs/contact_laws_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/contact_laws_compute.py"


rule contact_laws_plot:
    """Draw the laws beside the model with their errors (no re-solve), and write the numbers
    its caption quotes."""
    input:
        nc=rules.contact_laws_compute.output.nc,
        csv=rules.contact_laws_compute.output.csv,
        src=pkg_deps("plots.contact_laws", "replication.captions", "io"),
    output:
        png=report(
            "results/models/contact_laws.png",
            caption="../report/contact_laws.rst",
            category="Beyond the paper",
        ),
        pdf=report(
            "results/models/contact_laws.pdf",
            caption="../report/contact_laws.rst",
            category="Beyond the paper",
        ),
        numbers="results/models/contact_laws_numbers.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/contact_laws_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/contact_laws_plot.py"


ALL.extend([*rules.contact_laws_compute.output, *rules.contact_laws_plot.output])
