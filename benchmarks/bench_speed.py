"""Speed of the SAFOIBSuspension FMU against a trivial pythonfmu FMU: the current model beside earlier ones.

Measured in one run of this script, each model in a process of its own (two builds of one pythonfmu
model cannot share a process), each beside the trivial FMU in that process, interleaved so that the load
of a shared machine falls alike on every probe.  Models: the first release and the pure-Python core
before the compiled kernel (built by this script from their fmu_src/ in git, ``--earlier 7a2eedc 2bf6ae8``)
and the current FMU (dist/, its time stepping compiled: one foreign call per doStep).

* the host loop of a co-simulation master: per communication step of 1 ms, fmi2SetReal(x0), fmi2DoStep,
  fmi2GetReal(three outputs), through fmpy's wrappers, 1e5 steps in blocks; for a trivial pythonfmu FMU
  (one input copied to one output, read three times) and each model at the defaults (mu 1.7, AVS between
  lambda 0.1 and 0) and in the optimiser's corner (mu 1.95, lambda 0.5/0.2), internal step 0.5 ms (two
  substeps per step); and the trivial FMU's loop once more with the FMI functions called as the harness
  calls them (no fmpy wrapper, no declared argument types), which shows how much of a loop is the caller's;
* a 100 s class-C road run through the harness (``FmuSession.run``) for each model, recording every
  output (fmi2SetReal, fmi2GetReal, fmi2GetInteger, fmi2SetReal, fmi2DoStep per step), the Real outputs
  only (no fmi2GetInteger), and the three index outputs the optimiser and the sweeps read;
* the cost of each FMI call alone on the trivial FMU and on the current model, which shows the floor:
  pythonfmu's own cost per call (its C++ wrapper calling into Python), which no model can go below.

Costs are the CPU time of the measuring thread (the FMUs' Python code runs in it), medians over rounds; the
ratios to the trivial loop of the same process are what the numbers are for.  Prints a table and writes benchmarks/results/speed.json
and speed.md.

Usage:  python benchmarks/bench_speed.py [--steps 100000] [--rounds 5] [--earlier 7a2eedc 2bf6ae8]
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import argparse  # noqa: E402
import ctypes  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tarfile  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_fmu_step import Loaded, build_trivial  # noqa: E402
from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu, run_builder  # noqa: E402
from fosusp_fmu.fmi.session import INTEGER_OUTPUT_NAMES, OUTPUT_NAMES, FmuSession, undeclared_functions  # noqa: E402
from fosusp_fmu.roads import RandomRoad  # noqa: E402
from fosusp_fmu.suspension import Suspension  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
CLOCK = time.thread_time
STEP = 1e-3
THREE = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load")
HARNESS_ROUNDS = 3   # harness runs per output set, each followed by the trivial loop over as many steps
UNDECLARED = "trivial, called as the harness calls"
DESIGNS = {"defaults (mu 1.7, lambda 0.1/0)": {},
           "corner (mu 1.95, lambda 0.5/0.2)": {"mu": 1.95, "lambda_max": 0.5, "lambda_min": 0.2}}


def build_release(revision: str, folder: Path) -> Path:
    """Build the FMU of an earlier revision from its fmu_src/ in git, with pythonfmu in a fresh interpreter
    (the builder imports the model's script, and a second build in one process would import the first
    build's modules)."""
    folder.mkdir(parents=True, exist_ok=True)
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", revision, "fmu_src"],
                             check=True, capture_output=True).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    source = folder / "fmu_src"
    extras = [source / name for name in ("safoib_core", "fmi_description.py", "documentation") if (source / name).exists()]
    target = folder / "SAFOIBSuspension.fmu"
    run_builder(source / "safoib_fmu.py", target, extras, {})
    return target


def host_loop(fmu, vr: dict, outputs, steps: int, start: int) -> float:
    """CPU seconds per step of set x0 / doStep / get ``outputs`` over ``steps`` steps from step ``start``,
    through fmpy's wrappers (what a Python master written with fmpy does)."""
    set_real, get_real, do_step, c = fmu.fmi2SetReal, fmu.fmi2GetReal, fmu.fmi2DoStep, fmu.component
    x0_vr = (ctypes.c_uint * 1)(vr["x0"])
    x0 = (ctypes.c_double * 1)()
    out_vr = (ctypes.c_uint * len(outputs))(*[vr[o] for o in outputs])
    out = (ctypes.c_double * len(outputs))()
    n = len(outputs)
    begin = CLOCK()
    for k in range(start, start + steps):
        x0[0] = 0.01 * math.sin(2 * math.pi * 1.5 * (k + 0.5) * STEP)
        set_real(c, x0_vr, 1, x0)
        do_step(c, k * STEP, STEP, 1)
        get_real(c, out_vr, n, out)
    return (CLOCK() - begin) / steps


def host_loop_undeclared(fmu, vr: dict, outputs, steps: int, start: int) -> float:
    """:func:`host_loop` with the library's functions called as the harness calls them (no fmpy wrapper, no
    declared argument types, ready ctypes arguments): the share of the host loop that is the caller's."""
    set_real, get_real, do_step = undeclared_functions(fmu, "fmi2SetReal", "fmi2GetReal", "fmi2DoStep")
    c, one, n = ctypes.c_void_p(fmu.component), ctypes.c_size_t(1), ctypes.c_size_t(len(outputs))
    x0_vr = (ctypes.c_uint * 1)(vr["x0"])
    x0 = (ctypes.c_double * 1)()
    out_vr = (ctypes.c_uint * len(outputs))(*[vr[o] for o in outputs])
    out = (ctypes.c_double * len(outputs))()
    now, step = ctypes.c_double(), ctypes.c_double(STEP)
    begin = CLOCK()
    for k in range(start, start + steps):
        x0[0] = 0.01 * math.sin(2 * math.pi * 1.5 * (k + 0.5) * STEP)
        now.value = k * STEP
        set_real(c, x0_vr, one, x0)
        do_step(c, now, step, 1)
        get_real(c, out_vr, n, out)
    return (CLOCK() - begin) / steps


class _Parameters:
    """Parameters as FmuSession.run takes them, limited to what an FMU has (the first release lacks newer ones)."""

    def __init__(self, values: dict):
        self.values = values

    def as_dict(self) -> dict:
        return self.values


#: output sets of the harness runs: label -> the outputs recorded (those an FMU lacks are left out)
HARNESS_OUTPUTS = {"every output": OUTPUT_NAMES + INTEGER_OUTPUT_NAMES, "Real outputs": OUTPUT_NAMES,
                   "three index outputs": THREE}


def harness_run(path: Path, suspension: Suspension, road, outputs) -> float:
    """CPU seconds of one FmuSession.run over ``road`` recording ``outputs`` (those the FMU has)."""
    session = FmuSession(path)
    outputs = [o for o in outputs if o in session.vr]
    params = _Parameters({k: v for k, v in suspension.as_dict().items() if k in session.vr})
    begin = CLOCK()
    result = session.run(params, road, outputs=outputs)
    cost = CLOCK() - begin
    assert np.all(np.isfinite(result["body_acceleration"]))
    session.close()
    return cost


def call_costs(fmu, vr: dict, outputs, calls: int, start: int) -> dict:
    """CPU microseconds of each FMI call of the host loop alone over ``calls`` steps from step ``start``
    (fmi2GetReal after a doStep)."""
    set_real, get_real, do_step, c = fmu.fmi2SetReal, fmu.fmi2GetReal, fmu.fmi2DoStep, fmu.component
    x0_vr = (ctypes.c_uint * 1)(vr["x0"])
    x0 = (ctypes.c_double * 1)()
    out_vr = (ctypes.c_uint * len(outputs))(*[vr[o] for o in outputs])
    out = (ctypes.c_double * len(outputs))()
    spent = {"fmi2SetReal": 0.0, "fmi2DoStep": 0.0, "fmi2GetReal": 0.0}
    for k in range(calls):
        x0[0] = 0.01 * math.sin(2 * math.pi * 1.5 * (k + 0.5) * STEP)
        t0 = CLOCK()
        set_real(c, x0_vr, 1, x0)
        t1 = CLOCK()
        do_step(c, (start + k) * STEP, STEP, 1)
        t2 = CLOCK()
        get_real(c, out_vr, len(outputs), out)
        t3 = CLOCK()
        spent["fmi2SetReal"] += t1 - t0
        spent["fmi2DoStep"] += t2 - t1
        spent["fmi2GetReal"] += t3 - t2
    clock = CLOCK()
    for _ in range(calls):
        CLOCK()
    own = (CLOCK() - clock) / calls   # one clock reading, subtracted from each interval
    return {name: (total / calls - own) * 1e6 for name, total in spent.items()}


def measure(model: str, path: Path, steps: int, rounds: int) -> dict:
    """In this process: the trivial FMU and ``model`` (both designs) interleaved, then the call costs and the
    harness runs."""
    folder = Path(tempfile.mkdtemp(prefix="bench_speed_trivial_"))
    trivial, ours = Loaded(build_trivial(folder)), Loaded(path)
    probes = [("trivial", trivial, trivial.instance(), ("y", "y", "y"), host_loop),
              (UNDECLARED, trivial, trivial.instance(), ("y", "y", "y"), host_loop_undeclared)]
    for label, change in DESIGNS.items():
        params = {**Suspension().as_dict(), **change, "internal_step": 5e-4}
        probes.append((label, ours, ours.instance({k: v for k, v in params.items() if k in ours.vr}), THREE, host_loop))
    per_round = max(1, steps // rounds)
    costs = {label: [] for label, *_ in probes}
    for r in range(rounds + 1):   # round 0 warms up
        for label, ld, fmu, outputs, loop in probes:
            cost = loop(fmu, ld.vr, outputs, per_round, r * per_round)
            if r:
                costs[label].append(cost * 1e6)
        print(f"{model}: host loop round {r} of {rounds} done", file=sys.stderr, flush=True)
    trivial_us = float(np.median(costs["trivial"]))
    done = (rounds + 1) * per_round   # the steps every probe has made
    calls = {"trivial": call_costs(probes[0][2], trivial.vr, ("y", "y", "y"), per_round, done),
             "model (defaults)": call_costs(probes[2][2], ours.vr, THREE, per_round, done)}
    road = RandomRoad("C", speed=20.0, seed=1).sample_steps(STEP, 100.0)
    steps_run = road.midpoint.size
    runs = {label: [] for label in HARNESS_OUTPUTS}
    loop, position = probes[0][2], done + per_round   # the trivial instance and the step it is at
    for r in range(HARNESS_ROUNDS):
        for label, outputs in HARNESS_OUTPUTS.items():
            cpu = harness_run(path, Suspension(), road, outputs)
            # the trivial loop over as many steps right after the run, so that both see the same load
            trivial_s = host_loop(loop, trivial.vr, ("y", "y", "y"), steps_run, position)
            position += steps_run
            runs[label].append((cpu, cpu / (trivial_s * steps_run)))
        print(f"{model}: harness round {r + 1} of {HARNESS_ROUNDS} done", file=sys.stderr, flush=True)
    harness = {label: {"cpu_s": float(np.median([c for c, _ in v])),
                       "ratio_to_trivial_loop": float(np.median([q for _, q in v])),
                       "rounds": [{"cpu_s": c, "ratio": q} for c, q in v]} for label, v in runs.items()}
    return {"trivial_us_per_step": trivial_us, "trivial_us_rounds": costs["trivial"],
            "trivial_undeclared_us_per_step": float(np.median(costs[UNDECLARED])),
            "trivial_undeclared_us_rounds": costs[UNDECLARED],
            "designs": {label: {"us_per_step": float(np.median(v)), "ratio_to_trivial": float(np.median(v)) / trivial_us,
                                "us_rounds": v} for label, v in costs.items() if label not in ("trivial", UNDECLARED)},
            "call_us": calls, "harness_100s_class_c": harness, "steps": per_round * rounds}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="host-loop steps per probe")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds (the steps split over them)")
    parser.add_argument("--earlier", nargs="*", default=["7a2eedc", "2bf6ae8"],
                        help="git revisions of earlier models to compare with (default: the first release and the "
                             "pure-Python core)")
    parser.add_argument("--out", type=Path, default=RESULTS)
    parser.add_argument("--measure", nargs=2, metavar=("MODEL", "FMU"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.measure:   # a child process: measure one model, print JSON
        print(json.dumps(measure(args.measure[0], Path(args.measure[1]), args.steps, args.rounds)))
        return 0
    machine = {"platform": platform.platform(), "cpus": os.cpu_count(), "python": platform.python_version(),
               "numpy": np.__version__, "load_average_start": os.getloadavg()}
    folder = Path(tempfile.mkdtemp(prefix="bench_speed_"))
    paths = {f"git {rev}": build_release(rev, folder / rev) for rev in args.earlier}
    paths["current (compiled kernel)"] = ensure_fmu()
    models = {}
    for model, path in paths.items():
        child = subprocess.run([sys.executable, __file__, "--steps", str(args.steps), "--rounds", str(args.rounds),
                                "--measure", model, str(path)], check=True, capture_output=True, text=True)
        models[model] = json.loads(child.stdout)
        print(f"{model}: measured", flush=True)
    machine["load_average_end"] = os.getloadavg()
    results = {"machine": machine, "earlier_revisions": args.earlier, "models": models,
               "note": "thread CPU time; each model beside the trivial FMU in its own process"}
    text = report(results)
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "speed.json").write_text(json.dumps(results, indent=1) + "\n")
    (args.out / "speed.md").write_text(text + "\n")
    return 0


def report(results: dict) -> str:
    m = results["machine"]
    models = results["models"]
    lines = ["# Speed against a trivial pythonfmu FMU: the current model beside earlier ones", "",
             f"Machine: {m['platform']}, {m['cpus']} CPUs, Python {m['python']}, numpy {m['numpy']}; load average "
             f"{m['load_average_start'][0]:.2f} at start, {m['load_average_end'][0]:.2f} at end. Earlier models built "
             f"from git {', '.join(results['earlier_revisions'])} (the first release; the pure-Python core before "
             f"the compiled kernel).", "",
             "Host loop: 1 ms step, set x0, doStep (two 0.5 ms substeps), get three outputs; thread CPU time, median "
             "of interleaved rounds, each model beside the trivial FMU in its own process. Target: at most 2x "
             "the trivial FMU.", "",
             "| model | design | us / step | trivial us / step | ratio to trivial |", "|---|---|---:|---:|---:|"]
    for model, r in models.items():
        for label, row in r["designs"].items():
            lines.append(f"| {model} | {label} | {row['us_per_step']:.2f} | {r['trivial_us_per_step']:.2f} | "
                         f"{row['ratio_to_trivial']:.2f} |")
    current = list(models)[-1]
    calls = models[current]["call_us"]
    names = list(calls["trivial"])
    lines += ["", f"Each call alone (CPU us, {current}; fmi2GetReal of three outputs after a doStep): pythonfmu's "
              "own cost per call is the trivial FMU's, a floor no model goes below.", "",
              "| FMU | " + " | ".join(names) + " |", "|---|" + "---:|" * len(names)]
    for fmu, row in calls.items():
        lines.append(f"| {fmu} | " + " | ".join(f"{row[n]:.2f}" for n in names) + " |")
    lines += ["", "The trivial FMU's loop called as the harness calls the FMI functions (no fmpy wrapper, no declared "
              "argument types): " + ", ".join(f"{r['trivial_undeclared_us_per_step']:.2f} us against "
                                              f"{r['trivial_us_per_step']:.2f} us ({model} process)"
                                              for model, r in models.items()) + ".", ""]
    labels = list(HARNESS_OUTPUTS)
    lines += ["100 s class-C road at 1 ms through the harness (FmuSession.run, default SA-FOIB; every model driven "
              "by the current harness). Every output: fmi2SetReal(x0 at t_k), fmi2GetReal, fmi2GetInteger, "
              "fmi2SetReal(x0 held over the step), fmi2DoStep per step; Real outputs: no fmi2GetInteger; three "
              "index outputs: what the optimiser and the sweeps record. CPU s, and in brackets the ratio to the "
              "trivial loop over as many steps timed right after each run (medians of three rounds; target: at most 1.5x).", "",
              "| model | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    for model, r in models.items():
        row = r["harness_100s_class_c"]
        lines.append(f"| {model} | " + " | ".join(f"{row[k]['cpu_s']:.2f} ({row[k]['ratio_to_trivial_loop']:.2f}x)"
                                                  for k in labels) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
