"""Calibration-consistent re-solves (issue 18): closed forms, the vectorised fit against the scalar one,
and the calibration check, which breaks when one calibrated parameter is sampled independently."""
from dataclasses import asdict, replace

import numpy as np
import pytest

from vtolstudy.vertigo.calibrate import chord_for_cm_zero, cm_zero_alpha
from vtolstudy.vertigo.dynamics import DynamicParams, linearize, trim_state
from vtolstudy.vertigo.identify import eigen_residuals, fit_dynamics, fit_k_N
from vtolstudy.vertigo.propagate import PHYSICAL
from vtolstudy.vertigo.recalibrate import (FitSettings, calibration_check, check_failures, cm_zero_batch,
                                           eigen_residuals_batch, recalibrate, solve_chord, state_matrix)
from vtolstudy.vertigo.trim import speed_grid, sweep
from vtolstudy.vertigo.uncertainty import build_groups, draw

GRID = speed_grid(0.1, 13.0, 0.5)
SET = FitSettings(chord_bounds=(0.15, 0.9), k_N_bounds=(0.0, 3.0), Iy_bounds=(0.005, 0.5), Cm_q_bounds=(-50.0, 0.0),
                  fit_speed=13.0)
#: synthetic calibration targets (NOT the paper's values: the tests must not assert a published number)
TARGETS = {"V001-CM-ZERO": (14.0, 2.0), "V001-DM-MAX": (11.0, 2.0), "V001-P-HOVER": (160.0, 0.5),
           "V001-EIG13-1": (-9.0, 0.05), "V001-EIG13-2": (5.5, 0.005), "V001-EIG13-3RE": (-0.4, 0.005),
           "V001-EIG13-3IM": (1.0, 0.005)}


def test_chord_closed_form_matches_the_scalar_calibration(coef):
    a0 = np.array([12.0, 14.0, 16.5])
    ch = solve_chord(a0, coef, 0.145)
    assert ch == pytest.approx([chord_for_cm_zero(a, coef, 0.145) for a in a0], rel=1e-12)
    zeros = cm_zero_batch(replace(coef, chord=ch), 0.145, 0.5, 3)
    assert zeros == pytest.approx([cm_zero_alpha(replace(coef, chord=c), 0.145, 0.5) for c in ch], abs=1e-9)
    assert zeros == pytest.approx(a0, abs=1e-9)  # the re-solved chord meets its drawn target


def test_batched_eigen_residuals_equal_the_scalar_ones():
    rng = np.random.default_rng(3)
    kinds = ("real", "real", "complex")
    vals = np.array([[-9.9 + 0j, 5.98 + 0j, -0.46 + 1.13j]] * 6)
    sig = np.tile(np.array([[0.05, 0.05], [0.005, 0.005], [0.005, 0.01]]), (6, 1, 1))
    eigs = []
    for j in range(6):
        c = complex(rng.normal(-0.3, 0.2), rng.normal(1.0, 0.2))
        # sample 5: a real target has no real eigenvalue left (the fallback to a complex one)
        e = [rng.normal(-10, 1), rng.normal(6, 0.5), c, np.conj(c), 0.0] if j < 5 else [-10.0, c, np.conj(c), 1 + 2j, 1 - 2j]
        eigs.append(e)
    eigs = np.array(eigs, dtype=complex)
    r = eigen_residuals_batch(eigs, vals, sig, kinds)
    for j in range(6):
        tg = [{"kind": k, "value": vals[j, i], "sigma": sig[j, i, 0], "sigma_im": sig[j, i, 1]} for i, k in enumerate(kinds)]
        assert r[j] == pytest.approx(eigen_residuals(eigs[j], tg)[0], rel=1e-12)


def _nominal(params, coef, Iy=0.05, Cm_q=-0.5):
    return {**{k: getattr(params, k) for k in PHYSICAL}, **asdict(coef), "Iy": Iy, "Cm_q": Cm_q}


def test_pitch_row_is_affine_in_Cm_q_and_in_1_over_Iy(params, coef):
    pts = sweep(GRID, params, coef)
    z = pts[-1].z
    for mode in ("thrust", "power"):
        x0, u0 = trim_state(13.0, z[1], z[0], z[8], params, DynamicParams(1.0, 0.0, mode))
        A0 = linearize(x0, u0, params, coef, DynamicParams(1.0, 0.0, mode))[0][None]
        A1 = linearize(x0, u0, params, coef, DynamicParams(1.0, -1.0, mode))[0][None]
        A = linearize(x0, u0, params, coef, DynamicParams(0.07, -0.8, mode))[0]
        assert state_matrix(A0, A1, np.array([0.07]), np.array([-0.8]))[0] == pytest.approx(A, rel=1e-9, abs=1e-12)


def test_recalibrate_at_the_targets_reproduces_the_scalar_calibrations(params, coef):
    """Every sample at the nominal inputs and the targets' values: the batched re-solves equal the
    scalar calibrations (closed-form chord, brentq k_N, least-squares Iy, Cm_q)."""
    n = 3
    chord = chord_for_cm_zero(TARGETS["V001-CM-ZERO"][0], coef, params.x_cg)
    c1 = replace(coef, chord=chord)
    kN = fit_k_N(TARGETS["V001-DM-MAX"][0], 2.0, GRID, params, c1, (0.0, 3.0))["value"]
    p1 = replace(params, k_N=kN)
    vals = {"mass": np.full(n, params.mass)}
    full, rec, sw = recalibrate(vals, _nominal(params, coef), GRID, TARGETS, SET, dyn_start=(0.05, -0.5))
    assert rec["solved"] == ["chord", "k_N", "eta", "Iy", "Cm_q"] and rec["converged"].all()
    assert full["chord"] == pytest.approx(chord, rel=1e-12)
    assert full["k_N"] == pytest.approx(kN, rel=1e-7)
    # the dynamic fit of the scalar identification on the same trim point
    z = sweep(GRID, p1, c1)[-1].z
    x0, u0 = trim_state(13.0, z[1], z[0], z[8], p1, DynamicParams(1.0, 0.0, "thrust"))
    tg = [{"kind": "real", "value": -9.0 + 0j, "sigma": 0.05}, {"kind": "real", "value": 5.5 + 0j, "sigma": 0.005},
          {"kind": "complex", "value": -0.4 + 1.0j, "sigma": 0.005}]
    ref = fit_dynamics(lambda Iy, C: linearize(x0, u0, p1, c1, DynamicParams(Iy, C, "thrust"))[0], tg,
                       [(0.05, -0.5), (0.01, -0.1), (0.3, -20.0)], ((0.005, 0.5), (-50.0, 0.0)))
    assert 2 * ref["cost"] == pytest.approx(rec["chi2_dynamics"][0], rel=1e-5)
    assert full["Iy"] == pytest.approx(ref["Iy"], rel=1e-4)
    assert full["Cm_q"] == pytest.approx(ref["Cm_q"], abs=1e-4 * (1 + abs(ref["Cm_q"])))
    assert rec["residual"][:, 1] == pytest.approx(0.0, abs=1e-6)  # k_N meets its target on the full sweep


def _dm_band(params, coef, independent: bool, n=48):
    """95 % band of the maximum elevon over n samples of x_prop (+-5 cm) and the DM target, with k_N
    re-solved per sample, or drawn independently with its old first-order law (the issue-18 error)."""
    chord = chord_for_cm_zero(TARGETS["V001-CM-ZERO"][0], coef, params.x_cg)
    c1 = replace(coef, chord=chord)
    kfit = fit_k_N(TARGETS["V001-DM-MAX"][0], 2.0, GRID, params, c1, (0.0, 3.0))
    nominal = _nominal(params, c1)
    nominal["k_N"] = kfit["value"]
    spec = {"x_prop": {"law": "range", "low": 0.15, "high": 0.25}, "V001-DM-MAX": {"law": "target"}}
    blocks = []
    if independent:
        spec["k_N"] = {"law": "fit"}
        blocks = [(("k_N",), np.array([kfit["value"]]), np.array([[kfit["stderr"] ** 2]]))]
    groups = build_groups(spec, nominal, {}, blocks, TARGETS)
    values = draw(groups, n, seed=7)
    # only k_N is under test: hold the other calibrated parameters by drawing them at nominal
    values.update({k: np.full(n, nominal[k]) for k in ("chord", "eta", "Iy", "Cm_q")})
    _, rec, sw = recalibrate(values, nominal, GRID, TARGETS, SET)
    dm = np.nanmax(np.where(sw["converged"], np.degrees(sw["Z"][:, 8, :]), np.nan), axis=0)
    return calibration_check(dm[:, None], ["V001-DM-MAX"], TARGETS, {}), rec


def test_calibration_check_passes_with_re_solved_k_N_and_fails_when_k_N_is_sampled_independently(params, coef):
    rows, rec = _dm_band(params, coef, independent=False)
    assert rec["solved"] == ["k_N"] and rec["converged"].all()
    assert rows[0]["status"] == "inside" and check_failures(rows) == []
    rows, rec = _dm_band(params, coef, independent=True)
    assert rec["solved"] == []  # k_N drawn, not re-solved
    assert rows[0]["status"] == "OUTSIDE"
    assert check_failures(rows) and "V001-DM-MAX" in check_failures(rows)[0]


def test_calibration_check_statuses():
    y = np.column_stack([np.linspace(13.0, 15.0, 101), np.linspace(10.0, 20.0, 101), np.linspace(5.0, 6.0, 101)])
    t = {"A": (14.0, 1.0), "B": (15.0, 2.0), "C": (1.0, 0.1)}
    rows = calibration_check(y, ["A", "B", "C"], t, {"C": True})
    assert [r["status"] for r in rows] == ["inside", "OUTSIDE", "misfit"]
    assert rows[1]["q_lo"] == pytest.approx(10.25) and rows[1]["q_hi"] == pytest.approx(19.75)
    assert len(check_failures(rows)) == 1


def test_target_law_is_uniform_on_the_tolerance_and_groups_a_factor():
    spec = {"V001-DM-MAX": {"law": "target"}, "V001-EIG13-1": {"law": "target", "group": "EIG13"},
            "V001-EIG13-2": {"law": "target", "group": "EIG13"}}
    g = build_groups(spec, {}, {}, [], TARGETS)
    assert [x.label for x in g] == ["V001-DM-MAX", "EIG13"]
    assert g[0].low == pytest.approx([9.0]) and g[0].high == pytest.approx([13.0])
    assert g[1].names == ("V001-EIG13-1", "V001-EIG13-2")
    v = draw(g, 400, seed=1)
    assert v["V001-DM-MAX"].min() >= 9.0 and v["V001-DM-MAX"].max() <= 13.0
    with pytest.raises(ValueError, match="law 'target' needs a calibration claim"):
        build_groups({"V001-NOPE": {"law": "target"}}, {}, {}, [], TARGETS)


def test_erratum_cm_slope_half_the_maximum_is_at_half_the_zero_angle(coef):
    """E001-CM-SLOPE-HALF: for any eq.-3 coefficients and chord, the C_m(CG) maximum is at half its zero."""
    from vtolstudy.vertigo.aero import cm_cg

    rng = np.random.default_rng(5)
    a = np.radians(np.linspace(0.01, 60.0, 60001))
    for _ in range(5):
        c = replace(coef, Kp=rng.uniform(1.5, 4), Kv=rng.uniform(0.5, 3), xp=rng.uniform(0.1, 0.3),
                    xe=rng.uniform(0.35, 0.6), chord=rng.uniform(0.4, 0.7))
        x_cg = rng.uniform(0.1, 0.2)
        a0 = cm_zero_alpha(c, x_cg, 0.5)
        if not np.isfinite(a0):
            continue
        am = np.degrees(a[np.argmax(cm_cg(a, c, x_cg, 0.5))])
        assert am == pytest.approx(a0 / 2, abs=2e-3)


def test_blade_element_hover_power_re_solves_k_v_per_sample_and_the_propagation_meets_it(params, coef):
    """Issue 29 item 1: with the blade-element propeller the hover power calibrates the motor's K_v, not
    eta. Each sample's K_v is re-solved from its drawn hover power (and its drawn mass, which moves the
    hover thrust), equal to the scalar identification (fit_motor_kv), and the propagation, which runs
    each sample with its own K_v, gives back the drawn power at hover."""
    from vtolstudy.vertigo.bladeelement import BladeElementPropeller, DCMotor
    from vtolstudy.vertigo.identify import fit_motor_kv
    from vtolstudy.vertigo.propagate import propagate

    prop = BladeElementPropeller(diameter=0.5, n_blades=4, chord_ratio=0.08, pitch_ratio=0.5, cl0=0.3, cl_alpha=5.5,
                                 cd0=0.02, cd2=0.02, root_cutout=0.15)
    motor = DCMotor(kv=45.0, resistance=0.12, no_load_current=0.6, voltage=11.1, n_motors=2)
    propulsion = {"power_model": "blade_element", "propeller": prop, "motor": motor}
    drawn = np.array([158.0, 172.0, 162.5])
    mass = np.array([params.mass, 1.05 * params.mass, params.mass])
    vals = {"V001-P-HOVER": drawn, "mass": mass, "Iy": np.full(3, 0.05), "Cm_q": np.full(3, -0.5)}
    full, rec, sw = recalibrate(vals, _nominal(params, coef), GRID, TARGETS, SET, propulsion=propulsion)
    assert rec["solved"] == ["chord", "k_N", "kv"] and rec["converged"].all()
    assert rec["residual"][:, 2] == pytest.approx(0.0, abs=1e-8)          # W: each sample meets its own power
    assert len(set(np.round(full["kv"], 9))) == 3                          # one K_v per sample
    # sample 1 against the scalar identification at its own trim
    p1 = replace(params, mass=float(mass[1]), k_N=float(full["k_N"][1]), power_model="blade_element",
                 propeller=prop, motor=motor)
    c1 = replace(coef, chord=float(full["chord"][1]))
    hover = sweep(GRID, p1, c1)[0]
    ref = fit_motor_kv(float(drawn[1]), 0.5, hover.z, GRID[0], p1, (10.0, 200.0))["value"]
    assert full["kv"][1] == pytest.approx(ref, rel=1e-6)
    Q = np.diag([1.0, 1.0, 4.0, 100.0, 1e-4])
    R = np.diag([80.0, 4.0])
    ds = propagate(full, _nominal(params, coef), GRID, Q, R, sweep=sw, thrust_input="throttle", propulsion=propulsion)
    assert ds["power"].isel(V=0).values == pytest.approx(drawn, rel=1e-8)
    assert ds["input_kv"].values == pytest.approx(full["kv"])
    assert bool(ds["lqr_ok"].all())
