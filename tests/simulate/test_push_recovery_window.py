"""The impulse bracket: a lower bound when nothing fails, judged over a stated window."""

from __future__ import annotations

import warnings

import pytest

from poise.errors import SimulationError
from poise.model import build_mannequin
from poise.simulate.push_recovery import (
    MAXIMUM_GROWTHS,
    MINIMUM_OBSERVATION_WINDOW,
    build_push_recovery,
    compute_largest_recoverable_impulse,
)

TIME_STEP = 1e-2  # [s], the coarsest step: these pushes are tiny
PUSH_START = 0.0  # [s]
PUSH_DURATION = 0.02  # [s]
TINY_UPPER = 0.01  # [N·s]: 64 times it is still a nudge


@pytest.fixture(scope="module")
def mannequin():
    """The standard 1.75 m, 75 kg mannequin."""
    return build_mannequin(1.75, 75.0, "male")


def _bracket(mannequin, duration: float, upper: float = TINY_UPPER):
    return compute_largest_recoverable_impulse(
        lambda: build_push_recovery(mannequin, duration=duration),
        lambda: "ideal",
        lower=0.0,
        upper=upper,
        iterations=0,
        start=PUSH_START,
        push_duration=PUSH_DURATION,
        duration=duration,
        time_step=TIME_STEP,
    )


def test_every_impulse_recovered_gives_a_lower_bound_not_an_error(mannequin):
    """When 64 times the upper end is recovered the answer is 'recovers at least X N·s'."""
    duration = PUSH_START + PUSH_DURATION + MINIMUM_OBSERVATION_WINDOW
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bracket = _bracket(mannequin, duration)
    largest = TINY_UPPER * 2.0**MAXIMUM_GROWTHS
    assert bracket.is_lower_bound
    assert bracket.upper is None
    assert bracket.largest_recoverable_impulse == pytest.approx(largest)
    assert all(outcome.recovered for outcome in bracket.outcomes)
    assert len(bracket.outcomes) == MAXIMUM_GROWTHS + 2
    answer = bracket.to_dict()
    assert answer["is_lower_bound"] is True
    assert answer["smallest_failed_impulse"] is None
    assert answer["observation_window"] == pytest.approx(MINIMUM_OBSERVATION_WINDOW)
    assert answer["answer"].startswith(f"recovers at least {largest:.2f} N·s (judged over 1.09 s")


def test_a_short_window_after_the_push_is_warned_about_and_stated(mannequin):
    """A run observing 0.08 s after the push warns with the needed duration and says its window."""
    with pytest.warns(UserWarning, match=r"observes 0\.08 s after the push.*duration >= 1\.11 s"):
        bracket = _bracket(mannequin, 0.1)
    assert bracket.observation_window == pytest.approx(0.08)
    assert bracket.to_dict()["observation_window"] == pytest.approx(0.08)
    assert "judged over 0.08 s after the push" in bracket.describe()


def test_a_run_that_ends_before_the_push_does_is_refused(mannequin):
    """A duration within the push leaves nothing to judge: SimulationError naming duration."""
    with pytest.raises(SimulationError, match=r"duration must outlast the push \(it ends at 0\.02"):
        _bracket(mannequin, 0.02)
