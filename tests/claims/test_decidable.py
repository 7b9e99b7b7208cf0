"""The decidable part of the headline (issue 18 item 8): counted rows the pipeline computes and no
erratum disputes; both counts recomputed by hand from a small validation table."""
import pandas as pd

from vtolstudy.claims.verdict import decidable, summary


def _table():
    rows = [  # claim_id, role, kind, status, note
        ("V001-A", "validation", "quantitative", "pass", ""),
        ("V001-B", "validation", "quantitative", "fail", "misses by 3 (tolerance 1)"),
        ("V001-C", "validation", "qualitative", "pass", "x; erratum E001-FOO-1 (sec. 2) disputes this claim"),
        ("V001-D", "validation", "quantitative", "fail", "erratum E001-BAR (sec. 7.0) disputes this claim; "
                                                         "erratum E001-FOO-1 (sec. 2, eq. 3) disputes this claim"),
        ("V001-J", "validation", "quantitative", "pass", "erratum E001-GRID (sec. 7.0) bears on this claim"),
        ("V001-E", "validation", "quantitative", "not reproducible", "no data"),
        ("V001-F", "validation", "structural", "shown", ""),
        ("V001-G", "calibration", "quantitative", "fitted, met", ""),
        ("V001-H", "setting", "quantitative", "shown", ""),
        ("V001-I", "validation", "quantitative", "pass", "mentions E001-FOO-1 without the erratum sentence"),
    ]
    df = pd.DataFrame(rows, columns=["claim_id", "role", "kind", "status", "note"])
    df["published"], df["reproduced"], df["tolerance"], df["unit"], df["quantity"] = 1.0, 1.0, 0.1, "1", "q"
    return df


def test_decidable_counts_by_hand():
    d = decidable(_table())
    # counted: A B C D E I J (validation, not structural); E has no data; C, D are disputed by errata;
    # J's erratum only bears on it (e.g. the sweep grid): J stays decidable
    assert d["no_data"] == ["V001-E"]
    assert d["erratum"] == [("V001-C", ["E001-FOO-1"]), ("V001-D", ["E001-BAR", "E001-FOO-1"])]
    assert (d["n"], d["pass"], d["fail"]) == (4, 3, 1)  # A, I, J pass; B fails


def test_summary_headline_carries_both_counts():
    s = summary(_table())
    assert s["headline"]["n"] == 7 and s["headline"]["pass"] == 4
    assert s["decidable"]["n"] == 4 and s["decidable"]["pass"] == 3
    assert "Of the 4 decidable held-out claims" in s["text"] and ", 3 pass;" in s["text"]
    assert "1 without data, 2 bound to an erratum" in s["text"]


def test_errata_notes_tell_disputes_from_references():
    from vtolstudy.claims.verdict import _errata_notes

    claims = pd.DataFrame({"claim_id": ["V001-A", "V001-B"], "note": ["", "see erratum E001-GRID"]})
    errata = pd.DataFrame({"erratum_id": ["E001-DISP", "E001-GRID"], "paper": "p", "location": ["sec. 2", "sec. 7"],
                           "printed": ["x", "y"], "corrected": ["V001-A cannot hold as printed", "the grid"],
                           "evidence": ["algebra", "arithmetic"]})
    n = _errata_notes(errata, claims)
    assert n == {"V001-A": ["erratum E001-DISP (sec. 2) disputes this claim"],
                 "V001-B": ["erratum E001-GRID (sec. 7) bears on this claim"]}
