"""The Caputo memory against analytic fractional derivatives (model core, no FMI).

Test signal: xr = 1 - cos(2 pi t), so vr = 2 pi sin(2 pi t) and
D^mu xr = D^(mu-1) vr = 1/Gamma(2-mu) int_0^t (2 pi)^2 cos(2 pi s) (t-s)^(1-mu) ds.
The reference integral is evaluated by QUADPACK's algebraic-singularity rule (qawse), accurate to
about 1e-12 relative, far below every tolerance used here.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from safoib_core.fractional_memory import ExactMemory, FastMemory, SoeKernel, interval_moments

OMEGA = 2.0 * math.pi
HORIZON = 3600.0


def reference(mu: float, t: float) -> float:
    alpha = mu - 1.0
    value, _ = integrate.quad(lambda s: OMEGA ** 2 * math.cos(OMEGA * s), 0.0, t, weight="alg",
                              wvar=(0.0, -alpha), limit=400)
    return value / math.gamma(1.0 - alpha)


def run(memory, step: float, duration: float, every: int = 20):
    """Feed vr on a uniform grid; return the times and derivative values every ``every`` steps."""
    times, values = [], []
    for i in range(1, int(round(duration / step)) + 1):
        t = i * step
        f = OMEGA * math.sin(OMEGA * t)
        w0, rest = memory.split(step)
        memory.commit(f, step)
        if i % every == 0:
            times.append(t)
            values.append(w0 * f + rest)
    return np.array(times), np.array(values)


def relative_error(mu: float, times, values) -> float:
    ref = np.array([reference(mu, t) for t in times])
    return float(np.max(np.abs(values - ref)) / np.max(np.abs(ref)))


def fast(mu: float, step: float, tolerance: float = 1e-10) -> FastMemory:
    return FastMemory(SoeKernel.build(mu - 1.0, step / 64, HORIZON, tolerance))


# Measured max relative errors at h = 1 ms over 2 s: 5e-9 (mu 1.05) ... 1.23e-5 (mu 1.99); the issue's
# target is 2e-5 for mu up to 1.99.  Limits are set at about twice the measured value.
@pytest.mark.parametrize("mu, limit", [(1.05, 1e-8), (1.2, 1e-7), (1.5, 1e-6), (1.7, 4e-6), (1.9, 1.5e-5),
                                       (1.99, 2e-5)])
def test_fast_and_exact_memory_match_the_analytic_derivative(mu, limit):
    for memory in (fast(mu, 1e-3), ExactMemory(mu - 1.0)):
        times, values = run(memory, 1e-3, 2.0)
        assert relative_error(mu, times, values) < limit


@pytest.mark.parametrize("mu", [1.2, 1.5, 1.9, 1.99])
def test_convergence_order_is_three_minus_alpha(mu):
    """Halving the step divides the error by about 2^(3 - alpha) (L1-2 scheme); we accept 85 % of that."""
    errors = []
    for step in (2e-3, 1e-3):
        times, values = run(ExactMemory(mu - 1.0), step, 1.0, every=int(round(0.05 / step)))
        errors.append(relative_error(mu, times, values))
    order = math.log2(errors[0] / errors[1])
    assert order > 0.85 * (3.0 - (mu - 1.0))


@pytest.mark.parametrize("mu", [1.05, 1.5, 1.99])
def test_fast_memory_error_falls_as_its_tolerance_tightens(mu):
    """Fast against exact on the same input: the gap scales with memory_tolerance and stays below it."""
    _, exact = run(ExactMemory(mu - 1.0), 1e-3, 3.0)
    scale = np.max(np.abs(exact))
    gaps = []
    for tolerance in (1e-4, 1e-7, 1e-10):
        _, values = run(fast(mu, 1e-3, tolerance), 1e-3, 3.0)
        gaps.append(float(np.max(np.abs(values - exact)) / scale))
    assert gaps[0] > gaps[1] > gaps[2]
    # the kernel is accurate to `tolerance` relative; the derivative inherits it up to a factor of order 1
    for tolerance, gap in zip((1e-4, 1e-7, 1e-10), gaps):
        assert gap < 10 * tolerance


@pytest.mark.parametrize("alpha", [0.05, 0.5, 0.99])
def test_soe_kernel_is_accurate_on_its_range(alpha):
    tolerance = 1e-10
    kernel = SoeKernel.build(alpha, 1e-5, 1e4, tolerance)
    tau = np.logspace(-5, 4, 3000)
    exact = tau ** (-alpha) / math.gamma(1.0 - alpha)
    assert np.max(np.abs(kernel(tau) / exact - 1.0)) < tolerance
    assert kernel.size < 100  # a few dozen exponentials, so state stays under 10 kB


def test_interval_moments_far_from_the_singularity_are_precise():
    """The series branch of I1 agrees with high-precision quadrature (relative 1e-9)."""
    alpha = 0.4
    near = np.array([0.5, 10.0, 1000.0])
    far = near + 1e-3
    _, i1 = interval_moments(alpha, near, far)
    for a, b, value in zip(near, far, i1):
        mid, half = 0.5 * (a + b), 0.5 * (b - a)

        def folded(u):
            # -u [(mid+u)^-a - (mid-u)^-a] with both powers as expm1 of logs: the two terms have opposite
            # signs, so nothing cancels even where the integral is 1e-15
            return -u * mid ** (-alpha) * (math.expm1(-alpha * math.log1p(u / mid))
                                           - math.expm1(-alpha * math.log1p(-u / mid)))

        ref, _ = integrate.quad(folded, 0.0, half, epsabs=0, epsrel=1e-12)
        assert value == pytest.approx(ref / math.gamma(1.0 - alpha), rel=1e-9)


def test_non_uniform_grid_keeps_the_accuracy():
    """Steps alternating between 1 ms and 0.4 ms: the scheme is written for any grid."""
    mu = 1.7
    memories = (fast(mu, 1e-3), ExactMemory(mu - 1.0))
    worst = []
    for memory in memories:
        t, errors, scale = 0.0, [], 0.0
        for i in range(3000):
            step = 1e-3 if i % 2 == 0 else 4e-4
            t += step
            f = OMEGA * math.sin(OMEGA * t)
            w0, rest = memory.split(step)
            memory.commit(f, step)
            if i % 50 == 49:
                ref = reference(mu, t)
                scale = max(scale, abs(ref))
                errors.append(abs(w0 * f + rest - ref))
        worst.append(max(errors) / scale)
    assert max(worst) < 4e-6  # as on the uniform 1 ms grid (measured 1.7e-6)


def test_state_round_trip_continues_identically():
    for make in (lambda: fast(1.6, 1e-3), lambda: ExactMemory(0.6)):
        a, b = make(), make()
        run(a, 1e-3, 0.5)
        b.set_state(a.get_state())
        _, va = run(a, 1e-3, 0.5)
        _, vb = run(b, 1e-3, 0.5)
        assert np.array_equal(va, vb)


def test_invalid_construction_is_refused_with_the_value():
    with pytest.raises(ValueError, match="alpha = 1.5"):
        ExactMemory(1.5)
    with pytest.raises(ValueError, match="tolerance"):
        SoeKernel.build(0.5, 1e-3, 10.0, 0.5)
    memory = fast(1.5, 1e-3)
    with pytest.raises(ValueError, match="shorter than"):
        memory.split(1e-7)
