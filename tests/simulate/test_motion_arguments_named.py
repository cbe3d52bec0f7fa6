"""Each motion builder names the argument that is wrong: reach_time, reach, friction."""

from __future__ import annotations

import functools

import pytest

from poise.errors import ShapeError
from poise.model import build_mannequin
from poise.simulate.motions import build_quiet_standing, build_reaching
from poise.simulate.overhead_assembly import build_overhead_assembly
from poise.simulate.push_recovery import build_push_recovery
from poise.simulate.seated_work import build_seated_work
from poise.simulate.sit_to_stand import build_sit_to_stand


@pytest.fixture(scope="module")
def mannequin():
    """The standard 1.75 m, 75 kg mannequin."""
    return build_mannequin(1.75, 75.0, "male")


def test_a_negative_reach_time_is_named(mannequin):
    """build_reaching(reach_time=-1) names reach_time, not the reference's duration."""
    with pytest.raises(ShapeError, match=r"^reach_time must be a positive number, got -1$"):
        build_reaching(mannequin, reach_time=-1)


@pytest.mark.parametrize("reach", [(1, 2, 3), (0.4,), (0.4, float("nan"))])
def test_a_seated_reach_must_be_a_pair(mannequin, reach):
    """build_seated_work(reach=...) that is not 2 finite numbers raises ShapeError naming reach."""
    with pytest.raises(ShapeError, match=r"^reach must be 2 finite numbers \(forward, lateral\)"):
        build_seated_work(mannequin, reach=reach)


@pytest.mark.parametrize(
    "build",
    [
        build_quiet_standing,
        build_reaching,
        build_sit_to_stand,
        build_seated_work,
        build_push_recovery,
        functools.partial(build_overhead_assembly, force=100.0),
    ],
)
def test_a_negative_friction_is_named_with_its_value(mannequin, build):
    """friction=-0.5 raises ShapeError naming friction and -0.5 (not mu, not a scaled value)."""
    with pytest.raises(ShapeError, match=r"^friction must be a finite Coulomb .* got -0\.5;"):
        build(mannequin, friction=-0.5)
