"""The ``fosusp`` command line: one entry point, one subcommand per study (see :data:`COMMANDS`).

``build``     build dist/SAFOIBSuspension.fmu (pythonfmu) and dist/SAFOIBSuspensionNative.fmu (C), validated with fmpy
``params``    the FMU's parameters with unit, default, allowed range and meaning (``--toml`` template)
``demo``      a short class-C run of the default SA-FOIB, printing the three RMS indices
``simulate``  one run on a harmonic, random (ISO 8608) or measured-profile road: CSV, plots, summary
``sweep``     steady-state gains over a frequency range through the FMU, with resonance peaks
``compare``   the averaging solution beside the FMU's steady state over a frequency range
``optimise``  the GA on J (or an NSGA-II Pareto front) over c, lambda_max, lambda_min, mu; local or Dask
``reproduce`` the report folder of our versions of the paper's figures and tables (``--quick`` for CI)

Every study takes the parameters by flag (``--mu 1.8``) or from a TOML/JSON file of FMU parameter
names (``--params design.toml``, flags win), prints a machine-readable summary with ``--json`` and shows
progress on stderr.  Results are written atomically (:mod:`.outputs`): an ``--out`` folder is either a
complete result with a ``summary.json`` naming every file, or absent.

Exit status: 0 on success; 2 for a refused argument, option, input file, checkpoint or parameter, or
an output that cannot be written (one line naming it and what is allowed, no traceback); 130 after
Ctrl-C and 143 after SIGTERM (one line saying what was kept; the FMU never sees the signal, see
:mod:`.interrupts`); 1 for an unexpected error, a bug (one line; ``fosusp --debug`` shows the traceback).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import signal
import sys
import tempfile
import time
import tomllib
import traceback
from dataclasses import dataclass, fields
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import host_env
from .fmu_build import DIST, build_fmu
from .harness_fmu import process_fmu
from .interrupts import GUARD, Interrupted
from .outputs import OutputFolderError, ResultFolder, check_destination
from .suspension import Suspension

if TYPE_CHECKING:
    import numpy as np

INDEX_UNITS = {"body_acceleration": "m/s2", "suspension_deflection": "m", "wheel_dynamic_load": "N"}
INDEX_SHORT = {"body_acceleration": "BA", "suspension_deflection": "SDD", "wheel_dynamic_load": "WDL"}
GAIN_UNITS = {"body_acceleration": "1/s2", "suspension_deflection": "m/m", "wheel_dynamic_load": "N/m"}
"""Units of the gains per unit road amplitude (index amplitude / road amplitude)."""
DENSE_POINTS = 400
"""Frequencies of the closed-form curves (traditional FRF, averaging method) drawn over a sweep."""
DESIGN_OPTIONS = ("c", "lambda_max", "lambda_min", "mu")
"""Parameters the optimiser chooses (so they cannot be given to ``optimise``)."""


class UsageError(Exception):
    """A bad argument or input file; reported as ``fosusp: error: ...`` with exit status 2."""


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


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


def _nonnegative(text: str) -> float:
    value = _number(text, positive=False)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a finite number >= 0")
    return value


def _finite(text: str) -> float:
    return _number(text, positive=False)


def _count(minimum: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be an integer >= {minimum}")
        return value
    return parse


# --- parameters ----------------------------------------------------------------------------------
def _add_suspension_arguments(p: argparse.ArgumentParser, chosen: Sequence[str] = ()) -> None:
    """The suspension and numerics options; those in ``chosen`` (the command sets them) are not listed
    in the help, and refused with a message naming them when given (see :func:`parameters_from`)."""
    g = p.add_argument_group("suspension parameters (list them with 'fosusp params'; the FMU checks the ranges)")
    g.add_argument("--params", type=Path,
                   help="TOML or JSON file of FMU parameters, physical or numerics ('fosusp params --toml' "
                        "writes a template)")
    for f in fields(Suspension):
        if f.name == "control":
            g.add_argument("--control", choices=["avs", "passive"], help="valve control (default avs)")
        else:
            g.add_argument(_flag(f.name), dest=f.name, type=_finite,
                           help=argparse.SUPPRESS if f.name in chosen else f"default {f.default}")
    n = p.add_argument_group("FMU numerics")
    n.add_argument("--internal-step", type=_positive, help="largest internal step [s] (FMU default 5e-4)")
    n.add_argument("--memory", choices=["fast", "exact"], help="fractional memory method (default fast)")


def _add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout instead of text")


def _add_out(p, default: str) -> None:
    p.add_argument("--out", default=default, help=f"output folder (default {default}); a previous result of "
                                                  f"the same command there is replaced")
    p.add_argument("--force", action="store_true", help="replace a --out folder holding another command's result")


def _add_workers(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=_count(1), help="worker processes for the FMU runs (default: CPUs)")


def _load_parameter_file(path: Path) -> Dict[str, Any]:
    """The ``--params`` file as FMU parameter name -> value, every key and value checked."""
    from .fmu_variables import parameters

    kind = "TOML" if path.suffix.lower() == ".toml" else "JSON"
    try:
        text = path.read_text()
    except OSError as exc:
        raise UsageError(f"argument --params: cannot read {path}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise UsageError(f"argument --params: {path} is not a text file (not UTF-8); give a TOML or JSON "
                         f"file of parameter = value") from None
    try:
        data = tomllib.loads(text) if kind == "TOML" else json.loads(text)
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise UsageError(f"argument --params: {path} is not valid {kind}: {exc}") from None
    if not isinstance(data, dict):
        raise UsageError(f"argument --params: {path} must hold a table/object of parameter = value")
    declared = {v.name: v for v in parameters(process_fmu())}
    unknown = sorted(set(data) - set(declared))
    if unknown:
        raise UsageError(f"argument --params: unknown parameter(s) {unknown} in {path}; allowed: {list(declared)}")
    for key, value in data.items():
        number = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if key == "control":
            ok, allowed = value in ("avs", "passive") or (number and value in (0, 1)), "avs, passive, 0 or 1"
        elif declared[key].type == "Integer":
            ok, allowed = number and float(value).is_integer(), f"an integer ({declared[key].allowed})"
        else:
            ok, allowed = number, "a finite number"
        if not ok:
            raise UsageError(f"argument --params: {key} = {value!r} in {path} is not allowed; it must be {allowed}")
    return data


def parameters_from(args, refuse: Sequence[str] = ()) -> Tuple[Suspension, Dict[str, float]]:
    """The suspension and the FMU numerics the arguments describe (defaults, the --params file, flags).

    Parameters named in ``refuse`` may not be given at all (the command sets them itself).
    """
    values: Dict[str, Any] = _load_parameter_file(args.params) if args.params is not None else {}
    given = [f"{_flag(name)} (or {name} in --params)" for name in refuse
             if name in values or getattr(args, name, None) is not None]
    if given:
        raise UsageError(f"{', '.join(given)} {_apply(given)} to {args.command}: it chooses "
                         f"{', '.join(refuse)} itself")
    for f in fields(Suspension):
        flag = getattr(args, f.name, None)
        if flag is not None:
            values[f.name] = flag
    if args.internal_step is not None:
        values["internal_step"] = args.internal_step
    if args.memory is not None:
        values["fractional_memory"] = {"fast": 0, "exact": 1}[args.memory]
    if "control" in values:
        values["control"] = {"avs": 1, "passive": 0}.get(values["control"], values["control"])
    if values.get("control") == 0:
        _refuse_valve_options(args, values)
    physical = {f.name for f in fields(Suspension)}
    suspension = Suspension(**{k: (int(v) if k == "control" else float(v)) for k, v in values.items() if k in physical})
    numerics = {k: v for k, v in values.items() if k not in physical}
    return suspension, numerics


PASSIVE_UNUSED = ("lambda_min", "valve_time_constant")
"""Parameters of the valve, which a passive suspension (inertance fixed at b_max) does not have."""


def _refuse_valve_options(args, values: Dict[str, Any]) -> None:
    """Exit 2 if a valve parameter is given with passive control: by flag, or in --params at another
    value than its default (a full template at the defaults stays usable)."""
    defaults = {f.name: f.default for f in fields(Suspension)}
    given = [f"{_flag(name)}" for name in PASSIVE_UNUSED if getattr(args, name, None) is not None]
    given += [f"{name} = {values[name]!r} in --params" for name in PASSIVE_UNUSED
              if getattr(args, name, None) is None and name in values and values[name] != defaults[name]]
    if given:
        raise UsageError(f"{', '.join(given)} {_apply(given)} to --control passive (the inertance is fixed at "
                         f"b_max = lambda_max m1: there is no valve)")


def _refuse_options(args, names: Sequence[str], reason: str) -> None:
    """Exit 2 if any option in ``names`` was given (its value is not None): it does not apply."""
    given = [_flag(name) for name in names if getattr(args, name, None) is not None]
    if given:
        raise UsageError(f"{', '.join(given)} {_apply(given)} {reason}")


def _apply(given: Sequence[str]) -> str:
    return "does not apply" if len(given) == 1 else "do not apply"


def describe(s: Suspension) -> str:
    """The kind of suspension, as the legends name it."""
    if s.lambda_max == 0.0 and s.lambda_min == 0.0:
        return "traditional"
    return "P-FOIB" if s.control == 0 else "SA-FOIB"


def _parameter_text(s: Suspension) -> str:
    text = f"{describe(s)}: c = {s.c:g} N s/m"
    if describe(s) != "traditional":
        text += f", mu = {s.mu:g}, lambda_max = {s.lambda_max:g}"
        if s.control == 1:
            text += f", lambda_min = {s.lambda_min:g}"
    return text


# --- output helpers ------------------------------------------------------------------------------
def _check_out(args) -> None:
    """Exit 2 if ``--out`` cannot take this command's result (see :func:`.outputs.check_destination`)."""
    try:
        check_destination(Path(args.out), args.command, args.force)
    except OutputFolderError as exc:
        raise UsageError(f"argument --out: {exc}") from None


def _result_folder(args) -> ResultFolder:
    """The hidden work folder of ``--out`` (refusals and leftovers of killed runs reported)."""
    try:
        folder = ResultFolder(Path(args.out), args.command, args.force)
    except OutputFolderError as exc:
        raise UsageError(f"argument --out: {exc}") from None
    if folder.removed:
        print(f"fosusp: removed {len(folder.removed)} folder(s) left by earlier runs that were killed: "
              f"{', '.join(str(path) for path in folder.removed)}", file=sys.stderr)
    return folder


def _writable(flag: str, folder: Path) -> None:
    """Exit 2 unless files can be created in ``folder`` (made if missing): checked before any run."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as exc:
        raise UsageError(f"argument {flag}: cannot write into {folder}: {exc.strerror}") from None


def _write_csv(path: Path, header, rows) -> None:
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def _finish(args, summary: Dict, text: str) -> int:
    print(json.dumps(summary, indent=2) if args.json else text)
    sys.stdout.flush()  # a closed pipe shows here, where it is reported, not at exit
    return 0


class _TimeBar:
    """A progress bar over simulated time, fed by :class:`~fosusp_fmu.interruptible_session.InterruptibleSession`.

    It appears at the first step, so a run the FMU refuses when it starts shows only its one error line.
    """

    def __init__(self, total: float, description: str, enabled: bool):
        self.total, self.description, self.enabled = total, description, enabled
        self.bar = None
        self.chunk, self.shown = total / 200.0, 0.0

    def __call__(self, t: float) -> None:
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=self.total, desc=self.description, unit="s", disable=not self.enabled, leave=False,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated "
                                       "[{elapsed}<{remaining}]")
        if t - self.shown >= self.chunk:
            self.bar.update(t - self.shown)
            self.shown = t

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _run_fmu(runs: Dict[str, Suspension], samples, numerics: Dict[str, float], outputs: Sequence[str],
             progress: bool) -> Dict[str, Any]:
    """One FMU run per named suspension on the same road, in this process, with a progress bar each."""
    from .interruptible_session import InterruptibleSession

    results = {}
    duration = float(samples.time[-1])
    with InterruptibleSession(process_fmu()) as session:
        for label, suspension in runs.items():
            session.on_step = bar = _TimeBar(duration, label, progress)
            try:
                results[label] = session.run(suspension, samples, numerics=numerics, outputs=outputs)
            except Interrupted as exc:
                exc.run = label  # the message says which of the runs stopped
                raise
            finally:
                bar.close()
    return results


def _rms_lines(rms: Dict[str, Dict[str, float]], main: str, base: Optional[str]) -> List[str]:
    """Text lines: each index's RMS and, with a baseline, the per-cent change against it."""
    from .indices import INDICES

    lines = []
    for n in INDICES:
        line = f"  {n:22s} {rms[main][n]:10.5g} {INDEX_UNITS[n]:5s}"
        if base is not None:
            line += f"  ({base} {rms[base][n]:.5g}, {100.0 * (rms[main][n] / rms[base][n] - 1.0):+.1f} %)"
        lines.append(line)
    return lines


def _rms_change(rms: Dict[str, Dict[str, float]], main: str, base: str) -> Dict[str, float]:
    return {n: 100.0 * (rms[main][n] / rms[base][n] - 1.0) for n in rms[main]}


# --- subcommands ---------------------------------------------------------------------------------
def _build(args) -> int:
    from .fmu_system import build_system
    from .native_build import build_native_fmu
    from .road_fmu_build import build_road_fmu

    _writable("--dest", args.dest)
    if not args.json:
        print(f"building the FMUs from fmu_src/ into {args.dest} ...", file=sys.stderr)
    path = build_fmu(args.dest)
    native = build_native_fmu(args.dest)
    road = build_road_fmu(args.dest)
    osp, ssp = build_system(args.dest)
    return _finish(args, {"command": "build", "fmu": str(path), "native_fmu": str(native), "road_fmu": str(road),
                          "osp_system": str(osp), "ssp": str(ssp), "validation_problems": 0},
                   f"built and validated {path}, {native} and {road} (fmpy validator: no problems); "
                   f"wrote {osp} and {ssp}")


def _params(args) -> int:
    from .fmu_variables import outputs, parameters

    fmu = process_fmu()
    table = parameters(fmu)
    if args.toml is not None:
        lines = ["# FMU parameters of SAFOIBSuspension (every value is the FMU's default); delete what you",
                 "# do not change and pass the file with --params. Units are SI.", ""]
        for v in table:
            lines += [f"# {v.meaning} [{v.unit or '-'}]; allowed: {v.allowed}", f"{v.name} = {_toml_value(v)}", ""]
        try:
            args.toml.write_text("\n".join(lines))
        except OSError as exc:
            raise UsageError(f"argument --toml: cannot write {args.toml}: {exc.strerror}") from None
    rows = [{"name": v.name, "unit": v.unit, "default": v.start, "allowed": v.allowed, "meaning": v.meaning}
            for v in table]
    series = [{"name": v.name, "unit": v.unit, "meaning": v.meaning} for v in outputs(fmu)]
    width, allowed = max(len(v["name"]) for v in rows + series), max(len(r["allowed"]) for r in rows)
    text = ["parameters (set with flags or --params):",
            f"  {'name':{width}s}  {'unit':6s}  {'default':>8s}  {'allowed':{allowed}s}  meaning"]
    text += [f"  {r['name']:{width}s}  {r['unit'] or '-':6s}  {r['default']:>8s}  {r['allowed']:{allowed}s}  "
             f"{r['meaning']}" for r in rows]
    limits = cross_limits()
    text += ["limits across parameters (the FMU refuses a run that breaks one):"]
    text += [f"  {c['rule']}  ({c['meaning']})" for c in limits]
    text += ["outputs (time-series columns; choose with simulate --outputs):"]
    text += [f"  {r['name']:{width}s}  {r['unit'] or '-':6s}  {r['meaning']}" for r in series]
    if args.toml is not None:
        text.append(f"wrote the template {args.toml}")
    return _finish(args, {"command": "params", "parameters": rows, "limits": limits, "outputs": series},
                   "\n".join(text))


def cross_limits() -> List[Dict[str, str]]:
    """The FMU's limits that tie several parameters together (each parameter's own range is in its row)."""
    d = Suspension()
    fastest = math.sqrt(d.k1 / d.m1 + (d.k1 + d.kt) / d.m2)
    return [{"rule": "lambda_min <= lambda_max", "meaning": "the small inertance cannot exceed the large one"},
            {"rule": "internal_step <= 1/sqrt(k1/m1 + (k1 + kt)/m2) with control = 1",
             "meaning": f"AVS runs must resolve the fastest mode; {1.0 / fastest:.4g} s at the default masses "
                        f"and stiffnesses"}]


def _toml_value(v) -> str:
    if v.type == "Integer":
        return str(int(float(v.start)))
    return repr(float(v.start))


ROAD_OPTIONS = {"harmonic": ("amplitude", "frequency"), "random": ("road_class", "speed", "seed", "convention"),
                "profile": ("profile", "speed")}
ROAD_DEFAULTS = {"amplitude": 0.01, "frequency": 1.5, "road_class": "C", "speed": 20.0, "seed": 0,
                 "convention": "unit"}
MILLIMETRE_HINT = 1.0
"""A measured profile whose elevations span more than this [m] is probably in millimetres: warned."""


def _road_from(args):
    """The road of ``simulate`` and its duration; options of another road kind are refused."""
    import numpy as np

    from .roads import HarmonicRoad, MeasuredRoad, RandomRoad

    others = sorted({o for opts in ROAD_OPTIONS.values() for o in opts} - set(ROAD_OPTIONS[args.road]))
    _refuse_options(args, others, f"to --road {args.road} (it takes "
                                  f"{', '.join(_flag(o) for o in ROAD_OPTIONS[args.road])})")
    value = {o: (getattr(args, o) if getattr(args, o) is not None else ROAD_DEFAULTS.get(o))
             for o in ROAD_OPTIONS[args.road]}
    if args.road == "harmonic":
        return HarmonicRoad(value["amplitude"], value["frequency"]), args.duration or 20.0
    if args.road == "random":
        return RandomRoad(value["road_class"], value["speed"], value["convention"], value["seed"]), \
            args.duration or 20.0
    if args.profile is None:
        raise UsageError("argument --profile: required with --road profile (a CSV of distance,elevation in m)")
    try:
        road = MeasuredRoad.from_csv(args.profile, value["speed"])
    except OSError as exc:
        raise UsageError(f"argument --profile: cannot read {args.profile}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise UsageError(f"argument --profile: {args.profile} is not a text file (not UTF-8); give a CSV of "
                         f"distance,elevation lines in m") from None
    except ValueError as exc:
        raise UsageError(f"argument --profile: {exc}") from None
    span = float(np.ptp(road.elevation))
    if span > MILLIMETRE_HINT:
        print(f"fosusp: warning: the elevations of {args.profile} span {span:g} m; the profile must be in "
              f"metres (divide millimetres by 1000)", file=sys.stderr)
    duration = args.duration if args.duration is not None else args.step * math.floor(road.duration / args.step)
    if duration > road.duration * (1 + 1e-12):
        raise UsageError(f"argument --duration: {duration} s is longer than the profile ({road.duration:.6g} s "
                         f"at {value['speed']} m/s)")
    return road, duration


def _output_stride(args, duration: float) -> int:
    """Communication steps per written row (``--output-interval`` must be a whole number of steps, and
    no longer than the run)."""
    if args.output_interval is None:
        return 1
    if args.output_interval > duration:
        raise UsageError(f"argument --output-interval: {args.output_interval} s is not allowed; it must not "
                         f"exceed the run ({duration:g} s)")
    ratio = args.output_interval / args.step
    stride = round(ratio)
    if stride < 1 or abs(ratio - stride) > 1e-9 * ratio:
        raise UsageError(f"argument --output-interval: {args.output_interval} s is not allowed; it must be a "
                         f"whole multiple of --step ({args.step} s)")
    return stride


ROAD_COLUMN = "x0"
"""The road input, a column of ``timeseries.csv`` beside the FMU's outputs."""


def _chosen_outputs(args) -> List[str]:
    """The columns of ``timeseries.csv`` after ``time``: the road and every output, or those chosen."""
    from .fmu_variables import outputs

    available = [ROAD_COLUMN, *(v.name for v in outputs(process_fmu()))]
    if args.outputs is None:
        return available
    chosen = [name.strip() for name in args.outputs.split(",") if name.strip()]
    unknown = [name for name in chosen if name not in available]
    if unknown or not chosen:
        raise UsageError(f"argument --outputs: {unknown or args.outputs!r} is not allowed; choose from {available}")
    return list(dict.fromkeys(chosen))


def _simulate(args) -> int:
    import numpy as np

    from . import plots
    from .fmu_variables import unit_of
    from .indices import INDICES, index_rms, psd, run_indices
    from .valve_duty import VALVE_OUTPUTS

    suspension, numerics = parameters_from(args)
    road, duration = _road_from(args)
    if args.transient >= duration:
        raise UsageError(f"argument --transient: {args.transient} s must be shorter than the run ({duration} s)")
    stride, columns = _output_stride(args, duration), _chosen_outputs(args)
    outputs = [c for c in columns if c != ROAD_COLUMN]
    panels = list(INDICES) if args.outputs is None else columns  # the plot shows what was chosen
    try:
        samples = road.sample_steps(args.step, duration)
    except ValueError as exc:
        raise UsageError(f"argument --step/--duration: {exc}") from None
    fmu = process_fmu()
    main = describe(suspension)
    runs = {main: suspension}
    base = None
    if not args.no_baseline and suspension != suspension.traditional():
        base = "traditional"
        runs[base] = suspension.traditional()
    recorded = list(dict.fromkeys([*INDICES, *VALVE_OUTPUTS, *outputs]))
    with _result_folder(args) as folder:
        start = time.perf_counter()
        results = _run_fmu(runs, samples, numerics, recorded, progress=not args.json)
        wall = time.perf_counter() - start
        rms = {label: index_rms({"time": r.time, **r.outputs}, transient=args.transient).as_dict()
               for label, r in results.items()}
        result = results[main]
        every = run_indices({"time": result.time, **result.outputs}, suspension, transient=args.transient)
        compared = [n for n in INDICES if n in outputs] if base else []  # the baseline's columns: the same indices
        header = ["time", *columns, *(f"{n}_{base}" for n in compared)]
        series = {ROAD_COLUMN: samples.value, **{n: result[n] for n in recorded}}
        data = [result.time, *(series[c] for c in columns), *(results[base][n] for n in compared)]
        _write_csv(folder.path("timeseries.csv"), header, zip(*(np.asarray(d)[::stride] for d in data)))
        units = {"timeseries.csv": {h: unit_of(fmu, h.removesuffix(f"_{base}") if base else h) or
                                    ("s" if h == "time" else "m" if h == ROAD_COLUMN else "") for h in header}}
        title = (f"{_parameter_text(suspension)}; {args.road} road {_road_text(args, road)}, "
                 f"{duration:g} s at {args.step:g} s; RMS after {args.transient:g} s")
        notes = {n: f"RMS {rms[main][n]:.4g} {INDEX_UNITS[n]}" +
                 (f", {base} {rms[base][n]:.4g} ({_rms_change(rms, main, base)[n]:+.1f} %)" if base else "")
                 for n in INDICES}
        curves = [plots.Curve(main, result.time, {n: series[n] for n in panels}, color="C0", width=0.8)]
        if base:
            curves.insert(0, plots.Curve(f"{base} (passive, no inerter)", result.time,
                                         {n: results[base][n] for n in INDICES if n in panels}, color="0.6",
                                         width=0.8))
        plots.index_figure(folder.path("timeseries.png"),
                           [plots.Row(curves, "time [s]",
                                      {n: f"{n} [{unit_of(fmu, n) or ('m' if n == ROAD_COLUMN else '-')}]"
                                       for n in panels},
                                      panel_notes=notes, shade=(0.0, args.transient, "start-up (not in the RMS)")
                                      if args.transient > 0 else None)], title, vertical=True, names=panels)
        if args.road == "random":
            segment = min(20.0, duration - args.transient)
            spectra = {label: {n: psd(r.time, r[n], args.transient, segment) for n in INDICES}
                       for label, r in results.items()}
            f = spectra[main][INDICES[0]][0]
            psd_header = ["frequency_hz"] + [f"{n}_psd{'' if label == main else '_' + label}"
                                             for label in results for n in INDICES]
            _write_csv(folder.path("psd.csv"), psd_header,
                       zip(f, *(spectra[label][n][1] for label in results for n in INDICES)))
            units["psd.csv"] = {"frequency_hz": "Hz", **{h: _psd_unit(h.split("_psd")[0]) for h in psd_header[1:]}}
            psd_curves = [plots.Curve(label if label == main else f"{label} (passive, no inerter)", f[1:],
                                      {n: spectra[label][n][1][1:] for n in INDICES},
                                      color="C0" if label == main else "0.6", width=0.9) for label in results]
            plots.index_figure(folder.path("psd.png"),
                               [plots.Row(psd_curves[::-1], "frequency [Hz]",
                                          {n: f"PSD [{_psd_unit(n)}]" for n in INDICES},
                                          logx=True, logy=True)],
                               f"Welch PSD after {args.transient:g} s ({segment:g} s segments): " + title)
        summary = {"command": "simulate", "suspension": suspension.as_dict(), "numerics": numerics,
                   "road": {"kind": args.road, **{k: v for k, v in vars(road).items()
                                                  if not isinstance(v, np.ndarray)}},
                   "step": args.step, "duration": duration, "transient": args.transient,
                   "output_interval": args.step * stride, "outputs": columns, "rms": rms[main],
                   "baseline": ({"suspension": base, "rms": rms[base], "change_percent": _rms_change(rms, main, base)}
                                if base else None),
                   "indices": every.as_dict(), "switches": int(result["switch_count"][-1]),
                   "wall_time_s": round(wall, 3), "units": units}
        summary = folder.commit(summary)
    text = "\n".join([f"{_parameter_text(suspension)}", f"{args.road} road {_road_text(args, road)}, "
                      f"{duration:g} s at {args.step:g} s steps; RMS after {args.transient:g} s:"]
                     + _rms_lines(rms, main, base) + every.lines()
                     + [f"wrote {', '.join(summary['files'])} to {folder.final}"])
    return _finish(args, summary, text)


def _psd_unit(index: str) -> str:
    unit = INDEX_UNITS[index]
    return f"({unit})^2/Hz" if "/" in unit else f"{unit}^2/Hz"


def _road_text(args, road) -> str:
    if args.road == "harmonic":
        return f"({road.amplitude:g} m at {road.frequency:g} Hz)"
    if args.road == "random":
        return f"(class {road.road_class} at {road.speed:g} m/s, seed {road.seed})"
    return f"({Path(args.profile).name} at {road.speed:g} m/s)"


def _frequencies(args) -> "np.ndarray":
    import numpy as np

    if not args.fmin < args.fmax:
        raise UsageError(f"argument --fmax: {args.fmax} Hz must exceed --fmin {args.fmin} Hz")
    return np.geomspace(args.fmin, args.fmax, args.points)


def _resolved(args, frequencies: "np.ndarray", numerics: Dict[str, float]) -> "np.ndarray":
    """The frequencies the steps resolve: the others refused, or left out with a warning (--skip-unresolved)."""
    from .sweeps import DEFAULT_INTERNAL_STEP, UnresolvedFrequencyError, check_resolved, resolved_frequency

    internal_step = float(numerics.get("internal_step", DEFAULT_INTERNAL_STEP))
    try:
        check_resolved(frequencies, args.step, internal_step)
        return frequencies
    except UnresolvedFrequencyError as exc:
        if not args.skip_unresolved:
            raise UsageError(f"argument --fmax: {exc}; lower --fmax, shorten --step or --internal-step, or add "
                             f"--skip-unresolved") from None
        kept = frequencies[frequencies <= resolved_frequency(args.step, internal_step)]
        if len(kept) == 0:
            raise UsageError(f"argument --fmin: every frequency is unresolved: {exc}") from None
        print(f"fosusp: warning: left out {len(frequencies) - len(kept)} frequencies: {exc}", file=sys.stderr)
        return kept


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
    import numpy as np

    from . import plots
    from .analytical import averaging_gains, linear_gains
    from .indices import INDICES
    from .sweeps import compare_averaging, frequency_sweep

    suspension, numerics = parameters_from(args)
    frequencies = _resolved(args, _frequencies(args), numerics)
    name = "compare" if compare else "sweep"
    main = describe(suspension)
    traditional = linear_gains(suspension.traditional(), frequencies)
    dense = np.geomspace(frequencies[0], frequencies[-1], DENSE_POINTS)  # closed-form curves are cheap: drawn smooth
    curves = {"traditional": linear_gains(suspension.traditional(), dense)}
    if compare:
        curves["averaging"] = averaging_gains(suspension, dense)
    with _result_folder(args) as folder:
        start = time.perf_counter()
        run = compare_averaging if compare else frequency_sweep
        outcome = run(suspension, frequencies, args.amplitude, args.step, numerics, args.workers,
                      progress=not args.json)
        wall = time.perf_counter() - start
        response = outcome.fmu if compare else outcome
        table: Dict[str, Tuple[np.ndarray, str]] = {"frequency_hz": (frequencies, "Hz")}  # column: values, unit
        for n in INDICES:
            g = response.first_harmonic[n]
            table.update({f"{n}_gain": (np.abs(g), GAIN_UNITS[n]), f"{n}_phase_rad": (np.angle(g), "rad"),
                          f"{n}_half_peak_to_peak_gain": (response.half_peak_to_peak[n], GAIN_UNITS[n]),
                          f"{n}_traditional_gain": (np.abs(getattr(traditional, n)), GAIN_UNITS[n])})
            if compare:
                table.update({f"{n}_averaging_gain": (np.abs(outcome.averaging[n]), GAIN_UNITS[n]),
                              f"{n}_averaging_relative_difference": (outcome.relative_difference(n), "1")})
        _write_csv(folder.path(f"{name}.csv"), list(table), zip(*(values for values, _ in table.values())))
        units = {column: unit for column, (_, unit) in table.items()}
        _write_csv(folder.path(f"{name}_curves.csv"),
                   ["frequency_hz"] + [f"{n}_{kind}_gain" for kind in curves for n in INDICES],
                   zip(dense, *(np.abs(getattr(gains, n)) for gains in curves.values() for n in INDICES)))
        gains = [plots.Curve("traditional (exact, passive)", dense,
                             {n: np.abs(getattr(curves["traditional"], n)) for n in INDICES}, style="dashed",
                             color="0.5"),
                 plots.Curve(f"{main} (FMU, first harmonic)", frequencies,
                             {n: np.abs(response.first_harmonic[n]) for n in INDICES},
                             style="markers" if compare else "linemarkers", color="C0")]
        if compare:
            gains.append(plots.Curve(f"{main} (averaging method)", dense,
                                     {n: np.abs(getattr(curves["averaging"], n)) for n in INDICES}, color="C3"))
        ylabels = {n: f"|{INDEX_SHORT[n]}| / X0 [{GAIN_UNITS[n]}]" for n in INDICES}
        rows = [plots.Row(gains, "frequency [Hz]", ylabels, logx=True, logy=True, title="gain per road amplitude")]
        if compare:
            rows.append(plots.Row([plots.Curve(None, frequencies, {n: 100.0 * outcome.relative_difference(n)
                                                                   for n in INDICES}, style="linemarkers", color="C3")],
                                  "frequency [Hz]", {n: "averaging / FMU - 1 [%]" for n in INDICES}, logx=True,
                                  title="averaging against the FMU", hlines={n: 0.0 for n in INDICES}))
        title = (f"{'Averaging method against the FMU' if compare else 'Steady-state gains through the FMU'}: "
                 f"{_parameter_text(suspension)}; road amplitude X0 = {args.amplitude:g} m, step {args.step:g} s")
        plots.index_figure(folder.path(f"{name}.png"), rows, title)
        summary = {"command": name, "suspension": suspension.as_dict(), "numerics": numerics,
                   "amplitude": args.amplitude, "step": args.step, "frequencies_hz": frequencies.tolist(),
                   "peaks": _peaks(response), "wall_time_s": round(wall, 3),
                   "units": {f"{name}.csv": units, f"{name}_curves.csv": {"frequency_hz": "Hz", **{
                       f"{n}_{kind}_gain": GAIN_UNITS[n] for kind in curves for n in INDICES}}}}
        if compare:
            summary["max_relative_difference"] = {n: float(np.max(np.abs(outcome.relative_difference(n))))
                                                  for n in INDICES}
        summary = folder.commit(summary)
    lines = [f"{name}: {_parameter_text(suspension)}; {len(frequencies)} frequencies "
             f"{frequencies[0]:g}-{frequencies[-1]:g} Hz in {wall:.1f} s"]
    for n, p in summary["peaks"].items():
        if "low" in p:
            lines.append(f"  {n:22s} peaks {p['low']['frequency']:.3f} Hz ({p['low']['value']:.4g} {GAIN_UNITS[n]}), "
                         f"{p['high']['frequency']:.3f} Hz ({p['high']['value']:.4g} {GAIN_UNITS[n]})")
        else:
            lines.append(f"  {n:22s} no two resonance peaks in the swept range: {p['note']}")
    if compare:
        lines += [f"  averaging vs FMU, largest |difference| {n}: {v:.2%}"
                  for n, v in summary["max_relative_difference"].items()]
    lines.append(f"wrote {', '.join(summary['files'])} to {folder.final}")
    return _finish(args, summary, "\n".join(lines))


def _check_engine_options(args) -> None:
    """Exit 2 for engine options that do not go together or a scheduler address that does not parse:
    at once, before the slow imports (and before any wait for a scheduler)."""
    from .scheduler_address import SchedulerAddressError, scheduler_location

    if args.scheduler is None:
        _refuse_options(args, ["scheduler_timeout"], "without --scheduler")
        return
    _refuse_options(args, ["workers"], "with --scheduler (the cluster's workers run the FMU)")
    try:
        scheduler_location(args.scheduler)
    except SchedulerAddressError as exc:
        raise UsageError(f"argument --scheduler: {exc}") from None


def _engine(args):
    """The evaluation engine of ``optimise``: a local pool, or a Dask client connected within the timeout
    (the options checked by :func:`_check_engine_options`)."""
    from .evaluation import SCHEDULER_TIMEOUT, DaskEngine, LocalEngine, SchedulerError, connect_scheduler

    if args.scheduler is None:
        return LocalEngine(args.workers), None
    timeout = args.scheduler_timeout if args.scheduler_timeout is not None else SCHEDULER_TIMEOUT
    try:
        client = connect_scheduler(args.scheduler, timeout)
    except SchedulerError as exc:
        raise UsageError(f"argument --scheduler: {exc}; give the address of a running Dask scheduler like "
                         f"tcp://host:8786 (or a longer --scheduler-timeout)") from None
    return DaskEngine(client), client


def _optimise(args) -> int:
    _check_engine_options(args)
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.soo.nonconvex.ga import GA

    from .batch import Task, run_task
    from .design_problem import PaperDesignProblem, ParetoDesignProblem, Scenario
    from .indices import run_indices
    from .optimisation import CheckpointError, check_checkpoint, load_checkpoint, optimise, recorded_reference
    from .optimisation_report import rms_table, rms_table_markdown, save_result, table4_suspensions
    from .roads import RandomRoad

    if not 0.0 <= args.transient < args.duration:
        raise UsageError(f"argument --transient: {args.transient} s must lie in [0, --duration = {args.duration} s)")
    baseline, numerics = parameters_from(args, refuse=DESIGN_OPTIONS)
    scenario = Scenario(RandomRoad(args.road_class, args.speed, args.convention, args.road_seed), args.step,
                        args.duration, args.transient, numerics, objective=args.objective)
    problem_class, algorithm = ((PaperDesignProblem, GA(pop_size=args.population)) if args.method == "ga" else
                                (ParetoDesignProblem, NSGA2(pop_size=args.population)))
    if args.checkpoint is not None:  # refused now, before anything is simulated
        _writable("--checkpoint", args.checkpoint.parent)
        if args.checkpoint.exists():
            try:  # against this run's settings with the checkpoint's reference (simulated later, then compared)
                state = load_checkpoint(args.checkpoint)
                recorded = problem_class(scenario, baseline, reference=recorded_reference(state, args.checkpoint))
                check_checkpoint(state, args.checkpoint, recorded, algorithm, args.seed)
            except CheckpointError as exc:
                raise UsageError(f"argument --checkpoint: {exc}") from None
    _check_out(args)  # before waiting for a scheduler, which may take --scheduler-timeout
    engine, client = _engine(args)
    try:
        with engine, _result_folder(args) as folder:
            if not args.json:
                print(f"simulating the traditional reference ({args.duration:g} s road) ...", file=sys.stderr)
            problem = problem_class(scenario, baseline)
            try:
                result = optimise(problem, algorithm, args.generations, engine=engine, seed=args.seed,
                                  checkpoint=args.checkpoint, progress=not args.json)
            except CheckpointError as exc:
                raise UsageError(f"argument --checkpoint: {exc}") from None
            extra = {}
            if args.method == "ga":
                if not args.json:
                    print("simulating the five suspensions of Table 4 on the same road ...", file=sys.stderr)
                table = rms_table(scenario, table4_suspensions(result.suspensions[0], baseline), engine)
                extra["table4"] = {k: v.as_dict() for k, v in table.items()}
                folder.path("table4.md").write_text(rms_table_markdown(table) + "\n")
            best = result.suspensions[0]
            if not args.json:
                print("simulating the first design once more for its comfort, road holding and valve duty ...",
                      file=sys.stderr)
            best_run = run_task(Task(best, scenario.road, scenario.step, scenario.duration,
                                     numerics=dict(scenario.numerics)))
            best_indices = run_indices({"time": best_run.time, **best_run.outputs}, best, scenario.transient)
            extra["first_design_indices"] = best_indices.as_dict()
            paths = save_result(result, folder.work, name=args.method, extra=extra)
            for path in paths.values():
                folder.path(path.name)
            design_units = {"c": "N.s/m", "lambda_max": "1", "lambda_min": "1", "mu": "1",
                            **{o: "1" for o in result.objective_names},
                            **{f"rms_{n}": INDEX_UNITS[n] for n in INDEX_UNITS}}
            summary = folder.commit({"command": "optimise", **result.to_dict(),
                                     "checkpoint": str(args.checkpoint) if args.checkpoint else None,
                                     "units": {f"{args.method}_optimum.csv": design_units,
                                               f"{args.method}_population.csv": design_units}})
    finally:
        if client is not None:
            client.close()
    objectives = result.objective_names
    lines = [f"{type(algorithm).__name__}: {result.generations} generations of {args.population} in "
             f"{result.wall_time:.1f} s, {len(result.failures)} failed evaluation(s)"
             + (f", resumed from generation {result.resumed_from}" if result.resumed_from else ""),
             (f"  objective J = {'a_w/a_w_trad' if args.objective == 'comfort' else 'BA/BA_trad'} + WDL/WDL_trad "
              f"(RMS over the traditional suspension's{'; a_w: ISO 2631-1 weighted BA' if args.objective == 'comfort' else ''}"
              "; J = 2 for it, smaller is better)" if objectives == ["J"] else
              "  objectives " + ", ".join(INDEX_SHORT.get(o, o) for o in objectives)
              + ": each RMS over the traditional suspension's (1 for it, smaller is better)")]
    for design, values in zip(result.designs()[:5], result.F[:5]):
        lines.append("  " + ", ".join(f"{k} = {v:.5g}" for k, v in design.items()) + "  ->  "
                     + ", ".join(f"{INDEX_SHORT.get(o, o)} = {v:.5g}" for o, v in zip(objectives, values)))
    if len(result.F) > 5:
        lines.append(f"  ... {len(result.F)} non-dominated designs in {args.method}_optimum.csv")
    lines += ["every index of the first design above (one full run):", *best_indices.lines()]
    lines.append(f"wrote {', '.join(summary['files'])} to {folder.final}")
    return _finish(args, summary, "\n".join(lines))


def _reproduce(args) -> int:
    from .reproduce import reproduce

    with _result_folder(args) as folder:
        summary = reproduce(folder.work, quick=args.quick, workers=args.workers, progress=not args.json)
        for path in sorted(folder.work.rglob("*")):
            if path.is_file() and path.name != "summary.json":
                folder.path(str(path.relative_to(folder.work)))
        summary = folder.commit({"command": "reproduce", **summary, "out_dir": str(folder.final.resolve())})
    return _finish(args, summary, f"wrote the report {folder.final / 'report.md'} "
                                  f"({len(summary['figures'])} figures, {len(summary['tables'])} tables) "
                                  f"in {summary['wall_time_s']:.0f} s")


def _demo(args) -> int:
    from .indices import INDICES, index_rms, run_indices
    from .roads import RandomRoad
    from .valve_duty import VALVE_OUTPUTS

    if args.transient >= args.duration:
        raise UsageError(f"argument --transient: {args.transient} s must be shorter than the run "
                         f"(--duration {args.duration} s)")
    road = RandomRoad(road_class=args.road_class, speed=args.speed, seed=args.seed)
    try:
        samples = road.sample_steps(args.step, args.duration)
    except ValueError as exc:
        raise UsageError(f"argument --step/--duration: {exc}") from None
    suspension = Suspension()
    start = time.perf_counter()
    results = _run_fmu({"SA-FOIB": suspension, "traditional": suspension.traditional()}, samples, {},
                       list(dict.fromkeys([*INDICES, *VALVE_OUTPUTS])), progress=not args.json)
    wall = time.perf_counter() - start
    rms = {label: index_rms({"time": r.time, **r.outputs}, transient=args.transient).as_dict()
           for label, r in results.items()}
    sa_foib = results["SA-FOIB"]
    every = run_indices({"time": sa_foib.time, **sa_foib.outputs}, suspension, transient=args.transient)
    summary = {"command": "demo", "suspension": suspension.as_dict(),
               "road": {"class": args.road_class, "speed": args.speed, "seed": args.seed,
                        "convention": road.convention},
               "step": args.step, "duration": args.duration, "transient": args.transient,
               "rms": rms["SA-FOIB"], "indices": every.as_dict(), "baseline": {"suspension": "traditional", "rms": rms["traditional"],
                                                   "change_percent": _rms_change(rms, "SA-FOIB", "traditional")},
               "wall_time_s": round(wall, 3)}
    text = "\n".join([f"{_parameter_text(suspension)} on a class-{args.road_class} road at {args.speed:g} m/s, "
                      f"{args.duration:g} s at {args.step:g} s steps (seed {args.seed}), RMS after "
                      f"{args.transient:g} s:", *_rms_lines(rms, "SA-FOIB", "traditional"), *every.lines(),
                      f"  (two FMU runs took {wall:.2f} s)"])
    return _finish(args, summary, text)


# --- parser --------------------------------------------------------------------------------------
def _build_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dest", default=DIST, type=Path, help="output folder (default dist/)")
    _add_json(p)


def _params_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--toml", type=Path, help="also write a TOML template of every parameter at its default")
    _add_json(p)


def _demo_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--road-class", default="C", choices=list("ABCDEFGH"), help="ISO 8608 class (default C)")
    p.add_argument("--speed", default=20.0, type=_positive, help="vehicle speed [m/s] (default 20)")
    p.add_argument("--seed", default=0, type=_count(0), help="road seed, an integer >= 0 (default 0)")
    p.add_argument("--duration", default=20.0, type=_positive, help="simulated time [s] (default 20)")
    p.add_argument("--step", default=1e-3, type=_positive, help="communication step [s] (default 1e-3)")
    p.add_argument("--transient", default=2.0, type=_nonnegative,
                   help="start-up time left out of the RMS [s], shorter than --duration (default 2)")
    _add_json(p)


def _simulate_arguments(p: argparse.ArgumentParser) -> None:
    _add_suspension_arguments(p)
    g = p.add_argument_group("road (each option applies to the road kinds named)")
    g.add_argument("--road", choices=list(ROAD_OPTIONS), default="random", help="road input (default random)")
    g.add_argument("--amplitude", type=_positive, help="harmonic: amplitude [m] (default 0.01)")
    g.add_argument("--frequency", type=_positive, help="harmonic: frequency [Hz] (default 1.5)")
    g.add_argument("--road-class", choices=list("ABCDEFGH"), help="random: ISO 8608 class (default C)")
    g.add_argument("--speed", type=_positive, help="random, profile: vehicle speed [m/s] (default 20)")
    g.add_argument("--seed", type=_count(0), help="random: road seed, an integer >= 0 (default 0)")
    g.add_argument("--convention", choices=["unit", "iso"],
                   help="random: white-noise intensity, unit (literature, PSD twice ISO) or iso (default unit)")
    g.add_argument("--profile", type=Path, help="profile: measured profile CSV (distance,elevation in m)")
    p.add_argument("--duration", type=_positive, help="simulated time [s] (default 20; profile: its length)")
    p.add_argument("--step", type=_positive, default=1e-3, help="communication step [s] (default 1e-3)")
    p.add_argument("--transient", type=_nonnegative, default=2.0,
                   help="start-up time left out of RMS/PSD [s], shorter than the run (default 2)")
    o = p.add_argument_group("output")
    o.add_argument("--output-interval", type=_positive,
                   help="time between written rows [s], a whole multiple of --step and no longer than the run "
                        "(default: every step)")
    o.add_argument("--outputs", help="comma-separated columns to write and plot: FMU outputs ('fosusp params' lists "
                                     "them) and x0, the road; e.g. body_acceleration,inertance (default all)")
    o.add_argument("--no-baseline", action="store_true",
                   help="do not also simulate the traditional suspension (no inerter) for comparison")
    _add_out(o, "results/simulate")
    _add_json(p)


def _sweep_arguments(name: str) -> Callable[[argparse.ArgumentParser], None]:
    def add(p: argparse.ArgumentParser) -> None:
        _add_suspension_arguments(p)
        p.add_argument("--fmin", type=_positive, default=0.5, help="lowest frequency [Hz] (default 0.5)")
        p.add_argument("--fmax", type=_positive, default=20.0, help="highest frequency [Hz] (default 20)")
        p.add_argument("--points", type=_count(2), default=40, help="log-spaced frequencies (default 40)")
        p.add_argument("--amplitude", type=_positive, default=0.01, help="road amplitude [m] (default 0.01)")
        p.add_argument("--step", type=_positive, default=5e-4, help="communication step [s] (default 5e-4)")
        p.add_argument("--skip-unresolved", action="store_true",
                       help="leave out, with a warning, frequencies the internal step cannot resolve (default: "
                            "refuse them)")
        _add_workers(p)
        _add_out(p, f"results/{name}")
        _add_json(p)
    return add


def _optimise_arguments(p: argparse.ArgumentParser) -> None:
    _add_suspension_arguments(p, chosen=DESIGN_OPTIONS)
    p.add_argument("--method", choices=["ga", "pareto"], default="ga",
                   help="ga: minimise J = BA/BA_trad + WDL/WDL_trad; pareto: NSGA-II on BA, WDL, SDD (default ga)")
    p.add_argument("--population", type=_count(2), default=50, help="population size (default 50)")
    p.add_argument("--generations", type=_count(1), default=20,
                   help="generations, the first the initial one (default 20)")
    p.add_argument("--seed", type=_count(0), default=0, help="seed of the algorithm, an integer >= 0 (default 0)")
    p.add_argument("--road-class", choices=list("ABCDEFGH"), default="C", help="ISO 8608 class (default C)")
    p.add_argument("--speed", type=_positive, default=20.0, help="vehicle speed [m/s] (default 20)")
    p.add_argument("--convention", choices=["unit", "iso"], default="unit",
                   help="white-noise intensity, unit (literature, PSD twice ISO) or iso (default unit)")
    p.add_argument("--road-seed", type=_count(0), default=0,
                   help="seed of the one road every design sees, an integer >= 0 (default 0)")
    p.add_argument("--duration", type=_positive, default=100.0, help="road duration [s] (default 100)")
    p.add_argument("--step", type=_positive, default=1e-3, help="communication step [s] (default 1e-3)")
    p.add_argument("--transient", type=_nonnegative, default=5.0,
                   help="start-up time left out of the RMS [s], shorter than --duration (default 5)")
    p.add_argument("--objective", choices=["raw", "comfort"], default="raw",
                   help="body acceleration in the objectives as its raw RMS (the paper's; default) or as its "
                        "ISO 2631-1 frequency-weighted RMS a_w")
    _add_workers(p)
    p.add_argument("--scheduler", help="Dask scheduler address (tcp://host:8786): evaluate on that cluster")
    p.add_argument("--scheduler-timeout", type=_positive,
                   help="seconds to wait for the scheduler's connection and first answer (default 10)")
    p.add_argument("--checkpoint", type=Path,
                   help="checkpoint file (JSON): saved every generation, resumed from if present")
    _add_out(p, "results/optimise")
    _add_json(p)


def _reproduce_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true", help="a reduced version fast enough for CI")
    _add_workers(p)
    _add_out(p, "results/report")
    _add_json(p)


@dataclass(frozen=True)
class Command:
    """One subcommand: its name, one-line help, arguments and what runs it (returns the exit status)."""

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


COMMANDS: List[Command] = [
    Command("build", "build the suspension FMUs (pythonfmu and native C), the road FMU and their OSP/SSP system "
                     "into dist/, validated with fmpy",
            _build_arguments, _build),
    Command("params", "list the FMU's parameters (unit, default, allowed range, meaning) and outputs", _params_arguments,
            _params),
    Command("demo", "class-C random-road run of the default SA-FOIB; prints RMS indices", _demo_arguments, _demo),
    Command("simulate", "one FMU run; writes timeseries.csv/png (+ psd for random roads)", _simulate_arguments,
            _simulate),
    Command("sweep", "steady-state gains over a frequency range, with resonance peaks", _sweep_arguments("sweep"),
            _sweep),
    Command("compare", "averaging solution beside the FMU steady state over a frequency range",
            _sweep_arguments("compare"), lambda args: _sweep(args, compare=True)),
    Command("optimise", "GA on J or NSGA-II (Pareto) design of c, lambda_max, lambda_min, mu", _optimise_arguments,
            _optimise),
    Command("reproduce", "our versions of the paper's figures and tables, in one report folder",
            _reproduce_arguments, _reproduce),
    Command("host-env", host_env.ENV_HELP, host_env.add_env_arguments, host_env.host_env_command),
    Command("host-run", host_env.RUN_HELP, host_env.add_run_arguments, host_env.host_run_command),
]
"""The subcommands, in the order ``fosusp --help`` lists them; append a :class:`Command` to add one."""


def _version() -> str:
    try:
        return version("fosusp")
    except PackageNotFoundError:  # running from a checkout that is not installed
        return "unknown (not installed)"


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``fosusp``."""
    p = argparse.ArgumentParser(prog="fosusp", description="SA-FOIB suspension FMU and its studies",
                                epilog="exit status: 0 done, 2 refused argument, input or output, 130 interrupted "
                                       "(Ctrl-C), 143 terminated (SIGTERM), 1 a bug (see --debug)")
    p.add_argument("--version", action="version", version=f"fosusp {_version()}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error (a bug)")
    sub = p.add_subparsers(dest="command", required=True, metavar="command")
    for command in COMMANDS:
        s = sub.add_parser(command.name, help=command.help, description=command.help)
        command.add_arguments(s)
        s.set_defaults(func=command.run)
    return p


def _interrupted_message(args, exc: KeyboardInterrupt) -> str:
    """The one line printed after Ctrl-C or SIGTERM: which run stopped, where, and what was kept."""
    signum = getattr(exc, "signum", signal.SIGINT)
    how = "interrupted" if signum == signal.SIGINT else f"terminated ({signal.Signals(signum).name})"
    run = f" in the {exc.run} run" if getattr(exc, "run", None) else ""
    where = f" at t = {exc.time:.4g} s" if getattr(exc, "time", None) is not None else ""
    kept = "nothing written"
    checkpoint = getattr(args, "checkpoint", None)
    if checkpoint is not None and Path(checkpoint).is_file():
        try:
            finished = f"{int(json.loads(Path(checkpoint).read_text())['generations'])} finished generation(s)"
        except (OSError, ValueError, KeyError, TypeError):
            finished = "what it held before"
        kept = f"no results written; the checkpoint {checkpoint} keeps {finished} (run again to resume)"
    return f"fosusp: {how}{run}{where}; {kept}"


def _error(message: str) -> int:
    sys.stderr.write(f"fosusp: error: {message}\n")
    return 2


def _closed_stdout() -> int:
    """A reader that stopped reading (``fosusp params --json | head -1``): say so once, exit 2."""
    try:  # later writes (and the flush at exit) go nowhere instead of failing again
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    return _error("the output pipe was closed before everything was written (the reader stopped early)")


def _fmu_errors() -> tuple:
    """The exception classes of an FMU's refusal, for an ``except`` clause (evaluated when an exception is
    matched): :class:`.fmu_runner.FmuError` once that slow module (numpy, scipy, fmpy) is imported, none
    before, when no FmuError can have been raised.  So a refused argument is reported at once."""
    runner = sys.modules.get("fosusp_fmu.fmu_runner")
    return (runner.FmuError,) if runner is not None else ()


def main(argv=None) -> int:
    """Run the command line; returns the exit status.

    0 done; 2 for a refused argument, option, file, parameter, or a file that cannot be written, each in
    one line; 130 after Ctrl-C and 143 after SIGTERM (one line); 1 for an unexpected error, which is a
    bug: one line, and the traceback with ``fosusp --debug``.
    """
    GUARD.install()  # first: a Ctrl-C during the slow imports below is handled too
    args = None
    try:
        try:
            args = parser().parse_args(argv)
            try:
                status = args.func(args)
            except UsageError as exc:
                return _error(str(exc))
            except _fmu_errors() as exc:
                return _error(f"the FMU refused the run: {exc}")
            except BrokenPipeError:
                return _closed_stdout()
            except OSError as exc:  # a file or folder the command could not write or read
                where = f" {exc.filename}" if exc.filename is not None else ""
                return _error(f"cannot use{where}: {exc.strerror or exc}")
            GUARD.check()  # an interrupt Python swallowed (raised inside a finaliser, say) still counts
            return status
        except Exception as exc:
            if not GUARD.requested:
                raise
            raise Interrupted(GUARD.time, GUARD.signum) from exc  # a failure the signal itself caused
    except KeyboardInterrupt as exc:
        sys.stderr.write("\n" + _interrupted_message(args, exc) + "\n")
        return 128 + getattr(exc, "signum", signal.SIGINT)
    except Exception as exc:  # a bug: one line, the traceback on request
        debug = getattr(args, "debug", False)
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"fosusp: internal error (a bug, please report it): {type(exc).__name__}: {exc}"
                         + ("" if debug else "; run with 'fosusp --debug ...' for the traceback") + "\n")
        return 1
    finally:
        GUARD.uninstall()


if __name__ == "__main__":
    sys.exit(main())
