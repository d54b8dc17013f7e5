"""Harmonic peaks: the trends and comparisons the paper states of its resonance peaks (Figures 2-3, 8-12).

* Trends of harmonic resonance peaks (exact P-FOIB response, averaging SA-FOIB) are classified as
  decreasing, increasing, falls then rises, rises then falls, flat or non-monotone, rises and falls
  (between any two points) within the tolerance of the method counting as none: the exact peaks' grid
  error for a P-FOIB, the averaging method's error against the FMU at the peaks of the claim's figure
  for an SA-FOIB.  A claimed trend agrees when the shape is the claimed one; it is not resolved when the
  shape is the claimed one with some changes within the tolerance (flat, or a valley whose rise is not
  resolved), and differs otherwise.  A comparison between suspensions decides each peak ratio beyond 1 plus or minus the
  sum of the two methods' tolerances.

The tolerance of each method is measured on the run's own data (:func:`exact_peak_tolerance`,
:func:`averaging_tolerances`):

* **Exact peaks** (linear suspensions): the refined resonance peaks of the exact response on the
  report's frequency grid against those on a grid :data:`REFINE` times as fine, largest relative
  difference over the P-FOIB curves of Figures 2-3.
* **Averaging peaks** (switching suspensions): the averaging solution against the FMU's first harmonic
  at the sweep frequencies bracketing each averaging peak, largest relative difference over the
  SA-FOIB curves the FMU swept in each figure (Figures 7-10, default parameters).  A claim about a
  figure uses that figure's value (the method's error grows with the fractional order and the
  inertance, so one figure's worst curve does not set another's); between two averaging peaks, or an
  averaging and an exact peak, a relative difference within it is not resolved.  The same tolerance
  serves the FMU's own peaks in the evidence (:func:`fmu_evidence`): it is the level at which the two
  methods agree.
"""
from __future__ import annotations

from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from ...indices import INDICES
from ...reporting.plots import INDEX_SHORT as SHORT
from .. import harmonic as hs
from ..models import ModelColumn
from ..settings import CAPTIONS, HARMONIC_FREQUENCIES, paper_uses
from . import verdicts as v
from .judgement import Data, Judgement, Rule, Statement, fmt, in_words, pct
from .verdicts import DEC, FLAT, HILL, INC, OTHER, VALLEY

IN_WORDS = in_words(__doc__)
BANDS = ("low", "high")
REFINE = 4
"""How many times finer the check grid of the exact peaks is."""


# --- the methods' tolerances ------------------------------------------------------------------------------
def _peak_values(table: hs.PeakTable) -> np.ndarray:
    return np.array([p.value for n in INDICES if table[n] is not None for p in (table[n].low, table[n].high)])


def exact_peak_tolerance(figures: Sequence[hs.HarmonicFigure]) -> float:
    """Largest relative change of the exact peaks when the frequency grid is refined."""
    fine = np.geomspace(HARMONIC_FREQUENCIES[0], HARMONIC_FREQUENCIES[-1], REFINE * HARMONIC_FREQUENCIES.size)
    worst = 0.0
    for fig in figures:
        for cs in fig.curves:
            coarse, refined = _peak_values(cs.peaks), _peak_values(hs.peaks_of(fine, hs.gains(cs.suspension, fine)))
            worst = max(worst, float(np.max(np.abs(coarse / refined - 1.0))))
    return worst


def averaging_peak_tolerance(curves: Iterable[hs.CurveSet]) -> float:
    """Largest |averaging / FMU - 1| at the two sweep frequencies bracketing each averaging peak."""
    worst = 0.0
    for cs in curves:
        f = cs.fmu.frequency
        averaged = hs.gains(cs.suspension, f)
        for n in INDICES:
            if cs.peaks[n] is None:
                continue
            for peak in (cs.peaks[n].low, cs.peaks[n].high):
                k = int(np.clip(np.searchsorted(f, peak.frequency), 1, f.size - 1))
                fmu = np.abs(cs.fmu.first_harmonic[n][k - 1:k + 1])
                worst = max(worst, float(np.max(np.abs(averaged[n][k - 1:k + 1] / fmu - 1.0))))
    return worst


def averaging_tolerances(harmonic: hs.HarmonicStudies) -> Dict[str, float]:
    """Each figure's averaging tolerance (figure -> :func:`averaging_peak_tolerance` of its FMU-swept curves)."""
    swept = {"Figure 7": [harmonic.averaging.curve], **{fig.figure: fig.curves for fig in harmonic.switching}}
    return {figure: averaging_peak_tolerance(curves) for figure, curves in swept.items()}


# --- classification ------------------------------------------------------------------------------------
def _largest_rise(y: np.ndarray) -> float:
    """The largest increase y[j] - y[i] over i < j (0 for a non-increasing sequence)."""
    return float(np.max(y - np.minimum.accumulate(y))) if y.size else 0.0


def shape(values: Sequence[float], tolerance: float) -> str:
    """Shape of a deterministic sequence, changes of at most ``tolerance`` x max |value| counting as none.

    Decreasing: no rise anywhere beyond the tolerance (and some fall); increasing likewise; falls then
    rises: no rise before the minimum and no fall after it; rises then falls the mirror; flat: neither
    rise nor fall; otherwise non-monotone.  Rises and falls are measured between any two points, so a
    finely sampled trend is not mistaken for a flat one.
    """
    y = np.asarray(values, dtype=float) / np.max(np.abs(values))
    rise, fall = _largest_rise(y), _largest_rise(-y)
    if rise <= tolerance and fall <= tolerance:
        return FLAT
    if rise <= tolerance:
        return DEC
    if fall <= tolerance:
        return INC
    low, high = int(np.argmin(y)), int(np.argmax(y))
    if _largest_rise(y[:low + 1]) <= tolerance and _largest_rise(-y[low:]) <= tolerance:
        return VALLEY
    if _largest_rise(-y[:high + 1]) <= tolerance and _largest_rise(y[high:]) <= tolerance:
        return HILL
    return OTHER


# --- harmonic data access ---------------------------------------------------------------------------------
def _peak(table: hs.PeakTable, index: str, band: str) -> float:
    p = table[index]
    return np.nan if p is None else (p.low.value if band == "low" else p.high.value)


def _seq(tables: Sequence[hs.PeakTable], index: str, band: str) -> List[float]:
    return [_peak(t, index, band) for t in tables]


def _method(exact: bool, figure: str = "") -> str:
    return "exact peaks' grid error" if exact else f"averaging against the FMU at the peaks of {figure}"


def _trend(tables: Sequence[hs.PeakTable], series: Sequence[Tuple[str, str]], claimed: str, tolerance: float,
           method: str, extra: Optional[Tuple[Sequence[hs.PeakTable], str]] = None) -> Judgement:
    """The shape of each (index, band) peak sequence against the claimed one; ``extra``: the sequences with
    our own grid points too and their names, judged only to say whether they would change the verdict."""
    found = {f"{SHORT[n]} {b}": shape(_seq(tables, n, b), tolerance) for n, b in series}
    text = "; ".join(f"{k} peak {fmt(_seq(tables, n, b))} ({found[k]})" for k, (n, b) in zip(found, series))
    verdict = v.of_shapes(found.values(), claimed)
    if extra is not None:
        with_ours = v.of_shapes([shape(_seq(extra[0], n, b), tolerance) for n, b in series], claimed)
        text += f" (without our points {extra[1]}; with them: {with_ours})" if with_ours != verdict else \
            f" (without our points {extra[1]}, which change nothing)"
    return Judgement(f"{text} [paper: {claimed}]", verdict, f"{pct(tolerance)} ({method})")


def _compare(pairs: Sequence[Tuple[str, hs.PeakTable, hs.PeakTable]], series: Sequence[Tuple[str, str]],
             claimed: Dict[Tuple[str, str], int], tolerance: float, method: str) -> Judgement:
    """Each pair (label, ours, reference): the ratio of each (index, band) peak against the claimed sign."""
    parts, signs, wanted = [], [], []
    for n, b in series:
        ratios = [_peak(ours, n, b) / _peak(ref, n, b) for _, ours, ref in pairs]
        signs += [v.decide(r - 1.0, tolerance) for r in ratios]
        wanted += [claimed[(n, b)]] * len(ratios)
        parts.append(f"{SHORT[n]} {b} peak ratio " + ", ".join(f"{r:.4f}" for r in ratios)
                     + f" [paper: {'larger' if claimed[(n, b)] > 0 else 'smaller'}]")
    held, against = sum(s == w for s, w in zip(signs, wanted)), sum(s == -w for s, w in zip(signs, wanted))
    text = "; ".join(parts) + f" (against {', '.join(label for label, *_ in pairs)}; {held} of {len(signs)} " \
                              f"decided as claimed, {against} against)"
    return Judgement(text, v.of_signs(signs, wanted), f"{pct(tolerance)} ({method})")


SUMMARY_FIGURE = "Figure 9"
"""The harmonic summary's unoptimised SA-FOIB (λmax 0.1, λmin 0, μ 1.7) is Figure 9's λmax = 0.1 curve: its
averaging tolerance is that figure's."""
SUMMARY_METHOD = f"averaging ({SUMMARY_FIGURE}) and exact peaks"
ALL_BANDS = [(n, b) for n in INDICES for b in BANDS]
LOW3 = [(n, "low") for n in INDICES]
HIGH3 = [(n, "high") for n in INDICES]
SDD_WDL = [(n, b) for n in INDICES[1:] for b in BANDS]


def _base(column: ModelColumn, figure: str):
    return column.baseline.with_(**CAPTIONS[figure].fixed, control=1)


def _grid(figure: str) -> np.ndarray:
    values = CAPTIONS[figure].values
    return np.linspace(min(values), max(values), 19)


def _sa_over(column, figure: str, values) -> List[hs.PeakTable]:
    return hs.switching_peaks(_base(column, figure), CAPTIONS[figure].swept, values)


def _passive_at(column, figure: str, lam: float) -> hs.PeakTable:
    return hs.passive_peaks(_base(column, figure).with_(lambda_max=lam), "lambda_min", [0.0])[0]


def _fig2_values(d: Data, paper_only: bool) -> List[float]:
    return [x for x in d.settings.lambda_values if not paper_only or paper_uses({"lambda_max": x})]


def _fig2(d: Data, column: ModelColumn, paper_only: bool = True) -> List[hs.PeakTable]:
    return hs.passive_peaks(_base(column, "Figure 2"), "lambda_max", _fig2_values(d, paper_only))


def _ours_label(d: Data) -> str:
    return "λ " + ", ".join(f"{x:g}" for x in d.settings.lambda_values if not paper_uses({"lambda_max": x}))


def _fig2_trend(series, claimed) -> Rule:
    def rule(d: Data, c: ModelColumn) -> Judgement:
        tol = d.tolerances.exact_peak
        extra = (_fig2(d, c, False), _ours_label(d)) if len(_fig2_values(d, False)) > len(_fig2_values(d, True)) \
            else None
        return _trend(_fig2(d, c), series, claimed, tol, _method(True), extra)
    return rule


def _fig3(d: Data, column: ModelColumn) -> List[hs.PeakTable]:
    return hs.passive_peaks(_base(column, "Figure 3"), "mu", d.settings.mu_values)


def _fig8(d: Data, column: ModelColumn) -> List[hs.PeakTable]:
    return _sa_over(column, "Figure 8", d.settings.mu_values)


def _fractional_vs_integer(tables: Sequence[hs.PeakTable], mus: Sequence[float], tolerance: float,
                           method: str) -> Judgement:
    """Each fractional order against the last (mu = 2): low peaks larger, high peaks smaller."""
    pairs = [(f"μ {x:g}", t, tables[-1]) for x, t in zip(mus[:-1], tables[:-1])]
    return _compare(pairs, ALL_BANDS, {(n, b): (1 if b == "low" else -1) for n, b in ALL_BANDS}, tolerance, method)


def _sa_trend(figure: str, series, claimed) -> Rule:
    """A trend of the SA-FOIB's averaging peaks over a figure's parameter; the FMU sweep's peaks of the same
    figure give the evidence (:func:`fmu_evidence`)."""
    def rule(d: Data, c: ModelColumn) -> Judgement:
        values = _grid(figure) if figure != "Figure 8" else d.settings.mu_values
        return _trend(_sa_over(c, figure, values), series, claimed, d.tolerances.averaging(figure),
                      _method(False, figure))
    rule.fmu_trend = (figure, series, claimed)
    return rule


def _sa_against(figure: str, reference: Callable[[ModelColumn, float], hs.PeakTable], series, claimed) -> Rule:
    """The SA-FOIB of a figure's caption values against a reference peak table (exact) per value."""
    def rule(d: Data, c: ModelColumn) -> Judgement:
        values = CAPTIONS[figure].values
        label = "λmax" if figure == "Figure 9" else "λmin"
        pairs = [(f"{label} {x:g}", t, reference(c, x)) for x, t in zip(values, _sa_over(c, figure, values))]
        return _compare(pairs, series, claimed, d.tolerances.peak(False, True, figure=figure),
                        f"averaging ({figure}) and exact peaks")
    return rule


def _fig8_like_passive(d: Data, c: ModelColumn) -> Judgement:
    """Figure 8's shapes over μ against Figure 3's (the P-FOIB) for each index and band."""
    sa, pf = _fig8(d, c), _fig3(d, c)
    tol_sa, tol_p = d.tolerances.averaging("Figure 8"), d.tolerances.exact_peak
    signs, parts = [], []
    for n, b in ALL_BANDS:
        a, p = shape(_seq(sa, n, b), tol_sa), shape(_seq(pf, n, b), tol_p)
        signs.append(1 if a == p else (0 if FLAT in (a, p) else -1))
        parts.append(f"{SHORT[n]} {b}: SA-FOIB {a}, P-FOIB {p}")
    return Judgement("; ".join(parts) + " [paper: similar]", v.of_signs(signs, [1] * len(signs)),
                     f"{pct(tol_sa)} SA-FOIB, {pct(tol_p)} P-FOIB (averaging, exact)")


def _fig9_ba_high(d: Data, column: ModelColumn) -> Judgement:
    grid = _grid("Figure 9")
    tol = d.tolerances.peak(False, True, figure="Figure 9")
    ratios = [_peak(t, INDICES[0], "high") / _peak(_passive_at(column, "Figure 9", x), INDICES[0], "high")
              for x, t in zip(grid, _sa_over(column, "Figure 9", grid))]
    after_peak = np.array(ratios[int(np.argmax(ratios)):])
    signs = [v.decide(ratios[0] - 1.0, tol), v.decide(1.0 - ratios[-1], tol),
             -1 if _largest_rise(after_peak) > tol else (1 if after_peak.size > 1 else 0)]
    return Judgement(f"SA-FOIB / P-FOIB BA high-peak ratio over λmax {grid[0]:g}-{grid[-1]:g}: {fmt(ratios)} "
                     "(first larger, last smaller, no rise after the largest)", v.of_signs(signs, [1, 1, 1]),
                     f"{pct(tol)} (averaging (Figure 9) and exact peaks)")


def _fig10_ba_high_vs_traditional(d: Data, column: ModelColumn) -> Judgement:
    """BA high peak of the SA-FOIB over the traditional one as λmin grows: rising, and larger at the end."""
    grid = _grid("Figure 10")
    tol = d.tolerances.peak(False, True, figure="Figure 10")
    trad = _peak(_passive_at(column, "Figure 10", 0.0), INDICES[0], "high")
    ratios = np.array([_peak(t, INDICES[0], "high") / trad for t in _sa_over(column, "Figure 10", grid)])
    found = shape(ratios, tol)
    above = np.nonzero(ratios > 1.0)[0]
    cross = (f"; it exceeds 1 from λmin {np.interp(1.0, ratios, grid):.3g}" if above.size and above[0] > 0
             and np.all(np.diff(ratios) > 0) else "")
    verdict = v.combine([v.of_shapes([found], INC), v.of_signs([v.decide(ratios[-1] - 1.0, tol)], [1])])
    return Judgement(f"SA-FOIB / traditional BA high-peak ratio over λmin {grid[0]:g}-{grid[-1]:g}: {fmt(ratios)} "
                     f"({found}){cross} [paper: increasing, larger]", verdict,
                     f"{pct(tol)} (averaging (Figure 10) and exact peaks)")


def _traditional(figure: str) -> Callable[[ModelColumn, float], hs.PeakTable]:
    """The traditional suspension of a figure (its P-FOIB at λ 0: no inerter), whatever the swept value."""
    return lambda c, x: _passive_at(c, figure, 0.0)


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
                                    ALL_BANDS, {k: -1 for k in ALL_BANDS}, 2 * d.tolerances.exact_peak, _method(True))),
    Statement("C05", "Figure 3",
              "with the increase of the fractional order, the high-frequency resonance peaks of the dynamic "
              "performance indices first decrease and then increase", "trend",
              lambda d, c: _trend(_fig3(d, c), HIGH3, VALLEY, d.tolerances.exact_peak, _method(True))),
    Statement("C06", "Figure 3",
              "the corresponding low-frequency resonance peaks gradually decrease", "trend",
              lambda d, c: _trend(_fig3(d, c), LOW3, DEC, d.tolerances.exact_peak, _method(True))),
    Statement("C07", "Figure 3; Conclusions (1)",
              "compared with the P-IOIB suspension, the P-FOIB suspension has smaller "
              "high-frequency resonance peak and slightly larger low-frequency resonance peak", "comparison",
              lambda d, c: _fractional_vs_integer(_fig3(d, c), d.settings.mu_values, 2 * d.tolerances.exact_peak,
                                                  _method(True))),
    Statement("C09", "Figure 8",
              "as the fractional order increases, the high-frequency resonance peaks of the dynamic "
              "performance indices first decrease and then increase", "trend", _sa_trend("Figure 8", HIGH3, VALLEY)),
    Statement("C10", "Figure 8",
              "while the low-frequency resonance peaks show a decreasing trend", "trend",
              _sa_trend("Figure 8", LOW3, DEC)),
    Statement("C11", "Figure 8",
              "compared with the SA-IOIB suspension, the SA-FOIB suspension obtains smaller high-frequency "
              "resonance peaks and slightly larger low-frequency resonance peaks", "comparison",
              lambda d, c: _fractional_vs_integer(_fig8(d, c), d.settings.mu_values,
                                                  2 * d.tolerances.averaging("Figure 8"),
                                                  _method(False, "Figure 8"))),
    Statement("C12", "Figure 8",
              "the changing trend is similar to the passive one", "trend comparison", _fig8_like_passive),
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
              _sa_against("Figure 9", lambda c, x: _passive_at(c, "Figure 9", x), LOW3, {k: 1 for k in LOW3})),
    Statement("C17", "Figures 9 and 11",
              "while the high-frequency resonance peaks of the suspension dynamic deflection and "
              "wheel dynamic load are smaller", "comparison",
              _sa_against("Figure 9", lambda c, x: _passive_at(c, "Figure 9", x), HIGH3[1:], {k: -1 for k in HIGH3})),
    Statement("C18", "Figures 9 and 11",
              "the high-frequency resonance peak of the vehicle body acceleration is first larger "
              "and then gradually smaller", "comparison then", _fig9_ba_high),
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
              "comparison", _sa_against("Figure 10", lambda c, x: _passive_at(c, "Figure 10", 0.1), ALL_BANDS,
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
              _fig10_ba_high_vs_traditional),
    Statement("C25", "Harmonic summary; Abstract; Conclusions (2)",
              "the SA-FOIB suspension can further improve the "
              "high-frequency dynamic performance of the P-FOIB suspension, where the high-frequency resonance peaks "
              "of the three dynamic performance indices are smaller", "comparison",
              lambda d, c: _compare([("P-FOIB λ 0.1", hs.switching_peaks(c.sa_foib, "mu", [1.7])[0],
                                      hs.passive_peaks(c.sa_foib, "mu", [1.7])[0])], HIGH3, {k: -1 for k in HIGH3},
                                    d.tolerances.peak(False, True, figure=SUMMARY_FIGURE), SUMMARY_METHOD)),
    Statement("C26", "Harmonic summary",
              "and can also obtain a better dynamic performance than the passive traditional "
              "two-element suspension, where both the low-frequency and high-frequency resonance peaks of the three "
              "dynamic performance indices are smaller", "comparison",
              lambda d, c: _compare([("traditional", hs.switching_peaks(c.sa_foib, "mu", [1.7])[0],
                                      hs.passive_peaks(c.traditional.with_(mu=1.7), "mu", [1.7])[0])], ALL_BANDS,
                                    {k: -1 for k in ALL_BANDS}, d.tolerances.peak(False, True, figure=SUMMARY_FIGURE),
                                    SUMMARY_METHOD)),
]
"""The paper's statements of its harmonic resonance peaks, judged by these rules."""


def fmu_trend(d: Data, figure: str, series, claimed: str) -> Tuple[str, str]:
    """The trend rule on the FMU sweep's peaks of a figure's caption values."""
    fig = next(f for f in d.harmonic.switching if f.figure == figure)
    tables = [c.fmu_peaks for c in fig.curves]
    if any(t[n] is None for t in tables for n, _ in series):
        return "FMU sweep too coarse for two peaks", v.NOT_REPRODUCIBLE
    j = _trend(tables, series, claimed, d.tolerances.averaging(figure), _method(False, figure))
    return j.text, j.verdict


def fmu_evidence(d: Data, rule: Rule) -> Optional[Tuple[str, str]]:
    """For a trend of the SA-FOIB's averaging peaks, the same trend rule on the FMU sweep's peaks (text,
    verdict); None for every other rule."""
    trend = getattr(rule, "fmu_trend", None)
    return None if trend is None else fmu_trend(d, *trend)
