"""The ablation table: every variant's verdicts side by side -> results/vertigo/variants/ablation.nc.
Written by the validate job (issue 27: the last item of its batch, after the validation tables it reads).

Inputs (named): default (results/validation.csv; its Vertigo rows are the default variant),
variants (results/vertigo/variants/<name>/validation.csv, in the order of params.variants[1:]).
Params: variants (names, default first), overrides ({name: override mapping}).
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402

import pandas as pd  # noqa: E402

from vtolstudy.claims.ablation import ablation_table, headline_counts  # noqa: E402


def read(path):
    return pd.read_csv(path, dtype={"claim_id": str}, keep_default_na=False, na_values=[""])


def one(snakemake, log):
    """The ablation item of the validate job (``snakemake``: its stand-in, workflow/scripts/_batch.py)."""
    names = list(snakemake.params.variants)
    default = read(snakemake.input.default)
    tables = {"default": default[default["vehicle"] == "vertigo"]}
    others = [n for n in names if n != "default"]
    if len(others) != len(snakemake.input.variants):
        _common.fail(f"variants_ablation: {len(others)} variants {others} but {len(snakemake.input.variants)} tables")
    for n, p in zip(others, snakemake.input.variants):
        tables[n] = read(p)
    try:
        ds = ablation_table(tables, names, dict(snakemake.params.overrides))
    except ValueError as e:
        _common.fail(str(e))
    for v, c in headline_counts(ds).items():
        log.info("variant %s: %d/%d validation claims pass (%d fail, %d not reproducible)", v, c["pass"], c["n"],
                 c["fail"], c["not reproducible"])
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo model variants: ablation table",
                                                                 "vertigo", dict(snakemake.params.overrides)))

