"""Every index of one run at once: the RMS table with the ISO 2631-1 comfort indices (:mod:`fosusp_fmu.indices.comfort`),
road holding (:mod:`fosusp_fmu.indices.road_holding`) and valve duty (:mod:`fosusp_fmu.indices.valve_duty`).

Assembled here, above the modules that compute each group, so that none of them imports another's caller.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..performance import IndexRMS
from ..suspension import Suspension, check_suspension
from .comfort import ComfortIndices, comfort_indices
from .rms import index_rms, run_series
from .road_holding import RoadHolding, road_holding
from .valve_duty import VALVE_OUTPUTS, ValveDuty, valve_duty

__all__ = ["RunIndices", "run_indices"]


@dataclass(frozen=True)
class RunIndices:
    """Every index of one run: the RMS table, ISO 2631-1 comfort, road holding and (if recorded) valve duty.

    ``comfort`` is a :class:`~fosusp_fmu.indices.comfort.ComfortIndices`, ``road_holding`` a
    :class:`~fosusp_fmu.indices.road_holding.RoadHolding`, ``valve`` a :class:`~fosusp_fmu.indices.valve_duty.ValveDuty`
    or None when the series lacks the valve outputs (a run that recorded only the three indices).
    """

    rms: IndexRMS
    comfort: ComfortIndices
    road_holding: RoadHolding
    valve: ValveDuty | None

    def as_dict(self) -> dict:
        """Group name -> index name -> value (JSON-friendly; ``valve`` is None when not recorded)."""
        return {"rms": self.rms.as_dict(), "comfort": self.comfort.as_dict(),
                "road_holding": self.road_holding.as_dict(),
                "valve": self.valve.as_dict() if self.valve is not None else None}

    def lines(self) -> list[str]:
        """The comfort, road-holding and valve indices as indented lines for a terminal report."""
        c, r = self.comfort, self.road_holding
        lines = [f"  comfort       ISO 2631-1 a_w {c.a_w:.4g} m/s^2 ({c.reaction}), VDV {c.vdv:.4g} m/s^1.75 "
                 f"over {c.duration:g} s, crest factor {c.crest_factor:.3g}"
                 + ("" if c.basic_method_sufficient else " (above 9: judge by the VDV)"),
                 f"  road holding  dynamic load coefficient {r.dynamic_load_coefficient:.4g}, tyre lift-off "
                 f"{100.0 * r.liftoff_fraction:.3g} % of the time"]
        if self.valve is not None:
            v = self.valve
            lines.append(f"  valve         {v.events_per_second:.4g} events/s; time at b_max "
                         f"{100.0 * v.fraction_at_b_max:.3g} %, b_min {100.0 * v.fraction_at_b_min:.3g} %, "
                         f"sliding {100.0 * v.fraction_sliding:.3g} %; travel {v.travel_per_second:.4g} kg/s")
        return lines


def run_indices(series: Mapping[str, np.ndarray], suspension: Suspension, transient: float = 0.0,
                time_key: str = "time") -> RunIndices:
    """Every index of one run from its time series (a mapping of FMU outputs with ``time_key``).

    The RMS table (:func:`index_rms`), the ISO 2631-1 comfort indices of the body acceleration, the
    road-holding indices of the wheel dynamic load for ``suspension`` (its masses give the static load)
    and, when the series holds the valve outputs, the valve duty; all over t >= t[0] + transient.
    """
    caller = "run_indices"
    check_suspension(suspension, caller)
    rms = index_rms(series, transient, time_key, caller=caller)   # first: its refusals name run_indices
    t = run_series(series, time_key, caller)
    valve = (valve_duty(series, transient, time_key, caller=caller) if all(name in series for name in VALVE_OUTPUTS)
             else None)
    comfort = comfort_indices(t, run_series(series, "body_acceleration", caller), transient, caller=caller)
    holding = road_holding(t, run_series(series, "wheel_dynamic_load", caller), suspension, transient, caller=caller)
    return RunIndices(rms=rms, comfort=comfort, road_holding=holding, valve=valve)
