"""The figure rules every plot follows: a logarithmic axis only where the data span a decade, and each
row's legend outside its panels (so it covers no data), with every labelled curve in it once."""
from __future__ import annotations

import numpy as np

from fosusp_fmu.reporting import plots
from fosusp_fmu.indices import INDICES


def _drawn(monkeypatch, rows, **kwargs):
    """The figure index_figure would save (kept open instead)."""
    kept = []
    monkeypatch.setattr(plots, "_save", lambda fig, path: kept.append(fig))
    plots.index_figure("unused.png", rows, "title", **kwargs)
    fig = kept[0]
    fig.canvas.draw()
    return fig


def test_a_log_axis_is_kept_over_a_decade_and_made_linear_under_one(monkeypatch):
    x = np.linspace(1.05, 2.0, 8)
    narrow = {n: 2.1 + 0.05 * x for n in INDICES}          # a few per cent: the fig13 case
    wide = {n: np.geomspace(0.1, 50.0, 8) for n in INDICES}  # more than a decade
    fig = _drawn(monkeypatch, [plots.Row([plots.Curve("a", x, narrow)], "mu", {n: n for n in INDICES}, logx=True,
                                         logy=True),
                               plots.Row([plots.Curve("b", np.geomspace(0.5, 20, 8), wide)], "f",
                                         {n: n for n in INDICES}, logx=True, logy=True)])
    first, second = fig.axes[:3], fig.axes[3:6]
    assert all(ax.get_yscale() == "linear" and ax.get_xscale() == "linear" for ax in first)  # 1.05-2: under a decade
    assert all(ax.get_yscale() == "log" and ax.get_xscale() == "log" for ax in second)
    assert plots._scale(True, [np.array([1.0, 9.99])]) == "linear" and plots._scale(True, [np.array([1.0, 10.0])]) == "log"
    assert plots._scale(False, [np.array([1.0, 1e6])]) == "linear"


def test_each_rows_legend_lies_outside_every_panel_and_names_each_curve_once(monkeypatch):
    t = np.linspace(0.0, 1.0, 50)
    curves = [plots.Curve("upper", t, {n: np.sin(5 * t) for n in INDICES}),
              plots.Curve("interval", t, {n: np.sin(5 * t) - 0.1 for n in INDICES}, style="dotted"),
              plots.Curve(None, t, {n: np.sin(5 * t) + 0.1 for n in INDICES}, style="dotted")]
    for vertical in (False, True):
        fig = _drawn(monkeypatch, [plots.Row(curves, "time [s]", {n: n for n in INDICES},
                                             shade=(0.0, 0.2, "start-up"))], vertical=vertical)
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        assert len(legends) == 1
        assert [text.get_text() for text in legends[0].get_texts()] == ["upper", "interval", "start-up"]
        box = legends[0].get_window_extent()
        for ax in fig.axes:
            assert not box.overlaps(ax.get_window_extent()), (vertical, ax.get_title())


def test_panels_can_show_any_outputs(monkeypatch):
    t = np.linspace(0.0, 1.0, 20)
    fig = _drawn(monkeypatch, [plots.Row([plots.Curve("run", t, {"inertance": t, "body_acceleration": t})],
                                         "time [s]", {"body_acceleration": "BA", "inertance": "b [kg]"})],
                 vertical=True, names=["body_acceleration", "inertance"])
    assert [ax.get_title() for ax in fig.axes[:2]] == ["body acceleration (BA)", "inertance"]


def _boxes_fit(fig):
    """(problems) Every panel's labels, ticks and title, every legend and the title inside the figure, and no
    two of them overlapping: what the fixed margins must leave room for."""
    renderer = fig.canvas.get_renderer()
    page = fig.bbox
    boxes = [(f"panel {k} ({ax.get_title()})", ax.get_tightbbox(renderer, bbox_extra_artists=[]))   # legend apart
             for k, ax in enumerate(fig.axes)]
    boxes += [(f"legend {k}", legend.get_window_extent(renderer))
              for k, legend in enumerate(ax.get_legend() for ax in fig.axes) if legend is not None]
    boxes.append(("title", fig._suptitle.get_window_extent(renderer)))
    problems = [name for name, box in boxes
                if not (box.x0 >= page.x0 - 0.5 and box.y0 >= page.y0 - 0.5 and box.x1 <= page.x1 + 0.5
                        and box.y1 <= page.y1 + 0.5)]
    problems += [f"{a} overlaps {b}" for i, (a, box_a) in enumerate(boxes) for b, box_b in boxes[i + 1:]
                 if box_a.overlaps(box_b)]
    return problems


LONG_LABELS = [f"SA-FOIB λmax/λmin = 0.{k}/0.0{k} (FMU, fitted peaks)" for k in range(1, 6)]


def test_the_fixed_margins_leave_room_for_every_label_and_legend(monkeypatch):
    # The shapes the report and the command line draw, with the widest labels they have: many decades on log
    # axes (PSDs), long tick labels on linear ones (-0.00045, -400000), the longest y label, five long legend
    # entries, a title of three lines; in rows of three panels, and in columns sharing their time axis (one, or two with the
    # legends below).  Nothing may stick out of the figure or overlap anything else (0.5 px of rounding).
    f = np.geomspace(0.1, 25.0, 200)
    psd = [plots.Curve(label, f, {n: 1e-8 * (k + 1) * f ** -2 for n in INDICES}) for k, label in enumerate(LONG_LABELS)]
    t = np.linspace(0.0, 3.0, 300)
    signals = {"body_acceleration": -4.5e-4 * np.sin(t), "suspension_deflection": 4.5e5 * np.cos(t),
               "wheel_dynamic_load": -123456.0 * t}
    series = [plots.Curve(label, t, signals) for label in LONG_LABELS]
    labels = {n: f"PSD {plots.INDEX_SHORT[n]} [(m/s^2)^2/Hz]" for n in INDICES}   # the report's longest kind
    title = "Figure: " + "a long caption that wraps onto several lines of the figure's title " * 6
    cases = {"rows of log panels": dict(rows=[plots.Row(psd, "frequency [Hz]", labels, logx=True, logy=True)] * 4),
             "a row of linear panels": dict(rows=[plots.Row(series, "time [s]", labels, shade=(0.0, 0.5, "start-up"))]),
             "one column": dict(rows=[plots.Row(series, "time [s]", labels)], vertical=True),
             "two columns": dict(rows=[plots.Row(series, "time [s]", labels, title=label) for label in ("a", "b")],
                                 vertical=True)}
    for name, kwargs in cases.items():
        kept = []
        monkeypatch.setattr(plots, "_save", lambda fig, path: kept.append(fig))
        plots.index_figure("unused.png", title=title, **kwargs)
        kept[0].canvas.draw()
        assert _boxes_fit(kept[0]) == [], name
