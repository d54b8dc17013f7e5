"""What a claim rule reads and returns, shared by the harmonic and random-road rules (:mod:`.claims`)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict, Optional, Sequence

from ..design_problem import PAPER_OPTIMUM
from . import harmonic as hs
from .design import DesignStudy
from .models import ModelColumn
from .random_road import RandomRoadStudy
from .settings import Settings
from .tolerances import Tolerances

PAPERS_DESIGN_TEXT = "the paper's design (" + ", ".join(f"{k} {x:g}" for k, x in PAPER_OPTIMUM.items()) + ")"
OURS_TEXT = "our GA optimum (under our objective)"


@dataclass(frozen=True)
class Judgement:
    """What one rule finds in one column: the text with the numbers, the verdict, the tolerance applied."""

    text: str
    verdict: str
    tolerance: str


@dataclass(frozen=True)
class Data:
    """What the rules read: settings, the harmonic studies, the measured tolerances and the road and design
    studies of every column by name (the two primary columns and their robustness variants)."""

    settings: Settings
    harmonic: hs.HarmonicStudies
    road: Dict[str, RandomRoadStudy]
    design: Dict[str, DesignStudy]
    tolerances: Tolerances


Rule = Callable[[Data, ModelColumn], Optional[Judgement]]
"""A rule: a judgement of one column, or None where the column lacks the data (a variant without GA)."""


def pct(x: float) -> str:
    """A relative value as a percentage with three significant figures."""
    return f"{100 * x:.3g} %"


def fmt(values: Sequence[float]) -> str:
    """A sequence of values as a → chain."""
    return " → ".join(f"{x:.4g}" for x in values)


def paper_design(rule: Rule) -> Rule:
    """Mark a rule as one about the paper's optimised SA-FOIB, judged on the paper's design."""
    rule.comparator = PAPERS_DESIGN_TEXT
    return rule


def our_optimum(rule: Rule) -> Rule:
    """Mark a rule as one of ours, judged on our GA optimum."""
    rule.comparator = OURS_TEXT
    return rule


def comparator(rule: Rule) -> str:
    """Which optimised design a rule reads ('' for a rule about none)."""
    return getattr(rule, "comparator", "")
