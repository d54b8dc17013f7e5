"""The paper's claims about its figures, tables and conclusions, each judged by a rule on our data.

Every claim is quoted briefly with its place in the paper.  Its verdict is computed, never typed: a rule
reads the study data of one model column and returns what our data show (a short text with the numbers),
the tolerance it applied and a verdict (:mod:`.verdicts`: every comparison decided as claimed, decided
against or not resolved).  Every tolerance is measured on the run's own data (:mod:`.tolerances`).  The
rules:

* Trends of harmonic resonance peaks (exact P-FOIB response, averaging SA-FOIB) are classified as
  decreasing, increasing, falls then rises, rises then falls, flat or non-monotone, rises and falls
  (between any two points) within the tolerance of the method counting as none: the exact peaks' grid
  error for a P-FOIB, the averaging method's error against the FMU at the peaks of the claim's figure
  for an SA-FOIB.  A claimed trend agrees when the shape is the claimed one; it is not resolved when the
  shape is the claimed one with some changes within the tolerance (flat, or a valley whose rise is not
  resolved), and differs otherwise.  A comparison between suspensions decides each peak ratio beyond 1 plus or minus the
  sum of the two methods' tolerances.
* Random-road comparisons are paired (common random numbers): two runs on the same road realisation
  differ when the paired interval of their batch mean squares excludes zero; two linear suspensions are
  compared by their exact RMS.  A sweep is a valley (hill) when its minimum (maximum) is interior and
  both ends are decidedly above (below) it, decreasing (increasing) when its last value is decidedly below
  (above) its first and no step is decided the other way, undecided when no difference along it is
  decided.  A minimum is near the paper's fractional order when it lies inside the sweep and a sweep
  value within the stated distance of the paper's order is not decidedly above it.
* Percentages the paper prints are compared with ours as numbers: ours carries its paired interval (a
  single value for exact ones), and the paper's lies within it when the distance is at most the
  interval's half-width plus half the paper's last printed digit.  A change of the claimed sign but
  another size agrees in direction, not in size.  Absolute RMS values agree within the same tolerance.
* Claims about the paper's optimised SA-FOIB are judged on the paper's design (c = 1408.8 N s/m,
  λmax = 0.0407, λmin = 0.0123, μ = 1.79) run in our model; our GA optimum, found under our reading of the
  objective, has its own rows, labelled as ours.
* The PSD claim compares band-power ratios of two suspensions on one record beyond 1 plus or minus the
  PSD tolerance (the error of that ratio for the linear suspensions, Welch against exact).
* The averaging claim agrees when the averaging first harmonic is within its stated criterion of the
  FMU's at every sweep frequency.
* Grid points the paper does not use (a ratio beyond the largest of its captions, a valve that no longer
  switches) are ours: a verdict is judged without them, and the text says when they would change it.
* Every verdict is judged again over the family of matched parameter sets and on a second road
  realisation; where it changes, the table says on what it depends.
"""
from __future__ import annotations

from dataclasses import astuple, dataclass, fields
from typing import Dict, List, Optional, Sequence, Tuple

from . import harmonic_claims as hc
from . import road_claims as rc
from . import verdicts as v
from .harmonic_claims import AVERAGING_TOLERANCE  # noqa: F401  (the report states it)
from .judgement import Data, Judgement, comparator
from .models import ModelColumn
from .road_claims import HIGH_BAND, LOW_BAND, NEAR, PAPER_MINIMA, PSD_BANDS  # noqa: F401  (the report states them)

VERDICTS = v.VERDICTS


@dataclass(frozen=True)
class Claim:
    """One row of the claims table (``*_matched``: the same rule on the matched parameter column)."""

    id: str
    paper_place: str
    paper_claim: str
    our_result: str
    verdict: str
    evidence: str
    our_result_matched: str
    verdict_matched: str
    rule: str
    tolerance: str
    comparator: str
    holds_across_matched_family: str
    holds_on_second_road: str

    def row(self) -> Tuple[str, ...]:
        return astuple(self)

    @property
    def ours(self) -> bool:
        """A row about our own GA optimum, not a statement of the paper."""
        return self.id.startswith("O")


COLUMNS = tuple(f.name for f in fields(Claim))
"""The columns of claims.csv and of the report's claims table."""


# --- evidence and robustness -------------------------------------------------------------------------------
def _evidence(verdict: str, matched: Optional[Judgement], fmu: Optional[Tuple[str, str]]) -> str:
    """One sentence where we do not agree, or where the FMU sweep disagrees with the averaging solution:
    what the matched column (and, for harmonic SA-FOIB trends, the FMU's own peaks) show."""
    fmu_differs = fmu is not None and fmu[1] != verdict
    if verdict == v.AGREES and not fmu_differs:
        return ""
    parts = [f"with the matched parameters the same rule gives '{matched.verdict}'" if matched else ""]
    if fmu is not None:
        parts.append(f"the FMU sweep peaks (at the sweep frequencies, the averaging tolerance) give '{fmu[1]}': {fmu[0]}")
    sentence = "; ".join(p for p in parts if p)
    return sentence[0].upper() + sentence[1:] + "." if sentence else ""


def _holds(primary: Optional[Judgement], variants: Dict[str, Optional[Judgement]]) -> str:
    judged = {k: j.verdict for k, j in variants.items() if j is not None}
    if primary is None or not judged:
        return "n/a"
    depends = v.robustness(primary.verdict, judged)
    return "yes" if depends is None else f"no ({depends})"


def build_claims(data: Data, columns: Dict[str, ModelColumn], family: Sequence[ModelColumn],
                 second_road: Dict[str, ModelColumn]) -> List[Claim]:
    """Every claim, judged in the defaults column (verdict) and the matched column (verdict_matched), and again
    over the ``family`` of other matched sets and on the ``second_road`` of each column (by column name)."""
    rules = hc.rules() + rc.rules()
    claims = []
    for k, (place, quote, kind, rule) in enumerate(rules + rc.our_rules()):
        ours, matched = rule(data, columns["defaults"]), rule(data, columns["matched"])
        spec = next((x for key, x in hc.FMU_EVIDENCE.items() if quote.startswith(key)), None)
        fmu = hc.fmu_trend(data, *spec) if spec else None
        verdict = ours.verdict if ours else v.NOT_REPRODUCIBLE
        family_holds = _holds(matched, {c.name: rule(data, c) for c in family})
        road_holds = "; ".join(f"{name}: {_holds(j, {c.name: rule(data, c)})}" for name, c in second_road.items()
                               for j in [ours if name == "defaults" else matched])
        identifier = f"C{k + 1:02d}" if k < len(rules) else f"O{k - len(rules) + 1}"
        claims.append(Claim(identifier, place, quote, ours.text if ours else "n/a", verdict,
                            _evidence(verdict, matched, fmu), matched.text if matched else "n/a",
                            matched.verdict if matched else v.NOT_REPRODUCIBLE, kind,
                            (ours or matched).tolerance, comparator(rule), family_holds, road_holds))
    return claims


RULES_TEXT = __doc__.split("\n\n", 1)[1]
"""The verdict rules in words (this module's docstring after its first paragraph), for the report."""
