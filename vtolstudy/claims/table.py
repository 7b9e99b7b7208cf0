"""Access to the published-claims table (a pandas DataFrame, see data/published/README.md)."""
from __future__ import annotations

import math

import pandas as pd

from .verdict import ROLES  # noqa: F401  (one definition of the roles)


def calibration_target(claims: pd.DataFrame, claim_id: str) -> tuple[float, float]:
    """(value, tolerance) of a claim that is declared ``calibration``.

    Fitting a parameter to a claim that is not declared calibration would
    leak a held-out number into the model: that is refused.
    """
    rows = claims[claims["claim_id"] == claim_id]
    if rows.empty:
        raise ValueError(f"claim '{claim_id}' is not in the claims table")
    if len(rows) > 1:
        raise ValueError(f"claim '{claim_id}' appears {len(rows)} times in the claims table")
    row = rows.iloc[0]
    if row["role"] != "calibration":
        raise ValueError(f"claim '{claim_id}' has role '{row['role']}'; only 'calibration' claims may be fitted")
    value, tol = float(row["value"]), float(row["tolerance"])
    if not math.isfinite(value):
        raise ValueError(f"calibration target: claim '{claim_id}' has value {row['value']!r}; a finite number is "
                         f"required to fit a parameter to it")
    if not (math.isfinite(tol) and tol > 0):
        raise ValueError(f"calibration target: claim '{claim_id}' needs a finite tolerance > 0 to weight its fit, got {tol}")
    return value, tol


def fit_target(claims: pd.DataFrame, claim_id: str) -> tuple[float, float]:
    """(value, tolerance) of a calibration claim that carries information for a fit.

    As :func:`calibration_target`, and refuses a claim of kind ``structural``: a value true by
    construction (e.g. the zero eigenvalue of the altitude state, V001-EIG13-ZERO) is listed with
    the calibration set but carries nothing on the fitted parameters, so fitting it would add a
    residual that is zero by construction and a spurious degree of freedom (issue 18).
    """
    value, tol = calibration_target(claims, claim_id)
    kind = claims.loc[claims["claim_id"] == claim_id, "kind"].iloc[0] if "kind" in claims else ""
    if kind == "structural":
        raise ValueError(f"claim '{claim_id}' is structural (true by construction): it is not a fit target")
    return value, tol


def eigen_targets(claims: pd.DataFrame, spec) -> list[dict]:
    """Eigenvalue fit targets from the claims table.

    spec: [(kind 'real'|'complex', real-part claim id, imaginary-part claim id or None)].
    Returns [{kind, value (complex, Im >= 0), sigma (of the real part), sigma_im, claims}] as
    vtolstudy.vertigo.identify.eigen_residuals takes them; every id must pass :func:`fit_target`.
    """
    out = []
    for kind, re_id, im_id in spec:
        re, s_re = fit_target(claims, re_id)
        if kind == "complex":
            if not im_id:
                raise ValueError(f"complex eigenvalue target '{re_id}' needs the claim of its imaginary part")
            im, s_im = fit_target(claims, im_id)
            out.append({"kind": kind, "value": complex(re, abs(im)), "sigma": s_re, "sigma_im": s_im,
                        "claims": f"{re_id},{im_id}"})
        elif kind == "real":
            out.append({"kind": kind, "value": complex(re, 0.0), "sigma": s_re, "claims": re_id})
        else:
            raise ValueError(f"eigenvalue target '{re_id}': kind '{kind}' is not known; allowed: real, complex")
    return out
