"""Random-road mean squares with a control variate: a short record with the precision of a much longer one.

Where it applies.  The RMS of an output of the switching SA-FOIB on a random-road record, when the same
record also drives a *linear* suspension (the P-FOIB with its inertance held at b_max, the traditional
suspension, or both) whose stationary mean square of the same output is known exactly
(:func:`fosusp_fmu.analytical.random_rms`).  The two responses share the road, so their fluctuations
over the record are strongly correlated, and the linear one's known error corrects the switching one's.
It needs a stationary road (the ISO 8608 random road, not a measured profile or a harmonic road) and
linear controls (a switching control has no exact value: refused).

The method: regression-adjusted control variates with batch means (Lavenberg and Welch 1981; Nelson
1990).  Over the stationary window the samples y_i^2 (target) and x_ji^2 (control j, exact mean square
m_j) are cut into B consecutive batches of equal length; with batch means Ybar_b and Xbar_jb::

    theta = Ybar - beta' (Xbar - m),    beta = S_XX^-1 S_XY  (least squares of Ybar_b on Xbar_b)

is the intercept of the regression of the batch means on the controls' errors.  Batches much longer
than the correlation time of the squared signals (on the ISO 8608 road at 20 m/s: 5 s or more, see
:data:`MIN_BATCH_SECONDS`) make the batch means nearly independent and, by the central limit theorem,
nearly jointly normal; for independent jointly normal batch means the estimate is
unbiased and ``theta +- t(B - 1 - q) S sqrt(1/B + (Xbar - m)' S_XX^-1 (Xbar - m))`` (S^2 the residual
variance on B - 1 - q degrees of freedom, q controls) is an exact confidence interval: estimating beta on
the record itself costs the factor (B - 2)/(B - 3) (q = 1) in variance and nothing in bias or coverage.
Otherwise the bias from estimating beta is of order 1/record (the covariance of beta-hat with Xbar),
against a standard error of order 1/sqrt(record): negligible.

What it estimates: the target's stationary mean square *as the FMU computes it*, provided the FMU's
stationary mean square of each control equals the exact m_j.  A time-discretisation (or fractional-memory)
error delta_j of the control's mean square shifts the estimate by -beta_j delta_j; since the target errs
in the same direction by a similar amount, the two largely cancel: estimating the traditional
suspension's exact (continuous-time) mean squares from records at 1 ms with the P-FOIB as the control,
the mean over 300 records of 65 s was within 0.05 % of the exact values (BA +0.02 +- 0.04 %, SDD 0.00 +-
0.03 %, WDL +0.03 +- 0.05 %).  The start-up transient must be left out (``transient``), as for every
random-road index.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Optional, Sequence

import numpy as np
from scipy import stats

from ..analytical import random_rms
from ..performance import INDICES
from ..roads import RandomRoad, check_random_road
from ..roads.iso8608_ou import check_choice
from ..roads.kinds import named_refusals
from .rms import batch_mean_squares, check_confidence, run_series, same_record, window

__all__ = ["BATCHES", "MAX_BATCHES", "MIN_BATCH_SECONDS", "ControlledMeanSquare", "batches_for",
           "control_variate_mean_square", "controlled_batch_mean", "controlled_index"]

#: default number of batches of :func:`control_variate_mean_square`
BATCHES = 10
#: the shortest batch [s] :func:`batches_for` makes: on the ISO 8608 road at 20 m/s (correlation time 0.72 s)
#: batches of 5 s gave the 95 % intervals their nominal coverage (measured on the three indices of the
#: traditional suspension with the P-FOIB as control, 300 records of 65 s: 0.960 to 0.967 with 12 batches of
#: 5 s, 0.947 to 0.960 with 10 of 6 s), shorter ones less (400 records of 35 s: 0.922 to 0.958 with 10
#: batches of 3 s, 0.905 to 0.938 with 20 of 1.5 s: the batch means of the deflection stay correlated)
MIN_BATCH_SECONDS = 5.0
#: the most batches :func:`batches_for` makes (more add little once the t quantile is near the normal one)
MAX_BATCHES = 20


@dataclass(frozen=True)
class ControlledMeanSquare:
    """A mean square estimated with control variates, its confidence interval, and the plain estimate beside it.

    ``mean_square`` +- ``half_width`` is the ``confidence`` interval of the control-variate estimate;
    ``plain_mean_square`` +- ``plain_half_width`` the batch-means interval of the mean square without the
    controls (the same batches).  ``beta`` are the estimated coefficients, ``batches`` and ``dof`` the
    batches and the degrees of freedom of the t quantile.
    """

    mean_square: float
    half_width: float
    plain_mean_square: float
    plain_half_width: float
    beta: tuple
    batches: int
    dof: int
    confidence: float

    @property
    def rms(self) -> float:
        """sqrt of the mean-square estimate (0 if the estimate is negative)."""
        return math.sqrt(max(self.mean_square, 0.0))

    @property
    def rms_interval(self) -> tuple:
        """The confidence interval of the RMS: the square roots of the mean square's interval (monotone)."""
        low, high = self.mean_square - self.half_width, self.mean_square + self.half_width
        return math.sqrt(max(low, 0.0)), math.sqrt(max(high, 0.0))

    @property
    def variance_reduction(self) -> float:
        """(plain half-width / controlled half-width)^2: how many times longer a record the plain estimate
        needs for the same interval (the t quantiles' small difference included)."""
        return (self.plain_half_width / self.half_width) ** 2 if self.half_width > 0.0 else math.inf


def batches_for(window: float, controls: int = 1) -> int:
    """Batches for a stationary window of ``window`` seconds: as many of at least :data:`MIN_BATCH_SECONDS`
    as fit, at most :data:`MAX_BATCHES` and at least ``controls`` + 3 (two degrees of freedom) however short
    they get (a record that short gives an interval wider and less reliable than nominal: use a longer one)."""
    return int(min(MAX_BATCHES, max(controls + 3, math.floor(window / MIN_BATCH_SECONDS))))


def _check_batches(batches: int, controls: int, samples: int, caller: str) -> None:
    if isinstance(batches, bool) or not isinstance(batches, (int, np.integer)) or batches < controls + 3:
        raise ValueError(f"{caller}: batches = {batches!r} is not allowed; need an integer >= number of controls + 3 "
                         f"= {controls + 3} (degrees of freedom >= 2)")
    if samples < 2 * batches:
        raise ValueError(f"{caller}: batches = {batches!r} is not allowed: {samples} samples cannot make {batches} "
                         f"batches of at least 2 samples; use fewer batches or a longer record")


def control_variate_mean_square(target, controls: Sequence, control_mean_squares: Sequence[float],
                                batches: int = BATCHES, confidence: float = 0.95, *,
                                caller: str = "control_variate_mean_square") -> ControlledMeanSquare:
    """Mean square of ``target`` corrected by ``controls`` of exactly known mean squares (module doc).

    ``target`` and every control are samples on the same uniform grid over the same (stationary) window;
    ``control_mean_squares[j]`` is the exact stationary mean square of ``controls[j]``.  The samples are cut
    into ``batches`` batches of equal length (the few left over at the end of the window are dropped).
    Raises ValueError for mismatched lengths, too few batches or samples, or a confidence outside (0, 1),
    naming ``caller``.
    """
    y = np.asarray(target, dtype=float)
    x = np.atleast_2d(np.asarray(controls, dtype=float))
    m = np.asarray(control_mean_squares, dtype=float).ravel()
    if y.ndim != 1 or x.shape[1] != y.size or x.shape[0] != m.size or m.size == 0:
        raise ValueError(f"{caller}: target has shape {y.shape}, controls {x.shape}, their mean squares {m.shape}: "
                         f"need one 1-D target, q >= 1 controls of the same length and q mean squares")
    if not np.all(np.isfinite(m)) or np.any(m < 0.0):
        raise ValueError(f"{caller}: control_mean_squares = {m.tolist()} is not allowed; they must be finite and >= 0")
    _check_batches(batches, m.size, y.size, caller)
    return controlled_batch_mean(batch_mean_squares(y, batches, caller=caller),
                                 batch_mean_squares(x, batches, caller=caller), m, confidence, caller=caller)


def controlled_batch_mean(target_batches, control_batches, control_means: Sequence[float],
                          confidence: float = 0.95, *, caller: str = "controlled_batch_mean") -> ControlledMeanSquare:
    """The regression control-variate estimate (module doc) from batch values already formed.

    ``target_batches`` (B,) are the target's batch values (batch mean squares, or any linear combination
    of them, such as the linearised design objective), ``control_batches`` (q, B) the controls' batch
    mean squares and ``control_means`` (q,) their exact means.  The result's ``mean_square`` fields hold
    the estimate of the target's mean, whatever the batch values are.  Raises ValueError for mismatched
    shapes, fewer than q + 3 batches or a confidence outside (0, 1), naming ``caller``.
    """
    y_means = np.asarray(target_batches, dtype=float)
    x_means = np.atleast_2d(np.asarray(control_batches, dtype=float))
    m = np.asarray(control_means, dtype=float).ravel()
    if y_means.ndim != 1 or x_means.shape != (m.size, y_means.size) or m.size == 0:
        raise ValueError(f"{caller}: target batches have shape {y_means.shape}, control batches {x_means.shape}, "
                         f"their means {m.shape}: need B target batches, (q, B) control batches and q means, q >= 1")
    check_confidence(confidence, caller)
    q, batches = m.size, y_means.size
    if batches < q + 3:
        raise ValueError(f"{caller}: {batches} batches are not allowed with {q} control(s); need >= {q + 3} "
                         f"(degrees of freedom >= 2)")
    x_means = x_means.T    # (batches, q)
    y_bar, x_bar = float(np.mean(y_means)), np.mean(x_means, axis=0)
    dy, dx = y_means - y_bar, x_means - x_bar
    sxx = dx.T @ dx
    beta = np.linalg.solve(sxx, dx.T @ dy)
    error = x_bar - m
    estimate = y_bar - float(beta @ error)
    dof = batches - 1 - q
    residual_variance = float(np.sum((dy - dx @ beta) ** 2)) / dof
    variance = residual_variance * (1.0 / batches + float(error @ np.linalg.solve(sxx, error)))
    quantile = float(stats.t.ppf(0.5 + 0.5 * confidence, dof))
    plain_quantile = float(stats.t.ppf(0.5 + 0.5 * confidence, batches - 1))
    plain_half = plain_quantile * float(np.std(y_means, ddof=1)) / math.sqrt(batches)
    return ControlledMeanSquare(estimate, quantile * math.sqrt(variance), y_bar, plain_half,
                                tuple(float(b) for b in beta), int(batches), int(dof), float(confidence))


def controlled_index(target, controls: Sequence, road: RandomRoad, name: str, transient: float,
                     batches: Optional[int] = None, confidence: float = 0.95,
                     exact: Optional[Mapping] = None, *, caller: str = "controlled_index") -> ControlledMeanSquare:
    """The mean square of output ``name`` of the run ``target`` with the runs ``controls`` on the same record.

    ``target`` and ``controls`` are :class:`~fosusp_fmu.fmi.session.Result` objects (anything with ``time``,
    ``suspension``, ``road`` and item access) of one road record of the random road ``road``; each
    control's suspension must be linear (the exact mean square comes from
    :func:`fosusp_fmu.analytical.random_rms`, or from ``exact``: control index -> mean square, to reuse
    values already computed).  ``name`` is an index of :data:`fosusp_fmu.performance.INDICES`; the first
    ``transient`` seconds are left out; ``batches`` defaults to :func:`batches_for` the window.  Raises ValueError when the runs do not share the time grid and the
    road record, or a control is not linear, TypeError for another road than a random one; each names
    ``caller`` (this function, or :func:`~fosusp_fmu.studies.controlled_rms.controlled_random_rms`).
    """
    with named_refusals(caller):
        check_choice("name", name, INDICES)
    controls = list(controls)
    if not controls:
        raise ValueError(f"{caller}: controls = [] is not allowed; give one or more runs of linear suspensions "
                         f"on the target's record")
    check_random_road(road, caller)
    same_record((target, *controls), caller)
    t = run_series(target, "time", caller)
    series = [window(t, run_series(run, name, caller), transient, caller=caller)[1] for run in (target, *controls)]
    mean_squares = []
    for j, run in enumerate(controls):
        if exact is not None and j in exact:
            mean_squares.append(float(exact[j]))
            continue
        if not run.suspension.is_linear:
            raise ValueError(f"{caller}: control {j} is a switching suspension ({run.suspension}); a control needs an "
                             f"exactly known mean square: use a linear one (passive(), traditional())")
        mean_squares.append(getattr(random_rms(run.suspension, road, caller=caller), name) ** 2)
    if batches is None:
        kept = window(t, t, transient, caller=caller)[0]
        batches = batches_for(float(kept[-1] - kept[0]), len(controls))
    return control_variate_mean_square(series[0], series[1:], mean_squares, batches, confidence, caller=caller)
