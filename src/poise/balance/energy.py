r"""Energy stability margin of a support polygon, normalised by weight (Messuri & Klein 1985).

The chapter (§3.5) points to energy-based refinements of the CoM margin, which
ignores the CoM height. The energy stability margin is the least potential energy
that must be given to the body to tip it over an edge of its support polygon:
rotating the rigidified body about the edge axis :math:`a \to b` raises its CoM
:math:`c` on a circle of radius :math:`R` around the axis, up to the highest point
of that circle. With :math:`e = (b - a)/\lVert b - a\rVert` and
:math:`r = (c - a) - ((c - a)\cdot e)\, e` the CoM's offset from the axis
(world frame, m),

.. math::

    \Delta h_i = a_z + ((c - a)\cdot e)\, e_z + \lVert r \rVert \sqrt{1 - e_z^2} - c_z,
    \qquad
    S_E = \min_i \Delta h_i = \min_i \frac{\Delta E_i}{m g}\ \ [\mathrm{m}].

For a horizontal edge at height :math:`a_z` this is
:math:`\sqrt{d_i^2 + h^2} - h`, with :math:`d_i` the horizontal distance of the
CoM to the edge and :math:`h` its height above it. The sign follows
``poise.conventions``: an edge the CoM projection is already beyond counts
:math:`-\Delta h_i`, so the margin is negative outside the polygon and crosses
zero exactly on its boundary.
"""

from __future__ import annotations

from typing import Final

import numpy as np

from poise.errors import GeometryError, ShapeError
from poise.geometry.polygon import COLLINEAR_TOLERANCE

__all__ = ["MINIMUM_EDGE_LENGTH", "compute_edge_energy_margins", "compute_energy_margin"]

MINIMUM_EDGE_LENGTH: Final[float] = 1e-9  # [m], shorter polygon edges are skipped


def _check_inputs(vertices: object, com: object) -> tuple[np.ndarray, np.ndarray]:
    polygon = np.asarray(vertices, dtype=float)
    if polygon.ndim != 2 or polygon.shape[1] != 3 or polygon.shape[0] < 2:
        raise ShapeError(
            f"vertices must have shape (k, 3) with k >= 2, got {polygon.shape}; "
            "give the support polygon's vertices in 3-D, counter-clockwise seen from above"
        )
    centre = np.asarray(com, dtype=float)
    if centre.shape != (3,):
        raise ShapeError(f"com must have shape (3,), got {centre.shape}")
    if not (np.all(np.isfinite(polygon)) and np.all(np.isfinite(centre))):
        raise ShapeError("vertices and com must be finite")
    if polygon.shape[0] >= 3:
        # the sign of each edge's term is its side seen from above: the (x, y) polygon must
        # be convex and counter-clockwise, or a CoM inside would get a negative margin
        edges = np.roll(polygon[:, :2], -1, axis=0) - polygon[:, :2]
        following = np.roll(edges, -1, axis=0)
        turns = edges[:, 0] * following[:, 1] - edges[:, 1] * following[:, 0]
        extent = float(np.max(np.ptp(polygon[:, :2], axis=0)))
        if np.any(turns < -COLLINEAR_TOLERANCE * extent * extent):
            raise GeometryError(
                f"vertices must be convex and counter-clockwise seen from above (world z up), "
                f"got {polygon.shape[0]} vertices with a clockwise turn; order them as "
                "convex_hull(vertices[:, :2]) does (the support polygon's order)"
            )
    return polygon, centre


def compute_edge_energy_margins(vertices: object, com: object) -> np.ndarray:
    r"""Return the signed :math:`\pm\Delta h_i` [m] of every edge ``vertices[i] → vertices[i+1]``.

    ``vertices`` (k, 3) [m]: the support polygon, convex and counter-clockwise seen from
    above (world z up; a clockwise or non-convex order raises
    :class:`~poise.errors.GeometryError`); ``com`` (3,) [m]. An edge whose outer side
    holds the CoM projection gets a negative value.
    """
    polygon, centre = _check_inputs(vertices, com)
    margins = []
    count = polygon.shape[0]
    for index in range(count):
        start = polygon[index]
        end = polygon[(index + 1) % count]
        axis = end - start
        length = float(np.linalg.norm(axis))
        if length < MINIMUM_EDGE_LENGTH:
            continue
        unit = axis / length
        offset = centre - start
        along = float(offset @ unit)
        radial = offset - along * unit
        # Vertical direction minus its part along the axis: |z_perp| = sqrt(1 - e_z²).
        vertical = np.array([0.0, 0.0, 1.0]) - unit[2] * unit
        reach = float(np.linalg.norm(radial)) * float(np.linalg.norm(vertical))
        height = float(radial[2])  # CoM height above the axis, r · z_perp = r_z
        if height > 0.0:
            # rise = R k - r_z = |r × z_perp|² / (R k + r_z): no cancellation near the edge
            rise = float(np.sum(np.cross(radial, vertical) ** 2)) / (reach + height)
        else:
            rise = reach - height
        # left of the edge (seen from above) is inside for a counter-clockwise polygon
        side = axis[0] * offset[1] - axis[1] * offset[0]
        margins.append(rise if side >= 0.0 else -rise)
    if not margins:
        raise GeometryError(
            f"vertices must span at least one edge longer than {MINIMUM_EDGE_LENGTH} m, "
            f"got {polygon.tolist()}"
        )
    return np.asarray(margins)


def compute_energy_margin(vertices: object, com: object) -> float:
    r"""Return the energy stability margin :math:`S_E = \min_i \pm\Delta h_i` [m] (see module)."""
    return float(np.min(compute_edge_energy_margins(vertices, com)))
