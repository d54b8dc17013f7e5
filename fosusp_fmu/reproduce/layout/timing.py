"""The last section: wall and CPU time per study, the worker count, the load and the FMU."""
from __future__ import annotations

from typing import Dict, Sequence

from ..report import Report


def timing_section(r: Report, times: Dict[str, Dict[str, float]], workers: int, total: float, fmu: str,
                   load: Sequence[float]) -> None:
    r.heading("Time")
    r.table("tab_time", "Wall and CPU time per study.", (("study", ""), ("wall [s]", ".1f"), ("CPU [s]", ".1f")),
            [(k, v["wall_s"], v["cpu_s"]) for k, v in times.items()])
    r.paragraph(f"In all {r.n(total, '.0f')} s with {r.n(workers, 'd')} worker process(es), load average",
                f"{r.ns(load, '.2f')} at the start, from `{fmu}` (its SHA-256 digest is in summary.json).")
