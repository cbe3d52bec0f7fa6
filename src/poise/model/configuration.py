"""The check of a configuration ``q`` that every layer runs on what it is given.

Pinocchio reads a quaternion of norm ``s`` as a rotation scaled by ``s²`` (and a
zero quaternion as NaN): a configuration whose free-flyer ``(x, y, z, w)`` at
``q[3:7]``, or a spherical joint's quaternion, is not unit gives wrong positions
without any error. Such a ``q`` is refused, at the entry of a computation.
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.errors import ModelError, ShapeError

__all__ = ["QUATERNION_NORM_TOLERANCE", "as_configuration", "check_unit_quaternions"]

QUATERNION_NORM_TOLERANCE: Final[float] = 1e-6  # [-], |‖quaternion‖ − 1| accepted in q


def check_unit_quaternions(model: pin.Model, q: np.ndarray, name: str = "configuration") -> None:
    """Raise :class:`ModelError` unless every quaternion of ``q`` (nq,) has norm 1.

    The message names each quaternion's slice of ``q``, its joint and its norm.
    """
    if pin.isNormalized(model, q, QUATERNION_NORM_TOLERANCE):
        return
    norms = [
        f"{name}[{end - 4}:{end}] (joint {model.names[joint.id]!r}) has norm "
        f"{np.linalg.norm(q[end - 4 : end]):.6g}"
        for joint in model.joints
        if joint.nq == joint.nv + 1  # a quaternion last: free flyer (7, 6), spherical (4, 3)
        for end in [joint.idx_q + joint.nq]
        if abs(np.linalg.norm(q[end - 4 : end]) - 1.0) > QUATERNION_NORM_TOLERANCE
    ]
    raise ModelError(
        f"{name} must hold unit quaternions (x y z w), but {', '.join(norms) or 'it does not'}"
        "; normalise it with pinocchio.normalize(model, q)"
    )


def as_configuration(model: pin.Model, value: Any, name: str = "configuration") -> np.ndarray:
    """Return ``value`` as a finite ``(nq,)`` configuration of ``model`` with unit quaternions.

    Raises:
        ShapeError: not numbers, a wrong shape, or NaN or inf (its index named).
        ModelError: a quaternion whose norm is not 1 (the message gives it, and the fix).
    """
    try:
        q = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ShapeError(f"{name} must be {model.nq} numbers, got {value!r}") from None
    if q.shape != (model.nq,):
        raise ShapeError(
            f"{name} must have shape ({model.nq},), got {q.shape}; pass q in Pinocchio's order "
            "(free-flyer position, quaternion x y z w, joints)"
        )
    bad = np.flatnonzero(~np.isfinite(q))
    if bad.size:
        raise ShapeError(
            f"{name} must be finite, got {q[bad[0]]} at index {int(bad[0])}; remove NaN or inf"
        )
    check_unit_quaternions(model, q, name)
    return q
