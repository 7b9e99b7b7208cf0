"""The Vertigo chain as data (vtolstudy.configcheck.chain): stage slices, variants, artifact reuse."""
import copy
from pathlib import Path

import pytest
import yaml

from vtolstudy.configcheck import chain

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def vertigo():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["vertigo"]


def test_upstream_is_transitive_and_ordered():
    assert chain.upstream("aero") == ["aero"]
    assert chain.upstream("trim") == ["aero", "propulsion", "trim"]
    assert chain.upstream("sim_transition") == ["aero", "propulsion", "trim", "identified", "linear", "lqr",
                                                "sim_transition"]
    assert "tunnel" not in chain.upstream("sim_transition")
    assert "modes" not in chain.upstream("lqr")
    with pytest.raises(ValueError, match="unknown Vertigo stage 'trimm'"):
        chain.upstream("trimm")


def test_every_stage_has_params_and_unknown_is_named(vertigo):
    for s in chain.STAGES:
        assert isinstance(chain.stage_params(vertigo, s), dict)
    with pytest.raises(ValueError, match="unknown Vertigo stage"):
        chain.stage_params(vertigo, "nope")


def test_stage_params_by_hand(vertigo):
    p = chain.stage_params(vertigo, "trim")
    assert p["params"]["mass"] == vertigo["params"]["mass"]["value"]
    assert p["trim"] == vertigo["trim"]
    assert set(p) == {"params", "lift_law", "coefficient_set", "model", "trim"}
    assert "hub_pitch_rate" not in p["model"]            # the hub term changes no equilibrium
    assert "hub_pitch_rate" in chain.stage_params(vertigo, "identified")["model"]
    assert chain.stage_params(vertigo, "lqr") == {"spec": vertigo["lqr"]}
    assert chain.stage_params(vertigo, "schedule_check")["tol"] == vertigo["trim"]["tol"]


def test_merge_replaces_a_tagged_parameter_whole():
    base = {"params": {"mass": {"value": 1.6, "unit": "kg", "source": "paper", "ref": "x"}}, "trim": {"a": 1, "b": 2}}
    out = chain.merge_overrides(base, {"params": {"mass": {"value": 2.0, "unit": "kg", "source": "assumed"}},
                                       "trim": {"b": 3}})
    assert out["params"]["mass"] == {"value": 2.0, "unit": "kg", "source": "assumed"}   # no stale 'ref'
    assert out["trim"] == {"a": 1, "b": 3}
    assert base["trim"]["b"] == 2                                                      # not mutated


def test_variant_names_and_dirs(vertigo):
    names = chain.variant_names(vertigo)
    assert names[0] == "default" and names.count("default") == 1
    assert chain.variant_dir("default") == "" and chain.variant_of("") == "default"
    for n in names[1:]:
        assert chain.variant_of(chain.variant_dir(n)) == n
    with pytest.raises(ValueError):
        chain.variant_of("variants/default/")
    with pytest.raises(ValueError):
        chain.variant_dir("Bad-Name")
    with pytest.raises(ValueError, match="no variant 'zzz'"):
        chain.variant_config(vertigo, "zzz")


def _artifacts(vertigo, name):
    d = chain.variant_config(vertigo, "default")
    v = chain.variant_config(vertigo, name)
    return {s: chain.artifact(d, v, name, s) for s in chain.STAGES}


def test_a_handover_variant_reruns_only_the_simulation():
    vertigo = {"params": {"mass": {"value": 1.6}}, "aero": {"lift_law": "linear", "coefficient_set": "paper",
               "paper": {}, "chord": {}, "external": {}}, "propulsion": {}, "trim": {"tol": 1e-9},
               "tunnel": {}, "dynamics": {}, "lqr": {"Q": 1}, "simulate": {"handover": {"mode": "blend"}},
               "variants": {"abrupt": {"simulate": {"handover": {"mode": "abrupt"}}},
                            "hub": {"propulsion": {"hub_pitch_rate": True}},
                            "law": {"propulsion": {"normal_force_law": "glauert"}}}}
    a = _artifacts(vertigo, "abrupt")
    own = {s for s, p in a.items() if "/variants/" in p}
    assert own == {"sim_transition"}
    assert a["sim_transition"] == "results/vertigo/variants/abrupt/sim_transition.nc"
    assert a["trim"] == "results/vertigo/trim.nc"
    # the hub term: identify onward, not the equilibria
    own = {s for s, p in _artifacts(vertigo, "hub").items() if "/variants/" in p}
    assert own == {"identified", "linear", "modes", "lqr", "sim_transition", "schedule_check"}
    # the N_p law: everything from identify_propulsion on
    own = {s for s, p in _artifacts(vertigo, "law").items() if "/variants/" in p}
    assert own == set(chain.STAGES) - {"aero"}


def test_default_is_never_a_variant_path(vertigo):
    d = chain.variant_config(vertigo, "default")
    for s in chain.STAGES:
        assert chain.artifact(d, d, "default", s) == f"results/vertigo/{s}.nc"


def test_non_empty_default_is_refused(vertigo):
    v = copy.deepcopy(vertigo)
    v["variants"]["default"] = {"trim": {"V_step": 0.1}}
    with pytest.raises(ValueError, match="vertigo.variants.default must be empty.*trim"):
        chain.check_default_empty(v)


def test_no_two_rules_run_the_same_script_for_the_same_vehicle():
    """One definition of every stage: each script appears in one rule (the chain's rules carry the
    variant as a wildcard), except modes.py/lqr.py, which run in one generic rule each."""
    import re
    seen = {}
    for smk in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        blocks = re.split(r"^(?:use )?rule (\w+)", smk.read_text(), flags=re.M)
        for name, body in zip(blocks[1::2], blocks[2::2]):
            m = re.search(r"^\s+script:\s*\n\s+\"([^\"]+)\"", body, re.M)
            if m:
                seen.setdefault(m.group(1), []).append(name)
    twice = {s: r for s, r in seen.items() if len(r) > 1}
    assert not twice, f"scripts run by more than one rule: {twice}"
