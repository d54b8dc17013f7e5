"""The report folder being written: Markdown text, PNG figures, tables and the CSV file behind each.

Numbers enter the prose only through :meth:`Report.n`, which formats a computed value and records the
text it produced (``summary.json`` lists them), so a test can check that every number in a sentence of
``report.md`` was computed.  Tables carry their values to CSV unformatted.

Figures are drawn last, all at once (:meth:`Report.draw_figures`), in worker processes when there are
several: Matplotlib draws on one core, and the report's figures take about 10 s of it.  The figures with the
most data go first (a figure's data rows stand for its drawing time: the two largest take about a third), so
that no long drawing starts when the other workers are nearly done.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Callable, List, Sequence, Set, Tuple

import numpy as np
from tqdm import tqdm

from ..studies.worker_pool import map_in_workers


def _cell(value, spec: str) -> str:
    """A table cell: numbers by ``spec``, NaN and None as 'n/a', anything else as text."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if isinstance(value, (int, float, np.floating)) and not isinstance(value, bool) and spec:
        return format(float(value), spec)
    return str(value).replace("|", "/")


INTERVAL = "["
"""A column spec starting with this (``"[.4g"``) holds an interval (value, low, high): one Markdown cell
"value [low, high]" by the rest of the spec, three CSV columns (the name, then its low and high)."""


def _markdown_cell(value, spec: str) -> str:
    if spec.startswith(INTERVAL):
        v, lo, hi = (_cell(x, spec[1:]) for x in value)
        return f"{v} [{lo}, {hi}]"
    return _cell(value, spec)


def _csv_value(value):
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else value


def _draw(draw: Callable[[Path], object], path: Path) -> None:
    draw(path)


class Report:
    """Writes ``report.md`` with its figures and CSV files into ``out_dir``."""

    def __init__(self, out_dir: Path):
        self.out_dir = out_dir
        self.lines: List[str] = []
        self.figures: List[str] = []
        self.tables: List[str] = []
        self.data: List[str] = []
        self.numbers: Set[str] = set()
        self.pending: List[Tuple[int, Callable[[Path], object], Path]] = []   # (data rows, draw, PNG path)

    def n(self, value: float, spec: str = ".4g") -> str:
        """A computed number for the prose, formatted by ``spec`` (and recorded)."""
        text = format(value, spec)
        self.numbers.add(text.lstrip("+"))
        return text

    def ns(self, values: Sequence[float], spec: str = "g") -> str:
        """Computed numbers as a comma-separated list."""
        return ", ".join(self.n(v, spec) for v in values)

    def heading(self, text: str, level: int = 2) -> None:
        self.lines += ["#" * level + " " + text, ""]

    def paragraph(self, *sentences: str) -> None:
        self.lines += [" ".join(s for s in sentences if s), ""]

    def csv(self, name: str, header: Sequence[str], rows: Sequence[Sequence]) -> str:
        filename = f"{name}.csv"
        with (self.out_dir / filename).open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            writer.writerows([[_csv_value(v) for v in row] for row in rows])
        return filename

    def figure(self, name: str, draw: Callable[[Path], object], caption: str, header: Sequence[str],
               rows: Sequence[Sequence]) -> None:
        """Write the data of ``name``.png to ``name``.csv and embed both; ``draw(path)`` draws the PNG when
        :meth:`draw_figures` runs (``draw`` a module-level function or a partial of one: it may travel to a
        worker process)."""
        png = f"{name}.png"
        self.pending.append((len(rows), draw, self.out_dir / png))
        data = self.csv(name, header, rows)
        self.figures.append(png)
        self.data.append(data)
        self.lines += [f"![{caption}]({png})", "", f"*{caption}* Data: [{data}]({data}).", ""]

    def table(self, name: str, caption: str, columns: Sequence[Tuple[str, str]], rows: Sequence[Sequence]) -> None:
        """A Markdown table (cells by each column's format spec, :data:`INTERVAL` for an interval) and its raw
        values in ``name``.csv."""
        header = [c for c, _ in columns]
        wide = [c for name_, spec in columns for c in ((name_, f"{name_} low", f"{name_} high")
                                                       if spec.startswith(INTERVAL) else (name_,))]
        data = self.csv(name, wide, [[x for v, (_, spec) in zip(row, columns)
                                      for x in (v if spec.startswith(INTERVAL) else (v,))] for row in rows])
        self.tables.append(data)
        self.lines += [f"**{caption}** Data: [{data}]({data}).", "",
                       "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        self.lines += ["| " + " | ".join(_markdown_cell(v, spec) for v, (_, spec) in zip(row, columns)) + " |"
                       for row in rows]
        self.lines.append("")

    def draw_figures(self, workers: int = 1, progress: bool = False) -> None:
        """Draw every figure not drawn yet, in ``workers`` processes (1: in this one), with a progress bar;
        the figures with the most data rows first."""
        ordered, self.pending = sorted(self.pending, key=lambda job: -job[0]), []
        jobs = [(draw, path) for _, draw, path in ordered]
        workers = min(workers, len(jobs))
        bar = tqdm(total=len(jobs), desc="figures", disable=not progress, unit="figure")
        try:
            if workers > 1:
                map_in_workers(_draw, jobs, workers, bar.update)
            else:
                for job in jobs:
                    _draw(*job)
                    bar.update()
        finally:
            bar.close()

    def write(self, summary: dict) -> None:
        """Draw the figures still to be drawn (in this process), then write report.md and summary.json
        (with the numbers the prose carries)."""
        self.draw_figures()
        summary["prose_numbers"] = sorted(self.numbers)
        (self.out_dir / "report.md").write_text("\n".join(self.lines) + "\n")
        (self.out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
