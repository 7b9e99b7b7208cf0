"""The report's model-variants section (report/variants.py) from small synthetic artifacts."""
import json

import numpy as np
import pandas as pd
import xarray as xr

from report import variants as RV
from vtolstudy.claims.ablation import ablation_table


def _val(values, statuses):
    return pd.DataFrame({
        "claim_id": ["V001-DM-MAX", "V001-P-13", "V001-SIM-AW-MAX-LT20"], "paper": "001", "location": "x",
        "quantity": ["dm max", "P at 13", "aw < 20"], "condition": "", "unit": ["degree", "W", "1"],
        "published": [14.0, 130.0, 1.0], "reproduced": values, "abs_error": np.nan, "rel_error": np.nan,
        "tolerance": [2.0, 0.5, 0.0], "status": statuses, "role": ["calibration", "validation", "validation"],
        "note": "", "vehicle": "vertigo", "stage": ["trim (equilibrium)", "trim (equilibrium)", "simulate (transition)"],
        "kind": ["quantitative", "quantitative", "qualitative"]})


def _trim(shift):
    V = np.linspace(0.1, 13, 5)
    ds = xr.Dataset({k: ("V", np.linspace(1, 2, 5) + shift) for k in ("alpha", "alpha_w", "delta_m", "V_R", "power")},
                    coords={"V": V})
    ds["converged"] = ("V", np.ones(5, bool))
    return ds


def _sim(peak):
    t = np.arange(0, 2.0, 0.5)
    ds = xr.Dataset({k: ("time", np.zeros(4)) for k in ("theta", "q", "alpha_w", "delta_m")}, coords={"time": t})
    ds.attrs.update({"switch_peak_q_deg_s": peak, "switch_elevon_saturation_s": 0.0, "elevon_saturation_s": 0.0,
                     "alpha_w_max_deg": 17.0, "handover": "blend"})
    return ds


def test_variants_context_rows_columns_and_moves():
    d = _val([14.0, 88.0, 1.0], ["fitted", "fail", "pass"])
    v = _val([14.0, 130.2, 0.0], ["fitted", "pass", "fail"])
    ab = ablation_table({"default": d, "abrupt": v}, ["default", "abrupt"], {"abrupt": {"simulate": {"handover": {"mode": "abrupt"}}}})
    arts = {"vertigo/variants/ablation": ab, "vertigo/variants/default/trim": _trim(0), "vertigo/variants/abrupt/trim": _trim(1),
            "vertigo/variants/default/sim_transition": _sim(17.0), "vertigo/variants/abrupt/sim_transition": _sim(160.0)}
    ctx = RV.context(arts, d, {"abrupt": "one-step hand-over"})
    assert ctx["names"] == ["default", "abrupt"]
    assert [r["claim_id"] for r in ctx["rows"]] == ["V001-DM-MAX", "V001-P-13", "V001-SIM-AW-MAX-LT20"]
    # the ablation marks the cells that differ from the default's (value as shown or verdict)
    for r in ctx["rows"]:
        d = r["cells"][0]
        assert [c["differs"] for c in r["cells"][1:]] == [(c["value"], c["status"]) != (d["value"], d["status"])
                                                         for c in r["cells"][1:]]
    assert [c["status"] for c in ctx["rows"][1]["cells"]] == ["fail", "pass"]
    assert ctx["counts"] == [{"variant": "default", "pass": 1, "n": 2}, {"variant": "abrupt", "pass": 1, "n": 2}]
    p = ctx["paragraphs"][0]
    assert p["note"] == "one-step hand-over" and json.loads(p["overrides"])["simulate"]["handover"]["mode"] == "abrupt"
    assert "V001-P-13 (fail → pass)" in p["changed"] and "V001-SIM-AW-MAX-LT20 (pass → fail)" in p["changed"]
    assert p["big"][0].startswith("V001-P-13 closer by")
    assert [t["peak_q"] for t in ctx["transition"]] == ["17", "160"]
    assert ctx["overlay_src"].startswith("data:image/png;base64,") and ctx["transition_src"]


def test_no_ablation_no_section():
    assert RV.context({}, None) is None
