"""The quarter-car core without FMI: parameters, input checks, grid independence, energy of the AVS law."""
from __future__ import annotations

import math
import re
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from safoib_core.parameters import PARAMETERS, ParameterError, SuspensionParameters
from safoib_core.quarter_car import OUTPUT_NAMES, InputError, QuarterCar
from state_layout import Layout, edited


def test_parameter_table_and_dataclass_agree():
    assert [f.name for f in fields(SuspensionParameters)] == [p.name for p in PARAMETERS]
    defaults = SuspensionParameters()
    for spec in PARAMETERS:
        assert getattr(defaults, spec.name) == spec.default, spec.name


@pytest.mark.parametrize("spec", PARAMETERS, ids=lambda spec: spec.name)
def test_each_allowed_text_states_the_range_the_core_enforces(spec):
    """The allowed text of every parameter (written out once in the core's table, quoted by every message)
    is its range: the bounds as %.10g writes them, each end open or closed as the check treats it; the check
    accepts the closed bounds and the default, and refuses the next double beyond each bound."""
    if spec.integer:
        assert spec.allowed() == " or ".join(f"{k} ({label})" for k, label in spec.choices.items())
        assert sorted(spec.choices) == list(range(int(spec.low), int(spec.high) + 1))
        spec.check(spec.default)
        for value in (spec.low - 1, spec.high + 1):
            with pytest.raises(ParameterError, match=re.escape(spec.allowed())):
                spec.check(int(value))
        return
    low_sign, high_sign = ("<" if spec.low_open else "<="), ("<" if spec.high_open else "<=")
    assert spec.allowed() == f"{spec.low:.10g} {low_sign} {spec.name} {high_sign} {spec.high:.10g} (finite)"
    spec.check(spec.default)
    for bound, is_open, beyond in ((spec.low, spec.low_open, -math.inf), (spec.high, spec.high_open, math.inf)):
        if not is_open:
            spec.check(bound)
        outside = bound if is_open else float(np.nextafter(bound, beyond))
        with pytest.raises(ParameterError, match=re.escape(f"allowed: {spec.allowed()}")):
            spec.check(outside)


@pytest.mark.parametrize("changes, text", [
    ({"mu": 2.5}, "mu = 2.5 is not allowed; allowed: 1.000001 <= mu <= 2"),
    ({"mu": 1.0}, "mu = 1.0 is not allowed"),
    ({"m2": 0.0}, "m2 = 0.0 is not allowed; allowed: 0.001 <= m2"),
    ({"c": -1.0}, "c = -1.0 is not allowed; allowed: 0 <= c"),
    ({"kt": math.inf}, "kt = inf is not allowed"),
    ({"lambda_min": 0.3}, "lambda_min = 0.3 exceeds lambda_max = 0.1"),
    ({"control": 2}, "control = 2 is not allowed; allowed: 0 (passive) or 1 (AVS)"),
    ({"fractional_memory": 0.5}, "fractional_memory = 0.5 is not allowed"),
])
def test_invalid_parameters_name_the_value_and_the_range(changes, text):
    with pytest.raises(ParameterError, match=text.replace("(", r"\(").replace(")", r"\)")):
        SuspensionParameters(**changes)


BAD_CALLS = [(math.nan, 1e-3, "x0 = nan"), (0.0, 0.0, "step size = 0.0"), (0.0, -0.0, "step size = -0.0"),
             (0.0, -1.0, "step size = -1.0"), (0.0, math.inf, "step size = inf"), (0.0, math.nan, "step size = nan"),
             (0.0, 1e5, "more than 1e7")]


@pytest.mark.parametrize("first", [True, False])
def test_bad_input_or_step_is_refused_and_leaves_the_state_unchanged(first):
    """The same refusal whether the call is the first one or follows steps (of the same length or another)."""
    for x0, step, text in BAD_CALLS:
        car = QuarterCar(SuspensionParameters())
        if not first:
            car.advance(0.01, 0.01)
        before = car.get_state()
        with pytest.raises(InputError, match=text):
            car.advance(x0, step)
        assert car.get_state() == before
        with pytest.raises(InputError, match=text):   # and again: a refused length is never taken as planned
            car.advance(x0, step)
        assert car.get_state() == before


def test_cutting_a_held_input_differently_gives_the_same_state():
    """10 ms held values advanced as one call or as 1 ms calls give the same substeps and the same numbers
    (1e-12 relative: the memory blocks differ, so sums are ordered differently) for the passive valve.  The
    switching valve senses the road rebuilt over the last communication step, which depends on the steps
    (continuously: tests/test_master_independence.py)."""
    control = 0
    rng = np.random.default_rng(3)
    held = 0.01 * rng.standard_normal(100)
    params = SuspensionParameters(mu=1.6, lambda_max=0.3, lambda_min=0.05, control=control)
    whole, pieces = QuarterCar(params), QuarterCar(params)
    for value in held:
        whole.advance(value, 0.01)
        for _ in range(10):
            pieces.advance(value, 0.001)
    for key in ("x1", "x2", "v1", "v2", "a1", "a2", "frac"):
        assert getattr(whole, key) == pytest.approx(getattr(pieces, key), rel=1e-12, abs=1e-17), key
    assert whole.switch_count == pieces.switch_count


def _energy(car: QuarterCar, x0: float) -> float:
    p = car.p
    kinetic = 0.5 * p.m1 * car.v1 ** 2 + 0.5 * p.m2 * car.v2 ** 2
    potential = 0.5 * p.k1 * (car.x1 - car.x2) ** 2 + 0.5 * p.kt * (car.x2 - x0) ** 2
    return kinetic + potential


def test_without_damping_the_passive_inerter_conserves_energy_and_avs_removes_it():
    """Free vibration from a 2 cm body offset, no road, c = 0, mu = 2.

    Passive: the energy including the inerter's 1/2 b vr^2 is a quadratic invariant, which the
    trapezoidal rule conserves exactly for a linear system (checked to 1e-9 relative).  AVS: the valve
    drops to b_min = 0 only while the inerter would give energy back, so after 2 s (about 3 body
    periods) at least 10 % of the energy is gone.
    """
    for control in (0, 1):
        p = SuspensionParameters(mu=2.0, c=0.0, lambda_max=0.3, lambda_min=0.0, control=control)
        car = QuarterCar(p)
        car.set_state(edited(car.get_state(), lambda s: s.double("x1", 0.02)))
        a1, a2, _ = car.right_limit(0.0, p.b_max, 1.0)  # accelerations consistent with the offset
        car.set_state(edited(car.get_state(), lambda s: s.double("a1", a1).double("a2", a2)))
        e0 = _energy(car, 0.0)
        for _ in range(4000):
            car.advance(0.0, 5e-4)
        energy = _energy(car, 0.0) + 0.5 * car.b * (car.v1 - car.v2) ** 2
        if control == 0:
            assert energy == pytest.approx(e0, rel=1e-9)
        else:
            assert energy < 0.9 * e0 and car.switch_count > 4


def memory_values(blob: bytes) -> list:
    """The fast memory's history vector and its newest interval's start and end values, read from a state."""
    import struct

    layout = Layout(blob)
    size = struct.unpack_from("<i", blob, layout.memory)[0]
    vector = list(struct.unpack_from(f"<{size}d", blob, layout.memory + 4))
    recent = layout.recent()
    starts = layout.memory + 4 + 8 * size + 4 + 8 * recent
    start, = struct.unpack_from("<d", blob, starts + 8 * (recent - 1))
    end, = struct.unpack_from("<d", blob, starts + 8 * recent + 8 * (recent - 1))
    return vector + [start, end]


def _substep_matrix(params: SuspensionParameters, step: float) -> np.ndarray:
    """The one-step map of the passive model with no road on its whole state: x1, x2, v1, v2, the node
    accelerations a1, a2 and, for mu < 2, the fast memory's vector and its newest interval (kept exact
    until it is a step old: the values of the relative acceleration at its ends), by unit perturbations of
    the model's serialised state after one step from rest (exact up to rounding: the map is linear)."""
    names = ("x1", "x2", "v1", "v2", "a1", "a2")

    def rested() -> QuarterCar:
        car = QuarterCar(params)
        car.advance(0.0, step)
        return car

    def vector(car: QuarterCar) -> list:
        values = [getattr(car, k) for k in names]
        if params.mu < 2.0:
            assert car.recent_intervals == 1   # regular steps: only the newest interval is kept apart
            values += memory_values(car.get_state())
        return values

    size = len(vector(rested()))
    columns = []
    for i in range(size):
        car = rested()
        if i < len(names):
            change = lambda s: s.double(names[i], 1.0)  # noqa: E731
        elif i < size - 2:
            change = lambda s: s.memory_vector(i - len(names), 1.0)  # noqa: E731
        else:
            change = lambda s: s.newest_interval("start" if i == size - 2 else "end", 1.0)  # noqa: E731
        car.set_state(edited(car.get_state(), change))
        car.advance(0.0, step)
        columns.append(vector(car))
    return np.array(columns).T


@pytest.mark.parametrize("mu", [1.05, 1.5, 1.9, 1.99, 2.0])
@pytest.mark.parametrize("c, lam", [(500.0, 0.5), (3000.0, 0.1)])
def test_one_step_map_has_no_parasitic_root(mu, c, lam):
    """Eigenvalues of the passive one-step map at h = 0.5 ms: the two mechanical pairs near exp(+-j w h)
    (the only complex ones), the memory's decays in [0, 1) and, for the node accelerations, small roots
    (an inconsistent acceleration is corrected within a step); none is near -1 (a sign-alternating mode:
    the first release had one; measured: the most negative root is -0.017, at mu 1.9), none outside the
    unit circle (1e-9; the slowest memory decays lie just inside it)."""
    params = SuspensionParameters(mu=mu, c=c, lambda_max=lam, lambda_min=lam, control=0)
    roots = np.linalg.eigvals(_substep_matrix(params, 5e-4))
    assert np.max(np.abs(roots)) <= 1.0 + 1e-9
    assert np.min(roots.real) > -0.5, sorted(roots, key=lambda r: r.real)[:3]
    assert np.count_nonzero(np.abs(roots.imag) > 1e-6) == 4


def _outputs_over(params: SuspensionParameters, values, step: float = 1e-3) -> np.ndarray:
    """Outputs (body acceleration to inerter force) after every step of a held input sequence."""
    car = QuarterCar(params)
    rows = []
    for value in values:
        car.advance(float(value), step)
        rows.append(car.output_values(float(value))[:10])
    return np.array(rows)


def test_results_are_continuous_into_the_ordinary_inerter_as_mu_tends_to_two():
    """mu = 2 - eps against mu = 2 (the exact added-mass branch).  Passive, 3 s of a rough random input:
    every output within 20 eps of its peak (measured 8.1 eps at every eps: linear, no jump at mu = 2).  AVS on a
    3 Hz sine: the steady first harmonic of body acceleration within 1e-4 at eps = 1e-4 (measured 1.3e-5).
    (On a rough road a switched valve amplifies any tiny change into a few switches at another substep,
    so there pointwise AVS differences measure that sensitivity, not continuity.)"""
    rng = np.random.default_rng(7)
    rough = np.cumsum(rng.standard_normal(3000)) * 1e-4
    reference = _outputs_over(SuspensionParameters(mu=2.0, lambda_max=0.5, lambda_min=0.5, control=0), rough)
    scale = np.max(np.abs(reference), axis=0)
    for eps in (1e-3, 1e-4, 1e-5):
        other = _outputs_over(SuspensionParameters(mu=2.0 - eps, lambda_max=0.5, lambda_min=0.5, control=0), rough)
        assert np.max(np.abs(other - reference) / scale) < 20 * eps, eps
    t = 1e-3 * np.arange(6000)
    sine = 0.01 * np.cos(2 * np.pi * 3.0 * (t + 5e-4))
    phasor = np.exp(-2j * np.pi * 3.0 * (t[3000:] + 1e-3))
    harmonic = {}
    for mu in (2.0, 2.0 - 1e-4):
        ba = _outputs_over(SuspensionParameters(mu=mu, lambda_max=0.5, lambda_min=0.1), sine)[3000:, 0]
        harmonic[mu] = abs(np.mean(ba * phasor))
    assert abs(harmonic[2.0 - 1e-4] / harmonic[2.0] - 1.0) < 1e-4, harmonic


@pytest.mark.parametrize("mu, lambda_max, lambda_min", [(1.99, 0.3, 0.1), (1.9, 0.5, 0.2), (1.7, 0.1, 0.0),
                                                        (2.0, 0.5, 0.1)])
def test_valve_mode_changes_per_cycle_are_a_property_of_the_motion(mu, lambda_max, lambda_min):
    """3 Hz road held at 1 ms midpoints, steady state (3 s to 5 s): every change of valve mode per cycle
    (entering and leaving sliding included) at the default internal step 0.5 ms and at a quarter of it
    differ by less than 1.5x (measured: 6 per cycle for mu < 2, 5.5 at the coarser step for mu 1.99, 4 at
    mu = 2), and the valve
    events (switch_count) are 4 per cycle: two direct switches and two sliding entries, or four switches."""
    counts = {}
    for h in (5e-4, 1.25e-4):
        car = QuarterCar(SuspensionParameters(mu=mu, lambda_max=lambda_max, lambda_min=lambda_min, internal_step=h))
        start = {}
        for k in range(5000):
            if k == 3000:
                start = {"transitions": car.transitions, "events": car.switch_count}
            car.advance(0.01 * math.cos(2 * math.pi * 3.0 * (k + 0.5) * 1e-3), 1e-3)
        cycles = 2.0 * 3.0
        counts[h] = ((car.transitions - start["transitions"]) / cycles,
                     (car.switch_count - start["events"]) / cycles)
    (coarse, coarse_events), (fine, fine_events) = counts[5e-4], counts[1.25e-4]
    assert 1 / 1.5 < fine / coarse < 1.5, counts
    assert coarse_events == pytest.approx(4.0, abs=0.5) and fine_events == pytest.approx(4.0, abs=0.5), counts


@pytest.mark.parametrize("short_steps", [0, 3], ids=["regular", "recent-intervals"])
@pytest.mark.parametrize("memory", [0, 1])
def test_a_diverging_step_is_undone_with_its_memory(memory, short_steps):
    """A step into a non-finite state raises DivergenceError and leaves everything as it was: the node
    values, the valve and the fractional memory (the fast memory's vector is restored by the kernel, the
    exact memory's intervals by the car), exactly: after regular steps (the diverging step's two substeps
    take the fast memory's regular path) and after short ones (several recent intervals)."""
    from safoib_core.quarter_car import DivergenceError

    car = QuarterCar(SuspensionParameters(mu=1.6, lambda_max=0.3, lambda_min=0.05, fractional_memory=memory))
    for k in range(40):
        car.advance(0.01 * math.sin(0.3 * k), 1e-3)
    for _ in range(short_steps):   # short steps: the fast memory holds several recent intervals
        car.advance(0.0, 1e-7)
    car.set_state(edited(car.get_state(), lambda s: s.double("v1", 1e308)))   # finite, but the next step overflows
    before = car.get_state()
    with pytest.raises(DivergenceError, match="non-finite in the step to t = 0.041"):
        car.advance(0.0, 1e-3)
    assert car.get_state() == before


@pytest.mark.parametrize("memory", [0, 1])
def test_a_state_restored_into_another_car_continues_identically(memory):
    """The serialised state (the core's bytes: parameters, node values, valve, either memory with its recent
    intervals) taken mid-run, irregular steps included, restored into a new car continues bit for bit; a
    state of other parameters is refused."""
    from safoib_core.quarter_car import StateError

    params = SuspensionParameters(mu=1.6, lambda_max=0.3, lambda_min=0.05, fractional_memory=memory)
    a = QuarterCar(params)
    for k in range(300):
        a.advance(0.01 * math.sin(0.05 * k), 1e-3 if k % 7 else 3e-6)
    b = QuarterCar(params)
    b.set_state(a.get_state())
    rows = []
    for car in (a, b):
        for k in range(300):
            car.advance(0.01 * math.cos(0.05 * k), 1e-3 if k % 5 else 2e-7)
        rows.append(car.output_values(0.0))
    assert rows[0] == rows[1]
    with pytest.raises(StateError, match="other parameters"):
        QuarterCar(SuspensionParameters(mu=1.5, fractional_memory=memory)).set_state(a.get_state())


def test_a_kernel_compiled_from_another_source_is_refused(tmp_path):
    """The library records the digest of the core's sources it was compiled from; a changed source with the
    old library (a stale build) is refused at import with what to do, never run."""
    import shutil
    import subprocess
    import sys

    import safoib_core

    package = tmp_path / "safoib_core"
    shutil.copytree(Path(safoib_core.__file__).parent, package, ignore=shutil.ignore_patterns("__pycache__"))
    with open(package / "kernel.c", "a") as source:
        source.write("\n/* edited after the build */\n")
    proc = subprocess.run([sys.executable, "-c", "import safoib_core.quarter_car"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert "was built from other sources" in proc.stderr and "fosusp build" in proc.stderr, proc.stderr


SLIDING_DESIGNS = [(1.7, 0.1, 0.0), (1.3, 0.5, 0.0), (1.05, 0.5, 0.2), (1.9, 0.5, 0.2), (1.99, 0.3, 0.1)]


@pytest.mark.parametrize("mu, lambda_max, lambda_min", SLIDING_DESIGNS)
@pytest.mark.parametrize("internal_step", [5e-4, 1e-4])
def test_the_valve_provides_only_the_inertances_it_has(mu, lambda_max, lambda_min, internal_step):
    """Over the optimiser's box, on 3 Hz and 10 Hz harmonic roads and a rough random one, at 2 and 10
    internal steps per 1 ms communication step: the inertance never leaves [b_min, b_max] (not even by
    rounding), the inerter force is that inertance times the fractional integral (1e-9 of the peak force;
    measured 1e-12 relative), the ideal valve's command is the inertance it provides, and the sliding regime
    does occur (so the bounds are tested where they matter)."""
    params = SuspensionParameters(mu=mu, lambda_max=lambda_max, lambda_min=lambda_min, internal_step=internal_step)
    t = 1e-3 * np.arange(3000)
    rng = np.random.default_rng(11)
    roads = {"3 Hz": 0.01 * np.cos(2 * np.pi * 3.0 * t), "10 Hz": 0.005 * np.cos(2 * np.pi * 10.0 * t),
             "rough": np.cumsum(rng.standard_normal(t.size)) * 3e-4}
    sliding = 0
    for name, values in roads.items():
        car = QuarterCar(params)
        force_error, peak = 0.0, 0.0
        for k in range(t.size - 1):
            car.advance(0.5 * (values[k] + values[k + 1]), 1e-3)
            for x0 in (0.5 * (values[k] + values[k + 1]), values[k + 1]):   # held value, and the next one set
                out = dict(zip(OUTPUT_NAMES, car.output_values(float(x0))))
                assert params.b_min <= out["inertance"] <= params.b_max, (name, k, out["inertance"])
                assert out["inertance_command"] == out["inertance"], (name, k)
            out = dict(zip(OUTPUT_NAMES, car.output_values(float(0.5 * (values[k] + values[k + 1])))))
            force_error = max(force_error, abs(out["inerter_force"] - car.b * car.frac))
            peak = max(peak, abs(out["inerter_force"]))
            sliding += out["valve_sliding"]
        assert force_error <= 1e-9 * peak, (name, force_error, peak)
    assert sliding > 0
