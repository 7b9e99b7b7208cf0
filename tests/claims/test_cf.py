"""vtolstudy.claims.cf: UDUNITS parsing, attribute units, JSON attributes, per-element units, problems()."""
import json

import numpy as np
import xarray as xr

from vtolstudy.claims import cf


def test_udunits_strings_parse_and_free_text_does_not():
    for u in ("1", "m s-1", "rad s-1", "kg m2", "rad-1", "degree", "W", "N m", "%", "m s-2", "degree s-1"):
        assert cf.parsable(u), u
    for u in ("SI", "claim unit", "", "input unit per state unit", "mixed"):
        assert not cf.parsable(u), u


def test_numeric_attributes_get_their_units_and_mixed_ones_a_comment():
    out = cf.attribute_units({"mass": 1.6, "g": 9.81, "title": "x", "max_error_vs_expm": 1e-8, "unknown_x": 2.0})
    assert out == {"mass_units": "kg", "g_units": "m s-2",
                   "max_error_vs_expm_units_comment": cf.ATTRIBUTE_UNITS["max_error_vs_expm"][6:].strip()}
    assert all(u.startswith("mixed:") or cf.parsable(u) for u in cf.ATTRIBUTE_UNITS.values())


def test_python_reprs_become_json_and_plain_text_stays():
    assert json.loads(cf.structured_as_json("{'u': 'm s-1', 'q': 'rad s-1'}")) == {"u": "m s-1", "q": "rad s-1"}
    assert json.loads(cf.structured_as_json("[('elevon_lift', True)]")) == [["elevon_lift", True]]
    assert cf.structured_as_json("(a) remark") == "(a) remark"
    assert cf.structured_as_json('{"a": 1}') == '{"a": 1}'


def test_split_units_moves_only_descriptions():
    assert cf.split_units({"units": "unit of input per unit of state"}) == {
        "units_comment": "unit of input per unit of state"}
    assert cf.split_units({"units": "m s-1"}) == {"units": "m s-1"}
    assert cf.split_units({"units": "m/ss"}) == {"units": "m/ss"}        # a typo stays and is reported


def _good():
    return xr.Dataset(
        {"v": ("claim", [1.0, 2.0], {"units_variable": "claim_unit"}),
         "A": (("claim", "col"), np.eye(2), {"units_comment": "row unit per column unit"}),
         "x": ("V", [0.0, 1.0, 2.0], {"units": "m"})},
        coords={"V": ("V", [1.0, 2.0, 3.0], {"units": "m s-1"}), "claim": ["a", "b"],
                "claim_unit": ("claim", ["W", "degree"])},
        attrs={"mass": 1.6, "mass_units": "kg", "model_options": json.dumps({"a": 1})})


def test_problems_accepts_the_conventions_and_names_each_breach(tmp_path):
    assert cf.problems(_good()) == []
    bad = _good()
    bad["x"].attrs["units"] = "SI"
    bad["claim_unit"].values[1] = "claim unit"
    bad.attrs["rho"] = 1.225
    bad.attrs["model_options"] = "[('a', 1)]"
    bad["y"] = ("V", [1.0, 2.0, 3.0])
    got = cf.problems(bad)
    assert any(p.startswith("x: units 'SI'") for p in got)
    assert any("claim_unit[1]" in p for p in got)
    assert "global rho: numeric attribute without rho_units (vtolstudy.claims.cf.ATTRIBUTE_UNITS)" in got
    assert any(p.startswith("global model_options: structured attribute") for p in got)
    assert any(p.startswith("y: numeric variable without units") for p in got)
    # a coordinate written with xarray's default encoding carries _FillValue; read back, it is caught
    path = tmp_path / "x.nc"
    _good().to_netcdf(path, engine="netcdf4")
    with xr.open_dataset(path, engine="netcdf4") as ds:
        assert "V: coordinate with a _FillValue" in cf.problems(ds)
    _good().to_netcdf(path, engine="netcdf4", encoding={"V": {"_FillValue": None}})
    with xr.open_dataset(path, engine="netcdf4") as ds:
        assert cf.problems(ds) == []
