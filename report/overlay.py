"""Draw the paper's values (report.markers.Marker) on matplotlib axes.

Each drawn marker gets ``gid = "claim:<claim_id>"`` on its artists, a small number
next to it (the list under the figure maps numbers to claim ids) and is appended to
``fig.claim_markers`` (a list of :class:`report.markers.Marker`).  After the figure is
rendered, :func:`positions` converts each marker's anchor to fractions of the image
(for the HTML tooltips).
"""
from __future__ import annotations

import math

import numpy as np
from matplotlib.lines import Line2D

from report import markers as M

POLE_SHAPES = ("D", "s", "^", "v", "o", "P", "X")
_MARKER_KW = dict(markersize=5.5, capsize=2.5, elinewidth=1.1, markeredgewidth=1.0, zorder=6)


def _start(fig):
    if not hasattr(fig, "claim_markers"):
        fig.claim_markers = []
        fig._marker_anchors = {}
    return fig.claim_markers


def _number(fig, m: M.Marker) -> int:
    drawn = _start(fig)
    if m not in drawn:
        drawn.append(m)
        m.number = len(drawn)
    return m.number


def _label(ax, m, x, y, color, coords="data"):
    """The marker's number beside it; a marker at the place of an earlier one (two claims with the same
    published value) joins that label ("1, 4") instead of printing on it (issue 30)."""
    fig = ax.figure
    labels = fig.__dict__.setdefault("_marker_labels", {})
    key = (id(ax), coords if isinstance(coords, str) else id(coords), round(float(x), 9), round(float(y), 9))
    if key in labels:
        ann, numbers = labels[key]
        numbers.append(m.number)
        ann.set_text(", ".join(str(n) for n in numbers))
        m.extra["label_with"] = numbers[0]
        return
    ann = ax.annotate(str(m.number), (x, y), xycoords=coords, xytext=(4, 3), textcoords="offset points",
                      fontsize=6.5, color=color, fontweight="bold", zorder=7)
    labels[key] = (ann, [m.number])


def draw(ax, markers, x_unit: str, y_unit: str, curve=None) -> list[M.Marker]:
    """Draw ``markers`` (one panel's) on ``ax``; ``curve`` = (x, y) of the model on this panel
    (for ``span`` and ``bracket`` markers).  Returns the markers drawn; the others get shape ``listed``."""
    fig = ax.figure
    _start(fig)
    done = []
    for m in markers:
        m.shape = M.shape(m, x_unit, y_unit)
        color = M.VERDICT_COLORS[m.verdict]
        gid = f"claim:{m.claim_id}"
        if m.shape == "point":
            m.x, m.y, m.yerr = float(m.figure_x), m.published, m.tolerance
            _number(fig, m)
            ax.errorbar([m.x], [m.y], yerr=[m.yerr], fmt="D", color=color, markerfacecolor="white",
                        gid=gid, **_MARKER_KW)
            _label(ax, m, m.x, m.y, color)
            fig._marker_anchors[m.claim_id] = (ax, "data", (m.x, m.y))
        elif m.shape == "hline":
            m.y, m.yerr = m.published, m.tolerance
            _number(fig, m)
            ax.axhline(m.y, color=color, linestyle="--", linewidth=1.0, gid=gid, zorder=5)
            if m.yerr > 0:
                ax.axhspan(m.y - m.yerr, m.y + m.yerr, color=color, alpha=0.14, linewidth=0, zorder=0)
            _label(ax, m, 0.01 + 0.05 * (len(done) % 3), m.y, color, coords=ax.get_yaxis_transform())
            fig._marker_anchors[m.claim_id] = (ax, "yaxis", (0.03 + 0.05 * (len(done) % 3), m.y))
        elif m.shape == "vline":
            m.x, m.xerr = m.published, m.tolerance
            _number(fig, m)
            ax.axvline(m.x, color=color, linestyle="--", linewidth=1.0, gid=gid, zorder=5)
            if m.xerr > 0:
                ax.axvspan(m.x - m.xerr, m.x + m.xerr, color=color, alpha=0.14, linewidth=0, zorder=0)
            _label(ax, m, m.x, 0.92 - 0.07 * (len(done) % 4), color, coords=ax.get_xaxis_transform())
            fig._marker_anchors[m.claim_id] = (ax, "xaxis", (m.x, 0.9 - 0.07 * (len(done) % 4)))
        elif m.shape in ("span", "bracket"):
            if curve is None:
                m.shape, m.reason = "listed", f"a {'difference' if m.shape == 'bracket' else 'variation'} " \
                                              "of the curve, but the panel has no curve"
                continue
            cx, cy = (np.asarray(c, dtype=float) for c in curve)
            ok = np.isfinite(cx) & np.isfinite(cy)
            if not ok.any():
                m.shape, m.reason = "listed", "the panel's curve has no finite point"
                continue
            if m.shape == "span":
                _span(ax, m, cx[ok], cy[ok], color, gid)
            else:
                _bracket(ax, m, cx[ok], cy[ok], color, gid)
            _number(fig, m)
            _label(ax, m, m.x, m.y, color)
            fig._marker_anchors[m.claim_id] = (ax, "data", (m.x, m.y))
        else:
            m.reason = m.reason or f"unit '{m.unit}' is neither the panel's y unit '{y_unit}' nor its x unit '{x_unit}'"
            continue
        done.append(m)
    return done


def _span(ax, m, cx, cy, color, gid):
    """A total variation: the model's span (min to max, a thin grey bar) and the paper's (a bar of the
    published length from the curve's minimum, its tolerance as an error bar at the top), side by side
    right of the curve's last point; the sign of the model never decides where the paper's bar goes."""
    lo, hi = float(cy.min()), float(cy.max())
    x_end, width = float(cx.max()), float(cx.max() - cx.min()) or 1.0
    xm, xp = x_end + 0.02 * width, x_end + 0.045 * width
    ax.plot([xm, xm], [lo, hi], color="0.35", linewidth=2.2, solid_capstyle="butt", zorder=5)
    ax.plot([xp, xp], [lo, lo + m.published], color=color, linewidth=2.2, solid_capstyle="butt", gid=gid, zorder=6)
    ax.errorbar([xp], [lo + m.published], yerr=[m.tolerance] if m.tolerance else None, fmt="_", color=color,
                gid=gid, **{**_MARKER_KW, "markersize": 7})
    for y in (lo, hi):
        ax.axhline(y, color="0.5", linestyle=":", linewidth=0.6, zorder=4)
    ax.set_xlim(right=max(ax.get_xlim()[1], x_end + 0.07 * width))
    m.x, m.y, m.yerr = xp, lo + m.published, m.tolerance
    m.extra.update({"from_y": lo, "model_span": hi - lo})


def _bracket(ax, m, cx, cy, color, gid):
    """A difference (a - b, the panel showing a): at figure_x a bracket from the curve's value down
    (or up) by the model's difference, and the band where the paper puts b (curve - published +- tol)."""
    x = float(m.figure_x)
    y_a = float(np.interp(x, cx, cy))
    rep = m.reproduced if math.isfinite(m.reproduced) else 0.0
    y_b = y_a - rep
    width = float(cx.max() - cx.min()) or 1.0
    arm = 0.012 * width
    ax.plot([x - arm, x, x, x - arm], [y_a, y_a, y_b, y_b], color="0.3", linewidth=1.0, zorder=5)
    target = y_a - m.published
    ax.errorbar([x + arm], [target], yerr=[m.tolerance] if m.tolerance else None, fmt="_", color=color, gid=gid,
                **{**_MARKER_KW, "markersize": 7})
    ax.plot([x, x + arm], [y_a, y_a], color=color, linewidth=1.0, zorder=5)
    m.x, m.y, m.yerr = x + arm, target, m.tolerance
    m.extra.update({"from_y": y_a, "model_other": y_b})


def declutter(fig, rounds: int = 6) -> int:
    """Move the markers' number labels off each other (issue 30: Fig. 1.4's numbers 1, 5, 6 printed on
    each other): draw, and shift every label that overlaps an earlier one (or another text) up by its height,
    until none overlaps.  Returns the number of moves.  Call after the figure is complete, before rendering."""
    labels = [ann for ann, _ in getattr(fig, "_marker_labels", {}).values()]
    if len(labels) < 2:
        return 0
    from report import style
    moves = 0
    for _ in range(rounds):
        renderer = style._drawn(fig)
        boxes = [(a, a.get_window_extent(renderer)) for a in labels if a.get_visible() and a._check_xy(renderer)]
        moved = False
        for i, (a, bb) in enumerate(boxes):
            for b, other in boxes[:i]:
                if a.axes is b.axes and bb.overlaps(other):
                    x, y = a.xyann
                    a.xyann = (x, y + 0.9 * bb.height * 72.0 / fig.dpi + 1.0)
                    moved, moves = True, moves + 1
                    break
        if not moved:
            break
    return moves


def draw_poles(axes, markers, shapes: dict[str, str] | None = None) -> list[M.Marker]:
    """Published roots on pole-map axes (every axis gets every root); conjugates mirrored."""
    axes = list(np.atleast_1d(axes))
    fig = axes[0].figure
    _start(fig)
    done = []
    for m in markers:
        if m.shape != "pole":
            continue
        color = M.VERDICT_COLORS[m.verdict]
        mk = (shapes or {}).get(m.panel, "D")
        m.x, m.y, m.xerr, m.yerr = m.published, m.imag, m.tolerance, m.imag_tolerance
        _number(fig, m)
        ys = [m.y, -m.y] if m.y != 0 else [m.y]
        for ax in axes:
            ax.errorbar([m.x] * len(ys), ys, xerr=m.xerr or None, yerr=m.yerr or None, fmt=mk, color=color,
                        markerfacecolor="white", gid=f"claim:{m.claim_id}", **_MARKER_KW)
            _label(ax, m, m.x, m.y, color)
        fig._marker_anchors[m.claim_id] = (axes[-1], "data", (m.x, m.y))
        done.append(m)
    return done


def legend_handles(drawn, shapes: dict[str, str] | None = None, labels: dict[str, str] | None = None):
    """Legend proxies: one per verdict present, and one per pole-panel shape."""
    handles = []
    present = {m.verdict for m in drawn}
    for v, text in (("pass", "paper, pass"), ("fail", "paper, fail"), ("other", "paper, other status")):
        if v in present:
            handles.append(Line2D([], [], color=M.VERDICT_COLORS[v], marker="D", markerfacecolor="white",
                                  linestyle="none", label=text))
    for panel in sorted({m.panel for m in drawn if m.shape == "pole"}):
        handles.append(Line2D([], [], color="0.2", marker=(shapes or {}).get(panel, "D"), markerfacecolor="white",
                              linestyle="none", label=(labels or {}).get(panel, panel)))
    return handles


def listed(fig, markers) -> None:
    """Record markers that are not drawn (true/false claims, other units) on the figure."""
    _start(fig)
    fig.claim_listed = getattr(fig, "claim_listed", [])
    for m in markers:
        if m.shape == "listed" or m.x is None and m.y is None:
            if m.shape != "listed":
                m.shape = "listed"
            if m not in fig.claim_listed:
                fig.claim_listed.append(m)


def positions(fig) -> None:
    """After rendering: each drawn marker's anchor as ``left``/``top`` fractions of the image
    (stored in ``marker.extra``), for the HTML tooltips."""
    w, h = fig.canvas.get_width_height()
    for m in getattr(fig, "claim_markers", []):
        ax, kind, (x, y) = fig._marker_anchors[m.claim_id]
        tr = {"data": ax.transData, "yaxis": ax.get_yaxis_transform(), "xaxis": ax.get_xaxis_transform()}[kind]
        px, py = tr.transform((x, y))
        if not (math.isfinite(px) and math.isfinite(py)):
            continue
        m.extra["left"] = round(float(px) / w, 5)
        m.extra["top"] = round(1.0 - float(py) / h, 5)
        m.extra["inside"] = bool(ax.bbox.contains(px, py))
