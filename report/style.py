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
