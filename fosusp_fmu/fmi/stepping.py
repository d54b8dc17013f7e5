"""The stepping over a road record: the FMI calls of one run, in C where the compiled loop is built, else in Python.

At every grid point ``t_k`` the loop sets ``x0 = points[k]`` and reads the outputs into row k of the result
buffers, then (if ``k < n``) sets the value held over ``[t_k, t_k + h]`` and calls ``fmi2DoStep(k h, h)``
(the timing convention of :mod:`fosusp_fmu.fmi.session`).  Two implementations make exactly these calls,
with the same values, on the FMI functions of the instance fmpy loaded:

* :class:`CompiledStepper`: ``stepping_loop.c`` (beside this module), compiled by ``fosusp build`` with
  zig cc into ``_stepping_loop.so`` (``.dll``, ``.dylib``) and called through ctypes once per block of
  :data:`COMPILED_REPORT_EVERY` steps, at about the cost of a C master;
* :class:`PythonStepper`: the same loop in Python, once per block of :data:`REPORT_EVERY` steps; the
  fallback where the compiled library is missing or was built from other sources.

The results are the same bits (the FMU sees the same calls; tested).  Between two blocks the session
reports progress and checks for Ctrl-C, so an interrupt stops a run between two FMI calls in either case.
"""
from __future__ import annotations

import ctypes
import functools
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

from ..packaging.stepping_loop import LIBRARY, source_digest

__all__ = ["AT_POINT", "AT_STEP", "COMPILED_REPORT_EVERY", "REPORT_EVERY", "STEPPINGS", "CompiledStepper", "Failure",
           "PythonStepper", "RunBuffers", "fmi_function_addresses", "load_compiled_loop"]

#: the Python loop returns to the session (progress, Ctrl-C) every this many steps
REPORT_EVERY = 16
#: the compiled loop returns to the session every this many steps (1 s of a 1 ms record; about 1 ms of work
#: on the native FMU, some 50 ms on the pythonfmu FMU)
COMPILED_REPORT_EVERY = 1000
#: the choices of :class:`~fosusp_fmu.fmi.session.FmuSession`'s ``stepping``
STEPPINGS = ("auto", "compiled", "python")

AT_POINT, AT_STEP = 0, 1
"""Which group of calls failed: setting x0(t_k) or reading the outputs at t_k; setting the held value or the step."""


class _Run(ctypes.Structure):
    """``fosusp_run`` of stepping_loop.c."""

    _fields_ = [("component", ctypes.c_void_p), ("set_real", ctypes.c_void_p), ("get_real", ctypes.c_void_p),
                ("get_integer", ctypes.c_void_p), ("do_step", ctypes.c_void_p), ("x0", ctypes.c_uint),
                ("points", ctypes.POINTER(ctypes.c_double)), ("held", ctypes.POINTER(ctypes.c_double)),
                ("n", ctypes.c_size_t), ("step", ctypes.c_double),
                ("real_vrs", ctypes.POINTER(ctypes.c_uint)), ("n_reals", ctypes.c_size_t),
                ("reals", ctypes.POINTER(ctypes.c_double)),
                ("int_vrs", ctypes.POINTER(ctypes.c_uint)), ("n_ints", ctypes.c_size_t),
                ("ints", ctypes.POINTER(ctypes.c_int))]


def load_compiled_loop(library: Path = LIBRARY) -> Optional[ctypes.CDLL]:
    """The compiled loop's library with its functions declared, or None when it is missing or was built
    from another ``stepping_loop.c`` (``fosusp build`` builds it)."""
    return _load(str(library), source_digest())


@functools.lru_cache(maxsize=None)
def _load(path: str, digest: str) -> Optional[ctypes.CDLL]:
    if not Path(path).is_file():
        return None
    try:
        library = ctypes.CDLL(path)
    except OSError:   # another platform's file, or a broken one: the Python loop runs instead
        return None
    library.fosusp_source_digest.restype = ctypes.c_char_p
    if library.fosusp_source_digest().decode() != digest:
        return None
    library.fosusp_advance.argtypes = [ctypes.POINTER(_Run), ctypes.c_size_t, ctypes.c_size_t,
                                       ctypes.POINTER(ctypes.c_size_t), ctypes.POINTER(ctypes.c_int)]
    library.fosusp_advance.restype = ctypes.c_int
    return library


class Failure(Exception):
    """A group of FMI calls returned a status above fmi2Warning: at grid point ``point``, in ``group``."""

    def __init__(self, point: int, group: int, status: int):
        super().__init__(point, group, status)
        self.point, self.group, self.status = point, group, status


class RunBuffers:
    """The ctypes buffers of one run: the road values and the output rows the FMU writes into.

    ``points`` (n + 1 values) and ``held`` (n values) as in the module doc; ``real_vrs`` and ``int_vrs``
    the value references of the outputs read at every point, into ``reals`` and ``ints``.
    """

    def __init__(self, points: np.ndarray, held: np.ndarray, x0_vr: int, real_vrs: Sequence[int],
                 int_vrs: Sequence[int], step: float):
        self.n = held.size
        self.step = float(step)
        self.x0_vr = int(x0_vr)
        self.points = np.ascontiguousarray(points, dtype=np.float64)
        self.held = np.ascontiguousarray(held, dtype=np.float64)
        self.n_reals, self.n_ints = len(real_vrs), len(int_vrs)
        self.real_vrs = (ctypes.c_uint * self.n_reals)(*real_vrs)
        self.int_vrs = (ctypes.c_uint * self.n_ints)(*int_vrs)
        # one spare element, so that the first row has an address even with no output of a type
        self.reals = (ctypes.c_double * ((self.n + 1) * self.n_reals + 1))()
        self.ints = (ctypes.c_int * ((self.n + 1) * self.n_ints + 1))()

    def real_rows(self) -> np.ndarray:
        """The Real outputs, one row per grid point (a copy)."""
        size = (self.n + 1) * self.n_reals
        return np.ctypeslib.as_array(self.reals)[:size].reshape(self.n + 1, self.n_reals).copy()

    def int_rows(self) -> np.ndarray:
        """The Integer outputs, one row per grid point (int64)."""
        size = (self.n + 1) * self.n_ints
        return np.ctypeslib.as_array(self.ints)[:size].reshape(self.n + 1, self.n_ints).astype(np.int64)


def fmi_function_addresses(dll: ctypes.CDLL) -> dict:
    """The addresses of the four FMI functions the loop calls, in the library ``dll`` fmpy loaded."""
    names = {"set_real": "fmi2SetReal", "get_real": "fmi2GetReal", "get_integer": "fmi2GetInteger",
             "do_step": "fmi2DoStep"}
    return {field: ctypes.cast(getattr(dll, name), ctypes.c_void_p).value for field, name in names.items()}


class CompiledStepper:
    """Runs blocks of points through ``fosusp_advance`` of the compiled loop ``library``."""

    report_every = COMPILED_REPORT_EVERY

    def __init__(self, library: ctypes.CDLL, dll: ctypes.CDLL, component: int, buffers: RunBuffers):
        self._advance = library.fosusp_advance
        self._buffers = buffers   # keeps the arrays the structure points into alive
        double_p, uint_p, int_p = (ctypes.POINTER(t) for t in (ctypes.c_double, ctypes.c_uint, ctypes.c_int))
        self._run = _Run(component=component, x0=buffers.x0_vr, n=buffers.n, step=buffers.step,
                         points=buffers.points.ctypes.data_as(double_p), held=buffers.held.ctypes.data_as(double_p),
                         real_vrs=ctypes.cast(buffers.real_vrs, uint_p), n_reals=buffers.n_reals,
                         reals=ctypes.cast(buffers.reals, double_p),
                         int_vrs=ctypes.cast(buffers.int_vrs, uint_p), n_ints=buffers.n_ints,
                         ints=ctypes.cast(buffers.ints, int_p), **fmi_function_addresses(dll))
        self._point, self._group = ctypes.c_size_t(), ctypes.c_int()

    def advance(self, begin: int, end: int) -> None:
        """Points ``begin`` .. ``end - 1``; raises :class:`Failure` for a failed group of calls."""
        status = self._advance(ctypes.byref(self._run), begin, end, ctypes.byref(self._point),
                               ctypes.byref(self._group))
        if status > 1:
            raise Failure(self._point.value, self._group.value, status)


class PythonStepper:
    """The same loop in Python: the FMI functions called through ctypes without declared argument types.

    Converting declared arguments costs about 0.25 us each (measured: a third of this loop's own time), so
    every argument is a ready ctypes object of the FMI type (pointer-sized component, size_t counts,
    doubles) or a small Python int (an fmi2Boolean); the loop checks the status codes itself (fmi2OK = 0,
    fmi2Warning = 1).
    """

    report_every = REPORT_EVERY

    def __init__(self, functions: Sequence[Callable], component: int, buffers: RunBuffers):
        self._set_real, self._get_real, self._get_int, self._do_step = functions
        self._b = buffers
        self._component = ctypes.c_void_p(component)
        self._x0_vr = (ctypes.c_uint * 1)(buffers.x0_vr)
        self._x0_value = (ctypes.c_double * 1)()
        self._points, self._held = buffers.points.tolist(), buffers.held.tolist()
        # first elements as scalars: byref(first, offset) is a pointer of the type the functions take
        self._real_first = ctypes.c_double.from_buffer(buffers.reals)
        self._int_first = ctypes.c_int.from_buffer(buffers.ints)
        self._real_row = ctypes.sizeof(ctypes.c_double) * buffers.n_reals
        self._int_row = ctypes.sizeof(ctypes.c_int) * buffers.n_ints

    def advance(self, begin: int, end: int) -> None:
        """Points ``begin`` .. ``end - 1``; raises :class:`Failure` for a failed group of calls."""
        set_real, get_real, get_int, do_step = self._set_real, self._get_real, self._get_int, self._do_step
        component, x0_vr, x0_value, byref = self._component, self._x0_vr, self._x0_value, ctypes.byref
        one, n_reals, n_ints = ctypes.c_size_t(1), ctypes.c_size_t(self._b.n_reals), ctypes.c_size_t(self._b.n_ints)
        real_vrs, int_vrs, ints = self._b.real_vrs, self._b.int_vrs, self._b.n_ints > 0
        real_first, int_first, real_row, int_row = self._real_first, self._int_first, self._real_row, self._int_row
        now, step_size, step, n = ctypes.c_double(0.0), ctypes.c_double(self._b.step), self._b.step, self._b.n
        points, held = self._points, self._held
        for k in range(begin, end):
            x0_value[0] = points[k]
            status = (set_real(component, x0_vr, one, x0_value)
                      | get_real(component, real_vrs, n_reals, byref(real_first, k * real_row)))
            if ints:
                status |= get_int(component, int_vrs, n_ints, byref(int_first, k * int_row))
            if status > 1:
                raise Failure(k, AT_POINT, status)
            if k == n:
                break
            x0_value[0] = held[k]
            now.value = k * step
            status = set_real(component, x0_vr, one, x0_value) | do_step(component, now, step_size, 1)
            if status > 1:
                raise Failure(k, AT_STEP, status)
