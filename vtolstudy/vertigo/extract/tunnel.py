"""Vertigo extractors of the wind-tunnel condition (tunnel.nc): the section-3 claims.

Sec. 3.0: forces balanced (lift = weight, no drag), flaps fixed at 0 deg, the pitching moment
measured and left unbalanced. These claims are compared with ``vertigo/tunnel``, never with the
elevon-trimmed equilibrium of Fig. 19 (``vertigo/trim``, section 5).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from vtolstudy.claims.extract import Unavailable, extractor
from vtolstudy.vertigo.extract.base import REGIME_ALPHA, REGIME_MARGIN, REGIME_V, TUNNEL
from vtolstudy.vertigo.extract.trim import _argext, _prop_forces, _trim, _trim_at, _weight


def tunnel_alpha_at(V_claim: float) -> Callable:
    @extractor
    def fn(artifacts):
        v, where = _trim_at(artifacts, V_claim, "alpha", art=TUNNEL)
        return v, f"tunnel-condition alpha (flaps 0, moment unbalanced) at {where}"
    fn.__name__ = f"tunnel_alpha_at_{V_claim:g}"
    return fn


@extractor
def tunnel_regime_boundary(artifacts):
    """1 when alpha >= 50 - 2 deg at every converged tunnel point below 4 m/s and alpha <= 50 + 2 deg
    at every point from 4 m/s up (the boundary of the hover regime, sec. 3.1), else 0."""
    ds = _trim(artifacts, "alpha", art=TUNNEL)
    V, a = ds["V"].values.astype(float), ds["alpha"].values.astype(float)
    lo, hi = V < REGIME_V, V >= REGIME_V
    if not lo.any() or not hi.any():
        raise Unavailable(f"artifact {TUNNEL}: the sweep does not straddle {REGIME_V:g} m s-1")
    bad_lo = int(np.sum(a[lo] < REGIME_ALPHA - REGIME_MARGIN))
    bad_hi = int(np.sum(a[hi] > REGIME_ALPHA + REGIME_MARGIN))
    a4 = float(np.interp(REGIME_V, V, a))
    return float(bad_lo == 0 and bad_hi == 0), (
        f"tunnel alpha {a4:.3g} deg at {REGIME_V:g} m s-1; below {REGIME_V:g} m s-1, {bad_lo} of {int(lo.sum())} "
        f"points have alpha < {REGIME_ALPHA - REGIME_MARGIN:g} deg (min {a[lo].min():.3g}); from {REGIME_V:g} m s-1 "
        f"up, {bad_hi} of {int(hi.sum())} have alpha > {REGIME_ALPHA + REGIME_MARGIN:g} deg")


@extractor
def tunnel_power_min(artifacts):
    V, P, a, _ = _argext(artifacts, "power", "min", art=TUNNEL)
    return P, f"min tunnel-condition power {P:.4g} W at V = {V:.3g} m s-1, alpha = {a:.3g} deg"


@extractor
def tunnel_power_min_V(artifacts):
    V, P, a, _ = _argext(artifacts, "power", "min", art=TUNNEL)
    return V, f"argmin over V of tunnel-condition power ({P:.4g} W) at V = {V:.3g} m s-1"


@extractor
def tunnel_power_min_alpha(artifacts):
    V, P, a, _ = _argext(artifacts, "power", "min", art=TUNNEL)
    return a, f"tunnel-condition alpha at the argmin of power (V = {V:.3g} m s-1): {a:.3g} deg"


@extractor
def tunnel_power_max_at_hover(artifacts):
    ds = _trim(artifacts, "power", art=TUNNEL)
    i = int(np.argmax(ds["power"].values))
    V = ds["V"].values
    return float(i == 0), (f"argmax of tunnel-condition power at V = {V[i]:g} m s-1; lowest converged speed "
                           f"{V[0]:g} m s-1")


@extractor
def tunnel_power_13(artifacts):
    v, where = _trim_at(artifacts, 13.0, "power", art=TUNNEL)
    return v, f"tunnel-condition power at {where}"


@extractor
def tunnel_prop_half_40(artifacts):
    ds, Fz, _ = _prop_forces(artifacts, art=TUNNEL)
    a = ds["alpha"].values.astype(float)
    if not (a.min() <= 40.0 <= a.max()):
        raise Unavailable(f"artifact {TUNNEL}: converged alpha spans [{a.min():.3g}, {a.max():.3g}] deg, not 40 deg")
    order = np.argsort(a)
    frac = float(np.interp(40.0, a[order], (Fz / _weight(ds, TUNNEL))[order]))
    return frac, "tunnel condition: (T sin alpha + N_p cos alpha)/(m g) interpolated at alpha = 40 deg"


@extractor
def tunnel_prop_hover_gt_weight(artifacts):
    ds = _trim(artifacts, "thrust", art=TUNNEL)
    T0, W = float(ds["thrust"].values[0]), _weight(ds, TUNNEL)
    return float(T0 > W), (f"tunnel-condition thrust {T0:.4g} N at V = {float(ds['V'].values[0]):g} m s-1 "
                           f"vs weight {W:.4g} N")


@extractor
def tunnel_moment_positive(artifacts):
    """1 when the unbalanced pitching moment about the CG (flaps 0) is > 0 at every converged tunnel
    point with alpha <= 50 deg (sec. 3.4: positive along transition until hover, where negligible)."""
    ds = _trim(artifacts, "M_cg", "alpha", art=TUNNEL)
    m = ds["alpha"].values <= 50.0
    if not m.any():
        raise Unavailable(f"artifact {TUNNEL} has no converged point with alpha <= 50 deg")
    M = ds["M_cg"].values[m]
    n_bad = int(np.sum(M <= 0))
    return float(n_bad == 0), (f"{n_bad} of {M.size} tunnel points with alpha <= 50 deg have M_cg <= 0 "
                               f"(flaps 0; M_cg from {M.min():.3g} to {M.max():.3g} N m)")


@extractor
def tunnel_vmax(artifacts):
    """V001-TUNNEL-VMAX: the highest whole airspeed with a powered steady state (sec. 3.0 tested on a
    1 m/s interval: 13 reached, none at 14), floor of the speed where the throttle the tunnel state
    needs reaches 1 (``V_max_powered``, ``V_power_limit`` of tunnel.nc; issue 19). Not reproducible
    with the actuator disk, whose power is unbounded."""
    from vtolstudy.claims.extract import need

    ds = need(artifacts, TUNNEL)
    if ds.attrs.get("propeller_model", "actuator_disk") != "blade_element" or "V_power_limit" not in ds:
        raise Unavailable("the actuator-disk propeller has no motor power limit (its power is an unbounded output); "
                          "the blade-element propeller with DC motors at 11.1 V (the default) has one")
    Vl = float(ds["V_power_limit"])
    reason = ds["V_power_limit"].attrs.get("reason", "")
    if not np.isfinite(Vl):
        raise Unavailable(f"no power limit found: {reason}")
    return float(ds["V_max_powered"]), (f"{reason}: the highest whole speed with throttle <= 1 is "
                                        f"{float(ds['V_max_powered']):g} m s-1 (tunnel condition, flaps 0)")


def power_13_finding(artifacts, published_W: float, V: float = 13.0) -> str | None:
    """Issue 29 item 4: the thrust that a printed electrical power ``published_W`` (W) buys at the tunnel
    point of airspeed V (m s-1) with the study's blade-element propeller and DC motors (propulsion.nc),
    beside the model's tunnel-condition thrust there (tunnel.nc): in the tunnel condition the thrust
    balances the airframe's drag along the flow, so their ratio is the drag the printed power implies
    over the drag the polar (eq. 2) gives. A finding that inverts the model at a printed value
    (bladeelement.thrust_at_power), never a fit: nothing is tuned to it. None with the actuator disk or
    when the point or the artifacts are missing."""
    from vtolstudy.vertigo.bladeelement import thrust_at_power
    from vtolstudy.vertigo.params import propulsion_fields_from_artifact

    tun, prop = artifacts.get(TUNNEL), artifacts.get("vertigo/propulsion")
    if tun is None or prop is None or tun.attrs.get("propeller_model", "actuator_disk") != "blade_element":
        return None
    ok = tun["converged"].values.astype(bool) & (np.abs(tun["V"].values - V) < 1e-9)
    if not ok.any() or not np.isfinite(published_W):
        return None
    i = int(np.flatnonzero(ok)[0])
    T_model = float(tun["thrust"].values[i])
    alpha = np.radians(float(tun["alpha"].values[i]))
    fields = propulsion_fields_from_artifact(prop)
    try:
        r = thrust_at_power(fields["propeller"], fields["motor"], float(published_W), V, alpha, float(tun.attrs["rho"]))
    except ValueError:
        return None
    return (f"finding (issue 29): with this propeller and these motors the printed {published_W:g} W at {V:g} m/s "
            f"buys {r['T']:.3g} N of thrust (throttle {r['throttle']:.2f}) against the model's {T_model:.3g} N at the "
            f"same incidence ({np.degrees(alpha):.3g} deg): {100 * (r['T'] / T_model - 1):.0f} % more thrust, so that much "
            f"more airframe drag than the polar gives (the miss is the drag's, not the propeller's); a diagnostic, "
            f"nothing is fitted to it")
