"""Road holding: how much and how often the tyre unloads.

The tyre carries the static load ``(m1 + m2) g`` plus the compression ``kt (x0 - x2)``; the harness's
wheel dynamic load is ``WDL = kt (x2 - x0)``, so the total tyre force is ``(m1 + m2) g - WDL`` and the
tyre would lift off (the model's linear tyre pulls instead) whenever ``WDL > (m1 + m2) g``.  Two indices:

* the dynamic load coefficient ``DLC = RMS(WDL) / ((m1 + m2) g)``;
* the lift-off fraction, the fraction of time with ``WDL > (m1 + m2) g``.

For a linear suspension (passive, or equal inertance ratios) on the Gaussian random road the stationary
WDL is Gaussian with zero mean and standard deviation sigma = the exact random-road RMS
(:func:`fosusp_fmu.analytical.random_rms`), so the lift-off probability is ``Q(1/DLC)``, Q the upper tail
of the standard normal (:func:`exact_road_holding`).  A simulated fraction is an average of correlated
samples; :func:`liftoff_fraction_standard_error` gives its sampling error for that Gaussian process from
the exact autocorrelation of WDL, which says how long a run must be to measure the fraction.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.special import erfc

from ..analytical import check_linear, linear_gains, random_rms
from .rms import stationary_rms, window
from ..roads import RandomRoad, check_random_road
from ..suspension import Suspension, check_suspension

__all__ = ["STANDARD_GRAVITY", "RoadHolding", "exact_road_holding", "exceedance_covariance", "gaussian_exceedance",
           "liftoff_fraction_standard_error", "road_holding", "static_wheel_load", "wheel_load_autocorrelation"]

STANDARD_GRAVITY = 9.80665
"""g [m/s^2] (the standard acceleration of gravity)."""


def static_wheel_load(s: Suspension) -> float:
    """(m1 + m2) g [N], the load the tyre carries at rest."""
    return (s.m1 + s.m2) * STANDARD_GRAVITY


@dataclass(frozen=True)
class RoadHolding:
    """Dynamic load coefficient RMS(WDL)/((m1+m2) g) [-] and lift-off fraction (WDL > (m1+m2) g) [-]."""

    dynamic_load_coefficient: float
    liftoff_fraction: float

    def as_dict(self) -> dict[str, float]:
        """Index name -> value."""
        return {"dynamic_load_coefficient": self.dynamic_load_coefficient, "liftoff_fraction": self.liftoff_fraction}


def road_holding(t, wheel_dynamic_load, s: Suspension, transient: float = 0.0, *,
                 caller: str = "road_holding") -> RoadHolding:
    """Road-holding indices of a WDL series [N] over the samples at t >= t[0] + transient (uniform grid).

    The lift-off fraction is the fraction of those samples with WDL > (m1 + m2) g.  Refusals name ``caller``.
    """
    check_suspension(s, caller)
    _, load = window(t, wheel_dynamic_load, transient, caller=caller)
    static = static_wheel_load(s)
    rms = stationary_rms(t, wheel_dynamic_load, transient, caller=caller)
    return RoadHolding(dynamic_load_coefficient=rms / static,
                       liftoff_fraction=float(np.mean(load > static)))


def gaussian_exceedance(level: float) -> float:
    """Q(level) = P(N(0, 1) > level)."""
    return 0.5 * float(erfc(level / math.sqrt(2.0)))


def _check_gaussian(s: Suspension, road: RandomRoad, caller: str) -> None:
    """The Gaussian wheel load the exact values need: a linear suspension on the random road, or a refusal
    from ``caller``."""
    check_linear(s, caller, "measure its lift-off with fosusp_fmu.indices.liftoff_interval (batch means) instead",
                 why=", whose wheel load is Gaussian")
    check_random_road(road, caller)


def exact_road_holding(s: Suspension, road: RandomRoad, *, caller: str = "exact_road_holding") -> RoadHolding:
    """Exact stationary indices of a linear suspension on the Gaussian random road: DLC and Q(1/DLC)."""
    _check_gaussian(s, road, caller)
    dlc = random_rms(s, road, caller=caller).wheel_dynamic_load / static_wheel_load(s)
    return RoadHolding(dynamic_load_coefficient=dlc, liftoff_fraction=gaussian_exceedance(1.0 / dlc))


_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(64)


def exceedance_covariance(level: float, correlation) -> np.ndarray:
    """Cov(1[X > level], 1[Y > level]) for standard normal X, Y with correlation ``correlation`` in [-1, 1].

    Plackett's identity d P(X > z, Y > z)/d rho = exp(-z^2/(1 + rho)) / (2 pi sqrt(1 - rho^2)) with the
    substitution rho = sin(theta) gives ``(1/2 pi) integral_0^asin(rho) exp(-z^2/(1 + sin theta)) d theta``,
    a smooth integrand, here by 64-point Gauss-Legendre quadrature (at rho = 1 it returns Q(z)(1 - Q(z))
    to 1e-15 for the levels of a few per cent lift-off).
    """
    rho = np.clip(np.asarray(correlation, dtype=float), -1.0, 1.0)
    if not np.all(np.abs(np.asarray(correlation, dtype=float)) <= 1.0 + 1e-12):
        raise ValueError(f"exceedance_covariance: correlation = {np.array2string(np.asarray(correlation), threshold=6)} "
                         f"is not allowed; correlations must lie in [-1, 1]")
    upper = np.arcsin(rho)[..., None]
    theta = 0.5 * upper * (_NODES + 1.0)
    integrand = np.exp(-level * level / (1.0 + np.sin(theta)))
    return (0.5 * upper[..., 0] * (integrand @ _WEIGHTS)) / (2.0 * math.pi)


def wheel_load_autocorrelation(s: Suspension, road: RandomRoad, step: float, lags: int, *,
                               caller: str = "wheel_load_autocorrelation") -> np.ndarray:
    """Exact autocorrelation rho(k step), k = 0 .. lags - 1, of the stationary WDL of a linear suspension.

    rho(tau) = integral_0^inf |H_WDL(f)|^2 G(f) cos(2 pi f tau) df / sigma^2, as a Riemann sum on the
    frequency grid f_j = j / (M step), j < M (M >= 2 lags, a power of 2; up to f = 1 / step) by one FFT;
    rho(0) = 1 by definition.  Neglected: the wrap-around of lags beyond M step / 2 and the spectrum above
    1 / step (0.3 % of the variance for the default suspension on class D at 15 m/s and a 1 ms step; at
    a 0.25 ms step rho changes by 1e-4).  Raises ValueError if that part exceeds 1 % of the variance
    (the step is too coarse for the wheel-hop band).  Refusals name ``caller``.
    """
    _check_gaussian(s, road, caller)
    if isinstance(lags, bool) or not (isinstance(lags, int) and lags >= 1):
        raise ValueError(f"{caller}: lags = {lags!r} is not allowed; it must be an integer >= 1")
    if isinstance(step, bool) or not (isinstance(step, numbers.Real) and math.isfinite(step) and step > 0.0):
        raise ValueError(f"{caller}: step = {step!r} s is not allowed; it must be a finite number > 0 [s]")
    size = 1 << max(1, (2 * lags - 1).bit_length())
    df = 1.0 / (size * step)
    f = df * np.arange(size)
    spectrum = np.abs(linear_gains(s, f, s.b_max).wheel_dynamic_load) ** 2 * road.psd(f)
    spectrum[0] = 0.0  # H_WDL vanishes at f = 0
    covariance = df * np.real(np.fft.fft(spectrum))[:lags]
    variance = random_rms(s, road, caller=caller).wheel_dynamic_load ** 2
    neglected = 1.0 - covariance[0] / variance
    if neglected > 0.01:
        raise ValueError(f"{caller}: step = {step!r} s is too coarse: {100 * neglected:.1f} % of the wheel-load variance "
                         f"lies above 1/step = {1.0 / step:g} Hz (at most 1 % allowed); use a smaller step")
    rho = covariance / variance
    rho[0] = 1.0
    return rho


def liftoff_fraction_standard_error(s: Suspension, road: RandomRoad, step: float, duration: float) -> float:
    """Standard deviation of the lift-off fraction measured over ``duration`` [s] of samples ``step`` apart.

    For a stationary Gaussian WDL sampled N times: Var = (1/N) sum_{|k| < N} (1 - |k|/N) c(k step), with
    c the indicator covariance :func:`exceedance_covariance` at the exact WDL autocorrelation
    (:func:`wheel_load_autocorrelation`) and level 1/DLC.  Needs a linear suspension.
    """
    caller = "liftoff_fraction_standard_error"
    _check_gaussian(s, road, caller)
    if not all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in (step, duration)) or not (
            math.isfinite(duration) and duration >= step > 0.0):
        raise ValueError(f"{caller}: step = {step!r} s and duration = {duration!r} s are not allowed; need "
                         f"0 < step <= duration, both finite")
    n = int(round(duration / step)) + 1
    level = 1.0 / exact_road_holding(s, road, caller=caller).dynamic_load_coefficient
    c = exceedance_covariance(level, wheel_load_autocorrelation(s, road, step, n, caller=caller))
    k = np.arange(n)
    variance = (c[0] + 2.0 * np.sum((1.0 - k[1:] / n) * c[1:])) / n
    return math.sqrt(variance)
