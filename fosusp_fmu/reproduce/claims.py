"""The paper's claims about its figures, tables and conclusions, each judged by a rule on our data.

Every claim is quoted briefly with its place in the paper.  Its verdict is computed, never typed: a rule
reads the study data of one model column and returns what our data show (a short text with the numbers),
the tolerance it applied and a verdict (:mod:`.verdicts`: every comparison decided as claimed, decided
against or not resolved).  Every tolerance is measured on the run's own data (:mod:`.tolerances`).  The
rules:

* Trends of harmonic resonance peaks (exact P-FOIB response, averaging SA-FOIB) are classified as
  decreasing, increasing, falls then rises, rises then falls, flat or non-monotone, rises and falls
  (between any two points) within the tolerance of the method counting as none: the exact peaks' grid
  error for a P-FOIB, the averaging method's error against the FMU at the peaks for an SA-FOIB.  A
  claimed trend agrees when the shape is the claimed one; it is not resolved when the shape is the
  claimed one with some changes within the tolerance (flat, or a valley whose rise is not resolved), and
  differs otherwise.  A comparison between suspensions decides each peak ratio beyond 1 plus or minus the
  sum of the two methods' tolerances.
* Random-road comparisons are paired (common random numbers): two runs on the same road realisation
  differ when the paired interval of their batch mean squares excludes zero; two linear suspensions are
  compared by their exact RMS.  A sweep is a valley (hill) when its minimum (maximum) is interior and
  both ends are decidedly above (below) it, decreasing (increasing) when its last value is decidedly below
  (above) its first and no step is decided the other way, undecided when no difference along it is
  decided.  A minimum is near the paper's fractional order when it lies inside the sweep and a sweep
  value within the stated distance of the paper's order is not decidedly above it.
* Percentages the paper prints are compared with ours as numbers: ours carries its paired interval (a
  single value for exact ones), and the paper's lies within it when the distance is at most the
  interval's half-width plus half the paper's last printed digit.  A change of the claimed sign but
  another size agrees in direction, not in size.  Absolute RMS values agree within the same tolerance.
* Claims about the paper's optimised SA-FOIB are judged on the paper's design (c = 1408.8 N s/m,
  λmax = 0.0407, λmin = 0.0123, μ = 1.79) run in our model; our GA optimum, found under our reading of the
  objective, has its own rows, labelled as ours.
* The PSD claim compares band powers beyond 1 plus or minus the PSD tolerance (the Welch estimate's error
  against the exact band power of the linear suspensions).
* The averaging claim agrees when the averaging first harmonic is within the averaging tolerance of the
  FMU's at every sweep frequency.
* Grid points the paper does not use (a ratio beyond the largest of its captions, a valve that no longer
  switches) are ours: a verdict is judged without them, and the text says when they would change it.
* Every verdict is judged again over the family of matched parameter sets and on a second road
  realisation; where it changes, the table says on what it depends.
"""
from __future__ import annotations

from dataclasses import astuple, dataclass, fields
from typing import Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..design_problem import PAPER_OPTIMUM
from ..indices import INDICES
from ..optimisation_report import PAPER_TABLE_4
from ..plots import INDEX_SHORT as SHORT
from . import harmonic as hs
from . import verdicts as v
from .design import OTHER_THREE, OUR_OPTIMUM, PAPER_DESIGN, DesignStudy, batch_objective
from .models import ModelColumn
from .random_road import RandomRoadStudy, exact_rms
from .runs import RoadRun
from .settings import CAPTIONS, Settings, paper_uses
from .tolerances import PAPER_PERCENT, Tolerances, band_power, paper_rounding
from .uncertainty import Interval, paired_difference

VERDICTS = v.VERDICTS
DEC, INC, VALLEY, HILL, FLAT, OTHER, UNDECIDED = v.DEC, v.INC, v.VALLEY, v.HILL, v.FLAT, v.OTHER, v.UNDECIDED
AVERAGING_TOLERANCE = 0.05
"""Largest relative difference of averaging from the FMU first harmonic for the averaging claim (5 %):
the claim is about the method's use, so its criterion is a stated engineering one."""
NEAR = 0.1
"""Distance in μ within which a sweep value counts as near the paper's fractional order."""
PAPER_MINIMA = {"body_acceleration": 1.2, "suspension_deflection": 1.9, "wheel_dynamic_load": 1.9}
"""The fractional orders at which the paper's Figure 13 has its RMS minima, as its text states."""
PAPER_GA_GENERATIONS = 18
"""The generation at which the paper says its GA converged."""
LOW_BAND = (0.1, 1.0)
HIGH_BAND = (1.0, 25.0)
"""Frequency bands [Hz] of the PSD claim: the paper's 'below 1 Hz' and the rest of our PSD range."""
PSD_BANDS = (LOW_BAND, HIGH_BAND)
BANDS = ("low", "high")
PAPERS_DESIGN_TEXT = "the paper's design (" + ", ".join(f"{k} {x:g}" for k, x in PAPER_OPTIMUM.items()) + ")"
OURS_TEXT = "our GA optimum (under our objective)"


@dataclass(frozen=True)
class Judgement:
    """What one rule finds in one column: the text with the numbers, the verdict, the tolerance applied."""

    text: str
    verdict: str
    tolerance: str


@dataclass(frozen=True)
class Claim:
    """One row of the claims table (``*_matched``: the same rule on the matched parameter column)."""

    id: str
    paper_place: str
    paper_claim: str
    our_result: str
    verdict: str
    evidence: str
    our_result_matched: str
    verdict_matched: str
    rule: str
    tolerance: str
    comparator: str
    holds_across_matched_family: str
    holds_on_second_road: str

    def row(self) -> Tuple[str, ...]:
        return astuple(self)

    @property
    def ours(self) -> bool:
        """A row about our own GA optimum, not a statement of the paper."""
        return self.id.startswith("O")


COLUMNS = tuple(f.name for f in fields(Claim))
"""The columns of claims.csv and of the report's claims table."""


@dataclass(frozen=True)
class Data:
    """What the rules read: settings, the harmonic studies, the measured tolerances and the road and design
    studies of every column by name (the two primary columns and their robustness variants)."""

    settings: Settings
    harmonic: hs.HarmonicStudies
    road: Dict[str, RandomRoadStudy]
    design: Dict[str, DesignStudy]
    tolerances: Tolerances


Rule = Callable[[Data, ModelColumn], Optional[Judgement]]
"""A rule: a judgement of one column, or None where the column lacks the data (a variant without GA)."""


def _pct(x: float) -> str:
    return f"{100 * x:.3g} %"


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


def road_shape(runs: Sequence[RoadRun], index: str) -> str:
    """Shape of an RMS sequence over a sweep on one road, decided by paired intervals.

    Valley (hill): the grid minimum (maximum) is interior and both ends are decidedly above (below) it.
    Decreasing (increasing): the last is decidedly below (above) the first and no step is decided the
    other way.  Undecided: no difference along the sweep is decided.  Otherwise non-monotone.
    """
    ms = [r.record.mean_squares[index] for r in runs]
    value = [float(np.mean(m)) for m in ms]

    def sign(a: int, b: int) -> int:
        return paired_difference(ms[a], ms[b]).sign()

    low, high, last = int(np.argmin(value)), int(np.argmax(value)), len(runs) - 1
    steps = [sign(k + 1, k) for k in range(last)]
    if 0 < low < last and sign(0, low) > 0 and sign(last, low) > 0:
        return VALLEY
    if 0 < high < last and sign(0, high) < 0 and sign(last, high) < 0:
        return HILL
    overall = sign(last, 0)
    if overall < 0 and max(steps) <= 0:
        return DEC
    if overall > 0 and min(steps) >= 0:
        return INC
    if overall == 0 and not any(steps):
        return UNDECIDED
    return OTHER


# --- harmonic data access ---------------------------------------------------------------------------------
def _peak(table: hs.PeakTable, index: str, band: str) -> float:
    p = table[index]
    return np.nan if p is None else (p.low.value if band == "low" else p.high.value)


def _seq(tables: Sequence[hs.PeakTable], index: str, band: str) -> List[float]:
    return [_peak(t, index, band) for t in tables]


def _fmt(values: Sequence[float]) -> str:
    return " → ".join(f"{x:.4g}" for x in values)


def _method(exact: bool) -> str:
    return "exact peaks' grid error" if exact else "averaging against the FMU at the peaks"


def _trend(tables: Sequence[hs.PeakTable], series: Sequence[Tuple[str, str]], claimed: str, tolerance: float,
           method: str, extra: Optional[Tuple[Sequence[hs.PeakTable], str]] = None) -> Judgement:
    """The shape of each (index, band) peak sequence against the claimed one; ``extra``: the sequences with
    our own grid points too and their names, judged only to say whether they would change the verdict."""
    found = {f"{SHORT[n]} {b}": shape(_seq(tables, n, b), tolerance) for n, b in series}
    text = "; ".join(f"{k} peak {_fmt(_seq(tables, n, b))} ({found[k]})" for k, (n, b) in zip(found, series))
    verdict = v.of_shapes(found.values(), claimed)
    if extra is not None:
        with_ours = v.of_shapes([shape(_seq(extra[0], n, b), tolerance) for n, b in series], claimed)
        text += f" (without our points {extra[1]}; with them: {with_ours})" if with_ours != verdict else \
            f" (without our points {extra[1]}, which change nothing)"
    return Judgement(f"{text} [paper: {claimed}]", verdict, f"{_pct(tolerance)} ({method})")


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
    return Judgement(text, v.of_signs(signs, wanted), f"{_pct(tolerance)} ({method})")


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
    def rule(d: Data, c: ModelColumn) -> Judgement:
        values = _grid(figure) if figure != "Figure 8" else d.settings.mu_values
        return _trend(_sa_over(c, figure, values), series, claimed, d.tolerances.averaging_peak, _method(False))
    return rule


def _sa_against(figure: str, reference: Callable[[ModelColumn, float], hs.PeakTable], series, claimed) -> Rule:
    """The SA-FOIB of a figure's caption values against a reference peak table (exact) per value."""
    def rule(d: Data, c: ModelColumn) -> Judgement:
        values = CAPTIONS[figure].values
        label = "λmax" if figure == "Figure 9" else "λmin"
        pairs = [(f"{label} {x:g}", t, reference(c, x)) for x, t in zip(values, _sa_over(c, figure, values))]
        return _compare(pairs, series, claimed, d.tolerances.peak(False, True), "averaging and exact peaks")
    return rule


def _fig8_like_passive(d: Data, c: ModelColumn) -> Judgement:
    """Figure 8's shapes over μ against Figure 3's (the P-FOIB) for each index and band."""
    sa, pf = _fig8(d, c), _fig3(d, c)
    tol_sa, tol_p = d.tolerances.averaging_peak, d.tolerances.exact_peak
    signs, parts = [], []
    for n, b in ALL_BANDS:
        a, p = shape(_seq(sa, n, b), tol_sa), shape(_seq(pf, n, b), tol_p)
        signs.append(1 if a == p else (0 if FLAT in (a, p) else -1))
        parts.append(f"{SHORT[n]} {b}: SA-FOIB {a}, P-FOIB {p}")
    return Judgement("; ".join(parts) + " [paper: similar]", v.of_signs(signs, [1] * len(signs)),
                     f"{_pct(tol_sa)} SA-FOIB, {_pct(tol_p)} P-FOIB (averaging, exact)")


def _fig9_ba_high(d: Data, column: ModelColumn) -> Judgement:
    grid = _grid("Figure 9")
    tol = d.tolerances.peak(False, True)
    ratios = [_peak(t, INDICES[0], "high") / _peak(_passive_at(column, "Figure 9", x), INDICES[0], "high")
              for x, t in zip(grid, _sa_over(column, "Figure 9", grid))]
    after_peak = np.array(ratios[int(np.argmax(ratios)):])
    signs = [v.decide(ratios[0] - 1.0, tol), v.decide(1.0 - ratios[-1], tol),
             -1 if _largest_rise(after_peak) > tol else (1 if after_peak.size > 1 else 0)]
    return Judgement(f"SA-FOIB / P-FOIB BA high-peak ratio over λmax {grid[0]:g}-{grid[-1]:g}: {_fmt(ratios)} "
                     "(first larger, last smaller, no rise after the largest)", v.of_signs(signs, [1, 1, 1]),
                     f"{_pct(tol)} (averaging and exact peaks)")


def _fig10_ba_high_vs_traditional(d: Data, column: ModelColumn) -> Judgement:
    """BA high peak of the SA-FOIB over the traditional one as λmin grows: rising, and larger at the end."""
    grid = _grid("Figure 10")
    tol = d.tolerances.peak(False, True)
    trad = _peak(_passive_at(column, "Figure 10", 0.0), INDICES[0], "high")
    ratios = np.array([_peak(t, INDICES[0], "high") / trad for t in _sa_over(column, "Figure 10", grid)])
    found = shape(ratios, tol)
    above = np.nonzero(ratios > 1.0)[0]
    cross = (f"; it exceeds 1 from λmin {np.interp(1.0, ratios, grid):.3g}" if above.size and above[0] > 0
             and np.all(np.diff(ratios) > 0) else "")
    verdict = v.combine([v.of_shapes([found], INC), v.of_signs([v.decide(ratios[-1] - 1.0, tol)], [1])])
    return Judgement(f"SA-FOIB / traditional BA high-peak ratio over λmin {grid[0]:g}-{grid[-1]:g}: {_fmt(ratios)} "
                     f"({found}){cross} [paper: increasing, larger]", verdict, f"{_pct(tol)} (averaging and exact peaks)")


def _averaging(d: Data, column: ModelColumn) -> Optional[Judgement]:
    if column.name not in ("defaults", "matched"):
        return None
    tolerance = f"{_pct(AVERAGING_TOLERANCE)} (stated criterion)"
    if column.name != "defaults":
        return Judgement("not run (FMU sweeps in the defaults column only)", v.NOT_REPRODUCIBLE, tolerance)
    worst = d.harmonic.averaging.max_difference
    text = "largest |averaging / FMU - 1|: " + ", ".join(
        f"{SHORT[n]} {100 * worst[n]:.2f} % at {d.harmonic.averaging.at_frequency[n]:.3g} Hz" for n in INDICES)
    return Judgement(text, v.AGREES if max(worst.values()) <= AVERAGING_TOLERANCE else v.DIFFERS, tolerance)


def _h_rules() -> List[Tuple[str, str, str, Rule]]:
    trad = lambda figure: (lambda c, x: _passive_at(c, figure, 0.0))  # noqa: E731
    return [
        ("Figure 2", "with the increase of the inertance-to-mass ratio, the low-frequency resonance peak of the "
         "vehicle body acceleration ... gradually decrease", "trend", _fig2_trend([(INDICES[0], "low")], DEC)),
        ("Figure 2", "the low-frequency and high-frequency resonance peaks of the suspension dynamic deflection and "
         "wheel dynamic load gradually decrease", "trend", _fig2_trend(SDD_WDL, DEC)),
        ("Figure 2", "the high-frequency resonance peak of the vehicle body acceleration shows a trend of first "
         "decreasing and then increasing", "trend", _fig2_trend([(INDICES[0], "high")], VALLEY)),
        ("Figure 2", "they are slightly lower than the traditional passive two-element suspension", "comparison",
         lambda d, c: _compare([(f"λ {x:g}", t, _fig2(d, c)[0]) for x, t in zip(_fig2_values(d, True)[1:],
                                                                                 _fig2(d, c)[1:])],
                               ALL_BANDS, {k: -1 for k in ALL_BANDS}, 2 * d.tolerances.exact_peak, _method(True))),
        ("Figure 3", "with the increase of the fractional order, the high-frequency resonance peaks of the dynamic "
         "performance indices first decrease and then increase", "trend",
         lambda d, c: _trend(_fig3(d, c), HIGH3, VALLEY, d.tolerances.exact_peak, _method(True))),
        ("Figure 3", "the corresponding low-frequency resonance peaks gradually decrease", "trend",
         lambda d, c: _trend(_fig3(d, c), LOW3, DEC, d.tolerances.exact_peak, _method(True))),
        ("Figure 3; Conclusions (1)", "compared with the P-IOIB suspension, the P-FOIB suspension has smaller "
         "high-frequency resonance peak and slightly larger low-frequency resonance peak", "comparison",
         lambda d, c: _fractional_vs_integer(_fig3(d, c), d.settings.mu_values, 2 * d.tolerances.exact_peak,
                                             _method(True))),
        ("Figure 7; Conclusions (1)", "the analytical solution is consistent with the numerical solution, which "
         "verifies the effectiveness of the averaging method", "averaging", _averaging),
        ("Figure 8", "as the fractional order increases, the high-frequency resonance peaks of the dynamic "
         "performance indices first decrease and then increase", "trend", _sa_trend("Figure 8", HIGH3, VALLEY)),
        ("Figure 8", "while the low-frequency resonance peaks show a decreasing trend", "trend",
         _sa_trend("Figure 8", LOW3, DEC)),
        ("Figure 8", "compared with the SA-IOIB suspension, the SA-FOIB suspension obtains smaller high-frequency "
         "resonance peaks and slightly larger low-frequency resonance peaks", "comparison",
         lambda d, c: _fractional_vs_integer(_fig8(d, c), d.settings.mu_values, 2 * d.tolerances.averaging_peak,
                                             _method(False))),
        ("Figure 8", "the changing trend is similar to the passive one", "trend comparison", _fig8_like_passive),
        ("Figures 9 and 11", "with the increase of λmax, the high-frequency resonance peak of the vehicle body "
         "acceleration first decreases and then increases", "trend",
         _sa_trend("Figure 9", [(INDICES[0], "high")], VALLEY)),
        ("Figures 9 and 11", "while the corresponding low-frequency resonance peak decreases", "trend",
         _sa_trend("Figure 9", [(INDICES[0], "low")], DEC)),
        ("Figures 9 and 11", "the low-frequency and high-frequency resonance peaks of the suspension dynamic "
         "deflection and wheel dynamic load shows a decreasing trend", "trend", _sa_trend("Figure 9", SDD_WDL, DEC)),
        ("Figures 9 and 11", "compared with the P-FOIB suspension, the low-frequency resonance peaks of the three "
         "dynamic performance indices are larger", "comparison",
         _sa_against("Figure 9", lambda c, x: _passive_at(c, "Figure 9", x), LOW3, {k: 1 for k in LOW3})),
        ("Figures 9 and 11", "while the high-frequency resonance peaks of the suspension dynamic deflection and "
         "wheel dynamic load are smaller", "comparison",
         _sa_against("Figure 9", lambda c, x: _passive_at(c, "Figure 9", x), HIGH3[1:], {k: -1 for k in HIGH3})),
        ("Figures 9 and 11", "the high-frequency resonance peak of the vehicle body acceleration is first larger "
         "and then gradually smaller", "comparison then", _fig9_ba_high),
        ("Figure 9", "compared with the passive traditional two-element suspension (Curve 1), the low-frequency "
         "and high-frequency resonance peaks of the three dynamic performance indices are smaller", "comparison",
         _sa_against("Figure 9", trad("Figure 9"), ALL_BANDS, {k: -1 for k in ALL_BANDS})),
        ("Figures 10 and 12", "with the increase of λmin, the low-frequency resonance peaks of the three dynamic "
         "performance indices all show a decreasing trend", "trend", _sa_trend("Figure 10", LOW3, DEC)),
        ("Figures 10 and 12", "while the corresponding high-frequency resonance peaks gradually increase", "trend",
         _sa_trend("Figure 10", HIGH3, INC)),
        ("Figures 10 and 12", "compared with the P-FOIB suspension, the low-frequency resonance peaks of the three "
         "dynamic performance indices are larger, while the high-frequency resonance peaks are smaller",
         "comparison", _sa_against("Figure 10", lambda c, x: _passive_at(c, "Figure 10", 0.1), ALL_BANDS,
                                   {(n, b): (1 if b == "low" else -1) for n, b in ALL_BANDS})),
        ("Figure 10", "compared with the passive traditional two-element suspension (Curve 1), the low-frequency "
         "resonance peak of the vehicle body acceleration, the low-frequency and high-frequency resonance peaks "
         "of the suspension dynamic deflection and wheel dynamic load are smaller", "comparison",
         _sa_against("Figure 10", trad("Figure 10"), [(INDICES[0], "low")] + SDD_WDL, {k: -1 for k in ALL_BANDS})),
        ("Figure 10", "while the high-frequency resonance peak of the vehicle body acceleration is gradually larger "
         "with the increase of the minimum inertance-to-mass ratio", "comparison then",
         _fig10_ba_high_vs_traditional),
        ("Harmonic summary; Abstract; Conclusions (2)", "the SA-FOIB suspension can further improve the "
         "high-frequency dynamic performance of the P-FOIB suspension, where the high-frequency resonance peaks "
         "of the three dynamic performance indices are smaller", "comparison",
         lambda d, c: _compare([("P-FOIB λ 0.1", hs.switching_peaks(c.sa_foib, "mu", [1.7])[0],
                                 hs.passive_peaks(c.sa_foib, "mu", [1.7])[0])], HIGH3, {k: -1 for k in HIGH3},
                               d.tolerances.peak(False, True), "averaging and exact peaks")),
        ("Harmonic summary", "and can also obtain a better dynamic performance than the passive traditional "
         "two-element suspension, where both the low-frequency and high-frequency resonance peaks of the three "
         "dynamic performance indices are smaller", "comparison",
         lambda d, c: _compare([("traditional", hs.switching_peaks(c.sa_foib, "mu", [1.7])[0],
                                 hs.passive_peaks(c.traditional.with_(mu=1.7), "mu", [1.7])[0])], ALL_BANDS,
                               {k: -1 for k in ALL_BANDS}, d.tolerances.peak(False, True),
                               "averaging and exact peaks")),
    ]


# --- random road ----------------------------------------------------------------------------------------
PAIRED_TEXT = "paired interval on common random numbers"


def _paper_points(sweep) -> List[int]:
    return [k for k, s in enumerate(sweep.suspensions) if paper_uses(s.as_dict())]


def _road_trend(figure: str, series: Sequence[str], claimed: str) -> Rule:
    def rule(d: Data, column: ModelColumn) -> Judgement:
        sweep = d.road[column.name].sweeps[figure]
        keep = _paper_points(sweep)
        runs = [sweep.runs[k] for k in keep]
        found = {SHORT[n]: road_shape(runs, n) for n in series}
        text = "; ".join(f"{SHORT[n]} RMS " + _fmt([r.record.rms(n).value for r in runs]) + f" ({found[SHORT[n]]})"
                         for n in series)
        verdict = v.of_shapes(found.values(), claimed)
        text = f"over {sweep.parameter} {_fmt([sweep.values[k] for k in keep])}: {text} [paper: {claimed}]"
        if len(keep) < len(sweep.runs):
            ours = ", ".join(f"{sweep.values[k]:g}" for k in range(len(sweep.runs)) if k not in keep)
            with_ours = v.of_shapes([road_shape(sweep.runs, n) for n in series], claimed)
            text += (f" (without our points {sweep.parameter} {ours}"
                     + (f"; with them: {with_ours})" if with_ours != verdict else ", which change nothing)"))
        return Judgement(text, verdict, PAIRED_TEXT)
    return rule


def _road_minimum(series: Sequence[str]) -> Rule:
    def rule(d: Data, column: ModelColumn) -> Judgement:
        sweep = d.road[column.name].sweeps["Figure 13"]
        signs, parts = [], []
        for n in series:
            ms = [r.record.mean_squares[n] for r in sweep.runs]
            k = int(np.argmin([np.mean(m) for m in ms]))
            tied = [x for x, m in zip(sweep.values, ms) if paired_difference(m, ms[k]).sign() <= 0]
            near = any(abs(x - PAPER_MINIMA[n]) <= NEAR + 1e-9 for x in tied)
            signs.append(1 if 0 < k < len(ms) - 1 and near else -1)
            parts.append(f"{SHORT[n]} minimum at μ {sweep.values[k]:g} (not decidedly above it: μ {_fmt(tied)})")
        return Judgement("; ".join(parts), v.of_signs(signs, [1] * len(signs)), f"{PAIRED_TEXT}; near: ± {NEAR:g} in μ")
    return rule


def _versus_passive(d: Data, column: ModelColumn) -> Judgement:
    """Every switching SA-FOIB of Figures 14-15 the paper uses against the P-FOIB with its b_max, paired on the
    same road: BA above, SDD and WDL below."""
    claimed = {"body_acceleration": 1, "suspension_deflection": -1, "wheel_dynamic_load": -1}
    pairs, ours = {}, []
    for figure in ("Figure 14", "Figure 15"):
        sweep = d.road[column.name].sweeps[figure]
        for s, run, passive in zip(sweep.suspensions, sweep.runs, sweep.passive_runs):
            if s.is_linear:
                continue  # λmin = λmax: it is the P-FOIB itself
            if not paper_uses(s.as_dict()):
                ours.append(s)
                continue
            pairs.setdefault(s, (run, passive))
    signs = {n: [run.record.above(passive.record, n).sign() for run, passive in pairs.values()] for n in INDICES}
    parts = [v.of_signs(signs[n], [claimed[n]] * len(signs[n])) for n in INDICES]
    text = "; ".join(f"{SHORT[n]}: {sum(x == claimed[n] for x in signs[n])} of {len(signs[n])} SA-FOIB decidedly "
                     f"{'above' if claimed[n] > 0 else 'below'} the P-FOIB with their b_max, "
                     f"{sum(x == -claimed[n] for x in signs[n])} decidedly the other way" for n in INDICES)
    if ours:
        text += " (without our points λmax " + ", ".join(f"{s.lambda_max:g}" for s in ours) + ")"
    return Judgement(text, v.combine(parts), PAIRED_TEXT)


# --- Table 4 -------------------------------------------------------------------------------------------
def _change(study: DesignStudy, a: str, b: str, index: str) -> Tuple[Interval, str]:
    """Relative change [-] of a's RMS against b's: exact when both are linear, else the paired interval."""
    sa, sb = study.suspensions[a], study.suspensions[b]
    if sa.is_linear and sb.is_linear:
        x = getattr(exact_rms(sa, study.validation_road), index) / getattr(exact_rms(sb, study.validation_road),
                                                                            index) - 1.0
        return Interval(x, x, x), "exact"
    return study.runs[a].record.change(study.runs[b].record, index), "paired"


def _paper_change(a: str, b: str, index: str) -> float:
    """The paper's percentage change of a's RMS against b's, recomputed from its Table 4 [%]."""
    return 100.0 * (getattr(PAPER_TABLE_4[a], index) / getattr(PAPER_TABLE_4[b], index) - 1.0)


def _changes(ours: str, reference: str, claimed: Dict[str, int], paper: Dict[str, float],
             paper_rows: Tuple[str, str] = ("GA optimum", "SA-FOIB")) -> Rule:
    """The paper's printed percentage changes of ``ours`` against ``reference``, compared as numbers."""
    def rule(d: Data, column: ModelColumn) -> Optional[Judgement]:
        study = d.design[column.name]
        if ours not in study.runs:
            return None
        signs, within, parts, sources = [], [], [], set()
        for n in claimed:
            ci, source = _change(study, ours, reference, n)
            sources.add(source)
            half = max(100 * ci.half_width, 0.0) + PAPER_PERCENT
            within.append(abs(100 * ci.value - paper[n]) <= half)
            signs.append(ci.sign())
            interval = "" if source == "exact" else f" [{100 * ci.low:+.2f}, {100 * ci.high:+.2f}]"
            parts.append(f"{SHORT[n]} {100 * ci.value:+.2f} %{interval} (paper {paper[n]:+.2f} %)")
        text = f"{ours} against {reference}: " + ", ".join(parts) + f" ({' and '.join(sorted(sources))})"
        verdict = v.with_size(v.of_signs(signs, list(claimed.values())), within)
        return Judgement(text, verdict, "our interval's half-width + 0.005 % (the paper's rounding); "
                         + ("exact RMS" if sources == {"exact"} else PAIRED_TEXT))
    return rule


def _absolute(row: str, paper_row: str) -> Rule:
    def rule(d: Data, column: ModelColumn) -> Optional[Judgement]:
        study = d.design[column.name]
        s = study.suspensions[row]
        exact = exact_rms(s, study.validation_road) if s.is_linear else None
        parts, within = [], []
        for n in INDICES:
            paper = getattr(PAPER_TABLE_4[paper_row], n)
            ci = study.runs[row].record.rms(n)
            value, half = (getattr(exact, n), 0.0) if exact else (ci.value, ci.half_width / ci.value)
            error = value / paper - 1.0
            within.append(abs(error) <= half + paper_rounding(n, paper))
            parts.append(f"{SHORT[n]} {value:.4g} ({100 * error:+.1f} %)")
        text = ", ".join(parts) + f" ({'exact' if exact else 'FMU'})"
        fit_target = row == "traditional" and column.name.startswith("matched")
        verdict = v.FIT_TARGET if fit_target else (v.AGREES if all(within) else v.DIFFERS)
        return Judgement(text, verdict, "our interval's half-width (0 for exact values) + half the paper's last digit")
    return rule


def _extreme(design: str, series: Sequence[str], sign: int) -> Rule:
    """``design`` against each of the three other suspensions, paired: below (sign -1) or above (+1)."""
    def rule(d: Data, column: ModelColumn) -> Optional[Judgement]:
        study = d.design[column.name]
        if design not in study.runs:
            return None
        opt = study.runs[design].record
        signs = [opt.above(study.runs[o].record, n).sign() for n in series for o in OTHER_THREE]
        text = "; ".join(f"{SHORT[n]} of {design} {opt.rms(n).value:.4g} against " + ", ".join(
            f"{o} {study.runs[o].record.rms(n).value:.4g}" for o in OTHER_THREE) for n in series)
        held = sum(x == sign for x in signs)
        return Judgement(f"{text} ({held} of {len(signs)} decided as claimed)", v.of_signs(signs, [sign] * len(signs)),
                         PAIRED_TEXT)
    return rule


def _both(first: Rule, second: Rule) -> Rule:
    def rule(d: Data, column: ModelColumn) -> Optional[Judgement]:
        a, b = first(d, column), second(d, column)
        if a is None or b is None:
            return None
        return Judgement(f"{a.text}; {b.text}", v.combine([a.verdict, b.verdict]), a.tolerance)
    return rule


def _convergence(d: Data, column: ModelColumn) -> Optional[Judgement]:
    study = d.design[column.name]
    if study.ga is None:
        return None
    history = study.ga.history
    first, last = history[0].best[0], history[-1].best[0]
    text = (f"{len(history)} generations, best J {first:.4f} → {last:.4f}; noise of J on the GA's record "
            f"± {study.ga_noise:.4f}")
    tolerance = "the noise of J on the GA's record"
    if len(history) < PAPER_GA_GENERATIONS:
        return Judgement(text + " (fewer generations than the paper's convergence point)", v.NOT_REPRODUCIBLE,
                         tolerance)
    tail = history[PAPER_GA_GENERATIONS - 1].best[0] - last
    return Judgement(text, v.AGREES if tail <= study.ga_noise else v.DIFFERS, tolerance)


def _papers_design(d: Data, column: ModelColumn) -> Optional[Judgement]:
    """Under our objective: the paper's design against our GA optimum (paired J on the independent record)."""
    study = d.design[column.name]
    if study.ga is None:
        return None
    diff = paired_difference(batch_objective(study.runs[OUR_OPTIMUM], study.runs["traditional"]),
                             batch_objective(study.runs[PAPER_DESIGN], study.runs["traditional"]))
    ours = study.ga.designs()[0]
    text = ("our optimum " + ", ".join(f"{k} {x:.4g}" for k, x in ours.items())
            + f"; J(our optimum) - J(paper's design) = {diff.value:+.4f} [{diff.low:+.4f}, {diff.high:+.4f}]")
    return Judgement(text, v.of_signs([diff.sign()], [1]), PAIRED_TEXT + " of J")


def _psd_bands(design: str) -> Rule:
    def rule(d: Data, column: ModelColumn) -> Optional[Judgement]:
        study = d.design[column.name]
        if design not in study.runs:
            return None
        tol = d.tolerances.psd_band
        opt = study.runs[design]
        signs, wanted, parts = [], [], []
        for n in INDICES:
            ratios = {band: [band_power(opt, n, band) / band_power(study.runs[o], n, band) for o in OTHER_THREE]
                      for band in PSD_BANDS}
            for band, sign in zip(PSD_BANDS, (1, -1)):
                signs += [v.decide(r - 1.0, tol) for r in ratios[band]]
                wanted += [sign] * len(ratios[band])
            parts.append(f"{SHORT[n]} power ratio below 1 Hz {_fmt(ratios[LOW_BAND])}, above {_fmt(ratios[HIGH_BAND])}")
        return Judgement("; ".join(parts) + f" ({design} against " + ", ".join(OTHER_THREE) + ")",
                         v.of_signs(signs, wanted), f"{_pct(tol)} (Welch against the exact band power)")
    return rule


def _goal(d: Data, column: ModelColumn) -> Judgement:
    """The GA's stated goal on the paper's design: BA and WDL below the unoptimised SA-FOIB and the traditional."""
    study = d.design[column.name]
    goal = INDICES[0], INDICES[2]
    signs, parts = [], []
    for ref in ("SA-FOIB", "traditional"):
        for n in goal:
            ci, _ = _change(study, PAPER_DESIGN, ref, n)
            signs.append(ci.sign())
            parts.append(f"{SHORT[n]} {100 * ci.value:+.2f} % against {ref} (paper {_paper_change('GA optimum', ref, n):+.2f} %)")
    return Judgement("paper's design: " + ", ".join(parts), v.of_signs(signs, [-1] * len(signs)), PAIRED_TEXT)


CLAIMED_IN_TEXT = {"body_acceleration": 1, "suspension_deflection": -1, "wheel_dynamic_load": -1}
"""What the Figures 14-15 text, the Abstract and Conclusion (2) claim of the SA-FOIB against the P-FOIB."""
TABLE4_SA_VS_P = {"body_acceleration": -1.63, "suspension_deflection": 3.25, "wheel_dynamic_load": 3.55}
"""The percentages the paper prints for the unoptimised SA-FOIB against the P-FOIB (Table 4 text)."""


def _paper_consistency(d: Data, column: ModelColumn) -> Judgement:
    """The paper's own Table 4 (SA-FOIB against P-FOIB) against its own Figures 14-15 text: no data of ours."""
    recomputed = {n: _paper_change("SA-FOIB", "P-FOIB", n) for n in INDICES}
    arithmetic = all(abs(recomputed[n] - TABLE4_SA_VS_P[n]) <= PAPER_PERCENT + 1e-9 for n in INDICES)
    signs = [int(np.sign(recomputed[n])) for n in INDICES]
    text = ("the paper's Table 4: SA-FOIB against P-FOIB " + ", ".join(
        f"{SHORT[n]} {recomputed[n]:+.3f} % (printed {TABLE4_SA_VS_P[n]:+.2f} %)" for n in INDICES)
        + ("; its percentages follow from its RMS values" if arithmetic else "; its percentages do not follow from "
           "its RMS values") + "; its text claims BA larger, SDD and WDL smaller")
    return Judgement(text, v.of_signs(signs, [CLAIMED_IN_TEXT[n] for n in INDICES]), "the paper's rounding, 0.005 %")


TABLE4_P_VS_TRAD = {"body_acceleration": 3.09, "suspension_deflection": -2.53, "wheel_dynamic_load": -3.66}
TABLE4_OPT_VS_SA = {"body_acceleration": 8.32, "suspension_deflection": -20.75, "wheel_dynamic_load": -19.73}
"""The percentages the paper prints for the P-FOIB against the traditional, the optimised against the
unoptimised SA-FOIB."""
SIGNS = {n: (1 if x > 0 else -1) for n, x in TABLE4_OPT_VS_SA.items()}


def _r_rules() -> List[Tuple[str, str, str, Rule]]:
    sdd_wdl = INDICES[1:]
    return [
        ("Figure 13", "as the fractional order increases, the three dynamic performance indices show a trend of "
         "first decreasing and then increasing", "road trend", _road_trend("Figure 13", INDICES, VALLEY)),
        ("Figure 13", "the RMS value of the vehicle body acceleration has a minimum value when the fractional order "
         "is around 1.2", "road minimum", _road_minimum(INDICES[:1])),
        ("Figure 13", "the RMS values of the suspension dynamic deflection and wheel dynamic load have the minimum "
         "values when the fractional order is around 1.9", "road minimum", _road_minimum(sdd_wdl)),
        ("Figure 14; Table 2", "with the increase of λmax, the RMS value of the vehicle body acceleration gradually "
         "increases", "road trend", _road_trend("Figure 14", INDICES[:1], INC)),
        ("Figure 14; Table 2", "while the RMS values of the suspension dynamic deflection and wheel dynamic load "
         "gradually decrease", "road trend", _road_trend("Figure 14", sdd_wdl, DEC)),
        ("Figure 15; Table 3", "with the increase of λmin, the RMS value of the vehicle body acceleration gradually "
         "decreases", "road trend", _road_trend("Figure 15", INDICES[:1], DEC)),
        ("Figure 15; Table 3", "while the RMS values of the suspension dynamic deflection and wheel dynamic load "
         "gradually increase", "road trend", _road_trend("Figure 15", sdd_wdl, INC)),
        ("Figures 14-15; Abstract; Conclusions (2)", "compared with the P-FOIB suspension, the RMS value of the "
         "vehicle body acceleration is larger, while the RMS values of the suspension dynamic deflection and wheel "
         "dynamic load are smaller", "road comparison", _versus_passive),
        ("Figure 17; Table 4", "for the traditional two-element suspension, the RMS values ... are 1.9244 m/s2, "
         "0.0158 m and 2666.7 N", "absolute", _absolute("traditional", "traditional")),
        ("Figure 17; Table 4", "the corresponding RMS values for the P-FOIB suspension is 1.9840 m/s2, 0.0154 m and "
         "2569.2 N", "absolute", _absolute("P-FOIB", "P-FOIB")),
        ("Figure 17; Table 4", "for the unoptimized SA-FOIB suspension, the RMS values ... are 1.9517 m/s2, 0.0159 m "
         "and 2660.3 N", "absolute", _absolute("SA-FOIB", "SA-FOIB")),
        ("Figure 17; Table 4", "for the optimized SA-FOIB suspension, the RMS values ... are 2.1140 m/s2, 0.0126 m "
         "and 2135.3 N", "absolute", _paper_design(_absolute(PAPER_DESIGN, "GA optimum"))),
        ("Table 4", "the P-FOIB improves the suspension dynamic deflection and wheel dynamic load by 2.53 % and "
         "3.66 %, while worsens the vehicle body acceleration by 3.09 % compared with the traditional", "road change",
         _changes("P-FOIB", "traditional", {n: (1 if x > 0 else -1) for n, x in TABLE4_P_VS_TRAD.items()},
                  TABLE4_P_VS_TRAD)),
        ("Table 4", "compared with the P-FOIB suspension, [the unoptimised SA-FOIB's] body acceleration decreases by "
         "1.63 %, while suspension dynamic deflection and wheel dynamic load increase by 3.25 % and 3.55 %",
         "road change", _changes("SA-FOIB", "P-FOIB", {n: (1 if x > 0 else -1) for n, x in TABLE4_SA_VS_P.items()},
                                 TABLE4_SA_VS_P)),
        ("Table 4; Figures 14-15; Abstract; Conclusions (2)", "[Table 4: the unoptimised SA-FOIB has smaller body "
         "acceleration and larger deflection and wheel load than the P-FOIB] against [the text: larger body "
         "acceleration, smaller deflection and wheel load]", "paper consistency", _paper_consistency),
        ("Table 4", "the optimized SA-FOIB improves the suspension dynamic deflection and wheel dynamic load by "
         "20.75 % and 19.73 %, while worsens the vehicle body acceleration by 8.32 % compared with the unoptimized",
         "road change", _paper_design(_changes(PAPER_DESIGN, "SA-FOIB", SIGNS, TABLE4_OPT_VS_SA))),
        ("Table 4; Conclusions (3)", "it obtains the smallest suspension dynamic deflection and wheel dynamic load "
         "among the four suspensions", "road comparison", _paper_design(_extreme(PAPER_DESIGN, sdd_wdl, -1))),
        ("Conclusions (3)", "[the optimised SA-FOIB has smaller SDD and WDL] while the vehicle body acceleration is "
         "larger", "road comparison", _paper_design(_extreme(PAPER_DESIGN, INDICES[:1], 1))),
        ("Structural parameters optimization", "the goal of structural parameters optimization of the SA-FOIB "
         "suspension is to reduce the vehicle body acceleration and wheel dynamic load", "road change", _paper_design(_goal)),
        ("Figure 16", "when the genetic algorithm iteration reaches at 18 iteration and the average change of fitness "
         "values is very small, the optimal structural parameters ... are obtained", "convergence", _convergence),
        ("Figure 16", "the optimal structural parameters ... c = 1408.8 Ns/m, λmax = 0.0407, λmin = 0.0123, μ = 1.79",
         "design", _papers_design),
        ("Figure 18", "compared with the other three suspensions, the optimized SA-FOIB suspension decreases [the "
         "three indices] in the high-frequency band, while increases them in the low-frequency band below 1 Hz",
         "psd", _paper_design(_psd_bands(PAPER_DESIGN))),
    ]


def _our_rules() -> List[Tuple[str, str, str, Rule]]:
    """Our GA optimum in the place of the paper's design: not the paper's claims, labelled as ours."""
    return [
        ("Ours (Table 4)", "(ours) the Table 4 changes of the optimised against the unoptimised SA-FOIB, with our "
         "GA optimum in the place of the paper's design", "road change",
         _our_optimum(_changes(OUR_OPTIMUM, "SA-FOIB", SIGNS, TABLE4_OPT_VS_SA))),
        ("Ours (Conclusions (3))", "(ours) smallest deflection and wheel load of the four, larger body acceleration, "
         "with our GA optimum", "road comparison",
         _our_optimum(_both(_extreme(OUR_OPTIMUM, INDICES[1:], -1), _extreme(OUR_OPTIMUM, INDICES[:1], 1)))),
        ("Ours (Figure 18)", "(ours) the Figure 18 band powers with our GA optimum", "psd",
         _our_optimum(_psd_bands(OUR_OPTIMUM))),
    ]


def _paper_design(rule: Rule) -> Rule:
    """Mark a rule as one about the paper's optimised SA-FOIB, judged on the paper's design."""
    rule.comparator = PAPERS_DESIGN_TEXT
    return rule


def _our_optimum(rule: Rule) -> Rule:
    """Mark a rule as one of ours, judged on our GA optimum."""
    rule.comparator = OURS_TEXT
    return rule


def comparator(rule: Rule) -> str:
    """Which optimised design a rule reads ('' for a rule about none)."""
    return getattr(rule, "comparator", "")


# --- evidence and robustness -------------------------------------------------------------------------------
def _evidence(verdict: str, matched: Optional[Judgement], fmu: Optional[Tuple[str, str]]) -> str:
    """One sentence where we do not agree, or where the FMU sweep disagrees with the averaging solution:
    what the matched column (and, for harmonic SA-FOIB trends, the FMU's own peaks) show."""
    fmu_differs = fmu is not None and fmu[1] != verdict
    if verdict == v.AGREES and not fmu_differs:
        return ""
    parts = [f"with the matched parameters the same rule gives '{matched.verdict}'" if matched else ""]
    if fmu is not None:
        parts.append(f"the FMU sweep peaks (at the sweep frequencies, the averaging tolerance) give '{fmu[1]}': {fmu[0]}")
    sentence = "; ".join(p for p in parts if p)
    return sentence[0].upper() + sentence[1:] + "." if sentence else ""


def _fmu_trend(d: Data, figure: str, series, claimed: str) -> Tuple[str, str]:
    """The trend rule on the FMU sweep's peaks of a figure's caption values."""
    fig = next(f for f in d.harmonic.switching if f.figure == figure)
    tables = [c.fmu_peaks for c in fig.curves]
    if any(t[n] is None for t in tables for n, _ in series):
        return "FMU sweep too coarse for two peaks", v.NOT_REPRODUCIBLE
    j = _trend(tables, series, claimed, d.tolerances.averaging_peak, _method(False))
    return j.text, j.verdict


FMU_EVIDENCE = {
    "as the fractional order increases, the high": ("Figure 8", HIGH3, VALLEY),
    "while the low-frequency resonance peaks show": ("Figure 8", LOW3, DEC),
    "with the increase of λmax, the high-frequency": ("Figure 9", [(INDICES[0], "high")], VALLEY),
    "while the corresponding low-frequency resonan": ("Figure 9", [(INDICES[0], "low")], DEC),
    "the low-frequency and high-frequency resonance peaks of the suspension dynamic deflection and wheel dynamic "
    "load shows": ("Figure 9", SDD_WDL, DEC),
    "with the increase of λmin, the low-frequency": ("Figure 10", LOW3, DEC),
    "while the corresponding high-frequency resona": ("Figure 10", HIGH3, INC)}
"""Harmonic SA-FOIB trend claims (by the start of their quote) whose evidence also gives the FMU's verdict."""


def _holds(primary: Optional[Judgement], variants: Dict[str, Optional[Judgement]]) -> str:
    judged = {k: j.verdict for k, j in variants.items() if j is not None}
    if primary is None or not judged:
        return "n/a"
    depends = v.robustness(primary.verdict, judged)
    return "yes" if depends is None else f"no ({depends})"


def build_claims(data: Data, columns: Dict[str, ModelColumn], family: Sequence[ModelColumn],
                 second_road: Dict[str, ModelColumn]) -> List[Claim]:
    """Every claim, judged in the defaults column (verdict) and the matched column (verdict_matched), and again
    over the ``family`` of other matched sets and on the ``second_road`` of each column (by column name)."""
    rules = _h_rules() + _r_rules()
    claims = []
    for k, (place, quote, kind, rule) in enumerate(rules + _our_rules()):
        ours, matched = rule(data, columns["defaults"]), rule(data, columns["matched"])
        spec = next((x for key, x in FMU_EVIDENCE.items() if quote.startswith(key)), None)
        fmu = _fmu_trend(data, *spec) if spec else None
        verdict = ours.verdict if ours else v.NOT_REPRODUCIBLE
        family_holds = _holds(matched, {c.name: rule(data, c) for c in family})
        road_holds = "; ".join(f"{name}: {_holds(j, {c.name: rule(data, c)})}" for name, c in second_road.items()
                               for j in [ours if name == "defaults" else matched])
        identifier = f"C{k + 1:02d}" if k < len(rules) else f"O{k - len(rules) + 1}"
        claims.append(Claim(identifier, place, quote, ours.text if ours else "n/a", verdict,
                            _evidence(verdict, matched, fmu), matched.text if matched else "n/a",
                            matched.verdict if matched else v.NOT_REPRODUCIBLE, kind,
                            (ours or matched).tolerance, comparator(rule), family_holds, road_holds))
    return claims


_papers_design.comparator = f"{PAPERS_DESIGN_TEXT} against {OURS_TEXT}"

RULES_TEXT = __doc__.split("\n\n", 1)[1]
"""The verdict rules in words (this module's docstring after its first paragraph), for the report."""
