r"""Seated work (Fig. 3.10): reaching across a table with one hand, leaning on it with the other.

The mannequin sits in the ``"sitting"`` posture — ischial tuberosities and backs
of the thighs on a seat at :attr:`~poise.model.Mannequin.seat_height`, soles on
the floor — in front of a horizontal table top of height ``table_height`` [m]
whose front edge is ``table_front`` [m] ahead of the hips. The
:class:`SeatedWorkController` runs on a fixed schedule:

``place`` (0 → ``place_time``)
    the off hand's palm (``l_palm``) follows a minimum-jerk path to a point
    :data:`APPROACH_HEIGHT` above its spot on the table, turning palm down
    (site z axis up, fingers forward: the identity rotation), then descends onto
    the table top in :data:`DESCENT_TIME` (aimed at the surface itself: a hand
    pressed further by its pose task would touch on one edge and tilt);
``lean`` (``touch_time`` → + ``ramp_time``)
    the palm's pose task gives way to a palm contact (closed-form rectangle
    wrench cone) added with a force ramp up to ``lean_force`` [N]; a force task
    (level 2) then keeps the palm pressing with that force: the hand leans on
    the table;
``reach`` (end of the ramp → + ``reach_time``)
    the working hand (``r_grasp``) follows a minimum-jerk path to ``reach``
    [m] ahead of its shoulder horizontally, ``reach_height`` [m] above the
    table top;
``hold``
    until ``duration``.

Priorities (strict cascade): the hands (level 0), the CoM held horizontally
where it is (level 1), the seated posture and an even spread of the contact
forces (level 2). Seat and feet contacts hold throughout.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.reference import MinimumJerkReference, ReferenceSample
from poise.control.result import ControlStepResult
from poise.control.settings import ControllerSettings
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.frame_pose_task import FramePoseTask
from poise.control.tasks.frame_position_task import FramePositionTask
from poise.control.tasks.posture_task import PostureTask
from poise.control.tasks.task import Task
from poise.errors import ShapeError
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
from poise.simulate.sit_to_stand import (
    SEAT_HALF_EXTENTS,
    SEAT_SITES,
    SEATED_SOLVER,
    SURFACE_OVERLAP,
    THIGH_SITES,
)

__all__ = [
    "APPROACH_HEIGHT",
    "DESCENT_TIME",
    "REACHING_HAND",
    "TABLE_HAND",
    "SeatedWorkController",
    "build_seated_work",
]

TABLE_HAND: Final[str] = "l_palm"
REACHING_HAND: Final[str] = "r_grasp"
TABLE_SHOULDER: Final[str] = "l_shoulder_flexion"
REACHING_SHOULDER: Final[str] = "r_shoulder_flexion"
APPROACH_HEIGHT: Final[float] = 0.03  # [m] above the table before the descent
DESCENT_TIME: Final[float] = 0.4  # [s]
SETTLE_TIME: Final[float] = 0.05  # [s] between the end of the descent and the contact
PALM_ON_TABLE: Final[float] = 0.1  # [m] palm centre ahead of the table's front edge
TABLE_HALF_EXTENTS: Final[tuple[float, float]] = (0.4, 0.6)  # [m] along x and y
HAND_STIFFNESS: Final[float] = 100.0  # [1/s²]
COM_STIFFNESS: Final[float] = 20.0  # [1/s²]
POSTURE_STIFFNESS: Final[float] = 10.0  # [1/s²]
POSTURE_WEIGHT: Final[float] = 1e-2  # [-]
#: Weight of the palm's force target [cost/N²], far above the 1e-9 of the other
#: contacts' force regularisation: the hand leans with ``lean_force`` whatever the seat
#: and the feet could carry.
LEAN_WEIGHT: Final[float] = 1e-4
SEAT_CENTRE_BEHIND_THIGH: Final[float] = 0.1  # [m] seat centre behind the thigh sites


@dataclass(frozen=True)
class _PiecewiseReference:
    """``first`` until ``second`` starts, then ``second``."""

    first: MinimumJerkReference
    second: MinimumJerkReference

    def evaluate(self, time: float) -> ReferenceSample:
        """Return the active segment's sample at ``time`` [s]."""
        segment = self.first if time < self.second.start_time else self.second
        return segment.evaluate(time)


class SeatedWorkController(WholeBodyController):
    """A whole-body controller that puts the palm contact in at ``touch_time`` [s].

    Until then the palm follows ``palm_task``; at ``touch_time`` that task is
    removed and ``palm_contact`` is added with a force ramp of ``ramp_time`` [s]
    up to ``lean_force`` [N].
    """

    def __init__(
        self,
        mannequin: Any,
        tasks: Sequence[Task],
        contacts: Sequence[Contact],
        *,
        palm_task: FramePoseTask,
        palm_contact: Contact,
        touch_time: float,
        ramp_time: float,
        lean_force: float,
        settings: ControllerSettings | None = None,
    ) -> None:
        self._init_on_mannequin(mannequin, tasks, contacts, settings)
        self.palm_task = palm_task
        self.palm_contact = palm_contact
        self.touch_time = float(touch_time)
        self.ramp_time = float(ramp_time)
        self.lean_force = float(lean_force)
        self.touched = False

    def step(
        self, configuration: np.ndarray, velocity: np.ndarray, time: float = 0.0
    ) -> ControlStepResult:
        """Put the palm on the table when its time has come, then solve the step."""
        if not self.touched and time >= self.touch_time:
            self.touched = True
            self.remove_task(self.palm_task.name)
            self.add_contact(
                self.palm_contact,
                time=time,
                ramp_duration=self.ramp_time,
                ramp_force=self.lean_force,
            )
        return super().step(configuration, velocity, time)


def build_seated_work(
    mannequin: Any,
    *,
    table_height: float = 0.70,
    table_front: float = 0.38,
    reach: tuple[float, float] = (0.45, 0.0),
    reach_height: float = 0.05,
    lean_force: float = 40.0,
    place_time: float = 1.0,
    ramp_time: float = 0.3,
    reach_time: float = 1.5,
    duration: float = 4.0,
    friction: float | Mapping[str, float] = DEFAULT_FRICTION,
    settings: ControllerSettings | None = None,
) -> MotionSetup:
    """Return the seated-work setup of Fig. 3.10 (see the module docstring).

    Lengths in [m] (``reach`` is (forward, lateral) from the working shoulder),
    times in [s], ``lean_force`` in [N]. ``targets`` holds ``"reaching_hand"``
    and ``"table_hand"`` (the palm's spot on the table top). ``friction`` [-] is one
    Coulomb coefficient for every contact or a mapping site → μ
    (:func:`~poise.simulate.motions.compute_site_frictions`); the engines' floor, seat
    and table take the smallest μ of the sites on them. ``settings=None`` uses DAQP
    (:data:`~poise.simulate.sit_to_stand.SEATED_SOLVER`).
    """
    sites = mannequin.contact_sites
    check_contact_sites(mannequin, (*FOOT_SITES, *SEAT_SITES, TABLE_HAND, REACHING_HAND))
    mus = compute_site_frictions(friction, (*FOOT_SITES, *SEAT_SITES, TABLE_HAND))
    reach_vector = np.asarray(reach, dtype=float)
    if reach_vector.shape != (2,) or not np.all(np.isfinite(reach_vector)):
        raise ShapeError(
            f"reach must be 2 finite numbers (forward, lateral) [m] from the working shoulder, "
            f"got {reach!r}; give e.g. (0.45, 0.0)"
        )
    check_positive(
        table_height=table_height,
        lean_force=lean_force,
        place_time=place_time,
        ramp_time=ramp_time,
        reach_time=reach_time,
        duration=duration,
    )
    if table_height <= mannequin.seat_height:
        raise ShapeError(
            f"table_height must be above the seat ({mannequin.seat_height:.3f} m), got "
            f"{table_height} m; give a table top over the thighs"
        )
    model = mannequin.model
    configuration = np.array(mannequin.posture("sitting"), dtype=float)
    data = model.createData()
    com = np.array(pin.centerOfMass(model, data, configuration))
    pin.updateFramePlacements(model, data)

    def _frame(name: str) -> pin.SE3:
        return data.oMf[model.getFrameId(sites[name].frame)]

    def _shoulder(name: str) -> np.ndarray:
        return np.array(data.oMi[model.getJointId(name)].translation)

    palm_start = np.array(_frame(TABLE_HAND).translation)
    table_shoulder = _shoulder(TABLE_SHOULDER)
    palm_spot = np.array([table_front + PALM_ON_TABLE, table_shoulder[1], table_height])
    above = palm_spot + np.array([0.0, 0.0, APPROACH_HEIGHT])
    descent_start = place_time
    touch_time = place_time + DESCENT_TIME + SETTLE_TIME
    reach_start = touch_time + ramp_time
    if duration < reach_start + reach_time:
        raise ShapeError(
            f"duration must cover the reach, ≥ {reach_start + reach_time:.3f} s, got {duration}"
        )
    hand_start = np.array(_frame(REACHING_HAND).translation)
    forward, lateral = (float(value) for value in reach_vector)
    hand_goal = _shoulder(REACHING_SHOULDER) + np.array([forward, lateral, 0.0])
    hand_goal[2] = table_height + reach_height

    palm_task = FramePoseTask(
        sites[TABLE_HAND].frame,
        _PiecewiseReference(
            MinimumJerkReference(palm_start, above, 0.0, place_time),
            MinimumJerkReference(above, palm_spot, descent_start, DESCENT_TIME),
        ),
        np.eye(3),
        name="table_hand",
        stiffness=HAND_STIFFNESS,
    )
    hand_task = FramePositionTask(
        sites[REACHING_HAND].frame,
        MinimumJerkReference(hand_start, hand_goal, reach_start, reach_time),
        name="reaching_hand",
        stiffness=HAND_STIFFNESS,
    )
    contacts = [Contact.at_site(mannequin, name, mus[name]) for name in (*FOOT_SITES, *SEAT_SITES)]
    palm_contact = Contact.at_site(mannequin, TABLE_HAND, mus[TABLE_HAND])
    tasks: list[Task] = [
        palm_task,
        hand_task,
        CoMTask(com, mask=(True, True, False), level=1, stiffness=COM_STIFFNESS),
        PostureTask(configuration, level=2, weight=POSTURE_WEIGHT, stiffness=POSTURE_STIFFNESS),
        *(ContactForceTask(contact, level=2) for contact in contacts),
        ContactForceTask(
            palm_contact,
            target=np.array([0.0, 0.0, lean_force, 0.0, 0.0, 0.0]),
            name="lean_force",
            weight=LEAN_WEIGHT,
            level=2,
        ),
    ]
    controller = SeatedWorkController(
        mannequin,
        tasks,
        contacts,
        palm_task=palm_task,
        palm_contact=palm_contact,
        touch_time=touch_time,
        ramp_time=ramp_time,
        lean_force=lean_force,
        settings=settings or ControllerSettings(solver=SEATED_SOLVER),
    )
    thigh_x = float(np.mean([_frame(name).translation[0] for name in THIGH_SITES]))
    seat = Plane(
        point=np.array(
            [thigh_x - SEAT_CENTRE_BEHIND_THIGH, 0.0, mannequin.seat_height + SURFACE_OVERLAP]
        ),
        normal=np.array([0.0, 0.0, 1.0]),
        mu=min(mus[name] for name in SEAT_SITES),
        name="seat",
        half_extents=SEAT_HALF_EXTENTS,
    )
    table = Plane(
        point=np.array([table_front + TABLE_HALF_EXTENTS[0], 0.0, table_height]),
        normal=np.array([0.0, 0.0, 1.0]),
        mu=mus[TABLE_HAND],
        name="table",
        half_extents=TABLE_HALF_EXTENTS,
    )
    points = compute_site_contact_points(mannequin, (*FOOT_SITES, *SEAT_SITES, TABLE_HAND))
    return MotionSetup(
        controller,
        configuration,
        np.zeros(model.nv),
        duration,
        {"reaching_hand": hand_goal, "table_hand": palm_spot, "com": com},
        planes=(ground_plane(min(mus[name] for name in FOOT_SITES), SURFACE_OVERLAP), seat, table),
        contact_points=points,
    )
