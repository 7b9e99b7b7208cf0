"""The fixed-pitch blade-element propeller and the DC motor at constant voltage (issue 19)."""
import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from vtolstudy.vertigo.bladeelement import (
    RPM, BladeElementPropeller, DCMotor, electrical_power_be, element_loads, figure_of_merit, loads_at_thrust,
    motor_state, operating_point, power_outputs, throttle_operating_point, thrust_of_throttle,
)
from vtolstudy.vertigo.identify import fit_motor_kv
from vtolstudy.vertigo.powerlimit import continue_to_limit, limit_variables
from vtolstudy.vertigo.propeller import induced_velocity
from vtolstudy.vertigo.trim import propeller_normal_force, speed_grid, sweep, sweep_dataset
from vtolstudy.vertigo.tunnel import solve_tunnel_point, tunnel_dataset, tunnel_sweep

RHO = 1.225


def prop(**kw):
    base = dict(diameter=0.5, n_blades=4, chord_ratio=0.08, pitch_ratio=0.5, cl0=0.3, cl_alpha=5.5, cd0=0.02,
                cd2=0.02, root_cutout=0.15)
    return BladeElementPropeller(**{**base, **kw})


MOTOR = DCMotor(kv=45.0, resistance=0.12, no_load_current=0.6, voltage=11.1, n_motors=2)


def be_params(params, **kw):
    return replace(params, power_model="blade_element", propeller=prop(**kw), motor=MOTOR)


def test_static_power_without_profile_drag_is_the_momentum_power():
    """Uniform inflow, c_d = 0: at hover every element's torque power is its thrust times the inflow,
    so P = T w exactly (figure of merit 1) and w is momentum theory's sqrt(T / 2 rho A)."""
    pr = prop(cd0=0.0, cd2=0.0)
    op = operating_point(pr, 300.0, 0.0, math.pi / 2, RHO)
    assert op["T"] > 5
    assert op["w"] == pytest.approx(math.sqrt(op["T"] / (2 * RHO * pr.disk_area)), rel=1e-12)
    assert figure_of_merit(op["T"], op["P_shaft"], RHO, pr.disk_area) == pytest.approx(1.0, abs=1e-10)


def test_static_profile_power_and_figure_of_merit():
    """With a constant c_d0 the extra static power is the profile power sigma c_d0 / 8 rho A (Omega R)^3
    (1 - x_0^4) of small inflow angles (x_0 the root cut-out): FM = T w / (T w + P0)."""
    pr = prop(cd0=0.02, cd2=0.0, pitch_ratio=0.3, cl0=0.0)  # small inflow angles: U ~ Omega r
    om = 600.0
    op = operating_point(pr, om, 0.0, math.pi / 2, RHO)
    P0 = pr.solidity * pr.cd0 / 8 * RHO * pr.disk_area * (om * pr.radius) ** 3 * (1 - pr.root_cutout**4)
    P_ideal = op["T"] * op["w"]
    assert op["P_shaft"] - P_ideal == pytest.approx(P0, rel=0.03)
    fm = figure_of_merit(op["T"], op["P_shaft"], RHO, pr.disk_area)
    assert fm == pytest.approx(P_ideal / (P_ideal + P0), rel=0.01) and 0.5 < fm < 1


def test_zero_thrust_advance_ratio_of_a_flat_blade():
    """A flat (c_l0 = 0), drag-free blade of helical pitch P meets the flow at zero angle everywhere
    when V / Omega = P / 2 pi: no thrust at the advance ratio J = V / (n D) = P / D, thrust below it."""
    pr = prop(cl0=0.0, cd0=0.0, cd2=0.0, pitch_ratio=0.6)
    om = 400.0
    n = om / (2 * math.pi)
    J0 = pr.pitch_ratio
    T0 = float(element_loads(pr, om, J0 * n * pr.diameter, 0.0, 0.0, RHO)[0])
    assert abs(T0) < 1e-10
    assert float(element_loads(pr, om, 0.9 * J0 * n * pr.diameter, 0.0, 0.0, RHO)[0]) > 0
    assert float(element_loads(pr, om, 1.1 * J0 * n * pr.diameter, 0.0, 0.0, RHO)[0]) < 0
    # beyond it the propeller windmills: no self-consistent positive thrust
    assert math.isnan(operating_point(pr, om, 1.1 * J0 * n * pr.diameter, 0.0, RHO)["T"])


def test_rotor_speed_inverts_the_element_thrust_and_h_force_sign():
    pr = prop()
    V, a, T = 10.0, math.radians(20), 5.0
    w = float(induced_velocity(T, V, a, RHO, pr.disk_area))
    ld = loads_at_thrust(pr, T, V * math.cos(a), V * math.sin(a), w, RHO)
    assert float(element_loads(pr, ld["omega"], V * math.cos(a), V * math.sin(a), w, RHO)[0]) == pytest.approx(T, rel=1e-11)
    assert float(ld["H"]) > 0                                     # a drag along the in-plane flow
    assert float(loads_at_thrust(pr, T, V * math.cos(a), -V * math.sin(a), w, RHO)["H"]) == pytest.approx(-float(ld["H"]))
    assert float(loads_at_thrust(pr, T, V, 0.0, w, RHO)["H"]) == pytest.approx(0.0, abs=1e-12)  # axial: none
    # the blade-element N_p law with k = 1 is the elements' own H-force
    assert float(propeller_normal_force(T, w, V, a, 1.0, "blade_element", RHO, pr.disk_area, prop=pr)) == pytest.approx(float(ld["H"]))


def test_motor_closed_forms():
    om, Q = 300.0, 0.5
    ms = motor_state(MOTOR, om, Q)
    I = Q / 2 * MOTOR.kv + MOTOR.no_load_current
    U = om / MOTOR.kv + I * MOTOR.resistance
    assert ms["I"] == pytest.approx(I) and ms["throttle"] == pytest.approx(U / 11.1)
    assert ms["P_el"] == pytest.approx(2 * U * I)
    assert ms["P_el"] - Q * om == pytest.approx(2 * (I**2 * MOTOR.resistance + om / MOTOR.kv * MOTOR.no_load_current))


def test_throttle_operating_point_balances_motor_and_propeller():
    pr = prop()
    op = throttle_operating_point(pr, MOTOR, 0.7, 5.0, math.radians(30), RHO)
    st_ = electrical_power_be(pr, MOTOR, op["T"], 5.0, math.radians(30), op["w"], RHO)
    assert float(st_["throttle"]) == pytest.approx(0.7, rel=1e-8)
    assert float(st_["P_el"]) == pytest.approx(op["P_el"], rel=1e-8)
    # the complex-safe Newton of the dynamics gives the same point
    V, a = 5.0, math.radians(30)
    ind = lambda T: induced_velocity(T, V, a, RHO, pr.disk_area)
    T, om = thrust_of_throttle(pr, MOTOR, 0.7, V * math.cos(a), V * math.sin(a), RHO, ind, induced_complex_safe=False)
    assert T == pytest.approx(op["T"], rel=1e-8) and om == pytest.approx(op["omega"], rel=1e-8)
    # the complex-step Jacobian (the dynamics' complex-safe induced velocity) converges to the same point
    from vtolstudy.vertigo.dynamics import _induced_ratio_cs

    def ind_cs(T):
        w0 = np.sqrt(T / (2 * RHO * pr.disk_area))
        return w0 * _induced_ratio_cs(V / w0, a)

    T2, om2 = thrust_of_throttle(pr, MOTOR, 0.7, V * math.cos(a), V * math.sin(a), RHO, ind_cs)
    assert T2 == pytest.approx(op["T"], rel=1e-8) and om2 == pytest.approx(op["omega"], rel=1e-8)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(pitch=st.floats(0.35, 0.8), cd0=st.floats(0.01, 0.04), throttle=st.floats(0.5, 0.95),
       J1=st.floats(0.25, 0.6), dJ=st.floats(0.02, 0.2))
def test_fixed_throttle_unloads_with_advance_ratio(pitch, cd0, throttle, J1, dJ):
    """Property: at a fixed throttle on a constant-voltage motor the fixed-pitch propeller unloads as the
    axial advance ratio grows (rpm up, thrust and electrical power down): the motor is not a power source.
    Checked from J = J1 to J1 + dJ (J = V/(n D) with the static rotor speed n), J1 >= 0.25, while thrust stays
    positive. (Near the static point, J < 0.2, a high-pitch propeller's torque first rises a little with J in
    this model: hypothesis found pitch 0.75 at J 0.06-0.19, so the property starts beyond it.)"""
    pr = prop(pitch_ratio=pitch, cd0=cd0)
    op0 = throttle_operating_point(pr, MOTOR, throttle, 1e-3, 0.0, RHO)
    n0 = op0["omega"] / (2 * math.pi)
    V1, V2 = J1 * n0 * pr.diameter, (J1 + dJ) * n0 * pr.diameter
    a, b = (throttle_operating_point(pr, MOTOR, throttle, V, 0.0, RHO) for V in (V1, V2))
    if not (math.isfinite(a["T"]) and math.isfinite(b["T"])):
        return
    assert b["omega"] > a["omega"] and b["T"] < a["T"] and b["P_el"] < a["P_el"]


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(pitch=st.floats(0.35, 0.8), cd0=st.floats(0.01, 0.04), T=st.floats(2.0, 20.0), V1=st.floats(0.0, 15.0),
       dV=st.floats(0.2, 5.0))
def test_power_at_fixed_thrust_rises_with_axial_speed(pitch, cd0, T, V1, dV):
    """Property: to hold a thrust in axial flight the fixed-pitch propeller needs more shaft power, and the
    motor more electrical power, as the speed (advance ratio) rises: T (V + w) grows since dw/dV > -1 and the
    elements turn faster."""
    pr = prop(pitch_ratio=pitch, cd0=cd0)
    out = []
    for V in (V1, V1 + dV):
        w = float(induced_velocity(T, V, 0.0, RHO, pr.disk_area))
        out.append(electrical_power_be(pr, MOTOR, T, V, 0.0, w, RHO))
    assert float(out[1]["P_shaft"]) > float(out[0]["P_shaft"])
    assert float(out[1]["P_el"]) > float(out[0]["P_el"])
    assert float(out[1]["omega"]) > float(out[0]["omega"])


def test_kv_recovered_from_synthetic_hover_power(params):
    """Synthetic data: the hover power of a known kv; the fit returns that kv, with the stderr sigma/|dP/dkv|."""
    p = be_params(params)
    T, a, V = 16.5, math.radians(88.0), 0.1
    w = float(induced_velocity(T, V, a, p.rho, p.disk_area))
    z = np.array([T, a, 0, 0, w, 0, 0, 0, 0, 0], dtype=float)
    for kv_true in (38.0, 52.0):
        P = float(electrical_power_be(p.propeller, replace(MOTOR, kv=kv_true), T, V, a, w, p.rho)["P_el"])
        fit = fit_motor_kv(P, 0.5, z, V, p, (10.0, 200.0))
        assert fit["value"] == pytest.approx(kv_true, rel=1e-8)
        assert fit["stderr"] == pytest.approx(0.5 / abs(fit["sensitivity"]))
        assert 0 < fit["throttle"] < 1
    with pytest.raises(ValueError, match="does not bracket"):
        fit_motor_kv(5000.0, 0.5, z, V, p, (10.0, 200.0))


def test_blade_element_sweep_flags_the_power_limit(params, coef):
    """The trim sweep with the blade-element power model: power, throttle and rpm per point; with a low
    battery voltage (8 V) the fast points need a throttle above 1 and are flagged power_limited, not dropped."""
    p = replace(be_params(params), motor=replace(MOTOR, voltage=8.0))
    grid = speed_grid(0.1, 17.0, 0.4)
    ds = sweep_dataset(sweep(grid, p, coef), p, coef)
    assert ds.sizes["V"] == grid.size and bool(ds["converged"].all())
    for v in ("throttle", "rpm", "torque", "shaft_power", "H_blade", "power_limited"):
        assert v in ds and "units" in ds[v].attrs
    thr = ds["throttle"].values
    assert np.all(ds["power_limited"].values == (thr > 1))
    assert ds["power_limited"].values.any() and not ds["power_limited"].values.all()
    P, _ = power_outputs(ds["thrust"].values, ds["w_induced"].values, ds["V"].values, np.radians(ds["alpha"].values), p)
    assert np.allclose(P, ds["power"].values)
    assert np.all(ds["power"].values > ds["shaft_power"].values)    # the motor loses power


def test_power_limit_continuation(params, coef):
    """The tunnel continuation finds the speed where the throttle reaches 1; the state there needs exactly 1."""
    p = be_params(params)
    pts = tunnel_sweep(speed_grid(0.1, 13.0, 0.5), p, coef)
    last = pts[-1]
    solve = lambda V, g: solve_tunnel_point(V, np.delete(g, 8), p, coef, 0.0)
    res = continue_to_limit(solve, last.V, last.z, p, 0.5, 40.0)
    Vl = res["V_limit"]
    assert 13.0 < Vl < 40.0
    at = solve(Vl, res_guess := last.z)
    assert at.converged
    thr = float(electrical_power_be(p.propeller, p.motor, at.z[0], Vl, at.z[1], at.z[4], p.rho)["throttle"])
    assert thr == pytest.approx(1.0, abs=1e-4)
    var = limit_variables(res, 0.5)
    assert var["V_max_powered"][1] == math.floor(Vl)
    ds = tunnel_dataset(pts, p, coef)
    assert ds.attrs["propeller_model"] == "blade_element" and not ds["power_limited"].values.any()
    # the actuator disk has no limit
    with pytest.raises(ValueError, match="blade_element"):
        continue_to_limit(solve, last.V, last.z, params, 0.5, 40.0)


def test_throttle_dynamics_linearization_and_the_command_bounds(params, coef):
    """The throttle input (dynamics): at a trim point the model is in equilibrium, the complex-step A, B
    (thrust derivatives with respect to airspeed and throttle through the rotor-speed solve) equal
    central differences, and the simulation's command bounds end at the power limit, throttle 1."""
    from vtolstudy.vertigo.dynamics import DynamicParams, linearize, linearize_fd, state_derivative, trim_state
    from vtolstudy.vertigo.simulate import command_bounds

    p = be_params(params)
    pt = sweep(np.array([0.1, 3.0, 7.0]), p, coef)[-1]
    dyn = DynamicParams(0.05, -1.0, "throttle")
    x0, u0 = trim_state(pt.V, pt.z[1], pt.z[0], pt.z[8], p, dyn)
    assert 0 < u0[0] < 1
    assert np.max(np.abs(state_derivative(x0, u0, p, coef, dyn))) < 1e-9
    A, B = linearize(x0, u0, p, coef, dyn)
    Af, Bf = linearize_fd(x0, u0, p, coef, dyn)
    assert np.allclose(A, Af, atol=1e-6) and np.allclose(B, Bf, atol=1e-5)
    assert B[0, 0] > 0                                  # more throttle, more thrust along the body x axis
    lo, hi = command_bounds(p, dyn, 0.5, 300.0)
    assert hi == 1.0 and 0 < lo < u0[0]


def test_propulsion_artifact_round_trip(params):
    """What identify_propulsion stores is what the later stages rebuild."""
    import xarray as xr

    from vtolstudy.vertigo.params import MOTOR_KEYS, PROPELLER_KEYS, propulsion_fields_from_artifact

    pr = prop()
    ds = xr.Dataset({"k_N": ((), 0.4), "eta": ((), 0.6), "prop_diameter": ((), pr.diameter)})
    for k in PROPELLER_KEYS:
        ds[f"prop_{k}"] = ((), float(getattr(pr, k)))
    for k in MOTOR_KEYS:
        ds[f"motor_{k}"] = ((), float(getattr(MOTOR, k)))
    ds.attrs["propeller_model"] = "blade_element"
    f = propulsion_fields_from_artifact(ds)
    assert f["power_model"] == "blade_element" and f["propeller"] == pr and f["motor"] == MOTOR
    assert propulsion_fields_from_artifact(xr.Dataset({"k_N": ((), 0.4)}))["propeller"] is None


def test_thrust_at_power_inverts_the_power_model():
    """Issue 29 item 4: the thrust a given electrical power buys is the inverse of the power model at
    the same V, alpha (the trim's inflow of that thrust), monotone in the power."""
    from vtolstudy.vertigo.bladeelement import thrust_at_power
    pr, V, a = prop(), 13.0, math.radians(18.0)
    T0 = 3.8
    w0 = float(induced_velocity(T0, V, a, RHO, pr.disk_area))
    P0 = float(electrical_power_be(pr, MOTOR, T0, V, a, w0, RHO)["P_el"])
    r = thrust_at_power(pr, MOTOR, P0, V, a, RHO)
    assert r["T"] == pytest.approx(T0, rel=1e-8)
    assert thrust_at_power(pr, MOTOR, 1.2 * P0, V, a, RHO)["T"] > T0
    with pytest.raises(ValueError, match="not reached"):
        thrust_at_power(pr, MOTOR, 1e5, V, a, RHO)


def test_batched_throttle_linearization_and_power_equal_the_scalar_model(params, coef):
    """Issue 29 item 1: the batched propagation carries the blade-element propeller: its A, B with the
    throttle command (implicit thrust of the motor-propeller pair, complex steps on arrays) and its
    electrical power equal the scalar dynamics' and power model's at every trim point."""
    from vtolstudy.vertigo.batch import BatchParams
    from vtolstudy.vertigo.dynamics import DynamicParams, linearize, trim_state
    from vtolstudy.vertigo.propagate import BatchDynamics, _power, linearize_batch

    p = be_params(params)
    pts = sweep(np.array([0.1, 4.0, 9.0, 13.0]), p, coef)
    dyn = DynamicParams(0.05, -0.5, "throttle")
    n = len(pts)
    pb = BatchParams.from_scalar(p, n)
    assert pb.power_model == "blade_element" and pb.propeller is p.propeller
    V = np.array([pt.V for pt in pts])
    a, T, dm = (np.array([pt.z[k] for pt in pts]) for k in (1, 0, 8))
    x0 = np.stack([V * np.cos(a), V * np.sin(a), 0 * a, a, 0 * a])
    A, B = linearize_batch(x0, np.stack([T, dm]), pb, coef, BatchDynamics(np.full(n, 0.05), np.full(n, -0.5), "throttle"))
    for k, pt in enumerate(pts):
        xs, us = trim_state(pt.V, pt.z[1], pt.z[0], pt.z[8], p, dyn)
        As, Bs = linearize(xs, us, p, coef, dyn)
        np.testing.assert_allclose(A[k], As, rtol=1e-6, atol=1e-8)
        np.testing.assert_allclose(B[k], Bs, rtol=1e-6, atol=1e-8)
    w = np.array([pt.z[4] for pt in pts])
    P_scalar, _ = power_outputs(T, w, V, a, p)
    np.testing.assert_allclose(_power(T[:, None], w[:, None], V[:, None], a[:, None], BatchParams.from_scalar(p, 1))[0][:, 0],
                               P_scalar, rtol=1e-10)


def test_batched_kv_re_solve_equals_the_identification(params):
    """Issue 29 item 3: K_v re-solved per sample to a drawn hover power (closed-form cubic on arrays, with
    per-sample R and I_0) equals the identification's root (fit_motor_kv, brentq on the rising branch)."""
    from vtolstudy.vertigo.bladeelement import loads_at_thrust
    from vtolstudy.vertigo.recalibrate import solve_kv

    T, a, V = 16.5, math.radians(88.0), 0.1
    pr = prop()
    w = float(induced_velocity(T, V, a, RHO, pr.disk_area))
    z = np.array([T, a, 0, 0, w, 0, 0, 0, 0, 0], dtype=float)
    ld = loads_at_thrust(pr, T, V * math.cos(a), V * math.sin(a), w, RHO)
    P = np.array([160.0, 170.0, 190.0, 170.0])
    R = np.array([0.12, 0.12, 0.05, 0.2])
    I0 = np.array([0.6, 0.6, 1.2, 0.4])
    kv, ok = solve_kv(P, float(ld["omega"]), float(ld["Q"]), R, I0, 2)
    assert ok.all()
    for k in range(P.size):
        p = replace(be_params(params), motor=replace(MOTOR, resistance=R[k], no_load_current=I0[k]))
        ref = fit_motor_kv(P[k], 0.5, z, V, p, (10.0, 200.0))["value"]
        assert kv[k] == pytest.approx(ref, rel=1e-8)
    # a power below the least this thrust can cost (the cubic has no positive root) is flagged, not solved
    kv, ok = solve_kv(np.array([100.0]), float(ld["omega"]), float(ld["Q"]), 0.12, 0.6, 2)
    assert not ok[0] and not np.isfinite(kv[0])


def test_linearization_family_of_the_throttle_model_equals_linearize(params, coef):
    """Issue 27: the identification's two-linearisation family is exact for the blade-element propeller
    and the throttle input too (the model the two blade-element variants identify)."""
    from vtolstudy.vertigo.dynamics import DynamicParams, linearization_family, linearize, trim_state

    p = be_params(params)
    pt = sweep(np.array([0.1, 3.0, 7.0]), p, coef)[-1]
    x0, u0 = trim_state(pt.V, pt.z[1], pt.z[0], pt.z[8], p, DynamicParams(1.0, 0.0, "throttle"))
    fam = linearization_family(x0, u0, p, coef, "throttle")
    for Iy, Cmq in [(0.05, -0.3), (0.12, 0.0), (0.02, -2.5)]:
        direct = linearize(x0, u0, p, coef, DynamicParams(Iy, Cmq, "throttle"))[0]
        assert np.allclose(fam(Iy, Cmq), direct, rtol=1e-12, atol=1e-11)


def test_warm_started_throttle_solves_equal_the_cold_ones_and_stay_in_their_block():
    """Issue 27: inside warm_started() each solve starts from the previous one and converges to the same
    root as a cold solve; outside the block the hint is gone (a cold start again)."""
    import vtolstudy.vertigo.bladeelement as be
    from vtolstudy.vertigo.bladeelement import rotor_speed, thrust_of_throttle, warm_started

    p = prop()
    ind = lambda T: np.sqrt(T / (2 * RHO * p.disk_area))     # complex-safe: both Jacobian branches run
    points = [(0.60 + 0.02 * k, 5.0 * math.cos(0.3), 5.0 * math.sin(0.3), cs) for k in range(6) for cs in (True, False)]
    solve = lambda thr, ua, vp, cs: thrust_of_throttle(p, MOTOR, thr, ua, vp, RHO, ind, induced_complex_safe=cs)
    cold = [solve(*pt) for pt in points]
    with warm_started():
        warm = [solve(*pt) for pt in points]
        assert be._WARM.get()[(p, MOTOR)] == pytest.approx(warm[-1])
        om_warm = rotor_speed(p, 8.0, 1.0, 0.5, 3.0, RHO)
    assert be._WARM.get() is None
    for (Tc, oc), (Tw, ow) in zip(cold, warm):
        assert Tw == pytest.approx(Tc, rel=1e-10) and ow == pytest.approx(oc, rel=1e-10)
    assert om_warm == pytest.approx(rotor_speed(p, 8.0, 1.0, 0.5, 3.0, RHO), rel=1e-11)


def test_power_13_finding_inverts_the_model_at_a_printed_power():
    """Issue 29 item 4: the thrust a printed power buys, beside the model's: made from a known pair (the
    power of 4.0 N at the point, the model at 3.0 N), the finding names 4.0 N, the model's 3.0 N and 33 %."""
    import xarray as xr

    from vtolstudy.vertigo.extract import dynamic_causes
    from vtolstudy.vertigo.params import MOTOR_KEYS, PROPELLER_KEYS

    pr = prop()
    V, a = 13.0, math.radians(11.0)
    w = float(induced_velocity(4.0, V, a, RHO, pr.disk_area))
    P = float(np.real(electrical_power_be(pr, MOTOR, 4.0, V, a, w, RHO)["P_el"]))
    tun = xr.Dataset({"V": ("V", [12.0, 13.0]), "thrust": ("V", [2.9, 3.0]), "alpha": ("V", [12.0, 11.0]),
                      "converged": ("V", [True, True])}, attrs={"propeller_model": "blade_element", "rho": RHO})
    pd_ = xr.Dataset({**{f"prop_{k}": getattr(pr, k) for k in PROPELLER_KEYS}, "prop_diameter": pr.diameter,
                      **{f"motor_{k}": getattr(MOTOR, k) for k in MOTOR_KEYS}}, attrs={"propeller_model": "blade_element"})
    import pandas as pd
    claims = pd.DataFrame({"claim_id": ["V001-P-13"], "value": [P]})
    text = dynamic_causes({"vertigo/tunnel": tun, "vertigo/propulsion": pd_}, claims)["V001-P-13"]
    assert "buys 4 N" in text and "model's 3 N" in text and "33 %" in text
    # the actuator disk has no such finding
    assert dynamic_causes({"vertigo/tunnel": tun.assign_attrs(propeller_model="actuator_disk"),
                           "vertigo/propulsion": pd_}, claims) == {}


def test_batched_tunnel_sweep_and_its_power_limit_equal_the_tunnel_stage(params, coef):
    """Issue 29 item 3: the propagation's wind-tunnel sweep (batch.sweep_batch, tunnel mode) equals the
    scalar tunnel sweep point by point, and its throttle-1 crossing (uq_claims.power_limit_speed, linear
    between 0.5 m/s points) equals the tunnel stage's brentq limit within the interpolation's error."""
    from vtolstudy.vertigo.batch import BatchParams
    from vtolstudy.vertigo.propagate import tunnel_batch
    from vtolstudy.vertigo.uq_claims import power_limit_speed

    p = be_params(params)
    grid = speed_grid(0.1, 13.0, 0.5)
    pts = tunnel_sweep(grid, p, coef)
    n = 2
    pb = BatchParams.from_scalar(p, n)
    cb = type(coef)(**{k: np.full(n, getattr(coef, k)) for k in coef.__dataclass_fields__})
    V_ext = np.round(np.concatenate([grid, np.arange(13.5, 40.0 + 1e-9, 0.5)]), 9)
    ds = tunnel_batch(pb, cb, V_ext, n, 0.0)
    k = len(grid)
    np.testing.assert_allclose(ds["tunnel_alpha"].values[0, :k], np.degrees([pt.z[1] for pt in pts]), atol=1e-9)
    np.testing.assert_allclose(ds["tunnel_thrust"].values[1, :k], [pt.z[0] for pt in pts], rtol=1e-10)
    solve = lambda V, g: solve_tunnel_point(V, np.delete(g, 8), p, coef, 0.0)
    Vl = continue_to_limit(solve, pts[-1].V, pts[-1].z, p, 0.5, 40.0)["V_limit"]
    Vb = power_limit_speed(ds["V_tunnel"].values, ds["tunnel_throttle"].values)
    assert Vb == pytest.approx([Vl, Vl], abs=0.01)
    # a row never reaching 1, and one whose bracket holds an unconverged point, have no limit
    t = np.array([[0.5, 0.7, 0.9], [0.5, np.nan, 1.2]])
    assert np.isnan(power_limit_speed(np.array([1.0, 2.0, 3.0]), t)).all()
