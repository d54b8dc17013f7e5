"""The ``fosusp`` command line end to end on tiny inputs: files written, JSON summaries, refusals."""
from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

from fosusp_fmu.cli import main

FOSUSP = [sys.executable, "-m", "fosusp_fmu.cli"]


def run_json(capsys, *argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def read_csv(path):
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    return rows[0], rows[1:]


def test_build_writes_a_validated_fmu(tmp_path, capsys):
    summary = run_json(capsys, "build", "--dest", str(tmp_path))
    assert summary["validation_problems"] == 0 and (tmp_path / "SAFOIBSuspension.fmu").is_file()
    assert summary["native_fmu"] == str(tmp_path / "SAFOIBSuspensionNative.fmu")
    assert (tmp_path / "SAFOIBSuspensionNative.fmu").is_file()


def test_demo_prints_the_three_rms_indices(capsys):
    summary = run_json(capsys, "demo", "--duration", "3", "--transient", "1")
    assert set(summary["rms"]) == {"body_acceleration", "suspension_deflection", "wheel_dynamic_load"}
    assert all(v > 0 for v in summary["rms"].values())


def test_simulate_random_road_writes_timeseries_psd_and_summary(tmp_path, capsys):
    out = tmp_path / "sim"
    summary = run_json(capsys, "simulate", "--road", "random", "--road-class", "D", "--seed", "4",
                       "--duration", "4", "--transient", "1", "--mu", "1.8", "--out", str(out))
    assert summary["suspension"]["mu"] == 1.8 and summary["road"]["road_class"] == "D"
    header, rows = read_csv(out / "timeseries.csv")
    assert header[:3] == ["time", "x0", "body_acceleration"] and len(rows) == 4001
    header, rows = read_csv(out / "psd.csv")
    assert header[0] == "frequency_hz" and len(rows) > 10
    for name in ("timeseries.png", "psd.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads((out / "summary.json").read_text()) == summary


def test_simulate_measured_profile_from_a_parameter_file(tmp_path, capsys):
    profile = tmp_path / "road.csv"
    profile.write_text("distance_m,elevation_m\n" + "".join(f"{d},{0.01 * (d % 3 == 0)}\n" for d in range(0, 41)))
    params = tmp_path / "design.toml"
    params.write_text("c = 1400.0\nlambda_max = 0.05\ncontrol = \"passive\"\n")
    out = tmp_path / "p"
    summary = run_json(capsys, "simulate", "--road", "profile", "--profile", str(profile), "--speed", "10",
                       "--params", str(params), "--out", str(out), "--transient", "0.5")
    assert summary["duration"] == pytest.approx(4.0) and summary["suspension"]["control"] == 0
    assert summary["suspension"]["c"] == 1400.0 and summary["switches"] == 0


@pytest.mark.parametrize("command", ["sweep", "compare"])
def test_sweep_and_compare_write_gains_and_peaks(tmp_path, capsys, command):
    out = tmp_path / command
    summary = run_json(capsys, command, "--fmin", "1", "--fmax", "12", "--points", "9", "--workers", "2",
                       "--out", str(out))
    header, rows = read_csv(out / f"{command}.csv")
    assert len(rows) == 9 and "body_acceleration_gain" in header
    assert (out / f"{command}.png").is_file()
    assert set(summary["peaks"]) == {"body_acceleration", "suspension_deflection", "wheel_dynamic_load"}
    if command == "compare":
        assert "body_acceleration_averaging_gain" in header
        assert all(v < 0.05 for v in summary["max_relative_difference"].values())


@pytest.mark.parametrize("argv, words", [
    (["simulate", "--mu", "2.5", "--duration", "3"], "mu = 2.5 is not allowed; allowed: 1.000001 <= mu <= 2"),
    (["simulate", "--step", "-1"], "argument --step: '-1' is not allowed"),
    (["simulate", "--control", "maybe"], "argument --control: invalid choice: 'maybe'"),
    (["simulate", "--road", "profile"], "argument --profile: required"),
    (["sweep", "--fmin", "5", "--fmax", "2"], "argument --fmax: 2.0 Hz must exceed --fmin 5.0 Hz"),
    (["simulate", "--params", "missing.toml"], "argument --params: cannot read missing.toml"),
])
def test_bad_arguments_exit_2_with_a_message_and_no_traceback(tmp_path, argv, words):
    proc = subprocess.run([*FOSUSP, *argv, "--out", str(tmp_path / "x")], capture_output=True, text=True,
                          cwd=tmp_path, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert words in proc.stderr and "Traceback" not in proc.stderr


def test_bad_parameter_file_names_the_key(tmp_path):
    params = tmp_path / "p.json"
    params.write_text('{"mu": 1.5, "zeta": 3}')
    proc = subprocess.run([*FOSUSP, "simulate", "--params", str(params)], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 2 and "unknown parameter(s) ['zeta']" in proc.stderr


@pytest.mark.parametrize("method, stem", [("ga", "ga"), ("pareto", "pareto")])
def test_optimise_writes_history_optimum_and_plots(tmp_path, capsys, method, stem):
    out = tmp_path / method
    summary = run_json(capsys, "optimise", "--method", method, "--population", "4", "--generations", "2",
                       "--duration", "3", "--transient", "1", "--workers", "2", "--out", str(out))
    assert summary["generations"] == 2 and summary["failures"] == []
    for suffix in ("_history.csv", "_optimum.csv", "_population.csv", "_convergence.png"):
        assert (out / f"{stem}{suffix}").is_file(), suffix
    designs = summary["optimum"]["designs"]
    assert all(d["lambda_min"] <= d["lambda_max"] for d in designs)
    if method == "ga":
        assert (out / "table4.md").read_text().count("\n") >= 6 and len(designs) == 1
    else:
        assert (out / "pareto_pareto.png").is_file()
