"""Incremental Riemann-Liouville integral of order beta in [0, 1) for the fractional-order inerter.

The inerter force is ``F = b * D^mu xr`` with ``1 < mu <= 2`` (Caputo).  We evaluate it as the fractional
integral of order ``beta = 2 - mu`` of the relative acceleration ``g = ar = xr''``::

    D^mu xr(t) = I^beta g(t) = integral_0^t g(s) K(t - s) ds,     K(tau) = tau^(beta-1) / Gamma(beta)

(equivalently the Caputo derivative of order ``alpha = mu - 1 = 1 - beta`` of the relative velocity; the
kernel is the same).  The memory holds ``g`` only, so a switching inertance ``b`` merely scales its output,
and as ``mu -> 2`` the kernel concentrates at ``tau = 0`` and ``I^beta g -> g``: the ordinary inerter.

Discretisation (product trapezoidal rule): ``g`` is linear on every step ``[t_k, t_k + dt]`` between a
start value (its right limit at ``t_k``, which may differ from the end value of the step before when the
road input or the inertance jumps) and an end value; that is exactly the acceleration the trapezoidal
rule of the quarter car assumes, so velocity update and inerter force are one discretisation.  Each
interval is integrated against the exact kernel; the newest one gives the weights of
:meth:`AccelerationMemory.weights` (``w_end = dt^beta / Gamma(2 + beta)``, which tends to 1 as
``beta -> 0``), so the caller treats the inerter implicitly.  Second order for smooth ``g``.

Every substep asks :meth:`AccelerationMemory.history` for the contribution of all committed intervals
at its end and then commits its own with :meth:`AccelerationMemory.push`.  The committed past is summed

* exactly, by :class:`ExactMemory` (cost and storage grow linearly with the step count; a reference), or
* through a sum-of-exponentials kernel ``K(tau) ~ sum_i w_i exp(-s_i tau)`` by :class:`FastMemory`,
  whose cost per substep and state size are fixed (a few dozen exponentials: one recursion each,
  evaluated by the compiled kernel, :mod:`kernel`, which the quarter car steps with).

mu = 2 (beta = 0) is the ordinary inerter and needs no memory (see :mod:`quarter_car`).
"""
from __future__ import annotations

import ctypes
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Dict, Tuple

import numpy as np
from scipy import special

from .kernel import LIB

#: largest number of distinct step sizes whose coefficients a memory keeps cached
_CACHE_LIMIT = 32


def _check_alpha(alpha: float) -> float:
    if not (isinstance(alpha, (int, float)) and 0.0 < alpha < 1.0):
        raise ValueError(f"fractional order alpha = {alpha!r} must satisfy 0 < alpha < 1")
    return float(alpha)


def _check_keys(state: dict, expected: set, what: str) -> None:
    """ValueError unless the state dict ``state`` has exactly the ``expected`` keys."""
    if not isinstance(state, dict) or set(state) != expected:
        found = sorted(state) if isinstance(state, dict) else type(state).__name__
        raise ValueError(f"{what} state must have exactly the entries {sorted(expected)}; it has {found}")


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


class AccelerationMemory(ABC):
    """Step-by-step fractional integral ``I^beta g`` (``beta = 1 - alpha``) of a piecewise-linear signal.

    Use per substep of length ``dt`` on which ``g`` goes linearly from ``s`` to ``e``::

        w_start, w_end = memory.weights(dt)
        value = w_end * e + w_start * s + memory.history(dt)    # I^beta g at the substep's end
        memory.push(dt, s, e)
    """

    def __init__(self, alpha: float):
        self.alpha = _check_alpha(alpha)
        self._weights: Dict[float, Tuple[float, float]] = {}

    def weights(self, dt: float) -> Tuple[float, float]:
        """Exact weights ``(w_start, w_end)`` of the newest interval's start and end values."""
        coef = self._weights.get(dt)
        if coef is None:
            i0, i1 = newest_interval_moments(self.alpha, dt)
            coef = (0.5 * i0 - i1 / dt, 0.5 * i0 + i1 / dt)
            if len(self._weights) >= _CACHE_LIMIT:
                self._weights.clear()
            self._weights[dt] = coef
        return coef

    @abstractmethod
    def history(self, dt: float) -> float:
        """Contribution of every committed interval to ``I^beta g`` at ``dt`` after the last one."""

    @abstractmethod
    def push(self, dt: float, start: float, end: float) -> None:
        """Commit an interval of length ``dt`` on which ``g`` goes linearly from ``start`` to ``end``."""

    @abstractmethod
    def get_state(self) -> dict:
        """A self-contained copy of the memory state (plain floats, ints and lists)."""

    @abstractmethod
    def set_state(self, state: dict) -> None:
        """Restore a state produced by :meth:`get_state` of a memory with the same configuration."""

    @property
    @abstractmethod
    def state_bytes(self) -> int:
        """Bytes of numerical state the memory holds (history arrays included)."""


class ExactMemory(AccelerationMemory):
    """Full-history reference: every interval is integrated against the exact kernel at every substep.

    Cost and storage at step ``n`` are O(n).  Meant as the reference for tests and short runs.
    """

    def __init__(self, alpha: float):
        super().__init__(alpha)
        self.steps = 0
        self._capacity = 1024
        self._ends = np.zeros(self._capacity)     # t_k relative to the time origin of the memory
        self._sigma = np.zeros(self._capacity)    # mean of g on the interval
        self._kappa = np.zeros(self._capacity)    # slope of g on the interval
        self._lengths = np.zeros(self._capacity)
        self.time = 0.0

    def history(self, dt: float) -> float:
        m = self.steps
        if not m:
            return 0.0
        near = (self.time + dt) - self._ends[:m]
        i0, i1 = interval_moments(self.alpha, near, near + self._lengths[:m])
        return float(i0 @ self._sigma[:m] + i1 @ self._kappa[:m])

    def push(self, dt: float, start: float, end: float) -> None:
        m = self.steps
        if m == self._capacity:
            self._capacity *= 2
            for name in ("_ends", "_sigma", "_kappa", "_lengths"):
                old = getattr(self, name)
                new = np.zeros(self._capacity)
                new[:m] = old[:m]
                setattr(self, name, new)
        self.time += dt
        self._ends[m] = self.time
        self._sigma[m] = 0.5 * (start + end)
        self._kappa[m] = (end - start) / dt
        self._lengths[m] = dt
        self.steps = m + 1

    def snapshot(self) -> tuple:
        """A copy of the state to :meth:`rollback` to (the arrays are append-only: the count suffices)."""
        return self.steps, self.time

    def rollback(self, snapshot: tuple) -> None:
        self.steps, self.time = snapshot

    def get_state(self) -> dict:
        n = self.steps
        return {"steps": n, "time": self.time, "ends": self._ends[:n].tolist(), "sigma": self._sigma[:n].tolist(),
                "kappa": self._kappa[:n].tolist(), "lengths": self._lengths[:n].tolist()}

    def set_state(self, state: dict) -> None:
        _check_keys(state, {"steps", "time", "ends", "sigma", "kappa", "lengths"}, "exact-memory")
        n = int(state["steps"])
        if n < 0:
            raise ValueError(f"memory state is invalid: steps = {n}")
        arrays = [_finite_array(state[k], k) for k in ("ends", "sigma", "kappa", "lengths")]
        if any(a.shape != (n,) for a in arrays):
            raise ValueError(f"exact-memory state is inconsistent: {n} steps but arrays of other length")
        time = float(state["time"])
        if not math.isfinite(time):
            raise ValueError(f"exact-memory state time = {time!r} is not finite")
        self._capacity = max(1024, 2 * n)
        for name, a in zip(("_ends", "_sigma", "_kappa", "_lengths"), arrays):
            buf = np.zeros(self._capacity)
            buf[:n] = a
            setattr(self, name, buf)
        self.steps, self.time = n, time

    @property
    def state_bytes(self) -> int:
        return 4 * 8 * self.steps


def _pointer(array: np.ndarray):
    return array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class SoeCoefficients:
    """What one substep length ``dt`` needs of a sum-of-exponentials kernel, as arrays the compiled kernel reads.

    ``decay = exp(-s dt)``; ``p``, ``q``: weights of an interval's start and end values in the history
    vector (exact integrals of the linear interpolant against ``exp(-s (t_end - u))``); ``wdecay = w decay``.
    """

    def __init__(self, kernel: "SoeKernel", dt: float):
        z = kernel.rates * dt
        decay = np.exp(-z)
        a = dt * np.where(z > 0.0, -np.expm1(-z) / np.where(z > 0.0, z, 1.0), 1.0)
        # g(z) = int_0^1 (1/2 - v) e^(-z v) dv, series for small z (the closed form cancels there)
        small = z < 0.1
        zs = np.where(small, z, 0.0)
        series = np.zeros_like(z)
        term = np.ones_like(z)
        for k in range(1, 12):
            term = term * zs / k
            series += (-1.0) ** (k + 1) * term * k / (2.0 * (k + 1) * (k + 2))
        zc = np.where(small, 1.0, z)
        closed = 0.5 * (-np.expm1(-zc)) / zc - (1.0 - np.exp(-zc) * (1.0 + zc)) / zc ** 2
        b = dt * np.where(small, series, closed)   # int (dt/2 - u) e^(-s u) du / dt
        self.arrays = tuple(np.ascontiguousarray(v) for v in (decay, 0.5 * a - b, 0.5 * a + b, kernel.weights * decay))
        self.decay, self.p, self.q, self.wdecay = (_pointer(v) for v in self.arrays)


class FastMemory(AccelerationMemory):
    """Sum-of-exponentials history: fixed cost and storage per substep.

    The history is ``sum_i w_i exp(-s_i tau) u_i`` where ``u_i`` collects the committed intervals
    integrated against ``exp(-s_i (t_last - s))``; committing an interval is one recursion per
    exponential.  Accuracy is set by the kernel (:class:`SoeKernel`): relative ``tolerance`` on
    ``[tau_min, tau_max]``.  The arrays are shared with the compiled kernel, which updates them in place.
    """

    def __init__(self, kernel: SoeKernel):
        super().__init__(kernel.alpha)
        self.kernel = kernel
        self.u = np.zeros(kernel.size)
        self.backup = np.zeros(kernel.size)   # the kernel's scratch for undoing a diverged step
        self.u_pointer, self.backup_pointer = _pointer(self.u), _pointer(self.backup)
        self._coefficients: Dict[float, SoeCoefficients] = {}

    def coefficients(self, dt: float) -> SoeCoefficients:
        """The kernel's arrays for substeps of length ``dt`` (cached)."""
        coef = self._coefficients.get(dt)
        if coef is None:
            if dt < self.kernel.tau_min * (1.0 - 1e-12):
                raise ValueError(f"step {dt!r} s is shorter than the fractional memory's smallest supported "
                                 f"step {self.kernel.tau_min!r} s")
            if len(self._coefficients) >= _CACHE_LIMIT:
                self._coefficients.clear()
            coef = self._coefficients[dt] = SoeCoefficients(self.kernel, dt)
        return coef

    def history(self, dt: float) -> float:
        return LIB.fosusp_soe_history(self.kernel.size, self.coefficients(dt).wdecay, self.u_pointer)

    def push(self, dt: float, start: float, end: float) -> None:
        c = self.coefficients(dt)
        LIB.fosusp_soe_push(self.kernel.size, c.decay, c.p, c.q, self.u_pointer, start, end)

    def get_state(self) -> dict:
        return {"u": self.u.tolist()}

    def set_state(self, state: dict) -> None:
        _check_keys(state, {"u"}, "fast-memory")
        u = _finite_array(state["u"], "u")
        if u.shape != (self.kernel.size,):
            raise ValueError(f"fast-memory state has {u.size} exponentials, this memory has {self.kernel.size}")
        self.u[:] = u   # in place: the compiled kernel holds the array's address

    @property
    def state_bytes(self) -> int:
        # the history vector, its backup and the kernel (rates, weights); the cached coefficient arrays
        # derive from the kernel and the step (four arrays per step length) and are not state
        return 8 * 4 * self.kernel.size
