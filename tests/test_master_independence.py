"""The same answer whatever the master: outputs continuous in the input's values, states that restore exactly,
time that follows the master, and the core's numerics near the ends of its range.

Masters differ in how they call an FMU: fmpy's ``simulate_fmu``, OMSimulator and the Compliance Checker
interpolate the input at accumulated times (a constant input jitters in its last bits), clip the last step to
the stop time (steps of 1e-13 s), accumulate time (t += h) or compute it (t0 + k h), roll back with
get/set FMU state.  Each test drives the model core (``QuarterCar``, no FMI) or both FMUs through fmpy the way
such a master does and compares with the undisturbed run.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from safoib_core.parameters import SuspensionParameters
from safoib_core.quarter_car import OUTPUT_NAMES, InputError, QuarterCar
from state_layout import Layout

STEP = 1e-3
REAL_OUTPUTS = [name for name in OUTPUT_NAMES if name not in ("inertance_state", "valve_sliding", "switch_count")]

#: the cases of the optimiser's box where switching and memory matter most, and the ordinary inerter
CASES = {
    "mu 1.7 lambda 0.3/0.1": dict(mu=1.7, lambda_max=0.3, lambda_min=0.1),
    "mu 1.95 lambda 0.5/0.2": dict(mu=1.95, lambda_max=0.5, lambda_min=0.2),
    "mu 2 lambda 0.3/0.1": dict(mu=2.0, lambda_max=0.3, lambda_min=0.1),
    "lagged valve mu 1.7": dict(mu=1.7, lambda_max=0.3, lambda_min=0.1, valve_time_constant=0.005),
}


def roads(n: int):
    """The three road kinds a master gives, sampled at step midpoints: a step, a 3 Hz harmonic, a rough random
    road (random walk of 1 mm steps)."""
    t = (np.arange(n) + 0.5) * STEP
    rng = np.random.default_rng(11)
    return {"step": np.where(t > 0.101, 0.01, 0.0), "harmonic": 0.01 * np.cos(2 * np.pi * 3.0 * t),
            "random": np.cumsum(1e-3 * rng.standard_normal(n))}


def run_core(params: dict, road: np.ndarray, durations=None) -> np.ndarray:
    """The outputs (real ones) after each step of the held road."""
    car = QuarterCar(SuspensionParameters(**params))
    rows = []
    for k, x0 in enumerate(road):
        car.advance(float(x0), STEP if durations is None else durations[k])
        values = car.output_values(float(x0))
        rows.append(values[:len(REAL_OUTPUTS)])
    return np.array(rows)


# --- continuity in the input -------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("kind", ["step", "harmonic", "random"])
@pytest.mark.parametrize("perturbation", ["ulp", "1e-12"])
def test_a_perturbed_input_moves_every_output_by_a_multiple_of_the_perturbation(case, kind, perturbation):
    """An input perturbed by one unit in the last place (or 1e-12 relative) at 30 random steps of 400 changes
    every output by at most 1e-6 of its peak.  Why the bound holds: the model is linear between valve events
    and the valve decides by the sign of continuous quantities, so a perturbation d moves the outputs by their
    sensitivity (below 1e3 per unit of road for these parameters) times d, about 1e-12 of the peak, and moves a
    switching instant by O(d); an output jumps only if a decision falls within O(d) of zero, which for d of
    1e-12 relative is a chance of about 1e-9 per decision.  (A valve that restarted its sensed road on any change
    of the input moved the inertance by its whole range and body_acceleration by 13 % of its peak here.)"""
    n = 400
    road = roads(n)[kind]
    rng = np.random.default_rng(5)
    perturbed = road.copy()
    for k in rng.choice(np.arange(100, n), 30, replace=False):
        perturbed[k] = (math.nextafter(road[k], math.inf) if perturbation == "ulp"
                        else road[k] * (1 + 1e-12) + 1e-15)
    reference, moved = run_core(CASES[case], road), run_core(CASES[case], perturbed)
    peak = np.max(np.abs(reference), axis=0) + 1e-300
    worst = np.max(np.abs(moved - reference), axis=0) / peak
    assert np.all(worst <= 1e-6), dict(zip(REAL_OUTPUTS, worst))


def test_a_held_value_changed_by_one_ulp_does_not_change_the_valve():
    """The measured case: the road stepped to 0.01 m at t = 0.101 s and held; at t = 0.150 s the held value is
    changed by one ulp.  The inertance, body acceleration and x1 agree to 1e-9 of their peaks (they differed by
    the whole inertance range, 13 % and 2.5 % when the valve reacted to "the input changed")."""
    params = dict(mu=1.7, lambda_max=0.1, lambda_min=0.0)
    road = roads(400)["step"]
    nudged = road.copy()
    nudged[150:] = math.nextafter(0.01, 1.0)
    a, b = run_core(params, road), run_core(params, nudged)
    for name in ("inertance", "body_acceleration", "x1"):
        i = REAL_OUTPUTS.index(name)
        assert np.max(np.abs(a[:, i] - b[:, i])) <= 1e-9 * np.max(np.abs(a[:, i])), name


@pytest.fixture(scope="module")
def both(session):
    """The pythonfmu FMU's session and the native FMU's session."""
    with FmuSession(ensure_native_fmu()) as native:
        yield {"pythonfmu": session, "native": native}


@pytest.mark.parametrize("packaging", ["pythonfmu", "native"])
def test_simulate_fmu_with_a_sparse_input_table_equals_a_dense_one(both, packaging):
    """fmpy's simulate_fmu interpolates its input table linearly at its accumulated times.  A table of 21 points
    (every 50 ms) and one of every 1 ms point of the same piecewise-linear road give the same outputs to 1e-9
    of their peaks, although the sparse table jitters the interpolated input in its last bits."""
    knots = np.linspace(0.0, 1.0, 21)
    values = 0.01 * np.sin(2 * np.pi * 3.0 * knots) + 0.004 * np.cos(2 * np.pi * 7.0 * knots)
    dense_t = np.arange(1001) * STEP
    tables = []
    for t in (knots, dense_t):
        table = np.zeros(len(t), dtype=[("time", float), ("x0", float)])
        table["time"], table["x0"] = t, np.interp(t, knots, values)
        tables.append(table)
    session = both[packaging]
    names = ["body_acceleration", "inertance", "x1", "wheel_dynamic_load"]
    results = [simulate_fmu(str(session.fmu_path), stop_time=1.0, output_interval=STEP, input=table, output=names,
                            start_values=dict(mu=1.9, lambda_max=0.4, lambda_min=0.1)) for table in tables]
    for name in names:
        peak = np.max(np.abs(results[1][name]))
        assert np.max(np.abs(results[0][name] - results[1][name])) <= 1e-9 * peak, name


# --- the road's derivative --------------------------------------------------------------------------------------
def test_a_linear_road_converges_to_its_exact_response_as_the_step_shrinks():
    """With the road's slope given (fmi2SetRealInputDerivatives), the model integrates the piecewise-linear road
    itself: passive, a ramp-and-hold road (0 to 10 mm over 50 ms, held), the state at t = 0.5 s from 1 ms and
    0.5 ms communication steps against a 0.0625 ms reference converges at second order (error ratio 3-5 per
    halving) and is below 1e-6 m at 1 ms; the held (staircase) input is first order in the road (ratio about 2)."""
    params = SuspensionParameters(control=0, mu=1.7, lambda_max=0.2, internal_step=1e-3)

    def x1_at_half_second(step: float, given: bool) -> float:
        car = QuarterCar(SuspensionParameters(**{**params.__dict__, "internal_step": min(step, 1e-3)}))
        for k in range(int(round(0.5 / step))):
            t = k * step
            x0 = min(t, 0.05) / 0.05 * 0.01
            slope = (0.01 / 0.05) if t < 0.05 - 1e-12 else 0.0
            car.advance(x0, step, slope if given else None)
        return car.x1

    reference = x1_at_half_second(6.25e-5, True)
    errors = [abs(x1_at_half_second(h, True) - reference) for h in (1e-3, 5e-4, 2.5e-4)]
    assert errors[0] < 1e-6 and 3.0 < errors[0] / errors[1] < 5.0 and 3.0 < errors[1] / errors[2] < 5.0, errors
    held = [abs(x1_at_half_second(h, False) - reference) for h in (1e-3, 5e-4)]
    assert held[0] > 10 * errors[0] and 1.5 < held[0] / held[1] < 2.5, held


def test_the_native_fmu_takes_the_road_derivative(both):
    """fmi2SetRealInputDerivatives (order 1) on the native FMU gives the core's linear-road step; a derivative
    holds for one step; a second-order derivative and a non-finite one are refused with a message."""
    native = both["native"]
    assert native.model_description.coSimulation.canInterpolateInputs
    fmu = native.instantiate({"mu": 1.7})
    car = QuarterCar(SuspensionParameters(mu=1.7))
    vr = native.vr["x0"]
    for k in range(50):
        x0, slope = 0.001 * k, 1.0 if k % 2 else 0.0
        fmu.setReal([vr], [x0])
        if k % 3:
            fmu.setRealInputDerivatives([vr], [1], [slope])
        fmu.doStep(k * STEP, STEP)
        car.align_time(k * STEP)
        car.advance(x0, STEP, slope if k % 3 else None)
        assert fmu.getReal([native.vr["x1"]]) == [car.x1]
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        fmu.setRealInputDerivatives([vr], [2], [0.0])
    assert any("derivative order 2 of x0 is not allowed" in m for m in native.log)


# --- restored states -------------------------------------------------------------------------------------------
def random_durations(rng, n: int):
    """A master's irregular steps: regular ones, short ones, clipped ones of 1e-13 s, (k+1) h - k h ones."""
    kinds = rng.integers(0, 5, n)
    base = rng.uniform(2e-4, 2e-3, n)
    return np.where(kinds == 0, STEP, np.where(kinds == 1, base, np.where(kinds == 2, 1e-13, np.where(
        kinds == 3, 1e-4, (np.arange(n) + 1) * STEP - np.arange(n) * STEP))))


@pytest.mark.parametrize("params", [dict(mu=1.6, lambda_max=0.3, lambda_min=0.05),
                                    dict(mu=1.6, lambda_max=0.3, lambda_min=0.05, fractional_memory=1),
                                    dict(mu=1.9, lambda_max=0.5, lambda_min=0.2, valve_time_constant=0.002),
                                    dict(mu=2.0, lambda_max=0.3), dict(control=0, mu=1.3, lambda_max=0.2)],
                         ids=["fast", "exact", "lagged", "mu 2", "passive"])
def test_a_restored_state_continues_bit_for_bit_after_any_steps(params):
    """After random step sequences (regular, short, 1e-13 s clipped, (k+1) h - k h; 5 seeds), saving, restoring
    and continuing gives bit for bit the run that was not restored, for both memories, every valve and mu = 2."""
    for seed in range(5):
        rng = np.random.default_rng(seed)
        durations = random_durations(rng, 120)
        road = 0.01 * np.sin(np.cumsum(durations) * 20.0)
        car = QuarterCar(SuspensionParameters(**params))
        for k in range(60):
            car.advance(road[k], durations[k])
        restored = QuarterCar(SuspensionParameters(**params))
        restored.set_state(car.get_state())
        for k in range(60, 120):
            car.advance(road[k], durations[k])
            restored.advance(road[k], durations[k])
            assert car.output_values(road[k]) == restored.output_values(road[k]), (seed, k)
        assert car.get_state() == restored.get_state()


@pytest.mark.parametrize("packaging", ["pythonfmu", "native"])
def test_the_reported_restore_case_continues_exactly_in_both_fmus(both, packaging):
    """10 steps of 1 ms, one of 1e-4 s, save, 100 steps of 1 ms: the same x1 with and without the restore
    (0.006442... against 0.006690... before), through fmpy's get/set and (de)serialise FMU state."""
    session = both[packaging]
    fmu = session.instantiate({"mu": 1.7, "lambda_max": 0.2})
    vr = session.vr
    t = 0.0
    for k in range(11):
        h = 1e-4 if k == 10 else STEP
        fmu.setReal([vr["x0"]], [0.01 * math.sin(30 * t)])
        fmu.doStep(t, h)
        t += h
    state = fmu.getFMUstate()
    serialised = fmu.serializeFMUstate(state)

    def continue_run():
        s = t
        out = []
        for _ in range(100):
            fmu.setReal([vr["x0"]], [0.01 * math.sin(30 * s)])
            fmu.doStep(s, STEP)
            s += STEP
            out.append(fmu.getReal([vr["x1"], vr["body_acceleration"], vr["inertance"]]))
        return out

    first = continue_run()
    fmu.setFMUstate(state)
    assert continue_run() == first
    restored = fmu.deSerializeFMUstate(serialised)
    fmu.setFMUstate(restored)
    assert continue_run() == first


@pytest.mark.parametrize("packaging", ["pythonfmu", "native"])
@pytest.mark.parametrize("params", [dict(mu=1.6, lambda_max=0.3, lambda_min=0.05),
                                    dict(mu=1.9, lambda_max=0.5, lambda_min=0.2, valve_time_constant=0.002),
                                    dict(mu=1.5, lambda_max=0.2, fractional_memory=1)],
                         ids=["fast", "lagged", "exact"])
def test_both_fmus_continue_a_restored_state_bit_for_bit_over_random_steps(both, packaging, params):
    """Through fmpy: random step sequences (3 seeds), the state got and serialised midway; the run continued, then
    set back (get/set) and continued again, then deserialised and continued again: all three continuations
    equal bit for bit, every Real output compared."""
    session = both[packaging]
    real_vrs = [session.vr[name] for name in REAL_OUTPUTS]
    for seed in range(3):
        rng = np.random.default_rng(100 + seed)
        durations = random_durations(rng, 80)
        times = np.concatenate([[0.0], np.cumsum(durations)])
        fmu = session.instantiate(params)
        for k in range(40):
            fmu.setReal([session.vr["x0"]], [0.01 * math.sin(20 * times[k])])
            fmu.doStep(times[k], durations[k])
        state = fmu.getFMUstate()
        serialised = fmu.serializeFMUstate(state)

        def continue_run():
            out = []
            for k in range(40, 80):
                fmu.setReal([session.vr["x0"]], [0.01 * math.sin(20 * times[k])])
                fmu.doStep(times[k], durations[k])
                out.append(fmu.getReal(real_vrs))
            return out

        first = continue_run()
        fmu.setFMUstate(state)
        assert continue_run() == first, seed
        restored = fmu.deSerializeFMUstate(serialised)
        fmu.setFMUstate(restored)
        assert continue_run() == first, seed


def test_a_state_saved_between_parameter_sets_restores():
    """Parameters set one at a time (lambda_min = 0.5 before lambda_max): the state saved in between holds a set
    that is not yet valid as a whole; it restores (each value is allowed), and the whole set is checked once the
    model is built."""
    from safoib_core.parameters import NAMES
    from safoib_core.quarter_car import restore_state, save_state
    import ctypes

    values = dict(SuspensionParameters().__dict__, lambda_min=0.5)
    array = (ctypes.c_double * len(NAMES))(*(float(values[name]) for name in NAMES))
    restored = restore_state(save_state(array, None, 0.0, 0.0, 0))
    assert restored[0]["lambda_min"] == 0.5 and restored[1] is None and restored[2:5] == (0.0, 0.0, 0)


def test_a_step_too_short_to_advance_the_time_is_refused_and_the_state_still_restores():
    """A 1e-22 s step at t = 0.02 s cannot advance the time (it made two ages of the fast memory equal, and the
    state saved after it was refused): it is refused with a message, and the state restores as before."""
    car = QuarterCar(SuspensionParameters(mu=1.5, lambda_max=0.2))
    for k in range(20):
        car.advance(0.001 * k, STEP)
    car.advance(0.02, 1e-6)   # a short substep: the fast memory holds recent intervals
    with pytest.raises(InputError, match="too short to advance the time"):
        car.advance(0.02, 1e-22)
    other = QuarterCar(SuspensionParameters(mu=1.5, lambda_max=0.2))
    other.set_state(car.get_state())
    assert other.get_state() == car.get_state()


@pytest.mark.parametrize("packaging", ["pythonfmu", "native"])
def test_a_non_finite_input_is_refused_where_it_enters(both, packaging):
    """fmi2SetReal of x0 = NaN is refused with the core's message (so no saved state ever holds it)."""
    from fmpy.fmi1 import FMICallException

    session = both[packaging]
    fmu = session.instantiate({})
    with pytest.raises(FMICallException):
        fmu.setReal([session.vr["x0"]], [math.nan])
    assert any("road input x0 = nan is not allowed; it must be a finite number [m]" in m for m in session.log)


# --- time ------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("start, step", [(0.0, 1e-3), (4483.0, 1e-4), (1e6, 1e-3)])
def test_a_master_computing_t0_plus_k_h_or_summing_is_always_accepted(start, step):
    """1e5 steps of a master computing t0 + k h, and of one summing t += h: every step accepted, the model's
    time equal to the master's before each step (it takes the master's clock within a millionth of the step
    plus 4 ulp).  A model that summed its own time drifted 4.5e-6 s from t0 + k h by t = 4483 s at 1e-4 s
    and then refused every step."""
    params = SuspensionParameters(control=0, internal_step=step)
    computed, summed = QuarterCar(params, start_time=start), QuarterCar(params, start_time=start)
    t = start
    for k in range(100_000):
        computed.align_time(start + k * step)
        assert computed.time == start + k * step
        computed.advance(0.0, step)
        summed.align_time(t)
        summed.advance(0.0, step)
        t += step
    assert summed.time == t


def test_the_time_check_is_relative_to_the_step():
    """At t = 1e9 s a current time 0.9 s off is refused (a tolerance relative to |t| took it); at 1e300 a 1e-3 s
    step that cannot advance the time is refused; a subnormal step is refused as too short to carry."""
    car = QuarterCar(SuspensionParameters(control=0), start_time=1e9)
    car.advance(0.0, 1e-3)
    with pytest.raises(InputError, match="but the FMU is at"):
        car.align_time(1e9 + 1e-3 + 0.9)
    far = QuarterCar(SuspensionParameters(control=0), start_time=1e300)
    with pytest.raises(InputError, match="too short to advance the time"):
        far.advance(0.0, 1e-3)
    with pytest.raises(InputError, match="too short to carry"):
        QuarterCar(SuspensionParameters(control=0)).advance(0.0, 5e-324)


def test_outputs_after_a_new_input_depend_on_the_state_only():
    """The same state reached by one 1 ms step or by (1 ms - 1e-13) + 1e-13: after x0 is raised by 1 mm the
    outputs agree to 1e-8 relative (the inerter force was -27.36 N against -16.32 N when the jump was weighted
    with the last substep's length)."""
    for mu in (1.7, 1.95):
        params = SuspensionParameters(mu=mu, lambda_max=0.3, lambda_min=0.1)
        one, two = QuarterCar(params), QuarterCar(params)
        for k in range(30):
            x0 = 0.01 * math.sin(0.2 * k)
            one.advance(x0, STEP)
            if k == 29:
                two.advance(x0, STEP - 1e-13)
                two.advance(x0, 1e-13)
            else:
                two.advance(x0, STEP)
        new = 0.01 * math.sin(0.2 * 29) + 1e-3
        assert np.allclose(one.output_values(new)[:12], two.output_values(new)[:12], rtol=1e-8, atol=1e-12), mu


# --- the lagged valve as its time constant goes to 0 -------------------------------------------------------------
def test_the_lagged_valve_tends_to_the_ideal_valve():
    """3 Hz, 10 mm, mu 1.7, lambda 0.5/0.2: the RMS of body acceleration and the valve-event count of the lagged
    valve approach the ideal valve's as the time constant shrinks (within 1 % and 10 % at 1e-6 s; a lagged valve
    without a sliding regime counted 434 events against 50 and was 11 % of the peak apart)."""
    n = 1000
    road = roads(n)["harmonic"]
    ideal = dict(mu=1.7, lambda_max=0.5, lambda_min=0.2)

    def run(tau):
        car = QuarterCar(SuspensionParameters(**ideal, valve_time_constant=tau))
        ba = []
        for x0 in road:
            car.advance(float(x0), STEP)
            ba.append(car.output_values(float(x0))[0])
        return np.sqrt(np.mean(np.square(ba[300:]))), car.switch_count

    rms, events = run(0.0)
    gaps = []
    for tau in (1e-3, 1e-4, 1e-6):
        r, e = run(tau)
        gaps.append((abs(r / rms - 1), abs(e - events) / events))
    assert gaps[-1][0] < 0.01 and gaps[-1][1] <= 0.1, gaps
    assert gaps[-1][0] <= gaps[0][0] + 1e-3, gaps


# --- the kernel near the ends of mu's range ------------------------------------------------------------------------
@pytest.mark.parametrize("mu", [1.000001, 1.5, 1.9999999])
def test_the_kernel_meets_its_tolerance_near_mu_1_and_mu_2(mu):
    """The sum of exponentials against the exact kernel tau^-alpha / Gamma(1 - alpha), alpha = mu - 1, evaluated
    in 50-digit arithmetic (mpmath), on [h/64, 3600 s] for h = 5e-4 s: within 3x its tolerance 1e-10 (it missed
    by 9.7x at mu = 1.9999999 and had a floor of 7.6e-11 at mu = 1.000001); and the exact memory's interval
    moments within 1e-12 of the 50-digit ones (I0 relative; I1 against I0 times the length; I1 was 2.4e-3 off at
    mu = 2 - 1e-12)."""
    mpmath = pytest.importorskip("mpmath")
    from safoib_core.fractional_memory import SoeKernel, interval_moments

    mpmath.mp.dps = 50
    alpha = mu - 1.0
    kernel = SoeKernel.build(alpha, 5e-4 / 64, 3600.0, 1e-10)
    taus = np.geomspace(5e-4 / 64, 3600.0, 200)
    exact = np.array([float(mpmath.mpf(t) ** (-mpmath.mpf(alpha)) / mpmath.gamma(1 - mpmath.mpf(alpha)))
                      for t in taus])
    assert np.max(np.abs(kernel(taus) / exact - 1)) <= 3e-10
    for a in (alpha, 1.0 - 1e-12):
        for near, length in ((0.0, 5e-4), (5e-4, 5e-4), (0.3, 1e-3)):
            # the moments' closed forms in 50-digit arithmetic (no cancellation left at that precision)
            A, lo = mpmath.mpf(a), mpmath.mpf(near)
            hi = lo + mpmath.mpf(length)
            mid, a1 = (lo + hi) / 2, 1 - A
            i0 = (hi ** a1 - lo ** a1) / (a1 * mpmath.gamma(a1))
            i1 = (mid * (hi ** a1 - lo ** a1) / a1 - (hi ** (2 - A) - lo ** (2 - A)) / (2 - A)) / mpmath.gamma(a1)
            got = interval_moments(a, near, length)
            assert abs(got[0] / float(i0) - 1) <= 1e-12, (a, near, length)
            # I1 weighs the slope: an interval's contribution is I0 sigma + I1 kappa, kappa ~ sigma / length, so
            # its error counts against I0 length (near mu = 1 I1 itself is O(mu - 1) and keeps fewer digits)
            assert abs(got[1] - float(i1)) <= 1e-13 * float(i0) * length, (a, near, length)


# --- forged states ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("params", [dict(mu=1.6, lambda_max=0.3, lambda_min=0.05),
                                    dict(mu=1.9, lambda_max=0.5, lambda_min=0.2, valve_time_constant=0.002),
                                    dict(mu=2.0, lambda_max=0.3), dict(control=0, mu=1.3, lambda_max=0.2),
                                    dict(mu=1.4, lambda_max=0.2, fractional_memory=1)],
                         ids=["fast", "lagged", "mu 2", "passive", "exact"])
def test_a_forged_state_is_refused_or_gives_finite_outputs(params):
    """1000 states forged from a real one (each with 1-3 of its doubles after the header replaced by extreme,
    tiny, negative, subnormal or random values, the checksum recomputed): each is refused with a message, or
    restores to finite outputs, and its next step is taken with finite outputs or refused as divergent; nothing
    non-finite is ever reported as a good state (before, 1506 of 9052 such states were)."""
    from safoib_core.quarter_car import DivergenceError, StateError

    rng = np.random.default_rng(7)
    car = QuarterCar(SuspensionParameters(**params))
    for k in range(30):
        car.advance(0.01 * math.sin(0.4 * k), STEP if k % 7 else 1e-6)
    blob = car.get_state()
    header = 36 + 8 * 14 + 8 * 3 + 8   # magic .. parameters, x0, slope, start, phase and has-model
    positions = np.arange(header, len(blob) - 8 - 7, 4)
    choices = [0.0, -0.0, 1e300, -1e300, 1e-300, 5e-324, -1.0, 1e10, math.nan, math.inf]
    refused = accepted = 0
    for _ in range(1000):
        forged = bytearray(blob[:-8])
        for offset in rng.choice(positions, rng.integers(1, 4), replace=False):
            value = choices[rng.integers(len(choices))] if rng.random() < 0.7 else rng.standard_normal() * 10.0 ** rng.integers(-20, 20)
            forged[offset:offset + 8] = np.float64(value).tobytes()
        other = QuarterCar(SuspensionParameters(**params))
        try:
            other.set_state(Layout(bytes(forged) + bytes(8)).sealed())
        except StateError as exc:
            assert str(exc), "a refusal says why"
            refused += 1
            continue
        accepted += 1
        assert all(math.isfinite(v) for v in other.output_values(other.x0)), "finite outputs after a restore"
        try:
            other.advance(0.0, STEP)
        except (DivergenceError, InputError):
            continue
        assert all(math.isfinite(v) for v in other.output_values(0.0)), "finite outputs after a step"
    assert refused > 100 and accepted > 10, (refused, accepted)
