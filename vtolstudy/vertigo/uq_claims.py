"""Reproduced claim values per propagation sample, vectorised, equal to the claims' extractors.

The extractors of vtolstudy.vertigo.extract read one artifact at a time (a few ms per claim
and sample through xarray); 1000 samples x 30 claims would cost minutes. Here the same
definitions run on arrays (sample, V) of propagation.nc for the samples whose whole sweep
converged; any other sample goes through the extractor itself on its pseudo-artifacts
(vtolstudy.vertigo.propagate.pseudo_artifacts), so every value is the extractor's
(tested: tests/vertigo/test_uq_claims.py). Units are the claims' (degree, W, m s-1, rad s-1).

The section-3 claims (alpha at 13, 9, 4 m/s, the power curve) are judged at the wind-tunnel condition
(tunnel.nc: flaps fixed at 0 deg, moment unbalanced); their trimmed-condition counterparts are
propagated as model outputs named ``trim:...`` (never as those claims), so no band is attached to a
claim at a condition other than its own. Since issue 29 the propagation also solves the wind-tunnel
condition (``tunnel_*`` variables over ``V_tunnel``, the trim grid continued to the power limit), and
the power claims V001-P-13, V001-P-MIN, V001-P-MIN-V and the power limit V001-TUNNEL-VMAX get their
bands at their own condition (:data:`TUNNEL_CLAIMS`): the first three by the tunnel extractors'
definitions on the tunnel grid up to the trim grid's end, TUNNEL-VMAX as the floor of the first
throttle-1 crossing, located by linear interpolation of the throttle between the 0.2 m/s grid points
(the tunnel stage solves the crossing by brentq: the two agree to the interpolation's error, tested).
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from vtolstudy.claims.extract import extractor

from .extract.base import REAL_TOL, TRIM, V_MATCH_TOL
from .extract.trim import _argext as _trim_argext
from .extract.trim import _trim_at
from .propagate import pseudo_artifacts


def _trim_output_at(V_claim: float, var: str):
    @extractor
    def fn(artifacts):
        return _trim_at(artifacts, V_claim, var, art=TRIM)[0], f"trimmed-condition {var} at {V_claim:g} m s-1"
    return fn


def _trim_output_min(k: int):
    @extractor
    def fn(artifacts):
        return _trim_argext(artifacts, "power", "min", art=TRIM)[k], "trimmed-condition minimum of power"
    return fn


#: reference extractors (on trim.nc-like artifacts) of the trimmed-condition outputs ``trim:...``
TRIM_OUTPUTS = {
    "trim:alpha@13": _trim_output_at(13.0, "alpha"), "trim:alpha@9": _trim_output_at(9.0, "alpha"),
    "trim:alpha@4": _trim_output_at(4.0, "alpha"), "trim:power@13": _trim_output_at(13.0, "power"),
    "trim:power_min_V": _trim_output_min(0), "trim:power_min": _trim_output_min(1),
    "trim:power_min_alpha": _trim_output_min(2),
}


def _at(V, y, Vc):
    """y (n, nV) at speed Vc: the grid point, else linear interpolation between its neighbours."""
    j = int(np.argmin(np.abs(V - Vc)))
    if abs(V[j] - Vc) <= 1e-9:
        return y[:, j]
    k = int(np.searchsorted(V, Vc))
    if 0 < k < V.size and V[k] - V[k - 1] <= 0.5:
        t = (Vc - V[k - 1]) / (V[k] - V[k - 1])
        return y[:, k - 1] + t * (y[:, k] - y[:, k - 1])
    if abs(V[j] - Vc) <= V_MATCH_TOL:
        return y[:, j]
    return np.full(y.shape[0], np.nan)


def _argext(V, y, alpha, kind):
    """(V*, y*, alpha*) per row: discrete extremum refined by the parabola through its 3 points
    (vtolstudy.vertigo.extract.base._refine_extremum), alpha interpolated at V*."""
    n = y.shape[0]
    i = np.argmin(y, axis=1) if kind == "min" else np.argmax(y, axis=1)
    r = np.arange(n)
    Vs, ys = V[i].astype(float), y[r, i].astype(float)
    inner = (i > 0) & (i < V.size - 1)
    ii = np.clip(i, 1, V.size - 2)
    x0, x1, x2 = V[ii - 1] - V[ii], np.zeros(n), V[ii + 1] - V[ii]
    y0, y1, y2 = y[r, ii - 1], y[r, ii], y[r, ii + 1]
    # exact parabola through the 3 points (what np.polyfit of degree 2 returns), vertex x_v
    for k in np.flatnonzero(inner):
        a, b, c = np.polyfit(np.array([x0[k], x1[k], x2[k]]), np.array([y0[k], y1[k], y2[k]]), 2)
        if a != 0:
            xv = -b / (2 * a)
            if x0[k] <= xv <= x2[k]:
                Vs[k], ys[k] = V[ii[k]] + xv, c - b * b / (4 * a)
    As = np.array([np.interp(Vs[k], V, alpha[k]) for k in range(n)])
    return Vs, ys, As


def _eig_real(lam, target):
    real = np.abs(lam.imag) <= REAL_TOL * np.maximum(1.0, np.abs(lam))
    d = np.where(real, np.abs(lam.real - target), np.inf)
    k = np.argmin(d, axis=1)
    v = lam.real[np.arange(lam.shape[0]), k]
    return np.where(np.isfinite(d.min(axis=1)), v, np.nan)


def _eig_complex(lam, target, part):
    real = np.abs(lam.imag) <= REAL_TOL * np.maximum(1.0, np.abs(lam))
    cand = ~real & (lam.imag > 0)
    d = np.where(cand, np.abs(lam - target), np.inf)
    k = np.argmin(d, axis=1)
    z = lam[np.arange(lam.shape[0]), k]
    return np.where(np.isfinite(d.min(axis=1)), z.real if part == "real" else z.imag, np.nan)


def _eigs(ds, Vc, re="eig_real", im="eig_imag"):
    j = int(np.argmin(np.abs(ds["V"].values - Vc)))
    return ds[re].values[:, j, :] + 1j * ds[im].values[:, j, :]


def _fast(ds: xr.Dataset) -> dict:
    V = ds["V"].values.astype(float)
    g = lambda name: ds[name].values.astype(float)
    a = g("alpha")
    P = _argext(V, g("power"), a, "min")
    AW = _argext(V, g("alpha_w"), a, "max")
    DM = _argext(V, g("delta_m"), a, "max")
    VR = _argext(V, g("V_R"), a, "min")
    out = {
        "trim:alpha@13": _at(V, a, 13.0), "trim:alpha@9": _at(V, a, 9.0), "trim:alpha@4": _at(V, a, 4.0),
        "trim:power_min": P[1], "trim:power_min_V": P[0], "trim:power_min_alpha": P[2],
        "V001-P-HOVER": _at(V, g("power"), 0.1), "trim:power@13": _at(V, g("power"), 13.0),
        "V001-AW-MAX": AW[1], "V001-AW-MAX-ALPHA": AW[2], "V001-DM-MAX": DM[1],
        "V001-VR-MIN-V": VR[0], "V001-VR-MIN-ALPHA": VR[2],
        "cl_worst_real": np.nanmax(g("cl_eig_real").reshape(a.shape[0], -1), axis=1),
        # issue 28: the propeller's horizontal force T cos a - N_p sin a, at its maximum (V001-PROPX-MAX-ALPHA)
        "V001-PROPX-MAX-ALPHA": _argext(V, g("thrust") * np.cos(np.radians(a)) - g("N_p") * np.sin(np.radians(a)),
                                        a, "max")[2],
    }
    h, f = _eigs(ds, 0.1), _eigs(ds, 13.0)
    out.update({
        "V001-EIG01-1": _eig_real(h, -5.38), "V001-EIG01-2RE": _eig_complex(h, 1.2 + 2.03j, "real"),
        "V001-EIG01-2IM": _eig_complex(h, 1.2 + 2.03j, "imag"), "V001-EIG01-3": _eig_real(h, -1.46),
        "V001-EIG13-1": _eig_real(f, -9.9), "V001-EIG13-2": _eig_real(f, 5.98),
        "V001-EIG13-3RE": _eig_complex(f, -0.46 + 1.13j, "real"),
        "V001-EIG13-3IM": _eig_complex(f, -0.46 + 1.13j, "imag"),
    })
    return out


#: headline outputs of the sensitivity analysis (claim ids, and the worst closed-loop real part)
HEADLINE = ("trim:alpha@13", "V001-AW-MAX", "V001-AW-MAX-ALPHA", "V001-DM-MAX", "trim:power_min", "trim:power_min_V",
            "V001-EIG01-1", "V001-EIG01-2RE", "V001-EIG01-2IM", "V001-EIG01-3",
            "V001-EIG13-1", "V001-EIG13-2", "V001-EIG13-3RE", "V001-EIG13-3IM", "cl_worst_real")
#: the claims (and derived outputs) evaluated per sample
CLAIMS = ("trim:alpha@13", "trim:alpha@9", "trim:alpha@4", "trim:power_min", "trim:power_min_V", "trim:power_min_alpha",
          "V001-P-HOVER", "trim:power@13", "V001-AW-MAX", "V001-AW-MAX-ALPHA", "V001-DM-MAX", "V001-VR-MIN-V",
          "V001-VR-MIN-ALPHA", "V001-EIG01-1", "V001-EIG01-2RE", "V001-EIG01-2IM", "V001-EIG01-3",
          "V001-EIG13-1", "V001-EIG13-2", "V001-EIG13-3RE", "V001-EIG13-3IM", "cl_worst_real",
          "V001-PROPX-MAX-ALPHA")

#: UDUNITS unit of each of CLAIMS (the claims table's `unit` for the V001-* ids; tests/vertigo/test_uq_claims.py)
CLAIM_UNITS = {
    "trim:alpha@13": "degree", "trim:alpha@9": "degree", "trim:alpha@4": "degree", "trim:power_min": "W",
    "trim:power_min_V": "m s-1", "trim:power_min_alpha": "degree", "V001-P-HOVER": "W", "trim:power@13": "W",
    "V001-AW-MAX": "degree", "V001-AW-MAX-ALPHA": "degree", "V001-DM-MAX": "degree", "V001-VR-MIN-V": "m s-1",
    "V001-VR-MIN-ALPHA": "degree", "cl_worst_real": "rad s-1", "V001-PROPX-MAX-ALPHA": "degree",
    **{c: "rad s-1" for c in CLAIMS if c.startswith(("V001-EIG01", "V001-EIG13"))},
}


#: the wind-tunnel claims of the propagation's tunnel sweep (issue 29 item 3)
TUNNEL_CLAIMS = ("V001-P-13", "V001-P-MIN", "V001-P-MIN-V", "V001-TUNNEL-VMAX")
CLAIMS = CLAIMS + TUNNEL_CLAIMS
CLAIM_UNITS.update({"V001-P-13": "W", "V001-P-MIN": "W", "V001-P-MIN-V": "m s-1", "V001-TUNNEL-VMAX": "m s-1"})


def power_limit_speed(V, throttle):
    """(n,) airspeed (m s-1) of the first throttle-1 crossing of each row of throttle (n, n_V) over V
    (n_V,): linear interpolation between the last point at or below 1 and the first above; NaN when
    the throttle never reaches 1 on V, when the crossing's bracket holds an unconverged (NaN) point,
    or when the first point already needs more than 1."""
    V = np.asarray(V, dtype=float)
    t = np.asarray(throttle, dtype=float)
    n = t.shape[0]
    out = np.full(n, np.nan)
    above = np.nan_to_num(t, nan=-np.inf) >= 1.0
    has = above.any(axis=1)
    k = np.argmax(above, axis=1)
    for i in np.flatnonzero(has & (k > 0)):
        j = int(k[i])
        ta, tb = t[i, j - 1], t[i, j]
        if np.isfinite(ta) and ta <= 1.0:
            out[i] = V[j - 1] + (1.0 - ta) * (V[j] - V[j - 1]) / (tb - ta) if tb != ta else V[j]
    return out


def _tunnel_pseudo(ds: xr.Dataset, j: int, V_end: float) -> dict:
    """{"vertigo/tunnel": tunnel.nc-like dataset} of sample j on the tunnel grid up to V_end."""
    s = ds.isel(sample=j)
    m = s["V_tunnel"].values <= V_end + 1e-9
    t = xr.Dataset({"power": ("V", s["tunnel_power"].values[m]), "alpha": ("V", s["tunnel_alpha"].values[m]),
                    "converged": ("V", s["tunnel_converged"].values[m].astype(bool))},
                   coords={"V": ("V", s["V_tunnel"].values[m])})
    return {"vertigo/tunnel": t}


def tunnel_claims(ds: xr.Dataset, extractors: dict) -> dict:
    """{claim id: (n_sample,)} of :data:`TUNNEL_CLAIMS` from the propagation's tunnel variables (NaN
    for every sample without them). Samples whose tunnel sweep converged at every point up to the trim
    grid's end take the vectorised definitions, the others the extractors themselves on their
    pseudo tunnel artifact; TUNNEL-VMAX is :func:`power_limit_speed` floored (NaN without a throttle)."""
    n = ds.sizes["sample"]
    out = {c: np.full(n, np.nan) for c in TUNNEL_CLAIMS}
    if "tunnel_power" not in ds:
        return out
    V_end = float(ds["V"].values.max())
    Vt = ds["V_tunnel"].values.astype(float)
    m = Vt <= V_end + 1e-9
    conv = ds["tunnel_converged"].values.astype(bool)
    full = conv[:, m].all(axis=1)
    P, a = ds["tunnel_power"].values[:, m].astype(float), ds["tunnel_alpha"].values[:, m].astype(float)
    if full.any():
        out["V001-P-13"][full] = _at(Vt[m], P[full], 13.0)
        Vs, ys, _ = _argext(Vt[m], P[full], a[full], "min")
        out["V001-P-MIN"][full], out["V001-P-MIN-V"][full] = ys, Vs
    from vtolstudy.claims.extract import Unavailable
    for j in np.flatnonzero(~full & conv[:, m].any(axis=1)):
        arts = _tunnel_pseudo(ds, int(j), V_end)
        for cid in ("V001-P-13", "V001-P-MIN", "V001-P-MIN-V"):
            try:
                v, _ = extractors[cid](arts)
            except Unavailable:
                v = None
            out[cid][j] = np.nan if v is None else float(v)
    if "tunnel_throttle" in ds:
        Vl = power_limit_speed(Vt, np.where(conv, ds["tunnel_throttle"].values, np.nan))
        out["V001-TUNNEL-VMAX"] = np.where(np.isfinite(Vl), np.floor(Vl + 1e-9), np.nan)
    return out


def sample_claims(ds: xr.Dataset, extractors: dict, claim_ids=CLAIMS) -> np.ndarray:
    """(n_sample, n_claim) value of each claim in each sample; NaN where not reproducible.

    Fully converged samples: the vectorised definitions; the others: the extractors
    (``extractors``: claim id -> callable, vtolstudy.vertigo.extract.EXTRACTORS).
    """
    n = ds.sizes["sample"]
    full = ds["converged"].values.astype(bool).all(axis=1) & ds["lqr_ok"].values.astype(bool).all(axis=1)
    out = np.full((n, len(claim_ids)), np.nan)
    tun = [c for c in claim_ids if c in TUNNEL_CLAIMS]
    if tun:
        tv = tunnel_claims(ds, extractors)
        for c in tun:
            out[:, list(claim_ids).index(c)] = tv[c]
    if full.any():
        fast = _fast(ds.isel(sample=np.flatnonzero(full)))
        for k, cid in enumerate(claim_ids):
            if cid not in TUNNEL_CLAIMS:
                out[full, k] = fast[cid]
    for j in np.flatnonzero(~full):
        arts = pseudo_artifacts(ds, int(j))
        for k, cid in enumerate(claim_ids):
            if cid in TUNNEL_CLAIMS:
                continue
            if cid == "cl_worst_real":
                out[j, k] = float(np.nanmax(arts["vertigo/lqr"]["cl_eig_real"].values)) \
                    if np.isfinite(arts["vertigo/lqr"]["cl_eig_real"].values).any() else np.nan
                continue
            fn = TRIM_OUTPUTS[cid] if cid in TRIM_OUTPUTS else extractors[cid]
            v, _ = fn(arts)
            out[j, k] = np.nan if v is None else float(v)
    return out
