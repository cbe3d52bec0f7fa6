r"""Posture task in joint space: :math:`\dot\nu_a = K_p (q^*_a \ominus q_a) - K_d \nu_a`.

The error is taken on the configuration manifold, :math:`q^* \ominus q =`
``pin.difference(model, q, q*)``, restricted to the actuated coordinates
(the free-flyer's six are left to the other tasks) [rad, or m for prismatic
joints]. The chapter adds such a task to make the QP's solution unique and to
express a preferred, comfortable posture (§3.7).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from poise.control.robot_state import FREE_FLYER_VELOCITY_SIZE, RobotState
from poise.control.tasks.task import Task, TaskEquation
from poise.errors import ShapeError

__all__ = ["PostureTask"]


class PostureTask(Task):
    """Drive the actuated joints to a reference configuration ``q*`` (shape (nq,))."""

    def __init__(
        self,
        target_configuration: np.ndarray,
        *,
        joint_weights: np.ndarray | None = None,
        name: str = "posture",
        weight: float = 1.0,
        level: int = 0,
        stiffness: float = 25.0,
        damping: float | None = None,
    ) -> None:
        super().__init__(name, weight=weight, level=level, stiffness=stiffness, damping=damping)
        self.target_configuration = np.array(target_configuration, dtype=float).reshape(-1)
        self.joint_weights = None if joint_weights is None else np.array(joint_weights, float)
        self._selection: np.ndarray | None = None

    def set_target(self, target_configuration: np.ndarray) -> None:
        """Replace the reference configuration (shape (nq,))."""
        self.target_configuration = np.array(target_configuration, dtype=float).reshape(-1)

    def check_model(self, model: pin.Model) -> None:
        """Raise :class:`~poise.errors.ShapeError` if ``q*`` or the weights do not fit ``model``."""
        if self.target_configuration.shape != (model.nq,):
            raise ShapeError(
                f"task {self.name!r}: target_configuration must have shape ({model.nq},), got "
                f"{self.target_configuration.shape}; pass a full configuration of the model"
            )
        if not np.isfinite(self.target_configuration).all():
            raise ShapeError(
                f"task {self.name!r}: target_configuration must be finite, got NaN or inf"
            )
        actuated = model.nv - FREE_FLYER_VELOCITY_SIZE
        if self.joint_weights is not None and self.joint_weights.shape != (actuated,):
            raise ShapeError(
                f"task {self.name!r}: joint_weights must have shape ({actuated},), one per "
                f"actuated velocity coordinate, got {self.joint_weights.shape}"
            )

    def _selection_matrix(self, state: RobotState) -> np.ndarray:
        model = state.model
        self.check_model(model)  # set_target may have changed q* since the task was added
        actuated = model.nv - FREE_FLYER_VELOCITY_SIZE
        if self._selection is None or self._selection.shape[1] != model.nv:
            selection = np.zeros((actuated, model.nv))
            selection[:, FREE_FLYER_VELOCITY_SIZE:] = np.eye(actuated)
            self._selection = selection
        return self._selection

    def compute_error(self, state: RobotState, time: float) -> np.ndarray:
        """Return :math:`q^* \\ominus q` on the actuated coordinates [rad]."""
        self._selection_matrix(state)
        difference = pin.difference(state.model, state.configuration, self.target_configuration)
        return np.asarray(difference[FREE_FLYER_VELOCITY_SIZE:])

    def compute_equation(self, state: RobotState, time: float) -> TaskEquation:
        """Return one row per actuated velocity coordinate."""
        selection = self._selection_matrix(state)
        error = self.compute_error(state, time)
        velocity = state.velocity[FREE_FLYER_VELOCITY_SIZE:]
        desired = self.compute_desired_acceleration(error, -velocity, np.zeros_like(error))
        weights = np.full(error.shape[0], self.weight)
        if self.joint_weights is not None:
            weights = weights * self.joint_weights
        return TaskEquation(
            name=self.name,
            level=self.level,
            acceleration_matrix=selection,
            target=desired,
            weights=weights,
            error=error,
        )
