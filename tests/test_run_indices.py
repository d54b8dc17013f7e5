"""Every index of a run at once: the same numbers as each index's own function."""
from __future__ import annotations

import json

import pytest

from fosusp_fmu.indices.comfort import comfort_indices
from fosusp_fmu.indices import INDICES, index_rms, run_indices
from fosusp_fmu.indices.road_holding import road_holding
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension
from fosusp_fmu.indices.valve_duty import valve_duty

TRANSIENT = 4.0


@pytest.fixture(scope="module")
def avs_series(session):
    result = session.run(Suspension(), RandomRoad("C", speed=20.0, seed=4).sample_steps(1e-3, 8.0))
    return {"time": result.time, **result.outputs}


def test_run_indices_gathers_every_index(avs_series):
    s = Suspension()
    every = run_indices(avs_series, s, TRANSIENT)
    t = avs_series["time"]
    assert every.rms == index_rms(avs_series, TRANSIENT)
    assert every.comfort == comfort_indices(t, avs_series["body_acceleration"], TRANSIENT)
    assert every.road_holding == road_holding(t, avs_series["wheel_dynamic_load"], s, TRANSIENT)
    assert every.valve == valve_duty(avs_series, TRANSIENT)
    as_dict = json.loads(json.dumps(every.as_dict()))
    assert as_dict["comfort"]["a_w"] == every.comfort.a_w and as_dict["valve"]["travel"] == every.valve.travel
    text = "\n".join(every.lines())
    assert f"a_w {every.comfort.a_w:.4g} m/s^2 ({every.comfort.reaction})" in text
    assert f"{every.valve.events_per_second:.4g} events/s" in text


def test_run_without_valve_outputs_has_no_valve_duty(avs_series):
    only_indices = {name: avs_series[name] for name in ("time", *INDICES)}
    every = run_indices(only_indices, Suspension(), TRANSIENT)
    assert every.valve is None and every.as_dict()["valve"] is None
    assert len(every.lines()) == 2
