"""Vertigo wing aerodynamics (paper 001, sec. 2.1).

All coefficients are referred to the propeller-disk area A = pi D^2/4 and the
reference length l (paper sec. 2.0), unless a function says otherwise.
Angles are in radians throughout this module.

Model past stall: the Polhamus/Lamar laws are fitted below 15-20 deg and the
equilibrium never needs more than the effective wing angle alpha_w < 25 deg
(it is checked in the trim stage); the functions are defined for any alpha in
[-pi/2, pi/2] by the same closed forms (Polhamus' law returns to zero lift at
90 deg, as the measured lift does, Fig. 4), and no separate post-stall model
is used. The report flags any equilibrium with alpha_w above the fitted range.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _signed(s):
    """s * sign(Re s): |s| for real s, kept complex-analytic for complex-step derivatives."""
    return np.where(np.real(s) >= 0, s, -s)


@dataclass(frozen=True)
class WingCoefficients:
    """Aerodynamic coefficients of the Vertigo wing (disk-area reference).

    Kp, Kv : Polhamus potential and vortex lift constants (rad-1 in the sense of eq. 1)
    CD0, Ki : drag polar (eq. 2)
    xp, xe : Lamar's arms of potential and vortex lift, in chords behind the LE (eq. 3)
    chord : chord normalising xp, xe (m)
    CL_dm, Cm_dm : elevon effectiveness (rad-1)
    """

    Kp: float
    Kv: float
    CD0: float
    Ki: float
    xp: float
    xe: float
    chord: float
    CL_dm: float
    Cm_dm: float


def polhamus_cl(alpha, Kp, Kv):
    """Polhamus lift, eq. (1): C_L = Kp sin a cos^2 a + Kv cos a sin^2 a.

    alpha : rad (array-like). Returns C_L, same shape. The vortex term uses
    sin^2 so its sign follows |sin a| * sin a, making C_L odd in alpha.
    """
    a = np.asarray(alpha)
    s, c = np.sin(a), np.cos(a)
    return Kp * s * c**2 + Kv * c * s * _signed(s)


def polhamus_cn(alpha, Kp, Kv):
    """Normal-force coefficient behind eq. (1)/(3): C_N = Kp sin a cos a + Kv sin^2 a (odd in a)."""
    a = np.asarray(alpha)
    s, c = np.sin(a), np.cos(a)
    return Kp * s * c + Kv * s * _signed(s)


def lift_coefficient(alpha_w, delta_m, coef: WingCoefficients, law: str = "linear"):
    """Wing lift coefficient with elevon.

    law="linear": Fig. 19's C_L = C_La alpha_w + C_Ldm dm with C_La = Kp, the
    slope at zero incidence that eq. (1) implies (dC_L/da at 0 = Kp).
    law="polhamus": eq. (1) plus C_Ldm dm.
    alpha_w, delta_m in rad.
    """
    if law == "linear":
        return coef.Kp * np.asarray(alpha_w) + coef.CL_dm * np.asarray(delta_m)
    if law == "polhamus":
        return polhamus_cl(alpha_w, coef.Kp, coef.Kv) + coef.CL_dm * np.asarray(delta_m)
    raise ValueError(f"lift law '{law}' is not known; allowed: linear, polhamus")


def lift_slope(alpha_w, coef: WingCoefficients, law: str = "linear"):
    """dC_L/d(alpha_w) of :func:`lift_coefficient` (rad-1)."""
    if law == "linear":
        return coef.Kp + 0.0 * np.asarray(alpha_w)
    a = np.asarray(alpha_w)
    s, c = np.sin(a), np.cos(a)
    return coef.Kp * (c**3 - 2 * s**2 * c) + coef.Kv * (2 * _signed(s) * c**2 - _signed(s) * s**2)


def drag_coefficient(CL, coef: WingCoefficients):
    """Drag polar, eq. (2): C_D = C_D0 + K_i C_L^2."""
    return coef.CD0 + coef.Ki * np.asarray(CL) ** 2


def cm_leading_edge(alpha, coef: WingCoefficients, ref_length: float):
    """Lamar's pitching moment at the leading edge, eq. (3), referred to l.

    -(C_m)_LE = (c/l) [xp Kp sin a cos a + xe Kv sin^2 a]  (nose-up positive).
    The paper writes eq. (3) with arms in chords; the factor c/l converts
    them to the reference length l that normalises every moment coefficient.
    """
    a = np.asarray(alpha)
    s, c = np.sin(a), np.cos(a)
    return -(coef.chord / ref_length) * (coef.xp * coef.Kp * s * c + coef.xe * coef.Kv * s * _signed(s))


def cm_cg(alpha, coef: WingCoefficients, x_cg: float, ref_length: float):
    """Pitching moment coefficient about the CG (x_cg metres behind the LE), without elevon.

    C_m,CG = C_m,LE + C_N x_cg / l: the normal force C_N (potential at
    xp*c, vortex at xe*c) acts behind the LE; moved to the CG it becomes
    -[Kp s c (xp c - x_cg) + Kv s^2 (xe c - x_cg)] / l.
    """
    return cm_leading_edge(alpha, coef, ref_length) + polhamus_cn(alpha, coef.Kp, coef.Kv) * x_cg / ref_length


def cm_total(alpha_w, delta_m, coef: WingCoefficients, x_cg: float, ref_length: float):
    """C_m(CG) + C_mdm dm: the moment coefficient of Fig. 19's ninth equation."""
    return cm_cg(alpha_w, coef, x_cg, ref_length) + coef.Cm_dm * np.asarray(delta_m)


def lift_to_drag(alpha, coef: WingCoefficients, law: str = "polhamus"):
    """L/D of the clean wing (dm = 0), eqs. (1)-(2)."""
    CL = lift_coefficient(alpha, 0.0, coef, law)
    return CL / drag_coefficient(CL, coef)
