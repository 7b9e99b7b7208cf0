"""Closed-loop nonlinear transition of Vertigo (paper 001, sec. 9).

From the equilibrium at the top speed, a speed reference ramps down to the
switch speed (3 m/s in the paper) under the gain-scheduled LQR
u = u_trim(V_ref) - K(V_ref) (x - x_trim(V_ref)); at the switch the hover
controller takes over: the LQR of the lowest-speed (hover) design point,
regulating to the hover equilibrium. ``SimConfig.handover`` says how:
``abrupt`` steps the gain and the reference to the hover point at the switch
(the pitch reference jumps by some 20 deg); ``blend`` is a bumpless transfer:
over ``handover_window`` seconds after the switch the reference (trim state and
trim input) continues from V_switch down to hover along the trim table and the
gain blends from K(V_switch) to K_hover, both with the smooth weight
s = (1 - cos(pi t'/window))/2, so the command is continuous at the switch. Actuator limits (elevon, thrust), an
optional first-order actuator lag and optional Gaussian sensor noise
(fixed seed, zero-order hold at the sample time) are modelled. Integration:
scipy.integrate.solve_ivp, one call per controller mode (the switch time is
the end of the ramp), with the method and tolerances of :class:`SimConfig`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from scipy.integrate import solve_ivp

from vtolstudy.linear.schedule import GainSchedule
from .dynamics import STATES, DynamicParams, forces, state_derivative

MODES = {0: "gain-scheduled LQR", 1: "hover LQR"}
HANDOVERS = ("abrupt", "blend")


@dataclass(frozen=True)
class SimConfig:
    """Settings of the transition simulation (SI units; angles in rad).

    V_start, V_switch : m s-1, reference speed at t = 0 and at the switch
    ramp_duration : s, time of the ramp from V_start to V_switch
    duration : s, total simulated time
    shape : "linear" or "cosine" (smooth start and end) ramp
    elevon_limit : rad; dx_min, dx_max : bounds of the command delta_x, in its unit
        (N for the thrust input, W for the power input; see :func:`command_bounds`)
    actuator_tau : s, first-order lag of both actuators (0: none)
    noise_std : per-state standard deviations of the sensor noise (dict; empty: none)
    noise_seed : int; sample_time : s (noise hold and output step)
    method, rtol, atol, max_step : solve_ivp settings
    """

    V_start: float
    V_switch: float
    ramp_duration: float
    duration: float
    shape: str = "linear"
    elevon_limit: float = np.radians(30.0)
    dx_min: float = 0.5
    dx_max: float = 25.0
    actuator_tau: float = 0.0
    noise_std: dict = field(default_factory=dict)
    noise_seed: int = 0
    sample_time: float = 0.02
    handover: str = "abrupt"
    handover_window: float = 0.0
    method: str = "RK45"
    rtol: float = 1e-8
    atol: float = 1e-10
    max_step: float = 0.02

    def __post_init__(self):
        if self.shape not in ("linear", "cosine"):
            raise ValueError(f"vertigo.simulate.shape '{self.shape}' is not known; allowed: linear, cosine")
        if not self.V_start > self.V_switch > 0:
            raise ValueError(f"vertigo.simulate needs V_start > V_switch > 0, got {self.V_start}, {self.V_switch}")
        if not 0 < self.ramp_duration < self.duration:
            raise ValueError(f"vertigo.simulate needs 0 < ramp_duration < duration, got {self.ramp_duration}, {self.duration}")
        if not 0 < self.dx_min < self.dx_max:
            raise ValueError(f"vertigo.simulate command bounds must satisfy 0 < min < max, got {self.dx_min}, {self.dx_max}")
        if self.handover not in HANDOVERS:
            raise ValueError(f"vertigo.simulate.handover.mode '{self.handover}' is not known; allowed: {', '.join(HANDOVERS)}")
        if self.handover == "blend" and not self.handover_window > 0:
            raise ValueError(f"vertigo.simulate.handover.window must be > 0 s for the blend hand-over, got {self.handover_window}")
        if self.actuator_tau < 0:
            raise ValueError(f"vertigo.simulate.actuator_tau must be >= 0 s, got {self.actuator_tau}")
        unknown = sorted(set(self.noise_std) - set(STATES))
        if unknown:
            raise ValueError(f"vertigo.simulate.noise_std names unknown states {unknown}; allowed: {', '.join(STATES)}")


def speed_reference(t, cfg: SimConfig):
    """Reference airspeed (m s-1) at time t (s): the ramp, then V_switch held."""
    s = np.clip(np.asarray(t, dtype=float) / cfg.ramp_duration, 0.0, 1.0)
    if cfg.shape == "cosine":
        s = 0.5 * (1 - np.cos(np.pi * s))
    return cfg.V_start + (cfg.V_switch - cfg.V_start) * s


def _speed_reference_at(t: float, cfg: SimConfig) -> float:
    """:func:`speed_reference` at one time t (s), in float arithmetic (the right-hand side's path)."""
    s = min(max(t / cfg.ramp_duration, 0.0), 1.0)
    if cfg.shape == "cosine":
        s = 0.5 * (1 - np.cos(np.pi * s))
    return cfg.V_start + (cfg.V_switch - cfg.V_start) * s


def check_range(cfg: SimConfig, schedule: GainSchedule):
    """The ramp must stay within the trimmed and scheduled speed range."""
    lo, hi = float(np.min(schedule.trim_grid)), float(np.max(schedule.trim_grid))
    glo, ghi = float(np.min(schedule.grid)), float(np.max(schedule.grid))
    for name, v in (("V_start", cfg.V_start), ("V_switch", cfg.V_switch)):
        if not (max(lo, glo) - 1e-9 <= v <= min(hi, ghi) + 1e-9):
            raise ValueError(f"vertigo.simulate.{name} = {v} m/s leaves the trimmed/scheduled range "
                             f"[{max(lo, glo):g}, {min(hi, ghi):g}] m/s")


def max_thrust(eta, max_power, rho, disk_area):
    """Static thrust (N) at the electrical power limit: T^1.5 / sqrt(2 rho A) = eta P_max."""
    return float((eta * max_power * np.sqrt(2 * rho * disk_area)) ** (2.0 / 3.0))


def command_bounds(p, dyn: DynamicParams, thrust_min: float, max_power: float) -> tuple[float, float]:
    """Bounds of delta_x: [thrust_min, static thrust at max_power] (N) for the thrust input,
    [static power at thrust_min, max_power] (W) for the power input; for the throttle input (issue 19)
    [static throttle of thrust_min, 1]: the motors' voltage limit is the upper bound (max_power unused)."""
    if dyn.thrust_input == "throttle":
        from .bladeelement import electrical_power_be
        from .propeller import induced_velocity

        w = float(induced_velocity(thrust_min, 0.0, np.pi / 2, p.rho, p.disk_area))
        lo = float(np.real(electrical_power_be(p.propeller, p.motor, thrust_min, 0.0, np.pi / 2, w, p.rho)["throttle"]))
        return lo, 1.0
    if dyn.thrust_input == "power":
        return float(thrust_min**1.5 / np.sqrt(2 * p.rho * p.disk_area) / p.eta), float(max_power)
    return float(thrust_min), max_thrust(p.eta, max_power, p.rho, p.disk_area)


def simulate_transition(p, coef, dyn: DynamicParams, schedule: GainSchedule, cfg: SimConfig, progress=None):
    """Integrate the closed-loop transition. Returns an xarray Dataset over ``time`` (s).

    The blade-element propeller's throttle solves are warm-started from the previous right-hand side's
    (vtolstudy.vertigo.bladeelement.warm_started; issue 27), each still converged to 1e-12."""
    from .bladeelement import warm_started

    with warm_started():
        return _simulate_transition(p, coef, dyn, schedule, cfg, progress)


def _simulate_transition(p, coef, dyn: DynamicParams, schedule: GainSchedule, cfg: SimConfig, progress=None):
    check_range(cfg, schedule)
    n = len(STATES)
    lag = cfg.actuator_tau > 0
    V_hover = float(np.min(schedule.grid))
    K_hover = schedule.gain(V_hover)
    x_hover, u_hover = schedule.trim(V_hover)
    rng = np.random.default_rng(cfg.noise_seed)
    n_samples = int(np.ceil(cfg.duration / cfg.sample_time)) + 2
    std = np.array([cfg.noise_std.get(s, 0.0) for s in STATES])
    noise = rng.standard_normal((n_samples, n)) * std

    def measured(t, x):
        return x + noise[min(int(t / cfg.sample_time), n_samples - 1)]

    t_switch = float(cfg.ramp_duration)
    K_switch = schedule.gain(cfg.V_switch)

    def handover_weight(t):
        if cfg.handover == "abrupt":
            return 1.0
        r = min(max((t - t_switch) / cfg.handover_window, 0.0), 1.0)
        return 0.5 * (1.0 - np.cos(np.pi * r))

    def hover_reference(t):
        """(V_ref, x_ref, u_ref, K) of the hover controller at time t >= t_switch."""
        s = handover_weight(t)
        if s >= 1.0:
            return V_hover, x_hover, u_hover, K_hover
        Vr = cfg.V_switch + (V_hover - cfg.V_switch) * s
        xr, ur = schedule.trim(Vr)
        return Vr, xr, ur, (1.0 - s) * K_switch + s * K_hover

    def demand(t, x, mode):
        """The controller's command before the actuator limits."""
        xm = measured(t, x)
        if mode == 0:
            return schedule.control(_speed_reference_at(float(t), cfg), xm)
        _, xr, ur, K = hover_reference(t)
        return ur - K @ (xm - xr)

    def command(t, x, mode):
        u = demand(t, x, mode)
        return np.array([min(max(float(u[0]), cfg.dx_min), cfg.dx_max),
                         min(max(float(u[1]), -cfg.elevon_limit), cfg.elevon_limit)])

    def rhs(t, y, mode):
        x = y[:n]
        uc = command(t, x, mode)
        u = np.array([max(y[n], cfg.dx_min), y[n + 1]]) if lag else uc
        dx = state_derivative(x, u, p, coef, dyn)
        if lag:
            dx = np.concatenate([dx, (uc - y[n:]) / cfg.actuator_tau])
        return dx

    x0, u0 = schedule.trim(cfg.V_start)
    y0 = np.concatenate([x0, u0]) if lag else x0.copy()
    t_out = np.round(np.arange(0.0, cfg.duration + 1e-9, cfg.sample_time), 9)

    T, Y, M, ok, msgs = [], [], [], True, []
    for mode, ta, tb in ((0, 0.0, t_switch), (1, t_switch, cfg.duration)):
        # samples strictly before the switch belong to mode 0; the switch instant is mode 1's first
        te = t_out[(t_out >= ta) & (t_out < tb)] if mode == 0 else np.concatenate([[ta], t_out[t_out > ta]])
        sol = solve_ivp(rhs, (ta, tb), y0, method=cfg.method, t_eval=te, rtol=cfg.rtol, atol=cfg.atol,
                        max_step=cfg.max_step, args=(mode,), dense_output=True)
        ok &= bool(sol.success)
        msgs.append(sol.message)
        T.append(sol.t)
        Y.append(sol.y.T)
        M.append(np.full(sol.t.size, mode))
        if progress is not None:
            progress(mode, sol)
        if not sol.success:
            break
        y0 = sol.sol(tb)
    t = np.concatenate(T)
    Y = np.concatenate(Y)
    mode = np.concatenate(M)
    X = Y[:, :n]
    U = np.array([command(ti, xi, mi) if not lag else np.array([max(yi[n], cfg.dx_min), yi[n + 1]])
                  for ti, xi, mi, yi in zip(t, X, mode, Y)])
    D = np.array([demand(ti, xi, mi) for ti, xi, mi in zip(t, X, mode)])
    flow = [forces(xi, ui, p, coef, dyn) for xi, ui in zip(X, U)]
    aw = np.degrees([f["alpha_w"] for f in flow])
    alpha = np.degrees([f["alpha"] for f in flow])
    V = np.hypot(X[:, 0], X[:, 1])

    def var(x, units, long):
        return ("time", np.asarray(x, dtype=float), {"units": units, "long_name": long})

    ds = xr.Dataset(
        {
            "airspeed": var(V, "m s-1", "airspeed"),
            "V_ref": var(np.where(mode == 0, speed_reference(t, cfg), [hover_reference(ti)[0] for ti in t]), "m s-1",
                         "reference airspeed of the controller in force"),
            "u": var(X[:, 0], "m s-1", "body-axis velocity u"),
            "w": var(X[:, 1], "m s-1", "body-axis velocity w"),
            "q": var(np.degrees(X[:, 2]), "degree s-1", "pitch rate"),
            "theta": var(np.degrees(X[:, 3]), "degree", "pitch angle"),
            "alpha": var(alpha, "degree", "angle of attack of the thrust line"),
            "alpha_w": var(aw, "degree", "effective wing angle of attack"),
            "altitude": var(-(X[:, 4] - X[0, 4]), "m", "altitude change from the start (up positive)"),
            "delta_m": var(np.degrees(U[:, 1]), "degree", "elevon deflection applied"),
            "delta_m_demand": var(np.degrees(D[:, 1]), "degree", "elevon deflection the controller demands (before the limit)"),
            "thrust": var([f["T"] for f in flow], "N", "thrust applied"),
            "delta_x": var(U[:, 0], {"power": "W", "throttle": "1"}.get(dyn.thrust_input, "N"),
                           f"command delta_x applied ({dyn.thrust_input})"),
            "controller_mode": ("time", mode.astype(np.int32), {"units": "1", "long_name": "controller in force: 0 gain-scheduled LQR, 1 hover LQR",
                                                             "flag_values": "0 1", "flag_meanings": "gain_scheduled_lqr hover_lqr"}),
        },
        coords={"time": ("time", t, {"units": "s", "long_name": "time"})},
    )
    ds.attrs.update({
        "switch_time": float(t_switch), "airspeed_at_switch": float(V[mode == 1][0]) if np.any(mode == 1) else float("nan"), "V_switch": cfg.V_switch, "V_start": cfg.V_start, "V_hover": V_hover,
        "integrator": f"scipy.integrate.solve_ivp method={cfg.method} rtol={cfg.rtol} atol={cfg.atol} max_step={cfg.max_step}",
        "success": int(ok), "solver_messages": " | ".join(msgs),
        "actuator_tau": cfg.actuator_tau, "noise_seed": cfg.noise_seed,
        "noise_std": str(dict(sorted(cfg.noise_std.items()))),
        "handover": cfg.handover, "handover_window": float(cfg.handover_window),
        "command_limits": f"{cfg.dx_min:.6g} {cfg.dx_max:.6g}", "thrust_input": dyn.thrust_input, "elevon_limit_deg": float(np.degrees(cfg.elevon_limit)),
    })
    ds.attrs.update(transition_metrics(ds))
    return ds


def _longest_run(mask, dt):
    """Longest run of consecutive True samples, in s (run length times the sample step)."""
    best = run = 0
    for m in mask:
        run = run + 1 if m else 0
        best = max(best, run)
    return float(best * dt)


def transition_metrics(ds: xr.Dataset) -> dict:
    """Features of a transition (sim_transition.nc contract): peak |q| after the switch (deg s-1), the
    longest elevon saturation after the switch and over the whole run, the total saturated time (s;
    saturated = the demanded elevon beyond the limit), max alpha_w over the run (deg)."""
    t = ds["time"].values
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    after = ds["controller_mode"].values == 1
    lim = float(ds.attrs["elevon_limit_deg"])
    dem = ds["delta_m_demand"].values if "delta_m_demand" in ds else ds["delta_m"].values
    sat = np.abs(dem) >= lim * (1 - 1e-9)
    q = np.abs(ds["q"].values)
    return {
        "switch_peak_q_deg_s": float(q[after].max()) if after.any() else float("nan"),
        "switch_elevon_saturation_s": _longest_run(sat[after], dt) if after.any() else float("nan"),
        "elevon_saturation_longest_s": _longest_run(sat, dt),
        "elevon_saturation_s": float(sat.sum() * dt),
        "alpha_w_max_deg": float(np.nanmax(ds["alpha_w"].values)),
    }
