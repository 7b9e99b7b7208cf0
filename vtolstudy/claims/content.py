"""The claims tables checked for content (issue 22, item 3), and CSV cells made inert.

* :func:`check_claim_rows`: every row has a finite published value and a finite tolerance,
  a ``tolerance_reason`` starting with one of the policy's codes (P/A/Z/B/G,
  data/published/README.md "Tolerance policy"), and a tolerance no larger than that code allows
  for the value as printed (:func:`policy_bound`). A tolerance of ``inf`` would turn every fail
  into a pass; a tolerance wider than the policy is the widening the standards forbid.
* :func:`neutral_cell` / :func:`neutral_frame`: a text cell that a spreadsheet would execute
  (starting with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return, OWASP "CSV injection")
  gets a leading apostrophe; numbers and number-like text (``-0.32``) are left as they are.

Pure functions on rows (``dict[str, str]``, as ``csv.DictReader`` gives them: the value keeps
the digits the paper prints) and on DataFrames; no file is opened here.
"""
from __future__ import annotations

import math
from decimal import Decimal, InvalidOperation
from typing import Iterable, Mapping

#: the policy's codes, in the order the README gives them
CODES = ("P", "A", "Z", "B", "G")
#: A: an angle gets +-2 deg, any other quantity +-10 % of |value|
A_ANGLE, A_RELATIVE = 2.0, 0.10
#: Z: round-off (structural zero) 1e-6, or 0.01 for a coefficient stated zero in words
Z_MAX = 0.01
#: G: the largest half grid step the policy names, per unit (0.5 m s-1: the tunnel's 1 m s-1
#: interval; 0.875 deg: that step as an angle, 1.75 deg per m s-1 between 9 and 13 m s-1)
G_HALF_STEP = {"m s-1": 0.5, "degree": 0.875}
#: relative slack for the float spelling of a bound (0.005 written as 0.005000000000000001)
SLACK = 1e-9
ANGLE_UNITS = ("degree", "deg")


def _number(text) -> float:
    try:
        return float(str(text).strip())
    except (TypeError, ValueError):
        return math.nan


def half_last_digit(value_text: str) -> float:
    """Half a unit of the last printed digit: '5.98' -> 0.005, '170' -> 0.5, '1e-06' -> 5e-07.
    A float spelled '170.0' (a table read as numbers) counts as the integer 170."""
    t = str(value_text).strip().replace(",", ".").replace("\u00b7", ".")
    if t.endswith(".0"):
        t = t[:-2]
    try:
        exp = Decimal(t).as_tuple().exponent
    except InvalidOperation:
        return math.nan
    return 0.5 * 10.0 ** int(exp)


def policy_bound(code: str, value_text: str, unit: str) -> float:
    """The largest tolerance the policy allows for a claim of rule ``code``.

    P: half a unit of the last printed digit; A: 2 deg for an angle, else 10 % of |value|;
    Z: 0.01; B: 0; G: the larger of the A bound and the policy's largest half grid step in the
    unit (G applies after P/A, the larger wins).
    """
    v = _number(value_text)
    angle = str(unit).strip() in ANGLE_UNITS
    a_bound = A_ANGLE if angle else A_RELATIVE * abs(v)
    if code == "P":
        return half_last_digit(value_text)
    if code == "A":
        return a_bound
    if code == "Z":
        return Z_MAX
    if code == "B":
        return 0.0
    if code == "G":
        return max(a_bound, G_HALF_STEP.get(str(unit).strip(), 0.0))
    raise ValueError(f"unknown tolerance code {code!r}")


def check_claim_rows(rows: Iterable[Mapping[str, str]], name: str) -> None:
    """Raise ValueError (one line naming the table, the claim and what is allowed) at the first row
    with a non-finite value or tolerance, an unknown rule code, or a tolerance over its rule's bound."""
    for i, row in enumerate(rows):
        cid = str(row.get("claim_id") or f"row {i + 2}").strip()
        where = f"{name}: claim '{cid}'"
        for col in ("value", "tolerance"):
            x = _number(row.get(col))
            if not math.isfinite(x):
                raise ValueError(f"{where} has {col} {row.get(col)!r}; a finite number is required "
                                 f"(data/published/README.md)")
        tol = _number(row["tolerance"])
        if tol < 0:
            raise ValueError(f"{where} has negative tolerance {tol:g}; must be >= 0")
        reason = str(row.get("tolerance_reason") or "").strip()
        code = reason[:1]
        if code not in CODES or reason[1:2] != ":":
            raise ValueError(f"{where}: tolerance_reason {reason[:30]!r} must start with a rule code "
                             f"{'/'.join(c + ':' for c in CODES)} (data/published/README.md, tolerance policy)")
        bound = policy_bound(code, str(row["value"]), str(row.get("unit", "")))
        if not math.isfinite(bound):
            raise ValueError(f"{where} has value {row['value']!r}, not a printed number (rule {code})")
        if tol > bound * (1 + SLACK) + 1e-300:
            raise ValueError(f"{where}: tolerance {tol:g} {row.get('unit', '')} is wider than rule {code} allows "
                             f"for the value {str(row['value']).strip()} (at most {bound:g}); tolerances come from "
                             f"the claim's own precision, never widened (data/published/README.md)")
        if code == "B" and tol != 0:
            raise ValueError(f"{where}: rule B (boolean, count, exact integer) needs tolerance 0, got {tol:g}")


# ---------------------------------------------------------------- CSV cells a spreadsheet would run
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def neutral_cell(x):
    """``x`` itself, or for a text starting like a spreadsheet formula, ``"'" + x``.
    Number-like text (``-0.32``, ``+1e3``) is data, not a formula, and is kept."""
    if not isinstance(x, str) or not x.startswith(FORMULA_START):
        return x
    if math.isfinite(_number(x)):
        return x
    return "'" + x


def neutral_frame(df):
    """A copy of a DataFrame with every text cell (and column name) passed through :func:`neutral_cell`."""
    from pandas.api.types import is_numeric_dtype

    out = df.copy()
    for col in out.columns:
        if not is_numeric_dtype(out[col].dtype):       # object, str, string: text may hide in it
            out[col] = out[col].map(neutral_cell)
    out.columns = [neutral_cell(c) for c in out.columns]
    return out
