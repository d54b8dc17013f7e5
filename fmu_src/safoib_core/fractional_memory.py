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

Both memories are the model core's (``kernel.c``, the kernel's construction in ``soe.c``); this module
wraps them one interval at a time, for their tests and benchmarks.  The quarter car steps with the
same code inside its compiled step (:mod:`quarter_car`).

mu = 2 (beta = 0) is the ordinary inerter and needs no memory (see :mod:`quarter_car`).
"""
from __future__ import annotations

import ctypes
import math
from abc import ABC, abstractmethod
from typing import Optional, Tuple

import numpy as np

from .kernel import LIB, OK


def _check_alpha(alpha: float) -> float:
    if not (isinstance(alpha, (int, float)) and 0.0 < alpha < 1.0):
        raise ValueError(f"fractional order alpha = {alpha!r} must satisfy 0 < alpha < 1")
    return float(alpha)


def interval_moments(alpha: float, near: float, length: float) -> Tuple[float, float]:
    """Exact kernel moments over the distances ``tau in [near, near + length]`` (``tau``: back in time).

    Returns ``(I0, I1)``: ``I0 = int K(tau) dtau`` and ``I1 = int (tau_mid - tau) K(tau) dtau``; an interval
    on which ``g`` has mean ``sigma`` and slope ``kappa`` contributes ``I0 sigma + I1 kappa``.  Distant
    intervals use a series in ``length / tau_mid`` because the closed form cancels catastrophically there.
    """
    out = (ctypes.c_double * 2)()
    LIB.fosusp_interval_moments(alpha, math.gamma(1.0 - alpha), near, length, out)
    return out[0], out[1]


class SoeKernel:
    """Sum-of-exponentials approximation ``K(tau) ~ sum_i weights_i exp(-rates_i tau)`` (the core's, soe.c).

    Accurate to relative ``tolerance`` for ``tau`` in ``[tau_min, tau_max]``; it degrades slowly (it
    under-weights the far past) beyond ``tau_max``.  Construction takes microseconds, so every fractional
    order can have its own kernel.  Holds the core's fast-memory record with the kernel and an empty
    history, which every :class:`FastMemory` of the kernel starts as a copy of.
    """

    def __init__(self, alpha: float, tau_min: float, tau_max: float, tolerance: float):
        alpha = _check_alpha(alpha)
        if not (0.0 < tau_min < tau_max and math.isfinite(tau_max)):
            raise ValueError(f"SOE range [{tau_min!r}, {tau_max!r}] must satisfy 0 < tau_min < tau_max < inf")
        if not (1e-15 <= tolerance <= 1e-2):
            raise ValueError(f"SOE tolerance = {tolerance!r} must lie in [1e-15, 1e-2]")
        self.alpha, self.tau_min, self.tau_max, self.tolerance = alpha, tau_min, tau_max, tolerance
        self.handle = LIB.fosusp_fast_memory_new(alpha, tau_min, tau_max, tolerance)
        if not self.handle:
            raise MemoryError("the fast memory could not be allocated")
        rates, weights = ctypes.POINTER(ctypes.c_double)(), ctypes.POINTER(ctypes.c_double)()
        size = LIB.fosusp_fast_memory_kernel(self.handle, ctypes.byref(rates), ctypes.byref(weights))
        self.rates = np.ctypeslib.as_array(rates, (size,)).copy()
        self.weights = np.ctypeslib.as_array(weights, (size,)).copy()

    @classmethod
    def build(cls, alpha: float, tau_min: float, tau_max: float, tolerance: float) -> "SoeKernel":
        """The kernel for order ``alpha`` on ``[tau_min, tau_max]`` to ``tolerance`` (one per memory)."""
        return cls(alpha, tau_min, tau_max, tolerance)

    def __del__(self):
        if getattr(self, "handle", None):
            LIB.fosusp_fast_memory_free(self.handle)
            self.handle = None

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

    def weights(self, dt: float) -> Tuple[float, float]:
        """Exact weights ``(w_start, w_end)`` of the newest interval's start and end values."""
        out = (ctypes.c_double * 2)()
        LIB.fosusp_newest_weights(self.alpha, dt, out)
        return out[0], out[1]

    @abstractmethod
    def history(self, dt: float) -> float:
        """Contribution of every committed interval to ``I^beta g`` at ``dt`` after the last one."""

    @abstractmethod
    def push(self, dt: float, start: float, end: float) -> None:
        """Commit an interval of length ``dt`` on which ``g`` goes linearly from ``start`` to ``end``."""


class ExactMemory(AccelerationMemory):
    """Full-history reference: every interval is integrated against the exact kernel at every substep.

    Cost and storage at step ``n`` are O(n).  Meant as the reference for tests and short runs.  Distances
    back in time are summed from the interval lengths, newest first (not taken as differences of absolute
    times, which would lose the digits of a very short step far from the time origin).
    """

    def __init__(self, alpha: float):
        super().__init__(alpha)
        self.handle = LIB.fosusp_exact_memory_new(self.alpha)
        if not self.handle:
            raise MemoryError("the exact memory could not be allocated")

    def __del__(self):
        if getattr(self, "handle", None):
            LIB.fosusp_exact_memory_free(self.handle)
            self.handle = None

    def history(self, dt: float) -> float:
        return LIB.fosusp_exact_memory_history(self.handle, dt)

    def push(self, dt: float, start: float, end: float) -> None:
        if LIB.fosusp_exact_memory_push(self.handle, dt, start, end) != OK:
            raise MemoryError(f"the exact memory could not grow past {self.steps} intervals")

    def append(self, lengths: np.ndarray, sigma: np.ndarray, kappa: np.ndarray) -> None:
        """Commit many intervals at once, given by their lengths and the mean and slope of g on each
        (a long history built in O(n), for tests and benchmarks of long runs)."""
        arrays = [np.ascontiguousarray(a, dtype=float) for a in (lengths, sigma, kappa)]
        n = arrays[0].size
        if any(a.shape != (n,) for a in arrays) or not np.all(arrays[0] > 0.0):
            raise ValueError("lengths, sigma and kappa must be arrays of one length, with positive lengths")
        pointers = [a.ctypes.data_as(ctypes.POINTER(ctypes.c_double)) for a in arrays]
        if LIB.fosusp_exact_memory_append(self.handle, n, *pointers) != OK:
            raise MemoryError(f"the exact memory could not grow past {self.steps} intervals")

    @property
    def steps(self) -> int:
        """Intervals committed so far."""
        return LIB.fosusp_exact_memory_steps(self.handle)

    @property
    def state_bytes(self) -> int:
        """Bytes of history it holds (length, mean and slope of g per interval)."""
        return 3 * 8 * self.steps


class FastMemory(AccelerationMemory):
    """Sum-of-exponentials history with exact recent intervals: fixed cost and storage per substep.

    The history is ``sum_i w_i exp(-s_i tau) u_i`` where ``u_i`` collects the intervals that ended at least
    ``tau_min`` before the current node; the younger ones (with substeps of at least ``tau_min``: just the
    newest) are integrated exactly against the kernel, so the exponentials are never evaluated closer than
    ``tau_min``, whatever the next step.  Up to 64 intervals are kept exact; past that the two neighbours
    shortest together are joined into the one linear piece with the same integral and first moment.
    Accuracy is set by the kernel (:class:`SoeKernel`): relative ``tolerance`` on ``[tau_min, tau_max]``.
    """

    def __init__(self, kernel: SoeKernel, handle: Optional[int] = None):
        super().__init__(kernel.alpha)
        self.kernel = kernel
        self.handle = handle or LIB.fosusp_fast_memory_copy(kernel.handle)
        if not self.handle:
            raise MemoryError("the fast memory could not be allocated")

    def __del__(self):
        if getattr(self, "handle", None):
            LIB.fosusp_fast_memory_free(self.handle)
            self.handle = None

    def copy(self) -> "FastMemory":
        """An independent memory with the same history (continues exactly as this one would)."""
        return FastMemory(self.kernel, LIB.fosusp_fast_memory_copy(self.handle))

    @property
    def cached_lengths(self) -> int:
        """Substep lengths whose coefficients the memory keeps (at most 8)."""
        return LIB.fosusp_fast_memory_cached_lengths(self.handle)

    def history(self, dt: float) -> float:
        return LIB.fosusp_fast_memory_history(self.handle, dt)

    def push(self, dt: float, start: float, end: float) -> None:
        LIB.fosusp_fast_memory_push(self.handle, dt, start, end)

    @property
    def state_bytes(self) -> int:
        """Bytes of numerical state: the history vector, its backup and the kernel, and the recent intervals
        (the cached coefficient arrays derive from the kernel and the step length and are not state)."""
        return 8 * 4 * self.kernel.size + 8 * 4 * 64
