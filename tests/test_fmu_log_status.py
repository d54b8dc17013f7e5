"""The status and category each refusal is logged with, seen by an FMI logger callback through fmpy.

A call refused with fmi2Discard leaves the instance usable: its message has the status fmi2Discard
(category logStatusDiscard), as the native FMU logs it.  A call that ends in fmi2Error or fmi2Fatal logs an error (fmi2Error,
category logStatusError).  Both FMUs, the suspension and the road.
"""
from __future__ import annotations

import ctypes

import pytest
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Discard, fmi2Error)

from fosusp_fmu.fmi.session import FmuSession

FMI2_FATAL = 4


class RecordingHost:
    """Instances of an extracted FMU whose logger records (status, category, message) of every message."""

    def __init__(self, session: FmuSession):
        self.session = session
        self.messages: list = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._record)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def _record(self, component, instance_name, status, category, message):
        # no logger proxy: the message arrives as the FMU's printf format (plain text here)
        self.messages.append((status, (category or b"").decode(), message.decode()))

    def instance(self, name: str) -> FMU2Slave:
        description = self.session.model_description
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=self.session.unzip_dir,
                        modelIdentifier=description.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate(loggingOn=True, callbacks=self.callbacks)
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        return fmu

    def logged(self, text: str) -> list:
        """(status, category) of every message containing ``text``."""
        return [(status, category) for status, category, message in self.messages if text in message]


def status_of(call) -> int:
    """The FMI status a call returned (fmpy raises an exception carrying it for anything above fmi2Warning)."""
    try:
        call()
    except Exception as exc:  # fmpy's FMICallException
        return exc.status
    return 0


def test_a_discarded_step_of_the_suspension_is_logged_as_a_discard(session):
    host = RecordingHost(session)
    fmu = host.instance("discarded_step")
    fmu.exitInitializationMode()
    assert status_of(lambda: fmu.doStep(0.5, 1e-3)) == fmi2Discard
    assert host.logged("doStep at current time 0.5 s, but the FMU is at 0.0 s") == [(fmi2Discard, "logStatusDiscard")]
    fmu.doStep(0.0, 1e-3)   # the instance is still usable after a discarded step
    fmu.terminate()
    fmu.freeInstance()


def test_a_fatal_refusal_of_the_suspension_is_logged_as_an_error(session):
    host = RecordingHost(session)
    fmu = host.instance("fatal_refusal")
    fmu.exitInitializationMode()
    vr = session.vr["m1"]
    assert status_of(lambda: fmu.setReal([vr], [400.0])) == FMI2_FATAL
    assert host.logged("parameter m1 is fixed") == [(fmi2Error, "logStatusError")]
    # an instance that returned fmi2Fatal may not be called again, not even freed: abandoned


def test_a_discarded_step_of_the_road_is_logged_as_a_discard(road_session):
    host = RecordingHost(road_session)
    fmu = host.instance("road_discarded_step")
    fmu.exitInitializationMode()
    assert status_of(lambda: fmu.doStep(0.0, 2e-3)) == fmi2Discard
    assert host.logged("doStep with communication step 0.002 s") == [(fmi2Discard, "logStatusDiscard")]
    fmu.terminate()
    fmu.freeInstance()


def test_a_refused_road_parameter_is_logged_as_an_error(road_session):
    host = RecordingHost(road_session)
    fmu = host.instance("road_refused_parameter")
    fmu.setReal([road_session.vr["speed"]], [-1.0])
    assert status_of(fmu.exitInitializationMode) == FMI2_FATAL
    assert host.logged("parameter refused") == [(fmi2Error, "logStatusError")]
