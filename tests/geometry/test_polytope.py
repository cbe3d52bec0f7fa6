"""Bounded polytopes: V↔H conversions, membership, images, sums, empty and degenerate ones."""

from __future__ import annotations

import cdd
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import linprog

from poise.errors import GeometryError, ShapeError
from poise.geometry.polytope import Polytope, minkowski_sum

seeds = st.integers(min_value=0, max_value=2**31 - 1)
dimensions = st.integers(min_value=1, max_value=5)


def _in_hull(V: np.ndarray, x: np.ndarray) -> bool:
    """Independent membership: is x a convex combination of the rows of V (linprog)?"""
    k = V.shape[0]
    result = linprog(
        np.zeros(k),
        A_eq=np.vstack([V.T, np.ones((1, k))]),
        b_eq=np.concatenate([x, [1.0]]),
        bounds=[(0, None)] * k,
        method="highs",
    )
    return bool(result.status == 0)


def test_unit_cube_from_halfspaces_has_eight_vertices() -> None:
    """|x_i| <= 1 in R³ has the 8 vertices (±1, ±1, ±1)."""
    cube = Polytope.from_halfspaces(np.vstack([np.eye(3), -np.eye(3)]), np.ones(6))
    expected = {(a, b, c) for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)}
    assert {tuple(np.round(v).astype(int)) for v in cube.vertices} == expected
    assert np.allclose(np.abs(cube.vertices), 1.0, rtol=0.0, atol=1e-12)
    assert cube.dimension == 3


@given(seed=seeds, d=dimensions, k=st.integers(min_value=1, max_value=15))
def test_vertex_round_trip_gives_the_same_polytope(seed: int, d: int, k: int) -> None:
    """V→H→V: the polytope rebuilt from (A, b) has the same vertex set."""
    points = np.random.default_rng(seed).normal(size=(k, d)) * 3.0 + 10.0
    polytope = Polytope.from_vertices(points)
    assert np.all(polytope.halfspaces @ points.T - polytope.offsets[:, None] <= 1e-9)
    rebuilt = Polytope.from_halfspaces(polytope.halfspaces, polytope.offsets)
    assert rebuilt.vertices.shape == polytope.vertices.shape
    for vertex in rebuilt.vertices:
        assert np.min(np.linalg.norm(polytope.vertices - vertex, axis=1)) < 1e-7


@given(seed=seeds, d=st.integers(min_value=2, max_value=4))
def test_membership_agrees_with_a_convex_combination_lp(seed: int, d: int) -> None:
    """contains(x) equals the feasibility of x = Vᵀμ, μ >= 0, Σμ = 1 on random points."""
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(8, d))
    polytope = Polytope.from_vertices(points)
    for x in rng.normal(size=(15, d)):
        margin = np.max(polytope.halfspaces @ x - polytope.offsets)
        if abs(margin) > 1e-6:
            assert polytope.contains(x) == _in_hull(points, x)


@given(seed=seeds, d=st.integers(min_value=2, max_value=4))
def test_vertices_match_cddlib(seed: int, d: int) -> None:
    """The vertices of a random bounded {A x <= b} are those cddlib finds."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(10, d))
    A = np.vstack([A, -A.sum(axis=0, keepdims=True)])
    b = rng.uniform(0.5, 2.0, size=A.shape[0])
    polytope = Polytope.from_halfspaces(A, b)
    matrix = cdd.matrix_from_array(
        np.hstack([b[:, None], -A]).tolist(), rep_type=cdd.RepType.INEQUALITY
    )
    reference = np.array(cdd.copy_generators(cdd.polyhedron_from_matrix(matrix)).array)
    assert np.all(reference[:, 0] == 1.0)  # a polytope: only vertices
    vertices = reference[:, 1:]
    assert polytope.vertices.shape == vertices.shape
    for vertex in vertices:
        assert np.min(np.linalg.norm(polytope.vertices - vertex, axis=1)) < 1e-8


@given(seed=seeds, d=st.integers(min_value=1, max_value=3))
def test_minkowski_sum_contains_sums_and_matches_support_functions(seed: int, d: int) -> None:
    """h_{P⊕Q}(u) = h_P(u) + h_Q(u) in random directions u."""
    rng = np.random.default_rng(seed)
    first = Polytope.from_vertices(rng.normal(size=(5, d)))
    second = Polytope.from_vertices(rng.normal(size=(4, d)))
    total = minkowski_sum(first, second)
    for u in rng.normal(size=(10, d)):
        expected = np.max(first.vertices @ u) + np.max(second.vertices @ u)
        assert np.max(total.vertices @ u) == pytest.approx(expected, abs=1e-9)


def test_affine_image_of_the_square_is_a_parallelogram() -> None:
    """L [0,1]² + o has vertices L v + o, and its area scales by |det L|."""
    square = Polytope.from_vertices(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]))
    L = np.array([[2.0, 1.0], [0.0, 3.0]])
    image = square.image(L, np.array([1.0, -1.0]))
    expected = np.array([[0, 0], [1, 0], [1, 1], [0, 1]]) @ L.T + [1.0, -1.0]
    assert image.vertices.shape == (4, 2)
    for vertex in expected:
        assert np.min(np.linalg.norm(image.vertices - vertex, axis=1)) < 1e-12
    projection = square.image(np.array([[1.0, 1.0]]))
    assert np.allclose(np.sort(projection.vertices[:, 0]), [0.0, 2.0], rtol=0.0, atol=1e-12)


def test_lower_dimensional_polytopes_carry_equality_pairs() -> None:
    """A segment in R³ has dimension 1 and two equality pairs; a point has dimension 0."""
    segment = Polytope.from_vertices(np.array([[0.0, 0, 0], [1, 1, 1], [0.5, 0.5, 0.5]]))
    assert segment.vertices.shape == (2, 3) and segment.dimension == 1
    assert segment.halfspaces.shape == (6, 3)
    assert segment.contains(np.array([0.2, 0.2, 0.2]))
    assert not segment.contains(np.array([0.2, 0.2, 0.3]))
    point = Polytope.from_vertices(np.array([[1.0, 2.0]]))
    assert point.dimension == 0 and point.contains(np.array([1.0, 2.0]))
    assert not point.contains(np.array([1.0, 2.001]))


def test_empty_polytope_is_a_value_and_unbounded_is_an_error() -> None:
    """Infeasible A x <= b gives is_empty(); a strip raises GeometryError naming unbounded."""
    empty = Polytope.from_halfspaces(np.array([[1.0, 0], [-1.0, 0]]), np.array([-1.0, -1.0]))
    assert empty.is_empty() and empty.dimension == -1
    assert not empty.contains(np.zeros(2))
    assert minkowski_sum(empty, Polytope.from_vertices(np.eye(2))).is_empty()
    with pytest.raises(GeometryError, match="unbounded"):
        Polytope.from_halfspaces(np.array([[1.0, 0], [-1.0, 0]]), np.array([1.0, 1.0]))
    with pytest.raises(GeometryError, match="unbounded"):
        Polytope.from_halfspaces(np.zeros((0, 2)), np.zeros(0))
    assert Polytope.from_halfspaces(np.zeros((1, 2)), np.array([-1.0])).is_empty()


def test_bad_input_raises_named_errors() -> None:
    """Mismatched shapes and nan raise with the argument's name."""
    with pytest.raises(ShapeError, match="b must have shape"):
        Polytope.from_halfspaces(np.eye(2), np.ones(3))
    with pytest.raises(GeometryError, match="finite"):
        Polytope.from_vertices(np.array([[np.inf, 0.0]]))
    square = Polytope.from_vertices(np.eye(2))
    with pytest.raises(ShapeError, match="x must have shape"):
        square.contains(np.ones(3))
    with pytest.raises(ShapeError, match="L must have shape"):
        square.image(np.ones((2, 3)))
