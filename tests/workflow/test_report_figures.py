"""The report's figures carry no defect of the kinds issue 21 lists (one test per kind), and the
verdict table sorts every counted miss under one cause.  Synthetic artifacts (test_report)."""
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

sys.path.insert(0, str(Path(__file__).parent))   # sibling test modules
from test_report import synthetic_artifacts, synthetic_validation  # noqa: E402

from report import build as build_mod  # noqa: E402
from report import data as D  # noqa: E402
from report import figspecs, figures, style, timefigures, uq, variants, verdicts  # noqa: E402
from vtolstudy.claims import fits as F  # noqa: E402
from vtolstudy.claims import verdict as V  # noqa: E402

#: the same synthetic figures are drawn once per session, not once per test (tests/workflow/conftest.py)
pytestmark = pytest.mark.usefixtures("figures_drawn_once")

#: a unit placeholder naming a coordinate or variable, e.g. "input unit (input_unit)"
PLACEHOLDER = re.compile(r"\(\w+_\w+\)|\binput unit\b")
#: CF-style exponents break across lines in the PDF ("rad s-/1"): the figures write "rad/s", "m/s"
WRAPPING_UNIT = re.compile(r"\b(rad|m) s-1\b")


def texts(fig) -> list[str]:
    out = []
    for ax in fig.axes:
        out += [ax.get_title(), ax.get_xlabel(), ax.get_ylabel()]
        leg = ax.get_legend()
        if leg is not None:
            out += [t.get_text() for t in leg.get_texts()]
    for leg in fig.legends:
        out += [t.get_text() for t in leg.get_texts()]
    return [t for t in out if t]


def has_data(ax) -> bool:
    """Some drawn point of the axes lies inside its limits."""
    x0, x1 = sorted(ax.get_xlim())
    y0, y1 = sorted(ax.get_ylim())
    pts = [np.column_stack([ln.get_xdata(), ln.get_ydata()]).astype(float) for ln in ax.get_lines()
           if len(np.atleast_1d(ln.get_xdata())) > 0]
    pts += [np.asarray(c.get_offsets(), dtype=float) for c in ax.collections if len(c.get_offsets())]
    for p in pts:
        p = p.reshape(-1, 2)
        inside = (p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)
        if inside.any():
            return True
    return bool(ax.patches) and any(np.isfinite(pa.get_width()) for pa in ax.patches if hasattr(pa, "get_width"))


def all_figures():
    """Every figure of both vehicles, drawn from the synthetic artifacts (with the paper's values)."""
    a = synthetic_artifacts()
    val = synthetic_validation()
    out = []
    for vehicle, specs in figspecs.FIGURES.items():
        short = {n.split("/", 1)[1]: ds for n, ds in a.items() if n.startswith(vehicle + "/")}
        short.setdefault("trim_alt", short.get("trim"))
        for spec in specs:
            if any(short.get(n) is None for n in spec.needs):
                continue
            av = {n: short.get(n) for n in (*spec.needs, *spec.uses)}
            from report import markers as M
            marks = M.claim_markers(val, spec.figure_id) if spec.figure_id else []
            fig = spec.draw(av, marks, published={"D000-EXP-PERIOD": 7.0}) if spec.refs else spec.draw(av, marks)
            out.append((f"{vehicle}/{spec.key}", fig))
    return out


@pytest.fixture(scope="module")
def drawn():
    return all_figures()


# ----------------------------------------------------------------- placeholder units
def test_no_placeholder_or_wrapping_units(drawn):
    for name, fig in drawn:
        for t in texts(fig):
            assert not PLACEHOLDER.search(t), f"{name}: placeholder unit in {t!r}"
            assert not WRAPPING_UNIT.search(t), f"{name}: unit {t!r} wraps in print; write rad/s or m/s"


def test_a_unit_placeholder_is_replaced_by_the_coordinate_values():
    t = np.linspace(0, 10, 11)
    ds = xr.Dataset({"theta": (("time",), np.cos(t), {"units": "degree", "long_name": "pitch"}),
                     "control": (("time", "input"), np.zeros((11, 2)),
                                 {"units": "input unit (input_unit)", "long_name": "control deviation"})},
                    coords={"time": ("time", t, {"units": "s"}), "input": ["delta_f", "delta_d"],
                            "input_unit": ("input", ["N", "degree"])})
    assert D.units_of(ds["control"]) == "N, degree"
    assert D.units_of(ds["control"].drop_vars("input_unit")) == "input units"
    assert D.units_of(ds["theta"]) == "degree"
    labels = texts(timefigures.pitch_pulse_figure(ds, period=7.0))
    # issue 30: a variable of several units gets one panel per unit (one spike no longer flattens the rest)
    assert {"control [N]", "control [degree]"} <= set(labels) and not any(PLACEHOLDER.search(x) for x in labels)


# ----------------------------------------------------------------- references to files that are not inputs
def test_figure_sources_are_the_files_read():
    a = synthetic_artifacts()
    short = {n.split("/", 1)[1]: ds for n, ds in a.items() if n.startswith("vertigo/")}
    short["trim_alt"] = short["trim"]
    sources = {n: f"results/vertigo/{n}.nc" for n in short}
    sources["trim_alt"] = "results/vertigo/variants/lift_polhamus/trim.nc"
    man = figspecs.draw_vehicle("vertigo", short, synthetic_validation(), sources=sources)
    lift = [f for f in man if f["key"] == "lift_law"][0]
    assert lift["needs"] == ["results/vertigo/trim.nc", "results/vertigo/variants/lift_polhamus/trim.nc"]
    for f in man:
        if "missing" in f:    # an absent artifact is named as missing, by its path
            assert f["missing"] == [f"results/vertigo/{f['key']}.nc"]
            continue
        assert set(f.get("needs", [])) <= set(sources.values()), f["key"]
        assert "trim_alt" not in f.get("caption", ""), f["key"]


def test_no_cause_cites_a_file_that_is_not_written():
    from vtolstudy.vertigo import extract
    written = {"aero", "propulsion", "trim", "tunnel", "identified", "linear", "modes", "lqr", "schedule_check",
               "sim_transition"}
    for cid, text in extract.CAUSES.items():
        for name in re.findall(r"\b(\w+)\.nc\b|the (\w+) comparison", text):
            n = [x for x in name if x][0]
            assert n in written, f"{cid}: cause cites '{n}', which no rule writes"
        assert "trim_alt" not in text, cid


# ----------------------------------------------------------------- every claim at its own condition and kind
def test_variants_overlay_draws_only_quantitative_trim_claims():
    a = synthetic_artifacts()
    trim = a["vertigo/trim"]
    val = pd.DataFrame({
        "claim_id": ["V001-REG-ALPHA13", "V001-REG-ALPHA4", "V001-VR-MIN-V", "V001-VR-MIN-ALPHA", "V001-AW-MAX",
                     "V001-P-HOVER"],
        "published": [60.0, 1.0, 4.5, 40.0, 20.0, 170.0],
        "kind": ["quantitative", "qualitative", "quantitative", "quantitative", "quantitative", "quantitative"],
        "stage": ["tunnel condition (flaps 0, moment unbalanced)", "tunnel condition (flaps 0, moment unbalanced)",
                  variants.TRIM_STAGE, variants.TRIM_STAGE, variants.TRIM_STAGE, variants.TRIM_STAGE],
        "status": ["fail", "fail", "pass", "fail", "fail", "fitted, met"]})
    assert not variants._drawable(val, "V001-REG-ALPHA13") and not variants._drawable(val, "V001-REG-ALPHA4")
    fig = variants.overlay_figure({"default": trim, "same": trim, "other": trim.assign(alpha=trim["alpha"] + 5)}, val)
    pitch = fig.axes[0]
    marks = [(float(ln.get_xdata()[0]), float(ln.get_ydata()[0]), ln.get_color()) for ln in pitch.get_lines()
             if ln.get_marker() == "D"]
    assert marks == [(4.5, 40.0, variants.VERDICT_COLORS["fail"])]      # only V001-VR-MIN-ALPHA, coloured
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "same (= default: under it)" in labels and "other" in labels   # the hidden line is named


def test_uq_bands_show_every_level_claim_they_name():
    prop_V = np.linspace(0.1, 13, 6)
    rng = np.random.default_rng(0)
    prop = xr.Dataset({v: (("sample", "V"), rng.normal(10, 1, (20, 6))) for v in ("alpha", "alpha_w", "delta_m", "power")}
                      | {"converged": (("sample", "V"), np.ones((20, 6), bool))}, coords={"V": prop_V})
    val = pd.DataFrame({"claim_id": ["V001-AW-MAX"], "published": [20.0], "q025": [9.0], "q50": [10.0],
                        "q975": [11.0], "in_band95": ["False"]})
    fig = uq.trim_bands_figure(prop, None, val)
    aw = fig.axes[1]
    assert any(abs(float(np.atleast_1d(ln.get_ydata())[0]) - 20.0) < 1e-12 for ln in aw.get_lines())
    assert "V001-AW-MAX: model's 95 % band" in [t.get_text() for lg in fig.legends for t in lg.get_texts()]


def test_sobol_titles_are_readable():
    val = pd.DataFrame({"claim_id": ["V001-AW-MAX"], "quantity": ["maximum effective wing angle of attack"]})
    assert uq.output_label("trim:alpha@13") == "trimmed pitch α at V = 13 m/s"
    assert uq.output_label("cl_worst_real") == "closed loop: largest real part over the sweep"
    assert uq.output_label("V001-AW-MAX", val) == "V001-AW-MAX: maximum effective wing angle of attack"


# ----------------------------------------------------------------- captions name the right paper's figure
def test_captions_name_the_right_papers_figure():
    # a caption is a function of the figure's artifacts only (figspecs.draw_vehicle: spec.caption(av)),
    # so the figures are drawn as the report draws them, with the validation table (the session's
    # drawing of them is reused: conftest.py, figures_drawn_once)
    a = synthetic_artifacts()
    caps = {}
    for vehicle in ("vertigo", "ducted"):
        short = {n.split("/", 1)[1]: ds for n, ds in a.items() if n.startswith(vehicle + "/")}
        caps[vehicle] = {f["key"]: f.get("caption", "")
                         for f in figspecs.draw_vehicle(vehicle, short, synthetic_validation())}
    assert "Fig. 25" in caps["vertigo"]["modes"]
    assert not any(re.search(r"Figs?\.? ?(2[0-9]|3[0-3])\b", c) for c in caps["ducted"].values()), caps["ducted"]
    assert "Figs 30-33" in caps["vertigo"]["sim_transition"]


# ----------------------------------------------------------------- no empty panel
def test_no_empty_panel(drawn):
    for name, fig in drawn:
        for ax in fig.axes:
            if ax.get_label() == "<colorbar>":
                continue
            assert has_data(ax), f"{name}: panel '{ax.get_title()}' shows no data"


def test_pole_zoom_holds_poles_even_when_all_are_fast():
    s = np.linspace(0, 10, 5)
    ds = xr.Dataset({"cl_eig_real": (("theta", "mode"), np.tile([-10.0, -10.0, -12.0, -40.0], (5, 1))),
                     "cl_eig_imag": (("theta", "mode"), np.tile([25.0, -25.0, 0.0, 0.0], (5, 1)))},
                    coords={"theta": ("theta", s, {"units": "degree"}), "mode": np.arange(4)})
    fig = figures.pole_map_figure(ds, "lqr.nc", re="cl_eig_real", im="cl_eig_imag")
    assert has_data(fig.axes[1])


def test_transition_is_in_the_papers_panels():
    t = np.linspace(0, 25, 101)
    sim = xr.Dataset({n: ("time", np.sin(t + k), {"units": u, "long_name": n}) for k, (n, u) in enumerate(
        [("airspeed", "m s-1"), ("V_ref", "m s-1"), ("u", "m s-1"), ("w", "m s-1"), ("q", "degree s-1"),
         ("theta", "degree"), ("alpha_w", "degree"), ("alpha", "degree"), ("altitude", "m"), ("delta_m", "degree"),
         ("delta_m_demand", "degree"), ("thrust", "N"), ("delta_x", "W")])}
                     | {"controller_mode": ("time", (t > 13).astype(np.int32), {"units": "1"})},
                     coords={"time": ("time", t, {"units": "s"})}, attrs={"switch_time": 13.0})
    fig = timefigures.transition_figure(sim)
    titles = [ax.get_title() for ax in fig.axes]
    assert len(fig.axes) == 6
    for n in (30, 31, 32, 33):
        assert any(f"Fig. {n}" in x for x in titles), titles
    assert all(has_data(ax) for ax in fig.axes)


def test_aero_models_stay_near_their_fitted_range():
    a = synthetic_artifacts()["vertigo/aero"]
    al = np.linspace(-10, 90, 101)
    big = a.interp(alpha=np.clip(al, 0, 30)).assign_coords(alpha=("alpha", al, {"units": "degree"}))
    big.attrs["external_fit_range_deg"] = "0.0..15.0"
    fig = figures.aero_figure(big)
    for ax in fig.axes:
        assert ax.get_xlim()[1] <= 30.0 + 1e-9
    rows = D.coefficient_table(a.assign(stderr=a["stderr"] * 0 + 1.63e-14))
    assert all(r[s].endswith("± 0") for r in rows for s in ("paper", "external"))


# ----------------------------------------------------------------- the verdict table
def _rows():
    base = dict(paper="001_x.txt", location="s", quantity="q", condition="", unit="deg", tolerance=1.0, vehicle="vertigo",
                stage="trim (equilibrium)", figure="", figure_panel="", figure_x=np.nan, abs_error=np.nan)
    spec = [("A-PASS", "pass", "", None, 0.0), ("A-ERR", "fail", "misses; cause: the printed K (erratum E1)", None, 0.5),
            ("A-CTL", "fail", "cause: the paper's hover controller is not published", "False", 0.3),
            ("A-IN", "fail", "cause: something", "True", 0.2), ("A-OUT", "fail", "cause: the law is ours", "False", 0.9),
            ("A-NOBAND", "fail", "", None, 0.1), ("A-NR", "not reproducible", "no data in the paper", None, np.nan),
            ("A-CAL", "fitted, missed (residual +2, tolerance 1)", "", None, 0.4)]
    rows = []
    for cid, status, note, band, rel in spec:
        rows.append({**base, "claim_id": cid, "status": status, "note": note, "in_band95": band,
                     "q025": 1.0 if band else None, "q975": 2.0 if band else None, "rel_error": rel,
                     "published": 1.0, "reproduced": 1.0 + rel if rel == rel else np.nan,
                     "role": "calibration" if cid == "A-CAL" else "validation", "kind": "quantitative",
                     "disputed_by": "E1" if cid == "A-ERR" else ""})   # the errata table's own data (issue 28)
    return pd.DataFrame(rows)


def test_verdict_table_gives_each_miss_one_cause_and_lists_the_caveats():
    rows = _rows()
    fit = F.fit_record("identify: Iy, Cm_q", {"Iy": (0.03, 0.001), "Cm_q": (-2.3e-21, 0.33)}, at_bound=["Cm_q"],
                       units={"Cm_q": "rad-1"})
    summ = V.summary(rows, fits=[fit])
    t = verdicts.table(rows, summ)
    got = {g["key"]: [c["claim_id"] for c in g["claims"]] for g in t["causes"]}
    assert got == {"no data": ["A-NR"], "erratum": ["A-ERR"], "controller": ["A-CTL"], "input": ["A-IN"],
                   "model form": ["A-OUT"], "no band": ["A-NOBAND"]}   # a miss without a band is not model form
    assert t["n_miss"] == sum(len(v) for v in got.values()) == summ["headline"]["fail"] + \
        summ["headline"]["not reproducible"]
    kinds = [c["kind"] for c in t["caveats"]]
    assert kinds[0] == "parameter at a bound" and "Cm_q at its bound" in t["caveats"][0]["text"]
    assert "±" not in t["caveats"][0]["text"]                  # one-sided at a bound, never a symmetric ± (issue 28)
    assert "missed calibration" in kinds and any("A-CAL" in c["text"] for c in t["caveats"])
    assert [k for k, _, _ in verdicts.CAUSES] == ["no data", "erratum", "controller", "input", "model form", "no band"]


def test_report_shows_the_verdict_table_once_and_numbers_every_section(tmp_path):
    a = synthetic_artifacts()
    val = synthetic_validation()
    from test_report import CONFIG, PROV
    ctx = build_mod.context(a, val, CONFIG, PROV, optional=["vertigo/sim_transition", "ducted/audit",
                                                             "ducted/sim_pitch_pulse"], expected=sorted(a))
    for mode in ("screen", "print"):
        html = build_mod.render_html(ctx, mode)
        for s in ctx["sections"]:
            assert html.count(f'id="{s["vehicle"]}-verdict-table"') == 1
            assert html.count(s["counts"]["text"]) == 1              # the headline once
        h2 = re.findall(r"<h2[^>]*>([^<]*)</h2>", html)
        assert all(re.match(r"\d+\. ", h) for h in h2), h2
        nums = [int(h.split(".")[0]) for h in h2]
        assert nums == list(range(1, len(nums) + 1)), h2
        assert [t["number"] for t in ctx["toc"]] == nums
        order = [t["id"] for t in ctx["toc"]]
        assert order.index("errata") > order.index("ducted") and order.index("claims") > order.index("errata")
        assert " | " not in html.split('id="contents"')[1].split('id="errata"')[0]


def test_a_generic_vehicle_has_no_paper_section():
    """config/generic_example.yaml lists generic vehicles in `vehicles`: they get their own section
    (report/generic_section.py), never an empty numbered paper section ("0 of 0 held-out claims")."""
    from test_report import CONFIG, PROV
    a = synthetic_artifacts()
    cfg = {**CONFIG, "vehicles": ["vertigo", "ducted", "demo"], "generic_vehicles": {"demo": {"file": "x.yaml"}}}
    ctx = build_mod.context(a, synthetic_validation(), cfg, PROV, optional=["vertigo/sim_transition", "ducted/audit",
                                                                             "ducted/sim_pitch_pulse"], expected=sorted(a))
    assert [s["vehicle"] for s in ctx["sections"]] == ["vertigo", "ducted"]
    assert "demo" not in [t["id"] for t in ctx["toc"]]
