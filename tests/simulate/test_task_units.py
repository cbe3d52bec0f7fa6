"""Summaries give each task's error unit, and a pose task's position and rotation apart."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.tasks.angular_momentum_task import AngularMomentumTask
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.frame_orientation_task import FrameOrientationTask
from poise.control.tasks.frame_pose_task import FramePoseTask
from poise.control.tasks.frame_position_task import FramePositionTask
from poise.control.tasks.posture_task import PostureTask
from poise.model import build_mannequin
from poise.simulate.simulator import simulate
from poise.simulate.task_units import POSE_UNIT, split_pose_error, task_error_unit


@pytest.fixture(scope="module")
def mannequin():
    return build_mannequin(1.75, 75.0, "male")


def test_every_built_in_task_has_its_unit(mannequin):
    q = mannequin.posture("standing")
    contact = Contact.at_site(mannequin, "l_sole", 0.7)
    units = {
        FramePositionTask("r_grasp", np.zeros(3)): "m",
        CoMTask(np.zeros(3)): "m",
        FrameOrientationTask("r_grasp", np.eye(3)): "rad",
        FramePoseTask("r_grasp", np.zeros(3), np.eye(3)): POSE_UNIT,
        PostureTask(q): "rad",
        AngularMomentumTask(): "kg·m²/s",
        ContactForceTask(contact): "",
    }
    for task, unit in units.items():
        assert task_error_unit(task) == unit


def test_a_masked_pose_error_splits_at_its_position_rows():
    task = FramePoseTask(
        "r_grasp", np.zeros(3), np.eye(3), mask=(True, False, True, False, True, True)
    )
    # Masked rows: x, z of the position, then y, z of the rotation vector.
    assert split_pose_error(task, np.array([3.0, 4.0, 5.0, 12.0])) == (5.0, 13.0)


def test_the_summary_splits_a_pose_task_and_names_units(mannequin):
    """A hand pose task driven 2 cm and 0.2 rad away: the split parts are those errors."""
    model = mannequin.model
    q = mannequin.posture("standing")
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    hand = data.oMf[model.getFrameId("r_grasp")]
    target_rotation = hand.rotation @ pin.exp3(np.array([0.0, 0.0, 0.2]))
    pose = FramePoseTask("r_grasp", hand.translation + np.array([0.02, 0.0, 0.0]), target_rotation)
    contacts = [Contact.at_site(mannequin, name, 0.7) for name in ("l_sole", "r_sole")]
    com = CoMTask(pin.centerOfMass(model, data, q), mask=(True, True, False), weight=10.0)
    controller = WholeBodyController.from_mannequin(
        mannequin, [pose, com, PostureTask(q, weight=1e-2)], contacts
    )
    result = simulate(controller, q, duration=0.002, time_step=1e-3)
    position, orientation = result.final_pose_errors[pose.name]
    # After two 1 ms steps from rest the hand has barely moved: the errors are the offsets.
    assert position == pytest.approx(0.02, abs=1e-4)
    assert orientation == pytest.approx(0.2, abs=1e-3)
    entries = {task["name"]: task for task in result.summary()["tasks"]}
    assert entries[pose.name]["unit"] == POSE_UNIT
    assert entries[pose.name]["final_position_error"] == position
    assert entries[pose.name]["final_orientation_error"] == orientation
    assert np.hypot(position, orientation) == pytest.approx(entries[pose.name]["final_error"])
    assert entries["com"]["unit"] == "m" and entries["posture"]["unit"] == "rad"
