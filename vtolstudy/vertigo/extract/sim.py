"""Vertigo extractors of the closed-loop transition simulation (sim_transition.nc).
"""
from __future__ import annotations

import math

import numpy as np

from vtolstudy.claims.extract import Unavailable, extractor, need, variables
from vtolstudy.vertigo.extract.base import HOVER_SPEED, SIM, THETA_DROP_TOL

# ----------------------------------------------------------------------------- simulation

def _sim(artifacts, *names):
    ds = need(artifacts, SIM)
    variables(ds, SIM, *names)
    t = np.asarray(ds["time"].values, dtype=float)
    if t.size < 2:
        raise Unavailable(f"artifact {SIM} has fewer than 2 time samples")
    return ds, t


def _switch_time(ds, t):
    if "switch_time" in ds.attrs:
        return float(ds.attrs["switch_time"])
    if "controller_mode" in ds.variables:
        m = np.asarray(ds["controller_mode"].values)
        idx = np.flatnonzero(m == 1)
        if idx.size:
            return float(t[idx[0]])
    raise Unavailable(f"artifact {SIM} lacks attribute 'switch_time' and no controller switch is recorded")


def _sim_first(var, label):
    @extractor
    def fn(artifacts):
        ds, t = _sim(artifacts, var)
        return float(ds[var].values[0]), f"{label} at t = {t[0]:g} s"
    fn.__name__ = f"sim_first_{var}"
    return fn


def _sim_at_switch(var, label):
    @extractor
    def fn(artifacts):
        ds, t = _sim(artifacts, var)
        ts = _switch_time(ds, t)
        return float(np.interp(ts, t, ds[var].values.astype(float))), f"{label} at the switch, t = {ts:.4g} s"
    fn.__name__ = f"sim_switch_{var}"
    return fn


@extractor
def sim_modes(artifacts):
    ds, t = _sim(artifacts, "controller_mode")
    ts = _switch_time(ds, t)
    m = np.asarray(ds["controller_mode"].values)
    ok = bool(np.all(m[t < ts] == 0) and np.all(m[t >= ts] == 1))
    return float(ok), f"controller_mode 0 before and 1 from t = {ts:.4g} s: {ok}"


@extractor
def sim_theta_smooth(artifacts):
    ds, t = _sim(artifacts, "theta")
    ts = _switch_time(ds, t)
    th = ds["theta"].values.astype(float)[t < ts]
    if th.size == 0:
        raise Unavailable(f"artifact {SIM} has no sample before the switch")
    drop = float(np.max(np.maximum.accumulate(th) - th))
    return float(drop <= THETA_DROP_TOL), f"largest drop of theta below its running max before the switch: {drop:.3g} deg (limit {THETA_DROP_TOL:g})"


@extractor
def sim_aw_max_lt20(artifacts):
    ds, t = _sim(artifacts, "alpha_w")
    m = float(np.nanmax(ds["alpha_w"].values))
    return float(m < 20.0), f"max alpha_w over the simulation {m:.4g} deg"


@extractor
def sim_aw_end(artifacts):
    ds, t = _sim(artifacts, "alpha_w")
    return float(ds["alpha_w"].values[-1]), f"alpha_w at the last sample, t = {t[-1]:g} s"


@extractor
def sim_t_hover(artifacts):
    ds, t = _sim(artifacts, "airspeed")
    v = np.abs(ds["airspeed"].values.astype(float))
    above = np.flatnonzero(v >= HOVER_SPEED)
    if above.size == 0:
        return float(t[0]), f"airspeed below {HOVER_SPEED} m s-1 from the start"
    if above[-1] == v.size - 1:
        return math.nan, f"airspeed still >= {HOVER_SPEED} m s-1 at the end of the simulation (t = {t[-1]:g} s): hover not reached"
    return float(t[above[-1] + 1]), f"first time after which the airspeed stays below {HOVER_SPEED} m s-1"


@extractor
def sim_t_switch(artifacts):
    ds, t = _sim(artifacts)
    ts = _switch_time(ds, t)
    return ts, f"switch to the hover controller at t = {ts:.4g} s"


@extractor
def sim_osc_damped(artifacts):
    """'this oscillation was quickly damped' (sec. 9.0, Fig. 32, the oscillation of the pitch rate at the
    commutation), issue 18: a criterion that can fail. P = the peak of |q| (deg/s) within 2 s of the
    switch, at t_p;
    damped quickly when max |q| over t >= t_p + DAMP_WINDOW_S is <= DAMP_FRACTION P: the oscillation
    falls to a tenth within 2 s, the paper's own interval from the switch (13 s) to hover ('in second
    15'). An undamped or slowly damped oscillation fails; a run shorter than t_p + 2 s is unavailable."""
    ds, t = _sim(artifacts, "q")
    ts = _switch_time(ds, t)
    m = t >= ts
    q, tt = np.abs(ds["q"].values.astype(float))[m], t[m]
    if q.size < 8:
        raise Unavailable(f"artifact {SIM} has fewer than 8 samples after the switch")
    k = int(np.nanargmax(np.where(tt <= ts + DAMP_WINDOW_S, q, -np.inf)))  # the peak AT the commutation
    peak, tp = float(q[k]), float(tt[k])
    late = tt >= tp + DAMP_WINDOW_S
    if not late.any():
        raise Unavailable(f"artifact {SIM} ends {tt[-1] - tp:.3g} s after the post-switch peak of |q|, "
                          f"before the {DAMP_WINDOW_S:g} s the criterion needs")
    rest = float(np.nanmax(q[late]))
    ok = rest <= DAMP_FRACTION * peak
    return float(ok), (f"post-switch peak |q| {peak:.3g} deg/s at t = {tp:.3g} s; max |q| from {DAMP_WINDOW_S:g} s "
                       f"later on {rest:.3g} deg/s ({rest / peak if peak else 0:.2g} of the peak; damped quickly "
                       f"when <= {DAMP_FRACTION:g})")


#: 'quickly damped': within the paper's switch-to-hover interval (sec. 9.0: switch at 13 s, hover in second 15)
DAMP_WINDOW_S = 2.0
#: ... the oscillation falls to a tenth of its peak
DAMP_FRACTION = 0.1


@extractor
def sim_alt_var(artifacts):
    ds, t = _sim(artifacts, "altitude")
    z = ds["altitude"].values.astype(float)
    return float(np.nanmax(z) - np.nanmin(z)), f"max - min altitude over {t[0]:g}-{t[-1]:g} s"


