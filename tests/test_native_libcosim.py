"""The native FMU under libcosim (the Open Simulation Platform's C++ master, through libcosimpy): the same
script, timing and checks as ``test_interop_libcosim.py`` for the pythonfmu FMU, here to 1e-12 of each
output's peak against an fmpy loop with libcosim's timing (bit-identical in practice: one binary, the same
inputs).  Skipped when libcosimpy cannot be imported."""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.native_fmu import NATIVE_FMU_NAME, ensure_native_fmu
from fosusp_fmu.suspension import Suspension

libcosim = pytest.importorskip("test_interop_libcosim", reason="libcosimpy cannot be imported")


@pytest.fixture(scope="module")
def native_copy(tmp_path_factory):
    return shutil.copy2(ensure_native_fmu(), tmp_path_factory.mktemp("native") / NATIVE_FMU_NAME)


@pytest.mark.parametrize("case", ["avs", "passive_mu2"])
def test_libcosim_runs_the_native_fmu_as_fmpy_does(native_copy, tmp_path, case):
    suspension = libcosim.CASES[case]
    samples = libcosim.ROAD.sample_steps(libcosim.STEP, libcosim.N_STEPS * libcosim.STEP)
    x0_initial, held = float(samples.value[0]), samples.midpoint
    proc, result = libcosim.run_libcosim(native_copy, suspension, held, x0_initial, tmp_path)
    assert proc.returncode == 0 and result is not None, f"{proc.stderr}\n{proc.stdout}"
    np.testing.assert_array_equal(result["x0"], np.concatenate([[x0_initial], held]))
    assert np.max(np.abs(result["x1"])) > 1e-3
    with FmuSession(native_copy) as session:
        expected = libcosim.fmpy_like_libcosim(session, suspension, held, x0_initial)
    libcosim.assert_agree(result, expected, libcosim.EXACT_RTOL, "an fmpy loop with libcosim's timing")


def test_libcosim_gets_the_native_fmus_message_for_a_refused_parameter(native_copy, tmp_path):
    proc, _ = libcosim.run_libcosim(native_copy, Suspension(), np.zeros(10), 0.0, tmp_path, params={"mu": 2.5})
    assert proc.returncode != 0
    assert "mu = 2.5 is not allowed" in proc.stdout + proc.stderr, f"{proc.stdout}\n{proc.stderr}"
