"""The tolerances of the claims' comparisons, measured on this run's own data (never typed in).

* **Exact peaks** (linear suspensions): the refined resonance peaks of the exact response on the
  report's frequency grid against those on a grid :data:`REFINE` times as fine, largest relative
  difference over the P-FOIB curves of Figures 2-3.
* **Averaging peaks** (switching suspensions): the averaging solution against the FMU's first harmonic
  at the sweep frequencies bracketing each averaging peak, largest relative difference over the
  SA-FOIB curves the FMU swept in each figure (Figures 7-10, default parameters).  A claim about a
  figure uses that figure's value (the method's error grows with the fractional order and the
  inertance, so one figure's worst curve does not set another's); between two averaging peaks, or an
  averaging and an exact peak, a relative difference within it is not resolved.  The same tolerance
  serves the FMU's own peaks in the evidence: it is the level at which the two methods agree.
* **PSD band power ratio**: the claim compares two suspensions' band powers on one record, so the
  error that matters is that of their ratio, in which the realisation's own departure from the road's
  spectrum cancels.  It is measured on the pairs of linear suspensions run on one record: their Welch
  band-power ratio against the exact one (the exact PSDs integrated over the same bins), largest
  relative difference over the design studies' records, the pairs and both bands.
* **Random-road values** carry their batch-means intervals, and differences their paired intervals
  (:mod:`.uncertainty`); a linear pair is compared by its exact values.  The paper prints its
  percentages to 0.01 and its RMS values to the decimals of :data:`PRINTED_DECIMALS`:
  :data:`PAPER_PERCENT` and :func:`paper_rounding` are the halves of those last digits, added to ours.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations
from typing import Dict, Iterable, Mapping, Optional, Sequence, Tuple

import numpy as np

from ..analytical import linear_gains
from ..indices import INDICES
from . import harmonic as hs
from .runs import RoadRun
from .settings import HARMONIC_FREQUENCIES

REFINE = 4
"""How many times finer the check grid of the exact peaks is."""
PAPER_PERCENT = 0.005
"""Half the last printed digit of the paper's percentages [%]."""
PRINTED_DECIMALS = {"body_acceleration": 4, "suspension_deflection": 4, "wheel_dynamic_load": 1}
"""Decimals of the paper's Table 4 RMS values as printed (1.9244 m/s2, 0.0158 m, 2666.7 N)."""


def paper_rounding(index: str, value: float) -> float:
    """Half the last printed digit of one of the paper's RMS values, relative to it."""
    return 0.5 * 10.0 ** -PRINTED_DECIMALS[index] / abs(value)


@dataclass(frozen=True)
class Tolerances:
    """The measured tolerances (relative, [-]) of one report: ``averaging_peak`` is the largest over the
    figures, ``averaging_by_figure`` each figure's (a figure not in it takes the largest)."""

    exact_peak: float
    averaging_peak: float
    psd_band: float
    averaging_by_figure: Mapping[str, float] = field(default_factory=dict)

    def averaging(self, figure: Optional[str] = None) -> float:
        """The averaging tolerance of one figure's curves (the largest when ``figure`` is None or unmeasured)."""
        return self.averaging_by_figure.get(figure, self.averaging_peak)

    def peak(self, *linear: bool, figure: Optional[str] = None) -> float:
        """Tolerance of a difference between peaks from these methods (True: exact, False: averaging, the
        averaging term that of ``figure``)."""
        return sum(self.exact_peak if e else self.averaging(figure) for e in linear)

    def describe(self) -> Dict[str, object]:
        return {"exact_peak": self.exact_peak, "averaging_peak": self.averaging_peak,
                "averaging_peak_by_figure": dict(self.averaging_by_figure), "psd_band": self.psd_band}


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


def measure(harmonic: hs.HarmonicStudies, linear_records, bands) -> Tolerances:
    """Every tolerance of the report from its studies (``linear_records``: see :func:`psd_band_tolerance`)."""
    swept = {"Figure 7": [harmonic.averaging.curve], **{fig.figure: fig.curves for fig in harmonic.switching}}
    by_figure = {figure: averaging_peak_tolerance(curves) for figure, curves in swept.items()}
    return Tolerances(exact_peak_tolerance(harmonic.passive), max(by_figure.values()),
                      psd_band_tolerance(linear_records, bands), by_figure)
