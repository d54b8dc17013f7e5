"""The command line given values and files no one should give it: each refused with exit status 2 and one
line naming what is wrong and what is allowed, before anything runs, and nothing lost or left behind.

The table :data:`CASES` holds every case with its expected message; the fuzz at the end draws option
values and file contents and checks the property behind the table: no input makes ``fosusp`` exit 1 (a
bug) or raise; every input is refused with exit status 2, or passes every check and reaches the point
where the run would start (stopped there, so the fuzz simulates nothing and stays bounded).

The cases run in this process (``fosusp_fmu.cli.main``); those about the process itself (stdout, the
``FOSUSP_FMU`` environment variable, which a process reads once) run a real ``fosusp``.  The memory cases
ask for at least 300 GiB (``demo --duration 1e6``: 1e9 steps; ``simulate --step 1e-9``: about 11 TiB) or
for more than a number can count, so they are refused on any machine with less memory than that available.
"""
from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Optional, Sequence

import pytest
from hypothesis import HealthCheck, event, example, given, settings, strategies as st

from fosusp_fmu import cli

FOSUSP = [sys.executable, "-m", "fosusp_fmu.cli"]
TINY_OPTIMISE = ["optimise", "--population", "2", "--generations", "1", "--duration", "1", "--transient", "0.2",
                 "--workers", "1"]
TINY_RESUME = [*TINY_OPTIMISE[:3], "--generations", "2", *TINY_OPTIMISE[5:]]
HARMONIC = ["simulate", "--road", "harmonic", "--duration", "0.5", "--transient", "0.1", "--no-baseline"]
DEEP = "[" * 100_000 + "]" * 100_000
PLAIN = "is not a number in plain ASCII decimal notation (like 20, -0.5 or 1e-3)"
OUT_OF_RANGE = "is out of range; a number must be 0 or between 2.225e-308 and 1.798e+308 in magnitude"


@dataclass(frozen=True)
class Case:
    """One misuse: the arguments, the files they name (name -> text, or ``FIFO``/``LOOP`` for a named pipe
    or a symbolic link to itself), and the words the one error line must hold."""

    argv: Sequence[str]
    words: str
    files: Dict[str, str] = field(default_factory=dict)


FIFO, LOOP = object(), object()
CASES = {
    # work lost: the result could not be written where asked, found only after the whole run
    "checkpoint-inside-out": Case([*TINY_OPTIMISE, "--checkpoint", "res/ga.json", "--out", "res"],
                                  "argument --checkpoint: res/ga.json lies inside --out res, which the result "
                                  "replaces as a whole"),
    "checkpoint-is-out": Case([*TINY_OPTIMISE, "--checkpoint", "res", "--out", "res"],
                              "argument --checkpoint: res lies inside --out res"),
    # unbounded input
    "params-dev-zero": Case(["simulate", "--params", "/dev/zero"], "argument --params: /dev/zero is a character "
                                                                   "device; give a regular file"),
    "profile-dev-zero": Case(["simulate", "--road", "profile", "--profile", "/dev/zero"],
                             "argument --profile: /dev/zero is a character device; give a regular file"),
    "checkpoint-dev-zero": Case([*TINY_OPTIMISE, "--checkpoint", "/dev/zero"],
                                "argument --checkpoint: /dev/zero is a character device; give a regular file"),
    "params-fifo": Case(["simulate", "--params", "p.toml"], "argument --params: p.toml is a FIFO (named pipe)",
                        {"p.toml": FIFO}),
    "profile-fifo": Case(["simulate", "--road", "profile", "--profile", "r.csv"],
                         "argument --profile: r.csv is a FIFO (named pipe)", {"r.csv": FIFO}),
    "checkpoint-fifo": Case([*TINY_OPTIMISE, "--checkpoint", "ga.json"],
                            "argument --checkpoint: ga.json is a FIFO (named pipe)", {"ga.json": FIFO}),
    "params-too-large": Case(["simulate", "--params", "p.json"], "argument --params: p.json is larger than 1 MiB, "
                                                                 "the limit for a TOML or JSON file",
                             {"p.json": " " * (1 << 20) + "{}"}),
    "params-json-deep": Case(["simulate", "--params", "p.json"], "argument --params: p.json nests arrays or objects "
                                                                 "100000 levels deep; at most 64 are allowed",
                             {"p.json": DEEP}),
    "params-toml-deep": Case(["simulate", "--params", "p.toml"], "argument --params: p.toml nests arrays or tables "
                                                                 "too deep", {"p.toml": "m1 = " + DEEP}),
    "params-json-long-integer": Case(["simulate", "--params", "p.json"], "argument --params: p.json holds an integer "
                                                                         "of more than 4300 digits",
                                     {"p.json": '{"m1": ' + "9" * 5000 + "}"}),
    "params-toml-long-integer": Case(["simulate", "--params", "p.toml"], "argument --params: p.toml holds an integer "
                                                                         "of more than 4300 digits",
                                     {"p.toml": "m1 = " + "9" * 5000}),
    "checkpoint-long-integer": Case([*TINY_OPTIMISE, "--checkpoint", "ga.json"], "argument --checkpoint: ga.json "
                                                                                 "holds an integer of more than 4300",
                                    {"ga.json": '{"schema": ' + "9" * 5000 + "}"}),
    "params-internal-step-zero": Case(["sweep", "--params", "p.toml"], "argument --params: internal_step = 0.0 is not "
                                                                       "allowed; it must be a number > 0",
                                      {"p.toml": "internal_step = 0.0\n"}),
    "checkpoint-json-deep": Case([*TINY_OPTIMISE, "--checkpoint", "ga.json"],
                                 "argument --checkpoint: ga.json nests arrays or objects 100000 levels deep",
                                 {"ga.json": DEEP}),
    # sizes bounded before anything is allocated
    "simulate-step-1e-9": Case(["simulate", "--step", "1e-9"], "argument --step/--duration: the run of 20 s at "
                                                               "1e-09 s steps (2e+10 steps, 2 run(s) of 15 outputs) "
                                                               "needs about"),
    "simulate-duration-1e7": Case(["simulate", "--duration", "1e7"], "argument --step/--duration: the run of 1e+07 s "
                                                                     "at 0.001 s steps (1e+10 steps"),
    "demo-duration-1e6": Case(["demo", "--duration", "1e6"], "argument --step/--duration: the run of 1e+06 s at "
                                                             "0.001 s steps (1e+09 steps, 2 run(s) of 7 outputs)"),
    "simulate-duration-1e308": Case(["simulate", "--duration", "1e308"], "(inf steps, 2 run(s) of 15 outputs) needs "
                                                                         "more memory than can be counted"),
    "demo-duration-1e308": Case(["demo", "--duration", "1e308"], "needs more memory than can be counted"),
    "simulate-step-1e-320": Case(["simulate", "--step", "1e-320"], f"argument --step: '1e-320' {OUT_OF_RANGE}"),
    "demo-step-1e-320": Case(["demo", "--step", "1e-320"], f"argument --step: '1e-320' {OUT_OF_RANGE}"),
    "sweep-fmin-1e-300": Case(["sweep", "--fmin", "1e-300"], "argument --fmin/--step: the run at --fmin 1e-300 Hz "
                                                             "of 1.4e+301 s at 0.0005 s steps"),
    "sweep-step-1e-300": Case(["sweep", "--step", "1e-300"], "argument --fmin/--step: the run at --fmin 0.5 Hz of "
                                                             "28 s at 1e-300 s steps"),
    "sweep-points": Case(["sweep", "--points", "100000"], "argument --points: '100000' is not allowed; it must be "
                                                          "an integer between 2 and 10000"),
    "demo-speed-1e-320": Case(["demo", "--speed", "1e-320"], f"argument --speed: '1e-320' {OUT_OF_RANGE}"),
    "transient-leaves-one-sample": Case(["simulate", "--road", "harmonic", "--duration", "0.5", "--step", "0.5",
                                         "--transient", "0.1"],
                                        "argument --transient: 0.1 s leaves 1 sample(s) of the 0.5 s run at 0.5 s "
                                        "steps; the indices need at least 2"),
    "workers-per-cpu": Case([*TINY_OPTIMISE[:-2], "--workers", "100000"], "argument --workers: '100000' is not "
                                                                          "allowed; it must be an integer between 1"),
    "scheduler-timeout-1e308": Case(["optimise", "--scheduler", "tcp://127.0.0.1:1", "--scheduler-timeout", "1e308"],
                                    "argument --scheduler-timeout: '1e308' is not allowed; it must be a number > 0 "
                                    "and <= 86400 (a day)"),
    # files and paths
    "out-symlink-loop": Case(["simulate", "--out", "loop/res"], "argument --out: loop/res cannot be reached: Too "
                                                                "many levels of symbolic links", {"loop": LOOP}),
    "profile-1e308": Case(["simulate", "--road", "profile", "--profile", "r.csv"],
                          "argument --step/--duration: the run of 5e+306 s at 0.001 s steps", {"r.csv": "0,0\n1e308,0.01\n"}),
    "profile-span-overflows": Case(["simulate", "--road", "profile", "--profile", "r.csv"],
                                   "argument --profile: r.csv: the distances span -1e+308 to 1e+308 m",
                                   {"r.csv": "-1e308,0\n1e308,0.01\n"}),
    "profile-field-too-long": Case(["simulate", "--road", "profile", "--profile", "r.csv"],
                                   "argument --profile: r.csv, line 2: field larger than field limit",
                                   {"r.csv": "0,0\n1," + "1" * 200_000 + "\n"}),
    "profile-speed-too-slow": Case(["simulate", "--road", "profile", "--profile", "r.csv", "--step", "0.1"],
                                   "argument --profile: r.csv takes 0.05 s to drive at 20 m/s, less than one step",
                                   {"r.csv": "0,0\n1,0\n"}),
    "toml-onto-device": Case(["params", "--toml", "/dev/null"], "argument --toml: cannot write /dev/null: it exists "
                                                                "and is not a regular file"),
    # accepted silently before
    "underscore-number": Case(["simulate", "--duration", "1_0"], f"argument --duration: '1_0' {PLAIN}"),
    "underscore-integer": Case(["simulate", "--seed", "1_0"], "argument --seed: '1_0' is not an integer in plain "
                                                              "ASCII decimal notation"),
    "arabic-indic-number": Case(["simulate", "--speed", "\u0662\u0660"], f"argument --speed: '\u0662\u0660' {PLAIN}"),
    "padded-number": Case(["simulate", "--speed", " 20"], f"argument --speed: ' 20' {PLAIN}"),
    "profile-underscore": Case(["simulate", "--road", "profile", "--profile", "r.csv"],
                               f"argument --profile: r.csv, line 2: '1_0' {PLAIN}", {"r.csv": "0,0\n1_0,0.01\n"}),
    "profile-arabic-indic": Case(["simulate", "--road", "profile", "--profile", "r.csv"],
                                 f"argument --profile: r.csv, line 2: '\u0661' {PLAIN}", {"r.csv": "0,0\n\u0661,0\n"}),
    "outputs-duplicate": Case(["simulate", "--outputs", "x0,inertance,x0"], "argument --outputs: ['x0'] given more "
                                                                            "than once"),
    "outputs-padded": Case(["simulate", "--outputs", "x0, inertance"], "argument --outputs: [' inertance'] is not "
                                                                       "allowed; give comma-separated names without "
                                                                       "spaces"),
    "outputs-empty-entry": Case(["simulate", "--outputs", "x0,,inertance"], "argument --outputs: [''] is not "
                                                                            "allowed"),
    "simulate-frequency-5000": Case(["simulate", "--road", "harmonic", "--frequency", "5000"],
                                    "argument --frequency: 5000 Hz is above 70 Hz, the highest frequency a 0.001 s "
                                    "step with internal_step 0.0005 s resolves"),
}


def _make(folder: Path, files: Dict[str, object]) -> None:
    for name, content in files.items():
        path = folder / name
        if content is FIFO:
            os.mkfifo(path)
        elif content is LOOP:
            path.symlink_to(name)
        else:
            path.write_text(content)


def run_cli(argv, capsys):
    """``fosusp argv`` in this process: (exit status, stderr); a refused argument's SystemExit included."""
    try:
        status = cli.main([str(a) for a in argv])
    except SystemExit as exc:
        status = exc.code
    return status, capsys.readouterr().err


def error_line(status, err: str) -> str:
    """The one ``fosusp`` error line of a refusal (exit status 2, no traceback)."""
    assert status == 2, err
    assert "Traceback" not in err, err
    lines = [line for line in err.splitlines() if line.startswith("fosusp")]
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize("name", sorted(CASES))
def test_misuse_is_refused_with_exit_2_naming_it_and_nothing_is_left(name, tmp_path, monkeypatch, capsys):
    case = CASES[name]
    monkeypatch.chdir(tmp_path)
    _make(tmp_path, case.files)
    before = sorted(p.name for p in tmp_path.iterdir())
    out = [] if case.argv[0] in ("demo", "params") or "--out" in case.argv else ["--out", "res"]
    line = error_line(*run_cli([*case.argv, *out], capsys))
    assert case.words in line
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no result, no hidden folder, no checkpoint


# --- checkpoints ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def checkpoint_text(tmp_path_factory):
    """The JSON text of a real one-generation checkpoint of TINY_OPTIMISE (one GA run in a subprocess)."""
    folder = tmp_path_factory.mktemp("good")
    proc = subprocess.run([*FOSUSP, *TINY_OPTIMISE, "--checkpoint", "ga.json", "--out", "a", "--json"], cwd=folder,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return (folder / "ga.json").read_text()


@pytest.mark.parametrize("edit, words", [
    (lambda s: s.update(failures={}), "its failures, {}, are not a list of failed evaluations"),
    (lambda s: s["history"][0].update(failed=1), "its history counts [1] failed evaluation(s) per generation, its "
                                                 "list of failures holds 0"),
    (lambda s: s.update(failures=[{"generation": 1}]), "its history counts [0] failed evaluation(s) per generation, "
                                                       "its list of failures holds 1"),
    (lambda s: s.update(history={}), "its history is not a list of generations"),
], ids=["failures-object", "failures-missing", "failures-extra", "history-object"])
def test_a_checkpoint_whose_failures_do_not_match_its_history_is_refused_and_kept(edit, words, checkpoint_text,
                                                                                 tmp_path, monkeypatch, capsys):
    state = json.loads(checkpoint_text)
    edit(state)
    checkpoint = tmp_path / "ga.json"
    checkpoint.write_text(json.dumps(state))
    before = checkpoint.read_bytes()
    monkeypatch.chdir(tmp_path)
    line = error_line(*run_cli([*TINY_RESUME, "--checkpoint", "ga.json", "--out", "res"], capsys))
    assert f"argument --checkpoint: ga.json is a corrupt checkpoint ({words}" in line
    assert checkpoint.read_bytes() == before and sorted(p.name for p in tmp_path.iterdir()) == ["ga.json"]


def test_a_checkpoint_given_as_a_symlink_stays_one_and_its_target_is_written(checkpoint_text, tmp_path):
    from fosusp_fmu.design.optimisation import save_checkpoint

    target, link = tmp_path / "store" / "ga.json", tmp_path / "ga.json"
    target.parent.mkdir()
    target.write_text(checkpoint_text)
    link.symlink_to(target)
    state = json.loads(checkpoint_text) | {"generations": 7}
    save_checkpoint(link, state)
    assert link.is_symlink() and link.resolve() == target
    assert json.loads(target.read_text())["generations"] == 7
    assert sorted(p.name for p in target.parent.iterdir()) == ["ga.json"]  # no temporary file left


# --- writes that fail: a full disk names the file, the old file is kept -------------------------
def _full_disk(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_a_template_on_a_full_disk_names_it_and_keeps_the_old_file(tmp_path, monkeypatch, capsys):
    """The disk fills as the template is flushed (os.fsync raising ENOSPC stands in for the file system)."""
    template = tmp_path / "all.toml"
    template.write_text("m1 = 320.0\n")
    monkeypatch.setattr("fosusp_fmu.files.writing.os.fsync", _full_disk)
    line = error_line(*run_cli(["params", "--toml", template], capsys))
    assert line == f"fosusp: error: argument --toml: cannot write {template}: No space left on device"
    assert template.read_text() == "m1 = 320.0\n"  # not a 0-byte file
    assert sorted(p.name for p in tmp_path.iterdir()) == ["all.toml"]


def test_a_result_on_a_full_disk_names_the_result_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr("fosusp_fmu.cli.simulate.write_csv", _full_disk)
    line = error_line(*run_cli([*HARMONIC, "--out", tmp_path / "res"], capsys))
    assert line == f"fosusp: error: cannot use {tmp_path / 'res'}: No space left on device"
    assert list(tmp_path.iterdir()) == []


def test_build_on_a_full_disk_is_one_line_naming_dest_and_removes_the_folder_it_made(tmp_path, monkeypatch, capsys):
    """The first FMU's build fails as the disk fills (an OSError from the builder stands in for it; a real
    full file system follows below where mounting one is permitted)."""
    monkeypatch.setattr("fosusp_fmu.cli.build.build_fmu", _full_disk)
    dest = tmp_path / "dist"
    line = error_line(*run_cli(["build", "--dest", dest], capsys))
    assert line == f"fosusp: error: argument --dest: cannot write into {dest}: No space left on device"
    assert list(tmp_path.iterdir()) == []


def test_build_into_a_real_full_file_system(tmp_path):
    """A 200 KiB tmpfs (skipped where mounting is not permitted): pythonfmu's builder fails inside, its
    report of the full disk becomes the one line."""
    mount = tmp_path / "tiny"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(mount)], capture_output=True).returncode:
        pytest.skip("mounting a tmpfs is not permitted here")
    try:
        proc = subprocess.run([*FOSUSP, "build", "--dest", str(mount / "dist")], capture_output=True, text=True,
                              timeout=600)
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr.strip().splitlines()[-1] == (f"fosusp: error: argument --dest: cannot write into "
                                                        f"{mount / 'dist'}: No space left on device")
        assert "Traceback" not in proc.stderr and list(mount.iterdir()) == []
    finally:
        subprocess.run(["umount", str(mount)], check=True)


# --- names and links ---------------------------------------------------------------------------
@pytest.mark.parametrize("length", [232, 255])
def test_out_names_up_to_the_file_systems_limit_work(length, tmp_path, capsys):
    """The hidden folder of a long name is named by a digest of it (a name may have 255 bytes)."""
    out = tmp_path / ("r" * length)
    status, err = run_cli([*HARMONIC, "--json", "--out", out], capsys)
    assert status == 0, err
    assert json.loads((out / "summary.json").read_text())["command"] == "simulate"
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


# --- the process: stdout, FOSUSP_FMU --------------------------------------------------------------
@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["simulate", "--help"], ["params", "--json"]])
def test_output_into_a_full_device_exits_2_naming_stdout(argv):
    with open("/dev/full", "w") as full:
        proc = subprocess.run([*FOSUSP, *argv], stdout=full, stderr=subprocess.PIPE, text=True, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == "fosusp: error: cannot write to the standard output: No space left on device"


def _road_fmu() -> Path:
    from fosusp_fmu.packaging.road_fmu import ensure_road_fmu

    return ensure_road_fmu()


@pytest.mark.parametrize("chosen, words", [
    (lambda tmp: tmp / "notes.txt", "is not an FMU (not a zip archive"),
    (lambda tmp: tmp / "empty.zip", "is not an FMU (it has no modelDescription.xml)"),
    (lambda tmp: _road_fmu(), "is the FMU 'ISO8608Road', not the suspension FMU (it lacks body_acceleration"),
], ids=["text-file", "zip-without-description", "road-fmu"])
def test_fosusp_fmu_naming_something_else_than_the_suspension_fmu_is_refused(chosen, words, tmp_path):
    import zipfile

    (tmp_path / "notes.txt").write_text("not an FMU\n")
    zipfile.ZipFile(tmp_path / "empty.zip", "w").close()
    path = chosen(tmp_path)
    proc = subprocess.run([*FOSUSP, "params"], capture_output=True, text=True, timeout=600,
                          env={**os.environ, "FOSUSP_FMU": str(path)})
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip() == proc.stderr.strip().splitlines()[0]
    assert f"fosusp: error: FOSUSP_FMU = '{path}' {words}" in proc.stderr


# --- the property: no input exits 1 ---------------------------------------------------------------
class Accepted(BaseException):
    """Raised where a run would start: every check passed (a BaseException, so the CLI does not catch it)."""


def _accepted(*args, **kwargs):
    raise Accepted()


NASTY = ["0", "-0", "-1", "1e-320", "5e-324", "2.2250738585072014e-308", "1e-300", "1e308", "1.8e308", "1e400",
         "-1e400", "nan", "inf", "-inf", "1_0", "\u0661\u0660", "\uff11", " 1", "1 ", "0x10", "", "1e", "e3", ".", "+",
         "+.5e-3", "5.", "9" * 40, "3" * 5000, "1e-9", "1e7", "0.0015", "0.5", "2", "20", "5000", "100000", "\x00"]
VALUES = st.one_of(st.sampled_from(NASTY), st.floats().map(repr), st.integers().map(str),
                   st.text(max_size=6), st.floats(min_value=1e-6, max_value=1e6).map(lambda x: f"{x:g}"))
OPTIONS = {
    "simulate": ["--duration", "--step", "--transient", "--speed", "--seed", "--output-interval", "--outputs",
                 "--mu", "--m1", "--internal-step", "--frequency", "--amplitude"],
    "demo": ["--duration", "--step", "--transient", "--speed", "--seed"],
    "sweep": ["--fmin", "--fmax", "--points", "--step", "--amplitude", "--workers", "--internal-step"],
    "optimise": ["--population", "--generations", "--duration", "--step", "--transient", "--speed", "--road-seed",
                 "--workers", "--seed"],
}
PREFIX = {"simulate": ["simulate", "--no-baseline"], "demo": ["demo"], "sweep": ["sweep"], "optimise": ["optimise"]}


@st.composite
def invocations(draw):
    command = draw(st.sampled_from(sorted(OPTIONS)))
    argv = list(PREFIX[command])
    if command == "simulate" and draw(st.booleans()):
        argv += ["--road", "harmonic"]
    for option in draw(st.lists(st.sampled_from(OPTIONS[command]), min_size=1, max_size=3, unique=True)):
        argv += [option, draw(VALUES)]
    return argv


@pytest.fixture
def stopped_at_the_run(monkeypatch, tmp_path):
    """The CLI with every run stopped where it would start (after all checks), in an empty folder."""
    for target in ("fosusp_fmu.cli.simulate.road_samples", "fosusp_fmu.cli.demo.road_samples",
                   "fosusp_fmu.cli.sweep.result_folder", "fosusp_fmu.cli.optimise._engine"):
        monkeypatch.setattr(target, _accepted)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _outcome(argv, capsys) -> str:
    """'refused' (exit 2, one line, no traceback) or 'accepted'; anything else fails the test."""
    try:
        status, err = run_cli(argv, capsys)
    except Accepted:
        capsys.readouterr()
        event("accepted")
        return "accepted"
    event("refused: " + error_line(status, err).split(":")[2].strip()[:40])  # shown by --hypothesis-show-statistics
    return "refused"


FUZZ = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


@FUZZ
@given(argv=invocations())
def test_no_option_value_makes_the_cli_exit_1(argv, stopped_at_the_run, capsys):
    _outcome([*argv, "--out", "res"] if argv[0] != "demo" else argv, capsys)
    assert [p for p in stopped_at_the_run.iterdir() if p.name.startswith(".")] == []  # no hidden folder left


LINES = st.lists(st.tuples(VALUES, VALUES).map(",".join) | VALUES, max_size=5).map("\n".join)
TOML_VALUES = st.one_of(st.sampled_from(["0", "0.0", "-1", "1e-300", "1e308", "nan", "inf", "-inf", "true", '"avs"',
                                          '"passive"', "[1]", "{a = 1}", "1979-05-27", "9" * 5000, "1", "2", "0.1"]),
                        VALUES)
PARAMETER_FILES = st.one_of(
    st.dictionaries(st.sampled_from(["m1", "mu", "control", "internal_step", "memory_tolerance", "lambda_min",
                                     "fractional_memory"]),
                    TOML_VALUES, min_size=1, max_size=3).map(lambda d: "\n".join(f"{k} = {v}" for k, v in d.items())),
    st.text(max_size=40))


@settings(FUZZ, max_examples=300)
@example(kind="p.toml", text="internal_step = 0", command=["sweep"])  # inputs that once exited 1, kept as examples
@example(kind="p.json", text='{"m1": ' + "9" * 5000 + "}", command=["sweep"])
@example(kind="r.csv", text="0,0\n1," + "1" * 200_000, command=["simulate"])
@given(kind=st.sampled_from(["p.toml", "p.json", "r.csv"]), text=st.one_of(PARAMETER_FILES, LINES),
       command=st.sampled_from([["simulate", "--no-baseline"], ["simulate", "--road", "harmonic"], ["sweep"]]))
def test_no_file_content_makes_the_cli_exit_1(kind, text, command, stopped_at_the_run, capsys):
    (stopped_at_the_run / kind).write_text(text)
    if kind == "r.csv":
        command, argv = ["simulate", "--no-baseline"], ["--road", "profile", "--profile", kind]
    else:
        argv = ["--params", kind]
    _outcome([*command, *argv, "--out", "res"], capsys)


def _leaves(value, path=()):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _leaves(v, (*path, i))
    yield path


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data())
def test_no_edited_checkpoint_makes_the_cli_exit_1(data, checkpoint_text, stopped_at_the_run, capsys):
    """One value of a real checkpoint replaced by a drawn JSON value, or the text cut short."""
    state = json.loads(checkpoint_text)
    paths = list(_leaves(state))[:-1]  # every value but the document itself
    where = data.draw(st.sampled_from(paths))
    new = data.draw(st.one_of(st.none(), st.booleans(), st.integers(), st.floats(), st.text(max_size=4),
                              st.just([]), st.just({}), st.just([[1.0]])))
    holder = state
    for key in where[:-1]:
        holder = holder[key]
    holder[where[-1]] = new
    text = json.dumps(state)
    if data.draw(st.booleans()):
        text = text[:data.draw(st.integers(0, len(text)))]
    (stopped_at_the_run / "ga.json").write_text(text)
    _outcome([*TINY_RESUME, "--checkpoint", "ga.json", "--out", "res"], capsys)
