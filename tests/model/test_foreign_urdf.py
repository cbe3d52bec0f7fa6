"""Foreign URDF humanoids: what real files hold (rounded point masses, joints whose zero
lies outside their range, inertias MuJoCo refuses) loads, or is named with its fix."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from humanoid_files import LEG, mujoco_mass_matrix
from poise.errors import ModelError
from poise.model import export_mjcf, load_mjcf, load_urdf

BIPED = """<?xml version="1.0"?>
<robot name="biped">
  <link name="torso">
    <inertial><origin xyz="0 0 0.2"/><mass value="10"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.1"/></inertial>
  </link>
  {legs}
  <link name="arm">
    <inertial><origin xyz="0 0 -0.2"/><mass value="{arm_mass}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0.2 0.4"/><parent link="torso"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="{lower}" upper="1" effort="10" velocity="5"/>
  </joint>
</robot>
"""
SOLES = {
    site: {"frame": f"{side}_foot_link", "shape": "rectangle", "half_length": 0.1,
           "half_width": 0.04}
    for site, side in (("l_sole", "left"), ("r_sole", "right"))
}  # fmt: skip


def _write_biped(
    path: Path,
    arm_mass: float = 1.0,
    arm_moments: tuple[float, float, float] = (0.01, 0.01, 0.001),
    lower: float = -1.0,
) -> Path:
    legs = LEG.format(side="left", y=0.1) + LEG.format(side="right", y=-0.1)
    ixx, iyy, izz = arm_moments
    text = BIPED.format(legs=legs, arm_mass=arm_mass, ixx=ixx, iyy=iyy, izz=izz, lower=lower)
    path.write_text(text, encoding="utf-8")
    return path


def test_rounded_point_mass_loads(tmp_path: Path) -> None:
    """A link written as a point mass whose zero moments were rounded to −5·10⁻²⁰ kg·m²
    (as iCub's hips are) loads with its mass; a truly negative moment is still refused."""
    path = _write_biped(tmp_path / "b.urdf", 0.526, (-5.42101e-20, -5.42101e-20, 0.0))
    mannequin = load_urdf(path, contact_sites=SOLES)
    assert mannequin.mass == pytest.approx(16.526)
    assert mannequin.segment("arm").mass == pytest.approx(0.526)
    _write_biped(path, 0.526, (-1e-4, 0.01, 0.01))
    with pytest.raises(ModelError, match="body 'arm': rotational inertia must be positive semi"):
        load_urdf(path)


def test_joint_whose_zero_is_outside_its_range_must_be_given(tmp_path: Path) -> None:
    """A joint whose range excludes 0 (iCub's elbows, Talos's arm_2) is named when a posture
    leaves it at 0; given an angle in range, the posture is inside every limit."""
    path = _write_biped(tmp_path / "b.urdf", lower=0.1)
    mannequin = load_urdf(path, contact_sites=SOLES)
    message = r"these do not: 'shoulder' \[0.1, 1\] rad; .* e.g. posture\(\{'shoulder': 0.1\}\)"
    with pytest.raises(ModelError, match=message):
        mannequin.posture("standing")
    with pytest.raises(ModelError, match=message):
        mannequin.posture({"left_hip_pitch": 0.2})
    q = mannequin.posture({"shoulder": 0.3})
    assert q[mannequin.joint("shoulder").idx_q] == pytest.approx(0.3)
    angles = q[7:]
    assert np.all(mannequin.lower_limits <= angles) and np.all(angles <= mannequin.upper_limits)
    data = mannequin.create_data()
    pin.framesForwardKinematics(mannequin.model, data, q)
    assert data.oMf[mannequin.frame_id("left_foot_link")].translation[2] == pytest.approx(0.0)


def test_point_mass_exports_to_mujoco(tmp_path: Path) -> None:
    """A point-mass link (zero moments, rounded) is written with moments MuJoCo accepts; its
    mass matrix stays Pinocchio's to the 10⁻⁹ kg·m² written."""
    path = _write_biped(tmp_path / "b.urdf", 0.526, (-5.42101e-20, -5.42101e-20, 0.0))
    mannequin = load_urdf(path, contact_sites=SOLES)
    q = mannequin.posture({"shoulder": 0.4, "left_hip_pitch": -0.3})
    exported = export_mjcf(mannequin, tmp_path / "b.xml")
    expected = pin.crba(mannequin.model, mannequin.create_data(), q)
    expected = np.triu(expected) + np.triu(expected, 1).T
    np.testing.assert_allclose(mujoco_mass_matrix(mannequin, exported, q), expected, atol=1e-8)


def test_inertia_breaking_the_triangle_inequality_is_named_at_export(tmp_path: Path) -> None:
    """Romeo's shoulders have A + B < C: loading works (Pinocchio takes it), the MJCF export
    names the body instead of MuJoCo's compiler error."""
    path = _write_biped(tmp_path / "b.urdf", 0.57, (0.00066, 0.00068, 0.0066))
    mannequin = load_urdf(path, contact_sites=SOLES)
    with pytest.raises(ModelError, match=r"body 'arm': principal moments .* triangle inequality"):
        export_mjcf(mannequin, tmp_path / "b.xml")


def _with_arm_joint(path: Path, kind: str, limit: str, extra: str = "") -> Path:
    text = _write_biped(path).read_text(encoding="utf-8")
    text = text.replace(
        'type="revolute">\n    <origin xyz="0 0.2 0.4"',
        f'type="{kind}">\n    <origin xyz="0 0.2 0.4"',
    )
    text = text.replace('<limit lower="-1.0" upper="1" effort="10" velocity="5"/>', limit)
    path.write_text(text.replace("</robot>", extra + "</robot>"), encoding="utf-8")
    return path


HAND = """
  <link name="hand"/>
  <joint name="finger" type="revolute">
    <origin xyz="0 0 -0.4"/><parent link="arm"/><child link="hand"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="5"/>{mimic}
  </joint>
"""


def test_joints_poise_does_not_model_are_named_with_the_fix(tmp_path: Path) -> None:
    """Continuous, multi-DoF, mimic and massless joints and limits URDF lacks raise
    ModelError naming the joint and the remedy instead of loading a wrong model."""
    path = tmp_path / "b.urdf"
    cases = {
        ("continuous", '<limit effort="10" velocity="5"/>', ""): (
            r"joint 'shoulder' is continuous .* lock_joints=\['shoulder'\]"
        ),
        ("floating", "", ""): r"'shoulder' is a second free flyer .* lock_joints=\['shoulder'\]",
        ("planar", "", ""): r"joint 'shoulder' .* has 3 DoF; .* lock_joints=\['shoulder'\]",
        ("revolute", '<limit effort="10" velocity="5"/>', ""): (
            r"URDF joint 'shoulder' \(revolute\) has no lower, upper in its <limit>"
        ),
        ("revolute", '<limit lower="0" upper="0" effort="10" velocity="5"/>', ""): (
            r"URDF joint 'shoulder' \(revolute\) has the range \[0, 0\]: no motion"
        ),
        ("revolute", '<limit lower="-1" upper="1" velocity="5"/>', ""): (
            r"URDF joint 'shoulder' \(revolute\) has no effort in its <limit>"
        ),
        ("revolute", '<limit lower="-1" upper="1" effort="10" velocity="5"/>', HAND.format(
            mimic='<mimic joint="shoulder" multiplier="2"/>')): (
            r"URDF joints \['finger'\] mimic other joints .* lock_joints=\['finger'\]"
        ),
        ("revolute", '<limit lower="-1" upper="1" effort="10" velocity="5"/>', HAND.format(
            mimic="")): r"joints \['finger'\] move no mass .* lock_joints=\['finger'\]",
    }  # fmt: skip
    for (kind, limit, extra), message in cases.items():
        _with_arm_joint(path, kind, limit, extra)
        with pytest.raises(ModelError, match=message):
            load_urdf(path, contact_sites=SOLES)


def test_locked_joints_keep_mass_and_frames(tmp_path: Path) -> None:
    """lock_joints fixes joints at a value: the reduced model has the full model's mass,
    CoM and frame placements at that value (Pinocchio on the full model as reference)."""
    path = _with_arm_joint(
        tmp_path / "b.urdf",
        "continuous",
        '<limit effort="10" velocity="5"/>',
        HAND.format(mimic='<mimic joint="shoulder" multiplier="2"/>'),
    )
    mannequin = load_urdf(path, contact_sites=SOLES, lock_joints={"shoulder": 0.7, "finger": -0.2})
    assert mannequin.joint_names == ("left_hip_pitch", "right_hip_pitch")
    assert (mannequin.nq, mannequin.nv) == (9, 8)
    full = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    assert mannequin.mass == pytest.approx(pin.computeTotalMass(full))
    q_full = pin.neutral(full)
    shoulder = full.joints[full.getJointId("shoulder")]
    q_full[shoulder.idx_q : shoulder.idx_q + 2] = (np.cos(0.7), np.sin(0.7))
    q_full[full.joints[full.getJointId("finger")].idx_q] = -0.2
    q_full[full.joints[full.getJointId("left_hip_pitch")].idx_q] = 0.3
    q = mannequin.neutral_configuration()
    q[mannequin.joint("left_hip_pitch").idx_q] = 0.3
    data_full = full.createData()
    pin.framesForwardKinematics(full, data_full, q_full)
    data = mannequin.create_data()
    pin.framesForwardKinematics(mannequin.model, data, q)
    for frame in ("hand", "left_foot_link", "arm"):
        expected = data_full.oMf[full.getFrameId(frame)]
        actual = data.oMf[mannequin.frame_id(frame)]
        np.testing.assert_allclose(actual.homogeneous, expected.homogeneous, atol=1e-12)
    np.testing.assert_allclose(
        pin.centerOfMass(mannequin.model, data, q), pin.centerOfMass(full, data_full, q_full),
        atol=1e-12,
    )  # fmt: skip
    with pytest.raises(ModelError, match=r"lock_joints: unknown joint 'elbow'; joints are"):
        load_urdf(path, lock_joints=["elbow", "shoulder", "finger"])
    with pytest.raises(ModelError, match=r"lock_joints: joint 'finger' at 2.0 is outside"):
        load_urdf(path, lock_joints={"shoulder": 0.0, "finger": 2.0})


def test_mjcf_loads_with_locked_joints(tmp_path: Path) -> None:
    """load_mjcf takes lock_joints too: the locked arm keeps its mass in the total."""
    mannequin = load_urdf(_write_biped(tmp_path / "b.urdf"), contact_sites=SOLES)
    exported = export_mjcf(mannequin, tmp_path / "b.xml")
    loaded = load_mjcf(exported, lock_joints={"shoulder": 0.5})
    assert loaded.joint_names == ("left_hip_pitch", "right_hip_pitch")
    assert loaded.mass == pytest.approx(mannequin.mass)
    q = mannequin.neutral_configuration()
    q[mannequin.joint("shoulder").idx_q] = 0.5
    com = pin.centerOfMass(mannequin.model, mannequin.create_data(), q)
    com_locked = pin.centerOfMass(
        loaded.model, loaded.create_data(), loaded.neutral_configuration()
    )
    np.testing.assert_allclose(com_locked, com, atol=1e-9)


def test_humanoid_written_y_up_is_named(tmp_path: Path) -> None:
    """A humanoid whose file is y up (ISB convention) would lie on its side in poise's z-up
    world: loading names the axes instead of returning a 0.3 m "stature"."""
    text = _write_biped(tmp_path / "b.urdf").read_text(encoding="utf-8")
    text = text.replace('<origin xyz="0.03 0 -0.5"/>', '<origin xyz="0.03 -0.5 0"/>')
    text = text.replace('<origin xyz="0 0.1 0"/>', '<origin xyz="0 0 0.1"/>')
    text = text.replace('<origin xyz="0 -0.1 0"/>', '<origin xyz="0 0 -0.1"/>')
    text = text.replace('<origin xyz="0 0.2 0.4"/>', '<origin xyz="0 0.4 0.2"/>')
    (tmp_path / "y_up.urdf").write_text(text, encoding="utf-8")
    message = r"spans 0.9 m along y but 0.3 m along z .* rotate its root link"
    with pytest.raises(ModelError, match=message):
        load_urdf(tmp_path / "y_up.urdf")


def test_site_placed_in_a_frame(tmp_path: Path) -> None:
    """A site given a position and rpy in a link frame (a sole under an ankle link) gets its
    own frame there: standing puts it, not the link, on the ground, at the placement
    Pinocchio composes from the link's."""
    offset = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 0.3), np.array([0.02, 0.0, -0.05]))
    sites = {
        side: {"frame": f"{name}_foot_link", "shape": "rectangle", "half_length": 0.1,
               "half_width": 0.04, "position": offset.translation.tolist(),
               "rpy": [0.0, 0.0, 0.3]}
        for side, name in (("l_sole", "left"), ("r_sole", "right"))
    }  # fmt: skip
    mannequin = load_urdf(_write_biped(tmp_path / "b.urdf"), contact_sites=sites)
    assert mannequin.contact_sites["l_sole"].frame == "l_sole_site"
    q = mannequin.posture("standing")
    data = mannequin.create_data()
    pin.framesForwardKinematics(mannequin.model, data, q)
    link = data.oMf[mannequin.frame_id("left_foot_link")]
    site = mannequin.site_placement(data, "l_sole")
    np.testing.assert_allclose(site.homogeneous, (link * offset).homogeneous, atol=1e-12)
    assert site.translation[2] == pytest.approx(0.0, abs=1e-9)
    assert link.translation[2] == pytest.approx(0.05, abs=1e-9)
    bad = {"frame": "left_foot_link", "position": [0.0, 0.0]}
    with pytest.raises(ModelError, match=r"site 'x': position must be 3 finite numbers \[m\]"):
        load_urdf(tmp_path / "b.urdf", contact_sites={"x": bad})
    with pytest.raises(ModelError, match=r"site 'x': unknown keys \['half_lenght'\]"):
        load_urdf(tmp_path / "b.urdf", contact_sites={"x": {"frame": "arm", "half_lenght": 1}})


def test_default_angle_hint_is_the_limit_nearest_zero(tmp_path: Path) -> None:
    """A knee ranging over [−160°, −2°] (MuJoCo's humanoid) is offered −2°, not −160°."""
    text = _write_biped(tmp_path / "b.urdf").read_text(encoding="utf-8")
    text = text.replace('lower="-1.0" upper="1"', 'lower="-2.79253" upper="-0.0349066"')
    (tmp_path / "b.urdf").write_text(text, encoding="utf-8")
    mannequin = load_urdf(tmp_path / "b.urdf", contact_sites=SOLES)
    with pytest.raises(ModelError, match=r"e.g. posture\(\{'shoulder': -0.0349066\}\)"):
        mannequin.posture("standing")


def test_max_torques_fill_what_the_file_lacks(tmp_path: Path) -> None:
    """An MJCF joint without actuatorfrcrange has τ_max = inf; max_torques sets it, in URDF
    and MJCF alike, and the controller's bounds (torque_limits) follow."""
    mannequin = load_urdf(_write_biped(tmp_path / "b.urdf"), contact_sites=SOLES)
    text = export_mjcf(mannequin, tmp_path / "b.xml").read_text(encoding="utf-8")
    text = re.sub(r' actuatorfrcrange="[^"]*"', "", text)
    (tmp_path / "bare.xml").write_text(text, encoding="utf-8")
    assert np.all(np.isinf(load_mjcf(tmp_path / "bare.xml").torque_limits))
    loaded = load_mjcf(tmp_path / "bare.xml", max_torques={"shoulder": 12.0})
    assert loaded.joint("shoulder").max_torque == 12.0
    assert np.isinf(loaded.joint("left_hip_pitch").max_torque)
    urdf = load_urdf(tmp_path / "b.urdf", max_torques={"left_hip_pitch": 80.0})
    np.testing.assert_array_equal(urdf.torque_limits, [80.0, 50.0, 10.0])
    with pytest.raises(ModelError, match=r"max_torques: unknown joint 'elbow'"):
        load_urdf(tmp_path / "b.urdf", max_torques={"elbow": 1.0})
    with pytest.raises(ModelError, match=r"max_torques: joint 'shoulder' needs a torque >= 0"):
        load_mjcf(tmp_path / "bare.xml", max_torques={"shoulder": -1.0})


def test_file_with_its_own_floating_root_keeps_it(tmp_path: Path) -> None:
    """A URDF written with a massless 'world' link and a floating joint to the pelvis (G1's
    file for MuJoCo) loads with that joint as the free-flyer root: same mass, nv and frame
    placements as the file without it."""
    plain = load_urdf(_write_biped(tmp_path / "b.urdf"), contact_sites=SOLES)
    text = (
        (tmp_path / "b.urdf")
        .read_text(encoding="utf-8")
        .replace(
            '<robot name="biped">',
            '<robot name="biped"><link name="world"/><joint name="float" type="floating">'
            '<parent link="world"/><child link="torso"/></joint>',
        )
    )
    (tmp_path / "floating.urdf").write_text(text, encoding="utf-8")
    floating = load_urdf(tmp_path / "floating.urdf", contact_sites=SOLES)
    assert floating.root_joint == "float"
    assert (floating.nq, floating.nv, floating.joint_names) == (
        plain.nq, plain.nv, plain.joint_names
    )  # fmt: skip
    assert floating.mass == pytest.approx(plain.mass)
    q = plain.posture({"shoulder": 0.4, "left_hip_pitch": -0.2})
    data, data_plain = floating.create_data(), plain.create_data()
    pin.framesForwardKinematics(floating.model, data, q)
    pin.framesForwardKinematics(plain.model, data_plain, q)
    for frame in ("left_foot_link", "arm", "torso"):
        np.testing.assert_allclose(
            data.oMf[floating.frame_id(frame)].homogeneous,
            data_plain.oMf[plain.frame_id(frame)].homogeneous,
            atol=1e-12,
        )


def test_mjcf_equalities_are_named(tmp_path: Path) -> None:
    """Pinocchio drops MJCF <equality>: a joint coupling or a loop is named with its fix, a
    coupling whose joint is locked loads, an inactive one is ignored."""
    mannequin = load_urdf(_write_biped(tmp_path / "b.urdf"), contact_sites=SOLES)
    text = export_mjcf(mannequin, tmp_path / "b.xml").read_text(encoding="utf-8")
    couple = '<equality><joint joint1="left_hip_pitch" joint2="right_hip_pitch"/></equality>'
    cases = {
        couple: r"couples joints \['left_hip_pitch', 'right_hip_pitch'\], .* lock_joints=",
        '<equality><weld name="w" body1="arm"/></equality>': r"<weld> closes a loop \(w\)",
    }
    for element, message in cases.items():
        (tmp_path / "e.xml").write_text(text.replace("</mujoco>", element + "</mujoco>"))
        with pytest.raises(ModelError, match=message):
            load_mjcf(tmp_path / "e.xml")
    (tmp_path / "e.xml").write_text(text.replace("</mujoco>", couple + "</mujoco>"))
    locked = load_mjcf(tmp_path / "e.xml", lock_joints=["right_hip_pitch"])
    assert locked.joint_names == ("left_hip_pitch", "shoulder")
    inactive = couple.replace("<joint ", '<joint active="false" ')
    (tmp_path / "e.xml").write_text(text.replace("</mujoco>", inactive + "</mujoco>"))
    assert load_mjcf(tmp_path / "e.xml").nv == mannequin.nv


def test_prismatic_joint_positions_are_metres(tmp_path: Path) -> None:
    """A prismatic joint's posture value is metres, also with degrees=True (not converted as
    an angle), and its range is stated in metres."""
    text = _write_biped(tmp_path / "b.urdf").read_text(encoding="utf-8")
    text = text.replace(
        '<joint name="shoulder" type="revolute">', '<joint name="shoulder" type="prismatic">'
    )
    text = text.replace(
        'lower="-1.0" upper="1" effort="10"', 'lower="-0.1" upper="0.2" effort="10"'
    )
    (tmp_path / "p.urdf").write_text(text, encoding="utf-8")
    mannequin = load_urdf(tmp_path / "p.urdf", contact_sites=SOLES)
    q = mannequin.posture({"shoulder": 0.15, "left_hip_pitch": 10.0}, degrees=True)
    assert q[mannequin.joint("shoulder").idx_q] == pytest.approx(0.15)
    assert q[mannequin.joint("left_hip_pitch").idx_q] == pytest.approx(np.radians(10.0))
    with pytest.raises(
        ModelError, match=r"'shoulder' \(prismatic\): position 0.5 m outside .*\[-0.1, 0.2\] m"
    ):
        mannequin.posture({"shoulder": 0.5}, degrees=True)
