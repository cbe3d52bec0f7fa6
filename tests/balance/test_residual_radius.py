"""Residual radius: moment origin, length scale, invariant and body-metric versions (§3.6.4)."""

from __future__ import annotations

import numpy as np
import pytest
from balance_reference import compute_cdd_radius
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial.transform import Rotation

from poise import balance
from poise.contact import Contact, Stance
from poise.contact.frame import compute_wrench_rotation, compute_wrench_transport
from poise.errors import ModelError

MASS = 12.0  # [kg]
WEIGHT = MASS * 9.81  # [N]
CORNERS = [(0.2, 0.15), (-0.2, 0.15), (-0.2, -0.15), (0.2, -0.15)]


def _box(mu: float = 0.7) -> Stance:
    return Stance([Contact.point((x, y, 0.0), (0, 0, 1), mu) for x, y in CORNERS])


def _rest_wrench(com: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Contact wrench that holds the weight of a body at rest, at ``point``."""
    force = np.array([0.0, 0.0, WEIGHT])
    return np.concatenate([force, np.cross(com - point, force)])


def _shoot(generators: np.ndarray, start: np.ndarray, direction: np.ndarray) -> float:
    """Independent LP: max t such that start + t direction = G λ, λ ≥ 0."""
    count = generators.shape[1]
    matrix = np.hstack([generators, -direction[:, None]])
    cost = np.zeros(count + 1)
    cost[-1] = -1.0
    result = linprog(cost, A_eq=matrix, b_eq=start, bounds=(0, None), method="highs")
    assert result.status == 0
    return float(result.x[-1])


def _inside(generators: np.ndarray, wrench: np.ndarray) -> bool:
    result = linprog(
        np.zeros(generators.shape[1]),
        A_eq=generators,
        b_eq=wrench,
        bounds=(0, None),
        method="highs",
    )
    return bool(result.status == 0)


def test_single_point_contact_has_no_residual_ball():
    """A single point contact's cone has no interior in 6-D: the radius is 0."""
    stance = Stance([Contact.point((0, 0, 0), (0, 0, 1), 0.8)])
    point = np.array([0.0, 0.0, 1.0])
    wrench = _rest_wrench(np.array([0.0, 0.0, 1.0]), point)
    assert balance.residual_radius(stance, wrench, point) == 0.0
    assert balance.compute_residual_radius(stance, wrench, point).contains_wrench


def test_box_on_four_points_has_a_positive_radius():
    """A box resting on four frictional points: the radius is cddlib's nearest-facet distance."""
    com = np.array([0.0, 0.0, 0.3])
    wrench = _rest_wrench(com, com)
    radius = balance.residual_radius(_box(), wrench, com)
    generators = _box().compute_generators(com, None, "inner").wrench_generators
    assert radius > 1.0
    assert radius == pytest.approx(compute_cdd_radius(generators, wrench, 1.0), rel=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    com_xy=st.tuples(st.floats(-0.25, 0.25), st.floats(-0.2, 0.2)),
    height=st.floats(0.05, 1.5),
    mu=st.floats(0.05, 2.0),
    length_scale=st.floats(0.05, 2.0),
    offset=st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)),
)
def test_radius_is_the_nearest_cdd_facet_for_any_equilibrium(
    com_xy, height, mu, length_scale, offset
):
    """Any CoM (inside or beyond the box), μ, L and origin: r = max(0, cddlib's distance).

    CoMs beyond the corners reach the zero-radius side; low μ makes sliding the limit.
    """
    stance = _box(mu)
    com = np.array([com_xy[0], com_xy[1], height])
    point = com + np.array(offset)
    wrench = _rest_wrench(com, point)
    generators = stance.compute_generators(point, None, "inner").wrench_generators
    expected = compute_cdd_radius(generators, wrench, length_scale)
    result = balance.compute_residual_radius(stance, wrench, point, length_scale)
    assert result.contains_wrench == (expected >= -1e-9 * WEIGHT)
    if abs(expected) > 1e-9 * WEIGHT:
        assert result.radius == pytest.approx(max(0.0, expected), rel=1e-9, abs=1e-9)
    else:
        assert result.radius <= 1e-8


@pytest.mark.parametrize("length_scale", [1.0, 0.25])
def test_radius_matches_brute_force_ray_shots_from_both_sides(length_scale):
    """No random ray is shorter than r, the ball at 0.99 r is inside, the nearest shot is r."""
    stance = _box()
    com = np.array([0.05, -0.02, 0.4])
    wrench = _rest_wrench(com, com)
    result = balance.compute_residual_radius(stance, wrench, com, length_scale)
    radius = result.radius
    generators = stance.compute_generators(com, None, "inner").wrench_generators
    unscale = np.diag([1.0, 1.0, 1.0, length_scale, length_scale, length_scale])
    rng = np.random.default_rng(5)
    directions = rng.normal(size=(120, 6))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    shots = [_shoot(generators, wrench, unscale @ u) for u in directions]
    assert min(shots) >= radius * (1.0 - 1e-7)
    for u in directions[:30]:
        assert _inside(generators, wrench + 0.99 * radius * (unscale @ u))
    nearest = result.nearest_boundary_direction
    assert np.linalg.norm(np.linalg.solve(unscale, nearest)) == pytest.approx(1.0, rel=1e-12)
    assert _shoot(generators, wrench, nearest) == pytest.approx(radius, rel=1e-6)
    assert not _inside(generators, wrench + 1.01 * radius * nearest)


def test_radius_changes_with_the_moment_origin_and_the_length_scale():
    """The same equilibrium gives different radii at another moment origin or length scale."""
    stance = _box()
    com = np.array([0.05, 0.0, 0.4])
    at_com = balance.residual_radius(stance, _rest_wrench(com, com), com)
    ground = np.array([0.05, 0.0, 0.0])
    at_ground = balance.residual_radius(stance, _rest_wrench(com, ground), ground)
    scaled = balance.residual_radius(stance, _rest_wrench(com, com), com, length_scale=0.1)
    assert abs(at_com - at_ground) > 1e-3 * at_com
    assert abs(at_com - scaled) > 1e-3 * at_com


def test_unbalanced_wrench_has_zero_radius():
    """An equilibrium wrench outside the set (CoM beyond the support) has radius 0, flagged."""
    com = np.array([0.5, 0.0, 0.4])
    result = balance.compute_residual_radius(_box(), _rest_wrench(com, com), com)
    assert result.radius == 0.0 and not result.contains_wrench


@settings(max_examples=20)
@given(
    angles=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    translation=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    length_scale=st.floats(0.05, 2.0),
)
def test_invariant_radius_does_not_change_under_a_rigid_motion(angles, translation, length_scale):
    """Moving the whole scene rigidly, or the input point, leaves the invariant radius equal."""
    rotation = Rotation.from_euler("zyx", angles).as_matrix()
    offset = np.array(translation)
    stance = _box(0.6)
    com = np.array([0.03, 0.01, 0.35])
    point = np.array([0.3, -0.2, 0.1])
    wrench = _rest_wrench(com, point)
    reference = balance.invariant_residual_radius(stance, wrench, point, length_scale).radius
    moved_point = rotation @ point + offset
    moved_wrench = compute_wrench_rotation(rotation) @ wrench
    moved = balance.invariant_residual_radius(
        stance.moved(rotation, offset), moved_wrench, moved_point, length_scale
    ).radius
    other = compute_wrench_transport(point, com) @ wrench
    elsewhere = balance.invariant_residual_radius(stance, other, com, length_scale).radius
    assert reference > 0.0
    assert moved == pytest.approx(reference, rel=1e-7)
    assert elsewhere == pytest.approx(reference, rel=1e-7)


def test_invariant_radius_is_the_least_over_origins_in_the_contact_hull():
    """Sampled origins inside the contacts' hull never give a smaller radius than the invariant."""
    stance = _box(0.6)
    com = np.array([0.03, 0.01, 0.35])
    wrench = _rest_wrench(com, com)
    invariant = balance.invariant_residual_radius(stance, wrench, com, 0.5).radius
    rng = np.random.default_rng(11)
    points = stance.compute_contact_points()
    # the least over the hull is reached at a contact point (module docstring): that
    # least, each origin's radius from cddlib's facets at that origin, is the invariant
    at_corners = []
    for origin in points:
        generators = stance.compute_generators(origin, None, "inner").wrench_generators
        at_corners.append(
            compute_cdd_radius(generators, compute_wrench_transport(com, origin) @ wrench, 0.5)
        )
    assert invariant == pytest.approx(min(at_corners), rel=1e-12)
    for weights in rng.dirichlet(np.ones(len(points)), size=50):
        origin = weights @ points
        moved = compute_wrench_transport(com, origin) @ wrench
        assert balance.residual_radius(stance, moved, origin, 0.5) >= invariant * (1 - 1e-9)


def test_body_metric_of_an_isotropic_body_is_the_radius_of_gyration_scale():
    """With I = m k² I₃ the body metric equals the length scale k at the CoM."""
    stance = _box()
    com = np.array([0.02, 0.0, 0.3])
    gyration = 0.17  # [m]
    inertia = MASS * gyration**2 * np.eye(3)
    assert balance.compute_radius_of_gyration(MASS, inertia) == pytest.approx(gyration, rel=1e-12)
    point = np.zeros(3)
    body = balance.body_metric_residual_radius(
        stance, _rest_wrench(com, point), point, MASS, com, inertia
    )
    expected = balance.residual_radius(stance, _rest_wrench(com, com), com, gyration)
    assert body.radius == pytest.approx(expected, rel=1e-9)


def test_body_metric_is_invariant_under_a_rigid_motion():
    """Rotating and moving the scene with the inertia leaves the body-metric radius equal."""
    stance = _box()
    com = np.array([0.02, 0.0, 0.3])
    inertia = np.diag([0.4, 0.3, 0.1])
    rotation = Rotation.from_euler("xyz", [0.3, -0.5, 1.2]).as_matrix()
    offset = np.array([1.0, -2.0, 0.5])
    wrench = _rest_wrench(com, com)
    first = balance.body_metric_residual_radius(stance, wrench, com, MASS, com, inertia).radius
    second = balance.body_metric_residual_radius(
        stance.moved(rotation, offset),
        compute_wrench_rotation(rotation) @ wrench,
        rotation @ com + offset,
        MASS,
        rotation @ com + offset,
        rotation @ inertia @ rotation.T,
    ).radius
    assert second == pytest.approx(first, rel=1e-9)


def test_nonpositive_length_scale_is_refused():
    """A length scale of 0 raises ModelError naming length_scale."""
    com = np.array([0.0, 0.0, 0.3])
    with pytest.raises(ModelError, match="length_scale"):
        balance.residual_radius(_box(), _rest_wrench(com, com), com, length_scale=0.0)


@settings(max_examples=30)
@given(
    com_xy=st.tuples(st.floats(-0.1, 0.1), st.floats(-0.07, 0.07)),
    shift=st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.3, 1.0)),
    length_scale=st.floats(0.05, 0.5),
)
def test_radius_depends_on_origin_and_length_scale(com_xy, shift, length_scale):
    """When tipping limits (ample friction), moving the origin or changing L changes r."""
    stance = _box(2.0)
    com = np.array([com_xy[0], com_xy[1], 0.4])
    reference = balance.residual_radius(stance, _rest_wrench(com, com), com)
    origin = com + np.array(shift)
    moved = balance.residual_radius(stance, _rest_wrench(com, origin), origin)
    scaled = balance.residual_radius(stance, _rest_wrench(com, com), com, length_scale)
    assert reference > 0.0
    assert abs(moved - reference) > 1e-6 * reference
    assert abs(scaled - reference) > 1e-6 * reference
