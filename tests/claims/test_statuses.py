"""Statuses earned (issue 9): structural claims never counted, calibrations judged against their
tolerance, settings and cross-checks shown, the headline from summary(), fit-quality flags."""
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from scipy.optimize import least_squares

from vtolstudy.claims import verdict as V
from vtolstudy.claims.fits import fit_record


def table(rows):
    """rows: (claim_id, kind, role, value, tolerance)."""
    df = pd.DataFrame([{"claim_id": cid, "paper": "p.txt", "location": "sec. 1", "quantity": cid.lower(),
                        "condition": "test", "value": v, "unit": "1", "kind": k, "role": r, "tolerance": t,
                        "tolerance_reason": "P: test", "figure": "", "figure_panel": "", "figure_x": "",
                        "note": ""} for cid, k, r, v, t in rows])
    return df[list(V.CLAIM_COLUMNS)]


def test_structural_claim_never_enters_the_headline():
    c = table([("S-STRUCT", "structural", "validation", 1.0, 0.0),
               ("S-PASS", "quantitative", "validation", 2.0, 0.1),
               ("S-QUAL", "qualitative", "validation", 1.0, 0.0)])
    # the structural row would pass and the qualitative one fails: only the latter two are counted
    out = V.join(c, {"S-STRUCT": (1.0, ""), "S-PASS": (2.05, ""), "S-QUAL": (0.0, "")})
    s = out.set_index("claim_id")
    assert s.loc["S-STRUCT", "status"] == "shown" and "structural" in s.loc["S-STRUCT", "note"]
    summ = V.summary(out)
    assert summ["headline"] == {"n": 2, "pass": 1, "fail": 1, "not reproducible": 0}
    assert summ["structural_set_aside"] == 1
    assert "1 structural claim" in summ["text"] and summ["text"].startswith("1 of 2 held-out")
    # whatever the structural row's value, the headline does not move
    out2 = V.join(c, {"S-STRUCT": (0.0, ""), "S-PASS": (2.05, ""), "S-QUAL": (0.0, "")})
    assert V.summary(out2)["headline"] == summ["headline"]


def test_settings_and_cross_checks_are_shown_with_their_difference():
    c = table([("S-SET", "quantitative", "setting", 3.0, 0.5), ("S-CX", "quantitative", "cross-check", 2.6, 0.05)])
    out = V.join(c, {"S-SET": (3.4, "imposed"), "S-CX": (3.01, "external wing")}).set_index("claim_id")
    assert out.loc["S-SET", "status"] == "shown" and "+0.4" in out.loc["S-SET", "note"]
    assert out.loc["S-CX", "status"] == "shown" and "+0.41" in out.loc["S-CX", "note"]
    assert V.summary(out.reset_index())["headline"]["n"] == 0


def test_calibration_with_an_unreachable_target_is_reported_missed():
    """Fit y = a x**2 (a >= 0) to a negative target: no a can reach it; the fit's own value is judged."""
    target, tol = -4.0, 0.1
    fit = least_squares(lambda p: [(p[0] * 2.0**2 - target) / tol], x0=[1.0], bounds=([0.0], [np.inf]))
    reproduced = fit.x[0] * 4.0
    c = table([("S-CAL", "quantitative", "calibration", target, tol)])
    out = V.join(c, {"S-CAL": (reproduced, "a fitted")})
    status, detail = out.iloc[0]["status"], out.iloc[0]["status_detail"]
    assert status == "fitted, missed" and status in V.STATUSES
    assert detail.startswith("residual +4") and "tolerance 0.1" in detail
    assert V.status_class("fitted, missed (residual +4, tolerance 0.1)") == "fitted, missed"  # older tables
    summ = V.summary(out, fits=[fit_record("toy", {"a": (fit.x[0], 0.0)}, cost=fit.cost, at_bound=["a"])])
    assert [m["claim_id"] for m in summ["missed_calibrations"]] == ["S-CAL"]
    assert summ["missed_calibrations"][0]["residual"] == pytest.approx(reproduced - target)
    assert any("at a bound" in f for f in summ["flagged_fits"])
    # a reachable target is met
    met = V.join(c, {"S-CAL": (target + 0.05, "")}).iloc[0]["status"]
    assert met == "fitted, met"


def test_fit_record_flags_large_relative_standard_error_and_chi2():
    r = fit_record("id", {"Iy": (0.057, 0.0117), "Cm_q": (-0.241, 0.330)}, cost=2434.8, chi2_reduced=811.6,
                   n_targets=4)
    flagged = {p["name"]: p["flagged"] for p in r["params"]}
    assert flagged == {"Iy": False, "Cm_q": True}          # 20 % vs 137 %
    assert any("137 %" in f for f in r["flags"]) and any("811.6" in f for f in r["flags"])
    assert not any("exactly determined" in f for f in r["flags"])
    r2 = fit_record("two", {"a": (1.0, 0.1), "b": (2.0, 0.1)}, n_targets=2)
    assert any("exactly determined" in f for f in r2["flags"])


def test_counted_validation_row_with_a_calibration_status_is_refused():
    bad = pd.DataFrame([{"claim_id": "X", "role": "validation", "kind": "quantitative", "status": "shown",
                         "quantity": "", "published": 1.0, "reproduced": 1.0, "tolerance": 0.0, "unit": ""}])
    with pytest.raises(ValueError, match="shown"):
        V.summary(bad)


def test_vertigo_fit_quality_reads_the_artifacts():
    from vtolstudy.vertigo.extract import fit_quality
    sc = lambda v, u: xr.Variable((), v, {"units": u})
    ident = xr.Dataset({"Iy": sc(0.057, "kg m2"), "Iy_stderr": sc(0.0117, "kg m2"), "Cm_q": sc(-0.24, "rad-1"),
                        "Cm_q_stderr": sc(0.33, "rad-1"), "cost": sc(2434.8, "1"), "chi2_reduced": sc(811.6, "1"),
                        "residuals": ("residual", np.zeros(8))}, attrs={"at_bound": 0})
    recs = fit_quality({"vertigo/identified": ident})
    assert len(recs) == 1 and recs[0]["chi2_reduced"] == pytest.approx(811.6)
    assert [p["name"] for p in recs[0]["params"] if p["flagged"]] == ["Cm_q"]
    assert math.isnan(fit_quality({"vertigo/propulsion": xr.Dataset({"k_N": sc(0.4, "1")})})[0]["cost"])


def test_findings_lead_with_model_misses_and_give_causes():
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    from report.build import headline_findings
    c = table([("M-SMALL", "quantitative", "validation", 10.0, 0.1), ("M-PAPER", "quantitative", "validation", 1.0, 0.01),
               ("M-XC", "quantitative", "cross-check", 1.0, 0.01), ("M-BIG", "quantitative", "validation", 10.0, 0.1)])
    causes = {"M-SMALL": "thrust law", "M-PAPER": "erratum E1: printed roots impossible", "M-XC": "other wing",
              "M-BIG": "no power limit"}
    out = V.join(c, {"M-SMALL": (11.0, ""), "M-PAPER": (5.0, ""), "M-XC": (9.0, ""), "M-BIG": (20.0, "")}, causes=causes)
    out.loc[out["claim_id"] == "M-PAPER", "disputed_by"] = "E1"   # issue 28: the errata table's data, not the wording
    lines = headline_findings(V.summary(out), out)
    assert lines[0] == V.summary(out)["text"]
    miss = lines[1]
    assert miss.index("M-BIG") < miss.index("M-SMALL") < miss.index("M-PAPER")   # model misses first
    assert "no power limit" in miss and "erratum E1" in miss and "M-XC" not in miss   # cross-checks not listed


def test_the_claims_note_reaches_the_validation_table():
    """Cross-references written in the claims table (e.g. the paper's two values of one quantity) are
    kept in the validation note next to the extractor's, whatever the status."""
    c = table([("N-FAIL", "quantitative", "validation", 13.0, 0.5), ("N-PASS", "quantitative", "validation", 1.0, 0.1),
               ("N-NR", "quantitative", "validation", 2.0, 0.1)])
    c["note"] = ["also 10 deg in N-OTHER", "see N-X", "tunnel data only"]
    out = V.join(c, {"N-FAIL": (11.3, "tunnel alpha"), "N-PASS": (1.0, "ok"), "N-NR": (None, "no data")}).set_index("claim_id")
    assert "tunnel alpha" in out.loc["N-FAIL", "note"] and "claim: also 10 deg in N-OTHER" in out.loc["N-FAIL", "note"]
    assert "claim: see N-X" in out.loc["N-PASS", "note"]
    assert "no data" in out.loc["N-NR", "note"] and "tunnel data only" in out.loc["N-NR", "note"]


def test_fit_at_a_bound_is_flagged_even_when_the_parameter_is_not_named():
    r = fit_record("id", {"Iy": (0.056, 0.0116), "Cm_q": (-4.8e-16, 0.326)}, fit_at_bound=True)
    assert "the fit ended on a bound of its search range" in r["flags"]
    named = fit_record("id", {"Iy": (0.056, 0.0116), "Cm_q": (-4.8e-16, 0.326)}, at_bound=["Cm_q"], fit_at_bound=True)
    assert any("Cm_q at a bound" in f for f in named["flags"]) and "the fit ended on a bound of its search range" not in named["flags"]
