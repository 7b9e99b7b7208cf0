from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from vtolstudy.vertigo.trim import (
    VertigoParams, complete_state, electrical_power, normal_force, residuals, solve_point, speed_grid, sweep,
    sweep_dataset
)


def test_speed_grid():
    g = speed_grid(0.1, 13.0, 0.2)
    assert g[0] == 0.1 and g[-1] == 13.0 and len(g) == 66
    assert np.allclose(np.diff(g[:-1]), 0.2)
    with pytest.raises(ValueError, match="V_step must be > 0"):
        speed_grid(0.1, 13.0, 0.0)
    with pytest.raises(ValueError, match="V_step must be > 0"):
        speed_grid(0.1, 13.0, -0.2)
    with pytest.raises(ValueError, match="V_start"):
        speed_grid(5.0, 1.0, 0.2)


def test_bad_params():
    with pytest.raises(ValueError, match="vertigo.params.mass"):
        VertigoParams(mass=-1.6, g=9.81, rho=1.225, prop_diameter=0.5, ref_length=0.5, x_cg=0.145, x_prop=0.2, k_N=0.4)
    with pytest.raises(ValueError, match="lift_law"):
        VertigoParams(mass=1.6, g=9.81, rho=1.225, prop_diameter=0.5, ref_length=0.5, x_cg=0.145, x_prop=0.2, k_N=0.4,
                      lift_law="cubic")


def test_normal_force_and_power_hand_values():
    # N_p = k T V sin(a) / (2 w): k=0.5, T=10, V=4, a=30deg, w=2 -> 0.5*10*4*0.5/4 = 2.5 N
    assert normal_force(10.0, 2.0, 4.0, np.radians(30), 0.5) == pytest.approx(2.5)
    assert normal_force(10.0, 2.0, 0.0, np.radians(30), 0.5) == 0.0
    # P = T (V cos a + w)/eta: 10 (4*cos 60 + 2)/0.5 = 80 W
    assert electrical_power(10.0, 2.0, 4.0, np.radians(60), 0.5) == pytest.approx(80.0)


def test_hover_limit_closed_form(params, coef):
    # at V -> 0, alpha -> 90 deg, no elevon, no N_p: the slipstream V_R = 2 w0 gives q_R A = T,
    # so the wing's drag is T CD0 along -x and T (1 - CD0) = m g
    p = replace(params, k_N=0.0)
    V = 1e-3
    pt = solve_point(V, complete_state(p.mass * p.g, np.radians(89.9), 0.0, V, p, coef), p, coef)
    assert pt.converged
    T, a = pt.z[0], pt.z[1]
    assert np.degrees(a) == pytest.approx(90.0, abs=0.05)
    # slipstream V_R = 2 w0, q_R A = 1/2 rho 4 T/(2 rho A) A = T: drag = T CD0 along -x
    assert T == pytest.approx(p.mass * p.g / (1 - coef.CD0), rel=1e-3)


def test_sweep_converges_with_small_residual(params, coef):
    pts = sweep(speed_grid(0.1, 13.0, 0.2), params, coef, tol=1e-10)
    assert all(pt.converged for pt in pts)
    assert max(pt.residual for pt in pts) <= 1e-10
    ds = sweep_dataset(pts, params, coef)
    for v in ("alpha", "alpha_w", "alpha_s", "thrust", "w_induced", "V_R", "delta_m", "CL", "CD", "N_p", "power",
              "residual", "converged"):
        assert v in ds and "units" in ds[v].attrs
    # every stored point satisfies the 10 equations
    z = np.array([pts[10].z])[0]
    assert np.linalg.norm(residuals(z, pts[10].V, params, coef)) <= 1e-10
    # continuity of the branch: pitch decreases monotonically from hover to cruise
    assert np.all(np.diff(ds["alpha"].values) < 0)


def test_unconverged_point_is_flagged_not_dropped(params, coef):
    # an impossible equilibrium: a very heavy vehicle at a high speed grid cannot be continued from hover
    heavy = replace(params, mass=200.0)
    pts = sweep(np.array([0.1, 30.0]), heavy, coef, tol=1e-10, max_iter=5)
    ds = sweep_dataset(pts, heavy, coef)
    assert ds.sizes["V"] == 2
    assert ds["converged"].dtype == bool
    # issue 18: the case above converges at both points, so a mutant flagging every point converged passed.
    # A point that really fails: two Newton iterations cannot reach the 8 m/s equilibrium from hover
    pts = sweep(np.array([0.1, 8.0]), params, coef, tol=1e-10, max_iter=2)
    ds = sweep_dataset(pts, params, coef)
    assert ds.sizes["V"] == 2                                   # kept, not dropped
    assert ds["converged"].values.tolist() == [True, False]     # and flagged
    assert float(ds["residual"].values[1]) > 1e-10 >= float(ds["residual"].values[0])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(V=st.floats(min_value=0.2, max_value=12.0))
def test_solution_satisfies_explicit_relations(params, coef, V):
    pts = sweep(np.array([0.1, V]) if V > 0.1 else np.array([V]), params, coef)
    pt = pts[-1]
    assert pt.converged
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = pt.z
    full = complete_state(T, a, dm, V, params, coef)
    assert np.allclose(full, pt.z, atol=1e-8)
