"""The reproduction report (fosusp_fmu.reproduce): one quick run through the command line, then its folder
checked: the claims table is complete and its verdicts follow from the data by the stated rules, the figures
use the captions' parameters, and no sentence carries a number that was not computed.

One run (about a minute on 2 CPUs) serves all report tests; the rule tests at the end use synthetic data.
"""
from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import re
import struct
from pathlib import Path

import numpy as np
import pytest

from fosusp_fmu.cli import main
from fosusp_fmu.reproduce import claims as cl
from fosusp_fmu.reproduce.claims import verdicts as v
from fosusp_fmu.reproduce.claims.averaging import AVERAGING_TOLERANCE
from fosusp_fmu.reproduce.claims.judgement import OURS_TEXT, PAPERS_DESIGN_TEXT
from fosusp_fmu.reproduce.settings import CAPTIONS, QUICK
from fosusp_fmu.indices.intervals import batch_mean_squares, root_interval

FIGURES = ("fig02_pfoib_lambda", "fig03_pfoib_mu", "fig07_averaging_vs_fmu", "fig07b_ours_slow_flow",
           "fig08_safoib_mu", "fig09_safoib_lambda_max", "fig10_safoib_lambda_min", "fig11_peaks_lambda_max",
           "fig12_peaks_lambda_min", "fig13_rms_mu", "fig14_rms_lambda_max", "fig15_rms_lambda_min",
           "fig16_ga_convergence", "fig17_time_series", "fig18_psd")
TABLES = ("tab_ours_parameter_match", "tab_ours_slow_flow", "tab_fmu_peaks", "tab_paired_intervals", "claims",
          "tab02_rms_lambda_max", "tab03_rms_lambda_min", "tab04_four_suspensions", "tab04b_objective", "tab_time",
          "tab_check_intervals", "tab_settings", "tab_claims_robustness", "tab_claim_values", "tab_paper_values",
          "tab_paper_contradictions", "tab_ga_optimum", "tab_ours_match_numbers", "tab_exact_peaks",
          "tab_check_summary")
DISCUSSED = [f"Figure {k}" for k in (2, 3, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)] + \
            [f"Table {k}" for k in (2, 3, 4)]
"""Every figure and table the paper's text discusses (Figures 1 and 4-6 are drawings of the hardware)."""


DRAWN: dict = {}
"""What the report run drew, per figure name: each panel's title, scales, y label and y tick labels,
and each legend's entries with whether it overlaps a panel (filled by the ``report`` fixture)."""


def _recording(save):
    """plots._save that first records what the figure shows (see DRAWN) in a JSON file beside the PNG: the
    report draws its figures in worker processes, so the record has to come back through a file."""
    def record(fig, path):
        fig.canvas.draw()
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        drawn = {
            "panels": [{"title": ax.get_title(), "xscale": ax.get_xscale(), "yscale": ax.get_yscale(),
                        "ylabel": ax.get_ylabel(), "ylim": [float(y) for y in ax.get_ylim()],
                        "yticks": [float(t) for t in ax.get_yticks() if min(ax.get_ylim()) <= t <= max(ax.get_ylim())],
                        "lines": len(ax.get_lines())}
                       for ax in fig.axes],
            "legends": [[text.get_text() for text in legend.get_texts()] for legend in legends],
            "covering": [bool(legend.get_window_extent().overlaps(ax.get_window_extent()))
                         for legend in legends for ax in fig.axes]}
        Path(path).with_suffix(".drawn.json").write_text(json.dumps(drawn))
        return save(fig, path)
    return record


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The quick report through ``fosusp reproduce --quick --json``: (folder, printed summary)."""
    from fosusp_fmu.reporting import plots

    out = tmp_path_factory.mktemp("report")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), pytest.MonkeyPatch.context() as patch:
        patch.setattr(plots, "_save", _recording(plots._save))
        assert main(["reproduce", "--quick", "--workers", "2", "--json", "--out", str(out)]) == 0
    for record in out.glob("*.drawn.json"):
        DRAWN[record.name[:-len(".drawn.json")]] = json.loads(record.read_text())
        record.unlink()
    return out, json.loads(printed.getvalue())


def _dicts(path):
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def _png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name} is not a PNG"
    assert data[12:16] == b"IHDR" and data[-8:-4] == b"IEND", f"{path.name}: broken PNG"
    return struct.unpack(">II", data[16:24])


# --- the folder ---------------------------------------------------------------------------------------
def test_every_figure_is_a_png_with_its_data_and_every_table_a_csv(report):
    out, summary = report
    text = (out / "report.md").read_text()
    for name in FIGURES:
        width, height = _png_size(out / f"{name}.png")
        assert width >= 400 and height >= 300 and (out / f"{name}.png").stat().st_size > 20_000
        assert f"]({name}.png)" in text and f"]({name}.csv)" in text
        assert _dicts(out / f"{name}.csv"), f"{name}.csv has no rows"
    for name in TABLES:
        assert f"]({name}.csv)" in text and _dicts(out / f"{name}.csv")
    assert sorted(summary["figures"]) == sorted(f"{n}.png" for n in FIGURES)
    assert set(summary["tables"]) == {f"{n}.csv" for n in TABLES}


def test_figures_label_time_series_as_such_and_keep_legends_off_the_data(report):
    assert set(DRAWN) == set(FIGURES)
    for name in ("fig07b_ours_slow_flow", "fig17_time_series"):  # instantaneous values, not RMS
        labels = [panel["ylabel"] for panel in DRAWN[name]["panels"]]
        assert labels and not any("RMS" in label for label in labels), (name, labels)
    for name, drawn in DRAWN.items():
        assert drawn["legends"] and not any(drawn["covering"]), name  # every legend outside every panel


def test_figures_17_and_18_give_each_suspension_a_panel_against_the_traditional(report):
    """Figures 17-18: one panel per suspension (P-FOIB, SA-FOIB, the paper's design), index and model column, each
    with two runs (the suspension and the traditional one behind it; in Figure 18 also the exact PSDs of the
    linear ones), and one legend for the figure."""
    for name, most in (("fig17_time_series", 2), ("fig18_psd", 4)):
        panels = DRAWN[name]["panels"]
        assert len(panels) == 3 * 3 * 2, name
        for suspension in ("P-FOIB", "SA-FOIB", "paper's GA design"):
            for column in ("defaults", "matched"):
                assert sum(p["title"].startswith(f"{suspension}: ") and p["title"].endswith(f"{column} column")
                           for p in panels) == 3, (name, suspension, column)
        assert all(2 <= p["lines"] <= most for p in panels), (name, [p["lines"] for p in panels])
        assert len(DRAWN[name]["legends"]) == 1, name


def test_rms_figures_use_linear_axes_on_narrow_ranges_and_name_the_interval_lines(report):
    """fig13-15: the RMS over mu, lambda_max, lambda_min varies by a few per cent: linear axes with
    readable ticks; the dotted 95 % interval lines have an entry in the legend."""
    for name in ("fig13_rms_mu", "fig14_rms_lambda_max", "fig15_rms_lambda_min"):
        drawn = DRAWN[name]
        for panel in drawn["panels"]:
            low, high = panel["ylim"]
            assert high < 10.0 * low and panel["yscale"] == "linear", (name, panel["title"])
            assert len(panel["yticks"]) >= 3, (name, panel["title"], panel["yticks"])
        entries = [entry for legend in drawn["legends"] for entry in legend]
        assert any(entry.endswith("SA-FOIB 95 % interval") for entry in entries), (name, entries)


def test_the_slow_flow_figure_is_drawn_at_every_step_over_its_start(report):
    """fig07b: the first 0.4 s (the fast transient) at every 0.5 ms step, then every 10th step."""
    out, _ = report
    t = np.array([float(row["time_s"]) for row in _dicts(out / "fig07b_ours_slow_flow.csv")])
    steps = np.diff(t)
    assert np.allclose(steps[t[1:] <= 0.4], 5e-4, rtol=1e-6)
    assert np.allclose(steps[t[:-1] >= 0.5], 5e-3, rtol=1e-6)


def test_summary_json_records_wall_and_cpu_time_per_study(report):
    out, summary = report
    assert json.loads((out / "summary.json").read_text()) == summary
    assert summary["mode"] == "quick" and summary["wall_time_s"] > 0.0
    times = summary["study_times_s"]
    assert {"claims", "Figures 2-3, 7-12 (harmonic)"} <= set(times)
    assert all(t["wall_s"] >= 0.0 and t["cpu_s"] >= 0.0 for t in times.values())
    # each time is rounded to 0.01 s: the sum may exceed the total by half of that per study
    assert sum(t["wall_s"] for t in times.values()) <= summary["wall_time_s"] + 0.005 * (len(times) + 1)
    assert len(summary["load_average_start"]) == 3


# --- the claims table -------------------------------------------------------------------------------------
def test_claims_table_is_complete(report):
    out, _ = report
    rows = _dicts(out / "claims.csv")
    assert list(rows[0]) == list(cl.COLUMNS)
    assert len(rows) >= 30
    places = " ".join(r["paper_place"] for r in rows)
    for item in DISCUSSED:
        number = item.split()[1]
        kind = item.split()[0]
        pattern = rf"{kind}s? (\d+(-\d+)?( and \d+)?; )*[^;]*\b{number}\b|{kind}s? [\d, and-]*\b{number}\b"
        assert re.search(pattern, places), f"no claim about {item}"
    assert len({r["id"] for r in rows}) == len(rows)
    for r in rows:
        assert r["paper_claim"] and r["our_result"] and r["our_result_matched"]


def _shapes(text: str):
    return re.findall(r"\((decreasing at every step|increasing at every step|decreasing|increasing|falls then rises|"
                      r"rises then falls|flat|non-monotone|undecided)\)", text)


def _tolerances(text: str):
    """The smallest and largest tolerance of a tolerance cell ('..., A % to B % (...)' or '..., A % (...)'), as
    fractions."""
    found = re.search(r", ([\d.e+-]+) %(?: to ([\d.e+-]+) %)? \(", text)
    low = float(found.group(1)) / 100.0
    return low, (float(found.group(2)) / 100.0 if found.group(2) else low)


def _expected(row, result):
    """The verdict re-derived from what the row shows, or None where the printed rounding leaves it open."""
    rule = row["rule"]
    if rule in ("trend", "road trend"):
        claimed = re.search(r"\[paper: ([a-z -]+)\]", result).group(1)
        shapes = _shapes(result.split(" (without our points")[0])
        assert shapes, result
        return v.of_shapes(shapes, claimed)
    if rule == "comparison":
        low, high = _tolerances(row["tolerance"])
        segments = re.findall(r"peak ratio ([\d., ]+) \[paper: (larger|smaller)\]", result)
        assert segments, result
        ratios = [(float(x), 1 if claim == "larger" else -1) for values, claim in segments for x in values.split(", ")]
        # each ratio has its own tolerance between the cell's smallest and largest: decided beyond the largest,
        # undecided within the smallest, open between (and within the printed 4 decimals of either)
        if any(low - 5e-5 <= abs(x - 1) <= high + 5e-5 and low != high or abs(abs(x - 1) - high) <= 5e-5
               for x, _ in ratios):
            return None
        return v.of_signs([v.decide(x - 1.0, high) for x, _ in ratios], [c for _, c in ratios])
    if rule == "road comparison" and "SA-FOIB decidedly" in result:
        counts = re.findall(r"(\d+) of (\d+) SA-FOIB decidedly \w+ the P-FOIB with their b_max, (\d+) decidedly",
                            result)
        assert len(counts) == 3, result
        return v.combine([v.of_signs([1] * int(a) + [-1] * int(o) + [0] * (int(n) - int(a) - int(o)), [1] * int(n))
                          for a, n, o in counts])
    if rule == "road change" and "(paper" in result:
        parts = re.findall(r"([+-]\d+\.\d+) %(?: \[([+-]\d+\.\d+), ([+-]\d+\.\d+)\])? \(paper ([+-]\d+\.\d+) %\)",
                           result)
        assert parts, result
        if "against traditional" in result and "against SA-FOIB" in result:  # the goal: a stated aim
            reached = v.of_signs([int(np.sign(float(x))) if not lo else (1 if float(lo) > 0 else -1 if float(hi) < 0
                                                                           else 0) for x, lo, hi, _ in parts],
                                 [-1] * len(parts)) == v.AGREES
            assert ("design in our model reaches it" if reached else "design in our model does not reach it") \
                in result, result
            return v.STATED_AIM
        signs, within = [], []
        for x, lo, hi, paper in parts:
            low, high = (float(lo), float(hi)) if lo else (float(x), float(x))
            signs.append(1 if low > 0 else -1 if high < 0 else 0)
            distance, half = abs(float(x) - float(paper)), (high - low) / 2 + 0.005
            if abs(distance - half) <= 0.011:  # printed to 0.01 %
                return None
            within.append(distance <= half)
        return v.with_size(v.of_signs(signs, [1 if float(p) > 0 else -1 for *_, p in parts]), within)
    if rule == "averaging" and "largest" in result:
        worst = [float(x) for x in re.findall(r"(\d+\.?\d*(?:e[-+]?\d+)?) % (?:at|\()", result)]
        assert worst, result
        return v.AGREES if max(worst) <= 100 * AVERAGING_TOLERANCE else v.DIFFERS
    if rule == "psd":
        bands = re.findall(r"(0\.1-1|1-25) Hz ((?:[\d.]+ \[[\d.]+, [\d.]+\](?:, )?)+)", result)
        assert len(bands) == 6, result
        signs, wanted = [], []
        for band, ratios in bands:
            for lo, hi in re.findall(r"\[([\d.]+), ([\d.]+)\]", ratios):
                if abs(float(lo) - 1) <= 5e-5 or abs(float(hi) - 1) <= 5e-5:  # printed to 4 decimals
                    return None
                signs.append(1 if float(lo) > 1 else -1 if float(hi) < 1 else 0)
                wanted.append(1 if band == "0.1-1" else -1)
        return v.of_signs(signs, wanted)
    if rule == "design":
        low, high = (float(x) for x in re.search(r"= [+-]\d+\.\d+ \[([+-]\d+\.\d+), ([+-]\d+\.\d+)\]",
                                                  result).groups())
        return v.of_signs([1 if low > 0 else -1 if high < 0 else 0], [1])
    return None


def test_every_verdict_follows_from_the_data_by_the_stated_rule(report):
    """Re-derive each verdict from what the table shows (shapes for trends, ratios and the tolerance for
    comparisons, paired counts, percentages against the paper's); evidence exactly where we do not agree."""
    out, _ = report
    for r in _dicts(out / "claims.csv"):
        for result, verdict in ((r["our_result"], r["verdict"]), (r["our_result_matched"], r["verdict_matched"])):
            assert verdict in cl.VERDICTS
            expected = _expected(r, result)
            assert expected is None or verdict == expected, (r["id"], result, verdict, expected)
            if r["rule"] == "convergence" and "not run to the paper's" in result:
                assert verdict == v.NOT_RUN
            if r["rule"] == "absolute":
                assert (verdict == v.FIT_TARGET) == (r["paper_claim"].startswith("for the traditional")
                                                     and result is r["our_result_matched"])
        # evidence wherever we do not agree (and where the averaging peaks would give another verdict)
        assert r["evidence"] or r["verdict"] in (v.AGREES,) + v.LABELS or r["id"].startswith("O"), r["id"]
        if r["evidence"] and r["verdict"] in (v.AGREES,) + v.LABELS:
            assert "on the averaging peaks" in r["evidence"], r["id"]


def test_claims_csv_carries_what_a_reader_needs_to_audit_a_verdict(report):
    """The rule, the tolerance, the comparator and whether the verdict holds over the matched family and on
    the second road; the optimised-design claims name the paper's design, our rows our optimum."""
    out, summary = report
    rows = _dicts(out / "claims.csv")
    for r in rows:
        assert r["rule"] and r["tolerance"]
        assert re.fullmatch(r"yes|n/a|no \(.+\)", r["holds_across_matched_family"]), r["holds_across_matched_family"]
        assert re.fullmatch(r"defaults: (yes|n/a|no \(.+\)); matched: (yes|n/a|no \(.+\))",
                            r["holds_on_second_road"]), r["holds_on_second_road"]
    optimised = [r for r in rows if "optimized SA-FOIB" in r["paper_claim"].replace("unoptimized", "")]
    assert optimised and all(r["comparator"] == PAPERS_DESIGN_TEXT for r in optimised)
    ours = [r for r in rows if r["id"].startswith("O")]
    assert ours and all(r["comparator"] == OURS_TEXT for r in ours)
    assert all(r["verdict"] == v.SELF_CONTRADICTION for r in rows if r["rule"] == "paper consistency")
    assert summary["tolerances"] == {"exact_peak": pytest.approx(summary["tolerances"]["exact_peak"])}
    # every SA-FOIB peak comparison reads fitted FMU peaks in both columns: none is left unjudged
    for r in rows:
        if r["rule"] in ("trend", "comparison", "comparison then", "trend comparison"):
            assert r["verdict"] not in (v.NOT_RUN, v.NOT_REPRODUCIBLE), r["id"]
            assert r["verdict_matched"] not in (v.NOT_RUN, v.NOT_REPRODUCIBLE), r["id"]


def test_every_fitted_fmu_peak_is_in_its_csv_with_its_errors(report):
    """tab_fmu_peaks.csv: one row per fitted peak of every column (defaults, matched and the family), the
    three runs' frequencies and gains, the half-step run, the fit, its errors and the averaging peak; the
    vertex lies inside the runs, the error is the sum of the fit and step errors, and the printed averaging
    error follows from the two peaks."""
    out, _ = report
    rows = _dicts(out / "tab_fmu_peaks.csv")
    assert len({(r["m1"], r["k1"]) for r in rows}) >= 3  # the defaults, the matched set and its family
    for r in rows:
        frequencies = [float(x) for x in r["run_frequencies_hz"].split()]
        assert len(frequencies) == 3 and len(r["fmu_gains"].split()) == 3
        assert frequencies[0] <= float(r["fmu_peak_frequency_hz"]) <= frequencies[-1]
        assert 0.0 <= float(r["fit_error"]) < 1e-3 and 0.0 <= float(r["step_error"]) < 1e-2
        assert float(r["error"]) == pytest.approx(float(r["fit_error"]) + float(r["step_error"]), rel=1e-12)
        assert float(r["averaging_error_against_fmu"]) == pytest.approx(
            abs(float(r["averaging_peak"]) / float(r["fmu_peak"]) - 1.0), rel=1e-9, abs=1e-15)


ROAD_FIGURES = {"Figure 13": "fig13_rms_mu", "Figure 14": "fig14_rms_lambda_max", "Figure 15": "fig15_rms_lambda_min"}


def test_every_number_a_claim_rests_on_is_in_a_csv(report):
    """The RMS values a road-trend row prints are the figure's CSV values (4 significant figures), every step
    its verdict reads has its paired interval in tab_paired_intervals.csv, and every SA-FOIB peak a harmonic
    row of Figures 8-10 prints is a fitted FMU peak of tab_fmu_peaks.csv."""
    out, _ = report
    rows = _dicts(out / "claims.csv")
    paired = _dicts(out / "tab_paired_intervals.csv")
    fitted = {f"{float(r['fmu_peak']):.4g}" for r in _dicts(out / "tab_fmu_peaks.csv")}
    for r in rows:
        for column, result in (("defaults", r["our_result"]), ("matched", r["our_result_matched"])):
            figure = next((f for f in ROAD_FIGURES if r["paper_place"].startswith(f)), None)
            if r["rule"] == "road trend":
                values = {f"{float(x['sa_foib_rms']):.4g}" for x in _dicts(out / f"{ROAD_FIGURES[figure]}.csv")
                          if x["column"] == column}
                printed = [x for chain in re.findall(r"RMS ([\d.e+ →-]+) \(", result) for x in chain.split(" → ")]
                assert printed and set(printed) <= values, (r["id"], column, set(printed) - values)
                steps = [x for x in paired if x["column"] == column and x["study"] == figure]
                assert steps and all(float(x["ms_difference_low"]) <= float(x["ms_difference"])
                                     <= float(x["ms_difference_high"]) for x in steps)
            if r["rule"] == "trend" and r["paper_place"].startswith(("Figure 8", "Figures 9", "Figures 10")):
                printed = [x for chain in re.findall(r"peak ([\d.e+ →-]+) \(", result) for x in chain.split(" → ")]
                assert printed and set(printed) <= fitted, (r["id"], column, set(printed) - fitted)


def test_verdict_counts_in_the_report_are_those_of_the_table(report):
    out, summary = report
    rows = [r for r in _dicts(out / "claims.csv") if not r["id"].startswith("O")]
    text = (out / "report.md").read_text()
    for key, column in (("verdict", "defaults"), ("verdict_matched", "matched")):
        counts = {x: sum(r[key] == x for r in rows) for x in v.EVIDENCE}
        listed = ", ".join(f"{n} {x}" for x, n in counts.items() if n)
        assert f"in the {column} column: {listed}" in text.replace("\n", " ").lower().replace("verdicts in", "in"), \
            (column, listed)
        for r in rows:  # every label is named outside the tallies
            if r[key] in v.LABELS:
                assert f"{r['id']} {r[key]} ({column})" in text, r["id"]
    every = {r["id"]: [r["verdict"], r["verdict_matched"]] for r in _dicts(out / "claims.csv")}
    assert summary["key_numbers"]["verdicts"] == every


# --- caption parameters ------------------------------------------------------------------------------------
def test_figures_use_the_captions_parameters_and_reference_curves(report):
    out, summary = report
    assert {k: v["fixed"] for k, v in summary["captions"].items()} == {k: dict(c.fixed) for k, c in CAPTIONS.items()}
    labels = {name: {r["curve"] for r in _dicts(out / f"{name}.csv")} for name in
              ("fig07_averaging_vs_fmu", "fig09_safoib_lambda_max", "fig10_safoib_lambda_min")}
    assert labels["fig07_averaging_vs_fmu"] == {"SA-FOIB λmax/λmin = 0.02/0.01"}
    assert labels["fig09_safoib_lambda_max"] == {"SA-FOIB λmax = 0.01", "SA-FOIB λmax = 0.05", "SA-FOIB λmax = 0.1",
                                                 "P-FOIB λ = 0", "P-FOIB λ = 0.01", "P-FOIB λ = 0.05",
                                                 "P-FOIB λ = 0.1"}
    assert labels["fig10_safoib_lambda_min"] == {"SA-FOIB λmin = 0", "SA-FOIB λmin = 0.01", "SA-FOIB λmin = 0.05",
                                                 "SA-FOIB λmin = 0.08", "P-FOIB λ = 0", "P-FOIB λ = 0.1"}
    text = (out / "report.md").read_text()
    for caption in ("at μ = 1.7", "at λmax = 0.05", "at λmax = 0.2, λmin = 0.1"):
        assert caption in text
    # the misprint and what was used instead are stated
    assert "Figure 10, Figure 15, Table 3: the captions print λmax = 0; we use λmax = 0.1" in text
    peaks = _dicts(out / "fig11_peaks_lambda_max.csv")
    grid = sorted({float(r["lambda_max"]) for r in peaks if r["curve"] == "SA-FOIB averaging"})
    assert grid[0] == pytest.approx(0.01) and grid[-1] == pytest.approx(0.1)
    assert {float(r["lambda_max"]) for r in peaks if r["curve"] == "SA-FOIB FMU"} == {0.01, 0.05, 0.1}


def test_random_road_values_carry_intervals_around_them(report):
    out, _ = report
    for r in _dicts(out / "fig14_rms_lambda_max.csv"):
        assert float(r["ci_low"]) <= float(r["sa_foib_rms"]) <= float(r["ci_high"])
    for r in _dicts(out / "tab04_four_suspensions.csv"):
        assert float(r["low"]) <= float(r["ours"]) <= float(r["high"])


# --- numbers in sentences ------------------------------------------------------------------------------------
IDENTIFIERS = re.compile(r"\b(Figures?|Tables?|Conclusions) \(?\d+[a-z]?\)?((, | and |-)\d+[a-z]?)*"
                         r"|ISO 8608|ISO 2631-1|GB/T 7031|FMI 2\.0|SHA-256")
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")


def test_no_sentence_carries_a_number_that_was_not_computed(report):
    """Every number in the prose (not in tables, not in figure or table identifiers) is one the writer
    formatted from a computed value (the summary lists them)."""
    out, summary = report
    computed = set(summary["prose_numbers"])
    text = (out / "report.md").read_text()
    for line in text.splitlines():
        if line.startswith(("|", "![", "#")) or not line.strip():
            continue
        prose = IDENTIFIERS.sub(" ", re.sub(r"\[[^\]]*\]\([^)]*\)|`[^`]*`", " ", line))
        for token in NUMBER.findall(prose):
            assert token.lstrip("+") in computed, f"uncomputed number {token!r} in: {line[:200]}"


PRINTED = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")
"""A number as the report prints it: optional sign, digits, optional decimals and exponent (a digit run inside
a word or a name, such as C01, m1, fig02 or 1e-3 in a file name, is no number)."""
NOT_DATA = (
    (re.compile(r"\b(Figures?|Tables?|Conclusions|Curve) \(?\d+[a-z]?\)?((, | and |-)\d+[a-z]?)*"),
     "figure, table, conclusion and curve numbers name places in the paper or the report"),
    (re.compile(r"ISO 8608|ISO 2631-1|GB/T 7031|FMI 2\.0|SHA-256|class-C"), "names of standards and formats"),
    (re.compile(r"\[[^\]]*\]\([^)]*\)|`[^`]*`"), "links and code: file names and commands"),
    (re.compile(r"\b\d+ (?:statements|rows of ours|places)\b|\bO1, O2\b|\b\d+ (?:of \d+ )?(?:"
                + "|".join(re.escape(x) for x in v.EVIDENCE) + r")\b|\b(?:columns?'s?|column's) \d+\b|"
                r"\d+ hold (?:on|over) the|\b\d+ on the second road"),
     "counts of claims.csv rows by verdict and of tab_claims_robustness.csv rows that hold: "
     "test_verdict_counts_in_the_report_are_those_of_the_table and test_robustness_tallies_are_those_of_the_rows "
     "recount them from those files"),
    (re.compile(r"\bIn all \d+ s with \d+ worker process\(es\), load average [\d., ]+"),
     "the machine the run had (total time, workers, load): summary.json, beside the CSVs, keeps them"),
)
"""What in report.md is no measured number, each with the reason: removed before its numbers are sought."""


TABLE_DATA = re.compile(r"Data: \[(\w+)\.csv\]")
"""A table's caption names its CSV."""
CURVE_DATA = ("fig02_pfoib_lambda", "fig03_pfoib_mu", "fig07_averaging_vs_fmu", "fig07b_ours_slow_flow",
              "fig08_safoib_mu", "fig09_safoib_lambda_max", "fig10_safoib_lambda_min", "fig17_time_series", "fig18_psd")
"""The figures' sampled curves: thousands of values in which any printed number would turn up by chance, so no
printed number is sought there (what a sentence takes from a curve is in a table or tab_claim_values.csv)."""
ROW_DATA = ("tab_paper_values", "tab_settings")
"""Besides a claims row's own values (tab_claim_values.csv), where its numbers are sought: the paper's values
(its quotes) and the run's settings (the swept values it names)."""


def _cells(path: Path, keep=lambda row: True) -> list:
    """Every number of the CSV's cells in rows ``keep`` accepts (a cell of space-separated numbers gives each);
    cells of words are no data."""
    found = []
    with path.open(newline="") as handle:
        for row in csv.DictReader(handle):
            if keep(row):
                for cell in row.values():
                    try:
                        found += [float(x) for x in cell.split()]
                    except ValueError:
                        continue
    return found


def _sorted(found) -> np.ndarray:
    """The finite values and each times 100 (a fraction printed as a percentage), sorted."""
    data = np.array([x for x in found if math.isfinite(x)])
    return np.unique(np.concatenate([data, 100.0 * data]))


def _data_values(folder: Path, skip=()) -> np.ndarray:
    """Every number of every CSV of ``folder`` but those named in ``skip``."""
    return _sorted([x for path in folder.glob("*.csv") if path.stem not in skip for x in _cells(path)])


def _row_values(folder: Path) -> dict:
    """Per claim id: its own values, the paper's values and the settings."""
    common = [x for name in ROW_DATA for x in _cells(folder / f"{name}.csv")]
    own: dict = {}
    with (folder / "tab_claim_values.csv").open(newline="") as handle:
        for row in csv.DictReader(handle):
            own.setdefault(row["id"], []).append(float(row["value"]))
    return {i: _sorted(common + x) for i, x in own.items()}


def _printed_numbers(text: str):
    """(number, line, table) for every number report.md prints in prose and table cells (image lines and headings
    excluded; they carry names), after removing :data:`NOT_DATA`; ``table`` is the CSV name of the table a cell
    is in (from its caption's "Data: [name.csv]"), None for a sentence."""
    table = None
    for line in text.splitlines():
        named = TABLE_DATA.search(line)
        if named and not line.startswith("|"):
            table = named.group(1)
        if line.startswith(("![", "#")) or not line.strip():
            continue
        kept = line
        for pattern, _ in NOT_DATA:
            kept = pattern.sub(" ", kept)
        for token in PRINTED.findall(kept):
            yield token, line, table if line.startswith("|") else None


def _in_data(token: str, data: np.ndarray) -> bool:
    """Whether some value of ``data`` prints as ``token``: within half a unit of its last printed digit (an
    unsigned token also matches a negative value: "decreases by 1.63 %")."""
    mantissa, _, exponent = token.lstrip("+-").partition("e")
    half = 0.5 * 10.0 ** (int(exponent or 0) - len(mantissa.partition(".")[2]))
    for x in {float(token), abs(float(token))} | ({-float(token)} if token[0] not in "+-" else set()):
        i = np.searchsorted(data, x - half * (1 + 1e-9))
        if i < data.size and data[i] <= x + half * (1 + 1e-9):
            return True
    return False


CLAIM_ROW = re.compile(r"\| ([CO]\d+) \|")


def test_every_number_the_report_prints_is_in_a_csv_beside_it(report):
    """Every number in report.md (sentences, table cells, the claims table's quotes, results and tolerances) is a
    value of a CSV file of the same folder, to its printed digits.  A table's cells are sought in its own CSV (a
    claims row in its own values, tab_claim_values.csv, the paper's values and the settings); a sentence's numbers
    in every CSV but the sampled curves (CURVE_DATA).  What is no measured number is listed in NOT_DATA with the
    reason.  Measured on the quick report: a random 4-digit number passes for a claims row 1 % of the time, for a
    sentence 19 % (the CSVs hold about 12 000 values): the sentences' check is the looser."""
    out, _ = report
    data, rows, tables = _data_values(out, CURVE_DATA), _row_values(out), {}
    missing = []
    for token, line, table in _printed_numbers((out / "report.md").read_text()):
        if table == "claims":
            where = rows[CLAIM_ROW.match(line).group(1)]
        elif table is not None:
            where = tables.setdefault(table, _sorted(_cells(out / f"{table}.csv")))
        else:
            where = data
        if not _in_data(token, where):
            missing.append((table or "prose", token, line[:120]))
    assert not missing, f"{len(missing)} printed numbers in no CSV, e.g. {missing[:8]}"


def test_the_number_finder_finds_a_number_only_to_its_printed_digits(tmp_path):
    """The finder itself, on a constructed folder: 0.9545 is found from 0.95449 (half a unit of the 4th
    decimal), not from 0.9546; a percentage from its fraction; words are no data; a figure number is no number."""
    (tmp_path / "a.csv").write_text("name,value,list\nratio,0.95449,1 2.5\nchange,-0.0163,x\n")
    data = _data_values(tmp_path)
    assert _in_data("0.9545", data) and not _in_data("0.9546", data)
    assert _in_data("-1.63", data) and _in_data("1.63", data) and not _in_data("+1.63", data)
    assert _in_data("2.5", data) and _in_data("1", data) and not _in_data("4", data)
    assert [t for t, *_ in _printed_numbers("Figure 12: ratio 0.9545 at C01, m1 (row O1)")] == ["0.9545"]


def test_robustness_tallies_are_those_of_the_rows(report):
    """tab_claims_robustness.csv holds each row's verdict on every variant of its column (the matched family and
    the second road for the matched column, the second road for the defaults); the report's count of verdicts
    that hold on every variant is that of the file, per verdict."""
    out, _ = report
    claims = {r["id"]: r for r in _dicts(out / "claims.csv") if not r["id"].startswith("O")}
    rows = [r for r in _dicts(out / "tab_claims_robustness.csv") if r["id"] in claims]
    text = " ".join((out / "report.md").read_text().split())
    for column, key in (("defaults", "verdict"), ("matched", "verdict_matched")):
        mine = [r for r in rows if r["column"] == column]
        assert {r["variant"] for r in mine} == ({"defaults, second road"} if column == "defaults" else
                                                {"matched, second road"} | {r["variant"] for r in mine
                                                                            if r["variant"].startswith("matched: ")})
        assert all(r["verdict"] == claims[r["id"]][key] and r["holds"] == ("yes" if r["verdict"] == r["variant_verdict"]
                                                                           else "no") for r in mine)
        counts = []
        for x in v.EVIDENCE:
            ids = [i for i, c in claims.items() if c[key] == x]
            if ids:
                judged = [[r["holds"] for r in mine if r["id"] == i] for i in ids]
                held = sum(bool(j) and all(x == "yes" for x in j) for j in judged)  # none judged: not held
                counts.append(f"{held} of {len(ids)} {x}")
        assert f"in the {column} column " + ", ".join(counts) in text, (column, counts)


def test_the_papers_contradictions_have_a_section_with_their_rows(report):
    """The section names each contradiction the rows find with the rows on each side and their verdicts, and its
    numbers are the paper's (from tab_claim_values.csv)."""
    out, _ = report
    text = (out / "report.md").read_text()
    assert "## Where the paper contradicts itself" in text
    claims = {r["id"]: r for r in _dicts(out / "claims.csv")}
    found = _dicts(out / "tab_paper_contradictions.csv")
    assert {r["first_rows"] for r in found} == {"C34", "C25 C26", "C45"}
    for r in found:
        for side in ("first", "second"):
            for i in r[f"{side}_rows"].split():
                assert f"{i} {claims[i]['verdict']} (defaults), {claims[i]['verdict_matched']} (matched)" \
                    in r[f"{side}_verdicts"]
    values = {(r["id"], r["column"], r["quantity"]): float(r["value"]) for r in _dicts(out / "tab_claim_values.csv")}
    assert values[("C41", "defaults", "paper: BA change printed [%]")] == -1.63
    assert values[("C45", "defaults", "paper: BA change against SA-FOIB [%]")] == pytest.approx(
        100 * (2.1140 / 1.9517 - 1), rel=1e-12)


# --- the method and the matched set ----------------------------------------------------------------------
def test_batch_means_interval_covers_a_known_mean_square():
    """White noise of variance 4: the 95 % interval of the RMS covers 2 in about 95 % of 400 records
    (tolerance: 90-99 %, the binomial spread of 400 trials is 1.1 %)."""
    rng = np.random.default_rng(2)
    covered = sum(root_interval(batch_mean_squares(2.0 * rng.standard_normal(2000), 10)).contains(2.0)
                  for _ in range(400))
    assert 0.90 <= covered / 400 <= 0.99
    with pytest.raises(ValueError, match="batches = 1"):
        batch_mean_squares(np.ones(10), 1)


def test_quick_settings_keep_the_captions_values():
    assert QUICK.batches >= 2 and QUICK.ga_batches >= 2
    assert math.isclose(CAPTIONS["Figure 10"].fixed["lambda_max"], 0.1)


def test_matched_parameters_reproduce_the_papers_traditional_row_within_bounds():
    """The search is exact (no simulation): the chosen set hits the paper's three values within the stated
    3 % and stays inside the plausible bounds; our defaults miss the wheel load by more than half."""
    from fosusp_fmu.design.report import PAPER_TABLE_4
    from fosusp_fmu.reproduce.parameter_match import BOUNDS, CONTACT_RATIO, GRAVITY, MATCH_TOLERANCE, match_parameters

    match = match_parameters()
    assert match.matched and match.chosen.worst_error <= MATCH_TOLERANCE
    for member in [match.chosen] + match.family:
        assert member.worst_error <= MATCH_TOLERANCE
        for name, (lo, hi) in BOUNDS.items():
            assert lo * (1 - 1e-9) <= member.parameters[name] <= hi * (1 + 1e-9)
        static = (member.parameters["m1"] + member.parameters["m2"]) * GRAVITY
        assert member.lift_off_ratio == pytest.approx(member.rms.wheel_dynamic_load / static, rel=1e-12)
    paper = PAPER_TABLE_4["traditional"].wheel_dynamic_load
    assert match.defaults_rms["unit"].wheel_dynamic_load < 0.5 * paper
    # the family holds the other convention's best fit and a set with less tyre lift-off than the chosen one
    assert {m.convention for m in match.family} | {match.chosen.convention} == {"unit", "iso"}
    assert min(m.lift_off_ratio for m in match.family) < match.chosen.lift_off_ratio
    # no plausible set keeps the tyre on the road for three standard deviations: the heaviest corner's
    # static load is below the paper's wheel-load RMS over that ratio
    assert (BOUNDS["m1"][1] + BOUNDS["m2"][1]) * GRAVITY < paper / CONTACT_RATIO


def test_retuned_damper_minimises_the_exact_objective():
    from fosusp_fmu.reproduce.design import exact_objective, retuned_damper
    from fosusp_fmu.reproduce.models import DEFAULTS

    best = retuned_damper(DEFAULTS)
    j = exact_objective(best, DEFAULTS.traditional, DEFAULTS)
    for factor in (0.9, 1.1):  # 10 % either way costs J (the minimum is interior to the bounds)
        assert exact_objective(best.with_(c=best.c * factor), DEFAULTS.traditional, DEFAULTS) > j
    assert j <= 2.0  # never worse than the un-retuned traditional suspension (J = 2 by definition)


@pytest.mark.parametrize("workers", [0, -1, 1.5, True])
def test_reproduce_refuses_a_bad_worker_count_before_running_anything(tmp_path, workers):
    from fosusp_fmu.reproduce import reproduce

    with pytest.raises(ValueError, match=f"workers = {workers!r} is not allowed"):
        reproduce(tmp_path / "out", quick=True, workers=workers, progress=False)
    assert not (tmp_path / "out").exists()
