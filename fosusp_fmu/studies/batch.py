"""Many independent FMU runs, in parallel worker processes, with a progress bar.

A :class:`Task` says what to simulate (suspension, road, step, duration, numerics, outputs) and,
optionally, a ``reduce`` function applied to the :class:`~fosusp_fmu.fmi.session.Result` inside the
worker so that only what is needed (an RMS table, a few gains) travels back between processes.

Each worker process opens one :class:`~fosusp_fmu.fmi.session.FmuSession` (extracting the FMU once)
and reuses it for all the tasks it gets (a worker never touches FMU instances it inherited).  Results come
back in task order and do not depend on the number of workers: each run is deterministic.  How workers are
started and ended (Ctrl-C, SIGTERM, a killed parent) is :mod:`.worker_pool`'s.
"""
from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, List, Mapping, Optional, Sequence, Tuple

from tqdm import tqdm

from ..fmi.fmu_choice import process_fmu
from ..fmi.session import INTEGER_OUTPUT_NAMES, OUTPUT_NAMES, FmuError, FmuSession, Result
from ..fmi.interruptible import InterruptibleSession
from ..roads import Road, RoadSamples
from ..suspension import Suspension
from .worker_pool import map_in_workers

__all__ = ["Task", "TaskFailure", "check_errors", "check_workers", "default_workers", "run_many", "run_task"]


@dataclass(frozen=True)
class Task:
    """One FMU run from rest: ``duration`` seconds at communication step ``step`` on ``road``."""

    suspension: Suspension
    road: Road
    step: float
    duration: float
    numerics: Mapping[str, float] = field(default_factory=dict)
    outputs: Tuple[str, ...] = OUTPUT_NAMES + INTEGER_OUTPUT_NAMES
    reduce: Optional[Callable[[Result], Any]] = None


@dataclass(frozen=True)
class TaskFailure:
    """A task the FMU refused or failed on, returned instead of a result when ``errors="return"``."""

    task: Task
    message: str


_SESSION: Optional[FmuSession] = None


def _open_session(fmu_path: Optional[str]) -> FmuSession:
    global _SESSION
    if _SESSION is None:
        _SESSION = InterruptibleSession(Path(fmu_path) if fmu_path else None)
    return _SESSION


def _worker_init(fmu_path: str) -> None:
    """A worker's own session on the FMU."""
    global _SESSION
    _SESSION = FmuSession(Path(fmu_path))


@functools.lru_cache(maxsize=4)
def _shared_samples(road: Road, step: float, duration: float, caller: str) -> RoadSamples:
    samples = road.sample_steps(step, duration, caller=caller)
    for values in (samples.time, samples.value, samples.midpoint):
        values.flags.writeable = False   # shared by the tasks that follow: nobody may change them
    return samples


def _road_samples(task: Task, caller: str) -> RoadSamples:
    """The task's road record, sampled once per process for the tasks that share road, step and duration (every
    design of a GA generation does; sampling a 100 s ISO 8608 record cost about a quarter of the run).  A
    road that cannot be a cache key (a measured profile holds arrays) is sampled each time."""
    try:
        hash(task.road)
    except TypeError:
        return task.road.sample_steps(task.step, task.duration, caller=caller)
    return _shared_samples(task.road, float(task.step), float(task.duration), caller)


def run_task(task: Task, session: Optional[FmuSession] = None, errors: str = "raise", *,
             caller: str = "run_task") -> Any:
    """Run one task (in this process) and return its result, reduced if the task says so.

    With ``errors="return"`` an :class:`FmuError` becomes a :class:`TaskFailure` naming the task (its
    message is the FMU's reason); refusals name ``caller``, the function the user called.
    """
    check_errors(errors, caller)
    session = session or _open_session(None)
    try:
        result = session.run(task.suspension, _road_samples(task, caller), numerics=task.numerics,
                             outputs=task.outputs, caller=caller)
    except FmuError as exc:
        if errors == "return":
            return TaskFailure(task, exc.reason)
        raise
    return task.reduce(result) if task.reduce is not None else result


def _worker_run(task: Task, errors: str, caller: str) -> Any:
    return run_task(task, errors=errors, caller=caller)


def check_errors(errors: str, caller: str) -> None:
    """ValueError from ``caller`` unless ``errors`` is ``"raise"`` or ``"return"``."""
    if errors not in ("raise", "return"):
        raise ValueError(f"{caller}: errors = {errors!r} is not allowed; allowed: 'raise', 'return'")


def check_workers(workers: Optional[int], caller: str) -> None:
    """ValueError from ``caller`` unless ``workers`` is None (one per CPU) or an integer >= 1."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"{caller}: workers = {workers!r} is not allowed; it must be an integer >= 1 "
                         f"(or None: one per CPU)")


def default_workers() -> int:
    """Worker processes to use by default: the CPUs this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def run_many(tasks: Sequence[Task], workers: Optional[int] = None, progress: bool = True,
             description: str = "FMU runs", errors: str = "raise", *, caller: str = "run_many") -> List[Any]:
    """Run ``tasks`` and return their results in task order.

    ``workers`` = 1 runs in this process; more starts that many worker processes (default: one per CPU,
    never more than there are tasks).  ``progress`` shows a tqdm bar on stderr.  ``errors`` is
    ``"raise"`` (the first FMU failure raises :class:`FmuError`) or ``"return"`` (failures come back as
    :class:`TaskFailure` in their place).  Refusals name ``caller``: this function, or the public one that
    runs it (:func:`~fosusp_fmu.studies.sweeps.frequency_sweep`).
    """
    check_errors(errors, caller)
    check_workers(workers, caller)
    tasks = list(tasks)
    if workers is None:
        workers = default_workers()
    workers = min(workers, max(1, len(tasks)))
    fmu_path = str(process_fmu())  # located once per process, before any worker looks for it
    bar = tqdm(total=len(tasks), desc=description, disable=not progress, unit="run")
    try:
        if workers == 1:
            session = _open_session(fmu_path)
            results = []
            for task in tasks:
                results.append(run_task(task, session, errors, caller=caller))
                bar.update()
        else:
            results = map_in_workers(_worker_run, [(task, errors, caller) for task in tasks], workers, bar.update,
                                     _worker_init, (fmu_path,))
    finally:
        bar.close()
    return results
