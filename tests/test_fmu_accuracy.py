"""The FMU, driven through fmpy, against exact frequency responses and against itself.

References are independent of the code under test: the steady state of the linear two-mass model is
solved here directly from its 2x2 complex dynamic stiffness matrix
``[K - w^2 (M + b e e^T [mu=2]) + j w C + b (j w)^mu e e^T [mu<2]] X = [0, kt] X0``.
The FMU's steady-state first harmonic is measured by projection on exp(-j w t) over an integer number
of periods after the start-up transient.  Input timing: the road is held at each step's midpoint and the
outputs are read with the road at the communication point (see fosusp_fmu.fmi.session).

The accuracy is the model core's, which both FMUs run; it is measured here through the native FMU (a
third of the pythonfmu FMU's time per step), which gives the pythonfmu FMU's outputs bit for bit over the
optimiser's whole box and every road kind (tests/test_native_fmu.py).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from fosusp_fmu.roads import HarmonicRoad, Road
from fosusp_fmu.suspension import Suspension

INDICES = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load")


@pytest.fixture(scope="module")
def session():
    """The native FMU, extracted once for this module's runs."""
    from fosusp_fmu.fmi.session import FmuSession
    from fosusp_fmu.packaging.native_fmu import ensure_native_fmu

    with FmuSession(ensure_native_fmu()) as s:
        yield s


def two_mass_response(s: Suspension, f: float) -> dict:
    """Exact steady-state complex gains of BA, SDD, WDL per unit road amplitude (direct 2x2 solve)."""
    w = 2.0 * math.pi * f
    jw = 1j * w
    b = s.b_max
    e = np.array([1.0, -1.0])
    mass = np.diag([s.m1, s.m2]) + (b * np.outer(e, e) if s.mu == 2.0 else 0.0)
    inerter = 0.0 if s.mu == 2.0 else b * jw ** s.mu * np.outer(e, e)
    stiffness = np.array([[s.k1, -s.k1], [-s.k1, s.k1 + s.kt]])
    damping = s.c * np.outer(e, e)
    x = np.linalg.solve(stiffness - w * w * mass + jw * damping + inerter, np.array([0.0, s.kt]))
    return {"body_acceleration": -w * w * x[0], "suspension_deflection": x[0] - x[1],
            "wheel_dynamic_load": s.kt * (x[1] - 1.0)}


def resonance_frequencies(s: Suspension) -> list:
    """Body and wheel-hop peak frequencies of every index, located on the exact response."""
    peaks = []
    for name in INDICES:
        for band in ((0.5, 4.0), (5.0, 20.0)):
            res = minimize_scalar(lambda f: -abs(two_mass_response(s, f)[name]), bounds=band, method="bounded",
                                  options={"xatol": 1e-4})
            if band[0] + 0.01 < res.x < band[1] - 0.01:  # an interior maximum, i.e. a real peak
                peaks.append(round(float(res.x), 4))
    return sorted(set(peaks))


def steady_state_gains(session, s: Suspension, f: float, step: float = 5e-4, numerics=None) -> dict:
    """First-harmonic amplitude / road amplitude of each index after the transient has decayed."""
    periods = max(4, math.ceil(2.0 * f))
    settle = max(3.0, 10.0 / f)
    n_settle = int(round(settle / step))
    n_measure = int(round(periods / f / step))
    amplitude = 0.01
    omega = 2.0 * math.pi * f
    road = HarmonicRoad(amplitude, f).sample_steps(step, (n_settle + n_measure) * step)
    result = session.run(s, road, numerics=numerics, outputs=INDICES)
    t = result.time[n_settle:-1]
    phasor = np.exp(-1j * omega * t)
    return {name: 2.0 * np.mean(result[name][n_settle:-1] * phasor) / amplitude for name in INDICES}


FREQUENCIES = [0.5, 1.0, 2.0, 3.0, 6.0, 15.0, 20.0]


# Tolerance 0.5 % of the exact amplitude (the requirement).  Measured at the default internal
# step 5e-4 s: at most 5e-4 relative, from the trapezoidal rule's O(h^2) phase error near the peaks.
@pytest.mark.parametrize("mu", [1.05, 1.2, 1.5, 1.7, 1.9, 1.99, 2.0])
def test_passive_harmonic_amplitudes_match_the_exact_response(session, mu):
    s = Suspension(mu=mu, lambda_max=0.1, lambda_min=0.1, control=0)
    worst = 0.0
    for f in sorted(FREQUENCIES + resonance_frequencies(s)):
        measured = steady_state_gains(session, s, f)
        exact = two_mass_response(s, f)
        for name in INDICES:
            error = abs(abs(measured[name]) / abs(exact[name]) - 1.0)
            worst = max(worst, error)
            assert error < 5e-3, f"{name} at {f} Hz, mu = {mu}: relative amplitude error {error:.2e}"
    print(f"mu = {mu}: worst relative amplitude error {worst:.2e}")


@pytest.mark.parametrize("s, frequencies", [
    # no inerter (AVS with nothing to switch): the classical two-mass quarter car
    (Suspension(lambda_max=0.0, lambda_min=0.0, control=1), (0.8, 1.4, 4.0, 10.0, 18.0)),
    # mu = 2: the ordinary inerter, an added mass term
    (Suspension(mu=2.0, lambda_max=0.3, lambda_min=0.3, control=0), (0.8, 1.4, 4.0, 8.0, 12.0)),
], ids=["lambda_zero_classical", "mu_two_ordinary_inerter"])
def test_limit_cases_match_their_classical_models(session, s, frequencies):
    """Complex gains (amplitude and phase) of every index within 0.5 % of the classical model."""
    for f in frequencies:
        measured = steady_state_gains(session, s, f)
        exact = two_mass_response(s, f)
        for name in INDICES:
            assert abs(measured[name] / exact[name] - 1.0) < 5e-3, (name, f)


def test_integration_converges_at_second_order(session):
    """Halving the internal step (with the communication step) divides the error by about 4 (>= 3 accepted)."""
    s = Suspension(mu=1.5, lambda_max=0.1, lambda_min=0.1, control=0)
    f = 10.0
    exact = two_mass_response(s, f)["suspension_deflection"]
    errors = []
    for step in (2e-3, 1e-3, 5e-4):
        g = steady_state_gains(session, s, f, step=step, numerics={"internal_step": step})
        errors.append(abs(g["suspension_deflection"] / exact - 1.0))
    assert errors[0] / errors[1] > 3.0 and errors[1] / errors[2] > 3.0, errors


class TwoTones(Road):
    """A body-mode and a wheel-mode sine, so both the slow memory and the fast dynamics are exercised."""

    def sample(self, t):
        return 0.01 * (np.sin(2 * np.pi * 1.3 * t) + 0.5 * np.sin(2 * np.pi * 9.7 * t + 1.0))


def _sa_foib_run(session, numerics, mu=1.7, duration=3.0, step=5e-4):
    s = Suspension(mu=mu, lambda_max=0.2, lambda_min=0.05, control=1)
    return session.run(s, TwoTones().sample_steps(step, duration), numerics=numerics)


@pytest.mark.parametrize("mu", [1.05, 1.7, 1.99])
def test_fast_memory_agrees_with_exact_memory_and_improves_with_its_tolerance(session, mu):
    """Same SA-FOIB run (switching included) with both memories: the gap follows memory_tolerance."""
    exact = _sa_foib_run(session, {"fractional_memory": 1}, mu=mu)
    gaps = []
    for tolerance in (1e-4, 1e-7, 1e-10):
        fast = _sa_foib_run(session, {"fractional_memory": 0, "memory_tolerance": tolerance}, mu=mu)
        gaps.append(max(np.max(np.abs(fast[n] - exact[n])) / np.max(np.abs(exact[n])) for n in INDICES))
    assert gaps[0] > gaps[2]
    # a relative kernel error eps changes the inerter force by at most ~eps: gap below 100 eps
    # (the switching law can amplify a tiny force change into an earlier or later switch)
    for tolerance, gap in zip((1e-4, 1e-7, 1e-10), gaps):
        assert gap < 100 * tolerance, (tolerance, gap)


def test_avs_switching_is_bounded_and_converges_as_the_step_shrinks(session):
    """Steady harmonic road at 1.5 Hz: four valve events per cycle at phases that converge.

    Per cycle the valve goes b_max -> sliding -> b_min -> b_max twice: two sliding entries and two direct
    switches, each one event.  Modes change on the internal grid only, so switching times converge at
    first order: the differences between successive step halvings
    must shrink by a factor of at least 1.5 (2 expected), and at 2.5e-4 s lie within 3e-3 of a cycle.
    """
    s = Suspension(mu=1.7, lambda_max=0.1, lambda_min=0.0, control=1)
    f = 1.5
    phases = []
    for step in (1e-3, 5e-4, 2.5e-4, 1.25e-4):
        n_settle = int(round(4.0 / step))
        n = n_settle + int(round(1.0 / f / step))
        road = HarmonicRoad(0.01, f).sample_steps(step, n * step)
        r = session.run(s, road, numerics={"internal_step": step}, outputs=("switch_count",))
        count = r["switch_count"]
        changes = np.flatnonzero(np.diff(count[n_settle:]))
        assert count[-1] - count[n_settle] == 4
        phases.append((r.time[n_settle + changes + 1] * f) % 1.0)
    diffs = [np.max(np.abs(a - b)) for a, b in zip(phases, phases[1:])]
    assert diffs[0] / diffs[1] > 1.5 and diffs[1] / diffs[2] > 1.5, diffs
    assert diffs[2] < 3e-3, diffs
