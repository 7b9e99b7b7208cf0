"""Issue 31, the pure parts: the tolerance computed from the claim's precision (content.policy_tolerance),
code as an input (staleness.changed_modules, code_digest, the extended record), plausible physics
(configcheck.plausible), a claims-table edit named among the status flips (history.status_flips)."""
import copy
import csv
from pathlib import Path

import pandas as pd
import pytest

from vtolstudy.claims import content as C
from vtolstudy.claims import history as H
from vtolstudy.claims import staleness as S
from vtolstudy.configcheck import ConfigError
from vtolstudy.configcheck import plausible as PL

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = ROOT / "data/published/claims_vertigo.csv"


def _rows():
    with open(CLAIMS, newline="") as f:
        return {r["claim_id"]: r for r in csv.DictReader(f)}


# ---------------------------------------------------------------- the tolerance policy
@pytest.mark.parametrize("code,value,unit,reason,expect", [
    ("P", "5.98", "rad s-1", "P: printed", 0.005),
    ("P", "170", "W", "P: printed", 0.5),
    ("A", "14", "degree", "A: 'of about 14 deg'", 2.0),
    ("A", "95", "W", "A: 'about 95 W'", 9.5),
    ("Z", "0", "rad s-1", "Z: structural zero", 1e-6),
    ("Z", "0", "1", "Z: 'is zero' in words", 0.01),
    ("B", "1", "1", "B: boolean", 0.0),
    ("G", "4.5", "m s-1", "G: place on the paper's 0.2 m s-1 sweep (sec. 7.0)", 0.1),
    ("G", "13", "m s-1", "G: on the 1 m s-1 speed interval (sec. 3.0)", 0.5),
    ("G", "19", "degree", "G: the tunnel's 1 m s-1 speed interval, 1.75 deg per m s-1", 0.875),
    ("G", "32", "degree", "G: the 0.2 m s-1 sweep, 6 deg per m s-1", 0.6),
])
def test_policy_tolerance_hand_values(code, value, unit, reason, expect):
    tol, how = C.policy_tolerance(code, value, unit, reason)
    assert tol == pytest.approx(expect, rel=1e-12) and how.startswith(code)


@pytest.mark.parametrize("code,reason,expect", [
    ("A", "A: printed '13 deg'", "rule A needs the paper's hedge"),
    ("G", "G: some grid", "rule G needs the grid named"),
    ("G", "G: the 0.5 m s-1 sweep", "the sweep is 0.2 m s-1"),
])
def test_policy_refuses_a_rule_the_paper_does_not_support(code, reason, expect):
    with pytest.raises(ValueError, match=expect):
        C.policy_tolerance(code, "13", "degree" if code == "A" else "m s-1", reason)


def test_every_published_tolerance_equals_the_policy():
    for name in ("claims_vertigo.csv", "claims_ducted.csv"):
        with open(ROOT / "data/published" / name, newline="") as f:
            C.check_claim_rows(list(csv.DictReader(f)), name)


def test_grid_tolerance_raised_is_refused_and_a_narrower_one_needs_a_justification():
    rows = _rows()
    r = dict(rows["V001-VR-MIN-V"], tolerance="0.5")                       # case C16
    with pytest.raises(ValueError, match="wider than rule G allows"):
        C.check_claim_rows([r], "t")
    r = dict(rows["V001-VR-MIN-V"], tolerance="0.05")
    with pytest.raises(ValueError, match="is not the policy's"):
        C.check_claim_rows([r], "t")
    r["tolerance_reason"] += "; justification: the authors state their sweep was refined to 0.1 m s-1 here"
    C.check_claim_rows([r], "t")
    assert C.justification(r["tolerance_reason"]).startswith("the authors state")


def test_missing_column_named():
    with pytest.raises(ValueError, match="'tolerance_reason' missing from the header"):
        C.check_claim_columns(["claim_id", "value", "unit", "tolerance"], "claims.csv")


def test_claims_table_edit_named_among_the_flips():
    old = pd.DataFrame([{"claim_id": "X", "published": 4.5, "tolerance": 0.1, "reproduced": 4.0, "status": "fail"},
                        {"claim_id": "Y", "published": 1.0, "tolerance": 0.1, "reproduced": 1.0, "status": "pass"}])
    new = old.copy()
    new.loc[0, "tolerance"] = 0.5
    new.loc[0, "status"] = "pass"
    new.loc[1, ["reproduced", "status"]] = [2.0, "fail"]
    flips = H.status_flips(old, new).set_index("claim_id")
    assert flips.loc["X", "claims_edit"] == "claims table: tolerance 0.1 -> 0.5"
    assert flips.loc["Y", "claims_edit"] == ""          # the model moved, not the table


# ---------------------------------------------------------------- code as an input
def test_code_digest_ignores_comments_and_layout_not_the_program():
    a = "x = 1  # one\n\n\ndef f(y):\n    return y * 2\n"
    b = "# header\nx = 1\ndef f(y):\n\n    return y * 2   # twice\n"
    c = "x = 1\ndef f(y):\n    return y * 3\n"
    assert S.code_digest(a) == S.code_digest(b) != S.code_digest(c)
    assert S.code_digest('def f():\n    "doc"\n') != S.code_digest('def f():\n    "other doc"\n')
    assert S.code_digest("def (:") is None


def test_changed_modules_and_the_extended_record():
    rec = S.sidecar_record("r/a.nc", "s" * 64, 10, "trim", {}, {}, None,
                           modules={"vtolstudy/b.py": "2", "vtolstudy/a.py": "1"}, mtime_ns=5)
    assert list(rec["modules"]) == ["vtolstudy/a.py", "vtolstudy/b.py"] and rec["mtime_ns"] == 5
    assert rec["version"] == S.RECORD_VERSION           # backward compatible: fields added
    assert S.changed_modules(rec, {"vtolstudy/a.py": "1", "vtolstudy/b.py": "2"}) == []
    assert S.changed_modules(rec, {"vtolstudy/a.py": "9", "vtolstudy/b.py": None}) == ["vtolstudy/a.py",
                                                                                        "vtolstudy/b.py"]
    assert S.changed_modules(rec, {"vtolstudy/a.py": "9", "vtolstudy/b.py": "2"},
                             same_program=lambda m, old, new: True) == []
    old = S.sidecar_record("r/a.nc", "s" * 64, 10, "trim", {}, {}, None)
    assert "modules" not in old and S.changed_modules(old, {}) == []


def test_same_size_other_content_is_stale():
    rec = S.sidecar_record("r/a.nc", "a" * 64, 10, "trim", {}, {}, None)
    kw = dict(size=10, producer="trim", params={}, input_hashes={}, code_sha256=None)
    assert S.stale_reason("r/a.nc", rec, content_sha256="a" * 64, **kw) is None
    why = S.stale_reason("r/a.nc", rec, content_sha256="b" * 64, **kw)
    assert "changed since rule trim wrote it" in why and "same size" in why


# ---------------------------------------------------------------- plausible physics
def _cfg():
    import yaml

    return yaml.safe_load((ROOT / "config/config.yaml").read_text())


@pytest.mark.parametrize("key,value", [("vertigo.params.rho", 1225.0), ("vertigo.params.g", 98.1),
                                       ("vertigo.params.wingspan", 65.0), ("vertigo.params.elevon_limit", 3000.0),
                                       ("vertigo.simulate.max_power", 3e5), ("ducted.hover.mass", 9000.0)])
def test_absurd_physics_refused_and_overridable(key, value):
    cfg = _cfg()
    node = cfg
    *head, last = key.split(".")
    for k in head:
        node = node[k]
    node[last] = {**node[last], "value": value}
    with pytest.raises(ConfigError, match=f"config {key}: .* is implausible"):
        PL.check_magnitudes(cfg)
    node[last]["plausible_override"] = "a deliberate what-if"
    if key == "ducted.hover.mass":    # the fit's initial guess must still lie inside its own bounds
        with pytest.raises(ConfigError, match="outside its bounds"):
            PL.check_magnitudes(cfg)
    else:
        PL.check_magnitudes(cfg)


def test_default_config_is_plausible_and_variants_are_checked_too():
    cfg = _cfg()
    PL.check_magnitudes(cfg)
    bad = copy.deepcopy(cfg)
    bad["vertigo"]["variants"]["heavy_air"] = {"params": {"rho": {**cfg["vertigo"]["params"]["rho"], "value": 1225}}}
    with pytest.raises(ConfigError, match="config vertigo.variants.heavy_air.params.rho"):
        PL.check_magnitudes(bad)
