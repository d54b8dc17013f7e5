"""Harmonic peaks: the trends and comparisons the paper states of its resonance peaks (Figures 2-3, 8-12).

* Harmonic resonance peaks are decided by the model: the exact response for a P-FOIB, the FMU's own
  peaks for an SA-FOIB (FMU runs around each averaging peak, a parabola through them), each peak
  with its own measured error.  Two peaks differ when their ratio lies beyond 1 plus or minus the sum of
  their two errors, so every comparison's tolerance is that of the curves it compares, at the peaks it
  compares.  A trend of peaks is decreasing (increasing) when some fall (rise) between two of its points
  is decided and no rise (fall) is, and decreasing (increasing) at every step when every step is decided
  so; it falls then rises when a decided fall precedes its minimum and a decided rise follows it, with no
  decided rise before or fall after it; flat when nothing is decided.  A claimed trend agrees when the
  shape is the claimed one; it is not resolved when the shape could still be the claimed one once the
  undecided changes are known (flat; a valley whose fall or rise is undecided), and differs otherwise: a
  trend decided at every step is no valley.  The averaging solution, the paper's method, is set beside
  the FMU at every peak as its own claim (C08), and the evidence column says where judging on it instead
  (each curve's averaging peak with its own error against the FMU) would change a verdict.

The errors are measured on the run's own data (:func:`exact_peak_tolerance`,
:func:`~fosusp_fmu.reproduce.harmonic.fit_fmu_peaks`):

* **Exact peaks** (linear suspensions): the refined resonance peaks of the exact response on the
  report's frequency grid against those on a grid :data:`REFINE` times as fine, largest relative
  difference over the P-FOIB curves of Figures 2-3.
* **FMU peaks** (switching suspensions, every model column): the parabola through the FMU's gains at
  the averaging peak's frequency and 1 % below and above it; its error is the sum of its fit error (the
  same parabola through the averaging solution at the same three frequencies, against the refined
  averaging peak) and its step error (the FMU's gain at the middle frequency against the same run at
  half the communication step).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Callable, Dict, List, Mapping, NamedTuple, Optional, Sequence, Tuple

import numpy as np

from ...indices import INDICES
from ...reporting.plots import INDEX_SHORT as SHORT
from ...suspension import Suspension
from .. import harmonic as hs
from ..models import ModelColumn
from ..settings import CAPTIONS, HARMONIC_FREQUENCIES, Settings, paper_uses
from . import verdicts as v
from .judgement import Data, Judgement, Rule, Statement, fmt, in_words, named, pct
from .verdicts import DEC, DEC_EVERY, FLAT, HILL, INC, INC_EVERY, OTHER, VALLEY

IN_WORDS = in_words(__doc__)
BANDS = hs.BANDS
REFINE = 4
"""How many times finer the check grid of the exact peaks is."""


# --- the methods' errors ----------------------------------------------------------------------------------
class ExactPeak(NamedTuple):
    """One exact resonance peak of a P-FOIB curve of Figures 2-3 on the report's grid and on the grid
    :data:`REFINE` times as fine, with their relative difference (the grid error)."""

    figure: str
    curve: str
    index: str
    band: str
    frequency: float
    value: float
    refined_frequency: float
    refined_value: float

    @property
    def grid_error(self) -> float:
        return abs(self.value / self.refined_value - 1.0)


def exact_peak_checks(figures: Sequence[hs.HarmonicFigure]) -> List[ExactPeak]:
    """Every exact peak of the figures' curves on both grids."""
    fine = np.geomspace(HARMONIC_FREQUENCIES[0], HARMONIC_FREQUENCIES[-1], REFINE * HARMONIC_FREQUENCIES.size)
    found = []
    for fig in figures:
        for cs in fig.curves:
            refined = hs.peaks_of(fine, hs.gains(cs.suspension, fine))
            for n in INDICES:
                if cs.peaks[n] is None or refined[n] is None:
                    continue
                for b in BANDS:
                    p, q = getattr(cs.peaks[n], b), getattr(refined[n], b)
                    found.append(ExactPeak(fig.figure, cs.label, n, b, p.frequency, p.value, q.frequency, q.value))
    return found


def exact_peak_tolerance(figures: Sequence[hs.HarmonicFigure]) -> float:
    """Largest relative change of the exact peaks when the frequency grid is refined."""
    return max((p.grid_error for p in exact_peak_checks(figures)), default=0.0)


Key = Tuple[str, str]
FMU, AVERAGING = "FMU", "averaging"
"""The two sources of an SA-FOIB's peaks: the model's (the verdict) and the paper's method (the evidence)."""


@dataclass(frozen=True)
class Peaks:
    """One suspension's resonance peaks by (index, band), each with its own relative error."""

    values: Mapping[Key, float]
    errors: Mapping[Key, float]


@functools.lru_cache(maxsize=None)
def _exact_table(s: Suspension) -> hs.PeakTable:
    """The exact peaks of ``s`` on the report's frequency grid, computed once per suspension (the rules ask
    for the same ones hundreds of times: 544 calls for about 100 suspensions)."""
    return hs.peaks_of(HARMONIC_FREQUENCIES, hs.gains(s))


def exact_peaks(s: Suspension, tolerance: float) -> Peaks:
    """The exact peaks of a linear suspension, each with the exact peaks' grid error."""
    table = _exact_table(s)
    values = {(n, b): _peak(table, n, b) for n in INDICES for b in BANDS}
    return Peaks(values, {k: tolerance for k in values})


def fitted_peaks(fits: hs.PeakFits, source: str) -> Peaks:
    """An SA-FOIB's FMU peaks with their fit errors, or (``source`` averaging) its averaging peaks with each
    one's own error against the FMU peak."""
    values = {k: np.nan if p is None else (p.value if source == FMU else p.averaging) for k, p in fits.items()}
    errors = {k: np.inf if p is None else (p.error if source == FMU else p.averaging_error) for k, p in fits.items()}
    return Peaks(values, errors)


def decided(a: Peaks, b: Peaks, key: Key) -> int:
    """a's peak against b's: +1 or -1 beyond the sum of their errors, 0 within it."""
    return v.decide(a.values[key] / b.values[key] - 1.0, a.errors[key] + b.errors[key])


# --- classification ------------------------------------------------------------------------------------
def _signs(values: Sequence[float], errors) -> np.ndarray:
    """signs[i, j] (i < j): the decided sign of values[j] against values[i], beyond errors[i] + errors[j]."""
    y = np.asarray(values, dtype=float)
    e = np.broadcast_to(np.asarray(errors, dtype=float), y.shape)
    out = np.zeros((y.size, y.size), dtype=int)
    for i in range(y.size):
        for j in range(i + 1, y.size):
            out[i, j] = v.decide(y[j] / y[i] - 1.0, e[i] + e[j])
    return out


def _any(signs: np.ndarray, sign: int, lo: int = 0, hi: Optional[int] = None) -> bool:
    """Whether some pair of points within lo..hi (inclusive) changes decidedly by ``sign``."""
    block = signs[lo:(signs.shape[0] if hi is None else hi + 1), lo:(signs.shape[0] if hi is None else hi + 1)]
    return bool(np.any(np.triu(block, 1) == sign))


def shape(values: Sequence[float], errors) -> str:
    """Shape of a sequence of peaks, each with its relative error (one number: the same for all).

    Rises and falls are decided between any two points (so a finely sampled trend is not mistaken for a
    flat one): decreasing when some fall is decided and no rise, at every step when each step is a decided
    fall (increasing likewise); falls then rises when a fall is decided, no rise before the minimum and no
    fall after it, and some rise (rises then falls the mirror); flat when nothing is decided; otherwise
    non-monotone.
    """
    signs = _signs(values, errors)
    rise, fall = _any(signs, 1), _any(signs, -1)
    steps = [signs[k, k + 1] for k in range(len(values) - 1)]
    if not rise and not fall:
        return FLAT
    if not rise:
        return DEC_EVERY if all(s < 0 for s in steps) else DEC
    if not fall:
        return INC_EVERY if all(s > 0 for s in steps) else INC
    low, high = int(np.argmin(values)), int(np.argmax(values))
    if not _any(signs, 1, 0, low) and not _any(signs, -1, low):
        return VALLEY
    if not _any(signs, -1, 0, high) and not _any(signs, 1, high):
        return HILL
    return OTHER


# --- harmonic data access ---------------------------------------------------------------------------------
def _peak(table: hs.PeakTable, index: str, band: str) -> float:
    p = table[index]
    return np.nan if p is None else (p.low.value if band == "low" else p.high.value)


def _seq(peaks: Sequence[Peaks], index: str, band: str) -> List[float]:
    return [p.values[(index, band)] for p in peaks]


def _errors(peaks: Sequence[Peaks], index: str, band: str) -> List[float]:
    return [p.errors[(index, band)] for p in peaks]


def _method(source: Optional[str]) -> str:
    """What the peaks of a rule are (None: exact peaks only)."""
    if source is None:
        return "exact peaks' grid error"
    return ("FMU peaks' fit errors" if source == FMU else "averaging peaks' own errors against the FMU") + \
        " and exact peaks' grid error"


def _spread(errors: Sequence[float]) -> str:
    finite = [e for e in errors if np.isfinite(e)]
    low, high = (min(finite), max(finite)) if finite else (np.inf, np.inf)
    text = pct(low) if np.isclose(low, high, rtol=1e-3) else f"{pct(low)} to {pct(high)}"
    return text + ("" if len(finite) == len(errors) else " (some peaks not fitted: infinite)")


def _trend(peaks: Sequence[Peaks], series: Sequence[Key], claimed: str, method: str,
           extra: Optional[Tuple[Sequence[Peaks], str]] = None) -> Judgement:
    """The shape of each (index, band) peak sequence against the claimed one; ``extra``: the sequences with
    our own grid points too and their names, judged only to say whether they would change the verdict."""
    found = {f"{SHORT[n]} {b}": shape(_seq(peaks, n, b), _errors(peaks, n, b)) for n, b in series}
    text = "; ".join(f"{k} peak {fmt(_seq(peaks, n, b))} ({found[k]})" for k, (n, b) in zip(found, series))
    verdict = v.of_shapes(found.values(), claimed)
    if extra is not None:
        with_ours = v.of_shapes([shape(_seq(extra[0], n, b), _errors(extra[0], n, b)) for n, b in series], claimed)
        text += f" (without our points {extra[1]}; with them: {with_ours})" if with_ours != verdict else \
            f" (without our points {extra[1]}, which change nothing)"
    errors = [e for n, b in series for e in _errors(peaks, n, b)]
    points = [f"point {k + 1}" for k in range(len(peaks))]
    values = tuple(x for n, b in series for x in named(f"{SHORT[n]} {b} peak", _seq(peaks, n, b), points)
                   + named(f"{SHORT[n]} {b} peak's error [%]", [100 * e for e in _errors(peaks, n, b)], points))
    return Judgement(f"{text} [paper: {claimed}]", verdict, f"each peak's own error, {_spread(errors)} ({method})",
                     values)


def _compare(pairs: Sequence[Tuple[str, Peaks, Peaks]], series: Sequence[Key], claimed: Dict[Key, int],
             method: str) -> Judgement:
    """Each pair (label, ours, reference): the ratio of each (index, band) peak against the claimed sign."""
    parts, signs, wanted, errors, values = [], [], [], [], ()
    for n, b in series:
        ratios = [ours.values[(n, b)] / ref.values[(n, b)] for _, ours, ref in pairs]
        values += named(f"{SHORT[n]} {b} peak ratio", ratios, [label for label, *_ in pairs])
        values += named(f"{SHORT[n]} {b} peak ratio's tolerance [%]",
                        [100 * (ours.errors[(n, b)] + ref.errors[(n, b)]) for _, ours, ref in pairs],
                        [label for label, *_ in pairs])
        signs += [decided(ours, ref, (n, b)) for _, ours, ref in pairs]
        errors += [ours.errors[(n, b)] + ref.errors[(n, b)] for _, ours, ref in pairs]
        wanted += [claimed[(n, b)]] * len(ratios)
        parts.append(f"{SHORT[n]} {b} peak ratio " + ", ".join(f"{r:.4f}" for r in ratios)
                     + f" [paper: {'larger' if claimed[(n, b)] > 0 else 'smaller'}]")
    held, against = sum(s == w for s, w in zip(signs, wanted)), sum(s == -w for s, w in zip(signs, wanted))
    text = "; ".join(parts) + f" (against {', '.join(label for label, *_ in pairs)}; {held} of {len(signs)} " \
                              f"decided as claimed, {against} against)"
    values += (("comparisons", len(signs)), ("decided as claimed", held), ("decided against", against))
    return Judgement(text, v.of_signs(signs, wanted), f"the two peaks' errors summed, {_spread(errors)} ({method})",
                     values)


ALL_BANDS = [(n, b) for n in INDICES for b in BANDS]
LOW3 = [(n, "low") for n in INDICES]
HIGH3 = [(n, "high") for n in INDICES]
SDD_WDL = [(n, b) for n in INDICES[1:] for b in BANDS]
SWITCHING_FIGURES = ("Figure 8", "Figure 9", "Figure 10")


def _base(column: ModelColumn, figure: str) -> Suspension:
    return column.baseline.with_(**CAPTIONS[figure].fixed, control=1)


def _values(settings: Settings, figure: str) -> Tuple[float, ...]:
    """The swept values of a switching figure: its caption's, or ours where it lists none (Figure 8)."""
    return CAPTIONS[figure].values or settings.mu_values


def _sa_cases(column: ModelColumn, figure: str, values: Sequence[float]) -> List[Suspension]:
    return [_base(column, figure).with_(**{CAPTIONS[figure].swept: float(x)}) for x in values]


def peak_cases(column: ModelColumn, settings: Settings) -> List[Suspension]:
    """Every switching suspension whose peaks a claim of this column reads (each needs its FMU peak runs)."""
    cases = [s for figure in SWITCHING_FIGURES for s in _sa_cases(column, figure, _values(settings, figure))]
    return list(dict.fromkeys(cases + [column.sa_foib]))


def _switching(d: Data, cases: Sequence[Suspension], source: str) -> Optional[List[Peaks]]:
    """The peaks of switching suspensions from their FMU runs (None when a case was not run)."""
    if any(s not in d.fits for s in cases):
        return None
    return [fitted_peaks(d.fits[s], source) for s in cases]


def _exact_over(d: Data, column: ModelColumn, figure: str, parameter: str, values) -> List[Peaks]:
    base = _base(column, figure)
    return [exact_peaks(base.with_(**{parameter: float(x)}).with_(lambda_min=0.0).passive(), d.tolerances.exact_peak)
            for x in values]


def _passive_at(d: Data, column: ModelColumn, figure: str, lam: float) -> Peaks:
    """The P-FOIB of a figure's caption at inertance ratio ``lam`` (λ 0: the traditional suspension)."""
    return _exact_over(d, column, figure, "lambda_max", [lam])[0]


def _model(judge: Callable[[Data, ModelColumn, str], Optional[Judgement]]) -> Rule:
    """A rule on SA-FOIB peaks: judged on the FMU's peaks; ``rule.averaging`` judges the same on the averaging
    peaks (the evidence column)."""
    def rule(d: Data, c: ModelColumn) -> Optional[Judgement]:
        return judge(d, c, FMU)
    rule.averaging = lambda d, c: judge(d, c, AVERAGING)
    return rule


def averaging_evidence(d: Data, rule: Rule, column: ModelColumn) -> Optional[Judgement]:
    """For a rule on SA-FOIB peaks, the same rule on the averaging peaks; None for every other rule."""
    judge = getattr(rule, "averaging", None)
    return None if judge is None else judge(d, column)


def _fig2_values(d: Data, paper_only: bool) -> List[float]:
    return [x for x in d.settings.lambda_values if not paper_only or paper_uses({"lambda_max": x})]


def _fig2(d: Data, column: ModelColumn, paper_only: bool = True) -> List[Peaks]:
    return _exact_over(d, column, "Figure 2", "lambda_max", _fig2_values(d, paper_only))


def _ours_label(d: Data) -> str:
    return "λ " + ", ".join(f"{x:g}" for x in d.settings.lambda_values if not paper_uses({"lambda_max": x}))


def _fig2_trend(series, claimed) -> Rule:
    def rule(d: Data, c: ModelColumn) -> Judgement:
        extra = (_fig2(d, c, False), _ours_label(d)) if len(_fig2_values(d, False)) > len(_fig2_values(d, True)) \
            else None
        return _trend(_fig2(d, c), series, claimed, _method(None), extra)
    return rule


def _fig3(d: Data, column: ModelColumn) -> List[Peaks]:
    return _exact_over(d, column, "Figure 3", "mu", d.settings.mu_values)


def _sa(d: Data, column: ModelColumn, figure: str, source: str) -> Optional[List[Peaks]]:
    return _switching(d, _sa_cases(column, figure, _values(d.settings, figure)), source)


def _fractional_vs_integer(peaks: Sequence[Peaks], mus: Sequence[float], method: str) -> Judgement:
    """Each fractional order against the last (mu = 2): low peaks larger, high peaks smaller."""
    pairs = [(f"μ {x:g}", t, peaks[-1]) for x, t in zip(mus[:-1], peaks[:-1])]
    return _compare(pairs, ALL_BANDS, {(n, b): (1 if b == "low" else -1) for n, b in ALL_BANDS}, method)


def _fig8_vs_integer(d: Data, c: ModelColumn, source: str) -> Optional[Judgement]:
    peaks = _sa(d, c, "Figure 8", source)
    return None if peaks is None else _fractional_vs_integer(peaks, d.settings.mu_values, _method(source))


def _sa_trend(figure: str, series, claimed) -> Rule:
    """A trend of the SA-FOIB's peaks over a figure's swept values."""
    def judge(d: Data, c: ModelColumn, source: str) -> Optional[Judgement]:
        peaks = _sa(d, c, figure, source)
        return None if peaks is None else _trend(peaks, series, claimed, _method(source))
    return _model(judge)


def _sa_against(figure: str, reference: Callable[[Data, ModelColumn, float], Peaks], series, claimed) -> Rule:
    """The SA-FOIB of a figure's caption values against a reference (exact) per value."""
    def judge(d: Data, c: ModelColumn, source: str) -> Optional[Judgement]:
        values = CAPTIONS[figure].values
        peaks = _sa(d, c, figure, source)
        if peaks is None:
            return None
        label = "λmax" if figure == "Figure 9" else "λmin"
        pairs = [(f"{label} {x:g}", t, reference(d, c, x)) for x, t in zip(values, peaks)]
        return _compare(pairs, series, claimed, _method(source))
    return _model(judge)


def _fig8_like_passive(d: Data, c: ModelColumn, source: str) -> Optional[Judgement]:
    """Figure 8's shapes over μ against Figure 3's (the P-FOIB) for each index and band."""
    sa, pf = _sa(d, c, "Figure 8", source), _fig3(d, c)
    if sa is None:
        return None
    signs, parts = [], []
    for n, b in ALL_BANDS:
        a, p = shape(_seq(sa, n, b), _errors(sa, n, b)), shape(_seq(pf, n, b), _errors(pf, n, b))
        same = v.of_shapes([a], v.trend_of(p)) if p != FLAT else v.UNRESOLVED
        signs.append({v.AGREES: 1, v.UNRESOLVED: 0}.get(same, -1))
        parts.append(f"{SHORT[n]} {b}: SA-FOIB {a}, P-FOIB {p}")
    errors = [e for n, b in ALL_BANDS for e in _errors(sa, n, b)]
    points = [f"point {k + 1}" for k in range(len(sa))]
    values = tuple(x for n, b in ALL_BANDS for x in named(f"SA-FOIB {SHORT[n]} {b} peak's error [%]",
                                                          [100 * e for e in _errors(sa, n, b)], points))
    return Judgement("; ".join(parts) + " [paper: similar]", v.of_signs(signs, [1] * len(signs)),
                     f"each peak's own error, SA-FOIB {_spread(errors)} ({_method(source)})", values)


def _ratios(d: Data, c: ModelColumn, figure: str, source: str,
            reference: Callable[[float], Peaks]) -> Optional[Tuple[np.ndarray, np.ndarray]]:
    """The SA-FOIB's BA high peak over a reference's at each caption value, with each ratio's error."""
    peaks, key = _sa(d, c, figure, source), (INDICES[0], "high")
    if peaks is None:
        return None
    refs = [reference(x) for x in CAPTIONS[figure].values]
    return (np.array([p.values[key] / r.values[key] for p, r in zip(peaks, refs)]),
            np.array([p.errors[key] + r.errors[key] for p, r in zip(peaks, refs)]))


def _fig9_ba_high(d: Data, column: ModelColumn, source: str) -> Optional[Judgement]:
    """SA-FOIB over the P-FOIB of the same λmax: first decidedly larger, last decidedly smaller, no decided rise
    after the largest."""
    found = _ratios(d, column, "Figure 9", source, lambda x: _passive_at(d, column, "Figure 9", x))
    if found is None:
        return None
    ratios, errors = found
    k = int(np.argmax(ratios))
    after = _signs(ratios[k:], errors[k:])
    signs = [v.decide(ratios[0] - 1.0, errors[0]), v.decide(1.0 - ratios[-1], errors[-1]),
             -1 if _any(after, 1) else (1 if ratios.size - k > 1 else 0)]
    values = CAPTIONS["Figure 9"].values
    return Judgement(f"SA-FOIB / P-FOIB BA high-peak ratio at λmax {fmt(values)}: {fmt(ratios)} "
                     "(first larger, last smaller, no rise after the largest)", v.of_signs(signs, [1, 1, 1]),
                     f"the two peaks' errors summed, {_spread(errors)} ({_method(source)})",
                     named("SA-FOIB / P-FOIB BA high-peak ratio", ratios, [f"λmax {x:g}" for x in values])
                     + named("its tolerance [%]", 100 * errors, [f"λmax {x:g}" for x in values]))


def _fig10_ba_high_vs_traditional(d: Data, column: ModelColumn, source: str) -> Optional[Judgement]:
    """BA high peak of the SA-FOIB over the traditional one as λmin grows: rising, and larger at the end."""
    traditional = _passive_at(d, column, "Figure 10", 0.0)
    found = _ratios(d, column, "Figure 10", source, lambda x: traditional)
    if found is None:
        return None
    ratios, errors = found
    values = np.array(CAPTIONS["Figure 10"].values)
    trend = shape(ratios, errors)
    crosses = ratios[0] < 1.0 < ratios[-1] and np.all(np.diff(ratios) > 0)
    crossing = (("λmin where the ratio crosses 1 (linear interpolation)", float(np.interp(1.0, ratios, values))),
                ) if crosses else ()
    cross = f"; it exceeds 1 from λmin {crossing[0][1]:.3g}" if crosses else ""
    verdict = v.combine([v.of_shapes([trend], INC), v.of_signs([v.decide(ratios[-1] - 1.0, errors[-1])], [1])])
    return Judgement(f"SA-FOIB / traditional BA high-peak ratio at λmin {fmt(values)}: {fmt(ratios)} "
                     f"({trend}){cross} [paper: increasing, larger]", verdict,
                     f"the two peaks' errors summed, {_spread(errors)} ({_method(source)})",
                     named("SA-FOIB / traditional BA high-peak ratio", ratios, [f"λmin {x:g}" for x in values])
                     + named("its tolerance [%]", 100 * errors, [f"λmin {x:g}" for x in values]) + crossing)


def _traditional(figure: str) -> Callable[[Data, ModelColumn, float], Peaks]:
    """The traditional suspension of a figure (its P-FOIB at λ 0: no inerter), whatever the swept value."""
    return lambda d, c, x: _passive_at(d, c, figure, 0.0)


def _summary(reference: Callable[[Data, ModelColumn], Peaks], label: str, series) -> Rule:
    """The unoptimised SA-FOIB (λmax 0.1, λmin 0, μ 1.7) against a reference: each peak in ``series`` smaller."""
    def judge(d: Data, c: ModelColumn, source: str) -> Optional[Judgement]:
        peaks = _switching(d, [c.sa_foib], source)
        return None if peaks is None else _compare([(label, peaks[0], reference(d, c))], series,
                                                   {k: -1 for k in series}, _method(source))
    return _model(judge)


CLAIMS = [
    Statement("C01", "Figure 2",
              "with the increase of the inertance-to-mass ratio, the low-frequency resonance peak of the "
              "vehicle body acceleration ... gradually decrease", "trend", _fig2_trend([(INDICES[0], "low")], DEC)),
    Statement("C02", "Figure 2",
              "the low-frequency and high-frequency resonance peaks of the suspension dynamic deflection and "
              "wheel dynamic load gradually decrease", "trend", _fig2_trend(SDD_WDL, DEC)),
    Statement("C03", "Figure 2",
              "the high-frequency resonance peak of the vehicle body acceleration shows a trend of first "
              "decreasing and then increasing", "trend", _fig2_trend([(INDICES[0], "high")], VALLEY)),
    Statement("C04", "Figure 2",
              "they are slightly lower than the traditional passive two-element suspension", "comparison",
              lambda d, c: _compare([(f"λ {x:g}", t, _fig2(d, c)[0]) for x, t in zip(_fig2_values(d, True)[1:],
                                                                                      _fig2(d, c)[1:])],
                                    ALL_BANDS, {k: -1 for k in ALL_BANDS}, _method(None))),
    Statement("C05", "Figure 3",
              "with the increase of the fractional order, the high-frequency resonance peaks of the dynamic "
              "performance indices first decrease and then increase", "trend",
              lambda d, c: _trend(_fig3(d, c), HIGH3, VALLEY, _method(None))),
    Statement("C06", "Figure 3",
              "the corresponding low-frequency resonance peaks gradually decrease", "trend",
              lambda d, c: _trend(_fig3(d, c), LOW3, DEC, _method(None))),
    Statement("C07", "Figure 3; Conclusions (1)",
              "compared with the P-IOIB suspension, the P-FOIB suspension has smaller "
              "high-frequency resonance peak and slightly larger low-frequency resonance peak", "comparison",
              lambda d, c: _fractional_vs_integer(_fig3(d, c), d.settings.mu_values, _method(None))),
    Statement("C09", "Figure 8",
              "as the fractional order increases, the high-frequency resonance peaks of the dynamic "
              "performance indices first decrease and then increase", "trend", _sa_trend("Figure 8", HIGH3, VALLEY)),
    Statement("C10", "Figure 8",
              "while the low-frequency resonance peaks show a decreasing trend", "trend",
              _sa_trend("Figure 8", LOW3, DEC)),
    Statement("C11", "Figure 8",
              "compared with the SA-IOIB suspension, the SA-FOIB suspension obtains smaller high-frequency "
              "resonance peaks and slightly larger low-frequency resonance peaks", "comparison",
              _model(_fig8_vs_integer)),
    Statement("C12", "Figure 8",
              "the changing trend is similar to the passive one", "trend comparison", _model(_fig8_like_passive)),
    Statement("C13", "Figures 9 and 11",
              "with the increase of λmax, the high-frequency resonance peak of the vehicle body "
              "acceleration first decreases and then increases", "trend",
              _sa_trend("Figure 9", [(INDICES[0], "high")], VALLEY)),
    Statement("C14", "Figures 9 and 11",
              "while the corresponding low-frequency resonance peak decreases", "trend",
              _sa_trend("Figure 9", [(INDICES[0], "low")], DEC)),
    Statement("C15", "Figures 9 and 11",
              "the low-frequency and high-frequency resonance peaks of the suspension dynamic "
              "deflection and wheel dynamic load shows a decreasing trend", "trend",
              _sa_trend("Figure 9", SDD_WDL, DEC)),
    Statement("C16", "Figures 9 and 11",
              "compared with the P-FOIB suspension, the low-frequency resonance peaks of the three "
              "dynamic performance indices are larger", "comparison",
              _sa_against("Figure 9", lambda d, c, x: _passive_at(d, c, "Figure 9", x), LOW3, {k: 1 for k in LOW3})),
    Statement("C17", "Figures 9 and 11",
              "while the high-frequency resonance peaks of the suspension dynamic deflection and "
              "wheel dynamic load are smaller", "comparison",
              _sa_against("Figure 9", lambda d, c, x: _passive_at(d, c, "Figure 9", x), HIGH3[1:],
                          {k: -1 for k in HIGH3})),
    Statement("C18", "Figures 9 and 11",
              "the high-frequency resonance peak of the vehicle body acceleration is first larger "
              "and then gradually smaller", "comparison then", _model(_fig9_ba_high)),
    Statement("C19", "Figure 9",
              "compared with the passive traditional two-element suspension (Curve 1), the low-frequency "
              "and high-frequency resonance peaks of the three dynamic performance indices are smaller", "comparison",
              _sa_against("Figure 9", _traditional("Figure 9"), ALL_BANDS, {k: -1 for k in ALL_BANDS})),
    Statement("C20", "Figures 10 and 12",
              "with the increase of λmin, the low-frequency resonance peaks of the three dynamic "
              "performance indices all show a decreasing trend", "trend", _sa_trend("Figure 10", LOW3, DEC)),
    Statement("C21", "Figures 10 and 12",
              "while the corresponding high-frequency resonance peaks gradually increase", "trend",
              _sa_trend("Figure 10", HIGH3, INC)),
    Statement("C22", "Figures 10 and 12",
              "compared with the P-FOIB suspension, the low-frequency resonance peaks of the three "
              "dynamic performance indices are larger, while the high-frequency resonance peaks are smaller",
              "comparison", _sa_against("Figure 10", lambda d, c, x: _passive_at(d, c, "Figure 10", 0.1), ALL_BANDS,
                                        {(n, b): (1 if b == "low" else -1) for n, b in ALL_BANDS})),
    Statement("C23", "Figure 10",
              "compared with the passive traditional two-element suspension (Curve 1), the low-frequency "
              "resonance peak of the vehicle body acceleration, the low-frequency and high-frequency resonance peaks "
              "of the suspension dynamic deflection and wheel dynamic load are smaller", "comparison",
              _sa_against("Figure 10", _traditional("Figure 10"), [(INDICES[0], "low")] + SDD_WDL,
                          {k: -1 for k in ALL_BANDS})),
    Statement("C24", "Figure 10",
              "while the high-frequency resonance peak of the vehicle body acceleration is gradually larger "
              "with the increase of the minimum inertance-to-mass ratio", "comparison then",
              _model(_fig10_ba_high_vs_traditional)),
    Statement("C25", "Harmonic summary; Abstract; Conclusions (2)",
              "the SA-FOIB suspension can further improve the "
              "high-frequency dynamic performance of the P-FOIB suspension, where the high-frequency resonance peaks "
              "of the three dynamic performance indices are smaller", "comparison",
              _summary(lambda d, c: exact_peaks(c.p_foib, d.tolerances.exact_peak), "P-FOIB λ 0.1", HIGH3)),
    Statement("C26", "Harmonic summary",
              "and can also obtain a better dynamic performance than the passive traditional "
              "two-element suspension, where both the low-frequency and high-frequency resonance peaks of the three "
              "dynamic performance indices are smaller", "comparison",
              _summary(lambda d, c: exact_peaks(c.traditional.with_(mu=1.7, lambda_min=0.0).passive(),
                                                d.tolerances.exact_peak), "traditional",
                       ALL_BANDS)),
]
"""The paper's statements of its harmonic resonance peaks, judged by these rules."""
