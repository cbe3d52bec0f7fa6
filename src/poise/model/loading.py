"""Wrap any floating-base Pinocchio model (from URDF or MJCF) in the :class:`Mannequin` interface.

The root must be a free flyer; every other joint must have one degree of
freedom. Segments are the bodies with mass (named after their BODY frame, or
after their joint); their length is the distance from the joint to the farthest
child joint (twice the CoM distance for a leaf). Contact sites are given by the
caller, by frame name and dimensions.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.errors import ModelError
from poise.model.mannequin import ContactSite, Joint, Mannequin, Segment

__all__ = ["SiteSpec", "export_path", "joint_axis", "mannequin_from_model", "primary_body_frame"]

SiteSpec = ContactSite | Mapping[str, Any]
MASSLESS: Final[float] = 1e-12  # [kg], a body lighter than this is no segment
INERTIA_TOLERANCE: Final[float] = 1e-9  # [-], relative to the largest principal moment
INERTIA_FLOOR: Final[float] = 1e-12  # [kg·m²], a moment above −this is rounding (1 g, 0.03 mm)
IDENTITY_TOLERANCE: Final[float] = 1e-12  # [m, -], a placement this close to I is the identity

_REVOLUTE_AXES: Final[dict[str, tuple[float, float, float]]] = {
    "JointModelRX": (1.0, 0.0, 0.0),
    "JointModelRY": (0.0, 1.0, 0.0),
    "JointModelRZ": (0.0, 0.0, 1.0),
}
_PRISMATIC_AXES: Final[dict[str, tuple[float, float, float]]] = {
    "JointModelPX": (1.0, 0.0, 0.0),
    "JointModelPY": (0.0, 1.0, 0.0),
    "JointModelPZ": (0.0, 0.0, 1.0),
}


def joint_axis(joint_model: pin.JointModel) -> tuple[str, np.ndarray]:
    """Return ``("revolute" | "prismatic", axis)`` of a one-DoF Pinocchio joint."""
    name = joint_model.shortname()
    if name in _REVOLUTE_AXES:
        return "revolute", np.array(_REVOLUTE_AXES[name])
    if name in _PRISMATIC_AXES:
        return "prismatic", np.array(_PRISMATIC_AXES[name])
    if name in ("JointModelRevoluteUnaligned", "JointModelRevoluteUnboundedUnaligned"):
        return "revolute", np.array(joint_model.extract().axis, dtype=float)
    if name == "JointModelPrismaticUnaligned":
        return "prismatic", np.array(joint_model.extract().axis, dtype=float)
    raise ModelError(
        f"joint type {name} is not supported: poise handles a free-flyer root and "
        "one-DoF revolute or prismatic joints"
    )


def is_identity(placement: pin.SE3) -> bool:
    """Whether ``placement`` is the identity (within :data:`IDENTITY_TOLERANCE`)."""
    return bool(
        np.allclose(placement.rotation, np.eye(3), atol=IDENTITY_TOLERANCE)
        and np.allclose(placement.translation, 0.0, atol=IDENTITY_TOLERANCE)
    )


def primary_body_frame(model: pin.Model, joint_id: int) -> str | None:
    """Return the name of the BODY frame that coincides with joint ``joint_id``'s frame."""
    for frame in model.frames:
        if (
            frame.parentJoint == joint_id
            and frame.type == pin.FrameType.BODY
            and is_identity(frame.placement)
        ):
            return str(frame.name)
    return None


def _site(name: str, spec: SiteSpec) -> ContactSite:
    if isinstance(spec, ContactSite):
        return (
            spec
            if spec.name == name
            else ContactSite(name, spec.frame, spec.shape, spec.half_length, spec.half_width)
        )
    if not isinstance(spec, Mapping) or "frame" not in spec:
        raise ModelError(
            f"contact site {name!r}: give a ContactSite or a mapping with 'frame', 'shape', "
            f"'half_length', 'half_width'; got {spec!r}"
        )
    shape = str(spec.get("shape", "point"))
    return ContactSite(
        name,
        str(spec["frame"]),
        shape,
        float(spec.get("half_length", 0.0)),
        float(spec.get("half_width", 0.0)),
    )


def _segment_length(model: pin.Model, joint_id: int) -> float:
    children = [
        float(np.linalg.norm(model.jointPlacements[child].translation))
        for child in range(1, model.njoints)
        if model.parents[child] == joint_id
    ]
    longest = max(children, default=0.0)
    if longest > 0.0:
        return longest
    return 2.0 * float(np.linalg.norm(model.inertias[joint_id].lever))


def _estimate_stature(model: pin.Model) -> float:
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    heights = [placement.translation[2] for placement in data.oMf]
    return float(max(heights) - min(heights))


def export_path(path: str | os.PathLike[str], kind: str) -> Path:
    """Return ``path`` as a file to write a ``kind`` model into, its folders created.

    Raises :class:`ModelError` if ``path`` is a folder or a folder on it is a file.
    """
    target = Path(path)
    if target.is_dir():
        raise ModelError(
            f"{kind} path {str(target)!r} is a folder; give a file name, e.g. "
            f"{str(target / ('mannequin.' + kind.lower()))!r}"
        )
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError) as error:
        raise ModelError(
            f"{kind} path {str(target)!r}: cannot create its folder ({error.strerror}); "
            "a part of the path is a file"
        ) from error
    return target


def _check_inertia(body: str, inertia: pin.Inertia) -> None:
    """Raise :class:`ModelError` unless ``body`` has a physical inertia.

    ``body`` is a link, with the links fixed to it merged in.

    Its mass must be finite and ≥ 0 [kg] and its rotational inertia about the CoM
    symmetric positive semi-definite [kg·m²]: no principal moment below
    −max(:data:`INERTIA_TOLERANCE` × the largest, :data:`INERTIA_FLOOR`), so that the
    rounding of a point mass written as zeros (−5·10⁻²⁰ kg·m² in real files) passes.
    """
    mass = float(inertia.mass)
    rotational = np.asarray(inertia.inertia, dtype=float)
    if not (math.isfinite(mass) and np.isfinite(rotational).all()):
        raise ModelError(f"body {body!r}: mass and inertia must be finite")
    if mass < 0.0:
        raise ModelError(f"body {body!r}: mass must be ≥ 0 kg, got {mass:g}; fix the link's mass")
    moments = np.linalg.eigvalsh(0.5 * (rotational + rotational.T))
    if moments[0] < -max(INERTIA_TOLERANCE * float(moments[-1]), INERTIA_FLOOR):
        raise ModelError(
            f"body {body!r}: rotational inertia must be positive semi-definite, "
            f"got principal moments {np.round(moments, 9).tolist()} kg·m²; fix the link's "
            "inertia tensor"
        )


def mannequin_from_model(
    model: pin.Model,
    contact_sites: Mapping[str, SiteSpec] | None = None,
    stature: float | None = None,
    sex: str = "unspecified",
    seat_height: float = math.nan,
    source: str = "",
) -> Mannequin:
    """Return a :class:`Mannequin` around ``model`` (which must not be modified afterwards)."""
    if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
        raise ModelError(
            f"model {model.name!r}: the root joint must be a free flyer; load it with one"
        )
    joints: list[Joint] = []
    segments: list[Segment] = []
    for joint_id in range(1, model.njoints):
        joint_model = model.joints[joint_id]
        name = str(model.names[joint_id])
        if joint_id > 1:
            if joint_model.nv != 1:
                raise ModelError(
                    f"joint {name!r} has {joint_model.nv} DoF; poise handles one-DoF joints only"
                )
            kind, axis = joint_axis(joint_model)
            effort = float(model.effortLimit[joint_model.idx_v])
            joints.append(
                Joint(
                    name=name,
                    lower=float(model.lowerPositionLimit[joint_model.idx_q]),
                    upper=float(model.upperPositionLimit[joint_model.idx_q]),
                    max_torque=effort,
                    idx_q=int(joint_model.idx_q),
                    idx_v=int(joint_model.idx_v),
                    axis=(float(axis[0]), float(axis[1]), float(axis[2])),
                    kind=kind,
                    segment=primary_body_frame(model, joint_id) or name,
                )
            )
        inertia = model.inertias[joint_id]
        _check_inertia(primary_body_frame(model, joint_id) or name, inertia)
        if inertia.mass > MASSLESS:
            frame = primary_body_frame(model, joint_id)
            if frame is None:
                frame_id = model.addBodyFrame(f"{name}_body", joint_id, pin.SE3.Identity(), 0)
                frame = str(model.frames[frame_id].name)
            segments.append(
                Segment(
                    name=frame,
                    mass=float(inertia.mass),
                    length=_segment_length(model, joint_id),
                    com=np.array(inertia.lever),
                    inertia=np.array(inertia.inertia),
                    frame=frame,
                    joint=name,
                )
            )
    if not segments:
        raise ModelError(
            f"model {model.name!r} has no body with a positive mass; give its links "
            "<inertial> masses (URDF) or bodies masses (MJCF)"
        )
    sites = {name: _site(name, spec) for name, spec in (contact_sites or {}).items()}
    return Mannequin(
        model=model,
        stature=_estimate_stature(model) if stature is None else float(stature),
        mass=float(pin.computeTotalMass(model)),
        sex=sex,
        segments=tuple(segments),
        joints=tuple(joints),
        contact_sites=sites,
        root_joint=str(model.names[1]),
        seat_height=seat_height,
        metadata={"kind": "loaded", "source": source},
    )
