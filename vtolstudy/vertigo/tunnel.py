"""Vertigo wind-tunnel condition (paper 001, sec. 3.0): forces balanced, flaps fixed, moment left free.

Sec. 3.0: "Throttle and angle-of-attack were iteratively set so as to obtain equilibrium values of
vertical and horizontal forces corresponding to a steady flight: no drag force and a lift force of
1.6 kg ... it was chosen to set [the flaps] at 0 deg for the whole test and to measure the resulting
pitching moment." So the section-3 claims (attitude at 13, 9, 4 m/s, the power curve, the propeller
force shares, the sign of the moment) belong to this condition, not to the trimmed equilibrium of
Fig. 19 (:mod:`vtolstudy.vertigo.trim`), where the elevon balances the moment and adds lift.

The system is Fig. 19 with ``delta_m`` fixed (0 by default) and its ninth (moment) equation removed:
nine unknowns ``T, alpha, CD, CL, w, alpha_s, w0, V_R, alpha_w`` (SI, rad) and nine residuals.
The pitching moment about the CG is then computed, not balanced:
``M_cg = 1/2 rho V_R^2 A l (Cm(CG)(alpha_w) + Cm_dm delta_m) + x_p N_p`` (N m, positive nose-up),
the left-hand side of the ninth equation.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from .aero import WingCoefficients
from .trim import (TrimPoint, VertigoParams, complete_state, point_continuation, point_of, residuals, solve_root,
                   sweep_dataset)

#: index of delta_m in the trim unknowns and of the moment equation in the trim residuals
_DM = 8
_MOMENT = 8


def _expand(z9, delta_m):
    return np.insert(np.asarray(z9, dtype=float), _DM, delta_m)


def tunnel_residuals(z9, V, p: VertigoParams, c: WingCoefficients, delta_m: float = 0.0):
    """The 9 force/flow residuals of Fig. 19 with delta_m fixed (rad); the moment equation dropped."""
    return np.delete(residuals(_expand(z9, delta_m), V, p, c), _MOMENT)


def pitching_moment(z10, V, p: VertigoParams, c: WingCoefficients):
    """Pitching moment about the CG (N m, positive nose-up) of a full 10-unknown state: the
    left-hand side of Fig. 19's ninth equation, with the N_p law and options of ``p``."""
    return float(residuals(np.asarray(z10, dtype=float), V, p, c)[_MOMENT])


def solve_tunnel_point(V, guess9, p: VertigoParams, c: WingCoefficients, delta_m=0.0, tol=1e-10,
                       max_iter=200) -> TrimPoint:
    """Tunnel equilibrium at airspeed V (m s-1) from ``guess9`` (9 unknowns): MINPACK hybrid
    Powell then Newton polish until ||F||_2 <= tol (the trim's :func:`~vtolstudy.vertigo.trim.solve_root`).
    The returned point carries the full 10-vector (delta_m inserted) so that
    :func:`vtolstudy.vertigo.trim.sweep_dataset` applies."""
    z, r, nfev, message = solve_root(tunnel_residuals, guess9, (V, p, c, delta_m), tol, max_iter)
    return point_of(V, z, r, tol, nfev, message, _expand(z, delta_m))


def _hover_guess9(V, p, c, delta_m):
    return np.delete(complete_state(p.mass * p.g, np.radians(89.0), delta_m, V, p, c), _DM)


def tunnel_sweep(V_grid, p: VertigoParams, c: WingCoefficients, delta_m=0.0, tol=1e-10, max_iter=200,
                 progress=None):
    """Tunnel-condition sweep by continuation from the lowest speed upward: the loop of
    :func:`vtolstudy.vertigo.trim.sweep` (:func:`vtolstudy.vertigo.continuation.speed_continuation`):
    linear extrapolation from the last two converged points, retries from the last converged point and from the hover guess; a point that still
    fails is kept with ``converged=False`` and its residual. ``delta_m`` in rad."""
    if not np.isfinite(delta_m):
        raise ValueError(f"vertigo.tunnel delta_m must be a finite angle, got {delta_m}")
    return point_continuation(V_grid, lambda V, guess: solve_tunnel_point(V, guess, p, c, delta_m, tol, max_iter),
                              lambda V: _hover_guess9(V, p, c, delta_m), lambda pt: np.delete(pt.z, _DM), progress)


def tunnel_dataset(points, p: VertigoParams, c: WingCoefficients) -> xr.Dataset:
    """The tunnel sweep over V: the variables of the trim sweep (``delta_m`` constant, the fixed
    flap angle), plus ``M_cg`` (N m) and ``Cm_cg`` (its coefficient on q_R A l), the pitching
    moment left unbalanced, and ``prop_vertical_share`` = (T sin alpha + N_p cos alpha)/(m g)."""
    ds = sweep_dataset(points, p, c)
    M = np.array([pitching_moment(pt.z, pt.V, p, c) for pt in points])
    VR = np.array([pt.z[7] for pt in points])
    qAl = 0.5 * p.rho * VR**2 * p.disk_area * p.ref_length
    a = np.radians(ds["alpha"].values)
    Fz = ds["thrust"].values * np.sin(a) + ds["N_p"].values * np.cos(a)
    ds["M_cg"] = ("V", M, {"units": "N m", "long_name": "pitching moment about the CG, left unbalanced (positive nose-up)"})
    ds["Cm_cg"] = ("V", M / qAl, {"units": "1", "long_name": "pitching-moment coefficient about the CG on the slipstream dynamic pressure, disk area and reference length"})
    ds["prop_vertical_share"] = ("V", Fz / (p.mass * p.g), {"units": "1", "long_name": "propeller vertical force (T sin alpha + N_p cos alpha) over the weight"})
    ds["residual"].attrs["long_name"] = "2-norm of the 9 force and flow residuals (moment equation not imposed)"
    ds["delta_m"].attrs["long_name"] = "elevon deflection, fixed (sec. 3.0: flaps set at 0 deg for the whole test)"
    ds.attrs["condition"] = ("wind tunnel (sec. 3.0): lift = weight and drag = 0 balanced, flaps fixed, "
                             "pitching moment computed and left unbalanced")
    ds.attrs["solver"] = "scipy.optimize.root(method='hybr') + Newton polish on 9 equations, continuation in V"
    return ds
