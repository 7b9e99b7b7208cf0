"""Continuation in airspeed: the one loop of every Vertigo equilibrium sweep.

The trimmed equilibrium (:func:`vtolstudy.vertigo.trim.sweep`), the wind-tunnel condition
(:func:`vtolstudy.vertigo.tunnel.tunnel_sweep`) and the batched equilibrium over parameter samples
(:func:`vtolstudy.vertigo.batch.sweep_batch`) all walk the speed grid upward with the same rule:

- the guess at a speed is the sample's last converged solution, linearly extrapolated from its
  last two converged ones (the last one alone after one, the hover guess before any);
- a point that fails is retried from the last converged solution, then from the hover guess;
  the retry's result replaces the first when it converged or has a smaller residual;
- a point that still fails is kept, flagged (``converged`` False, with its residual), and the
  continuation goes on from the last converged point.

The loop works on arrays: ``n`` independent samples (n = 1 for the scalar sweeps), each with a
guess vector of ``k`` numbers (the space the solver iterates in: 10 unknowns for the trim, 9 for
the tunnel, (T, alpha, delta_m) for the batch).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

#: solve(V, guess (k, m), idx) -> dict of arrays whose last axis is the m samples ``idx`` (None: all n):
#: "y" (k, m) the solution in the guess space, "residual" (m,), "converged" (m,) and any other
#: per-sample results (kept with the chosen attempt, or summed over attempts if named in ``summed``)
Solver = Callable[[float, np.ndarray, "np.ndarray | None"], dict]


def speed_continuation(V_grid, solve: Solver, hover_guess: Callable[[float], np.ndarray], n: int = 1,
                       summed: tuple[str, ...] = (), progress=None) -> list[dict]:
    """Continuation over ``V_grid`` (strictly increasing, m s-1) for ``n`` samples.

    ``hover_guess(V)`` returns the hover guess (k, n) at speed V. ``progress`` is an optional
    callable(i, n_V, result) for logging. Returns one result dict (arrays over the n samples, as
    returned by ``solve``) per speed, in grid order.
    """
    V_grid = np.asarray(V_grid, dtype=float)
    if np.any(np.diff(V_grid) <= 0):
        raise ValueError("the speed grid must be strictly increasing")
    last = None                                # the last two converged guesses of each sample (2, k, n)
    lastV = np.full((2, n), np.nan)
    out = []
    for i, V in enumerate(V_grid):
        hover = np.asarray(hover_guess(V), dtype=float)
        if last is None:
            last = np.full((2,) + hover.shape, np.nan)
        have2 = np.isfinite(lastV).all(axis=0)
        have1 = np.isfinite(lastV[1])
        with np.errstate(invalid="ignore", divide="ignore"):
            extrap = last[1] + (last[1] - last[0]) * (V - lastV[1]) / (lastV[1] - lastV[0])
        guess = np.where(have2, extrap, np.where(have1, last[1], hover))
        res = solve(V, guess, None)
        for retry in ("last", "hover"):
            bad = np.flatnonzero(~res["converged"] & (have1 if retry == "last" else True))
            if bad.size == 0:
                continue
            again = solve(V, (last[1] if retry == "last" else hover)[:, bad], bad)
            better = again["converged"] | (again["residual"] < res["residual"][bad])
            sel = bad[better]
            for key, val in res.items():
                if key in summed:
                    val[..., bad] += again[key]
                else:
                    val[..., sel] = again[key][..., better]
        ok = res["converged"]
        last[0] = np.where(ok, last[1], last[0])
        lastV[0] = np.where(ok, lastV[1], lastV[0])
        last[1] = np.where(ok, res["y"], last[1])
        lastV[1] = np.where(ok, V, lastV[1])
        out.append(res)
        if progress is not None:
            progress(i, V_grid.size, res)
    return out
