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
    """'after two important oscillations due to the commutation between control laws ... this oscillation
    was quickly damped by control low' (sec. 9.0, Fig. 32: the pitch rate q). Issue 28: a damping
    measure over the WHOLE post-switch response, no search window (the former 2-s window measured
    the window's length: under a 4-s hand-over the real peak came later and the claim failed).

    Criterion, fixed from the sentence before it was run: P = max |q| over t >= switch (wherever it
    is); the paper allows "two important oscillations", so the decay is read two full cycles later:
    D = max |q| after the fourth zero crossing of q following the peak (after the last crossing when
    the response crosses zero fewer than four times) divided by P. Quickly damped when D <= 0.1 (the
    oscillation has fallen by an order of magnitude after its two cycles; for a second-order response
    that is a damping ratio above about 0.18). An undamped or growing oscillation has D >= 1 and fails,
    wherever its peak and whatever the hand-over window. The value is 1/0; the note gives D."""
    ds, t = _sim(artifacts, "q")
    ts = _switch_time(ds, t)
    m = t >= ts
    q, tt = ds["q"].values.astype(float)[m], t[m]
    if q.size < 8:
        raise Unavailable(f"artifact {SIM} has fewer than 8 samples after the switch")
    D, peak, tp, t4, n = damping_measure(tt, q)
    ok = D <= DAMP_FRACTION
    return float(ok), (f"post-switch peak |q| {peak:.3g} deg/s at t = {tp:.3g} s; max |q| after the "
                       f"{'fourth' if n >= DAMP_CROSSINGS else f'last ({n})'} zero crossing of q after the peak "
                       f"(t = {t4:.3g} s) is {D:.3g} of the peak (quickly damped when <= {DAMP_FRACTION:g})")


def damping_measure(t, q, crossings: int = None):
    """(D, P, t_P, t_c, n) of a post-switch response q(t) (any unit): P = max |q| at t_P; t_c the time
    of the ``crossings``-th (default :data:`DAMP_CROSSINGS`) sign change of q after t_P (the last one
    when there are fewer, t_P when none), n the number of crossings found; D = max |q| over t > t_c
    divided by P (0 when nothing follows). Pure numpy; NaN samples are ignored."""
    crossings = DAMP_CROSSINGS if crossings is None else int(crossings)
    t, q = np.asarray(t, dtype=float), np.asarray(q, dtype=float)
    ok = np.isfinite(q)
    t, q = t[ok], q[ok]
    a = np.abs(q)
    k = int(np.argmax(a))
    P, tp = float(a[k]), float(t[k])
    if P == 0:
        return 0.0, 0.0, tp, tp, 0
    s = np.sign(q[k:])
    nz = np.nonzero(s)[0]
    flips = nz[1:][s[nz[1:]] != s[nz[:-1]]] + k      # indices where q has changed sign
    n = int(min(len(flips), crossings))
    j = int(flips[n - 1]) if n else k
    if n:
        rest = a[j:]
        D = float(rest.max() / P) if rest.size else 0.0
    else:        # no crossing: a decay without oscillation, read at the end of the response
        D = float(a[-1] / P)
    return D, P, tp, float(t[j]), len(flips)


#: 'two important oscillations' (sec. 9.0): the decay is read after two full cycles (4 zero crossings)
DAMP_CROSSINGS = 4
#: ... where the oscillation must have fallen to a tenth of its peak
DAMP_FRACTION = 0.1


@extractor
def sim_alt_var(artifacts):
    ds, t = _sim(artifacts, "altitude")
    z = ds["altitude"].values.astype(float)
    return float(np.nanmax(z) - np.nanmin(z)), f"max - min altitude over {t[0]:g}-{t[-1]:g} s"


