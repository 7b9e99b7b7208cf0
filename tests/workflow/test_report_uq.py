"""Report section of the uncertainty stage (report/uq.py)."""
import numpy as np
import pandas as pd
import xarray as xr

from report import uq


def _prop():
    rng = np.random.default_rng(0)
    n, V = 20, np.array([0.1, 5.0, 13.0])
    sv = ("sample", "V")
    eig = rng.normal(size=(n, 3, 5))
    return xr.Dataset({
        **{k: (sv, rng.normal(10, 1, (n, 3))) for k in ("alpha", "alpha_w", "delta_m", "power")},
        "converged": (sv, np.ones((n, 3), bool)), "lqr_ok": (sv, np.ones((n, 3), bool)),
        "eig_real": (sv + ("mode",), eig), "eig_imag": (sv + ("mode",), 0 * eig),
        "cl_eig_real": (sv + ("mode",), -np.abs(eig)), "cl_eig_imag": (sv + ("mode",), 0 * eig),
    }, coords={"V": V}, attrs={"method": "lhs", "seed": 1, "factors": "Kp,x_prop"})


def _validation():
    return pd.DataFrame({
        "claim_id": ["V001-A", "V001-B", "V001-C", "V001-EIG01-1"], "quantity": ["a", "b", "c", "root"],
        "unit": ["deg"] * 4, "role": ["validation"] * 4, "published": [1.0, 5.0, 2.0, -5.38],
        "reproduced": [1.2, 9.0, 2.1, -4.0], "status": ["fail", "fail", "pass", "fail"],
        "q025": [0.5, 8.0, 1.9, -4.5], "q50": [1.1, 9.0, 2.0, -4.0], "q975": [1.5, 10.0, 2.2, -3.5],
        "in_band95": [True, False, True, False], "kind": ["quantitative"] * 4})


def test_section_absent_without_the_stage():
    assert uq.context({}, _validation()) is None
    assert uq.context({uq.PROP: _prop()}, _validation().drop(columns=["q50"])) is None


def test_section_classifies_misses_and_draws_figures():
    ctx = uq.context({uq.PROP: _prop(), "vertigo/trim": None}, _validation())
    assert ctx["explained"] == ["V001-A"]
    assert ctx["model_form"] == ["V001-B", "V001-EIG01-1"]
    assert [f["id"] for f in ctx["figures"]] == ["fig-vertigo-uq-trim", "fig-vertigo-uq-poles"]
    assert all(f["src"].startswith("data:image/png;base64,") for f in ctx["figures"])
    assert ctx["n_samples"] == 20 and ctx["converged"] == 60
    # deterministic figures
    again = uq.context({uq.PROP: _prop()}, _validation())
    assert [f["src"] for f in again["figures"]] == [f["src"] for f in ctx["figures"]]


def test_calibration_rows_read_the_check():
    import numpy as np
    import xarray as xr

    from report.uq import calibration_rows

    ds = xr.Dataset({"calibration_band": (("target", "bound"), np.array([[12.1, 15.9], [-11.0, -10.6]])),
                     "calibration_published": ("target", [14.0, -9.9]), "calibration_tolerance": ("target", [2.0, 0.05]),
                     "calibration_status": ("target", np.array(["inside", "misfit"], dtype=object)),
                     "refit_converged": (("sample", "solved_parameter"), np.array([[1, 1], [1, 0]], dtype="int8"))},
                    coords={"target": ["V001-DM-MAX", "V001-EIG13-1"]})
    rows = calibration_rows(ds)
    assert [r["status"] for r in rows] == ["inside", "misfit"] and rows[0]["q975"] == 15.9
    assert rows[0]["refit"] == "1/2"
    assert calibration_rows(xr.Dataset()) == []
