"""One figure style for every plot of the report (matplotlib, Agg backend).

Use :func:`figure` to make a Figure and :func:`png_bytes` to render it; both fix
everything that could make the output vary between runs (backend, fonts, the
``Software`` PNG metadata, no dates).
"""
from __future__ import annotations

import io
from contextlib import contextmanager

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

#: series colours (colour-blind safe, Okabe-Ito)
COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442")
#: colour map of sweeps (V or pitch): the paper's Fig. 25 colours poles by speed
SWEEP_CMAP = "viridis"
DATA_MARKER = dict(marker="o", linestyle="none", markersize=3.5, markerfacecolor="none", markeredgewidth=0.8)
FIT_LINE = dict(linestyle="-", linewidth=1.4)
DPI = 120
WIDTH = 10.5  # inches: the printable width of an A4 landscape page (the HTML scales it)

RC = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],  # ships with matplotlib: same glyphs everywhere
    "font.size": 8.5,
    "axes.titlesize": 9,
    "axes.labelsize": 8.5,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": matplotlib.cycler(color=list(COLORS)),
    "legend.fontsize": 7.5,
    "legend.frameon": False,
    "lines.linewidth": 1.3,
    "savefig.dpi": DPI,
    "figure.dpi": DPI,
    "svg.hashsalt": "vtolstudy",
    "path.simplify": False,
}

#: PNG metadata: no software version, no date, so that bytes depend only on data
PNG_METADATA = {"Software": None}


@contextmanager
def applied():
    """Context with the report's rcParams."""
    with matplotlib.rc_context(RC):
        yield


def figure(nrows: int = 1, ncols: int = 1, height: float = 3.0, width: float = WIDTH, **kw):
    """A Figure and its axes (array when nrows*ncols > 1) in the report style.

    Uses ``matplotlib.figure.Figure`` directly (no pyplot state), constrained layout.
    """
    with applied():
        fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=True, **kw)
    return fig, axes


def png_bytes(fig: Figure) -> bytes:
    """Render a figure to PNG bytes, deterministically."""
    buf = io.BytesIO()
    with applied():
        fig.savefig(buf, format="png", dpi=DPI, metadata=PNG_METADATA)
    plt.close(fig)
    return buf.getvalue()


def styled(func):
    """Decorator: run a figure function inside the report's rc context (fonts and
    axes properties are resolved when artists are created)."""
    import functools

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with applied():
            return func(*args, **kwargs)

    return wrapper


# ----------------------------------------------------------------- one form for every axis label (issue 30)
#: units as the figures print them (UDUNITS of the artifacts -> the report's one form)
UNIT_TEXT = {"m s-1": "m/s", "m/s": "m/s", "rad s-1": "rad/s", "rad/s": "rad/s", "degree": "deg", "deg": "deg",
             "deg s-1": "deg/s", "degree s-1": "deg/s", "s-1": "1/s", "s-2": "1/s²", "m s-2": "m/s²", "W": "W",
             "N": "N", "N m": "N m", "m": "m", "s": "s", "kg": "kg", "kg m2": "kg m²", "rpm": "rpm", "1": "",
             "": "", "-": ""}


def unit_text(unit) -> str:
    """A unit in the report's one form (``m s-1`` -> ``m/s``, ``degree`` -> ``deg``, ``1`` -> '')."""
    u = "" if unit is None else str(unit).strip()
    return UNIT_TEXT.get(u, u)


def axis_label(name: str, unit=None) -> str:
    """``name [unit]`` (the report's one form of an axis label: the quantity, then its unit in brackets;
    a dimensionless quantity gets no brackets), e.g. ``axis_label("airspeed V", "m s-1")`` -> ``airspeed V [m/s]``."""
    u = unit_text(unit)
    return f"{name} [{u}]" if u else str(name)


def figure_label(section: int | str, index: int) -> str:
    """The number of a figure in its section: ``Figure 6.2`` (every figure of the report is numbered so)."""
    return f"Figure {section}.{index}"


# ----------------------------------------------------------------- checks a test can run on a drawn figure
def _drawn(fig):
    """Draw ``fig`` on an Agg canvas (a Figure made without pyplot has none) and return its renderer."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    with applied():
        fig.canvas.draw()
    return fig.canvas.get_renderer()


def text_boxes(fig):
    """``[(text artist, window extent)]`` of every visible, non-empty text of a drawn figure (titles, axis
    and tick labels, annotations, legend entries, figure texts), in the renderer's pixels."""
    renderer = _drawn(fig)
    out, seen = [], set()
    ticks, drawn_ticks = set(), []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                ticks.update({id(tick.label1), id(tick.label2)})
            try:
                shown = axis._update_ticks()          # the ticks inside the view: the ones drawn
            except Exception:                          # noqa: BLE001 (a private helper of matplotlib)
                shown = []
            drawn_ticks += [lab for tick in shown for lab in (tick.label1, tick.label2)]
    from matplotlib.text import Text

    texts = [t for t in fig.findobj(lambda a: isinstance(a, Text))
             if id(t) not in ticks] + drawn_ticks
    for t in texts:
        if id(t) in seen:
            continue
        seen.add(id(t))
        try:
            if not t.get_visible() or not str(t.get_text()).strip():
                continue
            if hasattr(t, "_check_xy") and not t._check_xy(renderer):
                continue      # an annotation whose point lies outside its axes is not drawn
            if t.axes is not None and not t.axes.get_visible():
                continue
            bb = t.get_window_extent(renderer)
        except (RuntimeError, ValueError, TypeError):
            continue
        if bb.width > 0 and bb.height > 0:
            out.append((t, bb))
    return out


def overlapping_texts(fig, pad: float = 0.5) -> list[tuple[str, str]]:
    """Pairs of texts whose boxes overlap by more than ``pad`` pixels each way (a title on a tick
    label, two panel titles, a note on the title): ``[(text a, text b)]``, empty when none collide."""
    boxes = text_boxes(fig)
    hits = []
    for i, (ta, a) in enumerate(boxes):
        for tb, b in boxes[i + 1:]:
            if ta is tb:
                continue
            dx = min(a.x1, b.x1) - max(a.x0, b.x0)
            dy = min(a.y1, b.y1) - max(a.y0, b.y0)
            if dx > pad and dy > pad:
                hits.append((str(ta.get_text()), str(tb.get_text())))
    return hits


def overlapping_markers(fig, min_px: float = 4.0) -> list[tuple[str, str]]:
    """Pairs of the paper's markers (``fig.claim_markers``, after :func:`report.overlay.positions`)
    drawn closer than ``min_px`` pixels to each other on the same axes: ``[(claim a, claim b)]``."""
    _drawn(fig)
    pts = []
    for m in getattr(fig, "claim_markers", []):
        anchor = getattr(fig, "_marker_anchors", {}).get(m.claim_id)
        if anchor is None:
            continue
        ax, kind, (x, y) = anchor
        tr = {"data": ax.transData, "yaxis": ax.get_yaxis_transform(), "xaxis": ax.get_xaxis_transform(),
              "axes": ax.transAxes}[kind]
        px, py = tr.transform((x, y))
        pts.append((m.claim_id, ax, float(px), float(py), (round(float(x), 9), round(float(y), 9)),
                    "label_with" in m.extra))
    hits = []
    for i, (ca, axa, xa, ya, da, _) in enumerate(pts):
        for cb, axb, xb, yb, db, joined in pts[i + 1:]:
            if axa is axb and ((xa - xb) ** 2 + (ya - yb) ** 2) ** 0.5 < min_px:
                if da == db and joined:
                    continue      # the same published value: one marker, its label names both ("1, 4")
                hits.append((ca, cb))
    return hits
