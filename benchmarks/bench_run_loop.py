"""The harness's run loop against a C master, and the control variate's variance reduction, in one run.

Part 1, the cost of one 100 s class-C record (ISO 8608 class C at 20 m/s, 1 ms steps, default parameters,
100 000 steps) on the native FMU, side by side in rounds (each round runs every row once, one after the
other, so the ratios are taken within a round; this machine's speed changes from one second to the next):

* ``FmuSession.run`` with the compiled stepping loop (:mod:`fosusp_fmu.fmi.stepping`), and with the Python
  loop, each reading the ten outputs the C host reads (four FMI calls per step: set x0, get, set x0,
  doStep), the three index outputs, and every output (twelve Real and three Integer: five calls per step);
  CPU time of this process for the whole run (instantiation, stepping, result arrays);
* the C host ``tests/c_host/host.c`` (``--timing``: processor time of its stepping loop: set x0, get the
  ten outputs, set x0, doStep per step) over as many steps, compiled as benchmarks/bench_native.py does.

The load average is recorded before and after.  Goal: the compiled loop within 1.5x of the C host.

Part 2, the control variate (:mod:`fosusp_fmu.indices.control_variate`) on the paper's design
(c = 1408.8, lambda_max = 0.0407, lambda_min = 0.0123, mu = 1.79) and on the default SA-FOIB: for
``--seeds`` records of 100 s (5 s transient, 19 batches of 5 s), the half-width of the 95 % interval of each
index's mean square without and with the controls (the P-FOIB at b_max; the P-FOIB and the traditional
suspension), the variance reduction (the square of their ratio) and the record length each needs for a
half-width of 1 % of the mean square (0.5 % on the RMS), scaled as 1/length from the 95 s window; and
the controlled estimates' spread over the records beside the standard error they state.

Usage:  python benchmarks/bench_run_loop.py [--rounds 7] [--seeds 8]
Prints tables and writes benchmarks/results/run_loop.json and run_loop.md.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import shutil  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

from bench_native import HOST_OUTPUTS, c_master, compile_host  # noqa: E402
from fosusp_fmu.fmi.session import FmuSession  # noqa: E402
from fosusp_fmu.packaging.native_fmu import NATIVE_NAME, ensure_native_fmu  # noqa: E402
from fosusp_fmu.packaging.stepping_loop import build_stepping_loop  # noqa: E402
from fosusp_fmu.performance import INDICES  # noqa: E402
from fosusp_fmu.roads import RandomRoad  # noqa: E402
from fosusp_fmu.studies.controlled_rms import controlled_random_rms  # noqa: E402
from fosusp_fmu.suspension import Suspension  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
RECORD, STEP, TRANSIENT = 100.0, 1e-3, 5.0
TARGET_RELATIVE_HALF_WIDTH = 0.01   # of the mean square (0.5 % on the RMS)
DESIGNS = {"paper": Suspension(c=1408.8, lambda_max=0.0407, lambda_min=0.0123, mu=1.79), "default": Suspension()}
CONTROL_SETS = {"passive": ("passive",), "passive+traditional": ("passive", "traditional")}
OUTPUT_SETS = {"host_outputs": HOST_OUTPUTS, "index_outputs": INDICES, "every_output": None}


def loop_rounds(compiled: FmuSession, python: FmuSession, host: Path, road, rounds: int) -> dict:
    """CPU seconds per 100 s run, round by round, and the per-round ratios to the C host."""
    cpu = {f"{loop}_{outputs}": [] for loop in ("compiled", "python") for outputs in OUTPUT_SETS}
    cpu["c_host"] = []
    for _ in range(rounds):
        for loop, session in (("compiled", compiled), ("python", python)):
            for name, outputs in OUTPUT_SETS.items():
                begin = time.process_time()
                session.run(Suspension(), road, **({"outputs": outputs} if outputs else {}))
                cpu[f"{loop}_{name}"].append(time.process_time() - begin)
        master = c_master(host, compiled, NATIVE_NAME, {"PATH": "/usr/bin:/bin"}, 1)
        cpu["c_host"].append(master["cpu_us"] * 1e-6 * road.midpoint.size)
    ratios = {f"{name}_over_c_host": np.divide(v, cpu["c_host"]) for name, v in cpu.items() if name != "c_host"}
    ratios["python_over_compiled_host_outputs"] = np.divide(cpu["python_host_outputs"], cpu["compiled_host_outputs"])
    summary = lambda v: {"median": float(np.median(v)), "min": float(np.min(v)), "max": float(np.max(v))}  # noqa: E731
    return {"cpu_s": {k: summary(v) for k, v in cpu.items()}, "ratios": {k: summary(v) for k, v in ratios.items()}}


def control_variate(session: FmuSession, seeds: int) -> dict:
    """Per design and control set: median over seeds of each index's plain and controlled half-widths."""
    out = {}
    for design, suspension in DESIGNS.items():
        for controls_name, controls in CONTROL_SETS.items():
            rows = {name: {"plain": [], "controlled": [], "mean_square": [], "standard_error": []} for name in INDICES}
            for seed in range(seeds):
                road = RandomRoad("C", speed=20.0, seed=100 + seed)
                estimates = controlled_random_rms(session, suspension, road, STEP, RECORD, TRANSIENT, controls)
                for name, e in estimates.items():
                    rows[name]["plain"].append(e.plain_half_width / e.mean_square)
                    rows[name]["controlled"].append(e.half_width / e.mean_square)
                    rows[name]["mean_square"].append(e.mean_square)
                    rows[name]["standard_error"].append(e.half_width / stats.t.ppf(0.975, e.dof) / e.mean_square)
                batches = e.batches
            window = RECORD - TRANSIENT
            table = {}
            for name, r in rows.items():
                plain, controlled = float(np.median(r["plain"])), float(np.median(r["controlled"]))
                table[name] = {
                    "relative_half_width_plain": plain, "relative_half_width_controlled": controlled,
                    "variance_reduction": (plain / controlled) ** 2,
                    "record_s_plain": TRANSIENT + window * (plain / TARGET_RELATIVE_HALF_WIDTH) ** 2,
                    "record_s_controlled": TRANSIENT + window * (controlled / TARGET_RELATIVE_HALF_WIDTH) ** 2,
                    # the controlled estimates' spread over the records against the standard error they state
                    "spread_controlled": float(np.std(r["mean_square"], ddof=1) / np.mean(r["mean_square"])),
                    "stated_standard_error": float(np.median(r["standard_error"])),
                }
            out[f"{design}/{controls_name}"] = {"batches": batches, "indices": table}
            print(design, controls_name, {k: round(v["variance_reduction"], 1) for k, v in table.items()}, flush=True)
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7, help="rounds of the loop comparison (medians kept)")
    parser.add_argument("--seeds", type=int, default=8, help="records per design for the control variate")
    args = parser.parse_args(argv)
    build_stepping_loop()
    native = ensure_native_fmu()
    road = RandomRoad("C", speed=20.0, seed=11).sample_steps(STEP, RECORD)
    results = {"machine": platform.platform(), "python": sys.version.split()[0], "cpus": os.cpu_count(),
               "rounds": args.rounds, "load_average_before": list(os.getloadavg())}
    scratch = Path(tempfile.mkdtemp(prefix="bench_run_loop_"))
    try:
        host = compile_host(scratch)
        with FmuSession(native, stepping="compiled") as compiled, FmuSession(native, stepping="python") as python:
            results["run_loop"] = loop_rounds(compiled, python, host, road, args.rounds)
            results["load_average_after_loops"] = list(os.getloadavg())
            print("CPU s per 100 s run:", {k: round(v["median"], 4) for k, v in results["run_loop"]["cpu_s"].items()})
            print("ratios:", {k: round(v["median"], 3) for k, v in results["run_loop"]["ratios"].items()}, flush=True)
            results["seeds"] = args.seeds
            results["control_variate"] = control_variate(compiled, args.seeds)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    results["load_average_after"] = list(os.getloadavg())
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "run_loop.json").write_text(json.dumps(results, indent=2) + "\n")
    (RESULTS / "run_loop.md").write_text(report(results))
    print(f"wrote {RESULTS / 'run_loop.json'} and {RESULTS / 'run_loop.md'}")
    return 0


def report(r: dict) -> str:
    loads = lambda v: ", ".join(f"{x:.2f}" for x in v)  # noqa: E731
    lines = ["# The harness's run loop against a C master; the control variate's variance reduction", "",
             f"Machine: {r['machine']} ({r['cpus']} CPUs), Python {r['python']}; load average (1, 5, 15 min) "
             f"{loads(r['load_average_before'])} before, {loads(r['load_average_after_loops'])} after the loops, "
             f"{loads(r['load_average_after'])} at the end.", "",
             f"## One 100 s class-C record on the native FMU (100 000 steps of 1 ms), CPU seconds, {r['rounds']} rounds",
             "", "| run | median | min | max |", "|---|---|---|---|"]
    lines += [f"| {k} | {v['median']:.4f} | {v['min']:.4f} | {v['max']:.4f} |" for k, v in r["run_loop"]["cpu_s"].items()]
    lines += ["", "host_outputs: the ten outputs the C host reads (the same four FMI calls per step); index_outputs: "
              "the three indices; every_output: twelve Real and three Integer outputs (five calls per step). "
              "c_host: the C host's stepping loop alone.", "",
              "Ratios within a round:", "", "| ratio | median | min | max |", "|---|---|---|---|"]
    lines += [f"| {k} | {v['median']:.3f} | {v['min']:.3f} | {v['max']:.3f} |" for k, v in r["run_loop"]["ratios"].items()]
    batches = sorted({v["batches"] for v in r["control_variate"].values()})
    lines += ["", f"## Control variate: 95 % half-width of the mean square, relative, median of {r['seeds']} records "
              f"of 100 s (5 s transient, {', '.join(map(str, batches))} batches)", "",
              f"Record needed for a half-width of {TARGET_RELATIVE_HALF_WIDTH:.0%} of the mean square "
              f"({TARGET_RELATIVE_HALF_WIDTH / 2:.1%} on the RMS), scaled as 1/length from the 95 s window (an "
              f"extrapolation below 100 s: a record that short has fewer batches of 5 s, so a wider t quantile).  "
              f"Spread: the controlled estimates' standard deviation over the records, against the standard error "
              f"they state (half-width / t quantile, median), both relative to the mean square.", "",
              "| design / controls | index | plain | controlled | variance reduction | record plain [s] | "
              "record controlled [s] | spread | stated |", "|---|---|---|---|---|---|---|---|---|"]
    for key, entry in r["control_variate"].items():
        for name, v in entry["indices"].items():
            lines.append(f"| {key} | {name} | {v['relative_half_width_plain']:.2%} | "
                         f"{v['relative_half_width_controlled']:.2%} | {v['variance_reduction']:.1f} | "
                         f"{v['record_s_plain']:.0f} | {v['record_s_controlled']:.0f} | "
                         f"{v['spread_controlled']:.2%} | {v['stated_standard_error']:.2%} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
