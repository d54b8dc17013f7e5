"""Harmonic-road studies (the paper's Figures 2-3 and 7-12), returned as data.

The paper's harmonic figures come from the exact response of the linear P-FOIB and from the
averaging solution of the switching SA-FOIB; so do our curves and peak sequences
(:func:`passive_peaks`, :func:`switching_peaks`: analytical, milliseconds, so they are also computed
for the matched parameter column).  The FMU's first-harmonic steady state is set beside the SA-FOIB
curves at the sweep frequencies (the numerical check the paper's Figure 7 makes).

The claims about the SA-FOIB's peaks are decided by the model itself: :func:`fit_fmu_peaks` runs the FMU
at three frequencies around each averaging peak of each curve a claim reads (in every model column) and
fits the peak (:class:`FittedPeak`), with the fit's error measured on the same frequencies and the FMU's
step error by one more run at half the step.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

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
    """Figure 11 or 12: peaks against a parameter, SA-FOIB (averaging, fine; the FMU's fitted peaks at the
    caption values) beside the P-FOIB references."""

    figure: str
    parameter: str
    grid: np.ndarray
    switching: List[PeakTable]
    passive: Dict[str, List[PeakTable]]
    fmu_values: Tuple[float, ...]
    fmu: List["PeakFits"]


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
    return CurveSet(label, s, analytical, peaks_of(HARMONIC_FREQUENCIES, analytical), fmu)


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


def peak_figures(switching: Sequence[HarmonicFigure], fits: Mapping[Suspension, "PeakFits"]) -> List[PeakFigure]:
    """Figures 11 (against λmax) and 12 (against λmin), each over its caption's range of Figures 9-10, with the
    fitted FMU peaks (``fits``, :func:`fit_fmu_peaks`) of the figures' curves."""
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
                              tuple(values), [fits[c.suspension] for c in fig.curves]))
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


PEAK_SPACING = 0.01
"""Spacing in ln f of the three FMU runs around an averaging peak (1 %): on the averaging curves of the
report the parabola through three such points is within about 1e-6 of the refined peak, also when the
peak lies 1 % off the middle point (the FMU's peaks lie within a fraction of a percent of the averaging's)."""
PEAK_OFFSETS = (-1, 0, 1)
"""The runs around each averaging peak, in steps of :data:`PEAK_SPACING`."""
BANDS = ("low", "high")


@dataclass(frozen=True)
class FittedPeak:
    """One resonance peak of the FMU's first harmonic, fitted, beside the averaging solution's.

    ``gains``: the FMU's at ``frequencies`` (the averaging peak's frequency and 1 % below and above);
    ``value`` and ``frequency``: the vertex of the parabola in (ln f, ln |gain|) through them;
    ``half_step_gain``: the FMU's gain at the middle frequency with half the communication step.
    ``error`` is the sum of the fit error (the same parabola through the averaging solution at the same
    frequencies, against the refined averaging peak) and the step error (the middle gain against the
    half-step one: the FMU's own numerical error, which depends on the parameters, so it does not cancel
    between two curves); infinite when the vertex lies outside the three frequencies.  ``averaging``:
    the refined averaging peak."""

    frequencies: Tuple[float, ...]
    gains: Tuple[float, ...]
    half_step_gain: float
    frequency: float
    value: float
    fit_error: float
    step_error: float
    averaging: float

    @property
    def error(self) -> float:
        """The peak's relative error: fit and step error (infinite when the vertex is not inside the runs)."""
        return self.fit_error + self.step_error

    @property
    def averaging_error(self) -> float:
        """|averaging / FMU - 1| at this peak: the paper's method against the model."""
        return abs(self.averaging / self.value - 1.0)


PeakFits = Dict[Tuple[str, str], Optional[FittedPeak]]
"""The fitted FMU peaks of one suspension by (index, band) (None where the averaging curve lacks two peaks)."""


def parabola_peak(f: Sequence[float], g: Sequence[float]) -> Tuple[float, float, bool]:
    """(frequency, value, inside) of the vertex of the parabola through three (ln f, ln g) points; ``inside``:
    the vertex is a maximum between the outer two frequencies."""
    x, y = np.log(np.asarray(f, dtype=float)), np.log(np.asarray(g, dtype=float))
    a, b, c = np.polyfit(x, y, 2)
    if not a < 0.0:
        k = int(np.argmax(y))
        return float(np.exp(x[k])), float(np.exp(y[k])), False
    xv = -b / (2.0 * a)
    return float(np.exp(xv)), float(np.exp(np.polyval([a, b, c], xv))), bool(x[0] <= xv <= x[-1])


def fitted_peak(frequencies: Sequence[float], fmu: Sequence[float], half_step_gain: float,
                averaging_gains: Sequence[float], averaging: float) -> FittedPeak:
    """The :class:`FittedPeak` of the FMU's gains (and its half-step gain at the middle frequency) and the
    averaging solution's at the same frequencies."""
    f, g, a = (np.asarray(x, dtype=float) for x in (frequencies, fmu, averaging_gains))
    frequency, value, inside = parabola_peak(f, g)
    _, resampled, _ = parabola_peak(f, a)
    fit_error = abs(resampled / averaging - 1.0) if inside else float("inf")
    step_error = abs(g[len(g) // 2] / half_step_gain - 1.0)
    return FittedPeak(tuple(float(x) for x in f), tuple(float(x) for x in g), float(half_step_gain), frequency,
                      value, fit_error, step_error, averaging)


def _peak_frequencies(table: PeakTable) -> Dict[Tuple[str, str], Optional[Tuple[float, ...]]]:
    return {(n, b): None if table[n] is None else
            tuple(float(getattr(table[n], b).frequency * np.exp(k * PEAK_SPACING)) for k in PEAK_OFFSETS)
            for n in INDICES for b in BANDS}


def fit_fmu_peaks(suspensions: Iterable[Suspension], runs: Runs) -> Dict[Suspension, PeakFits]:
    """The fitted FMU peaks of each switching suspension, all runs as one batch: per index and band three at
    the FMU's step and one at half of it."""
    tables = {s: peaks_of(HARMONIC_FREQUENCIES, gains(s)) for s in dict.fromkeys(suspensions)}
    plan = {s: _peak_frequencies(t) for s, t in tables.items()}
    points = [(s, f, step) for s, freqs in plan.items() for fs in freqs.values() if fs is not None
              for f, step in [(f, HARMONIC_STEP) for f in fs] + [(fs[1], HARMONIC_STEP / 2)]]
    states = dict(zip(points, runs.harmonic_points(points)))
    return {s: {(n, b): None if fs is None else
                fitted_peak(fs, [abs(states[(s, f, HARMONIC_STEP)].first_harmonic[n]) for f in fs],
                            abs(states[(s, fs[1], HARMONIC_STEP / 2)].first_harmonic[n]),
                            gains(s, np.array(fs))[n], getattr(tables[s][n], b).value)
                for (n, b), fs in freqs.items()} for s, freqs in plan.items()}


def harmonic_studies(settings: Settings, runs: Runs, fits: Mapping[Suspension, "PeakFits"]) -> HarmonicStudies:
    """All harmonic studies of the report (``fits``: the fitted FMU peaks, :func:`fit_fmu_peaks`, for
    Figures 11-12)."""
    switching = switching_figures(settings, runs)
    return HarmonicStudies(passive_figures(settings), averaging_check(settings, runs), switching,
                           peak_figures(switching, fits))
