r"""Frequency-domain sway measures from a Welch power spectral density (Prieto et al. 1996).

The one-sided PSD :math:`G(f_k)` [m²/Hz] of a sway coordinate (AP, ML, or the
resultant distance RD) is estimated by Welch's method (Hann window, 50 %
overlap, mean removed per segment; ``scipy.signal.welch``). With
:math:`\Delta f` the bin width and sums over the bins :math:`f_k` of the
analysis band :math:`[f_{lo}, f_{hi}]` (default 0.15–5 Hz, Prieto's band), the
spectral moments are :math:`\mu_j = \sum f_k^j\, G(f_k)\, \Delta f`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
from scipy import signal as scipy_signal

from poise.errors import DataError, ShapeError

__all__ = [
    "BAND_EDGE_TOLERANCE",
    "DEFAULT_BAND",
    "DEFAULT_SEGMENT_DURATION",
    "MINIMUM_SEGMENT_SAMPLES",
    "NEGLIGIBLE_POWER",
    "PowerSpectrum",
    "SpectralMeasures",
    "check_band",
    "compute_power_spectrum",
    "compute_spectral_measures",
]

DEFAULT_BAND: Final[tuple[float, float]] = (0.15, 5.0)  # [Hz]
DEFAULT_SEGMENT_DURATION: Final[float] = 10.0  # [s], Welch segment; 0.1 Hz resolution
MINIMUM_SEGMENT_SAMPLES: Final[int] = 8  # [-], fewest samples of a Welch segment
BAND_EDGE_TOLERANCE: Final[float] = 1e-12  # [Hz], slack on the Nyquist edge of the band
NEGLIGIBLE_POWER: Final[float] = 1e-20  # [m²], i.e. 0.1 nm RMS: below it a coordinate is still
"""Band power below which the power frequencies are undefined (reported as ``nan``)."""


@dataclass(frozen=True)
class PowerSpectrum:
    """A one-sided PSD: ``frequency`` [Hz] and ``density`` [m²/Hz], both ``(k,)``."""

    frequency: np.ndarray
    density: np.ndarray

    def __post_init__(self) -> None:
        frequency = np.array(self.frequency, dtype=float)
        density = np.array(self.density, dtype=float)
        if frequency.ndim != 1 or frequency.size < 2 or density.shape != frequency.shape:
            raise ShapeError(
                f"frequency and density must both be (k,) with k >= 2, got {frequency.shape} "
                f"and {density.shape}"
            )
        for name, array in (("frequency", frequency), ("density", density)):
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    @property
    def resolution(self) -> float:
        """Bin width :math:`\\Delta f` [Hz]."""
        return float(self.frequency[1] - self.frequency[0])


@dataclass(frozen=True)
class SpectralMeasures:
    r"""Spectral measures of one sway coordinate over the analysis band.

    Attributes:
        total_power: :math:`\mu_0` [m²].
        power_frequency_50: smallest :math:`f_k` with :math:`\sum_{f_j \le f_k} G
            \Delta f \ge 0.5\, \mu_0` [Hz].
        power_frequency_95: the same at 95 % [Hz].
        centroidal_frequency: :math:`\sqrt{\mu_2 / \mu_0}` [Hz].
        frequency_dispersion: :math:`\sqrt{1 - \mu_1^2 / (\mu_0 \mu_2)}` [-], 0 for a
            pure tone, about 0.5 for a flat spectrum.

    A coordinate that does not move (band power below :data:`NEGLIGIBLE_POWER`)
    has no power frequencies: they are ``nan``.
    """

    total_power: float
    power_frequency_50: float
    power_frequency_95: float
    centroidal_frequency: float
    frequency_dispersion: float


def check_band(band: object) -> tuple[float, float]:
    """Return ``band`` as ``(low, high)`` [Hz]; raise :class:`DataError` unless two numbers."""
    try:
        low, high = (float(value) for value in band)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise DataError(
            f"band must be two frequencies (low, high) in Hz, got {band!r}; e.g. {DEFAULT_BAND}"
        ) from None
    return low, high


def compute_power_spectrum(
    values: np.ndarray, sampling_rate: float, segment_duration: float = DEFAULT_SEGMENT_DURATION
) -> PowerSpectrum:
    """Return the Welch PSD of ``values`` [m] sampled at ``sampling_rate`` [Hz].

    Segments last ``segment_duration`` [s], or the whole record if it is shorter.

    Raises:
        DataError: non-finite samples, a non-positive rate or segment duration.
    """
    data = np.asarray(values, dtype=float)
    if data.ndim != 1 or data.size < 8 or not np.all(np.isfinite(data)):
        raise DataError(
            f"values must be (N,) finite samples with N >= 8, got shape {data.shape}; "
            "choose a window without gaps"
        )
    if not (sampling_rate > 0.0 and segment_duration > 0.0):
        raise DataError(
            f"sampling_rate and segment_duration must be positive, got {sampling_rate} Hz "
            f"and {segment_duration} s"
        )
    segment = int(min(data.size, round(segment_duration * sampling_rate)))
    if segment < MINIMUM_SEGMENT_SAMPLES:
        raise DataError(
            f"segment_duration {segment_duration} s holds {segment} samples at "
            f"{sampling_rate:.6g} Hz; use at least {MINIMUM_SEGMENT_SAMPLES / sampling_rate:.3g} s "
            f"({MINIMUM_SEGMENT_SAMPLES} samples; the default is {DEFAULT_SEGMENT_DURATION} s)"
        )
    frequency, density = scipy_signal.welch(
        data, fs=sampling_rate, window="hann", nperseg=segment, detrend="constant"
    )
    return PowerSpectrum(np.asarray(frequency), np.asarray(density))


def compute_spectral_measures(
    spectrum: PowerSpectrum, band: tuple[float, float] = DEFAULT_BAND
) -> SpectralMeasures:
    """Return the spectral measures of ``spectrum`` over ``band`` [Hz] (formulae above).

    Raises:
        DataError: the band is empty, reversed or beyond Nyquist.
    """
    low, high = check_band(band)
    frequency, density = spectrum.frequency, spectrum.density
    if not 0.0 <= low < high <= frequency[-1] + BAND_EDGE_TOLERANCE:
        raise DataError(
            f"band must satisfy 0 <= low < high <= {frequency[-1]} Hz (Nyquist), got {band}"
        )
    inside = (frequency >= low) & (frequency <= high)
    if int(inside.sum()) < 2:
        raise DataError(
            f"band {band} Hz holds {int(inside.sum())} spectral bins of width "
            f"{spectrum.resolution:.3g} Hz; widen the band or use a longer record"
        )
    bins, power = frequency[inside], density[inside] * spectrum.resolution
    moments = [float(np.sum(bins**order * power)) for order in range(3)]
    if not moments[0] > NEGLIGIBLE_POWER:
        undefined = float("nan")
        return SpectralMeasures(moments[0], undefined, undefined, undefined, undefined)
    cumulative = np.cumsum(power) / moments[0]
    dispersion_squared = 1.0 - moments[1] ** 2 / (moments[0] * moments[2])
    return SpectralMeasures(
        total_power=moments[0],
        power_frequency_50=float(bins[np.searchsorted(cumulative, 0.5)]),
        power_frequency_95=float(bins[np.searchsorted(cumulative, 0.95)]),
        centroidal_frequency=float(np.sqrt(moments[2] / moments[0])),
        frequency_dispersion=float(np.sqrt(max(dispersion_squared, 0.0))),
    )
