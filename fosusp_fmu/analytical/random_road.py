"""Exact stationary RMS of the linear quarter car on the ISO 8608 (Ornstein-Uhlenbeck) random road.

:func:`random_rms` integrates the frequency response against the road PSD (any mu); :func:`lyapunov_rms`
solves a Lyapunov equation for the integer-order cases.  Both give the exact values the random-road
indices are checked against.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.linalg import solve_continuous_lyapunov

from ..performance import INDICES, IndexRMS
from ..roads import RandomRoad, check_random_road
from ..suspension import Suspension
from .linear import check_linear, linear_gains
from .quadrature import integrate

__all__ = ["lyapunov_rms", "random_rms"]


_BREAKS = np.geomspace(1e-2, 1e3, 16)
"""Quadrature breakpoints [Hz]: pieces of a factor 2.15 over the dynamics, then [0, 0.01] and [1e3, inf)."""
RELATIVE_TOLERANCE = 1e-12
"""Relative tolerance of each of the two quadratures (the pieces up to 1e3 Hz, the tail above) on each index's
mean square (:func:`fosusp_fmu.analytical.quadrature.integrate`)."""


def random_rms(s: Suspension, road: RandomRoad, *, caller: str = "random_rms") -> IndexRMS:
    """Exact stationary RMS of the three indices of the linear model on the OU random road.

    ``RMS^2 = integral_0^inf |H(j 2 pi f)|^2 G(f) df`` with H from :func:`linear_gains` (any mu, constant
    inertance b_max) and G the one-sided road PSD ``road.psd`` (so the road's convention is honoured).

    Convergence: G ~ f^-2 at high f.  H_SDD = -kt m1 s^2/Den ~ f^-2, H_BA = s^2 X1 ~ f^(mu-2) for mu < 2 (f^-1
    for lambda = 0) and tends to the constant kt b/(m1 m2 + b (m1 + m2)) for mu = 2, H_WDL = kt (X2 - 1) tends
    to -kt (the wheel stands still while the road moves).  The integrands therefore decay at least like
    f^-2, and the tail [1e3 Hz, inf) is integrated exactly after the substitution f = 1e3 / t, t in (0, 1]
    (no truncation; the integrand in t stays bounded).  At low f every H vanishes like f^2 while G stays finite.
    The integral is split into [0, 0.01] and pieces of a factor 2.15 up to 1e3 Hz, then the tail, the three
    indices at once by the vectorised adaptive Gauss rule of :func:`fosusp_fmu.analytical.quadrature.integrate`
    to a relative tolerance of :data:`RELATIVE_TOLERANCE` on each part; against the exact Lyapunov solution
    (:func:`lyapunov_rms`) the result agreed to better than 1e-12 relative in every case tried, and with
    scipy's adaptive ``quad`` on the same pieces (1e-11 per piece, 35 times slower) to 5e-16.
    Raises ValueError for a switching suspension and TypeError for another road than a :class:`RandomRoad`,
    naming ``caller`` (the public function the user called).
    """
    check_linear(s, caller, "its random-road RMS has no closed form; measure it with "
                            "fosusp_fmu.indices.rms_interval (batch means)")
    check_random_road(road, caller)

    def integrand(f: np.ndarray) -> np.ndarray:
        gains = linear_gains(s, f)
        return np.abs([getattr(gains, name) for name in INDICES]) ** 2 * road.psd(f)

    def tail(t: np.ndarray) -> np.ndarray:   # f = F / t on t in (0, 1]: df = F / t^2 dt
        return integrand(_BREAKS[-1] / t) * (_BREAKS[-1] / t ** 2)

    mean_squares = (integrate(integrand, np.concatenate(([0.0], _BREAKS)), RELATIVE_TOLERANCE)
                    + integrate(tail, [0.0, 1.0], RELATIVE_TOLERANCE))
    return IndexRMS(*(math.sqrt(v) for v in mean_squares))


def lyapunov_rms(s: Suspension, road: RandomRoad) -> IndexRMS:
    """Exact stationary RMS for the integer-order linear cases (mu = 2, or no inerter b_max = 0).

    State z = (x1, x2, v1, v2, x0).  The inerter is an added mass: M = [[m1 + b, -b], [-b, m2 + b]],
    M q'' + C q' + K q = (0, kt) x0 with C = c [[1, -1], [-1, 1]], K = [[k1, -k1], [-k1, k1 + kt]], and the road
    x0' = -a x0 + g w, E[w w] = q delta.  The stationary covariance P solves A P + P A^T + q B B^T = 0
    (``scipy.linalg.solve_continuous_lyapunov``, Bartels-Stewart); each index is a row c of the state
    (BA = first acceleration row, SDD = x1 - x2, WDL = kt (x2 - x0)) and its variance c P c^T.
    Raises ValueError for other cases (use :func:`random_rms`).
    """
    check_random_road(road, "lyapunov_rms")
    if not s.is_linear or not (s.mu == 2.0 or s.b_max == 0.0):
        raise ValueError(f"lyapunov_rms needs a linear suspension with mu = 2 or lambda_max = 0 "
                         f"(got mu = {s.mu!r}, lambda_max = {s.lambda_max!r}, lambda_min = {s.lambda_min!r}, "
                         f"control = {s.control!r}); use random_rms")
    b = s.b_max if s.mu == 2.0 else 0.0
    mass = np.array([[s.m1 + b, -b], [-b, s.m2 + b]])
    damping = s.c * np.array([[1.0, -1.0], [-1.0, 1.0]])
    stiffness = np.array([[s.k1, -s.k1], [-s.k1, s.k1 + s.kt]])
    inv_mass = np.linalg.inv(mass)
    a = np.zeros((5, 5))
    a[0:2, 2:4] = np.eye(2)
    a[2:4, 0:2] = -inv_mass @ stiffness
    a[2:4, 2:4] = -inv_mass @ damping
    a[2:4, 4] = inv_mass @ np.array([0.0, s.kt])
    a[4, 4] = -road.decay_rate
    noise = np.zeros((5, 5))
    noise[4, 4] = road.intensity * road.noise_gain ** 2
    cov = solve_continuous_lyapunov(a, -noise)
    rows = np.array([a[2], [1.0, -1.0, 0.0, 0.0, 0.0], [0.0, s.kt, 0.0, 0.0, -s.kt]])
    return IndexRMS(*(math.sqrt(v) for v in np.einsum("ij,jk,ik->i", rows, cov, rows)))
