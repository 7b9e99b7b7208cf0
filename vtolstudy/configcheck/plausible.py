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
}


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


def check_magnitudes(config: Mapping) -> None:
    for key, (lo, hi, unit, why) in PLAUSIBLE.items():
        x = _number(_get(config, key))
        if x is not None and not lo <= x <= hi:
            raise ConfigError(f"config {key}: {x:g} {unit} is implausible (expected {lo:g} .. {hi:g} {unit}, "
                              f"{why}); is the unit right?")
    sim = _get(config, "vertigo.simulate")
    if isinstance(sim, Mapping) and isinstance(sim.get("handover"), Mapping):
        w = _number(sim["handover"].get("window"))
        dt = _number(sim.get("sample_time"))
        T = _number(sim.get("duration"))
        if sim["handover"].get("mode") == "blend" and w is not None and dt is not None and w < dt:
            raise ConfigError(f"config vertigo.simulate.handover.window: {w:g} s is shorter than the output step "
                              f"vertigo.simulate.sample_time ({dt:g} s), an abrupt hand-over in disguise; "
                              f"give it in s (the default is 4.0 s) or choose mode: abrupt")
        if w is not None and T is not None and w > T:
            raise ConfigError(f"config vertigo.simulate.handover.window: {w:g} s is longer than the whole run "
                              f"vertigo.simulate.duration ({T:g} s); is the unit right?")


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
