"""Ducted-fan hover linear model: control derivatives of the hover forces (paper 000).

Pure functions: numbers, small dataclasses and pandas/xarray objects in, numbers or
xarray objects out.  SI units unless stated; angles in rad inside the functions
(the ``*_deg`` arguments and the dataset variables say degree).
"""
from __future__ import annotations


import numpy as np

#: states of the ducted-fan longitudinal linear model
STATES = ("u", "w", "q", "theta")


def hover_control_derivatives(T_duct, theta_duct_deg, dT_fan_domega, dT_duct_domega,
                              l_fan: float, l_duct: float) -> dict:
    """Dimensional control derivatives of the hover forces (body axes) over the sweep.

    Inputs (arrays over the sweep): T_duct (N), theta_duct (degree), thrust slopes
    (N s rad-1); arms l_fan, l_duct (m).  Controls: Omega_fan, Omega_duct (rad s-1),
    theta_duct (rad).  Fan thrust along -z at x = +l_fan; duct thrust
    (cos theta_duct, 0, -sin theta_duct) T_duct at x = -l_duct.

    Returns {input: {"Fx": array, "Fz": array, "My": array}} (N or N m per input unit).
    """
    T_d = np.asarray(T_duct, dtype=float)
    td = np.radians(np.asarray(theta_duct_deg, dtype=float))
    dTf = np.asarray(dT_fan_domega, dtype=float)
    dTd = np.asarray(dT_duct_domega, dtype=float)
    zero = np.zeros_like(T_d)
    return {
        "Omega_fan": {"Fx": zero, "Fz": -dTf, "My": l_fan * dTf},
        "Omega_duct": {"Fx": np.cos(td) * dTd, "Fz": -np.sin(td) * dTd, "My": -l_duct * np.sin(td) * dTd},
        "theta_duct": {"Fx": -T_d * np.sin(td), "Fz": -T_d * np.cos(td), "My": -l_duct * T_d * np.cos(td)},
    }


