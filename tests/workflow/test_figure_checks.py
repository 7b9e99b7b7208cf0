"""Figure defects a test can see (issue 30, item 3): texts overlapping in matplotlib's renderer, the
paper's markers drawn on each other, a marker's number on a data point, a marker outside its axes without a
note at their edge, a caption's stated axis range against the axes, axis labels in the one form, a jump at
t = 0 that flattens the other lines, the Sobol chart's type on paper.  On the synthetic study (always) and on the figures the study drew (results/report/figures_*.json,
when built: .ci/run builds them first)."""
import json
import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from test_report import synthetic_artifacts, synthetic_validation  # noqa: E402

from report import figspecs, style  # noqa: E402

#: the same synthetic figures are drawn once per session, not once per test (tests/workflow/conftest.py)
pytestmark = pytest.mark.usefixtures("figures_drawn_once")

ROOT = Path(__file__).resolve().parents[2]
MANIFESTS = sorted((ROOT / "results" / "report").glob("figures_*.json"))
RANGE = re.compile(r"\((-?\d+(?:\.\d+)?)° to (-?\d+(?:\.\d+)?)°")


def caption_range_problems(fig: dict) -> list[str]:
    """A caption's '(a° to b°' range of the abscissa against the panels' x limits."""
    out = []
    for a, b in RANGE.findall(fig.get("caption", "")):
        a, b = float(a), float(b)
        lims = [x for x, lab in zip(fig["checks"]["xlims"], fig["checks"]["xlabels"]) if "deg" in lab or "°" in lab
                or "alpha" in lab.lower()] or fig["checks"]["xlims"]
        for lo, hi in lims:
            span = (b - a) or 1.0
            if lo > a + 0.05 * span or hi < b - 0.05 * span or hi > b + 0.25 * span:
                out.append(f"{fig['id']}: caption says {a:g}° to {b:g}°, an axis shows {lo:g} to {hi:g}")
    return out


def problems(figs: list[dict]) -> list[str]:
    out = []
    for f in figs:
        if "checks" not in f:
            continue
        out += [f"{f['id']}: texts overlap: {a!r} / {b!r}" for a, b in f["checks"]["text_overlaps"]]
        out += [f"{f['id']}: markers drawn on each other: {a} / {b}" for a, b in f["checks"]["marker_overlaps"]]
        out += [f"{f['id']}: marker number {a!r} printed on {b}" for a, b in f["checks"].get("labels_on_data", [])]
        out += [f"{f['id']}: marker {c} outside its axes, not noted" for c in f["checks"].get("markers_unseen", [])]
        out += [f"{f['id']}: marker {m['number']} ({m['claim_id']}) outside its axes, not noted"
                for m in f.get("markers", []) if m.get("inside") is False and not m.get("off_axis")]
        out += caption_range_problems(f)
    return out


def _vehicle(v):
    arts = {k.split("/", 1)[1]: a for k, a in synthetic_artifacts().items() if k.startswith(v + "/")}
    return figspecs.draw_vehicle(v, arts, synthetic_validation())


@pytest.mark.parametrize("vehicle", ["vertigo", "ducted"])
def test_synthetic_figures_have_no_visible_defect(vehicle):
    assert problems(_vehicle(vehicle)) == []


def test_the_checks_can_fail():
    """Two texts at one place, two markers at one place, a caption wider than its axes: each is seen."""
    from report import markers as M, overlay
    fig, ax = style.figure(1, 1, height=2)
    ax.plot([0, 30], [0, 1])
    ax.set_title("a title")
    ax.text(0.5, 1.02, "a note on the title", transform=ax.transAxes, ha="center", va="bottom")
    ms = [M.Marker(c, "y", v, 0.1, "1", "pass", "pass", figure_x=10.0) for c, v in (("A", 0.5), ("B", 0.502))]
    overlay.draw(ax, ms, "1", "1")
    assert style.overlapping_texts(fig)
    assert style.overlapping_markers(fig) == [("A", "B")]


def test_markers_of_one_value_share_a_label():
    """Two claims with the same published value are one marker whose label names both ("1, 2"), not two
    numbers printed on each other (Fig. 2.3's markers before issue 30)."""
    from report import markers as M, overlay
    fig, ax = style.figure(1, 1, height=2)
    ax.plot([0, 30], [0, 1])
    ms = [M.Marker(c, "y", 0.5, 0.1, "1", "pass", "pass", figure_x=10.0) for c in ("A", "B")]
    overlay.draw(ax, ms, "1", "1")
    assert style.overlapping_markers(fig) == []
    assert "1, 2" in [t.get_text() for t in ax.texts]
    f = {"id": "x", "caption": "(−10 to 90: no) (-10° to 90°, disk reference)", "checks": figspecs.figure_checks(fig)}
    f["checks"]["xlabels"] = ["alpha [deg]"]
    assert caption_range_problems(f)


def test_axis_labels_one_form():
    assert style.axis_label("airspeed V", "m s-1") == "airspeed V [m/s]"
    assert style.axis_label("C_L", "1") == "C_L"
    assert style.figure_label(6, 2) == "Figure 6.2"


@pytest.mark.skipif(not MANIFESTS, reason="the study's figures are not built (run the study first)")
def test_built_figures_have_no_visible_defect():
    figs = [f for p in MANIFESTS for f in json.loads(p.read_text())]
    if not any("checks" in f for f in figs):
        pytest.skip("figures drawn before the checks were recorded")
    assert problems(figs) == []


def test_every_figure_prints_at_one_scale():
    """One type size on paper: each figure's print width is its drawn width at one scale (report.build)."""
    from report import build
    assert build.FIGURE_DPI == style.DPI
    figs = _vehicle("vertigo")
    widths = {}
    for f in figs:
        if "src" not in f:
            continue
        w_px, _ = build.png_size(f["src"])
        assert (w_px, _) == (f["width"], f["height"])
        css = build.print_size({"mode": "print"}, f["src"])
        mm = float(css.split("width: ", 1)[1].split("mm", 1)[0])
        widths[f["id"]] = mm / (w_px / style.DPI * 25.4)
    assert len(set(round(v, 3) for v in widths.values())) == 1, widths


def test_every_figure_function_draws_in_the_report_style():
    """One type size (issue 30: the lift-law, schedule-check, variants and uncertainty figures were drawn
    with matplotlib's defaults, twice the type of the others): every *_figure runs in style.applied()."""
    from report import figures, timefigures, uq, variants
    for mod in (figures, timefigures, uq, variants):
        for name in dir(mod):
            fn = getattr(mod, name)
            if name.endswith("_figure") and callable(fn) and getattr(fn, "__module__", "") == mod.__name__:
                assert hasattr(fn, "__wrapped__"), f"{mod.__name__}.{name} is not @style.styled"


def test_a_marker_beyond_the_axes_is_noted_at_their_edge():
    """Fig. 1.1's V001-CL-90 (C_L = 0 at 90°) on axes that end at 30° was listed and invisible (issue 30): it
    is noted at the right edge with its number and abscissa, its number label hidden, the marker table says why."""
    from report import markers as M, overlay
    fig, ax = style.figure(1, 1, height=2)
    ax.plot([-10, 30], [-0.5, 1.5])
    ax.set_xlim(-10, 30)
    ax.set_xlabel(r"$\alpha$ [deg]")
    ms = [M.Marker("IN", "y", 0.5, 0.1, "1", "pass", "pass", figure_x=10.0),
          M.Marker("OUT", "y", 0.0, 0.01, "1", "other", "other", figure_x=90.0)]
    overlay.draw(ax, ms, "1", "1")
    figspecs.overlay.edge_notes(fig)
    style.png_bytes(fig)
    overlay.positions(fig)
    checks = figspecs.figure_checks(fig)
    assert checks["markers_unseen"] == []
    out = ms[1]
    assert out.extra["inside"] and out.extra["off_axis"].startswith("at α = 90 deg, outside the axes") and out.reason
    assert any(t.get_text().startswith("2: $\\alpha$ = 90 deg") for t in ax.texts)
    assert not ms[0].extra.get("off_axis")


def test_an_unnoted_marker_beyond_the_axes_is_seen():
    from report import markers as M, overlay
    fig, ax = style.figure(1, 1, height=2)
    ax.plot([-10, 30], [0, 1])
    ax.set_xlim(-10, 30)
    overlay.draw(ax, [M.Marker("OUT", "y", 0.0, 0.01, "1", "other", "other", figure_x=90.0)], "1", "1")
    style.png_bytes(fig)
    overlay.positions(fig)
    assert figspecs.figure_checks(fig)["markers_unseen"] == ["OUT"]


def test_marker_numbers_keep_off_the_data_points():
    """Fig. 1.1's numbers 1 and 5 printed on the digitized wind-tunnel points (issue 30): the check sees a
    number on a data point, and declutter moves it to a free place."""
    from report import markers as M, overlay
    fig, ax = style.figure(1, 1, height=2.5, width=4)
    ax.plot([0, 10], [0, 1], color="k")
    # data points just right above the marker at (5, 0.5), where its number goes first
    ax.plot([5.25, 5.35, 5.45], [0.53, 0.55, 0.53], "o", markersize=3.5, markerfacecolor="none")
    overlay.draw(ax, [M.Marker("A", "y", 0.5, 0.05, "1", "pass", "pass", figure_x=5.0)], "1", "1")
    assert overlay.label_hits(fig), "the check does not see the number on the points"
    overlay.declutter(fig)
    assert overlay.label_hits(fig) == []


def test_two_claims_at_one_place_show_both_lines():
    """Two vertical lines at one abscissa (Fig. 1.1's 7 and 8 at 15°): the dashes alternate, so neither
    hides the other."""
    from report import markers as M, overlay
    fig, ax = style.figure(1, 1, height=2)
    ax.plot([0, 30], [0, 1])
    ms = [M.Marker(c, "y", 15.0, 1.0, "degree", s, s, figure_x=15.0) for c, s in (("A", "fail"), ("B", "pass"))]
    overlay.draw(ax, ms, "degree", "1")
    lines = [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith("claim:")]
    assert len(lines) == 2
    offsets = [ln._unscaled_dash_pattern[0] for ln in lines]
    assert offsets[0] != offsets[1]


def test_a_jump_at_t0_is_clipped_and_its_value_written():
    """Fig. 2.5: the control -K x(0) of the pitch pulse jumps to 248 rad/s at t = 0 and decays (a transient of
    the simulation); it flattened the other lines (issue 30).  The panel is clipped to the other lines, the
    jump's value written at the edge; a large response that does not start at t = 0 is not clipped."""
    import numpy as np
    from report import figures
    t = np.linspace(0, 30, 301)
    spike = 250.0 * np.exp(-t / 0.1)
    small = -10.0 * np.exp(-t / 0.1) + 0.5 * np.sin(t)
    big, lim = figures.initial_jumps([spike, small, spike.copy(), small.copy()])
    assert big == [0, 2] and lim[1] < 20 and lim[0] < -10
    late = 5.0 * np.exp(-(t - 1) ** 2)           # largest |y| away from t0: a response, never clipped
    assert figures.initial_jumps([late, 0.3 * np.sin(t)]) == ([], None)
    fig, ax = style.figure(1, 1, height=2)
    for y in (spike, small):
        ax.plot(t, y)
    notes = figures.clip_initial_jumps(ax, t, [("free, Omega_duct", spike, "C0"), ("free, Omega_fan", small, "C1")],
                                       "rad s-1")
    assert notes == ["Omega_duct: 250 rad/s at t = 0, off the axis"]
    assert ax.get_ylim()[1] < 20


def test_the_pitch_pulse_caption_says_why_its_control_panel_is_clipped():
    import numpy as np
    import xarray as xr
    t = np.linspace(0, 10, 101)
    ctl = np.stack([-10 * np.exp(-t / 0.1), 250 * np.exp(-t / 0.1), -0.005 * np.exp(-t)], axis=-1)
    ds = xr.Dataset({"control": (("time", "input"), ctl, {"long_name": "control"}),
                     "theta": (("time",), 2 * np.exp(-t), {"units": "degree"})},
                    coords={"time": t, "input": ["Omega_fan", "Omega_duct", "theta_duct"],
                            "input_unit": ("input", ["rad s-1", "rad s-1", "rad"])})
    assert [(n, round(v), u) for n, v, u in figures_jumps(ds)] == [("Omega_duct", 250, "rad s-1")]
    cap = figspecs._pulse_caption({"sim_pitch_pulse": ds})
    assert "−K x(0)" in cap and "Omega_duct 250 rad/s" in cap and "clipped" in cap


def figures_jumps(ds):
    from report import figures
    return figures.jumps_of(ds, "control")


def test_sobol_cell_numbers_are_readable_on_paper():
    """The Sobol chart's cell numbers printed at about 4 pt (issue 30): at the report's print scale they are
    at least 6.5 pt, and each fits its cell; one panel."""
    import numpy as np
    import xarray as xr
    from report import build, uq
    rng = np.random.default_rng(1)
    outs, facs = [f"out{i}" for i in range(15)], [f"f{j}" for j in range(16)]
    st = rng.uniform(0, 1, (15, 16))
    st[0, 0] = 1.0
    sob = xr.Dataset({"ST": (("output", "factor"), st), "S1": (("output", "factor"), st * 0.9)},
                     coords={"output": outs, "factor": facs})
    fig = uq.sobol_figure(sob)
    renderer = style._drawn(fig)
    panels = [ax for ax in fig.axes if ax.images]
    assert len(panels) == 1
    ax = panels[0]
    cell = ax.bbox.width / len(ax.get_xticks())
    assert ax.texts and min(t.get_fontsize() for t in ax.texts) * build.PRINT_SCALE >= 6.5
    assert max(t.get_window_extent(renderer).width for t in ax.texts) < cell
    assert uq.sobol_cell(1.0, 1.0) == "100 (100)" and uq.sobol_cell(0.004, -0.003) == "0 (0)"
    assert uq.sobol_cell(0.09, -0.02) == "9 (−2)" and uq.sobol_cell(float("nan"), 0.1) == "n/a"


def test_the_figure_memo_keys_on_content():
    """The session memo of draw_vehicle (tests/workflow/conftest.py) hands a test a drawn manifest only
    for inputs of equal content: any changed value, attribute, validation row, source or vehicle draws
    anew; the artifacts' order and fresh copies of equal data do not."""
    from tests.workflow.conftest import _key
    a = {k.split("/", 1)[1]: x for k, x in synthetic_artifacts().items() if k.startswith("vertigo/")}
    val = synthetic_validation()
    k = _key("vertigo", a, val, None)
    fresh = {k_.split("/", 1)[1]: x for k_, x in synthetic_artifacts().items() if k_.startswith("vertigo/")}
    assert _key("vertigo", dict(reversed(list(fresh.items()))), synthetic_validation(), {}) == k
    moved = a["trim"].copy(deep=True)
    moved["alpha"].values[3] += 1e-12
    assert _key("vertigo", {**a, "trim": moved}, val, None) != k
    assert _key("vertigo", {**a, "trim": a["trim"].assign_attrs(note="x")}, val, None) != k
    assert _key("vertigo", {**a, "trim": None}, val, None) != k
    assert _key("vertigo", a, val.iloc[:-1], None) != k and _key("vertigo", a, None, None) != k
    assert _key("vertigo", a, val, {"trim": "results/vertigo/trim.nc"}) != k
    assert _key("ducted", a, val, None) != k
