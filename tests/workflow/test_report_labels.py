"""Issue 28: one label per claim, told the same way everywhere. A report is built on the synthetic
artifacts of tests/workflow/test_report.py with a Vertigo validation table that holds a counted claim of
every cause (pass, input uncertainty, model form, no band, controller, disputed by an erratum through
the errata table's 'disputes' column, no data) and the uncertainty stage's bands; the counts are read
back from every place the HTML prints them (headline, verdict table, uncertainty section, claims
table) and from the ablation, and must agree with each other and with the hand count."""
import re

import numpy as np
import pandas as pd
import xarray as xr

from report import build as build_mod
from report import uq as uq_mod
from tests.workflow.test_report import CONFIG, EXPECTED, OPTIONAL, PROV, synthetic_artifacts
from tests.workflow.test_report_uq import _prop
from vtolstudy.claims import verdict as V

P = "001_bd6a073d72f04a84.txt"
#: claim id, kind, published, reproduced, (q025, q975) or None, cause text
ROWS = [
    ("V001-T-PASS", "quantitative", 10.0, 10.05, (9.0, 11.0), ""),
    ("V001-T-INPUT", "quantitative", 10.0, 12.0, (9.5, 13.0), "the inputs"),
    ("V001-T-MODEL", "quantitative", 10.0, 20.0, (18.0, 22.0), "the lift law"),
    ("V001-T-MODEL2", "quantitative", 5.0, 9.0, (8.0, 10.0), "the lift law"),
    ("V001-T-NOBAND", "quantitative", 10.0, 15.0, None, "the tunnel condition is not propagated"),
    ("V001-T-CTRL", "qualitative", 1.0, 0.0, None, "the paper's hover controller is not published"),
    ("V001-T-ERR", "quantitative", 1.2, 0.7, (0.5, 0.9), "the printed roots are impossible"),
    ("V001-T-NR", "quantitative", 3.0, None, None, ""),
    ("V001-T-ONCE", "structural", 19.0, 14.0, None, ""),
]
ERRATA = pd.DataFrame([("E001-T-ROOTS", P, "sec. 7.0", "roots", "no such spectrum", "algebra", "V001-T-ERR")],
                      columns=list(V.ERRATA_COLUMNS))
#: the hand count: 8 counted (ONCE is structural), NR without data, ERR disputed; 6 decidable, 1 pass
HAND = {"n": 8, "decidable": 6, "pass": 1, "fail": 5, "no data": ["V001-T-NR"], "erratum": ["V001-T-ERR"],
        "input": ["V001-T-INPUT"], "model form": ["V001-T-MODEL", "V001-T-MODEL2"], "no band": ["V001-T-NOBAND"],
        "controller": ["V001-T-CTRL"]}


def validation():
    c = pd.DataFrame([{
        "claim_id": cid, "paper": P, "location": "sec. 5.0", "quantity": cid.lower(), "condition": "", "value": pub,
        "unit": "degree", "kind": kind, "role": "validation", "tolerance": 0.1, "tolerance_reason": "P: test",
        "figure": "", "figure_panel": "", "figure_x": "",
        "note": ("Structural: the location is counted once, by V001-T-MODEL (issue 18)" if kind == "structural" else "")}
        for cid, kind, pub, rep, band, cause in ROWS])[list(V.CLAIM_COLUMNS)]
    ext = {cid: ((rep, "") if rep is not None else (None, "no data: the paper's figure is not in the text"))
           for cid, kind, pub, rep, band, cause in ROWS}
    causes = {cid: cause for cid, *_, cause in ROWS if cause}
    t = V.join(c, ext, errata=ERRATA, vehicle_of={cid: "vertigo" for cid, *_ in ROWS}, causes=causes)
    t["variant"] = "default"
    banded = [(cid, band) for cid, *_, band, _ in ROWS if band]
    q = np.array([[b[0], 0.5 * (b[0] + b[1]), b[1]] for _, b in banded])
    return V.add_uncertainty_bands(t, [cid for cid, _ in banded], q)


def _int(pattern, text):
    m = re.search(pattern, text)
    assert m, pattern
    return int(m.group(1))


def test_counts_agree_everywhere_they_are_printed(tmp_path):
    val = validation()
    arts = {**synthetic_artifacts(), uq_mod.PROP: _prop()}
    out = tmp_path / "report.html"
    ctx = build_mod.build_report(arts, val, CONFIG, PROV, out, None, optional=OPTIONAL + [uq_mod.PROP],
                                 expected=EXPECTED, errata={"vertigo": ERRATA})
    html = out.read_text()
    # 1. the library: decidable() and label() give the hand count
    d = V.decidable(val)
    assert (d["n"], d["pass"], d["fail"]) == (HAND["decidable"], HAND["pass"], HAND["fail"])
    for k in ("input", "model form", "no band", "controller", "erratum", "no data"):
        assert d["causes"][k] == HAND[k], k
    # 2. the headline (page 1), as printed
    head = re.search(r'id="vertigo-headline">([^<]+)<', html).group(1)
    assert _int(r"(\d+) of \d+ held-out", head) == HAND["pass"] and _int(r"\d+ of (\d+) held-out", head) == HAND["n"]
    assert _int(r"Of the (\d+) decidable", head) == HAND["decidable"]
    assert _int(r"proven wrong by an erratum\), (\d+) pass", head) == HAND["pass"]
    assert _int(r"(\d+) without data", head) == len(HAND["no data"])
    assert _int(r"(\d+) disputed by an erratum", head) == len(HAND["erratum"])
    assert _int(r"The (\d+) decidable fails", head) == HAND["fail"]
    for k, label in (("model form", "model form"), ("input", "within the input uncertainty"),
                     ("no band", "a miss that cannot be banded"), ("controller", "unknown controller or setting")):
        assert _int(rf"(\d+) {re.escape(label)}", head) == len(HAND[k]), k
    # 3. the verdict table: one row per cause with its count, each claim under exactly one cause
    rows = re.findall(r'<tr class="cause" data-cause="([^"]+)">.*?<td class="num">(\d+)</td>(.*?)</tr>', html, re.S)
    table = {k: (int(n), sorted(set(re.findall(r"<code>(V001-T-[A-Z0-9-]+)</code>", body)))) for k, n, body in rows}
    for k in ("input", "model form", "no band", "controller", "erratum", "no data"):
        assert table[k] == (len(HAND[k]), HAND[k]), k
    vt = re.search(r'id="vertigo-verdict-table" data-misses="(\d+)"', html)
    assert int(vt.group(1)) == HAND["n"] - HAND["pass"]
    # 4. the uncertainty section: the same claims under the same causes
    u = ctx["uq"]
    assert u["explained"] == HAND["input"] and u["model_form"] == HAND["model form"]
    assert u["disputed"] == HAND["erratum"] and u["unbanded"] == HAND["no band"] + []
    sec = html[html.index('<section id="uncertainty">'):]
    sec = sec[:sec.index("</section>")]
    for k in ("input", "model form", "erratum"):
        for cid in HAND[k]:
            assert cid in sec, (k, cid)
    # 5. the claims table: the label each counted row prints
    labels = dict(re.findall(r'data-claim-id="(V001-T-[A-Z0-9-]+)"[^>]*>.*?<td class="status">([^<]+)</td>', html,
                             re.S))
    for k in ("input", "model form", "no band", "controller", "erratum", "no data"):
        want = V.CAUSE_LABELS[k]
        assert sorted(c for c, t in labels.items() if want in t) == HAND[k], k
    assert labels["V001-T-PASS"] == "pass"
    assert labels["V001-T-ONCE"] == "location counted once, by its -V row (V001-T-MODEL)"
    # 6. the ablation reads the same label
    from vtolstudy.claims.ablation import ablation_table
    t = val.copy()
    t["stage"] = "trim (equilibrium)"
    ab = ablation_table({"default": t, "other": t.assign(variant="other")}, ["default", "other"])
    for j in (0, 1):
        dec = ab["decidable"].values[:, j].astype(bool)
        assert int(dec.sum()) == HAND["decidable"]
        assert int((dec & (ab["status"].values[:, j] == "pass")).sum()) == HAND["pass"]
    assert str(ab["label"].sel(claim="V001-T-ERR", variant="other").values).endswith("(E001-T-ROOTS)")


def test_note_wording_alone_disputes_nothing():
    """The erratum rule keys on the errata table's data: the same errata without the 'disputes' cell leave
    V001-T-ERR decidable, whatever its note says."""
    val = validation()
    assert "disputes this claim" in val.set_index("claim_id").loc["V001-T-ERR", "note"]
    val["disputed_by"] = ""
    d = V.decidable(val)
    assert d["erratum"] == [] and d["n"] == HAND["decidable"] + 1
