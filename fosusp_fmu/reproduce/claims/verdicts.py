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
* **not reproducible**: the claim needs data our model cannot produce.

Four labels are no verdict on the paper's findings and stay outside the tallies:

* **fit target**: a matched-column row that is the parameter fit's own target;
* **paper contradicts itself**: a row that sets two of the paper's own statements against each other (no
  data of ours decides it);
* **stated aim**: a row on what the paper says it aims at, not on what it finds (the row says whether
  its result reaches the aim);
* **not run**: a study we did not run at the paper's size (the row says why).
"""
from __future__ import annotations

from typing import Iterable, Optional, Sequence

AGREES, IN_DIRECTION, IN_PART, DIFFERS, UNRESOLVED, NOT_REPRODUCIBLE = (
    "agrees", "agrees in direction, not in size", "differs in part", "differs", "not resolved", "not reproducible")
FIT_TARGET, SELF_CONTRADICTION, STATED_AIM, NOT_RUN = ("fit target", "paper contradicts itself", "stated aim",
                                                       "not run")
EVIDENCE = (AGREES, IN_DIRECTION, IN_PART, DIFFERS, UNRESOLVED, NOT_REPRODUCIBLE)
"""The verdicts on the paper's findings: the ones the tallies count."""
LABELS = (FIT_TARGET, SELF_CONTRADICTION, STATED_AIM, NOT_RUN)
"""What a row can be labelled instead of a verdict (outside the tallies)."""
VERDICTS = EVIDENCE + LABELS

DEC, INC, VALLEY, HILL, FLAT, OTHER, UNDECIDED = ("decreasing", "increasing", "falls then rises",
                                                   "rises then falls", "flat", "non-monotone", "undecided")
DEC_EVERY, INC_EVERY = "decreasing at every step", "increasing at every step"
SATISFIES = {DEC: {DEC, DEC_EVERY}, INC: {INC, INC_EVERY}}
"""Shapes that are a claimed one (a trend decided at every step is that trend); any other claim: itself."""


def trend_of(shape: str) -> str:
    """The trend a shape is (a trend decided at every step is that trend), to set two shapes side by side."""
    return {DEC_EVERY: DEC, INC_EVERY: INC}.get(shape, shape)
COMPATIBLE = {DEC: {FLAT, UNDECIDED}, INC: {FLAT, UNDECIDED},
              VALLEY: {FLAT, UNDECIDED, DEC, INC}, HILL: {FLAT, UNDECIDED, DEC, INC}}
"""Shapes that leave a claimed shape not resolved (not contradicted): the claimed shape with some of its
changes undecided.  A valley whose rise (or fall) is undecided looks decreasing (increasing); a trend
decided at every step has no room for the other half of a valley, so it contradicts one."""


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
    outcome = [+1 if s in SATISFIES.get(claimed, {claimed}) else
               (0 if s in COMPATIBLE.get(claimed, {FLAT, UNDECIDED}) else -1) for s in found]
    return of_signs(outcome, [1] * len(outcome))


def of_all(signs: Iterable[int], claimed: Iterable[int]) -> str:
    """The verdict of a superlative ("the smallest of the four"): it holds only if every comparison does, so
    one comparison decided against makes it differ, and it is not resolved while one is undecided."""
    outcome = [s * c for s, c in zip(signs, claimed)]
    if not outcome:
        raise ValueError("a claim needs at least one comparison")
    return DIFFERS if any(o < 0 for o in outcome) else (AGREES if all(o > 0 for o in outcome) else UNRESOLVED)


def with_size(direction: str, sizes_within: Sequence[bool]) -> str:
    """Refine a direction verdict by whether each number the paper prints is within our tolerance."""
    if direction == AGREES and not all(sizes_within):
        return IN_DIRECTION
    return direction


def combine(verdicts: Sequence[str]) -> str:
    """One verdict for a claim judged in several parts (each part's verdict by :func:`of_signs`)."""
    for label in (NOT_REPRODUCIBLE, NOT_RUN):
        if any(v == label for v in verdicts):
            return label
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
