"""Run the SAFOIBSuspension FMU under libcosim (through libcosimpy) and save its outputs.

A second, independent FMI 2.0 master for the interoperability test ``tests/test_interop_libcosim.py``:
libcosim is the Open Simulation Platform's C++ co-simulation library; it loads the FMU through FMI
Library, extracts it to its own temporary folder and steps it from its own worker thread.  The test
runs this script as a subprocess, so that libcosim's second copy of the FMU library, its C++ logging
and any crash stay out of the pytest process.

Usage::

    python libcosim_run.py FMU --params '{"mu": 1.7, "control": 1}' --road held.npy \
        --x0-initial 0.0 --step 0.001 --steps 1000 --out result.npz

``--params`` is a JSON object (or ``@file`` holding one) of FMU variable name -> value; Integer
variables (``control``, ``fractional_memory``) are told from Real ones by the FMU's own variable list.
``--road`` is a ``.npy`` or ``.json`` list of the road value ``x0`` to hold over each step.

Driving libcosimpy (0.0.6): a ``CosimExecution.from_step_size(h in ns)`` with one
``CosimLocalSlave``; parameters and the first input are set with ``real_initial_value`` /
``integer_initial_value`` (applied in initialisation mode); the road is fed by an *override*
manipulator (``slave_real_values`` on ``x0``) before each ``execution.step(1)``; outputs are
recorded by a *time-series* observer and read back after the run.

Timing, which the comparison must reproduce (checked by reading back ``x0`` itself):

* the execution initialises lazily inside the first ``step``: setupExperiment, enterInitialization,
  the initial values (parameters and ``x0 = --x0-initial``), exitInitialization, then the variables
  are read: that is the sample at ``t_0`` (step number 0);
* step ``k`` (k = 0..n-1): the override puts ``x0 = held[k]`` on the FMU, libcosim calls
  ``doStep(t_k, h)`` and then reads all variables: that is the sample at ``t_{k+1}``.  So the outputs
  recorded at ``t_{k+1}`` see the state there *and the input held over the step before*
  (``wheel_dynamic_load = kt (x2(t_{k+1}) - held[k])``); libcosim gives an override no chance to set a
  new input between a ``doStep`` and the read that follows it;
* libcosim's clock counts integer nanoseconds: it calls ``doStep(t_k, t_{k+1} - t_k)`` with
  ``t_k = (k h_ns) / 1e9`` in double precision, so the step size it passes varies in the last bits
  (measured: an fmpy loop with exactly these values reproduces libcosim bit for bit, one with a
  constant ``h`` differs by about 1e-15 relative).

An fmpy run is like-for-like when it reads at ``t_0`` with ``x0 = x0_initial`` and at ``t_{k+1}``
with ``x0 = held[k]``: ``FmuSession.run(s, x0_points=[x0_initial, *held], x0_held=held, step=h)``
(exact up to the step-size rounding above).

Environment: none beyond the venv's interpreter.  libcosimpy is a ctypes wrapper, so the host
process is Python itself: ``libpython3.11.so`` is already loaded into the global symbol namespace by
the interpreter executable (it is one of its DT_NEEDED libraries), the FMU's library (which does not
link libpython) resolves its Python symbols from it, finds ``Py_IsInitialized()`` true and runs the
model in this interpreter, whose ``sys.path`` already holds the venv's numpy and scipy.  No
LD_PRELOAD, PYTHONHOME or PYTHONPATH is needed (measured with ``env -i``); those are only for a
non-Python host such as a C program linking libcosimc directly (measured: that needs
``LD_PRELOAD=<LIBDIR>/<LDLIBRARY>`` of the interpreter, else FMI Library fails to load the FMU binary
with ``undefined symbol: _Py_NoneStruct``; and ``PYTHONHOME=sys.base_prefix`` plus
``PYTHONPATH=<venv site-packages>``, else the embedded Python silently uses the base interpreter's
own site-packages).  Keep the caller's environment otherwise: OpenBLAS picks its kernels from
variables such as ``OPENBLAS_CORETYPE``, and a different kernel changes results in the last bits.

Exit status: 0 on success; 2 when libcosim refused something before the run (the message, with
libcosim's last error, goes to stderr).  When the FMU refuses a parameter or an input, libcosim 0.0.6
logs the FMU's message (its log goes to *stdout*) and then aborts the process from its worker thread
(``terminate called after throwing an instance of 'cosim::error'`` on stderr, SIGABRT): one more
reason to run this script in a subprocess.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Callable

import numpy as np

from fosusp_fmu.fmi.pythonfmu_exit import finalize_at_exit

#: outputs saved, by default
OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2",
           "inertance_state")


#: libcosim's log levels (--log-level)
LOG_LEVELS = ("TRACE", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL")


class LibcosimError(RuntimeError):
    pass


def _load_list(path: str) -> np.ndarray:
    p = Path(path)
    if p.suffix == ".npy":
        return np.asarray(np.load(p), dtype=float).ravel()
    return np.asarray(json.loads(p.read_text()), dtype=float).ravel()


def _load_params(text: str) -> dict:
    if text.startswith("@"):
        text = Path(text[1:]).read_text()
    params = json.loads(text)
    if not isinstance(params, dict):
        raise ValueError("--params must be a JSON object of variable name -> value")
    return params


def run(fmu: str, params: dict, held: np.ndarray, x0_initial: float, step: float,
        outputs=OUTPUTS, log_level: str = "WARNING") -> dict:
    """Simulate ``len(held)`` steps of ``step`` seconds; return ``time`` and each output, length n+1."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message

    def check(ok, what):
        if not ok:
            raise LibcosimError(f"{what} failed: {get_last_error_message()}")

    log_output_level(CosimLogLevel[log_level])
    step_ns = int(round(step * 1e9))  # libcosim's time unit is the nanosecond
    if step_ns <= 0 or abs(step_ns - step * 1e9) > 1e-6 * step * 1e9:
        raise ValueError(f"step {step} s is not a whole number of nanoseconds")
    n = int(held.size)

    execution = CosimExecution.from_step_size(step_ns)
    slave = CosimLocalSlave(fmu_path=str(Path(fmu).resolve()), instance_name="car")
    index = execution.add_local_slave(slave)
    check(index >= 0, f"loading {fmu}")
    variables = {v.name.decode(): (v.reference, CosimVariableType(v.type))
                 for v in execution.slave_variables(index)}

    manipulator = CosimManipulator.create_override()
    check(execution.add_manipulator(manipulator), "adding the override manipulator")
    observer = CosimObserver.create_time_series()
    check(execution.add_observer(observer), "adding the time-series observer")

    for name, value in {**params, "x0": x0_initial}.items():
        if name not in variables:
            raise LibcosimError(f"the FMU has no variable {name!r}")
        ref, kind = variables[name]
        if kind == CosimVariableType.INTEGER:
            check(execution.integer_initial_value(index, ref, int(value)), f"setting {name} = {value}")
        else:
            check(execution.real_initial_value(index, ref, float(value)), f"setting {name} = {value}")

    recorded = tuple(outputs) + ("x0",)
    for name in recorded:
        ref, kind = variables[name]
        check(observer.start_time_series(index, ref, kind), f"observing {name}")

    x0_ref = variables["x0"][0]
    for k in range(n):
        check(manipulator.slave_real_values(index, [x0_ref], [float(held[k])]), f"overriding x0 at step {k}")
        check(execution.step(1), f"step {k} (t = {k * step} s)")

    data = read_time_series(observer, index, {name: variables[name] for name in recorded}, n)
    data["time"] = data["time_ns"] * 1e-9
    return data


def read_time_series(observer, index: int, variables: dict, n: int) -> dict:
    """Samples of steps 0..n of each variable (name -> (reference, CosimVariableType)) of slave ``index``.

    Returns name -> values and ``time_ns``, the sample times [ns] (the same for every variable).  Raises LibcosimError when a series does not hold exactly the steps 0..n.
    """
    from libcosimpy.CosimEnums import CosimVariableType

    data = {}
    steps_expected = np.arange(n + 1)
    for name, (ref, kind) in variables.items():
        read = (observer.time_series_integer_samples if kind == CosimVariableType.INTEGER
                else observer.time_series_real_samples)
        # libcosimpy 0.0.6 trims the returned lists by counting step numbers equal to 0, which also
        # drops one real sample whenever step 0 is in the window: read step 0 through a window of
        # two samples (steps 0 and 1, of which it keeps the first) and the rest from step 1 on.
        t0, s0, v0 = read(index, ref, from_step=0, sample_count=2)
        t1, s1, v1 = read(index, ref, from_step=1, sample_count=n) if n else ([], [], [])
        times, steps, values = list(t0) + list(t1), list(s0) + list(s1), list(v0) + list(v1)
        if not np.array_equal(steps, steps_expected):
            raise LibcosimError(f"time series of {name} has steps {steps[:3]}..{steps[-3:]} "
                                f"({len(steps)} samples); expected 0..{n}")
        data[name] = np.asarray(values, dtype=np.int64 if kind == CosimVariableType.INTEGER else float)
        data["time_ns"] = np.asarray(times, dtype=np.int64)
    return data


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("fmu")
    parser.add_argument("--params", default="{}", help="JSON object, or @file holding one")
    parser.add_argument("--road", required=True, help=".npy or .json list of x0 held over each step")
    parser.add_argument("--x0-initial", type=float, default=0.0, help="x0 set in initialisation mode")
    parser.add_argument("--step", type=float, required=True, help="communication step [s]")
    parser.add_argument("--steps", type=int, help="number of steps (default: length of --road)")
    parser.add_argument("--out", required=True, help="output .npz (time, time_ns, each output, x0)")
    parser.add_argument("--log-level", default="WARNING", choices=LOG_LEVELS)
    args = parser.parse_args(argv)
    held = _load_list(args.road)
    if args.steps is not None:
        if args.steps > held.size:
            parser.error(f"--steps {args.steps} but --road holds only {held.size} values")
        held = held[:args.steps]
    return run_and_save("libcosim_run", lambda: run(args.fmu, _load_params(args.params), held, args.x0_initial,
                                                    args.step, log_level=args.log_level), args.out)


def run_and_save(program: str, simulate: Callable[[], dict], out: str) -> int:
    """Save what ``simulate`` returns to the ``.npz`` file ``out`` and return 0, or return 2 (message on
    stderr) when libcosim or the input refused the run.  The process then exits normally: the exit
    handler registered here (``fosusp_fmu.fmi.pythonfmu_exit``) keeps the pythonfmu library libcosim loaded
    from writing into freed memory at exit (before it, about 1 in 15 runs aborted there)."""
    finalize_at_exit()   # pythonfmu's library would write into freed memory at process exit
    try:
        data = simulate()
    except (LibcosimError, ValueError) as exc:
        print(f"{program}: {exc}", file=sys.stderr)
        return 2
    np.savez(out, **data)
    return 0


if __name__ == "__main__":
    sys.exit(main())
