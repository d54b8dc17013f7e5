"""``fosusp simulate``: one FMU run on a harmonic, random (ISO 8608) or measured-profile road, beside the
traditional suspension unless ``--no-baseline``: ``timeseries.csv``/``.png`` (and the PSD for a random
road), every index of the run and a summary."""
from __future__ import annotations

import argparse
import time
from typing import Dict, List

from ..fmi.fmu_choice import process_fmu
from .errors import UsageError
from .index_text import INDEX_UNITS, describe, parameter_text, rms_change, rms_lines, rms_of
from .options import add_json, add_out, add_suspension_arguments, parameters_from
from .progress import run_fmu
from .results import finish, result_folder, write_csv
from .roads import add_road_arguments, road_from, road_samples, road_text
from .run_size import check_run, check_transient
from .values import nonnegative, positive

HELP = "one FMU run; writes timeseries.csv/png (+ psd for random roads)"
ROAD_COLUMN = "x0"
"""The road input, a column of ``timeseries.csv`` beside the FMU's outputs."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_suspension_arguments(p)
    add_road_arguments(p)
    p.add_argument("--duration", type=positive, help="simulated time [s] (default 20; profile: its length)")
    p.add_argument("--step", type=positive, default=1e-3, help="communication step [s] (default 1e-3)")
    p.add_argument("--transient", type=nonnegative, default=2.0,
                   help="start-up time left out of RMS/PSD [s], shorter than the run (default 2)")
    o = p.add_argument_group("output")
    o.add_argument("--output-interval", type=positive,
                   help="time between written rows [s], a whole multiple of --step and no longer than the run "
                        "(default: every step)")
    o.add_argument("--outputs", help="comma-separated columns to write and plot: FMU outputs ('fosusp params' lists "
                                     "them) and x0, the road; e.g. body_acceleration,inertance (default all)")
    o.add_argument("--no-baseline", action="store_true",
                   help="do not also simulate the traditional suspension (no inerter) for comparison")
    add_out(o, "results/simulate")
    add_json(p)


def run(args) -> int:
    import numpy as np

    from ..reporting import plots
    from ..fmi.variables import unit_of
    from ..indices import INDICES, psd, run_indices
    from ..indices.valve_duty import VALVE_OUTPUTS

    suspension, numerics = parameters_from(args)
    road, duration = road_from(args)
    columns = _chosen_outputs(args)
    outputs = [c for c in columns if c != ROAD_COLUMN]
    panels = list(INDICES) if args.outputs is None else columns  # the plot shows what was chosen
    main = describe(suspension)
    runs = {main: suspension}
    base = None
    if not args.no_baseline and suspension != suspension.traditional():
        base = "traditional"
        runs[base] = suspension.traditional()
    recorded = list(dict.fromkeys([*INDICES, *VALVE_OUTPUTS, *outputs]))
    check_run("--step/--duration", duration, args.step, len(recorded), len(runs))
    check_transient(args.transient, duration, args.step)
    stride = _output_stride(args, duration)
    if args.road == "harmonic":
        _check_resolved(road.frequency, args.step, numerics)
    samples = road_samples(road, args.step, duration)
    fmu = process_fmu()
    with result_folder(args) as folder:
        start = time.perf_counter()
        results = run_fmu(runs, samples, numerics, recorded, progress=not args.json)
        wall = time.perf_counter() - start
        rms = rms_of(results, args.transient)
        result = results[main]
        every = run_indices({"time": result.time, **result.outputs}, suspension, transient=args.transient)
        compared = [n for n in INDICES if n in outputs] if base else []  # the baseline's columns: the same indices
        header = ["time", *columns, *(f"{n}_{base}" for n in compared)]
        series = {ROAD_COLUMN: samples.value, **{n: result[n] for n in recorded}}
        data = [result.time, *(series[c] for c in columns), *(results[base][n] for n in compared)]
        write_csv(folder.path("timeseries.csv"), header, zip(*(np.asarray(d)[::stride] for d in data)))
        units = {"timeseries.csv": {h: unit_of(fmu, h.removesuffix(f"_{base}") if base else h) or
                                    ("s" if h == "time" else "m" if h == ROAD_COLUMN else "") for h in header}}
        title = (f"{parameter_text(suspension)}; {args.road} road {road_text(args, road)}, "
                 f"{duration:g} s at {args.step:g} s; RMS after {args.transient:g} s")
        notes = {n: f"RMS {rms[main][n]:.4g} {INDEX_UNITS[n]}" +
                 (f", {base} {rms[base][n]:.4g} ({rms_change(rms, main, base)[n]:+.1f} %)" if base else "")
                 for n in INDICES}
        # the baseline in a column of its own (shared y axes): on one panel it would hide under the main run
        shown = {main: {n: series[n] for n in panels}}
        if base:
            shown[f"{base} (passive, no inerter)"] = {n: results[base][n] for n in INDICES if n in panels}
        plots.time_series_figure(folder.path("timeseries.png"), result.time, shown, panels,
                                 {n: unit_of(fmu, n) or ("m" if n == ROAD_COLUMN else "") for n in panels}, title,
                                 notes=notes, transient=args.transient)
        if args.road == "random":
            segment = min(20.0, duration - args.transient)
            spectra = {label: {n: psd(r.time, r[n], args.transient, segment) for n in INDICES}
                       for label, r in results.items()}
            f = spectra[main][INDICES[0]][0]
            psd_header = ["frequency_hz"] + [f"{n}_psd{'' if label == main else '_' + label}"
                                             for label in results for n in INDICES]
            write_csv(folder.path("psd.csv"), psd_header,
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
                   "baseline": ({"suspension": base, "rms": rms[base], "change_percent": rms_change(rms, main, base)}
                                if base else None),
                   "indices": every.as_dict(), "switches": int(result["switch_count"][-1]),
                   "wall_time_s": round(wall, 3), "units": units}
        summary = folder.commit(summary)
    text = "\n".join([f"{parameter_text(suspension)}", f"{args.road} road {road_text(args, road)}, "
                      f"{duration:g} s at {args.step:g} s steps; RMS after {args.transient:g} s:"]
                     + rms_lines(rms, main, base) + every.lines()
                     + [f"wrote {', '.join(summary['files'])} to {folder.final}"])
    return finish(args, summary, text)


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


def _chosen_outputs(args) -> List[str]:
    """The columns of ``timeseries.csv`` after ``time``: the road and every output, or those chosen."""
    from ..fmi.variables import outputs

    available = [ROAD_COLUMN, *(v.name for v in outputs(process_fmu()))]
    if args.outputs is None:
        return available
    chosen = args.outputs.split(",")
    unknown = [name for name in chosen if name not in available]
    if unknown:
        raise UsageError(f"argument --outputs: {unknown} {'is' if len(unknown) == 1 else 'are'} not allowed; give "
                         f"comma-separated names without spaces, from {available}")
    repeated = sorted({name for name in chosen if chosen.count(name) > 1})
    if repeated:
        raise UsageError(f"argument --outputs: {repeated} given more than once; name each column once")
    return chosen


def _check_resolved(frequency: float, step: float, numerics: Dict[str, float]) -> None:
    """Exit 2 for a harmonic road above the frequency the steps resolve (the bound ``sweep`` refuses above)."""
    from ..studies.sweeps import DEFAULT_INTERNAL_STEP, UnresolvedFrequencyError, check_resolved

    try:
        check_resolved([frequency], step, float(numerics.get("internal_step", DEFAULT_INTERNAL_STEP)))
    except UnresolvedFrequencyError as exc:
        raise UsageError(f"argument --frequency: {exc.reason}; lower --frequency, or shorten --step or --internal-step") \
            from None


def _psd_unit(index: str) -> str:
    unit = INDEX_UNITS[index]
    return f"({unit})^2/Hz" if "/" in unit else f"{unit}^2/Hz"
