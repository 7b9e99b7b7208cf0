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
