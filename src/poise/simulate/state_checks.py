"""Checks of a state given to the simulation layer, run once at entry (never per step).

A configuration ``q`` must hold unit quaternions (the free flyer's ``(x, y, z, w)``
at ``q[3:7]``, and any spherical joint's): Pinocchio turns a quaternion of norm
``s`` into a rotation scaled by ``s²``, so the kinematics would be silently wrong.
"""

from __future__ import annotations

from typing import Final

import numpy as np
import pinocchio as pin

from poise.errors import ModelError, ShapeError

__all__ = ["NORMALIZATION_TOLERANCE", "check_initial_state", "check_unit_quaternions"]

NORMALIZATION_TOLERANCE: Final[float] = 1e-6  # [-], |‖quaternion‖ − 1| allowed in q at the start


def check_unit_quaternions(model: pin.Model, q: np.ndarray) -> None:
    """Raise :class:`ModelError` unless every quaternion of ``q`` (nq,) has norm 1."""
    if pin.isNormalized(model, q, NORMALIZATION_TOLERANCE):
        return
    ends = [
        (model.names[joint.id], joint.idx_q + joint.nq)
        for joint in model.joints
        if joint.nq == joint.nv + 1  # a quaternion last: free flyer (7, 6), spherical (4, 3)
    ]
    norms = [
        f"configuration[{end - 4}:{end}] (joint {joint!r}) has norm "
        f"{np.linalg.norm(q[end - 4 : end]):.6g}"
        for joint, end in ends
        if abs(np.linalg.norm(q[end - 4 : end]) - 1.0) > NORMALIZATION_TOLERANCE
    ]
    raise ModelError(
        f"configuration must hold unit quaternions (x y z w), but {', '.join(norms) or 'it'}"
        "; normalise it with pinocchio.normalize(model, q)"
    )


def check_initial_state(model: pin.Model, q: np.ndarray, v: np.ndarray) -> None:
    """Raise unless ``(q, ν)`` has the model's shapes, is finite and has unit quaternions."""
    if q.shape != (model.nq,):
        raise ShapeError(
            f"configuration must have shape ({model.nq},), got {q.shape}; pass q in "
            "Pinocchio's order (free-flyer position, quaternion x y z w, joints)"
        )
    if v.shape != (model.nv,):
        raise ShapeError(f"velocity must have shape ({model.nv},), got {v.shape}")
    for name, values in (("configuration", q), ("velocity", v)):
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise ShapeError(
                f"{name} must be finite, got {values[bad[0]]} at index {int(bad[0])}; "
                "remove NaN or inf"
            )
    check_unit_quaternions(model, q)
