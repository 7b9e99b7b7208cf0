import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from vtolstudy.vertigo.propeller import (
    hover_induced_velocity, induced_ratio, induced_ratio_closed_form, induced_velocity, quartic_residual,
    slipstream
)

speeds = st.floats(min_value=0.0, max_value=50.0, allow_nan=False)
angles = st.floats(min_value=0.0, max_value=np.pi / 2, allow_nan=False)


def test_hover_induced_velocity_hand_value():
    # T = 15.696 N, rho = 1.225, A = pi 0.25^2 -> w0 = sqrt(15.696 / (2*1.225*0.19635)) = 5.712 m/s
    assert hover_induced_velocity(15.696, 1.225, np.pi * 0.0625) == pytest.approx(5.7122, abs=1e-3)


@pytest.mark.parametrize("v", [0.0, 0.3, 1.0, 2.5, 10.0])
def test_closed_forms(v):
    assert induced_ratio(v, 0.0) == pytest.approx(induced_ratio_closed_form(v, 0), rel=1e-13)
    assert induced_ratio(v, np.pi / 2) == pytest.approx(induced_ratio_closed_form(v, 90), rel=1e-13)
    # alpha = 0: x (x + v) = 1 by hand
    x = induced_ratio_closed_form(v, 0)
    assert x * (x + v) == pytest.approx(1.0, rel=1e-13)


def test_hover_root_is_one():
    assert induced_ratio(0.0, 0.7) == pytest.approx(1.0, rel=1e-14)


@settings(max_examples=300, deadline=None)
@given(v=speeds, a=angles)
def test_residual_zero_and_positive_root(v, a):
    x = induced_ratio(v, a)
    assert 0 < x <= 1.0
    assert abs(quartic_residual(x, v, a)) < 1e-12


@settings(max_examples=200, deadline=None)
@given(v=speeds, a=angles)
def test_root_between_the_closed_forms(v, a):
    # f grows with cos(alpha) for x > 0, so the root is bracketed by the 0 deg and 90 deg roots
    x = induced_ratio(v, a)
    assert induced_ratio_closed_form(v, 0) - 1e-12 <= x <= induced_ratio_closed_form(v, 90) + 1e-12


@settings(max_examples=200, deadline=None)
@given(v=speeds, a=angles)
def test_continuity(v, a):
    h = 1e-7
    x = induced_ratio(v, a)
    assert abs(induced_ratio(v + h, a) - x) < 1e-5
    assert abs(induced_ratio(v, min(a + h, np.pi / 2)) - x) < 1e-5


def test_vectorised_and_monotone_in_speed():
    v = np.linspace(0, 5, 51)
    x = induced_ratio(v, 0.4)
    assert x.shape == v.shape and np.all(np.diff(x) < 0)


def test_bad_input():
    with pytest.raises(ValueError, match="thrust"):
        induced_velocity(0.0, 1.0, 0.1, 1.225, 0.2)
    with pytest.raises(ValueError, match=">= 0"):
        induced_ratio(-1.0, 0.1)


def test_slipstream_hand_values():
    # alpha = 0: V_R = V + 2w, no deflection; alpha = 90: V_R = sqrt(V^2 + 4w^2), tan(as) = 2w/V
    VR, a_s = slipstream(10.0, 1.0, 0.0)
    assert VR == pytest.approx(12.0) and a_s == pytest.approx(0.0)
    VR, a_s = slipstream(3.0, 2.0, np.pi / 2)
    assert VR == pytest.approx(5.0) and a_s == pytest.approx(np.arctan2(4.0, 3.0))
    # consistent with the paper's arcsin form
    V, w, a = 4.0, 3.0, 0.6
    VR, a_s = slipstream(V, w, a)
    assert np.sin(a_s) == pytest.approx(2 * w * np.sin(a) / VR)
