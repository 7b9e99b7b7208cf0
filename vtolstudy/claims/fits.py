"""Fit-quality records for the summary (pure; numbers in, dicts out).

A *fit record* describes one parameter identification of the pipeline: its cost, reduced
chi-square, the parameters with their standard errors, and flags for what a reader must
know (a parameter at a bound, a relative standard error above ``REL_STDERR_FLAG``, a fit
whose reduced chi-square is far above 1 or that has as many targets as parameters).
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

#: relative standard error above which a parameter is flagged (50 %)
REL_STDERR_FLAG = 0.5
#: reduced chi-square above which the fit is flagged (targets missed by more than their tolerance)
CHI2_FLAG = 1.0


def _num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def fit_record(name: str, params: Mapping[str, tuple], *, cost=None, chi2_reduced=None,
               at_bound: Iterable[str] = (), n_targets: int | None = None, method: str = "",
               units: Mapping[str, str] | None = None) -> dict:
    """One fit's quality.

    params : ``{parameter: (value, stderr)}`` (any unit; ``units`` gives them).
    cost, chi2_reduced : the optimum's cost and reduced chi-square (None/NaN = not recorded).
    at_bound : names of the parameters that ended on a bound of the search.
    n_targets : number of scalar targets (residuals); equal to the parameter count means the
        fit is exactly determined (met by construction, chi-square undefined).

    Returns ``{"name", "method", "cost", "chi2_reduced", "n_targets", "params": [{"name",
    "value", "stderr", "rel_stderr", "unit", "at_bound", "flagged"}], "flags": [str]}``.
    """
    bound = set(at_bound)
    rows, flags = [], []
    for p in sorted(params):
        value, stderr = (_num(x) for x in params[p])
        rel = abs(stderr / value) if value not in (0.0,) and math.isfinite(value) else math.nan
        big = math.isfinite(rel) and rel > REL_STDERR_FLAG
        rows.append({"name": p, "value": value, "stderr": stderr, "rel_stderr": rel,
                     "unit": (units or {}).get(p, ""), "at_bound": p in bound, "flagged": big or p in bound})
        if p in bound:
            flags.append(f"parameter {p} at a bound of its search range")
        if big:
            flags.append(f"parameter {p} = {value:.4g} +- {stderr:.3g} (relative standard error {100 * rel:.0f} % > "
                         f"{100 * REL_STDERR_FLAG:.0f} %)")
    chi2 = _num(chi2_reduced)
    if math.isfinite(chi2) and chi2 > CHI2_FLAG:
        flags.append(f"reduced chi-square {chi2:.4g} > {CHI2_FLAG:g}: the targets are missed by more than "
                     "their tolerances")
    if n_targets is not None and n_targets == len(params):
        flags.append(f"exactly determined ({n_targets} target{'s' if n_targets != 1 else ''} for as many "
                     "parameters): met by construction, no goodness of fit")
    return {"name": name, "method": method, "cost": _num(cost), "chi2_reduced": chi2, "n_targets": n_targets,
            "params": rows, "flags": flags}
