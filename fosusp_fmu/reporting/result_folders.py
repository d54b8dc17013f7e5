"""Result folders written atomically: complete (with a ``summary.json`` naming every file) or absent.

A :class:`ResultFolder` collects a run's files in a fresh hidden folder beside the destination
(``.<name>.partial-<pid>-XXXX``, on the same file system; a long name is shortened to a digest,
:func:`hidden_stem`) and only :meth:`ResultFolder.commit` moves it
into place, after writing ``summary.json``.  If the run fails or is interrupted the hidden folder is
deleted (with the parent folders made for it, if still empty), so nothing partial is ever left under
the destination's name.  A process killed outright (SIGKILL, a power cut) cannot delete it; the next
run into the same parent folder removes such leftovers, the hidden folders of processes that no longer
exist (:attr:`ResultFolder.removed`).  A full disk while a run writes is reported naming the file by its
place under the destination, not in the hidden folder.

An existing destination is replaced as a whole if it is a previous result of the same command (its
``summary.json`` names the command) or is empty; a result of another command only with ``force``, and
anything else never, so a mistyped ``--out`` cannot delete someone's folder and two runs' files never mix.
"""
from __future__ import annotations

import errno
import glob
import hashlib
import json
import os
import re
import shutil
import signal
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List, Optional

from ..files.reading import load_json, read_text
from ..files.writing import FULL_DISK
from ..fmi.interrupts import GUARD, STOP_SIGNALS

SUMMARY = "summary.json"
SUMMARY_LIMIT = 16 << 20
"""Largest ``summary.json`` read to learn which command wrote a folder [bytes]."""
LONG_NAME = 64
"""A destination whose name is longer than this [bytes] gets hidden folders named by a digest of it (a
hidden folder's name adds about 30 bytes, and a name may have 255 at most)."""


class OutputFolderError(ValueError):
    """The destination cannot take a result (it is a file, a foreign folder, or not writable)."""


def check_destination(final: Path, command: Optional[str] = None, force: bool = False) -> None:
    """Raise :class:`OutputFolderError` unless ``final`` is absent, empty or a previous result folder.

    With ``command``, a previous result of another command (or one whose summary cannot be read) is
    refused too, unless ``force``.
    """
    try:
        os.stat(final)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise OutputFolderError(f"{final} cannot be reached: {exc.strerror} (a loop of symbolic links)") from None
    where = Path(os.path.realpath(final))  # never raises, not even inside a loop of symbolic links
    if where == Path(os.path.realpath(Path.cwd())) or where == Path(where.anchor):
        raise OutputFolderError(f"{final} is the current or the root folder; name a folder of its own for the result")
    if final.is_symlink() or (final.exists() and not final.is_dir()):
        raise OutputFolderError(f"{final} exists and is not a folder")
    if not final.is_dir() or not any(final.iterdir()):
        return
    if not (final / SUMMARY).is_file():
        raise OutputFolderError(f"{final} exists and is not a result folder (it has no {SUMMARY}); "
                                f"choose a new folder or remove it")
    if command is None or force:
        return
    try:
        previous = load_json(read_text(final / SUMMARY, SUMMARY_LIMIT, "a result summary"), final / SUMMARY)["command"]
    except (OSError, ValueError, KeyError, TypeError):  # unreadable, too large, not JSON, not an object
        previous = None
    if previous != command:
        held = f"the result of 'fosusp {previous}'" if isinstance(previous, str) else "a result of unknown origin"
        raise OutputFolderError(f"{final} holds {held}, not of {command}; choose another folder or add --force "
                                f"to replace it")


_HIDDEN = re.compile(r"\.(?P<name>.+)\.(?:partial|old)-(?:(?P<pid>\d+)-)?[^/]*")


def hidden_stem(final: Path) -> str:
    """The name of ``final`` as its hidden folders carry it: the name itself, or for a name longer than
    :data:`LONG_NAME` bytes ``fosusp-`` and 16 hex digits of its SHA-256 (so any valid name works)."""
    name = final.name
    if len(os.fsencode(name)) <= LONG_NAME:
        return name
    return "fosusp-" + hashlib.sha256(os.fsencode(name)).hexdigest()[:16]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_leftovers(final: Path, started: float) -> List[Path]:
    """Delete the hidden folders of earlier runs into ``final`` whose process no longer exists.

    A hidden folder names its process id; one without (an older layout) counts as left over when it is
    older than ``started`` (a time stamp).  Returns what was removed.
    """
    removed = []
    stem = hidden_stem(final)
    for path in final.parent.glob(f".{glob.escape(stem)}.*-*"):
        match = _HIDDEN.fullmatch(path.name)
        if match is None or match["name"] != stem or not path.is_dir() or path.is_symlink():
            continue
        pid = match["pid"]
        stale = not _alive(int(pid)) if pid is not None else path.stat().st_mtime < started
        if stale and int(pid or 0) != os.getpid():
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed


class ResultFolder:
    """A result being written into a hidden folder; :meth:`commit` moves it to ``final`` (see module doc).

    Use as a context manager: leaving the block without :meth:`commit` (an exception, Ctrl-C) deletes
    the hidden folder.
    """

    def __init__(self, final: Path, command: Optional[str] = None, force: bool = False):
        self.final = Path(final)
        self.command, self.force = command, force
        check_destination(self.final, command, force)
        started = time.time()
        parent = self.final.parent.absolute()
        self._made = [folder for folder in (parent, *parent.parents) if not folder.exists()]  # deepest first
        try:
            self.final.parent.mkdir(parents=True, exist_ok=True)
            self.removed = remove_leftovers(self.final, started)
            self.work = Path(tempfile.mkdtemp(prefix=f".{hidden_stem(self.final)}.partial-{os.getpid()}-",
                                              dir=self.final.parent))
            umask = os.umask(0o022)
            os.umask(umask)
            self.work.chmod(0o777 & ~umask)  # mkdtemp's folder is private; a result folder is not
        except OSError as exc:
            self._remove_made()
            raise OutputFolderError(f"cannot write into {self.final.parent}: {exc.strerror}") from None
        self.files: List[str] = []
        self.committed = False

    def path(self, name: str) -> Path:
        """Where to write the file ``name`` (recorded for the summary's file list)."""
        if name not in self.files:
            self.files.append(name)
        return self.work / name

    def commit(self, summary: Dict[str, Any]) -> Dict[str, Any]:
        """Write ``summary.json`` (with ``out`` and ``files`` added) and move the folder into place.

        Returns the summary as written.  The move cannot be interrupted by Ctrl-C or SIGTERM half-way.
        """
        GUARD.check()  # an interrupted run keeps nothing, even if the interrupt was swallowed on the way
        summary = {**summary, "out": str(self.final), "files": sorted(self.files + [SUMMARY])}
        (self.work / SUMMARY).write_text(json.dumps(summary, indent=2) + "\n")
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, set(STOP_SIGNALS))
        try:
            check_destination(self.final, self.command, self.force)
            old: Optional[Path] = None
            if self.final.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{hidden_stem(self.final)}.old-{os.getpid()}-",
                                            dir=self.final.parent))
                os.replace(self.final, old / "result")
            os.replace(self.work, self.final)
            self.committed = True
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        return summary

    def discard(self) -> None:
        """Delete the hidden folder and the parent folders made for it (nothing is left of this run)."""
        if not self.committed:
            shutil.rmtree(self.work, ignore_errors=True)
            self._remove_made()

    def _remove_made(self) -> None:
        """Remove the parent folders this run made, deepest first, while they are empty."""
        for folder in self._made:  # only while empty: another run may have written there meanwhile
            try:
                folder.rmdir()
            except OSError:
                return

    def __enter__(self) -> "ResultFolder":
        return self

    def __exit__(self, kind, exc, traceback) -> None:
        self.discard()
        if isinstance(exc, OSError) and exc.errno in FULL_DISK:  # named as the result's file, not the hidden one
            raise OSError(exc.errno, exc.strerror, str(self._shown(exc.filename))) from None

    def _shown(self, filename) -> Path:
        """The file a user knows for ``filename`` (in the hidden folder, or unnamed): under ``final``."""
        try:
            return self.final / Path(filename).relative_to(self.work)
        except (TypeError, ValueError):  # no file named, or one outside the hidden folder
            return Path(filename) if filename is not None else self.final
