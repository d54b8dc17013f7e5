"""Adaptive Gauss quadrature of several integrands at once, each round one vectorised evaluation.

The exact random-road RMS integrates ``|H(f)|^2 G(f)`` for three indices over many frequency pieces.  Driving
scipy's ``quad`` one point at a time cost about 0.1 s per suspension (thousands of scalar numpy calls), and
the report needs it for over a hundred suspensions.  Here every interval that still needs work is evaluated
in one call of the integrand on an array of points, so a whole integral takes a handful of calls.

The rule on an interval is the 21-point Gauss-Legendre rule; its error is estimated by the 10-point rule
on the same interval (|G21 - G10| bounds the 10-point rule's error, which for a smooth integrand is many
orders of magnitude above the 21-point rule's: the estimate is conservative).  The refinement is global, as
in QUADPACK: while the estimated errors add up to more than ``rtol`` of an integrand's total, the intervals
with the largest errors (in units of that tolerance, the worst integrand counting) are bisected, as many as
it takes for the others' errors to add up to at most half the tolerance, all of them in the same round.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.polynomial.legendre import leggauss

__all__ = ["integrate"]

_FINE = leggauss(21)
_COARSE = leggauss(10)
MAX_ROUNDS = 60
"""Rounds of bisection before :func:`integrate` gives up (an interval may then be 2^-60 of its piece)."""
MAX_INTERVALS = 20_000
"""Intervals before :func:`integrate` gives up (an integrand that never settles would double them each round;
the exact RMS of a suspension takes 30 to 70)."""


def integrate(integrand: Callable[[np.ndarray], np.ndarray], edges, rtol: float = 1e-12) -> np.ndarray:
    """The integrals over [edges[0], edges[-1]] of the rows of ``integrand(x)``, to ``rtol`` relative each.

    ``integrand`` maps a 1-D array of points to an array of shape (integrands, points); ``edges`` are finite,
    increasing breakpoints (at least two) where the integrand changes character.  The relative tolerance is on
    each integrand's total, so it is meant for integrands that do not change sign (a mean square).  Raises ValueError for bad edges or ``rtol`` and
    ArithmeticError when an integrand is not finite or the tolerance is not met within :data:`MAX_ROUNDS`
    rounds of bisection and :data:`MAX_INTERVALS` intervals.
    """
    edges = np.asarray(edges, dtype=float)
    if edges.ndim != 1 or edges.size < 2 or not np.all(np.isfinite(edges)) or np.any(np.diff(edges) <= 0.0):
        raise ValueError(f"integrate: edges = {edges!r} is not allowed; they must be at least two finite, strictly "
                         f"increasing numbers")
    if not (np.isfinite(rtol) and rtol > 0.0):
        raise ValueError(f"integrate: rtol = {rtol!r} is not allowed; it must be a finite number > 0")
    lo, hi = edges[:-1], edges[1:]
    fine, error = _rules(integrand, lo, hi)
    for _ in range(MAX_ROUNDS):
        total = fine.sum(axis=1)
        tolerance = rtol * np.abs(total)
        if np.all(error.sum(axis=1) <= tolerance):
            return total
        with np.errstate(divide="ignore", invalid="ignore"):
            scaled = np.where(error > 0.0, error / tolerance[:, None], 0.0).max(axis=0)
        order = np.argsort(scaled)   # smallest first: keep the smallest whose sum stays within half the tolerance
        keep = order[:np.searchsorted(np.cumsum(scaled[order]), 0.5, side="right")]
        split = np.setdiff1d(np.arange(lo.size), keep, assume_unique=True)
        if lo.size + split.size > MAX_INTERVALS:
            break
        mid = 0.5 * (lo[split] + hi[split])
        new_lo, new_hi = np.concatenate((lo[split], mid)), np.concatenate((mid, hi[split]))
        new_fine, new_error = _rules(integrand, new_lo, new_hi)
        lo, hi = np.concatenate((lo[keep], new_lo)), np.concatenate((hi[keep], new_hi))
        fine = np.concatenate((fine[:, keep], new_fine), axis=1)
        error = np.concatenate((error[:, keep], new_error), axis=1)
    raise ArithmeticError(f"integrate: the relative tolerance {rtol:g} was not met with {lo.size} intervals of "
                          f"[{edges[0]:g}, {edges[-1]:g}] (at most {MAX_ROUNDS} rounds of bisection and "
                          f"{MAX_INTERVALS} intervals)")


def _rules(integrand: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray):
    """The 21-point estimates on the intervals [lo, hi] and their error estimates |G21 - G10| (both of shape
    (integrands, intervals)), from one call of ``integrand``."""
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    points = [mid[:, None] + half[:, None] * nodes[None, :] for nodes, _ in (_FINE, _COARSE)]
    values = np.asarray(integrand(np.concatenate([p.ravel() for p in points])), dtype=float)
    if not np.all(np.isfinite(values)):
        raise ArithmeticError("integrate: the integrand is not finite at some point of the interval "
                              f"[{lo.min():g}, {hi.max():g}]")
    n = lo.size * _FINE[0].size
    fine = values[:, :n].reshape(values.shape[0], lo.size, -1) @ _FINE[1] * half
    coarse = values[:, n:].reshape(values.shape[0], lo.size, -1) @ _COARSE[1] * half
    return fine, np.abs(fine - coarse)
