"""The native FMU in the plain C host of the tests (``tests/c_host/host.c``), with no Python anywhere.

* Linux: the host runs with an environment of ``PATH`` alone (no ``PYTHON*``, no ``LD_PRELOAD``: the
  native FMU needs no interpreter), from an unpack folder whose name has non-ASCII letters, ``%`` and ``#``,
  given as a percent-encoded file URI; the FMU decodes the URI to that folder, and the outputs equal fmpy's
  run of the same FMU bit for bit.  Under valgrind the run has no memory error and leaks nothing.
* Windows: the same host cross-compiled with ``zig cc`` runs the win64 DLL under Wine (where it is
  installed).  Its outputs equal the Linux ones to 1e-12 of each output's peak: the binaries are of the same
  sources, compiler and flags, but Windows' C runtime has its own ``exp``, ``pow`` and ``lgamma``, which may
  differ in the last bit, and the host's road comes from its ``sin`` (measured here, 1000 steps of 1 ms under
  Wine 8.0: at most 1.0e-14 of the peak for the sliding valve's inertance, 6e-15 for the inerter force, below
  3e-15 for the other outputs; the test prints them).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fosusp_fmu.fmu_runner import FmuSession
from fosusp_fmu.native_build import NATIVE_NAME, ensure_native_fmu
from fosusp_fmu.suspension import Suspension
from safoib_core.kernel import VERSION

from test_c_host import OUTPUTS, SOURCE, describe, fmpy_run, host, run_host  # noqa: F401 (host: a fixture)

BARE = {"PATH": "/usr/bin:/bin"}    # what the host gets of an environment: no Python variable at all
FOLDER_NAME = "unzip äöü 東京 %41 #1"
WINE_RTOL = 1e-12
CASE = Suspension().with_(mu=1.5, lambda_max=0.3, lambda_min=0.05)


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


def run_native(host, folder, native, instance="car", extra=(), n_steps=1000, prefix=(), uri=None):
    uri = uri if uri is not None else (folder / "resources").as_uri()
    return run_host(host, folder, native, CASE.as_dict(), BARE, instance=instance, n_steps=n_steps, prefix=prefix,
                    extra=["--model-identifier", NATIVE_NAME, "--resources-uri", uri, *extra])


def test_native_fmu_runs_in_a_c_host_without_python_from_a_non_ascii_folder(host, awkward_folder, native):
    uri = (awkward_folder / "resources").as_uri()
    assert "%25" in uri and "%23" in uri and "%C3%A4" in uri    # the URI is percent-encoded
    proc, data, logs, _ = run_native(host, awkward_folder, native)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    # loggingOn: the one message is the instantiation's, with the resource folder decoded from the URI
    assert logs == [f"instantiated (model version {VERSION}, resources {awkward_folder / 'resources'})"], logs
    assert np.max(np.abs(data["x1"])) > 1e-3 and len(set(data["inertance"])) >= 2   # not trivial
    expected = fmpy_run(native, CASE, data)
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], expected[name], err_msg=name)


def test_native_fmu_in_the_c_host_survives_a_refused_step(host, awkward_folder, native):
    """A NaN road input is refused at the step (fmi2Discard, message escaped for printf-style loggers:
    the instance name with printf directives and '#' reaches the host as it is); the run carries on as an
    undisturbed one."""
    instance = "car%d%x%s%%#7"
    proc, data, logs, discards = run_native(host, awkward_folder, native, instance=instance, n_steps=300,
                                            extra=["--nan-at", "3", "--no-logging"])
    assert proc.returncode == 0, describe(proc)
    assert discards == [3]
    assert len(logs) == 1 and "fmi2DoStep refused (the state is kept): " in logs[0] and "x0 = nan" in logs[0], logs
    assert f"instance={instance}:" in proc.stderr
    _, undisturbed, _, _ = run_native(host, awkward_folder, native, n_steps=300, extra=["--no-logging"])
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], undisturbed[name], err_msg=name)


def test_native_fmu_in_the_c_host_is_clean_under_valgrind(host, awkward_folder, native):
    valgrind = shutil.which("valgrind")
    if valgrind is None:
        pytest.skip("valgrind is not installed")
    prefix = [valgrind, "--error-exitcode=99", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
              "--show-leak-kinds=definite,indirect", "-q"]
    proc, data, _, discards = run_native(host, awkward_folder, native, n_steps=300, prefix=prefix,
                                         extra=["--nan-at", "5"])
    assert proc.returncode == 0 and "DONE" in proc.stdout and discards == [5], describe(proc)
    assert "==" not in proc.stderr, proc.stderr   # valgrind -q writes nothing unless it found something


@pytest.fixture(scope="module")
def windows_host(tmp_path_factory) -> Path:
    """host.c cross-compiled for Windows with zig cc."""
    exe = tmp_path_factory.mktemp("windows_host") / "host.exe"
    proc = subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", "x86_64-windows-gnu", "-O2", "-std=c99",
                           "-Wall", "-Wextra", "-o", str(exe), str(SOURCE)], capture_output=True, text=True)
    assert proc.returncode == 0 and exe.is_file(), proc.stderr
    assert "warning" not in proc.stderr, proc.stderr
    return exe


def test_windows_dll_under_wine_gives_the_linux_numbers(host, windows_host, awkward_folder, native, tmp_path):
    wine = shutil.which("wine") or shutil.which("wine64")
    if wine is None:
        pytest.skip("Wine is not installed (apt-get install wine64)")
    # Wine's own folder for the run; the FMU in a plain folder (Windows paths of non-ASCII names through a
    # narrow-character host are a matter of the code page, not of the FMU)
    folder = tmp_path / "fmu"
    shutil.copytree(awkward_folder, folder)
    env = {**BARE, "WINEPREFIX": str(tmp_path / "wine"), "WINEDEBUG": "-all", "HOME": str(tmp_path)}
    windows_folder = "Z:" + str(folder).replace("/", "\\")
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
        assert logs == [f"instantiated (model version {VERSION}, resources {awkward_folder / 'resources'})"], logs
