"""Design optimisation: the paper's GA and NSGA-II through the FMU, engines, checkpoints, failures, reports.

CI-sized: populations of 6-8, 3 generations, a 5 s class-C road at 1 ms (about 0.2 s per FMU run).
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import asdict

import numpy as np
import pytest
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA

from fosusp_fmu.studies.batch import TaskFailure
from fosusp_fmu.design.problem import (DEFAULT_BOUNDS, DESIGN_VARIABLES, PAPER_OPTIMUM, PaperDesignProblem,
                                       ParetoDesignProblem, Scenario)
from fosusp_fmu.design.evaluation import DaskEngine, LocalEngine
from fosusp_fmu.indices import INDICES, IndexRMS
from fosusp_fmu.design.optimisation import CheckpointError, load_checkpoint, optimise
from fosusp_fmu.design.report import rms_table, rms_table_markdown, save_result, table4_suspensions
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension

SEED = 1
GENERATIONS = 3


@pytest.fixture(scope="module")
def scenario():
    return Scenario(road=RandomRoad("C", speed=20.0, seed=1), step=1e-3, duration=5.0, transient=1.0)


@pytest.fixture(scope="module")
def problem(scenario, fmu_path):
    return PaperDesignProblem(scenario)


@pytest.fixture(scope="module")
def ga_run(problem):
    """The reference small run: GA, population 8, 3 generations, local pool of 2 processes."""
    return optimise(problem, GA(pop_size=8), GENERATIONS, engine=LocalEngine(workers=2), seed=SEED,
                    progress=False)


def _comparable(result):
    """Everything of a result that must not depend on the engine or on interruptions (not wall times)."""
    history = [{k: v for k, v in asdict(r).items() if k != "seconds"} for r in result.history]
    return {"X": result.X.tolist(), "F": result.F.tolist(), "rms": result.rms.tolist(),
            "population": {k: v.tolist() for k, v in result.population.items()},
            "history": history, "failures": [asdict(f) for f in result.failures]}


class CountingEngine:
    """A local engine that counts the FMU tasks it runs and can stop the run at a given call."""

    def __init__(self, interrupt_at_call=None):
        self.inner = LocalEngine(workers=2)
        self.calls = 0
        self.tasks = 0
        self.interrupt_at_call = interrupt_at_call

    def run(self, tasks):
        self.calls += 1
        if self.calls == self.interrupt_at_call:
            raise KeyboardInterrupt("simulated interruption")
        self.tasks += len(tasks)
        return self.inner.run(tasks)


# --- the problem --------------------------------------------------------------------------------------
def test_bounds_hold_the_paper_optimum_and_the_defaults():
    defaults = Suspension()
    for name in DESIGN_VARIABLES:
        lo, hi = DEFAULT_BOUNDS[name]
        assert lo <= PAPER_OPTIMUM[name] <= hi
        assert lo <= getattr(defaults, name) <= hi
    assert 1.0 < DEFAULT_BOUNDS["mu"][0] and DEFAULT_BOUNDS["mu"][1] <= 2.0
    assert DEFAULT_BOUNDS["lambda_min"][0] >= 0.0


def test_outcome_constraints_and_failures_without_the_fmu(scenario):
    reference = IndexRMS(2.0, 0.01, 1000.0)
    p = PaperDesignProblem(scenario, reference=reference)
    X = np.array([[1500.0, 0.1, 0.0, 1.7],      # simulated
                  [1500.0, 0.1, 0.2, 1.7],      # lambda_min > lambda_max: not simulated
                  [1500.0, 0.1, 0.05, 1.7]])    # the FMU "failed"
    tasks = p.tasks(X)
    assert tasks[0] is not None and tasks[1] is None and tasks[2] is not None
    assert tasks[0].suspension == Suspension(c=1500.0, lambda_max=0.1, lambda_min=0.0, mu=1.7)
    results = [IndexRMS(1.0, 0.02, 500.0), None, TaskFailure(tasks[2], "refused")]
    out = p.outcome(X, results)
    assert out.F[0, 0] == pytest.approx(1.0 / 2.0 + 500.0 / 1000.0, rel=1e-15)
    assert math.isinf(out.F[1, 0]) and math.isinf(out.F[2, 0])
    np.testing.assert_array_equal(out.G[:, 0], [-0.1, 0.1, -0.05])
    np.testing.assert_array_equal(out.G[:, 1], [0.0, 0.0, 1.0])
    assert out.failures == [(2, "refused")]
    np.testing.assert_array_equal(out.simulated, [True, False, True])
    assert np.isnan(out.rms[1]).all() and np.isnan(out.rms[2]).all()
    pareto = ParetoDesignProblem(scenario, reference=reference).outcome(X, results)
    np.testing.assert_allclose(pareto.F[0], [0.5, 0.5, 2.0], rtol=1e-15)


def test_traditional_design_scores_two_and_paper_optimum_is_evaluated(problem):
    X = np.array([[1500.0, 0.0, 0.0, 1.7], [PAPER_OPTIMUM[v] for v in DESIGN_VARIABLES]])
    F, G = problem.evaluate(X, return_values_of=["F", "G"])   # plain pymoo use: in this process
    assert F[0, 0] == pytest.approx(2.0, abs=1e-12)  # the reference itself, on the same road
    assert np.isfinite(F[1, 0]) and np.all(G <= 0.0)


# --- the GA -------------------------------------------------------------------------------------------
def test_small_ga_improves_and_respects_the_constraints(problem, ga_run):
    history = ga_run.history
    assert [r.generation for r in history] == [1, 2, 3]
    assert history[-1].best[0] < history[0].best[0]
    assert all(b.best[0] >= a.best[0] for a, b in zip(history[1:], history[:-1]))  # elitist: never worse
    assert all(r.best[0] <= r.mean[0] for r in history)
    assert ga_run.feasible and not ga_run.failures
    assert ga_run.X.shape == (4,) and ga_run.F.shape == (1,) and ga_run.rms.shape == (3,)   # pymoo's shapes
    x = ga_run.X
    lo, hi = problem.bounds()
    assert np.all(lo <= x) and np.all(x <= hi)
    assert x[DESIGN_VARIABLES.index("lambda_min")] <= x[DESIGN_VARIABLES.index("lambda_max")]
    # the reported objective is J of the reported RMS, normalised by the traditional suspension
    ref = problem.reference
    rms = dict(zip(INDICES, ga_run.rms))
    j = rms["body_acceleration"] / ref.body_acceleration + rms["wheel_dynamic_load"] / ref.wheel_dynamic_load
    assert ga_run.F[0] == pytest.approx(j, rel=1e-14)
    assert ga_run.suspensions[0] == problem.suspension(x)
    feasible = ga_run.population["G"].max(axis=1) <= 0.0
    assert np.all(ga_run.population["X"][feasible, 2] <= ga_run.population["X"][feasible, 1])


def test_dask_cluster_gives_the_same_result_as_the_local_pool(problem, ga_run, tmp_path):
    distributed = pytest.importorskip("distributed")
    import dask

    # Dask's scratch folder (lock files it never removes) in the test's folder, not the machine's /tmp
    with dask.config.set({"temporary-directory": str(tmp_path / "dask")}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster:
        with DaskEngine(cluster.scheduler_address) as engine:
            dask_run = optimise(problem, GA(pop_size=8), GENERATIONS, engine=engine, seed=SEED, progress=False)
    assert _comparable(dask_run) == _comparable(ga_run)


def test_resume_after_interruption_gives_the_uninterrupted_result(problem, ga_run, tmp_path):
    checkpoint = tmp_path / "ga.json"
    interrupted = CountingEngine(interrupt_at_call=3)
    with pytest.raises(KeyboardInterrupt):
        optimise(problem, GA(pop_size=8), GENERATIONS, engine=interrupted, seed=SEED, checkpoint=checkpoint,
                 progress=False)
    assert len(load_checkpoint(checkpoint)["history"]) == 2
    resumed_engine = CountingEngine()
    resumed = optimise(problem, GA(pop_size=8), GENERATIONS, engine=resumed_engine, seed=SEED,
                       checkpoint=checkpoint, progress=False)
    assert resumed.resumed_from == 2
    assert resumed_engine.calls == 1  # only the third generation was evaluated
    assert resumed_engine.tasks == ga_run.history[2].simulations - ga_run.history[1].simulations
    assert _comparable(resumed) == _comparable(ga_run)
    # a finished run resumes to itself without evaluating anything
    again = CountingEngine()
    assert _comparable(optimise(problem, GA(pop_size=8), GENERATIONS, engine=again, seed=SEED,
                                checkpoint=checkpoint, progress=False)) == _comparable(ga_run)
    assert again.calls == 0


def test_checkpoint_of_another_run_is_refused(problem, tmp_path):
    checkpoint = tmp_path / "small.json"
    optimise(problem, GA(pop_size=4), 1, engine=LocalEngine(1), seed=SEED, checkpoint=checkpoint, progress=False)
    with pytest.raises(CheckpointError, match=r"another run \(population: 4 there, 8 here\)"):
        optimise(problem, GA(pop_size=8), 1, engine=LocalEngine(1), seed=SEED, checkpoint=checkpoint,
                 progress=False)
    with pytest.raises(CheckpointError, match=r"seed: 1 there, 2 here"):
        optimise(problem, GA(pop_size=4), 1, engine=LocalEngine(1), seed=2, checkpoint=checkpoint, progress=False)
    other = PaperDesignProblem(Scenario(road=RandomRoad("C", speed=20.0, seed=1), step=1e-3, duration=4.0,
                                        transient=1.0))
    with pytest.raises(CheckpointError, match=r"problem\.scenario\.duration: 5\.0 there, 4\.0 here"):
        optimise(other, GA(pop_size=4), 1, engine=LocalEngine(1), seed=SEED, checkpoint=checkpoint, progress=False)


def test_failed_evaluations_are_reported_and_infeasible(caplog):
    # mu up to 2.4: the FMU refuses mu > 2, so some designs fail (a deliberately bad bound); the lambda
    # bounds keep lambda_min <= lambda_max, so every design is simulated
    scenario = Scenario(road=RandomRoad("C", seed=2), duration=1.0, transient=0.5)
    bounds = {**DEFAULT_BOUNDS, "lambda_max": (0.1, 0.5), "lambda_min": (0.0, 0.05), "mu": (1.6, 2.4)}
    p = PaperDesignProblem(scenario, bounds=bounds)
    with caplog.at_level("WARNING", logger="fosusp_fmu.design.problem"):
        result = optimise(p, GA(pop_size=6), 2, engine=LocalEngine(workers=2), seed=3, progress=False)
    assert result.failures, "expected some designs with mu > 2"
    for failure in result.failures:
        assert failure.design["mu"] > 2.0
        assert set(failure.design) == set(DESIGN_VARIABLES)
        assert "mu" in failure.message
    assert sum(r.failed for r in result.history) == len(result.failures)
    assert sum("FMU evaluation failed" in m for m in caplog.messages) == len(result.failures)
    # failed designs are infeasible, never the optimum
    assert result.feasible and result.X[DESIGN_VARIABLES.index("mu")] <= 2.0
    failed = result.population["G"][:, 1] > 0.0
    assert np.all(result.population["X"][failed, 3] > 2.0)


# --- beyond the paper: the Pareto front --------------------------------------------------------------
def test_nsga2_returns_a_pareto_front(scenario, problem, tmp_path):
    pareto = ParetoDesignProblem(scenario, reference=problem.reference)
    result = optimise(pareto, NSGA2(pop_size=8), GENERATIONS, engine=LocalEngine(workers=2), seed=SEED,
                      progress=False)
    F = result.F
    assert F.shape[1] == 3 and len(F) >= 2 and result.feasible
    for a in F:  # mutually non-dominated
        assert not any(np.all(b <= a) and np.any(b < a) for b in F)
    np.testing.assert_allclose(F, pareto.normalised(result.rms)[:, [0, 2, 1]], rtol=1e-14)
    paths = save_result(result, tmp_path, "pareto")
    assert paths["pareto"].stat().st_size > 0


# --- reports ------------------------------------------------------------------------------------------
def test_results_are_saved_as_json_csv_and_png(ga_run, tmp_path):
    paths = save_result(ga_run, tmp_path, "ga", extra={"note": "test"})
    summary = json.loads(paths["json"].read_text())
    assert summary["note"] == "test" and summary["generations"] == GENERATIONS
    assert summary["optimum"]["designs"][0] == pytest.approx(ga_run.designs()[0])
    assert summary["history"][-1]["best"][0] == pytest.approx(ga_run.history[-1].best[0])
    with open(paths["history"]) as f:
        rows = list(csv.DictReader(f))
    assert [int(r["generation"]) for r in rows] == [1, 2, 3]
    assert float(rows[-1]["best_J"]) == pytest.approx(ga_run.F[0])
    with open(paths["population"]) as f:
        assert len(list(csv.DictReader(f))) == 8
    assert paths["convergence"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_table4_rows(problem, ga_run):
    rows = table4_suspensions(ga_run.suspensions[0])
    assert list(rows) == ["traditional", "P-FOIB", "SA-FOIB", "GA optimum", "paper's GA optimum"]
    assert rows["P-FOIB"].control == 0 and rows["P-FOIB"].lambda_max == 0.1 and rows["P-FOIB"].mu == 1.7
    table = rms_table(problem.scenario, rows, engine=LocalEngine(workers=2))
    assert table["traditional"] == problem.reference
    assert table["GA optimum"].body_acceleration == pytest.approx(ga_run.rms[0], rel=1e-15)
    text = rms_table_markdown(table)
    assert text.count("\n") == 2 + len(rows) and "2666.7" in text
