"""A Python process that loaded the FMU exits without pythonfmu 0.7.0's write into freed memory.

The check runs a short harness session (instantiate, three steps, free, close: the unpack folder is
deleted, so the library is mapped from a deleted file) in a subprocess under valgrind's memcheck, twice
at once: as the harness is, and as a control with the exit handler unregistered.  The control must show
the invalid access inside the FMU's library (in ``finalizePythonInterpreter``, called by the library's
destructor), or the check could not detect it; the harness run must show no invalid access at all
(``--error-exitcode``).  One suppression covers valgrind's known false alarm in the dynamic loader
(``strncmp`` over word-aligned reads of a string while reading a library's rpath), which comes before
any FMU code runs.  Skipped when valgrind is not installed.
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys

import pytest

from fosusp_fmu.fmi.pythonfmu_exit import finalize_pythonfmu_libraries, loaded_fmu_libraries

VALGRIND = shutil.which("valgrind")
ERROR_STATUS = 99
SUPPRESSIONS = """{
   dynamic-loader-rpath-strncmp
   Memcheck:Addr8
   fun:strncmp
   fun:is_dst
   ...
}
"""
PROBE = """
import atexit, sys
from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.fmi import pythonfmu_exit

session = FmuSession(sys.argv[1])
fmu = session.instantiate({})
for k in range(3):
    fmu.doStep(k * 1e-3, 1e-3)
fmu.terminate()
session.free(fmu)
session.close()
print("libraries:", pythonfmu_exit.loaded_fmu_libraries())
if sys.argv[2] == "control":
    atexit.unregister(pythonfmu_exit.finalize_pythonfmu_libraries)
"""


def test_the_loaded_fmu_library_is_found_and_finalised_twice_harmlessly(session):
    """The session's library is listed; calling its finaliser early (twice) leaves the FMU usable."""
    library = f"{session.unzip_dir}/binaries/linux64/SAFOIBSuspension.so"
    assert library in loaded_fmu_libraries()
    assert finalize_pythonfmu_libraries() >= 1
    assert finalize_pythonfmu_libraries() >= 1
    fmu = session.instantiate({})   # a new instance re-creates pythonfmu's state
    fmu.doStep(0.0, 1e-3)
    fmu.terminate()
    session.free(fmu)


def invalid_accesses(report: str) -> list:
    """valgrind's invalid-read/-write reports (each as its text) in ``report``."""
    blocks = re.split(r"\n==\d+== \n", report)
    return [block for block in blocks if re.search(r"Invalid (read|write)", block)]


@pytest.mark.skipif(VALGRIND is None, reason="valgrind is not installed (apt-get install valgrind)")
def test_the_harness_exits_without_the_use_after_free_and_the_control_shows_it(fmu_path, tmp_path):
    suppressions = tmp_path / "loader.supp"
    suppressions.write_text(SUPPRESSIONS)
    probe = tmp_path / "probe.py"
    probe.write_text(PROBE)
    command = [VALGRIND, "-q", f"--error-exitcode={ERROR_STATUS}", "--undef-value-errors=no",
               f"--suppressions={suppressions}", sys.executable, str(probe), str(fmu_path)]
    runs = {mode: subprocess.Popen(command + [mode], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            for mode in ("harness", "control")}
    outputs = {mode: (run.communicate()[0], run.returncode) for mode, run in runs.items()}

    control, status = outputs["control"]
    assert "SAFOIBSuspension.so" in control, control       # the library was loaded and listed
    found = invalid_accesses(control)
    assert status == ERROR_STATUS and any("finalizePythonInterpreter" in b and "binaries/linux64/" in b
                                          for b in found), control
    harness, status = outputs["harness"]
    assert "SAFOIBSuspension.so" in harness, harness
    assert invalid_accesses(harness) == [] and status == 0, harness
