"""Suspension and numerics parameters of the SA-FOIB quarter car, with their allowed ranges.

One table (:data:`PARAMETERS`) states every parameter's default, unit, allowed range and meaning; the
FMU's variable declarations, its documentation and the validation are all generated from it, so the
three cannot disagree.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Dict, List, Optional


class ParameterError(ValueError):
    """A parameter value outside its allowed range; the message names the value and the range."""


@dataclass(frozen=True)
class ParameterSpec:
    """Declaration of one parameter: default, unit, range (with open/closed ends) and description."""

    name: str
    default: float
    unit: str
    description: str
    low: Optional[float] = None
    high: Optional[float] = None
    low_open: bool = False
    high_open: bool = False
    integer: bool = False
    choices: Optional[Dict[int, str]] = None

    def allowed(self) -> str:
        """Human-readable allowed range, e.g. ``1 < mu <= 2``."""
        if self.choices is not None:
            return " or ".join(f"{k} ({v})" for k, v in self.choices.items())
        parts = []
        if self.low is not None:
            parts.append(f"{self.low:.10g} {'<' if self.low_open else '<='} ")
        parts.append(self.name)
        if self.high is not None:
            parts.append(f" {'<' if self.high_open else '<='} {self.high:.10g}")
        return "".join(parts) + " (finite)"

    def check(self, value) -> None:
        """Raise :class:`ParameterError` unless ``value`` is allowed."""
        bad = f"{self.name} = {value!r} is not allowed; allowed: {self.allowed()}"
        if self.integer:
            if isinstance(value, bool) or int(value) != value:
                raise ParameterError(bad)
            if self.choices is not None and int(value) not in self.choices:
                raise ParameterError(bad)
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise ParameterError(bad)
        if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
            raise ParameterError(bad)
        if self.high is not None and (value > self.high or (self.high_open and value == self.high)):
            raise ParameterError(bad)


FAST, EXACT = 0, 1

#: largest |x0| [m] accepted as road input; beyond it the tyre force overflows long before physics ends
MAX_ROAD_INPUT = 1e3

PARAMETERS: List[ParameterSpec] = [
    ParameterSpec("m1", 320.0, "kg", "sprung (body) mass", 1e-3, 1e6),
    ParameterSpec("m2", 45.0, "kg", "unsprung (wheel) mass", 1e-3, 1e6),
    ParameterSpec("k1", 22000.0, "N/m", "suspension spring stiffness", 0.0, 1e9),
    ParameterSpec("kt", 190000.0, "N/m", "tyre stiffness", 0.0, 1e9, low_open=True),
    ParameterSpec("c", 1500.0, "N.s/m", "suspension damping coefficient", 0.0, 1e7),
    # 1 < mu <= 2; within 1e-6 of 1 the kernel of order mu - 1 cannot be represented to tolerance
    ParameterSpec("mu", 1.7, "1", "Caputo order of the fractional inerter (2 = ordinary inerter)",
                  1.0 + 1e-6, 2.0),
    ParameterSpec("lambda_max", 0.1, "1", "large inertance-to-sprung-mass ratio, b_max = lambda_max m1",
                  0.0, 10.0),
    ParameterSpec("lambda_min", 0.0, "1", "small inertance-to-sprung-mass ratio, b_min = lambda_min m1",
                  0.0, 10.0),
    ParameterSpec("control", 1, "", "1 = acceleration-velocity switch (AVS), 0 = passive (b = b_max)",
                  integer=True, choices={0: "passive", 1: "AVS"}),
    ParameterSpec("valve_time_constant", 0.0, "s",
                  "time constant of the valve: the inertance follows the AVS command as a first-order lag "
                  "(0 = ideal switch; real valves 0.005-0.02 s)", 0.0, 10.0),
    ParameterSpec("internal_step", 5e-4, "s",
                  "largest internal integration step; each communication step is cut into equal substeps "
                  "no longer than this", 1e-6, 0.01),
    ParameterSpec("fractional_memory", FAST, "", "0 = fast sum-of-exponentials memory, 1 = exact full history",
                  integer=True, choices={FAST: "fast", EXACT: "exact"}),
    ParameterSpec("memory_tolerance", 1e-10, "1",
                  "relative accuracy of the fast memory (its exponentials cover the past from internal_step/64 to "
                  "memory_horizon ago; younger intervals are integrated exactly)",
                  1e-14, 1e-3),
    ParameterSpec("memory_horizon", 3600.0, "s",
                  "longest past the fast memory represents to memory_tolerance; older history fades slowly",
                  1.0, 1e7),
]

SPECS: Dict[str, ParameterSpec] = {p.name: p for p in PARAMETERS}

#: the fast memory's exponentials are accurate down to internal_step / MEMORY_RANGE_DIVISOR; the intervals
#: younger than that are integrated exactly, so shorter substeps need no smaller kernel range
MEMORY_RANGE_DIVISOR = 64.0


@dataclass(frozen=True)
class SuspensionParameters:
    """A validated, immutable parameter set.  Construct with keywords; unknown names are refused."""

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
    internal_step: float = 5e-4
    fractional_memory: int = FAST
    memory_tolerance: float = 1e-10
    memory_horizon: float = 3600.0

    def __post_init__(self):
        for f in fields(self):
            SPECS[f.name].check(getattr(self, f.name))
        if self.lambda_min > self.lambda_max:
            raise ParameterError(f"lambda_min = {self.lambda_min!r} exceeds lambda_max = {self.lambda_max!r}; "
                                 f"allowed: 0 <= lambda_min <= lambda_max")
        if self.control == 1 and self.fastest_mode * self.internal_step > 1.0:
            # the switched scheme is measured to inject energy once omega h exceeds about 2
            raise ParameterError(
                f"internal_step = {self.internal_step!r} s is not allowed with control = 1 (AVS) for these masses "
                f"and stiffnesses: their fastest mode, {self.fastest_mode:.6g} rad/s, needs "
                f"internal_step <= {1.0 / self.fastest_mode:.6g} s; allowed: internal_step <= "
                f"1 / sqrt(k1/m1 + (k1 + kt)/m2)")

    @property
    def fastest_mode(self) -> float:
        """Upper bound of the undamped natural frequencies without inerter [rad/s] (trace of M^-1 K)."""
        return math.sqrt(self.k1 / self.m1 + (self.k1 + self.kt) / self.m2)

    @property
    def b_max(self) -> float:
        """Large inertance [kg]."""
        return self.lambda_max * self.m1

    @property
    def b_min(self) -> float:
        """Small inertance [kg]."""
        return self.lambda_min * self.m1

