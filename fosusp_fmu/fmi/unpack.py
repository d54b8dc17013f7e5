"""Unpack an FMU into a folder whose path pythonfmu FMUs can find their resources under.

fmpy passes an FMU its resources as a ``file:`` URI (``Path.as_uri()``), which percent-encodes every
character but ASCII letters, digits, ``-._~`` and ``/``.  pythonfmu 0.7.0's library decodes only
``%20`` (a space) and then looks for its Python code under the still-encoded path: it does not find it
and the host process dies (SIGSEGV, measured for ``+ @ , = : ; ! ' & $ ( [ ? % #`` and non-ASCII
letters in a folder name).  The harness therefore unpacks into a folder of the system's temporary
folder (``TMPDIR``) only when that path has none of those characters, and otherwise into the first safe
one of :data:`FALLBACKS`; the folder's own name (``tempfile.mkdtemp``) is safe by construction.

Every unpacked folder (and the process's copy of its FMU, :func:`~fosusp_fmu.fmi.fmu_choice.process_fmu`) lies in
one folder per process tree, :func:`process_folder`, which the process that made it removes when it ends
(normally, by an exception, after Ctrl-C; :mod:`multiprocessing`'s exit hook, which runs in the main process and
in every worker process that ends normally).  Forked workers inherit their parent's folder, so the parent's
exit removes what a worker it terminated left; a spawned worker (Dask, a spawn pool) makes and removes its own.
The removal holds Ctrl-C and SIGTERM back until it is done (:func:`remove_folder`): one arriving as the process
ends would otherwise stop it half-way and leave part of the folder behind.
"""
from __future__ import annotations

import multiprocessing.util
import os
import re
import shutil
import signal
import tempfile
import threading
from pathlib import Path
from typing import Optional, Sequence

from fmpy import extract

__all__ = ["FALLBACKS", "SAFE_PATH", "is_safe_folder", "process_folder", "remove_folder", "unpack", "unpack_root"]

SAFE_PATH = re.compile(r"/[A-Za-z0-9._~/ -]*")
"""An absolute path whose ``file:`` URI pythonfmu 0.7.0 decodes correctly."""

FALLBACKS = ("/tmp", "/var/tmp", "/dev/shm")
"""Where to unpack when the system's temporary folder has a path pythonfmu cannot decode."""


def is_safe_folder(path: str) -> bool:
    """Whether pythonfmu's FMUs find their resources when unpacked under the absolute ``path``."""
    return SAFE_PATH.fullmatch(path) is not None


def unpack_root(candidates: Optional[Sequence[str]] = None) -> str:
    """The first writable folder with a safe path among ``candidates`` (default: the system's temporary
    folder, then :data:`FALLBACKS`); a ValueError naming each candidate and why it was passed over if none."""
    if candidates is None:
        candidates = (tempfile.gettempdir(), *FALLBACKS)
    reasons = []
    for folder in candidates:
        folder = os.path.abspath(folder)
        if not is_safe_folder(folder):
            reasons.append(f"{folder!r}: a character other than ASCII letters, digits, space and -._~/")
        elif not (os.path.isdir(folder) and os.access(folder, os.W_OK | os.X_OK)):
            reasons.append(f"{folder!r}: not a writable folder")
        else:
            return folder
    raise ValueError("no folder to unpack a pythonfmu FMU into (its library cannot decode such a path): "
                     + "; ".join(reasons) + "; set TMPDIR to a writable folder whose path has only ASCII "
                     "letters, digits, space and -._~/")


_PROCESS_FOLDER: Optional[str] = None


def process_folder() -> str:
    """This process tree's folder under :func:`unpack_root`, made on the first call and removed (with all it
    holds) when the process that made it ends."""
    global _PROCESS_FOLDER
    if _PROCESS_FOLDER is None or not os.path.isdir(_PROCESS_FOLDER):
        _PROCESS_FOLDER = tempfile.mkdtemp(prefix="fosusp-", dir=unpack_root())
        # a finaliser runs only in the process that registered it (a forked worker leaves its parent's folder)
        multiprocessing.util.Finalize(None, remove_folder, args=(_PROCESS_FOLDER,), exitpriority=0)
    return _PROCESS_FOLDER


def remove_folder(path: str) -> None:
    """Remove the folder ``path`` with all it holds (nothing if it is gone), with Ctrl-C and SIGTERM held back
    until it is: a stop signal meanwhile is recorded and raised again right after (on the main thread, where
    Python handles signals; elsewhere the folder is removed as it is)."""
    caught = []
    held = {}
    if threading.current_thread() is threading.main_thread():
        held = {number: signal.signal(number, lambda signum, frame: caught.append(signum))
                for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        shutil.rmtree(path, ignore_errors=True)
    finally:
        for number, handler in held.items():
            signal.signal(number, handler if handler is not None else signal.SIG_DFL)
        if caught:
            signal.raise_signal(caught[0])


def unpack(fmu: Path) -> str:
    """Extract ``fmu`` into a new folder in :func:`process_folder`; the folder's path."""
    return extract(str(fmu), unzipdir=tempfile.mkdtemp(prefix="unpacked-", dir=process_folder()))
