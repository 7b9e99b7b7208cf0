"""Issue 28: the identification's model-form spread (refits to every subset of the targets that
determines the parameters), its range, the unbounded optimum, and the hover roots' reach, against a
hand-made system whose eigenvalues are closed forms of (Iy, Cm_q)."""
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from vtolstudy.claims.fits import fit_record, param_text
from vtolstudy.vertigo import identify as I

SIG = 0.1


def system(Iy, Cmq):
    """Eigenvalues -1/Iy (real), 5 + Cm_q (real), Cm_q/2 +- 2 Iy i (pair): block diagonal."""
    return np.array([[-1.0 / Iy, 0, 0, 0],
                     [0, 5.0 + Cmq, 0, 0],
                     [0, 0, 0.5 * Cmq, -2.0 * Iy],
                     [0, 0, 2.0 * Iy, 0.5 * Cmq]])


def targets(t2=4.0):
    return [{"kind": "real", "value": complex(-10.0, 0), "sigma": SIG, "claims": "T1"},
            {"kind": "real", "value": complex(t2, 0), "sigma": SIG, "claims": "T2"},
            {"kind": "complex", "value": complex(-0.5, 1.0), "sigma": SIG, "sigma_im": SIG, "claims": "P-RE,P-IM"}]


STARTS = [(0.05, -0.5), (0.3, -2.0), (1.0, -4.0)]
BOUNDS = ((0.01, 5.0), (-20.0, 0.0))


def test_subsets_are_those_that_can_determine_two_parameters():
    # single real targets (one residual) cannot fix two parameters; the pair alone (two residuals) can
    assert I.target_subsets(targets()) == [(2,), (0, 1), (0, 2), (1, 2), (0, 1, 2)]


def test_subset_refits_against_the_hand_case():
    rows = {r["subset"]: r for r in I.subset_fits(system, targets(), STARTS, BOUNDS)}
    # T1 + T2 exactly: -1/Iy = -10, 5 + Cm_q = 4
    r = rows["T1 + T2"]
    assert (r["Iy"], r["Cm_q"], r["dof"]) == (pytest.approx(0.1, rel=1e-6), pytest.approx(-1.0, abs=1e-6), 0)
    assert r["chi2"] == pytest.approx(0.0, abs=1e-12) and r["determined"]
    # the pair alone: Cm_q / 2 = -0.5, 2 Iy = 1
    r = rows["P-RE,P-IM"]
    assert (r["Iy"], r["Cm_q"]) == (pytest.approx(0.5, rel=1e-6), pytest.approx(-1.0, abs=1e-6))
    # T2 + pair: Cm_q = -1 meets both T2 and the real part; 2 Iy = 1
    r = rows["T2 + P-RE,P-IM"]
    assert (r["Iy"], r["Cm_q"], r["chi2"]) == (pytest.approx(0.5, rel=1e-6), pytest.approx(-1.0, abs=1e-6),
                                               pytest.approx(0.0, abs=1e-10))
    # T1 + pair: Cm_q = -1 exactly; Iy minimises (10 - 1/Iy)^2 + (2 Iy - 1)^2 (one-dimensional, by hand)
    m = minimize_scalar(lambda y: (10 - 1 / y) ** 2 + (2 * y - 1) ** 2, bounds=(0.05, 1.0), method="bounded",
                        options={"xatol": 1e-12})
    r = rows["T1 + P-RE,P-IM"]
    assert r["Iy"] == pytest.approx(m.x, rel=1e-5) and r["Cm_q"] == pytest.approx(-1.0, abs=1e-6)
    assert r["chi2"] == pytest.approx(m.fun / SIG ** 2, rel=1e-5) and r["dof"] == 1
    rng = I.model_form_range(list(rows.values()))
    assert rng["Iy"] == (pytest.approx(0.1, rel=1e-6), pytest.approx(0.5, rel=1e-6))


def test_a_refit_on_a_search_limit_does_not_determine_the_range():
    # Iy's lower search limit above the T1+T2 answer (0.1): that refit runs into the limit and is left out
    rows = I.subset_fits(system, targets(), STARTS, ((0.2, 5.0), (-20.0, 0.0)))
    r = {x["subset"]: x for x in rows}["T1 + T2"]
    assert r["Iy"] == pytest.approx(0.2) and r["at_bound"] and not r["determined"]
    assert I.model_form_range(rows)["Iy"][0] > 0.2


def test_the_physical_bound_and_where_the_fit_would_go():
    # T2 = 6 needs Cm_q = +1: the bounded fit stops at Cm_q = 0 (a physical limit: still determined)
    tg = targets(t2=6.0)
    rows = {r["subset"]: r for r in I.subset_fits(system, tg, STARTS, BOUNDS)}
    r = rows["T1 + T2"]
    assert r["Cm_q"] == pytest.approx(0.0, abs=1e-9) and r["at_bound"] and r["determined"]
    free = I.fit_dynamics_free(system, tg[:2], STARTS, BOUNDS[0])
    assert free["Cm_q"] == pytest.approx(1.0, abs=1e-6) and free["Iy"] == pytest.approx(0.1, rel=1e-6)
    # the full fit: Birge-scaled errors are the unscaled ones times sqrt(chi2_red), the p-value chi2's
    f = I.fit_dynamics(system, tg, STARTS, BOUNDS)
    assert f["Cm_q_at_bound"] and not f["Iy_at_bound"]
    assert f["Iy_stderr_scaled"] == pytest.approx(f["Iy_stderr"] * math.sqrt(f["chi2_reduced"]), rel=1e-9)
    from scipy.stats import chi2
    assert f["p_value"] == pytest.approx(chi2.sf(f["chi2"], f["dof"]))


def test_a_parameter_at_its_bound_is_never_printed_with_plus_minus():
    p = {"name": "Cm_q", "value": -3e-18, "stderr": 0.0112, "scaled": 0.564, "unit": "rad-1", "at_bound": True,
         "bound": 0.0, "unbounded": 0.0282, "range": (-2.53, 0.0)}
    txt = param_text(p)
    assert txt.startswith("Cm_q at its bound 0 rad-1; the fit would go to +0.0282")
    assert "±" not in txt and "+-" not in txt
    rec = fit_record("identify", {"Iy": (0.0562, 0.0004), "Cm_q": (-3e-18, 0.0112)}, chi2_reduced=2529.0,
                     at_bound=["Cm_q"], units={"Iy": "kg m2", "Cm_q": "rad-1"},
                     scaled={"Iy": 0.02, "Cm_q": 0.564}, unbounded={"Cm_q": 0.0282}, bound_values={"Cm_q": 0.0})
    cm = [x for x in rec["params"] if x["name"] == "Cm_q"][0]
    assert "±" not in cm["text"] and not any("Cm_q" in f and ("+-" in f or "±" in f) for f in rec["flags"])
    iy = [x for x in rec["params"] if x["name"] == "Iy"][0]
    assert iy["text"] == "Iy = 0.0562 ± 0.02 kg m2 (Birge-scaled; unscaled ± 0.0004)"
    # the report's verdict-table caveat and identification paragraph print the same one-sided text
    from report import verdicts
    cav = verdicts.table(__import__("pandas").DataFrame(columns=["role", "kind", "status", "variant"]),
                         {"fits": [rec]})["caveats"]
    assert any("at its bound 0" in c["text"] for c in cav) and not any("±" in c["text"] for c in cav
                                                                         if "Cm_q" in c["text"])


def test_root_reach_over_a_range():
    # the real root -1/Iy over Iy in [0.1, 0.5] runs from -10 to -2; the pair's real part Cm_q/2 over [-2, 0]
    claims = (("R", "real", complex(-5.0, 0), "real"), ("PRE", "complex", complex(-0.5, 1.0), "real"),
              ("PIM", "complex", complex(-0.5, 1.0), "imag"))
    r = I.root_reach(system, (0.1, 0.5), (-2.0, 0.0), claims=claims, n=9)
    assert (r["R"]["low"], r["R"]["high"]) == (pytest.approx(-10.0), pytest.approx(-2.0))
    assert (r["PRE"]["low"], r["PRE"]["high"]) == (pytest.approx(-1.0), pytest.approx(0.0))
    assert (r["PIM"]["low"], r["PIM"]["high"]) == (pytest.approx(0.2), pytest.approx(1.0))
    assert r["R"]["best"] == pytest.approx(-5.0) and r["R"]["best_Iy"] == pytest.approx(0.2)
