r"""Convex polygons of the plane: hull, membership, signed distance, area.

A polygon is an array of shape ``(k, 2)`` [m] of its vertices in counter-clockwise
order, without repeated or collinear vertices, as :func:`convex_hull` returns it.
Two degenerate polygons are legal and have no interior: a point (``k = 1``, e.g. the
support "polygon" of a single contact point) and a segment (``k = 2``, two contact
points or a line contact). For them :func:`signed_distance` is minus the distance
to the point or segment (zero on it), :func:`contains` is true on the set within
the tolerance, and :func:`area` is zero.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Final

import numpy as np

from poise.errors import GeometryError, ShapeError

__all__ = [
    "COLLINEAR_TOLERANCE",
    "DISTANCE_TOLERANCE",
    "HULL_TOLERANCE",
    "area",
    "contains",
    "convex_hull",
    "signed_distance",
    "signed_distances",
]

COLLINEAR_TOLERANCE: Final[float] = 1e-12  # [-] relative to the squared extent of the points
r"""A given polygon's turn (cross product of consecutive edges) below
``-COLLINEAR_TOLERANCE`` × (extent)² is clockwise: the polygon is not convex. The
extent is the largest coordinate range."""

HULL_TOLERANCE: Final[float] = 1e-9  # [-] relative to the extent of the points
r""":func:`convex_hull` drops a vertex standing at most ``HULL_TOLERANCE`` × extent [m]
off the segment joining its neighbours (and the vertices dropped beside it): nearly
collinear and nearly repeated points. Every input point is within this distance of
the hull."""

DISTANCE_TOLERANCE: Final[float] = 1e-12  # [m] default margin of :func:`contains`
"""A point at most this far outside the polygon counts as inside."""


_SMALL_POLYGON: Final[int] = 32  # vertices; below, one point is measured in pure Python


def _as_points(points: object, name: str) -> np.ndarray:
    try:
        array = np.array(points, dtype=float)
    except (TypeError, ValueError) as error:
        raise ShapeError(f"{name} must be a real array of shape (n, 2); {error}") from None
    if array.ndim != 2 or array.shape[1] != 2 or array.shape[0] == 0:
        raise ShapeError(
            f"{name} must have shape (n, 2) with n >= 1, got {array.shape}; "
            "give one (x, y) row per point"
        )
    if not np.all(np.isfinite(array)):
        raise GeometryError(f"{name} must be finite, got nan or inf entries; remove them")
    return array


def _as_point(point: object) -> np.ndarray:
    array = np.asarray(point, dtype=float)
    if array.shape != (2,):
        raise ShapeError(f"point must have shape (2,), got {array.shape}; give (x, y)")
    return array


def _chain(points: list[list[float]], order: Iterable[int]) -> list[int]:
    """One monotone chain (Andrew 1979): indices of the left-turning subsequence.

    The turn is the plain floating-point cross product and a point is popped unless
    it turns strictly left. The differences of nearby points are exact (Sterbenz), so
    a misjudged turn misplaces a point by round-off of the coordinates, never by a
    tolerance: no tolerance enters here (see :func:`_drop_flat_vertices`).
    """
    chain: list[int] = []
    for index in order:
        x, y = points[index]
        while len(chain) >= 2:
            first_x, first_y = points[chain[-2]]
            second_x, second_y = points[chain[-1]]
            cross = (second_x - first_x) * (y - first_y) - (second_y - first_y) * (x - first_x)
            if cross > 0.0:
                break
            chain.pop()
        chain.append(index)
    return chain


def _segment_distance(points: list[list[float]], point: int, start: int, end: int) -> float:
    """Distance [m] from ``points[point]`` to the segment ``points[start]``–``points[end]``."""
    x, y = points[point]
    start_x, start_y = points[start]
    end_x, end_y = points[end]
    edge_x, edge_y = end_x - start_x, end_y - start_y
    offset_x, offset_y = x - start_x, y - start_y
    length = edge_x * edge_x + edge_y * edge_y
    if length > 0.0:
        fraction = (offset_x * edge_x + offset_y * edge_y) / length
        fraction = min(1.0, max(0.0, fraction))
        offset_x -= fraction * edge_x
        offset_y -= fraction * edge_y
    return math.hypot(offset_x, offset_y)


def _drop_flat_vertices(points: list[list[float]], hull: list[int], tolerance: float) -> list[int]:
    """Remove hull vertices that stand less than ``tolerance`` [m] off their neighbours' segment.

    ``hull`` is the exact hull (indices, counter-clockwise). The vertex of smallest
    deviation goes first while that deviation is at most ``tolerance``; a vertex's
    deviation is the largest distance from it **and from every vertex already removed
    between its neighbours** to the segment joining them. So the removed vertices
    never drift out by more than ``tolerance`` in total, and the distance is to the
    segment, not its line: a vertex beyond its neighbours (the far end of a sliver) is
    never "collinear". Removing vertices of a convex polygon keeps it convex.
    """
    count = len(hull)
    if count <= 2:
        return hull
    previous = [(position - 1) % count for position in range(count)]
    following = [(position + 1) % count for position in range(count)]
    kept = [True] * count

    def deviation(position: int) -> float:
        start, end = previous[position], following[position]
        worst = 0.0
        between = (start + 1) % count
        while between != end:
            # every exact-hull vertex between the neighbours: kept ones and removed ones
            worst = max(worst, _segment_distance(points, hull[between], hull[start], hull[end]))
            between = (between + 1) % count
        return worst

    deviations = [
        _segment_distance(
            points, hull[position], hull[previous[position]], hull[following[position]]
        )
        for position in range(count)
    ]  # nothing removed yet: each vertex's own distance to its neighbours' segment
    if min(deviations) > tolerance:
        return hull
    remaining = count
    while remaining > 2:
        position = min((p for p in range(count) if kept[p]), key=lambda p: (deviations[p], p))
        if deviations[position] > tolerance:
            break
        kept[position] = False
        remaining -= 1
        start, end = previous[position], following[position]
        following[start], previous[end] = end, start
        deviations[start] = deviation(start)
        deviations[end] = deviation(end)
    return [hull[position] for position in range(count) if kept[position]]


def convex_hull(points: np.ndarray) -> np.ndarray:
    r"""Convex hull of ``points`` (n, 2): vertices (k, 2), counter-clockwise.

    Every vertex is one of the input rows, bit for bit. The exact hull (monotone
    chain, strict left turns in floating point) is simplified: repeated points, points
    on an edge and vertices standing less than ``HULL_TOLERANCE`` × extent off the
    segment joining their neighbours are not vertices, the extent being the largest
    coordinate range. Hence every input point is inside the returned polygon or at
    most ``HULL_TOLERANCE`` × extent (plus round-off) outside it, whatever the
    conditioning: nearly collinear corners of coplanar feet with 10⁻¹² of noise give
    the same four corners as without. The first vertex is the leftmost of the lowest
    (within the tolerance).
    ``k = 1`` when all points coincide, ``k = 2`` when they are collinear within the
    tolerance (the segment's two ends), ``k >= 3`` otherwise.
    """
    array = _as_points(points, "points")
    coordinates = array.tolist()
    if len(coordinates) <= _SMALL_POLYGON:
        # plain Python below NumPy's per-call cost: the same extent and the same order
        # (by x, then y, then index)
        xs = [x for x, _ in coordinates]
        ys = [y for _, y in coordinates]
        extent = max(max(xs) - min(xs), max(ys) - min(ys))
        ordered = sorted(range(len(coordinates)), key=coordinates.__getitem__)
    else:
        extent = float(np.max(array.max(axis=0) - array.min(axis=0)))
        ordered = np.lexsort((array[:, 1], array[:, 0])).tolist()
    if extent == 0.0:
        return array[:1].copy()
    lower = _chain(coordinates, ordered)
    upper = _chain(coordinates, reversed(ordered))
    hull = _drop_flat_vertices(coordinates, lower[:-1] + upper[:-1], HULL_TOLERANCE * extent)
    # lowest within the tolerance, then leftmost: the same start under noise
    bottom = min(coordinates[index][1] for index in hull) + HULL_TOLERANCE * extent
    lowest = min(
        (position for position, index in enumerate(hull) if coordinates[index][1] <= bottom),
        key=lambda position: coordinates[hull[position]][0],
    )
    return array[hull[lowest:] + hull[:lowest]]


def _check_polygon(polygon: object) -> np.ndarray:
    array = _as_points(polygon, "polygon")
    if array.shape[0] >= 3:
        edges = np.roll(array, -1, axis=0) - array
        turns = (
            edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1]
            - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
        )
        extent = float(np.max(np.ptp(array, axis=0)))
        if np.any(turns < -COLLINEAR_TOLERANCE * extent * extent):
            raise GeometryError(
                f"polygon must be convex and counter-clockwise, got {array.shape[0]} vertices "
                "with a clockwise turn; pass convex_hull(points)"
            )
    return array


def area(polygon: np.ndarray) -> float:
    """Area [m²] of a convex counter-clockwise polygon (0 for a point or a segment)."""
    array = _check_polygon(polygon)
    if array.shape[0] < 3:
        return 0.0
    # shoelace about the first vertex: no cancellation for a polygon far from the origin
    x, y = (array[1:] - array[0]).T
    return float(0.5 * (x[:-1] @ y[1:] - y[:-1] @ x[1:]))


def _signed_distances(array: np.ndarray, points: np.ndarray) -> np.ndarray:
    starts = array
    edges = np.roll(array, -1, axis=0) - array  # (k, 2)
    lengths = np.einsum("ij,ij->i", edges, edges)
    offsets = points[:, None, :] - starts[None, :, :]  # (n, k, 2)
    safe = np.where(lengths > 0.0, lengths, 1.0)
    fractions = np.clip(np.einsum("nkj,kj->nk", offsets, edges) / safe, 0.0, 1.0)
    nearest = offsets - fractions[:, :, None] * edges[None, :, :]
    distances = np.sqrt(np.einsum("nkj,nkj->nk", nearest, nearest)).min(axis=1)
    if array.shape[0] < 3:
        return -distances
    cross = edges[None, :, 0] * offsets[:, :, 1] - edges[None, :, 1] * offsets[:, :, 0]
    inside = np.all(cross >= 0.0, axis=1)
    return np.where(inside, distances, -distances)


def _signed_distance_small(vertices: list[list[float]], x: float, y: float) -> float:
    """Pure-Python signed distance for a small polygon (faster than NumPy below ~30 vertices)."""
    count = len(vertices)
    best = math.inf
    inside = count >= 3
    convex = True
    lowest_turn = 0.0
    previous_x, previous_y = vertices[-1]
    before_x, before_y = vertices[-2] if count >= 2 else vertices[-1]
    last_ex, last_ey = previous_x - before_x, previous_y - before_y
    for ax, ay in vertices:
        ex, ey = ax - previous_x, ay - previous_y  # edge from the previous vertex to this one
        wx, wy = x - previous_x, y - previous_y
        length = ex * ex + ey * ey
        if length > 0.0:
            fraction = (wx * ex + wy * ey) / length
            fraction = 0.0 if fraction < 0.0 else (1.0 if fraction > 1.0 else fraction)
            wx -= fraction * ex
            wy -= fraction * ey
        squared = wx * wx + wy * wy
        if squared < best:
            best = squared
        if inside and ex * (y - previous_y) - ey * (x - previous_x) < 0.0:
            inside = False
        turn = last_ex * ey - last_ey * ex
        if turn < lowest_turn:
            lowest_turn = turn
        last_ex, last_ey = ex, ey
        previous_x, previous_y = ax, ay
    if count >= 3 and lowest_turn < 0.0:
        xs = [vertex[0] for vertex in vertices]
        ys = [vertex[1] for vertex in vertices]
        extent = max(max(xs) - min(xs), max(ys) - min(ys))
        convex = lowest_turn >= -COLLINEAR_TOLERANCE * extent * extent
    if not convex:
        raise GeometryError(
            f"polygon must be convex and counter-clockwise, got {count} vertices "
            "with a clockwise turn; pass convex_hull(points)"
        )
    distance = math.sqrt(best)
    return distance if inside else -distance


def signed_distance(polygon: np.ndarray, point: np.ndarray) -> float:
    r"""Signed Euclidean distance [m] from ``point`` (2,) to the polygon's boundary.

    Positive inside, negative outside, zero on the boundary: the exact distance to
    the nearest edge on both sides. For a point or a segment (no interior) it is
    :math:`-\operatorname{dist}(\text{point}, \text{polygon}) \le 0`.
    """
    target = _as_point(point)
    array = np.asarray(polygon, dtype=float)
    if array.ndim == 2 and array.shape[1] == 2 and 0 < array.shape[0] <= _SMALL_POLYGON:
        if not (np.isfinite(array).all() and np.isfinite(target).all()):
            raise GeometryError("polygon and point must be finite, got nan or inf entries")
        return _signed_distance_small(array.tolist(), float(target[0]), float(target[1]))
    checked = _check_polygon(array)
    return float(_signed_distances(checked, target[None, :])[0])


def signed_distances(polygon: np.ndarray, points: np.ndarray) -> np.ndarray:
    """:func:`signed_distance` of each row of ``points`` (n, 2): array of shape (n,) [m]."""
    return _signed_distances(_check_polygon(polygon), _as_points(points, "points"))


def contains(polygon: np.ndarray, point: np.ndarray, tolerance: float = DISTANCE_TOLERANCE) -> bool:
    """True when ``point`` (2,) is in the polygon or at most ``tolerance`` [m] outside it."""
    return signed_distance(polygon, point) >= -tolerance
