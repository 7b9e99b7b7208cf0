"""Run snapshots and their comparison (vtolstudy.claims.history): hand-made tables and configs."""
import math

import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vtolstudy.claims import history as H
from vtolstudy.claims.verdict import VALIDATION_COLUMNS


def table(rows):
    """Validation table from (claim_id, reproduced, status[, role]) tuples."""
    out = []
    for r in rows:
        cid, value, status = r[:3]
        role = r[3] if len(r) > 3 else "validation"
        out.append({c: "" for c in VALIDATION_COLUMNS} | {
            "claim_id": cid, "reproduced": value, "status": status, "role": role, "vehicle": "vertigo",
            "published": 10.0, "tolerance": 1.0, "unit": "m s-1", "quantity": f"q {cid}", "kind": "quantitative",
            "variant": "default"})
    return pd.DataFrame(out, columns=list(VALIDATION_COLUMNS))


# ----------------------------------------------------------------- names
def test_snapshot_ids_are_sequence_and_config_hash():
    sha = "ab12cd34ef56" + "0" * 52
    assert H.snapshot_id(3, sha) == "0003_ab12cd34ef56"
    assert H.parse_id("0003_ab12cd34ef56") == (3, "ab12cd34ef56")
    assert H.parse_id("latest.json") is None and H.parse_id("3_ab12cd34ef56") is None
    with pytest.raises(ValueError, match="sequence"):
        H.snapshot_id(0, sha)


def test_ids_sort_by_sequence_not_by_text():
    ids = ["0010_000000000000", "0002_ffffffffffff", "latest.json", "0009_aaaaaaaaaaaa"]
    assert H.sorted_ids(ids) == ["0002_ffffffffffff", "0009_aaaaaaaaaaaa", "0010_000000000000"]
    assert H.next_sequence(ids) == 11 and H.next_sequence([]) == 1


def test_resolve_id_accepts_name_number_latest_previous():
    ids = ["0001_aaaaaaaaaaaa", "0002_bbbbbbbbbbbb", "0003_aaaaaaaaaaaa"]
    assert H.resolve_id(ids, "0002_bbbbbbbbbbbb") == "0002_bbbbbbbbbbbb"
    assert H.resolve_id(ids, "3") == "0003_aaaaaaaaaaaa" == H.resolve_id(ids, "0003")
    assert H.resolve_id(ids, "latest") == "0003_aaaaaaaaaaaa"
    assert H.resolve_id(ids, "previous") == "0002_bbbbbbbbbbbb"
    with pytest.raises(ValueError, match="no snapshot '7'.*0001_aaaaaaaaaaaa"):
        H.resolve_id(ids, "7")
    with pytest.raises(ValueError, match="'previous' does not exist: 1 snapshot"):
        H.resolve_id(ids[:1], "previous")


# ----------------------------------------------------------------- when to snapshot
def _record(cfg="c1", val="v1", **shas):
    return {"config_sha256": cfg, "validation_sha256": val,
            "artifacts": {p: {"rule": "r", "sha256": s, "config_sha256": "x"} for p, s in shas.items()}}


def test_new_snapshot_only_when_config_or_results_changed():
    prev = _record(a="1", b="2")
    same = {p: {"sha256": s} for p, s in (("a", "1"), ("b", "2"))}
    assert H.needs_snapshot(None, "c1", "v1", same)
    assert not H.needs_snapshot(prev, "c1", "v1", same)
    assert not H.needs_snapshot({**prev, "commit": "other"}, "c1", "v1", same)
    assert H.needs_snapshot(prev, "c2", "v1", same)
    assert H.needs_snapshot(prev, "c1", "v2", same)
    assert H.needs_snapshot(prev, "c1", "v1", {**same, "b": {"sha256": "3"}})
    assert H.needs_snapshot(prev, "c1", "v1", {"a": {"sha256": "1"}})


def test_validation_digest_sees_a_value_not_the_object():
    a = table([("A", 1.0, "pass")])
    assert H.validation_digest(a) == H.validation_digest(a.copy())
    b = a.copy()
    b.loc[0, "reproduced"] = 1.0001
    assert H.validation_digest(a) != H.validation_digest(b)


def test_rules_rerun_from_hashes_and_config_slices():
    old = {"results/v/trim.nc": {"rule": "trim", "sha256": "t1", "config_sha256": "s1"},
           "results/v/lqr.nc": {"rule": "lqr", "sha256": "l1", "config_sha256": "q1"},
           "results/v/modes.nc": {"rule": "modes", "sha256": "m1", "config_sha256": "n1"},
           "results/w/modes.nc": {"rule": "modes", "sha256": "w1", "config_sha256": "n1"}}
    new = {**old,
           "results/v/lqr.nc": {"rule": "lqr", "sha256": "l2", "config_sha256": "q2"},
           "results/v/modes.nc": {"rule": "modes", "sha256": "m2", "config_sha256": "n1"},
           "results/v/sim.nc": {"rule": "simulate", "sha256": "x", "config_sha256": "y"}}
    r = H.rules_rerun(old, new)
    assert r["rule"].tolist() == ["lqr", "modes", "simulate"]
    why = dict(zip(r["rule"], r["why"]))
    assert why == {"lqr": "config slice changed", "modes": "output changed", "simulate": "new output"}
    assert r.set_index("rule").loc["modes", "outputs"] == "results/v/modes.nc"
    assert H.rules_rerun(old, old).empty
    with_values = {p: {**r, "values_sha256": "v" + r["sha256"]} for p, r in old.items()}
    recommit = {**with_values, "results/v/trim.nc": {**with_values["results/v/trim.nc"], "sha256": "t9"}}
    assert H.rules_rerun(with_values, recommit).values.tolist() == [
        ["trim", "results/v/trim.nc", "reran, same values (commit or package versions differ)"]]
    assert H.rules_rerun(None, old)["rule"].tolist() == ["lqr", "modes", "trim"]


# ----------------------------------------------------------------- config
CFG = {"vehicles": ["vertigo"],
       "vertigo": {"params": {"mass": {"value": 1.6, "unit": "kg", "source": "paper", "ref": "sec. 1"}},
                   "lqr": {"Q_diag": {"theta": 100.0, "u": 1.0}, "source": "assumed"},
                   "trim": {"V_step": 0.2},
                   "noise": {}},
       "ducted": {"eta": [{"V": 10.0, "value": 1.0, "unit": "1", "source": "assumed"}]}}


def test_flatten_tagged_parameters_carry_their_unit():
    f = H.flatten_config(CFG)
    assert f["vertigo.params.mass"] == (1.6, "kg")
    assert f["vertigo.params.mass.source"] == ("paper", "")
    assert f["vertigo.lqr.Q_diag.theta"] == (100.0, "")
    assert f["vehicles"] == ('["vertigo"]', "")
    assert f["ducted.eta[0]"] == (1.0, "1") and f["ducted.eta[0].V"] == (10.0, "")
    assert f["vertigo.noise"] == ("{}", "")


def test_config_changes_old_new_unit():
    import copy
    new = copy.deepcopy(CFG)
    new["vertigo"]["params"]["mass"]["value"] = 1.7
    new["vertigo"]["lqr"]["Q_diag"]["theta"] = 200.0
    new["vertigo"]["trim"]["V_start"] = 0.1
    del new["vertigo"]["noise"]
    ch = H.config_changes(CFG, new)
    assert ch["key"].tolist() == ["vertigo.lqr.Q_diag.theta", "vertigo.noise", "vertigo.params.mass",
                                  "vertigo.trim.V_start"]
    rows = ch.set_index("key")
    assert (rows.loc["vertigo.params.mass", "old"], rows.loc["vertigo.params.mass", "new"]) == (1.6, 1.7)
    assert rows.loc["vertigo.params.mass", "unit"] == "kg"
    assert rows.loc["vertigo.trim.V_start", "old"] == H.ABSENT
    assert rows.loc["vertigo.noise", "new"] == H.ABSENT
    assert H.config_changes(CFG, copy.deepcopy(CFG)).empty


def test_int_and_float_of_equal_value_are_unchanged_but_bool_is_not_a_number():
    assert H.config_changes({"a": 1}, {"a": 1.0}).empty
    assert len(H.config_changes({"a": True}, {"a": 1})) == 1


# ----------------------------------------------------------------- claims
def test_status_flips_carry_both_values():
    old = table([("A", 9.5, "pass"), ("B", 12.0, "fail"), ("C", math.nan, "not reproducible"), ("D", 1.0, "fail")])
    new = table([("A", 8.0, "fail"), ("B", 10.5, "pass"), ("C", 10.0, "pass"), ("D", 1.0, "fail")])
    f = H.status_flips(old, new).set_index("claim_id")
    assert list(f.index) == ["A", "B", "C"]
    assert (f.loc["A", "old_status"], f.loc["A", "new_status"]) == ("pass", "fail")
    assert (f.loc["A", "old_value"], f.loc["A", "new_value"]) == (9.5, 8.0)
    assert math.isnan(f.loc["C", "old_value"]) and f.loc["C", "new_value"] == 10.0
    assert f.loc["B", "quantity"] == "q B" and f.loc["B", "tolerance"] == 1.0


def test_claims_added_or_removed_flip_from_or_to_absent():
    f = H.status_flips(table([("A", 1.0, "pass")]), table([("B", 1.0, "pass")])).set_index("claim_id")
    assert f.loc["A", "new_status"] == H.ABSENT and f.loc["B", "old_status"] == H.ABSENT


def test_value_changes_largest_relative_first_and_noise_ignored():
    old = table([("A", 10.0, "pass"), ("B", 2.0, "fail"), ("C", 5.0, "pass"), ("D", 0.0, "fail"),
                 ("E", 3.0, "fail"), ("F", math.nan, "not reproducible")])
    new = table([("A", 11.0, "fail"), ("B", 1.0, "fail"), ("C", 5.0 * (1 + 1e-12), "pass"), ("D", 0.5, "fail"),
                 ("E", 3.0, "fail"), ("F", 4.0, "pass")])
    m = H.value_changes(old, new)
    assert m["claim_id"].tolist() == ["D", "B", "A"]      # inf, -50 %, +10 %; C is rounding noise
    assert math.isinf(m.loc[0, "rel_change"])
    assert m.loc[1, "rel_change"] == pytest.approx(-0.5) and m.loc[1, "change"] == pytest.approx(-1.0)
    assert m.loc[2, "rel_change"] == pytest.approx(0.1)
    assert (m.loc[2, "old_status"], m.loc[2, "new_status"]) == ("pass", "fail")


def test_variant_rows_are_told_apart():
    old = table([("A", 1.0, "pass"), ("A", 2.0, "pass")])
    old["variant"] = ["default", "glauert"]
    new = old.copy()
    new.loc[1, ["reproduced", "status"]] = [3.0, "fail"]
    f = H.status_flips(old, new)
    assert f[["claim_id", "variant"]].values.tolist() == [["A", "glauert"]]
    assert H.value_changes(old, new)["variant"].tolist() == ["glauert"]


def test_headline_changes_from_summaries():
    old = H.summaries(table([("A", 9.5, "pass"), ("B", 12.0, "fail")]))
    new = H.summaries(table([("A", 9.5, "pass"), ("B", 10.0, "pass")]))
    h = H.headline_changes(old, new)
    assert len(h) > 0 and set(h["vehicle"]) == {"vertigo"}
    by = {(r.role, r.count): (r.old, r.new) for r in h.itertuples()}
    assert by[("headline", "pass")] == (1, 2) and by[("headline", "fail")] == (1, 0)
    assert H.headline_changes({"v": {"a": {"pass": 1}, "text": "x"}}, {"v": {"a": {"pass": 2}, "text": "y"}}
                              ).values.tolist() == [["v", "a", "pass", 1, 2]]


def test_compare_first_run_and_identical_runs():
    s = H.Snapshot("0001_aaaaaaaaaaaa", CFG, table([("A", 1.0, "pass")]),
                   artifacts={"x.nc": {"rule": "r", "sha256": "1", "config_sha256": "2"}})
    first = H.compare(None, s)
    assert first.first_run and not first.unchanged
    assert all(t.empty for t in first.tables().values())
    same = H.compare(s, s)
    assert not same.first_run and same.unchanged
    assert list(same.tables()) == ["config", "rules", "headline", "flips", "moves", "bands", "outputs"]
    assert s.config_sha256 == H.config_hash(CFG)


values = st.one_of(st.just(math.nan), st.floats(-1e6, 1e6, allow_nan=False))
statuses = st.sampled_from(["pass", "fail", "not reproducible", "fitted"])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(values, statuses, values, statuses), min_size=1, max_size=12))
def test_comparison_is_symmetric_in_what_changed(rows):
    old = table([(f"C{i:02d}", a, s) for i, (a, s, _, _) in enumerate(rows)])
    new = table([(f"C{i:02d}", b, t) for i, (_, _, b, t) in enumerate(rows)])
    fwd, back = H.value_changes(old, new), H.value_changes(new, old)
    assert sorted(fwd["claim_id"]) == sorted(back["claim_id"])
    assert (fwd.set_index("claim_id")["change"] + back.set_index("claim_id")["change"]).abs().max() < 1e-6 \
        if len(fwd) else True
    assert sorted(H.status_flips(old, new)["claim_id"]) == sorted(H.status_flips(new, old)["claim_id"])
    assert H.value_changes(old, old).empty and H.status_flips(new, new).empty
    sizes = fwd["rel_change"].abs().tolist()
    assert sizes == sorted(sizes, reverse=True)


# ----------------------------------------------------------------- issue 30: every stage's outputs
def _robustness(k_search, n_v=20, tracked=0.045):
    import numpy as np
    import xarray as xr
    V = np.linspace(0.1, 13, n_v)
    return xr.Dataset(
        {"k_search": ("V", np.full(n_v, 4.0) - np.linspace(0, 4.0 - k_search, n_v), {"units": "1"}),
         "cl_stable": ("V", np.ones(n_v, bool)),
         "fig_altitude_variation": ("case", np.array([tracked, 0.3]), {"units": "m"}),
         "label": ("case", np.array(["a", "b"]))},
        coords={"V": V, "case": ["optimum", "linear_ramp"]},
        attrs={"airspeed_at_switch": 3.39, "airspeed_at_switch_units": "m s-1", "git_commit": "abc",
               "config_sha256": "ff"})


def test_output_summary_small_variables_by_element_large_by_min_max():
    out = H.output_summary(_robustness(3.2))
    assert out["k_search min"] == [pytest.approx(3.2), "1"] and out["k_search max"] == [4.0, "1"]
    assert out["fig_altitude_variation[case=optimum]"] == [0.045, "m"]
    assert out["cl_stable fraction true"] == [1.0, "1"]
    assert out["@airspeed_at_switch"] == [3.39, "m s-1"]
    assert not any(k.startswith(("@git", "@config", "label")) for k in out)   # provenance and text left out


def test_output_changes_rank_against_the_larger_magnitude_and_skip_numerical_zeros():
    """A quantity leaving zero (rel. change 3e4 %) is not ranked above one that doubles by a factor
    10^4, and two rounding zeros that differ (-1.4e-15 -> -6.8e-15) are no move at all (issue 30's box)."""
    old = {"a.nc": {"rule": "simulate", "values": {"u min": [-0.0003, "m s-1"], "x": [1.0, "m"],
                                                   "crossing": [-1.4e-15, "rad s-1"]}}}
    new = {"a.nc": {"rule": "simulate", "values": {"u min": [-0.087, "m s-1"], "x": [3.0, "m"],
                                                   "crossing": [-6.8e-15, "rad s-1"]}}}
    ch = H.output_changes(old, new)
    assert list(ch["output"]) == ["u min", "x"]               # 0.997 before 0.667; the zeros left out
    assert ch.iloc[0]["rel_change"] == pytest.approx(-289.0)   # the displayed change stays relative to old


def test_output_changes_cover_stages_no_claim_covers():
    """A robustness or tracking result that moved is listed even though no claim covers it (issue 30:
    k_search 3.20 -> 2.92 and the tracked altitude variation 0.045 -> 0.158 m were left out)."""
    old = {"results/vertigo/robustness.nc": {"rule": "robustness", "values": H.output_summary(_robustness(3.2))},
           "results/vertigo/sim_optimal.nc": {"rule": "track_optimum",
                                              "values": H.output_summary(_robustness(3.2, tracked=0.045))}}
    new = {"results/vertigo/robustness.nc": {"rule": "robustness", "values": H.output_summary(_robustness(2.92))},
           "results/vertigo/sim_optimal.nc": {"rule": "track_optimum",
                                              "values": H.output_summary(_robustness(3.2, tracked=0.158))}}
    ch = H.output_changes(old, new)
    assert set(ch["rule"]) == {"robustness", "track_optimum"}
    size = list(ch["change"].abs() / ch[["old", "new"]].abs().max(axis=1))
    assert size == sorted(size, reverse=True)                 # against the larger magnitude, largest first
    top = H.largest_per_rule(ch)
    assert list(top["rule"]) == ["track_optimum", "robustness"]
    assert top.iloc[0]["output"] == "fig_altitude_variation[case=optimum]"
    assert top.iloc[0]["old"] == 0.045 and top.iloc[0]["new"] == 0.158
    assert H.output_changes(old, old).empty
    snap = lambda o: H.Snapshot("x", {"a": 1}, table([]), outputs=o)   # noqa: E731
    c = H.compare(snap(old), snap(new))
    assert not c.unchanged and len(c.outputs) == len(ch)
    assert H.compare(snap(old), snap(old)).unchanged
