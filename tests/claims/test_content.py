"""Issue 22, item 3: the claims tables checked for content (finite numbers, tolerance within the
policy of its rule code) and CSV cells a spreadsheet would execute made inert."""
from __future__ import annotations

import csv
import math
from pathlib import Path

import pandas as pd
import pytest

from vtolstudy.claims import content as C
from vtolstudy.claims.table import calibration_target
from vtolstudy.claims.verdict import check_claims

PUB = Path(__file__).resolve().parents[2] / "data/published"


def _rows(name):
    with open(PUB / f"claims_{name}.csv", newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("name", ["vertigo", "ducted"])
def test_published_tables_pass(name):
    C.check_claim_rows(_rows(name), name)


@pytest.mark.parametrize("text,half", [("5.98", 0.005), ("1.2", 0.05), ("13", 0.5), ("0.054", 0.0005),
                                       ("170", 0.5), ("170.0", 0.5), ("1e-06", 5e-07), ("1,5", 0.05),
                                       ("-0.32", 0.005)])
def test_half_last_digit_hand_values(text, half):
    assert C.half_last_digit(text) == pytest.approx(half)


@pytest.mark.parametrize("code,value,unit,bound", [
    ("P", "5.98", "rad s-1", 0.005), ("A", "95", "W", 9.5), ("A", "14", "degree", 2.0),
    ("Z", "0", "1", 0.01), ("B", "1", "1", 0.0), ("G", "4.5", "m s-1", 0.5), ("G", "34", "degree", 2.0),
])
def test_policy_bound_hand_values(code, value, unit, bound):
    assert C.policy_bound(code, value, unit) == pytest.approx(bound)


def _mutated(cid, **cells):
    rows = _rows("vertigo")
    for r in rows:
        if r["claim_id"] == cid:
            r.update(cells)
    return rows


@pytest.mark.parametrize("cid,cells,expect", [
    ("V001-EIG13-2", {"value": "nan"}, "claim 'V001-EIG13-2' has value 'nan'; a finite number"),
    ("V001-EIG13-2", {"value": ""}, "claim 'V001-EIG13-2' has value ''"),
    ("V001-EIG13-2", {"tolerance": "inf"}, "claim 'V001-EIG13-2' has tolerance 'inf'"),
    ("V001-EIG13-2", {"tolerance": "0.05"}, "tolerance 0.05 rad s-1 is wider than rule P allows for the value 5.98 (at most 0.005)"),
    ("V001-P-MIN", {"tolerance": "20"}, "wider than rule A allows"),
    ("V001-CM-ZERO", {"tolerance": "3"}, "wider than rule A allows"),
    ("V001-LD-ERR", {"tolerance": "0.5"}, "wider than rule B allows"),
    ("V001-VR-MIN-V", {"tolerance": "0.6"}, "wider than rule G allows"),
    ("V001-CL-ZERO", {"tolerance": "0.1"}, "wider than rule Z allows"),
    ("V001-KP", {"tolerance_reason": "printed 2.6"}, "must start with a rule code P:/A:/Z:/B:/G:"),
    ("V001-KP", {"tolerance": "-0.05"}, "negative tolerance"),
])
def test_bad_content_refused_naming_the_claim(cid, cells, expect):
    with pytest.raises(ValueError) as e:
        C.check_claim_rows(_mutated(cid, **cells), "claims_vertigo.csv")
    assert expect in str(e.value) and "\n" not in str(e.value)


def test_check_claims_refuses_an_infinite_tolerance():
    df = pd.read_csv(PUB / "claims_vertigo.csv", keep_default_na=False, na_values=[""])
    df.loc[df["claim_id"] == "V001-EIG13-2", "tolerance"] = math.inf
    with pytest.raises(ValueError, match="V001-EIG13-2.*finite"):
        check_claims(df)


def test_nan_calibration_target_is_named():
    df = pd.read_csv(PUB / "claims_vertigo.csv", keep_default_na=False, na_values=[""])
    df.loc[df["claim_id"] == "V001-CM-ZERO", "value"] = math.nan
    with pytest.raises(ValueError, match="calibration target: claim 'V001-CM-ZERO' has value"):
        calibration_target(df, "V001-CM-ZERO")


@pytest.mark.parametrize("cell,out", [
    ("=HYPERLINK(\"http://x\",\"y\")", "'=HYPERLINK(\"http://x\",\"y\")"), ("+cmd|' /C calc'!A0", "'+cmd|' /C calc'!A0"),
    ("@SUM(A1)", "'@SUM(A1)"), ("-2+3", "'-2+3"), ("\t=1", "'\t=1"),
    ("-0.32", "-0.32"), ("+1e3", "+1e3"), ("plain", "plain"), (1.5, 1.5), (None, None),
])
def test_neutral_cell(cell, out):
    assert C.neutral_cell(cell) == out


def test_neutral_frame_round_trip(tmp_path):
    df = pd.DataFrame({"claim_id": ["V1", "V2"], "note": ["=HYPERLINK(1)", "ok"], "value": [-1.0, 2.0]})
    p = tmp_path / "x.csv"
    C.neutral_frame(df).to_csv(p, index=False)
    back = pd.read_csv(p)
    assert back["note"].tolist() == ["'=HYPERLINK(1)", "ok"] and back["value"].tolist() == [-1.0, 2.0]
    assert df["note"][0] == "=HYPERLINK(1)"          # the input is not modified
