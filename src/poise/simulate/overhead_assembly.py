r"""Overhead assembly (Fig. 3.1): both hands press a panel overhead while standing.

The hands push along ``push_direction`` (up, by default) with a total force
:math:`F` shared evenly; the panel's reaction :math:`-F/2` on each hand is what
the body feels.

**Prediction** (:func:`predict_pressing_limit`). The balance layer's force
capability (:mod:`poise.balance.joint_force_capability`, docs/robustness.md)
extended to two equal forces: with :math:`d = -u` the force on the body,
:math:`J_l, J_r` the linear Jacobians of the two hand sites (world axes),

.. math::

    S\tau = G(q) - \tfrac{s}{2}(J_l + J_r)^\top d - \sum_i J_{c_i}^\top w_{c_i},
    \qquad |\tau_j| \le \tau_j^{\max},\qquad w_{c_i} \in \mathcal{W}_i,

and the limit is :math:`\max s` (one LP, HiGHS). Its contacts-only part is
:func:`poise.balance.max_external_force` at the hands' midpoint, exact for two
equal parallel forces (their moments about any point add up to the moment of
their sum at the midpoint); when the LP's value is below it the joints limit and
those at their torque bound are named.

**Simulation** (:func:`build_overhead_assembly`, :func:`find_simulated_limit`). The
controller holds each hand on the panel as a frictionless point contact (normal
:math:`-u`) whose normal force is pinned to a linear ramp from 0 to ``force``
(lower bound = upper bound, :mod:`poise.control.ramp`); the engine receives the
same ramped reaction as ``external_wrenches`` on the hand frames. The simulated
limit is the ramped force at the first sign of failure: a sole that lifts, tips
or slips (moves more than 1 mm), a foot's normal force falling to zero, or a QP
that can no longer hold its hard constraints (a torque saturates, a cone or the
pinned force gives way — ``qp_relaxed``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.balance.force_capability import max_external_force
from poise.contact.contact import Contact
from poise.contact.kinematics import ROOT_COORDINATES, build_stance_kinematics
from poise.contact.stance import Stance
from poise.control.controller import WholeBodyController
from poise.control.result import ControlStepResult
from poise.control.settings import ControllerSettings
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.posture_task import PostureTask
from poise.control.tasks.task import Task
from poise.errors import ModelError, SimulationError, SolverError
from poise.geometry.lp import LinearProgram
from poise.model import dynamics
from poise.simulate.engines.base import Engine
from poise.simulate.motions import (
    DEFAULT_FRICTION,
    FOOT_SITES,
    MotionSetup,
    check_contact_sites,
    check_friction,
)
from poise.simulate.simulator import ExternalWrenches, SimulationResult, simulate

__all__ = [
    "FAILURE_EVENTS",
    "HAND_SITES",
    "OVERHEAD_POSTURE",
    "OverheadSetup",
    "PressingLimit",
    "SimulatedLimit",
    "build_overhead_assembly",
    "find_simulated_limit",
    "predict_pressing_limit",
]

HAND_SITES: Final[tuple[str, str]] = ("l_palm", "r_palm")
OVERHEAD_POSTURE: Final[Mapping[str, float]] = {
    "l_shoulder_flexion": 130.0,
    "r_shoulder_flexion": 130.0,
    "l_elbow_flexion": 30.0,
    "r_elbow_flexion": 30.0,
}
"""Arms raised forward-up, elbows bent off their limit: hands 0.32 m ahead, 1.93 m high [deg]."""
PUSH_DIRECTION: Final[tuple[float, float, float]] = (0.0, 0.0, 1.0)  # the hands push up
DEFAULT_RAMP_TIME: Final[float] = 3.0  # [s]
FAILURE_EVENTS: Final[tuple[str, ...]] = ("slip", "lift_off", "qp_relaxed", "fall")
"""Events that end the pressing: the force is then beyond what the body can hold."""
TORQUE_BOUND_TOLERANCE: Final[float] = 1e-6  # [-] relative, a joint at its torque bound
COM_STIFFNESS: Final[float] = 20.0  # [1/s²]
POSTURE_STIFFNESS: Final[float] = 10.0  # [1/s²]


@dataclass(frozen=True)
class PressingLimit:
    """The predicted largest total pressing force [N] and what limits it."""

    force: float  # [N], total over both hands
    contacts_only: float  # [N], contacts alone (no torque limits)
    limiting: tuple[str, ...]  # joint names at their torque bound, or the contacts' factors

    def to_dict(self) -> dict[str, object]:
        """Return the prediction as JSON-ready data."""
        return {
            "force": self.force,
            "contacts_only": self.contacts_only,
            "limiting": list(self.limiting),
        }


def _hand_frames(mannequin: Any, sites: Sequence[str]) -> list[str]:
    frames = []
    for site in sites:
        if site not in mannequin.contact_sites:
            raise ModelError(
                f"hand site must be one of {sorted(mannequin.contact_sites)}, got {site!r}"
            )
        frames.append(str(mannequin.contact_sites[site].frame))
    return frames


def predict_pressing_limit(
    mannequin: Any,
    configuration: np.ndarray,
    stance: Stance,
    *,
    sites: Sequence[str] = HAND_SITES,
    push_direction: Sequence[float] = PUSH_DIRECTION,
    edges: int | None = None,
    approximation: str = "inner",
) -> PressingLimit:
    """Return the largest total force the hands can push along ``push_direction`` [N].

    ``stance`` holds the supporting contacts attached to the mannequin's sites (the
    soles); the LP is the module docstring's.
    """
    model = mannequin.model
    data = mannequin.create_data()
    q = np.asarray(configuration, dtype=float)
    heading = np.asarray(push_direction, dtype=float)
    on_body = -heading / np.linalg.norm(heading)
    kinematics = build_stance_kinematics(mannequin, q, stance, data=data)
    columns = kinematics.compute_generalized_wrench_generators(edges, approximation)
    frames = _hand_frames(mannequin, sites)
    share = 1.0 / len(frames)
    force_column = np.zeros(model.nv)
    points = []
    for frame in frames:
        jacobian = dynamics.frame_jacobian(model, data, q, frame)
        force_column += share * jacobian[:3].T @ on_body
        points.append(np.array(dynamics.frame_placement(model, data, q, frame).translation))
    gravity = dynamics.generalized_gravity(model, data, q)
    limits = np.asarray(mannequin.torque_limits, dtype=float)
    lower, upper = gravity.copy(), gravity.copy()
    lower[ROOT_COORDINATES:] -= limits
    upper[ROOT_COORDINATES:] += limits
    count = columns.shape[1]
    matrix = np.hstack([columns, force_column[:, None]])
    cost = np.concatenate([np.zeros(count), [-1.0]])
    result = LinearProgram(cost, matrix, lower, upper, 0.0, np.inf).solve()
    if not result.is_optimal or result.x is None:
        raise SolverError(f"the two-hand force-capability LP returned {result.status}")
    magnitude = max(0.0, float(result.x[count]))
    com = dynamics.com_position(model, data, q)
    midpoint = np.mean(points, axis=0)
    contacts_only = max_external_force(
        kinematics.stance, mannequin.mass, com, midpoint, on_body, edges, approximation
    )
    if magnitude < contacts_only.magnitude * (1.0 - TORQUE_BOUND_TOLERANCE):
        torques = (gravity - matrix @ result.x)[ROOT_COORDINATES:]
        names = [joint.name for joint in sorted(mannequin.joints, key=lambda j: j.idx_v)]
        at_bound = np.abs(torques) >= limits * (1.0 - TORQUE_BOUND_TOLERANCE)
        limiting = tuple(f"{names[i]}: torque limit" for i in np.flatnonzero(at_bound))
    else:
        limiting = tuple(
            f"{factor.name}: {factor.kind} ({factor.reason})" for factor in contacts_only.limiting
        )
    return PressingLimit(magnitude, float(contacts_only.magnitude), limiting)


@dataclass(frozen=True)
class OverheadSetup:
    """The controller setup, the ramped panel reaction and the predicted limit."""

    setup: MotionSetup
    force: float  # [N], total at the end of the ramp
    ramp_time: float  # [s]
    frames: tuple[str, ...]
    contacts: tuple[str, ...]
    push_direction: tuple[float, float, float]
    prediction: PressingLimit

    def force_at(self, time: float) -> float:
        """Total pressing force [N] at ``time`` [s] (linear ramp, then held)."""
        return self.force * min(max(time / self.ramp_time, 0.0), 1.0)

    def external_wrenches(self) -> ExternalWrenches:
        """Return ``(time, step) -> {hand frame: (f, τ)}``: the panel's reaction on each hand.

        It is the wrench of the hand's panel contact in the controller's step, whose
        normal force is pinned to the ramp (:meth:`force_at` shared evenly); taking
        its direction from the step, which turns with the palm, rather than a fixed
        world direction keeps the force-controlled arms from buckling on a
        direction mismatch the controller cannot see.
        """
        pairs = tuple(zip(self.frames, self.contacts, strict=True))

        def wrenches(time: float, step: ControlStepResult) -> Mapping[str, np.ndarray]:
            return {
                frame: np.array(step.contact_wrenches[name])
                for frame, name in pairs
                if name in step.contact_wrenches
            }

        return wrenches


def build_overhead_assembly(
    mannequin: Any,
    *,
    force: float,
    ramp_time: float = DEFAULT_RAMP_TIME,
    duration: float | None = None,
    posture: Mapping[str, float] | str = OVERHEAD_POSTURE,
    sites: Sequence[str] = HAND_SITES,
    push_direction: Sequence[float] = PUSH_DIRECTION,
    friction: float = DEFAULT_FRICTION,
    settings: ControllerSettings | None = None,
    tasks: Callable[[np.ndarray, list[Contact]], Sequence[Task]] | None = None,
) -> OverheadSetup:
    """Return the pressing setup: force ramped to ``force`` [N] over ``ramp_time`` [s].

    ``posture`` is a posture name or joint angles [deg]. The controller's tasks
    are ``tasks(q, feet)`` if given, else: level 0 the CoM held horizontally,
    level 1 the posture and even sharing between the soles. The hands' panel
    contacts carry exactly the ramped force.
    """
    if not (np.isfinite(force) and force >= 0.0):
        raise SimulationError(f"force must be a finite total force >= 0 N, got {force!r}")
    if not (np.isfinite(ramp_time) and ramp_time > 0.0):
        raise SimulationError(f"ramp_time must be > 0 s, got {ramp_time!r}")
    if duration is not None and not (np.isfinite(duration) and duration > 0.0):
        raise SimulationError(f"duration must be > 0 s or None (the ramp time), got {duration!r}")
    heading = np.asarray(push_direction, dtype=float)
    length = float(np.linalg.norm(heading)) if heading.shape == (3,) else 0.0
    if not (np.isfinite(length) and length > 0.0):
        raise SimulationError(
            f"push_direction must be a finite non-zero 3-vector (world axes), got "
            f"{push_direction!r}"
        )
    heading = heading / length
    check_contact_sites(mannequin, FOOT_SITES)
    check_friction(friction)
    model = mannequin.model
    if isinstance(posture, str):
        q = np.array(mannequin.posture(posture), dtype=float)
    else:
        q = np.array(mannequin.posture(dict(posture), degrees=True), dtype=float)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    feet = [Contact.at_site(mannequin, name, friction) for name in FOOT_SITES]
    frames = _hand_frames(mannequin, sites)
    com = np.array(pin.centerOfMass(model, data, q))
    chosen: Sequence[Task] = (
        [
            CoMTask(com, mask=(True, True, False), stiffness=COM_STIFFNESS),
            PostureTask(q, level=1, weight=1.0, stiffness=POSTURE_STIFFNESS),
            *(ContactForceTask(foot, level=1) for foot in feet),
        ]
        if tasks is None
        else tasks(q, feet)
    )
    controller = WholeBodyController.from_mannequin(mannequin, chosen, feet, settings=settings)
    share = force / len(frames)
    for site, frame in zip(sites, frames, strict=True):
        rotation = data.oMf[model.getFrameId(frame)].rotation
        normal_in_body = rotation.T @ -heading  # the panel pushes the hand along -u
        hand = Contact.frictionless(
            np.zeros(3), normal_in_body, min_normal_force=share, name=f"{site}_panel"
        ).attached_to(frame)
        controller.add_contact(hand, time=0.0, ramp_duration=ramp_time, ramp_force=share)
    direction = (float(heading[0]), float(heading[1]), float(heading[2]))
    prediction = predict_pressing_limit(
        mannequin, q, Stance(feet), sites=sites, push_direction=direction
    )
    total = ramp_time if duration is None else duration
    setup = MotionSetup(controller, q, np.zeros(model.nv), total, {"com": com})
    contacts = tuple(f"{site}_panel" for site in sites)
    return OverheadSetup(setup, force, ramp_time, tuple(frames), contacts, direction, prediction)


@dataclass(frozen=True)
class SimulatedLimit:
    """The ramped force [N] at the first failure (``None``: held to the end)."""

    force: float | None
    time: float | None  # [s]
    failure: str
    torque_ratio: float  # [-] largest |τ_j| / τ_j^max at the last recorded sample
    result: SimulationResult

    def to_dict(self) -> dict[str, object]:
        """Return the simulated limit as JSON-ready data."""
        return {
            "force": self.force,
            "time": self.time,
            "failure": self.failure,
            "torque_ratio": self.torque_ratio,
        }


def find_simulated_limit(
    overhead: OverheadSetup,
    engine: str | Engine,
    *,
    time_step: float = 1e-3,
    progress: Callable[[float], None] | None = None,
) -> SimulatedLimit:
    """Run the ramp and return the force at the first failure event (module docstring)."""
    setup = overhead.setup
    result = simulate(
        setup.controller,
        setup.configuration,
        setup.velocity,
        duration=setup.duration,
        time_step=time_step,
        engine=engine,
        external_wrenches=overhead.external_wrenches(),
        stop_on_events=FAILURE_EVENTS,
        support_contacts=FOOT_SITES,
        progress=progress,
    )
    limits = np.asarray(setup.controller.torque_upper, dtype=float)
    ratio = float(np.max(np.abs(result.record.torque[-1]) / limits))
    failures = [event for event in result.events if event.kind in FAILURE_EVENTS]
    if not failures:
        return SimulatedLimit(None, None, "held", ratio, result)
    first = failures[0]
    return SimulatedLimit(
        overhead.force_at(first.time), first.time, f"{first.kind}: {first.detail}", ratio, result
    )
