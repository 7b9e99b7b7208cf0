"""Reproduced claim values per propagation sample, vectorised, equal to the claims' extractors.

The extractors of vtolstudy.vertigo.extract read one artifact at a time (a few ms per claim
and sample through xarray); 1000 samples x 30 claims would cost minutes. Here the same
definitions run on arrays (sample, V) of propagation.nc for the samples whose whole sweep
converged; any other sample goes through the extractor itself on its pseudo-artifacts
(vtolstudy.vertigo.propagate.pseudo_artifacts), so every value is the extractor's
(tested: tests/vertigo/test_uq_claims.py). Units are the claims' (degree, W, m s-1, rad s-1).

The propagation solves the trimmed equilibrium (Fig. 19) only. The section-3 claims (alpha at 13, 9,
4 m/s, the power curve) are judged at the wind-tunnel condition (tunnel.nc: flaps fixed at 0 deg,
moment unbalanced), which the propagation does not cover: their trimmed-condition counterparts are
propagated as model outputs named ``trim:...`` (never as those claims), so no band is attached to a
claim at a condition other than its own.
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


def sample_claims(ds: xr.Dataset, extractors: dict, claim_ids=CLAIMS) -> np.ndarray:
    """(n_sample, n_claim) value of each claim in each sample; NaN where not reproducible.

    Fully converged samples: the vectorised definitions; the others: the extractors
    (``extractors``: claim id -> callable, vtolstudy.vertigo.extract.EXTRACTORS).
    """
    n = ds.sizes["sample"]
    full = ds["converged"].values.astype(bool).all(axis=1) & ds["lqr_ok"].values.astype(bool).all(axis=1)
    out = np.full((n, len(claim_ids)), np.nan)
    if full.any():
        fast = _fast(ds.isel(sample=np.flatnonzero(full)))
        for k, cid in enumerate(claim_ids):
            out[full, k] = fast[cid]
    for j in np.flatnonzero(~full):
        arts = pseudo_artifacts(ds, int(j))
        for k, cid in enumerate(claim_ids):
            if cid == "cl_worst_real":
                out[j, k] = float(np.nanmax(arts["vertigo/lqr"]["cl_eig_real"].values)) \
                    if np.isfinite(arts["vertigo/lqr"]["cl_eig_real"].values).any() else np.nan
                continue
            fn = TRIM_OUTPUTS[cid] if cid in TRIM_OUTPUTS else extractors[cid]
            v, _ = fn(arts)
            out[j, k] = np.nan if v is None else float(v)
    return out
