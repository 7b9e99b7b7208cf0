"""Benchmarks of the Vertigo stages (measurements, not tests).

    python benchmarks/bench_vertigo.py              # in-process stages
    python benchmarks/bench_vertigo.py --pipeline   # also the whole pipeline in a temporary copy

Prints: trim sweep time per point; linearization and eigen-analysis time per
point; simulated seconds per wall-clock second of the transition; and, with
--pipeline, the wall time of `snakemake --cores 2` from scratch.
"""
import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from vtolstudy.vertigo.aero import WingCoefficients
from vtolstudy.linear.lqr import lqr_sweep
from vtolstudy.linear.schedule import GainSchedule
from vtolstudy.vertigo.dynamics import DynamicParams, linear_dataset
from vtolstudy.linear.modes import modal_analysis
from vtolstudy.vertigo.simulate import SimConfig, simulate_transition
from vtolstudy.vertigo.trim import VertigoParams, speed_grid, sweep, sweep_dataset

ROOT = Path(__file__).resolve().parent.parent


def best_of(fn, n=5):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pipeline", action="store_true")
    args = ap.parse_args()
    c = WingCoefficients(2.6, 1.25, 0.054, 0.29, 0.25, 0.4, 0.5428, 1.1, -0.32)
    p = VertigoParams(1.6, 9.81, 1.225, 0.5, 0.5, 0.145, 0.2, k_N=0.4437, eta=0.573)
    dyn = DynamicParams(0.057, -0.24)
    grid = speed_grid(0.1, 13.0, 0.2)
    t, pts = best_of(lambda: sweep(grid, p, c))
    print(f"trim sweep: {len(grid)} points in {t * 1e3:.1f} ms = {t / len(grid) * 1e3:.2f} ms/point "
          f"({sum(pt.converged for pt in pts)} converged)")
    trim = sweep_dataset(pts, p, c)
    t, lin = best_of(lambda: linear_dataset(trim, p, c, dyn))
    print(f"linearization (complex step): {t / len(grid) * 1e3:.2f} ms/point")
    t, _ = best_of(lambda: modal_analysis(lin["A"], lin["valid"]))
    print(f"modal analysis (eigen + tracking): {t / len(grid) * 1e3:.2f} ms/point")
    lqr = lqr_sweep(lin, np.diag([1.0, 1.0, 4.0, 100.0, 1e-4]), np.diag([0.04, 4.0]))
    sched = GainSchedule.from_dataset(lqr, lin)
    cfg = SimConfig(V_start=13.0, V_switch=3.0, ramp_duration=13.0, duration=25.0, actuator_tau=0.05)
    t, _ = best_of(lambda: simulate_transition(p, c, dyn, sched, cfg), n=2)
    print(f"transition simulation: {cfg.duration:.0f} s simulated in {t:.2f} s wall = "
          f"{cfg.duration / t:.1f} simulated s per wall-clock s")
    if args.pipeline:
        with tempfile.TemporaryDirectory() as tmp:
            for item in ("Snakefile", "config", "data", "workflow", "report", "vtolstudy"):
                src = ROOT / item
                (shutil.copytree if src.is_dir() else shutil.copy)(src, Path(tmp) / item)
            t = time.perf_counter()
            subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", "--quiet"], cwd=tmp, check=True)
            print(f"whole pipeline (snakemake --cores 2, from scratch): {time.perf_counter() - t:.1f} s")


if __name__ == "__main__":
    main()
