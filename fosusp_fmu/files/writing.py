"""Output files written atomically: a reader (or the next run) sees the old file or the new one, never part.

:func:`write_atomic` writes into a hidden file beside the target, flushes it to the disk and renames it
over the target.  A symbolic link is honoured: the file it points to is replaced and the link kept
(renaming over the link itself would turn it into a regular file and leave its target at the old
content).  Only a regular file is replaced: a device, FIFO or folder at ``path`` is refused (renaming over
``/dev/full`` would replace the device).  A failure (a full disk, a file too large for the file system)
removes the hidden file, keeps the old one, and raises OSError naming the file the caller asked for, so
the message says which one.
"""
from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path
from typing import Union


FULL_DISK = (errno.ENOSPC, errno.EFBIG, errno.EDQUOT)
"""Error numbers of a file system that cannot take more (full, a file too large for it, over quota)."""


def write_atomic(path: Union[str, Path], data: Union[str, bytes]) -> None:
    """Replace the file ``path`` (or the file it links to) by ``data`` (text is written as UTF-8)."""
    target = Path(os.path.realpath(path))
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        info = target.stat()
        if not stat.S_ISREG(info.st_mode):
            raise OSError(errno.EEXIST, "it exists and is not a regular file (a device, FIFO or folder); name a "
                                        "file to write", str(path))
        mode = info.st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=".fosusp-", suffix=".tmp", dir=target.parent)  # short: any name fits
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target)
        tmp = None
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
