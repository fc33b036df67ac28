# Input functions of the rules of measurements.smk (kept apart: a rule file holds rules only,
# as snakemake --lint asks).  MEASUREMENTS is set in measurements.smk.


def measurement(wildcards):
    """The config entry of the measurement named by the {name} wildcard."""
    try:
        return MEASUREMENTS[wildcards.name]
    except KeyError:
        raise WorkflowError(
            f"no measurement named {wildcards.name!r} in config 'measurements' "
            f"(configured: {sorted(MEASUREMENTS) or 'none'})"
        ) from None


def _plot_inputs(wildcards):
    d = {"nc": f"results/measurements/{wildcards.name}/spectrum.nc"}
    if measurement(wildcards)["bootstrap_resamples"] > 0:
        d["boot"] = f"results/measurements/{wildcards.name}/bootstrap.nc"
    return d
