"""Tests of the Vertigo claims table and of vtolstudy.vertigo.extract.

Synthetic artifacts with closed-form answers; no pipeline run needed.
"""
from __future__ import annotations

import math
from decimal import Decimal
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from vtolstudy.vertigo import extract as ev

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = ROOT / "data" / "published" / "claims_vertigo.csv"
ERRATA = ROOT / "data" / "published" / "errata_vertigo.csv"
COLUMNS = ["claim_id", "paper", "location", "quantity", "condition", "value", "unit", "kind", "role",
           "tolerance", "tolerance_reason", "figure", "figure_panel", "figure_x", "note"]
PAPER = "001_bd6a073d72f04a84.txt"


@pytest.fixture(scope="module")
def claims():
    return pd.read_csv(CLAIMS, dtype=str, keep_default_na=False)


# ----------------------------------------------------------------------------- synthetic artifacts

ALPHA = np.arange(-10.0, 90.0 + 1e-9, 0.5)
KP, CD0, KI = 2.6, 0.05, 0.3
A0 = 16.4  # deg, zero of the synthetic Cm_cg (not the published 15: a printed-number mutant fails)


def aero_ds(selected="paper", ki_fitted=True):
    a = np.radians(ALPHA)
    CL = KP * a                           # linear lift law
    CD = CD0 + KI * CL**2
    LD = CL / CD
    # Cm = sin a (cos a - cot a0 sin a): zero at a0 (downward), maximum at a0/2 (closed form)
    Cm = 0.02 * np.sin(a) * (np.cos(a) - np.sin(a) / np.tan(np.radians(A0)))
    curves = {k: (("set", "alpha"), np.vstack([v, v])) for k, v in
              {"CL": CL, "CD": CD, "LD": LD, "Cm_cg": Cm}.items()}
    coefs = ["Kp", "Kv", "CD0", "Ki"]
    value = np.array([[2.6, 1.25, 0.054, 0.29], [2.4, 0.9, 0.03, 0.25 if ki_fitted else np.nan]])
    ds = xr.Dataset(
        {**curves, "value": (("set", "coefficient"), value), "stderr": (("set", "coefficient"), 0.01 * np.ones((2, 4)))},
        coords={"set": ["paper", "external"], "coefficient": coefs, "alpha": ALPHA})
    if selected is not None:
        ds.attrs["selected_set"] = selected
    return ds


V = np.round(0.1 + 0.2 * np.arange(65), 10)  # 0.1 ... 12.9, the config grid
MASS, G = 1.6, 9.81
W = MASS * G
BAD = 30  # an unconverged point carrying garbage that must be ignored


def trim_ds():
    alpha = 90.0 - 6.5 * V                   # linear in V, so quadratics in alpha stay quadratics in V
    a = np.radians(alpha)
    # features off the published values (40 deg for both; issue 18: a mutant returning the printed
    # number must fail): half the weight at 36 deg, the horizontal force's maximum at 43 deg
    Fz = W * (0.5 + (alpha - 36.0) / 100.0)  # propeller vertical force: half the weight at 36 deg
    Fx = 3.0 - ((alpha - 43.0) / 10.0) ** 2  # propeller horizontal force: maximum at 43 deg
    T = Fz * np.sin(a) + Fx * np.cos(a)      # invert Fz = T sin a + N cos a, Fx = T cos a - N sin a
    N = Fz * np.cos(a) - Fx * np.sin(a)
    data = {
        "alpha": alpha,
        "alpha_w": 18.0 - (alpha - 30.0) ** 2 / 50.0,
        "thrust": T,
        "N_p": N,
        "delta_m": 12.0 - (V - 6.0) ** 2 / 4.0,
        "power": 90.0 + (V - 8.0) ** 2,
        "V_R": 5.0 + (V - 5.5) ** 2,
        "residual": np.full(V.size, 1e-12),
    }
    for k in ("alpha_w", "power", "delta_m", "V_R"):
        data[k][BAD] = {"alpha_w": 80.0, "power": -1e3, "delta_m": 90.0, "V_R": -5.0}[k]
    data["residual"][BAD] = 1.0
    conv = np.ones(V.size, dtype=bool)
    conv[BAD] = False
    ds = xr.Dataset({k: ("V", v) for k, v in data.items()}, coords={"V": V})
    ds["converged"] = ("V", conv)
    ds.attrs.update(mass=MASS, g=G)
    return ds


def tunnel_ds():
    """The tunnel sweep: the trim fixture's curves (flaps fixed, so delta_m = 0) and the unbalanced
    moment M_cg, positive except at the unconverged point."""
    ds = trim_ds()
    ds["M_cg"] = ("V", 0.01 * ds["delta_m"].values)
    ds["M_cg"][BAD] = -1.0
    ds["delta_m"] = ds["delta_m"] * 0.0
    # the blade-element power model's limit (issue 19): the throttle reaches 1 at 16.6 m/s (not the
    # paper's 13: a mutant extractor returning the printed value fails)
    ds.attrs["propeller_model"] = "blade_element"
    ds["V_power_limit"] = ((), 16.6, {"reason": "the throttle reaches 1 at 16.600 m/s"})
    ds["V_max_powered"] = ((), 16.0)
    return ds


def modes_ds(eigs_by_V: dict):
    Vs = sorted(eigs_by_V)
    lam = np.array([eigs_by_V[v] for v in Vs], dtype=complex)
    return xr.Dataset({"eig_real": (("V", "mode"), lam.real), "eig_imag": (("V", "mode"), lam.imag)},
                      coords={"V": Vs, "mode": np.arange(lam.shape[1])})


def smooth_modes():
    s = V - 0.1
    # hover roots near, not at, the printed -5.38, 1.2 +- 2.03i, -1.46 (issue 18: mutation-resistant)
    lam = np.stack([-5.11 - 0.35 * s, (1.27 - 0.1 * s) + 1j * (1.91 - 0.05 * s),
                    (1.27 - 0.1 * s) - 1j * (1.91 - 0.05 * s), -1.52 + 0.01 * s, 0.0 * s], axis=1)
    return modes_ds({v: lam[i] for i, v in enumerate(V)})


T_SIM = np.round(np.arange(0.0, 20.0 + 1e-9, 0.01), 10)
# the synthetic transition's features differ from the published ones (V0 13, V_switch 3, theta0 10,
# theta at the switch 70, switch at 13 s, altitude variation 6 m): issue 18, a mutant extractor that
# returns the printed number fails
TS = 12.7
V0_SIM, VSW_SIM, TH0_SIM, TH_SW_SIM, ALT_AMP = 12.6, 3.4, 11.3, 71.7, 2.6
DAMP_TAU = 0.4  # s, decay time of the post-switch oscillation (damped to a tenth well within 2 s)


def sim_ds(with_attr=True):
    t = T_SIM
    post = t >= TS
    airspeed = np.where(post, VSW_SIM * np.exp(-(t - TS) / 0.4), V0_SIM - (V0_SIM - VSW_SIM) * t / TS)
    theta = np.where(post, TH_SW_SIM + 10.0 - 10.0 * np.exp(-(t - TS) / DAMP_TAU) * np.cos(3.0 * (t - TS)),
                     TH0_SIM + (TH_SW_SIM - TH0_SIM) * t / TS)
    alpha_w = np.where(post, 0.3, TH0_SIM - 1.0 + 5.0 * t / TS)
    altitude = 100.0 + ALT_AMP * (1.0 - np.cos(np.pi * t / 20.0))
    ds = xr.Dataset({"airspeed": ("time", airspeed), "theta": ("time", theta), "alpha_w": ("time", alpha_w),
                     "q": ("time", np.gradient(theta, t)),
                     "altitude": ("time", altitude), "controller_mode": ("time", post.astype(np.int8))},
                    coords={"time": t})
    if with_attr:
        ds.attrs["switch_time"] = TS
    return ds


def lqr_ds(unstable_at=None):
    lam = np.tile(np.array([-1.0, -2.0 + 1.0j, -2.0 - 1.0j, -3.0, -0.5]), (V.size, 1))
    if unstable_at is not None:
        lam[unstable_at, 0] = 0.2
    return xr.Dataset({"cl_eig_real": (("V", "mode"), lam.real), "cl_eig_imag": (("V", "mode"), lam.imag)},
                      coords={"V": V, "mode": np.arange(5)})


def full_artifacts():
    return {"vertigo/aero": aero_ds(), "vertigo/trim": trim_ds(), "vertigo/tunnel": tunnel_ds(),
            "vertigo/modes": smooth_modes(),
            "vertigo/lqr": lqr_ds(), "vertigo/sim_transition": sim_ds()}


def run(cid, arts):
    return ev.EXTRACTORS[cid](arts)


# ----------------------------------------------------------------------------- claims table

def test_claims_table_format(claims):
    assert list(claims.columns) == COLUMNS
    assert claims["claim_id"].is_unique
    assert (claims["paper"] == PAPER).all()
    assert claims["claim_id"].str.fullmatch(r"V001-[A-Z0-9-]+").all()
    assert set(claims["role"]) <= {"calibration", "validation", "audit", "setting", "cross-check"}
    assert set(claims["kind"]) <= {"quantitative", "qualitative", "structural"}
    for col in ("location", "quantity", "unit", "tolerance_reason", "note", "condition"):
        assert (claims[col].str.strip() != "").all(), col
    tol = claims["tolerance"].astype(float)
    val = claims["value"].astype(float)
    assert np.isfinite(val).all() and (tol >= 0).all()


def test_calibration_targets_are_the_lead_s(claims):
    cal = set(claims.loc[claims["role"] == "calibration", "claim_id"])
    # fitted parameters' targets; the simulation settings taken from the paper (the hand-over window is
    # 15 - 13 s, sec. 9.0, so the hover time is one) and the paper's
    # own model inputs (x_p, x_e, C_mdm, C_Ldm: config values, issue 18) are role setting
    assert cal == {"V001-CM-ZERO", "V001-DM-MAX", "V001-P-HOVER", "V001-EIG13-1", "V001-EIG13-2",
                   "V001-EIG13-3RE", "V001-EIG13-3IM", "V001-EIG13-ZERO"}
    assert set(claims.loc[claims["role"] == "setting", "claim_id"]) == {
        "V001-SIM-V0", "V001-SIM-VSWITCH", "V001-SIM-T-SWITCH", "V001-SIM-T-HOVER", "V001-XP", "V001-XE", "V001-CMDM", "V001-CLDM"}
    assert set(claims.loc[claims["role"] == "cross-check", "claim_id"]) == {
        "V001-KP", "V001-KV", "V001-CD0", "V001-KI"}
    row = claims.set_index("claim_id")
    assert row.loc["V001-CM-ZERO", "unit"] == "degree" and float(row.loc["V001-CM-ZERO", "value"]) == 15
    for cid in ("V001-EIG01-1", "V001-EIG01-2RE", "V001-EIG01-2IM", "V001-EIG01-3", "V001-EIG01-ZERO"):
        assert row.loc[cid, "role"] == "validation"


def _half_unit_of_last_digit(text: str) -> float:
    exp = Decimal(text.lstrip("-")).as_tuple().exponent
    return 0.5 * 10.0 ** exp


#: rule G (data/published/README.md): half the paper's grid step, converted with the paper's alpha(V)
GRID_TOLERANCE = {
    "V001-VR-MIN-V": 0.2 / 2, "V001-TUNNEL-VMAX": 1.0 / 2, "V001-P-MIN-V": 1.0 / 2,
    "V001-VR-MIN-ALPHA": (50 - 20) / (9 - 4) * 0.2 / 2, "V001-AW-MAX-ALPHA": (50 - 20) / (9 - 4) * 0.2 / 2,
    "V001-P-MIN-ALPHA": (20 - 13) / (13 - 9) * 1.0 / 2,
}


def test_tolerance_policy(claims):
    """Each tolerance follows the rule its reason names (data/published/README.md)."""
    for _, r in claims.iterrows():
        rule = r["tolerance_reason"].split(":")[0]
        tol, val = float(r["tolerance"]), float(r["value"])
        if rule == "P":
            assert tol == pytest.approx(_half_unit_of_last_digit(r["value"])), r["claim_id"]
        elif rule == "A":
            expected = 2.0 if r["unit"] == "degree" else 0.1 * abs(val)
            assert tol == pytest.approx(expected), r["claim_id"]
        elif rule == "Z":
            assert val == 0 and tol in (1e-6, 0.01), r["claim_id"]
        elif rule == "B":
            assert tol == 0 and val == int(val), r["claim_id"]
        elif rule == "G":
            # at least half the paper's grid step, and never tighter than P for the printed number
            assert tol >= _half_unit_of_last_digit(r["value"]) - 1e-12, r["claim_id"]
            assert tol == pytest.approx(GRID_TOLERANCE[r["claim_id"]]), r["claim_id"]
        else:
            pytest.fail(f"{r['claim_id']}: tolerance_reason must start with P:, A:, Z:, B: or G:, got {rule!r}")
        assert tol > 0 or rule == "B", r["claim_id"]


def test_every_claim_has_an_extractor_and_back(claims):
    ids = set(claims["claim_id"])
    assert set(ev.EXTRACTORS) == ids
    assert set(ev.NOT_REPRODUCIBLE) <= ids
    for cid, reason in ev.NOT_REPRODUCIBLE.items():
        value, note = run(cid, full_artifacts())
        assert value is None and reason in note
        assert "not reproducible" in claims.set_index("claim_id").loc[cid, "note"]


def test_every_extractor_returns_value_and_note_on_full_artifacts():
    arts = full_artifacts()
    for cid, fn in ev.EXTRACTORS.items():
        value, note = fn(arts)
        assert value is None or isinstance(value, float), cid
        assert isinstance(note, str) and note, cid
        if cid not in ev.NOT_REPRODUCIBLE:
            assert value is not None, (cid, note)


def test_errata_table():
    er = pd.read_csv(ERRATA, dtype=str, keep_default_na=False)
    assert list(er.columns) == ["erratum_id", "paper", "location", "printed", "corrected", "evidence", "disputes"]
    assert er["erratum_id"].is_unique and (er["paper"] == PAPER).all()
    assert er["erratum_id"].str.fullmatch(r"E001-[A-Z0-9-]+").all()
    for col in ("location", "printed", "corrected", "evidence"):
        assert (er[col].str.strip() != "").all(), col


# ----------------------------------------------------------------------------- missing artifacts

@pytest.mark.parametrize("cid, name", [
    ("V001-CM-ZERO", "vertigo/aero"), ("V001-P-MIN", "vertigo/tunnel"), ("V001-AW-MAX", "vertigo/trim"),
    ("V001-EIG13-2", "vertigo/modes"),
    ("V001-CL-STABLE-ALL", "vertigo/lqr"), ("V001-SIM-ALT-VAR", "vertigo/sim_transition"),
])
def test_missing_artifact(cid, name):
    arts = full_artifacts()
    del arts[name]
    assert run(cid, arts) == (None, f"artifact {name} not built")
    assert run(cid, {})[0] is None


def test_missing_variable_and_attribute():
    arts = full_artifacts()
    arts["vertigo/tunnel"] = arts["vertigo/tunnel"].drop_vars("power")
    value, note = run("V001-P-MIN", arts)
    assert value is None and "power" in note
    value, note = run("V001-CM-ZERO", {"vertigo/aero": aero_ds(selected=None)})
    assert value is None and "selected_set" in note


# ----------------------------------------------------------------------------- aero

def test_aero_curves_closed_forms():
    arts = {"vertigo/aero": aero_ds()}
    assert run("V001-CL-ZERO", arts)[0] == pytest.approx(0.0, abs=1e-15)
    assert run("V001-CDMIN-ALPHA", arts)[0] == pytest.approx(0.0, abs=1e-9)
    cl_star = math.sqrt(CD0 / KI)
    assert run("V001-LDMAX", arts)[0] == pytest.approx(1 / (2 * math.sqrt(CD0 * KI)), rel=1e-4)
    assert run("V001-LDMAX-ALPHA", arts)[0] == pytest.approx(math.degrees(cl_star / KP), abs=0.05)
    assert run("V001-CM-ZERO", arts)[0] == pytest.approx(A0, abs=0.01)
    assert run("V001-CM-ZERO-STABLE", arts)[0] == 1.0
    assert run("V001-CM-SLOPE-NEG", arts)[0] == pytest.approx(A0 / 2, abs=0.02)  # tan 2a = tan a0
    assert run("V001-CM-AC-AHEAD", arts)[0] == 1.0


def test_cm_without_zero_is_nan():
    ds = aero_ds()
    ds["Cm_cg"] = ds["Cm_cg"] * 0 + 0.01 * np.sin(np.radians(ALPHA))  # positive for alpha > 0, no zero
    value, note = run("V001-CM-ZERO", {"vertigo/aero": ds})
    assert math.isnan(value) and "no downward zero crossing" in note


def test_selected_set_is_used():
    ds = aero_ds(selected="external")
    ds["CL"].loc[{"set": "external"}] = ds["CL"].sel(set="external") + 0.1
    assert run("V001-CL-ZERO", {"vertigo/aero": ds})[0] == pytest.approx(0.1)
    assert run("V001-CL-ZERO", {"vertigo/aero": aero_ds()})[0] == pytest.approx(0.0)


def test_external_coefficients():
    arts = {"vertigo/aero": aero_ds()}
    assert run("V001-KP", arts)[0] == 2.4 and run("V001-KV", arts)[0] == 0.9
    assert run("V001-KI", arts)[0] == 0.25
    value, note = run("V001-KI", {"vertigo/aero": aero_ds(ki_fitted=False)})  # NaN: not fitted
    assert value is None and "not fitted" in note


# ----------------------------------------------------------------------------- trim

def test_trim_extrema_and_filtering():
    arts = {"vertigo/trim": trim_ds(), "vertigo/tunnel": tunnel_ds()}
    assert run("V001-P-MIN", arts)[0] == pytest.approx(90.0, abs=1e-9)
    assert run("V001-P-MIN-V", arts)[0] == pytest.approx(8.0, abs=1e-9)
    assert run("V001-P-MIN-ALPHA", arts)[0] == pytest.approx(90.0 - 6.5 * 8.0, abs=1e-9)
    assert run("V001-P-HOVER", arts)[0] == pytest.approx(90.0 + 7.9**2)
    value, note = run("V001-P-13", arts)
    assert value == pytest.approx(90.0 + 4.9**2) and "12.9" in note  # nearest point of the 0.1/0.2 grid
    assert run("V001-P-MAX-AT-HOVER", arts)[0] == 1.0
    assert run("V001-AW-MAX", arts)[0] == pytest.approx(18.0, abs=1e-9)
    assert run("V001-AW-MAX-ALPHA", arts)[0] == pytest.approx(30.0, abs=1e-9)
    assert run("V001-AW-NOSTALL", arts)[0] == 1.0  # the 80 deg of the unconverged point is ignored
    assert run("V001-DM-MAX", arts)[0] == pytest.approx(12.0, abs=1e-9)
    assert run("V001-DM-WITHIN-30", arts)[0] == 1.0
    assert run("V001-DM-SLOPE-INVERSION", arts)[0] == 1.0
    assert run("V001-DM-POSITIVE", arts)[0] == 1.0
    assert run("V001-VR-MIN-V", arts)[0] == pytest.approx(5.5, abs=1e-9)
    assert run("V001-VR-MIN-ALPHA", arts)[0] == pytest.approx(90.0 - 6.5 * 5.5, abs=1e-9)
    assert run("V001-REG-ALPHA9", arts)[0] == pytest.approx(90.0 - 6.5 * 9.0)  # interpolated, 9 is off the grid
    value, note = run("V001-REG-ALPHA13", arts)
    assert value == pytest.approx(90.0 - 6.5 * 12.9) and "nearest" in note
    assert run("V001-TRIM-CONVERGED", arts)[0] == pytest.approx(64 / 65)
    assert run("V001-TRIM-RELERR", arts)[0] == 0.0


def test_propeller_force_decomposition():
    arts = {"vertigo/trim": trim_ds(), "vertigo/tunnel": tunnel_ds()}
    # PROP-HALF40: the vertical share at alpha = 40 deg is 0.5 + (40 - 36)/100 = 0.54 (not the printed 0.5)
    assert run("V001-PROP-HALF40", arts)[0] == pytest.approx(0.54, abs=1e-9)
    assert run("V001-PROPX-MAX-ALPHA", arts)[0] == pytest.approx(43.0, abs=1e-9)
    assert run("V001-PROPZ-INCREASING", arts)[0] == 1.0
    ds = trim_ds()
    ds["thrust"][0] = 1.01 * W  # hover point: thrust above the weight
    assert run("V001-PROP-HOVER-GT-W", {"vertigo/tunnel": ds})[0] == 1.0
    ds["thrust"][0] = 0.99 * W
    assert run("V001-PROP-HOVER-GT-W", {"vertigo/tunnel": ds})[0] == 0.0


def test_speed_without_sweep_point():
    ds = trim_ds().sel(V=slice(None, 6.0))
    value, note = run("V001-REG-ALPHA13", {"vertigo/tunnel": ds})
    assert value is None and "within" in note


SECTION3 = ("V001-REG-ALPHA13", "V001-REG-ALPHA9", "V001-REG-ALPHA4", "V001-P-MIN", "V001-P-MIN-V",
            "V001-P-MIN-ALPHA", "V001-P-MAX-AT-HOVER", "V001-P-13", "V001-PROP-HALF40", "V001-PROP-HOVER-GT-W",
            "V001-DM-POSITIVE")


def test_tunnel_claims_read_the_tunnel_sweep():
    """The section-3 claims (flaps 0, moment unbalanced) read vertigo/tunnel and never the trimmed sweep;
    the section-5 claims read vertigo/trim."""
    from vtolstudy.claims.verdict import run_extractors
    tun = tunnel_ds()
    tun["power"] = tun["power"] + 7.0          # a tunnel sweep distinguishable from the trim sweep
    tun["alpha"] = tun["alpha"] + 3.0
    got = run_extractors(ev.EXTRACTORS, {"vertigo/trim": trim_ds(), "vertigo/tunnel": tun})
    for cid in SECTION3:
        assert got[cid].read == ("vertigo/tunnel",), cid
    for cid in ("V001-AW-MAX", "V001-DM-MAX", "V001-VR-MIN-V", "V001-PROPX-MAX-ALPHA", "V001-P-HOVER"):
        assert got[cid].read == ("vertigo/trim",), cid
    assert got["V001-P-MIN"].value == pytest.approx(97.0)
    assert got["V001-REG-ALPHA9"].value == pytest.approx(93.0 - 6.5 * 9.0)
    # without the tunnel sweep the section-3 claims have no value, whatever the trim sweep says
    only_trim = run_extractors(ev.EXTRACTORS, {"vertigo/trim": trim_ds()})
    assert all(only_trim[cid].value is None for cid in SECTION3)


def test_regime_boundary_is_an_inequality():
    """V001-REG-ALPHA4: alpha >= 48 deg below 4 m/s and <= 52 deg from 4 m/s up."""
    Vs = np.array([0.1, 2.0, 3.9, 4.1, 8.0])

    def ds(alpha):
        d = xr.Dataset({"alpha": ("V", np.asarray(alpha, float)), "converged": ("V", np.ones(5, bool))},
                       coords={"V": Vs})
        return {"vertigo/tunnel": d}
    assert run("V001-REG-ALPHA4", ds([88, 70, 49, 51, 20]))[0] == 1.0
    assert run("V001-REG-ALPHA4", ds([88, 70, 47, 45, 20]))[0] == 0.0   # 47 deg below 4 m/s
    assert run("V001-REG-ALPHA4", ds([88, 70, 60, 53, 20]))[0] == 0.0   # 53 deg at 4.1 m/s


# ----------------------------------------------------------------------------- modes

def test_eigenvalue_matching_respects_class():
    # decoy: a complex pair nearer to the real claim -1.46 than the real eigenvalue -1.0
    row = [-5.38, -1.45 + 0.01j, -1.45 - 0.01j, -1.0, 0.0]
    arts = {"vertigo/modes": modes_ds({0.1: row, 0.3: row})}
    value, note = run("V001-EIG01-3", arts)
    assert value == -1.0 and "-1" in note and "V = 0.1" in note
    assert run("V001-EIG01-1", arts)[0] == -5.38
    assert run("V001-EIG01-ZERO", arts)[0] == 0.0
    # the complex claim 1.2 + 2.03i can only match the pair, and the member with imag > 0
    assert run("V001-EIG01-2RE", arts)[0] == -1.45
    assert run("V001-EIG01-2IM", arts)[0] == 0.01
    # no sweep point near 13 m/s: no search across the sweep
    value, note = run("V001-EIG13-2", arts)
    assert value is None and "13" in note


def test_eigenvalue_class_absent_is_nan():
    arts = {"vertigo/modes": modes_ds({0.1: [-5.0, -2.0, -1.0, -0.5, 0.0]})}
    value, note = run("V001-EIG01-2IM", arts)
    assert math.isnan(value) and "no complex eigenvalue" in note


def test_eigenvalues_at_13_use_nearest_grid_point():
    arts = {"vertigo/modes": smooth_modes()}
    value, note = run("V001-EIG13-1", arts)
    assert value == pytest.approx(-5.11 - 0.35 * 12.8) and "12.9" in note
    assert run("V001-EIG01-2IM", arts)[0] == pytest.approx(1.91)
    assert run("V001-EIG01-1", arts)[0] == pytest.approx(-5.11)


def test_mode_sweep_statements():
    arts = {"vertigo/modes": smooth_modes()}
    assert run("V001-EIG-COUNT", arts)[0] == 5.0
    # Re(pair) = 1.27 - 0.1 (V - 0.1) > 1e-6 for V <= 12.7 m/s: 64 of the 65 speeds are unstable
    assert run("V001-OL-UNSTABLE-ALL", arts)[0] == pytest.approx(64 / 65)
    assert run("V001-POLES-SMOOTH", arts)[0] == 1.0
    ds = smooth_modes()
    ds["eig_real"][20, 0] = -40.0  # a jump
    assert run("V001-POLES-SMOOTH", {"vertigo/modes": ds})[0] == 0.0


def test_unstable_fraction_counts_speeds():
    stable = [-1.0, -2.0 + 1j, -2.0 - 1j, -3.0, 0.0]
    unstable = [-1.0, 0.5 + 1j, 0.5 - 1j, -3.0, 0.0]
    arts = {"vertigo/modes": modes_ds({0.1: unstable, 0.3: unstable, 0.5: stable, 0.7: unstable})}
    assert run("V001-OL-UNSTABLE-ALL", arts)[0] == pytest.approx(0.75)  # the zero eigenvalue never counts


def test_closed_loop_stability_fraction():
    assert run("V001-CL-STABLE-ALL", {"vertigo/lqr": lqr_ds()})[0] == 1.0
    assert run("V001-CL-STABLE-ALL", {"vertigo/lqr": lqr_ds(unstable_at=3)})[0] == pytest.approx(64 / 65)


# ----------------------------------------------------------------------------- simulation

def test_simulation_features():
    arts = {"vertigo/sim_transition": sim_ds()}
    assert run("V001-SIM-V0", arts)[0] == V0_SIM
    assert run("V001-SIM-VSWITCH", arts)[0] == pytest.approx(VSW_SIM)
    assert run("V001-SIM-MODES", arts)[0] == 1.0
    assert run("V001-SIM-THETA-SWITCH", arts)[0] == pytest.approx(TH_SW_SIM)
    assert run("V001-SIM-THETA-SMOOTH", arts)[0] == 1.0
    assert run("V001-SIM-AW-MAX-LT20", arts)[0] == 1.0
    assert run("V001-SIM-AW-END", arts)[0] == pytest.approx(0.3)
    assert run("V001-SIM-T-HOVER", arts)[0] == pytest.approx(TS + 0.4 * math.log(VSW_SIM / 0.5), abs=0.011)
    assert run("V001-SIM-T-SWITCH", arts)[0] == TS
    assert run("V001-SIM-OSC-DAMPED", arts)[0] == 1.0
    assert run("V001-SIM-ALT-VAR", arts)[0] == pytest.approx(2 * ALT_AMP)


def test_switch_time_from_controller_mode_and_undamped():
    ds = sim_ds(with_attr=False)
    assert run("V001-SIM-T-SWITCH", {"vertigo/sim_transition": ds})[0] == TS
    t = T_SIM
    ds["theta"] = ("time", np.where(t >= TS, TH_SW_SIM + 10.0 - 10.0 * np.cos(3.0 * (t - TS)),
                                    TH0_SIM + (TH_SW_SIM - TH0_SIM) * t / TS))
    ds["q"] = ("time", np.gradient(ds["theta"].values, t))
    assert run("V001-SIM-OSC-DAMPED", {"vertigo/sim_transition": ds})[0] == 0.0
    ds["airspeed"] = ds["airspeed"] * 0 + 2.0
    value, note = run("V001-SIM-T-HOVER", {"vertigo/sim_transition": ds})
    assert math.isnan(value) and "not reached" in note


# ----------------------------------------------------------------------------- audits

def test_audits_closed_forms():
    disk = math.pi * 0.25**2
    assert run("V001-REFAREA-RATIO", {})[0] == pytest.approx(0.24 / disk)
    assert run("V001-KV-GT-PI", {})[0] == 0.0
    assert run("V001-KV-WINGREF", {})[0] == pytest.approx(1.25 * disk / 0.24)
    assert run("V001-CM-STALL-GAP", {})[0] == 8.0
    assert run("V001-FZ-WEIGHT", {})[0] == pytest.approx(1.6 * 9.80665 / 10)
    assert run("V001-NSTATES-13", {})[0] == 14.0


def test_hover_root_audit_algebra_by_hand():
    """The pendulum cubic's coefficients from known derivatives, and back (V001-EIG01-SIGN)."""
    from vtolstudy.vertigo.extract.audits import hover_cubic_implications
    g = 9.81
    Zw, Zq, Mw, Mq = -2.0, 0.0, 3.0, -1.0           # physically signed
    A = np.array([[Zw, Zq, -g], [Mw, Mq, 0.0], [0.0, 1.0, 0.0]])
    d = hover_cubic_implications(np.linalg.eigvals(A), g)
    assert d["S1"] == pytest.approx(Zw + Mq) and d["S2"] == pytest.approx(Zw * Mq - Zq * Mw)
    assert d["M_w"] == pytest.approx(Mw) and d["physical"]
    assert sorted(np.real(d["Zw_Mq_if_Zq0"])) == pytest.approx([-2.0, -1.0])
    # the printed set: heave -1.46, cubic {-5.38, 1.2 +- 2.03i} -> S2 = -7.3511, Z_q >= 2.41 needed
    d = hover_cubic_implications([-5.38, 1.2 + 2.03j, 1.2 - 2.03j], g)
    assert d["S1"] == pytest.approx(-2.98) and d["S2"] == pytest.approx(-7.3511)
    assert d["M_w"] == pytest.approx(29.917642 / g) and not d["physical"]
    assert d["Zq_needed"] == pytest.approx(7.3511 / (29.917642 / g))
    assert run("V001-EIG01-SIGN", {})[0] == 0.0


def test_tunnel_vmax_reads_the_power_limit():
    """V001-TUNNEL-VMAX: the highest whole speed below the power limit of the blade-element model; not
    reproducible with the actuator disk (no limit) or when the continuation found none."""
    ds = tunnel_ds()
    assert run("V001-TUNNEL-VMAX", {"vertigo/tunnel": ds})[0] == 16.0
    ad = ds.copy()
    ad.attrs["propeller_model"] = "actuator_disk"
    value, note = run("V001-TUNNEL-VMAX", {"vertigo/tunnel": ad})
    assert value is None and "no motor power limit" in note
    none = ds.copy()
    none["V_power_limit"] = ((), np.nan, {"reason": "the throttle stays below 1 up to 40 m/s"})
    value, note = run("V001-TUNNEL-VMAX", {"vertigo/tunnel": none})
    assert value is None and "stays below 1" in note


def test_osc_damped_can_fail_for_a_run_that_settles():
    """Issue 18: the former criterion passed any settling run. A slowly damped oscillation (decay time
    2 s: it settles by the end of the run, but keeps 37 % of its amplitude 2 s after the peak) fails now;
    mutant killed: 'return 1.0' / the last-quarter-vs-first-quarter test."""
    t = T_SIM
    for tau, want in ((0.4, 1.0), (2.0, 0.0), (0.85, 1.0)):
        ds = sim_ds()
        th = np.where(t >= TS, TH_SW_SIM + 10.0 - 10.0 * np.exp(-(t - TS) / tau) * np.cos(3.0 * (t - TS)),
                      TH0_SIM + (TH_SW_SIM - TH0_SIM) * t / TS)
        ds["theta"] = ("time", th)
        ds["q"] = ("time", np.gradient(th, t))
        value, note = run("V001-SIM-OSC-DAMPED", {"vertigo/sim_transition": ds})
        assert value == want, (tau, note)
        q = np.abs(ds["q"].values)[t >= TS]
        assert q[-1] < 0.1 * q.max() or tau == 2.0  # every case settles by the end (7.3 s after the switch)


def test_osc_damped_judges_the_whole_response_whatever_the_window():
    """Issue 28: the damping measure reads the whole post-switch response, not a window after the switch.
    An undamped oscillation fails and a damped one (zeta 0.3) passes whether its peak comes at the switch
    or 1, 2 or 3.5 s later (as a longer hand-over window delays it); a growing one fails; an overdamped
    decay passes. Mutants killed: a fixed search window (the late peak of an undamped response would be
    missed), 'return 1.0'."""
    from vtolstudy.vertigo.extract.sim import damping_measure
    t = T_SIM
    w, zeta = 3.0, 0.3
    wd = w * math.sqrt(1 - zeta ** 2)
    for delay in (0.0, 1.0, 2.0, 3.5):
        t0 = TS + delay
        for kind, want in (("undamped", 0.0), ("damped", 1.0), ("growing", 0.0)):
            x = np.clip(t - t0, 0, None)
            env = {"undamped": np.ones_like(x), "damped": np.exp(-zeta * w * x), "growing": np.exp(0.05 * x)}[kind]
            q = np.where(t >= t0, 20.0 * env * np.cos(wd * x), 0.0)
            q = np.where((t >= TS) & (t < t0), 2.0 * np.sin(np.pi * (t - TS) / max(delay, 1e-9)), q)
            ds = sim_ds()
            ds["q"] = ("time", q)
            value, note = run("V001-SIM-OSC-DAMPED", {"vertigo/sim_transition": ds})
            assert value == want, (delay, kind, note)
    # by hand: a damped cosine's measure is its envelope two cycles after the peak
    tt = np.linspace(0, 20, 20001)
    q = np.exp(-zeta * w * tt) * np.cos(wd * tt)
    D, P, tp, t4, n = damping_measure(tt, q)
    assert P == pytest.approx(1.0) and tp == 0.0 and n >= 4
    # fourth zero crossing at t = (2*4 - 1) pi / (2 wd); the largest |q| after it is the next peak
    assert t4 == pytest.approx(7 * np.pi / (2 * wd), abs=2e-3)
    assert D == pytest.approx(np.exp(-zeta * w * 4 * np.pi / wd), rel=0.05)
    # overdamped: no crossing, read at the end
    D, *_ = damping_measure(tt, np.exp(-tt))
    assert D == pytest.approx(np.exp(-20.0))


def test_start_of_the_transition_is_judged_on_the_trim_at_13():
    """Issue 18: V001-SIM-THETA0 and V001-SIM-AW0-EQ-THETA0 are trim quantities at 13 m/s (the simulation
    starts from that equilibrium): read from trim.nc (the fixture's end point 12.9 m/s), not the simulation."""
    arts = {"vertigo/trim": trim_ds(), "vertigo/sim_transition": sim_ds()}
    a = 90.0 - 6.5 * 12.9
    value, note = run("V001-SIM-THETA0", arts)
    assert value == pytest.approx(a) and value != TH0_SIM and "trim" in note
    assert run("V001-SIM-AW0-EQ-THETA0", arts)[0] == pytest.approx(18.0 - (a - 30.0) ** 2 / 50.0 - a)
    value, note = run("V001-SIM-THETA0", {"vertigo/sim_transition": sim_ds()})
    assert value is None  # no trim artifact: not the simulation's first sample


def test_hover_erratum_needs_a_positive_pitch_stiffness():
    """E001-EIG01-HOVER (issue 18): with Z_q = 0 and physically signed Z_w, M_q, the printed cubic
    {-5.38, 1.2 +- 2.03i} needs M_theta = Z_w M_q + 7.351 > 0 in the pendulum block (the algebra of the
    erratum's evidence), e.g. Z_w = -0.5, M_q = -2.48 -> M_theta = 8.59 s-2."""
    g = 9.81
    s3 = np.poly([-5.38, 1.2 + 2.03j, 1.2 - 2.03j]).real  # s^3 + 2.98 s^2 - 7.351 s + 29.92
    for Zw in (-0.1, -0.5, -1.5):
        Mq = -s3[1] - Zw
        Mth = Zw * Mq - s3[2]
        Mw = (s3[3] - Zw * Mth) / g
        A3 = np.array([[Zw, 0.0, -g], [Mw, Mq, Mth], [0.0, 1.0, 0.0]])
        assert np.sort_complex(np.linalg.eigvals(A3)) == pytest.approx(np.sort_complex(np.roots(s3)), abs=1e-9)
        assert Mq <= 0 and Mth >= 7.35
