"""Frozen-point stability of the Vertigo gain schedule on the nonlinear model (paper 001, Fig. 29).

Between two design speeds the controller uses the interpolated gain K(V);
the plant at V is the nonlinear model linearised at its own equilibrium at
V (solved by continuation on the fine grid), not an interpolation of the
design points' matrices.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from vtolstudy.linear.schedule import GainSchedule, fine_grid, frozen_point_check
from .dynamics import DynamicParams, linearize, trim_state
from .trim import sweep


def nonlinear_frozen_check(p, coef, dyn: DynamicParams, schedule: GainSchedule, refine: int = 10,
                           tol: float = 1e-10) -> xr.Dataset:
    """Frozen-point closed loops A(V) - B(V) K_interp(V) on a grid ``refine`` times finer than the schedule's.

    Returns the dataset of :func:`vtolstudy.linear.schedule.frozen_point_check` plus
    ``fine_trim_converged`` over the fine grid (unconverged fine points are
    skipped and listed, never linearised).
    """
    Vf = fine_grid(schedule.grid, refine)
    pts = sweep(Vf, p, coef, tol)
    mats = {}
    for pt in pts:
        if pt.converged:
            T, a, dm = pt.z[0], pt.z[1], pt.z[8]
            x0, u0 = trim_state(pt.V, a, T, dm, p, dyn)
            mats[round(pt.V, 9)] = linearize(x0, u0, p, coef, dyn)
    n, m = len(schedule.state_names), len(schedule.input_names)

    def A_of(V):
        got = mats.get(round(float(V), 9))
        return got[0] if got is not None else np.full((n, n), np.nan)

    def B_of(V):
        got = mats.get(round(float(V), 9))
        return got[1] if got is not None else np.full((n, m), np.nan)

    ds = frozen_point_check(A_of, B_of, schedule, refine=refine)
    fd = f"{schedule.sweep}_fine"
    ds["fine_trim_converged"] = (fd, np.array([pt.converged for pt in pts]),
                                 {"units": "1", "long_name": "equilibrium at the fine point converged"})
    ds.attrs["fp_model"] = "nonlinear model linearised at its own equilibrium at every fine point"
    return ds
