"""The decidable part of the headline (issue 18 item 8): counted rows the pipeline computes and no
erratum disputes; both counts recomputed by hand from a small validation table. Issue 28: which claims an
erratum disputes is the errata table's ``disputes`` column (validation's ``disputed_by``), never a note's
wording."""
import pandas as pd

from vtolstudy.claims.verdict import decidable, summary


def _table():
    rows = [  # claim_id, role, kind, status, note, disputed_by
        ("V001-A", "validation", "quantitative", "pass", "", ""),
        ("V001-B", "validation", "quantitative", "fail", "misses by 3 (tolerance 1)", ""),
        ("V001-C", "validation", "qualitative", "pass", "x; erratum E001-FOO-1 (sec. 2) disputes this claim",
         "E001-FOO-1"),
        ("V001-D", "validation", "quantitative", "fail", "erratum E001-BAR (sec. 7.0) disputes this claim; "
                                                         "erratum E001-FOO-1 (sec. 2, eq. 3) disputes this claim",
         "E001-BAR E001-FOO-1"),
        ("V001-J", "validation", "quantitative", "pass", "erratum E001-GRID (sec. 7.0) bears on this claim", ""),
        ("V001-E", "validation", "quantitative", "not reproducible", "no data", ""),
        ("V001-F", "validation", "structural", "shown", "", ""),
        ("V001-G", "calibration", "quantitative", "fitted, met", "", ""),
        ("V001-H", "setting", "quantitative", "shown", "", ""),
        ("V001-I", "validation", "quantitative", "pass", "mentions E001-FOO-1 without the erratum sentence", ""),
        # issue 28: the note's wording alone sets nothing aside
        ("V001-K", "validation", "quantitative", "fail", "erratum E001-FOO-1 (sec. 2) disputes this claim", ""),
    ]
    df = pd.DataFrame(rows, columns=["claim_id", "role", "kind", "status", "note", "disputed_by"])
    df["published"], df["reproduced"], df["tolerance"], df["unit"], df["quantity"] = 1.0, 1.0, 0.1, "1", "q"
    return df


def test_decidable_counts_by_hand():
    d = decidable(_table())
    # counted: A B C D E I J K (validation, not structural); E has no data; C, D are disputed by errata;
    # J's erratum only bears on it (e.g. the sweep grid): J stays decidable; K's note has the words, no data
    assert d["no_data"] == ["V001-E"]
    assert d["erratum"] == [("V001-C", ["E001-FOO-1"]), ("V001-D", ["E001-BAR", "E001-FOO-1"])]
    assert (d["n"], d["pass"], d["fail"]) == (5, 3, 2)  # A, I, J pass; B, K fail
    assert d["causes"]["no band"] == ["V001-B", "V001-K"] and d["causes"]["erratum"] == ["V001-C", "V001-D"]


def test_summary_headline_carries_both_counts():
    s = summary(_table())
    assert s["headline"]["n"] == 8 and s["headline"]["pass"] == 4
    assert s["decidable"]["n"] == 5 and s["decidable"]["pass"] == 3
    assert "Of the 5 decidable held-out claims" in s["text"] and ", 3 pass;" in s["text"]
    assert "1 without data, 2 disputed by an erratum" in s["text"]
    assert "The 2 decidable fails: 2 a miss that cannot be banded." in s["text"]


def test_errata_notes_tell_disputes_from_references():
    from vtolstudy.claims.verdict import _errata_notes

    claims = pd.DataFrame({"claim_id": ["V001-A", "V001-B"], "note": ["", "see erratum E001-GRID"]})
    errata = pd.DataFrame({"erratum_id": ["E001-DISP", "E001-GRID"], "paper": "p", "location": ["sec. 2", "sec. 7"],
                           "printed": ["x", "y"], "corrected": ["V001-A cannot hold as printed", "the grid"],
                           "evidence": ["algebra", "arithmetic"], "disputes": ["V001-A", ""]})
    n = _errata_notes(errata, claims)
    assert n == {"V001-A": ["erratum E001-DISP (sec. 2) disputes this claim"],
                 "V001-B": ["erratum E001-GRID (sec. 7) bears on this claim"]}
    # issue 28: the corrected text naming a claim no longer disputes it; only the column does
    errata["disputes"] = ["", "V001-B"]
    n = _errata_notes(errata, claims)
    assert n == {"V001-A": ["erratum E001-DISP (sec. 2) bears on this claim"],
                 "V001-B": ["erratum E001-GRID (sec. 7) disputes this claim"]}
    errata["disputes"] = ["V001-NOPE", ""]
    import pytest
    with pytest.raises(ValueError, match="V001-NOPE"):
        _errata_notes(errata, claims)


def test_label_is_one_cause_per_counted_miss():
    """Issue 28: verdict.label gives each counted miss exactly one cause, in CAUSES order."""
    from vtolstudy.claims.verdict import label
    base = {"role": "validation", "kind": "quantitative", "status": "fail", "note": "", "disputed_by": ""}
    assert label({**base, "status": "not reproducible", "disputed_by": "E1"}).cause == "no data"
    assert label({**base, "disputed_by": "E1", "in_band95": "True"}).cause == "erratum"
    assert label({**base, "note": "x; cause: the paper's controller is not published", "in_band95": "True"}).cause \
        == "controller"
    assert label({**base, "in_band95": "True"}).cause == "input"
    assert label({**base, "in_band95": "False"}).cause == "model form"
    assert label({**base, "in_band95": None}).cause == "no band"
    assert label({**base, "status": "pass"}).text == "pass" and label({**base, "status": "pass"}).decidable
    lab = label({**base, "kind": "structural", "status": "shown",
                 "note": "Structural: the location is counted once, by V001-P-MIN-V (issue 18)"})
    assert not lab.counted and lab.text == "location counted once, by its -V row (V001-P-MIN-V)"
    assert not label({**base, "variant": "lift_polhamus"}).counted
