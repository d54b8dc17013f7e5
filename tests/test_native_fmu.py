"""The native FMU (``SAFOIBSuspensionNative.fmu``: the model core in C and its FMI 2.0 glue) through fmpy.

What it must be: the pythonfmu FMU's model (same variables, value references, units, defaults, structure and
documentation), FMI 2.0 co-simulation without an execution tool, binaries for every platform it names that
need nothing beyond libc and libm (glibc 2.17 on Linux), every FMI function checked against the state machine
and its arguments with its refusals logged under a category, and its outputs bit for bit the pythonfmu FMU's
(same core, same compiler and flags) over the optimiser's box and the road kinds.  Its FMU state is the core's
serialised state, so a state of one FMU restores in the other.
"""
from __future__ import annotations

import ctypes
import math
import re
import shutil
import subprocess
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.validation import validate_fmu

from fosusp_fmu.fmi.session import FmuSession, calloc, free
from fosusp_fmu.packaging.native_fmu import NATIVE_NAME, NATIVE_PLATFORMS, ensure_native_fmu, fmi_headers
from fosusp_fmu.roads import HarmonicRoad, MeasuredRoad, RandomRoad
from fosusp_fmu.suspension import Suspension
from fosusp_fmu.packaging.zig_cc import PLATFORMS

import test_reference_result as reference_result

STEP = 1e-3
OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3


@pytest.fixture(scope="module")
def native_path() -> Path:
    return ensure_native_fmu()


@pytest.fixture(scope="module")
def native(native_path):
    with FmuSession(native_path) as s:
        yield s


# --- the package -------------------------------------------------------------------------------------
def _description(path: Path) -> ElementTree.Element:
    with zipfile.ZipFile(path) as archive:
        return ElementTree.fromstring(archive.read("modelDescription.xml"))


def _canonical(element) -> str:
    return ElementTree.canonicalize(ElementTree.tostring(element), strip_text=True)


def test_native_description_is_the_pythonfmu_description_with_its_own_packaging(native_path, fmu_path):
    ours, theirs = _description(native_path), _description(fmu_path)
    for tag in ("UnitDefinitions", "LogCategories", "DefaultExperiment", "ModelVariables", "ModelStructure"):
        assert _canonical(ours.find(tag)) == _canonical(theirs.find(tag)), tag
    for attribute in ("fmiVersion", "description", "author", "license", "version", "variableNamingConvention",
                      "numberOfEventIndicators"):
        assert ours.get(attribute) == theirs.get(attribute), attribute
    assert ours.get("modelName") == NATIVE_NAME != theirs.get("modelName")
    assert ours.get("guid") != theirs.get("guid")
    cs = ours.find("CoSimulation").attrib
    assert cs["modelIdentifier"] == NATIVE_NAME
    assert cs["needsExecutionTool"] == "false"
    assert cs["canGetAndSetFMUstate"] == cs["canSerializeFMUstate"] == cs["canHandleVariableCommunicationStepSize"] \
        == "true"
    with zipfile.ZipFile(native_path) as a, zipfile.ZipFile(fmu_path) as b:
        assert a.read("documentation/index.html") == b.read("documentation/index.html")
        names = set(a.namelist())
    expected = {f"binaries/{p}/{NATIVE_NAME}{PLATFORMS[p].suffix}" for p in NATIVE_PLATFORMS}
    assert expected <= names, sorted(names)
    assert not any(n.startswith("resources/") for n in names)   # nothing to read at run time, no Python


def test_native_fmu_passes_fmpy_validation(native_path):
    assert validate_fmu(str(native_path)) == []


def _binary(native_path, tmp_path, platform: str) -> Path:
    with zipfile.ZipFile(native_path) as archive:
        return Path(archive.extract(f"binaries/{platform}/{NATIVE_NAME}{PLATFORMS[platform].suffix}", tmp_path))


def _objdump(*args) -> str:
    if shutil.which("objdump") is None:
        pytest.skip("objdump (binutils) is not installed")
    proc = subprocess.run(["objdump", *args], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_linux_binary_needs_only_libc_and_libm_of_glibc_2_17(native_path, tmp_path):
    library = _binary(native_path, tmp_path, "linux64")
    needed = re.findall(r"NEEDED\s+(\S+)", _objdump("-p", str(library)))
    assert sorted(needed) == ["libc.so.6", "libm.so.6"]
    versions = {tuple(int(v) for v in m.split(".")) for m in re.findall(r"GLIBC_([0-9.]+)", _objdump("-T", str(library)))}
    assert versions and max(versions) <= (2, 17), sorted(versions)
    exported = re.findall(r"\sg\s+DF \.text\s+\S+\s+(?:Base\s+)?(\S+)", _objdump("-T", str(library)))
    assert sorted(exported) == sorted(_fmi2_functions())


def _fmi2_functions():
    """The co-simulation functions of fmi2Functions.h (the common and the co-simulation ones)."""
    header = (fmi_headers() / "fmi2Functions.h").read_text()
    declared = re.findall(r"FMI2_Export\s+fmi2\w+TYPE\s+(fmi2\w+);", header)
    exchange = header.rsplit("Functions for FMI2 for Model Exchange", 1)[1].split("Functions for FMI2 for Co-Simulation")[0]
    return sorted(set(declared) - set(re.findall(r"FMI2_Export\s+fmi2\w+TYPE\s+(fmi2\w+);", exchange)))


def test_windows_dll_exports_the_fmi_functions_and_imports_only_the_c_runtime(native_path, tmp_path):
    dump = _objdump("-p", str(_binary(native_path, tmp_path, "win64")))
    table = dump.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    assert sorted(re.findall(r"\]\s+(\w+)", table)) == _fmi2_functions()
    imports = set(re.findall(r"DLL Name: (\S+)", dump))
    assert imports and all(n == "KERNEL32.dll" or n.startswith("api-ms-win-crt-") for n in imports), imports


# --- the same model, bit for bit ----------------------------------------------------------------------
# The optimiser's box (c 500..3000 N s/m, lambda up to 0.5, mu 1.05..2), both controls, the valve's lag, both
# memories, 1..10 internal steps per communication step (also a step the internal step does not divide).
DESIGNS = {
    "avs_mu1.05_c500": (dict(mu=1.05, lambda_max=0.5, lambda_min=0.0, c=500.0, control=1), {"internal_step": 1e-3}),
    "avs_mu2_c3000": (dict(mu=2.0, lambda_max=0.5, lambda_min=0.5 * 0.2, c=3000.0, control=1),
                      {"internal_step": 1e-4}),
    "passive_mu1.5": (dict(mu=1.5, lambda_max=0.3, lambda_min=0.3, control=0), {"internal_step": 2.5e-4}),
    "passive_mu1.99_no_inerter": (dict(mu=1.99, lambda_max=0.0, lambda_min=0.0, control=0), {"internal_step": 3e-4}),
    "avs_lag_mu1.7": (dict(mu=1.7, lambda_max=0.4, lambda_min=0.05, valve_time_constant=0.01),
                      {"internal_step": 5e-4}),
    "avs_exact_memory": (dict(mu=1.3, lambda_max=0.2, lambda_min=0.0),
                         {"internal_step": 5e-4, "fractional_memory": 1}),
}
ROADS = {
    "random_C": RandomRoad("C", speed=20.0, seed=3),
    "harmonic_3Hz": HarmonicRoad(0.01, 3.0),
    "measured": MeasuredRoad(distance=np.linspace(0.0, 40.0, 81),
                             elevation=0.02 * np.sin(np.linspace(0.0, 40.0, 81)) ** 3, speed=25.0),
}
DURATION = 1.5   # s: 1500 communication steps, every valve regime reached on these roads


@pytest.mark.parametrize("road", sorted(ROADS))
@pytest.mark.parametrize("design", sorted(DESIGNS))
def test_native_outputs_equal_the_pythonfmu_outputs_bit_for_bit(native, session, design, road):
    changes, numerics = DESIGNS[design]
    suspension = Suspension().with_(**changes)
    samples = ROADS[road].sample_steps(STEP, DURATION)
    a = native.run(suspension, samples, numerics=numerics)
    b = session.run(suspension, samples, numerics=numerics)
    assert np.max(np.abs(b["x1"])) > 1e-4   # the car moves
    for name in b.outputs:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


# --- a logger that keeps status and category -----------------------------------------------------------
class Recorder:
    """FMI callbacks that record (status, category, message) per call; the message unescaped as a printf
    host would show it (the FMU's messages carry no format arguments: '%%' is '%', '##' is '#')."""

    def __init__(self):
        self.messages = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def _log(self, env, instance, status, category, message):
        self.messages.append((status, category.decode(), message.decode().replace("%%", "%").replace("##", "#")))

    def last(self):
        return self.messages[-1]


_COUNT = iter(range(10**6))


def fresh(native, logging=False):
    """An instantiated native instance with a recorder (the instance keeps the recorder alive)."""
    recorder = Recorder()
    fmu = FMU2Slave(guid=native.model_description.guid, unzipDirectory=native.unzip_dir,
                    modelIdentifier=NATIVE_NAME, instanceName=f"native{next(_COUNT)}")
    fmu.instantiate(loggingOn=logging, callbacks=recorder.callbacks)
    fmu.recorder = recorder
    return fmu


def initialised(native, **parameters):
    fmu = fresh(native)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    native.set(fmu, parameters)
    fmu.exitInitializationMode()
    return fmu


def refused(call, status=ERROR):
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == status


def steps(native, fmu, n, start=0.0, amplitude=0.01):
    """n steps of a 4 Hz road from time start; the outputs after each."""
    vr = [native.vr[name] for name in ("x1", "body_acceleration", "inertance")]
    rows = []
    for k in range(n):
        t = start + k * STEP
        fmu.setReal([native.vr["x0"]], [amplitude * math.sin(8.0 * math.pi * (t + STEP / 2))])
        fmu.doStep(t, STEP)
        rows.append(fmu.getReal(vr) + fmu.getInteger([native.vr["switch_count"]]))
    return rows


# --- refusals -----------------------------------------------------------------------------------------
def test_state_machine_refusals_are_errors_with_a_category(native):
    fmu = fresh(native)
    refused(lambda: fmu.doStep(0.0, STEP))
    status, category, message = fmu.recorder.last()
    assert (status, category) == (ERROR, "logStatusError")
    assert message == "fmi2DoStep is not allowed in the state instantiated (FMI 2.0 co-simulation state machine)"
    fmu.reset()   # the way out of the error state
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    refused(fmu.enterInitializationMode)
    assert "fmi2EnterInitializationMode is not allowed in the state initialisation mode" in fmu.recorder.last()[2]
    fmu.freeInstance()

    fmu = initialised(native)
    refused(lambda: fmu.setReal([native.vr["mu"]], [1.5]))
    assert fmu.recorder.last()[2] == ("fmi2SetReal: parameter mu is fixed; it cannot be set after initialisation "
                                      "(attempted value 1.5)")
    refused(lambda: fmu.doStep(0.0, STEP))   # the error state accepts no step
    fmu.freeInstance()

    fmu = initialised(native)
    fmu.terminate()
    refused(lambda: fmu.doStep(0.0, STEP))
    assert "not allowed in the state terminated" in fmu.recorder.last()[2]
    fmu.freeInstance()


def test_argument_refusals_name_the_argument(native):
    fmu = initialised(native)
    refused(lambda: fmu.getReal([999]))
    assert fmu.recorder.last()[2].startswith("fmi2GetReal: value reference 999 is not a variable of this FMU")
    fmu.reset()
    refused(lambda: fmu.getInteger([native.vr["mu"]]))   # outside initialisation: the state machine first
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    refused(lambda: fmu.getInteger([native.vr["mu"]]))
    assert fmu.recorder.last()[2] == f"fmi2GetInteger: value reference {native.vr['mu']} (mu) is a Real, not an Integer"
    fmu.reset()
    fmu.enterInitializationMode()
    refused(lambda: fmu.setReal([native.vr["x1"]], [0.0]))
    assert fmu.recorder.last()[2] == "fmi2SetReal: x1 is an output; only parameters and the input x0 can be set"
    fmu.freeInstance()

    fmu = fresh(native)
    library = ctypes.CDLL(fmu.dll._name)
    library.fmi2GetReal.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
    assert library.fmi2GetReal(fmu.component, None, 1, None) == ERROR
    fmu.freeInstance()

    recorder = Recorder()
    wrong = FMU2Slave(guid="not-the-guid", unzipDirectory=native.unzip_dir, modelIdentifier=NATIVE_NAME,
                      instanceName="wrong_guid")
    with pytest.raises(Exception):
        wrong.instantiate(callbacks=recorder.callbacks)
    assert recorder.last()[2].startswith("fmi2Instantiate: GUID not-the-guid is not this FMU's")


@pytest.mark.parametrize("name, value, allowed", [
    ("mu", 2.5, "1.000001 <= mu <= 2 (finite)"), ("mu", float("nan"), "1.000001 <= mu <= 2 (finite)"),
    ("kt", 0.0, "0 < kt <= 1000000000 (finite)"), ("internal_step", -1e-3, "1e-06 <= internal_step <= 0.01 (finite)"),
    ("control", 2, "0 (passive) or 1 (AVS)"),
])
def test_out_of_range_parameters_are_refused_when_set(native, name, value, allowed):
    fmu = fresh(native)
    fmu.enterInitializationMode()
    if native.types[name] == "Integer":
        refused(lambda: fmu.setInteger([native.vr[name]], [value]))
    else:
        refused(lambda: fmu.setReal([native.vr[name]], [value]))
    status, category, message = fmu.recorder.last()
    assert (status, category) == (ERROR, "logStatusError")
    assert message.startswith(f"parameter refused: {name} = ") and message.endswith(f"is not allowed; allowed: {allowed}")
    fmu.freeInstance()


def test_crossed_inertance_ratios_are_refused_at_initialisation(native):
    fmu = fresh(native)
    fmu.enterInitializationMode()
    native.set(fmu, {"lambda_max": 0.1, "lambda_min": 0.2})
    refused(fmu.exitInitializationMode)
    message = fmu.recorder.last()[2]
    assert message.startswith("parameter refused: ") and "lambda_min" in message and "lambda_max" in message
    fmu.freeInstance()


@pytest.mark.parametrize("bad", ["input_beyond_range", "zero_step", "negative_step", "nan_step", "wrong_time"])
def test_refused_steps_are_discards_that_keep_the_state(native, bad):
    """A refused step answers fmi2Discard with a logStatusDiscard message and changes nothing: the run
    continued after it equals an undisturbed run bit for bit."""
    undisturbed = initialised(native)
    reference = steps(native, undisturbed, 40)
    undisturbed.freeInstance()

    fmu = initialised(native)
    before = steps(native, fmu, 20)
    t = 20 * STEP
    x0, size, now = 0.0, STEP, t
    if bad == "input_beyond_range":
        x0 = 1e4
    elif bad == "wrong_time":
        now = t + STEP
    else:
        size = {"zero_step": 0.0, "negative_step": -STEP, "nan_step": float("nan")}[bad]
    fmu.setReal([native.vr["x0"]], [x0])
    refused(lambda: fmu.doStep(now, size), status=DISCARD)
    status, category, message = fmu.recorder.last()
    assert (status, category) == (DISCARD, "logStatusDiscard")
    assert message.startswith("fmi2DoStep")
    after = steps(native, fmu, 20, start=t)
    assert before + after == reference
    fmu.freeInstance()


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_a_non_finite_input_is_refused_when_set(native, value):
    """fmi2SetReal of a non-finite x0 is an fmi2Error with the core's message (logStatusError), the value not
    taken: no saved state can hold it; fmi2SetFMUstate of a good state recovers the instance."""
    fmu = initialised(native)
    steps(native, fmu, 5)
    good = fmu.getFMUstate()
    refused(lambda: fmu.setReal([native.vr["x0"]], [value]))
    status, category, message = fmu.recorder.last()
    assert (status, category) == (ERROR, "logStatusError")
    assert message.startswith("fmi2SetReal refused: road input x0 = ") and "must be a finite number" in message
    fmu.setFMUstate(good)
    steps(native, fmu, 5, start=5 * STEP)
    fmu.freeInstance()


# --- FMU state ------------------------------------------------------------------------------------------
def test_get_set_and_serialised_state_continue_exactly(native):
    fmu = initialised(native, mu=1.4, lambda_max=0.3)
    steps(native, fmu, 100)
    state = fmu.getFMUstate()
    first = steps(native, fmu, 100, start=0.1)
    fmu.setFMUstate(state)
    assert steps(native, fmu, 100, start=0.1) == first
    serialised = fmu.serializeFMUstate(state)
    fmu.freeFMUstate(state)
    fmu.freeInstance()

    other = fresh(native)   # a new instance, not even initialised, takes the whole state
    restored = other.deSerializeFMUstate(serialised)
    other.setFMUstate(restored)
    other.freeFMUstate(restored)
    assert steps(native, other, 100, start=0.1) == first
    assert other.getReal([native.vr["mu"]]) == [1.4]
    other.freeInstance()


@pytest.mark.parametrize("direction", ["pythonfmu_to_native", "native_to_pythonfmu"])
def test_a_state_of_one_fmu_restores_in_the_other(native, session, direction):
    source, target = (session, native) if direction == "pythonfmu_to_native" else (native, session)
    fmu = source.instantiate({"mu": 1.6, "lambda_max": 0.25})
    steps(source, fmu, 150)
    serialised = fmu.serializeFMUstate(fmu.getFMUstate())
    expected = steps(source, fmu, 100, start=0.15)
    fmu.terminate()
    source.free(fmu)

    other = target.new_instance()
    other.setupExperiment(startTime=0.0)
    other.enterInitializationMode()
    other.exitInitializationMode()
    other.setFMUstate(other.deSerializeFMUstate(serialised))
    assert steps(target, other, 100, start=0.15) == expected
    other.terminate()
    target.free(other)


def test_a_state_of_another_version_is_refused_with_a_message(native):
    fmu = initialised(native)
    steps(native, fmu, 10)
    serialised = bytearray(fmu.serializeFMUstate(fmu.getFMUstate()))
    version = bytes(serialised[16:32]).rstrip(b"\0").decode()   # after the magic, the format and the byte order
    assert re.fullmatch(r"\d+\.\d+\.\d+", version), version
    serialised[16:32] = b"0.0.1".ljust(16, b"\0")
    refused(lambda: fmu.deSerializeFMUstate(bytes(serialised)))
    assert fmu.recorder.last()[2] == (f"FMU state refused: the serialised state is of model version 0.0.1 (format 2); "
                                      f"this FMU is version {version} (format 2) and reads only its own")
    fmu.freeInstance()


def test_an_altered_state_is_refused(native):
    fmu = initialised(native)
    steps(native, fmu, 10)
    serialised = bytearray(fmu.serializeFMUstate(fmu.getFMUstate()))
    serialised[200] ^= 1
    refused(lambda: fmu.deSerializeFMUstate(bytes(serialised)))
    assert "fails its checksum" in fmu.recorder.last()[2]
    refused(lambda: fmu.deSerializeFMUstate(bytes(serialised[:50])))
    fmu.freeInstance()


# --- the shipped cross-check reference ---------------------------------------------------------------------
def test_native_fmu_reproduces_the_shipped_reference_result(native_path, tmp_path):
    """The reference the pythonfmu FMU ships, replayed by fmpy's simulate_fmu on the native FMU (the check
    and its tolerance are test_reference_result's)."""
    reference_result.test_simulate_fmu_reproduces_the_reference_result(native_path, tmp_path)


def test_native_fmu_with_the_reference_files_passes_the_cross_check_rules(native_path, tmp_path):
    folder = tmp_path / "fmus" / "2.0" / "cs" / "linux64" / "fosusp" / _description(native_path).get("version") / NATIVE_NAME
    folder.mkdir(parents=True)
    shutil.copy(native_path, folder / f"{NATIVE_NAME}.fmu")
    for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
        shutil.copy(reference_result.REFERENCE / f"{reference_result.MODEL}{suffix}", folder / f"{NATIVE_NAME}{suffix}")
    shutil.copy(reference_result.REFERENCE / "ReadMe.md", folder / "ReadMe.md")
    assert validate_test_fmu(str(folder)) == []


# --- the pythonfmu FMU's core library -----------------------------------------------------------------------
def test_pythonfmu_fmu_carries_the_core_for_every_platform_it_declares(fmu_path, tmp_path):
    """pythonfmu's binaries/ declare linux64 and win64: the FMU carries the core's library for each, built
    from the current sources (the digest the loader checks is in each), the DLL exporting what the .so does."""
    from safoib_core.sources import LIBRARIES, source_digest

    with zipfile.ZipFile(fmu_path) as archive:
        declared = {name.split("/")[1] for name in archive.namelist() if name.startswith("binaries/")}
        assert declared == set(LIBRARIES)
        members = archive.namelist()   # the core is packed under a package named after the build
        paths = {p: Path(archive.extract(next(m for m in members if m.endswith(f"/safoib_core/{lib.name}")), tmp_path))
                 for p, lib in LIBRARIES.items()}
    for library in paths.values():
        assert source_digest().encode() in library.read_bytes()
    linux = set(re.findall(r"\sg\s+DF \.text\s+\S+\s+(?:Base\s+)?(\S+)", _objdump("-T", str(paths["linux64"]))))
    table = _objdump("-p", str(paths["win64"])).split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    assert set(re.findall(r"\]\s+(\w+)", table)) == linux
    assert {"fosusp_source_digest", "fosusp_model_step", "fosusp_state_restore"} <= linux


# machine of each binary as its header states it: ELF e_machine, PE machine, Mach-O cputype
MACHINES = {"linux64": ("elf", 62), "aarch64-linux": ("elf", 183), "win64": ("pe", 0x8664),
            "darwin64": ("macho", 0x01000007), "aarch64-darwin": ("macho", 0x0100000C)}


def _machine(data: bytes):
    if data[:4] == b"\x7fELF":
        assert data[4] == 2 and data[16] == 3   # 64-bit, shared object
        return "elf", int.from_bytes(data[18:20], "little")
    if data[:2] == b"MZ":
        pe = int.from_bytes(data[0x3C:0x40], "little")
        assert data[pe:pe + 4] == b"PE\0\0"
        return "pe", int.from_bytes(data[pe + 4:pe + 6], "little")
    assert data[:4] == b"\xcf\xfa\xed\xfe"   # 64-bit Mach-O, little-endian
    assert int.from_bytes(data[12:16], "little") == 6   # MH_DYLIB
    return "macho", int.from_bytes(data[4:8], "little")


@pytest.mark.parametrize("platform", NATIVE_PLATFORMS)
def test_every_binary_is_a_library_for_its_platform(native_path, platform):
    with zipfile.ZipFile(native_path) as archive:
        data = archive.read(f"binaries/{platform}/{NATIVE_NAME}{PLATFORMS[platform].suffix}")
    assert _machine(data) == MACHINES[platform]
