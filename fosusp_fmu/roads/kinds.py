"""The road kinds: ISO 8608 random road, harmonic road, measured profile, and their samples on a grid.

The random road is the exactly sampled Ornstein-Uhlenbeck process of :mod:`fosusp_fmu.roads.iso8608_ou` (the model,
the conventions and the sampling are described there and in docs/model.md; the road FMU packs that same module).  Its
one-sided PSD in temporal frequency f [Hz] is ``G(f) = 2 q g^2 / (a^2 + (2 pi f)^2) = 2 q Gq n0^2 u /
(f0^2 + f^2)``, while ISO 8608 at speed u reads ``G_iso(f) = Gd(f/u)/u = Gq n0^2 u / f^2``: the
``"unit"`` convention (q = 1) is twice ISO 8608 above f0, ``"iso"`` (q = 1/2) equals it.  For the same
seed the ``"unit"`` path is exactly sqrt(2) times the ``"iso"`` path.

The reference paper does not say which intensity it used; ``"unit"`` is the usual choice in the suspension
literature.

Refusals name the class or method the user called (``RandomRoad: speed = -1 is not allowed; ...``).  The
modules the road FMU packs import nothing from the package and word their refusals without it; the classes
here add it (:func:`named_refusals`).
"""
from __future__ import annotations

import math
import numbers
from abc import ABC, abstractmethod
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Optional

import numpy as np

from .iso8608_ou import (CONVENTIONS, CUTOFF_SPATIAL_FREQUENCY, N0, ROAD_CLASSES, STARTS, ISO8608Process,
                         check_speed, iso8608_gq)
from .road_profile import profile_duration, profile_elevation, read_profile_csv

__all__ = ["CONVENTIONS", "CUTOFF_SPATIAL_FREQUENCY", "N0", "ROAD_CLASSES", "STARTS", "iso8608_gq",
           "RoadSamples", "Road", "RandomRoad", "HarmonicRoad", "MeasuredRoad", "check_random_road",
           "named_refusals"]


@contextmanager
def named_refusals(caller: str, given: str = "") -> Iterator[None]:
    """A ValueError raised inside, re-raised starting with ``caller`` (the public class or method the user
    called) and ending with ``given`` (the value given, where the message does not quote it): for the packed
    modules (:mod:`.iso8608_ou`, :mod:`.road_profile`), which cannot take them."""
    try:
        yield
    except ValueError as exc:
        raise ValueError(f"{caller}: {exc}" + (f"; got {given}" if given else "")) from None


def _times(t) -> str:
    """Sample times as a refusal quotes them (a long array shortened)."""
    return f"t = {np.array2string(np.asarray(t, dtype=float), threshold=6)} s"


@dataclass(frozen=True)
class RoadSamples:
    """Road values on a uniform grid of step h: at the grid points t_k = k h and at the midpoints t_k + h/2.

    ``midpoint[k]`` is x0(t_k + h/2), the value to hold over the step [t_k, t_k + h] (holding the
    midpoint value removes the half-step lag that holding x0(t_k) would give).

    Lengths: a record of n steps has n + 1 grid points, so ``len(time) == len(value) == n + 1`` and
    ``len(midpoint) == n`` (no value is held after the last point); ``time[k] = k h`` from 0.
    :meth:`FmuSession.run <fosusp_fmu.fmi.session.FmuSession.run>` refuses other lengths.
    """

    time: np.ndarray
    value: np.ndarray
    midpoint: np.ndarray

    @property
    def step(self) -> float:
        """The grid step h [s]."""
        return float(self.time[1] - self.time[0])


class Road(ABC):
    """A road input x0(t); subclasses define ``sample(t)`` for increasing times t >= 0."""

    @abstractmethod
    def sample(self, t) -> np.ndarray:
        """x0 [m] at the increasing times t [s]."""

    def sample_steps(self, step: float, duration: float, *, caller: Optional[str] = None) -> RoadSamples:
        """One path on the grid of step/2 from 0 to ``duration``, split into grid points and step midpoints.

        This is :meth:`sample_grid` with spacing step/2, so grid values and midpoint values belong to the
        same path (the exact OU bridge is not needed: the half grid is itself sampled exactly).  Refusals
        name ``caller`` (default: this method, e.g. ``RandomRoad.sample_steps``).
        """
        caller = caller or f"{type(self).__name__}.sample_steps"
        if not all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in (step, duration)) or not (
                math.isfinite(step) and step > 0.0 and math.isfinite(duration) and duration >= step):
            raise ValueError(f"{caller}: step = {step!r} s and duration = {duration!r} s are not allowed; need "
                             f"0 < step <= duration, both finite")
        n = int(round(duration / step))
        if not math.isclose(n * step, duration, rel_tol=1e-9):
            raise ValueError(f"{caller}: duration = {duration!r} s is not allowed; it must be an integer number of "
                             f"steps of {step!r} s")
        x = self.sample_grid(0.5 * step, 2 * n + 1)
        return RoadSamples(time=step * np.arange(n + 1), value=x[0::2], midpoint=x[1::2])

    def sample_grid(self, spacing: float, count: int) -> np.ndarray:
        """x0 at t_j = j ``spacing`` for j = 0 .. count - 1."""
        return self.sample(spacing * np.arange(count))


@dataclass(frozen=True)
class RandomRoad(ISO8608Process, Road):
    """ISO 8608 random road of class ``road_class`` at ``speed`` [m/s] as an exactly sampled OU process.

    ``convention`` is ``"unit"`` (q = 1, default, PSD twice ISO 8608) or ``"iso"`` (q = 1/2, PSD equal
    to ISO 8608); ``start`` is ``"zero"`` (default: x0(0) = 0, as the car starts at rest) or
    ``"stationary"`` (x0(0) drawn from N(0, var)); paths are reproducible from ``seed`` (see
    :class:`fosusp_fmu.roads.iso8608_ou.ISO8608Process`, which gives the model's parameters and :meth:`sample`).
    On a uniform grid (:meth:`sample_grid`, hence :meth:`sample_steps`) the path is the
    :class:`fosusp_fmu.roads.iso8608_ou.GridStream` the road FMU draws: for a seed and a step, the same numbers as the
    FMU's, and the first values of a longer run equal a shorter run's.

    One seed, one path of white noise: the road's amplitude is proportional to the square root of the
    class's roughness (it is homogeneous in it), so with the same seed a class-D path is exactly twice the
    class-C one (each class up is a factor 2), and every index of a linear suspension doubles with it.
    Comparing classes on one seed therefore shows nothing a factor would not; draw independent roads with
    different seeds (``RandomRoad("C", seed=1)`` and ``RandomRoad("D", seed=2)``).
    """

    def __post_init__(self) -> None:
        with named_refusals(type(self).__name__):
            super().__post_init__()

    def sample(self, t) -> np.ndarray:
        """Exact values x0(t) [m] at increasing times t >= 0 (see :meth:`ISO8608Process.sample`)."""
        with named_refusals(f"{type(self).__name__}.sample", _times(t)):
            return super().sample(t)

    def grid(self, spacing: float):
        """A stream of x0(j spacing), j = 0, 1, 2, ... (see :meth:`ISO8608Process.grid`)."""
        with named_refusals(f"{type(self).__name__}.grid"):
            return super().grid(spacing)

    def psd(self, f) -> np.ndarray:
        """One-sided PSD [m^2/Hz] of the road model at f [Hz]: 2 q g^2 / (a^2 + (2 pi f)^2)."""
        w = 2.0 * math.pi * np.asarray(f, dtype=float)
        return 2.0 * self.intensity * self.noise_gain ** 2 / (self.decay_rate ** 2 + w ** 2)

    def two_sided_psd(self, f) -> np.ndarray:
        """Two-sided PSD [m^2/Hz] at f [Hz] (half the one-sided value; integrates to the variance over R)."""
        return 0.5 * self.psd(f)

    def iso_psd(self, f) -> np.ndarray:
        """ISO 8608 one-sided PSD at speed u in temporal frequency [m^2/Hz]: Gq n0^2 u / f^2."""
        return self.gq * N0 ** 2 * self.speed / np.asarray(f, dtype=float) ** 2

    def sample_grid(self, spacing: float, count: int) -> np.ndarray:
        """x0 at t_j = j ``spacing``, j = 0 .. count - 1: the first ``count`` values of the grid stream."""
        with named_refusals(f"{type(self).__name__}.sample_grid"):
            return self.grid(spacing).take(count)


def check_random_road(road: object, caller: str) -> RandomRoad:
    """``road``, or a TypeError from ``caller`` (the public function the user called) when it is not a
    :class:`RandomRoad`: exact random-road values need the road's spectrum."""
    if not isinstance(road, RandomRoad):
        raise TypeError(f"{caller}: the road must be a RandomRoad (the ISO 8608 random road, whose spectrum the "
                        f"exact values use), not {type(road).__name__}")
    return road


@dataclass(frozen=True)
class HarmonicRoad(Road):
    """Harmonic road x0 = amplitude cos(2 pi frequency t), amplitude [m], frequency [Hz] > 0."""

    amplitude: float
    frequency: float

    def __post_init__(self) -> None:
        for name, unit in (("amplitude", "m"), ("frequency", "Hz")):
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, numbers.Real) and math.isfinite(value) and value > 0):
                raise ValueError(f"HarmonicRoad: {name} = {value!r} is not allowed; it must be a finite number > 0 "
                                 f"[{unit}]")

    def sample(self, t) -> np.ndarray:
        """x0(t) [m]."""
        return self.amplitude * np.cos(2.0 * math.pi * self.frequency * np.asarray(t, dtype=float))


@dataclass(frozen=True)
class MeasuredRoad(Road):
    """A measured elevation profile driven at constant ``speed``: x0(t) = elevation at distance d0 + u t.

    Between profile points the elevation is interpolated linearly; the vehicle starts at the first point
    d0.  Elevations are used as given (subtract the first one to start the car at rest on the road).
    """

    distance: np.ndarray
    elevation: np.ndarray
    speed: float

    def __post_init__(self) -> None:
        with named_refusals("MeasuredRoad"):
            check_speed(self.speed)

    @classmethod
    def from_csv(cls, path: str | Path, speed: float) -> "MeasuredRoad":
        """Read a profile from a CSV file and check it (format: :func:`fosusp_fmu.roads.road_profile.read_profile_csv`).

        One ``distance,elevation`` point per line in metres, distance strictly increasing, an optional
        header line; anything else raises ValueError naming the file, the line number and what is allowed.
        """
        with named_refusals("MeasuredRoad.from_csv"):
            speed = check_speed(speed)
            distance, elevation = read_profile_csv(path)
        return cls(distance=distance, elevation=elevation, speed=speed)

    @property
    def duration(self) -> float:
        """Time [s] to drive the whole profile."""
        return profile_duration(self.distance, self.speed)

    def sample(self, t) -> np.ndarray:
        """x0(t) [m] for 0 <= t <= duration, by linear interpolation in distance."""
        with named_refusals("MeasuredRoad.sample", _times(t)):
            return profile_elevation(self.distance, self.elevation, self.speed, t)
