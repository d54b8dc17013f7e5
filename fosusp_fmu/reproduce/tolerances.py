"""The tolerances of the claims' comparisons, measured on this run's own data (never typed in).

* **Exact peaks** (linear suspensions): the refined resonance peaks of the exact response on the
  report's frequency grid against those on a grid :data:`REFINE` times as fine, largest relative
  difference over the P-FOIB curves of Figures 2-3.
* **Averaging peaks** (switching suspensions): the averaging solution against the FMU's first harmonic
  at the sweep frequencies bracketing each averaging peak, largest relative difference over every
  SA-FOIB curve the FMU swept (Figures 7-10, default parameters).  Between two averaging peaks, or an
  averaging and an exact peak, a relative difference within this is not resolved.  The same tolerance
  serves the FMU's own peaks in the evidence: it is the level at which the two methods agree.
* **PSD band power**: the Welch estimate of a linear suspension's band power against its exact band
  power (the exact PSD integrated over the same bins), largest relative difference over the linear
  suspensions of the design studies and both bands.
* **Random-road values** carry their batch-means intervals, and differences their paired intervals
  (:mod:`.uncertainty`); a linear pair is compared by its exact values.  The paper prints its
  percentages to 0.01 and its RMS values to the decimals of :data:`PRINTED_DECIMALS`:
  :data:`PAPER_PERCENT` and :func:`paper_rounding` are the halves of those last digits, added to ours.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Iterable, Sequence, Tuple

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
    """The measured tolerances (relative, [-]) of one report."""

    exact_peak: float
    averaging_peak: float
    psd_band: float

    def peak(self, *linear: bool) -> float:
        """Tolerance of a difference between peaks from these methods (True: exact, False: averaging)."""
        return sum(self.exact_peak if e else self.averaging_peak for e in linear)

    def describe(self) -> Dict[str, float]:
        return {"exact_peak": self.exact_peak, "averaging_peak": self.averaging_peak, "psd_band": self.psd_band}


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


def psd_band_tolerance(linear_runs: Iterable[Tuple[object, object, RoadRun]],
                       bands: Sequence[Tuple[float, float]]) -> float:
    """Largest |Welch / exact - 1| of the band powers of (suspension, road, run) triples of linear suspensions."""
    worst = 0.0
    for s, road, run in linear_runs:
        f = run.psd_frequency
        gains = linear_gains(s, f)
        for n in INDICES:
            exact = np.abs(getattr(gains, n)) ** 2 * road.psd(f)
            for lo, hi in bands:
                inside = (f >= lo) & (f < hi)
                worst = max(worst, abs(band_power(run, n, (lo, hi)) / float(np.trapezoid(exact[inside], f[inside]))
                                       - 1.0))
    return worst


def measure(harmonic: hs.HarmonicStudies, linear_runs, bands) -> Tolerances:
    """Every tolerance of the report from its studies."""
    swept = [harmonic.averaging.curve] + [cs for fig in harmonic.switching for cs in fig.curves]
    return Tolerances(exact_peak_tolerance(harmonic.passive), averaging_peak_tolerance(swept),
                      psd_band_tolerance(linear_runs, bands))
