"""Both FMUs in the FMU Compliance Checker (modelica-tools/FMUComplianceChecker, on FMI Library 2.0.3).

Runs when the environment variable FOSUSP_FMUCHECK names the checker's executable (skipped otherwise).  The
checker reads the modelDescription.xml, then simulates as co-simulation for 2 s with a communication step
of 1 ms on a class-C road given as its input CSV, every step written out (``-n 0``); the pythonfmu FMU gets
the host environment, the native one an environment of ``PATH`` alone.  The checker must report no warning
and no error of its own or of the FMU.

Its timing: it sets the input in the instantiated state and at each ``t`` before ``doStep(t, h)``, with
``t`` the running sum of h (not ``k h``) and the input interpolated linearly there
(``v1 (1 - l) + v2 l``, ``l = (t - t1) / (t2 - t1)``), and reads the outputs after the step.  fmpy with
that call sequence, the same sums and the same interpolation gives its numbers bit for bit (the checker
writes ``%.16E``, 17 significant digits: every double exactly; measured here: equal, both FMUs).  The
checker sets no parameter, so the case is the FMU's defaults.

Measured for scale (not asserted; the difference of a 20 s and a 2 s run, medians of 5, three times at load
averages 1.9 to 2.1): 16-17 us per step with the native FMU, 617-868 us with the pythonfmu FMU (the checker
reads each of the 15 outputs with a call of its own).
"""
from __future__ import annotations

import os
import shutil
import subprocess

import numpy as np
import pytest

from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension

from test_c_host import OUTPUTS, describe, host_environment  # noqa: F401 (host_environment: a fixture)
from test_fmusim import DURATION, INTEGER_OUTPUTS, STEP, fmpy_sequence, read_result_csv, write_road_csv
from test_native_c_host import native  # noqa: F401 (a fixture)

TIMEOUT = 300


@pytest.fixture(scope="module")
def checker() -> str:
    name = os.environ.get("FOSUSP_FMUCHECK")
    if not name:
        pytest.skip("FOSUSP_FMUCHECK is not set: set it to the FMU Compliance Checker's executable "
                    "(fmuCheck.linux64) to run")
    path = shutil.which(name)
    if path is None:
        pytest.fail(f"FOSUSP_FMUCHECK = {name!r} is not an executable program")
    return path


def interpolated(times: np.ndarray, values: np.ndarray, t: float) -> float:
    """The checker's linear interpolation of its input at t (times increasing)."""
    if t <= times[0]:
        return float(values[0])
    if t >= times[-1]:
        return float(values[-1])
    i2 = int(np.searchsorted(times, t, side="left"))   # the first time >= t
    t1, t2 = float(times[i2 - 1]), float(times[i2])
    weight = (t - t1) / (t2 - t1)
    return float(values[i2 - 1]) * (1.0 - weight) + float(values[i2]) * weight


def checker_steps(road) -> list:
    """(t, h, x0) of the checker's steps: t the running sum of h, the last step cut to end at DURATION."""
    steps, t, h = [], 0.0, STEP
    while t < DURATION:
        t_next = t + h
        if t_next > DURATION - 1e-3 * h:
            h, t_next = DURATION - t, DURATION
        steps.append((t, h, interpolated(road.time, road.value, t)))
        t = t_next
    return steps


@pytest.mark.parametrize("packaging", ["native", "pythonfmu"])
def test_compliance_checker_passes_and_simulates_the_fmu_as_fmpy_does(checker, packaging, native, session,
                                                                     host_environment, tmp_path):
    fmu_session = native if packaging == "native" else session
    env = {"PATH": "/usr/bin:/bin"} if packaging == "native" else host_environment
    road = RandomRoad().sample_steps(STEP, DURATION)
    inputs, result = write_road_csv(road, tmp_path / "road.csv"), tmp_path / "result.csv"
    unpack = tmp_path / "unpack"
    unpack.mkdir()
    proc = subprocess.run([checker, "-k", "cs", "-h", repr(STEP), "-n", "0", "-s", repr(DURATION), "-i", str(inputs),
                           "-o", str(result), "-l", "3", "-t", str(unpack), str(fmu_session.fmu_path)],
                          env=env, capture_output=True, text=True, timeout=TIMEOUT)
    summary = proc.stdout + proc.stderr
    assert proc.returncode == 0 and result.is_file(), describe(proc)
    assert "0 warning(s) and error(s)" in summary and "0 Warning(s)" in summary and "0 Error(s)" in summary, summary
    data = read_result_csv(result)
    steps = checker_steps(road)
    np.testing.assert_array_equal(data["time"], [0.0] + [t + h for t, h, _ in steps[:-1]] + [DURATION])
    assert np.max(np.abs(data["x1"])) > 1e-3 and data["switch_count"][-1] > 0   # not trivial
    expected = fmpy_sequence(fmu_session, Suspension(), road.value[0], steps)
    for name in OUTPUTS + INTEGER_OUTPUTS:
        np.testing.assert_array_equal(data[name], expected[name], err_msg=name)
