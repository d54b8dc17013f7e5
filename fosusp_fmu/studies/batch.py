"""Many independent FMU runs, in parallel worker processes, with a progress bar.

A :class:`Task` says what to simulate (suspension, road, step, duration, numerics, outputs) and,
optionally, a ``reduce`` function applied to the :class:`~fosusp_fmu.fmi.session.Result` inside the
worker so that only what is needed (an RMS table, a few gains) travels back between processes.

Each worker process opens one :class:`~fosusp_fmu.fmi.session.FmuSession` (extracting the FMU once)
and reuses it for all the tasks it gets.  Workers are forked where the platform can (so scripts need
no ``if __name__ == "__main__"`` guard and start-up costs milliseconds; a worker never touches FMU
instances it inherited), spawned elsewhere.  Results come back in task order and do not depend on the
number of workers: each run is deterministic.

Ctrl-C: workers ignore SIGINT (a terminal sends it to the whole process group; the FMU's Python code
must never see it, see :mod:`fosusp_fmu.fmi.interrupts`) and end at once on SIGTERM (the default action, not the
parent's handler they inherit), and both are blocked while they are forked so none can arrive before
that is set.  The parent handles the interrupt: it cancels what is queued and
terminates its workers before the exception leaves :func:`run_many`, so nothing keeps running.
"""
from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from tqdm import tqdm

from ..fmi.fmu_choice import process_fmu
from ..fmi.session import INTEGER_OUTPUT_NAMES, OUTPUT_NAMES, FmuError, FmuSession, Result
from ..fmi.interruptible import InterruptibleSession
from ..fmi.interrupts import STOP_SIGNALS
from ..roads import Road
from ..suspension import Suspension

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


def _end_with_parent() -> None:
    """Linux: have the kernel end this worker when its parent dies, so a killed run leaves no orphans."""
    try:
        ctypes.CDLL(None).prctl(1, signal.SIGTERM)  # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the pool's own shutdown is all there is
        pass


def _worker_init(fmu_path: str) -> None:
    """A forked worker ignores Ctrl-C (its parent ends it), ends on SIGTERM and gets its own session."""
    global _SESSION
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, set(STOP_SIGNALS))
    _end_with_parent()
    _SESSION = FmuSession(Path(fmu_path))


def _terminate(workers: Sequence[multiprocessing.process.BaseProcess], grace: float = 5.0) -> None:
    """End worker processes: SIGTERM, then SIGKILL for any still alive after ``grace`` seconds."""
    for process in workers:
        process.terminate()
    for process in workers:
        process.join(grace)
        if process.is_alive():
            process.kill()
            process.join()


def run_task(task: Task, session: Optional[FmuSession] = None, errors: str = "raise", *,
             caller: str = "run_task") -> Any:
    """Run one task (in this process) and return its result, reduced if the task says so.

    With ``errors="return"`` an :class:`FmuError` becomes a :class:`TaskFailure` naming the task (its
    message is the FMU's reason); refusals name ``caller``, the function the user called.
    """
    check_errors(errors, caller)
    session = session or _open_session(None)
    try:
        result = session.run(task.suspension, task.road.sample_steps(task.step, task.duration, caller=caller),
                             numerics=task.numerics, outputs=task.outputs, caller=caller)
    except FmuError as exc:
        if errors == "return":
            return TaskFailure(task, exc.reason)
        raise
    return task.reduce(result) if task.reduce is not None else result


def _worker_run(task: Task, errors: str, caller: str) -> Any:
    return run_task(task, errors=errors, caller=caller)


def _run_in_pool(tasks: Sequence[Task], workers: int, fmu_path: str, errors: str, results: Dict[int, Any],
                 done: Callable[[], Any], caller: str) -> None:
    """Run ``tasks`` on a pool of forked (or spawned) workers, storing ``results[i]``, calling ``done()``
    after each; on any exception (Ctrl-C included) cancel the rest and terminate the workers first."""
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    pool = ProcessPoolExecutor(workers, mp_context=context, initializer=_worker_init, initargs=(fmu_path,))
    before = set(multiprocessing.active_children())
    pool_workers: List[multiprocessing.process.BaseProcess] = []
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, set(STOP_SIGNALS))
    try:
        try:  # the first submit forks every worker; a signal meanwhile waits until their policy is set
            futures = {pool.submit(_worker_run, task, errors, caller): i for i, task in enumerate(tasks)}
        finally:
            pool_workers = [p for p in multiprocessing.active_children() if p not in before]
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            done()
        pool.shutdown(wait=True)
    except BaseException:  # Ctrl-C or a failure: stop the rest now and leave no worker running
        pool.shutdown(wait=False, cancel_futures=True)
        _terminate(pool_workers)
        pool.shutdown(wait=True)
        raise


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
    results: Dict[int, Any] = {}
    try:
        if workers == 1:
            session = _open_session(fmu_path)
            for i, task in enumerate(tasks):
                results[i] = run_task(task, session, errors, caller=caller)
                bar.update()
        else:
            _run_in_pool(tasks, workers, fmu_path, errors, results, bar.update, caller)
    finally:
        bar.close()
    return [results[i] for i in range(len(tasks))]
