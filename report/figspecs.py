"""The report's figures: what each shows, its caption and table, and :func:`draw_vehicle`,
which draws them (with the paper's values from the validation table) into a manifest
that both the HTML and the PDF use (figures are drawn once, by the ``report_figures`` rule).

Only this module and :mod:`report.figures` / :mod:`report.overlay` / :mod:`report.style`
import matplotlib.
"""
from __future__ import annotations

import base64
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pandas as pd
import xarray as xr

from report import data as D
from report import figures, overlay, style, timefigures
from report import markers as M
from report.text import fmt


@dataclass
class FigureSpec:
    key: str
    figure_id: str                  # the id validation.csv's ``figure`` column uses ("" = none)
    needs: tuple[str, ...]          # artifact names (without vehicle) that must be present
    draw: Callable                  # (artifacts of this vehicle by short name, markers) -> Figure
    title: str
    caption: Callable | str         # str or (artifacts) -> str
    table: Callable | None = None   # (artifacts) -> list[dict]
    uses: tuple[str, ...] = field(default_factory=tuple)  # optional extra artifacts
    refs: tuple[str, ...] = field(default_factory=tuple)  # claims whose published value the drawing needs
    #                                                       (passed as ``published={claim_id: value}``)


def _n_converged(ds, dim):
    if "converged" in ds:
        c = np.asarray(ds["converged"].values).astype(bool)
        return f"{int(c.sum())} of {c.size} points converged"
    return f"{ds.sizes[dim]} points"


def _aero_caption(a):
    ds = a["aero"]
    sets = ", ".join(str(s) for s in ds["set"].values) if "set" in ds.dims else "model"
    # the range the panels show (the models to 15 deg past the fitted range, figures.aero_figure), not the sweep's
    alpha = ds["alpha"].values
    _, hi = figures._fit_range(ds)
    amin, amax = float(alpha.min()), float(alpha[alpha <= hi + 15.0].max())
    sel = ds.attrs.get("selected_set", "")
    return (f"Lift, drag, lift-to-drag ratio and pitching moment at the CG against the angle of attack "
            f"({amin:g}° to {amax:g}°, disk-area reference): solid lines are the models (Polhamus eq. 1, "
            f"polar eq. 2, Lamar eq. 3) with each coefficient set ({sets}), dashed the linear lift law of "
            f"Fig. 19; markers are the digitized wind-tunnel points of the external inverse-Zimmerman wing "
            f"to which the 'external' set is fitted (compare the paper's Figs 4-9). "
            + (f"Trim and everything after it use the '{sel}' set. " if sel else "")
            + "The table gives the coefficients with their standard errors.")


def _trim_caption(a):
    ds = a["trim"]
    return (f"Equilibrium transition (trimmed level flight, Fig. 19 system) against the airspeed, "
            f"V = {float(ds['V'].min()):g} to {float(ds['V'].max()):g} m/s ({_n_converged(ds, 'V')}; "
            f"crosses mark unconverged points): pitch (= aircraft AoA), effective wing AoA, elevon deflection, "
            f"slipstream velocity V_R with V dotted, electrical power and propeller forces (paper Figs 12, "
            f"20-24). " + PAPER_MARKS)


def _poles_caption(kind, dim_label, ref="as the paper's Fig. 25"):
    def cap(a):
        ds = a["modes"]
        dim = D.sweep_dim(ds["eig_real"])
        s = ds[dim].values
        return (f"{kind} poles of the linearized longitudinal model over {dim_label} "
                f"({dim} = {s.min():g} to {s.max():g} {ds[dim].attrs.get('units', '')}, {s.size} points), "
                f"colour = {dim} ({ref}); the circles mark both ends of the sweep. "
                f"Right: zoom on the slow poles near the imaginary axis. The table lists damping and "
                f"frequency of every mode at both ends.")
    return cap


def _cl_caption(dim_label):
    def cap(a):
        ds = a["lqr"]
        dim = D.sweep_dim(ds["cl_eig_real"])
        return (f"Closed-loop poles (A - B K with the LQR gains) over {dim_label} "
                f"({ds.sizes[dim]} points, colour = {dim})" + ("; grey: the open-loop poles." if a.get("modes") is not None
                                                                else "; the open-loop poles are not drawn (no modes.nc)."))
    return cap


def _sim_caption(text):
    def cap(a):
        key = [k for k in a if k.startswith("sim_")][0]
        t = a[key]["time"].values
        return f"{text} ({t.min():g} to {t.max():g} s, {t.size} samples)."
    return cap


def _pulse_caption(a):
    ds = a["sim_pitch_pulse"]
    t = ds["time"].values
    parts = [f"{d}: " + ", ".join(str(x) for x in ds[d].values) for d in ("case", "loop") if d in ds.coords]
    pulse = ds.attrs.get("pulse_deg")
    return (f"Response of the hover linear model to a {f'{float(pulse):g}° ' if pulse is not None else ''}pitch "
            f"disturbance ({t.min():g} to {t.max():g} s" + (f"; {'; '.join(parts)}" if parts else "")
            + "); the bracket on the pitch panel spans the period the paper measured in its tethered hover test "
            "(claim D000-EXP-PERIOD), drawn from the first pitch peak." + _jump_note(ds))


def _jump_note(ds) -> str:
    """The caption's word on a control panel clipped at t = 0 (figures.clip_initial_jumps, issue 30)."""
    jumps = figures.jumps_of(ds, "control")
    if not jumps:
        return ""
    vals = "; ".join(f"{name} {v:.4g} {style.unit_text(u)}" for name, v, u in jumps)
    return (f" The control at t = 0 is −K x(0), the LQR feedback on the initial pitch deviation: the state "
            f"starts displaced and the linear model has no actuator lag, so the control jumps there and decays "
            f"with the closed loop (a transient of the simulation, not a plotting artefact). Its largest jump "
            f"({vals}) is more than {figures.JUMP_RATIO:g} times every other line of its panel, so that panel "
            f"is clipped to the other lines and the jump's value is written at its edge; the artifact holds "
            f"the whole record.")


PAPER_MARKS = ("Diamonds with error bars: the paper's values at their abscissa (tolerance as the bar); dashed "
               "lines with a band: a published level or place without an abscissa; green pass, orange fail, "
               "grey any other status (fitted, shown, not reproducible); the numbers refer to the list below.")


def _pole_draw(kind):
    def draw(a, markers):
        if kind == "modes":
            return figures.pole_map_figure(a["modes"], "modes.nc", title="open loop", markers=markers)
        return figures.pole_map_figure(a["lqr"], "lqr.nc", re="cl_eig_real", im="cl_eig_imag",
                                       background=a.get("modes"), title="closed loop", markers=markers)
    return draw


MODE_COLUMNS = (("sweep", "sweep end"), ("mode", "mode"), ("label", "label"), ("dominant_state", "dominant state"),
                ("eig_real", "Re λ [rad/s]"), ("eig_imag", "Im λ [rad/s]"), ("wn", "ω_n [rad/s]"), ("zeta", "ζ"),
                ("period", "period [s]"), ("t_double_half", "t_2 (+) / t_½ (−) [s]"))


def _mode_table(a):
    rows = D.mode_table(a["modes"])
    return {"columns": [c[1] for c in MODE_COLUMNS],
            "numeric": [k in ("eig_real", "eig_imag", "wn", "zeta", "period", "t_double_half") for k, _ in MODE_COLUMNS],
            "rows": [[fmt(r[k], 4) if isinstance(r[k], float) else r[k] for k, _ in MODE_COLUMNS] for r in rows]}


def _coefficient_table(a):
    rows = D.coefficient_table(a["aero"])
    if not rows:
        return None
    sets = [k for k in rows[0] if k != "coefficient"]
    return {"columns": ["coefficient"] + [f"{s} set (value ± std. error)" for s in sets],
            "numeric": [False] + [True] * len(sets),
            "rows": [[r["coefficient"]] + [r[s] for s in sets] for r in rows]}


def _tunnel_caption(a):
    ds = a["tunnel"]
    dim = "V" if "V" in ds.dims else sorted(ds.dims)[0]
    return (f"Tunnel-condition sweep (the paper's section-3 runs: flaps held at 0°, forces balanced, pitching "
            f"moment computed and left unbalanced) against {dim} = {float(ds[dim].min()):g} to "
            f"{float(ds[dim].max()):g} {ds[dim].attrs.get('units', '')} ({_n_converged(ds, dim)}): the "
            f"section-3 claims (Figs 11-13) are judged on it, not on the trimmed sweep. " + PAPER_MARKS)


def _sim_markers_caption(text):
    base = _sim_caption(text)
    return lambda a: base(a) + " " + PAPER_MARKS


FIGURES: dict[str, list[FigureSpec]] = {
    "vertigo": [
        FigureSpec("aero", "vertigo-aero", ("aero",), lambda a, m: figures.aero_figure(a["aero"], markers=m),
                   "Aerodynamic coefficients", lambda a: _aero_caption(a) + " " + PAPER_MARKS,
                   table=_coefficient_table),
        FigureSpec("tunnel", "vertigo-tunnel", ("tunnel",), lambda a, m: figures.tunnel_figure(a["tunnel"], markers=m),
                   "Tunnel-condition sweep (flaps at 0°)", _tunnel_caption),
        FigureSpec("trim", "vertigo-trim", ("trim",), lambda a, m: figures.trim_figure(a["trim"], markers=m),
                   "Equilibrium transition", _trim_caption),
        FigureSpec("modes", "vertigo-poles", ("modes",), _pole_draw("modes"), "Longitudinal modes during transition",
                   lambda a: _poles_caption("Open-loop", "the airspeed")(a) + " Black filled symbols: the model's "
                   "poles at the speed of the published roots. " + PAPER_MARKS, table=_mode_table),
        FigureSpec("lqr", "vertigo-closed-loop", ("lqr",), _pole_draw("lqr"), "Closed-loop poles",
                   _cl_caption("the airspeed"), uses=("modes",)),
        FigureSpec("lift_law", "", ("trim", "trim_alt"),
                   lambda a, m: figures.lift_law_figure(a["trim"], a["trim_alt"]),
                   "Equilibrium with either lift law",
                   lambda a: (f"The equilibrium sweep with the lift law of the study "
                              f"('{a['trim'].attrs.get('lift_law', '')}', solid) and with the other one "
                              f"('{a['trim_alt'].attrs.get('lift_law', '')}', dashed: the trim of the model variant "
                              f"lift_polhamus, its k_N and eta fitted to the same calibration claims): pitch, "
                              f"effective wing AoA, "
                              f"elevon and electrical power against V. The "
                              f"validation table judges the solid one (config vertigo.aero.lift_law).")),
        FigureSpec("schedule_check", "", ("schedule_check",),
                   lambda a, m: figures.schedule_check_figure(a["schedule_check"]),
                   "Stability between design points",
                   lambda a: (f"Frozen-point closed loops A(V) - B(V) K(V) with the linearly interpolated gain "
                              f"on a grid {int(a['schedule_check'].attrs.get('fp_refine', 10))} times finer "
                              f"than the design grid, the plant linearised at its own equilibrium at every "
                              f"fine speed (as the paper's Fig. 29): worst real part "
                              f"{float(a['schedule_check']['fp_worst_max_real']):.4g} rad/s, smallest damping "
                              f"{float(a['schedule_check']['fp_worst_min_zeta']):.3g}.")),
        FigureSpec("sim_transition", "vertigo-transition", ("sim_transition",),
                   lambda a, m: timefigures.transition_figure(a["sim_transition"], "sim_transition.nc", markers=m),
                   "Transition time histories",
                   _sim_markers_caption("Nonlinear closed-loop transition with the gain-scheduled LQR, in the panels "
                                        "of the paper's Figs 30-33 (velocities; pitch and effective wing AoA; pitch "
                                        "rate; altitude) with the elevon and the controller mode; dotted: the "
                                        "controller switch")),
    ],
    "ducted": [
        FigureSpec("bemt", "", ("bemt",), lambda a, m: figures.bemt_figure(a["bemt"], "bemt.nc"),
                   "Thrust against rotor speed",
                   "BEMT thrust at the characteristic radial station against rotor speed for the lift fan and "
                   "the thrust duct, one line per axial freestream speed (colour)."),
        FigureSpec("trim_hover", "ducted-hover-balance", ("trim_hover",),
                   lambda a, m: figures.sweep_panels_figure(a["trim_hover"], "theta", "trim_hover.nc",
                                                            titles={"N": "thrusts", "degree": "angles"},
                                                            markers=m),
                   "Hover balance against pitch",
                   lambda a: (f"Hover equilibrium (three balance equations of the paper) against the pitch "
                              f"attitude: fan and duct thrusts and duct deflection "
                              f"({_n_converged(a['trim_hover'], 'theta')}). " + PAPER_MARKS)),
        FigureSpec("modes", "ducted-hover-roots", ("modes",), _pole_draw("modes"), "Hover root locus over pitch",
                   lambda a: _poles_caption("Open-loop", "the hover pitch attitude",
                                            "the paper's root locus over -5° to +10° of pitch, whose figure is "
                                            "not reproduced in its text")(a) + " " + PAPER_MARKS,
                   table=_mode_table),
        FigureSpec("lqr", "", ("lqr",), _pole_draw("lqr"), "Closed-loop poles",
                   _cl_caption("the hover pitch attitude"), uses=("modes",)),
        FigureSpec("sim_pitch_pulse", "", ("sim_pitch_pulse",),
                   lambda a, m, published=None: timefigures.pitch_pulse_figure(
                       a["sim_pitch_pulse"], "sim_pitch_pulse.nc", period=(published or {}).get("D000-EXP-PERIOD")),
                   "Pitch pulse response",
                   _pulse_caption, refs=("D000-EXP-PERIOD",)),
    ],
}


class FigureError(ValueError):
    """A figure cannot be drawn from its artifacts (message names the figure and the cause)."""


def _marker_row(m: M.Marker) -> dict:
    r = m.record()
    r["published_s"] = (f"{fmt(m.published)} {'+' if (m.imag or 0) >= 0 else '−'} {fmt(abs(m.imag))}i"
                        if m.shape == "pole" and m.imag else fmt(m.published))
    r["tolerance_s"] = fmt(m.tolerance, 3) + (f", {fmt(m.imag_tolerance, 3)}i" if m.shape == "pole" and m.imag_tolerance else "")
    r["reproduced_s"] = fmt(m.reproduced)
    return r


def figure_checks(fig) -> dict:
    """What a test can see of a drawn figure (issue 30): the texts whose boxes overlap in matplotlib's
    renderer, the paper's markers drawn on each other, the markers' numbers printed on data points, the
    markers whose place is outside their axes without a note at the edge, and every panel's abscissa
    range (a caption's stated range is checked against it)."""
    axes = [ax for ax in fig.axes if ax.get_visible() and ax.has_data()]
    return {"text_overlaps": [list(p) for p in style.overlapping_texts(fig)],
            "marker_overlaps": [list(p) for p in style.overlapping_markers(fig)],
            "labels_on_data": [list(p) for p in overlay.label_hits(fig)],
            "markers_unseen": [m.claim_id for m in getattr(fig, "claim_markers", [])
                               if m.extra.get("inside") is False and not m.extra.get("off_axis")],
            "xlims": [[float(v) for v in sorted(ax.get_xlim())] for ax in axes],
            "xlabels": [ax.get_xlabel() for ax in axes]}


def draw_vehicle(vehicle: str, artifacts: Mapping[str, xr.Dataset | None],
                 validation: pd.DataFrame | None = None, sources: Mapping[str, str] | None = None) -> list[dict]:
    """Draw every figure of ``vehicle`` (``artifacts`` by short name, e.g. ``"trim"``).

    Returns manifest entries ``{key, id, figure_id, title, needs, missing | (src, width, height,
    caption, table, markers, listed)}``: ``src`` is a PNG data URI; ``markers`` the paper's values
    drawn (:meth:`report.markers.Marker.record`, with their place in the image), ``listed`` the
    figure's claims that are not drawn as a value, each with the reason.  ``sources``: the file
    each artifact was read from, by short name (default ``results/<vehicle>/<name>.nc``); the
    figure's "Source:" names these, so it never names a file that is not an input.
    """
    sources = dict(sources or {})

    def src(n):
        return sources.get(n, f"results/{vehicle}/{n}.nc")

    out = []
    rows = validation if validation is not None else pd.DataFrame()
    for spec in FIGURES.get(vehicle, []):
        fd = {"key": spec.key, "id": f"fig-{vehicle}-{spec.key}", "figure_id": spec.figure_id,
              "title": spec.title, "needs": [src(n) for n in (*spec.needs, *spec.uses)
                                               if n in spec.needs or artifacts.get(n) is not None]}
        missing = [n for n in spec.needs if artifacts.get(n) is None]
        if missing:
            fd["missing"] = [src(n) for n in missing]
            out.append(fd)
            continue
        av = {n: artifacts.get(n) for n in (*spec.needs, *spec.uses)}
        marks = M.claim_markers(rows, spec.figure_id) if spec.figure_id and len(rows) else []
        try:
            if spec.refs:
                pub = {} if not len(rows) else {
                    str(c): float(v) for c, v in zip(rows["claim_id"], rows["published"]) if str(c) in spec.refs}
                fig = spec.draw(av, marks, published=pub)
            else:
                fig = spec.draw(av, marks)
            overlay.edge_notes(fig)         # a marker beyond the axes' limits: noted at their edge
            overlay.declutter(fig)          # the paper's marker numbers off each other and off the data
            png = style.png_bytes(fig)
            overlay.positions(fig)
            fd["caption"] = spec.caption(av) if callable(spec.caption) else spec.caption
            table = spec.table(av) if spec.table is not None else None
        except (KeyError, ValueError) as e:
            raise FigureError(f"figure '{spec.title}' of {vehicle}: {e}") from e
        w, h = fig.canvas.get_width_height()
        fd.update(src="data:image/png;base64," + base64.b64encode(png).decode("ascii"), width=w, height=h)
        fd["checks"] = figure_checks(fig)
        if table:
            fd["table"] = table
        drawn = getattr(fig, "claim_markers", [])
        fd["markers"] = [_marker_row(m) for m in drawn]
        fd["listed"] = [_marker_row(m) for m in marks if m not in drawn]
        out.append(fd)
    return out
