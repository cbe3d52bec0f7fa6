r"""The solids a 3-D scene draws for each segment, drawn shapes included.

A mannequin built by :func:`poise.model.build_mannequin` carries collision solids
sized from its segment lengths (:mod:`poise.model.shapes`), and the scene draws
those. A model loaded from URDF or MJCF has none (its meshes are not read), so a
segment without solids is drawn, for the eye only, as

* a capsule from its frame's origin to each child joint's origin, of radius
  :math:`r = \sqrt{m / (\rho \pi L)}` (a cylinder of the segment's mass :math:`m`
  and the chain's length :math:`L` at the density of water :math:`\rho`), within
  [:data:`SMALLEST_RADIUS`, :data:`LARGEST_RADIUS`];
* a sphere at its CoM, of the radius of a ball of its mass at that density, for a
  segment with no child joint away from its origin (a hand, a foot, a head).

These shapes never reach a physics engine: they stay in the report.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np

from poise.model.mannequin import Mannequin, Segment
from poise.model.shapes import CollisionShape

__all__ = [
    "DRAWING_DENSITY",
    "LARGEST_RADIUS",
    "SMALLEST_RADIUS",
    "compute_drawn_shapes",
]

DRAWING_DENSITY: Final[float] = 1000.0  # [kg/m³] water, near the body's 1050
SMALLEST_RADIUS: Final[float] = 0.01  # [m]
LARGEST_RADIUS: Final[float] = 0.15  # [m]
_SHORTEST_LINK: Final[float] = 1e-3  # [m] child joints closer than this get no capsule


def _clamped(radius: float) -> float:
    return min(max(radius, SMALLEST_RADIUS), LARGEST_RADIUS)


def _drawn(mannequin: Mannequin, segment: Segment) -> tuple[CollisionShape, ...]:
    """Capsules to the child joints, or a ball at the CoM (module docstring)."""
    model = mannequin.model
    joint_id = model.getJointId(segment.joint)
    frame_placement = model.frames[mannequin.frame_id(segment.frame)].placement
    ends = [
        np.asarray(frame_placement.actInv(model.jointPlacements[child]).translation)
        for child in range(joint_id + 1, model.njoints)
        if model.parents[child] == joint_id
    ]
    ends = [end for end in ends if float(np.linalg.norm(end)) > _SHORTEST_LINK]
    if not ends:
        radius = (3.0 * segment.mass / (4.0 * math.pi * DRAWING_DENSITY)) ** (1.0 / 3.0)
        return (CollisionShape.sphere(_clamped(radius), segment.com),)
    length = sum(float(np.linalg.norm(end)) for end in ends)
    radius = _clamped(math.sqrt(segment.mass / (DRAWING_DENSITY * math.pi * length)))
    return tuple(CollisionShape.capsule_between(np.zeros(3), end, radius) for end in ends)


def compute_drawn_shapes(mannequin: Mannequin) -> tuple[tuple[CollisionShape, ...], ...]:
    """Return, per segment of ``mannequin``, the solids the scene draws (module docstring)."""
    return tuple(
        segment.collision if segment.collision else _drawn(mannequin, segment)
        for segment in mannequin.segments
    )
