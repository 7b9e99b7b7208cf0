"""Trapezoidal collocation (vtolstudy.linear.collocation) against closed-form optimal control."""
import numpy as np
import pytest

pytest.importorskip("casadi")
import casadi as ca  # noqa: E402

from vtolstudy.linear.collocation import Problem, complex_step_jacobian, mesh_error, solve  # noqa: E402


def double_integrator(X, U):
    """x1' = x2, x2' = u; no path output."""
    return np.vstack([X[1], U[0]]), np.zeros((0, X.shape[1]))


def _guess(tf=1.0):
    t = np.linspace(0, tf, 5)
    return {"t": t, "X": np.vstack([t / tf, np.zeros_like(t)]), "U": np.zeros((1, 5)), "tf": tf}


def test_minimum_energy_double_integrator():
    """(0, 0) -> (1, 0) in 1 s minimising the integral of u^2: u = 6 - 12 t, J = 12 (closed form)."""
    def objective(tf, X, U, F, Y, h):
        u2 = U[0, :] ** 2
        return h / 2 * ca.sum2(u2[:-1] + u2[1:])

    prob = Problem(model=double_integrator, n_x=2, n_u=1, n_y=0, objective=objective,
                   x0=np.array([0.0, 0.0]), xf=np.array([1.0, 0.0]), tf=1.0)
    s = solve(prob, 40, _guess())
    assert s.success, s.status
    assert s.constraint_violation < 1e-8
    # interior nodes; the end-node controls of the trapezoid are only first-order accurate (Betts sec. 4.6)
    np.testing.assert_allclose(s.U[0][1:-1], (6 - 12 * s.t)[1:-1], atol=2e-2)
    assert abs(s.U[0][0] - 6) < 0.3 and abs(s.U[0][-1] + 6) < 0.3
    # the cost converges to 12 at second order: the N = 40 error is a quarter of the N = 20 error
    s20 = solve(Problem(model=double_integrator, n_x=2, n_u=1, n_y=0, objective=objective,
                        x0=np.array([0.0, 0.0]), xf=np.array([1.0, 0.0]), tf=1.0), 20, _guess())
    assert abs(s.objective - 12.0) < 5e-3 * 12
    assert 3.0 < (s20.objective - 12.0) / (s.objective - 12.0) < 5.0
    # the state of the closed form x = 3 t^2 - 2 t^3 at the nodes
    np.testing.assert_allclose(s.X[0], 3 * s.t**2 - 2 * s.t**3, atol=1e-3)


def test_minimum_time_double_integrator():
    """(0, 0) -> (1, 0) with |u| <= 1 in minimum time: bang-bang, t_f = 2 s, switch at 1 s."""
    prob = Problem(model=double_integrator, n_x=2, n_u=1, n_y=0, objective=lambda tf, X, U, F, Y, h: tf,
                   x0=np.array([0.0, 0.0]), xf=np.array([1.0, 0.0]), u_lb=np.array([-1.0]), u_ub=np.array([1.0]),
                   tf_bounds=(0.1, 10.0))
    s = solve(prob, 40, _guess(3.0))
    assert s.success, s.status
    # the switch falls between nodes: t_f is exact only to a fraction of the interval h = t_f / N
    assert abs(s.tf - 2.0) <= (2.0 / 40) / 4
    early, late = s.t < 0.9, s.t > 1.1
    np.testing.assert_allclose(s.U[0][early], 1.0, atol=1e-3)
    np.testing.assert_allclose(s.U[0][late], -1.0, atol=1e-3)


def test_mesh_error_falls_with_the_mesh():
    """The per-interval error estimate falls about as h^3 (the trapezoid's local truncation order)."""
    def objective(tf, X, U, F, Y, h):
        u2 = U[0, :] ** 2
        return h / 2 * ca.sum2(u2[:-1] + u2[1:])

    errs = []
    for N in (10, 20, 40):
        prob = Problem(model=lambda X, U: (np.vstack([X[1], U[0] - np.sin(X[0])]), np.zeros((0, X.shape[1]))),
                       n_x=2, n_u=1, n_y=0, objective=objective, x0=np.array([0.0, 0.0]), xf=np.array([1.0, 0.0]), tf=1.0)
        errs.append(solve(prob, N, _guess()).max_mesh_error)
    assert errs[0] > errs[1] > errs[2] > 0
    assert 5 < errs[0] / errs[1] < 12 and 5 < errs[1] / errs[2] < 12


def test_mesh_error_zero_for_exact_interpolant():
    """A constant-velocity solution is exact for the trapezoid (linear state): zero estimate."""
    t = np.linspace(0, 1, 6)
    X = np.vstack([t, np.ones_like(t)])
    U = np.zeros((1, 6))
    F, _ = double_integrator(X, U)
    assert np.max(mesh_error(double_integrator, t, X, U, F, 0)) == pytest.approx(0.0, abs=1e-15)


def test_refinement_rounds_double_the_mesh():
    prob = Problem(model=lambda X, U: (np.vstack([X[1], U[0] - np.sin(X[0])]), np.zeros((0, X.shape[1]))),
                   n_x=2, n_u=1, n_y=0, objective=lambda tf, X, U, F, Y, h: h * ca.sumsqr(U),
                   x0=np.array([0.0, 0.0]), xf=np.array([1.0, 0.0]), tf=1.0)
    s = solve(prob, 4, _guess(), tol=1e-5, max_rounds=3)
    assert [r[0] for r in s.rounds] == [4, 8, 16][:len(s.rounds)]
    assert len(s.rounds) == 3 or s.max_mesh_error <= 1e-5


def test_complex_step_jacobian_matches_hand_derivative():
    X = np.array([[0.3, -1.0], [2.0, 0.5]])
    U = np.array([[0.7, -0.2]])
    J = complex_step_jacobian(lambda X, U: (np.vstack([X[1] * X[0], np.sin(U[0])]), (X[0] ** 2)[None]), X, U)
    assert J.shape == (2, 3, 3)
    np.testing.assert_allclose(J[0], [[2.0, 0.3, 0], [0, 0, np.cos(0.7)], [0.6, 0, 0]], atol=1e-14)


def test_too_small_mesh_is_refused():
    prob = Problem(model=double_integrator, n_x=2, n_u=1, n_y=0, objective=lambda *a: a[0], tf=1.0)
    with pytest.raises(ValueError, match="at least 2 intervals"):
        solve(prob, 1, _guess())


def test_complex_step_hessian_matches_hand_derivative():
    from vtolstudy.linear.collocation import complex_step_hessian
    X = np.array([[0.3, -1.0], [2.0, 0.5]])
    U = np.array([[0.7, -0.2]])
    H = complex_step_hessian(lambda X, U: (np.vstack([X[1] * X[0], np.sin(U[0])]), (X[0] ** 2 * U[0])[None]), X, U)
    assert H.shape == (2, 3, 3, 3)
    np.testing.assert_allclose(H[0, 0], [[0, 1, 0], [1, 0, 0], [0, 0, 0]], atol=1e-7)
    np.testing.assert_allclose(H[0, 1], [[0, 0, 0], [0, 0, 0], [0, 0, -np.sin(0.7)]], atol=1e-7)
    np.testing.assert_allclose(H[1, 2], [[2 * -0.2, 0, 2 * -1.0], [0, 0, 0], [2 * -1.0, 0, 0]], atol=1e-7)


def test_exact_hessian_converges_fast_on_a_nonlinear_problem():
    """The pendulum-like problem converges in few IPOPT iterations with the supplied second
    derivatives, to the same cost as with IPOPT's L-BFGS approximation."""
    def objective(tf, X, U, F, Y, h):
        u2 = U[0, :] ** 2 + Y[0, :] ** 2
        return h / 2 * ca.sum2(u2[:-1] + u2[1:])

    def prob():
        return Problem(model=lambda X, U: (np.vstack([X[1], U[0] - np.sin(X[0])]), np.cos(X[0])[None] * U[0]),
                       n_x=2, n_u=1, n_y=1, objective=objective, x0=np.array([0.0, 0.0]), xf=np.array([2.0, 0.0]),
                       tf=2.0)
    exact = solve(prob(), 20, _guess(2.0))
    lbfgs = solve(prob(), 20, _guess(2.0), ipopt={"hessian_approximation": "limited-memory"})
    assert exact.success and lbfgs.success
    assert exact.objective == pytest.approx(lbfgs.objective, rel=1e-6)
    assert exact.iterations < 30


def _pendulum_problem():
    """A nonlinear (pendulum) transfer 0 -> 1 rad in 1 s at minimum control energy."""
    def objective(tf, X, U, F, Y, h):   # h a scalar (uniform mesh) or the (1, N) row (non-uniform)
        u2 = U[0, :] ** 2
        return ca.sum2(h / 2 * (u2[:-1] + u2[1:]))

    return Problem(model=lambda X, U: (np.vstack([X[1], U[0] - 4.0 * np.sin(X[0])]), np.cos(X[0])[None]),
                   n_x=2, n_u=1, n_y=1, objective=objective, x0=np.array([0.0, 0.0]), xf=np.array([1.0, 0.0]), tf=1.0)


def test_adaptive_refinement_meets_the_tolerance_the_coarse_mesh_misses():
    """Issue 29: the coarse mesh's error exceeds the tolerance; the adaptive refinement (splitting only
    the intervals above it, warm-started) ends with every interval within it, on a non-uniform mesh
    with fewer intervals than uniform doubling to the same error would need."""
    tol = 2e-4
    coarse = solve(_pendulum_problem(), 4, _guess(), tol=tol, max_rounds=1)
    assert coarse.success and coarse.max_mesh_error > tol
    fine = solve(_pendulum_problem(), 4, _guess(), tol=tol, max_rounds=6, refinement="adaptive")
    assert fine.success, fine.status
    assert fine.max_mesh_error <= tol
    assert len(fine.rounds) > 1 and fine.rounds[0][2] > tol and fine.rounds[-1][2] <= tol
    assert [r[0] for r in fine.rounds] == sorted(r[0] for r in fine.rounds)
    # the refined mesh is a true mesh (increasing from 0 to 1) and the solution meets its defects there
    assert fine.tau[0] == 0 and fine.tau[-1] == 1 and np.all(np.diff(fine.tau) > 0)
    assert fine.constraint_violation < 1e-7
    # the refined solution is more accurate: its per-interval integration error is smaller
    from vtolstudy.linear.collocation import interval_integration_error
    e_c = np.abs(interval_integration_error(_pendulum_problem().model, coarse.t, coarse.X, coarse.U, 1)).max()
    e_f = np.abs(interval_integration_error(_pendulum_problem().model, fine.t, fine.X, fine.U, 1)).max()
    assert e_f < e_c / 5


def test_refine_mesh_splits_only_the_intervals_above_the_tolerance():
    from vtolstudy.linear.collocation import refine_mesh
    tau = np.linspace(0, 1, 5)
    new = refine_mesh(tau, np.array([1e-5, 5e-3, 1e-4, 1.0]), 1e-3)
    # interval 1: (5e-3 / 5e-4)^(1/3) = 2.15 -> 3 parts; interval 3: capped at 4 parts; others kept
    np.testing.assert_allclose(new, [0, 0.25, 0.25 + 0.25 / 3, 0.25 + 0.5 / 3, 0.5, 0.75, 0.8125, 0.875, 0.9375, 1.0])


def test_integration_error_and_fine_grid_of_an_exact_solution():
    """x = t^2/2 with u = 1 is exact for the trapezoid's quadratic interpolant: the interval integration
    error vanishes and the fine grid follows t^2/2 between the nodes."""
    from vtolstudy.linear.collocation import fine_grid, interval_integration_error
    t = np.linspace(0, 2, 5)
    X = np.vstack([t**2 / 2, t])
    U = np.ones((1, 5))
    F, Y = double_integrator(X, U)
    assert np.max(np.abs(interval_integration_error(double_integrator, t, X, U, 0))) < 1e-10
    fg = fine_grid(double_integrator, t, X, U, F, 0, per_interval=4)
    assert fg["t"].size == 4 * 4 + 1
    np.testing.assert_allclose(fg["X"][0], fg["t"] ** 2 / 2, atol=1e-14)
    # a wrong node state shows up in the error of the interval that ends there
    X2 = X.copy()
    X2[0, 2] += 0.01
    e = interval_integration_error(double_integrator, t, X2, U, 0)
    assert abs(e[0, 1] - 0.01) < 1e-9 and abs(e[0, 0]) < 1e-10
