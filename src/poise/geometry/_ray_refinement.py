r"""Refinement loop shared by the ray-shooting projections onto a plane (Bretl & Lall 2008).

:func:`poise.geometry.projection.project_polytope` (one LP per shot) and
:func:`poise.geometry.conic_projection.project_conic_set` (one SOCP per shot) differ
only in how a shot is solved, in their tolerances and in when they stop. A
:class:`_RayRefinement` holds what they share: the shots in counter-clockwise order,
the gap triangle beyond each edge of the inner polygon :math:`I` (zero for an edge
proven flat), the area and the extent of :math:`I`. It shoots the three fixed start
directions, then repeatedly the outward normal of the edge with the largest gap (the
first one on ties): a shot landing no farther than the edge tolerance × (extent of
:math:`I`) beyond its edge closes the edge and keeps its supporting line; any other
shot becomes a vertex of :math:`I`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Final, Generic, TypeVar

import numpy as np

from poise.errors import GeometryError

_SMALLEST_EXTENT: Final[float] = 1e-300  # [unit of y] keeps relative tests defined for a point
_ROUND_OFF: Final[float] = 1e-12  # [-] relative round-off of the 2-D line intersections
_FAR_APEX: Final[float] = 1e6  # [-] apex height / base when the lines meet at or beyond π
_START_ANGLES: Final[tuple[float, ...]] = (0.5 * np.pi, 7.0 * np.pi / 6.0, 11.0 * np.pi / 6.0)

_Answer = TypeVar("_Answer")  # what a shot returns instead of a point: an empty or unbounded set


class _Shot:
    """A shot: its unit direction :math:`c`, the support :math:`h(c)` and the point found.

    The coordinates are kept as plain floats, the refinement's 2-D arithmetic being far
    cheaper on them than on NumPy arrays; ``direction`` and ``point`` give arrays (2,).
    """

    __slots__ = ("closed", "direction_x", "direction_y", "support", "x", "y")

    def __init__(
        self,
        direction: np.ndarray | tuple[float, float],
        support: float,
        point: np.ndarray | tuple[float, float],
        closed: bool = False,
    ) -> None:
        direction_x, direction_y = (
            direction.tolist() if isinstance(direction, np.ndarray) else direction
        )
        x, y = point.tolist() if isinstance(point, np.ndarray) else point
        self.direction_x: float = direction_x
        self.direction_y: float = direction_y
        self.support = float(support)
        self.x: float = x
        self.y: float = y
        self.closed = closed  # the edge from this shot's point to the next one's is exact

    @property
    def direction(self) -> np.ndarray:
        """The unit direction (2,) (a new array)."""
        return np.array([self.direction_x, self.direction_y])

    @property
    def point(self) -> np.ndarray:
        """The point found (2,) (a new array)."""
        return np.array([self.x, self.y])


def _apex_coordinates(first: _Shot, second: _Shot) -> tuple[float, float, float]:
    """:func:`_apex` as plain floats: the apex's x, y and its height above the edge."""
    ax, ay = first.x, first.y
    ex, ey = second.x - ax, second.y - ay
    length = math.hypot(ex, ey)
    nx, ny = ey / length, -ex / length
    px, py = first.direction_x, first.direction_y
    qx, qy = second.direction_x, second.direction_y
    sine = px * qy - py * qx
    angle = math.atan2(sine, px * qx + py * qy) % (2.0 * math.pi)
    mx, my = ax + 0.5 * ex, ay + 0.5 * ey
    if angle >= math.pi - _ROUND_OFF:
        height = length * _FAR_APEX
        return mx + nx * height, my + ny * height, height
    limit = 0.5 * length * math.tan(0.5 * angle)
    if abs(sine) > _ROUND_OFF:
        hp, hq = first.support, second.support
        x = (hp * qy - py * hq) / sine  # Cramer's rule on [p; q] y = [h_p; h_q]
        y = (px * hq - hp * qx) / sine
        height = nx * (x - ax) + ny * (y - ay)
        if -_ROUND_OFF * length <= height <= limit * (1.0 + _ROUND_OFF) + _ROUND_OFF * length:
            return x, y, height
    return mx + nx * limit, my + ny * limit, limit


def _apex(first: _Shot, second: _Shot) -> tuple[np.ndarray, float]:
    r"""Apex :math:`o_{pq}` of the gap triangle beyond the edge from ``first`` to ``second``,
    and its height above the edge.

    It is the intersection of the two supporting lines. With base length :math:`L`
    and angle :math:`\theta` between the two directions, the true apex is at most
    :math:`\tfrac{L}{2}\tan\tfrac{\theta}{2}` beyond the edge; an intersection
    outside that band (nearly parallel lines, LP round-off) is replaced by the
    farthest admissible apex, which keeps the outer polygon an outer bound.
    """
    x, y, height = _apex_coordinates(first, second)
    return np.array([x, y]), height


def _triangle_area(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    """Area of the triangle of vertices (ax, ay), (bx, by), (cx, cy)."""
    return 0.5 * abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


class _RayRefinement(Generic[_Answer]):
    """Shots, gaps, inner area and extent of one projection, refined edge by edge.

    Args:
        shoot: the shot in a unit direction (2,): a :class:`_Shot` on the boundary, or
            the answer to return at once (an empty or unbounded set).
        edge_tolerance: relative to the extent of :math:`I`; a shot landing no farther
            beyond its edge proves the edge flat [-].
        maximum_shots: shot cap; refining beyond it raises GeometryError.
        shot_name: the plural of one shot's program in that error, ``"LPs"``.
        shots_taken: number of shots solved so far.
    """

    def __init__(
        self,
        shoot: Callable[[np.ndarray], _Shot | _Answer],
        *,
        edge_tolerance: float,
        maximum_shots: int,
        shot_name: str,
        shots_taken: Callable[[], int],
    ) -> None:
        self._shoot = shoot
        self._edge_tolerance = edge_tolerance
        self._maximum_shots = maximum_shots
        self._shot_name = shot_name
        self._shots_taken = shots_taken
        self.shots: list[_Shot] = []
        self.gaps: list[float] = []  # [unit of y, squared] gap triangle beyond each edge
        self.inner_area = 0.0  # [unit of y, squared]
        self.extent = _SMALLEST_EXTENT  # [unit of y]
        self._low = (0.0, 0.0)  # [unit of y] lowest x and y of the inner polygon's vertices
        self._high = (0.0, 0.0)  # [unit of y] highest ones

    def start(self) -> _Answer | None:
        """Shoot the three start directions; the shot's answer if one is not a point."""
        for angle in _START_ANGLES:
            outcome = self._shoot(np.array([math.cos(angle), math.sin(angle)]))
            if not isinstance(outcome, _Shot):
                return outcome
            self.shots.append(outcome)
        first, second, third = self.shots
        xs, ys = (first.x, second.x, third.x), (first.y, second.y, third.y)
        self._low, self._high = (min(xs), min(ys)), (max(xs), max(ys))
        self.inner_area = _triangle_area(first.x, first.y, second.x, second.y, third.x, third.y)
        self._update_extent()
        self.gaps = [self._gap(index) for index in range(len(self.shots))]
        return None

    def _update_extent(self) -> None:
        width, height = self._high[0] - self._low[0], self._high[1] - self._low[1]
        self.extent = max(width, height, _SMALLEST_EXTENT)

    def _gap(self, index: int) -> float:
        shots = self.shots
        shot, following = shots[index], shots[(index + 1) % len(shots)]
        if shot.closed:
            return 0.0
        threshold = self._edge_tolerance * self.extent
        if math.hypot(following.x - shot.x, following.y - shot.y) <= threshold:
            shot.closed = True
            return 0.0
        apex_x, apex_y, height = _apex_coordinates(shot, following)
        if height <= threshold:
            shot.closed = True
            return 0.0
        return _triangle_area(shot.x, shot.y, apex_x, apex_y, following.x, following.y)

    def refine(self, converged: Callable[[], bool]) -> _Answer | None:
        """Shoot the largest gap until every edge is closed or ``converged()``.

        Returns:
            None, or the answer of a shot that is not a point.

        Raises:
            GeometryError: ``maximum_shots`` reached first.
        """
        shots, gaps = self.shots, self.gaps
        while True:
            # the open edge of largest gap, the first one on ties
            index, largest = -1, 0.0
            for edge_index, shot in enumerate(shots):
                if not shot.closed and (index < 0 or gaps[edge_index] > largest):
                    index, largest = edge_index, gaps[edge_index]
            if index < 0 or converged():
                return None
            if self._shots_taken() >= self._maximum_shots:
                raise GeometryError(
                    f"the projection needed more than {self._maximum_shots} {self._shot_name}; "
                    "the set is numerically degenerate or area_tolerance is too small"
                )
            shot, following = shots[index], shots[(index + 1) % len(shots)]
            edge_x, edge_y = following.x - shot.x, following.y - shot.y
            length = math.hypot(edge_x, edge_y)
            normal_x, normal_y = edge_y / length, -edge_x / length
            normal = np.array([normal_x, normal_y])
            outcome = self._shoot(normal)
            if not isinstance(outcome, _Shot):
                return outcome
            beyond = outcome.support - (normal_x * shot.x + normal_y * shot.y)
            if beyond <= self._edge_tolerance * self.extent:
                # a flat piece of the boundary: keep its supporting line, at the edge's first vertex
                shot.closed = True
                flat = _Shot((normal_x, normal_y), outcome.support, (shot.x, shot.y), closed=True)
                shots.insert(index + 1, flat)
                gaps[index] = 0.0
                gaps.insert(index + 1, 0.0)
                continue
            self.inner_area += _triangle_area(
                shot.x, shot.y, outcome.x, outcome.y, following.x, following.y
            )
            self._low = (min(self._low[0], outcome.x), min(self._low[1], outcome.y))
            self._high = (max(self._high[0], outcome.x), max(self._high[1], outcome.y))
            self._update_extent()
            shots.insert(index + 1, outcome)
            gaps.insert(index + 1, 0.0)
            gaps[index] = self._gap(index)
            gaps[index + 1] = self._gap(index + 1)
