"""Independent jobs in worker processes that never outlive the call: the FMU runs of :mod:`.batch` and the
report's figures share it.

Workers are forked where the platform can (start-up costs milliseconds and scripts need no
``if __name__ == "__main__"`` guard), spawned elsewhere.  Ctrl-C: workers ignore SIGINT (a terminal sends it
to the whole process group; the FMU's Python code must never see it, see :mod:`fosusp_fmu.fmi.interrupts`)
and end at once on SIGTERM (the default action, not the parent's handler they inherit), and both are
blocked while they are forked so none can arrive before that is set.  The parent handles the interrupt:
it cancels what is queued and terminates its workers before the exception leaves :func:`map_in_workers`,
so nothing keeps running.  On Linux a worker also ends when its parent is killed.
"""
from __future__ import annotations

import ctypes
import multiprocessing
import signal
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, Callable, Dict, List, Sequence

from ..fmi.interrupts import STOP_SIGNALS

__all__ = ["map_in_workers"]


def _end_with_parent() -> None:
    """Linux: have the kernel end this worker when its parent dies, so a killed run leaves no orphans."""
    try:
        ctypes.CDLL(None).prctl(1, signal.SIGTERM)  # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # not Linux: the pool's own shutdown is all there is
        pass


def _worker_start(initializer: Callable[..., None], initargs: tuple) -> None:
    """A worker ignores Ctrl-C (its parent ends it), ends on SIGTERM, then runs the caller's ``initializer``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, set(STOP_SIGNALS))
    _end_with_parent()
    initializer(*initargs)


def _no_setup() -> None:
    """The initializer of workers that need none."""


def _terminate(workers: Sequence[multiprocessing.process.BaseProcess], grace: float = 5.0) -> None:
    """End worker processes: SIGTERM, then SIGKILL for any still alive after ``grace`` seconds.  Returns once
    each is known to have ended: the pool's own thread may reap a worker first (its wait then returns nothing
    here), and sets the exit code a moment later."""
    for process in workers:
        process.terminate()
    for process in workers:
        process.join(grace)
        if process.is_alive():
            process.kill()
            process.join()
    deadline = time.monotonic() + grace
    while any(process.is_alive() for process in workers) and time.monotonic() < deadline:
        time.sleep(0.005)


def map_in_workers(function: Callable[..., Any], jobs: Sequence[tuple], workers: int,
                   done: Callable[[], Any] = lambda: None, initializer: Callable[..., None] = _no_setup,
                   initargs: tuple = ()) -> List[Any]:
    """``[function(*job) for job in jobs]``, computed by ``workers`` processes (each set up once by
    ``initializer(*initargs)``), calling ``done()`` in this process after each job.  The first job to raise
    raises here, after the rest are cancelled and the workers ended; so does Ctrl-C.  ``function``, the jobs
    and the initializer must be picklable where workers are spawned (module-level functions, partials)."""
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    pool = ProcessPoolExecutor(workers, mp_context=context, initializer=_worker_start,
                               initargs=(initializer, initargs))
    before = set(multiprocessing.active_children())
    pool_workers: List[multiprocessing.process.BaseProcess] = []
    results: Dict[int, Any] = {}
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, set(STOP_SIGNALS))
    try:
        try:  # the first submit forks every worker; a signal meanwhile waits until their policy is set
            futures = {pool.submit(function, *job): i for i, job in enumerate(jobs)}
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
    return [results[i] for i in range(len(jobs))]
