"""A scenario body loaded from a URDF or MJCF file: its fields read, and the body built.

::

    body:
      urdf: models/robot.urdf      # or  mjcf: models/robot.xml; relative to the scenario file
      contact_sites:               # as poise.model.load_urdf / load_mjcf take them
        l_sole: {frame: left_sole_link, shape: rectangle, half_length: 0.1, half_width: 0.05}
        l_heel: {frame: left_ankle, position: [-0.05, 0, -0.08], rpy: [0, 0, 0]}   # [m], [rad]
      lock_joints: [left_gripper]  # or {left_gripper: 0.2}  [rad, m]: joints fixed
      max_torques: {knee: 150}     # [N·m], replacing the file's efforts
      stature: 1.7                 # [m], optional
      posture: standing            # a named posture, or {joint: degrees (metres if prismatic)}
      ground: [l_sole, r_sole]     # joint-angle postures: the sites resting flat on z = 0

:func:`read_model_body` validates the fields (and that the file exists) when the
scenario is read; :func:`build_model_body` loads the model with
:func:`poise.model.load_urdf` or :func:`poise.model.load_mjcf` and puts it in its
posture with :meth:`poise.model.Mannequin.posture`, when the scenario is built.
Errors name the field (``body.contact_sites.l_sole.frame``) and the fix.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Final

import numpy as np

from poise.errors import ModelError, ScenarioError
from poise.model.mannequin import SITE_SHAPES, Mannequin
from poise.model.postures import DEFAULT_GROUND_SITES
from poise.scenario.fields import (
    check_keys,
    fail,
    read_choice,
    read_mapping,
    read_number,
    read_string,
    read_vector,
    require,
)
from poise.scenario.schema import MODEL_FORMATS, ModelBody

__all__ = ["MODEL_BODY_KEYS", "MODEL_SUFFIXES", "build_model_body", "read_model_body"]

MODEL_SUFFIXES: Final[Mapping[str, tuple[str, ...]]] = {
    "urdf": (".urdf",),
    "mjcf": (".xml", ".mjcf"),
}
"""Suffixes a model file of each format may end in."""
MODEL_BODY_KEYS: Final[tuple[str, ...]] = (
    *MODEL_FORMATS,
    "contact_sites",
    "lock_joints",
    "max_torques",
    "stature",
    "posture",
    "ground",
)
_SITE_KEYS: Final[tuple[str, ...]] = (
    "frame",
    "shape",
    "half_length",
    "half_width",
    "position",
    "rpy",
)
_CLOSE_MATCHES: Final[int] = 5  # frame names offered for a misspelt frame
_LOCK_HINT: Final[re.Pattern[str]] = re.compile(r"lock_joints=(\[[^\]]*\])")
_SITE_ERROR: Final[re.Pattern[str]] = re.compile(r"^contact site '([^']+)': (.*)$")
_UNKNOWN_JOINT: Final[re.Pattern[str]] = re.compile(
    r"unknown joint '[^']+'; joints are \[[^\]]*\]$"
)
_MISSING_FRAME: Final[re.Pattern[str]] = re.compile(
    r"^frame '([^']+)' is not a frame of the model$"
)


def _read_path(value: Any, kind: str, source: Path | None) -> tuple[Path, str]:
    path_field = f"body.{kind}"
    suffixes = MODEL_SUFFIXES[kind]
    listed = " or ".join(suffixes)
    written = read_string(value, path_field, fix=f"give the path of the {kind.upper()} file")
    path = Path(written).expanduser()
    if not path.is_absolute() and source is not None:
        path = source.parent / path
    relative = "relative to the scenario file's folder" if source is not None else "from here"
    article = "an" if kind == "mjcf" else "a"
    if path.is_dir():
        raise ScenarioError(
            f"{path_field} must be {article} {kind.upper()} file, got {written!r}, which is a "
            f"folder; give the model's file in it, ending in {listed}"
        )
    if path.suffix.lower() not in suffixes:
        raise fail(
            path_field,
            f"{article} {kind.upper()} file ending in {listed}",
            written,
            "give the model's file"
            + (", or write `urdf:` for a URDF file" if kind == "mjcf" else "")
            + (", or write `mjcf:` for an MJCF file" if kind == "urdf" else ""),
        )
    if not path.is_file():
        raise ScenarioError(
            f"{path_field} must be an existing {kind.upper()} file, got {written!r}, which "
            f"does not exist (looked for {str(path)!r}); check the path, {relative}"
        )
    return path, written


def _read_site(name: str, value: Any) -> dict[str, Any]:
    path = f"body.contact_sites.{name}"
    spec = read_mapping(value, path, "a mapping {frame, shape, half_length, half_width}")
    check_keys(spec, path, _SITE_KEYS)
    site: dict[str, Any] = {
        "frame": read_string(
            require(spec, "frame", path, "a frame of the model: a link, body or fixed joint"),
            f"{path}.frame",
            fix="name a frame of the model (a link, body or fixed joint)",
        )
    }
    site["shape"] = read_choice(spec.get("shape", "point"), f"{path}.shape", SITE_SHAPES)
    for key in ("half_length", "half_width"):
        if site["shape"] == "rectangle":
            site[key] = read_number(
                require(spec, key, path, "needed by a rectangle, in metres"),
                f"{path}.{key}",
                strictly_positive=True,
                fix="give it in metres",
            )
        elif key in spec:
            raise fail(
                f"{path}.{key}",
                "absent for a point site",
                spec[key],
                "remove it, or write `shape: rectangle`",
            )
    if "position" in spec:
        site["position"] = read_vector(spec["position"], f"{path}.position")
    if "rpy" in spec:
        site["rpy"] = read_vector(spec["rpy"], f"{path}.rpy")
    return site


def _read_sites(value: Any) -> dict[str, dict[str, Any]]:
    sites = read_mapping(value, "body.contact_sites", "a mapping site name: {frame, shape, ...}")
    return {name: _read_site(name, spec) for name, spec in sites.items()}


def _read_lock_joints(value: Any) -> tuple[str, ...] | dict[str, float]:
    path = "body.lock_joints"
    if isinstance(value, Mapping):
        locks = read_mapping(value, path, "a list of joint names or a mapping joint: value")
        return {
            name: read_number(
                angle, f"{path}.{name}", fix="give the value in radians (metres if prismatic)"
            )
            for name, angle in locks.items()
        }
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise fail(
            path,
            "a list of joint names or a mapping joint: value",
            value,
            "write [joint, ...] (fixed at 0) or {joint: radians, ...}",
        )
    return tuple(
        read_string(name, f"{path}[{index}]", fix="name a joint of the model")
        for index, name in enumerate(value)
    )


def _read_posture(value: Any) -> str | dict[str, float]:
    if isinstance(value, str):
        return read_string(value, "body.posture", fix="name a posture")
    angles = read_mapping(value, "body.posture", "a posture name or a mapping joint: degrees")
    return {
        name: read_number(
            angle,
            f"body.posture.{name}",
            fix="give the joint angle in degrees (a prismatic joint's position in metres)",
        )
        for name, angle in angles.items()
    }


def _read_ground(value: Any, sites: Mapping[str, Any]) -> tuple[str, ...]:
    path = "body.ground"
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Sequence) or not value:
        raise fail(
            path,
            "a non-empty list of contact sites",
            value,
            "list the sites that rest flat on the ground, e.g. [l_sole, r_sole]",
        )
    names = []
    for index, name in enumerate(value):
        site = read_string(name, f"{path}[{index}]", fix="name a contact site")
        if site not in sites:
            raise fail(
                f"{path}[{index}]",
                f"one of the sites of body.contact_sites {sorted(sites)}",
                site,
                "check the name, or add the site to body.contact_sites",
            )
        names.append(site)
    return tuple(names)


def read_model_body(body: Mapping[str, Any], source: Path | None) -> ModelBody:
    """Return the :class:`ModelBody` the ``body`` mapping describes (module docstring).

    ``source`` is the scenario file, whose folder relative model paths start from
    (the working directory without one). Raises :class:`ScenarioError` naming the field.
    """
    check_keys(body, "body", MODEL_BODY_KEYS)
    kinds = [kind for kind in MODEL_FORMATS if kind in body]
    if not kinds:
        raise ScenarioError("body.urdf is missing; add it (the model file), or give body.mjcf")
    if len(kinds) > 1:
        raise fail(
            f"body.{kinds[1]}",
            "absent when body.urdf is given (one model file per body)",
            body[kinds[1]],
            "keep one of urdf and mjcf",
        )
    kind = kinds[0]
    path, written = _read_path(body[kind], kind, source)
    sites = _read_sites(body.get("contact_sites", {}))
    lock_joints = _read_lock_joints(body.get("lock_joints", ()))
    max_torques_value = read_mapping(
        body.get("max_torques", {}), "body.max_torques", "a mapping joint: N·m"
    )
    max_torques = {
        name: read_number(
            torque,
            f"body.max_torques.{name}",
            minimum=0.0,
            fix="give the joint's largest torque in N·m (N if prismatic)",
        )
        for name, torque in max_torques_value.items()
    }
    stature = (
        read_number(
            body["stature"],
            "body.stature",
            strictly_positive=True,
            fix="give the stature in metres",
        )
        if "stature" in body
        else None
    )
    posture = _read_posture(body.get("posture", "standing"))
    ground: tuple[str, ...] | None = None
    if "ground" in body:
        if isinstance(posture, str):
            raise fail(
                "body.ground",
                "absent with a named posture (it places its own sites)",
                body["ground"],
                "remove it, or give body.posture as joint angles",
            )
        ground = _read_ground(body["ground"], sites)
    elif not isinstance(posture, str) and not any(site in sites for site in DEFAULT_GROUND_SITES):
        raise ScenarioError(
            "body.ground is missing; add it (the contact sites the joint-angle posture "
            "rests flat on z = 0, e.g. [left_foot, right_foot]: the body has no site "
            f"{' or '.join(DEFAULT_GROUND_SITES)} to stand on by default)"
        )
    return ModelBody(
        format=kind,
        path=path,
        written=written,
        contact_sites=sites,
        lock_joints=lock_joints,
        max_torques=max_torques,
        stature=stature,
        posture=posture,
        ground=ground,
    )


def _site_specs(body: ModelBody) -> dict[str, dict[str, Any]]:
    return {name: dict(spec) for name, spec in body.contact_sites.items()}


def _load(body: ModelBody, sites: Mapping[str, Any]) -> Mannequin:
    from poise.model.mjcf import load_mjcf
    from poise.model.urdf import load_urdf

    load = load_urdf if body.format == "urdf" else load_mjcf
    return load(
        body.path,
        contact_sites=sites,
        stature=body.stature,
        lock_joints=body.lock_joints
        if isinstance(body.lock_joints, tuple)
        else dict(body.lock_joints),
        max_torques=dict(body.max_torques),
    )


def _frame_error(body: ModelBody, site: str, frame: str) -> ScenarioError:
    """The error of a site whose frame the model lacks, offering the closest frames."""
    try:
        frames = [str(item.name) for item in _load(body, {}).model.frames]
    except ModelError:
        frames = []
    close = difflib.get_close_matches(frame, frames, n=_CLOSE_MATCHES, cutoff=0.5)
    hint = f" (closest: {', '.join(close)})" if close else ""
    return fail(
        f"body.contact_sites.{site}.frame",
        f"a frame of the model in {body.written!r}",
        frame,
        f"name one of its links, bodies or fixed joints{hint}",
    )


def _with_fix(message: str) -> str:
    """Return a model-layer ``message`` with the fix of the scenario field it concerns."""
    if _UNKNOWN_JOINT.search(message):
        return f"{message}; check the name"
    if "outside its range of motion" in message and ";" not in message:
        return f"{message}; give an angle within it"
    return message


def _model_error(body: ModelBody, error: ModelError) -> ScenarioError:
    """Return ``error`` of the model layer as the scenario error of the field it concerns."""
    message = _with_fix(_LOCK_HINT.sub(r"`lock_joints: \1` in body", str(error)))
    site = _SITE_ERROR.match(message)
    if site is not None and site.group(1) in body.contact_sites:
        missing = _MISSING_FRAME.match(site.group(2))
        if missing is not None:
            return _frame_error(body, site.group(1), missing.group(1))
        return ScenarioError(f"body.contact_sites.{site.group(1)}: {site.group(2)}")
    for key in ("lock_joints", "max_torques"):
        if message.startswith(f"{key}: "):
            return ScenarioError(f"body.{message}")
    return ScenarioError(f"body.{body.format}: {message}")


def _posture_error(body: ModelBody, error: ModelError) -> ScenarioError:
    message = _with_fix(str(error))
    if isinstance(body.posture, str) and message.startswith("unknown contact site"):
        message += (
            f"; the named posture {body.posture!r} places sites of the built-in mannequin: "
            "name the soles l_sole and r_sole in body.contact_sites, or give body.posture "
            "as joint angles and body.ground"
        )
    return ScenarioError(f"body.posture: {message}")


def build_model_body(body: ModelBody) -> tuple[Mannequin, np.ndarray]:
    """Load the model of ``body`` and return it with its posture's configuration q (nq,).

    A named posture is :meth:`Mannequin.posture`'s; joint angles [deg] rest the
    ``ground`` sites flat on z = 0 (without ``ground``, the lowest point of ``l_sole``
    and ``r_sole`` touches it). Raises :class:`ScenarioError` naming the field.
    """
    try:
        mannequin = _load(body, _site_specs(body))
    except ModelError as error:
        raise _model_error(body, error) from error
    try:
        if isinstance(body.posture, str):
            configuration = mannequin.posture(body.posture)
        else:
            configuration = mannequin.posture(
                dict(body.posture),
                degrees=True,
                contacts=None if body.ground is None else list(body.ground),
            )
    except ModelError as error:
        raise _posture_error(body, error) from error
    return mannequin, np.asarray(configuration, dtype=float)
