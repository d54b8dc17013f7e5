"""The command line in daily use: refusals of options that do not apply, result folders, parameters,
``--version``, output interval and choice, units (the Dask scheduler: tests/test_cli_dask.py).

Refusals are checked on a real ``fosusp`` process (exit status 2, the message names the option, no
traceback); runs are tiny (1-2 s of simulated time).
"""
from __future__ import annotations

import csv
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from fosusp_fmu.cli import main

FOSUSP = [sys.executable, "-m", "fosusp_fmu.cli"]
SHORT = ["--duration", "1", "--transient", "0.2"]


def fosusp(*argv, cwd=None, timeout=300):
    return subprocess.run([*FOSUSP, *argv], capture_output=True, text=True, cwd=cwd, timeout=timeout)


def refused(*argv, cwd=None):
    proc = fosusp(*argv, cwd=cwd)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    return proc.stderr


def run_json(capsys, *argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


# --- options that do not apply ------------------------------------------------------------------
@pytest.mark.parametrize("argv, words", [
    (["simulate", "--profile", "road.csv"], "--profile does not apply to --road random"),
    (["simulate", "--road", "random", "--frequency", "2"], "--frequency does not apply to --road random"),
    (["simulate", "--road", "harmonic", "--speed", "30"], "--speed does not apply to --road harmonic"),
    (["simulate", "--road", "harmonic", "--seed", "3", "--road-class", "D"],
     "--road-class, --seed do not apply to --road harmonic"),
    (["simulate", "--road", "profile", "--profile", "road.csv", "--amplitude", "0.1"],
     "--amplitude does not apply to --road profile"),
    (["optimise", "--mu", "1.9"], "--mu (or mu in --params) does not apply to optimise"),
    (["optimise", "--c", "900"], "--c (or c in --params) does not apply to optimise"),
    (["optimise", "--scheduler-timeout", "3"], "--scheduler-timeout does not apply without --scheduler"),
    (["optimise", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "--workers does not apply with --scheduler"),
    (["simulate", "--workers", "2"], "unrecognized arguments: --workers 2"),
    (["simulate", "--output-interval", "0.0015"], "argument --output-interval: 0.0015 s is not allowed"),
    (["simulate", "--outputs", "body_acceleration,tyre_temperature"], "argument --outputs: ['tyre_temperature']"),
])
def test_options_that_do_not_apply_are_refused_naming_them(tmp_path, argv, words):
    (tmp_path / "road.csv").write_text("0,0\n100,0.01\n")
    stderr = refused(*argv, "--out", "out", cwd=tmp_path)
    assert words in stderr
    assert not (tmp_path / "out").exists()


def test_design_variables_in_a_parameter_file_are_refused_by_optimise(tmp_path):
    params = tmp_path / "p.toml"
    params.write_text("lambda_max = 0.2\nm1 = 300.0\n")
    assert "--lambda-max (or lambda_max in --params) does not apply to optimise" in refused(
        "optimise", "--params", str(params), "--out", str(tmp_path / "o"))


def test_a_profile_in_millimetres_is_warned_about(tmp_path, capsys):
    profile = tmp_path / "mm.csv"
    profile.write_text("distance_m,elevation\n" + "".join(f"{d},{5.0 * (d % 2)}\n" for d in range(0, 21)))
    assert main(["simulate", "--road", "profile", "--profile", str(profile), "--speed", "20", "--transient", "0.2",
                 "--no-baseline", "--json", "--out", str(tmp_path / "o")]) == 0
    assert "span 5 m; the profile must be in metres" in capsys.readouterr().err


# --- result folders -----------------------------------------------------------------------------
def test_a_reused_out_folder_is_replaced_whole(tmp_path, capsys):
    out = tmp_path / "res"
    first = run_json(capsys, "simulate", "--road", "random", *SHORT, "--out", str(out))
    assert "psd.csv" in first["files"]
    second = run_json(capsys, "simulate", "--road", "harmonic", *SHORT, "--out", str(out))
    names = sorted(p.name for p in out.iterdir())
    assert names == second["files"] and "psd.csv" not in names  # nothing left of the first run
    assert json.loads((out / "summary.json").read_text()) == second
    assert sorted(p.name for p in tmp_path.iterdir()) == ["res"]  # no hidden work folder left


def test_a_folder_that_is_not_a_result_is_refused(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    stderr = refused("simulate", *SHORT, "--out", str(out))
    assert f"argument --out: {out} exists and is not a result folder" in stderr
    assert [p.name for p in out.iterdir()] == ["notes.txt"]


def test_a_failed_run_leaves_no_folder(tmp_path):
    assert "mu = 2.5 is not allowed" in refused("simulate", "--mu", "2.5", *SHORT, "--out", str(tmp_path / "o"))
    assert list(tmp_path.iterdir()) == []


# --- parameters, version ------------------------------------------------------------------------
def test_params_lists_every_fmu_parameter_with_unit_default_and_range(capsys):
    summary = run_json(capsys, "params")
    rows = {r["name"]: r for r in summary["parameters"]}
    assert {"m1", "c", "mu", "lambda_max", "control", "internal_step", "fractional_memory"} <= set(rows)
    assert rows["c"]["unit"] == "N.s/m" and rows["c"]["default"] == "1500"
    assert rows["mu"]["allowed"].startswith("1.000001 <= mu <= 2")
    assert rows["internal_step"]["unit"] == "s" and rows["m1"]["meaning"] == "sprung (body) mass"


def test_params_toml_template_reads_back_as_the_defaults(tmp_path, capsys):
    template = tmp_path / "all.toml"
    assert main(["params", "--toml", str(template)]) == 0
    values = tomllib.loads(template.read_text())
    assert values["c"] == 1500.0 and values["control"] == 1 and values["internal_step"] == 5e-4
    capsys.readouterr()
    summary = run_json(capsys, "simulate", "--params", str(template), *SHORT, "--out", str(tmp_path / "o"))
    assert summary["suspension"]["mu"] == 1.7 and summary["numerics"]["memory_horizon"] == 3600.0


def test_numerics_from_a_parameter_file_reach_the_fmu(tmp_path, capsys):
    params = tmp_path / "n.json"
    params.write_text('{"internal_step": 2e-6}')  # 500 substeps per step: accepted, then refused if < 1e-6
    assert run_json(capsys, "simulate", "--params", str(params), "--duration", "0.05", "--transient", "0",
                    "--no-baseline", "--out", str(tmp_path / "o"))["numerics"] == {"internal_step": 2e-6}
    params.write_text('{"internal_step": 1e-7}')
    assert "internal_step = 1e-07 is not allowed" in refused("simulate", "--params", str(params), *SHORT,
                                                             "--out", str(tmp_path / "p"))


def test_version_prints_the_package_version():
    project = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())["project"]
    proc = fosusp("--version")
    assert proc.returncode == 0 and proc.stdout.strip() == f"fosusp {project['version']}"


def test_help_cites_no_missing_document():
    for command in ([], ["simulate"], ["optimise"]):
        text = fosusp(*command, "--help").stdout
        assert "DESIGN" not in text and ".md" not in text


# --- time series output -------------------------------------------------------------------------
def test_output_interval_and_outputs_choose_rows_and_columns(tmp_path, capsys):
    out = tmp_path / "o"
    summary = run_json(capsys, "simulate", "--road", "harmonic", "--duration", "2", "--transient", "0.5",
                       "--output-interval", "0.01", "--outputs", "body_acceleration,inertance", "--out", str(out))
    with open(out / "timeseries.csv", newline="") as handle:
        rows = list(csv.reader(handle))
    # only what was chosen: no road column, the baseline only for the chosen index
    assert rows[0] == ["time", "body_acceleration", "inertance", "body_acceleration_traditional"]
    assert len(rows) == 1 + 201 and float(rows[2][0]) == pytest.approx(0.01, abs=1e-12)
    assert summary["units"]["timeseries.csv"]["body_acceleration"] == "m/s2"
    assert summary["units"]["timeseries.csv"]["inertance"] == "kg"
    assert summary["units"]["timeseries.csv"]["body_acceleration_traditional"] == "m/s2"
    # the RMS is computed on every step, not on the written rows
    full = run_json(capsys, "simulate", "--road", "harmonic", "--duration", "2", "--transient", "0.5",
                    "--out", str(tmp_path / "full"))
    assert summary["rms"] == full["rms"]


def test_simulate_text_gives_rms_and_change_against_the_traditional_suspension(tmp_path):
    proc = fosusp("simulate", "--road", "harmonic", *SHORT, "--out", str(tmp_path / "o"))
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    change = summary["baseline"]["change_percent"]["body_acceleration"]
    ratio = summary["rms"]["body_acceleration"] / summary["baseline"]["rms"]["body_acceleration"]
    assert change == pytest.approx(100.0 * (ratio - 1.0), rel=1e-12)
    assert f"{change:+.1f} %" in proc.stdout and "traditional" in proc.stdout


def test_sweep_text_says_when_an_index_has_no_two_peaks_in_range(tmp_path):
    proc = fosusp("sweep", "--fmin", "3", "--fmax", "5", "--points", "3", "--workers", "2", "--out", str(tmp_path / "s"))
    assert proc.returncode == 0, proc.stderr
    for index in ("body_acceleration", "suspension_deflection", "wheel_dynamic_load"):
        assert any(line.split()[:1] == [index] and "no two resonance peaks in the swept range" in line
                   for line in proc.stdout.splitlines()), proc.stdout
