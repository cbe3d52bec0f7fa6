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
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.errors import ModelError
from poise.model.mannequin import ContactSite, Joint, Mannequin, Segment

__all__ = [
    "JointLocks",
    "SiteSpec",
    "export_path",
    "joint_axis",
    "lock_model_joints",
    "mannequin_from_model",
    "massless_joints",
    "primary_body_frame",
    "set_max_torques",
]

SiteSpec = ContactSite | Mapping[str, Any]
JointLocks = Mapping[str, float] | Sequence[str]
"""Joints to fix: names (fixed at 0) or name → value [rad, or m for a prismatic joint]."""
MASSLESS: Final[float] = 1e-12  # [kg], a body lighter than this is no segment
INERTIA_TOLERANCE: Final[float] = 1e-9  # [-], relative to the largest principal moment
INERTIA_FLOOR: Final[float] = 1e-12  # [kg·m²], a moment above −this is rounding (1 g, 0.03 mm)
UPRIGHT_RATIO: Final[float] = 0.5  # [-], least height / width of a z-up humanoid at neutral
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


def _lock_hint(names: Sequence[str]) -> str:
    return f"lock_joints={list(names)!r}"


def _check_joint_kind(model: pin.Model, joint_id: int) -> None:
    """Raise :class:`ModelError` naming joint ``joint_id`` unless it is a one-DoF joint."""
    joint_model = model.joints[joint_id]
    name = str(model.names[joint_id])
    if joint_model.nq == 2 and joint_model.nv == 1:
        raise ModelError(
            f"joint {name!r} is continuous (unbounded, {joint_model.shortname()} with "
            "q = (cos θ, sin θ)), which poise does not model; give it type 'revolute' and "
            f"<limit lower upper> in the file, or fix it with {_lock_hint([name])}"
        )
    if joint_model.shortname() == "JointModelFreeFlyer":
        raise ModelError(
            f"joint {name!r} is a second free flyer (a URDF 'floating' joint below the root "
            "link): poise adds the free-flyer root itself (or keeps a floating joint on a "
            "massless root link); make it 'fixed' in the file, or fix it with "
            f"{_lock_hint([name])}"
        )
    if joint_model.nv != 1:
        raise ModelError(
            f"joint {name!r} ({joint_model.shortname()}) has {joint_model.nv} DoF; poise "
            "handles a free-flyer root and one-DoF joints only: split it into one-DoF "
            f"joints in the file, or fix it with {_lock_hint([name])}"
        )
    try:
        joint_axis(joint_model)
    except ModelError as error:
        raise ModelError(f"joint {name!r}: {error}; or fix it with {_lock_hint([name])}") from None


def massless_joints(model: pin.Model) -> list[str]:
    """Return the joints (root excluded) that move no mass [kg]: their subtree is massless."""
    data = model.createData()
    pin.computeSubtreeMasses(model, data)
    return [
        str(model.names[joint_id])
        for joint_id in range(2, model.njoints)
        if float(data.mass[joint_id]) <= MASSLESS
    ]


def _lock_value(model: pin.Model, name: str, value: Any) -> tuple[int, float]:
    if not model.existJointName(name) or model.getJointId(name) <= 1:
        movable = [str(model.names[j]) for j in range(2, model.njoints)]
        raise ModelError(f"lock_joints: unknown joint {name!r}; joints are {movable}")
    joint_id = int(model.getJointId(name))
    try:
        angle = float(value)
    except (TypeError, ValueError):
        raise ModelError(f"lock_joints: joint {name!r} needs a number, got {value!r}") from None
    joint_model = model.joints[joint_id]
    if joint_model.nq == 1:
        lower = float(model.lowerPositionLimit[joint_model.idx_q])
        upper = float(model.upperPositionLimit[joint_model.idx_q])
        if not (math.isfinite(angle) and lower <= angle <= upper):
            raise ModelError(
                f"lock_joints: joint {name!r} at {angle!r} is outside its range "
                f"[{lower:.6g}, {upper:.6g}]; give a value in range"
            )
    elif not math.isfinite(angle):
        raise ModelError(f"lock_joints: joint {name!r} needs a finite value, got {angle!r}")
    return joint_id, angle


def lock_model_joints(model: pin.Model, lock: JointLocks) -> pin.Model:
    """Return ``model`` with the joints of ``lock`` fixed (Pinocchio's ``buildReducedModel``).

    ``lock`` names joints fixed at 0, or maps names to the value they are fixed at
    [rad, or m for a prismatic joint]; a continuous joint takes its angle θ [rad].
    The links of a locked joint join its parent's body, masses and frames kept.
    Raises :class:`ModelError` for an unknown joint or a value out of range.
    """
    if isinstance(lock, str):
        raise ModelError(f"lock_joints must be a list of joint names or a mapping, got {lock!r}")
    values = dict(lock) if isinstance(lock, Mapping) else dict.fromkeys(lock, 0.0)
    if not values:
        return model
    reference = pin.neutral(model)
    joint_ids = []
    for name, value in values.items():
        joint_id, angle = _lock_value(model, str(name), value)
        joint_model = model.joints[joint_id]
        if joint_model.nq == 2:
            reference[joint_model.idx_q : joint_model.idx_q + 2] = (
                math.cos(angle),
                math.sin(angle),
            )
        else:
            reference[joint_model.idx_q : joint_model.idx_q + joint_model.nq] = angle
        joint_ids.append(joint_id)
    reduced = pin.buildReducedModel(model, sorted(joint_ids), reference)
    reduced.name = model.name
    return reduced


def set_max_torques(model: pin.Model, max_torques: Mapping[str, float] | None) -> None:
    """Set the maximal torque τ_max [N·m, or N for a prismatic joint] of the named joints.

    For files that give none or a wrong one: an MJCF joint without
    ``actuatorfrcrange`` has τ_max = inf (its motors' gear × ctrlrange are not read).
    Raises :class:`ModelError` for an unknown joint or a value that is not ≥ 0.
    """
    for name, value in (max_torques or {}).items():
        if not model.existJointName(str(name)) or model.getJointId(str(name)) <= 1:
            movable = [str(model.names[j]) for j in range(2, model.njoints)]
            raise ModelError(f"max_torques: unknown joint {name!r}; joints are {movable}")
        try:
            torque = float(value)
        except (TypeError, ValueError):
            torque = math.nan
        if not torque >= 0.0:
            raise ModelError(
                f"max_torques: joint {name!r} needs a torque >= 0 [N·m], got {value!r}"
            )
        joint_model = model.joints[model.getJointId(str(name))]
        model.effortLimit[joint_model.idx_v : joint_model.idx_v + joint_model.nv] = torque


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


_SITE_KEYS: Final[frozenset[str]] = frozenset(
    ("frame", "shape", "half_length", "half_width", "position", "rpy")
)


def _site_vector(name: str, key: str, value: Any) -> np.ndarray:
    try:
        vector = np.array(value, dtype=float)
    except (TypeError, ValueError):
        vector = np.empty(0)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        unit = "[m]" if key == "position" else "[rad] (roll, pitch, yaw)"
        raise ModelError(
            f"contact site {name!r}: {key} must be 3 finite numbers {unit}, got {value!r}"
        )
    return vector


def _site_frame(model: pin.Model, name: str, spec: Mapping[str, Any]) -> str:
    """Return the frame of site ``name``: ``spec["frame"]``, or a new frame placed on it.

    With ``position`` [m] and/or ``rpy`` [rad] (URDF's roll, pitch, yaw) in
    ``spec``, an operational frame ``<name>_site`` is added to ``model`` at that
    placement in ``spec["frame"]`` (e.g. the sole under an ankle link).
    """
    parent = str(spec["frame"])
    if "position" not in spec and "rpy" not in spec:
        return parent
    if not model.existFrame(parent):
        raise ModelError(f"contact site {name!r}: frame {parent!r} is not a frame of the model")
    position = _site_vector(name, "position", spec.get("position", (0.0, 0.0, 0.0)))
    rpy = _site_vector(name, "rpy", spec.get("rpy", (0.0, 0.0, 0.0)))
    frame_name = f"{name}_site"
    if model.existFrame(frame_name):
        raise ModelError(
            f"contact site {name!r}: the model already has a frame {frame_name!r}; "
            "name the site differently"
        )
    parent_id = int(model.getFrameId(parent))
    parent_frame = model.frames[parent_id]
    placement = parent_frame.placement * pin.SE3(pin.rpy.rpyToMatrix(*rpy), position)
    model.addFrame(
        pin.Frame(
            frame_name, parent_frame.parentJoint, parent_id, placement, pin.FrameType.OP_FRAME
        ),
        False,
    )
    return frame_name


def _site(model: pin.Model, name: str, spec: SiteSpec) -> ContactSite:
    if isinstance(spec, ContactSite):
        return (
            spec
            if spec.name == name
            else ContactSite(name, spec.frame, spec.shape, spec.half_length, spec.half_width)
        )
    if not isinstance(spec, Mapping) or "frame" not in spec:
        raise ModelError(
            f"contact site {name!r}: give a ContactSite or a mapping with 'frame', 'shape', "
            f"'half_length', 'half_width' (and optionally 'position', 'rpy'); got {spec!r}"
        )
    unknown = sorted(str(key) for key in spec if key not in _SITE_KEYS)
    if unknown:
        raise ModelError(
            f"contact site {name!r}: unknown keys {unknown}; the keys are {sorted(_SITE_KEYS)}"
        )
    shape = str(spec.get("shape", "point"))
    return ContactSite(
        name,
        _site_frame(model, name, spec),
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


def _frame_extents(model: pin.Model) -> np.ndarray:
    """Return the extent [m] along x, y, z of the frame origins in the neutral configuration."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    points = np.array([placement.translation for placement in data.oMf])
    return np.asarray(points.max(axis=0) - points.min(axis=0))


def _check_upright(model: pin.Model, extents: np.ndarray) -> None:
    """Raise :class:`ModelError` if the neutral body is much wider than tall (not z up).

    poise's world is z up and its postures stand the root upright, so a humanoid
    written y up (an ISB model) would lie on its side: its height along z is then
    less than :data:`UPRIGHT_RATIO` of its largest horizontal extent.
    """
    horizontal = float(max(extents[0], extents[1]))
    if horizontal > 0.0 and extents[2] < UPRIGHT_RATIO * horizontal:
        axis = "x" if extents[0] >= extents[1] else "y"
        raise ModelError(
            f"model {model.name!r} spans {horizontal:.3g} m along {axis} but {extents[2]:.3g} m "
            "along z in its neutral configuration: poise's world is z up (x forward) and its "
            "postures stand the root upright, so the body would lie on its side; rotate its "
            "root link in the file so that z is up"
        )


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
            _check_joint_kind(model, joint_id)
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
    massless = massless_joints(model)
    if massless:
        raise ModelError(
            f"joints {massless} move no mass (their links and all links beyond are "
            "massless), so the mass matrix is singular and no engine can simulate them; "
            f"give those links masses, or fix the joints with {_lock_hint(massless)}"
        )
    extents = _frame_extents(model)
    _check_upright(model, extents)
    sites = {name: _site(model, name, spec) for name, spec in (contact_sites or {}).items()}
    return Mannequin(
        model=model,
        stature=float(extents[2]) if stature is None else float(stature),
        mass=float(pin.computeTotalMass(model)),
        sex=sex,
        segments=tuple(segments),
        joints=tuple(joints),
        contact_sites=sites,
        root_joint=str(model.names[1]),
        seat_height=seat_height,
        metadata={"kind": "loaded", "source": source},
    )
