"""The reproduction report: the reference paper's studies, run through our model and checked claim by claim.

:func:`reproduce` runs the studies (one module per group of the paper's figures, each returning data),
judges the paper's claims on that data (:mod:`.claims`) and lays everything out (:mod:`.layout`) as
``report.md`` with one PNG and one CSV per figure, one CSV per table, ``claims.csv`` and
``summary.json`` (files, settings, wall and CPU time per study, key numbers).

The studies:

* :mod:`.harmonic`: Figures 2-3 (P-FOIB), 7 (averaging against the FMU), 8-12 (SA-FOIB and its peaks), and
  the fitted FMU peaks of every SA-FOIB curve a claim reads, in every model column.
* :mod:`.random_road`: Figures 13-15 and Tables 2-3, with batch-means intervals (:mod:`fosusp_fmu.indices.intervals`).
* :mod:`.design`: Figures 16-18 and Table 4: the GA, the retuned passive damper, the compared suspensions.
* :mod:`.parameter_match`: a plausible parameter set for the paper's traditional row, the second column.

What they stand on: :mod:`.settings` (the captions' parameters, the full and quick resolutions),
:mod:`.models` (the two model columns), :mod:`.runs` (the FMU runs they share, and the study clock),
and the batch-means and paired intervals of :mod:`fosusp_fmu.indices.intervals`.  Above them:

* :mod:`.claims`: the claims, one module per kind of rule with its tolerances (harmonic peaks,
  random-road comparisons, the paper's printed numbers, its optimisation, PSD bands, the averaging
  method), the judging pieces they share, the tolerances' measurement and the claims table;
* :mod:`.layout`: one module per section of ``report.md``, written through :mod:`.report` (the report
  folder: text, figures, tables and their CSV files).

No module of the package imports the package itself: each imports the modules it uses, and this file
imports them all.
"""
from __future__ import annotations

import hashlib
import os
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Optional

from ..studies.batch import default_workers
from ..fmi.fmu_choice import process_fmu
from ..design.optimisation import jsonable
from . import layout
from .claims import COLUMNS, Data, build_claims, measure
from .claims.harmonic_peaks import exact_peak_checks, peak_cases
from .design import design_study
from .harmonic import fit_fmu_peaks, harmonic_studies
from .models import DEFAULTS
from .parameter_match import match_parameters
from .random_road import random_road_study
from .report import Report
from .runs import Runs, StudyClock
from .settings import CAPTIONS, FULL, QUICK, SECOND_ROAD_SEED

__all__ = ["reproduce", "FULL", "QUICK"]


def _key_numbers(match, design, claims) -> dict:
    """The numbers summary.json keeps for a quick look: the matched set, the GA results, the verdicts."""
    return {
        "matched_parameters": match.column.describe(),
        "ga_optimum": {name: {"design": s.ga.designs()[0], "J_ga_record": s.ga_record_objective.as_list(),
                              "objective": {k: v.as_list() for k, v in s.objective.items()},
                              "versus_retuned": {k: v.as_list() for k, v in s.versus_retuned.items()},
                              "retuned_c": s.suspensions["retuned passive damper"].c,
                              "beats_retuned": s.beats_retuned} for name, s in design.items()},
        "verdicts": {c.id: [c.verdict, c.verdict_matched] for c in claims},
    }


def reproduce(out_dir: Path, quick: bool = False, workers: Optional[int] = None, progress: bool = True) -> dict:
    """Run every study and write the report folder ``out_dir``; return the summary (also in summary.json).

    ``quick`` selects :data:`QUICK` (for CI) instead of :data:`FULL`; ``workers`` is the number of FMU
    worker processes (default: one per CPU); ``progress`` shows progress bars and one line per study on
    stderr.
    """
    if workers is not None and not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise ValueError(f"workers = {workers!r} is not allowed; it must be an integer >= 1 (or None: one per CPU)")
    start = time.perf_counter()
    load = os.getloadavg()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    settings = QUICK if quick else FULL
    workers = default_workers() if workers is None else workers
    runs = Runs(workers, progress, settings.psd_segment)
    clock = StudyClock()
    match = clock.run("parameter match (ours)", match_parameters, progress)
    columns = {"defaults": DEFAULTS, "matched": match.column}
    family = [m.column(f"matched: {m.name}") for m in match.family]
    fits = clock.run("FMU peaks (every column)", lambda: fit_fmu_peaks(
        [s for c in list(columns.values()) + family for s in peak_cases(c, settings)], runs), progress)
    harmonic = clock.run("Figures 2-3, 7-12 (harmonic)", lambda: harmonic_studies(settings, runs, fits), progress)
    road = {name: clock.run(f"Figures 13-15, Tables 2-3 ({name})", lambda c=c: random_road_study(c, settings, runs),
                            progress) for name, c in columns.items()}
    design = {name: clock.run(f"Figures 16-18, Table 4 ({name})",
                              lambda c=c: design_study(c, settings, runs, workers, progress), progress)
              for name, c in columns.items()}
    second_road = {name: replace(c, name=f"{name}, second road", road=replace(c.road, seed=SECOND_ROAD_SEED))
                   for name, c in columns.items()}
    for c in family + list(second_road.values()):
        road[c.name] = clock.run(f"robustness: {c.name}", lambda c=c: random_road_study(c, settings, runs), progress)
        design[c.name] = clock.run(f"robustness: {c.name}, Table 4",
                                   lambda c=c: design_study(c, settings, runs, workers, progress, with_ga=False),
                                   progress)
    tolerances = measure(harmonic)
    claims = clock.run("claims", lambda: build_claims(Data(settings, harmonic, road, design, tolerances, fits), columns,
                                                   family, second_road), progress)
    design = {name: design[name] for name in columns}
    road = {name: road[name] for name in columns}

    report = Report(out_dir)
    fmu = process_fmu()   # the one FMU every run of this process used, named in the introduction and the timing

    def lay_out() -> None:
        layout.introduction(report, settings, match, columns, fmu.name)
        layout.claims_section(report, claims, tolerances, exact_peak_checks(harmonic.passive), fits, road, design)
        layout.contradictions_section(report, claims)
        layout.harmonic_section(report, harmonic, settings)
        layout.random_road_section(report, road, settings)
        layout.design_section(report, design, settings)
        layout.ours_section(report, match, harmonic)
        report.draw_figures(workers, progress)

    clock.run("report (figures and tables)", lay_out, progress)
    total = round(time.perf_counter() - start, 2)
    layout.timing_section(report, clock.times, workers, total, fmu.name, load)
    summary = jsonable({
        "out_dir": str(out_dir.resolve()), "mode": settings.name, "workers": workers, "load_average_start": load,
        "fmu": {"path": str(fmu), "sha256": hashlib.sha256(fmu.read_bytes()).hexdigest()},
        "report": "report.md", "claims": "claims.csv", "figures": report.figures, "tables": report.tables,
        "figure_data": report.data, "settings": settings.describe(),
        "captions": {k: {"fixed": dict(c.fixed), "values": c.values, "passive_references": c.passive_references,
                         "printed": dict(c.printed), "correction": c.correction} for k, c in CAPTIONS.items()},
        "tolerances": tolerances.describe(), "study_times_s": clock.times, "key_numbers": _key_numbers(match, design, claims),
        "wall_time_s": total,
    })
    report.csv("claims", COLUMNS, [c.row() for c in claims])
    report.write(summary)
    if progress:
        print(f"[fosusp reproduce] report complete in {total:.1f} s", flush=True,  # the caller says where
              file=sys.stderr)
    return summary
