"""Input files read with limits: a regular file only, at most a stated size, UTF-8 text, JSON nested at
most :data:`MAX_JSON_DEPTH` deep.

Without them ``--params /dev/zero`` reads until the machine runs out of memory, a FIFO with no writer
blocks forever, and a JSON document nested 100 000 levels deep ends in a RecursionError.  Every refusal is
an :class:`InputFileError` naming the file and the limit it broke.
"""
from __future__ import annotations

import itertools
import json
import operator
import os
import re
import stat
import sys
from pathlib import Path
from typing import Any, Union

MAX_JSON_DEPTH = 64
"""Deepest nesting of arrays and objects a JSON input may have (a checkpoint nests 7 deep)."""
_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))
_NOT_BRACKETS = re.compile(r'"(?:[^"\\]|\\.)*"|[^"\[\]{}]+', re.DOTALL)
"""Strings and runs of anything but brackets: what :func:`json_depth` removes."""
_DEPTH_STEPS = str.maketrans({"[": "\x02", "{": "\x02", "]": "\x00", "}": "\x00", "\"": None})  # a stray quote: dropped


class InputFileError(ValueError):
    """An input file that is not a regular file, is larger than its limit, is not UTF-8 or nests too deep."""


def size_text(size: int) -> str:
    """A byte count in words: ``1 MiB``, ``64 KiB``, ``512 bytes``."""
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if size >= scale:
            return f"{size / scale:.4g} {unit}"
    return f"{size} bytes"


def read_bytes(path: Union[str, Path], limit: int, what: str) -> bytes:
    """The content of the regular file ``path`` (``what`` it is, for messages), at most ``limit`` bytes.

    A device, FIFO, socket or folder is refused by its type before anything is read (the file is opened
    without blocking, so a FIFO with no writer is refused at once); a larger file is refused naming the
    limit.  OSError (a missing file, no permission) is left to the caller.
    """
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = next((name for test, name in _KINDS if test(info.st_mode)), "not a regular file")
            raise InputFileError(f"{path} is {kind}; give a regular file as {what}")
        os.set_blocking(fd, True)
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(limit + 1)
    finally:
        os.close(fd)
    if len(data) > limit:
        raise InputFileError(f"{path} is larger than {size_text(limit)}, the limit for {what}")
    return data


def read_text(path: Union[str, Path], limit: int, what: str) -> str:
    """:func:`read_bytes` decoded as UTF-8; :class:`InputFileError` if it is not UTF-8 text."""
    try:
        return read_bytes(path, limit, what).decode("utf-8")
    except UnicodeDecodeError:
        raise InputFileError(f"{path} is not a text file (not UTF-8); give {what}") from None


def json_depth(text: str) -> int:
    """How deep arrays and objects nest in the JSON ``text`` (brackets inside strings do not count)."""
    brackets = _NOT_BRACKETS.sub("", text).translate(_DEPTH_STEPS)  # "[" and "{" as chr(2), "]" and "}" as chr(0)
    return max(itertools.accumulate(map(operator.sub, brackets.encode("ascii"), itertools.repeat(1))), default=0)


def load_json(text: str, source: Union[str, Path], max_depth: int = MAX_JSON_DEPTH) -> Any:
    """The JSON document ``text`` read from ``source``; :class:`InputFileError` if it nests deeper than
    ``max_depth`` or holds an integer too long for Python to convert (over 4300 digits),
    json.JSONDecodeError if it is not JSON."""
    depth = json_depth(text)
    if depth > max_depth:
        raise InputFileError(f"{source} nests arrays or objects {depth} levels deep; at most {max_depth} are allowed")
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        raise
    except ValueError:  # int() refuses a literal of more than sys.get_int_max_str_digits() digits
        raise too_long_integer(source) from None


def too_long_integer(source: Union[str, Path]) -> InputFileError:
    """The refusal of a JSON or TOML input holding an integer longer than Python converts."""
    return InputFileError(f"{source} holds an integer of more than {sys.get_int_max_str_digits()} digits, longer "
                          f"than a number can be read from")
