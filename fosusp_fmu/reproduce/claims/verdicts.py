"""How one comparison and one claim are decided: three outcomes per comparison, a small set of verdicts.

Every comparison a claim names (one peak against another, one RMS against another, one trend) is
*decided as claimed* (+1 against the claimed sign), *decided against* (-1) or *not resolved* (0): a
difference within its tolerance, or a paired interval containing zero, is not resolved, never counted
as an equality.  A claim's verdict follows from its comparisons:

* **agrees**: every comparison decided as claimed (and, where the paper prints a number, ours is within
  the tolerance of it);
* **agrees in direction, not in size**: every comparison decided as claimed, but a number the paper
  prints lies outside our value's tolerance;
* **differs in part**: some comparisons decided as claimed, some decided against;
* **differs**: some decided against, none decided as claimed;
* **not resolved**: none decided against, some not resolved;
* **not reproducible**: the claim needs data we do not produce.

A matched-column row that is the parameter fit's own target is labelled **fit target** and counted as
no evidence.
"""
from __future__ import annotations

from typing import Iterable, Optional, Sequence

AGREES, IN_DIRECTION, IN_PART, DIFFERS, UNRESOLVED, NOT_REPRODUCIBLE, FIT_TARGET = (
    "agrees", "agrees in direction, not in size", "differs in part", "differs", "not resolved",
    "not reproducible", "fit target")
VERDICTS = (AGREES, IN_DIRECTION, IN_PART, DIFFERS, UNRESOLVED, NOT_REPRODUCIBLE, FIT_TARGET)
EVIDENCE = VERDICTS[:-1]
"""The verdicts that count as evidence about the paper (all but the fit's own target)."""

DEC, INC, VALLEY, HILL, FLAT, OTHER, UNDECIDED = ("decreasing", "increasing", "falls then rises",
                                                   "rises then falls", "flat", "non-monotone", "undecided")
COMPATIBLE = {DEC: {FLAT, UNDECIDED}, INC: {FLAT, UNDECIDED},
              VALLEY: {FLAT, UNDECIDED, DEC, INC}, HILL: {FLAT, UNDECIDED, DEC, INC}}
"""Shapes that leave a claimed shape not resolved (not contradicted): the claimed shape with some of its
changes within the tolerance.  A valley whose rise (or fall) is not resolved looks decreasing (increasing)."""


def decide(difference: float, tolerance: float) -> int:
    """+1 or -1 when ``difference`` lies beyond +- ``tolerance``, 0 (not resolved) within it."""
    if not tolerance >= 0.0:
        raise ValueError(f"tolerance = {tolerance!r} is not allowed; it must be a number >= 0")
    return 0 if abs(difference) <= tolerance else (1 if difference > 0.0 else -1)


def of_signs(signs: Iterable[int], claimed: Iterable[int]) -> str:
    """The verdict of comparisons whose decided signs are ``signs`` against the ``claimed`` signs."""
    outcome = [s * c for s, c in zip(signs, claimed)]
    if not outcome:
        raise ValueError("a claim needs at least one comparison")
    held, against = sum(o > 0 for o in outcome), sum(o < 0 for o in outcome)
    if against:
        return IN_PART if held else DIFFERS
    return AGREES if held == len(outcome) else UNRESOLVED


def of_shapes(found: Iterable[str], claimed: str) -> str:
    """The verdict of trends classified as ``found`` against one ``claimed`` shape."""
    outcome = [+1 if s == claimed else (0 if s in COMPATIBLE.get(claimed, {FLAT, UNDECIDED}) else -1)
               for s in found]
    return of_signs(outcome, [1] * len(outcome))


def with_size(direction: str, sizes_within: Sequence[bool]) -> str:
    """Refine a direction verdict by whether each number the paper prints is within our tolerance."""
    if direction == AGREES and not all(sizes_within):
        return IN_DIRECTION
    return direction


def combine(verdicts: Sequence[str]) -> str:
    """One verdict for a claim judged in several parts (each part's verdict by :func:`of_signs`)."""
    if any(v == NOT_REPRODUCIBLE for v in verdicts):
        return NOT_REPRODUCIBLE
    held = any(v in (AGREES, IN_DIRECTION, IN_PART) for v in verdicts)
    against = any(v in (DIFFERS, IN_PART) for v in verdicts)
    if against:
        return IN_PART if held else DIFFERS
    if all(v == AGREES for v in verdicts):
        return AGREES
    return IN_DIRECTION if all(v in (AGREES, IN_DIRECTION) for v in verdicts) else UNRESOLVED


def robustness(primary: str, variants: dict) -> Optional[str]:
    """None when every variant (name -> verdict) gives ``primary``, else what the verdict depends on."""
    changed = {k: v for k, v in variants.items() if v != primary}
    if not changed:
        return None
    return "; ".join(f"{k}: {v}" for k, v in changed.items())
