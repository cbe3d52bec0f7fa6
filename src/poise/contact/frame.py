r"""Contact frames and the transport of wrenches between points.

A contact frame :math:`\{c\}` has its origin at the contact point and its z axis
along the contact normal, pointing from the environment into the body (the
direction of the pressure force, ``conventions.py``); its x axis is the tangent
(for a rectangle: along ``half_length``), its y axis completes a right-handed
frame. Rotation matrices ``R_PC`` map contact-frame coordinates to the parent
frame (the world, or a body frame for an attached contact).

Wrenches are :math:`w = (f, \tau)`, force first [N, N·m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from poise.contact._validation import as_vector
from poise.errors import ContactError, ShapeError

__all__ = [
    "DIRECTION_TOLERANCE",
    "ContactFrame",
    "check_rotation",
    "compute_skew",
    "compute_wrench_rotation",
    "compute_wrench_transport",
]

DIRECTION_TOLERANCE: Final[float] = 1e-9  # [m or unitless], least norm of a direction
"""A normal or tangent shorter than this is treated as zero."""

ORTHONORMALITY_TOLERANCE: Final[float] = 1e-9  # [unitless]
"""Largest deviation of ``RᵀR`` from the identity accepted for a rotation."""


def compute_skew(vector: np.ndarray) -> np.ndarray:
    r"""Return :math:`[a]_\times`, the 3×3 matrix with :math:`[a]_\times b = a \times b`."""
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def compute_wrench_transport(from_point: Any, to_point: Any) -> np.ndarray:
    r"""Return the 6×6 matrix moving a wrench from one point to another, axes unchanged.

    .. math::

        \begin{bmatrix} f \\ \tau_b \end{bmatrix}
        = \begin{bmatrix} I & 0 \\ [a - b]_\times & I \end{bmatrix}
          \begin{bmatrix} f \\ \tau_a \end{bmatrix},
        \qquad \tau_b = \tau_a + (a - b) \times f,

    with :math:`a` = ``from_point`` and :math:`b` = ``to_point`` [m], both in the
    same axes as the wrench.
    """
    offset = as_vector("from_point", from_point) - as_vector("to_point", to_point)
    transport = np.eye(6)
    transport[3:, :3] = compute_skew(offset)
    return transport


def compute_wrench_rotation(rotation: np.ndarray) -> np.ndarray:
    r"""Return :math:`\operatorname{diag}(R, R)`, re-expressing a wrench in rotated axes."""
    block = np.zeros((6, 6))
    block[:3, :3] = rotation
    block[3:, 3:] = rotation
    return block


_IDENTITY: Final[np.ndarray] = np.eye(3)
_IDENTITY.setflags(write=False)


def _determinant(matrix: np.ndarray) -> float:
    """Determinant of a 3×3 matrix (cofactor expansion along the first row), plain floats."""
    (a, b, c), (d, e, f), (g, h, i) = matrix.tolist()
    return float(a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g))


def check_rotation(rotation: Any) -> np.ndarray:
    """Return ``rotation`` as a proper 3×3 rotation matrix or raise :class:`ContactError`."""
    matrix = np.array(rotation, dtype=float)
    if matrix.shape != (3, 3):
        raise ShapeError(f"rotation must have shape (3, 3), got {matrix.shape}")
    error = float(np.abs(matrix.T @ matrix - _IDENTITY).max())
    if not math.isfinite(error) or error > ORTHONORMALITY_TOLERANCE or _determinant(matrix) < 0:
        raise ContactError(
            "rotation must be a proper rotation matrix (RᵀR = I, det R = +1), got deviation "
            f"{error:.3g} and det {_determinant(matrix):.3g}; orthonormalize it first"
        )
    return matrix


@dataclass(frozen=True, eq=False)
class ContactFrame:
    r"""Placement of a contact frame :math:`\{c\}` in its parent frame :math:`\{p\}`.

    ``position`` is :math:`p_{PC}` [m]; ``rotation`` is :math:`R_{PC}` whose columns
    are the tangent (x), the bitangent (y) and the normal (z), in parent axes.
    Both are read-only arrays.
    """

    position: np.ndarray
    rotation: np.ndarray

    def __post_init__(self) -> None:
        position = as_vector("position", self.position)
        rotation = check_rotation(self.rotation)
        position.setflags(write=False)
        rotation.setflags(write=False)
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "rotation", rotation)

    @classmethod
    def from_normal(cls, position: Any, normal: Any, tangent: Any = None) -> ContactFrame:
        """Build the frame at ``position`` with z along ``normal`` and x along ``tangent``.

        ``normal`` need not be unit; ``tangent`` is projected on the contact plane; when
        it is ``None`` a tangent is chosen deterministically (the world axis least
        aligned with the normal, made orthogonal to it).
        """
        normal_vector = as_vector("normal", normal)
        # 3-vectors in plain floats: NumPy's per-call cost exceeds the arithmetic here
        nx, ny, nz = normal_vector.tolist()
        length = math.sqrt(nx * nx + ny * ny + nz * nz)
        if length < DIRECTION_TOLERANCE:
            raise ContactError(
                f"normal must be a non-zero vector, got {normal_vector.tolist()} "
                f"(norm {length:.3g}); give the contact normal pointing into the body"
            )
        zx, zy, zz = nx / length, ny / length, nz / length
        if tangent is None:
            # the world axis least aligned with the normal (the first one on ties)
            least = min(range(3), key=(abs(zx), abs(zy), abs(zz)).__getitem__)
            sx, sy, sz = (1.0 if axis == least else 0.0 for axis in range(3))
        else:
            sx, sy, sz = as_vector("tangent", tangent).tolist()
        along = sx * zx + sy * zy + sz * zz
        tx, ty, tz = sx - along * zx, sy - along * zy, sz - along * zz
        x_length = math.sqrt(tx * tx + ty * ty + tz * tz)
        if x_length < DIRECTION_TOLERANCE * max(1.0, math.sqrt(sx * sx + sy * sy + sz * sz)):
            raise ContactError(
                f"tangent must not be parallel to the normal, got tangent {[sx, sy, sz]} "
                f"and normal {normal_vector.tolist()}; give a direction in the contact plane"
            )
        tx, ty, tz = tx / x_length, ty / x_length, tz / x_length
        # y = z × x
        rotation = np.array(
            [
                [tx, zy * tz - zz * ty, zx],
                [ty, zz * tx - zx * tz, zy],
                [tz, zx * ty - zy * tx, zz],
            ]
        )
        return cls(position, rotation)

    @property
    def normal(self) -> np.ndarray:
        """Unit normal (z axis) in parent axes (a copy)."""
        return self.rotation[:, 2].copy()

    @property
    def tangent(self) -> np.ndarray:
        """Unit tangent (x axis) in parent axes (a copy)."""
        return self.rotation[:, 0].copy()

    @property
    def bitangent(self) -> np.ndarray:
        """Unit bitangent (y axis) in parent axes (a copy)."""
        return self.rotation[:, 1].copy()

    def compute_points(self, local_points: np.ndarray) -> np.ndarray:
        """Return points given in contact-frame coordinates (k, 3) in the parent frame."""
        return np.asarray(local_points) @ self.rotation.T + self.position

    def moved(self, rotation: Any, translation: Any) -> ContactFrame:
        r"""Return this frame after the rigid motion :math:`x \mapsto R x + t` of its parent."""
        rotation_matrix = check_rotation(rotation)
        offset = as_vector("translation", translation)
        return ContactFrame(
            rotation_matrix @ self.position + offset, rotation_matrix @ self.rotation
        )
