"""The strict config layer (vtolstudy.configcheck): a fuzz campaign of config mutations, each
refused with one line naming the key; YAML faults with line and column; unit conversion."""
from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import pytest
import yaml

from vtolstudy import configcheck as cc

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
CONFIG_TEXT = (ROOT / "config/config.yaml").read_text()
RESOURCES = ["data/" + r["path"] for r in json.loads((ROOT / "data/datapackage.json").read_text())["resources"]]


@pytest.fixture
def cfg():
    return cc.load_yaml(CONFIG_TEXT)


def _set(path, value):
    def fn(c):
        node = c
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return fn


def _del(path):
    def fn(c):
        node = c
        for k in path[:-1]:
            node = node[k]
        del node[path[-1]]
    return fn


def _both(*fns):
    def fn(c):
        for f in fns:
            f(c)
    return fn


GENERIC = {"kind": "matrices", "file": "data/ducted/table2_derivatives.csv",
           "theta_trim": {"value": 0.0, "unit": "degree", "source": "assumed"}}

#: (id, mutation, text the one-line message must contain)
MUTATIONS = [
    ("unknown-top", _set(("reprot",), {"title": "x"}), "did you mean 'report'"),
    ("unknown-vertigo", _set(("vertigo", "trimm"), {}), "did you mean 'trim'"),
    ("unknown-trim-key", _set(("vertigo", "trim", "V_stepp"), 0.2), "did you mean 'V_step'"),
    ("unknown-param-field", _set(("vertigo", "params", "mass", "valeu"), 1.0), "vertigo.params.mass"),
    ("unknown-paper-coef", _set(("vertigo", "aero", "paper", "Kq"), {"value": 1.0, "source": "paper"}), "Kq"),
    ("unknown-ducted", _set(("ducted", "hovr"), {}), "did you mean 'hover'"),
    ("unknown-report", _set(("report", "titel"), "x"), "did you mean 'title'"),
    ("unknown-lqr", _set(("vertigo", "lqr", "Qdiag"), {}), "did you mean 'Q_diag'"),
    ("missing-ducted", _del(("ducted",)), "ducted"),
    ("missing-dynamics", _del(("vertigo", "dynamics")), "vertigo.dynamics"),
    ("missing-simulate", _del(("vertigo", "simulate")), "vertigo.simulate"),
    ("missing-trim-tol", _del(("vertigo", "trim", "tol")), "vertigo.trim.tol"),
    ("missing-value", _del(("vertigo", "params", "rho", "value")), "vertigo.params.rho.value"),
    ("missing-vehicles", _del(("vehicles",)), "vehicles"),
    ("unknown-vehicle", _set(("vehicles",), ["vertigo", "duct"]), "did you mean 'ducted'"),
    ("mass-lb-wrong-dim", _set(("vertigo", "params", "mass", "unit"), "m s-1"), "vertigo.params.mass.unit"),
    ("rho-in-kg", _set(("vertigo", "params", "rho", "unit"), "kg"), "vertigo.params.rho.unit"),
    ("angle-in-metres", _set(("vertigo", "params", "elevon_limit", "unit"), "m"), "vertigo.params.elevon_limit"),
    ("bad-unit-string", _set(("ducted", "params", "Iy", "unit"), "kilo gramm"), "ducted.params.Iy.unit"),
    ("power-in-newton", _set(("vertigo", "simulate", "max_power", "unit"), "N"), "vertigo.simulate.max_power"),
    ("nan-rho", _set(("vertigo", "params", "rho", "value"), float("nan")), "vertigo.params.rho.value"),
    ("inf-step", _set(("vertigo", "trim", "V_step"), float("inf")), "vertigo.trim.V_step"),
    ("neg-inf-theta", _set(("ducted", "hover", "theta_start"), -math.inf), "ducted.hover.theta_start"),
    ("nan-in-list", _set(("ducted", "bemt", "V_axial"), [0.0, float("nan")]), "ducted.bemt.V_axial.1"),
    ("sample-gt-duration", _set(("vertigo", "simulate", "sample_time"), 30.0), "vertigo.simulate.sample_time"),
    ("dt-gt-duration", _set(("ducted", "sim", "dt"), 31.0), "ducted.sim.dt"),
    ("alpha-reversed", _both(_set(("vertigo", "aero", "external", "alpha_min_deg"), 8.0), _set(("vertigo", "aero", "external", "alpha_max_deg"), 5.0)), "alpha_min_deg"),
    ("V-range-reversed", _both(_set(("vertigo", "trim", "V_start"), 14.0)), "vertigo.trim.V_start"),
    ("theta-reversed", _set(("ducted", "hover", "theta_start"), 20.0), "ducted.hover.theta_start"),
    ("tiny-V-step", _set(("vertigo", "trim", "V_step"), 1e-5), "vertigo.trim.V_step"),
    ("tiny-theta-step", _set(("ducted", "hover", "theta_step"), 1.5e-5), "ducted.hover.theta_step"),
    ("tiny-rpm-step", _set(("ducted", "bemt", "rpm_duct", "step"), 0.01), "ducted.bemt.rpm_duct.step"),
    ("tiny-sample", _set(("vertigo", "simulate", "sample_time"), 1e-6), "vertigo.simulate.sample_time"),
    ("tol-below-eps", _set(("vertigo", "trim", "tol"), 1e-30), "vertigo.trim.tol"),
    ("rtol-below-eps", _set(("ducted", "sim", "rtol"), 1e-20), "ducted.sim.rtol"),
    ("hover-tol-below-eps", _set(("ducted", "hover", "tol"), 1e-16), "ducted.hover.tol"),
    ("bounds-reversed", _set(("vertigo", "aero", "chord", "bounds"), [0.58, 0.15]), "vertigo.aero.chord.bounds"),
    ("guess-outside-bounds", _set(("vertigo", "propulsion", "k_N", "value"), 5.0), "vertigo.propulsion.k_N"),
    ("duct-range-reversed", _set(("ducted", "hover", "theta_duct_min"),
                                 {"value": 130.0, "unit": "degree", "source": "assumed"}), "theta_duct_min"),
    ("fit-speed-outside", _set(("vertigo", "dynamics", "fit_speed"), 20.0), "vertigo.dynamics.fit_speed"),
    ("switch-above-start", _set(("vertigo", "simulate", "V_switch"), 14.0), "vertigo.simulate.V_switch"),
    ("eta-not-increasing", _set(("ducted", "bemt", "eta_fan", 1, "V"), 5.0), "ducted.bemt.eta_fan"),
    ("wrong-type", _set(("vertigo", "trim", "max_iter"), "many"), "vertigo.trim.max_iter"),
    ("bad-enum", _set(("vertigo", "aero", "lift_law"), "polhamos"), "did you mean 'polhamus'"),
    ("bad-source", _set(("vertigo", "params", "g", "source"), "guess"), "vertigo.params.g.source"),
    ("negative-mass", _set(("vertigo", "params", "mass", "value"), -1.6), "vertigo.params.mass.value"),
    ("path-escape", _set(("ducted", "data", "table1"), "data/../../outside/x.csv"), "ducted.data.table1"),
    ("path-absolute", _set(("ducted", "data", "table2"), "/etc/passwd.csv"), "ducted.data.table2"),
    ("path-unlisted", _set(("ducted", "data", "table3"), "data/ducted/new_table.csv"), "ducted.data.table3"),
    ("generic-path-escape", _set(("generic_vehicles",), {"toy": {**GENERIC, "file": "data/../x.csv"}}),
     "generic_vehicles.toy.file"),
    ("generic-unknown-key", _set(("generic_vehicles",), {"toy": {**GENERIC, "lqrr": {}}}), "did you mean 'lqr'"),
    ("generic-bad-name", _set(("generic_vehicles",), {"to-y": GENERIC}), "generic_vehicles"),
    ("q-weight-negative", _set(("vertigo", "lqr", "Q_diag", "u"), -1.0), "vertigo.lqr.Q_diag.u"),
    ("top-level-list", lambda c: c.clear() or c.update({"vehicles": "vertigo"}), "vehicles"),
]


def test_at_least_40_mutations():
    assert len(MUTATIONS) >= 40 and len({m[0] for m in MUTATIONS}) == len(MUTATIONS)


def test_default_config_passes_unchanged(cfg):
    checked, notes = cc.check_config(cfg, SCHEMA, RESOURCES)
    assert notes == [] and checked == {**cfg, "report": {**cfg["report"]}}


@pytest.mark.parametrize("name, mutate, expected", MUTATIONS, ids=[m[0] for m in MUTATIONS])
def test_mutation_refused_in_one_line_naming_the_key(cfg, name, mutate, expected):
    bad = copy.deepcopy(cfg)
    mutate(bad)
    with pytest.raises(cc.ConfigError) as info:
        cc.check_config(bad, SCHEMA, RESOURCES)
    msg = str(info.value)
    assert "\n" not in msg and "Traceback" not in msg
    assert expected in msg, msg
    assert msg.startswith("config ")


def test_schema_is_closed_at_every_level():
    assert cc.open_objects(SCHEMA) == []
    assert SCHEMA.get("additionalProperties") is False


def test_every_tagged_parameter_of_the_default_config_has_a_declared_unit(cfg):
    missing = [cc._key(p) for p, node in cc._walk(cfg) if cc._is_tagged(node) and "unit" in node
               and cc.unit_of_key(p) is None]
    assert missing == []


def test_compatible_unit_is_converted_and_recorded(cfg):
    cfg["vertigo"]["params"]["mass"] = {"value": 3.5, "unit": "lb", "source": "paper", "ref": "x"}
    cfg["ducted"]["hover"]["theta_duct_max"] = {"value": math.pi / 2, "unit": "rad", "source": "assumed"}
    cfg["vertigo"]["aero"]["paper"]["Kp"] = {"value": 2.6 / 57.29577951308232, "unit": "degree-1",
                                             "source": "paper"}
    checked, notes = cc.check_config(cfg, SCHEMA, RESOURCES)
    m = checked["vertigo"]["params"]["mass"]
    assert m["unit"] == "kg" and m["value"] == pytest.approx(3.5 * 0.45359237)
    assert "converted_from" not in m and any("mass: 3.5 lb converted to" in n for n in notes)  # a NOTE only
    assert checked["ducted"]["hover"]["theta_duct_max"]["value"] == pytest.approx(90.0)
    assert checked["vertigo"]["aero"]["paper"]["Kp"]["value"] == pytest.approx(2.6)
    assert len(notes) == 3 and all("converted to" in n for n in notes)
    assert cfg["vertigo"]["params"]["mass"]["value"] == 3.5      # the input is not modified


def test_identified_bounds_are_converted_with_the_value(cfg):
    cfg["ducted"]["hover"]["mass"] = {"value": 9000.0, "unit": "g", "source": "identified",
                                      "bounds": [500.0, 100000.0]}
    checked, _ = cc.check_config(cfg, SCHEMA, RESOURCES)
    assert checked["ducted"]["hover"]["mass"]["bounds"] == pytest.approx([0.5, 100.0])


def test_pint_not_imported_for_the_default_config():
    import subprocess
    import sys
    code = ("import sys, json, yaml; from vtolstudy import configcheck as cc; "
            f"cfg = cc.load_yaml(open({str(ROOT / 'config/config.yaml')!r}).read()); "
            f"cc.check_config(cfg, yaml.safe_load(open({str(ROOT / 'workflow/schemas/config.schema.yaml')!r})));"
            "print('pint' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


@pytest.mark.parametrize("text, expected", [
    ("vehicles: [vertigo]\nvertigo:\n  trim: {V_step: 0.2}\n  trim: {V_step: 0.5}\n",
     "line 4 column 3: duplicate key 'trim' (first given at line 3)"),
    ("a: 1\na: 2\n", "line 2 column 1: duplicate key 'a'"),
    ("vehicles: [vertigo\nvertigo: {}\n", "line 2 column"),
    ("vertigo:\n  params:\n    mass: {value: 1.6, unit: kg\n  g: 1\n", "YAML syntax error"),
    ("vertigo:\n\tparams: 1\n", "line 2 column 1"),
    ("- a\n- b\n", "top level must be a mapping"),
])
def test_yaml_faults_name_line_and_column(text, expected):
    with pytest.raises(cc.ConfigError) as info:
        cc.load_yaml(text, "config/config.yaml")
    msg = str(info.value)
    assert expected in msg and "\n" not in msg and msg.startswith("config/config.yaml")


def test_duplicate_key_in_the_real_config_is_found():
    text = CONFIG_TEXT.replace("  trim:\n", "  trim:\n    tol: 1.0e-8\n", 1)
    with pytest.raises(cc.ConfigError, match="duplicate key 'tol'"):
        cc.load_yaml(text)


def test_generic_vehicle_listed_in_vehicles_is_accepted(cfg):
    cfg["generic_vehicles"] = {"toy": GENERIC}
    cfg["vehicles"] = ["vertigo", "ducted", "toy"]
    cc.check_config(cfg, SCHEMA, RESOURCES)


def test_generic_vehicle_keeps_its_own_unit_system(cfg):
    """A vehicle given in ft/s keeps ft s-1 (its table is in ft/s); a wrong dimension is still refused."""
    entry = {**GENERIC, "kind": "derivatives",
             "mass": {"value": 10.0, "unit": "slug", "source": "paper"},
             "Iy": {"value": 100.0, "unit": "slug ft2", "source": "paper"},
             "u_trim": {"value": 200.0, "unit": "ft s-1", "source": "paper"},
             "w_trim": {"value": 0.0, "unit": "ft s-1", "source": "paper"},
             "g": {"value": 32.174, "unit": "ft s-2", "source": "paper"}}
    cfg["generic_vehicles"] = {"jet": entry}
    checked, notes = cc.check_config(cfg, SCHEMA, RESOURCES)
    assert checked["generic_vehicles"]["jet"]["u_trim"]["unit"] == "ft s-1" and notes == []
    cfg["generic_vehicles"]["jet"]["u_trim"]["unit"] = "ft"
    with pytest.raises(cc.ConfigError, match="generic_vehicles.jet.u_trim.unit"):
        cc.check_config(cfg, SCHEMA, RESOURCES)


def test_schema_defaults_are_filled(cfg):
    del cfg["report"]["optional_artifacts"]
    checked, _ = cc.check_config(cfg, SCHEMA, RESOURCES)
    assert checked["report"]["optional_artifacts"] == []
