"""Confidence intervals of random-road indices: RMS, a_w, lift-off, and paired changes (ratio and J).

The method is batch means.  A random-road record after the start-up transient is split into ``B`` equal
batches.  The mean square of an index over each batch is a nearly independent sample of the stationary
mean square when a batch is much longer than the correlation time of the response (the road's is
1/(2 pi 0.011 u), 0.7 s at 20 m/s; the suspension's is shorter; the default batches of
:func:`~fosusp_fmu.indices.control_variate.batches_for` last at least 5 s), so the Student-t interval of
their mean, ``mean +- t(B-1) s / sqrt(B)``, is a confidence interval for the mean square, and its square
roots bound the RMS (the square root is monotone).  The same holds for any average over the record: the
ISO 2631-1 a_w (the mean square of the weighted acceleration) and the lift-off fraction (the mean of the
indicator WDL > (m1 + m2) g).

Runs on the same road record (common random numbers) are compared batch by batch: the interval of the mean
of the paired batch differences decides whether one suspension's mean square is above another's, which is
far more precise than comparing two separate intervals.  The ratio of two RMS values and the design
objective J (formed batch by batch from the batch RMS values against a reference run) are compared the
same way.

Where the runs allow it, :func:`~fosusp_fmu.indices.control_variate.controlled_index` gives a much
narrower interval for the same record: a linear suspension on the same record, whose mean square is known
exactly, corrects the estimate (regression-adjusted control variates with batch means).

Functions taking runs take :class:`~fosusp_fmu.fmi.result.Result` objects (or any mapping with ``time``
and the outputs), ``transient`` [s] (the start-up left out), ``batches`` (default: as many batches of at
least 5 s as fit, at most 20) and ``confidence`` (default :data:`CONFIDENCE`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Mapping, Optional, Sequence

import numpy as np
from scipy.stats import t as _student_t

from ..performance import INDICES
from ..suspension import Suspension, check_suspension
from .comfort import SETTLING_TIME, weighted_acceleration
from .control_variate import batches_for
from .rms import batch_mean_squares, batch_means, check_confidence
from .road_holding import static_wheel_load
from .rms import run_series, same_record, window

__all__ = ["CONFIDENCE", "OBJECTIVE_TERMS", "BatchRecord", "Interval", "a_w_interval", "batch_mean_squares",
           "batch_means", "check_confidence", "liftoff_interval", "mean_interval", "objective_change",
           "objective_interval", "paired_difference", "ratio_interval", "rms_interval", "rms_ratio", "root_interval", "same_record"]

CONFIDENCE = 0.95
"""The default confidence level of every interval."""

OBJECTIVE_TERMS = ("body_acceleration", "wheel_dynamic_load")
"""The indices whose RMS, each relative to a reference suspension's on the same road, the objective J adds up."""


@dataclass(frozen=True)
class Interval:
    """An estimate with its confidence interval [low, high]."""

    value: float
    low: float
    high: float

    def __str__(self) -> str:
        return f"{self.value:.5g} [{self.low:.5g}, {self.high:.5g}]"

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
        """[value, low, high]."""
        return [self.value, self.low, self.high]


def mean_interval(samples: Sequence[float], confidence: float = CONFIDENCE, *,
                  caller: str = "mean_interval") -> Interval:
    """Student-t interval of the mean of independent samples (at least 2) at ``confidence``; refusals name
    ``caller``."""
    check_confidence(confidence, caller)
    x = np.asarray(samples, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"{caller}: an interval of a mean needs at least 2 samples in a 1-D array, got shape "
                         f"{x.shape}")
    mean = float(np.mean(x))
    half = float(_student_t.ppf(0.5 + 0.5 * confidence, x.size - 1) * np.std(x, ddof=1) / math.sqrt(x.size))
    return Interval(mean, mean - half, mean + half)


def root_interval(mean_squares: Sequence[float], confidence: float = CONFIDENCE, *,
                  caller: str = "root_interval") -> Interval:
    """RMS with its interval from batch mean squares: the square roots of the mean-square interval (its lower
    end floored at 0)."""
    ms = mean_interval(mean_squares, confidence, caller=caller)
    return Interval(math.sqrt(ms.value), math.sqrt(max(ms.low, 0.0)), math.sqrt(ms.high))


def paired_difference(a: Sequence[float], b: Sequence[float], confidence: float = CONFIDENCE, *,
                      caller: str = "paired_difference") -> Interval:
    """Interval of the mean of a - b over paired batches (common random numbers)."""
    return mean_interval(np.asarray(a, dtype=float) - np.asarray(b, dtype=float), confidence, caller=caller)


def ratio_interval(a: Sequence[float], b: Sequence[float], confidence: float = CONFIDENCE, *,
                   caller: str = "ratio_interval") -> Interval:
    """Ratio of the means of a and b over paired batches, with its interval: 1 + d / mean(b) at the paired
    difference d of the batches and at its interval's ends (common random numbers)."""
    d, base = paired_difference(a, b, confidence, caller=caller), float(np.mean(b))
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
        return root_interval(self.mean_squares[index])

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


# --- intervals of runs ------------------------------------------------------------------------------
def _batches(t, transient: float, batches: Optional[int], caller: str) -> int:
    kept = window(t, t, transient, caller=caller)[0]
    return batches_for(float(kept[-1] - kept[0])) if batches is None else batches


def _batch_mean_squares(run: Mapping, name: str, transient: float, batches: Optional[int], caller: str) -> np.ndarray:
    t = run_series(run, "time", caller)
    return batch_mean_squares(window(t, run_series(run, name, caller), transient, caller=caller)[1],
                              _batches(t, transient, batches, caller), caller=caller)


def rms_interval(run: Mapping, name: str, transient: float = 0.0, batches: Optional[int] = None,
                 confidence: float = CONFIDENCE) -> Interval:
    """RMS of output ``name`` of ``run`` over t >= t[0] + transient with its batch-means interval."""
    return root_interval(_batch_mean_squares(run, name, transient, batches, "rms_interval"), confidence,
                         caller="rms_interval")


def a_w_interval(run: Mapping, transient: float = SETTLING_TIME, batches: Optional[int] = None,
                 confidence: float = CONFIDENCE) -> Interval:
    """ISO 2631-1 a_w [m/s^2] of ``run``'s body acceleration with its batch-means interval.

    The weighting (:func:`~fosusp_fmu.indices.comfort.weighted_acceleration`) runs over the whole record;
    the batches cover t >= t[0] + transient (at least the filter's :data:`~fosusp_fmu.indices.comfort.SETTLING_TIME`).
    """
    t = run_series(run, "time", "a_w_interval")
    weighted = weighted_acceleration(t, run_series(run, "body_acceleration", "a_w_interval"), caller="a_w_interval")
    weighted = window(t, weighted, transient, caller="a_w_interval")[1]
    return root_interval(batch_mean_squares(weighted, _batches(t, transient, batches, "a_w_interval"),
                                            caller="a_w_interval"), confidence, caller="a_w_interval")


def liftoff_interval(run: Mapping, suspension: Suspension, transient: float = 0.0, batches: Optional[int] = None,
                     confidence: float = CONFIDENCE) -> Interval:
    """Lift-off fraction (WDL > (m1 + m2) g) of ``run`` with its batch-means interval (the lower end floored
    at 0); ``suspension`` gives the static load (any design: switching ones too)."""
    check_suspension(suspension, "liftoff_interval")
    t = run_series(run, "time", "liftoff_interval")
    load = window(t, run_series(run, "wheel_dynamic_load", "liftoff_interval"), transient, caller="liftoff_interval")[1]
    lifted = load > static_wheel_load(suspension)
    m = mean_interval(batch_means(lifted.astype(float), _batches(t, transient, batches, "liftoff_interval"),
                                  caller="liftoff_interval"), confidence, caller="liftoff_interval")
    return Interval(m.value, max(m.low, 0.0), m.high)


def rms_ratio(run: Mapping, baseline: Mapping, name: str, transient: float = 0.0, batches: Optional[int] = None,
              confidence: float = CONFIDENCE) -> Interval:
    """RMS of ``name`` in ``run`` over its RMS in ``baseline`` (the same road record), with the paired
    interval: the square roots of the mean squares' :func:`ratio_interval`."""
    same_record((run, baseline), "rms_ratio")
    r = ratio_interval(_batch_mean_squares(run, name, transient, batches, "rms_ratio"),
                       _batch_mean_squares(baseline, name, transient, batches, "rms_ratio"), confidence,
                       caller="rms_ratio")
    return Interval(*(math.sqrt(max(x, 0.0)) for x in (r.value, r.low, r.high)))


def _batch_objective(run: Mapping, reference: Mapping, terms: Sequence[str], transient: float,
                     batches: Optional[int], caller: str) -> np.ndarray:
    if isinstance(terms, str) or not isinstance(terms, Sequence) or not terms:
        raise ValueError(f"{caller}: terms = {terms!r} is not allowed; name one or more outputs in a sequence, "
                         f"e.g. {OBJECTIVE_TERMS}")
    return sum(np.sqrt(_batch_mean_squares(run, n, transient, batches, caller) /
                       _batch_mean_squares(reference, n, transient, batches, caller)) for n in terms)


def objective_interval(run: Mapping, reference: Mapping, transient: float = 0.0, batches: Optional[int] = None,
                       terms: Sequence[str] = OBJECTIVE_TERMS, confidence: float = CONFIDENCE) -> Interval:
    """The objective J = sum over ``terms`` of RMS / RMS of ``reference`` (the same road record; the paper's J
    with the traditional suspension as reference), formed batch by batch, with its interval."""
    same_record((run, reference), "objective_interval")
    return mean_interval(_batch_objective(run, reference, terms, transient, batches, "objective_interval"), confidence,
                         caller="objective_interval")


def objective_change(run: Mapping, other: Mapping, reference: Mapping, transient: float = 0.0,
                     batches: Optional[int] = None, terms: Sequence[str] = OBJECTIVE_TERMS,
                     confidence: float = CONFIDENCE) -> Interval:
    """J of ``run`` minus J of ``other`` (both against ``reference``, all three on one road record), with the
    paired interval of the batch differences: below zero means ``run`` is the better design."""
    same_record((run, other, reference), "objective_change")
    return paired_difference(_batch_objective(run, reference, terms, transient, batches, "objective_change"),
                             _batch_objective(other, reference, terms, transient, batches, "objective_change"),
                             confidence, caller="objective_change")
