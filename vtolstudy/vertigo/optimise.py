"""Optimised transition of Vertigo from level flight to hover (paper 001, sec. 8 and 9).

Sec. 8: "An open loop trajectory is defined off line to minimise one or many criterion (for instance
to minimise the altitude variation during transition, minimise structural constraint (minimise
acceleration) or minimise the total time of transition)". The paper stops at a linear speed ramp;
here the study's own nonlinear longitudinal model (:func:`vtolstudy.vertigo.dynamics.state_derivative`,
reused as it is, not rewritten) is the dynamics of an optimal-control problem solved by trapezoidal
collocation (:mod:`vtolstudy.linear.collocation`, CasADi + IPOPT).

Why the model is not CasADi-symbolic: the right-hand side contains the positive root of McCormick's
quartic (eq. 8, a Newton solve), sign branches (|sin a| of the vortex lift) and, for the power
command, an implicit thrust; all are complex-safe numpy code. The collocation helper wraps the model
as one CasADi callback with its complex-step (exact) Jacobian; IPOPT uses the callback's second
derivatives (central differences of the complex-step Jacobian: a difference Hessian, not L-BFGS).

The mesh (issue 29): adaptive refinement (:func:`vtolstudy.linear.collocation.refine_mesh`) from the
coarse mesh, each round warm-started from the previous one's solution, until the relative mesh
error meets ``mesh_tol`` or ``max_rounds`` is spent (said so). Every solve is then checked where the
NLP does not look: the model integrated over every interval from the node state with the
collocation's control (:func:`~vtolstudy.linear.collocation.interval_integration_error`: the error
per interval in pitch, pitch rate, altitude...) and the path constraints on a fine grid of the
collocation's interpolant between the nodes (:func:`~vtolstudy.linear.collocation.fine_grid`). The
altitude variation has a resolution, the sum over the intervals of the integration error in
altitude: a variation below it is not resolved by the mesh and is reported as such.

Problem (SI, angles rad). State x = (u, w, q, theta, z), control c = (T, delta_m): the thrust itself
(N) is the control even when the study's command is the power (``thrust_input: power``); the power
P = T (V cos a + w_i)/eta is a path output, bounded, and becomes the command of the tracking stage.
From the trim equilibrium at V_start (state and control fixed) to the hover trim point (u, w, q, theta
and the control fixed, z free) in a free time t_f, subject to
  |alpha_w| <= stall - margin, |delta_m| <= elevon limit, thrust_min <= T, P <= max_power,
  theta_min <= theta <= theta_max, |q| <= q_max, u >= 0, t_f in [tf_min, tf_max].
Objectives (scaled by t_ref, h_ref, a_ref): total time t_f; altitude variation max z - min z over the
nodes (two slack variables); acceleration: the integral of |a|^2, a = (X/m - g sin theta,
Z/m + g cos theta) the inertial acceleration in body axes; plus a small control-rate regularisation
(``reg``, assumed) that makes the weighted sums well posed. A Pareto front of time against altitude
variation is traced by weighted sums w t_f/t_ref + (1 - w) dh/h_ref over the configured weights.
Warm start: the trim table along a linear speed ramp of ``tf_guess`` seconds.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from vtolstudy.linear.collocation import Problem, fine_grid, interval_integration_error, solve

from .dynamics import DynamicParams, forces, state_derivative, trim_state
from .trim import power_of_forces as _power

Y_NAMES = ("alpha_w", "power", "a_x", "a_z")


@dataclass(frozen=True)
class OptimiseConfig:
    """Settings of the optimisation (SI; angles rad).

    N : mesh intervals of the first (coarse) round; mesh_tol : target relative mesh error;
    max_rounds : solves per case at most (1: no refinement); refinement : "adaptive" | "double"
    alpha_w_max : |alpha_w| bound (stall less margin); elevon_limit; thrust_min (N), max_power (W)
    theta_min, theta_max, q_max : state bounds; tf_min, tf_max, tf_guess : s
    t_ref (s), h_ref (m), a_ref (m s-2) : objective scales; reg : control-rate regularisation weight
    pareto_weights : weights w of time in the time/altitude Pareto front, each in (0, 1)
    acceleration_tf : s, fixed final time of the minimum-acceleration solution (<= 0: none)
    V_start : m s-1, the initial trim speed
    """

    N: int = 20
    mesh_tol: float = 1e-2
    max_rounds: int = 1
    refinement: str = "adaptive"
    alpha_w_max: float = np.radians(20.0)
    elevon_limit: float = np.radians(30.0)
    thrust_min: float = 0.5
    max_power: float = 300.0
    theta_min: float = np.radians(-10.0)
    theta_max: float = np.radians(100.0)
    q_max: float = np.radians(60.0)
    tf_min: float = 2.0
    tf_max: float = 30.0
    tf_guess: float = 13.0
    t_ref: float = 10.0
    h_ref: float = 1.0
    a_ref: float = 1.0
    reg: float = 1e-3
    pareto_weights: tuple = (0.05, 0.3, 0.7, 0.95)
    acceleration_tf: float = 15.0
    V_start: float = 13.0
    max_iter: int = 200
    ipopt: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.N < 4:
            raise ValueError(f"vertigo.optimise.mesh_intervals must be >= 4, got {self.N}")
        if not 0 < self.tf_min < self.tf_guess < self.tf_max:
            raise ValueError(f"vertigo.optimise needs 0 < tf_min < tf_guess < tf_max, got {self.tf_min}, "
                             f"{self.tf_guess}, {self.tf_max}")
        if not 0 < self.alpha_w_max < np.pi / 2:
            raise ValueError(f"vertigo.optimise: the alpha_w bound (stall less margin) must lie in (0, 90) deg, "
                             f"got {np.degrees(self.alpha_w_max):g}")
        bad = [w for w in self.pareto_weights if not 0 < w < 1]
        if bad or not self.pareto_weights:
            raise ValueError(f"vertigo.optimise.pareto_weights must be a non-empty list of numbers in (0, 1), got "
                             f"{list(self.pareto_weights)}")
        if self.refinement not in ("adaptive", "double"):
            raise ValueError(f"vertigo.optimise.refinement '{self.refinement}' is not known; allowed: adaptive, double")
        if self.theta_min >= self.theta_max or self.q_max <= 0:
            raise ValueError("vertigo.optimise needs theta_min < theta_max and q_max > 0")


def vertigo_model(p, coef, dyn: DynamicParams, power: bool = True):
    """The collocation model (X (5, M), U (2, M) = (T N, delta_m rad)) -> (F (5, M), Y (4, M)):
    the state derivatives of the study's model with the thrust as the command, and the path outputs
    alpha_w (rad), electrical power (W), inertial acceleration a_x, a_z (m s-2, body axes).
    ``power`` False: the power row is 0 (the NLP's model with the blade-element propeller, whose power
    needs a rotor-speed solve inside every difference-Hessian evaluation; see :func:`optimise`)."""
    dyn_T = DynamicParams(dyn.Iy, dyn.Cm_q, "thrust")

    def model(X, U):
        F = state_derivative(X, U, p, coef, dyn_T)
        fl = forces(X, U, p, coef, dyn_T)
        P = _power(fl, p) if power else 0.0 * fl["T"]
        return F, np.stack([fl["alpha_w"], P, F[0] + X[2] * X[1], F[1] - X[2] * X[0]])

    return model


def trim_table(trim: xr.Dataset):
    """(V, x (n, 5), c (n, 2) = (T, delta_m)) of the converged points of trim.nc, V ascending."""
    ok = trim["converged"].values.astype(bool)
    V = trim["V"].values[ok]
    a, T, dm = (np.radians(trim["alpha"].values[ok]), trim["thrust"].values[ok], np.radians(trim["delta_m"].values[ok]))
    X = np.array([trim_state(v, ai, ti, di)[0] for v, ai, ti, di in zip(V, a, T, dm)])
    return V, X, np.stack([T, dm], axis=1)


def warm_start(trim: xr.Dataset, cfg: OptimiseConfig, n: int = 61) -> dict:
    """The trim table along a linear speed ramp V_start -> hover in tf_guess seconds."""
    V, X, C = trim_table(trim)
    t = np.linspace(0.0, cfg.tf_guess, n)
    Vr = cfg.V_start + (V[0] - cfg.V_start) * t / cfg.tf_guess
    Xg = np.stack([np.interp(Vr, V, X[:, i]) for i in range(5)])
    Cg = np.stack([np.interp(Vr, V, C[:, i]) for i in range(2)])
    return {"t": t, "X": Xg, "U": Cg, "tf": cfg.tf_guess}


def problem(model, trim: xr.Dataset, cfg: OptimiseConfig, w_time: float, w_alt: float, w_acc: float,
            fixed_tf: float | None = None) -> Problem:
    """The collocation problem for one set of objective weights."""
    import casadi as ca

    V, X, C = trim_table(trim)
    if not V[0] <= cfg.V_start <= V[-1]:
        raise ValueError(f"vertigo.optimise: V_start = {cfg.V_start} m/s is outside the converged trim range "
                         f"[{V[0]:g}, {V[-1]:g}] m/s")
    x_start = np.array([np.interp(cfg.V_start, V, X[:, i]) for i in range(5)])
    c_start = np.array([np.interp(cfg.V_start, V, C[:, i]) for i in range(2)])
    x_hover, c_hover = X[0].copy(), C[0].copy()
    x_hover[4] = np.nan  # the final altitude is free
    x_start[4] = 0.0
    ctrl_scale = np.array([5.0, 0.5])  # N, rad: the control-rate regularisation's scale

    def objective(tf, Xs, U, F, Y, h):
        J = 0
        if w_time:
            J = J + w_time * tf / cfg.t_ref
        if w_alt:
            e = prob.extra_vars
            J = J + w_alt * (e["z_hi"] - e["z_lo"]) / cfg.h_ref
        if w_acc:
            a2 = Y[2, :] ** 2 + Y[3, :] ** 2
            J = J + w_acc * ca.sum2(h / 2 * (a2[:-1] + a2[1:])) / (cfg.a_ref**2 * cfg.t_ref)
        dU = (U[:, 1:] - U[:, :-1]) / ca.DM(ctrl_scale)
        # ~ reg t_ref * integral of the scaled control rate^2 (h a scalar or the (1, N) row of a non-uniform mesh)
        return J + cfg.reg * cfg.t_ref * ca.sum2(ca.sum1(dU**2) / h)

    def constraints(tf, Xs, U, F, Y):
        e = prob.extra_vars
        out = [(Y[0, :], -cfg.alpha_w_max, cfg.alpha_w_max), (Y[1, :], -np.inf, cfg.max_power)]
        if w_alt:
            out += [(Xs[4, :] - e["z_hi"], -np.inf, 0.0), (Xs[4, :] - e["z_lo"], 0.0, np.inf)]
        return out

    prob = Problem(
        model=model, n_x=5, n_u=2, n_y=len(Y_NAMES), objective=objective, constraints=constraints,
        x_lb=np.array([0.0, -np.inf, -cfg.q_max, cfg.theta_min, -np.inf]),
        x_ub=np.array([np.inf, np.inf, cfg.q_max, cfg.theta_max, np.inf]),
        u_lb=np.array([cfg.thrust_min, -cfg.elevon_limit]), u_ub=np.array([np.inf, cfg.elevon_limit]),
        x0=x_start, xf=x_hover, u0=c_start, uf=c_hover, tf=fixed_tf, tf_bounds=(cfg.tf_min, cfg.tf_max),
        extra=("z_hi", "z_lo") if w_alt else ())
    return prob


def cases(cfg: OptimiseConfig) -> list[tuple[str, float, float, float, float | None]]:
    """(name, w_time, w_alt, w_acc, fixed t_f) of every solve: the Pareto weights, then minimum acceleration."""
    out = [(f"pareto_w{w:.2f}", float(w), float(1 - w), 0.0, None) for w in sorted(cfg.pareto_weights)]
    if cfg.acceleration_tf > 0:
        out.append(("min_acceleration", 0.0, 0.0, 1.0, float(cfg.acceleration_tf)))
    return out


def optimise(p, coef, dyn: DynamicParams, trim: xr.Dataset, cfg: OptimiseConfig, progress=None) -> xr.Dataset:
    """Every case of :func:`cases`, each warm-started from the trim table. Returns optimal.nc: over
    (``solution``, ``node``) the trajectories (NaN past a solution's own node count), over ``solution``
    the solver status, success, constraint violation, mesh error, objective terms and figures."""
    # issue 29: with the blade-element propeller the power is not a constraint of the NLP (its rotor-speed
    # solve in every evaluation of the difference Hessian cost minutes per solve); the motors' bound is the
    # throttle 1, checked with the power on the fine grid of every solve (fine_peak_power against max_power)
    # and saturated by the tracking simulation. The actuator disk keeps P <= max_power in the NLP.
    be = getattr(p, "power_model", "actuator_disk") == "blade_element"
    model = vertigo_model(p, coef, dyn, power=not be)
    path_model = vertigo_model(p, coef, dyn) if be else model
    trim_guess = warm_start(trim, cfg)
    sols = []
    previous = None
    for name, wt, wh, wa, ftf in cases(cfg):
        prob = problem(model, trim, cfg, wt, wh, wa, ftf)
        # the first Pareto point and the minimum-acceleration case start from the trim table; each
        # further Pareto point from its neighbour's solution when that one succeeded (continuation)
        guess = trim_guess
        if name.startswith("pareto") and previous is not None and previous.success:
            guess = {"t": previous.t, "X": previous.X, "U": previous.U, "tf": previous.tf}
            prob.extra_guess = dict(previous.extra)
        s = solve(prob, cfg.N, guess, tol=cfg.mesh_tol, max_rounds=cfg.max_rounds,
                  ipopt={"max_iter": cfg.max_iter, **cfg.ipopt}, refinement=cfg.refinement)
        s.checks = checks(model, s, cfg, path_model=path_model)
        previous = s if name.startswith("pareto") else previous
        sols.append((name, wt, wh, wa, s))
        if progress is not None:
            progress(name, s)
    return _dataset(sols, p, cfg, coef)


#: path constraints checked between the nodes: name -> (row of X or Y, 'X'|'Y', bound attribute of cfg, unit scale)
PATH = {"alpha_w": ("Y", 0, "alpha_w_max", np.degrees), "q": ("X", 2, "q_max", np.degrees),
        "power": ("Y", 1, "max_power", lambda v: v), "theta_hi": ("X", 3, "theta_max", np.degrees)}


def checks(model, s, cfg: OptimiseConfig, per_interval: int = 8, path_model=None) -> dict:
    """The checks of one solve where the NLP does not look: ``integration_error`` (5, N) the state
    error per interval (SI: m s-1, m s-1, rad s-1, rad, m) of the model integrated over the interval
    from the node state with the collocation's control; ``fine_peak`` {name: peak on a fine grid of
    ``per_interval`` points per interval (deg, deg s-1, W)} and ``bound`` {name: its bound, same unit};
    ``altitude_resolution`` (m): the sum over the intervals of |integration error in altitude|.
    ``path_model``: the model whose outputs the fine grid checks (default ``model``)."""
    ie = interval_integration_error(model, s.t, s.X, s.U, len(Y_NAMES))
    fg = fine_grid(path_model or model, s.t, s.X, s.U, s.F, len(Y_NAMES), per_interval)
    peak, bound = {}, {}
    for name, (where, row, attr, unit) in PATH.items():
        v = (fg["X"] if where == "X" else fg["Y"])[row]
        peak[name] = float(unit(np.max(v) if name in ("power", "theta_hi") else np.max(np.abs(v))))
        bound[name] = float(unit(getattr(cfg, attr)))
    return {"integration_error": ie, "fine_peak": peak, "bound": bound,
            "altitude_resolution": float(np.nansum(np.abs(ie[4]))) if np.isfinite(ie).any() else float("nan")}


def _dataset(sols, p, cfg: OptimiseConfig | None = None, coef=None) -> xr.Dataset:
    M = max(s.t.size for *_, s in sols)
    ns = len(sols)

    def pad(a):
        a = np.asarray(a, dtype=float)
        return np.concatenate([a, np.full(M - a.size, np.nan)])

    be = getattr(p, "power_model", "actuator_disk") == "blade_element" and coef is not None
    node = {k: np.full((ns, M), np.nan) for k in ("time", "u", "w", "q", "theta", "altitude", "airspeed", "alpha",
                                                  "alpha_w", "thrust", "power", "delta_m", "a_x", "a_z")
            + (("throttle",) if be else ())}
    merr = np.full((ns, M - 1), np.nan)
    ierr = np.full((ns, 5, M - 1), np.nan)
    peaks = {k: np.full(ns, np.nan) for k in PATH}
    bounds = {k: np.nan for k in PATH}
    scal = {k: np.full(ns, np.nan) for k in ("tf", "objective", "constraint_violation", "max_mesh_error", "iterations",
                                             "altitude_variation", "acceleration_integral", "energy", "alpha_w_max",
                                             "elevon_max", "t_hover", "weight_time", "weight_altitude",
                                             "weight_acceleration", "mesh_intervals", "altitude_resolution",
                                             "max_integration_error_theta", "max_integration_error_q",
                                             "max_integration_error_altitude", "mesh_tol")}
    status, success, rounds = [], np.zeros(ns, bool), []
    from .extract.base import HOVER_SPEED
    for i, (name, wt, wh, wa, s) in enumerate(sols):
        X, U, Y, t = s.X, s.U, s.Y, s.t
        V = np.hypot(X[0], X[1])
        alt = -(X[4] - X[4, 0])
        vals = {"time": t, "u": X[0], "w": X[1], "q": np.degrees(X[2]), "theta": np.degrees(X[3]), "altitude": alt,
                "airspeed": V, "alpha": np.degrees(np.arctan2(X[1], X[0])), "alpha_w": np.degrees(Y[0]),
                "thrust": U[0], "power": Y[1], "delta_m": np.degrees(U[1]), "a_x": Y[2], "a_z": Y[3]}
        if be:   # the command of the tracking stage (thrust_input throttle): the motors' throttle at the nodes
            fl = forces(X, U, p, coef, DynamicParams(1.0, 0.0, "thrust"))
            vals["throttle"] = np.real(_power(fl, p, "throttle"))
            vals["power"] = np.real(_power(fl, p))      # the NLP's model has no power row (see optimise)
        for k, v in vals.items():
            node[k][i] = pad(v)
        merr[i, :s.mesh_error.size] = s.mesh_error
        ck = getattr(s, "checks", None)
        if ck is not None:
            ierr[i, :, :s.mesh_error.size] = ck["integration_error"]
            for k in PATH:
                peaks[k][i] = ck["fine_peak"][k]
                bounds[k] = ck["bound"][k]
            ie = np.abs(ck["integration_error"])
            scal["altitude_resolution"][i] = ck["altitude_resolution"]
            scal["max_integration_error_theta"][i] = float(np.degrees(np.nanmax(ie[3])))
            scal["max_integration_error_q"][i] = float(np.degrees(np.nanmax(ie[2])))
            scal["max_integration_error_altitude"][i] = float(np.nanmax(ie[4]))
        scal["mesh_tol"][i] = cfg.mesh_tol if cfg is not None else np.nan
        above = np.flatnonzero(V >= HOVER_SPEED)
        a2 = Y[2] ** 2 + Y[3] ** 2
        scal_i = {"tf": s.tf, "objective": s.objective, "constraint_violation": s.constraint_violation,
                  "max_mesh_error": s.max_mesh_error, "iterations": s.iterations,
                  "altitude_variation": float(alt.max() - alt.min()), "acceleration_integral": float(np.trapezoid(a2, t)),
                  "energy": float(np.trapezoid(vals["power"], t)), "alpha_w_max": float(np.degrees(Y[0]).max()),
                  "elevon_max": float(np.degrees(np.abs(U[1])).max()),
                  "t_hover": float(t[above[-1] + 1]) if above.size and above[-1] < t.size - 1 else float("nan"),
                  "weight_time": wt, "weight_altitude": wh, "weight_acceleration": wa, "mesh_intervals": t.size - 1}
        for k, v in scal_i.items():
            scal[k][i] = v
        status.append(s.status)
        success[i] = s.success
        rounds.append("; ".join(f"N={n}: {st}, max mesh error {e:.3g}" for n, st, e in s.rounds))
    units = {"time": "s", "u": "m s-1", "w": "m s-1", "q": "degree s-1", "theta": "degree", "altitude": "m",
             "airspeed": "m s-1", "alpha": "degree", "alpha_w": "degree", "thrust": "N", "power": "W",
             "delta_m": "degree", "a_x": "m s-2", "a_z": "m s-2", "throttle": "1"}
    longs = {"time": "time of the collocation node", "altitude": "altitude change from the start (up positive)",
             "alpha_w": "effective wing angle of attack", "power": "electrical power", "delta_m": "elevon deflection",
             "a_x": "inertial acceleration, body x", "a_z": "inertial acceleration, body z", "alpha": "angle of attack",
             "throttle": "motor throttle U_m / U_bat of the blade-element propeller at the node (> 1: beyond the power limit)"}
    sunits = {"tf": "s", "objective": "1", "constraint_violation": "SI (largest violation of any NLP constraint)",
              "max_mesh_error": "1", "iterations": "1", "altitude_variation": "m", "acceleration_integral": "m2 s-3",
              "energy": "J", "alpha_w_max": "degree", "elevon_max": "degree", "t_hover": "s", "weight_time": "1",
              "weight_altitude": "1", "weight_acceleration": "1", "mesh_intervals": "1", "altitude_resolution": "m",
              "max_integration_error_theta": "degree", "max_integration_error_q": "degree s-1",
              "max_integration_error_altitude": "m", "mesh_tol": "1"}
    slong = {"altitude_resolution": "resolution of the altitude variation: sum over the intervals of the integration error in altitude",
             "max_integration_error_theta": "largest per-interval integration error in pitch",
             "max_integration_error_q": "largest per-interval integration error in pitch rate",
             "max_integration_error_altitude": "largest per-interval integration error in altitude",
             "mesh_tol": "relative mesh error wanted (vertigo.optimise.mesh_tol)",
             "mesh_intervals": "mesh intervals of the final round"}
    names = [s[0] for s in sols]
    ds = xr.Dataset(
        {**{k: (("solution", "node"), v, {"units": units[k], "long_name": longs.get(k, k)}) for k, v in node.items()},
         "mesh_error": (("solution", "interval"), merr, {"units": "1", "long_name": "relative mesh error per interval"}),
         **{k: ("solution", v, {"units": sunits[k], "long_name": slong.get(k, k.replace("_", " "))}) for k, v in scal.items()},
         "integration_error": (("solution", "state", "interval"), ierr,
                               {"units": "SI (u, w m s-1; q rad s-1; theta rad; z m)",
                                "long_name": "state error at the end of each interval: the node minus the model integrated over the interval from the previous node with the collocation's control (solve_ivp DOP853)"}),
         **{f"fine_peak_{k}": ("solution", v, {"units": {"power": "W"}.get(k, "degree s-1" if k == "q" else "degree"),
                                               "long_name": f"peak of {k} on a fine grid (8 points per interval) of the collocation interpolant",
                                               "bound": bounds[k]}) for k, v in peaks.items()},
         "status": ("solution", np.array(status, dtype=str), {"units": "1", "long_name": "IPOPT return status"}),
         "success": ("solution", success, {"units": "1", "long_name": "IPOPT reported success"}),
         "rounds": ("solution", np.array(rounds, dtype=str), {"units": "1", "long_name": "mesh refinement rounds"}),
         "pareto": ("solution", np.array([n.startswith("pareto") for n in names]),
                    {"units": "1", "long_name": "point of the time / altitude-variation Pareto front"})},
        coords={"solution": ("solution", names, {"long_name": "optimisation case"}),
                "node": ("node", np.arange(M), {"units": "1", "long_name": "collocation node index"}),
                "interval": ("interval", np.arange(M - 1), {"units": "1", "long_name": "mesh interval index"}),
                "state": ("state", ["u", "w", "q", "theta", "z"], {"long_name": "state of the collocation"})},
    )
    ds.attrs.update({"method": "trapezoidal direct collocation on an adaptively refined mesh, CasADi + IPOPT; complex-step Jacobian, "
                               "Hessian by central differences of the complex-step Jacobian (IPOPT hessian_approximation exact)",
                     "control": "thrust (N) and elevon; power is a path output", "eta": float(p.eta),
                     "all_success": int(success.all())})
    return ds


def reference(opt: xr.Dataset, solution: str, thrust_input: str) -> dict:
    """The tracking reference of one solution: t (K,), X (5, K) SI, C (2, K) in the study's command
    form (thrust N, power W or throttle 1, elevon rad)."""
    s = opt.sel(solution=solution)
    ok = np.isfinite(s["time"].values)
    g = lambda k: s[k].values[ok]  # noqa: E731
    X = np.stack([g("u"), g("w"), np.radians(g("q")), np.radians(g("theta")), -g("altitude")])
    if thrust_input == "throttle" and "throttle" not in s:
        raise ValueError("thrust_input throttle: optimal.nc has no throttle (the optimisation ran the actuator disk)")
    cmd = {"power": "power", "throttle": "throttle"}.get(thrust_input, "thrust")
    cmd = g(cmd)
    return {"t": g("time"), "X": X, "C": np.stack([cmd, np.radians(g("delta_m"))])}
