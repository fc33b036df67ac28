"""Snakemake adapter for rule replication: the table of the paper's numbers beside the
pipeline's recomputed values, read from the results files.  Science: viscoimpact.replication."""

import pandas as pd

from viscoimpact.io import atomic_path, read_netcdf, script_log, write_csv
from viscoimpact.materials import load_materials
from viscoimpact.replication.br_full import br_full_rows
from viscoimpact.replication.captions import data_table, write_fragment
from viscoimpact.replication.table import (
    load_paper_numbers,
    replication_table,
    reproduce,
    to_markdown,
    with_extra_rows,
)

smk = snakemake  # noqa: F821 - injected by Snakemake's script directive

with script_log(smk.log[0]) as log:
    paper = load_paper_numbers(smk.input.paper_numbers, load_materials(smk.input.data))
    rep = reproduce(pd.read_csv(smk.input.validity), read_netcdf(smk.input.fig3),
                    read_netcdf(smk.input.spectrum), read_netcdf(smk.input.impact), paper)
    # beyond-the-paper rows: (7)'s adequacy, and the BR (T, q, C) through the full model
    br_full = br_full_rows(read_netcdf(smk.input.br_full),
                           tol=float(smk.params.br_full["tolerance"]))
    extra = pd.concat([pd.read_csv(smk.input.approx7), br_full,
                       pd.read_csv(smk.input.br_prony)], ignore_index=True)
    df = with_extra_rows(replication_table(paper, rep), extra)
    log.info("verdicts: %s", df["verdict"].value_counts().to_dict())
    write_csv(df, smk.output.csv)
    with atomic_path(smk.output.md, suffix=".md") as tmp:
        tmp.write_text(to_markdown(df, paper), encoding="utf-8")
    # the table as the report shows it (its caption includes it), 4 significant digits
    write_fragment([data_table(df)], smk.output.table)
    log.info("wrote %s, %s and %s", smk.output.csv, smk.output.md, smk.output.table)
