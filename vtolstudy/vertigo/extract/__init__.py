"""Claim-to-artifact extractors for the Vertigo paper (seed 001): the registry and the analysed causes.

The extractors live in the submodules by stage: ``aero`` (wind-tunnel coefficient curves), ``trim``
(equilibrium sweep), ``modes`` (open- and closed-loop eigenvalues), ``sim`` (closed-loop transition) and
``audits`` (the paper's printed numbers); ``base`` holds the artifact names, constants and helpers.
This package may import vtolstudy.claims; nothing here imports a workflow script.

``EXTRACTORS[claim_id](artifacts) -> (reproduced_value, note)`` for every row
of data/published/claims_vertigo.csv. ``artifacts`` is a ``dict[str,
xarray.Dataset]`` keyed by artifact name (``"vertigo/aero"``,
``"vertigo/trim"``, ``"vertigo/modes"``, ``"vertigo/lqr"``,
``"vertigo/sim_transition"``; contents in docs/architecture.md).

Return values
-------------
- a float: the quantity computed by the pipeline, in the claim's unit
  (angles in degree, eigenvalues in rad s-1, power in W, ...);
- ``float('nan')``: the pipeline was evaluated but has no value of the claimed
  kind (no complex eigenvalue, no zero crossing, hover never reached): a
  failed reproduction, which compares as a failure;
- ``None``: the claim cannot be computed from these artifacts: the artifact or
  one of its variables is missing, or the claim is not reproducible at all
  (``NOT_REPRODUCIBLE`` gives the reason).
The note always says what was computed (e.g. which eigenvalue was matched and
at which sweep speed).

Audit claims are computed from the paper's own printed numbers
(``PAPER_NUMBERS``), never from config, and need no artifact.

Pure functions: no file access, no printing.

"""
from __future__ import annotations



from vtolstudy.claims.extract import not_reproducible
from vtolstudy.vertigo.extract.aero import (
    _external_coefficient, cd_min_alpha, cl_zero, cm_ac_ahead, cm_slope_negative, cm_zero, cm_zero_stable,
    ld_max, ld_max_alpha
)
from vtolstudy.vertigo.extract.audits import (
    audit_hover_roots_physical, audit_kv_gt_pi, audit_kv_wingref, audit_nstates, audit_refarea, audit_stall_gap,
    audit_weight
)
from vtolstudy.vertigo.extract.base import NOT_REPRODUCIBLE
from vtolstudy.vertigo.extract.modes import (
    _eig_complex, _eig_real, cl_stable_all, eig_count, ol_unstable_all, poles_smooth
)
from vtolstudy.vertigo.extract.sim import (
    _sim_at_switch, _sim_first, sim_alt_var, sim_aw_end, sim_aw_max_lt20, sim_modes,
    sim_osc_damped, sim_t_hover, sim_t_switch, sim_theta_smooth
)
from vtolstudy.vertigo.extract.tunnel import (
    tunnel_alpha_at, tunnel_moment_positive, tunnel_power_13, tunnel_power_max_at_hover, tunnel_power_min,
    tunnel_power_min_V, tunnel_power_min_alpha, tunnel_prop_half_40, tunnel_prop_hover_gt_weight,
    tunnel_regime_boundary, tunnel_vmax
)
from vtolstudy.vertigo.extract.trim import (
    aw_max, aw_max_alpha, aw_nostall, dm_max, dm_slope_inversion, dm_within_30, fig20_agreement, power_hover,
    propx_max_alpha,
    propz_increasing, trim_aw_minus_theta_13, trim_converged, trim_relerr, trim_theta_13, vr_min_V, vr_min_alpha
)

# ----------------------------------------------------------------------------- registry

EXTRACTORS: dict = {
    # audits
    "V001-REFAREA-RATIO": audit_refarea,
    "V001-KV-GT-PI": audit_kv_gt_pi,
    "V001-KV-WINGREF": audit_kv_wingref,
    "V001-CM-STALL-GAP": audit_stall_gap,
    "V001-FZ-WEIGHT": audit_weight,
    "V001-NSTATES-13": audit_nstates,
    "V001-EIG01-SIGN": audit_hover_roots_physical,
    # aerodynamics
    "V001-CL-ZERO": cl_zero,
    "V001-KP": _external_coefficient("Kp"),
    "V001-KV": _external_coefficient("Kv"),
    "V001-CD0": _external_coefficient("CD0"),
    "V001-KI": _external_coefficient("Ki"),
    "V001-CDMIN-ALPHA": cd_min_alpha,
    "V001-LDMAX": ld_max,
    "V001-LDMAX-ALPHA": ld_max_alpha,
    "V001-CM-AC-AHEAD": cm_ac_ahead,
    "V001-CM-SLOPE-NEG": cm_slope_negative,
    "V001-CM-ZERO": cm_zero,
    "V001-CM-ZERO-STABLE": cm_zero_stable,
    # section 3: the wind-tunnel condition (tunnel.nc: flaps 0, moment unbalanced)
    "V001-REG-ALPHA13": tunnel_alpha_at(13.0),
    "V001-REG-ALPHA9": tunnel_alpha_at(9.0),
    "V001-REG-ALPHA4": tunnel_regime_boundary,
    "V001-P-MIN": tunnel_power_min,
    "V001-P-MIN-V": tunnel_power_min_V,
    "V001-P-MIN-ALPHA": tunnel_power_min_alpha,
    "V001-P-MAX-AT-HOVER": tunnel_power_max_at_hover,
    "V001-P-13": tunnel_power_13,
    "V001-PROP-HALF40": tunnel_prop_half_40,
    "V001-PROP-HOVER-GT-W": tunnel_prop_hover_gt_weight,
    "V001-DM-POSITIVE": tunnel_moment_positive,
    "V001-TUNNEL-VMAX": tunnel_vmax,
    # calibration of eta: fitted on the trimmed hover point (identify_propulsion), judged there
    "V001-P-HOVER": power_hover,
    # section 5: trimmed level flight (trim.nc)
    "V001-TRIM-CONVERGED": trim_converged,
    "V001-TRIM-RELERR": trim_relerr,
    "V001-AW-MAX": aw_max,
    "V001-AW-MAX-ALPHA": aw_max_alpha,
    "V001-AW-NOSTALL": aw_nostall,
    "V001-DM-MAX": dm_max,
    "V001-DM-WITHIN-30": dm_within_30,
    "V001-DM-SLOPE-INVERSION": dm_slope_inversion,
    "V001-VR-MIN-V": vr_min_V,
    "V001-VR-MIN-ALPHA": vr_min_alpha,
    "V001-PROPX-MAX-ALPHA": propx_max_alpha,
    "V001-PROPZ-INCREASING": propz_increasing,
    "V001-FIG20-AGREE": fig20_agreement,
    # open-loop modes
    "V001-EIG01-1": _eig_real(0.1, -5.38),
    "V001-EIG01-2RE": _eig_complex(0.1, 1.2 + 2.03j, "real"),
    "V001-EIG01-2IM": _eig_complex(0.1, 1.2 + 2.03j, "imag"),
    "V001-EIG01-3": _eig_real(0.1, -1.46),
    "V001-EIG01-ZERO": _eig_real(0.1, 0.0),
    "V001-EIG13-1": _eig_real(13.0, -9.9),
    "V001-EIG13-2": _eig_real(13.0, 5.98),
    "V001-EIG13-3RE": _eig_complex(13.0, -0.46 + 1.13j, "real"),
    "V001-EIG13-3IM": _eig_complex(13.0, -0.46 + 1.13j, "imag"),
    "V001-EIG13-ZERO": _eig_real(13.0, 0.0),
    "V001-EIG-COUNT": eig_count,
    "V001-OL-UNSTABLE-ALL": ol_unstable_all,
    "V001-POLES-SMOOTH": poles_smooth,
    # closed loop
    "V001-CL-STABLE-ALL": cl_stable_all,
    # simulation
    "V001-SIM-V0": _sim_first("airspeed", "airspeed"),
    "V001-SIM-VSWITCH": _sim_at_switch("airspeed", "airspeed"),
    "V001-SIM-MODES": sim_modes,
    "V001-SIM-THETA0": trim_theta_13,
    "V001-SIM-THETA-SWITCH": _sim_at_switch("theta", "pitch"),
    "V001-SIM-THETA-SMOOTH": sim_theta_smooth,
    "V001-SIM-AW-MAX-LT20": sim_aw_max_lt20,
    "V001-SIM-AW0-EQ-THETA0": trim_aw_minus_theta_13,
    "V001-SIM-AW-END": sim_aw_end,
    "V001-SIM-T-HOVER": sim_t_hover,
    "V001-SIM-T-SWITCH": sim_t_switch,
    "V001-SIM-OSC-DAMPED": sim_osc_damped,
    "V001-SIM-ALT-VAR": sim_alt_var,
}


def _with_reach(fn, cid):
    """The hover-root extractor ``fn`` with, in its note, the range of the same root over the
    identification's model-form range of (Iy, Cm_q) (identified.nc root_reach, issue 28) when present."""
    def wrapped(artifacts):
        value, note = fn(artifacts)
        ds = artifacts.get("vertigo/identified") if hasattr(artifacts, "get") else None
        if ds is not None and "root_reach" in ds and cid in [str(c) for c in ds["hover_claim"].values]:
            r = ds.sel(hover_claim=cid)
            lo, hi = (float(x) for x in r["root_reach"].values)
            Iy, Cm = (tuple(float(x) for x in ds[k].values) for k in ("Iy_range", "Cm_q_range"))
            note = (f"{note}; over the identification's model-form range (Iy {Iy[0]:.3g} to {Iy[1]:.3g} kg m2, "
                    f"Cm_q {Cm[0]:.3g} to {Cm[1]:.3g} rad-1) this root runs from {lo:.3g} to {hi:.3g} rad s-1, "
                    f"nearest the published value {float(r['root_best']):.4g} at Iy {float(r['root_best_Iy']):.3g}, "
                    f"Cm_q {float(r['root_best_Cm_q']):.3g}")
        return value, note
    wrapped.__name__ = getattr(fn, "__name__", cid)
    return wrapped


for _cid in ("V001-EIG01-1", "V001-EIG01-2RE", "V001-EIG01-2IM", "V001-EIG01-3"):
    EXTRACTORS[_cid] = _with_reach(EXTRACTORS[_cid], _cid)
EXTRACTORS.update({cid: not_reproducible(reason) for cid, reason in NOT_REPRODUCIBLE.items() if cid not in EXTRACTORS})
EXTRACTORS = dict(sorted(EXTRACTORS.items()))


# ----------------------------------------------------------------------------- analysed causes of misses
_LOW_ALPHA = ("the equilibrium pitch is lower than the paper's at every speed: the elevon deflection that "
              "trims the pitch-up moment of N_p also adds lift C_Ldm*dm (C_Ldm = 1.1 per rad), so less "
              "alpha is needed; the N_p law is ours (the paper's empirical formula is not printed) and its "
              "coefficient k_N is fitted to the 14 deg elevon maximum (see the lift-law figure, model variant lift_polhamus, and "
              "vertigo.propulsion.k_N)")
_POWER = ("blade-element propeller (default since issue 29): its geometry and section polar are published "
          "small-propeller values, not Vertigo's (the paper gives only 500 mm and 'small fixed pitch'), and only kv "
          "is fitted (to the hover power); the actuator disk (variant actuator_disk) has one constant efficiency eta "
          "and no loss of efficiency at high advance ratio (sec. 3.1: 'power increases sharply toward fast flight')")
_HOVER_EIG = ("erratum E001-EIG01-HOVER: the printed set -5.38, 1.2 +- 2.03i, -1.46, 0 is not the spectrum "
              "of any hover model with Z_w <= 0, M_q <= 0 and Z_q ~ u* ~ 0 (it implies Z_w M_q - Z_q M_w = -7.35, "
              "i.e. a positive damping derivative or Z_q >= 2.4 m/s, audit V001-EIG01-SIGN), so no physically "
              "signed model can reproduce it; besides, the two dynamic parameters (Iy, Cm_q) are fitted to the 13 m/s eigenvalues only (2 parameters "
              "for 4 numbers: cost and reduced chi-square in identified.nc) and nothing else of the hover "
              "dynamics is given by the paper; the unstable oscillatory pair at hover is reproduced "
              "qualitatively")
_HOVER_REACH = ("some (Iy, Cm_q) in the identification's model-form range reaches the printed root (the note's "
                "reach), so the paper's value is not disproved for this root; the 13 m/s compromise (chi2_red "
                "~2500, Cm_q on its bound) puts Iy, Cm_q elsewhere: which 13 m/s eigenvalues the model can be "
                "asked to meet is the open question of the identification (identified.nc subset refits)")
_TUNNEL_ALPHA = ("at the tunnel condition (flaps 0, moment unbalanced) the elevon lift of the trim is gone and the "
                 "attitude rises by 3-6 deg, but it stays below the measured one; what remains are the "
                 "wing-in-slipstream lift (the linear lift law with the printed K_p on the disk reference and the "
                 "momentum-theory slipstream V_R, both as in the paper) and the propeller normal force, whose law is "
                 "ours (the paper's formula is not printed) with k_N fitted to the 14 deg elevon maximum of the trim; "
                 "not analysed further")
_EIG13 = ("two parameters (Iy, Cm_q) cannot place four numbers: the other 13 m/s derivatives come from the "
          "trimmed model (the N_p law is ours, the paper's is not printed), and the least-squares compromise misses "
          "them by many tolerances (cost, reduced chi-square and the flagged parameters in the summary's fit "
          "quality, from identified.nc); the paper's inertia and damping are not printed")
def dynamic_causes(artifacts, claims) -> dict:
    """{claim id: cause text} computed from the artifacts at validation time (appended to the static
    :data:`CAUSES` of a claim that does not pass): V001-P-13's thrust that the printed power implies
    (issue 29 item 4, :func:`vtolstudy.vertigo.extract.tunnel.power_13_finding`)."""
    from .tunnel import power_13_finding

    out = {}
    row = claims[claims["claim_id"].astype(str) == "V001-P-13"]
    if len(row):
        text = power_13_finding(artifacts, float(row["value"].iloc[0]))
        if text:
            out["V001-P-13"] = text
    return out


CAUSES = {
    "V001-TUNNEL-VMAX": ("the power limit is set by assumed constants the paper does not give: the motor's R and I_0 "
                         "and the propeller's pitch ratio (external values, config vertigo.propulsion). The "
                         "propagation's band covers the printed and calibration inputs, with K_v re-solved per "
                         "sample to the drawn hover power, not those constants: over R 0.05-0.2 ohm, I_0 0.4-1.2 A "
                         "and P/D 0.4-0.6 the limit spans 12.2-37.4 m/s at the corners that can hover (a corner check), and two corners cannot hover at "
                         "170 W at all, so the box is not a joint range the hover power admits (issue 29)"),
    "V001-KV-GT-PI": "the printed K_v = 1.25 is smaller than pi (erratum E001-KV-PI)",
    "V001-KV-WINGREF": "on the wing area K_v is 1.02, smaller still, so the reference area cannot explain the "
                       "departure from pi (erratum E001-KV-PI)",
    "V001-NSTATES-13": "the printed quaternion list has five components Q0..Q4 (erratum E001-QUAT-5)",
    "V001-EIG13-1": _EIG13, "V001-EIG13-2": _EIG13, "V001-EIG13-3RE": _EIG13, "V001-EIG13-3IM": _EIG13,
    "V001-EIG01-SIGN": "the printed hover roots imply Z_w M_q - Z_q M_w = -7.35 (or Z_w + M_q = +0.94 with the other "
                       "heave root): a positive damping derivative or Z_q >= 2.4 m/s, 700 times the kinematic u*",
    "V001-KP": "the compared value is the external inverse-Zimmerman wing fitted on the disk reference: a flat plate "
               "without fuselage at Re ~1e5, not Vertigo itself",
    "V001-KV": "the external wing's vortex lift (K_v = 2.75 on its own area, close to pi) is far above the printed "
               "1.25 (see erratum E001-KV-PI)",
    "V001-CD0": "the external wing has no fuselage: the paper attributes its high CD0 to the base and nose drag of "
                "the cylindrical fuselage",
    "V001-KI": "different wing and Reynolds number (external data), see V001-KP",
    "V001-LDMAX-ALPHA": "the polar CD0 + Ki CL^2 with the printed coefficients peaks where CL^2 = CD0/Ki (CL = 0.43, "
                        "alpha = 9.1 deg); the printed 8 deg is read off the measured curve",
    "V001-CM-SLOPE-NEG": "a limit of the model: Lamar's eq. 3 moved to the CG peaks at half its zero angle for any "
                         "coefficients and chord (the algebra of E001-CM-SLOPE-HALF), so with the zero calibrated "
                         "to 15 deg it peaks near 7.5 deg; the measured slope change at 15 deg is separation, which "
                         "eq. 3 does not model",
    "V001-REG-ALPHA13": _TUNNEL_ALPHA,
    "V001-REG-ALPHA9": _TUNNEL_ALPHA,
    "V001-REG-ALPHA4": "the attitude below 4 m/s is lower than the paper's 50 deg boundary: " + _TUNNEL_ALPHA,
    "V001-AW-MAX": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-AW-MAX-ALPHA": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-VR-MIN-V": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-VR-MIN-ALPHA": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-PROPX-MAX-ALPHA": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-P-13": _POWER,
    "V001-P-MIN-V": _POWER,
    "V001-P-MIN-ALPHA": _POWER + "; and the lower tunnel attitude (see V001-REG-ALPHA13)",
    # issue 28: one verdict per hover root, decided over the identification's (Iy, Cm_q) range (the note
    # gives the reach): the erratum covers the root no parameter in range reaches AND its algebra proves
    # wrong (the pair's real part: Re <= 0.398 given the other printed roots); a root some parameter in
    # range reaches is a miss of the 13 m/s compromise; the heave root does not depend on Iy, Cm_q
    "V001-EIG01-1": _HOVER_REACH,
    "V001-EIG01-2RE": _HOVER_EIG + "; no (Iy, Cm_q) in the identification's range brings the pair's real part "
                      "to 1.2 (see the note's reach)",
    "V001-EIG01-2IM": _HOVER_REACH,
    "V001-EIG01-3": "Iy and Cm_q do not move it (the note's reach); this real root is the heave mode (vertical speed, i.e. body u at hover): its "
                    "damping comes from how thrust falls with climb speed, which depends on the thrust command "
                    "(vertigo.dynamics.thrust_input: a thrust command gives almost none, the constant-voltage power "
                    "command the momentum-theory value)",
    "V001-SIM-THETA-SWITCH": "the pitch at the switch is our equilibrium pitch near 3 m/s (about 45 deg), lower than "
                             "the paper's: " + _LOW_ALPHA,
    "V001-SIM-AW-MAX-LT20": "the maximum is the transient at the controller switch (the hover LQR takes the step from "
                            "about 3 m/s to the hover reference); before the switch alpha_w stays below 18 deg. The "
                            "paper's axis-by-axis hover loops and switching method are not published",
    "V001-SIM-T-HOVER": "the time to reach hover is set by the hover controller after the switch (ours an LQR on "
                        "the hover model); the paper's hover controller and switching method are not published",
    "V001-SIM-ALT-VAR": "the gain-scheduled LQR regulates w and theta to their trim values, which keeps the path "
                        "nearly level although altitude has only a weak weight; the paper's Q, R and controller "
                        "are not published",
}


# ----------------------------------------------------------------------------- fit quality
def fit_quality(artifacts) -> list[dict]:
    """Fit-quality records (:func:`vtolstudy.claims.fits.fit_record`) of the Vertigo identifications,
    read from ``vertigo/identified`` (Iy, Cm_q), ``vertigo/propulsion`` (k_N, eta) and
    ``vertigo/aero`` (the Lamar chord of the selected set); an absent artifact is skipped."""
    from vtolstudy.claims.fits import fit_record

    def get(name):
        ds = artifacts.get(name) if hasattr(artifacts, "get") else None
        return ds

    def sc(ds, name):  # a scalar variable, NaN when the artifact lacks it
        return float(ds[name].values) if name in ds.variables and ds[name].size == 1 else float("nan")

    out = []
    ds = get("vertigo/identified")
    if ds is not None:
        if "Cm_q_at_bound" in ds:       # issue 28: which parameter sits on its bound, from the artifact
            bound = [k for k in ("Iy", "Cm_q") if int(sc(ds, f"{k}_at_bound") or 0)]
        else:  # Cm_q's search range ends at 0 (no damping; Cm_q <= 0 is physical): name it when it sits there
            bound = ["Cm_q"] if (int(ds.attrs.get("at_bound", 0)) and abs(sc(ds, "Cm_q")) < 1e-9) else []
        rng = {k: tuple(float(x) for x in ds[f"{k}_range"].values) for k in ("Iy", "Cm_q") if f"{k}_range" in ds}
        out.append(fit_record(
            "identify: Iy, Cm_q from the 13 m/s eigenvalues (V001-EIG13-*)",
            {"Iy": (sc(ds, "Iy"), sc(ds, "Iy_stderr")), "Cm_q": (sc(ds, "Cm_q"), sc(ds, "Cm_q_stderr"))},
            cost=sc(ds, "cost"), chi2_reduced=sc(ds, "chi2_reduced"), at_bound=bound,
            fit_at_bound=bool(int(ds.attrs.get("at_bound", 0))),
            n_targets=int(ds["residuals"].size) if "residuals" in ds else None, method="scipy.optimize.least_squares",
            units={"Iy": "kg m2", "Cm_q": "rad-1"},
            scaled={k: sc(ds, f"{k}_stderr_scaled") for k in ("Iy", "Cm_q") if f"{k}_stderr_scaled" in ds},
            unbounded={k: sc(ds, f"{k}_unbounded") for k in ("Iy", "Cm_q") if f"{k}_unbounded" in ds},
            chi2=sc(ds, "chi2"), dof=int(sc(ds, "dof")) if "dof" in ds else None, p_value=sc(ds, "p_value"),
            model_form=rng, headline=identification_headline(ds)))
    ds = get("vertigo/propulsion")
    if ds is not None:
        out.append(fit_record(
            "identify_propulsion: k_N, eta from the elevon maximum and the hover power (V001-DM-MAX, V001-P-HOVER)",
            {"k_N": (sc(ds, "k_N"), sc(ds, "k_N_stderr")), "eta": (sc(ds, "eta"), sc(ds, "eta_stderr"))},
            cost=sc(ds, "cost"), n_targets=2, units={"k_N": "1", "eta": "1"},
            method="two targets, two parameters"))
    ds = get("vertigo/aero")
    if ds is not None and "value" in ds and "coefficient" in ds.dims:
        sel = str(ds.attrs.get("selected_set", "paper"))
        v = ds["value"].sel(set=sel, coefficient="chord").item()
        s = ds["stderr"].sel(set=sel, coefficient="chord").item()
        out.append(fit_record(
            f"calibrate: Lamar chord of the '{sel}' set from the Cm zero (V001-CM-ZERO)", {"chord": (v, s)},
            cost=ds.attrs.get(f"chord_fit_cost_{sel}"), n_targets=1, units={"chord": "m"},
            method="one target, one parameter"))
    return out


def identification_headline(ds) -> str:
    """One sentence for page 1 (issue 28 item 7) when the 13 m/s identification fails (chi2_red > 1 or a
    parameter on its bound); '' otherwise or without the issue-28 variables."""
    import math

    def sc(name):
        return float(ds[name].values) if name in ds.variables and ds[name].size == 1 else float("nan")

    chi2r, at = sc("chi2_reduced"), int(sc("Cm_q_at_bound") or 0) if "Cm_q_at_bound" in ds else 0
    if "Iy_range" not in ds or not ((math.isfinite(chi2r) and chi2r > 1) or at):
        return ""
    lo, hi = (float(x) for x in ds["Iy_range"].values)
    clo, chi = (float(x) for x in ds["Cm_q_range"].values)
    p = sc("p_value")
    ptxt = f"p = {p:.2g}" if p > 0 else "p < 1e-300"
    bound = (f", C_mq at its bound 0 (the fit would go to {sc('Cm_q_unbounded'):+.3g})" if at else "")
    return (f"The 13 m/s identification of I_y and C_mq fails: chi2_red {chi2r:.4g} ({ptxt}){bound}; refits to "
            f"the subsets of its targets put I_y between {lo:.3g} and {hi:.3g} kg m2 and C_mq between {clo:.3g} "
            f"and {chi:.3g} rad-1, the range the uncertainty stage and the robustness analysis take.")
