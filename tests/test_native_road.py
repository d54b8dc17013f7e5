"""The native road FMU ISO8608RoadNative.fmu and its C core: numpy's random stream and the harness's road, bit for bit.

* The C core (``fmu_src/road_core/``, compiled here for linux64 and called through ctypes) reproduces
  ``numpy.random.SeedSequence(seed).spawn(2)`` (the four 64-bit seeding words of each child), PCG64's raw
  stream and ``Generator.standard_normal`` (the ziggurat, its tail and wedges included): compared with
  exact equality of the bits for 40 seeds, 3 of them over 10^6 normals (about 260 draws of the tail and
  thousands of wedge tests each).
* The core's road grid is ``RandomRoad.sample_grid`` bit for bit for every class, both conventions, both
  starts and several seeds, speeds and spacings; its profile reader and interpolation give
  ``MeasuredRoad``'s values bit for bit, and refuse bad profiles with the harness's messages.
* The FMU through fmpy: fmpy's validator reports nothing; for several seeds, classes, conventions, starts
  and steps its ``x0`` / ``x0_point`` are the harness's ``sample_steps`` midpoint / point values, bit for
  bit, and built with a profile it drives the profile as ``MeasuredRoad.sample_steps`` does; refused
  parameters and steps are refused with messages naming the value and what is allowed.
"""
from __future__ import annotations

import ctypes
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fosusp_fmu.fmi.session import FmuSession
from fosusp_fmu.packaging.native_road_fmu import (NATIVE_ROAD_NAME, build_native_road_fmu, compile_road_library,
                                                  encode, ensure_native_road_fmu)
from fosusp_fmu.roads import MeasuredRoad, RandomRoad

EXPORT = {"ROAD_API": '__attribute__((visibility("default")))'}


class Pcg64(ctypes.Structure):
    _fields_ = [(name, ctypes.c_uint64) for name in ("state_hi", "state_lo", "inc_hi", "inc_lo")]


class Grid(ctypes.Structure):
    _fields_ = [("increments", Pcg64), ("decay", ctypes.c_double), ("kick_sd", ctypes.c_double),
                ("x_init", ctypes.c_double), ("state", ctypes.c_double), ("count", ctypes.c_uint64)]


class Profile(ctypes.Structure):
    _fields_ = [("distance", ctypes.POINTER(ctypes.c_double)), ("elevation", ctypes.POINTER(ctypes.c_double)),
                ("count", ctypes.c_int)]


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    folder = tmp_path_factory.mktemp("road_core")
    library = ctypes.CDLL(str(compile_road_library(folder / "libroadcore.so", "linux64", folder / "generated",
                                                   defines=EXPORT)))
    library.pcg64_standard_normal.restype = ctypes.c_double
    library.pcg64_next64.restype = ctypes.c_uint64
    library.iso8608_grid_next.restype = ctypes.c_double
    library.iso8608_grid_start.argtypes = [ctypes.POINTER(Grid), ctypes.c_int, ctypes.c_double, ctypes.c_int,
                                           ctypes.c_uint64, ctypes.c_int, ctypes.c_double, ctypes.c_char_p, ctypes.c_int]
    library.road_profile_elevation.restype = ctypes.c_double
    library.road_profile_elevation.argtypes = [ctypes.POINTER(Profile), ctypes.c_double, ctypes.c_double]
    return library


def c_normals(core, seed: int, child: int, n: int) -> np.ndarray:
    rng = Pcg64()
    core.pcg64_from_seed_sequence(ctypes.byref(rng), ctypes.c_uint64(seed), child)
    return np.array([core.pcg64_standard_normal(ctypes.byref(rng)) for _ in range(n)])


SEEDS = [*range(30), 99991, 123456, 2**31 - 1, 2**32 - 1, 2**32, 2**40 + 3, 7_000_000_007, 2**63, 2**64 - 1, 31337]


@pytest.mark.parametrize("seed", SEEDS)
def test_seed_sequence_and_pcg64_are_numpys(core, seed):
    words = (ctypes.c_uint64 * 4)()
    for child in (-1, 0, 1):
        sequence = np.random.SeedSequence(seed) if child < 0 else np.random.SeedSequence(seed).spawn(2)[child]
        core.seed_sequence_state(ctypes.c_uint64(seed), child, words)
        assert list(words) == [int(w) for w in sequence.generate_state(4, np.uint64)]
        rng = Pcg64()
        core.pcg64_from_seed_sequence(ctypes.byref(rng), ctypes.c_uint64(seed), child)
        raw = [core.pcg64_next64(ctypes.byref(rng)) for _ in range(1000)]
        assert raw == [int(v) for v in np.random.PCG64(sequence).random_raw(1000)]


@pytest.mark.parametrize("seed", SEEDS)
def test_standard_normals_are_numpys_bit_for_bit(core, seed):
    n = 1_000_000 if seed < 3 else 50_000
    for child in (0, 1) if seed < 3 else (0,):
        reference = np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[child]).standard_normal(n)
        ours = c_normals(core, seed, child, n)
        differ = np.flatnonzero(ours.view(np.uint64) != reference.view(np.uint64))
        assert differ.size == 0, f"seed {seed} child {child}: normals differ first at {differ[:5]}"
        if n == 1_000_000:
            assert np.max(np.abs(ours)) > 3.6541528853610088   # the tail was drawn


GRID_CASES = [(cls, speed, convention, seed, start, spacing)
              for cls in "ABCDEFGH" for convention in ("unit", "iso") for start in ("zero", "stationary")
              for seed, speed, spacing in [(0, 20.0, 5e-4), (1 + "ABCDEFGH".index(cls), 33.3, 2.5e-4)]]


def test_grid_is_the_harness_road_bit_for_bit(core):
    for cls, speed, convention, seed, start, spacing in GRID_CASES:
        grid = Grid()
        error = ctypes.create_string_buffer(512)
        assert core.iso8608_grid_start(ctypes.byref(grid), "ABCDEFGH".index(cls), speed, encode("convention", convention),
                                       seed, encode("start", start), spacing, error, 512) == 0, error.value
        ours = np.array([core.iso8608_grid_next(ctypes.byref(grid)) for _ in range(5000)])
        harness = RandomRoad(cls, speed, convention, seed, start).sample_grid(spacing, 5000)
        np.testing.assert_array_equal(ours.view(np.uint64), harness.view(np.uint64),
                                      err_msg=f"{cls} {speed} {convention} {seed} {start} {spacing}")


@pytest.mark.parametrize("args, message", [
    ((8, 20.0, 0, 0), "road_class = 8 is not allowed; allowed: 0 (A), 1 (B), 2 (C), 3 (D), 4 (E), 5 (F), 6 (G), 7 (H)"),
    ((2, -5.0, 0, 0), "speed = -5 is not allowed; the vehicle speed must be a finite number > 0 [m/s]"),
    ((2, 20.0, 2, 0), "convention = 2 is not allowed; allowed: 0 (unit), 1 (iso)"),
    ((2, 20.0, 0, 3), "start = 3 is not allowed; allowed: 0 (zero), 1 (stationary)"),
])
def test_grid_refuses_bad_choices_with_a_message(core, args, message):
    error = ctypes.create_string_buffer(512)
    cls, speed, convention, start = args
    assert core.iso8608_grid_start(ctypes.byref(Grid()), cls, speed, convention, 0, start, 1e-3, error, 512) == -1
    assert error.value.decode() == message


@pytest.fixture(scope="module")
def profile_csv(tmp_path_factory) -> Path:
    """A 30 m profile with points every 0.25 m (a bump and a ramp) from distance 5 m, a header, a blank line."""
    path = tmp_path_factory.mktemp("profile") / "measured.csv"
    d = 5.0 + 0.25 * np.arange(121)
    z = 0.02 * np.exp(-((d - 12.0) / 0.5) ** 2) + 0.001 * (d - 5.0)
    lines = [f"{float(a)!r},{float(b)!r}\n" for a, b in zip(d, z)]
    path.write_text("distance_m,elevation_m\n" + "".join(lines[:50]) + "\n" + "".join(lines[50:]))
    return path


def test_profile_is_the_measured_road_bit_for_bit(core, profile_csv):
    profile, error = Profile(), ctypes.create_string_buffer(512)
    assert core.road_profile_read(ctypes.byref(profile), str(profile_csv).encode(), error, 512) == 0, error.value
    road = MeasuredRoad.from_csv(profile_csv, 10.0)
    t = 0.5e-3 * np.arange(6001)
    ours = np.array([core.road_profile_elevation(ctypes.byref(profile), 10.0, v) for v in t])
    np.testing.assert_array_equal(ours, road.sample(t))
    assert np.isnan(core.road_profile_elevation(ctypes.byref(profile), 10.0, 3.0005))
    core.road_profile_free(ctypes.byref(profile))


@pytest.mark.parametrize("text, message", [
    ("0,0\n1,0.01\n1,0.02\n", "line 3: distance 1 does not exceed the previous 1; distances must be strictly increasing"),
    ("0,0\n1,a\n", "line 2: non-numeric value in '1,a'; each line must be 'distance,elevation' with two finite "
                   "numbers in metres (only line 1 may be a header)"),
    ("0,0\n1,2,3\n", "line 2: 3 field(s) in '1,2,3'"),
    ("0,0\n1,inf\n", "line 2: non-numeric value in '1,inf'"),        # plain decimal notation only, as the
    ("0,0\n1,0x10\n", "line 2: non-numeric value in '1,0x10'"),      # harness reads profiles
    ("0,0\n1,1_0\n", "line 2: non-numeric value in '1,1_0'"),
    ("0,0\n1,1e400\n", "line 2: non-numeric value in '1,1e400'"),
    ("d,z\n0,0\n", "1 data point(s); a profile needs at least 2 lines of 'distance,elevation'"),
])
def test_profile_reader_refuses_what_the_harness_refuses(core, tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    profile, error = Profile(), ctypes.create_string_buffer(512)
    assert core.road_profile_read(ctypes.byref(profile), str(path).encode(), error, 512) == -1
    assert message in error.value.decode()
    with pytest.raises(ValueError):
        MeasuredRoad.from_csv(path, 10.0)


# --- the FMU through fmpy ---------------------------------------------------------------------------------

DEFAULTS = {"road_class": "C", "speed": 20.0, "seed": 0, "convention": "unit", "start": "zero", "step": 1e-3}
FMU_CASES = {
    "defaults": {},
    "class_D_iso_stationary": {"road_class": "D", "speed": 15.0, "seed": 7, "convention": "iso", "start": "stationary",
                               "step": 5e-4},
    "class_H_fast_coarse": {"road_class": "H", "speed": 33.3, "seed": 123456, "step": 1e-2},
    "class_A_stationary": {"road_class": "A", "seed": 2**31 - 1, "start": "stationary"},
}
N_STEPS = 3000


@pytest.fixture(scope="module")
def native_road():
    with FmuSession(ensure_native_road_fmu()) as session:
        yield session


def initialise(session, parameters):
    fmu = session.new_instance()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in parameters.items():
        value = encode(name, value)
        (fmu.setReal if session.types[name] == "Real" else fmu.setInteger)([session.vr[name]], [value])
    return fmu


def run_road(session, parameters, n_steps, step):
    fmu = initialise(session, parameters)
    fmu.exitInitializationMode()
    vrs = [session.vr["x0"], session.vr["x0_point"]]
    rows = [fmu.getReal(vrs)]
    for k in range(n_steps):
        fmu.doStep(k * step, step)
        rows.append(fmu.getReal(vrs))
    return fmu, np.array(rows)


def test_fmpy_validates_the_native_road_fmu():
    fmu = ensure_native_road_fmu()
    assert validate_fmu(str(fmu)) == []
    with zipfile.ZipFile(fmu) as archive:
        names = archive.namelist()
    assert f"binaries/linux64/{NATIVE_ROAD_NAME}.so" in names and f"binaries/win64/{NATIVE_ROAD_NAME}.dll" in names
    assert not any(name.endswith(".py") for name in names)


@pytest.mark.parametrize("case", sorted(FMU_CASES))
def test_native_road_fmu_is_the_harness_road_bit_for_bit(native_road, case):
    full = {**DEFAULTS, **FMU_CASES[case]}
    fmu, table = run_road(native_road, FMU_CASES[case], N_STEPS, full["step"])
    fmu.terminate()
    native_road.free(fmu)
    road = RandomRoad(full["road_class"], full["speed"], full["convention"], full["seed"], full["start"])
    harness = road.sample_steps(full["step"], N_STEPS * full["step"])
    np.testing.assert_array_equal(table[:-1, 0], harness.midpoint)
    np.testing.assert_array_equal(table[:, 1], harness.value)


@pytest.mark.parametrize("name, value, message", [
    ("road_class", 8, "road_class = 8 is not allowed; allowed: 0 (A), 1 (B)"),
    ("road", 2, "road = 2 is not allowed; allowed: 0 (random), 1 (profile)"),
    ("road", 1, "road = 1 (profile) is not allowed: this FMU packs no measured profile"),
    ("seed", -1, "seed = -1 is not allowed; the seed must be an integer >= 0"),
    ("step", 0.0, "step = 0 is not allowed; the communication step must be a finite number > 0 [s]"),
])
def test_native_road_fmu_refuses_bad_parameters_with_a_message(native_road, name, value, message):
    fmu = initialise(native_road, {name: value})
    with pytest.raises(FMICallException) as refused:
        fmu.exitInitializationMode()
    assert refused.value.status == 3   # fmi2Error
    assert any(f"parameter refused: {message}" in m for m in native_road.log), native_road.log
    native_road.free(fmu)


def test_native_road_fmu_refuses_another_step_and_carries_on(native_road):
    fmu = initialise(native_road, {"seed": 3})
    fmu.exitInitializationMode()
    with pytest.raises(FMICallException) as refused:
        fmu.doStep(0.0, 2e-3)
    assert refused.value.status == 2   # fmi2Discard
    assert any("doStep with communication step 0.002 s, but the road is realised on step = 0.001 s" in m
               for m in native_road.log)
    values = []
    for k in range(5):
        fmu.doStep(k * 1e-3, 1e-3)
        values.append(fmu.getReal([native_road.vr["x0"], native_road.vr["x0_point"]]))
    fmu.terminate()
    native_road.free(fmu)
    harness = RandomRoad(seed=3).sample_steps(1e-3, 6e-3)
    np.testing.assert_array_equal(np.array(values), np.stack([harness.midpoint[1:6], harness.value[1:6]], axis=1))


def test_native_road_fmu_drives_a_packed_profile_like_the_harness(tmp_path, profile_csv):
    fmu_path = build_native_road_fmu(tmp_path, profile_csv, platforms=("linux64",))
    road = MeasuredRoad.from_csv(profile_csv, 10.0)
    harness = road.sample_steps(1e-3, 3.0)
    with FmuSession(fmu_path) as session:
        fmu, table = run_road(session, {"road": "profile", "speed": 10.0}, 3000, 1e-3)
        np.testing.assert_array_equal(table[:-1, 0], harness.midpoint)
        np.testing.assert_array_equal(table[:, 1], harness.value)
        assert np.isnan(table[-1, 0])
        with pytest.raises(FMICallException):
            fmu.doStep(3.0, 1e-3)
        assert any("leaves the measured profile, which ends at 3 s" in m for m in session.log)
        fmu.terminate()
        session.free(fmu)
