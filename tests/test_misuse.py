"""Misuse and bad input through fmpy: each is refused with a clear logged message and the host survives.

Covered here (tests/test_fmu_contract.py already covers bad parameters by example, NaN/inf road input,
zero, negative and too-short steps, setReal of a fixed parameter after initialisation and three
corrupted states; they are not repeated):

* FMI calls out of order: doStep before and during initialisation, setInteger of a fixed parameter
  after initialisation, doStep after terminate (the other calls out of order are in the table of
  tests/test_call_sequences.py, run against both FMUs);
* unknown and type-mismatched value references;
* more corrupted serialised states, including ones with a valid checksum but bad content;
* a step into a non-finite state (divergence), and recovering from it;
* huge, infinite and NaN step sizes, a wrong current time, a finite input that overflows;
* the parameter space by property (hypothesis), at and beyond every limit of the parameter table;
* fmi2Reset followed by re-initialisation;
* log messages escaped for printf-style hosts (fmpy's logger proxy formats them with vsnprintf).

Two refusal routes exist in pythonfmu 0.7.0.  A falsy ``do_step`` is fmi2Discard: the instance keeps
working and the tests go on using it.  Every Python exception is fmi2Fatal: FMI then forbids every
further call on the instance, fmi2FreeInstance included (and pythonfmu 0.7.0 corrupts the interpreter
when such an instance is freed), so those instances are abandoned, never freed.

Most refusals checked here were added to the FMU after these tests first found them accepted (see the
commit history); what remains open is in pythonfmu itself and is marked ``xfail(strict=True)`` with
the reason.
"""
from __future__ import annotations

import ctypes
import gc
import json
import math
import re
import struct

import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave, fmi2ModelExchange
from hypothesis import HealthCheck, event, example, given, settings, strategies as st

from fosusp_fmu.fmi.session import FmuError
from fosusp_fmu.suspension import Suspension
from safoib_core.parameters import MAX_ROAD_INPUT, PARAMETERS
from state_layout import Layout, edited

REAL_OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
                "relative_velocity", "relative_acceleration", "inerter_force", "inertance")
NASTY_NAME = "car%d%x%s%%#7"   # printf directives and FMI's '#' escape character in an instance name
SHOWN_NAME = NASTY_NAME.replace("#", "##")  # as fmpy shows it: formatted by vsnprintf, FMI's '#' escape kept


def road(t):
    return 0.01 * np.sin(2 * np.pi * 5.0 * np.asarray(t))


class Host:
    """A raw fmpy host: instances in any FMI state; their messages, formatted by fmpy's printf proxy as a C
    host would, in session.log.

    Its instances come from FmuSession.new_instance, so their messages reach the session's log through
    the harness's process-wide logger (fmpy's logger proxy keeps a single target per process).
    """

    def __init__(self, session):
        self.session = session
        self.md = session.model_description
        self.vr = session.vr
        self.log = session.log

    def new(self, name="misuse", logging=True) -> FMU2Slave:
        """An instantiated (not initialised) instance."""
        return self.session.new_instance(name, logging)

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
    assert len(log) == 2 and all("fmi2DoStep is not allowed in the state" in m for m in log), log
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


def test_do_step_after_terminate_is_discarded_with_a_message(host):
    fmu = host.ready()
    host.run(fmu, 10)
    fmu.terminate()
    host.messages()
    try:
        expect_discard(fmu.doStep, 10e-3, 1e-3)
        assert any("fmi2DoStep is not allowed in the state terminated" in m for m in host.messages())
        fmu.reset()                                   # what FMI allows after terminate: reset, re-initialise
        host.init(fmu)
        host.run(fmu, 10)
    finally:
        host.free(fmu)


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


def test_unknown_value_reference_message_names_it(host):
    fmu = host.ready(name="unknown_message")
    host.messages()
    expect_fatal(fmu.getReal, [UNKNOWN_VR])
    log = " ".join(host.messages())
    assert f"value reference {UNKNOWN_VR} is not a variable of this FMU (valid: 0..{len(host.vr) - 1}" in log, log


@pytest.mark.parametrize("call, name, value, words", [
    ("setReal", "control", 1.0, "fmi2SetReal: value reference {vr} (control) is an Integer, not a Real"),
    ("getInteger", "x1", None, "fmi2GetInteger: value reference {vr} (x1) is a Real, not an Integer"),
    ("getBoolean", "m1", None, "fmi2GetBoolean: value reference {vr} (m1) is a Real, not a Boolean"),
])
def test_value_reference_of_the_wrong_type_is_fatal_with_a_message(host, call, name, value, words):
    """The native FMU's message, naming the value reference, its variable and both types."""
    fmu = host.ready(name=f"type_{call}")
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



# each corruption and what the refusal must say
CORRUPTIONS = {
    # damaged buffers: the header and checksum catch them
    "empty": (lambda b: b"", "is not a serialised state of this model"),
    "magic only": (lambda b: b[:8], "of 8 bytes is truncated"),
    "cut after the header": (lambda b: b[:40], "truncated"),
    "one bit flipped mid-payload": (lambda b: b[:len(b) // 2] + bytes([b[len(b) // 2] ^ 1]) + b[len(b) // 2 + 1:],
                                    "fails its checksum"),
    "truncated by one byte": (lambda b: b[:-1], "fails its checksum"),
    "pythonfmu's default JSON state": (lambda b: json.dumps({"m1": 320.0, "x0": 0.0}).encode(),
                                       "is not a serialised state of this model"),
    # valid checksum, bad content
    "another version": (lambda b: edited(b, lambda s: s.put(16, "16s", b"0.1.0")),
                        "is of model version 0.1.0"),
    "another format": (lambda b: edited(b, lambda s: s.put(8, "I", 99)), "(format 99)"),
    "another byte order": (lambda b: edited(b, lambda s: s.put(12, "I", 0x04030201)), "another byte order"),
    "fewer parameters": (lambda b: edited(b, lambda s: s.put(32, "I", s.count - 1)), "parameters, this model"),
    "refused parameter inside": (lambda b: edited(b, lambda s: s.parameter("mu", 2.5)), "mu = 2.5 is not allowed"),
    "memory of another order (mu = 2)": (lambda b: edited(b, lambda s: s.parameter("mu", 2.0)),
                                         "does not match its parameters"),
    "NaN input": (lambda b: edited(b, lambda s: s.put(s.model - 32, "d", math.nan)), "input, its derivative"),
    "NaN displacement": (lambda b: edited(b, lambda s: s.double("x1", math.nan)), "non-finite values"),
    "negative last step": (lambda b: edited(b, lambda s: s.double("previous_duration", -1e-3)), "last step"),
    "inertance beyond b_max": (lambda b: edited(b, lambda s: s.double("b", 1e4)), "is not one its parameters allow"),
    "a displacement whose outputs overflow": (lambda b: edited(b, lambda s: s.double("x2", 1e305)),
                                              "non-finite outputs"),
    "invalid valve mode": (lambda b: edited(b, lambda s: s.put(s.mode, "i", 7)), "valve mode 7"),
    "negative valve count": (lambda b: edited(b, lambda s: s.put(s.mode + 4, "q", -1)), "counters -1"),
    "memory of the wrong size": (lambda b: edited(b, lambda s: s.put(s.memory, "i", 3)), "has 3 exponentials"),
    "NaN in the fractional memory": (lambda b: edited(b, lambda s: s.put(s.memory + 4, "d", math.nan)),
                                     "fast memory holds non-finite values"),
    "bytes after the state": (lambda b: Layout(b[:-8] + b"\0" * 16 + b[-8:]).sealed(), "bytes follow"),
}


def _try_restore(host, blob, says):
    """Deserialise and set ``blob`` on a fresh instance; True if refused (fatal) with a message that
    contains ``says``."""
    fmu = host.ready(name="restore")
    host.run(fmu, 3)
    host.messages()
    try:
        fmu.setFMUstate(fmu.deSerializeFMUstate(blob))
    except Exception as exc:
        assert "status 4 (fatal)" in str(exc), exc
        log = host.messages()
        assert any("FMU state refused:" in m and says in m for m in log), (says, log)
        return True  # abandoned
    host.run(fmu, 3, t0=Layout(blob).time())
    host.free(fmu)
    return False


@pytest.mark.parametrize("corruption", sorted(CORRUPTIONS))
def test_corrupted_state_is_refused_with_a_message(host, corruption):
    change, says = CORRUPTIONS[corruption]
    assert _try_restore(host, change(_blob(host)), says)


def _diverge(host):
    """An instance stepped into a non-finite state: a restored state with v1 = 1e308 m/s (finite, so the
    state checks pass) overflows in the next step.  Returns the instance and a good saved state."""
    fmu = host.ready(name="diverge")
    expected = host.run(fmu, 20)
    good = fmu.getFMUstate()
    blob = bytes(fmu.serializeFMUstate(good))
    fmu.setFMUstate(fmu.deSerializeFMUstate(edited(blob, lambda s: s.double("v1", 1e308))))
    host.messages()
    fmu.setReal([host.vr["x0"]], [0.0])
    expect_discard(fmu.doStep, 20e-3, 1e-3)
    return fmu, good, expected


def test_a_diverged_step_leaves_the_state_as_it_was_to_the_byte(host):
    """The undone step puts back every part of the state, the fractional memory's history vector included
    (the step writes it into the memory's other buffer, which the undo swaps back): the state serialised
    before the diverging step and after it are the same bytes."""
    fmu = host.ready(name="diverge")
    host.run(fmu, 20)
    blob = bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    fmu.setFMUstate(fmu.deSerializeFMUstate(edited(blob, lambda s: s.double("v1", 1e308))))
    fmu.setReal([host.vr["x0"]], [0.0])
    before = bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    expect_discard(fmu.doStep, 20e-3, 1e-3)
    expect_discard(fmu.doStep, 20e-3, 1e-3)      # and again, from the state the first undo put back
    after = bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    host.messages()
    host.free(fmu)
    assert after == before


def test_divergence_is_discarded_the_step_undone_and_a_saved_state_recovers(host):
    """A step into a non-finite state is discarded like any other refusal: the state stays as it was (so it
    can still be read and serialised), the same step is refused again, and a saved good state recovers."""
    fmu, good, _ = _diverge(host)
    log = host.messages()
    assert any("the state became non-finite in the step to t = 0.021" in m and "the step was undone" in m
               for m in log), log
    v1 = fmu.getReal([host.vr["v1"]])[0]
    assert v1 == 1e308                                # the (finite) state before the step
    fmu.serializeFMUstate(fmu.getFMUstate())          # still serialisable
    expect_discard(fmu.doStep, 20e-3, 1e-3)           # the same step diverges again, with the reason
    assert any("the state became non-finite" in m for m in host.messages())
    fmu.setFMUstate(good)                             # a saved good state recovers
    reference = host.ready()
    expected = host.run(reference, 40)
    host.free(reference)
    assert np.array_equal(host.run(fmu, 20, t0=20e-3), expected[20:])
    host.free(fmu)


# --- step sizes, current time and inputs ---------------------------------------------------------------

@pytest.mark.parametrize("current, step, words", [
    (None, 1e4, "it would take 20000000 internal steps (more than 1e7 per call)"),
    (None, math.inf, "communication step size = inf s is not allowed; it must be finite and > 0"),
    (None, math.nan, "communication step size = nan s is not allowed; it must be finite and > 0"),
    (None, -math.inf, "communication step size = -inf s is not allowed"),
    (0.5, 1e-3, "doStep at current time 0.5 s, but the FMU is at 0.02"),
    (math.nan, 1e-3, "doStep at current time nan s"),   # was stepped as a normal step (found here)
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


def test_negative_infinite_input_is_refused_when_set(host):
    """-inf is refused where it enters (fmi2SetReal; pythonfmu 0.7.0 reports it as fmi2Fatal: abandoned), with
    the core's message."""
    fmu = host.ready()
    host.run(fmu, 5)
    host.messages()
    expect_fatal(fmu.setReal, [host.vr["x0"]], [-math.inf])
    assert any("road input x0 = -inf is not allowed; it must be a finite number [m]" in m for m in host.messages())


@pytest.mark.parametrize("x0", [1e308, -1e4, math.nextafter(MAX_ROAD_INPUT, math.inf)])
def test_overflowing_input_is_discarded_and_the_state_kept(host, x0):
    """A finite road input beyond the FMU's bound (|x0| <= 1e3 m) is refused; 1e308 used to overflow the
    tyre force into a NaN state with fmi2OK (found here).  The bound itself is accepted (next test)."""
    fmu = host.ready()
    host.run(fmu, 5)
    state = [host.vr[n] for n in ("x1", "x2", "v1", "v2")]
    before = fmu.getReal(state)
    host.messages()
    fmu.setReal([host.vr["x0"]], [x0])
    expect_discard(fmu.doStep, 5e-3, 1e-3)
    assert any(f"road input x0 = {x0!r}" in m for m in host.messages())
    assert fmu.getReal(state) == before
    host.free(fmu)


def test_road_input_at_its_bound_is_accepted_and_stays_finite(host):
    fmu = host.ready()
    fmu.setReal([host.vr["x0"]], [-MAX_ROAD_INPUT])
    for k in range(100):
        fmu.doStep(k * 1e-3, 1e-3)
    assert all(math.isfinite(v) for v in host.outputs(fmu))
    host.free(fmu)


# --- the parameter space, by property -------------------------------------------------------------------

NEXT = math.nextafter
INF = math.inf
#: lower end of the log-uniform "inside" draws where the table's range starts at 0
INSIDE_FLOOR = {"k1": 1.0, "kt": 1.0, "c": 1e-2}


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
    """One value in ten outside the range, two at or just inside a limit, seven inside (so that a good
    part of the 13-parameter sets is allowed and runs, the rest refused for one reason or several)."""
    return st.integers(0, 9).flatmap(lambda i: invalid if i == 0 else valid_edge if i <= 2 else inside)


def _real_values(spec):
    """Values of one Real parameter: at, just inside, just beyond and far beyond each limit; non-finite; inside."""
    edge = [math.nan, INF, -INF, -1e308, -0.0, 1e308]
    lo, hi = spec.low, spec.high
    if lo is not None:
        edge += [lo, NEXT(lo, -INF), NEXT(lo, INF), lo - 1.0 - abs(lo)]
    if hi is not None:
        edge += [hi, NEXT(hi, -INF), NEXT(hi, INF), 10.0 * hi + 1.0]
    a, b = (INSIDE_FLOOR.get(spec.name, lo) if lo == 0 else lo), hi
    if a > 0 and b / a > 100:
        inside = st.floats(math.log10(a), math.log10(b)).map(lambda e: min(max(10.0 ** e, a), b))
    else:
        inside = st.floats(a, b)
    valid = [v for v in edge if _allowed(spec, v)]
    invalid = [v for v in edge if not _allowed(spec, v)]
    return _mix(st.sampled_from(invalid), st.sampled_from(valid), inside)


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


def fastest_mode(values):
    """An upper bound of the undamped natural frequencies [rad/s] (trace of M^-1 K, inerter left out)."""
    return math.sqrt(values["k1"] / values["m1"] + (values["k1"] + values["kt"]) / values["m2"])


def refused_parameters(values):
    """The oracle: parameters refused by the table's own ranges, then lambda_min <= lambda_max, then the
    AVS resolution rule (control = 1 needs fastest_mode * internal_step <= 1, documented in the table)."""
    bad = [spec.name for spec in PARAMETERS if not _allowed(spec, values[spec.name])]
    if not bad and values["lambda_min"] > values["lambda_max"]:
        bad.append("lambda_min")
    if not bad and values["control"] == 1 and fastest_mode(values) * values["internal_step"] > 1.0:
        bad.append("internal_step")
    return bad


N_PROPERTY_STEPS = 50


@settings(max_examples=40, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(values=parameter_sets())
@example(values={**Suspension().as_dict(), "valve_time_constant": 0.0, "internal_step": 5e-4, "fractional_memory": 0,
                 "memory_tolerance": 1e-10, "memory_horizon": 3600.0, "mu": 2.0, "lambda_min": 0.1})
@example(values={**Suspension().as_dict(), "valve_time_constant": 0.0, "internal_step": 1e-6, "fractional_memory": 1,
                 "memory_tolerance": 1e-14, "memory_horizon": 1e7, "mu": 1.0 + 1e-6, "k1": 0.0, "c": 0.0})
@example(values={**Suspension().as_dict(), "valve_time_constant": 0.0, "internal_step": 0.01, "fractional_memory": 0,
                 "memory_tolerance": 1e-3, "memory_horizon": 1.0, "mu": NEXT(2.0, 0.0), "lambda_max": 10.0,
                 "lambda_min": NEXT(10.0, INF)})
@example(values={**Suspension().as_dict(), "valve_time_constant": 0.0, "internal_step": 0.01, "fractional_memory": 0, "control": 0,
                 "memory_tolerance": 1e-3, "memory_horizon": 1.0, "mu": 1.0 + 1e-6, "m1": 1e6, "m2": 1e-3,
                 "k1": 1e9, "kt": 1e9, "c": 1e7, "lambda_max": 10.0, "lambda_min": 10.0})
@example(values={**Suspension().as_dict(), "valve_time_constant": 0.0, "internal_step": 0.01, "fractional_memory": 0,
                 "control": 0, "memory_tolerance": 1e-14, "memory_horizon": 1.0, "mu": 1.0 + 1e-6, "m1": 1e-3,
                 "m2": 1e-3, "k1": 0.0, "kt": 1e9, "c": 0.0, "lambda_max": 1.0, "lambda_min": 1.0})
def test_every_parameter_set_is_refused_with_a_message_or_runs_finite(session, values):
    """Refused sets name a refused parameter with its value and what is allowed; accepted sets run.

    Accepted sets run 50 communication steps of min(1 ms, 20 internal steps), the road a 1 cm, 5 Hz
    sine held at the step midpoints: no step may be refused, every output must be finite and the
    displacements under 1000 m.  The unstable cases this test found, before the table had its present
    bounds, grew exponentially to 1e26 m.  A held (staircase) road does put real energy into extreme sets:
    each jump delta of the input stretches the tyre at once, changing its energy by kt delta (delta/2 - (x2 -
    x0)), up to about 50 J per step for kt = 1e9 N/m and delta = 0.3 mm; with a 1 g body and wheel, no spring and
    no damper (the last example) the body takes that up and moves 77 m in 50 ms (the fast and the exact memory
    agree to 1e-11).  So the bound separates exponential growth from energy input, not large motion from small.
    """
    bad = refused_parameters(values)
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
            try:
                fmu.doStep(k * step, step)
            except Exception as exc:
                raise AssertionError(f"step {k} refused for accepted parameters {values}: {exc}; "
                                     f"{session.log}") from None
            row = fmu.getReal(outs)
            assert all(math.isfinite(v) for v in row), (values, k, dict(zip(REAL_OUTPUTS, row)))
            assert abs(row[3]) < 1e3 and abs(row[4]) < 1e3, (values, k, dict(zip(REAL_OUTPUTS, row)))
    finally:
        fmu.terminate()
        session.free(fmu)


@pytest.mark.parametrize("mu, tolerance", [(NEXT(1.0, 2.0), 1e-10), (1.0 + 1e-14, 1e-10), (1.0 + 1e-9, 1e-3)])
def test_mu_too_close_to_one_is_refused_naming_mu(session, mu, tolerance):
    """The table allows 1 + 1e-6 <= mu.  Closer to 1 the kernel build used to fail with a bare 'math domain
    error' (gammainccinv(mu - 1, tolerance/3) underflowing: at mu - 1 <= 1e-7 for tolerance 1e-3, found here)."""
    with pytest.raises(FmuError, match=re.escape(f"mu = {mu!r} is not allowed")):
        session.instantiate({**Suspension().as_dict(), "mu": mu, "memory_tolerance": tolerance})


def test_mu_at_its_lower_bound_builds_and_runs_at_the_loosest_tolerance(session):
    fmu = session.instantiate({**Suspension().as_dict(), "mu": 1.0 + 1e-6, "memory_tolerance": 1e-3})
    for k in range(20):
        fmu.setReal([session.vr["x0"]], [0.01])
        fmu.doStep(k * 1e-3, 1e-3)
    assert all(math.isfinite(v) for v in fmu.getReal([session.vr[o] for o in REAL_OUTPUTS]))
    fmu.terminate()
    session.free(fmu)


EXTREMES = [{"m1": 1e300}, {"m1": 1e-300}, {"m2": 1e-300}, {"k1": 1e300}, {"kt": 1e300}, {"c": 1e300},
            {"c": 1e14}, {"m2": 1e-20}]


@pytest.mark.parametrize("change", EXTREMES, ids=[f"{k}={v:g}" for d in EXTREMES for k, v in d.items()])
def test_magnitudes_the_integrator_cannot_take_are_refused(session, change):
    """Accepted (and then overflowing or exploding with fmi2OK) before the table had upper bounds (found here)."""
    (name, value), = change.items()
    with pytest.raises(FmuError, match=re.escape(f"{name} = {value!r} is not allowed; allowed:")):
        session.instantiate({**Suspension().as_dict(), **change})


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


STIFF = {"k1": 1e9, "mu": 2.0}   # omega_max * internal_step = 2.5 at the default internal_step 5e-4 s


@pytest.mark.parametrize("params", [
    pytest.param({"mu": 2.0}, id="default-stiffness-avs"),
    pytest.param({**STIFF, "control": 0}, id="stiff-passive"),
    pytest.param({**STIFF, "internal_step": 1e-4}, id="stiff-avs-resolved"),
])
def test_passive_energy_bound_holds(session, params):
    """Energy never grows beyond its start (1e-9 relative for rounding) when the scheme resolves the modes."""
    assert _peak_energy_ratio(session, params) <= 1.0 + 1e-9


def test_stiff_avs_set_the_internal_step_cannot_resolve_is_refused(session):
    """Under AVS the fixed-step switching injects energy once omega h exceeds about 2 (found here: k1 = 1e9
    N/m at the default step reached 1e52 times the initial energy within 1 s, with fmi2OK); such sets are
    now refused at initialisation with the largest internal_step that would do."""
    with pytest.raises(FmuError, match=r"internal_step = 0\.0005 s is not allowed with control = 1") as info:
        session.instantiate({**Suspension().as_dict(), **STIFF})
    assert "needs internal_step <= 0.000198609 s" in str(info.value), str(info.value)  # 1 / 5035 rad/s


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
    fmu.setReal([host.vr["x0"]], [1e4])
    expect_discard(fmu.doStep, 50e-3, 1e-3)            # reset also from after a refused step
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()                      # the getters' first mode after fmi2Reset
    assert fmu.getReal([host.vr["mu"], host.vr["c"], host.vr["x1"]]) == [1.7, 1500.0, 0.0]
    assert fmu.getInteger([host.vr["fractional_memory"]]) == [0]
    fmu.exitInitializationMode()
    assert np.array_equal(host.run(fmu, 200), expected)
    host.messages()
    expect_discard(fmu.doStep, 0.0, 1e-3)              # time mismatch, logged by the new Python object
    log = host.messages()
    assert any(m.startswith(f"[{SHOWN_NAME}] fmi2DoStep refused (the state is kept): doStep at current time 0.0 s")
               for m in log), log
    host.free(fmu)


# --- log messages for printf-style hosts -------------------------------------------------------------------

def _discard_paths(host, fmu):
    fmu.setReal([host.vr["x0"]], [1e4])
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
    expect_fatal(refused.setReal, [host.vr["mu"]], [2.5])           # refused parameter (abandoned)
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
from fosusp_fmu.fmi.session import FmuError, FmuSession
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


def test_two_sessions_in_one_process_keep_their_messages(tmp_path):
    """fmpy's logger proxy keeps one target per process: with a logger per FmuSession the first session's
    messages went to the second one's log, and once the second was freed the next message segfaulted
    (found here). The harness now routes by instance name through one process-wide logger."""
    import subprocess
    import sys
    script = tmp_path / "two_sessions.py"
    script.write_text(TWO_SESSIONS)
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0 and "OK" in proc.stdout, f"exit status {proc.returncode}\n{proc.stderr[-3000:]}"


def test_getters_answer_any_request_the_same_way_every_time(host):
    """The getters cache how to answer a request (a host asks for the same references at every step):
    an empty request, outputs in any order, outputs mixed with parameters and the input, repeated, give
    the values of the variables asked for, and an Integer output asked for as Real (or the reverse) is
    still refused."""
    fmu = host.ready()
    host.run(fmu, 30)
    vr = host.vr
    outputs = ["x2", "body_acceleration", "x1"]
    for _ in range(3):
        assert fmu.getReal([]) == [] and fmu.getInteger([]) == []
        values = fmu.getReal([vr[o] for o in outputs])
        mixed = fmu.getReal([vr["mu"], vr["x1"], vr["x0"], vr["x2"]])
        assert mixed[0] == 1.7 and mixed[1] == values[2] and mixed[3] == values[0]
        assert mixed[2] == fmu.getReal([vr["x0"]])[0]
        ints = fmu.getInteger([vr["switch_count"], vr["control"], vr["inertance_state"]])
        assert ints[1] == 1 and ints[0] >= 0 and ints[2] in (0, 1)
    with pytest.raises(Exception):
        fmu.getInteger([vr["x1"]])
