"""2-D convex polygons: hull, signed distance, membership, area, degenerate polygons."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from poise.errors import GeometryError, ShapeError
from poise.geometry.polygon import (
    area,
    contains,
    convex_hull,
    signed_distance,
    signed_distances,
)

seeds = st.integers(min_value=0, max_value=2**31 - 1)


def _random_polygon(seed: int, count: int = 12) -> np.ndarray:
    return convex_hull(np.random.default_rng(seed).normal(size=(count, 2)))


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """z component of the cross product of 2-D vectors (broadcasting)."""
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def _dense_boundary(polygon: np.ndarray, per_edge: int = 4000) -> np.ndarray:
    """Points sampled densely on the boundary of a polygon."""
    starts = polygon
    ends = np.roll(polygon, -1, axis=0)
    fractions = np.linspace(0.0, 1.0, per_edge)[:, None, None]
    return (starts[None] + fractions * (ends - starts)[None]).reshape(-1, 2)


def test_hull_of_a_square_with_inner_and_edge_points() -> None:
    """Points inside and on edges are dropped; the hull is ccw from the lowest-left vertex."""
    points = [[1, 1], [0, 0], [1, 0], [0.5, 0], [0, 1], [0.5, 0.5], [1, 1], [0, 0.5]]
    assert np.array_equal(convex_hull(points), [[0, 0], [1, 0], [1, 1], [0, 1]])


@given(seed=seeds, count=st.integers(min_value=3, max_value=40))
def test_hull_is_convex_ccw_and_contains_every_point(seed: int, count: int) -> None:
    """Every input point is inside the hull, and every turn of the hull is strictly left."""
    points = np.random.default_rng(seed).normal(size=(count, 2))
    hull = convex_hull(points)
    edges = np.roll(hull, -1, axis=0) - hull
    turns = (
        edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1]
        - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    )
    assert np.all(turns > 0.0)
    assert np.all(signed_distances(hull, points) >= -1e-12)
    assert len({tuple(vertex) for vertex in hull}) == hull.shape[0]


@given(seed=seeds)
def test_signed_distance_matches_dense_boundary_samples(seed: int) -> None:
    """|signed distance| is the distance to densely sampled boundary points, sign by membership."""
    polygon = _random_polygon(seed)
    boundary = _dense_boundary(polygon)
    rng = np.random.default_rng(seed + 1)
    spacing = np.max(np.linalg.norm(np.roll(polygon, -1, axis=0) - polygon, axis=1)) / 4000
    for point in rng.normal(scale=1.5, size=(20, 2)):
        brute = np.min(np.linalg.norm(boundary - point, axis=1))
        value = signed_distance(polygon, point)
        assert abs(abs(value) - brute) <= spacing
        inside = np.all(_cross(np.roll(polygon, -1, axis=0) - polygon, point - polygon) > 0.0)
        assert (value > 0.0) == bool(inside)


def test_signed_distance_of_the_unit_square() -> None:
    """Centre of the unit square is 0.5 inside; (2, 0.5) is 1 outside; a corner is 0."""
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    assert signed_distance(square, [0.5, 0.5]) == pytest.approx(0.5, rel=1e-12)
    assert signed_distance(square, [2.0, 0.5]) == pytest.approx(-1.0, rel=1e-12)
    assert signed_distance(square, [2.0, 2.0]) == pytest.approx(-np.sqrt(2.0), rel=1e-12)
    assert signed_distance(square, [1.0, 1.0]) == 0.0
    assert contains(square, [1.0, 0.3]) and not contains(square, [1.0 + 1e-9, 0.3])
    assert area(square) == pytest.approx(1.0, rel=1e-12)


@given(seed=seeds)
def test_area_matches_the_triangle_fan(seed: int) -> None:
    """The shoelace area equals the sum of the fan of triangles from the first vertex."""
    polygon = _random_polygon(seed)
    fan = sum(
        0.5 * _cross(polygon[i] - polygon[0], polygon[i + 1] - polygon[0])
        for i in range(1, polygon.shape[0] - 1)
    )
    assert area(polygon) == pytest.approx(fan, rel=1e-12)


def test_degenerate_polygons_have_no_interior() -> None:
    """A point and a segment: zero area, distance ≤ 0 equal to minus the distance to the set."""
    point = convex_hull([[1.0, 2.0], [1.0, 2.0]])
    assert point.shape == (1, 2)
    assert area(point) == 0.0
    assert signed_distance(point, [4.0, 6.0]) == pytest.approx(-5.0, rel=1e-12)
    assert contains(point, [1.0, 2.0]) and not contains(point, [1.0, 2.1])
    segment = convex_hull([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]])
    assert np.array_equal(segment, [[0.0, 0.0], [2.0, 0.0]])
    assert area(segment) == 0.0
    assert signed_distance(segment, [1.0, 0.0]) == 0.0
    assert signed_distance(segment, [1.0, 3.0]) == pytest.approx(-3.0, rel=1e-12)
    assert signed_distance(segment, [-3.0, 4.0]) == pytest.approx(-5.0, rel=1e-12)


def test_bad_polygons_raise_named_errors() -> None:
    """Clockwise order, wrong shapes and nan raise GeometryError/ShapeError naming the argument."""
    clockwise = np.array([[0.0, 0], [0, 1], [1, 1], [1, 0]])
    with pytest.raises(GeometryError, match="counter-clockwise"):
        signed_distance(clockwise, [0.5, 0.5])
    with pytest.raises(ShapeError, match="points must have shape"):
        convex_hull(np.zeros((0, 2)))
    with pytest.raises(ShapeError, match="point must have shape"):
        signed_distance(np.eye(2), [1.0, 2.0, 3.0])
    with pytest.raises(GeometryError, match="finite"):
        convex_hull([[np.nan, 0.0]])


def test_large_and_small_polygon_paths_agree_with_the_closed_form() -> None:
    """Regular n-gons of circumradius 1: the centre is cos(π/n) inside, for n below and above 32."""
    for count in (5, 64):
        angles = 2 * np.pi * np.arange(count) / count
        polygon = convex_hull(np.column_stack([np.cos(angles), np.sin(angles)]))
        assert polygon.shape == (count, 2)
        assert signed_distance(polygon, [0.0, 0.0]) == pytest.approx(
            np.cos(np.pi / count), rel=1e-12
        )
        assert signed_distance(polygon, [3.0, 0.0]) == pytest.approx(-2.0, rel=1e-12)
        points = np.random.default_rng(count).normal(size=(50, 2))
        single = [signed_distance(polygon, point) for point in points]
        assert np.allclose(single, signed_distances(polygon, points), atol=1e-15, rtol=0.0)
