"""Batched eigen-analysis and LQR over many linear systems at once (no python-control).

Arrays: A (N, n, n), B (N, n, m); Q (n, n), R (m, m) shared. The continuous algebraic
Riccati equation is solved for every system by the Hamiltonian eigenvector method
(MacFarlane; Laub's Schur form is what python-control uses per system): the stable
invariant subspace [X1; X2] of H = [[A, -B R^-1 B^T], [-Q, -A^T]] gives P = X2 X1^-1,
K = R^-1 B^T P, u = -K x. One numpy call factorises all N Hamiltonians. A system whose
Hamiltonian has an eigenvalue on the imaginary axis (|Re| <= imag_tol * scale) or a
singular X1 is flagged (ok = False) and gets NaN gains and poles.
"""
from __future__ import annotations

import numpy as np


def sorted_eigvals(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of A (N, n, n), each row sorted by real part then imaginary part (N, n) complex."""
    lam = np.linalg.eigvals(A)
    order = np.lexsort((lam.imag, lam.real), axis=-1)
    return np.take_along_axis(lam, order, axis=-1)


def lqr_batch(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, imag_tol: float = 1e-9):
    """LQR gains and closed-loop poles of N systems.

    Returns (K (N, m, n), P (N, n, n), cl_eigs (N, n) complex sorted, ok (N,) bool).
    Systems with non-finite A or B are not solved (ok False, NaN outputs).
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    N, n, _ = A.shape
    m = B.shape[2]
    K = np.full((N, m, n), np.nan)
    P = np.full((N, n, n), np.nan)
    cl = np.full((N, n), np.nan + 1j * np.nan)
    ok = np.all(np.isfinite(A), axis=(1, 2)) & np.all(np.isfinite(B), axis=(1, 2))
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return K, P, cl, ok
    Aa, Ba = A[idx], B[idx]
    Rinv = np.linalg.inv(R)
    G = Ba @ Rinv @ Ba.transpose(0, 2, 1)
    H = np.block([[Aa, -G], [np.broadcast_to(-Q, Aa.shape), -Aa.transpose(0, 2, 1)]])
    w, V = np.linalg.eig(H)
    order = np.argsort(w.real, axis=-1)
    w = np.take_along_axis(w, order, axis=-1)
    V = np.take_along_axis(V, order[:, None, :], axis=-1)
    scale = np.maximum(np.abs(w).max(axis=-1), 1.0)
    good = (w[:, n - 1].real < -imag_tol * scale) & (w[:, n].real > imag_tol * scale)
    X1, X2 = V[:, :n, :n], V[:, n:, :n]
    with np.errstate(all="ignore"):
        cond = np.linalg.cond(X1)
        good &= np.isfinite(cond) & (cond < 1e12)
        X1g = np.where(good[:, None, None], X1, np.eye(n))
        Pa = np.real(np.linalg.solve(X1g.transpose(0, 2, 1), X2.transpose(0, 2, 1)).transpose(0, 2, 1))
    Pa = 0.5 * (Pa + Pa.transpose(0, 2, 1))
    Ka = Rinv @ Ba.transpose(0, 2, 1) @ Pa
    cla = sorted_eigvals(Aa - Ba @ Ka)
    good &= np.all(np.isfinite(cla), axis=-1)
    sel = idx[good]
    K[sel], P[sel], cl[sel] = Ka[good], Pa[good], cla[good]
    ok[idx[~good]] = False
    return K, P, cl, ok
