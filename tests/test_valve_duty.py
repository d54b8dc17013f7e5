"""Valve duty: a synthetic constant-rate valve (exact answers) and a real AVS run of the FMU."""
from __future__ import annotations

import numpy as np
import pytest

from fosusp_fmu.fmi.session import INTEGER_OUTPUT_NAMES, OUTPUT_NAMES
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension
from fosusp_fmu.indices.valve_duty import VALVE_OUTPUTS, valve_duty

B_MAX, B_MIN = 32.0, 4.0


def cyclic_valve(cycles: int, step: float = 1e-3) -> dict:
    """A valve repeating: 3 steps at b_max, 2 at b_min, 5 sliding (inertance rising b_min -> b_max).

    Per 10-step cycle: 3 events (b_max -> b_min, b_min -> sliding, sliding -> b_max) and a travel of
    2 (b_max - b_min) (the jump down, then the slide back up).
    """
    n = 10 * cycles + 1  # whole cycles and the first sample of the next one
    slide = B_MIN + (B_MAX - B_MIN) * np.arange(1, 6) / 5.0
    inertance = np.resize(np.concatenate(([B_MAX] * 3, [B_MIN] * 2, slide)), n)
    state = np.resize([1, 1, 1, 0, 0, 0, 0, 0, 0, 0], n)
    sliding = np.resize([0, 0, 0, 0, 0, 1, 1, 1, 1, 1], n)
    events = np.resize([1, 0, 0, 1, 0, 1, 0, 0, 0, 0], n)  # counted where the new mode first appears
    events[0] = 0  # the start is no event
    return {"time": step * np.arange(n), "switch_count": np.cumsum(events), "inertance_state": state,
            "valve_sliding": sliding, "inertance": inertance}


def test_constant_rate_valve_gives_the_exact_duty():
    cycles = 200
    duty = valve_duty(cyclic_valve(cycles))
    assert duty.duration == pytest.approx(cycles * 10e-3, rel=1e-12)
    assert duty.events_per_second == pytest.approx(300.0, rel=1e-12)  # 3 events per 10 ms
    assert duty.fraction_at_b_max == pytest.approx(0.3, rel=1e-12)
    assert duty.fraction_at_b_min == pytest.approx(0.2, rel=1e-12)
    assert duty.fraction_sliding == pytest.approx(0.5, rel=1e-12)
    assert duty.travel == pytest.approx(cycles * 2.0 * (B_MAX - B_MIN), rel=1e-12)
    assert duty.travel_per_second == pytest.approx(200.0 * (B_MAX - B_MIN), rel=1e-12)
    # a transient of whole cycles leaves the rates and fractions unchanged
    later = valve_duty(cyclic_valve(cycles), transient=0.5)
    assert later.events_per_second == pytest.approx(300.0, rel=1e-12)
    assert later.fraction_sliding == pytest.approx(0.5, rel=1e-12)


def test_avs_run_of_the_fmu(session):
    """5 s of the default SA-FOIB (AVS) on a class-C road: the duty agrees with the sampled outputs."""
    s = Suspension()
    outputs = tuple(o for o in OUTPUT_NAMES + INTEGER_OUTPUT_NAMES if o in session.vr)  # a newer FMU may add more
    result = session.run(s, RandomRoad("C", speed=20.0, seed=2).sample_steps(1e-3, 5.0), outputs=outputs)
    series = {"time": result.time, **result.outputs}
    duty = valve_duty(series, transient=1.0)
    assert duty.fraction_at_b_max + duty.fraction_at_b_min + duty.fraction_sliding == pytest.approx(1.0, rel=1e-12)
    keep = result.time >= 1.0
    state, sliding, inertance = (np.asarray(series[name])[keep] for name in VALVE_OUTPUTS[1:])
    # the AVS valve works: it spends time in both positions, and the count covers at least the events
    # seen between samples (direct b_max <-> b_min switches and entries into sliding; the FMU also counts
    # events inside a step)
    assert 0.0 < duty.fraction_at_b_max < 1.0 and duty.fraction_at_b_min > 0.0
    before, after = slice(None, -1), slice(1, None)
    direct = (sliding[before] == 0) & (sliding[after] == 0) & (state[before] != state[after])
    entering = (sliding[before] == 0) & (sliding[after] == 1)
    observed = np.count_nonzero(direct) + np.count_nonzero(entering)
    assert duty.events_per_second * duty.duration >= observed > 0
    # an ideal valve (no time constant) sits exactly on b_max or b_min outside the sliding regime
    assert np.all(inertance[(state == 1)] == s.b_max)
    assert np.all(inertance[(state == 0) & (sliding == 0)] == s.b_min)
    assert duty.travel >= np.count_nonzero(direct) * (s.b_max - s.b_min)


def test_bad_series_are_refused():
    series = cyclic_valve(3)
    with pytest.raises(KeyError, match="valve_sliding"):
        valve_duty({k: v for k, v in series.items() if k != "valve_sliding"})
    bad = dict(series, valve_sliding=2 * series["valve_sliding"])
    with pytest.raises(ValueError, match="valve_sliding must be 0 or 1"):
        valve_duty(bad)
    both = dict(series, valve_sliding=np.ones_like(series["valve_sliding"]))
    with pytest.raises(ValueError, match="both 1"):
        valve_duty(both)
    with pytest.raises(ValueError, match="transient"):
        valve_duty(series, transient=1.0)
    with pytest.raises(ValueError, match="transient"):
        valve_duty(series, transient=-1.0)
