"""Accuracy of the pitch-pulse integration (the check that used to run 6,000 matrix exponentials in
every pipeline run lives here): the exact-solution stepping against closed forms and per-time expm,
and the solve_ivp response against expm(A_cl t) x0 at every output time."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from vtolstudy.ducted import pitch_pulse as d_pitch_pulse


def test_exact_trajectory_harmonic_oscillator_closed_form():
    w = 2.0                                      # x'' = -w^2 x: x = cos(w t), x' = -w sin(w t)
    M = np.array([[0.0, 1.0], [-w * w, 0.0]])
    t = np.round(np.arange(0.0, 30.0 + 0.01, 0.02), 12)
    X = d_pitch_pulse.exact_trajectory(M, np.array([1.0, 0.0]), t)
    assert X.shape == (t.size, 2)
    np.testing.assert_allclose(X[:, 0], np.cos(w * t), atol=1e-11)
    np.testing.assert_allclose(X[:, 1], -w * np.sin(w * t), atol=2e-11)


def test_exact_trajectory_non_uniform_grid_falls_back_to_one_expm_per_time():
    M = np.array([[-1.0, 0.0], [0.0, 0.5]])
    t = np.array([0.0, 0.1, 0.5, 2.0])
    X = d_pitch_pulse.exact_trajectory(M, np.array([1.0, 2.0]), t)
    np.testing.assert_allclose(X, np.column_stack([np.exp(-t), 2 * np.exp(0.5 * t)]), rtol=1e-14)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(1, 5))
def test_exact_trajectory_equals_expm_at_every_time(seed, n):
    rng = np.random.default_rng(seed)
    M = rng.standard_normal((n, n))
    M -= (np.max(np.linalg.eigvals(M).real) + 0.1) * np.eye(n)     # stable: no overflow
    x0 = rng.standard_normal(n)
    t = np.round(np.arange(0.0, 5.0 + 0.025, 0.05), 12)
    ref = np.array([expm(M * tk) @ x0 for tk in t])
    np.testing.assert_allclose(d_pitch_pulse.exact_trajectory(M, x0, t), ref,
                               atol=1e-11 * max(1.0, np.max(np.abs(ref))))


def _hover_like_model():
    """A 4-state [u, w, q, theta] model with an unstable open loop and a stabilising gain
    (hand-made numbers, not the paper's)."""
    A = np.array([[-0.1, 0.0, 0.0, -9.81],
                  [0.0, -0.5, 0.0, 0.0],
                  [0.3, 0.0, -0.4, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    B = np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 2.0], [0.0, 0.0]])
    K = np.array([[0.0, 1.0, 0.0, 0.0], [-0.5, 0.0, 3.0, 8.0]])
    return A, B, K, ["u", "w", "q", "theta"], ["T", "M"]


def test_solve_ivp_response_matches_expm_at_every_output_time():
    A, B, K, states, inputs = _hover_like_model()
    assert np.max(np.linalg.eigvals(A).real) > 0 and np.max(np.linalg.eigvals(A - B @ K).real) < 0
    ds = d_pitch_pulse.pitch_pulse_response(A, B, K, states, inputs, 2.0, 10.0, 0.05)
    t = ds["time"].values
    scale = np.array([1.0, 1.0, 180 / math.pi, 180 / math.pi])
    worst = 0.0
    for case, idx in (("free", [0, 1, 2, 3]), ("tethered", [2, 3])):
        Ar, Br, Kr = A[np.ix_(idx, idx)], B[idx, :], K[:, idx]
        x0 = np.zeros(len(idx))
        x0[-1] = math.radians(2.0)
        for loop, M in (("open", Ar), ("closed", Ar - Br @ Kr)):
            ref = np.array([expm(M * tk) @ x0 for tk in t])
            got = np.column_stack([ds[states[j]].sel(case=case, loop=loop).values / scale[j] for j in idx])
            # rtol 1e-9 per step; the error of an unstable open loop grows with the solution, so
            # the bound is relative to the trajectory's largest value (1000x the step tolerance)
            np.testing.assert_allclose(got, ref, rtol=0, atol=1e-6 * np.max(np.abs(ref)))
            worst = max(worst, float(np.max(np.abs(got - ref))))
    # the artifact's own check (exact stepping) sees the same error, to rounding
    assert ds.attrs["max_error_vs_expm"] == pytest.approx(worst, rel=1e-3, abs=1e-12)
