r"""The contract of every rigid-contact engine: :class:`Engine`, :class:`EngineStep`.

An engine integrates the mannequin's dynamics (3.1) with rigid unilateral
contacts and Coulomb friction (Signorini (3.11)–(3.13) and Coulomb (3.14) laws,
§3.3.2) between the body's contact points (:class:`ContactPoint`) and a list of
planes (:class:`Plane`). It is driven by joint torques:

* ``reset(q, v)`` sets the state (Pinocchio's conventions: ``q`` (nq,) with the
  root quaternion ``(x, y, z, w)``, ``v`` (nv,) with the root twist in the root
  frame, linear part first);
* ``step(tau, dt, external_wrenches=None) -> EngineStep`` advances by ``dt`` [s]
  under the joint torques ``tau`` (nv − 6,) [N·m] and returns the new state, the
  force that the environment exerts on each contact point and its state.

A contact point is ``"active"`` (pressed, sticking: slip speed below
:data:`SLIP_SPEED_TOLERANCE`), ``"sliding"`` (pressed and slipping; its slip
velocity is the tangential velocity of the body's point) or ``"separated"``
(no force).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Final, Protocol, runtime_checkable

import numpy as np

from poise.errors import ContactError, ModelError, ShapeError, SimulationError
from poise.model.mannequin import Mannequin
from poise.simulate.engines.environment import Plane, ground_plane
from poise.simulate.engines.points import ContactPoint, compute_site_contact_points

__all__ = [
    "CONTACT_STATES",
    "FORCE_TOLERANCE",
    "MAX_GENERALIZED_SPEED",
    "SLIP_SPEED_TOLERANCE",
    "ContactReading",
    "Engine",
    "EngineStep",
    "check_contact_setup",
    "check_external_wrench",
    "check_finite_state",
    "check_time_step",
    "check_torque",
]

CONTACT_STATES: Final[tuple[str, ...]] = ("active", "separated", "sliding")
FORCE_TOLERANCE: Final[float] = 1e-6  # [N], a normal force below this is no contact
SLIP_SPEED_TOLERANCE: Final[float] = 1e-3  # [m/s], a slower tangential speed is sticking
MAX_GENERALIZED_SPEED: Final[float] = 1e3  # [m/s, rad/s], a faster state has diverged


def _vector(value: object, name: str, size: int) -> np.ndarray:
    if (
        isinstance(value, np.ndarray)
        and not value.flags.writeable
        and value.dtype == np.float64
        and value.shape == (size,)
    ):
        return value  # already a read-only float vector: no copy needed
    array = np.array(value, dtype=float)
    if array.shape != (size,):
        raise ShapeError(f"{name} must have shape ({size},), got {array.shape}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class ContactReading:
    """What the environment does to one contact point during one step.

    ``position`` [m] is the point on the body (world frame) at the end of the
    step; ``force`` [N] is the force that the environment exerts on the body at
    that point (world axes); ``slip_velocity`` [m/s] is the velocity of the body's
    point tangent to the plane touched (world axes; zero when separated);
    ``plane`` names the plane touched, or the nearest one when separated;
    ``distance`` [m] is the signed distance to that plane (negative inside).
    """

    name: str
    state: str
    plane: str
    position: np.ndarray
    force: np.ndarray
    slip_velocity: np.ndarray
    distance: float

    def __post_init__(self) -> None:
        if self.state not in CONTACT_STATES:
            raise SimulationError(
                f"contact {self.name!r}: state must be one of {CONTACT_STATES}, got {self.state!r}"
            )
        for field_name in ("position", "force", "slip_velocity"):
            object.__setattr__(self, field_name, _vector(getattr(self, field_name), field_name, 3))

    @property
    def slip_speed(self) -> float:
        """Norm of the slip velocity [m/s]."""
        return float(np.linalg.norm(self.slip_velocity))


@dataclass(frozen=True)
class EngineStep:
    """The state after one step and what the contacts did during it.

    ``time`` [s] is the time at the end of the step; ``q`` (nq,) and ``v`` (nv,)
    follow Pinocchio's conventions (module docstring); ``contacts`` has one
    :class:`ContactReading` per contact point of the engine, in its order.
    """

    time: float
    q: np.ndarray
    v: np.ndarray
    contacts: tuple[ContactReading, ...]

    def __post_init__(self) -> None:
        q = np.array(self.q, dtype=float)
        v = np.array(self.v, dtype=float)
        if q.ndim != 1 or v.ndim != 1:
            raise ShapeError(f"q and v must be vectors, got shapes {q.shape} and {v.shape}")
        q.setflags(write=False)
        v.setflags(write=False)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "v", v)
        object.__setattr__(self, "contacts", tuple(self.contacts))

    def contact(self, name: str) -> ContactReading:
        """Return the reading of contact point ``name``; raise :class:`SimulationError`."""
        for reading in self.contacts:
            if reading.name == name:
                return reading
        raise SimulationError(
            f"no contact point {name!r}; points are {[reading.name for reading in self.contacts]}"
        )

    def total_contact_force(self) -> np.ndarray:
        """Return the sum of the contact forces on the body [N], world axes."""
        total = np.zeros(3)
        for reading in self.contacts:
            total += reading.force
        return total

    def states(self) -> dict[str, str]:
        """Return ``{contact point name: state}``."""
        return {reading.name: reading.state for reading in self.contacts}


@runtime_checkable
class Engine(Protocol):
    """A rigid frictional contact engine (see the module docstring)."""

    name: str

    @property
    def time(self) -> float:
        """Simulated time [s] since the last :meth:`reset`."""
        ...

    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the state (Pinocchio's conventions) and the time to zero."""
        ...

    def step(
        self,
        tau: np.ndarray,
        dt: float,
        external_wrenches: Mapping[str, np.ndarray] | None = None,
    ) -> EngineStep:
        """Advance by ``dt`` [s] under joint torques ``tau`` (nv − 6,) [N·m].

        ``external_wrenches`` maps frame names to wrenches ``(f, τ)`` [N, N·m] in
        world axes at the frame's origin, applied during the step.
        """
        ...


def check_time_step(dt: float) -> float:
    """Return ``dt`` as a float; raise :class:`SimulationError` unless it is in (0, 0.1] s."""
    try:
        value = float(dt)
    except (TypeError, ValueError):
        value = float("nan")
    if not (np.isfinite(value) and 0.0 < value <= 0.1):
        raise SimulationError(
            f"dt must be a time step in (0, 0.1] s, got {dt!r}; use 1e-3 for 1 kHz"
        )
    return value


def check_torque(tau: np.ndarray, actuated: int) -> np.ndarray:
    """Return ``tau`` as an (actuated,) array; raise on a wrong shape or a non-finite value."""
    array = np.asarray(tau, dtype=float)
    if array.shape != (actuated,):
        raise ShapeError(
            f"tau must have shape ({actuated},) (one torque per actuated joint, v order), "
            f"got {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        raise SimulationError(f"tau must be finite, got {array}")
    return array


def check_finite_state(time: float, q: np.ndarray, v: np.ndarray, engine: str) -> None:
    """Raise :class:`SimulationError` if ``q``/``v`` are not finite or ``v`` diverged."""
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise SimulationError(
            f"{engine} engine: the state became NaN or infinite at t = {time:.6g} s"
        )
    speed = float(np.max(np.abs(v))) if v.size else 0.0
    if speed > MAX_GENERALIZED_SPEED:
        raise SimulationError(
            f"{engine} engine: the simulation diverged at t = {time:.6g} s "
            f"(|v| = {speed:.3g} > {MAX_GENERALIZED_SPEED:g} m/s or rad/s)"
        )


def check_contact_setup(
    mannequin: Mannequin,
    planes: Sequence[Plane] | None,
    contact_points: Iterable[ContactPoint] | None,
    mu: float,
) -> tuple[tuple[Plane, ...], tuple[ContactPoint, ...]]:
    """Return an engine's planes and contact points, defaults filled in.

    No ``planes`` is the ground plane of Coulomb coefficient ``mu``; no
    ``contact_points`` is :func:`compute_site_contact_points` of the mannequin.
    Raise :class:`ModelError` for a mannequin that is not one, :class:`ContactError`
    on an empty list of planes or an item that is not a Plane or a ContactPoint.
    """
    if not isinstance(mannequin, Mannequin):
        raise ModelError(
            f"mannequin must be a poise Mannequin, got {type(mannequin).__name__}; build one "
            "with build_mannequin() or build_box()"
        )
    plane_tuple = tuple(planes) if planes is not None else (ground_plane(mu),)
    if not plane_tuple:
        raise ContactError("planes must hold at least one Plane, got none")
    for index, plane in enumerate(plane_tuple):
        if not isinstance(plane, Plane):
            raise ContactError(
                f"planes[{index}] must be a Plane, got {type(plane).__name__}; build it with "
                "Plane(point, normal, mu) or ground_plane(mu)"
            )
    points = (
        tuple(contact_points)
        if contact_points is not None
        else compute_site_contact_points(mannequin)
    )
    for index, point in enumerate(points):
        if not isinstance(point, ContactPoint):
            raise ContactError(
                f"contact_points[{index}] must be a ContactPoint, got {type(point).__name__}; "
                "build them with compute_site_contact_points(mannequin)"
            )
    return plane_tuple, points


def check_external_wrench(frame_name: str, wrench: np.ndarray) -> np.ndarray:
    """Return one of ``external_wrenches`` as a float (6,) array; raise unless finite (f, τ)."""
    wrench_array = np.asarray(wrench, dtype=float)
    if wrench_array.shape != (6,) or not np.all(np.isfinite(wrench_array)):
        raise SimulationError(
            f"external_wrenches[{frame_name!r}] must be a finite (f, τ) 6-vector "
            f"[N, N·m], got {wrench!r}"
        )
    return wrench_array
