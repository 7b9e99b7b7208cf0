"""The generic vehicles' report section (report/generic.py, templates/_generic.html.j2), on the
example vehicles of config/generic_example.yaml run through the library."""
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd
import yaml

from report import build, generic
from vtolstudy.linear.lqr import lqr_sweep, weights_from_spec
from vtolstudy.linear.modes import modal_analysis
from vtolstudy.linear.vehicle import generic_linear

ROOT = Path(__file__).resolve().parents[2]


def _artifacts():
    cfg = yaml.safe_load((ROOT / "config/generic_example.yaml").read_text())
    out = {}
    for name, entry in cfg["generic_vehicles"].items():
        lin = generic_linear(name, entry, pd.read_csv(ROOT / entry["file"]))
        out[f"{name}/linear"] = lin
        out[f"{name}/modes"] = modal_analysis(lin["A"])
        if "lqr" in entry:
            Q, R = weights_from_spec(entry["lqr"], [str(s) for s in lin["state"].values],
                                     [str(s) for s in lin["input"].values])
            out[f"{name}/lqr"] = lqr_sweep(lin, Q, R)
    return cfg, out


def _render(sections):
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(ROOT / "report/templates")), autoescape=True,
                             undefined=jinja2.StrictUndefined)     # as report/build.py renders
    return env.get_template("_generic.html.j2").render(generic=sections)


def test_generic_section_lists_each_listed_vehicle_with_units_modes_and_lqr():
    cfg, art = _artifacts()
    sections = generic.context(art, cfg)
    assert [s["vehicle"] for s in sections] == ["demo", "demo_imperial", "toy_ab"]
    imp = next(s for s in sections if s["vehicle"] == "demo_imperial")
    assert [x["unit"] for x in imp["states"]] == ["ft s-1", "ft s-1", "rad s-1", "rad"]
    demo = next(s for s in sections if s["vehicle"] == "demo")
    assert {r[0 + 1] for r in demo["modes"]["rows"]} == {r[1] for r in imp["modes"]["rows"]}  # same names
    assert demo["lqr"][0]["stability"] == "stable"
    html = _render(sections)
    assert 'id="generic-demo_imperial"' in html and "ft s-1" in html and "data:image/png;base64," in html
    names = set(np.asarray(art["demo/modes"]["mode_name"].values).ravel())
    for n in names:
        assert n in html
    assert "oscillatory" in html          # the stability type stays beside the name


def test_paper_vehicles_are_not_listed_and_unlisted_generic_vehicles_are_left_out():
    cfg, art = _artifacts()
    cfg["vehicles"] = ["vertigo", "ducted", "toy_ab"]
    assert [s["vehicle"] for s in generic.context(art, cfg)] == ["toy_ab"]
    cfg["vehicles"] = ["vertigo", "ducted"]
    assert generic.context(art, cfg) == []
    assert "<section" not in _render([])


def test_missing_generic_artifact_is_said():
    cfg, art = _artifacts()
    del art["toy_ab/modes"]
    sec = next(s for s in generic.context(art, cfg) if s["vehicle"] == "toy_ab")
    assert sec["missing"] == ["results/toy_ab/modes.nc"]
    assert "results/toy_ab/modes.nc" in _render([sec])


def test_generic_section_is_an_optional_section_of_the_report(tmp_path):
    """report/build.py SECTIONS: the section reads the artifact files registered by ducted.smk and
    renders through the same template; no generic vehicle listed -> no section."""
    from report import generic_section
    cfg, art = _artifacts()
    inputs = {"code": "report/generic.py"}
    for name, ds in art.items():
        p = tmp_path / f"{name.replace('/', '_')}.nc"
        ds.to_netcdf(p, engine="netcdf4")
        inputs[name] = str(p)
    ctx = generic_section.context(inputs, None, cfg)
    assert [s["vehicle"] for s in ctx["generic"]] == ["demo", "demo_imperial", "toy_ab"]
    assert ("generic_section", "_generic.html.j2") in build.SECTIONS
    got = build.optional_sections({"generic_section": inputs}, None, cfg)
    assert "generic_section" in [s["name"] for s in got]
    got = [s for s in got if s["name"] == "generic_section"]
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(ROOT / "report/templates")), autoescape=True,
                             undefined=jinja2.StrictUndefined)
    html = env.get_template("_generic.html.j2").render(section=got[0])
    assert 'id="generic-demo_imperial"' in html and "ft s-1" in html
    assert generic_section.context({"code": "report/generic.py"}, None, {**cfg, "vehicles": ["vertigo"]}) is None
