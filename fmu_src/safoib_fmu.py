"""FMI 2.0 co-simulation glue for the SA-FOIB quarter car (pythonfmu slave class).

Only FMI plumbing lives here: variable declarations with units, the model description extras that
pythonfmu does not write (unit definitions, output dependencies, initial unknowns), the FMI state
machine checks, validation messages, and the FMU state with its serialisation.  The physics is in
``safoib_core`` (packed into the FMU's resources beside this file) and is tested without FMI.

The state machine and the argument checks are the native glue's (``fmu_src/native/fmi2_native.c``), with
its messages; the modes, phases and log categories come from one table (``fmi2_glue_table``).  What
pythonfmu 0.7.0's C++ wrapper allows decides the status: a refused ``do_step`` returns False (fmi2Discard,
the instance stays usable); every other refusal is logged here (fmi2Error, category logStatusError) and then
raised, which the wrapper answers with fmi2Fatal (no Python method can make it return fmi2Error; the
wrapper then frees the Python instance, so this glue never reaches the error mode).
"""
from __future__ import annotations

import ctypes
import math
import operator
from typing import Any, Dict, Optional
from xml.etree.ElementTree import Element, SubElement

from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from fmi_description import add_units, escape_log, log_refusal
from fmi2_glue_table import (ACCEPTED, INITIALISATION, INSTANTIATED, LOG_CATEGORIES, MODE_NAMES, PHASE_INITIALISED,
                             PHASE_NOT_INITIALISED, PHASE_TERMINATED, STATUS_CATEGORIES, STEPPING, TERMINATED)
from safoib_core.parameters import NAMES, PARAMETERS, ParameterError, SuspensionParameters
from safoib_core.kernel import VERSION
from safoib_core.quarter_car import (OUTPUTS, DivergenceError, InputError, QuarterCar, StateError, input_refusal,
                                     restore_state, save_state)

# SI base-unit exponents of every unit used above
UNITS = {
    "m": {"m": 1}, "kg": {"kg": 1}, "s": {"s": 1}, "N": {"kg": 1, "m": 1, "s": -2},
    "N/m": {"kg": 1, "s": -2}, "N.s/m": {"kg": 1, "s": -1}, "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2}, "1": {},
}

#: the modes in which each group of functions is accepted (the native glue's table)
GETTER_MODES, SETTER_MODES = frozenset(ACCEPTED["GETTERS"]), frozenset(ACCEPTED["SETTERS"])
BEFORE_INITIALISATION, INITIALISATION_ONLY, STEPPING_ONLY = (
    frozenset(ACCEPTED[group]) for group in ("BEFORE_INITIALISATION", "INITIALISATION_ONLY", "STEPPING_ONLY"))


class Refused(RuntimeError):
    """A call refused by the glue; its message is already logged (pythonfmu turns it into fmi2Fatal)."""


def number(value) -> str:
    """A value as the native glue's messages print it (C's %.17g)."""
    return "%.17g" % value


class SAFOIBSuspension(Fmi2Slave):
    """Semi-active fractional-order inerter-based quarter-car suspension with AVS control."""

    author = "fosusp developers"
    description = ("SA-FOIB quarter car: two masses, tyre spring, suspension spring and damper and a "
                   "fractional-order inerter (Caputo order 1 < mu <= 2) whose inertance switches between "
                   "lambda_max m1 and lambda_min m1 under acceleration-velocity switch control")
    version = VERSION
    license = "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=1e-3)
    log_categories = dict(LOG_CATEGORIES)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._values: Dict[str, Any] = {spec.name: spec.default for spec in PARAMETERS}
        self._x0 = 0.0
        self._start_time = 0.0
        self._mode = INSTANTIATED
        self._car: Optional[QuarterCar] = None
        self._cache: Optional[list] = None

        for spec in PARAMETERS:
            kind = Integer if spec.integer else Real
            self.register_variable(kind(
                spec.name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=spec.description + f"; allowed: {spec.allowed()}",
                getter=(lambda n=spec.name: self._values[n])))
        self.register_variable(Real(
            "x0", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
            description="road displacement under the tyre", getter=lambda: self._x0))
        for i, spec in enumerate(OUTPUTS):
            self.register_variable((Integer if spec.integer else Real)(
                spec.name, causality=Fmi2Causality.output,
                variability=Fmi2Variability.discrete if spec.discrete else Fmi2Variability.continuous,
                description=spec.description, getter=(lambda i=i: self._outputs()[i])))
        # batched getters: value reference -> position in the model's output tuple
        references = {var.name: vr for vr, var in self.vars.items()}
        self._real_outputs = {references[o.name]: i for i, o in enumerate(OUTPUTS) if not o.integer}
        self._integer_outputs = {references[o.name]: i for i, o in enumerate(OUTPUTS) if o.integer}
        self._parameter_references = {references[spec.name]: spec for spec in PARAMETERS}
        # requested references -> how to pick them (see _picker), per type
        self._real_pickers: Dict[tuple, Any] = {}
        self._integer_pickers: Dict[tuple, Any] = {}
        self._x0_reference = references["x0"]

    # --- logging -----------------------------------------------------------------------------------
    def _error(self, message: str) -> None:
        """Log why a call ends in fmi2Error or fmi2Fatal (an error)."""
        log_refusal(self, message)

    def _discard(self, message: str) -> None:
        """Log why a call returns fmi2Discard (the instance stays usable)."""
        log_refusal(self, message, discard=True)

    def _debug(self, message: str) -> None:
        """A debug message (fmi2OK, category logAll), as the native glue logs its transitions."""
        self.log(escape_log(f"[{self.instance_name}] {message}"), Fmi2Status.ok, STATUS_CATEGORIES[0])

    def _refuse(self, message: str):
        """Log the refusal with its category, then raise (pythonfmu 0.7.0 answers with fmi2Fatal)."""
        self._error(message)
        raise Refused(message)

    def _require(self, modes, function: str) -> None:
        """Refuse ``function`` outside ``modes`` (the FMI 2.0 co-simulation state machine)."""
        if self._mode not in modes:
            self._refuse(f"{function} is not allowed in the state {MODE_NAMES[self._mode]} "
                         f"(FMI 2.0 co-simulation state machine)")

    def _check_reference(self, function: str, vr, kind, type_name: str):
        """The variable of ``vr`` if it has the type ``kind`` (Real, Integer; None: no variable has it)."""
        var = self.vars.get(vr)
        if var is None:
            self._refuse(f"{function}: value reference {vr} is not a variable of this FMU "
                         f"(valid: 0..{len(self.vars) - 1}, see modelDescription.xml)")
        if kind is None or not isinstance(var, kind):
            self._refuse(f"{function}: value reference {vr} ({var.name}) is "
                         f"{'a Real' if isinstance(var, Real) else 'an Integer'}, not {type_name}")
        return var

    # --- variables ---------------------------------------------------------------------------------
    def _set_values(self, function: str, vrs, values, kind, type_name: str) -> None:
        """Parameters and the input: every reference and value checked before any is stored."""
        self._require(SETTER_MODES, function)
        for vr in vrs:
            self._check_reference(function, vr, kind, type_name)
        for vr, value in zip(vrs, values):
            spec = self._parameter_references.get(vr)
            if spec is not None:
                if self._mode == STEPPING:
                    self._refuse(f"{function}: parameter {spec.name} is fixed; it cannot be set after "
                                 f"initialisation (attempted value {number(value)})")
                try:
                    spec.check(value)
                except ParameterError as exc:
                    self._refuse(f"parameter refused: {exc}")
            elif vr == self._x0_reference:
                if not math.isfinite(value):   # refused where it enters (so every saved state restores)
                    self._refuse(f"fmi2SetReal refused: {input_refusal(value)}")
            else:
                self._refuse(f"{function}: {self.vars[vr].name} is an output; only parameters and the input x0 "
                             f"can be set")
        for vr, value in zip(vrs, values):
            spec = self._parameter_references.get(vr)
            if spec is not None:
                self._values[spec.name] = value
            else:
                self._x0 = float(value)
        if vrs:
            self._cache = None

    def set_real(self, vrs, values):
        if len(vrs) == 1 and vrs[0] == self._x0_reference and self._mode == STEPPING \
                and math.isfinite(values[0]):   # the road input alone: the host loop's every step
            self._x0 = values[0]
            self._cache = None
        else:
            self._set_values("fmi2SetReal", vrs, values, Real, "a Real")

    def set_integer(self, vrs, values):
        self._set_values("fmi2SetInteger", vrs, values, Integer, "an Integer")

    def set_boolean(self, vrs, values):
        self._set_values("fmi2SetBoolean", vrs, values, None, "a Boolean")

    def set_string(self, vrs, values):
        self._set_values("fmi2SetString", vrs, values, None, "a String")

    def get_real(self, vrs):
        """All requested Reals in one call: outputs come from one evaluation of the model's output list."""
        if self._mode not in GETTER_MODES:
            self._require(GETTER_MODES, "fmi2GetReal")
        pick = self._real_pickers.get(tuple(vrs))
        if pick is None:
            pick = self._picker("fmi2GetReal", vrs, self._real_outputs, self._real_pickers, Real, "a Real")
        return pick()

    def get_integer(self, vrs):
        if self._mode not in GETTER_MODES:
            self._require(GETTER_MODES, "fmi2GetInteger")
        pick = self._integer_pickers.get(tuple(vrs))
        if pick is None:
            pick = self._picker("fmi2GetInteger", vrs, self._integer_outputs, self._integer_pickers, Integer,
                                "an Integer")
        return pick()

    def get_boolean(self, vrs):
        self._require(GETTER_MODES, "fmi2GetBoolean")
        for vr in vrs:
            self._check_reference("fmi2GetBoolean", vr, None, "a Boolean")
        return []

    def get_string(self, vrs):
        self._require(GETTER_MODES, "fmi2GetString")
        for vr in vrs:
            self._check_reference("fmi2GetString", vr, None, "a String")
        return []

    def _picker(self, function: str, vrs, index, cache, kind, type_name: str):
        """A function giving the values of ``vrs`` (a host asks for the same references at every step: cached
        in ``cache`` per request, once every reference is checked).  Outputs come from the model's output
        list, computed only when an output is asked for; parameters and the input from the values set."""
        vrs = tuple(vrs)
        for vr in vrs:
            self._check_reference(function, vr, kind, type_name)
        outputs = self._outputs
        if all(vr in index for vr in vrs):
            positions = [index[vr] for vr in vrs]
            if not positions:   # a call with no references (nvr = 0)
                pick = lambda: []  # noqa: E731
            elif len(positions) == 1:
                position = positions[0]
                pick = lambda: [outputs(function)[position]]  # noqa: E731
            else:
                getter = operator.itemgetter(*positions)
                pick = lambda: list(getter(outputs(function)))  # noqa: E731
        else:   # parameters and the input as pythonfmu's wrapper reads them (an int for an Integer)
            variables, convert = self.vars, int if kind is Integer else float
            pick = lambda: [outputs(function)[index[vr]] if vr in index  # noqa: E731
                            else convert(variables[vr].getter()) for vr in vrs]
        if len(cache) >= 64:
            cache.clear()
        cache[vrs] = pick
        return pick

    def _outputs(self, function: str = "fmi2GetReal") -> list:
        """The outputs of the present state and input; before initialisation those of the model at rest with
        the parameters as set so far, refused (never those of other parameters) while they are not a valid set."""
        if self._cache is None:
            car = self._car
            if car is None:
                try:
                    car = QuarterCar(SuspensionParameters(**self._values), start_time=self._start_time)
                except ParameterError as exc:
                    self._refuse(f"{function}: the outputs cannot be computed from the parameters set so far: {exc}")
            self._cache = car.output_values(self._x0)
        return self._cache

    # --- FMI state machine -------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: Optional[float], tolerance: Optional[float]):
        self._require(BEFORE_INITIALISATION, "fmi2SetupExperiment")
        if not math.isfinite(start_time):
            self._refuse(f"fmi2SetupExperiment: startTime = {start_time:g} is not a finite number")
        if stop_time is not None and not stop_time >= start_time:
            self._refuse(f"fmi2SetupExperiment: stopTime = {number(stop_time)} is before startTime = "
                         f"{number(start_time)}")
        self._start_time = float(start_time)
        self._cache = None

    def enter_initialization_mode(self):
        self._require(BEFORE_INITIALISATION, "fmi2EnterInitializationMode")
        self._mode = INITIALISATION

    def exit_initialization_mode(self):
        self._require(INITIALISATION_ONLY, "fmi2ExitInitializationMode")
        try:
            params = SuspensionParameters(**self._values)
        except ParameterError as exc:
            self._refuse(f"parameter refused: {exc}")
        try:
            self._car = QuarterCar(params, start_time=self._start_time)
        except Exception as exc:  # a set the ranges allow but the numerics cannot build: say which
            self._refuse(f"parameter refused: the model could not be built from {self._values}: {exc}")
        self._mode = STEPPING
        self._cache = None
        self._debug(f"fmi2ExitInitializationMode: initialised at start time {number(self._start_time)} s")

    def terminate(self):
        self._require(STEPPING_ONLY, "fmi2Terminate")
        self._mode = TERMINATED
        self._debug(f"fmi2Terminate: terminated at {number(self._car.time)} s")

    def do_step(self, current_time: float, step_size: float) -> bool:
        car = self._car
        if self._mode not in STEPPING_ONLY:   # fmi2Discard: the only refusal pythonfmu returns without ending the instance
            self._discard(f"fmi2DoStep is not allowed in the state {MODE_NAMES[self._mode]} "
                          f"(FMI 2.0 co-simulation state machine)")
            return False
        try:
            car.align_time(current_time)
            car.advance(self._x0, step_size)
        except InputError as exc:
            self._discard(f"fmi2DoStep refused (the state is kept): {exc}")
            return False
        except DivergenceError as exc:
            self._discard(f"fmi2DoStep refused (the state is kept): {exc}")
            return False
        self._cache = None
        return True

    # --- FMU state ---------------------------------------------------------------------------------
    def _get_fmu_state(self) -> bytes:
        """The state in the model core's serialised format (the native FMU reads and writes the same)."""
        phase = (PHASE_NOT_INITIALISED if self._car is None else
                 PHASE_TERMINATED if self._mode == TERMINATED else PHASE_INITIALISED)
        values = (ctypes.c_double * len(NAMES))(*(float(self._values[name]) for name in NAMES))
        return save_state(values, self._car, self._x0, self._start_time, phase)

    def _set_fmu_state(self, state: bytes):
        try:
            parameters, car, x0, start_time, phase, _ = restore_state(state)
            if phase not in (PHASE_NOT_INITIALISED, PHASE_INITIALISED, PHASE_TERMINATED) \
                    or (car is None) != (phase == PHASE_NOT_INITIALISED):
                raise StateError(f"its phase {phase} does not fit its content")
        except (StateError, MemoryError, TypeError) as exc:
            self._refuse(f"FMU state refused: {exc}")
        self._values = parameters
        self._car, self._x0, self._start_time, self._cache = car, x0, start_time, None
        if phase == PHASE_INITIALISED:
            self._mode = STEPPING
        elif phase == PHASE_TERMINATED:
            self._mode = TERMINATED
        elif self._mode != INITIALISATION:
            self._mode = INSTANTIATED

    @staticmethod
    def _fmu_state_to_bytes(state: bytes) -> bytes:
        return state

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> bytes:
        return bytes(state)

    # --- model description -------------------------------------------------------------------------
    def to_xml(self, model_options: Dict[str, str] = dict()) -> Element:
        """pythonfmu's description plus units, unit definitions, output dependencies and initial unknowns."""
        mode, self._mode = self._mode, INITIALISATION   # pythonfmu reads the start values through the getters
        try:
            root = super().to_xml(model_options)
        finally:
            self._mode = mode
        root.set("numberOfEventIndicators", "0")
        units = {spec.name: spec.unit for spec in PARAMETERS}
        units["x0"] = "m"
        units.update({spec.name: spec.unit for spec in OUTPUTS if spec.unit})
        index = add_units(root, units, UNITS)

        structure = root.find("ModelStructure")
        for child in list(structure):
            structure.remove(child)
        outputs = SubElement(structure, "Outputs")
        initial = SubElement(structure, "InitialUnknowns")
        inputs = str(index["x0"])
        for spec in OUTPUTS:
            SubElement(outputs, "Unknown", index=str(index[spec.name]), dependencies=inputs if spec.feedthrough else "")
        # at initialisation every output may depend on the input and on every parameter
        knowns = " ".join(str(index[spec.name]) for spec in PARAMETERS) + " " + inputs
        for spec in OUTPUTS:
            SubElement(initial, "Unknown", index=str(index[spec.name]), dependencies=knowns)
        return root
