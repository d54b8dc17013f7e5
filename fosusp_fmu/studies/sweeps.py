"""Harmonic-road studies through the FMU: steady-state gains, frequency sweeps, averaging comparison.

A harmonic run starts from rest on ``x0 = X0 cos(2 pi f t)``, waits ``settle`` seconds for the start-up
transient (at least 4 s and 10 periods: the slowest free decay of the quarter car is about 1-2 1/s, and
fractional memory adds slow algebraic tails), then measures over a whole number of periods.  The gains
per unit road amplitude are the first-harmonic phasors of BA, SDD and WDL (:func:`harmonic_amplitude`)
and, for comparison, the half peak-to-peak values, which include the higher harmonics a switching
valve produces.

The internal step limits what a sweep can resolve (:func:`resolved_frequency`): the trapezoidal
rule's discrete response departs from the exact one as (f h)^2, and the road held over each
communication step adds a departure of order (f T)^2.  Frequencies past the bound are refused
(:class:`UnresolvedFrequencyError`) rather than answered with a gain that is wrong without a word.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from ..analytical import averaging_gains
from .batch import Task, run_many
from ..fmi.session import Result
from ..indices import INDICES, ResonancePeaks, harmonic_amplitude, resonance_peaks
from ..roads import HarmonicRoad
from ..roads.kinds import named_refusals
from ..suspension import Suspension

__all__ = ["DEFAULT_INTERNAL_STEP", "HARMONIC_STEP", "HOLD_RESOLUTION", "RESOLUTION_TOLERANCE", "SUBSTEP_RESOLUTION",
           "AveragingComparison", "FrequencyResponse", "SteadyState", "UnresolvedFrequencyError", "check_resolved",
           "compare_averaging", "frequency_sweep", "harmonic_duration", "harmonic_task", "measured_periods",
           "resolved_frequency", "settle_time"]

#: default communication step of harmonic runs: the FMU's default internal step, so that the held road
#: is refreshed on every substep (a coarser hold makes the tyre force, hence ar, jump between substeps)
HARMONIC_STEP = 5e-4
#: the FMU's default ``internal_step`` [s] (a test checks it against the built FMU)
DEFAULT_INTERNAL_STEP = 5e-4
#: the departure from the exact gain a sweep accepts (relative): the bounds below keep every index within it
RESOLUTION_TOLERANCE = 0.01
#: f h at the bound of the internal substep h: measured through the FMU against the exact response of
#: passive suspensions over mu 1.05-2, lambda 0.05-2 (the fractional inerter's gains depart fastest: 1 %
#: near f h = 0.038 at mu 1.3-1.5; at most 0.86 % at f h = 0.035)
SUBSTEP_RESOLUTION = 0.035
#: f T at the bound of the communication step T (the held road): SDD departs by 1 % near f T = 0.077
#: (measured at T = 0.25, 0.5 and 1 ms, with one or two substeps); 0.07 keeps a margin
HOLD_RESOLUTION = 0.07


@dataclass(frozen=True)
class SteadyState:
    """Steady-state gains at one frequency: first-harmonic phasors and half peak-to-peak, per road amplitude."""

    frequency: float
    first_harmonic: Dict[str, complex]
    half_peak_to_peak: Dict[str, float]


class UnresolvedFrequencyError(ValueError):
    """Frequencies a harmonic run with the given steps cannot resolve (see :func:`resolved_frequency`).

    ``str(error)`` is ``"{where}: {reason}"``: ``where`` the public function the user called, ``reason`` the
    frequencies, the bound and the steps (the command line quotes ``reason`` after its option's name).
    """

    def __init__(self, where: str, reason: str):
        super().__init__(where, reason)
        self.where, self.reason = where, reason

    def __str__(self) -> str:
        return f"{self.where}: {self.reason}"


def resolved_frequency(step: float, internal_step: float = DEFAULT_INTERNAL_STEP) -> float:
    """Highest frequency [Hz] whose steady-state gains the FMU gives within :data:`RESOLUTION_TOLERANCE`.

    The FMU cuts a communication step ``step`` into the fewest equal substeps h <= ``internal_step``;
    the bound is min(:data:`SUBSTEP_RESOLUTION` / h, :data:`HOLD_RESOLUTION` / ``step``): 70 Hz at the
    defaults (0.5 ms both).  Both constants were measured (README, "What a sweep resolves").
    """
    substep = step / max(1, math.ceil(step / internal_step - 1e-9))
    return min(SUBSTEP_RESOLUTION / substep, HOLD_RESOLUTION / step)


def check_resolved(frequencies: Sequence[float], step: float, internal_step: float = DEFAULT_INTERNAL_STEP, *,
                   caller: str = "check_resolved") -> None:
    """Raise :class:`UnresolvedFrequencyError` from ``caller`` naming the frequencies above
    :func:`resolved_frequency`."""
    bound = resolved_frequency(step, internal_step)
    above = [float(f) for f in frequencies if f > bound]
    if above:
        shown = ", ".join(f"{f:g}" for f in above[:5]) + (f" and {len(above) - 5} more" if len(above) > 5 else "")
        raise UnresolvedFrequencyError(caller,
            f"{shown} Hz {'is' if len(above) == 1 else 'are'} above {bound:.4g} Hz, the highest frequency a "
            f"{step:g} s step with internal_step {internal_step:g} s resolves to {RESOLUTION_TOLERANCE:.0%} of "
            f"the gain")


def settle_time(frequency: float) -> float:
    """Start-up time left out before measuring: max(4 s, 10 periods)."""
    return max(4.0, 10.0 / frequency)


def measured_periods(frequency: float) -> int:
    """Whole periods measured: at least 4 and at least 2 s worth."""
    return max(4, math.ceil(2.0 * frequency))


def _steady_state(result: Result, frequency: float, amplitude: float, periods: int) -> SteadyState:
    first, peak = {}, {}
    for name in INDICES:
        h = harmonic_amplitude(result.time, result[name], frequency, periods)
        first[name] = h.phasor / amplitude
        peak[name] = h.half_peak_to_peak / amplitude
    return SteadyState(frequency, first, peak)


def harmonic_duration(frequency: float, step: float = HARMONIC_STEP) -> float:
    """Simulated time [s] of the run at ``frequency``: the start-up time and the measured periods, in whole steps."""
    steps = (settle_time(frequency) + measured_periods(frequency) / frequency) / step
    return step * math.ceil(steps - 1e-9) if math.isfinite(steps) else math.inf  # a size the caller refuses


def harmonic_task(suspension: Suspension, frequency: float, amplitude: float = 0.01,
                  step: float = HARMONIC_STEP, numerics: Optional[Mapping[str, float]] = None) -> Task:
    """The FMU run that measures the steady state at ``frequency`` (reduced to a :class:`SteadyState`)."""
    road = HarmonicRoad(amplitude, frequency)   # first: it refuses a frequency or amplitude that is not > 0
    periods = measured_periods(frequency)
    duration = harmonic_duration(frequency, step)
    return Task(suspension, road, step, duration, dict(numerics or {}),
                outputs=INDICES, reduce=partial(_steady_state, frequency=frequency, amplitude=amplitude,
                                                periods=periods))


@dataclass(frozen=True)
class FrequencyResponse:
    """Gains of the three indices over a frequency sweep (per unit road amplitude).

    Read like the exact :class:`~fosusp_fmu.analytical.linear.Gains`: ``response.frequency`` and
    ``response["body_acceleration"]`` (the complex first-harmonic gain of an index by name) mean the same on
    both, so a measured sweep and an exact or averaging response go through the same code.
    """

    suspension: Suspension
    frequency: np.ndarray
    first_harmonic: Dict[str, np.ndarray]      # complex
    half_peak_to_peak: Dict[str, np.ndarray]

    def __getitem__(self, index: str) -> np.ndarray:
        """The complex first-harmonic gain of one index by name; a KeyError lists the names."""
        if index not in self.first_harmonic:
            raise KeyError(f"FrequencyResponse: {index!r} is not an index of this sweep; the indices are "
                           + ", ".join(repr(n) for n in self.first_harmonic))
        return self.first_harmonic[index]

    def peaks(self, index: str) -> ResonancePeaks:
        """Body and wheel-hop resonance peaks of one index's first-harmonic gain."""
        return resonance_peaks(self.frequency, np.abs(self.first_harmonic[index]))


def frequency_sweep(suspension: Suspension, frequencies: Sequence[float], amplitude: float = 0.01,
                    step: float = HARMONIC_STEP, numerics: Optional[Mapping[str, float]] = None,
                    workers: Optional[int] = None, progress: bool = True, *,
                    caller: str = "frequency_sweep") -> FrequencyResponse:
    """Steady-state gains of BA, SDD and WDL through the FMU at each frequency (one run each, in parallel).

    Frequencies the steps cannot resolve are refused first (:func:`check_resolved`); every refusal names
    ``caller`` (this function, or :func:`compare_averaging`).
    """
    frequencies = np.asarray(frequencies, dtype=float)
    if frequencies.ndim != 1 or frequencies.size == 0:
        raise ValueError(f"{caller}: frequencies of shape {frequencies.shape} are not allowed; give a 1-D sequence "
                         f"of one or more frequencies > 0 [Hz]")
    check_resolved(frequencies, step, float(dict(numerics or {}).get("internal_step", DEFAULT_INTERNAL_STEP)),
                   caller=caller)
    with named_refusals(caller):
        tasks = [harmonic_task(suspension, float(f), amplitude, step, numerics) for f in frequencies]
    states = run_many(tasks, workers=workers, progress=progress, description="frequency sweep", caller=caller)
    return FrequencyResponse(
        suspension, frequencies,
        {n: np.array([s.first_harmonic[n] for s in states]) for n in INDICES},
        {n: np.array([s.half_peak_to_peak[n] for s in states]) for n in INDICES})


@dataclass(frozen=True)
class AveragingComparison:
    """The averaging method's closed-form steady state beside the FMU's first harmonic."""

    fmu: FrequencyResponse
    averaging: Dict[str, np.ndarray]           # complex gains

    def relative_difference(self, index: str) -> np.ndarray:
        """|averaging| / |FMU first harmonic| - 1 at each frequency."""
        return np.abs(self.averaging[index]) / np.abs(self.fmu.first_harmonic[index]) - 1.0

    def table(self) -> list:
        """Rows (frequency, index, FMU gain, averaging gain, relative difference) for reports."""
        rows = []
        for i, f in enumerate(self.fmu.frequency):
            for name in INDICES:
                fmu, avg = abs(self.fmu.first_harmonic[name][i]), abs(self.averaging[name][i])
                rows.append((float(f), name, fmu, avg, avg / fmu - 1.0))
        return rows


def compare_averaging(suspension: Suspension, frequencies: Sequence[float], amplitude: float = 0.01,
                      step: float = HARMONIC_STEP, numerics: Optional[Mapping[str, float]] = None,
                      workers: Optional[int] = None, progress: bool = True) -> AveragingComparison:
    """Sweep the FMU and evaluate the averaging solution (:func:`averaging_gains`) at the same frequencies."""
    response = frequency_sweep(suspension, frequencies, amplitude, step, numerics, workers, progress,
                               caller="compare_averaging")
    gains = averaging_gains(suspension, response.frequency)
    return AveragingComparison(response, {n: getattr(gains, n) for n in INDICES})
