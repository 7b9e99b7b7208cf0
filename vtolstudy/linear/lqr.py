"""LQR design over a sweep (weights, gains, closed loops); scheduling in vtolstudy.linear.schedule.

Pure functions: arrays / xarray objects / small dataclasses in and out.

Conventions: ``x' = A x + B u`` (time in s), state feedback ``u = -K x`` with
``K = R^-1 B^T P`` minimising ``J = int (x^T Q x + u^T R u) dt`` (Vertigo paper
001 sec. 8.0: the same Q and R at every design point).  ``K`` has shape
(n_input, n_state) and the unit of each input per unit of each state.
Swept data follow vtolstudy.linear.modes: ``A`` (sweep, state, state_in),
``B`` (sweep, state, input).

Config form of a weight block (``weights_from_spec``; weights in
1/(unit of the state or input)^2, e.g. Bryson's rule 1/max_excursion^2)::

    lqr:
      Q_diag: {u: 1.0, w: 1.0, q: 4.0, theta: 100.0, z: 1.0e-4}   # every state of linear.nc, or a list in its order
      R_diag: {delta_x: 0.04, delta_m: 4.0}                       # every input
      # or full matrices:  Q: {order: [u, w, q, theta, z], matrix: [[...], ...]}
      design_points: [1.0, 3.0, 5.0]     # optional sweep values on the linear.nc grid (default: all valid points)
      source: assumed                    # paper | assumed | identified | external
      note: "..."

"""
from __future__ import annotations

import json
from typing import Mapping, Sequence

import numpy as np
import xarray as xr

from vtolstudy.linear import modes as _modes
from vtolstudy.linear.modes import STAB_RTOL, _stab_lim, is_stable, stability_class


SOURCES = ("paper", "assumed", "identified", "external")
SPEC_KEYS = ("Q_diag", "Q", "R_diag", "R", "design_points", "source", "ref", "note")

#: relative tolerances of the weight and stabilisability checks
SYM_RTOL = 1e-10
DEF_RTOL = 1e-12
PBH_RTOL = 1e-10
RICCATI_RTOL = 1e-6


def _mat(M, name: str, shape: tuple[int, int]) -> np.ndarray:
    try:
        M = np.asarray(M, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a numeric matrix") from None
    if M.ndim == 1 and M.size == 1 and shape == (1, 1):
        M = M.reshape(1, 1)
    if M.shape != shape:
        raise ValueError(f"{name} must have shape {shape}; it has shape {M.shape}")
    if not np.all(np.isfinite(M)):
        raise ValueError(f"{name} has non-finite entries")
    return M


def check_weights(Q, R, state_names: Sequence[str], input_names: Sequence[str]):
    """Check LQR weights; return them as float arrays (Q (n, n), R (m, m)).

    Q must be symmetric positive semidefinite, R symmetric positive definite,
    with n = len(state_names), m = len(input_names).  Raises ValueError naming
    the matrix, the entry or the eigen-direction that is wrong."""
    states, inputs = [str(s) for s in state_names], [str(s) for s in input_names]
    n, m = len(states), len(inputs)
    Q = _mat(Q, "Q", (n, n))
    R = _mat(R, "R", (m, m))
    for M, name, names, definite in ((Q, "Q", states, False), (R, "R", inputs, True)):
        scale = max(np.max(np.abs(M)), np.finfo(float).tiny)
        asym = np.abs(M - M.T)
        if np.max(asym) > SYM_RTOL * scale:
            i, j = np.unravel_index(np.argmax(asym), asym.shape)
            raise ValueError(f"{name} is not symmetric: {name}[{names[i]},{names[j]}]={M[i, j]:g} but "
                             f"{name}[{names[j]},{names[i]}]={M[j, i]:g}")
        w, v = np.linalg.eigh(0.5 * (M + M.T))
        k = int(np.argmin(w))
        along = names[int(np.argmax(np.abs(v[:, k])))]
        if definite and w[k] <= DEF_RTOL * scale:
            raise ValueError(f"{name} is not positive definite: smallest eigenvalue {w[k]:g} "
                             f"(direction mostly along '{along}'); every input needs a weight > 0")
        if not definite and w[k] < -DEF_RTOL * scale:
            raise ValueError(f"{name} is not positive semidefinite: smallest eigenvalue {w[k]:g} "
                             f"(direction mostly along '{along}')")
    return 0.5 * (Q + Q.T), 0.5 * (R + R.T)


def _weight_matrix(spec: Mapping, key: str, names: list[str], what: str, where: str) -> np.ndarray:
    diag_key, full_key = f"{key}_diag", key
    has_diag, has_full = diag_key in spec, full_key in spec
    if has_diag == has_full:
        raise ValueError(f"{where} must give exactly one of '{diag_key}' or '{full_key}'")
    n = len(names)
    if has_diag:
        d = spec[diag_key]
        if isinstance(d, Mapping):
            unknown = sorted(set(map(str, d)) - set(names))
            missing = [s for s in names if s not in d]
            if unknown:
                raise ValueError(f"{where}.{diag_key} names {what}(s) {unknown} that linear.nc does not "
                                 f"have (its {what}s: {', '.join(names)})")
            if missing:
                raise ValueError(f"{where}.{diag_key} misses {what}(s) {missing} "
                                 f"(give every one of: {', '.join(names)})")
            vals = [d[s] for s in names]
        elif isinstance(d, (list, tuple)):
            if len(d) != n:
                raise ValueError(f"{where}.{diag_key} has {len(d)} entries but linear.nc has {n} {what}s "
                                 f"(in this order: {', '.join(names)})")
            vals = list(d)
        else:
            raise ValueError(f"{where}.{diag_key} must be a mapping {what} -> weight or a list")
        try:
            vals = np.array(vals, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{where}.{diag_key} entries must be numbers") from None
        return np.diag(vals)
    full = spec[full_key]
    if not isinstance(full, Mapping) or set(full) != {"order", "matrix"}:
        raise ValueError(f"{where}.{full_key} must be a mapping with exactly the keys 'order' "
                         f"(the {what} names of the rows) and 'matrix' (a list of rows)")
    order = [str(s) for s in full["order"]]
    if sorted(order) != sorted(names) or len(set(order)) != len(order):
        raise ValueError(f"{where}.{full_key}.order must list each {what} of linear.nc once "
                         f"({', '.join(names)}); it lists {order}")
    M = _mat(full["matrix"], f"{where}.{full_key}.matrix", (n, n))
    perm = [order.index(s) for s in names]
    return M[np.ix_(perm, perm)]


def weights_from_spec(spec: Mapping, state_names: Sequence[str], input_names: Sequence[str],
                      where: str = "lqr"):
    """Build and check (Q, R) from a config block (see the module's config form).

    ``spec`` keys: exactly one of ``Q_diag`` (mapping state -> weight, or a list
    in linear.nc state order) or ``Q`` ({order: [states], matrix: [[...]]});
    likewise ``R_diag`` / ``R`` over inputs; optional ``design_points`` (list of
    sweep values), ``source`` (paper|assumed|identified|external), ``ref``,
    ``note``.  Weights are in 1/(unit of the state or input)^2.  ``where`` names
    the block in messages (e.g. "vertigo.lqr").
    Returns (Q (n, n), R (m, m)) float arrays."""
    if not isinstance(spec, Mapping):
        raise ValueError(f"{where} must be a mapping with keys {', '.join(SPEC_KEYS)}")
    unknown = sorted(set(map(str, spec)) - set(SPEC_KEYS))
    if unknown:
        raise ValueError(f"{where} has unknown key(s) {unknown} (allowed: {', '.join(SPEC_KEYS)})")
    if "source" in spec and spec["source"] not in SOURCES:
        raise ValueError(f"{where}.source is '{spec['source']}'; allowed: {', '.join(SOURCES)}")
    states, inputs = [str(s) for s in state_names], [str(s) for s in input_names]
    Q = _weight_matrix(spec, "Q", states, "state", where)
    R = _weight_matrix(spec, "R", inputs, "input", where)
    try:
        return check_weights(Q, R, states, inputs)
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None


def uncontrollable_modes(A, B) -> list[tuple[complex, int, int]]:
    """Eigenvalues with Re >= 0 that fail the PBH rank test rank [A - lambda I, B] = n.

    Returns a list of (eigenvalue, rank, dominant state index); empty when
    (A, B) is stabilisable."""
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    n = A.shape[0]
    w, v = np.linalg.eig(A)
    lim = STAB_RTOL * max(1.0, float(np.max(np.abs(w))) if w.size else 1.0)
    bad = []
    for i, lam in enumerate(w):
        if lam.real < -lim or (lam.imag < 0 and np.any(np.isclose(w, np.conj(lam)))):
            continue   # stable, or the conjugate of one already tested
        M = np.hstack([A - lam * np.eye(n), B.astype(complex)])
        s = np.linalg.svd(M, compute_uv=False)
        r = int(np.sum(s > PBH_RTOL * max(s[0], 1.0)))
        if r < n:
            bad.append((complex(lam), r, int(np.argmax(np.abs(v[:, i])))))
    return bad


def care_lqr(A, B, Q, R):
    """(K, P, closed-loop eigenvalues) of the LQR problem by scipy's CARE solver: the three calls
    python-control's ``control.lqr(A, B, Q, R, method="scipy")`` makes (python-control 0.10,
    ``control.mateqn.care``: ``solve_continuous_are``, ``K = solve(R, B^T P)``, ``eig(A - B K)``),
    so the numbers are the same to the bit (tests/linear/test_lqr.py compares them), without
    python-control's 1.8 s import in every LQR job. A (n, n), B (n, m), Q (n, n), R (m, m)."""
    from scipy.linalg import solve_continuous_are

    P = solve_continuous_are(A, B, Q, R)
    K = np.linalg.solve(R, B.T @ P)
    E, _ = np.linalg.eig(A - B @ K)
    return K, P, E


def lqr_gain(A, B, Q, R, point: str = "the design point", state_names: Sequence[str] | None = None):
    """LQR gain of one linear model: scipy's CARE solver as python-control's ``lqr`` calls it
    (:func:`care_lqr`).

    Parameters
    ----------
    A : (n, n), B : (n, m), Q : (n, n) PSD, R : (m, m) PD.
    point : name of the point used in error messages (e.g. "V=3.1 m s-1").

    Returns
    -------
    K : (m, n) gain of u = -K x;  P : (n, n) Riccati solution;
    cl_eigs : (n,) complex closed-loop eigenvalues of A - B K (rad s-1).

    Raises ValueError naming the point when (A, B) is not stabilisable (PBH test
    on eigenvalues with Re >= 0) or the Riccati solve fails (error, residual, or
    an unstable closed loop).  A neutral mode that Q does not weight (e.g. an
    unweighted altitude) stays neutral: scipy then returns the non-stabilising
    solution, which is accepted, and the closed loop is reported not stable."""
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    n = A.shape[0]
    if A.shape != (n, n) or B.ndim != 2 or B.shape[0] != n:
        raise ValueError(f"at {point}: A must be (n, n) and B (n, m); shapes are {A.shape}, {B.shape}")
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ValueError(f"at {point}: A or B has non-finite entries")
    names = [str(s) for s in state_names] if state_names is not None else [f"x{i}" for i in range(n)]
    try:
        Q, R = check_weights(Q, R, names, [f"u{i}" for i in range(B.shape[1])])
    except ValueError as e:
        raise ValueError(f"at {point}: {e}") from None
    bad = uncontrollable_modes(A, B)
    if bad:
        lam, r, j = bad[0]
        raise ValueError(f"(A, B) is not stabilisable at {point}: the mode lambda={lam.real:.4g}"
                         f"{lam.imag:+.4g}j rad s-1 (mostly state '{names[j]}') has Re >= 0 and no input "
                         f"reaches it (PBH rank {r} < {n})")
    try:
        K, P, E = care_lqr(A, B, Q, R)
    except Exception as e:  # scipy LinAlgError / ValueError from the CARE solver
        raise ValueError(f"Riccati solve failed at {point}: {e}; a mode on the imaginary axis "
                         f"that Q does not weight has no stabilising solution") from None
    K, P = np.asarray(K, dtype=float), np.asarray(P, dtype=float)
    Rinv_BtP = np.linalg.solve(R, B.T @ P)
    resid = A.T @ P + P @ A - P @ B @ Rinv_BtP + Q
    size = max(np.linalg.norm(A.T @ P) * 2, np.linalg.norm(Q), np.linalg.norm(P @ B @ Rinv_BtP), 1e-300)
    if not (np.all(np.isfinite(P)) and np.linalg.norm(resid) <= RICCATI_RTOL * size):
        raise ValueError(f"Riccati solve failed at {point}: relative residual "
                         f"{np.linalg.norm(resid) / size:.3g}")
    E = np.asarray(E, dtype=complex)
    if np.max(E.real) > _stab_lim(E):
        i = int(np.argmax(E.real))
        raise ValueError(f"Riccati solve failed at {point}: closed-loop eigenvalue "
                         f"{E[i].real:.4g}{E[i].imag:+.4g}j rad s-1 is unstable")
    return K, P, E


def _design_indices(vals: np.ndarray, units: str, sweep: str, ok: np.ndarray, points) -> np.ndarray:
    if points is None:
        return np.arange(vals.size)
    try:
        req = np.atleast_1d(np.asarray(points, dtype=float))
    except (TypeError, ValueError):
        raise ValueError("design_points must be a list of numbers (values of the sweep coordinate)") from None
    grid = np.asarray(vals, dtype=float)
    span = float(np.max(np.abs(grid))) if grid.size else 1.0
    idx = []
    for p in req:
        d = np.abs(grid - p)
        k = int(np.argmin(d))
        if d[k] > 1e-9 * max(1.0, span):
            near = np.sort(grid[np.argsort(d)[:2]])
            raise ValueError(f"design point {_modes.point_label(sweep, p, units)} is not on the linear.nc grid "
                             f"(nearest: {', '.join(f'{x:g}' for x in near)})")
        if not ok[k]:
            raise ValueError(f"design point {_modes.point_label(sweep, p, units)} was not linearised "
                             f"(valid=False in linear.nc)")
        idx.append(k)
    idx = np.array(sorted(set(idx)))
    return idx


def _as_B(linear: xr.Dataset, sweep: str | None) -> np.ndarray:
    B = linear["B"]
    if "state" not in B.dims or "input" not in B.dims:
        raise ValueError(f"B must have dims (sweep, 'state', 'input'); it has {B.dims}")
    dims = (sweep, "state", "input") if sweep else ("state", "input")
    extra = set(B.dims) - set(dims)
    if extra:
        raise ValueError(f"B has dims {sorted(extra)} that A does not")
    if "state" in B.coords and "state" in linear["A"].coords and not np.array_equal(
            B["state"].values, linear["A"]["state"].values):
        raise ValueError("A and B have different 'state' coordinates")
    out = np.asarray(B.transpose(*dims).values, dtype=float)
    return out if sweep else out[None]


def lqr_sweep(linear: xr.Dataset, Q, R, points: Sequence[float] | None = None) -> xr.Dataset:
    """LQR gains and closed-loop modes at every design point of a linear sweep.

    Parameters
    ----------
    linear : Dataset with A (sweep, state, state_in), B (sweep, state, input) and
        optionally valid (sweep), x_trim (sweep, state), u_trim (sweep, input).
    Q : (n, n) PSD, R : (m, m) PD in linear's state / input order.
    points : sweep values to design at (each on the grid and valid); default
        every point, skipping (NaN, listed in ``skipped_points``) the invalid ones.

    Returns
    -------
    Dataset over the design points: K (sweep, input, state), P (sweep, state,
    state_in), Q (state, state_in), R (input, input_in), cl_eig_real,
    cl_eig_imag, cl_wn, cl_zeta (sweep, mode; tracked branches), cl_max_real,
    cl_min_zeta, cl_stable, valid (sweep), scalars cl_zeta_min and
    cl_all_stable, and x_trim / u_trim when linear has them.
    """
    A = linear["A"]
    sweep, vals, units, ok, mats = _modes.sweep_eigs(A, linear.get("valid"))
    Bs = _as_B(linear, sweep)
    states = [str(s) for s in A["state"].values] if "state" in A.coords else [f"x{i}" for i in range(mats.shape[1])]
    inputs = ([str(s) for s in linear["B"]["input"].values] if "input" in linear["B"].coords
              else [f"u{i}" for i in range(Bs.shape[2])])
    Q, R = check_weights(Q, R, states, inputs)
    for k in range(Bs.shape[0]):
        if ok[k] and not np.all(np.isfinite(Bs[k])):
            raise ValueError(f"B at {_modes.point_label(sweep, vals[k], units)} has non-finite entries; "
                             f"mark the point valid=False or fix the linearisation")
    idx = _design_indices(vals, units, sweep or "", ok, points) if sweep else np.array([0])
    n, m = len(states), len(inputs)
    N = idx.size
    K = np.full((N, m, n), np.nan)
    P = np.full((N, n, n), np.nan)
    Acl = np.full((N, n, n), np.nan)
    dok = ok[idx]
    for a, k in enumerate(idx):
        if not ok[k]:
            continue
        K[a], P[a], _ = lqr_gain(mats[k], Bs[k], Q, R, _modes.point_label(sweep, vals[k], units), states)
        Acl[a] = mats[k] - Bs[k] @ K[a]
    dvals = vals[idx]
    eigs = _modes.tracked_eigs(Acl, dok, _modes._positions(dvals))
    d = _modes.damping(eigs)
    with np.errstate(invalid="ignore"):
        max_real = np.where(dok, np.max(eigs.real, axis=1), np.nan)
        min_zeta = np.where(dok, np.nanmin(np.where(np.isnan(d["zeta"]), np.inf, d["zeta"]), axis=1), np.nan)
    stable = np.array([bool(dok[a]) and is_stable(eigs[a]) for a in range(N)], dtype=bool)
    klass = np.array([stability_class(eigs[a]) if dok[a] else "skipped" for a in range(N)], dtype=str)

    sd = (sweep,) if sweep else ("_point",)
    v = _modes._var
    data = {
        "K": v(K, (*sd, "input", "state"), "unit of input per unit of state",
               "LQR state-feedback gain, u = -K x"),
        "P": v(P, (*sd, "state", "state_in"), "mixed", "solution of the algebraic Riccati equation"),
        "Q": v(Q, ("state", "state_in"), "1/(unit of state)^2", "LQR state weight"),
        "R": v(R, ("input", "input_in"), "1/(unit of input)^2", "LQR input weight"),
        "cl_max_real": v(max_real, sd, "rad s-1", "largest closed-loop eigenvalue real part"),
        "cl_min_zeta": v(min_zeta, sd, "1", "smallest closed-loop damping ratio (zero eigenvalues excluded)"),
        "cl_stable": v(stable, sd, "1", "closed loop A - B K is asymptotically stable (all Re < 0)"),
        "cl_stability": v(klass, sd, "1", "closed loop stable | neutral (a root on the imaginary axis within "
                          "the tolerance, none right of it, e.g. an unweighted integrator) | unstable"),
        "valid": v(dok, sd, "1", "point was designed (False: not linearised, carried as NaN)"),
    }
    data.update(_modes.mode_variables(eigs, sd, prefix="cl_", what="closed-loop "))
    zmin = float(np.nanmin(min_zeta)) if np.any(dok) else np.nan
    all_stable = bool(np.all(stable[dok])) and bool(np.any(dok))
    data["cl_zeta_min"] = v(zmin, (), "1", "smallest closed-loop damping ratio over all design points")
    data["cl_all_stable"] = v(all_stable, (), "1", "every designed closed loop is stable")
    for name, dim2 in (("x_trim", "state"), ("u_trim", "input")):
        if name in linear:
            tr = linear[name].transpose(*((sweep, dim2) if sweep else (dim2,)))
            arr = np.asarray(tr.values, dtype=float)
            arr = arr[idx] if sweep else arr[None]
            attrs = dict(linear[name].attrs)
            attrs.setdefault("units", "unit of each " + dim2)
            attrs.setdefault("long_name", f"trim {dim2} at the design point")
            data[name] = xr.Variable((*sd, dim2), arr, attrs=attrs)

    coords = {
        "state": v(np.array(states), ("state",), "1", "state name"),
        "state_in": v(np.array(states), ("state_in",), "1", "state name (column)"),
        "input": v(np.array(inputs), ("input",), "1", "input name"),
        "input_in": v(np.array(inputs), ("input_in",), "1", "input name (column)"),
        "mode": v(np.arange(n), ("mode",), "1", "tracked closed-loop mode (branch) index"),
    }
    if sweep:
        cattrs = dict(A[sweep].attrs) if sweep in A.coords else {}
        cattrs.setdefault("units", units or "1")
        cattrs.setdefault("long_name", sweep)
        coords[sweep] = xr.Variable((sweep,), dvals, attrs=cattrs)
    ds = xr.Dataset(data, coords=coords)
    if not sweep:
        ds = ds.isel(_point=0)
    skipped = [float(f"{x:.12g}") for x, good in zip(dvals, dok) if not good] if sweep else []
    ds.attrs.update({
        "sweep_dim": sweep or "",
        "skipped_points": json.dumps(skipped),
        "n_skipped": len(skipped),
        "cl_zeta_min": zmin,
        "cl_all_stable": int(all_stable),
        "control_law": "u = u_trim - K (x - x_trim), K = R^-1 B^T P (control.lqr, method=scipy)",
    })
    return ds


