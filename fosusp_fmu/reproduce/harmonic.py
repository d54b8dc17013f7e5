"""Harmonic-road studies (the paper's Figures 2-3 and 7-12), returned as data.

The paper's harmonic figures come from the exact response of the linear P-FOIB and from the
averaging solution of the switching SA-FOIB; so do our curves and peak sequences
(:func:`passive_peaks`, :func:`switching_peaks`: analytical, milliseconds, so they are also computed
for the matched parameter column).  The FMU's first-harmonic steady state is set beside the SA-FOIB
curves at the sweep frequencies (the numerical check the paper's Figure 7 makes), and its peaks are
kept for the claims' evidence.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..analytical import averaging_gains, linear_gains, slow_flow
from ..studies.batch import Task, run_many
from ..indices import INDICES, ResonancePeaks, resonance_peaks
from ..roads import HarmonicRoad
from ..suspension import Suspension
from ..studies.sweeps import HARMONIC_STEP, FrequencyResponse
from .runs import Runs
from .settings import CAPTIONS, HARMONIC_AMPLITUDE, HARMONIC_FREQUENCIES, PEAK_PARAMETER_POINTS, Settings

PeakTable = Dict[str, Optional[ResonancePeaks]]
"""Resonance peaks of each index (None where a curve lacks two interior maxima)."""


def gains(s: Suspension, f: np.ndarray = HARMONIC_FREQUENCIES) -> Dict[str, np.ndarray]:
    """|gain| of each index: exact for a linear suspension, averaging for a switching one."""
    g = linear_gains(s, f) if s.is_linear else averaging_gains(s, f)
    return {n: np.abs(getattr(g, n)) for n in INDICES}


def peaks_of(f: np.ndarray, curves: Dict[str, np.ndarray]) -> PeakTable:
    """Resonance peaks of each index's curve."""
    table: PeakTable = {}
    for n in INDICES:
        try:
            table[n] = resonance_peaks(f, curves[n])
        except ValueError:
            table[n] = None
    return table


def _with(base: Suspension, parameter: str, value: float, passive: bool) -> Suspension:
    s = base.with_(**{parameter: float(value)})
    return s.with_(lambda_min=0.0).passive() if passive else s


def passive_peaks(base: Suspension, parameter: str, values: Sequence[float]) -> List[PeakTable]:
    """Peaks of the exact P-FOIB response with ``parameter`` set to each value."""
    return [peaks_of(HARMONIC_FREQUENCIES, gains(_with(base, parameter, v, True))) for v in values]


def switching_peaks(base: Suspension, parameter: str, values: Sequence[float]) -> List[PeakTable]:
    """Peaks of the SA-FOIB averaging solution with ``parameter`` set to each value."""
    return [peaks_of(HARMONIC_FREQUENCIES, gains(_with(base, parameter, v, False))) for v in values]


@dataclass(frozen=True)
class CurveSet:
    """Gain curves of one suspension: analytical on the fine grid and (switching cases) FMU at the sweep."""

    label: str
    suspension: Suspension
    analytical: Dict[str, np.ndarray]
    peaks: PeakTable
    fmu: Optional[FrequencyResponse] = None
    fmu_peaks: Optional[PeakTable] = None


@dataclass(frozen=True)
class HarmonicFigure:
    """One of Figures 2-3 and 8-10: the caption, the swept values, the curves and the reference curves."""

    figure: str
    parameter: str
    values: Tuple[float, ...]
    curves: List[CurveSet]
    references: List[CurveSet]


@dataclass(frozen=True)
class PeakFigure:
    """Figure 11 or 12: peaks against a parameter, SA-FOIB (averaging, fine; FMU at the caption values)
    beside the P-FOIB references."""

    figure: str
    parameter: str
    grid: np.ndarray
    switching: List[PeakTable]
    passive: Dict[str, List[PeakTable]]
    fmu_values: Tuple[float, ...]
    fmu: List[PeakTable]


@dataclass(frozen=True)
class AveragingCheck:
    """Figure 7: averaging against the FMU steady state, with the slow-flow start-up (ours)."""

    curve: CurveSet
    max_difference: Dict[str, float]
    at_frequency: Dict[str, float]
    slow_flow_time: np.ndarray
    slow_flow_envelope: Dict[str, np.ndarray]
    fmu_time_series: Dict[str, np.ndarray]
    slow_flow_frequency: float
    decay_rate: float


@dataclass(frozen=True)
class HarmonicStudies:
    passive: List[HarmonicFigure]
    averaging: AveragingCheck
    switching: List[HarmonicFigure]
    peaks: List[PeakFigure]


def _label(parameter: str, value: float, passive: bool) -> str:
    symbol = {"mu": "μ", "lambda_max": "λmax", "lambda_min": "λmin"}[parameter]
    if passive and parameter == "lambda_max":
        symbol = "λ"
    return f"{'P-FOIB' if passive else 'SA-FOIB'} {symbol} = {value:g}"


def _curve(s: Suspension, label: str, fmu: Optional[FrequencyResponse] = None) -> CurveSet:
    analytical = gains(s)
    fmu_peaks = peaks_of(fmu.frequency, {n: np.abs(fmu.first_harmonic[n]) for n in INDICES}) if fmu else None
    return CurveSet(label, s, analytical, peaks_of(HARMONIC_FREQUENCIES, analytical), fmu, fmu_peaks)


def _base(figure: str) -> Suspension:
    return Suspension().with_(**CAPTIONS[figure].fixed)


def passive_figures(settings: Settings) -> List[HarmonicFigure]:
    """Figures 2 (λ varied, μ = 1.7) and 3 (μ varied, λ = 0.05): exact P-FOIB responses."""
    figures = []
    for figure, values in (("Figure 2", settings.lambda_values), ("Figure 3", settings.mu_values)):
        parameter = CAPTIONS[figure].swept
        curves = [_curve(_with(_base(figure), parameter, v, True), _label(parameter, v, True)) for v in values]
        figures.append(HarmonicFigure(figure, parameter, tuple(values), curves, []))
    return figures


def switching_figures(settings: Settings, runs: Runs) -> List[HarmonicFigure]:
    """Figures 8-10: SA-FOIB averaging curves with FMU markers and the captions' P-FOIB references."""
    plan = []
    for figure in ("Figure 8", "Figure 9", "Figure 10"):
        caption = CAPTIONS[figure]
        values = caption.values or settings.mu_values
        plan.append((figure, caption, values, [_with(_base(figure), caption.swept, v, False) for v in values]))
    sweeps = runs.harmonic([s for *_, cases in plan for s in cases], settings.harmonic_frequencies)
    figures, k = [], 0
    for figure, caption, values, cases in plan:
        curves = [_curve(s, _label(caption.swept, v, False), sweeps[k + i]) for i, (s, v) in enumerate(zip(cases, values))]
        k += len(cases)
        references = [_curve(_base(figure).with_(lambda_max=lam, lambda_min=0.0).passive(),
                             _label("lambda_max", lam, True)) for lam in caption.passive_references]
        figures.append(HarmonicFigure(figure, caption.swept, tuple(values), curves, references))
    return figures


def peak_figures(switching: Sequence[HarmonicFigure]) -> List[PeakFigure]:
    """Figures 11 (against λmax) and 12 (against λmin), each over its caption's range of Figures 9-10."""
    out = []
    for figure, source in (("Figure 11", "Figure 9"), ("Figure 12", "Figure 10")):
        caption, values = CAPTIONS[figure], CAPTIONS[source].values
        grid = np.linspace(min(values), max(values), PEAK_PARAMETER_POINTS)
        base = _base(figure)
        if caption.swept == "lambda_max":
            passive = {"P-FOIB λ = λmax": passive_peaks(base, "lambda_max", grid)}
        else:
            passive = {f"P-FOIB λ = {lam:g}": passive_peaks(base.with_(lambda_max=lam), "lambda_min", [0.0]) * grid.size
                       for lam in CAPTIONS[source].passive_references}
        fig = next(f for f in switching if f.figure == source)
        out.append(PeakFigure(figure, caption.swept, grid, switching_peaks(base, caption.swept, grid), passive,
                              tuple(values), [c.fmu_peaks for c in fig.curves]))
    return out


SLOW_FLOW_FREQUENCY = 1.4
"""Excitation [Hz] of the slow-flow start-up example: near the body resonance, where it is slowest."""
SLOW_FLOW_DURATION = 6.0
"""Simulated time [s] of the slow-flow example."""
SLOW_FLOW_DETAIL = 0.4
"""Start of the slow-flow figure [s] drawn at every step (its fast transient decays within it)."""


def averaging_check(settings: Settings, runs: Runs) -> AveragingCheck:
    """Figure 7 at its caption's λmax/λmin = 0.02/0.01: averaging against the FMU's first harmonic."""
    s = _base("Figure 7")
    (sweep,) = runs.harmonic([s], settings.harmonic_frequencies)
    curve = _curve(s, "SA-FOIB λmax/λmin = 0.02/0.01", sweep)
    avg = averaging_gains(s, sweep.frequency)
    rel = {n: np.abs(getattr(avg, n)) / np.abs(sweep.first_harmonic[n]) - 1.0 for n in INDICES}
    worst = {n: int(np.argmax(np.abs(rel[n]))) for n in INDICES}
    task = Task(s, HarmonicRoad(HARMONIC_AMPLITUDE, SLOW_FLOW_FREQUENCY), HARMONIC_STEP, SLOW_FLOW_DURATION,
                outputs=INDICES)
    (result,) = run_many([task], workers=1, progress=False)
    # every 10th step, and every step over the start, where the slow flow's fast transient (the wheel mode,
    # tens of Hz) would look jagged on a coarse grid
    shown = np.union1d(np.flatnonzero(result.time <= SLOW_FLOW_DETAIL), np.arange(0, len(result.time), 10))
    t = result.time[shown]
    flow = slow_flow(s, SLOW_FLOW_FREQUENCY, HARMONIC_AMPLITUDE, (0.0, SLOW_FLOW_DURATION), t_eval=t)
    return AveragingCheck(curve, {n: float(abs(rel[n][worst[n]])) for n in INDICES},
                          {n: float(sweep.frequency[worst[n]]) for n in INDICES}, t,
                          {n: HARMONIC_AMPLITUDE * np.abs(getattr(flow.gains, n)) for n in INDICES},
                          {n: result[n][shown] for n in INDICES}, SLOW_FLOW_FREQUENCY, flow.decay_rate)


def harmonic_studies(settings: Settings, runs: Runs) -> HarmonicStudies:
    """All harmonic studies of the report."""
    switching = switching_figures(settings, runs)
    return HarmonicStudies(passive_figures(settings), averaging_check(settings, runs), switching,
                           peak_figures(switching))
