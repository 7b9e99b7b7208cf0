"""Claim-to-artifact extractors for the ducted-fan VTOL paper (seed 000).

``EXTRACTORS[claim_id](artifacts) -> (reproduced_value, note)`` for every row of
data/published/claims_ducted.csv.  ``artifacts`` is a ``dict[str, xarray.Dataset]``
keyed by artifact name: ``"ducted/trim_hover"``, ``"ducted/bemt"``,
``"ducted/linear"``, ``"ducted/modes"``, ``"ducted/lqr"``, ``"ducted/audit"``,
``"ducted/sim_pitch_pulse"`` (contents in docs/architecture.md).

Return values: a float in the claim's unit; ``float('nan')`` when the pipeline
was evaluated but has no value of the claimed kind (e.g. no oscillatory mode);
``None`` when the claim cannot be computed (missing artifact or variable, or
not reproducible at all: ``NOT_REPRODUCIBLE`` gives the reason).  Notes say
what was computed.

Audit claims read ``ducted/audit``, the evidence the ``ducted_audit`` rule
computes from the paper's own tables (data/ducted/*.csv) and equations; the
hover-eigenvalue audits read the pipeline's ``ducted/modes`` (the eigenvalues
Table 2 implies) and cite the independent hand assembly in ``ducted/audit``.

Pure functions: no file access, no printing.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np
import xarray as xr

from vtolstudy.claims.extract import Unavailable, extractor, need, not_reproducible, variables

from vtolstudy.ducted.audit import match_eigenvalues

TRIM, BEMT, LINEAR, MODES, LQR, AUDIT, SIM = (
    "ducted/trim_hover", "ducted/bemt", "ducted/linear", "ducted/modes", "ducted/lqr", "ducted/audit",
    "ducted/sim_pitch_pulse")

#: an eigenvalue counts as zero / its real part as non-zero above this (rad s-1)
ZERO_TOL = 1e-6
#: largest distance (degree) between a claim's pitch and the sweep point used
THETA_MATCH_TOL = 1e-6

#: the paper's printed numbers the extractors need to pair values (name -> (value, unit, location))
PAPER_NUMBERS = {
    "hover_eigs": ((0.0, -0.12, -0.87, 0.0), "rad s-1", "Hover Stability, lambda_1..lambda_4"),
    "cited_imag": (0.88, "rad s-1", "Experimental Validation, 2 pi/0.88"),
}

_NR_CFD = ("the paper gives no CFD, wind-tunnel or RPM-sweep thrust data, so the BEMT error against them "
           "cannot be computed (the BEMT model itself is in ducted/bemt)")
_NR_WING = "the paper never gives the wing-fuselage aerodynamics (L, D, M_wing and their derivatives)"

#: claims no artifact can reproduce, with the reason
NOT_REPRODUCIBLE = {
    "D000-BEMT-ACC5": _NR_CFD,
    "D000-BEMT-MAXERR": _NR_CFD,
}




def _at_theta(da: xr.DataArray, theta: float, name: str) -> xr.DataArray:
    th = np.asarray(da["theta"].values, dtype=float)
    i = int(np.argmin(np.abs(th - theta)))
    if abs(th[i] - theta) > THETA_MATCH_TOL:
        raise Unavailable(f"artifact {name} has no pitch point theta = {theta:g} deg (sweep {th.min():g}..{th.max():g})")
    return da.isel(theta=i)


def _eigs_at(artifacts, theta: float) -> np.ndarray:
    ds = need(artifacts, MODES)
    re, im = variables(ds, MODES, "eig_real", "eig_imag")
    e = _at_theta(re, theta, MODES).values + 1j * _at_theta(im, theta, MODES).values
    if not np.all(np.isfinite(e)):
        raise Unavailable(f"artifact {MODES}: point theta = {theta:g} deg was skipped (hover balance not converged)")
    return e


def _fmt(e) -> str:
    return "[" + ", ".join(f"{z.real:.4g}{z.imag:+.4g}i" if abs(z.imag) > ZERO_TOL else f"{z.real:.4g}"
                           for z in sorted(np.asarray(e), key=lambda z: (z.real, z.imag))) + "]"


def _pairs(e: np.ndarray) -> np.ndarray:
    """The eigenvalues with positive imaginary part (one per complex pair)."""
    return e[e.imag > ZERO_TOL]


# ----------------------------------------------------------------------------- hover balance
def _trim_value(var: str, unit: str):
    @extractor
    def fn(artifacts):
        ds = need(artifacts, TRIM)
        (da,) = variables(ds, TRIM, var)
        v = float(_at_theta(da, 0.0, TRIM))
        m, k = (float(ds[n]) for n in ("mass", "arm_ratio")) if "mass" in ds and "arm_ratio" in ds else (math.nan, math.nan)
        return v, (f"hover balance at theta = 0 with the identified m = {m:.5g} kg and l_fan/l_duct = {k:.5g} "
                   f"({var} = {v:.6g} {unit})")
    return fn


# ----------------------------------------------------------------------------- hover eigenvalues
def _hover_eig(i: int, part: str):
    @extractor
    def fn(artifacts):
        e = _eigs_at(artifacts, 0.0)
        ref = np.asarray(PAPER_NUMBERS["hover_eigs"][0], dtype=complex)
        j = match_eigenvalues(ref, e)[i - 1]
        lam = e[j]
        note = (f"eigenvalue of the pipeline's hover model at theta* = 0 matched to printed lambda_{i} "
                f"= {ref[i - 1].real:g}: {lam.real:.5g}{lam.imag:+.5g}i; all eigenvalues Table 2 implies: {_fmt(e)}")
        au = artifacts.get(AUDIT)
        if au is not None and "hover_eig_real" in au:
            ea = au["hover_eig_real"].values + 1j * au["hover_eig_imag"].values
            note += f"; independent hand assembly (ducted/audit): {_fmt(ea)}, det A = {float(au['hover_det_A']):.4g} s-4 (no zero root)"
        return (lam.real if part == "re" else lam.imag), note
    return fn


@extractor
def _n_zero(artifacts):
    e = _eigs_at(artifacts, 0.0)
    n = int(np.sum(np.abs(e) <= ZERO_TOL))
    return n, f"eigenvalues with |lambda| <= {ZERO_TOL:g} rad/s at theta* = 0: {n} of {_fmt(e)}; the states [du, dw, dq, dtheta] hold no position or heading"


@extractor
def _n_neg_real(artifacts):
    e = _eigs_at(artifacts, 0.0)
    n = int(np.sum((np.abs(e.imag) <= ZERO_TOL) & (e.real < -ZERO_TOL)))
    return n, f"negative real eigenvalues at theta* = 0 in {_fmt(e)}"


@extractor
def _n_osc_stable_2(artifacts):
    e = _eigs_at(artifacts, 2.0)
    p = _pairs(e)
    n = int(np.sum(p.real < -ZERO_TOL))
    return n, f"complex pairs with Re < 0 at theta* = 2 deg in {_fmt(e)}"


@extractor
def _period_2(artifacts):
    e = _eigs_at(artifacts, 2.0)
    p = _pairs(e)
    p = p[p.real < -ZERO_TOL]
    if p.size == 0:
        return math.nan, f"no oscillatory convergent mode at theta* = 2 deg: {_fmt(e)}"
    lam = p[np.argmin(np.abs(p))]
    return 2 * math.pi / lam.imag, f"period 2 pi/Im of the convergent pair {lam.real:.4g}{lam.imag:+.4g}i at theta* = 2 deg"


def _sweep_eigs(artifacts):
    ds = need(artifacts, MODES)
    re, im = variables(ds, MODES, "eig_real", "eig_imag")
    th = np.asarray(ds["theta"].values, dtype=float)
    e = re.transpose("theta", "mode").values + 1j * im.transpose("theta", "mode").values
    ok = np.all(np.isfinite(e), axis=1)
    return th, e, ok


@extractor
def _neg_pitch_pair_unstable(artifacts):
    th, e, ok = _sweep_eigs(artifacts)
    sel = (th < 0) & ok
    if not np.any(sel):
        raise Unavailable(f"artifact {MODES} has no converged negative pitch point")
    unstable = [bool(np.any(_pairs(e[k]).real > ZERO_TOL)) for k in np.nonzero(sel)[0]]
    frac = float(np.mean(unstable))
    pr = [f"{th[k]:g}: {(_pairs(e[k]).real.max() if _pairs(e[k]).size else math.nan):.3g}" for k in np.nonzero(sel)[0][::2]]
    return frac, (f"fraction of {int(sel.sum())} pitch points in [{th[sel].min():g}, 0) deg whose complex pair has Re > 0; "
                  f"max Re of the pair (theta deg: rad/s) {', '.join(pr)}")


@extractor
def _nonzero_pitch_unstable(artifacts):
    th, e, ok = _sweep_eigs(artifacts)
    sel = (np.abs(th) > THETA_MATCH_TOL) & ok
    if not np.any(sel):
        raise Unavailable(f"artifact {MODES} has no converged non-zero pitch point")
    unst = np.array([bool(np.any(e[k].real > ZERO_TOL)) for k in range(th.size)])
    frac = float(np.mean(unst[sel]))
    where = th[sel & unst]
    span = f"{where.min():g}..{where.max():g} deg" if where.size else "none"
    return frac, (f"fraction of {int(sel.sum())} non-zero pitch points with an eigenvalue Re > {ZERO_TOL:g} rad/s; "
                  f"unstable at {span} (a real divergence), stable elsewhere")


@extractor
def _tether_grows(artifacts):
    ds = need(artifacts, SIM)
    (th,) = variables(ds, SIM, "theta")
    x = th.sel(case="tethered", loop="open").values
    xf = th.sel(case="free", loop="open").values
    tail = x[int(0.9 * x.size):]
    grows = bool(np.max(np.abs(tail)) > abs(x[0]) * (1 + 1e-6))
    return int(grows), (f"open-loop tethered (pitch-only) response to dtheta(0) = {x[0]:.3g} deg: "
                        f"dtheta(end) = {x[-1]:.4g} deg (neutral, no restoring moment); free hover: dtheta(end) = "
                        f"{xf[-1]:.3g} deg (Table 2's hover is stable); growth needs |dtheta| above the initial value")


def _hover_pair(artifacts):
    e = _eigs_at(artifacts, 0.0)
    p = _pairs(e)
    if p.size == 0:
        return None, e
    return p[np.argmin(np.abs(p))], e


@extractor
def _exp_period(artifacts):
    lam, e = _hover_pair(artifacts)
    if lam is None:
        return math.nan, f"no oscillatory hover mode at theta* = 0: {_fmt(e)}"
    return 2 * math.pi / lam.imag, (f"period 2 pi/Im of the hover pair {lam.real:.4g}{lam.imag:+.4g}i at theta* = 0 "
                                    f"(free hover; a pitch-only tether leaves the roots 0 and M_q/I_y, no oscillation)")


@extractor
def _calc_period(artifacts):
    lam, e = _hover_pair(artifacts)
    note = ""
    au = artifacts.get(AUDIT)
    if au is not None and "pair_period" in au:
        p2 = float(au["pair_period"].sel(V_table4=2.0))
        note = f"; 2 pi/0.88 = {2 * math.pi / PAPER_NUMBERS['cited_imag'][0]:.4g} s equals Table 4's 2 m/s transition pair period {p2:.4g} s"
    if lam is None:
        return math.nan, f"no oscillatory hover mode at theta* = 0: {_fmt(e)}" + note
    return 2 * math.pi / lam.imag, f"period of the hover pair Table 2 implies ({lam.real:.4g}{lam.imag:+.4g}i)" + note


@extractor
def _cited_imag(artifacts):
    lam, e = _hover_pair(artifacts)
    if lam is None:
        return math.nan, f"no oscillatory hover mode at theta* = 0: {_fmt(e)}"
    return lam.imag, (f"imaginary part of the hover pair Table 2 implies at theta* = 0 ({lam.real:.4g}{lam.imag:+.4g}i); "
                      f"0.88 is the imaginary part of Table 4's 2 m/s transition pair (0.12 +- 0.88i, unstable)")


# ----------------------------------------------------------------------------- Table 3 / Table 4
def _t3(V: float):
    @extractor
    def fn(artifacts):
        au = need(artifacts, AUDIT)
        variables(au, AUDIT, "L_wing", "D_wing", "CL", "CD", "LD", "plausible", "L_wing_printed_eq")
        r = au.sel(V_table3=V)
        S = au["wing_area"].values
        cl, cd = r["CL"].values, r["CD"].values
        D = float(r["D_wing"])
        verdict = ("a drag < 0 is a thrust: no passive wing gives it" if D < 0 else
                   ("not a plausible wing" if not bool(r["plausible"]) else "a plausible wing"))
        note = (f"audit, not reproducible ({_NR_WING}); the transition balance (eq. 2 with T_duct sin(theta_duct)) "
                f"and the identified mass give L = {float(r['L_wing']):.3g} N, D = {D:.3g} N, L/D = {float(r['LD']):.3g}; "
                f"on S = {S[0]:g}..{S[-1]:g} m2: CL = {cl[0]:.3g}..{cl[-1]:.3g}, CD = {cd[0]:.3g}..{cd[-1]:.3g} "
                f"(limits CL <= {au.attrs.get('CL_max')}, CD <= {au.attrs.get('CD_max')}, L/D >= {au.attrs.get('LD_min')}): "
                f"{verdict}; with eq. 2 as printed (sin theta) L = {float(r['L_wing_printed_eq']):.3g} N")
        return None, note
    return fn


def _t4(V: float):
    @extractor
    def fn(artifacts):
        au = need(artifacts, AUDIT)
        variables(au, AUDIT, "pair_wn", "pair_zeta", "real_tau", "pair_tau")
        r = au.sel(V_table4=V)
        return None, (f"audit, not reproducible ({_NR_WING}); Table 4 at {V:g} m/s: pair |lambda| = {float(r['pair_wn']):.3g} rad/s, "
                      f"zeta = {float(r['pair_zeta']):.3g}, period {float(r['pair_period']):.3g} s; real-root time constant "
                      f"{float(r['real_tau']):.3g} s; {int(r['n_unstable'])} of 3 listed eigenvalues unstable")
    return fn


@extractor
def _n_states(artifacts):
    au = need(artifacts, AUDIT)
    (n,) = variables(au, AUDIT, "n_states")
    return int(n), f"a linear model with the 4 states X = [du, dw, dq, dtheta] has exactly {int(n)} eigenvalues"


@extractor
def _t4_neig(artifacts):
    v, note = _n_states(artifacts)
    return v, note + "; Table 4 lists 3 per speed ('dominant'), the fourth is given nowhere"


def _t4_low(artifacts):
    au = need(artifacts, AUDIT)
    names = ("n_real_unstable", "n_pair_unstable", "real_tau", "pair_tau")
    variables(au, AUDIT, *names)
    V = au["V_table4"].values
    return au[list(names)].sel(V_table4=V[V < 5.0])


@extractor
def _low_nrealpos(artifacts):
    r = _t4_low(artifacts)
    return int(r["n_real_unstable"].sum()), f"Table 4 speeds {r['V_table4'].values.tolist()} m/s: positive real roots"


@extractor
def _low_npairpos(artifacts):
    r = _t4_low(artifacts)
    return int(r["n_pair_unstable"].sum()), f"Table 4 speeds {r['V_table4'].values.tolist()} m/s: complex pairs with Re > 0"


def _low_taus(artifacts):
    r = _t4_low(artifacts)
    taus = []
    for k in range(r.sizes["V_table4"]):
        if int(r["n_real_unstable"][k]):
            taus.append(float(r["real_tau"][k]))
        if int(r["n_pair_unstable"][k]):
            taus.append(float(r["pair_tau"][k]))
    if not taus:
        raise Unavailable("Table 4 has no unstable eigenvalue below 5 m/s")
    return taus, r["V_table4"].values.tolist()


@extractor
def _low_tau_min(artifacts):
    taus, V = _low_taus(artifacts)
    return min(taus), f"1/Re of the unstable eigenvalues of Table 4 at {V} m/s: {[round(t, 3) for t in taus]} s"


@extractor
def _low_tau_max(artifacts):
    taus, V = _low_taus(artifacts)
    return max(taus), f"1/Re of the unstable eigenvalues of Table 4 at {V} m/s: {[round(t, 3) for t in taus]} s"


@extractor
def _stable_from_5(artifacts):
    au = need(artifacts, AUDIT)
    (n,) = variables(au, AUDIT, "n_unstable")
    hi = n.where(n["V_table4"] >= 5.0, drop=True)
    return int(bool(np.all(hi.values == 0))), f"unstable eigenvalues listed in Table 4 at {hi['V_table4'].values.tolist()} m/s: {hi.values.tolist()}"


@extractor
def _unstable_below_stable_above(artifacts):
    au = need(artifacts, AUDIT)
    (n,) = variables(au, AUDIT, "n_unstable")
    V = n["V_table4"].values
    ok = bool(np.all(n.values[V < 5] > 0) and np.all(n.values[V >= 5] == 0))
    return int(ok), f"unstable eigenvalues listed in Table 4 at {V.tolist()} m/s: {n.values.tolist()}"


def _sp_wn(fn_agg):
    @extractor
    def fn(artifacts):
        au = need(artifacts, AUDIT)
        (wn,) = variables(au, AUDIT, "pair_wn")
        hi = wn.where(wn["V_table4"] >= 5.0, drop=True)
        return float(fn_agg(hi.values)), f"|lambda| of Table 4's pairs at {hi['V_table4'].values.tolist()} m/s: {np.round(hi.values, 3).tolist()} rad/s"
    return fn


@extractor
def _phugoid(artifacts):
    return None, ("audit, not reproducible: Table 4 lists no second (phugoid) pair, a 4-state model with a real root and "
                  f"two pairs is impossible, and no transition model can be built ({_NR_WING})")


def _zeta(V: float):
    @extractor
    def fn(artifacts):
        au = need(artifacts, AUDIT)
        (z,) = variables(au, AUDIT, "pair_zeta")
        return float(z.sel(V_table4=V)), (f"damping -Re/|lambda| of Table 4's {V:g} m/s pair; over 5-20 m/s Table 4 gives "
                                          f"{np.round(z.where(z['V_table4'] >= 5, drop=True).values, 3).tolist()}")
    return fn


# ----------------------------------------------------------------------------- B matrix
def _bstate(au):
    m, g = float(au.attrs["mass"]), float(au.attrs["g"])
    return m, g, float(au.attrs["bstate_u"]), float(au.attrs["bstate_w"]), math.radians(float(au.attrs["bstate_theta_deg"]))


def _B(name: str):
    @extractor
    def fn(artifacts):
        au = need(artifacts, AUDIT)
        (J,) = variables(au, AUDIT, "B_gk_fd")
        J = J.transpose("state", "state_in").values
        m, g, u, w, th = _bstate(au)
        where = f"finite-difference linearisation at u* = {u:g} m/s, w* = {w:g} m/s, theta* = {math.degrees(th):g} deg"
        if name == "gsin":
            return float(np.sign(J[1, 3]) * np.sign(math.sin(th))), (
                f"dFz/dtheta = {J[1, 3]:.5g} N/rad = -m g sin(theta*) ({-m * g * math.sin(th):.5g}) by {where}")
        if name == "gcos":
            return float(np.sign(J[0, 3]) * np.sign(math.cos(th))), (
                f"dFx/dtheta = {J[0, 3]:.5g} N/rad = -m g cos(theta*) ({-m * g * math.cos(th):.5g}) by {where}")
        if name == "mw":
            c = (J[0, 3] + m * g * math.cos(th)) / (m * w)
            return round(c, 9), f"theta column holds {c:.3g} m w*; dFx/dq = {J[0, 2]:.5g} = -m w* ({-m * w:.5g}) by {where}"
        c = (J[1, 3] + m * g * math.sin(th)) / (m * u)
        return round(c, 9), f"theta column holds {c:.3g} m u*; dFz/dq = {J[1, 2]:.5g} = +m u* ({m * u:.5g}) by {where}"
    return fn


# ----------------------------------------------------------------------------- registry
def _build() -> dict:
    ex = {cid: not_reproducible(r) for cid, r in NOT_REPRODUCIBLE.items()}
    ex["D000-HOV-TFAN"] = _trim_value("T_fan", "N")
    ex["D000-HOV-TDUCT"] = _trim_value("T_duct", "N")
    ex["D000-HOV-THDUCT"] = _trim_value("theta_duct", "degree")
    for i in (1, 2, 3, 4):
        ex[f"D000-HOV-EIG{i}-RE"] = _hover_eig(i, "re")
        ex[f"D000-HOV-EIG{i}-IM"] = _hover_eig(i, "im")
    ex["D000-HOV-NZERO"] = _n_zero
    ex["D000-HOV-NNEGREAL"] = _n_neg_real
    ex["D000-HOV-2DEG-NOSC"] = _n_osc_stable_2
    ex["D000-HOV-2DEG-PERIOD"] = _period_2
    ex["D000-HOV-NEG-UNSTABLE"] = _neg_pitch_pair_unstable
    ex["D000-HOV-ROUTH"] = _nonzero_pitch_unstable
    ex["D000-TETHER-GROWS"] = _tether_grows
    ex["D000-EXP-PERIOD"] = _exp_period
    ex["D000-EXP-CALC-PERIOD"] = _calc_period
    ex["D000-EXP-CITED-IMAG"] = _cited_imag
    for V in (2, 5, 10, 15, 20):
        for q in ("TFAN", "TDUCT", "THDUCT"):
            ex[f"D000-T3-V{V:02d}-{q}"] = _t3(float(V))
        for q in ("REAL", "PAIR-RE", "PAIR-IM"):
            ex[f"D000-T4-V{V:02d}-{q}"] = _t4(float(V))
    ex["D000-T4-NEIG"] = _t4_neig
    ex["D000-TR-NEIG"] = _n_states
    ex["D000-TR-LOW-NREALPOS"] = _low_nrealpos
    ex["D000-TR-LOW-NPAIRPOS"] = _low_npairpos
    ex["D000-TR-LOW-TAU-MIN"] = _low_tau_min
    ex["D000-TR-LOW-TAU-MAX"] = _low_tau_max
    ex["D000-TR-STABLE-V5"] = _stable_from_5
    ex["D000-CONC-STABLE-V5"] = _unstable_below_stable_above
    ex["D000-TR-SP-WN-MIN"] = _sp_wn(np.min)
    ex["D000-TR-SP-WN-MAX"] = _sp_wn(np.max)
    ex["D000-TR-PH-WN-MIN"] = _phugoid
    ex["D000-TR-PH-WN-MAX"] = _phugoid
    ex["D000-TR-ZETA-05"] = _zeta(5.0)
    ex["D000-TR-ZETA-20"] = _zeta(20.0)
    ex["D000-EQ-B-ZTH-GSIN"] = _B("gsin")
    ex["D000-EQ-B-XTH-GCOS"] = _B("gcos")
    ex["D000-EQ-B-XTH-MW"] = _B("mw")
    ex["D000-EQ-B-ZTH-MU"] = _B("mu")
    return dict(sorted(ex.items()))


EXTRACTORS: dict[str, Callable] = _build()


def fit_quality(artifacts) -> list[dict]:
    """Fit-quality record of the hover identification (mass, arm ratio) from ``ducted/trim_hover``."""
    from vtolstudy.claims.fits import fit_record
    ds = artifacts.get("ducted/trim_hover") if hasattr(artifacts, "get") else None
    if ds is None:
        return []

    def sc(name):
        return float(ds[name].values) if name in ds.variables and ds[name].size == 1 else float("nan")
    return [fit_record(
        "trim_hover: mass and arm ratio from the nominal hover (D000-HOV-TFAN, -TDUCT, -THDUCT)",
        {"mass": (sc("mass"), sc("mass_stderr")), "arm_ratio": (sc("arm_ratio"), sc("arm_ratio_stderr"))},
        cost=ds.attrs.get("fit_cost"), n_targets=2, units={"mass": "kg", "arm_ratio": "1"},
        method="scipy.optimize.least_squares; theta_duct = 90 deg carries no information at theta = 0")]


_TABLE2_HOVER = ("the paper's Table 2 derivatives, used as printed, give a stable hover with roots -3.13, -0.79, "
                 "-0.19 +- 0.27i (erratum E000-HOV-EIGS): the printed roots and the stability statements do not "
                 "follow from the paper's own table (erratum E000-HOV-STABILITY)")
#: analysed cause of every miss, appended to the note ("cause: ...")
CAUSES = {
    **{f"D000-HOV-EIG{i}-{p}": _TABLE2_HOVER for i in (1, 2, 3, 4) for p in ("RE", "IM")},
    "D000-HOV-NZERO": "the states [du, dw, dq, dtheta] hold no position or heading, so no structural zero root; "
                      + _TABLE2_HOVER,
    "D000-HOV-2DEG-PERIOD": "the convergent pair of Table 2's model at theta* = 2 deg is slow (Im 0.21 rad/s, period "
                            "30 s); " + _TABLE2_HOVER,
    "D000-HOV-NEG-UNSTABLE": _TABLE2_HOVER,
    "D000-HOV-ROUTH": _TABLE2_HOVER,
    "D000-TETHER-GROWS": "a pitch-only tether leaves the roots 0 and M_q/I_y of Table 2, so the perturbation is neutral, "
                         "not growing; " + _TABLE2_HOVER,
    "D000-EXP-PERIOD": "the hover pair of Table 2 has a 23 s period; the paper's 7.1 s is 2 pi/0.88 of Table 4's 2 m/s "
                       "transition pair, not of a hover root (erratum E000-PERIOD-088)",
    "D000-EXP-CALC-PERIOD": "2 pi/0.88 = 7.14 s is Table 4's 2 m/s transition pair, not the hover model's (erratum "
                            "E000-PERIOD-088)",
    "D000-EXP-CITED-IMAG": "0.88 rad/s is the imaginary part of Table 4's 2 m/s transition pair (erratum E000-PERIOD-088)",
    "D000-T4-NEIG": "Table 4 lists 3 'dominant' roots per speed for a 4-state model; the fourth is given nowhere",
    "D000-TR-NEIG": "the text's 'two complex pairs and one real root' are 5 roots for 4 states (erratum E000-TR-NEIG)",
    "D000-TR-LOW-TAU-MIN": "Table 4 at 2 m/s gives 2.2 s, just outside '2-5 s' read with the A rule",
    "D000-TR-LOW-TAU-MAX": "Table 4 at 2 m/s gives 8.3 s (1/0.12), beyond the text's 5 s",
    "D000-TR-SP-WN-MIN": "Table 4's 5 m/s pair has |lambda| = 2.28 rad/s, below the text's ~3 rad/s",
    "D000-TR-ZETA-05": "Table 4's pairs give damping ratios 0.149-0.153, not 0.35-0.62 (erratum E000-TR-ZETA)",
    "D000-TR-ZETA-20": "Table 4's pairs give damping ratios 0.149-0.153, not 0.35-0.62 (erratum E000-TR-ZETA)",
    "D000-EQ-B-ZTH-GSIN": "the printed B has the opposite sign of the m g sin(theta*) term (erratum E000-B-Z-THETA)",
    "D000-EQ-B-XTH-MW": "the m w* term belongs to the q column, not theta (erratum E000-B-X-THETA)",
    "D000-EQ-B-ZTH-MU": "the m u* term belongs to the q column, not theta (erratum E000-B-Z-THETA)",
}
