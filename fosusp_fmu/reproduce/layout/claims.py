"""The claims section: the verdicts counted (and how many hold over the matched family and the second
road), the labels kept outside the tallies, the rules in words, the measured errors (with the fitted FMU
peaks in tab_fmu_peaks.csv), the paper's contradictions of itself and the claims table."""
from __future__ import annotations

from itertools import combinations
from typing import Dict, Mapping, Sequence, Tuple

from ...design.report import PAPER_TABLE_4
from ...suspension import Suspension
from ..claims import verdicts as v
from ..claims.averaging import AVERAGING_TOLERANCE
from ..claims.judgement import Tolerances
from ..claims.psd_bands import HIGH_BAND, LOW_BAND
from ..claims.road_comparisons import NEAR
from ..claims.table import COLUMNS, RULES_TEXT, Claim
from ..design import DesignStudy
from ..harmonic import PeakFits
from ..random_road import RandomRoadStudy
from ..report import Report
from ...indices import INDICES
from .common import pct

FIT_HEADER = ("lambda_max", "lambda_min", "mu", "m1", "m2", "k1", "kt", "c", "index", "band", "run_frequencies_hz",
              "fmu_gains", "fmu_gain_half_step", "fmu_peak_frequency_hz", "fmu_peak", "fit_error", "step_error",
              "error", "averaging_peak", "averaging_error_against_fmu")
"""Columns of tab_fmu_peaks.csv: one row per fitted FMU peak (suspension, index, band)."""
PAIRED_HEADER = ("column", "study", "parameter", "a", "b", "index", "ms_difference", "ms_difference_low",
                 "ms_difference_high", "rms_change", "rms_change_low", "rms_change_high", "sign")
"""Columns of tab_paired_intervals.csv: every pair of runs of a sweep (Figures 13-15) or of the compared
suspensions (Table 4) in a column, per index: the paired interval of a's mean square minus b's, the relative
change of a's RMS against b's with its interval, and the decided sign (0: the interval contains zero)."""


def _paired_rows(road: Mapping[str, RandomRoadStudy], design: Mapping[str, DesignStudy]) -> list:
    """The paired intervals every random-road verdict is decided by (the decided comparisons are among them)."""
    rows = []
    for name, study in road.items():
        for figure, sweep in study.sweeps.items():
            for i, j in combinations(range(len(sweep.runs)), 2):
                for n in INDICES:
                    a, b = sweep.runs[j].record, sweep.runs[i].record
                    d, c = a.above(b, n), a.change(b, n)
                    rows.append((name, figure, sweep.parameter, sweep.values[j], sweep.values[i], n, *d.as_list(),
                                 *c.as_list(), d.sign()))
    for name, study in design.items():
        for a_name, b_name in combinations(list(study.runs), 2):
            for n in INDICES:
                a, b = study.runs[a_name].record, study.runs[b_name].record
                d, c = a.above(b, n), a.change(b, n)
                rows.append((name, "Table 4", "suspension", a_name, b_name, n, *d.as_list(), *c.as_list(), d.sign()))
    return rows


def _fit_rows(fits: Mapping[Suspension, PeakFits]) -> list:
    rows = []
    for s, table in fits.items():
        for (n, b), p in table.items():
            if p is not None:
                rows.append((s.lambda_max, s.lambda_min, s.mu, s.m1, s.m2, s.k1, s.kt, s.c, n, b,
                             " ".join(f"{f:.6g}" for f in p.frequencies), " ".join(f"{g:.8g}" for g in p.gains),
                             p.half_step_gain, p.frequency, p.value, p.fit_error, p.step_error, p.error, p.averaging,
                             p.averaging_error))
    return rows


def _holding(papers: Sequence[Claim], column: str, road: str) -> Tuple[int, int, int]:
    """(over the matched family, on the second road, judged): how many of a column's verdicts (labels
    excluded) hold on its variants."""
    judged = [c for c in papers if getattr(c, column) in v.EVIDENCE]
    family = sum(c.holds_across_matched_family == "yes" for c in judged)
    second = sum(f"{road}: yes" in c.holds_on_second_road for c in judged)
    return family, second, len(judged)


def claims_section(r: Report, claims: Sequence[Claim], tolerances: Tolerances,
                   fits: Mapping[Suspension, PeakFits], road: Mapping[str, RandomRoadStudy],
                   design: Mapping[str, DesignStudy]) -> None:
    r.heading("The paper's claims against our data")
    papers = [c for c in claims if not c.ours]
    counts = {x: sum(c.verdict == x for c in papers) for x in v.EVIDENCE}
    matched = {x: sum(c.verdict_matched == x for c in papers) for x in v.EVIDENCE}

    def listed(k: Dict[str, int]) -> str:
        return ", ".join(f"{r.n(n, 'd')} {x}" for x, n in k.items() if n)

    labelled = "; ".join(f"{c.id} {label} ({which})" for c in papers for which, label in
                         (("defaults", c.verdict), ("matched", c.verdict_matched)) if label in v.LABELS)
    flips = [c.id for c in papers if c.holds_across_matched_family.startswith("no")]
    second_road = [c.id for c in papers if "no (" in c.holds_on_second_road]
    _, second_defaults, judged_defaults = _holding(papers, "verdict", "defaults")
    family_matched, second_matched, judged_matched = _holding(papers, "verdict_matched", "matched")
    r.paragraph(
        f"{r.n(len(papers), 'd')} statements of the paper's text about its figures, tables and conclusions, and",
        f"{r.n(len(claims) - len(papers), 'd')} rows of ours (our GA optimum in the place of the paper's design,",
        "ids O1, O2, ...; not counted). Verdicts in the defaults column: " + listed(counts) + "; in the matched",
        "column: " + listed(matched) + ". Not counted, because they are no verdict on the paper's findings: "
        + (labelled or "none") + ".",
        f"Of the defaults column's {r.n(judged_defaults, 'd')} verdicts, {r.n(second_defaults, 'd')} hold on the",
        f"second road realisation; of the matched column's {r.n(judged_matched, 'd')},",
        f"{r.n(family_matched, 'd')} hold over the whole family of matched parameter sets and",
        f"{r.n(second_matched, 'd')} on the second road.",
        "Agree only with the matched parameters: " + (", ".join(
            c.id for c in papers if c.verdict_matched == "agrees" != c.verdict) or "none") + "; only with the",
        "defaults: " + (", ".join(c.id for c in papers if c.verdict == "agrees" != c.verdict_matched) or "none") + ".",
        "Verdicts that change over the family of matched parameter sets: " + (", ".join(flips) or "none") + ";",
        "on a second road realisation: " + (", ".join(second_road) or "none") + " (the columns",
        "holds_across_matched_family and holds_on_second_road say to what).",
        "Every verdict is computed from the study data by these rules:")
    r.lines += [RULES_TEXT.strip(), ""]
    rows = _fit_rows(fits)
    r.tables.append(r.csv("tab_fmu_peaks", FIT_HEADER, rows))
    r.tables.append(r.csv("tab_paired_intervals", PAIRED_HEADER, _paired_rows(road, design)))
    column = {name: k for k, name in enumerate(FIT_HEADER)}
    fit, step = ([row[column[name]] for row in rows if row[column[name]] != float("inf")]
                 for name in ("fit_error", "step_error"))
    averaging = [row[column["averaging_error_against_fmu"]] for row in rows]
    r.paragraph(
        "Errors, measured on this run: exact peaks", f"{r.n(100 * tolerances.exact_peak, '.2g')} % (the",
        "refined peaks on our frequency grid against a grid four times as fine); FMU peaks: each its own fit",
        f"error ({r.n(100 * min(fit), '.2g')} to {r.n(100 * max(fit), '.2g')} %) plus its step error",
        f"({r.n(100 * min(step), '.2g')} to {r.n(100 * max(step), '.2g')} %) over the",
        f"{r.n(len(rows), 'd')} fitted peaks of every model column (the averaging solution against the FMU at",
        f"the same peaks: {r.n(100 * min(averaging), '.2g')} to {r.n(100 * max(averaging), '.2g')} %); every run,",
        "fit and error is in [tab_fmu_peaks.csv](tab_fmu_peaks.csv). Random-road differences and band-power",
        "ratios by their paired intervals (every pair of runs of Figures 13-15 and Table 4 with its interval is in",
        "[tab_paired_intervals.csv](tab_paired_intervals.csv); the band-power ratios are in the claims table);",
        f"the averaging claim's criterion {r.n(100 * AVERAGING_TOLERANCE, 'g')} %;",
        f"'near' ± {r.n(NEAR, 'g')} in μ; PSD bands [{r.n(LOW_BAND[0], 'g')}, {r.n(LOW_BAND[1], 'g')}) Hz and",
        f"[{r.n(HIGH_BAND[0], 'g')}, {r.n(HIGH_BAND[1], 'g')}) Hz by the exact frequencies of the PSD bins.")
    sa, pf = PAPER_TABLE_4["SA-FOIB"], PAPER_TABLE_4["P-FOIB"]
    r.paragraph(
        "**The paper contradicts itself** in three places. (1) On the unoptimised SA-FOIB against the P-FOIB, its",
        "Figures 14-15 text, its Abstract and its Conclusion (2) say the SA-FOIB has the larger body acceleration",
        "and the smaller deflection and wheel load; its Table 4 says the opposite in all three: body acceleration",
        f"{r.n(pct(sa.body_acceleration, pf.body_acceleration), '+.2f')} %, deflection",
        f"{r.n(pct(sa.suspension_deflection, pf.suspension_deflection), '+.2f')} %, wheel load",
        f"{r.n(pct(sa.wheel_dynamic_load, pf.wheel_dynamic_load), '+.2f')} %, and the percentages its text prints",
        "follow from its own RMS values, so neither is a slip of arithmetic (row C41, labelled, not counted; the",
        "two sides are judged as rows C34 and C40). (2) Its harmonic summary (C25, C26) says the SA-FOIB has",
        "all high-frequency peaks below the P-FOIB's and all peaks below the traditional suspension's, while its",
        "own Figure 9 text says the body-acceleration high peak is first larger than the P-FOIB's (C18) and its",
        "Figure 10 text that it grows larger than the traditional one's with λmin (C24). (3) It states the goal of",
        "its optimisation as reducing body acceleration and wheel load (C45, a stated aim, not counted), while its",
        "own Table 4 has its optimum's body acceleration",
        f"{r.n(pct(PAPER_TABLE_4['GA optimum'].body_acceleration, sa.body_acceleration), '+.2f')} % above the",
        "unoptimised SA-FOIB's.")
    r.table("claims", "Claims table: the paper's statements, our result and the verdict.",
            [(c, "") for c in COLUMNS], [c.row() for c in claims])
