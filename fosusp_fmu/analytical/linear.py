"""Exact frequency responses of the linear quarter car (passive, or lambda_max = lambda_min).

``Z(s) = k1 + c s + b s^mu``, ``Den = (m1 s^2 + Z)(m2 s^2 + Z + kt) - Z^2``, ``X1/X0 = kt Z / Den``,
``X2/X0 = kt (m1 s^2 + Z) / Den``, with s^mu on the principal branch.  :func:`gains_from_impedance` is the
two-mass solve for any suspension impedance Z, shared with the averaging solution (:mod:`.averaging`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..performance import INDICES
from ..suspension import Suspension, check_suspension

__all__ = ["Gains", "check_frequencies", "check_linear", "gains_from_impedance", "linear_gains"]


@dataclass(frozen=True)
class Gains:
    """Complex transfer functions from road displacement x0 to the three indices at frequencies f [Hz].

    Read like a sweep's :class:`~fosusp_fmu.studies.sweeps.FrequencyResponse`: ``gains.frequency`` and
    ``gains["body_acceleration"]`` (the complex gain of an index by name) mean the same on both.
    """

    f: np.ndarray
    body_acceleration: np.ndarray      # [1/s^2]
    suspension_deflection: np.ndarray  # [-]
    wheel_dynamic_load: np.ndarray     # [N/m]

    @property
    def frequency(self) -> np.ndarray:
        """The frequencies [Hz] (``f``)."""
        return self.f

    def __getitem__(self, index: str) -> np.ndarray:
        """The complex gain of one index by name; a KeyError lists the names."""
        if index not in INDICES:
            raise KeyError(f"Gains: {index!r} is not an index of these gains; the indices are "
                           + ", ".join(repr(n) for n in INDICES))
        return getattr(self, index)


def check_linear(s: Suspension, caller: str, remedy: str, why: str = "") -> Suspension:
    """``s``, or a ValueError from ``caller`` (the public function the user called) when it switches: an exact
    linear reference needs a constant inertance.  ``why`` says what linearity gives ``caller`` (after a comma),
    ``remedy`` what to use instead for a switching design."""
    check_suspension(s, caller)
    if not s.is_linear:
        raise ValueError(f"{caller} needs a linear suspension (passive, or lambda_max = lambda_min){why}; {s} "
                         f"switches: {remedy}")
    return s


def check_frequencies(f, caller: str) -> np.ndarray:
    """``f`` [Hz] as a 1-D float array, or a ValueError from ``caller`` naming the values that are not finite
    and >= 0 (a frequency response is defined on those)."""
    f = np.atleast_1d(np.asarray(f, dtype=float))
    bad = f[~(np.isfinite(f) & (f >= 0.0))]
    if f.ndim != 1 or bad.size:
        shown = f"shape {f.shape}" if f.ndim != 1 else ", ".join(map(repr, bad[:3].tolist()))
        raise ValueError(f"{caller}: f = {shown} Hz is not allowed; the frequencies must be a 1-D array of finite "
                         f"values >= 0 [Hz]")
    return f


def gains_from_impedance(s: Suspension, f: np.ndarray, z: np.ndarray) -> Gains:
    """Gains of the two-mass model whose suspension force is ``Z xr`` (Z = k1 + c jw + inerter term)."""
    jw = 2j * np.pi * f
    den = (s.m1 * jw ** 2 + z) * (s.m2 * jw ** 2 + z + s.kt) - z * z
    x1 = s.kt * z / den
    x2 = s.kt * (s.m1 * jw ** 2 + z) / den
    return Gains(f, jw ** 2 * x1, x1 - x2, s.kt * (x2 - 1.0))


def linear_gains(s: Suspension, f, inertance: float | None = None) -> Gains:
    """Exact frequency response of the linear model with constant inertance (default ``b_max``).

    Raises ValueError for a switching suspension (use the averaging solution there).
    """
    if inertance is None:
        check_linear(s, "linear_gains", "use the averaging solution (averaging_gains) for a switching design")
        inertance = s.b_max
    f = check_frequencies(f, "linear_gains")
    jw = 2j * np.pi * f
    return gains_from_impedance(s, f, s.k1 + s.c * jw + inertance * jw ** s.mu)
