"""The report (report/build.py, figures, template) on synthetic artifacts in tmp_path."""
import base64
import hashlib
import re

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from report import build as build_mod
from report import figures, style
from vtolstudy.claims import verdict as V

#: the same synthetic figures are drawn once per session, not once per test (tests/workflow/conftest.py)
pytestmark = pytest.mark.usefixtures("figures_drawn_once")

VERTIGO = ["aero", "propulsion", "trim", "identified", "linear", "modes", "lqr", "sim_transition"]
DUCTED = ["bemt", "trim_hover", "linear", "modes", "lqr", "audit", "sim_pitch_pulse"]
EXPECTED = [f"vertigo/{n}" for n in VERTIGO] + [f"ducted/{n}" for n in DUCTED]
OPTIONAL = ["vertigo/sim_transition", "ducted/audit", "ducted/sim_pitch_pulse"]


def _v(dims, x, units, long):
    return (dims, np.asarray(x, dtype=float), {"units": units, "long_name": long})


def _modes(dim, s, units, shift):
    """Two complex pairs whose real parts move with the sweep (hand-made)."""
    n = len(s)
    re_ = np.stack([shift + 0.05 * s, shift + 0.05 * s, -2.0 - 0.1 * s, -2.0 - 0.1 * s], axis=1)
    im_ = np.stack([0.5 + 0 * s, -0.5 + 0 * s, 3.0 + 0.1 * s, -3.0 - 0.1 * s], axis=1)
    wn = np.hypot(re_, im_)
    with np.errstate(divide="ignore"):
        t2 = np.log(2) / re_
    return xr.Dataset(
        {"eig_real": _v((dim, "mode"), re_, "rad s-1", "real part"),
         "eig_imag": _v((dim, "mode"), im_, "rad s-1", "imaginary part"),
         "wn": _v((dim, "mode"), wn, "rad s-1", "natural frequency"),
         "zeta": _v((dim, "mode"), -re_ / wn, "1", "damping ratio"),
         "period": _v((dim, "mode"), 2 * np.pi / np.abs(im_), "s", "period"),
         "t_double_half": _v((dim, "mode"), t2, "s", "time to double (+) or half (-)"),
         "label": ((dim, "mode"), np.array([["phugoid", "phugoid", "short period", "short period"]] * n))},
        coords={dim: (dim, np.asarray(s, float), {"units": units, "long_name": dim}), "mode": np.arange(4)})


def synthetic_artifacts():
    """Small hand-made datasets following the artifact contracts of docs/architecture.md."""
    a = np.linspace(0.0, 30.0, 31)
    ar = np.radians(a)
    CL = np.stack([2.6 * np.sin(ar) * np.cos(ar) ** 2 + 1.25 * np.sin(ar) ** 2 * np.cos(ar),
                   2.4 * np.sin(ar) * np.cos(ar) ** 2 + 1.4 * np.sin(ar) ** 2 * np.cos(ar)])
    CD = 0.054 + 0.29 * CL ** 2
    ea = np.arange(0.0, 30.0, 3.0)
    coefs = ["Kp", "Kv", "CD0", "Ki", "chord"]
    aero = xr.Dataset(
        {"value": (("set", "coefficient"), [[2.6, 1.25, 0.054, 0.29, 0.41], [2.4, 1.4, 0.03, 0.3, 0.41]],
                   {"units": "1", "long_name": "coefficient value"}),
         "stderr": (("set", "coefficient"), [[0.05, 0.005, 0.0005, 0.005, 0.02], [0.1, 0.1, 0.002, 0.01, 0.02]],
                    {"units": "1", "long_name": "standard error"}),
         "CL": _v(("set", "alpha"), CL, "1", "lift coefficient"),
         "CL_linear": _v(("set", "alpha"), np.stack([2.6 * ar, 2.4 * ar]), "1", "linear lift law"),
         "CD": _v(("set", "alpha"), CD, "1", "drag coefficient"),
         "LD": _v(("set", "alpha"), CL / CD, "1", "lift-to-drag ratio"),
         "Cm_cg": _v(("set", "alpha"), -0.1 * (CL - 0.8), "1", "pitching moment at the CG"),
         "ext_alpha_CL": _v(("ext_cl_point",), ea, "degree", "digitized alpha (lift)"),
         "ext_CL": _v(("ext_cl_point",), np.interp(ea, a, CL[1]) + 0.01, "1", "digitized CL"),
         "ext_alpha_CD": _v(("ext_cd_point",), ea[1:] + 0.5, "degree", "digitized alpha (drag)"),
         "ext_CD": _v(("ext_cd_point",), np.interp(ea[1:] + 0.5, a, CD[1]), "1", "digitized CD")},
        coords={"set": ["paper", "external"], "coefficient": coefs,
                "alpha": ("alpha", a, {"units": "degree", "long_name": "angle of attack"})},
        attrs={"selected_set": "paper"})
    prop = xr.Dataset({"k_N": ((), 0.8, {"units": "1", "long_name": "normal-force factor"}),
                       "k_N_stderr": ((), 0.05, {"units": "1", "long_name": "std error"}),
                       "eta": ((), 0.55, {"units": "1", "long_name": "propulsive efficiency"}),
                       "eta_stderr": ((), 0.01, {"units": "1", "long_name": "std error"})})
    V_ = np.linspace(0.1, 13.0, 14)
    alpha = 90.0 - 6.0 * V_
    conv = np.ones(V_.size, bool)
    conv[3] = False
    trim = xr.Dataset(
        {"alpha": _v("V", alpha, "degree", "angle of attack"),
         "alpha_w": _v("V", 20 * np.sin(np.radians(alpha)), "degree", "effective wing AoA"),
         "delta_m": _v("V", 10 * np.cos(V_ / 3), "degree", "elevon"),
         "V_R": _v("V", 10 + 0.2 * (V_ - 4.5) ** 2, "m s-1", "slipstream velocity"),
         "power": _v("V", 170 - 10 * V_ + 0.6 * V_ ** 2, "W", "electrical power"),
         "thrust": _v("V", 16 - V_, "N", "thrust"),
         "N_p": _v("V", np.sin(V_ / 4), "N", "normal force"),
         "converged": ("V", conv, {"units": "1", "long_name": "converged"})},
        coords={"V": ("V", V_, {"units": "m s-1", "long_name": "airspeed"})})
    ident = xr.Dataset({"Iy": ((), 0.031, {"units": "kg m2", "long_name": "pitch inertia"}),
                        "Iy_stderr": ((), 0.002, {"units": "kg m2", "long_name": "std error"}),
                        "Cm_q": ((), -4.2, {"units": "rad-1", "long_name": "pitch damping"})})
    st = ["u", "w", "q", "theta"]
    lin = xr.Dataset({"A": (("V", "state", "state_in"), np.zeros((V_.size, 4, 4)))},
                     coords={"V": V_, "state": st, "state_in": st})
    modes_v = _modes("V", V_, "m s-1", 0.3)
    lqr_v = xr.Dataset({"cl_eig_real": _v(("V", "mode"), -np.abs(modes_v["eig_real"].values) - 0.5, "rad s-1", "re"),
                        "cl_eig_imag": _v(("V", "mode"), modes_v["eig_imag"].values, "rad s-1", "im")},
                       coords={"V": modes_v["V"], "mode": np.arange(4)})
    t = np.linspace(0, 20, 201)
    sim = xr.Dataset({"airspeed": _v("time", np.clip(t * 0.6, 0, 12), "m s-1", "airspeed"),
                      "theta": _v("time", 90 - 4 * t, "degree", "pitch"),
                      "altitude": _v("time", 10 + 0.01 * np.sin(t), "m", "altitude"),
                      "controller_mode": ("time", (t > 10).astype(np.int32), {"units": "1", "long_name": "mode"})},
                     coords={"time": ("time", t, {"units": "s", "long_name": "time"})})
    rpm_f, rpm_d, Vax = np.linspace(2000, 9000, 15), np.linspace(5000, 30000, 11), np.array([0.0, 5.0, 10.0])
    bemt = xr.Dataset({"T_fan": _v(("V_axial", "rpm_fan"), 1e-6 * rpm_f[None, :] ** 2 * (1 - 0.03 * Vax[:, None]),
                                   "N", "lift fan thrust"),
                       "T_duct": _v(("V_axial", "rpm_duct"), 3e-8 * rpm_d[None, :] ** 2 * (1 - 0.02 * Vax[:, None]),
                                    "N", "thrust duct thrust"),
                       "eta_fan": _v(("V_axial",), [1.12, 1.1, 1.05], "1", "lip factor")},
                      coords={"rpm_fan": ("rpm_fan", rpm_f, {"units": "rpm", "long_name": "lift-fan rotor speed"}),
                              "rpm_duct": ("rpm_duct", rpm_d, {"units": "rpm", "long_name": "duct rotor speed"}),
                              "V_axial": ("V_axial", Vax, {"units": "m s-1", "long_name": "axial speed"})})
    th = np.linspace(-5, 10, 16)
    hover = xr.Dataset({"T_fan": _v("theta", 72 - 0.1 * th ** 2, "N", "fan thrust"),
                        "T_duct": _v("theta", 18.7 + 0.5 * th, "N", "duct thrust"),
                        "theta_duct": _v("theta", 90 - 2 * th, "degree", "duct deflection"),
                        "mass": ((), 9.3, {"units": "kg", "long_name": "mass implied by the hover balance"}),
                        "mass_stderr": ((), 0.1, {"units": "kg", "long_name": "std error"}),
                        "ratio": ((), 0.26, {"units": "1", "long_name": "l_fan / l_duct"})},
                       coords={"theta": ("theta", th, {"units": "degree", "long_name": "pitch"})})
    modes_d = _modes("theta", th, "degree", -0.1)
    lqr_d = xr.Dataset({"cl_eig_real": _v(("theta", "mode"), -np.abs(modes_d["eig_real"].values) - 1, "rad s-1", "re"),
                        "cl_eig_imag": _v(("theta", "mode"), modes_d["eig_imag"].values, "rad s-1", "im")},
                       coords={"theta": modes_d["theta"], "mode": np.arange(4)})
    audit = xr.Dataset({"weight_implied": ((), 91.0, {"units": "N", "long_name": "T_fan + T_duct at hover"})})
    pulse = xr.Dataset({"theta": _v("time", 2 * np.exp(-t / 3) * np.cos(t), "degree", "pitch")},
                       coords={"time": ("time", t, {"units": "s", "long_name": "time"})})
    return {
        "vertigo/aero": aero, "vertigo/propulsion": prop, "vertigo/trim": trim, "vertigo/identified": ident,
        "vertigo/linear": lin, "vertigo/modes": modes_v, "vertigo/lqr": lqr_v, "vertigo/sim_transition": sim,
        "ducted/bemt": bemt, "ducted/trim_hover": hover, "ducted/linear": lin.rename(V="theta"),
        "ducted/modes": modes_d, "ducted/lqr": lqr_d, "ducted/audit": audit, "ducted/sim_pitch_pulse": pulse,
    }


def synthetic_validation():
    c = pd.DataFrame([
        ("V001-P-HOVER", "001_bd6a073d72f04a84.txt", "sec. 3.2", "hover power", "V = 0", 170.0, "W", "calibration", 10, "r", ""),
        ("V001-DM-MAX", "001_bd6a073d72f04a84.txt", "sec. 5.0", "max elevon", "transition", 14.0, "degree", "validation", 2, "r", ""),
        ("V001-VR-MIN", "001_bd6a073d72f04a84.txt", "sec. 5.0", "min V_R speed", "", 4.5, "m s-1", "validation", 0.5, "r", ""),
        ("V001-CL-DAMP", "001_bd6a073d72f04a84.txt", "sec. 8.0", "closed-loop damping", "", 0.5, "1", "validation", 0.1, "r", "Fig. 26 not in text"),
        ("D000-HOVER-SUM", "000_27c1057f1b7fbc65.txt", "Balance and Stability Analysis", "T_fan + T_duct", "θ = 0", 91.0, "N", "audit", 0.5, "r", ""),
        ("D000-T3-TFAN2", "000_27c1057f1b7fbc65.txt", "Table 3", "T_fan", "V = 2 m/s", 65.2, "N", "validation", 1, "r", ""),
        ("V001-STRUCT", "001_bd6a073d72f04a84.txt", "sec. 5.0", "trim converged", "", 1.0, "1", "validation", 0, "B", ""),
        ("V001-EIG13-3RE", "001_bd6a073d72f04a84.txt", "sec. 7.0", "pair at 13 m/s: real part", "", -2.0, "rad s-1",
         "calibration", 0.05, "r", ""),
        ("V001-EIG13-3IM", "001_bd6a073d72f04a84.txt", "sec. 7.0", "pair at 13 m/s: imaginary part", "", 3.0, "rad s-1",
         "calibration", 0.05, "r", ""),
    ], columns=[c for c in V.CLAIM_COLUMNS if c not in ("kind", "figure", "figure_panel", "figure_x")])
    c["kind"] = ["quantitative"] * 6 + ["structural"] + ["quantitative"] * 2
    # where the figures show them: a point (power at 0.1 m/s), a level without abscissa (max
    # elevon), a place on the abscissa (speed of the V_R minimum), a root (re/im pair), a true/false row
    c["figure"] = ["vertigo-trim", "vertigo-trim", "vertigo-trim", "", "", "", "vertigo-trim",
                   "vertigo-poles", "vertigo-poles"]
    c["figure_panel"] = ["power", "delta_m", "V_R", "", "", "", "alpha", "eig_13", "eig_13"]
    c["figure_x"] = [0.1, np.nan, 4.5, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan]
    c = c[list(V.CLAIM_COLUMNS)]
    ex = {
        "V001-P-HOVER": lambda a: (float(a["vertigo/trim"]["power"][0]), "eta fitted"),
        "V001-DM-MAX": lambda a: (float(abs(a["vertigo/trim"]["delta_m"]).max()), ""),
        "V001-VR-MIN": lambda a: (float(a["vertigo/trim"]["V"][int(np.argmin(a["vertigo/trim"]["V_R"].values))]), ""),
        "V001-CL-DAMP": lambda a: (None, "model limitation: the paper's Fig. 26 values are not in the text"),
        "D000-HOVER-SUM": lambda a: (float(a["ducted/audit"]["weight_implied"]), "72.3 + 18.7"),
        "D000-T3-TFAN2": lambda a: (float(a["ducted/trim_hover"]["T_fan"][0]), "hover model only"),
        "V001-STRUCT": lambda a: (1.0, "true by the solver tolerance"),
        "V001-EIG13-3RE": lambda a: (float(a["vertigo/modes"]["eig_real"].isel(V=-1, mode=2)), "Iy fitted"),
        "V001-EIG13-3IM": lambda a: (float(a["vertigo/modes"]["eig_imag"].isel(V=-1, mode=2)), "Iy fitted"),
    }
    arts = synthetic_artifacts()
    got = V.run_extractors(ex, arts)
    vehicle_of = {cid: ("vertigo" if cid.startswith("V") else "ducted") for cid in c["claim_id"]}
    return V.join(c, got, vehicle_of=vehicle_of)


CONFIG = {
    "vehicles": ["vertigo", "ducted"],
    "vertigo": {"params": {"mass": {"value": 1.6, "unit": "kg", "source": "paper", "ref": "001 sec. 1.0"},
                           "rho": {"value": 1.225, "unit": "kg m-3", "source": "assumed", "note": "ISA sea level"}},
                "propulsion": {"eta": {"value": 0.5, "unit": "1", "source": "identified", "bounds": [0.05, 1.0],
                                       "note": "initial guess"}}},
    "ducted": {"wing": {"CLa": {"value": 4.0, "unit": "rad-1", "source": "external", "note": "thin airfoil"}}},
    "report": {"title": "synthetic report"},
}
ERRATA = {"ducted": pd.DataFrame([("E-D1", "000_27c1057f1b7fbc65.txt", "Balance and Stability Analysis", "T l", "T l sin", "units", "")],
                                 columns=list(V.ERRATA_COLUMNS))}
PROV = {"git_commit": "abc123", "built_utc": "2025-01-01 00:00:00",
        "data_check": {"resources": [{"path": "data/x.csv", "expected_sha256": "e" * 64, "actual_sha256": "e" * 64,
                                      "hash_ok": True, "schema_ok": True}]},
        "input_sha256": {"results/validation.csv": "f" * 64},
        "versions": {"numpy": "2.0"}, "benchmarks": []}


def make(tmp_path, artifacts=None, pdf=True, **kw):
    arts = synthetic_artifacts() if artifacts is None else artifacts
    out_html, out_pdf = tmp_path / "report.html", tmp_path / "report.pdf"
    ctx = build_mod.build_report(arts, synthetic_validation(), CONFIG, PROV, out_html,
                                 out_pdf if pdf else None, optional=kw.pop("optional", OPTIONAL),
                                 expected=kw.pop("expected", EXPECTED), errata=ERRATA, **kw)
    return ctx, out_html, out_pdf


@pytest.fixture(scope="module")
def full_report(tmp_path_factory):
    """The report of the synthetic artifacts, HTML and PDF, built once for this module."""
    return make(tmp_path_factory.mktemp("report"))


# ----------------------------------------------------------------- tests
def test_full_report_html_is_self_contained(full_report):
    ctx, html_path, pdf_path = full_report
    html = html_path.read_text()
    assert pdf_path.exists()
    # every figure embedded as a PNG data URI, nothing fetched from elsewhere
    imgs = re.findall(r'<img src="([^"]+)"', html)
    assert len(imgs) == 10
    assert all(s.startswith("data:image/png;base64,") for s in imgs)
    assert base64.b64decode(imgs[0].split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    assert not re.search(r'(src|href)="(https?:|file:|//)', html)
    assert "<link" not in html
    # one table row per claim, with an anchor, and a citation naming the seed and the location
    val = synthetic_validation()
    assert len(re.findall(r'<tr id="claim-[^"]+" class="claim-row', html)) == len(val)
    assert 'href="#loc-vertigo-001-sec-5-0"' in html and 'id="loc-vertigo-001-sec-5-0"' in html
    assert ">001 sec. 5.0</a>" in html and "001_bd6a073d72f04a84.txt" in html
    # misses highlighted
    assert 'class="claim-row status-nr" data-claim-id="V001-CL-DAMP"' in html
    assert 'data-claim-id="V001-P-HOVER" data-status="fitted, met"' in html
    assert 'data-claim-id="V001-EIG13-3RE" data-status="fitted, missed"' in html
    # summary counts the held-out claims only
    s = {x["vehicle"]: x for x in ctx["sections"]}
    assert s["vertigo"]["counts"]["headline"]["n"] == 3          # the structural claim is not counted
    assert s["vertigo"]["counts"]["structural_set_aside"] == 1
    assert s["vertigo"]["counts"]["roles"]["calibration"]["fitted, met"] == 1
    assert "of 3 held-out" in html
    # the headline in the HTML is summary()'s sentence and equals the counts of the validation table
    for veh in ("vertigo", "ducted"):
        rows = val[val["vehicle"] == veh]
        held = rows[(rows["role"] == "validation") & (rows["kind"] != "structural")]
        text = s[veh]["counts"]["text"]
        m = re.search(rf'id="{veh}-headline">([^<]+)<', html)
        assert m and m.group(1).strip() == text
        assert text.startswith(f"{int((held['status'] == 'pass').sum())} of {len(held)} held-out")
        assert f"{int((held['status'] == 'fail').sum())} fail" in text
    # the claims table can be filtered by paper, stage, role (audit among them), kind and status
    assert [f["key"] for f in ctx["filters"]] == ["paper", "stage", "role", "kind", "status"]
    assert {"audit", "calibration", "validation"} <= set(ctx["filters"][2]["values"])
    assert 'data-role="audit"' in html and "D000-HOVER-SUM" in html
    # errata, assumptions, identified values, provenance
    assert "E-D1" in html
    assert "vertigo.params.rho" in html and "ducted.wing.CLa" in html and "vertigo.params.mass" not in html
    names = {(r["artifact"], r["name"]) for r in ctx["identified"]}
    assert {("vertigo/propulsion", "k_N"), ("vertigo/propulsion", "eta"), ("vertigo/aero", "chord"),
            ("vertigo/identified", "Iy"), ("vertigo/identified", "Cm_q"), ("ducted/trim_hover", "mass"),
            ("ducted/trim_hover", "ratio")} <= names
    assert ctx["prov"]["config_sha256"] in html and "abc123" in html and "data/x.csv" in html
    # figures are grouped per vehicle with captions
    assert 'id="fig-vertigo-modes"' in html and 'id="fig-ducted-trim_hover"' in html
    assert 'id="fig-vertigo-modes-table"' in html
    assert "Figure 1.1. Aerodynamic coefficients." in html and "Figure 2.3. Hover root locus over pitch." in html


def test_config_edit_changes_the_report():
    import copy
    cfg = copy.deepcopy(CONFIG)
    cfg["vehicles"] = []          # no vehicle section: only the provenance and assumptions
    empty = synthetic_validation().iloc[0:0]
    html1 = build_mod.render_html(build_mod.context({}, empty, cfg, PROV, expected=[]))
    cfg["vertigo"]["params"]["rho"]["value"] = 1.2
    html2 = build_mod.render_html(build_mod.context({}, empty, cfg, PROV, expected=[]))
    sha = lambda h: re.search(r"config sha256</th><td class=\"hash\">([0-9a-f]{64})", h).group(1)
    assert sha(html1) != sha(html2)
    assert "value: 1.2\n" in html2 and "value: 1.225" in html1


def test_missing_optional_artifact_is_reported(tmp_path):
    arts = synthetic_artifacts()
    arts["vertigo/sim_transition"] = None
    del arts["ducted/audit"]
    ctx, html_path, _ = make(tmp_path, artifacts=arts, pdf=False)
    html = html_path.read_text()
    assert "Missing optional artifact(s)" in html
    assert "results/vertigo/sim_transition.nc" in html
    assert re.search(r'<figure id="fig-vertigo-sim_transition" class="missing"', html)
    assert "is missing: the optional artifact(s)" in html
    assert "results/ducted/audit.nc</code> is missing" in html
    assert ctx["missing_optional"] == ["ducted/audit", "vertigo/sim_transition"]
    assert len(re.findall(r"<img ", html)) == 9


def test_missing_required_artifact_fails_without_writing(tmp_path):
    arts = synthetic_artifacts()
    del arts["vertigo/trim"]
    (tmp_path / "report.html").write_text("old report")
    with pytest.raises(build_mod.ReportError, match=r"required artifact 'vertigo/trim'.*results/vertigo/trim.nc"):
        make(tmp_path, artifacts=arts)
    assert (tmp_path / "report.html").read_text() == "old report"   # untouched
    assert not (tmp_path / "report.pdf").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.html"]  # no temp file left


def test_failure_while_rendering_leaves_nothing(tmp_path, monkeypatch):
    from report import pdf as pdf_mod

    def boom(html):
        raise RuntimeError("pdf engine failed")
    monkeypatch.setattr(pdf_mod, "render_pdf", boom)
    with pytest.raises(RuntimeError):
        make(tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_load_artifacts_required_and_optional(tmp_path):
    ds = xr.Dataset({"x": ((), 1.0)})
    ds.to_netcdf(tmp_path / "trim.nc", engine="netcdf4")
    paths = {"vertigo/trim": tmp_path / "trim.nc", "vertigo/sim_transition": tmp_path / "absent.nc"}
    got = build_mod.load_artifacts(paths, optional=["vertigo/sim_transition"])
    assert got["vertigo/sim_transition"] is None and float(got["vertigo/trim"]["x"]) == 1.0
    with pytest.raises(build_mod.ReportError, match="vertigo/sim_transition.*absent.nc"):
        build_mod.load_artifacts(paths)
    assert build_mod.artifact_name("results/ducted/trim_hover.nc") == "ducted/trim_hover"


def test_malformed_artifact_is_named(tmp_path):
    arts = synthetic_artifacts()
    arts["vertigo/trim"] = arts["vertigo/trim"].drop_vars("delta_m")
    with pytest.raises(build_mod.ReportError, match="trim.nc.*delta_m"):
        make(tmp_path, artifacts=arts, pdf=False)
    assert list(tmp_path.iterdir()) == []


def test_figures_are_deterministic():
    arts = synthetic_artifacts()
    a = style.png_bytes(figures.trim_figure(arts["vertigo/trim"]))
    b = style.png_bytes(figures.trim_figure(arts["vertigo/trim"]))
    assert hashlib.sha256(a).hexdigest() == hashlib.sha256(b).hexdigest()
    assert b"Software" not in a[:400] and b"matplotlib" not in a


def test_mode_table_at_both_ends():
    m = synthetic_artifacts()["vertigo/modes"]
    rows = figures.mode_table(m)
    assert len(rows) == 8 and rows[0]["sweep"].startswith("V = 0.1") and rows[-1]["sweep"].startswith("V = 13")
    assert rows[0]["eig_real"] == pytest.approx(0.3 + 0.05 * 0.1)
    assert rows[0]["label"] == "phugoid"


def test_findings_from_artifacts():
    arts = synthetic_artifacts()
    a = {k.split("/")[1]: v for k, v in arts.items() if k.startswith("vertigo/")}
    val = synthetic_validation()
    f = build_mod.findings("vertigo", a, val[val["vehicle"] == "vertigo"])
    # by hand (issue 18: the former assertion accepted any count): the counted rows are DM-MAX (pass),
    # VR-MIN (fail) and CL-DAMP (no extractor value: not reproducible); STRUCT is structural, the
    # calibration rows never count; decidable = the 2 computed ones, of which 1 passes
    assert f[0].startswith("1 of 3 held-out claims (quantitative and qualitative, role validation) reproduce "
                           "within tolerance (1 fail, 1 not reproducible); 1 structural claim")
    assert "Of the 2 decidable held-out claims" in f[0] and ", 1 pass; set aside: 1 without data" in f[0]
    assert any("13 of 14 speeds" in x for x in f)                     # one unconverged point
    assert any(x.startswith("Open loop: unstable at every V") for x in f)  # re = 0.3 + 0.05 V > 0
    assert any(x.startswith("Closed loop (LQR): no pole with positive real part") for x in f)


def test_benchmarks_and_data_check(tmp_path):
    p = tmp_path / "vertigo_trim.tsv"
    p.write_text("s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
                 "12.5\t0:00:12\t150.2\t300\t100\t110\t0.1\t0.2\t95.0\t11.9\n")
    rows = build_mod.load_benchmarks([p])
    assert rows[0]["rule"] == "vertigo_trim" and rows[0]["s"] == 12.5 and rows[0]["finished_utc"]
    assert build_mod.data_check_rows({"resources": [{"path": "b", "expected_sha256": "1", "actual_sha256": "1",
                                                      "hash_ok": True}]})[0]["hash_ok"] is True


def test_pdf_is_written_and_paginated(full_report):
    from report import pdf as pdf_mod
    ctx, html_path, pdf_path = full_report
    data = pdf_path.read_bytes()
    assert data[:5] == b"%PDF-"
    printed = build_mod.render_html(ctx, "print")
    assert "<script" not in printed.split("</style>", 1)[1].split("<script>\n  /* Marks", 1)[0]  # no table script
    assert 'id="claims-table"' not in printed and 'class="claims condensed"' in printed
    # the full config is in the HTML (issue 21: a PDF of at most 30 pages); the print names where it is
    assert 'class="config-compact"' not in printed and "The full configuration as run" in printed
    doc = pdf_mod.document(printed)
    assert len(doc.pages) >= 4
    text = []

    def walk(box):
        if hasattr(box, "text") and box.text:
            text.append(box.text)
        for child in getattr(box, "children", []):
            walk(child)
    for page in doc.pages:
        walk(page._page_box)
    joined = " ".join(text)
    for cid in synthetic_validation()["claim_id"]:
        assert cid in joined
    assert "Provenance" in joined
    # images are in the PDF too
    assert data.count(b"/Subtype /Image") >= 10 or data.count(b"/Image") >= 10


# ----------------------------------------------------------------- the workflow script (thin adapter)
class _Files(list):
    """A list of paths with named attributes, like snakemake.input / output."""

    def __init__(self, positional=(), **named):
        items = list(positional)
        for v in named.values():
            items.extend(v if isinstance(v, list) else [v])
        super().__init__(str(x) for x in items)
        for k, v in named.items():
            setattr(self, k, [str(x) for x in v] if isinstance(v, list) else str(v))


class _Params:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def _fake_snakemake(tmp_path, artifacts, optional):
    """The three report jobs' snakemake objects: (figures per vehicle, html, pdf), and the artifact paths."""
    import json
    res = tmp_path / "results"
    paths = []
    for name, ds in sorted(artifacts.items()):
        p = res / f"{name}.nc"
        p.parent.mkdir(parents=True, exist_ok=True)
        ds.to_netcdf(p, engine="netcdf4")
        paths.append(p)
    val = res / "validation.csv"
    synthetic_validation().to_csv(val, index=False)
    check = res / "data_check.json"
    check.write_text(json.dumps(PROV["data_check"]))
    pub = tmp_path / "data/published"
    pub.mkdir(parents=True)
    claims, errata = [], []
    for v in ("vertigo", "ducted"):
        (pub / f"claims_{v}.csv").write_text(",".join(V.CLAIM_COLUMNS) + "\n")
        ERRATA.get(v, pd.DataFrame(columns=list(V.ERRATA_COLUMNS))).to_csv(pub / f"errata_{v}.csv", index=False)
        claims.append(pub / f"claims_{v}.csv")
        errata.append(pub / f"errata_{v}.csv")
    (tmp_path / "benchmarks").mkdir()
    (tmp_path / "benchmarks/validate.tsv").write_text("s\th:m:s\tmax_rss\n1.5\t0:00:01\t100\n")
    manifests = [res / f"report/figures_{v}.json" for v in ("vertigo", "ducted")]
    figs = [_Params(input=_Files(validation=val, artifacts=[p for p in paths if p.parent.name == v]),
                    output=_Files([res / f"report/figures_{v}.json"]), params=_Params(optional=optional),
                    wildcards=_Params(vehicle=v), log=_Files([tmp_path / f"logs/report_figures_{v}.log"]),
                    rule="report_figures") for v in ("vertigo", "ducted")]
    html = _Params(
        input=_Files(validation=val, data_check=check, claims=claims, errata=errata, artifacts=paths,
                     figures=manifests, sections=[]),
        output=_Files(html=tmp_path / "out/report.html", print_html=res / "report/print.html"),
        params=_Params(config=CONFIG, vehicles=["vertigo", "ducted"], optional=optional, title="script test",
                       sections={}, benchmarks=str(tmp_path / "benchmarks"),
                       own_benchmarks=[str(tmp_path / "benchmarks/report_html.tsv")]),
        log=_Files([tmp_path / "logs/report_html.log"]), rule="report_html")
    pdf = _Params(input=_Files(print_html=res / "report/print.html"), output=_Files(pdf=tmp_path / "out/report.pdf"),
                  log=_Files([tmp_path / "logs/report_pdf.log"]), rule="report_pdf")
    return (figs, html, pdf), paths


def _run_script(sm, script="report.py"):
    import runpy
    runpy.run_path(str(build_mod.Path(__file__).resolve().parents[2] / "workflow/scripts" / script),
                   init_globals={"snakemake": sm}, run_name="__snakemake__")


def test_report_scripts_end_to_end(tmp_path):
    """report_figures (per vehicle) -> report_html -> report_pdf, as the rules run them."""
    import json
    arts = {k: v for k, v in synthetic_artifacts().items() if k != "vertigo/sim_transition"}
    (figs, html_sm, pdf_sm), paths = _fake_snakemake(tmp_path, arts, optional=OPTIONAL)
    figs[0].input.artifacts.append(str(tmp_path / "results/vertigo/sim_transition.nc"))   # listed, not produced
    html_sm.input.artifacts.append(str(tmp_path / "results/vertigo/sim_transition.nc"))
    for f in figs:
        _run_script(f, "report_figures.py")
    manifest = json.loads((tmp_path / "results/report/figures_vertigo.json").read_text())
    trim = [f for f in manifest if f["key"] == "trim"][0]
    assert {m["claim_id"] for m in trim["markers"]} == {"V001-P-HOVER", "V001-DM-MAX", "V001-VR-MIN"}
    assert [f["key"] for f in manifest if "missing" in f] == ["tunnel", "lift_law", "schedule_check", "sim_transition"]
    _run_script(html_sm)
    html = (tmp_path / "out/report.html").read_text()
    assert "script test" in html and "results/vertigo/sim_transition.nc" in html and "is missing" in html
    assert "validate" in html and "1.5" in html                        # the benchmark table
    assert "data/published/claims_vertigo.csv" in html                 # input hashes
    assert trim["src"] in html                                         # the figure drawn once, embedded as is
    _run_script(pdf_sm, "report_pdf.py")
    assert (tmp_path / "out/report.pdf").read_bytes()[:5] == b"%PDF-"


def test_report_script_fails_cleanly_without_a_required_artifact(tmp_path, capsys):
    (figs, html_sm, _), paths = _fake_snakemake(tmp_path, synthetic_artifacts(), optional=OPTIONAL)
    for f in figs:
        _run_script(f, "report_figures.py")
    (tmp_path / "results/vertigo/modes.nc").unlink()
    with pytest.raises(SystemExit) as e:
        _run_script(html_sm)
    assert e.value.code == 1
    err = capsys.readouterr().err
    assert "ERROR: required artifact 'vertigo/modes'" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists() or list((tmp_path / "out").iterdir()) == []


# ----------------------------------------------------------------- the paper's values on the figures
def _artists(fig, claim_id):
    """Every artist of ``fig`` drawn for the claim (gid 'claim:<id>')."""
    return [a for ax in fig.axes for a in ax.get_children() if a.get_gid() == f"claim:{claim_id}"]


def _errorbar_data(fig, claim_id):
    """(x, y, yerr) of the claim's error-bar marker, read back from the matplotlib containers."""
    out = []
    for ax in fig.axes:
        for c in ax.containers:
            if c[0] is not None and c[0].get_gid() == f"claim:{claim_id}":
                line, caps, bars = c
                xy = line.get_xydata()
                segs = bars[-1].get_segments() if bars else []
                half = [abs(sg[1][1] - sg[0][1]) / 2 for sg in segs]
                out.append((xy, half))
    return out


def test_marker_sits_at_the_published_value():
    """Each overlay marker is where the claim's published value is (read back from the figure's data)."""
    from report import markers
    val = synthetic_validation()
    arts = synthetic_artifacts()
    ms = markers.claim_markers(val, "vertigo-trim")
    fig = figures.trim_figure(arts["vertigo/trim"], markers=ms)
    drawn = {m.claim_id: m for m in fig.claim_markers}
    row = val.set_index("claim_id").loc["V001-P-HOVER"]
    # the point: at (figure_x, published) with the tolerance as the error bar
    (xy, half), = _errorbar_data(fig, "V001-P-HOVER")
    assert xy.tolist() == [[float(row["figure_x"]), float(row["published"])]]
    assert half == pytest.approx([float(row["tolerance"])])
    assert drawn["V001-P-HOVER"].verdict == markers.verdict_of(row["status"])
    # the level without an abscissa: a horizontal line at the published value
    lines = [a for a in _artists(fig, "V001-DM-MAX") if hasattr(a, "get_ydata")]
    assert lines and all(np.allclose(a.get_ydata(), 14.0) for a in lines)
    assert drawn["V001-DM-MAX"].shape == "hline"
    # the place on the abscissa (speed of the V_R minimum): a vertical line at 4.5 m/s
    lines = [a for a in _artists(fig, "V001-VR-MIN") if hasattr(a, "get_xdata")]
    assert lines and all(np.allclose(a.get_xdata(), 4.5) for a in lines)
    # a true/false claim is listed, not drawn
    assert "V001-STRUCT" not in drawn and [m.claim_id for m in fig.claim_listed] == ["V001-STRUCT"]
    # and the verdict colour follows the status
    line = [c[0] for ax in fig.axes for c in ax.containers if c[0].get_gid() == "claim:V001-P-HOVER"][0]
    from matplotlib.colors import to_hex
    assert to_hex(line.get_color()) == markers.VERDICT_COLORS[drawn["V001-P-HOVER"].verdict].lower()


def test_pole_markers_pair_real_and_imaginary_rows():
    from report import markers
    val = synthetic_validation()
    ms = markers.claim_markers(val, "vertigo-poles")
    assert len(ms) == 1 and ms[0].shape == "pole" and ms[0].claim_ids == ("V001-EIG13-3RE", "V001-EIG13-3IM")
    fig = figures.pole_map_figure(synthetic_artifacts()["vertigo/modes"], markers=ms)
    (xy, half), *_ = _errorbar_data(fig, "V001-EIG13-3")
    assert xy.tolist() == [[-2.0, 3.0], [-2.0, -3.0]]       # the published root and its conjugate
    assert ms[0].verdict == "fail"                           # 'fitted, missed' is drawn as a miss
    assert "V001-EIG13-3RE" in ms[0].tooltip and "-2 + 3i" in ms[0].tooltip


def test_marker_shapes_follow_the_units():
    from report import markers
    m = markers.Marker("X", "power", 10.0, 0.5, "m s-1", "fail", "fail", figure_x=10.0)
    assert markers.shape(m, "m s-1", "W") == "vline"
    m.unit, m.figure_x = "W", float("nan")
    assert markers.shape(m, "m s-1", "W") == "hline"
    m.figure_x = 13.0
    assert markers.shape(m, "m s-1", "W") == "point"
    m.unit = "s"
    assert markers.shape(m, "m s-1", "W") == "listed"
    m.unit, m.quantity = "m", "total altitude variation"
    assert markers.shape(m, "s", "m") == "span"
    m.unit, m.quantity, m.figure_x = "degree", "difference between alpha_w and the pitch", 13.0
    assert markers.shape(m, "m s-1", "degree") == "bracket"
    m.figure_x = float("nan")
    assert markers.shape(m, "m s-1", "degree") == "listed"       # a difference needs its condition
    assert markers.verdict_of("fitted, missed (residual 1, tolerance 0.1)") == "fail"
    assert markers.verdict_of("shown") == "other" and markers.verdict_of("pass") == "pass"


def test_markers_reach_the_html_at_the_published_value(full_report):
    """The HTML's tooltip anchors carry the claim, its published value and tolerance, inside the image."""
    ctx, html_path, _ = full_report
    html = html_path.read_text()
    val = synthetic_validation().set_index("claim_id")
    anchors = re.findall(r'<a class="mk"[^>]*>', html)
    got = {re.search(r'data-claim-id="([^"]+)"', a).group(1): a for a in anchors}
    assert {"V001-P-HOVER", "V001-DM-MAX", "V001-VR-MIN", "V001-EIG13-3"} <= set(got)
    assert html.count('<a href="#fig-vertigo-trim">fig. 1.3</a>') == 4     # the claims table links each to its figure
    a = got["V001-P-HOVER"]
    assert float(re.search(r'data-y="([^"]+)"', a).group(1)) == float(val.loc["V001-P-HOVER", "published"])
    assert float(re.search(r'data-yerr="([^"]+)"', a).group(1)) == float(val.loc["V001-P-HOVER", "tolerance"])
    assert "title=\"1. V001-P-HOVER: hover power = 170" in a
    left = float(re.search(r"left: ([0-9.]+)%", a).group(1))
    top = float(re.search(r"top: ([0-9.]+)%", a).group(1))
    assert 0 < left < 100 and 0 < top < 100
    # and the list under the figure names every claim of the figure with its status
    trim = [f for s in ctx["sections"] for f in s["figures"] if f["id"] == "fig-vertigo-trim"][0]
    assert [m["claim_id"] for m in trim["markers"] + trim["listed"]] == \
        ["V001-P-HOVER", "V001-DM-MAX", "V001-VR-MIN", "V001-STRUCT"]


def test_optional_sections_are_included_when_present(tmp_path, monkeypatch):
    """A helper's section: report/<name>.py (context) + templates/_<name>.html.j2; absent ones skipped."""
    import shutil
    import sys
    import types
    tdir = tmp_path / "templates"
    shutil.copytree(build_mod.TEMPLATES, tdir)
    (tdir / "_demo.html.j2").write_text('<h2>{{ number }}. {{ section.ctx.title }}</h2><p id="demo">{{ section.ctx.n }} rows</p>')
    mod = types.ModuleType("report.demo")
    mod.context = lambda inputs, validation, config: {"title": "Demo section", "n": len(validation),
                                                      "inputs": dict(inputs)}
    monkeypatch.setitem(sys.modules, "report.demo", mod)
    monkeypatch.setattr(build_mod, "TEMPLATES", tdir)
    monkeypatch.setattr(build_mod, "SECTIONS", [("demo", "_demo.html.j2"), ("absent_helper", "_absent.html.j2"),
                                                ("demo", "_demo.html.j2")])
    val = synthetic_validation()
    ctx = build_mod.context({}, val, {**CONFIG, "vehicles": []}, PROV, expected=[], sections={"demo": {"t": "x.csv"}})
    assert [x["name"] for x in ctx["extra_sections"]] == ["demo"]
    assert ctx["extra_sections"][0]["ctx"]["inputs"] == {"t": "x.csv"}
    html = build_mod.render_html(ctx)
    assert f'<p id="demo">{len(val)} rows</p>' in html and "1. Demo section" in html
    assert 'href="#section-demo"' in html
