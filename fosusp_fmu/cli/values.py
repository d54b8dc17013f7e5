"""Value checks of the command line's options, as argparse types: each refuses a bad value with a message
naming it and what is allowed (argparse reports it as ``argument --x: ...``, exit status 2).
"""
from __future__ import annotations

import argparse
import math
from typing import Callable


def flag(name: str) -> str:
    """The option of a parameter or argument name: ``road_class`` -> ``--road-class``."""
    return "--" + name.replace("_", "-")


def _number(text: str, positive: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value) or (positive and value <= 0.0):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a finite number"
                                         f"{' > 0' if positive else ''}")
    return value


def positive(text: str) -> float:
    """A finite number > 0."""
    return _number(text, positive=True)


def nonnegative(text: str) -> float:
    """A finite number >= 0."""
    value = _number(text, positive=False)
    if value < 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be a finite number >= 0")
    return value


def finite(text: str) -> float:
    """Any finite number."""
    return _number(text, positive=False)


def count(minimum: int) -> Callable[[str], int]:
    """An integer >= ``minimum``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be an integer >= {minimum}")
        return value
    return parse
