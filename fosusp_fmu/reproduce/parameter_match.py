"""A parameter set whose traditional suspension reproduces the paper's traditional RMS row.

The paper reports the traditional suspension's class-C RMS (BA 1.9244 m/s^2, SDD 0.0158 m,
WDL 2666.7 N) but not the masses, springs, damper, road speed or noise convention behind it.  This
study searches m1, m2, k1, kt, c and the speed within physically plausible bounds (:data:`BOUNDS`),
for each noise convention, with the exact stationary RMS of the linear traditional suspension
(:func:`fosusp_fmu.analytical.lyapunov_rms`, milliseconds per evaluation): a least-squares fit of the
three log-ratios to the paper's values, with a small pull towards our defaults (weight
:data:`PULL` on the log-distance) so that, of the many sets that fit (six unknowns, three targets),
the one closest to a typical car is returned.  The set with the smaller largest error is chosen,
ties (both within :data:`MATCH_TOLERANCE`) going to the one closer to the defaults.

The fit is not unique, so the study also returns the *family* of other sets that match within
:data:`MATCH_TOLERANCE`: the best fit of the other noise convention and the matching set with the least
tyre lift-off (the smallest ratio of the wheel load's RMS to the static wheel load, found for each
convention with the match as a constraint; the smaller of the two).  A linear tyre holds only while the tyre stays on
the road: for a Gaussian wheel load the lift-off probability is Phi(-static / RMS), so the ratio is
reported for every set, and every verdict is judged over the whole family.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Tuple

import numpy as np
from scipy.optimize import least_squares, minimize
from scipy.stats import norm

from ..analytical import lyapunov_rms
from ..indices import INDICES, IndexRMS
from ..design.report import PAPER_TABLE_4
from ..roads import CONVENTIONS, RandomRoad
from ..suspension import Suspension
from .models import DEFAULTS, ModelColumn

BOUNDS: Dict[str, Tuple[float, float]] = {
    "m1": (200.0, 600.0), "m2": (25.0, 80.0), "k1": (10e3, 40e3), "kt": (100e3, 400e3),
    "c": (500.0, 4000.0), "speed": (10.0, 30.0)}
"""Plausible ranges: sprung mass per corner [kg], unsprung mass [kg], suspension and tyre stiffness
[N/m], damping [N s/m] and vehicle speed [m/s] of passenger cars and light SUVs."""
PULL = 0.01
"""Weight of the log-distance from the defaults in the fit (small: the fit to the paper dominates)."""
MATCH_TOLERANCE = 0.03
"""Largest relative error [-] on any of the three indices for a set to count as a match."""
START = {"m1": 320.0, "m2": 45.0, "k1": 22000.0, "kt": 190000.0, "c": 1500.0, "speed": 20.0}
"""Start of the search: our defaults at 20 m/s."""
GRAVITY = 9.81
"""[m/s^2], for the static wheel load (m1 + m2) g."""
CONTACT_RATIO = 1.0 / 3.0
"""Wheel-load RMS over static load at which the tyre stays on the road for three standard deviations."""


@dataclass(frozen=True)
class Candidate:
    """The best fit for one noise convention: parameters, exact RMS and relative errors against the paper."""

    convention: str
    parameters: Dict[str, float]
    rms: IndexRMS
    errors: Dict[str, float]
    distance: float
    label: str = "best fit"

    @property
    def worst_error(self) -> float:
        return max(abs(e) for e in self.errors.values())

    @property
    def lift_off_ratio(self) -> float:
        """RMS of the wheel's dynamic load over the static wheel load (m1 + m2) g."""
        return self.rms.wheel_dynamic_load / ((self.parameters["m1"] + self.parameters["m2"]) * GRAVITY)

    @property
    def lift_off_probability(self) -> float:
        """Fraction of time the tyre would lift off, for a Gaussian wheel load: Phi(-1 / ratio)."""
        return float(norm.cdf(-1.0 / self.lift_off_ratio))

    @property
    def on_bounds(self) -> List[str]:
        """The parameters at (within 0.1 % of) a bound of their search range."""
        return [n for n, v in self.parameters.items() if min(abs(v / b - 1.0) for b in BOUNDS[n]) < 1e-3]

    @property
    def name(self) -> str:
        return f"{self.label}, {self.convention} noise"

    def column(self, name: str = "matched") -> ModelColumn:
        p = self.parameters
        baseline = DEFAULTS.baseline.with_(m1=p["m1"], m2=p["m2"], k1=p["k1"], kt=p["kt"], c=p["c"])
        return ModelColumn(name, baseline, RandomRoad("C", speed=p["speed"], convention=self.convention,
                                                      seed=DEFAULTS.road.seed))


@dataclass(frozen=True)
class ParameterMatch:
    """The study's result: our defaults' errors, the candidate per convention and the chosen column."""

    defaults_rms: Dict[str, IndexRMS]
    candidates: List[Candidate]
    chosen: Candidate
    family: List[Candidate]
    """The other sets that match within :data:`MATCH_TOLERANCE` (the verdicts are judged over them too)."""

    @property
    def column(self) -> ModelColumn:
        return self.chosen.column()

    @property
    def matched(self) -> bool:
        return self.chosen.worst_error <= MATCH_TOLERANCE


NAMES = tuple(BOUNDS)


def _traditional_rms(parameters: Dict[str, float], convention: str) -> IndexRMS:
    p = parameters
    s = Suspension(m1=p["m1"], m2=p["m2"], k1=p["k1"], kt=p["kt"], c=p["c"]).traditional()
    return lyapunov_rms(s, RandomRoad("C", speed=p["speed"], convention=convention))


TARGET = np.log([getattr(PAPER_TABLE_4["traditional"], n) for n in INDICES])
LOG_START = np.log([START[n] for n in NAMES])
LOG_BOUNDS = (np.log([BOUNDS[n][0] for n in NAMES]), np.log([BOUNDS[n][1] for n in NAMES]))


def _log_errors(x: np.ndarray, convention: str) -> np.ndarray:
    rms = _traditional_rms(dict(zip(NAMES, np.exp(x))), convention)
    return np.log([getattr(rms, n) for n in INDICES]) - TARGET


def _candidate(x: np.ndarray, convention: str, label: str) -> Candidate:
    parameters = {n: float(v) for n, v in zip(NAMES, np.exp(x))}
    rms = _traditional_rms(parameters, convention)
    errors = {n: getattr(rms, n) / getattr(PAPER_TABLE_4["traditional"], n) - 1.0 for n in INDICES}
    return Candidate(convention, parameters, rms, errors, float(np.linalg.norm(x - LOG_START)), label)


def _fit(convention: str) -> Candidate:
    x = least_squares(lambda x: np.concatenate([_log_errors(x, convention), PULL * (x - LOG_START)]), LOG_START,
                      bounds=LOG_BOUNDS).x
    return _candidate(x, convention, "best fit")


def _least_lift_off(start: Candidate) -> Candidate:
    """The matching set (every error within 0.99 x :data:`MATCH_TOLERANCE`) with the least lift-off ratio."""
    limit = 0.99 * np.log1p(MATCH_TOLERANCE)
    convention = start.convention

    def log_ratio(x: np.ndarray) -> float:
        p = dict(zip(NAMES, np.exp(x)))
        return float(np.log(_traditional_rms(p, convention).wheel_dynamic_load / ((p["m1"] + p["m2"]) * GRAVITY)))

    constraints = [{"type": "ineq", "fun": lambda x: limit - _log_errors(x, convention)},
                   {"type": "ineq", "fun": lambda x: limit + _log_errors(x, convention)}]
    x0 = np.log([start.parameters[n] for n in NAMES])
    x = minimize(log_ratio, x0, bounds=list(zip(*LOG_BOUNDS)), constraints=constraints, method="SLSQP").x
    return _candidate(x, convention, "least tyre lift-off")


def match_parameters() -> ParameterMatch:
    """Run the search for both noise conventions and choose the column (see the module docstring)."""
    defaults = {c: lyapunov_rms(DEFAULTS.traditional, RandomRoad("C", speed=DEFAULTS.road.speed, convention=c))
                for c in CONVENTIONS}
    candidates = [_fit(c) for c in CONVENTIONS]
    chosen = min(candidates, key=lambda c: (max(c.worst_error, MATCH_TOLERANCE), c.distance))
    lift = [c for c in (_least_lift_off(c) for c in candidates) if c.worst_error <= MATCH_TOLERANCE]
    others = [c for c in candidates if c is not chosen] + ([min(lift, key=lambda c: c.lift_off_ratio)] if lift else [])
    family = [c for c in others if c.worst_error <= MATCH_TOLERANCE]
    return ParameterMatch(defaults, candidates, chosen, family)
