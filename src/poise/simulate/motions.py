r"""Ready-made controlled motions of the mannequin: quiet standing and reaching (Fig. 3.11).

Each builder returns a :class:`MotionSetup` — a controller, its initial state, a
duration and the environment the rigid-contact engines need — that
:func:`poise.simulate.simulator.simulate` runs. Both stand on
the two sole sites (closed-form rectangle cones, Coulomb coefficient
``friction``) in the ``"standing"`` posture.

``quiet_standing``
    the CoM held where it is (all three axes) and the posture held.
``reaching``
    the chapter's Fig. 3.11: the right hand (site ``r_grasp``) follows a
    minimum-jerk path to ``offset`` from where it starts (default 0.5 m forward,
    0.4 m up) in ``reach_time``, at the highest priority; the CoM is held over the
    feet horizontally (level 1); the posture and even force sharing come last
    (level 2) under the strict cascade.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.reference import MinimumJerkReference
from poise.control.settings import ControllerSettings
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.frame_position_task import FramePositionTask
from poise.control.tasks.posture_task import PostureTask
from poise.errors import ModelError, ShapeError
from poise.simulate.engines.environment import Plane
from poise.simulate.engines.points import ContactPoint

__all__ = [
    "DEFAULT_FRICTION",
    "FOOT_SITES",
    "MotionSetup",
    "build_quiet_standing",
    "build_reaching",
]

DEFAULT_FRICTION: Final[float] = 0.7  # [-] shoe on floor
FOOT_SITES: Final[tuple[str, str]] = ("l_sole", "r_sole")
HAND_SITE: Final[str] = "r_grasp"


@dataclass(frozen=True)
class MotionSetup:
    """A controller with its initial state ``(q, ν)`` and the duration to run [s].

    ``planes`` and ``contact_points`` are the environment and the body points of
    the rigid-contact engines (``PinocchioEngine(mannequin, setup.planes,
    setup.contact_points)``); ``None`` means the engines' defaults, the ground
    plane and the sole corners.
    """

    controller: WholeBodyController
    configuration: np.ndarray
    velocity: np.ndarray
    duration: float
    targets: dict[str, np.ndarray]
    planes: tuple[Plane, ...] | None = None
    contact_points: tuple[ContactPoint, ...] | None = None


def check_contact_sites(mannequin: Any, names: Iterable[str]) -> None:
    """Raise :class:`ModelError` unless ``mannequin`` has every contact site of ``names``."""
    if not isinstance(getattr(mannequin, "contact_sites", None), Mapping):
        raise ModelError(
            f"mannequin must be a Mannequin with contact sites, got {type(mannequin).__name__}; "
            "build it with poise.model.build_mannequin, or load_urdf/load_mjcf with "
            "contact_sites"
        )
    missing = [name for name in names if name not in mannequin.contact_sites]
    if missing:
        raise ModelError(
            f"mannequin must have the contact sites {missing}, it has "
            f"{sorted(mannequin.contact_sites)}; build_mannequin gives them all, and a model "
            "loaded by load_urdf/load_mjcf gets them from contact_sites={name: {'frame': …, "
            "'shape': …, 'half_length': …, 'half_width': …}}"
        )


def check_positive(**values: float) -> None:
    """Raise :class:`ShapeError` unless every keyword value is a finite number above zero."""
    for name, value in values.items():
        if not (np.isfinite(value) and value > 0.0):
            raise ShapeError(f"{name} must be a positive number, got {value!r}")


def check_friction(friction: float, name: str = "friction") -> None:
    """Raise :class:`ShapeError` unless ``friction`` is a finite Coulomb coefficient ≥ 0."""
    if not (isinstance(friction, (int, float)) and np.isfinite(friction) and friction >= 0.0):
        raise ShapeError(
            f"{name} must be a finite Coulomb coefficient >= 0 [-], got {friction!r}; "
            f"give e.g. {DEFAULT_FRICTION} (shoe on a dry floor)"
        )


def compute_site_frictions(
    friction: float | Mapping[str, float], sites: Iterable[str]
) -> dict[str, float]:
    """Return the Coulomb coefficient [-] of each of ``sites``.

    ``friction`` is one coefficient for every site, or a mapping site → μ (as a
    scenario file gives them, e.g. shoes on the floor 0.7 and clothes on the seat
    0.6); sites the mapping leaves out take :data:`DEFAULT_FRICTION`. A site the
    motion has no contact at is an error, so that a misspelt name is not ignored.
    """
    names = tuple(sites)
    if isinstance(friction, Mapping):
        unknown = sorted(str(site) for site in friction if site not in names)
        if unknown:
            raise ShapeError(
                f"friction names sites {unknown} where this motion has no contact; "
                f"its contact sites are {list(names)}"
            )
        values = {site: friction.get(site, DEFAULT_FRICTION) for site in names}
    else:
        values = dict.fromkeys(names, friction)
    for site, value in values.items():
        check_friction(
            value, "friction" if not isinstance(friction, Mapping) else f"friction[{site!r}]"
        )
    return {site: float(value) for site, value in values.items()}


def _standing(mannequin: Any, friction: float) -> tuple[np.ndarray, list[Contact], pin.Data]:
    check_friction(friction)
    check_contact_sites(mannequin, (*FOOT_SITES, HAND_SITE))
    configuration = np.array(mannequin.posture("standing"), dtype=float)
    data = mannequin.model.createData()
    pin.framesForwardKinematics(mannequin.model, data, configuration)
    feet = [Contact.at_site(mannequin, name, friction) for name in FOOT_SITES]
    return configuration, feet, data


def build_quiet_standing(
    mannequin: Any,
    *,
    duration: float = 5.0,
    friction: float = DEFAULT_FRICTION,
    settings: ControllerSettings | None = None,
) -> MotionSetup:
    """Return the quiet-standing setup (see the module docstring)."""
    check_positive(duration=duration)
    configuration, feet, data = _standing(mannequin, friction)
    com = np.array(pin.centerOfMass(mannequin.model, data, configuration))
    tasks = [
        CoMTask(com, stiffness=20.0),
        PostureTask(configuration, level=1, weight=1.0, stiffness=10.0),
        *(ContactForceTask(foot, level=1) for foot in feet),
    ]
    controller = WholeBodyController.from_mannequin(mannequin, tasks, feet, settings=settings)
    velocity = np.zeros(mannequin.model.nv)
    return MotionSetup(controller, configuration, velocity, duration, {"com": com})


def build_reaching(
    mannequin: Any,
    *,
    offset: tuple[float, float, float] = (0.5, 0.0, 0.4),
    reach_time: float = 2.0,
    duration: float = 3.0,
    friction: float = DEFAULT_FRICTION,
    settings: ControllerSettings | None = None,
) -> MotionSetup:
    """Return the reaching setup of Fig. 3.11 (see the module docstring)."""
    check_positive(reach_time=reach_time, duration=duration)
    offset_vector = np.asarray(offset, dtype=float)
    if offset_vector.shape != (3,) or not np.all(np.isfinite(offset_vector)):
        raise ShapeError(f"offset must be 3 finite numbers (dx, dy, dz) [m, world], got {offset!r}")
    configuration, feet, data = _standing(mannequin, friction)
    model = mannequin.model
    hand = data.oMf[model.getFrameId(mannequin.contact_sites[HAND_SITE].frame)].translation
    start = np.array(hand)
    target = start + offset_vector
    com = np.array(pin.centerOfMass(model, data, configuration))
    tasks = [
        FramePositionTask(
            mannequin.contact_sites[HAND_SITE].frame,
            MinimumJerkReference(start, target, 0.0, reach_time),
            name="right_hand",
            stiffness=100.0,
        ),
        CoMTask(com, mask=(True, True, False), level=1, stiffness=20.0),
        PostureTask(configuration, level=2, weight=1e-2, stiffness=10.0),
        *(ContactForceTask(foot, level=2) for foot in feet),
    ]
    controller = WholeBodyController.from_mannequin(mannequin, tasks, feet, settings=settings)
    velocity = np.zeros(model.nv)
    return MotionSetup(
        controller, configuration, velocity, duration, {"right_hand": target, "com": com}
    )
