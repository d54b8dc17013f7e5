"""Ctrl-C on a real ``fosusp`` process group, as a terminal sends it, at several moments of a run.

Each test starts the command in its own session (process group), waits for a moment (the signal
guard installed, or a line on stderr that shows which stage is running), sends SIGINT to the whole
group and checks: exit status 130, one ``fosusp: interrupted`` line and no traceback on stderr, no
process of the group left (workers included) within 10 s, and no partial output (neither the
``--out`` folder nor a hidden ``.partial`` folder).  The runs are long enough not to finish before the signal; waits are bounded.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Optional

import pytest

FOSUSP = [sys.executable, "-m", "fosusp_fmu.cli"]
STAGE_TIMEOUT = 120.0   # s: longest wait for a stage to show on stderr (a slow, shared machine)
EXIT_TIMEOUT = 60.0     # s: longest wait for the process to exit after SIGINT
GROUP_TIMEOUT = 10.0    # s: longest wait for every process of the group to be gone
#: a simulation that lasts seconds even through the compiled stepping loop (300 s at 20 internal steps per
#: 1 ms step: about 3 s per run on the native FMU), so that a signal 1 s into a run finds it still running
# each run about 5 s on the 2-core machine (100 substeps per 1 ms step), so that 1 s past its progress line is well
# inside it (at 20 substeps the SA-FOIB run took 1 s, and an interrupt 1 s in could land in the next run)
LONG_SIMULATE = ["simulate", "--duration", "300", "--internal-step", "1e-5", "--out", "out"]
LONG_SWEEP = ["sweep", "--fmin", "0.5", "--fmax", "3", "--points", "24", "--internal-step", "1e-5", "--workers", "2",
              "--out", "out"]
"""A sweep whose runs take 2-3 s on two workers (50 substeps per step): an interrupt a second into them lands
inside them, well before its files are written (at the default substep they took 0.3 s)."""


class Command:
    """A ``fosusp`` process in its own process group, with its stderr collected by a thread."""

    def __init__(self, argv, cwd: Path):
        self.proc = subprocess.Popen([*FOSUSP, *argv], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True)
        self.stderr = ""
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        while True:
            chunk = self.proc.stderr.read(1)
            if not chunk:
                return
            self.stderr += chunk

    def wait_for(self, text: str) -> None:
        deadline = time.monotonic() + STAGE_TIMEOUT
        while text not in self.stderr:
            assert self.proc.poll() is None, f"ended before {text!r} showed: {self.stderr}"
            assert time.monotonic() < deadline, f"{text!r} did not show within {STAGE_TIMEOUT} s: {self.stderr}"
            time.sleep(0.02)

    def wait_for_guard(self) -> None:
        """Wait until the command's signal guard is installed: the kernel lists SIGTERM among the signals
        it catches (Python itself catches SIGINT from its start, SIGTERM only through the guard).  Before
        that moment the interpreter is still starting, where no program can handle Ctrl-C."""
        status = Path(f"/proc/{self.proc.pid}/status")
        if not status.exists():
            pytest.skip("needs /proc to see when the signal handlers are installed")
        deadline = time.monotonic() + STAGE_TIMEOUT
        while True:
            caught = next(int(line.split()[1], 16) for line in status.read_text().splitlines()
                          if line.startswith("SigCgt:"))
            if caught & (1 << (signal.SIGTERM - 1)):
                return
            assert self.proc.poll() is None, f"ended before its guard was installed: {self.stderr}"
            assert time.monotonic() < deadline, f"no guard within {STAGE_TIMEOUT} s: {self.stderr}"
            time.sleep(0.005)

    def interrupt(self) -> int:
        assert self.proc.poll() is None, f"the run ended before the interrupt: {self.stderr}"
        os.killpg(self.proc.pid, signal.SIGINT)
        try:
            status = self.proc.wait(EXIT_TIMEOUT)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            pytest.fail(f"no exit within {EXIT_TIMEOUT} s of SIGINT: {self.stderr}")
        self._reader.join(5.0)
        self.proc.stdout.close()
        return status

    def group_is_empty(self) -> bool:
        deadline = time.monotonic() + GROUP_TIMEOUT
        while time.monotonic() < deadline:
            try:
                os.killpg(self.proc.pid, 0)
            except ProcessLookupError:
                return True
            time.sleep(0.05)
        return False


def interrupted(argv, cwd: Path, stage: Optional[str] = None, after: float = 0.0) -> str:
    """Run, interrupt at the moment given (``after`` seconds past the line ``stage`` on stderr, or past
    the installation of the signal guard, the earliest moment, when the slow imports run), check the
    common promises and return stderr."""
    command = Command(argv, cwd)
    if stage is not None:
        command.wait_for(stage)
    else:
        command.wait_for_guard()
    time.sleep(after)
    status = command.interrupt()
    assert status == 130, command.stderr
    assert "Traceback" not in command.stderr and "Exception ignored" not in command.stderr, command.stderr
    last = command.stderr.strip().splitlines()[-1]
    assert last.startswith("fosusp: interrupted"), command.stderr
    assert command.group_is_empty(), "a process of the interrupted run is still alive"
    assert not any(p.name.startswith(".out.partial") for p in cwd.iterdir()), list(cwd.iterdir())
    assert not (cwd / "out").exists()
    return last


@pytest.mark.parametrize("moment", [dict(), dict(stage="SA-FOIB:", after=0.0),
                                    dict(stage="SA-FOIB:", after=1.0), dict(stage="traditional:", after=0.3)],
                         ids=["starting", "first-run-start", "first-run", "baseline-run"])
def test_simulate_interrupted_exits_130_and_writes_nothing(tmp_path, fmu_path, moment):
    last = interrupted(LONG_SIMULATE, tmp_path, **moment)
    assert "nothing written" in last
    if moment.get("after", 0.0) > 0.0:  # well inside a run: stopped between two steps, says which and where
        assert f"in the {moment['stage'].rstrip(':')} run at t = " in last


def test_an_interrupted_run_leaves_the_previous_result_whole(tmp_path, fmu_path):
    assert subprocess.run([*FOSUSP, "simulate", "--duration", "2", "--transient", "0.5", "--out", "out",
                           "--json"], cwd=tmp_path, capture_output=True, timeout=300).returncode == 0
    before = {p.name: p.read_bytes() for p in (tmp_path / "out").iterdir()}
    command = Command(LONG_SIMULATE, tmp_path)
    command.wait_for("SA-FOIB:")
    time.sleep(0.5)
    assert command.interrupt() == 130 and command.group_is_empty()
    assert {p.name: p.read_bytes() for p in (tmp_path / "out").iterdir()} == before
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


@pytest.mark.parametrize("moment", [dict(after=0.2), dict(stage="frequency sweep", after=1.0)],
                         ids=["starting", "workers-running"])
def test_sweep_with_two_workers_interrupted_leaves_no_worker(tmp_path, fmu_path, moment):
    interrupted(LONG_SWEEP, tmp_path, **moment)


OPTIMISE = ["optimise", "--population", "6", "--generations", "20", "--duration", "20", "--transient", "1",
            "--workers", "2", "--out", "out"]


@pytest.mark.parametrize("moment", [dict(stage="simulating the traditional reference", after=0.3),
                                    dict(stage="GA on", after=1.5)],
                         ids=["reference-run", "first-generation"])
def test_optimise_interrupted_exits_130(tmp_path, fmu_path, moment):
    interrupted(OPTIMISE, tmp_path, **moment)


def test_optimise_interrupted_keeps_its_checkpoint_and_resumes(tmp_path, fmu_path):
    checkpoint = tmp_path / "ga.json"
    command = Command([*OPTIMISE, "--checkpoint", str(checkpoint)], tmp_path)
    command.wait_for("1/20")  # the first generation is finished and checkpointed
    time.sleep(0.3)
    assert command.interrupt() == 130 and command.group_is_empty()
    assert "Traceback" not in command.stderr
    state = json.loads(checkpoint.read_text())
    finished = state["generations"]
    assert f"the checkpoint {checkpoint} keeps {finished} finished generation(s)" in command.stderr.splitlines()[-1]
    assert finished >= 1 and not (tmp_path / "out").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ga.json"]  # no half-written checkpoint beside it
    resumed = subprocess.run([*FOSUSP, *OPTIMISE, "--generations", str(finished + 1), "--checkpoint",
                              str(checkpoint)], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert f"resumed from generation {finished}" in resumed.stderr
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["generations"] == finished + 1


# --- the policy itself, in this process ----------------------------------------------------------
def test_the_guard_defers_inside_fmi_calls_and_fmu_modules_and_raises_elsewhere():
    import threading as _threading

    from fosusp_fmu.fmi.interrupts import InterruptGuard, Interrupted

    guard = InterruptGuard()
    guard.install()
    try:
        guard.fmu_modules = {"safoib_fmu"}
        here = sys._getframe()
        assert not guard.in_fmu_code(here)  # plain harness code: raise at once
        fake_fmi_call = {"__name__": "fmpy.fmi1", "sys": sys}
        exec("def _call():\n    return sys._getframe()\n", fake_fmi_call)
        assert guard.in_fmu_code(fake_fmi_call["_call"]())  # fmpy still waiting for the library
        fmu_module = {"__name__": "safoib_fmu.inner", "sys": sys}
        exec("def step():\n    return sys._getframe()\n", fmu_module)
        assert guard.in_fmu_code(fmu_module["step"]())  # the model's own Python code
        frames = []
        thread = _threading.Thread(target=lambda: frames.append(sys._getframe()))
        thread.start()
        thread.join()
        assert guard.in_fmu_code(frames[0])  # a stack that does not start at this program's root
        guard._on_signal(signal.SIGINT, fmu_module["step"]())  # inside the FMU: only recorded
        assert guard.requested and not guard.raised
        with pytest.raises(Interrupted, match="interrupted at t = 1.5 s"):
            guard.check(1.5)  # ... and raised where the harness checks, between two steps
        guard.install()  # a fresh start
        with pytest.raises(Interrupted):
            guard._on_signal(signal.SIGINT, here)
        assert guard.requested and guard.raised
        guard._on_signal(signal.SIGINT, here)  # a second Ctrl-C during the clean-up is ignored
        with pytest.raises(Interrupted):  # but a swallowed interrupt still ends the run
            guard.check()
    finally:
        guard.uninstall()


def test_the_interruptible_session_reports_progress_and_stops_between_two_steps(fmu_path):
    """The Python loop's hook (progress, interrupt check) runs between two FMI calls every REPORT_EVERY steps and
    after the last; a pending interrupt stops the run at the next such point, with the instance freed."""
    from fosusp_fmu.fmi.session import REPORT_EVERY
    from fosusp_fmu.fmi.interruptible import InterruptibleSession
    from fosusp_fmu.fmi.interrupts import GUARD, Interrupted
    from fosusp_fmu.roads import HarmonicRoad
    from fosusp_fmu.suspension import Suspension

    samples = HarmonicRoad(0.01, 1.5).sample_steps(1e-3, 0.2)
    expected = list(samples.time[REPORT_EVERY::REPORT_EVERY]) + [samples.time[-1]]
    seen = []
    with InterruptibleSession(fmu_path, on_step=seen.append, stepping="python") as session:
        result = session.run(Suspension(), samples)
        assert seen == pytest.approx(expected, abs=1e-12) and len(result.time) == 201

        def interrupt_at_the_fourth_report(t):
            if len(seen) == len(expected) + 3:  # the first run's reports, then the 4th of this one
                GUARD.requested = True
            seen.append(t)

        session.on_step = interrupt_at_the_fourth_report
        try:
            with pytest.raises(Interrupted, match=rf"interrupted at t = {4 * REPORT_EVERY * 1e-3:g} s"):
                session.run(Suspension(), samples)
        finally:
            GUARD.requested = GUARD.raised = False
        assert len(seen) == len(expected) + 4
        again = session.run(Suspension(), samples)  # the stopped instance was freed: the session goes on
    assert again["body_acceleration"].tolist() == result["body_acceleration"].tolist()


# --- SIGTERM (kill, timeout, batch systems) -----------------------------------------------------
def test_sigterm_to_the_process_exits_143_says_which_run_and_writes_nothing(tmp_path, fmu_path):
    """``timeout`` and ``kill`` send SIGTERM to the process alone; it stops like Ctrl-C, between two steps."""
    command = Command(LONG_SIMULATE, tmp_path)
    command.wait_for("traditional:")
    time.sleep(0.5)
    os.kill(command.proc.pid, signal.SIGTERM)
    status = command.proc.wait(EXIT_TIMEOUT)
    command._reader.join(5.0)
    command.proc.stdout.close()
    assert status == 143, command.stderr
    assert "Traceback" not in command.stderr
    last = command.stderr.strip().splitlines()[-1]
    assert last.startswith("fosusp: terminated (SIGTERM) in the traditional run at t = ") and \
        last.endswith("; nothing written"), command.stderr
    assert command.group_is_empty()
    assert list(tmp_path.iterdir()) == []  # no hidden .out.partial folder either


def test_sigterm_to_the_group_ends_a_sweep_and_its_workers(tmp_path, fmu_path):
    """A batch system signals the whole process group: the workers end at once, the parent cleans up."""
    command = Command(LONG_SWEEP, tmp_path)
    command.wait_for("frequency sweep")
    time.sleep(1.0)
    os.killpg(command.proc.pid, signal.SIGTERM)
    status = command.proc.wait(EXIT_TIMEOUT)
    command._reader.join(5.0)
    command.proc.stdout.close()
    assert status == 143, command.stderr
    assert "Traceback" not in command.stderr
    assert command.stderr.strip().splitlines()[-1].startswith("fosusp: terminated (SIGTERM)")
    assert command.group_is_empty(), "a process of the terminated run is still alive"
    assert list(tmp_path.iterdir()) == []


def test_the_next_run_removes_what_killed_runs_left_and_says_so(tmp_path, fmu_path):
    """SIGKILL cannot be handled: its hidden folder stays until the next run into the same parent folder,
    which removes the folders of processes that no longer exist (and leaves those of running ones)."""
    ended = subprocess.Popen([sys.executable, "-c", "pass"])
    ended.wait()  # a process id that no longer exists
    dead = tmp_path / f".out.partial-{ended.pid}-abc123"
    alive = tmp_path / f".out.partial-{os.getpid()}-def456"  # this test process: a run still going
    other = tmp_path / f".other.partial-{ended.pid}-ghi789"  # another destination's: not ours to touch
    for folder in (dead, alive, other):
        folder.mkdir()
        (folder / "timeseries.csv").write_text("time\n")
    proc = subprocess.run([*FOSUSP, "simulate", "--road", "harmonic", "--duration", "0.5", "--transient", "0.1",
                           "--no-baseline", "--out", "out"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert f"fosusp: removed 1 folder(s) left by earlier runs that were killed: {dead.relative_to(tmp_path)}" \
        in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["out", alive.name, other.name])


def test_an_interrupt_python_had_to_ignore_is_not_printed_and_raises_at_the_next_check(monkeypatch):
    """Ctrl-C inside a weakref callback (the import system's lock callbacks run during the slow imports):
    Python ignores the exception the handler raises there; the guard keeps it from being printed as an error
    and :meth:`InterruptGuard.check` raises it.  Any other ignored exception still reaches the hook before."""
    import weakref

    from fosusp_fmu.fmi.interrupts import InterruptGuard, Interrupted

    reported = []
    monkeypatch.setattr(sys, "unraisablehook", lambda unraisable: reported.append(unraisable.exc_type))
    guard = InterruptGuard()
    guard.install()
    try:
        class Target:
            pass

        def interrupt_inside(_):
            signal.raise_signal(signal.SIGINT)

        def fail_inside(_):
            raise ValueError("an ordinary failure in a callback")

        for callback in (interrupt_inside, fail_inside):
            target = Target()
            ref = weakref.ref(target, callback)  # noqa: F841 (the callback runs when the target goes)
            del target
        assert reported == [ValueError]          # the interrupt was not reported, the other failure was
        with pytest.raises(Interrupted):
            guard.check()
    finally:
        guard.uninstall()
    assert sys.unraisablehook is not guard._on_unraisable
