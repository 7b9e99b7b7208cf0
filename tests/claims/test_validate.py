"""The validation join (vtolstudy.claims.verdict) on a small hand-made claims table."""
import math

import pandas as pd
import pytest
import xarray as xr

from vtolstudy.claims import verdict as V


def claims_table():
    rows = [
        # claim_id, paper, location, quantity, condition, value, unit, role, tolerance, reason, note
        ("T-PASS", "001_x.txt", "sec. 3.2", "hover power", "V = 0", 170.0, "W", "validation", 10.0, "read off", ""),
        ("T-FAIL", "001_x.txt", "sec. 5.0", "max elevon", "transition", 14.0, "degree", "validation", 2.0, "read", ""),
        ("T-NR", "001_x.txt", "Fig. 26", "closed-loop damping", "V = 1", 0.7, "1", "validation", 0.1, "read",
         "figure not in the text"),
        ("T-CAL", "001_x.txt", "sec. 2.1.3", "Cm zero crossing", "", 15.0, "degree", "calibration", 1.0, "read", ""),
        ("T-AUD", "000_y.txt", "Table 3", "Tfan + Tduct", "hover", 91.0, "N", "audit", 0.5, "sum", ""),
        ("T-NOEXT", "000_y.txt", "Table 4", "eigenvalue", "2 m/s", 0.45, "rad s-1", "validation", 0.05, "print",
         "sign doubtful, see E2"),
        ("T-EDGE", "000_y.txt", "Table 2", "dFx/du", "hover", -3.12, "N s m-1", "validation", 0.1, "print", ""),
        ("T-ERR", "000_y.txt", "eq. 4", "thrust", "hover", 72.3, "N", "validation", 1.0, "print", ""),
    ]
    old = [c for c in V.CLAIM_COLUMNS if c not in ("kind", "figure", "figure_panel", "figure_x")]
    df = pd.DataFrame(rows, columns=old)
    df["kind"], df["figure"], df["figure_panel"], df["figure_x"] = "quantitative", "", "", ""
    return df[list(V.CLAIM_COLUMNS)]


def errata_table():
    return pd.DataFrame([("E1", "000_y.txt", "eq. 4", "T l = T sin", "T l = T l sin", "moment balance; claim T-ERR", ""),
                         ("E2", "000_y.txt", "Table 3", "x", "y", "unrelated to T-ERR-2", ""),
                         ("E3", "001_x.txt", "Fig. 26", "x", "y", "text", "")],
                        columns=list(V.ERRATA_COLUMNS))


def test_statuses_and_errors_by_hand():
    extracted = {
        "T-PASS": (172.5, ""),            # |2.5| <= 10
        "T-FAIL": (20.0, "N_p model is momentum-only"),   # |6| > 2
        "T-NR": (None, "model limitation: no closed-loop damping at V = 1 in the paper's units"),
        "T-CAL": (15.0, "chord fitted"),
        "T-AUD": (91.0, "72.3 + 18.7"),
        "T-EDGE": (-3.02, ""),            # exactly at the tolerance 0.1 (floating point)
        "T-ERR": (80.0, ""),
    }
    out = V.join(claims_table(), extracted, errata=errata_table(),
                 vehicle_of={"T-PASS": "vertigo"})
    assert list(out.columns) == list(V.VALIDATION_COLUMNS)
    assert list(out.columns[:14]) == ["claim_id", "paper", "location", "quantity", "condition", "unit",
                                      "published", "reproduced", "abs_error", "rel_error", "tolerance",
                                      "status", "role", "note"]
    assert list(out["claim_id"]) == list(claims_table()["claim_id"])  # order kept, one row per claim
    s = out.set_index("claim_id")
    assert s.loc["T-PASS", "status"] == "pass"
    assert s.loc["T-PASS", "abs_error"] == pytest.approx(2.5)
    assert s.loc["T-PASS", "rel_error"] == pytest.approx(2.5 / 170.0)
    assert s.loc["T-PASS", "vehicle"] == "vertigo"
    assert s.loc["T-FAIL", "status"] == "fail"
    assert s.loc["T-FAIL", "abs_error"] == pytest.approx(6.0)
    assert "misses by 6" in s.loc["T-FAIL", "note"] and "momentum-only" in s.loc["T-FAIL", "note"]
    assert s.loc["T-NR", "status"] == "not reproducible"
    assert math.isnan(s.loc["T-NR", "reproduced"]) and math.isnan(s.loc["T-NR", "abs_error"])
    assert "model limitation" in s.loc["T-NR", "note"]
    assert s.loc["T-CAL", "status"] == "fitted, met"
    assert "calibration" in s.loc["T-CAL", "note"]
    assert s.loc["T-AUD", "status"] == "pass" and s.loc["T-AUD", "role"] == "audit"
    assert s.loc["T-NOEXT", "status"] == "not reproducible"
    assert "no extractor" in s.loc["T-NOEXT", "note"]
    assert s.loc["T-EDGE", "status"] == "pass"       # |-3.02 - -3.12| = 0.1 up to rounding
    assert s.loc["T-ERR", "status"] == "fail"
    assert "erratum E1" in s.loc["T-ERR", "note"] and "E2" not in s.loc["T-ERR", "note"]
    assert "erratum E3" not in s.loc["T-NR", "note"]         # same location, but neither names the other
    assert "erratum E2" in s.loc["T-NOEXT", "note"]            # the claim's note names E2
    # every status but pass explains itself
    for _, r in out.iterrows():
        if r["status"] != "pass":
            assert r["note"].strip(), r["claim_id"]
    counts = V.summary(out)
    assert counts["headline"] == {"n": 6, "pass": 2, "fail": 2, "not reproducible": 2}
    assert counts["roles"]["calibration"]["fitted, met"] == 1 and counts["roles"]["calibration"]["pass"] == 0
    assert counts["roles"]["audit"]["n"] == 1 and counts["roles"]["audit"]["pass"] == 1
    assert counts["text"].startswith("2 of 6 held-out claims")


def test_claim_note_explains_when_the_extractor_does_not():
    c = claims_table()
    out = V.join(c[c["claim_id"] == "T-NR"], {"T-NR": (0.95, "")}).iloc[0]
    assert out["status"] == "fail" and "figure not in the text" in out["note"] and "misses by 0.25" in out["note"]


def test_calibration_never_counts_as_pass_even_when_off():
    c = claims_table()
    out = V.join(c[c["claim_id"] == "T-CAL"], {"T-CAL": (40.0, "")}).iloc[0]
    assert out["status"] == "fitted, missed"
    assert out["status_detail"] == "residual +25 degree, tolerance 1"
    assert out["abs_error"] == pytest.approx(25.0)


def test_run_extractors_records_stage_and_missing_artifacts():
    trim = xr.Dataset({"delta_m": ("V", [1.0, 14.5, 3.0])}, coords={"V": [0.1, 5.0, 13.0]})
    modes = xr.Dataset({"eig_real": ("V", [0.1, 0.2, 0.3])}, coords={"V": [0.1, 5.0, 13.0]})
    ex = {
        "T-FAIL": lambda a: (float(abs(a["vertigo/trim"]["delta_m"]).max()), "max over the sweep"),
        "T-PASS": lambda a: (float(a["vertigo/trim"]["delta_m"][0] + a["vertigo/modes"]["eig_real"][0]), ""),
        "T-NR": lambda a: (float(a["vertigo/lqr"]["K"].max()), ""),
        "T-AUD": lambda a: (float("nan"), "the paper gives no second value"),
    }
    got = V.run_extractors(ex, {"vertigo/trim": trim, "vertigo/modes": modes, "vertigo/lqr": None})
    assert list(got) == sorted(ex)
    assert got["T-FAIL"].value == pytest.approx(14.5)
    assert V.stage_of(got["T-FAIL"].read) == V.STAGE_LABELS["trim"]
    assert V.stage_of(got["T-PASS"].read) == V.STAGE_LABELS["modes"]   # most downstream artifact
    assert got["T-NR"].value is None and "missing data" in got["T-NR"].note and "vertigo/lqr" in got["T-NR"].note
    assert got["T-AUD"].value is None                                   # NaN means no value
    out = V.join(claims_table(), got).set_index("claim_id")
    assert out.loc["T-FAIL", "stage"] == V.STAGE_LABELS["trim"]
    assert out.loc["T-NR", "status"] == "not reproducible"
    assert out.loc["T-NOEXT", "stage"] == V.NO_STAGE


def test_extractor_bug_names_the_claim():
    with pytest.raises(RuntimeError, match="T-PASS"):
        V.run_extractors({"T-PASS": lambda a: (1 / 0, "")}, {})
    with pytest.raises(ValueError, match="T-PASS"):
        V.run_extractors({"T-PASS": lambda a: 3.0}, {})


def test_no_value_needs_a_reason():
    with pytest.raises(ValueError, match="T-NR.*why"):
        V.join(claims_table(), {"T-NR": (None, "")})


@pytest.mark.parametrize("col,bad,msg", [
    ("role", "held-out", "role"),
    ("kind", "obvious", "kind"),
    ("figure", "vertigo-nowhere", "figure"),
    ("figure_x", "at 13", "figure_x"),
    ("tolerance", "about 1", "tolerance"),
    ("tolerance", -1.0, "negative"),
    ("value", "", "value"),
])
def test_bad_claims_rows_are_named(col, bad, msg):
    c = claims_table()
    c[col] = c[col].astype(object)
    c.loc[2, col] = bad
    with pytest.raises(ValueError, match=f"T-NR.*{msg}|{msg}.*T-NR"):
        V.check_claims(c)


def test_missing_column_and_duplicate_ids():
    with pytest.raises(ValueError, match="tolerance_reason"):
        V.check_claims(claims_table().drop(columns="tolerance_reason"))
    c = claims_table()
    c.loc[1, "claim_id"] = "T-PASS"
    with pytest.raises(ValueError, match="duplicate.*T-PASS"):
        V.check_claims(c)


def test_orphan_extractors():
    assert V.orphan_extractors(claims_table(), ["T-PASS", "GONE"]) == ["GONE"]


# ----------------------------------------------------------------- the workflow script (thin adapter)
def _run_validate_script(tmp_path, monkeypatch, extractors, claims=None):
    import runpy
    import sys
    import types
    from pathlib import Path

    mod = types.ModuleType("vtolstudy.testcar.extract")
    mod.EXTRACTORS = extractors
    monkeypatch.setitem(sys.modules, "vtolstudy.testcar.extract", mod)
    cpath, epath = tmp_path / "claims_testcar.csv", tmp_path / "errata_testcar.csv"
    (claims if claims is not None else claims_table()).to_csv(cpath, index=False)
    errata_table().to_csv(epath, index=False)
    trim = tmp_path / "results/testcar/trim.nc"
    trim.parent.mkdir(parents=True)
    xr.Dataset({"power": ("V", [172.5, 150.0])}, coords={"V": [0.1, 5.0]}).to_netcdf(trim, engine="netcdf4")

    class Files(list):
        pass
    inp = Files([str(cpath), str(epath), str(trim)])
    inp.claims, inp.errata, inp.artifacts = [str(cpath)], [str(epath)], [str(trim), str(tmp_path / "results/testcar/lqr.nc")]
    sm = types.SimpleNamespace(input=inp, output=[str(tmp_path / "validation.csv")],
                               params=types.SimpleNamespace(vehicles=["testcar"]), log=[], rule="validate")
    script = Path(__file__).resolve().parents[2] / "workflow/scripts/validate.py"
    runpy.run_path(str(script), init_globals={"snakemake": sm}, run_name="__snakemake__")
    return pd.read_csv(tmp_path / "validation.csv")


def test_validate_script_writes_one_row_per_claim(tmp_path, monkeypatch):
    ex = {"T-PASS": lambda a: (float(a["testcar/trim"]["power"][0]), ""),
          "T-NR": lambda a: (float(a["testcar/lqr"]["K"].max()), "")}     # lqr.nc was not produced
    out = _run_validate_script(tmp_path, monkeypatch, ex)
    # the validation columns plus the model variant (issue 10): 'default' unless the rule names one
    assert list(out.columns) == list(V.VALIDATION_COLUMNS) + ["variant"]
    assert set(out["variant"]) == {"default"}
    assert len(out) == len(claims_table())
    s = out.set_index("claim_id")
    assert s.loc["T-PASS", "status"] == "pass" and s.loc["T-PASS", "reproduced"] == pytest.approx(172.5)
    assert s.loc["T-PASS", "vehicle"] == "testcar" and s.loc["T-PASS", "stage"] == V.STAGE_LABELS["trim"]
    assert s.loc["T-NR", "status"] == "not reproducible" and "testcar/lqr" in s.loc["T-NR", "note"]
    assert s.loc["T-CAL", "status"] == "not reproducible"              # no extractor
    assert not list(tmp_path.glob(".validation.csv.*"))                 # no temp file left


def test_validate_script_bad_claims_fail_with_one_line(tmp_path, monkeypatch, capsys):
    c = claims_table()
    c.loc[0, "role"] = "held-out"
    with pytest.raises(SystemExit):
        _run_validate_script(tmp_path, monkeypatch, {}, claims=c)
    err = capsys.readouterr().err
    assert "T-PASS" in err and "role" in err and "Traceback" not in err
    assert not (tmp_path / "validation.csv").exists()


def test_causes_are_appended_to_misses_only():
    extracted = {"T-PASS": (172.5, ""), "T-FAIL": (20.0, "computed"), "T-NR": (None, "no data"),
                 "T-CAL": (15.0, "fitted")}
    causes = {"T-PASS": "never shown", "T-FAIL": "elevon lift lowers alpha", "T-NR": "tunnel data only",
              "T-CAL": "never shown either"}
    s = V.join(claims_table(), extracted, causes=causes).set_index("claim_id")
    assert s.loc["T-FAIL", "note"].endswith("cause: elevon lift lowers alpha")
    assert s.loc["T-NR", "note"].endswith("cause: tunnel data only")
    assert "cause" not in s.loc["T-PASS", "note"] and "cause" not in s.loc["T-CAL", "note"]


def test_every_vertigo_cause_names_a_claim():
    import pandas as pd
    from pathlib import Path
    from vtolstudy.vertigo.extract import CAUSES
    ids = set(pd.read_csv(Path(__file__).resolve().parents[2] / "data/published/claims_vertigo.csv")["claim_id"])
    assert set(CAUSES) <= ids
