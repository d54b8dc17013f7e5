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
from fosusp_fmu.indices import INDICES
from fosusp_fmu.reproduce import claims as cl
from fosusp_fmu.reproduce.runs import RoadRun
from fosusp_fmu.reproduce.settings import CAPTIONS, QUICK
from fosusp_fmu.reproduce.uncertainty import BatchRecord, batch_mean_squares, rms_interval
from fosusp_fmu.valve_duty import ValveDuty

FIGURES = ("fig02_pfoib_lambda", "fig03_pfoib_mu", "fig07_averaging_vs_fmu", "fig07b_ours_slow_flow",
           "fig08_safoib_mu", "fig09_safoib_lambda_max", "fig10_safoib_lambda_min", "fig11_peaks_lambda_max",
           "fig12_peaks_lambda_min", "fig13_rms_mu", "fig14_rms_lambda_max", "fig15_rms_lambda_min",
           "fig16_ga_convergence", "fig17_time_series", "fig18_psd")
TABLES = ("tab_ours_parameter_match", "claims", "tab02_rms_lambda_max", "tab03_rms_lambda_min",
          "tab04_four_suspensions", "tab04b_objective", "tab_time", "tab_check_intervals")
DISCUSSED = [f"Figure {k}" for k in (2, 3, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18)] + \
            [f"Table {k}" for k in (2, 3, 4)]
"""Every figure and table the paper's text discusses (Figures 1 and 4-6 are drawings of the hardware)."""


DRAWN: dict = {}
"""What the report run drew, per figure name: each panel's title, scales, y label and y tick labels,
and each legend's entries with whether it overlaps a panel (filled by the ``report`` fixture)."""


def _recording(save):
    """plots._save that first records what the figure shows (see DRAWN)."""
    def record(fig, path):
        fig.canvas.draw()
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        DRAWN[Path(path).stem] = {
            "panels": [{"title": ax.get_title(), "xscale": ax.get_xscale(), "yscale": ax.get_yscale(),
                        "ylabel": ax.get_ylabel(), "ylim": ax.get_ylim(),
                        "yticks": [t for t in ax.get_yticks() if min(ax.get_ylim()) <= t <= max(ax.get_ylim())]}
                       for ax in fig.axes],
            "legends": [[text.get_text() for text in legend.get_texts()] for legend in legends],
            "covering": [legend.get_window_extent().overlaps(ax.get_window_extent())
                         for legend in legends for ax in fig.axes]}
        return save(fig, path)
    return record


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The quick report through ``fosusp reproduce --quick --json``: (folder, printed summary)."""
    from fosusp_fmu import plots

    out = tmp_path_factory.mktemp("report")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), pytest.MonkeyPatch.context() as patch:
        patch.setattr(plots, "_save", _recording(plots._save))
        assert main(["reproduce", "--quick", "--workers", "2", "--json", "--out", str(out)]) == 0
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
    return re.findall(r"\((decreasing|increasing|falls then rises|rises then falls|flat|non-monotone|undecided)\)",
                      text)


def test_every_verdict_follows_from_the_data_by_the_stated_rule(report):
    """Re-derive each verdict from what the table shows: shapes for trends, percentages for absolute values,
    decided/undecided for paired changes; evidence exactly where we do not agree."""
    out, _ = report
    for r in _dicts(out / "claims.csv"):
        for result, verdict in ((r["our_result"], r["verdict"]), (r["our_result_matched"], r["verdict_matched"])):
            assert verdict in cl.VERDICTS
            if r["rule"] in ("trend", "road trend"):
                shapes = _shapes(result)
                claimed = re.search(r"\[paper: ([a-z -]+)\]$", result).group(1)
                assert shapes, result
                expected = ("agrees" if all(s == claimed for s in shapes) else
                            "differs" if any(s not in (claimed, "undecided") for s in shapes) else "not reproducible")
                assert verdict == expected, (r["id"], result, verdict)
            if r["rule"] == "comparison":
                segments = re.findall(r"peak ratio ([\d., ]+) \[paper: (larger|smaller)\]", result)
                assert segments, result
                ratios = [(float(x), 1 if claim == "larger" else -1) for values, claim in segments
                          for x in values.split(", ")]
                tolerance = cl.HARMONIC_TOLERANCE
                if all(abs(abs(x - 1) - tolerance) > 5e-5 for x, _ in ratios):  # printed to 4 decimals
                    holds = all((x - 1) * sign > tolerance for x, sign in ratios)
                    assert verdict == ("agrees" if holds else "differs"), (r["id"], result)
            if r["rule"] == "road comparison" and "SA-FOIB decidedly" in result:
                counts = re.findall(r"(\d+) of (\d+) SA-FOIB decidedly \w+ the exact P-FOIB, (\d+) decidedly the other",
                                    result)
                assert len(counts) == 3, result
                expected = ("agrees" if all(a == n for a, n, _ in counts) else
                            "differs" if any(o != "0" for *_, o in counts) else "not reproducible")
                assert verdict == expected, (r["id"], result)
            if r["rule"] == "averaging" and verdict != "not reproducible":
                worst = [float(x) for x in re.findall(r"(\d+\.\d+) % at", result)]
                assert len(worst) == 3
                assert verdict == ("agrees" if max(worst) <= 100 * cl.AVERAGING_TOLERANCE else "differs")
            if r["rule"] == "psd":
                bands = re.findall(r"below 1 Hz ([\d.e+ →-]+), above ([\d.e+ →-]+?);?(?= [A-Z]|\s\()", result)
                assert len(bands) == 3, result
                low = [float(x) for b, _ in bands for x in b.split(" → ")]
                high = [float(x) for _, b in bands for x in b.split(" → ")]
                holds = all(x > 1 + cl.PSD_TOLERANCE for x in low) and all(x < 1 - cl.PSD_TOLERANCE for x in high)
                assert verdict == ("agrees" if holds else "differs")
            if r["rule"] == "design":
                low = float(re.search(r"= [+-]\d+\.\d+ \[([+-]\d+\.\d+), ", result).group(1))
                assert verdict == ("agrees" if low <= 0.0 else "differs")
            if r["rule"] == "convergence" and "fewer generations" in result:
                assert verdict == "not reproducible"
            if r["rule"] == "absolute":
                errors = [float(x) for x in re.findall(r"\(([+-]\d+\.\d) %\)", result)]
                assert len(errors) == 3, result
                # the table rounds to 0.1 %: a boundary case within rounding is not judged here
                if all(abs(abs(e) - 100 * cl.ABSOLUTE_TOLERANCE) > 0.05 for e in errors):
                    assert (verdict == "agrees") == all(abs(e) <= 100 * cl.ABSOLUTE_TOLERANCE for e in errors)
            if r["rule"] == "road change":
                assert (verdict == "not reproducible") <= ("undecided" in result)
                if "undecided" not in result:
                    assert verdict in ("agrees", "differs")
        # evidence wherever we do not agree (and where the FMU sweep disagrees with the averaging solution)
        assert r["evidence"] or r["verdict"] == "agrees", r["id"]
        if r["evidence"] and r["verdict"] == "agrees":
            assert "FMU sweep peaks" in r["evidence"], r["id"]


def test_verdict_counts_in_the_report_are_those_of_the_table(report):
    out, summary = report
    rows = _dicts(out / "claims.csv")
    text = (out / "report.md").read_text()
    for verdict in cl.VERDICTS:
        assert f"{sum(r['verdict'] == verdict for r in rows)} {verdict}" in text
    assert summary["key_numbers"]["verdicts"] == {r["id"]: [r["verdict"], r["verdict_matched"]] for r in rows}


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


# --- the rules on synthetic data ------------------------------------------------------------------------------
def test_shape_classifies_with_the_stated_tolerance():
    assert cl.shape([3.0, 2.0, 1.0]) == cl.DEC
    assert cl.shape([1.0, 2.0, 3.0]) == cl.INC
    assert cl.shape([3.0, 1.0, 2.0]) == cl.VALLEY
    assert cl.shape([1.0, 3.0, 2.0]) == cl.HILL
    assert cl.shape([1.0, 1.0005, 0.9996]) == cl.FLAT  # changes below 0.1 % of the largest value
    assert cl.shape(np.linspace(1.0, 0.99, 50)) == cl.DEC  # a fine grid: every step is tiny, the fall is not
    assert cl.shape([3.0, 1.0, 2.0, 1.0]) == cl.OTHER


def _run(mean_squares):
    no_valve = ValveDuty(events_per_second=0.0, fraction_at_b_max=1.0, fraction_at_b_min=0.0, fraction_sliding=0.0,
                         travel=0.0, travel_per_second=0.0, duration=1.0)
    return RoadRun(BatchRecord({n: np.asarray(mean_squares, dtype=float) for n in INDICES}), np.zeros(1), {},
                   np.zeros(1), {}, a_w=0.0, duty=no_valve)


def test_road_shape_decides_by_paired_intervals():
    rng = np.random.default_rng(1)
    common = 1.0 + 0.3 * rng.standard_normal(10)  # the road's batch-to-batch variation, shared by all runs
    small = 0.001 * rng.standard_normal((4, 10))
    runs = [_run(common * level + small[k]) for k, level in enumerate((1.0, 1.02, 1.04, 1.06))]
    assert cl.road_shape(runs, INDICES[0]) == cl.INC  # 2 % steps, decided although each value's interval is wide
    assert not (rms_interval(runs[0].record.mean_squares[INDICES[0]]).high <
                rms_interval(runs[-1].record.mean_squares[INDICES[0]]).low)
    noisy = [_run(common + 0.3 * rng.standard_normal(10)) for _ in range(3)]
    assert cl.road_shape(noisy, INDICES[0]) == cl.UNDECIDED
    valley = [_run(common * level + small[k]) for k, level in enumerate((1.1, 1.0, 1.1))]
    assert cl.road_shape(valley, INDICES[0]) == cl.VALLEY
    assert cl._verdict_of_shapes({"a": cl.INC, "b": cl.UNDECIDED}, cl.INC) == "not reproducible"
    assert cl._verdict_of_shapes({"a": cl.INC, "b": cl.DEC}, cl.INC) == "differs"


def test_batch_means_interval_covers_a_known_mean_square():
    """White noise of variance 4: the 95 % interval of the RMS covers 2 in about 95 % of 400 records
    (tolerance: 90-99 %, the binomial spread of 400 trials is 1.1 %)."""
    rng = np.random.default_rng(2)
    covered = sum(rms_interval(batch_mean_squares(2.0 * rng.standard_normal(2000), 10)).contains(2.0)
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
    from fosusp_fmu.optimisation_report import PAPER_TABLE_4
    from fosusp_fmu.reproduce.parameter_match import BOUNDS, MATCH_TOLERANCE, match_parameters

    match = match_parameters()
    assert match.matched and match.chosen.worst_error <= MATCH_TOLERANCE
    for name, (lo, hi) in BOUNDS.items():
        assert lo * (1 - 1e-9) <= match.chosen.parameters[name] <= hi * (1 + 1e-9)
    paper = PAPER_TABLE_4["traditional"].wheel_dynamic_load
    assert match.defaults_rms["unit"].wheel_dynamic_load < 0.5 * paper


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
