"""Ray shooting (closed form and LP) and largest inner balls, against brute force."""

from __future__ import annotations

import cdd
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from poise.errors import GeometryError
from poise.geometry.cone import PolyhedralCone
from poise.geometry.inner_ball import compute_chebyshev_ball, compute_inner_radius
from poise.geometry.polytope import Polytope
from poise.geometry.ray_shooting import GeneratorRayShooter, compute_ray_length

from .helpers import pointed_generators

seeds = st.integers(min_value=0, max_value=2**31 - 1)


def _bisection(contains, origin: np.ndarray, direction: np.ndarray, far: float = 1e3) -> float:
    """Largest t in [0, far] with origin + t direction inside, by bisection on membership."""
    low, high = 0.0, far
    for _ in range(60):
        middle = 0.5 * (low + high)
        if contains(origin + middle * direction):
            low = middle
        else:
            high = middle
    return low


@given(seed=seeds, d=st.integers(min_value=2, max_value=4))
def test_closed_form_ray_length_matches_bisection_in_a_polytope(seed: int, d: int) -> None:
    """compute_ray_length equals the bisection of membership from an interior point."""
    rng = np.random.default_rng(seed)
    polytope = Polytope.from_vertices(rng.normal(size=(10, d)))
    origin = polytope.vertices.mean(axis=0)
    for direction in rng.normal(size=(5, d)):
        exact = compute_ray_length(polytope, origin, direction)
        brute = _bisection(lambda x: polytope.contains(x, tolerance=0.0), origin, direction)
        assert exact == pytest.approx(brute, abs=1e-9)


@given(seed=seeds, d=st.integers(min_value=2, max_value=5))
def test_lp_ray_length_equals_closed_form_on_generators(seed: int, d: int) -> None:
    """The LP over pos(R) ⊕ conv(V) gives the closed-form length on the facets of that set."""
    rng = np.random.default_rng(seed)
    vertices = rng.normal(size=(6, d))
    polytope = Polytope.from_vertices(vertices)
    shooter = GeneratorRayShooter(np.zeros((d, 0)), vertices)
    origin = vertices.mean(axis=0)
    for direction in rng.normal(size=(6, d)):
        lp = shooter.compute_ray_length(origin, direction)
        assert lp == pytest.approx(compute_ray_length(polytope, origin, direction), abs=1e-7)


def test_ray_lengths_in_a_cone_are_infinite_or_finite_as_they_must() -> None:
    """In a pointed cone an inner ray is infinite and a facet exit finite, by both methods."""
    cone = PolyhedralCone.from_rays(pointed_generators(11, 3, 5))
    shooter = GeneratorRayShooter(cone.generators)
    inside = cone.rays.sum(axis=1)
    assert compute_ray_length(cone, np.zeros(3), inside) == np.inf
    assert shooter.compute_ray_length(np.zeros(3), inside) == np.inf
    outward = cone.facets[0]
    assert compute_ray_length(cone, inside, outward) == pytest.approx(
        -cone.facets[0] @ inside, rel=1e-12
    )
    assert shooter.compute_ray_length(inside, outward) == pytest.approx(
        -cone.facets[0] @ inside, rel=1e-9
    )
    assert compute_ray_length(cone, -inside, -inside) == -np.inf
    assert shooter.compute_ray_length(-inside, -inside) == -np.inf


def test_a_ray_that_enters_the_set_later_reports_its_exit() -> None:
    """From outside the unit square, shooting through it returns the far side."""
    square = Polytope.from_vertices(np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]))
    assert compute_ray_length(square, np.array([-1.0, 0.5]), np.array([1.0, 0.0])) == pytest.approx(
        2.0, rel=1e-12
    )
    assert compute_ray_length(square, np.array([2.0, 0.5]), np.array([1.0, 0.0])) == -np.inf


@given(seed=seeds, d=st.integers(min_value=2, max_value=4))
def test_inner_ball_is_the_shortest_ray_shot(seed: int, d: int) -> None:
    """No random shot is shorter than r, the 0.99 r ball is inside, a facet shot equals r."""
    rng = np.random.default_rng(seed)
    polytope = Polytope.from_vertices(rng.normal(size=(12, d)))
    point = polytope.vertices.mean(axis=0)
    radius = compute_inner_radius(polytope, point)
    assert radius > 0.0
    directions = rng.normal(size=(300, d))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    lengths = [compute_ray_length(polytope, point, u) for u in directions]
    assert min(lengths) >= radius - 1e-12
    assert np.all(polytope.contains_points(point + 0.99 * radius * directions, tolerance=0.0))
    facet_shots = [compute_ray_length(polytope, point, a) for a in polytope.halfspaces]
    assert min(facet_shots) == pytest.approx(radius, rel=1e-12)


def test_inner_radius_is_zero_outside_and_on_lower_dimensional_sets() -> None:
    """The radius is 0 outside and for a flat cone, 1/√3 inside a pyramid, inf in R^d."""
    cone = PolyhedralCone.from_rays(np.array([[1.0, 0, 1], [-1, 0, 1], [0, 1, 1], [0, -1, 1]]).T)
    assert compute_inner_radius(cone, np.array([0.0, 0, 1])) == pytest.approx(
        1 / np.sqrt(3), rel=1e-12
    )
    assert compute_inner_radius(cone, np.array([0.0, 0, -1])) == 0.0
    flat = PolyhedralCone.from_rays(np.array([[1.0, 0, 1], [-1, 0, 1]]).T)
    assert compute_inner_radius(flat, np.array([0.0, 0, 1])) == 0.0
    assert compute_inner_radius(PolyhedralCone.whole_space(3), np.zeros(3)) == np.inf


def test_chebyshev_ball_of_a_rectangle() -> None:
    """[0, 2] × [0, 1]: radius 0.5, centre height 0.5, centre x in [0.5, 1.5]."""
    rectangle = Polytope.from_vertices(np.array([[0.0, 0], [2, 0], [2, 1], [0, 1]]))
    ball = compute_chebyshev_ball(rectangle)
    assert ball.radius == pytest.approx(0.5, rel=1e-9)  # an LP: HiGHS's tolerance
    assert (
        ball.center[1] == pytest.approx(0.5, rel=1e-9)
        and 0.5 - 1e-9 <= ball.center[0] <= 1.5 + 1e-9
    )
    assert compute_inner_radius(rectangle, ball.center) == pytest.approx(ball.radius, rel=1e-12)
    with pytest.raises(GeometryError, match="empty"):
        compute_chebyshev_ball(Polytope(np.zeros((0, 2))))


def _lp_contains(R: np.ndarray, V: np.ndarray, x: np.ndarray) -> bool:
    """Independent membership in pos(R) ⊕ conv(V): x = R λ + Vᵀ μ, λ, μ ≥ 0, Σμ = 1 (linprog)."""
    from scipy.optimize import linprog

    k, p = R.shape[1], V.shape[0]
    A_eq = np.vstack([np.hstack([R, V.T]), np.concatenate([np.zeros(k), np.ones(p)])[None]])
    result = linprog(np.zeros(k + p), A_eq=A_eq, b_eq=np.concatenate([x, [1.0]]), bounds=(0, None))
    return bool(result.status == 0)


def _cdd_ray_length(
    R: np.ndarray, V: np.ndarray, origin: np.ndarray, direction: np.ndarray
) -> float:
    """Exit length of origin + t d from pos(R) ⊕ conv(V), from cddlib's H-form b − A x ≥ 0:
    the least (b − A o) / (A d) over the rows with A d > 0."""
    rows = [[1.0, *vertex] for vertex in V] + [[0.0, *ray] for ray in R.T]
    matrix = cdd.matrix_from_array(rows, rep_type=cdd.RepType.GENERATOR)
    table = np.array(cdd.copy_inequalities(cdd.polyhedron_from_matrix(matrix)).array, dtype=float)
    offsets, normals = table[:, 0], -table[:, 1:]  # normals · x ≤ offsets
    rates = normals @ direction
    slack = offsets - normals @ origin
    return float(np.min(slack[rates > 0.0] / rates[rates > 0.0]))


@settings(max_examples=15)
@given(seed=seeds)
def test_lp_ray_length_in_a_cone_plus_polytope_matches_bisection(seed: int) -> None:
    """In pos(R) ⊕ conv(V), the LP length equals cddlib's closed form to 1e-9 (relative),
    and bisection on an independent LP membership to that LP's feasibility tolerance."""
    rng = np.random.default_rng(seed)
    R = pointed_generators(seed, 3, 3)
    V = rng.normal(size=(4, 3))
    shooter = GeneratorRayShooter(R, V)
    origin = V.mean(axis=0)
    direction = -R.sum(axis=1) + 0.3 * rng.normal(size=3)  # leaves the set eventually
    length = shooter.compute_ray_length(origin, direction)
    if np.isfinite(length):
        brute = _bisection(lambda x: _lp_contains(R, V, x), origin, direction, far=50.0)
        assert length == pytest.approx(brute, abs=1e-6)  # linprog feasibility 1e-7, not 50/2⁶⁰
        assert length == pytest.approx(_cdd_ray_length(R, V, origin, direction), rel=1e-9)
    else:
        assert _lp_contains(R, V, origin + 50.0 * direction)
