"""Physical names of the longitudinal modes (short period, phugoid, heave, pitch, ...).

Pure functions: eigenvalues, dominant states and conjugate partners of one point in,
names out.  Used by :func:`vtolstudy.linear.modes.modal_analysis` (variable
``mode_name`` of modes.nc) and :func:`vtolstudy.linear.modes.damp_table`.

The rules (longitudinal states ``u, w, q, theta`` and optionally ``z``/``h``; other state
names are used as they are):

* An **oscillatory** mode is one conjugate pair.  When the point has two or more pairs and
  the fastest and the slowest are separated in natural frequency by at least
  :data:`SEPARATION` (``wn_fast / wn_slow``), the fastest is the **short period** and the
  slowest the **phugoid** (Etkin & Reid, *Dynamics of Flight*, sec. 6.2: the classical
  airplane pattern, a fast well-damped w/q mode and a slow lightly damped u/theta one).
  Any other pair -- a lone pair, pairs not separated, a middle pair -- is named by its
  dominant state: u or z/h -> ``phugoid`` for a lone pair in forward flight (the
  speed/altitude/attitude exchange), else ``surge oscillation``; w -> ``heave oscillation``;
  q, theta -> ``pitch oscillation``.  In **hover** (the caller says so: trim airspeed below
  :data:`HOVER_SPEED`) there is no phugoid: a u, q or theta pair is the hover ``pitch
  oscillation`` (the pitch-surge oscillation of a hovering VTOL vehicle).
* A **real** root is named by its dominant state and its sign: u -> ``surge``,
  w -> ``heave``, q -> ``pitch rate``, theta -> ``pitch attitude``, z/h -> ``altitude``,
  followed by ``subsidence`` (Re < 0), ``divergence`` (Re > 0) or ``neutral`` (|Re| within
  the neutral tolerance of :mod:`vtolstudy.linear.modes`), e.g. ``heave subsidence``.
* A skipped point (NaN) keeps ``skipped``.

The dominant state (largest scaled eigenvector component, see modes.py) decides only the
names that frequency separation cannot decide; the stability type stays in ``label``.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

#: natural-frequency ratio from which the fastest and slowest pairs are short period and phugoid
SEPARATION = 3.0

#: trim airspeed (m s-1) under which a point counts as hover for the names
HOVER_SPEED = 1.0

_REAL = {"u": "surge", "w": "heave", "q": "pitch rate", "theta": "pitch attitude", "z": "altitude",
         "h": "altitude"}
_OSC = {"u": "surge oscillation", "w": "heave oscillation", "q": "pitch oscillation",
        "theta": "pitch oscillation", "z": "heave oscillation", "h": "heave oscillation"}


def physical_names(eigs, dominant: Sequence[str], partner: Sequence[int], neutral_tol: float,
                   hover: bool = False) -> np.ndarray:
    """Name each eigenvalue of one point (module docstring).

    Parameters
    ----------
    eigs : (n,) complex, rad s-1 (NaN for a skipped point).
    dominant : (n,) dominant state name of each eigenvalue.
    partner : (n,) index of the conjugate partner (-1 for a real root).
    neutral_tol : |Re| (rad s-1) under which a real root counts as neutral.
    hover : the point is a hover (no phugoid; see the module docstring).

    Returns
    -------
    (n,) object array of names; both members of a pair get the same name.
    """
    eigs = np.asarray(eigs, dtype=complex)
    n = eigs.size
    out = np.full(n, "skipped", dtype=object)
    pairs = sorted({tuple(sorted((i, int(p)))) for i, p in enumerate(partner) if p >= 0 and np.isfinite(eigs[i])},
                   key=lambda ij: (abs(eigs[ij[0]]), ij))
    wn = [abs(eigs[i]) for i, _ in pairs]
    separated = not hover and len(pairs) >= 2 and wn[0] > 0 and wn[-1] / wn[0] >= SEPARATION
    for k, (i, j) in enumerate(pairs):
        dom = str(dominant[i])
        if separated and k == len(pairs) - 1:
            name = "short period"
        elif separated and k == 0:
            name = "phugoid"
        elif hover and dom in ("u", "q", "theta"):                  # hover pitch-surge oscillation
            name = "pitch oscillation"
        elif len(pairs) == 1 and dom in ("u", "z", "h"):
            name = "phugoid"
        else:
            name = _OSC.get(dom, f"{dom} oscillation")
        out[i] = out[j] = name
    for i in range(n):
        if partner[i] >= 0 or not np.isfinite(eigs[i]):
            continue
        re = eigs[i].real
        kind = "neutral" if abs(re) <= neutral_tol else ("divergence" if re > 0 else "subsidence")
        dom = str(dominant[i])
        out[i] = f"{_REAL.get(dom, dom)} {kind}"
    return out


def hover_points(x_trim, states: Sequence[str], state_units: Sequence[str] | None = None) -> np.ndarray | None:
    """(N,) bool: trim airspeed hypot(u*, w*) below HOVER_SPEED (converted when u is in ft s-1),
    from a trim state array (N, n) in ``states`` order; None when u or w is not a state."""
    states = [str(s) for s in states]
    if "u" not in states or "w" not in states:
        return None
    x = np.atleast_2d(np.asarray(x_trim, dtype=float))
    speed = np.hypot(x[:, states.index("u")], x[:, states.index("w")])
    unit = str(state_units[states.index("u")]) if state_units is not None else "m s-1"
    limit = HOVER_SPEED / 0.3048 if unit.startswith("ft") else HOVER_SPEED
    return speed < limit
