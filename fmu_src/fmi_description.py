"""Model-description and logging helpers for pythonfmu FMUs: units, variable indices, refusal messages.

pythonfmu 0.7.0 writes no units and no unit definitions; FMI tools use them to check connections and
to label results.  Packed into an FMU's resources beside its script (the road FMU's build does so).
"""
from __future__ import annotations

from typing import Dict, Mapping, Optional
from xml.etree.ElementTree import Element, SubElement

from pythonfmu.enums import Fmi2Status

from fmi2_glue_table import STATUS_CATEGORIES


def escape_log(message: str) -> str:
    """Escape a log message for hosts that treat it as a printf format (and '#' for FMI Library hosts)."""
    return message.replace("%", "%%").replace("#", "##")


def log_refusal(slave, message: str, discard: bool = False) -> bool:
    """Log why ``slave`` (a pythonfmu Fmi2Slave) refuses a call, prefixed with its instance name.

    A call that returns fmi2Discard leaves the instance usable: the message has the status fmi2Discard
    (category ``logStatusDiscard``).  One that ends in fmi2Error or fmi2Fatal is an error (fmi2Error,
    ``logStatusError``), as the native FMU logs them.  Returns False, what ``do_step`` returns to refuse a step
    with fmi2Discard.
    """
    status = Fmi2Status.discard if discard else Fmi2Status.error
    slave.log(escape_log(f"[{slave.instance_name}] {message}"), status, STATUS_CATEGORIES[status.value])
    return False


def add_units(root: Element, units: Mapping[str, Optional[str]], definitions: Mapping[str, Mapping[str, int]]) -> Dict[str, int]:
    """Give every Real variable of ``root`` its unit (``units``: variable name -> unit name) and insert the
    ``UnitDefinitions`` (unit name -> SI base-unit exponents) after ``CoSimulation``, as FMI 2.0 orders them.

    Returns variable name -> its 1-based index in ModelVariables, which ModelStructure refers to.
    """
    index = {}
    for i, variable in enumerate(root.find("ModelVariables"), start=1):
        index[variable.get("name")] = i
        real = variable.find("Real")
        if real is not None:
            real.set("unit", units[variable.get("name")])
    unit_definitions = Element("UnitDefinitions")
    for name, exponents in definitions.items():
        SubElement(SubElement(unit_definitions, "Unit", name=name), "BaseUnit",
                   {k: str(v) for k, v in exponents.items()})
    root.insert(list(root).index(root.find("CoSimulation")) + 1, unit_definitions)
    return index
