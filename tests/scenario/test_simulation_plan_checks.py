"""Simulation plans refuse what they cannot run before running it, naming the field."""

from __future__ import annotations

from pathlib import Path

import pytest

from poise.errors import ScenarioError
from poise.scenario.simulation import DEFAULT_DURATION, build_simulation

HEAD = """\
version: 1
body:
  mannequin: {stature: 1.75, mass: 75.0, sex: male}
  posture: standing
contacts:
  - {type: site, site: l_sole, mu: 0.7}
  - {type: site, site: r_sole, mu: 0.7}
time_step: 0.002
tasks:
  - {type: com, level: 0}
  - {type: posture, level: 1}
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "plan.yaml"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("duration", [0.0, -1.0, float("nan")])
def test_a_duration_that_is_not_positive_is_refused(duration: float) -> None:
    """duration=0 once ran the default 3 s; now 0, negative and NaN are refused."""
    with pytest.raises(ScenarioError, match=r"^duration must be a number of seconds > 0, got"):
        build_simulation("quiet_standing", duration=duration)


def test_a_file_without_duration_runs_the_default(tmp_path: Path) -> None:
    """A scenario with no `duration` section is planned for DEFAULT_DURATION seconds."""
    assert build_simulation(_write(tmp_path, HEAD)).duration == DEFAULT_DURATION


def test_recovery_without_a_push_is_refused_when_planned(tmp_path: Path) -> None:
    """`recovery` without pushes fails at build time, not after the first simulation."""
    path = _write(tmp_path, HEAD + "recovery: {lower: 10, upper: 50}\n")
    with pytest.raises(ScenarioError) as caught:
        build_simulation(path, duration=0.05)
    assert str(caught.value).startswith(f"{path}, line 12: recovery needs perturbations")


def test_recovery_shorter_than_its_push_is_refused(tmp_path: Path) -> None:
    """A run that ends before the push does cannot bisect the recoverable impulse."""
    text = HEAD + (
        "perturbations:\n  - {frame: thorax, impulse: [30, 0, 0], start: 0.2, duration: 0.1}\n"
        "recovery: {lower: 10, upper: 50}\n"
    )
    path = _write(tmp_path, text)
    with pytest.raises(
        ScenarioError,
        match=r"which ends at 0\.3 s, .* got 0\.25 s; simulate longer \(e\.g\. --duration 0\.6\)",
    ):
        build_simulation(path, duration=0.25)
    assert build_simulation(path, duration=0.35).duration == 0.35


def test_an_unknown_panel_site_is_named_with_its_index(tmp_path: Path) -> None:
    """panel.sites[1] is named, not the whole list."""
    path = _write(tmp_path, HEAD + "panel: {sites: [l_palm, r_hand], force: 100, ramp_time: 1}\n")
    with pytest.raises(ScenarioError) as caught:
        build_simulation(path, duration=0.05)
    assert str(caught.value).startswith(f"{path}, line 12: panel.sites[1] must be one of")
    assert "got 'r_hand'" in str(caught.value)


def test_an_unknown_task_site_is_located(tmp_path: Path) -> None:
    """A task's unknown site is found when the plan is built; its line is given."""
    text = HEAD + "  - {type: frame_position, site: r_hand, level: 1}\n"
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        build_simulation(path)
    assert str(caught.value).startswith(f"{path}, line 12: tasks[2].site must be one of")


def test_a_site_listed_twice_is_named(tmp_path: Path) -> None:
    """Two contacts on l_sole (once the controller's 'task named l_sole_force exists')."""
    text = HEAD.replace(
        "  - {type: site, site: r_sole, mu: 0.7}\n",
        "  - {type: site, site: r_sole, mu: 0.7}\n  - {type: site, site: l_sole, mu: 0.5}\n",
    )
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        build_simulation(path)
    assert str(caught.value) == (
        f"{path}, line 8: contacts[2].site must be a site no other contact uses, got 'l_sole', "
        "already the site of contacts[0]; list each contact site once"
    )


def test_a_file_duration_shorter_than_its_push_is_located(tmp_path: Path) -> None:
    """The file's own `duration` too short for `recovery` is named with its line."""
    text = HEAD + (
        "duration: 0.25\n"
        "perturbations:\n  - {frame: thorax, impulse: [30, 0, 0], start: 0.2, duration: 0.1}\n"
        "recovery: {lower: 10, upper: 50}\n"
    )
    path = _write(tmp_path, text)
    with pytest.raises(ScenarioError) as caught:
        build_simulation(path)
    assert str(caught.value).startswith(
        f"{path}, line 12: duration must be longer than the push of perturbations[0]"
    )
