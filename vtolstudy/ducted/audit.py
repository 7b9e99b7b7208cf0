"""Audit of the ducted-fan paper's own numbers (Tables 1-4, printed B matrix, printed inflow).

Pure functions: numbers, small dataclasses and pandas/xarray objects in, numbers or
xarray objects out.  SI units unless stated; angles in rad inside the functions
(the ``*_deg`` arguments and the dataset variables say degree).
"""
from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import linear_sum_assignment

from vtolstudy.ducted.bemt import station_ct, station_inflow, units_from_table1
from vtolstudy.ducted.linear import STATES
from vtolstudy.linear.vehicle import derivatives_from_table


def transition_implied_wing(V, T_fan, T_duct, theta_duct_deg, theta_deg: float, m: float, g: float,
                            rho: float, k: float, wing_areas: Sequence[float], CL_max: float,
                            CD_max: float, LD_min: float) -> xr.Dataset:
    """Wing lift and drag that each transition trim row implies through the paper's
    transition balance (force equations 1-2, with T_duct sin(theta_duct) in eq. 2).

    Lift L is normal to the (horizontal) flight path, drag D along it, pitch
    theta::

        L sin(theta) - D cos(theta) = m g sin(theta) - T_duct cos(theta_duct)  (= P)
        L cos(theta) + D sin(theta) = m g cos(theta) - T_fan - T_duct sin(theta_duct)  (= Q)
        => L = P sin + Q cos,  D = -P cos + Q sin.

    Also: L and D with the equation as printed (T_duct sin(theta)); M_wing/l_duct
    from the moment equation; the coefficient-area products CL S, CD S (m2) at
    q = rho V^2/2; CL, CD at each plausible wing area; the smallest area that
    could carry L at CL_max.  ``plausible`` = L > 0, D > 0, and on the largest
    plausible area CL <= CL_max and CD <= CD_max, and L/D >= LD_min.

    Arrays over ``V`` (m s-1); returns Dataset over (V) and (V, wing_area).
    """
    V = np.asarray(V, dtype=float)
    Tf = np.asarray(T_fan, dtype=float)
    Td = np.asarray(T_duct, dtype=float)
    td = np.radians(np.asarray(theta_duct_deg, dtype=float))
    th = math.radians(theta_deg)
    S = np.asarray(wing_areas, dtype=float)
    if np.any(V <= 0):
        raise ValueError("transition speeds must be > 0 m/s")
    if np.any(S <= 0):
        raise ValueError(f"plausible wing areas must be > 0 m2, got {S.tolist()}")
    s, c = math.sin(th), math.cos(th)
    P = m * g * s - Td * np.cos(td)
    Q = m * g * c - Tf - Td * np.sin(td)
    L = P * s + Q * c
    D = -P * c + Q * s
    Qp = m * g * c - Tf - Td * s                      # eq. 2 as printed (sin theta)
    Lp = P * s + Qp * c
    Dp = -P * c + Qp * s
    qd = 0.5 * rho * V ** 2
    CLS, CDS = L / qd, D / qd
    CL = CLS[:, None] / S[None, :]
    CD = CDS[:, None] / S[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        LD = np.where(D != 0, L / D, np.inf)
    S_min = L / (qd * CL_max)
    plausible = (D > 0) & (L > 0) & (CL[:, -1] <= CL_max) & (CD[:, -1] <= CD_max) & (LD >= LD_min)
    M_over_l = Td * np.sin(td) - k * Tf
    v = lambda a, u, ln: xr.Variable(("V",), a, {"units": u, "long_name": ln})
    w = lambda a, u, ln: xr.Variable(("V", "wing_area"), a, {"units": u, "long_name": ln})
    return xr.Dataset(
        {"L_wing": v(L, "N", "wing lift implied by the transition force balance"),
         "D_wing": v(D, "N", "wing drag implied by the transition force balance (< 0 is a thrust)"),
         "L_wing_printed_eq": v(Lp, "N", "wing lift implied with eq. 2 as printed (T_duct sin(theta))"),
         "D_wing_printed_eq": v(Dp, "N", "wing drag implied with eq. 2 as printed (T_duct sin(theta))"),
         "LD": v(LD, "1", "implied lift-to-drag ratio"),
         "CL_S": v(CLS, "m2", "implied lift coefficient times wing area L/q"),
         "CD_S": v(CDS, "m2", "implied drag coefficient times wing area D/q"),
         "S_min_CLmax": v(S_min, "m2", "smallest wing area carrying L at CL_max"),
         "M_wing_over_l_duct": v(M_over_l, "N", "wing pitch moment / l_duct implied by the moment equation"),
         "plausible": v(plausible, "1", "L > 0, D > 0, CL <= CL_max and CD <= CD_max on the largest area, L/D >= LD_min"),
         "CL": w(CL, "1", "implied lift coefficient on a plausible wing area"),
         "CD": w(CD, "1", "implied drag coefficient on a plausible wing area")},
        coords={"V": xr.Variable(("V",), V, {"units": "m s-1", "long_name": "forward speed (Table 3)"}),
                "wing_area": xr.Variable(("wing_area",), S, {"units": "m2", "long_name": "plausible wing area"})},
        attrs={"theta_deg": theta_deg, "CL_max": CL_max, "CD_max": CD_max, "LD_min": LD_min})


def table4_damping(V, real_root, pair_real, pair_imag) -> xr.Dataset:
    """Derived quantities of the transition eigenvalues (Table 4) over ``V``:
    pair natural frequency wn (rad s-1), damping zeta (1), period (s); time
    constants 1/|Re| (s) of the real root and of the pair, time to double ln2/Re
    (s, where Re > 0); counts of eigenvalues listed and with Re > 0."""
    V = np.asarray(V, dtype=float)
    rr, pr, pi_ = (np.asarray(a, dtype=float) for a in (real_root, pair_real, pair_imag))
    wn = np.hypot(pr, pi_)
    v = lambda a, u, ln: xr.Variable(("V",), a, {"units": u, "long_name": ln})
    with np.errstate(divide="ignore"):
        return xr.Dataset(
            {"pair_wn": v(wn, "rad s-1", "natural frequency of the listed complex pair"),
             "pair_zeta": v(-pr / wn, "1", "damping ratio of the listed complex pair"),
             "pair_period": v(2 * np.pi / np.abs(pi_), "s", "period of the listed complex pair"),
             "real_tau": v(1.0 / np.abs(rr), "s", "time constant 1/|Re| of the listed real root"),
             "pair_tau": v(1.0 / np.abs(pr), "s", "time constant 1/|Re| of the listed complex pair"),
             "real_t_double": v(np.where(rr > 0, math.log(2) / rr, np.nan), "s", "time to double of the real root"),
             "n_listed": v(np.full(V.size, 3), "1", "eigenvalues listed per speed (1 real + 1 pair)"),
             "n_unstable": v((rr > 0).astype(int) + 2 * (pr > 0).astype(int), "1",
                             "listed eigenvalues with positive real part"),
             "n_real_unstable": v((rr > 0).astype(int), "1", "listed real roots with positive real part"),
             "n_pair_unstable": v((pr > 0).astype(int), "1", "listed complex pairs with positive real part")},
            coords={"V": xr.Variable(("V",), V, {"units": "m s-1", "long_name": "forward speed (Table 4)"})})


def gravity_kinematic_rhs(x, m: float, g: float) -> np.ndarray:
    """Non-aerodynamic part of the longitudinal rigid-body equations (zero thrust change).

    x = (u, w, q, theta) in m s-1, m s-1, rad s-1, rad; returns the right-hand
    sides of m du/dt, m dw/dt (N), Iy dq/dt (N m, zero here) and dtheta/dt (rad s-1)::

        m du/dt = X - m g sin(theta) - m q w
        m dw/dt = Z + m g cos(theta) + m q u
    """
    u, w, q, th = x
    return np.array([-m * g * math.sin(th) - m * q * w, m * g * math.cos(th) + m * q * u, 0.0, q])


def gravity_kinematic_jacobian_fd(m: float, g: float, u: float, w: float, theta_deg: float,
                                  step: float = 1e-6) -> np.ndarray:
    """(4, 4) central-difference Jacobian of :func:`gravity_kinematic_rhs` at
    (u, w, q = 0, theta) -- the gravity and kinematic entries of the paper's B."""
    x0 = np.array([u, w, 0.0, math.radians(theta_deg)])
    J = np.zeros((4, 4))
    for j in range(4):
        e = np.zeros(4)
        e[j] = step
        J[:, j] = (gravity_kinematic_rhs(x0 + e, m, g) - gravity_kinematic_rhs(x0 - e, m, g)) / (2 * step)
    return J


def gravity_kinematic_printed(m: float, g: float, u: float, w: float, theta_deg: float) -> np.ndarray:
    """The gravity/kinematic entries of the paper's printed B (aerodynamic derivatives zeroed):
    theta column (-m w* - m g cos, m u* + m g sin, 0, 0), q column (0, 0, 0, 1)."""
    th = math.radians(theta_deg)
    B = np.zeros((4, 4))
    B[0, 3] = -m * w - m * g * math.cos(th)
    B[1, 3] = m * u + m * g * math.sin(th)
    B[3, 2] = 1.0
    return B


def inflow_printed(sigma: float, cla: float, pitch: float, r: float, lam_climb: float, F: float,
                   eta: float) -> float:
    """The paper's printed inflow expression, (sigma Cla/16F) sqrt(sigma Cla theta r/(8F) + c^2) - c eta,
    kept only to quantify the erratum (c = sigma Cla/(16F) - lam_climb/2)."""
    c = sigma * cla / (16.0 * F) - lam_climb / 2.0
    return sigma * cla / (16.0 * F) * math.sqrt(sigma * cla * pitch * r / (8.0 * F) + c * c) - c * eta


def match_eigenvalues(reference, computed) -> np.ndarray:
    """Index into ``computed`` of the eigenvalue assigned to each ``reference`` one
    (minimum total |difference|, scipy linear_sum_assignment; deterministic)."""
    ref = np.asarray(reference, dtype=complex)
    com = np.asarray(computed, dtype=complex)
    cost = np.abs(ref[:, None] - com[None, :])
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(ref.size, dtype=int)
    out[rows] = cols
    return out


def _sorted_eigs(M: np.ndarray) -> np.ndarray:
    e = np.linalg.eigvals(M)
    return e[np.lexsort((e.imag, e.real))]


def hover_matrix_table2(deriv: Mapping, m: float, Iy: float, g: float, theta_deg: float,
                        printed_sign: bool = False) -> np.ndarray:
    """System matrix inv(diag(m, m, Iy, 1)) B at hover (u* = w* = 0), assembled by hand
    from the nine Table 2 derivatives {(force, var): value}.  ``printed_sign``
    uses the paper's +m g sin(theta*) in the Fz row instead of the standard -m g sin(theta*)."""
    th = math.radians(theta_deg)
    d = lambda f, v: float(deriv[(f, v)])
    zs = (1.0 if printed_sign else -1.0) * m * g * math.sin(th)
    B = np.array([[d("Fx", "u"), d("Fx", "w"), d("Fx", "q"), -m * g * math.cos(th)],
                  [d("Fz", "u"), d("Fz", "w"), d("Fz", "q"), zs],
                  [d("My", "u"), d("My", "w"), d("My", "q"), 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    return B / np.array([m, m, Iy, 1.0])[:, None]


def audit_dataset(table1: pd.DataFrame, table2: pd.DataFrame, table3: pd.DataFrame, table4: pd.DataFrame,
                  m: float, k: float, g: float, rho: float, Iy: float, theta_hover_deg: Sequence[float],
                  theta_transition_deg: float, wing_areas: Sequence[float], CL_max: float, CD_max: float,
                  LD_min: float,
                  bstate: tuple[float, float, float], r_c: float = 0.6, a: float = 1.0) -> xr.Dataset:
    """Computed evidence for the audit claims of paper 000 (see data/published/claims_ducted.csv).

    table1..4 : the paper's tables (data/ducted/*.csv); m (kg), k = l_fan/l_duct (1),
    g (m s-2), rho (kg m-3), Iy (kg m2); theta_hover_deg : hover pitch sweep (degree);
    theta_transition_deg : the fixed transition pitch (degree); wing_areas (m2),
    CL_max, CD_max, LD_min : plausibility bounds of a wing at that pitch; bstate = (u*, w*, theta*) (m s-1, m s-1,
    degree) for the B-matrix check.

    Returns a Dataset with: Table 3 implied wing forces (dims V_table3, wing_area);
    Table 4 derived damping (V_table4); Table 2 implied hover eigenvalues at theta* = 0
    (dim ``k``) and over the hover sweep with the standard and the printed sign
    (theta, k); determinant and rank; the gravity/kinematic part of B by finite
    differences, as printed and standard (state, state_in); inflow by the printed
    and standard forms at the characteristic station (rotor).
    """
    deriv, _ = derivatives_from_table(table2, "Table 2")
    for col in ("V", "T_fan", "T_duct", "theta_duct"):
        if col not in table3.columns:
            raise ValueError(f"Table 3: missing column '{col}'")
    for col in ("V", "real_root", "pair_real", "pair_imag"):
        if col not in table4.columns:
            raise ValueError(f"Table 4: missing column '{col}'")
    t3 = transition_implied_wing(table3["V"], table3["T_fan"], table3["T_duct"], table3["theta_duct"],
                                 theta_transition_deg, m, g, rho, k, wing_areas, CL_max, CD_max, LD_min)
    t3 = t3.rename({"V": "V_table3"})
    t4 = table4_damping(table4["V"], table4["real_root"], table4["pair_real"], table4["pair_imag"]).rename({"V": "V_table4"})

    A0 = hover_matrix_table2(deriv, m, Iy, g, 0.0)
    e0 = _sorted_eigs(A0)
    th = np.asarray(theta_hover_deg, dtype=float)
    es = np.array([_sorted_eigs(hover_matrix_table2(deriv, m, Iy, g, t)) for t in th])
    ep = np.array([_sorted_eigs(hover_matrix_table2(deriv, m, Iy, g, t, printed_sign=True)) for t in th])

    u_s, w_s, th_s = bstate
    J = gravity_kinematic_jacobian_fd(m, g, u_s, w_s, th_s)
    Bp = gravity_kinematic_printed(m, g, u_s, w_s, th_s)
    ths = math.radians(th_s)
    Bs = np.zeros((4, 4))
    Bs[0, 2], Bs[0, 3] = -m * w_s, -m * g * math.cos(ths)
    Bs[1, 2], Bs[1, 3] = m * u_s, -m * g * math.sin(ths)
    Bs[3, 2] = 1.0

    fan, duct, eta_h = units_from_table1(table1, r_c, a)
    rows = []
    lam_u, F_u = station_inflow(fan.upper, fan.r_c, 0.0)
    lam_l, F_l = station_inflow(fan.lower, fan.r_c, lam_u / fan.a)
    lam_d, F_d = station_inflow(duct.rotor, duct.r_c, 0.0)
    for name, rot, r, lc, lam, F, eta in (("fan_upper", fan.upper, fan.r_c, 0.0, lam_u, F_u, eta_h["fan"]),
                                          ("fan_lower", fan.lower, fan.r_c, lam_u / fan.a, lam_l, F_l, 1.0),
                                          ("duct", duct.rotor, duct.r_c, 0.0, lam_d, F_d, eta_h["duct"])):
        lp = inflow_printed(rot.sigma, rot.cla, rot.pitch, r, lc, F, eta)
        l0 = inflow_printed(rot.sigma, rot.cla, 0.0, r, lc, F, eta)
        ct0 = 0.5 * rot.sigma * rot.cla * (0.0 * r * r - l0 * r)      # station C_T at zero pitch
        rows.append((name, lam, lp, station_ct(rot, r, lam), station_ct(rot, r, lp), l0, ct0, F))
    rn = [x[0] for x in rows]
    col = lambda i: np.array([x[i] for x in rows])
    rv = lambda arr, u, ln: xr.Variable(("rotor",), arr, {"units": u, "long_name": ln})

    sv = lambda arr, dims, u, ln: xr.Variable(dims, arr, {"units": u, "long_name": ln})
    ds = xr.Dataset(
        {"hover_eig_real": sv(e0.real, ("k",), "rad s-1", "eigenvalues Table 2 implies at theta* = 0, real part"),
         "hover_eig_imag": sv(e0.imag, ("k",), "rad s-1", "eigenvalues Table 2 implies at theta* = 0, imaginary part"),
         "hover_det_A": sv(float(np.linalg.det(A0)), (), "s-4", "determinant of the hover system matrix (0 iff a zero eigenvalue)"),
         "hover_rank_A": sv(int(np.linalg.matrix_rank(A0)), (), "1", "rank of the hover system matrix"),
         "n_states": sv(A0.shape[0], (), "1", "states of the longitudinal model X = [du, dw, dq, dtheta]"),
         "sweep_eig_real": sv(es.real, ("theta", "k"), "rad s-1", "Table 2 hover eigenvalues over pitch, standard B, real part"),
         "sweep_eig_imag": sv(es.imag, ("theta", "k"), "rad s-1", "Table 2 hover eigenvalues over pitch, standard B, imaginary part"),
         "sweep_eig_printed_real": sv(ep.real, ("theta", "k"), "rad s-1", "hover eigenvalues over pitch with the printed +m g sin(theta*), real part"),
         "sweep_eig_printed_imag": sv(ep.imag, ("theta", "k"), "rad s-1", "hover eigenvalues over pitch with the printed +m g sin(theta*), imaginary part"),
         "B_gk_fd": sv(J, ("state", "state_in"), "N (or N m) per state unit", "gravity/kinematic part of B by finite differences of the rigid-body equations"),
         "B_gk_printed": sv(Bp, ("state", "state_in"), "N (or N m) per state unit", "gravity/kinematic part of B as printed"),
         "B_gk_standard": sv(Bs, ("state", "state_in"), "N (or N m) per state unit", "gravity/kinematic part of B, standard small-disturbance form"),
         "inflow_standard": rv(col(1), "1", "hover inflow ratio at r_c, standard BEMT"),
         "inflow_printed": rv(col(2), "1", "hover inflow ratio at r_c, the printed expression"),
         "ct_standard": rv(col(3), "1", "station thrust coefficient with the standard inflow"),
         "ct_printed": rv(col(4), "1", "station thrust coefficient with the printed inflow"),
         "inflow_printed_zero_pitch": rv(col(5), "1", "printed inflow at zero blade pitch (standard: 0)"),
         "ct_printed_zero_pitch": rv(col(6), "1", "station thrust coefficient at zero pitch with the printed inflow (standard: 0)"),
         "tip_loss_F": rv(col(7), "1", "Prandtl F at the station (standard inflow)")},
        coords={"k": sv(np.arange(4), ("k",), "1", "eigenvalue index (sorted by real part)"),
                "theta": sv(th, ("theta",), "degree", "hover pitch attitude"),
                "state": sv(np.array(STATES), ("state",), "1", "state (row)"),
                "state_in": sv(np.array(STATES), ("state_in",), "1", "state (column)"),
                "rotor": sv(np.array(rn), ("rotor",), "1", "rotor")})
    ds = xr.merge([ds, t3, t4], combine_attrs="override")    # keeps every variable's units/long_name
    ds.attrs = {}
    ds.attrs.update({"mass": m, "arm_ratio": k, "Iy": Iy, "g": g, "rho": rho,
                     "theta_transition_deg": theta_transition_deg, "CL_max": CL_max, "CD_max": CD_max, "LD_min": LD_min,
                     "bstate_u": u_s, "bstate_w": w_s, "bstate_theta_deg": th_s})
    return ds


