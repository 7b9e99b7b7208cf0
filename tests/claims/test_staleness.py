"""Issue 22, item 1: the pure provenance comparison (vtolstudy.claims.staleness): each way an
existing artifact can disagree with what the current run would make gives a one-line reason."""
from __future__ import annotations

import pytest

from vtolstudy.claims import staleness as S

P = {"trim": {"V_step": 0.2, "V_start": 0.0, "tol": 1e-10}, "lift_law": "linear", "model": None}
REC = S.sidecar_record("results/vertigo/trim.nc", "a" * 64, 1000, "trim", P,
                       {"results/vertigo/aero.nc": "b" * 64, "data/x.csv": "c" * 64}, "d" * 64)
NOW = dict(size=1000, producer="trim", params=P,
           input_hashes={"results/vertigo/aero.nc": "b" * 64, "data/x.csv": "c" * 64}, code_sha256="d" * 64)


def _reason(rec=REC, **kw):
    return S.stale_reason("results/vertigo/trim.nc", rec, **{**NOW, **kw})


def test_matching_record_is_not_stale():
    assert _reason() is None


def test_tuple_and_list_params_compare_equal():
    rec = S.sidecar_record("f", "a", 1, "r", {"x": (1, 2)}, {}, None)
    assert S.stale_reason("f", rec, size=1, producer="r", params={"x": [1, 2]}, input_hashes={}, code_sha256=None) is None


def test_config_edit_names_the_key_and_both_values():
    new = {**P, "trim": {**P["trim"], "V_step": 0.5}}
    r = _reason(params=new, config_key=lambda name, rest: ".".join(["vertigo", name, *rest]))
    assert r == "results/vertigo/trim.nc was made with vertigo.trim.V_step = 0.2; the config says 0.5"


def test_config_edit_default_name():
    r = _reason(params={**P, "lift_law": "polhamus"})
    assert r.endswith("params.lift_law = linear; the config says polhamus")


def test_added_key_is_a_change():
    r = _reason(params={**P, "trim": {**P["trim"], "max_iter": 50}})
    assert "params.trim.max_iter = (absent); the config says 50" in r


def test_params_not_evaluated_at_parse_time_are_not_compared():
    assert _reason(params={"trim": P["trim"]}) is None


@pytest.mark.parametrize("rec,expect", [
    (None, "has no provenance record"),
    ({**REC, "version": 1}, "has no provenance record of this version"),
    ({**REC, "file": "results/vertigo/variants/np_cg/trim.nc"}, "was made as results/vertigo/variants/np_cg/trim.nc"),
    ({**REC, "rule": "variant_trim"}, "was made by rule variant_trim, not trim"),
    ({**REC, "bytes": 2000}, "has 1,000 bytes, its producer wrote 2,000 (truncated or replaced)"),
    ({**REC, "code_sha256": "e" * 64}, "another version of its script"),
])
def test_record_faults(rec, expect):
    r = _reason(rec=rec)
    assert r is not None and expect in r and "\n" not in r


def test_changed_input_named():
    r = _reason(input_hashes={"results/vertigo/aero.nc": "f" * 64, "data/x.csv": "c" * 64})
    assert r == "results/vertigo/trim.nc was made from another results/vertigo/aero.nc (sha256 bbbbbbbbbbbb..., now ffffffffffff...)"


def test_unknown_input_hash_is_not_a_mismatch():
    assert _reason(input_hashes={}) is None and _reason(code_sha256=None) is None


def test_long_values_are_shortened():
    r = _reason(params={**P, "lift_law": "x" * 200})
    assert len(r) < 250 and r.endswith("...")


def test_a_param_the_producer_did_not_have_is_a_change():
    r = _reason(params={**P, "uncertainty": {"n_samples": 48}})
    assert r.endswith("params.uncertainty = (absent); the config says {\"n_samples\": 48}")
