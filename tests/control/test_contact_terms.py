"""The QP matrices of one surface contact against the same quantities computed point by point.

For a tilted, off-centre convex polygon on a foot of the sample humanoid in a random
configuration, with random vertex forces: the wrench map gives
:math:`\\sum_i (f_i, (p_i - C) \\times f_i)` (3.22) with the vertices placed by Pinocchio,
the cone rows are the local pyramid applied to each force read in contact axes (3.51), the
normal row sums :math:`n^T f_i`, and the acceleration rows are the Jacobian of the contact
origin, checked by finite differences of its position.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from humanoid_model import Humanoid
from hypothesis import given, settings
from hypothesis import strategies as st

from poise.contact.contact import Contact
from poise.contact.friction import compute_friction_pyramid
from poise.control.contact_terms import compute_contact_terms
from poise.control.robot_state import RobotState

FRAME = "left_sole"
MU = 0.6


def _polygon(count: int, tilt: float, offset: np.ndarray) -> np.ndarray:
    """A convex polygon of ``count`` vertices in a plane tilted by ``tilt`` about x [m]."""
    angles = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False) + 0.3
    radii = 0.08 + 0.02 * np.cos(3.0 * angles)  # convex: the radius varies slowly
    planar = np.stack([radii * np.cos(angles), 0.6 * radii * np.sin(angles)], axis=1)
    rotation = pin.utils.rotate("x", tilt)
    return planar @ rotation[:, :2].T + offset


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    count=st.integers(3, 6),
    tilt=st.floats(-0.6, 0.6),
)
def test_surface_terms_match_vertex_by_vertex_mechanics(
    humanoid: Humanoid, seed: int, count: int, tilt: float
) -> None:
    rng = np.random.default_rng(seed)
    model = humanoid.model
    offset = rng.uniform(-0.05, 0.05, 3)
    vertices = _polygon(count, tilt, offset)
    normal = pin.utils.rotate("x", tilt)[:, 2]
    contact = Contact.surface(vertices, normal, MU, name="patch").attached_to(FRAME)
    q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    q[3:7] /= np.linalg.norm(q[3:7])
    v = rng.normal(size=model.nv)
    state = RobotState(model, model.createData(), q, v)
    terms = compute_contact_terms(contact, state)

    body = state.data.oMf[model.getFrameId(FRAME)]
    world_vertices = np.array([body.act(p) for p in vertices])  # Pinocchio places each vertex
    origin = body.act(contact.frame.position)
    forces = rng.normal(size=(count, 3)) * 50.0

    expected = np.zeros(6)
    for point, force in zip(world_vertices, forces, strict=True):
        expected[:3] += force
        expected[3:] += np.cross(point - origin, force)
    np.testing.assert_allclose(terms.wrench_map @ forces.ravel(), expected, atol=1e-9)
    np.testing.assert_allclose(terms.position, origin, atol=1e-12)

    world_normal = body.rotation @ normal
    total_normal = float(np.sum(forces @ world_normal))
    np.testing.assert_allclose(terms.normal_row @ forces.ravel(), total_normal, atol=1e-9)

    # The contact axes from the polygon itself: its normal and the frame's tangent.
    contact_rotation = body.rotation @ contact.frame.rotation
    np.testing.assert_allclose(contact_rotation[:, 2], world_normal, atol=1e-12)
    pyramid = np.asarray(compute_friction_pyramid(MU).halfspaces)
    local_rows = np.concatenate([pyramid @ (contact_rotation.T @ f) for f in forces])
    np.testing.assert_allclose(terms.cone @ forces.ravel(), local_rows, atol=1e-9)

    # J_C: the velocity of the contact origin, by a finite difference of its position.
    step = 1e-7
    direction = rng.normal(size=model.nv)
    moved = pin.integrate(model, q, step * direction)
    data = model.createData()
    pin.framesForwardKinematics(model, data, moved)
    moved_origin = data.oMf[model.getFrameId(FRAME)].act(contact.frame.position)
    np.testing.assert_allclose(
        terms.jacobian[:3] @ direction, (moved_origin - origin) / step, atol=2e-5
    )
