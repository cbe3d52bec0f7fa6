"""Bretl–Lall projection: against closed forms and a dense grid of independent LP checks."""

from __future__ import annotations

import cdd
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from poise.errors import ShapeError
from poise.geometry.polygon import area, signed_distance
from poise.geometry.projection import project_polytope

seeds = st.integers(min_value=0, max_value=2**31 - 1)


def _random_polytope(seed: int, n: int = 4, m: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """A random bounded polytope {x : A x <= b} containing the origin in its interior."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(m, n))
    A = np.vstack([A, -A.sum(axis=0, keepdims=True)])  # positively spanning: bounded
    return A, rng.uniform(0.5, 1.5, size=A.shape[0])


def _is_feasible(E: np.ndarray, A: np.ndarray, b: np.ndarray, y: np.ndarray) -> bool:
    """Independent check: is there x with A x <= b and E x = y (SciPy's linprog)?"""
    result = linprog(np.zeros(A.shape[1]), A_ub=A, b_ub=b, A_eq=E, b_eq=y, bounds=(None, None))
    return bool(result.status == 0)


def test_projection_of_a_box_is_the_exact_hexagon() -> None:
    """[-1, 1]^3 by (x + z/2, y + 0.3 z): six vertices, area 7.2, proven exact."""
    E = np.array([[1.0, 0, 0.5], [0, 1, 0.3]])
    result = project_polytope(E, lower=-1.0, upper=1.0, area_tolerance=0.0)
    assert result.status == "bounded" and result.exact
    expected = {(-1.5, -1.3), (0.5, -1.3), (1.5, -0.7), (1.5, 1.3), (-0.5, 1.3), (-1.5, 0.7)}
    assert {tuple(np.round(v, 9)) for v in result.inner_polygon} == expected
    assert result.inner_area == pytest.approx(7.2, rel=1e-9)
    assert result.outer_area == pytest.approx(7.2, rel=1e-9)


@settings(max_examples=8)
@given(seed=seeds)
def test_projection_matches_a_dense_grid_of_lp_checks(seed: int) -> None:
    """Grid points at least 1e-6 inside the region are feasible, those 1e-6 outside are not."""
    A, b = _random_polytope(seed)
    E = np.random.default_rng(seed + 3).normal(size=(2, A.shape[1]))
    result = project_polytope(E, A_ub=A, b_ub=b, area_tolerance=0.0)
    assert result.exact
    polygon = result.inner_polygon
    low, high = polygon.min(axis=0) - 0.1, polygon.max(axis=0) + 0.1
    grid = np.stack(np.meshgrid(np.linspace(low[0], high[0], 15), np.linspace(low[1], high[1], 15)))
    for y in grid.reshape(2, -1).T:
        distance = signed_distance(polygon, y)
        if abs(distance) > 1e-6:
            assert _is_feasible(E, A, b, y) == (distance > 0.0)


@given(seed=seeds)
def test_outer_polygon_contains_inner_and_gap_meets_the_tolerance(seed: int) -> None:
    """With a loose tolerance, inner ⊆ outer and (outer - inner) <= tol × inner area."""
    A, b = _random_polytope(seed, n=3, m=30)
    E = np.random.default_rng(seed).normal(size=(2, 3))
    result = project_polytope(E, A_ub=A, b_ub=b, area_tolerance=1e-2)
    assert result.outer_area - result.inner_area <= 1e-2 * result.inner_area + 1e-12
    for vertex in result.inner_polygon:
        assert signed_distance(result.outer_polygon, vertex) >= -1e-9
    for vertex in result.inner_polygon:  # every inner vertex is a feasible projection
        assert _is_feasible(E, A, b, vertex + 0.0)


def test_generator_form_projects_a_triangle() -> None:
    """y = R λ with λ >= 0 and Σλ = 1 is the triangle of R's columns."""
    R = np.array([[0.0, 2.0, 0.0, 0.5], [0.0, 0.0, 1.0, 0.2]])
    result = project_polytope(R, A_eq=np.ones((1, 4)), b_eq=[1.0], lower=0.0)
    assert result.exact
    assert area(result.inner_polygon) == pytest.approx(1.0, rel=1e-9)
    assert result.inner_polygon.shape == (3, 2)


def test_degenerate_and_pathological_sets_are_reported() -> None:
    """A point, a segment, an empty set and an unbounded projection each get their answer."""
    point = project_polytope(np.eye(2), A_eq=np.eye(2), b_eq=[1.0, 2.0])
    assert point.status == "bounded" and np.allclose(
        point.inner_polygon, [[1.0, 2.0]], rtol=0.0, atol=1e-9
    )
    segment = project_polytope(
        np.eye(2, 3), A_eq=np.array([[1.0, -1.0, 0.0]]), b_eq=[0.0], lower=-1.0, upper=1.0
    )
    assert np.allclose(segment.inner_polygon, [[-1.0, -1.0], [1.0, 1.0]], rtol=0.0, atol=1e-9)
    assert np.allclose(segment.outer_polygon, [[-1.0, -1.0], [1.0, 1.0]], rtol=0.0, atol=1e-9)
    empty = project_polytope(np.eye(2), A_ub=np.array([[1.0, 0], [-1.0, 0]]), b_ub=[-1.0, -1.0])
    assert empty.status == "empty" and empty.inner_polygon.shape == (0, 2)
    unbounded = project_polytope(np.eye(2), lower=0.0)
    assert unbounded.status == "unbounded" and unbounded.unbounded_direction is not None


def test_bad_shapes_raise_named_errors() -> None:
    """E must be (2, n) and the constraint blocks must match it."""
    with pytest.raises(ShapeError, match="E must have shape"):
        project_polytope(np.eye(3))
    with pytest.raises(ShapeError, match="A_ub must have shape"):
        project_polytope(np.eye(2), A_ub=np.ones((2, 3)), b_ub=np.ones(2))
    with pytest.raises(ShapeError, match="b_eq must have shape"):
        project_polytope(np.eye(2), A_eq=np.ones((1, 2)), b_eq=np.ones(3))


def _cdd_vertices(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Vertices (k, n) of the bounded {x : A x ≤ b}, by cddlib in exact arithmetic."""
    matrix = cdd.matrix_from_array(
        np.hstack([b[:, None], -A]).tolist(), rep_type=cdd.RepType.INEQUALITY
    )
    table = np.array(cdd.copy_generators(cdd.polyhedron_from_matrix(matrix)).array, dtype=float)
    assert np.all(table[:, 0] == 1.0)  # vertices only: the polytope is bounded
    return table[:, 1:]


@settings(max_examples=20, deadline=None)
@given(
    seed=seeds,
    n=st.integers(min_value=2, max_value=5),
    extra=st.integers(min_value=0, max_value=12),
)
def test_projection_is_the_hull_of_the_projected_cdd_vertices(
    seed: int, n: int, extra: int
) -> None:
    """An exact projection is the convex hull of E v + f over cddlib's vertices v: the same
    vertices to 1e-9 and the same area, with an offset f and any dimension 2-5."""
    A, b = _random_polytope(seed, n=n, m=n + extra)  # n + 1 rows at least: a simplex
    rng = np.random.default_rng(seed + 11)
    E = rng.normal(size=(2, n))
    f = rng.uniform(-3.0, 3.0, size=2)
    result = project_polytope(E, f, A_ub=A, b_ub=b, area_tolerance=0.0)
    assert result.status == "bounded" and result.exact
    projected = _cdd_vertices(A, b) @ E.T + f
    hull = ConvexHull(projected)
    expected = projected[hull.vertices]
    polygon = result.inner_polygon
    size = 1.0 + float(np.max(np.abs(projected)))
    for vertex in expected:  # every hull vertex is found ...
        assert np.min(np.linalg.norm(polygon - vertex, axis=1)) <= 1e-9 * size
    for vertex in polygon:  # ... and nothing else (each found vertex is a hull vertex)
        assert np.min(np.linalg.norm(expected - vertex, axis=1)) <= 1e-9 * size
    assert area(polygon) == pytest.approx(hull.volume, rel=1e-9)
