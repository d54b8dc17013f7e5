"""Indices of harmonic runs and gain curves.

* The steady-state first-harmonic amplitude at the known excitation frequency, by projection over an
  integer number of periods, with half the peak-to-peak value for comparison.
* The body (low-frequency) and wheel-hop (high-frequency) resonance peaks of a gain curve.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.integrate import trapezoid
from scipy.optimize import minimize_scalar
from scipy.signal import find_peaks

from .rms import window

__all__ = ["HarmonicAmplitude", "Peak", "ResonancePeaks", "harmonic_amplitude", "resonance_peaks"]


@dataclass(frozen=True)
class HarmonicAmplitude:
    """Steady-state response at one frequency: first-harmonic phasor and half peak-to-peak.

    ``phasor`` C is such that x(t) ~ Re(C exp(j 2 pi f t)) (the convention of :class:`analytical.Gains`,
    so C / X0 is directly the gain for the road X0 cos(2 pi f t)).
    """

    phasor: complex
    half_peak_to_peak: float
    periods: int

    @property
    def amplitude(self) -> float:
        """|C|, the first-harmonic amplitude."""
        return abs(self.phasor)


def harmonic_amplitude(t, x, frequency: float, periods: int | None = None) -> HarmonicAmplitude:
    """First harmonic of x at ``frequency`` [Hz] over the last ``periods`` whole periods of the series.

    C = (2/T_w) integral x(t) exp(-j 2 pi f t) dt over the window [t_end - n/f, t_end] (trapezoidal
    rule; the window start is linearly interpolated, so the window is exactly n periods even when the
    grid does not divide the period: on an aligned uniform grid the rule is spectrally accurate for a
    periodic signal, otherwise O(h^2)).  ``periods=None`` takes as many as fit after the first half of
    the series (the second half as steady state).  The half peak-to-peak value over the same window
    includes the higher harmonics that the projection removes.
    """
    caller = "harmonic_amplitude"
    t, x = window(t, x, 0.0, caller=caller)   # the series' shape checked, nothing left out
    if isinstance(frequency, bool) or not (isinstance(frequency, numbers.Real) and math.isfinite(frequency)
                                           and frequency > 0.0):
        raise ValueError(f"{caller}: frequency = {frequency!r} Hz is not allowed; it must be finite and > 0")
    period = 1.0 / frequency
    span = float(t[-1] - t[0])
    if periods is None:
        periods = int(math.floor(0.5 * span / period))
    if isinstance(periods, bool) or not isinstance(periods, numbers.Integral) or periods < 1 \
            or periods * period > span * (1.0 + 1e-12):
        raise ValueError(f"{caller}: periods = {periods!r} is not allowed; the series spans {span!r} s, which "
                         f"holds at most {int(span / period)} whole periods of {period!r} s (an integer >= 1)")
    start = t[-1] - periods * period
    inside = t > start
    tw = np.concatenate(([start], t[inside]))
    xw = np.concatenate(([np.interp(start, t, x)], x[inside]))
    phasor = 2.0 / (periods * period) * trapezoid(xw * np.exp(-2j * math.pi * frequency * tw), tw)
    return HarmonicAmplitude(phasor=complex(phasor), half_peak_to_peak=0.5 * float(np.ptp(xw)), periods=periods)


@dataclass(frozen=True)
class Peak:
    """A resonance peak: frequency [Hz] and gain value there."""

    frequency: float
    value: float


@dataclass(frozen=True)
class ResonancePeaks:
    """The body (low) and wheel-hop (high) peaks and the minimum (anti-resonance) separating their bands."""

    low: Peak
    high: Peak
    split_frequency: float


def _refine(f: np.ndarray, g: np.ndarray, i: int) -> Peak:
    """Maximum of the interpolating polynomial through (ln f, ln g) on up to 7 samples around peak i.

    Degree 6 on 7 points (fewer near the ends of the sweep); the maximum is searched between the
    neighbours of i.  Working in logarithms makes the resonance shape close to a low-order polynomial.
    """
    lo, hi = max(0, i - 3), min(f.size, i + 4)
    u, v = np.log(f[lo:hi]) - math.log(f[i]), np.log(g[lo:hi])
    coeffs = np.polyfit(u, v, u.size - 1)
    best = minimize_scalar(lambda x: -np.polyval(coeffs, x), bounds=(u[i - lo - 1], u[i - lo + 1]),
                           method="bounded", options={"xatol": 1e-10})
    return Peak(float(f[i] * math.exp(best.x)), float(math.exp(-best.fun)))


def resonance_peaks(f, gain) -> ResonancePeaks:
    """Body and wheel-hop peaks of a gain curve sampled at increasing frequencies f [Hz].

    ``gain`` may be complex (its modulus is used).  The two most prominent local maxima delimit the
    bands; the split is the smallest gain between them (the anti-resonance), so no frequency is
    hard-coded.  Each band's peak is its highest interior local maximum (never an end of the sweep,
    where e.g. the wheel load tends to kt), refined on a local degree-6 interpolating polynomial in
    (ln f, ln |gain|).  On a log grid of 100 points per decade the refined peaks of the quarter-car
    curves were within 1e-5 relative in frequency and 5e-6 in value of a brute-force maximum (typically
    1e-6 and 5e-8; the larger errors for a lightly damped peak).
    Raises ValueError if the curve has fewer than two interior local maxima.
    """
    caller = "resonance_peaks"
    f = np.asarray(f, dtype=float)
    g = np.abs(np.asarray(gain))
    if f.shape != g.shape or f.ndim != 1 or f.size < 3 or np.any(np.diff(f) <= 0.0) or f[0] <= 0.0:
        raise ValueError(f"{caller}: f = {np.array2string(f, threshold=6)} Hz with {g.size} gain(s) is not allowed; "
                         f"f must be a 1-D array of at least 3 increasing positive frequencies with one gain per "
                         f"frequency")
    if np.any(g <= 0.0) or not np.all(np.isfinite(g)):
        bad = np.flatnonzero(~(np.isfinite(g) & (g > 0.0)))
        raise ValueError(f"{caller}: the gain at f = {float(f[bad[0]])!r} Hz is {float(g[bad[0]])!r} (and "
                         f"{bad.size - 1} more); "
                         f"the gains must be finite and nonzero")
    peaks, props = find_peaks(g, prominence=0.0)
    if peaks.size < 2:
        raise ValueError(f"{caller}: the gain curve has {peaks.size} interior local maximum(s) between {f[0]:g} and "
                         f"{f[-1]:g} Hz; two (body and wheel hop) are needed")
    first, second = np.sort(peaks[np.argsort(props["prominences"])[-2:]])
    split = first + int(np.argmin(g[first:second + 1]))
    low = max((i for i in peaks if i < split), key=lambda i: g[i])
    high = max((i for i in peaks if i > split), key=lambda i: g[i])
    return ResonancePeaks(low=_refine(f, g, low), high=_refine(f, g, high), split_frequency=float(f[split]))
