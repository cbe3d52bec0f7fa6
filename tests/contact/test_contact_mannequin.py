"""Contacts on the mannequin's contact sites: frames that follow the posture, and P_u G_c."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from poise import Contact, Stance
from poise.contact.kinematics import build_stance_kinematics
from poise.errors import ContactError
from poise.model import build_mannequin, dynamics


@pytest.fixture(scope="module")
def mannequin():
    """The reference mannequin, 1.75 m and 70 kg."""
    return build_mannequin(1.75, 70.0, "male")


def _feet(mannequin, mu: float = 0.7) -> Stance:
    return Stance(
        [Contact.at_site(mannequin, "l_sole", mu), Contact.at_site(mannequin, "r_sole", mu)]
    )


def test_site_contact_takes_the_site_shape_and_frame(mannequin):
    """A rectangle site gives a rectangle contact of the site's half sizes on its frame."""
    contact = Contact.at_site(mannequin, "l_sole", 0.7)
    site = mannequin.contact_sites["l_sole"]
    assert contact.kind == "rectangle" and contact.body_frame == site.frame
    assert contact.half_length == pytest.approx(site.half_length, rel=1e-12)
    assert contact.half_width == pytest.approx(site.half_width, rel=1e-12)
    assert Contact.at_site(mannequin, "l_grasp", 0.9).kind == "point"


def test_site_contact_frame_follows_the_posture(mannequin):
    """After flexing the left hip, the placed sole sits at the site frame's new placement."""
    stance = _feet(mannequin)
    q = mannequin.posture({"l_hip_flexion": 40.0}, degrees=True)
    placed = build_stance_kinematics(mannequin, q, stance).stance.contacts[0]
    placement = dynamics.frame_placement(
        mannequin.model, mannequin.create_data(), q, mannequin.contact_sites["l_sole"].frame
    )
    assert np.allclose(placed.position, placement.translation, rtol=0.0, atol=1e-12)
    assert np.allclose(placed.frame.rotation, placement.rotation, rtol=0.0, atol=1e-12)
    standing = build_stance_kinematics(mannequin, mannequin.posture("standing"), stance)
    assert np.linalg.norm(standing.stance.contacts[0].position - placed.position) > 0.05


def test_standing_mannequin_gravity_is_in_the_root_wrench_cone_of_both_feet(mannequin):
    """Static balance (3.31) at rest: the root part of generalized gravity is in P_u G_c."""
    q = mannequin.posture("standing")
    data = mannequin.create_data()
    zero = np.zeros(mannequin.nv)
    gravity = pin.rnea(mannequin.model, data, q, zero, zero)[:6]
    both = build_stance_kinematics(mannequin, q, _feet(mannequin)).root_wrench_cone()
    assert both.contains(gravity)
    left_only = Stance([Contact.at_site(mannequin, "l_sole", 0.7)])
    one = build_stance_kinematics(mannequin, q, left_only).root_wrench_cone()
    assert not one.contains(gravity)  # the CoM is ~9 cm beside a 5 cm half-wide foot


def test_gamma_matches_pinocchio_on_the_mannequin(mannequin):
    """γ_c from the site contacts equals rnea(0) − rnea(0, f_ext) on the mannequin."""
    model = mannequin.model
    data = mannequin.create_data()
    q = mannequin.posture("standing")
    kinematics = build_stance_kinematics(mannequin, q, _feet(mannequin))
    wrenches = np.array([[5.0, -3.0, 340.0, 2.0, -4.0, 0.5], [-1.0, 2.0, 350.0, -3.0, 6.0, -0.2]])
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    external = [pin.Force.Zero() for _ in range(model.njoints)]
    for contact, site, wrench in zip(
        kinematics.stance.contacts, ("l_sole", "r_sole"), wrenches, strict=True
    ):
        joint = model.frames[model.getFrameId(mannequin.contact_sites[site].frame)].parentJoint
        at_origin = pin.Force(wrench[:3], wrench[3:] + np.cross(contact.position, wrench[:3]))
        external[joint] += data.oMi[joint].actInv(at_origin)
    zero = np.zeros(model.nv)
    expected = pin.rnea(model, data, q, zero, zero) - pin.rnea(model, data, q, zero, zero, external)
    assert np.allclose(
        kinematics.compute_generalized_contact_force(wrenches), expected, atol=1e-9, rtol=0.0
    )


def test_unknown_site_raises_with_the_known_names(mannequin):
    """An unknown site name raises ContactError listing the mannequin's sites."""
    with pytest.raises(ContactError, match=r"site must be one of .*'l_sole'.*got 'l_heel'"):
        Contact.at_site(mannequin, "l_heel", 0.7)
