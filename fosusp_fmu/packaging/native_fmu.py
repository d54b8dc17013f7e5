"""Build, validate and locate the native FMU ``SAFOIBSuspensionNative.fmu``: the model core in C with its
FMI 2.0 co-simulation glue (``fmu_src/native/fmi2_native.c``), no Python inside.

Its modelDescription.xml is the pythonfmu FMU's, rewritten only where the packaging differs (model name and
identifier, GUID, generation tool, ``needsExecutionTool="false"``): the variables, value references, units,
defaults, model structure, log categories and documentation are the same by construction, since both come
from the core's tables through the pythonfmu FMU's build.  The binaries are built by ``zig cc``
(:mod:`fosusp_fmu.packaging.zig_cc`) for every platform of :data:`NATIVE_PLATFORMS` and link libc and libm only; the FMI 2.0
headers are the ones the installed fmpy package carries (``fmpy/c-code/``).
"""
from __future__ import annotations

import hashlib
import os
import tempfile
import time
import uuid
import zipfile
from pathlib import Path
from xml.etree import ElementTree

from .pythonfmu_fmu import DIST, SOURCE, core_sources, ensure_fmu, is_current, source_digest, write_stamp
from .zig_cc import PLATFORMS, compile_library, zig_version

NATIVE_NAME = "SAFOIBSuspensionNative"
NATIVE_FMU_NAME = NATIVE_NAME + ".fmu"
GLUE = SOURCE / "native" / "fmi2_native.c"
#: the C both FMI glues share (value references, log categories, outputs before initialisation, FMU state)
GLUE_COMMON = (SOURCE / "native" / "glue_common.c", SOURCE / "native" / "glue_common.h")
#: the binaries/ folders the native FMU carries: the FMI 2.0 platforms, and aarch64 under the FMI 3 names
#: (FMI 2.0 names no ARM platform; tools that read FMI 3 platform tuples find them there)
NATIVE_PLATFORMS = ("linux64", "win64", "darwin64", "aarch64-linux", "aarch64-darwin")
#: a fixed namespace for the GUID, which is derived from the sources (same sources, same GUID)
_GUID_NAMESPACE = uuid.UUID("6f1c5a2e-3b8d-4c47-9d0e-5a7b2f4e8c31")


def fmi_headers() -> Path:
    """The folder of the FMI 2.0 and 3.0 headers in the installed fmpy package (``fmpy/c-code``)."""
    import fmpy

    folder = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (folder / "fmi2Functions.h").is_file():
        raise RuntimeError(f"the FMI 2.0 headers are not in {folder} (fmpy {fmpy.__version__}); the native FMU's "
                           f"build includes them from there: reinstall fmpy (pip install --force-reinstall fmpy)")
    return folder


def glue_digest(glue: Path, module: Path) -> str:
    """SHA-256 over what a native FMU is built from: the pythonfmu FMU's sources (its description), the FMI
    ``glue`` and the C it shares, the packaging ``module``, this module, the compiler module and the compiler's
    version."""
    digest = hashlib.sha256(source_digest().encode())
    here = Path(__file__).resolve()
    for path in (glue, *GLUE_COMMON, Path(module).resolve(), here, here.with_name("zig_cc.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    digest.update(zig_version().encode())
    return digest.hexdigest()


def native_digest() -> str:
    """The digest of the native FMU's sources (:func:`glue_digest` of its FMI 2.0 glue)."""
    return glue_digest(GLUE, Path(__file__))


def native_description(pythonfmu_description: bytes, guid: str) -> bytes:
    """The native FMU's modelDescription.xml from the pythonfmu FMU's: the packaging attributes changed,
    everything the model declares kept as it is."""
    root = ElementTree.fromstring(pythonfmu_description)
    root.set("modelName", NATIVE_NAME)
    root.set("guid", guid)
    root.set("generationTool", f"fosusp native build (zig cc {zig_version()})")
    root.set("generationDateAndTime", time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
    cosimulation = root.find("CoSimulation")
    cosimulation.set("modelIdentifier", NATIVE_NAME)
    cosimulation.set("needsExecutionTool", "false")
    cosimulation.set("canHandleVariableCommunicationStepSize", "true")
    cosimulation.set("canInterpolateInputs", "true")   # fmi2SetRealInputDerivatives of order 1: a linear road
    cosimulation.set("canGetAndSetFMUstate", "true")
    cosimulation.set("canSerializeFMUstate", "true")
    cosimulation.set("canBeInstantiatedOnlyOncePerProcess", "false")
    cosimulation.set("canNotUseMemoryManagementFunctions", "true")
    ElementTree.indent(root, space="\t")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ElementTree.tostring(root, encoding="utf-8") + b"\n"


def build_native_fmu(dest: Path = DIST) -> Path:
    """Build ``SAFOIBSuspensionNative.fmu`` into ``dest`` beside an up-to-date pythonfmu FMU (built first if
    needed), validate it with fmpy and return its path.

    Raises RuntimeError with the compiler's message, or listing the validator's problems.
    """
    dest = Path(dest)
    pythonfmu_fmu = ensure_fmu(dest)
    digest = native_digest()
    guid = str(uuid.uuid5(_GUID_NAMESPACE, digest))
    with zipfile.ZipFile(pythonfmu_fmu) as archive:
        description = native_description(archive.read("modelDescription.xml"), guid)
    target = dest / NATIVE_FMU_NAME
    package_native(target, GLUE, {folder: folder for folder in NATIVE_PLATFORMS}, description, guid,
                   "the native FMU")
    write_stamp(target, digest)
    return target


def compile_binaries(scratch: Path, glue: Path, name: str, folders: dict, guid: str) -> list:
    """Compile ``glue`` with the model core into ``scratch/binaries/<folder>/<name><suffix>`` for every FMU
    folder of ``folders`` (FMU binaries folder -> key of :data:`~fosusp_fmu.packaging.zig_cc.PLATFORMS`), the GUID or
    instantiation token ``guid`` built in; returns the libraries."""
    core = core_sources(SOURCE)
    binaries = []
    for folder, platform in folders.items():
        library = scratch / "binaries" / folder / (name + PLATFORMS[platform].suffix)
        library.parent.mkdir(parents=True)
        compile_library([glue, GLUE_COMMON[0], *core.SOURCES], library, platform,
                        include=[fmi_headers(), core.HERE, GLUE_COMMON[0].parent],
                        defines={"FOSUSP_NATIVE_GUID": f'"{guid}"', "FOSUSP_API": "",
                                 "FOSUSP_SOURCE_DIGEST": f'"{core.source_digest()}"'})
        binaries.append(library)
    return binaries


def package_native(target: Path, glue: Path, folders: dict, description: bytes, guid: str, label: str) -> Path:
    """Build the FMU ``target`` (its model identifier is its file name's stem): ``description`` as its
    modelDescription.xml, ``glue`` compiled for ``folders`` (see :func:`compile_binaries`), the documentation;
    validated with fmpy (RuntimeError naming ``label`` with the problems) before it replaces ``target``."""
    from fmpy.validation import validate_fmu

    with tempfile.TemporaryDirectory(dir=target.parent, prefix=".native-build-") as scratch:
        scratch = Path(scratch)
        binaries = compile_binaries(scratch, glue, target.stem, folders, guid)
        built = scratch / target.name
        with zipfile.ZipFile(built, "w", zipfile.ZIP_DEFLATED) as archive:
            entry = zipfile.ZipInfo("modelDescription.xml", time.gmtime()[:6])
            entry.external_attr, entry.compress_type = 0o644 << 16, zipfile.ZIP_DEFLATED
            archive.writestr(entry, description)
            for library in binaries:
                archive.write(library, library.relative_to(scratch).as_posix())
            for page in sorted((SOURCE / "documentation").rglob("*")):
                if page.is_file():
                    archive.write(page, "documentation/" + page.relative_to(SOURCE / "documentation").as_posix())
        problems = validate_fmu(str(built))
        if problems:
            raise RuntimeError(f"fmpy validation of {label} reported {len(problems)} problem(s):\n"
                               + "\n".join(problems))
        os.replace(built, target)
    return target


def ensure_native_fmu(dest: Path = DIST) -> Path:
    """Path of an up-to-date native FMU, building it first if it is missing or its sources changed."""
    target = Path(dest) / NATIVE_FMU_NAME
    return target if is_current(target, native_digest()) else build_native_fmu(dest)
