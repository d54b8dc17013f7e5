"""The road FMU driving the suspension FMU under libcosim, from the OSP system structure and the SSP package.

libcosim (``libcosimpy``) builds the system from each file itself: simulators, parameter values and
the connection roadProfile.x0 -> suspension.x0, stepped by its fixed-step master.  It runs in a subprocess
(``tests/interop/libcosim_system_run.py``).  The result is compared with the harness
(``FmuSession.run`` of the same suspension FMU on ``RandomRoad.sample_steps`` of the same seed and step):

* the road: libcosim's ``roadProfile.x0`` and ``roadProfile.x0_point`` are the harness's midpoint and
  point values, bit for bit; the suspension's input is the midpoint value of each step, as the harness holds it
  (at t_0 it already holds the first step's, which libcosim passes on during initialisation);
* the master's input timing: libcosim reads the suspension's outputs at t_{k+1} right after the step,
  with the input still at the value held over [t_k, t_{k+1}], while the harness sets the point value
  x0(t_{k+1}) before reading.  The states (x1, x2, v1, v2, deflection) do not depend on that and agree
  to 1e-9 of each output's peak; outputs that may depend on the input directly (wheel load, relative
  acceleration; body acceleration and inerter force when mu = 2) are compared with the harness fed
  libcosim's timing (point value = the held value of the step before), also to 1e-9.  1e-9 leaves room
  for libcosim's clock: it passes steps of ``t_{k+1} - t_k`` with ``t_k = k h_ns / 1e9``, different from
  ``h`` in the last bits (measured: at most 8.1e-15 of the peak for the states, 1.8e-14 for the direct
  outputs); any real difference (a parameter not applied, an input one step late) is orders of
  magnitude larger.  The harness's own point-value timing moves the wheel load by far more (measured
  16 % of its peak on this road, the relative acceleration 21 %), which is checked too, so the
  comparison cannot pass by accident.

Skipped only when libcosimpy cannot be imported.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

try:
    import libcosimpy  # noqa: F401  (only its presence is needed here; the runs are in a subprocess)
except ImportError as exc:  # pragma: no cover - depends on the environment
    pytest.skip(f"libcosimpy cannot be imported ({exc}); install it with 'pip install libcosimpy' "
                f"to run the road + suspension system tests", allow_module_level=True)

from fosusp_fmu.packaging.pythonfmu_fmu import FMU_NAME, ensure_fmu
from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.systems import ROAD as ROAD_SIMULATOR
from fosusp_fmu.packaging.systems import SSP_NAME, build_system, write_osp_structure, write_ssp
from fosusp_fmu.packaging.road_fmu import ROAD_FMU_NAME, ensure_road_fmu
from fosusp_fmu.packaging.native_fmu import ensure_native_fmu
from fosusp_fmu.packaging.native_road_fmu import ensure_native_road_fmu
from fosusp_fmu.packaging.systems import PACKAGINGS
from fosusp_fmu.roads import RandomRoad, RoadSamples
from fosusp_fmu.suspension import Suspension

SCRIPT = Path(__file__).parent / "interop" / "libcosim_system_run.py"
ROAD = {"road_class": "D", "speed": 15.0, "seed": 11, "convention": "iso", "start": "stationary", "step": 1e-3}
SUSPENSION = Suspension().with_(mu=1.8)        # not the FMU's defaults: the parameter values must be applied
N_STEPS = 2000                                 # 2 s
STATES = ("x1", "x2", "v1", "v2", "suspension_deflection")
DIRECT = ("wheel_dynamic_load", "body_acceleration", "relative_acceleration", "inerter_force")
INTEGERS = ("inertance_state",)
RTOL = 1e-9


ENSURE = {"native": (ensure_native_road_fmu, ensure_native_fmu), "pythonfmu": (ensure_road_fmu, ensure_fmu)}


@pytest.fixture(scope="module", params=sorted(PACKAGINGS))
def system_dir(request, tmp_path_factory) -> Path:
    """Both FMUs of a packaging (native: no Python inside; pythonfmu), private copies of the up-to-date ones,
    with the two system files of ROAD and SUSPENSION."""
    folder = tmp_path_factory.mktemp(f"system_{request.param}")
    road_name, suspension_name = PACKAGINGS[request.param]
    for ensure, name in zip(ENSURE[request.param], (road_name, suspension_name)):
        shutil.copy2(ensure(), folder / name)
    write_osp_structure(folder, ROAD, SUSPENSION.as_dict(), packaging=request.param)
    write_ssp(folder / SSP_NAME, folder / road_name, folder / suspension_name, ROAD, SUSPENSION.as_dict())
    (folder / "suspension.name").write_text(suspension_name)
    return folder


@pytest.fixture(scope="module")
def road_samples() -> RoadSamples:
    road = RandomRoad(ROAD["road_class"], ROAD["speed"], ROAD["convention"], ROAD["seed"], ROAD["start"])
    return road.sample_steps(ROAD["step"], N_STEPS * ROAD["step"])


@pytest.fixture(scope="module")
def harness(system_dir, road_samples):
    """(harness run, harness run with libcosim's input timing) of the suspension FMU in system_dir."""
    held = road_samples.midpoint
    master_timing = RoadSamples(road_samples.time, np.concatenate([held[:1], held]), held)
    with FmuSession(system_dir / (system_dir / "suspension.name").read_text()) as session:
        outputs = STATES + DIRECT + INTEGERS
        return (session.run(SUSPENSION, road_samples, outputs=outputs).outputs,
                session.run(SUSPENSION, master_timing, outputs=outputs).outputs)


def run_libcosim(system: Path, workdir: Path) -> dict:
    out = workdir / f"{system.stem}.npz"
    records = [f"{ROAD_SIMULATOR}:x0", f"{ROAD_SIMULATOR}:x0_point", "suspension:x0"] + [f"suspension:{n}" for n in STATES + DIRECT + INTEGERS]
    cmd = [sys.executable, str(SCRIPT), str(system), "--steps", str(N_STEPS), "--out", str(out)]
    for record in records:
        cmd += ["--record", record]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert proc.returncode == 0 and out.exists(), (
        f"libcosim run of {system.name} exited with status {proc.returncode}\n--- stderr ---\n{proc.stderr}"
        f"\n--- stdout ---\n{proc.stdout}")
    return dict(np.load(out))


def relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a - b| over the largest |b| (each output is scaled by its own size)."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


@pytest.mark.parametrize("description", ["OspSystemStructure.xml", SSP_NAME])
def test_libcosim_runs_the_system_and_gives_the_harness_result(description, system_dir, road_samples, harness,
                                                               tmp_path):
    lc = run_libcosim(system_dir / description, tmp_path)
    point_timing, master_timing = harness
    np.testing.assert_array_equal(lc["time_ns"], np.arange(N_STEPS + 1) * 1_000_000)

    # the road: the harness's realisation, bit for bit, and the suspension holds its midpoint values
    np.testing.assert_array_equal(lc[f"{ROAD_SIMULATOR}:x0"][:-1], road_samples.midpoint)
    np.testing.assert_array_equal(lc[f"{ROAD_SIMULATOR}:x0_point"], road_samples.value)
    held = road_samples.midpoint
    np.testing.assert_array_equal(lc["suspension:x0"], np.concatenate([held[:1], held]))

    # the run is not trivial: the body moves and the valve switches
    assert np.max(np.abs(lc["suspension:x1"])) > 1e-3
    assert np.count_nonzero(np.diff(lc["suspension:inertance_state"])) >= 4

    states = {n: relative_difference(lc[f"suspension:{n}"], point_timing[n]) for n in STATES}
    assert max(states.values()) <= RTOL, f"states differ from the harness's: {states}"
    direct = {n: relative_difference(lc[f"suspension:{n}"], master_timing[n]) for n in DIRECT}
    assert max(direct.values()) <= RTOL, f"outputs differ from the harness's with libcosim's timing: {direct}"
    for n in INTEGERS:
        np.testing.assert_array_equal(lc[f"suspension:{n}"], master_timing[n], err_msg=n)
    # the input timing matters for the direct outputs (so the comparison above can fail)
    assert relative_difference(lc["suspension:wheel_dynamic_load"], point_timing["wheel_dynamic_load"]) > 0.01


def test_the_build_writes_both_system_files_for_the_default_road(tmp_path):
    shutil.copy2(ensure_fmu(), tmp_path / FMU_NAME)
    shutil.copy2(ensure_road_fmu(), tmp_path / ROAD_FMU_NAME)
    osp, ssp = build_system(tmp_path, packaging="pythonfmu")
    assert osp.read_text().count("<Simulator ") == 2
    with zipfile.ZipFile(ssp) as archive:
        assert sorted(archive.namelist()) == sorted(["SystemStructure.ssd", f"resources/{FMU_NAME}",
                                                     f"resources/{ROAD_FMU_NAME}"])
        assert archive.read(f"resources/{ROAD_FMU_NAME}") == (tmp_path / ROAD_FMU_NAME).read_bytes()


def test_system_files_refuse_what_the_fmus_do_not_have(tmp_path):
    shutil.copy2(ensure_fmu(), tmp_path / FMU_NAME)
    shutil.copy2(ensure_road_fmu(), tmp_path / ROAD_FMU_NAME)
    with pytest.raises(ValueError, match=r"ISO8608Road.fmu has no parameter or input \['roughness'\]; allowed: "):
        write_osp_structure(tmp_path, {"roughness": 1.0}, packaging="pythonfmu")
    with pytest.raises(ValueError, match=r"SAFOIBSuspension.fmu has no parameter or input \['x9'\]"):
        write_ssp(tmp_path / "s.ssp", tmp_path / ROAD_FMU_NAME, tmp_path / FMU_NAME, None, {"x9": 1.0})
    with pytest.raises(ValueError, match="step = 1e-10 s is not a whole number of nanoseconds"):
        write_osp_structure(tmp_path, {"step": 1e-10}, packaging="pythonfmu")
    (tmp_path / FMU_NAME).unlink()
    with pytest.raises(RuntimeError, match=f"lacks {FMU_NAME}; build the FMUs first"):
        build_system(tmp_path, packaging="pythonfmu")
    with pytest.raises(ValueError, match="packaging = 'fortran' is not allowed; allowed: 'native', 'pythonfmu'"):
        build_system(tmp_path, packaging="fortran")
