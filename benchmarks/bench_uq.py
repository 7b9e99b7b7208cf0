"""Benchmarks of the uncertainty stage (measurements, not tests).

    python benchmarks/bench_uq.py [--samples 1000]

Prints, side by side in one run: the scalar trim solver (vtolstudy.vertigo.trim.sweep)
per point and the batched trim (vtolstudy.vertigo.batch.sweep_batch) per point over
`--samples` parameter samples, the speed-up; then the whole propagation (trim sweep,
linearization, modes, LQR closed loops) of `--samples` samples over the 66-speed grid; then the
calibration-consistent design of issue 18 (targets drawn, calibrated parameters re-solved per sample).
"""
import argparse
import time
from dataclasses import replace

import numpy as np

from vtolstudy.vertigo import batch
from vtolstudy.vertigo.aero import WingCoefficients
from vtolstudy.vertigo.trim import VertigoParams, speed_grid, sweep

COEF = WingCoefficients(Kp=2.6, Kv=1.25, CD0=0.054, Ki=0.29, xp=0.25, xe=0.4, chord=0.54, CL_dm=1.1, Cm_dm=-0.32)
PARAMS = VertigoParams(mass=1.6, g=9.81, rho=1.225, prop_diameter=0.5, ref_length=0.5, x_cg=0.145,
                       x_prop=0.2, k_N=0.44, eta=0.57, lift_law="linear")


def samples(n, seed=1):
    rng = np.random.default_rng(seed)
    c = replace(COEF, Kp=2.6 + rng.uniform(-0.05, 0.05, n), Kv=1.25 + rng.uniform(-0.005, 0.005, n),
                chord=0.54 + rng.normal(0, 0.01, n))
    p = batch.BatchParams.from_scalar(PARAMS, n, k_N=0.44 + rng.normal(0, 0.03, n), x_prop=rng.uniform(0.15, 0.25, n))
    return p, c


def bench_trim(n):
    grid = speed_grid(0.1, 13.0, 0.2)
    p, c = samples(n)
    n_scalar = min(n, 20)
    t, tc = time.perf_counter(), time.process_time()
    for j in range(n_scalar):
        sweep(grid, replace(PARAMS, k_N=float(p.k_N[j]), x_prop=float(p.x_prop[j])),
              replace(COEF, Kp=float(c.Kp[j]), Kv=float(c.Kv[j]), chord=float(c.chord[j])))
    ts, tsc = ((time.perf_counter() - t) / (n_scalar * grid.size), (time.process_time() - tc) / (n_scalar * grid.size))
    t, tc = time.perf_counter(), time.process_time()
    out = batch.sweep_batch(grid, p, c, n)
    tb, tbc = (time.perf_counter() - t) / (n * grid.size), (time.process_time() - tc) / (n * grid.size)
    print(f"trim, scalar  : {ts * 1e3:8.4f} ms per point wall, {tsc * 1e3:8.4f} ms CPU ({n_scalar} samples x {grid.size} speeds)")
    print(f"trim, batched : {tb * 1e3:8.4f} ms per point wall, {tbc * 1e3:8.4f} ms CPU ({n} samples x {grid.size} speeds), "
          f"{int(out['converged'].sum())}/{out['converged'].size} converged")
    print(f"speed-up      : {ts / tb:8.1f} x per point (wall), {tsc / tbc:8.1f} x (CPU)")


def bench_propagation(n):
    from dataclasses import asdict

    from vtolstudy.vertigo.extract import EXTRACTORS
    from vtolstudy.vertigo.propagate import PHYSICAL, propagate
    from vtolstudy.vertigo.uq_claims import sample_claims

    grid = speed_grid(0.1, 13.0, 0.2)
    p, c = samples(n)
    values = {"k_N": p.k_N, "x_prop": p.x_prop, "Kp": c.Kp, "Kv": c.Kv, "chord": c.chord}
    nominal = {**{k: getattr(PARAMS, k) for k in PHYSICAL}, **asdict(COEF), "Iy": 0.05, "Cm_q": -2.0}
    Q, R = np.diag([1.0, 1.0, 4.0, 100.0, 1e-4]), np.diag([0.04, 4.0])
    t, tc = time.perf_counter(), time.process_time()
    ds = propagate(values, nominal, grid, Q, R)
    t1, tc1 = time.perf_counter(), time.process_time()
    sample_claims(ds, EXTRACTORS)
    t2, tc2 = time.perf_counter(), time.process_time()
    print(f"propagation   : {t1 - t:8.2f} s wall, {tc1 - tc:8.2f} s CPU for {n} samples x {grid.size} speeds "
          f"(trim, linearization, modes, LQR); claim values {t2 - t1:.2f} s wall, {tc2 - tc1:.2f} s CPU")


def bench_recalibrated(n):
    """The calibration-consistent design (issue 18): targets drawn, chord, k_N, eta, Iy, Cm_q re-solved
    per sample, then the propagation on the re-solve's own sweep (the uq_chunk work, without I/O)."""
    from dataclasses import asdict

    from vtolstudy.vertigo.extract import EXTRACTORS
    from vtolstudy.vertigo.propagate import PHYSICAL, propagate
    from vtolstudy.vertigo.recalibrate import FitSettings, recalibrate
    from vtolstudy.vertigo.uq_claims import sample_claims

    grid = speed_grid(0.1, 13.0, 0.2)
    rng = np.random.default_rng(2)
    targets = {"V001-CM-ZERO": (15.0, 2.0), "V001-DM-MAX": (14.0, 2.0), "V001-P-HOVER": (170.0, 0.5),
               "V001-EIG13-1": (-9.9, 0.05), "V001-EIG13-2": (5.98, 0.005), "V001-EIG13-3RE": (-0.46, 0.005),
               "V001-EIG13-3IM": (1.13, 0.005)}
    values = {k: rng.uniform(v - t, v + t, n) for k, (v, t) in targets.items()}
    values.update(x_prop=rng.uniform(0.15, 0.25, n), Kp=2.6 + rng.uniform(-0.05, 0.05, n))
    nominal = {**{k: getattr(PARAMS, k) for k in PHYSICAL}, **asdict(COEF), "Iy": 0.056, "Cm_q": -0.01}
    s = FitSettings((0.15, 0.9), (0.0, 3.0), (0.005, 0.5), (-50.0, 0.0), 13.0)
    Q, R = np.diag([1.0, 1.0, 4.0, 100.0, 1e-4]), np.diag([0.04, 4.0])
    t, tc = time.perf_counter(), time.process_time()
    full, rec, sw = recalibrate(values, nominal, grid, targets, s)
    t1, tc1 = time.perf_counter(), time.process_time()
    ds = propagate(full, nominal, grid, Q, R, sweep=sw)
    t2, tc2 = time.perf_counter(), time.process_time()
    sample_claims(ds, EXTRACTORS)
    t3, tc3 = time.perf_counter(), time.process_time()
    print(f"re-solve      : {t1 - t:8.2f} s wall, {tc1 - tc:8.2f} s CPU for {n} samples ({', '.join(rec['solved'])}; "
          f"{int(rec['converged'].all(axis=1).sum())}/{n} converged)")
    print(f"propagation   : {t2 - t1:8.2f} s wall, {tc2 - tc1:8.2f} s CPU on the re-solve's sweep; claim values "
          f"{tc3 - tc2:.2f} s CPU; total {tc3 - tc:.2f} s CPU")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1000)
    args = ap.parse_args()
    bench_trim(args.samples)
    bench_propagation(args.samples)
    bench_recalibrated(args.samples)


if __name__ == "__main__":
    main()
