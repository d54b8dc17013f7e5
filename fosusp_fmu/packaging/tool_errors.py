"""Failures of the build tools that are the file system's: a full disk in the output of pythonfmu's
builder or of zig.

The tools run as child processes and report a full disk in their own words (a Python traceback ending
in ``[Errno 28] No space left on device``, zig's ``error: NoSpaceLeft``); :func:`raise_if_disk_full`
turns such output into the OSError the file system gave, naming the folder being written, so a full
disk is one line naming it instead of the tool's pages of output.
"""
from __future__ import annotations

import errno
import os
from pathlib import Path

FULL_DISK_WORDS = {errno.ENOSPC: ("No space left on device", "NoSpaceLeft"),
                   errno.EFBIG: ("File too large", "FileTooBig"),
                   errno.EDQUOT: ("Disk quota exceeded", "DiskQuota")}
"""Per error number, how Python and zig word it."""


def raise_if_disk_full(output: str, folder: Path) -> None:
    """Raise OSError(ENOSPC, EFBIG or EDQUOT) naming ``folder`` if a tool's ``output`` reports one."""
    for code, words in FULL_DISK_WORDS.items():
        if any(word in output for word in words):
            raise OSError(code, os.strerror(code), str(folder))
