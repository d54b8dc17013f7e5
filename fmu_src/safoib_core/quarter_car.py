"""The SA-FOIB quarter car: two masses, tyre spring, suspension spring and damper, fractional inerter.

Equations (masses from static equilibrium, zero initial state and history)::

    m1 x1'' + c vr + k1 xr + F = 0
    m2 x2'' - c vr - k1 xr - F + kt (x2 - x0) = 0,     xr = x1 - x2,  vr = xr'
    F = b(t) D^mu xr = b(t) D^(mu-1) vr                (mu = 2: F = b xr'')

Integration: the trapezoidal rule (Newmark average acceleration), second order and A-stable, so the
stiff tyre mode is integrated stably without numerical damping.  The inerter enters implicitly: at the
new time point the fractional derivative is ``w0 vr_new + rest`` (see :mod:`fractional_memory`), so one
2x2 linear solve per step gives the new accelerations.  mu = 2 has its own exact branch: the inerter
is then an added mass term ``b e e^T`` in the mass matrix.

Input and switching: over each substep the road input and the inertance are held.  At the start of
every substep the accelerations are re-evaluated from the state (so a jump of the input or of ``b`` is
taken exactly, as a right limit) and the AVS law ``b = b_max if ar*vr >= 0 else b_min`` picks the valve
mode there.  Because ``ar`` itself depends on ``b``, the law is read as a Filippov system:

* b_max is consistent if ``ar(b_max) * vr >= 0``, b_min if ``ar(b_min) * vr < 0``;
* exactly one consistent: take it; both consistent: keep the current mode (no switch);
* neither consistent (the switching surface ``ar = 0`` attracts from both sides, which happens for
  mu < 2): the valve is in a sliding regime, the limit of infinitely fast switching.  There ``ar = 0``:
  the relative motion is rigid (the trapezoidal rule integrates it exactly as one mass on the tyre
  spring) and the valve supplies the equivalent inertance ``b_eq`` in ``[b_min, b_max]`` whose force
  keeps it so (``b_eq`` is found at the start of the substep, where ``ar`` is affine in ``b``).
  Sliding ends at the first substep start where one mode is consistent again.

For mu = 2 the sign of ``ar`` does not depend on ``b``, so there is never a sliding regime.  Without
the sliding regime a fixed-step scheme chatters between b_max and b_min on every substep in such
intervals (measured: hundreds of switches per cycle, growing as 1/step).  Modes change only on the
internal grid, so the mode sequence depends on the substep only, never on how a held input is cut
into communication steps that are multiples of it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict

from .fractional_memory import CaputoMemory, ExactMemory, FastMemory, SoeKernel
from .parameters import EXACT, MAX_ROAD_INPUT, MIN_STEP_DIVISOR, SuspensionParameters


class InputError(ValueError):
    """A road input or step size that the model refuses; the message names the value."""


class DivergenceError(RuntimeError):
    """The state would become non-finite in a step; the step is undone, the message says where."""


@dataclass
class Outputs:
    """All model outputs at one time point (SI units)."""

    body_acceleration: float
    suspension_deflection: float
    wheel_dynamic_load: float
    x1: float
    x2: float
    v1: float
    v2: float
    relative_velocity: float
    relative_acceleration: float
    inerter_force: float
    inertance: float
    inertance_state: int
    valve_sliding: int
    switch_count: int


#: valve modes
MIN, MAX, SLIDING = 0, 1, 2


def build_memory(p: SuspensionParameters) -> CaputoMemory | None:
    """The fractional memory that parameter set ``p`` asks for (None for the integer inerter mu = 2)."""
    if p.mu == 2.0:
        return None
    alpha = p.mu - 1.0
    if p.fractional_memory == EXACT:
        return ExactMemory(alpha)
    kernel = SoeKernel.build(alpha, p.internal_step / MIN_STEP_DIVISOR, p.memory_horizon, p.memory_tolerance)
    return FastMemory(kernel)


class QuarterCar:
    """State and time stepping of the quarter car for one validated parameter set."""

    def __init__(self, params: SuspensionParameters):
        self.p = params
        self.memory = build_memory(params)
        self.time = 0.0
        self.x1 = self.x2 = self.v1 = self.v2 = 0.0
        self.frac = 0.0          # D^(mu-1) vr at the current time point (unused for mu = 2)
        self.mode = MAX          # valve mode (ar * vr = 0 >= 0 at rest)
        self.b = params.b_max    # inertance held over the last substep
        self.switch_count = 0    # number of valve mode changes

    # --- physics at one time point -----------------------------------------------------------------
    def _accelerations(self, x0: float, b: float):
        """Accelerations (a1, a2) and inerter force at the current state for input ``x0`` and inertance ``b``."""
        p = self.p
        fs = p.c * (self.v1 - self.v2) + p.k1 * (self.x1 - self.x2)
        ft = p.kt * (self.x2 - x0)
        if self.memory is None:
            det = p.m1 * p.m2 + b * (p.m1 + p.m2)
            a1 = (-p.m2 * fs - b * ft) / det
            a2 = (p.m1 * fs - (p.m1 + b) * ft) / det
            return a1, a2, b * (a1 - a2)
        force = b * self.frac
        return -(fs + force) / p.m1, (fs + force - ft) / p.m2, force

    def outputs(self, x0: float) -> Outputs:
        """Outputs at the current state with the road input ``x0`` as currently set."""
        a1, a2, force = self._accelerations(x0, self.b)
        return Outputs(
            body_acceleration=a1, suspension_deflection=self.x1 - self.x2,
            wheel_dynamic_load=self.p.kt * (self.x2 - x0), x1=self.x1, x2=self.x2, v1=self.v1, v2=self.v2,
            relative_velocity=self.v1 - self.v2, relative_acceleration=a1 - a2, inerter_force=force,
            inertance=self.b, inertance_state=int(self.mode == MAX), valve_sliding=int(self.mode == SLIDING),
            switch_count=self.switch_count)

    def _select_valve(self, x0: float):
        """Apply the AVS law (Filippov reading, see the module docstring); return the new accelerations."""
        p = self.p
        vr = self.v1 - self.v2
        high = self._accelerations(x0, p.b_max)
        low = self._accelerations(x0, p.b_min)
        ar_high = high[0] - high[1]
        ar_low = low[0] - low[1]
        max_ok = ar_high * vr >= 0.0
        min_ok = ar_low * vr < 0.0
        if max_ok and min_ok:
            mode = self.mode if self.mode != SLIDING else MAX
        elif max_ok or min_ok:
            mode = MAX if max_ok else MIN
        else:
            mode = SLIDING
        if mode != self.mode:
            self.mode = mode
            self.switch_count += 1
        if mode == MAX:
            self.b = p.b_max
            return high
        if mode == MIN:
            self.b = p.b_min
            return low
        # ar is affine in b for mu < 2 (F = b D with D fixed at this instant): interpolate to ar = 0
        self.b = p.b_min + (p.b_max - p.b_min) * ar_low / (ar_low - ar_high)
        return self._accelerations(x0, self.b)

    # --- time stepping -----------------------------------------------------------------------------
    def advance(self, x0: float, duration: float) -> None:
        """Advance by ``duration`` seconds with the road input held at ``x0``.

        The interval is cut into the fewest equal substeps no longer than ``internal_step``.
        Raises :class:`InputError` for a non-finite input or an unusable duration, and
        :class:`DivergenceError` if the state would become non-finite; the state is unchanged in both cases.
        """
        if not math.isfinite(x0):
            raise InputError(f"road input x0 = {x0!r} is not allowed; it must be a finite number [m]")
        if abs(x0) > MAX_ROAD_INPUT:
            raise InputError(f"road input x0 = {x0!r} is not allowed; allowed: |x0| <= {MAX_ROAD_INPUT:g} m")
        h = self.p.internal_step
        if not (math.isfinite(duration) and duration > 0.0):
            raise InputError(f"communication step size = {duration!r} s is not allowed; it must be finite and > 0")
        n = max(1, math.ceil(duration / h - 1e-9))
        dt = duration / n
        if dt < h / MIN_STEP_DIVISOR * (1.0 - 1e-12):
            raise InputError(f"communication step size = {duration!r} s is not allowed; it must be at least "
                             f"internal_step/{MIN_STEP_DIVISOR:g} = {h / MIN_STEP_DIVISOR!r} s (lower internal_step "
                             f"for shorter steps)")
        if n > 10_000_000:
            raise InputError(f"communication step size = {duration!r} s is not allowed; it would take {n} "
                             f"internal steps (more than 1e7 per call)")
        before = self._snapshot()
        for _ in range(n):
            self._substep(x0, dt)
        self.time += duration
        if not all(map(math.isfinite, (self.x1, self.x2, self.v1, self.v2, self.frac))):
            reached = (self.time, self.x1, self.x2)
            self._rollback(before)
            raise DivergenceError(f"the state became non-finite in the step to t = {reached[0]!r} s "
                                  f"(x1 = {reached[1]!r}, x2 = {reached[2]!r}, road input x0 = {x0!r}); the step "
                                  f"was undone")

    def _snapshot(self) -> tuple:
        memory = None if self.memory is None else self.memory.snapshot()
        return (self.time, self.x1, self.x2, self.v1, self.v2, self.frac, self.mode, self.b, self.switch_count,
                memory)

    def _rollback(self, snapshot: tuple) -> None:
        (self.time, self.x1, self.x2, self.v1, self.v2, self.frac, self.mode, self.b, self.switch_count,
         memory) = snapshot
        if memory is not None:
            self.memory.rollback(memory)

    def _substep(self, x0: float, dt: float) -> None:
        p = self.p
        if p.control == 1:
            a1, a2, _ = self._select_valve(x0)
        else:
            a1, a2, _ = self._accelerations(x0, self.b)
        b = self.b
        half = 0.5 * dt
        quarter = 0.25 * dt * dt
        # predictors: x_new = xs + quarter a_new, v_new = vs + half a_new
        vs1 = self.v1 + half * a1
        vs2 = self.v2 + half * a2
        xs1 = self.x1 + dt * self.v1 + quarter * a1
        xs2 = self.x2 + dt * self.v2 + quarter * a2
        vrs = vs1 - vs2
        memory = self.memory
        if memory is None:
            coupling, extra = b, 0.0
        else:
            w0, rest = memory.split(dt)
            coupling, extra = b * w0 * half, b * (w0 * vrs + rest)
        if self.mode == SLIDING:
            # Filippov sliding: ar = 0 over the step, the car moves as one mass on the tyre spring
            n1 = n2 = -p.kt * (xs2 - x0) / (p.m1 + p.m2 + quarter * p.kt)
        else:
            fs = p.c * vrs + p.k1 * (xs1 - xs2) + extra
            r1 = -fs
            r2 = fs - p.kt * (xs2 - x0)
            sigma = half * p.c + quarter * p.k1 + coupling
            s11 = p.m1 + sigma
            s22 = p.m2 + sigma + quarter * p.kt
            det = s11 * s22 - sigma * sigma
            n1 = (s22 * r1 + sigma * r2) / det
            n2 = (sigma * r1 + s11 * r2) / det
        self.x1 = xs1 + quarter * n1
        self.x2 = xs2 + quarter * n2
        self.v1 = vs1 + half * n1
        self.v2 = vs2 + half * n2
        if memory is not None:
            vr = self.v1 - self.v2
            self.frac = w0 * vr + rest
            memory.commit(vr, dt)

    # --- state -------------------------------------------------------------------------------------
    def get_state(self) -> Dict:
        """A self-contained copy of the dynamic state (including the fractional memory)."""
        return {"time": self.time, "x1": self.x1, "x2": self.x2, "v1": self.v1, "v2": self.v2,
                "frac": self.frac, "b": self.b, "mode": self.mode, "switch_count": self.switch_count,
                "memory": None if self.memory is None else self.memory.get_state()}

    def set_state(self, state: Dict) -> None:
        """Restore a state from :meth:`get_state` taken with the same parameters."""
        values = {k: float(state[k]) for k in ("time", "x1", "x2", "v1", "v2", "frac", "b")}
        if not all(math.isfinite(v) for v in values.values()):
            raise ValueError(f"state holds non-finite values: {values}")
        if (state["memory"] is None) != (self.memory is None):
            raise ValueError("state's fractional memory does not match this model's order mu")
        if self.memory is not None:
            self.memory.set_state(state["memory"])
        for k, v in values.items():
            setattr(self, k, v)
        mode = int(state["mode"])
        if mode not in (MIN, MAX, SLIDING):
            raise ValueError(f"state's valve mode {mode!r} is not one of {MIN}, {MAX}, {SLIDING}")
        self.mode = mode
        self.switch_count = int(state["switch_count"])
