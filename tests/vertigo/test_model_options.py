"""Model options of issue 10: Glauert N_p law, N_p at the hub (pitch-rate term), elevon-lift switch,
constant-voltage (power-command) thrust. Closed forms and hand values."""
from dataclasses import replace

import numpy as np
import pytest

from vtolstudy.vertigo.aero import WingCoefficients
from vtolstudy.vertigo.dynamics import DynamicParams, linearize, state_derivative, thrust_of, trim_state
from vtolstudy.vertigo.params import vertigo_params
from vtolstudy.vertigo.trim import (
    VertigoParams, glauert_bracket, hover_guess, normal_force, propeller_normal_force, solve_point, speed_grid, sweep,
)

C = WingCoefficients(2.6, 1.25, 0.054, 0.29, 0.25, 0.4, 0.54, 1.1, -0.32)
P = VertigoParams(1.6, 9.81, 1.225, 0.5, 0.5, 0.145, 0.2, k_N=0.44, eta=0.57)
DYN = DynamicParams(Iy=0.05, Cm_q=-0.5)
POWER = DynamicParams(Iy=0.05, Cm_q=-0.5, thrust_input="power")


def _trim(p, V):
    pt = solve_point(V, hover_guess(V, p, C), p, C)
    assert pt.converged
    T, a, *_ = pt.z
    return pt, trim_state(V, a, T, pt.z[8], p, DYN)


def test_glauert_bracket_ends():
    # 1 at hover, 1/2 as v -> infinity, 1 - 1/(2 sqrt 5) at v = 1 (hand value 0.7764)
    assert glauert_bracket(0.0) == 1.0
    assert glauert_bracket(1e8) == pytest.approx(0.5, abs=1e-8)
    assert glauert_bracket(1.0) == pytest.approx(0.776393, abs=1e-6)


def test_glauert_law_hand_value_and_momentum_law_unchanged():
    T, w, V, a, rho, A = 16.0, 4.0, 5.0, np.radians(30.0), 1.225, np.pi * 0.25**2 / 4 * 4
    w0 = np.sqrt(T / (2 * rho * A))
    v = V / w0
    hand = 0.3 * T * (v * np.sin(a)) * ((V * np.cos(a) + w) / w0) * (1 - v / (2 * np.sqrt(v * v + 4)))
    assert propeller_normal_force(T, w, V, a, 0.3, "glauert", rho, A) == pytest.approx(hand, rel=1e-12)
    assert propeller_normal_force(T, w, V, a, 0.3) == pytest.approx(normal_force(T, w, V, a, 0.3), rel=1e-14)
    # small alpha: Glauert's form is linear in alpha (the printed N_p ~ alpha T)
    n1, n2 = (propeller_normal_force(T, w, V, np.radians(d), 0.3, "glauert", rho, A) for d in (0.5, 1.0))
    assert n2 / n1 == pytest.approx(2.0, rel=1e-3)
    with pytest.raises(ValueError, match="normal_force_law 'ribner' is not known"):
        propeller_normal_force(T, w, V, a, 0.3, "ribner")


@pytest.mark.parametrize("law", ["kN_momentum", "glauert"])
def test_hub_term_adds_pitch_damping_closed_form_at_hover(law):
    # N_p at the hub sees w - x_p q: dN_p/dq = -x_p dN_p/dw_plane, so M_q gains -x_p^2 dN_p/dv_plane / Iy
    # (negative: a damping) and Z_q gains +x_p dN_p/dv_plane / m. Nothing else of A changes.
    p = replace(P, np_law=law, k_N=0.44 if law == "kN_momentum" else 0.35)
    pt, (x0, u0) = _trim(p, 0.1)
    T, a, w = pt.z[0], pt.z[1], pt.z[4]
    A_off = linearize(x0, u0, p, C, DYN)[0]
    A_on = linearize(x0, u0, replace(p, np_hub=True), C, DYN)[0]
    w0 = np.sqrt(T / (2 * p.rho * p.disk_area))
    V = 0.1
    if law == "kN_momentum":
        dN = p.k_N * T / (2 * w)  # closed form of dN_p/dv_plane
    else:
        v = V / w0
        dN = p.k_N * T / w0 * (V * np.cos(a) + w) / w0 * (1 - v / (2 * np.sqrt(v * v + 4)))
    dMq = A_on[2, 2] - A_off[2, 2]
    assert dMq == pytest.approx(-p.x_prop**2 * dN / DYN.Iy, rel=1e-6)
    assert dMq < -0.3  # about -0.44 s-1 at the baseline k_N: comparable with the aerodynamic M_q
    assert A_on[1, 2] - A_off[1, 2] == pytest.approx(p.x_prop * dN / p.mass, rel=1e-6)
    other = np.ones((5, 5), bool)
    other[[1, 2], 2] = False
    assert np.allclose(A_on[other], A_off[other], atol=1e-12)
    # an equilibrium stays an equilibrium (q = 0)
    assert np.max(np.abs(state_derivative(x0, u0, replace(p, np_hub=True), C, DYN))) < 1e-9


def test_constant_voltage_heave_root_negative_closed_form():
    # P = T (u + w_i) fixed: at hover dT/du = -T / (3 w0), so X_u = -T/(3 m w0) < 0 (thrust command: ~0)
    pt, _ = _trim(P, 0.1)
    T, a = pt.z[0], pt.z[1]
    x0, u0 = trim_state(0.1, a, T, pt.z[8], P, POWER)
    A = linearize(x0, u0, P, C, POWER)[0]
    w0 = np.sqrt(T / (2 * P.rho * P.disk_area))
    h = 1e-6
    dTdu = (thrust_of(x0 + [h, 0, 0, 0, 0], u0, P, POWER) - thrust_of(x0 - [h, 0, 0, 0, 0], u0, P, POWER)) / (2 * h)
    assert dTdu == pytest.approx(-T / (3 * w0), rel=0.01)  # V = 0.1 m/s, not exactly hover
    # the wing in the slipstream gives back part of it (V_R = u + 2 w_i falls with u): X_u stays negative
    assert -T / (3 * P.mass * w0) < A[0, 0] < 0.8 * (-T / (3 * P.mass * w0))
    eig = np.linalg.eigvals(A)
    heave = eig[np.argmin(np.abs(eig - A[0, 0]))]
    assert abs(heave.imag) < 1e-9 and heave.real < -0.3
    x1, u1 = trim_state(0.1, a, T, pt.z[8], P, DYN)
    assert abs(linearize(x1, u1, P, C, DYN)[0][0, 0]) < 0.05


def test_no_elevon_lift_changes_lift_not_moment():
    p0 = P
    p1 = replace(P, elevon_lift=False)
    pt = sweep(speed_grid(0.1, 8.0, 0.5), p0, C)[-1]
    assert pt.converged
    x0, u0 = trim_state(8.0, pt.z[1], pt.z[0], pt.z[8], p0, DYN)
    u = u0 + np.array([0.0, 0.1])
    d0 = state_derivative(x0, u, p0, C, DYN)
    d1 = state_derivative(x0, u, p1, C, DYN)
    # the heave force loses C_Ldm dm: dZ = +q A C_Ldm dm cos(alpha_w) / m, so w' grows without it
    assert d1[1] > d0[1] + 1e-3
    assert d1[2] == pytest.approx(d0[2], abs=1e-12)  # the moment has no C_L term (Lamar C_m, C_m dm)
    assert solve_point(8.0, pt.z, p1, C).converged


def test_model_options_from_config_values():
    params = {"mass": 1.6, "g": 9.81, "rho": 1.225, "prop_diameter": 0.5, "ref_length": 0.5, "x_cg": 0.145,
              "x_prop": 0.2}
    p = vertigo_params(params, "linear", 0.4, 0.6, {"normal_force_law": "glauert", "hub_pitch_rate": True,
                                                  "elevon_lift": False})
    assert (p.np_law, p.np_hub, p.elevon_lift) == ("glauert", True, False)
    q = vertigo_params(params, "linear", 0.4, 0.6)
    assert (q.np_law, q.np_hub, q.elevon_lift) == ("kN_momentum", False, True)
    with pytest.raises(ValueError, match=r"\['hub'\] are not known"):
        vertigo_params(params, "linear", 0.4, 0.6, {"hub": True})
    with pytest.raises(ValueError, match="normal_force_law 'x' is not known"):
        vertigo_params(params, "linear", 0.4, 0.6, {"normal_force_law": "x"})
