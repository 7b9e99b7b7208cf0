"""The snapshot script and the report section "Since the previous run", without Snakemake.

workflow/scripts/snapshot.py runs on hand-made results (one netCDF artifact, a validation table);
the section is rendered from the snapshot folders it wrote.
"""
import json
import runpy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from report import build
from report import history as RH
from vtolstudy.claims.provenance import cf_attrs
from vtolstudy.claims.verdict import VALIDATION_COLUMNS

ROOT = Path(__file__).resolve().parents[2]


class _Files(list):
    def __init__(self, positional=(), **named):
        items = list(positional)
        for v in named.values():
            items.extend(v if isinstance(v, list) else [v])
        super().__init__(str(x) for x in items)
        for k, v in named.items():
            setattr(self, k, [str(x) for x in v] if isinstance(v, list) else str(v))


class _NS:
    def __init__(self, **kw):
        self.__dict__.update(kw)


CONFIG = {"vehicles": ["vertigo"],
          "vertigo": {"params": {"mass": {"value": 1.6, "unit": "kg", "source": "paper", "ref": "sec. 1"}},
                      "lqr": {"Q_diag": {"u": 1.0}}}}


def _validation(a_value, a_status, b_value=2.0):
    rows = [{c: "" for c in VALIDATION_COLUMNS} | {"claim_id": cid, "reproduced": v, "status": s,
                                                    "role": "validation", "vehicle": "vertigo", "published": 10.0,
                                                    "tolerance": 1.0, "unit": "m", "quantity": f"quantity {cid}"}
            for cid, v, s in (("V-A", a_value, a_status), ("V-B", b_value, "fail"))]
    return pd.DataFrame(rows, columns=list(VALIDATION_COLUMNS))


def _write_results(folder: Path, config, validation, k_gain=1.0):
    res = folder / "results"
    (res / "vertigo").mkdir(parents=True, exist_ok=True)
    ds = xr.Dataset({"K": ("V", np.array([k_gain, 2 * k_gain]), {"units": "1", "long_name": "gain"})})
    ds.attrs.update(cf_attrs("lqr", "vtolstudy rule 'lqr'", "", "", "c0", config["vertigo"]["lqr"], {}, {}))
    ds.to_netcdf(res / "vertigo/lqr.nc", engine="netcdf4")
    validation.to_csv(res / "validation.csv", index=False)
    (res / "data_check.json").write_text('{"package": "data/datapackage.json", "resources": []}')
    return res


def _snapshot(folder: Path, config, commit="abc"):
    res = folder / "results"
    sm = _NS(input=_Files(validation=res / "validation.csv", data_check=res / "data_check.json",
                          artifacts=[res / "vertigo/lqr.nc"], code="report/history.py"),
             output=_Files([res / "history/latest.json"]),
             params=_NS(config=config, commit=commit, history=str(res / "history")),
             log=_Files([folder / "logs/snapshot.log"]), rule="snapshot")
    runpy.run_path(str(ROOT / "workflow/scripts/snapshot.py"), init_globals={"snakemake": sm},
                   run_name="__snakemake__")
    return json.loads((res / "history/latest.json").read_text())


def _render(ctx) -> str:
    env = build.environment()
    return env.get_template("_history.html.j2").render(section={"name": "history", "ctx": ctx}, number=3, mode="screen")


@pytest.fixture
def study(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)        # artifact paths are recorded relative to the working directory
    return tmp_path


def test_snapshot_only_when_config_or_results_change(study):
    import copy
    _write_results(study, CONFIG, _validation(9.5, "pass"))
    p1 = _snapshot(study, CONFIG)
    assert p1["previous"] is None and p1["latest"].startswith("0001_")
    assert _snapshot(study, CONFIG, commit="a new commit") == p1          # same config, same results
    cfg2 = copy.deepcopy(CONFIG)
    cfg2["vertigo"]["lqr"]["Q_diag"]["u"] = 0.1
    _write_results(study, cfg2, _validation(8.0, "fail", 2.5), k_gain=3.0)
    p2 = _snapshot(study, cfg2, commit="def")
    assert p2["previous"] == p1["latest"] and p2["latest"].startswith("0002_") and p2["ids"] == [p1["latest"],
                                                                                                   p2["latest"]]
    meta = json.loads((study / "results/history" / p2["latest"] / "meta.json").read_text())
    assert meta["rules_rerun"] == ["lqr", "validate"] and meta["commit"] == "def"
    assert sorted(p.name for p in (study / "results/history").iterdir()) == sorted(p2["ids"] + ["latest.json", "latest.json.sha256"])

    ctx = RH.section_context(RH.load_pair(study / "results/history/latest.json"))
    assert not ctx["first_run"] and (ctx["old_id"], ctx["new_id"]) == (p1["latest"], p2["latest"])
    assert ctx["config"] == [{"key": "vertigo.lqr.Q_diag.u", "old": "1", "new": "0.1", "unit": ""}]
    assert [r["rule"] for r in ctx["rules"]] == ["lqr", "validate"]
    assert [(f["claim_id"], f["old_status"], f["new_status"], f["old_value"], f["new_value"])
            for f in ctx["flips"]] == [("V-A", "pass", "fail", "9.5", "8")]
    assert [m["claim_id"] for m in ctx["moves"]] == ["V-B", "V-A"]        # +25 % before -15.8 %
    assert ctx["moves"][0]["rel_change"] == "+25 %"
    html = _render(ctx)
    assert 'data-key="vertigo.lqr.Q_diag.u"' in html and 'data-history-claim="V-A"' in html
    assert "2 reproduced value(s) moved" in html and "First run" not in html


def test_a_claims_table_edit_that_flips_a_claim_is_named(study):
    """Issue 31 item 4: a tolerance raised in the claims table (1 -> 2 m) turns V-A (|11.5 - 10| = 1.5 m)
    from fail to pass with the same model value: the section says the flip comes from the table."""
    val = _validation(11.5, "fail")
    _write_results(study, CONFIG, val)
    _snapshot(study, CONFIG)
    val2 = val.copy()
    val2.loc[val2.claim_id == "V-A", ["tolerance", "status"]] = [2.0, "pass"]
    _write_results(study, CONFIG, val2)
    _snapshot(study, CONFIG)
    ctx = RH.section_context(RH.load_pair(study / "results/history/latest.json"))
    assert [(f["claim_id"], f["old_status"], f["new_status"], f["claims_edit"]) for f in ctx["flips"]] == [
        ("V-A", "fail", "pass", "claims table: tolerance 1 -> 2")]
    html = _render(ctx)
    assert "claims table: tolerance 1 -&gt; 2: the flip comes from editing the claims table" in html


def test_section_says_first_run_and_not_recorded(study):
    _write_results(study, CONFIG, _validation(9.5, "pass"))
    _snapshot(study, CONFIG)
    html = _render(RH.section_context(RH.load_pair(study / "results/history/latest.json")))
    assert 'id="history-first-run"' in html and "0001_" in html
    assert "No run history" in _render(RH.section_context(None))
    assert RH.context({}) == RH.section_context(None)
    assert RH.context({"pointer": str(study / "results/history/latest.json")})["first_run"]
    assert "3. Since the previous run" in html


def test_unit_of_a_tagged_parameter_is_shown(study):
    import copy
    _write_results(study, CONFIG, _validation(9.5, "pass"))
    _snapshot(study, CONFIG)
    cfg2 = copy.deepcopy(CONFIG)
    cfg2["vertigo"]["params"]["mass"]["value"] = 1.7
    _snapshot(study, cfg2)
    ctx = RH.section_context(RH.load_pair(study / "results/history/latest.json"))
    assert ctx["config"] == [{"key": "vertigo.params.mass", "old": "1.6", "new": "1.7", "unit": "kg"}]
    assert ctx["rules"] == [] and ctx["flips"] == [] and ctx["moves"] == []


def test_current_results_against_a_snapshot(study):
    _write_results(study, CONFIG, _validation(9.5, "pass"))
    p = _snapshot(study, CONFIG)
    from vtolstudy.claims import history as H
    latest = RH.read_snapshot(study / "results/history" / p["latest"])
    assert H.compare(latest, RH.current_snapshot(study / "results", CONFIG)).unchanged
    _write_results(study, CONFIG, _validation(9.0, "pass"))
    c = H.compare(latest, RH.current_snapshot(study / "results", CONFIG))
    assert c.moves["claim_id"].tolist() == ["V-A"] and c.rules["rule"].tolist() == ["validate"]


def test_unreadable_snapshot_is_named(study):
    _write_results(study, CONFIG, _validation(9.5, "pass"))
    p = _snapshot(study, CONFIG)
    (study / "results/history" / p["latest"] / "config.json").unlink()
    with pytest.raises(ValueError, match=f"snapshot .*{p['latest']} is unreadable"):
        RH.load_pair(study / "results/history/latest.json")


def test_values_hash_ignores_the_commit_not_the_values(tmp_path):
    def write(name, commit, k):
        ds = xr.Dataset({"K": ("V", np.array([k, 2.0]), {"units": "1", "long_name": "gain"}),
                         "label": ("V", np.array(["a", "b"]))})
        ds.attrs.update(cf_attrs("lqr", "vtolstudy rule 'lqr'", "", "", commit, {"u": 1.0}, {}, {}))
        ds.to_netcdf(tmp_path / name, engine="netcdf4")
        return tmp_path / name
    a, b, c = write("a.nc", "c1", 1.0), write("b.nc", "c2", 1.0), write("c.nc", "c1", 1.5)
    assert RH._sha256(a) != RH._sha256(b)
    assert RH.values_sha256(a) == RH.values_sha256(b) != RH.values_sha256(c)
    rec = RH.artifact_records([a, b], root=tmp_path)
    assert set(rec) == {"a.nc", "b.nc"} and rec["a.nc"]["rule"] == "lqr"


def test_change_box_after_an_edit_names_the_edit_flips_and_moves():
    """Issue 30: after an edit, one box at the top of the report: the key edited, the claims flipped, the
    largest moves of the claims and of the stages' outputs no claim covers, a link to the section."""
    import pandas as pd
    from report import history as RH
    from vtolstudy.claims import history as H
    from vtolstudy.claims.verdict import VALIDATION_COLUMNS

    def val(v, status):
        row = {c: "" for c in VALIDATION_COLUMNS} | {
            "claim_id": "V001-SIM-ALT-VAR", "reproduced": v, "status": status, "role": "validation",
            "vehicle": "vertigo", "published": 6.0, "tolerance": 0.5, "unit": "m", "quantity": "altitude variation",
            "variant": "default"}
        return pd.DataFrame([row], columns=list(VALIDATION_COLUMNS))

    outs = lambda k: {"results/vertigo/robustness.nc": {"rule": "robustness",  # noqa: E731
                                                          "values": {"k_search min": [k, "1"]}}}
    old = H.Snapshot("0001_" + "a" * 12, {"vertigo": {"lqr": {"Q_diag": {"u": 1.0}}}}, val(0.628, "fail"),
                     outputs=outs(3.20))
    new = H.Snapshot("0002_" + "b" * 12, {"vertigo": {"lqr": {"Q_diag": {"u": 0.1}}}}, val(6.1, "pass"),
                     outputs=outs(2.92))
    ctx = RH.section_context((old, new))
    box = ctx["box"]
    assert box["edits"] == ["vertigo.lqr.Q_diag.u 1 → 0.1"]
    assert box["n_flips"] == 1 and box["n_counted_flips"] == 1
    assert box["claims"][0].startswith("V001-SIM-ALT-VAR 0.628 → 6.1 m")
    assert box["stages"] == ["robustness: k_search min 3.2 → 2.92 (-8.75 %)"]
    assert box["anchor"] == "section-history"
    assert RH.section_context((new, new))["box"] is None            # nothing changed: no box
