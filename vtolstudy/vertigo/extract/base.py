"""Artifact names, matching tolerances, the paper's printed numbers and helpers of the Vertigo extractors.
"""
from __future__ import annotations


import numpy as np
import xarray as xr

from vtolstudy.claims.extract import Unavailable


Artifacts = dict
Result = tuple  # (float | None, str)

AERO, TRIM, MODES, LQR, SIM = (
    "vertigo/aero", "vertigo/trim", "vertigo/modes", "vertigo/lqr", "vertigo/sim_transition")
#: the sec. 3.0 wind-tunnel condition (flaps fixed, moment unbalanced): the section-3 claims read it
TUNNEL = "vertigo/tunnel"
#: V001-REG-ALPHA4 (sec. 3.1, "the last part starts from 50 deg ... where speed is lower than 4 m/s"):
#: the boundary 50 deg with the A rule's +-2 deg for an approximate angle ('approximately between 20
#: and 50 deg'): alpha >= 48 deg below 4 m/s and alpha <= 52 deg from 4 m/s up
REGIME_ALPHA, REGIME_V, REGIME_MARGIN = 50.0, 4.0, 2.0

#: largest distance (m s-1) between a claim's speed and the sweep point used for it
#: (half the paper's 0.2 m s-1 step, plus float slack): no search across the sweep.
V_MATCH_TOL = 0.101
#: an eigenvalue is real when |imag| <= REAL_TOL * max(1, |lambda|)
REAL_TOL = 1e-9
#: a real part above this (rad s-1) counts as unstable (excludes the structural zero)
UNSTABLE_TOL = 1e-6
#: smooth pole evolution: largest matched pole displacement per 0.2 m s-1 step,
#: as a fraction of the largest pole modulus over the sweep (claim V001-POLES-SMOOTH)
SMOOTH_FRACTION = 0.10
#: "hover reached": airspeed below this (m s-1) for the rest of the simulation
HOVER_SPEED = 0.5
#: "pitch rises smoothly": theta never drops more than this (degree) below its running max
THETA_DROP_TOL = 0.5
STANDARD_GRAVITY = 9.80665  # m s-2, for audits (the paper gives no g)

#: the paper's printed inputs used by the audit extractors: name -> (value, unit, location)
PAPER_NUMBERS = {
    "wing_area": (0.24, "m2", "sec. 2.0"),
    "prop_diameter": (0.5, "m", "sec. 1.0 / 2.0 (500 mm)"),
    "Kv": (1.25, "1", "sec. 2.1.1"),
    "mass": (1.6, "kg", "sec. 1.0"),
    "stall_alpha": (23.0, "degree", "sec. 2.1.1 / 2.1.3"),
    "cm_zero_alpha": (15.0, "degree", "sec. 2.1.3"),
    # sec. 6.1: [u,v,w], [p,q,r], [x,y,z], [LQ0,Q1,Q2,Q3,Q4] as printed
    "control_state_groups": ((3, 3, 3, 5), "1", "sec. 6.1"),
    # sec. 7.0 eq. lambda_0.1: the printed open-loop roots at 0.1 m/s (the complex pair as one root)
    "hover_roots": ((-5.38, complex(1.2, 2.03), -1.46, 0.0), "rad s-1", "sec. 7.0 eq. lambda_0.1"),
}

_NR_TUNNEL = "wind-tunnel measurement of Vertigo; the pipeline has no Vertigo wind-tunnel data"
_NR_STALL = ("the lift/drag model (eqs. 1-2 or the linear law) is fitted below 15-20 deg and has no "
             "stall or post-stall behaviour; " + _NR_TUNNEL)

#: claims that no artifact can reproduce, with the reason
NOT_REPRODUCIBLE = {
    "V001-CLMAX": _NR_STALL,
    "V001-CLMAX-ALPHA": _NR_STALL,
    "V001-SEP-ONSET": "the model is attached-flow (no separation); " + _NR_TUNNEL,
    "V001-CL-GT08-55": "beyond the model's range (fitted up to 15-20 deg); " + _NR_TUNNEL,
    "V001-CL-90": "beyond the model's range (fitted up to 15-20 deg); " + _NR_TUNNEL,
    "V001-POLHAMUS-RANGE": "agreement of eq. 1 with Vertigo lift data; " + _NR_TUNNEL,
    "V001-CDMAX": "post-stall drag is beyond the parabolic polar fitted until separation; " + _NR_TUNNEL,
    "V001-LD-ERR": "error of eqs. 1-2 against the Vertigo L/D measurements; " + _NR_TUNNEL,
    "V001-XP": "the pipeline has no pitching-moment data (the external data have none); x_p is a config input",
    "V001-XE": "fitted to Vertigo moment data the pipeline does not have; x_e is a config input",
    "V001-CMDM": "elevon moment effectiveness is a config input; " + _NR_TUNNEL,
    "V001-CLDM": "elevon lift effectiveness is a config input; " + _NR_TUNNEL,
    "V001-ELEVON-EFF-DROP": "the elevon effectiveness is a constant in the model; " + _NR_TUNNEL,
    "V001-MODEL-VALID": "range of agreement of the model with Vertigo data; " + _NR_TUNNEL,
    "V001-FX-OSC": "balance measurement scatter; the tunnel sweep enforces zero horizontal force by construction",
}




def _attr(ds: xr.Dataset, name: str, key: str):
    if key not in ds.attrs:
        raise Unavailable(f"artifact {name} lacks attribute '{key}'")
    return ds.attrs[key]


def _nearest(values: np.ndarray, target: float, name: str, what: str = "V") -> int:
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        raise Unavailable(f"artifact {name} has no {what} point")
    i = int(np.argmin(np.abs(values - target)))
    if abs(values[i] - target) > V_MATCH_TOL:
        raise Unavailable(
            f"artifact {name} has no {what} point within {V_MATCH_TOL} m s-1 of {target:g} (nearest {values[i]:g})")
    return i


def _refine_extremum(x: np.ndarray, y: np.ndarray, i: int) -> tuple:
    """Vertex of the parabola through the 3 points around index i (the discrete extremum).

    Returns (x*, y*); falls back to (x[i], y[i]) at an end point or when the
    vertex leaves [x[i-1], x[i+1]].
    """
    if 0 < i < len(x) - 1:
        xs, ys = x[i - 1:i + 2], y[i - 1:i + 2]
        a, b, c = np.polyfit(xs - x[i], ys, 2)
        if a != 0:
            xv = -b / (2 * a)
            if xs[0] - x[i] <= xv <= xs[2] - x[i]:
                return x[i] + xv, c - b * b / (4 * a)
    return x[i], y[i]


