"""The SA-FOIB quarter car: two masses, tyre spring, suspension spring and damper, fractional inerter.

Equations (masses from static equilibrium, zero initial state and history)::

    m1 a1 + c vr + k1 xr + F = 0
    m2 a2 - c vr - k1 xr - F + kt (x2 - x0) = 0,     xr = x1 - x2,  vr = xr',  ar = a1 - a2
    F = b(t) D^mu xr = b(t) I^(2-mu) ar                (mu = 2: F = b ar)

Integration: the trapezoidal rule (Newmark average acceleration), second order and A-stable.  The
accelerations are linear over each substep, and the inerter term integrates exactly that piecewise-
linear relative acceleration against the fractional kernel (:mod:`fractional_memory`), so the node
accelerations, the inerter force and the velocity update are one discretisation of one trajectory: the
scheme has no parasitic root.  At the new time point ``I^(2-mu) ar = w_end ar_new + (known)``, so one
2x2 linear solve per substep gives the new accelerations; ``w_end -> 1`` and the history vanishes as
``mu -> 2``, where the same code is the exact added-mass inerter.

Jumps: over each substep the road input is held.  When the input or the inertance changes at a substep
start, the accelerations jump; their right limit is the solution of the same node equation with the
jump of ``ar`` entering ``I^(2-mu) ar`` with the implicit weight ``w_end`` of the coming substep (the
mean of the fractional integral of a unit step over the substep).  That is the exact added-mass jump at
mu = 2 and tends to the exact right limit (a continuous inerter force) as the substep shrinks for mu < 2.

The valve is decided at every substep start: passive (control = 0), ideal acceleration-velocity switch
(AVS), or AVS with a valve time constant.
The AVS law commands ``b_max`` while the inerter absorbs energy and ``b_min`` while it would give it back::

    b = b_max  if ar * vr >= 0  else  b_min          (ar = x1'' - x2'', vr = x1' - x2')

Ideal valve (``valve_time_constant = 0``, the switch of the reference model).  ``ar`` itself depends on
``b`` (a switch makes the inerter force, and so ``ar``, jump), so the law is read as a Filippov system and
decided at every substep start on the right-limit accelerations of both candidates
(:meth:`QuarterCar.right_limit`), whose relative acceleration has the sign of ``N - b * base``:

* b_max is consistent if ``ar(b_max) vr >= 0``, b_min if ``ar(b_min) vr < 0``;
* exactly one consistent: take it; both: keep the current mode;
* neither (possible for mu < 2, where the inerter's history keeps ``base`` away from zero): the valve is
  in its *sliding regime*, the limit of infinitely fast switching.  The relative motion is then rigid
  (``ar = 0``) and the valve supplies the equivalent inertance ``b_eq = N / base`` in ``[b_min, b_max]``;
  the regime lasts while ``b_eq`` stays admissible and ends on the side it leaves.

A valve event is a direct switch between b_max and b_min, or entering the sliding regime (the usual way
from b_max to b_min at mu < 2: the valve closes progressively while ar = 0); ``switch_count`` counts
events, ``transitions`` every change of mode (leaving the sliding regime included).  At mu = 2 ``base``
vanishes, the sign of ``ar`` does not depend on ``b`` and there is never a sliding regime.

Real valve (``valve_time_constant = tau > 0``).  The inertance follows the AVS command as a first-order lag,
``tau b' = b_command - b``, like an electro-hydraulic or magnetorheological valve.  ``b`` is then a
continuous state: the command is decided at every substep start from the accelerations there and held
over the substep, where ``b`` relaxes exactly towards it.  There is no sliding regime; where the law
would slide, the command alternates and ``b`` follows its mean.

The road the valve senses.  A master holds each input value over its communication step, so the held
road is a staircase whose jumps would make the sensed accelerations zigzag around zero and the valve
chatter however small the internal step.  The valve therefore senses the staircase's piecewise-linear
reconstruction: through the middle of the last change, with its slope over the last communication step,
for as long as that step lasted, then back to the held value over as long again (a held constant stays a
constant; a regularly sampled road is rebuilt to second order).  It is linear in the input values, so an
input changed by d changes the sensed road by at most d.  Where the master gives the road's derivative
(``advance(x0, duration, slope)``), the road is linear over the step and the valve senses it itself.

The model is the core in C (``model.h``: ``parameters.c`` holds the tables and checks, ``model.c`` plans and
owns the records, ``state.c`` serialises the state, ``memory.c`` manages the memories; ``kernel.c`` steps); this class is its binding, the one the pythonfmu FMU uses, and the native FMU
links the same core.
"""
from __future__ import annotations

import ctypes
import math
from dataclasses import dataclass
from typing import Optional

from .kernel import (DIVERGED, INTEGER, LIB, OK, OUTPUT_COUNT, PARAMETER_COUNT, REAL_OUTPUT_COUNT, REFUSED,
                     message_buffer)
from .parameters import NAMES, SPECS, SuspensionParameters


class InputError(ValueError):
    """A road input or step size that the model refuses; the message names the value."""


class DivergenceError(RuntimeError):
    """The state would become non-finite in a step; the step is undone, the message says where."""


class StateError(ValueError):
    """A serialised state the model refuses; the message says why."""


@dataclass(frozen=True)
class OutputSpec:
    """Declaration of one output (a row of the core's output table)."""

    name: str
    unit: str            # "" for Integer outputs
    description: str
    integer: bool        # an FMI Integer (else Real)
    discrete: bool       # variability discrete (else continuous)
    feedthrough: bool    # depends directly on the road input x0


def _outputs() -> tuple:
    rows = (LIB.fosusp_output(i).contents for i in range(OUTPUT_COUNT))
    return tuple(OutputSpec(row.name.decode(), row.unit.decode(), row.description.decode(), row.type == INTEGER,
                            bool(row.discrete), bool(row.feedthrough)) for row in rows)


#: the outputs in the order of :meth:`QuarterCar.output_values` (the core's output table)
OUTPUTS = _outputs()
OUTPUT_NAMES = tuple(spec.name for spec in OUTPUTS)


def _new_model(values: ctypes.Array, start_time: float) -> int:
    message = message_buffer()
    handle = LIB.fosusp_model_new(values, start_time, message, len(message))
    if not handle:
        raise MemoryError(message.value.decode())
    return handle


class QuarterCar:
    """State and time stepping of the quarter car for one validated parameter set (the core's model)."""

    def __init__(self, params: SuspensionParameters, start_time: float = 0.0, handle: Optional[int] = None):
        self.p = params
        self._handle = handle if handle is not None else _new_model(params.values(), start_time)
        self._reference = ctypes.c_void_p(self._handle)
        self._step, self._evaluate = LIB.fosusp_model_step, LIB.fosusp_model_outputs
        self._message = message_buffer()
        self._size = ctypes.c_size_t(len(self._message))
        self._reals = (ctypes.c_double * REAL_OUTPUT_COUNT)()
        self._integers = (ctypes.c_int * (OUTPUT_COUNT - REAL_OUTPUT_COUNT))()
        self._output_cache: Optional[tuple] = None   # (x0, outputs)

    def __del__(self):
        if getattr(self, "_handle", None):
            LIB.fosusp_model_free(self._handle)
            self._handle = None

    @property
    def time(self) -> float:
        return LIB.fosusp_model_time(self._handle)

    def state_values(self) -> dict:
        """The model's dynamic state by name (the core's ``fosusp_model_state_values``): time, node values,
        the fractional integral, the road, the valve and its counters; each is also an attribute of the car."""
        values = (ctypes.c_double * STATE_VALUE_COUNT)()
        LIB.fosusp_model_state_values(self._handle, values)
        return dict(zip(STATE_VALUE_NAMES, values))

    @property
    def recent_intervals(self) -> int:
        """Intervals the fast memory keeps apart from its exponentials (0 without a fast memory)."""
        return LIB.fosusp_model_recent_intervals(self._handle)

    # --- physics at one time point -----------------------------------------------------------------
    def output_values(self, x0: float) -> list:
        """Outputs (in the order of :data:`OUTPUT_NAMES`) at the current state with the input ``x0`` as set.

        The list is cached until the state or the input changes: callers must not modify it.
        """
        cache = self._output_cache
        if cache is not None and cache[0] == x0:
            return cache[1]
        self._evaluate(self._reference, ctypes.c_double(x0), self._reals, self._integers)
        values = self._reals[:] + self._integers[:]
        self._output_cache = (x0, values)
        return values

    def right_limit(self, x0: float, b: float, weight: float) -> tuple:
        """``(a1, a2, F)`` just after a jump of the input to ``x0`` or of the inertance to ``b``, the jump of
        the relative acceleration entering the fractional integral with ``weight`` (the node values when
        nothing jumps)."""
        out = (ctypes.c_double * 3)()
        LIB.fosusp_model_right_limit(self._handle, x0, b, weight, out)
        return out[0], out[1], out[2]

    # --- time stepping -----------------------------------------------------------------------------
    def align_time(self, current: float) -> None:
        """Check a master's current time against the model's (within a millionth of the last step plus 4 units in
        the last place) and take it as the model's; :class:`InputError` with the core's message otherwise."""
        if LIB.fosusp_model_align_time(self._handle, current, self._message, self._size) != OK:
            raise InputError(self._message.value.decode())

    def advance(self, x0: float, duration: float, slope: Optional[float] = None) -> None:
        """Advance by ``duration`` seconds with the road input held at ``x0`` (or, with ``slope``, going
        linearly from ``x0`` at ``slope`` m/s over the step).

        The interval is cut into the fewest equal substeps no longer than ``internal_step``.
        Raises :class:`InputError` for a non-finite input or an unusable duration, and
        :class:`DivergenceError` if the state would become non-finite; the state is unchanged in both cases.
        """
        self._output_cache = None
        if slope is None:
            status = self._step(self._reference, ctypes.c_double(x0), ctypes.c_double(duration), self._message,
                                self._size)
        else:
            status = LIB.fosusp_model_step_linear(self._reference, ctypes.c_double(x0), ctypes.c_double(slope),
                                                  ctypes.c_double(duration), self._message, self._size)
        if status != OK:
            text = self._message.value.decode()
            raise (InputError if status == REFUSED else DivergenceError if status == DIVERGED else MemoryError)(text)

    # --- state -------------------------------------------------------------------------------------
    def get_state(self) -> bytes:
        """The serialised state (the core's format: parameters, dynamic state, memory, checksum)."""
        return save_state(self.p.values(), self, 0.0, 0.0, 0)

    def set_state(self, state: bytes) -> None:
        """Restore a state from :meth:`get_state` taken with the same parameters (StateError otherwise)."""
        _, car, _, _, _, _ = restore_state(state)
        if car is None or car.p != self.p:
            raise StateError(f"the state is of other parameters ({None if car is None else car.p}), this model has "
                             f"{self.p}")
        LIB.fosusp_model_free(self._handle)
        self._handle = car._handle
        car._handle = None
        self._reference = ctypes.c_void_p(self._handle)
        self._output_cache = None


#: the names of the model's dynamic state values (model.h), in the core's order
STATE_VALUE_COUNT = LIB.fosusp_state_value_count()
STATE_VALUE_NAMES = tuple(LIB.fosusp_state_value_name(i).decode() for i in range(STATE_VALUE_COUNT))


def _state_value(name: str) -> property:
    return property(lambda car: car.state_values()[name], doc=f"the model's state value {name} (read only)")


for _name in STATE_VALUE_NAMES:
    if not hasattr(QuarterCar, _name):   # time is the car's own property
        setattr(QuarterCar, _name, _state_value(_name))
del _name


def input_refusal(x0: float) -> Optional[str]:
    """The core's message refusing the road input ``x0`` (non-finite, or beyond 1000 m), None if it is allowed."""
    message = message_buffer()
    return None if LIB.fosusp_check_input(x0, message, len(message)) == OK else message.value.decode()


def save_state(values: ctypes.Array, car: Optional[QuarterCar], x0: float, start_time: float, phase: int,
               slope: float = math.nan) -> bytes:
    """The core's serialised FMU state: parameter values (table order), the model (or None before
    initialisation), the input and its derivative as set (NaN: none), the start time and the FMI glue's phase."""
    handle = car._handle if car is not None else None
    size = LIB.fosusp_state_size(handle)
    buffer = ctypes.create_string_buffer(size)
    if LIB.fosusp_state_save(values, handle, x0, slope, start_time, phase, buffer, size) != OK:
        raise StateError("the state could not be written")
    return buffer.raw


def restore_state(state: bytes):
    """``(values, car or None, x0, start_time, phase, slope)`` from :func:`save_state`'s bytes, ``values`` the
    parameter values by name (before initialisation each is allowed, the set as a whole not yet: the car's
    ``p`` is the validated set); StateError with the core's message for a state it refuses (truncated, altered,
    of another version, bad values)."""
    data = bytes(state)
    values = (ctypes.c_double * PARAMETER_COUNT)()
    handle, x0, start, phase = ctypes.c_void_p(), ctypes.c_double(), ctypes.c_double(), ctypes.c_int()
    slope = ctypes.c_double()
    message = message_buffer()
    status = LIB.fosusp_state_restore(data, len(data), values, ctypes.byref(handle), ctypes.byref(x0),
                                      ctypes.byref(slope), ctypes.byref(start), ctypes.byref(phase), message,
                                      len(message))
    if status != OK:
        raise StateError(message.value.decode())
    parameters = {name: int(v) if SPECS[name].integer else v for name, v in zip(NAMES, values)}
    car = QuarterCar(SuspensionParameters(**parameters), handle=handle.value) if handle.value else None
    return parameters, car, x0.value, start.value, phase.value, slope.value
