"""Every output right at every communication point, over the optimiser's whole box, through fmpy.

The box: c in [500, 3000] N s/m, lambda_max and lambda_min in [0, 0.5], mu in [1.05, 2].  The harness's
communication step is 1 ms; it holds 1, 2, 4 or 10 internal steps (internal_step 1, 0.5, 0.25, 0.1 ms).
Outputs are read as the harness reads them (the road set to its value at the communication point, the
value held over a step its midpoint value).  References, all independent of the code under test:

* passive: the exact steady-state response of the linear two-mass model (a direct 2x2 complex solve);
* AVS (no exact response exists): the model's own trajectory, (2 pi f)^2 times the first harmonic of x1
  for the first harmonic of body_acceleration, and on a class-C road the second difference of x1;
* the run at a quarter of the internal step.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fosusp_fmu.roads import HarmonicRoad, RandomRoad
from fosusp_fmu.suspension import Suspension
from test_fmu_accuracy import INDICES, two_mass_response

STEP = 1e-3
SUBSTEPS = (1, 2, 4, 10)
AMPLITUDE = 0.01


def harmonic_run(session, s: Suspension, f: float, substeps: int, outputs=INDICES + ("x1",)):
    """Steady-state first harmonics per unit road amplitude, and the run.

    The start-up transient decays over 25 periods or 3 s (c = 500 N s/m with a 160 kg inerter is the
    slowest: after 10 periods it still shifts the 1.2 Hz gain by 0.5 %, after 25 by 5e-5).
    """
    settle = max(3.0, 25.0 / f)
    periods = max(4, math.ceil(2.0 * f))
    n_settle = int(round(settle / STEP))
    n_measure = int(round(periods / f / STEP))
    road = HarmonicRoad(AMPLITUDE, f).sample_steps(STEP, (n_settle + n_measure) * STEP)
    result = session.run(s, road, numerics={"internal_step": STEP / substeps}, outputs=outputs)
    t = result.time[n_settle:-1]
    phasor = np.exp(-2j * math.pi * f * t)
    harmonics = {name: 2.0 * np.mean(result[name][n_settle:-1] * phasor) / AMPLITUDE
                 for name in outputs if name in INDICES + ("x1",)}
    return harmonics, result, n_settle


# corners and inner points of the box (passive: lambda_min = lambda_max)
PASSIVE_DESIGNS = [
    dict(c=500.0, mu=1.05, lambda_max=0.5), dict(c=3000.0, mu=1.05, lambda_max=0.5),
    dict(c=500.0, mu=1.5, lambda_max=0.5), dict(c=1500.0, mu=1.7, lambda_max=0.2),
    dict(c=500.0, mu=1.9, lambda_max=0.5), dict(c=3000.0, mu=1.99, lambda_max=0.3),
    dict(c=500.0, mu=2.0, lambda_max=0.5), dict(c=1500.0, mu=1.7, lambda_max=0.0),
]


# Tolerance 0.5 % of the exact amplitude.  Measured worst over these designs, frequencies and substep
# counts: 0.35 % (c 500, mu 1.5, lambda 0.5; from the held road's staircase and the trapezoidal
# rule's O(h^2) phase error; the first release was 3-10 % off at mu >= 1.9 with 2 substeps).
@pytest.mark.parametrize("design", PASSIVE_DESIGNS, ids=lambda d: "-".join(f"{k}{v:g}" for k, v in d.items()))
def test_passive_gains_match_the_exact_response_at_every_substep_count(session, design):
    s = Suspension(**design, lambda_min=design["lambda_max"], control=0)
    worst = 0.0
    for f in (1.2, 3.0, 10.0, 20.0):
        exact = two_mass_response(s, f)
        for n in SUBSTEPS:
            measured, _, _ = harmonic_run(session, s, f, n, outputs=INDICES)
            for name in INDICES:
                error = abs(abs(measured[name]) / abs(exact[name]) - 1.0)
                worst = max(worst, error)
                assert error < 5e-3, f"{name} at {f} Hz, {n} substeps: relative amplitude error {error:.2e}"
    print(f"{design}: worst {worst:.2e}")


AVS_DESIGNS = [
    dict(c=1500.0, mu=1.7, lambda_max=0.1, lambda_min=0.0), dict(c=1500.0, mu=1.99, lambda_max=0.3, lambda_min=0.1),
    dict(c=1500.0, mu=1.9, lambda_max=0.5, lambda_min=0.2), dict(c=500.0, mu=1.05, lambda_max=0.5, lambda_min=0.0),
    dict(c=3000.0, mu=1.5, lambda_max=0.5, lambda_min=0.0), dict(c=500.0, mu=2.0, lambda_max=0.5, lambda_min=0.1),
]
AVS_IDS = ["-".join(f"{k}{v:g}" for k, v in d.items()) for d in AVS_DESIGNS]


@pytest.mark.parametrize("design", AVS_DESIGNS, ids=AVS_IDS)
def test_avs_body_acceleration_is_the_trajectory_s_and_converges(session, design):
    """3 Hz, steady state.  (a) The first harmonic of body_acceleration within 0.5 % of (2 pi f)^2 times
    that of x1 at every substep count (measured at most 0.12 %; the first release was 26 % off at
    mu 1.99, 0.3/0.1).  (b) Every index's first harmonic within 1 % of the run at a quarter of the internal
    step (1 vs 4 and 2 vs 8 substeps; measured at most 0.2 %).  (c) Valve events per cycle change by less
    than 1.5x between those runs (measured: 4 per cycle at every step)."""
    s = Suspension(**design, control=1)
    f = 3.0
    runs = {}
    for n in (1, 2, 4, 8, 10):
        harmonics, result, n_settle = harmonic_run(session, s, f, n, outputs=INDICES + ("x1", "switch_count"))
        ba, trajectory = harmonics["body_acceleration"], -(2 * math.pi * f) ** 2 * harmonics["x1"]
        assert abs(abs(ba) / abs(trajectory) - 1.0) < 5e-3, (n, abs(ba), abs(trajectory))
        cycles = (result.time[-1] - result.time[n_settle]) * f
        events = (result["switch_count"][-1] - result["switch_count"][n_settle]) / cycles
        runs[n] = (harmonics, events)
    for coarse, fine in ((1, 4), (2, 8)):
        for name in INDICES:
            a, b = abs(runs[coarse][0][name]), abs(runs[fine][0][name])
            assert abs(a / b - 1.0) < 1e-2, (name, coarse, fine, a, b)
        ratio = runs[fine][1] / runs[coarse][1]
        assert 1 / 1.5 < ratio < 1.5, (coarse, fine, runs[coarse][1], runs[fine][1])
        assert runs[fine][1] <= 6.0  # at most two switches and two sliding entries per half cycle


@pytest.mark.parametrize("design", AVS_DESIGNS[:3] + AVS_DESIGNS[5:], ids=AVS_IDS[:3] + AVS_IDS[5:])
def test_class_c_body_acceleration_rms_is_the_trajectory_s(session, design):
    """Class-C road, 20 m/s, 12 s (RMS after 2 s): RMS of body_acceleration within 1 % of the RMS of x1's
    second difference over the communication step, at 1, 2, 4 and 10 substeps (measured at most 0.5 %; the
    first release was 12 % off at mu 1.9, 0.5/0.2).  The second difference is a triangle filter of the
    acceleration of half-width 1 ms, which accounts for most of the remaining gap."""
    s = Suspension(**design, control=1)
    road = RandomRoad("C", speed=20.0, seed=5).sample_steps(STEP, 12.0)
    start = int(round(2.0 / STEP))
    for n in SUBSTEPS:
        r = session.run(s, road, numerics={"internal_step": STEP / n}, outputs=("body_acceleration", "x1"))
        x1, ba = r["x1"], r["body_acceleration"]
        second = (x1[2:] - 2.0 * x1[1:-1] + x1[:-2]) / STEP ** 2
        rms_ba = np.sqrt(np.mean(ba[1:-1][start:] ** 2))
        rms_second = np.sqrt(np.mean(second[start:] ** 2))
        assert abs(rms_ba / rms_second - 1.0) < 1e-2, (n, rms_ba, rms_second)


@pytest.mark.parametrize("mu", [1.5, 1.9])
def test_real_valve_approaches_the_ideal_one_as_its_time_constant_shrinks(session, mu):
    """valve_time_constant 20, 5, 1 ms against 0 (ideal), 3 Hz: the first harmonic of body_acceleration
    approaches the ideal valve's; at 1 ms within 0.5 %.  The actual inertance stays within [b_min, b_max];
    the command is b_max or b_min, or while the valve slides at the equivalent inertance the inertance itself."""
    base = Suspension(mu=mu, lambda_max=0.5, lambda_min=0.2, control=1)
    ideal, _, _ = harmonic_run(session, base, 3.0, 2, outputs=INDICES)
    gaps = []
    for tau in (0.02, 0.005, 0.001):
        s = base.with_(valve_time_constant=tau)
        h, r, _ = harmonic_run(session, s, 3.0, 2, outputs=INDICES + ("inertance", "inertance_command",
                                                                       "valve_sliding"))
        gaps.append(abs(abs(h["body_acceleration"]) / abs(ideal["body_acceleration"]) - 1.0))
        assert np.all((r["inertance"] >= s.b_min - 1e-9) & (r["inertance"] <= s.b_max + 1e-9))
        sliding = r["valve_sliding"] == 1
        assert set(np.unique(r["inertance_command"][~sliding])) <= {s.b_min, s.b_max}
        assert np.array_equal(r["inertance_command"][sliding], r["inertance"][sliding])
    print(f"mu {mu}: body-acceleration gain gaps to the ideal valve at 20, 5, 1 ms: {gaps}")
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 5e-3, gaps


@settings(max_examples=12, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(c=st.floats(500.0, 3000.0), lambda_max=st.floats(0.0, 0.5), share=st.floats(0.0, 1.0),
       mu=st.one_of(st.floats(1.05, 2.0), st.just(2.0)), substeps=st.sampled_from(SUBSTEPS),
       control=st.sampled_from([0, 1]), seed=st.integers(0, 1000))
def test_any_design_in_the_box_gives_accelerations_of_its_own_trajectory(session, c, lambda_max, share, mu,
                                                                        substeps, control, seed):
    """A 6 s class-C run of any design in the box at any substep count: finite outputs, RMS of
    body_acceleration within 1.5 % of the RMS of x1's second difference (after 1 s; the shorter record
    leaves the triangle filter's gap less averaged than in the fixed-design test), the valve's inertance
    within [b_min, b_max] outside its sliding regime, and at most one valve event per substep."""
    s = Suspension(c=c, mu=mu, lambda_max=lambda_max, lambda_min=share * lambda_max, control=control)
    road = RandomRoad("C", speed=20.0, seed=seed).sample_steps(STEP, 6.0)
    r = session.run(s, road, numerics={"internal_step": STEP / substeps})
    for name, values in r.outputs.items():
        assert np.all(np.isfinite(values)), name
    start = int(round(1.0 / STEP))
    x1, ba = r["x1"], r["body_acceleration"]
    second = (x1[2:] - 2.0 * x1[1:-1] + x1[:-2]) / STEP ** 2
    rms_ba, rms_second = np.sqrt(np.mean(ba[1:-1][start:] ** 2)), np.sqrt(np.mean(second[start:] ** 2))
    assert abs(rms_ba / rms_second - 1.0) < 1.5e-2, (rms_ba, rms_second)
    held = r["valve_sliding"] == 0
    inertance = r["inertance"][held]
    assert np.all((inertance >= s.b_min - 1e-9) & (inertance <= s.b_max + 1e-9))
    assert r["switch_count"][-1] <= substeps * (r.time.size - 1)
