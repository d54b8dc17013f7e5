"""Performance indices computed from time series and gain curves (definitions: docs/model.md,
"Performance indices").

* :mod:`.rms`: RMS over the stationary window (:func:`window`, shared by every time-series index);
* :mod:`.spectra`: one-sided PSD by Welch's method;
* :mod:`.harmonic`: first-harmonic amplitude of a harmonic run, resonance peaks of a gain curve;
* :mod:`fosusp_fmu.indices.comfort`: ISO 2631-1 frequency-weighted body acceleration, VDV and crest factor;
* :mod:`fosusp_fmu.indices.road_holding`: dynamic load coefficient and tyre lift-off (with their Gaussian exact values);
* :mod:`fosusp_fmu.indices.valve_duty`: how the inertance valve is used (switching rate, time at each inertance);
* :mod:`.combined`: every index of one run at once (:func:`run_indices`);
* :mod:`fosusp_fmu.indices.control_variate`: a random-road mean square corrected by linear controls of exactly known
  mean square on the same record, with its confidence interval.

Modules here import the shared vocabulary (:mod:`fosusp_fmu.performance`, :mod:`fosusp_fmu.suspension`),
the road definitions and the exact values of :mod:`fosusp_fmu.analytical`; never the FMU or a study.
"""
from ..performance import INDICES, IndexRMS
from .combined import RunIndices, run_indices
from .harmonic import HarmonicAmplitude, Peak, ResonancePeaks, harmonic_amplitude, resonance_peaks
from .rms import index_rms, stationary_rms, window
from .spectra import psd

__all__ = ["INDICES", "HarmonicAmplitude", "IndexRMS", "Peak", "ResonancePeaks", "RunIndices", "harmonic_amplitude",
           "index_rms", "psd", "resonance_peaks", "run_indices", "stationary_rms", "window"]
