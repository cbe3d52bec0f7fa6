"""convex_hull on ill-conditioned input: nearly collinear, repeated and perturbed points.

References: an exact brute-force O(n³) hull (rational arithmetic) written here, and
``scipy.spatial.ConvexHull`` (Qhull) on well-conditioned sets.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from poise.geometry.polygon import (
    HULL_TOLERANCE,
    area,
    convex_hull,
    signed_distance,
    signed_distances,
)

seeds = st.integers(min_value=0, max_value=2**31 - 1)

ROUND_OFF = 1e-14  # [-] relative to the largest coordinate magnitude: floating-point slack
"""Slack for round-off in the containment checks, besides ``HULL_TOLERANCE`` × extent."""

TWO_FEET = np.array(
    [
        [0.1, -0.15],
        [-0.1, -0.15],
        [-0.1, -0.25],
        [0.1, -0.25],
        [0.1, 0.25],
        [-0.1, 0.25],
        [-0.1, 0.15],
        [0.1, 0.15],
    ]
)  # [m] corners of two coplanar feet side by side, touching along the inner edges
TWO_FEET_HULL = np.array([[-0.1, -0.25], [0.1, -0.25], [0.1, 0.25], [-0.1, 0.25]])  # [m]


def _containment_tolerance(points: np.ndarray) -> float:
    """Distance [m] that an input point may lie outside its hull: the hull's own promise."""
    extent = float(np.max(np.ptp(points, axis=0)))
    return HULL_TOLERANCE * extent + ROUND_OFF * float(np.max(np.abs(points)))


def _turns(polygon: np.ndarray) -> np.ndarray:
    edges = np.roll(polygon, -1, axis=0) - polygon
    following = np.roll(edges, -1, axis=0)
    return edges[:, 0] * following[:, 1] - edges[:, 1] * following[:, 0]


def _brute_force_hull(points: np.ndarray) -> list[tuple[float, float]]:
    """Exact hull vertices, counter-clockwise from the lowest-leftmost, in O(n³).

    (i, j) is an edge when every point is left of i→j or on the closed segment; the
    arithmetic is rational (every float is a fraction), so there is no tolerance.
    """
    exact = [(Fraction(x), Fraction(y)) for x, y in points.tolist()]
    unique = sorted(set(exact))
    if len(unique) == 1:
        return [(float(unique[0][0]), float(unique[0][1]))]
    following: dict[tuple[Fraction, Fraction], tuple[Fraction, Fraction]] = {}
    for start in unique:
        for end in unique:
            if start == end:
                continue
            edge = (end[0] - start[0], end[1] - start[1])
            length = edge[0] * edge[0] + edge[1] * edge[1]
            for other in unique:
                offset = (other[0] - start[0], other[1] - start[1])
                cross = edge[0] * offset[1] - edge[1] * offset[0]
                along = edge[0] * offset[0] + edge[1] * offset[1]
                if cross < 0 or (cross == 0 and not 0 <= along <= length):
                    break
            else:
                following[start] = end
    first = min(following, key=lambda vertex: (vertex[1], vertex[0]))
    cycle = [first]
    while following[cycle[-1]] != first:
        cycle.append(following[cycle[-1]])
    return [(float(x), float(y)) for x, y in cycle]


@st.composite
def ill_conditioned_points(draw: st.DrawFn) -> np.ndarray:
    """Grid points (many collinear and repeated), scaled, shifted and perturbed by a hair."""
    count = draw(st.integers(min_value=1, max_value=30))
    grid = draw(
        st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=count, max_size=count)
    )
    scale = draw(st.sampled_from([1e-3, 0.1, 1.0, 1e3]))  # [m] grid spacing
    shift = draw(st.sampled_from([0.0, 0.7, 50.0])) * scale  # [m]
    noise = draw(st.sampled_from([0.0, 1e-15, 1e-12, 1e-10]))  # [-] relative to the spacing
    rng = np.random.default_rng(draw(seeds))
    points = np.array(grid, dtype=float) * scale + shift
    repeated = points[rng.integers(0, count, size=int(rng.integers(0, 4)))]
    points = np.vstack([points, repeated])
    return points + rng.normal(scale=noise * scale, size=points.shape)


@given(points=ill_conditioned_points())
def test_hull_contains_every_point_and_its_vertices_are_input_points(points: np.ndarray) -> None:
    """Each input point is within HULL_TOLERANCE × extent of the hull; each vertex is an input."""
    hull = convex_hull(points)
    rows = {tuple(row) for row in points.tolist()}
    assert all(tuple(vertex) in rows for vertex in hull.tolist())
    assert len({tuple(vertex) for vertex in hull.tolist()}) == hull.shape[0]
    assert np.min(signed_distances(hull, points)) >= -_containment_tolerance(points)
    if hull.shape[0] >= 3:
        assert np.all(_turns(hull) > 0.0)
        assert area(hull) > 0.0
    extent = float(np.max(np.ptp(points, axis=0)))
    bottom = hull[:, 1] <= np.min(hull[:, 1]) + HULL_TOLERANCE * extent
    assert bottom[0] and hull[0, 0] == np.min(hull[bottom, 0])  # leftmost of the lowest


@given(points=ill_conditioned_points())
def test_hull_of_unperturbed_grid_points_is_the_exact_hull(points: np.ndarray) -> None:
    """On grid points (collinear and repeated, no noise) the hull is the exact brute-force one."""
    grid = np.round(points * 8.0) / 8.0  # exactly representable, exact collinearities
    assert convex_hull(grid).tolist() == [list(vertex) for vertex in _brute_force_hull(grid)]


@given(seed=seeds, count=st.integers(min_value=3, max_value=25))
def test_hull_matches_the_brute_force_hull_and_qhull(seed: int, count: int) -> None:
    """Random well-conditioned points: the same vertices, same order as brute force and Qhull."""
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(count, 2)) * rng.uniform(0.01, 10.0) + rng.uniform(-5, 5, size=2)
    hull = convex_hull(points)
    assert hull.tolist() == [list(vertex) for vertex in _brute_force_hull(points)]
    qhull = points[ConvexHull(points).vertices]  # counter-clockwise in 2-D
    start = min(range(qhull.shape[0]), key=lambda i: (qhull[i, 1], qhull[i, 0]))
    assert np.array_equal(hull, np.roll(qhull, -start, axis=0))


def test_two_feet_corners_with_tiny_noise_give_the_four_outer_corners() -> None:
    """Regression: 8 coplanar-feet corners + 1e-12 noise give the 4 outer corners, area 0.1 m²."""
    exact = convex_hull(TWO_FEET)
    assert np.array_equal(exact, TWO_FEET_HULL)
    for seed in range(300):
        points = TWO_FEET + np.random.default_rng(seed).normal(scale=1e-12, size=TWO_FEET.shape)
        hull = convex_hull(points)
        assert hull.shape == (4, 2)
        assert np.max(np.abs(hull - TWO_FEET_HULL)) <= 1e-11
        assert area(hull) == pytest.approx(0.1, abs=1e-10)
        assert signed_distance(hull, [0.0, 0.0]) == pytest.approx(0.1, abs=1e-10)  # CoM margin
        assert np.min(signed_distances(hull, points)) >= -_containment_tolerance(points)


def test_dropped_vertices_do_not_drift_along_a_flat_arc() -> None:
    """A flat arc of 2001 points sagging 1e-7: no point ends up beyond the tolerance."""
    x = np.linspace(0.0, 1.0, 2001)
    points = np.column_stack([x, -4e-7 * x * (1.0 - x)])  # [m] each triple is nearly collinear
    hull = convex_hull(points)
    assert np.min(signed_distances(hull, points)) >= -_containment_tolerance(points)
    assert 3 <= hull.shape[0] < 2001


def test_a_sliver_keeps_its_far_end() -> None:
    """A point 1e-14 off a segment's line but beyond its end is the segment's new end."""
    hull = convex_hull([[0.0, 0.0], [1.0, 0.0], [2.0, 1e-14]])
    assert hull.tolist() == [[0.0, 0.0], [2.0, 1e-14]]
    collinear = convex_hull([[0.0, 0.0], [2.0, 1e-14], [1.0, 0.0], [1.0, 0.0], [1.5, 1e-15]])
    assert collinear.tolist() == [[0.0, 0.0], [2.0, 1e-14]]


@given(seeds, st.integers(min_value=3, max_value=16))
def test_small_and_large_inputs_give_the_same_hull(seed: int, count: int) -> None:
    """A set and the same set repeated past 32 points (the plain-Python bound) have one hull."""
    rng = np.random.default_rng(seed)
    points = rng.standard_normal((count, 2))
    points[: count // 2] = np.round(points[: count // 2], 1)  # collinear and repeated points
    repeated = np.vstack([points[::-1], *([points] * (32 // count + 1))])
    assert repeated.shape[0] > 32
    assert np.array_equal(convex_hull(points), convex_hull(repeated))
