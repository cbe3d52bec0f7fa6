r"""Projection of a polytope onto a plane by incremental ray shooting (Bretl & Lall 2008).

The set projected is

.. math::

    P = \{x \in \mathbb{R}^n : A_{eq} x = b_{eq},\; A_{ub} x \le b_{ub},\;
         \ell \le x \le u\}, \qquad Y = \{E x + f : x \in P\} \subset \mathbb{R}^2,

with :math:`E \in \mathbb{R}^{2 \times n}`, :math:`f \in \mathbb{R}^2`. A generator form
:math:`x = R\lambda,\ \lambda \ge 0` is the case :math:`\ell = 0` on :math:`\lambda`
(pass ``lower=0`` and :math:`E R`).

Each *shot* in a unit direction :math:`c \in \mathbb{R}^2` is one LP on a single
reused HiGHS model, :math:`\max_x c^T (E x + f)`, whose optimum :math:`y_c` is a point
of :math:`Y` on its supporting line :math:`c^T y = h_Y(c)`. The found points
form the *inner* polygon :math:`I \subseteq Y`; the supporting lines bound the
*outer* polygon :math:`O \supseteq Y`. Between two consecutive inner vertices
:math:`v_a, v_b` (found in directions :math:`c_p, c_q`) the gap :math:`O \setminus I`
is the triangle :math:`v_a, o_{pq}, v_b`, with :math:`o_{pq}` the intersection of the
two supporting lines. The algorithm is deterministic:

1. shoot the three fixed directions at 90°, 210° and 330°;
2. repeatedly shoot the outward normal of the edge with the largest gap triangle
   (the first one on ties); a point found beyond the edge by more than
   ``EDGE_TOLERANCE`` × (extent of :math:`I`) becomes a vertex, whatever its distance
   to the others; otherwise the edge is a true edge of :math:`Y` and its gap is zero;
3. stop when :math:`\operatorname{area}(O) - \operatorname{area}(I) \le
   \epsilon_A \operatorname{area}(I)` (``area_tolerance``, default
   ``AREA_TOLERANCE``), or when every edge is a true edge — then :math:`I = Y`
   exactly (up to the LP's tolerance).

An empty :math:`P` and an unbounded :math:`Y` are answers (``status``); a point or a
segment :math:`Y` is returned as a polygon of 1 or 2 vertices.

Reference: T. Bretl and S. Lall, "Testing static equilibrium for legged robots",
IEEE Transactions on Robotics 24(4), 2008.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, Literal

import numpy as np

from poise.errors import GeometryError, ShapeError
from poise.geometry._ray_refinement import _apex_coordinates, _RayRefinement, _Shot
from poise.geometry.lp import LinearProgram
from poise.geometry.polygon import area, convex_hull

__all__ = [
    "AREA_TOLERANCE",
    "EDGE_TOLERANCE",
    "MAXIMUM_SHOTS",
    "ProjectionResult",
    "project_polytope",
]

AREA_TOLERANCE: Final[float] = 1e-6  # [-] (outer area - inner area) / inner area
"""Default stopping tolerance on the relative area of the gap between the polygons."""

EDGE_TOLERANCE: Final[float] = 1e-9  # [-] relative to the inner polygon's extent
"""A shot landing no farther than this beyond an edge proves the edge is exact."""

MAXIMUM_SHOTS: Final[int] = 10_000
"""Safety bound on the number of LPs; reaching it raises GeometryError."""


ProjectionStatus = Literal["bounded", "empty", "unbounded"]


def _read_only(array: np.ndarray) -> np.ndarray:
    result = np.array(array, dtype=float)
    result.setflags(write=False)
    return result


@dataclass(frozen=True)
class ProjectionResult:
    """Outcome of :func:`project_polytope`.

    Attributes:
        status: ``"bounded"``; ``"empty"`` when :math:`P` is empty; ``"unbounded"`` when
            :math:`Y` is unbounded (then ``unbounded_direction`` is a direction ``c`` in
            which it is).
        inner_polygon: vertices (k, 2) counter-clockwise of :math:`I \\subseteq Y`
            (``(0, 2)`` unless bounded).
        outer_polygon: vertices (k', 2) counter-clockwise of :math:`O \\supseteq Y`.
        shots: number of LPs solved.
        exact: True when every edge of the inner polygon was proven an edge of :math:`Y`.
        unbounded_direction: shape (2,) or None.
    """

    status: ProjectionStatus
    inner_polygon: np.ndarray
    outer_polygon: np.ndarray
    shots: int
    exact: bool
    unbounded_direction: np.ndarray | None = None

    def __post_init__(self) -> None:
        for name in ("inner_polygon", "outer_polygon"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.ndim != 2 or value.shape[1] != 2:
                raise ShapeError(f"{name} must have shape (k, 2), got {value.shape}")
            object.__setattr__(self, name, _read_only(value))

    @property
    def inner_area(self) -> float:
        """Area of the inner polygon [unit of y, squared]."""
        return area(self.inner_polygon) if self.inner_polygon.shape[0] else 0.0

    @property
    def outer_area(self) -> float:
        """Area of the outer polygon [unit of y, squared]."""
        return area(self.outer_polygon) if self.outer_polygon.shape[0] else 0.0


def _matrix(value: np.ndarray | None, name: str, columns: int | None) -> np.ndarray | None:
    if value is None:
        return None
    array = np.asarray(value, dtype=float)
    if array.ndim != 2 or (columns is not None and array.shape[1] != columns):
        expected = "(m, n)" if columns is None else f"(m, {columns})"
        raise ShapeError(f"{name} must have shape {expected}, got {array.shape}")
    if not np.isfinite(array).all():
        raise GeometryError(f"{name} must be finite, got nan or inf entries")
    return array


def _vector(value: np.ndarray | None, name: str, size: int) -> np.ndarray:
    if value is None:
        return np.zeros(size)
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ShapeError(f"{name} must have shape ({size},), got {array.shape}")
    return array


def _stack(blocks: list[np.ndarray]) -> np.ndarray | None:
    """The row bounds of the blocks one after the other (None when there are none)."""
    if not blocks:
        return None
    return blocks[0] if len(blocks) == 1 else np.concatenate(blocks)


def project_polytope(
    E: np.ndarray,
    f: np.ndarray | None = None,
    *,
    A_eq: np.ndarray | None = None,
    b_eq: np.ndarray | None = None,
    A_ub: np.ndarray | None = None,
    b_ub: np.ndarray | None = None,
    lower: np.ndarray | float | None = None,
    upper: np.ndarray | float | None = None,
    area_tolerance: float = AREA_TOLERANCE,
) -> ProjectionResult:
    """Project ``P`` onto the plane by ``y = E x + f`` (see the module docstring).

    Args:
        E: shape (2, n). f: shape (2,), default 0.
        A_eq, b_eq: equalities, shapes (m_eq, n), (m_eq,).
        A_ub, b_ub: inequalities, shapes (m_ub, n), (m_ub,).
        lower, upper: variable bounds, shape (n,) or scalar; default free.
        area_tolerance: relative area gap at which to stop (≥ 0).

    Raises:
        ShapeError: inconsistent shapes.
        GeometryError: more than ``MAXIMUM_SHOTS`` LPs would be needed.
        SolverError: HiGHS failed.
    """
    projection = _matrix(E, "E", None)
    if projection is None or projection.shape[0] != 2:
        raise ShapeError(f"E must have shape (2, n), got {np.shape(E)}")
    n = projection.shape[1]
    offset = _vector(f, "f", 2)
    if not area_tolerance >= 0.0:
        raise GeometryError(f"area_tolerance must be >= 0, got {area_tolerance}")
    blocks: list[np.ndarray] = []
    row_lower: list[np.ndarray] = []
    row_upper: list[np.ndarray] = []
    equality = _matrix(A_eq, "A_eq", n)
    if equality is not None:
        right = _vector(b_eq, "b_eq", equality.shape[0])
        blocks.append(equality)
        row_lower.append(right)
        row_upper.append(right)
    inequality = _matrix(A_ub, "A_ub", n)
    if inequality is not None:
        right = _vector(b_ub, "b_ub", inequality.shape[0])
        blocks.append(inequality)
        row_lower.append(np.full(right.shape, -np.inf))
        row_upper.append(right)
    program = LinearProgram(
        np.zeros(n),
        np.concatenate(blocks) if blocks else np.zeros((0, n)),
        _stack(row_lower),
        _stack(row_upper),
        lower,
        upper,
        simplex="primal",
    )
    empty = np.zeros((0, 2))
    count = 0

    negated = -projection  # a shot in direction c minimizes (−cᵀE) x
    offset_x, offset_y = offset.tolist()

    def shoot(direction: np.ndarray) -> _Shot | ProjectionResult:
        nonlocal count
        result = program.solve_with_cost(direction @ negated)
        count += 1
        if result.x is None:
            if result.status == "infeasible":
                return ProjectionResult("empty", empty, empty, count, False)
            return ProjectionResult("unbounded", empty, empty, count, False, direction.copy())
        x, y = (projection @ result.x).tolist()
        x += offset_x
        y += offset_y
        direction_x, direction_y = direction.tolist()
        return _Shot((direction_x, direction_y), direction_x * x + direction_y * y, (x, y))

    refinement: _RayRefinement[ProjectionResult] = _RayRefinement(
        shoot,
        edge_tolerance=EDGE_TOLERANCE,
        maximum_shots=MAXIMUM_SHOTS,
        shot_name="LPs",
        shots_taken=lambda: count,
    )
    stopped = refinement.start()
    if stopped is None:
        stopped = refinement.refine(
            lambda: (
                refinement.inner_area > 0.0
                and sum(refinement.gaps) <= area_tolerance * refinement.inner_area
            )
        )
    program.release()
    if stopped is not None:
        return stopped
    shots = refinement.shots
    # a flat edge's shot repeats the point before it: the hull is the same without it
    vertices = list(dict.fromkeys((shot.x, shot.y) for shot in shots))
    inner = convex_hull(np.array(vertices))
    outer_points = [
        _apex_coordinates(shot, shots[(index + 1) % len(shots)])[:2]
        for index, shot in enumerate(shots)
        if not shot.closed
    ]
    outer = convex_hull(np.array(outer_points + vertices))
    return ProjectionResult(
        "bounded", inner, outer, count, exact=all(shot.closed for shot in shots)
    )
