"""Direct collocation of an optimal-control problem, any vehicle (CasADi + IPOPT).

Trapezoidal collocation (Betts, *Practical Methods for Optimal Control*, 2nd ed., sec. 4.6) on a
uniform mesh of N intervals over a free or fixed final time t_f: nodes t_k = k t_f / N, states
X (n_x, N+1), controls U (n_u, N+1) (piecewise linear), and the defects

    x_{k+1} - x_k - h/2 (f_k + f_{k+1}) = 0,   h = t_f / N.

The model is a plain numpy function ``model(X, U) -> (F, Y)`` evaluated on all nodes at once
(X (n_x, M), U (n_u, M) -> F (n_x, M) the state derivatives, Y (n_y, M) path outputs such as an
angle of attack or a power) and *complex-safe*: CasADi sees it as one ``casadi.Callback`` whose
Jacobian is block diagonal over the nodes and computed by complex steps (exact to rounding), so
a vehicle model written for numpy (with implicit sub-solves, e.g. a propeller's induced velocity)
is reused as it is, never rewritten symbolically. The callback also gives second derivatives
(central differences of the complex-step Jacobian, :func:`complex_step_hessian`), so IPOPT runs with
``hessian_approximation = exact`` on that difference Hessian (not L-BFGS; a caller may ask for
``limited-memory``). Objective and constraints are CasADi expressions of (t_f, X, U, F, Y) built by
the caller's functions.

The mesh may be non-uniform: nodes t_k = tau_k t_f with 0 = tau_0 < ... < tau_N = 1, h_k = t_f
(tau_{k+1} - tau_k); the objective then receives h as a (1, N) row (a scalar on a uniform mesh).

Mesh error (Betts sec. 4.7.1): the trapezoidal state interpolant is the quadratic with slopes f_k,
f_{k+1} at the ends; its defect against the dynamics vanishes at the nodes, and the interval's error
is estimated by Simpson's rule on the defect at the midpoint,
eps_k = (2 h / 3) max_i |xdot_i(t_mid) - f_i(x(t_mid), u(t_mid))| / (1 + max_k |x_i|) (relative).
:func:`solve` refines the mesh until max eps_k <= tol or ``max_rounds`` is reached, warm-started by
interpolation of the previous round's solution; every round's status is returned. Refinement
``double`` halves every interval; ``adaptive`` (issue 29) splits only the intervals above the
tolerance, each into m = ceil((eps_k / (tol/2))^(1/3)) parts (2 <= m <= 4: the trapezoid's local error
falls as h^3, Betts sec. 4.7.4), so the mesh grows where the solution needs it.

Checks beyond the estimate (issue 29): :func:`interval_integration_error` integrates the model over
every interval from the node state with the collocation's own (linear) control, by
``scipy.integrate.solve_ivp`` on all intervals at once, and returns the state error at the interval's
end; :func:`fine_grid` evaluates the states and path outputs on the collocation's state interpolant
between the nodes, where the NLP does not look, for the path constraints.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np


@dataclass
class Problem:
    """An optimal-control problem in the form :func:`solve` needs.

    model : ``model(X, U) -> (F, Y)``, numpy, complex-safe, vectorised over columns (nodes)
    n_x, n_u, n_y : sizes of state, control and path output
    objective : ``objective(tf, X, U, F, Y, h) -> casadi scalar`` (h = tf / N, a CasADi scalar)
    constraints : ``constraints(tf, X, U, F, Y) -> [(expr, lb, ub), ...]`` (CasADi expressions; lb, ub
        floats or arrays of the expression's shape, -inf/inf for one-sided)
    x_lb, x_ub (n_x,), u_lb, u_ub (n_u,) : simple bounds on every node (+-inf allowed)
    x0 : (n_x,) fixed initial state (NaN entries free); xf : (n_x,) fixed final state (NaN free)
    u0, uf : (n_u,) fixed initial / final control (NaN free); None: all free
    tf : fixed final time (s) or None (free, within tf_bounds)
    extra : names of extra scalar decision variables (e.g. slacks); the functions then receive
        them as a dict in ``Problem.extra_vars`` (set during the build)
    """

    model: Callable
    n_x: int
    n_u: int
    n_y: int
    objective: Callable
    constraints: Callable | None = None
    x_lb: np.ndarray | None = None
    x_ub: np.ndarray | None = None
    u_lb: np.ndarray | None = None
    u_ub: np.ndarray | None = None
    x0: np.ndarray | None = None
    xf: np.ndarray | None = None
    u0: np.ndarray | None = None
    uf: np.ndarray | None = None
    tf: float | None = None
    tf_bounds: tuple = (1e-3, 1e3)
    extra: tuple = ()
    extra_guess: dict = field(default_factory=dict)
    extra_vars: dict = field(default_factory=dict)


@dataclass
class Solution:
    """One solve: nodes ``t`` (N+1,), X, U, F, Y on the nodes, tf (s), the objective, IPOPT's
    return status and success flag, the largest constraint violation of the NLP (defects, bounds,
    path constraints; in their own units), the mesh error per interval ``mesh_error`` (N,), the
    iterations and the mesh sizes of every refinement round ``rounds`` [(N, status, max error)]."""

    t: np.ndarray
    X: np.ndarray
    U: np.ndarray
    F: np.ndarray
    Y: np.ndarray
    tf: float
    objective: float
    status: str
    success: bool
    constraint_violation: float
    mesh_error: np.ndarray
    iterations: int
    extra: dict
    rounds: list = field(default_factory=list)
    tau: np.ndarray | None = None

    @property
    def max_mesh_error(self) -> float:
        return float(np.max(self.mesh_error)) if self.mesh_error.size else 0.0


def complex_step_jacobian(model, X, U, h=1e-30):
    """Per-node Jacobian of [F; Y] with respect to [x; u]: (M, n_x + n_y, n_x + n_u), complex steps.

    The n_x + n_u perturbed copies of the nodes are stacked along the columns and evaluated in one
    call of the (column-vectorised) model."""
    X = np.asarray(X, dtype=float)
    U = np.asarray(U, dtype=float)
    nx, nu, M = X.shape[0], U.shape[0], X.shape[1]
    ni = nx + nu
    Z = np.tile(np.vstack([X, U]).astype(complex), (1, ni))  # column block j perturbs input j
    for j in range(ni):
        Z[j, j * M:(j + 1) * M] += 1j * h
    F, Y = model(Z[:nx], Z[nx:])
    out = np.imag(np.vstack([np.atleast_2d(F), np.atleast_2d(Y).reshape(-1, ni * M)])) / h  # (no, ni M)
    return out.reshape(out.shape[0], ni, M).transpose(2, 0, 1)  # (M, no, ni)


def _evaluate(model, X, U, n_y):
    F, Y = model(np.asarray(X, dtype=float), np.asarray(U, dtype=float))
    F = np.real(np.asarray(F, dtype=float))
    Y = np.real(np.asarray(Y, dtype=float)).reshape(n_y, X.shape[1])
    return F, Y


def complex_step_hessian(model, X, U, rel=1e-6):
    """Per-node second derivatives H (M, n_out, n_in, n_in) of [F; Y]: central differences of the
    complex-step Jacobian (all perturbed copies in one model call)."""
    X = np.asarray(X, dtype=float)
    U = np.asarray(U, dtype=float)
    nx, M = X.shape[0], X.shape[1]
    Z = np.vstack([X, U])
    ni = Z.shape[0]
    d = rel * (1.0 + np.abs(Z))  # (ni, M)
    big = np.tile(Z, (1, 2 * ni))
    for j in range(ni):
        big[j, (2 * j) * M:(2 * j + 1) * M] += d[j]
        big[j, (2 * j + 1) * M:(2 * j + 2) * M] -= d[j]
    J = complex_step_jacobian(model, big[:nx], big[nx:])  # (2 ni M, no, ni)
    J = J.reshape(ni, 2, M, J.shape[1], ni)
    H = (J[:, 0] - J[:, 1]) / (2 * d[:, :, None, None])  # (j, M, no, i)
    H = H.transpose(1, 2, 3, 0)
    return 0.5 * (H + H.transpose(0, 1, 3, 2))  # symmetric in (i, j)


def _callback(model, nx, nu, ny, M, keep: list):
    """A casadi Function z (node-major [x_0; u_0; x_1; ...]) -> [f_0; y_0; f_1; ...] with a
    block-diagonal complex-step Jacobian and its own derivative (second derivatives by differences of
    complex steps), so that IPOPT may use the exact Hessian. ``keep`` holds every callback object."""
    import casadi as ca

    ni, no = nx + nu, nx + ny
    k, r, i = np.meshgrid(np.arange(M), np.arange(no), np.arange(ni), indexing="ij")
    S1 = ca.Sparsity.triplet(no * M, ni * M, (k * no + r).ravel().tolist(), (k * ni + i).ravel().tolist())
    # nonzeros of S1 in CCS order: (node k, input i, output r); row index of that nonzero in level 2
    k2, i2, r2, j2 = np.meshgrid(np.arange(M), np.arange(ni), np.arange(no), np.arange(ni), indexing="ij")
    S2 = ca.Sparsity.triplet(M * ni * no, ni * M, ((k2 * ni + i2) * no + r2).ravel().tolist(),
                             (k2 * ni + j2).ravel().tolist())

    def split(z):
        Z = np.asarray(z, dtype=float).reshape(M, ni).T
        return Z[:nx], Z[nx:]

    class Values(ca.Callback):
        """Level 0: the outputs; level 1: the nonzeros of their Jacobian; level 2: of its Jacobian."""

        def __init__(self, level):
            ca.Callback.__init__(self)
            self.level = level
            self.construct(f"collocation_model_d{level}", {})

        def get_n_in(self):
            return 1

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(ni * M, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense((no * M, M * no * ni, M * no * ni * ni)[self.level], 1)

        def eval(self, arg):
            X, U = split(arg[0])
            if self.level == 0:
                F, Y = _evaluate(model, X, U, ny)
                return [ca.DM(np.vstack([F, Y]).T.ravel())]
            if self.level == 1:
                return [ca.DM(complex_step_jacobian(model, X, U).transpose(0, 2, 1).ravel())]
            return [ca.DM(complex_step_hessian(model, X, U).transpose(0, 3, 2, 1).ravel())]  # CCS: (k, j, i, r)

        def has_jacobian(self):
            return self.level < 2

        def get_jacobian(self, name, inames, onames, opts):
            nxt = Values(self.level + 1)
            keep.append(nxt)
            z = ca.MX.sym("z", ni * M)
            o = ca.MX.sym("o", self.get_sparsity_out(0).size1())
            jac = ca.Function(name, [z, o], [ca.MX(S1 if self.level == 0 else S2, nxt(z))], inames, onames, opts)
            keep.append(jac)
            return jac

    f = Values(0)
    keep.append(f)
    return f


def mesh_error(model, t, X, U, F, n_y):
    """Relative mesh error per interval of a trapezoidal solution (module docstring): (N,)."""
    h = np.diff(t)
    xm = 0.5 * (X[:, :-1] + X[:, 1:]) + h / 8 * (F[:, :-1] - F[:, 1:])
    um = 0.5 * (U[:, :-1] + U[:, 1:])
    dxm = 0.5 * (F[:, :-1] + F[:, 1:])
    fm, _ = _evaluate(model, xm, um, n_y)
    scale = 1.0 + np.max(np.abs(X), axis=1)
    return np.max((2 * h / 3) * np.abs(dxm - fm) / scale[:, None], axis=0)


def _finite_or(a, n, fill):
    return np.full(n, fill) if a is None else np.asarray(a, dtype=float)


def _mesh(mesh):
    """(tau (N+1,), uniform): an int N is the uniform mesh; an array is a non-uniform one in [0, 1]."""
    if np.ndim(mesh) == 0:
        N = int(mesh)
        return np.linspace(0.0, 1.0, N + 1), True
    tau = np.asarray(mesh, dtype=float)
    if tau.ndim != 1 or tau.size < 3 or tau[0] != 0.0 or tau[-1] != 1.0 or np.any(np.diff(tau) <= 0):
        raise ValueError("a collocation mesh must be an increasing array from 0 to 1 with at least 2 intervals")
    return tau, False


def solve_once(prob: Problem, N, guess: dict, ipopt: dict | None = None) -> Solution:
    """Solve on a mesh (``N``: an int, the uniform mesh of N intervals, or the normalised nodes tau
    (N+1,) from 0 to 1) from ``guess`` {"t": (K,), "X": (n_x, K), "U": (n_u, K), "tf": float}
    (interpolated onto the mesh). Returns a :class:`Solution` whatever IPOPT's outcome."""
    import casadi as ca

    nx, nu, ny = prob.n_x, prob.n_u, prob.n_y
    tau, uniform = _mesh(N)
    N = tau.size - 1
    M = N + 1
    opti = ca.Opti()
    X = opti.variable(nx, M)
    U = opti.variable(nu, M)
    tf = opti.variable() if prob.tf is None else ca.DM(prob.tf)
    extra = {name: opti.variable() for name in prob.extra}
    prob.extra_vars = extra
    keep: list = []  # the callbacks must outlive the solve
    fun = _callback(prob.model, nx, nu, ny, M, keep)
    out = ca.reshape(fun(ca.reshape(ca.vertcat(X, U), (nx + nu) * M, 1)), nx + ny, M)
    F, Y = out[:nx, :], out[nx:, :]
    if uniform:
        h = tf / N
        opti.subject_to(X[:, 1:] - X[:, :-1] - h / 2 * (F[:, :-1] + F[:, 1:]) == 0)
    else:
        h = tf * ca.DM(np.diff(tau)).T   # (1, N)
        opti.subject_to(X[:, 1:] - X[:, :-1] - ca.repmat(h / 2, nx, 1) * (F[:, :-1] + F[:, 1:]) == 0)
    for lb, ub, V in ((prob.x_lb, prob.x_ub, X), (prob.u_lb, prob.u_ub, U)):
        n = V.shape[0]
        lb, ub = _finite_or(lb, n, -np.inf), _finite_or(ub, n, np.inf)
        for i in range(n):
            if np.isfinite(lb[i]) or np.isfinite(ub[i]):
                opti.subject_to(opti.bounded(lb[i], V[i, :], ub[i]))
    for fixed, V, col in ((prob.x0, X, 0), (prob.xf, X, M - 1), (prob.u0, U, 0), (prob.uf, U, M - 1)):
        if fixed is None:
            continue
        for i, v in enumerate(np.asarray(fixed, dtype=float)):
            if np.isfinite(v):
                opti.subject_to(V[i, col] == v)
    if prob.tf is None:
        opti.subject_to(opti.bounded(prob.tf_bounds[0], tf, prob.tf_bounds[1]))
    for expr, lb, ub in (prob.constraints(tf, X, U, F, Y) if prob.constraints else []):
        lb, ub = np.broadcast_to(lb, expr.shape), np.broadcast_to(ub, expr.shape)
        opti.subject_to(opti.bounded(ca.DM(lb), expr, ca.DM(ub)))
    opti.minimize(prob.objective(tf, X, U, F, Y, h))
    # warm start
    tg = float(guess["tf"]) if prob.tf is None else float(prob.tf)
    gt = np.asarray(guess["t"], dtype=float)
    gtau = gt / gt[-1]
    opti.set_initial(X, np.vstack([np.interp(tau, gtau, row) for row in np.atleast_2d(guess["X"])]))
    opti.set_initial(U, np.vstack([np.interp(tau, gtau, row) for row in np.atleast_2d(guess["U"])]))
    if prob.tf is None:
        opti.set_initial(tf, tg)
    for name, v in extra.items():
        opti.set_initial(v, float(prob.extra_guess.get(name, 0.0)))
    opts = {"hessian_approximation": "exact", "print_level": 0, "sb": "yes", "max_iter": 500,
            "tol": 1e-8, "acceptable_tol": 1e-6, "acceptable_iter": 10, "acceptable_constr_viol_tol": 1e-6}
    opts.update(ipopt or {})
    opti.solver("ipopt", {"print_time": False}, opts)
    try:
        sol = opti.solve()
        val = sol.value
        stats = sol.stats()
    except RuntimeError:
        val = opti.debug.value
        stats = opti.stats()
    Xv = np.asarray(val(X), dtype=float).reshape(nx, M)
    Uv = np.asarray(val(U), dtype=float).reshape(nu, M)
    tfv = float(val(tf)) if prob.tf is None else float(prob.tf)
    t = tau * tfv
    Fv, Yv = _evaluate(prob.model, Xv, Uv, ny)
    g = np.asarray(val(opti.g), dtype=float).ravel()
    lbg = np.asarray(val(opti.lbg), dtype=float).ravel()
    ubg = np.asarray(val(opti.ubg), dtype=float).ravel()
    viol = float(np.max(np.concatenate([[0.0], np.maximum(lbg - g, 0), np.maximum(g - ubg, 0)])))
    return Solution(t=t, X=Xv, U=Uv, F=Fv, Y=Yv, tf=tfv, objective=float(val(opti.f)),
                    status=str(stats.get("return_status", "unknown")), success=bool(stats.get("success", False)),
                    constraint_violation=viol, mesh_error=mesh_error(prob.model, t, Xv, Uv, Fv, ny),
                    iterations=int(stats.get("iter_count", -1)), extra={k: float(val(v)) for k, v in extra.items()},
                    tau=tau)


def refine_mesh(tau, errors, tol: float, max_split: int = 4):
    """The adaptive refinement of a mesh (tau (N+1,), errors (N,)): every interval whose error exceeds
    ``tol`` is split into m = ceil((eps / (tol / 2))^(1/3)) equal parts, 2 <= m <= max_split (the
    trapezoid's local error falls as h^3; the factor 2 is a margin). Returns the new tau."""
    tau = np.asarray(tau, dtype=float)
    errors = np.asarray(errors, dtype=float)
    out = [tau[:1]]
    for k in range(errors.size):
        e = errors[k]
        m = 1
        if not np.isfinite(e) or e > tol:
            m = max_split if not np.isfinite(e) else int(min(max_split, max(2, np.ceil((e / (0.5 * tol)) ** (1 / 3)))))
        out.append(np.linspace(tau[k], tau[k + 1], m + 1)[1:])
    return np.concatenate(out)


def solve(prob: Problem, N: int, guess: dict, tol: float = 1e-3, max_rounds: int = 1,
          ipopt: dict | None = None, refinement: str = "double", max_split: int = 4) -> Solution:
    """:func:`solve_once` on N intervals, then while the mesh error exceeds ``tol`` and rounds remain,
    again on a refined mesh warm-started from the previous solution: ``refinement`` "double" (2N
    uniform) or "adaptive" (:func:`refine_mesh`: only the intervals above tol are split; the objective
    then receives h as a (1, N) row). ``rounds`` lists (N, status, max error)."""
    if N < 2:
        raise ValueError(f"the collocation mesh needs at least 2 intervals, got {N}")
    if max_rounds < 1:
        raise ValueError(f"max_rounds must be >= 1, got {max_rounds}")
    if refinement not in ("double", "adaptive"):
        raise ValueError(f"mesh refinement '{refinement}' is not known; allowed: double, adaptive")
    rounds = []
    mesh = N
    for r in range(max_rounds):
        s = solve_once(prob, mesh, guess, ipopt)
        rounds.append((s.t.size - 1, s.status, s.max_mesh_error))
        if s.max_mesh_error <= tol or r == max_rounds - 1:
            break
        guess = {"t": s.t, "X": s.X, "U": s.U, "tf": s.tf}
        prob.extra_guess = dict(s.extra)
        mesh = 2 * (s.t.size - 1) if refinement == "double" else refine_mesh(s.tau, s.mesh_error, tol, max_split)
    s.rounds = rounds
    return s


def interval_integration_error(model, t, X, U, n_y: int, rtol: float = 1e-10, atol: float = 1e-12):
    """The state error at the end of every interval (n_x, N): X_{k+1} minus the model integrated over
    [t_k, t_{k+1}] from X_k with the collocation's control (linear between the nodes). All intervals
    integrated at once as one system in the normalised time s in [0, 1] (dx/ds = h_k f), by
    scipy.integrate.solve_ivp (DOP853, rtol/atol given): an independent check of the mesh, in the
    states' own units. NaN where the integration fails."""
    from scipy.integrate import solve_ivp

    t, X, U = (np.asarray(a, dtype=float) for a in (t, X, U))
    nx, N = X.shape[0], t.size - 1
    h = np.diff(t)
    U0, dU = U[:, :-1], np.diff(U, axis=1)

    def rhs(s, z):
        Z = z.reshape(nx, N)
        F, _ = _evaluate(model, Z, U0 + s * dU, n_y)
        return (F * h).ravel()

    sol = solve_ivp(rhs, (0.0, 1.0), X[:, :-1].ravel(), method="DOP853", rtol=rtol, atol=atol)
    if not sol.success:
        return np.full((nx, N), np.nan)
    return X[:, 1:] - sol.y[:, -1].reshape(nx, N)


def fine_grid(model, t, X, U, F, n_y: int, per_interval: int = 8):
    """States, controls and path outputs on ``per_interval`` points of every interval of the
    collocation's own interpolant (the trapezoid's quadratic state x_k + f_k s h + (f_{k+1} - f_k) s^2 h / 2,
    the linear control): dict t (K,), X (n_x, K), U (n_u, K), Y (n_y, K), the nodes included."""
    t, X, U, F = (np.asarray(a, dtype=float) for a in (t, X, U, F))
    h = np.diff(t)
    s = np.linspace(0.0, 1.0, per_interval + 1)[:-1]
    Ss, K = np.meshgrid(s, np.arange(h.size), indexing="xy")   # (N, m)
    Ss, K = Ss.ravel(), K.ravel()
    hk = h[K]
    Xf = X[:, K] + F[:, K] * Ss * hk + (F[:, K + 1] - F[:, K]) * Ss**2 * hk / 2
    Uf = U[:, K] + Ss * (U[:, K + 1] - U[:, K])
    tf = t[K] + Ss * hk
    Xf, Uf, tf = np.hstack([Xf, X[:, -1:]]), np.hstack([Uf, U[:, -1:]]), np.append(tf, t[-1])
    _, Yf = _evaluate(model, Xf, Uf, n_y)
    return {"t": tf, "X": Xf, "U": Uf, "Y": Yf}
