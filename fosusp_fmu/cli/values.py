"""Value checks of the command line's options, as argparse types: each refuses a bad value with a message
naming it and what is allowed (argparse reports it as ``argument --x: ...``, exit status 2).

Numbers are read by :mod:`fosusp_fmu.files.plain_numbers`: plain ASCII decimal notation only, no value that
overflows to infinity or underflows to 0.
"""
from __future__ import annotations

import argparse
import os
from typing import Callable, Optional

from ..files.plain_numbers import decimal_integer, decimal_number

WORKERS_PER_CPU = 4
"""More worker processes than this per CPU only compete for the CPUs (and each holds an FMU): refused."""


def flag(name: str) -> str:
    """The option of a parameter or argument name: ``road_class`` -> ``--road-class``."""
    return "--" + name.replace("_", "-")


def _number(text: str, positive: bool) -> float:
    try:
        value = decimal_number(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if positive and value <= 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a finite number > 0")
    return value


def positive(text: str) -> float:
    """A finite number > 0."""
    return _number(text, positive=True)


def positive_up_to(maximum: float, why: str) -> Callable[[str], float]:
    """A finite number > 0 and <= ``maximum`` (for the reason ``why``)."""
    def parse(text: str) -> float:
        value = positive(text)
        if value > maximum:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a number > 0 and <= {maximum:g}"
                                             f"{why}")
        return value
    return parse


def nonnegative(text: str) -> float:
    """A finite number >= 0."""
    value = _number(text, positive=False)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a finite number >= 0")
    return value


def finite(text: str) -> float:
    """Any finite number."""
    return _number(text, positive=False)


def count(minimum: int, maximum: Optional[int] = None, why: str = "") -> Callable[[str], int]:
    """An integer >= ``minimum`` (and <= ``maximum``, if given, for the reason ``why``)."""
    def parse(text: str) -> int:
        try:
            value = decimal_integer(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be an integer >= {minimum}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be an integer between {minimum} "
                                             f"and {maximum}{why}")
        return value
    return parse


def workers(text: str) -> int:
    """A number of worker processes: 1 to :data:`WORKERS_PER_CPU` per CPU of this machine."""
    cpus = os.cpu_count() or 1
    return count(1, WORKERS_PER_CPU * cpus, f" ({WORKERS_PER_CPU} per CPU; this machine has {cpus})")(text)
