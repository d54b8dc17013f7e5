"""The vectorised adaptive quadrature behind the exact random-road RMS, against closed-form integrals."""
from __future__ import annotations

import math

import numpy as np
import pytest

from fosusp_fmu.analytical.quadrature import MAX_INTERVALS, integrate


def test_one_interval_is_exact_for_polynomials_of_degree_41():
    # The 21-point Gauss rule integrates degree 41 exactly; the 10-point estimate is exact to degree 19, so a
    # degree-19 polynomial converges in the first round.  Tolerance: rounding of ~20 terms, 1e-14.
    coefficients = np.arange(1.0, 21.0)

    def poly(x):
        return np.polynomial.polynomial.polyval(x, coefficients)[None, :]

    exact = sum(c * (2.0 ** (k + 1) - (-1.0) ** (k + 1)) / (k + 1) for k, c in enumerate(coefficients))
    assert integrate(poly, [-1.0, 2.0], rtol=1e-13)[0] == pytest.approx(exact, rel=1e-14)


def test_several_integrands_at_once_each_to_its_tolerance():
    # Rows of very different size: each must meet its own relative tolerance, not the largest row's.
    # exp on [0, 5], 1/(1 + x^2) on [0, 5] scaled by 1e-9, and a sharp peak (a Lorentzian of width 1e-3 at 2.5).
    width = 1e-3

    def rows(x):
        return np.array([np.exp(x), 1e-9 / (1.0 + x * x), width / ((x - 2.5) ** 2 + width ** 2)])

    result = integrate(rows, [0.0, 1.0, 2.0, 5.0], rtol=1e-12)
    exact = [math.expm1(5.0), 1e-9 * math.atan(5.0), math.atan(2.5 / width) * 2.0]
    for value, reference in zip(result, exact):
        assert value == pytest.approx(reference, rel=1e-11)   # 1e-12 asked, the estimate is conservative


def test_an_endpoint_singularity_is_refined_to_the_tolerance():
    # t^0.6 on [0, 1] (the shape of the body acceleration's tail after f = F / t at mu = 1.7): integral 1/1.6.
    result = integrate(lambda t: t[None, :] ** 0.6, [0.0, 1.0], rtol=1e-12)
    assert result[0] == pytest.approx(1.0 / 1.6, rel=1e-11)


@pytest.mark.parametrize("edges", [[1.0], [0.0, 0.0], [1.0, 0.0], [0.0, np.inf], [[0.0, 1.0]], [0.0, np.nan]])
def test_bad_edges_are_refused(edges):
    with pytest.raises(ValueError, match="integrate: edges = .* is not allowed; they must be at least two finite"):
        integrate(lambda x: x[None, :], edges)


@pytest.mark.parametrize("rtol", [0.0, -1e-9, np.nan, np.inf])
def test_bad_tolerance_is_refused(rtol):
    with pytest.raises(ValueError, match=r"integrate: rtol = .* is not allowed; it must be a finite number > 0"):
        integrate(lambda x: x[None, :], [0.0, 1.0], rtol=rtol)


def test_a_non_finite_integrand_is_an_error_not_a_number():
    with pytest.raises(ArithmeticError, match="the integrand is not finite"):
        integrate(lambda x: np.where(x > 0.5, np.inf, 1.0)[None, :], [0.0, 1.0])


def test_an_integrand_that_never_settles_is_an_error():
    # Noise never converges: the call must stop with an error once it would need more than MAX_INTERVALS
    # intervals (it doubles them each round), not loop, exhaust the memory or return a number.
    rng = np.random.default_rng(0)
    with pytest.raises(ArithmeticError, match=f"not met with .* {MAX_INTERVALS} intervals"):
        integrate(lambda x: 1.0 + rng.random((1, x.size)), [0.0, 1.0], rtol=1e-12)
