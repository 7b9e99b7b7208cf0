"""Calibration-consistent samples: the calibrated parameters re-solved for every sample (issue 18).

A calibrated parameter was fitted GIVEN the other inputs: the Lamar chord makes C_m(CG) vanish at
V001-CM-ZERO given x_p, x_e, K_p, K_v, x_cg; k_N makes the maximum trim elevon equal V001-DM-MAX
given x_prop, the mass, the coefficients; eta makes the hover power equal V001-P-HOVER given the
hover thrust; (I_y, C_mq) fit the 13 m/s eigenvalues V001-EIG13-* given the trim there. Sampling
such a parameter independently of the inputs it was fitted with undoes the calibration (the band
of the calibration target then exceeds the target's own tolerance). Here each sample draws the
calibration TARGETS within their tolerances together with the assumed and printed inputs, and the
calibrated parameters are solved again for that sample, batched over the samples:

- chord: closed form (:func:`vtolstudy.vertigo.calibrate.chord_for_cm_zero`, eq. 3 is linear in c);
- k_N: secant iterations on max_V delta_m(k_N) - target, each a batched trim (vtolstudy.vertigo.batch)
  on the speeds around the maximum, warm-started; then one full sweep at the solved k_N, which the
  propagation reuses (the re-fit residual is measured on that full sweep);
- eta: closed form eta = P_ideal(hover) / P_target (the trim does not depend on eta);
- I_y, C_mq: a projected Levenberg-Marquardt on the tolerance-scaled eigenvalue residuals of
  vtolstudy.vertigo.identify.eigen_residuals (same matching, same count: one residual per real
  target, two per complex pair), vectorised over the samples. C_mq <= 0 is a bound of the fit: a
  sample whose optimum lies at C_mq = 0 is re-solved WITH the bound active (its C_mq is exactly 0),
  never drawn from a Gaussian around the bound. The misfit of the 13 m/s targets (chi2_red >> 1) is
  a model-form error, reported by identify, and never folded into the spread. Since issue 28 the
  default study does NOT re-solve I_y, C_mq: config declares them with law ``model_form`` (uniform
  over the identification's subset-refit range, identified.nc Iy_range/Cm_q_range), so they arrive
  in ``values`` as drawn; the re-solve stays for a study that draws the V001-EIG13-* targets instead.

Written by hand (and why): scipy.optimize.least_squares and brentq solve one problem per call; the
samples are thousands of independent 1- and 2-parameter problems, solved here as array operations
(the speed budget of issue 20). A state matrix A(I_y, C_mq) at the fit point is affine in C_mq and
in 1/I_y on its pitch row only (M/I_y, M_q = rho A l^2 V_R C_mq q / 4), so two linearizations per
sample give it for every (I_y, C_mq) (tested against the full linearization).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .aero import WingCoefficients
from .batch import BatchParams, solve_batch, sweep_batch, take_coefficients
from .trim import electrical_power

#: calibrated parameter -> the calibration claims that determine it
SOLVES = {"chord": ("V001-CM-ZERO",), "k_N": ("V001-DM-MAX",), "eta": ("V001-P-HOVER",), "kv": ("V001-P-HOVER",),
          "Iy": ("V001-EIG13-1", "V001-EIG13-2", "V001-EIG13-3RE", "V001-EIG13-3IM"),
          "Cm_q": ("V001-EIG13-1", "V001-EIG13-2", "V001-EIG13-3RE", "V001-EIG13-3IM")}
#: the eigenvalue targets of (Iy, Cm_q) (as vtolstudy.vertigo.identify.EIG13_TARGETS)
EIG_SPEC = (("real", "V001-EIG13-1", None), ("real", "V001-EIG13-2", None),
            ("complex", "V001-EIG13-3RE", "V001-EIG13-3IM"))


@dataclass(frozen=True)
class FitSettings:
    """Bounds and tolerances of the re-solves (the calibration rules' own config).

    chord_bounds (m), k_N_bounds (1), Iy_bounds (kg m2, 0 < lo), Cm_q_bounds (rad-1, hi <= 0),
    fit_speed (m s-1, a grid point), dm_tol (deg, |max dm - target| to call k_N converged),
    window (grid points either side of each sample's maximum elevon where the k_N iterations
    re-solve the trim).
    """

    chord_bounds: tuple
    k_N_bounds: tuple
    Iy_bounds: tuple
    Cm_q_bounds: tuple
    fit_speed: float = 13.0
    dm_tol: float = 1e-6
    window: int = 3
    max_secant: int = 12
    max_lm: int = 60
    kv_bounds: tuple = (10.0, 200.0)


# ----------------------------------------------------------------------------- chord
def solve_chord(alpha0_deg, c: WingCoefficients, x_cg):
    """Chord (m, shape (n,)) with C_m(CG) = 0 at alpha0_deg (n,): eq. 3 is linear in the chord."""
    a = np.radians(np.asarray(alpha0_deg, dtype=float))
    pot = np.asarray(c.Kp) * np.sin(a) * np.cos(a)
    vort = np.asarray(c.Kv) * np.sin(a) * np.abs(np.sin(a))
    return np.asarray(x_cg) * (pot + vort) / (np.asarray(c.xp) * pot + np.asarray(c.xe) * vort)


# ----------------------------------------------------------------------------- k_N
def _max_dm(Z, conv):
    dm = np.where(conv, np.degrees(Z[:, 8, :]), np.nan)
    with np.errstate(all="ignore"):
        return np.nanmax(np.where(np.isfinite(dm), dm, -np.inf), axis=0)


def solve_k_N(target_deg, V_grid, p: BatchParams, c: WingCoefficients, n, s: FitSettings, tol=1e-10, max_iter=50):
    """k_N (n,) with max over the converged sweep of delta_m (deg) = target_deg (n,).

    Returns (k_N, sweep at k_N (the dict of sweep_batch), residual deg (n,), converged (n,)).
    converged: |residual| <= s.dm_tol on the FULL sweep at the solved k_N and k_N inside its bounds.
    """
    target = np.asarray(target_deg, dtype=float)
    lo, hi = s.k_N_bounds
    k0 = np.broadcast_to(np.asarray(p.k_N, dtype=float), (n,)).copy()
    sw = sweep_batch(V_grid, p, c, n, tol, max_iter)
    f0 = _max_dm(sw["Z"], sw["converged"]) - target
    # the speeds where the maximum can be: each sample's own argmax at k0 and s.window grid points
    # either side (the final full sweep checks that the maximum stayed there)
    dm0 = np.where(sw["converged"], sw["Z"][:, 8, :], -np.inf)
    imax = np.argmax(dm0, axis=0)
    nV = V_grid.size
    offsets = np.arange(-s.window, s.window + 1)
    win = np.clip(imax[None, :] + offsets[:, None], 0, nV - 1)  # (n_off, n)
    Zw = sw["Z"].copy()  # warm starts (nV, 10, n), updated in place
    k = k0.copy()
    f = f0.copy()
    k_prev, f_prev = k0.copy(), f0.copy()
    met0 = np.abs(f0) <= s.dm_tol
    k = np.where(met0, k0, np.clip(k0 * (1.0 - 0.1 * np.sign(f0)), lo, hi))  # first step: 10 % against the error
    todo = np.flatnonzero(~met0)
    for _ in range(s.max_secant):
        if todo.size == 0:
            break
        dm = np.full(todo.size, -np.inf)
        wt = win[:, todo]
        for i in np.unique(wt):
            sel = np.flatnonzero((wt == i).any(axis=0))  # positions in todo whose window holds speed i
            js = todo[sel]
            pt = replace(p.take(js), k_N=k[js])
            z, _, ok, _ = solve_batch(V_grid[i], Zw[i][[0, 1, 8]][:, js], pt, take_coefficients(c, js), tol, max_iter)
            dm[sel] = np.maximum(dm[sel], np.where(ok, np.degrees(z[8]), -np.inf))
            Zw[i][:, js] = np.where(ok, z, Zw[i][:, js])
        fk = dm - target[todo]
        with np.errstate(all="ignore"):
            slope = (fk - f_prev[todo]) / (k[todo] - k_prev[todo])
            k_new = k[todo] - fk / slope
        k_new = np.where(np.isfinite(k_new), np.clip(k_new, lo, hi), k[todo])
        k_prev[todo], f_prev[todo] = k[todo], fk
        f[todo] = fk
        done = np.abs(fk) <= 0.1 * s.dm_tol
        k[todo] = np.where(done, k[todo], k_new)
        todo = todo[~done & (np.abs(k_new - k_prev[todo]) > 1e-14)]
    sw = sweep_batch(V_grid, replace(p, k_N=k), c, n, tol, max_iter)
    res = _max_dm(sw["Z"], sw["converged"]) - target
    ok = np.isfinite(res) & (np.abs(res) <= s.dm_tol) & (k >= lo) & (k <= hi)
    return k, sw, res, ok


# ----------------------------------------------------------------------------- K_v (issue 29)
def solve_kv(target_W, omega, Q, resistance, no_load_current, n_motors, bounds=(10.0, 200.0)):
    """Motor speed constant K_v (rad s-1 V-1, (n,)) with the blade-element hover power equal to target_W
    for every sample: the propeller's rotor speed omega (rad s-1) and total torque Q (N m) at the hover
    trim do not depend on K_v, so P_el(K_v) = n (omega/K_v + I R) I, I = Q K_v / n + I_0, and
    P_el K_v / n = P K_v / n is the cubic R a^2 k^3 + 2 R a b k^2 + (omega a + R b^2 - P/n) k + omega b = 0
    (a = Q / n, b = I_0). Its largest real root is the rising branch, the one the identification takes
    (vtolstudy.vertigo.identify.fit_motor_kv); roots by the companion matrices' eigenvalues, on
    arrays. R, I_0 may be per-sample arrays (the motor constants drawn over their ranges). Returns
    (kv (n,), ok (n,): a real root inside ``bounds``)."""
    P, om, Q, R, I0 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in
                                             (target_W, omega, Q, resistance, no_load_current)))
    a = Q / n_motors
    b = I0
    c3, c2, c1, c0 = R * a * a, 2 * R * a * b, om * a + R * b * b - P / n_motors, om * b
    n = P.size
    C = np.zeros((n, 3, 3))
    with np.errstate(all="ignore"):
        C[:, 0, :] = -np.stack([c2 / c3, c1 / c3, c0 / c3], axis=-1).reshape(n, 3)
    C[:, 1, 0] = 1.0
    C[:, 2, 1] = 1.0
    ok = np.isfinite(C).all(axis=(1, 2)) & (c3.ravel() > 0)
    roots = np.full((n, 3), np.nan + 0j)
    if ok.any():
        roots[ok] = np.linalg.eigvals(C[ok])
    real = np.where(np.abs(roots.imag) <= 1e-9 * np.maximum(np.abs(roots.real), 1.0), roots.real, np.nan)
    pos = np.where(real > 0, real, -np.inf)
    kv = np.max(pos, axis=1) if n else np.zeros(0)   # -inf: no positive real root (the power is unreachable)
    kv = np.where(np.isfinite(kv), kv, np.nan).reshape(P.shape)
    lo, hi = bounds
    return kv, np.isfinite(kv) & (kv >= lo) & (kv <= hi)


# ----------------------------------------------------------------------------- eta
def solve_eta(target_W, Z_hover, V_hover):
    """eta (n,) with the electrical power at the hover point equal to target_W: eta = P_ideal / P."""
    T, a, w = Z_hover[0], Z_hover[1], Z_hover[4]
    ideal = electrical_power(T, w, V_hover, a, 1.0)
    eta = ideal / np.asarray(target_W, dtype=float)
    return eta, np.isfinite(eta) & (eta > 0) & (eta <= 1)


# ----------------------------------------------------------------------------- Iy, Cm_q
def eigen_residuals_batch(eigs, values, sigmas, kinds):
    """Vectorised vtolstudy.vertigo.identify.eigen_residuals: eigs (n, k) complex; values (n, t) complex
    targets (Im >= 0), sigmas (n, t, 2) (real, imaginary part), kinds: t strings 'real'|'complex'.
    Returns residuals (n, r) with r = #real + 2 #complex, in the scalar function's order."""
    eigs = np.asarray(eigs, dtype=complex)
    n, k = eigs.shape
    used = np.zeros((n, k), dtype=bool)
    rows = np.arange(n)
    out = []
    for j, kind in enumerate(kinds):
        t = values[:, j]
        cls = ((np.abs(eigs.imag) < 1e-8) if kind == "real" else (eigs.imag > 1e-8)) & ~used
        cls = np.where(cls.any(axis=1)[:, None], cls, ~used)
        d = np.where(cls, np.abs(eigs - t[:, None]), np.inf)
        m = np.argmin(d, axis=1)
        used[rows, m] = True
        lam = eigs[rows, m]
        if kind == "complex":
            dc = np.abs(eigs - np.conj(lam)[:, None]) + used * 1e300
            used[rows, np.argmin(dc, axis=1)] = True
            out.append((lam.real - t.real) / sigmas[:, j, 0])
            out.append((np.abs(lam.imag) - t.imag) / sigmas[:, j, 1])
        else:
            dr = lam.real - t.real
            out.append(np.copysign(np.hypot(dr, lam.imag), dr) / sigmas[:, j, 0])
    return np.stack(out, axis=1)


def state_matrix(A0, A1, Iy, Cm_q):
    """A (n, 5, 5) for (Iy, Cm_q) (n,) from A0 = A(1, 0), A1 = A(1, -1): the pitch row is
    (A0 - Cm_q (A1 - A0))_q / Iy, every other row is A0's."""
    from .dynamics import pitch_row_matrix
    return pitch_row_matrix(A0, A1, Iy, Cm_q)


def fit_dynamics_batch(A0, A1, values, sigmas, kinds, x0, s: FitSettings):
    """(Iy, Cm_q) per sample minimising the tolerance-scaled eigenvalue residuals, bounded.

    Parameters x = (log Iy, Cm_q), box bounds from s; projected Levenberg-Marquardt (Marquardt
    scaling, central differences, an active bound with an outward gradient held), started at x0
    (2,) (the nominal identification). Returns dict Iy, Cm_q, chi2 (n,), converged (n,),
    at_bound (n,) (C_mq or I_y on a bound), iterations.
    """
    n = A0.shape[0]
    lb = np.array([np.log(s.Iy_bounds[0]), s.Cm_q_bounds[0]])
    ub = np.array([np.log(s.Iy_bounds[1]), s.Cm_q_bounds[1]])

    def fun(X, idx):
        A = state_matrix(A0[idx], A1[idx], np.exp(X[:, 0]), X[:, 1])
        return eigen_residuals_batch(np.linalg.eigvals(A), values[idx], sigmas[idx], kinds)

    X = np.tile(np.clip(np.asarray(x0, float), lb, ub), (n, 1))
    allidx = np.arange(n)
    r = fun(X, allidx)
    cost = 0.5 * np.sum(r * r, axis=1)
    lam = np.full(n, 1e-3)
    conv = np.zeros(n, dtype=bool)
    it = np.zeros(n, dtype=int)
    h = np.array([1e-6, 1e-6])
    for _ in range(s.max_lm):
        act = np.flatnonzero(~conv)
        if act.size == 0:
            break
        Xa, ra = X[act], r[act]
        J = np.empty(ra.shape + (2,))
        for q in range(2):
            e = np.zeros(2)
            e[q] = h[q]
            J[:, :, q] = (fun(np.clip(Xa + e, lb - 1.0, ub + 1.0), act) - fun(np.clip(Xa - e, lb - 1.0, ub + 1.0), act)) / (2 * h[q])
        g = np.einsum("nri,nr->ni", J, ra)
        H = np.einsum("nri,nrj->nij", J, J)
        held = ((Xa <= lb + 1e-12) & (g > 0)) | ((Xa >= ub - 1e-12) & (g < 0))
        pg = np.where(held, 0.0, g)
        scale = np.maximum(np.abs(Xa), 1.0)
        small = np.all(np.abs(pg) * scale <= 1e-9 * np.maximum(cost[act], 1.0)[:, None], axis=1)
        D = np.maximum(np.einsum("nii->ni", H), 1e-12)
        M = H + lam[act, None, None] * np.einsum("ni,ij->nij", D, np.eye(2))
        # a held parameter takes no step: its row and column of the system become the identity
        M = np.where(held[:, :, None] | held[:, None, :], 0.0, M) + np.einsum("ni,ij->nij", held, np.eye(2))
        step = -np.linalg.solve(M, pg[:, :, None])[:, :, 0]
        Xn = np.clip(Xa + step, lb, ub)
        rn = fun(Xn, act)
        cn = 0.5 * np.sum(rn * rn, axis=1)
        better = cn < cost[act]
        tiny = np.all(np.abs(Xn - Xa) <= 1e-12 * scale, axis=1) | (better & (cost[act] - cn <= 1e-14 * cost[act]))
        X[act] = np.where(better[:, None], Xn, Xa)
        r[act] = np.where(better[:, None], rn, ra)
        cost[act] = np.where(better, cn, cost[act])
        lam[act] = np.where(better, lam[act] / 3.0, lam[act] * 4.0)
        it[act] += 1
        conv[act] = small | tiny | (lam[act] > 1e12)
    Iy, Cm_q = np.exp(X[:, 0]), X[:, 1]
    at_bound = np.any((X <= lb + 1e-12) | (X >= ub - 1e-12), axis=1)
    return {"Iy": Iy, "Cm_q": Cm_q, "chi2": 2 * cost, "converged": conv & np.all(np.isfinite(X), axis=1),
            "at_bound": at_bound, "iterations": it}


# ----------------------------------------------------------------------------- all
def eig_targets_arrays(values: dict, targets: dict, n: int):
    """(values (n, 3) complex, sigmas (n, 3, 2), kinds) of EIG_SPEC: drawn target values where
    ``values`` has them (keyed by claim id), else the published value; tolerances from ``targets``
    {claim id: (value, tolerance)}."""
    vals, sig, kinds = [], [], []
    for kind, re_id, im_id in EIG_SPEC:
        re = np.broadcast_to(np.asarray(values.get(re_id, targets[re_id][0]), float), (n,))
        if kind == "complex":
            im = np.abs(np.broadcast_to(np.asarray(values.get(im_id, targets[im_id][0]), float), (n,)))
            sig.append(np.stack([np.full(n, targets[re_id][1]), np.full(n, targets[im_id][1])], axis=1))
        else:
            im = np.zeros(n)
            sig.append(np.stack([np.full(n, targets[re_id][1])] * 2, axis=1))
        vals.append(re + 1j * im)
        kinds.append(kind)
    return np.stack(vals, axis=1), np.stack(sig, axis=1), tuple(kinds)


# ----------------------------------------------------------------------------- C_m zero (the claim)
def cm_zero_batch(c: WingCoefficients, x_cg, ref_length, n, lo_deg=1.0, hi_deg=60.0):
    """First downward zero crossing (deg) of C_m(CG) for alpha in (lo, hi), per sample (n,); NaN if none.

    The vectorised vtolstudy.vertigo.calibrate.cm_zero_alpha (same 0.5 deg scan, then bisection to
    1e-12 deg instead of brentq): the model value of the claim V001-CM-ZERO in every sample."""
    from .aero import cm_cg

    grid = np.arange(lo_deg, hi_deg + 1e-9, 0.5)
    f = lambda a_deg: cm_cg(np.radians(a_deg), c, x_cg, ref_length)
    vals = np.stack([np.broadcast_to(f(a), (n,)) for a in grid])  # (n_alpha, n)
    down = (vals[:-1] > 0) & (vals[1:] <= 0)
    has = down.any(axis=0)
    i = np.argmax(down, axis=0)
    a, b = grid[i], grid[i + 1]
    for _ in range(60):
        m = 0.5 * (a + b)
        pos = np.broadcast_to(f(m), (n,)) > 0
        a, b = np.where(pos, m, a), np.where(pos, b, m)
    return np.where(has, 0.5 * (a + b), np.nan)


# ----------------------------------------------------------------------------- orchestration
def recalibrate(values: dict, nominal: dict, V_grid, targets: dict, s: FitSettings, lift_law="linear", tol=1e-10,
                max_iter=50, model: dict | None = None, thrust_input: str = "thrust", dyn_start=None,
                propulsion: dict | None = None):
    """Re-solve the calibrated parameters of every sample.

    values: {name: (n,)} the drawn inputs: model parameters and calibration targets (keyed by claim
    id); a calibrated parameter present in ``values`` is taken as drawn (not re-solved: the
    independent sampling that undoes its calibration, kept only to show that it does); a target
    absent from ``values`` is held at its published value. nominal: {parameter: float}; targets:
    {claim id: (published value, tolerance)} of every calibration claim in SOLVES; dyn_start: (Iy,
    Cm_q) start of the dynamic fit (the nominal identification).
    Returns (parameters {name: (n,)} drawn and solved, record, sweep): record {"solved": names,
    "value", "converged", "residual": (n, len(names)) arrays, "residual_units", "chi2_dynamics" (n,),
    "at_bound" (n,) (the dynamic fit on a bound), "cm_zero" (n,) deg: the model's V001-CM-ZERO}, sweep: the batched trim sweep at the solved
    parameters (vtolstudy.vertigo.batch.sweep_batch's dict), for the propagation to reuse.
    """
    from .propagate import BatchDynamics, linearize_batch, models

    n = int(np.size(next(iter(values.values()))))
    V_grid = np.asarray(V_grid, dtype=float)
    # the hover power calibrates eta (actuator disk) or the motor's K_v (blade-element propeller, issue 29)
    power_param = "kv" if (propulsion or {}).get("power_model") == "blade_element" else "eta"
    solve = [k for k in ("chord", "k_N", power_param, "Iy", "Cm_q") if k not in values]
    if ("Iy" in solve) != ("Cm_q" in solve):
        raise ValueError("vertigo.uncertainty.inputs: Iy and Cm_q are fitted jointly; draw both or re-solve both")
    missing = sorted({cid for k in solve for cid in SOLVES[k]} - set(targets))
    if missing:
        raise ValueError(f"calibration targets {missing} are not in the claims table as calibration claims")
    tgt = lambda cid: np.broadcast_to(np.asarray(values.get(cid, targets[cid][0]), dtype=float), (n,)).copy()
    params = {k: np.asarray(v, dtype=float) for k, v in values.items() if k in nominal}
    p, c, _ = models(params, nominal, n, lift_law, model, thrust_input, propulsion)
    out_val, out_ok, out_res, units = {}, {}, {}, {}
    if "chord" in solve:
        ch = solve_chord(tgt("V001-CM-ZERO"), c, p.x_cg)
        lo, hi = s.chord_bounds
        ok = np.isfinite(ch) & (ch >= lo) & (ch <= hi)
        ch = np.where(ok, ch, nominal["chord"])
        c = replace(c, chord=ch)
        a0 = cm_zero_batch(c, p.x_cg, p.ref_length, n)
        out_val["chord"], out_ok["chord"], out_res["chord"] = ch, ok & np.isfinite(a0), a0 - tgt("V001-CM-ZERO")
        units["chord"] = "degree (first downward zero of Cm_cg - target)"
    if "k_N" in solve:
        k, sw, res, ok = solve_k_N(tgt("V001-DM-MAX"), V_grid, p, c, n, s, tol, max_iter)
        p = replace(p, k_N=k)
        out_val["k_N"], out_ok["k_N"], out_res["k_N"] = k, ok, res
        units["k_N"] = "degree (max trim delta_m - target)"
    else:
        sw = sweep_batch(V_grid, p, c, n, tol, max_iter)
    if "eta" in solve:
        target = tgt("V001-P-HOVER")
        eta, ok = solve_eta(target, sw["Z"][0], V_grid[0])
        ok &= sw["converged"][0]
        eta = np.where(ok, eta, nominal["eta"])
        p = replace(p, eta=eta)
        Zh = sw["Z"][0]
        P_model = electrical_power(Zh[0], Zh[4], V_grid[0], Zh[1], eta)
        out_val["eta"], out_ok["eta"], out_res["eta"] = eta, ok, P_model - target
        units["eta"] = "W (hover power - target)"
    if "kv" in solve:
        from .bladeelement import electrical_power_be, loads_at_thrust
        target = tgt("V001-P-HOVER")
        Zh, V0 = sw["Z"][0], V_grid[0]
        T, a, w = Zh[0], Zh[1], Zh[4]
        hov_ok = sw["converged"][0] & np.isfinite(T) & (T > 0)
        Ts, as_, ws = np.where(hov_ok, T, 1.0), np.where(hov_ok, a, 0.0), np.where(hov_ok, w, 1.0)
        with np.errstate(all="ignore"):
            ld = loads_at_thrust(p.propeller, Ts, V0 * np.cos(as_), V0 * np.sin(as_), ws, p.rho)
        m = p.motor
        kv, ok = solve_kv(target, np.real(ld["omega"]), np.real(ld["Q"]), m.resistance, m.no_load_current,
                          m.n_motors, s.kv_bounds)
        ok &= hov_ok
        kv = np.where(ok, kv, float(np.mean(np.asarray(m.kv))))
        p = replace(p, motor=replace(m, kv=kv))
        with np.errstate(all="ignore"):
            P_model = np.real(electrical_power_be(p.propeller, p.motor, Ts, V0, as_, ws, p.rho)["P_el"])
        out_val["kv"], out_ok["kv"], out_res["kv"] = kv, ok, np.where(hov_ok, P_model, np.nan) - target
        units["kv"] = "W (hover power - target)"
    chi2 = np.full(n, np.nan)
    at_bound = np.zeros(n, dtype=bool)
    if "Iy" in solve:
        i = int(np.argmin(np.abs(V_grid - s.fit_speed)))
        if abs(V_grid[i] - s.fit_speed) > 1e-6:
            raise ValueError(f"vertigo.dynamics.fit_speed {s.fit_speed} m/s is not a trim grid point")
        Z = sw["Z"][i]
        V = V_grid[i]
        a, T, dm = Z[1], Z[0], Z[8]
        x0 = np.stack([V * np.cos(a), V * np.sin(a), 0 * a, a, 0 * a])
        u0 = np.stack([T, dm])
        good = sw["converged"][i]
        A0 = linearize_batch(x0, u0, p, c, BatchDynamics(np.ones(n), np.zeros(n), thrust_input))[0]
        A1 = linearize_batch(x0, u0, p, c, BatchDynamics(np.ones(n), -np.ones(n), thrust_input))[0]
        good &= np.all(np.isfinite(A0), axis=(1, 2)) & np.all(np.isfinite(A1), axis=(1, 2))
        A0, A1 = np.where(good[:, None, None], A0, 0.0), np.where(good[:, None, None], A1, 0.0)
        vals, sig, kinds = eig_targets_arrays(values, targets, n)
        start = dyn_start if dyn_start is not None else (nominal["Iy"], nominal["Cm_q"])
        fit = fit_dynamics_batch(A0, A1, vals, sig, kinds, (np.log(start[0]), start[1]), s)
        ok = fit["converged"] & good
        out_val["Iy"] = np.where(ok, fit["Iy"], nominal["Iy"])
        out_val["Cm_q"] = np.where(ok, fit["Cm_q"], nominal["Cm_q"])
        chi2 = np.where(good, fit["chi2"], np.nan)
        at_bound = fit["at_bound"] & good
        dof = sum(1 if kd == "real" else 2 for kd in kinds) - 2
        for k in ("Iy", "Cm_q"):
            out_ok[k], out_res[k] = ok, chi2 / dof
            units[k] = "1 (reduced chi-square of the 13 m/s eigenvalue fit: the misfit)"
    full = {**params, **out_val}
    names = [k for k in ("chord", "k_N", "eta", "kv", "Iy", "Cm_q") if k in out_val]
    rec = {"solved": names,
           "value": np.stack([out_val[k] for k in names], axis=1) if names else np.zeros((n, 0)),
           "converged": np.stack([out_ok[k] for k in names], axis=1) if names else np.zeros((n, 0), bool),
           "residual": np.stack([out_res[k] for k in names], axis=1) if names else np.zeros((n, 0)),
           "residual_units": [units[k] for k in names], "chi2_dynamics": chi2, "at_bound": at_bound,
           "cm_zero": cm_zero_batch(c, p.x_cg, p.ref_length, n)}
    return full, rec, sw


# ----------------------------------------------------------------------------- the check
def calibration_check(claim_values: np.ndarray, claim_ids, targets: dict, misfit: dict,
                      quantiles=(0.025, 0.975)) -> list[dict]:
    """Does every calibration target's 95 % band lie inside its tolerance?

    claim_values: (n, k) the model value of each calibration claim in each sample; claim_ids (k,);
    targets {claim id: (published value, tolerance)}; misfit {claim id: bool}: True when the NOMINAL
    calibration does not meet the target (a model-form error, e.g. the 13 m/s eigenvalues at
    chi2_red >> 1): its band is reported, not checked. Returns one row per claim: claim_id,
    published, tolerance, q_lo, q_hi, n (samples with a value), status 'inside' | 'OUTSIDE' |
    'misfit' | 'no value'.
    """
    rows = []
    for k, cid in enumerate(claim_ids):
        v, tol = targets[cid]
        y = np.asarray(claim_values[:, k], dtype=float)
        y = y[np.isfinite(y)]
        lo, hi = (np.quantile(y, quantiles) if y.size else (np.nan, np.nan))
        if misfit.get(cid, False):
            status = "misfit"
        elif y.size == 0:
            status = "no value"
        else:
            status = "inside" if (lo >= v - tol - 1e-12 * abs(tol) and hi <= v + tol + 1e-12 * abs(tol)) else "OUTSIDE"
        rows.append({"claim_id": cid, "published": float(v), "tolerance": float(tol), "q_lo": float(lo),
                     "q_hi": float(hi), "n": int(y.size), "status": status})
    return rows


def check_failures(rows) -> list[str]:
    """One line per calibration target whose band leaves its tolerance (or that has no value)."""
    return [f"{r['claim_id']}: 95 % band {r['q_lo']:.6g}..{r['q_hi']:.6g} is not inside the tolerance "
            f"{r['published']:g} +- {r['tolerance']:g}" if r["status"] == "OUTSIDE" else
            f"{r['claim_id']}: no sample reproduces the calibration target"
            for r in rows if r["status"] in ("OUTSIDE", "no value")]
