"""Global sensitivity: Sobol first-order and total indices (SALib) with bootstrap intervals.

The factors are the independent groups of vtolstudy.vertigo.uncertainty (a jointly sampled
block of correlated fit parameters is one factor: Sobol indices need independent factors,
and a correlated block is sampled from independent normals through its Cholesky factor).
The Saltelli design (SALib.sample.sobol, first-order and total only: N (k + 2) model runs for
k factors and N base samples) is drawn in the unit hypercube and mapped to the inputs by
:func:`vtolstudy.vertigo.uncertainty.transform`, so the laws are exactly the propagation's.
"""
from __future__ import annotations

import numpy as np
import xarray as xr
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

from .uncertainty import dimension, transform


def problem(groups) -> dict:
    """The SALib problem: one unit-interval variable per scalar input, grouped by factor."""
    names, grp = [], []
    for g in groups:
        for nm in g.names:
            names.append(nm)
            grp.append(g.label)
    d = dimension(groups)
    prob = {"num_vars": d, "names": names, "bounds": [[0.0, 1.0]] * d}
    if len(set(grp)) < d:
        prob["groups"] = grp
    return prob


def design(groups, base_samples: int, seed: int):
    """(unit points (N (k + 2), d), input values {name: array}) of the Saltelli design.

    base_samples must be a power of 2 (Sobol-sequence balance)."""
    N = int(base_samples)
    if N < 2 or N & (N - 1):
        raise ValueError(f"vertigo.uncertainty.sobol.base_samples must be a power of 2 >= 2, got {base_samples}")
    u = sobol_sample.sample(problem(groups), N, calc_second_order=False, scramble=True, seed=seed)
    return u, transform(u, groups)


def factor_labels(groups) -> list[str]:
    return [g.label for g in groups]


def indices(groups, Y: np.ndarray, bootstrap: int = 200, conf_level: float = 0.95, seed: int = 0) -> dict:
    """Sobol indices of each output column of Y (n_runs, n_out) over the factors (the groups).

    Returns {S1, S1_conf, ST, ST_conf}: arrays (n_out, n_factor); *_conf is the half-width of
    the bootstrap confidence interval at conf_level. An output with a non-finite value in any
    run (a failed solve) gets NaN indices (SALib cannot drop runs from a Saltelli design).
    """
    Y = np.asarray(Y, dtype=float)
    if Y.ndim == 1:
        Y = Y[:, None]
    prob = problem(groups)
    k = len(groups)
    out = {key: np.full((Y.shape[1], k), np.nan) for key in ("S1", "S1_conf", "ST", "ST_conf")}
    for j in range(Y.shape[1]):
        y = Y[:, j]
        if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
            continue
        r = sobol_analyze.analyze(prob, y, calc_second_order=False, num_resamples=bootstrap,
                                  conf_level=conf_level, seed=seed, print_to_console=False)
        for key in out:
            out[key][j] = np.asarray(r[key], dtype=float)
    return out


def sobol_dataset(groups, outputs, Y, res, base_samples, bootstrap, conf_level, units=None) -> xr.Dataset:
    """sobol.nc: S1, ST and their bootstrap half-widths over (output, factor), with the run count
    and the number of failed runs of each output."""
    fac = factor_labels(groups)
    dims = ("output", "factor")
    Y = np.asarray(Y, dtype=float)
    ds = xr.Dataset(
        {
            "S1": (dims, res["S1"], {"units": "1", "long_name": "Sobol first-order index"}),
            "S1_conf": (dims, res["S1_conf"], {"units": "1", "long_name": f"half-width of the {conf_level:.0%} bootstrap interval of S1"}),
            "ST": (dims, res["ST"], {"units": "1", "long_name": "Sobol total index"}),
            "ST_conf": (dims, res["ST_conf"], {"units": "1", "long_name": f"half-width of the {conf_level:.0%} bootstrap interval of ST"}),
            "n_failed": ("output", (~np.isfinite(Y)).sum(axis=0), {"units": "1", "long_name": "runs without a value (failed solve or not reproducible)"}),
            "output_mean": ("output", np.nanmean(Y, axis=0), {"units": "output unit", "long_name": "mean over the design runs"}),
            "output_std": ("output", np.nanstd(Y, axis=0), {"units": "output unit", "long_name": "standard deviation over the design runs"}),
        },
        coords={"output": ("output", list(outputs)), "factor": ("factor", fac),
                "factor_law": ("factor", [g.law for g in groups])},
    )
    if units is not None:
        ds["output_unit"] = ("output", list(units))
    ds.attrs.update({"base_samples": int(base_samples), "runs": int(Y.shape[0]), "bootstrap": int(bootstrap),
                     "conf_level": float(conf_level), "method": "Saltelli design, Jansen/Saltelli estimators (SALib)"})
    return ds
