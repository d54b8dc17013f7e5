"""Ride comfort as ISO 2631-1 judges it: the Wk-weighted vertical acceleration a_w, VDV and crest factor.

People do not feel all frequencies alike: ISO 2631-1 (whole-body vibration) weights the vertical
acceleration with its curve Wk before taking the RMS.  Wk is a cascade of four analog filters, each
given by corner frequencies f [Hz] and quality factors Q (the standard's parameter table; ISO 8041
lists the same values)::

    band limiting, high-pass   Hh(s) = s^2 / (s^2 + w1 s/Q1 + w1^2)             f1 = 0.4 Hz, Q1 = 1/sqrt 2
    band limiting, low-pass    Hl(s) = w2^2 / (s^2 + w2 s/Q2 + w2^2)            f2 = 100 Hz, Q2 = 1/sqrt 2
    acceleration-velocity      Ht(s) = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)  f3 = f4 = 12.5 Hz, Q4 = 0.63
      transition
    upward step                Hs(s) = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2)
                                                                                f5 = 2.37 Hz, Q5 = 0.91,
                                                                                f6 = 3.35 Hz, Q6 = 0.91

with w = 2 pi f and Wk = Hh Hl Ht Hs (overall gain 1).  The band limits make the weighting a band-pass
from about 0.4 to 100 Hz; the transition makes it proportional to velocity above 12.5 Hz (falling like
1/f); the upward step lifts the gain from (f5/f6)^2 ~ 0.5 below 2 Hz to 1 above 4 Hz, where the body is
most sensitive (peak 1.054 near 6 Hz).  :func:`wk_response` is this exact analog response; the
standard's table of weighting factors at the one-third-octave centres (0.5-80 Hz, three significant
figures) follows from it at the nominal centre frequencies to within one unit of the last printed digit.

Time domain (:func:`weighted_acceleration`): each section is discretised by the bilinear transform
prewarped at its own corner frequency (f1, f2, f4, and sqrt(f5 f6) for the step) and the four
second-order sections run in cascade from a zero state.  At a 1 ms step (Nyquist 500 Hz) the digital
gain equals |Wk| to within 5e-5 relative up to 10 Hz, 0.51 % at 50 Hz and 1.4 % at 80 Hz (3.3 % at
the 100 Hz band limit); above it the bilinear transform maps the low-pass zero at infinity onto the Nyquist
frequency, so the digital gain falls below |Wk| (where |Wk| < 0.09), and the largest absolute gain
error anywhere up to 500 Hz is 0.5 % of the peak weighting (near 160 Hz).

Start-up: the zero initial state is exact for a series that starts from rest (zero before t[0]).  The
slowest mode of the cascade (the 0.4 Hz high-pass) decays like exp(-1.78 t), so the weighted response
to whatever happened before the averaging window has fallen by a factor 1e-3 after
:data:`SETTLING_TIME` = 3.9 s; the indices are therefore computed over t >= t[0] + transient with a
transient of at least that much by default.

Indices over that window: a_w = RMS of the weighted acceleration [m/s^2]; the vibration dose value
VDV = (integral a_w(t)^4 dt)^(1/4) [m/s^1.75], which keeps the weight of rare peaks; the crest factor
max |a_w(t)| / a_w.  The standard's basic (RMS) method suffices while the crest factor is at most 9;
above it the VDV should be reported as well.  Here the input is the body (floor) acceleration of the
quarter car; a seat, if any, is not modelled.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np
from scipy.integrate import trapezoid
from scipy.signal import bilinear, sosfilt

from .rms import stationary_rms, window

__all__ = ["COMFORT_SCALE", "CREST_FACTOR_LIMIT", "F1", "F2", "F3", "F4", "F5", "F6", "Q1", "Q2", "Q4", "Q5", "Q6",
           "SECTIONS", "SETTLING_TIME", "SLOWEST_DECAY_RATE", "ComfortIndices", "comfort_indices", "comfort_reaction",
           "weighted_acceleration", "weighted_rms", "wk_response", "wk_sos"]

_TWO_PI = 2.0 * math.pi

F1, Q1 = 0.4, 1.0 / math.sqrt(2.0)
F2, Q2 = 100.0, 1.0 / math.sqrt(2.0)
F3, F4, Q4 = 12.5, 12.5, 0.63
F5, Q5, F6, Q6 = 2.37, 0.91, 3.35, 0.91
"""The standard's Wk parameters [Hz, -]: band limits, acceleration-velocity transition, upward step."""


def _analog_sections() -> Tuple[Tuple[list, list, float], ...]:
    """(numerator, denominator, prewarp frequency [Hz]) of each section, polynomials in s, highest power first."""
    w1, w2, w3, w4, w5, w6 = (_TWO_PI * f for f in (F1, F2, F3, F4, F5, F6))
    return (
        ([1.0, 0.0, 0.0], [1.0, w1 / Q1, w1 * w1], F1),
        ([w2 * w2], [1.0, w2 / Q2, w2 * w2], F2),
        ([w4 * w4 / w3, w4 * w4], [1.0, w4 / Q4, w4 * w4], F4),
        ([1.0, w5 / Q5, w5 * w5], [1.0, w6 / Q6, w6 * w6], math.sqrt(F5 * F6)),
    )


SECTIONS = _analog_sections()

SLOWEST_DECAY_RATE = min(float(-np.max(np.roots(den).real)) for _, den, _ in SECTIONS)
"""Decay rate [1/s] of the slowest mode of the Wk cascade (the 0.4 Hz high-pass: 1.78 1/s)."""

SETTLING_TIME = math.log(1e3) / SLOWEST_DECAY_RATE
"""Time [s] after which the filter's memory of its start has decayed by a factor 1e-3 (3.9 s)."""

CREST_FACTOR_LIMIT = 9.0
"""Largest crest factor for which the standard's basic RMS method suffices (VDV is asked for above)."""

COMFORT_SCALE = (
    (0.0, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.5, "fairly uncomfortable"),
    (0.8, "uncomfortable"),
    (1.25, "very uncomfortable"),
    (2.0, "extremely uncomfortable"),
)
"""Lower bound of a_w [m/s^2] of each reaction of the standard's comfort scale, mildest first.

The standard's bands overlap (0.315-0.63, 0.5-1, 0.8-1.6, 1.25-2.5, above 2): a value in two bands
gets the more severe one, so each label starts at its band's lower bound (see :func:`comfort_reaction`).
"""


def wk_response(f) -> np.ndarray:
    """Exact complex frequency response Wk(j 2 pi f) of the analog weighting at f [Hz] (|Wk| is the weighting)."""
    s = 1j * _TWO_PI * np.asarray(f, dtype=float)
    response = np.ones_like(s)
    for num, den, _ in SECTIONS:
        response = response * np.polyval(num, s) / np.polyval(den, s)
    return response


def wk_sos(step: float, *, caller: str = "wk_sos") -> np.ndarray:
    """Second-order sections (scipy ``sos`` layout) of the digital Wk filter for sampling step ``step`` [s].

    Bilinear transform of each analog section with prewarping at its corner frequency fp: the
    transform at the effective rate fp pi / tan(pi fp step) instead of 1/step makes the digital
    response equal the analog one exactly at fp.  The step must put the Nyquist frequency above the
    100 Hz band limit (step < 5 ms); a refusal names ``caller``.
    """
    if not (math.isfinite(step) and 0.0 < step < 1.0 / (2.0 * F2)):
        raise ValueError(f"{caller}: step = {step!r} s is not allowed; the Wk filter needs 0 < step < {1.0 / (2.0 * F2)!r} s "
                         f"(Nyquist frequency above the {F2:g} Hz band limit)")
    rows = []
    for num, den, fp in SECTIONS:
        rate = math.pi * fp / math.tan(math.pi * fp * step)
        b, a = bilinear(num, den, fs=rate)
        b = np.pad(b, (3 - b.size, 0))
        rows.append(np.concatenate((b / a[0], a / a[0])))
    return np.array(rows)


def _uniform_step(t: np.ndarray, caller: str) -> float:
    """The step of a uniform time grid (equal steps to 1e-6 relative), or ValueError from ``caller``."""
    dt = np.diff(t)
    if dt.size == 0 or not (dt[0] > 0.0 and np.allclose(dt, dt[0], rtol=1e-6, atol=0.0)):
        shown = f"{float(dt.min())!r} to {float(dt.max())!r} s" if dt.size else "none"
        raise ValueError(f"{caller}: the time grid's steps ({shown}) are not allowed; the Wk weighting needs at "
                         f"least 2 samples on a uniform, increasing time grid")
    return float(dt[0])


def weighted_acceleration(t, acceleration, *, caller: str = "weighted_acceleration") -> np.ndarray:
    """The Wk-weighted acceleration [m/s^2] of a vertical acceleration series sampled on a uniform grid t [s].

    The filter starts from a zero state (the series is taken to start from rest); see the module
    docstring for its accuracy and start-up transient.  Refusals name ``caller``, the function the user called.
    """
    t = np.asarray(t, dtype=float)
    acceleration = np.asarray(acceleration, dtype=float)
    if t.shape != acceleration.shape or t.ndim != 1:
        raise ValueError(f"{caller}: time and acceleration must be 1-D arrays of equal length, got shapes {t.shape} "
                         f"and {acceleration.shape}")
    if not np.all(np.isfinite(acceleration)):
        raise ValueError(f"{caller}: acceleration has {np.count_nonzero(~np.isfinite(acceleration))} non-finite "
                         f"value(s); the Wk weighting needs finite samples")
    return sosfilt(wk_sos(_uniform_step(t, caller), caller=caller), acceleration)


def weighted_rms(t, acceleration, transient: float = SETTLING_TIME) -> float:
    """a_w [m/s^2]: RMS of the Wk-weighted acceleration over t >= t[0] + transient (see :func:`comfort_indices`)."""
    return stationary_rms(t, weighted_acceleration(t, acceleration, caller="weighted_rms"), transient,
                          caller="weighted_rms")


def comfort_reaction(a_w: float) -> str:
    """The standard's likely comfort reaction to a weighted RMS acceleration a_w [m/s^2].

    Rule for the overlapping bands: the most severe reaction whose band contains a_w, i.e. the label
    changes at 0.315, 0.5, 0.8, 1.25 and 2 m/s^2 (a value on a boundary gets the more severe label).
    """
    if not (math.isfinite(a_w) and a_w >= 0.0):
        raise ValueError(f"comfort_reaction: a_w = {a_w!r} m/s^2 is not allowed; it must be finite and >= 0")
    return [label for bound, label in COMFORT_SCALE if a_w >= bound][-1]


@dataclass(frozen=True)
class ComfortIndices:
    """ISO 2631-1 indices of one vertical acceleration series over its averaging window.

    ``a_w`` [m/s^2] weighted RMS, ``vdv`` [m/s^1.75] vibration dose value over the window of
    ``duration`` [s], ``crest_factor`` [-] peak |weighted acceleration| / a_w (NaN for an all-zero
    series, where it is undefined), ``reaction`` the comfort scale's label for a_w.
    """

    a_w: float
    vdv: float
    crest_factor: float
    duration: float
    reaction: str

    @property
    def basic_method_sufficient(self) -> bool:
        """True if the crest factor is at most 9 (the RMS a_w alone describes the exposure)."""
        return self.crest_factor <= CREST_FACTOR_LIMIT

    def as_dict(self) -> dict:
        """Index name -> value (with the comfort label and whether the RMS method suffices)."""
        return {"a_w": self.a_w, "vdv": self.vdv, "crest_factor": self.crest_factor, "duration": self.duration,
                "reaction": self.reaction, "basic_method_sufficient": self.basic_method_sufficient}


def comfort_indices(t, acceleration, transient: float = SETTLING_TIME, *,
                    caller: str = "comfort_indices") -> ComfortIndices:
    """a_w, VDV, crest factor and comfort label of a vertical acceleration series [m/s^2] on a uniform grid t.

    The whole series is weighted from a zero state; the indices use the samples at t >= t[0] + transient
    (default :data:`SETTLING_TIME`, the filter's own start-up; use at least the transient of the run as
    well).  VDV is the trapezoidal integral of a_w(t)^4 over that window, to the power 1/4.  Refusals name
    ``caller`` (this function, or :func:`~fosusp_fmu.indices.combined.run_indices`).
    """
    weighted = weighted_acceleration(t, acceleration, caller=caller)
    a_w = stationary_rms(t, weighted, transient, caller=caller)
    window_t, window_a = window(t, weighted, transient, caller=caller)
    vdv = float(trapezoid(window_a ** 4, window_t)) ** 0.25
    peak = float(np.max(np.abs(window_a)))
    crest = peak / a_w if a_w > 0.0 else math.nan
    return ComfortIndices(a_w=a_w, vdv=vdv, crest_factor=crest, duration=float(window_t[-1] - window_t[0]),
                          reaction=comfort_reaction(a_w))
