"""Numbers as a person types them: plain ASCII decimal notation, and nothing Python would also take.

``float()`` and ``int()`` accept ``1_0``, digits of other scripts (Arabic-Indic ``١٠``), ``infinity``,
``nan`` and padding white space, and ``float()`` turns ``1e400`` into infinity and ``1e-400`` into 0 without
a word.  In an option or a data file such a value is a mistake more often than meant, so options and
profile files take only ``[+-]digits[.digits][e[+-]digits]`` whose value is 0 or a normal double.

Standard library only: packed unchanged into the road FMU beside :mod:`fosusp_fmu.roads.road_profile`.
"""
from __future__ import annotations

import re
import sys

NOTATION = "plain ASCII decimal notation (like 20, -0.5 or 1e-3)"
"""What a number must look like, for messages."""
_DECIMAL = re.compile(r"[+-]?(?P<mantissa>[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INTEGER = re.compile(r"[+-]?[0-9]{1,30}")
SMALLEST = sys.float_info.min
"""The smallest magnitude of a nonzero number (smaller ones lose precision, then become 0)."""
LARGEST = sys.float_info.max
"""The largest magnitude of a number (larger ones become infinity)."""


def decimal_number(text: str) -> float:
    """``text`` as a float; ValueError naming it unless it is in :data:`NOTATION` and its value is 0 or
    between :data:`SMALLEST` and :data:`LARGEST` in magnitude (no overflow to infinity, no underflow)."""
    match = _DECIMAL.fullmatch(text)
    if match is None:
        raise ValueError(f"{text!r} is not a number in {NOTATION}")
    value = float(text)
    overflow = abs(value) > LARGEST
    underflow = abs(value) < SMALLEST and (value != 0.0 or any(c in "123456789" for c in match["mantissa"]))
    if overflow or underflow:
        raise ValueError(f"{text!r} is out of range; a number must be 0 or between {SMALLEST:.4g} and "
                         f"{LARGEST:.4g} in magnitude")
    return value


def decimal_integer(text: str) -> int:
    """``text`` as an int; ValueError naming it unless it is an integer of at most 30 digits in plain ASCII
    decimal notation (no ``_``, no other script's digits, no padding)."""
    if _INTEGER.fullmatch(text) is None:
        raise ValueError(f"{text!r} is not an integer in plain ASCII decimal notation (digits 0-9 only, at most 30)")
    return int(text)
