"""Nearly degenerate cones and polytopes: the V→H tolerance model, its guarantees, zero rows."""

from __future__ import annotations

import cdd
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import nnls
from scipy.spatial import ConvexHull

from poise.balance.analyze import analyze
from poise.contact import Contact, Stance
from poise.errors import GeometryError
from poise.geometry.cone import CONTAINMENT_TOLERANCE, PolyhedralCone
from poise.geometry.description import FACET_TOLERANCE, compute_cone_description
from poise.geometry.polytope import Polytope
from poise.model import build_mannequin

seeds = st.integers(min_value=0, max_value=2**31 - 1)
exponents = st.floats(min_value=-12.0, max_value=-6.0)
families = st.sampled_from(["wrench", "rectangle", "prism", "midpoints"])
# cddlib in floating point reports "numerical inconsistency" on, or misses facets of,
# the cones of several coplanar rectangles: it is the reference on the others only
cdd_families = st.sampled_from(["rectangle", "prism", "midpoints"])

OUTSIDE_DISTANCE = 1e-6  # [-] relative distance of the probe points beyond pos(R)


def _skew(p: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def _wrench_cone(seed: int, rectangles: int | None = None) -> np.ndarray:
    """Generators (6, 16k) of k = 1–3 coplanar rectangles (4 corners × 4 pyramid edges)."""
    rng = np.random.default_rng(seed)
    columns = []
    for _ in range(int(rng.integers(1, 4)) if rectangles is None else rectangles):
        centre = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 0.0])
        half = rng.uniform(0.03, 0.12, size=2)
        mu = rng.uniform(0.3, 1.0)
        for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
            corner = centre + np.array([sx * half[0], sy * half[1], 0.0])
            for ex, ey in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
                force = np.array([ex * mu, ey * mu, 1.0])
                columns.append(np.concatenate([force, _skew(corner) @ force]))
    return np.array(columns).T


def _prism(seed: int) -> np.ndarray:
    """Generators (v, 1) over the vertices v of a random box in 2–4 dimensions."""
    rng = np.random.default_rng(seed)
    dimension = int(rng.integers(2, 5))
    half = rng.uniform(0.2, 1.0, size=dimension)
    signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * dimension)).reshape(dimension, -1)
    return np.vstack([half[:, None] * signs, np.ones((1, signs.shape[1]))])


def _midpoints(seed: int) -> np.ndarray:
    """A random pointed cone plus the sums of adjacent generator pairs (on its facets)."""
    rng = np.random.default_rng(seed)
    dimension = int(rng.integers(3, 6))
    base = rng.normal(size=(dimension, dimension + 3))
    base[-1] = np.abs(base[-1]) + 1.0
    rays = PolyhedralCone.from_rays(base).rays
    sums = [rays[:, i] + rays[:, (i + 1) % rays.shape[1]] for i in range(rays.shape[1])]
    return np.hstack([rays, np.array(sums).T])


def _family(name: str, seed: int) -> np.ndarray:
    if name == "rectangle":
        return _wrench_cone(seed, rectangles=1)
    return {"wrench": _wrench_cone, "prism": _prism, "midpoints": _midpoints}[name](seed)


def _perturbed(generators: np.ndarray, seed: int, exponent: float) -> np.ndarray:
    """Each column moved by ``10**exponent`` of its norm in a random direction."""
    rng = np.random.default_rng(seed + 7)
    noise = rng.normal(size=generators.shape)
    noise /= np.linalg.norm(noise, axis=0)
    return generators + 10.0**exponent * np.linalg.norm(generators, axis=0) * noise


def _distance_to_positive_hull(R: np.ndarray, x: np.ndarray) -> float:
    """min over λ >= 0 of |R λ - x| (non-negative least squares)."""
    return float(nnls(R, x)[1]) if R.shape[1] else float(np.linalg.norm(x))


def _unit(columns: np.ndarray) -> np.ndarray:
    return columns / np.linalg.norm(columns, axis=0)


def _points_beyond_the_boundary(unit: np.ndarray, distance: float) -> np.ndarray:
    """Centroids of the boundary simplices of pos(unit), moved out by ``distance`` (n, d).

    Each boundary simplex of conv({0} ∪ unit) through the origin has a normal n valid
    for every generator, so its centroid c plus distance·|c|·n is at least that far from
    pos(unit) (the cone is pointed and full-dimensional in these families).
    """
    dimension = unit.shape[0]
    hull = ConvexHull(np.vstack([np.zeros((1, dimension)), unit.T]), qhull_options="QJ")
    through = np.any(hull.simplices == 0, axis=1)
    normals = hull.equations[through, :-1]
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    cloud = np.vstack([np.zeros((1, dimension)), unit.T])
    centroids = cloud[hull.simplices[through]].sum(axis=1) / (dimension - 1)
    scale = np.linalg.norm(centroids, axis=1, keepdims=True)
    return centroids + distance * scale * normals


def _cdd_facets(generators: np.ndarray) -> np.ndarray:
    """Unit facet normals of pos(generators) by cddlib (floating point)."""
    matrix = cdd.matrix_from_array(
        np.hstack([np.zeros((generators.shape[1], 1)), generators.T]).tolist(),
        rep_type=cdd.RepType.GENERATOR,
    )
    inequalities = np.array(cdd.copy_inequalities(cdd.polyhedron_from_matrix(matrix)).array)
    reference = -inequalities[:, 1:]
    return reference / np.linalg.norm(reference, axis=1, keepdims=True)


@given(family=families, seed=seeds, exponent=exponents)
def test_perturbed_cones_satisfy_the_stated_tolerance(
    family: str, seed: int, exponent: float
) -> None:
    """Perturbed by 1e-12…1e-6: facets valid to ε, generators in pos(rays) to ε, H-form tight."""
    generators = _perturbed(_family(family, seed), seed, exponent)
    unit = _unit(generators)
    description = compute_cone_description(generators)
    facets, rays = description.inequality_normals, description.rays
    assert float((facets @ unit).max()) <= FACET_TOLERANCE
    for column in unit.T:
        assert _distance_to_positive_hull(rays, column) <= FACET_TOLERANCE
    cone = PolyhedralCone.from_rays(generators)
    assert np.all(cone.contains_points(generators.T, CONTAINMENT_TOLERANCE))
    # tight: a point 1e-6 beyond any boundary simplex of pos(R) (Qhull, joggled) is outside
    outside = _points_beyond_the_boundary(unit, OUTSIDE_DISTANCE)
    assert not np.any(cone.contains_points(outside, CONTAINMENT_TOLERANCE))


@given(family=cdd_families, seed=seeds)
def test_unperturbed_cones_match_cddlib(family: str, seed: int) -> None:
    """Without perturbation the snapped facets are exactly cddlib's, row for row."""
    generators = _family(family, seed)
    cone = PolyhedralCone.from_rays(generators)
    reference = _cdd_facets(generators)
    assert cone.facets.shape == reference.shape
    for row in reference:
        assert np.min(np.linalg.norm(cone.facets - row, axis=1)) < 1e-8


@given(family=cdd_families, seed=seeds, exponent=st.floats(min_value=-12.0, max_value=-10.0))
def test_perturbations_below_the_tolerance_snap_to_the_unperturbed_facets(
    family: str, seed: int, exponent: float
) -> None:
    """Perturbed by at most ε/10: the facets are the unperturbed cone's (cddlib's), snapped.

    A facet carrying more generators than its dimension has them, once each is moved by
    δ, up to several δ off the hyperplane through the others (4δ for the corners of a
    rectangle, more for a cube's): snapping at ε recovers it for δ ≤ ε/10 on these
    families, not for every δ < ε (at δ = ε/3, 1 rectangle, 6 cones with generators on
    their facets in 300 keep a split facet). The refitted normal moves by the
    perturbation over the conditioning of the facet's generators: first order,
    |Δa| ≤ √k δ / σ with σ the (p − 1)-th singular value of its k unit generators."""
    generators = _family(family, seed)
    reference = _cdd_facets(generators)
    cone = PolyhedralCone.from_rays(_perturbed(generators, seed, exponent))
    assert cone.facets.shape == reference.shape
    unit = _unit(generators)
    for row in reference:
        on_facet = unit[:, np.abs(row @ unit) <= 1e-9]
        sigma = np.linalg.svd(on_facet, compute_uv=False)[generators.shape[0] - 2]
        bound = 2.0 * np.sqrt(on_facet.shape[1]) * 10.0**exponent / sigma + 1e-10
        assert np.min(np.linalg.norm(cone.facets - row, axis=1)) <= bound


@given(seed=seeds, exponent=exponents)
def test_perturbed_polytopes_keep_their_points_inside(seed: int, exponent: float) -> None:
    """A perturbed box and its facet midpoints: every point inside, every point in conv(V)."""
    rng = np.random.default_rng(seed)
    dimension = int(rng.integers(2, 5))
    half = rng.uniform(0.2, 1.0, size=dimension)
    signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * dimension)).reshape(dimension, -1)
    corners = half[:, None] * signs
    middles = np.vstack([np.eye(dimension) * half, -np.eye(dimension) * half]).T
    points = np.hstack([corners, middles]).T + rng.uniform(-2, 2, size=dimension)
    points = points + 10.0**exponent * rng.normal(size=points.shape)
    polytope = Polytope.from_vertices(points)
    extent = float(np.max(np.linalg.norm(points - points.mean(axis=0), axis=1)))
    assert polytope.dimension == dimension
    assert np.all(polytope.contains_points(points, 2 * FACET_TOLERANCE * extent))
    weight = 1e3  # [-] enforces Σλ = 1 in the least squares
    hull = np.vstack([polytope.vertices.T, np.full(polytope.vertices.shape[0], weight)])
    for point in points:
        assert _distance_to_positive_hull(hull, np.append(point, weight)) <= 2e-9 * extent
    rebuilt = Polytope.from_halfspaces(polytope.halfspaces, polytope.offsets)
    assert np.all(polytope.contains_points(rebuilt.vertices, 1e-8 * extent))


def test_coplanar_feet_tilted_by_1e_7_give_a_valid_cone() -> None:
    """Two rectangles tilted 1e-7 rad and raised 3e-7 m apart: a cone valid to ε, no error."""
    flat = _wrench_cone(3)
    tilt = pin.exp3(np.array([1e-7, -0.5e-7, 0.0]))
    moved = flat.copy()
    half = flat.shape[1] // 2
    forces, moments = flat[:3, half:], flat[3:, half:]
    lever = np.array([0.0, 0.0, 3e-7])
    moved[:3, half:] = tilt @ forces
    moved[3:, half:] = tilt @ moments + _skew(lever) @ (tilt @ forces)
    description = compute_cone_description(moved)
    assert float((description.inequality_normals @ _unit(moved)).max()) <= FACET_TOLERANCE


def test_nearly_flat_cone_without_a_pointed_certificate_raises_with_the_fix() -> None:
    """Forces 1e-8 off a plane that they positively span: ill-posed, the message says what to do."""
    generators = np.array([[1.0, 0, 0], [0, 1, 0], [-1, -1, 1e-8]]).T
    with pytest.raises(GeometryError, match="project them onto the 2 leading"):
        compute_cone_description(generators)


def test_nearly_flat_pointed_cone_is_computed_exactly() -> None:
    """A pointed cone 1e-8 thick is not ambiguous: it is computed in full, valid to ε."""
    generators = np.array([[1.0, 0, 1e-8], [0, 1, -1e-8], [1, 1, 0], [1, 0.2, 2e-8]]).T
    cone = PolyhedralCone.from_rays(generators)
    assert cone.dimension == 3
    assert float((cone.facets @ _unit(generators)).max()) <= FACET_TOLERANCE
    assert np.all(cone.contains_points(generators.T))


# ---------------------------------------------------------------- zero rows in A x <= b
SQUARE_A = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
SQUARE_B = np.ones(4)


@pytest.mark.parametrize("offset", [-1e-17, 0.0, 1e-17, 5.0])
def test_a_near_zero_row_with_non_negative_slack_is_redundant(offset: float) -> None:
    """Row (5e-17, -3e-17) with b ≥ -tolerance: the unit square's four vertices, nothing else."""
    A = np.vstack([SQUARE_A, [5e-17, -3e-17]])
    b = np.append(SQUARE_B, offset)
    square = Polytope.from_halfspaces(A, b)
    assert square.vertices.shape == (4, 2)
    np.testing.assert_allclose(np.sort(np.abs(square.vertices), axis=0), np.ones((4, 2)))


@pytest.mark.parametrize("row", [[0.0, 0.0], [5e-17, -3e-17]])
def test_a_zero_row_with_a_negative_offset_makes_the_set_empty(row: list[float]) -> None:
    """0·x <= -1: the empty polytope, whatever the other rows."""
    polytope = Polytope.from_halfspaces(np.vstack([SQUARE_A, row]), np.append(SQUARE_B, -1.0))
    assert polytope.is_empty()


def test_zero_row_tolerance_is_relative_to_the_largest_row() -> None:
    """Rows scaled by 1e6: a row of norm 1e-11 is still zero, and b = -1e-4 is within tolerance."""
    A = 1e6 * np.vstack([SQUARE_A, [1e-17, 0.0]])
    b = 1e6 * np.append(SQUARE_B, -1e-16)
    assert Polytope.from_halfspaces(A, b).vertices.shape == (4, 2)
    assert Polytope.from_halfspaces(A, np.append(1e6 * SQUARE_B, -1e-2)).is_empty()


def test_section_of_a_wrench_cone_with_rows_orthogonal_to_the_plane() -> None:
    """A (f_x, τ_y) section of a two-feet cone: keeping the orthogonal rows changes nothing."""
    cone = PolyhedralCone.from_rays(_wrench_cone(11))
    A = np.asarray(cone.halfspaces)
    basis = np.zeros((6, 2))
    basis[0, 0] = basis[4, 1] = 1.0
    generators = _wrench_cone(11)
    point = 700.0 * generators.mean(axis=1) / generators[2].mean()  # [N, N·m], inside
    projected, slack = A @ basis, -A @ point
    box = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    extent = 2000.0  # [N], [N·m]
    full = Polytope.from_halfspaces(
        np.vstack([projected, box]), np.concatenate([slack, np.full(4, extent)])
    )
    parallel = np.linalg.norm(projected, axis=1) <= 1e-9
    reduced = Polytope.from_halfspaces(
        np.vstack([projected[~parallel], box]),
        np.concatenate([slack[~parallel], np.full(4, extent)]),
    )
    assert parallel.any()
    assert full.vertices.shape == reduced.vertices.shape
    assert full.vertices.shape[0] >= 3
    for vertex in reduced.vertices:
        assert np.min(np.linalg.norm(full.vertices - vertex, axis=1)) <= 1e-6


# ---------------------------------------------------------------- the simulated stance
@pytest.fixture(scope="module")
def mannequin():  # type: ignore[no-untyped-def]
    """A 1.75 m, 75 kg male mannequin."""
    return build_mannequin(1.75, 75.0, "male")


def _drifted_standing(mannequin) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Standing posture moved as in a simulated reach: 3e-7 m, 1e-7 rad, three leg joints."""
    model = mannequin.model
    q = np.array(mannequin.posture("standing"), dtype=float)
    q[:3] += 3e-7 * np.array([1.0, -0.5, 0.2])  # [m]
    base = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
    turned = pin.Quaternion(base @ pin.exp3(1e-7 * np.array([0.3, 1.0, -0.2])))  # [rad]
    q[3:7] = [turned.x, turned.y, turned.z, turned.w]
    for name, delta in (
        ("l_hip_abduction", 1e-7),
        ("r_hip_flexion", -1e-7),
        ("r_knee_flexion", -1e-7),
    ):  # [rad]
        q[model.joints[model.getJointId(name)].idx_q] += delta
    return q


def test_standing_with_soles_drifted_by_1e_7_returns_every_section(mannequin) -> None:  # type: ignore[no-untyped-def]
    """Soles tilted ~1e-7 rad, moved ~3e-7 m: analyze answers with every section of standing."""
    stance = Stance([Contact.at_site(mannequin, site, 0.7) for site in ("l_sole", "r_sole")])
    standing = analyze(stance, mannequin=mannequin, configuration=mannequin.posture("standing"))
    drifted = analyze(stance, mannequin=mannequin, configuration=_drifted_standing(mannequin))
    assert set(drifted.sections) == set(standing.sections)
    assert drifted.statically_balanced == standing.statically_balanced
    assert drifted.com_margin == pytest.approx(standing.com_margin, abs=1e-6)
    for name in ("residual_radius", "invariant_residual_radius"):
        assert drifted.sections[name] is not None
