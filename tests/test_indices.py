"""Performance indices: stationary RMS, Welch PSD, harmonic amplitude, resonance peaks."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import get_window

from fosusp_fmu.analytical import averaging_gains, linear_gains
from fosusp_fmu.indices import INDICES, harmonic_amplitude, index_rms, psd, resonance_peaks, stationary_rms
from fosusp_fmu.suspension import Suspension

# --- RMS -----------------------------------------------------------------------------------------------------


def test_stationary_rms_drops_the_transient():
    # 0.3 sin(2 pi 2 t) after a 5 s transient of large garbage; the window [5, 15) s holds exactly 20
    # periods of 500 samples, where the discrete mean of sin^2 is exactly 1/2 (rounding only, 1e-12).
    t = np.arange(15_000) * 1e-3
    x = 0.3 * np.sin(2 * math.pi * 2.0 * t)
    x[t < 5.0] = 100.0
    assert np.count_nonzero(t >= 5.0) == 10_000
    assert stationary_rms(t, x, transient=5.0) == pytest.approx(0.3 / math.sqrt(2.0), rel=1e-12)
    assert stationary_rms(t, x, transient=0.0) > 10.0
    with pytest.raises(ValueError, match="fewer than 2 samples"):
        stationary_rms(t, x, transient=20.0)
    with pytest.raises(ValueError, match="transient = -1"):
        stationary_rms(t, x, transient=-1.0)


def test_index_rms_from_series_mapping():
    t = np.arange(0, 10.0, 1e-3)
    series = {"time": t, "body_acceleration": np.full(t.size, 2.0),
              "suspension_deflection": np.full(t.size, -0.01),
              "wheel_dynamic_load": np.where(t < 1.0, 1e6, 300.0)}
    rms = index_rms(series, transient=1.0)
    assert rms.as_dict() == pytest.approx({"body_acceleration": 2.0, "suspension_deflection": 0.01,
                                           "wheel_dynamic_load": 300.0}, rel=1e-14)
    assert tuple(rms.as_dict()) == INDICES


# --- PSD -----------------------------------------------------------------------------------------------------

def test_psd_of_white_noise_is_one_sided_si():
    # Gaussian white noise of variance s2 sampled at fs has one-sided PSD 2 s2 / fs [unit^2/Hz].
    rng = np.random.default_rng(1)
    fs, s2, nperseg = 200.0, 0.04, 2000
    t = np.arange(400_000) / fs
    x = math.sqrt(s2) * rng.standard_normal(t.size)
    f, p = psd(t, x, segment_duration=nperseg / fs)
    assert f[1] - f[0] == pytest.approx(fs / nperseg)
    # Level: with K Hann segments at 50 % overlap each bin has variance ~1.06/K (Welch 1967:
    # 1 + 2 rho^2, rho = 1/6 for adjacent Hann segments), bins three apart are uncorrelated (the DFT of the
    # periodic Hann window squared vanishes beyond lag 2), so the mean of every third bin has std
    # sqrt(1.06/(K M)).  Tolerance 4.5 std.
    k = (t.size - nperseg) // (nperseg // 2) + 1
    bins = p[1:-1][::3]
    assert abs(bins.mean() / (2 * s2 / fs) - 1.0) < 4.5 * math.sqrt(1.06 / (k * bins.size))
    # Parseval: sum(P) df is exactly the Hann-weighted mean square sum_n c_n x_n^2 / sum_n c_n (c_n the
    # overlapped squared windows), whose relative std for white noise is sqrt(2 sum c^2) / sum c.
    weights = np.zeros(t.size)
    window = get_window("hann", nperseg)
    for start in range(0, t.size - nperseg + 1, nperseg // 2):
        weights[start:start + nperseg] += window ** 2
    std = math.sqrt(2.0 * np.sum(weights ** 2)) / np.sum(weights)
    assert abs(np.sum(p) * (f[1] - f[0]) / s2 - 1.0) < 4.5 * std


def test_psd_needs_uniform_grid():
    t = np.cumsum(np.linspace(1.0, 2.0, 100))
    with pytest.raises(ValueError, match="uniform"):
        psd(t, np.sin(t))


# --- harmonic amplitude -----------------------------------------------------------------------------------

def signal(t, f):
    return 0.3 * np.cos(2 * math.pi * f * t + 0.4) + 0.05 * np.cos(3 * 2 * math.pi * f * t) + 2.0 * np.exp(-5 * t)


def max_curvature(f):
    """Bound on |d^2/dt^2 (x e^{-j w t})| for :func:`signal`: sum of amplitude (k w + w)^2 over its harmonics."""
    w = 2 * math.pi * f
    return 0.3 * (2 * w) ** 2 + 0.05 * (4 * w) ** 2


def test_harmonic_amplitude_aligned_grid():
    # f = 2 Hz, h = 1 ms divides the period: the trapezoidal rule over whole periods is exact for the
    # harmonics (aliasing only from harmonics >= 499).  Left: the transient 2 e^{-5 t} inside the last
    # 10 periods of 20 s (t >= 15 s, < 1e-32).  Tolerance 1e-12 (rounding of 5000 terms).
    h = 1e-3
    t = np.arange(20_001) * h
    result = harmonic_amplitude(t, signal(t, 2.0), 2.0, periods=10)
    assert result.periods == 10
    assert abs(result.phasor - 0.3 * np.exp(0.4j)) < 1e-12
    assert result.amplitude == pytest.approx(0.3, rel=1e-11)
    # Half peak-to-peak includes the third harmonic; against a dense sampling of the same window, the
    # samples miss each extremum by at most (h/2)^2/2 max|x''|, i.e. ptp/2 by <= h^2/8 max|x''|.
    dense = np.linspace(15.0, 20.0, 2_000_001)
    w = 2 * math.pi * 2.0
    bound = h * h / 8.0 * (0.3 * w ** 2 + 0.05 * (3 * w) ** 2)
    assert abs(result.half_peak_to_peak - 0.5 * np.ptp(signal(dense, 2.0))) <= bound


def test_harmonic_amplitude_unaligned_grid():
    # f = 1.7 Hz on h = 1 ms: the window [t_end - n T, t_end] starts between samples (interpolated), so
    # the trapezoidal rule on g = x e^{-j w t} errs by <= (T_w h^2/12) max|g''|, i.e. the phasor
    # 2/T_w * integral by <= (h^2/6) max|g''| (3.8e-5 here; measured 1.6e-10, since g is periodic over
    # the window and the Euler-Maclaurin end terms cancel).  Default periods: as many as fit in the
    # second half of the series.
    h = 1e-3
    t = np.arange(20_000) * h
    result = harmonic_amplitude(t, signal(t, 1.7), 1.7)
    assert result.periods == math.floor(0.5 * t[-1] * 1.7)
    assert abs(result.phasor - 0.3 * np.exp(0.4j)) <= h * h / 6.0 * max_curvature(1.7)


def test_harmonic_amplitude_errors():
    t = np.linspace(0.0, 1.0, 101)
    with pytest.raises(ValueError, match="at most 2 whole periods"):
        harmonic_amplitude(t, np.cos(4 * math.pi * t), 2.0, periods=3)
    with pytest.raises(ValueError, match="frequency = 0"):
        harmonic_amplitude(t, t, 0.0)


# --- resonance peaks ------------------------------------------------------------------------------------------

CURVES = [
    pytest.param(Suspension().traditional(), linear_gains, id="traditional"),
    pytest.param(Suspension().passive(), linear_gains, id="P-FOIB"),
    pytest.param(Suspension(), averaging_gains, id="SA-FOIB"),
    pytest.param(Suspension(mu=2.0, lambda_max=0.5), averaging_gains, id="SA-IB-mu2"),
    pytest.param(Suspension(mu=1.2, lambda_max=1.0, lambda_min=0.2, c=500.0), averaging_gains, id="light-damping"),
]


@pytest.mark.parametrize("suspension, gains", CURVES)
@pytest.mark.parametrize("name", INDICES)
def test_resonance_peaks_match_brute_force(suspension, gains, name):
    coarse = np.geomspace(0.1, 30.0, 249)  # 100 points per decade
    peaks = resonance_peaks(coarse, getattr(gains(suspension, coarse), name))
    assert 0.8 < peaks.low.frequency < 2.0 and 5.0 < peaks.high.frequency < 13.0
    assert peaks.low.frequency < peaks.split_frequency < peaks.high.frequency
    # Brute force: a grid 4600 times finer in the +-1 % neighbourhood of each refined peak (spacing
    # 5e-6 in ln f, so its maximum is within 2.5e-6 relative in f and ~1e-10 in value of the true
    # one).  The refinement's own error measured up to 1e-5 in f and 5e-6 in value (the light-damping
    # curve); tolerances 2e-5 and 1e-5.
    for peak in (peaks.low, peaks.high):
        fine = np.geomspace(0.99 * peak.frequency, 1.01 * peak.frequency, 8_001)
        g = np.abs(getattr(gains(suspension, fine), name))
        i = int(np.argmax(g))
        assert 0 < i < fine.size - 1
        assert peak.frequency == pytest.approx(fine[i], rel=2e-5)
        assert peak.value == pytest.approx(g[i], rel=1e-5)


def test_split_is_the_anti_resonance_not_a_fixed_frequency():
    # Stiffer tyre and lighter wheel push the wheel-hop peak up; the split follows the minimum.
    f = np.geomspace(0.1, 60.0, 400)
    for s in (Suspension().traditional(), Suspension(m2=25.0, kt=400000.0).traditional()):
        g = np.abs(linear_gains(s, f).body_acceleration)
        peaks = resonance_peaks(f, g)
        between = (f > peaks.low.frequency) & (f < peaks.high.frequency)
        assert peaks.split_frequency == f[between][np.argmin(g[between])]


def test_resonance_peaks_need_two_maxima():
    f = np.geomspace(0.1, 30.0, 200)
    with pytest.raises(ValueError, match="1 interior local maximum"):
        resonance_peaks(f, 1.0 / (1.0 + (np.log(f) - 0.3) ** 2))
