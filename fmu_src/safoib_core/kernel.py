"""The compiled time-stepping kernel (``kernel.c``): its state record and its functions, through ctypes.

The kernel is compiled when the FMU is built (``fosusp build``, or ``build_scripts/build_fmu.py``) into
``_kernel.so`` beside its source, and the FMU carries both.  The library records the digest of the
source it was compiled from; loading refuses a library that is missing or was compiled from another
source, so there is exactly one code path and never a stale one.
"""
from __future__ import annotations

import ctypes
import hashlib
from pathlib import Path

SOURCE = Path(__file__).with_name("kernel.c")
LIBRARY = Path(__file__).with_name("_kernel.so")

#: valve modes (``Car.mode``)
MIN, MAX, SLIDING = 0, 1, 2
#: valve kinds (``Car.valve``)
PASSIVE, IDEAL, LAGGED = 0, 1, 2
#: return codes of ``fosusp_advance``
OK, DIVERGED, HISTORY_FAILED = 0, 1, 2

_double_p = ctypes.POINTER(ctypes.c_double)
#: callbacks of a memory that lives in Python: the committed past's I^beta at t + dt; commit an interval
HISTORY_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, _double_p)
PUSH_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_double, ctypes.c_double, ctypes.c_double)


def _layout(lib: ctypes.CDLL) -> tuple:
    """The kernel's records laid out as ctypes structures (array sizes read from the library itself)."""
    recent = ctypes.c_double * lib.fosusp_recent_capacity()

    class Memory(ctypes.Structure):
        """The fast fractional memory's record (``Memory`` in kernel.c): kernel, coefficients, state."""

        _fields_ = [("size", ctypes.c_int), ("alpha", ctypes.c_double), ("gamma1", ctypes.c_double),
                    ("tau_min", ctypes.c_double), ("rates", _double_p), ("u", _double_p), ("backup", _double_p),
                    ("dt", ctypes.c_double), ("decay", _double_p), ("wdecay", _double_p), ("fold_p", _double_p),
                    ("fold_q", _double_p), ("prev_start", ctypes.c_double), ("prev_end", ctypes.c_double),
                    ("recent", ctypes.c_int), ("length", recent), ("start", recent), ("end", recent), ("age", recent)]

    class Car(ctypes.Structure):
        """The kernel's record (``Car`` in kernel.c): parameters, substep coefficients, state and call arguments."""

        _fields_ = [(name, ctypes.c_double) for name in ("m1", "m2", "c", "k1", "kt", "b_max", "b_min")] + [
            ("valve", ctypes.c_int),
            ("w_start", ctypes.c_double), ("w_end", ctypes.c_double), ("w_node", ctypes.c_double),
            ("valve_decay", ctypes.c_double),
            ("memory", ctypes.POINTER(Memory)), ("history", HISTORY_FN), ("push", PUSH_FN)] + [
            (name, ctypes.c_double) for name in ("time", "x1", "x2", "v1", "v2", "a1", "a2", "frac", "x0", "dt",
                                                 "stair", "stair_before", "stair_start", "stair_length")] + [
            ("mode", ctypes.c_int), ("b", ctypes.c_double), ("command", ctypes.c_double),
            ("switch_count", ctypes.c_longlong), ("transitions", ctypes.c_longlong)] + [
            (name, ctypes.c_double) for name in ("failed_time", "failed_x1", "failed_x2")] + [
            ("input_x0", ctypes.c_double), ("substeps", ctypes.c_longlong), ("substep", ctypes.c_double),
            ("duration", ctypes.c_double), ("output_x0", ctypes.c_double)]

    return Memory, Car


def source_digest() -> str:
    """SHA-256 of kernel.c, which the compiled library must have been built from."""
    return hashlib.sha256(SOURCE.read_bytes()).hexdigest()


def _load() -> tuple:
    build_hint = "build it with `fosusp build` (or python build_scripts/build_fmu.py)"
    if not LIBRARY.is_file():
        raise ImportError(f"the compiled kernel {LIBRARY} is missing; {build_hint}")
    lib = ctypes.CDLL(str(LIBRARY))
    lib.fosusp_kernel_source.restype = ctypes.c_char_p
    built_from = lib.fosusp_kernel_source().decode("ascii")
    if built_from != source_digest():
        raise ImportError(f"the compiled kernel {LIBRARY} was built from another kernel.c (digest {built_from[:12]}, "
                          f"source {source_digest()[:12]}); {build_hint}")
    lib.fosusp_recent_capacity.restype = ctypes.c_int
    Memory, Car = _layout(lib)
    car_p, memory_p = ctypes.POINTER(Car), ctypes.POINTER(Memory)
    # fosusp_advance(Car *) and fosusp_outputs(Car *, double *, long long *) read their arguments from the record and
    # are called with ready ctypes objects and no declared argument types: measured 0.25 us a call
    # against 1.1 us with declared types, which convert every argument
    lib.fosusp_advance.restype = ctypes.c_int
    lib.fosusp_outputs.restype = None
    lib.fosusp_right_limit.argtypes = [car_p, ctypes.c_double, ctypes.c_double, ctypes.c_double, _double_p]
    lib.fosusp_right_limit.restype = None
    lib.fosusp_interval_moments.argtypes = [ctypes.c_double] * 4 + [_double_p]
    lib.fosusp_interval_moments.restype = None
    lib.fosusp_exact_history.argtypes = [ctypes.c_double, ctypes.c_double, ctypes.c_int, ctypes.c_double] + [_double_p] * 3
    lib.fosusp_exact_history.restype = ctypes.c_double
    lib.fosusp_soe_coefficients.argtypes = [ctypes.c_int, _double_p, _double_p, ctypes.c_double] + [_double_p] * 4
    lib.fosusp_soe_coefficients.restype = None
    lib.fosusp_memory_history.argtypes = [memory_p, ctypes.c_double]
    lib.fosusp_memory_history.restype = ctypes.c_double
    lib.fosusp_memory_push.argtypes = [memory_p, ctypes.c_double, ctypes.c_double, ctypes.c_double]
    lib.fosusp_memory_push.restype = None
    return lib, Memory, Car


LIB, Memory, Car = _load()

