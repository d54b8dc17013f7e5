"""The report writer's pieces on their own (no FMU): interval cells of a table, the flattened descriptions
the settings and the paper's values are written from."""
from __future__ import annotations


def test_a_report_table_prints_an_interval_in_one_cell_and_writes_it_in_three_columns(tmp_path):
    """Report.table: a column whose spec starts with INTERVAL holds (value, low, high): one Markdown cell
    'value [low, high]' by the rest of the spec, three CSV columns of numbers."""
    import csv

    from fosusp_fmu.reproduce.report import INTERVAL, Report

    r = Report(tmp_path)
    r.table("t", "A table.", (("x", "g"), ("RMS", INTERVAL + ".4g")), [(0.1, (1.23456, 1.1, 1.4))])
    assert "| 0.1 | 1.235 [1.1, 1.4] |" in r.lines
    with (tmp_path / "t.csv").open(newline="") as handle:
        assert list(csv.reader(handle)) == [["x", "RMS", "RMS low", "RMS high"], ["0.1", "1.23456", "1.1", "1.4"]]


def test_flat_names_every_number_of_a_description_and_leaves_words_out():
    from fosusp_fmu.reproduce.layout.common import flat

    assert flat("s", {"a": 1, "b": [0.5, 2.0], "c": {"d": 3.0}, "name": "x", "on": True}) == [
        ("s.a", 1.0), ("s.b[0]", 0.5), ("s.b[1]", 2.0), ("s.c.d", 3.0)]


def _curve_figure(path, slope):
    """A small figure for the drawing tests (module level, so it can travel to a worker process)."""
    from fosusp_fmu.reporting.plots import Curve, Row, index_figure

    x = [0.0, 1.0, 2.0]
    return index_figure(path, [Row([Curve("line", x, {"body_acceleration": [slope * v for v in x]})], "x",
                                   {"body_acceleration": "y"})], f"slope {slope}", names=("body_acceleration",))


def _refuse_to_draw(path):
    raise ValueError(f"cannot draw {path.name}")


def test_figures_drawn_in_workers_are_those_drawn_here(tmp_path):
    """Report.figure only records the drawing; draw_figures draws them, in worker processes the same PNG
    bytes as in this process (Agg is deterministic), and the CSV is written at once."""
    from functools import partial

    from fosusp_fmu.reproduce.report import Report

    here, there = tmp_path / "here", tmp_path / "there"
    for folder, workers in ((here, 1), (there, 2)):
        folder.mkdir()
        r = Report(folder)
        for k in range(3):
            r.figure(f"f{k}", partial(_curve_figure, slope=k + 1.0), f"Figure {k}.", ("x",), [(1.0,)])
        assert (folder / "f0.csv").is_file() and not (folder / "f0.png").exists()
        r.draw_figures(workers)
        assert r.pending == []
    for k in range(3):
        assert (here / f"f{k}.png").read_bytes() == (there / f"f{k}.png").read_bytes()
    assert (here / "f0.png").read_bytes() != (here / "f1.png").read_bytes()


def test_a_figure_that_fails_in_a_worker_raises_here_and_leaves_no_worker(tmp_path):
    import multiprocessing
    from functools import partial

    import pytest

    from fosusp_fmu.reproduce.report import Report

    r = Report(tmp_path)
    r.figure("good", partial(_curve_figure, slope=1.0), "Good.", ("x",), [(1.0,)])
    r.figure("bad", _refuse_to_draw, "Bad.", ("x",), [(1.0,)])
    before = set(multiprocessing.active_children())
    with pytest.raises(ValueError, match="cannot draw bad.png"):
        r.draw_figures(2)
    assert set(multiprocessing.active_children()) <= before


def test_write_draws_what_is_still_pending(tmp_path):
    from functools import partial

    from fosusp_fmu.reproduce.report import Report

    r = Report(tmp_path)
    r.figure("f", partial(_curve_figure, slope=2.0), "F.", ("x",), [(1.0,)])
    r.write({})
    assert (tmp_path / "f.png").stat().st_size > 0 and (tmp_path / "report.md").is_file()


def _record_drawing(path, log):
    log.append(path.stem)


def test_figures_with_the_most_data_are_drawn_first(tmp_path):
    """draw_figures starts with the figures of the most data rows (their drawing takes longest), the rest in
    the order they were laid out, so no long drawing starts last."""
    from functools import partial

    from fosusp_fmu.reproduce.report import Report

    r, log = Report(tmp_path), []
    for name, rows in (("small", 1), ("large", 5), ("medium", 3), ("small2", 1)):
        r.figure(name, partial(_record_drawing, log=log), f"{name}.", ("x",), [(1.0,)] * rows)
    r.draw_figures(1)
    assert log == ["large", "medium", "small", "small2"]
