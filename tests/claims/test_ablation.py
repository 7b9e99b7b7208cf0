import numpy as np
import pandas as pd
import pytest

from vtolstudy.claims.ablation import ablation_claims, ablation_table, headline_counts
from vtolstudy.claims.verdict import summary


def _table(values, statuses, variant="default"):
    return pd.DataFrame({
        "claim_id": ["A", "B", "C", "D"], "paper": "001", "location": "x", "quantity": ["qa", "qb", "qc", "qd"],
        "condition": "", "unit": ["degree", "W", "1", "1"], "published": [14.0, 95.0, 1.0, 1.22],
        "reproduced": values, "abs_error": np.nan, "rel_error": np.nan, "tolerance": [2.0, 10.0, 0.0, 0.01],
        "status": statuses, "role": ["calibration", "validation", "validation", "audit"],
        "note": "", "vehicle": "vertigo", "stage": ["trim", "trim (equilibrium)", "simulate (transition)", "not computed by a stage"],
        "variant": variant})


def test_ablation_rows_columns_and_cells():
    d = _table([14.0, 120.0, 1.0, 1.22], ["fitted, met", "fail", "pass", "pass"])
    v = _table([14.0, 100.0, 0.0, 1.22], ["fitted, met", "pass", "fail", "pass"], "x")
    ds = ablation_table({"default": d, "x": v}, ["default", "x"], {"x": {"aero": {"lift_law": "polhamus"}}})
    # the audit claim (D) is not a model claim: rows A, B, C; the default column first
    assert list(ds["claim"].values) == ["A", "B", "C"] and list(ds["variant"].values) == ["default", "x"]
    assert ds["reproduced"].sel(claim="B", variant="x") == 100.0
    assert str(ds["status"].sel(claim="C", variant="x").values) == "fail"
    assert headline_counts(ds) == {"default": {"pass": 1, "fail": 1, "not reproducible": 0, "n": 2},
                                   "x": {"pass": 1, "fail": 1, "not reproducible": 0, "n": 2}}
    assert '"polhamus"' in ds.attrs["overrides"]


def test_claim_missing_in_a_variant_is_not_reproducible():
    d = _table([14.0, 120.0, 1.0, 1.22], ["fitted, met", "fail", "pass", "pass"])
    v = _table([14.0, 100.0, 0.0, 1.22], ["fitted, met", "pass", "fail", "pass"], "x").iloc[:2]
    ds = ablation_table({"default": d, "x": v}, ["default", "x"])
    assert str(ds["status"].sel(claim="C", variant="x").values) == "not reproducible"
    assert np.isnan(float(ds["reproduced"].sel(claim="C", variant="x")))
    with pytest.raises(ValueError, match=r"no validation table for variant\(s\) \['y'\]"):
        ablation_table({"default": d}, ["default", "y"])


def test_kind_column_keeps_quantitative_and_qualitative_only():
    d = _table([14.0, 120.0, 1.0, 1.22], ["fitted, met", "fail", "pass", "pass"])
    d["kind"] = ["quantitative", "structural", "qualitative", "quantitative"]
    assert ablation_claims(d) == ["A", "C"]


def test_headline_counts_default_variant_only():
    d = _table([14.0, 120.0, 1.0, 1.22], ["fitted, met", "fail", "pass", "pass"])
    v = _table([14.0, 100.0, 1.0, 1.22], ["fitted, met", "pass", "pass", "pass"], "x")
    for t in (d, v):
        t["kind"] = "quantitative"
    both = pd.concat([d, v], ignore_index=True)
    assert summary(both) == summary(d)
    assert summary(both)["headline"]["n"] == 2


def test_gains_losses_and_identification_cost():
    """Issue 18 item 7: a variant's paragraph lists the claims it gains AND those it loses, and the
    identification cost it implies."""
    import xarray as xr

    from vtolstudy.claims.ablation import gains_losses, identification_cost, identification_sentence

    d = _table([14.0, 120.0, 1.0, 1.22], ["fitted, met", "fail", "pass", "pass"])
    v = _table([14.0, 100.0, 0.0, 1.22], ["fitted, met", "pass", "fail", "pass"], "x")
    ds = ablation_table({"default": d, "x": v}, ["default", "x"])
    assert gains_losses(ds, "x") == {"gained": ["B"], "lost": ["C"]}  # A is calibration: never gained or lost
    assert gains_losses(ds, "default") == {"gained": [], "lost": []}
    idf = xr.Dataset({"cost": 2529.0, "chi2": 5058.0, "dof": 2, "chi2_reduced": 2529.0, "Iy": 0.056, "Cm_q": 0.0})
    idf.attrs["at_bound"] = 1
    base = identification_cost(xr.Dataset({"cost": 2453.0, "chi2": 4906.0, "dof": 2, "chi2_reduced": 2453.0,
                                           "Iy": 0.056, "Cm_q": -0.24}))
    c = identification_cost(idf)
    assert c["cost"] == 2529.0 and c["at_bound"] and identification_cost(None) is None
    s = identification_sentence(c, base)
    assert "cost 2529" in s and "default 2453" in s and "on 2 dof" in s and "bound (Cm_q = 0)" in s
