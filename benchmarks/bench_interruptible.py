"""Cost of the command line's step hook: the same 20 s class-C run through a plain FmuSession and through
an InterruptibleSession (which checks for Ctrl-C and feeds a progress bar between two FMI calls every
REPORT_EVERY steps).

Usage:  python benchmarks/bench_interruptible.py [--repeats N]
The two sessions alternate, so load changes hit both alike; the best of N runs of each is reported.
Prints a table and writes benchmarks/results/interruptible.json and interruptible.md.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu
from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.fmi.interruptible import InterruptibleSession
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension

RESULTS = Path(__file__).resolve().parent / "results"
STEP, DURATION = 1e-3, 20.0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs of each session (default 5)")
    args = parser.parse_args(argv)
    fmu = ensure_fmu()
    road = RandomRoad("C", speed=20.0, seed=0).sample_steps(STEP, DURATION)
    steps = round(DURATION / STEP)
    bar_calls = []
    sessions = {"FmuSession": FmuSession(fmu), "InterruptibleSession": InterruptibleSession(fmu, bar_calls.append)}
    times = {name: [] for name in sessions}
    load_before = os.getloadavg()[0]
    for _ in range(args.repeats):
        for name, session in sessions.items():
            start = time.perf_counter()
            session.run(Suspension(), road)
            times[name].append(time.perf_counter() - start)
    load_after = os.getloadavg()[0]
    for session in sessions.values():
        session.close()
    per_step = {name: min(t) / steps * 1e6 for name, t in times.items()}
    result = {"run": f"{DURATION:g} s class-C road at {STEP:g} s ({steps} steps), default SA-FOIB",
              "repeats": args.repeats, "seconds": times, "best_us_per_step": per_step,
              "hook_us_per_step": per_step["InterruptibleSession"] - per_step["FmuSession"],
              "load_average_1min": [load_before, load_after], "cpus": os.cpu_count(), "python": platform.python_version()}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "interruptible.json").write_text(json.dumps(result, indent=2) + "\n")
    lines = [f"# Step hook of InterruptibleSession ({result['run']})", "",
             f"Best of {args.repeats} alternating runs each; 1-min load average {load_before:.2f} before, "
             f"{load_after:.2f} after, {os.cpu_count()} CPUs.", "",
             "| session | best [us per step] | all runs [s] |", "|---|---|---|"]
    lines += [f"| {name} | {per_step[name]:.2f} | {', '.join(f'{t:.3f}' for t in times[name])} |" for name in times]
    lines += ["", f"Hook cost: {result['hook_us_per_step']:+.2f} us per step."]
    (RESULTS / "interruptible.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
