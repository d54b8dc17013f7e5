"""The claims' measured tolerances, measured on this run's own data (never typed in), in one record.

Each kind measures its own beside its rules: the exact peaks' grid error and each figure's averaging
error (:mod:`.harmonic_peaks`), the Welch error of a band-power ratio (:mod:`.psd_bands`).  The other kinds'
tolerances are intervals of the data themselves (random-road comparisons, the paper's printed numbers)
or stated criteria (the averaging claim); see each kind's module.
"""
from __future__ import annotations

from typing import Iterable, Sequence, Tuple

from .. import harmonic as hs
from ..runs import RoadRun
from . import harmonic_peaks, psd_bands
from .judgement import Tolerances


def measure(harmonic: hs.HarmonicStudies,
            linear_records: Iterable[Sequence[Tuple[object, object, RoadRun]]]) -> Tolerances:
    """Every measured tolerance of the report from its studies (``linear_records``: each design study's
    linear suspensions as (suspension, road, run) triples, see :func:`.psd_bands.psd_band_tolerance`)."""
    by_figure = harmonic_peaks.averaging_tolerances(harmonic)
    return Tolerances(harmonic_peaks.exact_peak_tolerance(harmonic.passive), max(by_figure.values()),
                      psd_bands.psd_band_tolerance(linear_records, psd_bands.PSD_BANDS), by_figure)
