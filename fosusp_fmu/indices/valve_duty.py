"""Valve duty of the semi-active inerter, from the FMU's valve outputs.

A semi-active design is only buildable if its valve can follow it.  From the time series of the FMU
outputs ``switch_count`` (valve events since the start), ``inertance_state`` (1 while the valve selects
b_max, 0 otherwise), ``valve_sliding`` (1 in the sliding regime, where the inertance lies between b_min
and b_max) and ``inertance`` [kg] (the actual inertance), over the window t >= t[0] + transient:

* events per second: the increase of ``switch_count`` over the window divided by its duration (it counts
  the FMU's own events, including those between output samples);
* the fractions of time at b_max, at b_min (neither b_max nor sliding) and sliding, as the FMU reports
  the valve state, each sample standing for the interval up to the next one (they add up to 1);
* the valve travel, the total variation sum |delta inertance| [kg] over the window, and its rate
  [kg/s]: with an ideal valve it is the sum of the jumps, with a valve time constant > 0 the path the
  valve actually moves.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Mapping

import numpy as np

__all__ = ["VALVE_OUTPUTS", "ValveDuty", "valve_duty"]

VALVE_OUTPUTS = ("switch_count", "inertance_state", "valve_sliding", "inertance")
"""The FMU outputs the valve duty is computed from."""


@dataclass(frozen=True)
class ValveDuty:
    """Valve events per second [1/s], fractions of time at b_max, at b_min and sliding [-], travel [kg]
    and travel per second [kg/s] over a window of ``duration`` [s]."""

    events_per_second: float
    fraction_at_b_max: float
    fraction_at_b_min: float
    fraction_sliding: float
    travel: float
    travel_per_second: float
    duration: float

    def as_dict(self) -> dict[str, float]:
        """Index name -> value."""
        return asdict(self)


def _flag(series: Mapping[str, np.ndarray], name: str, keep: np.ndarray, caller: str) -> np.ndarray:
    values = np.asarray(series[name])[keep]
    if not np.all((values == 0) | (values == 1)):
        raise ValueError(f"{caller}: {name} must be 0 or 1 at every sample; found "
                         f"{sorted(set(np.unique(values)) - {0, 1})}")
    return values.astype(bool)


def valve_duty(series: Mapping[str, np.ndarray], transient: float = 0.0, time_key: str = "time", *,
               caller: str = "valve_duty") -> ValveDuty:
    """Valve duty from a time-series mapping holding ``time_key`` and :data:`VALVE_OUTPUTS`.

    Uses the samples at t >= t[0] + transient (at least 2, strictly increasing times; any grid).
    """
    missing = [name for name in (time_key, *VALVE_OUTPUTS) if name not in series]
    if missing:
        raise KeyError(f"{caller} needs the series {list(VALVE_OUTPUTS)} and {time_key!r}; missing {missing}")
    t = np.asarray(series[time_key], dtype=float)
    if not (math.isfinite(transient) and transient >= 0.0):
        raise ValueError(f"{caller}: transient = {transient!r} s is not allowed; it must be finite and >= 0")
    keep = t >= t[0] + transient
    if np.count_nonzero(keep) < 2 or np.any(np.diff(t) <= 0.0):
        raise ValueError(f"{caller}: transient = {transient!r} s must leave at least 2 samples of strictly "
                         f"increasing times "
                         f"(the series spans {t[-1] - t[0]!r} s)")
    t = t[keep]
    at_max = _flag(series, "inertance_state", keep, caller)
    sliding = _flag(series, "valve_sliding", keep, caller)
    if np.any(at_max & sliding):
        raise ValueError(f"{caller}: inertance_state and valve_sliding are both 1 at some sample; the valve is at "
                         "b_max "
                         "or sliding, not both")
    count = np.asarray(series["switch_count"])[keep]
    inertance = np.asarray(series["inertance"], dtype=float)[keep]
    dt = np.diff(t)
    duration = float(t[-1] - t[0])

    def fraction(flags: np.ndarray) -> float:
        return float(np.sum(dt[flags[:-1]]) / duration)

    travel = float(np.sum(np.abs(np.diff(inertance))))
    return ValveDuty(events_per_second=float(count[-1] - count[0]) / duration,
                     fraction_at_b_max=fraction(at_max), fraction_at_b_min=fraction(~at_max & ~sliding),
                     fraction_sliding=fraction(sliding), travel=travel, travel_per_second=travel / duration,
                     duration=duration)
