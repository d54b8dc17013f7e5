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
reconstruction: through the middle of each jump, with the slope of the last stair, for as long as that
stair lasted (so that a regularly sampled road is rebuilt to second order whatever the master's sampling
phase), then back to the held value over as long again (a held constant stays a constant).  It depends on
when the input changes, not on how a held value is cut into steps.

The stepping itself is compiled (:mod:`kernel`, ``kernel.c``); this class owns its state record and
buffers, validates inputs, and turns the record into outputs and states.
"""
from __future__ import annotations

import ctypes
import math
from typing import Dict, Optional, Tuple

from . import kernel
from .fractional_memory import AccelerationMemory, ExactMemory, FastMemory, SoeKernel
from .kernel import LIB, MAX, MIN, SLIDING
from .parameters import EXACT, MAX_ROAD_INPUT, MEMORY_RANGE_DIVISOR, SuspensionParameters


class InputError(ValueError):
    """A road input or step size that the model refuses; the message names the value."""


class DivergenceError(RuntimeError):
    """The state would become non-finite in a step; the step is undone, the message says where."""


#: output names in the order of :meth:`QuarterCar.output_values`
OUTPUT_NAMES = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
                "relative_velocity", "relative_acceleration", "inerter_force", "inertance", "inertance_command",
                "inertance_state", "valve_sliding", "switch_count")
_FIRST_INTEGER = OUTPUT_NAMES.index("inertance_state")


def build_memory(p: SuspensionParameters) -> Optional[AccelerationMemory]:
    """The fractional memory that parameter set ``p`` asks for (None for the integer inerter mu = 2)."""
    if p.mu == 2.0:
        return None
    alpha = p.mu - 1.0
    if p.fractional_memory == EXACT:
        return ExactMemory(alpha)
    kernel = SoeKernel.build(alpha, p.internal_step / MEMORY_RANGE_DIVISOR, p.memory_horizon, p.memory_tolerance)
    return FastMemory(kernel)


class _Field:
    """An attribute of :class:`QuarterCar` stored in its kernel record."""

    def __init__(self, name: str):
        self.name = name

    def __get__(self, car, owner=None):
        return getattr(car.record, self.name)

    def __set__(self, car, value):
        setattr(car.record, self.name, value)
        car._output_cache = None


class QuarterCar:
    """State and time stepping of the quarter car for one validated parameter set."""

    #: the dynamic state: node values, the road input they were computed with, the last substep length,
    #: the held input's last change (for the sensed road) and the valve
    _SCALARS = ("time", "x1", "x2", "v1", "v2", "a1", "a2", "frac", "x0", "dt", "stair", "stair_before",
                "stair_start", "stair_length")
    _VALVE = ("mode", "b", "command", "switch_count", "transitions")

    def __init__(self, params: SuspensionParameters):
        self.p = params
        self.memory = build_memory(params)
        record = self.record = kernel.Car(m1=params.m1, m2=params.m2, c=params.c, k1=params.k1, kt=params.kt,
                                          b_max=params.b_max, b_min=params.b_min)
        if params.control == 0:
            record.valve = kernel.PASSIVE
        else:
            record.valve = kernel.LAGGED if params.valve_time_constant > 0.0 else kernel.IDEAL
        record.mode, record.b, record.command = MAX, params.b_max, params.b_max
        record.dt = params.internal_step
        record.duration = math.nan   # no step planned yet: the first call plans (and checks) its length
        self._reference = ctypes.byref(record)
        self._limit = (ctypes.c_double * 3)()
        self._reals = (ctypes.c_double * _FIRST_INTEGER)()
        self._counts = (ctypes.c_longlong * (len(OUTPUT_NAMES) - _FIRST_INTEGER))()
        self._advance, self._evaluate = LIB.fosusp_advance, LIB.fosusp_outputs
        self._output_cache: Optional[tuple] = None   # (x0, outputs)
        self._plans: Dict[float, Tuple[int, float]] = {}
        self._exact_error: Optional[list] = None  # exact memory: the exception a callback met
        if isinstance(self.memory, FastMemory):
            record.memory = ctypes.pointer(self.memory.record)
        elif isinstance(self.memory, ExactMemory):
            self._exact_error = [None]
            record.history, record.push = self._exact_callbacks()
        self._use_step(params.internal_step)
        record.w_node = record.w_end

    # --- physics at one time point -----------------------------------------------------------------
    def jump_weight(self, dt: float) -> float:
        """Implicit weight ``w_end`` of the newest interval (1 for the ordinary inerter)."""
        return 1.0 if self.memory is None else self.memory.weights(dt)[1]

    def right_limit(self, x0: float, b: float, weight: float):
        """Accelerations ``(a1, a2, F)`` just after a jump of the input to ``x0`` or of the inertance to ``b``.

        Solves the node equation with ``F = b (frac + weight (ar_new - ar_node))``; with no jump this
        returns the node values.
        """
        LIB.fosusp_right_limit(self._reference, x0, b, weight, self._limit)
        return tuple(self._limit)

    def output_values(self, x0: float) -> list:
        """Outputs (in the order of :data:`OUTPUT_NAMES`) at the current state with the input ``x0`` as set.

        The list is cached until the state or the input changes: callers must not modify it.
        """
        cache = self._output_cache
        if cache is not None and cache[0] == x0:
            return cache[1]
        self.record.output_x0 = x0
        self._evaluate(self._reference, self._reals, self._counts)
        values = self._reals[:] + self._counts[:]
        self._output_cache = (x0, values)
        return values

    # --- time stepping -----------------------------------------------------------------------------
    def advance(self, x0: float, duration: float) -> None:
        """Advance by ``duration`` seconds with the road input held at ``x0``.

        The interval is cut into the fewest equal substeps no longer than ``internal_step``.
        Raises :class:`InputError` for a non-finite input or an unusable duration, and
        :class:`DivergenceError` if the state would become non-finite; the state is unchanged in both cases.
        """
        if not abs(x0) <= MAX_ROAD_INPUT:  # NaN-safe
            if not math.isfinite(x0):
                raise InputError(f"road input x0 = {x0!r} is not allowed; it must be a finite number [m]")
            raise InputError(f"road input x0 = {x0!r} is not allowed; allowed: |x0| <= {MAX_ROAD_INPUT:g} m")
        record = self.record
        if duration != record.duration:   # the record keeps the last step's plan
            n, dt = self._plans.get(duration) or self._plan(duration)
            if dt != record.substep:
                self._use_step(dt)
            record.substeps, record.duration = n, duration
        record.input_x0 = x0
        self._output_cache = None
        status = self._advance(self._reference) if self._exact_error is None else self._advance_exact()
        if status:   # kernel.OK is 0
            self._refuse(status, x0)

    def _advance_exact(self) -> int:
        """The kernel's step with the exact memory, whose arrays this side rolls back on failure."""
        before = self.memory.snapshot()
        status = self._advance(self._reference)
        if status != kernel.OK:
            self.memory.rollback(before)
        return status

    def _refuse(self, status: int, x0: float) -> None:
        record = self.record
        if status == kernel.HISTORY_FAILED:
            error, self._exact_error[0] = self._exact_error[0], None
            raise RuntimeError(f"the exact fractional memory failed in the step from t = {record.time!r} s; "
                               f"the step was undone") from error
        raise DivergenceError(f"the state became non-finite in the step to t = {record.failed_time!r} s "
                              f"(x1 = {record.failed_x1!r}, x2 = {record.failed_x2!r}, road input x0 = {x0!r}); "
                              f"the step was undone")

    def _plan(self, duration: float) -> tuple:
        """``(substeps, substep length)`` for a communication step, or :class:`InputError` naming the value."""
        h = self.p.internal_step
        if not (math.isfinite(duration) and duration > 0.0):
            raise InputError(f"communication step size = {duration!r} s is not allowed; it must be finite and > 0")
        n = max(1, math.ceil(duration / h - 1e-9))
        dt = duration / n
        if n > 10_000_000:
            raise InputError(f"communication step size = {duration!r} s is not allowed; it would take {n} "
                             f"internal steps (more than 1e7 per call)")
        if len(self._plans) >= 32:
            self._plans.clear()
        self._plans[duration] = (n, dt)
        return n, dt

    def _use_step(self, dt: float) -> None:
        """Give the kernel record the coefficients of substeps of length ``dt`` (``record.substep``)."""
        record = self.record
        if self.memory is None:
            record.w_start, record.w_end = 0.0, 1.0
        else:
            record.w_start, record.w_end = self.memory.weights(dt)
        if isinstance(self.memory, FastMemory):
            self.memory.use(dt)
        if self.p.valve_time_constant > 0.0:
            record.valve_decay = math.exp(-dt / self.p.valve_time_constant)
        record.substep = dt

    def _exact_callbacks(self):
        """The kernel's callbacks into the exact memory; an exception is kept for :meth:`_refuse`."""
        memory, error = self.memory, self._exact_error

        def history(dt, out):
            try:
                out[0] = memory.history(dt)
                return 0
            except Exception as exc:  # handed back to the caller of advance, never lost in C
                error[0] = exc
                return 1

        def push(dt, start, end):
            try:
                memory.push(dt, start, end)
                return 0
            except Exception as exc:
                error[0] = exc
                return 1

        self._callbacks = (kernel.HISTORY_FN(history), kernel.PUSH_FN(push))   # kept alive with the car
        return self._callbacks

    # --- state -------------------------------------------------------------------------------------
    def get_state(self) -> Dict:
        """A self-contained copy of the dynamic state (including the fractional memory and the valve)."""
        record = self.record
        return {**{k: getattr(record, k) for k in self._SCALARS},
                "valve": {k: getattr(record, k) for k in self._VALVE},
                "memory": None if self.memory is None else self.memory.get_state()}

    def set_state(self, state: Dict) -> None:
        """Restore a state from :meth:`get_state` taken with the same parameters."""
        expected = set(self._SCALARS) | {"valve", "memory"}
        if set(state) != expected or not isinstance(state["valve"], dict) or set(state["valve"]) != set(self._VALVE):
            raise ValueError(f"state must have exactly the entries {sorted(expected)} and valve entries "
                             f"{sorted(self._VALVE)}; it has {sorted(state)}")
        values = {k: float(state[k]) for k in self._SCALARS}
        if not all(math.isfinite(v) for v in values.values()):
            raise ValueError(f"state holds non-finite values: {values}")
        if not (values["dt"] > 0.0 and values["stair_length"] >= 0.0):
            raise ValueError(f"state's step lengths dt = {values['dt']!r} (> 0), stair_length = "
                             f"{values['stair_length']!r} (>= 0) are out of range")
        if (state["memory"] is None) != (self.memory is None):
            raise ValueError("state's fractional memory does not match this model's order mu")
        valve = state["valve"]
        mode = int(valve["mode"])
        if mode not in (MIN, MAX, SLIDING):
            raise ValueError(f"state's valve mode {mode!r} is not one of {MIN}, {MAX}, {SLIDING}")
        b, command = float(valve["b"]), float(valve["command"])
        if not (math.isfinite(b) and math.isfinite(command)):
            raise ValueError(f"state's valve inertance b = {b!r}, command = {command!r} must be finite")
        counts = int(valve["switch_count"]), int(valve["transitions"])
        if min(counts) < 0:
            raise ValueError(f"state's valve counters {counts} must be >= 0")
        if self.memory is not None:
            self.memory.set_state(state["memory"])
        record = self.record
        for k, v in values.items():
            setattr(record, k, v)
        record.mode, record.b, record.command = mode, b, command
        record.switch_count, record.transitions = counts
        record.w_node = self.jump_weight(values["dt"])
        self._output_cache = None


for _name in QuarterCar._SCALARS + QuarterCar._VALVE:
    setattr(QuarterCar, _name, _Field(_name))
