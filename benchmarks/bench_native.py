"""Native FMU benchmark: SAFOIBSuspensionNative against the pythonfmu SAFOIBSuspension and a trivial pythonfmu
FMU, in one run of this script.

* fmpy loop: the cost of one host step (set x0, fmi2DoStep, get one output through fmpy's ctypes
  wrappers, :func:`bench_fmu_step.time_calls`), CPU time of this thread, median over blocks; the default
  SA-FOIB at internal_step 1 ms (one substep per 1 ms step) and 0.5 ms (two);
* harness: a 100 s class-C record (ISO 8608 class C at 20 m/s, 1 ms steps, default parameters) through
  :meth:`fosusp_fmu.fmi.session.FmuSession.run`, which calls the FMU's library with ready ctypes arguments,
  with every output (five FMI calls per step) and with the three index outputs the optimiser and the sweeps
  read (no fmi2GetInteger: four calls); against the trivial FMU's fmpy loop over as many steps.  Measured in
  rounds, each round running all of them one after the other, so that each ratio is taken within a round
  (this machine's speed changes by up to 2x from one second to the next: ratios of medians taken minutes
  apart are not comparable); the median and the range of the rounds' ratios are reported;
* C master: ``tests/c_host/host.c`` (``--timing``: wall and processor time of its stepping loop: set x0
  twice, get ten outputs and doStep per step, default parameters) over 100 000 steps of the native FMU (environment of PATH alone) and of the
  pythonfmu FMU (with the environment :mod:`fosusp_fmu.fmi.host_env` gives).

Every measurement is repeated (``--rounds``) and the median kept; the harness's ratios are medians of the
rounds' ratios, the others ratios of medians.
Usage:  python benchmarks/bench_native.py [--rounds 7]
Prints a table and writes benchmarks/results/native.json and native.md.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from bench_fmu_step import CLOCK, Loaded, build_trivial, time_calls  # noqa: E402
from fosusp_fmu.fmi import host_env  # noqa: E402
from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu  # noqa: E402
from fosusp_fmu.fmi.session import FmuSession  # noqa: E402
from fosusp_fmu.packaging.native_fmu import NATIVE_NAME, ensure_native_fmu  # noqa: E402
from fosusp_fmu.performance import INDICES  # noqa: E402
from fosusp_fmu.roads import RandomRoad  # noqa: E402
from fosusp_fmu.suspension import Suspension  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RESULTS = Path(__file__).resolve().parent / "results"
HOST_SOURCE = ROOT / "tests" / "c_host" / "host.c"
RECORD = 100.0     # s, the class-C record
STEP = 1e-3        # s
HOST_STEPS = 100_000
HOST_OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
                "relative_acceleration", "inerter_force", "inertance")


def fmpy_loop(loaded: Loaded, params: dict, calls: int, rounds: int) -> float:
    """Median cost [us] of one fmpy host step over ``rounds`` x 5 blocks of ``calls``."""
    fmu = loaded.instance(params)
    output = "y" if "y" in loaded.vr else "body_acceleration"
    costs, k = [], 0
    for _ in range(rounds):
        _, blocks, k = time_calls(fmu, loaded.vr["x0"], loaded.vr[output], STEP, calls, start=k)
        costs += blocks
    Loaded.free(fmu)
    return 1e6 * float(np.median(costs))


def harness_rounds(native: FmuSession, pythonfmu: FmuSession, trivial: Loaded, road, rounds: int) -> dict:
    """The 100 s record, round by round: CPU seconds of FmuSession.run on the native FMU with every output and
    with the index outputs, on the pythonfmu FMU with every output, and of the trivial FMU's fmpy loop over as
    many steps; each ratio per round, then the medians and the rounds' ranges."""
    runs = {"native": (native, None), "native_index_outputs": (native, INDICES), "pythonfmu": (pythonfmu, None)}
    cpu = {name: [] for name in (*runs, "trivial_fmpy_loop")}
    steps = road.midpoint.size
    fmu, k = trivial.instance({}), 0
    for _ in range(rounds):
        for name, (session, outputs) in runs.items():
            begin = CLOCK()
            session.run(Suspension(), road, **({"outputs": outputs} if outputs else {}))
            cpu[name].append(CLOCK() - begin)
        _, blocks, k = time_calls(fmu, trivial.vr["x0"], trivial.vr["y"], STEP, steps // 5, blocks=5, start=k)
        cpu["trivial_fmpy_loop"].append(float(np.sum(blocks)) * (steps // 5))
    Loaded.free(fmu)
    per_round = {"native_over_trivial_loop": np.divide(cpu["native"], cpu["trivial_fmpy_loop"]),
                 "native_index_outputs_over_trivial_loop": np.divide(cpu["native_index_outputs"],
                                                                     cpu["trivial_fmpy_loop"]),
                 "native_over_pythonfmu": np.divide(cpu["native"], cpu["pythonfmu"])}
    return {"steps": steps,
            "cpu_s": {name: {"median": float(np.median(v)), "min": float(min(v)), "max": float(max(v))}
                      for name, v in cpu.items()},
            "ratios": {name: {"median": float(np.median(v)), "min": float(min(v)), "max": float(max(v)),
                              "rounds": [round(float(x), 4) for x in v]} for name, v in per_round.items()}}


def compile_host(folder: Path) -> Path:
    """The C host, compiled with the system compiler or, without one, zig cc."""
    exe = folder / "host"
    compiler = shutil.which(os.environ.get("CC", "cc"))
    command = [compiler] if compiler else [sys.executable, "-m", "ziglang", "cc"]
    subprocess.run(command + ["-O2", "-std=c99", "-o", str(exe), str(HOST_SOURCE), "-ldl", "-lm"], check=True)
    return exe


def c_master(host: Path, session: FmuSession, identifier: str, env: dict, rounds: int) -> dict:
    """Median wall and processor cost [us] of one step of the C host's loop over HOST_STEPS steps."""
    vr = session.vr
    args = [str(host), str(session.unzip_dir), session.model_description.guid, "bench", repr(STEP), str(HOST_STEPS),
            "0.01", "1.5", str(vr["x0"]), ",".join(str(vr[o]) for o in HOST_OUTPUTS), "--model-identifier",
            identifier, "--timing", "--no-logging"]
    wall, cpu = [], []
    for _ in range(rounds):
        proc = subprocess.run(args, env=env, capture_output=True, text=True, check=True)
        elapsed = [line.split()[1:] for line in proc.stdout.splitlines() if line.startswith("ELAPSED ")][0]
        wall.append(1e6 * float(elapsed[0]) / HOST_STEPS)
        cpu.append(1e6 * float(elapsed[1]) / HOST_STEPS)
    return {"wall_us": float(np.median(wall)), "cpu_us": float(np.median(cpu))}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7, help="repetitions of every measurement (median kept)")
    parser.add_argument("--calls", type=int, default=20_000, help="calls per block of the fmpy loop")
    args = parser.parse_args(argv)

    native_path, pythonfmu_path = ensure_native_fmu(), ensure_fmu()
    scratch = Path(tempfile.mkdtemp(prefix="bench_native_"))
    try:
        trivial = Loaded(build_trivial(scratch))
        native, pythonfmu = Loaded(native_path), Loaded(pythonfmu_path)
        results = {"machine": platform.platform(), "python": sys.version.split()[0], "rounds": args.rounds,
                   "fmpy_loop_us": {}}
        loop = results["fmpy_loop_us"]
        loop["trivial_pythonfmu"] = fmpy_loop(trivial, {}, args.calls, args.rounds)
        for internal_step in (1e-3, 5e-4):
            for name, loaded in (("native", native), ("pythonfmu", pythonfmu)):
                loop[f"{name}_internal_step_{internal_step:g}"] = fmpy_loop(
                    loaded, {"internal_step": internal_step}, args.calls, args.rounds)
        print("fmpy loop, us per step:", {k: round(v, 2) for k, v in loop.items()}, flush=True)

        road = RandomRoad("C", speed=20.0, seed=11).sample_steps(STEP, RECORD)
        with FmuSession(native_path) as ns, FmuSession(pythonfmu_path) as ps:
            harness = results["harness_100s_class_C"] = harness_rounds(ns, ps, trivial, road, args.rounds)
            print("harness, 100 s class C, CPU s:", {k: round(v["median"], 3) for k, v in harness["cpu_s"].items()},
                  flush=True)

            host = compile_host(scratch)
            master = results["c_master_us"] = {}
            master["native"] = c_master(host, ns, NATIVE_NAME, {"PATH": "/usr/bin:/bin"}, args.rounds)
            try:
                env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and k != "LD_PRELOAD"}
                env.update(host_env.host_environment())
                master["pythonfmu"] = c_master(host, ps, "SAFOIBSuspension", env, args.rounds)
            except host_env.HostEnvError as exc:
                master["pythonfmu_skipped"] = str(exc)
            print("C master, us per step:", master, flush=True)

        results["ratios"] = ratios = {
            "fmpy_native_over_pythonfmu": loop["native_internal_step_0.001"] / loop["pythonfmu_internal_step_0.001"],
            "fmpy_native_over_trivial": loop["native_internal_step_0.001"] / loop["trivial_pythonfmu"],
            **{f"harness_{name}": v["median"] for name, v in harness["ratios"].items()},
        }
        if "pythonfmu" in master:
            ratios["c_master_native_over_pythonfmu_cpu"] = master["native"]["cpu_us"] / master["pythonfmu"]["cpu_us"]
        print("ratios:", {k: round(v, 3) for k, v in ratios.items()})
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "native.json").write_text(json.dumps(results, indent=2) + "\n")
    (RESULTS / "native.md").write_text(report(results))
    print(f"wrote {RESULTS / 'native.json'} and {RESULTS / 'native.md'}")
    return 0


def report(r: dict) -> str:
    loop, harness, master, ratios = r["fmpy_loop_us"], r["harness_100s_class_C"], r["c_master_us"], r["ratios"]
    lines = ["# Native FMU against the pythonfmu FMU and a trivial pythonfmu FMU", "",
             f"Machine: {r['machine']}, Python {r['python']}; medians of {r['rounds']} rounds.", "",
             "## fmpy loop (set x0, doStep, get one output), us per step (CPU)", "",
             "| FMU | internal step 1 ms | internal step 0.5 ms |", "|---|---|---|",
             f"| trivial pythonfmu | {loop['trivial_pythonfmu']:.2f} | |"]
    for name in ("native", "pythonfmu"):
        lines.append(f"| {name} | {loop[f'{name}_internal_step_0.001']:.2f} | {loop[f'{name}_internal_step_0.0005']:.2f} |")
    cpu, named = harness["cpu_s"], {"native": "native FMU, FmuSession.run, every output",
                                     "native_index_outputs": "native FMU, FmuSession.run, the three index outputs",
                                     "pythonfmu": "pythonfmu FMU, FmuSession.run, every output",
                                     "trivial_fmpy_loop": "trivial pythonfmu FMU, fmpy loop, as many steps"}
    lines += ["", f"## Harness, 100 s class-C record ({harness['steps']} steps of 1 ms, default parameters)", "",
              f"CPU seconds over {r['rounds']} rounds, each round running every row one after the other.", "",
              "| run | median | min | max |", "|---|---|---|---|"]
    lines += [f"| {named[k]} | {v['median']:.3f} | {v['min']:.3f} | {v['max']:.3f} |" for k, v in cpu.items()]
    lines += ["", "Ratios within a round:", "", "| ratio | median | min | max |", "|---|---|---|---|"]
    lines += [f"| {k} | {v['median']:.3f} | {v['min']:.3f} | {v['max']:.3f} |" for k, v in harness["ratios"].items()]
    lines += ["", "## C master (tests/c_host/host.c), us per step, 100 000 steps", "",
              f"- native: {master['native']['cpu_us']:.3f} CPU, {master['native']['wall_us']:.3f} wall"]
    lines.append(f"- pythonfmu: {master['pythonfmu']['cpu_us']:.3f} CPU, {master['pythonfmu']['wall_us']:.3f} wall"
                 if "pythonfmu" in master else f"- pythonfmu: not measured ({master.get('pythonfmu_skipped')})")
    lines += ["", "## Ratios", ""] + [f"- {k}: {v:.3f}" for k, v in ratios.items()] + [""]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
