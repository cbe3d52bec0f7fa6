"""Polyhedral cones: conversions, membership, images, sums and degenerate cases."""

from __future__ import annotations

import cdd
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from poise.errors import GeometryError, ShapeError
from poise.geometry.cone import PolyhedralCone, minkowski_sum

from .helpers import is_in_positive_hull, pointed_generators, random_generators

seeds = st.integers(min_value=0, max_value=2**31 - 1)
dimensions = st.integers(min_value=2, max_value=6)
counts = st.integers(min_value=1, max_value=14)


def _square_pyramid(mu: float) -> np.ndarray:
    """Edges (±μ, ±μ, 1) of a square friction pyramid, as columns."""
    return np.array([[mu, mu, 1.0], [mu, -mu, 1.0], [-mu, mu, 1.0], [-mu, -mu, 1.0]]).T


def test_square_pyramid_has_the_closed_form_facets() -> None:
    """The pyramid with edges (±μ, ±μ, 1) is |f_x| <= μ f_z, |f_y| <= μ f_z."""
    mu = 0.6
    cone = PolyhedralCone.from_rays(_square_pyramid(mu))
    expected = np.array([[1, 0, -mu], [-1, 0, -mu], [0, 1, -mu], [0, -1, -mu]]) / np.hypot(1, mu)
    got = cone.halfspaces
    assert got.shape == (4, 3)
    for row in expected:
        assert np.min(np.linalg.norm(got - row, axis=1)) < 1e-12


@given(seed=seeds, d=dimensions, k=counts)
def test_every_ray_satisfies_every_facet(seed: int, d: int, k: int) -> None:
    """A @ R <= 1e-9 for the computed facets and rays of any generated cone."""
    cone = PolyhedralCone.from_rays(random_generators(seed, d, k))
    products = cone.halfspaces @ cone.irredundant_generators
    assert products.size == 0 or products.max() <= 1e-9
    assert np.allclose(np.linalg.norm(cone.halfspaces, axis=1), 1.0, rtol=0.0, atol=1e-12)
    assert np.allclose(np.linalg.norm(cone.rays, axis=0), 1.0, rtol=0.0, atol=1e-12)


@given(seed=seeds, d=dimensions, k=counts, rank=st.integers(min_value=1, max_value=6))
def test_round_trip_gives_the_same_cone(seed: int, d: int, k: int, rank: int) -> None:
    """V→H→V: the cone rebuilt from its halfspaces and the original contain each other."""
    generators = random_generators(seed, d, k, rank=min(rank, d))
    cone = PolyhedralCone.from_rays(generators)
    rebuilt = PolyhedralCone.from_halfspaces(cone.halfspaces)
    assert rebuilt.is_equal_to(cone)
    assert rebuilt.dimension == cone.dimension
    assert rebuilt.lineality.shape == cone.lineality.shape
    for column in generators.T:
        assert rebuilt.contains(column)


@given(seed=seeds, d=dimensions, k=counts)
def test_membership_agrees_with_an_lp_over_the_generators(seed: int, d: int, k: int) -> None:
    """contains(x) equals the feasibility of R λ = x, λ >= 0 on random points."""
    generators = random_generators(seed, d, k)
    cone = PolyhedralCone.from_rays(generators)
    rng = np.random.default_rng(seed + 1)
    for x in rng.normal(size=(12, d)):
        margin = (cone.halfspaces @ x).max() / np.linalg.norm(x) if cone.halfspaces.size else -1
        if abs(margin) < 1e-6:
            continue  # on the boundary both answers are right
        assert cone.contains(x) == is_in_positive_hull(generators, x)


@given(
    seed=seeds, d=st.integers(min_value=2, max_value=5), k=st.integers(min_value=3, max_value=10)
)
def test_facets_match_cddlib(seed: int, d: int, k: int) -> None:
    """The facets of a pointed cone are those cddlib finds, row for row."""
    generators = pointed_generators(seed, d, max(k, d))
    cone = PolyhedralCone.from_rays(generators)
    matrix = cdd.matrix_from_array(
        np.hstack([np.zeros((generators.shape[1], 1)), generators.T]).tolist(),
        rep_type=cdd.RepType.GENERATOR,
    )
    inequalities = np.array(cdd.copy_inequalities(cdd.polyhedron_from_matrix(matrix)).array)
    reference = -inequalities[:, 1:]
    reference /= np.linalg.norm(reference, axis=1, keepdims=True)
    assert cone.halfspaces.shape == reference.shape
    for row in reference:
        assert np.min(np.linalg.norm(cone.halfspaces - row, axis=1)) < 1e-8


@given(
    seed=seeds, d=st.integers(min_value=2, max_value=5), m=st.integers(min_value=3, max_value=10)
)
def test_rays_of_a_halfspace_cone_match_cddlib(seed: int, d: int, m: int) -> None:
    """The extreme rays of {x : A x <= 0} are those cddlib finds, ray for ray."""
    A = -pointed_generators(seed, d, max(m, d)).T  # a pointed full-dimensional polar
    cone = PolyhedralCone.from_halfspaces(A)
    matrix = cdd.matrix_from_array(
        np.hstack([np.zeros((A.shape[0], 1)), -A]).tolist(), rep_type=cdd.RepType.INEQUALITY
    )
    generators = cdd.copy_generators(cdd.polyhedron_from_matrix(matrix))
    table = np.array(generators.array)
    rays = table[table[:, 0] == 0.0, 1:]  # the apex (1, 0, …) is listed as a vertex
    assert not generators.lin_set
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    assert cone.rays.shape[1] == rays.shape[0]
    for ray in rays:
        assert np.min(np.linalg.norm(cone.rays.T - ray, axis=1)) < 1e-8


@given(seed=seeds, d=dimensions)
def test_minkowski_sum_contains_sums_of_members(seed: int, d: int) -> None:
    """x1 + x2 lies in C1 ⊕ C2 for members x1, x2, and each summand lies in the sum."""
    first = PolyhedralCone.from_rays(pointed_generators(seed, d, 4))
    second = PolyhedralCone.from_rays(random_generators(seed + 7, d, 3))
    total = minkowski_sum(first, second)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        x1 = first.generators @ rng.uniform(size=first.generators.shape[1])
        x2 = second.generators @ rng.uniform(size=second.generators.shape[1])
        assert total.contains(x1 + x2)
    assert total.contains_cone(first) and total.contains_cone(second)


def test_sum_of_a_cone_and_its_opposite_is_its_span() -> None:
    """pos(R) ⊕ pos(-R) is the linear span of R."""
    generators = random_generators(3, 5, 3)
    total = minkowski_sum(
        PolyhedralCone.from_rays(generators), PolyhedralCone.from_rays(-generators)
    )
    assert total.lineality.shape == (5, 3)
    assert total.rays.shape == (5, 0)
    assert total.dimension == 3


@given(seed=seeds, d=dimensions, target=st.integers(min_value=1, max_value=6))
def test_image_contains_the_images_of_members(seed: int, d: int, target: int) -> None:
    """L x lies in L C for every x in C, and L maps each generator into the image."""
    cone = PolyhedralCone.from_rays(pointed_generators(seed, d, 5))
    L = np.random.default_rng(seed).normal(size=(target, d))
    image = cone.image(L)
    assert image.ambient_dimension == target
    rng = np.random.default_rng(seed + 2)
    for _ in range(5):
        assert image.contains(L @ (cone.generators @ rng.uniform(size=5)))


def test_image_by_a_projection_drops_a_coordinate() -> None:
    """Projecting the square pyramid onto (f_x, f_z) gives the wedge |f_x| <= μ f_z."""
    image = PolyhedralCone.from_rays(_square_pyramid(0.5)).image(np.array([[1.0, 0, 0], [0, 0, 1]]))
    assert image.rays.shape == (2, 2)
    assert image.contains(np.array([0.5, 1.0])) and not image.contains(np.array([0.51, 1.0]))


def test_a_single_ray_is_a_half_line_with_equality_pairs() -> None:
    """pos(r) in R³ is a half-line: 1 facet plus two equality pairs."""
    cone = PolyhedralCone.from_rays(np.array([[0.0], [0.0], [2.0]]))
    assert cone.dimension == 1
    assert cone.facets.shape == (1, 3) and cone.equalities.shape == (2, 3)
    assert cone.halfspaces.shape == (5, 3)
    assert cone.contains(np.array([0, 0, 5.0]))
    assert not cone.contains(np.array([0, 0, -1.0]))
    assert not cone.contains(np.array([1e-3, 0, 1.0]))


def test_coplanar_generators_give_a_planar_cone() -> None:
    """Forces in the plane y = 0 generate a 2-D cone with the equality y = 0."""
    cone = PolyhedralCone.from_rays(np.array([[1.0, 0, 1], [-1, 0, 1], [0, 0, 1]]).T)
    assert cone.dimension == 2
    assert cone.rays.shape == (3, 2)
    assert np.allclose(np.abs(cone.equalities), [[0, 1, 0]], rtol=0.0, atol=1e-12)
    assert cone.contains(np.array([0.5, 0, 1])) and not cone.contains(np.array([0, 0.1, 1]))


def test_duplicate_collinear_and_zero_generators_are_removed() -> None:
    """Repeated, scaled and zero columns leave the irredundant rays only."""
    r, s = np.array([1.0, 0, 1]), np.array([0.0, 1, 1])
    cone = PolyhedralCone.from_rays(np.column_stack([r, 3 * r, np.zeros(3), s, r, r + s]))
    assert cone.rays.shape == (3, 2)
    assert cone.dimension == 2


def test_generators_of_every_direction_give_the_whole_space() -> None:
    """pos(±e_i) is R^d: no facets, everything inside."""
    cone = PolyhedralCone.from_rays(np.hstack([np.eye(4), -np.eye(4)]))
    assert cone.is_whole_space() and not cone.is_pointed()
    assert cone.halfspaces.shape == (0, 4)
    assert cone.contains(np.array([-3.0, 1, 2, -5]))
    assert PolyhedralCone.from_halfspaces(np.zeros((0, 4))).is_whole_space()
    assert PolyhedralCone.from_halfspaces(np.zeros((2, 4))).is_whole_space()


def test_the_trivial_cone_contains_only_the_origin() -> None:
    """No generators (or zero ones) give {0}: 2d halfspaces, no rays."""
    for generators in (np.zeros((3, 0)), np.zeros((3, 2))):
        cone = PolyhedralCone.from_rays(generators)
        assert cone.is_trivial() and cone.dimension == 0
        assert cone.halfspaces.shape == (6, 3)
        assert cone.contains(np.zeros(3)) and not cone.contains(np.array([0, 0, 1e-3]))
    assert PolyhedralCone.from_halfspaces(np.vstack([np.eye(3), -np.eye(3)])).is_trivial()


def test_a_halfspace_has_a_lineality_of_codimension_one() -> None:
    """{x : x_3 >= 0} has a 2-D lineality space and one facet."""
    cone = PolyhedralCone.from_halfspaces(np.array([[0.0, 0, -1]]))
    assert cone.lineality.shape == (3, 2)
    assert cone.rays.shape == (3, 1)
    assert np.allclose(cone.rays[:, 0], [0, 0, 1], rtol=0.0, atol=1e-12)
    assert cone.contains(np.array([5.0, -7, 0.1])) and not cone.contains(np.array([0, 0, -0.1]))


def test_polar_of_the_polar_is_the_cone() -> None:
    """(C°)° = C, and C° = pos(Aᵀ)."""
    cone = PolyhedralCone.from_rays(pointed_generators(5, 4, 7))
    polar = cone.polar()
    assert polar.is_equal_to(PolyhedralCone.from_rays(cone.halfspaces.T))
    assert polar.polar().is_equal_to(cone)


def test_contains_points_agrees_with_contains() -> None:
    """The vectorised membership gives the single-vector answers."""
    cone = PolyhedralCone.from_rays(_square_pyramid(0.4))
    points = np.random.default_rng(0).normal(size=(50, 3))
    expected = [cone.contains(point) for point in points]
    assert list(cone.contains_points(points)) == expected


def test_bad_input_raises_named_errors() -> None:
    """Wrong shapes, nan entries and mismatched spaces raise with the argument's name."""
    with pytest.raises(ShapeError, match="R must have shape"):
        PolyhedralCone.from_rays(np.ones(3))
    with pytest.raises(GeometryError, match="finite"):
        PolyhedralCone.from_rays(np.array([[np.nan], [1.0]]))
    cone = PolyhedralCone.from_rays(_square_pyramid(0.5))
    with pytest.raises(ShapeError, match="contains_points"):
        cone.contains(np.ones((2, 3)))
    with pytest.raises(ShapeError, match="same space"):
        minkowski_sum(cone, PolyhedralCone.from_rays(np.ones((2, 1))))
    with pytest.raises(ShapeError, match="L must have shape"):
        cone.image(np.ones((2, 4)))
    with pytest.raises(GeometryError, match="at least one"):
        minkowski_sum()


def test_arrays_handed_out_are_read_only() -> None:
    """halfspaces, rays and generators cannot be modified in place."""
    cone = PolyhedralCone.from_rays(_square_pyramid(0.5))
    for array in (cone.halfspaces, cone.rays, cone.generators, cone.lineality):
        with pytest.raises(ValueError, match="read-only"):
            array[...] = 0.0


def _skew(p: np.ndarray) -> np.ndarray:
    return np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])


def test_wrench_cone_of_one_point_contact_is_three_dimensional_in_six() -> None:
    """A single contact point's wrenches (f, p × f) span 3 of 6 dimensions: 3 equality pairs."""
    point = np.array([0.1, -0.2, 0.0])
    edges = _square_pyramid(0.5)
    cone = PolyhedralCone.from_rays(np.vstack([edges, _skew(point) @ edges]))
    assert cone.dimension == 3 and cone.equalities.shape == (3, 6)
    assert cone.facets.shape == (4, 6) and cone.rays.shape == (6, 4)
    force = np.array([0.1, 0.2, 1.0])
    assert cone.contains(np.concatenate([force, np.cross(point, force)]))
    assert not cone.contains(
        np.concatenate([force, np.cross(point, force) + np.array([0, 0, 1e-3])])
    )


def test_rectangle_wrench_cone_has_sixteen_extreme_rays() -> None:
    """Four corners × four edges of a rectangle are all extreme; edge midpoints add none."""
    corners = [np.array([x, y, 0.0]) for x in (-0.1, 0.1) for y in (-0.05, 0.05)]
    midpoints = [np.array([0.0, y, 0.0]) for y in (-0.05, 0.05)]
    edges = _square_pyramid(0.7)
    blocks = [np.vstack([edges, _skew(p) @ edges]) for p in corners + midpoints]
    cone = PolyhedralCone.from_rays(np.hstack(blocks))
    assert cone.dimension == 6 and cone.is_pointed()
    assert cone.rays.shape == (6, 16)
    assert np.max(cone.halfspaces @ np.hstack(blocks)) <= 1e-9


def test_generators_containing_a_line_have_a_lineality_space() -> None:
    """pos(e1, -e1, e2 + e3) is a half-plane-times-line: lineality e1, one ray, in a 2-D span."""
    cone = PolyhedralCone.from_rays(np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 1.0]]).T)
    assert cone.lineality.shape == (3, 1)
    assert np.allclose(np.abs(cone.lineality[:, 0]), [1, 0, 0], rtol=0.0, atol=1e-12)
    assert cone.dimension == 2 and not cone.is_pointed()
    assert cone.contains(np.array([-5.0, 1.0, 1.0])) and not cone.contains(
        np.array([0, -1.0, -1.0])
    )
    assert PolyhedralCone.from_halfspaces(cone.halfspaces).is_equal_to(cone)


@pytest.mark.parametrize("mu", [1e-3, 1e3])
def test_very_narrow_and_very_wide_pyramids_keep_their_closed_form(mu: float) -> None:
    """μ = 1e-3 and μ = 1e3: the facets are still (±1, 0, -μ) and (0, ±1, -μ), normalised."""
    cone = PolyhedralCone.from_rays(_square_pyramid(mu))
    expected = np.array([[1, 0, -mu], [-1, 0, -mu], [0, 1, -mu], [0, -1, -mu]]) / np.hypot(1, mu)
    assert cone.halfspaces.shape == (4, 3)
    for row in expected:
        assert np.min(np.linalg.norm(cone.halfspaces - row, axis=1)) < 1e-9


def test_contains_tolerance_is_relative_to_the_vector_norm() -> None:
    """A vector 1e-10 rad outside a facet is inside at the default 1e-9 and outside at 1e-11."""
    cone = PolyhedralCone.from_rays(_square_pyramid(1.0))
    scale = 700.0
    x = scale * (
        np.array([1.0, 0.0, 1.0]) / np.sqrt(2) + 1e-10 * np.array([1.0, 0, -1]) / np.sqrt(2)
    )
    assert cone.contains(x)
    assert not cone.contains(x, tolerance=1e-11)


def test_nearly_coplanar_generators_raise_instead_of_guessing() -> None:
    """Forces 1e-8 off a plane are neither planar nor clearly 3-D: GeometryError names it."""
    generators = np.array([[1.0, 0, 0], [0, 1, 0], [-1, -1, 1e-8]]).T
    cone = PolyhedralCone.from_rays(generators)  # the conversion runs on first use
    with pytest.raises(GeometryError, match="numerically degenerate"):
        _ = cone.halfspaces
    flat = np.array([[1.0, 0, 0], [0, 1, 0], [-1, -1, 1e-13]]).T
    assert PolyhedralCone.from_rays(flat).dimension == 2
    assert (
        PolyhedralCone.from_rays(np.array([[1.0, 0, 0], [0, 1, 0], [-1, -1, 1e-3]]).T).dimension
        == 3
    )


def _cdd_description(generators: np.ndarray) -> tuple[np.ndarray, int]:
    """cddlib's H-form of pos(generators): rows A (A x ≤ 0, equalities as ± rows) and the
    number of independent equalities (d minus the cone's dimension), in exact arithmetic."""
    matrix = cdd.matrix_from_array(
        np.hstack([np.zeros((generators.shape[1], 1)), generators.T]).tolist(),
        rep_type=cdd.RepType.GENERATOR,
    )
    inequalities = cdd.copy_inequalities(cdd.polyhedron_from_matrix(matrix))
    rows = -np.array(inequalities.array, dtype=float).reshape(-1, generators.shape[0] + 1)[:, 1:]
    equalities = sorted(inequalities.lin_set)
    rows = np.vstack([rows, -rows[equalities]]) if equalities else rows
    norms = np.linalg.norm(rows, axis=1)
    return rows[norms > 0] / norms[norms > 0, None], len(equalities)


def _cdd_lineality(halfspaces: np.ndarray, dimension: int) -> int:
    """Dimension of the lineality space of {x : A x ≤ 0} by cddlib's V-form."""
    if halfspaces.shape[0] == 0:
        return dimension
    matrix = cdd.matrix_from_array(
        np.hstack([np.zeros((halfspaces.shape[0], 1)), -halfspaces]).tolist(),
        rep_type=cdd.RepType.INEQUALITY,
    )
    return len(cdd.copy_generators(cdd.polyhedron_from_matrix(matrix)).lin_set)


@given(seed=seeds, d=dimensions, k=counts, rank=st.integers(min_value=1, max_value=6))
def test_cones_with_lines_or_of_lower_dimension_match_cddlib(
    seed: int, d: int, k: int, rank: int
) -> None:
    """Any generators (lines, lower rank, the whole space): the same set as cddlib's H-form,
    the same dimension and the same lineality, where the round trip only checks itself."""
    generators = random_generators(seed, d, k, rank=min(rank, d))
    cone = PolyhedralCone.from_rays(generators)
    reference, equalities = _cdd_description(generators)
    assert cone.dimension == d - equalities
    assert cone.lineality.shape[1] == _cdd_lineality(reference, d)
    scale = np.linalg.norm(generators, axis=0)
    # ours ⊆ cddlib's: our irredundant generators satisfy every cddlib row
    ours = np.array(cone.irredundant_generators)
    if reference.size and ours.size:
        assert np.max(reference @ ours) <= 1e-9
    # cddlib's ⊆ ours: the given generators (cddlib's set) satisfy every row of ours
    if cone.halfspaces.size:
        assert np.max(cone.halfspaces @ (generators / scale)) <= 1e-9
    # ours ⊆ cddlib's as H-forms: each cddlib row is a non-negative combination of ours
    # (polar containment); the whole space has no row on either side
    assert (cone.halfspaces.size == 0) == (reference.size == 0)
    for row in reference:
        assert is_in_positive_hull(cone.halfspaces.T, row)
