"""Fractional-memory benchmark: the fast (sum-of-exponentials) memory against the exact (full-history) one.

Signal: the relative acceleration g = (2 pi)^2 cos(2 pi t) at h = 1 ms, so that the memory's I^(2-mu) g is
D^mu (1 - cos 2 pi t), which has an analytic form.  Every step is one interval on which g goes linearly
from g(t_(i-1)) to g(t_i), fed as the quarter car feeds its substeps: the value at the interval's end is
``w_end * e + w_start * s + history(h)``, then ``push(h, s, e)`` commits the interval.  The kernel is the
FMU's at internal_step = 1 ms (on [h/64, 3600 s], memory_tolerance 1e-10).

Measured in one run of this script, for each mu:

* fast memory: one run of 1e6 steps, its state saved at n = 1e4, 1e5 and 1e6; the cost per step
  (history + push of one interval, the memory calls the quarter car makes per substep) of 1000 steps
  from each saved state, the three interleaved over 7 rounds (median), so that the load of a shared
  machine falls alike on all three; its state in bytes (history vector, its backup, kernel, and the
  coefficient arrays it caches per step length, counted apart because they are rebuilt from the kernel
  and the step and are not part of a saved state); its error against the analytic derivative over the
  period (1000 steps) up to step n, relative to the steady amplitude (2 pi)^mu;
* the call overhead: two foreign calls of the same kind that do no work (an empty exact memory's
  history), timed alike;
* exact memory (only for the mu in --exact-mu): the cost per step at history length n, measured over
  a few steps (--exact-steps) after a history of n intervals has been filled in at once from the
  same signal (what stepping there would store: interval lengths, means and slopes of g; O(n) to
  build instead of the O(n^2) of stepping); its error at those steps; its state bytes (24 B per
  interval, as stored);
* the ratio exact / fast cost per step at each n, and the targets below.

The fast memory's history and push run in the compiled kernel (kernel.c), called here through ctypes
once each per step.  In the FMU the kernel makes these calls inside C, without ctypes; the Python-level
cost measured here includes the ctypes call overhead of about 1 us per call (two calls per step; the
overhead is measured and reported beside it) and is an upper bound on the memory's own cost.

Targets: fast cost per step within 1.3x from 1e4 to 1e6 steps (the cost does not grow with the history);
exact / fast at least 20x at 1e6 steps; fast state (history vector and kernel) under 10 kB; fast error
under 1e-5 relative.  The scheme (product trapezoidal rule on the piecewise-linear g) is second order:
its error on this signal is about (w h)^2 / 12 = 3.3e-6 at h = 1 ms, the same as the quarter car's
trapezoidal rule; the kernel's 1e-10 accuracy adds far less.  1e-5 leaves room for that error with a
factor of three, and a first-order slip (error of order w h / 2 = 3e-3) would fail it plainly.

Cost is the CPU time of this thread (time.thread_time): on a shared machine the wall time of a run of
steps also counts the time other processes held the CPU (measured here: 2x swings between runs at a load
average of 5 on 2 CPUs), the thread's CPU time does not.  BLAS runs single-threaded
(OPENBLAS_NUM_THREADS etc. = 1 unless set): the FMU's own numpy work is single-threaded, and on a shared
machine a multi-threaded BLAS made the exact memory's cost vary 30-fold between runs.

Usage:  python benchmarks/bench_memory.py [--mu 1.2 1.5 ...] [--exact-mu 1.7] [--steps 1000000]
Prints tables and writes benchmarks/results/memory.json and memory.md.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy is imported

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy import integrate, special  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "fmu_src"))

from safoib_core.fractional_memory import ExactMemory, FastMemory, SoeKernel  # noqa: E402
from safoib_core.kernel import LIB  # noqa: E402

RECENT_CAPACITY = 64   # the recent intervals a fast memory keeps apart (kernel.h)

RESULTS = Path(__file__).resolve().parent / "results"
OMEGA = 2.0 * math.pi
STEP = 1e-3
TIMED = 1000                # steps timed from each checkpoint's saved state per round
ROUNDS = 7                  # interleaved rounds; the median is reported
CLOCK = time.thread_time   # CPU time of this thread (see the module docstring)
TARGETS = {"fast_cost_growth_1e4_to_1e6_max": 1.3, "exact_over_fast_at_1e6_min": 20.0,
           "fast_state_bytes_max": 10_000, "fast_error_max": 1e-5}


def analytic(mu: float, t) -> np.ndarray:
    """D^mu (1 - cos 2 pi t): asymptotic expansion for t >= 5 s, QUADPACK below (see tests/test_long_run.py)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    beta = 2.0 - mu
    out = np.empty_like(t)
    late = t >= 5.0
    z = 1j * OMEGA * t[late]
    total = np.zeros_like(z)
    term = np.ones_like(z)
    for k in range(40):
        total += term
        term = term * (beta - (k + 1)) / z
    out[late] = (OMEGA ** mu * np.cos(OMEGA * t[late] - math.pi * beta / 2)
                 - OMEGA * t[late] ** (beta - 1) / special.gamma(beta) * total.imag)
    for i in np.flatnonzero(~late):
        value, _ = integrate.quad(lambda s: OMEGA ** 2 * math.cos(OMEGA * s), 0.0, t[i], weight="alg",
                                  wvar=(0.0, -(mu - 1.0)), limit=1000)
        out[i] = value / math.gamma(2.0 - mu)
    return out


def signal(n_steps: int) -> list:
    """g = (2 pi)^2 cos(2 pi t) at the nodes t = i h, i = 0 .. n_steps, as Python floats (as the FMU has them)."""
    return (OMEGA ** 2 * np.cos(OMEGA * STEP * np.arange(n_steps + 1))).tolist()


def fast_bytes(memory: FastMemory) -> dict:
    """Bytes a fast memory holds in the core, split into state, backup, kernel and cached coefficients."""
    doubles, cached = 8 * memory.kernel.size, memory.cached_lengths
    return {"history_vector_bytes": doubles, "backup_bytes": doubles, "kernel_bytes": 2 * doubles,
            "recent_interval_bytes": 4 * 8 * RECENT_CAPACITY,
            "coefficient_cache_bytes": 4 * doubles * cached, "step_lengths_cached": cached}


def fast_run(mu: float, n_steps: int, checkpoints, g: list):
    """One run of the fast memory; per checkpoint: cost per step, error over the last period, state bytes.

    The memory's state is saved at every checkpoint during the run; afterwards TIMED further steps are
    timed from each saved state, the checkpoints interleaved over ROUNDS rounds (median), so that the
    load of a shared machine falls alike on all of them.
    """
    kernel = SoeKernel.build(mu - 1.0, STEP / 64, 3600.0, 1e-10)
    memory = FastMemory(kernel)
    w_start, w_end = memory.weights(STEP)
    history, push = memory.history, memory.push
    recorded, saved = {}, {}
    wanted = set()
    for n in checkpoints:
        wanted.update(range(n - 999, n + 1))
    start = time.perf_counter()
    for i in range(1, n_steps + 1):
        s, e = g[i - 1], g[i]
        value = w_end * e + w_start * s + history(STEP)
        if i in wanted:
            recorded[i] = value
        push(STEP, s, e)
        if i in checkpoints:
            saved[i] = memory.copy()
    total = time.perf_counter() - start

    timed = {n: [] for n in checkpoints}
    for r in range(ROUNDS + 1):           # round 0 is not timed (warms the caches)
        for n in checkpoints:
            probe = saved[n].copy()
            history, push = probe.history, probe.push
            clock = CLOCK()
            for i in range(n + 1, n + 1 + TIMED):
                history(STEP)
                push(STEP, g[i - 1], g[i])
            if r:
                timed[n].append((CLOCK() - clock) / TIMED)
    amplitude = OMEGA ** mu
    rows = {}
    for n in checkpoints:
        steps = np.arange(n - 999, n + 1)
        got = np.array([recorded[i] for i in steps])
        rows[n] = {"cost_us_per_step": float(np.median(timed[n]) * 1e6),
                   "cost_us_rounds": [round(x * 1e6, 3) for x in timed[n]],
                   "error_rel": float(np.max(np.abs(got - analytic(mu, steps * STEP))) / amplitude)}
    held = fast_bytes(memory)
    state = {"kernel_exponentials": memory.kernel.size, "state_bytes_property": memory.state_bytes,
             **held, "state_and_kernel_bytes": held["history_vector_bytes"] + held["kernel_bytes"]}
    return rows, state, total / n_steps * 1e6


def call_overhead(g: list) -> dict:
    """Thread CPU time per step of two foreign calls that do no work: the history of an empty exact memory
    (a handle and a double in, a double out, a loop over no intervals), called directly twice per step as
    FastMemory.history and .push are called: what is left is the cost of the calls."""
    empty = ExactMemory(0.5)
    history, handle = LIB.fosusp_exact_memory_history, empty.handle
    timed = []
    for r in range(ROUNDS + 1):
        clock = CLOCK()
        for i in range(1, 1 + TIMED):
            history(handle, STEP)
            history(handle, g[i])
        if r:
            timed.append((CLOCK() - clock) / TIMED)
    return {"us_per_step_two_calls": float(np.median(timed) * 1e6), "us_rounds": [round(x * 1e6, 3) for x in timed]}


def exact_at(mu: float, g: list, n: int, steps: int):
    """The exact memory's cost per step and error for ``steps`` steps after a history of n intervals."""
    memory = ExactMemory(mu - 1.0)
    nodes = np.asarray(g[:n + 1])
    memory.append(np.full(n, STEP), 0.5 * (nodes[:-1] + nodes[1:]), np.diff(nodes) / STEP)
    w_start, w_end = memory.weights(STEP)
    values, times = [], []
    for i in range(n + 1, n + 1 + steps):
        s, e = g[i - 1], g[i]
        clock = CLOCK()
        hist = memory.history(STEP)
        memory.push(STEP, s, e)
        times.append(CLOCK() - clock)
        values.append(w_end * e + w_start * s + hist)
    t = np.arange(n + 1, n + 1 + steps) * STEP
    error = float(np.max(np.abs(np.array(values) - analytic(mu, t))) / OMEGA ** mu)
    return {"cost_us_per_step": float(np.median(times) * 1e6), "steps_timed": steps, "error_rel": error,
            "state_bytes_model": memory.state_bytes}


def machine() -> dict:
    import numpy
    import scipy
    return {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
            "cpus": os.cpu_count(), "python": platform.python_version(), "numpy": numpy.__version__,
            "scipy": scipy.__version__, "load_average_start": os.getloadavg(),
            "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS")}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mu", type=float, nargs="+", default=[1.05, 1.2, 1.5, 1.7, 1.9, 1.99])
    parser.add_argument("--exact-mu", type=float, nargs="+", default=[1.7])
    parser.add_argument("--steps", type=int, default=1_000_000, help="length of the fast runs (checkpoints "
                                                                     "at 1e4, 1e5 and this; at least 1000)")
    parser.add_argument("--exact-steps", type=int, nargs=3, default=[400, 100, 20],
                        help="steps timed for the exact memory at the three checkpoints (at least 1 each)")
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    if args.steps < 1000:
        parser.error(f"--steps {args.steps}: allowed is at least 1000 (the error is taken over the period of "
                     "1000 steps up to each checkpoint)")
    if any(s < 1 for s in args.exact_steps):
        parser.error(f"--exact-steps {args.exact_steps}: allowed are numbers of at least 1")
    checkpoints = [n for n in (10_000, 100_000) if n < args.steps] + [args.steps]
    g = signal(args.steps + max(TIMED, *args.exact_steps) + 1)
    info = machine()
    results = {"machine": info, "step_s": STEP,
               "signal": "g = (2 pi)^2 cos(2 pi t), linear on every step, I^(2-mu) g = D^mu (1 - cos 2 pi t)",
               "fast_config": "SoeKernel(alpha = mu - 1, tau_min = h/64, tau_max = 3600 s, tolerance 1e-10)",
               "timing": f"thread CPU time of history + push (one interval each) over {TIMED} steps from the state "
                         f"saved at each checkpoint, the checkpoints interleaved over {ROUNDS} rounds, median; "
                         "fast: includes the ctypes call overhead of the two foreign calls per step",
               "error": "max |value - analytic| / (2 pi)^mu over the 1000 steps up to the checkpoint "
                        "(exact: over the timed steps after it)",
               "checkpoints": checkpoints, "fast": {}, "exact": {}, "targets": TARGETS}
    results["call_overhead"] = call_overhead(g)
    print(f"ctypes call overhead: {results['call_overhead']['us_per_step_two_calls']:.2f} us per step (two calls)",
          flush=True)
    for mu in args.mu:
        started = time.perf_counter()
        rows, state, mean_us = fast_run(mu, args.steps, checkpoints, g)
        results["fast"][str(mu)] = {"checkpoints": {str(n): r for n, r in rows.items()}, "state": state,
                                    "mean_wall_us_per_step_whole_run": mean_us}
        print(f"fast mu = {mu}: {time.perf_counter() - started:.1f} s, "
              + ", ".join(f"n={n}: {r['cost_us_per_step']:.2f} us, err {r['error_rel']:.2e}" for n, r in rows.items()),
              flush=True)
        if mu in args.exact_mu:
            results["exact"][str(mu)] = {}
            for n, steps in zip(checkpoints, args.exact_steps):
                row = exact_at(mu, g, n, steps)
                results["exact"][str(mu)][str(n)] = row
                print(f"  exact n={n}: {row['cost_us_per_step']:.1f} us/step over {steps} steps, "
                      f"err {row['error_rel']:.2e}", flush=True)
    info["load_average_end"] = os.getloadavg()
    results["summary"] = summary(results, checkpoints)
    text = report(results, checkpoints)
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "memory.json").write_text(json.dumps(results, indent=1) + "\n")
    (args.out / "memory.md").write_text(text + "\n")
    return 0


def summary(results, checkpoints) -> dict:
    """Worst cases over mu and whether each target is met."""
    first, last = str(checkpoints[0]), str(checkpoints[-1])
    growth = {mu: r["checkpoints"][last]["cost_us_per_step"] / r["checkpoints"][first]["cost_us_per_step"]
              for mu, r in results["fast"].items()}
    ratio = {mu: {n: results["exact"][mu][n]["cost_us_per_step"] / results["fast"][mu]["checkpoints"][n]["cost_us_per_step"]
                  for n in results["exact"][mu]} for mu in results["exact"]}
    state = max(r["state"]["state_and_kernel_bytes"] for r in results["fast"].values())
    cache = max(r["state"]["coefficient_cache_bytes"] for r in results["fast"].values())
    error = max(c["error_rel"] for r in results["fast"].values() for c in r["checkpoints"].values())
    return {"fast_cost_growth_first_to_last": growth, "exact_over_fast": ratio,
            "fast_state_and_kernel_bytes_max": state, "fast_coefficient_cache_bytes_max": cache, "fast_error_max": error,
            "targets_met": {
                "fast_cost_growth_1e4_to_1e6_max": max(growth.values()) <= TARGETS["fast_cost_growth_1e4_to_1e6_max"],
                "exact_over_fast_at_1e6_min": all(r[last] >= TARGETS["exact_over_fast_at_1e6_min"]
                                                  for r in ratio.values()) if ratio else None,
                "fast_state_bytes_max": state < TARGETS["fast_state_bytes_max"],
                "fast_error_max": error < TARGETS["fast_error_max"]}}


def report(results, checkpoints) -> str:
    """The Markdown summary written to memory.md."""
    lines = ["# Fractional memory: fast (sum of exponentials) against exact (full history)", "",
             f"Machine: {results['machine']['processor']}, {results['machine']['cpus']} CPUs, "
             f"Python {results['machine']['python']}, numpy {results['machine']['numpy']}; load average "
             f"{results['machine']['load_average_start'][0]:.2f} at start, "
             f"{results['machine']['load_average_end'][0]:.2f} at end (shared machine).",
             f"Signal {results['signal']}, h = 1 ms. Cost: {results['timing']}. Error: {results['error']}.",
             "Exact memory: cost measured over a few steps after a history of n intervals was filled in at once "
             "from the same signal.",
             f"The fast memory's history and push are compiled (kernel.c) and called here through ctypes; the "
             f"two calls alone (no exponentials) cost {results['call_overhead']['us_per_step_two_calls']:.2f} us "
             "per step, included in the fast cost below, which is thus an upper bound on the memory's own cost "
             "(in the FMU the kernel makes these calls inside C).", ""]
    for mu in results["exact"]:
        lines += [f"## mu = {mu}", "",
                  "| steps n | fast us/step | exact us/step | exact / fast | fast state B | exact state B | fast error | exact error |",
                  "|---:|---:|---:|---:|---:|---:|---:|---:|"]
        fast = results["fast"][mu]
        for n in checkpoints:
            fr, er = fast["checkpoints"][str(n)], results["exact"][mu][str(n)]
            lines.append(f"| {n:.0e} | {fr['cost_us_per_step']:.2f} | {er['cost_us_per_step']:.1f} | "
                         f"{er['cost_us_per_step'] / fr['cost_us_per_step']:.0f} | {fast['state']['state_and_kernel_bytes']} | "
                         f"{er['state_bytes_model']} | {fr['error_rel']:.2e} | {er['error_rel']:.2e} |")
        lines.append("")
    lines += ["## Fast memory for every mu", "",
              "State B: history vector + kernel (rates, weights) / the memory's own `state_bytes` (which also "
              "counts the history vector's backup and the recent intervals); coefficient cache B: the four "
              "coefficient arrays cached per step length (rebuilt from the kernel and the step, not part of a "
              "saved state), with the number of step lengths cached.", "",
              "| mu | exponentials | state B | coefficient cache B (step lengths) | "
              + " | ".join(f"us/step at {n:.0e}" for n in checkpoints) + " | cost growth | "
              + " | ".join(f"error at {n:.0e}" for n in checkpoints) + " |",
              "|---:|---:|---:|---:|" + "---:|" * len(checkpoints) + "---:|" + "---:|" * len(checkpoints)]
    for mu, r in results["fast"].items():
        c = r["checkpoints"]
        s = r["state"]
        growth = results["summary"]["fast_cost_growth_first_to_last"][mu]
        lines.append(f"| {mu} | {s['kernel_exponentials']} | {s['state_and_kernel_bytes']} / {s['state_bytes_property']} | "
                     f"{s['coefficient_cache_bytes']} ({s['step_lengths_cached']}) | "
                     + " | ".join(f"{c[str(n)]['cost_us_per_step']:.2f}" for n in checkpoints)
                     + f" | {growth:.2f} | " + " | ".join(f"{c[str(n)]['error_rel']:.2e}" for n in checkpoints) + " |")
    s = results["summary"]
    met = s["targets_met"]
    last = str(checkpoints[-1])

    def verdict(key: str) -> str:
        return "met" if met[key] else "NOT met"

    lines += ["", "## Targets", "",
              f"- fast cost per step within 1.3x from first to last checkpoint: worst "
              f"{max(s['fast_cost_growth_first_to_last'].values()):.2f}x -> {verdict('fast_cost_growth_1e4_to_1e6_max')}",
              "- exact / fast at the last checkpoint at least 20x: "
              + ", ".join(f"mu {mu}: {r[last]:.0f}x" for mu, r in s["exact_over_fast"].items())
              + f" -> {verdict('exact_over_fast_at_1e6_min') if s['exact_over_fast'] else 'not measured'}",
              f"- fast state (history vector + kernel) under 10 kB: {s['fast_state_and_kernel_bytes_max']} B -> "
              f"{verdict('fast_state_bytes_max')} (coefficient cache beside it: up to {s['fast_coefficient_cache_bytes_max']} B "
              "per step length)",
              f"- fast error under 1e-5 relative (mu up to 1.99, 1 ms; the second-order scheme's own error on this "
              f"signal is about (w h)^2 / 12 = 3.3e-6): worst {s['fast_error_max']:.2e} -> {verdict('fast_error_max')}"]
    return "\n".join(lines)

if __name__ == "__main__":
    sys.exit(main())
