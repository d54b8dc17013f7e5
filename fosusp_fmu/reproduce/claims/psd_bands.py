"""The PSD claim (Figure 18): the optimised SA-FOIB's band powers against the other three suspensions'.

* The PSD claim compares band-power ratios of two suspensions on one record beyond 1 plus or minus the
  PSD tolerance (the error of that ratio for the linear suspensions, Welch against exact).

The claim compares two suspensions' band powers on one record, so the error that matters is that of
their ratio, in which the realisation's own departure from the road's spectrum cancels.  The tolerance
(:func:`psd_band_tolerance`) is measured on the pairs of linear suspensions run on one record: their
Welch band-power ratio against the exact one (the exact PSDs integrated over the same bins), largest
relative difference over the design studies' records, the pairs and both bands (:data:`PSD_BANDS`).
"""
from __future__ import annotations

from itertools import combinations
from typing import Dict, Iterable, Optional, Sequence, Tuple

import numpy as np

from ...analytical import linear_gains
from ...indices import INDICES
from ...reporting.plots import INDEX_SHORT as SHORT
from ..design import OTHER_THREE, OUR_OPTIMUM, PAPER_DESIGN
from ..models import ModelColumn
from ..runs import RoadRun
from . import verdicts as v
from .judgement import Data, Judgement, Rule, Statement, fmt, in_words, our_optimum, paper_design, pct

IN_WORDS = in_words(__doc__)
LOW_BAND = (0.1, 1.0)
HIGH_BAND = (1.0, 25.0)
"""Frequency bands [Hz] of the PSD claim: the paper's 'below 1 Hz' and the rest of our PSD range."""
PSD_BANDS = (LOW_BAND, HIGH_BAND)


def band_power(run: RoadRun, index: str, band: Tuple[float, float]) -> float:
    """Power of one index in a frequency band [Hz] from the run's Welch PSD."""
    f = run.psd_frequency
    inside = (f >= band[0]) & (f < band[1])
    return float(np.trapezoid(run.psd[index][inside], f[inside]))


def _band_powers(s, road, run: RoadRun, bands) -> Dict[Tuple[str, Tuple[float, float]], Tuple[float, float]]:
    """(index, band) -> (Welch band power, exact band power) of one linear suspension's run."""
    f = run.psd_frequency
    gains = linear_gains(s, f)
    out = {}
    for n in INDICES:
        exact = np.abs(getattr(gains, n)) ** 2 * road.psd(f)
        for lo, hi in bands:
            inside = (f >= lo) & (f < hi)
            out[(n, (lo, hi))] = band_power(run, n, (lo, hi)), float(np.trapezoid(exact[inside], f[inside]))
    return out


def psd_band_tolerance(records: Iterable[Sequence[Tuple[object, object, RoadRun]]],
                       bands: Sequence[Tuple[float, float]]) -> float:
    """Largest |(Welch_a / Welch_b) / (exact_a / exact_b) - 1| over the pairs (a, b) of linear suspensions
    of each record (a sequence of (suspension, road, run) triples run on one road realisation)."""
    worst = 0.0
    for triples in records:
        powers = [_band_powers(*t, bands) for t in triples]
        for a, b in combinations(powers, 2):
            for key in a:
                welch, exact = a[key][0] / b[key][0], a[key][1] / b[key][1]
                worst = max(worst, abs(welch / exact - 1.0))
    return worst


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


CLAIMS = [
    Statement("C48", "Figure 18",
              "compared with the other three suspensions, the optimized SA-FOIB suspension decreases [the "
              "three indices] in the high-frequency band, while increases them in the low-frequency band below 1 Hz",
              "psd", paper_design(_psd_bands(PAPER_DESIGN))),
    Statement("O3", "Ours (Figure 18)",
              "(ours) the Figure 18 band powers with our GA optimum", "psd",
              our_optimum(_psd_bands(OUR_OPTIMUM))),
]
"""The paper's statement of its Figure 18, judged by this rule, and our GA optimum's row of the same kind."""
