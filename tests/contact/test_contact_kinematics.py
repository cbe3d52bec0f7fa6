"""Contact Jacobians (3.21), γ_c (3.22), acceleration constraints (3.24) and P_u G_c (3.29)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from contact_models import build_two_link_model
from contact_reference import contains_all

from poise import Contact, Stance
from poise.contact.frame import compute_wrench_rotation
from poise.contact.kinematics import build_stance_kinematics
from poise.errors import ContactError, ShapeError

STEP = 1e-6  # [s] finite-difference step along ν


def _state(seed: int, model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    return q, rng.normal(size=model.nv)


def _attached_stance() -> Stance:
    """A rectangle under the foot (offset in its frame), a point and a soft finger on the hand."""
    sole = Contact.rectangle((0.02, -0.01, -0.03), (0.1, 0, 1), 0.1, 0.04, 0.6).attached_to("foot")
    hand = Contact.point((0.0, 0.05, 0.0), (1, 0, 0), 0.5).attached_to("hand")
    finger = Contact.soft_finger((0.0, -0.05, 0.0), (0, 1, 0), 0.5, 0.01).attached_to("hand")
    return Stance([sole, hand, finger])


def _contact_placements(model, q, stance):
    placed = build_stance_kinematics(model, q, stance).stance
    return [(c.frame.position, c.frame.rotation) for c in placed.contacts]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_jacobians_match_finite_differences_of_the_contact_frames(seed):
    """J_ci ν equals the central difference of each contact frame's position and rotation."""
    model = build_two_link_model()
    q, v = _state(seed, model)
    stance = _attached_stance()
    kinematics = build_stance_kinematics(model, q, stance)
    after = _contact_placements(model, pin.integrate(model, q, v * STEP), stance)
    before = _contact_placements(model, pin.integrate(model, q, -v * STEP), stance)
    for jacobian, (p_plus, r_plus), (p_minus, r_minus) in zip(
        kinematics.jacobians, after, before, strict=True
    ):
        linear = (p_plus - p_minus) / (2 * STEP)
        angular = pin.log3(r_plus @ r_minus.T) / (2 * STEP)
        assert np.allclose(
            jacobian @ v, np.concatenate([linear, angular]), atol=1e-8, rtol=0.0
        )  # round-off ~1e-10


@pytest.mark.parametrize("seed", [3, 4])
def test_drifts_match_finite_differences_of_the_jacobians(seed):
    """J̇_ci ν equals the central difference of J_ci(q(t)) ν along q(t) = q ⊕ t ν."""
    model = build_two_link_model()
    q, v = _state(seed, model)
    stance = _attached_stance()
    kinematics = build_stance_kinematics(model, q, stance, v)
    plus = build_stance_kinematics(model, pin.integrate(model, q, v * STEP), stance)
    minus = build_stance_kinematics(model, pin.integrate(model, q, -v * STEP), stance)
    for drift, j_plus, j_minus in zip(
        kinematics.drifts, plus.jacobians, minus.jacobians, strict=True
    ):
        assert np.allclose(
            drift, (j_plus @ v - j_minus @ v) / (2 * STEP), atol=1e-8, rtol=0.0
        )  # round-off ~1e-9


def test_generalized_contact_force_matches_pinocchio_rnea_with_external_forces():
    """γ_c = Σ J_ciᵀ w_ci equals rnea(q, 0, 0) − rnea(q, 0, 0, f_ext) computed by Pinocchio."""
    model = build_two_link_model()
    data = model.createData()
    q, _ = _state(5, model)
    stance = _attached_stance()
    kinematics = build_stance_kinematics(model, q, stance)
    rng = np.random.default_rng(6)
    wrenches = rng.normal(size=(3, 6))
    gamma = kinematics.compute_generalized_contact_force(wrenches)
    pin.forwardKinematics(model, data, q)
    external = [pin.Force.Zero() for _ in range(model.njoints)]
    for contact, wrench in zip(kinematics.stance.contacts, wrenches, strict=True):
        joint = model.frames[model.getFrameId(_frame_of(stance, contact, kinematics))].parentJoint
        at_origin = pin.Force(wrench[:3], wrench[3:] + np.cross(contact.position, wrench[:3]))
        external[joint] += data.oMi[joint].actInv(at_origin)
    zero = np.zeros(model.nv)
    expected = pin.rnea(model, data, q, zero, zero) - pin.rnea(model, data, q, zero, zero, external)
    assert np.allclose(gamma, expected, atol=1e-10, rtol=0.0)


def _frame_of(stance: Stance, placed_contact: Contact, kinematics) -> str:
    """Body frame of the attached contact that ``placed_contact`` came from."""
    index = list(kinematics.stance.contacts).index(placed_contact)
    frame = stance.contacts[index].body_frame
    assert frame is not None
    return frame


def test_acceleration_constraints_select_the_transmitted_wrench_directions():
    """(3.24): a rectangle constrains 6 rows, a point 3, a soft finger 4, a frictionless point 1."""
    model = build_two_link_model()
    q, v = _state(7, model)
    stance = Stance(
        [
            *_attached_stance().contacts,
            Contact.frictionless((0.0, 0.0, 0.1), (0, 0, 1)).attached_to("hand"),
        ]
    )
    kinematics = build_stance_kinematics(model, q, stance, v)
    assert [span.shape[1] for span in kinematics.wrench_spans] == [6, 3, 4, 1]
    A, b = kinematics.compute_acceleration_constraints()
    assert A.shape == (14, model.nv) and b.shape == (14,)
    # For a point contact the rows span the linear rows of J (the chapter's selection, 3.23).
    span = kinematics.wrench_spans[1]
    assert np.allclose(span[3:], 0.0, rtol=0.0, atol=1e-12) and np.allclose(
        span[:3].T @ span[:3], np.eye(3), rtol=0.0, atol=1e-12
    )


@pytest.mark.parametrize(("index", "rows"), [(0, slice(0, 6)), (1, slice(0, 3))])
def test_accelerations_satisfying_the_constraints_keep_the_contact_still(index, rows):
    """Any ν̇ with A ν̇ = b gives the contact zero acceleration along its constrained rows."""
    model = build_two_link_model()
    q, v = _state(10, model)
    stance = Stance([_attached_stance().contacts[index]])
    kinematics = build_stance_kinematics(model, q, stance, v)
    A, b = kinematics.compute_acceleration_constraints()
    rng = np.random.default_rng(11)
    particular = np.linalg.lstsq(A, b, rcond=None)[0]
    null_space = np.linalg.svd(A)[2][A.shape[0] :].T
    acceleration = particular + null_space @ rng.normal(size=null_space.shape[1])
    assert np.allclose(A @ acceleration, b, atol=1e-10, rtol=0.0)
    contact_acceleration = kinematics.jacobians[0] @ acceleration + kinematics.drifts[0]
    assert np.allclose(contact_acceleration[rows], 0.0, atol=1e-9, rtol=0.0)
    assert np.linalg.norm(v) > 0.1 and np.linalg.norm(kinematics.drifts[0]) > 1e-3


def test_root_wrench_cone_is_the_stance_cone_at_the_root_in_root_axes():
    """P_u G_c equals diag(Rᵀ, Rᵀ) times the world stance cone taken at the root origin."""
    model = build_two_link_model()
    q, _ = _state(8, model)
    kinematics = build_stance_kinematics(model, q, _attached_stance())
    root = kinematics.root_wrench_cone()
    assert root.expressed_in == "root"
    world = kinematics.stance.contact_wrench_cone(point=kinematics.root_position)
    rotation = compute_wrench_rotation(kinematics.root_rotation.T)
    assert contains_all(root.halfspaces, rotation @ world.rays)
    assert contains_all(world.halfspaces @ rotation.T, root.rays)


def test_generalized_wrench_generators_are_the_jacobian_images_of_the_contact_generators():
    """Each column of G_c's generators is J_ciᵀ applied to a contact generator (3.29–3.30)."""
    model = build_two_link_model()
    q, _ = _state(9, model)
    kinematics = build_stance_kinematics(model, q, _attached_stance())
    generators = kinematics.compute_generalized_wrench_generators()
    contacts = kinematics.stance.contacts
    first = contacts[0].compute_wrench_generators()
    assert np.allclose(
        generators[:, : first.shape[1]], kinematics.jacobians[0].T @ first, rtol=0.0, atol=1e-12
    )
    assert generators.shape[0] == model.nv


def test_unattached_contact_unknown_frame_and_fixed_base_raise():
    """World contacts, unknown frames and P_u on a fixed base raise ContactError with the fix."""
    model = build_two_link_model()
    q = pin.neutral(model)
    with pytest.raises(ContactError, match="must be attached to a body frame"):
        build_stance_kinematics(model, q, Stance([Contact.point((0, 0, 0), (0, 0, 1), 0.5)]))
    unknown = Stance([Contact.point((0, 0, 0), (0, 0, 1), 0.5).attached_to("elbow")])
    with pytest.raises(ContactError, match="must be a frame of the model, got 'elbow'"):
        build_stance_kinematics(model, q, unknown)
    fixed = build_two_link_model(free_flyer=False)
    kinematics = build_stance_kinematics(fixed, pin.neutral(fixed), _attached_stance())
    with pytest.raises(ContactError, match="free flyer"):
        kinematics.root_wrench_cone()
    with pytest.raises(ContactError, match="contact_wrench_cone needs contacts in world"):
        _attached_stance().contact_wrench_cone()


def test_non_finite_state_is_named():
    """A NaN in q or v is named with its index, not reported as a bad rotation."""
    model = build_two_link_model()
    q = pin.neutral(model)
    q[8] = np.nan
    with pytest.raises(ShapeError, match="q must be finite, got nan at index 8"):
        build_stance_kinematics(model, q, _attached_stance())
    v = np.zeros(model.nv)
    v[2] = np.inf
    with pytest.raises(ShapeError, match="v must be finite, got inf at index 2"):
        build_stance_kinematics(model, pin.neutral(model), _attached_stance(), v)


def _planar_gamma(q_chapter: tuple[float, float, float, float], forces: np.ndarray) -> np.ndarray:
    """γ_c in the chapter's ν order for contact forces (f_y, f_z) in the frames c1 and c2."""
    from poise.model.planar_example import (
        CHAPTER_FROM_PINOCCHIO,
        build_planar_example,
        chapter_configuration,
    )

    model = build_planar_example(2.0, 1.0, 0.1, 0.05, 0.5)
    stance = Stance(
        [
            Contact.point((0, 0, 0), (0, 0, 1), 0.5, tangent=(1, 0, 0)).attached_to(frame)
            for frame in ("c1", "c2")
        ]
    )
    kinematics = build_stance_kinematics(model, chapter_configuration(*q_chapter), stance)
    wrenches = np.zeros((2, 6))
    for row, (contact, (f_y, f_z)) in enumerate(
        zip(kinematics.stance.contacts, forces, strict=True)
    ):
        wrenches[row, :3] = contact.frame.rotation @ np.array([0.0, f_y, f_z])
    return CHAPTER_FROM_PINOCCHIO @ kinematics.compute_generalized_contact_force(wrenches)


def test_planar_example_gamma_is_the_chapter_eq_3_28():
    """At q₄ = −l (where (3.26) holds as printed) γ_c equals the chapter's matrices (3.28)."""
    forces = np.array([[3.0, 20.0], [-2.0, 15.0]])  # (f_c1^y, f_c1^z), (f_c2^y, f_c2^z) [N]
    first = np.array([[0, 0], [0, 1], [-1, 0], [0, 0]], dtype=float)
    second = np.array([[0, 0], [0, -1], [1, 0], [0, -1]], dtype=float)
    expected = first @ forces[0] + second @ forces[1]
    assert np.allclose(_planar_gamma((0.0, 0.0, 0.0, -0.5), forces), expected, atol=1e-12, rtol=0.0)


def test_planar_example_gamma_matches_the_chapter_jacobians_at_any_configuration():
    """γ_c = Σ J_ciᵀ (0, f_y, f_z) with the model layer's chapter-form Jacobians (3.26)."""
    from poise.model.planar_example import (
        build_planar_example,
        chapter_configuration,
        contact_jacobian_chapter,
    )

    model = build_planar_example(2.0, 1.0, 0.1, 0.05, 0.5)
    data = model.createData()
    q_chapter = (0.3, 0.8, 0.4, 0.2)
    forces = np.array([[3.0, 20.0], [-2.0, 15.0]])
    q = chapter_configuration(*q_chapter)
    expected = sum(
        contact_jacobian_chapter(model, data, q, frame).T @ np.array([0.0, *force])
        for frame, force in zip(("c1", "c2"), forces, strict=True)
    )
    assert np.allclose(_planar_gamma(q_chapter, forces), expected, atol=1e-12, rtol=0.0)
