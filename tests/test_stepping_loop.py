"""The harness's compiled stepping loop against its Python loop: the same bits, the same errors, the same
progress and Ctrl-C points (at its own interval), on both FMUs; the Python loop where the library is missing
or stale."""
from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

from fosusp_fmu.fmi import stepping
from fosusp_fmu.fmi.session import INTEGER_OUTPUT_NAMES, FmuError, FmuSession
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu
from fosusp_fmu.packaging.stepping_loop import SOURCE, build_stepping_loop, host_platform, library_suffix
from fosusp_fmu.packaging.zig_cc import compile_library
from fosusp_fmu.packaging.native_fmu import fmi_headers
from fosusp_fmu.performance import INDICES
from fosusp_fmu.roads import RandomRoad, RoadSamples
from fosusp_fmu.suspension import Suspension

SWITCHING = Suspension(mu=1.4, lambda_max=0.4, lambda_min=0.05, valve_time_constant=0.005)


@pytest.fixture(scope="module")
def compiled_loop():
    build_stepping_loop()
    library = stepping.load_compiled_loop()
    assert library is not None, "the freshly built stepping loop was refused"
    return library


@pytest.fixture(scope="module", params=["native", "pythonfmu"])
def sessions(request, compiled_loop):
    """(compiled-loop session, Python-loop session) of one FMU."""
    fmu = ensure_native_fmu() if request.param == "native" else ensure_fmu()
    with FmuSession(fmu, stepping="compiled") as compiled, FmuSession(fmu, stepping="python") as python:
        yield compiled, python


@pytest.mark.parametrize("outputs", [None, INDICES, INTEGER_OUTPUT_NAMES], ids=["every", "indices", "integers"])
def test_the_compiled_loop_gives_the_python_loops_bits(sessions, outputs):
    """A switching design with a valve lag on 2.5 s of class-C road at 1 ms (2500 steps: blocks of 1000 and a
    partial one): every output equal bit for bit, Real and Integer, whatever outputs are read."""
    compiled, python = sessions
    road = RandomRoad("C", seed=4).sample_steps(1e-3, 2.5)
    kwargs = {} if outputs is None else {"outputs": outputs}
    a = compiled.run(SWITCHING, road, numerics={"internal_step": 2.5e-4}, **kwargs)
    b = python.run(SWITCHING, road, numerics={"internal_step": 2.5e-4}, **kwargs)
    assert a.outputs.keys() == b.outputs.keys() and len(a.time) == 2501
    for name in a.outputs:
        assert a[name].dtype == b[name].dtype and np.array_equal(a[name], b[name]), name
    if "switch_count" in a.outputs:
        assert a["switch_count"][-1] > 0   # the design switches: the comparison covers the switching path


def _failing_road(where: str) -> RoadSamples:
    road = RandomRoad("C", seed=1).sample_steps(1e-3, 1.5)
    value, midpoint = road.value.copy(), road.midpoint.copy()
    if where == "point":
        value[1234] = np.nan        # refused by fmi2SetReal at t = 1.234 s
    else:
        midpoint[1234] = 5e3        # beyond |x0| <= 1e3 m: the step from t = 1.234 s is discarded
    return RoadSamples(road.time, value, midpoint)


@pytest.mark.parametrize("where", ["point", "step"])
def test_a_refused_call_raises_the_same_error_from_both_loops(sessions, where):
    """The failed group of calls, its time, its status and the FMU's logged message: the same text.  The
    instance is then freed without fmi2Terminate (fmi2Error allows nothing else) or abandoned (fmi2Fatal,
    pythonfmu's refusal of a non-finite input, allows nothing at all), and the session goes on."""
    messages = []
    for session in sessions:
        with pytest.raises(FmuError) as caught:
            session.run(Suspension(), _failing_road(where))
        # the instance names and unpack folders differ
        messages.append(re.sub(r"\[fosusp\d+\]|resources [^)]*", "#", str(caught.value)))
    assert messages[0] == messages[1]
    assert messages[0].startswith("FmuSession.run: setting x0 or reading the outputs at t = 1.234 s failed: status"
                                  if where == "point" else "FmuSession.run: doStep at t = 1.234 s failed: status"), \
        messages[0]
    assert "FMU said: no message logged" not in messages[0]
    for session in sessions:   # the refused instance was freed (or, after fmi2Fatal, abandoned): runs go on
        assert len(session.run(Suspension(), RandomRoad("C", seed=1).sample_steps(1e-3, 0.5)).time) == 501


def test_progress_comes_every_block_and_at_the_end_with_the_compiled_loop(sessions):
    compiled, _ = sessions
    seen = []
    compiled.after_steps = seen.append
    try:
        road = RandomRoad("C", seed=2).sample_steps(1e-3, 2.5)
        compiled.run(Suspension(), road, outputs=INDICES)
    finally:
        del compiled.after_steps
    assert compiled.report_every == stepping.COMPILED_REPORT_EVERY
    assert seen == pytest.approx([1.0, 2.0, 2.5], abs=1e-12)


def test_the_python_loop_runs_where_the_library_is_missing_or_built_from_other_sources(tmp_path, compiled_loop):
    assert stepping.load_compiled_loop(tmp_path / "missing.so") is None
    stale = tmp_path / ("stale" + library_suffix())
    compile_library([SOURCE], stale, host_platform(), include=[fmi_headers()],
                    defines={"FOSUSP_SOURCE_DIGEST": '"0000"'})
    assert stepping.load_compiled_loop(stale) is None
    copy = tmp_path / ("current" + library_suffix())
    shutil.copy2(stepping.LIBRARY, copy)
    assert stepping.load_compiled_loop(copy) is not None


def test_stepping_choices_are_checked(monkeypatch):
    with pytest.raises(ValueError, match=r"stepping = 'c' is not allowed; allowed: 'auto', 'compiled', 'python'"):
        FmuSession(ensure_native_fmu(), stepping="c")
    monkeypatch.setattr("fosusp_fmu.fmi.session.load_compiled_loop", lambda: None)   # as if missing
    with pytest.raises(RuntimeError, match="run `fosusp build`"):
        FmuSession(ensure_native_fmu(), stepping="compiled")
    with FmuSession(ensure_native_fmu()) as session:   # auto: the Python loop
        assert session.compiled_loop is None and session.report_every == stepping.REPORT_EVERY


def test_ctrl_c_stops_a_compiled_run_between_two_blocks_and_the_session_goes_on(compiled_loop):
    from fosusp_fmu.fmi.interruptible import InterruptibleSession
    from fosusp_fmu.fmi.interrupts import GUARD, Interrupted

    road = RandomRoad("C", seed=3).sample_steps(1e-3, 4.0)

    def interrupt_at_the_second_report(t):
        if t > 1.5:
            GUARD.requested = True

    with InterruptibleSession(ensure_native_fmu(), on_step=interrupt_at_the_second_report,
                              stepping="compiled") as session:
        try:
            with pytest.raises(Interrupted, match=r"interrupted at t = 2 s"):
                session.run(Suspension(), road)
        finally:
            GUARD.requested = GUARD.raised = False
        session.on_step = None
        again = session.run(Suspension(), road)   # the stopped instance was freed
    assert len(again.time) == 4001
