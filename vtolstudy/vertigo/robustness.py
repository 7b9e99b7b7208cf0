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

What the margin means (issue 29):
  * the destabilising search examines every scan point, every sign change and every peak between
    scan points of each direction (:func:`vtolstudy.linear.robust.first_crossing`);
  * it is run twice: on the whole LFT (``k_search``, the first-order model's margin, which may need
    values no airframe has) and inside the physical box (``k_search_physical``): every parameter
    within its physical range (``physical``: k_N >= 0 and within the propagation's re-solved range,
    x_prop in its declared range, V in its declared band and the trim grid, I_y and C_mq within the
    identification's model-form range ``Iy_range``/``Cm_q_range`` of identified.nc when present, else
    the propagation's); only a perturbation inside the box is a margin;
  * every destabilising perturbation found (both searches) is re-checked on the nonlinear model:
    re-trimmed with the perturbed parameters at the perturbed speed, re-linearised there, the loop
    closed with the nominal gain K(V) (``nl_max_real``), and the closed-loop mode that crosses in the
    LFT named by its dominant state and frequency (``crossing_mode``, ``crossing_frequency``);
  * the mu upper bound is evaluated on the grid and then on dense grids around its peaks
    (:func:`vtolstudy.linear.robust.mu_upper_bound_refined`); ``k_lower`` = 1/mu_upper guarantees
    stability of the first-order LFT at the frozen point for every real ||delta||_inf < k_lower, at the
    frequencies evaluated (``mu_grid_points`` of them), nothing more (not the nonlinear model).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import xarray as xr

from vtolstudy.linear.robust import (crossing_frequency, destabilising_search, lft, loop_margins,
                                     mu_upper_bound_refined, stability_fraction)

from .dynamics import DynamicParams, linearize, thrust_of, trim_state

PARAMETERS = ("Iy", "Cm_q", "k_N", "x_prop", "airspeed")
STATE_NAMES = {"u": "speed (u)", "w": "heave (w)", "q": "pitch rate (q)", "theta": "pitch (theta)", "z": "altitude (z)"}
STATES = ("u", "w", "q", "theta", "z")


def delta_box(nominal: dict, ranges: dict, physical: dict) -> np.ndarray:
    """(5, 2) bounds on the scaled perturbation delta_i of every PARAMETER: the physical range
    [lo, hi] (SI) of each (``physical``: {name: (lo, hi)}, the airspeed's as an offset from V) mapped
    through p = nominal + delta range; a parameter without a physical range is unbounded. A range
    that does not hold the nominal is widened to it (the nominal is the model's own point)."""
    out = np.full((len(PARAMETERS), 2), [-np.inf, np.inf])
    for i, k in enumerate(PARAMETERS):
        if k not in physical:
            continue
        lo, hi = (float(v) for v in physical[k])
        p0 = 0.0 if k == "airspeed" else float(nominal[k])
        lo, hi = min(lo, p0), max(hi, p0)
        out[i] = [(lo - p0) / ranges[k], (hi - p0) / ranges[k]]
    return out


def physical_ranges(propagation, identified, airspeed_range: float, nominal: dict) -> tuple[dict, dict]:
    """The physical range (SI) of every LFT parameter and where it comes from: ({name: (lo, hi)},
    {name: source text}). k_N: the propagation's re-solved (or drawn) values, never below 0; x_prop:
    its drawn values (the declared range law); I_y, C_mq: the identification's model-form range
    ``Iy_range`` / ``Cm_q_range`` (dim bound = low, high) of identified.nc when present, joined with the
    propagation's re-solved values; C_mq <= 0 and I_y > 0 always; the airspeed: +-airspeed_range
    (the trim grid's ends are applied per speed by :func:`robustness`). propagation / identified:
    xarray Datasets or None."""
    rng, src = {}, {}

    def of_samples(name):
        v = None if propagation is None or f"input_{name}" not in propagation else np.asarray(propagation[f"input_{name}"].values, float)
        if v is None or not np.isfinite(v).any():
            return None
        return float(np.nanmin(v)), float(np.nanmax(v))

    for k in ("Iy", "Cm_q"):   # the union of the two when both are there
        var = f"{k}_range"
        parts, where = [], []
        if identified is not None and var in identified:
            b = identified[var]
            lo, hi = (float(b.sel(bound="low")), float(b.sel(bound="high"))) if "bound" in b.dims else tuple(float(x) for x in b.values)
            parts.append((min(lo, hi), max(lo, hi)))
            where.append(f"identified.nc {var} (model-form range)")
        if (r := of_samples(k)) is not None:
            parts.append(r)
            where.append("uncertainty propagation (re-solved per sample)")
        if parts:
            rng[k] = (min(a for a, _ in parts), max(b for _, b in parts))
            src[k] = " and ".join(where)
    if "Iy" in rng:
        rng["Iy"] = (max(rng["Iy"][0], 1e-9), rng["Iy"][1])
    if "Cm_q" in rng:
        rng["Cm_q"] = (rng["Cm_q"][0], min(rng["Cm_q"][1], 0.0))
    r = of_samples("k_N")
    rng["k_N"] = (max(r[0], 0.0), r[1]) if r is not None else (0.0, np.inf)
    src["k_N"] = "uncertainty propagation, k_N >= 0" if r is not None else "k_N >= 0"
    r = of_samples("x_prop")
    if r is not None:
        rng["x_prop"], src["x_prop"] = r, "uncertainty propagation (declared range law)"
    rng["airspeed"], src["airspeed"] = (-airspeed_range, airspeed_range), "vertigo.robustness.airspeed_range, within the trim grid"
    return rng, src


def crossing_mode(A0, E, delta) -> tuple[str, float, float]:
    """(name, |Im| rad s-1, Re) of the rightmost eigenvalue of A0 + sum delta_i E_i: the closed-loop
    mode that a destabilising perturbation puts on the imaginary axis, named by the dominant state of
    its eigenvector (states scaled by the largest of the eigenvector's components)."""
    lam, vec = np.linalg.eig(np.asarray(A0, float) + np.tensordot(np.asarray(delta, float), np.asarray(E, float), 1))
    j = int(np.argmax(lam.real))
    s = STATES[int(np.argmax(np.abs(vec[:, j])))]
    kind = "oscillatory" if abs(lam[j].imag) > 1e-9 else "real"
    return f"closed-loop {STATE_NAMES[s]} mode ({kind})", float(abs(lam[j].imag)), float(lam[j].real)


def nonlinear_check(p, coef, dyn, V, xt, ut, K, delta, ranges: dict, tol=1e-10) -> tuple[float, str]:
    """max Re eig of the nonlinear model re-trimmed and re-linearised at the perturbation ``delta``
    (scaled, PARAMETERS order): I_y, C_mq, k_N, x_prop set to nominal + delta range, the speed V +
    delta_V range, the trim re-solved there (vtolstudy.vertigo.trim.solve_point, from the nominal
    trim at V), the loop closed with the nominal gain K (5,) x (2, 5). Returns (max real part, note);
    nan and the reason when the trim fails."""
    from .trim import complete_state, solve_point

    d = dict(zip(PARAMETERS, np.asarray(delta, dtype=float)))
    pp, dp = p, dyn
    formal = []
    for k in ("Iy", "Cm_q", "k_N", "x_prop"):
        base = getattr(dyn if k in ("Iy", "Cm_q") else p, k)
        value = base + d[k] * ranges[k]
        try:
            pp, dp = _perturbed(pp, dp, k, value)
        except ValueError:
            formal.append((k, float(value)))
    # C_mq > 0 or k_N < 0: no such airframe (the model refuses it); the equations are still defined,
    # so the re-check evaluates them formally (set after every valid change) and says so
    if formal:
        pp, dp = replace(pp), DynamicParams(dp.Iy, dp.Cm_q, dp.thrust_input)
        for k, value in formal:
            object.__setattr__(dp if k in ("Iy", "Cm_q") else pp, k, value)
        formal = [f"{k} = {v:.3g}" for k, v in formal]
    V2 = float(V + d["airspeed"] * ranges["airspeed"])
    if V2 <= 0:
        return float("nan"), f"the perturbed airspeed {V2:.3g} m/s is not positive"
    T0 = float(np.real(thrust_of(np.asarray(xt, float), np.asarray(ut, float), p, dyn)))
    pt = solve_point(V2, complete_state(T0, float(xt[3]), float(ut[1]), V2, pp, coef), pp, coef, tol)
    if not pt.converged:
        return float("nan"), f"the nonlinear trim at {V2:.3g} m/s with the perturbed parameters did not converge"
    x2, u2 = trim_state(V2, pt.z[1], pt.z[0], pt.z[8], pp, dp)
    A2, B2 = linearize(x2, u2, pp, coef, dp)
    lam = np.linalg.eigvals(A2 - B2 @ K)
    note = f"re-trimmed at {V2:.4g} m/s (alpha {np.degrees(pt.z[1]):.3g} deg)"
    if formal:
        note += "; evaluated formally outside the model's physical domain (" + ", ".join(formal) + ")"
    return float(np.max(lam.real)), note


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
               samples: dict | None = None, n_random: int = 40, seed: int = 0, omega_mu=None,
               physical: dict | None = None, mu_refine_rounds: int = 2) -> xr.Dataset:
    """The robustness dataset over ``V`` (m s-1): margins per input, multi-loop disk margin, sample
    stability fraction (when ``samples`` = {"V": (n_V,), "A": (n_V, S, 5, 5), "B": ...} is given),
    the parametric margin bounds and the destabilising perturbation found. omega: rad s-1 grid of the
    disk margins; omega_mu: the (coarser) grid of the mu upper bound (default omega), w = 0 added,
    refined around its peaks ``mu_refine_rounds`` times. physical: {name: (lo, hi)} the physical
    range of each parameter (SI; the airspeed's as an offset (lo, hi) from V, intersected here with
    the trim grid), see the module docstring; None: no physical search."""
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
                                             "stable_fraction", "n_samples", "k_search_physical",
                                             "nl_max_real", "nl_max_real_physical", "crossing_frequency",
                                             "crossing_frequency_physical", "lft_crossing_real", "mu_grid_points")}
    cl_stable = np.zeros(nV, bool)
    delta = np.full((nV, len(PARAMETERS)), np.nan)
    delta_phys = np.full((nV, len(PARAMETERS)), np.nan)
    box_lo = np.full((nV, len(PARAMETERS)), np.nan)
    box_hi = np.full((nV, len(PARAMETERS)), np.nan)
    mode_name, mode_name_phys, nl_note, nl_note_phys = ([""] * nV for _ in range(4))
    nominal = {"Iy": dyn.Iy, "Cm_q": dyn.Cm_q, "k_N": p.k_N, "x_prop": p.x_prop}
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
            mode_name[j], scal["crossing_frequency"][j], scal["lft_crossing_real"][j] = crossing_mode(A0, E, d)
            scal["nl_max_real"][j], nl_note[j] = nonlinear_check(p, coef, dyn, V, xt, ut, K, d, ranges)
        if physical is not None:
            phys = dict(physical)
            a_lo, a_hi = phys.get("airspeed", (-ranges["airspeed"], ranges["airspeed"]))
            phys["airspeed"] = (max(a_lo, Vv[0] - V), min(a_hi, Vv[-1] - V))
            box = delta_box(nominal, ranges, phys)
            box_lo[j], box_hi[j] = box[:, 0], box[:, 1]
            tp, dph = destabilising_search(A0, E, n_random=n_random, seed=seed, bounds=box)
            scal["k_search_physical"][j] = tp
            if dph is not None:
                delta_phys[j] = dph
                mode_name_phys[j], scal["crossing_frequency_physical"][j], _ = crossing_mode(A0, E, dph)
                scal["nl_max_real_physical"][j], nl_note_phys[j] = nonlinear_check(p, coef, dyn, V, xt, ut, K, dph, ranges)
        L, R, _ = lft(E)
        # the grid: w = 0, the crossing frequency of the destabilising perturbation found (so that the
        # two bounds stay ordered however coarse the grid), and omega_mu; then refined around its peaks
        w_cross = [crossing_frequency(A0, E, d)] if d is not None else []
        mu, wmu, wgrid, _ = mu_upper_bound_refined(A0, L, R, np.concatenate([[0.0], w_cross, omega_mu]),
                                                   rounds=mu_refine_rounds)
        scal["mu_upper"][j], scal["w_mu_upper"][j] = mu, wmu
        scal["mu_grid_points"][j] = wgrid.size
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
            "delta_found": (("V", "parameter"), delta, {"units": "1", "long_name": "destabilising scaled perturbation found (whole LFT, physical or not)"}),
            "k_search_physical": sv("k_search_physical", "1", "smallest scaled perturbation found to destabilise inside the physical box (inf: none there)"),
            "delta_found_physical": (("V", "parameter"), delta_phys, {"units": "1", "long_name": "destabilising scaled perturbation found inside the physical box"}),
            "delta_box_low": (("V", "parameter"), box_lo, {"units": "1", "long_name": "lower bound of the physical box on delta"}),
            "delta_box_high": (("V", "parameter"), box_hi, {"units": "1", "long_name": "upper bound of the physical box on delta"}),
            "crossing_mode": ("V", np.array(mode_name, dtype=str), {"units": "1", "long_name": "closed-loop mode that crosses at delta_found (LFT)"}),
            "crossing_frequency": sv("crossing_frequency", "rad s-1", "|Im| of the crossing eigenvalue at delta_found (LFT)"),
            "lft_crossing_real": sv("lft_crossing_real", "rad s-1", "real part of the rightmost LFT eigenvalue at delta_found (0 up to the bisection)"),
            "nl_max_real": sv("nl_max_real", "rad s-1", "max real part of the closed loop of the nonlinear model re-trimmed and re-linearised at delta_found (nominal gain)"),
            "nl_note": ("V", np.array(nl_note, dtype=str), {"units": "1", "long_name": "the nonlinear re-check at delta_found"}),
            "crossing_mode_physical": ("V", np.array(mode_name_phys, dtype=str), {"units": "1", "long_name": "closed-loop mode that crosses at delta_found_physical (LFT)"}),
            "crossing_frequency_physical": sv("crossing_frequency_physical", "rad s-1", "|Im| of the crossing eigenvalue at delta_found_physical (LFT)"),
            "nl_max_real_physical": sv("nl_max_real_physical", "rad s-1", "max real part of the nonlinear closed loop re-trimmed and re-linearised at delta_found_physical"),
            "nl_note_physical": ("V", np.array(nl_note_phys, dtype=str), {"units": "1", "long_name": "the nonlinear re-check at delta_found_physical"}),
            "mu_grid_points": sv("mu_grid_points", "1", "frequencies at which the mu upper bound was evaluated (grid refined around its peaks)"),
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
                     "mu_lower_method_detail": "every scan point, sign change and peak between scan points of each direction examined (issue 29)",
                     "mu_lower_method": f"search over box vertices, axes and {n_random} random directions (seed {seed})",
                     "mu_upper_method": "slycot.ab13md (Fan, Tits & Doyle), each rank-one part its own real scalar; on w = 0, the crossing frequency of the destabilising perturbation found and the frequency grid, refined around its peaks",
                     "guarantee": "k_lower = 1/mu_upper: the affine first-order LFT at the frozen trim point is stable for every real delta with ||delta||_inf < k_lower, at the frequencies evaluated (mu_grid_points); it says nothing of the nonlinear model or of delta outside the LFT's linear range",
                     "physical_box": "" if physical is None else "; ".join(f"{k} [{lo:g}, {hi:g}]" for k, (lo, hi) in physical.items()),
                     "omega_points": int(np.size(omega)), "omega_mu_points": int(np.size(omega_mu)) + 1,
                     **{f"nominal_{k}": float(v) for k, v in nominal.items()}})
    return ds


def sample_matrices(prop: xr.Dataset, nominal: dict, lift_law: str, model: dict | None, thrust_input: str,
                    V_keep, max_samples: int, propulsion: dict | None = None) -> dict:
    """A, B (n_V, S, 5, 5 / 5, 2) of the first ``max_samples`` uncertainty samples linearised at their own
    trim points of propagation.nc (NaN where the sample's trim did not converge), for the speeds of
    the propagation grid closest to ``V_keep``."""
    from .propagate import MOTOR_INPUTS, PARAMETERS as PP, linearize_batch, models

    S = min(int(prop.sizes["sample"]), int(max_samples))
    values = {k: prop[f"input_{k}"].values[:S] for k in PP + tuple(MOTOR_INPUTS) if f"input_{k}" in prop}
    pb, cb, db = models(values, nominal, S, lift_law, model, thrust_input, propulsion)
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
