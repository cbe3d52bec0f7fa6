"""Build the anthropometric 19-segment, 37-joint mannequin as a Pinocchio model.

The root joint ``humanoid_root`` is a free flyer carrying the pelvis (nq = 7 + 37
= 44, nv = 6 + 37 = 43). Segment parameters come from
:mod:`poise.model.anthropometry` (de Leva 1996), joints from
:mod:`poise.model.joint_tables`, contact sites from :mod:`poise.model.sites`.
"""

from __future__ import annotations

import itertools
import math
from typing import Final

import numpy as np
import pinocchio as pin

from poise.errors import ModelError
from poise.model.anthropometry import SEXES, BodyLayout, compute_body_layout
from poise.model.joint_tables import joint_spec_table
from poise.model.mannequin import Joint, Mannequin, Segment
from poise.model.shapes import CollisionShape
from poise.model.sites import build_contact_sites

__all__ = ["MAX_MASS", "MAX_STATURE", "ROOT_JOINT", "SEGMENT_PARENTS", "build_mannequin"]

MAX_STATURE: Final[float] = 2.5  # [m]
MAX_MASS: Final[float] = 650.0  # [kg], above the heaviest person recorded
"""Largest stature accepted by :func:`build_mannequin`."""
ROOT_JOINT: Final[str] = "humanoid_root"
MAX_JOINT_VELOCITY: Final[float] = 20.0  # [rad/s], a generous bound for every joint

SEGMENT_PARENTS: Final[dict[str, str]] = {
    "abdomen": "pelvis",
    "thorax": "abdomen",
    "neck": "thorax",
    "head": "neck",
    **{
        f"{side}_{child}": (f"{side}_{parent}" if parent != "thorax" else parent)
        for side in ("l", "r")
        for child, parent in (
            ("upper_arm", "thorax"),
            ("forearm", "upper_arm"),
            ("hand", "forearm"),
        )
    },
    **{
        f"{side}_{child}": (f"{side}_{parent}" if parent != "pelvis" else parent)
        for side in ("l", "r")
        for child, parent in (
            ("thigh", "pelvis"),
            ("shank", "thigh"),
            ("foot", "shank"),
            ("toes", "foot"),
        )
    },
}
"""Parent of each segment in the kinematic tree (the pelvis is the root)."""


def _validate(stature: float, mass: float, sex: str) -> tuple[float, float, str]:
    try:
        stature_value = float(stature)
    except (TypeError, ValueError):
        raise ModelError(f"stature must be a number in metres, got {stature!r}") from None
    if not math.isfinite(stature_value) or not 0.0 < stature_value <= MAX_STATURE:
        raise ModelError(
            f"stature must be in (0, {MAX_STATURE}] m, got {stature!r}; give the stature in metres"
        )
    try:
        mass_value = float(mass)
    except (TypeError, ValueError):
        raise ModelError(f"mass must be a number in kilograms, got {mass!r}") from None
    if not math.isfinite(mass_value) or not 0.0 < mass_value <= MAX_MASS:
        raise ModelError(
            f"mass must be in (0, {MAX_MASS:g}] kg, got {mass!r}; give the body mass in kilograms"
        )
    if not isinstance(sex, str) or sex.lower() not in SEXES:
        raise ModelError(f"sex must be one of {SEXES}, got {sex!r}")
    return stature_value, mass_value, sex.lower()


def _collision_shapes(layout: BodyLayout, name: str) -> tuple[CollisionShape, ...]:
    """Simple collision shapes of a segment, in its frame (standing posture axes)."""
    seg = layout.segments[name]
    d = layout.dimensions
    base = name[2:] if name[:2] in ("l_", "r_") else name
    length = seg.length
    if base in ("pelvis", "abdomen", "thorax"):
        return (
            CollisionShape.box(
                (d["trunk_half_depth"], d["trunk_half_width"], 0.5 * length),
                np.array([0.0, 0.0, 0.5 * length]),
            ),
        )
    if base == "neck":
        return (
            CollisionShape.capsule_between(np.zeros(3), np.array([0, 0, length]), d["neck_radius"]),
        )
    if base == "head":
        return (CollisionShape.sphere(d["head_radius"], np.array([0.0, 0.0, 0.5 * length])),)
    radii = {
        "upper_arm": d["upper_arm_radius"],
        "forearm": d["forearm_radius"],
        "thigh": d["thigh_radius"],
        "shank": d["shank_radius"],
    }
    if base in radii:
        return (
            CollisionShape.capsule_between(np.zeros(3), np.array([0, 0, -length]), radii[base]),
        )
    if base == "hand":
        tip = d["hand_tip_length"]
        return (
            CollisionShape.box(
                (0.5 * d["hand_breadth"], 0.5 * d["hand_thickness"], 0.5 * tip),
                np.array([0.0, 0.0, -0.5 * tip]),
            ),
        )
    if base == "foot":
        # Bottom face = the sole rectangle (heel to toe tip, foot breadth), on z = 0.
        half_height = 0.5 * d["ankle_height"]
        return (
            CollisionShape.box(
                (0.5 * d["foot_length"], 0.5 * d["foot_breadth"], half_height),
                np.array(
                    [d["heel_x"] + 0.5 * d["foot_length"], 0.0, -d["ankle_height"] + half_height]
                ),
            ),
        )
    if base == "toes":
        return (
            CollisionShape.box(
                (0.5 * d["toes_length"], 0.5 * d["foot_breadth"], d["mtp_height"]),
                np.array([0.5 * d["toes_length"], 0.0, 0.0]),
            ),
        )
    raise ModelError(f"no collision shape is defined for segment {name!r}")  # pragma: no cover


def build_mannequin(stature: float, mass: float, sex: str = "male") -> Mannequin:
    """Build the anthropometric mannequin of ``stature`` [m], ``mass`` [kg] and ``sex``.

    19 segments (pelvis, abdomen, thorax, neck, head; left/right upper arm,
    forearm, hand, thigh, shank, foot, toes) and 37 revolute joints under a
    free-floating pelvis, with de Leva (1996) mass geometry scaled by stature,
    total mass exactly ``mass``, published ranges of motion and maximal torques
    scaled by ``mass``, and the contact sites of :mod:`poise.model.sites`.

    Raises :class:`ModelError` for a stature outside (0, 2.5] m, a mass ≤ 0, or a
    sex other than ``"male"`` / ``"female"``.
    """
    stature, mass, sex = _validate(stature, mass, sex)
    layout = compute_body_layout(stature, mass, sex)

    model = pin.Model()
    model.name = f"poise_mannequin_{sex}_{stature:.3f}m_{mass:.1f}kg"
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), ROOT_JOINT)
    root_frame = model.addJointFrame(root, 0)

    segment_joint: dict[str, int] = {}
    segment_frame: dict[str, int] = {}
    segments: list[Segment] = []

    def attach(name: str, joint_id: int, previous_frame: int) -> None:
        params = layout.segments[name]
        inertia = pin.Inertia(params.mass, params.com, params.inertia)
        model.appendBodyToJoint(joint_id, inertia, pin.SE3.Identity())
        frame = model.addBodyFrame(name, joint_id, pin.SE3.Identity(), previous_frame)
        segment_joint[name] = joint_id
        segment_frame[name] = frame
        segments.append(
            Segment(
                name=name,
                mass=params.mass,
                length=params.length,
                com=params.com,
                inertia=params.inertia,
                frame=name,
                joint=model.names[joint_id],
                collision=_collision_shapes(layout, name),
            )
        )

    attach("pelvis", root, root_frame)

    joints: list[Joint] = []
    for segment_name, group in itertools.groupby(joint_spec_table(), key=lambda row: row[1]):
        parent = SEGMENT_PARENTS[segment_name]
        parent_joint = segment_joint[parent]
        parent_frame = segment_frame[parent]
        offset = layout.segments[segment_name].origin - layout.segments[parent].origin
        placement = pin.SE3(np.eye(3), offset)  # the first joint sits at the segment origin
        for joint_name, _, axis, spec in group:
            max_torque = spec.torque_per_kg * mass  # [N·m]
            lower, upper = math.radians(spec.lower_deg), math.radians(spec.upper_deg)
            joint_id = model.addJoint(
                parent_joint,
                pin.JointModelRevoluteUnaligned(axis),
                placement,
                joint_name,
                np.array([max_torque]),
                np.array([MAX_JOINT_VELOCITY]),
                np.array([lower]),
                np.array([upper]),
            )
            parent_frame = model.addJointFrame(joint_id, parent_frame)
            parent_joint = joint_id
            placement = pin.SE3.Identity()  # the next joints of the group chain in place
            joints.append(
                Joint(
                    name=joint_name,
                    lower=lower,
                    upper=upper,
                    max_torque=max_torque,
                    idx_q=int(model.joints[joint_id].idx_q),
                    idx_v=int(model.joints[joint_id].idx_v),
                    axis=(float(axis[0]), float(axis[1]), float(axis[2])),
                    segment=segment_name,
                )
            )
        attach(segment_name, parent_joint, parent_frame)

    sites = build_contact_sites(model, layout, segment_joint, segment_frame)
    dims = layout.dimensions
    seat_height = float(layout.landmarks["knee"][2] - dims["thigh_radius"])
    # Segments in tree order of the model (pelvis first).
    order = {name: i for i, name in enumerate(["pelvis", *SEGMENT_PARENTS])}
    segments.sort(key=lambda segment: order[segment.name])
    joints.sort(key=lambda joint: joint.idx_v)
    return Mannequin(
        model=model,
        stature=stature,
        mass=mass,
        sex=sex,
        segments=tuple(segments),
        joints=tuple(joints),
        contact_sites=sites,
        root_joint=ROOT_JOINT,
        seat_height=seat_height,
        metadata={"layout": layout, "kind": "anthropometric"},
    )
