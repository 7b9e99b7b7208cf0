"""Modal analysis of linear models over a sweep (airspeed, pitch, ...); branch tracking in vtolstudy.linear.tracking.

Pure functions: matrices / xarray objects in, numbers / xarray objects out.

Conventions
-----------
* ``A`` is the state matrix of ``x' = A x + B u`` with time in seconds, so every
  eigenvalue is in rad s-1 whatever units the states use.
* A swept model is an ``xr.DataArray`` with dims ``(sweep, "state", "state_in")``;
  the sweep dim is the one dim that is neither ``state`` nor ``state_in``
  (``V`` in m s-1 for Vertigo, ``theta`` in degree for the ducted fan).
* Damping quantities follow python-control's ``damp``: ``wn = |lambda|``,
  ``zeta = -Re(lambda)/|lambda|`` (so +1 / -1 for a stable / unstable real root,
  NaN for lambda = 0, as ``control.damp`` returns), ``period = 2 pi/|Im|``
  (inf for a real root) and ``t_double_half = ln 2 / Re(lambda)``: > 0 is the
  time to double, < 0 minus the time to half, inf for Re = 0.

Mode tracking
-------------
The eigenvalues of consecutive sweep points are matched as continuous branches
by a minimum-total-distance assignment (``scipy.optimize.linear_sum_assignment``)
between the eigenvalues of point k+1 and a linear prediction of every branch
from the two previous points (so two branches that cross keep their slopes
instead of bouncing), and conjugate pairs are kept on paired branches.  Branch
order at the first valid point is ascending ``wn`` (then real part, then the
positive imaginary part first), so mode 0 is the slowest mode there.

Dominant state
--------------
Eigenvector components carry the units of their states (m s-1 for u, w;
rad s-1 for q; rad or degree for theta), so their raw magnitudes are not
comparable.  Each component is divided by a state scale ``d_j`` before
comparison.  By default ``d`` is the diagonal similarity that balances ``A``
(``scipy.linalg.matrix_balance``, no permutation: ``D^-1 A D`` has rows and
columns of comparable norms, i.e. the balanced states ``z_j = x_j / d_j`` are of
comparable size in the dynamics), taken as the geometric mean over the valid
sweep points so that the normalisation is one fixed unit change for the whole
sweep.  A caller may pass its own characteristic magnitudes instead
(``state_scale``, in the unit of each state, e.g. V for u and w).  The
dominant state is the one with the largest ``|v_j| / d_j``.

"""
from __future__ import annotations

import json
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from vtolstudy.linear.mode_names import physical_names
from vtolstudy.linear.sweepcheck import _check_square, _check_valid
from vtolstudy.linear.tracking import _canonical_order, conjugate_partners, track_branches


STATE_DIMS = ("state", "state_in")

#: labels of a mode (one eigenvalue); "skipped" marks a point that was not linearised
LABELS = ("divergence", "subsidence", "oscillatory unstable", "oscillatory stable",
          "neutral", "oscillatory neutral")
SKIPPED = "skipped"

#: relative tolerances (of the largest |lambda| at the point, at least 1 rad s-1) under which a
#: real or imaginary part counts as zero ("neutral"), and a real part as on the imaginary axis
#: for the stability verdict of a loop (stability_class)
NEUTRAL_RTOL = STAB_RTOL = 1e-9


def _stab_lim(eigs) -> float:
    """|Re| below which an eigenvalue counts as on the imaginary axis (rad s-1)."""
    e = np.asarray(eigs)
    e = e[np.isfinite(e)]
    return STAB_RTOL * max(1.0, float(np.max(np.abs(e))) if e.size else 1.0)


def is_stable(eigs) -> bool:
    """All eigenvalues strictly in the left half-plane (beyond the neutral tolerance)."""
    return stability_class(eigs) == "stable"


def stability_class(eigs) -> str:
    """'stable' (every Re < -tol), 'neutral' (none > tol, some within the tolerance of the axis,
    e.g. an unweighted integrator at +5e-15), 'unstable' (some Re > tol) or 'undefined' (NaN)."""
    e = np.asarray(eigs)
    if not (e.size and np.all(np.isfinite(e))):
        return "undefined"
    lim, top = _stab_lim(e), float(np.max(e.real))
    return "stable" if top < -lim else ("neutral" if top <= lim else "unstable")


def sweep_dim(A: xr.DataArray) -> str | None:
    """Name of the sweep dim of a swept matrix (None for a single 2-D matrix).

    Raises ValueError when A lacks ``state``/``state_in`` or has more than one
    extra dim."""
    missing = [d for d in STATE_DIMS if d not in A.dims]
    if missing:
        raise ValueError(f"A must have dims {STATE_DIMS} (plus one sweep dim); it has {A.dims}")
    extra = [d for d in A.dims if d not in STATE_DIMS]
    if len(extra) > 1:
        raise ValueError(f"A must have at most one sweep dim besides {STATE_DIMS}; it has {extra}")
    return extra[0] if extra else None


def point_label(sweep: str | None, value, units: str = "") -> str:
    """Human name of a sweep point, e.g. ``'V=3.1 m s-1'``."""
    if sweep is None:
        return "the single point"
    try:
        text = f"{float(value):g}"
    except (TypeError, ValueError):
        text = str(value)
    return f"{sweep}={text}" + (f" {units}" if units else "")


def damping(eigs) -> dict:
    """wn, zeta, period, t_double_half of eigenvalues of any shape (NaN stays NaN).

    Parameters
    ----------
    eigs : complex array, any shape, rad s-1.

    Returns
    -------
    dict of float arrays of the same shape: ``wn`` (rad s-1), ``zeta`` (1),
    ``period`` (s), ``t_double_half`` (s, signed).
    """
    eigs = np.asarray(eigs, dtype=complex)
    re, im = eigs.real, eigs.imag
    wn = np.abs(eigs)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = -re / wn                      # NaN for lambda = 0, as control.damp
        period = np.where(im == 0.0, np.inf, 2.0 * np.pi / np.abs(im))
        tdh = np.where(re == 0.0, np.inf, np.log(2.0) / re)
    nan = np.isnan(eigs)
    period = np.where(nan, np.nan, period)
    tdh = np.where(nan, np.nan, tdh)
    return {"wn": wn, "zeta": zeta, "period": period, "t_double_half": tdh}


def _neutral_tol(eigs: np.ndarray) -> float:
    finite = eigs[np.isfinite(eigs)]
    scale = max(1.0, float(np.max(np.abs(finite)))) if finite.size else 1.0
    return NEUTRAL_RTOL * scale


def classify(eigs) -> np.ndarray:
    """Label each eigenvalue of one point (1-D complex array) with one of LABELS.

    Real and imaginary parts below ``NEUTRAL_RTOL * max(1, max|lambda|)`` count as
    zero.  NaN eigenvalues get ``'skipped'``."""
    eigs = np.asarray(eigs, dtype=complex)
    tol = _neutral_tol(eigs)
    out = np.empty(eigs.shape, dtype=object)
    for i, lam in np.ndenumerate(eigs):
        if not np.isfinite(lam):
            out[i] = SKIPPED
            continue
        osc = abs(lam.imag) > tol
        if abs(lam.real) <= tol:
            out[i] = "oscillatory neutral" if osc else "neutral"
        elif lam.real > 0:
            out[i] = "oscillatory unstable" if osc else "divergence"
        else:
            out[i] = "oscillatory stable" if osc else "subsidence"
    return out


def eig_table(A) -> dict:
    """Eigen-analysis of one state matrix, python-control ``damp`` semantics.

    Parameters
    ----------
    A : (n, n) array_like, state matrix with time in s.

    Returns
    -------
    dict with 1-D arrays of length n in ``numpy.linalg.eigvals`` order:
    ``eigenvalues`` (complex, rad s-1), ``eig_real``, ``eig_imag`` (rad s-1),
    ``wn`` (rad s-1), ``zeta`` (1), ``period`` (s), ``t_double_half`` (s, > 0
    doubling, < 0 halving, inf for Re = 0) and ``label``.
    """
    A = np.asarray(A, dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"A must be a square matrix; its shape is {A.shape}")
    if not np.all(np.isfinite(A)):
        raise ValueError("A contains non-finite entries (NaN or inf)")
    eigs = np.linalg.eigvals(A).astype(complex)
    out = {"eigenvalues": eigs, "eig_real": eigs.real.copy(), "eig_imag": eigs.imag.copy()}
    out.update(damping(eigs))
    out["label"] = classify(eigs)
    return out


def _normalised_vectors(vecs: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Divide rows by ``scale`` and every column by its largest component, so the
    dominant component is exactly 1 + 0j."""
    z = vecs / scale[:, None]
    idx = np.argmax(np.abs(z), axis=0)
    piv = z[idx, np.arange(z.shape[1])]
    return z / piv[None, :]


def damp_table(A, state_names: Sequence[str] | None = None,
               state_scale: Sequence[float] | None = None) -> pd.DataFrame:
    """A table like python-control's ``damp`` print, for the report.

    Parameters
    ----------
    A : (n, n) array_like (or 2-D DataArray with dims state, state_in).
    state_names : n names (default: the DataArray's ``state`` coordinate, else x0..).
    state_scale : optional n characteristic magnitudes for the dominant state
        (default: the balancing scale of A, see the module docstring).

    Returns
    -------
    DataFrame, one row per eigenvalue in ascending ``frequency`` order, columns
    ``eigenvalue`` (complex, rad s-1), ``damping`` (1), ``frequency`` (rad s-1),
    ``period`` (s), ``t_double_half`` (s), ``label``, ``dominant_state``.
    Unlike control's print, ``damping`` of an unstable real root is -1 (control
    prints 1 for every real root but returns -1).
    """
    if isinstance(A, xr.DataArray):
        if state_names is None and "state" in A.coords:
            state_names = [str(s) for s in A["state"].values]
        A = A.transpose(*STATE_DIMS).values if set(STATE_DIMS) <= set(A.dims) else A.values
    A = np.asarray(A, dtype=float)
    n = A.shape[0]
    eig_table(A)  # validates shape and finiteness
    if state_names is None:
        state_names = [f"x{i}" for i in range(n)]
    if len(state_names) != n:
        raise ValueError(f"state_names has {len(state_names)} names but A is {n}x{n}")
    eigs, vecs = np.linalg.eig(A)
    scale = (np.asarray(state_scale, dtype=float) if state_scale is not None
             else _balance_scale(A))
    dom = np.argmax(np.abs(_normalised_vectors(vecs, scale)), axis=0)
    d = damping(eigs)
    order = _canonical_order(eigs)
    names = physical_names(eigs, [state_names[j] for j in dom], conjugate_partners(eigs), _neutral_tol(eigs))
    df = pd.DataFrame({
        "eigenvalue": eigs[order],
        "damping": d["zeta"][order],
        "frequency": d["wn"][order],
        "period": d["period"][order],
        "t_double_half": d["t_double_half"][order],
        "label": classify(eigs)[order],
        "dominant_state": [state_names[j] for j in dom[order]],
        "mode_name": names[order],
    })
    df.attrs["units"] = {"eigenvalue": "rad s-1", "damping": "1", "frequency": "rad s-1",
                         "period": "s", "t_double_half": "s"}
    return df


def _balance_scale(A: np.ndarray) -> np.ndarray:
    """Diagonal scale d with D^-1 A D balanced (scipy.linalg.matrix_balance, no permutation)."""
    import scipy.linalg   # here: the gain schedule and the stability verdict need no scipy.linalg

    with np.errstate(invalid="ignore"):   # scipy casts an unused permutation array
        _, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    return np.asarray(scale, dtype=float)


def _sweep_values(A: xr.DataArray, sweep: str | None) -> tuple[np.ndarray, str]:
    if sweep is None:
        return np.array([0.0]), ""
    if sweep in A.coords:
        vals = np.asarray(A[sweep].values)
        units = str(A[sweep].attrs.get("units", ""))
    else:
        vals = np.arange(A.sizes[sweep])
        units = ""
    return vals, units


def _positions(vals: np.ndarray) -> np.ndarray | None:
    try:
        p = np.asarray(vals, dtype=float)
    except (TypeError, ValueError):
        return None
    return p if np.all(np.isfinite(p)) else None


def sweep_eigs(A: xr.DataArray, valid=None):
    """Shared front end of the modal and closed-loop analyses.

    Returns (sweep, values, units, valid (N,), mats (N, n, n)) after checking
    shapes and that every valid point is finite (ValueError naming the point)."""
    sweep = sweep_dim(A)
    _check_square(A)
    dims = (sweep, *STATE_DIMS) if sweep else STATE_DIMS
    mats = np.asarray(A.transpose(*dims).values, dtype=float)
    if sweep is None:
        mats = mats[None]
    vals, units = _sweep_values(A, sweep)
    ok = _check_valid(valid, A, sweep)
    for k in range(mats.shape[0]):
        if ok[k] and not np.all(np.isfinite(mats[k])):
            bad = np.argwhere(~np.isfinite(mats[k]))
            names = [str(x) for x in A["state"].values] if "state" in A.coords else None
            where = ", ".join(f"[{names[i]},{names[j]}]" if names else f"[{i},{j}]"
                              for i, j in bad[:4])
            raise ValueError(f"A at {point_label(sweep, vals[k], units)} has non-finite entries "
                             f"at {where}{' ...' if len(bad) > 4 else ''}; mark the point "
                             f"valid=False (trim failed) or fix the linearisation")
    return sweep, vals, units, ok, mats


def tracked_eigs(mats: np.ndarray, ok: np.ndarray, positions=None, with_vectors=False):
    """Eigenvalues (and right eigenvectors) of every valid matrix, branch-ordered.

    mats : (N, n, n); ok : (N,) bool.  Returns eigs (N, n) complex (NaN rows for
    skipped points) and, if asked, vecs (N, n, n) complex with column i the
    eigenvector of branch i."""
    N, n, _ = mats.shape
    eigs = np.full((N, n), np.nan + 0j)
    vecs = np.full((N, n, n), np.nan + 0j)
    for k in range(N):
        if ok[k]:
            w, v = np.linalg.eig(mats[k])
            eigs[k], vecs[k] = w, v
    order = track_branches(eigs, positions)
    idx = np.arange(N)[:, None]
    eigs = eigs[idx, order]
    vecs = np.take_along_axis(vecs, order[:, None, :], axis=2)
    return (eigs, vecs) if with_vectors else eigs


def _var(data, dims, units, long_name, **extra):
    attrs = {"units": units, "long_name": long_name}
    attrs.update(extra)
    return xr.Variable(dims, data, attrs=attrs)


def mode_variables(eigs: np.ndarray, sweep_dims: tuple, prefix: str = "", what: str = "") -> dict:
    """The per-mode variables shared by modes.nc and lqr.nc (eig parts, wn, zeta, ...)."""
    d = damping(eigs)
    dims = (*sweep_dims, "mode")
    p, w = prefix, what
    return {
        f"{p}eig_real": _var(eigs.real, dims, "rad s-1", f"{w}eigenvalue real part"),
        f"{p}eig_imag": _var(eigs.imag, dims, "rad s-1", f"{w}eigenvalue imaginary part"),
        f"{p}wn": _var(d["wn"], dims, "rad s-1", f"{w}natural frequency |lambda|"),
        f"{p}zeta": _var(d["zeta"], dims, "1",
                         f"{w}damping ratio -Re(lambda)/|lambda| (+1/-1 real stable/unstable, NaN for 0)"),
    }


def modal_analysis(A: xr.DataArray, valid: xr.DataArray | None = None,
                   state_scale: Mapping[str, float] | Sequence[float] | None = None, hover=None) -> xr.Dataset:
    """Eigenvalues, eigenvectors and tracked modes of a swept state matrix.

    Parameters
    ----------
    A : DataArray, dims (sweep, "state", "state_in") -- or just ("state",
        "state_in") for one matrix -- with time in s.
    valid : optional bool DataArray over the sweep; False marks a point that was
        not linearised (its A may be NaN).  Such points are carried as NaN
        and listed in the ``skipped_points`` attribute.
    state_scale : optional characteristic magnitude of each state (mapping
        state -> value or a sequence in state order, in each state's unit) to
        normalise eigenvector components; default: balancing scale (module doc).
    hover : optional (N,) bool, the points that are hovers (mode names: no phugoid there;
        ``mode_names.hover_points`` derives it from a trim state).

    Returns
    -------
    Dataset over (sweep, mode): eig_real, eig_imag (rad s-1), wn (rad s-1),
    zeta (1), period (s), t_double_half (s), label, dominant_state,
    conjugate_of; over (sweep, state, mode): eigvec_real, eigvec_imag
    (scaled eigenvectors, dominant component 1); over sweep: valid, singular,
    rank; over state: state_scale.  Attributes: skipped_points (JSON list of
    sweep values), sweep_dim, tracking.

    Raises
    ------
    ValueError if A is malformed or a valid point has non-finite entries (the
    message names the point).
    """
    sweep, vals, units, ok, mats = sweep_eigs(A, valid)
    N, n, _ = mats.shape
    states = ([str(x) for x in A["state"].values] if "state" in A.coords
              else [f"x{i}" for i in range(n)])
    scale = _state_scale(state_scale, states, mats, ok)

    eigs, vecs = tracked_eigs(mats, ok, _positions(vals), with_vectors=True)

    z = np.full((N, n, n), np.nan + 0j)
    dominant = np.full((N, n), SKIPPED, dtype=object)
    labels = np.full((N, n), SKIPPED, dtype=object)
    names = np.full((N, n), SKIPPED, dtype=object)
    partner = np.full((N, n), -1, dtype=int)
    singular = np.zeros(N, dtype=bool)
    rank = np.full(N, -1, dtype=int)
    for k in range(N):
        if not ok[k]:
            continue
        z[k] = _normalised_vectors(vecs[k], scale)
        dominant[k] = [states[j] for j in np.argmax(np.abs(z[k]), axis=0)]
        labels[k] = classify(eigs[k])
        partner[k] = conjugate_partners(eigs[k])
        names[k] = physical_names(eigs[k], dominant[k], partner[k], _neutral_tol(eigs[k]),
                                  hover=bool(np.atleast_1d(hover)[k]) if hover is not None else False)
        rank[k] = int(np.linalg.matrix_rank(mats[k]))
        singular[k] = rank[k] < n

    sd = (sweep,) if sweep else ("_point",)
    d = damping(eigs)
    dims = (*sd, "mode")
    data = mode_variables(eigs, sd)
    data.update({
        "period": _var(d["period"], dims, "s", "period 2 pi/|Im(lambda)| (inf for a real root)"),
        "t_double_half": _var(d["t_double_half"], dims, "s",
                              "ln 2/Re(lambda): >0 time to double, <0 minus time to half, inf for Re=0"),
        "label": _var(labels.astype(str), dims, "1", "mode type (" + ", ".join(LABELS) + "; skipped)"),
        "dominant_state": _var(dominant.astype(str), dims, "1",
                               "state with the largest scaled eigenvector component |v_j|/state_scale_j"),
        "mode_name": _var(names.astype(str), dims, "1", "physical mode name (vtolstudy.linear.mode_names: "
                          "short period, phugoid, heave, pitch, ... from frequency separation and dominant state)"),
        "conjugate_of": _var(partner, dims, "1", "mode index of the complex-conjugate partner (-1 if real)"),
        "eigvec_real": _var(z.real, (*sd, "state", "mode"), "1",
                            "real part of the scaled eigenvector v_j/state_scale_j (dominant component 1)"),
        "eigvec_imag": _var(z.imag, (*sd, "state", "mode"), "1",
                            "imaginary part of the scaled eigenvector v_j/state_scale_j"),
        "state_scale": _var(scale, ("state",), "unit of each state",
                            "characteristic magnitude dividing each eigenvector component"),
        "valid": _var(ok, sd, "1", "point was linearised (False: skipped, carried as NaN)"),
        "singular": _var(singular, sd, "1",
                         "A is singular (a zero eigenvalue, e.g. from a kinematic state such as altitude)"),
        "rank": _var(rank, sd, "1", "numerical rank of A (-1 for a skipped point)"),
    })
    coords = {"mode": _var(np.arange(n), ("mode",), "1", "tracked mode (branch) index"),
              "state": _var(np.array(states, dtype=object).astype(str), ("state",), "1", "state name")}
    if sweep:
        cattrs = dict(A[sweep].attrs) if sweep in A.coords else {}
        cattrs.setdefault("units", units or "1")
        cattrs.setdefault("long_name", sweep)
        coords[sweep] = xr.Variable((sweep,), vals, attrs=cattrs)
    skipped = [float(v) if np.issubdtype(np.asarray(vals).dtype, np.number) else str(v)
               for v, good in zip(vals, ok) if not good] if sweep else []
    ds = xr.Dataset(data, coords=coords)
    if sweep is None:
        ds = ds.isel(_point=0)
    ds.attrs.update({
        "sweep_dim": sweep or "",
        "skipped_points": json.dumps(skipped),
        "n_skipped": len(skipped),
        "tracking": "linear_sum_assignment on |lambda_k+1 - linear prediction|, conjugate pairs kept",
        "dominant_state_scale": ("balancing of A (scipy.linalg.matrix_balance), geometric mean over "
                                 "valid points" if state_scale is None else "given state_scale"),
    })
    return ds


def _state_scale(state_scale, states, mats, ok) -> np.ndarray:
    n = len(states)
    if state_scale is None:
        logs = [np.log(_balance_scale(mats[k])) for k in range(mats.shape[0]) if ok[k]]
        return np.exp(np.mean(logs, axis=0)) if logs else np.ones(n)
    if isinstance(state_scale, Mapping):
        unknown = sorted(set(map(str, state_scale)) - set(states))
        missing = [s for s in states if s not in state_scale]
        if unknown or missing:
            raise ValueError(f"state_scale must name every state {states} exactly; "
                             f"unknown {unknown}, missing {missing}")
        scale = np.array([float(state_scale[s]) for s in states])
    else:
        scale = np.asarray(state_scale, dtype=float)
        if scale.shape != (n,):
            raise ValueError(f"state_scale must have {n} entries (states {states}); it has {scale.shape}")
    if not np.all(np.isfinite(scale) & (scale > 0)):
        raise ValueError(f"state_scale must be finite and > 0; got {scale.tolist()}")
    return scale
