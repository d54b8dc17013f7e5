"""What a sweep resolves: the bound of :func:`fosusp_fmu.studies.sweeps.resolved_frequency` against the exact
frequency response, and its refusal (or, with ``--skip-unresolved``, its warning) on the command line.

The FMU's gains depart from the exact ones as (f h)^2 (trapezoidal rule, internal substep h) plus a
term in (f T)^2 (the road held over the communication step T).  Tolerance: RESOLUTION_TOLERANCE (1 %)
of the exact gain at the bound, for the suspensions where the departure was measured largest.
"""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from fosusp_fmu.analytical import linear_gains
from fosusp_fmu.studies.batch import run_many
from fosusp_fmu.fmi.variables import parameters
from fosusp_fmu.indices import INDICES
from fosusp_fmu.suspension import Suspension
from fosusp_fmu.studies.sweeps import (DEFAULT_INTERNAL_STEP, RESOLUTION_TOLERANCE, UnresolvedFrequencyError,
                               frequency_sweep, harmonic_task, resolved_frequency)

FOSUSP = [sys.executable, "-m", "fosusp_fmu.cli"]
WORST = [Suspension().traditional(),                       # the held road's SDD
         Suspension(control=0, mu=1.5, lambda_max=0.5),     # the fractional inerter, worst in the design box
         Suspension(control=0, mu=1.3, lambda_max=2.0)]


def test_the_bound_at_the_defaults_and_how_it_follows_the_steps(fmu_path):
    start = {v.name: float(v.start) for v in parameters(fmu_path)}
    assert DEFAULT_INTERNAL_STEP == start["internal_step"]
    assert resolved_frequency(5e-4) == pytest.approx(70.0, rel=1e-12)          # 0.035 / 0.5 ms
    assert resolved_frequency(1e-3, 5e-4) == pytest.approx(70.0, rel=1e-12)    # two substeps; the hold: 0.07 / 1 ms
    assert resolved_frequency(1e-4, 5e-4) == pytest.approx(350.0, rel=1e-12)   # one substep of 0.1 ms
    assert resolved_frequency(2e-3, 5e-4) == pytest.approx(35.0, rel=1e-12)    # the hold of 2 ms binds


def _departure(suspension, frequency, step=5e-4):
    """Largest |FMU gain / exact gain - 1| over the three indices, without the sweep's check."""
    (state,) = run_many([harmonic_task(suspension, frequency, 0.01, step)], workers=1, progress=False)
    exact = linear_gains(suspension, np.array([frequency]))
    return max(abs(abs(state.first_harmonic[n]) / abs(getattr(exact, n)[0]) - 1.0) for n in INDICES)


def test_at_the_bound_the_fmu_is_within_the_tolerance_of_the_exact_response_and_past_it_not(fmu_path):
    bound = resolved_frequency(5e-4)
    response = [frequency_sweep(s, [bound], progress=False, workers=1) for s in WORST]  # at the bound: accepted
    for s, r in zip(WORST, response):
        exact = linear_gains(s, np.array([bound]))
        for n in INDICES:
            assert abs(abs(r.first_harmonic[n][0]) / abs(getattr(exact, n)[0]) - 1.0) < RESOLUTION_TOLERANCE, (s, n)
    # 1.5 times the bound, the worst suspension departs by more than the tolerance: the bound is needed
    assert max(_departure(s, 1.5 * bound) for s in WORST[1:]) > RESOLUTION_TOLERANCE


def test_a_sweep_past_the_bound_is_refused(fmu_path):
    with pytest.raises(UnresolvedFrequencyError, match=r"5000 Hz is above 70 Hz, the highest frequency a 0.0005 s "
                                                       r"step with internal_step 0.0005 s resolves to 1% of the gain"):
        frequency_sweep(Suspension(), [10.0, 5000.0], progress=False)
    with pytest.raises(UnresolvedFrequencyError, match="is above 35 Hz"):  # a coarser internal step lowers it
        frequency_sweep(Suspension(), [50.0], numerics={"internal_step": 1e-3}, step=1e-3, progress=False)


def test_the_command_line_refuses_unresolved_frequencies_or_skips_them_with_a_warning(tmp_path):
    argv = [*FOSUSP, "sweep", "--fmin", "20", "--fmax", "5000", "--points", "3", "--workers", "1"]
    proc = subprocess.run([*argv, "--out", str(tmp_path / "a")], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert "argument --fmax: 316.228, 5000 Hz are above 70 Hz" in proc.stderr and "--skip-unresolved" in proc.stderr
    assert not (tmp_path / "a").exists()
    proc = subprocess.run([*argv, "--skip-unresolved", "--json", "--out", str(tmp_path / "b")], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "fosusp: warning: left out 2 frequencies: 316.228, 5000 Hz are above 70 Hz" in proc.stderr
    assert json.loads(proc.stdout)["frequencies_hz"] == [20.0]
