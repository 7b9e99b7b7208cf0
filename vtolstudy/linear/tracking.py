"""Mode tracking: eigenvalues of consecutive sweep points matched as continuous branches.

See the module docstring of vtolstudy.linear.modes ("Mode tracking").
"""
from __future__ import annotations


import numpy as np


def _canonical_order(eigs: np.ndarray) -> np.ndarray:
    """Ascending |lambda|, then real part, then positive imaginary part first."""
    return np.lexsort((-eigs.imag, eigs.real, np.abs(eigs)))


def _conjugate_partner(vals: np.ndarray, i: int) -> int:
    """Index of the conjugate of vals[i] among the others (-1 if vals[i] is real/NaN)."""
    lam = vals[i]
    if not np.isfinite(lam) or lam.imag == 0.0:
        return -1
    d = np.abs(vals - np.conj(lam))
    d[i] = np.inf
    j = int(np.argmin(d))
    tol = 1e-8 * max(1.0, abs(lam))
    return j if d[j] <= tol else -1


def conjugate_partners(vals: np.ndarray) -> np.ndarray:
    """For a 1-D array of eigenvalues, the index of each one's conjugate (-1 for real)."""
    return np.array([_conjugate_partner(vals, i) for i in range(vals.size)], dtype=int)


def track_branches(eigs: np.ndarray, positions: np.ndarray | None = None) -> np.ndarray:
    """Permutations that arrange the eigenvalues of each point as continuous branches.

    Parameters
    ----------
    eigs : (N, n) complex, eigenvalues of each of N sweep points in any order;
        a row that is all NaN is a skipped point (tracking bridges over it).
    positions : (N,) sweep coordinate used to scale the linear prediction
        (default 0..N-1).

    Returns
    -------
    order : (N, n) int, so that ``eigs[k, order[k]]`` is branch-ordered.  Rows of
        skipped points are the identity.
    """
    from scipy.optimize import linear_sum_assignment   # here: importers of modes skip scipy.optimize

    eigs = np.asarray(eigs, dtype=complex)
    N, n = eigs.shape
    s = np.arange(N, dtype=float) if positions is None else np.asarray(positions, dtype=float)
    order = np.tile(np.arange(n), (N, 1))
    history: list[tuple[float, np.ndarray]] = []   # (position, branch values) of valid points
    for k in range(N):
        row = eigs[k]
        if not np.all(np.isfinite(row)):
            continue
        if not history:
            order[k] = _canonical_order(row)
        else:
            s1, v1 = history[-1]
            pred = v1
            if len(history) >= 2:
                s2, v2 = history[-2]
                step = (s[k] - s1) / (s1 - s2) if s1 != s2 else 1.0
                if np.isfinite(step):
                    pred = v1 + (v1 - v2) * step
            cost = np.abs(pred[:, None] - row[None, :])
            _, cols = linear_sum_assignment(cost)
            cols = _keep_pairs(cols, row, v1)
            order[k] = cols
        history.append((s[k], row[order[k]]))
    return order


def _keep_pairs(cols: np.ndarray, row: np.ndarray, prev: np.ndarray) -> np.ndarray:
    """Make branches that were a conjugate pair at the previous point hold a
    conjugate pair again whenever the first of them is still complex."""
    cols = cols.copy()
    prev_partner = conjugate_partners(prev)
    for i in range(prev.size):
        j = prev_partner[i]
        if j < 0 or prev[i].imag <= 0:
            continue
        vals = row[cols]
        m = _conjugate_partner(vals, i)
        if m >= 0 and m != j:
            cols[j], cols[m] = cols[m], cols[j]
    return cols


