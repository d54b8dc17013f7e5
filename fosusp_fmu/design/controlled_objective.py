"""The design objective J from a short record: the design's mean squares corrected by the traditional
suspension's on the same record, whose stationary values are known exactly.

The plain objective (:mod:`.problem`) divides each design's RMS over one record by the traditional
suspension's over the same record; its noise falls only as 1/sqrt(record).  Here every design still runs on
the scenario's record, but only its batch mean squares are kept, and each index's mean square is the
regression control-variate estimate (:func:`fosusp_fmu.indices.control_variate.controlled_batch_mean`)
with the traditional suspension's batch mean squares of the objective's indices on the same record as the
controls (their exact values: Lyapunov equation).  The objective is then

    J = sum over its indices of sqrt(mean square) / RMS_traditional (exact)

and its interval is the same regression applied to the batch values of J linearised at the estimate,
sum_i ms_ib / (2 RMS_i,traditional sqrt(ms_i)) (the delta method; OLS is linear in the target, so the
linearised estimate is exactly the linearisation of the estimates).  It estimates the stationary J as the
FMU computes it, up to the time-discretisation error of the traditional suspension's mean squares (which
the control carries into the estimate: about 0.05 % at 1 ms, see the control-variate module) and a bias of
order 1/record from estimating the coefficients.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Mapping, Sequence

import numpy as np

from ..indices import INDICES, IndexRMS
from ..indices.control_variate import controlled_batch_mean
from ..indices.rms import batch_mean_squares, window

__all__ = ["ESTIMATORS", "ControlledObjective", "controlled_objective", "record_batch_mean_squares"]

ESTIMATORS = ("plain", "control variate")
"""How a design's RMS indices are estimated from its record: the plain record RMS, or corrected by the
traditional suspension on the same record (this module)."""


@dataclass(frozen=True)
class ControlledObjective:
    """A design's control-variate RMS indices, and its objective J with the half-width of its interval.

    ``plain_objective`` +- ``plain_half_width`` is J from the same batches without the controls (against the
    same exact reference): what the controls gained.
    """

    rms: IndexRMS
    objective: float
    half_width: float
    plain_objective: float
    plain_half_width: float
    batches: int
    confidence: float

    @property
    def interval(self) -> tuple:
        """(low, high) of J's interval."""
        return self.objective - self.half_width, self.objective + self.half_width


def controlled_objective(target: Mapping[str, np.ndarray], control: Mapping[str, np.ndarray],
                         control_exact: IndexRMS, terms: Sequence[str], controls: Sequence[str] = (),
                         confidence: float = 0.95) -> ControlledObjective:
    """J = sum over ``terms`` of RMS / ``control_exact`` RMS, estimated from batch mean squares (module doc).

    ``target`` and ``control`` map every index of :data:`~fosusp_fmu.indices.INDICES` to its batch mean
    squares on the same record (the same batches); ``control`` is the traditional suspension's run and
    ``control_exact`` its exact stationary RMS, also J's reference.  The controls are the control run's
    indices ``controls`` (default: ``terms``).  Raises ValueError for an unknown index, and (from the
    estimator) for mismatched batches or fewer than len(controls) + 3 of them.
    """
    controls = tuple(controls) or tuple(terms)
    unknown = [t for t in (*terms, *controls) if t not in INDICES]
    if unknown or not terms:
        raise ValueError(f"controlled_objective: terms = {list(terms)!r}, controls = {list(controls)!r} are not allowed; name one or "
                         f"more of {list(INDICES)}")
    means = [getattr(control_exact, n) ** 2 for n in controls]
    controls = [np.asarray(control[n], dtype=float) for n in controls]
    estimates = {n: controlled_batch_mean(target[n], controls, means, confidence) for n in INDICES}
    rms = IndexRMS(**{n: e.rms for n, e in estimates.items()})
    reference = {n: getattr(control_exact, n) for n in terms}
    weights = {n: 1.0 / (2.0 * reference[n] * max(getattr(rms, n), math.ulp(1.0))) for n in terms}
    linear = controlled_batch_mean(sum(weights[n] * np.asarray(target[n], dtype=float) for n in terms),
                                   controls, means, confidence)
    plain = sum(math.sqrt(estimates[n].plain_mean_square) / reference[n] for n in terms)
    return ControlledObjective(rms, sum(getattr(rms, n) / reference[n] for n in terms), linear.half_width,
                               plain, linear.plain_half_width, linear.batches, confidence)


def record_batch_mean_squares(result, transient: float, batches: int) -> Dict[str, np.ndarray]:
    """Index -> its batch mean squares over t >= ``transient`` of one run (the reduce of a controlled design
    task: only these few numbers travel back from the worker)."""
    return {n: batch_mean_squares(window(result.time, result[n], transient)[1], batches) for n in INDICES}
