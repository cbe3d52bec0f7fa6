r"""Sit-to-stand (Barthélémy et al. 2006): from a seat to standing, releasing the seat.

The mannequin starts seated on a horizontal seat — ischial tuberosities
(``l/r_ischial``) and backs of the thighs (``l/r_thigh_back``) on it, soles flat
on the floor, shanks tilted back by ``foot_tuck`` so that the heels are under
the front of the seat, as people place their feet to rise. The
:class:`SitToStandController` sequences four phases:

``lean``
    the CoM task (level 0, horizontal axes) follows a minimum-jerk path from the
    seated CoM to a point over the feet, ``com_over_feet`` [m] in front of the
    heels; the posture task (level 1) leans the trunk (hips, lumbar and thoracic
    flexion, arms forward). While the ischial contacts hold, the pelvis cannot
    tilt; once the CoM is inside the support polygon of the thighs and feet by
    :data:`ISCHIAL_RELEASE_MARGIN`, the ischial contacts are released with a
    force ramp and the pelvis tilts forward on the hips.
``seat_off``
    once the lean is over (``lean_time`` [s]) and the ground projection of the
    CoM is inside the feet's support polygon by ``seat_off_margin`` [m] (the
    later of the two), the thigh contacts are released with a force
    ramp of ``seat_ramp`` [s], the CoM held where it is.
``rise``
    CoM (three axes) and posture follow minimum-jerk paths to the standing
    posture over the feet in ``rise_time`` [s].
``stabilise``
    both held until the end, the CoM at the standing posture's over the feet as
    they then are.

The support polygons of the release tests are the convex hulls of the contact
sites' corners, in the horizontal plane: with every contact normal vertical, a
static CoM is balanced exactly when its projection lies inside (§3.4.1).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.reference import ConstantReference, MinimumJerkReference
from poise.control.result import ControlStepResult
from poise.control.robot_state import RobotState
from poise.control.settings import ControllerSettings
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.posture_task import PostureTask
from poise.control.tasks.task import Task, TaskEquation
from poise.errors import ModelError
from poise.geometry.polygon import convex_hull, signed_distance
from poise.simulate.engines.environment import Plane, ground_plane
from poise.simulate.engines.points import compute_site_contact_points
from poise.simulate.motions import (
    DEFAULT_FRICTION,
    FOOT_SITES,
    MotionSetup,
    check_contact_sites,
    check_positive,
    compute_site_frictions,
)

__all__ = [
    "FRICTION_MARGIN",
    "ISCHIAL_RELEASE_MARGIN",
    "ISCHIAL_SITES",
    "SEATED_SOLVER",
    "SEAT_SITES",
    "SURFACE_OVERLAP",
    "THIGH_SITES",
    "PostureTrajectoryTask",
    "SitToStandController",
    "build_sit_to_stand",
    "compute_site_polygon",
]

ISCHIAL_SITES: Final[tuple[str, str]] = ("l_ischial", "r_ischial")
THIGH_SITES: Final[tuple[str, str]] = ("l_thigh_back", "r_thigh_back")
SEAT_SITES: Final[tuple[str, ...]] = (*ISCHIAL_SITES, *THIGH_SITES)
ISCHIAL_RELEASE_MARGIN: Final[float] = 0.01  # [m] CoM inside the thighs + feet polygon
ISCHIAL_RAMP: Final[float] = 0.1  # [s]; unloaded longer, the ischia slide ≈ 2 mm on MuJoCo
ANKLE_CLEARANCE: Final[float] = 3.0  # [deg] the seated ankle stays this far from its limit
#: The floor and the seat are raised by this much above the seated contact points, so
#: that an engine sees every contact from the first step (MuJoCo keeps only contacts
#: at a distance < 0, and the seated feet, barely loaded, would not sink to it).
SURFACE_OVERLAP: Final[float] = 1e-5  # [m]
SEAT_HALF_EXTENTS: Final[tuple[float, float]] = (0.25, 0.25)  # [m] along x and y
SEAT_CENTRE_BEHIND_THIGH: Final[float] = 0.1  # [m] seat centre behind the thigh sites
#: The default QP solver of the seated motions. Seat and feet together over-constrain
#: the legs (30 contact rows, rank 18). Projected onto the contact Jacobian's range
#: (poise.control.contact_range) the rows are consistent, but the independent ones are
#: nearly dependent (pivots down to 1e-5 of the largest): ProxQP still relaxes 395 of
#: the 4,000 sit-to-stand steps on MuJoCo, DAQP (dual active set) none.
SEATED_SOLVER: Final = "daqp"
FRICTION_MARGIN: Final[float] = 0.9
"""Fraction of the surfaces' friction coefficient that the controller's cones use [-]."""
COM_STIFFNESS: Final[float] = 30.0  # [1/s²]
POSTURE_STIFFNESS: Final[float] = 20.0  # [1/s²]
POSTURE_WEIGHT: Final[float] = 1.0  # [-] relative to the contact-force regularisation
#: Lean posture: joint angles [deg] added to the seated ones.
LEAN_ANGLES_DEG: Final[dict[str, float]] = {
    "l_hip_flexion": 25.0,
    "r_hip_flexion": 25.0,
    "vl3_flexion": 15.0,
    "vt10_flexion": 10.0,
    "l_shoulder_flexion": 50.0,
    "r_shoulder_flexion": 50.0,
    "l_elbow_flexion": -60.0,
    "r_elbow_flexion": -60.0,
}


def compute_site_polygon(mannequin: Any, data: pin.Data, sites: Iterable[str]) -> np.ndarray:
    """Return the convex hull (k, 2) [m] of the sites' corners projected on the ground.

    ``data`` must hold the frame placements (``pin.framesForwardKinematics``).
    """
    corners: list[np.ndarray] = []
    for name in sites:
        site = mannequin.contact_sites[name]
        placement = data.oMf[mannequin.model.getFrameId(site.frame)]
        corners.extend(placement.act(corner)[:2] for corner in site.corners())
    return convex_hull(np.array(corners))


@dataclass
class _Phases:
    """Times [s] at which each phase started (``nan`` until it does)."""

    ischial_release: float = float("nan")
    seat_off: float = float("nan")
    rise: float = float("nan")
    stabilise: float = float("nan")


class SitToStandController(WholeBodyController):
    """A whole-body controller that runs the sit-to-stand phases (see the module docstring).

    It behaves as a :class:`~poise.control.controller.WholeBodyController` whose
    contacts and task references change when the CoM crosses the release
    conditions; :attr:`phase_times` says when (``nan`` if not reached).
    """

    def __init__(
        self,
        mannequin: Any,
        tasks: Sequence[Task],
        contacts: Sequence[Contact],
        *,
        com_task: CoMTask,
        posture_task: PostureTrajectoryTask,
        standing_configuration: np.ndarray,
        standing_com_in_sole: np.ndarray,
        seat_off_margin: float,
        lean_time: float,
        seat_ramp: float,
        rise_time: float,
        settings: ControllerSettings | None = None,
    ) -> None:
        self._init_on_mannequin(mannequin, tasks, contacts, settings)
        self.mannequin = mannequin
        self.com_task = com_task
        self.posture_task = posture_task
        self.standing_configuration = np.array(standing_configuration, dtype=float)
        self.standing_com_in_sole = np.array(standing_com_in_sole, dtype=float)
        self.seat_off_margin = float(seat_off_margin)
        self.lean_time = float(lean_time)
        self.seat_ramp = float(seat_ramp)
        self.rise_time = float(rise_time)
        self._phases = _Phases()
        self._phase_data = mannequin.model.createData()

    @property
    def phase_times(self) -> dict[str, float]:
        """Start times [s] of ``ischial_release``, ``seat_off``, ``rise`` and ``stabilise``."""
        phases = self._phases
        return {
            "ischial_release": phases.ischial_release,
            "seat_off": phases.seat_off,
            "rise": phases.rise,
            "stabilise": phases.stabilise,
        }

    def _standing_com(self, data: pin.Data) -> np.ndarray:
        """CoM [m] of the standing posture on the left sole as it is now placed."""
        sole = self.mannequin.contact_sites[FOOT_SITES[0]]
        placement = data.oMf[self.model.getFrameId(sole.frame)]
        return np.array(placement.act(self.standing_com_in_sole))

    def _advance(self, configuration: np.ndarray, velocity: np.ndarray, time: float) -> None:
        phases = self._phases
        if np.isfinite(phases.stabilise):
            return
        model, data = self.model, self._phase_data
        com = np.array(pin.centerOfMass(model, data, configuration))
        pin.updateFramePlacements(model, data)
        if np.isfinite(phases.rise):
            if time >= phases.rise + self.rise_time:
                # The feet may have crept (Euler drift in the ideal mode, soft contacts):
                # aim at the standing CoM over them as they are, not as they were.
                phases.stabilise = time
                self.com_task.set_reference(ConstantReference(self._standing_com(data)))
            return
        if np.isnan(phases.ischial_release):
            polygon = compute_site_polygon(self.mannequin, data, (*THIGH_SITES, *FOOT_SITES))
            if signed_distance(polygon, com[:2]) >= ISCHIAL_RELEASE_MARGIN:
                phases.ischial_release = time
                for name in ISCHIAL_SITES:
                    self.remove_contact(name, time=time, ramp_duration=ISCHIAL_RAMP)
            return
        if np.isnan(phases.seat_off):
            feet = compute_site_polygon(self.mannequin, data, FOOT_SITES)
            ready = max(phases.ischial_release + ISCHIAL_RAMP, self.lean_time)
            if time >= ready and (signed_distance(feet, com[:2]) >= self.seat_off_margin):
                phases.seat_off = time
                for name in THIGH_SITES:
                    self.remove_contact(name, time=time, ramp_duration=self.seat_ramp)
                self.com_task.set_reference(ConstantReference(com))
                self.com_task.mask = np.ones(3, dtype=bool)
            return
        if time >= phases.seat_off + self.seat_ramp:
            phases.rise = time
            goal = self._standing_com(data)
            self.com_task.set_reference(MinimumJerkReference(com, goal, time, self.rise_time))
            self.posture_task.start_segment(
                configuration, self.standing_configuration, time, self.rise_time
            )

    def step(
        self, configuration: np.ndarray, velocity: np.ndarray, time: float = 0.0
    ) -> ControlStepResult:
        """Advance the phases at ``(q, ν)``, ``time`` [s], then solve the step."""
        self._advance(np.asarray(configuration, dtype=float), velocity, time)
        return super().step(configuration, velocity, time)


class PostureTrajectoryTask(PostureTask):
    """A posture task whose target follows minimum-jerk segments between configurations.

    The actuated joint coordinates of the target move from ``start`` to ``goal``
    (both (nq,)) along :class:`~poise.control.reference.MinimumJerkReference`; the
    PD of :class:`~poise.control.tasks.posture_task.PostureTask` tracks it.
    """

    def __init__(
        self, start: np.ndarray, goal: np.ndarray, duration: float, **options: Any
    ) -> None:
        super().__init__(start, **options)
        self._segment = MinimumJerkReference(start[7:], goal[7:], 0.0, duration)
        self._root = np.array(start[:7], dtype=float)

    def start_segment(
        self, start: np.ndarray, goal: np.ndarray, start_time: float, duration: float
    ) -> None:
        """Follow a new segment from ``start`` to ``goal`` (nq,) from ``start_time`` [s]."""
        self._segment = MinimumJerkReference(start[7:], goal[7:], start_time, duration)

    def compute_equation(self, state: RobotState, time: float) -> TaskEquation:
        """Set the target at ``time`` [s] on the segment, then return the posture rows."""
        target = np.concatenate([self._root, self._segment.evaluate(time).position])
        self.set_target(target)
        return super().compute_equation(state, time)


def _seated_configuration(mannequin: Any, foot_tuck: float) -> np.ndarray:
    angles: dict[str, float] = {}
    for side in ("l", "r"):
        angles[f"{side}_hip_flexion"] = 90.0
        angles[f"{side}_knee_flexion"] = 90.0 + foot_tuck
        angles[f"{side}_talocrural_dorsiflexion"] = foot_tuck
        angles[f"{side}_elbow_flexion"] = 90.0
    return np.array(mannequin.posture(angles, degrees=True, contacts=list(FOOT_SITES)))


def _lean_configuration(mannequin: Any, seated: np.ndarray) -> np.ndarray:
    lean = seated.copy()
    for name, angle in LEAN_ANGLES_DEG.items():
        joint = mannequin.joint(name)
        lean[joint.idx_q] = np.clip(lean[joint.idx_q] + np.radians(angle), joint.lower, joint.upper)
    return lean


def build_sit_to_stand(
    mannequin: Any,
    *,
    foot_tuck: float = 15.0,
    lean_time: float = 1.2,
    com_over_feet: float = 0.06,
    seat_off_margin: float = 0.02,
    seat_ramp: float = 0.2,
    rise_time: float = 1.5,
    duration: float = 4.5,
    friction: float | Mapping[str, float] = DEFAULT_FRICTION,
    friction_margin: float = FRICTION_MARGIN,
    settings: ControllerSettings | None = None,
) -> MotionSetup:
    """Return the sit-to-stand setup (see the module docstring).

    ``friction`` [-] is the Coulomb coefficient of the feet and the seat contacts, one
    for all or a mapping site → μ (:func:`~poise.simulate.motions.compute_site_frictions`;
    the engines' floor and seat take the smallest μ of the sites on them); the
    controller's cones use ``friction_margin`` × μ (a fraction in
    (0, 1]): planned at the true coefficient, the feet sit on their cone's edge at the
    lean before seat-off, and any difference of contact model slides them.

    ``foot_tuck`` [deg] is the extra knee flexion (and ankle dorsiflexion, keeping
    the soles flat) of the seated start, within the ankle's 20° range and at least 3° from it (the
    Pinocchio engine's limit constraints then stay out of the seated contact solve); times in
    [s], lengths in [m]. ``targets`` holds ``"standing_pelvis"`` (the standing
    posture's pelvis position over the feet) and ``"lean_com"``. ``settings=None``
    uses DAQP (:data:`SEATED_SOLVER`).
    """
    check_contact_sites(mannequin, (*FOOT_SITES, *SEAT_SITES))
    mus = compute_site_frictions(friction, (*FOOT_SITES, *SEAT_SITES))
    check_positive(
        lean_time=lean_time,
        seat_ramp=seat_ramp,
        rise_time=rise_time,
        duration=duration,
        seat_off_margin=seat_off_margin,
        com_over_feet=com_over_feet,
    )
    ankle = mannequin.joint("l_talocrural_dorsiflexion")
    largest_tuck = float(np.degrees(ankle.upper)) - ANKLE_CLEARANCE
    if not (0.0 <= foot_tuck <= largest_tuck):
        raise ModelError(
            f"foot_tuck must be in [0, {largest_tuck:.1f}] deg (the ankle's dorsiflexion range "
            f"less {ANKLE_CLEARANCE}°), got {foot_tuck!r}; tuck the feet less"
        )
    model = mannequin.model
    seated = _seated_configuration(mannequin, foot_tuck)
    data = model.createData()
    com = np.array(pin.centerOfMass(model, data, seated))
    pin.updateFramePlacements(model, data)

    def _site_position(name: str) -> np.ndarray:
        site = mannequin.contact_sites[name]
        return np.array(data.oMf[model.getFrameId(site.frame)].translation)

    seat_height = float(np.mean([_site_position(name)[2] for name in SEAT_SITES]))
    thigh_x = float(np.mean([_site_position(name)[0] for name in THIGH_SITES]))
    heel_x = min(compute_site_polygon(mannequin, data, FOOT_SITES)[:, 0])
    feet_centre = np.mean([_site_position(name) for name in FOOT_SITES], axis=0)

    standing = np.array(mannequin.posture("standing"), dtype=float)
    standing_data = model.createData()
    standing_com = np.array(pin.centerOfMass(model, standing_data, standing))
    pin.updateFramePlacements(model, standing_data)
    standing_feet = np.mean(
        [
            standing_data.oMf[model.getFrameId(mannequin.contact_sites[name].frame)].translation
            for name in FOOT_SITES
        ],
        axis=0,
    )
    offset = feet_centre - standing_feet
    standing_pelvis = standing[:3] + offset
    lean_com = np.array([heel_x + com_over_feet, com[1], com[2]])

    if not (0.0 < friction_margin <= 1.0):
        raise ModelError(f"friction_margin must be in (0, 1], got {friction_margin!r}")
    contacts = [
        Contact.at_site(mannequin, name, mus[name] * friction_margin)
        for name in (*FOOT_SITES, *SEAT_SITES)
    ]
    com_task = CoMTask(
        MinimumJerkReference(com, lean_com, 0.0, lean_time),
        mask=(True, True, False),
        stiffness=COM_STIFFNESS,
    )
    posture_task = PostureTrajectoryTask(
        seated,
        _lean_configuration(mannequin, seated),
        lean_time,
        level=1,
        weight=POSTURE_WEIGHT,
        stiffness=POSTURE_STIFFNESS,
    )
    tasks: list[Task] = [
        com_task,
        posture_task,
        *(ContactForceTask(contact, level=1) for contact in contacts),
    ]
    controller = SitToStandController(
        mannequin,
        tasks,
        contacts,
        com_task=com_task,
        posture_task=posture_task,
        standing_configuration=standing,
        standing_com_in_sole=standing_data.oMf[
            model.getFrameId(mannequin.contact_sites[FOOT_SITES[0]].frame)
        ].actInv(standing_com),
        seat_off_margin=seat_off_margin,
        lean_time=lean_time,
        seat_ramp=seat_ramp,
        rise_time=rise_time,
        settings=settings or ControllerSettings(solver=SEATED_SOLVER),
    )
    seat = Plane(
        point=np.array([thigh_x - SEAT_CENTRE_BEHIND_THIGH, 0.0, seat_height + SURFACE_OVERLAP]),
        normal=np.array([0.0, 0.0, 1.0]),
        mu=min(mus[name] for name in SEAT_SITES),
        name="seat",
        half_extents=SEAT_HALF_EXTENTS,
    )
    planes = (ground_plane(min(mus[name] for name in FOOT_SITES), SURFACE_OVERLAP), seat)
    points = compute_site_contact_points(mannequin, (*FOOT_SITES, *SEAT_SITES))
    return MotionSetup(
        controller,
        seated,
        np.zeros(model.nv),
        duration,
        {"standing_pelvis": standing_pelvis, "lean_com": lean_com},
        planes=planes,
        contact_points=points,
    )
