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
               units: Mapping[str, str] | None = None, fit_at_bound: bool = False,
               scaled: Mapping[str, float] | None = None, bound_values: Mapping[str, float] | None = None,
               unbounded: Mapping[str, float] | None = None, chi2=None, dof=None, p_value=None,
               model_form: Mapping[str, tuple] | None = None, headline: str = "") -> dict:
    """One fit's quality.

    params : ``{parameter: (value, stderr)}`` (any unit; ``units`` gives them).
    cost, chi2_reduced : the optimum's cost and reduced chi-square (None/NaN = not recorded).
    at_bound : names of the parameters that ended on a bound of the search.
    n_targets : number of scalar targets (residuals); equal to the parameter count means the
        fit is exactly determined (met by construction, chi-square undefined).
    fit_at_bound : the optimiser reports a bound reached without saying which parameter (flagged
        for the fit when ``at_bound`` names none).

    scaled : ``{parameter: Birge-scaled stderr}`` (stderr x sqrt(chi2_red)) of a fit the data reject;
    bound_values / unbounded : for a parameter at a bound, the bound and where the fit would go
        without it (issue 28: printed one-sided, never with a symmetric +-);
    chi2, dof, p_value : the fit's chi-square, degrees of freedom and p-value;
    model_form : ``{parameter: (low, high)}`` the spread over refits to subsets of the targets;
    headline : one sentence for the report's page 1 (a failed identification), '' for none.

    Returns ``{"name", "method", "cost", "chi2_reduced", "chi2", "dof", "p_value", "n_targets",
    "headline", "params": [{"name", "value", "stderr", "scaled", "rel_stderr", "unit", "at_bound",
    "bound", "unbounded", "range", "flagged", "text"}], "flags": [str]}``; ``text`` is how the
    parameter is printed (:func:`param_text`).
    """
    bound = set(at_bound)
    rows, flags = [], []
    for p in sorted(params):
        value, stderr = (_num(x) for x in params[p])
        rel = abs(stderr / value) if value not in (0.0,) and math.isfinite(value) else math.nan
        big = math.isfinite(rel) and rel > REL_STDERR_FLAG
        at = p in bound
        big = big and not at
        row = {"name": p, "value": value, "stderr": stderr, "rel_stderr": rel,
               "scaled": _num((scaled or {}).get(p)), "bound": _num((bound_values or {}).get(p, value)),
               "unbounded": _num((unbounded or {}).get(p)), "range": tuple((model_form or {}).get(p, ())),
               "unit": (units or {}).get(p, ""), "at_bound": at, "flagged": big or at}
        row["text"] = param_text(row)
        rows.append(row)
        if at:
            flags.append(f"parameter {p} at a bound of its search range")
        if big:
            pct = f"{100 * rel:.0f} %" if rel < 10 else "above 1000 %"
            flags.append(f"parameter {p} = {value:.4g} +- {stderr:.3g} (relative standard error {pct} > "
                         f"{100 * REL_STDERR_FLAG:.0f} %)")
    if fit_at_bound and not bound:
        flags.append("the fit ended on a bound of its search range")
    chi2_total = chi2
    chi2 = _num(chi2_reduced)
    if math.isfinite(chi2) and chi2 > CHI2_FLAG:
        flags.append(f"reduced chi-square {chi2:.4g} > {CHI2_FLAG:g}: the targets are missed by more than "
                     "their tolerances")
    if n_targets is not None and n_targets == len(params):
        flags.append(f"exactly determined ({n_targets} target{'s' if n_targets != 1 else ''} for as many "
                     "parameters): met by construction, no goodness of fit")
    return {"name": name, "method": method, "cost": _num(cost), "chi2_reduced": chi2, "n_targets": n_targets,
            "chi2": _num(chi2_total), "dof": dof, "p_value": _num(p_value), "headline": headline,
            "params": rows, "flags": flags}


def _g(x, digits=4) -> str:
    return f"{x:.{digits}g}" if math.isfinite(x) else "n/a"


def param_text(p: Mapping) -> str:
    """How one fitted parameter is printed (issue 28). A parameter at a bound is one-sided, never
    with a symmetric +-: "Cm_q at its bound 0 rad-1; the fit would go to +0.028". Otherwise value +-
    the Birge-scaled error when given (the unscaled one beside it), else +- the standard error; the
    model-form range of the subset refits when given."""
    unit = f" {p.get('unit')}" if p.get("unit") else ""
    name, value = p["name"], _num(p.get("value"))
    rng = tuple(p.get("range") or ())
    span = (f"; over the subset refits {_g(_num(rng[0]))} to {_g(_num(rng[1]))}{unit}" if len(rng) == 2 else "")
    if p.get("at_bound"):
        b = _num(p.get("bound", value))
        u = _num(p.get("unbounded"))
        where = f"; the fit would go to {u:+.3g}" if math.isfinite(u) else "; the fit wants it beyond"
        return f"{name} at its bound {_g(b)}{unit}{where}{span}"
    se, sc = _num(p.get("stderr")), _num(p.get("scaled"))
    if math.isfinite(sc):
        return f"{name} = {_g(value)} ± {_g(sc, 2)}{unit} (Birge-scaled; unscaled ± {_g(se, 2)}){span}"
    return f"{name} = {_g(value)} ± {_g(se, 2)}{unit}{span}"
