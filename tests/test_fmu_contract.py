"""The FMU's FMI contract through fmpy: model description, state, grid independence, instances, refusals."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from fosusp_fmu.fmi.session import FmuError
from fosusp_fmu.suspension import Suspension

DESIGN_VARIABLES = {
    # name: (causality, variability, unit or None for Integer)
    "x0": ("input", "continuous", "m"),
    "m1": ("parameter", "fixed", "kg"), "m2": ("parameter", "fixed", "kg"),
    "k1": ("parameter", "fixed", "N/m"), "kt": ("parameter", "fixed", "N/m"),
    "c": ("parameter", "fixed", "N.s/m"), "mu": ("parameter", "fixed", "1"),
    "lambda_max": ("parameter", "fixed", "1"), "lambda_min": ("parameter", "fixed", "1"),
    "control": ("parameter", "fixed", None),
    "body_acceleration": ("output", "continuous", "m/s2"), "suspension_deflection": ("output", "continuous", "m"),
    "wheel_dynamic_load": ("output", "continuous", "N"), "x1": ("output", "continuous", "m"),
    "x2": ("output", "continuous", "m"), "v1": ("output", "continuous", "m/s"), "v2": ("output", "continuous", "m/s"),
    "relative_velocity": ("output", "continuous", "m/s"), "relative_acceleration": ("output", "continuous", "m/s2"),
    "inerter_force": ("output", "continuous", "N"), "inertance": ("output", "continuous", "kg"),
    "inertance_command": ("output", "continuous", "kg"), "inertance_state": ("output", "discrete", None),
    "valve_sliding": ("output", "discrete", None), "switch_count": ("output", "discrete", None),
    "valve_time_constant": ("parameter", "fixed", "s"),
}


def road(t):
    return 0.01 * np.sin(2 * np.pi * 1.2 * t) + 0.004 * np.sin(2 * np.pi * 11.0 * t + 0.3)


def stepper(session, params, step=1e-3):
    """A raw fmpy instance and a function advancing it one step with the road held at the midpoint."""
    fmu = session.instantiate(params)
    vr = session.vr
    outs = [vr[n] for n in ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2",
                            "inerter_force", "inertance")]
    clock = {"t": 0.0}

    def advance(n):
        rows = []
        for _ in range(n):
            t = clock["t"]
            fmu.setReal([vr["x0"]], [float(road(t + 0.5 * step))])
            fmu.doStep(t, step)
            clock["t"] = t + step
            rows.append(fmu.getReal(outs))
        return np.array(rows)

    return fmu, advance, clock


def test_fmu_passes_fmpy_validation(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_model_description_declares_the_design_contract(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    assert root.get("modelName") == "SAFOIBSuspension" and root.get("fmiVersion") == "2.0"
    cs = root.find("CoSimulation")
    assert cs.get("modelIdentifier") == "SAFOIBSuspension"
    assert cs.get("canGetAndSetFMUstate") == "true" and cs.get("canSerializeFMUstate") == "true"
    assert cs.get("canHandleVariableCommunicationStepSize") == "true"
    assert cs.get("canInterpolateInputs") == "false"
    assert root.find("DefaultExperiment") is not None
    units = {u.get("name") for u in root.find("UnitDefinitions")}
    variables = {sv.get("name"): sv for sv in root.find("ModelVariables")}
    index = {sv.get("name"): i for i, sv in enumerate(root.find("ModelVariables"), start=1)}
    for name, (causality, variability, unit) in DESIGN_VARIABLES.items():
        sv = variables[name]
        assert (sv.get("causality"), sv.get("variability")) == (causality, variability), name
        if unit is None:
            assert sv.find("Integer") is not None, name
        else:
            assert sv.find("Real").get("unit") == unit and unit in units, name
    for sv in variables.values():  # every Real has a declared unit
        real = sv.find("Real")
        assert real is None or real.get("unit") in units, sv.get("name")
    outputs = {int(u.get("index")): u.get("dependencies") for u in root.find("ModelStructure/Outputs")}
    assert outputs[index["wheel_dynamic_load"]] == str(index["x0"])
    assert outputs[index["suspension_deflection"]] == ""
    initial = {int(u.get("index")) for u in root.find("ModelStructure/InitialUnknowns")}
    assert initial == set(outputs)
    assert (root.find("ModelStructure/Outputs") is not None)


def test_harness_defaults_equal_the_fmu_start_values(session):
    md = {v.name: v.start for v in session.model_description.modelVariables}
    for name, value in Suspension().as_dict().items():
        assert float(md[name]) == value, name


@pytest.mark.parametrize("memory", [0, 1])
def test_restored_state_continues_bit_for_bit(session, memory):
    params = {**Suspension(mu=1.6, lambda_max=0.2, lambda_min=0.05).as_dict(), "fractional_memory": memory}
    fmu, advance, clock = stepper(session, params)
    advance(700)
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    t_saved = clock["t"]
    first = advance(500)
    fmu.setFMUstate(state)
    clock["t"] = t_saved
    again = advance(500)
    assert np.array_equal(first, again)
    # into a fresh instance through serialisation
    other, advance_other, clock_other = stepper(session, params)
    other.setFMUstate(other.deSerializeFMUstate(blob))
    clock_other["t"] = t_saved
    assert np.array_equal(first, advance_other(500))
    for f in (fmu, other):
        f.terminate()
        session.free(f)


def test_results_do_not_depend_on_how_a_held_input_is_cut_into_steps(session):
    """One held value per 10 ms, stepped as 10 ms, as 10 x 1 ms and as 2 + 3 + 5 ms: same states at 10 ms.

    Substeps are equal in all three (0.5 ms); only floating-point rounding of the cut may differ
    (tolerance 1e-12 of the signal scale).  Passive: the switching valve senses the held road rebuilt over
    the last communication step, which depends on the cut (continuously; docs/model.md says why).
    """
    s = Suspension(mu=1.7, lambda_max=0.2, lambda_min=0.0, control=0)
    n = 200
    held = road(np.arange(n) * 0.01 + 0.005)
    cuts = {"10ms": [0.01], "1ms": [0.001] * 10, "uneven": [0.002, 0.003, 0.005]}
    series = {}
    for label, cut in cuts.items():
        fmu = session.instantiate(s.as_dict())
        t, rows = 0.0, []
        for k in range(n):
            fmu.setReal([session.vr["x0"]], [float(held[k])])
            for h in cut:
                fmu.doStep(t, h)
                t += h
            rows.append(fmu.getReal([session.vr[v] for v in ("x1", "x2", "v1", "v2", "body_acceleration")]))
        fmu.terminate()
        session.free(fmu)
        series[label] = np.array(rows)
    scale = np.max(np.abs(series["10ms"]), axis=0)
    for label in ("1ms", "uneven"):
        assert np.max(np.abs(series[label] - series["10ms"]) / scale) < 1e-12, label


def test_instances_in_one_process_are_independent(session):
    a_params = Suspension(mu=1.3, lambda_max=0.3, lambda_min=0.1).as_dict()
    b_params = Suspension(mu=2.0, lambda_max=0.1, lambda_min=0.0, c=900.0).as_dict()
    solo = []
    for params in (a_params, b_params):
        fmu, advance, _ = stepper(session, params)
        solo.append(advance(400))
        fmu.terminate()
        session.free(fmu)
    fa, adv_a, _ = stepper(session, a_params)
    fb, adv_b, _ = stepper(session, b_params)
    rows_a, rows_b = [], []
    for _ in range(40):  # interleaved
        rows_a.append(adv_a(10))
        rows_b.append(adv_b(10))
    assert np.array_equal(np.vstack(rows_a), solo[0])
    assert np.array_equal(np.vstack(rows_b), solo[1])
    for f in (fa, fb):
        f.terminate()
        session.free(f)


@pytest.mark.parametrize("params, words", [
    ({"mu": 2.5}, ["mu = 2.5", "1.000001 <= mu <= 2"]),
    ({"mu": 1.0}, ["mu = 1.0", "1.000001 <= mu <= 2"]),
    ({"m1": -320.0}, ["m1 = -320.0", "0.001 <= m1 <= 1000000"]),
    ({"lambda_min": 0.2, "lambda_max": 0.1}, ["lambda_min = 0.2", "lambda_min <= lambda_max"]),
    ({"lambda_max": math.nan}, ["lambda_max = nan", "finite"]),
    ({"control": 3}, ["control = 3", "0 (passive) or 1 (AVS)"]),
    ({"internal_step": 0.0}, ["internal_step = 0.0"]),
])
def test_bad_parameters_are_refused_with_a_message_naming_the_value(session, params, words):
    with pytest.raises(FmuError) as info:
        session.instantiate({**Suspension().as_dict(), **params})
    for word in words:
        assert word in str(info.value)


def test_bad_inputs_and_steps_are_refused_and_the_instance_survives(session):
    fmu = session.instantiate(Suspension().as_dict())
    x0 = session.vr["x0"]
    fmu.setReal([x0], [0.01])
    fmu.doStep(0.0, 1e-3)
    before = fmu.getReal([session.vr["x1"], session.vr["x2"]])
    cases = [(1e4, 1e-3, "x0 = 10000.0"), (0.01, 0.0, "step size = 0.0"), (0.01, -1e-3, "step size = -0.001")]
    for value, step, words in cases:
        session.log.clear()
        fmu.setReal([x0], [value])
        with pytest.raises(Exception, match="discard"):
            fmu.doStep(1e-3, step)
        assert any(words in m for m in session.log), (words, session.log)
        assert fmu.getReal([session.vr["x1"], session.vr["x2"]]) == before  # state unchanged
    fmu.setReal([x0], [0.01])
    fmu.doStep(1e-3, 1e-3)  # and it carries on
    assert fmu.getReal([session.vr["x1"]])[0] != before[0]
    session.log.clear()
    with pytest.raises(Exception, match="fatal"):
        fmu.setReal([session.vr["mu"]], [1.5])
    assert any("parameter mu is fixed" in m for m in session.log)
    # fmi2Fatal: FMI forbids further calls on this instance, fmi2FreeInstance included


@pytest.mark.parametrize("value, words", [(math.nan, "x0 = nan"), (math.inf, "x0 = inf"), (-math.inf, "x0 = -inf")])
def test_a_non_finite_input_is_refused_when_it_is_set(session, value, words):
    """A non-finite road input is refused by fmi2SetReal with the core's message (pythonfmu 0.7.0 reports it as
    fmi2Fatal), so no saved state can hold it."""
    fmu = session.instantiate(Suspension().as_dict())
    session.log.clear()
    with pytest.raises(Exception, match="fatal"):
        fmu.setReal([session.vr["x0"]], [value])
    assert any(f"road input {words} is not allowed; it must be a finite number [m]" in m for m in session.log)


def test_corrupted_serialised_state_is_refused_with_a_message(session):
    fmu = session.instantiate(Suspension().as_dict())
    fmu.doStep(0.0, 1e-3)
    blob = bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    for damaged in (blob[: len(blob) // 2], blob[:-5] + b"99999", b"garbage"):
        other = session.instantiate(Suspension().as_dict())
        session.log.clear()
        with pytest.raises(Exception):
            other.setFMUstate(other.deSerializeFMUstate(damaged))
        assert any("FMU state refused" in m for m in session.log), session.log
        # refused through fmi2Fatal: the instance is abandoned, not freed (FMI forbids further calls)
    session.free(fmu)


def test_outputs_reflect_the_input_as_last_set(session):
    """wheel_dynamic_load = kt (x2 - x0) with x0 as set now, not as held during the last step."""
    fmu = session.instantiate(Suspension().as_dict())
    fmu.setReal([session.vr["x0"]], [0.01])
    fmu.doStep(0.0, 1e-2)
    x2 = fmu.getReal([session.vr["x2"]])[0]
    fmu.setReal([session.vr["x0"]], [0.02])
    load = fmu.getReal([session.vr["wheel_dynamic_load"]])[0]
    assert load == pytest.approx(190000.0 * (x2 - 0.02), rel=1e-14)
    fmu.terminate()
    session.free(fmu)
