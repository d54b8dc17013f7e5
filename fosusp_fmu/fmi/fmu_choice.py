"""Which FMU the harness runs: the native FMU by default, the pythonfmu FMU or a prebuilt file on request.

Both FMUs are packagings of one model core and give the same numbers bit for bit (tests/test_native_fmu.py);
the native one runs a step in a fraction of the time (benchmarks/results/native.md), so the studies, the
optimiser and the command line use it.  ``FOSUSP_FMU`` in the environment chooses otherwise:

* ``native`` (or unset): ``dist/SAFOIBSuspensionNative.fmu``, rebuilt when its sources changed;
* ``pythonfmu``: ``dist/SAFOIBSuspension.fmu``, rebuilt when its sources changed;
* a path: that FMU file as it is (a pinned build, another version).

A long run (a GA, a report) must not mix two models when ``fmu_src/`` changes and ``dist/`` is rebuilt
meanwhile: :func:`process_fmu` copies the chosen FMU once per process, and every session and worker of
the process (and its forked workers) uses the copy.
"""
from __future__ import annotations

import atexit
import os
import shutil
import tempfile
from pathlib import Path
from typing import Optional

from ..packaging.pythonfmu_fmu import ensure_fmu
from ..packaging.native_fmu import ensure_native_fmu

VARIABLE = "FOSUSP_FMU"
CHOICES = {"native": ensure_native_fmu, "pythonfmu": ensure_fmu}


def chosen_fmu() -> Path:
    """The FMU ``FOSUSP_FMU`` names (see the module), built or rebuilt first where it is one of ours."""
    value = os.environ.get(VARIABLE, "").strip() or "native"
    if value in CHOICES:
        return CHOICES[value]()
    path = Path(value)
    if not path.is_file():
        raise FileNotFoundError(f"{VARIABLE} = {value!r} is neither 'native', 'pythonfmu' nor an FMU file")
    return path


_PROCESS_FMU: Optional[Path] = None


def process_fmu() -> Path:
    """The FMU this process works with: a private copy of :func:`chosen_fmu`'s, made on the first call."""
    global _PROCESS_FMU
    if _PROCESS_FMU is None:
        chosen = chosen_fmu()
        folder = Path(tempfile.mkdtemp(prefix="fosusp-fmu-"))
        atexit.register(shutil.rmtree, folder, True)
        _PROCESS_FMU = Path(shutil.copy2(chosen, folder / chosen.name))
    return _PROCESS_FMU
