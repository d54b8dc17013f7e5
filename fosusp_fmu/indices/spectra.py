"""One-sided power spectral density of an index after the transient, by Welch's method."""
from __future__ import annotations

import math
import numbers

import numpy as np
from scipy.signal import welch

from .rms import window

__all__ = ["psd"]


def psd(t, x, transient: float = 0.0, segment_duration: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD [unit^2/Hz] of x after the transient, by Welch's method.

    Hann window, segments of ``segment_duration`` seconds (frequency resolution 1/segment_duration),
    50 % overlap, linear detrending off (the indices have zero mean), density scaling.  Returns
    (f [Hz], P).  The time grid must be uniform.  A segment longer than the window is cut to the window, one
    shorter than 8 samples lengthened to 8 (Welch's method needs a few).
    """
    t, x = window(t, x, transient, caller="psd")
    if isinstance(segment_duration, bool) or not (isinstance(segment_duration, numbers.Real)
                                                  and math.isfinite(segment_duration) and segment_duration > 0.0):
        raise ValueError(f"psd: segment_duration = {segment_duration!r} s is not allowed; it must be a finite number "
                         f"> 0 [s]")
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6, atol=0.0):
        raise ValueError(f"psd: the time grid's steps ({float(dt.min())!r} to {float(dt.max())!r} s) are not "
                         f"allowed; the grid must be uniform")
    fs = 1.0 / dt[0]
    nperseg = min(x.size, max(8, int(round(segment_duration * fs))))
    return welch(x, fs=fs, window="hann", nperseg=nperseg, detrend=False, scaling="density")
