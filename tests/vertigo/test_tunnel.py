"""The sec. 3.0 wind-tunnel condition (vtolstudy.vertigo.tunnel): forces balanced, flaps fixed, moment free."""
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from vtolstudy.vertigo.aero import cm_total
from vtolstudy.vertigo.trim import complete_state, residuals, speed_grid, sweep
from vtolstudy.vertigo.tunnel import (
    pitching_moment, solve_tunnel_point, tunnel_dataset, tunnel_residuals, tunnel_sweep
)


def test_sweep_flags_and_moment(params, coef):
    pts = tunnel_sweep(speed_grid(0.1, 13.0, 0.2), params, coef)
    ds = tunnel_dataset(pts, params, coef)
    assert ds.sizes["V"] == 66 and bool(ds["converged"].all())
    assert float(ds["residual"].max()) <= 1e-10
    assert np.all(ds["delta_m"].values == 0.0)                 # flaps fixed at 0 deg
    for v in ("M_cg", "Cm_cg", "prop_vertical_share", "alpha", "power", "converged"):
        assert "units" in ds[v].attrs
    # the moment is computed, not balanced: nonzero along the transition
    assert np.abs(ds["M_cg"].values[5:]).min() > 1e-3
    # and it is the left-hand side of Fig. 19's ninth equation, by hand at one point
    pt = pts[30]
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = pt.z
    hand = (0.5 * params.rho * VR**2 * params.ref_length * params.disk_area * cm_total(aw, 0.0, coef, params.x_cg,
            params.ref_length) + params.x_prop * params.k_N * T / (2 * w) * pt.V * np.sin(a))
    assert float(ds["M_cg"][30]) == pytest.approx(hand, rel=1e-12)
    assert float(ds["M_cg"][30]) == pytest.approx(residuals(pt.z, pt.V, params, coef)[8], rel=1e-12)


def test_fixing_the_trim_elevon_gives_back_the_trim_point(params, coef):
    """With delta_m fixed at the trimmed value, the 9 force equations recover the trim point and the
    moment vanishes: the tunnel system is Fig. 19 less its moment equation."""
    V = 7.3
    tr = sweep(np.array([0.1, 3.0, V]), params, coef)[-1]
    assert tr.converged
    z9 = np.delete(tr.z, 8) * (1 + 1e-3)
    pt = solve_tunnel_point(V, z9, params, coef, delta_m=tr.z[8])
    assert pt.converged
    assert np.allclose(pt.z, tr.z, atol=1e-8)
    assert pitching_moment(pt.z, V, params, coef) == pytest.approx(0.0, abs=1e-9)


def test_elevon_lift_lowers_the_trimmed_attitude(params, coef):
    """Trimmed, a positive elevon adds lift C_Ldm dm, so less alpha is needed than with flaps at 0."""
    grid = speed_grid(0.1, 13.0, 0.2)
    trim = sweep(grid, params, coef)
    tun = tunnel_sweep(grid, params, coef)
    i = int(np.argmin(np.abs(grid - 9.0)))
    assert trim[i].z[8] > 0 and tun[i].z[1] > trim[i].z[1]


def test_hover_limit_closed_form(params, coef):
    # V -> 0: alpha -> 90 deg and T (1 - CD0) = m g as in the trim (no elevon needed there)
    p = replace(params, k_N=0.0)
    V = 1e-3
    pt = solve_tunnel_point(V, np.delete(complete_state(p.mass * p.g, np.radians(89.9), 0.0, V, p, coef), 8), p, coef)
    assert pt.converged and pt.z[0] == pytest.approx(p.mass * p.g / (1 - coef.CD0), rel=1e-3)


def test_bad_grid_and_angle(params, coef):
    with pytest.raises(ValueError, match="strictly increasing"):
        tunnel_sweep(np.array([1.0, 0.5]), params, coef)
    with pytest.raises(ValueError, match="delta_m"):
        tunnel_sweep(np.array([1.0]), params, coef, delta_m=float("nan"))


def test_unconverged_point_is_kept_and_flagged(params, coef):
    # a nose-up flap near hover needs alpha beyond 90 deg to balance the forces: a non-physical root
    pts = tunnel_sweep(np.array([0.2, 0.3]), params, coef, delta_m=np.radians(-3.0))
    ds = tunnel_dataset(pts, params, coef)
    assert ds.sizes["V"] == 2 and ds["converged"].dtype == bool and not bool(ds["converged"][0])
    assert "non-physical" in pts[0].message


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(V=st.floats(min_value=0.2, max_value=12.5), dm_deg=st.floats(min_value=0.0, max_value=5.0))
def test_solution_satisfies_the_force_equations(params, coef, V, dm_deg):
    pts = tunnel_sweep(np.array([0.1, V]), params, coef, delta_m=np.radians(dm_deg))
    pt = pts[-1]
    assert pt.converged
    assert pt.z[8] == pytest.approx(np.radians(dm_deg))
    assert np.linalg.norm(tunnel_residuals(np.delete(pt.z, 8), V, params, coef, np.radians(dm_deg))) <= 1e-10
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = pt.z
    assert np.allclose(complete_state(T, a, dm, V, params, coef), pt.z, atol=1e-8)
