import numpy as np
import pandas as pd
import pytest

from vtolstudy.vertigo.aero import WingCoefficients, cm_cg, polhamus_cl
from vtolstudy.vertigo.calibrate import (
    chord_for_cm_zero, cm_zero_alpha, external_fit, fit_chord, fit_polar, fit_polhamus, printed_precision
)


def test_printed_precision():
    assert printed_precision(2.6) == pytest.approx(0.05)
    assert printed_precision(0.054) == pytest.approx(0.0005)
    assert printed_precision(30.0) == pytest.approx(0.5)


def test_chord_closed_form_makes_cm_vanish(coef):
    c = chord_for_cm_zero(15.0, coef, 0.145)
    fitted = WingCoefficients(**{**coef.__dict__, "chord": c})
    assert cm_cg(np.radians(15.0), fitted, 0.145, 0.5) == pytest.approx(0.0, abs=1e-14)
    assert cm_zero_alpha(fitted, 0.145, 0.5) == pytest.approx(15.0, abs=1e-9)
    fit = fit_chord(coef, 0.145, 0.5, 15.0, 2.0, (0.15, 0.58))
    assert fit["value"] == pytest.approx(c) and fit["stable_slope"] and fit["stderr"] > 0


def test_polhamus_fit_recovers_coefficients():
    a = np.linspace(0, 15, 30)
    CL = polhamus_cl(np.radians(a), 2.3, 3.1)
    (Kp, Kv), se, r = fit_polhamus(a, CL)
    assert Kp == pytest.approx(2.3, rel=1e-8) and Kv == pytest.approx(3.1, rel=1e-7)
    assert np.max(np.abs(r)) < 1e-10


def test_polar_fit_recovers_coefficients():
    CL = np.linspace(0, 0.8, 20)
    (CD0, Ki), se, r = fit_polar(CL, 0.02 + 0.4 * CL**2)
    assert CD0 == pytest.approx(0.02, abs=1e-10) and Ki == pytest.approx(0.4, rel=1e-9)


def test_external_fit_reference_conversion():
    a = np.linspace(0, 15, 16)
    CLw = polhamus_cl(np.radians(a), 2.0, 3.0)
    rows = [(1.75, "CL", x, y) for x, y in zip(a, CLw)] + [(1.75, "CD", x, 0.02 + 0.5 * y**2) for x, y in zip(a, CLw)]
    t = pd.DataFrame(rows, columns=["aspect_ratio", "coefficient", "alpha_deg", "value"])
    e = external_fit(t, 1.75, 0.0, 15.0, 1.2)
    assert e["values"]["Kp"] == pytest.approx(2.4) and e["values"]["Kv"] == pytest.approx(3.6)
    assert e["values"]["CD0"] == pytest.approx(0.024) and e["values"]["Ki"] == pytest.approx(0.5 / 1.2)
    with pytest.raises(ValueError, match="aspect_ratio = 9"):
        external_fit(t, 9.0, 0.0, 15.0, 1.2)


def test_wing_to_disk_area_ratio():
    # the paper's '22 % bigger': 0.24 / (pi 0.25^2) = 1.2223
    from vtolstudy.vertigo.calibrate import wing_to_disk_area_ratio
    assert wing_to_disk_area_ratio(0.24, 0.5) == pytest.approx(0.24 / (np.pi * 0.0625))
    with pytest.raises(ValueError, match="must be > 0"):
        wing_to_disk_area_ratio(-0.24, 0.5)
