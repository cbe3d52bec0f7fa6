r"""Foot rotation indicator of a foot in single support (Goswami 1999; chapter §3.5).

The FRI is the point :math:`F` of the ground where the ground reaction would have to
act for the support foot to stay at rest. The foot's Newton–Euler equations with
the foot at rest, and those of the rest of the body, give the ground wrench the
foot would need (all world axes, N and N·m):

.. math::

    w_{\text{needed}} = \dot h_{\text{rest}} - M g
    = (\dot h - \dot h_{\text{foot}}) - M g,

the momentum rate of every body but the foot (:math:`\dot h_{\text{foot}}` removed
from the whole body's :math:`\dot h`) minus the weight of the whole body, :math:`M`
its mass. :math:`F` is the CoP of :math:`w_{\text{needed}}` in the sole's plane
(:mod:`poise.balance.cop`). While the foot is flat and at rest,
:math:`\dot h_{\text{foot}} = 0` and the FRI is the ZMP (= the CoP); when the foot
starts to rotate about an edge, the FRI leaves the sole, and its signed distance
to the sole polygon (positive inside) measures how strongly it turns.

The foot's momentum rate, in its body frame, is
:math:`\dot h_{\text{foot}} = I a + v \times^* I v` (spatial inertia :math:`I`,
spatial velocity :math:`v` and acceleration :math:`a` from Pinocchio's forward
kinematics), moved to world axes at the world origin.

Reference: A. Goswami, "Postural stability of biped robots and the foot-rotation
indicator (FRI) point", Int. J. Robotics Research 18(6), 1999.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from poise.balance._result_arrays import freeze_array_fields
from poise.balance.cop import compute_cop
from poise.balance.zmp import compute_contact_wrench_from_motion
from poise.errors import ModelError, ShapeError
from poise.geometry.polygon import convex_hull, signed_distance
from poise.model.configuration import as_configuration

__all__ = ["FootRotationIndicator", "compute_fri"]


@dataclass(frozen=True)
class FootRotationIndicator:
    """The FRI of a support foot and how far inside its sole it lies.

    Attributes:
        point: the FRI (3,) [m, world], in the sole's plane.
        margin: signed distance [m] from the FRI to the sole's boundary, measured in
            the sole's plane; positive inside (the foot does not rotate).
        zmp: the ZMP (3,) [m, world] of the same motion in the same plane.
    """

    point: np.ndarray
    margin: float
    zmp: np.ndarray

    def __post_init__(self) -> None:
        freeze_array_fields(self, ("point", "zmp"))


def _frame_id(model: pin.Model, frame: str) -> int:
    if not model.existFrame(frame):
        names = [item.name for item in model.frames]
        raise ModelError(
            f"sole_frame must be a frame of the model, got {frame!r}; known frames: {names}"
        )
    return int(model.getFrameId(frame))


def compute_fri(
    model: pin.Model,
    configuration: Any,
    velocity: Any,
    acceleration: Any,
    sole_frame: str,
    sole_corners: Any,
    data: pin.Data | None = None,
) -> FootRotationIndicator:
    """Return the FRI of the foot carrying ``sole_frame`` in single support.

    ``sole_frame`` is a frame of ``model`` whose origin lies on the sole and whose z
    axis is the sole's normal (into the foot); ``sole_corners`` (k, 2) [m] are the
    sole polygon's vertices in that frame's (x, y) coordinates. The foot is the
    body of the frame's parent joint.
    """
    corners = np.asarray(sole_corners, dtype=float)
    if corners.ndim != 2 or corners.shape[1] != 2 or corners.shape[0] < 3:
        raise ShapeError(
            f"sole_corners must have shape (k, 2) with k >= 3, got {corners.shape}; "
            "give the sole polygon in the sole frame's (x, y) coordinates"
        )
    work = model.createData() if data is None else data
    configuration = as_configuration(model, configuration)
    wrench, com = compute_contact_wrench_from_motion(
        model, configuration, velocity, acceleration, work
    )
    frame_id = _frame_id(model, sole_frame)
    q = np.asarray(configuration, dtype=float)
    v = np.asarray(velocity, dtype=float)
    a = np.asarray(acceleration, dtype=float)
    pin.forwardKinematics(model, work, q, v, a)
    pin.updateFramePlacements(model, work)
    joint = model.frames[frame_id].parentJoint
    inertia = model.inertias[joint]
    body_velocity = work.v[joint]
    body_rate = inertia * work.a[joint] + body_velocity.cross(inertia * body_velocity)
    foot_rate = work.oMi[joint].act(body_rate)  # world axes, at the world origin
    # whole-body contact wrench moved from the CoM to the world origin
    force = wrench[:3]
    moment_at_origin = wrench[3:] + np.cross(com, force)
    needed = np.concatenate(
        [
            force - np.array(foot_rate.linear),
            moment_at_origin - np.array(foot_rate.angular),
        ]
    )
    sole = work.oMf[frame_id]
    normal = np.array(sole.rotation[:, 2])
    origin = np.array(sole.translation)
    point = compute_cop(needed, np.zeros(3), origin, normal)
    zmp = compute_cop(np.concatenate([force, moment_at_origin]), np.zeros(3), origin, normal)
    local = sole.rotation.T @ (point - origin)
    polygon = convex_hull(corners)
    return FootRotationIndicator(point=point, margin=signed_distance(polygon, local[:2]), zmp=zmp)
