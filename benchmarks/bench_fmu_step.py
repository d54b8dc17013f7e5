"""FMU step benchmark: SAFOIBSuspension's cost per internal step through fmpy against a trivial pythonfmu FMU,
and a 1e6-step FMU run (cost per step at 1e4, 1e5 and 1e6 steps, resident memory, state size).

Measured in one run of this script, in this process, with the same host loop for both FMUs (a Python
master's loop: set x0, fmi2DoStep, get one output, through fmpy's ctypes wrappers):

* a trivial pythonfmu FMU, built by this script into a temporary folder from a slave class with one
  input and one output whose do_step only copies one to the other: the floor that pythonfmu and fmpy
  put under any Python FMU;
* SAFOIBSuspension at 1, 2, 20 and 200 internal steps per communication step (internal_step 1 ms and
  the default 0.5 ms), for the default SA-FOIB (AVS, mu = 1.7, fast memory), passive, and mu = 2
  (no fractional memory); a straight-line fit of the cost per call against the substep count splits
  it into a per-call part and a per-substep part (the compiled kernel's work per substep, the same
  for every substep);
* the model core alone (QuarterCar.advance without FMI) for the same configurations;
* a run of 1e6 communication steps of 1 ms (internal_step 1 ms, default parameters, harmonic road).

Costs are the CPU time of this thread (time.thread_time; the FMU's Python code runs in the calling
thread), medians over blocks of calls: on a shared machine the wall time also counts the time other
processes held the CPU (wall times are recorded beside).  BLAS runs single-threaded (OPENBLAS_NUM_THREADS etc. = 1 unless set).

Usage:  python benchmarks/bench_fmu_step.py [--long-steps 1000000]
Prints tables and writes benchmarks/results/fmu_step.json and fmu_step.md.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import argparse  # noqa: E402
import ctypes  # noqa: E402
import gc  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import shutil  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import textwrap  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "fmu_src"))

from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi1 import calloc, free  # noqa: E402
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,  # noqa: E402
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy  # noqa: E402

from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu  # noqa: E402
from fosusp_fmu.fmi.pythonfmu_exit import finalize_at_exit  # noqa: E402
from fosusp_fmu.suspension import Suspension  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
BLOCKS = 5
ROUNDS = 7
CLOCK = time.thread_time   # CPU time of this thread (see the module docstring)

TRIVIAL_SLAVE = textwrap.dedent('''
    from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


    class Trivial(Fmi2Slave):
        """One input copied to one output: the least a pythonfmu FMU can do per step."""

        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            self.x0 = 0.0
            self.y = 0.0
            self.register_variable(Real("x0", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
            self.register_variable(Real("y", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

        def do_step(self, current_time, step_size):
            self.y = self.x0
            return True
''')

LOG: list = []
_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = fmi2CallbackLoggerTYPE(lambda c, n, s, cat, msg: LOG.append(msg.decode("utf-8", "replace")))
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(ctypes.byref(_CALLBACKS))  # once per process: fmpy's proxy keeps a single logger


class Loaded:
    """An FMU extracted and its library loaded once; ``instance(params)`` gives an initialised instance."""

    def __init__(self, path: Path):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        finalize_at_exit()   # pythonfmu's library would write into freed memory at process exit
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.instances = []

    def instance(self, params=None) -> FMU2Slave:
        fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                        modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="bench")
        fmu.instantiate(loggingOn=True, callbacks=_CALLBACKS)
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        for name, value in (params or {}).items():
            if self.types[name] == "Integer":
                fmu.setInteger([self.vr[name]], [int(value)])
            else:
                fmu.setReal([self.vr[name]], [float(value)])
        fmu.exitInitializationMode()
        self.instances.append(fmu)  # kept: the library must outlive every instance
        return fmu

    @staticmethod
    def free(fmu: FMU2Slave) -> None:
        fmu.terminate()
        fmu.fmi2FreeInstance(fmu.component)


def road(t: float) -> float:
    return 0.01 * math.sin(2 * math.pi * 1.5 * t)


def time_calls(fmu: FMU2Slave, x0_ref: int, out_ref: int, step: float, calls: int, blocks: int = BLOCKS,
               start: int = 0):
    """Median CPU cost [s] of one host step (set x0, doStep, get one output) over ``blocks`` blocks of ``calls``;
    also the blocks' costs and the next step index (the wall time of the last block goes to WALL)."""
    set_real, get_real, do_step, c = fmu.fmi2SetReal, fmu.fmi2GetReal, fmu.fmi2DoStep, fmu.component
    x0_vr = (ctypes.c_uint * 1)(x0_ref)
    out_vr = (ctypes.c_uint * 1)(out_ref)
    x0_value = (ctypes.c_double * 1)()
    out_value = (ctypes.c_double * 1)()
    per_block, wall = [], []
    k = start
    for _ in range(blocks):
        begin, begin_wall = CLOCK(), time.perf_counter()
        for _ in range(calls):
            x0_value[0] = road((k + 0.5) * step)
            set_real(c, x0_vr, 1, x0_value)
            do_step(c, k * step, step, 1)
            get_real(c, out_vr, 1, out_value)
            k += 1
        per_block.append((CLOCK() - begin) / calls)
        wall.append((time.perf_counter() - begin_wall) / calls)
    WALL[:] = wall
    return float(np.median(per_block)), per_block, k


WALL: list = []   # wall time per call of the blocks of the last time_calls


def build_trivial(folder: Path) -> Path:
    from pythonfmu import FmuBuilder
    script = folder / "trivial.py"
    script.write_text(TRIVIAL_SLAVE)
    return Path(FmuBuilder.build_FMU(script, dest=folder))


def core_block(car, step: float, calls: int, k: int):
    """CPU cost [s] per call of QuarterCar.advance (the model core, no FMI) over one block; next index."""
    begin = CLOCK()
    for _ in range(calls):
        car.advance(road((k + 0.5) * step), step)
        k += 1
    return (CLOCK() - begin) / calls, k


def rss() -> int:
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return -1


def state_size(fmu: FMU2Slave) -> int:
    state = fmu.getFMUstate()
    size = len(bytes(fmu.serializeFMUstate(state)))
    fmu.freeFMUstate(state)
    return size


MODELS = {
    "SA-FOIB (AVS, mu 1.7, fast memory)": {},
    "P-FOIB (passive, mu 1.7)": {"control": 0},
    "AVS, mu 2 (no fractional memory)": {"mu": 2.0},
}
# (communication step, internal_step, calls per block)
CONFIGS = [(1e-3, 1e-3, 4000), (1e-3, 5e-4, 3000), (1e-2, 5e-4, 400), (1e-1, 5e-4, 40)]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--long-steps", type=int, default=1_000_000, help="length of the long FMU run")
    parser.add_argument("--trivial-calls", type=int, default=20_000, help="calls per block, trivial FMU")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    results = {"machine": {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
                           "cpus": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__,
                           "load_average_start": os.getloadavg(),
                           "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS")},
               "host_loop": "per communication step: fmi2SetReal(x0), fmi2DoStep, fmi2GetReal(one output), "
                            "through fmpy's ctypes wrappers",
               "timing": f"thread CPU time, median over {BLOCKS} rounds in which every configuration (and the "
                         f"trivial FMU) times one block, interleaved"}

    from safoib_core.parameters import SuspensionParameters
    from safoib_core.quarter_car import QuarterCar

    build_dir = Path(tempfile.mkdtemp(prefix="trivial_fmu_"))
    trivial = Loaded(build_trivial(build_dir))
    ours = Loaded(ensure_fmu())
    # every probe gets one block per round, the probes interleaved, so that the load of a shared
    # machine falls alike on all of them; round 0 is a warm-up
    probes = [{"name": "trivial", "fmu": trivial.instance(), "x0": trivial.vr["x0"], "out": trivial.vr["y"],
               "step": 1e-3, "calls": args.trivial_calls, "k": 0, "cpu": [], "wall": []}]
    for label, change in MODELS.items():
        for step, internal, calls in CONFIGS:
            params = {**Suspension().as_dict(), **change, "internal_step": internal}
            common = {"model": label, "step": step, "internal": internal, "calls": calls, "k": 0}
            probes.append({**common, "name": "fmu", "fmu": ours.instance(params), "x0": ours.vr["x0"],
                           "out": ours.vr["body_acceleration"], "cpu": [], "wall": []})
            probes.append({**common, "name": "core", "car": QuarterCar(SuspensionParameters(**params)),
                           "cpu": [], "wall": []})
    for r in range(BLOCKS + 1):
        for p in probes:
            if p["name"] == "core":
                cost, p["k"] = core_block(p["car"], p["step"], p["calls"], p["k"])
                wall = [float("nan")]
            else:
                cost, _, p["k"] = time_calls(p["fmu"], p["x0"], p["out"], p["step"], p["calls"], blocks=1, start=p["k"])
                wall = WALL
            if r:
                p["cpu"].append(cost * 1e6)
                p["wall"].append(wall[0] * 1e6)
        print(f"round {r} done", flush=True)
    trivial_probe = probes[0]
    results["trivial_us_per_call"] = float(np.median(trivial_probe["cpu"]))
    results["trivial_us_blocks"] = trivial_probe["cpu"]
    results["trivial_wall_us_blocks"] = trivial_probe["wall"]
    Loaded.free(trivial_probe["fmu"])
    print(f"trivial pythonfmu FMU: {results['trivial_us_per_call']:.2f} us per call", flush=True)

    results["models"] = {}
    for label in MODELS:
        fmus = [p for p in probes if p.get("model") == label and p["name"] == "fmu"]
        cores = [p for p in probes if p.get("model") == label and p["name"] == "core"]
        rows = []
        for p, q in zip(fmus, cores):
            Loaded.free(p["fmu"])
            substeps = max(1, math.ceil(p["step"] / p["internal"] - 1e-9))
            cost, core = float(np.median(p["cpu"])), float(np.median(q["cpu"]))
            rows.append({"communication_step_s": p["step"], "internal_step_s": p["internal"], "substeps": substeps,
                         "us_per_call": cost, "us_per_internal_step": cost / substeps, "core_us_per_call": core,
                         "us_blocks": p["cpu"], "wall_us_blocks": p["wall"], "core_us_blocks": q["cpu"]})
            print(f"{label}: h = {p['step']:g} s, {substeps} substeps: {cost:.1f} us/call, "
                  f"{cost / substeps:.2f} us/substep (core alone {core:.1f} us/call)", flush=True)
        n = np.array([r["substeps"] for r in rows], dtype=float)
        t = np.array([r["us_per_call"] for r in rows])
        slope, intercept = np.polyfit(n, t, 1)
        core_slope, core_intercept = np.polyfit(n, [r["core_us_per_call"] for r in rows], 1)
        results["models"][label] = {"rows": rows, "fit_us_per_call": float(intercept), "fit_us_per_substep": float(slope),
                                    "core_fit_us_per_call": float(core_intercept),
                                    "core_fit_us_per_substep": float(core_slope),
                                    "ratio_per_internal_step_at_1_substep": rows[0]["us_per_internal_step"]
                                    / results["trivial_us_per_call"],
                                    "ratio_marginal_substep": float(slope) / results["trivial_us_per_call"]}

    results["long_run"] = long_run(ours, args.long_steps)
    results["machine"]["load_average_end"] = os.getloadavg()
    text = report(results)
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "fmu_step.json").write_text(json.dumps(results, indent=1) + "\n")
    (args.out / "fmu_step.md").write_text(text + "\n")
    shutil.rmtree(build_dir, ignore_errors=True)
    return 0


def long_run(ours: Loaded, n_steps: int) -> dict:
    """1e6 communication steps of 1 ms (internal_step 1 ms): cost per step at 1e4, 1e5 and 1e6 steps, memory.

    The FMU state is serialised at each checkpoint during the run; afterwards 1000 steps are timed from
    each restored state, the checkpoints interleaved over ROUNDS rounds (median).
    """
    step = 1e-3
    fmu = ours.instance({**Suspension().as_dict(), "internal_step": step})
    x0_ref, out_ref = ours.vr["x0"], ours.vr["body_acceleration"]
    checkpoints = [n for n in (10_000, 100_000) if n < n_steps] + [n_steps]
    k, blobs = 0, {}
    gc.collect()
    memory = {"rss_start": rss(), "state_bytes_start": state_size(fmu)}
    begin = time.perf_counter()
    for n in checkpoints:
        _, _, k = time_calls(fmu, x0_ref, out_ref, step, n - k, blocks=1, start=k)
        state = fmu.getFMUstate()
        blobs[n] = bytes(fmu.serializeFMUstate(state))
        fmu.freeFMUstate(state)
        if n == checkpoints[0]:
            gc.collect()
            memory["rss_at_first_checkpoint"] = rss()
        print(f"long run: step {n} reached", flush=True)
    wall = time.perf_counter() - begin
    gc.collect()
    memory.update(rss_end=rss(), state_bytes_end=len(blobs[checkpoints[-1]]),
                  body_acceleration_end=fmu.getReal([out_ref])[0])
    cpu = {n: [] for n in checkpoints}
    for r in range(ROUNDS + 1):
        for n in checkpoints:
            state = fmu.deSerializeFMUstate(blobs[n])
            fmu.setFMUstate(state)
            fmu.freeFMUstate(state)
            cost, _, _ = time_calls(fmu, x0_ref, out_ref, step, 1000, blocks=1, start=n)
            if r:
                cpu[n].append(cost * 1e6)
    Loaded.free(fmu)
    out = {str(n): {"us_per_step": float(np.median(c)), "us_rounds": c} for n, c in cpu.items()}
    growth = memory["rss_end"] - memory["rss_at_first_checkpoint"]
    return {"steps": n_steps, "communication_step_s": step, "internal_step_s": step, "checkpoints": out,
            "wall_s": wall, "wall_us_per_step": wall / n_steps * 1e6, "memory": memory,
            "rss_growth_after_first_checkpoint_bytes": growth,
            "rss_growth_per_step_bytes": growth / (n_steps - checkpoints[0]),
            "cost_growth_first_to_last": out[str(checkpoints[-1])]["us_per_step"] / out[str(checkpoints[0])]["us_per_step"]}


def report(results) -> str:
    m = results["machine"]
    lines = ["# FMU cost per internal step through fmpy, against a trivial pythonfmu FMU", "",
             f"Machine: {m['processor']}, {m['cpus']} CPUs, Python {m['python']}, numpy {m['numpy']}; load average "
             f"{m['load_average_start'][0]:.2f} at start, {m['load_average_end'][0]:.2f} at end (shared machine).",
             f"Host loop: {results['host_loop']}. Costs: {results['timing']}.", "",
             f"Trivial pythonfmu FMU (input copied to output): **{results['trivial_us_per_call']:.2f} us per call**.", "",
             "| model | comm. step | internal step | substeps | us / call | us / internal step | ratio to trivial | core alone us / call |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, r in results["models"].items():
        for row in r["rows"]:
            lines.append(f"| {label} | {row['communication_step_s']:g} s | {row['internal_step_s']:g} s | {row['substeps']} | "
                         f"{row['us_per_call']:.1f} | {row['us_per_internal_step']:.2f} | "
                         f"{row['us_per_internal_step'] / results['trivial_us_per_call']:.1f} | {row['core_us_per_call']:.1f} |")
    lines += ["", "Straight-line fit of the cost per call against the substep count:", "",
              "| model | per call (us) | per substep (us) | per substep / trivial call | core alone: per call, per substep (us) |",
              "|---|---:|---:|---:|---:|"]
    for label, r in results["models"].items():
        lines.append(f"| {label} | {r['fit_us_per_call']:.1f} | {r['fit_us_per_substep']:.2f} | {r['ratio_marginal_substep']:.1f} | "
                     f"{r['core_fit_us_per_call']:.1f}, {r['core_fit_us_per_substep']:.2f} |")
    lr = results["long_run"]
    mem = lr["memory"]
    lines += ["", f"## Long run: {lr['steps']:.0e} steps of 1 ms (internal step 1 ms, default SA-FOIB, 1 cm 1.5 Hz road)", "",
              "| step | us / step |", "|---:|---:|"]
    lines += [f"| {int(n):.0e} | {c['us_per_step']:.2f} |" for n, c in lr["checkpoints"].items()]
    lines += ["", f"- wall time of the run {lr['wall_s']:.0f} s ({lr['wall_us_per_step']:.1f} us per step); cost per "
                  f"step at the last checkpoint / first: {lr['cost_growth_first_to_last']:.2f} (1000 steps from the state "
                  f"saved at each checkpoint, interleaved over {ROUNDS} rounds, median)",
              f"- resident memory: {mem['rss_start'] / 1e6:.1f} MB at start, {mem['rss_at_first_checkpoint'] / 1e6:.1f} MB at "
              f"the first checkpoint, {mem['rss_end'] / 1e6:.1f} MB at the end: growth "
              f"{lr['rss_growth_after_first_checkpoint_bytes']} B after the first checkpoint "
              f"({lr['rss_growth_per_step_bytes']:.3f} B per step)",
              f"- serialised FMU state: {mem['state_bytes_start']} B at start, {mem['state_bytes_end']} B at the end"]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
