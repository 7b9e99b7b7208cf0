"""Ducted-fan VTOL (paper 000): BEMT, hover balance, identification, audit, extractors, pitch pulse.

Expected values are closed forms or hand arithmetic, never the paper's printed results."""
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from vtolstudy.ducted import audit as d_audit
from vtolstudy.ducted import bemt as d_bemt
from vtolstudy.ducted import hover as d_hover
from vtolstudy.ducted import linear as d_linear
from vtolstudy.ducted import pitch_pulse as d_pitch_pulse
from vtolstudy.linear.vehicle import linear_from_derivatives
from vtolstudy.linear.modes import modal_analysis

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data" / "ducted"
G = 9.81


@pytest.fixture(scope="module")
def table1():
    return pd.read_csv(DATA / "table1_parameters.csv")


@pytest.fixture(scope="module")
def table2():
    return pd.read_csv(DATA / "table2_derivatives.csv")


@pytest.fixture(scope="module")
def units(table1):
    return d_bemt.units_from_table1(table1, 0.6, 1.0)


# ------------------------------------------------------------------ BEMT at the characteristic station
def test_duct_inflow_and_ct_hand_values(units):
    _, duct, eta = units
    # sigma Cla = 0.25*5.7 = 1.425; c = 1.425/16 = 0.0890625; theta = 30 deg; r = 0.6
    c = 0.0890625
    term = 1.425 * (math.pi / 6) * 0.6 / 8          # = 0.05595962
    lam_hand = math.sqrt(c * c + term) - c          # = 0.16370567
    ct_hand = 0.5 * 1.425 * ((math.pi / 6) * 0.36 - lam_hand * 0.6)   # = 0.06431891
    out = d_bemt.duct_coefficients(duct, 0.0, eta["duct"])
    assert lam_hand == pytest.approx(0.1637057, abs=1e-7)
    assert out["lam"] == pytest.approx(lam_hand, rel=1e-12)
    assert out["F"] == 1.0
    assert out["CT_rotor"] == pytest.approx(ct_hand, rel=1e-12)
    assert ct_hand == pytest.approx(0.0643189, abs=1e-7)
    assert out["CT"] == pytest.approx(1.08 * ct_hand, rel=1e-12)


def _balance(rotor, r, lam, lam_c, F):
    """Blade-element minus momentum thrust on the annulus (zero at the BEMT inflow)."""
    return 0.5 * rotor.sigma * rotor.cla * (rotor.pitch * r * r - lam * r) - 4 * F * lam * (lam - lam_c) * r


def test_fan_inflow_solves_bemt_balance_with_prandtl_tip_loss(units):
    fan, _, eta = units
    out = d_bemt.fan_coefficients(fan, 0.0, eta["fan"])
    r = 0.6
    for lam, F, rotor, lam_c in ((out["lam_u"], out["F_u"], fan.upper, 0.0),
                                 (out["lam_l"], out["F_l"], fan.lower, out["lam_u"])):
        assert abs(_balance(rotor, r, lam, lam_c, F)) < 1e-13
        f = (2 / 2) * (1 - r) / lam                       # N_b = 2
        assert F == pytest.approx(2 / math.pi * math.acos(math.exp(-f)), abs=1e-12)
        assert 0.9 < F < 1.0
    # lower rotor in the upper's wake (a = 1): more inflow, less thrust at the same pitch
    assert out["lam_l"] > out["lam_u"] and out["CT_l"] < out["CT_u"]
    assert out["CT"] == pytest.approx(1.12 * (out["CT_u"] + out["CT_l"]), rel=1e-12)


def test_inflow_with_climb_solves_balance(units):
    fan, duct, _ = units
    for lam_c in (0.02, 0.05):
        lam, F = d_bemt.station_inflow(fan.upper, 0.6, lam_c)
        assert abs(_balance(fan.upper, 0.6, lam, lam_c, F)) < 1e-13
        lam, F = d_bemt.station_inflow(duct.rotor, 0.6, lam_c)
        assert abs(_balance(duct.rotor, 0.6, lam, lam_c, 1.0)) < 1e-13


def test_zero_pitch_gives_zero_inflow_and_thrust():
    rot = d_bemt.Rotor(0.12, 5.7, 1e-12, 2, True)
    lam, F = d_bemt.station_inflow(rot, 0.6, 0.0)
    assert abs(lam) < 1e-10 and abs(d_bemt.station_ct(rot, 0.6, lam)) < 1e-10


@pytest.mark.parametrize("V", [0.0, 5.0])
def test_thrust_monotone_in_rotor_speed(units, V):
    fan, duct, eta = units
    for unit, e, rpm in ((fan, eta["fan"], np.arange(1000, 6001, 250)), (duct, eta["duct"], np.arange(20000, 90001, 5000))):
        T = [d_bemt.unit_thrust(unit, 1.225, x * 2 * math.pi / 60, V, e) for x in rpm]
        assert np.all(np.diff(T) > 0), (unit, T)


def test_hover_thrust_quadratic_in_omega_and_slope(units):
    fan, duct, eta = units
    for unit, e, om in ((fan, eta["fan"], 300.0), (duct, eta["duct"], 6000.0)):
        T1 = d_bemt.unit_thrust(unit, 1.225, om, 0.0, e)
        T2 = d_bemt.unit_thrust(unit, 1.225, 2 * om, 0.0, e)
        assert T2 == pytest.approx(4 * T1, rel=1e-12)
        assert d_bemt.thrust_slope(unit, 1.225, om, 0.0, e) == pytest.approx(2 * T1 / om, rel=1e-8)


def test_rotor_speed_for_thrust_closed_form(units):
    fan, _, eta = units
    ct = d_bemt.fan_coefficients(fan, 0.0, eta["fan"])["CT"]
    T = 70.0
    om = d_bemt.rotor_speed_for_thrust(fan, 1.225, T, 0.0, eta["fan"], (50.0, 2000.0))
    assert om == pytest.approx(math.sqrt(T / (1.225 * fan.disk_area * fan.radius ** 2 * ct)), rel=1e-10)
    with pytest.raises(ValueError, match="lift fan.*outside the range"):
        d_bemt.rotor_speed_for_thrust(fan, 1.225, 1e5, 0.0, eta["fan"], (50.0, 2000.0), "lift fan")


def test_eta_schedule_interpolates_and_refuses_extrapolation():
    eta = d_bemt.eta_schedule([0.0, 10.0], [1.12, 1.0])
    assert eta(5.0) == pytest.approx(1.06)
    with pytest.raises(ValueError, match="outside the breakpoints"):
        eta(12.0)
    with pytest.raises(ValueError, match="strictly increasing"):
        d_bemt.eta_schedule([0.0, 10.0, 5.0], [1.1, 1.0, 1.0])
    with pytest.raises(ValueError, match="V = 0"):
        d_bemt.eta_schedule([1.0, 10.0], [1.1, 1.0])


def test_table1_missing_row_is_named(table1):
    with pytest.raises(ValueError, match="component 'duct', parameter 'solidity'"):
        d_bemt.units_from_table1(table1[~((table1.component == "duct") & (table1.parameter == "solidity"))])


def test_contraction_coefficient_checked(table1):
    fan, _, _ = d_bemt.units_from_table1(table1, 0.6, 0.25)
    with pytest.raises(ValueError, match="contracted wake"):
        d_bemt.fan_coefficients(fan, 0.0, 1.0)


# ------------------------------------------------------------------ hover balance
def test_hover_closed_form_at_zero_pitch():
    m, k = 9.0, 0.25
    cf = d_hover.hover_balance_closed_form(0.0, m, k, G)
    assert float(cf["T_fan"]) == pytest.approx(m * G / 1.25)
    assert float(cf["T_duct"]) == pytest.approx(m * G * 0.25 / 1.25)
    assert float(cf["theta_duct"]) == pytest.approx(90.0)
    ds = d_hover.solve_hover_sweep([0.0], m, k, G, (0.0, 120.0))
    assert float(ds["T_fan"][0]) == pytest.approx(m * G / 1.25, rel=1e-12)
    assert float(ds["theta_duct"][0]) == pytest.approx(90.0, abs=1e-9)
    assert bool(ds["converged"][0])


def test_hover_sweep_matches_closed_form_and_residuals():
    m, k = 9.3, 0.26
    th = d_hover.pitch_grid(-5.0, 10.0, 0.5)
    ds = d_hover.solve_hover_sweep(th, m, k, G, (0.0, 120.0))
    cf = d_hover.hover_balance_closed_form(th, m, k, G)
    for v in ("T_fan", "T_duct", "theta_duct"):
        np.testing.assert_allclose(ds[v].values, cf[v], rtol=1e-10, atol=1e-9)
    assert ds["converged"].all() and float(ds["residual"].max()) < 1e-10
    # nose-down hover needs the duct to push aft (theta_duct > 90 deg)
    assert np.all(ds["theta_duct"].values[th < 0] > 90) and np.all(ds["theta_duct"].values[th > 0] < 90)
    for i in range(th.size):
        r = d_hover.hover_residuals((ds["T_fan"][i], ds["T_duct"][i], math.radians(ds["theta_duct"][i])),
                              math.radians(th[i]), m, k, G)
        assert np.max(np.abs(r)) < 1e-9


def test_pitch_range_outside_duct_limits_is_named():
    with pytest.raises(ValueError, match=r"theta=-5 deg needs theta_duct=113\.\d+ deg, outside the allowed deflection 0..90"):
        d_hover.solve_hover_sweep(d_hover.pitch_grid(-5.0, 5.0, 1.0), 9.276, 0.2586, G, (0.0, 90.0))


@pytest.mark.parametrize("m,k", [(0.0, 0.2), (-1.0, 0.2), (9.0, 0.0)])
def test_non_positive_mass_or_ratio(m, k):
    with pytest.raises(ValueError, match="must be finite and > 0"):
        d_hover.solve_hover_sweep([0.0], m, k, G)


def test_identification_recovers_known_mass_and_ratio():
    m, k = 8.5, 0.31
    cf = d_hover.hover_balance_closed_form(0.0, m, k, G)
    fit = d_hover.identify_mass_ratio((float(cf["T_fan"]), 0.05), (float(cf["T_duct"]), 0.05), (90.0, 0.5), G)
    assert fit["success"] and fit["mass"] == pytest.approx(m, rel=1e-10) and fit["ratio"] == pytest.approx(k, rel=1e-10)
    assert fit["cost"] < 1e-20 and fit["jac_rank"] == 2
    # standard error of m: r2 = T_fan + T_duct - m g with sigma = 0.05/sqrt(3) on each thrust
    assert fit["mass_stderr"] == pytest.approx(math.sqrt(2) * 0.05 / math.sqrt(3) / G, rel=1e-6)


def test_control_derivatives_at_vertical_duct():
    c = d_linear.hover_control_derivatives([18.7], [90.0], [0.4], [0.005], 0.15, 0.6)
    assert c["Omega_fan"]["Fz"][0] == -0.4 and c["Omega_fan"]["My"][0] == pytest.approx(0.06)
    assert abs(c["Omega_duct"]["Fx"][0]) < 1e-15 and c["Omega_duct"]["My"][0] == pytest.approx(-0.003)
    assert c["theta_duct"]["Fx"][0] == pytest.approx(-18.7) and abs(c["theta_duct"]["My"][0]) < 1e-12


# ------------------------------------------------------------------ audit helpers
def test_transition_implied_wing_inverts_the_balance():
    m, th = 9.0, 5.0
    L, D = 30.0, 4.0
    th_d = 40.0
    s, c = math.sin(math.radians(th)), math.cos(math.radians(th))
    # build a row consistent with eqs 1-2 (sin(theta_duct) in eq. 2) for chosen wing forces
    P_needed = m * G * s + D * c - L * s          # = T_d cos(theta_duct) for eq. 1
    T_d = P_needed / math.cos(math.radians(th_d))
    T_f = m * G * c - T_d * math.sin(math.radians(th_d)) - L * c - D * s
    ds = d_audit.transition_implied_wing([10.0], [T_f], [T_d], [th_d], th, m, G, 1.225, 0.26, [0.5, 1.0], 1.5, 0.15, 3.0)
    assert float(ds["L_wing"][0]) == pytest.approx(L, rel=1e-12)
    assert float(ds["D_wing"][0]) == pytest.approx(D, rel=1e-12)
    assert float(ds["CL"][0, 1]) == pytest.approx(L / (0.5 * 1.225 * 100 * 1.0))


def test_gravity_kinematic_fd_is_standard_not_printed():
    m, u, w, th = 9.0, 10.0, 1.0, 5.0
    J = d_audit.gravity_kinematic_jacobian_fd(m, G, u, w, th)
    t = math.radians(th)
    assert J[0, 3] == pytest.approx(-m * G * math.cos(t), rel=1e-8)
    assert J[1, 3] == pytest.approx(-m * G * math.sin(t), rel=1e-8)
    assert J[0, 2] == pytest.approx(-m * w, rel=1e-8) and J[1, 2] == pytest.approx(m * u, rel=1e-8)
    Bp = d_audit.gravity_kinematic_printed(m, G, u, w, th)
    assert Bp[1, 3] == pytest.approx(m * u + m * G * math.sin(t))


def test_table4_damping_closed_form():
    ds = d_audit.table4_damping([5.0], [-0.2], [-0.3], [4.0])
    assert float(ds["pair_wn"][0]) == pytest.approx(math.hypot(0.3, 4.0))
    assert float(ds["pair_zeta"][0]) == pytest.approx(0.3 / math.hypot(0.3, 4.0))
    assert float(ds["pair_period"][0]) == pytest.approx(2 * math.pi / 4.0)
    assert int(ds["n_unstable"][0]) == 0


def _pipeline_hover_modes(table2, m, Iy, theta):
    lin = linear_from_derivatives(table2, m, Iy, 0.0, 0.0, theta, G)
    return lin, modal_analysis(lin["A"])


def test_pipeline_hover_eigenvalues_are_what_table2_implies(table1, table2):
    """The modes the pipeline reports at theta* = 0 equal a hand assembly of Table 2."""
    m, Iy = 91.0 / G, 0.85
    _, modes = _pipeline_hover_modes(table2, m, Iy, [0.0, 2.0])
    got = np.sort_complex((modes["eig_real"] + 1j * modes["eig_imag"]).sel(theta=0.0).values)
    # hand-built system matrix from the printed derivatives (Table 2), standard B
    A = np.array([[-3.12 / m, -0.48 / m, 0.15 / m, -G],
                  [0.21 / m, -8.76 / m, -1.03 / m, 0.0],
                  [0.04 / Iy, -0.62 / Iy, -2.58 / Iy, 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    np.testing.assert_allclose(got, np.sort_complex(np.linalg.eigvals(A)), rtol=1e-10, atol=1e-12)
    assert np.sum(got) == pytest.approx(np.trace(A), rel=1e-12)
    au = d_audit.audit_dataset(table1, table2, pd.read_csv(DATA / "table3_transition_trim.csv"),
                         pd.read_csv(DATA / "table4_transition_eigenvalues.csv"), m, 0.2586, G, 1.225, Iy,
                         [0.0, 2.0], 5.0, [0.3, 1.2], 1.5, 0.15, 3.0, (10.0, 1.0, 5.0))
    np.testing.assert_allclose(np.sort_complex(au["hover_eig_real"].values + 1j * au["hover_eig_imag"].values), got,
                               rtol=1e-10, atol=1e-12)
    # the printed sign of m g sin(theta*) mirrors the root locus: printed at +2 deg = standard at -2 deg
    std_m2 = np.sort_complex(np.linalg.eigvals(d_audit.hover_matrix_table2(
        d_deriv(table2), m, Iy, G, -2.0)))
    pr_p2 = au["sweep_eig_printed_real"].sel(theta=2.0).values + 1j * au["sweep_eig_printed_imag"].sel(theta=2.0).values
    np.testing.assert_allclose(np.sort_complex(pr_p2), std_m2, rtol=1e-10, atol=1e-12)


def d_deriv(table2):
    from vtolstudy.linear.vehicle import derivatives_from_table
    return derivatives_from_table(table2)[0]


def test_audit_inflow_printed_form_has_wrong_sign(table1, table2):
    au = d_audit.audit_dataset(table1, table2, pd.read_csv(DATA / "table3_transition_trim.csv"),
                         pd.read_csv(DATA / "table4_transition_eigenvalues.csv"), 9.28, 0.2586, G, 1.225, 0.85,
                         [0.0], 5.0, [0.3, 1.2], 1.5, 0.15, 3.0, (10.0, 1.0, 5.0))
    assert float(au["inflow_standard"].sel(rotor="duct")) == pytest.approx(0.1637057, abs=1e-7)
    assert float(au["inflow_printed"].sel(rotor="duct")) < 0
    assert float(au["ct_printed_zero_pitch"].sel(rotor="fan_upper")) > 0   # thrust at zero pitch
    assert int(au["n_states"]) == 4
    for v in list(au.data_vars) + list(au.coords):
        assert "long_name" in au[v].attrs, v
    for v in au.data_vars:
        assert "units" in au[v].attrs, v


# ------------------------------------------------------------------ pitch pulse
def test_pitch_pulse_matches_expm_and_closed_loop_decays(table2):
    import control as ct
    m, Iy = 9.276, 0.85
    ctrl = d_linear.hover_control_derivatives([18.7], [90.0], [0.42], [0.0055], 0.155, 0.6)
    lin = linear_from_derivatives(table2, m, Iy, 0.0, 0.0, [0.0], G, control=ctrl)
    A = lin["A"].isel(theta=0).values
    B = lin["B"].isel(theta=0).values
    K, _, _ = ct.lqr(A, B, np.diag([1, 4, 8, 131.0]), np.diag([8.2e-4, 2e-6, 32.8]))
    ds = d_pitch_pulse.pitch_pulse_response(A, B, K, list(lin["state"].values), list(lin["input"].values), 2.0, 20.0, 0.05)
    assert ds.attrs["max_error_vs_expm"] < 1e-6
    th = ds["theta"]
    assert float(th.isel(time=0).sel(case="free", loop="closed")) == pytest.approx(2.0)
    assert abs(float(th.isel(time=-1).sel(case="free", loop="closed"))) < 1e-3
    # pitch-only tether, open loop: I_y dq/dt = M_q q, no restoring moment -> theta stays near 2 deg
    assert float(th.isel(time=-1).sel(case="tethered", loop="open")) == pytest.approx(2.0, abs=1e-9)
    assert np.all(ds["u"].sel(case="tethered").values == 0)
    with pytest.raises(ValueError, match="dt <= duration"):
        d_pitch_pulse.pitch_pulse_response(A, B, K, list(lin["state"].values), [], 2.0, 1.0, 2.0)


# ------------------------------------------------------------------ claims, errata, extractors
def test_claims_table_and_extractors_cover_each_other():
    from vtolstudy.ducted.extract import EXTRACTORS, NOT_REPRODUCIBLE
    from vtolstudy.claims.verdict import check_claims
    claims = check_claims(pd.read_csv(REPO / "data" / "published" / "claims_ducted.csv"))
    assert set(claims["claim_id"]) == set(EXTRACTORS)
    assert set(NOT_REPRODUCIBLE) <= set(claims["claim_id"])
    assert (claims["paper"] == "000_27c1057f1b7fbc65.txt").all()
    assert set(claims.loc[claims.role == "calibration", "claim_id"]) == {"D000-HOV-TFAN", "D000-HOV-TDUCT", "D000-HOV-THDUCT"}
    assert claims["tolerance_reason"].str.match(r"^[PAZBG]: ").all()
    assert ((claims["tolerance"] == 0) == claims["tolerance_reason"].str.startswith("B:")).all()
    errata = pd.read_csv(REPO / "data" / "published" / "errata_ducted.csv")
    assert list(errata.columns) == ["erratum_id", "paper", "location", "printed", "corrected", "evidence", "disputes"]
    assert errata["erratum_id"].is_unique and errata["erratum_id"].str.startswith("E000-").all()


def test_hover_extractors_report_table2_eigenvalues(table2):
    from vtolstudy.ducted.extract import EXTRACTORS
    m, Iy = 91.0 / G, 0.85
    lin, modes = _pipeline_hover_modes(table2, m, Iy, d_hover.pitch_grid(-5.0, 10.0, 0.5))
    art = {"ducted/modes": modes}
    e0 = (modes["eig_real"] + 1j * modes["eig_imag"]).sel(theta=0.0).values
    vals = [EXTRACTORS[f"D000-HOV-EIG{i}-RE"](art)[0] + 1j * EXTRACTORS[f"D000-HOV-EIG{i}-IM"](art)[0] for i in (1, 2, 3, 4)]
    np.testing.assert_allclose(np.sort_complex(vals), np.sort_complex(e0), atol=1e-12)
    assert EXTRACTORS["D000-HOV-NZERO"](art)[0] == np.sum(np.abs(e0) < 1e-6)
    pair = e0[e0.imag > 0][0]
    assert EXTRACTORS["D000-EXP-PERIOD"](art)[0] == pytest.approx(2 * math.pi / pair.imag)
    assert EXTRACTORS["D000-EXP-CITED-IMAG"](art)[0] == pytest.approx(pair.imag)
    assert EXTRACTORS["D000-BEMT-MAXERR"](art)[0] is None
    v, note = EXTRACTORS["D000-HOV-TFAN"]({})
    assert v is None and "not built" in note
