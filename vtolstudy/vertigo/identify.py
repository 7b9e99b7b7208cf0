"""Identification of Vertigo parameters the paper does not give (static part).

k_N (propeller normal-force coefficient) from the maximum elevon deflection
over the equilibrium sweep, and the efficiency eta from the hover input
power. Each target is a `calibration` claim; the functions take the target
value and its tolerance (used as the standard deviation of the target).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import brentq

from .aero import WingCoefficients
from .trim import VertigoParams, electrical_power, sweep


def max_elevon(k_N, V_grid, p: VertigoParams, c: WingCoefficients, tol=1e-10):
    """Maximum elevon deflection (deg) over the converged sweep points for a given k_N."""
    pts = sweep(V_grid, replace(p, k_N=float(k_N)), c, tol)
    dm = np.array([np.degrees(pt.z[8]) for pt in pts if pt.converged])
    return float(dm.max()) if dm.size else float("nan")


def fit_k_N(target_deg, sigma_deg, V_grid, p: VertigoParams, c: WingCoefficients, bounds, tol=1e-10):
    """k_N such that max over the sweep of delta_m equals target_deg.

    A scalar root (brentq on the bounds; the maximum elevon grows
    monotonically with k_N because N_p's pitch-up moment is what the elevon
    balances). stderr = sigma / |d max(dm) / d k_N|. Returns a dict.
    """
    lo, hi = bounds
    f = lambda k: max_elevon(k, V_grid, p, c, tol) - target_deg
    flo, fhi = f(lo), f(hi)
    if not (np.isfinite(flo) and np.isfinite(fhi)) or flo * fhi > 0:
        raise ValueError(
            f"vertigo.propulsion.k_N.bounds {bounds}: max elevon goes from {flo + target_deg:.2f} to "
            f"{fhi + target_deg:.2f} deg, which does not bracket the target {target_deg} deg")
    k = brentq(f, lo, hi, xtol=1e-10)
    h = 1e-4
    slope = (f(k + h) - f(k - h)) / (2 * h)
    return {"value": float(k), "stderr": float(sigma_deg / abs(slope)), "residual": float(f(k)),
            "cost": 0.5 * float(f(k) / sigma_deg) ** 2, "sensitivity": float(slope)}


def fit_eta(target_W, sigma_W, hover_point_z, V, bounds=(0.0, 1.0)):
    """eta such that the electrical power at the hover point equals target_W.

    P = T (V cos a + w) / eta is linear in 1/eta: eta = P_ideal / P_target,
    stderr = eta sigma / P_target. ``bounds`` (lo, hi), the configured range of eta
    (``vertigo.propulsion.eta.bounds``, within (0, 1]): the fit is exact, so an eta outside it
    cannot meet the target inside the range, and the fit refuses it naming the key (issue 31).
    """
    lo, hi = (float(b) for b in bounds)
    T, a, w = hover_point_z[0], hover_point_z[1], hover_point_z[4]
    P_ideal = float(electrical_power(T, w, V, a, 1.0))
    eta = P_ideal / target_W
    if not 0 < eta <= 1:
        raise ValueError(f"hover power target {target_W} W implies eta = {eta:.3f}, outside (0, 1]")
    if not lo <= eta <= hi:
        raise ValueError(f"hover power target {target_W} W implies eta = {eta:.4f}, outside its configured bounds "
                         f"vertigo.propulsion.eta.bounds [{lo}, {hi}]: the fit hit a bound (check the airframe "
                         "parameters, e.g. rho and mass, or widen the bounds with a reason)")
    return {"value": eta, "stderr": eta * sigma_W / target_W, "ideal_power": P_ideal, "residual": 0.0, "cost": 0.0}


# ---------------------------------------------------------------------------
# Dynamic parameters from published eigenvalues
# ---------------------------------------------------------------------------

#: the published 13 m/s eigenvalues fitted by (Iy, Cm_q): (kind, real-part claim, imaginary-part claim).
#: V001-EIG13-ZERO (the altitude state's structural zero) is listed with the calibration set in the
#: claims table but carries no information on Iy, Cm_q: it is not a target (issue 18)
EIG13_TARGETS = (("real", "V001-EIG13-1", None), ("real", "V001-EIG13-2", None),
                 ("complex", "V001-EIG13-3RE", "V001-EIG13-3IM"))

def eigen_residuals(eigs, targets):
    """Residuals between model eigenvalues and published targets, by class, one per informative number.

    eigs : complex array of the model's eigenvalues.
    targets : list of dicts {kind: 'real'|'complex', value: complex, sigma: float[, sigma_im: float]}
    (sigma: absolute tolerance of the claim, rad s-1; for a complex target sigma is that of the real
    part and sigma_im, default sigma, that of the imaginary part). A real target is matched to the
    nearest real model eigenvalue (|Im| < 1e-8), a complex one to the nearest model eigenvalue with
    Im > 0. Targets are matched in order without reuse. If the class is empty, the nearest eigenvalue
    of any class is used.

    A real target gives ONE residual, sign(Re lam - t) |lam - t| / sigma: (Re lam - t) / sigma when
    the matched eigenvalue is real, and still continuous when it is a fallback complex one (no padding
    imaginary residual that is zero by construction). A complex target gives two, its real and its
    imaginary part. So len(residuals) = #real + 2 #complex, the count of informative published
    numbers. Returns (residuals, matched).
    """
    eigs = np.asarray(eigs, dtype=complex)
    used = np.zeros(eigs.size, dtype=bool)
    res, matched = [], []
    for t in targets:
        if t["kind"] == "real":
            cls = (np.abs(eigs.imag) < 1e-8) & ~used
        else:
            cls = (eigs.imag > 1e-8) & ~used
        cand = np.nonzero(cls)[0] if cls.any() else np.nonzero(~used)[0]
        k = cand[np.argmin(np.abs(eigs[cand] - t["value"]))]
        used[k] = True
        if t["kind"] == "complex":
            used[np.argmin(np.abs(eigs - np.conj(eigs[k])) + used * 1e300)] = True
        lam = eigs[k]
        matched.append(lam)
        if t["kind"] == "real":
            d = lam.real - t["value"].real
            res.append(np.copysign(np.hypot(d, lam.imag), d) / t["sigma"])
        else:
            res.append((lam.real - t["value"].real) / t["sigma"])
            res.append((abs(lam.imag) - t["value"].imag) / t.get("sigma_im", t["sigma"]))
    return np.array(res), matched


def degrees_of_freedom(targets, n_params: int) -> tuple[int, int]:
    """(informative residuals, dof) of a fit to ``targets`` (see :func:`eigen_residuals`):
    one per real target, two per complex one; dof = residuals - n_params (>= 0; 0 is an exactly
    determined fit, whose reduced chi-square is undefined)."""
    n_res = sum(1 if t["kind"] == "real" else 2 for t in targets)
    dof = n_res - int(n_params)
    if dof < 0:
        raise ValueError(f"{n_res} informative residuals cannot determine {n_params} parameters")
    return n_res, dof


def fit_dynamics(system_of, targets, starts, bounds):
    """Least squares of (Iy, Cm_q) against published eigenvalues.

    system_of : callable(Iy, Cm_q) -> A (n x n) at the fitting point.
    targets : see :func:`eigen_residuals`.
    starts : list of (Iy, Cm_q) initial guesses (deterministic multi-start).
    bounds : ((Iy_lo, Iy_hi), (Cmq_lo, Cmq_hi)) with Iy_lo > 0, Cmq_hi <= 0.
    The fit runs in (log Iy, log(-Cm_q + 1e-6)) so both stay physical.
    Returns dict: Iy, Cm_q, stderr of each, their covariance (2x2, first order; covariance_log in the fit's
    parameters log Iy, log(-Cm_q + log_offset)) from the tolerances alone (NOT scaled by chi2_red),
    chi2, dof (informative residuals - 2), chi2_reduced = chi2 / dof, cost, residuals, jacobian rank and
    singular values, matched eigenvalues, all eigenvalues at the optimum.
    """
    from scipy.optimize import least_squares

    (ilo, ihi), (clo, chi) = bounds
    if not (0 < ilo < ihi):
        raise ValueError(f"vertigo.identify.Iy.bounds must satisfy 0 < lo < hi, got {bounds[0]}")
    if not (clo < chi <= 0):
        raise ValueError(f"vertigo.identify.Cm_q.bounds must satisfy lo < hi <= 0, got {bounds[1]}")
    eps = 1e-6

    def unpack(z):
        return float(np.exp(z[0])), float(-(np.exp(z[1]) - eps))

    def fun(z):
        Iy, Cmq = unpack(z)
        return eigen_residuals(np.linalg.eigvals(system_of(Iy, Cmq)), targets)[0]

    lb = [np.log(ilo), np.log(-chi + eps)]
    ub = [np.log(ihi), np.log(-clo + eps)]
    lb, ub = [min(lb[0], ub[0]), min(lb[1], ub[1])], [max(lb[0], ub[0]), max(lb[1], ub[1])]
    best = None
    for Iy0, C0 in starts:
        z0 = np.clip([np.log(Iy0), np.log(-C0 + eps)], np.array(lb) + 1e-9, np.array(ub) - 1e-9)
        sol = least_squares(fun, z0, bounds=(lb, ub), x_scale=1.0, diff_step=1e-7, xtol=1e-13, ftol=1e-13, gtol=1e-13)
        if best is None or sol.cost < best.cost - 1e-12:
            best = sol
    Iy, Cmq = unpack(best.x)
    J = best.jac
    sv = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(sv > sv[0] * 1e-8)) if sv.size and sv[0] > 0 else 0
    # residuals are already divided by the claims' tolerances. chi2_red = chi2 / (informative
    # residuals - parameters) measures the MISFIT, a model-form error when >> 1: it is reported, and
    # NOT folded into the covariance (issue 18: scaling by it would turn the misfit into input
    # uncertainty). The covariance is the tolerances' own, (J^T J)^-1.
    n_res, dof = degrees_of_freedom(targets, 2)
    if J.shape[0] != n_res:
        raise ValueError(f"the residual vector has {J.shape[0]} entries, expected {n_res} informative ones")
    chi2 = 2 * float(best.cost)
    chi2_red = chi2 / dof if dof > 0 else float("nan")
    cov_log = np.linalg.pinv(J.T @ J)
    se_log = np.sqrt(np.clip(np.diag(cov_log), 0, None))
    eigs = np.linalg.eigvals(system_of(Iy, Cmq))
    res, matched = eigen_residuals(eigs, targets)
    # covariance of (Iy, Cm_q) to first order: D cov_log D, D = d(Iy, Cm_q)/d(log Iy, log(-Cm_q + eps))
    D = np.diag([Iy, -(-Cmq + eps)])
    cov = D @ cov_log @ D
    return {
        "Iy": Iy, "Cm_q": Cmq,
        "Iy_stderr": Iy * se_log[0], "Cm_q_stderr": (-Cmq + eps) * se_log[1], "chi2_reduced": float(chi2_red),
        "covariance": cov, "covariance_log": cov_log, "log_offset": eps,
        "cost": float(best.cost), "residuals": res, "jac_rank": rank, "jac_singular_values": sv,
        "n_params": 2, "n_residuals": int(res.size), "dof": int(dof), "chi2": chi2, "matched": matched, "eigenvalues": eigs,
        "success": bool(best.success), "at_bound": bool(np.any(np.isclose(best.x, lb) | np.isclose(best.x, ub))),
        "Iy_at_bound": bool(np.isclose(best.x[0], lb[0]) or np.isclose(best.x[0], ub[0])),
        "Cm_q_at_bound": bool(np.isclose(best.x[1], lb[1]) or np.isclose(best.x[1], ub[1])),
        "p_value": p_value(chi2, dof),
        "Iy_stderr_scaled": Iy * se_log[0] * birge_factor(chi2_red),
        "Cm_q_stderr_scaled": (-Cmq + eps) * se_log[1] * birge_factor(chi2_red),
    }


# ---------------------------------------------------------------------------
# What the 13 m/s identification does not know (issue 28)
# ---------------------------------------------------------------------------

def p_value(chi2: float, dof: int) -> float:
    """P(X >= chi2) for X ~ chi-square(dof): the probability of a misfit this large if the model were
    right and the tolerances were standard deviations; NaN for dof = 0 (exactly determined)."""
    from scipy.stats import chi2 as _chi2
    return float(_chi2.sf(chi2, dof)) if dof > 0 and np.isfinite(chi2) else float("nan")


def birge_factor(chi2_red: float) -> float:
    """Birge ratio sqrt(chi2_red) (>= 1): the factor that scales a standard error of a fit the data reject
    to the scatter of its residuals (the tolerances as given are too small for this model by that factor);
    1 when chi2_red <= 1 or undefined."""
    return float(np.sqrt(chi2_red)) if np.isfinite(chi2_red) and chi2_red > 1 else 1.0


def fit_dynamics_free(system_of, targets, starts, Iy_bounds):
    """The (Iy, Cm_q) optimum with Cm_q FREE of its physical bound (any sign; Iy inside Iy_bounds):
    where a fit that stops at Cm_q = 0 would go. Parameters (log Iy, Cm_q). Returns dict Iy, Cm_q,
    chi2, success."""
    from scipy.optimize import least_squares

    lo, hi = (float(b) for b in Iy_bounds)

    def A(Iy, c):
        if c <= 0:
            return system_of(Iy, c)
        # A is affine in Cm_q (M_q = rho A l^2 V_R Cm_q / 4 on the pitch row only; vtolstudy.vertigo.recalibrate
        # state_matrix): extend past the model's own Cm_q <= 0 check
        A0 = system_of(Iy, 0.0)
        return A0 - c * (system_of(Iy, -1.0) - A0)

    def fun(z):
        return eigen_residuals(np.linalg.eigvals(A(float(np.exp(z[0])), float(z[1]))), targets)[0]

    best = None
    for Iy0, C0 in starts:
        z0 = [float(np.clip(np.log(Iy0), np.log(lo) + 1e-9, np.log(hi) - 1e-9)), float(C0)]
        sol = least_squares(fun, z0, bounds=([np.log(lo), -np.inf], [np.log(hi), np.inf]), diff_step=1e-7,
                            xtol=1e-13, ftol=1e-13, gtol=1e-13)
        if best is None or sol.cost < best.cost - 1e-12:
            best = sol
    return {"Iy": float(np.exp(best.x[0])), "Cm_q": float(best.x[1]), "chi2": 2 * float(best.cost),
            "success": bool(best.success)}


def target_subsets(targets, n_params: int = 2):
    """Every non-empty subset of ``targets`` (in their order) with at least ``n_params`` informative
    residuals (one per real target, two per complex pair), the full set last: the subsets that can
    determine the parameters. Returns a list of index tuples."""
    from itertools import combinations

    out = []
    for k in range(1, len(targets) + 1):
        for idx in combinations(range(len(targets)), k):
            if sum(1 if targets[i]["kind"] == "real" else 2 for i in idx) >= n_params:
                out.append(idx)
    return out


def subset_fits(system_of, targets, starts, bounds, names=None):
    """Refits of (Iy, Cm_q) to every subset of the targets that can determine them (issue 28): the
    model-form spread of an identification whose full fit the data reject (chi2_red >> 1).

    names : a label per target (default its claim id(s)). Returns a list of dicts, one per subset of
    :func:`target_subsets`: subset (label, '+'-joined), Iy (kg m2), Cm_q (rad-1), chi2, dof, at_bound
    (Cm_q or Iy on its search bound), determined: the subset fixes both parameters, i.e. the residual
    Jacobian has rank 2 at the optimum AND the optimum is not on an assumed search limit (Iy's bounds,
    Cm_q's lower bound: config, so a refit that runs into one is set by the config, not by the targets);
    the physical bound Cm_q = 0 (no damping) is a constraint of the model and counts as determined.
    """
    names = names or [t.get("claims", f"target{i}") for i, t in enumerate(targets)]
    rows = []
    for idx in target_subsets(targets):
        f = fit_dynamics(system_of, [targets[i] for i in idx], starts, bounds)
        physical = f["Cm_q_at_bound"] and abs(f["Cm_q"]) < 1e-9 and bounds[1][1] == 0
        on_limit = f["Iy_at_bound"] or (f["Cm_q_at_bound"] and not physical)
        rows.append({"subset": " + ".join(str(names[i]) for i in idx), "Iy": f["Iy"], "Cm_q": f["Cm_q"],
                     "chi2": f["chi2"], "dof": f["dof"], "at_bound": f["at_bound"],
                     "determined": f["jac_rank"] == 2 and not on_limit})
    return rows


def model_form_range(rows) -> dict:
    """{"Iy": (low, high), "Cm_q": (low, high)} over the subset fits that determine the parameters
    (``determined``; every row when none does): the parameter range the identification supports when
    which published eigenvalues to trust is the open question. Raises ValueError on no row."""
    use = [r for r in rows if r["determined"]] or list(rows)
    if not use:
        raise ValueError("no subset fit: the model-form range needs at least one refit")
    return {k: (float(min(r[k] for r in use)), float(max(r[k] for r in use))) for k in ("Iy", "Cm_q")}


def fit_motor_kv(target_W, sigma_W, hover_point_z, V, p: VertigoParams, bounds):
    """Motor speed constant kv (rad s-1 V-1) such that the electrical power of the blade-element
    propeller and DC motor of ``p`` at the hover trim point equals target_W (issue 19).

    P_el(kv) = n U_m I with I = Q_m kv + I_0, U_m = Omega / kv + I R falls then rises with kv (the
    back-EMF term Omega I_0 / kv against the copper loss); the root is taken on the rising branch
    (above the minimum in ``bounds``), the branch whose hover throttle is below 1. stderr =
    sigma / |dP/dkv| (the target's tolerance as its standard deviation; the assumed R, I_0 and
    propeller polar are held). Returns a dict (value, stderr, residual, cost, sensitivity,
    throttle, rpm, shaft_power, motor_efficiency)."""
    from scipy.optimize import minimize_scalar

    from .bladeelement import RPM, electrical_power_be

    T, a, w = hover_point_z[0], hover_point_z[1], hover_point_z[4]
    lo, hi = (float(b) for b in bounds)
    if not 0 < lo < hi:
        raise ValueError(f"vertigo.propulsion.motor.kv.bounds must satisfy 0 < lo < hi, got {bounds}")

    def state(kv):
        return electrical_power_be(p.propeller, replace(p.motor, kv=float(kv)), T, V, a, w, p.rho)

    f = lambda kv: float(np.real(state(kv)["P_el"])) - target_W
    m = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-8})
    kmin = float(m.x)
    if not (f(kmin) < 0 < f(hi)):
        raise ValueError(
            f"vertigo.propulsion.motor.kv.bounds {bounds} rad s-1 V-1: the hover power runs from "
            f"{f(kmin) + target_W:.1f} to {f(hi) + target_W:.1f} W on the rising branch, which does not "
            f"bracket the target {target_W} W")
    k = brentq(f, kmin, hi, xtol=1e-12)
    h = 1e-5 * k
    slope = (f(k + h) - f(k - h)) / (2 * h)
    st = state(k)
    thr = float(np.real(st["throttle"]))
    if not thr <= 1.0:
        raise ValueError(f"the hover power {target_W} W implies kv = {k:.2f} rad s-1 V-1 and a hover throttle "
                         f"{thr:.3f} > 1 (no powered hover)")
    P = float(np.real(st["P_el"]))
    return {"value": float(k), "stderr": float(sigma_W / abs(slope)), "residual": float(f(k)),
            "cost": 0.5 * float(f(k) / sigma_W) ** 2, "sensitivity": float(slope), "throttle": thr,
            "rpm": float(np.real(st["omega"])) / RPM, "shaft_power": float(np.real(st["P_shaft"])),
            "motor_efficiency": float(np.real(st["P_shaft"])) / P}


#: the published hover roots (sec. 7.0, lambda_0.1): claim id -> (kind, target, part)
HOVER_CLAIMS = (("V001-EIG01-1", "real", complex(-5.38, 0), "real"),
                ("V001-EIG01-2RE", "complex", complex(1.2, 2.03), "real"),
                ("V001-EIG01-2IM", "complex", complex(1.2, 2.03), "imag"),
                ("V001-EIG01-3", "real", complex(-1.46, 0), "real"))


def matched_value(eigs, kind: str, target: complex, part: str) -> float:
    """The model's number for one published root, matched as the claim extractors match it
    (vtolstudy.vertigo.extract.modes): the real eigenvalue (|Im| < 1e-8) nearest a real target, or
    the real/imaginary part of the eigenvalue with Im > 0 nearest a complex target; NaN when the
    model has no eigenvalue of that class."""
    lam = np.asarray(eigs, dtype=complex)
    real = np.abs(lam.imag) < 1e-8
    if kind == "real":
        r = lam[real].real
        return float(r[np.argmin(np.abs(r - target.real))]) if r.size else float("nan")
    c = lam[~real & (lam.imag > 0)]
    if not c.size:
        return float("nan")
    z = c[np.argmin(np.abs(c - target))]
    return float(z.real if part == "real" else z.imag)


def root_reach(system_of, Iy_range, Cm_q_range, claims=HOVER_CLAIMS, n: int = 25):
    """Which published roots the model reaches with (Iy, Cm_q) anywhere in the given range (issue 28).

    system_of : callable(Iy, Cm_q) -> A at the root's speed (the hover point for :data:`HOVER_CLAIMS`).
    Iy_range, Cm_q_range : (low, high); the box is sampled on an n x n grid (endpoints included).
    claims : (claim id, kind, target, part) as :func:`matched_value` takes them.
    Returns {claim id: {"low", "high" (the range of the matched value over the box, rad s-1), "best"
    (the value nearest the target), "best_Iy", "best_Cm_q" (where), "n_matched"}}; a claim with no
    matched value anywhere has NaN bounds.
    """
    Iys = np.linspace(float(Iy_range[0]), float(Iy_range[1]), n)
    Cms = np.linspace(float(Cm_q_range[0]), float(Cm_q_range[1]), n)
    vals = {c[0]: [] for c in claims}
    for Iy in Iys:
        for Cm in Cms:
            eigs = np.linalg.eigvals(system_of(float(Iy), float(Cm)))
            for cid, kind, target, part in claims:
                vals[cid].append((matched_value(eigs, kind, target, part), float(Iy), float(Cm)))
    out = {}
    for cid, kind, target, part in claims:
        t = target.real if part == "real" else target.imag
        v = [x for x in vals[cid] if np.isfinite(x[0])]
        if not v:
            out[cid] = {"low": float("nan"), "high": float("nan"), "best": float("nan"), "best_Iy": float("nan"),
                        "best_Cm_q": float("nan"), "n_matched": 0}
            continue
        b = min(v, key=lambda x: abs(x[0] - t))
        out[cid] = {"low": min(x[0] for x in v), "high": max(x[0] for x in v), "best": b[0], "best_Iy": b[1],
                    "best_Cm_q": b[2], "n_matched": len(v)}
    return out


def identification_record(system_of, targets, starts, bounds, fit, hover_system_of=None, n_grid: int = 25):
    """The part of identified.nc that says what the identification does not know (issue 28), as an
    xarray Dataset to merge into the artifact:

    - ``p_value`` of the full fit; ``Iy_stderr_scaled``, ``Cm_q_stderr_scaled`` (Birge: stderr x
      sqrt(chi2_red)); ``Iy_unbounded``, ``Cm_q_unbounded`` and ``chi2_unbounded``: the optimum with
      Cm_q free of its bound (where a fit that stops at Cm_q = 0 would go); ``Iy_at_bound``,
      ``Cm_q_at_bound`` (1/0);
    - the subset table over ``subset`` (:func:`subset_fits`): ``subset_name``, ``subset_Iy``,
      ``subset_Cm_q``, ``subset_chi2``, ``subset_dof``, ``subset_at_bound``, ``subset_determined``;
    - ``Iy_range``, ``Cm_q_range`` over ``bound`` = [low, high] (:func:`model_form_range`, same
      units as Iy, Cm_q): the interface the uncertainty stage and the robustness LFT read;
    - with ``hover_system_of``: ``root_reach`` (hover_claim, bound), ``root_best``, ``root_best_Iy``,
      ``root_best_Cm_q`` over ``hover_claim`` (:func:`root_reach` over that range).
    """
    import xarray as xr

    rows = subset_fits(system_of, targets, starts, bounds)
    rng = model_form_range(rows)
    free = fit_dynamics_free(system_of, targets, starts, bounds[0])
    S = "subset"
    ds = xr.Dataset({
        "p_value": ((), fit["p_value"], {"units": "1", "long_name": "p-value of the full fit: P(chi2_dof >= chi2), "
                                          "the tolerances read as standard deviations"}),
        "Iy_stderr_scaled": ((), fit["Iy_stderr_scaled"], {"units": "kg m2", "long_name": "Birge-scaled standard "
                                                            "error of Iy: stderr x sqrt(chi2_reduced)"}),
        "Cm_q_stderr_scaled": ((), fit["Cm_q_stderr_scaled"], {"units": "rad-1", "long_name": "Birge-scaled standard "
                                                                "error of Cm_q (meaningless on its bound: see Cm_q_unbounded)"}),
        "Iy_at_bound": ((), int(fit["Iy_at_bound"]), {"units": "1", "long_name": "Iy ended on a bound of its search"}),
        "Cm_q_at_bound": ((), int(fit["Cm_q_at_bound"]), {"units": "1", "long_name": "Cm_q ended on a bound of its "
                                                          "search (0: no pitch damping)"}),
        "Iy_unbounded": ((), free["Iy"], {"units": "kg m2", "long_name": "Iy of the optimum with Cm_q free of its bound"}),
        "Cm_q_unbounded": ((), free["Cm_q"], {"units": "rad-1", "long_name": "where the fit would put Cm_q without "
                                              "its physical bound Cm_q <= 0"}),
        "chi2_unbounded": ((), free["chi2"], {"units": "1", "long_name": "chi2 of the optimum with Cm_q free"}),
        "subset_name": (S, np.array([r["subset"] for r in rows]), {"units": "1", "long_name": "the targets refitted"}),
        "subset_Iy": (S, np.array([r["Iy"] for r in rows]), {"units": "kg m2", "long_name": "Iy fitted to the subset"}),
        "subset_Cm_q": (S, np.array([r["Cm_q"] for r in rows]), {"units": "rad-1", "long_name": "Cm_q fitted to the subset"}),
        "subset_chi2": (S, np.array([r["chi2"] for r in rows]), {"units": "1", "long_name": "chi2 of the subset fit"}),
        "subset_dof": (S, np.array([r["dof"] for r in rows]), {"units": "1", "long_name": "residuals - 2 of the subset"}),
        "subset_at_bound": (S, np.array([int(r["at_bound"]) for r in rows]), {"units": "1", "long_name": "the subset fit ends on a bound"}),
        "subset_determined": (S, np.array([int(r["determined"]) for r in rows]), {
            "units": "1", "long_name": "the subset fixes both parameters (Jacobian rank 2)"}),
        "Iy_range": ("bound", np.array(rng["Iy"]), {"units": "kg m2", "long_name": "model-form range of Iy: min and max "
                                                    "over the subset refits that determine the parameters"}),
        "Cm_q_range": ("bound", np.array(rng["Cm_q"]), {"units": "rad-1", "long_name": "model-form range of Cm_q: min "
                                                        "and max over the subset refits that determine the parameters"}),
    }, coords={"bound": ("bound", ["low", "high"]), S: (S, np.arange(len(rows)), {"units": "1", "long_name": "index of the subset refit"})})
    if hover_system_of is not None:
        reach = root_reach(hover_system_of, rng["Iy"], rng["Cm_q"], n=n_grid)
        ids = [c[0] for c in HOVER_CLAIMS]
        H = "hover_claim"
        ds = ds.assign_coords({H: (H, ids)})
        ds["root_reach"] = ((H, "bound"), np.array([[reach[c]["low"], reach[c]["high"]] for c in ids]), {
            "units": "rad s-1", "long_name": "range of the model's matched hover root over the (Iy, Cm_q) range"})
        for k, u, ln in (("best", "rad s-1", "matched value nearest the published root over the range"),
                         ("best_Iy", "kg m2", "Iy where the matched value is nearest"),
                         ("best_Cm_q", "rad-1", "Cm_q where the matched value is nearest")):
            ds[f"root_{k}"] = (H, np.array([reach[c][k] for c in ids]), {"units": u, "long_name": ln})
    return ds
