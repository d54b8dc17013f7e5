"""The native glue against the FMI 2.0 text where it once deviated: debug logging and its categories,
fmi2Reset's logging flag, fmi2DeSerializeFMUstate's output argument, and the outputs in initialisation mode
(also of the pythonfmu FMU: the same logic lives in both glues).
"""
from __future__ import annotations

import ctypes

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from safoib_core.parameters import PARAMETERS

from test_call_sequences import Recorder

OK, ERROR = 0, 3
INITIALISED = "fmi2ExitInitializationMode: initialised at start time 0 s"   # the debug message (logAll)
DEFAULTS = {spec.name: spec.default for spec in PARAMETERS}


@pytest.fixture(scope="module")
def native():
    with FmuSession(ensure_native_fmu()) as s:
        yield s


def instance(session: FmuSession, logging: bool, name: str) -> FMU2Slave:
    recorder = Recorder()
    fmu = FMU2Slave(guid=session.model_description.guid, unzipDirectory=session.unzip_dir,
                    modelIdentifier=session.model_description.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(loggingOn=logging, callbacks=recorder.callbacks)
    fmu.recorder = recorder
    return fmu


def initialise(fmu) -> list:
    """Initialise; the texts of the messages it logged."""
    before = len(fmu.recorder.messages)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return [text for _, _, text in fmu.recorder.messages[before:]]


def test_instantiation_logs_nothing_without_logging(native):
    fmu = instance(native, False, "quiet")
    assert fmu.recorder.messages == []
    fmu.freeInstance()
    fmu = instance(native, True, "talkative")
    assert [c for _, c, t in fmu.recorder.messages if t.startswith("instantiated")] == ["logAll"]
    fmu.freeInstance()


@pytest.mark.parametrize("logging, categories, logged", [
    (True, [], True),                                   # every category
    (True, ["logAll"], True),
    (True, ["logStatusError"], False),                  # the debug messages are not of it
    (True, ["logEvents"], False),                       # standard, not declared: accepted, selects nothing
    (False, [], False),
    (False, ["logAll"], False),
])
def test_debug_logging_applies_its_categories(native, logging, categories, logged):
    fmu = instance(native, not logging, "categories")
    fmu.setDebugLogging(logging, categories)
    assert (INITIALISED in initialise(fmu)) == logged
    fmu.freeInstance()


def test_refusals_are_logged_whatever_the_categories(native):
    fmu = instance(native, True, "refusals")
    fmu.setDebugLogging(True, ["logAll"])
    with pytest.raises(FMICallException):
        fmu.doStep(0.0, 1e-3)
    assert fmu.recorder.messages[-1][:2] == (ERROR, "logStatusError")
    fmu.freeInstance()


def test_an_unknown_category_is_refused_naming_it_and_the_declared_ones(native):
    fmu = instance(native, True, "unknown_category")
    with pytest.raises(FMICallException) as info:
        fmu.setDebugLogging(True, ["logEverything"])
    assert info.value.status == ERROR
    assert fmu.recorder.messages[-1][2] == (
        "fmi2SetDebugLogging: unknown log category logEverything (this FMU declares logStatusWarning, "
        "logStatusDiscard, logStatusError, logStatusFatal, logAll; the other FMI 2.0 standard categories are "
        "accepted, nothing is logged under them)")
    fmu.freeInstance()


@pytest.mark.parametrize("at_instantiation", [False, True])
def test_reset_restores_the_logging_of_instantiation(native, at_instantiation):
    fmu = instance(native, at_instantiation, "reset_logging")
    fmu.setDebugLogging(not at_instantiation, [])
    assert (INITIALISED in initialise(fmu)) == (not at_instantiation)
    fmu.reset()
    assert (INITIALISED in initialise(fmu)) == at_instantiation
    fmu.freeInstance()


def test_deserialise_writes_the_state_without_reading_what_the_variable_held(native):
    """*FMUstate is an output: a master may pass an uninitialised variable (here a pointer that is no
    state); the call must neither read nor free it (a free of it aborted the process)."""
    fmu = instance(native, False, "deserialise")
    initialise(fmu)
    serialised = bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    library = ctypes.CDLL(fmu.dll._name)
    library.fmi2DeSerializeFMUstate.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t,
                                                 ctypes.POINTER(ctypes.c_void_p)]
    garbage = ctypes.c_void_p(0x5EED)
    assert library.fmi2DeSerializeFMUstate(fmu.component, serialised, len(serialised), ctypes.byref(garbage)) == OK
    assert garbage.value not in (None, 0x5EED)
    fmu.setFMUstate(garbage)
    fmu.doStep(0.0, 1e-3)
    fmu.freeFMUstate(garbage)
    fmu.freeInstance()


@pytest.mark.parametrize("kind", ["native", "pythonfmu"])
def test_outputs_in_initialisation_mode_come_from_the_parameters_set(kind, native, request):
    """m1 = 1000 kg and kt = 1e5 N/m set: the inertance at rest is lambda_max m1 (its default 0.1 times
    1000 kg, exact in binary: 100 kg), not that of the default m1 (32 kg)."""
    session = native if kind == "native" else request.getfixturevalue("session")
    fmu = instance(session, True, f"initial_outputs_{kind}")
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    vr = session.vr
    fmu.setReal([vr["m1"], vr["kt"]], [1000.0, 1e5])
    assert fmu.getReal([vr["inertance"]]) == [DEFAULTS["lambda_max"] * 1000.0] != [DEFAULTS["lambda_max"] * DEFAULTS["m1"]]
    fmu.exitInitializationMode()
    fmu.terminate()
    fmu.freeInstance()
