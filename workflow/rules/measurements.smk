# Bring your own impact data: invert each configured CSV of ball-drop measurements for
# beta(t_i), G_i, eta_i and H (Eq. 10), beside the paper's BR result (docs/own-data.md;
# science in viscoimpact.measurements).
MEASUREMENTS = checked_measurements(config)
MEASUREMENT_NAME = "[A-Za-z][A-Za-z0-9_]*"


include: "measurements_inputs.smk"  # the input functions (snakemake --lint: no functions here)


rule measurements_compute:
    """Read the CSV, invert K for beta through the universal curve, fit beta = (T/t_i)^q,
    G_i from Eq. (14), C and H from Eq. (10)."""
    input:
        csv=lambda wildcards: measurement_file(measurement(wildcards)),
        materials=data_path(config, "materials", "data_file"),
        src=pkg_deps("runs", "measurements.read", "measurements.invert", "measurements.dataset",
                     "materials", "io"),
    output:
        nc="results/measurements/{name}/spectrum.nc",
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        entry=measurement,
        nu_rubber=config["materials"]["poisson_ratio_rubber"],
    log:
        "logs/measurements_compute/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_compute.py"


rule measurements_bootstrap:
    """Pairs bootstrap of T, q, C (refits only: the K -> beta inversion is not repeated)."""
    input:
        nc=rules.measurements_compute.output.nc,
        src=pkg_deps("runs", "measurements.bootstrap", "io"),
    output:
        nc="results/measurements/{name}/bootstrap.nc",
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        entry=measurement,
    log:
        "logs/measurements_bootstrap/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_bootstrap.py"


rule measurements_plot:
    """Draw the user's impacts, the fitted law and the paper's BR law (restyling reruns only
    this rule), and write the numbers its caption quotes."""
    input:
        unpack(_plot_inputs),
        src=pkg_deps("runs", "plots.measurements", "replication.captions", "io"),
    output:
        png=report(
            "results/measurements/{name}/spectrum.png",
            caption="../report/measurements.rst",
            category="Bring your own impact data",
            subcategory="{name}",
        ),
        pdf=report(
            "results/measurements/{name}/spectrum.pdf",
            caption="../report/measurements.rst",
            category="Bring your own impact data",
            subcategory="{name}",
        ),
        numbers="results/measurements/{name}/spectrum_numbers.rst",
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/measurements_plot/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_plot.py"


rule measurements_restitution:
    """Fit what the impacts identify when contact times are missing (or a modulus is given,
    or the constant-moduli law is chosen): least squares in ln K and ln t_i."""
    input:
        csv=lambda wildcards: measurement_file(measurement(wildcards)),
        src=pkg_deps("runs", "measurements.read", "measurements.identify", "io"),
    output:
        nc="results/measurements/{name}/restitution_fit.nc",
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        entry=measurement,
    log:
        "logs/measurements_restitution/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_restitution.py"


rule measurements_restitution_plot:
    """Draw the restitution-only fit and write the numbers its caption quotes."""
    input:
        nc=rules.measurements_restitution.output.nc,
        src=pkg_deps("runs", "plots.restitution_fit", "replication.captions", "io"),
    output:
        png=report(
            "results/measurements/{name}/restitution_fit.png",
            caption="../report/restitution_fit.rst",
            category="Bring your own impact data",
            subcategory="{name}",
        ),
        pdf=report(
            "results/measurements/{name}/restitution_fit.pdf",
            caption="../report/restitution_fit.rst",
            category="Bring your own impact data",
            subcategory="{name}",
        ),
        numbers="results/measurements/{name}/restitution_fit_numbers.rst",
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/measurements_restitution_plot/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_restitution_plot.py"


rule measurements_prony:
    """law prony: the spectrum without a family, a regularised Prony inversion through the
    full hereditary model (viscoimpact.measurements.prony_fit; GCV, band, sensed window)."""
    input:
        csv=lambda wildcards: measurement_file(measurement(wildcards)),
        src=pkg_deps("runs", "measurements.read", "measurements.prony_fit", "io"),
    output:
        nc="results/measurements/{name}/spectrum_prony.nc",
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        entry=measurement,
    log:
        "logs/measurements_prony/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_restitution.py"


rule measurements_prony_plot:
    """Draw the Prony spectrum with its band and the window the impacts sense."""
    input:
        nc=rules.measurements_prony.output.nc,
        src=pkg_deps("runs", "plots.br_prony", "io"),
    output:
        png=report(
            "results/measurements/{name}/spectrum_prony.png",
            caption="../report/measurements_prony.rst",
            category="Bring your own impact data",
            subcategory="{name}",
        ),
        pdf=report(
            "results/measurements/{name}/spectrum_prony.pdf",
            caption="../report/measurements_prony.rst",
            category="Bring your own impact data",
            subcategory="{name}",
        ),
    wildcard_constraints:
        name=MEASUREMENT_NAME,
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/measurements_prony_plot/{name}.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/measurements_prony_plot.py"


for _name, _entry in MEASUREMENTS.items():
    _dir = f"results/measurements/{_name}"
    if _entry["inversion"] == "prony":
        ALL.extend(f"{_dir}/spectrum_prony.{x}" for x in ("nc", "png", "pdf"))
        continue
    if _entry["inversion"] == "restitution":
        ALL.extend(f"{_dir}/restitution_fit.{x}" for x in ("nc", "png", "pdf"))
        ALL.append(f"{_dir}/restitution_fit_numbers.rst")
        continue
    ALL.extend([f"{_dir}/spectrum.nc", f"{_dir}/spectrum.png", f"{_dir}/spectrum.pdf",
                f"{_dir}/spectrum_numbers.rst"])
    if _entry["bootstrap_resamples"] > 0:
        ALL.append(f"{_dir}/bootstrap.nc")
