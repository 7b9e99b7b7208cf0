import numpy as np
import pytest

from vtolstudy.vertigo.aero import (
    cm_cg, cm_leading_edge, drag_coefficient, lift_coefficient, lift_slope, lift_to_drag, polhamus_cl,
    polhamus_cn
)


def test_polhamus_hand_values():
    a = np.radians(15.0)
    s, c = np.sin(a), np.cos(a)
    assert polhamus_cl(a, 2.6, 1.25) == pytest.approx(2.6 * s * c**2 + 1.25 * c * s**2)
    assert polhamus_cl(0.0, 2.6, 1.25) == 0.0
    assert polhamus_cl(np.pi / 2, 2.6, 1.25) == pytest.approx(0.0, abs=1e-15)
    assert polhamus_cl(-a, 2.6, 1.25) == pytest.approx(-polhamus_cl(a, 2.6, 1.25))  # odd
    assert polhamus_cn(a, 2.6, 1.25) * c == pytest.approx(polhamus_cl(a, 2.6, 1.25))


def test_linear_law_slope_is_kp(coef):
    assert lift_coefficient(0.1, 0.0, coef, "linear") == pytest.approx(0.26)
    assert lift_coefficient(0.0, 0.2, coef, "linear") == pytest.approx(0.22)
    h = 1e-6
    num = (polhamus_cl(h, coef.Kp, coef.Kv) - polhamus_cl(-h, coef.Kp, coef.Kv)) / (2 * h)
    assert num == pytest.approx(coef.Kp, rel=1e-6)


def test_lift_slope_polhamus_matches_numeric(coef):
    a = np.radians(12.0)
    h = 1e-6
    num = (lift_coefficient(a + h, 0, coef, "polhamus") - lift_coefficient(a - h, 0, coef, "polhamus")) / (2 * h)
    assert lift_slope(a, coef, "polhamus") == pytest.approx(num, rel=1e-6)


def test_unknown_lift_law(coef):
    with pytest.raises(ValueError, match="allowed: linear, polhamus"):
        lift_coefficient(0.1, 0.0, coef, "cubic")


def test_drag_polar(coef):
    assert drag_coefficient(0.0, coef) == pytest.approx(0.054)
    assert drag_coefficient(0.5, coef) == pytest.approx(0.054 + 0.29 * 0.25)


def test_lamar_moment_transfer(coef):
    # at the LE: -(c/l)(xp Kp s c + xe Kv s^2); moved to the CG: + C_N x_cg / l
    a = np.radians(20.0)
    s, c = np.sin(a), np.cos(a)
    le = -(0.54 / 0.5) * (0.25 * 2.6 * s * c + 0.4 * 1.25 * s**2)
    assert cm_leading_edge(a, coef, 0.5) == pytest.approx(le)
    cn = 2.6 * s * c + 1.25 * s**2
    assert cm_cg(a, coef, 0.145, 0.5) == pytest.approx(le + cn * 0.145 / 0.5)
    # CG at the LE: moment equals Lamar's
    assert cm_cg(a, coef, 0.0, 0.5) == pytest.approx(le)


def test_small_alpha_instability_with_cg_behind_quarter_chord(coef):
    # x_cg = 0.145 > xp c = 0.135: the aerodynamic centre is ahead of the CG -> dCm/da > 0 at 0 (paper sec. 2.1.3)
    h = 1e-4
    assert cm_cg(h, coef, 0.145, 0.5) - cm_cg(-h, coef, 0.145, 0.5) > 0


def test_lift_to_drag_hand_value(coef):
    a = np.radians(8.0)
    CL = polhamus_cl(a, 2.6, 1.25)
    assert lift_to_drag(a, coef) == pytest.approx(CL / (0.054 + 0.29 * CL**2))
