"""Refusals of the public Python API name what the user called.

The rule: every refusal of bad input (ValueError for a value, TypeError for a type, KeyError for an unknown
name, the project's own errors such as FmuError for what the FMU refuses) raised from a public function,
class or method starts with the name of that public function or class (``rms_interval: ...``,
``RandomRoad: ...``, ``FmuSession.run: ...``), never with an internal helper's, and says the offending value
and what is allowed.  Nothing is clamped silently.

Each case below calls the public entry with one bad argument and checks the exception type, that the message
starts with the public name, and that it holds the offending value and what is allowed.  The runs the index
functions take are 1.5 s records at 1 ms on the native FMU, made once for the module.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np
import pytest

from fosusp_fmu.analytical import averaging_gains, describing_function, linear_gains, lyapunov_rms, random_rms, slow_flow
from fosusp_fmu.design.controlled_objective import controlled_objective
from fosusp_fmu.design.evaluation import LocalEngine
from fosusp_fmu.design.optimisation import optimise
from fosusp_fmu.design.problem import PaperDesignProblem, Scenario
from fosusp_fmu.fmi.session import FmuError, FmuSession
from fosusp_fmu.indices import (a_w_interval, comfort_indices, controlled_index, exact_road_holding,
                                harmonic_amplitude, index_rms, liftoff_fraction_standard_error, liftoff_interval,
                                objective_change, objective_interval, psd, resonance_peaks, rms_interval, rms_ratio,
                                road_holding, run_indices, stationary_rms, valve_duty)
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from fosusp_fmu.performance import IndexRMS
from fosusp_fmu.reporting.plots import result_figure
from fosusp_fmu.roads import HarmonicRoad, MeasuredRoad, RandomRoad, RoadSamples
from fosusp_fmu.studies.batch import run_many
from fosusp_fmu.studies.controlled_rms import controlled_random_rms
from fosusp_fmu.studies.sweeps import UnresolvedFrequencyError, compare_averaging, frequency_sweep
from fosusp_fmu.suspension import Suspension

SWITCHING = Suspension()
PASSIVE = SWITCHING.passive()
ROAD = RandomRoad("C", seed=1)
STEP, DURATION = 1e-3, 1.5


@dataclass
class Runs:
    """What the cases need: a session, a record, runs on it and a run on another record."""

    session: FmuSession
    record: RoadSamples
    switching: Any
    passive: Any
    other: Any


@pytest.fixture(scope="module")
def runs():
    with FmuSession(ensure_native_fmu()) as session:
        record = ROAD.sample_steps(STEP, DURATION)
        other = RandomRoad("C", seed=2).sample_steps(STEP, DURATION)
        yield Runs(session, record, session.run(SWITCHING, record), session.run(PASSIVE, record),
                   session.run(PASSIVE, other))


@dataclass(frozen=True)
class Case:
    """``call(runs)`` must raise ``error`` with a message starting with ``name`` and holding ``holds``."""

    name: str
    call: Callable[[Runs], Any]
    error: type
    holds: Sequence[str]


def t_x(r: Runs, name: str = "body_acceleration"):
    return r.switching.time, r.switching[name]


CASES = {
    # --- runs through FMI
    "run-mu": Case("FmuSession.run", lambda r: r.session.run(SWITCHING.with_(mu=2.5), r.record), FmuError,
                   ["mu = 2.5 is not allowed", "allowed: 1.000001 <= mu <= 2"]),
    "run-nan-damping": Case("FmuSession.run", lambda r: r.session.run(SWITCHING.with_(c=float("nan")), r.record),
                            FmuError, ["c = nan is not allowed", "allowed: 0 <= c"]),
    "run-numerics": Case("FmuSession.run", lambda r: r.session.run(SWITCHING, r.record, numerics={"internal_step": -1}),
                         FmuError, ["internal_step = -1.0 is not allowed", "allowed: 1e-06 <= internal_step"]),
    "run-unknown-numerics": Case("FmuSession.run", lambda r: r.session.run(SWITCHING, r.record, numerics={"step": 1}),
                                 KeyError, ["['step']", "known: "]),
    "run-unknown-output": Case("FmuSession.run", lambda r: r.session.run(SWITCHING, r.record, outputs=["accel"]),
                               KeyError, ["['accel']", "its outputs are: body_acceleration"]),
    "run-mismatched-record": Case("FmuSession.run", lambda r: r.session.run(
        SWITCHING, RoadSamples(r.record.time, r.record.value, r.record.midpoint[:-3])), ValueError,
        ["1501 grid values and 1497 midpoints", "len(value) = len(midpoint) + 1"]),
    "run-empty-record": Case("FmuSession.run", lambda r: r.session.run(
        SWITCHING, RoadSamples(np.array([]), np.array([]), np.array([]))), ValueError,
        ["0 grid values and 0 midpoints", "len(value) = len(midpoint) + 1 >= 2"]),
    "run-not-a-record": Case("FmuSession.run", lambda r: r.session.run(SWITCHING, ROAD), TypeError,
                             ["not RandomRoad", "RoadSamples record (Road.sample_steps"]),
    "run-not-a-suspension": Case("FmuSession.run", lambda r: r.session.run({"mu": 1.5}, r.record), TypeError,
                                 ["not dict", "must be a Suspension"]),
    "run-nan-road": Case("FmuSession.run", lambda r: r.session.run(
        SWITCHING, RoadSamples(r.record.time, r.record.value * np.nan, r.record.midpoint)), FmuError,
        ["x0 = nan is not allowed", "it must be a finite number"]),
    "start-unknown-output": Case("FmuSession.start", lambda r: r.session.start(SWITCHING, r.record, outputs=["x9"]),
                                 KeyError, ["['x9']", "its outputs are: "]),
    "session-stepping": Case("FmuSession", lambda r: FmuSession(stepping="fast"), ValueError,
                             ["stepping = 'fast'", "allowed: 'auto', 'compiled', 'python'"]),
    "advance-off-grid": Case("SteppedRun.advance", lambda r: _stepped(r, lambda run: run.advance(until=0.0005)),
                             ValueError, ["until = 0.0005 s", "a grid point k * 0.001 s between 0 and 1.5 s"]),
    "advance-beyond": Case("SteppedRun.advance", lambda r: _stepped(r, lambda run: run.advance(until=5.0)),
                           ValueError, ["until = 5.0 s", "between 0 and 1.5 s"]),
    "advance-type": Case("SteppedRun.advance", lambda r: _stepped(r, lambda run: run.advance(until="1")), TypeError,
                         ["not str", "a number of seconds"]),
    "set-state-type": Case("SteppedRun.set_state", lambda r: _stepped(r, lambda run: run.set_state(3)), TypeError,
                           ["not int", "must be a SavedState"]),
    "deserialize-bytes": Case("SteppedRun.deserialize_state",
                              lambda r: _stepped(r, lambda run: run.deserialize_state(b"xx")), ValueError,
                              ["these bytes", "written by SteppedRun.serialize_state"]),
    "result-output": Case("Result", lambda r: r.switching["accel"], KeyError, ["'accel'", "it holds: time,"]),
    # --- roads
    "random-road-class": Case("RandomRoad", lambda r: RandomRoad("Z"), ValueError,
                              ["road_class = 'Z'", "allowed: 'A', 'B'"]),
    "random-road-speed": Case("RandomRoad", lambda r: RandomRoad("C", speed=-1.0), ValueError,
                              ["speed = -1.0", "finite number > 0 [m/s]"]),
    "random-road-nan-speed": Case("RandomRoad", lambda r: RandomRoad("C", speed=float("nan")), ValueError,
                                  ["speed = nan", "finite number > 0"]),
    "random-road-convention": Case("RandomRoad", lambda r: RandomRoad("C", convention="half"), ValueError,
                                   ["convention = 'half'", "allowed: 'unit', 'iso'"]),
    "random-road-seed": Case("RandomRoad", lambda r: RandomRoad("C", seed=-1), ValueError,
                             ["seed = -1", "an integer >= 0"]),
    "random-road-start": Case("RandomRoad", lambda r: RandomRoad("C", start="rest"), ValueError,
                              ["start = 'rest'", "allowed: 'zero', 'stationary'"]),
    "random-road-sample": Case("RandomRoad.sample", lambda r: ROAD.sample([1.0, 0.5]), ValueError,
                               ["got t = [1.  0.5] s", "strictly increasing values >= 0"]),
    "random-road-grid": Case("RandomRoad.grid", lambda r: ROAD.grid(0.0), ValueError,
                             ["spacing = 0.0", "finite number > 0"]),
    "sample-steps-negative": Case("RandomRoad.sample_steps", lambda r: ROAD.sample_steps(-1e-3, 1.0), ValueError,
                                  ["step = -0.001 s", "0 < step <= duration"]),
    "sample-steps-fraction": Case("RandomRoad.sample_steps", lambda r: ROAD.sample_steps(3e-3, 1.0), ValueError,
                                  ["duration = 1.0 s", "an integer number of steps of 0.003 s"]),
    "harmonic-amplitude": Case("HarmonicRoad", lambda r: HarmonicRoad(-0.01, 1.0), ValueError,
                               ["amplitude = -0.01", "finite number > 0 [m]"]),
    "harmonic-frequency": Case("HarmonicRoad", lambda r: HarmonicRoad(0.01, float("inf")), ValueError,
                               ["frequency = inf", "finite number > 0 [Hz]"]),
    "harmonic-sample-steps": Case("HarmonicRoad.sample_steps", lambda r: HarmonicRoad(0.01, 1.0).sample_steps(0, 1),
                                  ValueError, ["step = 0 s", "0 < step <= duration"]),
    "measured-speed": Case("MeasuredRoad", lambda r: MeasuredRoad(np.array([0.0, 1.0]), np.zeros(2), 0.0), ValueError,
                           ["speed = 0.0", "finite number > 0"]),
    "measured-from-csv-speed": Case("MeasuredRoad.from_csv", lambda r: MeasuredRoad.from_csv("p.csv", -2.0),
                                    ValueError, ["speed = -2.0", "finite number > 0"]),
    "measured-sample": Case("MeasuredRoad.sample",
                            lambda r: MeasuredRoad(np.array([0.0, 1.0]), np.zeros(2), 1.0).sample([5.0]), ValueError,
                            ["got t = [5.] s", "must lie in [0, 1.0] s, the time to drive"]),
    # --- indices of one signal
    "stationary-rms-shapes": Case("stationary_rms", lambda r: stationary_rms(r.switching.time, np.zeros(3)),
                                  ValueError, ["(1501,) and (3,)", "1-D arrays of equal length"]),
    "stationary-rms-transient": Case("stationary_rms", lambda r: stationary_rms(*t_x(r), float("nan")), ValueError,
                                     ["transient = nan s", "finite and >= 0"]),
    "psd-segment": Case("psd", lambda r: psd(*t_x(r), segment_duration=-1.0), ValueError,
                        ["segment_duration = -1.0 s", "finite number > 0"]),
    "psd-grid": Case("psd", lambda r: psd([0.0, 1.0, 3.0], [0.0, 1.0, 2.0]), ValueError,
                     ["1.0 to 2.0 s", "must be uniform"]),
    "harmonic-amplitude-frequency": Case("harmonic_amplitude", lambda r: harmonic_amplitude(*t_x(r), 0.0), ValueError,
                                         ["frequency = 0.0 Hz", "finite and > 0"]),
    "harmonic-amplitude-periods": Case("harmonic_amplitude", lambda r: harmonic_amplitude(*t_x(r), 1.0, periods=9),
                                       ValueError, ["periods = 9", "at most 1 whole periods"]),
    "harmonic-amplitude-shapes": Case("harmonic_amplitude", lambda r: harmonic_amplitude(r.switching.time, [0.0], 1.0),
                                      ValueError, ["(1501,) and (1,)", "equal length"]),
    "resonance-peaks-order": Case("resonance_peaks", lambda r: resonance_peaks([3.0, 2.0, 1.0], [1.0, 2.0, 1.0]),
                                  ValueError, ["[3. 2. 1.]", "increasing positive frequencies"]),
    "resonance-peaks-gain": Case("resonance_peaks", lambda r: resonance_peaks([1.0, 2.0, 3.0], [1.0, 0.0, 1.0]),
                                 ValueError, ["at f = 2.0 Hz is 0.0", "finite and nonzero"]),
    "resonance-peaks-one": Case("resonance_peaks", lambda r: resonance_peaks(np.arange(1.0, 9.0), np.ones(8)),
                                ValueError, ["0 interior local maximum", "two (body and wheel hop) are needed"]),
    "comfort-non-finite": Case("comfort_indices", lambda r: comfort_indices(r.switching.time,
                                                                           np.full(1501, np.nan), 0.5),
                               ValueError, ["1501 non-finite", "needs finite samples"]),
    "comfort-step": Case("comfort_indices", lambda r: comfort_indices(r.switching.time[::10],
                                                                      r.switching["body_acceleration"][::10], 0.5),
                         ValueError, ["step = 0.01 s", "0 < step < 0.005 s"]),
    "comfort-transient": Case("comfort_indices", lambda r: comfort_indices(*t_x(r), 9.0), ValueError,
                              ["transient = 9.0 s", "fewer than 2 samples"]),
    "road-holding-suspension": Case("road_holding", lambda r: road_holding(*t_x(r, "wheel_dynamic_load"), None),
                                    TypeError, ["not NoneType", "must be a Suspension"]),
    "road-holding-transient": Case("road_holding", lambda r: road_holding(*t_x(r, "wheel_dynamic_load"), PASSIVE, -1.0),
                                   ValueError, ["transient = -1.0 s", "finite and >= 0"]),
    # --- exact road holding (linear designs on the random road only)
    "exact-road-holding-switching": Case("exact_road_holding", lambda r: exact_road_holding(SWITCHING, ROAD),
                                         ValueError, ["lambda_max=0.1, lambda_min=0.0, control=1",
                                                      "needs a linear suspension (passive, or lambda_max = lambda_min)"]),
    "exact-road-holding-road": Case("exact_road_holding", lambda r: exact_road_holding(PASSIVE, HarmonicRoad(0.01, 1)),
                                    TypeError, ["not HarmonicRoad", "must be a RandomRoad"]),
    "liftoff-error-switching": Case("liftoff_fraction_standard_error",
                                    lambda r: liftoff_fraction_standard_error(SWITCHING, ROAD, 1e-3, 10.0), ValueError,
                                    ["control=1", "needs a linear suspension", "liftoff_interval"]),
    "liftoff-error-road": Case("liftoff_fraction_standard_error",
                               lambda r: liftoff_fraction_standard_error(PASSIVE, HarmonicRoad(0.01, 1), 1e-3, 1.0),
                               TypeError, ["not HarmonicRoad", "must be a RandomRoad"]),
    "liftoff-error-steps": Case("liftoff_fraction_standard_error",
                                lambda r: liftoff_fraction_standard_error(PASSIVE, ROAD, 1e-3, float("nan")),
                                ValueError, ["duration = nan s", "0 < step <= duration"]),
    "liftoff-error-coarse": Case("liftoff_fraction_standard_error",
                                 lambda r: liftoff_fraction_standard_error(PASSIVE, ROAD, 0.05, 1.0), ValueError,
                                 ["step = 0.05 s is too coarse", "at most 1 % allowed"]),
    # --- indices of a run
    "index-rms-missing": Case("index_rms", lambda r: index_rms({"time": r.switching.time}), KeyError,
                              ["'body_acceleration'", "it holds: time"]),
    "index-rms-not-a-run": Case("index_rms", lambda r: index_rms([1, 2]), TypeError,
                                ["not list", "a Result (or a mapping of time and outputs)"]),
    "run-indices-transient": Case("run_indices", lambda r: run_indices(r.switching, SWITCHING, 9.0), ValueError,
                                  ["transient = 9.0 s", "fewer than 2 samples"]),
    "run-indices-missing": Case("run_indices", lambda r: run_indices({"time": r.switching.time}, SWITCHING), KeyError,
                                ["'body_acceleration'", "it holds: time"]),
    "run-indices-suspension": Case("run_indices", lambda r: run_indices(r.switching, "SA-FOIB"), TypeError,
                                   ["not str", "must be a Suspension"]),
    "valve-duty-transient": Case("valve_duty", lambda r: valve_duty(r.switching, -1.0), ValueError,
                                 ["transient = -1.0 s", "finite and >= 0"]),
    "valve-duty-missing": Case("valve_duty", lambda r: valve_duty({"time": r.switching.time}), KeyError,
                               ["missing ['switch_count'", "needs the series"]),
    # --- intervals
    "rms-interval-name": Case("rms_interval", lambda r: rms_interval(r.switching, "accel"), KeyError,
                              ["'accel'", "it holds: time, body_acceleration"]),
    "rms-interval-batches": Case("rms_interval", lambda r: rms_interval(r.switching, "body_acceleration", batches=1),
                                 ValueError, ["batches = 1", "an integer >= 2"]),
    "rms-interval-many-batches": Case("rms_interval",
                                      lambda r: rms_interval(r.switching, "body_acceleration", batches=5000),
                                      ValueError, ["batches = 5000", "at most 750 batches"]),
    "rms-interval-confidence": Case("rms_interval",
                                    lambda r: rms_interval(r.switching, "body_acceleration", confidence=95),
                                    ValueError, ["confidence = 95", "lie in (0, 1)"]),
    "a-w-interval-confidence": Case("a_w_interval", lambda r: a_w_interval(r.switching, 0.5, confidence=0.0),
                                    ValueError, ["confidence = 0.0", "lie in (0, 1)"]),
    "a-w-interval-batches": Case("a_w_interval", lambda r: a_w_interval(r.switching, 0.5, batches=True), ValueError,
                                 ["batches = True", "an integer >= 2"]),
    "liftoff-interval-confidence": Case("liftoff_interval",
                                        lambda r: liftoff_interval(r.switching, SWITCHING, confidence=1.0), ValueError,
                                        ["confidence = 1.0", "lie in (0, 1)"]),
    "liftoff-interval-suspension": Case("liftoff_interval", lambda r: liftoff_interval(r.switching, 365.0), TypeError,
                                        ["not float", "must be a Suspension"]),
    "rms-ratio-record": Case("rms_ratio", lambda r: rms_ratio(r.switching, r.other, "body_acceleration"), ValueError,
                             ["run 1 ran on another road record", "the same record (the same road, seed"]),
    "rms-ratio-confidence": Case("rms_ratio", lambda r: rms_ratio(r.switching, r.passive, "body_acceleration",
                                                                  confidence=-1.0),
                                 ValueError, ["confidence = -1.0", "lie in (0, 1)"]),
    "objective-interval-terms": Case("objective_interval", lambda r: objective_interval(r.switching, r.passive,
                                                                                        terms="body_acceleration"),
                                     ValueError, ["terms = 'body_acceleration'", "one or more outputs in a sequence"]),
    "objective-interval-term": Case("objective_interval", lambda r: objective_interval(r.switching, r.passive,
                                                                                       terms=("ride",)),
                                    KeyError, ["'ride'", "it holds: time"]),
    "objective-change-record": Case("objective_change", lambda r: objective_change(r.switching, r.passive, r.other),
                                    ValueError, ["run 2 ran on another road record", "the same record"]),
    "objective-change-batches": Case("objective_change", lambda r: objective_change(r.switching, r.passive, r.passive,
                                                                                    batches=1),
                                     ValueError, ["batches = 1", "an integer >= 2"]),
    "controlled-index-name": Case("controlled_index", lambda r: controlled_index(r.switching, [r.passive], ROAD, "x1",
                                                                                 0.5),
                                  ValueError, ["name = 'x1'", "allowed: 'body_acceleration'"]),
    "controlled-index-no-control": Case("controlled_index", lambda r: controlled_index(r.switching, [], ROAD,
                                                                                       "body_acceleration", 0.5),
                                        ValueError, ["controls = []", "one or more runs of linear suspensions"]),
    "controlled-index-switching": Case("controlled_index", lambda r: controlled_index(r.switching, [r.switching], ROAD,
                                                                                      "body_acceleration", 0.5),
                                       ValueError, ["control 0 is a switching suspension", "use a linear one"]),
    "controlled-index-batches": Case("controlled_index", lambda r: controlled_index(r.switching, [r.passive], ROAD,
                                                                                    "body_acceleration", 0.5,
                                                                                    batches=2),
                                     ValueError, ["batches = 2", "an integer >= number of controls + 3 = 4"]),
    "controlled-index-road": Case("controlled_index", lambda r: controlled_index(r.switching, [r.passive],
                                                                                 HarmonicRoad(0.01, 1.0),
                                                                                 "body_acceleration", 0.5),
                                  TypeError, ["not HarmonicRoad", "must be a RandomRoad"]),
    # --- analytical references
    "random-rms-switching": Case("random_rms", lambda r: random_rms(SWITCHING, ROAD), ValueError,
                                 ["control=1", "needs a linear suspension (passive, or lambda_max = lambda_min)"]),
    "random-rms-road": Case("random_rms", lambda r: random_rms(PASSIVE, HarmonicRoad(0.01, 1.0)), TypeError,
                            ["not HarmonicRoad", "must be a RandomRoad"]),
    "lyapunov-rms-order": Case("lyapunov_rms", lambda r: lyapunov_rms(PASSIVE, ROAD), ValueError,
                               ["mu = 1.7", "needs a linear suspension with mu = 2 or lambda_max = 0"]),
    "linear-gains-switching": Case("linear_gains", lambda r: linear_gains(SWITCHING, [1.0]), ValueError,
                                   ["control=1", "needs a linear suspension", "averaging_gains"]),
    "linear-gains-frequency": Case("linear_gains", lambda r: linear_gains(PASSIVE, [1.0, float("nan")]), ValueError,
                                   ["f = nan Hz", "finite values >= 0"]),
    "gains-index": Case("Gains", lambda r: linear_gains(PASSIVE, [1.0])["ride"], KeyError,
                        ["'ride'", "the indices are 'body_acceleration'"]),
    "describing-function-frequency": Case("describing_function", lambda r: describing_function(SWITCHING, [-1.0]),
                                          ValueError, ["f = -1.0 Hz", "finite values >= 0"]),
    "averaging-gains-frequency": Case("averaging_gains", lambda r: averaging_gains(SWITCHING, [-2.0]), ValueError,
                                      ["f = -2.0 Hz", "finite values >= 0"]),
    "slow-flow-frequency": Case("slow_flow", lambda r: slow_flow(SWITCHING, 0.0, 0.01, (0.0, 1.0)), ValueError,
                                ["f = 0.0 Hz", "finite number > 0"]),
    "slow-flow-amplitude": Case("slow_flow", lambda r: slow_flow(SWITCHING, 1.0, 0.0, (0.0, 1.0)), ValueError,
                                ["amplitude = 0.0 m", "finite number > 0"]),
    # --- studies
    "run-many-errors": Case("run_many", lambda r: run_many([], errors="ignore"), ValueError,
                            ["errors = 'ignore'", "allowed: 'raise', 'return'"]),
    "run-many-workers": Case("run_many", lambda r: run_many([], workers=0), ValueError,
                             ["workers = 0", "an integer >= 1"]),
    "frequency-sweep-unresolved": Case("frequency_sweep", lambda r: frequency_sweep(SWITCHING, [500.0]),
                                       UnresolvedFrequencyError, ["500 Hz", "is above 70 Hz, the highest frequency"]),
    "frequency-sweep-zero": Case("frequency_sweep", lambda r: frequency_sweep(SWITCHING, [0.0]), ValueError,
                                 ["frequency = 0.0", "finite number > 0 [Hz]"]),
    "frequency-sweep-amplitude": Case("frequency_sweep", lambda r: frequency_sweep(SWITCHING, [1.0], amplitude=-1.0),
                                      ValueError, ["amplitude = -1.0", "finite number > 0 [m]"]),
    "frequency-sweep-empty": Case("frequency_sweep", lambda r: frequency_sweep(SWITCHING, []), ValueError,
                                  ["shape (0,)", "one or more frequencies > 0"]),
    "compare-averaging-unresolved": Case("compare_averaging", lambda r: compare_averaging(SWITCHING, [80.0]),
                                         UnresolvedFrequencyError, ["80 Hz", "is above 70 Hz"]),
    "controlled-random-rms-controls": Case("controlled_random_rms", lambda r: controlled_random_rms(
        r.session, SWITCHING, ROAD, STEP, DURATION, 0.5, controls=("active",)), ValueError,
        ["controls = ['active']", "one or more of ['passive', 'traditional']"]),
    "controlled-random-rms-road": Case("controlled_random_rms", lambda r: controlled_random_rms(
        r.session, SWITCHING, HarmonicRoad(0.01, 1.0), STEP, DURATION, 0.5), TypeError,
        ["not HarmonicRoad", "must be a RandomRoad"]),
    "controlled-random-rms-steps": Case("controlled_random_rms", lambda r: controlled_random_rms(
        r.session, SWITCHING, ROAD, STEP, 1.0005, 0.5), ValueError,
        ["duration = 1.0005 s", "an integer number of steps of 0.001 s"]),
    # --- design
    "scenario-objective": Case("Scenario", lambda r: Scenario(ROAD, objective="ride"), ValueError,
                               ["objective = 'ride'", "allowed: 'raw', 'comfort'"]),
    "scenario-transient": Case("Scenario", lambda r: Scenario(ROAD, duration=2.0, transient=5.0), ValueError,
                               ["transient = 5.0 s", "0 <= transient < duration = 2.0 s"]),
    "scenario-estimator": Case("Scenario", lambda r: Scenario(ROAD, estimator="bootstrap"), ValueError,
                               ["estimator = 'bootstrap'", "allowed: 'plain', 'control variate'"]),
    "design-bounds-variables": Case("PaperDesignProblem", lambda r: PaperDesignProblem(Scenario(ROAD),
                                                                                      bounds={"c": (0, 1)}),
                                    ValueError, ["missing ['lambda_max', 'lambda_min', 'mu']",
                                                 "exactly the design variables"]),
    "design-bounds-order": Case("PaperDesignProblem", lambda r: PaperDesignProblem(Scenario(ROAD), bounds={
        "c": (2000.0, 1000.0), "lambda_max": (0.0, 0.5), "lambda_min": (0.0, 0.5), "mu": (1.1, 2.0)}), ValueError,
        ["bounds['c'] = (2000.0, 1000.0)", "lower < upper"]),
    "optimise-generations": Case("optimise (optimize)", lambda r: optimise(None, None, 0), ValueError,
                                 ["generations = 0", "an integer >= 1"]),
    "local-engine-workers": Case("LocalEngine", lambda r: LocalEngine(workers=-2), ValueError,
                                 ["workers = -2", "an integer >= 1"]),
    "controlled-objective-terms": Case("controlled_objective", lambda r: controlled_objective({}, {}, IndexRMS(1, 1, 1),
                                                                                             ("ride",)),
                                       ValueError, ["terms = ['ride']", "one or more of ['body_acceleration'"]),
    # --- figures
    "result-figure-none": Case("result_figure", lambda r: result_figure("unused.png", {}), ValueError,
                               ["it got none", "a result or a mapping of labels to results"]),
    "result-figure-output": Case("result_figure", lambda r: result_figure("unused.png", r.switching, names=("ride",)),
                                 KeyError, ["'ride'", "it has 'body_acceleration'"]),
}


def _stepped(r: Runs, act: Callable):
    """``act(run)`` on a fresh stepped run of the switching design over the record, closed afterwards."""
    with r.session.start(SWITCHING, r.record) as run:
        return act(run)


@pytest.mark.parametrize("case", CASES.values(), ids=CASES.keys())
def test_a_refusal_names_the_public_entry_the_value_and_what_is_allowed(case, runs, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)   # nothing a refused call might write lands in the checkout
    with pytest.raises(case.error) as refused:
        case.call(runs)
    message = refused.value.args[0] if isinstance(refused.value, KeyError) else str(refused.value)
    assert message.startswith(f"{case.name}:") or message.startswith(f"{case.name} needs"), message
    for text in case.holds:
        assert text in message, (text, message)
    assert list(tmp_path.iterdir()) == []


def test_the_fmu_error_keeps_where_and_the_fmu_reason_apart(runs):
    """The command line and a TaskFailure quote the reason alone, in their own words; str() starts with where."""
    with pytest.raises(FmuError) as refused:
        runs.session.run(SWITCHING.with_(lambda_min=0.5), runs.record)
    error = refused.value
    assert error.where == "FmuSession.run" and str(error) == f"FmuSession.run: {error.reason}"
    assert "lambda_min = 0.5 exceeds lambda_max = 0.1" in error.reason and "FmuSession" not in error.reason
