"""Propagation of the uncertain inputs through the Vertigo study, vectorised over samples.

For every sample of the inputs (vtolstudy.vertigo.uncertainty): the trim sweep
(vtolstudy.vertigo.batch), the linearization at every converged point (complex-step
derivatives of vtolstudy.vertigo.dynamics.state_derivative on arrays of all samples and
speeds at once, the scalar model's own function), the open-loop modes and the LQR
closed-loop poles (vtolstudy.linear.batch). The reproduced value of each claim per sample
is in vtolstudy.vertigo.uq_claims (the claims' extractors on per-sample pseudo-artifacts,
:func:`pseudo_artifacts`, and their vectorised equivalents).
With thrust_input = "power" the A, B of the power command follow from those of the thrust
command by the chain rule through the implicit thrust T(u, w, P) of T (u + w_i(T)) = eta P
(vtolstudy.vertigo.dynamics.thrust_of), its derivatives by complex steps on arrays.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import xarray as xr

from vtolstudy.linear.batch import lqr_batch, sorted_eigvals

from .aero import WingCoefficients
from .batch import OPTIONS, PHYSICAL, BatchParams, sweep_batch
from .dynamics import _atan2_cs, _power_residual, state_derivative
from .trim import electrical_power, normal_force_of

COEFFS = ("Kp", "Kv", "CD0", "Ki", "xp", "xe", "chord", "CL_dm", "Cm_dm")
DYNAMIC = ("Iy", "Cm_q")
#: every parameter an input may name
PARAMETERS = PHYSICAL + COEFFS + DYNAMIC
#: UDUNITS unit of every parameter (the config's units, vtolstudy.configcheck.units.UNITS)
PARAMETER_UNITS = {"mass": "kg", "g": "m s-2", "rho": "kg m-3", "prop_diameter": "m", "ref_length": "m", "x_cg": "m",
                   "x_prop": "m", "k_N": "1", "eta": "1", "Kp": "rad-1", "Kv": "rad-1", "CD0": "1", "Ki": "1",
                   "xp": "1", "xe": "1", "chord": "m", "CL_dm": "rad-1", "Cm_dm": "rad-1", "Iy": "kg m2",
                   "Cm_q": "rad-1", "kv": "rad s-1 V-1", "motor_resistance": "ohm", "motor_no_load_current": "A"}
#: per-sample motor constants a ``values`` dict may carry (the K_v re-solve; issue 29) -> DCMotor field
MOTOR_INPUTS = {"kv": "kv", "motor_resistance": "resistance", "motor_no_load_current": "no_load_current"}
TRIM_VARS = ("alpha", "alpha_w", "delta_m", "thrust", "power", "V_R", "N_p")
@dataclass(frozen=True)
class BatchDynamics:
    """DynamicParams with array fields (pitch inertia Iy kg m2, damping Cm_q per rad)."""

    Iy: np.ndarray
    Cm_q: np.ndarray
    thrust_input: str = "thrust"


def models(values: dict, nominal: dict, n: int, lift_law: str, model: dict | None = None, thrust_input="thrust",
           propulsion: dict | None = None):
    """(BatchParams, WingCoefficients, BatchDynamics) of n samples: ``values`` {name: (n,)} over
    the ``nominal`` {name: float} of every name in PARAMETERS; ``model``: the model options
    {normal_force_law, hub_pitch_rate, elevon_lift} (vtolstudy.vertigo.params.MODEL_OPTIONS);
    ``propulsion``: the propeller model {power_model, propeller, motor} (vtolstudy.vertigo.params
    .propulsion_fields_from_artifact; None: the actuator disk)."""
    from .params import MODEL_OPTIONS
    model = dict(model or {})
    unknown = sorted(set(model) - set(MODEL_OPTIONS))
    if unknown:
        raise ValueError(f"model options {unknown} are not known; allowed: {', '.join(MODEL_OPTIONS)}")
    opts = {field: model.get(key, default) for key, (field, default) in MODEL_OPTIONS.items()}
    missing = [k for k in PARAMETERS if k not in nominal]
    if missing:
        raise ValueError(f"nominal values missing for {missing}")
    full = {k: np.broadcast_to(np.asarray(values.get(k, nominal[k]), dtype=float), (n,)).copy() for k in PARAMETERS}
    propulsion = dict(propulsion or {})
    motor_vals = {field: np.broadcast_to(np.asarray(values[k], dtype=float), (n,)).copy()
                  for k, field in MOTOR_INPUTS.items() if k in values}
    if motor_vals:
        if propulsion.get("motor") is None:
            raise ValueError(f"inputs {sorted(motor_vals)} are motor constants: they need propeller_model blade_element")
        from dataclasses import replace
        propulsion["motor"] = replace(propulsion["motor"], **motor_vals)
    p = BatchParams(**{k: full[k] for k in PHYSICAL}, lift_law=lift_law, **opts, **propulsion)
    c = WingCoefficients(**{k: full[k] for k in COEFFS})
    if np.any(full["Iy"] <= 0):
        raise ValueError("pitch inertia Iy must be > 0 kg m2 in every sample; the law of "
                         "vertigo.uncertainty.inputs.Iy gives a value <= 0")
    if thrust_input not in ("thrust", "power", "throttle"):
        raise ValueError(f"vertigo.dynamics.thrust_input '{thrust_input}' is not known; allowed: thrust, power, throttle")
    if thrust_input == "throttle" and p.power_model != "blade_element":
        raise ValueError("thrust_input throttle needs vertigo.propulsion.propeller_model: blade_element")
    return p, c, BatchDynamics(full["Iy"], full["Cm_q"], thrust_input)


def linearize_batch(x0, u0, p, c, dyn, h=1e-30, be_state=None):
    """A (N, 5, 5), B (N, 5, 2) by complex steps; x0 (5, N), u0 (2, N) = (thrust N, elevon rad) at the
    trim, parameters of shape (N,). With dyn.thrust_input = "power" the returned A, B are those of the
    power command (W): A_P = A_T + B_T[:, 0] dT/dx, B_P[:, 0] = B_T[:, 0] dT/dP, with T(u, w, P) the
    implicit thrust of T (u + w_i(T)) = eta P (derivatives by complex steps on arrays)."""
    A, B = _linearize_thrust(x0, u0, p, c, BatchDynamics(dyn.Iy, dyn.Cm_q, "thrust"), h)
    if dyn.thrust_input == "thrust":
        return A, B
    if dyn.thrust_input == "throttle":
        return _throttle_chain(A, B, x0, u0, p, h, be_state)
    T = u0[0]
    u, w = x0[0], x0[1]

    def g(Tc, uc, wc):
        V = np.sqrt(uc**2 + wc**2)
        alpha = _atan2_cs(wc, uc) if np.iscomplexobj(V) else np.arctan2(wc, uc)
        return _power_residual(Tc, uc, V, alpha, 0.0, p)  # T (u + w_i(T)); the eta P term is constant

    gT = np.imag(g(T + 1j * h * T, u + 0j, w + 0j)) / (h * T)
    gu = np.imag(g(T + 0j, u + 1j * h, w + 0j)) / h
    gw = np.imag(g(T + 0j, u + 0j, w + 1j * h)) / h
    dTdx = np.zeros((T.size, 5))
    dTdx[:, 0], dTdx[:, 1] = -gu / gT, -gw / gT
    bT = B[:, :, 0].copy()
    A = A + bT[:, :, None] * dTdx[:, None, :]
    B = B.copy()
    B[:, :, 0] = bT * (np.asarray(p.eta) / gT)[:, None]
    return A, B


def _throttle_residual_batch(T, om, u, w, thr, p):
    """(2, N): thrust balance and motor-propeller torque balance of the blade-element propeller and DC
    motors (vtolstudy.vertigo.bladeelement._throttle_residual) on arrays, complex-safe in every argument;
    the axial and in-plane freestream components are the body u, w, the inflow McCormick's of T."""
    from .bladeelement import element_loads
    from .dynamics import _induced_ratio_cs

    V = np.sqrt(u**2 + w**2)
    alpha = _atan2_cs(w, u) if np.iscomplexobj(V) else np.arctan2(w, u)
    w0 = np.sqrt(T / (2 * p.rho * p.disk_area))
    wi = w0 * _induced_ratio_cs(V / w0, alpha)
    Tb, Q, _ = element_loads(p.propeller, om, u, w, wi, p.rho)
    m = p.motor
    I = (thr * m.voltage - om / m.kv) / m.resistance
    return np.stack([Tb - T, Q / m.n_motors - (I - m.no_load_current) / m.kv])


def _throttle_chain(A, B, x0, u0, p, h, be_state=None):
    """A, B of the throttle command from those of the thrust command: the thrust T(u, w, throttle) of
    the steady motor-propeller pair is implicit in G(T, Omega; u, w, throttle) = 0
    (:func:`_throttle_residual_batch`); dT/d(u, w, throttle) = -[G_y^-1 G_p]_T with y = (T, Omega),
    every partial by a complex step on arrays (issue 29: the batched trim carries the propeller)."""
    from .bladeelement import electrical_power_be

    T, u, w = (np.asarray(a, dtype=float) for a in (u0[0], x0[0], x0[1]))
    V = np.sqrt(u**2 + w**2)
    alpha = np.arctan2(w, u)
    from .dynamics import _induced_ratio_cs
    w0 = np.sqrt(T / (2 * p.rho * p.disk_area))
    wi = w0 * _induced_ratio_cs(V / w0, alpha)
    if be_state is None:
        st = electrical_power_be(p.propeller, p.motor, T, V, alpha, wi, p.rho)
        om, thr = np.real(st["omega"]), np.real(st["throttle"])
    else:   # the operating points already solved by the caller (propagate: one rotor-speed solve per point)
        om, thr = (np.asarray(be_state[k], dtype=float) for k in ("omega", "throttle"))
    args = [T, om, u, w, thr]
    cols = []
    for j in range(4):
        a = [x.astype(complex) for x in args]
        step = h * np.maximum(np.abs(args[j]), 1.0)
        a[j] = a[j] + 1j * step
        cols.append(np.imag(_throttle_residual_batch(*a, p)) / step)   # (2, N)
    # the throttle enters the motor's current only, I = (thr U_bat - Omega/K_v)/R: dG/dthr in closed form
    # (G = (T_b - T, Q/n - (I - I_0)/K_v)), no element evaluation
    m = p.motor
    cols.append(np.stack([np.zeros_like(T), -np.broadcast_to(m.voltage / (m.resistance * m.kv), T.shape)]))
    Gy = np.stack([cols[0], cols[1]], axis=-1).transpose(1, 0, 2)   # (N, 2, 2)
    Gp = np.stack([cols[2], cols[3], cols[4]], axis=-1).transpose(1, 0, 2)   # (N, 2, 3)
    dy = -np.linalg.solve(Gy, Gp)   # (N, 2, 3): d(T, Omega)/d(u, w, throttle)
    dT = dy[:, 0, :]
    bT = B[:, :, 0].copy()
    A = A.copy()
    A[:, :, 0] += bT * dT[:, 0:1]
    A[:, :, 1] += bT * dT[:, 1:2]
    B = B.copy()
    B[:, :, 0] = bT * dT[:, 2:3]
    return A, B


def _linearize_thrust(x0, u0, p, c, dyn, h):
    N = x0.shape[1]
    A = np.empty((N, 5, 5))
    B = np.empty((N, 5, 2))
    for j in range(7):
        x = x0.astype(complex)
        u = u0.astype(complex)
        if j < 5:
            x[j] += 1j * h
        else:
            u[j - 5] += 1j * h
        d = np.imag(state_derivative(x, u, p, c, dyn)) / h
        (A if j < 5 else B)[:, :, j if j < 5 else j - 5] = d.T
    return A, B


def _tile(obj, cls, names, nV):
    opts = {k: getattr(obj, k) for k in OPTIONS} if cls is BatchParams else {}
    if cls is BatchParams:
        from .bladeelement import motor_tile
        opts["motor"] = motor_tile(obj.motor, nV)
    return cls(**{k: np.tile(np.asarray(getattr(obj, k)), nV) for k in names}, **opts)


def propagate(values: dict, nominal: dict, V_grid, Q, R, lift_law="linear", tol=1e-10, max_iter=50,
              model: dict | None = None, thrust_input: str = "thrust", sweep: dict | None = None,
              propulsion: dict | None = None, tunnel: dict | None = None) -> xr.Dataset:
    """Trim, linearization, modes and LQR closed loops of every sample.

    values: {input name: (n,)} drawn inputs; nominal: {parameter: float} for the rest.
    V_grid: (n_V,) m s-1. Q (5, 5), R (2, 2): LQR weights in linear.nc's state/input order (delta_x in
    the unit of ``thrust_input``: N or W). model: the model options (see :func:`models`).
    Returns a Dataset over (sample, V[, mode]) with the inputs drawn (``input_<name>``), the
    trim variables (degrees, N, W, m s-1), residual, converged, open-loop and closed-loop
    eigenvalues, lqr_ok; a failed point is NaN and flagged, never dropped.
    sweep: the batched trim sweep of exactly these parameters when it is already solved (the
    calibration-consistent re-solve of vtolstudy.vertigo.recalibrate ends with it), else solved here.
    tunnel: {"V": (n_T,) m s-1, "delta_m": rad} adds the wind-tunnel condition of every sample (sec. 3.0,
    vtolstudy.vertigo.tunnel; issue 29 item 3) over its own grid ``V_tunnel`` (the trim grid continued
    beyond its end, for the power limit): tunnel_converged, tunnel_alpha (degree), tunnel_thrust (N),
    tunnel_power (W) and, with the blade-element propeller, tunnel_throttle (1).
    """
    V_grid = np.asarray(V_grid, dtype=float)
    n = int(np.size(next(iter(values.values())))) if values else 1
    p, c, dyn = models(values, nominal, n, lift_law, model, thrust_input, propulsion)
    sw = sweep if sweep is not None else sweep_batch(V_grid, p, c, n, tol, max_iter)
    nV = V_grid.size
    Z = sw["Z"]  # (nV, 10, n)
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = (Z[:, k, :] for k in range(10))
    Vm = V_grid[:, None] * np.ones((1, n))
    conv = sw["converged"]
    # linearise every converged (V, sample) at once, flattened V-major
    pt, ct = _tile(p, BatchParams, PHYSICAL, nV), _tile(c, WingCoefficients, COEFFS, nV)
    dt = BatchDynamics(np.tile(dyn.Iy, nV), np.tile(dyn.Cm_q, nV), dyn.thrust_input)
    flat = conv.ravel()
    idx = np.flatnonzero(flat)
    A = np.full((nV * n, 5, 5), np.nan)
    B = np.full((nV * n, 5, 2), np.nan)
    power, be = _power(T, w, Vm, a, p)   # the blade-element operating points once (power and the throttle chain)
    if idx.size:
        Vf, af, Tf, dmf = Vm.ravel()[idx], a.ravel()[idx], T.ravel()[idx], dm.ravel()[idx]
        x0 = np.stack([Vf * np.cos(af), Vf * np.sin(af), 0 * Vf, af, 0 * Vf])
        u0 = np.stack([Tf, dmf])
        st = None if be is None else {k: be[k].ravel()[idx] for k in ("omega", "throttle")}
        A[idx], B[idx] = linearize_batch(x0, u0, pt.take(idx), _take(ct, idx),
                                         BatchDynamics(dt.Iy[idx], dt.Cm_q[idx], dyn.thrust_input), be_state=st)
    # a converged point whose linearization is not finite is flagged (linear_ok False), never dropped
    lin_ok = flat & np.all(np.isfinite(A), axis=(1, 2)) & np.all(np.isfinite(B), axis=(1, 2))
    A[~lin_ok], B[~lin_ok] = np.nan, np.nan
    good = np.flatnonzero(lin_ok)
    ol = np.full((nV * n, 5), np.nan + 1j * np.nan)
    if good.size:
        ol[good] = sorted_eigvals(A[good])
    K, _, cl, lqr_ok = lqr_batch(A, B, Q, R)
    shape = (nV, n)
    sv = ("sample", "V")
    deg = np.degrees

    def var(x, units, long, dims=sv):
        x = np.asarray(x)
        if x.ndim >= 2 and x.shape[:2] == shape:
            x = np.swapaxes(x, 0, 1)
        return (dims, x, {"units": units, "long_name": long})

    ds = xr.Dataset(
        {
            "alpha": var(deg(a), "degree", "trim angle of attack"),
            "alpha_w": var(deg(aw), "degree", "trim effective wing angle of attack"),
            "delta_m": var(deg(dm), "degree", "trim elevon deflection"),
            "thrust": var(T, "N", "trim thrust"),
            "power": var(power, "W", "trim electrical power"),
            "V_R": var(VR, "m s-1", "slipstream velocity"),
            "N_p": var(normal_force_of(T, w, Vm, a, _row(p)), "N", "propeller normal force"),
            "residual": var(sw["residual"], "1", "2-norm of the Fig. 19 residual vector"),
            "converged": var(conv, "1", "trim point converged (residual <= tol, physical root)"),
            "iterations": var(sw["iterations"], "1", "Newton iterations (all attempts)"),
            "eig_real": var(ol.real.reshape(nV, n, 5), "rad s-1", "open-loop eigenvalue, real part", sv + ("mode",)),
            "eig_imag": var(ol.imag.reshape(nV, n, 5), "rad s-1", "open-loop eigenvalue, imaginary part", sv + ("mode",)),
            "cl_eig_real": var(cl.real.reshape(nV, n, 5), "rad s-1", "LQR closed-loop eigenvalue, real part", sv + ("mode",)),
            "cl_eig_imag": var(cl.imag.reshape(nV, n, 5), "rad s-1", "LQR closed-loop eigenvalue, imaginary part", sv + ("mode",)),
            "lqr_ok": var(lqr_ok.reshape(nV, n), "1", "Riccati equation solved (stable invariant subspace found)"),
            "linear_ok": var(lin_ok.reshape(nV, n), "1", "converged point with a finite linearization"),
        },
        coords={"V": ("V", V_grid, {"units": "m s-1", "long_name": "airspeed"}),
                "mode": ("mode", np.arange(5), {"units": "1", "long_name": "eigenvalue index (sorted by real part)"})},
    )
    for k in PARAMETERS + tuple(MOTOR_INPUTS):
        if k in values:
            ds[f"input_{k}"] = ("sample", np.asarray(values[k], dtype=float), {"units": PARAMETER_UNITS[k], "long_name": f"value of {k} in the sample (drawn, or re-solved: see solved)"})
    for name in ("mass", "g"):
        ds.attrs[name] = float(nominal[name])
    ds.attrs["lift_law"] = lift_law
    ds.attrs["thrust_input"] = thrust_input
    ds.attrs["model_options"] = json.dumps(dict(sorted((model or {}).items())), sort_keys=True, default=str)
    if tunnel is not None:
        ds = ds.merge(tunnel_batch(p, c, tunnel["V"], n, float(tunnel["delta_m"]), tol, max_iter))
    return ds


def tunnel_batch(p: BatchParams, c: WingCoefficients, V_grid, n: int, delta_m: float, tol=1e-10, max_iter=50) -> xr.Dataset:
    """The wind-tunnel condition of n samples over V_grid (m s-1, increasing) with the elevon fixed at
    delta_m (rad): vtolstudy.vertigo.batch.sweep_batch in its tunnel mode (residuals 1, 2 in T, alpha;
    the moment left unbalanced, as vtolstudy.vertigo.tunnel), the electrical power and, for the
    blade-element propeller, the motors' throttle of every point. Dataset over (sample, V_tunnel)."""
    V_grid = np.asarray(V_grid, dtype=float)
    sw = sweep_batch(V_grid, p, c, n, tol, max_iter, delta_m=delta_m)
    Z, conv = sw["Z"], sw["converged"]
    T, a, w = Z[:, 0, :], Z[:, 1, :], Z[:, 4, :]
    Vm = V_grid[:, None] * np.ones((1, n))
    power, be = _power(np.where(conv, T, np.nan), w, Vm, a, p)
    dims = ("sample", "V_tunnel")
    out = {"tunnel_converged": (dims, conv.T, {"units": "1", "long_name": "wind-tunnel point converged (forces balanced, flaps fixed)"}),
           "tunnel_alpha": (dims, np.degrees(np.where(conv, a, np.nan)).T, {"units": "degree", "long_name": "wind-tunnel angle of attack"}),
           "tunnel_thrust": (dims, np.where(conv, T, np.nan).T, {"units": "N", "long_name": "wind-tunnel thrust"}),
           "tunnel_power": (dims, np.where(conv, power, np.nan).T, {"units": "W", "long_name": "wind-tunnel electrical power"})}
    if be is not None:
        out["tunnel_throttle"] = (dims, np.where(conv, be["throttle"], np.nan).T, {
            "units": "1", "long_name": "motor throttle the wind-tunnel point needs (> 1: beyond the power limit)"})
    return xr.Dataset(out, coords={"V_tunnel": ("V_tunnel", V_grid, {"units": "m s-1", "long_name": "airspeed of the wind-tunnel sweep"})},
                      attrs={"tunnel_delta_m_deg": float(np.degrees(delta_m))})


def _power(T, w, Vm, a, p: BatchParams):
    """(power, state): the electrical power (W) of the trim points (n_V, n), the actuator disk's
    T (V cos a + w)/eta (state None), or the blade-element propeller and DC motors
    (vtolstudy.vertigo.bladeelement.electrical_power_be on the arrays; issue 29; state: its dict of
    (n_V, n) real arrays, omega and throttle among them); NaN where the trim failed."""
    if p.power_model != "blade_element":
        return electrical_power(T, w, Vm, a, np.asarray(p.eta)[None, :]), None
    from .bladeelement import electrical_power_be
    ok = np.isfinite(T) & np.isfinite(w) & (T > 0) & (w > 0)
    with np.errstate(all="ignore"):
        st = electrical_power_be(p.propeller, p.motor, np.where(ok, T, 1.0), Vm, np.where(ok, a, 1.0),
                                 np.where(ok, w, 1.0), np.asarray(p.rho)[None, :])
    st = {k: np.where(ok, np.real(v), np.nan) for k, v in st.items()}
    return st["P_el"], st


def _row(p: BatchParams) -> BatchParams:
    """The parameters as rows (1, n), to broadcast against (n_V, n) arrays."""
    return BatchParams(**{k: np.asarray(getattr(p, k))[None, :] for k in PHYSICAL},
                       **{k: getattr(p, k) for k in OPTIONS})


def _take(c: WingCoefficients, idx):
    return WingCoefficients(**{k: np.asarray(getattr(c, k))[idx] for k in COEFFS})


def pseudo_artifacts(ds: xr.Dataset, j: int) -> dict:
    """The artifacts {"vertigo/trim", "vertigo/modes", "vertigo/lqr"} of sample j, as the extractors read them."""
    s = ds.isel(sample=j)
    mass = float(s["input_mass"]) if "input_mass" in s else ds.attrs["mass"]
    g = float(s["input_g"]) if "input_g" in s else ds.attrs["g"]
    trim = s[list(TRIM_VARS) + ["converged", "residual"]]
    trim.attrs.update({"mass": mass, "g": g})
    modes = s[["eig_real", "eig_imag"]]
    lqr = s[["cl_eig_real", "cl_eig_imag"]]
    return {"vertigo/trim": trim, "vertigo/modes": modes, "vertigo/lqr": lqr}
