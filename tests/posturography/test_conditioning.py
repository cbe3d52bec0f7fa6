"""Zero-phase low-pass, resampling and detrending against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic_plates import make_trial, plate_wrench

from poise.errors import DataError
from poise.posturography.conditioning import (
    detrend_cop,
    lowpass_filter,
    lowpass_recording,
    resample_recording,
    resample_signal,
)
from poise.posturography.cop import CopTrajectory, compute_cop
from poise.posturography.recording import ForcePlateRecording

RATE = 1000.0  # [Hz]
TIME = np.arange(4000) / RATE  # [s]
MIDDLE = slice(1000, 3000)  # away from the filter's edge transients


def test_lowpass_has_no_phase_lag_in_the_pass_band() -> None:
    """A 1 Hz sine through a 10 Hz zero-phase low-pass comes out unchanged and not delayed."""
    sine = np.sin(2 * np.pi * 1.0 * TIME)
    filtered = lowpass_filter(sine, RATE, 10.0)
    np.testing.assert_allclose(filtered[MIDDLE], sine[MIDDLE], atol=1e-4)


def test_lowpass_attenuation_is_the_squared_butterworth_gain() -> None:
    """A 40 Hz sine is scaled by 1/(1 + (tan(πf/fs)/tan(πfc/fs))^N), the forward-backward gain."""
    frequency, cutoff, order = 40.0, 10.0, 4
    sine = np.sin(2 * np.pi * frequency * TIME)
    filtered = lowpass_filter(sine, RATE, cutoff, order)
    warped = np.tan(np.pi * frequency / RATE) / np.tan(np.pi * cutoff / RATE)
    gain = 1.0 / (1.0 + warped ** (2 * (order // 2)))
    np.testing.assert_allclose(filtered[MIDDLE], gain * sine[MIDDLE], atol=1e-6)


def test_lowpass_rejects_a_cutoff_above_nyquist() -> None:
    """A cut-off at or above fs/2 raises a DataError naming the Nyquist frequency."""
    with pytest.raises(DataError, match="Nyquist"):
        lowpass_filter(np.zeros(100), 100.0, 60.0)


def test_rate_errors_print_rates_without_rounding_noise() -> None:
    """A rate measured from time steps (100.00000000000001 Hz) is printed 100 Hz, its Nyquist 50."""
    measured = 1.0 / 0.01 + 1e-14  # [Hz] what 1 / mean(diff(time)) gives for 0.01 s steps
    assert str(measured) == "100.00000000000001"
    with pytest.raises(DataError) as cutoff_error:
        lowpass_filter(np.zeros(100), measured, 1000.0)
    assert str(cutoff_error.value) == (
        "cutoff must be in (0, 50) Hz (the Nyquist frequency), got 1000 Hz"
    )
    with pytest.raises(DataError) as ratio_error:
        resample_signal(np.zeros(100), measured, 33.33333)
    assert str(ratio_error.value).startswith(
        "new_rate / sampling_rate = 33.3333 Hz / 100 Hz = 0.333333 is not a fraction"
    )


def test_resampling_keeps_a_slow_sine() -> None:
    """A 1 Hz sine resampled from 1000 Hz to 100 Hz is the same sine at the new times."""
    sine = np.sin(2 * np.pi * TIME)
    resampled = resample_signal(sine, RATE, 100.0)
    new_time = np.arange(resampled.size) / 100.0
    assert resampled.size == 400
    np.testing.assert_allclose(resampled[50:350], np.sin(2 * np.pi * new_time[50:350]), atol=1e-3)


def test_detrend_removes_the_least_squares_line() -> None:
    """Linear detrending leaves the signal minus its own least-squares line, on each axis."""
    time = np.arange(1000) / 100.0
    ap = 0.003 * time + 0.01 * np.cos(2 * np.pi * 0.3 * time)
    ml = -0.002 * time + 0.004 * np.sin(2 * np.pi * 0.7 * time) + 0.1
    cop = np.column_stack([ml, ap, np.zeros_like(time)])
    trajectory = detrend_cop(CopTrajectory(time, cop, np.full(time.size, 600.0), 20.0))
    for values, column in ((ml, 0), (ap, 1)):
        slope, intercept = np.polyfit(time, values, 1)
        np.testing.assert_allclose(
            trajectory.cop[:, column], values - (slope * time + intercept), atol=1e-12
        )


def test_filtering_and_resampling_a_recording_keep_its_cop() -> None:
    """Low-passing and resampling a slowly swaying recording leave its CoP where it was."""
    trial = make_trial(4000, np.zeros(3), seed=31)
    trial.cop[:, :2] = np.column_stack(
        [0.02 * np.sin(2 * np.pi * 0.5 * TIME), 0.01 * np.cos(2 * np.pi * 0.3 * TIME)]
    )
    origin = np.array([0.0, 0.0, -0.04])
    force, moment = plate_wrench(trial, np.zeros(3), origin)
    recording = ForcePlateRecording(
        "slow", TIME, force, moment, origin, np.zeros(3), np.diag([1.0, -1.0, -1.0])
    )
    filtered = compute_cop(resample_recording(lowpass_recording(recording, 10.0), 100.0))
    np.testing.assert_allclose(filtered.cop[50:350], trial.cop[::10][50:350], atol=1e-4)
