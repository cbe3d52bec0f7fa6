r"""Signal conditioning of force-plate recordings and centre-of-pressure trajectories.

* Zero-phase Butterworth low-pass: a low-pass of order :math:`N/2` run forward then
  backward (``scipy.signal.sosfiltfilt``), so the effective order is :math:`N` and
  there is no phase lag. Filter the plate's force and moment, then compute the
  centre of pressure: near a gap the raw CoP is undefined and cannot be filtered.
* Detrending: subtract the mean (``"constant"``) or the least-squares line
  (``"linear"``) from each horizontal CoP coordinate (``scipy.signal.detrend``).
* Resampling: polyphase resampling with an anti-aliasing filter
  (``scipy.signal.resample_poly``) to a new uniform rate.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Final, Literal

import numpy as np
from scipy import signal as scipy_signal

from poise.errors import DataError
from poise.posturography.cop import CopTrajectory
from poise.posturography.recording import ForcePlateRecording

__all__ = [
    "DEFAULT_FILTER_ORDER",
    "RATE_DIGITS",
    "RATE_RATIO_DENOMINATOR_LIMIT",
    "RATE_RATIO_TOLERANCE",
    "detrend_cop",
    "lowpass_filter",
    "lowpass_recording",
    "resample_recording",
    "resample_signal",
]

DEFAULT_FILTER_ORDER: Final[int] = 4  # [-], effective order after the forward-backward pass
RATE_RATIO_DENOMINATOR_LIMIT: Final[int] = 1000  # [-], largest denominator of rate_out/rate_in
RATE_RATIO_TOLERANCE: Final[float] = 1e-9  # [-], relative error allowed on that fraction
RATE_DIGITS: Final[int] = 6  # [-] significant digits of a rate or cut-off in a message


def lowpass_filter(
    values: np.ndarray, sampling_rate: float, cutoff: float, order: int = DEFAULT_FILTER_ORDER
) -> np.ndarray:
    """Return ``values`` (samples along axis 0) low-pass filtered with zero phase.

    Args:
        values: ``(n,)`` or ``(n, k)`` uniformly sampled signals, finite.
        sampling_rate: [Hz].
        cutoff: Butterworth cut-off of each pass [Hz] (the forward-backward
            response is -6 dB there), below the Nyquist frequency.
        order: effective order (even, >= 2); each pass has ``order // 2``.

    Raises:
        DataError: cut-off not in (0, Nyquist), odd or too small order, non-finite
            data, or a signal too short for the filter's padding.
    """
    data = np.asarray(values, dtype=float)
    nyquist = 0.5 * float(sampling_rate)
    if not 0.0 < cutoff < nyquist:
        raise DataError(
            f"cutoff must be in (0, {nyquist:.{RATE_DIGITS}g}) Hz (the Nyquist frequency), "
            f"got {cutoff:.{RATE_DIGITS}g} Hz"
        )
    if not isinstance(order, (int, np.integer)) or order < 2 or order % 2:
        raise DataError(f"order must be an even integer >= 2 (forward-backward), got {order}")
    if not np.all(np.isfinite(data)):
        raise DataError("values hold non-finite samples; filter the force signals, not the CoP")
    sections = scipy_signal.butter(order // 2, cutoff, btype="low", fs=sampling_rate, output="sos")
    padding = 3 * (2 * len(sections) + 1)
    if data.shape[0] <= padding:
        raise DataError(f"the signal must have more than {padding} samples to be filtered")
    return np.asarray(scipy_signal.sosfiltfilt(sections, data, axis=0))


def lowpass_recording(
    recording: ForcePlateRecording, cutoff: float, order: int = DEFAULT_FILTER_ORDER
) -> ForcePlateRecording:
    """Return the recording with its force and moment low-pass filtered (zero phase)."""
    rate = recording.sampling_rate
    return recording.with_signals(
        recording.time,
        lowpass_filter(recording.force_in_plate, rate, cutoff, order),
        lowpass_filter(recording.moment_in_plate, rate, cutoff, order),
    )


def resample_signal(values: np.ndarray, sampling_rate: float, new_rate: float) -> np.ndarray:
    """Return ``values`` (samples along axis 0) resampled from ``sampling_rate`` to ``new_rate``.

    Raises:
        DataError: a rate is not positive, or their ratio is not a fraction with a
            denominator up to :data:`RATE_RATIO_DENOMINATOR_LIMIT`.
    """
    if not (
        np.isfinite(sampling_rate)
        and np.isfinite(new_rate)
        and sampling_rate > 0.0
        and new_rate > 0.0
    ):
        raise DataError(
            f"sampling rates must be finite and positive, got {sampling_rate:.{RATE_DIGITS}g} Hz "
            f"-> {new_rate:.{RATE_DIGITS}g} Hz"
        )
    ratio = Fraction(new_rate / sampling_rate).limit_denominator(RATE_RATIO_DENOMINATOR_LIMIT)
    if (
        abs(float(ratio) - new_rate / sampling_rate)
        > RATE_RATIO_TOLERANCE * new_rate / sampling_rate
    ):
        raise DataError(
            f"new_rate / sampling_rate = {new_rate:.{RATE_DIGITS}g} Hz / "
            f"{sampling_rate:.{RATE_DIGITS}g} Hz = {new_rate / sampling_rate:.{RATE_DIGITS}g} "
            f"is not a fraction with a denominator up to {RATE_RATIO_DENOMINATOR_LIMIT}; "
            "choose a rate such as 100 Hz from 1000 Hz"
        )
    data = np.asarray(values, dtype=float)
    return np.asarray(scipy_signal.resample_poly(data, ratio.numerator, ratio.denominator, axis=0))


def resample_recording(recording: ForcePlateRecording, new_rate: float) -> ForcePlateRecording:
    """Return the recording resampled to ``new_rate`` [Hz] (force and moment)."""
    rate = recording.sampling_rate
    force = resample_signal(recording.force_in_plate, rate, new_rate)
    moment = resample_signal(recording.moment_in_plate, rate, new_rate)
    time = recording.time[0] + np.arange(force.shape[0]) / new_rate
    return recording.with_signals(time, force, moment)


def detrend_cop(
    trajectory: CopTrajectory, kind: Literal["constant", "linear"] = "linear"
) -> CopTrajectory:
    """Return the trajectory with the mean or linear trend removed from x and y.

    Raises:
        DataError: the trajectory has gaps (detrend a window without gaps), or
            ``kind`` is unknown.
    """
    if kind not in ("constant", "linear"):
        raise DataError(f"kind must be 'constant' or 'linear', got {kind!r}")
    if trajectory.has_gaps():
        first = trajectory.gaps[0]
        raise DataError(
            f"the trajectory has {len(trajectory.gaps)} gap(s), the first in "
            f"[{first.start:.3f}, {first.end:.3f}] s; detrend a window without gaps"
        )
    cop = np.array(trajectory.cop)
    cop[:, :2] = scipy_signal.detrend(cop[:, :2], axis=0, type=kind)
    return CopTrajectory(
        trajectory.time,
        cop,
        trajectory.normal_force,
        trajectory.force_threshold,
        trajectory.anteroposterior_axis,
    )
