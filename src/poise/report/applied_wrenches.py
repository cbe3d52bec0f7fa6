r"""The external wrenches applied to the body along a record, and when.

A simulation records, per model frame that a wrench was applied to (a push on
the thorax, a panel's reaction on the palms), the wrench :math:`(f, \tau)`
[N, N·m] at the frame origin in world axes at each sample
(:attr:`poise.simulate.record.TrajectoryRecord.external_wrenches`; zeros while
none is). A sample *applies* it when :math:`\|f\|` is above :data:`APPLIED_FORCE`
or :math:`\|\tau\|` above :data:`APPLIED_TORQUE`; consecutive such samples are
one application, summarised by :class:`AppliedWrench` for the report's table.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from poise.errors import DataError
from poise.report._arrays import as_matrix, as_times

__all__ = [
    "APPLIED_FORCE",
    "APPLIED_TORQUE",
    "AppliedWrench",
    "compute_applied_samples",
    "compute_applied_wrenches",
]

APPLIED_FORCE: Final[float] = 1e-6  # [N] a force above it is applied (and gets an arrow)
APPLIED_TORQUE: Final[float] = 1e-6  # [N·m] a torque above it is applied


@dataclass(frozen=True)
class AppliedWrench:
    """One application of an external wrench to ``frame``, over consecutive samples."""

    frame: str
    start: float  # [s] first sample that applies it
    end: float  # [s] last sample that applies it
    largest_force: float  # [N] largest ‖f‖ over those samples
    largest_torque: float  # [N·m] largest ‖τ‖ over those samples

    def as_dict(self) -> dict[str, Any]:
        """Return the plain fields (a row of the report's table)."""
        return {
            "frame": self.frame,
            "start": self.start,
            "end": self.end,
            "largest_force": self.largest_force,
            "largest_torque": self.largest_torque,
        }


def _wrench_series(frame: str, value: Any, count: int) -> np.ndarray:
    series = as_matrix(f"external_wrenches[{frame!r}]", value, 6)
    if series.shape[0] != count:
        raise DataError(
            f"external_wrenches[{frame!r}] must have one row per time ({count}), got "
            f"{series.shape[0]}"
        )
    return series


def compute_applied_samples(wrenches: Any) -> np.ndarray:
    """Return, per row of ``wrenches`` (n, 6) ``(f, τ)``, whether it applies a wrench (n,)."""
    series = as_matrix("wrenches", wrenches, 6)
    forces = np.linalg.norm(series[:, :3], axis=1)
    torques = np.linalg.norm(series[:, 3:], axis=1)
    return np.asarray((forces > APPLIED_FORCE) | (torques > APPLIED_TORQUE))


def compute_applied_wrenches(times: Any, wrenches: Mapping[str, Any]) -> tuple[AppliedWrench, ...]:
    """Return the applications of ``wrenches`` {frame: (n, 6)} at ``times`` (n,) [s].

    In the order of the frames, then of time; a frame whose wrench is zero
    throughout gives none.
    """
    samples = as_times(times)
    applications = []
    for frame, value in wrenches.items():
        series = _wrench_series(frame, value, samples.shape[0])
        applied = compute_applied_samples(series)
        edges = np.diff(np.concatenate([[0], applied.astype(int), [0]]))
        starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        for first, after in zip(starts, stops, strict=True):
            chunk = series[first:after]
            applications.append(
                AppliedWrench(
                    frame=frame,
                    start=float(samples[first]),
                    end=float(samples[after - 1]),
                    largest_force=float(np.linalg.norm(chunk[:, :3], axis=1).max()),
                    largest_torque=float(np.linalg.norm(chunk[:, 3:], axis=1).max()),
                )
            )
    return tuple(applications)
