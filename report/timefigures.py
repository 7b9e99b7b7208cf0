"""Time-history figures as the papers show them (issue 21): the Vertigo transition in the panels of
its Figs 30-33, and the ducted fan's hover pitch pulse with the period its tethered test measured.
Split from :mod:`report.figures` (which it uses) to keep that module near 500 lines.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from report import style
from report.data import need, pretty_units, short
from report.figures import _legend, _overlay_panels, time_history_figure


# ----------------------------------------------------------------- the transition as the paper shows it
#: panels of the transition figure (issue 21): the paper's Figs 30-33 and the two control records;
#: (panel, title, variables drawn in it (first solid, the others dashed))
TRANSITION_PANELS = (
    ("airspeed", "velocities (Fig. 30)", ("airspeed", "V_ref", "u", "w")),
    ("theta", r"pitch $\theta$ and wing AoA $\alpha_w$ (Fig. 31)", ("theta", "alpha_w")),
    ("q", "pitch rate $q$ (Fig. 32)", ("q",)),
    ("altitude", "altitude (Fig. 33)", ("altitude",)),
    ("delta_m", r"elevon $\delta_m$", ("delta_m", "delta_m_demand")),
    ("controller_mode", "controller mode (0 level flight, 1 hover)", ("controller_mode",)),
)
#: marker panel -> panel of :data:`TRANSITION_PANELS` that holds its variable
TRANSITION_PANEL_OF = {v: p for p, _, vs in TRANSITION_PANELS for v in vs} | {"z": "altitude"}


@style.styled
def transition_figure(sim: xr.Dataset, artifact: str = "sim_transition.nc", markers=None):
    """The closed-loop transition in the panels of the paper's Figs 30-33 (velocities; pitch and
    effective wing AoA; pitch rate; altitude) and the elevon and controller mode, 2 x 3 panels;
    the controller switch (``switch_time``) dotted; the paper's values (``markers``) on top.
    sim_transition.nc contract (dim time)."""
    need(sim, "airspeed", artifact, "theta")
    present = [(p, t, tuple(v for v in vs if v in sim and sim[v].dims == ("time",))) for p, t, vs in TRANSITION_PANELS]
    present = [x for x in present if x[2]]
    fig, axes = style.figure(2, 3, height=5.2)
    axes = np.atleast_1d(axes).ravel()
    t = sim["time"].values
    switch = sim.attrs.get("switch_time")
    where, curves = {}, {}
    for ax, (p, title, variables) in zip(axes, present):
        for i, v in enumerate(variables):
            y = np.asarray(sim[v].values, dtype=float)
            kw = dict(color=style.COLORS[i % len(style.COLORS)], linewidth=1.3 if i == 0 else 1.0,
                      linestyle="-" if i == 0 else "--", label=short(sim[v], v))
            if v == "controller_mode" or sim[v].dtype.kind in "iub":
                ax.step(t, y, where="post", **kw)
            else:
                ax.plot(t, y, **kw)
            curves.setdefault(v, (t, y))
        if switch is not None:
            ax.axvline(float(switch), color="0.4", linestyle=":", linewidth=0.9)
        units = sim[variables[0]].attrs.get("units", "")
        ax.set_title(title)
        ax.set_xlabel(f"time [{sim['time'].attrs.get('units', 's')}]")
        ax.set_ylabel(f"[{pretty_units(units)}]")
        if len(variables) > 1:
            ax.legend(loc="best", fontsize=7)
        where[p] = (ax, units)
        for v in variables:
            where[v] = (ax, sim[v].attrs.get("units", units))
    for ax in axes[len(present):]:
        ax.remove()
    for p in {m.panel for m in (markers or [])}:
        target = TRANSITION_PANEL_OF.get(p, p)
        if target in where and p not in where:
            where[p] = where[target]
            curves.setdefault(p, curves.get(target))
    drawn = _overlay_panels(fig, where.get, markers, sim["time"].attrs.get("units", "s"), None,
                            {k: v for k, v in curves.items() if v is not None})
    if drawn:
        _legend(axes[0], drawn)
    return fig


@style.styled
def pitch_pulse_figure(sim: xr.Dataset, artifact: str = "sim_pitch_pulse.nc", period: float | None = None):
    """The hover pitch-pulse response (:func:`time_history_figure`) with the paper's measured
    oscillation period (``period`` [s], the published value of its claim) drawn as a bracket
    on the pitch panel from the first peak of the response; no bracket when ``period`` is None."""
    fig = time_history_figure(sim, artifact)
    if period is None or not np.isfinite(period):
        return fig
    pitch = [n for n in ("theta", "pitch", "dtheta") if n in sim and "time" in sim[n].dims]
    if not pitch:
        return fig
    n = pitch[0]
    ax = [a for a in fig.axes if a.get_title() == sim[n].attrs.get("long_name", n)]
    if not ax:
        return fig
    ax = ax[0]
    da = sim[n].transpose("time", ...)
    y = np.asarray(da.values, dtype=float).reshape(da.sizes["time"], -1)[:, 0]
    t = sim["time"].values
    k = int(np.nanargmax(np.abs(y)))
    y0 = float(y[k])
    ax.annotate("", xy=(t[k] + period, y0), xytext=(t[k], y0),
                arrowprops=dict(arrowstyle="|-|", color="k", linewidth=0.9, shrinkA=0, shrinkB=0))
    # below the bracket, inside the axes: above it the note met a tick label and the title (issue 30)
    ax.annotate(f"paper: period {period:g} s", (t[k] + period, y0), xytext=(4, 0), textcoords="offset points",
                ha="left", va="center", fontsize=7)
    return fig
