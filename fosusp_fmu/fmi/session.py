"""Drive the SAFOIBSuspension FMU in-process through fmpy and return its outputs as numpy arrays.

The harness talks to the model only through FMI.  :class:`FmuSession` extracts the FMU once and
reuses the extracted folder and the model description for every run (one fresh instance per run,
freed afterwards), so sweeps pay the extraction cost once.

Input timing: the FMU holds its input over each communication step (it cannot interpolate inputs).
At every communication point ``t_k`` the session sets ``x0 = road(t_k)`` and reads the outputs (so
``wheel_dynamic_load`` uses the road there), then sets the value to hold over ``[t_k, t_k + h]`` and
steps.  Holding the road at the step midpoint keeps the input error second order in ``h``; holding
``road(t_k)`` instead lags the road by half a step.  ``Road.sample_steps`` (:mod:`fosusp_fmu.roads`) gives both.

The stepping itself (those calls, for a block of steps) runs in C where the harness's compiled loop is
built, in Python elsewhere, with the same bits (:mod:`fosusp_fmu.fmi.stepping`).  :meth:`FmuSession.run`
is one :class:`~fosusp_fmu.fmi.stepped_run.SteppedRun` over the whole road; :meth:`FmuSession.start` gives
the stepped run itself, to advance piece by piece and save or restore the FMU's state in between.
"""
from __future__ import annotations

import ctypes
import itertools
import shutil
import sys
from pathlib import Path
from typing import Dict, Iterable, Mapping, Optional, Sequence

from fmpy import read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.fmi1 import calloc, free
from fmpy.logging import addLoggerProxy

from .fmu_choice import process_fmu
from .unpack import unpack
from .pythonfmu_exit import finalize_at_exit
from .result import Result
from .stepped_run import SteppedRun
from .stepping import (COMPILED_REPORT_EVERY, REPORT_EVERY, STEPPINGS, CompiledStepper, PythonStepper, RunBuffers,
                       load_compiled_loop)
from ..roads import RoadSamples
from ..suspension import Suspension

__all__ = ["FmuError", "FmuSession", "INTEGER_OUTPUT_NAMES", "OUTPUT_NAMES", "Result", "SteppedRun"]

#: outputs recorded by default: every output of the FMU
OUTPUT_NAMES = (
    "body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
    "relative_velocity", "relative_acceleration", "inerter_force", "inertance", "inertance_command",
)
INTEGER_OUTPUT_NAMES = ("inertance_state", "valve_sliding", "switch_count")


class FmuError(RuntimeError):
    """The FMU refused a call: ``str(error)`` is ``"{where}: {reason}"``.

    ``where`` is the public function or method the user called (``FmuSession.run``, ``SteppedRun.advance``,
    ``run_many``, ...), ``reason`` the call that failed with what the FMU logged (its refusal names the
    value and what is allowed).  A caller that names the run in its own words (the command line, a
    :class:`~fosusp_fmu.studies.batch.TaskFailure`) quotes ``reason`` alone.
    """

    def __init__(self, where: str, reason: str):
        super().__init__(where, reason)   # both in args: the error pickles back from a worker process
        self.where, self.reason = where, reason

    def __str__(self) -> str:
        return f"{self.where}: {self.reason}"


def _dispatch_message(component, instance_name, status, category, message) -> None:
    """The process's one FMI logger: hands each message to the log of the instance's session, but for the debug
    messages (fmi2OK: the FMUs' transitions), which would only pad the refusals a session reports."""
    if status == 0:
        return
    text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
    name = instance_name.decode("utf-8", "replace") if isinstance(instance_name, bytes) else str(instance_name)
    log = _LOGS.get(name)
    if log is not None:
        log.append(text)
    else:  # an instance this module did not create: do not lose the message
        print(f"[{name}] {text}", file=sys.stderr)


# fmpy's native logger proxy (which formats the printf-style messages) keeps ONE target logger per
# process, so the callbacks are created once, never freed, and route by instance name.
_LOGS: Dict[str, list] = {}
_INSTANCE_NUMBERS = itertools.count(1)
CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = fmi2CallbackLoggerTYPE(_dispatch_message)
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(ctypes.byref(CALLBACKS))


def undeclared_functions(fmu: FMU2Slave, *names: str):
    """The functions ``names`` of ``fmu``'s shared library with no declared argument types (status as int)."""
    library = ctypes.CDLL(fmu.dll._name)   # the same loaded library; its function objects are its own
    return tuple(getattr(library, name) for name in names)


class FmuSession:
    """An extracted FMU with its shared library loaded once, ready for many runs in this process.

    Messages the FMU logs for this session's instances are collected in :attr:`log` (cleared at every
    instantiation) and quoted in the :class:`FmuError` raised when a call fails.  Instance names are
    unique in the process, so several sessions keep their messages apart.

    ``stepping`` chooses the loop of :meth:`run` (:mod:`fosusp_fmu.fmi.stepping`): ``"auto"`` (default)
    the compiled loop where ``fosusp build`` built it, else the Python loop; ``"compiled"`` the compiled
    loop or a RuntimeError saying how to build it; ``"python"`` the Python loop.  Both give the same bits.
    """

    def __init__(self, fmu_path: Optional[Path] = None, stepping: str = "auto"):
        if stepping not in STEPPINGS:
            raise ValueError(f"FmuSession: stepping = {stepping!r} is not allowed; allowed: "
                             f"{', '.join(map(repr, STEPPINGS))}")
        self.compiled_loop = load_compiled_loop() if stepping != "python" else None
        if stepping == "compiled" and self.compiled_loop is None:
            raise RuntimeError("FmuSession: stepping = 'compiled' needs the harness's compiled stepping loop, which is missing "
                               "or was built from other sources: run `fosusp build` (or build_scripts/build_fmu.py)")
        self.fmu_path = Path(fmu_path) if fmu_path is not None else process_fmu()
        self.model_description = read_model_description(str(self.fmu_path))
        self.unzip_dir = unpack(self.fmu_path)
        self.vr = {v.name: v.valueReference for v in self.model_description.modelVariables}
        self.types = {v.name: v.type for v in self.model_description.modelVariables}
        self.log: list[str] = []
        finalize_at_exit()   # pythonfmu's library would write into freed memory at process exit
        # holds the shared library open for the session's lifetime; instances get wrappers of their own,
        # and a freed instance's wrapper waits in _idle for the next one (see free)
        self._library = FMU2Slave(guid=self.model_description.guid, unzipDirectory=self.unzip_dir,
                                  modelIdentifier=self.model_description.coSimulation.modelIdentifier)
        self._idle: list[FMU2Slave] = []

    def close(self) -> None:
        """Delete the extracted folder.

        The shared library stays loaded: pythonfmu's library runs Python objects in this interpreter, and
        unloading it while any of them is alive crashes the process at garbage collection.
        """
        shutil.rmtree(self.unzip_dir, ignore_errors=True)

    def __enter__(self) -> "FmuSession":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- instances ---------------------------------------------------------------------------------
    def instantiate(self, parameters: Mapping[str, float], *, caller: str = "FmuSession.instantiate") -> FMU2Slave:
        """A new initialised instance with ``parameters`` (FMU variable name -> value) set.

        Raises KeyError for a name the FMU does not have and :class:`FmuError` with the FMU's logged message
        when it refuses the parameters; both name ``caller``, the method the user called.
        """
        unknown = sorted(set(parameters) - set(self.vr))
        if unknown:
            raise KeyError(f"{caller}: the FMU has no variable(s) {unknown}; known: {sorted(self.vr)}")
        self.log.clear()
        fmu = self.new_instance()
        try:
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            self.set(fmu, parameters)
            fmu.exitInitializationMode()
        except Exception as exc:
            # The FMU refuses through fmi2Fatal (pythonfmu's only error route outside doStep).  FMI forbids
            # any further call on the instance, fmi2FreeInstance included, and pythonfmu 0.7.0 corrupts
            # the interpreter if it is freed: the instance is abandoned.
            raise self.error(caller, exc) from None
        return fmu

    def new_instance(self, name: Optional[str] = None, logging: bool = True) -> FMU2Slave:
        """An instantiated, not yet initialised instance whose messages go to :attr:`log`.

        ``name`` must be unique in the process (default: a fresh ``fosuspN``); for hosts that drive the
        FMI calls themselves (tests of the FMU's state machine, for example).
        """
        name = name if name is not None else f"fosusp{next(_INSTANCE_NUMBERS)}"
        if self._idle:
            fmu = self._idle.pop()
            fmu.instanceName = name
        else:
            fmu = FMU2Slave(guid=self.model_description.guid, unzipDirectory=self.unzip_dir,
                            modelIdentifier=self.model_description.coSimulation.modelIdentifier, instanceName=name)
        _LOGS[name] = self.log
        fmu.instantiate(loggingOn=logging, callbacks=CALLBACKS)
        return fmu

    def free(self, fmu: FMU2Slave) -> None:
        """Free an instance (never one that returned fmi2Fatal).  The library stays loaded, and the wrapper,
        with the FMI functions it looked up (12 ms, a tenth of a 100 s run), serves the next instance."""
        fmu.fmi2FreeInstance(fmu.component)
        fmu.component = None
        _LOGS.pop(fmu.instanceName, None)
        self._idle.append(fmu)

    def _message(self, exc, since: int = 0) -> str:
        """``exc`` (an exception or a status text) with what the FMU logged (from message ``since`` on)."""
        # pythonfmu adds a generic "Fatal py exception encountered" line after the model's own message
        log = self.log[since:]
        own = [m for m in log if not m.startswith("Fatal py exception")]
        logged = "; ".join(own or log) or "no message logged"
        return f"{exc} -- FMU said: {logged}"

    def error(self, where: str, exc, since: int = 0) -> FmuError:
        """The :class:`FmuError` from ``where`` (the method the user called) for a refused call: ``exc`` (the
        call that failed) with the FMU's own message."""
        return FmuError(where, self._message(exc, since))

    def set(self, fmu: FMU2Slave, values: Mapping[str, float]) -> None:
        """Set variables by name (Real or Integer)."""
        for name, value in values.items():
            if self.types[name] == "Integer":
                fmu.setInteger([self.vr[name]], [int(value)])
            else:
                fmu.setReal([self.vr[name]], [float(value)])

    # --- runs --------------------------------------------------------------------------------------
    @property
    def report_every(self) -> int:
        """Steps between two calls of :meth:`after_steps`: :data:`COMPILED_REPORT_EVERY` with the compiled
        loop, :data:`REPORT_EVERY` with the Python loop."""
        return COMPILED_REPORT_EVERY if self.compiled_loop is not None else REPORT_EVERY

    def after_steps(self, time: float) -> None:
        """Called by :meth:`run` between two FMI calls every :attr:`report_every` steps and after the last,
        with the simulated time reached; sessions that show progress or stop on request override it."""

    def _stepper(self, fmu: FMU2Slave, buffers: RunBuffers):
        """The loop that runs ``fmu`` over ``buffers``: the compiled one if loaded, else the Python one."""
        if self.compiled_loop is not None:
            return CompiledStepper(self.compiled_loop, fmu.dll, fmu.component, buffers)
        return PythonStepper(undeclared_functions(fmu, "fmi2SetReal", "fmi2GetReal", "fmi2GetInteger", "fmi2DoStep"),
                             fmu.component, buffers)

    def check_outputs(self, outputs: Iterable[str], caller: str) -> tuple:
        """``outputs`` as a tuple, or a KeyError from ``caller`` listing the outputs the FMU has."""
        outputs = (outputs,) if isinstance(outputs, str) else tuple(outputs)
        known = OUTPUT_NAMES + INTEGER_OUTPUT_NAMES
        unknown = [o for o in outputs if o not in known]
        if unknown:
            raise KeyError(f"{caller}: the FMU has no output(s) {unknown}; its outputs are: {', '.join(known)}")
        return outputs

    def units_of(self, names: Sequence[str]) -> Dict[str, str]:
        """The unit of each variable in ``names`` as the FMU declares it ("" when dimensionless)."""
        variables = {v.name: v for v in self.model_description.modelVariables}
        units = {"time": "s"}
        for name in names:
            if name in variables:
                v = variables[name]
                unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""
                units[name] = "" if unit == "1" else unit
        return units

    def start(self, suspension: Suspension, road: RoadSamples, numerics: Optional[Mapping[str, float]] = None,
              outputs: Iterable[str] = OUTPUT_NAMES + INTEGER_OUTPUT_NAMES, *,
              caller: str = "FmuSession.start") -> SteppedRun:
        """A new instance with ``suspension``'s parameters and ``numerics``, at rest, to step over ``road``
        piece by piece and save, restore or serialise its state (:class:`~fosusp_fmu.fmi.stepped_run.SteppedRun`).

        Arguments as for :meth:`run`; close it (or use ``with``) when done.
        """
        return SteppedRun(self, suspension, road, numerics, outputs, caller)

    def run(self, suspension: Suspension, road: RoadSamples, numerics: Optional[Mapping[str, float]] = None,
            outputs: Iterable[str] = OUTPUT_NAMES + INTEGER_OUTPUT_NAMES, *, caller: str = "FmuSession.run") -> Result:
        """Simulate from rest over the grid of ``road`` (one communication step per grid step).

        ``road.value[k]`` is the road at ``t_k`` (set when the outputs there are read), ``road.midpoint[k]``
        the value held over ``[t_k, t_k+1]``.  ``numerics`` sets the FMU's numerics parameters
        (internal_step, fractional_memory, ...); ``outputs`` names the outputs to record (default: all).
        Refusals (a bad record or output name, the FMU's :class:`FmuError`) name ``caller``: this method, or
        the public function that runs it (:func:`~fosusp_fmu.studies.batch.run_many`).
        """
        with self.start(suspension, road, numerics, outputs, caller=caller) as run:
            return run.advance(caller=caller)
