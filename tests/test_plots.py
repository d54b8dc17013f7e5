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
