"""Checks of a state given to the simulation layer, run once at entry (never per step).

A configuration ``q`` must hold unit quaternions (the free flyer's ``(x, y, z, w)``
at ``q[3:7]``, and any spherical joint's): Pinocchio turns a quaternion of norm
``s`` into a rotation scaled by ``s²``, so the kinematics would be silently wrong.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from poise.errors import ShapeError
from poise.model.configuration import check_unit_quaternions

__all__ = ["check_initial_state", "check_unit_quaternions"]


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
