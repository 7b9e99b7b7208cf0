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


def fit_eta(target_W, sigma_W, hover_point_z, V):
    """eta such that the electrical power at the hover point equals target_W.

    P = T (V cos a + w) / eta is linear in 1/eta: eta = P_ideal / P_target,
    stderr = eta sigma / P_target.
    """
    T, a, w = hover_point_z[0], hover_point_z[1], hover_point_z[4]
    P_ideal = float(electrical_power(T, w, V, a, 1.0))
    eta = P_ideal / target_W
    if not 0 < eta <= 1:
        raise ValueError(f"hover power target {target_W} W implies eta = {eta:.3f}, outside (0, 1]")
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
    }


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
