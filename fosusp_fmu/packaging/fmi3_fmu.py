"""Build, validate and locate the FMI 3.0 co-simulation FMU ``SAFOIBSuspensionFMI3.fmu``: the model core in C
with its FMI 3.0 glue (``fmu_src/native/fmi3_native.c``), no Python inside.  The other FMUs stay FMI 2.0.

Its modelDescription.xml is the pythonfmu FMU's (as the native FMU's is) written in FMI 3.0 terms: every
variable with the same name, value reference, description, causality, variability, unit and start value
(Real as Float64, Integer as Int32), the independent variable ``time`` FMI 3.0 asks for after them, the same
output dependencies and initial unknowns (by value reference, as FMI 3.0 refers to variables), units, log
categories, default experiment and documentation.  The binaries are built with the native FMU's helpers
(:func:`fosusp_fmu.packaging.native_fmu.package_native`) for the same platforms, under the FMI 3.0 platform
tuples.  What the FMU does not have: event mode, clocks, intermediate update, input or output derivatives.
"""
from __future__ import annotations

import time
import uuid
import zipfile
from pathlib import Path
from xml.etree import ElementTree
from xml.etree.ElementTree import Element, SubElement

from .native_fmu import NATIVE_PLATFORMS, build_time, glue_digest, package_native
from .pythonfmu_fmu import DIST, SOURCE, ensure_fmu, is_current, write_stamp
from .zig_cc import zig_version

FMI3_NAME = "SAFOIBSuspensionFMI3"
FMI3_FMU_NAME = FMI3_NAME + ".fmu"
FMI3_GLUE = SOURCE / "native" / "fmi3_native.c"
#: FMI 3.0 platform tuple (the binaries/ folder) -> the native FMU's platform it is compiled as
FMI3_PLATFORMS = {"x86_64-linux": "linux64", "x86_64-windows": "win64", "x86_64-darwin": "darwin64",
                  "aarch64-linux": "aarch64-linux", "aarch64-darwin": "aarch64-darwin"}
assert sorted(FMI3_PLATFORMS.values()) == sorted(NATIVE_PLATFORMS)   # the same platforms as the native FMU
#: a fixed namespace for the instantiation token, which is derived from the sources (same sources, same token)
_TOKEN_NAMESPACE = uuid.UUID("0b6f2d8e-7c41-4e5a-9f3b-2d1c8a6e4f70")
#: FMI 2.0 type element -> FMI 3.0 variable element
_TYPES = {"Real": "Float64", "Integer": "Int32"}


def fmi3_digest() -> str:
    """SHA-256 over what the FMI 3.0 FMU is built from (:func:`~fosusp_fmu.packaging.native_fmu.glue_digest` of
    its glue and this module)."""
    return glue_digest(FMI3_GLUE, Path(__file__))


def fmi3_description(pythonfmu_description: bytes, token: str) -> bytes:
    """The FMI 3.0 modelDescription.xml of the pythonfmu FMU's (FMI 2.0) description, with ``token`` as its
    instantiation token."""
    old = ElementTree.fromstring(pythonfmu_description)
    attributes = {"fmiVersion": "3.0", "modelName": FMI3_NAME, "instantiationToken": token}
    for name in ("description", "author", "version", "license", "variableNamingConvention"):
        if old.get(name) is not None:
            attributes[name] = old.get(name)
    attributes["generationTool"] = f"fosusp FMI 3.0 build (zig cc {zig_version()})"
    attributes["generationDateAndTime"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", build_time())
    root = Element("fmiModelDescription", attributes)
    SubElement(root, "CoSimulation", {
        "modelIdentifier": FMI3_NAME, "needsExecutionTool": "false", "canBeInstantiatedOnlyOncePerProcess": "false",
        "canGetAndSetFMUState": "true", "canSerializeFMUState": "true",
        "canHandleVariableCommunicationStepSize": "true",
        # no event mode, no intermediate update (so no input interpolation), no output derivatives
        "hasEventMode": "false", "providesIntermediateUpdate": "false", "maxOutputDerivativeOrder": "0"})
    root.append(old.find("UnitDefinitions"))
    categories = SubElement(root, "LogCategories")
    for category in old.find("LogCategories"):
        SubElement(categories, "Category", name=category.get("name"),
                   description=category.get("description", "").replace("fmi2", "fmi3"))
    root.append(old.find("DefaultExperiment"))
    variables = SubElement(root, "ModelVariables")
    references = {}   # FMI 2.0 index (1-based) -> value reference
    for index, scalar in enumerate(old.find("ModelVariables"), start=1):
        typed = next(iter(scalar))
        references[str(index)] = scalar.get("valueReference")
        variable = SubElement(variables, _TYPES[typed.tag], {
            k: scalar.get(k) for k in ("name", "valueReference", "description", "causality", "variability")
            if scalar.get(k) is not None})
        for k in ("unit", "start"):
            if typed.get(k) is not None:
                variable.set(k, typed.get(k))
    last = max(int(v) for v in references.values())
    SubElement(variables, "Float64", name="time", valueReference=str(last + 1), causality="independent",
               variability="continuous", unit="s", description="simulation time")
    structure = SubElement(root, "ModelStructure")
    for group, tag in (("Outputs", "Output"), ("InitialUnknowns", "InitialUnknown")):
        for unknown in old.find("ModelStructure").find(group) or ():
            element = SubElement(structure, tag, valueReference=references[unknown.get("index")])
            if unknown.get("dependencies") is not None:
                element.set("dependencies", " ".join(references[i] for i in unknown.get("dependencies").split()))
    ElementTree.indent(root, space="\t")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ElementTree.tostring(root, encoding="utf-8") + b"\n"


def build_fmi3_fmu(dest: Path = DIST) -> Path:
    """Build ``SAFOIBSuspensionFMI3.fmu`` into ``dest`` beside an up-to-date pythonfmu FMU (built first if
    needed), validate it with fmpy and return its path.

    Raises RuntimeError with the compiler's message, or listing the validator's problems.
    """
    dest = Path(dest)
    pythonfmu_fmu = ensure_fmu(dest)
    digest = fmi3_digest()
    token = "{" + str(uuid.uuid5(_TOKEN_NAMESPACE, digest)) + "}"
    with zipfile.ZipFile(pythonfmu_fmu) as archive:
        description = fmi3_description(archive.read("modelDescription.xml"), token)
    target = dest / FMI3_FMU_NAME
    package_native(target, FMI3_GLUE, FMI3_PLATFORMS, description, token, "the FMI 3.0 FMU")
    write_stamp(target, digest)
    return target


def ensure_fmi3_fmu(dest: Path = DIST) -> Path:
    """Path of an up-to-date FMI 3.0 FMU, building it first if it is missing or its sources changed."""
    target = Path(dest) / FMI3_FMU_NAME
    return target if is_current(target, fmi3_digest()) else build_fmi3_fmu(dest)
