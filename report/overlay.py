"""Draw the paper's values (report.markers.Marker) on matplotlib axes.

Each drawn marker gets ``gid = "claim:<claim_id>"`` on its artists, a small number
next to it (the list under the figure maps numbers to claim ids) and is appended to
``fig.claim_markers`` (a list of :class:`report.markers.Marker`).  After the figure is
rendered, :func:`positions` converts each marker's anchor to fractions of the image
(for the HTML tooltips).
"""
from __future__ import annotations

import math
import re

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
    ann._claim_gid = f"claim:{m.claim_id}"
    labels[key] = (ann, [m.number])
    fig.__dict__.setdefault("_label_of", {})[m.claim_id] = ann


def _coincident(ax, kind: str, at: float, line) -> None:
    """Lines of two claims at one place (Fig. 1.1: V001-CM-SLOPE-NEG and V001-CM-ZERO both at 15°) would
    hide the first under the second (issue 30): every line at that place gets the same dash pattern, each
    shifted by one dash, so their colours alternate along it."""
    same = ax.figure.__dict__.setdefault("_marker_lines", {}).setdefault((id(ax), kind, round(float(at), 9)), [])
    same.append(line)
    if len(same) > 1:
        n = len(same)
        for k, ln in enumerate(same):
            ln.set_linestyle((4.0 * k, (4.0, 4.0 * (n - 1))))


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
            _coincident(ax, "h", m.y, ax.axhline(m.y, color=color, linestyle="--", linewidth=1.0, gid=gid, zorder=5))
            if m.yerr > 0:
                ax.axhspan(m.y - m.yerr, m.y + m.yerr, color=color, alpha=0.14, linewidth=0, zorder=0)
            _label(ax, m, 0.01 + 0.05 * (len(done) % 3), m.y, color, coords=ax.get_yaxis_transform())
            fig._marker_anchors[m.claim_id] = (ax, "yaxis", (0.03 + 0.05 * (len(done) % 3), m.y))
        elif m.shape == "vline":
            m.x, m.xerr = m.published, m.tolerance
            _number(fig, m)
            _coincident(ax, "v", m.x, ax.axvline(m.x, color=color, linestyle="--", linewidth=1.0, gid=gid, zorder=5))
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


#: where a marker's number may go, in points from its anchor (first free one wins): right above, right
#: below, left above, left below, then further out; "left" places the label's right edge at -4 pt
_LABEL_PLACES = ((4, 3), (4, -10), ("left", 3), ("left", -10), (4, 11), ("left", 11), (4, -18), ("left", -18),
                 (12, 3), (12, -10), (4, 19), (4, -26))


def _obstacles(ax, renderer, own_gid: str):
    """Display coordinates of the points a marker's number must not cover on ``ax``: the data points
    drawn as markers without a line (e.g. the digitized wind-tunnel points) and the other claims' markers."""
    pts = []
    for ln in ax.get_lines():
        if not ln.get_visible() or str(ln.get_marker()) in ("None", "none", "", " "):
            continue
        gid = ln.get_gid() or ""
        if gid == own_gid:
            continue
        if not gid.startswith("claim:") and str(ln.get_linestyle()) not in ("None", "none", "", " "):
            continue      # a curve drawn with dots: its line is the data, not the dots
        xy = np.asarray(ln.get_xydata(), dtype=float)
        if xy.size:
            xy = xy[np.isfinite(xy).all(axis=1)]
            pts.append(ax.transData.transform(xy))
    return np.concatenate(pts) if pts else np.zeros((0, 2))


def label_hits(fig, renderer=None, pad: float = 1.5) -> list[tuple[str, str]]:
    """Marker numbers printed on a data point or on another claim's marker (Fig. 1.1's numbers 1 and 5 on
    the wind-tunnel points before issue 30): ``[(label text, what it covers)]``."""
    from report import style
    renderer = renderer or style._drawn(fig)
    out = []
    for ann, _ in getattr(fig, "_marker_labels", {}).values():
        if not ann.get_visible() or not ann._check_xy(renderer):
            continue
        bb = ann.get_window_extent(renderer)
        pts = _obstacles(ann.axes, renderer, getattr(ann, "_claim_gid", ""))
        inside = ((pts[:, 0] > bb.x0 - pad) & (pts[:, 0] < bb.x1 + pad) & (pts[:, 1] > bb.y0 - pad)
                  & (pts[:, 1] < bb.y1 + pad)) if len(pts) else np.zeros(0, bool)
        if inside.any():
            out.append((ann.get_text(), f"{int(inside.sum())} point(s)"))
    return out


def declutter(fig, rounds: int = 2) -> int:
    """Place the markers' number labels where they cover nothing (issue 30: Fig. 1.4's numbers 1, 5, 6
    printed on each other; Fig. 1.1's numbers 1 and 5 on the wind-tunnel points): each label takes the
    first place of :data:`_LABEL_PLACES` where it overlaps no label placed before it, no data point and no
    other claim's marker, inside its axes.  Returns the number of labels moved from their first place.
    Call after the figure is complete, before rendering."""
    labels = [ann for ann, _ in getattr(fig, "_marker_labels", {}).values() if ann.get_visible()]
    if not labels:
        return 0
    from report import style
    moves = 0
    for _ in range(rounds):
        renderer = style._drawn(fig)
        placed, changed = [], False
        for a in labels:
            if not a._check_xy(renderer):
                continue
            pts = _obstacles(a.axes, renderer, getattr(a, "_claim_gid", ""))
            first = a.xyann
            width_pt = a.get_window_extent(renderer).width * 72.0 / fig.dpi
            best, best_cost = None, None
            for dx, dy in _LABEL_PLACES:
                a.xyann = (-4.0 - width_pt if dx == "left" else dx, dy)
                bb = a.get_window_extent(renderer)
                cost = sum(bb.overlaps(o) for o in placed) * 10
                if len(pts):
                    cost += int(((pts[:, 0] > bb.x0 - 1.5) & (pts[:, 0] < bb.x1 + 1.5) & (pts[:, 1] > bb.y0 - 1.5)
                                 & (pts[:, 1] < bb.y1 + 1.5)).sum())
                ab = a.axes.bbox
                if bb.x0 < ab.x0 - 1 or bb.x1 > ab.x1 + 1 or bb.y0 < ab.y0 - 1 or bb.y1 > ab.y1 + 1:
                    cost += 5       # out of its axes: on a tick label or the title
                if best_cost is None or cost < best_cost:
                    best, best_cost = a.xyann, cost
                if cost == 0:
                    break
            a.xyann = best
            placed.append(a.get_window_extent(renderer))
            if best != first:
                changed = True
                moves += 1
        if not changed:
            break
    return moves


_TEX = {r"\alpha": "α", r"\theta": "θ", r"\delta": "δ", r"\omega": "ω", r"\Omega": "Ω", r"\beta": "β"}


def _plain(text: str) -> str:
    """An axis label's mathtext as plain text for the marker table (``$\\alpha$`` -> ``α``)."""
    for k, v in _TEX.items():
        text = text.replace(k, v)
    return re.sub(r"[${}]", "", text).replace("_", " ")


def _contains(ax, x, y) -> bool:
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    return x0 <= x <= x1 and y0 <= y <= y1


def edge_notes(fig) -> list[M.Marker]:
    """A drawn marker whose place lies outside its axes' limits (Fig. 1.1's V001-CL-90 at 90° on axes that
    end at 30°, issue 30) is shown at the axes' edge instead: an arrow pointing the way to it, with its
    number and its coordinate, and the marker table says so (``reason``, ``off_axis``).  Call once the
    limits are final (after the figure is drawn, before :func:`declutter`).  Returns those markers."""
    out = []
    for m in getattr(fig, "claim_markers", []):
        anchor = getattr(fig, "_marker_anchors", {}).get(m.claim_id)
        if anchor is None:
            continue
        ax, kind, (x, y) = anchor
        if m.shape == "pole":      # drawn on every pole-map axis: noted only when no axis shows it
            shown = [a for a in fig.axes if _contains(a, x, y) and any(
                (c.get_gid() or "") == f"claim:{m.claim_id}" for c in a.get_children())]
            if shown:
                fig._marker_anchors[m.claim_id] = (shown[-1], "data", (x, y))
                continue
        (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
        fx = (x - x0) / (x1 - x0) if kind in ("data", "xaxis") else x
        fy = (y - y0) / (y1 - y0) if kind in ("data", "yaxis") else y
        if 0.0 <= fx <= 1.0 and 0.0 <= fy <= 1.0:
            continue
        ex, ey = min(max(fx, 0.01), 0.99), min(max(fy, 0.04), 0.96)
        color = M.VERDICT_COLORS[m.verdict]
        xlab = re.sub(r"\s*\[.*\]\s*$", "", ax.get_xlabel()).strip()
        xunit = re.search(r"\[(.*)\]", ax.get_xlabel())
        where = []
        if not 0.0 <= fx <= 1.0:
            where.append(f"{xlab + ' = ' if xlab else 'x = '}{x:g}{' ' + xunit.group(1) if xunit else ''}")
        if not 0.0 <= fy <= 1.0:
            where.append(f"y = {y:g}")
        arrow = "→" if fx > 1 else ("←" if fx < 0 else ("↑" if fy > 1 else "↓"))
        right = fx > 1 or (0.0 <= fx <= 1.0 and ex > 0.5)
        text = (f"{m.number}: {', '.join(where)} {arrow}" if right else f"{arrow} {m.number}: {', '.join(where)}")
        ax.annotate(text, (ex, ey), xycoords="axes fraction", xytext=(-2 if right else 2, 0),
                    textcoords="offset points", ha="right" if right else "left", va="center", fontsize=6.5,
                    color=color, fontweight="bold", zorder=8, gid=f"claim:{m.claim_id}",
                    bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor=color, linewidth=0.6))
        lab = getattr(fig, "_label_of", {}).get(m.claim_id)
        if lab is not None:
            lab.set_visible(False)
        m.extra["off_axis"] = f"at {_plain(', '.join(where))}, outside the axes: noted at their edge"
        m.reason = m.reason or m.extra["off_axis"]
        fig._marker_anchors[m.claim_id] = (ax, "axes", (ex, ey))
        out.append(m)
    return out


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
        tr = {"data": ax.transData, "yaxis": ax.get_yaxis_transform(), "xaxis": ax.get_xaxis_transform(),
              "axes": ax.transAxes}[kind]
        px, py = tr.transform((x, y))
        if not (math.isfinite(px) and math.isfinite(py)):
            continue
        m.extra["left"] = round(float(px) / w, 5)
        m.extra["top"] = round(1.0 - float(py) / h, 5)
        m.extra["inside"] = bool(ax.bbox.contains(px, py))
