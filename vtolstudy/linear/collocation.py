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
is reused as it is, never rewritten symbolically. IPOPT then runs with a limited-memory
(L-BFGS) Hessian, since the callback gives no second derivatives. Objective and constraints are
CasADi expressions of (t_f, X, U, F, Y) built by the caller's functions.

Mesh error (Betts sec. 4.7.1): the trapezoidal state interpolant is the quadratic with slopes f_k,
f_{k+1} at the ends; its defect against the dynamics vanishes at the nodes, and the interval's error
is estimated by Simpson's rule on the defect at the midpoint,
eps_k = (2 h / 3) max_i |xdot_i(t_mid) - f_i(x(t_mid), u(t_mid))| / (1 + max_k |x_i|) (relative).
:func:`solve` refines the mesh (doubling N, warm-started by interpolation) until max eps_k <= tol
or ``max_rounds`` is reached; every round's status is returned.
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

    @property
    def max_mesh_error(self) -> float:
        return float(np.max(self.mesh_error)) if self.mesh_error.size else 0.0


def complex_step_jacobian(model, X, U, h=1e-30):
    """Per-node Jacobian of [F; Y] with respect to [x; u]: (M, n_x + n_y, n_x + n_u), complex steps."""
    X = np.asarray(X, dtype=float)
    U = np.asarray(U, dtype=float)
    nx, nu = X.shape[0], U.shape[0]
    cols = []
    for j in range(nx + nu):
        Xc, Uc = X.astype(complex), U.astype(complex)
        if j < nx:
            Xc[j] += 1j * h
        else:
            Uc[j - nx] += 1j * h
        F, Y = model(Xc, Uc)
        cols.append(np.imag(np.vstack([np.atleast_2d(F), np.atleast_2d(Y).reshape(-1, X.shape[1])])) / h)
    return np.stack(cols, axis=-1).transpose(1, 0, 2)  # (M, n_out, n_in)


def _evaluate(model, X, U, n_y):
    F, Y = model(np.asarray(X, dtype=float), np.asarray(U, dtype=float))
    F = np.real(np.asarray(F, dtype=float))
    Y = np.real(np.asarray(Y, dtype=float)).reshape(n_y, X.shape[1])
    return F, Y


def _callback(model, nx, nu, ny, M):
    """A casadi Function z (node-major [x_0; u_0; x_1; ...]) -> [f_0; y_0; f_1; ...] with a
    block-diagonal complex-step Jacobian."""
    import casadi as ca

    ni, no = nx + nu, nx + ny
    rows = (np.arange(M)[:, None, None] * no + np.arange(no)[None, :, None]) * np.ones((1, 1, ni), int)
    cols = (np.arange(M)[:, None, None] * ni + np.arange(ni)[None, None, :]) * np.ones((1, no, 1), int)
    sp = ca.Sparsity.triplet(no * M, ni * M, rows.ravel().tolist(), cols.ravel().tolist())
    # CCS order of the block-diagonal pattern: column (node k, input i), rows of node k ascending
    def split(z):
        Z = np.asarray(z, dtype=float).reshape(M, ni).T
        return Z[:nx], Z[nx:]

    class Jac(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct("collocation_model_jac", {})

        def get_n_in(self):
            return 2

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(ni * M, 1) if i == 0 else ca.Sparsity.dense(no * M, 1)

        def get_sparsity_out(self, i):
            return sp

        def eval(self, arg):
            X, U = split(arg[0])
            J = complex_step_jacobian(model, X, U)  # (M, no, ni)
            return [ca.DM(sp, J.transpose(0, 2, 1).ravel())]

    class Fun(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self._jacs = []  # CasADi may ask more than once; every one it got must stay alive
            self.construct("collocation_model", {})

        def get_n_in(self):
            return 1

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(ni * M, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(no * M, 1)

        def eval(self, arg):
            X, U = split(arg[0])
            F, Y = _evaluate(model, X, U, ny)
            return [ca.DM(np.vstack([F, Y]).T.ravel())]

        def has_jacobian(self):
            return True

        def get_jacobian(self, name, inames, onames, opts):
            self._jacs.append(Jac())
            return self._jacs[-1]

    return Fun()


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


def solve_once(prob: Problem, N: int, guess: dict, ipopt: dict | None = None) -> Solution:
    """Solve on a uniform mesh of N intervals from ``guess`` {"t": (K,), "X": (n_x, K), "U": (n_u, K),
    "tf": float} (interpolated onto the mesh). Returns a :class:`Solution` whatever IPOPT's outcome."""
    import casadi as ca

    nx, nu, ny = prob.n_x, prob.n_u, prob.n_y
    M = N + 1
    opti = ca.Opti()
    X = opti.variable(nx, M)
    U = opti.variable(nu, M)
    tf = opti.variable() if prob.tf is None else ca.DM(prob.tf)
    extra = {name: opti.variable() for name in prob.extra}
    prob.extra_vars = extra
    fun = _callback(prob.model, nx, nu, ny, M)
    out = ca.reshape(fun(ca.reshape(ca.vertcat(X, U), (nx + nu) * M, 1)), nx + ny, M)
    F, Y = out[:nx, :], out[nx:, :]
    h = tf / N
    opti.subject_to(X[:, 1:] - X[:, :-1] - h / 2 * (F[:, :-1] + F[:, 1:]) == 0)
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
    tau = np.linspace(0.0, 1.0, M)
    gt = np.asarray(guess["t"], dtype=float)
    gtau = gt / gt[-1]
    opti.set_initial(X, np.vstack([np.interp(tau, gtau, row) for row in np.atleast_2d(guess["X"])]))
    opti.set_initial(U, np.vstack([np.interp(tau, gtau, row) for row in np.atleast_2d(guess["U"])]))
    if prob.tf is None:
        opti.set_initial(tf, tg)
    for name, v in extra.items():
        opti.set_initial(v, float(prob.extra_guess.get(name, 0.0)))
    opts = {"hessian_approximation": "limited-memory", "print_level": 0, "sb": "yes", "max_iter": 500,
            "tol": 1e-8, "acceptable_tol": 1e-6}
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
                    iterations=int(stats.get("iter_count", -1)), extra={k: float(val(v)) for k, v in extra.items()})


def solve(prob: Problem, N: int, guess: dict, tol: float = 1e-3, max_rounds: int = 1,
          ipopt: dict | None = None) -> Solution:
    """:func:`solve_once` on N intervals, then while the mesh error exceeds ``tol`` and rounds remain,
    again on 2N warm-started from the previous solution. ``rounds`` lists (N, status, max error)."""
    if N < 2:
        raise ValueError(f"the collocation mesh needs at least 2 intervals, got {N}")
    if max_rounds < 1:
        raise ValueError(f"max_rounds must be >= 1, got {max_rounds}")
    rounds = []
    for r in range(max_rounds):
        s = solve_once(prob, N, guess, ipopt)
        rounds.append((N, s.status, s.max_mesh_error))
        if s.max_mesh_error <= tol or r == max_rounds - 1:
            break
        guess = {"t": s.t, "X": s.X, "U": s.U, "tf": s.tf}
        prob.extra_guess = dict(s.extra)
        N *= 2
    s.rounds = rounds
    return s
