"""Least-norm contact forces for a wrench, inside the cones (ProxSuite QP, Clarabel SOCP)."""

from __future__ import annotations

import clarabel
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import sparse

from poise.balance.force_distribution import solve_force_distribution
from poise.contact import Contact, FrictionCone, Stance

CORNERS = [(-0.2, -0.1), (0.2, -0.1), (0.2, 0.1), (-0.2, 0.1)]


def _box(mu: float = 0.6) -> Stance:
    return Stance([Contact.point([x, y, 0.0], [0, 0, 1], mu) for x, y in CORNERS])


def _weight_wrench(com: np.ndarray, weight: float) -> np.ndarray:
    gravity = np.array([0.0, 0.0, -weight])
    return -np.concatenate([gravity, np.cross(com, gravity)])


@pytest.mark.parametrize("friction", ["pyramid", "exact"])
def test_a_vertical_load_matches_the_pseudo_inverse_solution(friction: str) -> None:
    """An off-centre vertical load: the least-norm forces are A⁺b, all pressing, both solvers."""
    com = np.array([0.07, -0.03, 0.9])
    wrench = _weight_wrench(com, 686.7)
    # independent reference: vertical forces f_z (4,) with Σ f = W, Σ y f = W y_c, Σ x f = W x_c
    A = np.array([[1.0] * 4, [y for _, y in CORNERS], [x for x, _ in CORNERS]])
    b = 686.7 * np.array([1.0, com[1], com[0]])
    expected = np.linalg.pinv(A) @ b
    assert np.all(expected > 0.0)
    distribution = solve_force_distribution(_box(), wrench, friction=friction)
    assert distribution.feasible
    by_point = {
        tuple(np.round(p[:2], 9)): f
        for p, f in zip(distribution.points, distribution.forces, strict=True)
    }
    found = np.array([by_point[(x, y)] for x, y in CORNERS])
    np.testing.assert_allclose(found[:, 2], expected, rtol=1e-7)
    np.testing.assert_allclose(found[:, :2], 0.0, atol=1e-7 * 686.7)
    assert distribution.compute_residual() <= 1e-6 * 686.7


def test_a_sideways_push_is_shared_equally_and_stays_in_the_cones() -> None:
    """A centred load and a 100 N ground push, taken 1 m up: each point takes a quarter."""
    # at (0, 0, 1) the push at ground level has the moment (0, 0, -1) × (100, 0, 0) = -100 e_y
    wrench = np.array([100.0, 0.0, 800.0, 0.0, -100.0, 0.0])
    distribution = solve_force_distribution(_box(), wrench, [0.0, 0.0, 1.0], friction="exact")
    assert distribution.feasible
    assert distribution.compute_residual() <= 1e-6 * 800.0
    cone = FrictionCone(0.6)
    for force in distribution.forces:
        assert cone.contains(force, tolerance=1e-6)
    np.testing.assert_allclose(distribution.forces, [[25.0, 0.0, 200.0]] * 4, atol=1e-4)


def test_exact_cones_need_no_more_force_than_the_inner_pyramid() -> None:
    """The inner pyramid is inside the exact cone, so its least norm is not smaller."""
    wrench = _weight_wrench(np.array([0.15, 0.05, 1.0]), 700.0) + np.array(
        [150.0, 80.0, 0, 0, 0, 0]
    )
    exact = solve_force_distribution(_box(), wrench, friction="exact")
    pyramid = solve_force_distribution(_box(), wrench, friction="pyramid", edges=4)
    assert exact.feasible and pyramid.feasible
    assert np.sum(exact.forces**2) <= np.sum(pyramid.forces**2) * (1.0 + 1e-6)


@pytest.mark.parametrize("friction", ["pyramid", "exact"])
def test_a_wrench_out_of_reach_is_an_answer(friction: str) -> None:
    """A CoM beyond the box's edge: no distribution, feasible is False, forces are zero."""
    distribution = solve_force_distribution(
        _box(), _weight_wrench(np.array([0.3, 0.0, 1.0]), 700.0), friction=friction
    )
    assert not distribution.feasible
    assert np.all(distribution.forces == 0.0)


def test_soft_finger_torsion_carries_a_vertical_moment() -> None:
    """A soft finger under a twist carries it as a free moment, within ξ f_z."""
    stance = Stance([Contact.soft_finger([0.0, 0.0, 0.0], [0, 0, 1], 0.5, 0.02)])
    wrench = np.array([0.0, 0.0, 100.0, 0.0, 0.0, 1.5])
    for friction in ("pyramid", "exact"):
        distribution = solve_force_distribution(stance, wrench, friction=friction)
        assert distribution.feasible, friction
        np.testing.assert_allclose(distribution.moments.sum(axis=0), [0, 0, 1.5], atol=1e-5)
        too_much = solve_force_distribution(stance, wrench * [1, 1, 1, 1, 1, 2], friction=friction)
        assert not too_much.feasible, friction


def _least_norm_with_clarabel(stance: Stance, wrench: np.ndarray, point: np.ndarray):
    """Independent QP: min ½ Σ ‖f_p‖² over point forces in 4-edge inner pyramids,
    |f·t|, |f·b| ≤ (μ/√2) f·n in each contact's frame (t, b, n), transmitting ``wrench``
    at ``point``. Clarabel on the forces themselves, not on the generators' weights."""
    points, frames, mus = [], [], []
    for contact in stance.contacts:
        for position in contact.points:
            points.append(position)
            frames.append(contact.frame.rotation)
            mus.append(contact.mu)
    count = len(points)
    equality = np.zeros((6, 3 * count))
    rows = []
    for index, (position, rotation, mu) in enumerate(zip(points, frames, mus, strict=True)):
        block = slice(3 * index, 3 * index + 3)
        x, y, z = np.asarray(position) - point
        equality[:3, block] = np.eye(3)
        equality[3:, block] = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
        tangent, bitangent, normal = rotation.T
        for axis in (tangent, bitangent):
            for sign in (1.0, -1.0):
                row = np.zeros(3 * count)
                row[block] = sign * axis - mu / np.sqrt(2.0) * normal
                rows.append(row)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-12
    A = sparse.csc_matrix(np.vstack([equality, np.array(rows)]))
    b = np.concatenate([wrench, np.zeros(len(rows))])
    cones = [clarabel.ZeroConeT(6), clarabel.NonnegativeConeT(len(rows))]
    P = sparse.csc_matrix(np.eye(3 * count))
    solution = clarabel.DefaultSolver(P, np.zeros(3 * count), A, b, cones, settings).solve()
    assert str(solution.status) == "Solved"
    return np.array(points), np.array(solution.x).reshape(count, 3)


@settings(max_examples=15, deadline=None)
@given(
    com_xy=st.tuples(st.floats(-0.15, 0.15), st.floats(-0.07, 0.07)),
    push=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
    mu=st.floats(0.3, 1.5),
    wall=st.booleans(),
)
def test_the_least_norm_forces_are_those_of_an_independent_qp(com_xy, push, mu, wall) -> None:
    """Random CoM, horizontal push and μ on the box (and a wall point): ProxSuite's forces
    equal Clarabel's least-norm forces to 1e-7 of the weight, point by point.

    Every case is feasible (push ≤ 0.2 W ≤ μ/√2 W at ground level, CoM over the box);
    the optimum of this strictly convex QP is unique, so the forces must agree."""
    contacts = [Contact.point([x, y, 0.0], [0, 0, 1], mu) for x, y in CORNERS]
    if wall:
        contacts.append(Contact.point([0.5, 0.0, 0.8], [-1.0, 0.0, 0.0], mu))
    stance = Stance(contacts)
    weight = 700.0  # [N]
    wrench = _weight_wrench(np.array([com_xy[0], com_xy[1], 0.9]), weight)
    wrench[:2] += weight * np.array(push)  # a horizontal push at the origin, supplied too
    distribution = solve_force_distribution(stance, wrench, friction="pyramid", edges=4)
    points, expected = _least_norm_with_clarabel(stance, wrench, np.zeros(3))
    assert distribution.feasible
    order = [
        int(np.argmin(np.linalg.norm(distribution.points - position, axis=1)))
        for position in points
    ]
    np.testing.assert_allclose(distribution.forces[order], expected, rtol=0.0, atol=1e-7 * weight)
