"""The road FMU ISO8608Road.fmu: valid for fmpy, the harness's realisation bit for bit, clear refusals.

The FMU packs the harness's own sampling module (fosusp_fmu/iso8608_ou.py), so for the same seed and
step its outputs must be the very numbers of ``RandomRoad.sample_steps``: ``x0`` at t_k the midpoint
value held over [t_k, t_k + h], ``x0_point`` the value at t_k.  Compared with exact equality.
"""
from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.build_packages import rewrite_imports
from fosusp_fmu.packaging.road_fmu import PACKED_MODULES, build_road_fmu, ensure_road_fmu
from fosusp_fmu.roads import MeasuredRoad, RandomRoad

BUILD_SCRIPT = Path(__file__).resolve().parents[1] / "build_scripts" / "build_road_fmu.py"
CASES = {
    "defaults": {},
    "class_D_iso_stationary": {"road_class": "D", "speed": 15.0, "seed": 7, "convention": "iso",
                               "start": "stationary", "step": 5e-4},
    "class_H_fast_coarse": {"road_class": "H", "speed": 33.3, "seed": 123456, "step": 1e-2},
}
DEFAULTS = {"road_class": "C", "speed": 20.0, "seed": 0, "convention": "unit", "start": "zero", "step": 1e-3}
N_STEPS = 3000           # more than one chunk of the FMU's half-grid draws (2048 values)


def initialise(session: FmuSession, parameters: dict):
    """An instance with ``parameters`` set in initialisation mode (exitInitializationMode not yet called)."""
    fmu = session.new_instance()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in parameters.items():
        vr = [session.vr[name]]
        kind = session.types[name]
        if kind == "String":
            fmu.setString(vr, [value])
        elif kind == "Integer":
            fmu.setInteger(vr, [value])
        else:
            fmu.setReal(vr, [value])
    return fmu


def run_road(session: FmuSession, parameters: dict, n_steps: int):
    """(x0, x0_point) at t_0 .. t_n through fmpy, stepping by the road's step."""
    step = {**DEFAULTS, **parameters}["step"]
    fmu = initialise(session, parameters)
    fmu.exitInitializationMode()
    vrs = [session.vr["x0"], session.vr["x0_point"]]
    rows = [fmu.getReal(vrs)]
    try:
        for k in range(n_steps):
            fmu.doStep(k * step, step)
            rows.append(fmu.getReal(vrs))
    finally:
        fmu.terminate()
        session.free(fmu)
    table = np.array(rows)
    return table[:, 0], table[:, 1]


def test_fmpy_validates_the_road_fmu():
    assert validate_fmu(str(ensure_road_fmu())) == []


def test_the_fmu_packs_the_harness_road_modules_unchanged():
    """Under its build's package, with only the import of another packed module renamed into it (the
    profile reader's import of the number parser)."""
    with zipfile.ZipFile(ensure_road_fmu()) as archive:
        package = archive.read("resources/slavemodule.txt").decode().removesuffix("_iso8608_road")
        assert package.startswith("ISO8608Road_")
        moved = {module.stem for module in PACKED_MODULES}
        for module in PACKED_MODULES[:3]:
            packed = archive.read(f"resources/{package}/{module.name}").decode()
            assert packed == rewrite_imports(module.read_text(), moved, package, module.name)
        assert f"from {package}.plain_numbers import decimal_number" in \
            archive.read(f"resources/{package}/road_profile.py").decode()
        assert "resources/profile.csv" not in archive.namelist()


@pytest.mark.parametrize("case", sorted(CASES))
def test_road_fmu_gives_the_harness_realisation_bit_for_bit(road_session, case):
    parameters = CASES[case]
    full = {**DEFAULTS, **parameters}
    x0, x0_point = run_road(road_session, parameters, N_STEPS)
    road = RandomRoad(full["road_class"], full["speed"], full["convention"], full["seed"], full["start"])
    harness = road.sample_steps(full["step"], N_STEPS * full["step"])
    np.testing.assert_array_equal(x0[:-1], harness.midpoint)
    np.testing.assert_array_equal(x0_point, harness.value)
    assert np.std(x0) > 0.1 * np.sqrt(road.variance)  # not a constant road


def test_road_fmu_refuses_a_step_other_than_its_parameter_and_carries_on(road_session):
    """A doStep of another length, or from another time, is refused (fmi2Discard, message naming both
    values); the road has not moved, so the run then goes on exactly as an undisturbed one."""
    fmu = initialise(road_session, {"seed": 3})
    fmu.exitInitializationMode()
    vrs = [road_session.vr["x0"], road_session.vr["x0_point"]]
    with pytest.raises(FMICallException) as refused:
        fmu.doStep(0.0, 2e-3)
    assert refused.value.status == 2  # fmi2Discard: the instance stays usable
    assert any("doStep with communication step 0.002 s, but the road is realised on step = 0.001 s" in m
               for m in road_session.log), road_session.log
    with pytest.raises(FMICallException) as refused:
        fmu.doStep(5e-3, 1e-3)
    assert refused.value.status == 2
    assert any("doStep at current time 0.005 s, but the road is at 0.0 s" in m for m in road_session.log)
    values = []
    for k in range(5):
        fmu.doStep(k * 1e-3, 1e-3)
        values.append(fmu.getReal(vrs))
    fmu.terminate()
    road_session.free(fmu)
    harness = RandomRoad(seed=3).sample_steps(1e-3, 6e-3)   # outputs at t_1 .. t_5
    np.testing.assert_array_equal(np.array(values)[:, 0], harness.midpoint[1:6])
    np.testing.assert_array_equal(np.array(values)[:, 1], harness.value[1:6])


def test_road_fmu_takes_a_step_that_ends_on_its_grid_point_and_stays_there(road_session):
    """A master that accumulates t += h and clips its last step to the stop time ends 10 s of 1 ms steps
    with a step of 1.03e-13 s from 9.9999999999999 s: it ends on the grid point the road is at, so it is
    taken (fmi2OK) and the road stays there; a zero step is refused, like any other length."""
    fmu = initialise(road_session, {"seed": 3})
    fmu.exitInitializationMode()
    vrs = [road_session.vr["x0"], road_session.vr["x0_point"]]
    t = 0.0
    for _ in range(1007):
        fmu.doStep(t, 1e-3)
        t += 1e-3
    before = fmu.getReal(vrs)
    sliver = 1007 * 1e-3 - t
    assert 0.0 < sliver < 1e-15   # the accumulated clock is short of the grid point 1.007 s
    fmu.doStep(t, sliver)
    assert fmu.getReal(vrs) == before
    with pytest.raises(FMICallException) as refused:
        fmu.doStep(t + sliver, 0.0)
    assert refused.value.status == 2
    fmu.doStep(t + sliver, 1e-3)
    values = fmu.getReal(vrs)
    fmu.terminate()
    road_session.free(fmu)
    harness = RandomRoad(seed=3).sample_steps(1e-3, 1.009)
    assert values == [harness.midpoint[1008], harness.value[1008]]


@pytest.mark.parametrize("name, value, message", [
    ("road_class", "Z", "road_class = 'Z' is not allowed; allowed: 'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'"),
    ("convention", "ISO", "convention = 'ISO' is not allowed; allowed: 'unit', 'iso'"),
    ("start", "random", "start = 'random' is not allowed; allowed: 'zero', 'stationary'"),
    ("speed", -5.0, "speed = -5.0 is not allowed; the vehicle speed must be a finite number > 0 [m/s]"),
    ("seed", -1, "seed = -1 is not allowed; the seed must be an integer >= 0"),
    ("step", 0.0, "step = 0.0 is not allowed; the communication step must be a finite number > 0 [s]"),
])
def test_road_fmu_refuses_bad_parameters_with_a_message(road_session, name, value, message):
    fmu = initialise(road_session, {name: value})
    with pytest.raises(FMICallException) as refused:
        fmu.exitInitializationMode()
    assert refused.value.status == 4
    # fmi2Fatal: FMI allows no further call on the instance, so it is abandoned (not freed)
    assert any(f"parameter refused: {message}" in m for m in road_session.log), road_session.log


# --- a measured profile packed in the FMU ------------------------------------------------------------------

PROFILE_SPEED = 10.0


@pytest.fixture(scope="module")
def profile_csv(tmp_path_factory) -> Path:
    """A 30 m profile with points every 0.25 m (a bump and a ramp), starting at distance 5 m."""
    path = tmp_path_factory.mktemp("profile") / "measured.csv"
    d = 5.0 + 0.25 * np.arange(121)
    z = 0.02 * np.exp(-((d - 12.0) / 0.5) ** 2) + 0.001 * (d - 5.0)
    path.write_text("distance_m,elevation_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(d, z)))
    return path


@pytest.fixture(scope="module")
def profile_session(tmp_path_factory, profile_csv):
    """The road FMU built with the profile packed, by the build script in a fresh process (pythonfmu's
    builder cannot run in a process that loaded a pythonfmu FMU) into a private folder."""
    dest = tmp_path_factory.mktemp("profile_fmu")
    proc = subprocess.run([sys.executable, str(BUILD_SCRIPT), "--dest", str(dest), "--profile", str(profile_csv)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "system files not written" in proc.stdout      # no suspension FMU in that folder
    with FmuSession(dest / "ISO8608Road.fmu") as session:
        yield session


def test_profile_road_gives_measured_road_values_bit_for_bit_and_stops_at_the_end(profile_session, profile_csv):
    road = MeasuredRoad.from_csv(profile_csv, PROFILE_SPEED)
    n = int(round(road.duration / 1e-3))                     # 30 m at 10 m/s: 3000 steps of 1 ms
    harness = road.sample_steps(1e-3, n * 1e-3)
    fmu = initialise(profile_session, {"road": "profile", "speed": PROFILE_SPEED})
    fmu.exitInitializationMode()
    vrs = [profile_session.vr["x0"], profile_session.vr["x0_point"]]
    rows = [fmu.getReal(vrs)]
    for k in range(n):
        fmu.doStep(k * 1e-3, 1e-3)
        rows.append(fmu.getReal(vrs))
    table = np.array(rows)
    np.testing.assert_array_equal(table[:-1, 0], harness.midpoint)
    np.testing.assert_array_equal(table[:, 1], harness.value)
    assert np.isnan(table[-1, 0])                             # the step after the end has no midpoint
    assert np.max(table[:, 1]) > 0.02                         # the bump is there
    with pytest.raises(FMICallException) as refused:          # and no step beyond the end
        fmu.doStep(n * 1e-3, 1e-3)
    assert refused.value.status == 2
    assert any("leaves the measured profile, which ends at 3.0 s" in m for m in profile_session.log)
    fmu.terminate()
    profile_session.free(fmu)


def test_fmu_without_a_profile_refuses_the_profile_road(road_session):
    fmu = initialise(road_session, {"road": "profile"})
    with pytest.raises(FMICallException):
        fmu.exitInitializationMode()
    assert any("road = 'profile' is not allowed: this FMU packs no measured profile (build it with "
               "build_scripts/build_road_fmu.py --profile CSV); allowed: 'random'" in m for m in road_session.log)


def test_a_bad_profile_is_refused_at_build_time(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n1,0.01\n1,0.02\n")
    with pytest.raises(ValueError, match="line 3: distance 1.0 does not exceed the previous 1.0"):
        build_road_fmu(tmp_path, bad)
    assert not (tmp_path / "ISO8608Road.fmu").exists()


def test_building_works_in_a_process_that_loaded_an_fmu(tmp_path):
    """A process that loaded a pythonfmu FMU has the FMU's resources on its path and the FMU's runtime copy
    of pythonfmu (which has no binaries to pack) imported, under the build's package name; the build runs
    pythonfmu in a fresh interpreter, so the FMU it writes has its binary.  Run in a fresh process, so that
    the order of imports is the one described."""
    script = (f"import sys\n"
              f"from fosusp_fmu.fmi.session import FmuSession\n"
              f"from fosusp_fmu.packaging.road_fmu import build_road_fmu, ensure_road_fmu\n"
              f"session = FmuSession(ensure_road_fmu())\n"
              f"fmu = session.new_instance(); fmu.setupExperiment(startTime=0.0); fmu.enterInitializationMode()\n"
              f"fmu.exitInitializationMode()\n"
              f"assert any(n.endswith('.pythonfmu') and '/resources/' in m.__file__ for n, m in sys.modules.items())\n"
              f"build_road_fmu({str(tmp_path)!r})\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with zipfile.ZipFile(tmp_path / "ISO8608Road.fmu") as archive:
        assert "binaries/linux64/ISO8608Road.so" in archive.namelist()
