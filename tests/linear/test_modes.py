"""vtolstudy.linear.modes and .tracking: damping quantities against closed forms and python-control,
eigenvalues of the stored matrices, continuous mode tracking, skipped points."""
import json

import control as ct
import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays
from scipy.optimize import linear_sum_assignment

from vtolstudy.linear import mode_names as modes_names
from vtolstudy.linear import modes, tracking

SETTINGS = settings(max_examples=40, deadline=None, derandomize=True)
finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


def second_order(wn, zeta):
    return np.array([[0.0, 1.0], [-wn**2, -2.0 * zeta * wn]])


def swept(mats, values, name="V", units="m s-1", states=None):
    mats = np.asarray(mats, dtype=float)
    n = mats.shape[1]
    states = states or [f"s{i}" for i in range(n)]
    return xr.DataArray(mats, dims=(name, "state", "state_in"),
                        coords={name: (name, np.asarray(values, float), {"units": units}),
                                "state": states, "state_in": states})


def pair_up(a, b):
    """Match two eigenvalue lists (any order) by minimum distance; return b reordered."""
    a, b = np.asarray(a), np.asarray(b)
    r, c = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    return b[c[np.argsort(r)]]


# ------------------------------------------------------------------ closed forms
@SETTINGS
@given(wn=st.floats(0.1, 50.0), zeta=st.floats(-0.95, 0.95))
def test_second_order_closed_form(wn, zeta):
    t = modes.eig_table(second_order(wn, zeta))
    np.testing.assert_allclose(t["wn"], [wn, wn], rtol=1e-9)
    np.testing.assert_allclose(t["zeta"], [zeta, zeta], rtol=1e-7, atol=1e-9)
    wd = wn * np.sqrt(1.0 - zeta**2)
    np.testing.assert_allclose(np.sort(t["eig_imag"]), [-wd, wd], rtol=1e-8)
    np.testing.assert_allclose(t["period"], 2 * np.pi / wd, rtol=1e-8)
    if abs(zeta) > 1e-6:
        # t = ln2 / Re(lambda) = -ln2 / (zeta wn): time to half (< 0) when damped
        np.testing.assert_allclose(t["t_double_half"], -np.log(2) / (zeta * wn), rtol=1e-6)
        assert np.all(np.sign(t["t_double_half"]) == -np.sign(zeta))
    expected = "oscillatory stable" if zeta > 1e-6 else "oscillatory unstable" if zeta < -1e-6 else None
    if expected:
        assert list(t["label"]) == [expected, expected]


def test_real_roots_by_hand():
    t = modes.eig_table(np.diag([-2.0, 0.5, 0.0]))
    order = np.argsort(t["eig_real"])           # -2, 0, 0.5
    np.testing.assert_array_equal(t["eig_real"][order], [-2.0, 0.0, 0.5])
    np.testing.assert_array_equal(t["zeta"][order][[0, 2]], [1.0, -1.0])
    assert np.isnan(t["zeta"][order][1])          # 0/0, as control.damp
    assert np.all(np.isinf(t["period"]))
    np.testing.assert_allclose(t["t_double_half"][order][[0, 2]], [-np.log(2) / 2, np.log(2) / 0.5])
    assert np.isinf(t["t_double_half"][order][1])
    assert list(t["label"][order]) == ["subsidence", "neutral", "divergence"]


def test_pure_imaginary_pair_is_neutral():
    t = modes.eig_table(second_order(2.0, 0.0))
    assert list(t["label"]) == ["oscillatory neutral"] * 2
    assert np.all(np.isinf(t["t_double_half"]))
    np.testing.assert_allclose(t["period"], np.pi)


def test_eig_table_rejects_bad_matrices():
    with pytest.raises(ValueError, match="square"):
        modes.eig_table(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="non-finite"):
        modes.eig_table(np.array([[np.nan, 0], [0, 1]]))


# ------------------------------------------------------------------ python-control
@SETTINGS
@given(arrays(float, st.tuples(st.integers(1, 6)).map(lambda t: (t[0], t[0])), elements=finite))
def test_damp_table_equals_control_damp(A):
    with np.errstate(invalid="ignore", divide="ignore"):     # control divides 0/0 for lambda = 0
        wn_c, zeta_c, poles_c = ct.damp(ct.ss(A, np.zeros((A.shape[0], 1)), np.zeros((1, A.shape[0])), 0),
                                        doprint=False)
    df = modes.damp_table(A)
    eig = df["eigenvalue"].to_numpy()
    r, c = linear_sum_assignment(np.abs(poles_c[:, None] - eig[None, :]))
    c = c[np.argsort(r)]
    np.testing.assert_allclose(eig[c], poles_c, atol=1e-9 * max(1, np.abs(poles_c).max()))
    np.testing.assert_allclose(df["frequency"].to_numpy()[c], wn_c, rtol=1e-9, atol=1e-9)
    ok = wn_c > 1e-6 * max(1.0, wn_c.max())          # zeta is ill-conditioned at |lambda| ~ 0
    np.testing.assert_allclose(df["damping"].to_numpy()[c][ok], zeta_c[ok], rtol=1e-6, atol=1e-6)
    assert list(df.columns) == ["eigenvalue", "damping", "frequency", "period", "t_double_half",
                                "label", "dominant_state", "mode_name"]


def test_damp_table_dominant_state_and_names():
    A = np.array([[-1.0, 0.0], [0.0, -3.0]])
    df = modes.damp_table(A, ["u", "q"])
    assert list(df["dominant_state"]) == ["u", "q"]         # ascending frequency
    with pytest.raises(ValueError, match="state_names"):
        modes.damp_table(A, ["u"])


# ------------------------------------------------------------------ sweep
@SETTINGS
@given(arrays(float, st.tuples(st.integers(1, 5), st.integers(1, 5)).map(lambda t: (t[0], t[1], t[1])),
              elements=finite))
def test_stored_eigenvalues_are_those_of_stored_A(mats):
    A = swept(mats, np.arange(mats.shape[0]) * 0.5)
    ds = modes.modal_analysis(A)
    for k in range(mats.shape[0]):
        stored = ds["eig_real"].values[k] + 1j * ds["eig_imag"].values[k]
        ref = np.linalg.eigvals(mats[k])
        np.testing.assert_allclose(np.sort_complex(stored), np.sort_complex(ref), atol=1e-12)
        # conjugate_of points at the conjugate
        p = ds["conjugate_of"].values[k]
        for i, j in enumerate(p):
            if j >= 0:
                assert stored[j] == np.conj(stored[i])


def crossing_family(s, T):
    """Two real roots crossing at s=0.5 and two oscillatory pairs whose |lambda|
    ordering swaps, hidden by a fixed similarity T."""
    curves = [-2.0 + s, -1.0 - s, -0.2 + 1j * (1 + s), -0.2 - 1j * (1 + s),
              -0.3 + 1j * (2 - s), -0.3 - 1j * (2 - s)]
    D = np.zeros((6, 6))
    D[0, 0], D[1, 1] = curves[0].real, curves[1].real
    for k, c in ((2, curves[2]), (4, curves[4])):
        D[k:k + 2, k:k + 2] = [[c.real, c.imag], [-c.imag, c.real]]
    return T @ D @ np.linalg.inv(T), np.array(curves, dtype=complex)


@pytest.mark.parametrize("npts", [41, 40])      # 41 includes the exact crossing s = 0.5
def test_tracking_is_continuous_across_crossings(npts):
    rng = np.random.default_rng(7)
    T = np.eye(6) + 0.3 * rng.standard_normal((6, 6))
    s = np.linspace(0.0, 1.0, npts)
    fam = [crossing_family(x, T) for x in s]
    A = swept([f[0] for f in fam], s, name="theta", units="degree")
    ds = modes.modal_analysis(A)
    branch = ds["eig_real"].values + 1j * ds["eig_imag"].values
    curves = np.array([f[1] for f in fam])              # (npts, 6) analytic
    # each branch follows one analytic curve over the whole sweep
    for i in range(6):
        c = int(np.argmin(np.abs(curves[0] - branch[0, i])))
        np.testing.assert_allclose(branch[:, i], curves[:, c], atol=1e-6)
    # the test is meaningful: sorting by magnitude would jump
    by_mag = np.sort(np.abs(curves), axis=1)
    naive = np.take_along_axis(curves, np.argsort(np.abs(curves), axis=1, kind="stable"), axis=1)
    assert np.max(np.abs(np.diff(naive, axis=0))) > 0.5
    assert np.allclose(np.abs(naive), by_mag)
    # the paired branches stay conjugate partners everywhere
    p = ds["conjugate_of"].values
    assert np.all(p == p[0])
    assert ds["theta"].attrs["units"] == "degree"


def test_pair_repair_after_a_tied_assignment():
    # previous point: branches 0, 1 a pair, branch 2 real; an assignment that
    # split the pair (branch 1 got the real root, branch 2 the conjugate) is repaired
    prev = np.array([-1 + 1j, -1 - 1j, -3.0])
    row = np.array([-1.1 + 0.9j, -3.1 + 0j, -1.1 - 0.9j])
    cols = tracking._keep_pairs(np.array([0, 1, 2]), row, prev)
    np.testing.assert_array_equal(row[cols], [-1.1 + 0.9j, -1.1 - 0.9j, -3.1])


def test_tracking_bridges_skipped_points():
    rng = np.random.default_rng(3)
    T = np.eye(6) + 0.3 * rng.standard_normal((6, 6))
    s = np.linspace(0.0, 1.0, 21)
    mats = np.array([crossing_family(x, T)[0] for x in s])
    mats[9:12] = np.nan
    valid = xr.DataArray(np.isfinite(mats).all(axis=(1, 2)), dims="V", coords={"V": s})
    ds = modes.modal_analysis(swept(mats, s), valid)
    assert json.loads(ds.attrs["skipped_points"]) == pytest.approx(list(s[9:12]))
    assert ds.attrs["n_skipped"] == 3
    assert np.all(np.isnan(ds["eig_real"].values[9:12]))
    assert np.all(ds["label"].values[9:12] == "skipped")
    assert not ds["valid"].values[10] and ds["valid"].values[8]
    assert ds.sizes["V"] == 21                       # carried, not dropped
    curves = np.array([crossing_family(x, T)[1] for x in s])
    branch = ds["eig_real"].values + 1j * ds["eig_imag"].values
    ok = valid.values
    for i in range(6):
        c = int(np.argmin(np.abs(curves[0] - branch[0, i])))
        np.testing.assert_allclose(branch[ok, i], curves[ok, c], atol=1e-6)


def test_non_finite_A_names_the_point():
    mats = np.stack([np.diag([-1.0, -2.0])] * 3)
    mats[1, 0, 1] = np.inf
    with pytest.raises(ValueError, match=r"V=0\.5 m s-1.*\[s0,s1\]"):
        modes.modal_analysis(swept(mats, [0.1, 0.5, 0.9]))
    # the same point marked valid=False is carried as NaN instead
    ds = modes.modal_analysis(swept(mats, [0.1, 0.5, 0.9]), xr.DataArray([True, False, True], dims="V"))
    assert json.loads(ds.attrs["skipped_points"]) == [0.5]


def test_valid_must_match_the_sweep():
    A = swept(np.stack([np.eye(2)] * 3), [0, 1, 2])
    with pytest.raises(ValueError, match="3 entries"):
        modes.modal_analysis(A, np.array([True, False]))
    with pytest.raises(ValueError, match="dim 'V'"):
        modes.modal_analysis(A, xr.DataArray([True, True, True], dims="theta"))


def kinematic_model(V):
    """u, w, q, theta, z with z in no equation but its own: a zero eigenvalue."""
    A = np.array([[-0.1, 0.2, 0.0, -9.81, 0.0],
                  [-0.5, -2.0, V, 0.0, 0.0],
                  [0.1, -1.0, -3.0, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0, 0.0],
                  [0.0, 1.0, 0.0, -V, 0.0]])
    return A


def test_singular_A_from_kinematic_state_is_flagged_not_refused():
    V = np.array([5.0, 8.0])
    names = ["u", "w", "q", "theta", "z"]
    ds = modes.modal_analysis(swept([kinematic_model(v) for v in V], V, states=names))
    assert ds["singular"].values.all()
    assert list(ds["rank"].values) == [4, 4]
    zero = np.argmin(ds["wn"].values[0])
    assert ds["label"].values[0, zero] == "neutral"
    assert ds["dominant_state"].values[0, zero] == "z"
    assert np.isinf(ds["t_double_half"].values[0, zero]) or abs(ds["eig_real"].values[0, zero]) < 1e-12


def test_dominant_state_uses_the_state_scale():
    # eigenvector of -1 is (1, 10): w dominates in raw units, u once w is scaled by 100
    A = np.array([[-1.0, 0.0], [10.0, -2.0]])
    da = swept([A], [1.0], states=["u", "w"])
    raw = modes.modal_analysis(da, state_scale={"u": 1.0, "w": 1.0})
    scaled = modes.modal_analysis(da, state_scale={"u": 1.0, "w": 100.0})
    slow = int(np.argmin(raw["wn"].values[0]))
    assert raw["dominant_state"].values[0, slow] == "w"
    assert scaled["dominant_state"].values[0, slow] == "u"
    vec = scaled["eigvec_real"].values[0, :, slow] + 1j * scaled["eigvec_imag"].values[0, :, slow]
    np.testing.assert_allclose(vec, [1.0, 0.1])          # dominant component 1, scaled by 1/100
    with pytest.raises(ValueError, match="missing"):
        modes.modal_analysis(da, state_scale={"u": 1.0})
    with pytest.raises(ValueError, match="> 0"):
        modes.modal_analysis(da, state_scale=[1.0, 0.0])


def test_default_scale_is_the_balancing_of_A():
    import scipy.linalg
    A = kinematic_model(5.0)
    ds = modes.modal_analysis(swept([A], [5.0]))
    _, (d, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    np.testing.assert_allclose(ds["state_scale"].values, d)


def test_single_matrix_without_sweep_dim():
    names = ["u", "w", "q", "theta", "z"]
    A = xr.DataArray(kinematic_model(6.0), dims=("state", "state_in"),
                     coords={"state": names, "state_in": names})
    ds = modes.modal_analysis(A)
    assert ds["eig_real"].dims == ("mode",)
    stored = ds["eig_real"].values + 1j * ds["eig_imag"].values
    np.testing.assert_allclose(np.sort_complex(stored), np.sort_complex(np.linalg.eigvals(A.values)))
    assert ds.attrs["sweep_dim"] == "" and json.loads(ds.attrs["skipped_points"]) == []


def test_every_variable_has_units_and_long_name():
    ds = modes.modal_analysis(swept([kinematic_model(v) for v in (4.0, 5.0)], [4.0, 5.0]))
    for name in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    assert ds["eig_real"].attrs["units"] == "rad s-1"
    assert ds["period"].attrs["units"] == "s"


def test_malformed_A():
    with pytest.raises(ValueError, match="dims"):
        modes.modal_analysis(xr.DataArray(np.eye(2), dims=("a", "b")))
    bad = xr.DataArray(np.zeros((2, 2, 3)), dims=("V", "state", "state_in"))
    with pytest.raises(ValueError, match="square"):
        modes.modal_analysis(bad)


# ---------------------------------------------------------------- physical mode names, neutral loops
def _named(A, states):
    A = np.asarray(A, dtype=float)
    da = xr.DataArray(A, dims=("state", "state_in"), coords={"state": states, "state_in": states})
    m = modes.modal_analysis(da)
    return {str(n): float(w) for n, w in zip(m["mode_name"].values, m["wn"].values)}, m


AIRPLANE = [[-0.02, 0.05, 0.0, -9.8], [-0.1, -2.0, 50.0, 0.0], [0.0, -0.1, -3.0, 0.0], [0.0, 0.0, 1.0, 0.0]]


def test_separated_pairs_are_short_period_and_phugoid():
    names, m = _named(AIRPLANE, ["u", "w", "q", "theta"])
    assert set(names) == {"short period", "phugoid"}
    assert names["short period"] / names["phugoid"] >= modes_names.SEPARATION
    assert list(modes.damp_table(np.asarray(AIRPLANE), ["u", "w", "q", "theta"])["mode_name"]).count("phugoid") == 2


def test_pairs_not_separated_are_named_by_dominant_state():
    # two decoupled oscillators, u-theta at 1 rad/s and w-q at 1.5 rad/s (ratio < 3)
    A = [[-0.1, 0, 0, -1.0], [0, -0.2, 1.5, 0], [0, -1.5, -0.2, 0], [1.0, 0, 0, -0.1]]
    names, m = _named(A, ["u", "w", "q", "theta"])
    assert "short period" not in names and "phugoid" not in names
    assert set(names) <= {"surge oscillation", "heave oscillation", "pitch oscillation"}


def test_lone_pair_and_real_roots_by_state():
    # hover-like: an unstable pitch-surge pair on (u, theta) and real heave / pitch-rate roots
    A = np.diag([0.0, -0.8, -3.0, 0.0])
    A[0, 3], A[3, 0], A[0, 0], A[3, 3] = -9.81, 0.05, 0.1, 0.1
    names, m = _named(A, ["u", "w", "q", "theta"])
    assert "heave subsidence" in names and "pitch rate subsidence" in names
    assert ("phugoid" in names) or ("pitch oscillation" in names)
    names, _ = _named(np.diag([-1.0, 2.0, 0.0]), ["u", "w", "z"])
    assert set(names) == {"surge subsidence", "heave divergence", "altitude neutral"}


def test_matrices_vehicle_with_own_state_names():
    names, _ = _named([[-1.0, 2.0], [-2.0, -0.5]], ["x1", "x2"])
    assert len(names) == 1 and next(iter(names)).endswith("oscillation")


def test_stability_class_neutral_is_not_unstable():
    assert modes.stability_class([-1.0, 5e-15]) == "neutral"
    assert modes.stability_class([-1.0 + 2j, -1.0 - 2j, -1e-12 + 1j, -1e-12 - 1j]) == "neutral"
    assert modes.stability_class([-1.0, 1e-3]) == "unstable"
    assert modes.stability_class([-1.0, -2.0]) == "stable"
    assert modes.stability_class([np.nan, -1.0]) == "undefined"
    assert not modes.is_stable([-1.0, 5e-15])


def test_unweighted_integrator_closed_loop_is_neutral():
    """x2 integrates x1 and has no weight: LQR leaves its root at 0 (+-1e-17): neutral, not unstable."""
    from vtolstudy.linear.lqr import lqr_sweep
    from vtolstudy.linear.vehicle import linear_dataset
    ds = linear_dataset(np.array([[[-1.0, 0.0], [1.0, 0.0]]]), np.array([[[1.0], [0.0]]]), ["w", "z"], ["c"], [0.0])
    out = lqr_sweep(ds, np.diag([1.0, 0.0]), np.eye(1))
    assert str(out["cl_stability"].values[0]) == "neutral"
    assert abs(float(out["cl_max_real"].values[0])) < 1e-9
    out = lqr_sweep(ds, np.diag([1.0, 1.0]), np.eye(1))
    assert str(out["cl_stability"].values[0]) == "stable"


def test_hover_pair_is_a_pitch_oscillation_not_a_phugoid():
    A = np.diag([0.0, -0.8, -3.0, 0.0])
    A[0, 3], A[3, 0], A[0, 0], A[3, 3] = -9.81, 0.05, 0.1, 0.1
    da = xr.DataArray(A, dims=("state", "state_in"), coords={"state": list("uwq") + ["theta"],
                                                             "state_in": list("uwq") + ["theta"]})
    sc = {"u": 1.0, "w": 1.0, "q": 1.0, "theta": 100.0}     # u dominates the pair
    fwd = set(modes.modal_analysis(da, state_scale=sc)["mode_name"].values)
    hov = set(modes.modal_analysis(da, state_scale=sc, hover=[True])["mode_name"].values)
    assert "phugoid" in fwd and "phugoid" not in hov and "pitch oscillation" in hov
    x = np.array([[0.3, 0.1, 0.0, 0.0], [12.0, 1.0, 0.0, 0.1], [2.0, 0.0, 0.0, 0.0]])
    assert list(modes_names.hover_points(x, ["u", "w", "q", "theta"])) == [True, False, False]
    assert list(modes_names.hover_points(x, ["u", "w", "q", "theta"], ["ft s-1"] * 2 + ["rad s-1", "rad"])) \
        == [True, False, True]
