"""External wrenches in the motion report: arrows, a figure and a table, only when applied."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from matplotlib.figure import Figure

from poise.conventions import STANDARD_GRAVITY
from poise.errors import DataError
from poise.model import build_mannequin
from poise.model.mannequin import Mannequin
from poise.report.applied_wrenches import compute_applied_wrenches
from poise.report.figure_time_series import plot_external_wrenches
from poise.report.html import _rounded, _script_json, render_report
from poise.report.motion_measures import compute_motion_measures
from poise.report.motion_report import (
    build_motion_figures,
    build_motion_scene,
    write_motion_report,
)
from poise.report.palette import COLORS
from poise.report.scene import build_scene
from poise.report.scene_contacts import FORCE_SCALE
from poise.simulate.record import TrajectoryRecord
from poise.simulate.simulator import SimulationResult

from .hand_records import SAMPLES, simulation_result, sliding_record

FRICTION = {"l_sole": 0.5, "r_sole": 0.5}
PUSH = np.array([300.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # on the thorax at samples 1 and 2 [N, N·m]
PANEL = np.array([0.0, 0.0, -315.0, 1.0, -2.0, 2.0])  # on the left palm from sample 1
SCENE_SHA256 = "df07cc98381f450f8ecad3e30d092d9c07ecfc8ced17d7ccacf9748298a66cb2"
"""The scene of the record without external wrenches, as written before they were drawn."""


@pytest.fixture(scope="module")
def mannequin() -> Mannequin:
    return build_mannequin(1.75, 75.0)


def _record(
    mannequin: Mannequin, external: dict[str, np.ndarray] | None = None, moving: bool = False
) -> TrajectoryRecord:
    """The standing mannequin (its root sliding forward if ``moving``); the left sole unloads."""
    return sliding_record(mannequin, external, moving=moving)


def _pushed(mannequin: Mannequin) -> TrajectoryRecord:
    thorax = np.zeros((SAMPLES, 6))
    thorax[1:3] = PUSH
    palm = np.tile(PANEL, (SAMPLES, 1))
    palm[0] = 0.0
    return _record(mannequin, {"thorax": thorax, "l_palm": palm}, moving=True)


def _scene(mannequin: Mannequin, record: TrajectoryRecord) -> dict[str, Any]:
    measures = compute_motion_measures(mannequin, record)
    return build_motion_scene(mannequin, record, measures, FRICTION, 10.0)


def _frame_origin(mannequin: Mannequin, q: np.ndarray, frame: str) -> np.ndarray:
    data = mannequin.model.createData()
    pin.forwardKinematics(mannequin.model, data, q)
    pin.updateFramePlacements(mannequin.model, data)
    return np.array(data.oMf[mannequin.model.getFrameId(frame)].translation)


def _result(record: TrajectoryRecord) -> SimulationResult:
    return simulation_result(record)


def test_arrows_end_at_the_frame_origins_at_the_contact_forces_scale(
    mannequin: Mannequin,
) -> None:
    """Each applied force is an arrow κ f ending at its frame's origin, where it is applied only."""
    record = _pushed(mannequin)
    scene = _scene(mannequin, record)
    assert [frame["time"] for frame in scene["frames"]] == pytest.approx(record.time.tolist())
    for k, frame in enumerate(scene["frames"]):
        arrows = {arrow["name"]: arrow for arrow in frame["external_arrows"]}
        expected = {
            name: wrenches[k]
            for name, wrenches in record.external_wrenches.items()
            if np.any(wrenches[k] != 0.0)
        }
        assert sorted(arrows) == sorted(expected), k
        for name, wrench in expected.items():
            point = _frame_origin(mannequin, record.configuration[k], name)
            arrow = arrows[name]
            np.testing.assert_allclose(arrow["point"], point, atol=1e-12)
            np.testing.assert_allclose(arrow["vector"], 1e-3 * wrench[:3], atol=1e-12)
            np.testing.assert_allclose(arrow["origin"], point - 1e-3 * wrench[:3], atol=1e-12)
            np.testing.assert_allclose(arrow["torque"], wrench[3:], atol=1e-12)
    # the same metres per newton as the soles' arrows: lengths compare as the forces do
    first = scene["frames"][1]
    sole = next(arrow for arrow in first["arrows"] if arrow["name"] == "r_sole")
    palm = next(arrow for arrow in first["external_arrows"] if arrow["name"] == "l_palm")
    ratio = np.linalg.norm(palm["vector"]) / np.linalg.norm(sole["vector"])
    assert ratio == pytest.approx(315.0 / (0.5 * 75.0 * STANDARD_GRAVITY), rel=1e-12)
    assert FORCE_SCALE == 1e-3
    assert scene["colors"]["external_force"] == COLORS["external_force"]
    assert COLORS["external_force"] != COLORS["force"]


def test_a_push_between_two_frames_gets_its_own_frame(mannequin: Mannequin) -> None:
    """A push applied at one sample only, off the frames' grid, is drawn at that sample."""
    thorax = np.zeros((SAMPLES, 6))
    thorax[1] = PUSH
    record = _record(mannequin, {"thorax": thorax})
    measures = compute_motion_measures(mannequin, record)
    scene = build_motion_scene(mannequin, record, measures, FRICTION, 4.0)  # 0, 0.25 s, last
    times = [frame["time"] for frame in scene["frames"]]
    assert times == pytest.approx([0.0, 0.1, 0.3, 0.4])
    drawn = [[arrow["name"] for arrow in frame["external_arrows"]] for frame in scene["frames"]]
    assert drawn == [[], ["thorax"], [], []]


def test_a_record_without_external_wrenches_gives_the_scene_it_gave(
    mannequin: Mannequin,
) -> None:
    """No external wrench, or only zero ones: the scene is byte for byte the earlier one."""
    for external in (None, {"thorax": np.zeros((SAMPLES, 6))}):
        scene = _scene(mannequin, _record(mannequin, external))
        text = _script_json(_rounded(scene))
        assert hashlib.sha256(text.encode()).hexdigest() == SCENE_SHA256
        assert all("external_arrows" not in frame for frame in scene["frames"])
        assert "external_force" not in scene["colors"]


def test_the_figure_is_drawn_only_for_a_record_with_applied_wrenches(
    mannequin: Mannequin,
) -> None:
    """The magnitudes figure follows the contact forces with wrenches applied, else is absent."""
    plain = _record(mannequin)
    figures = build_motion_figures(
        mannequin, plain, compute_motion_measures(mannequin, plain), [], FRICTION
    )
    assert list(figures) == ["ground_trajectories", "margins", "contact_forces", "joint_torques"]
    record = _pushed(mannequin)
    figures = build_motion_figures(
        mannequin, record, compute_motion_measures(mannequin, record), [], FRICTION
    )
    assert list(figures) == [
        "ground_trajectories",
        "margins",
        "contact_forces",
        "external_wrenches",
        "joint_torques",
    ]
    figure = figures["external_wrenches"]
    thorax = _artist(figure, "external_force:thorax")
    np.testing.assert_allclose(thorax.get_ydata(), [0.0, 300.0, 300.0, 0.0, 0.0])
    palm = _artist(figure, "external_torque:l_palm")
    np.testing.assert_allclose(palm.get_ydata(), [0.0, 3.0, 3.0, 3.0, 3.0])
    assert thorax.get_color() == COLORS["external_force"]


def _artist(figure: Figure, gid: str) -> Any:
    found = figure.findobj(lambda artist: artist.get_gid() == gid)
    assert len(found) == 1, gid
    return found[0]


def test_the_torques_axes_appear_only_with_a_torque() -> None:
    """A push (force alone) gets one axes of |f|; a wrench with a moment also gets |τ|."""
    times = [0.0, 0.1, 0.2]
    push = [[0.0] * 6, [0.0, 40.0, 30.0, 0.0, 0.0, 0.0], [0.0] * 6]
    figure = plot_external_wrenches(times, {"thorax": push})
    assert len(figure.axes) == 1
    np.testing.assert_allclose(_artist(figure, "external_force:thorax").get_ydata(), [0, 50, 0])
    assert not figure.findobj(lambda artist: artist.get_gid() == "external_torque:thorax")
    twisted = [[*row[:3], 0.0, 0.0, 2.0] for row in push]
    figure = plot_external_wrenches(times, {"thorax": twisted})
    assert len(figure.axes) == 2
    np.testing.assert_allclose(_artist(figure, "external_torque:thorax").get_ydata(), 2.0)
    with pytest.raises(DataError, match="one row per time"):
        plot_external_wrenches(times, {"thorax": push[:2]})


def test_applications_are_the_runs_of_applied_samples() -> None:
    """Two pushes on one frame are two applications; a frame never pushed gives none."""
    times = np.arange(6) * 0.1
    thorax = np.zeros((6, 6))
    thorax[1:3, 0] = [100.0, 120.0]
    thorax[4, 1] = -80.0
    applications = compute_applied_wrenches(times, {"thorax": thorax, "pelvis": np.zeros((6, 6))})
    assert [a.as_dict() for a in applications] == [
        pytest.approx(
            {"frame": "thorax", "start": 0.1, "end": 0.2, "largest_force": 120.0}
            | {"largest_torque": 0.0}
        ),
        pytest.approx(
            {"frame": "thorax", "start": 0.4, "end": 0.4, "largest_force": 80.0}
            | {"largest_torque": 0.0}
        ),
    ]


def test_the_report_says_which_wrenches_were_applied(mannequin: Mannequin, tmp_path: Path) -> None:
    """The page lists each application and the legend names the arrows; without any, neither."""
    written = write_motion_report(
        tmp_path / "pushed.html", mannequin, _result(_pushed(mannequin)), FRICTION
    )
    page = written["report"].read_text(encoding="utf-8")
    assert '<h2 id="applied">Applied wrenches</h2>' in page
    assert "<tr><td>thorax</td><td>0.100</td><td>0.200</td><td>300.0</td><td>0.0</td></tr>" in page
    assert "<tr><td>l_palm</td><td>0.100</td><td>0.400</td><td>315.0</td><td>3.0</td></tr>" in page
    assert "applied external forces" in page
    assert page.count("<figure>") == 5
    written = write_motion_report(
        tmp_path / "plain.html", mannequin, _result(_record(mannequin)), FRICTION
    )
    page = written["report"].read_text(encoding="utf-8")
    assert "Applied wrenches" not in page
    assert "applied external forces" not in page
    assert page.count("<figure>") == 4


def test_a_page_without_a_scene_of_external_wrenches_has_no_such_legend(
    mannequin: Mannequin,
) -> None:
    """The legend names the applied forces only when the scene draws some."""
    standing = mannequin.posture("standing")
    analyses = {"standing": {"statically_balanced": True}}
    plain = render_report(title="t", analyses=analyses, scene=build_scene(mannequin, standing))
    pushed = render_report(
        title="t",
        analyses=analyses,
        scene=build_scene(mannequin, standing, external_wrenches=[{"thorax": PUSH}]),
    )
    assert "applied external forces" not in plain
    assert "applied external forces" in pushed


def test_the_figure_is_a_public_name_of_the_report_layer() -> None:
    """``poise.report.plot_external_wrenches`` is the figure, listed beside the other figures."""
    import poise.report

    assert "plot_external_wrenches" in poise.report.__all__
    assert poise.report.plot_external_wrenches is plot_external_wrenches


def test_a_wrench_on_an_unknown_frame_is_refused(mannequin: Mannequin) -> None:
    """An external wrench must name a frame of the model; the message says which."""
    with pytest.raises(DataError, match="unknown frame 'shoulder_blade'"):
        build_scene(
            mannequin, mannequin.posture("standing"), external_wrenches=[{"shoulder_blade": PUSH}]
        )
