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
  evaluated by the compiled kernel, :mod:`kernel`, which the quarter car steps with).  The exponentials
  are accurate only for distances of at least ``tau_min``; the intervals that ended less than
  ``tau_min`` ago are integrated exactly, so steps of any length, however irregular, keep the accuracy.

The interval integrals (the exact moments of the kernel) are computed once, by the compiled kernel,
for both memories.

mu = 2 (beta = 0) is the ordinary inerter and needs no memory (see :mod:`quarter_car`).
"""
from __future__ import annotations

import ctypes
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Dict, Optional, Tuple

import numpy as np
from scipy import special

from .kernel import LIB, Memory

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


def interval_moments(alpha: float, near: float, length: float) -> Tuple[float, float]:
    """Exact kernel moments over the distances ``tau in [near, near + length]`` (``tau``: back in time).

    Returns ``(I0, I1)``: ``I0 = int K(tau) dtau`` and ``I1 = int (tau_mid - tau) K(tau) dtau``; an interval
    on which ``g`` has mean ``sigma`` and slope ``kappa`` contributes ``I0 sigma + I1 kappa``.  Distant
    intervals use a series in ``length / tau_mid`` because the closed form cancels catastrophically there.
    """
    out = (ctypes.c_double * 2)()
    LIB.fosusp_interval_moments(alpha, math.gamma(1.0 - alpha), near, length, out)
    return out[0], out[1]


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
            i0, i1 = interval_moments(self.alpha, 0.0, dt)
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

    Cost and storage at step ``n`` are O(n).  Meant as the reference for tests and short runs.  Distances
    back in time are summed from the interval lengths, newest first (not taken as differences of absolute
    times, which would lose the digits of a very short step far from the time origin).
    """

    _ARRAYS = ("_sigma", "_kappa", "_lengths")

    def __init__(self, alpha: float):
        super().__init__(alpha)
        self.steps = 0
        self._capacity = 1024
        self._sigma = np.zeros(self._capacity)    # mean of g on the interval
        self._kappa = np.zeros(self._capacity)    # slope of g on the interval
        self._lengths = np.zeros(self._capacity)
        self._gamma1 = math.gamma(1.0 - self.alpha)

    def history(self, dt: float) -> float:
        m = self.steps
        if not m:
            return 0.0
        return LIB.fosusp_exact_history(self.alpha, self._gamma1, m, dt, _pointer(self._lengths),
                                        _pointer(self._sigma), _pointer(self._kappa))

    def push(self, dt: float, start: float, end: float) -> None:
        m = self.steps
        if m == self._capacity:
            self._capacity *= 2
            for name in self._ARRAYS:
                old = getattr(self, name)
                new = np.zeros(self._capacity)
                new[:m] = old[:m]
                setattr(self, name, new)
        self._sigma[m] = 0.5 * (start + end)
        self._kappa[m] = (end - start) / dt
        self._lengths[m] = dt
        self.steps = m + 1

    def snapshot(self) -> int:
        """What to :meth:`rollback` to (the arrays are append-only: the count suffices)."""
        return self.steps

    def rollback(self, snapshot: int) -> None:
        self.steps = snapshot

    def get_state(self) -> dict:
        n = self.steps
        return {"steps": n, "sigma": self._sigma[:n].tolist(), "kappa": self._kappa[:n].tolist(),
                "lengths": self._lengths[:n].tolist()}

    def set_state(self, state: dict) -> None:
        _check_keys(state, {"steps", "sigma", "kappa", "lengths"}, "exact-memory")
        n = int(state["steps"])
        if n < 0:
            raise ValueError(f"memory state is invalid: steps = {n}")
        arrays = [_finite_array(state[k], k) for k in ("sigma", "kappa", "lengths")]
        if any(a.shape != (n,) for a in arrays):
            raise ValueError(f"exact-memory state is inconsistent: {n} steps but arrays of other length")
        if not np.all(arrays[2] > 0.0):
            raise ValueError("exact-memory state entry 'lengths' must hold positive interval lengths")
        self._capacity = max(1024, 2 * n)
        for name, a in zip(self._ARRAYS, arrays):
            buf = np.zeros(self._capacity)
            buf[:n] = a
            setattr(self, name, buf)
        self.steps = n

    @property
    def state_bytes(self) -> int:
        return 3 * 8 * self.steps


def _pointer(array: np.ndarray):
    return array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class SoeCoefficients:
    """What substeps of one length ``dt`` need of a sum-of-exponentials kernel (arrays the compiled kernel reads).

    ``decay = exp(-s dt)``, ``wdecay = w decay``; ``fold_p``, ``fold_q``: weights, in the history vector, of
    the start and end values of an interval of length ``dt`` that ended ``dt`` ago (``decay`` times the exact
    integrals of the linear interpolant against ``exp(-s (t_end - u))``); ``previous``: the exact weights of
    that interval's start and end values in ``I^beta g`` one more ``dt`` later.
    """

    def __init__(self, kernel: "SoeKernel", dt: float):
        self.arrays = tuple(np.zeros(kernel.size) for _ in range(4))
        LIB.fosusp_soe_coefficients(kernel.size, _pointer(kernel.rates), _pointer(kernel.weights), dt,
                                    *(_pointer(a) for a in self.arrays))
        self.decay, self.wdecay, self.fold_p, self.fold_q = (_pointer(a) for a in self.arrays)
        i0, i1 = interval_moments(kernel.alpha, dt, dt)
        self.previous = (0.5 * i0 - i1 / dt, 0.5 * i0 + i1 / dt)


class FastMemory(AccelerationMemory):
    """Sum-of-exponentials history with exact recent intervals: fixed cost and storage per substep.

    The history is ``sum_i w_i exp(-s_i tau) u_i`` where ``u_i`` collects the intervals that ended at least
    ``tau_min`` before the current node, integrated against ``exp(-s_i (t - s))``; the younger ones (with
    substeps of at least ``tau_min``: just the newest) are integrated exactly against the kernel, so the
    exponentials are never evaluated closer than ``tau_min``, whatever the next step.  Up to
    ``RECENT_CAPACITY`` (64) intervals are kept exact; more than that within ``tau_min`` folds the oldest
    early, where the kernel's accuracy below ``tau_min`` then applies to it.  Accuracy is set by the kernel
    (:class:`SoeKernel`): relative ``tolerance`` on ``[tau_min, tau_max]``.  Every array is shared with the
    compiled kernel (``Memory`` in kernel.c), which updates them in place.
    """

    def __init__(self, kernel: SoeKernel):
        super().__init__(kernel.alpha)
        self.kernel = kernel
        self.u = np.zeros(kernel.size)
        self.backup = np.zeros(kernel.size)   # the kernel's scratch for undoing a diverged step
        self._rates = np.ascontiguousarray(kernel.rates)
        self.record = Memory(size=kernel.size, alpha=kernel.alpha, gamma1=math.gamma(1.0 - kernel.alpha),
                             tau_min=kernel.tau_min, rates=_pointer(self._rates), u=_pointer(self.u),
                             backup=_pointer(self.backup), dt=math.nan)
        self._reference = ctypes.byref(self.record)
        self._coefficients: Dict[float, SoeCoefficients] = {}
        self._in_use: Optional[SoeCoefficients] = None   # kept alive while the record points into it

    def use(self, dt: float) -> None:
        """Point the record at the coefficients of substeps of length ``dt`` (computed once, then cached)."""
        record = self.record
        if dt == record.dt:
            return
        coef = self._coefficients.get(dt)
        if coef is None:
            if len(self._coefficients) >= _CACHE_LIMIT:
                self._coefficients.clear()
            coef = self._coefficients[dt] = SoeCoefficients(self.kernel, dt)
        record.decay, record.wdecay, record.fold_p, record.fold_q = coef.decay, coef.wdecay, coef.fold_p, coef.fold_q
        record.prev_start, record.prev_end = coef.previous
        record.dt, self._in_use = dt, coef

    def history(self, dt: float) -> float:
        self.use(dt)
        return LIB.fosusp_memory_history(self._reference, dt)

    def push(self, dt: float, start: float, end: float) -> None:
        self.use(dt)
        LIB.fosusp_memory_push(self._reference, dt, start, end)

    def get_state(self) -> dict:
        record = self.record
        recent = [[record.length[j], record.start[j], record.end[j], record.age[j]] for j in range(record.recent)]
        return {"u": self.u.tolist(), "recent": recent}

    def set_state(self, state: dict) -> None:
        _check_keys(state, {"u", "recent"}, "fast-memory")
        u = _finite_array(state["u"], "u")
        if u.shape != (self.kernel.size,):
            raise ValueError(f"fast-memory state has {u.size} exponentials, this memory has {self.kernel.size}")
        recent = np.asarray(state["recent"], dtype=float).reshape(-1, 4) if len(state["recent"]) else np.zeros((0, 4))
        capacity = len(self.record.length)
        if not (recent.shape[0] <= capacity and np.all(np.isfinite(recent))):
            raise ValueError(f"fast-memory state entry 'recent' must hold at most {capacity} rows of 4 finite numbers")
        lengths, ages = recent[:, 0], recent[:, 3]
        if recent.shape[0] and not (np.all(lengths > 0.0) and ages[-1] == 0.0 and np.all(np.diff(ages) < 0.0)):
            raise ValueError("fast-memory state entry 'recent' must list intervals of positive length, oldest first, "
                             "with ages falling to 0 at the newest")
        self.u[:] = u   # in place: the compiled kernel holds the array's address
        record = self.record
        record.recent = recent.shape[0]
        for j, (length, start, end, age) in enumerate(recent):
            record.length[j], record.start[j], record.end[j], record.age[j] = length, start, end, age

    @property
    def state_bytes(self) -> int:
        # the history vector, its backup and the kernel (rates, weights), and the recent intervals; the cached
        # coefficient arrays derive from the kernel and the step (four arrays per step length) and are not state
        return 8 * 4 * self.kernel.size + 8 * 4 * len(self.record.length)
