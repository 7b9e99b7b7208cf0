"""Vertigo extractors of the open- and closed-loop eigenvalues (modes.nc, lqr.nc).
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from vtolstudy.claims.extract import Unavailable, extractor, need, variables
from scipy.optimize import linear_sum_assignment
from vtolstudy.vertigo.extract.base import LQR, MODES, REAL_TOL, SMOOTH_FRACTION, UNSTABLE_TOL, _nearest

# ----------------------------------------------------------------------------- modes

def _eigs_at(artifacts, name, V, re_var, im_var):
    ds = need(artifacts, name)
    re, im = variables(ds, name, re_var, im_var)
    i = _nearest(ds["V"].values, V, name)
    lam = np.asarray(re.isel(V=i).values, dtype=float) + 1j * np.asarray(im.isel(V=i).values, dtype=float)
    lam = lam[np.isfinite(lam)]
    return lam, float(ds["V"].values[i])


def _is_real(lam):
    return np.abs(lam.imag) <= REAL_TOL * np.maximum(1.0, np.abs(lam))


def _fmt(lam):
    return ", ".join(f"{z.real:.4g}{z.imag:+.4g}i" if abs(z.imag) > 0 else f"{z.real:.4g}" for z in lam)


def _eig_real(V: float, target: float) -> Callable:
    """Nearest real eigenvalue of the open-loop model at the sweep point nearest V."""

    @extractor
    def fn(artifacts):
        lam, Vm = _eigs_at(artifacts, MODES, V, "eig_real", "eig_imag")
        real = lam[_is_real(lam)].real
        if real.size == 0:
            return math.nan, f"no real eigenvalue at V = {Vm:g} m s-1 (eigenvalues {_fmt(lam)})"
        x = real[np.argmin(np.abs(real - target))]
        return x, f"matched real eigenvalue {x:.4g} (nearest to {target:g}) at V = {Vm:g} m s-1; all: {_fmt(lam)}"

    fn.__name__ = f"eig_real_{V:g}_{target:g}"
    return fn


def _eig_complex(V: float, target: complex, part: str) -> Callable:
    """Real or imaginary part of the complex eigenvalue (imag > 0) nearest `target` at V."""

    @extractor
    def fn(artifacts):
        lam, Vm = _eigs_at(artifacts, MODES, V, "eig_real", "eig_imag")
        cand = lam[(~_is_real(lam)) & (lam.imag > 0)]
        if cand.size == 0:
            return math.nan, f"no complex eigenvalue at V = {Vm:g} m s-1 (eigenvalues {_fmt(lam)})"
        z = cand[np.argmin(np.abs(cand - target))]
        return (z.real if part == "real" else z.imag), (
            f"matched complex eigenvalue {z.real:.4g}{z.imag:+.4g}i (nearest to {target.real:g}{target.imag:+g}i) "
            f"at V = {Vm:g} m s-1; all: {_fmt(lam)}")

    fn.__name__ = f"eig_{part}_{V:g}"
    return fn


def _all_eigs(artifacts, name, re_var, im_var):
    ds = need(artifacts, name)
    re, im = variables(ds, name, re_var, im_var)
    ds = ds.sortby("V")
    lam = np.asarray(ds[re_var].transpose("V", ...).values, dtype=float) + 1j * np.asarray(
        ds[im_var].transpose("V", ...).values, dtype=float)
    if lam.ndim != 2 or lam.shape[0] == 0:
        raise Unavailable(f"artifact {name}: {re_var} is not a non-empty (V, mode) array")
    return ds["V"].values.astype(float), lam


@extractor
def eig_count(artifacts):
    V, lam = _all_eigs(artifacts, MODES, "eig_real", "eig_imag")
    n = np.isfinite(lam).sum(axis=1)
    if n.min() != n.max():
        return math.nan, f"the number of eigenvalues varies over the sweep ({n.min()} to {n.max()})"
    return float(n[0]), f"{n[0]} finite eigenvalues at each of {V.size} speeds"


@extractor
def ol_unstable_all(artifacts):
    V, lam = _all_eigs(artifacts, MODES, "eig_real", "eig_imag")
    unstable = np.array([np.any(row[np.isfinite(row)].real > UNSTABLE_TOL) for row in lam])
    stable_V = V[~unstable]
    return float(unstable.mean()), (f"{int(unstable.sum())} of {V.size} speeds have an eigenvalue with real part > "
                                    f"{UNSTABLE_TOL:g} rad s-1" + (f"; stable at V = {stable_V[:5].tolist()}" if stable_V.size else ""))


@extractor
def poles_smooth(artifacts):
    V, lam = _all_eigs(artifacts, MODES, "eig_real", "eig_imag")
    if V.size < 2:
        raise Unavailable(f"artifact {MODES} has fewer than 2 speeds")
    scale = float(np.nanmax(np.abs(lam)))
    worst, at = 0.0, V[0]
    for k in range(V.size - 1):
        a, b = lam[k][np.isfinite(lam[k])], lam[k + 1][np.isfinite(lam[k + 1])]
        if a.size != b.size:
            return 0.0, f"the number of eigenvalues changes between V = {V[k]:g} and {V[k + 1]:g} m s-1"
        cost = np.abs(a[:, None] - b[None, :])
        r, c = linear_sum_assignment(cost)
        step = float(cost[r, c].max()) / max((V[k + 1] - V[k]) / 0.2, 1e-12)
        if step > worst:
            worst, at = step, V[k]
    ok = worst <= SMOOTH_FRACTION * scale
    return float(ok), (f"largest matched pole displacement {worst:.3g} rad s-1 per 0.2 m s-1 (from V = {at:g} m s-1), "
                       f"limit {SMOOTH_FRACTION:g} x max |lambda| = {SMOOTH_FRACTION * scale:.3g} rad s-1")


@extractor
def cl_stable_all(artifacts):
    V, lam = _all_eigs(artifacts, LQR, "cl_eig_real", "cl_eig_imag")
    stable = np.array([np.all(row[np.isfinite(row)].real < 0) and np.isfinite(row).any() for row in lam])
    worst = float(np.nanmax(lam.real))
    return float(stable.mean()), f"{int(stable.sum())} of {V.size} speeds closed-loop stable; largest closed-loop real part {worst:.3g} rad s-1"


