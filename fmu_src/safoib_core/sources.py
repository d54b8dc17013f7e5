"""The C sources of the model core and their digest (no library needed: the build imports this too).

The compiled library records the digest of the sources it was built from; the loader (:mod:`kernel`)
refuses a library built from other sources, so there is exactly one code path and never a stale one.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

HERE = Path(__file__).resolve().parent
#: compiled together into the core's shared library
SOURCES = tuple(HERE / name for name in ("model.c", "kernel.c", "soe.c"))
#: included by them
HEADERS = tuple(HERE / name for name in ("model.h", "kernel.h"))
#: the library the model core is loaded from (built by ``fosusp build``)
LIBRARY = HERE / "_kernel.so"


def source_digest() -> str:
    """SHA-256 over the names and contents of every source and header of the core."""
    digest = hashlib.sha256()
    for path in SOURCES + HEADERS:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()
