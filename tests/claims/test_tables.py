"""The published claims tables (data/published): kinds, roles, figures, no duplicate quantity."""
import re
from pathlib import Path

import pandas as pd
import pytest

from vtolstudy.claims import verdict as V

PUB = Path(__file__).resolve().parents[2] / "data" / "published"


@pytest.fixture(scope="module", params=["vertigo", "ducted"])
def claims(request):
    return V.check_claims(pd.read_csv(PUB / f"claims_{request.param}.csv", keep_default_na=False, na_values=[""]))


def test_columns_kinds_roles_and_figures(claims):
    assert list(claims.columns) == list(V.CLAIM_COLUMNS)
    assert set(claims["kind"]) <= set(V.KINDS) and set(claims["role"]) <= set(V.ROLES)
    figs = set(claims["figure"].fillna("")) - {""}
    assert figs <= set(V.FIGURES)
    # every condition starts with the configuration it belongs to
    assert claims["condition"].str.match(r"^(wind tunnel|trimmed level flight|open loop|closed loop|the paper's own|"
                                         r"hover|BEMT|transition trim|tethered)").all()


def test_no_duplicate_quantity(claims):
    """No quantity is claimed twice at the same condition with the same value (distinct roots of one
    spectrum share a wording but not a value)."""
    key = (claims["quantity"].str.lower().str.strip() + " | " + claims["condition"].str.lower().str.strip()
           + " | " + claims["value"].map(repr))
    assert not key.duplicated().any(), sorted(set(claims.loc[key.duplicated(), "claim_id"]))


def test_merged_duplicates_keep_both_locations():
    d = pd.read_csv(PUB / "claims_ducted.csv").set_index("claim_id")
    assert "D000-CONC-HOV-NEUTRAL" not in d.index and "D000-CONC-ACC5" not in d.index
    assert "Conclusions" in d.loc["D000-HOV-ROUTH", "location"] and "Hover Stability" in d.loc["D000-HOV-ROUTH", "location"]
    assert "Conclusions" in d.loc["D000-BEMT-ACC5", "location"] and "Introduction" in d.loc["D000-BEMT-ACC5", "location"]


def test_structural_claims_are_listed_with_their_reason():
    readme = (PUB / "README.md").read_text()
    for name in ("vertigo", "ducted"):
        c = pd.read_csv(PUB / f"claims_{name}.csv", keep_default_na=False)
        for _, r in c[c["kind"] == "structural"].iterrows():
            assert re.search(rf"`{re.escape(r['claim_id'])}` \(", readme), r["claim_id"]
            assert "Structural:" in r["note"], r["claim_id"]


def test_section3_claims_are_at_the_tunnel_condition():
    v = pd.read_csv(PUB / "claims_vertigo.csv").set_index("claim_id")
    for cid in ("V001-REG-ALPHA13", "V001-REG-ALPHA9", "V001-REG-ALPHA4", "V001-P-MIN", "V001-P-13",
                "V001-PROP-HALF40", "V001-DM-POSITIVE"):
        assert v.loc[cid, "condition"].startswith("wind tunnel, powered"), cid
        assert v.loc[cid, "figure"] == "vertigo-tunnel", cid
    assert v.loc["V001-REG-ALPHA4", "kind"] == "qualitative" and v.loc["V001-REG-ALPHA4", "tolerance"] == 0
    for cid in ("V001-REG-ALPHA13", "V001-SIM-THETA0"):   # the paper's two 13 m/s pitch values, cross-referenced
        assert "13 deg" in v.loc[cid, "note"] and "10 deg" in v.loc[cid, "note"], cid
