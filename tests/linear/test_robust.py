"""Margins and parametric robustness (vtolstudy.linear.robust) against closed forms and python-control."""
import numpy as np
import pytest

pytest.importorskip("slycot")
from scipy.optimize import brentq  # noqa: E402

from vtolstudy.linear.robust import (destabilising_search, disk_margin_mimo, lft, loop_margins,  # noqa: E402
                                     mu_upper_bound, stability_fraction)

# textbook loop L(s) = 1 / (s (s + 1) (s + 2)) as u = -K x on the companion form of s^3 + 3 s^2 + 2 s
A3 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]])
B3 = np.array([[0.0], [0.0], [1.0]])
K3 = np.array([[1.0, 0.0, 0.0]])
OMEGA = np.logspace(-3, 3, 801)


def L3(w):
    s = 1j * w
    return 1.0 / (s * (s + 1) * (s + 2))


def test_textbook_gain_and_phase_margin():
    """GM = 6 at w = sqrt(2) (phase -180 deg: w^2 = 2, |L| = 1/6); PM from |L(jw_c)| = 1 solved here."""
    m = loop_margins(A3, B3, K3, OMEGA)
    assert m["gm_up"][0] == pytest.approx(6.0, rel=1e-6)
    assert m["gm_down"][0] == 0.0
    wc = brentq(lambda w: abs(L3(w)) - 1.0, 0.1, 2.0)
    pm = 180.0 + np.degrees(np.angle(L3(wc)))
    assert m["pm"][0] == pytest.approx(pm, abs=1e-4)
    assert m["wc"][0] == pytest.approx(wc, rel=1e-5)
    assert m["cl_stable"]


def test_disk_margin_equals_the_balanced_sensitivity_peak():
    """Balanced disk margin alpha = 1 / max_w |S - 1/2| (S = 1/(1 + L)), by hand on the grid."""
    S = 1.0 / (1.0 + L3(OMEGA))
    alpha = 1.0 / np.max(np.abs(S - 0.5))
    m = loop_margins(A3, B3, K3, OMEGA)
    assert m["disk"][0] == pytest.approx(alpha, rel=1e-6)
    # the disk-based gain margin of a balanced disk: (1 + alpha/2) / (1 - alpha/2)
    assert m["disk_gm"][0] == pytest.approx((1 + alpha / 2) / (1 - alpha / 2), rel=1e-6)
    # one loop: the multi-loop margin (slycot mu) equals the SISO one
    assert disk_margin_mimo(A3, B3, K3, OMEGA) == pytest.approx(alpha, rel=1e-3)


def test_lqr_loops_have_the_guaranteed_margins():
    """An LQR loop with diagonal R: gain margin (1/2, inf), phase margin >= 60 deg in every input."""
    import control as ct
    rng = np.random.default_rng(3)
    A = rng.normal(size=(4, 4))
    B = rng.normal(size=(4, 2))
    K, _, _ = ct.lqr(A, B, np.eye(4), np.diag([1.0, 3.0]))
    m = loop_margins(A, B, K, OMEGA)
    assert np.all(m["gm_up"] == np.inf)
    assert np.all(m["gm_down"] <= 0.5 + 1e-6)
    assert np.all(m["pm"] >= 60.0 - 1e-6)


def test_stability_fraction_counts_by_hand():
    A = np.array([np.diag([-1.0, -2.0]), np.diag([1.0, -2.0]), np.full((2, 2), np.nan)])
    B = np.zeros((3, 2, 1))
    frac, n_st, n = stability_fraction(A, B, np.zeros((1, 2)))
    assert (frac, n_st, n) == (0.5, 1, 2)


def test_lft_factors_reconstruct():
    E = [np.outer([1.0, 2.0], [0.5, -1.0]), np.diag([1.0, 3.0]), np.zeros((2, 2))]
    L, R, owner = lft(E)
    assert list(owner) == [0, 1, 1]
    for i, e in enumerate(E):
        np.testing.assert_allclose(L[:, owner == i] @ R[owner == i], e, atol=1e-12)


def test_parametric_margin_bounds_meet_on_a_hand_case():
    """A0 = diag(-1, -2), E1 = e1 e1^T, E2 = 0.5 e2 e2^T: the first eigenvalue reaches 0 at delta_1 = 1,
    the second needs delta_2 = 4, so k_m = 1; search (upper bound on k_m) and mu bound (lower) agree."""
    A0 = np.diag([-1.0, -2.0])
    E = np.array([np.diag([1.0, 0.0]), np.diag([0.0, 0.5])])
    t, d = destabilising_search(A0, E)
    assert t == pytest.approx(1.0, rel=1e-6)
    assert abs(d[0]) == pytest.approx(1.0, rel=1e-6)
    L, R, _ = lft(E)
    mu, w = mu_upper_bound(A0, L, R, np.concatenate([[0.0], np.logspace(-2, 2, 200)]))
    assert mu == pytest.approx(1.0, rel=1e-3)
    assert 1.0 / mu <= t * (1 + 1e-3)


def test_search_never_beats_the_mu_bound():
    """On random stable loops the destabilising perturbation found is never smaller than 1/mu_ub."""
    rng = np.random.default_rng(7)
    for _ in range(3):
        A0 = rng.normal(size=(4, 4)) - 4 * np.eye(4)
        if np.max(np.linalg.eigvals(A0).real) >= 0:
            continue
        E = np.array([np.outer(rng.normal(size=4), rng.normal(size=4)) for _ in range(3)])  # rank one each
        t, _ = destabilising_search(A0, E, n_random=20, seed=1)
        L, R, _ = lft(E)
        mu, _ = mu_upper_bound(A0, L, R, np.concatenate([[0.0], np.logspace(-2, 2, 60)]))
        assert 1.0 / mu <= t * (1 + 1e-6)


def _window_system():
    """A 2x2 closed loop A0 + t E with trace -2 and det(t) = 1 - s t (2c - t): unstable only for t in a
    window of width ~0.15 around c = 3.288, between the search's scan points 2.98 and 3.63."""
    c = 3.288
    s = 1.0005 / (c * c)
    A0 = np.array([[-1.0, 0.0], [2 * c * s, -1.0]])
    E = np.array([[[0.0, 1.0], [-s, 0.0]]])
    return A0, E, s


def test_a_crossing_between_scan_points_is_found():
    """Issue 29: the instability window (3.21, 3.36) lies between two scan points, both stable; the
    search finds its start (the old search, testing only the sign at the scan points, missed it)."""
    from vtolstudy.linear.robust import first_crossing
    A0, E, s = _window_system()
    lo = 3.288 - np.sqrt(3.288**2 - 1 / s)
    scan = np.geomspace(1e-3, 100.0, 60)
    g = [np.max(np.linalg.eigvals(A0 + t * E[0]).real) for t in scan]
    assert max(g) < 0   # no scan point is unstable: a sign test alone sees nothing
    t, d = destabilising_search(A0, E, n_random=0)
    assert t == pytest.approx(lo, rel=1e-6) and d is not None
    assert np.max(np.linalg.eigvals(A0 + np.tensordot(d, E, 1)).real) >= -1e-9
    assert first_crossing(A0, E, np.array([1.0]), scan) == pytest.approx(lo, rel=1e-6)


def test_a_destabilising_point_outside_the_physical_box_is_not_a_margin():
    """One parameter destabilising at delta = 2; physical delta in [-1, 1.5]: none inside the box
    (inf), while the whole LFT gives 2."""
    A0 = -np.eye(2)
    E = np.array([np.diag([0.5, 0.0])])
    t_all, _ = destabilising_search(A0, E, n_random=3)
    t_phys, d_phys = destabilising_search(A0, E, n_random=3, bounds=[[-1.0, 1.5]])
    assert t_all == pytest.approx(2.0, rel=1e-8)
    assert t_phys == np.inf and d_phys is None
    t_wide, _ = destabilising_search(A0, E, n_random=3, bounds=[[-1.0, 2.5]])
    assert t_wide == pytest.approx(2.0, rel=1e-8)


def test_mu_grid_refined_around_its_peak():
    """A lightly damped mode: the coarse grid misses the resonance peak of mu; the refined grid finds a
    higher value close to the analytic peak, and the bound never falls by refining."""
    from vtolstudy.linear.robust import mu_upper_bound, mu_upper_bound_refined
    wn, z = 2.0, 0.01
    A0 = np.array([[0.0, 1.0], [-wn**2, -2 * z * wn]])
    L = np.array([[0.0, 0.0], [1.0, 1.0]])
    R = np.array([[1.0, 0.0], [0.0, 1.0]])
    coarse = np.logspace(-2, 2, 9)
    mu_c, _ = mu_upper_bound(A0, L, R, coarse)
    mu_r, w_r, grid, vals = mu_upper_bound_refined(A0, L, R, coarse, rounds=4)
    assert mu_r >= mu_c and mu_r > 3 * mu_c
    assert abs(w_r - wn) < 0.1 and grid.size > coarse.size
