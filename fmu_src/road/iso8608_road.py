"""FMI 2.0 co-simulation glue for the ISO 8608 random road (pythonfmu slave class ISO8608Road).

The road's sampling is ``iso8608_ou`` (the harness's module ``fosusp_fmu/iso8608_ou.py``, packed into
the FMU's resources beside this file by the build), so for the same seed and step the FMU gives the
very numbers of the harness's ``RandomRoad.sample_steps``.  Built with a measured profile (packed as
``resources/profile.csv``), the parameter ``road = "profile"`` drives that profile at ``speed``
instead, read and interpolated by the harness's ``road_profile`` (``MeasuredRoad``): the same numbers
as ``MeasuredRoad.sample_steps``.

Output timing.  The road is realised on the half grid j step/2 (j = 0, 1, 2, ...).  At a
communication point t_k = k step the FMU outputs

* ``x0`` = x0(t_k + step/2), the road at the midpoint of the step that starts at t_k: the value a
  master that reads outputs at t_k and holds them over [t_k, t_k + step] (any plain FMI master) should
  feed a model's road input with.  Holding the midpoint value keeps the input error second order in
  the step; holding x0(t_k) would lag the road by half a step;
* ``x0_point`` = x0(t_k), the road at the communication point itself, for recording or for a master
  that wants the point value at t_k.

This is exactly what the harness feeds the suspension (midpoint held over each step, point value set
when the outputs at t_k are read).  Because the midpoint needs the length of the next step before it
is taken, the step is a parameter, and every doStep must be exactly that long, with one exception: a
step that ends, within the clock tolerance, at the grid point the road is at already leaves the road
there.  A master that accumulates t += h and clips its last step to the stop time sends such a step
(about 1e-13 s after 10 s of 1 ms steps).  A profile ends: a step past its end is refused, and ``x0`` at
the last point, whose step would leave the profile, is NaN.
"""
from __future__ import annotations

import math
import os
from typing import Any, Dict, Optional, Union
from xml.etree.ElementTree import Element, SubElement

import numpy as np
from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

from fmi_description import add_units, escape_log, log_refusal
from iso8608_ou import CONVENTIONS, ROAD_CLASSES, STARTS, ISO8608Process, check_choice, check_speed
from road_profile import profile_duration, profile_elevation, read_profile_csv

CHUNK = 2048
"""Half-grid values drawn at a time (even, so a step's point and midpoint values share a chunk)."""

PROFILE_FILE = "profile.csv"
"""Name of a packed measured profile in the FMU's resources."""

ROADS = ("random", "profile")
"""Values of the parameter road."""

STEP_RTOL = 1e-9
"""Relative tolerance on the doStep size and current time (a master's clock rounds them in the last bits)."""

# name, FMI type, start value, unit, description (parameters, fixed: set before initialisation only)
PARAMETERS = [
    ("road", String, "random", None,
     "road model: random (the ISO 8608 process of the parameters below) or profile (the measured profile "
     "packed in this FMU's resources, driven at speed; road_class, seed, convention and start then unused)"),
    ("road_class", String, "C", None, f"ISO 8608 road class, one of {', '.join(ROAD_CLASSES)}"),
    ("speed", Real, 20.0, "m/s", "vehicle speed u > 0 [m/s]"),
    ("seed", Integer, 0, None, "seed of the realisation, an integer >= 0 (same seed, same road)"),
    ("convention", String, "unit", None,
     f"white-noise convention, one of {', '.join(CONVENTIONS)}: unit (q = 1, PSD twice ISO 8608 above "
     f"the cut-off f0 = 0.011 u) or iso (q = 1/2, PSD equal to ISO 8608 above f0)"),
    ("start", String, "zero", None, f"initial road state, one of {', '.join(STARTS)}: 0, or a draw from the "
                                    f"stationary law"),
    ("step", Real, 1e-3, "s", "communication step [s] the road is realised on; every doStep must be this long"),
]
OUTPUTS = [
    ("x0", "road elevation x0(t + step/2) [m] at the midpoint of the step starting at the current time t: "
           "the value to hold over that step"),
    ("x0_point", "road elevation x0(t) [m] at the current communication point t"),
]
UNITS = {"m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "s": {"s": 1}}


class _RandomSource:
    """x0 on the half grid of the ISO 8608 process, drawn in chunks as the steps need them."""

    def __init__(self, process: ISO8608Process, step: float):
        self._stream = process.grid(0.5 * step)
        self._chunk = np.zeros(0)          # half-grid values [first, first + len) of the current chunk
        self._first = 0
        self.end = math.inf               # the process has no end [s]

    def __call__(self, j: int) -> float:
        while j >= self._first + self._chunk.size:
            self._first = self._stream.count
            self._chunk = self._stream.take(CHUNK)
        return float(self._chunk[j - self._first])


class _ProfileSource:
    """x0 on the half grid of a measured profile driven at constant speed (NaN past its end)."""

    def __init__(self, path: str, speed: float, step: float):
        self._distance, self._elevation = read_profile_csv(path)
        self._speed, self._half_step = speed, 0.5 * step
        self.end = profile_duration(self._distance, speed)

    def __call__(self, j: int) -> float:
        t = self._half_step * j           # the harness's times, 0.5 step * j, to the bit
        if t > self.end * (1.0 + 1e-12):
            return math.nan
        return float(profile_elevation(self._distance, self._elevation, self._speed, [t])[0])


_Source = Union[_RandomSource, _ProfileSource]
"""x0 at half-grid index j (called with j), with ``end``, the time [s] the road ends."""


class ISO8608Road(Fmi2Slave):
    """ISO 8608 random road elevation under the tyre, for a quarter-car model's road input."""

    author = "fosusp developers"
    description = ("ISO 8608 random road (classes A-H) as an exactly sampled Ornstein-Uhlenbeck process at "
                   "constant speed, or a measured profile packed at build time; output x0 is the road at the "
                   "midpoint of the coming step")
    version = "0.3.0"
    license = "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=1e-3)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._values: Dict[str, Any] = {name: start for name, _, start, _, _ in PARAMETERS}
        self._initialized = False
        self._terminated = False
        self._start_time = 0.0
        self._k = 0                       # communication points passed since the start
        self._source: Optional[_Source] = None
        for name, kind, _, _, text in PARAMETERS:
            self.register_variable(kind(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, description=text,
                getter=(lambda n=name: self._values[n]), setter=(lambda v, n=name: self._set_parameter(n, v))))
        for index, (name, text) in enumerate(OUTPUTS):
            self.register_variable(Real(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous, description=text,
                getter=(lambda offset=1 - index: self._half_grid_value(2 * self._k + offset))))

    # --- logging and parameters ----------------------------------------------------------------------
    def _error(self, message: str) -> None:
        """Log why a call ends in fmi2Error or fmi2Fatal (an error)."""
        log_refusal(self, message)

    def _discard(self, message: str) -> None:
        """Log why a call returns fmi2Discard (a warning: the instance stays usable)."""
        log_refusal(self, message, discard=True)

    def _set_parameter(self, name: str, value) -> None:
        if self._initialized:
            self._error(f"parameter {name} is fixed; it cannot be set after initialisation "
                        f"(attempted value {value!r})")
            raise RuntimeError(f"set of fixed parameter {name} after initialisation")
        self._values[name] = value
        self._source = None

    def _build_source(self) -> _Source:
        """The road of the parameters (a random process or the packed profile); ValueError naming a refused value."""
        step = self._values["step"]
        if not (math.isfinite(step) and step > 0.0):
            raise ValueError(f"step = {step!r} is not allowed; the communication step must be a finite number "
                             f"> 0 [s]")
        check_choice("road", self._values["road"], ROADS)
        if self._values["road"] == "profile":
            path = os.path.join(self.resources or "", PROFILE_FILE)
            if not os.path.isfile(path):
                raise ValueError("road = 'profile' is not allowed: this FMU packs no measured profile (build it "
                                 "with build_scripts/build_road_fmu.py --profile CSV); allowed: 'random'")
            return _ProfileSource(path, check_speed(self._values["speed"]), step)
        values = {name: self._values[name] for name in ("road_class", "speed", "convention", "seed", "start")}
        return _RandomSource(ISO8608Process(**values), step)

    # --- the realisation -----------------------------------------------------------------------------
    def _half_grid_value(self, j: int) -> float:
        """x0(j step / 2) [m]; before initialisation from the parameters set so far (0 if they are refused)."""
        if self._source is None:
            try:
                self._source = self._build_source()
            except ValueError:
                return 0.0
        return self._source(j)

    # --- FMI state machine ---------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: Optional[float], tolerance: Optional[float]):
        self._start_time = float(start_time)

    def exit_initialization_mode(self):
        if self._initialized:
            self.log(escape_log(f"[{self.instance_name}] exitInitializationMode called again after initialisation; "
                             f"ignored"), Fmi2Status.warning)
            return
        try:
            self._source = self._build_source()   # the realisation starts afresh at the start time
        except ValueError as exc:
            self._error(f"parameter refused: {exc}")
            raise
        self._k = 0
        self._initialized = True

    def terminate(self):
        self._terminated = True

    def do_step(self, current_time: float, step_size: float) -> bool:
        if not self._initialized:
            self._discard("doStep called before initialisation finished (call exitInitializationMode first)")
            return False
        if self._terminated:
            self._discard("doStep called after fmi2Terminate (only fmi2Reset or fmi2FreeInstance may follow)")
            return False
        step = self._values["step"]
        now = self._start_time + self._k * step
        clock = STEP_RTOL * max(step, abs(now))
        if step_size > 0.0 and abs(current_time - now) <= clock and abs(current_time + step_size - now) <= clock:
            return True   # the master's clock catching up with the grid point the road is at
        if not abs(step_size - step) <= STEP_RTOL * step:  # NaN-safe
            self._discard(f"doStep with communication step {step_size!r} s, but the road is realised on "
                          f"step = {step!r} s (set the parameter step to the master's communication step)")
            return False
        if not abs(current_time - now) <= clock:
            self._discard(f"doStep at current time {current_time!r} s, but the road is at {now!r} s")
            return False
        end = self._source.end
        if (self._k + 1) * step > end * (1.0 + STEP_RTOL):
            self._discard(f"doStep from {current_time!r} s by {step_size!r} s leaves the measured profile, which "
                          f"ends at {end!r} s (its length over the speed)")
            return False
        self._k += 1
        return True

    # --- model description ---------------------------------------------------------------------------
    def to_xml(self, model_options: Dict[str, str] = dict()) -> Element:
        """pythonfmu's description plus units and the initial unknowns (the outputs depend on every parameter)."""
        root = super().to_xml(model_options)
        root.set("numberOfEventIndicators", "0")
        units = {name: unit for name, _, _, unit, _ in PARAMETERS}
        units.update({name: "m" for name, _ in OUTPUTS})
        index = add_units(root, units, UNITS)
        structure = root.find("ModelStructure")
        initial = SubElement(structure, "InitialUnknowns")
        knowns = " ".join(str(index[name]) for name, *_ in PARAMETERS)
        for name, _ in OUTPUTS:
            SubElement(initial, "Unknown", index=str(index[name]), dependencies=knowns)
        for unknown in structure.find("Outputs"):
            unknown.set("dependencies", "")
        return root
