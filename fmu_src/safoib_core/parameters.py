"""Suspension and numerics parameters of the SA-FOIB quarter car, with their allowed ranges.

The table is the model core's (``parameters.c``): every parameter's default, unit, allowed range and
meaning, and the validation with its messages, live there once; the FMUs' variable declarations and
documentation are generated from it, so none of them can disagree.  This module reads it.
"""
from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass, fields
from typing import Dict, List, Optional

from .kernel import INTEGER, LIB, OK, PARAMETER_COUNT, message_buffer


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
    allowed_text: str = ""

    def allowed(self) -> str:
        """Human-readable allowed range, e.g. ``1.000001 <= mu <= 2 (finite)``, as the messages state it."""
        return self.allowed_text

    def check(self, value) -> None:
        """Raise :class:`ParameterError` unless ``value`` is allowed (the core's check of this one value)."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"{self.name} = {value!r} is not allowed; allowed: {self.allowed()}")
        message = message_buffer()
        if LIB.fosusp_check_parameter(NAMES.index(self.name), float(value), message, len(message)) != OK:
            raise ParameterError(message.value.decode())


def _choices(text: str) -> Dict[int, str]:
    """``"0 (passive) or 1 (AVS)"`` -> ``{0: "passive", 1: "AVS"}``."""
    pairs = (part.strip().split(" ", 1) for part in text.split(" or "))
    return {int(number): label.strip("()") for number, label in pairs}


def _table() -> List[ParameterSpec]:
    specs = []
    for i in range(PARAMETER_COUNT):
        row = LIB.fosusp_parameter(i).contents
        integer = row.type == INTEGER
        specs.append(ParameterSpec(
            name=row.name.decode(), default=int(row.start) if integer else row.start, unit=row.unit.decode(),
            description=row.description.decode(), low=row.low, high=row.high, low_open=bool(row.low_open),
            high_open=bool(row.high_open), integer=integer,
            choices=_choices(row.choices.decode()) if integer else None, allowed_text=row.allowed.decode()))
    return specs


PARAMETERS: List[ParameterSpec] = _table()
SPECS: Dict[str, ParameterSpec] = {p.name: p for p in PARAMETERS}
NAMES = [p.name for p in PARAMETERS]
FAST, EXACT = 0, 1


#: largest |x0| [m] the model accepts as road input
MAX_ROAD_INPUT = LIB.fosusp_max_road_input()


def _check(values: ctypes.Array) -> None:
    """ParameterError with the core's message unless the set ``values`` (table order) is allowed."""
    message = message_buffer()
    if LIB.fosusp_check_parameters(values, message, len(message)) != OK:
        raise ParameterError(message.value.decode())


@dataclass(frozen=True)
class SuspensionParameters:
    """A validated, immutable parameter set (the core's checks).  Construct with keywords; unknown names are refused."""

    m1: float = SPECS["m1"].default
    m2: float = SPECS["m2"].default
    k1: float = SPECS["k1"].default
    kt: float = SPECS["kt"].default
    c: float = SPECS["c"].default
    mu: float = SPECS["mu"].default
    lambda_max: float = SPECS["lambda_max"].default
    lambda_min: float = SPECS["lambda_min"].default
    control: int = SPECS["control"].default
    valve_time_constant: float = SPECS["valve_time_constant"].default
    internal_step: float = SPECS["internal_step"].default
    fractional_memory: int = SPECS["fractional_memory"].default
    memory_tolerance: float = SPECS["memory_tolerance"].default
    memory_horizon: float = SPECS["memory_horizon"].default

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ParameterError(f"{f.name} = {value!r} is not allowed; allowed: {SPECS[f.name].allowed()}")
        _check(self.values())

    def values(self) -> ctypes.Array:
        """The values in the core's table order, as the core takes them."""
        return (ctypes.c_double * PARAMETER_COUNT)(*(float(getattr(self, name)) for name in NAMES))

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
