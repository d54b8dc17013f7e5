"""Communication steps of any length, as masters send them, through fmpy.

Masters that accumulate ``t += h`` and clip their last step to the stop time (OMSimulator, fmuCheck,
fmusim) send steps of about 1e-13 s; event handling and output grids send odd steps mid-run.  Every
positive step must be taken and must move the state by exactly that step.  The fast fractional memory
integrates the intervals younger than its kernel's range (internal_step/64) exactly, so these runs are
checked against the exact (full-history) memory on the same step sequence: the two differ only by the
kernel's tolerance (memory_tolerance = 1e-10 relative).  Measured on these sequences: 4e-11 of each
output's peak at most (mu 1.3 to 1.99, passive and AVS); the tests allow 1e-8.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from fosusp_fmu.suspension import Suspension

OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
           "relative_acceleration", "inerter_force", "inertance")
AGREEMENT = 1e-8   # of each output's peak, fast against exact memory (measured at most 4e-11)
DESIGNS = [Suspension(), Suspension(mu=1.99, lambda_max=0.3, lambda_min=0.1), Suspension(mu=1.3, lambda_max=0.5),
           Suspension(mu=1.9, lambda_max=0.5, lambda_min=0.2).passive()]


def road(t: float) -> float:
    return 0.02 * math.sin(2 * math.pi * 1.5 * t) + 0.005 * math.sin(2 * math.pi * 11.0 * t)


def drive(session, suspension: Suspension, steps, memory: int):
    """Run the step sequence (input at each step's midpoint, set again at its end before reading, as the
    harness does); return the outputs after every step and the FMU's final time."""
    fmu = session.instantiate({**suspension.as_dict(), "fractional_memory": memory})
    vr, x0 = session.vr, session.vr["x0"]
    refs = [vr[name] for name in OUTPUTS]
    t, rows = 0.0, []
    for h in steps:
        fmu.setReal([x0], [road(t + 0.5 * h)])
        fmu.doStep(t, h)   # raises unless fmi2OK
        t += h
        fmu.setReal([x0], [road(t)])
        rows.append(fmu.getReal(refs))
    session.free(fmu)
    return np.array(rows), t


def assert_agree(fast: np.ndarray, exact: np.ndarray, tolerance: float = AGREEMENT) -> None:
    peak = np.max(np.abs(exact), axis=0)
    worst = np.max(np.abs(fast - exact), axis=0) / np.where(peak > 0, peak, 1.0)
    assert np.all(worst <= tolerance), dict(zip(OUTPUTS, worst))


def mixed_steps():
    """1 ms steps with 1e-7 s and 1e-13 s steps between them, a 25 ms step, and bursts of 100 steps of 3 ns
    (more intervals within internal_step/64 than the memory keeps apart: the shortest neighbours join)."""
    steps = []
    for k in range(400):
        steps.append(1e-3)
        if k % 37 == 5:
            steps.append(1e-7)
        if k % 53 == 7:
            steps.append(1e-13)
        if k % 91 == 3:
            steps.append(2.5e-2)
        if k % 131 == 9:
            steps.extend([3e-9] * 100)
    return steps


@pytest.mark.parametrize("suspension", DESIGNS, ids=lambda s: f"mu{s.mu}-{s.lambda_max}-{s.lambda_min}-c{s.control}")
def test_mixed_steps_are_taken_and_agree_with_the_exact_memory(session, suspension):
    steps = mixed_steps()
    fast, t_fast = drive(session, suspension, steps, memory=0)
    exact, t_exact = drive(session, suspension, steps, memory=1)
    assert t_fast == t_exact == sum(steps)
    assert_agree(fast, exact)


def accumulated_steps(stop: float, step: float):
    """The steps of a master that adds ``step`` to its clock and clips the last one to ``stop``."""
    steps, t = [], 0.0
    while t < stop:
        h = min(step, stop - t)
        steps.append(h)
        t += h
    return steps


def test_a_master_that_accumulates_its_clock_and_clips_the_last_step(session):
    """2 s at 1 ms by ``t += h``: the last step is about 1e-13 s (measured here: the stop time minus a
    clock that drifted below it), taken like any other; the result equals the exact memory's and, at the
    common end, the regular run's to the drift of the clock."""
    steps = accumulated_steps(2.0, 1e-3)
    assert 0.0 < steps[-1] < 1e-9   # the sequence does end with a clipped sliver of a step
    suspension = Suspension(mu=1.9, lambda_max=0.5, lambda_min=0.2)
    fast, _ = drive(session, suspension, steps, memory=0)
    exact, _ = drive(session, suspension, steps, memory=1)
    assert_agree(fast, exact)
    regular, _ = drive(session, suspension, [2.0 / 2000] * 2000, memory=0)
    # the states at t = 2 s (x1, x2, v1, v2, deflection): the two clocks differ by about 1e-13 s
    for name in ("suspension_deflection", "x1", "x2", "v1", "v2"):
        i = OUTPUTS.index(name)
        assert fast[-1, i] == pytest.approx(regular[-1, i], rel=1e-9, abs=1e-12 * np.max(np.abs(regular[:, i])))


def test_a_tiny_step_moves_the_state_by_that_step(session):
    """A 1e-13 s step after 0.3 s of road: every state moves by its derivative times the step (x1 by
    v1 h, v1 by a1 h; the step's second-order terms are 1e-26)."""
    suspension = Suspension(mu=1.7, lambda_max=0.3, lambda_min=0.05)
    fmu = session.instantiate(suspension.as_dict())
    vr = session.vr
    refs = [vr[n] for n in ("x1", "x2", "v1", "v2", "body_acceleration")]
    t = 0.0
    for _ in range(300):
        fmu.setReal([vr["x0"]], [road(t + 5e-4)])
        fmu.doStep(t, 1e-3)
        t += 1e-3
    x1, x2, v1, v2, a1 = fmu.getReal(refs)
    h = 1e-13
    fmu.doStep(t, h)
    y1, y2, w1, _, _ = fmu.getReal(refs)
    # the differences carry the rounding of x and v (about 2e-18 and 1e-17 here): 1e-2 relative of v h, a h
    assert y1 - x1 == pytest.approx(v1 * h, rel=1e-2)
    assert y2 - x2 == pytest.approx(v2 * h, rel=1e-2)
    assert w1 - v1 == pytest.approx(a1 * h, rel=1e-2)
    session.free(fmu)


@pytest.mark.parametrize("step", [0.0, -0.0, -1e-3])
def test_a_non_positive_step_is_refused_alike_first_and_later(session, step):
    """The first doStep and a later one get the same fmi2Discard and the same message; the state stays."""
    messages = []
    for later in (False, True):
        fmu = session.instantiate(Suspension().as_dict())
        t = 0.0
        if later:
            for _ in range(3):
                fmu.setReal([session.vr["x0"]], [0.01])
                fmu.doStep(t, 1e-3)
                t += 1e-3
        before = fmu.getReal([session.vr["x1"], session.vr["v1"]])
        session.log.clear()
        with pytest.raises(Exception, match="discard"):
            fmu.doStep(t, step)
        assert fmu.getReal([session.vr["x1"], session.vr["v1"]]) == before
        messages.append([m.split("] ", 1)[-1] for m in session.log if "step size" in m])   # without the instance name
    assert messages[0] == messages[1] and len(messages[0]) == 1, messages
    assert f"communication step size = {step!r} s is not allowed; it must be finite and > 0" in messages[0][0]
