"""Engines on bodies placed as a loaded model's postures place them: exactly on the ground."""

from __future__ import annotations

import numpy as np
import pytest

from poise.errors import SimulationError
from poise.simulate.engines import MujocoEngine, PinocchioEngine
from poise.simulate.engines.box import build_box

GRAVITY = 9.81  # [m/s²]
MASS = 10.0  # [kg]
HALF_HEIGHT = 0.1  # [m]


@pytest.mark.parametrize("engine_class", [MujocoEngine, PinocchioEngine])
@pytest.mark.parametrize("height", [0.0, 4e-17, 5e-10])
def test_body_resting_exactly_on_the_ground_is_held_from_the_first_step(
    engine_class: type, height: float
) -> None:
    """A box whose bottom is at 0 to +5·10⁻¹⁰ m (a posture's tolerance) is held by the ground
    in the first step: contact force ≈ its weight, no free fall (g Δt = 9.8 mm/s)."""
    box = build_box(MASS, (0.2, 0.1, HALF_HEIGHT))
    engine = engine_class(box)
    q = box.neutral_configuration()
    q[2] = HALF_HEIGHT + height
    engine.reset(q, np.zeros(box.nv))
    step = engine.step(np.zeros(0), 1e-3)
    assert step.total_contact_force()[2] == pytest.approx(MASS * GRAVITY, rel=0.01)
    assert abs(step.v[2]) < 1e-4


def test_geoms_mode_refuses_a_body_without_collision_shapes() -> None:
    """A loaded model has no collision shapes: with collision='geoms' it would fall through
    the floor with no contact force; the engine names the mode to use instead."""
    box = build_box(MASS, (0.2, 0.1, HALF_HEIGHT))
    assert not any(segment.collision for segment in box.segments)
    with pytest.raises(SimulationError, match=r"has no collision shapes .* collision='points'"):
        MujocoEngine(box, collision="geoms")
