r"""Push recovery without stepping: timed pushes, a recovery criterion, the largest impulse.

A :class:`Push` is a constant force [N] on a body frame (world axes, at the frame
origin) over ``[start, start + duration)`` [s]; its impulse is
:math:`J = F\,T` [N·s]. :func:`compute_push_wrenches` turns pushes into the
``external_wrenches`` callback of :func:`poise.simulate.simulator.simulate`, which
the controller does not know: it recovers through its CoM, angular-momentum and
posture tasks (ankle and hip strategies), never by stepping — its feet stay
contacts.

**Recovery criterion** (:func:`assess_recovery`). A push is recovered when

1. no sole leaves its place: every contact frame stays within
   :data:`~poise.simulate.events.SLIP_TOLERANCE` (1 mm) of where it started —
   a foot that slips, lifts or tips moves its sole frame;
2. the CoM is back inside the support polygon at the end (positive CoM margin);
3. there is no fall (the CoM stays above half its initial height, and the
   simulation does not diverge or the controller fail after the body left balance:
   see :mod:`poise.simulate.simulator`) and the simulation does not diverge.

:func:`compute_largest_recoverable_impulse` brackets the largest recoverable
impulse by bisection: the bracket's lower end is recovered, its upper end is
not (each end was simulated). When every impulse up to
:data:`BRACKET_GROWTH`:sup:`MAXIMUM_GROWTHS` times the given upper end (64×) is
recovered, the answer is a lower bound ("recovers at least X N·s",
:attr:`ImpulseBracket.is_lower_bound`), not an error.

**Observation window.** The verdict is judged over the time simulated after the
push ends, :math:`W = T_\text{run} - (t_\text{push} + T_\text{push})`, and
depends on it: a run that ends before the CoM has come back, or before an
unrecovered push has carried it out of the polygon, judges a push that is not
recovered as recovered (a 0.5 s run gives 78.75 N·s where the full 2.2 s run
gives 35–37.5 N·s). The bracket says its window. The CoM task is a critically
damped spring of stiffness :math:`k` (:data:`COM_STIFFNESS`, 20 s⁻²,
:math:`\omega = \sqrt{k}`); after a velocity impulse its excursion is
:math:`x(t) \propto t\,e^{-\omega t}`, largest at :math:`1/\omega`, and back
within 10 % of that peak at :math:`\omega t = 4.89`
(:data:`RETURN_TIME_CONSTANTS`), i.e. :data:`MINIMUM_OBSERVATION_WINDOW` =
1.09 s. A shorter window is warned about (``UserWarning``); a window of zero or
less (the run ends before the push does) is refused.
"""

from __future__ import annotations

import logging
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.result import ControlStepResult
from poise.control.settings import ControllerSettings
from poise.control.tasks.angular_momentum_task import AngularMomentumTask
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.posture_task import PostureTask
from poise.errors import SimulationError
from poise.simulate.engines.base import Engine
from poise.simulate.events import SLIP_TOLERANCE
from poise.simulate.motions import (
    DEFAULT_FRICTION,
    FOOT_SITES,
    MotionSetup,
    check_contact_sites,
    check_friction,
    check_positive,
)
from poise.simulate.simulator import ExternalWrenches, SimulationResult, simulate

__all__ = [
    "DEFAULT_PUSH_DURATION",
    "DEFAULT_PUSH_FRAME",
    "MINIMUM_OBSERVATION_WINDOW",
    "ImpulseBracket",
    "Push",
    "RecoveryOutcome",
    "assess_recovery",
    "build_push_recovery",
    "compute_largest_recoverable_impulse",
    "compute_push_wrenches",
    "run_push",
]

LOGGER = logging.getLogger(__name__)

DEFAULT_PUSH_FRAME: Final[str] = "thorax"
DEFAULT_PUSH_DURATION: Final[float] = 0.1  # [s]
DEFAULT_PUSH_START: Final[float] = 0.2  # [s]
DEFAULT_RECOVERY_TIME: Final[float] = 2.0  # [s] simulated after the push starts
BRACKET_GROWTH: Final[float] = 2.0  # [-] factor applied to an upper end that was recovered
MAXIMUM_GROWTHS: Final[int] = 6  # [-] times the upper end may grow before giving up
COM_STIFFNESS: Final[float] = 20.0  # [1/s²]
POSTURE_STIFFNESS: Final[float] = 10.0  # [1/s²]
ANGULAR_MOMENTUM_DAMPING: Final[float] = 5.0  # [1/s]
RETURN_FRACTION: Final[float] = 0.1  # [-] of the CoM's peak excursion, "come back"
RETURN_TIME_CONSTANTS: Final[float] = 4.89  # [-] ω t where ω t e^(1 - ω t) = RETURN_FRACTION
MINIMUM_OBSERVATION_WINDOW: Final[float] = RETURN_TIME_CONSTANTS / math.sqrt(COM_STIFFNESS)
"""[s] after the push ends, ≈ 1.09 s: the CoM's return (module docstring)."""
TIME_TOLERANCE: Final[float] = 1e-9  # [s], rounding of step times k Δt
STOPPING_EVENTS: Final[tuple[str, ...]] = ("slip", "fall")
"""A run stops at the first of these events: the push is then not recovered."""


@dataclass(frozen=True)
class Push:
    """A constant ``force`` [N] (world axes) on ``frame`` from ``start`` for ``duration`` [s]."""

    frame: str
    force: tuple[float, float, float]
    start: float
    duration: float

    def __post_init__(self) -> None:
        if not isinstance(self.frame, str):
            raise SimulationError(
                f"push frame must be a frame name (str) of the model, got {self.frame!r}"
            )
        force = tuple(float(value) for value in np.ravel(self.force))
        if len(force) != 3 or not all(np.isfinite(force)):
            raise SimulationError(
                f"push force must be 3 finite numbers [N], got {self.force!r}; give (fx, fy, fz)"
            )
        object.__setattr__(self, "force", force)
        if not (np.isfinite(self.start) and self.start >= 0.0):
            raise SimulationError(f"push start must be a time >= 0 s, got {self.start!r}")
        if not (np.isfinite(self.duration) and self.duration > 0.0):
            raise SimulationError(f"push duration must be > 0 s, got {self.duration!r}")

    @classmethod
    def from_impulse(
        cls,
        frame: str,
        impulse: Sequence[float],
        start: float,
        duration: float = DEFAULT_PUSH_DURATION,
    ) -> Push:
        """Return the push delivering ``impulse`` [N·s] (world axes) evenly over ``duration``."""
        if not (np.isfinite(duration) and duration > 0.0):
            raise SimulationError(f"push duration must be > 0 s, got {duration!r}")
        values = np.asarray(impulse, dtype=float)
        if values.shape != (3,):
            raise SimulationError(
                f"push impulse must be 3 numbers (world axes) [N·s], got {impulse!r}"
            )
        force = values / duration
        return cls(frame, (float(force[0]), float(force[1]), float(force[2])), start, duration)

    @property
    def impulse(self) -> np.ndarray:
        """The impulse :math:`F T` [N·s], world axes (a new array)."""
        return np.asarray(self.force) * self.duration

    def is_active(self, time: float) -> bool:
        """Whether the push acts during the step that starts at ``time`` [s].

        Both ends are moved back by :data:`TIME_TOLERANCE`, so that a push of
        ``n`` steps lasts ``n`` steps despite rounding in ``k Δt``.
        """
        return self.start - TIME_TOLERANCE <= time < self.start + self.duration - TIME_TOLERANCE


def compute_push_wrenches(pushes: Sequence[Push]) -> ExternalWrenches:
    """Return ``(time, step) -> {frame: (f, 0)}``: the sum of the pushes active at ``time``."""
    schedule = tuple(pushes)

    def wrenches(time: float, step: ControlStepResult | None = None) -> Mapping[str, np.ndarray]:
        active: dict[str, np.ndarray] = {}
        for push in schedule:
            if push.is_active(time):
                wrench = active.setdefault(push.frame, np.zeros(6))
                wrench[:3] += push.force
        return active

    return wrenches


def build_push_recovery(
    mannequin: Any,
    *,
    duration: float = DEFAULT_PUSH_START + DEFAULT_RECOVERY_TIME,
    friction: float = DEFAULT_FRICTION,
    settings: ControllerSettings | None = None,
) -> MotionSetup:
    """Return the standing controller that recovers from pushes (see the module docstring).

    Level 0 holds the CoM (all axes); level 1 damps the centroidal angular momentum
    and holds the posture, with even force sharing between the soles.
    """
    check_positive(duration=duration)
    check_contact_sites(mannequin, FOOT_SITES)
    check_friction(friction)
    configuration = np.array(mannequin.posture("standing"), dtype=float)
    model = mannequin.model
    data = model.createData()
    com = np.array(pin.centerOfMass(model, data, configuration))
    feet = [Contact.at_site(mannequin, name, friction) for name in FOOT_SITES]
    tasks = [
        CoMTask(com, stiffness=COM_STIFFNESS),
        AngularMomentumTask(level=1, weight=1e-1, damping=ANGULAR_MOMENTUM_DAMPING),
        PostureTask(configuration, level=1, weight=1.0, stiffness=POSTURE_STIFFNESS),
        *(ContactForceTask(foot, level=1) for foot in feet),
    ]
    controller = WholeBodyController.from_mannequin(mannequin, tasks, feet, settings=settings)
    return MotionSetup(controller, configuration, np.zeros(model.nv), duration, {"com": com})


@dataclass(frozen=True)
class RecoveryOutcome:
    """Whether one push was recovered (criterion in the module docstring) and why not."""

    impulse: float  # [N·s]
    recovered: bool
    reason: str
    max_slip: float  # [m]
    final_com_margin: float  # [m]
    result: SimulationResult | None

    def to_dict(self) -> dict[str, object]:
        """Return the outcome as JSON-ready data."""
        return {
            "impulse": self.impulse,
            "recovered": self.recovered,
            "reason": self.reason,
            "max_slip": self.max_slip,
            "final_com_margin": self.final_com_margin,
        }


def assess_recovery(impulse: float, result: SimulationResult) -> RecoveryOutcome:
    """Apply the recovery criterion of the module docstring to a finished simulation."""
    margins = result.record.com_margin
    final_margin = float(margins[-1]) if margins.size else float("nan")
    reasons = []
    if result.max_slip > SLIP_TOLERANCE:
        reasons.append(f"a sole moved {1e3 * result.max_slip:.2f} mm (limit 1 mm)")
    if any(event.kind == "fall" for event in result.events):
        reasons.append("the mannequin fell")
    if any(event.kind == "qp_failure" for event in result.events):
        reasons.append("the controller failed after the body left balance")
    if not final_margin > 0.0:
        reasons.append(f"the CoM ended outside the support polygon (margin {final_margin:.4f} m)")
    return RecoveryOutcome(
        impulse,
        not reasons,
        "; ".join(reasons) or "recovered",
        result.max_slip,
        final_margin,
        result,
    )


def run_push(
    build_setup: Callable[[], MotionSetup],
    build_engine: Callable[[], str | Engine],
    impulse: float,
    *,
    direction: Sequence[float] = (1.0, 0.0, 0.0),
    frame: str = DEFAULT_PUSH_FRAME,
    start: float = DEFAULT_PUSH_START,
    push_duration: float = DEFAULT_PUSH_DURATION,
    duration: float | None = None,
    time_step: float = 1e-3,
) -> RecoveryOutcome:
    """Simulate one push of ``impulse`` [N·s] along ``direction`` and assess the recovery."""
    heading = np.asarray(direction, dtype=float)
    heading = heading / np.linalg.norm(heading)
    push = Push.from_impulse(frame, impulse * heading, start, push_duration)
    setup = build_setup()
    try:
        result = simulate(
            setup.controller,
            setup.configuration,
            setup.velocity,
            duration=setup.duration if duration is None else duration,
            time_step=time_step,
            engine=build_engine(),
            external_wrenches=compute_push_wrenches([push]),
            stop_on_events=STOPPING_EVENTS,
        )
    except SimulationError as error:
        LOGGER.debug("push of %.3g N·s: simulation failed: %s", impulse, error)
        return RecoveryOutcome(
            impulse, False, f"simulation failed: {error}", float("nan"), float("nan"), None
        )
    return assess_recovery(impulse, result)


@dataclass(frozen=True)
class ImpulseBracket:
    """The largest recoverable impulse lies in ``[lower, upper]`` [N·s]; every run kept.

    ``upper`` is ``None`` when no impulse tried failed: the answer is then the lower
    bound ``lower`` ("recovers at least …", :attr:`is_lower_bound`).
    ``observation_window`` [s] is the time each run simulated after the push ended,
    over which recovery was judged (module docstring).
    """

    lower: RecoveryOutcome
    upper: RecoveryOutcome | None
    outcomes: tuple[RecoveryOutcome, ...]
    observation_window: float = float("nan")  # [s]

    @property
    def largest_recoverable_impulse(self) -> float:
        """The bracket's lower end [N·s]: the largest impulse seen recovered."""
        return self.lower.impulse

    @property
    def is_lower_bound(self) -> bool:
        """Whether every impulse tried was recovered (no failed impulse bounds the answer)."""
        return self.upper is None

    def describe(self) -> str:
        """Return the answer in words, with its observation window."""
        window = f"judged over {self.observation_window:.2f} s after the push"
        if self.upper is None:
            return f"recovers at least {self.lower.impulse:.2f} N·s ({window})"
        return (
            f"largest recoverable impulse {self.lower.impulse:.2f} N·s, fails at "
            f"{self.upper.impulse:.2f} N·s: {self.upper.reason} ({window})"
        )

    def to_dict(self) -> dict[str, object]:
        """Return the bracket as JSON-ready data (impulses [N·s], window [s]).

        For a lower bound ``smallest_failed_impulse`` is ``None`` (JSON null) and
        ``failure`` says that every impulse tried was recovered.
        """
        window = self.observation_window
        return {
            "largest_recoverable_impulse": self.lower.impulse,
            "smallest_failed_impulse": None if self.upper is None else self.upper.impulse,
            "failure": (
                f"every impulse tried, up to {self.lower.impulse:g} N·s, was recovered: "
                "the answer is a lower bound"
                if self.upper is None
                else self.upper.reason
            ),
            "is_lower_bound": self.is_lower_bound,
            "observation_window": window if math.isfinite(window) else None,
            "minimum_observation_window": MINIMUM_OBSERVATION_WINDOW,
            "answer": self.describe(),
            "runs": [outcome.to_dict() for outcome in self.outcomes],
        }


def _observation_window(
    build_setup: Callable[[], MotionSetup], push_options: Mapping[str, Any]
) -> float:
    """Return the time [s] simulated after the push ends; refuse none, warn when too short."""
    duration = push_options.get("duration")
    if duration is None:
        duration = build_setup().duration
    end = push_options.get("start", DEFAULT_PUSH_START) + push_options.get(
        "push_duration", DEFAULT_PUSH_DURATION
    )
    window = float(duration) - float(end)
    if not window > 0.0:
        raise SimulationError(
            f"duration must outlast the push (it ends at {end:g} s), got {duration:g} s; "
            f"simulate at least {MINIMUM_OBSERVATION_WINDOW:.2f} s after it, i.e. "
            f"duration >= {end + MINIMUM_OBSERVATION_WINDOW:.2f} s"
        )
    if window < MINIMUM_OBSERVATION_WINDOW:
        warnings.warn(
            f"the run observes {window:.2f} s after the push, less than the "
            f"{MINIMUM_OBSERVATION_WINDOW:.2f} s the CoM needs to come back: pushes that are not "
            f"recovered may be judged recovered; use duration >= "
            f"{end + MINIMUM_OBSERVATION_WINDOW:.2f} s",
            UserWarning,
            stacklevel=3,
        )
    return window


def compute_largest_recoverable_impulse(
    build_setup: Callable[[], MotionSetup],
    build_engine: Callable[[], str | Engine],
    *,
    upper: float,
    lower: float = 0.0,
    iterations: int = 6,
    **push_options: Any,
) -> ImpulseBracket:
    """Bracket the largest recoverable impulse [N·s] by bisection (criterion: module docstring).

    ``build_setup`` and ``build_engine`` give a fresh controller and engine for each
    run; ``push_options`` go to :func:`run_push` (direction, frame, start,
    push_duration, duration, time_step). The upper end grows by
    :data:`BRACKET_GROWTH` while it is recovered, at most :data:`MAXIMUM_GROWTHS`
    times; if it is still recovered the bracket is a lower bound (``upper`` is
    ``None``). A lower end that is not recovered raises
    :class:`~poise.errors.SimulationError`, and so does a run that ends before
    the push does; a window after the push shorter than
    :data:`MINIMUM_OBSERVATION_WINDOW` is warned about (module docstring).
    """
    if not (0.0 <= lower < upper):
        raise SimulationError(
            f"impulse bracket must satisfy 0 <= lower < upper, got [{lower}, {upper}] N·s"
        )
    if iterations < 0:
        raise SimulationError(f"iterations must be >= 0, got {iterations}")
    window = _observation_window(build_setup, push_options)

    def run(impulse: float) -> RecoveryOutcome:
        outcome = run_push(build_setup, build_engine, impulse, **push_options)
        outcomes.append(outcome)
        LOGGER.info("push %.3f N·s: %s", impulse, outcome.reason)
        return outcome

    outcomes: list[RecoveryOutcome] = []
    low = run(lower)
    if not low.recovered:
        raise SimulationError(
            f"lower impulse {lower} N·s is not recovered ({low.reason}); give a smaller lower bound"
        )
    high = run(upper)
    growths = 0
    while high.recovered:
        if growths == MAXIMUM_GROWTHS:
            LOGGER.info("push %.3f N·s still recovered: a lower bound", high.impulse)
            return ImpulseBracket(high, None, tuple(outcomes), window)
        low = high
        high = run(high.impulse * BRACKET_GROWTH)
        growths += 1
    for _ in range(iterations):
        middle = run(0.5 * (low.impulse + high.impulse))
        if middle.recovered:
            low = middle
        else:
            high = middle
    return ImpulseBracket(low, high, tuple(outcomes), window)
