"""The fractional memory against analytic fractional integrals (model core, no FMI).

The memory evaluates I^beta g (beta = 2 - mu) of a piecewise-linear g, here the relative acceleration.
Test signal: xr = 1 - cos(2 pi t), so g = xr'' = (2 pi)^2 cos(2 pi t) and
I^beta g = D^mu xr = 1/Gamma(2-mu) int_0^t (2 pi)^2 cos(2 pi s) (t-s)^(1-mu) ds.
The reference integral is evaluated by QUADPACK's algebraic-singularity rule (qawse), accurate to
about 1e-12 relative, far below every tolerance used here.  For piecewise-linear g (steps and ramps)
the scheme is exact, which the jump test checks against the closed form.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from safoib_core.fractional_memory import AccelerationMemory, ExactMemory, FastMemory, SoeKernel, interval_moments

OMEGA = 2.0 * math.pi
HORIZON = 3600.0


def reference(mu: float, t: float) -> float:
    alpha = mu - 1.0
    value, _ = integrate.quad(lambda s: OMEGA ** 2 * math.cos(OMEGA * s), 0.0, t, weight="alg",
                              wvar=(0.0, -alpha), limit=400)
    return value / math.gamma(1.0 - alpha)


def feed(memory: AccelerationMemory, starts, ends, step: float) -> np.ndarray:
    """Feed substeps (start and end value of g on each); return I^beta g at every node."""
    w_start, w_end = memory.weights(step)
    out = []
    for s, e in zip(starts, ends):
        out.append(w_end * e + w_start * s + memory.history(step))
        memory.push(step, s, e)
    return np.array(out)


def run(memory, step: float, duration: float, every: int = 20):
    """Feed g = xr'' of the test signal on a uniform grid; return times and values every ``every`` steps."""
    n = int(round(duration / step))
    t = step * np.arange(n + 1)
    g = OMEGA ** 2 * np.cos(OMEGA * t)
    values = feed(memory, g[:-1], g[1:], step)
    return t[1:][every - 1::every], values[every - 1::every]


def relative_error(mu: float, times, values) -> float:
    ref = np.array([reference(mu, t) for t in times])
    return float(np.max(np.abs(values - ref)) / np.max(np.abs(ref)))


def fast(mu: float, step: float, tolerance: float = 1e-10) -> FastMemory:
    return FastMemory(SoeKernel.build(mu - 1.0, step / 64, HORIZON, tolerance))


# Measured max relative errors at h = 1 ms over 2 s (product trapezoidal rule, second order, the same
# (w h)^2 / 12 = 3.3e-6 as the trapezoidal rule of the quarter car; fast and exact memory agree to 3 digits):
# 3.3e-6 (mu 1.05, 1.2, 1.5), 3.0e-6 (1.7), 1.8e-6 (1.9), 2.4e-7 (1.99), 2.5e-9 (1.9999).
# Limits are about twice the measured value.
@pytest.mark.parametrize("mu, limit", [(1.05, 7e-6), (1.2, 7e-6), (1.5, 7e-6), (1.7, 6e-6), (1.9, 4e-6),
                                       (1.99, 5e-7), (1.9999, 6e-9)])
def test_fast_and_exact_memory_match_the_analytic_integral(mu, limit):
    for memory in (fast(mu, 1e-3), ExactMemory(mu - 1.0)):
        times, values = run(memory, 1e-3, 2.0)
        assert relative_error(mu, times, values) < limit


@pytest.mark.parametrize("mu", [1.2, 1.5, 1.9, 1.99])
def test_convergence_order_is_two(mu):
    """Halving the step divides the error by about 4 (product trapezoidal rule; measured orders 1.87-2.0
    from 4 ms to 1 ms); we accept order 1.8."""
    errors = []
    for step in (4e-3, 2e-3):
        times, values = run(ExactMemory(mu - 1.0), step, 1.0, every=int(round(0.05 / step)))
        errors.append(relative_error(mu, times, values))
    assert math.log2(errors[0] / errors[1]) > 1.8


def test_newest_weight_tends_to_the_ordinary_inerter():
    """w_end = dt^beta / Gamma(2 + beta) -> 1 and w_start -> 0 as mu -> 2 (beta -> 0): F -> b ar."""
    for mu in (1.9, 1.99, 1.9999):
        w_start, w_end = ExactMemory(mu - 1.0).weights(5e-4)
        beta = 2.0 - mu
        assert w_end == pytest.approx(5e-4 ** beta / math.gamma(2.0 + beta), rel=1e-12)
    w_start, w_end = ExactMemory(1.0 - 1e-9).weights(5e-4)
    assert w_end == pytest.approx(1.0, abs=1e-7) and abs(w_start) < 1e-7


@pytest.mark.parametrize("mu", [1.3, 1.9])
def test_jumps_and_ramps_are_integrated_exactly(mu):
    """g = 0, then a unit step at t = 0.01 s, then a ramp: I^beta g in closed form (1e-10 exact: round-off of
    the interval moments; 1e-8 fast: its kernel tolerance 1e-10 times the signal-to-result ratio)."""
    beta = 2.0 - mu
    step = 1e-3
    t = step * np.arange(41)
    # g = 1 + 50 (t - 0.02) for t > 0.02, 1 on (0.01, 0.02], 0 before: a jump at the node t = 0.01
    def g(x):
        return np.where(x > 0.02, 1.0 + 50.0 * (x - 0.02), np.where(x > 0.01, 1.0, 0.0))
    starts = g(t[:-1] + 1e-12)   # right limits
    ends = g(t[1:])
    tt = t[1:]
    exact = (np.maximum(tt - 0.01, 0.0) ** beta / math.gamma(1.0 + beta)
             + 50.0 * np.maximum(tt - 0.02, 0.0) ** (1.0 + beta) / math.gamma(2.0 + beta))
    for memory, limit in ((ExactMemory(mu - 1.0), 1e-10), (fast(mu, step), 1e-8)):
        values = feed(memory, starts, ends, step)
        assert np.max(np.abs(values - exact)) < limit * np.max(np.abs(exact))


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
    for a in (0.5, 10.0, 1000.0):
        b = a + 1e-3
        _, value = interval_moments(alpha, a, b - a)
        mid, half = 0.5 * (a + b), 0.5 * (b - a)

        def folded(u):
            # -u [(mid+u)^-a - (mid-u)^-a] with both powers as expm1 of logs: the two terms have opposite
            # signs, so nothing cancels even where the integral is 1e-15
            return -u * mid ** (-alpha) * (math.expm1(-alpha * math.log1p(u / mid))
                                           - math.expm1(-alpha * math.log1p(-u / mid)))

        ref, _ = integrate.quad(folded, 0.0, half, epsabs=0, epsrel=1e-12)
        assert value == pytest.approx(ref / math.gamma(1.0 - alpha), rel=1e-9)


def test_non_uniform_grid_keeps_the_accuracy():
    """Pairs of substeps alternating between 1 ms and 0.4 ms: the scheme is written for any grid."""
    mu = 1.7
    worst = []
    for memory in (fast(mu, 1e-3), ExactMemory(mu - 1.0)):
        t, errors, scale = 0.0, [], 0.0
        for i in range(1500):
            step = 1e-3 if i % 2 == 0 else 4e-4
            times = t + step * np.arange(3)
            g = OMEGA ** 2 * np.cos(OMEGA * times)
            values = feed(memory, g[:-1], g[1:], step)
            t = times[-1]
            if i % 25 == 24:
                ref = reference(mu, t)
                scale = max(scale, abs(ref))
                errors.append(abs(values[-1] - ref))
        worst.append(max(errors) / scale)
    assert max(worst) < 5e-6  # as on the uniform 1 ms grid (measured 2.4e-6)


def test_invalid_construction_is_refused_with_the_value():
    with pytest.raises(ValueError, match="alpha = 1.5"):
        ExactMemory(1.5)
    with pytest.raises(ValueError, match="tolerance"):
        SoeKernel.build(0.5, 1e-3, 10.0, 0.5)



@pytest.mark.parametrize("mu", [1.2, 1.7, 1.99])
def test_steps_far_below_the_kernel_range_keep_the_accuracy(mu):
    """1 ms steps with steps of 1e-7 s and 1e-13 s between them and bursts of 1000 steps of
    3 ns (more intervals within the kernel's range tau_min = 1 ms/64 than the memory keeps apart, so the
    shortest neighbours are joined): the fast memory agrees with the exact one to 1e-9 of the peak
    (measured 2e-12 or less) and both with the analytic integral as on the regular grid (limits as above)."""
    steps = []
    for k in range(1500):
        steps.append(1e-3)
        steps += [1e-7] * (k % 37 == 5) + [1e-13] * (k % 53 == 7) + [3e-9] * 1000 * (k % 431 == 9)
    memories = (fast(mu, 1e-3), ExactMemory(mu - 1.0))
    t, values, checked = 0.0, [[], []], []
    for k, h in enumerate(steps):
        s, e = OMEGA ** 2 * math.cos(OMEGA * t), OMEGA ** 2 * math.cos(OMEGA * (t + h))
        for memory, out in zip(memories, values):
            w_start, w_end = memory.weights(h)
            out.append(w_end * e + w_start * s + memory.history(h))
            memory.push(h, s, e)
        t += h
        if k % 97 == 96:
            checked.append((k, t))
    fast_values, exact_values = np.array(values[0]), np.array(values[1])
    assert np.max(np.abs(fast_values - exact_values)) <= 1e-9 * np.max(np.abs(exact_values))
    limit = {1.2: 7e-6, 1.7: 6e-6, 1.99: 5e-7}[mu]
    reference_values = np.array([reference(mu, time) for _, time in checked])
    scale = np.max(np.abs(reference_values))
    assert np.max(np.abs(fast_values[[k for k, _ in checked]] - reference_values)) < limit * scale
