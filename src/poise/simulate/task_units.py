"""The unit of each task's position-level error :math:`x^* - x`, for summaries.

A task's error is a vector in the task's own units (docs/control.md): metres for a
point (frame position, CoM), radians for an orientation (a rotation vector) and for
the joints of a posture (metres for a prismatic joint), kg·m²/s for the angular
momentum. A frame pose task stacks a position and a rotation vector, so the norm of
its error mixes metres and radians: :func:`split_pose_error` gives each part.
"""

from __future__ import annotations

from typing import Final

import numpy as np

from poise.control.tasks.angular_momentum_task import AngularMomentumTask
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.frame_orientation_task import FrameOrientationTask
from poise.control.tasks.frame_pose_task import FramePoseTask
from poise.control.tasks.frame_position_task import FramePositionTask
from poise.control.tasks.posture_task import PostureTask
from poise.control.tasks.task import Task

__all__ = ["POSE_UNIT", "split_pose_error", "task_error_unit"]

POSE_UNIT: Final[str] = "m and rad"
"""The unit of a pose task's error norm: position [m] and rotation vector [rad] together."""

_UNITS: Final[tuple[tuple[type[Task], str], ...]] = (
    (FramePoseTask, POSE_UNIT),
    (FramePositionTask, "m"),
    (CoMTask, "m"),
    (FrameOrientationTask, "rad"),
    (PostureTask, "rad"),
    (AngularMomentumTask, "kg·m²/s"),
)


def task_error_unit(task: Task) -> str:
    """Return the unit of ``task``'s error norm (``""`` for a task of unknown kind)."""
    for kind, unit in _UNITS:
        if isinstance(task, kind):
            return unit
    return ""


def split_pose_error(task: FramePoseTask, error: np.ndarray) -> tuple[float, float]:
    """Return the norms of the position [m] and rotation-vector [rad] parts of a pose error.

    ``error`` holds the task's masked rows, position rows first (its ``mask``).
    """
    linear = int(np.count_nonzero(np.asarray(task.mask)[:3]))
    values = np.asarray(error, dtype=float)
    return float(np.linalg.norm(values[:linear])), float(np.linalg.norm(values[linear:]))
