"""Bad arguments to the motion setups, pushes and events: named errors before any simulation."""

from __future__ import annotations

import math

import pytest

from poise.errors import ModelError, ShapeError, SimulationError
from poise.model import build_mannequin
from poise.simulate.events import Event, EventDetector
from poise.simulate.motions import build_quiet_standing, build_reaching
from poise.simulate.overhead_assembly import build_overhead_assembly
from poise.simulate.push_recovery import Push, build_push_recovery

MANNEQUIN = build_mannequin(1.75, 75.0, "male")


@pytest.mark.parametrize("duration", [0.0, -1.0, math.nan, math.inf])
@pytest.mark.parametrize("build", [build_quiet_standing, build_reaching, build_push_recovery])
def test_setups_refuse_a_duration_that_is_not_positive(build: object, duration: float) -> None:
    """duration 0, negative, NaN or inf is refused when the setup is built, naming duration."""
    with pytest.raises(ShapeError, match=f"duration must be a positive number, got {duration}"):
        build(MANNEQUIN, duration=duration)  # type: ignore[operator]


def test_setups_name_a_mannequin_that_is_not_one() -> None:
    """None instead of a mannequin is a ModelError, not an AttributeError."""
    for build in (build_quiet_standing, build_push_recovery):
        with pytest.raises(ModelError, match="mannequin must be a Mannequin with contact sites"):
            build(None)


def test_a_reaching_offset_must_be_a_3_vector() -> None:
    """A 2-component offset is named, not a NumPy broadcast error."""
    with pytest.raises(ShapeError, match=r"offset must be 3 finite numbers .*got \(0.1, 0.0\)"):
        build_reaching(MANNEQUIN, offset=(0.1, 0.0))  # type: ignore[arg-type]


def test_a_push_checks_its_frame_and_impulse() -> None:
    """A push on a frame that is not a name, or an impulse of 2 components, is refused."""
    with pytest.raises(SimulationError, match="push frame must be a frame name"):
        Push(3, (0.0, 10.0, 0.0), 0.0, 0.1)  # type: ignore[arg-type]
    with pytest.raises(SimulationError, match="push impulse must be 3 numbers"):
        Push.from_impulse("r_sole", (1.0, 2.0), 0.0)


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ({"push_direction": (0.0, 0.0, 0.0)}, "push_direction must be a finite non-zero 3-vector"),
        ({"push_direction": (0.0, 1.0)}, "push_direction must be a finite non-zero 3-vector"),
        ({"duration": math.nan}, "duration must be > 0 s or None"),
        ({"duration": 0.0}, "duration must be > 0 s or None"),
    ],
)
def test_the_overhead_setup_checks_its_arguments(options: dict[str, object], fragment: str) -> None:
    """A zero or 2-D push direction and a bad duration are named, not a divide warning."""
    with pytest.raises(SimulationError, match=fragment):
        build_overhead_assembly(MANNEQUIN, force=10.0, **options)  # type: ignore[arg-type]


def test_events_check_their_kind_and_the_detector_its_height() -> None:
    """An unknown event kind, or a NaN initial CoM height (no fall could be seen), is refused."""
    with pytest.raises(SimulationError, match="event kind must be one of"):
        Event(0.0, "falls", "")  # type: ignore[arg-type]
    with pytest.raises(SimulationError, match="initial_com_height must be a finite height"):
        EventDetector(math.nan)
