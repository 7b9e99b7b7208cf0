"""Linear longitudinal vehicles from dimensional stability derivatives or from A, B matrices.

Pure functions: pandas DataFrames / dicts / numbers in, ``xr.Dataset`` out, in the
project's linear-model form (docs/architecture.md): ``A`` over (sweep, ``state``,
``state_in``) and, when the vehicle has controls, ``B`` over (sweep, ``state``,
``input``), for ``dx/dt = A x + B u`` with time in s.

Derivatives form (the ducted-fan paper's Table 2 and its equation A dX/dt = B X)
-------------------------------------------------------------------------------
States X = [u, w, q, theta] (m s-1, m s-1, rad s-1, rad), small disturbances
about a trim state (u*, w*, q* = 0, theta*).  A derivative table has columns
``force`` (Fx | Fz | My), ``variable`` and ``value`` (SI: N s m-1, N s rad-1,
N s, N m s rad-1, ...); an optional ``unit`` column is carried along.  The nine
state derivatives (force x {u, w, q}) are required exactly once each; any other
``variable`` is a control input, with all three forces given exactly once
(explicit zeros allowed).  The standard small-disturbance equations (Etkin &
Reid, *Dynamics of Flight: Stability and Control*; body axes, wings level) are::

    m du/dt      = X_u u + X_w w + (X_q - m w*) q - m g cos(theta*) theta + X_c c
    m dw/dt      = Z_u u + Z_w w + (Z_q + m u*) q - m g sin(theta*) theta + Z_c c
    I_y dq/dt    = M_u u + M_w w + M_q q                                 + M_c c
    dtheta/dt    = q

i.e. ``M_paper dX/dt = B_paper X + G c`` with ``M_paper = diag(m, m, I_y, 1)``,
and ``A = inv(M_paper) B_paper``, ``B = inv(M_paper) G``.  (The paper prints the
m w*, m u* terms in the theta column and +m g sin(theta*); both are errata, see
data/published/errata_ducted.csv.)

Matrices form
-------------
Columns ``matrix`` (A | B), ``row``, ``col``, ``value``: every (row, col) of A
exactly once (rows = columns = the states, in order of first appearance), and
optionally B with every (state, input) exactly once.
"""
from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr

STATES = ("u", "w", "q", "theta")
STATE_UNITS = ("m s-1", "m s-1", "rad s-1", "rad")
FORCES = ("Fx", "Fz", "My")
STATE_VARS = ("u", "w", "q")
KINDS = ("derivatives", "matrices")


def _req_columns(df: pd.DataFrame, cols: Sequence[str], what: str) -> None:
    missing = [c for c in cols if c not in df.columns]
    if missing:
        raise ValueError(f"{what}: missing column(s) {missing}; required: {list(cols)}")


def derivatives_from_table(df: pd.DataFrame, what: str = "derivative table") -> tuple[dict, list[str]]:
    """Parse and check a dimensional-derivative table.

    Returns ({(force, variable): value}, inputs) with ``inputs`` the control
    variables in order of first appearance.  Raises ValueError naming the
    missing, duplicated, unknown or non-numeric derivative."""
    _req_columns(df, ("force", "variable", "value"), what)
    if len(df) == 0:
        raise ValueError(f"{what}: the table is empty; it needs the 9 derivatives {list(FORCES)} x {list(STATE_VARS)}")
    force = df["force"].astype(str).str.strip()
    var = df["variable"].astype(str).str.strip()
    bad_f = sorted(set(force) - set(FORCES))
    if bad_f:
        raise ValueError(f"{what}: unknown force(s) {bad_f}; allowed: {list(FORCES)}")
    if "theta" in set(var):
        raise ValueError(f"{what}: derivatives with respect to 'theta' are not inputs of this form; the theta "
                         f"column is built from mass, g and the trim state (u_trim, w_trim, theta_trim)")
    keys = list(zip(force, var))
    seen, dup = set(), []
    for k in keys:
        if k in seen:
            dup.append(k)
        seen.add(k)
    if dup:
        names = ", ".join(f"d{f}/d{v}" for f, v in sorted(set(dup)))
        raise ValueError(f"{what}: duplicated derivative(s) {names}; give each exactly once")
    values = pd.to_numeric(df["value"], errors="coerce").to_numpy(dtype=float)
    out = {}
    for (f, v), x in zip(keys, values):
        if not np.isfinite(x):
            raise ValueError(f"{what}: derivative d{f}/d{v} is not a finite number")
        out[(f, v)] = float(x)
    missing = [f"d{f}/d{v}" for f in FORCES for v in STATE_VARS if (f, v) not in out]
    inputs = list(dict.fromkeys(v for v in var if v not in STATE_VARS))
    missing += [f"d{f}/d{c}" for c in inputs for f in FORCES if (f, c) not in out]
    if missing:
        raise ValueError(f"{what}: missing derivative(s) {', '.join(missing)}; every force needs its derivative "
                         f"with respect to u, w, q and to every control input listed")
    return out, inputs


def _positive(x: float, name: str, what: str) -> float:
    x = float(x)
    if not (np.isfinite(x) and x > 0):
        raise ValueError(f"{what}: {name} must be a finite number > 0, got {x}")
    return x


def paper_matrices(deriv: Mapping, mass: float, Iy: float, u_trim: float, w_trim: float,
                   theta_trim_deg: float, g: float, inputs: Sequence[str] = (),
                   what: str = "vehicle") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M_paper (4, 4), B_paper (4, 4), G (4, n_inputs)) of the standard small-disturbance
    equations (module docstring) at one trim point.

    deriv : {(force, variable): value} with the nine state derivatives and
    (force, input) for each input; mass (kg), Iy (kg m2), u_trim, w_trim (m s-1),
    theta_trim_deg (degree), g (m s-2)."""
    m = _positive(mass, "mass", what)
    Iy = _positive(Iy, "Iy (pitch inertia)", what)
    g = _positive(g, "g", what)
    th = math.radians(float(theta_trim_deg))
    d = lambda f, v: float(deriv[(f, v)])
    M = np.diag([m, m, Iy, 1.0])
    Bp = np.array([
        [d("Fx", "u"), d("Fx", "w"), d("Fx", "q") - m * w_trim, -m * g * math.cos(th)],
        [d("Fz", "u"), d("Fz", "w"), d("Fz", "q") + m * u_trim, -m * g * math.sin(th)],
        [d("My", "u"), d("My", "w"), d("My", "q"), 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ])
    G = np.array([[d(f, c) for c in inputs] for f in FORCES] + [[0.0] * len(inputs)]).reshape(4, len(inputs))
    return M, Bp, G


def _as_sweep(x, n: int, name: str) -> np.ndarray:
    a = np.atleast_1d(np.asarray(x, dtype=float))
    if a.size == 1:
        return np.full(n, float(a[0]))
    if a.shape != (n,):
        raise ValueError(f"{name} must be a scalar or have one value per sweep point ({n}), got shape {a.shape}")
    return a


def linear_from_derivatives(table: pd.DataFrame, mass: float, Iy: float, u_trim, w_trim, theta_trim_deg,
                            g: float, control: Mapping[str, Mapping[str, Sequence[float]]] | None = None,
                            input_units: Mapping[str, str] | None = None, sweep: str = "theta",
                            what: str = "derivative table", system: Mapping[str, str] | None = None) -> xr.Dataset:
    """Linear model over a pitch sweep from a derivative table.

    Parameters
    ----------
    table : derivative table (module docstring); its derivatives are held over the sweep.
    mass (kg), Iy (kg m2), g (m s-2) : scalars.
    u_trim, w_trim (m s-1), theta_trim_deg (degree) : scalar or 1-D arrays (N,)
        over the sweep; the sweep coordinate is theta_trim_deg.
    control : optional extra control derivatives varying over the sweep,
        {input: {"Fx": (N,), "Fz": (N,), "My": (N,)}} (N or N m per input unit),
        appended after the table's own inputs.
    input_units : optional {input: unit} for the ``input_unit`` coordinate.
    system : the coherent unit system of every number (:func:`unit_system`; default SI:
        {"length": "m", "mass": "kg", "force": "N"}); the states u, w are in length s-1.

    Returns
    -------
    Dataset: A (sweep, state, state_in) in s-1 (per state units), B (sweep,
    state, input) when there are inputs, M_paper (state, state_in), B_paper
    (sweep, state, state_in); coords state, state_in, input, state_unit, input_unit.
    """
    deriv, inputs = derivatives_from_table(table, what)
    th = np.atleast_1d(np.asarray(theta_trim_deg, dtype=float))
    if th.ndim != 1 or not np.all(np.isfinite(th)):
        raise ValueError(f"{what}: theta_trim must be finite (degree)")
    n = th.size
    u = _as_sweep(u_trim, n, "u_trim")
    w = _as_sweep(w_trim, n, "w_trim")
    control = dict(control or {})
    clash = sorted(set(control) & set(inputs))
    if clash:
        raise ValueError(f"{what}: control input(s) {clash} are given both in the table and by the model")
    all_inputs = list(inputs) + list(control)
    A = np.zeros((n, 4, 4))
    Bp_all = np.zeros((n, 4, 4))
    B = np.zeros((n, 4, len(all_inputs)))
    M = None
    for k in range(n):
        M, Bp, G = paper_matrices(deriv, mass, Iy, u[k], w[k], th[k], g, inputs, what)
        Gc = np.zeros((4, len(control)))
        for j, c in enumerate(control):
            for i, f in enumerate(FORCES):
                Gc[i, j] = _as_sweep(control[c][f], n, f"control derivative d{f}/d{c}")[k]
        G = np.hstack([G, Gc])
        Minv = np.linalg.inv(M)
        A[k] = Minv @ Bp
        B[k] = Minv @ G
        Bp_all[k] = Bp
    units = dict(input_units or {})
    sysu = {**SI, **(system or {})}
    L, m_, F = sysu["length"], sysu["mass"], sysu["force"]
    ds = linear_dataset(A, B if all_inputs else None, STATES, all_inputs, th, sweep,
                        state_units=(f"{L} s-1", f"{L} s-1", "rad s-1", "rad"),
                        input_units=[units.get(c, "") for c in all_inputs],
                        extra={"M_paper": (("state", "state_in"), M, f"{m_}, {m_} {L}2, 1 (diagonal)",
                                           "mass matrix of the paper's form M dX/dt = B_paper X"),
                               "B_paper": ((sweep, "state", "state_in"), Bp_all,
                                           f"{F} (rows u, w), {F} {L} (row q) per unit of the column state",
                                           "the paper's B (standard small-disturbance form, errata corrected)")})
    ds.attrs["unit_system"] = f"length {L}, mass {m_}, force {F}, time s, angle rad"
    if "unit" in table.columns:
        ds.attrs["table_units"] = "; ".join(f"d{f}/d{v}: {u}" for f, v, u in zip(
            table["force"].astype(str), table["variable"].astype(str), table["unit"].fillna("").astype(str)))
    return ds


def linear_dataset(A: np.ndarray, B: np.ndarray | None, states: Sequence[str], inputs: Sequence[str],
                   sweep_values: Sequence[float], sweep: str = "theta", sweep_units: str = "degree",
                   state_units: Sequence[str] | None = None, input_units: Sequence[str] | None = None,
                   extra: Mapping | None = None) -> xr.Dataset:
    """Wrap A (N, n, n) and B (N, n, m) as the project's linear-model Dataset."""
    states = [str(s) for s in states]
    inputs = [str(c) for c in inputs]
    coords = {
        sweep: xr.Variable((sweep,), np.asarray(sweep_values, dtype=float),
                           {"units": sweep_units, "long_name": "trim pitch attitude" if sweep == "theta" else sweep}),
        "state": xr.Variable(("state",), np.array(states, dtype=str), {"long_name": "state (row)"}),
        "state_in": xr.Variable(("state_in",), np.array(states, dtype=str), {"long_name": "state (column)"}),
        "state_unit": xr.Variable(("state",), np.array(list(state_units or [""] * len(states)), dtype=str),
                                  {"long_name": "unit of each state"}),
    }
    data = {"A": xr.Variable((sweep, "state", "state_in"), A,
                             {"units": "s-1 (row state unit per column state unit)",
                              "long_name": "state matrix of dx/dt = A x + B u"})}
    if B is not None and len(inputs):
        coords["input"] = xr.Variable(("input",), np.array(inputs, dtype=str), {"long_name": "control input"})
        coords["input_unit"] = xr.Variable(("input",), np.array(list(input_units or [""] * len(inputs)), dtype=str),
                                           {"long_name": "unit of each control input"})
        data["B"] = xr.Variable((sweep, "state", "input"), B,
                                {"units": "row state unit s-1 per input unit",
                                 "long_name": "control matrix of dx/dt = A x + B u"})
    for name, (dims, arr, units, ln) in (extra or {}).items():
        data[name] = xr.Variable(dims, arr, {"units": units, "long_name": ln})
    return xr.Dataset(data, coords=coords)


def linear_from_matrices(table: pd.DataFrame, theta_trim_deg: float = 0.0,
                         what: str = "matrix table") -> xr.Dataset:
    """Linear model (one sweep point at theta_trim_deg) from a long-form A, B table.

    Columns matrix (A | B), row, col, value.  Raises ValueError naming the entry
    that is missing, duplicated or not a number."""
    _req_columns(table, ("matrix", "row", "col", "value"), what)
    mat = table["matrix"].astype(str).str.strip()
    bad = sorted(set(mat) - {"A", "B"})
    if bad:
        raise ValueError(f"{what}: unknown matrix name(s) {bad}; allowed: A, B")
    rows = table["row"].astype(str).str.strip()
    cols = table["col"].astype(str).str.strip()
    vals = pd.to_numeric(table["value"], errors="coerce").to_numpy(dtype=float)
    entries = {}
    for mname, r, c, v in zip(mat, rows, cols, vals):
        key = (mname, r, c)
        if key in entries:
            raise ValueError(f"{what}: duplicated entry {mname}[{r},{c}]; give each exactly once")
        if not np.isfinite(v):
            raise ValueError(f"{what}: entry {mname}[{r},{c}] is not a finite number")
        entries[key] = float(v)
    states = list(dict.fromkeys(r for m_, r in zip(mat, rows) if m_ == "A"))
    if not states:
        raise ValueError(f"{what}: no A entries")
    a_cols = set(c for m_, c in zip(mat, cols) if m_ == "A")
    if a_cols != set(states):
        raise ValueError(f"{what}: A's columns {sorted(a_cols)} differ from its rows {sorted(states)}; A must be square")
    missing = [f"A[{r},{c}]" for r in states for c in states if ("A", r, c) not in entries]
    inputs = list(dict.fromkeys(c for m_, c in zip(mat, cols) if m_ == "B"))
    b_rows = set(r for m_, r in zip(mat, rows) if m_ == "B")
    unknown = sorted(b_rows - set(states))
    if unknown:
        raise ValueError(f"{what}: B rows {unknown} are not states of A ({states})")
    missing += [f"B[{r},{c}]" for r in states for c in inputs if ("B", r, c) not in entries]
    if missing:
        raise ValueError(f"{what}: missing entr{'y' if len(missing) == 1 else 'ies'} {', '.join(missing)}")
    n, p = len(states), len(inputs)
    A = np.array([[entries[("A", r, c)] for c in states] for r in states]).reshape(1, n, n)
    B = np.array([[entries[("B", r, c)] for c in inputs] for r in states]).reshape(1, n, p) if p else None
    return linear_dataset(A, B, states, inputs, [float(theta_trim_deg)])


SI = {"length": "m", "mass": "kg", "force": "N"}
#: coherent unit systems a generic vehicle may use, by the length unit of its u_trim
SYSTEMS = {"m": SI, "ft": {"length": "ft", "mass": "slug", "force": "lbf"}}


def unit_system(entry: Mapping, what: str = "vehicle") -> dict:
    """The coherent unit system of a derivatives-form entry, read from the units of its tagged
    parameters (SI when none is given): u_trim, w_trim in L s-1, g in L s-2, mass in M, Iy in
    M L2, with (L, M) = (m, kg) or (ft, slug).  Raises ValueError naming a key that breaks it."""
    def unit(key):
        v = entry.get(key)
        return " ".join(str(v.get("unit", "")).split()) if isinstance(v, Mapping) else ""
    u = unit("u_trim") or "m s-1"
    L = u[:-4] if u.endswith(" s-1") else None
    if L not in SYSTEMS:
        raise ValueError(f"{what}.u_trim.unit is '{u}'; a generic vehicle is in m s-1 (SI) or ft s-1 "
                         f"(US customary: slug, ft, lbf)")
    sysu = SYSTEMS[L]
    want = {"w_trim": f"{L} s-1", "g": f"{L} s-2", "mass": sysu["mass"], "Iy": f"{sysu['mass']} {L}2"}
    for key, expect in want.items():
        got = unit(key)
        if got and got != expect:
            raise ValueError(f"{what}.{key}.unit is '{got}' but u_trim is in {u}: give every number in one unit "
                             f"system ({key} in {expect})")
    return dict(sysu)


GENERIC_KEYS = {"derivatives": ("mass", "Iy", "u_trim", "w_trim", "theta_trim", "g"),
                "matrices": ("theta_trim",)}
RESERVED_NAMES = ("vertigo", "ducted")


def generic_linear(name: str, entry: Mapping, table: pd.DataFrame) -> xr.Dataset:
    """Linear model of a generic vehicle from its config entry and its table.

    entry : {"kind": "derivatives" | "matrices", plus for derivatives: mass (kg),
    Iy (kg m2), u_trim, w_trim (m s-1), theta_trim (degree), g (m s-2) -- or all in
    US customary units (slug, slug ft2, ft s-1, ft s-2; see unit_system); for
    matrices: theta_trim (degree, labels the single sweep point)} -- plain
    numbers or tagged {value: ...} mappings.  Raises ValueError naming the
    vehicle and the key."""
    what = f"generic_vehicles.{name}"
    if name in RESERVED_NAMES:
        raise ValueError(f"{what}: the name '{name}' is reserved for a paper vehicle; choose another")
    kind = entry.get("kind")
    if kind not in KINDS:
        raise ValueError(f"{what}.kind is {kind!r}; allowed: {list(KINDS)}")
    vals = {}
    for key in GENERIC_KEYS[kind]:
        if key not in entry:
            raise ValueError(f"{what}.{key} is required for kind '{kind}'")
        v = entry[key]
        v = v.get("value") if isinstance(v, Mapping) else v
        try:
            vals[key] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{what}.{key} must be a number, got {v!r}") from None
        if not np.isfinite(vals[key]):
            raise ValueError(f"{what}.{key} must be finite, got {vals[key]}")
    if kind == "derivatives":
        return linear_from_derivatives(table, vals["mass"], vals["Iy"], vals["u_trim"], vals["w_trim"],
                                       vals["theta_trim"], vals["g"], what=f"{what} ({entry.get('file', 'table')})",
                                       system=unit_system(entry, what))
    return linear_from_matrices(table, vals["theta_trim"], what=f"{what} ({entry.get('file', 'table')})")
