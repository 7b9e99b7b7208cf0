"""Figures of the report: xarray Datasets in, matplotlib Figure out.

Every function draws from the artifact contracts of docs/architecture.md and
raises ``ValueError`` naming the artifact and the variable when something it
needs is absent.  Styling comes from :mod:`report.style` only.
"""
from __future__ import annotations

import math

import numpy as np
import xarray as xr
from matplotlib.colors import Normalize

from report import markers as M
from report import overlay, style


from report.data import (coefficient_table, converged_mask, label, mode_table, need, numeric,  # noqa: F401
                         pretty_units, short, sweep_dim)

_need, _numeric, _converged_mask = need, numeric, converged_mask

# ----------------------------------------------------------------- aerodynamics
@style.styled
def aero_figure(aero: xr.Dataset, markers=None):
    """CL, CD, L/D and Cm(CG) against alpha: model curves of every coefficient set
    (solid: Polhamus eq. 1 / eq. 2 / eq. 3; dashed: the linear lift law of Fig. 19
    when present) and the digitized points of the external data (markers).
    aero.nc contract: CL, CD, LD, Cm_cg (set, alpha); ext_alpha_CL, ext_CL,
    ext_alpha_CD, ext_CD (or one shared ext_alpha)."""
    _need(aero, "CL", "aero.nc", "CD", "alpha")
    fig, axes = style.figure(1, 4, height=3.3)
    sets = [str(s) for s in aero["set"].values] if "set" in aero.dims else [None]
    alpha = aero["alpha"].values
    panels = [("CL", "lift coefficient $C_L$"), ("CD", "drag coefficient $C_D$"),
              ("LD", "lift-to-drag ratio $L/D$"), ("Cm_cg", "pitching moment $C_m$(CG)")]
    lo, hi = _fit_range(aero)
    inside = (alpha >= lo - 1e-9) & (alpha <= hi + 1e-9)
    shown = alpha <= hi + 15.0          # the models beyond the fit, dotted, to 15 deg past it
    for ax, (name, title) in zip(axes.ravel(), panels):
        if name not in aero:
            if name == "LD":
                curve = aero["CL"] / aero["CD"]
            else:
                ax.text(0.5, 0.5, f"'{name}' not in aero.nc", ha="center", transform=ax.transAxes)
                ax.set_title(title)
                continue
        else:
            curve = aero[name]
        for i, s in enumerate(sets):
            y = curve.sel(set=s).values if s is not None else curve.values
            ax.plot(alpha[inside], y[inside], color=style.COLORS[i], label=f"model, {s} set" if s else "model",
                    **style.FIT_LINE)
            out = shown & ~inside
            ax.plot(np.where(out, alpha, np.nan), np.where(out, y, np.nan), color=style.COLORS[i], linestyle=":",
                    linewidth=1.0, label="model beyond the fitted range" if i == 0 else None)
            if name == "CL" and "CL_linear" in aero:
                yl = aero["CL_linear"].sel(set=s).values if s is not None else aero["CL_linear"].values
                ax.plot(alpha[inside], yl[inside], color=style.COLORS[i], linestyle="--", linewidth=0.9,
                        label=f"linear law, {s} set" if s else "linear law")
        ext = _ext_points(aero, name)
        if ext is not None:
            ax.plot(ext[0], ext[1], color=style.COLORS[6], label="digitized data (external)", **style.DATA_MARKER)
        ax.set_xlim(float(alpha.min()), float(alpha[shown].max()))
        if name == "CL":
            top = np.nanmax(np.abs(np.asarray(curve.values)[..., shown]))
            ax.set_ylim(min(-0.2, float(np.nanmin(curve.values))) - 0.05, 1.15 * top if np.isfinite(top) else None)
        if name == "LD":
            ax.set_ylim(-2, 1.4 * max(1.0, float(np.nanmax(np.where(shown[None, :], curve.values, np.nan)))))
        if name in ("CD", "Cm_cg"):
            vals = np.asarray(curve.values, dtype=float)[..., shown]
            pts = ext[1] if ext is not None else np.array([])
            both = np.concatenate([vals.ravel(), np.asarray(pts, dtype=float).ravel()])
            both = both[np.isfinite(both)]
            if both.size:
                pad = 0.08 * (both.max() - both.min() or 1.0)
                ax.set_ylim(both.min() - pad, both.max() + pad)
        ax.set_title(title)
        ax.set_xlabel(r"$\alpha$ [deg]")
        ax.set_ylabel(name.replace("_cg", "(CG)"))
        ax.axhline(0.0, color="0.5", linewidth=0.6)
    where = {name: (ax, aero[name].attrs.get("units", "1") if name in aero else "1")
             for ax, (name, _) in zip(axes.ravel(), panels)}
    where["Cm"] = where["Cm_cg"]
    drawn = _overlay_panels(fig, where.get, markers, aero["alpha"].attrs.get("units", "degree"), None, {})
    # one legend under the panels (issue 30: in the lift panel it lay on the data), the paper's markers with it
    handles, labels = axes.ravel()[0].get_legend_handles_labels()
    hs = handles + overlay.legend_handles(drawn)
    fig.legend(handles=hs, labels=labels + [h.get_label() for h in hs[len(handles):]], loc="outside lower center",
               ncols=min(len(hs), 5), frameon=False)
    return fig


def _fit_range(aero: xr.Dataset) -> tuple[float, float]:
    """The angle-of-attack range the coefficients are fitted on (attribute ``external_fit_range_deg``
    "lo..hi" of aero.nc), else that of the digitized points, else the whole sweep [deg]."""
    txt = str(aero.attrs.get("external_fit_range_deg", ""))
    if ".." in txt:
        try:
            lo, hi = (float(x) for x in txt.split("..", 1))
            return lo, hi
        except ValueError:
            pass
    for n in ("ext_CL_residual_alpha", "ext_alpha_CL", "ext_alpha"):
        if n in aero and aero[n].size:
            v = np.asarray(aero[n].values, dtype=float)
            return float(np.nanmin(v)), float(np.nanmax(v))
    a = aero["alpha"].values
    return float(a.min()), float(a.max())


def _ext_points(aero: xr.Dataset, name: str):
    """(alpha, value) of the digitized points for a panel, or None."""
    def pts(coef):
        a_name = f"ext_alpha_{coef}" if f"ext_alpha_{coef}" in aero else "ext_alpha"
        if a_name not in aero or f"ext_{coef}" not in aero:
            return None
        a = np.asarray(aero[a_name].values, dtype=float).ravel()
        y = np.asarray(aero[f"ext_{coef}"].values, dtype=float).ravel()
        return (a, y) if a.shape == y.shape else None

    if name == "LD":
        cl, cd = pts("CL"), pts("CD")
        if cl is None or cd is None:
            return None
        order = np.argsort(cl[0])
        inside = (cd[0] >= cl[0].min()) & (cd[0] <= cl[0].max()) & (cd[1] > 0)
        a = cd[0][inside]
        return a, np.interp(a, cl[0][order], cl[1][order]) / cd[1][inside]
    if name in ("CL", "CD"):
        return pts(name)
    return pts(name) if f"ext_{name}" in aero else None


# ----------------------------------------------------------------- sweeps with the paper's values
#: panels of the trimmed sweep (paper Figs 12, 20-24): (panel name, variables, title)
TRIM_PANELS = (
    ("alpha", ("alpha",), r"aircraft AoA $\alpha$ (= pitch)"),
    ("alpha_w", ("alpha_w",), r"effective wing AoA $\alpha_w$ (Fig. 21)"),
    ("delta_m", ("delta_m",), r"elevon $\delta_m$ (Fig. 22)"),
    ("V_R", ("V_R",), "slipstream velocity $V_R$ (Fig. 23)"),
    ("power", ("power",), "electrical power (Fig. 12)"),
    ("forces", ("thrust", "N_p"), "propeller forces (Fig. 24)"),
    ("N_p_share", ("N_p_share",), "propellers' share of the vertical force"),
)
#: panels of the tunnel-condition sweep (flaps at 0, moment left unbalanced; paper sec. 3)
TUNNEL_PANELS = (
    ("alpha", ("alpha",), r"aircraft AoA $\alpha$ (Fig. 11)"),
    ("power", ("power",), "electrical power (Fig. 12)"),
    ("forces", ("thrust", "N_p"), "propeller forces"),
    ("N_p_share", ("prop_vertical_share", "N_p_share"), "propellers' share of the vertical force (Fig. 13)"),
    ("M_cg", ("M_cg",), "pitching moment at the CG, flaps at 0°"),
    ("V_R", ("V_R",), "slipstream velocity $V_R$"),
)
#: marker panel -> variable of the artifact (when the names differ)
PANEL_ALIASES = {"z": "altitude", "Cm": "Cm_cg", "N_p_share": "prop_vertical_share"}


def _panel_of(name: str, panels) -> str | None:
    for p, variables, _ in panels:
        if name == p or name in variables or PANEL_ALIASES.get(name) in variables:
            return p
    return None


def _overlay_panels(fig, ax_of, markers, x_unit, y_units, curves):
    """Draw each panel's markers; record the rest as listed (panel absent)."""
    drawn = []
    for panel, ms in M.by_panel(markers or []).items():
        key = ax_of(panel)
        if key is None:
            for m in ms:
                if m.shape != "listed":
                    m.shape, m.reason = "listed", f"panel '{panel}' is not in the artifact"
            overlay.listed(fig, ms)
            continue
        ax, yu = key
        drawn += overlay.draw(ax, ms, x_unit, yu, curve=curves.get(panel) or curves.get(id(ax)))
        overlay.listed(fig, ms)
    return drawn


@style.styled
def curves_figure(ds: xr.Dataset, dim: str, panels, artifact: str, markers=None, ncols: int = 4,
                  height_per_row: float = 2.45):
    """One panel per entry of ``panels`` ((name, variables, title); absent variables skipped)
    over ``dim``, unconverged points as crosses, the paper's values (``markers``) on top.
    Markers whose panel names a numeric variable over ``dim`` not listed get a panel of their own."""
    if dim not in ds.dims:
        raise ValueError(f"{artifact}: dimension '{dim}' absent (dims {dict(ds.sizes)})")
    present = [(p, tuple(v for v in vs if v in ds and ds[v].dims == (dim,)), t) for p, vs, t in panels]
    present = [x for x in present if x[1]]
    for panel in sorted({m.panel for m in (markers or [])}):
        var = PANEL_ALIASES.get(panel, panel)
        if _panel_of(panel, present) is None and var in ds and ds[var].dims == (dim,) and numeric(ds[var]):
            present.append((panel, (var,), ds[var].attrs.get("long_name", var)))
    if not present:
        raise ValueError(f"{artifact}: none of {[v for _, vs, _ in panels for v in vs]} over '{dim}' to plot")
    ncols = min(ncols, len(present))
    nrows = math.ceil(len(present) / ncols)
    fig, axes = style.figure(nrows, ncols, height=height_per_row * nrows + 0.4)
    axes = np.atleast_1d(axes).ravel()
    ok = converged_mask(ds, dim)
    x = np.asarray(ds[dim].values, dtype=float)
    x_unit = ds[dim].attrs.get("units", "")
    where, curves = {}, {}
    for ax, (p, variables, title) in zip(axes, present):
        for i, v in enumerate(variables):
            y = np.asarray(ds[v].values, dtype=float)
            ax.plot(x[ok], y[ok], color=style.COLORS[i], label=v, marker=".", markersize=2.5)
            if (~ok).any():
                ax.plot(x[~ok], y[~ok], "x", color=style.COLORS[1], markersize=4,
                        label="not converged" if i == 0 else None)
            curves.setdefault(p, (x[ok], y[ok]))
        if p == "V_R" and dim in ("V",):
            ax.plot(x, x, color="0.55", linestyle=":", linewidth=0.9, label="V")
        units = ds[variables[0]].attrs.get("units", "")
        where[p] = (ax, units)
        ax.set_title(title)
        ax.set_xlabel(label(ds[dim], dim))
        ax.set_ylabel(f"[{pretty_units(units)}]")
        if len(variables) > 1 or p == "V_R":
            ax.legend(loc="best")
    for ax in axes[len(present):]:
        ax.remove()
    drawn = _overlay_panels(fig, lambda name: where.get(_panel_of(name, present)), markers, x_unit, None, curves)
    _legend(axes[0], drawn)
    return fig


def _legend(ax, drawn, shapes=None, labels=None):
    """The paper-marker legend, outside the axes at the figure's bottom."""
    hs = overlay.legend_handles(drawn, shapes, labels)
    if hs:
        ax.figure.legend(handles=hs, loc="outside lower center", ncols=len(hs), frameon=False)


@style.styled
def trim_figure(trim: xr.Dataset, markers=None):
    """Equilibrium transition against the airspeed (paper Figs 12, 20-24): pitch, effective
    wing AoA, elevon, slipstream velocity, power and propeller forces; unconverged points
    as crosses; the paper's values as markers.  trim.nc contract (dim V)."""
    need(trim, "alpha", "trim.nc", "alpha_w", "delta_m", "V_R", "power")
    return curves_figure(trim, "V", TRIM_PANELS, "trim.nc", markers=markers, ncols=3)


@style.styled
def tunnel_figure(tunnel: xr.Dataset, markers=None):
    """Tunnel-condition sweep (flaps held at 0, forces balanced, moment left unbalanced) against
    the airspeed, with the paper's section-3 values.  tunnel.nc (dim V)."""
    dim = "V" if "V" in tunnel.dims else sorted(tunnel.dims)[0]
    return curves_figure(tunnel, dim, TUNNEL_PANELS, "tunnel.nc", markers=markers, ncols=3)


# ----------------------------------------------------------------- poles
def _pole_arrays(ds: xr.Dataset, re: str, im: str):
    da_re, da_im = ds[re], ds[im]
    dim = sweep_dim(da_re)
    s = ds[dim].values
    R = np.asarray(da_re.transpose(dim, ...).values, dtype=float)
    I = np.asarray(da_im.transpose(dim, ...).values, dtype=float)
    S = np.broadcast_to(s[:, None], R.shape)
    return dim, s, R, I, S


@style.styled
def pole_map_figure(ds: xr.Dataset, artifact: str = "modes.nc", re: str = "eig_real", im: str = "eig_imag",
                    background: xr.Dataset | None = None, title: str = "poles", markers=None):
    """Pole map over the sweep (colour = sweep value, like the paper's Fig. 25):
    full view and a zoom on the slow poles near the imaginary axis.  ``background``
    (an open-loop modes dataset) is drawn in light grey when given.  ``markers``: the
    paper's roots (pole panels such as ``eig_13``: published at V = 13; ``eig_hover``:
    at the sweep value nearest 0), drawn with error bars (the tolerances) on both views,
    with the model's poles at that sweep point as filled black symbols."""
    need(ds, re, artifact, im)
    dim, s, R, I, S = _pole_arrays(ds, re, im)
    units = ds[dim].attrs.get("units", "")
    if not units and background is not None and dim in background.coords:
        units = background[dim].attrs.get("units", "")
    units = pretty_units(units) if units else ""
    fig, axes = style.figure(1, 2, height=4.2)
    norm = Normalize(vmin=float(np.nanmin(s)), vmax=float(np.nanmax(s)))
    finite = np.isfinite(R) & np.isfinite(I)
    mag = np.hypot(R, I)[finite]
    zoom = float(np.nanpercentile(mag, 50)) * 1.5 if mag.size else 1.0
    zoom = zoom if zoom > 0 else 1.0
    if mag.size:   # the zoom holds the slow poles: never an empty panel (issue 21)
        Rf, If = np.abs(R[finite]), np.abs(I[finite])
        if not ((Rf <= zoom) & (If <= zoom)).any():
            zoom = 1.15 * float(np.min(np.maximum(Rf, If)))
    roots = [m for m in (markers or []) if m.shape == "pole"]
    if roots:
        far = max(max(abs(m.published) + m.tolerance, abs(m.imag) + m.imag_tolerance) for m in roots)
        zoom = max(zoom, min(1.15 * far, 3 * zoom))
    bg = None
    if background is not None and "eig_real" in background:
        _, _, bR, bI, _ = _pole_arrays(background, "eig_real", "eig_imag")
        bg = (bR.ravel(), bI.ravel())
    panels = sorted({m.panel for m in roots})
    shapes = {p: overlay.POLE_SHAPES[i % len(overlay.POLE_SHAPES)] for i, p in enumerate(panels)}
    targets = {p: M.sweep_target(p, s) for p in panels}
    labels = {p: f"paper, {dim} = {s[k]:g} {units}".strip() if k is not None else f"paper ({p})"
              for p, k in targets.items()}
    sc = None
    for k, ax in enumerate(axes):
        if bg is not None:
            ax.scatter(bg[0], bg[1], s=6, color="0.8", marker=".", label="open loop", zorder=1)
        sc = ax.scatter(R[finite], I[finite], c=S[finite], cmap=style.SWEEP_CMAP, norm=norm, s=7, zorder=2)
        for idx, col, lab in ((0, style.COLORS[0], f"{dim} = {s[0]:g} {units}"),
                              (-1, style.COLORS[1], f"{dim} = {s[-1]:g} {units}")):
            ax.scatter(R[idx], I[idx], s=36, facecolors="none", edgecolors=col, linewidths=1.0, label=lab, zorder=3)
        for p in panels:
            i = targets[p]
            if i is not None and i not in (0, len(s) - 1):
                ax.scatter(R[i], I[i], s=22, color="k", marker=shapes[p], zorder=4,
                           label=f"model, {dim} = {s[i]:g} {units}" if k == 0 else None)
        ax.axvline(0.0, color="0.3", linewidth=0.7)
        ax.axhline(0.0, color="0.3", linewidth=0.7)
        ax.set_xlabel("real part [rad/s]")
        ax.set_ylabel("imaginary part [rad/s]")
        if k == 1:
            # the box of the poles inside |λ| <= zoom (and the paper's roots there), never wider than the full
            # view in either direction (issue 30: a square ±zoom window showed less than "all" in y)
            re_in, im_in = _inside(R[finite], I[finite], zoom)
            for m in roots:
                if math.hypot(m.published, m.imag) <= zoom:
                    re_in = np.append(re_in, [m.published - m.tolerance, m.published + m.tolerance])
                    im_in = np.append(im_in, [abs(m.imag) + m.imag_tolerance])
            if re_in.size:
                lo, hi = min(float(re_in.min()), 0.0), max(float(re_in.max()), 0.0)
                pad = 0.08 * ((hi - lo) or zoom)
                ax.set_xlim(lo - pad, hi + pad)
                top = float(np.abs(im_in).max())
                ax.set_ylim(*((-1.15 * top, 1.15 * top) if top > 0 else (-0.1 * zoom, 0.1 * zoom)))
            else:
                ax.set_xlim(-zoom, zoom)
                ax.set_ylim(-zoom, zoom)
            ax.set_title(f"{title}: zoom on the poles with |λ| ≤ {zoom:.3g} rad/s")
        else:
            ax.set_title(f"{title}: all")
    drawn = overlay.draw_poles(axes, roots, shapes)
    rest = [m for m in (markers or []) if m.shape != "pole"]
    for m in rest:
        m.reason = m.reason or f"not a root in rad/s (unit '{m.unit}'): judged from the poles, listed"
        m.shape = "listed"
    overlay.listed(fig, rest)
    axes[0].legend(loc="best")
    _legend(axes[0], drawn, shapes, labels)
    fig.colorbar(sc, ax=list(axes), label=f"{dim} [{pretty_units(units)}]", shrink=0.9)
    return fig


def _inside(re, im, r):
    """The poles (real, imaginary parts) inside the disk |λ| <= r."""
    re, im = np.asarray(re, dtype=float).ravel(), np.asarray(im, dtype=float).ravel()
    keep = np.isfinite(re) & np.isfinite(im) & (np.hypot(re, im) <= r)
    return re[keep], im[keep]


# ----------------------------------------------------------------- time histories and sweeps
#: series drawn in the panel of another one (reference and response together)
OVERLAY = {"V_ref": "airspeed"}
#: preferred panel order of the transition time histories
TH_ORDER = ("airspeed", "theta", "alpha_w", "alpha", "altitude", "delta_m", "thrust", "q", "u", "w",
            "controller_mode")


@style.styled
def time_history_figure(sim: xr.Dataset, artifact: str = "sim.nc", dim: str = "time", max_lines: int = 8,
                        markers=None, ncols: int = 4):
    """Time histories: one panel per numeric variable over ``time``; a variable with
    further dimensions (e.g. case, loop) gets one line per combination of their
    labels.  ``V_ref`` is drawn with the airspeed; the ``switch_time`` attribute
    (controller commutation), when present, as a dashed vertical line."""
    if dim not in sim.dims:
        raise ValueError(f"{artifact}: no '{dim}' dimension (dims {dict(sim.sizes)})")
    names = [n for n in sim.data_vars if dim in sim[n].dims and _numeric(sim[n]) and sim[n].ndim <= 3]
    if not names:
        raise ValueError(f"{artifact}: no variable over '{dim}' to plot (has {sorted(sim.data_vars)})")
    panels = [n for n in names if not (n in OVERLAY and OVERLAY[n] in names)]
    panels = sorted(panels, key=lambda n: (TH_ORDER.index(n) if n in TH_ORDER else len(TH_ORDER), n))
    # a variable whose elements have different units (e.g. the pitch pulse's control: rad/s and rad inputs,
    # "units_comment: input unit (input_unit)") gets one panel per unit, labelled with it (issue 30)
    split = {n: _unit_groups(sim, n, dim) for n in panels}
    entries = [(n, sel, unit) for n in panels for sel, unit in (split[n] or [(None, None)])]
    ncols = max(1, min(ncols, len(entries)))
    nrows = math.ceil(len(entries) / ncols)
    fig, axes = style.figure(nrows, ncols, height=1.8 * nrows + 0.45)
    axes = np.atleast_1d(axes).ravel()
    t = sim[dim].values
    switch = sim.attrs.get("switch_time")
    first_ax = {}
    for ax, (n, sel, unit) in zip(axes, entries):
        first_ax.setdefault(n, ax)
        series = [n] + ([o for o, target in OVERLAY.items() if target == n and o in names] if sel is None else [])
        k, drawn_lines = 0, []
        for name in series:
            da = sim[name].transpose(dim, ...)
            if sel is not None:
                da = da.isel(sel)
            others = [d for d in da.dims if d != dim]
            combos = list(np.ndindex(*[da.sizes[d] for d in others])) if others else [()]
            for combo in combos[:max_lines]:
                y = np.asarray(da.isel({d: c for d, c in zip(others, combo)}).values, dtype=float)
                tag = ", ".join(str(da[d].values[c]) if d in da.coords else f"{d}={c}" for d, c in zip(others, combo))
                lab = name if not tag else (tag if len(series) == 1 else f"{name}: {tag}")
                style_kw = dict(color=style.COLORS[k % len(style.COLORS)], linewidth=1.1 if k == 0 else 1.0,
                                linestyle="-" if name == n else "--")
                if name == "controller_mode" or sim[name].dtype.kind in "iub":
                    ax.step(t, y, where="post", label=lab, **style_kw)
                else:
                    ax.plot(t, y, label=lab, **style_kw)
                drawn_lines.append((lab, y, style_kw["color"]))
                k += 1
        clip_initial_jumps(ax, t, drawn_lines, unit if unit is not None else sim[n].attrs.get("units", ""))
        if switch is not None:
            try:
                ax.axvline(float(switch), color="0.4", linestyle=":", linewidth=0.9)
            except (TypeError, ValueError):
                pass
        ax.set_title(sim[n].attrs.get("long_name", n), fontsize=8)
        ax.set_ylabel(short(sim[n], n) if unit is None else f"{n} [{pretty_units(unit)}]")
        ax.set_xlabel(f"{dim} [{sim[dim].attrs.get('units', 's')}]")
        if k > 1:
            ax.legend(loc="best", fontsize=6.5)
    for ax in axes[len(entries):]:
        ax.remove()
    where = {n: (ax, sim[n].attrs.get("units", "")) for n, ax in first_ax.items()}
    curves = {n: (t, np.asarray(sim[n].values, dtype=float)) for n in panels if sim[n].ndim == 1}
    for p in {m.panel for m in (markers or [])}:
        alias = PANEL_ALIASES.get(p, p)
        if alias in where:
            where.setdefault(p, where[alias])
            if alias in curves:
                curves.setdefault(p, curves[alias])
    drawn = _overlay_panels(fig, where.get, markers, sim[dim].attrs.get("units", "s"), None, curves)
    if drawn:
        _legend(axes[0], drawn)
    return fig


#: a line whose largest magnitude is its first sample and exceeds this many times every other line's of its
#: panel is a jump at t = 0 that would flatten the others (issue 30: the pitch pulse's Omega_duct, -K x(0))
JUMP_RATIO = 5.0


def initial_jumps(ys, ratio: float = JUMP_RATIO) -> tuple[list[int], tuple[float, float] | None]:
    """Which lines of a panel jump at the first sample far beyond the others: ``(indices, (lo, hi))`` with
    the y range of the other lines, or ``([], None)``.  A line qualifies when its largest |y| is its first
    sample and exceeds ``ratio`` times the largest |y| of every line that does not qualify."""
    peaks = [float(np.nanmax(np.abs(y))) if np.isfinite(y).any() else 0.0 for y in ys]
    at_start = [bool(np.isfinite(y).any() and abs(float(y[0])) >= p - 1e-12 * max(p, 1.0)) for y, p in zip(ys, peaks)]
    order = sorted(range(len(ys)), key=lambda i: -peaks[i])
    for cut in range(1, len(order)):
        big, rest = order[:cut], order[cut:]
        top_rest = max(peaks[i] for i in rest)
        if all(at_start[i] for i in big) and top_rest > 0 and peaks[order[cut - 1]] > ratio * top_rest:
            lo = min(float(np.min([np.nanmin(ys[i]) for i in rest])), 0.0)
            hi = max(float(np.max([np.nanmax(ys[i]) for i in rest])), 0.0)
            pad = 0.12 * (hi - lo or 1.0)
            return sorted(big), (lo - pad, hi + pad)
    return [], None


def clip_initial_jumps(ax, t, lines, unit: str = "") -> list[str]:
    """Clip ``ax`` to the range of its other lines when some jump at t = 0 (:func:`initial_jumps`) and
    write each clipped peak's value at the edge it leaves by; ``lines`` = [(label, y, colour)].  The data
    are drawn whole; only the view is clipped.  Returns the notes written."""
    big, lim = initial_jumps([y for _, y, _ in lines])
    if not big or lim is None:
        return []
    ax.set_ylim(*lim)
    notes, seen = [], set()
    for i in big:
        lab, y, color = lines[i]
        v = float(y[0])
        text = f"{lab.split(', ')[-1]}: {v:.4g} {style.unit_text(unit)} at t = {float(t[0]):g}, off the axis".replace(" :", ":")
        if text in seen:
            continue
        seen.add(text)
        up = v > 0
        ax.annotate(text, (float(t[0]), lim[1] if up else lim[0]), xytext=(6, -2 - 9 * len(notes) if up else 2 + 9 * len(notes)),
                    textcoords="offset points", ha="left", va="top" if up else "bottom", fontsize=6.5, color=color,
                    arrowprops=dict(arrowstyle="-|>", color=color, linewidth=0.8, shrinkA=0, shrinkB=0) if not notes else None,
                    annotation_clip=False, zorder=8)
        notes.append(text)
    ax.figure.__dict__.setdefault("clipped_peaks", []).extend(notes)
    return notes


def jumps_of(sim: xr.Dataset, name: str, dim: str = "time") -> list[tuple[str, float, str]]:
    """``[(element, value at t0, unit)]`` of the lines of ``name`` that :func:`time_history_figure` clips
    (:func:`initial_jumps`, per panel of one unit), for a caption that says so."""
    if name not in sim or dim not in sim[name].dims:
        return []
    out = []
    for sel, unit in (_unit_groups(sim, name, dim) or [(None, sim[name].attrs.get("units", ""))]):
        da = sim[name].transpose(dim, ...)
        da = da.isel(sel) if sel is not None else da
        others = [d for d in da.dims if d != dim]
        combos = list(np.ndindex(*[da.sizes[d] for d in others])) if others else [()]
        ys = [np.asarray(da.isel({d: c for d, c in zip(others, combo)}).values, dtype=float) for combo in combos]
        big, _ = initial_jumps(ys)
        for i in big:
            tag = str(da[others[-1]].values[combos[i][-1]]) if others and others[-1] in da.coords else name
            if tag not in [o[0] for o in out]:
                out.append((tag, float(ys[i][0]), str(unit)))
    return out


def _unit_groups(sim: xr.Dataset, name: str, dim: str):
    """``[({coord dim: [indices]}, unit)]`` when ``name`` has a dimension ``d`` whose coordinate
    ``<d>_unit`` gives its elements more than one unit; None otherwise."""
    da = sim[name]
    for d in da.dims:
        if d == dim:
            continue
        cu = f"{d}_unit"
        if cu in sim.coords and sim[cu].dims == (d,):
            units = [str(u) for u in sim[cu].values]
            if len(set(units)) > 1:
                return [({d: [i for i, x in enumerate(units) if x == u]}, u) for u in dict.fromkeys(units)]
    return None


@style.styled
def sweep_panels_figure(ds: xr.Dataset, dim: str, artifact: str, variables: list[str] | None = None,
                        titles: dict | None = None, markers=None):
    """One panel per unit: every numeric 1-D variable over ``dim`` with that unit
    (e.g. hover thrusts in N and the duct angle in degree against the pitch)."""
    if dim not in ds.dims:
        raise ValueError(f"{artifact}: dimension '{dim}' absent (dims {dict(ds.sizes)})")
    names = variables or [n for n in sorted(ds.data_vars) if ds[n].dims == (dim,) and _numeric(ds[n])
                          and ds[n].dtype != bool and n not in ("converged", "residual", "nfev")]
    names = [n for n in names if n in ds]
    if not names:
        raise ValueError(f"{artifact}: no variable over '{dim}' to plot (has {sorted(ds.data_vars)})")
    groups: dict[str, list[str]] = {}
    for n in names:
        groups.setdefault(ds[n].attrs.get("units", ""), []).append(n)
    units = sorted(groups)
    fig, axes = style.figure(1, len(units), height=3.0)
    axes = np.atleast_1d(axes)
    x = ds[dim].values
    ok = _converged_mask(ds, dim)
    for ax, u in zip(axes, units):
        for i, n in enumerate(groups[u]):
            y = np.asarray(ds[n].values, dtype=float)
            ax.plot(x[ok], y[ok], color=style.COLORS[i % len(style.COLORS)], marker=".", markersize=3,
                    label=n)
            if (~ok).any():
                ax.plot(x[~ok], y[~ok], "x", color=style.COLORS[1], markersize=4)
        ax.set_xlabel(label(ds[dim], dim))
        ax.set_ylabel(f"[{pretty_units(u)}]")
        ax.set_title((titles or {}).get(u, ", ".join(groups[u])))
        ax.legend(loc="best")
    where = {n: (ax, u) for ax, u in zip(axes, units) for n in groups[u]}
    curves = {n: (x[ok], np.asarray(ds[n].values, dtype=float)[ok]) for n in names}
    drawn = _overlay_panels(fig, where.get, markers, ds[dim].attrs.get("units", ""), None, curves)
    _legend(axes[0], drawn)
    return fig


@style.styled
def bemt_figure(bemt: xr.Dataset, artifact: str = "bemt.nc"):
    """Thrust against rotor speed for both propulsion units: one panel per thrust
    variable (units N) over its rotor-speed dimension (name containing 'rpm' or
    'omega'); one line per value of any other dimension (e.g. the axial speed)."""
    thrusts = [n for n in sorted(bemt.data_vars) if bemt[n].attrs.get("units") == "N" and _numeric(bemt[n])
               and any(("rpm" in d or "omega" in d.lower()) for d in bemt[n].dims) and bemt[n].ndim <= 2]
    if not thrusts:
        raise ValueError(f"{artifact}: no thrust variable (units 'N' over a rotor-speed dimension) to plot "
                         f"(has {sorted(bemt.data_vars)})")
    fig, axes = style.figure(1, len(thrusts), height=3.1)
    axes = np.atleast_1d(axes)
    for ax, n in zip(axes, thrusts):
        da = bemt[n]
        d = [x for x in da.dims if "rpm" in x or "omega" in x.lower()][0]
        x = bemt[d].values if d in bemt.coords else np.arange(bemt.sizes[d])
        others = [o for o in da.dims if o != d]
        if others:
            o = others[0]
            ov = bemt[o].values if o in bemt.coords else np.arange(bemt.sizes[o])
            pick = np.unique(np.linspace(0, ov.size - 1, min(ov.size, 6)).round().astype(int))
            norm = Normalize(vmin=float(np.min(ov)), vmax=float(np.max(ov)) if ov.size > 1 else float(ov[0]) + 1)
            cmap = matplotlib_cmap(style.SWEEP_CMAP)
            ou = pretty_units(bemt[o].attrs.get("units", "")) if o in bemt.coords else ""
            for k in pick:
                ax.plot(x, da.isel({o: int(k)}).transpose(d).values, color=cmap(norm(ov[k])),
                        label=f"{o} = {ov[k]:g} {ou}".strip())
        else:
            ax.plot(x, da.values, color=style.COLORS[0], label=n)
        hover = f"{d}_hover"
        if hover in bemt and bemt[hover].ndim == 1:
            hd = bemt[hover].dims[0]
            hv = bemt[hd].values if hd in bemt.coords else np.arange(bemt.sizes[hd])
            k = int(np.argmin(np.abs(hv))) if np.issubdtype(np.asarray(hv).dtype, np.number) else 0
            val = float(bemt[hover].values[k])
            if np.isfinite(val):
                ax.axvline(val, color=style.COLORS[1], linestyle="--", linewidth=0.9,
                           label=f"hover ({hd} = {hv[k]:g}): {val:,.0f} {bemt[hover].attrs.get('units', '')}".replace(",", " "))
        ax.set_xlabel(label(bemt[d], d) if d in bemt.coords else d)
        ax.set_ylabel(f"{n} [N]")
        ax.set_title(_mathtext(da.attrs.get("long_name", n)), fontsize=8)
        ax.legend(loc="best")
    return fig


#: formulas of the artifacts' long names as matplotlib mathtext (issue 30: "rho A (Omega R)^2 C_T" printed raw)
MATHTEXT = {"rho A (Omega R)^2 C_T": r"$\rho A (\Omega R)^2 C_T$", "eta (C_T,u + C_T,l)": r"$\eta\,(C_{T,u} + C_{T,l})$",
            "eta C_T,rotor": r"$\eta\, C_{T,\mathrm{rotor}}$"}


def _mathtext(text: str) -> str:
    """A long name with its formula typeset (:data:`MATHTEXT`), the words as they are."""
    out = str(text)
    for raw, tex in MATHTEXT.items():
        out = out.replace(raw, tex)
    return out


def matplotlib_cmap(name):
    import matplotlib
    return matplotlib.colormaps[name]


# ----------------------------------------------------------------- lift-law comparison and schedule check
@style.styled
def lift_law_figure(trim: xr.Dataset, alt: xr.Dataset):
    """The equilibrium with both lift laws (Fig. 19 linear vs Polhamus eq. 1) against V:
    pitch, effective wing AoA, elevon and power. trim.nc and trim_alt.nc contracts (dim V)."""
    for ds, name in ((trim, "trim.nc"), (alt, "trim_alt.nc")):
        _need(ds, "alpha", name, "alpha_w", "delta_m", "power")
    fig, axes = style.figure(1, 4, height=2.6)
    for i, (ds, lab) in enumerate(((trim, trim.attrs.get("lift_law", "main")),
                                   (alt, alt.attrs.get("lift_law", "alternative")))):
        ok = _converged_mask(ds, "V")
        V = ds["V"].values
        for ax, var, title in zip(axes.ravel(), ("alpha", "alpha_w", "delta_m", "power"),
                                  (r"pitch $\alpha$ [deg]", r"$\alpha_w$ [deg]", r"$\delta_m$ [deg]", "P [W]")):
            ax.plot(V[ok], ds[var].values[ok], color=style.COLORS[i], label=f"{lab} lift law"
                    + (" (main)" if i == 0 else ""), linestyle="-" if i == 0 else "--")
            ax.set_title(title)
            ax.set_xlabel(style.axis_label("airspeed V", "m s-1"))
    axes.ravel()[0].legend(loc="best")
    return fig


@style.styled
def schedule_check_figure(sc: xr.Dataset):
    """Frozen-point closed loops between the design speeds (paper Fig. 29): largest real part
    and smallest damping ratio over the fine grid, design points marked. schedule_check.nc."""
    _need(sc, "fp_max_real", "schedule_check.nc", "fp_min_zeta", "on_design_grid")
    dim = [d for d in sc["fp_max_real"].dims][0]
    V = sc[dim].values
    on = sc["on_design_grid"].values.astype(bool)
    fig, axes = style.figure(1, 2, height=2.6)
    for ax, var, title, unit in ((axes[0], "fp_max_real", "largest real part", "rad s-1"),
                                 (axes[1], "fp_min_zeta", "smallest damping ratio", "1")):
        y = sc[var].values
        ax.plot(V, y, color=style.COLORS[0], label="interpolated gain, plant at V")
        ax.plot(V[on], y[on], "o", color="k", markersize=2.5, label="design points")
        ax.set_title(title)
        ax.set_ylabel(style.axis_label(var, unit))
        ax.set_xlabel(style.axis_label(f"airspeed {dim.replace('_fine', '')}", sc[dim].attrs.get("units", "")))
        fin = np.asarray(y, dtype=float)[np.isfinite(y)]
        if var == "fp_min_zeta":   # a damping near 1: three ticks of three decimals (long tick labels ran into the label)
            from matplotlib.ticker import FormatStrFormatter, MaxNLocator
            ax.yaxis.set_major_locator(MaxNLocator(3))
            ax.yaxis.set_major_formatter(FormatStrFormatter("%.3f"))
        if var == "fp_min_zeta" and fin.size and np.allclose(fin, 1.0, atol=1e-9):
            # a flat line at 1 says only this (issue 30: after an LQR edit the panel was flat at 1.000)
            ax.set_ylim(0.0, 1.1)
            ax.text(0.5, 0.45, "every closed-loop pole is real at every speed (ζ = 1)", transform=ax.transAxes,
                    ha="center", va="center", fontsize=7.5, color="0.25")
    axes[0].axhline(0.0, color=style.COLORS[1], linewidth=0.8)
    axes[0].legend(loc="best")
    return fig
