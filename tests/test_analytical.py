"""Analytical references: random-road RMS (frequency integral vs Lyapunov), averaging method, slow flow."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fosusp_fmu.analytical import (averaging_gains, describing_function, linear_gains, lyapunov_rms,
                                   random_rms, slow_flow)
from fosusp_fmu.indices import INDICES
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension

DEFAULT = Suspension()

# --- random road RMS --------------------------------------------------------------------------------------

INTEGER_ORDER_CASES = [
    pytest.param(DEFAULT.traditional(), RandomRoad(), id="traditional-C-20"),
    pytest.param(DEFAULT.with_(mu=2.0).passive(), RandomRoad(), id="inerter-mu2-lambda0.1"),
    pytest.param(DEFAULT.with_(mu=2.0, lambda_max=1.0, lambda_min=1.0), RandomRoad(), id="inerter-mu2-lambda1"),
    pytest.param(DEFAULT.with_(c=300.0).traditional(), RandomRoad(road_class="E", speed=30.0),
                 id="light-damping-E-30"),
    pytest.param(DEFAULT.with_(mu=1.5, lambda_max=0.0, lambda_min=0.0), RandomRoad(convention="iso"),
                 id="lambda0-fractional-mu-iso"),
]


@pytest.mark.parametrize("suspension, road", INTEGER_ORDER_CASES)
def test_random_rms_equals_lyapunov(suspension, road):
    # Two exact methods: the quadrature is requested to 1e-12 relative on each of its two parts and the
    # Lyapunov solve is backward stable (~1e-14); 1e-9 leaves margin for the summation of pieces and is still
    # three orders of magnitude below the 1e-6 the random-road checks of the FMU rest on.
    quadrature, lyapunov = random_rms(suspension, road), lyapunov_rms(suspension, road)
    for name in INDICES:
        assert getattr(quadrature, name) == pytest.approx(getattr(lyapunov, name), rel=1e-9), name


def test_random_rms_fractional_by_independent_quadrature():
    # mu = 1.7 has no Lyapunov form; check against a plain composite Simpson rule in ln f on
    # [1e-4, 1e5] Hz (1e5 panel pairs, measured error ~1e-12 on smooth parts) plus the leading
    # high-frequency tail where it matters: the wheel load's |H| -> kt gives G |H|^2 ~ C/f^2, tail C/f_hi
    # (~3e-8 of the total), added.  Left out: the body acceleration's tail, G |H|^2 ~ f^(2 mu - 6), about
    # 5e-9 of its total above 1e5 Hz, and the low end (integrand ~ f^4), negligible.  Tolerance 1e-7.
    s, road = DEFAULT.passive(), RandomRoad()
    u = np.linspace(math.log(1e-4), math.log(1e5), 200_001)
    f = np.exp(u)
    gains = linear_gains(s, f)
    weights = np.ones_like(u)
    weights[1:-1:2], weights[2:-1:2] = 4.0, 2.0
    weights *= (u[1] - u[0]) / 3.0
    result = random_rms(s, road)
    for name in INDICES:
        mean_square = np.sum(weights * np.abs(getattr(gains, name)) ** 2 * road.psd(f) * f)
        if name == "wheel_dynamic_load":
            mean_square += s.kt ** 2 * float(road.psd(f[-1])) * f[-1]
        assert getattr(result, name) == pytest.approx(math.sqrt(mean_square), rel=1e-7), name


def test_random_rms_continuous_at_mu_2():
    # The fractional formula at mu = 2 - 1e-6 must approach the exact integer-order value; the RMS is
    # smooth in mu, and its change over d mu = 1e-6 is of order 1e-6 times a log of the bandwidth, so
    # 1e-5 relative is the tolerance.
    road = RandomRoad()
    near = random_rms(DEFAULT.with_(mu=2.0 - 1e-6).passive(), road)
    exact = lyapunov_rms(DEFAULT.with_(mu=2.0).passive(), road)
    for name in INDICES:
        assert getattr(near, name) == pytest.approx(getattr(exact, name), rel=1e-5), name


def test_conventions_scale_rms_by_sqrt_2():
    # The 'unit' road PSD is exactly twice the 'iso' one, so every RMS of a linear model scales by
    # sqrt(2); both values come from the same quadrature, so only rounding (1e-12) separates them.
    s = DEFAULT.passive()
    unit, iso = random_rms(s, RandomRoad(convention="unit")), random_rms(s, RandomRoad(convention="iso"))
    for name in INDICES:
        assert getattr(unit, name) == pytest.approx(math.sqrt(2.0) * getattr(iso, name), rel=1e-12)


def test_rms_methods_refuse_unsupported_cases():
    with pytest.raises(ValueError, match="mu = 1.7"):
        lyapunov_rms(DEFAULT.passive(), RandomRoad())
    with pytest.raises(ValueError, match="linear suspension"):
        random_rms(DEFAULT, RandomRoad())


# --- averaging method ---------------------------------------------------------------------------------------

FREQUENCIES = np.geomspace(0.1, 25.0, 60)


@pytest.mark.parametrize("suspension", [DEFAULT.passive(), DEFAULT.with_(lambda_min=0.1),
                                        DEFAULT.with_(mu=2.0, control=0), DEFAULT.traditional()])
def test_averaging_gains_reduce_to_linear_gains(suspension):
    # Same arithmetic on the same impedance, so exactly equal.
    averaged, linear = averaging_gains(suspension, FREQUENCIES), linear_gains(suspension, FREQUENCIES)
    for name in INDICES:
        np.testing.assert_array_equal(getattr(averaged, name), getattr(linear, name))


def cycle_average(s: Suspension, f: float, amplitude: float, phase: float, n: int) -> complex:
    """First-harmonic coefficient of the AVS force b(t) D^mu xr(t) for xr = amplitude cos(w t + phase).

    Midpoint rule on n cells of one period.  D^mu xr is the steady-state derivative of the exact
    harmonic; b(t) follows the AVS law from the exact ar and vr.
    """
    w = 2.0 * math.pi * f
    t = (np.arange(n) + 0.5) / (n * f)
    phi = w * t + phase
    vr, ar = -amplitude * w * np.sin(phi), -amplitude * w * w * np.cos(phi)
    b = np.where(ar * vr >= 0.0, s.b_max, s.b_min)
    force = b * amplitude * w ** s.mu * np.cos(phi + s.mu * math.pi / 2.0)
    return 2.0 * np.mean(force * np.exp(-1j * phi)) / amplitude


@pytest.mark.parametrize("mu", [1.05, 1.3, 1.7, 1.95, 2.0])
@pytest.mark.parametrize("lambdas", [(0.1, 0.0), (0.4, 0.15)])
@pytest.mark.parametrize("f", [0.7, 1.4, 10.0])
def test_describing_function_matches_cycle_average(mu, lambdas, f):
    s = DEFAULT.with_(mu=mu, lambda_max=lambdas[0], lambda_min=lambdas[1])
    expected = describing_function(s, f)[0]
    # Phase 0 and n divisible by 4: the switches (phi = 0, pi/2, pi, 3 pi/2) fall on cell edges, so on
    # each smooth piece the midpoint rule errs by at most (length h^2/24) max|g''| with
    # |g''| <= 4 b_max w^mu for g = F cos(phi) (unit amplitude); over the period and the 2/(2 pi)
    # projection that is <= (h^2/3) b_max w^mu per coefficient, h = 2 pi/n.
    n = 4096
    bound = 2.0 * (2.0 * math.pi / n) ** 2 / 3.0 * s.b_max * (2.0 * math.pi * f) ** mu
    assert abs(cycle_average(s, f, 1.0, 0.0, n) - expected) <= bound
    # Any amplitude and phase (the law is homogeneous and switches on xr's own phase): the four cells
    # holding a switch err by at most h |jump| each, jump <= db w^mu, i.e. <= (4 h/pi) db w^mu overall,
    # on top of twice the smooth-part bound above.
    n = 20_000
    h = 2.0 * math.pi / n
    bound = (4.0 * h / math.pi * (s.b_max - s.b_min) + 2.0 * h * h / 3.0 * s.b_max) * (2.0 * math.pi * f) ** mu
    assert abs(cycle_average(s, f, 0.037, 1.234, n) - expected) <= bound


def test_describing_function_adds_damping_and_negative_stiffness():
    # docs/model.md: c_eq = -(db/pi) w^(mu-1) cos(mu pi/2) > 0 and k_eq = -(db/pi) w^mu sin(mu pi/2) < 0 on top
    # of the mean inertance's bbar (jw)^mu.  Same formula rearranged: rounding only (1e-12).
    s = DEFAULT.with_(lambda_max=0.3, lambda_min=0.05)
    w = 2.0 * math.pi * FREQUENCIES
    db, bbar = s.b_max - s.b_min, 0.5 * (s.b_max + s.b_min)
    extra = describing_function(s, FREQUENCIES) - bbar * (1j * w) ** s.mu
    c_eq = -(db / math.pi) * w ** (s.mu - 1.0) * math.cos(s.mu * math.pi / 2.0)
    k_eq = -(db / math.pi) * w ** s.mu * math.sin(s.mu * math.pi / 2.0)
    np.testing.assert_allclose(extra.imag, w * c_eq, rtol=1e-12)
    np.testing.assert_allclose(extra.real, k_eq, rtol=1e-12)
    assert np.all(c_eq > 0.0) and np.all(k_eq < 0.0)


@pytest.mark.parametrize("f", [0.5, 1.4, 4.0, 10.5, 20.0])
@pytest.mark.parametrize("suspension", [DEFAULT, DEFAULT.with_(mu=2.0, lambda_max=0.3, lambda_min=0.05),
                                        DEFAULT.passive()])
def test_slow_flow_settles_on_averaging_gains(f, suspension):
    amplitude = 0.01
    probe = slow_flow(suspension, f, amplitude, (0.0, 1e-3))
    t_end = 30.0 / probe.decay_rate
    flow = slow_flow(suspension, f, amplitude, (0.0, t_end), t_eval=np.linspace(0.0, t_end, 301))
    steady = averaging_gains(suspension, f)
    # From rest: it starts at zero and is still far from the steady state after 0.1 time constants.
    assert flow.a1[0] == 0.0 and flow.ar[0] == 0.0
    i = np.searchsorted(flow.t, 0.1 / probe.decay_rate)
    assert abs(flow.gains.suspension_deflection[i] - steady.suspension_deflection[0]) > 0.05 * abs(
        steady.suspension_deflection[0])
    # At 30 time constants the transient is exp(-30) ~ 1e-13 times its start (times the eigenvector
    # condition number, O(10)); DOP853 at rtol 1e-10 over ~30 oscillations of the detuning adds < 1e-8.
    # Tolerance 1e-7 relative per index (WDL is kt (A2 - X0), a difference of nearly equal amplitudes
    # at low f, measured 5e-10 there).
    for name in INDICES:
        assert getattr(flow.gains, name)[-1] == pytest.approx(getattr(steady, name)[0], rel=1e-7), name
    assert flow.ar[-1] == pytest.approx(abs(steady.suspension_deflection[0]) * amplitude, rel=1e-7)
