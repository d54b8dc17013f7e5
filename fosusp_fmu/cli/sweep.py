"""``fosusp sweep`` and ``fosusp compare``: steady-state gains over a frequency range through the FMU,
with resonance peaks; ``compare`` adds the averaging solution and its difference from the FMU.  The two
share their options and their body, so they share this module."""
from __future__ import annotations

import argparse
import os
import sys
import time
from typing import TYPE_CHECKING, Callable, Dict, Tuple

from .errors import UsageError
from .index_text import GAIN_UNITS, INDEX_SHORT, describe, parameter_text
from .options import add_json, add_out, add_suspension_arguments, add_workers, parameters_from
from .results import finish, result_folder, write_csv
from .run_size import check_run
from .values import count, positive

if TYPE_CHECKING:
    import numpy as np

SWEEP_HELP = "steady-state gains over a frequency range, with resonance peaks"
COMPARE_HELP = "averaging solution beside the FMU steady state over a frequency range"
DENSE_POINTS = 400
"""Frequencies of the closed-form curves (traditional FRF, averaging method) drawn over a sweep."""
MAX_POINTS = 10_000
"""Most frequencies a sweep takes (each is an FMU run of at least 6 s simulated time)."""


def arguments(name: str) -> Callable[[argparse.ArgumentParser], None]:
    """The options of ``sweep`` or ``compare`` (``name``: the default ``--out`` is results/<name>)."""
    def add(p: argparse.ArgumentParser) -> None:
        add_suspension_arguments(p)
        p.add_argument("--fmin", type=positive, default=0.5, help="lowest frequency [Hz] (default 0.5)")
        p.add_argument("--fmax", type=positive, default=20.0, help="highest frequency [Hz] (default 20)")
        p.add_argument("--points", type=count(2, MAX_POINTS, " (each is an FMU run)"), default=40,
                       help=f"log-spaced frequencies, 2 to {MAX_POINTS} (default 40)")
        p.add_argument("--amplitude", type=positive, default=0.01, help="road amplitude [m] (default 0.01)")
        p.add_argument("--step", type=positive, default=5e-4, help="communication step [s] (default 5e-4)")
        p.add_argument("--skip-unresolved", action="store_true",
                       help="leave out, with a warning, frequencies the internal step cannot resolve (default: "
                            "refuse them)")
        add_workers(p)
        add_out(p, f"results/{name}")
        add_json(p)
    return add


def run_compare(args) -> int:
    """``compare``: the sweep with the averaging solution beside it."""
    return run(args, compare=True)


def run(args, compare: bool = False) -> int:
    """``sweep`` (or, with ``compare``, ``compare``)."""
    import numpy as np

    from ..reporting import plots
    from ..analytical import averaging_gains, linear_gains
    from ..indices import INDICES
    from ..studies.sweeps import compare_averaging, frequency_sweep

    suspension, numerics = parameters_from(args)
    frequencies = _frequencies(args)
    _check_size(args, frequencies)
    frequencies = _resolved(args, frequencies, numerics)
    name = "compare" if compare else "sweep"
    main = describe(suspension)
    traditional = linear_gains(suspension.traditional(), frequencies)
    dense = np.geomspace(frequencies[0], frequencies[-1], DENSE_POINTS)  # closed-form curves are cheap: drawn smooth
    curves = {"traditional": linear_gains(suspension.traditional(), dense)}
    if compare:
        curves["averaging"] = averaging_gains(suspension, dense)
    with result_folder(args) as folder:
        start = time.perf_counter()
        study = compare_averaging if compare else frequency_sweep
        outcome = study(suspension, frequencies, args.amplitude, args.step, numerics, args.workers,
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
        write_csv(folder.path(f"{name}.csv"), list(table), zip(*(values for values, _ in table.values())))
        units = {column: unit for column, (_, unit) in table.items()}
        write_csv(folder.path(f"{name}_curves.csv"),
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
                 f"{parameter_text(suspension)}; road amplitude X0 = {args.amplitude:g} m, step {args.step:g} s")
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
    lines = [f"{name}: {parameter_text(suspension)}; {len(frequencies)} frequencies "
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
    return finish(args, summary, "\n".join(lines))


def _frequencies(args) -> "np.ndarray":
    import numpy as np

    if not args.fmin < args.fmax:
        raise UsageError(f"argument --fmax: {args.fmax} Hz must exceed --fmin {args.fmin} Hz")
    return np.geomspace(args.fmin, args.fmax, args.points)


def _check_size(args, frequencies: "np.ndarray") -> None:
    """Exit 2 if the longest run (at the lowest frequency), held by every worker at once, would not fit in
    memory (see :mod:`.run_size`)."""
    from ..indices import INDICES
    from ..studies.sweeps import harmonic_duration

    workers = min(args.workers or os.cpu_count() or 1, len(frequencies))
    check_run("--fmin/--step", harmonic_duration(args.fmin, args.step), args.step, len(INDICES), workers,
              what=f"the run at --fmin {args.fmin:g} Hz")


def _resolved(args, frequencies: "np.ndarray", numerics: Dict[str, float]) -> "np.ndarray":
    """The frequencies the steps resolve: the others refused, or left out with a warning (--skip-unresolved)."""
    from ..studies.sweeps import DEFAULT_INTERNAL_STEP, UnresolvedFrequencyError, check_resolved, resolved_frequency

    internal_step = float(numerics.get("internal_step", DEFAULT_INTERNAL_STEP))
    try:
        check_resolved(frequencies, args.step, internal_step)
        return frequencies
    except UnresolvedFrequencyError as exc:
        if not args.skip_unresolved:
            raise UsageError(f"argument --fmax: {exc.reason}; lower --fmax, shorten --step or --internal-step, or add "
                             f"--skip-unresolved") from None
        kept = frequencies[frequencies <= resolved_frequency(args.step, internal_step)]
        if len(kept) == 0:
            raise UsageError(f"argument --fmin: every frequency is unresolved: {exc.reason}") from None
        print(f"fosusp: warning: left out {len(frequencies) - len(kept)} frequencies: {exc.reason}", file=sys.stderr)
        return kept


def _peaks(response) -> Dict:
    from ..indices import INDICES

    peaks = {}
    for n in INDICES:
        try:
            p = response.peaks(n)
            peaks[n] = {"low": vars(p.low), "high": vars(p.high)}
        except ValueError as exc:  # fewer than two peaks inside the swept range
            peaks[n] = {"note": str(exc)}
    return peaks
