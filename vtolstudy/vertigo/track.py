"""Tracking an optimised transition with the gain-scheduled LQR (paper 001 sec. 8: the equilibrium
"from trajectory table").

The reference is a trajectory (t, x_ref(t), c_ref(t)) of :mod:`vtolstudy.vertigo.optimise` (state
and command in the study's input form, linear between nodes); the control is

    c = c_ref(t) - K(V_ref(t)) (x - x_ref(t)),   V_ref = |(u_ref, w_ref)|,

the schedule's gain at the reference speed; after the trajectory's end t_f the hover LQR holds the
final reference point (controller_mode 1). The limits and the actuator lag are those of the ramp
simulation (:class:`vtolstudy.vertigo.simulate.SimConfig`: elevon, command bounds, actuator_tau,
solve_ivp settings), so the two simulations differ only in their reference. The output follows the
sim_transition.nc contract (plus ``power``), so :func:`vtolstudy.vertigo.simulate.transition_metrics`
and the sim extractors apply; :func:`figures` gives the figures compared with the linear ramp.
"""
from __future__ import annotations

import numpy as np
import xarray as xr
from scipy.integrate import solve_ivp

from vtolstudy.linear.schedule import GainSchedule

from .dynamics import STATES, DynamicParams, forces, state_derivative
from .simulate import SimConfig, transition_metrics
from .trim import power_of_forces as _power   # the power model of p (actuator disk or blade elements)


def track(p, coef, dyn: DynamicParams, schedule: GainSchedule, ref: dict, cfg: SimConfig) -> xr.Dataset:
    """Integrate the closed loop tracking ``ref`` = {"t" (K,), "X" (5, K), "C" (2, K)} over
    [0, cfg.duration] s. Returns a Dataset over ``time`` (s), sim_transition.nc variables.
    Blade-element throttle solves warm-started, as in the simulation (bladeelement.warm_started)."""
    from .bladeelement import warm_started

    with warm_started():
        return _track(p, coef, dyn, schedule, ref, cfg)


def _track(p, coef, dyn: DynamicParams, schedule: GainSchedule, ref: dict, cfg: SimConfig) -> xr.Dataset:
    t_ref = np.asarray(ref["t"], dtype=float)
    Xr, Cr = np.asarray(ref["X"], dtype=float), np.asarray(ref["C"], dtype=float)
    if t_ref.size < 2 or Xr.shape != (5, t_ref.size) or Cr.shape != (2, t_ref.size):
        raise ValueError("the tracking reference needs t (K,), X (5, K), C (2, K) with K >= 2")
    tf = float(t_ref[-1])
    if not tf < cfg.duration:
        raise ValueError(f"vertigo.simulate.duration = {cfg.duration} s must exceed the optimised transition's "
                         f"{tf:.3g} s")
    n = len(STATES)
    lag = cfg.actuator_tau > 0
    x_end, c_end = Xr[:, -1], Cr[:, -1]
    K_end = schedule.gain(float(np.hypot(x_end[0], x_end[1])))

    def reference(t):
        if t >= tf:
            return x_end, c_end, K_end
        xr_ = np.array([np.interp(t, t_ref, row) for row in Xr])
        cr_ = np.array([np.interp(t, t_ref, row) for row in Cr])
        return xr_, cr_, schedule.gain(float(np.hypot(xr_[0], xr_[1])))

    def demand(t, x):
        xr_, cr_, K = reference(t)
        return cr_ - K @ (x - xr_)

    def command(t, x):
        c = demand(t, x)
        return np.array([np.clip(c[0], cfg.dx_min, cfg.dx_max), np.clip(c[1], -cfg.elevon_limit, cfg.elevon_limit)])

    def rhs(t, y):
        x = y[:n]
        uc = command(t, x)
        u = np.array([max(y[n], cfg.dx_min), y[n + 1]]) if lag else uc
        dx = state_derivative(x, u, p, coef, dyn)
        return np.concatenate([dx, (uc - y[n:]) / cfg.actuator_tau]) if lag else dx

    y0 = np.concatenate([Xr[:, 0], Cr[:, 0]]) if lag else Xr[:, 0].copy()
    t_out = np.round(np.arange(0.0, cfg.duration + 1e-9, cfg.sample_time), 9)
    T, Y, ok, msgs = [], [], True, []
    for ta, tb in ((0.0, tf), (tf, cfg.duration)):
        te = t_out[(t_out >= ta) & (t_out < tb)] if ta == 0.0 else np.concatenate([[ta], t_out[t_out > ta]])
        sol = solve_ivp(rhs, (ta, tb), y0, method=cfg.method, t_eval=te, rtol=cfg.rtol, atol=cfg.atol,
                        max_step=cfg.max_step, dense_output=True)
        ok &= bool(sol.success)
        msgs.append(sol.message)
        T.append(sol.t)
        Y.append(sol.y.T)
        if not sol.success:
            break
        y0 = sol.sol(tb)
    t = np.concatenate(T)
    Yy = np.concatenate(Y)
    X = Yy[:, :n]
    U = np.array([np.array([max(yi[n], cfg.dx_min), yi[n + 1]]) if lag else command(ti, xi)
                  for ti, xi, yi in zip(t, X, Yy)])
    D = np.array([demand(ti, xi) for ti, xi in zip(t, X)])
    flow = [forces(xi, ui, p, coef, dyn) for xi, ui in zip(X, U)]
    mode = (t >= tf).astype(np.int32)
    Vref = np.array([np.hypot(*reference(ti)[0][:2]) for ti in t])

    def var(x, units, long):
        return ("time", np.asarray(x, dtype=float), {"units": units, "long_name": long})

    ds = xr.Dataset(
        {
            "airspeed": var(np.hypot(X[:, 0], X[:, 1]), "m s-1", "airspeed"),
            "V_ref": var(Vref, "m s-1", "reference airspeed (of the optimised trajectory)"),
            "u": var(X[:, 0], "m s-1", "body-axis velocity u"),
            "w": var(X[:, 1], "m s-1", "body-axis velocity w"),
            "q": var(np.degrees(X[:, 2]), "degree s-1", "pitch rate"),
            "theta": var(np.degrees(X[:, 3]), "degree", "pitch angle"),
            "alpha": var(np.degrees([f["alpha"] for f in flow]), "degree", "angle of attack of the thrust line"),
            "alpha_w": var(np.degrees([f["alpha_w"] for f in flow]), "degree", "effective wing angle of attack"),
            "altitude": var(-(X[:, 4] - X[0, 4]), "m", "altitude change from the start (up positive)"),
            "delta_m": var(np.degrees(U[:, 1]), "degree", "elevon deflection applied"),
            "delta_m_demand": var(np.degrees(D[:, 1]), "degree", "elevon deflection demanded (before the limit)"),
            "thrust": var([f["T"] for f in flow], "N", "thrust applied"),
            "power": var([float(np.real(_power(f, p))) for f in flow], "W", "electrical power"),
            "delta_x": var(U[:, 0], {"power": "W", "throttle": "1"}.get(dyn.thrust_input, "N"),
                           f"command delta_x applied ({dyn.thrust_input})"),
            "controller_mode": ("time", mode, {"units": "1", "long_name": "0 tracking the optimum, 1 hover LQR after it",
                                               "flag_values": "0 1", "flag_meanings": "tracking hover_lqr"}),
        },
        coords={"time": ("time", t, {"units": "s", "long_name": "time"})},
    )
    ds.attrs.update({"switch_time": tf, "success": int(ok), "solver_messages": " | ".join(msgs),
                     "elevon_limit_deg": float(np.degrees(cfg.elevon_limit)), "thrust_input": dyn.thrust_input,
                     "actuator_tau": cfg.actuator_tau,
                     "integrator": f"scipy.integrate.solve_ivp method={cfg.method} rtol={cfg.rtol} atol={cfg.atol}"})
    ds.attrs.update(transition_metrics(ds))
    return ds


FIGURES = {"altitude_variation": "m", "t_hover": "s", "alpha_w_max": "degree", "elevon_max": "degree",
           "energy": "J", "energy_to_hover": "J"}


def figures(ds: xr.Dataset, p, coef, dyn: DynamicParams, hover_speed: float) -> dict:
    """Altitude variation (max - min, m), time to hover (the first time after which the airspeed stays
    below ``hover_speed``, s; NaN if never), peak alpha_w (deg), peak |delta_m| (deg), the electrical
    energy over the whole run and up to hover (J; power from the dataset, else from the flow)."""
    t = ds["time"].values.astype(float)
    if "power" in ds:
        P = ds["power"].values.astype(float)
    else:
        U = np.stack([ds["delta_x"].values, np.radians(ds["delta_m"].values)], axis=1)
        X = np.stack([ds["u"].values, ds["w"].values, np.radians(ds["q"].values), np.radians(ds["theta"].values),
                      -ds["altitude"].values], axis=1)
        fl = [forces(x, u, p, coef, dyn) for x, u in zip(X, U)]
        P = np.array([float(np.real(_power(f, p))) for f in fl])
    V = np.abs(ds["airspeed"].values.astype(float))
    above = np.flatnonzero(V >= hover_speed)
    if above.size == 0:
        th = float(t[0])
    elif above[-1] == V.size - 1:
        th = float("nan")
    else:
        th = float(t[above[-1] + 1])
    z = ds["altitude"].values.astype(float)
    m = t <= th if np.isfinite(th) else np.zeros_like(t, bool)
    return {"altitude_variation": float(np.nanmax(z) - np.nanmin(z)), "t_hover": th,
            "alpha_w_max": float(np.nanmax(ds["alpha_w"].values)),
            "elevon_max": float(np.nanmax(np.abs(ds["delta_m"].values))),
            "energy": float(np.trapezoid(P, t)),
            "energy_to_hover": float(np.trapezoid(P[m], t[m])) if m.sum() > 1 else float("nan")}
