"""Random-road RMS of a (switching) suspension from one short record, corrected by linear controls on it.

:func:`controlled_random_rms` runs the suspension and its linear counterparts (``"passive"``: the P-FOIB
with the inertance held at b_max; ``"traditional"``: no inerter) on the same record of an ISO 8608 road and
returns the control-variate estimate of each index's mean square with its confidence interval
(:mod:`fosusp_fmu.indices.control_variate` states the method, its bias and where it applies).
"""
from __future__ import annotations

from typing import Dict, Mapping, Optional, Sequence

from ..analytical import random_rms
from ..fmi.session import FmuSession
from ..indices.control_variate import ControlledMeanSquare, controlled_index
from ..performance import INDICES
from ..roads import RandomRoad, check_random_road
from ..suspension import Suspension

__all__ = ["CONTROLS", "control_suspensions", "controlled_random_rms"]

#: the linear controls by name: the suspension's counterpart each names
CONTROLS = {"passive": Suspension.passive, "traditional": Suspension.traditional}


def control_suspensions(suspension: Suspension, controls: Sequence[str], *,
                        caller: str = "control_suspensions") -> list:
    """The linear suspensions named by ``controls`` (keys of :data:`CONTROLS`) for ``suspension``; a refusal
    names ``caller``."""
    unknown = [c for c in controls if c not in CONTROLS]
    if isinstance(controls, str) or unknown or not controls:
        raise ValueError(f"{caller}: controls = {list(controls)!r} is not allowed; name one or more of "
                         f"{sorted(CONTROLS)}")
    return [CONTROLS[c](suspension) for c in controls]


def controlled_random_rms(session: FmuSession, suspension: Suspension, road: RandomRoad, step: float,
                          duration: float, transient: float, controls: Sequence[str] = ("passive",),
                          numerics: Optional[Mapping[str, float]] = None, batches: Optional[int] = None,
                          confidence: float = 0.95) -> Dict[str, ControlledMeanSquare]:
    """Index name -> control-variate mean square of ``suspension`` on ``duration`` s of ``road``.

    One record (``road.sample_steps(step, duration)``) drives ``suspension`` and each control of
    ``controls``; the first ``transient`` seconds are left out; ``batches`` defaults to
    :func:`fosusp_fmu.indices.control_variate.batches_for` the window (batches of 5 s or more).
    1 + len(controls) FMU runs.
    """
    caller = "controlled_random_rms"
    linear = control_suspensions(suspension, controls, caller=caller)
    check_random_road(road, caller)
    record = road.sample_steps(step, duration, caller=caller)
    target = session.run(suspension, record, numerics=numerics, outputs=INDICES, caller=caller)
    runs = [session.run(s, record, numerics=numerics, outputs=INDICES, caller=caller) for s in linear]
    exact = [random_rms(s, road, caller=caller) for s in linear]
    return {name: controlled_index(target, runs, road, name, transient, batches, confidence,
                                   exact={j: getattr(e, name) ** 2 for j, e in enumerate(exact)}, caller=caller)
            for name in INDICES}
