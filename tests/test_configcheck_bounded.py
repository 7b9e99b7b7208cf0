"""Issue 22, items 2 and 7: bounded input and the parse-time checks a new user needs. Each case of
the fault campaign is a mutation of the default config refused in one line naming the key (or,
for a unit conversion to an equal value, accepted with the checked config unchanged)."""
from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
import yaml

from vtolstudy import configcheck as cc
from vtolstudy.configcheck import bounds, plausible

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
TEXT = (ROOT / "config/config.yaml").read_text()
RESOURCES = ["data/" + r["path"] for r in json.loads((ROOT / "data/datapackage.json").read_text())["resources"]]


def _check(text):
    return cc.check_config(cc.load_yaml(text), SCHEMA, RESOURCES)


#: (case, text replaced in config.yaml, replacement, what the one-line message must contain)
CASES = [
    ("seed-2**70", "seed: 20111", f"seed: {2**70}", "vertigo.uncertainty.seed: 1180591620717411303424 is out of range"),
    ("noise-seed-negative", "noise_seed: 20081", "noise_seed: -1", "vertigo.simulate.noise_seed"),
    ("chunks>samples", "chunks: 1 ", "chunks: 2000 ", "chunks (2000) must be <= vertigo.uncertainty.n_samples (1000)"),
    ("sobol-base-not-pow2", "base_samples: 256", "base_samples: 250", "250 is not a power of two"),
    ("trailing-space-key", "    V_step: 0.2", "    'V_step ': 0.2", "the key 'V_step ' has trailing white space"),
    ("leading-space-key", "    V_step: 0.2", "    ' V_step': 0.2", "did you mean 'V_step'"),
    ("misspelled-key", "    V_step: 0.2", "    V_stpe: 0.2", "unknown key 'V_stpe'; did you mean 'V_step'?"),
    ("lqr-state-uu", "Q_diag: {u: 1.0, w: 1.0, q: 4.0, theta: 100.0, z: 1.0e-4}",
     "Q_diag: {uu: 1.0, w: 1.0, q: 4.0, theta: 100.0, z: 1.0e-4}", "vertigo.lqr.Q_diag: 'uu' is not a state"),
    ("lqr-input-ducted", "R_diag: {Omega_fan: 8.2e-4", "R_diag: {Omega_fann: 8.2e-4", "ducted.lqr.R_diag: 'Omega_fann'"),
    ("lqr-variant-input", "lqr: {R_diag: {delta_x: 0.04}}", "lqr: {R_diag: {delta_t: 0.04}}",
     "vertigo.variants.thrust_command.lqr.R_diag: 'delta_t' is not an input"),
    ("x_prop-sign", "x_prop:        {value: 0.20", "x_prop:        {value: -0.20", "vertigo.params.x_prop: -0.2 has the wrong sign"),
    ("Cm_dm-sign", "Cm_dm: {value: -0.32", "Cm_dm: {value: 0.32", "vertigo.aero.paper.Cm_dm: 0.32 has the wrong sign"),
    ("window-in-ms", "window: {value: 2.0, unit: s", "window: {value: 2.0, unit: ms", "handover.window: 0.002 s is shorter"),
    ("mass-typed-in-g-as-kg", "mass:          {value: 1.6,   unit: kg", "mass:          {value: 1600,   unit: kg",
     "vertigo.params.mass: 1600 kg is implausible"),
    ("variants-default-nonempty", "default: {}", "default: {aero: {lift_law: polhamus}}", "vertigo.variants.default"),
    ("long-note", 'note: "standard gravity"', 'note: "' + "x" * 10_000 + '"', "vertigo.params.g.note: a string of 10,000"),
]


@pytest.mark.parametrize("case,old,new,expect", CASES, ids=[c[0] for c in CASES])
def test_fault_refused_in_one_line(case, old, new, expect):
    assert TEXT.count(old) >= 1, f"{case}: the default config changed; update the mutation"
    with pytest.raises(cc.ConfigError) as e:
        _check(TEXT.replace(old, new, 1))
    msg = str(e.value)
    assert expect in msg and "\n" not in msg


def test_default_config_passes_every_new_check():
    _check(TEXT)


def test_unit_conversion_to_an_equal_value_leaves_the_checked_config_equal():
    """1600 g for 1.6 kg: the checked config (all that reaches the rules' params) is identical,
    so nothing reruns; the conversion is a NOTE only."""
    ref, _ = _check(TEXT)
    old = "mass:          {value: 1.6,   unit: kg"
    got, notes = _check(TEXT.replace(old, "mass:          {value: 1600,   unit: g", 1))
    assert got == ref
    assert notes == ["config vertigo.params.mass: 1600 g converted to 1.6 kg"]


def test_alias_bomb_refused_fast():
    lines = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        prev, cur = chr(96 + i), chr(97 + i)
        lines.append(f"{cur}: &{cur} [" + ", ".join([f"*{prev}"] * 9) + "]")
    t0 = time.process_time()
    with pytest.raises(cc.ConfigError, match="aliases .* expand to more than 200,000 nodes"):
        cc.load_yaml("\n".join(lines) + "\n")
    assert time.process_time() - t0 < 5.0     # 9**9 nodes would take hours to walk


def test_small_aliases_are_fine_and_expanded_size_counts_them():
    data = cc.load_yaml("a: &a [1, 2, 3]\nb: [*a, *a]\n")
    assert data == {"a": [1, 2, 3], "b": [[1, 2, 3], [1, 2, 3]]}
    yaml_node = yaml.compose("a: &a [1, 2, 3]\nb: [*a, *a]\n")
    # mapping 1 + (key a 1 + seq 4) + (key b 1 + seq 1 + 2 x 4) = 16
    assert bounds.expanded_size(yaml_node) == 16


def test_oversized_text_refused_before_parsing():
    with pytest.raises(cc.ConfigError, match="too large for a config file"):
        cc.load_yaml("x: '" + "a" * (bounds.MAX_CONFIG_BYTES + 1) + "'\n", "big.yaml")


@pytest.mark.parametrize("value,ok", [(0, True), (2**32 - 1, True), (2**32, False), (-1, False)])
def test_seed_range_edges(value, ok):
    cfg = {"x": {"seed": value}}
    if ok:
        bounds.check_integers(cfg)
    else:
        with pytest.raises(cc.ConfigError, match="x.seed"):
            bounds.check_integers(cfg)


def test_other_integers_exact_as_double():
    bounds.check_integers({"n": 2**53})
    with pytest.raises(cc.ConfigError, match="n: .* too large"):
        bounds.check_integers({"n": 2**53 + 1})


@pytest.mark.parametrize("b,ok", [(1, True), (2, True), (256, True), (3, False), (255, False), (0, False)])
def test_sobol_power_of_two(b, ok):
    cfg = {"vertigo": {"uncertainty": {"n_samples": 10, "chunks": 1, "sobol": {"base_samples": b}}}}
    if ok:
        plausible.check_uncertainty(cfg)
    else:
        with pytest.raises(cc.ConfigError, match="power of two"):
            plausible.check_uncertainty(cfg)


def test_lqr_names_agree_with_the_models():
    from vtolstudy.ducted.linear import STATES as DUCTED_STATES
    from vtolstudy.vertigo.dynamics import INPUTS, STATES

    assert plausible.LQR_NAMES["vertigo"] == {"Q_diag": STATES, "R_diag": INPUTS}
    assert plausible.LQR_NAMES["ducted"]["Q_diag"] == DUCTED_STATES
    cfg = cc.load_yaml(TEXT)
    assert tuple(cfg["ducted"]["lqr"]["R_diag"]) == plausible.LQR_NAMES["ducted"]["R_diag"]


def test_signs_match_the_default_config():
    """The signs table agrees with the paper values the config carries (a wrong table would refuse
    the default config, tested above); zero is not refused by the sign rule."""
    plausible.check_signs({"vertigo": {"aero": {"paper": {"Cm_dm": {"value": 0.0}}}}})
