"""A task's road record is sampled once per process for the tasks that share it (a GA generation's designs
all do), and the shared record cannot be changed by anyone; a run on it equals a run on a fresh record."""
from __future__ import annotations

import numpy as np
import pytest

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.indices import INDICES
from fosusp_fmu.roads import MeasuredRoad, RandomRoad
from fosusp_fmu.studies import batch
from fosusp_fmu.studies.batch import Task, run_task
from fosusp_fmu.suspension import Suspension


def test_tasks_on_one_road_share_one_read_only_record_and_give_the_fresh_record_s_run():
    road = RandomRoad("C", speed=20.0, seed=5)
    batch._shared_samples.cache_clear()
    first = Task(Suspension(), road, 1e-3, 3.0, outputs=INDICES)
    other = Task(Suspension(mu=1.3, lambda_max=0.3), RandomRoad("C", speed=20.0, seed=5), 1e-3, 3.0, outputs=INDICES)
    shared = [run_task(first), run_task(other)]
    info = batch._shared_samples.cache_info()
    assert (info.misses, info.hits) == (1, 1)   # an equal road (another object) is the same record
    samples = batch._road_samples(first, "test")
    for values in (samples.time, samples.value, samples.midpoint):
        with pytest.raises(ValueError, match="read-only"):
            values[0] = 1.0
    with FmuSession() as session:   # a fresh record, outside the cache
        for task, result in zip((first, other), shared):
            fresh = session.run(task.suspension, road.sample_steps(1e-3, 3.0), outputs=INDICES)
            for name in INDICES:
                assert np.array_equal(result[name], fresh[name]), name


def test_a_measured_road_is_sampled_for_each_task():
    """A measured profile holds arrays (no cache key): it is sampled each time and still runs."""
    distance = np.linspace(0.0, 100.0, 1001)
    road = MeasuredRoad(distance, 0.01 * np.sin(2 * np.pi * distance / 10.0), speed=20.0)
    batch._shared_samples.cache_clear()
    result = run_task(Task(Suspension(), road, 1e-3, 2.0, outputs=INDICES))
    assert batch._shared_samples.cache_info().currsize == 0
    assert np.all(np.isfinite(result["body_acceleration"])) and np.ptp(result["body_acceleration"]) > 0
