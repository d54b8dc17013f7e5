"""The reproduction report (fosusp_fmu.reproduce): one quick run, then its folder checked file by file.

The quick report is what CI runs (issue 5): it must contain every figure and table the issue lists,
each figure as a real PNG with its data in a CSV file, each table in report.md and as CSV, and a
summary.json that agrees with the returned summary.  One run (about a minute on 2 CPUs) serves all tests.
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import struct

import pytest

from fosusp_fmu.optimisation_report import PAPER_TABLE_4
from fosusp_fmu.cli import main

SWEEP = ["case", "source", "frequency_hz", "body_acceleration_gain", "suspension_deflection_gain",
         "wheel_dynamic_load_gain"]
PASSIVE = ["parameter", "value", "frequency_hz", "body_acceleration_gain", "suspension_deflection_gain",
           "wheel_dynamic_load_gain"]
PEAKS = ["parameter", "value", "index", "low f FMU [Hz]", "low gain FMU", "high f FMU [Hz]", "high gain FMU",
         "low f avg. [Hz]", "low gain avg.", "high f avg. [Hz]", "high gain avg."]
RMS = ["parameter", "value", "index", "sa_foib_fmu", "p_foib_fmu", "p_foib_exact"]

FIGURES = {
    "fig02_pfoib_lambda": PASSIVE,
    "fig03_pfoib_mu": PASSIVE,
    "fig07_averaging_vs_fmu": SWEEP,
    "fig07b_slow_flow": ["time_s", "fmu_body_acceleration", "fmu_suspension_deflection", "fmu_wheel_dynamic_load",
                         "slow_flow_amplitude_body_acceleration", "slow_flow_amplitude_suspension_deflection",
                         "slow_flow_amplitude_wheel_dynamic_load"],
    "fig08_safoib_mu": SWEEP,
    "fig09_safoib_lambda_max": SWEEP,
    "fig10_safoib_lambda_min": SWEEP,
    "fig11_safoib_peak_gains": PEAKS,
    "fig12_safoib_peak_frequencies": PEAKS,
    "fig13_rms_mu": RMS,
    "fig14_rms_lambda_max": RMS,
    "fig15_rms_lambda_min": RMS,
    "fig16_ga_convergence": ["generation", "evaluations", "simulations", "feasible", "best_J", "mean_J",
                             "seconds"],
    "fig17_time_series": ["suspension", "time_s", "body_acceleration", "suspension_deflection",
                          "wheel_dynamic_load"],
    "fig18_psd": ["suspension", "source", "frequency_hz", "body_acceleration", "suspension_deflection",
                  "wheel_dynamic_load"],
}
"""Every figure issue 5 lists (paper Figures 2-3, 7, 8-12, 13-15, 16-18) with the columns of its data file."""

TABLES = {
    "tab02_03_pfoib_peaks": ["parameter", "value", "index", "low peak f [Hz]", "low peak gain", "high peak f [Hz]",
                             "high peak gain"],
    "tab07_averaging_vs_fmu": ["case", "index", "max abs. difference [%]", "at f [Hz]", "mean abs. difference [%]",
                               "max higher-harmonic excess [%]"],
    "tab08_12_safoib_peaks": PEAKS,
    "tab02_rms_three_suspensions": ["suspension", "index", "paper", "ours (FMU)", "ours (exact)",
                                    "FMU vs paper [%]", "exact vs paper [%]"],
    "tab02b_traditional_sensitivity": ["change from our defaults", "BA vs paper [%]", "SDD vs paper [%]",
                                       "WDL vs paper [%]"],
    "tab03_change_vs_traditional": ["suspension", "index", "paper [%]", "ours [%]"],
    "tab04_four_suspensions": ["suspension", "design", "index", "paper", "ours (FMU)", "ours vs paper [%]"],
    "tab04b_objective": ["suspension", "paper row", "paper J", "ours J"],
    "tab04c_ga_design": ["variable", "paper", "ours", "ours vs paper [%]"],
}
"""Every table (paper Tables 2-4 and the peak and accuracy tables) with its CSV columns."""

CAPTIONS = ("Table 2:", "Table 2b:", "Table 3:", "Table 4:", "Table 4b:", "Table 4c:")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The quick report, written once through the command line (``fosusp reproduce --quick --json``):
    (folder, the summary it printed)."""
    out = tmp_path_factory.mktemp("report")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main(["reproduce", "--quick", "--workers", "2", "--json", "--out", str(out)]) == 0
    return out, json.loads(printed.getvalue())


def _rows(path):
    with path.open(newline="") as handle:
        return list(csv.reader(handle))


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _png_size(path):
    """(width, height) from the IHDR chunk; asserts the PNG signature and chunk layout."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name} is not a PNG"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13, f"{path.name}: no IHDR chunk first"
    assert data[-8:-4] == b"IEND", f"{path.name}: no IEND chunk at the end"
    return struct.unpack(">II", data[16:24])


@pytest.mark.parametrize("name", FIGURES)
def test_every_figure_is_a_non_trivial_png(report, name):
    out, _ = report
    path = out / f"{name}.png"
    width, height = _png_size(path)
    assert width >= 400 and height >= 300
    assert path.stat().st_size > 20_000, f"{name}.png is only {path.stat().st_size} bytes: an empty plot?"
    import matplotlib.image

    pixels = matplotlib.image.imread(path)
    assert pixels.std() > 0.01, f"{name}.png is (almost) uniform"


@pytest.mark.parametrize("name, columns", [*FIGURES.items(), *TABLES.items()])
def test_every_csv_parses_with_its_columns(report, name, columns):
    out, _ = report
    header, *rows = _rows(out / f"{name}.csv")
    assert header == columns
    assert rows, f"{name}.csv has no data"
    assert all(len(row) == len(columns) for row in rows)
    numeric = [i for i, cell in enumerate(rows[0]) if _is_number(cell)]
    assert numeric, f"{name}.csv has no numeric column"
    for row in rows:
        for i in numeric:
            assert row[i] == "" or (_is_number(row[i]) and math.isfinite(float(row[i]))), f"{name}.csv: {row}"


def test_report_links_every_figure_and_data_file_and_holds_every_table(report):
    out, summary = report
    text = (out / "report.md").read_text()
    for name in FIGURES:
        assert f"]({name}.png)" in text, f"report.md does not embed {name}.png"
        assert f"]({name}.csv)" in text, f"report.md does not link {name}.csv"
    for name, columns in TABLES.items():
        assert f"]({name}.csv)" in text, f"report.md does not link {name}.csv"
        assert "| " + " | ".join(columns) + " |" in text, f"report.md lacks the Markdown table {name}"
    for caption in CAPTIONS:
        assert f"**{caption}" in text
    for png in out.glob("*.png"):
        assert f"]({png.name})" in text, f"{png.name} is written but not in the report"


def test_paper_values_stand_beside_ours_with_their_differences(report):
    out, _ = report
    header, *rows = _rows(out / "tab02_rms_three_suspensions.csv")
    names = {"BA": "body_acceleration", "SDD": "suspension_deflection", "WDL": "wheel_dynamic_load"}
    assert {r[0] for r in rows} == {"traditional", "P-FOIB", "SA-FOIB"}
    for suspension, index, paper, ours, _exact, difference, _ in rows:
        assert float(paper) == getattr(PAPER_TABLE_4[suspension], names[index.split()[0]])
        assert float(difference) == pytest.approx(100.0 * (float(ours) / float(paper) - 1.0))
    text = (out / "report.md").read_text()
    assert text.count("**Where and why ours differ.**") >= 3


def test_summary_json_is_the_returned_summary_and_is_consistent(report):
    out, summary = report
    assert json.loads((out / "summary.json").read_text()) == json.loads(json.dumps(summary))
    assert summary["mode"] == "quick" and summary["wall_time_s"] > 0.0
    assert len(summary["fmu"]["sha256"]) == 64
    assert sorted(summary["figures"]) == sorted(f"{n}.png" for n in FIGURES)
    assert sorted(summary["tables"]) == sorted(f"{n}.csv" for n in TABLES)
    assert sorted(summary["figure_data"]) == sorted(f"{n}.csv" for n in FIGURES)
    numbers = summary["key_numbers"]
    # the GA judged its optimum on the report's own road record, so Table 4b reproduces its J exactly
    assert numbers["objective_J"]["GA optimum"] == pytest.approx(numbers["ga_optimum"]["J"], rel=1e-5)
    assert numbers["objective_J"]["traditional"] == 2.0
