import numpy as np
import pandas as pd
import pytest

from vtolstudy.claims.table import calibration_target
from vtolstudy.vertigo.identify import eigen_residuals, fit_dynamics, fit_eta, fit_k_N, max_elevon
from vtolstudy.vertigo.trim import speed_grid


def test_eigen_residuals_match_by_class():
    eigs = np.array([-10.0, 6.0, -0.5 + 1.0j, -0.5 - 1.0j, 0.0])
    targets = [{"kind": "real", "value": -9.9 + 0j, "sigma": 0.1},
               {"kind": "complex", "value": -0.46 + 1.13j, "sigma": 0.01}]
    r, m = eigen_residuals(eigs, targets)
    assert m[0] == -10.0 and m[1] == -0.5 + 1.0j
    assert r == pytest.approx([-1.0, 0.0, -4.0, -13.0])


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


def test_calibration_target_refuses_validation_claims():
    claims = pd.DataFrame({"claim_id": ["A", "B"], "role": ["calibration", "validation"],
                           "value": [1.0, 2.0], "tolerance": [0.1, 0.1]})
    assert calibration_target(claims, "A") == (1.0, 0.1)
    with pytest.raises(ValueError, match="only 'calibration'"):
        calibration_target(claims, "B")
    with pytest.raises(ValueError, match="not in the claims table"):
        calibration_target(claims, "C")
