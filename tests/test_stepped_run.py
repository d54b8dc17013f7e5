"""The stepping API of a session: a run split at a saved state, restored (in the same instance, or serialised
and read back in a new one) and continued gives the uninterrupted run's bits, on both FMUs; refusals name the
method called and quote the FMU's own message."""
from __future__ import annotations

import numpy as np
import pytest

from fosusp_fmu.fmi.session import FmuError, FmuSession
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension

#: a switching design with a valve lag and fractional memory: the state holds more than the four states
SWITCHING = Suspension(mu=1.4, lambda_max=0.4, lambda_min=0.05, valve_time_constant=0.005)
ROAD = RandomRoad("C", seed=3).sample_steps(1e-3, 1.5)
SPLIT = 0.7   # s, a grid point


@pytest.fixture(scope="module", params=["native", "pythonfmu"])
def session(request):
    fmu = ensure_native_fmu() if request.param == "native" else ensure_fmu()
    with FmuSession(fmu) as s:
        yield s


def _joined(first, second):
    assert np.array_equal(np.concatenate((first.time, second.time)), ROAD.time)
    return {name: np.concatenate((first[name], second[name])) for name in first.outputs}


def _assert_same_bits(joined, whole):
    assert joined.keys() == whole.outputs.keys()
    for name in whole.outputs:
        assert joined[name].dtype == whole[name].dtype and np.array_equal(joined[name], whole[name]), name


def test_a_serialised_state_restored_in_a_new_instance_continues_bit_for_bit(session):
    """Run to 0.7 s, serialise, free the instance; a new instance reads the bytes back and runs to 1.5 s:
    every output at every point equals the uninterrupted run's (and the valve switched on the way)."""
    whole = session.run(SWITCHING, ROAD)
    with session.start(SWITCHING, ROAD) as run:
        first = run.advance(until=SPLIT)
        assert run.time == pytest.approx(SPLIT, abs=1e-12) and len(first.time) == 700
        data = run.serialize_state()
    with session.start(SWITCHING, ROAD) as run:
        run.set_state(run.deserialize_state(data))
        assert run.point == 700
        second = run.advance()
        assert run.finished
    _assert_same_bits(_joined(first, second), whole)
    assert whole["switch_count"][-1] > whole["switch_count"][700] > 0


def test_a_state_restored_in_the_same_instance_replays_the_same_bits(session):
    """get_state at 0.7 s, run to the end, set_state and run to the end again: the two continuations are equal."""
    with session.start(SWITCHING, ROAD) as run:
        run.advance(until=SPLIT)
        state = run.get_state()
        once = run.advance()
        run.set_state(state)
        run.free_state(state)
        again = run.advance()
    for name in once.outputs:
        assert np.array_equal(once[name], again[name]), name


def test_refusals_name_the_method_and_quote_the_fmu(session):
    with session.start(SWITCHING, ROAD) as run:
        with pytest.raises(ValueError, match=r"SteppedRun.advance: until = 0.0005 s is not allowed; it must be a "
                                             r"grid point"):
            run.advance(until=0.0005)
        run.advance(until=0.5)
        with pytest.raises(ValueError, match=r"SteppedRun.advance: until = 0.2 s lies before the time reached"):
            run.advance(until=0.2)
        with pytest.raises(ValueError, match="SteppedRun.deserialize_state: these bytes are not a state"):
            run.deserialize_state(b"not a state")
        forged = run.serialize_state()[:21] + b"\x00" * 16   # our header, then bytes the FMU did not write
        # the native FMU refuses them when reading them back, the pythonfmu FMU when restoring them
        with pytest.raises(FmuError, match=r"SteppedRun\.(deserialize|set)_state: fmi2\w+ failed with status "
                                           r"\d \(\w+\)\. -- FMU said: .*FMU state refused: the buffer of 16 bytes is "
                                           r"not a serialised state of this model"):
            run.set_state(run.deserialize_state(forged))
        with pytest.raises(RuntimeError, match="SteppedRun.advance: the FMU refused an earlier call"):
            run.advance()


def test_unknown_outputs_are_refused_with_the_valid_names(session):
    with pytest.raises(KeyError, match=r"FmuSession.run: the FMU has no output\(s\) \['body_accel'\]; its outputs "
                                       r"are: body_acceleration, suspension_deflection"):
        session.run(SWITCHING, ROAD, outputs=("body_accel",))


def test_runs_one_after_another_reuse_the_freed_wrapper_and_give_the_same_bits(session):
    """A freed instance's fmpy wrapper serves the next instance (its FMI functions are looked up once); the
    next run on it is the same as the first, and an instance alive beside it gets a wrapper of its own."""
    first = session.run(SWITCHING, ROAD)
    idle = list(session._idle)
    assert idle, "the freed instance's wrapper was not kept"
    second = session.run(SWITCHING, ROAD)
    assert session._idle == idle   # the same wrapper went out and came back
    _assert_same_bits({n: second[n] for n in second.outputs}, first)
    with session.start(SWITCHING, ROAD) as a, session.start(SWITCHING, ROAD) as b:
        assert a.fmu is not b.fmu
        for run in (a, b):
            result = run.advance()
            _assert_same_bits({n: result[n] for n in result.outputs}, first)
