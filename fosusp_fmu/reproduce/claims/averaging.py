"""The averaging method against the FMU (Figure 7): the paper's claim that its analytical solution is right.

* The averaging claim agrees when the averaging first harmonic is within its stated criterion of the
  FMU's at every sweep frequency.

The criterion (:data:`AVERAGING_TOLERANCE`) is stated, not measured; the FMU sweeps it reads run in the
defaults column only.
"""
from __future__ import annotations

from typing import Optional

from ...indices import INDICES
from ...reporting.plots import INDEX_SHORT as SHORT
from ..models import ModelColumn
from . import verdicts as v
from .judgement import Data, Judgement, Statement, in_words, pct

IN_WORDS = in_words(__doc__)
AVERAGING_TOLERANCE = 0.05
"""Largest relative difference of averaging from the FMU first harmonic for the averaging claim (5 %):
the claim is about the method's use, so its criterion is a stated engineering one."""


def _averaging(d: Data, column: ModelColumn) -> Optional[Judgement]:
    if column.name not in ("defaults", "matched"):
        return None
    tolerance = f"{pct(AVERAGING_TOLERANCE)} (stated criterion)"
    if column.name != "defaults":
        return Judgement("not run (FMU sweeps in the defaults column only)", v.NOT_REPRODUCIBLE, tolerance)
    worst = d.harmonic.averaging.max_difference
    text = "largest |averaging / FMU - 1|: " + ", ".join(
        f"{SHORT[n]} {100 * worst[n]:.2f} % at {d.harmonic.averaging.at_frequency[n]:.3g} Hz" for n in INDICES)
    return Judgement(text, v.AGREES if max(worst.values()) <= AVERAGING_TOLERANCE else v.DIFFERS, tolerance)


CLAIMS = [
    Statement("C08", "Figure 7; Conclusions (1)",
              "the analytical solution is consistent with the numerical solution, which "
              "verifies the effectiveness of the averaging method", "averaging", _averaging),
]
"""The paper's statement of its averaging method, judged by this rule."""
