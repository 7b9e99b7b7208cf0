"""Robustness of a state-feedback loop u = -K x (any vehicle): margins at the plant input, stability
over samples, and a parametric stability margin from an affine LFT (real mu bounds).

python-control is imported here (inside the functions, so only the robustness job pays for it): its
``stability_margins`` and ``disk_margins`` are the field's implementations (tests/test_import_rules.py
allows this module besides vtolstudy.linear.lqr). The mu upper bound comes from SLICOT's AB13MD
(``slycot.ab13md``, Fan, Tits & Doyle 1991), the one Python-available library bound.

Loop at a time, input i: the loop broken at the i-th plant input with the other loops closed,
L_i(s) = k_i (sI - A + B_{-i} K_{-i})^-1 b_i (a SISO loop with negative feedback).

Parametric margin. The closed loop A_cl(delta) = A0 + sum_i delta_i E_i (first order in the
scaled parameters delta, |delta_i| <= 1 the declared range) is written as an LFT: each E_i = L_i R_i
(SVD, rank r_i), M(s) = R (sI - A0)^-1 L, Delta = diag(delta_i I_{r_i}), real. The stability margin
k_m = 1 / sup_w mu_Delta(M(jw)) is the smallest ||delta||_inf that destabilises the loop.
  * lower bound on mu (upper bound on k_m): a search over directions d (box vertices, axes and
    seeded random directions) for the smallest t with max Re eig(A0 + t sum d_i E_i) >= 0; the
    perturbation found destabilises the affine model, so k_m <= t (an achieved, not a bound-by-theory,
    value);
  * upper bound on mu (lower bound on k_m): slycot.ab13md on a frequency grid with every rank-one
    part of every delta_i as its own real scalar (a larger set than the repeated scalars, so the bound
    stays valid); valid at the grid frequencies only.
"""
from __future__ import annotations

import numpy as np


def loop_transfer(A, B, K, i: int):
    """(A_i, b_i, k_i) of the loop broken at input i with the other loops closed (state space)."""
    A, B, K = (np.asarray(M, dtype=float) for M in (A, B, K))
    others = [j for j in range(B.shape[1]) if j != i]
    Ai = A - B[:, others] @ K[others, :]
    return Ai, B[:, [i]], K[[i], :]


def loop_margins(A, B, K, omega) -> dict:
    """Margins of every input loop (loop at a time) and the multi-loop disk margin at the plant input.

    Returns {"gm_up" (m,): smallest gain increase factor that destabilises (inf: none),
    "gm_down" (m,): largest gain reduction factor that destabilises (0: none), "pm" (m,) deg
    (smallest phase margin; inf: no gain crossover), "wc" (m,) rad s-1 (gain crossover of that pm),
    "disk" (m,): loop-at-a-time disk margin alpha (balanced, skew 0), "disk_gm" (m,) factor,
    "disk_pm" (m,) deg, "disk_mimo": the simultaneous multi-loop disk margin alpha (when every input's
    perturbation is independent), "cl_stable": closed loop stable}. omega: rad s-1 grid of the disk
    margins."""
    import control as ct

    A, B, K = (np.asarray(M, dtype=float) for M in (A, B, K))
    m = B.shape[1]
    out = {k: np.full(m, np.nan) for k in ("gm_up", "gm_down", "pm", "wc", "disk", "disk_gm", "disk_pm")}
    out["cl_stable"] = bool(np.max(np.linalg.eigvals(A - B @ K).real) < 0)
    for i in range(m):
        L = ct.ss(*loop_transfer(A, B, K, i), 0.0)
        gm, pm, sm, wpc, wgc, wms = ct.stability_margins(L, returnall=True)
        gm, pm = np.atleast_1d(gm), np.atleast_1d(pm)
        up = gm[gm > 1]
        down = gm[(gm < 1) & (gm > 0)]
        out["gm_up"][i] = float(up.min()) if up.size else np.inf
        out["gm_down"][i] = float(down.max()) if down.size else 0.0
        if pm.size:
            j = int(np.argmin(np.abs(pm)))
            out["pm"][i], out["wc"][i] = float(abs(pm[j])), float(np.atleast_1d(wgc)[j])
        else:
            out["pm"][i] = np.inf
        dm, dgm, dpm = ct.disk_margins(L, omega, skew=0.0)
        # python-control gives the disk-based gain margin in dB
        out["disk"][i], out["disk_gm"][i], out["disk_pm"][i] = float(dm), float(10 ** (dgm / 20)), float(dpm)
    out["disk_mimo"] = disk_margin_mimo(A, B, K, omega)
    return out


def disk_margin_mimo(A, B, K, omega) -> float:
    """Simultaneous balanced disk margin at the plant input: 1 / max_w mu(0.5 (S - T)(jw)) with a
    diagonal complex uncertainty (one complex scalar per input), mu by slycot.ab13md (an upper bound
    of mu, so this margin is a guaranteed lower bound on the grid); L = K (sI - A)^-1 B."""
    from slycot import ab13md

    A, B, K = (np.asarray(M, dtype=float) for M in (A, B, K))
    m = B.shape[1]
    n = A.shape[0]
    worst = 0.0
    for w in np.asarray(omega, dtype=float):
        L = K @ np.linalg.solve(1j * w * np.eye(n) - A, B)
        S = np.linalg.inv(np.eye(m) + L)
        Z = 0.5 * (S - (np.eye(m) - S))  # 0.5 (S - T)
        mu = ab13md(Z, np.ones(m, dtype=np.int32), 2 * np.ones(m, dtype=np.int32))[0]
        worst = max(worst, float(mu))
    return 1.0 / worst if worst > 0 else np.inf


def stability_fraction(A, B, K) -> tuple[float, int, int]:
    """(fraction stable, n stable, n finite) of the closed loops A_s - B_s K over samples s:
    A (S, n, n), B (S, n, m), K (m, n) the one gain applied to every sample; stable = every eigenvalue
    with a negative real part; samples with non-finite A or B are not counted."""
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    ok = np.all(np.isfinite(A), axis=(1, 2)) & np.all(np.isfinite(B), axis=(1, 2))
    if not ok.any():
        return float("nan"), 0, 0
    Acl = A[ok] - B[ok] @ np.asarray(K, dtype=float)
    st = np.max(np.linalg.eigvals(Acl).real, axis=1) < 0
    return float(st.mean()), int(st.sum()), int(ok.sum())


def lft(E, rank_tol: float = 1e-9):
    """Factors E_i = L_i R_i (SVD; rank r_i: singular values above rank_tol times the largest of all):
    returns (L (n, r), R (r, n), owner (r,): the parameter index of every column)."""
    E = [np.asarray(e, dtype=float) for e in E]
    top = max([np.linalg.norm(e, 2) for e in E] + [0.0])
    Ls, Rs, owner = [], [], []
    for i, e in enumerate(E):
        U, s, Vt = np.linalg.svd(e)
        r = int(np.sum(s > rank_tol * max(top, 1e-300)))
        if r:
            Ls.append(U[:, :r] * np.sqrt(s[:r]))
            Rs.append(np.sqrt(s[:r])[:, None] * Vt[:r])
            owner += [i] * r
    n = E[0].shape[0]
    if not owner:
        return np.zeros((n, 0)), np.zeros((0, n)), np.zeros(0, int)
    return np.hstack(Ls), np.vstack(Rs), np.array(owner)


def _rightmost(A0, E, t, d):
    """max Re eig(A0 + t sum d_i E_i) for a scalar t or an array of t (vectorised)."""
    D = np.tensordot(np.asarray(d, dtype=float), E, 1)
    t = np.asarray(t, dtype=float)
    return np.max(np.linalg.eigvals(A0 + t[..., None, None] * D).real, axis=-1)


def first_crossing(A0, E, d, scan, t_hi: float | None = None, iters: int = 60):
    """Smallest t in (0, scan[-1]] with max Re eig(A0 + t sum d_i E_i) >= 0 along the direction d, or
    None. Every point of ``scan`` is tested (issue 29: not only those below a best found so far), the
    first sign change is bisected, and before it every local maximum of the sampled rightmost real
    part is maximised between its neighbours (scipy's bounded minimize_scalar): a crossing and a
    return to stability between two scan points is found too. ``t_hi``: only crossings below it are
    wanted (a bound, e.g. the physical range along d); the scan is cut there, with t_hi its last point."""
    from scipy.optimize import minimize_scalar

    scan = np.asarray(scan, dtype=float)
    if t_hi is not None:
        if not t_hi > 0:
            return None
        scan = np.append(scan[scan < t_hi], t_hi)
    g = _rightmost(A0, E, scan, d)
    hit = np.flatnonzero(g >= 0)
    end = int(hit[0]) if hit.size else scan.size
    lo_hi = None
    # local maxima of g before the first sign change (end points included as neighbours)
    gg = np.concatenate([[-np.inf], g[:end], [-np.inf]])
    for k in range(1, end + 1):
        if gg[k] >= gg[k - 1] and gg[k] >= gg[k + 1]:
            a = scan[k - 2] if k >= 2 else 0.0
            b = scan[k] if k < scan.size else scan[-1]
            if b <= a:
                continue
            r = minimize_scalar(lambda t: -float(_rightmost(A0, E, t, d)), bounds=(a, b), method="bounded",
                                options={"xatol": 1e-7 * max(b, 1.0)})
            if -r.fun >= 0:
                lo_hi = (a, float(r.x))
                break
    if lo_hi is None:
        if not hit.size:
            return None
        lo_hi = (scan[end - 1] if end else 0.0, scan[end])
    lo, hi = lo_hi
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _rightmost(A0, E, mid, d) >= 0 else (mid, hi)
    return float(hi)


def destabilising_search(A0, E, n_random: int = 40, seed: int = 0, t_max: float = 100.0, iters: int = 60,
                         bounds=None):
    """Smallest ||delta||_inf found that makes A0 + sum delta_i E_i not strictly stable.

    Directions: the 2^p vertices of the unit box (p <= 8), the 2p signed axes and ``n_random`` seeded
    uniform directions scaled to ||d||_inf = 1; along each, :func:`first_crossing` on a geometric
    scan (60 points from 1e-3 to t_max): every scan point tested, every sign change and every local
    peak of the rightmost real part between scan points examined, the crossing bisected.
    ``bounds`` (p, 2): optional box lo_i <= delta_i <= hi_i (lo_i <= 0 <= hi_i) of the physically
    possible perturbations (issue 29): along a direction only t with t d inside it counts, so a
    perturbation outside the box is never returned. Returns (t, delta) or (inf, None) if none
    destabilises (within the box) up to t_max; t is an upper bound on the stability margin k_m over
    the box (1/t a lower bound on mu)."""
    A0 = np.asarray(A0, dtype=float)
    E = np.asarray(E, dtype=float)
    p = E.shape[0]
    if np.max(np.linalg.eigvals(A0).real) >= 0:
        return 0.0, np.zeros(p)
    dirs = []
    if p <= 8:
        grid = np.array(np.meshgrid(*[[-1.0, 1.0]] * p, indexing="ij")).reshape(p, -1).T
        dirs += list(grid)
    dirs += list(np.vstack([np.eye(p), -np.eye(p)]))
    rng = np.random.default_rng(seed)
    R = rng.uniform(-1, 1, (n_random, p))
    dirs += list(R / np.max(np.abs(R), axis=1, keepdims=True))
    if bounds is not None:
        bounds = np.asarray(bounds, dtype=float)
        if bounds.shape != (p, 2) or np.any(bounds[:, 0] > 0) or np.any(bounds[:, 1] < 0):
            raise ValueError("bounds must be (p, 2) with lo <= 0 <= hi for every parameter")

    best, best_d = np.inf, None
    scan = np.geomspace(1e-3, t_max, 60)
    for d in dirs:
        t_hi = None
        if bounds is not None:   # the largest t with t d inside the box
            with np.errstate(divide="ignore", invalid="ignore"):
                lim = np.where(d > 0, bounds[:, 1] / d, np.where(d < 0, bounds[:, 0] / d, np.inf))
            t_hi = float(min(np.min(lim), t_max))
        t = first_crossing(A0, E, d, scan, t_hi, iters)
        if t is not None and t < best:
            best, best_d = t, t * d
    return float(best), best_d


def crossing_frequency(A0, E, delta) -> float:
    """|Im| (rad s-1) of the rightmost eigenvalue of A0 + sum delta_i E_i: the frequency at which a
    destabilising perturbation found by :func:`destabilising_search` puts a pole on the imaginary axis.
    Adding it to the frequency grid of :func:`mu_upper_bound` makes 1/mu_upper <= k_search hold (mu at
    that frequency is at least 1/||delta||), which a coarse grid alone does not guarantee."""
    lam = np.linalg.eigvals(np.asarray(A0, dtype=float) + np.tensordot(np.asarray(delta, dtype=float),
                                                                       np.asarray(E, dtype=float), 1))
    return float(abs(lam[np.argmax(lam.real)].imag))


def mu_upper_bound_refined(A0, L, R, omega, rounds: int = 2, peaks: int = 2, points: int = 6):
    """:func:`mu_upper_bound` on ``omega``, then ``rounds`` times on a dense grid (``points`` per side)
    between the neighbours of the ``peaks`` highest local maxima of the bound found so far (issue 29:
    the bound holds only at the frequencies evaluated; between grid points it may be higher).
    Returns (peak, its frequency, the sorted grid evaluated (K,), the bound on it (K,))."""
    grid = np.unique(np.asarray(omega, dtype=float))
    vals = np.array([mu_upper_bound(A0, L, R, [w])[0] for w in grid])
    for _ in range(rounds):
        order = np.argsort(vals)[::-1]
        loc = [k for k in order if (k == 0 or vals[k] >= vals[k - 1]) and (k == grid.size - 1 or vals[k] >= vals[k + 1])]
        new = []
        for k in loc[:peaks]:
            a = grid[k - 1] if k > 0 else grid[k]
            b = grid[k + 1] if k < grid.size - 1 else grid[k]
            if b > a:
                new.append(np.linspace(a, b, 2 * points + 1)[1:-1])
        if not new:
            break
        add = np.setdiff1d(np.concatenate(new), grid)
        if not add.size:
            break
        grid = np.concatenate([grid, add])
        vals = np.concatenate([vals, [mu_upper_bound(A0, L, R, [w])[0] for w in add]])
        o = np.argsort(grid)
        grid, vals = grid[o], vals[o]
    k = int(np.argmax(vals))
    return float(vals[k]), float(grid[k]), grid, vals


def mu_upper_bound(A0, L, R, omega) -> tuple[float, float]:
    """(max over the grid of the slycot.ab13md upper bound of the real mu of M(jw) = R (jwI - A0)^-1 L,
    the frequency of that maximum); every column of L a real scalar block. 1/value is a lower bound
    on the stability margin k_m at the grid frequencies (w = 0 should be in the grid)."""
    from slycot import ab13md

    A0 = np.asarray(A0, dtype=float)
    r = L.shape[1]
    if r == 0:
        return 0.0, float("nan")
    n = A0.shape[0]
    best, wbest = 0.0, float("nan")
    for w in np.asarray(omega, dtype=float):
        M = R @ np.linalg.solve(1j * w * np.eye(n) - A0, L)
        if r == 1:  # AB13MD returns 0 for a 1x1 real block; the real mu of a scalar z is |z| if z is real
            z = complex(M[0, 0])
            mu = abs(z) if abs(z.imag) <= 1e-12 * abs(z) else 0.0
            if mu > best:
                best, wbest = float(mu), float(w)
            continue
        # always a cold start: AB13MD's warm start (argument x) was seen not to return
        mu = ab13md(M.astype(complex), np.ones(r, dtype=np.int32), np.ones(r, dtype=np.int32))[0]
        if mu > best:
            best, wbest = float(mu), float(w)
    return best, wbest
