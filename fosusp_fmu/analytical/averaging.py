"""First-order averaging of the AVS-switched inerter under a harmonic road.

The AVS inerter force is replaced by its first harmonic ``N(w) xr`` (:func:`describing_function`), which
gives the closed-form steady state (:func:`averaging_gains`) and slow-flow equations for the transient
(:func:`slow_flow`).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..suspension import Suspension, check_suspension
from .linear import Gains, check_frequencies, gains_from_impedance

__all__ = ["SlowFlowResult", "averaging_gains", "describing_function", "slow_flow"]


def describing_function(s: Suspension, f, *, caller: str = "describing_function") -> np.ndarray:
    """First-harmonic equivalent N(w) [N/m] of the inerter force b(t) D^mu xr, at f [Hz].

    For xr = a cos(phi) in steady state, D^mu xr = a w^mu cos(phi + mu pi/2) (the Weyl/steady-state
    derivative: (jw)^mu on the principal branch).  With vr = -a w sin(phi), ar = -a w^2 cos(phi),
    ``ar vr = (a^2 w^3 / 2) sin(2 phi)``, so AVS selects b_max on phi in [0, pi/2) and [pi, 3 pi/2):
    ``b(phi) = bbar + (db/2) sgn(sin 2 phi) = bbar + (2 db/pi) sum_{k odd} sin(2 k phi)/k``.  In the
    product with cos(phi + psi), psi = mu pi/2, only
    ``sin(2 phi) cos(phi + psi) = [sin(3 phi + psi) + sin(phi - psi)]/2`` feeds the first harmonic (the
    k >= 3 terms give harmonics 5 and up), so the first harmonic is
    ``a w^mu [bbar cos(phi + psi) + (db/pi) sin(phi - psi)] = Re(N a e^{j phi})`` with

        N(w) = w^mu [bbar e^{j mu pi/2} - j (db/pi) e^{-j mu pi/2}],
        bbar = (b_max + b_min)/2,  db = b_max - b_min,

    i.e. the formula of docs/model.md, confirmed: an added damping ``-(db/pi) w^(mu-1) cos(mu pi/2) >= 0``
    and a negative stiffness ``-(db/pi) w^mu sin(mu pi/2)``.  N does not depend on the amplitude or phase
    of xr (the AVS law is positively homogeneous and switches on xr's own phase).  A linear suspension
    (passive, or lambda_max = lambda_min) returns exactly ``b_max (jw)^mu``.  Refusals name ``caller``.
    """
    check_suspension(s, caller)
    f = check_frequencies(f, caller)
    if s.is_linear:
        return s.b_max * (2j * np.pi * f) ** s.mu
    w = 2.0 * np.pi * f
    psi = s.mu * np.pi / 2.0
    bbar = 0.5 * (s.b_max + s.b_min)
    db = s.b_max - s.b_min
    return w ** s.mu * (bbar * np.exp(1j * psi) - 1j * (db / np.pi) * np.exp(-1j * psi))


def averaging_gains(s: Suspension, f) -> Gains:
    """First-harmonic steady-state gains of the (possibly switching) suspension by averaging.

    The averaged system is linear with the suspension impedance ``Z = k1 + c jw + N(w)``
    (:func:`describing_function`), so the steady state is the linear solve of :func:`linear_gains`
    with that Z; for a linear suspension it is identical to :func:`linear_gains`.  This is also the
    equilibrium of :func:`slow_flow` and equals one-term harmonic balance.

    Accuracy as a model of the switching system: averaging keeps the first harmonic only and switches
    on the phases of the harmonic ar = -w^2 xr, whereas the true ar jumps when b switches (and for
    mu < 2 the valve can slide on ar = 0).  Against time-domain runs of the model core (fmu_src,
    0.2 ms step, 0.8-15 Hz) the first-harmonic gains agreed within 0.5 % for the default SA-FOIB
    (lambda_max = 0.1, mu = 1.7) and within 4 % for mu = 2; with lambda_max = 0.5 the gap grew to 7 %
    (mu = 1.7) and 22 % (mu = 2), largest near 3 Hz between the resonances.
    """
    f = check_frequencies(f, "averaging_gains")
    inerter = describing_function(s, f, caller="averaging_gains")
    return gains_from_impedance(s, f, s.k1 + s.c * (2j * np.pi * f) + inerter)


_T = np.array([[1.0, 0.0], [1.0, -1.0]])
"""(x1, xr) -> (x1, x2) and back (x2 = x1 - xr; the map is its own inverse)."""


def _slow_flow_system(s: Suspension, f: float) -> tuple[np.ndarray, np.ndarray]:
    """Matrix L and road vector g of the slow flow y' = L y + g X0, y = (A1, Ar)."""
    w = 2.0 * np.pi * f
    z = s.k1 + s.c * 1j * w + describing_function(s, f)[0]
    mass = np.diag([s.m1, s.m2])
    stiffness = np.array([[z, -z], [-z, z + s.kt]])
    scale = _T @ np.linalg.inv(mass) / (2j * w)
    return scale @ (w * w * mass - stiffness) @ _T, scale @ np.array([0.0, s.kt])


@dataclass(frozen=True)
class SlowFlowResult:
    """Slowly varying complex amplitudes of the body and relative displacement on a time grid.

    ``x1(t) ~ Re(body(t) e^{j w t})``, ``xr(t) ~ Re(relative(t) e^{j w t})`` for the road
    ``x0 = amplitude cos(w t)``; in the paper's polar variables ``body = a1 e^{j theta1}``,
    ``relative = ar e^{j thetar}``.  ``gains`` holds the first-harmonic gains these amplitudes imply at
    each time (arrays over t, ``gains.f`` constant): BA = -w^2 A1/X0, SDD = Ar/X0,
    WDL = kt (A1 - Ar - X0)/X0.  ``decay_rate`` [1/s] is the slowest decay rate of the slow flow (the
    approach to the steady state goes like exp(-decay_rate t)).
    """

    frequency: float
    amplitude: float
    t: np.ndarray
    body: np.ndarray
    relative: np.ndarray
    gains: Gains
    decay_rate: float

    @property
    def a1(self) -> np.ndarray:
        """Body displacement amplitude [m]."""
        return np.abs(self.body)

    @property
    def ar(self) -> np.ndarray:
        """Suspension deflection amplitude [m]."""
        return np.abs(self.relative)

    @property
    def theta1(self) -> np.ndarray:
        """Body displacement phase [rad] relative to the road."""
        return np.angle(self.body)

    @property
    def thetar(self) -> np.ndarray:
        """Suspension deflection phase [rad] relative to the road."""
        return np.angle(self.relative)


def slow_flow(s: Suspension, f: float, amplitude: float, t_span: tuple[float, float],
              initial: tuple[complex, complex] = (0.0, 0.0), t_eval=None,
              rtol: float = 1e-10, atol: float | None = None) -> SlowFlowResult:
    """Integrate the first-order averaged (slow-flow) equations for the road x0 = amplitude cos(2 pi f t).

    Formulation: complex amplitudes y = (A1, Ar) of the body and relative displacement, x1 = Re(A1 e^{jwt}),
    xr = Re(Ar e^{jwt}) (equivalent to the paper's (a1, theta1, ar, thetar) through A = a e^{j theta},
    but regular at zero amplitude, so the flow can start from rest).  Van der Pol's constraint
    (x' = Re(jw A e^{jwt})) and averaging M x'' = R over one period give, in (x1, x2) coordinates,

        2 j w M A' = w^2 M A + R1(A),   R1 = -K_eq A + (0, kt) X0,   K_eq = [[Z, -Z], [-Z, Z + kt]],

    with M = diag(m1, m2) and Z = k1 + c jw + N(w); y follows by the linear change x2 = x1 - xr (first-order
    averaging commutes with linear coordinate changes).  The equilibrium R1(A) = -w^2 M A is one-term
    harmonic balance, i.e. :func:`averaging_gains`.

    Averaged fractional force: D^mu of the slowly modulated xr = Re(Ar(t) e^{jwt}) is
    Re(e^{jwt} (jw + d/dt)^mu Ar) = Re(e^{jwt} [(jw)^mu Ar + mu (jw)^(mu-1) Ar' + ...]); first-order
    averaging keeps the leading term, w^mu times the phase-shifted harmonic at the current amplitude,
    because Ar' is itself of the order of the forces and its products are second order (as are the
    c A' terms that the van der Pol constraint removes).  The switching instants follow the current
    phase of xr, so the force averages to N(w) Ar at the current amplitude.  The Caputo start-up term
    (zero history) is neglected.  So the inerter's inertia (even at mu = 2) acts through N in the
    forcing, not in M: the transient rates are approximate, the equilibrium is exact for the first harmonic.

    The slow flow is linear (N is amplitude independent); it is integrated with ``solve_ivp`` (DOP853,
    complex state) from ``initial`` (default rest).  ``atol`` defaults to 1e-12 times the amplitude.
    """
    check_suspension(s, "slow_flow")
    if isinstance(f, bool) or not (isinstance(f, numbers.Real) and math.isfinite(f) and f > 0.0):
        raise ValueError(f"slow_flow: f = {f!r} Hz is not allowed; it must be a finite number > 0 [Hz]")
    if isinstance(amplitude, bool) or not (isinstance(amplitude, numbers.Real) and math.isfinite(amplitude)
                                           and amplitude > 0.0):
        raise ValueError(f"slow_flow: amplitude = {amplitude!r} m is not allowed; it must be a finite number > 0 [m]")
    matrix, road = _slow_flow_system(s, f)
    forcing = road * amplitude
    solution = solve_ivp(lambda _t, y: matrix @ y + forcing, t_span, np.asarray(initial, dtype=complex),
                         method="DOP853", t_eval=t_eval, rtol=rtol,
                         atol=1e-12 * abs(amplitude) if atol is None else atol)
    if not solution.success:
        raise RuntimeError(f"slow_flow: the integration failed: {solution.message}")
    body, relative = solution.y
    w = 2.0 * np.pi * f
    gains = Gains(np.full(body.shape, float(f)), -w * w * body / amplitude, relative / amplitude,
                  s.kt * (body - relative - amplitude) / amplitude)
    return SlowFlowResult(frequency=float(f), amplitude=float(amplitude), t=solution.t, body=body,
                          relative=relative, gains=gains,
                          decay_rate=float(-np.max(np.linalg.eigvals(matrix).real)))
