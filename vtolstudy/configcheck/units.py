"""Units of the config's tagged parameters: the unit each key must have, and conversion with pint.

Pure functions (see vtolstudy.configcheck, the package).  pint is imported only when a unit string differs
from its key's own, so a config in the keys' units never loads it.
"""
from __future__ import annotations

import re


class ConfigError(ValueError):
    """A config fault, with a one-line message naming the key and what is allowed."""


#: unit of every tagged parameter, by dotted key ('*' matches one key or list index)
UNITS = {
    "vertigo.params.mass": "kg", "vertigo.params.g": "m s-2", "vertigo.params.rho": "kg m-3",
    "vertigo.params.prop_diameter": "m", "vertigo.params.ref_length": "m", "vertigo.params.wing_area": "m2",
    "vertigo.params.wingspan": "m", "vertigo.params.x_cg": "m", "vertigo.params.x_prop": "m",
    "vertigo.params.elevon_limit": "degree",
    "vertigo.aero.paper.Kp": "rad-1", "vertigo.aero.paper.Kv": "rad-1", "vertigo.aero.paper.CD0": "1",
    "vertigo.aero.paper.Ki": "1", "vertigo.aero.paper.xp": "1", "vertigo.aero.paper.xe": "1",
    "vertigo.aero.paper.CL_dm": "rad-1", "vertigo.aero.paper.Cm_dm": "rad-1",
    "vertigo.aero.chord": "m",
    "vertigo.propulsion.k_N": "1", "vertigo.propulsion.eta": "1",
    "vertigo.propulsion.propeller.*": "1",
    "vertigo.propulsion.propeller.cl_alpha": "rad-1", "vertigo.propulsion.motor.voltage": "V",
    "vertigo.propulsion.motor.kv": "rad s-1 V-1", "vertigo.propulsion.motor.resistance": "ohm",
    "vertigo.propulsion.motor.no_load_current": "A", "vertigo.propulsion.motor.n_motors": "1",
    "vertigo.variants.*.propulsion.k_N": "1",
    "vertigo.dynamics.Iy": "kg m2", "vertigo.dynamics.Cm_q": "rad-1",
    "vertigo.simulate.max_power": "W", "vertigo.simulate.thrust_min": "N", "vertigo.simulate.actuator_tau": "s",
    "vertigo.simulate.handover.window": "s", "vertigo.tunnel.delta_m": "degree",
    "vertigo.optimise.stall_angle": "degree", "vertigo.optimise.stall_margin": "degree",
    "vertigo.optimise.theta_min": "degree", "vertigo.optimise.theta_max": "degree", "vertigo.optimise.q_max": "degree s-1",
    "vertigo.optimise.regularisation": "1", "vertigo.optimise.acceleration_tf": "s",
    "vertigo.robustness.sigma_multiple": "1", "vertigo.robustness.x_prop_range": "m",
    "vertigo.robustness.airspeed_range": "m s-1",
    "vertigo.variants.*.simulate.handover.window": "s",  # the hand-over window variants (issue 18)
    "ducted.params.rho": "kg m-3", "ducted.params.g": "m s-2", "ducted.params.Iy": "kg m2",
    "ducted.params.l_duct": "m",
    "ducted.bemt.r_c": "1", "ducted.bemt.a": "1", "ducted.bemt.eta_fan.*": "1", "ducted.bemt.eta_duct.*": "1",
    "ducted.hover.theta_duct_min": "degree", "ducted.hover.theta_duct_max": "degree",
    "ducted.hover.mass": "kg", "ducted.hover.arm_ratio": "1",
    "ducted.audit.theta_transition": "degree", "ducted.audit.wing_area_min": "m2",
    "ducted.audit.wing_area_max": "m2", "ducted.audit.CL_max": "1", "ducted.audit.CD_max": "1",
    "ducted.audit.LD_min": "1", "ducted.audit.u_star": "m s-1", "ducted.audit.w_star": "m s-1",
    "ducted.audit.theta_star": "degree",
    "ducted.sim.pulse_deg": "degree",
    # generic vehicles: the unit *system* is the vehicle's own (docs/generic_vehicles.md): each
    # key must have the right dimension, and is converted only when `units: SI` is asked for
    "generic_vehicles.*.mass": "kg", "generic_vehicles.*.Iy": "kg m2", "generic_vehicles.*.u_trim": "m s-1",
    "generic_vehicles.*.w_trim": "m s-1", "generic_vehicles.*.theta_trim": "degree", "generic_vehicles.*.g": "m s-2",
}

#: keys of a generic vehicle given in the vehicle's own unit system (vtolstudy.linear.vehicle.unit_system)
SYSTEM_KEYS = ("mass", "Iy", "u_trim", "w_trim", "g")



def _key(path) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def _match(pattern: str, path: tuple) -> bool:
    parts = pattern.split(".")
    return len(parts) == len(path) and all(p == "*" or p == str(k) for p, k in zip(parts, path))


def unit_of_key(path: tuple) -> str | None:
    """The unit a tagged parameter at ``path`` must carry (None when the key has none declared)."""
    key = _key(path)
    if key in UNITS:
        return UNITS[key]
    for pattern, unit in UNITS.items():
        if "*" in pattern and _match(pattern, path):
            return unit
    return None


# ---------------------------------------------------------------- 5. units
_TOKEN = re.compile(r"^([A-Za-z_]+)(?:\^|\*\*)?(-?\d+)?$")


def _pint_expr(unit: str) -> str:
    """UDUNITS-style 'kg m-3' / 'm s-1' / 'm2' -> a pint expression ('kg * m**-3')."""
    text = unit.strip()
    if text in ("1", ""):
        return "dimensionless"
    tokens = text.replace(".", " ").split()
    out = []
    for t in tokens:
        m = _TOKEN.match(t)
        if not m:
            return text            # let pint read it as written (e.g. 'm/s')
        out.append(m.group(1) + (f"**{m.group(2)}" if m.group(2) else ""))
    return " * ".join(out)


def _norm(unit: str) -> str:
    return " ".join(str(unit).split())


_UREG = None


def _ureg():
    global _UREG
    if _UREG is None:
        import pint
        _UREG = pint.UnitRegistry()
    return _UREG


def convert_unit(value: float, unit: str, target: str, key: str) -> float:
    """``value`` in ``unit`` expressed in ``target`` (ConfigError when unparsable or incompatible)."""
    ureg = _ureg()
    try:
        q = ureg.Quantity(float(value), _pint_expr(unit))
    except Exception:
        raise ConfigError(f"config {key}.unit: '{unit}' is not a unit pint can read "
                          f"(this key is in {target})") from None
    try:
        return float(q.to(_pint_expr(target)).magnitude)
    except Exception:
        raise ConfigError(f"config {key}.unit: '{unit}' has the wrong dimension (this key is in {target}; "
                          f"give {target} or a compatible unit)") from None


