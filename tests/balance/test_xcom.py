"""Hof's extrapolated centre of mass and the margin of stability."""

from __future__ import annotations

import numpy as np
import pytest

from poise import balance
from poise.conventions import STANDARD_GRAVITY
from poise.errors import ModelError, ShapeError

LENGTH = 0.95  # [m]
OMEGA = np.sqrt(STANDARD_GRAVITY / LENGTH)  # [rad/s]
SQUARE = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])  # [m], counter-clockwise


def test_xcom_of_the_linear_inverted_pendulum_is_exponential() -> None:
    """Along x(t) = x0 cosh ωt + (v0/ω) sinh ωt, the XCoM is (x0 + v0/ω) e^{ωt} (Hof 2005)."""
    time = np.linspace(0.0, 1.0, 11)
    x0, v0 = 0.02, 0.05
    position = x0 * np.cosh(OMEGA * time) + v0 / OMEGA * np.sinh(OMEGA * time)
    velocity = x0 * OMEGA * np.sinh(OMEGA * time) + v0 * np.cosh(OMEGA * time)
    com = np.column_stack([position, np.zeros_like(time), np.full_like(time, LENGTH)])
    com_velocity = np.column_stack([velocity, np.zeros((time.size, 2))])
    extrapolated = balance.xcom(com, com_velocity, LENGTH)
    np.testing.assert_allclose(extrapolated[:, 0], (x0 + v0 / OMEGA) * np.exp(OMEGA * time))
    np.testing.assert_allclose(extrapolated[:, 2], LENGTH)


def test_captured_pendulum_has_a_fixed_xcom() -> None:
    """With v0 = -ω x0 the pendulum comes to rest over the base: the XCoM stays at the base."""
    extrapolated = balance.xcom(
        np.array([0.03, 0.0, LENGTH]), np.array([-OMEGA * 0.03, 0, 0]), LENGTH
    )
    assert extrapolated.shape == (3,)
    np.testing.assert_allclose(extrapolated[:2], [0.0, 0.0], atol=1e-15)


def test_margin_sign_inside_on_and_outside() -> None:
    """The margin is +distance inside, 0 on the boundary, -distance outside."""
    assert balance.margin_of_stability(np.array([0.0, 0.0, 1.0]), SQUARE) == pytest.approx(
        0.1, rel=1e-12
    )
    assert balance.margin_of_stability(np.array([0.1, 0.03]), SQUARE) == pytest.approx(
        0.0, abs=1e-15
    )
    assert balance.margin_of_stability(np.array([0.13, 0.0]), SQUARE) == pytest.approx(
        -0.03, rel=1e-12
    )


def test_bad_leg_length_and_shapes_are_rejected() -> None:
    """A non-positive leg length raises ModelError; mismatched shapes raise ShapeError."""
    with pytest.raises(ModelError, match="leg_length"):
        balance.xcom(np.zeros(3), np.zeros(3), 0.0)
    with pytest.raises(ShapeError, match="com_velocity"):
        balance.xcom(np.zeros(3), np.zeros(2), LENGTH)
