"""report/validation.schema.json: the Table Schema of validation.csv, equal to vtolstudy.claims.verdict's
constants, and a table made by verdict.join validates against it (the real table: tests/workflow/test_workflow.py)."""
import importlib.util
import json
import math
from pathlib import Path

import pandas as pd

from vtolstudy.claims import verdict as V

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "report" / "validation.schema.json"


def validate_table(csv: Path, schema_path: Path = SCHEMA):
    """frictionless's report on ``csv`` against the schema (``fieldsMatch: superset``: the uncertainty
    columns are present only when that stage runs)."""
    from frictionless import Resource, Schema

    schema = Schema.from_descriptor(json.loads(schema_path.read_text()))
    return Resource(path=csv.name, basepath=str(csv.parent), schema=schema).validate()


def _errors(report):
    return [(e.type, getattr(e, "field_name", None), e.note) for t in report.tasks for e in t.errors]


def test_schema_names_the_columns_and_vocabularies_of_verdict():
    schema = json.loads(SCHEMA.read_text())
    fields = {f["name"]: f for f in schema["fields"]}
    assert list(fields) == [*V.VALIDATION_COLUMNS, "variant", *V.UNCERTAINTY_COLUMNS]
    assert fields["status"]["constraints"]["enum"] == list(V.STATUSES)
    assert fields["role"]["constraints"]["enum"] == list(V.ROLES)
    assert fields["kind"]["constraints"]["enum"] == list(V.KINDS)
    assert fields["figure"]["constraints"]["enum"] == list(V.FIGURES)
    assert all(f.get("description") for f in schema["fields"])


def _claims(rows):
    df = pd.DataFrame([{"claim_id": cid, "paper": "p.txt", "location": "sec. 1", "quantity": cid.lower(),
                        "condition": "test", "value": v, "unit": "m s-1", "kind": k, "role": r, "tolerance": 0.1,
                        "tolerance_reason": "P: test", "figure": "", "figure_panel": "", "figure_x": "",
                        "note": ""} for cid, k, r, v in rows])
    return df[list(V.CLAIM_COLUMNS)]


def test_a_joined_table_of_every_status_validates(tmp_path):
    c = _claims([("A-PASS", "quantitative", "validation", 1.0), ("A-FAIL", "quantitative", "validation", 1.0),
                 ("A-NR", "quantitative", "validation", 1.0), ("A-MET", "quantitative", "calibration", 1.0),
                 ("A-MISS", "quantitative", "calibration", 1.0), ("A-SHOWN", "structural", "validation", 1.0)])
    out = V.join(c, {"A-PASS": (1.05, ""), "A-FAIL": (2.0, ""), "A-NR": (None, "no model of it"),
                     "A-MET": (1.0, ""), "A-MISS": (3.0, ""), "A-SHOWN": (1.0, "")})
    assert set(out["status"]) == set(V.STATUSES)                # every status, none with numbers inside
    miss = out.set_index("claim_id").loc["A-MISS"]
    assert miss["status"] == "fitted, missed" and miss["status_detail"] == "residual +2 m s-1, tolerance 0.1"
    assert out.set_index("claim_id").loc["A-NR", "status_detail"] == ""
    out["variant"] = "default"
    out = V.add_uncertainty_bands(out, ["A-PASS"], [[0.9, 1.0, 1.1]])
    path = tmp_path / "validation.csv"
    out.to_csv(path, index=False, float_format="%.10g")
    report = validate_table(path)
    assert report.valid, _errors(report)


def test_the_schema_rejects_a_status_with_numbers_inside(tmp_path):
    c = _claims([("A-MISS", "quantitative", "calibration", 1.0)])
    out = V.join(c, {"A-MISS": (3.0, "")})
    out["variant"] = "default"
    out.loc[0, "status"] = "fitted, missed (residual +2, tolerance 0.1)"   # the older form
    out.to_csv(tmp_path / "v.csv", index=False)
    errs = _errors(validate_table(tmp_path / "v.csv"))          # no uncertainty columns: still matched
    assert [(t, f) for t, f, _ in errs] == [("constraint-error", "status")]
    assert not math.isnan(float(out.loc[0, "reproduced"]))


def load_validator():
    """This module's validate_table, for the workflow test of the real table."""
    spec = importlib.util.spec_from_file_location("_validation_schema", __file__)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.validate_table
