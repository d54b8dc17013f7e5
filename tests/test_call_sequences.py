"""One table of FMI 2.0 call sequences, run against both FMUs: the refusals of the state machine and of bad
arguments, with the message, its category and the status each call must give.

Each row is a sequence of calls on a fresh instance (instantiated with loggingOn = true): every call before
the last must succeed, the last one must be refused.  Two tests read the table:

* the message: the refused call logs it first (before anything pythonfmu's wrapper adds), with a category,
  word for word the same in both FMUs (the pythonfmu FMU prefixes its instance name; stripped here);
* the status: the call's fmi2Status and the (status, category) of its message are the expected ones.

pythonfmu 0.7.0's C++ wrapper maps the return value of no Python method but ``do_step`` to a status (a
falsy one is fmi2Discard) and answers every Python exception with fmi2Fatal, its own message logged with a
NULL category; no method can make it return fmi2Error.  Where the FMI 2.0 answer is fmi2Error, the
pythonfmu FMU's status is therefore marked as that limit (``xfail(strict=True)`` with the reason): its
message is still the native one, logged as fmi2Error under logStatusError before the exception.
An instance that answered fmi2Fatal may not be called again, not even freed: it is abandoned.
"""
from __future__ import annotations

import math
import re
from typing import Callable, List, NamedTuple, Optional

import pytest
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from safoib_core.parameters import PARAMETERS, ParameterError, SuspensionParameters
from safoib_core.quarter_car import input_refusal

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
CATEGORY = {DISCARD: "logStatusDiscard", ERROR: "logStatusError"}

FATAL_NOT_ERROR = ("pythonfmu 0.7.0 answers every Python exception with fmi2Fatal and maps no return value of this "
                   "call to a status: fmi2Error is impossible (the refusal is logged as fmi2Error first)")
DISCARD_NOT_ERROR = ("pythonfmu 0.7.0's do_step can give only fmi2OK or fmi2Discard (or fmi2Fatal by an "
                     "exception): the out-of-order step is refused with fmi2Discard, the instance stays usable")

Step = Callable[[FMU2Slave, dict], object]


def setup(fmu, vr):
    fmu.setupExperiment(startTime=0.0)


def enter(fmu, vr):
    fmu.enterInitializationMode()


def exit_(fmu, vr):
    fmu.exitInitializationMode()


def terminate(fmu, vr):
    fmu.terminate()


def step(fmu, vr):
    fmu.doStep(0.0, 1e-3)


INIT: List[Step] = [setup, enter]
READY: List[Step] = INIT + [exit_]
DONE: List[Step] = READY + [terminate]


class Row(NamedTuple):
    name: str
    calls: List[Step]          # the last one is refused
    status: int                # what FMI 2.0 (and the native FMU) answers
    message: str               # the message it logs ({vr[name]} and {last} filled in)
    pythonfmu_limit: Optional[str] = None
    prefix: bool = False       # the message starts so (the core's rest of it is tested with the core)


def core_refusal(**values) -> str:
    """The model core's message refusing a parameter value or set (the glues prefix it with their own words)."""
    try:
        if len(values) == 1:
            (name, value), = values.items()
            next(spec for spec in PARAMETERS if spec.name == name).check(value)
        SuspensionParameters(**values)
    except ParameterError as exc:
        return str(exc)
    raise AssertionError(f"the core accepts {values}")


def state(function: str, mode: str) -> str:
    return f"{function} is not allowed in the state {mode} (FMI 2.0 co-simulation state machine)"


ROWS = [
    Row("exit without enter", [setup, exit_], ERROR, state("fmi2ExitInitializationMode", "instantiated"),
        FATAL_NOT_ERROR),
    Row("enter twice", INIT + [enter], ERROR, state("fmi2EnterInitializationMode", "initialisation mode"),
        FATAL_NOT_ERROR),
    Row("exit twice", READY + [exit_], ERROR, state("fmi2ExitInitializationMode", "stepping (initialised)"),
        FATAL_NOT_ERROR),
    Row("setupExperiment in initialisation mode", INIT + [setup], ERROR,
        state("fmi2SetupExperiment", "initialisation mode"), FATAL_NOT_ERROR),
    Row("setupExperiment after initialisation", READY + [setup], ERROR,
        state("fmi2SetupExperiment", "stepping (initialised)"), FATAL_NOT_ERROR),
    Row("terminate before initialisation", [setup, terminate], ERROR, state("fmi2Terminate", "instantiated"),
        FATAL_NOT_ERROR),
    Row("terminate twice", DONE + [terminate], ERROR, state("fmi2Terminate", "terminated"), FATAL_NOT_ERROR),
    Row("x0 set after terminate", DONE + [lambda f, vr: f.setReal([vr["x0"]], [0.01])], ERROR,
        state("fmi2SetReal", "terminated"), FATAL_NOT_ERROR),
    Row("getReal before initialisation mode", [lambda f, vr: f.getReal([vr["x1"]])], ERROR,
        state("fmi2GetReal", "instantiated"), FATAL_NOT_ERROR),
    Row("doStep before initialisation", [setup, step], ERROR, state("fmi2DoStep", "instantiated"), DISCARD_NOT_ERROR),
    Row("doStep in initialisation mode", INIT + [step], ERROR, state("fmi2DoStep", "initialisation mode"),
        DISCARD_NOT_ERROR),
    Row("doStep after terminate", DONE + [step], ERROR, state("fmi2DoStep", "terminated"), DISCARD_NOT_ERROR),
    Row("NaN start time", [lambda f, vr: f.setupExperiment(startTime=math.nan)], ERROR,
        "fmi2SetupExperiment: startTime = nan is not a finite number", FATAL_NOT_ERROR),
    Row("infinite start time", [lambda f, vr: f.setupExperiment(startTime=math.inf)], ERROR,
        "fmi2SetupExperiment: startTime = inf is not a finite number", FATAL_NOT_ERROR),
    Row("stop time before the start", [lambda f, vr: f.setupExperiment(startTime=1.0, stopTime=0.5)], ERROR,
        "fmi2SetupExperiment: stopTime = 0.5 is before startTime = 1", FATAL_NOT_ERROR),
    Row("setReal of an output", INIT + [lambda f, vr: f.setReal([vr["x1"]], [0.0])], ERROR,
        "fmi2SetReal: x1 is an output; only parameters and the input x0 can be set", FATAL_NOT_ERROR),
    Row("setInteger of an output", READY + [lambda f, vr: f.setInteger([vr["switch_count"]], [3])], ERROR,
        "fmi2SetInteger: switch_count is an output; only parameters and the input x0 can be set", FATAL_NOT_ERROR),
    Row("parameter out of range", INIT + [lambda f, vr: f.setReal([vr["mu"]], [2.5])], ERROR,
        "parameter refused: " + core_refusal(mu=2.5), FATAL_NOT_ERROR),
    Row("fixed parameter after initialisation", READY + [lambda f, vr: f.setReal([vr["mu"]], [1.5])], ERROR,
        "fmi2SetReal: parameter mu is fixed; it cannot be set after initialisation (attempted value 1.5)",
        FATAL_NOT_ERROR),
    Row("non-finite input", READY + [lambda f, vr: f.setReal([vr["x0"]], [math.inf])], ERROR,
        "fmi2SetReal refused: " + input_refusal(math.inf), FATAL_NOT_ERROR),
    Row("unknown value reference", READY + [lambda f, vr: f.getReal([999])], ERROR,
        "fmi2GetReal: value reference 999 is not a variable of this FMU (valid: 0..{last}, see modelDescription.xml)",
        FATAL_NOT_ERROR),
    Row("Integer read of a Real", INIT + [lambda f, vr: f.getInteger([vr["mu"]])], ERROR,
        "fmi2GetInteger: value reference {vr[mu]} (mu) is a Real, not an Integer", FATAL_NOT_ERROR),
    Row("Boolean read", INIT + [lambda f, vr: f.getBoolean([vr["m1"]])], ERROR,
        "fmi2GetBoolean: value reference {vr[m1]} (m1) is a Real, not a Boolean", FATAL_NOT_ERROR),
    Row("outputs of an invalid parameter set in initialisation mode",
        INIT + [lambda f, vr: f.setReal([vr["m1"], vr["kt"], vr["lambda_min"], vr["lambda_max"]], [1000, 1e5, 0.2, 0.1]),
                lambda f, vr: f.getReal([vr["wheel_dynamic_load"]])], ERROR,
        "fmi2GetReal: the outputs cannot be computed from the parameters set so far: "
        + core_refusal(m1=1000, kt=1e5, lambda_min=0.2, lambda_max=0.1), FATAL_NOT_ERROR),
    Row("doStep at another time", READY + [lambda f, vr: f.doStep(0.5, 1e-3)], DISCARD,
        "fmi2DoStep refused (the state is kept): doStep at current time 0.5 s, but the FMU is at 0.0 s", prefix=True),
    Row("negative step", READY + [lambda f, vr: f.doStep(0.0, -1e-3)], DISCARD,
        "fmi2DoStep refused (the state is kept): communication step size = -0.001 s is not allowed", prefix=True),
]


@pytest.fixture(scope="module")
def native_session():
    with FmuSession(ensure_native_fmu()) as s:
        yield s


class Recorder:
    """An FMI logger callback that records (status, category or None, message) of every message."""

    def __init__(self):
        self.messages: list = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._record)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def _record(self, component, instance_name, status, category, message):
        text = re.sub(r"^\[[^\]]*\] ", "", message.decode())   # the pythonfmu FMU's instance-name prefix
        self.messages.append((status, None if category is None else category.decode(), text))


ABANDONED = []   # instances that answered fmi2Fatal: FMI forbids every further call, fmi2FreeInstance included


def run(session: FmuSession, row: Row, name: str):
    """The row's calls on a fresh instance: (status of the last call, the messages it logged)."""
    recorder = Recorder()
    description = session.model_description
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=session.unzip_dir,
                    modelIdentifier=description.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(loggingOn=True, callbacks=recorder.callbacks)
    fmu.recorder = recorder   # kept alive with the instance
    for call in row.calls[:-1]:
        call(fmu, session.vr)
    before = len(recorder.messages)
    try:
        row.calls[-1](fmu, session.vr)
        status = OK
    except Exception as exc:  # fmpy's FMICallException, carrying the status
        status = exc.status
    messages = recorder.messages[before:]
    if status == FATAL:
        ABANDONED.append(fmu)
    else:
        fmu.freeInstance()
    return status, messages


def expected_message(session: FmuSession, row: Row) -> str:
    return row.message.format(vr=session.vr, last=len(session.vr) - 1)


def cases(with_limits: bool):
    for row in ROWS:
        for kind in ("native", "pythonfmu"):
            marks = ([pytest.mark.xfail(strict=True, reason=row.pythonfmu_limit)]
                     if with_limits and kind == "pythonfmu" and row.pythonfmu_limit else [])
            yield pytest.param(kind, row, id=f"{kind}-{row.name}", marks=marks)


def session_of(kind, request) -> FmuSession:
    return request.getfixturevalue("native_session" if kind == "native" else "session")


@pytest.mark.parametrize("kind, row", list(cases(with_limits=False)))
def test_the_refused_call_logs_its_message_first_with_a_category(kind, row, request):
    session = session_of(kind, request)
    status, messages = run(session, row, f"sequence_message_{kind}")
    assert status != OK, "the call was accepted"
    assert messages, "the refusal was not logged"
    _, category, text = messages[0]
    expected = expected_message(session, row)
    assert text.startswith(expected) if row.prefix else text == expected
    assert category in ("logStatusDiscard", "logStatusError"), messages


@pytest.mark.parametrize("kind, row", list(cases(with_limits=True)))
def test_the_refused_call_gives_the_status_of_fmi_2(kind, row, request):
    session = session_of(kind, request)
    status, messages = run(session, row, f"sequence_status_{kind}")
    assert status == row.status
    assert [(s, c) for s, c, _ in messages] == [(row.status, CATEGORY[row.status])]
