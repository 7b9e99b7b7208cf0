"""Uncertain inputs: laws, joint sampling of fitted parameters, chunks; Sobol indices (Ishigami)."""
import numpy as np
import pytest

from vtolstudy.vertigo import sensitivity, uncertainty as U

NOMINAL = {"Iy": 0.05, "Cm_q": -2.0, "Kp": 2.6, "x_prop": 0.2, "mass": 1.6}
COV = np.array([[1e-4, -1.5e-3], [-1.5e-3, 4e-2]])  # correlation -0.75
BLOCKS = [(("Iy", "Cm_q"), [0.05, -2.0], COV)]
SPEC = {"Iy": {"law": "fit"}, "Cm_q": {"law": "fit"}, "Kp": {"law": "printed"},
        "x_prop": {"law": "range", "low": 0.15, "high": 0.25}, "mass": {"law": "printed", "dist": "normal"}}


def groups():
    return U.build_groups(SPEC, NOMINAL, {"Kp": 0.05, "mass": 0.05}, BLOCKS)


@pytest.mark.parametrize("method", ["lhs", "sobol"])
def test_sampling_reproduces_the_fit_covariance(method):
    n = 4096
    s = U.draw(groups(), n, seed=7, method=method)
    X = np.stack([s["Iy"], s["Cm_q"]], axis=1)
    C = np.cov(X.T)
    # sampling error of a covariance entry: sqrt((C_ii C_jj + C_ij^2) / n); allow 4 of them
    se = np.sqrt((np.outer(np.diag(COV), np.diag(COV)) + COV**2) / n)
    assert np.all(np.abs(C - COV) <= 4 * se)
    assert np.abs(X.mean(axis=0) - [0.05, -2.0]).max() <= 4 * np.sqrt(np.diag(COV) / n).max()


def test_printed_and_range_laws():
    s = U.draw(groups(), 2000, seed=1)
    assert s["Kp"].min() >= 2.55 and s["Kp"].max() <= 2.65 and s["Kp"].max() - s["Kp"].min() > 0.099
    assert s["x_prop"].min() >= 0.15 and s["x_prop"].max() <= 0.25
    # normal law of a printed value has the uniform's variance h^2/3
    assert np.std(s["mass"]) == pytest.approx(0.05 / np.sqrt(3), rel=0.06)


def test_deterministic_and_chunks():
    a = U.draw(groups(), 100, seed=3)
    b = U.draw(groups(), 100, seed=3)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    sl = U.chunk_slices(100, 3)
    assert [s.stop - s.start for s in sl] == [33, 34, 33] and sl[0].start == 0 and sl[-1].stop == 100


def test_bad_declarations():
    with pytest.raises(ValueError, match="uncertainty.inputs.Iy is fitted jointly with Cm_q"):
        U.build_groups({"Iy": {"law": "fit"}}, NOMINAL, {}, BLOCKS)
    with pytest.raises(ValueError, match="law 'guess' is not known"):
        U.build_groups({"Kp": {"law": "guess"}}, NOMINAL, {}, BLOCKS)
    with pytest.raises(ValueError, match="no such model parameter"):
        U.build_groups({"Kq": {"law": "printed"}}, NOMINAL, {}, BLOCKS)
    with pytest.raises(ValueError, match="needs low < high"):
        U.build_groups({"x_prop": {"law": "range", "low": 0.3, "high": 0.1}}, NOMINAL, {}, BLOCKS)
    with pytest.raises(ValueError, match="no calibration artifact gives one for Kp"):
        U.build_groups({"Kp": {"law": "fit"}}, NOMINAL, {}, BLOCKS)
    with pytest.raises(ValueError, match="method 'mc' is not known"):
        U.unit_samples(10, 2, 0, "mc")
    with pytest.raises(ValueError, match="chunks"):
        U.chunk_slices(10, 0)


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def test_sobol_indices_of_ishigami_match_closed_forms():
    a, b = 7.0, 0.1
    pi = np.pi
    V1 = 0.5 * (1 + b * pi**4 / 5) ** 2
    V2 = a**2 / 8
    V13 = b**2 * pi**8 * 8 / 225
    V = V1 + V2 + V13
    S1 = np.array([V1, V2, 0.0]) / V
    ST = np.array([V1 + V13, V2, V13]) / V
    spec = {f"x{i}": {"law": "range", "low": -pi, "high": pi} for i in (1, 2, 3)}
    g = U.build_groups(spec, {f"x{i}": 0.0 for i in (1, 2, 3)}, {}, [])
    u, vals = sensitivity.design(g, 4096, seed=11)
    assert u.shape == (4096 * 5, 3)
    Y = ishigami(np.stack([vals["x1"], vals["x2"], vals["x3"]], axis=1))
    res = sensitivity.indices(g, Y, bootstrap=100, seed=2)
    assert np.all(np.abs(res["S1"][0] - S1) <= 0.03)
    assert np.all(np.abs(res["ST"][0] - ST) <= 0.03)
    assert np.all(res["S1_conf"][0] > 0) and np.all(res["S1_conf"][0] < 0.1)


def test_sobol_groups_a_correlated_block():
    g = groups()
    prob = sensitivity.problem(g)
    assert prob["groups"].count("Iy+Cm_q") == 2 and len(set(prob["groups"])) == 4
    u, vals = sensitivity.design(g, 64, seed=0)
    assert u.shape == (64 * (4 + 2), 5)
    with pytest.raises(ValueError, match="power of 2"):
        sensitivity.design(g, 100, seed=0)
    # an additive model: indices of a factor that does not enter are ~0, failed runs give NaN
    Y = vals["Kp"] * 10 + vals["x_prop"] * 0.0
    res = sensitivity.indices(g, np.stack([Y, np.where(np.arange(Y.size) == 3, np.nan, Y)], axis=1), bootstrap=50)
    assert res["ST"][0][1] > 0.9 and abs(res["ST"][0][2]) < 0.05
    assert np.all(np.isnan(res["S1"][1]))


def test_log_space_fit_block_keeps_signs_and_reproduces_its_covariance():
    cov = np.array([[0.04, 0.05], [0.05, 0.09]])
    mean = np.array([np.log(0.05), np.log(2.0 + 1e-6)])
    g = U.build_groups({"Iy": {"law": "fit"}, "Cm_q": {"law": "fit"}}, NOMINAL, {},
                       [(("Iy", "Cm_q"), mean, cov, ("exp", "negexp:1e-06"))])
    n = 4096
    s = U.draw(g, n, seed=9)
    assert np.all(s["Iy"] > 0) and np.all(s["Cm_q"] < 0)
    Z = np.stack([np.log(s["Iy"]), np.log(-s["Cm_q"] + 1e-6)], axis=1)
    se = np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov**2) / n)
    assert np.all(np.abs(np.cov(Z.T) - cov) <= 4 * se)


def test_fit_at_a_bound_is_projected_onto_the_feasible_set():
    g = U.build_groups({"Iy": {"law": "fit"}, "Cm_q": {"law": "fit"}}, NOMINAL, {},
                       [(("Iy", "Cm_q"), [0.05, 0.0], [[1e-4, 0.0], [0.0, 0.1]], ("pos", "nonpos"))])
    s = U.draw(g, 2000, seed=4)
    assert np.all(s["Cm_q"] <= 0) and np.all(s["Iy"] > 0)
    assert 0.4 < np.mean(s["Cm_q"] == 0) < 0.6  # half the estimates stick at the bound
