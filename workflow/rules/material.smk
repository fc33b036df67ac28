# Beyond the paper (issue 22): steel balls on a material given by a DMA master curve, read and
# fitted (NNLS Prony series) by viscoimpact.material_files: e(U0), t_i(U0) by the full model,
# (7), the loss-tangent rule and a fitted Kelvin-Voigt solid; the rung the ladder serves; the
# rung's calibration.  Default: the shipped SYNTHETIC master curve of the BR law of Eq. (10).
MATERIAL_KEYS = ("file", "poisson_ratio", "diameters_mm", "speed_min", "speed_max",
                 "n_speeds", "tolerance", "calibration")
MATERIAL_MATERIALS_KEYS = ("density_steel",)
if not config["material"]["speed_min"] < config["material"]["speed_max"]:
    raise WorkflowError(
        f"config material.speed_max ({config['material']['speed_max']!r} m/s) must exceed "
        f"material.speed_min ({config['material']['speed_min']!r} m/s)")


rule material_compute:
    """Read and fit the master curve; solve every ball and speed by every model; the
    calibration set of the loss-tangent rung."""
    input:
        curve=data_path(config, "material", "file"),
        src=pkg_deps("replication.material", "material_files", "io"),
    output:
        nc="results/models/material.nc",
    params:
        material=config_keys("material", MATERIAL_KEYS),
        materials=config_keys("materials", MATERIAL_MATERIALS_KEYS),
    log:
        "logs/material_compute.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/material_compute.py"


rule material_plot:
    """Draw results/models/material.nc (no solve) and write the numbers its caption quotes."""
    input:
        nc=rules.material_compute.output.nc,
        src=pkg_deps("plots.material", "replication.material", "io"),
    output:
        png=report(
            "results/models/material.png",
            caption="../report/material.rst",
            category="Beyond the paper",
        ),
        pdf=report(
            "results/models/material.pdf",
            caption="../report/material.rst",
            category="Beyond the paper",
        ),
        numbers="results/models/material_numbers.rst",
    params:
        stem=lambda wildcards, output: output.png.removesuffix(".png"),
    log:
        "logs/material_plot.log",
    conda:
        pinned_env("viscoimpact")
    script:
        "../scripts/material_plot.py"


ALL.extend([*rules.material_compute.output, *rules.material_plot.output])


rule bench_material:
    """Issue 22's targets (not in rule all): a restitution from a 25-mode Prony series at
    <= 1e-6 in K and t_i, and `viscoimpact impact --material` for 10 speeds in a fresh
    process (viscoimpact.bench.material)."""
    input:
        src=pkg_deps("bench.material", "material_files", "cli"),
    output:
        "results/bench/material.json",
    threads: all_cores()
    log:
        "logs/bench_material.log",
    conda:
        pinned_env("bench")
    script:
        "../scripts/bench_material.py"
