"""The model core under gcc's sanitizers: no memory error, no undefined behaviour, no data race.

``tests/c_host/core_sanitize.c`` drives the core (compiled into it from ``fmu_src/safoib_core/*.c``) through
model.h on two threads at once: every memory kind and valve, every kind of step a master makes, states saved
and restored (an exact memory with no interval included), refusals.  It is built with
``-fsanitize=address,undefined`` and with ``-fsanitize=thread`` and must exit 0 with nothing on stderr.
gcc and its sanitizer runtimes come with Debian's gcc package (CI has them); elsewhere the test is skipped,
naming what is missing.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "fmu_src"))
from safoib_core.sources import HERE, SOURCES, source_digest  # noqa: E402

DRIVER = Path(__file__).resolve().parent / "c_host" / "core_sanitize.c"
SANITIZERS = {"address,undefined": ["-fsanitize=address,undefined", "-fno-sanitize-recover=all"],
              "thread": ["-fsanitize=thread"]}


def build(kind: str, folder: Path) -> Path:
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc is not installed (the sanitizer builds need gcc and its sanitizer runtimes)")
    program = folder / f"core_sanitize_{kind.replace(',', '_')}"
    command = [gcc, "-std=c11", "-g", "-O1", "-fno-omit-frame-pointer", "-ffp-contract=off", *SANITIZERS[kind],
               f'-DFOSUSP_SOURCE_DIGEST="{source_digest()}"', "-DFOSUSP_API=", f"-I{HERE}",
               str(DRIVER), *map(str, SOURCES), "-o", str(program), "-lm", "-lpthread"]
    proc = subprocess.run(command, capture_output=True, text=True)
    if proc.returncode != 0 and "cannot find" in proc.stderr and "san" in proc.stderr:
        pytest.skip(f"gcc has no {kind} sanitizer runtime here: {proc.stderr.strip()[:200]}")
    assert proc.returncode == 0, proc.stderr
    return program


@pytest.mark.parametrize("kind", sorted(SANITIZERS))
def test_the_core_runs_clean_under_the_sanitizers(kind, tmp_path):
    program = build(kind, tmp_path)
    environment = {**os.environ, "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0",
                   "UBSAN_OPTIONS": "print_stacktrace=1:halt_on_error=1", "TSAN_OPTIONS": "halt_on_error=1"}
    proc = subprocess.run([str(program)], capture_output=True, text=True, env=environment, timeout=600)
    if kind == "thread" and "FATAL: ThreadSanitizer: unexpected memory mapping" in proc.stderr:
        pytest.skip("ThreadSanitizer cannot run with this kernel's address-space layout (ASLR)")
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr[-4000:]
    assert "every call answered as documented" in proc.stdout
