"""Where a subcommand's results go: its ``--out`` folder, written atomically, and its summary on stdout.

An ``--out`` folder is either a complete result with a ``summary.json`` naming every file, or absent
(:mod:`fosusp_fmu.reporting.result_folders`); what the folder cannot take is refused before anything runs.
"""
from __future__ import annotations

import csv
import json
import sys
import tempfile
from pathlib import Path
from typing import Dict

from ..reporting.result_folders import OutputFolderError, ResultFolder, check_destination
from .errors import StdoutError, UsageError


def check_out(args) -> None:
    """Exit 2 if ``--out`` cannot take this command's result (see :func:`fosusp_fmu.reporting.result_folders.check_destination`)."""
    try:
        check_destination(Path(args.out), args.command, args.force)
    except OutputFolderError as exc:
        raise UsageError(f"argument --out: {exc}") from None


def result_folder(args) -> ResultFolder:
    """The hidden work folder of ``--out`` (refusals and leftovers of killed runs reported)."""
    try:
        folder = ResultFolder(Path(args.out), args.command, args.force)
    except OutputFolderError as exc:
        raise UsageError(f"argument --out: {exc}") from None
    if folder.removed:
        print(f"fosusp: removed {len(folder.removed)} folder(s) left by earlier runs that were killed: "
              f"{', '.join(str(path) for path in folder.removed)}", file=sys.stderr)
    return folder


def writable(flag: str, folder: Path) -> None:
    """Exit 2 unless files can be created in ``folder`` (made if missing): checked before any run."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as exc:
        raise UsageError(f"argument {flag}: cannot write into {folder}: {exc.strerror}") from None


def write_csv(path: Path, header, rows) -> None:
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def finish(args, summary: Dict, text: str) -> int:
    """Print the summary (JSON with ``--json``, else the text) and return exit status 0."""
    try:
        print(json.dumps(summary, indent=2) if args.json else text)
        sys.stdout.flush()  # a closed pipe or a full disk shows here, where it is reported, not at exit
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise StdoutError(exc) from None
    return 0
