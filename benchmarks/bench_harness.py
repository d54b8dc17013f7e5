"""Harness benchmark: a 60-point frequency sweep and a 100 s class-C run through the FMU, timed on this
machine, plus the accuracy of the random-road RMS against the exact solution on the same runs.

Usage:  python benchmarks/bench_harness.py [--workers N]
Prints a table and writes benchmarks/results/harness.json and harness.md.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import time
from pathlib import Path

import numpy as np

from fosusp_fmu.analytical import lyapunov_rms, random_rms
from fosusp_fmu.studies.batch import Task, default_workers, run_many
from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu
from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.indices import INDICES, index_rms
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension
from fosusp_fmu.studies.sweeps import frequency_sweep

RESULTS = Path(__file__).resolve().parent / "results"


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return value, time.perf_counter() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=default_workers(), help="worker processes for the sweep")
    args = parser.parse_args(argv)
    ensure_fmu()
    load_start = os.getloadavg()[0]
    rows = {}

    sweep, wall = timed(lambda: frequency_sweep(Suspension(), np.geomspace(0.5, 20.0, 60), workers=args.workers))
    rows["sweep_60_frequencies_s"] = wall
    rows["sweep_workers"] = args.workers
    rows["sweep_simulated_s"] = float(sum(max(4.0, 10 / f) + max(4, math.ceil(2 * f)) / f for f in sweep.frequency))

    road = RandomRoad("C", speed=20.0, seed=1)
    with FmuSession() as session:
        for label, step in (("class_c_100s_at_1ms_s", 1e-3), ("class_c_100s_at_0.5ms_s", 5e-4)):
            samples = road.sample_steps(step, 100.0)
            result, wall = timed(lambda: session.run(Suspension(), samples))
            rows[label] = wall
            rows[label[:-2] + "_us_per_step"] = wall / (samples.time.size - 1) * 1e6

    accuracy = []
    cases = [("traditional (lambda = 0)", Suspension().traditional(), lyapunov_rms),
             ("P-FOIB lambda = 0.1, mu = 1.7", Suspension(lambda_max=0.1, lambda_min=0.1, control=0), random_rms)]
    for label, s, exact_fn in cases:
        tasks = [Task(s, RandomRoad("C", seed=seed), 1e-3, 105.0, outputs=INDICES) for seed in range(8)]
        runs = run_many(tasks, workers=args.workers, description=label)
        pooled = {n: math.sqrt(np.mean([index_rms({"time": r.time, **r.outputs}, 5.0).as_dict()[n] ** 2
                                        for r in runs])) for n in INDICES}
        exact = exact_fn(s, RandomRoad("C")).as_dict()
        accuracy.append({"case": label, "fmu_rms_8x100s": pooled, "exact_rms": exact,
                         "relative_difference": {n: pooled[n] / exact[n] - 1.0 for n in INDICES}})

    load = (round(load_start, 2), round(os.getloadavg()[0], 2))
    report = {"machine": {"python": platform.python_version(), "cpu_count": default_workers(),
                          "platform": platform.platform(), "load_average_start_end": load},
              "timings": rows, "rms_accuracy": accuracy}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "harness.json").write_text(json.dumps(report, indent=2) + "\n")
    lines = ["# Harness benchmark", "", f"Python {platform.python_version()}, {default_workers()} CPUs, "
             f"{platform.platform()}; load average {load[0]} at start, {load[1]} at end (shared machine: wall "
             f"times scale with it)", "", "| measurement | value |", "|---|---|"]
    lines += [f"| {k} | {v:.3f} |" if isinstance(v, float) else f"| {k} | {v} |" for k, v in rows.items()]
    lines += ["", "RMS on class-C roads (8 realisations of 100 s after 5 s, step 1 ms) against the exact solution:",
              "", "| case | index | FMU | exact | difference |", "|---|---|---|---|---|"]
    for a in accuracy:
        for n in INDICES:
            lines.append(f"| {a['case']} | {n} | {a['fmu_rms_8x100s'][n]:.6g} | {a['exact_rms'][n]:.6g} | "
                         f"{a['relative_difference'][n]:+.3%} |")
    (RESULTS / "harness.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
