"""Bad input to the rigid-contact engines: errors that name the argument, before any solver runs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from poise.errors import ContactError, ModelError, SimulationError
from poise.simulate.engines import (
    MujocoEngine,
    PinocchioEngine,
    build_box,
    compute_site_contact_points,
)

ENGINES = {"pinocchio": PinocchioEngine, "mujoco": MujocoEngine}
BOX = build_box(10.0, (0.2, 0.1, 0.05))
RESTING = np.array([0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 1.0])  # box on the ground, identity
BUILT = {kind: engine(BOX) for kind, engine in ENGINES.items()}


@settings(max_examples=20)
@given(
    kind=st.sampled_from(sorted(ENGINES)),
    scale=st.one_of(st.just(0.0), st.floats(0.0, 0.99), st.floats(1.01, 50.0)),
)
def test_reset_refuses_a_quaternion_that_is_not_unit(kind: str, scale: float) -> None:
    """reset(q) with ‖q[3:7]‖ ≠ 1 raises ModelError naming q[3:7], not a NaN or rescaled state."""
    q = RESTING.copy()
    q[3:7] *= scale
    with pytest.raises(ModelError, match=r"configuration\[3:7\] \(joint 'box_root'\)"):
        BUILT[kind].reset(q, np.zeros(6))


@pytest.mark.parametrize("kind", sorted(ENGINES))
def test_a_time_step_that_is_not_a_number_is_named(kind: str) -> None:
    """step(tau, "1ms") raises SimulationError naming dt, not float()'s ValueError."""
    engine = BUILT[kind]
    engine.reset(RESTING, np.zeros(6))
    with pytest.raises(SimulationError, match="dt must be a time step in"):
        engine.step(np.zeros(0), "1ms")  # type: ignore[arg-type]


@pytest.mark.parametrize("kind", sorted(ENGINES))
def test_engines_check_the_kinds_of_their_arguments(kind: str) -> None:
    """A mannequin, planes or contact points of the wrong kind are named, not AttributeErrors."""
    engine = ENGINES[kind]
    with pytest.raises(ModelError, match="mannequin must be a poise Mannequin, got NoneType"):
        engine(None)  # type: ignore[arg-type]
    with pytest.raises(ContactError, match=r"planes\[0\] must be a Plane, got float"):
        engine(BOX, planes=[0.5])  # type: ignore[list-item]
    with pytest.raises(ContactError, match=r"contact_points\[0\] must be a ContactPoint, got str"):
        engine(BOX, contact_points=["bottom"])  # type: ignore[list-item]


def test_site_names_must_not_be_a_bare_string() -> None:
    """compute_site_contact_points(box, "bottom") is refused instead of read letter by letter."""
    with pytest.raises(ContactError, match=r"pass \('bottom',\)"):
        compute_site_contact_points(BOX, "bottom")
