"""Per-step cost of the model core with a master's step lengths, side by side in one run.

A master that keeps time as t_k = t0 + k h passes steps of (k+1) h - k h, which differ from h (and from each
other) in their last bits.  The fast memory reuses its coefficients for substep lengths equal within 1e-8
relative, so these steps must cost what equal steps cost.  Measured here, interleaved in rounds so that the
load of a shared machine falls alike on each kind (CPU time of this thread, median of the rounds):

* equal steps of h = 1 ms;
* (k+1) h - k h steps from t0 = 1000 s (where they differ from h by about 1e-10 relative);
* 1 ms alternating with 1 ms + 1 ulp;

each as 20 000 steps of the core (QuarterCar.advance, mu 1.7, AVS, the default internal step: two substeps
per step), and the ratio of each to equal steps.  Goal: within 1.3x.

Run: ``python benchmarks/bench_step_lengths.py`` (about 30 s); writes benchmarks/results/step_lengths.json and .md.
"""
from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "fmu_src"))

from fosusp_fmu.packaging.pythonfmu_fmu import compile_kernel  # noqa: E402

compile_kernel()
from safoib_core.parameters import SuspensionParameters  # noqa: E402
from safoib_core.quarter_car import QuarterCar  # noqa: E402

H, STEPS, ROUNDS = 1e-3, 20_000, 7


def kinds() -> dict:
    k = np.arange(STEPS)
    start = 1000.0
    return {
        "equal": np.full(STEPS, H),
        "(k+1) h - k h from t0 = 1000 s": (start + (k + 1) * H) - (start + k * H),
        "1 ms alternating with 1 ms + 1 ulp": np.where(k % 2 == 0, H, math.nextafter(H, 1.0)),
    }


def cost_per_step(durations: np.ndarray) -> float:
    car = QuarterCar(SuspensionParameters(mu=1.7, lambda_max=0.2, lambda_min=0.05))
    road = 0.01 * np.sin(2 * np.pi * 3.0 * np.cumsum(durations))
    begin = time.thread_time()
    for x0, h in zip(road.tolist(), durations.tolist()):
        car.advance(x0, h)
    return (time.thread_time() - begin) / len(durations)


def main() -> None:
    cases = kinds()
    samples = {name: [] for name in cases}
    for r in range(ROUNDS):
        for name, durations in cases.items():
            samples[name].append(cost_per_step(durations))
        print(f"round {r + 1}/{ROUNDS}", flush=True)
    median = {name: float(np.median(values)) for name, values in samples.items()}
    base = median["equal"]
    result = {"load_average": os.getloadavg(), "rounds": ROUNDS, "steps": STEPS, "internal_step": 5e-4,
              "us_per_step": {name: 1e6 * value for name, value in median.items()},
              "ratio_to_equal": {name: value / base for name, value in median.items()}, "goal": 1.3}
    out = ROOT / "benchmarks" / "results"
    (out / "step_lengths.json").write_text(json.dumps(result, indent=2) + "\n")
    lines = ["# Per-step cost with a master's step lengths", "",
             f"Load average {result['load_average'][0]:.2f}; median of {ROUNDS} interleaved rounds of {STEPS} "
             "steps (CPU time, through ctypes).", "", "| steps | us per step | ratio to equal |", "|---|---|---|"]
    for name in cases:
        lines.append(f"| {name} | {result['us_per_step'][name]:.2f} | {result['ratio_to_equal'][name]:.3f} |")
    (out / "step_lengths.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
