"""Bad controller inputs raise the matching poise error naming the argument."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.settings import ControllerSettings
from poise.control.tasks.frame_orientation_task import FrameOrientationTask
from poise.control.tasks.frame_pose_task import FramePoseTask
from poise.control.tasks.frame_position_task import FramePositionTask
from poise.control.tasks.posture_task import PostureTask
from poise.errors import ContactError, ModelError, ShapeError, SolverError


def test_fixed_base_model_is_rejected():
    """A model without a free-flyer root raises ModelError."""
    model = pin.buildSampleModelManipulator()
    with pytest.raises(ModelError, match="free-flyer"):
        WholeBodyController(model)


def test_torque_bounds_of_wrong_shape_are_rejected(humanoid):
    """torque_upper must have one entry per actuated coordinate."""
    with pytest.raises(ShapeError, match=r"torque_upper must have shape \(28,\)"):
        WholeBodyController(humanoid.model, torque_upper=np.ones(3))


def test_state_of_wrong_shape_is_rejected(humanoid):
    """step() checks the configuration's shape and names it."""
    controller = WholeBodyController(humanoid.model, [], humanoid.contacts)
    with pytest.raises(ShapeError, match=r"configuration must have shape \(35,\)"):
        controller.step(np.zeros(3), np.zeros(humanoid.model.nv))


def test_contacts_must_be_attached_and_supported(humanoid):
    """A world contact or a line contact is rejected with ContactError."""
    world = Contact.point((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 0.5)
    with pytest.raises(ContactError, match="attached to a body frame"):
        WholeBodyController(humanoid.model, [], [world])
    line = Contact.line((0, 0, 0), (0.1, 0, 0), (0, 0, 1), 0.5).attached_to("right_sole")
    with pytest.raises(ContactError, match="kind must be one of"):
        WholeBodyController(humanoid.model, [], [line])
    unknown = world.attached_to("no_such_frame")
    with pytest.raises(ContactError, match="not a frame of the model"):
        WholeBodyController(humanoid.model, [], [unknown])


def test_unknown_settings_are_rejected():
    """Unknown formulation and priority names raise SolverError with the choices."""
    with pytest.raises(SolverError, match="formulation must be one of"):
        ControllerSettings(formulation="sparse")  # type: ignore[arg-type]
    with pytest.raises(SolverError, match="priority must be one of"):
        ControllerSettings(priority="lexicographic")  # type: ignore[arg-type]


def test_task_naming_a_missing_frame_is_rejected_when_added(humanoid):
    """A frame task on a frame the model lacks fails at construction, naming the task."""
    task = FramePositionTask("no_such_frame", np.zeros(3), name="hand")
    with pytest.raises(ModelError, match=r"task 'hand': frame 'no_such_frame' is not a frame"):
        WholeBodyController(humanoid.model, [task], humanoid.contacts)
    controller = WholeBodyController(humanoid.model, [], humanoid.contacts)
    for task in (
        FrameOrientationTask("no_such_frame", np.eye(3)),
        FramePoseTask("no_such_frame", np.zeros(3), np.eye(3)),
    ):
        with pytest.raises(ModelError, match="'no_such_frame' is not a frame"):
            controller.add_task(task)
    assert controller.tasks == []


def test_posture_of_wrong_size_is_rejected_when_added(humanoid):
    """A posture target that is not a configuration of the model fails at construction."""
    nq = humanoid.model.nq
    with pytest.raises(ShapeError, match=rf"target_configuration must have shape \({nq},\)"):
        WholeBodyController(
            humanoid.model, [PostureTask(humanoid.configuration[:10])], humanoid.contacts
        )
    weights = PostureTask(humanoid.configuration, joint_weights=np.ones(3))
    with pytest.raises(ShapeError, match="joint_weights must have shape"):
        WholeBodyController(humanoid.model, [weights], humanoid.contacts)


def test_time_and_quaternion_of_a_step_are_checked(humanoid):
    """A NaN time or a free-flyer quaternion off the unit sphere is named, not solved."""
    controller = WholeBodyController(
        humanoid.model, [PostureTask(humanoid.configuration)], humanoid.contacts
    )
    velocity = np.zeros(humanoid.model.nv)
    with pytest.raises(ShapeError, match="time must be a finite number of seconds, got nan"):
        controller.step(humanoid.configuration, velocity, float("nan"))
    scaled = humanoid.configuration.copy()
    scaled[3:7] *= 2.0
    with pytest.raises(ModelError, match=r"configuration\[3:7\] \(joint .*\) has norm 2"):
        controller.step(scaled, velocity, 0.0)
    # Within the tolerance (drift of a long integration) the step goes through.
    drifted = humanoid.configuration.copy()
    drifted[3:7] *= 1.0 + 1e-9
    assert controller.step(drifted, velocity, 0.0).status == "solved"
