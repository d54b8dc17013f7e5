"""Our versions of the reference paper's studies, written into one report folder (issue 5).

:func:`reproduce` runs every study and writes ``report.md`` (Markdown, figures embedded by relative
links), one PNG per figure, one CSV per figure and per table, and ``summary.json`` (files written,
wall times, key numbers).  The studies, in the paper's order:

* Figures 2-3: harmonic responses of the passive P-FOIB over the inertance ratio and the fractional
  order, from the exact frequency response (:func:`~fosusp_fmu.analytical.linear_gains`).
* Figure 7: the averaging method (closed form and slow flow) against the FMU's numerical steady state.
* Figures 8-12: first-harmonic responses of the switching SA-FOIB through the FMU over mu, lambda_max
  and lambda_min, with the averaging curves overlaid, and their resonance peaks.
* Figures 13-15, Tables 2-3: random-road RMS over the same parameters through the FMU, with the exact
  RMS of the passive counterparts, and the paper's RMS values beside ours.
* Figures 16-18, Table 4: the GA convergence and the comparison of four suspensions in time and PSD.

Every table with values the paper reports (DESIGN.md section 1) puts them beside ours, with the
relative difference and a note on where and why they differ.  ``quick=True`` (:data:`QUICK`) uses
coarse grids, short roads and a small GA, for CI; the default (:data:`FULL`) the report's resolution.
"""
from __future__ import annotations

import csv
import hashlib
import json
import math
import sys
import time
from dataclasses import dataclass, field
from functools import lru_cache, partial
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from pymoo.algorithms.soo.nonconvex.ga import GA

from . import plots
from .analytical import averaging_gains, linear_gains, random_rms, slow_flow
from .batch import Task, default_workers, run_many
from .design_problem import DEFAULT_BOUNDS, PAPER_OPTIMUM, PaperDesignProblem, Scenario, paper_objective
from .evaluation import LocalEngine
from .fmu_build import process_fmu
from .fmu_runner import Result
from .indices import INDICES, IndexRMS, ResonancePeaks, index_rms, psd, resonance_peaks
from .optimisation import OptimisationResult, optimise
from .optimisation_report import PAPER_TABLE_4, plot_convergence, table4_suspensions
from .plots import Curve, Row
from .roads import HarmonicRoad, RandomRoad
from .suspension import Suspension
from .sweeps import HARMONIC_STEP, AveragingComparison, compare_averaging

# --- the suspensions --------------------------------------------------------------------------------------
SA_FOIB = Suspension()
"""The default SA-FOIB: mu = 1.7, lambda_max = 0.1, lambda_min = 0, AVS control."""
P_FOIB = SA_FOIB.passive()
"""Its passive counterpart (lambda = 0.1, mu = 1.7)."""
TRADITIONAL = SA_FOIB.traditional()
"""The spring-damper suspension with the same masses, springs and damper."""

# --- fixed study choices ----------------------------------------------------------------------------------
CURVE_FREQUENCIES = np.geomspace(0.1, 25.0, 400)
"""Frequencies [Hz] of the analytical curves (exact FRF, averaging): the paper's 0.1-25 Hz, finely."""
PFOIB_LAMBDAS = (0.0, 0.05, 0.1, 0.2)
"""Inertance ratios of Figure 2 (mu = 1.7)."""
PFOIB_MUS = (1.2, 1.5, 1.7, 1.9, 2.0)
"""Fractional orders of Figure 3 (lambda = 0.1)."""
AVERAGING_CASES = (SA_FOIB, SA_FOIB.with_(lambda_max=0.2, lambda_min=0.1))
"""The two SA-FOIB of Figure 7 (mu = 1.7; lambda_max/lambda_min = 0.1/0 and 0.2/0.1)."""
HARMONIC_AMPLITUDE = 0.01
"""Road amplitude X0 [m] of the harmonic runs (the AVS law is homogeneous: gains do not depend on it)."""
SLOW_FLOW_FREQUENCY = 1.4
"""Excitation [Hz] of the slow-flow transient example: near the body resonance, where it is slowest."""
SLOW_FLOW_DURATION = 6.0
"""Simulated time [s] of the slow-flow example."""
ROAD_SEED = 0
"""Seed of the one road realisation every random-road run uses (common random numbers)."""
ROAD_STEP = 1e-3
"""Communication step [s] of the random-road runs."""
TRANSIENT = 5.0
"""Start-up time [s] left out of every random-road RMS and PSD."""
EXCERPT = 3.0
"""Length [s] of the time-series excerpt of Figure 17 (from the end of the transient)."""
PSD_MAX_FREQUENCY = 25.0
"""Upper end [Hz] of the PSD plots and data."""

SHORT = {"body_acceleration": "BA", "suspension_deflection": "SDD", "wheel_dynamic_load": "WDL"}
UNITS = {"body_acceleration": "m/s^2", "suspension_deflection": "m", "wheel_dynamic_load": "N"}
GAIN_UNITS = {"body_acceleration": "1/s^2", "suspension_deflection": "-", "wheel_dynamic_load": "N/m"}
GAIN_LABELS = {n: f"|J_{SHORT[n]}| [{GAIN_UNITS[n]}]" for n in INDICES}
RMS_LABELS = {n: f"RMS {SHORT[n]} [{UNITS[n]}]" for n in INDICES}
PSD_LABELS = {n: f"PSD {SHORT[n]} [({UNITS[n]})^2/Hz]" for n in INDICES}
SERIES_LABELS = {n: f"{SHORT[n]} [{UNITS[n]}]" for n in INDICES}
PARAMETER_SYMBOLS = {"mu": r"$\mu$", "lambda_max": r"$\lambda_{max}$", "lambda_min": r"$\lambda_{min}$"}
"""How the swept parameters are written in figures (mathtext)."""


@dataclass(frozen=True)
class Settings:
    """Resolution of the studies: :data:`FULL` for the report, :data:`QUICK` for CI.

    ``harmonic_values`` and ``road_values`` give, per swept parameter, the values of the SA-FOIB
    harmonic sweeps (Figures 8-12, one FMU sweep each) and of the random-road runs (Figures 13-15);
    every other parameter keeps its default.  ``road_duration`` includes the :data:`TRANSIENT`.
    """

    name: str
    sweep_frequencies: Tuple[float, ...]
    harmonic_values: Mapping[str, Tuple[float, ...]]
    road_values: Mapping[str, Tuple[float, ...]]
    road_duration: float
    psd_segment: float
    ga_population: int
    ga_generations: int

    def describe(self) -> dict:
        """JSON-friendly description (for summary.json and the report)."""
        return {"name": self.name, "sweep_frequencies_hz": [round(f, 6) for f in self.sweep_frequencies],
                "harmonic_values": dict(self.harmonic_values), "road_values": dict(self.road_values),
                "road_duration_s": self.road_duration, "road_step_s": ROAD_STEP, "transient_s": TRANSIENT,
                "road_seed": ROAD_SEED, "psd_segment_s": self.psd_segment,
                "ga_population": self.ga_population, "ga_generations": self.ga_generations}


FULL = Settings(
    name="full",
    sweep_frequencies=tuple(np.geomspace(0.5, 20.0, 60)),
    harmonic_values={"mu": (1.2, 1.5, 1.7, 1.9, 2.0), "lambda_max": (0.05, 0.1, 0.2, 0.3),
                     "lambda_min": (0.0, 0.025, 0.05, 0.075)},
    road_values={"mu": tuple(np.round(np.arange(1.1, 2.01, 0.1), 2)),
                 "lambda_max": (0.025, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4),
                 "lambda_min": (0.0, 0.02, 0.04, 0.06, 0.08, 0.1)},
    road_duration=100.0, psd_segment=20.0, ga_population=50, ga_generations=20)
"""The report's resolution: 60 frequencies over 0.5-20 Hz, 95 s random-road records, a GA of population
50 over 20 generations (the size of benchmarks/bench_ga.py).

Measured on this machine (2 CPUs shared with other jobs, load average 4-5): 3078 s in all (2450 s of it
the GA's 851 FMU runs, 370 s the SA-FOIB sweeps, 161 s the random-road runs, 86 s Figure 7), FMU
sha256 1e42a5c5...; on an idle 2-CPU machine about 25 minutes.  ``--quick`` takes about a minute idle.
"""

QUICK = Settings(
    name="quick",
    sweep_frequencies=tuple(np.geomspace(0.5, 20.0, 12)),
    harmonic_values={"mu": (1.7, 2.0), "lambda_max": (0.1, 0.2), "lambda_min": (0.0, 0.05)},
    road_values={"mu": (1.3, 1.7, 2.0), "lambda_max": (0.05, 0.1, 0.2), "lambda_min": (0.0, 0.05)},
    road_duration=20.0, psd_segment=5.0, ga_population=8, ga_generations=4)
"""The CI version: 12 frequencies, 2-3 values per parameter, 15 s random-road records, a tiny GA."""


# --- the report folder --------------------------------------------------------------------------------
def _format(value, spec: str) -> str:
    """A table cell: numbers by ``spec``, NaN and None as 'n/a', anything else as text."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if isinstance(value, (int, float, np.floating)) and not isinstance(value, bool) and spec:
        return format(float(value), spec)
    return str(value)


def _csv_value(value):
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else value


class Report:
    """The report folder being written: Markdown text, figures, tables and the CSV file behind each."""

    def __init__(self, out_dir: Path):
        self.out_dir = out_dir
        self.lines: List[str] = []
        self.figures: List[str] = []
        self.tables: List[str] = []
        self.data: List[str] = []

    def heading(self, text: str, level: int = 2) -> None:
        self.lines += ["#" * level + " " + text, ""]

    def paragraph(self, *sentences: str) -> None:
        """One paragraph from the sentences given."""
        self.lines += [" ".join(sentences), ""]

    def csv(self, name: str, header: Sequence[str], rows: Sequence[Sequence]) -> str:
        """Write ``name``.csv (empty cells for NaN) and return its file name."""
        filename = f"{name}.csv"
        with (self.out_dir / filename).open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            writer.writerows([[_csv_value(v) for v in row] for row in rows])
        return filename

    def figure(self, name: str, draw: Callable[[Path], object], caption: str,
               header: Sequence[str], rows: Sequence[Sequence]) -> None:
        """Draw ``name``.png, write its data to ``name``.csv and embed both in the report."""
        png = f"{name}.png"
        draw(self.out_dir / png)
        data = self.csv(name, header, rows)
        self.figures.append(png)
        self.data.append(data)
        self.lines += [f"![{caption}]({png})", "", f"*{caption}* Data: [{data}]({data}).", ""]

    def table(self, name: str, caption: str, columns: Sequence[Tuple[str, str]], rows: Sequence[Sequence]) -> None:
        """A Markdown table (cells formatted by each column's spec) and its raw values in ``name``.csv."""
        header = [c for c, _ in columns]
        data = self.csv(name, header, rows)
        self.tables.append(data)
        self.lines += [f"**{caption}** Data: [{data}]({data}).", "",
                       "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        self.lines += ["| " + " | ".join(_format(v, spec) for v, (_, spec) in zip(row, columns)) + " |"
                       for row in rows]
        self.lines.append("")

    def write(self, summary: dict) -> None:
        """Write report.md and summary.json."""
        (self.out_dir / "report.md").write_text("\n".join(self.lines) + "\n")
        (self.out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")


# --- runs the studies share ---------------------------------------------------------------------------
@dataclass(frozen=True)
class RoadRun:
    """What the report keeps of one random-road run: RMS, PSD and a short time-series excerpt."""

    rms: IndexRMS
    psd_frequency: np.ndarray
    psd: Dict[str, np.ndarray]
    excerpt_time: np.ndarray
    excerpt: Dict[str, np.ndarray]


def _reduce_road_run(result: Result, psd_segment: float) -> RoadRun:
    """Reduce a random-road :class:`Result` inside the worker (only the reduced arrays travel back)."""
    series = {"time": result.time, **result.outputs}
    spectra = {n: psd(result.time, result[n], TRANSIENT, psd_segment) for n in INDICES}
    f = spectra[INDICES[0]][0]
    band = f <= PSD_MAX_FREQUENCY
    shown = (result.time >= TRANSIENT) & (result.time <= TRANSIENT + EXCERPT)
    return RoadRun(index_rms(series, TRANSIENT), f[band], {n: spectra[n][1][band] for n in INDICES},
                   result.time[shown], {n: result[n][shown] for n in INDICES})


@dataclass
class Context:
    """Settings, output and the cached FMU runs shared by the studies (each suspension runs once)."""

    settings: Settings
    workers: int
    progress: bool
    report: Report
    road: RandomRoad
    harmonic: Dict[Suspension, AveragingComparison] = field(default_factory=dict)
    road_runs: Dict[Suspension, RoadRun] = field(default_factory=dict)
    wall_times: Dict[str, float] = field(default_factory=dict)
    key_numbers: Dict[str, object] = field(default_factory=dict)

    def say(self, message: str) -> None:
        """One progress line on stderr."""
        if self.progress:
            print(f"[fosusp reproduce] {message}", file=sys.stderr, flush=True)

    def sweeps(self, suspensions: Sequence[Suspension]) -> List[AveragingComparison]:
        """FMU first-harmonic sweep plus averaging solution of each suspension (cached)."""
        for s in dict.fromkeys(suspensions):
            if s not in self.harmonic:
                self.harmonic[s] = compare_averaging(s, self.settings.sweep_frequencies, HARMONIC_AMPLITUDE,
                                                     workers=self.workers, progress=self.progress)
        return [self.harmonic[s] for s in suspensions]

    def random_runs(self, suspensions: Sequence[Suspension]) -> List[RoadRun]:
        """Random-road runs of the suspensions on the common road realisation (cached, one batch)."""
        missing = [s for s in dict.fromkeys(suspensions) if s not in self.road_runs]
        reduce = partial(_reduce_road_run, psd_segment=self.settings.psd_segment)
        tasks = [Task(s, self.road, ROAD_STEP, self.settings.road_duration, outputs=INDICES, reduce=reduce)
                 for s in missing]
        if tasks:
            runs = run_many(tasks, workers=self.workers, progress=self.progress, description="random-road runs")
            self.road_runs.update(zip(missing, runs))
        return [self.road_runs[s] for s in suspensions]


# --- small helpers ---------------------------------------------------------------------------------------
def _magnitudes(gains) -> Dict[str, np.ndarray]:
    """|gain| of each index from an analytical :class:`~fosusp_fmu.analytical.Gains`."""
    return {n: np.abs(getattr(gains, n)) for n in INDICES}


def _peaks(f, gain) -> Optional[ResonancePeaks]:
    """Resonance peaks of a gain curve, or None when it lacks two interior maxima (coarse sweeps)."""
    try:
        return resonance_peaks(f, gain)
    except ValueError:
        return None


def _peak_cells(peaks: Optional[ResonancePeaks]) -> List[float]:
    """(low f, low gain, high f, high gain), NaN when there are no peaks."""
    if peaks is None:
        return [math.nan] * 4
    return [peaks.low.frequency, peaks.low.value, peaks.high.frequency, peaks.high.value]


def _percent(ours: float, reference: float) -> float:
    """100 (ours / reference - 1)."""
    return 100.0 * (ours / reference - 1.0)


def _cases(values: Mapping[str, Sequence[float]]) -> Dict[str, List[Suspension]]:
    """Per swept parameter, the SA-FOIB with that parameter set to each value (the others default)."""
    return {p: [SA_FOIB.with_(**{p: float(v)}) for v in vs] for p, vs in values.items()}


def _normalised_passive(s: Suspension) -> Suspension:
    """The P-FOIB counterpart (b = b_max); lambda_min does not act, so it is set to 0 to share runs."""
    return s.with_(lambda_min=0.0).passive()


def _value_label(parameter: str, value: float) -> str:
    return f"{PARAMETER_SYMBOLS[parameter]} = {value:g}"


def _design(s: Suspension) -> str:
    """The suspension's design variables in words, for tables."""
    if s.lambda_max == 0.0:
        return f"c = {s.c:.5g}, no inerter"
    if s.is_linear:
        return f"c = {s.c:.5g}, λ = {s.lambda_max:.4g}, μ = {s.mu:.3g}, passive"
    return f"c = {s.c:.5g}, λmax = {s.lambda_max:.4g}, λmin = {s.lambda_min:.4g}, μ = {s.mu:.3g}, AVS"


# --- Figures 2-3: the passive P-FOIB ---------------------------------------------------------------------
def passive_responses(ctx: Context) -> None:
    """Figures 2-3: P-FOIB gains over lambda (mu = 1.7) and over mu (lambda = 0.1), from the exact FRF.

    The passive model is linear, so its exact frequency response is the right source (an FMU sweep
    reproduces it to 5e-4, see tests/test_fmu_accuracy.py); the resonance peaks are those of the
    finely sampled exact curves.
    """
    report = ctx.report
    report.heading("Figures 2-3: harmonic responses of the passive P-FOIB")
    report.paragraph(
        "Source: the exact frequency response of the linear model (`analytical.linear_gains`,",
        "Z(s) = k1 + c s + b s^mu), sampled at 400 frequencies over 0.1-25 Hz; the passive suspension needs",
        "no simulation (the FMU reproduces this response to 5e-4 relative from 0.5 to 20 Hz, see the tests).",
        "λ = 0 is the traditional suspension. Gains are per metre of road amplitude.")
    studies = (("fig02_pfoib_lambda", "lambda_max", PFOIB_LAMBDAS,
                "Figure 2: P-FOIB gains for several inertance ratios λ (μ = 1.7)."),
               ("fig03_pfoib_mu", "mu", PFOIB_MUS,
                "Figure 3: P-FOIB gains for several fractional orders μ (λ = 0.1)."))
    peak_rows = []
    for name, parameter, values, caption in studies:
        curves, rows = [], []
        for i, value in enumerate(values):
            gains = _magnitudes(linear_gains(P_FOIB.with_(**{parameter: value}), CURVE_FREQUENCIES))
            curves.append(Curve(_value_label(parameter, value), CURVE_FREQUENCIES, gains, color=f"C{i}"))
            rows += [(parameter, value, f, *(gains[n][k] for n in INDICES))
                     for k, f in enumerate(CURVE_FREQUENCIES)]
            peak_rows += [(parameter, value, SHORT[n], *_peak_cells(_peaks(CURVE_FREQUENCIES, gains[n])))
                          for n in INDICES]
        row = Row(curves, "frequency [Hz]", GAIN_LABELS, logx=True, logy=True)
        report.figure(name, partial(plots.index_figure, rows=[row], title=caption), caption,
                      ("parameter", "value", "frequency_hz", *(f"{n}_gain" for n in INDICES)), rows)
    report.table("tab02_03_pfoib_peaks", "Resonance peaks of the P-FOIB (exact FRF).",
                 (("parameter", ""), ("value", "g"), ("index", ""), ("low peak f [Hz]", ".3f"),
                  ("low peak gain", ".4g"), ("high peak f [Hz]", ".3f"), ("high peak gain", ".4g")), peak_rows)
    report.paragraph(
        "The paper's peak values are not among the numbers that could be recovered from it (DESIGN.md",
        "section 1 lists only its random-road RMS), so there is nothing to set beside these. The inerter",
        "term b (jω)^μ splits into an inertia-like part b ω^μ cos(μπ/2) < 0 and, for μ < 2, a damping-like",
        "part b ω^μ sin(μπ/2) > 0; μ = 2 is a pure added inertia.")


# --- Figure 7: averaging against the FMU --------------------------------------------------------------------
def _case_label(s: Suspension) -> str:
    return f"λmax/λmin = {s.lambda_max:g}/{s.lambda_min:g}, μ = {s.mu:g}"


@lru_cache(maxsize=None)
def _averaging_curve(s: Suspension) -> Dict[str, np.ndarray]:
    """|averaging gain| of each index on :data:`CURVE_FREQUENCIES` (the fine curve behind FMU markers)."""
    return _magnitudes(averaging_gains(s, CURVE_FREQUENCIES))


def _sweep_rows(label: str, comparison: AveragingComparison) -> List[tuple]:
    """Long-format rows (case, source, f, BA, SDD, WDL) of an FMU sweep and its averaging curve."""
    fmu = comparison.fmu
    curve = _averaging_curve(fmu.suspension)
    sources = (("fmu_first_harmonic", fmu.frequency, {n: np.abs(fmu.first_harmonic[n]) for n in INDICES}),
               ("fmu_half_peak_to_peak", fmu.frequency, fmu.half_peak_to_peak),
               ("averaging", CURVE_FREQUENCIES, curve))
    return [(label, source, f, *(values[n][k] for n in INDICES))
            for source, freqs, values in sources for k, f in enumerate(freqs)]


SWEEP_HEADER = ("case", "source", "frequency_hz", *(f"{n}_gain" for n in INDICES))


def _sweep_curves(comparison: AveragingComparison, label: str, color: str) -> List[Curve]:
    """Averaging curve (line) and FMU first harmonic (dots) of one suspension."""
    fmu = comparison.fmu
    return [Curve(f"{label} averaging", CURVE_FREQUENCIES, _averaging_curve(fmu.suspension), color=color),
            Curve(f"{label} FMU 1st harmonic", fmu.frequency,
                  {n: np.abs(fmu.first_harmonic[n]) for n in INDICES}, style="markers", color=color)]


def averaging_check(ctx: Context) -> None:
    """Figure 7: the averaging solution (closed form and slow flow) against the FMU's steady state."""
    report = ctx.report
    report.heading("Figure 7: averaging method against the numerical (FMU) solution")
    comparisons = ctx.sweeps(AVERAGING_CASES)
    report.paragraph(
        "Closed-form averaging (`analytical.averaging_gains`: the AVS inerter force replaced by its first",
        "harmonic N(ω) xr) against the first harmonic of the FMU's steady state (`sweeps.compare_averaging`:",
        f"one FMU run from rest per frequency, {len(ctx.settings.sweep_frequencies)} frequencies over",
        "0.5-20 Hz, the start-up transient left out, the first harmonic projected over whole periods).",
        "The half peak-to-peak values show how much the switching valve adds in higher harmonics, which",
        "averaging leaves out by construction.")
    curves, differences, rows, table = [], [], [], []
    for i, (s, comparison) in enumerate(zip(AVERAGING_CASES, comparisons)):
        label, color, fmu = _case_label(s), f"C{i}", comparison.fmu
        curves += _sweep_curves(comparison, label, color)
        rel = {n: 100.0 * comparison.relative_difference(n) for n in INDICES}
        harmonics = {n: 100.0 * (fmu.half_peak_to_peak[n] / np.abs(fmu.first_harmonic[n]) - 1.0)
                     for n in INDICES}
        differences += [Curve(f"{label}: averaging / FMU - 1", fmu.frequency, rel, style="linemarkers",
                              color=color),
                        Curve(f"{label}: FMU half p-p / 1st harmonic - 1", fmu.frequency, harmonics,
                              style="dotted", color=color)]
        rows += _sweep_rows(label, comparison)
        for n in INDICES:
            k = int(np.argmax(np.abs(rel[n])))
            table.append((label, SHORT[n], abs(rel[n][k]), fmu.frequency[k], float(np.mean(np.abs(rel[n]))),
                          float(np.max(harmonics[n]))))
    ctx.key_numbers["averaging_max_abs_difference_percent"] = {
        f"{label} {index}": round(worst, 3) for label, index, worst, *_ in table}
    caption = "Figure 7: averaging solution (lines) against the FMU steady state (markers) for two SA-FOIB."
    gain_row = Row(curves, "frequency [Hz]", GAIN_LABELS, logx=True, logy=True, title="gains")
    diff_row = Row(differences, "frequency [Hz]", {n: "difference [%]" for n in INDICES}, logx=True,
                   title="differences", hlines={n: 0.0 for n in INDICES})
    draw = partial(plots.index_figure, rows=[gain_row, diff_row], title=caption)
    report.figure("fig07_averaging_vs_fmu", draw, caption, SWEEP_HEADER, rows)
    report.table("tab07_averaging_vs_fmu", "Averaging against the FMU first harmonic over the sweep.",
                 (("case", ""), ("index", ""), ("max abs. difference [%]", ".2f"), ("at f [Hz]", ".3g"),
                  ("mean abs. difference [%]", ".2f"), ("max higher-harmonic excess [%]", ".1f")), table)
    worst = max(table, key=lambda r: r[2])
    report.paragraph(
        f"The averaging solution agrees with the FMU's first harmonic within {worst[2]:.1f} % at every",
        f"sweep frequency (largest for {worst[1]} of {worst[0]} at {worst[3]:.2g} Hz). The paper's Figure 7",
        "makes the same analytical-versus-numerical check; its curves could not be recovered as numbers,",
        "so there is no paper column here.",
        "What remains is what averaging cannot see: the higher harmonics of the switched force and the",
        "valve's sliding regime (for μ < 2 the FMU can hold ar = 0 with an intermediate inertance).")
    slow_flow_example(ctx)


def slow_flow_example(ctx: Context) -> None:
    """Figure 7b: the slow-flow envelope from rest against an FMU run from rest (default SA-FOIB)."""
    report = ctx.report
    f, amplitude = SLOW_FLOW_FREQUENCY, HARMONIC_AMPLITUDE
    task = Task(SA_FOIB, HarmonicRoad(amplitude, f), HARMONIC_STEP, SLOW_FLOW_DURATION, outputs=INDICES)
    (result,) = run_many([task], workers=1, progress=False)
    t = result.time[::10]
    flow = slow_flow(SA_FOIB, f, amplitude, (0.0, SLOW_FLOW_DURATION), t_eval=t)
    envelope = {n: amplitude * np.abs(getattr(flow.gains, n)) for n in INDICES}
    steady = {n: amplitude * float(np.abs(getattr(averaging_gains(SA_FOIB, f), n))[0]) for n in INDICES}
    fmu = {n: result[n][::10] for n in INDICES}
    curves = [Curve("FMU", t, fmu, color="0.4", width=0.8),
              Curve("slow flow ± envelope", t, envelope, style="dashed", color="C3", width=1.6),
              Curve(None, t, {n: -v for n, v in envelope.items()}, style="dashed", color="C3", width=1.6)]
    caption = (f"Figure 7b: start-up from rest at {f:g} Hz, X0 = {amplitude * 1e3:g} mm (default SA-FOIB): "
               "FMU time series and the slow-flow amplitude envelope; the dash-dot line is the averaging "
               "steady state.")
    row = Row(curves, "time [s]", SERIES_LABELS, hlines=steady)
    report.figure("fig07b_slow_flow", partial(plots.index_figure, rows=[row], title=caption, vertical=True),
                  caption,
                  ("time_s", *(f"fmu_{n}" for n in INDICES), *(f"slow_flow_amplitude_{n}" for n in INDICES)),
                  [(tk, *(fmu[n][k] for n in INDICES), *(envelope[n][k] for n in INDICES))
                   for k, tk in enumerate(t)])
    report.paragraph(
        "The slow flow (`analytical.slow_flow`) integrates the averaged equations for the complex",
        "amplitudes (a1 e^(jθ1), ar e^(jθr) in the paper's polar form) from rest; its equilibrium is the",
        f"closed form above. Its slowest decay rate here is {flow.decay_rate:.2f} 1/s. It neglects the",
        "Caputo start-up term and the inerter's inertia in the slow time scale, so the approach is",
        "approximate while the level it approaches is exact for the first harmonic. The ripple in its first",
        "0.2 s is the wheel-hop mode, which is not slow at this excitation frequency.")


# --- Figures 8-12: the switching SA-FOIB over mu, lambda_max, lambda_min -----------------------------------
SWEPT = (("mu", "8", "fractional order μ (λmax = 0.1, λmin = 0)"),
         ("lambda_max", "9", "large inertance ratio λmax (μ = 1.7, λmin = 0)"),
         ("lambda_min", "10", "small inertance ratio λmin (μ = 1.7, λmax = 0.1)"))
"""Swept parameter, figure number and what is held fixed, for Figures 8-10 and 13-15."""


def switching_responses(ctx: Context) -> None:
    """Figures 8-12: SA-FOIB first-harmonic gains through the FMU (averaging overlaid) and their peaks."""
    report = ctx.report
    report.heading("Figures 8-12: harmonic responses of the SA-FOIB and their resonance peaks")
    report.paragraph(
        "Source: FMU sweeps (markers: first harmonic of the steady state,",
        f"{len(ctx.settings.sweep_frequencies)} frequencies over 0.5-20 Hz) with the closed-form averaging",
        "solution on a fine grid (lines). Peaks: `indices.resonance_peaks` on each curve (the FMU peaks are",
        "refined by local interpolation between sweep points, so they are only as good as the sweep grid;",
        "the averaging peaks come from the fine grid). Figures 8-10 show the gains, Figure 11 the peak",
        "gains and Figure 12 the peak frequencies against each parameter. How the paper split these five",
        "figures between the parameters could not be recovered; this is our arrangement.")
    cases = _cases(ctx.settings.harmonic_values)
    peak_rows = []
    for parameter, number, held in SWEPT:
        comparisons = ctx.sweeps(cases[parameter])
        curves, rows = [], []
        for i, (s, comparison) in enumerate(zip(cases[parameter], comparisons)):
            value = getattr(s, parameter)
            label = _value_label(parameter, value)
            curves += _sweep_curves(comparison, label, f"C{i}")
            rows += _sweep_rows(f"{parameter}={value:g}", comparison)
            for n in INDICES:
                fmu = _peak_cells(_peaks(comparison.fmu.frequency, comparison.fmu.first_harmonic[n]))
                avg = _peak_cells(_peaks(CURVE_FREQUENCIES, _averaging_curve(s)[n]))
                peak_rows.append((parameter, value, SHORT[n], *fmu, *avg))
        caption = f"Figure {number}: SA-FOIB gains over the {held}."
        row = Row(curves, "frequency [Hz]", GAIN_LABELS, logx=True, logy=True)
        report.figure(f"fig{int(number):02d}_safoib_{parameter}",
                      partial(plots.index_figure, rows=[row], title=caption), caption, SWEEP_HEADER, rows)
    _peak_figures(report, peak_rows)
    report.table("tab08_12_safoib_peaks", "Resonance peaks of the SA-FOIB: FMU sweep and averaging.",
                 PEAK_COLUMNS, peak_rows)
    f = np.asarray(ctx.settings.sweep_frequencies)
    shifts = [abs(_percent(r[k], r[k + 4])) for r in peak_rows for k in (3, 5)]
    report.paragraph(
        "Gains are per metre of road amplitude (BA in 1/s^2, SDD dimensionless, WDL in N/m). On this sweep",
        f"grid (neighbouring frequencies {_percent(f[1], f[0]):.0f} % apart) the FMU peak frequencies differ",
        f"from the averaging ones by up to {np.nanmax(shifts):.1f} %; the peak gains agree much better.",
        "As for the P-FOIB, the paper's peak values could not be recovered, so this table has no paper column.")


PEAK_COLUMNS = (("parameter", ""), ("value", "g"), ("index", ""),
                ("low f FMU [Hz]", ".3f"), ("low gain FMU", ".4g"), ("high f FMU [Hz]", ".3f"),
                ("high gain FMU", ".4g"), ("low f avg. [Hz]", ".3f"), ("low gain avg.", ".4g"),
                ("high f avg. [Hz]", ".3f"), ("high gain avg.", ".4g"))
"""Columns of the SA-FOIB peak table (and of the data of Figures 11-12)."""


def _peak_figures(report: Report, peak_rows: Sequence[tuple]) -> None:
    """Figures 11-12: peak gains and peak frequencies against each parameter (one row per parameter)."""
    header = [c for c, _ in PEAK_COLUMNS]
    for number, what, offset, ylabel in (("11", "gains", 1, "peak gain"), ("12", "frequencies", 0, "peak f [Hz]")):
        rows = []
        for parameter, _, held in SWEPT:
            mine = [r for r in peak_rows if r[0] == parameter]
            values = np.array([r[1] for r in mine if r[2] == SHORT[INDICES[0]]])
            curves = []
            for source, start, style in (("FMU", 3, "markers"), ("averaging", 7, "line")):
                for band, shift, color in (("body peak", 0, "C0"), ("wheel-hop peak", 2, "C3")):
                    column = start + shift + offset
                    y = {n: np.array([r[column] for r in mine if r[2] == SHORT[n]]) for n in INDICES}
                    curves.append(Curve(f"{band}, {source}", values, y, style=style, color=color))
            rows.append(Row(curves, PARAMETER_SYMBOLS[parameter], {n: ylabel for n in INDICES},
                            title=held))
        caption = f"Figure {number}: resonance peak {what} of the SA-FOIB against μ, λmax and λmin."
        report.figure(f"fig{number}_safoib_peak_{what}", partial(plots.index_figure, rows=rows, title=caption),
                      caption, header, peak_rows)


# --- Figures 13-15, Tables 2-3: random-road RMS ----------------------------------------------------------
@lru_cache(maxsize=None)
def _exact_rms(s: Suspension, road: RandomRoad) -> IndexRMS:
    """Exact stationary RMS of a linear suspension (cached: several studies ask for the same ones)."""
    return random_rms(s, road)


def _road_text(ctx: Context) -> str:
    road, settings = ctx.road, ctx.settings
    return (f"Road: ISO 8608 class {road.road_class} at {road.speed:g} m/s, {road.convention}-intensity "
            f"convention (E[w(t)w(s)] = δ(t-s), the paper's), one realisation (seed {road.seed}) shared by "
            f"every run; {settings.road_duration:g} s at a {ROAD_STEP * 1e3:g} ms step, RMS and PSD over "
            f"t >= {TRANSIENT:g} s.")


def random_road_rms(ctx: Context) -> None:
    """Figures 13-15 and Tables 2-3: RMS over mu, lambda_max, lambda_min and the three suspensions."""
    report = ctx.report
    report.heading("Figures 13-15, Tables 2-3: random-road RMS")
    report.paragraph(
        _road_text(ctx), "Source: FMU runs for every suspension; for the passive ones (P-FOIB, traditional)",
        "also the exact stationary RMS (`analytical.random_rms`, a frequency integral of |H|^2 times the",
        "road PSD). The gap between a passive suspension's FMU value and its exact value is the sampling",
        "error of one finite realisation; comparisons between suspensions share the realisation, so they",
        "are much more precise than that.")
    cases = _cases(ctx.settings.road_values)
    everything = [s for group in cases.values() for s in group]
    ctx.random_runs(everything + [_normalised_passive(s) for s in everything] + [TRADITIONAL, P_FOIB, SA_FOIB])
    (traditional,) = ctx.random_runs([TRADITIONAL])
    for (parameter, _, held), number in zip(SWEPT, ("13", "14", "15")):
        values = [getattr(s, parameter) for s in cases[parameter]]
        switching = ctx.random_runs(cases[parameter])
        passive_cases = [_normalised_passive(s) for s in cases[parameter]]
        passive = ctx.random_runs(passive_cases)
        exact = [_exact_rms(p, ctx.road) for p in passive_cases]
        series = {"SA-FOIB (FMU)": [r.rms for r in switching], "P-FOIB (FMU)": [r.rms for r in passive],
                  "P-FOIB (exact)": exact}
        styles = {"SA-FOIB (FMU)": ("linemarkers", "C0"), "P-FOIB (FMU)": ("markers", "C1"),
                  "P-FOIB (exact)": ("dashed", "C1")}
        curves = [Curve(label, np.array(values), {n: np.array([getattr(r, n) for r in rms]) for n in INDICES},
                        style=styles[label][0], color=styles[label][1]) for label, rms in series.items()]
        caption = (f"Figure {number}: random-road RMS over the {held}; dash-dot: traditional suspension (FMU)."
                   + (" The P-FOIB has b = b_max fixed, so it does not change with λmin."
                      if parameter == "lambda_min" else ""))
        row = Row(curves, PARAMETER_SYMBOLS[parameter], RMS_LABELS, hlines=traditional.rms.as_dict())
        rows = [(parameter, v, n, *(getattr(series[label][k], n) for label in series))
                for k, v in enumerate(values) for n in INDICES]
        report.figure(f"fig{number}_rms_{parameter}", partial(plots.index_figure, rows=[row], title=caption),
                      caption, ("parameter", "value", "index", "sa_foib_fmu", "p_foib_fmu", "p_foib_exact"), rows)
    three_suspension_tables(ctx)
    parameter_sensitivity(ctx)


SUSPENSIONS = {"traditional": TRADITIONAL, "P-FOIB": P_FOIB, "SA-FOIB": SA_FOIB}
"""The paper's three reference suspensions (Table 2) by the names of :data:`PAPER_TABLE_4`."""


def three_suspension_tables(ctx: Context) -> None:
    """Tables 2-3: the paper's RMS of the three suspensions beside ours, absolute and relative to traditional."""
    report = ctx.report
    runs = dict(zip(SUSPENSIONS, ctx.random_runs(list(SUSPENSIONS.values()))))
    rows, changes = [], []
    for name, s in SUSPENSIONS.items():
        exact = _exact_rms(s, ctx.road) if s.is_linear else None
        for n in INDICES:
            paper, ours = getattr(PAPER_TABLE_4[name], n), getattr(runs[name].rms, n)
            exact_n = getattr(exact, n) if exact else math.nan
            rows.append((name, f"{SHORT[n]} [{UNITS[n]}]", paper, ours, exact_n, _percent(ours, paper),
                         _percent(exact_n, paper)))
            if name != "traditional":
                changes.append((name, SHORT[n], _percent(paper, getattr(PAPER_TABLE_4["traditional"], n)),
                                _percent(ours, getattr(runs["traditional"].rms, n))))
    ctx.key_numbers["table2"] = {f"{r[0]} {r[1]}": {"paper": r[2], "ours": round(r[3], 6)} for r in rows}
    report.table("tab02_rms_three_suspensions",
                 "Table 2: class-C random-road RMS of the three suspensions, the paper's beside ours.",
                 (("suspension", ""), ("index", ""), ("paper", ".5g"), ("ours (FMU)", ".5g"),
                  ("ours (exact)", ".5g"), ("FMU vs paper [%]", "+.1f"), ("exact vs paper [%]", "+.1f")), rows)
    report.table("tab03_change_vs_traditional",
                 "Table 3: change of each RMS against the traditional suspension, the paper's beside ours.",
                 (("suspension", ""), ("index", ""), ("paper [%]", "+.2f"), ("ours [%]", "+.2f")), changes)
    _note_on_tables_2_3(report, rows, changes)


def _note_on_tables_2_3(report: Report, rows: Sequence[tuple], changes: Sequence[tuple]) -> None:
    """Where and why Tables 2-3 differ from the paper, in words, from the numbers just computed."""
    trad = {r[1].split()[0]: r[6] for r in rows if r[0] == "traditional"}
    sampling = {name: {r[1].split()[0]: _percent(r[3], r[4]) for r in rows if r[0] == name}
                for name in ("traditional", "P-FOIB")}
    opposite = [f"{name} {index} (paper {p:+.1f} %, ours {o:+.1f} %)" for name, index, p, o in changes
                if p * o < 0.0 and max(abs(p), abs(o)) >= SAME_DIRECTION]
    report.paragraph(
        "**Where and why ours differ.** The paper's parameter table could not be recovered (DESIGN.md",
        "section 1), so we use a typical passenger-car corner (m1 = 320 kg, m2 = 45 kg, k1 = 22 kN/m,",
        "kt = 190 kN/m, c = 1500 N s/m). With it the exact RMS of the traditional suspension differs from",
        f"the paper by {trad['BA']:+.1f} % in BA and {trad['SDD']:+.1f} % in SDD, but by {trad['WDL']:+.1f} %",
        "in WDL: our wheel load is less than half the paper's (Table 2b below looks for a cause among the",
        "parameters). The FMU values come from one finite road record; their distance from the exact RMS",
        "is its sampling error (" + "; ".join(f"{name}: " + ", ".join(f"{k} {v:+.1f} %" for k, v in errors.items())
                                             for name, errors in sampling.items()) + "),",
        "so differences from the paper smaller than that say nothing.")
    report.paragraph(
        "Table 3 compares trends, which do not depend on the absolute level and, on the shared road",
        "record, carry much less sampling error than the absolute values.",
        (f"Ignoring changes below {SAME_DIRECTION:g} % on both sides, the direction differs from the paper for "
         + "; ".join(opposite) + "." if opposite else
         f"Every change of at least {SAME_DIRECTION:g} % has the paper's direction."),
        "The paper's SA-FOIB row also contradicts its own text (DESIGN.md): in it the SA-FOIB is worse than",
        "the P-FOIB in SDD and WDL (0.0159 m and 2660.3 N against 0.0154 m and 2569.2 N), almost back at the",
        "traditional values, so the paper's SA-FOIB column of Table 3 should not be read as its claim.")


SAME_DIRECTION = 1.0
"""Changes [%] below this on both sides count as no change when Table 3's note compares directions."""

SENSITIVITY = (("m2 = 30 kg", dict(m2=30.0)), ("m2 = 60 kg", dict(m2=60.0)),
               ("kt = 250 kN/m", dict(kt=250e3)), ("kt = 380 kN/m", dict(kt=380e3)),
               ("m1 = 400 kg", dict(m1=400.0)), ("c = 1000 N s/m", dict(c=1000.0)),
               ("c = 2000 N s/m", dict(c=2000.0)))
"""Single-parameter changes of the traditional suspension for Table 2b (values the paper might have used)."""
SENSITIVITY_MATCH = 5.0
"""Distance [%] from the paper within which Table 2b's note calls a row a match on an index."""


def parameter_sensitivity(ctx: Context) -> None:
    """Table 2b: how the traditional suspension's exact RMS moves with parameters the paper does not give."""
    base = _exact_rms(TRADITIONAL, ctx.road)
    paper = PAPER_TABLE_4["traditional"]
    rows = [("ours (defaults)", *(_percent(getattr(base, n), getattr(paper, n)) for n in INDICES))]
    for label, change in SENSITIVITY:
        rms = _exact_rms(TRADITIONAL.with_(**change), ctx.road)
        rows.append((label, *(_percent(getattr(rms, n), getattr(paper, n)) for n in INDICES)))
    iso = _exact_rms(TRADITIONAL, RandomRoad(ctx.road.road_class, ctx.road.speed, "iso", ctx.road.seed))
    rows.append(("ISO-intensity road (q = 1/2)", *(_percent(getattr(iso, n), getattr(paper, n)) for n in INDICES)))
    ctx.report.table("tab02b_traditional_sensitivity",
                     "Table 2b: exact RMS of the traditional suspension against the paper's, per parameter "
                     "change.",
                     (("change from our defaults", ""), *((f"{SHORT[n]} vs paper [%]", "+.1f") for n in INDICES)),
                     rows)
    closest = max(rows, key=lambda r: r[3])
    matches = [r[0] for r in rows if all(abs(v) <= SENSITIVITY_MATCH for v in r[1:])]
    ctx.report.paragraph(
        "Table 2b uses the exact RMS, so it carries no sampling error. The wheel load depends mostly on the",
        f"tyre stiffness and the unsprung mass; the change that raises it most ({closest[0]}) leaves it",
        f"{closest[3]:+.1f} % from the paper while moving BA to {closest[1]:+.1f} %.",
        (f"Within {SENSITIVITY_MATCH:g} % on all three indices: {', '.join(matches)}." if matches else
         f"None of these changes brings all three indices within {SENSITIVITY_MATCH:g} % of the paper at once:"
         " the paper most likely used several other parameters, or another definition or normalisation of"
         " the wheel load; we cannot tell which."))


# --- Figures 16-18, Table 4: GA design and the four suspensions -----------------------------------------------
GA_SEED = 0
"""Seed of the GA's own random generator (the road has ROAD_SEED)."""

PAPER_ROWS = {"traditional": "traditional", "P-FOIB": "P-FOIB", "SA-FOIB": "SA-FOIB", "GA optimum": "GA optimum",
              "paper's GA optimum": "GA optimum"}
"""The paper's Table 4 row set beside each of ours (the paper's GA design beside the paper's result for it)."""


def ga_design(ctx: Context) -> OptimisationResult:
    """Figure 16: the paper's GA design problem (pymoo GA through the FMU) on the report's road record."""
    settings, report = ctx.settings, ctx.report
    (traditional,) = ctx.random_runs([TRADITIONAL])
    scenario = Scenario(road=ctx.road, step=ROAD_STEP, duration=settings.road_duration, transient=TRANSIENT)
    problem = PaperDesignProblem(scenario, reference=traditional.rms)
    result = optimise(problem, GA(pop_size=settings.ga_population), settings.ga_generations,
                      engine=LocalEngine(ctx.workers), seed=GA_SEED, progress=ctx.progress)
    last = result.history[-1]
    report.paragraph(
        "Source: `fosusp_fmu.optimisation.optimise` with pymoo's GA (its default operators) on",
        "`design_problem.PaperDesignProblem`: design variables c, λmax, λmin, μ within",
        ", ".join(f"{k} [{lo:g}, {hi:g}]" for k, (lo, hi) in DEFAULT_BOUNDS.items()) + ";",
        "objective J = RMS(BA)/RMS(BA)_trad + RMS(WDL)/RMS(WDL)_trad (inferred from the paper's stated goal;",
        "its own formula was not recoverable), normalised by the traditional suspension on the same road;",
        "constraint λmin <= λmax. Every design is simulated on the road record of the other random-road runs",
        f"(common random numbers). Population {settings.ga_population}, {settings.ga_generations} generations,",
        f"seed {GA_SEED}: {last.simulations} FMU runs ({last.evaluations} designs, the others violating",
        f"λmin <= λmax), {len(result.failures)} failed, {result.wall_time:.0f} s.")
    caption = "Figure 16: GA convergence: best and mean J of the feasible population per generation."
    report.figure("fig16_ga_convergence", partial(plot_convergence, result), caption,
                  ("generation", "evaluations", "simulations", "feasible", "best_J", "mean_J", "seconds"),
                  [(r.generation, r.evaluations, r.simulations, r.feasible, r.best[0], r.mean[0], r.seconds)
                   for r in result.history])
    design = result.designs()[0]
    report.table("tab04c_ga_design", "Table 4c: the GA optimum design, the paper's beside ours.",
                 (("variable", ""), ("paper", ".4g"), ("ours", ".4g"), ("ours vs paper [%]", "+.0f")),
                 [(name, PAPER_OPTIMUM[name], value, _percent(value, PAPER_OPTIMUM[name]) if PAPER_OPTIMUM[name]
                   else math.nan) for name, value in design.items()])
    ctx.key_numbers["ga_optimum"] = {"design": design, "J": float(result.F[0, 0]),
                                     "generations": result.generations, "fmu_runs": last.simulations}
    _note_on_ga(report, result, quick=settings.name == "quick")
    return result


def _note_on_ga(report: Report, result: OptimisationResult, quick: bool) -> None:
    """Where and why our GA optimum differs from the paper's, in words, from the run's numbers."""
    first, last, best = result.history[0], result.history[-1], float(result.F[0, 0])
    design = result.designs()[0]
    papers_gain = _percent(paper_objective(PAPER_TABLE_4["GA optimum"], PAPER_TABLE_4["traditional"]), 2.0)
    sentences = [
        "**Where and why ours differ.** Our optimum is the optimum of our model (our masses and springs,",
        "whose wheel load is less than half the paper's) under the inferred objective, on one road record;",
        "a model with a different wheel load weighs the WDL term of J differently, so the design variables",
        f"need not agree. The best J went from {first.best[0]:.4f} in generation 1 to {last.best[0]:.4f} in",
        f"generation {last.generation}: {_percent(best, 2.0):+.2f} % against the traditional suspension's",
        f"J = 2, where the paper's optimum claims {papers_gain:+.1f} %."]
    if _percent(best, 2.0) > -1.0:
        sentences.append("In our model the GA found no design that improves J by even 1 % on the traditional "
                         "suspension.")
    if design["mu"] < 1.2 and design["lambda_max"] - design["lambda_min"] < 0.1 * design["lambda_max"]:
        sentences += [
            f"The optimum has μ = {design['mu']:.3g} and λmin within 10 % of λmax: as μ approaches 1 the",
            "inerter force b D^μ xr tends to a damper force b vr, and with λmax close to λmin the valve",
            "hardly switches, so this design is in effect a traditional suspension with a little more damping",
            "(DESIGN.md: the passive model's J-optimal damping, about 1340-1590 N s/m, brackets the paper's",
            "1408.8 N s/m)."]
    if quick:
        sentences.append("The tiny GA of the quick version is far from converged, so its optimum means little.")
    report.paragraph(*sentences)


def design_comparison(ctx: Context, optimum: Suspension) -> None:
    """Figures 17-18 and Table 4: time series, PSD and RMS of the compared suspensions on the common road."""
    report = ctx.report
    cases = table4_suspensions(optimum)
    runs = dict(zip(cases, ctx.random_runs(list(cases.values()))))
    report.paragraph(
        "The four suspensions of the paper's comparison (traditional, P-FOIB λ = 0.1 μ = 1.7, SA-FOIB with",
        "the default parameters, our GA optimum) and, as a fifth, the paper's GA design (c = 1408.8 N s/m,",
        "λmax = 0.0407, λmin = 0.0123, μ = 1.79) evaluated in our model. " + _road_text(ctx),
        "PSDs by Welch's method (`indices.psd`, Hann window, "
        f"{ctx.settings.psd_segment:g} s segments); dashed: the exact PSD |H|^2 G of the linear suspensions.")
    colors = {name: f"C{i}" for i, name in enumerate(cases)}
    series = [Curve(name, run.excerpt_time, run.excerpt, color=colors[name], width=0.9)
              for name, run in runs.items()]
    caption = f"Figure 17: time series of the compared suspensions ({EXCERPT:g} s after the transient)."
    report.figure("fig17_time_series",
                  partial(plots.index_figure, rows=[Row(series, "time [s]", SERIES_LABELS)], title=caption,
                          vertical=True),
                  caption, ("suspension", "time_s", *INDICES),
                  [(name, t, *(run.excerpt[n][k] for n in INDICES))
                   for name, run in runs.items() for k, t in enumerate(run.excerpt_time)])
    _psd_figure(ctx, cases, runs, colors)
    _table_4(ctx, cases, runs)


def _psd_figure(ctx: Context, cases: Mapping[str, Suspension], runs: Mapping[str, RoadRun],
                colors: Mapping[str, str]) -> None:
    """Figure 18: measured PSD of each suspension, with the exact PSD of the linear ones."""
    curves, rows = [], []
    for name, run in runs.items():
        f = run.psd_frequency[1:]
        measured = {n: run.psd[n][1:] for n in INDICES}
        curves.append(Curve(name, f, measured, color=colors[name], width=0.9))
        rows += [(name, "fmu_welch", fk, *(measured[n][k] for n in INDICES)) for k, fk in enumerate(f)]
        if cases[name].is_linear:
            road_psd = ctx.road.psd(f)
            exact = {n: np.abs(getattr(linear_gains(cases[name], f), n)) ** 2 * road_psd for n in INDICES}
            curves.append(Curve(None, f, exact, style="dashed", color=colors[name], width=1.0))
            rows += [(name, "exact", fk, *(exact[n][k] for n in INDICES)) for k, fk in enumerate(f)]
    caption = "Figure 18: one-sided PSD of the indices of the compared suspensions (dashed: exact, linear cases)."
    row = Row(curves, "frequency [Hz]", PSD_LABELS, logy=True)
    ctx.report.figure("fig18_psd", partial(plots.index_figure, rows=[row], title=caption, vertical=True), caption,
                      ("suspension", "source", "frequency_hz", *INDICES), rows)


def _table_4(ctx: Context, cases: Mapping[str, Suspension], runs: Mapping[str, RoadRun]) -> None:
    """Table 4 (RMS beside the paper's) and Table 4b (the objective J beside the paper's)."""
    report = ctx.report
    trad, paper_trad = runs["traditional"].rms, PAPER_TABLE_4["traditional"]
    rows, objectives = [], []
    for name, s in cases.items():
        paper, ours = PAPER_TABLE_4[PAPER_ROWS[name]], runs[name].rms
        rows += [(name, _design(s), f"{SHORT[n]} [{UNITS[n]}]", getattr(paper, n), getattr(ours, n),
                  _percent(getattr(ours, n), getattr(paper, n))) for n in INDICES]
        objectives.append((name, PAPER_ROWS[name], paper_objective(paper, paper_trad),
                           paper_objective(ours, trad)))
    ctx.key_numbers["table4"] = {f"{r[0]} {r[2]}": {"paper": r[3], "ours": round(r[4], 6)} for r in rows}
    ctx.key_numbers["objective_J"] = {r[0]: round(r[3], 6) for r in objectives}
    report.table("tab04_four_suspensions", "Table 4: RMS of the compared suspensions, the paper's beside ours.",
                 (("suspension", ""), ("design", ""), ("index", ""), ("paper", ".5g"), ("ours (FMU)", ".5g"),
                  ("ours vs paper [%]", "+.1f")), rows)
    report.table("tab04b_objective", "Table 4b: the objective J = BA/BA_trad + WDL/WDL_trad (J = 2 for the "
                 "traditional suspension), from the paper's RMS and from ours.",
                 (("suspension", ""), ("paper row", ""), ("paper J", ".4f"), ("ours J", ".4f")), objectives)
    _note_on_table_4(report, runs, objectives)


def _note_on_table_4(report: Report, runs: Mapping[str, RoadRun], objectives: Sequence[tuple]) -> None:
    """Where and why Table 4 differs from the paper, in words, from the numbers just computed."""
    trad, paper_trad, paper_ga = runs["traditional"].rms, PAPER_TABLE_4["traditional"], PAPER_TABLE_4["GA optimum"]
    ours_j = {r[0]: r[3] for r in objectives}
    papers_design, papers_design_j = runs["paper's GA optimum"].rms, ours_j["paper's GA optimum"]

    def changes(rms: IndexRMS, reference: IndexRMS) -> str:
        return ", ".join(f"{SHORT[n]} {_percent(getattr(rms, n), getattr(reference, n)):+.1f} %" for n in INDICES)

    report.paragraph(
        "**Where and why ours differ.** The absolute RMS values inherit the gaps of Table 2 (our wheel load",
        "is less than half the paper's for every suspension), so compare changes against the traditional",
        f"suspension instead. The paper's GA optimum changes {changes(paper_ga, paper_trad)} (J =",
        f"{paper_objective(paper_ga, paper_trad):.4f}): it buys a lower wheel load with a higher body",
        "acceleration.",
        f"Our GA optimum changes {changes(runs['GA optimum'].rms, trad)} (J = {ours_j['GA optimum']:.4f});",
        f"the paper's design in our model changes {changes(papers_design, trad)}",
        f"(J = {papers_design_j:.4f}).",
        ("With our masses and springs the GA finds a different trade-off, and a lower J than the paper's"
         " design achieves in our model." if ours_j["GA optimum"] < papers_design_j else
         "Our GA has not found a lower J than the paper's design achieves in our model"
         " (a larger population or more generations should)."))


# --- the report ----------------------------------------------------------------------------------------------
def introduction(ctx: Context) -> None:
    """Title, what the report is, how it was made and how to read it."""
    report, settings = ctx.report, ctx.settings
    report.heading("fosusp: reproduction of the SA-FOIB paper's studies", level=1)
    report.paragraph(
        "Our versions of the reference paper's studies of the semi-active fractional-order inerter-based",
        "(SA-FOIB) quarter car with acceleration-velocity switch (AVS) control, generated by `fosusp",
        f"reproduce{' --quick' if settings.name == 'quick' else ''}` ({settings.name} resolution).",
        "Numerical results come from the FMU `SAFOIBSuspension.fmu` driven through fmpy; analytical ones",
        "from `fosusp_fmu.analytical`. Each figure has its data in a CSV file of the same name; each table",
        "is also a CSV file. Numbering follows the paper's figures and tables as issue 5 lists them.")
    report.paragraph(
        "Parameters (all studies unless stated): m1 = 320 kg, m2 = 45 kg, k1 = 22000 N/m, kt = 190000 N/m,",
        "c = 1500 N s/m, μ = 1.7, λmax = 0.1, λmin = 0 (DESIGN.md defaults; the paper's own parameter table",
        "could not be recovered, which is the main reason our absolute numbers differ from the paper's).",
        "Indices: body acceleration BA, suspension dynamic deflection SDD, wheel dynamic load WDL.")
    report.paragraph(
        "Figures 1 and 4-6 of the paper are not among the studies issue 5 lists and are not reproduced.",
        f"Resolution: {len(settings.sweep_frequencies)} frequencies per FMU sweep,",
        f"{settings.road_duration - TRANSIENT:g} s random-road records, a GA of population",
        f"{settings.ga_population} over {settings.ga_generations} generations.")
    if settings.name == "quick":
        report.paragraph(
            "**This is the quick (CI) version.** Its curves are coarse, its RMS values carry a sampling error",
            "of several per cent and its GA is far from converged; run `fosusp reproduce` without `--quick`",
            "for the report's resolution.")


def _timed(ctx: Context, name: str, study: Callable[[], object]):
    """Run one study, announce it on stderr and record its wall time."""
    ctx.say(f"{name} ...")
    start = time.perf_counter()
    value = study()
    ctx.wall_times[name] = round(time.perf_counter() - start, 2)
    ctx.say(f"{name} done in {ctx.wall_times[name]:.1f} s")
    return value


def reproduce(out_dir: Path, quick: bool = False, workers: Optional[int] = None, progress: bool = True) -> dict:
    """Run every study and write the report folder ``out_dir``; return the summary (also in summary.json).

    ``quick`` selects :data:`QUICK` (for CI) instead of :data:`FULL`; ``workers`` is the number of FMU
    worker processes (default: one per CPU); ``progress`` shows progress bars and one line per study
    on stderr.  The summary lists the files written (relative to ``out_dir``), the settings, the wall
    time of each study and of the whole run, and the key numbers beside the paper's.
    """
    start = time.perf_counter()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    settings = QUICK if quick else FULL
    ctx = Context(settings, workers or default_workers(), progress, Report(out_dir),
                  RandomRoad("C", speed=20.0, convention="unit", seed=ROAD_SEED))
    introduction(ctx)
    _timed(ctx, "Figures 2-3 (P-FOIB, exact FRF)", lambda: passive_responses(ctx))
    _timed(ctx, "Figure 7 (averaging vs FMU)", lambda: averaging_check(ctx))
    _timed(ctx, "Figures 8-12 (SA-FOIB sweeps)", lambda: switching_responses(ctx))
    _timed(ctx, "Figures 13-15, Tables 2-3 (random-road RMS)", lambda: random_road_rms(ctx))
    ctx.report.heading("Figures 16-18, Table 4: GA design and the four suspensions")
    ga = _timed(ctx, "Figure 16 (GA)", lambda: ga_design(ctx))
    _timed(ctx, "Figures 17-18, Table 4 (four suspensions)", lambda: design_comparison(ctx, ga.suspensions[0]))
    report = ctx.report
    fmu = process_fmu()
    summary = {
        "out_dir": str(out_dir.resolve()), "mode": settings.name, "workers": ctx.workers,
        "fmu": {"path": str(fmu), "sha256": hashlib.sha256(fmu.read_bytes()).hexdigest()},
        "report": "report.md", "figures": report.figures, "tables": report.tables, "figure_data": report.data,
        "settings": settings.describe(), "study_wall_times_s": ctx.wall_times, "key_numbers": ctx.key_numbers,
        "wall_time_s": round(time.perf_counter() - start, 2),
    }
    report.paragraph(f"Generated in {summary['wall_time_s']:.0f} s with {ctx.workers} worker process(es) from",
                     f"`{fmu.name}` (SHA-256 {summary['fmu']['sha256'][:16]}...).")
    report.write(summary)
    ctx.say(f"report written to {out_dir / 'report.md'} in {summary['wall_time_s']:.1f} s")
    return summary
