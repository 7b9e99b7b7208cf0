"""Vertigo audit extractors: computed from the paper's own printed numbers, no artifact.
"""
from __future__ import annotations

import math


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


