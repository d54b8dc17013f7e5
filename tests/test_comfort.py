"""ISO 2631-1 comfort indices: the Wk curve against the standard's table, the digital filter against the
analog curve, and a_w, VDV and crest factor of sines against their closed forms."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import sosfreqz

from fosusp_fmu.indices.comfort import (COMFORT_SCALE, SETTLING_TIME, SLOWEST_DECAY_RATE, comfort_indices,
                                comfort_reaction, weighted_acceleration, wk_response, wk_sos)

STEP = 1e-3

# The standard's Wk weighting factors (times 1000) at the nominal one-third-octave centre frequencies.
TABLE_FREQUENCIES = [0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0,
                     20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0]
TABLE_WK_X1000 = [418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988, 902, 768,
                  636, 513, 405, 314, 246, 186, 132]


def digital_gain(f: float, step: float = STEP) -> complex:
    """Complex response of the digital Wk filter at f [Hz]."""
    return complex(sosfreqz(wk_sos(step), worN=[f], fs=1.0 / step)[1][0])


@pytest.mark.parametrize("f, table", list(zip(TABLE_FREQUENCIES, TABLE_WK_X1000)))
def test_wk_matches_the_standards_table(f, table):
    # The table prints three significant figures (rounding: +-0.5 of its last digit); its 16 Hz entry is
    # 0.7 below the formula's 768.7, so the tolerance is one unit of the last printed digit.
    assert abs(1000.0 * abs(wk_response(f)) - table) <= 1.0


def test_digital_filter_follows_the_analog_curve_up_to_nyquist_at_1_ms():
    f = np.geomspace(0.05, 500.0, 20000)
    digital = np.abs(sosfreqz(wk_sos(STEP), worN=f, fs=1.0 / STEP)[1])
    analog = np.abs(wk_response(f))
    relative = np.abs(digital / analog - 1.0)
    # measured 4.8e-5 (<= 10 Hz), 5.1e-3 (<= 50 Hz), 1.39e-2 (<= 80 Hz), 3.28e-2 (<= 100 Hz), as documented
    assert relative[f <= 10.0].max() < 6e-5
    assert relative[f <= 50.0].max() < 6e-3
    assert relative[f <= 80.0].max() < 1.5e-2
    assert relative[f <= 100.0].max() < 3.5e-2
    # above the band the bilinear transform only attenuates: never above the analog curve, and the
    # absolute error anywhere up to Nyquist stays below 0.5 % of the peak weighting (measured 0.46 %)
    assert np.all(digital[f > 80.0] <= analog[f > 80.0])
    assert np.abs(digital - analog).max() < 5e-3 * analog.max()


def test_slowest_mode_and_settling_time():
    # the 0.4 Hz Butterworth high-pass: decay rate w1 / (2 Q1) = 2 pi 0.4 / sqrt 2
    assert SLOWEST_DECAY_RATE == pytest.approx(2.0 * math.pi * 0.4 / math.sqrt(2.0), rel=1e-12)
    assert SETTLING_TIME == pytest.approx(3.887, abs=1e-3)  # the 3.9 s the documentation quotes


def sine_series(f: float, amplitude: float, transient: float, window: float):
    t = STEP * np.arange(int(round((transient + window) / STEP)) + 1)
    return t, amplitude * np.sin(2.0 * math.pi * f * t)


def test_start_up_transient_has_decayed_after_the_settling_time():
    f, amplitude = 1.0, 1.0
    t, a = sine_series(f, amplitude, 0.0, 12.0)
    h = digital_gain(f)
    steady = amplitude * np.imag(h * np.exp(2j * math.pi * f * t))
    transient = weighted_acceleration(t, a) - steady
    # the start-up transient of a sine switched on at t = 0 decays by 1e-3 (measured: to 5.9e-4 of its peak)
    assert np.abs(transient[t >= SETTLING_TIME]).max() <= 1e-3 * np.abs(transient).max()


@pytest.mark.parametrize("f", [1.0, 5.0, 16.0, 63.0])
def test_indices_of_a_sine(f):
    amplitude, transient, window = 2.0, 10.0, 20.0  # window: 20 s = whole periods of every f here
    t, a = sine_series(f, amplitude, transient, window)
    indices = comfort_indices(t, a, transient=transient)
    weighted_amplitude = abs(digital_gain(f)) * amplitude
    # after 10 s the start-up has decayed by exp(-17.8); the window's extra end sample and a possibly
    # missed first sample change the mean of sin^2 by at most 1/(2 N) = 2.5e-5 (N = 20000): 1e-4
    assert indices.a_w == pytest.approx(weighted_amplitude / math.sqrt(2.0), rel=1e-4)
    # against the analog curve: add the filter's documented accuracy at f (6e-5 <= 10 Hz, 1.5 % to 80 Hz)
    analog = abs(wk_response(f)) * amplitude / math.sqrt(2.0)
    assert indices.a_w == pytest.approx(analog, rel=1e-4 + (6e-5 if f <= 10.0 else 1.5e-2))
    # VDV of B sin over a window T of whole periods: (B^4 3T/8)^(1/4) (trapezoid exact for the periodic
    # integrand; one missed step changes the integral by <= h/(3T/8) = 1.3e-4, the 4th root by 3.3e-5)
    assert indices.duration == pytest.approx(window, abs=1.5 * STEP)
    assert indices.vdv == pytest.approx(weighted_amplitude * (3.0 * window / 8.0) ** 0.25, rel=1e-4)
    # crest factor sqrt 2; the sampled peak may miss the true one by a factor cos(pi f h)
    assert math.sqrt(2.0) * math.cos(math.pi * f * STEP) * (1 - 1e-4) <= indices.crest_factor
    assert indices.crest_factor <= math.sqrt(2.0) * (1 + 1e-4)
    assert indices.basic_method_sufficient


def test_crest_factor_of_a_rare_shock_asks_for_vdv():
    t = STEP * np.arange(60001)
    a = 0.05 * np.sin(2.0 * math.pi * 5.0 * t)
    a[40000:40010] += 30.0  # a 10 ms bump at 40 s
    indices = comfort_indices(t, a, transient=10.0)
    assert indices.crest_factor > 9.0 and not indices.basic_method_sufficient


@pytest.mark.parametrize("a_w, label", [
    (0.0, "not uncomfortable"), (0.3149, "not uncomfortable"), (0.315, "a little uncomfortable"),
    (0.49, "a little uncomfortable"), (0.5, "fairly uncomfortable"), (0.63, "fairly uncomfortable"),
    (0.8, "uncomfortable"), (1.0, "uncomfortable"), (1.25, "very uncomfortable"), (1.6, "very uncomfortable"),
    (2.0, "extremely uncomfortable"), (5.0, "extremely uncomfortable")])
def test_comfort_scale_gives_the_more_severe_of_overlapping_bands(a_w, label):
    assert comfort_reaction(a_w) == label
    assert [b for b, _ in COMFORT_SCALE] == sorted(b for b, _ in COMFORT_SCALE)


@pytest.mark.parametrize("bad", [-0.1, math.nan, math.inf])
def test_comfort_reaction_refuses_bad_values(bad):
    with pytest.raises(ValueError, match="a_w"):
        comfort_reaction(bad)


@pytest.mark.parametrize("step", [5e-3, 0.01, 0.0, -1e-3, math.nan])
def test_filter_refuses_steps_without_the_band(step):
    with pytest.raises(ValueError, match="step"):
        wk_sos(step)


def test_weighting_refuses_non_uniform_or_mismatched_series():
    t = np.array([0.0, 1e-3, 3e-3, 4e-3])
    with pytest.raises(ValueError, match="uniform"):
        weighted_acceleration(t, np.zeros(4))
    with pytest.raises(ValueError, match="equal length"):
        weighted_acceleration(STEP * np.arange(5), np.zeros(4))
    with pytest.raises(ValueError, match="1 non-finite"):
        weighted_acceleration(STEP * np.arange(4), np.array([0.0, 1.0, math.nan, 0.0]))
