"""Optimised transition (vtolstudy.vertigo.optimise), its tracking (track) and the schedule's
robustness (robustness) on a small model built from the printed coefficients."""
import numpy as np
import pytest

pytest.importorskip("casadi")

from vtolstudy.linear.lqr import lqr_sweep  # noqa: E402
from vtolstudy.linear.schedule import GainSchedule  # noqa: E402
from vtolstudy.vertigo.dynamics import DynamicParams, linear_dataset, state_derivative  # noqa: E402
from vtolstudy.vertigo.optimise import OptimiseConfig, optimise, reference, trim_table, vertigo_model  # noqa: E402
from vtolstudy.vertigo.simulate import SimConfig  # noqa: E402
from vtolstudy.vertigo.track import figures, track  # noqa: E402
from vtolstudy.vertigo.trim import speed_grid, sweep, sweep_dataset  # noqa: E402

DYN = DynamicParams(Iy=0.057, Cm_q=-0.24)


@pytest.fixture(scope="module")
def model():
    from vtolstudy.vertigo.aero import WingCoefficients
    from vtolstudy.vertigo.trim import VertigoParams
    c = WingCoefficients(2.6, 1.25, 0.054, 0.29, 0.25, 0.4, 0.54, 1.1, -0.32)
    p = VertigoParams(1.6, 9.81, 1.225, 0.5, 0.5, 0.145, 0.2, k_N=0.44, eta=0.57)
    trim = sweep_dataset(sweep(speed_grid(0.1, 13.0, 1.0), p, c), p, c)
    lin = linear_dataset(trim, p, c, DYN)
    lqr = lqr_sweep(lin, np.diag([1.0, 1.0, 4.0, 100.0, 1e-4]), np.diag([0.04, 4.0]))
    return p, c, trim, lin, GainSchedule.from_dataset(lqr, lin)


@pytest.fixture(scope="module")
def optimum(model):
    p, c, trim, _, _ = model
    cfg = OptimiseConfig(N=10, pareto_weights=(0.5,), acceleration_tf=0.0, max_iter=150)
    return optimise(p, c, DYN, trim, cfg), cfg


def test_model_is_the_study_model_with_thrust_command(model):
    """The collocation model's F is state_derivative with the thrust command; power = T (u + w_i)/eta."""
    p, c, trim, _, _ = model
    V, X, C = trim_table(trim)
    F, Y = vertigo_model(p, c, DYN)(X.T, C.T)
    np.testing.assert_allclose(F, np.stack([state_derivative(x, u, p, c, DYN) for x, u in zip(X, C)], axis=1), atol=1e-12)
    # every trim point is an equilibrium (no acceleration) and the power is positive
    assert np.max(np.abs(F[:4])) < 1e-6 and np.all(Y[1] > 0)
    assert np.max(np.abs(Y[2:])) < 1e-6


def test_optimum_meets_its_constraints(optimum):
    ds, cfg = optimum
    o = ds.isel(solution=0)
    assert bool(o["success"]), str(o["status"].values)
    assert float(o["constraint_violation"]) < 1e-6
    ok = np.isfinite(o["time"].values)
    assert np.all(np.abs(o["alpha_w"].values[ok]) <= np.degrees(cfg.alpha_w_max) + 1e-6)
    assert np.all(np.abs(o["delta_m"].values[ok]) <= 30 + 1e-6)
    assert np.all(o["power"].values[ok] <= cfg.max_power + 1e-6)
    # it ends at the hover trim point (0.1 m/s) and starts at 13 m/s
    assert o["airspeed"].values[ok][0] == pytest.approx(13.0, rel=1e-6)
    assert o["airspeed"].values[ok][-1] == pytest.approx(0.1, rel=1e-3)
    assert cfg.tf_min <= float(o["tf"]) <= cfg.tf_max
    assert float(o["max_mesh_error"]) > 0 and str(o["rounds"].values).startswith("N=10")


def test_tracking_the_optimum_reaches_hover(model, optimum):
    p, c, _, _, sched = model
    ds, _ = optimum
    cfg = SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=10.0, duration=float(ds["tf"][0]) + 6.0,
                    dx_min=0.5, dx_max=40.0)
    sim = track(p, c, DYN, sched, reference(ds, str(ds["solution"].values[0]), "thrust"), cfg)
    assert sim.attrs["success"]
    f = figures(sim, p, c, DYN, 0.5)
    assert np.isfinite(f["t_hover"]) and f["energy"] > 0 and f["elevon_max"] <= 30 + 1e-9
    # the tracked closed loop stays near the optimum it tracks (altitude within a metre)
    opt_alt = float(ds["altitude_variation"][0])
    assert abs(f["altitude_variation"] - opt_alt) < 1.0


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="pareto_weights"):
        OptimiseConfig(pareto_weights=(0.0, 0.5))
    with pytest.raises(ValueError, match="tf_min < tf_guess < tf_max"):
        OptimiseConfig(tf_guess=50.0)


def test_robustness_over_a_coarse_grid(model):
    from vtolstudy.vertigo.robustness import robustness
    p, c, _, lin, sched = model
    ranges = {"Iy": 0.01, "Cm_q": 0.3, "k_N": 0.1, "x_prop": 0.05, "airspeed": 1.0}
    ds = robustness(p, c, DYN, lin, sched, ranges, np.logspace(-2, 2, 60), every=6, n_random=5,
                    omega_mu=np.logspace(-2, 2, 8))
    assert bool(ds["cl_stable"].all())
    # LQR loops at the design points: phase margin >= 60 deg in each input (diagonal R)
    d = ds.where(ds["design_point"], drop=True)
    assert float(d["pm"].min()) >= 60.0 - 1e-6
    # the bounds are ordered: 1/mu_upper <= the destabilising perturbation found
    ok = np.isfinite(ds["k_search"].values)
    assert np.all(ds["k_lower"].values[ok] <= ds["k_search"].values[ok] * (1 + 1e-6))
    # issue 29: every destabilising perturbation found is re-checked on the nonlinear model (formally when
    # it leaves the physical domain, said so) and its crossing mode named
    assert np.all(np.isfinite(ds["nl_max_real"].values[ok]))
    assert all(str(m).startswith("closed-loop") for m in ds["crossing_mode"].values[ok])
    assert np.all(ds["mu_grid_points"].values > 9)   # the 8-point grid, w = 0 and the crossing, refined


def test_the_refined_mesh_meets_the_tolerance_the_coarse_one_misses(model, optimum):
    """Issue 29 item 5 on the study's model: the coarse mesh (one round) misses mesh_tol; adaptive
    refinement, warm-started from it, ends within it; every solve carries its per-interval integration
    error and the fine-grid peaks of its path constraints, and the refined one integrates better."""
    from dataclasses import replace
    p, c, trim, _, _ = model
    coarse, cfg = optimum
    o = coarse.isel(solution=0)
    assert float(o["max_mesh_error"]) > cfg.mesh_tol
    fine = optimise(p, c, DYN, trim, replace(cfg, max_rounds=5)).isel(solution=0)
    assert bool(fine["success"]) and float(fine["max_mesh_error"]) <= cfg.mesh_tol
    assert int(fine["mesh_intervals"]) > int(o["mesh_intervals"])
    assert str(fine["rounds"].values).count("N=") >= 2
    for ds in (o, fine):
        assert np.isfinite(ds["integration_error"].values[:, : int(ds["mesh_intervals"])]).all()
        assert float(ds["fine_peak_alpha_w"]) >= float(np.nanmax(np.abs(ds["alpha_w"].values))) - 1e-9
        assert ds["fine_peak_q"].attrs["bound"] == pytest.approx(np.degrees(cfg.q_max))
    assert float(fine["max_integration_error_theta"]) < float(o["max_integration_error_theta"])
    assert "difference" in coarse.attrs["method"] and "L-BFGS" not in coarse.attrs["method"]


def test_blade_element_optimum_gives_the_throttle_and_tracks_with_it(model):
    """Issue 29 item 1: with the blade-element propeller (the default) the optimum carries the motors'
    throttle at its nodes and the blade-element electrical power (not eta's), the NLP's own power row is
    not used (see optimise), and the tracking stage flies the throttle to hover."""
    from dataclasses import replace

    from vtolstudy.vertigo.bladeelement import BladeElementPropeller, DCMotor, electrical_power_be
    from vtolstudy.vertigo.dynamics import forces
    from vtolstudy.vertigo.simulate import command_bounds

    p, c, trim, lin, _ = model
    prop = BladeElementPropeller(diameter=0.5, n_blades=4, chord_ratio=0.08, pitch_ratio=0.5, cl0=0.3, cl_alpha=5.5,
                                 cd0=0.02, cd2=0.02, root_cutout=0.15)
    pb = replace(p, power_model="blade_element", propeller=prop,
                 motor=DCMotor(kv=45.0, resistance=0.12, no_load_current=0.6, voltage=11.1, n_motors=2))
    cfg = OptimiseConfig(N=10, pareto_weights=(0.5,), acceleration_tf=0.0, max_iter=150, max_rounds=1)
    ds = optimise(pb, c, DYN, trim, cfg)
    o = ds.isel(solution=0)
    assert bool(o["success"]), str(o["status"].values)
    ok = np.isfinite(o["time"].values)
    X = np.stack([o["u"].values[ok], o["w"].values[ok], np.radians(o["q"].values[ok]), np.radians(o["theta"].values[ok]),
                  -o["altitude"].values[ok]])
    U = np.stack([o["thrust"].values[ok], np.radians(o["delta_m"].values[ok])])
    fl = forces(X, U, pb, c, DynamicParams(1.0, 0.0, "thrust"))
    be = electrical_power_be(prop, pb.motor, fl["T"], fl["V"], fl["alpha"], fl["w_i"], pb.rho)
    np.testing.assert_allclose(o["power"].values[ok], np.real(be["P_el"]), rtol=1e-10)
    np.testing.assert_allclose(o["throttle"].values[ok], np.real(be["throttle"]), rtol=1e-10)
    assert np.all((o["throttle"].values[ok] > 0) & (o["throttle"].values[ok] < 1.5))
    ref = reference(ds, str(ds["solution"].values[0]), "throttle")
    np.testing.assert_allclose(ref["C"][0], o["throttle"].values[ok])
    with pytest.raises(ValueError, match="throttle"):
        reference(ds.drop_vars("throttle"), str(ds["solution"].values[0]), "throttle")
    # the throttle schedule of the same trim, then the tracked flight to hover with the throttle command
    dyn = DynamicParams(DYN.Iy, DYN.Cm_q, "throttle")
    lin_b = linear_dataset(sweep_dataset(sweep(speed_grid(0.1, 13.0, 1.0), pb, c), pb, c), pb, c, dyn)
    sched = GainSchedule.from_dataset(lqr_sweep(lin_b, np.diag([1.0, 1.0, 4.0, 100.0, 1e-4]), np.diag([80.0, 4.0])), lin_b)
    lo, hi = command_bounds(pb, dyn, 0.5, 300.0)
    sim = track(pb, c, dyn, sched, ref, SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=10.0,
                                                  duration=float(o["tf"]) + 6.0, dx_min=lo, dx_max=hi))
    assert sim.attrs["success"] and sim["delta_x"].attrs["units"] == "1"
    f = figures(sim, pb, c, dyn, 0.5)
    assert np.isfinite(f["t_hover"]) and abs(f["altitude_variation"] - float(o["altitude_variation"])) < 1.0
