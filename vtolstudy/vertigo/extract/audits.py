"""Vertigo audit extractors: computed from the paper's own printed numbers, no artifact.
"""
from __future__ import annotations

import math

import numpy as np

from vtolstudy.claims.extract import extractor
from vtolstudy.vertigo.extract.base import PAPER_NUMBERS, STANDARD_GRAVITY

# ----------------------------------------------------------------------------- audits

def _disk_area():
    return math.pi * PAPER_NUMBERS["prop_diameter"][0] ** 2 / 4.0


@extractor
def audit_refarea(artifacts):
    r = PAPER_NUMBERS["wing_area"][0] / _disk_area()
    return r, f"audit: 0.24 m2 / (pi 0.25^2 m2) = {r:.4f}"


@extractor
def audit_kv_gt_pi(artifacts):
    kv = PAPER_NUMBERS["Kv"][0]
    return float(kv > math.pi), f"audit: printed K_v = {kv:g} vs pi = {math.pi:.4f}"


@extractor
def audit_kv_wingref(artifacts):
    kv = PAPER_NUMBERS["Kv"][0] * _disk_area() / PAPER_NUMBERS["wing_area"][0]
    return kv, f"audit: K_v on the wing area = 1.25 * {_disk_area():.5f} / 0.24 = {kv:.4f}"


@extractor
def audit_stall_gap(artifacts):
    g = PAPER_NUMBERS["stall_alpha"][0] - PAPER_NUMBERS["cm_zero_alpha"][0]
    return g, "audit: stall angle 23 deg - Cm zero 15 deg"


@extractor
def audit_weight(artifacts):
    w = PAPER_NUMBERS["mass"][0] * STANDARD_GRAVITY / 10.0
    return w, f"audit: m g = 1.6 kg * {STANDARD_GRAVITY} m s-2 = {w:.4g} daN"


@extractor
def audit_nstates(artifacts):
    groups = PAPER_NUMBERS["control_state_groups"][0]
    return float(sum(groups)), f"audit: printed lists count {'+'.join(map(str, groups))} = {sum(groups)} (erratum E001-QUAT-5)"




def hover_cubic_implications(roots_cubic, g=STANDARD_GRAVITY) -> dict:
    """What three roots of the hover pendulum cubic imply for its derivatives.

    At hover (alpha ~ 90 deg, body x vertical) the longitudinal model decouples into the heave root
    X_u, the altitude zero, and the (w, q, theta) block A3 = [[Z_w, Z_q, -g], [M_w, M_q, 0], [0, 1, 0]]
    (w horizontal), whose characteristic polynomial is
    det(sI - A3) = s^3 - (Z_w + M_q) s^2 + (Z_w M_q - Z_q M_w) s + g M_w.
    With roots r1, a +- bi: S1 = Z_w + M_q = r1 + 2a; S2 = Z_w M_q - Z_q M_w = 2 a r1 + a^2 + b^2;
    g M_w = -r1 (a^2 + b^2).

    Returns {"S1", "S2", "M_w", "Zw_Mq_if_Zq0" (the pair {Z_w, M_q} when Z_q = 0, complex if none
    is real), "physical" (True when Z_w <= 0 and M_q <= 0 with Z_q = 0: S1 <= 0, S2 >= 0 and
    S1^2 >= 4 S2), "Zq_needed" (the least Z_q that allows Z_w, M_q <= 0 when S2 < 0, in m s-1 rad-1)}.
    Units: roots in rad s-1, g in m s-2.
    """
    c = np.real(np.poly(np.asarray(roots_cubic, dtype=complex)))   # s^3 + c1 s^2 + c2 s + c3
    S1, S2, Mw = -c[1], c[2], c[3] / g
    pair = np.roots([1.0, -S1, S2])
    physical = bool(S1 <= 0 and S2 >= 0 and S1 * S1 >= 4 * S2)
    zq = (-S2 / Mw) if (S2 < 0 and Mw != 0) else 0.0
    return {"S1": float(S1), "S2": float(S2), "M_w": float(Mw), "Zw_Mq_if_Zq0": pair, "physical": physical,
            "Zq_needed": float(zq)}


@extractor
def audit_hover_roots_physical(artifacts):
    """1 when the printed hover roots can be the spectrum of a hover model with Z_w <= 0, M_q <= 0 and
    Z_q = 0 (its hover value to first order, Z_q ~ u* ~ 0), for either choice of the heave root."""
    r = PAPER_NUMBERS["hover_roots"][0]
    pair = [x for x in r if isinstance(x, complex)][0]
    reals = [x for x in r if not isinstance(x, complex) and x != 0.0]
    parts, ok = [], False
    for heave in reals:
        r1 = [x for x in reals if x != heave][0]
        d = hover_cubic_implications([r1, pair, pair.conjugate()])
        ok = ok or d["physical"]
        zw = ", ".join(f"{z:.3g}" for z in d["Zw_Mq_if_Zq0"])
        parts.append(f"heave {heave:g}, cubic {{{r1:g}, {pair.real:g} +- {pair.imag:g}i}}: Z_w + M_q = {d['S1']:.4g}, "
                     f"Z_w M_q - Z_q M_w = {d['S2']:.4g}, M_w = {d['M_w']:.4g}; with Z_q = 0 {{Z_w, M_q}} = {{{zw}}}"
                     + (f"; Z_w, M_q <= 0 would need Z_q >= {d['Zq_needed']:.3g} m s-1 rad-1" if d["S2"] < 0 else ""))
    return float(ok), "audit (erratum E001-EIG01-HOVER): " + "; ".join(parts)
