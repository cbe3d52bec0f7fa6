r"""Dynamic balance from motion capture: CoM trajectory, XCoM and margin of stability over time.

The centre of mass comes either directly (a marker or a trajectory computed
elsewhere) or from a mannequin posed by a trajectory of configurations
:math:`q(t)` (Pinocchio's ``centerOfMass`` through :mod:`poise.model.dynamics`).
Its velocity, when not given, is the second-order central difference
(``numpy.gradient``, one-sided at the ends). Each sample then gives Hof's
:math:`\xi = c + \dot c / \omega_0` (:func:`poise.balance.xcom`) and the signed
distance of its ground projection to the base of support,
:func:`poise.balance.margin_of_stability` (positive inside).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
import pinocchio as pin

from poise.balance.xcom import margin_of_stability, xcom
from poise.errors import DataError, ModelError, ShapeError
from poise.geometry.polygon import convex_hull
from poise.model.dynamics import com_position
from poise.model.mannequin import Mannequin

__all__ = [
    "QUATERNION_NORM_TOLERANCE",
    "MarginOfStabilityTrajectory",
    "compute_com_trajectory",
    "compute_margin_of_stability_trajectory",
]

QUATERNION_NORM_TOLERANCE: Final[float] = 1e-6  # [-], |‖q[3:7]‖ − 1| accepted per row


@dataclass(frozen=True)
class MarginOfStabilityTrajectory:
    """XCoM and margin of stability over time.

    Attributes:
        time: [s], ``(n,)``.
        com: centre of mass [m], world frame, ``(n, 3)``.
        com_velocity: [m/s], world frame, ``(n, 3)``.
        xcom: extrapolated centre of mass [m], world frame, ``(n, 3)``.
        margin: margin of stability [m], ``(n,)``, positive inside the support.
        leg_length: the pendulum length used [m].
    """

    time: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    xcom: np.ndarray
    margin: np.ndarray
    leg_length: float

    def __post_init__(self) -> None:
        for name in ("time", "com", "com_velocity", "xcom", "margin"):
            array = np.array(getattr(self, name), dtype=float)
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    def minimum_margin(self) -> tuple[float, float]:
        """Return ``(time [s], margin [m])`` of the smallest margin."""
        index = int(np.argmin(self.margin))
        return float(self.time[index]), float(self.margin[index])


def compute_com_trajectory(mannequin: Mannequin, configurations: np.ndarray) -> np.ndarray:
    """Return the whole-body centre of mass [m], world frame, ``(n, 3)``, along ``configurations``.

    Args:
        mannequin: the body.
        configurations: ``(n, nq)`` configurations :math:`q(t)` of ``mannequin``.

    Raises:
        ShapeError: ``configurations`` is not ``(n, nq)`` or holds NaN or inf.
        ModelError: a row's quaternion is not unit (:data:`QUATERNION_NORM_TOLERANCE`).
    """
    q_trajectory = np.asarray(configurations, dtype=float)
    if q_trajectory.ndim != 2 or q_trajectory.shape[1] != mannequin.nq:
        raise ShapeError(
            f"configurations must have shape (n, {mannequin.nq}) (one q per row), got "
            f"{q_trajectory.shape}"
        )
    finite = np.all(np.isfinite(q_trajectory), axis=1)
    if not np.all(finite):
        row = int(np.flatnonzero(~finite)[0])
        raise ShapeError(
            f"configurations must be finite, but row {row} holds NaN or inf; cut or fill the "
            "gaps of the motion first"
        )
    model = mannequin.model
    for row, q in enumerate(q_trajectory):
        if not pin.isNormalized(model, q, QUATERNION_NORM_TOLERANCE):
            raise ModelError(
                f"configurations[{row}] must hold unit quaternions (x y z w), but its root "
                f"quaternion q[3:7] has norm {np.linalg.norm(q[3:7]):.6g}; normalise each row "
                "with pinocchio.normalize(model, q)"
            )
    data = mannequin.create_data()
    return np.array([com_position(model, data, q) for q in q_trajectory])


def _support_polygons(support: np.ndarray | Sequence[np.ndarray], count: int) -> list[np.ndarray]:
    if isinstance(support, np.ndarray) and support.ndim == 2:
        return [convex_hull(support)] * count
    polygons = list(support)
    if len(polygons) != count:
        raise ShapeError(
            f"support must be one (k, 2) polygon or {count} footprint point sets (one per "
            f"sample), got {len(polygons)} sets"
        )
    return [convex_hull(np.asarray(points, dtype=float)) for points in polygons]


def compute_margin_of_stability_trajectory(
    time: np.ndarray,
    com: np.ndarray,
    support: np.ndarray | Sequence[np.ndarray],
    leg_length: float,
    com_velocity: np.ndarray | None = None,
) -> MarginOfStabilityTrajectory:
    """Return XCoM and margin of stability at every sample.

    Args:
        time: sample times [s], ``(n,)``, increasing.
        com: centre of mass [m], world frame, ``(n, 3)``.
        support: the base of support, either one polygon or point set ``(k, 2)``
            [m] for every sample, or ``n`` footprint point sets ``(k_i, 2)`` (their
            convex hulls are taken).
        leg_length: pendulum length :math:`l` [m].
        com_velocity: [m/s], ``(n, 3)``; estimated from ``com`` when omitted.

    Raises:
        ShapeError: shapes disagree. DataError: ``time`` is not increasing.
    """
    times = np.asarray(time, dtype=float)
    positions = np.asarray(com, dtype=float)
    if times.ndim != 1 or times.size < 2 or positions.shape != (times.size, 3):
        raise ShapeError(
            f"time (n,) with n >= 2 and com (n, 3) must agree, got {times.shape} and "
            f"{positions.shape}"
        )
    if not np.all(np.diff(times) > 0.0):
        raise DataError("time must be strictly increasing")
    if com_velocity is None:
        velocities = np.gradient(positions, times, axis=0)
    else:
        velocities = np.asarray(com_velocity, dtype=float)
    extrapolated = xcom(positions, velocities, leg_length)
    polygons = _support_polygons(support, times.size)
    margins = np.array(
        [
            margin_of_stability(point, polygon)
            for point, polygon in zip(extrapolated, polygons, strict=True)
        ]
    )
    return MarginOfStabilityTrajectory(
        times, positions, velocities, extrapolated, margins, float(leg_length)
    )
