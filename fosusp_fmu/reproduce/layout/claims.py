"""The claims section: the verdicts counted, the rules in words, the measured tolerances, the paper's
contradiction of itself and the claims table."""
from __future__ import annotations

from typing import Dict, Sequence

from ...design.report import PAPER_TABLE_4
from ..claims.averaging import AVERAGING_TOLERANCE
from ..claims.judgement import Tolerances
from ..claims.psd_bands import HIGH_BAND, LOW_BAND
from ..claims.road_comparisons import NEAR
from ..claims.table import COLUMNS, RULES_TEXT, Claim
from ..claims.verdicts import VERDICTS
from ..report import Report
from .common import pct


def claims_section(r: Report, claims: Sequence[Claim], tolerances: Tolerances) -> None:
    r.heading("The paper's claims against our data")
    papers = [c for c in claims if not c.ours]
    counts = {v: sum(c.verdict == v for c in papers) for v in VERDICTS}
    matched = {v: sum(c.verdict_matched == v for c in papers) for v in VERDICTS}

    def listed(k: Dict[str, int]) -> str:
        return ", ".join(f"{r.n(n, 'd')} {v}" for v, n in k.items() if n)

    flips = [c.id for c in papers if c.holds_across_matched_family.startswith("no")]
    road = [c.id for c in papers if "no (" in c.holds_on_second_road]
    r.paragraph(
        f"{r.n(len(papers), 'd')} statements of the paper's text about its figures, tables and conclusions, and",
        f"{r.n(len(claims) - len(papers), 'd')} rows of ours (our GA optimum in the place of the paper's design,",
        "ids O1, O2, ...; not counted). In the defaults column " + listed(counts) + "; in the matched column",
        listed(matched) + ". The matched column's traditional row is the parameter fit's own target (fit target):",
        "it is no evidence.",
        "Agree only with the matched parameters: " + (", ".join(
            c.id for c in papers if c.verdict_matched == "agrees" != c.verdict) or "none") + "; only with the",
        "defaults: " + (", ".join(c.id for c in papers if c.verdict == "agrees" != c.verdict_matched) or "none") + ".",
        "Verdicts that change over the family of matched parameter sets: " + (", ".join(flips) or "none") + ";",
        "on a second road realisation: " + (", ".join(road) or "none") + " (the columns",
        "holds_across_matched_family and holds_on_second_road say to what).",
        "Every verdict is computed from the study data by these rules:")
    r.lines += [RULES_TEXT.strip(), ""]
    r.paragraph(
        "Tolerances, measured on this run: exact peaks", f"{r.n(100 * tolerances.exact_peak, '.2g')} % (the",
        "refined peaks on our frequency grid against a grid four times as fine), averaging peaks",
        ", ".join(f"{figure} {r.n(100 * x, '.3g')} %" for figure, x in tolerances.averaging_by_figure.items()),
        "(the averaging solution against the FMU's first harmonic at the sweep frequencies around each peak, over",
        "the figure's curves, default parameters; the matched column uses the same values), PSD band-power ratios",
        f"{r.n(100 * tolerances.psd_band, '.3g')} % (two linear suspensions' Welch band powers on one record, their",
        "ratio against the exact ratio); random-road differences by their paired intervals; the averaging",
        f"claim's criterion {r.n(100 * AVERAGING_TOLERANCE, 'g')} %; 'near' ± {r.n(NEAR, 'g')} in μ; PSD bands",
        f"{r.n(LOW_BAND[0], 'g')}-{r.n(LOW_BAND[1], 'g')} Hz and {r.n(HIGH_BAND[0], 'g')}-"
        f"{r.n(HIGH_BAND[1], 'g')} Hz.")
    sa, pf = PAPER_TABLE_4["SA-FOIB"], PAPER_TABLE_4["P-FOIB"]
    r.paragraph(
        "**The paper contradicts itself** on the unoptimised SA-FOIB against the P-FOIB. Its Figures 14-15 text, its",
        "Abstract and its Conclusion (2) say the SA-FOIB has the larger body acceleration and the smaller deflection",
        "and wheel load; its Table 4 says the opposite in all three: body acceleration",
        f"{r.n(pct(sa.body_acceleration, pf.body_acceleration), '+.2f')} %, deflection",
        f"{r.n(pct(sa.suspension_deflection, pf.suspension_deflection), '+.2f')} %, wheel load",
        f"{r.n(pct(sa.wheel_dynamic_load, pf.wheel_dynamic_load), '+.2f')} %, and the percentages its text prints",
        "follow from its own RMS values, so neither is a slip of arithmetic. The two are judged as separate rows",
        "(the Figures 14-15 claim, the Table 4 changes, and the contradiction itself).")
    r.table("claims", "Claims table: the paper's statements, our result and the verdict.",
            [(c, "") for c in COLUMNS], [c.row() for c in claims])
