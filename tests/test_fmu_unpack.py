"""The harness unpacks FMUs where pythonfmu 0.7.0's library finds its resources, whatever TMPDIR is.

pythonfmu decodes only ``%20`` in the resource URI fmpy gives it; an FMU unpacked under a folder whose
name has another character that the URI percent-encodes crashes the host process.  Each check runs a
subprocess with ``TMPDIR`` set to such a folder: through fmpy's own ``extract`` (into TMPDIR) the process
dies by a signal, which shows the folder is one pythonfmu cannot use; through ``FmuSession`` it runs a
step and exits 0, having unpacked into a fallback folder.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from fosusp_fmu.fmi import unpack
from fosusp_fmu.fmi.unpack import FALLBACKS, is_safe_folder, unpack_root

HARNESS = """
import sys
from fosusp_fmu.fmi.session import FmuSession
with FmuSession(sys.argv[1]) as session:
    fmu = session.instantiate({})
    fmu.doStep(0.0, 1e-3)
    print("unpacked in", session.unzip_dir)
"""
FMPY = """
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
description = read_model_description(sys.argv[1])
fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(sys.argv[1]),
                modelIdentifier=description.coSimulation.modelIdentifier)
fmu.instantiate()
print("instantiated")
"""


@pytest.mark.parametrize("name", ["caf\u00e9", "50%", "no#1"])
def test_the_harness_runs_the_fmu_with_tmpdir_that_fmpy_alone_crashes_on(fmu_path, tmp_path, name):
    tmpdir = tmp_path / name
    tmpdir.mkdir()
    env = dict(os.environ, TMPDIR=str(tmpdir))
    plain = subprocess.run([sys.executable, "-c", FMPY, str(fmu_path)], env=env, capture_output=True, text=True,
                           timeout=300)
    assert plain.returncode == -signal.SIGSEGV, (plain.returncode, plain.stdout, plain.stderr)
    harness = subprocess.run([sys.executable, "-c", HARNESS, str(fmu_path)], env=env, capture_output=True,
                             text=True, timeout=300)
    assert harness.returncode == 0, harness.stderr
    folder = harness.stdout.split("unpacked in ", 1)[1].strip()
    # (the unpacked folder lies in the process's own folder, which lies in the first safe fallback)
    assert is_safe_folder(folder) and str(Path(folder).parents[1]) in FALLBACKS, folder


def test_safe_paths_are_those_the_uri_keeps_plus_the_space():
    assert is_safe_folder("/tmp/a b/c-d_e.f~g/0")
    for bad in ("/tmp/caf\u00e9", "/tmp/50%", "/tmp/a#b", "/tmp/a+b", "/tmp/a:b", "relative/path"):
        assert not is_safe_folder(bad), bad


def test_the_system_temporary_folder_is_used_when_it_is_safe(tmp_path):
    assert unpack_root([str(tmp_path), "/tmp"]) == str(tmp_path)


def test_no_safe_writable_folder_is_refused_naming_each_candidate(tmp_path):
    unsafe = tmp_path / "caf\u00e9"
    unsafe.mkdir()
    missing = tmp_path / "missing"
    with pytest.raises(ValueError) as refused:
        unpack_root([str(unsafe), str(missing)])
    message = str(refused.value)
    assert f"{str(unsafe)!r}: a character other than ASCII letters" in message
    assert f"{str(missing)!r}: not a writable folder" in message
    assert "set TMPDIR" in message


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_stop_signal_during_the_removal_waits_until_the_folder_is_gone(tmp_path, monkeypatch, signum):
    # The process's folder is removed as the process ends; Ctrl-C (or SIGTERM) then must not stop the removal
    # half-way: the signal arrives while the first file is deleted, the whole folder goes, and only then does
    # the signal take effect (here: the test's own handler records it).
    folder = tmp_path / "process"
    for k in range(5):
        (folder / f"sub{k}").mkdir(parents=True)
        (folder / f"sub{k}" / "file").write_text("x")
    real_unlink, seen = os.unlink, []

    def unlink_with_a_signal(path, *args, **kwargs):
        if not seen:
            seen.append("signal sent")
            os.kill(os.getpid(), signum)
        return real_unlink(path, *args, **kwargs)

    monkeypatch.setattr(os, "unlink", unlink_with_a_signal)
    delivered = []
    previous = signal.signal(signum, lambda number, frame: delivered.append(folder.exists()))
    try:
        unpack.remove_folder(str(folder))
    finally:
        signal.signal(signum, previous)
    assert seen == ["signal sent"] and delivered == [False] and not folder.exists()
