"""RMS of a random-road run over its stationary window (the start-up transient dropped).

:func:`window` is the one definition of that window, used by every index computed from a time series;
:func:`run_series` the one way an index function takes a series out of a run, and :func:`same_record` the one
check that runs compared pairwise share a road record.  Each takes ``caller``, the public function the user
called, which its refusals name.
"""
from __future__ import annotations

import math
import numbers
from typing import Mapping, Sequence

import numpy as np

from ..performance import INDICES, IndexRMS

__all__ = ["batch_mean_squares", "batch_means", "check_confidence", "index_rms", "run_series", "same_record",
           "stationary_rms", "window"]


def window(t, x, transient: float, *, caller: str = "window") -> tuple[np.ndarray, np.ndarray]:
    """Samples with t >= t[0] + transient (at least 2 of them); refusals start with ``caller``, the function
    the user called."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.shape != x.shape or t.ndim != 1 or t.size < 2:
        raise ValueError(f"{caller}: time and signal must be 1-D arrays of equal length (at least 2 samples), got "
                         f"shapes {t.shape} and {x.shape}")
    if not (math.isfinite(transient) and transient >= 0.0):
        raise ValueError(f"{caller}: transient = {transient!r} s is not allowed; it must be finite and >= 0")
    keep = t >= t[0] + transient
    if np.count_nonzero(keep) < 2:
        raise ValueError(f"{caller}: transient = {transient!r} s leaves fewer than 2 samples of a series spanning "
                         f"{float(t[-1] - t[0])!r} s")
    return t[keep], x[keep]


def run_series(run, name: str, caller: str) -> np.ndarray:
    """``run[name]``, or a KeyError from ``caller`` naming ``name`` and the series ``run`` holds.

    ``run`` is a :class:`~fosusp_fmu.fmi.result.Result`, any mapping of ``time`` and outputs, or a structured
    numpy array (an fmpy result); anything else is a TypeError naming ``caller``.
    """
    if isinstance(run, np.ndarray) and run.dtype.names is not None:
        names = run.dtype.names
    elif isinstance(run, Mapping):
        names = tuple(run)
    else:
        raise TypeError(f"{caller}: a run must be a Result (or a mapping of time and outputs), not "
                        f"{type(run).__name__}")
    if name not in names:
        raise KeyError(f"{caller}: the run has no series {name!r}; it holds: {', '.join(map(str, names))}")
    return run[name]


def same_record(runs: Sequence[Mapping], caller: str) -> None:
    """ValueError from ``caller`` unless every run has the first run's time grid and (where recorded) road."""
    first = runs[0]
    for j, run in enumerate(runs[1:], 1):
        if not np.array_equal(run_series(run, "time", caller), run_series(first, "time", caller)):
            raise ValueError(f"{caller}: run {j} has another time grid than run 0; paired intervals need the runs "
                             f"of one road record")
        a, b = getattr(run, "road", None), getattr(first, "road", None)
        if a is not None and b is not None and not (np.array_equal(a.value, b.value)
                                                    and np.array_equal(a.midpoint, b.midpoint)):
            raise ValueError(f"{caller}: run {j} ran on another road record than run 0; paired intervals need "
                             f"the same record (the same road, seed, step and duration)")


def stationary_rms(t, x, transient: float = 0.0, *, caller: str = "stationary_rms") -> float:
    """RMS sqrt(mean(x^2)) of the samples at t >= t[0] + transient (a uniform time grid is assumed).

    The mean is not removed: the indices are deviations from static equilibrium, whose mean is zero.
    ``caller`` names the function refusals quote.
    """
    _, x = window(t, x, transient, caller=caller)
    return float(np.sqrt(np.mean(x * x)))


def index_rms(series: Mapping[str, np.ndarray], transient: float = 0.0, time_key: str = "time", *,
              caller: str = "index_rms") -> IndexRMS:
    """Stationary RMS of the three indices of a run's :class:`~fosusp_fmu.fmi.result.Result` (or any mapping,
    or fmpy result array, with the times and the three indices).

    ``series[time_key]`` holds the times, ``series[name]`` each index of :data:`INDICES`.
    """
    t = run_series(series, time_key, caller)
    return IndexRMS(*(stationary_rms(t, run_series(series, name, caller), transient, caller=caller) for name in INDICES))


def check_confidence(confidence: float, caller: str) -> None:
    """ValueError from ``caller`` unless ``confidence`` is a number in (0, 1)."""
    if isinstance(confidence, bool) or not (isinstance(confidence, numbers.Real) and 0.0 < confidence < 1.0):
        raise ValueError(f"{caller}: confidence = {confidence!r} is not allowed; it must lie in (0, 1)")


def batch_means(x: np.ndarray, batches: int, *, caller: str = "batch_means") -> np.ndarray:
    """Mean of each of ``batches`` equal consecutive parts of ``x`` along its last axis (a trailing remainder
    is dropped): shape ``x.shape[:-1] + (batches,)``; refusals name ``caller``."""
    if isinstance(batches, bool) or not (isinstance(batches, (int, np.integer)) and batches >= 2):
        raise ValueError(f"{caller}: batches = {batches!r} is not allowed; a confidence interval needs an integer "
                         f">= 2")
    x = np.asarray(x, dtype=float)
    n = x.shape[-1] // batches
    if n < 2:
        raise ValueError(f"{caller}: batches = {batches!r} is not allowed; a record of {x.shape[-1]} samples "
                         f"allows at most {x.shape[-1] // 2} batches of >= 2 samples")
    return np.mean(x[..., : n * batches].reshape(*x.shape[:-1], batches, n), axis=-1)


def batch_mean_squares(x: np.ndarray, batches: int, *, caller: str = "batch_mean_squares") -> np.ndarray:
    """Mean square of each of ``batches`` equal consecutive parts of ``x`` along its last axis (a trailing
    remainder is dropped); refusals name ``caller``."""
    x = np.asarray(x, dtype=float)
    return batch_means(x * x, batches, caller=caller)
