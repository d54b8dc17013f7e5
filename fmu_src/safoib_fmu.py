"""FMI 2.0 co-simulation glue for the SA-FOIB quarter car (pythonfmu slave class).

Only FMI plumbing lives here: variable declarations with units, the model description extras that
pythonfmu does not write (unit definitions, output dependencies, initial unknowns), the FMI state
machine checks, validation messages, and the FMU state with its serialisation.  The physics is in
``safoib_core`` (packed into the FMU's resources beside this file) and is tested without FMI.
"""
from __future__ import annotations

import ctypes
import math
import operator
from collections import OrderedDict
from typing import Any, Dict, Optional
from xml.etree.ElementTree import Element, SubElement

from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from fmi_description import add_units, escape_log, log_refusal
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

#: the FMI phase a serialised state records (the model core keeps it for its packagings alike)
INSTANTIATED, INITIALIZED, TERMINATED = 0, 1, 2


class _VariableTable(OrderedDict):
    """pythonfmu's value-reference table (every get/set looks references up in it); an unknown reference
    is reported through the FMU's log before the KeyError that pythonfmu turns into fmi2Fatal."""

    def __init__(self, report):
        super().__init__()
        self._report = report

    def __missing__(self, vr):
        self._report(vr)
        raise KeyError(vr)


class SAFOIBSuspension(Fmi2Slave):
    """Semi-active fractional-order inerter-based quarter-car suspension with AVS control."""

    author = "fosusp developers"
    description = ("SA-FOIB quarter car: two masses, tyre spring, suspension spring and damper and a "
                   "fractional-order inerter (Caputo order 1 < mu <= 2) whose inertance switches between "
                   "lambda_max m1 and lambda_min m1 under acceleration-velocity switch control")
    version = VERSION
    license = "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=10.0, step_size=1e-3)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.vars = _VariableTable(self._unknown_reference)
        self._values: Dict[str, Any] = {spec.name: spec.default for spec in PARAMETERS}
        self._x0 = 0.0
        self._start_time = 0.0
        self._initialized = False
        self._terminated = False
        self._car: Optional[QuarterCar] = None
        self._cache: Optional[list] = None

        for spec in PARAMETERS:
            kind = Integer if spec.integer else Real
            self.register_variable(kind(
                spec.name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=spec.description + f"; allowed: {spec.allowed()}",
                getter=(lambda n=spec.name: self._values[n]),
                setter=(lambda v, n=spec.name: self._set_parameter(n, v))))
        self.register_variable(Real(
            "x0", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
            description="road displacement under the tyre", getter=lambda: self._x0, setter=self._set_input))
        for i, spec in enumerate(OUTPUTS):
            self.register_variable((Integer if spec.integer else Real)(
                spec.name, causality=Fmi2Causality.output,
                variability=Fmi2Variability.discrete if spec.discrete else Fmi2Variability.continuous,
                description=spec.description, getter=(lambda i=i: self._outputs()[i])))
        # batched getters: value reference -> position in the model's output tuple
        references = {var.name: vr for vr, var in self.vars.items()}
        self._real_outputs = {references[o.name]: i for i, o in enumerate(OUTPUTS) if not o.integer}
        self._integer_outputs = {references[o.name]: i for i, o in enumerate(OUTPUTS) if o.integer}
        # requested references -> how to pick them from the output list (see _picker), per type
        self._real_pickers: Dict[tuple, Any] = {}
        self._integer_pickers: Dict[tuple, Any] = {}
        self._x0_reference = references["x0"]

    # --- logging -----------------------------------------------------------------------------------
    def _error(self, message: str) -> None:
        """Log why a call ends in fmi2Error or fmi2Fatal (an error)."""
        log_refusal(self, message)

    def _discard(self, message: str) -> None:
        """Log why a call returns fmi2Discard (a warning: the instance stays usable)."""
        log_refusal(self, message, discard=True)

    def _unknown_reference(self, vr) -> None:
        self._error(f"value reference {vr} is not a variable of this FMU "
                    f"(valid: 0..{len(self.vars) - 1}, see modelDescription.xml)")

    # --- variables ---------------------------------------------------------------------------------
    def _set_parameter(self, name: str, value) -> None:
        if self._initialized:
            self._error(f"parameter {name} is fixed; it cannot be set after initialisation "
                        f"(attempted value {value!r})")
            raise RuntimeError(f"set of fixed parameter {name} after initialisation")
        self._values[name] = value
        self._cache = None

    def _set_input(self, value: float) -> None:
        """Take a road input; a non-finite one is refused where it enters (so every saved state restores)."""
        value = float(value)
        if not math.isfinite(value):
            message = input_refusal(value)
            self._error(f"fmi2SetReal refused: {message}")
            raise InputError(message)   # pythonfmu 0.7.0 reports it as fmi2Fatal
        self._x0 = value
        self._cache = None

    def set_real(self, vrs, values):
        """The road input alone (the host loop's every step) without the generic lookup."""
        if len(vrs) == 1 and vrs[0] == self._x0_reference:
            self._set_input(values[0])
        else:
            super().set_real(vrs, values)

    def get_real(self, vrs):
        """All requested Reals in one call: outputs come from one evaluation of the model's output list."""
        pick = self._real_pickers.get(tuple(vrs))
        if pick is None:
            pick = self._picker(vrs, self._real_outputs, self._real_pickers, super().get_real)
        return pick(self._cache if self._cache is not None else self._outputs())

    def get_integer(self, vrs):
        pick = self._integer_pickers.get(tuple(vrs))
        if pick is None:
            pick = self._picker(vrs, self._integer_outputs, self._integer_pickers, super().get_integer)
        return pick(self._cache if self._cache is not None else self._outputs())

    @staticmethod
    def _picker(vrs, index, cache, generic):
        """A function from the output list to the values of ``vrs`` (a host asks for the same references at
        every step: cached in ``cache`` per request).  References that are not outputs of this type (a parameter, the
        input, a wrong type, an unknown reference) go through pythonfmu's generic getter ``generic``."""
        vrs = tuple(vrs)
        if all(vr in index for vr in vrs):
            positions = [index[vr] for vr in vrs]
            if not positions:   # a call with no references (nvr = 0)
                pick = lambda values: []  # noqa: E731
            elif len(positions) == 1:
                position = positions[0]
                pick = lambda values: [values[position]]  # noqa: E731
            else:
                getter = operator.itemgetter(*positions)
                pick = lambda values: list(getter(values))  # noqa: E731
            if len(cache) >= 64:
                cache.clear()
            cache[vrs] = pick
            return pick
        return lambda values: [values[index[vr]] if vr in index else generic([vr])[0] for vr in vrs]

    def _outputs(self) -> list:
        if self._cache is None:
            car = self._car
            if car is None:  # before initialisation: the rest state of the parameters as set so far
                try:
                    car = QuarterCar(SuspensionParameters(**self._values))
                except ParameterError:
                    car = QuarterCar(SuspensionParameters())
            self._cache = car.output_values(self._x0)
        return self._cache

    # --- FMI state machine -------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: Optional[float], tolerance: Optional[float]):
        self._start_time = float(start_time)

    def exit_initialization_mode(self):
        if self._initialized:
            self.log(escape_log(f"[{self.instance_name}] exitInitializationMode called again after "
                             f"initialisation; ignored, the state is kept (FMI allows it only once, in "
                             f"initialisation mode)"), Fmi2Status.warning)
            return
        try:
            params = SuspensionParameters(**self._values)
        except ParameterError as exc:
            self._error(f"parameter refused: {exc}")
            raise
        try:
            self._car = QuarterCar(params, start_time=self._start_time)
        except Exception as exc:  # a set the ranges allow but the numerics cannot build: say which
            self._error(f"parameter refused: the model could not be built from {self._values}: {exc}")
            raise
        self._initialized = True
        self._cache = None

    def terminate(self):
        self._terminated = True

    def do_step(self, current_time: float, step_size: float) -> bool:
        car = self._car
        if car is None or self._terminated or not self._initialized:
            self._discard("doStep called before initialisation finished (call exitInitializationMode first)"
                          if car is None or not self._initialized else
                          "doStep called after fmi2Terminate (only fmi2Reset or fmi2FreeInstance may follow)")
            return False
        try:
            car.align_time(current_time)
            car.advance(self._x0, step_size)
        except InputError as exc:
            self._discard(str(exc))
            return False
        except DivergenceError as exc:
            self._discard(f"{exc}; the parameters {self._values} cannot be integrated from this state")
            return False
        self._cache = None
        return True

    # --- FMU state ---------------------------------------------------------------------------------
    def _get_fmu_state(self) -> bytes:
        """The state in the model core's serialised format (the native FMU reads and writes the same)."""
        phase = TERMINATED if self._terminated else INITIALIZED if self._initialized else INSTANTIATED
        values = (ctypes.c_double * len(NAMES))(*(float(self._values[name]) for name in NAMES))
        return save_state(values, self._car, self._x0, self._start_time, phase)

    def _set_fmu_state(self, state: bytes):
        try:
            parameters, car, x0, start_time, phase, _ = restore_state(state)
            if phase not in (INSTANTIATED, INITIALIZED, TERMINATED) or (car is None) != (phase == INSTANTIATED):
                raise StateError(f"its phase {phase} does not match its model ({'none' if car is None else 'present'})")
        except (StateError, MemoryError, TypeError) as exc:
            self._error(f"FMU state refused: {exc}")
            raise ValueError("invalid FMU state") from exc
        self._values = parameters
        self._car, self._x0, self._start_time, self._cache = car, x0, start_time, None
        self._initialized, self._terminated = phase != INSTANTIATED, phase == TERMINATED

    @staticmethod
    def _fmu_state_to_bytes(state: bytes) -> bytes:
        return state

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> bytes:
        return bytes(state)

    # --- model description -------------------------------------------------------------------------
    def to_xml(self, model_options: Dict[str, str] = dict()) -> Element:
        """pythonfmu's description plus units, unit definitions, output dependencies and initial unknowns."""
        root = super().to_xml(model_options)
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
