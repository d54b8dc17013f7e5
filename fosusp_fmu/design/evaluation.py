"""Evaluation engines: where the FMU tasks of a population run.

An engine has one method, ``run(tasks) -> results`` (results in task order; an FMU failure comes back
as a :class:`~fosusp_fmu.studies.batch.TaskFailure` in its place, never raised), and knows nothing about
design problems or optimisers:

* :class:`LocalEngine`: a pool of worker processes on this machine (:func:`fosusp_fmu.studies.batch.run_many`).
* :class:`DaskEngine`: the workers of a Dask distributed cluster, given its scheduler address (or a
  ``distributed.Client``), for populations that outgrow one machine.  :func:`connect_scheduler` makes
  the connection: the address is parsed first, and one deadline covers connecting and the scheduler's
  first answer, so a server that is not a Dask scheduler is refused by name instead of hanging.

Each FMU run is deterministic, so both engines (and any number of workers) give identical results.
:func:`evaluate` combines a design problem, a population and an engine.
"""
from __future__ import annotations

import asyncio
import socket
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Protocol, Sequence, Union

import numpy as np

from ..studies.batch import Task, check_workers, run_many, run_task
from .problem import Outcome, SuspensionDesignProblem
from ..fmi.fmu_choice import process_fmu
from ..fmi.session import FmuSession
from .scheduler_address import SchedulerError, scheduler_location

__all__ = ["SCHEDULER_TIMEOUT", "DaskEngine", "Engine", "LocalEngine", "connect_scheduler", "evaluate",
           "run_on_dask_worker"]

if TYPE_CHECKING:
    from distributed import Client


class Engine(Protocol):
    """Runs FMU tasks somewhere and returns their results (or TaskFailures) in task order."""

    def run(self, tasks: Sequence[Task]) -> List[Any]: ...


class _ClosingEngine:
    """``close()`` (nothing to release by default) and use as a context manager that closes on exit."""

    def close(self) -> None:
        """Release what the engine holds."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class LocalEngine(_ClosingEngine):
    """A local pool of ``workers`` processes (default: one per CPU; 1 runs in this process).

    A pool lives for one ``run`` (one generation), so there is nothing to close.
    """

    def __init__(self, workers: Optional[int] = None):
        check_workers(workers, "LocalEngine")   # refused here, not at the first generation
        self.workers = workers

    def run(self, tasks: Sequence[Task]) -> List[Any]:
        return run_many(tasks, workers=self.workers, progress=False, errors="return")

    def __repr__(self) -> str:
        return f"LocalEngine(workers={self.workers!r})"


# --- connecting to a Dask scheduler ----------------------------------------------------------------
SCHEDULER_TIMEOUT = 10.0
"""Default deadline for connecting to a Dask scheduler and hearing its first answer [s]."""
async def _identity(address: str, timeout: float) -> Dict[str, Any]:
    """The scheduler's answer to an ``identity`` request (Dask's handshake and connecting included)."""
    from distributed.comm import connect

    comm = await connect(address, timeout=timeout)
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def connect_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT) -> "Client":
    """A ``distributed.Client`` of the Dask scheduler at ``address``, or :class:`SchedulerError`.

    The address is parsed before anything waits; then one deadline of ``timeout`` seconds covers
    connecting (a plain TCP connection first, so that "nothing listens" and "something listens but is
    not a scheduler" are told apart) and the scheduler's answer to an identity request, which must say
    it is a scheduler (a web server or any other program listening on the port is refused, naming the
    address).  The client then connects within what is left of the deadline (at least 1 s: the scheduler
    has just answered).
    """
    from distributed import Client

    if not (isinstance(timeout, (int, float)) and timeout > 0):
        raise SchedulerError(f"timeout = {timeout!r} is not allowed; it must be a number of seconds > 0")
    scheme, host, port = scheduler_location(address)
    url = f"{scheme}://{host}:{port}"
    deadline = time.monotonic() + timeout
    try:
        socket.create_connection((host.strip("[]"), port), timeout=timeout).close()
    except OSError as exc:
        raise SchedulerError(f"cannot connect to the Dask scheduler {address!r} within {timeout:g} s "
                             f"({type(exc).__name__}: {exc or 'no answer'})") from None
    left = max(deadline - time.monotonic(), 1e-3)
    try:
        answer = asyncio.run(asyncio.wait_for(_identity(url, left), left))
    except (asyncio.TimeoutError, TimeoutError, OSError):
        raise SchedulerError(f"{address!r} accepted the connection but did not answer as a Dask scheduler "
                             f"within {timeout:g} s (is it another program's port?)") from None
    except Exception as exc:  # what a non-Dask server's bytes make of Dask's protocol (MemoryError included)
        raise SchedulerError(f"{address!r} answered, but not as a Dask scheduler ({type(exc).__name__}); is it "
                             f"another program's port?") from None
    if not (isinstance(answer, dict) and answer.get("type") == "Scheduler"):
        raise SchedulerError(f"{address!r} answered, but not as a Dask scheduler (its identity is "
                             f"{str(answer)[:80]!r})")
    try:
        return Client(url, timeout=max(deadline - time.monotonic(), 1.0))
    except (OSError, TimeoutError) as exc:
        raise SchedulerError(f"cannot connect to the Dask scheduler {address!r} within {timeout:g} s "
                             f"({type(exc).__name__}: {exc})") from None


# --- on a Dask worker -------------------------------------------------------------------------------
_WORKER_SESSIONS: Dict[str, FmuSession] = {}
_WORKER_LOCK = threading.Lock()


def run_on_dask_worker(task: Task, fmu_path: Optional[str]) -> Any:
    """Run one task on a Dask worker with that worker process's own FMU session.

    ``fmu_path`` is the client's FMU; a worker that cannot see that file (another machine) locates or
    builds its own with :func:`~fosusp_fmu.fmi.fmu_choice.process_fmu`.  A process lock serialises the runs of
    the worker's threads: pythonfmu FMUs must not be driven from several threads of one process at once
    (with ``threads_per_worker=1``, the advice, the lock is never contended).
    """
    with _WORKER_LOCK:
        path = fmu_path if fmu_path and Path(fmu_path).is_file() else str(process_fmu())
        session = _WORKER_SESSIONS.get(path)
        if session is None:
            session = _WORKER_SESSIONS[path] = FmuSession(Path(path))
        return run_task(task, session, errors="return")


class DaskEngine(_ClosingEngine):
    """The workers of a Dask distributed cluster.

    ``scheduler`` is the scheduler's address (``"tcp://host:8786"``; a client is connected and closed by
    :meth:`close`) or a ``distributed.Client`` the caller owns.  Start the workers with one thread each
    (``dask worker --nthreads 1 ...`` or ``LocalCluster(threads_per_worker=1)``): the FMU runs of one
    worker process are serialised anyway.  The workers need fosusp installed (the same version);
    ``fmu_path`` (default: this process's FMU, :func:`~fosusp_fmu.fmi.fmu_choice.process_fmu`) is used where the
    workers can see it.
    """

    def __init__(self, scheduler: Union[str, "Client"], fmu_path: Optional[Path] = None):
        from distributed import Client

        if isinstance(scheduler, Client):
            self.client, self._owns_client = scheduler, False
        else:
            self.client, self._owns_client = connect_scheduler(scheduler), True
        self.fmu_path = str(fmu_path if fmu_path is not None else process_fmu())

    def run(self, tasks: Sequence[Task]) -> List[Any]:
        futures = self.client.map(run_on_dask_worker, list(tasks), fmu_path=self.fmu_path, pure=False)
        return self.client.gather(futures)

    def close(self) -> None:
        """Close the client if this engine connected it."""
        if self._owns_client:
            self.client.close()

    def __repr__(self) -> str:
        return f"DaskEngine({self.client.scheduler.address!r})"


def evaluate(problem: SuspensionDesignProblem, X: np.ndarray, engine: Engine) -> Outcome:
    """Evaluate the designs X (n, 4) of ``problem`` with ``engine`` as one batch of FMU tasks.

    Designs the problem does not simulate (lambda_min > lambda_max) are not sent to the engine.
    """
    X = np.atleast_2d(X)
    tasks = problem.tasks(X)
    to_run = [i for i, task in enumerate(tasks) if task is not None]
    ran = engine.run([tasks[i] for i in to_run]) if to_run else []
    results: List[Any] = [None] * len(tasks)
    for i, result in zip(to_run, ran):
        results[i] = result
    return problem.outcome(X, results)
