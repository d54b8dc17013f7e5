"""One instance driven over one road record piece by piece, for users who step the FMU themselves.

:meth:`FmuSession.start <fosusp_fmu.fmi.session.FmuSession.start>` returns a :class:`SteppedRun`: an
initialised instance with the suspension's parameters, bound to a road record and to the outputs to record.
:meth:`SteppedRun.advance` steps it with the harness's input timing (at every grid point t_k the road
value is set and the outputs are read, then the step midpoint's value is held over [t_k, t_k + h]) up to a
time, and returns the points it read as a :class:`~fosusp_fmu.fmi.result.Result`; the FMU's state can
be saved, restored, serialised to bytes and read back between two calls, and the run continued.  A run
split that way gives the same bits as the uninterrupted :meth:`~fosusp_fmu.fmi.session.FmuSession.run`
(which is one :meth:`SteppedRun.advance` over the whole record).

A refused call raises :class:`~fosusp_fmu.fmi.session.FmuError` with what the FMU logged, naming the
method that was called (:meth:`FmuSession.run <fosusp_fmu.fmi.session.FmuSession.run>` for a whole run).
"""
from __future__ import annotations

import math
import numbers
import struct
from dataclasses import dataclass
from typing import Optional

import numpy as np
from fmpy.fmi1 import FMICallException

from .result import Result
from ..roads import RoadSamples
from ..suspension import check_suspension
from .stepping import AT_POINT, Failure, RunBuffers

__all__ = ["SavedState", "SteppedRun"]

#: fmi2Error and fmi2Fatal.  The loops OR the statuses of a group of calls: the bit of 4 is set only by a
#: fatal one (the loop's calls never return fmi2Pending, 5: doStep is synchronous), and 3 is an error or a
#: discard with a warning.
FMI2_ERROR, FMI2_FATAL = 3, 4

_MAGIC = b"fosusp-state\x00"
_HEADER = struct.Struct("<13sQ")   # the magic and the grid point the state was taken at


@dataclass
class SavedState:
    """A state of the FMU taken by :meth:`SteppedRun.get_state` at grid point ``point`` (time point * step)."""

    handle: object
    point: int


class SteppedRun:
    """An initialised instance stepped over ``road`` (see the module doc); use as a context manager or
    call :meth:`close`.  Made by :meth:`FmuSession.start <fosusp_fmu.fmi.session.FmuSession.start>`; refusals
    of its arguments name ``caller``, the method the user called (``FmuSession.start`` or ``FmuSession.run``)."""

    def __init__(self, session, suspension, road, numerics, outputs, caller: str = "FmuSession.start"):
        check_suspension(suspension, caller)
        if not isinstance(road, RoadSamples):
            raise TypeError(f"{caller}: road must be a RoadSamples record (Road.sample_steps(step, duration)), "
                            f"not {type(road).__name__}")
        x0_points = np.asarray(road.value, dtype=float)
        x0_held = np.asarray(road.midpoint, dtype=float)
        if x0_held.size < 1 or x0_points.size != x0_held.size + 1:
            raise ValueError(f"{caller}: the road has {x0_points.size} grid values and {x0_held.size} "
                             f"midpoints; a record needs len(value) = len(midpoint) + 1 >= 2 (RoadSamples)")
        self.outputs = session.check_outputs(outputs, caller)
        self._session, self.suspension, self.road = session, suspension, road
        self.step, self.n = road.step, x0_held.size
        self.numerics = dict(numerics or {})
        self._reals = [o for o in self.outputs if session.types[o] == "Real"]
        self._ints = [o for o in self.outputs if session.types[o] == "Integer"]
        self._buffers = RunBuffers(x0_points, x0_held, session.vr["x0"], [session.vr[o] for o in self._reals],
                                   [session.vr[o] for o in self._ints], self.step)
        self.fmu = session.instantiate({**suspension.as_dict(), **self.numerics}, caller=caller)
        self._stepper = session._stepper(self.fmu, self._buffers)
        self.point = 0       # the next grid point to read
        self._status = 0     # the status of a failed call, if any
        self._closed = False

    # --- stepping ----------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """The time [s] the instance has reached (the next grid point to read)."""
        return self.point * self.step

    @property
    def finished(self) -> bool:
        """Whether every grid point of the road has been read."""
        return self.point > self.n

    def advance(self, until: Optional[float] = None, *, caller: str = "SteppedRun.advance") -> Result:
        """Step up to time ``until`` [s] (a grid point; default: the end of the road) and return the points read.

        Reads the grid points from :attr:`time` up to but excluding ``until`` (at the road's end: including
        it), stepping over each; the next call continues at ``until``.  Refusals name ``caller`` (this
        method, or :meth:`FmuSession.run <fosusp_fmu.fmi.session.FmuSession.run>` that calls it).
        """
        self._check_open(caller)
        end = self.n + 1 if until is None else self._grid_point(until, caller)
        end += end == self.n   # the road's last point is read with the step before it
        if end < self.point:
            raise ValueError(f"{caller}: until = {until!r} s lies before the time reached, {self.time!r} s")
        begin, block = self.point, self._stepper.report_every
        try:
            for first in range(begin, end, block):
                last = min(first + block, end)
                self._stepper.advance(first, last)
                self.point = last
                if first < self.n:   # (a block holding the last point alone takes no step)
                    self._session.after_steps(min(last, self.n) * self.step)
        except Failure as failure:
            self._status = failure.status
            what = "setting x0 or reading the outputs" if failure.group == AT_POINT else "doStep"
            raise self._session.error(caller, f"{what} at t = {failure.point * self.step} s failed: "
                                              f"status {failure.status}") from None
        reals, ints = self._buffers.real_rows()[begin:end], self._buffers.int_rows()[begin:end]
        data = {o: reals[:, i] for i, o in enumerate(self._reals)}
        data.update({o: ints[:, i] for i, o in enumerate(self._ints)})
        data = {o: data[o] for o in self.outputs}
        return Result(np.asarray(self.road.time, dtype=float)[begin:end], data, self.suspension, self.step,
                      self.numerics, self.road, self._session.units_of(("time", *self.outputs)))

    def _grid_point(self, until: float, caller: str) -> int:
        if isinstance(until, bool) or not isinstance(until, numbers.Real):
            raise TypeError(f"{caller}: until must be a number of seconds, not {type(until).__name__}")
        k = round(until / self.step) if math.isfinite(until) else -1
        if not (0 <= k <= self.n and abs(k * self.step - until) <= 1e-9 * max(1.0, abs(until))):
            raise ValueError(f"{caller}: until = {until!r} s is not allowed; it must be a grid point "
                             f"k * {self.step!r} s between 0 and {self.n * self.step!r} s")
        return k

    # --- state -------------------------------------------------------------------------------------
    def get_state(self) -> SavedState:
        """The FMU's state now (``fmi2GetFMUstate``), to restore with :meth:`set_state` or serialise."""
        return SavedState(self._call("SteppedRun.get_state", self.fmu.getFMUstate), self.point)

    def set_state(self, state: SavedState) -> None:
        """Restore a state of this instance (from :meth:`get_state` or :meth:`deserialize_state`)."""
        if not isinstance(state, SavedState):
            raise TypeError(f"SteppedRun.set_state: state must be a SavedState, not {type(state).__name__}")
        self._call("SteppedRun.set_state", self.fmu.setFMUstate, state.handle)
        self.point = state.point

    def free_state(self, state: SavedState) -> None:
        """Free a state this instance will not restore again."""
        self._call("SteppedRun.free_state", self.fmu.freeFMUstate, state.handle)

    def serialize_state(self, state: Optional[SavedState] = None) -> bytes:
        """``state`` (default: the state now) as bytes, with the grid point it was taken at; another instance
        of the same FMU, suspension and road restores it with :meth:`deserialize_state` and :meth:`set_state`."""
        own = state is None
        state = self.get_state() if own else state
        data = self._call("SteppedRun.serialize_state", self.fmu.serializeFMUstate, state.handle)
        if own:
            self.free_state(state)
        return _HEADER.pack(_MAGIC, state.point) + bytes(data)

    def deserialize_state(self, data: bytes) -> SavedState:
        """A state of this instance from the bytes of :meth:`serialize_state` (restore it with :meth:`set_state`)."""
        data = bytes(data)
        if len(data) < _HEADER.size or data[:len(_MAGIC)] != _MAGIC:
            raise ValueError("SteppedRun.deserialize_state: these bytes are not a state written by "
                             "SteppedRun.serialize_state")
        _, point = _HEADER.unpack(data[:_HEADER.size])
        if point > self.n + 1:
            raise ValueError(f"SteppedRun.deserialize_state: the state was taken at grid point {point}, beyond "
                             f"this run's road of {self.n + 1} points")
        handle = self._call("SteppedRun.deserialize_state", self.fmu.deSerializeFMUstate, data[_HEADER.size:])
        return SavedState(handle, point)

    def _call(self, method: str, function, *args):
        """``function(*args)`` on the instance; a refusal becomes FmuError with the FMU's message."""
        self._check_open(method)
        mark = len(self._session.log)
        try:
            return function(*args)
        except FMICallException as exc:
            self._status = exc.status
            raise self._session.error(method, exc, since=mark) from None

    # --- end ---------------------------------------------------------------------------------------
    def _check_open(self, method: str) -> None:
        if self._closed:
            raise RuntimeError(f"{method}: this run is closed")
        if self._status >= FMI2_ERROR:
            raise RuntimeError(f"{method}: the FMU refused an earlier call (status {self._status}); FMI allows no "
                               f"further call on this instance: start a new run")

    def close(self) -> None:
        """Terminate and free the instance (as FMI allows after a refusal: never after fmi2Fatal)."""
        if self._closed:
            return
        self._closed = True
        # After fmi2Fatal FMI allows no further call on the instance (pythonfmu refuses a non-finite input
        # that way, and freeing such an instance corrupts the interpreter): it is abandoned.  After
        # fmi2Error only fmi2FreeInstance is allowed (an OR of 3 may also be fmi2Discard | fmi2Warning,
        # where freeing without terminating is allowed too).
        if not self._status & FMI2_FATAL:
            if self._status < FMI2_ERROR:
                self.fmu.terminate()
            self._session.free(self.fmu)

    def __enter__(self) -> "SteppedRun":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
