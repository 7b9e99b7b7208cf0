"""Checks a new user needs before any job (issue 22, items 2 and 7): cross-field rules of the
uncertainty stage, the state and input names of the LQR weights, the signs the papers fix, and
magnitudes no physical setting of these vehicles can have (a hand-over window typed in ms).

Pure functions on the checked config dict (units already converted to each key's unit); the
first fault raises :class:`ConfigError` in one line naming the key and what is allowed.
"""
from __future__ import annotations

import difflib
from typing import Mapping

from vtolstudy.configcheck.units import ConfigError

#: state and input names of each vehicle's linear model (vtolstudy.vertigo.dynamics.STATES/INPUTS,
#: vtolstudy.ducted.linear.STATES; copied, not imported, to keep the config check free of the
#: physics imports; tests/test_configcheck.py asserts they agree)
LQR_NAMES = {
    "vertigo": {"Q_diag": ("u", "w", "q", "theta", "z"), "R_diag": ("delta_x", "delta_m")},
    "ducted": {"Q_diag": ("u", "w", "q", "theta"), "R_diag": ("Omega_fan", "Omega_duct", "theta_duct")},
}

#: signs the papers fix: dotted key of a tagged parameter -> (sign, the sentence that fixes it)
SIGNS = {
    "vertigo.aero.paper.Cm_dm": (-1, "001 sec. 2.1.4: 'A linear slope C_mdm = -0.32 was found'"),
    "vertigo.params.x_prop": (+1, "the propeller disk lies ahead of the CG (X_Np in 001 Fig. 19, the arm of N_p)"),
    "vertigo.params.x_cg": (+1, "001 sec. 1.0: the CG lies 145 mm behind the leading edge"),
}

#: plausible magnitudes, in the key's own unit: key -> (low, high, unit, why). A value outside is a
#: unit typed wrong (1600 for a mass in kg, a window of 0.004 s meant as 4 s), not a design choice.
PLAUSIBLE = {
    "vertigo.params.mass": (0.1, 50.0, "kg", "a hand-launched tail-sitter (the paper's weighs 1.6 kg)"),
    "vertigo.params.x_prop": (0.01, 1.0, "m", "within the 0.65 m span of the airframe"),
    "vertigo.params.prop_diameter": (0.05, 2.0, "m", "a propeller of a small UAV"),
    "vertigo.params.wing_area": (0.01, 5.0, "m2", "a small UAV's wing"),
    "vertigo.simulate.actuator_tau": (0.0, 2.0, "s", "a servo or motor lag"),
    # issue 31, item 5: the physical constants and sizes no setting of these vehicles can exceed
    "vertigo.params.g": (9.7, 9.9, "m s-2", "gravity at the Earth's surface (9.78 at the equator .. 9.83 at the poles)"),
    "vertigo.params.rho": (0.3, 1.6, "kg m-3", "air from 12 km altitude (0.31) to cold sea level (1.45)"),
    "vertigo.params.wingspan": (0.1, 5.0, "m", "a mini UAV (the paper's spans 0.65 m)"),
    "vertigo.params.elevon_limit": (1.0, 90.0, "degree", "a control-surface deflection"),
    "vertigo.simulate.max_power": (1.0, 5000.0, "W", "the electrical power of a mini UAV's motors (paper: 300 W)"),
    "vertigo.trim.V_stop": (0.0, 60.0, "m s-1", "the cruise speed of a mini UAV (the paper's reaches 13 m/s)"),
    "vertigo.trim.V_start": (0.0, 60.0, "m s-1", "the cruise speed of a mini UAV"),
    "vertigo.simulate.V_start": (0.0, 60.0, "m s-1", "the cruise speed of a mini UAV"),
    "ducted.params.g": (9.7, 9.9, "m s-2", "gravity at the Earth's surface"),
    "ducted.params.rho": (0.3, 1.6, "kg m-3", "air from 12 km altitude to cold sea level"),
    "ducted.hover.mass": (0.5, 100.0, "kg", "a ducted-fan VTOL drone (the paper's weighs about 9 kg)"),
}
#: the field of a tagged parameter that accepts a value outside its plausible range, with the reason
OVERRIDE = "plausible_override"


def _get(config, dotted):
    node = config
    for k in dotted.split("."):
        if not isinstance(node, Mapping) or k not in node:
            return None
        node = node[k]
    return node


def _number(node):
    v = node.get("value") if isinstance(node, Mapping) else node
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def check_uncertainty(config: Mapping) -> None:
    """chunks <= n_samples (every chunk gets a sample); Sobol base samples a power of two
    (scipy.stats.qmc.Sobol's balance properties need N = 2**m; it warns, then the Saltelli
    estimator loses its convergence rate)."""
    uq = _get(config, "vertigo.uncertainty")
    if not isinstance(uq, Mapping):
        return
    n, c = uq.get("n_samples"), uq.get("chunks")
    if isinstance(n, int) and isinstance(c, int) and c > n:
        raise ConfigError(f"config vertigo.uncertainty.chunks ({c}) must be <= vertigo.uncertainty.n_samples ({n}): "
                          f"every propagation job needs at least one sample")
    b = _get(config, "vertigo.uncertainty.sobol.base_samples")
    if isinstance(b, int) and not isinstance(b, bool) and (b < 1 or b & (b - 1)):
        lo = 1 << max(b.bit_length() - 1, 0)
        raise ConfigError(f"config vertigo.uncertainty.sobol.base_samples: {b} is not a power of two "
                          f"(Sobol sequences need N = 2**m; the nearest: {lo} or {lo * 2})")


def _check_names(weights, allowed, key):
    if not isinstance(weights, Mapping):
        return
    for name in weights:
        if name not in allowed:
            near = difflib.get_close_matches(str(name), allowed, n=1, cutoff=0.3)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise ConfigError(f"config {key}: {str(name)!r} is not {'a state' if key.endswith('Q_diag') else 'an input'} "
                              f"of the linear model{hint} (allowed: {', '.join(allowed)})")


def check_lqr_names(config: Mapping) -> None:
    """Every key of Q_diag / R_diag (and of a variant's lqr override) names a state / input."""
    for vehicle, names in LQR_NAMES.items():
        blocks = [(f"{vehicle}.lqr", _get(config, f"{vehicle}.lqr"))]
        variants = _get(config, f"{vehicle}.variants")
        if isinstance(variants, Mapping):
            blocks += [(f"{vehicle}.variants.{v}.lqr", o.get("lqr")) for v, o in sorted(variants.items())
                       if isinstance(o, Mapping)]
        for where, block in blocks:
            if isinstance(block, Mapping):
                for w in ("Q_diag", "R_diag"):
                    _check_names(block.get(w), names[w], f"{where}.{w}")


def check_signs(config: Mapping) -> None:
    for key, (sign, why) in SIGNS.items():
        x = _number(_get(config, key))
        if x is not None and x != 0 and (x > 0) != (sign > 0):
            raise ConfigError(f"config {key}: {x:g} has the wrong sign (must be {'> 0' if sign > 0 else '< 0'}: {why})")


def _overridden(node) -> bool:
    why = node.get(OVERRIDE) if isinstance(node, Mapping) else None
    return isinstance(why, str) and bool(why.strip())


def _blocks(config: Mapping, key: str):
    """(dotted key, node) of ``key`` and of the same key in every variant's override."""
    yield key, _get(config, key)
    vehicle, rest = key.split(".", 1)
    variants = _get(config, f"{vehicle}.variants")
    if isinstance(variants, Mapping):
        for name, o in sorted(variants.items()):
            if isinstance(o, Mapping):
                node = _get(o, rest)
                if node is not None:
                    yield f"{vehicle}.variants.{name}.{rest}", node


def check_magnitudes(config: Mapping) -> None:
    for key, (lo, hi, unit, why) in PLAUSIBLE.items():
        for where, node in _blocks(config, key):
            x = _number(node)
            if x is not None and not lo <= x <= hi and not _overridden(node):
                hint = (f"; if it is meant, add {OVERRIDE}: \"<why>\" to the key" if isinstance(node, Mapping)
                        else "")
                raise ConfigError(f"config {where}: {x:g} {unit} is implausible (expected {lo:g} .. {hi:g} {unit}, "
                                  f"{why}); is the unit right?{hint}")
    check_guesses_in_bounds(config)
    sim = _get(config, "vertigo.simulate")
    if isinstance(sim, Mapping) and isinstance(sim.get("handover"), Mapping):
        w = _number(sim["handover"].get("window"))
        dt = _number(sim.get("sample_time"))
        T = _number(sim.get("duration"))
        if sim["handover"].get("mode") == "blend" and w is not None and dt is not None and w < dt:
            raise ConfigError(f"config vertigo.simulate.handover.window: {w:g} s is shorter than the output step "
                              f"vertigo.simulate.sample_time ({dt:g} s), an abrupt hand-over in disguise; "
                              f"give it in s (the paper's hand-over takes 2 s, sec. 9.0) or choose mode: abrupt")
        if w is not None and T is not None and w > T:
            raise ConfigError(f"config vertigo.simulate.handover.window: {w:g} s is longer than the whole run "
                              f"vertigo.simulate.duration ({T:g} s); is the unit right?")


def _tagged(node, path=()):
    if isinstance(node, Mapping):
        if "value" in node and "source" in node:
            yield ".".join(path), node
            return
        for k, v in sorted(node.items(), key=lambda kv: str(kv[0])):
            yield from _tagged(v, (*path, str(k)))


def check_guesses_in_bounds(config: Mapping) -> None:
    """Every tagged parameter with ``bounds`` starts inside them (an identified parameter's initial
    guess outside its own bounds: the fit would start where it may not end)."""
    for key, node in _tagged(config):
        b, x = node.get("bounds"), _number(node)
        if isinstance(b, (list, tuple)) and len(b) == 2 and x is not None:
            lo, hi = (float(v) for v in b)
            if lo > hi:
                raise ConfigError(f"config {key}.bounds: [{lo:g}, {hi:g}] is empty (low > high)")
            if not lo <= x <= hi:
                raise ConfigError(f"config {key}: the value {x:g} lies outside its bounds [{lo:g}, {hi:g}] "
                                  f"(the fit's initial guess must be allowed)")


def check_default_variant(config: Mapping) -> None:
    """``vertigo.variants.default`` is the config itself: it takes no override."""
    d = _get(config, "vertigo.variants.default")
    if isinstance(d, Mapping) and any(k not in ("note",) for k in d):
        raise ConfigError(f"config vertigo.variants.default: {sorted(d)!r} is not allowed; the default variant is the "
                          f"config itself (default: {{}}): edit the blocks above, or add a variant under a new name")


def check_plausible(config: Mapping) -> None:
    """Every check of this module, in order (uncertainty, LQR names, signs, magnitudes)."""
    check_default_variant(config)
    check_uncertainty(config)
    check_lqr_names(config)
    check_signs(config)
    check_magnitudes(config)
