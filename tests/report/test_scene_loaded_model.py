"""A model loaded from URDF, whose links carry no solids, is drawn with capsules and balls
(the walker of ``tests/humanoid_files.py``: 20 kg torso, 6 kg thighs, 3 kg shanks, 1 kg feet)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from humanoid_files import WALKER_SOLES, write_walker
from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.posture_task import PostureTask
from poise.model import build_mannequin, load_urdf
from poise.report.motion_report import write_motion_report
from poise.report.scene import build_scene
from poise.report.scene_shapes import DRAWING_DENSITY, compute_drawn_shapes
from poise.simulate.simulator import simulate


@pytest.fixture(scope="module")
def walker(tmp_path_factory):
    path = write_walker(Path(tmp_path_factory.mktemp("walker")) / "walker.urdf")
    return load_urdf(path, contact_sites=WALKER_SOLES)


def test_a_link_between_two_joints_is_a_capsule_joining_them(walker):
    q = walker.posture({"left_knee": 0.4, "right_knee": 0.2})
    scene = build_scene(walker, [q])
    model, data = walker.model, walker.create_data()
    pin.framesForwardKinematics(model, data, q)
    poses = scene["frames"][0]["poses"]
    solids = {
        solid["name"]: (solid, pose) for solid, pose in zip(scene["solids"], poses, strict=True)
    }
    thigh = walker.segment("left_thigh")
    solid, pose = solids[f"{thigh.name}:0"]
    hip = data.oMi[model.getJointId("left_hip")].translation
    knee = data.oMi[model.getJointId("left_knee")].translation
    assert solid["kind"] == "capsule"
    radius, half_length = solid["sizes"]
    np.testing.assert_allclose(pose[:3], 0.5 * (hip + knee), atol=1e-12)
    axis = np.array(pose[3:]).reshape(3, 3)[:, 2]
    np.testing.assert_allclose(abs(axis @ (knee - hip)), np.linalg.norm(knee - hip), atol=1e-12)
    assert half_length == pytest.approx(0.2, abs=1e-12)
    # A cylinder of the thigh's 6 kg over its 0.4 m at the density of water.
    assert radius == pytest.approx(math.sqrt(6.0 / (DRAWING_DENSITY * math.pi * 0.4)), abs=1e-12)


def test_a_link_with_no_child_joint_is_a_ball_of_its_mass(walker):
    foot = walker.segment("left_foot")
    (shape,) = compute_drawn_shapes(walker)[walker.segments.index(foot)]
    assert shape.kind == "sphere"
    np.testing.assert_allclose(shape.position, foot.com, atol=1e-15)
    volume = 4.0 / 3.0 * math.pi * shape.sizes[0] ** 3
    assert volume * DRAWING_DENSITY == pytest.approx(1.0, rel=1e-12)  # its 1 kg


def test_the_built_in_mannequin_keeps_its_own_solids():
    mannequin = build_mannequin(1.75, 75.0)
    drawn = compute_drawn_shapes(mannequin)
    assert all(d == s.collision for d, s in zip(drawn, mannequin.segments, strict=True))


def test_a_loaded_model_gets_a_motion_report(walker, tmp_path):
    q = walker.posture({"left_knee": 0.1, "right_knee": 0.1, "left_hip": -0.05,
                        "right_hip": -0.05, "left_ankle": -0.05, "right_ankle": -0.05})  # fmt: skip
    contacts = [Contact.at_site(walker, name, 0.7) for name in ("l_sole", "r_sole")]
    data = walker.create_data()
    com = pin.centerOfMass(walker.model, data, q)
    tasks = [CoMTask(com, mask=(True, True, False)), PostureTask(q, level=1, weight=1e-2)]
    controller = WholeBodyController.from_mannequin(walker, tasks, contacts)
    result = simulate(controller, q, duration=0.05, time_step=1e-3)
    written = write_motion_report(
        tmp_path / "walker.html", walker, result, {"l_sole": 0.7, "r_sole": 0.7}
    )
    page = (tmp_path / "walker.html").read_text(encoding="utf-8")
    assert tmp_path / "walker.html" in written.values()
    assert "left_thigh:0" in page and "capsule" in page
