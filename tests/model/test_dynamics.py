"""Dynamics wrappers on the mannequin: finite differences, gravity mapping, momentum."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import poise
from poise.conventions import GRAVITY
from poise.errors import ModelError, ShapeError
from poise.model import build_mannequin, dynamics

STEP = 1e-6  # finite-difference step along ν [s]
FD_TOLERANCE = 1e-6  # central-difference error O(STEP²) plus rounding O(ε/STEP)


@pytest.fixture(scope="module")
def mannequin() -> poise.Mannequin:
    return build_mannequin(1.75, 75.0)


def _random_state(mannequin: poise.Mannequin, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    angles = {j.name: rng.uniform(j.lower, j.upper) for j in mannequin.joints}
    q = mannequin.posture(angles)
    rotation = pin.rpy.rpyToMatrix(*rng.uniform(-0.5, 0.5, 3))
    q[3:7] = pin.Quaternion(rotation).coeffs()
    v = rng.normal(size=mannequin.nv)
    return q, v


def _integrate(mannequin: poise.Mannequin, q: np.ndarray, v: np.ndarray, t: float) -> np.ndarray:
    return pin.integrate(mannequin.model, q, t * v)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_com_jacobian_matches_finite_differences(mannequin: poise.Mannequin, seed: int) -> None:
    """J_g ν equals the finite-difference velocity of the CoM along ν."""
    q, v = _random_state(mannequin, seed)
    data = mannequin.create_data()
    plus = dynamics.com_position(mannequin.model, data, _integrate(mannequin, q, v, STEP))
    minus = dynamics.com_position(mannequin.model, data, _integrate(mannequin, q, v, -STEP))
    jacobian = dynamics.com_jacobian(mannequin.model, data, q)
    np.testing.assert_allclose(jacobian @ v, (plus - minus) / (2 * STEP), atol=FD_TOLERANCE)


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("frame", ["l_sole", "r_grasp", "head", "l_knee"])
@pytest.mark.parametrize(
    "reference", [dynamics.LOCAL_WORLD_ALIGNED, dynamics.LOCAL, dynamics.WORLD]
)
def test_frame_jacobian_and_drift_match_finite_differences(
    mannequin: poise.Mannequin, seed: int, frame: str, reference: pin.ReferenceFrame
) -> None:
    """J ν matches the finite-difference frame velocity, and J̇ν the derivative of J(q(t)) ν."""
    q, v = _random_state(mannequin, seed)
    model = mannequin.model
    data = mannequin.create_data()
    q_plus = _integrate(mannequin, q, v, STEP)
    q_minus = _integrate(mannequin, q, v, -STEP)
    jacobian = dynamics.frame_jacobian(model, data, q, frame, reference)
    # Velocity: finite difference of the placement, expressed like the Jacobian.
    placement = dynamics.frame_placement(model, data, q, frame)
    plus = dynamics.frame_placement(model, data, q_plus, frame)
    minus = dynamics.frame_placement(model, data, q_minus, frame)
    linear = (plus.translation - minus.translation) / (2 * STEP)
    rotation_rate = (plus.rotation - minus.rotation) / (2 * STEP)
    omega_world = pin.unSkew(rotation_rate @ placement.rotation.T)
    if reference == dynamics.LOCAL_WORLD_ALIGNED:
        expected = np.concatenate([linear, omega_world])
    elif reference == dynamics.LOCAL:
        rotation = placement.rotation
        expected = np.concatenate([rotation.T @ linear, rotation.T @ omega_world])
    else:
        # Spatial velocity at the world origin: v_O = ṗ − ω × p.
        expected = np.concatenate(
            [linear - np.cross(omega_world, placement.translation), omega_world]
        )
    np.testing.assert_allclose(jacobian @ v, expected, atol=FD_TOLERANCE)
    # Drift: d/dt (J(q(t)) ν) at constant ν.
    j_plus = dynamics.frame_jacobian(model, data, q_plus, frame, reference)
    j_minus = dynamics.frame_jacobian(model, data, q_minus, frame, reference)
    drift_fd = (j_plus - j_minus) @ v / (2 * STEP)
    drift = dynamics.frame_drift(model, data, q, v, frame, reference)
    np.testing.assert_allclose(drift, drift_fd, atol=1e-5)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_com_drift_matches_finite_differences(mannequin: poise.Mannequin, seed: int) -> None:
    """J̇_g ν equals the finite-difference derivative of J_g(q(t)) ν."""
    q, v = _random_state(mannequin, seed)
    data = mannequin.create_data()
    j_plus = dynamics.com_jacobian(mannequin.model, data, _integrate(mannequin, q, v, STEP))
    j_minus = dynamics.com_jacobian(mannequin.model, data, _integrate(mannequin, q, v, -STEP))
    expected = (j_plus - j_minus) @ v / (2 * STEP)
    np.testing.assert_allclose(dynamics.com_drift(mannequin.model, data, q, v), expected, atol=1e-5)


def test_gravity_acceleration_is_root_frame_gravity(mannequin: poise.Mannequin) -> None:
    """The chapter's g(Q) is (R₁ᵀ g₀, 0, 0…) and Pinocchio's G(q) = −M(q) g(Q)."""
    q, _ = _random_state(mannequin, 4)
    model = mannequin.model
    data = mannequin.create_data()
    rotation = pin.Quaternion(q[3:7]).toRotationMatrix()
    expected = np.zeros(mannequin.nv)
    expected[0:3] = rotation.T @ GRAVITY
    np.testing.assert_allclose(dynamics.gravity_acceleration(model, data, q), expected, atol=1e-9)
    mass_matrix = dynamics.mass_matrix(model, data, q)
    np.testing.assert_allclose(
        dynamics.generalized_gravity(model, data, q), -mass_matrix @ expected, atol=1e-9
    )


def test_mass_matrix_symmetric_positive_definite(mannequin: poise.Mannequin) -> None:
    """M(q) is symmetric positive definite and its root block holds the total mass."""
    q, _ = _random_state(mannequin, 5)
    matrix = dynamics.mass_matrix(mannequin.model, mannequin.create_data(), q)
    np.testing.assert_array_equal(matrix, matrix.T)
    assert np.linalg.eigvalsh(matrix).min() > 0.0
    np.testing.assert_allclose(np.diag(matrix)[:3], 75.0, rtol=1e-12)


def test_coriolis_is_nonlinear_effects_minus_gravity(mannequin: poise.Mannequin) -> None:
    """N(q,ν)ν vanishes at ν = 0, is quadratic in ν, and adds to G(q) to give Pinocchio's b."""
    q, v = _random_state(mannequin, 6)
    model = mannequin.model
    data = mannequin.create_data()
    zero = dynamics.coriolis_centrifugal(model, data, q, np.zeros(mannequin.nv))
    np.testing.assert_allclose(zero, 0.0, atol=1e-9)
    once = dynamics.coriolis_centrifugal(model, data, q, v)
    twice = dynamics.coriolis_centrifugal(model, data, q, 2.0 * v)
    np.testing.assert_allclose(twice, 4.0 * once, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(
        once + dynamics.generalized_gravity(model, data, q),
        dynamics.nonlinear_effects(model, data, q, v),
        atol=1e-9,
    )
    # Energy identity: νᵀ(Ṁ − 2C)ν = 0, i.e. νᵀ C ν = ½ νᵀ Ṁ ν.
    m_plus = dynamics.mass_matrix(model, data, _integrate(mannequin, q, v, STEP))
    m_minus = dynamics.mass_matrix(model, data, _integrate(mannequin, q, v, -STEP))
    m_dot = (m_plus - m_minus) / (2 * STEP)
    assert v @ once == pytest.approx(0.5 * v @ m_dot @ v, rel=1e-5)


def test_centroidal_momentum_matches_matrix_and_com_velocity(mannequin: poise.Mannequin) -> None:
    """h_G = A_G ν, and its linear part is the total mass times the CoM velocity."""
    q, v = _random_state(mannequin, 7)
    model = mannequin.model
    data = mannequin.create_data()
    momentum = dynamics.centroidal_momentum(model, data, q, v)
    matrix = dynamics.centroidal_momentum_matrix(model, data, q)
    np.testing.assert_allclose(matrix @ v, momentum, atol=1e-9)
    com_velocity = dynamics.com_jacobian(model, data, q) @ v
    np.testing.assert_allclose(momentum[:3], 75.0 * com_velocity, atol=1e-9)


def test_bad_shapes_and_frames_raise(mannequin: poise.Mannequin) -> None:
    """Wrong vector sizes raise ShapeError, unknown frames ModelError."""
    model = mannequin.model
    data = mannequin.create_data()
    with pytest.raises(ShapeError, match=r"q must have shape \(44,\)"):
        dynamics.mass_matrix(model, data, np.zeros(43))
    with pytest.raises(ShapeError, match=r"v must have shape \(43,\)"):
        dynamics.nonlinear_effects(model, data, mannequin.neutral_configuration(), np.zeros(44))
    with pytest.raises(ModelError, match="unknown frame 'l_wing'"):
        dynamics.frame_jacobian(model, data, mannequin.neutral_configuration(), "l_wing")


def test_a_configuration_that_is_not_a_pose_is_refused() -> None:
    """NaN entries and non-unit quaternions are named instead of giving a NaN or wrong CoM."""
    model = build_mannequin(1.75, 75.0).model
    data = model.createData()
    q = pin.neutral(model)
    q[9] = np.nan
    with pytest.raises(ShapeError, match="q must be finite, got nan at index 9"):
        dynamics.com_position(model, data, q)
    q = pin.neutral(model)
    q[3:7] = [0.0, 0.0, 0.0, 2.0]
    with pytest.raises(ModelError, match=r"q\[3:7\] \(joint .*\) has norm 2"):
        dynamics.com_position(model, data, q)
    q[3:7] = 0.0
    with pytest.raises(ModelError, match=r"has norm 0; normalise it with pinocchio.normalize"):
        dynamics.mass_matrix(model, data, q)
