"""The ``fosusp`` command line: one entry point, one subcommand per study.

``build``     build dist/SAFOIBSuspension.fmu and validate it with fmpy
``demo``      a short class-C run of the default SA-FOIB, printing the three RMS indices
``simulate``  one run on a harmonic, random (ISO 8608) or measured-profile road: CSV, plot, summary
``sweep``     steady-state gains over a frequency range through the FMU, with resonance peaks
``compare``   the averaging solution beside the FMU's steady state over a frequency range
``optimise``  the paper's GA (or an NSGA-II Pareto front) on c, lambda_max, lambda_min, mu; local or Dask
``reproduce`` the report folder of our versions of the paper's figures and tables (``--quick`` for CI)

Every study takes the suspension parameters by flag (``--mu 1.8``) or from a TOML/JSON file
(``--params design.toml``, flags win), prints a machine-readable summary with ``--json`` and shows
progress on stderr.  Bad arguments, unreadable files and parameters the FMU refuses end with exit
status 2 and a message naming the argument or value and what is allowed (no traceback).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
import tomllib
from dataclasses import fields
from pathlib import Path
from typing import Dict, Optional

import numpy as np

from .fmu_build import DIST, build_fmu
from .suspension import Suspension

INDEX_UNITS = {"body_acceleration": "m/s2", "suspension_deflection": "m", "wheel_dynamic_load": "N"}


class UsageError(Exception):
    """A bad argument or input file; reported as ``fosusp: error: ...`` with exit status 2."""


# --- argument types ------------------------------------------------------------------------------
def _number(text: str, positive: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value) or (positive and value <= 0.0):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a finite number"
                                         f"{' > 0' if positive else ''}")
    return value


def _positive(text: str) -> float:
    return _number(text, positive=True)


def _finite(text: str) -> float:
    return _number(text, positive=False)


def _workers(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be an integer >= 1")
    return value


# --- parameters ----------------------------------------------------------------------------------
def _add_suspension_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("suspension parameters (defaults: DESIGN.md; the FMU checks the ranges)")
    g.add_argument("--params", type=Path, help="TOML or JSON file of parameters (names as in the FMU)")
    for f in fields(Suspension):
        if f.name == "control":
            g.add_argument("--control", choices=["avs", "passive"], help="valve control (default avs)")
        else:
            g.add_argument(f"--{f.name.replace('_', '-')}", dest=f.name, type=_finite,
                           help=f"default {f.default}")
    n = p.add_argument_group("FMU numerics")
    n.add_argument("--internal-step", type=_positive, help="largest internal step [s] (FMU default 5e-4)")
    n.add_argument("--memory", choices=["fast", "exact"], help="fractional memory method (default fast)")
    n.add_argument("--workers", type=_workers, help="worker processes for multi-run studies (default: CPUs)")
    n.add_argument("--json", action="store_true", help="print a JSON summary on stdout instead of text")


def _load_parameter_file(path: Path) -> Dict:
    try:
        text = path.read_text()
    except OSError as exc:
        raise UsageError(f"argument --params: cannot read {path}: {exc.strerror}") from None
    try:
        data = tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise UsageError(f"argument --params: {path} is not valid {'TOML' if path.suffix.lower() == '.toml' else 'JSON'}: "
                         f"{exc}") from None
    if not isinstance(data, dict):
        raise UsageError(f"argument --params: {path} must hold a table/object of parameter = value")
    allowed = {f.name for f in fields(Suspension)}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise UsageError(f"argument --params: unknown parameter(s) {unknown} in {path}; allowed: {sorted(allowed)}")
    for key, value in data.items():
        ok = value in ("avs", "passive", 0, 1) if key == "control" else (
            isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value))
        if not ok:
            raise UsageError(f"argument --params: {key} = {value!r} in {path} is not allowed; it must be "
                             f"{'avs, passive, 0 or 1' if key == 'control' else 'a finite number'}")
    return data


def suspension_from(args) -> Suspension:
    """The suspension the arguments describe: defaults, then the --params file, then the flags."""
    values: Dict = {}
    if args.params is not None:
        values.update(_load_parameter_file(args.params))
    for f in fields(Suspension):
        flag = getattr(args, f.name, None)
        if flag is not None:
            values[f.name] = flag
    values = {k: ({"avs": 1, "passive": 0}.get(v, v) if k == "control" else float(v)) for k, v in values.items()}
    if "control" in values:
        values["control"] = int(values["control"])
    return Suspension(**values)


def numerics_from(args) -> Dict[str, float]:
    numerics: Dict[str, float] = {}
    if args.internal_step is not None:
        numerics["internal_step"] = args.internal_step
    if args.memory is not None:
        numerics["fractional_memory"] = {"fast": 0, "exact": 1}[args.memory]
    return numerics


# --- outputs -------------------------------------------------------------------------------------
def _out_dir(args) -> Path:
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"argument --out: cannot create {out}: {exc.strerror}") from None
    return out


def _write_csv(path: Path, header, rows) -> None:
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def _finish(args, summary: Dict, text: str) -> int:
    print(json.dumps(summary, indent=2) if args.json else text)
    return 0


def _plot(path: Path, x, series: Dict[str, np.ndarray], xlabel: str, log: bool = False) -> None:
    """One panel per series, shared x axis, written as PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(series), 1, figsize=(8, 2.4 * len(series)), sharex=True)
    for ax, (label, y) in zip(np.atleast_1d(axes), series.items()):
        ax.plot(x, y, lw=0.8)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if log:
            ax.set_xscale("log")
            ax.set_yscale("log")
    np.atleast_1d(axes)[-1].set_xlabel(xlabel)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# --- subcommands ---------------------------------------------------------------------------------
def _build(args) -> int:
    path = build_fmu(args.dest)
    return _finish(args, {"fmu": str(path), "validation_problems": 0},
                   f"built and validated {path} (fmpy validator: no problems)")


def _road_from(args):
    from .roads import HarmonicRoad, MeasuredRoad, RandomRoad

    if args.road == "harmonic":
        return HarmonicRoad(args.amplitude, args.frequency), args.duration
    if args.road == "random":
        return RandomRoad(args.road_class, args.speed, args.convention, args.seed), args.duration
    if args.profile is None:
        raise UsageError("argument --profile: required with --road profile (a CSV of distance,elevation in m)")
    try:
        road = MeasuredRoad.from_csv(args.profile, args.speed)
    except OSError as exc:
        raise UsageError(f"argument --profile: cannot read {args.profile}: {exc.strerror}") from None
    except ValueError as exc:
        raise UsageError(f"argument --profile: {exc}") from None
    duration = args.duration if args.duration is not None else args.step * math.floor(road.duration / args.step)
    if duration > road.duration * (1 + 1e-12):
        raise UsageError(f"argument --duration: {duration} s is longer than the profile ({road.duration:.6g} s "
                         f"at {args.speed} m/s)")
    return road, duration


def _simulate(args) -> int:
    from .fmu_runner import FmuSession
    from .indices import INDICES, index_rms, psd

    suspension = suspension_from(args)
    road, duration = _road_from(args)
    if duration is None:
        duration = 20.0
    if args.transient >= duration:
        raise UsageError(f"argument --transient: {args.transient} s must be shorter than the run ({duration} s)")
    try:
        samples = road.sample_steps(args.step, duration)
    except ValueError as exc:
        raise UsageError(f"argument --step/--duration: {exc}") from None
    out = _out_dir(args)
    start = time.perf_counter()
    with FmuSession() as session:
        result = session.run(suspension, samples, numerics=numerics_from(args))
    wall = time.perf_counter() - start
    names = list(result.outputs)
    _write_csv(out / "timeseries.csv", ["time", "x0", *names],
               zip(result.time, samples.value, *(result.outputs[n] for n in names)))
    _plot(out / "timeseries.png", result.time,
          {f"{n} [{INDEX_UNITS[n]}]": result[n] for n in INDICES} | {"x0 [m]": samples.value}, "time [s]")
    rms = index_rms({"time": result.time, **result.outputs}, transient=args.transient).as_dict()
    files = ["timeseries.csv", "timeseries.png"]
    if args.road == "random":
        spectra = {n: psd(result.time, result[n], args.transient, min(20.0, duration - args.transient))
                   for n in INDICES}
        f = spectra[INDICES[0]][0]
        _write_csv(out / "psd.csv", ["frequency_hz", *(f"{n}_psd" for n in INDICES)],
                   zip(f, *(spectra[n][1] for n in INDICES)))
        _plot(out / "psd.png", f[1:], {f"{n} PSD": spectra[n][1][1:] for n in INDICES}, "frequency [Hz]", log=True)
        files += ["psd.csv", "psd.png"]
    summary = {"command": "simulate", "suspension": suspension.as_dict(), "numerics": numerics_from(args),
               "road": {"kind": args.road, **{k: v for k, v in vars(road).items() if not isinstance(v, np.ndarray)}},
               "step": args.step, "duration": duration, "transient": args.transient, "rms": rms,
               "switches": int(result["switch_count"][-1]), "wall_time_s": round(wall, 3),
               "files": [str(out / name) for name in files]}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    text = "\n".join([f"{args.road} road, {duration} s at {args.step} s steps; RMS after {args.transient} s:"]
                     + [f"  {n:22s} {rms[n]:.6g} {INDEX_UNITS[n]}" for n in INDICES]
                     + [f"wrote {', '.join(files)} and summary.json to {out}"])
    return _finish(args, summary, text)


def _frequencies(args) -> np.ndarray:
    if not args.fmin < args.fmax:
        raise UsageError(f"argument --fmax: {args.fmax} Hz must exceed --fmin {args.fmin} Hz")
    if args.points < 2:
        raise UsageError(f"argument --points: {args.points} is not allowed; it must be an integer >= 2")
    return np.geomspace(args.fmin, args.fmax, args.points)


def _sweep_rows(response, extra: Optional[Dict[str, np.ndarray]] = None):
    from .indices import INDICES

    header = ["frequency_hz"]
    for n in INDICES:
        header += [f"{n}_gain", f"{n}_phase_rad", f"{n}_half_peak_to_peak_gain"]
        if extra is not None:
            header += [f"{n}_averaging_gain", f"{n}_averaging_relative_difference"]
    rows = []
    for i, f in enumerate(response.frequency):
        row = [f]
        for n in INDICES:
            g = response.first_harmonic[n][i]
            row += [abs(g), float(np.angle(g)), response.half_peak_to_peak[n][i]]
            if extra is not None:
                row += [abs(extra[n][i]), abs(extra[n][i]) / abs(g) - 1.0]
        rows.append(row)
    return header, rows


def _peaks(response) -> Dict:
    from .indices import INDICES

    peaks = {}
    for n in INDICES:
        try:
            p = response.peaks(n)
            peaks[n] = {"low": vars(p.low), "high": vars(p.high)}
        except ValueError as exc:  # fewer than two peaks inside the swept range
            peaks[n] = {"note": str(exc)}
    return peaks


def _sweep(args, compare: bool = False) -> int:
    from .indices import INDICES
    from .sweeps import compare_averaging, frequency_sweep

    suspension = suspension_from(args)
    frequencies = _frequencies(args)
    out = _out_dir(args)
    start = time.perf_counter()
    run = compare_averaging if compare else frequency_sweep
    outcome = run(suspension, frequencies, args.amplitude, args.step, numerics_from(args), args.workers,
                  progress=not args.json)
    wall = time.perf_counter() - start
    response = outcome.fmu if compare else outcome
    averaging = outcome.averaging if compare else None
    name = "compare" if compare else "sweep"
    header, rows = _sweep_rows(response, averaging)
    _write_csv(out / f"{name}.csv", header, rows)
    curves = {f"|{n}| gain": np.abs(response.first_harmonic[n]) for n in INDICES}
    if compare:
        curves.update({f"{n} averaging/FMU - 1": outcome.relative_difference(n) for n in INDICES})
    _plot(out / f"{name}.png", response.frequency, curves, "frequency [Hz]")
    summary = {"command": name, "suspension": suspension.as_dict(), "numerics": numerics_from(args),
               "amplitude": args.amplitude, "step": args.step, "frequencies_hz": frequencies.tolist(),
               "peaks": _peaks(response), "wall_time_s": round(wall, 3),
               "files": [str(out / f"{name}.csv"), str(out / f"{name}.png")]}
    if compare:
        summary["max_relative_difference"] = {n: float(np.max(np.abs(outcome.relative_difference(n))))
                                              for n in INDICES}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    lines = [f"{name}: {len(frequencies)} frequencies {args.fmin:g}-{args.fmax:g} Hz in {wall:.1f} s"]
    for n, p in summary["peaks"].items():
        if "low" in p:
            lines.append(f"  {n:22s} peaks {p['low']['frequency']:.3f} Hz ({p['low']['value']:.4g}), "
                         f"{p['high']['frequency']:.3f} Hz ({p['high']['value']:.4g})")
    if compare:
        lines += [f"  averaging vs FMU, largest |difference| {n}: {v:.2%}"
                  for n, v in summary["max_relative_difference"].items()]
    lines.append(f"wrote {name}.csv, {name}.png and summary.json to {out}")
    return _finish(args, summary, "\n".join(lines))


def _optimise(args) -> int:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.soo.nonconvex.ga import GA

    from .design_problem import PaperDesignProblem, ParetoDesignProblem, Scenario
    from .evaluation import DaskEngine, LocalEngine
    from .optimisation import optimise
    from .optimisation_report import rms_table, rms_table_markdown, save_result, table4_suspensions
    from .roads import RandomRoad

    if args.population < 2 or args.generations < 1:
        raise UsageError(f"argument --population/--generations: {args.population}/{args.generations} is not "
                         f"allowed; need a population >= 2 and generations >= 1")
    if not 0.0 <= args.transient < args.duration:
        raise UsageError(f"argument --transient: {args.transient} s must lie in [0, --duration = {args.duration} s)")
    baseline = suspension_from(args)
    scenario = Scenario(RandomRoad(args.road_class, args.speed, args.convention, args.road_seed), args.step,
                        args.duration, args.transient, numerics_from(args))
    out = _out_dir(args)
    problem_class, algorithm = ((PaperDesignProblem, GA(pop_size=args.population)) if args.method == "ga" else
                                (ParetoDesignProblem, NSGA2(pop_size=args.population)))
    engine = DaskEngine(args.scheduler) if args.scheduler else LocalEngine(args.workers)
    with engine:
        problem = problem_class(scenario, baseline)
        result = optimise(problem, algorithm, args.generations, engine=engine, seed=args.seed,
                          checkpoint=args.checkpoint, progress=not args.json)
        extra = {}
        if args.method == "ga":
            table = rms_table(scenario, table4_suspensions(result.suspensions[0], baseline), engine)
            extra["table4"] = {k: v.as_dict() for k, v in table.items()}
            (out / "table4.md").write_text(rms_table_markdown(table) + "\n")
    paths = save_result(result, out, name=args.method, extra=extra)
    summary = {"command": "optimise", **result.to_dict(), "files": [str(p) for p in paths.values()]}
    lines = [f"{type(algorithm).__name__}: {result.generations} generations of {args.population} in "
             f"{result.wall_time:.1f} s, {len(result.failures)} failed evaluation(s)"]
    for design, objectives in zip(result.designs()[:5], result.F[:5]):
        lines.append("  " + ", ".join(f"{k} = {v:.5g}" for k, v in design.items())
                     + "  ->  " + ", ".join(f"{o:.5g}" for o in objectives))
    if len(result.F) > 5:
        lines.append(f"  ... {len(result.F)} non-dominated designs in {args.method}_optimum.csv")
    lines.append(f"wrote {', '.join(p.name for p in paths.values())} to {out}")
    return _finish(args, summary, "\n".join(lines))


def _reproduce(args) -> int:
    from .reproduce import reproduce

    summary = reproduce(_out_dir(args), quick=args.quick, workers=args.workers, progress=not args.json)
    return _finish(args, summary, f"wrote the report {Path(args.out) / 'report.md'} "
                                  f"({len(summary['figures'])} figures, {len(summary['tables'])} tables) "
                                  f"in {summary['wall_time_s']:.0f} s")


def _demo(args) -> int:
    from .fmu_runner import FmuSession
    from .indices import index_rms
    from .roads import RandomRoad

    road = RandomRoad(road_class=args.road_class, speed=args.speed, seed=args.seed)
    samples = road.sample_steps(args.step, args.duration)
    suspension = Suspension()
    start = time.perf_counter()
    with FmuSession() as session:
        result = session.run(suspension, samples)
    wall = time.perf_counter() - start
    rms = index_rms({"time": result.time, **result.outputs}, transient=args.transient)
    summary = {"command": "demo", "suspension": suspension.as_dict(),
               "road": {"class": args.road_class, "speed": args.speed, "seed": args.seed,
                        "convention": road.convention},
               "step": args.step, "duration": args.duration, "transient": args.transient,
               "rms": rms.as_dict(), "wall_time_s": round(wall, 3)}
    text = "\n".join([
        f"SA-FOIB (mu = {suspension.mu}, lambda_max = {suspension.lambda_max}, lambda_min = "
        f"{suspension.lambda_min}) on a class-{args.road_class} road at {args.speed} m/s, {args.duration} s at "
        f"{args.step} s steps (seed {args.seed}), RMS after {args.transient} s:",
        f"  body acceleration     {rms.body_acceleration:10.4f} m/s^2",
        f"  suspension deflection {rms.suspension_deflection:10.6f} m",
        f"  wheel dynamic load    {rms.wheel_dynamic_load:10.2f} N",
        f"  (FMU run took {wall:.2f} s)"])
    return _finish(args, summary, text)


# --- parser --------------------------------------------------------------------------------------
def _add_road_arguments(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("road")
    g.add_argument("--road", choices=["harmonic", "random", "profile"], default="random",
                   help="road input (default random)")
    g.add_argument("--amplitude", type=_positive, default=0.01, help="harmonic amplitude [m] (default 0.01)")
    g.add_argument("--frequency", type=_positive, default=1.5, help="harmonic frequency [Hz] (default 1.5)")
    g.add_argument("--road-class", choices=list("ABCDEFGH"), default="C", help="ISO 8608 class (default C)")
    g.add_argument("--speed", type=_positive, default=20.0, help="vehicle speed [m/s] (default 20)")
    g.add_argument("--seed", type=int, default=0, help="random road seed (default 0)")
    g.add_argument("--convention", choices=["unit", "iso"], default="unit",
                   help="white-noise intensity: unit (literature, PSD twice ISO) or iso (default unit)")
    g.add_argument("--profile", type=Path, help="measured profile CSV (distance,elevation in m)")


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``fosusp``."""
    p = argparse.ArgumentParser(prog="fosusp", description="SA-FOIB suspension FMU and its studies")
    sub = p.add_subparsers(dest="command", required=True, metavar="command")

    b = sub.add_parser("build", help="build dist/SAFOIBSuspension.fmu and validate it with fmpy")
    b.add_argument("--dest", default=DIST, type=Path, help="output folder (default dist/)")
    b.add_argument("--json", action="store_true", help="print a JSON summary")
    b.set_defaults(func=_build)

    d = sub.add_parser("demo", help="class-C random-road run of the default SA-FOIB; prints RMS indices")
    d.add_argument("--road-class", default="C", choices=list("ABCDEFGH"), help="ISO 8608 class (default C)")
    d.add_argument("--speed", default=20.0, type=_positive, help="vehicle speed [m/s] (default 20)")
    d.add_argument("--seed", default=0, type=int, help="road seed (default 0)")
    d.add_argument("--duration", default=20.0, type=_positive, help="simulated time [s] (default 20)")
    d.add_argument("--step", default=1e-3, type=_positive, help="communication step [s] (default 1e-3)")
    d.add_argument("--transient", default=2.0, type=_finite, help="start-up time left out of the RMS [s]")
    d.add_argument("--json", action="store_true", help="print a JSON summary instead of text")
    d.set_defaults(func=_demo)

    s = sub.add_parser("simulate", help="one FMU run; writes timeseries.csv/png (+ psd for random roads)")
    _add_suspension_arguments(s)
    _add_road_arguments(s)
    s.add_argument("--duration", type=_positive, help="simulated time [s] (default 20; profile: its length)")
    s.add_argument("--step", type=_positive, default=1e-3, help="communication step [s] (default 1e-3)")
    s.add_argument("--transient", type=_finite, default=2.0, help="start-up time left out of RMS/PSD [s]")
    s.add_argument("--out", default="results/simulate", help="output folder (default results/simulate)")
    s.set_defaults(func=_simulate)

    for name, helptext in (("sweep", "steady-state gains over a frequency range, with resonance peaks"),
                           ("compare", "averaging solution beside the FMU steady state over a frequency range")):
        w = sub.add_parser(name, help=helptext)
        _add_suspension_arguments(w)
        w.add_argument("--fmin", type=_positive, default=0.5, help="lowest frequency [Hz] (default 0.5)")
        w.add_argument("--fmax", type=_positive, default=20.0, help="highest frequency [Hz] (default 20)")
        w.add_argument("--points", type=int, default=40, help="log-spaced frequencies (default 40)")
        w.add_argument("--amplitude", type=_positive, default=0.01, help="road amplitude [m] (default 0.01)")
        w.add_argument("--step", type=_positive, default=5e-4, help="communication step [s] (default 5e-4)")
        w.add_argument("--out", default=f"results/{name}", help=f"output folder (default results/{name})")
        w.set_defaults(func=(lambda a, c=(name == "compare"): _sweep(a, compare=c)))

    o = sub.add_parser("optimise", help="GA (paper) or NSGA-II (Pareto) design of c, lambda_max, lambda_min, mu")
    _add_suspension_arguments(o)
    o.add_argument("--method", choices=["ga", "pareto"], default="ga",
                   help="ga: the paper's weighted objective; pareto: NSGA-II on BA, WDL, SDD (default ga)")
    o.add_argument("--population", type=int, default=50, help="population size (default 50)")
    o.add_argument("--generations", type=int, default=20, help="generations, the first the initial one (default 20)")
    o.add_argument("--seed", type=int, default=0, help="seed of the algorithm (default 0)")
    o.add_argument("--road-class", choices=list("ABCDEFGH"), default="C", help="ISO 8608 class (default C)")
    o.add_argument("--speed", type=_positive, default=20.0, help="vehicle speed [m/s] (default 20)")
    o.add_argument("--convention", choices=["unit", "iso"], default="unit", help="white-noise convention")
    o.add_argument("--road-seed", type=int, default=0, help="seed of the one road every design sees")
    o.add_argument("--duration", type=_positive, default=100.0, help="road duration [s] (default 100)")
    o.add_argument("--step", type=_positive, default=1e-3, help="communication step [s] (default 1e-3)")
    o.add_argument("--transient", type=_finite, default=5.0, help="start-up time left out of the RMS [s]")
    o.add_argument("--scheduler", help="Dask scheduler address (tcp://host:8786): evaluate on that cluster")
    o.add_argument("--checkpoint", type=Path, help="checkpoint file: saved every generation, resumed if present")
    o.add_argument("--out", default="results/optimise", help="output folder (default results/optimise)")
    o.set_defaults(func=_optimise)

    r = sub.add_parser("reproduce", help="our versions of the paper's figures and tables, in one report folder")
    r.add_argument("--quick", action="store_true", help="a reduced version fast enough for CI")
    r.add_argument("--workers", type=_workers, help="worker processes (default: CPUs)")
    r.add_argument("--json", action="store_true", help="print the JSON summary")
    r.add_argument("--out", default="results/report", help="report folder (default results/report)")
    r.set_defaults(func=_reproduce)
    return p


def main(argv=None) -> int:
    """Run the command line; returns the exit status (2 for a refused argument or parameter)."""
    from .fmu_runner import FmuError

    p = parser()
    args = p.parse_args(argv)
    try:
        return args.func(args)
    except UsageError as exc:
        p.exit(2, f"fosusp: error: {exc}\n")
    except FmuError as exc:
        p.exit(2, f"fosusp: error: the FMU refused the run: {exc}\n")


if __name__ == "__main__":
    sys.exit(main())
