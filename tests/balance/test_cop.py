"""Centre of pressure from contact forces and wrenches (3.33–3.37)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial import Delaunay
from scipy.spatial.transform import Rotation

from poise.balance.cop import compute_cop, compute_cop_of_point_forces, compute_total_wrench
from poise.errors import ContactError, ShapeError


def test_the_cop_of_a_pure_normal_force_is_its_point() -> None:
    """One vertical force on the ground has its point of application as CoP."""
    cop = compute_cop_of_point_forces([[0.3, -0.2, 0.0]], [[0.0, 0.0, 500.0]])
    np.testing.assert_allclose(cop, [0.3, -0.2, 0.0], atol=1e-15)


def test_two_forces_give_the_weighted_mean_of_eq_3_36() -> None:
    """Two vertical forces of 100 N and 300 N put the CoP three quarters of the way."""
    cop = compute_cop_of_point_forces(
        [[0.0, 0.0, 0.0], [0.4, 0.8, 0.0]], [[0.0, 0.0, 100.0], [0.0, 0.0, 300.0]]
    )
    np.testing.assert_allclose(cop, [0.3, 0.6, 0.0], atol=1e-15)


def test_a_force_plate_wrench_gives_eq_3_37() -> None:
    """With the plate origin as reference, x = -m_y / f_z and y = m_x / f_z."""
    wrench = np.array([12.0, -5.0, 700.0, 35.0, -14.0, 3.0])
    cop = compute_cop(wrench, reference_point=[0.0, 0.0, 0.0])
    np.testing.assert_allclose(cop, [14.0 / 700.0, 35.0 / 700.0, 0.0], atol=1e-15)


def test_a_plate_origin_below_its_surface_is_transported_to_the_surface() -> None:
    """A wrench measured at an origin 4 cm below the surface gives the surface CoP."""
    force = np.array([50.0, 20.0, 600.0])
    point = np.array([0.12, -0.07, 0.0])
    below = np.array([0.0, 0.0, -0.04])
    # the same point force, its moment taken at the plate's sensor origin
    wrench = np.concatenate([force, np.cross(point - below, force)])
    cop = compute_cop(wrench, reference_point=below)
    np.testing.assert_allclose(cop, point, atol=1e-14)


def test_a_wall_plane_cop_lies_on_the_wall() -> None:
    """Forces on a vertical wall x = 1 have their CoP on that wall, at their weighted mean."""
    points = [[1.0, 0.0, 1.0], [1.0, 0.4, 1.6]]
    forces = [[-100.0, 5.0, 10.0], [-300.0, -2.0, 30.0]]
    cop = compute_cop_of_point_forces(points, forces, [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0])
    np.testing.assert_allclose(cop, [1.0, 0.3, 1.45], atol=1e-14)


def test_the_total_wrench_transports_moments() -> None:
    """The total wrench at a point sums forces and their moments about it."""
    wrench = compute_total_wrench([[1.0, 0.0, 0.0]], [[0.0, 0.0, 10.0]], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(wrench, [0.0, 0.0, 10.0, 0.0, -10.0, 0.0])


def test_no_pressure_means_no_cop_and_a_named_error() -> None:
    """A force pulling away from the plane has no CoP; the error names the normal force."""
    with pytest.raises(ContactError, match="normal force"):
        compute_cop_of_point_forces([[0.0, 0.0, 0.0]], [[0.0, 0.0, -1.0]])
    with pytest.raises(ShapeError, match="forces must have the shape of points"):
        compute_cop_of_point_forces([[0.0, 0.0, 0.0]], [[0.0, 0.0, 1.0, 2.0]])
    with pytest.raises(ContactError, match="plane_normal"):
        compute_cop([0, 0, 1, 0, 0, 0], [0, 0, 0], plane_normal=[0, 0, 0])


coordinates = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)


@given(
    st.lists(st.tuples(coordinates, coordinates), min_size=3, max_size=8),
    st.lists(st.floats(min_value=1.0, max_value=1000.0), min_size=8, max_size=8),
    st.lists(st.tuples(coordinates, coordinates), min_size=8, max_size=8),
)
def test_the_cop_lies_in_the_convex_hull_of_the_contacts(
    planar: list[tuple[float, float]],
    normal_forces: list[float],
    tangential: list[tuple[float, float]],
) -> None:
    """Pressing forces at ground points (any friction) have their CoP in the points' hull."""
    points = np.array([[x, y, 0.0] for x, y in planar])
    count = len(points)
    forces = np.array(
        [
            [0.8 * fz * tx, 0.8 * fz * ty, fz]
            for fz, (tx, ty) in zip(normal_forces[:count], tangential[:count], strict=False)
        ]
    )
    cop = compute_cop_of_point_forces(points, forces)
    assert cop[2] == 0.0
    spread = np.ptp(points[:, :2], axis=0)
    if np.linalg.matrix_rank(points[:, :2] - points[0, :2], tol=1e-6) < 2 or min(spread) < 1e-3:
        # a degenerate hull: the CoP is on the segment between the extreme points
        lower, upper = points[:, :2].min(axis=0), points[:, :2].max(axis=0)
        assert np.all(cop[:2] >= lower - 1e-9) and np.all(cop[:2] <= upper + 1e-9)
        return
    hull = Delaunay(points[:, :2])
    # the CoP is in the hull up to rounding: test it and its tiny shrink toward the centroid
    centroid = points[:, :2].mean(axis=0)
    shrunk = centroid + (1.0 - 1e-9) * (cop[:2] - centroid)
    assert hull.find_simplex(shrunk) >= 0


def _is_convex_combination(points: np.ndarray, target: np.ndarray, slack: float) -> bool:
    """Independent LP: target = Σ w_i p_i within ``slack`` [m] per axis, w ≥ 0, Σ w = 1."""
    count = points.shape[0]
    equality = np.ones((1, count))
    result = linprog(
        np.zeros(count),
        A_ub=np.vstack([points.T, -points.T]),
        b_ub=np.concatenate([target + slack, -target + slack]),
        A_eq=equality,
        b_eq=[1.0],
        bounds=[(0.0, None)] * count,
        method="highs",
    )
    return bool(result.status == 0)


@st.composite
def pressing_forces_on_a_plane(draw: st.DrawFn):
    """1-6 points on a plane of any orientation, collinear or repeated ones included, and
    forces pressing on it (positive normal part, tangential part up to 2 × the normal)."""
    rng = np.random.default_rng(draw(st.integers(min_value=0, max_value=2**31 - 1)))
    rotation = Rotation.random(random_state=rng).as_matrix()
    origin = rng.uniform(-2.0, 2.0, size=3)
    count = draw(st.integers(min_value=1, max_value=6))
    layout = draw(st.sampled_from(["spread", "collinear", "repeated"]))
    planar = rng.uniform(-0.5, 0.5, size=(count, 2))
    if layout == "collinear":
        planar = np.outer(rng.uniform(-0.5, 0.5, size=count), rng.normal(size=2))
    elif layout == "repeated":
        planar[count // 2 :] = planar[0]
    points = origin + np.column_stack([planar, np.zeros(count)]) @ rotation.T
    local = np.column_stack(
        [rng.uniform(-2.0, 2.0, size=(count, 2)), np.exp(rng.uniform(-3.0, 3.0, size=count))]
    )
    local[:, :2] *= local[:, 2:]
    forces = local @ rotation.T
    return points, forces, origin, rotation[:, 2]


@settings(max_examples=60, deadline=None)
@given(pressing_forces_on_a_plane())
def test_the_cop_on_any_plane_is_in_the_hull_and_cancels_the_tangential_moment(case) -> None:
    """On a plane of any orientation, degenerate point sets included, the CoP is on the
    plane, a convex combination of the points (LP), and the moment about it is along n."""
    points, forces, origin, normal = case
    cop = compute_cop_of_point_forces(points, forces, origin, normal)
    size = 1.0 + float(np.max(np.abs(points)))
    assert abs(float(normal @ (cop - origin))) <= 1e-14 * size
    assert _is_convex_combination(points, cop, 1e-12 * size)
    moment = np.cross(points - cop, forces).sum(axis=0)  # (3.34) about the CoP, by hand
    scale = size * float(np.sum(np.linalg.norm(forces, axis=1)))  # [N·m] moments' magnitude
    assert np.linalg.norm(np.cross(normal, moment)) <= 1e-14 * scale


@settings(max_examples=30, deadline=None)
@given(pressing_forces_on_a_plane(), st.integers(min_value=0, max_value=2**31 - 1))
def test_the_cop_moves_with_a_rigid_motion_of_the_scene(case, seed) -> None:
    """Rotating and moving points, forces and plane together moves the CoP the same way."""
    points, forces, origin, normal = case
    rng = np.random.default_rng(seed)
    rotation = Rotation.random(random_state=rng).as_matrix()
    shift = rng.uniform(-3.0, 3.0, size=3)
    cop = compute_cop_of_point_forces(points, forces, origin, normal)
    moved = compute_cop_of_point_forces(
        points @ rotation.T + shift,
        forces @ rotation.T,
        rotation @ origin + shift,
        rotation @ normal,
    )
    size = 1.0 + float(np.max(np.abs(points))) + float(np.max(np.abs(shift)))
    np.testing.assert_allclose(moved, rotation @ cop + shift, rtol=0.0, atol=1e-13 * size)
