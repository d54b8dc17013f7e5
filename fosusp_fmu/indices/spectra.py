"""One-sided power spectral density of an index after the transient, by Welch's method."""
from __future__ import annotations

import math
import numbers

import numpy as np
from scipy.signal import welch

from .rms import window

__all__ = ["psd", "batch_psd"]


def psd(t, x, transient: float = 0.0, segment_duration: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD [unit^2/Hz] of x after the transient, by Welch's method.

    Hann window, segments of ``segment_duration`` seconds (frequency resolution 1/segment_duration),
    50 % overlap, linear detrending off (the indices have zero mean), density scaling.  Returns
    (f [Hz], P).  The time grid must be uniform.  A segment longer than the window is cut to the window, one
    shorter than 8 samples lengthened to 8 (Welch's method needs a few).
    """
    t, x = window(t, x, transient, caller="psd")
    _check_segment(segment_duration, "psd")
    return _welch(x, _sample_rate(t, "psd"), segment_duration)


def batch_psd(t, x, batches: int, segment_duration: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """The PSD :func:`psd` gives of each of ``batches`` equal consecutive parts of x (a trailing remainder is
    dropped; no transient is cut): returns (f [Hz], P) with one row of P per part.  One Welch call over
    all parts, not one per part: SciPy's per-call set-up cost more than the spectra themselves."""
    t, x = window(t, x, 0.0, caller="batch_psd")
    if isinstance(batches, bool) or not (isinstance(batches, (int, np.integer)) and 1 <= batches <= x.size // 2):
        raise ValueError(f"batch_psd: batches = {batches!r} is not allowed; it must be an integer from 1 to "
                         f"{x.size // 2} (half the {x.size} samples)")
    _check_segment(segment_duration, "batch_psd")
    n = x.size // batches
    return _welch(x[:batches * n].reshape(batches, n), _sample_rate(t[:n], "batch_psd"), segment_duration)


def _check_segment(segment_duration, caller: str) -> None:
    """ValueError from ``caller`` unless the segment duration is a finite number > 0."""
    if isinstance(segment_duration, bool) or not (isinstance(segment_duration, numbers.Real)
                                                  and math.isfinite(segment_duration) and segment_duration > 0.0):
        raise ValueError(f"{caller}: segment_duration = {segment_duration!r} s is not allowed; it must be a finite "
                         f"number > 0 [s]")


def _sample_rate(t: np.ndarray, caller: str) -> float:
    """1 / the step of the uniform grid ``t``; ValueError from ``caller`` for a grid that is not uniform."""
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6, atol=0.0):
        raise ValueError(f"{caller}: the time grid's steps ({float(dt.min())!r} to {float(dt.max())!r} s) are not "
                         f"allowed; the grid must be uniform")
    return 1.0 / dt[0]


def _welch(x: np.ndarray, fs: float, segment_duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Welch's estimate along the last axis of ``x`` with the settings :func:`psd` states."""
    nperseg = min(x.shape[-1], max(8, int(round(segment_duration * fs))))
    return welch(x, fs=fs, window="hann", nperseg=nperseg, detrend=False, scaling="density", axis=-1)
