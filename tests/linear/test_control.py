"""vtolstudy.linear.lqr and .schedule: LQR against scipy's Riccati solution, weight and
stabilisability checks, sweep output, gain schedule, frozen-point check,
closed-loop decay rate; and the modes / lqr rules on a hand-made linear.nc."""
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import xarray as xr
from hypothesis import given, settings, strategies as st
from scipy.integrate import solve_ivp

from vtolstudy.linear import lqr as vc_lqr
from vtolstudy.linear import schedule as vc_schedule

SETTINGS = settings(max_examples=30, deadline=None, derandomize=True)
STATES = ["u", "w", "q", "theta", "z"]
INPUTS = ["delta_x", "delta_m"]
REPO = Path(__file__).resolve().parents[2]


def toy_linear(N=9, seed=1, invalid=()):
    """A stable-ish 5-state, 2-input family over V with trim tables."""
    rng = np.random.default_rng(seed)
    M = rng.standard_normal((5, 5))
    A0 = M - (np.max(np.linalg.eigvals(M).real) - 0.5) * np.eye(5)   # one mode unstable
    A1 = 0.2 * rng.standard_normal((5, 5))
    B0 = rng.standard_normal((5, 2))
    V = np.linspace(1.0, 13.0, N)
    A = np.stack([A0 + A1 * v / 13 for v in V])
    B = np.stack([B0 * (1 + 0.05 * v) for v in V])
    valid = np.ones(N, bool)
    for k in invalid:
        valid[k] = False
        A[k] = np.nan
    x_trim = np.stack([np.array([v, 0.1 * v, 0.0, 0.05 * v, 0.0]) for v in V])
    u_trim = np.stack([np.array([0.5 + 0.01 * v, -0.02 * v]) for v in V])
    return xr.Dataset(
        {"A": (("V", "state", "state_in"), A), "B": (("V", "state", "input"), B),
         "valid": ("V", valid), "x_trim": (("V", "state"), x_trim), "u_trim": (("V", "input"), u_trim)},
        coords={"V": ("V", V, {"units": "m s-1", "long_name": "airspeed"}),
                "state": STATES, "state_in": STATES, "input": INPUTS})


# ------------------------------------------------------------------ LQR gain
@st.composite
def systems(draw):
    n = draw(st.integers(1, 5))
    m = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 10_000))
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    L = rng.standard_normal((n, n))
    Q = L @ L.T + 0.1 * np.eye(n)
    G = rng.standard_normal((m, m))
    R = G @ G.T + 0.5 * np.eye(m)
    return A, B, Q, R


@SETTINGS
@given(systems())
def test_lqr_gain_is_R_inv_Bt_P(sys_):
    A, B, Q, R = sys_
    K, P, E = vc_lqr.lqr_gain(A, B, Q, R)
    P_ref = scipy.linalg.solve_continuous_are(A, B, Q, R)
    K_ref = np.linalg.solve(R, B.T @ P_ref)
    np.testing.assert_allclose(P, P_ref, rtol=1e-7, atol=1e-9 * max(1, np.abs(P_ref).max()))
    np.testing.assert_allclose(K, K_ref, rtol=1e-7, atol=1e-9 * max(1, np.abs(K_ref).max()))
    np.testing.assert_allclose(np.sort_complex(E), np.sort_complex(np.linalg.eigvals(A - B @ K)),
                               atol=1e-7 * max(1, np.abs(E).max()))
    assert np.all(E.real < 0)
    # issue 18: independent of scipy's solver (which python-control may call itself), P solves the
    # Riccati equation A'P + PA - P B R^-1 B'P + Q = 0 and is symmetric positive definite
    res = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q
    np.testing.assert_allclose(res, 0.0, atol=1e-7 * max(1.0, np.abs(Q).max(), np.abs(P).max() ** 2))
    np.testing.assert_allclose(P, P.T, atol=1e-9 * max(1, np.abs(P).max()))
    assert np.all(np.linalg.eigvalsh(0.5 * (P + P.T)) > 0)


@SETTINGS
@given(systems())
def test_care_lqr_is_python_controls_lqr_to_the_bit(sys_):
    # the LQR jobs call scipy's CARE solver directly (no python-control import); python-control's
    # lqr(method="scipy") makes the same calls, so gains, Riccati solution and poles are identical
    ct = pytest.importorskip("control")
    A, B, Q, R = sys_
    K, P, E = vc_lqr.care_lqr(A, B, Q, R)
    K_ct, P_ct, E_ct = ct.lqr(A, B, Q, R, method="scipy")
    np.testing.assert_array_equal(K, np.asarray(K_ct))
    np.testing.assert_array_equal(P, np.asarray(P_ct))
    np.testing.assert_array_equal(E, np.asarray(E_ct))


def test_scalar_lqr_by_hand():
    # a' = a x + b u, J = int q x^2 + r u^2: K = (a + sqrt(a^2 + q b^2/r)) / b
    a, b, q, r = 2.0, 0.5, 3.0, 4.0
    K, P, E = vc_lqr.lqr_gain([[a]], [[b]], [[q]], [[r]])
    k = (a + np.sqrt(a**2 + q * b**2 / r)) / b
    np.testing.assert_allclose(K, [[k]], rtol=1e-12)
    np.testing.assert_allclose(E, [a - b * k], rtol=1e-12)


# ------------------------------------------------------------------ weights
def test_q_not_symmetric():
    Q = np.eye(5)
    Q[0, 2] = 1.0
    with pytest.raises(ValueError, match=r"Q is not symmetric: Q\[u,q\]=1 but Q\[q,u\]=0"):
        vc_lqr.check_weights(Q, np.eye(2), STATES, INPUTS)


def test_q_not_psd():
    Q = np.diag([1.0, 1.0, -0.5, 1.0, 0.0])
    with pytest.raises(ValueError, match=r"Q is not positive semidefinite.*-0\.5.*'q'"):
        vc_lqr.check_weights(Q, np.eye(2), STATES, INPUTS)


def test_r_not_pd():
    with pytest.raises(ValueError, match=r"R is not positive definite.*'delta_m'"):
        vc_lqr.check_weights(np.eye(5), np.diag([1.0, 0.0]), STATES, INPUTS)


def test_weights_shape_and_semidefinite_ok():
    with pytest.raises(ValueError, match=r"Q must have shape \(5, 5\)"):
        vc_lqr.check_weights(np.eye(4), np.eye(2), STATES, INPUTS)
    Q, R = vc_lqr.check_weights(np.diag([1, 1, 1, 1, 0.0]), np.eye(2), STATES, INPUTS)   # PSD is fine
    assert Q.shape == (5, 5) and R.shape == (2, 2)


def test_weights_from_spec_forms():
    diag = {"Q_diag": {"z": 5.0, "u": 1.0, "w": 2.0, "q": 3.0, "theta": 4.0}, "R_diag": [10.0, 20.0],
            "source": "assumed", "note": "test"}
    Q, R = vc_lqr.weights_from_spec(diag, STATES, INPUTS)
    np.testing.assert_array_equal(np.diag(Q), [1, 2, 3, 4, 5])
    np.testing.assert_array_equal(R, np.diag([10.0, 20.0]))
    # a full matrix in another row order is permuted into linear.nc's order
    full = {"Q": {"order": ["w", "u", "q", "theta", "z"],
                  "matrix": [[2, 0.5, 0, 0, 0], [0.5, 1, 0, 0, 0], [0, 0, 3, 0, 0], [0, 0, 0, 4, 0],
                             [0, 0, 0, 0, 5]]},
            "R_diag": {"delta_x": 1, "delta_m": 2}}
    Q, _ = vc_lqr.weights_from_spec(full, STATES, INPUTS)
    assert Q[0, 0] == 1 and Q[1, 1] == 2 and Q[0, 1] == 0.5


@pytest.mark.parametrize("spec, message", [
    ({"Q_diag": [1] * 5}, "exactly one of 'R_diag' or 'R'"),
    ({"Q_diag": [1] * 5, "Q": {}, "R_diag": [1, 1]}, "exactly one of 'Q_diag' or 'Q'"),
    ({"Q_diag": [1] * 4, "R_diag": [1, 1]}, "4 entries but linear.nc has 5 states"),
    ({"Q_diag": {"u": 1, "w": 1, "q": 1, "theta": 1}, "R_diag": [1, 1]}, r"misses state\(s\) \['z'\]"),
    ({"Q_diag": {"u": 1, "w": 1, "q": 1, "theta": 1, "z": 1, "h": 1}, "R_diag": [1, 1]}, r"\['h'\]"),
    ({"Q_diag": [1] * 5, "R_diag": [1, 1], "weights": 3}, r"unknown key\(s\) \['weights'\]"),
    ({"Q_diag": [1] * 5, "R_diag": [1, 1], "source": "guess"}, "source is 'guess'"),
    ({"Q_diag": [1] * 5, "R_diag": [1, -1]}, "R is not positive definite"),
    ({"Q": {"order": STATES, "matrix": np.eye(4).tolist()}, "R_diag": [1, 1]}, r"shape \(5, 5\)"),
])
def test_weights_from_spec_errors(spec, message):
    with pytest.raises(ValueError, match=message) as err:
        vc_lqr.weights_from_spec(spec, STATES, INPUTS, where="vertigo.lqr")
    assert "vertigo.lqr" in str(err.value)


# ------------------------------------------------------------------ stabilisability
def test_not_stabilisable_names_the_point_and_mode():
    A = np.diag([0.3, -1.0])
    B = np.array([[0.0], [1.0]])
    with pytest.raises(ValueError, match=r"not stabilisable at V=2\.1 m s-1.*0\.3.*'u'.*PBH rank 1 < 2"):
        vc_lqr.lqr_gain(A, B, np.eye(2), np.eye(1), "V=2.1 m s-1", ["u", "w"])


def test_uncontrollable_but_stable_mode_is_fine():
    A = np.diag([-0.3, 1.0])
    B = np.array([[0.0], [1.0]])
    K, _, E = vc_lqr.lqr_gain(A, B, np.eye(2), np.eye(1))
    assert np.all(E.real < 0)
    np.testing.assert_allclose(np.sort(E.real), [-np.sqrt(2), -0.3])   # 1 - (1+sqrt 2)


def test_unweighted_neutral_mode_stays_neutral_and_is_reported():
    # altitude-like integrator with zero weight: the closed loop keeps lambda = 0
    ds = xr.Dataset({"A": (("V", "state", "state_in"), np.array([[[0.0, 1.0], [0.0, -1.0]]] * 2)),
                     "B": (("V", "state", "input"), np.array([[[0.0], [1.0]]] * 2))},
                    coords={"V": [1.0, 2.0], "state": ["z", "w"], "state_in": ["z", "w"], "input": ["t"]})
    out = vc_lqr.lqr_sweep(ds, np.diag([0.0, 1.0]), np.eye(1))
    assert not out["cl_stable"].values.any()
    assert not bool(out["cl_all_stable"])
    np.testing.assert_allclose(out["cl_max_real"].values, 0.0, atol=1e-12)


# ------------------------------------------------------------------ sweep
def test_lqr_sweep_matches_pointwise_design():
    lin = toy_linear(N=7, invalid=(2,))
    Q, R = np.diag([1.0, 1.0, 2.0, 10.0, 0.5]), np.diag([1.0, 3.0])
    out = vc_lqr.lqr_sweep(lin, Q, R)
    assert out["K"].dims == ("V", "input", "state")
    assert out["Q"].dims == ("state", "state_in") and out["R"].dims == ("input", "input_in")
    assert out["cl_eig_real"].dims == ("V", "mode")
    assert json.loads(out.attrs["skipped_points"]) == [float(lin["V"][2])]
    assert np.all(np.isnan(out["K"].values[2]))
    for k in (0, 3, 6):
        K, _, E = vc_lqr.lqr_gain(lin["A"].values[k], lin["B"].values[k], Q, R)
        np.testing.assert_allclose(out["K"].values[k], K, rtol=1e-12)
        stored = out["cl_eig_real"].values[k] + 1j * out["cl_eig_imag"].values[k]
        np.testing.assert_allclose(np.sort_complex(stored),
                                   np.sort_complex(np.linalg.eigvals(lin["A"].values[k] - lin["B"].values[k] @ K)),
                                   atol=1e-10)
    ok = out["valid"].values
    assert out["cl_stable"].values[ok].all() and bool(out["cl_all_stable"])
    zmin = np.nanmin(np.where(np.isnan(out["cl_zeta"].values), np.inf, out["cl_zeta"].values)[ok])
    assert float(out["cl_zeta_min"]) == pytest.approx(zmin)
    assert out["x_trim"].dims == ("V", "state")
    for name in list(out.data_vars) + list(out.coords):
        assert "units" in out[name].attrs and "long_name" in out[name].attrs, name


def test_design_points():
    lin = toy_linear(N=7)
    out = vc_lqr.lqr_sweep(lin, np.eye(5), np.eye(2), points=[13.0, 1.0, 7.0])
    np.testing.assert_array_equal(out["V"].values, [1.0, 7.0, 13.0])
    with pytest.raises(ValueError, match=r"design point V=2 m s-1 is not on the linear.nc grid \(nearest: 1, 3\)"):
        vc_lqr.lqr_sweep(lin, np.eye(5), np.eye(2), points=[2.0])
    bad = toy_linear(N=7, invalid=(1,))
    with pytest.raises(ValueError, match=r"V=3 m s-1 was not linearised"):
        vc_lqr.lqr_sweep(bad, np.eye(5), np.eye(2), points=[3.0])


def test_lqr_sweep_non_finite_valid_point_names_it():
    lin = toy_linear(N=5)
    lin["B"][3, 0, 0] = np.nan
    with pytest.raises(ValueError, match=r"B at V=10 m s-1 has non-finite"):
        vc_lqr.lqr_sweep(lin, np.eye(5), np.eye(2))


# ------------------------------------------------------------------ schedule
def make_schedule():
    grid = np.array([0.0, 2.0, 4.0])
    K = np.stack([np.full((1, 2), g) + np.array([[0.0, 1.0]]) for g in grid])   # K = [g, g+1]
    x_trim = np.stack([[g, -g] for g in grid])
    u_trim = np.stack([[10 * g] for g in grid])
    return vc_schedule.GainSchedule("V", grid, K, ("a", "b"), ("c",), x_trim, u_trim, units="m s-1")


def test_schedule_grid_point_interpolation_and_clamping():
    s = make_schedule()
    np.testing.assert_array_equal(s.gain(2.0), s.K[1])                    # exact on a grid point
    np.testing.assert_allclose(s.gain(3.0), [[3.0, 4.0]])                  # halfway
    np.testing.assert_allclose(s.gain(0.5), [[0.5, 1.5]])                  # quarter
    np.testing.assert_array_equal(s.gain(-7.0), s.K[0])                   # clamped below
    np.testing.assert_array_equal(s.gain(99.0), s.K[-1])                  # clamped above
    np.testing.assert_allclose(s.gain(np.array([1.0, 5.0])), [[[1.0, 2.0]], [[4.0, 5.0]]])
    x, u = s.trim(1.0)
    np.testing.assert_allclose(x, [1.0, -1.0])
    np.testing.assert_allclose(u, [10.0])


def test_schedule_control_law():
    s = make_schedule()
    x = np.array([3.0, 0.0])
    # V = 1: K = [1, 2], x_trim = [1, -1], u_trim = 10: u = 10 - (1*2 + 2*1) = 6
    np.testing.assert_allclose(s.control(1.0, x), [6.0])
    with pytest.raises(ValueError, match="shape"):
        s.control(1.0, [1.0])


def test_schedule_from_dataset_drops_and_lists_skipped_points():
    lin = toy_linear(N=5, invalid=(1,))
    out = vc_lqr.lqr_sweep(lin, np.eye(5), np.eye(2))
    s = vc_schedule.GainSchedule.from_dataset(out, lin)
    assert s.skipped_points == (4.0,)               # K and trim are NaN there
    np.testing.assert_array_equal(s.grid, [1.0, 7.0, 10.0, 13.0])
    np.testing.assert_array_equal(s.gain(7.0), out["K"].values[2])
    x, u = s.trim(7.0)
    np.testing.assert_array_equal(x, lin["x_trim"].values[2])
    with pytest.raises(ValueError, match="strictly increasing"):
        vc_schedule.GainSchedule("V", np.array([1.0, 1.0]), np.zeros((2, 1, 1)), ("a",), ("b",))


# ------------------------------------------------------------------ frozen point
def test_frozen_point_check_finds_instability_between_design_points():
    # a(V) = 5 sin(pi V): zero at the design points V = 0, 1, where K = sqrt(q/r) = 1;
    # at V = 0.5 the frozen closed loop is a - K = 5 - 1 = 4 > 0
    K1 = vc_lqr.lqr_gain([[0.0]], [[1.0]], [[1.0]], [[1.0]])[0]
    s = vc_schedule.GainSchedule("V", np.array([0.0, 1.0]), np.stack([K1, K1]), ("x",), ("u",))
    fp = vc_schedule.frozen_point_check(lambda V: [[5 * np.sin(np.pi * V)]], lambda V: [[1.0]], s)
    assert fp.sizes["V_fine"] == 11
    np.testing.assert_allclose(fp["fp_max_real"].values, 5 * np.sin(np.pi * fp["V_fine"].values) - 1, atol=1e-12)
    assert fp["fp_stable"].values[0] and fp["fp_stable"].values[-1]
    assert not fp["fp_stable"].values[5] and not bool(fp["fp_all_stable"])
    assert float(fp["fp_worst_max_real"]) == pytest.approx(4.0)


def test_frozen_point_check_from_linear_dataset():
    lin = toy_linear(N=5)
    out = vc_lqr.lqr_sweep(lin, np.eye(5), np.eye(2), points=[1.0, 7.0, 13.0])
    s = vc_schedule.GainSchedule.from_dataset(out)
    fp = vc_schedule.frozen_point_check(lin["A"], lin["B"], s)
    assert fp.sizes["V_fine"] == 21
    on = fp["on_design_grid"].values
    np.testing.assert_allclose(fp["fp_max_real"].values[on], out["cl_max_real"].values, rtol=1e-10)
    assert fp["fp_checked"].all()


def test_frozen_point_check_skips_where_the_model_is_missing():
    lin = toy_linear(N=5, invalid=(1,))
    s = vc_schedule.GainSchedule.from_dataset(vc_lqr.lqr_sweep(lin, np.eye(5), np.eye(2)))
    fp = vc_schedule.frozen_point_check(lin["A"], lin["B"], s)
    unchecked = fp["V_fine"].values[~fp["fp_checked"].values]
    assert unchecked.size and np.all((unchecked > 1.0) & (unchecked < 7.0))
    assert json.loads(fp.attrs["fp_skipped_points"]) == pytest.approx(list(unchecked))


# ------------------------------------------------------------------ time response
def test_closed_loop_decays_at_the_slowest_eigenvalue_rate():
    lin = toy_linear(N=3)
    # weights chosen so that the slowest closed-loop mode is real and well separated
    Q, R = np.diag([0.01, 1.0, 0.01, 100.0, 0.01]), 0.01 * np.eye(2)
    out = vc_lqr.lqr_sweep(lin, Q, R)
    s = vc_schedule.GainSchedule.from_dataset(out, lin)
    V = 7.0
    A, B = lin["A"].sel(V=V).values, lin["B"].sel(V=V).values
    x_t, u_t = s.trim(V)

    def rhs(t, x):                          # linear plant about trim under the scheduled law
        return A @ (x - x_t) + B @ (s.control(V, x) - u_t)

    eig = np.linalg.eigvals(A - B @ s.gain(V))
    slow = eig[np.argmax(eig.real)]
    others = np.sort(-eig.real)[1:] + slow.real   # how much faster the other modes decay
    assert slow.imag == 0 and others.min() > 5 * abs(slow.real), "test needs a separated real slow mode"
    T = 12.0 / abs(slow.real)                # deviation stays far above round-off of x_trim
    x0 = x_t + 1e-3 * np.array([1.0, -0.5, 0.3, 0.2, -0.4])
    sol = solve_ivp(rhs, (0, T), x0, method="LSODA", rtol=1e-10, atol=1e-14, dense_output=True)
    t = np.linspace(0.3 * T, T, 50)
    lognorm = np.log(np.linalg.norm(sol.sol(t) - x_t[:, None], axis=0))
    rate = np.polyfit(t, lognorm, 1)[0]
    assert rate == pytest.approx(slow.real, rel=0.01)
    assert np.linalg.norm(sol.y[:, -1] - x_t) < 1e-3 * np.linalg.norm(x0 - x_t)


# ------------------------------------------------------------------ rules
@pytest.mark.workflow
def test_modes_and_lqr_rules_on_a_hand_made_linear_nc(tmp_path):
    snakemake = [sys.executable, "-m", "snakemake"]   # the interpreter running the tests, PATH or not
    (tmp_path / "results" / "toy").mkdir(parents=True)
    lin = toy_linear(N=7, invalid=(5,))
    lin.to_netcdf(tmp_path / "results" / "toy" / "linear.nc", engine="netcdf4")
    (tmp_path / "config.yaml").write_text(textwrap.dedent("""\
        vehicles: [toy]
        toy:
          lqr:
            source: assumed
            Q_diag: {u: 1.0, w: 1.0, q: 1.0, theta: 10.0, z: 0.1}
            R_diag: [1.0, 1.0]
            design_points: [1.0, 5.0, 9.0]
        """))
    (tmp_path / "Snakefile").write_text(textwrap.dedent(f"""\
        configfile: "config.yaml"
        include: "{REPO}/workflow/rules/common.smk"
        include: "{REPO}/workflow/rules/modes.smk"
        rule all:
            input: "results/toy/modes.nc", "results/toy/lqr.nc"
        """))
    run = subprocess.run([*snakemake, "--cores", "1", "-q"], cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    with xr.open_dataset(tmp_path / "results" / "toy" / "modes.nc") as m:
        assert json.loads(m.attrs["skipped_points"]) == [float(lin["V"][5])]
        assert m["eig_real"].attrs["units"] == "rad s-1" and "config_sha256" in m.attrs
    with xr.open_dataset(tmp_path / "results" / "toy" / "lqr.nc") as q:
        np.testing.assert_array_equal(q["V"].values, [1.0, 5.0, 9.0])
        assert q.sizes["V_fine"] == 21
        assert json.loads(q.attrs["config_slice"])["R_diag"] == [1.0, 1.0]
    # one modes job and one lqr job for every vehicle (issue 27): one log and one benchmark file each
    assert (tmp_path / "logs" / "lqr.log").exists() and "results/toy/lqr.nc" in (tmp_path / "logs" / "lqr.log").read_text()
    assert (tmp_path / "benchmarks" / "out" / "modes.tsv").exists()
    # a bad config key fails with a one-line message naming it
    cfg = (tmp_path / "config.yaml").read_text().replace("z: 0.1", "h: 0.1")
    (tmp_path / "config.yaml").write_text(cfg)
    run = subprocess.run([*snakemake, "--cores", "1", "-q", "-R", "lqr"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert run.returncode != 0
    assert "ERROR: config toy.lqr.Q_diag names state(s) ['h']" in run.stderr + run.stdout


@SETTINGS
@given(st.lists(st.floats(-2.0, 16.0), min_size=1, max_size=20))
def test_schedule_scalar_lookup_equals_the_array_lookup(Vs):
    # the simulation's scalar path (precomputed grid lists, bisect) gives the array path's numbers
    lin = toy_linear(N=7)
    s = vc_schedule.GainSchedule(sweep="V", grid=lin["V"].values, K=np.random.default_rng(3).standard_normal((7, 2, 5)),
                                 state_names=tuple(STATES), input_names=tuple(INPUTS),
                                 x_trim=lin["x_trim"].values, u_trim=lin["u_trim"].values)
    Vs = Vs + list(lin["V"].values[:3])
    K_arr = s.gain(np.array(Vs))
    x_arr, u_arr = s.trim(np.array(Vs))
    for j, V in enumerate(Vs):
        np.testing.assert_array_equal(s.gain(float(V)), K_arr[j])
        xt, ut = s.trim(float(V))
        np.testing.assert_array_equal(xt, x_arr[j])
        np.testing.assert_array_equal(ut, u_arr[j])
