"""Matplotlib figures for the reproduction report (Agg backend: no display needed).

Almost every figure of the report shows the three performance indices side by side, so there is one
general helper, :func:`index_figure`: a grid with one column per index (BA, SDD, WDL; or any outputs
named) and one row per :class:`Row`, each row a set of :class:`Curve` objects over a common x quantity.
Two rules keep every figure readable: an axis asked to be logarithmic is drawn linear when its data
span less than a decade (:data:`LOG_SPAN`; log ticks on a few per cent of range say nothing), and each
row's legend sits outside its panels, so it never covers data.

The panels are placed by fixed margins in inches (:data:`MARGINS`), room for the legends measured, not by
Matplotlib's constrained layout: that layout measures every tick label of every panel twice before the
figure is drawn, which was a third of the report's drawing time; our panels all carry the same kinds of
labels, so their room is known in advance.  For the same reason a log axis has minor grid lines at 2 and 5
times each power of ten (:data:`MINOR_SUBS`), not at every integer multiple (each is a tick object to lay
out).  The helpers only draw: the numbers come from the studies in :mod:`fosusp_fmu.reproduce`, which also write every plotted array to
CSV (the GA convergence plot is :func:`fosusp_fmu.design.report.plot_convergence`).
"""
from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Optional, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.ticker import LogLocator  # noqa: E402

from ..indices import INDICES  # noqa: E402

INDEX_TITLES = {"body_acceleration": "body acceleration (BA)",
                "suspension_deflection": "suspension deflection (SDD)",
                "wheel_dynamic_load": "wheel dynamic load (WDL)"}
"""Panel titles of the three indices."""
INDEX_SHORT = {"body_acceleration": "BA", "suspension_deflection": "SDD", "wheel_dynamic_load": "WDL"}
"""Short index names, used with a row title."""

STYLES = {"line": dict(linestyle="-", marker=""), "dashed": dict(linestyle="--", marker=""),
          "dotted": dict(linestyle=":", marker=""), "markers": dict(linestyle="", marker="o", markersize=4),
          "linemarkers": dict(linestyle="-", marker="o", markersize=4)}
"""Named line styles a :class:`Curve` can ask for."""
LOG_SPAN = 10.0
"""A logarithmic axis is kept only where the data's largest positive value exceeds this times the smallest."""
MINOR_SUBS = (2.0, 5.0)
"""Where a logarithmic axis has its minor ticks and grid lines: at these multiples of each power of ten."""
MARGINS = {"left": 1.05, "edge": 0.15, "bottom": 0.6, "column_gap": 1.15, "row_gap": 0.85, "shared_row_gap": 0.45,
           "title_line": 0.24, "panel_title": 0.3, "legend_gap": 0.12, "below_gap": 0.6}
"""The figures' margins [in]: left of the first column (its y tick labels and y label), at the right, top and
(under a legend there) bottom edges, below the last row (x tick labels and x label); between
columns (the next panel's y labels) and rows (x labels and the next panel's title; rows sharing their x axis
show no x labels but the last row's); per line of the title,
and for the first row's panel titles; between a panel and a legend right of it, and from a panel's bottom
edge to a legend below it."""


@dataclass(frozen=True)
class Curve:
    """One labelled curve per index: ``y[index]`` over ``x`` (indices missing from ``y`` are not drawn); a
    reference drawn behind others can be semi-transparent (``alpha`` < 1)."""

    label: Optional[str]
    x: np.ndarray
    y: Mapping[str, np.ndarray]
    style: str = "line"
    color: Optional[str] = None
    width: float = 1.3
    alpha: float = 1.0


@dataclass(frozen=True)
class Row:
    """A row of panels (one per index or output) sharing an x quantity, with per-panel y labels.

    ``logx`` and ``logy`` ask for logarithmic axes (kept only where the data span a decade, see
    :data:`LOG_SPAN`); ``hlines`` and ``vlines`` draw a horizontal and a vertical reference line per index, ``panel_notes`` a
    short text (an RMS, say) after the panel's title, ``shade = (x0, x1, label)`` a grey band (a start-up
    transient).
    """

    curves: Sequence[Curve]
    xlabel: str
    ylabels: Mapping[str, str]
    logx: bool = False
    logy: bool = False
    title: str = ""
    hlines: Mapping[str, float] = field(default_factory=dict)
    panel_notes: Mapping[str, str] = field(default_factory=dict)
    shade: Optional[Tuple[float, float, str]] = None
    vlines: Mapping[str, float] = field(default_factory=dict)


def _draw(ax, curve: Curve, name: str) -> None:
    if name in curve.y:
        ax.plot(curve.x, curve.y[name], label=curve.label, color=curve.color, linewidth=curve.width,
                alpha=curve.alpha, **STYLES[curve.style])


def index_figure(path: Path, rows: Sequence[Row], title: str, vertical: bool = False,
                 names: Sequence[str] = INDICES) -> Path:
    """Save a grid of panels, one column per name in ``names`` (default the three indices) and one row
    per :class:`Row` (transposed if ``vertical``: then several rows are columns side by side sharing each
    index's y axis, so their amplitudes compare at a glance).

    The legend of each row is drawn once, outside its panels: right of the row (or, ``vertical``, right
    of the column's first panel, or below the column when another column follows).  Returns ``path``.
    """
    with plt.rc_context({"axes.formatter.useoffset": False}):  # tick labels show the values themselves
        return _index_figure(path, rows, title, vertical, list(names))


def time_series_figure(path: Path, time: np.ndarray, runs: Mapping[str, Mapping[str, np.ndarray]],
                       names: Sequence[str], units: Mapping[str, str], title: str = "",
                       notes: Optional[Mapping[str, str]] = None, transient: float = 0.0) -> Path:
    """Save the time series of one or more runs on one time grid: one panel per name in ``names``, one column
    per run (the first in colour, the others in grey, labelled by their keys in ``runs``) sharing each name's
    y axis, so no run hides under another.  ``units[name]`` labels the y axes, ``notes`` (an RMS, say) goes
    after the first run's panel titles, and ``transient`` > 0 shades the start-up left out of the indices.
    Returns ``path``."""
    first = next(iter(runs), None)
    shade = (0.0, transient, "start-up (not in the RMS)") if transient > 0 else None
    labels = {n: f"{n} [{units.get(n) or '-'}]" for n in names}
    rows = [Row([Curve(label, time, {n: y[n] for n in names if n in y}, color="C0" if label == first else "0.4",
                       width=0.8)], "time [s]", labels, title=label if len(runs) > 1 else "",
                panel_notes=dict(notes or {}) if label == first else {}, shade=shade)
            for label, y in runs.items()]
    return index_figure(path, rows, title, vertical=True, names=names)


def result_figure(path: Path, results, names: Sequence[str] = INDICES, title: str = "",
                  transient: float = 0.0) -> Path:
    """Save the time series of a run's :class:`~fosusp_fmu.fmi.result.Result` (or of several on the same grid,
    a mapping of labels to results, side by side): one panel per output in ``names`` with its unit.  Raises
    KeyError naming the outputs a result lacks and ValueError for results on different time grids."""
    runs = {"run": results} if hasattr(results, "units") else dict(results)
    if not runs:
        raise ValueError("result_figure needs a result or a mapping of labels to results; it got none")
    first = next(iter(runs.values()))
    for label, result in runs.items():
        missing = [n for n in names if n not in result]
        if missing:
            raise KeyError(f"result_figure: result {label!r} has no output {', '.join(map(repr, missing))}; it has "
                           + ", ".join(repr(n) for n in result if n != "time"))
        if not np.array_equal(result["time"], first["time"]):
            raise ValueError(f"result_figure: result {label!r} is on another time grid than the first; plot results "
                             f"of the same road samples together")
    return time_series_figure(path, first["time"], runs, names, {n: first.unit(n) for n in names}, title,
                              transient=transient)


def _scale(log: bool, values: Sequence[np.ndarray]) -> str:
    """'log' if asked for and the positive finite values span at least :data:`LOG_SPAN`, else 'linear'."""
    if not log:
        return "linear"
    data = np.concatenate([np.asarray(v, dtype=float).ravel() for v in values]) if values else np.array([])
    data = data[np.isfinite(data) & (data > 0.0)]
    return "log" if data.size and data.max() >= LOG_SPAN * data.min() else "linear"


def _legend(axes: Sequence, vertical: bool, below: bool = False):
    """One legend for the panels ``axes`` of a row (labels in drawing order, each once), outside them: right of
    the row (``vertical``: of its first panel), or ``below`` its last panel (a column of panels with another
    column right of it).  Returns it (None: no labelled curve)."""
    handles: dict = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    if handles and below:
        return axes[-1].legend(list(handles.values()), list(handles), fontsize=7, loc="upper center", ncol=2,
                               bbox_to_anchor=(0.5, -0.35), borderaxespad=0.0)
    if handles:
        anchor = axes[0] if vertical else axes[-1]
        return anchor.legend(list(handles.values()), list(handles), fontsize=7, loc="upper left",
                             bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return None


def _index_figure(path: Path, rows: Sequence[Row], title: str, vertical: bool, names: Sequence[str]) -> Path:
    n = len(rows)
    shape = (len(names), n) if vertical else (n, len(names))
    size = ((10.5 if n == 1 else 7.0) * n, 3.0 * len(names) + (1.2 if n > 1 else 0.0)) if vertical else \
        (4.7 * len(names) + 3.0, 3.9 * n)
    fig, axes = plt.subplots(*shape, figsize=size, squeeze=False, sharex="col" if vertical else False,
                             sharey="row" if vertical and n > 1 else False)
    legends = []
    for r, row in enumerate(rows):
        panels = []
        for i, name in enumerate(names):
            ax = axes[i, r] if vertical else axes[r, i]
            panels.append(ax)
            for curve in row.curves:
                _draw(ax, curve, name)
            if name in row.hlines:
                ax.axhline(row.hlines[name], color="0.5", linewidth=0.8, linestyle="-.")
            if row.shade is not None:
                ax.axvspan(row.shade[0], row.shade[1], color="0.92", zorder=0, label=row.shade[2] if i == 0 else None)
            if name in row.vlines:
                ax.axvline(row.vlines[name], color="0.3", linewidth=0.8, linestyle="-.")
            drawn = [c for c in row.curves if name in c.y]
            _set_scales(ax, _scale(row.logx, [c.x for c in drawn]), _scale(row.logy, [c.y[name] for c in drawn]))
            ax.set_ylabel(row.ylabels[name])
            if not vertical or i == len(names) - 1:
                ax.set_xlabel(row.xlabel)
            short, full = INDEX_SHORT.get(name, name), INDEX_TITLES.get(name, name)
            panel = f"{short}: {row.title}" if row.title else full
            ax.set_title(f"{panel}: {row.panel_notes[name]}" if name in row.panel_notes else panel, fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
        legends.append(_legend(panels, vertical, below=vertical and n > 1))
    title = textwrap.fill(title, int(11 * size[0]))
    fig.suptitle(title, y=1.0 - MARGINS["edge"] / size[1], va="top")
    _place(fig, axes, [legend for legend in legends if legend is not None], title.count("\n") + 1,
           below=vertical and n > 1, shared_x=vertical)
    return _save(fig, path)


def _set_scales(ax, xscale: str, yscale: str) -> None:
    """The axis scales, with the minor ticks of a log axis at :data:`MINOR_SUBS`."""
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)
    for axis, scale in ((ax.xaxis, xscale), (ax.yaxis, yscale)):
        if scale == "log":
            axis.set_minor_locator(LogLocator(subs=MINOR_SUBS))


def _place(fig, axes: np.ndarray, legends: Sequence, title_lines: int, below: bool, shared_x: bool) -> None:
    """Place the grid of panels ``axes`` by :data:`MARGINS` and the room the legends take: right of the grid,
    as wide as the widest legend there, or (``below``) under it, as high as the highest, each legend then
    moved to :data:`MARGINS`' distance below its panel.  ``shared_x``: the rows share their x axes."""
    width, height = fig.get_size_inches()
    renderer = fig.canvas.get_renderer()
    sizes = [legend.get_window_extent(renderer) for legend in legends]
    right, bottom = MARGINS["edge"], MARGINS["bottom"]
    if below:
        bottom = max([bottom] + [MARGINS["below_gap"] + box.height / fig.dpi + MARGINS["edge"] for box in sizes])
    else:
        right += max([0.0] + [MARGINS["legend_gap"] + box.width / fig.dpi for box in sizes])
    top = MARGINS["edge"] + title_lines * MARGINS["title_line"] + MARGINS["panel_title"]
    rows, columns = axes.shape
    row_gap = MARGINS["shared_row_gap" if shared_x else "row_gap"]
    panel_width = (width - MARGINS["left"] - right - (columns - 1) * MARGINS["column_gap"]) / columns
    panel_height = (height - top - bottom - (rows - 1) * row_gap) / rows
    if panel_width <= 0.0 or panel_height <= 0.0:
        raise ValueError(f"a {width:g} x {height:g} in figure of {rows} x {columns} panels leaves them no room beside "
                         f"its margins and legends ({right:.2f} in right, {bottom:.2f} in below)")
    fig.subplots_adjust(left=MARGINS["left"] / width, right=1.0 - right / width, bottom=bottom / height,
                        top=1.0 - top / height, wspace=MARGINS["column_gap"] / panel_width,
                        hspace=row_gap / panel_height)
    for legend in legends:
        if below:
            legend.set_bbox_to_anchor((0.5, -MARGINS["below_gap"] / panel_height))
        else:
            legend.set_bbox_to_anchor((1.0 + MARGINS["legend_gap"] / panel_width, 1.0))


def _save(fig, path: Path) -> Path:
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def convergence_figure(path: Path, series: Mapping[str, tuple], reference: Mapping[str, float], title: str) -> Path:
    """Best and mean objective per generation for several runs (``series[label] = (generation, best,
    mean)``), with reference levels (``reference[label] = value``) stated in the panel rather than drawn,
    so a level far from the runs' J does not squeeze them into a corner of the axis."""
    fig, ax = plt.subplots(1, 1, figsize=(10.0, 4.5), layout="constrained")
    for i, (label, (gens, best, mean)) in enumerate(series.items()):
        ax.plot(gens, best, "o-", color=f"C{i}", label=f"{label}: best")
        ax.plot(gens, mean, "s--", color=f"C{i}", alpha=0.6, label=f"{label}: mean (feasible)")
    if reference:
        ax.text(0.99, 0.97, "\n".join(f"{label}: J = {value:.4f}" for label, value in reference.items()),
                transform=ax.transAxes, ha="right", va="top", fontsize=8,
                bbox=dict(boxstyle="round", facecolor="white", edgecolor="0.7"))
    ax.set_xlabel("generation")
    ax.set_ylabel("J")
    ax.grid(True, alpha=0.3)
    _legend([ax], vertical=False)
    fig.suptitle(textwrap.fill(title, 100), fontsize=10)
    return _save(fig, path)
