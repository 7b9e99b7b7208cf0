"""Uncertain inputs of the Vertigo study: declaration, laws and sampling.

An input is a named model parameter with a law:

- ``fit``: normal in the fit's own parameters, mean and covariance from a calibration
  artifact; parameters whose covariance block is shared (e.g. Iy and Cm_q of identified.nc,
  fitted as log Iy and log(-Cm_q), hence log-normal; or Kp and Kv of an external fit) are
  sampled jointly (one group, Cholesky factor of the block);
- ``printed``: a paper value known to its printed precision h (half a unit of the last
  printed digit): ``dist: uniform`` on [v - h, v + h], or ``dist: normal`` with the same
  variance (sigma = h / sqrt 3);
- ``range``: an assumed parameter, uniform on [low, high];
- ``target``: a calibration claim (the input's name is its claim id), uniform on the claim's own
  tolerance [value - tol, value + tol] (the tolerance is the precision the paper's statement
  carries, data/published/README.md: every value in it is equally admissible); inputs with the same
  ``group`` form one factor of the Sobol analysis. The calibrated parameters are then re-solved
  per sample from the drawn targets (vtolstudy.vertigo.recalibrate), never drawn themselves;
  declaring a calibrated parameter with law ``fit`` draws it independently instead, which undoes
  its calibration (kept to show that the calibration check fails then);
- ``model_form`` (issue 28; Iy and Cm_q): uniform on the identification's model-form range, the min and
  max of (Iy, Cm_q) over the refits to every subset of the 13 m/s targets that determines them
  (identified.nc ``Iy_range``, ``Cm_q_range``). The full fit is rejected (chi2_red >> 1), so its
  covariance or a re-solve from targets drawn within their tolerances measures only the tolerances,
  not what the identification does not know: which of the published eigenvalues the model can be
  asked to meet. A parameter with this law is drawn, not re-solved.

Samples are drawn in the unit hypercube (one dimension per scalar input) by Latin
hypercube or a scrambled Sobol sequence (scipy.stats.qmc) and mapped by the inverse
CDFs; :func:`transform` is that map, shared with the Saltelli design of the Sobol
indices (vtolstudy.vertigo.sensitivity). Deterministic for a given seed.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import norm, qmc

LAWS = ("fit", "printed", "range", "target", "model_form")
METHODS = ("lhs", "sobol")


@dataclass(frozen=True)
class Group:
    """One independent block of inputs: names, law, and the parameters of its distribution.

    uniform: low, high (arrays of len(names)); normal: mean (k,), cov (k, k).
    """

    names: tuple
    kind: str  # "uniform" | "normal"
    low: np.ndarray | None = None
    high: np.ndarray | None = None
    mean: np.ndarray | None = None
    cov: np.ndarray | None = None
    law: str = ""
    note: str = ""
    #: per name, the map from the fit's parameter to the model's: "" (identity), "exp" (x = e^z),
    #: "negexp:<offset>" (x = -(e^z - offset)), "nonpos" / "pos" (projection onto x <= 0 / x > 0);
    #: the normal law holds for the fit's parameters
    maps: tuple = ()

    @property
    def label(self) -> str:
        return self.note if self.law == "target" and self.note else "+".join(self.names)


def model_form_ranges(identified) -> dict:
    """{"Iy": (low, high), "Cm_q": (low, high)} from identified.nc's ``Iy_range``, ``Cm_q_range`` (dim
    ``bound`` = low, high; issue 28); {} when the artifact predates them."""
    out = {}
    for k in ("Iy", "Cm_q"):
        v = f"{k}_range"
        if v in identified:
            r = identified[v]
            out[k] = (float(r.sel(bound="low")), float(r.sel(bound="high"))) if "bound" in r.coords else \
                tuple(float(x) for x in r.values)
    return out


def build_groups(spec: dict, nominal: dict, printed: dict, fit_blocks: list, targets: dict | None = None,
                 model_form: dict | None = None) -> list[Group]:
    """Groups of the declared inputs, in the order of ``spec``.

    spec: {name: {law: fit|printed|range, dist: uniform|normal (printed), low, high (range)}}.
    nominal: {name: value} the model's nominal values; printed: {name: h} the half-widths of
    the printed precision; fit_blocks: list of (names tuple, mean (k,), cov (k, k)) from the
    calibration artifacts (a name appears in at most one block); targets: {claim id: (value,
    tolerance)} of the calibration claims (law ``target``); model_form: {name: (low, high)} the
    identification's model-form ranges (law ``model_form``, :func:`model_form_ranges`).
    Raises ValueError naming the input and what is allowed.
    """
    targets = targets or {}
    where = "vertigo.uncertainty.inputs"
    block_of = {}
    for blk in fit_blocks:
        names, mean, cov = blk[:3]
        maps = tuple(blk[3]) if len(blk) > 3 else ("",) * len(names)
        for nm in names:
            block_of[nm] = (tuple(names), np.asarray(mean, float), np.asarray(cov, float), maps)
    groups, done = [], set()
    for name, s in spec.items():
        if name in done:
            continue
        law = s.get("law")
        if law not in LAWS:
            raise ValueError(f"{where}.{name}.law '{law}' is not known; allowed: {', '.join(LAWS)}")
        if law == "target":
            members = [name] if "group" not in s else [m for m, t in spec.items()
                                                      if t.get("law") == "target" and t.get("group") == s["group"]]
            for m in members:
                if m not in targets:
                    raise ValueError(f"{where}.{m}: law 'target' needs a calibration claim id; allowed: "
                                     f"{', '.join(sorted(targets)) or 'none'}")
            v = np.array([targets[m][0] for m in members])
            t = np.array([targets[m][1] for m in members])
            groups.append(Group(tuple(members), "uniform", low=v - t, high=v + t, law="target",
                                note=str(s.get("group", ""))))
            done.update(members)
            continue
        if name not in nominal:
            raise ValueError(f"{where}.{name}: no such model parameter; allowed: {', '.join(sorted(nominal))}")
        if law == "model_form":
            rng = (model_form or {}).get(name)
            if rng is None:
                raise ValueError(f"{where}.{name}: law 'model_form' needs the identification's model-form range "
                                 f"({name}_range in identified.nc, rerun the identify rule); ranges given for: "
                                 f"{', '.join(sorted(model_form or {})) or 'none'}")
            lo, hi = (float(x) for x in rng)
            if not lo < hi:
                raise ValueError(f"{where}.{name}: the model-form range [{lo}, {hi}] is empty")
            groups.append(Group((name,), "uniform", low=np.array([lo]), high=np.array([hi]), law="model_form",
                                note="model-form range of the identification (subset refits)"))
            done.add(name)
            continue
        if law == "fit":
            if name not in block_of:
                raise ValueError(f"{where}.{name}: law 'fit' needs a fit covariance, but no calibration artifact "
                                 f"gives one for {name} (fitted: {', '.join(sorted(block_of)) or 'none'})")
            names, mean, cov, maps = block_of[name]
            others = [n for n in names if n != name]
            for o in others:
                if spec.get(o, {}).get("law") != "fit":
                    raise ValueError(f"{where}.{name} is fitted jointly with {o}: declare {o} with law 'fit' too "
                                     f"(correlated fit parameters are sampled together)")
            if np.any(np.linalg.eigvalsh(0.5 * (cov + cov.T)) < -1e-12 * np.abs(cov).max()):
                raise ValueError(f"{where}.{name}: the fit covariance of {names} is not positive semidefinite")
            groups.append(Group(names, "normal", mean=mean, cov=0.5 * (cov + cov.T), law="fit", maps=maps))
            done.update(names)
        elif law == "printed":
            h = printed.get(name)
            if h is None or not h > 0:
                raise ValueError(f"{where}.{name}: law 'printed' needs a printed value; {name} has none")
            dist = s.get("dist", "uniform")
            v = float(nominal[name])
            if dist == "uniform":
                groups.append(Group((name,), "uniform", low=np.array([v - h]), high=np.array([v + h]), law="printed"))
            elif dist == "normal":
                groups.append(Group((name,), "normal", mean=np.array([v]), cov=np.array([[h * h / 3.0]]), law="printed"))
            else:
                raise ValueError(f"{where}.{name}.dist '{dist}' is not known; allowed: uniform, normal")
            done.add(name)
        else:
            lo, hi = s.get("low"), s.get("high")
            if lo is None or hi is None or not float(lo) < float(hi):
                raise ValueError(f"{where}.{name}: law 'range' needs low < high, got low={lo}, high={hi}")
            groups.append(Group((name,), "uniform", low=np.array([float(lo)]), high=np.array([float(hi)]),
                                law="range", note=str(s.get("note", ""))))
            done.add(name)
    return groups


def dimension(groups) -> int:
    return sum(len(g.names) for g in groups)


def transform(u: np.ndarray, groups) -> dict:
    """Map points u (n, d) of the unit hypercube to input values {name: (n,)} by inverse CDFs.

    A normal group of k inputs takes k columns: z = Phi^-1(u), x = mean + L z with L the
    Cholesky factor (or the symmetric square root, for a singular block) of its covariance.
    """
    u = np.asarray(u, dtype=float)
    if u.ndim != 2 or u.shape[1] != dimension(groups):
        raise ValueError(f"unit samples must have shape (n, {dimension(groups)}), got {u.shape}")
    out, j = {}, 0
    eps = 1e-12
    for g in groups:
        k = len(g.names)
        cols = np.clip(u[:, j:j + k], eps, 1 - eps)
        if g.kind == "uniform":
            x = g.low + cols * (g.high - g.low)
        else:
            z = norm.ppf(cols)
            x = g.mean + z @ _sqrt(g.cov).T
        for i, nm in enumerate(g.names):
            out[nm] = _apply_map(x[:, i], g.maps[i] if g.maps else "")
        j += k
    return out


def _apply_map(z, m: str):
    if m == "":
        return z.copy()
    if m == "exp":
        return np.exp(z)
    if m.startswith("negexp:"):
        return -(np.exp(z) - float(m.split(":", 1)[1]))
    if m == "nonpos":  # projection onto the feasible set of a bound-constrained fit (bound 0)
        return np.minimum(z, 0.0)
    if m == "pos":
        return np.maximum(z, np.finfo(float).tiny)
    raise ValueError(f"unknown parameter map '{m}'")


def _sqrt(cov):
    try:
        return np.linalg.cholesky(cov)
    except np.linalg.LinAlgError:
        w, v = np.linalg.eigh(cov)
        return v @ np.diag(np.sqrt(np.clip(w, 0, None)))


def unit_samples(n: int, d: int, seed: int, method: str = "lhs") -> np.ndarray:
    """n points in [0, 1)^d: 'lhs' (scipy.stats.qmc.LatinHypercube) or 'sobol' (scrambled Sobol)."""
    if method not in METHODS:
        raise ValueError(f"vertigo.uncertainty.method '{method}' is not known; allowed: {', '.join(METHODS)}")
    if not (isinstance(n, (int, np.integer)) and n >= 2):
        raise ValueError(f"vertigo.uncertainty.n_samples must be an integer >= 2, got {n}")
    if method == "lhs":
        return qmc.LatinHypercube(d=d, seed=np.random.default_rng(seed)).random(n)
    eng = qmc.Sobol(d=d, scramble=True, seed=np.random.default_rng(seed))
    m = int(np.ceil(np.log2(n)))
    return eng.random_base2(m)[:n]


def draw(groups, n: int, seed: int, method: str = "lhs") -> dict:
    """n input samples {name: (n,)} of the groups (deterministic for a seed)."""
    return transform(unit_samples(n, dimension(groups), seed, method), groups)


def chunk_slices(n: int, chunks: int) -> list[slice]:
    """Contiguous sample ranges of ``chunks`` near-equal chunks (the scatter of the propagation)."""
    if not (isinstance(chunks, (int, np.integer)) and 1 <= chunks <= n):
        raise ValueError(f"vertigo.uncertainty.chunks must be an integer in [1, n_samples={n}], got {chunks}")
    edges = np.linspace(0, n, chunks + 1).round().astype(int)
    return [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]


def model_inputs(params_cfg: dict, aero, propulsion, identified, coefficient_set: str):
    """(nominal, printed, fit_blocks) of every model parameter, from the config and the artifacts.

    params_cfg: the tagged ``vertigo.params`` block ({name: {value, unit, source, ...}});
    aero, propulsion, identified: the datasets of aero.nc, propulsion.nc, identified.nc.
    nominal: {name: value}; printed: {name: half-width} for the paper's printed values (config
    parameters with source paper, and the unfitted coefficients of the selected set, whose aero.nc
    stderr is half the last printed digit); fit_blocks: [(names, mean, cov)] from aero.nc
    ``covariance`` (fitted coefficients), propulsion.nc (k_N, eta) and identified.nc
    ``covariance_log`` (Iy, Cm_q jointly, normal in the fit's parameters log Iy, log(-Cm_q)).
    """
    from .calibrate import COEFFICIENTS, printed_precision

    nominal, printed, blocks = {}, {}, []
    for k, v in params_cfg.items():
        if isinstance(v, dict) and "value" in v:
            nominal[k] = float(v["value"])
            if v.get("source") == "paper":
                printed[k] = printed_precision(v["value"])
    sets = [str(s) for s in aero["set"].values]
    if coefficient_set not in sets:
        raise ValueError(f"vertigo.aero.coefficient_set '{coefficient_set}' is not in aero.nc ({', '.join(sets)})")
    a = aero.sel(set=coefficient_set)
    val = {c: float(a["value"].sel(coefficient=c)) for c in COEFFICIENTS}
    nominal.update(val)
    if "covariance" not in aero or "fitted" not in aero:
        raise ValueError("aero.nc has no 'covariance'/'fitted' variables: rerun the calibrate rule")
    fitted = {c: bool(a["fitted"].sel(coefficient=c)) for c in COEFFICIENTS}
    for c in COEFFICIENTS:
        if not fitted[c]:
            printed[c] = float(a["stderr"].sel(coefficient=c))
    cov = a["covariance"].values
    seen = set()
    for i, c in enumerate(COEFFICIENTS):  # connected blocks of the covariance among fitted coefficients
        if not fitted[c] or c in seen:
            continue
        block = [j for j, d in enumerate(COEFFICIENTS) if fitted[d] and (j == i or cov[i, j] != 0)]
        names = tuple(COEFFICIENTS[j] for j in block)
        seen.update(names)
        blocks.append((names, np.array([val[n] for n in names]), cov[np.ix_(block, block)]))
    for k in ("k_N", "eta"):
        nominal[k] = float(propulsion[k])
        blocks.append(((k,), np.array([nominal[k]]), np.array([[float(propulsion[f"{k}_stderr"]) ** 2]])))
    if propulsion.attrs.get("propeller_model") == "blade_element":   # issue 29: the hover power calibrates K_v
        nominal["kv"] = float(propulsion["motor_kv"])
        # the motor constants an input may draw (vtolstudy.vertigo.propagate.MOTOR_INPUTS; issue 29 item 3)
        nominal["motor_resistance"] = float(propulsion["motor_resistance"])
        nominal["motor_no_load_current"] = float(propulsion["motor_no_load_current"])
        blocks.append((("kv",), np.array([nominal["kv"]]), np.array([[float(propulsion["motor_kv_stderr"]) ** 2]])))
    if "covariance_log" not in identified:
        raise ValueError("identified.nc has no 'covariance_log' of (log Iy, log(-Cm_q)): rerun the identify rule")
    nominal["Iy"], nominal["Cm_q"] = float(identified["Iy"]), float(identified["Cm_q"])
    if int(identified.attrs.get("at_bound", 0)):
        # a fit stopped at a bound (e.g. Cm_q = 0): its log-space covariance is meaningless; the
        # estimator's law is the first-order normal projected onto the feasible set (Iy > 0, Cm_q <= 0)
        blocks.append((("Iy", "Cm_q"), np.array([nominal["Iy"], nominal["Cm_q"]]), identified["covariance"].values,
                       ("pos", "nonpos")))
    else:
        # the fit's own parameters (log Iy, log(-Cm_q + offset)) are normal: Iy stays > 0, Cm_q < 0
        off = float(identified["covariance_log"].attrs.get("log_offset", 1e-6))
        blocks.append((("Iy", "Cm_q"), np.array([np.log(nominal["Iy"]), np.log(-nominal["Cm_q"] + off)]),
                       identified["covariance_log"].values, ("exp", f"negexp:{off!r}")))
    return nominal, printed, blocks
