"""The paper's claims about its random-road figures (13-15), Tables 2-4 and its design (Figures 16-18).

Every comparison is paired on common random numbers, or exact for two linear suspensions; claims about
the optimised SA-FOIB read the paper's design, and our GA optimum has rows of its own.  See
:mod:`.claims` for the rules in words.
"""
from __future__ import annotations

from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..indices import INDICES
from ..optimisation_report import PAPER_TABLE_4
from ..plots import INDEX_SHORT as SHORT
from . import verdicts as v
from .design import OTHER_THREE, OUR_OPTIMUM, PAPER_DESIGN, DesignStudy, batch_objective
from .judgement import OURS_TEXT, PAPERS_DESIGN_TEXT, Data, Judgement, Rule, fmt, our_optimum, paper_design, pct
from .models import ModelColumn
from .random_road import exact_rms
from .runs import RoadRun
from .settings import paper_uses
from .tolerances import PAPER_PERCENT, band_power, paper_rounding
from .uncertainty import Interval, paired_difference
from .verdicts import DEC, HILL, INC, OTHER, UNDECIDED, VALLEY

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
        text = "; ".join(f"{SHORT[n]} RMS " + fmt([r.record.rms(n).value for r in runs]) + f" ({found[SHORT[n]]})"
                         for n in series)
        verdict = v.of_shapes(found.values(), claimed)
        text = f"over {sweep.parameter} {fmt([sweep.values[k] for k in keep])}: {text} [paper: {claimed}]"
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
            parts.append(f"{SHORT[n]} minimum at μ {sweep.values[k]:g} (not decidedly above it: μ {fmt(tied)})")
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
            parts.append(f"{SHORT[n]} power ratio below 1 Hz {fmt(ratios[LOW_BAND])}, above {fmt(ratios[HIGH_BAND])}")
        return Judgement("; ".join(parts) + f" ({design} against " + ", ".join(OTHER_THREE) + ")",
                         v.of_signs(signs, wanted),
                         f"{pct(tol)} (Welch band-power ratio of two linear suspensions on one record against the exact)")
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
            parts.append(f"{SHORT[n]} against {ref} {100 * ci.value:+.2f} % [{100 * ci.low:+.2f}, {100 * ci.high:+.2f}] "
                         f"(paper {_paper_change('GA optimum', ref, n):+.2f} %)")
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


def rules() -> List[Tuple[str, str, str, Rule]]:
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
         "and 2135.3 N", "absolute", paper_design(_absolute(PAPER_DESIGN, "GA optimum"))),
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
         "road change", paper_design(_changes(PAPER_DESIGN, "SA-FOIB", SIGNS, TABLE4_OPT_VS_SA))),
        ("Table 4; Conclusions (3)", "it obtains the smallest suspension dynamic deflection and wheel dynamic load "
         "among the four suspensions", "road comparison", paper_design(_extreme(PAPER_DESIGN, sdd_wdl, -1))),
        ("Conclusions (3)", "[the optimised SA-FOIB has smaller SDD and WDL] while the vehicle body acceleration is "
         "larger", "road comparison", paper_design(_extreme(PAPER_DESIGN, INDICES[:1], 1))),
        ("Structural parameters optimization", "the goal of structural parameters optimization of the SA-FOIB "
         "suspension is to reduce the vehicle body acceleration and wheel dynamic load", "road change", paper_design(_goal)),
        ("Figure 16", "when the genetic algorithm iteration reaches at 18 iteration and the average change of fitness "
         "values is very small, the optimal structural parameters ... are obtained", "convergence", _convergence),
        ("Figure 16", "the optimal structural parameters ... c = 1408.8 Ns/m, λmax = 0.0407, λmin = 0.0123, μ = 1.79",
         "design", _papers_design),
        ("Figure 18", "compared with the other three suspensions, the optimized SA-FOIB suspension decreases [the "
         "three indices] in the high-frequency band, while increases them in the low-frequency band below 1 Hz",
         "psd", paper_design(_psd_bands(PAPER_DESIGN))),
    ]


def our_rules() -> List[Tuple[str, str, str, Rule]]:
    """Our GA optimum in the place of the paper's design: not the paper's claims, labelled as ours."""
    return [
        ("Ours (Table 4)", "(ours) the Table 4 changes of the optimised against the unoptimised SA-FOIB, with our "
         "GA optimum in the place of the paper's design", "road change",
         our_optimum(_changes(OUR_OPTIMUM, "SA-FOIB", SIGNS, TABLE4_OPT_VS_SA))),
        ("Ours (Conclusions (3))", "(ours) smallest deflection and wheel load of the four, larger body acceleration, "
         "with our GA optimum", "road comparison",
         our_optimum(_both(_extreme(OUR_OPTIMUM, INDICES[1:], -1), _extreme(OUR_OPTIMUM, INDICES[:1], 1)))),
        ("Ours (Figure 18)", "(ours) the Figure 18 band powers with our GA optimum", "psd",
         our_optimum(_psd_bands(OUR_OPTIMUM))),
    ]


_papers_design.comparator = f"{PAPERS_DESIGN_TEXT} against {OURS_TEXT}"
