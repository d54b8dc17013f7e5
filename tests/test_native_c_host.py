"""The native FMU in the plain C host of the tests (``tests/c_host/host.c``), with no Python anywhere.

* Linux: the host runs with an environment of ``PATH`` alone (no ``PYTHON*``, no ``LD_PRELOAD``: the
  native FMU needs no interpreter), from an unpack folder whose name has non-ASCII letters, ``%`` and ``#``,
  given as a percent-encoded file URI; the FMU decodes the URI to that folder, and the outputs equal fmpy's
  run of the same FMU bit for bit.  Under valgrind the run has no memory error and leaks nothing.
* aarch64 Linux: the same host cross-compiled for aarch64 runs ``binaries/aarch64-linux`` under qemu-user
  (where it and the aarch64 C library are installed); its outputs equal the x86-64 ones to 1e-12 of each
  peak (measured here, qemu 7.2 with Debian 12's glibc 2.36 for aarch64: equal bit for bit, the host's road
  values too: glibc's libm gives the same results on both, and nothing is fused into an fma).
* FMU state (the host's ``--state-at``): a state saved, serialised and deserialised mid-run, then set, rewinds
  the run bit for bit, with the fast and the exact memory; a state with one byte flipped is refused with
  fmi2Error and the reason logged; valgrind finds no error and no leak in any of it.
* Windows: the same host cross-compiled with ``zig cc`` runs the win64 DLL under Wine (where it is
  installed).  Its outputs equal the Linux ones to 1e-12 of each output's peak: the binaries are of the same
  sources, compiler and flags, but Windows' C runtime has its own ``exp``, ``pow`` and ``lgamma``, which may
  differ in the last bit, and the host's road comes from its ``sin`` (measured here, 1000 steps of 1 ms under
  Wine 8.0: at most 1.0e-14 of the peak for the sliding valve's inertance, 6e-15 for the inerter force, below
  3e-15 for the other outputs; the test prints them).
"""
from __future__ import annotations

import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.native_fmu import NATIVE_NAME, ensure_native_fmu
from fosusp_fmu.suspension import Suspension
from safoib_core.kernel import VERSION

from test_c_host import (OUTPUTS, SOURCE, describe, fmpy_run, host, host_rows, run_host,  # noqa: F401 (host: a fixture)
                         state_size, wine_command, wine_environment, windows_path, zig_program)

BARE = {"PATH": "/usr/bin:/bin"}    # what the host gets of an environment: no Python variable at all
FOLDER_NAME = "unzip äöü 東京 %41 #1"
WINE_RTOL = 1e-12
CASE = Suspension().with_(mu=1.5, lambda_max=0.3, lambda_min=0.05)
MEMORIES = {"fast memory": {}, "exact memory": {"fractional_memory": 1}}
STATE_AT = 437          # the step whose state is saved: mid-run, the valve has switched before and does after
# the byte of the serialised state flipped, and the refusal it must meet (None: the host's default, the middle)
ALTERATIONS = {0: 'is not a serialised state of this model (it does not start with "FOSUSPST")',
               8: "is of model version", 12: "was written on a machine of another byte order",
               None: "fails its checksum (truncated or altered)", -1: "fails its checksum (truncated or altered)"}
#: the debug messages (loggingOn, category logAll) the native glue logs at its transitions
TRANSITIONS = ("fmi2ExitInitializationMode: initialised at start time ", "fmi2Terminate: terminated at ")
VALGRIND = ["--error-exitcode=99", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
            "--show-leak-kinds=definite,indirect", "-q"]


@pytest.fixture(scope="module")
def native():
    with FmuSession(ensure_native_fmu()) as s:
        yield s


@pytest.fixture(scope="module")
def awkward_folder(native, tmp_path_factory) -> Path:
    """The native FMU unpacked into a folder named FOLDER_NAME."""
    folder = tmp_path_factory.mktemp("native") / FOLDER_NAME
    with zipfile.ZipFile(native.fmu_path) as archive:
        archive.extractall(folder)
    return folder


def run_native(host, folder, native, instance="car", extra=(), n_steps=1000, prefix=(), uri=None, numerics=None):
    uri = uri if uri is not None else (folder / "resources").as_uri()
    return run_host(host, folder, native, {**CASE.as_dict(), **(numerics or {})}, BARE, instance=instance,
                    n_steps=n_steps, prefix=prefix, extra=["--model-identifier", NATIVE_NAME, "--resources-uri", uri,
                                                           *extra], debug_messages=True)


def valgrind_prefix():
    """valgrind with the options of these tests (skip if it is not installed)."""
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        pytest.skip("valgrind is not installed")
    return [valgrind, *VALGRIND]


def test_native_fmu_runs_in_a_c_host_without_python_from_a_non_ascii_folder(host, awkward_folder, native):
    uri = (awkward_folder / "resources").as_uri()
    assert "%25" in uri and "%23" in uri and "%C3%A4" in uri    # the URI is percent-encoded
    proc, data, logs, _ = run_native(host, awkward_folder, native)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    # loggingOn: the instantiation's message, with the resource folder decoded from the URI, then the debug
    # messages of the transitions
    assert logs[0] == f"instantiated (model version {VERSION}, resources {awkward_folder / 'resources'})", logs
    assert all(m.startswith(TRANSITIONS) for m in logs[1:]), logs
    assert np.max(np.abs(data["x1"])) > 1e-3 and len(set(data["inertance"])) >= 2   # not trivial
    expected = fmpy_run(native, CASE, data)
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], expected[name], err_msg=name)


def test_native_fmu_in_the_c_host_survives_a_refused_step(host, awkward_folder, native):
    """A road input beyond 1000 m is refused at the step (fmi2Discard, message escaped for printf-style loggers:
    the instance name with printf directives and '#' reaches the host as it is); the run carries on as an
    undisturbed one."""
    instance = "car%d%x%s%%#7"
    proc, data, logs, discards = run_native(host, awkward_folder, native, instance=instance, n_steps=300,
                                            extra=["--refuse-at", "3", "--no-logging"])
    assert proc.returncode == 0, describe(proc)
    assert discards == [3]
    assert len(logs) == 1 and "fmi2DoStep refused (the state is kept): " in logs[0] and "x0 = 10000.0" in logs[0], logs
    assert f"instance={instance}:" in proc.stderr
    _, undisturbed, _, _ = run_native(host, awkward_folder, native, n_steps=300, extra=["--no-logging"])
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], undisturbed[name], err_msg=name)


def test_native_fmu_in_the_c_host_is_clean_under_valgrind(host, awkward_folder, native):
    proc, data, _, discards = run_native(host, awkward_folder, native, n_steps=300, prefix=valgrind_prefix(),
                                         extra=["--refuse-at", "5"])
    assert proc.returncode == 0 and "DONE" in proc.stdout and discards == [5], describe(proc)
    assert "==" not in proc.stderr, proc.stderr   # valgrind -q writes nothing unless it found something


@pytest.mark.parametrize("memory", sorted(MEMORIES))
def test_native_fmu_state_in_the_c_host_rewinds_bit_for_bit(host, awkward_folder, native, memory):
    """fmi2GetFMUstate at step STATE_AT, its size, serialisation and deserialisation leave the run as an
    undisturbed one; fmi2SetFMUstate of the deserialised state at the end rewinds to STATE_AT, and the steps
    run again give the same outputs bit for bit; the state with its middle byte flipped is refused by
    fmi2DeSerializeFMUstate with fmi2Error and a message (after which the host frees the instance)."""
    numerics = MEMORIES[memory]
    proc, data, logs, _ = run_native(host, awkward_folder, native, numerics=numerics,
                                     extra=["--state-at", str(STATE_AT)])
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    _, undisturbed, _, _ = run_native(host, awkward_folder, native, numerics=numerics)
    replay = host_rows(proc.stdout, "REPLAY")
    np.testing.assert_array_equal(replay["time"], data["time"][STATE_AT:])
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], undisturbed[name], err_msg=name)
        np.testing.assert_array_equal(replay[name], data[name][STATE_AT:], err_msg=name)
    assert len(set(replay["inertance"])) >= 2 and len(set(data["inertance"][:STATE_AT])) >= 2   # switches both sides
    size = state_size(proc.stdout)
    assert f"CORRUPT {size // 2} fmi2DeSerializeFMUstate error" in proc.stdout, describe(proc)
    assert logs[-1] == (f"FMU state refused: the serialised state of {size} bytes fails its checksum "
                        f"(truncated or altered)"), logs


@pytest.mark.parametrize("byte", list(ALTERATIONS), ids=lambda b: "middle" if b is None else f"byte {b}")
def test_native_fmu_in_the_c_host_refuses_an_altered_state_with_a_message(host, awkward_folder, native, byte):
    """One byte flipped, in the header (magic, format, byte order), the middle or the checksum: refused by
    fmi2DeSerializeFMUstate with fmi2Error and the reason logged, never a crash."""
    extra = ["--state-at", "20", "--no-logging"] + ([] if byte is None else ["--corrupt-byte", str(byte)])
    proc, _, logs, _ = run_native(host, awkward_folder, native, n_steps=50, extra=extra)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    size = state_size(proc.stdout)
    index = size // 2 if byte is None else byte % size
    assert f"CORRUPT {index} fmi2DeSerializeFMUstate error" in proc.stdout, describe(proc)
    assert len(logs) == 1 and logs[0].startswith("FMU state refused: ") and ALTERATIONS[byte] in logs[0], logs


@pytest.mark.parametrize("memory", sorted(MEMORIES))
def test_native_fmu_state_functions_are_clean_under_valgrind(host, awkward_folder, native, memory):
    """The run of --state-at (save, serialise, deserialise, rewind, replay, free both states, refuse an altered
    one) has no memory error and no definite or indirect leak."""
    proc, data, _, _ = run_native(host, awkward_folder, native, n_steps=300, prefix=valgrind_prefix(),
                                  numerics=MEMORIES[memory], extra=["--state-at", "150", "--no-logging"])
    assert proc.returncode == 0 and "DONE" in proc.stdout and "CORRUPT " in proc.stdout, describe(proc)
    assert host_rows(proc.stdout, "REPLAY")["time"].size == 151
    assert "==" not in proc.stderr, proc.stderr   # valgrind -q writes nothing unless it found something


@pytest.fixture(scope="module")
def windows_host(tmp_path_factory) -> Path:
    """host.c cross-compiled for Windows with zig cc."""
    return zig_program(SOURCE, tmp_path_factory.mktemp("windows_host") / "host.exe", "x86_64-windows-gnu")


def test_windows_dll_under_wine_gives_the_linux_numbers(host, windows_host, awkward_folder, native, tmp_path):
    wine = wine_command()
    # Wine's own folder for the run; the FMU in a plain folder (Windows paths of non-ASCII names through a
    # narrow-character host are a matter of the code page, not of the FMU)
    folder = tmp_path / "fmu"
    shutil.copytree(awkward_folder, folder)
    env = wine_environment(tmp_path)
    windows_folder = windows_path(folder)
    uri = "file:///Z:" + str(folder / "resources")
    vr, guid = native.vr, native.model_description.guid
    args = [wine, str(windows_host), windows_folder, guid, "car", "0.001", "1000", "0.01", "3.0", str(vr["x0"]),
            ",".join(str(vr[o]) for o in OUTPUTS), "--model-identifier", NATIVE_NAME, "--resources-uri", uri,
            "--no-logging"]
    for name, value in CASE.as_dict().items():
        args += ["--int", f"{vr[name]}={int(value)}"] if native.types[name] == "Integer" else \
                ["--real", f"{vr[name]}={float(value)!r}"]
    proc = subprocess.run(args, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    windows = np.array([line.split()[1:] for line in proc.stdout.splitlines() if line.startswith("DATA ")], dtype=float)
    _, linux, _, _ = run_native(host, awkward_folder, native, extra=["--no-logging"])
    assert windows.shape == (1001, 3 + len(OUTPUTS))
    np.testing.assert_array_equal(windows[:, 0], linux["time"])
    worst = {}
    for i, name in enumerate(OUTPUTS):
        scale = np.max(np.abs(linux[name]))
        worst[name] = np.max(np.abs(windows[:, 3 + i] - linux[name])) / scale
    print("Windows (Wine) vs Linux, largest difference per output relative to its peak:",
          {k: f"{v:.2e}" for k, v in worst.items()})
    assert max(worst.values()) <= WINE_RTOL, worst


@pytest.mark.parametrize("form", ["file:/", "file://localhost/", "http://"])
def test_native_fmu_takes_every_file_uri_form_and_survives_another_scheme(host, awkward_folder, native, form):
    """file:/<path> and file://localhost/<path> (RFC 8089) decode to the folder; a URI of another scheme is
    reported with a warning and the run goes on (the model reads no resources)."""
    encoded = (awkward_folder / "resources").as_uri()[len("file://"):]
    uri = {"file:/": "file:" + encoded, "file://localhost/": "file://localhost" + encoded,
           "http://": "http://example.org/resources"}[form]
    proc, data, logs, _ = run_native(host, awkward_folder, native, n_steps=20, uri=uri)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    if form == "http://":
        assert logs[0] == (f"fmi2Instantiate: the resource location {uri} is not a local file URI (file:///path, "
                           f"with %XX escapes); the model needs no resources"), logs
    else:
        assert logs[0] == f"instantiated (model version {VERSION}, resources {awkward_folder / 'resources'})", logs
        assert all(m.startswith(TRANSITIONS) for m in logs[1:]), logs


AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")   # Debian's libc6-arm64-cross
AARCH64_RTOL = 1e-12    # of each output's peak, as for Windows: another libm (glibc's for aarch64)


@pytest.fixture(scope="module")
def qemu() -> str:
    """qemu-aarch64 (skip, before anything is built, when it or the aarch64 C library is not installed)."""
    qemu = shutil.which("qemu-aarch64")
    if qemu is None or not (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1").is_file():
        pytest.skip("qemu-user or the aarch64 C library is not installed (apt-get install qemu-user "
                    "libc6-arm64-cross)")
    return qemu


@pytest.fixture(scope="module")
def aarch64_host(tmp_path_factory) -> Path:
    """host.c cross-compiled for aarch64 Linux with zig cc, a * b + c not fused (as the FMU is built)."""
    return zig_program(SOURCE, tmp_path_factory.mktemp("aarch64_host") / "host", "aarch64-linux-gnu",
                       "-ffp-contract=off", "-ldl", "-lm")


def test_aarch64_binary_under_qemu_gives_the_x86_64_numbers(qemu, host, aarch64_host, awkward_folder, native):
    """The FMU's binaries/aarch64-linux library in the aarch64 C host under qemu-user, against the linux64
    library in the x86-64 host: the same outputs to AARCH64_RTOL of each peak (the test prints the measured
    differences), the FMU state's rewind bit for bit there too."""
    extra = ["--no-logging", "--state-at", str(STATE_AT)]
    proc, arm, logs, _ = run_native(aarch64_host, awkward_folder, native, extra=extra,
                                    prefix=[qemu, "-L", str(AARCH64_SYSROOT)])
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    _, x86, _, _ = run_native(host, awkward_folder, native, extra=extra)
    np.testing.assert_array_equal(arm["time"], x86["time"])
    replay = host_rows(proc.stdout, "REPLAY")
    worst = {}
    for name in OUTPUTS:
        np.testing.assert_array_equal(replay[name], arm[name][STATE_AT:], err_msg=name)
        worst[name] = np.max(np.abs(arm[name] - x86[name])) / np.max(np.abs(x86[name]))
    print("aarch64 (qemu) vs x86-64, largest difference per output relative to its peak:",
          {k: f"{v:.2e}" for k, v in worst.items()}, "; road values equal:",
          bool(np.array_equal(arm["x0_held"], x86["x0_held"])))
    assert max(worst.values()) <= AARCH64_RTOL, worst
