"""The model core in C (``model.h`` and the sources :mod:`sources` lists): its library and functions, through ctypes.

The core is compiled when the FMU is built (``fosusp build``, or ``build_scripts/build_fmu.py``) into
``_kernel.so`` (Linux x86-64) and ``_kernel.dll`` (Windows x64) beside its sources, and the FMU carries the
libraries and their sources; the one of the running platform is loaded.  The library
records the digest of the sources it was compiled from (:mod:`sources`); loading refuses a library
that is missing or was compiled from other sources.
"""
from __future__ import annotations

import ctypes

from .sources import LIBRARIES, LIBRARY, host_platform, source_digest

#: valve modes (the state value ``mode``)
MIN, MAX, SLIDING = 0, 1, 2
#: status of the model functions (model.h)
OK, REFUSED, DIVERGED, NO_MEMORY = 0, 1, 2, 3
#: room for any message of the core
MESSAGE_SIZE = 1024
REAL, INTEGER = 0, 1

_double_p = ctypes.POINTER(ctypes.c_double)


class Parameter(ctypes.Structure):
    """``FosuspParameter``: one row of the core's parameter table."""

    _fields_ = [("name", ctypes.c_char_p), ("unit", ctypes.c_char_p), ("description", ctypes.c_char_p),
                ("type", ctypes.c_int), ("start", ctypes.c_double), ("low", ctypes.c_double),
                ("high", ctypes.c_double), ("low_open", ctypes.c_int), ("high_open", ctypes.c_int),
                ("allowed", ctypes.c_char_p), ("choices", ctypes.c_char_p)]


class Output(ctypes.Structure):
    """``FosuspOutput``: one row of the core's output table."""

    _fields_ = [("name", ctypes.c_char_p), ("unit", ctypes.c_char_p), ("description", ctypes.c_char_p),
                ("type", ctypes.c_int), ("discrete", ctypes.c_int), ("feedthrough", ctypes.c_int)]


def _load() -> ctypes.CDLL:
    build_hint = "build it with `fosusp build` (or python build_scripts/build_fmu.py)"
    if LIBRARY is None:
        raise ImportError(f"the model core has no library for this platform ({host_platform()}); it is built "
                          f"for {', '.join(LIBRARIES)} (the native FMU carries more platforms)")
    if not LIBRARY.is_file():
        raise ImportError(f"the compiled model core {LIBRARY} is missing; {build_hint}")
    lib = ctypes.CDLL(str(LIBRARY))
    lib.fosusp_source_digest.restype = ctypes.c_char_p
    built_from = lib.fosusp_source_digest().decode("ascii")
    if built_from != source_digest():
        raise ImportError(f"the compiled model core {LIBRARY} was built from other sources (digest {built_from[:12]}, "
                          f"sources {source_digest()[:12]}); {build_hint}")
    p, d, i, ll, size = ctypes.c_void_p, ctypes.c_double, ctypes.c_int, ctypes.c_longlong, ctypes.c_size_t
    text = ctypes.c_char_p
    signatures = {
        "fosusp_version": ([], text),
        "fosusp_parameter_count": ([], i), "fosusp_output_count": ([], i), "fosusp_real_output_count": ([], i),
        "fosusp_parameter": ([i], ctypes.POINTER(Parameter)), "fosusp_output": ([i], ctypes.POINTER(Output)),
        "fosusp_check_parameters": ([_double_p, p, size], i), "fosusp_check_parameter": ([i, d, p, size], i),
        "fosusp_max_road_input": ([], d),
        "fosusp_model_new": ([_double_p, d, p, size], p), "fosusp_model_free": ([p], None),
        "fosusp_model_copy": ([p], p), "fosusp_model_time": ([p], d),
        "fosusp_state_value_count": ([], i), "fosusp_state_value_name": ([i], text),
        "fosusp_model_state_values": ([p, _double_p], None),
        "fosusp_model_right_limit": ([p, d, d, d, _double_p], None), "fosusp_model_recent_intervals": ([p], i),
        "fosusp_state_size": ([p], size),
        "fosusp_state_save": ([_double_p, p, d, d, d, i, p, size], i),
        "fosusp_state_restore": ([p, size, _double_p, ctypes.POINTER(p), _double_p, _double_p, _double_p,
                                  ctypes.POINTER(i), p, size], i),
        "fosusp_check_input": ([d, p, size], i), "fosusp_check_slope": ([d, p, size], i),
        "fosusp_model_align_time": ([p, d, p, size], i),
        "fosusp_fast_memory_new": ([d, d, d, d], p), "fosusp_fast_memory_free": ([p], None),
        "fosusp_fast_memory_copy": ([p], p),
        "fosusp_fast_memory_history": ([p, d], d), "fosusp_fast_memory_push": ([p, d, d, d], None),
        "fosusp_fast_memory_kernel": ([p, ctypes.POINTER(_double_p), ctypes.POINTER(_double_p)], i),
        "fosusp_fast_memory_vector": ([p], _double_p), "fosusp_fast_memory_cached_lengths": ([p], i),
        "fosusp_exact_memory_new": ([d], p), "fosusp_exact_memory_free": ([p], None),
        "fosusp_exact_memory_history": ([p, d], d), "fosusp_exact_memory_push": ([p, d, d, d], i),
        "fosusp_exact_memory_steps": ([p], ll),
        "fosusp_exact_memory_append": ([p, ll, _double_p, _double_p, _double_p], i),
        "fosusp_newest_weights": ([d, d, _double_p], None),
        "fosusp_interval_moments": ([d, d, d, d, _double_p], None),
    }
    for name, (arguments, result) in signatures.items():
        function = getattr(lib, name)
        function.argtypes, function.restype = arguments, result
    # fosusp_model_step(model, x0, duration, message, size), fosusp_model_step_linear(model, x0, slope, duration,
    # message, size) and fosusp_model_outputs(model, x0, reals, integers)
    # run at every communication step: called with ready ctypes objects and no declared argument types
    # (declared types convert every argument: measured 1.1 us a call against 0.25 us)
    lib.fosusp_model_step.restype = ctypes.c_int
    lib.fosusp_model_step_linear.restype = ctypes.c_int
    lib.fosusp_model_outputs.restype = None
    return lib


LIB = _load()
PARAMETER_COUNT = LIB.fosusp_parameter_count()
OUTPUT_COUNT = LIB.fosusp_output_count()
REAL_OUTPUT_COUNT = LIB.fosusp_real_output_count()
VERSION = LIB.fosusp_version().decode("ascii")


def message_buffer() -> ctypes.Array:
    """A buffer for one message of the core."""
    return ctypes.create_string_buffer(MESSAGE_SIZE)
