"""Misuse and bad input through fmpy: each is refused with a clear logged message and the host survives.

Covered here (tests/test_fmu_contract.py already covers bad parameters by example, NaN/inf road input,
zero, negative and too-short steps, setReal of a fixed parameter after initialisation and three
corrupted states; they are not repeated):

* FMI calls out of order: doStep before and during initialisation, setInteger of a fixed parameter
  after initialisation, a second exitInitializationMode, doStep after terminate;
* unknown and type-mismatched value references;
* more corrupted serialised states, including ones with a valid checksum but bad content;
* huge, infinite and NaN step sizes, a wrong current time, a finite input that overflows;
* the parameter space by property (hypothesis), at and beyond every limit of the parameter table;
* fmi2Reset followed by re-initialisation;
* log messages escaped for printf-style hosts (fmpy's logger proxy formats them with vsnprintf).

Two refusal routes exist in pythonfmu 0.7.0.  A falsy ``do_step`` is fmi2Discard: the instance keeps
working and the tests go on using it.  Every Python exception is fmi2Fatal: FMI then forbids every
further call on the instance, fmi2FreeInstance included (and pythonfmu 0.7.0 corrupts the interpreter
when such an instance is freed), so those instances are abandoned, never freed.

Problems found in the FMU are tests marked ``xfail(strict=True)`` with the reason; they pass (and so
fail the suite, being strict) once the FMU is fixed, at which point the mark is to be removed.
"""
from __future__ import annotations

import ctypes
import gc
import hashlib
import json
import math

import numpy as np
import pytest
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2ModelExchange)
from fmpy.fmi1 import calloc, free
from fmpy.logging import addLoggerProxy
from hypothesis import HealthCheck, assume, event, example, given, settings, strategies as st

from fosusp_fmu.fmu_runner import FmuError
from fosusp_fmu.suspension import Suspension
from safoib_core.parameters import PARAMETERS

REAL_OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
                "relative_velocity", "relative_acceleration", "inerter_force", "inertance")
STATE_HEADER = b"fosusp.SAFOIBSuspension state v1\n"   # the FMU's serialisation format (see safoib_fmu.py)
NASTY_NAME = "car%d%x%s%%#7"   # printf directives and FMI's '#' escape character in an instance name
SHOWN_NAME = NASTY_NAME.replace("#", "##")  # as fmpy shows it: formatted by vsnprintf, FMI's '#' escape kept


def road(t):
    return 0.01 * np.sin(2 * np.pi * 5.0 * np.asarray(t))


_KEEP_ALIVE = []


def route_fmpy_messages_to(log: list) -> fmi2CallbackFunctions:
    """FMI callbacks whose (printf-formatting) logger appends every message to ``log``.

    fmpy's logger proxy is process-wide: the C function formats the message with vsnprintf and calls
    the Python logger of the *last* ``addLoggerProxy`` call, whoever's instance logged; a session that
    is freed afterwards leaves it pointing at a freed callback (measured: the next message segfaults).
    So this points the proxy at a logger kept alive for the rest of the process, appending to ``log``.
    """
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(
        lambda component, instance, status, category, message: log.append(message.decode("utf-8", "replace")))
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(ctypes.byref(callbacks))
    _KEEP_ALIVE.append(callbacks)
    return callbacks


class Host:
    """A raw fmpy host: instances in any FMI state; messages (formatted as by a C host) in session.log."""

    def __init__(self, session):
        self.session = session
        self.md = session.model_description
        self.vr = session.vr
        self.log = session.log
        self.callbacks = route_fmpy_messages_to(session.log)

    def new(self, name="misuse", logging=True) -> FMU2Slave:
        """An instantiated (not initialised) instance."""
        fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.session.unzip_dir,
                        modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate(loggingOn=logging, callbacks=self.callbacks)
        return fmu

    def set(self, fmu, params):
        for name, value in params.items():
            if self.session.types[name] == "Integer":
                fmu.setInteger([self.vr[name]], [int(value)])
            else:
                fmu.setReal([self.vr[name]], [float(value)])

    def init(self, fmu, params=None, start=0.0):
        fmu.setupExperiment(startTime=start)
        fmu.enterInitializationMode()
        self.set(fmu, params or {})
        fmu.exitInitializationMode()
        return fmu

    def ready(self, params=None, name="misuse"):
        return self.init(self.new(name), params)

    def outputs(self, fmu):
        return fmu.getReal([self.vr[o] for o in REAL_OUTPUTS])

    def run(self, fmu, n, step=1e-3, t0=0.0):
        """n steps holding the road at the step midpoints; the outputs after every step."""
        rows = []
        for k in range(n):
            t = t0 + k * step
            fmu.setReal([self.vr["x0"]], [float(road(t + 0.5 * step))])
            fmu.doStep(t, step)
            rows.append(self.outputs(fmu))
        return np.array(rows)

    def free(self, fmu):
        fmu.terminate()
        self.session.free(fmu)

    def messages(self):
        """The messages logged since the last call (and forget them)."""
        text = list(self.log)
        self.log.clear()
        return text


@pytest.fixture(scope="module", autouse=True)
def host(session):
    """The raw host; autouse, so that every test here gets the FMU's messages in session.log."""
    return Host(session)


def expect_fatal(call, *args):
    """Run an FMI call that must return fmi2Fatal (the instance is then abandoned by the caller)."""
    with pytest.raises(Exception, match=r"status 4 \(fatal\)"):
        call(*args)


def expect_discard(call, *args):
    with pytest.raises(Exception, match=r"status 2 \(discard\)"):
        call(*args)


# --- FMI calls out of order ---------------------------------------------------------------------------

def test_do_step_before_initialisation_is_discarded_and_the_instance_carries_on(host):
    reference = host.ready()
    expected = host.run(reference, 100)
    host.free(reference)

    fmu = host.new()
    host.messages()
    expect_discard(fmu.doStep, 0.0, 1e-3)                     # instantiated
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    expect_discard(fmu.doStep, 0.0, 1e-3)                     # in initialisation mode
    log = host.messages()
    assert len(log) == 2 and all("doStep called before initialisation finished" in m for m in log), log
    fmu.exitInitializationMode()
    assert np.array_equal(host.run(fmu, 100), expected)       # the refused calls changed nothing
    host.free(fmu)


def test_fixed_integer_parameter_cannot_be_set_after_initialisation(host):
    """The Integer route (setInteger of control); the Real route is in test_fmu_contract.py."""
    fmu = host.ready()
    host.run(fmu, 5)
    host.messages()
    expect_fatal(fmu.setInteger, [host.vr["control"]], [0])
    log = host.messages()
    assert any("parameter control is fixed; it cannot be set after initialisation (attempted value 0)" in m
               for m in log), log
    # abandoned (fatal); the host goes on with a fresh instance
    fresh = host.ready()
    host.run(fresh, 5)
    host.free(fresh)


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: a second fmi2ExitInitializationMode (illegal outside initialisation mode) silently "
    "re-creates the model, resetting the state to the start time with no message; the next doStep is then "
    "discarded for a time mismatch. Fix: in exit_initialization_mode, if already initialised, log an error "
    "and raise (or keep the state and log a warning)."))
def test_a_second_exit_initialisation_mode_neither_resets_the_state_silently(host):
    fmu = host.ready()
    host.run(fmu, 50)
    before = host.outputs(fmu)
    host.messages()
    try:
        fmu.exitInitializationMode()
    except Exception:
        assert host.messages(), "refused without a message"
        return  # refused (fatal): abandoned
    log = host.messages()
    assert host.outputs(fmu) == before, "the state was reset"
    assert log, "accepted without a message"


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: doStep after fmi2Terminate (FMI allows only fmi2FreeInstance, fmi2Reset and gets there) "
    "is executed as a normal step. Fix: terminate() sets a flag; do_step then logs 'doStep after "
    "fmi2Terminate' and returns False (fmi2Discard)."))
def test_do_step_after_terminate_is_refused_with_a_message(host):
    fmu = host.ready()
    host.run(fmu, 10)
    fmu.terminate()
    host.messages()
    try:
        expect_discard(fmu.doStep, 10e-3, 1e-3)
        assert any("terminate" in m.lower() for m in host.messages())
    finally:
        host.session.free(fmu)


# --- value references ---------------------------------------------------------------------------------

UNKNOWN_VR = 999


@pytest.mark.parametrize("call", ["getReal", "setReal", "getInteger", "setInteger"])
def test_unknown_value_reference_is_refused_as_fatal_and_the_host_survives(host, call):
    fmu = host.ready(name=f"unknown_{call}")
    host.messages()
    args = ([UNKNOWN_VR],) if call.startswith("get") else ([UNKNOWN_VR], [1])
    expect_fatal(getattr(fmu, call), *args)
    assert host.messages(), "nothing logged"
    del fmu  # abandoned, never freed
    gc.collect()
    fresh = host.ready()
    host.run(fresh, 5)
    host.free(fresh)


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: an unknown value reference is logged only as pythonfmu's 'Fatal py exception "
    "encountered: [getReal] PyObject_CallMethod\\n(999,)' (a bare KeyError), which names neither the "
    "problem nor the valid range. Fix: override get_real/get_integer/get_boolean/get_string and the "
    "set_* methods in SAFOIBSuspension to check every value reference first and log (escaped) "
    "'value reference 999 is not a variable of this FMU (valid: 0..27)' before raising; it stays "
    "fmi2Fatal (pythonfmu 0.7.0 has no fmi2Error route from Python)."))
def test_unknown_value_reference_message_names_it(host):
    fmu = host.ready(name="unknown_message")
    host.messages()
    expect_fatal(fmu.getReal, [UNKNOWN_VR])
    log = " ".join(host.messages())
    assert f"value reference {UNKNOWN_VR}" in log and "not a variable" in log, log


@pytest.mark.parametrize("call, name, value, words", [
    ("setReal", "control", 1.0, "valueReference={vr} is not of type Real"),
    ("getInteger", "x1", None, "valueReference={vr} is not of type Integer"),
    ("getBoolean", "m1", None, "valueReference={vr} is not of type Boolean"),
])
def test_value_reference_of_the_wrong_type_is_fatal_with_a_message(host, call, name, value, words):
    """pythonfmu's own message (a TypeError naming the value reference and the type) is clear enough."""
    fmu = host.new(name=f"type_{call}")
    host.messages()
    vr = host.vr[name]
    expect_fatal(getattr(fmu, call), *(([vr],) if value is None else ([vr], [value])))
    assert any(words.format(vr=vr) in m for m in host.messages())  # abandoned


# --- corrupted serialised state -------------------------------------------------------------------------

def _blob(host):
    fmu = host.ready(Suspension(mu=1.6, lambda_max=0.2, lambda_min=0.05).as_dict())
    host.run(fmu, 20)
    blob = bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    host.free(fmu)
    return blob


def _seal(payload: bytes) -> bytes:
    """A serialised state with a valid checksum around ``payload`` (what a buggy writer could produce)."""
    return STATE_HEADER + hashlib.sha256(payload).hexdigest().encode("ascii") + b"\n" + payload


def _edit(blob: bytes, change) -> bytes:
    payload = blob[len(STATE_HEADER):].partition(b"\n")[2]
    state = json.loads(payload)
    change(state)
    return _seal(json.dumps(state).encode("utf-8"))


def _set(d, *path_value):
    *path, key, value = path_value
    for p in path:
        d = d[p]
    d[key] = value


CORRUPTIONS = {
    # damaged buffers: the header and checksum catch them
    "empty": lambda b: b"",
    "header only": lambda b: STATE_HEADER,
    "one bit flipped mid-payload": lambda b: b[:len(b) // 2] + bytes([b[len(b) // 2] ^ 1]) + b[len(b) // 2 + 1:],
    "truncated by one byte": lambda b: b[:-1],
    "pythonfmu's default JSON state": lambda b: json.dumps({"m1": 320.0, "x0": 0.0}).encode(),
    # valid checksum, bad content
    "memory of the wrong size": lambda b: _edit(b, lambda s: s["car"]["memory"].__setitem__(
        "u", s["car"]["memory"]["u"][:-1])),
    "NaN displacement": lambda b: _edit(b, lambda s: _set(s, "car", "x1", float("nan"))),
    "invalid valve mode": lambda b: _edit(b, lambda s: _set(s, "car", "mode", 7)),
    "missing velocity": lambda b: _edit(b, lambda s: s["car"].pop("v1")),
    "refused parameter inside": lambda b: _edit(b, lambda s: _set(s, "parameters", "mu", 2.5)),
    "memory of another order (mu = 2)": lambda b: _edit(b, lambda s: _set(s, "parameters", "mu", 2.0)),
    "input is a string": lambda b: _edit(b, lambda s: _set(s, "x0", "abc")),
    "unknown parameter": lambda b: _edit(b, lambda s: _set(s, "parameters", "zz", 1.0)),
    "JSON list": lambda b: _seal(b"[1, 2, 3]"),
}
CHECKSUMMED_BUT_ACCEPTED = {
    "NaN in the fractional memory": (lambda b: _edit(b, lambda s: s["car"]["memory"]["u"].__setitem__(0, float("nan"))),
                                     "the fast memory's history vector is not checked for finite values "
                                     "(FastMemory/ExactMemory._set_arrays); the FMU then steps into NaN outputs. "
                                     "Fix: refuse non-finite arrays in _set_arrays"),
    "negative step count": (lambda b: _edit(b, lambda s: _set(s, "car", "memory", "steps", -5)),
                            "CaputoMemory.set_state accepts steps < 0. Fix: refuse steps < 0 (and f_last, "
                            "secant_last, dt_last non-finite, dt_last < 0)"),
    "not JSON": (lambda b: _seal(b"{not json"),
                 "_fmu_state_from_bytes lets json.loads raise, so the host sees only pythonfmu's 'Fatal py "
                 "exception ... JSONDecodeError' and not the FMU's 'FMU state refused' message. Fix: catch "
                 "ValueError (JSONDecodeError, UnicodeDecodeError) there and return {'invalid': reason}"),
    "not UTF-8": (lambda b: _seal(b"\xff\xfe"), "as for 'not JSON' (UnicodeDecodeError)"),
}


def _try_restore(host, blob):
    """Deserialise and set ``blob`` on a fresh instance; True if refused (fatal) with the FMU's message."""
    fmu = host.ready(name="restore")
    host.run(fmu, 3)
    host.messages()
    try:
        fmu.setFMUstate(fmu.deSerializeFMUstate(blob))
    except Exception as exc:
        assert "status 4 (fatal)" in str(exc), exc
        log = host.messages()
        assert any("FMU state refused: it is corrupted or not a state of this model" in m for m in log), log
        return True  # abandoned
    host.run(fmu, 3, t0=float(json.loads(blob.partition(b"\n")[2].partition(b"\n")[2])["car"]["time"]))
    host.free(fmu)
    return False


@pytest.mark.parametrize("corruption", sorted(CORRUPTIONS))
def test_corrupted_state_is_refused_with_a_message(host, corruption):
    assert _try_restore(host, CORRUPTIONS[corruption](_blob(host)))


@pytest.mark.parametrize("corruption", [pytest.param(name, marks=pytest.mark.xfail(strict=True, reason="FMU problem: " + why))
                                        for name, (_, why) in sorted(CHECKSUMMED_BUT_ACCEPTED.items())])
def test_checksummed_state_with_bad_content_is_refused_with_a_message(host, corruption):
    assert _try_restore(host, CHECKSUMMED_BUT_ACCEPTED[corruption][0](_blob(host)))


# --- step sizes, current time and inputs ---------------------------------------------------------------

@pytest.mark.parametrize("current, step, words", [
    (None, 1e4, "it would take 20000000 internal steps (more than 1e7 per call)"),
    (None, math.inf, "communication step size = inf s is not allowed; it must be finite and > 0"),
    (None, math.nan, "communication step size = nan s is not allowed; it must be finite and > 0"),
    (None, -math.inf, "communication step size = -inf s is not allowed"),
    (0.5, 1e-3, "doStep at current time 0.5 s, but the FMU is at 0.02"),
    pytest.param(math.nan, 1e-3, "doStep at current time nan s", marks=pytest.mark.xfail(strict=True, reason=(
        "FMU problem: doStep(currentCommunicationPoint = NaN) is executed as a normal step: the time check "
        "abs(current_time - car.time) > tol is False for NaN. Fix: refuse 'not math.isfinite(current_time)' "
        "(or write the check as 'not abs(...) <= tol')."))),
])
def test_bad_step_or_current_time_is_discarded_and_the_state_kept(host, current, step, words):
    """The step refusals not in the contract test; each leaves the state as it was and the run carries on."""
    reference = host.ready()
    expected = host.run(reference, 40)
    host.free(reference)

    fmu = host.ready()
    first = host.run(fmu, 20)
    host.messages()
    expect_discard(fmu.doStep, 20e-3 if current is None else current, step)
    log = host.messages()
    assert any(words in m for m in log), log
    assert np.array_equal(np.vstack([first, host.run(fmu, 20, t0=20e-3)]), expected)
    host.free(fmu)


def test_negative_infinite_input_is_discarded(host):
    fmu = host.ready()
    host.run(fmu, 5)
    state = [host.vr[n] for n in ("x1", "x2", "v1", "v2")]
    before = fmu.getReal(state)
    host.messages()
    fmu.setReal([host.vr["x0"]], [-math.inf])
    expect_discard(fmu.doStep, 5e-3, 1e-3)
    assert any("road input x0 = -inf is not allowed; it must be a finite number [m]" in m for m in host.messages())
    assert fmu.getReal(state) == before
    host.free(fmu)


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: a finite but huge road input (x0 = 1e308 m) is accepted; kt (x2 - x0) overflows and the "
    "state becomes NaN while doStep returns fmi2OK. Fix: after advancing, check the new state is finite; if "
    "not, restore the previous state, log 'the state became non-finite (x0 = ..., parameters ...)' and return "
    "False (fmi2Discard); optionally bound |x0| (e.g. 1e3 m)."))
def test_overflowing_input_is_refused_or_stays_finite(host):
    fmu = host.ready()
    host.run(fmu, 5)
    host.messages()
    fmu.setReal([host.vr["x0"]], [1e308])
    try:
        fmu.doStep(5e-3, 1e-3)
    except Exception as exc:  # refused: a discard with a message is the fix we ask for
        assert "discard" in str(exc) and any("x0" in m for m in host.messages())
    else:
        assert all(math.isfinite(v) for v in fmu.getReal([host.vr[n] for n in ("x1", "x2", "v1", "v2")]))
    finally:
        host.free(fmu)


# --- the parameter space, by property -------------------------------------------------------------------

NEXT = math.nextafter
INF = math.inf
#: Magnitudes drawn for the parameters the table leaves unbounded (above, or at 0): a band around the
#: physical quarter car.  Far beyond it the FMU accepts values it cannot integrate (see
#: test_extreme_accepted_magnitudes_run_finite); that is kept out of this property and tested there.
BAND = {"m1": (1.0, 1e4), "m2": (0.1, 1e3), "k1": (1.0, 1e7), "kt": (1e2, 1e8), "c": (1.0, 1e5)}
#: mu is drawn no closer to 1 than this (closer, the fast memory's kernel build can fail; see
#: test_mu_just_above_one_is_refused_or_runs)
MU_FLOOR = 1.0 + 1e-6
#: "just inside the lower limit" where the next double above it is outside the property's space
#: (m1 or m2 = 5e-324 kg overflow the integrator)
JUST_INSIDE = {"mu": MU_FLOOR, "m1": BAND["m1"][0], "m2": BAND["m2"][0]}


def _allowed(spec, v) -> bool:
    """The oracle for one parameter: the table's own range (open or closed ends) or choices."""
    if spec.choices is not None:
        return v in spec.choices
    if not math.isfinite(v):
        return False
    if spec.low is not None and not (v > spec.low if spec.low_open else v >= spec.low):
        return False
    return spec.high is None or (v < spec.high if spec.high_open else v <= spec.high)


def _mix(invalid, valid_edge, inside):
    """One value in ten outside the range, two at or just inside a limit, seven inside (so that about a
    quarter of the 13-parameter sets is allowed and runs, the rest refused for one reason or several)."""
    return st.integers(0, 9).flatmap(lambda i: invalid if i == 0 else valid_edge if i <= 2 else inside)


def _real_values(spec):
    """Values of one Real parameter: at, just inside, just beyond and far beyond each limit; non-finite; inside."""
    edge = [math.nan, INF, -INF, -1e308, -0.0]
    lo, hi = spec.low, spec.high
    if lo is not None:
        edge += [lo, NEXT(lo, -INF), lo - 1.0 - abs(lo), JUST_INSIDE.get(spec.name, NEXT(lo, INF))]
    if hi is not None:
        edge += [hi, NEXT(hi, -INF), NEXT(hi, INF), 10.0 * hi + 1.0, 1e308]
    if spec.name in BAND:
        a, b = BAND[spec.name]
    elif spec.name == "mu":
        a, b = MU_FLOOR, hi
    else:
        a, b = lo, hi
    if a > 0 and b / a > 100:
        inside = st.floats(math.log10(a), math.log10(b)).map(lambda e: 10.0 ** e)
    else:
        inside = st.floats(a, b)
    valid = [v for v in edge if _allowed(spec, v)]
    invalid = [v for v in edge if not _allowed(spec, v)]
    return _mix(st.sampled_from(invalid), st.sampled_from(valid) if valid else inside, inside)


def _integer_values(spec):
    invalid = sorted({-1, 2, 3, -2 ** 31, 2 ** 31 - 1} - set(spec.choices))
    valid = st.sampled_from(sorted(spec.choices))
    return _mix(st.sampled_from(invalid), valid, valid)


@st.composite
def parameter_sets(draw):
    values = {}
    for spec in PARAMETERS:
        if spec.name == "lambda_min":
            continue
        values[spec.name] = draw(_integer_values(spec) if spec.choices is not None else _real_values(spec))
    lam = values["lambda_max"]
    lmin_spec = next(s for s in PARAMETERS if s.name == "lambda_min")
    options = [_real_values(lmin_spec)]
    if math.isfinite(lam):
        options += [st.just(lam), st.just(NEXT(lam, INF)), st.floats(0.0, 1.0).map(lambda u: u * lam)]
    values["lambda_min"] = draw(st.one_of(*options))
    return values


def refused_parameters(values):
    """The oracle: parameters the table's own ranges (and lambda_min <= lambda_max) refuse."""
    bad = [spec.name for spec in PARAMETERS if not _allowed(spec, values[spec.name])]
    if not bad and values["lambda_min"] > values["lambda_max"]:
        bad.append("lambda_min")
    return bad


def fastest_mode(values):
    """An upper bound of the undamped natural frequencies [rad/s] (trace of M^-1 K, inerter left out)."""
    return math.sqrt(values["k1"] / values["m1"] + (values["k1"] + values["kt"]) / values["m2"])


N_PROPERTY_STEPS = 50


@settings(max_examples=40, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(values=parameter_sets())
@example(values={**Suspension().as_dict(), "internal_step": 5e-4, "fractional_memory": 0,
                 "memory_tolerance": 1e-10, "memory_horizon": 3600.0, "mu": 2.0, "lambda_min": 0.1})
@example(values={**Suspension().as_dict(), "internal_step": 1e-6, "fractional_memory": 1,
                 "memory_tolerance": 1e-14, "memory_horizon": 1e7, "mu": MU_FLOOR, "k1": 0.0, "c": 0.0})
@example(values={**Suspension().as_dict(), "internal_step": 0.01, "fractional_memory": 0,
                 "memory_tolerance": 1e-3, "memory_horizon": 1.0, "mu": NEXT(2.0, 0.0), "lambda_max": 10.0,
                 "lambda_min": NEXT(10.0, INF)})
def test_every_parameter_set_is_refused_with_a_message_or_runs_finite(session, values):
    """Refused sets name a refused parameter with its value; accepted sets run 50 steps with finite outputs.

    Accepted sets run 50 communication steps of min(1 ms, 20 internal steps), the road a 1 cm, 5 Hz
    sine held at the step midpoints: every output must be finite and the displacements under 1 m (a
    passive car moved 50 ms by a 1 cm road cannot go further; the unstable cases reach 1e26 m).
    Outside the property (tested separately, xfail): magnitudes far beyond BAND, mu closer to 1 than
    MU_FLOOR, and AVS sets whose fastest mode the internal step does not resolve (omega h > 1), for
    which the switching scheme is unstable.
    """
    bad = refused_parameters(values)
    if not bad and values["control"] == 1:
        assume(fastest_mode(values) * values["internal_step"] <= 1.0)
    event("refused" if bad else "accepted")
    try:
        fmu = session.instantiate(values)
    except FmuError as exc:
        message = str(exc)
        assert bad, f"an allowed parameter set was refused: {values}\n{message}"
        assert any(f"{n} = {values[n]!r}" in message for n in bad), \
            f"the message names none of the refused parameters {bad} with its value:\n{message}"
        assert "allowed:" in message, message
        return
    assert not bad, f"refused parameters {bad} were accepted: {values}"
    try:
        step = min(1e-3, 20 * values["internal_step"])
        x0 = session.vr["x0"]
        outs = [session.vr[o] for o in REAL_OUTPUTS]
        for k in range(N_PROPERTY_STEPS):
            fmu.setReal([x0], [float(road((k + 0.5) * step))])
            fmu.doStep(k * step, step)
            row = fmu.getReal(outs)
            assert all(math.isfinite(v) for v in row), (values, k, dict(zip(REAL_OUTPUTS, row)))
            assert abs(row[3]) < 1.0 and abs(row[4]) < 1.0, (values, k, dict(zip(REAL_OUTPUTS, row)))
    finally:
        fmu.terminate()
        session.free(fmu)


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: mu just above 1 passes the table's 1 < mu, then SoeKernel.build fails with 'math domain "
    "error' (gammainccinv(mu - 1, memory_tolerance/3) underflows to 0 and its log is taken: measured for "
    "mu - 1 <= 1e-7 at memory_tolerance 1e-3, <= 1e-12 at 1e-6, <= 1e-14 at the default 1e-10, and at "
    "mu = nextafter(1, 2) always); the host gets only pythonfmu's 'Fatal py exception ... math domain error', "
    "which does not name mu. Fix: give mu a usable lower bound in the table (e.g. mu >= 1 + 1e-6: below "
    "about 1e-7 the kernel also misses memory_tolerance, measured 8e-8 at mu - 1 = 1e-12), and in "
    "exit_initialization_mode report any exception from building the model as 'parameter refused'."))
@pytest.mark.parametrize("mu, tolerance", [(NEXT(1.0, 2.0), 1e-10), (1.0 + 1e-14, 1e-10), (1.0 + 1e-9, 1e-3)])
def test_mu_just_above_one_is_refused_or_runs(session, mu, tolerance):
    try:
        fmu = session.instantiate({**Suspension().as_dict(), "mu": mu, "memory_tolerance": tolerance})
    except FmuError as exc:
        assert f"mu = {mu!r}" in str(exc), str(exc)
        return
    x0 = session.vr["x0"]
    for k in range(20):
        fmu.setReal([x0], [0.01])
        fmu.doStep(k * 1e-3, 1e-3)
    assert all(math.isfinite(v) for v in fmu.getReal([session.vr[o] for o in REAL_OUTPUTS]))
    fmu.terminate()
    session.free(fmu)


EXTREMES = [{"m1": 1e300}, {"m1": 1e-300}, {"m2": 1e-300}, {"k1": 1e300}, {"kt": 1e300}, {"c": 1e300},
            {"c": 1e14}, {"m2": 1e-20}]


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: the table bounds m1, m2, k1, kt and c on one side only, and the FMU accepts magnitudes it "
    "cannot integrate: within 50 steps the state overflows to inf/NaN or explodes (c = 1e14: x2 ~ 1e7 m, "
    "NaN by 1 s, passive too; m2 = 1e-20: 1e226 m) while doStep keeps returning fmi2OK. "
    "Fix: physical bounds in the parameter table (e.g. 1e-3 <= m1, m2 <= 1e6 kg; k1, kt <= 1e9 N/m; "
    "c <= 1e7 N.s/m, with the stiffness resolution check below) and a finite-state check after every step "
    "(restore, log, fmi2Discard)."))
@pytest.mark.parametrize("change", EXTREMES, ids=[f"{k}={v:g}" for d in EXTREMES for k, v in d.items()])
def test_extreme_accepted_magnitudes_run_finite(session, change):
    """Either refused at initialisation naming the value, or 50 steps with finite outputs and displacements
    under 1 m as in the property test (a discarded step with the FMU's own message is an acceptable answer
    too; a fatal doStep is not)."""
    (name, value), = change.items()
    try:
        fmu = session.instantiate({**Suspension().as_dict(), **change})
    except FmuError as exc:
        assert f"{name} = {value!r}" in str(exc), str(exc)
        return
    x0 = session.vr["x0"]
    session.log.clear()
    for k in range(50):
        fmu.setReal([x0], [float(road((k + 0.5) * 1e-3))])
        try:
            fmu.doStep(k * 1e-3, 1e-3)
        except Exception as exc:
            if "discard" not in str(exc):  # fatal (e.g. an OverflowError in the model): abandoned
                pytest.fail(f"doStep {k} failed: {exc}; logged: {session.log}")
            assert any(not m.startswith("Fatal py exception") for m in session.log), session.log
            break
        row = fmu.getReal([session.vr[o] for o in REAL_OUTPUTS])
        if not (all(math.isfinite(v) for v in row) and abs(row[3]) < 1.0 and abs(row[4]) < 1.0):
            fmu.terminate()
            session.free(fmu)
            pytest.fail(f"non-finite or exploding outputs after step {k} with fmi2OK: {dict(zip(REAL_OUTPUTS, row))}")
    fmu.terminate()
    session.free(fmu)


def _peak_energy_ratio(session, params, duration=1.0, step=1e-3):
    """Largest mechanical energy over a run with the road held at 1 cm, relative to its initial value.

    From rest with x0 = 1 cm held, the car starts with E0 = kt x0^2 / 2 in the tyre and is autonomous and
    passive (mu = 2: the inerter stores b vr^2 / 2 and AVS only removes energy), so E never exceeds E0
    in exact arithmetic; the trapezoidal rule keeps this to rounding for a linear system.
    """
    fmu = session.instantiate(params)
    p = {**Suspension().as_dict(), **params}
    names = ("x1", "x2", "v1", "v2", "inertance")
    refs = [session.vr[n] for n in names]
    x0 = 0.01
    e0 = 0.5 * p["kt"] * x0 ** 2
    peak = 0.0
    try:
        for k in range(int(round(duration / step))):
            fmu.setReal([session.vr["x0"]], [x0])
            fmu.doStep(k * step, step)
            x1, x2, v1, v2, b = fmu.getReal(refs)
            e = 0.5 * (p["m1"] * v1 ** 2 + p["m2"] * v2 ** 2 + p["k1"] * (x1 - x2) ** 2 + p["kt"] * (x2 - x0) ** 2
                       + b * (v1 - v2) ** 2)
            peak = max(peak, e / e0) if math.isfinite(e) else math.inf
    finally:
        fmu.terminate()
        session.free(fmu)
    return peak


STIFF = {"k1": 1e10, "mu": 2.0}   # omega_max * internal_step = 7.9 at the default internal_step 5e-4 s


@pytest.mark.parametrize("params", [
    pytest.param({"mu": 2.0}, id="default-stiffness-avs"),
    pytest.param({**STIFF, "control": 0}, id="stiff-passive"),
    pytest.param({**STIFF, "internal_step": 5e-5}, id="stiff-avs-resolved"),
])
def test_passive_energy_bound_holds(session, params):
    """Energy never grows beyond its start (1e-9 relative for rounding) when the scheme resolves the modes."""
    assert _peak_energy_ratio(session, params) <= 1.0 + 1e-9


@pytest.mark.xfail(strict=True, reason=(
    "FMU problem: under AVS with a stiff accepted parameter set (k1 = 1e10 N/m, omega_max * internal_step "
    "= 7.9) the fixed-step switching scheme injects energy and the run explodes (measured: energy 1e65 x "
    "its initial value within 1 s, x1 ~ 1e26 m) with fmi2OK; passive (trapezoidal, A-stable) stays bounded, "
    "and so does AVS with internal_step 5e-5 s. Measured threshold omega h ~ 2 (k1 = 1e9 N/m explodes). "
    "Fix: refuse at exitInitializationMode, with a message naming internal_step and the largest allowed "
    "value, control = 1 sets with sqrt(k1/m1 + (k1+kt)/m2) * internal_step > 1 (or cut the substep "
    "automatically)."))
def test_stiff_avs_run_is_refused_or_keeps_the_energy_bound(session):
    try:
        ratio = _peak_energy_ratio(session, STIFF)
    except FmuError as exc:
        assert "internal_step" in str(exc), str(exc)
        return
    assert ratio <= 1.0 + 1e-9


# --- reset -------------------------------------------------------------------------------------------------

PARAMS_A = Suspension(mu=1.6, lambda_max=0.2, lambda_min=0.05).as_dict()
PARAMS_B = {**Suspension(mu=2.0, c=900.0).as_dict(), "fractional_memory": 1}


def test_reset_then_reinitialisation_reproduces_the_first_run(host):
    """pythonfmu 0.7.0 implements fmi2Reset by constructing a new instance of the slave class (measured,
    and so in its PySlaveInstance::Reset): the run after reset and re-initialisation is bit-identical."""
    fmu = host.ready(PARAMS_A)
    first = host.run(fmu, 300)
    fmu.reset()
    host.init(fmu, PARAMS_A)
    again = host.run(fmu, 300)
    assert np.array_equal(first, again)
    host.free(fmu)


def test_reset_restores_start_values_and_logging_goes_on(host):
    """After fmi2Reset the instance is as after fmi2Instantiate: start values back (a run without setting
    parameters is the default run), and messages still reach the host under the same instance name."""
    default = host.ready()
    expected = host.run(default, 200)
    host.free(default)

    fmu = host.ready(PARAMS_B, name=NASTY_NAME)
    host.run(fmu, 50)
    fmu.setReal([host.vr["x0"]], [math.nan])
    expect_discard(fmu.doStep, 50e-3, 1e-3)            # reset also from after a refused step
    fmu.reset()
    assert fmu.getReal([host.vr["mu"], host.vr["c"], host.vr["x1"]]) == [1.7, 1500.0, 0.0]
    assert fmu.getInteger([host.vr["fractional_memory"]]) == [0]
    host.init(fmu)
    assert np.array_equal(host.run(fmu, 200), expected)
    host.messages()
    expect_discard(fmu.doStep, 0.0, 1e-3)              # time mismatch, logged by the new Python object
    log = host.messages()
    assert any(m.startswith(f"[{SHOWN_NAME}] doStep at current time 0.0 s") for m in log), log
    host.free(fmu)


# --- log messages for printf-style hosts -------------------------------------------------------------------

def _discard_paths(host, fmu):
    fmu.setReal([host.vr["x0"]], [math.nan])
    expect_discard(fmu.doStep, 0.0, 1e-3)
    fmu.setReal([host.vr["x0"]], [0.0])
    expect_discard(fmu.doStep, 0.0, 1e9)
    expect_discard(fmu.doStep, 3.0, 1e-3)


def test_log_messages_are_escaped_for_printf_hosts(host):
    """Every message the FMU writes itself reaches a printf-formatting logger with the instance name intact.

    fmpy's logger proxy formats the message with vsnprintf (as a C host does), so an unescaped '%d' would
    come out as a number.  '#' comes out doubled: FMI 2.0 makes '#' an escape character ('##' is one
    '#'), which the C host of tests/test_c_host.py reads back, and fmpy leaves as is.
    """
    shown = f"[{SHOWN_NAME}]"
    fmu = host.new(name=NASTY_NAME)
    host.messages()
    expect_discard(fmu.doStep, 0.0, 1e-3)                            # before initialisation
    host.init(fmu)
    _discard_paths(host, fmu)                                        # input, huge step, time mismatch
    expect_fatal(fmu.setReal, [host.vr["mu"]], [1.5])                # fixed parameter (fatal: abandoned)
    refused = host.new(name=NASTY_NAME)
    refused.setupExperiment(startTime=0.0)
    refused.enterInitializationMode()
    refused.setReal([host.vr["mu"]], [2.5])
    expect_fatal(refused.exitInitializationMode)                    # refused parameter (abandoned)
    state = host.new(name=NASTY_NAME)
    expect_fatal(state.setFMUstate, state.deSerializeFMUstate(b"garbage"))   # refused state (abandoned)
    ours = [m for m in host.messages() if not m.startswith("Fatal py exception")]
    assert len(ours) == 7, ours
    for message in ours:
        assert message.startswith(shown + " "), message


# --- pythonfmu's own limits (not fixable in fmu_src; documented here) ----------------------------------------

@pytest.mark.xfail(strict=True, reason=(
    "pythonfmu 0.7.0 limitation: fmi2Instantiate ignores the GUID and the fmuType (it instantiates a "
    "co-simulation-only FMU as ModelExchange and with a wrong GUID, without a message). The slave class "
    "is not given either, so the FMU's Python code cannot check; needs a pythonfmu change."))
@pytest.mark.parametrize("what", ["wrong GUID", "ModelExchange"])
def test_instantiate_refuses_a_wrong_guid_or_type(host, what):
    fmu = FMU2Slave(guid=host.md.guid, unzipDirectory=host.session.unzip_dir,
                    modelIdentifier=host.md.coSimulation.modelIdentifier, instanceName="checks")
    guid = "{00000000-0000-0000-0000-000000000000}" if what == "wrong GUID" else host.md.guid
    kind = fmi2ModelExchange if what == "ModelExchange" else 1
    fmu.dll.fmi2Instantiate.restype = ctypes.c_void_p
    uri = (host.session.unzip_dir / "resources").as_uri().encode()
    component = fmu.dll.fmi2Instantiate(b"checks", kind, guid.encode(), uri, ctypes.byref(host.callbacks), 0, 1)
    if component:
        fmu.dll.fmi2FreeInstance(ctypes.c_void_p(component))
    assert not component


# --- the harness: fmpy's process-wide logger proxy ------------------------------------------------------------

TWO_SESSIONS = """
import gc, sys
from fosusp_fmu.fmu_runner import FmuError, FmuSession
from fosusp_fmu.suspension import Suspension
first, second = FmuSession(), FmuSession()
try:
    first.instantiate({**Suspension().as_dict(), "mu": 2.5})
except FmuError as exc:
    assert "mu = 2.5" in str(exc), f"the first session did not get its own message: {exc}"
second.close()
del second
gc.collect()
try:
    first.instantiate({**Suspension().as_dict(), "mu": 2.5})   # segfaulted here (exit status -11)
except FmuError as exc:
    assert "mu = 2.5" in str(exc), exc
print("OK")
"""


@pytest.mark.xfail(strict=True, reason=(
    "Harness problem (fosusp_fmu/fmu_runner.py): fmpy's addLoggerProxy keeps ONE Python logger per process "
    "(the last one registered), so with two FmuSession objects the first one's messages go to the second "
    "one's log (its FmuError says 'no message logged'), and once the second is freed the next message "
    "calls a freed ctypes callback and the process segfaults (measured exit status -11). Fix: one "
    "module-level logger callback, created once and never freed, that the proxy calls, dispatching each "
    "message to the session owning the instance (by componentEnvironment set to a per-session id, or by "
    "instance name), and addLoggerProxy called once on a module-level callbacks struct."))
def test_two_sessions_in_one_process_keep_their_messages(tmp_path):
    import subprocess
    import sys
    script = tmp_path / "two_sessions.py"
    script.write_text(TWO_SESSIONS)
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and "OK" in proc.stdout, f"exit status {proc.returncode}\n{proc.stderr[-3000:]}"
