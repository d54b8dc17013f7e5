"""The suspension parameter set the harness works with (the physical parameters of the FMU).

Names and defaults are those of the FMU's parameters (docs/model.md); a test checks that they
agree with the start values in the built FMU's modelDescription.xml.  Validation of ranges is the
FMU's job: the harness passes values through and reports what the FMU refuses (naming the function the
user called); :func:`check_suspension` refuses what is not a parameter set at all.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, replace

__all__ = ["Suspension", "check_suspension"]


@dataclass(frozen=True)
class Suspension:
    """SA-FOIB quarter-car parameters [SI units]; ``control`` is 1 for AVS, 0 for passive;
    ``valve_time_constant`` > 0 makes the inertance follow the AVS command as a first-order lag."""

    m1: float = 320.0
    m2: float = 45.0
    k1: float = 22000.0
    kt: float = 190000.0
    c: float = 1500.0
    mu: float = 1.7
    lambda_max: float = 0.1
    lambda_min: float = 0.0
    control: int = 1
    valve_time_constant: float = 0.0

    @property
    def b_max(self) -> float:
        """Large inertance b_max = lambda_max m1 [kg]."""
        return self.lambda_max * self.m1

    @property
    def b_min(self) -> float:
        """Small inertance b_min = lambda_min m1 [kg]."""
        return self.lambda_min * self.m1

    @property
    def is_linear(self) -> bool:
        """True when the inertance cannot switch (passive control or equal ratios)."""
        return self.control == 0 or self.lambda_max == self.lambda_min

    def with_(self, **changes) -> "Suspension":
        """A copy with some parameters changed."""
        return replace(self, **changes)

    def passive(self) -> "Suspension":
        """The P-FOIB counterpart: inertance fixed at b_max."""
        return replace(self, control=0)

    def traditional(self) -> "Suspension":
        """The traditional spring-damper suspension (no inerter) with the same masses, springs, damper."""
        return replace(self, lambda_max=0.0, lambda_min=0.0, control=0)

    def as_dict(self) -> dict:
        """FMU variable name -> value."""
        return asdict(self)


def check_suspension(s: object, caller: str) -> Suspension:
    """``s``, or a TypeError from ``caller`` (the public function the user called) when it is not a
    :class:`Suspension`."""
    if not isinstance(s, Suspension):
        raise TypeError(f"{caller}: the suspension must be a Suspension, not {type(s).__name__}")
    return s
