"""Incremental Caputo derivative of order alpha in (0, 1) for the fractional-order inerter.

The inerter force is ``F = b * D^mu xr`` with ``1 < mu < 2``.  We evaluate it as the Caputo derivative
of order ``alpha = mu - 1`` of the relative velocity ``f = vr``::

    D^alpha f(t) = integral_0^t f'(s) K(t - s) ds,     K(tau) = tau^(-alpha) / Gamma(1 - alpha)

so the memory holds ``f`` only and a switching inertance ``b`` merely scales its output.

Discretisation (L1-2 type, valid on non-uniform grids): on every interval ``[t_{k-1}, t_k]`` ``f`` is the
quadratic through ``t_{k-2}, t_{k-1}, t_k`` (the linear interpolant on the first interval), so
``f'(s) = sigma_k + kappa_k (s - mid_k)`` with the secant ``sigma_k`` and ``kappa_k = f''`` of that
quadratic.  Integrated against the exact kernel this is consistent of order ``3 - alpha`` for smooth
``f``.  The newest interval always uses the exact kernel, which makes the value at the new time point
enter with the weight ``w0`` (returned by :meth:`CaputoMemory.split`) so callers can treat the inerter
implicitly.  The older intervals (the history) are summed

* exactly, by :class:`ExactMemory` (cost and storage grow linearly with the step count), or
* through a sum-of-exponentials kernel ``K(tau) ~ sum_i w_i exp(-s_i tau)`` by :class:`FastMemory`,
  whose cost per step and state size are fixed (a few dozen exponentials).

mu = 2 (alpha = 1) is the ordinary inerter; it is not handled here (see :mod:`quarter_car`).
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Dict, Tuple

import numpy as np
from scipy import special

#: largest number of distinct step sizes whose coefficients a memory keeps cached
_CACHE_LIMIT = 32


def _check_alpha(alpha: float) -> float:
    if not (isinstance(alpha, (int, float)) and 0.0 < alpha < 1.0):
        raise ValueError(f"fractional order alpha = {alpha!r} must satisfy 0 < alpha < 1")
    return float(alpha)


def _finite_array(values, name: str) -> np.ndarray:
    """A 1-D float array of finite values from a state, or ValueError naming the entry."""
    array = np.asarray(values, dtype=float)
    if array.ndim != 1 or not np.all(np.isfinite(array)):
        raise ValueError(f"memory state entry {name!r} must be a list of finite numbers")
    return array


def newest_interval_moments(alpha: float, dt: float) -> Tuple[float, float]:
    """Exact moments of the kernel over the newest interval of length ``dt``.

    Returns ``(I0, I1)`` with ``I0 = int_0^dt K(u) du`` and ``I1 = int_0^dt (dt/2 - u) K(u) du``.
    """
    i0 = dt ** (1.0 - alpha) / math.gamma(2.0 - alpha)
    i1 = alpha * dt ** (2.0 - alpha) / (2.0 * math.gamma(3.0 - alpha))
    return i0, i1


def interval_moments(alpha: float, near: np.ndarray, far: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Exact kernel moments over intervals ``tau in [near, far]`` (``tau`` = distance back in time).

    Returns ``(I0, I1)``: ``I0 = int K(tau) dtau`` and ``I1 = int (tau_mid - tau) K(tau) dtau``, the
    latter being the weight of the interpolant's curvature.  Distant intervals use a series in
    ``d / tau_mid`` because the closed form cancels catastrophically there.
    """
    near = np.asarray(near, dtype=float)
    far = np.asarray(far, dtype=float)
    d = far - near
    mid = 0.5 * (far + near)
    g1 = math.gamma(1.0 - alpha)
    with np.errstate(divide="ignore", invalid="ignore"):
        # I0 = (far^(1-a) - near^(1-a)) / Gamma(2-a), written with expm1/log1p to keep precision
        safe_near = np.where(near > 0.0, near, 1.0)
        i0 = np.where(
            near > 0.0,
            safe_near ** (1.0 - alpha) * np.expm1((1.0 - alpha) * np.log1p(d / safe_near)),
            far ** (1.0 - alpha),
        ) / ((1.0 - alpha) * g1)
        closed = (mid * (far ** (1.0 - alpha) - near ** (1.0 - alpha)) / (1.0 - alpha)
                  - (far ** (2.0 - alpha) - near ** (2.0 - alpha)) / (2.0 - alpha)) / g1
        # series: I1 = mid^-a / G(1-a) * sum_{k odd} (a)_k / k! * 2 (d/2)^(k+2) / (k+2) * mid^-k
        r = (0.5 * d) / mid
        term_coef = 1.0
        series = np.zeros_like(mid)
        rk = r.copy()  # r^k for k = 1
        for k in range(1, 12, 2):
            # (alpha)_k / k!
            if k == 1:
                term_coef = alpha
            else:
                term_coef *= (alpha + k - 2) * (alpha + k - 1) / ((k - 1) * k)
            series += term_coef * 2.0 * rk / (k + 2)
            rk = rk * r * r
        series *= mid ** (-alpha) * (0.5 * d) ** 2 / g1
        i1 = np.where(r < 1.0 / 16.0, series, closed)
    return i0, i1


@dataclass(frozen=True)
class SoeKernel:
    """Sum-of-exponentials approximation ``K(tau) ~ sum_i weights_i exp(-rates_i tau)``.

    Built from the trapezoidal rule in ``x = log s`` applied to the Laplace representation
    ``K(tau) = sin(pi alpha)/pi * int e^(alpha x) exp(-e^x tau) dx``, with every node below the
    truncation lumped into one moment-matched exponential.  It is accurate to relative ``tolerance`` for
    ``tau`` in ``[tau_min, tau_max]`` and degrades slowly (it under-weights the far past) beyond ``tau_max``.
    Construction costs well under a millisecond, so every fractional order can have its own kernel.
    """

    alpha: float
    tau_min: float
    tau_max: float
    tolerance: float
    rates: np.ndarray
    weights: np.ndarray

    @classmethod
    def build(cls, alpha: float, tau_min: float, tau_max: float, tolerance: float) -> "SoeKernel":
        alpha = _check_alpha(alpha)
        if not (0.0 < tau_min < tau_max and math.isfinite(tau_max)):
            raise ValueError(f"SOE range [{tau_min!r}, {tau_max!r}] must satisfy 0 < tau_min < tau_max < inf")
        if not (1e-15 <= tolerance <= 1e-2):
            raise ValueError(f"SOE tolerance = {tolerance!r} must lie in [1e-15, 1e-2]")
        eps = tolerance / 3.0  # split the budget over discretisation, top and bottom truncation
        # step in x: Poisson-summation error 2 |Gamma(alpha + i 2 pi / h)| / Gamma(alpha) <= eps
        lg_alpha = special.gammaln(alpha)

        def aliasing(h: float) -> float:
            return math.log(2.0) + special.loggamma(complex(alpha, 2.0 * math.pi / h)).real - lg_alpha

        lo, hi = 1e-3, 5.0
        for _ in range(60):
            h = 0.5 * (lo + hi)
            if aliasing(h) > math.log(eps):
                hi = h
            else:
                lo = h
        h = lo
        # top: drop rates whose contribution at tau_min is below eps (regularised upper incomplete gamma);
        # for alpha -> 0 every rate qualifies and the inverse underflows, so keep rates up to 1/tau_min
        x_hi = math.log(max(special.gammainccinv(alpha, eps), 1.0) / tau_min)
        # bottom: the lumped node is exact to first order; its second moment sets the cut
        y = (2.0 * eps * (alpha + 2.0) * math.gamma(alpha)) ** (1.0 / (alpha + 2.0))
        x_lo = math.log(y / tau_max)
        n = int(math.ceil((x_hi - x_lo) / h)) + 1
        x = x_lo + h * np.arange(n)
        scale = math.sin(math.pi * alpha) / math.pi
        rates = np.exp(x)
        weights = scale * h * np.exp(alpha * x)
        # lumped tail: nodes x_lo - j h, j >= 1 (geometric sums of their weight and first moment)
        q0 = math.exp(-alpha * h)
        q1 = math.exp(-(alpha + 1.0) * h)
        w_tail = scale * h * math.exp(alpha * x_lo) * q0 / (1.0 - q0)
        m_tail = scale * h * math.exp((alpha + 1.0) * x_lo) * q1 / (1.0 - q1)
        rates = np.concatenate(([m_tail / w_tail], rates))
        weights = np.concatenate(([w_tail], weights))
        return cls(alpha, float(tau_min), float(tau_max), float(tolerance), rates, weights)

    def __call__(self, tau: np.ndarray) -> np.ndarray:
        """Evaluate the approximated kernel at ``tau``."""
        tau = np.asarray(tau, dtype=float)
        return np.exp(-np.multiply.outer(tau, self.rates)) @ self.weights

    @property
    def size(self) -> int:
        """Number of exponentials."""
        return int(self.rates.size)


class CaputoMemory(ABC):
    """Step-by-step Caputo derivative of order ``alpha`` of a signal ``f`` with ``f(0) = 0``.

    Use per step: ``w0, rest = memory.split(dt)``; the derivative at the new point is
    ``w0 * f_new + rest``; once ``f_new`` is known call ``memory.commit(f_new, dt)``, which returns it.
    """

    def __init__(self, alpha: float):
        self.alpha = _check_alpha(alpha)
        self.steps = 0          # number of committed intervals
        self.f_last = 0.0       # f at the newest time point
        self.secant_last = 0.0  # secant slope of the newest committed interval
        self.dt_last = 0.0      # length of the newest committed interval
        self._newest: Dict[Tuple[float, float], Tuple[float, float, float]] = {}

    def _newest_coefficients(self, dt: float) -> Tuple[float, float, float]:
        """Weights of the newest interval: derivative = a * f_new + b * f_last + c * secant_last."""
        key = (dt, self.dt_last)
        coef = self._newest.get(key)
        if coef is None:
            i0, i1 = newest_interval_moments(self.alpha, dt)
            if self.steps == 0:
                coef = (i0 / dt, -i0 / dt, 0.0)
            else:
                # sigma = (f_new - f_last)/dt, kappa = 2 (sigma - secant_last) / (dt + dt_last)
                q = 2.0 / (dt + self.dt_last)
                a = i0 / dt + i1 * q / dt
                coef = (a, -a, -i1 * q)
            if len(self._newest) >= _CACHE_LIMIT:
                self._newest.clear()
            self._newest[key] = coef
        return coef

    def split(self, dt: float) -> Tuple[float, float]:
        """Return ``(w0, rest)`` such that ``D^alpha f(t + dt) = w0 * f(t + dt) + rest``."""
        a, b, c = self._newest_coefficients(dt)
        return a, b * self.f_last + c * self.secant_last + self._history(dt)

    def commit(self, f_new: float, dt: float) -> None:
        """Append the value ``f_new`` reached after a step ``dt``."""
        sigma = (f_new - self.f_last) / dt
        kappa = 0.0 if self.steps == 0 else 2.0 * (sigma - self.secant_last) / (dt + self.dt_last)
        self._absorb(sigma, kappa, dt)
        self.steps += 1
        self.f_last = f_new
        self.secant_last = sigma
        self.dt_last = dt

    @abstractmethod
    def _history(self, dt: float) -> float:
        """Contribution of all committed intervals at the time ``dt`` after the newest point."""

    @abstractmethod
    def _absorb(self, sigma: float, kappa: float, dt: float) -> None:
        """Store a newly committed interval of length ``dt``."""

    # --- state -------------------------------------------------------------------------------------
    def get_state(self) -> dict:
        """A self-contained copy of the memory state (plain floats, ints and lists)."""
        return {"steps": self.steps, "f_last": self.f_last, "secant_last": self.secant_last,
                "dt_last": self.dt_last, **self._get_arrays()}

    def set_state(self, state: dict) -> None:
        """Restore a state produced by :meth:`get_state` of a memory with the same configuration."""
        steps = int(state["steps"])
        scalars = {k: float(state[k]) for k in ("f_last", "secant_last", "dt_last")}
        if steps < 0 or not all(math.isfinite(v) for v in scalars.values()) or scalars["dt_last"] < 0.0:
            raise ValueError(f"memory state is invalid: steps = {steps}, {scalars}")
        self.steps = steps
        self.f_last, self.secant_last, self.dt_last = scalars["f_last"], scalars["secant_last"], scalars["dt_last"]
        self._set_arrays(state)

    def snapshot(self) -> tuple:
        """A cheap copy of the state to :meth:`rollback` to (for undoing a failed step)."""
        return (self.steps, self.f_last, self.secant_last, self.dt_last, self._snapshot_history())

    def rollback(self, snapshot: tuple) -> None:
        """Return to the state of :meth:`snapshot`."""
        self.steps, self.f_last, self.secant_last, self.dt_last, history = snapshot
        self._rollback_history(history)

    @abstractmethod
    def _snapshot_history(self):
        ...

    @abstractmethod
    def _rollback_history(self, history) -> None:
        ...

    @abstractmethod
    def _get_arrays(self) -> dict:
        ...

    @abstractmethod
    def _set_arrays(self, state: dict) -> None:
        ...

    @property
    @abstractmethod
    def state_bytes(self) -> int:
        """Bytes of numerical state the memory holds (history arrays included)."""


class ExactMemory(CaputoMemory):
    """Full-history reference: every interval is integrated against the exact kernel at every step.

    Cost and storage at step ``n`` are O(n).  Meant as the reference for tests and short runs.
    """

    def __init__(self, alpha: float):
        super().__init__(alpha)
        self._capacity = 1024
        self._ends = np.zeros(self._capacity)     # t_k relative to the time origin of the memory
        self._sigma = np.zeros(self._capacity)
        self._kappa = np.zeros(self._capacity)
        self._lengths = np.zeros(self._capacity)
        self.time = 0.0

    def _history(self, dt: float) -> float:
        n = self.steps
        if n == 0:
            return 0.0
        t_new = self.time + dt
        near = t_new - self._ends[:n]
        far = near + self._lengths[:n]
        i0, i1 = interval_moments(self.alpha, near, far)
        return float(self._sigma[:n] @ i0 + self._kappa[:n] @ i1)

    def _absorb(self, sigma: float, kappa: float, dt: float) -> None:
        n = self.steps
        if n == self._capacity:
            self._capacity *= 2
            for name in ("_ends", "_sigma", "_kappa", "_lengths"):
                old = getattr(self, name)
                new = np.zeros(self._capacity)
                new[:n] = old
                setattr(self, name, new)
        self.time += dt
        self._ends[n] = self.time
        self._sigma[n] = sigma
        self._kappa[n] = kappa
        self._lengths[n] = dt

    def _snapshot_history(self):
        return self.time  # the arrays are append-only: rolling back the step count discards newer entries

    def _rollback_history(self, history) -> None:
        self.time = history

    def _get_arrays(self) -> dict:
        n = self.steps
        return {"time": self.time, "ends": self._ends[:n].tolist(), "sigma": self._sigma[:n].tolist(),
                "kappa": self._kappa[:n].tolist(), "lengths": self._lengths[:n].tolist()}

    def _set_arrays(self, state: dict) -> None:
        n = self.steps
        arrays = [_finite_array(state[k], k) for k in ("ends", "sigma", "kappa", "lengths")]
        if any(a.shape != (n,) for a in arrays):
            raise ValueError(f"exact-memory state is inconsistent: {n} steps but arrays of other length")
        self._capacity = max(1024, 2 * n)
        for name, a in zip(("_ends", "_sigma", "_kappa", "_lengths"), arrays):
            buf = np.zeros(self._capacity)
            buf[:n] = a
            setattr(self, name, buf)
        self.time = float(state["time"])

    @property
    def state_bytes(self) -> int:
        return 4 * 8 * self.steps


class FastMemory(CaputoMemory):
    """Sum-of-exponentials history: fixed cost and storage per step.

    The history is ``sum_i w_i exp(-s_i dt) U_i`` where ``U_i`` collects the committed intervals
    integrated against ``exp(-s_i (t_last - s))``; committing an interval updates ``U`` in place.
    Accuracy is set by the kernel (:class:`SoeKernel`): relative ``tolerance`` on ``[tau_min, tau_max]``.
    """

    def __init__(self, kernel: SoeKernel):
        super().__init__(kernel.alpha)
        self.kernel = kernel
        self._u = np.zeros(kernel.size)
        self._coef: Dict[float, Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}

    def _coefficients(self, dt: float):
        """(decay, weighted decay, a, b) for a step ``dt``: exp(-s dt), w exp(-s dt), int e^-su, int (dt/2-u) e^-su."""
        coef = self._coef.get(dt)
        if coef is None:
            if dt < self.kernel.tau_min * (1.0 - 1e-12):
                raise ValueError(f"step {dt!r} s is shorter than the fractional memory's smallest supported "
                                 f"step {self.kernel.tau_min!r} s")
            z = self.kernel.rates * dt
            decay = np.exp(-z)
            a = dt * np.where(z > 0.0, -np.expm1(-z) / np.where(z > 0.0, z, 1.0), 1.0)
            # g(z) = int_0^1 (1/2 - v) e^(-z v) dv, series for small z (closed form cancels there)
            small = z < 0.1
            zs = np.where(small, z, 0.0)
            series = np.zeros_like(z)
            term = np.ones_like(z)
            for k in range(1, 12):
                term = term * zs / k
                series += (-1.0) ** (k + 1) * term * k / (2.0 * (k + 1) * (k + 2))
            zc = np.where(small, 1.0, z)
            closed = 0.5 * (-np.expm1(-zc)) / zc - (1.0 - np.exp(-zc) * (1.0 + zc)) / zc ** 2
            b = dt * dt * np.where(small, series, closed)
            if len(self._coef) >= _CACHE_LIMIT:
                self._coef.clear()
            coef = (decay, self.kernel.weights * decay, a, b)
            self._coef[dt] = coef
        return coef

    def _history(self, dt: float) -> float:
        return float(self._coefficients(dt)[1] @ self._u)

    def _absorb(self, sigma: float, kappa: float, dt: float) -> None:
        decay, _, a, b = self._coefficients(dt)
        u = self._u
        u *= decay
        u += sigma * a + kappa * b

    def _snapshot_history(self):
        return self._u.copy()

    def _rollback_history(self, history) -> None:
        self._u = history

    def _get_arrays(self) -> dict:
        return {"u": self._u.tolist()}

    def _set_arrays(self, state: dict) -> None:
        u = _finite_array(state["u"], "u")
        if u.shape != self._u.shape:
            raise ValueError(f"fast-memory state has {u.size} exponentials, this memory has {self._u.size}")
        self._u = u.copy()

    @property
    def state_bytes(self) -> int:
        # the history vector plus the kernel (rates, weights) and one set of step coefficients
        return 8 * self.kernel.size * 7
