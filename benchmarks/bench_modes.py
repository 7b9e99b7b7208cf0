"""Time modal_analysis and lqr_sweep per sweep point (plain script, not a test).

A random stable 5-state, 2-input model over 65 points (fixed seed); prints the
best of a few repeats in ms per point.  Run: python benchmarks/bench_modes.py
"""
import os
import time

import numpy as np
import xarray as xr

from vtolstudy.linear.lqr import lqr_sweep

from vtolstudy.linear.schedule import GainSchedule, frozen_point_check
from vtolstudy.linear.modes import modal_analysis

N_POINTS, N_STATE, N_INPUT, REPEATS = 65, 5, 2, 5


def model(seed=0):
    rng = np.random.default_rng(seed)
    M = rng.standard_normal((N_STATE, N_STATE))
    A0 = M - (np.max(np.linalg.eigvals(M).real) + 1.0) * np.eye(N_STATE)      # stable
    A1 = 0.1 * rng.standard_normal((N_STATE, N_STATE))
    B = rng.standard_normal((N_STATE, N_INPUT))
    V = 0.1 + 0.2 * np.arange(N_POINTS)
    A = np.stack([A0 + A1 * v / V[-1] for v in V])
    states = [f"x{i}" for i in range(N_STATE)]
    return xr.Dataset(
        {"A": (("V", "state", "state_in"), A), "B": (("V", "state", "input"), np.stack([B] * N_POINTS))},
        coords={"V": ("V", V, {"units": "m s-1"}), "state": states, "state_in": states,
                "input": [f"u{i}" for i in range(N_INPUT)]})


def best_ms(fn):
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * min(times)


def main():
    print("BLAS threads:", {k: os.environ.get(k, "unset") for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")},
          "(tiny-matrix LAPACK calls slow down badly with several BLAS threads on a loaded machine)")
    lin = model()
    Q, R = np.eye(N_STATE), np.eye(N_INPUT)
    assert np.all(np.linalg.eigvals(lin["A"].values).real < 0)
    t_modes = best_ms(lambda: modal_analysis(lin["A"]))
    t_lqr = best_ms(lambda: lqr_sweep(lin, Q, R))
    sched = GainSchedule.from_dataset(lqr_sweep(lin, Q, R))
    n_fine = (N_POINTS - 1) * 10 + 1
    t_fp = best_ms(lambda: frozen_point_check(lin["A"], lin["B"], sched))
    print(f"{N_POINTS} points, {N_STATE} states, {N_INPUT} inputs (best of {REPEATS})")
    print(f"modal_analysis      {t_modes / N_POINTS:8.3f} ms per point  ({t_modes:7.1f} ms total)")
    print(f"lqr_sweep           {t_lqr / N_POINTS:8.3f} ms per point  ({t_lqr:7.1f} ms total)")
    print(f"frozen_point_check  {t_fp / n_fine:8.3f} ms per fine point ({t_fp:7.1f} ms total, {n_fine} points)")


if __name__ == "__main__":
    main()
