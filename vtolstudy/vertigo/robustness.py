"""Robustness of the Vertigo gain schedule (paper 001 sec. 8: "the hardiness of a feedback design to a
parametric variation (here velocity) ... the mu-analysis"), on the toolkit of vtolstudy.linear.robust.

At every evaluated speed V (the design points and the midpoints between neighbours):
  * margins at the plant input with the gain K(V) of the schedule on the plant linearised at its own
    trim (design points: linear.nc; midpoints: A, B interpolated linearly between the neighbours, as
    lqr.nc's frozen-point check does, K interpolated as the schedule does);
  * the fraction of the uncertainty samples (results/vertigo/uq/propagation.nc) whose closed loop
    A_s - B_s K(V) is stable, A_s, B_s linearised at each sample's own trim with the nominal gain;
  * the parametric margin: A_cl(delta) = A0 + sum delta_i E_i with E_i = range_i d(A - B K)/dp_i for
    p = (I_y, C_mq, k_N, x_prop, airspeed); the first four by central complex-step linearisations at the
    nominal trim state with p_i perturbed (the equilibrium is not re-solved: for I_y and C_mq it does
    not move, for k_N and x_prop this neglects its shift, a first-order LFT of the frozen point); the
    airspeed by differences of linear.nc's A, B along V with the gain held at K(V) (the plant drifts in
    speed, the schedule does not follow).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import xarray as xr

from vtolstudy.linear.robust import (crossing_frequency, destabilising_search, lft, loop_margins, mu_upper_bound,
                                     stability_fraction)

from .dynamics import DynamicParams, linearize

PARAMETERS = ("Iy", "Cm_q", "k_N", "x_prop", "airspeed")


def _perturbed(p, dyn, name, value):
    if name in ("Iy", "Cm_q"):
        return p, DynamicParams(**{"Iy": dyn.Iy, "Cm_q": dyn.Cm_q, "thrust_input": dyn.thrust_input, name: value})
    return replace(p, **{name: value}), dyn


def lft_matrices(p, coef, dyn, x0, u0, K, ranges: dict, dA_dV, dB_dV, rel: float = 1e-5) -> np.ndarray:
    """E (5, 5, 5): the closed-loop matrix change per unit scaled parameter, in PARAMETERS order.
    ranges: {name: half-range in the parameter's unit (Iy kg m2, Cm_q rad-1, k_N 1, x_prop m, airspeed m s-1)}."""
    E = []
    for name in PARAMETERS[:-1]:
        nominal = getattr(dyn if name in ("Iy", "Cm_q") else p, name)
        h = rel * max(abs(nominal), 1e-3)
        # C_mq enters the model linearly and may be identified at 0 (its bound): a backward difference
        # keeps it a damping; the others central
        up = nominal if name == "Cm_q" else nominal + h
        pp, dp = _perturbed(p, dyn, name, up)
        pm, dm = _perturbed(p, dyn, name, nominal - h)
        Ap, Bp = linearize(x0, u0, pp, coef, dp)
        Am, Bm = linearize(x0, u0, pm, coef, dm)
        E.append(((Ap - Am) - (Bp - Bm) @ K) / (up - (nominal - h)) * ranges[name])
    E.append((dA_dV - dB_dV @ K) * ranges["airspeed"])
    return np.array(E)


def evaluation_grid(V_design: np.ndarray, every: int) -> tuple[np.ndarray, np.ndarray]:
    """(V, is_design): every ``every``-th design point (and the last) and the midpoints between
    consecutive chosen ones' neighbours (between design points i and i+1 of the chosen i)."""
    V_design = np.asarray(V_design, dtype=float)
    idx = sorted(set(range(0, V_design.size, max(every, 1))) | {V_design.size - 1})
    V, design = [], []
    for i in idx:
        V.append(V_design[i])
        design.append(True)
        if i + 1 < V_design.size:
            V.append(0.5 * (V_design[i] + V_design[i + 1]))
            design.append(False)
    return np.array(V), np.array(design)


def robustness(p, coef, dyn, linear: xr.Dataset, schedule, ranges: dict, omega, every: int = 5,
               samples: dict | None = None, n_random: int = 40, seed: int = 0, omega_mu=None) -> xr.Dataset:
    """The robustness dataset over ``V`` (m s-1): margins per input, multi-loop disk margin, sample
    stability fraction (when ``samples`` = {"V": (n_V,), "A": (n_V, S, 5, 5), "B": ...} is given),
    the parametric margin bounds and the destabilising perturbation found. omega: rad s-1 grid of the
    disk margins; omega_mu: the (coarser) grid of the mu upper bound (default omega), w = 0 added."""
    omega_mu = omega if omega_mu is None else omega_mu
    Vg = linear["V"].values.astype(float)
    ok = linear["valid"].values.astype(bool)
    A_all, B_all = linear["A"].transpose("V", "state", "state_in").values, linear["B"].transpose("V", "state", "input").values
    Vv, Av, Bv = Vg[ok], A_all[ok], B_all[ok]
    dA = np.gradient(Av, Vv, axis=0)
    dB = np.gradient(Bv, Vv, axis=0)
    inputs = [str(s) for s in linear["input"].values]
    V_eval, design = evaluation_grid(schedule.grid, every)
    nV, m = V_eval.size, len(inputs)
    keys = ("gm_up", "gm_down", "pm", "wc", "disk", "disk_gm", "disk_pm")
    per_input = {k: np.full((nV, m), np.nan) for k in keys}
    scal = {k: np.full(nV, np.nan) for k in ("disk_mimo", "k_search", "mu_lower", "mu_upper", "k_lower", "w_mu_upper",
                                             "stable_fraction", "n_samples")}
    cl_stable = np.zeros(nV, bool)
    delta = np.full((nV, len(PARAMETERS)), np.nan)
    for j, V in enumerate(V_eval):
        A = np.stack([np.interp(V, Vv, Av[:, r, c]) for r in range(5) for c in range(5)]).reshape(5, 5)
        B = np.stack([np.interp(V, Vv, Bv[:, r, c]) for r in range(5) for c in range(m)]).reshape(5, m)
        K = schedule.gain(V)
        mg = loop_margins(A, B, K, omega)
        for k in keys:
            per_input[k][j] = mg[k]
        scal["disk_mimo"][j] = mg["disk_mimo"]
        cl_stable[j] = mg["cl_stable"]
        xt, ut = schedule.trim(V)
        dAV = np.stack([np.interp(V, Vv, dA[:, r, c]) for r in range(5) for c in range(5)]).reshape(5, 5)
        dBV = np.stack([np.interp(V, Vv, dB[:, r, c]) for r in range(5) for c in range(m)]).reshape(5, m)
        E = lft_matrices(p, coef, dyn, xt, ut, K, ranges, dAV, dBV)
        A0 = A - B @ K
        t, d = destabilising_search(A0, E, n_random=n_random, seed=seed)
        scal["k_search"][j] = t
        scal["mu_lower"][j] = 1.0 / t if t > 0 else np.inf
        if d is not None:
            delta[j] = d
        L, R, _ = lft(E)
        # the grid: w = 0, the crossing frequency of the destabilising perturbation found (so that the
        # two bounds stay ordered however coarse the grid), and omega_mu
        w_cross = [crossing_frequency(A0, E, d)] if d is not None else []
        mu, wmu = mu_upper_bound(A0, L, R, np.concatenate([[0.0], w_cross, omega_mu]))
        scal["mu_upper"][j], scal["w_mu_upper"][j] = mu, wmu
        scal["k_lower"][j] = 1.0 / mu if mu > 0 else np.inf
        if samples is not None:
            i = int(np.argmin(np.abs(samples["V"] - V)))
            if design[j] and abs(samples["V"][i] - V) < 1e-9:
                frac, _, n = stability_fraction(samples["A"][i], samples["B"][i], K)
                scal["stable_fraction"][j], scal["n_samples"][j] = frac, n
    pv = lambda k, u, long: (("V", "input"), per_input[k], {"units": u, "long_name": long})  # noqa: E731
    sv = lambda k, u, long: ("V", scal[k], {"units": u, "long_name": long})  # noqa: E731
    ds = xr.Dataset(
        {
            "gm_up": pv("gm_up", "1", "upward gain margin factor, loop at a time (inf: none)"),
            "gm_down": pv("gm_down", "1", "downward gain margin factor, loop at a time (0: none)"),
            "pm": pv("pm", "degree", "phase margin, loop at a time"),
            "wc": pv("wc", "rad s-1", "gain crossover frequency of the phase margin"),
            "disk": pv("disk", "1", "balanced disk margin alpha, loop at a time"),
            "disk_gm": pv("disk_gm", "1", "disk-based gain margin factor, loop at a time"),
            "disk_pm": pv("disk_pm", "degree", "disk-based phase margin, loop at a time"),
            "disk_mimo": sv("disk_mimo", "1", "simultaneous multi-loop balanced disk margin at the plant input (mu upper bound, slycot)"),
            "cl_stable": ("V", cl_stable, {"units": "1", "long_name": "nominal closed loop stable"}),
            "design_point": ("V", design, {"units": "1", "long_name": "a design point of the schedule (else a midpoint)"}),
            "k_search": sv("k_search", "1", "smallest scaled perturbation found to destabilise (upper bound on the margin k_m)"),
            "mu_lower": sv("mu_lower", "1", "lower bound on the real mu (1 / k_search, by search)"),
            "mu_upper": sv("mu_upper", "1", "upper bound on the real mu on the frequency grid (slycot AB13MD)"),
            "k_lower": sv("k_lower", "1", "lower bound on the margin k_m (1 / mu_upper)"),
            "w_mu_upper": sv("w_mu_upper", "rad s-1", "frequency of the mu upper bound's peak"),
            "delta_found": (("V", "parameter"), delta, {"units": "1", "long_name": "destabilising scaled perturbation found"}),
            "stable_fraction": sv("stable_fraction", "1", "fraction of uncertainty samples with a stable closed loop (nominal gains)"),
            "n_samples": sv("n_samples", "1", "uncertainty samples counted (converged trim, finite linearisation)"),
            "range": ("parameter", np.array([ranges[k] for k in PARAMETERS], dtype=float),
                      {"units": "SI (I_y kg m2, C_mq rad-1, k_N 1, x_prop m, airspeed m s-1)", "long_name": "half-range of delta = 1"}),
        },
        coords={"V": ("V", V_eval, {"units": "m s-1", "long_name": "airspeed"}),
                "input": ("input", inputs, {"long_name": "plant input"}),
                "parameter": ("parameter", list(PARAMETERS), {"long_name": "uncertain parameter of the LFT"})},
    )
    ds.attrs.update({"lft": "affine (first-order) in the scaled parameters; E_i = range_i d(A - B K)/dp_i",
                     "mu_lower_method": f"search over box vertices, axes and {n_random} random directions (seed {seed})",
                     "mu_upper_method": "slycot.ab13md (Fan, Tits & Doyle), each rank-one part its own real scalar; on w = 0, the crossing frequency of the destabilising perturbation found and the frequency grid",
                     "omega_points": int(np.size(omega)), "omega_mu_points": int(np.size(omega_mu)) + 1})
    return ds


def sample_matrices(prop: xr.Dataset, nominal: dict, lift_law: str, model: dict | None, thrust_input: str,
                    V_keep, max_samples: int) -> dict:
    """A, B (n_V, S, 5, 5 / 5, 2) of the first ``max_samples`` uncertainty samples linearised at their own
    trim points of propagation.nc (NaN where the sample's trim did not converge), for the speeds of
    the propagation grid closest to ``V_keep``."""
    from .propagate import PARAMETERS as PP, linearize_batch, models

    S = min(int(prop.sizes["sample"]), int(max_samples))
    values = {k: prop[f"input_{k}"].values[:S] for k in PP if f"input_{k}" in prop}
    pb, cb, db = models(values, nominal, S, lift_law, model, thrust_input)
    Vp = prop["V"].values.astype(float)
    idx = sorted({int(np.argmin(np.abs(Vp - v))) for v in np.atleast_1d(V_keep)})
    As, Bs = [], []
    for i in idx:
        V = Vp[i]
        a = np.radians(prop["alpha"].values[:S, i])
        T = prop["thrust"].values[:S, i]
        dm = np.radians(prop["delta_m"].values[:S, i])
        conv = prop["converged"].values[:S, i].astype(bool) & np.isfinite(a) & np.isfinite(T)
        A = np.full((S, 5, 5), np.nan)
        B = np.full((S, 5, 2), np.nan)
        if conv.any():
            k = np.flatnonzero(conv)
            x0 = np.stack([V * np.cos(a[k]), V * np.sin(a[k]), 0 * a[k], a[k], 0 * a[k]])
            u0 = np.stack([T[k], dm[k]])
            A[k], B[k] = linearize_batch(x0, u0, pb.take(k), _take(cb, k), type(db)(db.Iy[k], db.Cm_q[k], db.thrust_input))
        As.append(A)
        Bs.append(B)
    return {"V": Vp[idx], "A": np.array(As), "B": np.array(Bs)}


def _take(c, idx):
    from .propagate import _take as take
    return take(c, idx)
