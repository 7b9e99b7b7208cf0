"""Number and text formatting of the report (no third-party imports beyond numpy)."""
from __future__ import annotations

import math
import re

import numpy as np


def fmt(x, digits: int = 4) -> str:
    """Number as text with ``digits`` significant figures; '' for NaN/None."""
    if x is None:
        return ""
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    try:
        f = float(x)
    except (TypeError, ValueError):
        return str(x)
    if math.isnan(f):
        return ""
    if math.isinf(f):
        return "∞" if f > 0 else "−∞"
    if f != 0 and (abs(f) >= 1e6 or abs(f) < 1e-4):
        return f"{f:.{digits - 1}e}"
    return f"{f:.{digits}g}"


def pct(x) -> str:
    try:
        f = float(x)
    except (TypeError, ValueError):
        return ""
    return "" if math.isnan(f) else f"{100 * f:.3g} %"


def slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", str(text)).strip("-").lower() or "x"


def paper_short(paper: str) -> str:
    """'001_bd6a073d72f04a84.txt' -> '001' (the seed number); else the text."""
    m = re.match(r"^(\d{3})", str(paper))
    return m.group(1) if m else str(paper)
