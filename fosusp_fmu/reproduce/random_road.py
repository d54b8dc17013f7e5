"""Random-road studies (the paper's Figures 13-15 and Tables 2-3), returned as data, per model column.

Every SA-FOIB of a sweep runs through the FMU on the column's common road realisation; the P-FOIB
with the same b_max is known exactly (:func:`fosusp_fmu.analytical.random_rms`) and also runs through
the FMU on that realisation, so that an SA-FOIB is compared with it by paired batches (common random
numbers) and the intervals can be checked against the exact values; so do the traditional suspension
and the paper's P-FOIB.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Dict, List, Tuple

from ..analytical import random_rms
from ..indices import INDICES, IndexRMS
from ..indices.control_variate import controlled_batch_mean
from ..roads import RandomRoad
from ..suspension import Suspension
from .models import ModelColumn
from .runs import RoadRun, Runs
from .settings import CAPTIONS, CONFIDENCE, Settings
from ..indices.intervals import Interval

SWEEPS = (("Figure 13", "mu"), ("Figure 14", "lambda_max"), ("Figure 15", "lambda_min"))
"""The random-road figures and their swept parameters (Tables 2 and 3 are Figures 14 and 15 as tables)."""
PAIRED = ("Figure 14", "Figure 15")
"""The figures whose SA-FOIB the paper compares with the P-FOIB (their P-FOIB counterparts run too)."""


def exact_rms(s: Suspension, road: RandomRoad) -> IndexRMS:
    """Exact stationary RMS of a linear suspension on ``road``'s spectrum: the same for every realisation
    (seed), so one computation serves them all (cached; a few milliseconds of quadrature each)."""
    return _spectrum_rms(s, replace(road, seed=0))


@lru_cache(maxsize=None)
def _spectrum_rms(s: Suspension, road: RandomRoad) -> IndexRMS:
    return random_rms(s, road)


@dataclass(frozen=True)
class RoadSweep:
    """One random-road figure in one model column: SA-FOIB runs over the values, the P-FOIB with each one's
    b_max exact and (figures in :data:`PAIRED`) through the FMU on the same road, for paired comparisons."""

    figure: str
    column: str
    parameter: str
    values: Tuple[float, ...]
    suspensions: List[Suspension]
    runs: List[RoadRun]
    passive_exact: List[IndexRMS]
    passive_runs: List[RoadRun]

    @property
    def controlled(self) -> List[Dict[str, Interval]]:
        """Each SA-FOIB's RMS by the control variate, with its interval (empty for a figure without P-FOIB
        runs): its P-FOIB counterpart's batch mean squares on the same record are the control, their exact
        values known (:func:`fosusp_fmu.indices.control_variate.controlled_batch_mean`; no extra run)."""
        return [{n: _controlled_rms(run, passive, exact, n) for n in INDICES}
                for run, passive, exact in zip(self.runs, self.passive_runs, self.passive_exact)]


def _controlled_rms(run: RoadRun, passive: RoadRun, exact: IndexRMS, index: str) -> Interval:
    """The control-variate RMS of ``index`` of ``run`` with ``passive`` (exact RMS ``exact``) as the control."""
    e = controlled_batch_mean(run.record.mean_squares[index], [passive.record.mean_squares[index]],
                              [getattr(exact, index) ** 2], CONFIDENCE)
    return Interval(e.rms, *e.rms_interval)


@dataclass(frozen=True)
class RandomRoadStudy:
    """The random-road figures of one column, and the traditional and P-FOIB runs beside their exact RMS."""

    column: ModelColumn
    sweeps: Dict[str, RoadSweep]
    references: Dict[str, Tuple[Suspension, RoadRun, IndexRMS]]


def _passive_counterpart(s: Suspension) -> Suspension:
    """The P-FOIB with the SA-FOIB's b_max (λmin does not act on it, so it is zeroed)."""
    return s.with_(lambda_min=0.0).passive()


def random_road_study(column: ModelColumn, settings: Settings, runs: Runs) -> RandomRoadStudy:
    """Figures 13-15 / Tables 2-3 in ``column``, all FMU runs as one batch."""
    plan = {}
    for figure, parameter in SWEEPS:
        base = column.baseline.with_(**CAPTIONS[figure].fixed, control=1)
        values = settings.road_values[parameter]
        plan[figure] = (parameter, values, [base.with_(**{parameter: float(v)}) for v in values])
    references = {"traditional": column.traditional, "P-FOIB": column.p_foib}
    passive = [_passive_counterpart(s) for figure in PAIRED for s in plan[figure][2]]
    everything = [s for *_, cases in plan.values() for s in cases] + list(references.values()) + passive
    linear = [_passive_counterpart(s) for *_, cases in plan.values() for s in cases] + list(references.values())
    exact = {s: exact_rms(s, column.road) for s in dict.fromkeys(linear)}
    done = dict(zip(everything, runs.road(everything, column.road, settings.batches, settings.batch_length,
                                          spectra=False)))
    sweeps = {figure: RoadSweep(figure, column.name, parameter, tuple(values), cases, [done[s] for s in cases],
                                [exact[_passive_counterpart(s)] for s in cases],
                                [done[_passive_counterpart(s)] for s in cases] if figure in PAIRED else [])
              for figure, (parameter, values, cases) in plan.items()}
    return RandomRoadStudy(column, sweeps, {name: (s, done[s], exact[s]) for name, s in references.items()})
