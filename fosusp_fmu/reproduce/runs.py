"""The FMU runs the studies share, run in parallel batches and cached (each suspension runs once).

* Random road: one run per suspension and road on the common realisation, reduced inside the worker to
  its per-batch mean squares (:class:`~fosusp_fmu.indices.intervals.BatchRecord`), its per-batch band powers
  (:func:`band_power` of each batch's PSD over :data:`~.settings.PSD_BANDS`), its PSD and a short excerpt.
* Harmonic road: the first-harmonic steady state of each (suspension, frequency), all the sweeps of a
  study as one batch of tasks (:func:`fosusp_fmu.studies.sweeps.harmonic_task`).
"""
from __future__ import annotations

import resource
import sys
import time
from dataclasses import dataclass, field
from functools import partial
from typing import Dict, List, Sequence, Tuple

import numpy as np

from ..studies.batch import Task, run_many
from ..indices.comfort import weighted_rms
from ..fmi.session import Result
from ..indices import INDICES, psd
from ..indices.spectra import batch_psd
from ..indices.valve_duty import VALVE_OUTPUTS, ValveDuty, valve_duty
from ..roads import RandomRoad
from ..suspension import Suspension
from ..studies.sweeps import FrequencyResponse, SteadyState, harmonic_task
from .settings import EXCERPT, HARMONIC_AMPLITUDE, PSD_BANDS, PSD_MAX_FREQUENCY, ROAD_STEP, TRANSIENT
from ..indices.intervals import BatchRecord, batch_mean_squares


@dataclass(frozen=True)
class RoadRun:
    """What the studies keep of one random-road run: batch mean squares, PSD, a time-series excerpt, and
    (ours, beyond the paper) the ISO 2631-1 weighted body acceleration a_w and the valve duty."""

    record: BatchRecord
    psd_frequency: np.ndarray
    psd: Dict[str, np.ndarray]
    excerpt_time: np.ndarray
    excerpt: Dict[str, np.ndarray]
    a_w: float
    duty: ValveDuty
    band_powers: Dict[Tuple[str, Tuple[float, float]], np.ndarray] = field(default_factory=dict)
    """(index, band) -> the band's power in each batch (the paired intervals of the Figure 18 claim)."""


Band = Tuple[float, float]


def band_power(f: np.ndarray, p: np.ndarray, band: Band) -> float:
    """Power in the band [low, high) [Hz] of a one-sided PSD on a uniform grid f = k df: the sum of the bins
    whose exact frequency k df lies in the band, times df.  Bins are told by their integer k, so float
    frequencies a hair below an edge (0.0999999999999666) fall where their exact value does."""
    df = float(f[1] - f[0])
    k = np.rint(f / df).astype(int)
    low, high = (_first_bin(edge / df) for edge in band)
    return float(np.sum(p[(k >= low) & (k < high)]) * df)


def _first_bin(x: float) -> int:
    """The first bin k >= x, x an edge in bins: an edge within 1e-6 bins of a bin is that bin."""
    nearest = round(x)
    return int(nearest) if abs(x - nearest) <= 1e-6 else int(np.ceil(x))


def batch_band_powers(time: np.ndarray, x: np.ndarray, batches: int, segment: float,
                      bands: Sequence[Band] = PSD_BANDS) -> Dict[Band, np.ndarray]:
    """Each band's power in each of ``batches`` equal consecutive parts of a record (Welch PSD of each part)."""
    f, p = batch_psd(time, x, batches, segment)
    return {b: np.array([band_power(f, row, b) for row in p]) for b in bands}


def reduce_road_run(result: Result, batches: int, psd_segment: float, spectra: bool = True) -> RoadRun:
    """Reduce a random-road run inside the worker (only these arrays travel back).  Without ``spectra`` the
    PSD and the band powers are left empty: the sweeps of Figures 13-15 read RMS values only, and the
    spectra were a quarter of such a run's cost."""
    keep = result.time >= TRANSIENT
    record = BatchRecord({n: batch_mean_squares(result[n][keep], batches) for n in INDICES})
    f, shown_psd, bands = np.array([]), {}, {}
    if spectra:
        bands = {(n, b): p for n in INDICES
                 for b, p in batch_band_powers(result.time[keep], result[n][keep], batches, psd_segment).items()}
        whole = {n: psd(result.time, result[n], TRANSIENT, psd_segment) for n in INDICES}
        f = whole[INDICES[0]][0]
        band = f <= PSD_MAX_FREQUENCY
        f, shown_psd = f[band], {n: whole[n][1][band] for n in INDICES}
    shown = keep & (result.time <= TRANSIENT + EXCERPT)
    return RoadRun(record, f, shown_psd, result.time[shown], {n: result[n][shown] for n in INDICES},
                   weighted_rms(result.time, result["body_acceleration"], TRANSIENT),
                   valve_duty({"time": result.time, **result.outputs}, TRANSIENT), bands)


@dataclass
class StudyClock:
    """Wall and CPU time [s] per study (CPU: this process and its finished worker processes)."""

    times: Dict[str, Dict[str, float]] = field(default_factory=dict)

    @staticmethod
    def _cpu() -> float:
        own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime

    def run(self, name: str, study, progress: bool):
        """Run ``study()``, announce it on stderr when ``progress``, and record its times."""
        if progress:
            print(f"[fosusp reproduce] {name} ...", file=sys.stderr, flush=True)
        wall, cpu = time.perf_counter(), self._cpu()
        value = study()
        self.times[name] = {"wall_s": round(time.perf_counter() - wall, 2), "cpu_s": round(self._cpu() - cpu, 2)}
        if progress:
            print(f"[fosusp reproduce] {name}: {self.times[name]['wall_s']:.1f} s wall, "
                  f"{self.times[name]['cpu_s']:.1f} s CPU", file=sys.stderr, flush=True)
        return value


@dataclass
class Runs:
    """The cache of FMU runs, with the worker count and progress display of the whole report."""

    workers: int
    progress: bool
    psd_segment: float
    road_runs: Dict[Tuple[Suspension, RandomRoad, float, int, bool], RoadRun] = field(default_factory=dict)
    sweeps: Dict[Tuple[Suspension, Tuple[float, ...]], FrequencyResponse] = field(default_factory=dict)
    points: Dict[Tuple[Suspension, float, float], SteadyState] = field(default_factory=dict)

    def road(self, suspensions: Sequence[Suspension], road: RandomRoad, batches: int,
             batch_length: float, spectra: bool = True) -> List[RoadRun]:
        """Runs of ``suspensions`` on ``road`` for the transient plus ``batches`` x ``batch_length`` s, with
        their PSDs and band powers unless not ``spectra`` (:func:`reduce_road_run`)."""
        duration = TRANSIENT + batches * batch_length
        keys = [(s, road, duration, batches, spectra) for s in suspensions]
        missing = [k for k in dict.fromkeys(keys) if k not in self.road_runs]
        reduce = partial(reduce_road_run, batches=batches, psd_segment=min(self.psd_segment, batch_length),
                         spectra=spectra)
        tasks = [Task(s, road, ROAD_STEP, duration, outputs=INDICES + VALVE_OUTPUTS, reduce=reduce)
                 for s, *_ in missing]
        if tasks:
            done = run_many(tasks, workers=self.workers, progress=self.progress, description="random-road runs")
            self.road_runs.update(zip(missing, done))
        return [self.road_runs[k] for k in keys]

    def harmonic(self, suspensions: Sequence[Suspension], frequencies: Sequence[float]) -> List[FrequencyResponse]:
        """First-harmonic FMU sweeps of ``suspensions`` over ``frequencies``, as one batch of runs."""
        grid = tuple(float(f) for f in frequencies)
        missing = [s for s in dict.fromkeys(suspensions) if (s, grid) not in self.sweeps]
        tasks = [harmonic_task(s, f, HARMONIC_AMPLITUDE) for s in missing for f in grid]
        if tasks:
            states = run_many(tasks, workers=self.workers, progress=self.progress, description="harmonic runs")
            for k, s in enumerate(missing):
                mine = states[k * len(grid):(k + 1) * len(grid)]
                self.sweeps[(s, grid)] = FrequencyResponse(
                    s, np.array(grid), {n: np.array([m.first_harmonic[n] for m in mine]) for n in INDICES},
                    {n: np.array([m.half_peak_to_peak[n] for m in mine]) for n in INDICES})
        return [self.sweeps[(s, grid)] for s in suspensions]

    def harmonic_points(self, points: Sequence[Tuple[Suspension, float, float]]) -> List[SteadyState]:
        """First-harmonic FMU steady states of (suspension, frequency, communication step) points, as one batch."""
        missing = [p for p in dict.fromkeys(points) if p not in self.points]
        if missing:
            states = run_many([harmonic_task(s, f, HARMONIC_AMPLITUDE, step) for s, f, step in missing],
                              workers=self.workers, progress=self.progress, description="FMU runs at the peaks")
            self.points.update(zip(missing, states))
        return [self.points[p] for p in points]
