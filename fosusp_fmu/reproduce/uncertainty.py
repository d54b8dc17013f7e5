"""Confidence intervals for random-road RMS values by batch means, and paired comparisons.

A random-road record after the start-up transient is split into ``B`` equal batches.  The mean square
of each index over each batch is a nearly independent sample of the stationary mean square when a
batch is much longer than the correlation time of the response (the road's is 1/(2 pi 0.011 u),
0.7 s at 20 m/s; the suspension's is shorter), so the Student-t interval of their mean,
``mean +- t(B-1) s / sqrt(B)``, is a confidence interval for the mean square, and its square roots
bound the RMS (the square root is monotone).

Runs on the same road realisation (common random numbers) are compared batch by batch: the interval
of the mean of the paired batch differences decides whether one suspension's mean square is above
another's, which is far more precise than comparing two separate intervals.  The same holds for the
design objective J, formed batch by batch from the batch RMS values.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Sequence

import numpy as np
from scipy.stats import t as student_t

from ..indices import INDICES
from .settings import CONFIDENCE


def batch_mean_squares(x: np.ndarray, batches: int) -> np.ndarray:
    """Mean square of each of ``batches`` equal consecutive parts of ``x`` (a trailing remainder is dropped)."""
    if not (isinstance(batches, int) and batches >= 2):
        raise ValueError(f"batches = {batches!r} is not allowed; a confidence interval needs an integer >= 2")
    n = len(x) // batches
    if n < 2:
        raise ValueError(f"a record of {len(x)} samples cannot be split into {batches} batches of >= 2 samples")
    parts = np.asarray(x[: n * batches], dtype=float).reshape(batches, n)
    return np.mean(parts * parts, axis=1)


@dataclass(frozen=True)
class Interval:
    """An estimate with its confidence interval [low, high]."""

    value: float
    low: float
    high: float

    @property
    def half_width(self) -> float:
        """Half the interval's width."""
        return 0.5 * (self.high - self.low)

    def contains(self, x: float) -> bool:
        """Whether ``x`` lies in the interval."""
        return self.low <= x <= self.high

    def excludes_zero(self) -> bool:
        """Whether the interval lies wholly on one side of zero."""
        return self.low > 0.0 or self.high < 0.0

    def sign(self) -> int:
        """+1 or -1 when the interval excludes zero, else 0 (undecided)."""
        return 0 if not self.excludes_zero() else (1 if self.low > 0.0 else -1)

    def as_list(self) -> list:
        return [self.value, self.low, self.high]


def mean_interval(samples: Sequence[float]) -> Interval:
    """Student-t interval of the mean of independent samples at :data:`CONFIDENCE`."""
    x = np.asarray(samples, dtype=float)
    mean = float(np.mean(x))
    half = float(student_t.ppf(0.5 + 0.5 * CONFIDENCE, x.size - 1) * np.std(x, ddof=1) / math.sqrt(x.size))
    return Interval(mean, mean - half, mean + half)


def rms_interval(mean_squares: Sequence[float]) -> Interval:
    """RMS with its interval: the square roots of the mean-square interval (its lower end floored at 0)."""
    ms = mean_interval(mean_squares)
    return Interval(math.sqrt(ms.value), math.sqrt(max(ms.low, 0.0)), math.sqrt(ms.high))


def paired_difference(a: Sequence[float], b: Sequence[float]) -> Interval:
    """Interval of the mean of a - b over paired batches (common random numbers)."""
    return mean_interval(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))


def ratio_interval(a: Sequence[float], b: Sequence[float]) -> Interval:
    """Ratio of the means of a and b over paired batches, with its interval: 1 + d / mean(b) at the paired
    difference d of the batches and at its interval's ends (common random numbers)."""
    d, base = paired_difference(a, b), float(np.mean(b))
    return Interval(*(1.0 + x / base for x in (d.value, d.low, d.high)))


@dataclass(frozen=True)
class BatchRecord:
    """Per-batch mean squares of the three indices of one run: ``mean_squares[index]`` has one value per batch."""

    mean_squares: Dict[str, np.ndarray]

    @property
    def batches(self) -> int:
        return len(self.mean_squares[INDICES[0]])

    def rms(self, index: str) -> Interval:
        """RMS of one index over the whole record, with its batch-means interval."""
        return rms_interval(self.mean_squares[index])

    def batch_rms(self, index: str) -> np.ndarray:
        """RMS of one index within each batch."""
        return np.sqrt(self.mean_squares[index])

    def above(self, other: "BatchRecord", index: str) -> Interval:
        """Paired interval of this run's mean square minus ``other``'s (same road realisation)."""
        return paired_difference(self.mean_squares[index], other.mean_squares[index])

    def change(self, other: "BatchRecord", index: str) -> Interval:
        """Relative change [-] of this run's RMS against ``other``'s, with the paired interval (same road):
        the square root of the mean squares' :func:`ratio_interval`, less 1."""
        r = ratio_interval(self.mean_squares[index], other.mean_squares[index])
        return Interval(*(math.sqrt(max(x, 0.0)) - 1.0 for x in (r.value, r.low, r.high)))
