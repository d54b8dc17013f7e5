"""Run a pymoo algorithm on a suspension design problem, generation by generation, with checkpoints.

:func:`optimise` combines the four separate pieces, none of which knows the others:

* the problem (:mod:`fosusp_fmu.design_problem`: what a design is and what its FMU runs mean),
* the algorithm (any pymoo population algorithm: ``GA`` for the paper's single objective, ``NSGA2``
  for the Pareto front),
* the termination (a number of generations),
* the evaluation engine (:mod:`fosusp_fmu.evaluation`: a local process pool or a Dask cluster).

It drives the algorithm through pymoo's ask-and-tell interface: each generation's offspring are
evaluated as one batch of FMU tasks on the engine and told back to the algorithm.  Randomness comes
only from the algorithm's own generator (seeded from ``seed``) and the road's seed, so a run is
reproducible, and the same on any engine.

Checkpoints: with ``checkpoint=path`` the whole state (the pymoo algorithm with its random generator
and population, the history and the failures) is pickled after every generation, atomically.  Calling
:func:`optimise` again with the same path resumes after the last finished generation without
re-evaluating anything, and gives the same final result as an uninterrupted run; a larger
``generations`` extends a finished run.  A checkpoint is refused if it was written for a different
problem, algorithm class, population size or seed.  Checkpoints are (cloud)pickles: load only your own.

Failed evaluations (the FMU refused or failed on a design) are logged and collected, with the design
and the FMU's message, in :attr:`OptimisationResult.failures`; the design is infeasible for the
algorithm (see the constraints in :mod:`fosusp_fmu.design_problem`).
"""
from __future__ import annotations

import copy
import logging
import math
import os
import pickle
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple, Union

import cloudpickle
import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.problems.static import StaticProblem
from pymoo.termination.max_gen import MaximumGenerationTermination
from tqdm import tqdm

from .design_problem import DESIGN_VARIABLES, SuspensionDesignProblem
from .evaluation import Engine, LocalEngine, evaluate
from .indices import INDICES
from .suspension import Suspension

logger = logging.getLogger(__name__)

CHECKPOINT_FORMAT = 1


@dataclass(frozen=True)
class GenerationRecord:
    """Convergence record of one generation (the population after survival).

    ``best`` and ``mean`` hold, per objective, the minimum and the mean over the feasible members of
    the population (NaN if none is feasible); ``evaluations`` counts the designs evaluated so far
    (pymoo's count, designs violating lambda_min <= lambda_max included), ``simulations`` the FMU runs
    so far, ``failed`` the failed FMU runs of this generation; ``seconds`` is its wall time.
    """

    generation: int
    evaluations: int
    simulations: int
    failed: int
    feasible: int
    best: Tuple[float, ...]
    mean: Tuple[float, ...]
    seconds: float


@dataclass(frozen=True)
class EvaluationFailure:
    """A design the FMU failed on: the generation, the design variables and the FMU's message."""

    generation: int
    design: Dict[str, float]
    message: str


@dataclass
class OptimisationResult:
    """The outcome of :func:`optimise`.

    ``X`` (k, 4), ``F`` (k, n_obj) and ``rms`` (k, 3, absolute RMS in the order of
    :data:`~fosusp_fmu.indices.INDICES`) describe the optimum: one design for a single objective, the
    non-dominated (Pareto) set for several; ``feasible`` says whether it is feasible.  ``population``
    holds the final population's X, F, G and rms.
    """

    problem: Dict[str, Any]
    algorithm: str
    seed: int
    X: np.ndarray
    F: np.ndarray
    rms: np.ndarray
    feasible: bool
    population: Dict[str, np.ndarray]
    history: List[GenerationRecord]
    failures: List[EvaluationFailure]
    engine: str = ""
    resumed_from: int = 0
    suspensions: List[Suspension] = field(default_factory=list)

    @property
    def objective_names(self) -> List[str]:
        return list(self.problem["objectives"])

    @property
    def generations(self) -> int:
        """Finished generations."""
        return len(self.history)

    @property
    def wall_time(self) -> float:
        """Wall time of all generations [s] (over every resumed session)."""
        return float(sum(r.seconds for r in self.history))

    def designs(self) -> List[Dict[str, float]]:
        """The optimum's designs as name -> value."""
        return [dict(zip(DESIGN_VARIABLES, map(float, x))) for x in self.X]

    def to_dict(self) -> Dict[str, Any]:
        """A JSON-friendly dictionary (non-finite numbers as None)."""
        return jsonable({
            "problem": self.problem,
            "algorithm": self.algorithm,
            "engine": self.engine,
            "seed": self.seed,
            "generations": self.generations,
            "evaluations": self.history[-1].evaluations if self.history else 0,
            "simulations": self.history[-1].simulations if self.history else 0,
            "wall_time_s": self.wall_time,
            "optimum": {
                "feasible": self.feasible,
                "designs": self.designs(),
                "objectives": [dict(zip(self.objective_names, map(float, f))) for f in self.F],
                "rms": [dict(zip(INDICES, map(float, r))) for r in self.rms],
            },
            "history": [asdict(r) for r in self.history],
            "failures": [asdict(f) for f in self.failures],
        })


def jsonable(value: Any) -> Any:
    """``value`` with numpy arrays and numbers as plain lists and numbers, non-finite floats as None."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


# --- checkpoints ----------------------------------------------------------------------------------------
def save_checkpoint(path: Union[str, Path], state: Dict[str, Any]) -> None:
    """Pickle ``state`` to ``path`` atomically (a crash mid-write leaves the previous checkpoint)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        # cloudpickle: pymoo's operators hold decorated local functions that plain pickle refuses
        cloudpickle.dump({"format": CHECKPOINT_FORMAT, **state}, f, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(tmp, path)


def load_checkpoint(path: Union[str, Path]) -> Dict[str, Any]:
    """The state saved by :func:`save_checkpoint` (algorithm, seed, history, failures, problem)."""
    with open(path, "rb") as f:
        state = pickle.load(f)
    if state.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path} is not a fosusp optimisation checkpoint of format {CHECKPOINT_FORMAT}")
    return state


# --- one generation -------------------------------------------------------------------------------------
def _feasible_stats(pop, n_obj: int) -> Tuple[int, Tuple[float, ...], Tuple[float, ...]]:
    F, feasible = pop.get("F"), pop.get("FEAS")[:, 0]
    if not feasible.any():
        return 0, (math.nan,) * n_obj, (math.nan,) * n_obj
    Ff = F[feasible]
    return int(feasible.sum()), tuple(map(float, Ff.min(axis=0))), tuple(map(float, Ff.mean(axis=0)))


def _step(algorithm: Algorithm, problem: SuspensionDesignProblem, engine: Engine,
          history: List[GenerationRecord], failures: List[EvaluationFailure]) -> None:
    """Ask the algorithm for a generation, evaluate it on the engine and tell it the results."""
    start = time.perf_counter()
    generation = len(history) + 1
    offspring = algorithm.ask()
    X = offspring.get("X")
    outcome = evaluate(problem, X, engine)
    offspring.set("rms", outcome.rms)
    algorithm.evaluator.eval(StaticProblem(problem, F=outcome.F, G=outcome.G), offspring)
    algorithm.tell(infills=offspring)
    for i, message in outcome.failures:
        failures.append(EvaluationFailure(generation, problem.design(X[i]), message))
    feasible, best, mean = _feasible_stats(algorithm.pop, problem.n_obj)
    previous = history[-1].simulations if history else 0
    history.append(GenerationRecord(
        generation=generation, evaluations=int(algorithm.evaluator.n_eval),
        simulations=previous + int(outcome.simulated.sum()), failed=len(outcome.failures), feasible=feasible,
        best=best, mean=mean, seconds=time.perf_counter() - start))


def optimise(problem: SuspensionDesignProblem, algorithm: Algorithm, generations: int,
             engine: Optional[Engine] = None, seed: int = 0,
             checkpoint: Optional[Union[str, Path]] = None, progress: bool = True) -> OptimisationResult:
    """Run ``algorithm`` on ``problem`` for ``generations`` generations (the first is the initial population).

    ``engine`` evaluates each generation (default :class:`~fosusp_fmu.evaluation.LocalEngine`: a pool of
    one process per CPU); ``seed`` seeds the algorithm's random generator (the road has its own seed in
    the problem's scenario); ``checkpoint`` names a file to save the state to after every generation and
    to resume from if it exists (see the module docstring); ``progress`` shows a bar of generations.
    ``algorithm`` itself is not modified (a copy is run).
    """
    if not (isinstance(generations, int) and generations >= 1):
        raise ValueError(f"generations = {generations!r} is not allowed; it must be an integer >= 1")
    engine = engine if engine is not None else LocalEngine()
    description = problem.describe()
    history: List[GenerationRecord] = []
    failures: List[EvaluationFailure] = []
    if checkpoint is not None and Path(checkpoint).is_file():
        state = load_checkpoint(checkpoint)
        if state["problem"] != description:
            raise ValueError(f"checkpoint {checkpoint} was written for another problem:\n{state['problem']}\n"
                             f"not\n{description}")
        stored = state["algorithm"]
        if state["seed"] != seed or type(stored) is not type(algorithm) or \
                getattr(stored, "pop_size", None) != getattr(algorithm, "pop_size", None):
            raise ValueError(f"checkpoint {checkpoint} was written for {type(stored).__name__} (population "
                             f"{getattr(stored, 'pop_size', None)}) with seed {state['seed']}, not for "
                             f"{type(algorithm).__name__} (population {getattr(algorithm, 'pop_size', None)}) "
                             f"with seed {seed}")
        algorithm, history, failures = state["algorithm"], state["history"], state["failures"]
        problem = algorithm.problem
        logger.info("resuming from %s after generation %d", checkpoint, len(history))
    else:
        algorithm = copy.deepcopy(algorithm)
        algorithm.setup(problem, seed=seed, verbose=False)
    # pymoo's termination only decides when the algorithm finalises; this loop counts the generations
    algorithm.termination = MaximumGenerationTermination(generations)
    resumed_from = len(history)
    bar = tqdm(total=generations, initial=min(resumed_from, generations), disable=not progress,
               desc=f"{type(algorithm).__name__} on {type(problem).__name__}", unit="gen")
    try:
        while len(history) < generations:
            _step(algorithm, problem, engine, history, failures)
            if checkpoint is not None:
                save_checkpoint(checkpoint, {"algorithm": algorithm, "seed": seed, "history": history,
                                             "failures": failures, "problem": description})
            last = history[-1]
            bar.set_postfix(best=", ".join(f"{b:.5g}" for b in last.best), failed=len(failures))
            bar.update()
    finally:
        bar.close()
    return _result(algorithm, problem, seed, history, failures, engine, resumed_from)


def _result(algorithm: Algorithm, problem: SuspensionDesignProblem, seed: int, history, failures,
            engine: Engine, resumed_from: int) -> OptimisationResult:
    opt, pop = algorithm.opt, algorithm.pop
    X = np.atleast_2d(opt.get("X"))
    return OptimisationResult(
        problem=problem.describe(), algorithm=type(algorithm).__name__, seed=seed,
        X=X, F=np.atleast_2d(opt.get("F")), rms=np.atleast_2d(np.array(list(opt.get("rms")), dtype=float)),
        feasible=bool(np.all(opt.get("FEAS"))),
        population={"X": pop.get("X"), "F": pop.get("F"), "G": pop.get("G"),
                    "rms": np.array(list(pop.get("rms")), dtype=float)},
        history=list(history), failures=list(failures), engine=repr(engine), resumed_from=resumed_from,
        suspensions=[problem.suspension(x) for x in X])
