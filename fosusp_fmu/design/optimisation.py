"""Run a pymoo algorithm on a suspension design problem, generation by generation, with checkpoints.

:func:`optimise` combines the four separate pieces, none of which knows the others:

* the problem (:mod:`fosusp_fmu.design.problem`: what a design is and what its FMU runs mean),
* the algorithm (any pymoo population algorithm: ``GA`` for the paper's single objective, ``NSGA2``
  for the Pareto front),
* the termination (a number of generations),
* the evaluation engine (:mod:`fosusp_fmu.design.evaluation`: a local process pool or a Dask cluster).

It drives the algorithm through pymoo's ask-and-tell interface: each generation's offspring are
evaluated as one batch of FMU tasks on the engine and told back to the algorithm.  Randomness comes
only from the algorithm's own generator (seeded from ``seed``) and the road's seed, so a run is
reproducible, and the same on any engine.

Checkpoints: with ``checkpoint=path`` the state after every finished generation is written, atomically,
as a JSON document that holds data only (nothing in it can run code, so a checkpoint from anyone is safe
to load): a schema name and version, the run's settings (problem description with its scenario,
algorithm class, population size, seed), the history and failures, and the algorithm's state (its
random generator's state, generation and evaluation counters, and the population with every attribute
pymoo keeps on an individual).  Calling :func:`optimise` again with the same path rebuilds the
algorithm from that state and resumes after the last finished generation without re-evaluating
anything, giving the same final result as an uninterrupted run; a larger ``generations`` extends a
finished run.  A checkpoint that is not valid JSON of this schema and version, or was written for
another run, or holds a design that is not a finite vector of the problem's variables inside its bounds,
is refused with a :class:`CheckpointError` naming the file and what differs; a refused checkpoint is
left as it is.  :func:`check_checkpoint` makes these checks without simulating anything; given a
problem made with the checkpoint's own reference (:func:`recorded_reference`) a caller refuses a
checkpoint before the traditional reference is simulated (only a reference that differs, from a model
that changed, shows after it).

Failed evaluations (the FMU refused or failed on a design) are logged and collected, with the design
and the FMU's message, in :attr:`OptimisationResult.failures`; the design is infeasible for the
algorithm (see the constraints in :mod:`fosusp_fmu.design.problem`).
"""
from __future__ import annotations

import copy
import json
import logging
import math
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.individual import Individual
from pymoo.core.population import Population
from pymoo.problems.static import StaticProblem
from pymoo.termination.max_gen import MaximumGenerationTermination
from pymoo.util.optimum import filter_optimum
from tqdm import tqdm

from .problem import DESIGN_VARIABLES, SuspensionDesignProblem
from .evaluation import Engine, LocalEngine, evaluate
from ..files.reading import InputFileError, load_json, read_bytes
from ..files.writing import write_atomic
from ..indices import INDICES, IndexRMS
from ..suspension import Suspension

__all__ = ["CHECKPOINT_LIMIT", "CHECKPOINT_SCHEMA", "CHECKPOINT_VERSION", "CheckpointError", "EvaluationFailure",
           "GenerationRecord", "OptimisationResult", "check_checkpoint", "check_designs", "check_failures",
           "checkpoint_state", "jsonable", "load_checkpoint", "logger", "optimise", "optimize", "recorded_reference",
           "run_settings", "save_checkpoint"]

logger = logging.getLogger(__name__)

CHECKPOINT_SCHEMA = "fosusp-optimisation-checkpoint"
CHECKPOINT_VERSION = 2
"""Version of the checkpoint layout; 1 was a pickle, which is no longer read."""
CHECKPOINT_LIMIT = 256 << 20
"""Largest checkpoint file read [bytes] (measured: about 0.6 KiB per member of the population and 0.2 KiB
per generation)."""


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

    ``X``, ``F`` and ``rms`` (absolute RMS in the order of :data:`~fosusp_fmu.indices.INDICES`) describe the
    optimum in pymoo's shapes: for a single objective one design, ``X`` (4,), ``F`` (1,), ``rms`` (3,); for
    several the non-dominated (Pareto) set, ``X`` (k, 4), ``F`` (k, n_obj), ``rms`` (k, 3) (:meth:`rows`
    gives the 2-D form in both cases); ``feasible`` says whether it is feasible.  ``population``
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

    def rows(self) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``X``, ``F`` and ``rms`` with one row per design of the optimum (k = 1 for a single objective)."""
        return np.atleast_2d(self.X), np.atleast_2d(self.F), np.atleast_2d(self.rms)

    def designs(self) -> List[Dict[str, float]]:
        """The optimum's designs as name -> value."""
        return [dict(zip(DESIGN_VARIABLES, map(float, x))) for x in self.rows()[0]]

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
                "objectives": [dict(zip(self.objective_names, map(float, f))) for f in self.rows()[1]],
                "rms": [dict(zip(INDICES, map(float, r))) for r in self.rows()[2]],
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
class CheckpointError(ValueError):
    """A checkpoint file that cannot be resumed from: unreadable, corrupt, another version or another run."""


def _encode(value: Any) -> Any:
    """A value pymoo keeps on an individual as JSON data (arrays keep their dtype and shape)."""
    if isinstance(value, np.ndarray):
        return {"ndarray": _encode(value.tolist()), "dtype": str(value.dtype), "shape": list(value.shape)}
    if isinstance(value, (list, tuple)):
        return [_encode(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if value is None or isinstance(value, (int, float, str)):
        return value
    raise TypeError(f"a checkpoint cannot store a {type(value).__name__}")


def _decode(value: Any) -> Any:
    if isinstance(value, dict) and "ndarray" in value:
        return np.array(value["ndarray"], dtype=value["dtype"]).reshape(value["shape"])
    if isinstance(value, list):
        return [_decode(v) for v in value]
    return value


_CORE = ("X", "F", "G", "H", "CV")


def _population_state(pop: Population) -> List[Dict[str, Any]]:
    return [{"core": {k: _encode(getattr(ind, k)) for k in _CORE}, "data": {k: _encode(v) for k, v in ind.data.items()},
             "evaluated": sorted(ind.evaluated)} for ind in pop]


def _population(records: List[Dict[str, Any]]) -> Population:
    individuals = []
    for record in records:
        ind = Individual(**{k: _decode(v) for k, v in record["core"].items()},
                         **{k: _decode(v) for k, v in record["data"].items()})
        ind.evaluated = set(record["evaluated"])
        individuals.append(ind)
    return Population.create(*individuals)


def run_settings(problem: SuspensionDesignProblem, algorithm: Algorithm, seed: int) -> Dict[str, Any]:
    """What identifies a run: a checkpoint resumes only a run with exactly these settings."""
    return json.loads(json.dumps(jsonable({"problem": problem.describe(), "algorithm": type(algorithm).__name__,
                                           "population": getattr(algorithm, "pop_size", None), "seed": seed})))


def checkpoint_state(algorithm: Algorithm, settings: Dict[str, Any], history: List[GenerationRecord],
                     failures: List[EvaluationFailure]) -> Dict[str, Any]:
    """The JSON document of a checkpoint after ``len(history)`` finished generations."""
    return {"schema": CHECKPOINT_SCHEMA, "version": CHECKPOINT_VERSION, "run": settings,
            "generations": len(history), "history": [asdict(r) for r in history],
            "failures": [asdict(f) for f in failures],
            "algorithm": {"random_state": algorithm.random_state.bit_generator.state, "n_iter": algorithm.n_iter,
                          "n_eval": algorithm.evaluator.n_eval, "population": _population_state(algorithm.pop)}}


def save_checkpoint(path: Union[str, Path], state: Dict[str, Any]) -> None:
    """Write ``state`` as JSON to ``path`` atomically (a crash mid-write leaves the previous checkpoint; a
    symbolic link is kept and its target written: :func:`fosusp_fmu.files.writing.write_atomic`)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, json.dumps(state, allow_nan=True) + "\n")  # NaN/inf objectives round-trip exactly


def load_checkpoint(path: Union[str, Path]) -> Dict[str, Any]:
    """The state saved by :func:`save_checkpoint`; :class:`CheckpointError` unless it is one of this version
    (read with the limits of :mod:`fosusp_fmu.files.reading`: a regular file of at most
    :data:`CHECKPOINT_LIMIT` bytes, nested at most :data:`~fosusp_fmu.files.reading.MAX_JSON_DEPTH` deep)."""
    try:
        state = load_json(read_bytes(path, CHECKPOINT_LIMIT, "a checkpoint").decode("utf-8"), path)
    except OSError as exc:
        raise CheckpointError(f"cannot read {path}: {exc.strerror}") from None
    except InputFileError as exc:
        raise CheckpointError(str(exc)) from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"{path} is not a fosusp checkpoint (not JSON: {exc})") from None
    if not isinstance(state, dict) or state.get("schema") != CHECKPOINT_SCHEMA:
        raise CheckpointError(f"{path} is not a fosusp optimisation checkpoint (no schema {CHECKPOINT_SCHEMA!r})")
    if state.get("version") != CHECKPOINT_VERSION:
        raise CheckpointError(f"{path} is a checkpoint of version {state.get('version')!r}; this fosusp reads "
                              f"version {CHECKPOINT_VERSION} only (start a new run or use the fosusp that wrote it)")
    missing = [k for k in ("run", "generations", "history", "failures", "algorithm") if k not in state]
    if missing:
        raise CheckpointError(f"{path} is a corrupt checkpoint: missing {missing}")
    return state


def check_failures(state: Dict[str, Any], path: Union[str, Path]) -> None:
    """Refuse (:class:`CheckpointError`) a checkpoint whose ``failures`` is not a list of failed evaluations
    as many as its history counts (``{}`` or ``[]`` where generations failed is a corrupt or edited file)."""
    history, failures = state["history"], state["failures"]
    if not (isinstance(history, list) and all(isinstance(r, dict) for r in history)):
        raise CheckpointError(f"{path} is a corrupt checkpoint (its history is not a list of generations)")
    if not (isinstance(failures, list) and all(isinstance(f, dict) for f in failures)):
        raise CheckpointError(f"{path} is a corrupt checkpoint (its failures, {failures!r:.40}, are not a list of "
                              f"failed evaluations)")
    counted = [r.get("failed") for r in history]
    if not all(isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in counted) \
            or sum(counted) != len(failures):
        raise CheckpointError(f"{path} is a corrupt checkpoint (its history counts {counted!r:.60} failed "
                              f"evaluation(s) per generation, its list of failures holds {len(failures)})")


def check_designs(state: Dict[str, Any], path: Union[str, Path], bounds: Mapping[str, Tuple[float, float]]) -> None:
    """Refuse (:class:`CheckpointError`) a checkpoint whose population holds a design ``X`` that is not a
    float vector of the design variables (:data:`~fosusp_fmu.design.problem.DESIGN_VARIABLES`), finite and
    inside ``bounds``.  Needs no simulation, so a bad file is refused before any run starts."""
    xl = np.array([bounds[v][0] for v in DESIGN_VARIABLES])
    xu = np.array([bounds[v][1] for v in DESIGN_VARIABLES])
    try:
        records = state["algorithm"]["population"]
        designs = [record["core"]["X"] for record in records]
    except (KeyError, TypeError) as exc:
        raise CheckpointError(f"{path} is a corrupt checkpoint (its population has no designs: "
                              f"{type(exc).__name__}: {exc})") from None
    for k, encoded in enumerate(designs):
        where = f"{path}: design {k} of the population"
        if not (isinstance(encoded, dict) and encoded.get("dtype") == "float64"
                and encoded.get("shape") == [len(DESIGN_VARIABLES)]):
            raise CheckpointError(f"{where} is not a float64 vector of the {len(DESIGN_VARIABLES)} design variables "
                                  f"{list(DESIGN_VARIABLES)}")
        try:
            x = _decode(encoded)
        except (KeyError, TypeError, ValueError) as exc:
            raise CheckpointError(f"{where} cannot be read ({type(exc).__name__}: {exc})") from None
        bad = [f"{name} = {value!r}" for name, value, lo, hi in zip(DESIGN_VARIABLES, x.tolist(), xl, xu)
               if not (math.isfinite(value) and lo <= value <= hi)]
        if bad:
            raise CheckpointError(f"{where} has {', '.join(bad)}, outside the problem's bounds "
                                  + ", ".join(f"{lo:g} <= {name} <= {hi:g}" for name, lo, hi in zip(DESIGN_VARIABLES, xl, xu))
                                  + "; the file is corrupt or was edited")


def _differences(there: Any, here: Any, where: str = "") -> List[str]:
    """Where two run settings differ, as 'key: A there, B here' lines."""
    if isinstance(there, dict) and isinstance(here, dict):
        return [d for k in sorted(set(there) | set(here), key=str)
                for d in _differences(there.get(k), here.get(k), f"{where}.{k}" if where else str(k))]
    return [] if there == here else [f"{where}: {there!r} there, {here!r} here"]


def recorded_reference(state: Dict[str, Any], path: Union[str, Path]) -> IndexRMS:
    """The traditional suspension's RMS a checkpoint's run was written with.

    A problem made with it (``reference=``) has the checkpoint's settings if everything else matches, so
    :func:`check_checkpoint` can refuse a checkpoint of another run before the reference is simulated.
    """
    try:
        recorded = state["run"]["problem"]["reference_traditional_rms"]
        return IndexRMS(**{name: float(recorded[name]) for name in INDICES})
    except (KeyError, TypeError, ValueError) as exc:
        raise CheckpointError(f"{path} is a corrupt checkpoint (no reference RMS in its settings: "
                              f"{type(exc).__name__}: {exc})") from None


def check_checkpoint(state: Dict[str, Any], path: Union[str, Path], problem: SuspensionDesignProblem,
                     algorithm: Algorithm, seed: int) -> None:
    """Refuse (:class:`CheckpointError`) a checkpoint written for another run, naming what differs, or
    holding a bad design (:func:`check_designs`).  Simulates nothing."""
    differences = sorted(_differences(state["run"], run_settings(problem, algorithm, seed)),
                         key=lambda d: d.partition(":")[0].count("."))
    if differences:  # the run's own settings (seed, population) first, the problem's details after
        shown = "; ".join(differences[:6]) + (f"; and {len(differences) - 6} more" if len(differences) > 6 else "")
        raise CheckpointError(f"{path} was written for another run ({shown}); use another checkpoint file or "
                              f"the settings it was written with")
    check_failures(state, path)
    check_designs(state, path, dict(zip(DESIGN_VARIABLES, zip(problem.xl, problem.xu))))


def _restore(state: Dict[str, Any], path: Union[str, Path], settings: Dict[str, Any], algorithm: Algorithm,
             problem: SuspensionDesignProblem, seed: int) -> Tuple[Algorithm, List[GenerationRecord],
                                                                   List[EvaluationFailure]]:
    """The algorithm, history and failures of a checkpoint already checked against this run
    (:func:`check_checkpoint`); :class:`CheckpointError` if its state cannot be rebuilt."""
    try:
        saved = state["algorithm"]
        history = [GenerationRecord(**{**r, "best": tuple(r["best"]), "mean": tuple(r["mean"])})
                   for r in state["history"]]
        failures = [EvaluationFailure(**f) for f in state["failures"]]
        algorithm = copy.deepcopy(algorithm)
        algorithm.setup(problem, seed=seed, verbose=False)
        if history:
            algorithm.random_state.bit_generator.state = saved["random_state"]
            algorithm.pop = _population(saved["population"])
            algorithm.opt = filter_optimum(algorithm.pop, least_infeasible=True)
            algorithm.n_iter = int(saved["n_iter"])
            algorithm.evaluator.n_eval = int(saved["n_eval"])
            algorithm.is_initialized = True
            algorithm.start_time = time.time()
    except (KeyError, TypeError, ValueError) as exc:
        raise CheckpointError(f"{path} is a corrupt checkpoint ({type(exc).__name__}: {exc})") from None
    if len(history) != state["generations"] or (history and len(algorithm.pop) != settings["population"]):
        raise CheckpointError(f"{path} is a corrupt checkpoint (its generation count or population size is wrong)")
    return algorithm, history, failures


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

    ``engine`` evaluates each generation (default :class:`~fosusp_fmu.design.evaluation.LocalEngine`: a pool of
    one process per CPU); ``seed`` seeds the algorithm's random generator (the road has its own seed in
    the problem's scenario); ``checkpoint`` names a file to save the state to after every generation and
    to resume from if it exists (see the module docstring); ``progress`` shows a bar of generations.
    ``algorithm`` itself is not modified (a copy is run).
    """
    if isinstance(generations, bool) or not (isinstance(generations, int) and generations >= 1):
        raise ValueError(f"optimise (optimize): generations = {generations!r} is not allowed; it must be an integer "
                         f">= 1")
    engine = engine if engine is not None else LocalEngine()
    history: List[GenerationRecord] = []
    failures: List[EvaluationFailure] = []
    settings = run_settings(problem, algorithm, seed)
    if checkpoint is not None and Path(checkpoint).exists():
        state = load_checkpoint(checkpoint)
        check_checkpoint(state, checkpoint, problem, algorithm, seed)
        algorithm, history, failures = _restore(state, checkpoint, settings, algorithm, problem, seed)
        message = f"resumed from generation {len(history)} (checkpoint {checkpoint})"
        logger.info(message)
        if progress:
            print(message, file=sys.stderr)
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
                save_checkpoint(checkpoint, checkpoint_state(algorithm, settings, history, failures))
            last = history[-1]
            bar.set_postfix(best=", ".join(f"{b:.5g}" for b in last.best), failed=len(failures))
            bar.update()
    finally:
        bar.close()
    return _result(algorithm, problem, seed, history, failures, engine, resumed_from)


optimize = optimise
"""The same function by its American spelling."""


def _result(algorithm: Algorithm, problem: SuspensionDesignProblem, seed: int, history, failures,
            engine: Engine, resumed_from: int) -> OptimisationResult:
    opt, pop = algorithm.opt, algorithm.pop
    X = np.atleast_2d(opt.get("X"))
    F, rms = np.atleast_2d(opt.get("F")), np.atleast_2d(np.array(list(opt.get("rms")), dtype=float))
    if problem.n_obj == 1:   # pymoo's shapes: one design
        X, F, rms = X[0], F[0], rms[0]
    return OptimisationResult(
        problem=problem.describe(), algorithm=type(algorithm).__name__, seed=seed, X=X, F=F, rms=rms,
        feasible=bool(np.all(opt.get("FEAS"))),
        population={"X": pop.get("X"), "F": pop.get("F"), "G": pop.get("G"),
                    "rms": np.array(list(pop.get("rms")), dtype=float)},
        history=list(history), failures=list(failures), engine=repr(engine), resumed_from=resumed_from,
        suspensions=[problem.suspension(x) for x in np.atleast_2d(X)])
