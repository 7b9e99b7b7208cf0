import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from vtolstudy.vertigo.dynamics import (
    DynamicParams, linear_dataset, linearize, linearize_fd, state_derivative, trim_state
)
from vtolstudy.vertigo.trim import speed_grid, sweep, sweep_dataset

DYN = DynamicParams(Iy=0.05, Cm_q=-0.5)


@pytest.fixture(scope="module")
def trim_ds():
    from vtolstudy.vertigo.aero import WingCoefficients
    from vtolstudy.vertigo.trim import VertigoParams
    c = WingCoefficients(2.6, 1.25, 0.054, 0.29, 0.25, 0.4, 0.54, 1.1, -0.32)
    p = VertigoParams(1.6, 9.81, 1.225, 0.5, 0.5, 0.145, 0.2, k_N=0.44, eta=0.57)
    return sweep_dataset(sweep(speed_grid(0.1, 13.0, 0.2), p, c), p, c), p, c


def _point(ds, i):
    return trim_state(float(ds.V[i]), np.radians(float(ds.alpha[i])), float(ds.thrust[i]), np.radians(float(ds.delta_m[i])))


def test_every_trim_point_is_an_equilibrium(trim_ds):
    ds, p, c = trim_ds
    for i in range(ds.sizes["V"]):
        x0, u0 = _point(ds, i)
        assert np.max(np.abs(state_derivative(x0, u0, p, c, DYN))) < 1e-9, float(ds.V[i])


def test_perturbation_leaves_equilibrium(trim_ds):
    ds, p, c = trim_ds
    x0, u0 = _point(ds, 30)
    x0 = x0 + np.array([0.0, 0.0, 0.0, 0.05, 0.0])
    assert np.max(np.abs(state_derivative(x0, u0, p, c, DYN))) > 1e-3


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(i=st.integers(min_value=0, max_value=65),
       d=st.lists(st.floats(min_value=-0.3, max_value=0.3), min_size=7, max_size=7))
def test_complex_step_matches_central_differences(trim_ds, i, d):
    ds, p, c = trim_ds
    x0, u0 = _point(ds, i)
    # a random state near the trim point (not only equilibria)
    x = x0 + np.array(d[:5]) * np.array([1.0, 1.0, 0.5, 0.2, 1.0])
    u = u0 * (1 + 0.1 * np.array(d[5:]))
    u[0] = max(u[0], 0.5)
    # the actuator-disk model is defined for a forward airspeed component (|alpha| < 90 deg)
    assume(x[0] > 0.05)
    A, B = linearize(x, u, p, c, DYN)
    Af, Bf = linearize_fd(x, u, p, c, DYN)
    assert np.allclose(A, Af, rtol=1e-5, atol=1e-6)
    assert np.allclose(B, Bf, rtol=1e-5, atol=1e-6)


def test_kinematic_rows(trim_ds):
    ds, p, c = trim_ds
    x0, u0 = _point(ds, 40)
    A, B = linearize(x0, u0, p, c, DYN)
    assert np.allclose(A[3], [0, 0, 1, 0, 0])  # theta_dot = q
    assert np.allclose(A[:, 4], 0)  # nothing depends on altitude -> one zero eigenvalue
    V = float(ds.V[40])
    # z_dot = -u sin(theta) + w cos(theta): d/dtheta at level flight = -V
    assert A[4, 3] == pytest.approx(-V)


def test_linear_dataset_skips_unconverged(trim_ds):
    ds, p, c = trim_ds
    bad = ds.copy(deep=True)
    bad["converged"][5] = False
    lin = linear_dataset(bad, p, c, DYN)
    assert not bool(lin["valid"][5]) and np.all(np.isnan(lin["A"][5]))
    assert lin.attrs["skipped_points"] == f"{float(ds.V[5]):g}"
    assert list(lin["state"].values) == ["u", "w", "q", "theta", "z"]
    assert list(lin["input"].values) == ["delta_x", "delta_m"]


def test_dynamic_params_physical_range():
    with pytest.raises(ValueError, match="Iy must be > 0"):
        DynamicParams(Iy=-0.1, Cm_q=-1.0)
    with pytest.raises(ValueError, match="Cm_q must be <= 0"):
        DynamicParams(Iy=0.1, Cm_q=2.0)


POWER = DynamicParams(Iy=0.05, Cm_q=-0.5, thrust_input="power")


def test_power_input_round_trip_and_equilibrium(trim_ds):
    from vtolstudy.vertigo.dynamics import thrust_of
    ds, p, c = trim_ds
    for i in (0, 30, 65):
        x0, u0 = trim_state(float(ds.V[i]), np.radians(float(ds.alpha[i])), float(ds.thrust[i]),
                            np.radians(float(ds.delta_m[i])), p, POWER)
        # the power command is the trim's electrical power, and it gives back the trim thrust
        assert u0[0] == pytest.approx(float(ds.power[i]), rel=1e-9)
        assert thrust_of(x0, u0, p, POWER) == pytest.approx(float(ds.thrust[i]), rel=1e-10)
        assert np.max(np.abs(state_derivative(x0, u0, p, c, POWER))) < 1e-9


def test_power_input_complex_step_matches_central_differences(trim_ds):
    ds, p, c = trim_ds
    for i in (0, 20, 65):
        x0, u0 = trim_state(float(ds.V[i]), np.radians(float(ds.alpha[i])), float(ds.thrust[i]),
                            np.radians(float(ds.delta_m[i])), p, POWER)
        x = x0 + np.array([0.1, -0.05, 0.02, 0.01, 0.0])
        A, B = linearize(x, u0, p, c, POWER)
        Af, Bf = linearize_fd(x, u0, p, c, POWER)
        assert np.allclose(A, Af, rtol=1e-5, atol=1e-6) and np.allclose(B, Bf, rtol=1e-5, atol=1e-6)


def test_power_input_damps_heave_at_hover(trim_ds):
    # with a power command, thrust falls with climb speed: dX/du < 0 at hover, unlike a thrust command
    ds, p, c = trim_ds
    xa, ua = trim_state(float(ds.V[0]), np.radians(float(ds.alpha[0])), float(ds.thrust[0]),
                        np.radians(float(ds.delta_m[0])), p, DYN)
    xb, ub = trim_state(float(ds.V[0]), np.radians(float(ds.alpha[0])), float(ds.thrust[0]),
                        np.radians(float(ds.delta_m[0])), p, POWER)
    assert linearize(xb, ub, p, c, POWER)[0][0, 0] < linearize(xa, ua, p, c, DYN)[0][0, 0] - 0.1


def test_unknown_thrust_input():
    with pytest.raises(ValueError, match="thrust_input 'rpm' is not known"):
        DynamicParams(Iy=0.1, Cm_q=-1.0, thrust_input="rpm")


# ---- the float path of the simulation's right-hand side (issue 20) equals the array code


def _model(lift_law, np_law, np_hub, elevon_lift):
    from dataclasses import replace

    from vtolstudy.vertigo.aero import WingCoefficients
    from vtolstudy.vertigo.trim import VertigoParams
    c = WingCoefficients(2.6, 1.25, 0.054, 0.29, 0.25, 0.4, 0.54, 1.1, -0.32)
    p = VertigoParams(1.6, 9.81, 1.225, 0.5, 0.5, 0.145, 0.2, k_N=0.44, eta=0.57)
    return replace(p, lift_law=lift_law, np_law=np_law, np_hub=np_hub, elevon_lift=elevon_lift), c


@settings(max_examples=150, deadline=None, derandomize=True)
@given(V=st.floats(0.05, 15.0), a=st.floats(-0.3, np.pi / 2), q=st.floats(-2.0, 2.0), theta=st.floats(-0.5, 1.7),
       cmd=st.floats(0.05, 1.0), dm=st.floats(-0.5, 0.5),
       opts=st.tuples(st.sampled_from(["linear", "polhamus"]), st.sampled_from(["kN_momentum", "glauert"]),
                      st.booleans(), st.booleans()),
       thrust_input=st.sampled_from(["thrust", "power", None]))
def test_float_path_equals_array_code(V, a, q, theta, cmd, dm, opts, thrust_input):
    from vtolstudy.vertigo.dynamics import _forces_array, _forces_real, forces
    p, c = _model(*opts)
    dyn = DynamicParams(0.05, -0.3, thrust_input) if thrust_input else None
    x = np.array([V * np.cos(a), V * np.sin(a), q, theta, 0.2])
    u = np.array([cmd * (300.0 if thrust_input == "power" else 25.0), dm])
    fast, ref = _forces_real(x, u, p, c, dyn), _forces_array(x, u, p, c, dyn)
    assert set(fast) == set(ref)
    for k in ref:   # rounding only: the terms are O(1..100), cancellations leave ~1e-14 absolute
        assert abs(fast[k] - float(ref[k])) <= 1e-12 * max(1.0, abs(float(ref[k]))), k
    assert isinstance(forces(x, u, p, c, dyn)["X"], float)               # the dispatch takes the float path
    if dyn is not None:
        F = ref
        expect = np.array([F["X"] / p.mass - p.g * np.sin(theta) - q * x[1], F["Z"] / p.mass + p.g * np.cos(theta) + q * x[0],
                           F["M"] / dyn.Iy, q, -x[0] * np.sin(theta) + x[1] * np.cos(theta)])
        np.testing.assert_allclose(state_derivative(x, u, p, c, dyn), expect, rtol=1e-12, atol=1e-12)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(V=st.floats(0.0, 15.0), a=st.floats(-0.3, np.pi / 2), P=st.floats(2.0, 300.0))
def test_power_inflow_solves_the_power_balance_as_thrust_of(V, a, P):
    import math

    from vtolstudy.vertigo.dynamics import _power_inflow, thrust_of
    from vtolstudy.vertigo.propeller import induced_ratio
    p, _ = _model("linear", "kN_momentum", False, True)
    u = V * math.cos(a)
    T, wi = _power_inflow(u, V, max(math.cos(a), 0.0), P, p)
    assert T > 0 and wi > 0
    # the power balance and eq. (8) hold at (T, w_i)
    assert abs(T * (u + wi) - p.eta * P) <= 1e-12 * p.eta * P
    w0 = math.sqrt(T / (2 * p.rho * p.disk_area))
    assert abs(wi - w0 * induced_ratio(V / w0, a)) <= 1e-12 * wi
    T_ref = thrust_of(np.array([u, V * math.sin(a), 0.0, 0.0, 0.0]), np.array([P, 0.0]), p,
                      DynamicParams(0.05, -0.3, "power"))
    assert abs(T - T_ref) <= 1e-12 * T_ref


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(i=st.integers(min_value=0, max_value=65), Iy=st.floats(min_value=0.005, max_value=2.0),
       Cmq=st.floats(min_value=-5.0, max_value=0.0))
def test_linearization_family_equals_a_direct_linearisation(trim_ds, i, Iy, Cmq):
    """Issue 27: the identification's (Iy, Cm_q) -> A from two linearisations equals linearize() at any pair."""
    from vtolstudy.vertigo.dynamics import linearization_family
    ds, p, c = trim_ds
    x0, u0 = _point(ds, i)
    A = linearization_family(x0, u0, p, c, "thrust", check=False)(Iy, Cmq)
    direct = linearize(x0, u0, p, c, DynamicParams(Iy, Cmq))[0]
    assert np.allclose(A, direct, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(direct).max()))


def test_linearization_family_refuses_a_model_not_affine_in_the_damping(trim_ds, monkeypatch):
    """The family's own check: a pitch row that is not (r0 + Cm_q dr) / Iy is refused, not used."""
    import vtolstudy.vertigo.dynamics as dyn_mod
    ds, p, c = trim_ds
    x0, u0 = _point(ds, 30)
    real = dyn_mod.linearize

    def quadratic_in_damping(x, u, p_, c_, dyn):
        A, B = real(x, u, p_, c_, dyn)
        A = A.copy()
        A[2, 2] += dyn.Cm_q ** 2          # not affine in Cm_q
        return A, B

    monkeypatch.setattr(dyn_mod, "linearize", quadratic_in_damping)
    with pytest.raises(ValueError, match="not affine"):
        dyn_mod.linearization_family(x0, u0, p, c, "thrust")
