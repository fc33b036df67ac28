# Beyond the paper: the Kelvin-Voigt Hertz impact of DEM codes against the paper's two-stage
# model (Eqs. 8-9), K against s and beta, and where they differ.


rule models_compute:
    """Solve the paper's model and both Kelvin-Voigt variants on the s grid; locate where they
    first differ by each threshold, at equal s and at equal beta."""
    input:
        src=pkg_deps("model", "kelvin_voigt", "model_comparison", "universal", "curve", "io"),
    output:
        nc="results/models/kv_vs_paper.nc",
        csv="results/models/kv_vs_paper_differences.csv",
    params:
        models=config["models"],
    log:
        "logs/models_compute.log",
    script:
        "../scripts/models_compute.py"


rule models_plot:
    """Draw K of the three models against s and beta and their ratios (no re-solve)."""
    input:
        nc=rules.models_compute.output.nc,
        src=pkg_deps("model_plots", "plotting", "io"),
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
    script:
        "../scripts/models_plot.py"


ALL.extend([*rules.models_compute.output, *rules.models_plot.output])


rule approx7_compute:
    """The full hereditary impact, Eqs. (1)-(6), against approximation (7): steel balls on the
    paper's butyl rubber (Prony series of its spectrum) and a one-mode solid; rows for the
    replication table."""
    input:
        materials=str(Path(workflow.basedir).resolve() / "data" / "materials.yaml"),
        src=pkg_deps("hereditary", "approx7", "spectrum", "scales", "model", "materials", "io"),
    output:
        br="results/models/approx7_br.nc",
        one="results/models/approx7_one_mode.nc",
        rows="results/models/approx7_rows.csv",
    params:
        hereditary=config["hereditary"],
        materials=config["materials"],
    log:
        "logs/approx7_compute.log",
    script:
        "../scripts/approx7_compute.py"


rule approx7_plot:
    """Draw approximation (7) against the full model (no re-solve), and write the numbers its
    caption quotes."""
    input:
        br=rules.approx7_compute.output.br,
        one=rules.approx7_compute.output.one,
        src=pkg_deps("model_plots", "plotting", "report", "io"),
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
    script:
        "../scripts/approx7_plot.py"


ALL.extend([*rules.approx7_compute.output, *rules.approx7_plot.output])
