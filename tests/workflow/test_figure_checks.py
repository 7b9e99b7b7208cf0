"""Figure defects a test can see (issue 30, item 3): texts overlapping in matplotlib's renderer, the
paper's markers drawn on each other, a caption's stated axis range against the axes, axis labels in the
one form.  On the synthetic study (always) and on the figures the study drew (results/report/figures_*.json,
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
