"""The claims tables checked for content (issue 22, item 3), and CSV cells made inert.

* :func:`check_claim_rows`: every row has a finite published value and a finite tolerance,
  a ``tolerance_reason`` starting with one of the policy's codes (P/A/Z/B/G,
  data/published/README.md "Tolerance policy"), and the tolerance the policy computes from the
  claim's recorded precision (:func:`policy_tolerance`: the printed digits of ``value``; for A the
  hedge the reason quotes; for G the paper's grid the reason names), or a smaller one with a
  written justification. A tolerance of ``inf`` would turn every fail into a pass; a tolerance
  wider than the claim's own (issue 31: not the policy's largest for its unit, and not a rule the
  row picks without the paper's words) is the widening the standards forbid.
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


#: words that make a number approximate (rule A); the reason must quote one (README: "tolerance_reason
#: quotes the words that triggered the rule"), so a printed number cannot be relabelled A to get 10 %
A_HEDGES = ("about", "approximately", "approx", "around", "near", "close to", "~", "\u2248", "half", "usually",
            "order of", "read off", "same value", "roughly", "some ")
#: Z: a structural zero (round-off only) and a zero stated in words
Z_STRUCTURAL, Z_WORDS = 1e-6, 0.01
#: the grids the policy names for G (data/published/README.md): the sec. 7.0 sweep and the tunnel's interval
G_GRIDS = {"sweep": 0.2, "speed interval": 1.0}
#: the marker of a written justification of a tolerance other than the policy's (shown in the report)
JUSTIFICATION = "justification:"

_NUM = r"([0-9]+(?:\.[0-9]+)?)"


def policy_tolerance(code: str, value_text: str, unit: str, reason: str) -> tuple[float, str]:
    """The tolerance the written policy gives this claim, from its recorded precision, and how.

    P: half a unit of the last printed digit of ``value_text``. A: 2 deg for an angle, else 10 % of
    |value|, only when ``reason`` quotes a hedge (:data:`A_HEDGES`). Z: 1e-6 for a structural zero
    (the reason says 'structur...'), else 0.01. B: 0. G: the larger of the P bound and half the step
    of the grid the reason names (0.2 m s-1 'sweep', 1 m s-1 'speed interval': :data:`G_GRIDS`; the
    number the reason prints must be that grid's), for an angle times the 'N deg per m s-1' the reason
    states. Raises ValueError (one line) when the reason lacks what its rule needs."""
    v = _number(value_text)
    unit = str(unit).strip()
    angle = unit in ANGLE_UNITS
    text = str(reason)
    low = text.lower()
    p = half_last_digit(value_text)
    if code == "P":
        return p, f"P: half the last printed digit of {str(value_text).strip()}"
    if code == "A":
        if not any(h in low for h in A_HEDGES):
            raise ValueError(f"rule A needs the paper's hedge quoted in tolerance_reason (one of "
                             f"{', '.join(repr(h.strip()) for h in A_HEDGES[:8])}, ...); a plainly printed number is rule P")
        return (A_ANGLE, "A: 2 deg (angle)") if angle else (A_RELATIVE * abs(v), "A: 10 % of |value|")
    if code == "Z":
        return (Z_STRUCTURAL, "Z: structural zero, round-off") if "structur" in low else (Z_WORDS, "Z: zero in words")
    if code == "B":
        return 0.0, "B: exact"
    if code == "G":
        import re

        grid = None
        for word, step in G_GRIDS.items():
            m = re.search(_NUM + r" m s-1 (?:[a-z' ]*?)" + word, low)
            if m:
                if abs(float(m.group(1)) - step) > 1e-12:
                    raise ValueError(f"rule G: the {word} is {step:g} m s-1 (data/published/README.md), "
                                     f"not {m.group(1)}")
                grid = (word, step)
                break
        if grid is None:
            raise ValueError(f"rule G needs the grid named in tolerance_reason ('{G_GRIDS['sweep']:g} m s-1 sweep' or "
                             f"'{G_GRIDS['speed interval']:g} m s-1 speed interval', data/published/README.md)")
        half = grid[1] / 2
        how = f"G: half the {grid[1]:g} m s-1 {grid[0]}"
        if angle:
            m = re.search(_NUM + r" deg per m s-1", low)
            if not m:
                raise ValueError("rule G for an angle needs the paper's slope 'N deg per m s-1' in tolerance_reason")
            half *= float(m.group(1))
            how += f" x {m.group(1)} deg per m s-1"
        return max(p, half), how
    raise ValueError(f"unknown tolerance code {code!r}")


def justification(reason: str) -> str | None:
    """The written justification of a tolerance other than the policy's ('...; justification: ...')."""
    text = str(reason or "")
    i = text.lower().find(JUSTIFICATION)
    if i < 0:
        return None
    out = text[i + len(JUSTIFICATION):].strip()
    return out or None


REQUIRED_COLUMNS = ("claim_id", "value", "unit", "tolerance", "tolerance_reason")


def check_claim_columns(columns, name: str) -> None:
    """Raise ValueError naming the missing column(s) of a claims table (not the first row)."""
    missing = [c for c in REQUIRED_COLUMNS if c not in (columns or ())]
    if missing:
        raise ValueError(f"{name}: column(s) {', '.join(repr(c) for c in missing)} missing from the header "
                         f"(a claims table has {', '.join(REQUIRED_COLUMNS)}, ...: data/published/README.md)")


def check_claim_rows(rows: Iterable[Mapping[str, str]], name: str) -> None:
    """Raise ValueError (one line naming the table, the claim and what is allowed) at the first row
    with a non-finite value or tolerance, an unknown rule code, or a tolerance over its rule's bound."""
    seen: dict[str, int] = {}
    for i, row in enumerate(rows):
        cid = str(row.get("claim_id") or f"row {i + 2}").strip()
        where = f"{name}: claim '{cid}'"
        if cid in seen:   # case N19: refused before any job, not by validate after the study's recompute
            raise ValueError(f"{name}: claim_id '{cid}' appears twice (rows {seen[cid]} and {i + 2}); each claim "
                             f"needs a unique id")
        seen[cid] = i + 2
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
        try:
            bound, how = policy_tolerance(code, str(row["value"]), str(row.get("unit", "")), reason)
        except ValueError as e:
            raise ValueError(f"{where}: {e}") from None
        if not math.isfinite(bound):
            raise ValueError(f"{where} has value {row['value']!r}, not a printed number (rule {code})")
        if tol > bound * (1 + SLACK) + 1e-300:
            raise ValueError(f"{where}: tolerance {tol:g} {row.get('unit', '')} is wider than rule {code} allows "
                             f"for the value {str(row['value']).strip()} (at most {bound:g}) [{how}]; tolerances come "
                             f"from the claim's own precision, never widened (data/published/README.md)")
        if code == "B" and tol != 0:
            raise ValueError(f"{where}: rule B (boolean, count, exact integer) needs tolerance 0, got {tol:g}")
        if abs(tol - bound) > bound * SLACK + 1e-300 and justification(reason) is None:
            raise ValueError(f"{where}: tolerance {tol:g} {row.get('unit', '')} is not the policy's ({how}: {bound:g}); "
                             f"use {bound:g}, or write why in tolerance_reason ('...; {JUSTIFICATION} ...', shown "
                             f"in the report)")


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
