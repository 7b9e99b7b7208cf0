import numpy as np
import pandas as pd
import pytest

from pathlib import Path

from vtolstudy.claims.table import calibration_target, eigen_targets, fit_target
from vtolstudy.vertigo.identify import (EIG13_TARGETS, degrees_of_freedom, eigen_residuals, fit_dynamics, fit_eta,
                                       fit_k_N, max_elevon)
from vtolstudy.vertigo.trim import speed_grid


def test_eigen_residuals_match_by_class():
    eigs = np.array([-10.0, 6.0, -0.5 + 1.0j, -0.5 - 1.0j, 0.0])
    targets = [{"kind": "real", "value": -9.9 + 0j, "sigma": 0.1},
               {"kind": "complex", "value": -0.46 + 1.13j, "sigma": 0.01}]
    r, m = eigen_residuals(eigs, targets)
    assert m[0] == -10.0 and m[1] == -0.5 + 1.0j
    assert r == pytest.approx([-1.0, -4.0, -13.0])  # one residual per real target, no padding zero


def test_fit_dynamics_recovers_known_parameters():
    # a 2nd-order pitch model: theta'' = (M_a theta + c q)/Iy -> eigenvalues from Iy, Cm_q
    Ma = -4.0

    def system(Iy, Cmq):
        return np.array([[0.0, 1.0], [Ma / Iy, 2.0 * Cmq / Iy]])

    truth = np.linalg.eigvals(system(0.2, -0.3))
    lam = truth[np.argmax(truth.imag)]
    targets = [{"kind": "complex", "value": complex(lam.real, abs(lam.imag)), "sigma": 0.01}]
    fit = fit_dynamics(system, targets, [(0.05, -1.0), (0.5, -0.05)], ((0.01, 1.0), (-5.0, 0.0)))
    assert fit["Iy"] == pytest.approx(0.2, rel=1e-6)
    assert fit["Cm_q"] == pytest.approx(-0.3, rel=1e-6)
    assert fit["jac_rank"] == 2 and fit["cost"] < 1e-12


def test_fit_dynamics_bad_bounds():
    with pytest.raises(ValueError, match="Iy.bounds"):
        fit_dynamics(lambda a, b: np.eye(2), [], [(0.1, -1)], ((-1.0, 1.0), (-5.0, 0.0)))


def test_k_N_fit_reproduces_its_target(params, coef):
    grid = speed_grid(0.1, 13.0, 0.5)
    fit = fit_k_N(10.0, 1.0, grid, params, coef, (0.0, 3.0))
    assert max_elevon(fit["value"], grid, params, coef) == pytest.approx(10.0, abs=1e-6)
    assert fit["stderr"] > 0
    with pytest.raises(ValueError, match="does not bracket"):
        fit_k_N(500.0, 1.0, grid, params, coef, (0.0, 0.1))


def test_eta_closed_form():
    z = np.array([16.0, np.radians(88), 0, 0, 5.0, 0, 0, 0, 0, 0])
    fit = fit_eta(160.0, 10.0, z, 0.0)
    assert fit["value"] == pytest.approx(16.0 * 5.0 / 160.0)


def test_eta_outside_its_configured_bounds_is_refused_naming_the_key():
    """The closed-form eta (here 80/160 = 0.5) must lie in vertigo.propulsion.eta.bounds (issue 31):
    inside, it is returned; outside, the fit says it hit a bound instead of returning it."""
    z = np.array([16.0, np.radians(88), 0, 0, 5.0, 0, 0, 0, 0, 0])
    assert fit_eta(160.0, 10.0, z, 0.0, (0.05, 1.0))["value"] == pytest.approx(0.5)
    with pytest.raises(ValueError, match=r"vertigo\.propulsion\.eta\.bounds \[0\.6, 1\.0\]"):
        fit_eta(160.0, 10.0, z, 0.0, (0.6, 1.0))
    with pytest.raises(ValueError, match="eta = 0.0500"):
        fit_eta(1600.0, 10.0, z, 0.0, (0.06, 1.0))


def test_calibration_target_refuses_validation_claims():
    claims = pd.DataFrame({"claim_id": ["A", "B"], "role": ["calibration", "validation"],
                           "value": [1.0, 2.0], "tolerance": [0.1, 0.1]})
    assert calibration_target(claims, "A") == (1.0, 0.1)
    with pytest.raises(ValueError, match="only 'calibration'"):
        calibration_target(claims, "B")
    with pytest.raises(ValueError, match="not in the claims table"):
        calibration_target(claims, "C")


CLAIMS_CSV = Path(__file__).resolve().parents[2] / "data" / "published" / "claims_vertigo.csv"


def test_identification_counts_its_dof_on_the_real_targets():
    """Issue 18: the 13 m/s fit has 2 real targets (1 residual each) and 1 complex pair (2 residuals):
    4 informative residuals, 2 parameters, 2 degrees of freedom; V001-EIG13-ZERO is not a target."""
    claims = pd.read_csv(CLAIMS_CSV)
    targets = eigen_targets(claims, EIG13_TARGETS)
    assert [t["claims"] for t in targets] == ["V001-EIG13-1", "V001-EIG13-2", "V001-EIG13-3RE,V001-EIG13-3IM"]
    assert degrees_of_freedom(targets, 2) == (4, 2)  # by hand: 1 + 1 + 2 = 4; 4 - 2 = 2
    # the residual vector has exactly those 4 entries and none is zero by construction
    eigs = np.array([-9.0, 6.5, -0.3 + 1.0j, -0.3 - 1.0j, 0.0])
    r, _ = eigen_residuals(eigs, targets)
    assert r.size == 4 and np.all(r != 0)
    assert r == pytest.approx([0.9 / 0.05, 0.52 / 0.005, 0.16 / 0.005, -0.13 / 0.005])
    # the structural zero is refused as a fit target (it is listed calibration in the table)
    with pytest.raises(ValueError, match="structural"):
        fit_target(claims, "V001-EIG13-ZERO")
    with pytest.raises(ValueError, match="structural"):
        eigen_targets(claims, list(EIG13_TARGETS) + [("real", "V001-EIG13-ZERO", None)])


def test_chi2_reduced_divides_by_the_dof_and_does_not_scale_the_covariance():
    """A misfit (targets no (Iy, Cm_q) meets) gives chi2_red = chi2 / (residuals - 2) and leaves the
    covariance at (J^T J)^-1, the tolerances' own (no chi-square scaling, issue 18)."""
    Ma = -4.0

    def system(Iy, Cmq):
        return np.array([[0.0, 1.0, 0.0], [Ma / Iy, 2.0 * Cmq / Iy, 0.0], [0.0, 0.0, -1.0 / Iy]])

    # complex pair of (0.2, -0.3) and a real root inconsistent with it (the third state's -1/Iy = -5)
    lam = np.linalg.eigvals(system(0.2, -0.3)[:2, :2])
    lam = lam[np.argmax(lam.imag)]
    targets = [{"kind": "complex", "value": complex(lam.real, abs(lam.imag)), "sigma": 0.01},
               {"kind": "real", "value": complex(-3.0, 0.0), "sigma": 0.1}]
    fit = fit_dynamics(system, targets, [(0.05, -1.0), (0.2, -0.3), (0.5, -0.05)], ((0.01, 1.0), (-5.0, 0.0)))
    assert fit["n_residuals"] == 3 and fit["dof"] == 1
    r = np.asarray(fit["residuals"])
    assert fit["chi2"] == pytest.approx(float(r @ r), rel=1e-9) and fit["chi2"] > 1
    assert fit["chi2_reduced"] == pytest.approx(fit["chi2"] / 1)
    # covariance from the Jacobian alone: a mutant that scales it by chi2_red would be chi2 times larger
    eps = 1e-6
    z = np.array([np.log(fit["Iy"]), np.log(-fit["Cm_q"] + eps)])

    def fun(zz):
        return eigen_residuals(np.linalg.eigvals(system(np.exp(zz[0]), -(np.exp(zz[1]) - eps))), targets)[0]

    J = np.column_stack([(fun(z + h) - fun(z - h)) / 2e-6 for h in np.eye(2) * 1e-6])
    assert np.asarray(fit["covariance_log"]) == pytest.approx(np.linalg.pinv(J.T @ J), rel=1e-3)
