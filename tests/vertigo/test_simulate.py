import numpy as np
import pytest
import xarray as xr

from vtolstudy.linear.lqr import lqr_sweep

from vtolstudy.linear.schedule import GainSchedule
from vtolstudy.vertigo.dynamics import DynamicParams, linear_dataset
from vtolstudy.vertigo.simulate import SimConfig, max_thrust, simulate_transition, speed_reference
from vtolstudy.vertigo.trim import speed_grid, sweep, sweep_dataset

DYN = DynamicParams(Iy=0.057, Cm_q=-0.24)


@pytest.fixture(scope="module")
def model():
    from vtolstudy.vertigo.aero import WingCoefficients
    from vtolstudy.vertigo.trim import VertigoParams
    c = WingCoefficients(2.6, 1.25, 0.054, 0.29, 0.25, 0.4, 0.54, 1.1, -0.32)
    p = VertigoParams(1.6, 9.81, 1.225, 0.5, 0.5, 0.145, 0.2, k_N=0.44, eta=0.57)
    trim = sweep_dataset(sweep(speed_grid(0.1, 13.0, 1.0), p, c), p, c)
    lin = linear_dataset(trim, p, c, DYN)
    Q = np.diag([1.0, 1.0, 4.0, 100.0, 1e-4])
    R = np.diag([0.04, 4.0])
    lqr = lqr_sweep(lin, Q, R)
    return p, c, GainSchedule.from_dataset(lqr, lin)


def test_speed_reference_shapes():
    cfg = SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=10.0, duration=20.0)
    assert speed_reference(0.0, cfg) == 13.0 and speed_reference(5.0, cfg) == pytest.approx(8.0)
    assert speed_reference(15.0, cfg) == 3.0
    cos = SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=10.0, duration=20.0, shape="cosine")
    assert speed_reference(5.0, cos) == pytest.approx(8.0) and speed_reference(1.0, cos) > speed_reference(1.0, cfg)


def test_bad_settings():
    with pytest.raises(ValueError, match="shape"):
        SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=10.0, duration=20.0, shape="step")
    with pytest.raises(ValueError, match="V_start > V_switch"):
        SimConfig(V_start=3.0, V_switch=13.0, ramp_duration=10.0, duration=20.0)
    with pytest.raises(ValueError, match="noise_std"):
        SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=10.0, duration=20.0, noise_std={"x": 1.0})


def test_ramp_outside_trimmed_range(model):
    p, c, sched = model
    cfg = SimConfig(V_start=20.0, V_switch=3.0, ramp_duration=10.0, duration=20.0)
    with pytest.raises(ValueError, match="V_start = 20.0 m/s leaves the trimmed"):
        simulate_transition(p, c, DYN, sched, cfg)


def test_max_thrust_closed_form():
    # T^1.5 / sqrt(2 rho A) = eta P
    T = max_thrust(0.5, 200.0, 1.225, 0.2)
    assert T**1.5 / np.sqrt(2 * 1.225 * 0.2) == pytest.approx(100.0)


def test_held_at_equilibrium_stays_there(model):
    p, c, sched = model
    # the reference moves by 1e-6 m/s only: the closed loop must stay at the 13 m/s equilibrium
    cfg = SimConfig(V_start=13.0, V_switch=13.0 - 1e-6, ramp_duration=1.5, duration=1.6, actuator_tau=0.0)
    ds = simulate_transition(p, c, DYN, sched, cfg)
    x0, _ = sched.trim(13.0)
    assert np.max(np.abs(ds["theta"].values[ds.controller_mode.values == 0] - np.degrees(x0[3]))) < 1e-4
    assert np.max(np.abs(ds["airspeed"].values[ds.controller_mode.values == 0] - 13.0)) < 1e-4


def test_transition_runs_and_is_deterministic_with_noise(model):
    p, c, sched = model
    cfg = SimConfig(V_start=13.0, V_switch=8.0, ramp_duration=5.0, duration=6.0, actuator_tau=0.05,
                    noise_std={"q": 0.01}, noise_seed=7, rtol=1e-5, atol=1e-7)
    a = simulate_transition(p, c, DYN, sched, cfg)
    b = simulate_transition(p, c, DYN, sched, cfg)
    assert a.attrs["success"] == 1
    xr.testing.assert_identical(a, b)
    for v in ("airspeed", "theta", "alpha_w", "altitude", "delta_m", "thrust", "controller_mode"):
        assert v in a
    assert set(np.unique(a.controller_mode.values)) == {0, 1}
    assert np.all(np.abs(a.delta_m.values) <= 30.0 + 1e-9)
    assert a.time.attrs["units"] == "s"


def test_blend_handover_is_bumpless_and_abrupt_is_not(model):
    # at the switch the blend's command equals the schedule's (weight 0); the abrupt one steps to hover
    p, c, sched = model
    base = dict(V_start=13.0, V_switch=3.0, ramp_duration=4.0, duration=4.6, actuator_tau=0.0, rtol=1e-6, atol=1e-8)
    blend = simulate_transition(p, c, DYN, sched, SimConfig(**base, handover="blend", handover_window=2.0))
    abrupt = simulate_transition(p, c, DYN, sched, SimConfig(**base, handover="abrupt"))
    for ds in (blend, abrupt):
        assert set(np.unique(ds.controller_mode.values)) == {0, 1}
    i = int(np.argmax(blend.controller_mode.values == 1))  # first hover sample (the switch instant)
    jump_b = abs(float(blend.delta_m_demand[i] - blend.delta_m_demand[i - 1]))
    jump_a = abs(float(abrupt.delta_m_demand[i] - abrupt.delta_m_demand[i - 1]))
    assert jump_b < 0.5 and jump_a > 5 * jump_b
    # the blend's reference continues from V_switch toward hover instead of stepping
    assert float(blend.V_ref[i]) == pytest.approx(3.0, abs=1e-9) and float(abrupt.V_ref[i]) < 0.2
    assert blend.attrs["switch_peak_q_deg_s"] < abrupt.attrs["switch_peak_q_deg_s"]
    with pytest.raises(ValueError, match="handover.window must be > 0"):
        SimConfig(**base, handover="blend")
    with pytest.raises(ValueError, match="handover.mode 'soft' is not known"):
        SimConfig(**base, handover="soft")


def test_transition_metrics_hand_values():
    from vtolstudy.vertigo.simulate import transition_metrics
    t = np.round(np.arange(0, 2.0001, 0.1), 6)
    mode = (t >= 1.0).astype(int)
    dem = np.zeros_like(t)
    dem[[3, 4]] = 31.0     # 0.2 s saturated before the switch
    dem[12:15] = -35.0     # 0.3 s after it
    dem[17] = 30.0         # one more sample at the limit
    q = np.where(t >= 1.0, 20.0 * np.sin(t), 50.0)
    ds = xr.Dataset({"q": ("time", q), "delta_m_demand": ("time", dem), "delta_m": ("time", np.clip(dem, -30, 30)),
                     "alpha_w": ("time", 10 + t), "controller_mode": ("time", mode)}, coords={"time": t},
                    attrs={"elevon_limit_deg": 30.0})
    m = transition_metrics(ds)
    assert m["switch_peak_q_deg_s"] == pytest.approx(20.0 * np.sin(1.6), rel=1e-3)
    assert m["switch_elevon_saturation_s"] == pytest.approx(0.3)
    assert m["elevon_saturation_longest_s"] == pytest.approx(0.3)
    assert m["elevon_saturation_s"] == pytest.approx(0.6)
    assert m["alpha_w_max_deg"] == pytest.approx(12.0)
