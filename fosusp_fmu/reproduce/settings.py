"""What the reproduction studies compute: the paper's caption parameters and our resolution choices.

The caption parameters (:data:`CAPTIONS`) are the values the paper's figure captions name; every
study takes its fixed parameters and its reference curves from there, so the report, the claims
table and the tests read one source.  Where a caption is evidently a misprint it is corrected here
and the correction is stated in the report (:attr:`Caption.correction`).

The resolution (:class:`Settings`: record lengths, batches, sweep sizes, GA size) is ours: the paper
gives no road speed, record length, step or noise convention.  :data:`FULL` is sized for a full report
in under a minute on a 2-CPU machine, :data:`QUICK` for continuous integration (about 25 s).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, Mapping, Optional, Tuple

import numpy as np

from ..design.controlled_objective import ESTIMATORS
from ..design.problem import PAPER_OBJECTIVE_TERMS as GA_TERMS
from ..indices.control_variate import batches_for
from ..indices.intervals import CONFIDENCE   # the confidence level of every interval in the report


@dataclass(frozen=True)
class Caption:
    """The parameters one of the paper's figures or tables is drawn at, as its caption states them.

    ``fixed`` holds the parameters the caption fixes, ``swept`` the name of the varied parameter and
    ``values`` the values the caption lists (None where it lists none: then :class:`Settings` chooses),
    ``passive_references`` the P-FOIB inertance ratios of the reference curves the caption names.
    ``printed`` holds the values the printed caption gives where they are evidently a misprint, and
    ``correction`` says in words why the value in ``fixed`` is used instead (empty: nothing corrected).
    """

    figure: str
    text: str
    fixed: Mapping[str, float]
    swept: str
    values: Optional[Tuple[float, ...]] = None
    passive_references: Tuple[float, ...] = ()
    printed: Mapping[str, float] = field(default_factory=dict)
    correction: str = ""


TYPO = ("the swept λmin must not exceed λmax, and without an inerter there is nothing to switch; the "
        "caption's own P-FOIB reference and the text's unoptimised SA-FOIB have the value used")
"""Why λmax = 0 in the captions of Figures 10 and 15 and Table 3 must be a misprint."""

CAPTIONS: Dict[str, Caption] = {c.figure: c for c in (
    Caption("Figure 2", "P-FOIB, different inertance-to-mass ratios (μ = 1.7)", {"mu": 1.7}, "lambda_max"),
    Caption("Figure 3", "P-FOIB, different fractional orders (λ = 0.05)", {"lambda_max": 0.05}, "mu"),
    Caption("Figure 7", "analytical against numerical solution (λmax = 0.02, λmin = 0.01)",
            {"lambda_max": 0.02, "lambda_min": 0.01, "mu": 1.7}, "frequency"),
    Caption("Figure 8", "SA-FOIB, different fractional orders (λmax = 0.2, λmin = 0.1)",
            {"lambda_max": 0.2, "lambda_min": 0.1}, "mu"),
    Caption("Figure 9", "SA-FOIB, different λmax (λmin = 0, μ = 1.7; P-FOIB λ = 0, 0.01, 0.05, 0.1)",
            {"lambda_min": 0.0, "mu": 1.7}, "lambda_max", (0.01, 0.05, 0.1), (0.0, 0.01, 0.05, 0.1)),
    Caption("Figure 10", "SA-FOIB, different λmin (μ = 1.7; P-FOIB λ = 0 and 0.1)",
            {"lambda_max": 0.1, "mu": 1.7}, "lambda_min", (0.0, 0.01, 0.05, 0.08), (0.0, 0.1), {"lambda_max": 0.0},
            TYPO),
    Caption("Figure 11", "low- and high-frequency resonance peaks against λmax (μ = 1.7)",
            {"lambda_min": 0.0, "mu": 1.7}, "lambda_max"),
    Caption("Figure 12", "low- and high-frequency resonance peaks against λmin (μ = 1.7)",
            {"lambda_max": 0.1, "mu": 1.7}, "lambda_min"),
    Caption("Figure 13", "random-road RMS against μ (λmax = 0.1, λmin = 0)",
            {"lambda_max": 0.1, "lambda_min": 0.0}, "mu"),
    Caption("Figure 14", "random-road RMS against λmax (μ = 1.7, λmin = 0)",
            {"mu": 1.7, "lambda_min": 0.0}, "lambda_max"),
    Caption("Figure 15", "random-road RMS against λmin (μ = 1.7)", {"mu": 1.7, "lambda_max": 0.1},
            "lambda_min", printed={"lambda_max": 0.0}, correction=TYPO),
    Caption("Table 2", "RMS against λmax (μ = 1.7, λmin = 0)", {"mu": 1.7, "lambda_min": 0.0}, "lambda_max"),
    Caption("Table 3", "RMS against λmin (μ = 1.7)", {"mu": 1.7, "lambda_max": 0.1}, "lambda_min",
            printed={"lambda_max": 0.0}, correction=TYPO),
)}
"""The paper's captions, by figure or table."""

HARMONIC_FREQUENCIES = np.geomspace(0.1, 25.0, 500)
"""Frequencies [Hz] of the analytical curves (exact response, averaging): the paper's 0.1-25 Hz."""
PEAK_PARAMETER_POINTS = 41
"""Points of the analytical peak curves of Figures 11-12 over each parameter range."""
HARMONIC_AMPLITUDE = 0.01
"""Road amplitude X0 [m] of the harmonic FMU runs (the AVS law is homogeneous: gains do not depend on it)."""
ROAD_STEP = 1e-3
"""Communication step [s] of the random-road runs."""
TRANSIENT = 5.0
"""Start-up time [s] left out of every random-road RMS and PSD."""
ROAD_SEED = 0
"""Seed of the road realisation every random-road run shares (common random numbers)."""
SECOND_ROAD_SEED = 2
"""Seed of the second realisation on which every random-road verdict is checked again (the design
studies' independent records take the next seed of each: 1 and 3)."""
LARGEST_PAPER_RATIO = 0.2
"""The largest inertance-to-mass ratio any of the paper's captions names (Figure 8's λmax)."""


def paper_uses(parameters: Mapping[str, float]) -> bool:
    """Whether the paper's figures use a point like this one: no ratio beyond :data:`LARGEST_PAPER_RATIO`,
    and a switching SA-FOIB never at λmin = λmax (where the valve no longer switches).  Points of our
    sweeps beyond these are ours: they are marked, and no verdict rests on them."""
    lam_max, lam_min = parameters.get("lambda_max", 0.0), parameters.get("lambda_min", 0.0)
    switching = parameters.get("control", 0) == 1
    return lam_max <= LARGEST_PAPER_RATIO + 1e-12 and not (switching and lam_min >= lam_max)
EXCERPT = 3.0
"""Length [s] of the time-series excerpt of Figure 17."""
PSD_MAX_FREQUENCY = 25.0
"""Upper end [Hz] of the PSD data."""
PSD_BANDS = ((0.1, 1.0), (1.0, PSD_MAX_FREQUENCY))
"""Frequency bands [Hz] of the Figure 18 claim, [low, high): the paper's 'below 1 Hz' and the rest of our
PSD range.  A bin belongs to a band by its exact frequency k / T (T the PSD segment), not by the float
frequency the spectrum returns (0.0999999999999666 for 0.1)."""
GA_SEED = 0
"""Seed of the GA's own random generator."""
PAPER_SIZE_GA_POPULATION = 50
"""The GA's population at the paper's size: the paper sets it "through the MATLAB Genetic Algorithm Toolbox"
without printing it, and that toolbox's default for up to five variables is 50."""
PAPER_SIZE_GA_GENERATIONS = 20
"""Generations of the GA at the paper's size: the paper's GA converged at its 18th iteration; two more show
whether ours has."""


@dataclass(frozen=True)
class Settings:
    """The resolution of the studies (ours; the paper gives none of these).

    ``harmonic_frequencies``: FMU sweep frequencies [Hz] of the SA-FOIB harmonic checks;
    ``mu_values``: the fractional orders of Figures 3 and 8 (their captions list none);
    ``lambda_values``: the P-FOIB ratios of Figure 2; ``road_values``: the swept values of
    Figures 13-15 / Tables 2-3; ``batches`` x ``batch_length`` [s]: the random-road record after the
    transient, split into batches for the confidence intervals; ``ga_*``: the GA's population,
    generations and its record (``ga_batches`` x ``ga_batch_length``), ``ga_estimator`` how a design's J is
    estimated from it (:data:`fosusp_fmu.design.controlled_objective.ESTIMATORS`; the control variate makes
    its own batches of at least 5 s, which ``ga_batches`` must match).
    """

    name: str
    harmonic_frequencies: Tuple[float, ...]
    mu_values: Tuple[float, ...]
    lambda_values: Tuple[float, ...]
    road_values: Mapping[str, Tuple[float, ...]]
    batches: int
    batch_length: float
    psd_segment: float
    ga_population: int
    ga_generations: int
    ga_batches: int
    ga_batch_length: float
    ga_estimator: str = "plain"

    def __post_init__(self) -> None:
        if self.ga_estimator not in ESTIMATORS:
            raise ValueError(f"ga_estimator = {self.ga_estimator!r} is not allowed; allowed: "
                             f"{', '.join(map(repr, ESTIMATORS))}")
        window = self.ga_batches * self.ga_batch_length
        if self.ga_estimator == "control variate" and self.ga_batches != batches_for(window, len(GA_TERMS)):
            raise ValueError(f"ga_batches = {self.ga_batches!r} of {self.ga_batch_length!r} s is not allowed with the "
                             f"control variate; its estimator cuts the {window:g} s into "
                             f"{batches_for(window, len(GA_TERMS))} batches")

    @property
    def road_duration(self) -> float:
        """Simulated time [s] of one random-road run of the studies: transient plus the batches."""
        return TRANSIENT + self.batches * self.batch_length

    @property
    def ga_duration(self) -> float:
        """Simulated time [s] of one GA evaluation."""
        return TRANSIENT + self.ga_batches * self.ga_batch_length

    def describe(self) -> dict:
        """JSON-friendly description (for summary.json)."""
        return {"name": self.name, "harmonic_frequencies_hz": [round(f, 6) for f in self.harmonic_frequencies],
                "mu_values": list(self.mu_values), "lambda_values": list(self.lambda_values),
                "road_values": {k: list(v) for k, v in self.road_values.items()},
                "road_step_s": ROAD_STEP, "transient_s": TRANSIENT, "batches": self.batches,
                "batch_length_s": self.batch_length, "road_duration_s": self.road_duration,
                "road_seed": ROAD_SEED, "psd_segment_s": self.psd_segment, "confidence": CONFIDENCE,
                "ga_population": self.ga_population, "ga_generations": self.ga_generations,
                "ga_batches": self.ga_batches, "ga_batch_length_s": self.ga_batch_length, "ga_seed": GA_SEED,
                "ga_estimator": self.ga_estimator}


ROAD_VALUES = {"mu": (1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0),
               "lambda_max": (0.01, 0.05, 0.1, 0.15, 0.2, 0.3),
               "lambda_min": (0.0, 0.01, 0.05, 0.08, 0.1)}
"""Swept values of Figures 13-15 (Tables 2-3): λmax and λmin include the values of Figures 9-10."""

FULL = Settings(
    name="full", harmonic_frequencies=tuple(np.geomspace(0.5, 20.0, 24)),
    mu_values=(1.2, 1.4, 1.6, 1.8, 2.0), lambda_values=(0.0, 0.05, 0.1, 0.2, 0.3),
    road_values=ROAD_VALUES, batches=10, batch_length=10.0, psd_segment=10.0,
    ga_population=PAPER_SIZE_GA_POPULATION, ga_generations=PAPER_SIZE_GA_GENERATIONS, ga_batches=4, ga_batch_length=10.0)
"""The report's resolution: 24 sweep frequencies (the FMU markers of Figures 7-10; the claims read the FMU's
runs at the peaks), 100 s records in 10 batches, the GA at the paper's size (population 50, 20 generations)
on 45 s records (40 s after the transient, in 4 batches) with the plain estimator: the control variate's interval of J
on 35 s records was wider than the plain one's on 45 s for each of the four designs measured, and on 65 s it
was about the plain one's on 100 s (benchmarks/results/controlled_objective.md).

Measured on the idle 2-CPU machine (benchmarks/results/reproduce_full.md): 41 s wall and 76 s of CPU in all,
of which the two design studies (each a GA at the paper's size and the compared suspensions) take 20 s wall and
38 s of CPU."""

QUICK = Settings(
    name="quick", harmonic_frequencies=tuple(np.geomspace(0.7, 16.0, 9)),
    mu_values=(1.2, 1.6, 2.0), lambda_values=(0.0, 0.1, 0.3),
    road_values={"mu": (1.2, 1.6, 2.0), "lambda_max": (0.01, 0.1, 0.3), "lambda_min": (0.0, 0.05, 0.1)},
    batches=4, batch_length=5.0, psd_segment=5.0,
    ga_population=6, ga_generations=3, ga_batches=2, ga_batch_length=5.0)
"""The CI version: 9 sweep frequencies, 3 values per parameter, 20 s records in 4 batches, a tiny GA."""
