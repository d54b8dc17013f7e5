"""The suspension design problems of docs/model.md ("Design problem") as pymoo problems.

Design variables, in this order (:data:`DESIGN_VARIABLES`): the damping ``c`` [N s/m], the inertance
ratios ``lambda_max`` and ``lambda_min`` [-] (relative to the sprung mass m1) and the Caputo order
``mu`` [-].  The other parameters (masses, springs, AVS control) are those of a *baseline*
:class:`~fosusp_fmu.suspension.Suspension`, by default the defaults of the FMU.

Default bounds (:data:`DEFAULT_BOUNDS`), chosen to contain both the defaults (c = 1500,
lambda_max = 0.1, lambda_min = 0, mu = 1.7) and the paper's GA optimum (:data:`PAPER_OPTIMUM`:
c = 1408.8, lambda_max = 0.0407, lambda_min = 0.0123, mu = 1.79) well inside, except lambda_min = 0
which sits on its physical bound::

    c           [500, 3000] N s/m   about a third to twice the default damping
    lambda_max  [0, 0.5]            up to 160 kg of inertance on the 320 kg body
    lambda_min  [0, 0.5]
    mu          [1.05, 2.0]         1 < mu <= 2; the lower end stays clear of the damper limit mu -> 1

Constraints, in pymoo's ``G <= 0`` form (two columns):

* ``G[0] = lambda_min - lambda_max``: the AVS law needs lambda_min <= lambda_max.  A design violating
  it is *not simulated* (the FMU would refuse it); its objectives are ``inf``.
* ``G[1] = 1`` if the FMU failed on the design, else ``0``: a failed evaluation makes the individual
  infeasible instead of poisoning the population with a made-up objective; the failure is returned
  with its message (see :class:`Outcome`) and logged.

Every design is judged on one :class:`Scenario`: the same road realisation (common random numbers:
one seed for every individual and generation), step, duration and transient cut, so the objective is a
deterministic function of the design.  The reference is the *traditional* suspension of the baseline
(lambda = 0, the baseline's c, by default 1500 N s/m) on the same scenario, simulated once.  The
objective, inferred from the reference paper's stated goal (its own formula is not given in a form we could
recover), is

    J = RMS(BA) / RMS(BA)_traditional + RMS(WDL) / RMS(WDL)_traditional

(J = 2 for the traditional suspension itself; smaller is better).  With the scenario's
``objective = "comfort"`` the body acceleration enters every objective (and the reference) as its ISO
2631-1 weighted RMS a_w (:mod:`fosusp_fmu.indices.comfort`) instead of its raw RMS, so a design is optimised
for comfort as people feel it: J = a_w / a_w_traditional + RMS(WDL) / RMS(WDL)_traditional.  :class:`PaperDesignProblem` minimises
J; :class:`ParetoDesignProblem` minimises the three normalised RMS indices (BA, WDL, SDD) separately,
for the Pareto front that the weighted sum hides.

The problems describe *what* is evaluated: :meth:`SuspensionDesignProblem.tasks` turns a population
into FMU tasks and :meth:`SuspensionDesignProblem.outcome` turns their results into objectives and
constraints.  *How and where* the tasks run is the business of an evaluation engine
(:mod:`fosusp_fmu.design.evaluation`); used directly by pymoo (``pymoo.optimize.minimize``) a problem runs its
tasks one after another in this process.
"""
from __future__ import annotations

import functools
import logging
import math
from dataclasses import dataclass, field, replace
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
from pymoo.core.problem import Problem

from ..analytical import lyapunov_rms
from ..studies.batch import Task, TaskFailure, run_task
from ..indices.comfort import weighted_rms
from ..indices.control_variate import batches_for
from .controlled_objective import ESTIMATORS, ControlledObjective, controlled_objective, record_batch_mean_squares
from ..fmi.session import Result
from ..indices import INDICES, IndexRMS, index_rms
from ..roads import RandomRoad, Road
from ..suspension import Suspension

__all__ = ["CONSTRAINTS", "DEFAULT_BOUNDS", "DESIGN_VARIABLES", "OBJECTIVES", "PAPER_OBJECTIVE_TERMS",
           "PAPER_OPTIMUM", "Outcome", "PaperDesignProblem", "ParetoDesignProblem", "Scenario",
           "SuspensionDesignProblem", "comfort_rms_indices", "logger", "paper_objective", "rms_indices"]

logger = logging.getLogger(__name__)

DESIGN_VARIABLES = ("c", "lambda_max", "lambda_min", "mu")
"""The design variables, in the order of a pymoo decision vector x."""

DEFAULT_BOUNDS: Dict[str, Tuple[float, float]] = {
    "c": (500.0, 3000.0),
    "lambda_max": (0.0, 0.5),
    "lambda_min": (0.0, 0.5),
    "mu": (1.05, 2.0),
}
"""Lower and upper bound of each design variable (see the module docstring for the reasons)."""

PAPER_OPTIMUM: Dict[str, float] = {"c": 1408.8, "lambda_max": 0.0407, "lambda_min": 0.0123, "mu": 1.79}
"""The GA optimum the reference paper reports (its Table 4)."""

CONSTRAINTS = ("lambda_min - lambda_max", "evaluation failed")
"""The meaning of the two columns of G (each must be <= 0)."""

PAPER_OBJECTIVE_TERMS = ("body_acceleration", "wheel_dynamic_load")
"""The indices whose normalised RMS the paper's objective J adds up."""


def paper_objective(rms: IndexRMS, reference: IndexRMS) -> float:
    """J = RMS(BA)/RMS(BA)_reference + RMS(WDL)/RMS(WDL)_reference of one suspension."""
    return sum(getattr(rms, name) / getattr(reference, name) for name in PAPER_OBJECTIVE_TERMS)


def rms_indices(result: Result, transient: float) -> IndexRMS:
    """RMS of the three indices of one FMU run after ``transient`` seconds (the reduce of a design task)."""
    return index_rms({"time": result.time, **result.outputs}, transient=transient)


def comfort_rms_indices(result: Result, transient: float) -> IndexRMS:
    """:func:`rms_indices` with the body acceleration's RMS replaced by its Wk-weighted RMS a_w.

    The weighting filter starts with the run, from rest, so a_w over t >= transient is the weighted
    response to the whole run (its start-up included, as the raw RMS includes the car's).
    """
    raw = rms_indices(result, transient)
    return replace(raw, body_acceleration=weighted_rms(result.time, result.outputs["body_acceleration"], transient))


OBJECTIVES = {"raw": rms_indices, "comfort": comfort_rms_indices}
"""How a run's body acceleration enters the objectives: raw RMS, or the ISO 2631-1 weighted a_w."""


@dataclass(frozen=True)
class Scenario:
    """The road run every design is judged on: one road realisation, step, duration and transient.

    The default is the paper's case: class-C random road at 20 m/s (unit-intensity convention,
    seed 0), 100 s at a 1 ms communication step, RMS over t >= 5 s.  ``numerics`` are FMU numerics
    parameters (internal_step, ...), the FMU's defaults if empty.  ``objective`` (:data:`OBJECTIVES`) is
    ``"raw"`` (the paper's RMS of body acceleration) or ``"comfort"`` (its ISO 2631-1 weighted RMS a_w).
    ``estimator`` (:data:`~.controlled_objective.ESTIMATORS`) is ``"plain"`` (each run's RMS over the
    record) or ``"control variate"`` (:mod:`.controlled_objective`: batch mean squares corrected by the
    traditional suspension on the same record, for a random road and the raw objective; batches of at least
    5 s, :func:`~fosusp_fmu.indices.control_variate.batches_for`).
    """

    road: Road = field(default_factory=lambda: RandomRoad("C", speed=20.0, seed=0))
    step: float = 1e-3
    duration: float = 100.0
    transient: float = 5.0
    numerics: Mapping[str, float] = field(default_factory=dict)
    objective: str = "raw"
    estimator: str = "plain"

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise ValueError(f"Scenario: objective = {self.objective!r} is not allowed; allowed: "
                             f"{', '.join(map(repr, OBJECTIVES))}")
        if not (math.isfinite(self.transient) and 0.0 <= self.transient < self.duration):
            raise ValueError(f"Scenario: transient = {self.transient!r} s is not allowed; it must satisfy "
                             f"0 <= transient < duration = {self.duration!r} s")
        if self.estimator not in ESTIMATORS:
            raise ValueError(f"Scenario: estimator = {self.estimator!r} is not allowed; allowed: "
                             f"{', '.join(map(repr, ESTIMATORS))}")
        if self.controlled and (self.objective != "raw" or not isinstance(self.road, RandomRoad)):
            raise ValueError(f"Scenario: estimator = {self.estimator!r} is not allowed with objective = {self.objective!r} on "
                             f"a {type(self.road).__name__}; the control variate needs the raw objective on a "
                             f"RandomRoad (the traditional suspension's exact mean squares)")

    @property
    def controlled(self) -> bool:
        """Whether the control-variate estimator is used."""
        return self.estimator == "control variate"

    @property
    def batches(self) -> int:
        """Batches of the control-variate estimator over the record after the transient."""
        return batches_for(self.duration - self.transient, len(PAPER_OBJECTIVE_TERMS))

    def task(self, suspension: Suspension) -> Task:
        """The FMU task for one suspension: only the three indices are recorded, reduced to their RMS
        (body acceleration as a_w for the comfort objective), or for the control variate to their batch mean
        squares."""
        reduce = (functools.partial(record_batch_mean_squares, transient=self.transient, batches=self.batches)
                  if self.controlled else functools.partial(OBJECTIVES[self.objective], transient=self.transient))
        return Task(suspension, self.road, self.step, self.duration, numerics=dict(self.numerics),
                    outputs=INDICES, reduce=reduce)

    def rms(self, suspension: Suspension) -> IndexRMS:
        """RMS indices of one suspension on this scenario (plain estimator), simulated in this process."""
        return run_task(replace(self, estimator="plain").task(suspension))

    def describe(self) -> dict:
        """A JSON-friendly description."""
        road = self.road
        road_info = ({"type": type(road).__name__, **{k: getattr(road, k) for k in road.__dataclass_fields__}}
                     if hasattr(road, "__dataclass_fields__") else {"type": type(road).__name__})
        return {"road": road_info, "step": self.step, "duration": self.duration,
                "transient": self.transient, "numerics": dict(self.numerics), "objective": self.objective,
                "estimator": self.estimator}


@dataclass
class Outcome:
    """What the evaluation of a population gave.

    ``F`` (n, n_obj) and ``G`` (n, 2) for pymoo; ``rms`` (n, 3) the absolute RMS indices in the order
    of :data:`~fosusp_fmu.indices.INDICES` (NaN where not simulated or failed; body acceleration as a_w
    for the comfort objective); ``simulated`` (n,) which
    designs were sent to the FMU; ``failures`` the (row index, FMU message) of each failed evaluation.
    """

    F: np.ndarray
    G: np.ndarray
    rms: np.ndarray
    simulated: np.ndarray
    failures: List[Tuple[int, str]]


def _check_bounds(bounds: Mapping[str, Tuple[float, float]], caller: str) -> Dict[str, Tuple[float, float]]:
    missing = [v for v in DESIGN_VARIABLES if v not in bounds]
    unknown = sorted(set(bounds) - set(DESIGN_VARIABLES))
    if missing or unknown:
        raise ValueError(f"{caller}: bounds = {dict(bounds)!r} is not allowed; the bounds must give exactly the "
                         f"design variables {DESIGN_VARIABLES}; missing {missing}, unknown {unknown}")
    checked = {}
    for name in DESIGN_VARIABLES:
        try:
            lo, hi = (float(b) for b in bounds[name])
        except (TypeError, ValueError):
            lo = hi = math.nan
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise ValueError(f"{caller}: bounds[{name!r}] = {bounds[name]!r} is not allowed; need (lower, upper), "
                             f"finite, lower < upper")
        checked[name] = (lo, hi)
    return checked


class SuspensionDesignProblem(Problem):
    """Base of the design problems: variables, bounds, constraints, scenario and reference.

    ``reference`` is the RMS of the traditional suspension (``baseline.traditional()``) on ``scenario``;
    if omitted it is simulated once, here, when the problem is made.  With the control-variate estimator
    the reference is the traditional suspension's exact stationary RMS instead (computed here if omitted),
    and its run on the scenario's record, the control (:attr:`control`), is simulated here.  Subclasses
    define :attr:`objective_names` and :meth:`objectives`.
    """

    objective_names: Tuple[str, ...] = ()

    def __init__(self, scenario: Optional[Scenario] = None, baseline: Optional[Suspension] = None,
                 bounds: Mapping[str, Tuple[float, float]] = DEFAULT_BOUNDS,
                 reference: Optional[IndexRMS] = None):
        self.scenario = scenario if scenario is not None else Scenario()
        self.baseline = baseline if baseline is not None else Suspension()
        self.design_bounds = _check_bounds(bounds, type(self).__name__)
        traditional = self.baseline.traditional()
        self.control = run_task(self.scenario.task(traditional)) if self.scenario.controlled else None
        if reference is None:
            reference = (lyapunov_rms(traditional, self.scenario.road) if self.scenario.controlled
                         else self.scenario.rms(traditional))
        self.reference = reference
        super().__init__(n_var=len(DESIGN_VARIABLES), n_obj=len(self.objective_names),
                         n_ieq_constr=len(CONSTRAINTS),
                         xl=np.array([self.design_bounds[v][0] for v in DESIGN_VARIABLES]),
                         xu=np.array([self.design_bounds[v][1] for v in DESIGN_VARIABLES]))

    # --- the design --------------------------------------------------------------------------------
    def suspension(self, x: Sequence[float]) -> Suspension:
        """The suspension of decision vector x (baseline with c, lambda_max, lambda_min, mu replaced)."""
        return self.baseline.with_(**self.design(x))

    @staticmethod
    def design(x: Sequence[float]) -> Dict[str, float]:
        """Design variable name -> value of decision vector x."""
        return {name: float(value) for name, value in zip(DESIGN_VARIABLES, x)}

    @staticmethod
    def ordering_violation(X: np.ndarray) -> np.ndarray:
        """G[0] = lambda_min - lambda_max for each row of X."""
        X = np.atleast_2d(X)
        return X[:, DESIGN_VARIABLES.index("lambda_min")] - X[:, DESIGN_VARIABLES.index("lambda_max")]

    # --- what to simulate and what it means -------------------------------------------------------
    def tasks(self, X: np.ndarray) -> List[Optional[Task]]:
        """One FMU task per row of X; None for a design violating lambda_min <= lambda_max (not simulated)."""
        X = np.atleast_2d(X)
        violation = self.ordering_violation(X)
        return [self.scenario.task(self.suspension(x)) if g <= 0.0 else None for x, g in zip(X, violation)]

    def objectives(self, rms: np.ndarray) -> np.ndarray:
        """Objective values (n, n_obj) from absolute RMS indices (n, 3) in the order of INDICES."""
        raise NotImplementedError

    def controlled(self, batches: Mapping[str, np.ndarray]) -> ControlledObjective:
        """The control-variate estimate of one design from its task's result (its batch mean squares), J's
        interval included; only for a scenario with the control-variate estimator."""
        if not self.scenario.controlled:
            raise ValueError(f"the scenario's estimator is {self.scenario.estimator!r}; a controlled estimate "
                             f"needs estimator = 'control variate'")
        return controlled_objective(batches, self.control, self.reference, PAPER_OBJECTIVE_TERMS)

    def normalised(self, rms: np.ndarray) -> np.ndarray:
        """RMS indices (n, 3) divided by the traditional suspension's on the same scenario."""
        ref = np.array([getattr(self.reference, name) for name in INDICES])
        return np.atleast_2d(rms) / ref

    def outcome(self, X: np.ndarray, results: Sequence[Any]) -> Outcome:
        """Objectives and constraints of a population from the results of :meth:`tasks`.

        ``results[i]`` is an :class:`~fosusp_fmu.indices.IndexRMS`, a
        :class:`~fosusp_fmu.studies.batch.TaskFailure`, or None for a design that was not simulated.
        """
        X = np.atleast_2d(X)
        if len(results) != len(X):
            raise ValueError(f"{len(results)} results for {len(X)} designs")
        rms = np.full((len(X), len(INDICES)), np.nan)
        failed = np.zeros(len(X))
        failures = []
        for i, result in enumerate(results):
            if isinstance(result, TaskFailure):
                failed[i] = 1.0
                failures.append((i, result.message))
                logger.warning("FMU evaluation failed for %s: %s", self.design(X[i]), result.message)
            elif result is not None:
                estimate = self.controlled(result).rms if self.scenario.controlled else result
                rms[i] = [getattr(estimate, name) for name in INDICES]
        succeeded = ~np.isnan(rms[:, 0])
        F = np.full((len(X), self.n_obj), np.inf)
        if succeeded.any():
            F[succeeded] = self.objectives(rms[succeeded])
        G = np.column_stack([self.ordering_violation(X), failed])
        return Outcome(F=F, G=G, rms=rms, simulated=np.array([r is not None for r in results], dtype=bool),
                       failures=failures)

    def _evaluate(self, X, out, *args, **kwargs):
        """Plain pymoo use: run the tasks one after another in this process."""
        results = [run_task(task, errors="return") if task is not None else None for task in self.tasks(X)]
        outcome = self.outcome(X, results)
        out["F"], out["G"] = outcome.F, outcome.G

    # --- reporting ----------------------------------------------------------------------------------
    def describe(self) -> dict:
        """A JSON-friendly description of the problem (what a checkpoint is checked against)."""
        return {
            "problem": type(self).__name__,
            "variables": list(DESIGN_VARIABLES),
            "bounds": {k: list(v) for k, v in self.design_bounds.items()},
            "objectives": list(self.objective_names),
            "constraints": [f"{c} <= 0" for c in CONSTRAINTS],
            "baseline": self.baseline.as_dict(),
            "scenario": self.scenario.describe(),
            "reference_traditional_rms": self.reference.as_dict(),
        }


class PaperDesignProblem(SuspensionDesignProblem):
    """The paper's single objective: J = RMS(BA)/RMS(BA)_trad + RMS(WDL)/RMS(WDL)_trad (minimise)."""

    objective_names = ("J",)

    def objectives(self, rms: np.ndarray) -> np.ndarray:
        ratio = self.normalised(rms)
        return ratio[:, [INDICES.index(name) for name in PAPER_OBJECTIVE_TERMS]].sum(axis=1, keepdims=True)


class ParetoDesignProblem(SuspensionDesignProblem):
    """Three objectives: body acceleration, wheel dynamic load and suspension deflection, each as the
    ratio of its RMS to the traditional suspension's (minimise all three)."""

    objective_names = ("body_acceleration", "wheel_dynamic_load", "suspension_deflection")

    def objectives(self, rms: np.ndarray) -> np.ndarray:
        ratio = self.normalised(rms)
        return ratio[:, [INDICES.index(name) for name in self.objective_names]]
