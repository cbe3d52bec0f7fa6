r"""The base of every task: a least-squares objective on accelerations (chapter §3.7).

A task drives a quantity :math:`x` (a point, an orientation, joint angles, a
momentum, a contact force) towards a reference. At the acceleration level it is
the linear equation, in the decision variables,

.. math::
    J \dot\nu = \ddot x^{des} - \dot J \nu,\qquad
    \ddot x^{des} = \ddot x^* + K_p (x^* - x) + K_d (\dot x^* - \dot x)

(3.51), solved in the least-squares sense with weight :math:`W`:
:math:`\|W^{1/2}(J\dot\nu + \dot J\nu - \ddot x^{des})\|^2` (3.52)–(3.53).
``stiffness`` :math:`K_p` is in [1/s²] and ``damping`` :math:`K_d` in [1/s]; the
default damping is critical, :math:`2\sqrt{K_p}`.

A task produces a :class:`TaskEquation`, whose matrices act on blocks of the
decision vector :math:`(\dot\nu, \tau, w_{c_1} \dots w_{c_m})`; the QP builder
places them in whatever formulation it assembles.
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import pinocchio as pin

from poise.control.robot_state import RobotState
from poise.errors import ModelError, ShapeError

__all__ = ["Task", "TaskEquation", "check_frame", "check_mask"]


@dataclass(frozen=True)
class TaskEquation:
    r"""Rows of one task: :math:`A_{\dot\nu}\dot\nu + A_\tau\tau + \sum A_{c}w_c \approx b`.

    ``weights`` are per row [cost per unit² of the row]; ``error`` is the task's
    position-level error :math:`x^* - x` (for reporting, in the task's units).
    """

    name: str
    level: int
    target: np.ndarray
    weights: np.ndarray
    acceleration_matrix: np.ndarray | None = None
    torque_matrix: np.ndarray | None = None
    wrench_matrices: Mapping[str, np.ndarray] = field(default_factory=dict)
    error: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        rows = self.target.shape[0]
        if self.weights.shape != (rows,):
            raise ShapeError(
                f"task {self.name!r}: weights must have shape ({rows},), got {self.weights.shape}"
            )
        blocks = [self.acceleration_matrix, self.torque_matrix, *self.wrench_matrices.values()]
        for block in blocks:
            if block is not None and block.shape[0] != rows:
                raise ShapeError(
                    f"task {self.name!r}: every matrix must have {rows} rows, got {block.shape}"
                )
        if all(block is None for block in blocks):
            raise ShapeError(f"task {self.name!r} acts on no decision variable")
        object.__setattr__(self, "wrench_matrices", MappingProxyType(dict(self.wrench_matrices)))

    @property
    def rows(self) -> int:
        """Number of scalar rows of the task."""
        return int(self.target.shape[0])


def check_mask(mask: object, size: int, name: str) -> np.ndarray:
    """Return ``mask`` as a boolean array of ``size`` with at least one True, or raise."""
    array = np.ones(size, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
    if array.shape != (size,):
        raise ShapeError(
            f"{name} must be a boolean mask of shape ({size},), got shape {array.shape}; "
            f"give one flag per axis"
        )
    if not array.any():
        raise ShapeError(f"{name} selects no axis; set at least one flag to True")
    array.setflags(write=False)
    return array


def check_frame(model: pin.Model, frame: str, task_name: str) -> None:
    """Raise :class:`ModelError` naming the task if ``frame`` is not a frame of ``model``."""
    if not model.existFrame(str(frame)):
        bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY][:6]
        raise ModelError(
            f"task {task_name!r}: frame {frame!r} is not a frame of the model; "
            f"use one of the model's frames (e.g. {', '.join(map(repr, bodies))})"
        )


class Task(abc.ABC):
    r"""A least-squares objective on task accelerations with PD feedback.

    Parameters
    ----------
    name
        Name reported in results.
    weight
        Weight of the task in its level [cost per (unit/s²)²].
    level
        Priority level, 0 the highest; tasks of one level are weighted together.
    stiffness
        :math:`K_p` [1/s²].
    damping
        :math:`K_d` [1/s]; ``None`` for critical damping :math:`2\sqrt{K_p}`.
    """

    def __init__(
        self,
        name: str,
        *,
        weight: float = 1.0,
        level: int = 0,
        stiffness: float = 100.0,
        damping: float | None = None,
    ) -> None:
        if not (np.isfinite(weight) and weight > 0.0):
            raise ShapeError(f"task {name!r}: weight must be positive and finite, got {weight}")
        if int(level) != level or level < 0:
            raise ShapeError(f"task {name!r}: level must be an integer ≥ 0, got {level}")
        if not (np.isfinite(stiffness) and stiffness >= 0.0):
            raise ShapeError(f"task {name!r}: stiffness must be ≥ 0 [1/s²], got {stiffness}")
        if damping is None:
            damping = 2.0 * float(np.sqrt(stiffness))
        if not (np.isfinite(damping) and damping >= 0.0):
            raise ShapeError(f"task {name!r}: damping must be ≥ 0 [1/s], got {damping}")
        self.name = name
        self.weight = float(weight)
        self.level = int(level)
        self.stiffness = float(stiffness)  # [1/s²]
        self.damping = float(damping)  # [1/s]

    def check_model(self, model: pin.Model) -> None:
        """Raise if the task cannot act on ``model`` (a missing frame, a wrong size).

        Called when the task joins a controller, so that a typo fails there and
        not at the first step; tasks that name nothing of the model accept any.
        """
        del model

    def compute_desired_acceleration(
        self,
        error: np.ndarray,
        velocity_error: np.ndarray,
        feedforward: np.ndarray,
    ) -> np.ndarray:
        r"""Return :math:`\ddot x^* + K_p e + K_d \dot e` in the task's units per s²."""
        return feedforward + self.stiffness * error + self.damping * velocity_error

    def _masked_acceleration_equation(
        self,
        mask: np.ndarray,
        acceleration_matrix: np.ndarray,
        target: np.ndarray,
        error: np.ndarray,
    ) -> TaskEquation:
        r"""Return the ``mask`` rows of :math:`J \dot\nu = b`, each of the task's weight."""
        return TaskEquation(
            name=self.name,
            level=self.level,
            acceleration_matrix=acceleration_matrix[mask],
            target=target[mask],
            weights=np.full(int(mask.sum()), self.weight),
            error=error[mask],
        )

    @abc.abstractmethod
    def compute_equation(self, state: RobotState, time: float) -> TaskEquation:
        """Return the task's rows at ``state`` and ``time`` [s]."""

    @abc.abstractmethod
    def compute_error(self, state: RobotState, time: float) -> np.ndarray:
        """Return the position-level error :math:`x^* - x` in the task's units."""
