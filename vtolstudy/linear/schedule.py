"""Gain scheduling over a sweep and frozen-point stability checks of the scheduled loop.

Conventions as in vtolstudy.linear.lqr: ``u = -K x``, ``K`` (n_input, n_state).
"""
from __future__ import annotations

import bisect
import json
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import xarray as xr

from vtolstudy.linear import modes as _modes
from vtolstudy.linear.modes import is_stable


def _interp(grid: np.ndarray, Y: np.ndarray, V):
    """Piecewise-linear interpolation of Y (N, ...) over a strictly increasing grid
    (N,), clamped to the end values outside; V scalar or 1-D."""
    if isinstance(V, (float, int, np.floating, np.integer)):
        return _interp_scalar(grid, Y, float(V))
    V = np.asarray(V, dtype=float)
    scalar = V.ndim == 0
    Vv = np.atleast_1d(V)
    if not np.all(np.isfinite(Vv)):
        raise ValueError("the scheduling variable must be finite")
    if grid.size == 1:
        out = np.repeat(Y[:1], Vv.size, axis=0)
    else:
        c = np.clip(Vv, grid[0], grid[-1])
        i = np.clip(np.searchsorted(grid, c, side="right") - 1, 0, grid.size - 2)
        t = (c - grid[i]) / (grid[i + 1] - grid[i])
        t = t.reshape((-1,) + (1,) * (Y.ndim - 1))
        out = (1.0 - t) * Y[i] + t * Y[i + 1]
        exact = c == grid[i]
        out[exact] = Y[i[exact]]
        last = c == grid[-1]
        out[last] = Y[-1]
    return out[0] if scalar else out


def _locate(glist: list, v: float):
    """(i, t) of float v on the increasing grid ``glist`` (a list of floats) as :func:`_interp`
    computes them: t None where v is (clamped to) a grid point i, else the weight of point i + 1."""
    if v != v or v in (float("inf"), float("-inf")):
        raise ValueError("the scheduling variable must be finite")
    n = len(glist)
    if n == 1:
        return 0, None
    c = min(max(v, glist[0]), glist[-1])
    i = min(max(bisect.bisect_right(glist, c) - 1, 0), n - 2)
    if c == glist[i]:
        return i, None
    if c == glist[-1]:
        return n - 1, None
    return i, (c - glist[i]) / (glist[i + 1] - glist[i])


def _at(Y: np.ndarray, loc):
    """Y interpolated at the location ``loc`` of :func:`_locate` (the formula of :func:`_interp`)."""
    i, t = loc
    return Y[i].copy() if t is None else (1.0 - t) * Y[i] + t * Y[i + 1]


def _interp_scalar(grid: np.ndarray, Y: np.ndarray, v: float):
    """:func:`_interp` at one float v: the same formulas (the same numbers), without the array
    set-up that dominates a call from the simulation's right-hand side."""
    return _at(Y, _locate(grid.tolist(), v))


def _clean_grid(grid, arrays: list, name: str):
    grid = np.asarray(grid, dtype=float)
    keep = np.isfinite(grid)
    for a in arrays:
        keep &= np.all(np.isfinite(a.reshape(a.shape[0], -1)), axis=1)
    skipped = tuple(float(x) for x in grid[~keep])
    grid = grid[keep]
    arrays = [a[keep] for a in arrays]
    if grid.size == 0:
        raise ValueError(f"the {name} has no finite point")
    if np.any(np.diff(grid) <= 0):
        raise ValueError(f"the {name} grid must be strictly increasing; it is {grid.tolist()}")
    return grid, arrays, skipped


@dataclass(frozen=True)
class GainSchedule:
    """Gain and trim lookup tables over the scheduling variable (paper 001 Fig. 27).

    grid : (N,) design values of the sweep variable, strictly increasing;
    K : (N, m, n) gains; trim_grid : (M,) grid of the trim tables (defaults to
    grid); x_trim : (M, n), u_trim : (M, m).  Interpolation is linear, clamped
    to the end values outside the grid.  Points with non-finite values are
    removed at construction and listed in ``skipped_points``."""
    sweep: str
    grid: np.ndarray
    K: np.ndarray
    state_names: tuple
    input_names: tuple
    x_trim: np.ndarray | None = None
    u_trim: np.ndarray | None = None
    trim_grid: np.ndarray | None = None
    units: str = ""
    skipped_points: tuple = field(default=())

    def __post_init__(self):
        K = np.asarray(self.K, dtype=float)
        n, m = len(self.state_names), len(self.input_names)
        if K.ndim != 3 or K.shape[1:] != (m, n) or K.shape[0] != np.size(self.grid):
            raise ValueError(f"K must have shape (len(grid), {m}, {n}); it has {K.shape}")
        grid, (K,), skipped = _clean_grid(self.grid, [K], "gain schedule")
        object.__setattr__(self, "grid", grid)
        object.__setattr__(self, "K", K)
        if (self.x_trim is None) != (self.u_trim is None):
            raise ValueError("give both x_trim and u_trim, or neither")
        if self.x_trim is not None:
            tg = np.asarray(self.grid if self.trim_grid is None else self.trim_grid, dtype=float)
            xt, ut = np.asarray(self.x_trim, dtype=float), np.asarray(self.u_trim, dtype=float)
            if xt.shape != (tg.size, n) or ut.shape != (tg.size, m):
                raise ValueError(f"x_trim must be ({tg.size}, {n}) and u_trim ({tg.size}, {m}); "
                                 f"they are {xt.shape}, {ut.shape}")
            tg, (xt, ut), tskip = _clean_grid(tg, [xt, ut], "trim table")
            object.__setattr__(self, "trim_grid", tg)
            object.__setattr__(self, "x_trim", xt)
            object.__setattr__(self, "u_trim", ut)
            skipped = skipped + tskip
        object.__setattr__(self, "skipped_points", tuple(sorted(set(tuple(self.skipped_points) + skipped))))
        # the grids as lists of floats, for the scalar lookups of the simulation's right-hand side
        object.__setattr__(self, "_grid_list", self.grid.tolist())
        object.__setattr__(self, "_trim_list", None if self.trim_grid is None else self.trim_grid.tolist())

    @classmethod
    def from_dataset(cls, lqr: xr.Dataset, trim: xr.Dataset | None = None) -> "GainSchedule":
        """Build from an lqr.nc-like dataset (K over (sweep, input, state)); trim
        values from ``trim`` (e.g. linear.nc with x_trim, u_trim over its own
        grid) or else from lqr's own x_trim / u_trim, if any."""
        sweep = lqr.attrs.get("sweep_dim") or next(d for d in lqr["K"].dims if d not in ("input", "state"))
        K = lqr["K"].transpose(sweep, "input", "state")
        states = tuple(str(s) for s in K["state"].values)
        inputs = tuple(str(s) for s in K["input"].values)
        src = trim if trim is not None else (lqr if "x_trim" in lqr else None)
        kw = {}
        if src is not None:
            if "x_trim" not in src or "u_trim" not in src:
                raise ValueError("the trim dataset must have x_trim and u_trim")
            xt = src["x_trim"].transpose(sweep, "state")
            ut = src["u_trim"].transpose(sweep, "input")
            if tuple(str(s) for s in xt["state"].values) != states:
                xt = xt.sel(state=list(states))
            if tuple(str(s) for s in ut["input"].values) != inputs:
                ut = ut.sel(input=list(inputs))
            valid = src["valid"].values.astype(bool) if "valid" in src else np.ones(xt.sizes[sweep], bool)
            x = np.where(valid[:, None], xt.values, np.nan)
            u = np.where(valid[:, None], ut.values, np.nan)
            kw = dict(x_trim=x, u_trim=u, trim_grid=np.asarray(src[sweep].values, dtype=float))
        return cls(sweep=sweep, grid=np.asarray(lqr[sweep].values, dtype=float), K=K.values,
                   state_names=states, input_names=inputs,
                   units=str(lqr[sweep].attrs.get("units", "")), **kw)

    def gain(self, V):
        """K(V): (m, n) for scalar V, (len(V), m, n) for 1-D V."""
        if isinstance(V, (float, np.floating)):
            return _at(self.K, _locate(self._grid_list, float(V)))
        return _interp(self.grid, self.K, V)

    def trim(self, V):
        """(x_trim(V) (n,), u_trim(V) (m,)) (leading len(V) dim for 1-D V)."""
        if self.x_trim is None:
            raise ValueError("this gain schedule has no trim tables (x_trim, u_trim)")
        if isinstance(V, (float, np.floating)):
            loc = _locate(self._trim_list, float(V))
            return _at(self.x_trim, loc), _at(self.u_trim, loc)
        return _interp(self.trim_grid, self.x_trim, V), _interp(self.trim_grid, self.u_trim, V)

    def control(self, V: float, x) -> np.ndarray:
        """u = u_trim(V) - K(V) (x - x_trim(V)) for scalar V and state x (n,)."""
        x = np.asarray(x, dtype=float)
        if x.shape != (len(self.state_names),):
            raise ValueError(f"x must have shape ({len(self.state_names)},) (states "
                             f"{', '.join(self.state_names)}); it has {x.shape}")
        xt, ut = self.trim(V)
        return ut - self.gain(V) @ (x - xt)


def fine_grid(grid, refine: int = 10) -> np.ndarray:
    """Grid with ``refine`` equal sub-intervals in every interval of ``grid``."""
    grid = np.asarray(grid, dtype=float)
    if refine < 1:
        raise ValueError("refine must be >= 1")
    if grid.size == 1:
        return grid.copy()
    parts = [np.linspace(a, b, refine + 1)[:-1] for a, b in zip(grid[:-1], grid[1:])]
    return np.concatenate(parts + [grid[-1:]])


def _matrix_of(M_of, sweep: str, rows: tuple, cols_dim: str, cols: tuple | None) -> Callable:
    if callable(M_of):
        return lambda V: np.asarray(M_of(V), dtype=float)
    if not isinstance(M_of, xr.DataArray):
        raise ValueError("A_of / B_of must be callables V -> matrix or DataArrays over the sweep")
    if sweep not in M_of.dims:
        raise ValueError(f"the matrix DataArray must have the sweep dim '{sweep}'; it has {M_of.dims}")
    M = M_of.transpose(sweep, "state", cols_dim)
    M = M.sel(state=list(rows))
    if cols is not None:
        M = M.sel({cols_dim: list(cols)})
    g = np.asarray(M[sweep].values, dtype=float)
    vals = np.asarray(M.values, dtype=float)
    if np.any(np.diff(g) <= 0):
        raise ValueError(f"the '{sweep}' coordinate of the matrix DataArray must be strictly increasing")

    def at(V):
        if V < g[0] or V > g[-1]:
            return np.full(vals.shape[1:], np.nan)   # no extrapolation of the model
        return _interp(g, vals, V)
    return at


def frozen_point_check(A_of, B_of, schedule: GainSchedule, grid=None, refine: int = 10) -> xr.Dataset:
    """Frozen-point closed-loop stability between design points (paper 001 Fig. 29).

    At every point V of a grid ``refine`` times finer than ``grid`` (default the
    schedule's design grid), the eigenvalues of A(V) - B(V) K_interp(V).

    Parameters
    ----------
    A_of, B_of : callables V -> (n, n) / (n, m) array, or DataArrays
        (sweep, state, state_in) / (sweep, state, input) interpolated linearly
        (no extrapolation; non-finite bracketing points give NaN).
    schedule : the gain schedule (its state / input order is used).

    Returns
    -------
    Dataset over ``<sweep>_fine``: fp_max_real (rad s-1), fp_min_zeta (1),
    fp_stable, fp_checked, on_design_grid; scalars fp_worst_max_real,
    fp_worst_min_zeta, fp_all_stable; attribute skipped_points (fine points
    where A or B was not available).
    """
    sweep = schedule.sweep
    base = schedule.grid if grid is None else np.asarray(grid, dtype=float)
    Vf = fine_grid(base, refine)
    A_at = _matrix_of(A_of, sweep, schedule.state_names, "state_in", schedule.state_names)
    B_at = _matrix_of(B_of, sweep, schedule.state_names, "input", schedule.input_names)
    F = Vf.size
    max_real = np.full(F, np.nan)
    min_zeta = np.full(F, np.nan)
    checked = np.zeros(F, dtype=bool)
    stable = np.zeros(F, dtype=bool)
    n, m = len(schedule.state_names), len(schedule.input_names)
    for k, V in enumerate(Vf):
        A, B = A_at(V), B_at(V)
        if A.shape != (n, n) or B.shape != (n, m):
            raise ValueError(f"at {_modes.point_label(sweep, V, schedule.units)}: A_of must give ({n}, {n}) "
                             f"and B_of ({n}, {m}); got {A.shape}, {B.shape}")
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
            continue
        e = np.linalg.eigvals(A - B @ schedule.gain(V))
        z = _modes.damping(e)["zeta"]
        max_real[k] = np.max(e.real)
        min_zeta[k] = np.min(np.where(np.isnan(z), np.inf, z))
        checked[k] = True
        stable[k] = is_stable(e)
    on_grid = np.isin(Vf, base)
    fd = f"{sweep}_fine"
    v = _modes._var
    worst_real = float(np.nanmax(max_real)) if checked.any() else np.nan
    worst_zeta = float(np.nanmin(min_zeta)) if checked.any() else np.nan
    all_stable = bool(checked.any() and np.all(stable[checked]))
    ds = xr.Dataset(
        {
            "fp_max_real": v(max_real, (fd,), "rad s-1",
                             "largest real part of eig(A(V) - B(V) K_interp(V)), frozen point"),
            "fp_min_zeta": v(min_zeta, (fd,), "1",
                             "smallest damping ratio of the frozen-point closed loop (zero eigenvalues excluded)"),
            "fp_stable": v(stable, (fd,), "1", "frozen-point closed loop is stable"),
            "fp_checked": v(checked, (fd,), "1", "A and B were available at this fine point"),
            "on_design_grid": v(on_grid, (fd,), "1", "fine point is a design point"),
            "fp_worst_max_real": v(worst_real, (), "rad s-1", "largest frozen-point real part on the fine grid"),
            "fp_worst_min_zeta": v(worst_zeta, (), "1", "smallest frozen-point damping on the fine grid"),
            "fp_all_stable": v(all_stable, (), "1", "every checked frozen-point closed loop is stable"),
        },
        coords={fd: v(Vf, (fd,), schedule.units or "1",
                      f"{sweep} on a grid {refine} times finer than the design grid")},
    )
    ds.attrs.update({
        "fp_refine": int(refine),
        "fp_skipped_points": json.dumps([float(f"{x:.12g}") for x in Vf[~checked]]),
        "fp_all_stable": int(all_stable),
    })
    return ds
