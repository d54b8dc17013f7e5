"""The C sources of the model core and their digest (no library needed: the build imports this too).

The compiled library records the digest of the sources it was built from; the loader (:mod:`kernel`)
refuses a library built from other sources, so there is exactly one code path and never a stale one.
"""
from __future__ import annotations

import hashlib
import platform
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
#: compiled together into the core's shared library
SOURCES = tuple(HERE / name for name in ("parameters.c", "memory.c", "model.c", "state.c", "kernel.c", "soe.c"))
#: included by them
HEADERS = tuple(HERE / name for name in ("model.h", "core.h", "kernel.h"))
#: the core's library for each platform the pythonfmu FMU's ``binaries/`` declares (pythonfmu 0.7.0 ships
#: linux64 and win64), all built by ``fosusp build`` and carried by the FMU
LIBRARIES = {"linux64": HERE / "_kernel.so", "win64": HERE / "_kernel.dll"}


def host_platform() -> str:
    """The FMI 2.0 platform name of this process (``linux64``, ``win64``, ``darwin64``, ...)."""
    bits = "64" if sys.maxsize > 2**32 else "32"
    machine = platform.machine().lower()
    if machine not in {"x86_64", "amd64", "i386", "i686", "x86"}:
        return f"{sys.platform}-{machine}"
    return {"linux": "linux", "win32": "win", "darwin": "darwin"}.get(
        "linux" if sys.platform.startswith("linux") else sys.platform, sys.platform) + bits


#: the library the model core is loaded from on this platform (None where the FMU carries none)
LIBRARY = LIBRARIES.get(host_platform())


def source_digest() -> str:
    """SHA-256 over the names and contents of every source and header of the core."""
    digest = hashlib.sha256()
    for path in SOURCES + HEADERS:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()
