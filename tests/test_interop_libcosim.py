"""Interoperability: the FMU gives the same outputs under libcosim (a C++ FMI master) as under fmpy.

libcosim (the Open Simulation Platform's co-simulation library, from PyPI as ``libcosimpy``) loads the
FMU through FMI Library, extracts it itself and steps it from a worker thread.  It runs in a
subprocess, ``tests/interop/libcosim_run.py`` (its docstring has the details), which inherits this
process's environment but for ``TMPDIR``: being a Python host, it needs no LD_PRELOAD, PYTHONHOME or
PYTHONPATH, and keeping e.g. ``OPENBLAS_CORETYPE`` keeps the same BLAS kernels as here.  ``TMPDIR`` is
the test's own folder, because libcosim extracts the FMU into ``TMPDIR/libcosim_<uuid>`` and a run that
libcosim aborts (a refused parameter) never removes that folder.

Timing is matched like for like: libcosim records the outputs at ``t_0`` after initialisation with
``x0 = x0_initial`` and at ``t_{k+1}`` right after ``doStep(t_k, .)`` with the input held over that step
still set; it passes ``t_k = k h_ns / 1e9`` and the step ``t_{k+1} - t_k`` from its nanosecond clock.
:func:`fmpy_like_libcosim` does exactly that through fmpy, so the two must agree to rounding; they
are bit-identical in practice (same Python model code, same inputs in the same order).  The
tolerance, 1e-12 of each output's largest magnitude, leaves room only for last-bit effects of a
different BLAS kernel choice; any real difference (input timing off by a step, a parameter not
applied, a lost switch of the valve) is orders of magnitude larger: using the road at ``t_{k+1}``
instead of the held value moves the wheel load by about 3 % of its peak.  The harness's own
:meth:`FmuSession.run` with a constant step is checked too, to 1e-9: its step sizes differ from
libcosim's in the last bits (about 1e-15 relative measured).

Skipped only when libcosimpy cannot be imported (``pip install libcosimpy``).
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    import libcosimpy  # noqa: F401  (only its presence is needed here; the runs are in a subprocess)
except ImportError as exc:  # pragma: no cover - depends on the environment
    pytest.skip(f"libcosimpy cannot be imported ({exc}); install it with 'pip install libcosimpy' "
                f"to run the libcosim interoperability test", allow_module_level=True)

from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu
from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.roads import Road, RoadSamples
from fosusp_fmu.suspension import Suspension

SCRIPT = Path(__file__).parent / "interop" / "libcosim_run.py"
REAL_OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2")
INTEGER_OUTPUTS = ("inertance_state",)
STEP = 1e-3
STEP_NS = 1_000_000
N_STEPS = 1000           # 1 s
EXACT_RTOL = 1e-12       # libcosim vs an fmpy loop with libcosim's timing
HARNESS_RTOL = 1e-9      # libcosim vs FmuSession.run (constant step size)

CASES = {
    "avs": Suspension(),                               # SA-FOIB: mu 1.7, lambda 0.1 / 0, AVS control
    "passive_mu2": Suspension().with_(mu=2.0, control=0),
}


class SineRoad(Road):
    """Harmonic road: 3 Hz, amplitude 0.01 m, starting at 0 like the car."""

    def sample(self, t):
        return 0.01 * np.sin(2 * np.pi * 3.0 * np.asarray(t))


ROAD = SineRoad()


@pytest.fixture(scope="module")
def fmu_path(tmp_path_factory) -> Path:
    """A private copy of the up-to-date FMU, so a concurrent rebuild cannot change it between runs."""
    dest = tmp_path_factory.mktemp("fmu") / "SAFOIBSuspension.fmu"
    shutil.copy2(ensure_fmu(), dest)
    return dest


@pytest.fixture(scope="module")
def session(fmu_path):
    with FmuSession(fmu_path) as s:
        yield s


@pytest.fixture(scope="module")
def road_input():
    """(x0 at t_0, x0 held over each step: the road at the step midpoints)."""
    samples = ROAD.sample_steps(STEP, N_STEPS * STEP)
    return float(samples.value[0]), samples.midpoint


def run_libcosim(fmu: Path, suspension: Suspension, held: np.ndarray, x0_initial: float, workdir: Path,
                 params=None):
    """Run the libcosim script in a subprocess; return (CompletedProcess, outputs or None)."""
    road_file, out_file = workdir / "held.npy", workdir / "libcosim.npz"
    np.save(road_file, held)
    params = suspension.as_dict() if params is None else params
    cmd = [sys.executable, str(SCRIPT), str(fmu), "--params", json.dumps(params), "--road", str(road_file),
           "--x0-initial", repr(x0_initial), "--step", repr(STEP), "--steps", str(held.size),
           "--out", str(out_file)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, TMPDIR=str(workdir)))
    data = dict(np.load(out_file)) if proc.returncode == 0 and out_file.exists() else None
    return proc, data


def fmpy_like_libcosim(session: FmuSession, suspension: Suspension, held: np.ndarray, x0_initial: float):
    """The same run through fmpy with libcosim's call sequence and time values (see module docstring)."""
    vr = session.vr
    x0 = [vr["x0"]]
    reals = [vr[n] for n in REAL_OUTPUTS]
    ints = [vr[n] for n in INTEGER_OUTPUTS]
    fmu = session.instantiate(suspension.as_dict())
    real_rows, int_rows = [], []
    try:
        fmu.setReal(x0, [x0_initial])
        real_rows.append(fmu.getReal(reals))
        int_rows.append(fmu.getInteger(ints))
        for k, value in enumerate(held):
            t0, t1 = k * STEP_NS / 1e9, (k + 1) * STEP_NS / 1e9
            fmu.setReal(x0, [float(value)])
            fmu.doStep(t0, t1 - t0)
            real_rows.append(fmu.getReal(reals))
            int_rows.append(fmu.getInteger(ints))
    finally:
        fmu.terminate()
        session.free(fmu)
    out = {n: np.array(real_rows)[:, i] for i, n in enumerate(REAL_OUTPUTS)}
    out.update({n: np.array(int_rows)[:, i] for i, n in enumerate(INTEGER_OUTPUTS)})
    return out


def relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a - b| over the largest |b| (each output is scaled by its own size)."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def assert_agree(libcosim: dict, fmpy: dict, rtol: float, label: str) -> None:
    diffs = {n: relative_difference(libcosim[n], fmpy[n]) for n in REAL_OUTPUTS}
    bad = {n: d for n, d in diffs.items() if not d <= rtol}
    assert not bad, f"libcosim and {label} differ by more than {rtol:g} relative: {bad} (all: {diffs})"
    for n in INTEGER_OUTPUTS:
        assert np.array_equal(libcosim[n], fmpy[n]), (
            f"{n} differs between libcosim and {label} at steps {np.nonzero(libcosim[n] != fmpy[n])[0][:10]}")


@pytest.mark.parametrize("case", sorted(CASES))
def test_libcosim_matches_fmpy(case, fmu_path, session, road_input, tmp_path):
    suspension = CASES[case]
    x0_initial, held = road_input
    proc, lc = run_libcosim(fmu_path, suspension, held, x0_initial, tmp_path)
    assert proc.returncode == 0, (
        f"libcosim run exited with status {proc.returncode}\n--- stderr ---\n{proc.stderr}\n--- stdout ---\n{proc.stdout}")
    assert lc is not None, f"libcosim run wrote no output\n--- stderr ---\n{proc.stderr}"

    # libcosim's timing, read back from the FMU itself: x0 at t_0 as initialised, then the held value
    np.testing.assert_array_equal(lc["time_ns"], np.arange(N_STEPS + 1) * STEP_NS)
    np.testing.assert_array_equal(lc["x0"], np.concatenate([[x0_initial], held]))

    # the run is not trivial: the body moves, and under AVS the valve switches
    assert np.max(np.abs(lc["x1"])) > 1e-3
    if suspension.control == 1:
        assert np.count_nonzero(np.diff(lc["inertance_state"])) >= 4
    else:
        assert np.all(lc["inertance_state"] == 1)

    assert_agree(lc, fmpy_like_libcosim(session, suspension, held, x0_initial), EXACT_RTOL,
                 "an fmpy loop with libcosim's timing")

    libcosim_timing = RoadSamples(time=STEP * np.arange(held.size + 1),
                                  value=np.concatenate([[x0_initial], held]), midpoint=held)
    harness = session.run(suspension, libcosim_timing, outputs=REAL_OUTPUTS + INTEGER_OUTPUTS)
    assert_agree(lc, harness.outputs, HARNESS_RTOL, "FmuSession.run")


def test_libcosim_reports_refused_parameter(fmu_path, road_input, tmp_path):
    """A parameter the FMU refuses fails the libcosim run, and the FMU's message reaches libcosim's log.

    libcosim 0.0.6 logs the FMU's message to stdout, then aborts the process (SIGABRT) from its worker
    thread: an uncaught C++ exception from the model's failed exitInitializationMode.
    """
    x0_initial, held = road_input
    proc, _ = run_libcosim(fmu_path, Suspension(), held[:10], x0_initial, tmp_path, params={"mu": 2.5})
    output = f"--- stdout ---\n{proc.stdout}\n--- stderr ---\n{proc.stderr}"
    assert proc.returncode != 0, f"libcosim accepted mu = 2.5\n{output}"
    assert "mu = 2.5" in proc.stdout + proc.stderr, f"the FMU's message did not reach libcosim's log:\n{output}"
