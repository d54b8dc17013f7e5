"""How large a run is, checked before it is made: its number of steps and the memory its arrays take.

A run of n communication steps holds the road on its half-step grid and at the steps (about
:data:`ROAD_VALUES` n numbers) and every recorded output at every step, for each run held at once (the
SA-FOIB and its baseline, or one per worker process); the indices, the CSV and the figures copy some of
them (:data:`HEADROOM`).  A duration and a step whose ratio is not a finite number of at least one step
are refused with the allowed range, and so is a run larger than the memory this machine has available
(``MemAvailable``), before anything is allocated: ``simulate --step 1e-9`` is refused at once instead of
failing with MemoryError after a minute.
"""
from __future__ import annotations

import math
import os

from ..files.reading import size_text
from .errors import UsageError

BYTES_PER_VALUE = 8
ROAD_VALUES = 5
"""Road values per step: the half-step grid (two), the values at the steps and their midpoints, the time."""
HEADROOM = 2.0
"""Factor over the arrays of the runs themselves for the copies their indices, CSV and figures make."""


def available_memory() -> int:
    """Bytes of memory this machine can give a new allocation without swapping (``MemAvailable``)."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def run_bytes(steps: float, outputs: int, runs: int) -> float:
    """Estimated bytes of ``runs`` runs of ``steps`` steps recording ``outputs`` outputs each."""
    return HEADROOM * BYTES_PER_VALUE * (steps + 1.0) * (ROAD_VALUES + runs * (outputs + 1))


def check_run(flags: str, duration: float, step: float, outputs: int, runs: int, what: str = "the run") -> int:
    """The number of steps of ``duration`` at ``step``; UsageError (``argument flags: ...``) if it is less
    than one step, or if ``runs`` such runs of ``outputs`` outputs would not fit in the memory available
    (a ratio that overflows never does; the message gives the steps and durations that would fit)."""
    steps = duration / step
    if steps < 1.0 - 1e-9:
        raise UsageError(f"argument {flags}: {what} of {duration:g} s is shorter than one step of {step:g} s; the "
                         f"step must not exceed the duration")
    needed, available = run_bytes(steps, outputs, runs), available_memory()  # inf for an overflowing ratio
    if needed > available:
        largest = available / (HEADROOM * BYTES_PER_VALUE * (ROAD_VALUES + runs * (outputs + 1)))
        size = f"about {size_text(int(needed))} of memory" if math.isfinite(needed) else "more memory than can be counted"
        raise UsageError(f"argument {flags}: {what} of {duration:g} s at {step:g} s steps ({steps:.4g} steps, "
                         f"{runs} run(s) of {outputs} outputs) needs {size}, and this machine has "
                         f"{size_text(available)} available; at most {largest:.4g} steps fit: a step of at least "
                         f"{duration / largest:.3g} s, or a duration of at most {largest * step:.4g} s")
    return max(1, round(steps))


MIN_SAMPLES = 2
"""Samples after the start-up time the RMS and the other indices need at least."""


def check_transient(transient: float, duration: float, step: float) -> None:
    """UsageError unless ``--transient`` is shorter than the run and leaves :data:`MIN_SAMPLES` samples of it."""
    if transient >= duration:
        raise UsageError(f"argument --transient: {transient:g} s must be shorter than the run ({duration:g} s)")
    kept = math.floor((duration - transient) / step + 1e-9) + 1
    if kept < MIN_SAMPLES:
        raise UsageError(f"argument --transient: {transient:g} s leaves {kept} sample(s) of the {duration:g} s run at "
                         f"{step:g} s steps; the indices need at least {MIN_SAMPLES}: a transient of at most "
                         f"{duration - (MIN_SAMPLES - 1) * step:g} s, or a shorter --step")
