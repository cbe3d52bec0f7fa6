"""Friction cones: the exact Coulomb cone (3.14) and its labelled pyramids."""

from __future__ import annotations

import math

import clarabel
import numpy as np
import pytest
from contact_reference import compute_halfspaces_with_cdd, contains_all
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy import sparse

from poise.contact.friction import FrictionCone, compute_friction_pyramid
from poise.errors import ContactError

mus = st.floats(min_value=0.05, max_value=3.0)
all_mus = st.one_of(st.just(0.0), st.floats(min_value=1e-3, max_value=1e3))  # [-] μ = 0 included
scales = st.sampled_from([1e-3, 1.0, 1e4])  # [N] force magnitudes from a gram to a tonne
edge_counts = st.integers(min_value=3, max_value=12)
directions = st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)).filter(
    lambda v: math.hypot(*v) > 1e-3
)


def _project_with_clarabel(mu: float, force: np.ndarray) -> np.ndarray:
    """Nearest point of the Coulomb cone by a second-order-cone program (Clarabel)."""
    # variables x (3); minimise ½‖x − f‖²; constraint (μ x_z, x_x, x_y) ∈ SOC
    P = sparse.csc_matrix(np.eye(3))
    q = -force
    A = sparse.csc_matrix(-np.array([[0.0, 0.0, mu], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
    b = np.zeros(3)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = 1e-12
    settings.tol_gap_rel = 1e-12
    settings.tol_feas = 1e-12
    solver = clarabel.DefaultSolver(P, q, A, b, [clarabel.SecondOrderConeT(3)], settings)
    return np.array(solver.solve().x)


@given(mu=mus, force=directions)
def test_distance_matches_a_second_order_cone_program(mu, force):
    """The closed-form distance and projection equal Clarabel's projection on the cone."""
    vector = np.array(force)
    cone = FrictionCone(mu)
    reference = _project_with_clarabel(mu, vector)
    # Clarabel at 1e-12 gaps meets the projection to ~5e-10 on forces of norm ≤ √3
    assert np.allclose(cone.project(vector), reference, rtol=0.0, atol=1e-8)
    assert cone.distance(vector) == pytest.approx(np.linalg.norm(vector - reference), abs=1e-8)


@given(mu=all_mus, force=directions, scale=scales)
def test_projection_is_the_moreau_decomposition(mu, force, scale):
    """f = p + q with p in the cone, q in its polar cone (μ ‖q_t‖ ≤ −q_z) and p ⟂ q.

    Moreau's theorem: this decomposition exists and is unique, and p is the nearest
    point of the cone, so the three conditions check the projection and the distance
    ‖q‖ without any solver, to round-off, for μ = 0 and μ up to 1e3 alike.
    """
    vector = np.array(force) * scale
    cone = FrictionCone(mu)
    nearest = cone.project(vector)
    rest = vector - nearest
    size = float(np.linalg.norm(vector))
    round_off = 1e-14 * max(1.0, mu) * size
    assert math.hypot(nearest[0], nearest[1]) <= mu * nearest[2] + round_off
    assert mu * math.hypot(rest[0], rest[1]) <= -rest[2] + round_off
    assert abs(float(nearest @ rest)) <= 1e-14 * max(1.0, mu) * size * size
    assert cone.distance(vector) == pytest.approx(
        float(np.linalg.norm(rest)), rel=1e-12, abs=round_off
    )


@given(mu=mus, force=directions)
def test_membership_is_the_distance_being_zero(mu, force):
    """A force is in the cone exactly when ‖f_t‖ ≤ μ f_z, i.e. its distance is zero."""
    vector = np.array(force)
    cone = FrictionCone(mu)
    margin = mu * vector[2] - math.hypot(vector[0], vector[1])
    assume(abs(margin) > 1e-8)
    assert cone.contains(vector) == (margin > 0.0)
    assert (cone.signed_distance(vector) >= 0.0) == (cone.distance(vector) == 0.0)


def test_signed_distance_inside_is_distance_to_the_boundary():
    """Inside, the signed distance is the distance to the generatrix: (μ z − r)/√(1+μ²)."""
    cone = FrictionCone(1.0)
    assert cone.signed_distance([0.0, 0.0, 1.0]) == pytest.approx(1.0 / math.sqrt(2.0), rel=1e-15)
    assert cone.signed_distance([0.0, 0.0, -2.0]) == pytest.approx(-2.0, rel=1e-15)
    assert FrictionCone(0.0).signed_distance([0.0, 0.0, 5.0]) == 0.0  # a ray has no interior


@settings(max_examples=60)
@given(
    mu=mus,
    height=st.floats(min_value=1e-3, max_value=10.0),
    share=st.floats(min_value=0.0, max_value=0.999),
    angle=st.floats(min_value=-math.pi, max_value=math.pi),
    seed=st.integers(min_value=0, max_value=2**31 - 1),
)
def test_signed_distance_inside_is_the_largest_ball_in_the_cone(mu, height, share, angle, seed):
    """Inside, every point within s of f is in the cone and a point 1.001 s away is not.

    f is drawn inside: ‖f_t‖ = share × μ f_z, on the axis included. The outward point
    is f moved along the normal of the generatrix through f's meridian, the cone's
    nearest boundary; the ball is probed on 200 random directions.
    """
    radial = share * mu * height
    vector = np.array([radial * math.cos(angle), radial * math.sin(angle), height])
    cone = FrictionCone(mu)
    depth = cone.signed_distance(vector)
    assert depth > 0.0
    rng = np.random.default_rng(seed)
    probes = rng.normal(size=(200, 3))
    probes /= np.linalg.norm(probes, axis=1, keepdims=True)
    for probe in vector + depth * (1.0 - 1e-9) * probes:
        assert math.hypot(probe[0], probe[1]) <= mu * probe[2]
    meridian = np.array([math.cos(angle), math.sin(angle)])
    outward = np.array([*meridian, -mu]) / math.sqrt(1.0 + mu * mu)
    beyond = vector + 1.001 * depth * outward
    assert math.hypot(beyond[0], beyond[1]) > mu * beyond[2]


@given(mu=mus, edges=edge_counts, force=directions)
def test_inner_pyramid_inside_exact_inside_outer(mu, edges, force):
    """inner ⊂ exact ⊂ outer: membership implications hold on random directions."""
    vector = np.array(force)
    exact = FrictionCone(mu)
    inner = compute_friction_pyramid(mu, edges, "inner")
    outer = compute_friction_pyramid(mu, edges, "outer")
    if inner.contains(vector):
        assert exact.contains(vector, tolerance=1e-9)
    if exact.contains(vector):
        assert outer.contains(vector, tolerance=1e-9)


@given(mu=mus, edges=edge_counts)
def test_edges_of_inner_lie_on_the_cone_and_faces_of_outer_touch_it(mu, edges):
    """Inner edges lie on the exact cone; outer faces are tangent to it."""
    inner = compute_friction_pyramid(mu, edges, "inner")
    for ray in inner.rays.T:
        assert math.hypot(ray[0], ray[1]) == pytest.approx(mu * ray[2], rel=1e-12)
    outer = compute_friction_pyramid(mu, edges, "outer")
    # The face normal's angle with the axis is the cone's: cos = μ/√(1+μ²) along z.
    assert np.allclose(-outer.halfspaces[:, 2], mu / math.sqrt(1.0 + mu * mu), rtol=0.0, atol=1e-12)


@given(mu=mus, edges=edge_counts, approximation=st.sampled_from(["inner", "outer"]))
def test_pyramid_v_and_h_forms_are_the_same_set(mu, edges, approximation):
    """Each ray satisfies every facet, and cddlib's H-form of the rays equals ours."""
    pyramid = compute_friction_pyramid(mu, edges, approximation)
    assert contains_all(pyramid.halfspaces, pyramid.rays)
    reference = compute_halfspaces_with_cdd(pyramid.rays)
    assert contains_all(reference, pyramid.rays)
    # Same facets: every cdd facet is one of ours (unit rows, same count).
    assert reference.shape == pyramid.halfspaces.shape
    assert np.allclose(np.max(reference @ pyramid.halfspaces.T, axis=1), 1.0, atol=1e-9, rtol=0.0)


def test_four_edge_pyramids_are_the_square_pyramids():
    """4 edges: inner is |f_x|,|f_y| ≤ (μ/√2) f_z, outer is |f_x|,|f_y| ≤ μ f_z."""
    mu = 0.6
    inner = compute_friction_pyramid(mu, 4, "inner")
    outer = compute_friction_pyramid(mu, 4, "outer")
    assert inner.contains([mu / math.sqrt(2.0), -mu / math.sqrt(2.0), 1.0])
    assert not inner.contains([mu / math.sqrt(2.0) * 1.001, 0.0, 1.0])
    assert outer.contains([mu, mu, 1.0])
    assert not outer.contains([mu * 1.001, 0.0, 1.0])
    assert outer.pyramid_mu / math.sqrt(2.0) == pytest.approx(mu, rel=1e-12)


def test_zero_friction_is_the_ray_of_pressure_forces():
    """μ = 0: the pyramid is the single ray (0, 0, 1) and its H-form forbids tangent forces."""
    pyramid = compute_friction_pyramid(0.0, 5, "inner")
    assert np.array_equal(pyramid.rays, [[0.0], [0.0], [1.0]])
    assert pyramid.contains([0.0, 0.0, 3.0])
    assert not pyramid.contains([1e-3, 0.0, 3.0])
    assert not pyramid.contains([0.0, 0.0, -1.0])
    assert FrictionCone(0.0).distance([3.0, 4.0, 1.0]) == pytest.approx(5.0, rel=1e-12)


def test_very_large_friction_tends_to_the_half_space():
    """μ = 1e8: nearly tangent forces are admitted, pulling forces are not, and facets stay unit."""
    pyramid = compute_friction_pyramid(1e8, 8, "inner")
    assert np.allclose(np.linalg.norm(pyramid.halfspaces, axis=1), 1.0, rtol=0.0, atol=1e-12)
    assert pyramid.contains([1.0, 0.5, 1e-6])
    assert not pyramid.contains([1.0, 0.0, -1e-6])
    assert FrictionCone(1e8).contains([1.0, 0.0, 1e-6])


@pytest.mark.parametrize(
    ("arguments", "fragment"),
    [
        ((-0.1, 4, "inner"), "mu must be a finite number ≥ 0"),
        ((math.nan, 4, "inner"), "mu must be a finite number ≥ 0"),
        ((0.5, 2, "inner"), "edges must be an integer ≥ 3"),
        ((0.5, 4.0, "inner"), "edges must be an integer ≥ 3"),
        ((0.5, 4, "middle"), "approximation must be 'inner' or 'outer'"),
    ],
)
def test_bad_pyramid_arguments_raise_contact_error(arguments, fragment):
    """μ < 0, NaN, fewer than 3 edges, an unknown label raise ContactError naming the argument."""
    with pytest.raises(ContactError, match=fragment):
        compute_friction_pyramid(*arguments)


def test_negative_friction_cone_raises():
    """FrictionCone(μ < 0) raises ContactError."""
    with pytest.raises(ContactError, match="mu"):
        FrictionCone(-1.0)


def test_a_pyramid_is_built_once_and_is_read_only():
    """The same (μ, edges, approximation) give the same frozen pyramid, arrays read-only."""
    first = compute_friction_pyramid(0.55, 7, "outer")
    assert compute_friction_pyramid(0.55, 7, "outer") is first
    assert not first.rays.flags.writeable and not first.halfspaces.flags.writeable
    with pytest.raises(ValueError):
        first.rays[0, 0] = 1.0
    assert compute_friction_pyramid(0.55, 7, "inner") is not first
