"""Road models: ISO 8608 random road (PSD, variance, conventions, exact sampling), harmonic, measured."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import welch
from scipy.stats import chi2

from fosusp_fmu.roads import HarmonicRoad, MeasuredRoad, RandomRoad, iso8608_gq

# --- the model ----------------------------------------------------------------------------------------------


def test_iso8608_classes():
    assert iso8608_gq("A") == pytest.approx(16e-6, rel=1e-15)
    assert iso8608_gq("C") == pytest.approx(256e-6, rel=1e-15)
    assert iso8608_gq("H") == pytest.approx(16e-6 * 4.0 ** 7, rel=1e-15)
    road = RandomRoad(road_class="D", speed=15.0)
    assert road.cutoff_frequency == pytest.approx(0.011 * 15.0, rel=1e-15)


@pytest.mark.parametrize("road_class, speed", [("C", 20.0), ("A", 10.0), ("F", 33.0)])
def test_conventions_differ_by_exactly_two(road_class, speed):
    unit = RandomRoad(road_class, speed, convention="unit", start="stationary")
    iso = RandomRoad(road_class, speed, convention="iso", start="stationary")
    f = np.geomspace(1e-3, 100.0, 50)
    np.testing.assert_allclose(unit.psd(f), 2.0 * iso.psd(f), rtol=1e-15)
    assert unit.variance == pytest.approx(2.0 * iso.variance, rel=1e-15)
    # Same seed, same normals: the paths differ by the factor sqrt(2) exactly, up to rounding in the
    # recursion, which is relative to the road's std (not to each value, which may cross zero).
    t = 0.01 * np.arange(1000)
    np.testing.assert_allclose(unit.sample(t), math.sqrt(2.0) * iso.sample(t), rtol=0.0,
                               atol=1e-13 * math.sqrt(unit.variance))


def test_iso_convention_psd_is_iso8608_above_cutoff():
    # G(f) / G_iso(f) = f^2 / (f0^2 + f^2) exactly, so the deviation is below f0^2/f^2 (1 % at 10 f0).
    road = RandomRoad(convention="iso")
    f = np.geomspace(0.01, 50.0, 100)
    np.testing.assert_allclose(road.psd(f) / road.iso_psd(f), f ** 2 / (road.cutoff_frequency ** 2 + f ** 2),
                               rtol=1e-13)
    # The two-sided density S(f) = S(0) a^2 / (a^2 + (2 pi f)^2) integrates over the real line to S(0) a / 2.
    a = road.decay_rate
    assert road.two_sided_psd(0.0) * a / 2.0 == pytest.approx(road.variance, rel=1e-14)


# --- sampling statistics -------------------------------------------------------------------------------

STEP = 1.0 / 512.0   # fs = 512 Hz: aliasing of the f^-2 spectrum at 12 Hz is (12/500)^2 + (12/524)^2 ~ 0.1 %
SEGMENT = 8192       # 16 s Hann segments, 1/16 Hz resolution
SEGMENTS = 512       # non-overlapping, so the segment periodograms are independent


@pytest.fixture(scope="module")
def long_path():
    road = RandomRoad(road_class="C", speed=20.0, convention="iso", seed=12345, start="stationary")
    return road, road.sample(STEP * np.arange(SEGMENT * SEGMENTS))


def test_sample_psd_matches_iso8608(long_path):
    road, x = long_path
    f, p = welch(x, fs=1.0 / STEP, window="hann", nperseg=SEGMENT, noverlap=0, detrend=False)
    # Each bin of a K-segment, non-overlapping Welch estimate is S chi2(2K)/(2K) (bins away from 0 and
    # Nyquist).  Per bin in [1, 12] Hz against the model PSD: two-sided bounds at a family-wise false
    # alarm of 1e-3 (Bonferroni over the bins); the deterministic biases (aliasing <= 0.1 %, Hann leakage
    # ~1.2 (df/f)^2 <= 0.4 %) are far inside these +-25 % bounds.
    band = (f >= 1.0) & (f <= 12.0)
    k = SEGMENTS
    alpha = 1e-3 / np.count_nonzero(band)
    lo, hi = chi2.ppf(alpha / 2, 2 * k) / (2 * k), chi2.ppf(1 - alpha / 2, 2 * k) / (2 * k)
    ratio = p[band] / road.psd(f[band])
    assert lo < ratio.min() and ratio.max() < hi
    # Band mean over [5, 12] Hz against ISO 8608 itself (Gq n0^2 u / f^2 for class C at 20 m/s): with a
    # Hann window, bins three apart are uncorrelated (the lag-1 and lag-2 correlations are 4/9 and 1/36,
    # lag 3 zero), so the mean of M such ratios has std 1/sqrt(K M).  Tolerance 4.5 std plus the
    # deterministic biases: OU vs ISO f0^2/f^2 <= 0.2 %, aliasing 0.1 %, leakage 0.06 %.
    band = (f >= 5.0) & (f <= 12.0)
    ratio = (p[band] / road.iso_psd(f[band]))[::3]
    std = 1.0 / math.sqrt(k * ratio.size)
    assert abs(ratio.mean() - 1.0) < 4.5 * std + 0.0036


def test_sample_variance_matches_exact_variance(long_path):
    road, x = long_path
    # The estimator m = mean(x^2) of an exactly sampled stationary OU path (lag-k correlation phi^k,
    # phi = exp(-a h)) has, for Gaussian x, Var(m) = (2 var^2/N^2) sum_ij phi^(2|i-j|)
    # = (2 var^2/N) [(1 + phi^2)/(1 - phi^2) - 2 phi^2 (1 - phi^(2N)) / (N (1 - phi^2)^2)],
    # i.e. about 2 var^2 / (a T) (correlation time 1/a = 0.72 s, T = 8192 s: 1.3 %).  Tolerance 4.5 std.
    n = x.size
    phi2 = math.exp(-2.0 * road.decay_rate * STEP)
    ratio_var = 2.0 / n * ((1 + phi2) / (1 - phi2) - 2 * phi2 * (1 - phi2 ** n) / (n * (1 - phi2) ** 2))
    assert abs(np.mean(x * x) / road.variance - 1.0) < 4.5 * math.sqrt(ratio_var)


def test_zero_start_transient_variance():
    # From x0(0) = 0 the exact law is N(0, var (1 - e^{-2 a t})).  An ensemble of 4000 seeds on a
    # non-uniform grid (so the step-by-step branch is used): the sample variance of n normals has
    # relative std sqrt(2/n) = 2.2 %; tolerance 4.5 std per time.
    t = np.array([0.05, 0.3, 1.0, 4.0])
    runs = 4000
    draws = np.array([RandomRoad(seed=seed).sample(t) for seed in range(runs)])
    road = RandomRoad()
    expected = road.variance * -np.expm1(-2.0 * road.decay_rate * t)
    np.testing.assert_array_less(np.abs(np.mean(draws ** 2, axis=0) / expected - 1.0), 4.5 * math.sqrt(2.0 / runs))


def test_the_two_recursions_agree():
    # A uniform grid runs through lfilter, a grid with one point moved by 1e-6 h through the loop; the
    # exact transitions change by O(1e-6 a h), so the paths agree to about 1e-7 of the road's std.
    road = RandomRoad(seed=7, start="stationary")
    t = 0.001 * np.arange(3000)
    moved = t.copy()
    moved[1500] += 1e-9
    difference = road.sample(moved) - road.sample(t)
    assert np.max(np.abs(difference)) < 1e-7 * math.sqrt(road.variance)


def test_sampling_is_reproducible_and_start_is_additive():
    t = 0.002 * np.arange(5000)
    zero = RandomRoad(seed=3)
    assert zero.sample(t)[0] == 0.0
    np.testing.assert_array_equal(zero.sample(t), RandomRoad(seed=3).sample(t))
    assert not np.allclose(zero.sample(t), RandomRoad(seed=4).sample(t))
    # The stationary start uses an independent stream, so it only adds x0(0) e^{-a t} to the same path.
    stationary = RandomRoad(seed=3, start="stationary").sample(t)
    x_init = stationary[0]
    assert x_init != 0.0
    np.testing.assert_allclose(stationary - zero.sample(t), x_init * np.exp(-zero.decay_rate * t),
                               rtol=1e-9, atol=1e-15)


def test_sample_steps_gives_grid_and_midpoints_of_one_path():
    road = RandomRoad(seed=11, start="stationary")
    steps = road.sample_steps(0.01, 2.0)
    half_grid = road.sample_grid(0.005, 401)
    np.testing.assert_allclose(steps.time, 0.01 * np.arange(201), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(steps.value, half_grid[0::2])
    np.testing.assert_array_equal(steps.midpoint, half_grid[1::2])
    # sample() on the rounded times j * 0.005 uses each interval's own (rounded) length, the grid the
    # exact spacing: the same path up to rounding, about 1e-14 of the road's std (measured 1.0e-14).
    np.testing.assert_allclose(half_grid, road.sample(0.005 * np.arange(401)), rtol=0,
                               atol=1e-12 * math.sqrt(road.variance))
    # on a grid of binary fractions the times are exact and the two paths are the same bits
    np.testing.assert_array_equal(road.sample_grid(1 / 512, 3000), road.sample(np.arange(3000) / 512))


def test_grid_stream_does_not_depend_on_chunking_or_duration():
    """The realisation of a seed and a step is one sequence: drawn in any chunks (as the road FMU draws
    it, step by step) or for any duration, its values are the same bits."""
    road = RandomRoad(road_class="D", speed=25.0, seed=5, start="stationary")
    whole = road.sample_grid(5e-4, 4001)
    stream = road.grid(5e-4)
    chunks = np.concatenate([stream.take(n) for n in (1, 1, 2, 997, 1000, 2000)])
    assert stream.count == 4001
    np.testing.assert_array_equal(chunks, whole)
    short, long = road.sample_steps(1e-3, 1.0), road.sample_steps(1e-3, 2.0)
    np.testing.assert_array_equal(long.midpoint[:1000], short.midpoint)
    np.testing.assert_array_equal(long.value[:1001], short.value)


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), True])
def test_grid_spacing_is_checked(bad):
    with pytest.raises(ValueError, match="spacing = .* is not allowed"):
        RandomRoad().grid(bad)


@pytest.mark.parametrize("bad", [-1, 1.5, "3", True])
def test_seed_is_checked(bad):
    with pytest.raises(ValueError, match="seed = .* is not allowed; the seed must be an integer >= 0"):
        RandomRoad(seed=bad)


# --- argument errors ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, fragments", [
    ({"road_class": "J"}, ["'J'", "'A'", "'H'"]),
    ({"road_class": "c"}, ["'c'", "'C'"]),
    ({"speed": -5.0}, ["-5.0", "> 0"]),
    ({"speed": 0.0}, ["0.0", "> 0"]),
    ({"speed": math.nan}, ["nan", "> 0"]),
    ({"convention": "ISO"}, ["'ISO'", "'unit'", "'iso'"]),
    ({"start": "random"}, ["'random'", "'zero'", "'stationary'"]),
])
def test_bad_arguments_name_value_and_allowed(kwargs, fragments):
    with pytest.raises(ValueError) as error:
        RandomRoad(**kwargs)
    for fragment in fragments:
        assert fragment in str(error.value)


def test_sample_rejects_bad_times():
    road = RandomRoad()
    for t in ([], [0.0, 0.0], [-1.0, 0.0], [0.0, math.inf], [[0.0, 1.0]]):
        with pytest.raises(ValueError, match="strictly increasing"):
            road.sample(np.array(t))


# --- harmonic road --------------------------------------------------------------------------------------

def test_harmonic_road():
    road = HarmonicRoad(amplitude=0.02, frequency=2.5)
    t = np.array([0.0, 0.1, 0.4])
    np.testing.assert_allclose(road.sample(t), 0.02 * np.cos(2 * math.pi * 2.5 * t), rtol=1e-15)
    with pytest.raises(ValueError, match="frequency = -1"):
        HarmonicRoad(0.02, -1.0)
    with pytest.raises(ValueError, match="amplitude = nan"):
        HarmonicRoad(math.nan, 1.0)


# --- measured profile ----------------------------------------------------------------------------------

def write(tmp_path, text: str):
    path = tmp_path / "profile.csv"
    path.write_text(text)
    return path


def test_measured_profile_with_and_without_header(tmp_path):
    road = MeasuredRoad.from_csv(write(tmp_path, "distance_m,elevation_m\n0,0\n1.0, 0.01\n\n3.0,-0.01\n"), 2.0)
    np.testing.assert_array_equal(road.distance, [0.0, 1.0, 3.0])
    assert road.duration == pytest.approx(1.5)
    # t = 0.25 s -> d = 0.5 m (halfway to 0.01), t = 1.0 s -> d = 2 m (halfway from 0.01 to -0.01).
    np.testing.assert_allclose(road.sample([0.0, 0.25, 1.0, 1.5]), [0.0, 0.005, 0.0, -0.01], atol=1e-15)
    bare = MeasuredRoad.from_csv(write(tmp_path, "10,0.5\n12,0.7\n"), 1.0)
    assert bare.sample(1.0) == pytest.approx(0.6)
    with pytest.raises(ValueError, match=r"\[0, 2.0\]"):
        bare.sample(2.5)


@pytest.mark.parametrize("text, line, fragment", [
    ("d,e\n0,0\n1,abc\n", 3, "'abc' is not a number in plain ASCII decimal notation"),
    ("0,0\nd,e\n1,1\n", 2, "only line 1 may be a header"),
    ("0,0\n1,2,3\n", 2, "3 field(s)"),
    ("0,0\n1\n", 2, "1 field(s)"),
    ("0,0\n1,nan\n", 2, "'nan' is not a number"),
    ("0,0\ninf,1\n", 2, "'inf' is not a number"),
    ("0,0\n1e400,1\n", 2, "'1e400' is out of range"),
    ("0,0\n1_0,1\n", 2, "'1_0' is not a number"),
    ("0,0\n\u0661\u0660,1\n", 2, "is not a number in plain ASCII decimal notation"),
    ("0,0\n2,1\n2,3\n", 3, "strictly increasing"),
    ("0,0\n2,1\n1,3\n", 3, "strictly increasing"),
])
def test_measured_profile_errors_name_file_and_line(tmp_path, text, line, fragment):
    path = write(tmp_path, text)
    with pytest.raises(ValueError) as error:
        MeasuredRoad.from_csv(path, 10.0)
    message = str(error.value)
    assert str(path) in message and f"line {line}:" in message and fragment in message
    assert "'distance,elevation'" in message or "increasing" in message


@pytest.mark.parametrize("text", ["", "distance,elevation\n", "0,0\n"])
def test_measured_profile_needs_two_points(tmp_path, text):
    path = write(tmp_path, text)
    with pytest.raises(ValueError, match="at least 2") as error:
        MeasuredRoad.from_csv(path, 10.0)
    assert str(path) in str(error.value)


def test_measured_profile_rejects_bad_speed(tmp_path):
    with pytest.raises(ValueError, match="speed = -1"):
        MeasuredRoad.from_csv(write(tmp_path, "0,0\n1,0\n"), -1.0)

