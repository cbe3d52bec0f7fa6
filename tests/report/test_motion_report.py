"""Measures, figures and report of a motion, on a record built by hand (closed forms)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from matplotlib.figure import Figure

from poise.conventions import STANDARD_GRAVITY
from poise.geometry.polygon import convex_hull, signed_distance
from poise.model import build_mannequin
from poise.model.mannequin import Mannequin
from poise.report.motion_measures import compute_motion_measures
from poise.report.motion_report import (
    build_motion_figures,
    build_motion_scene,
    compute_scene_indices,
)
from poise.simulate.record import TrajectoryRecord

from .hand_records import SAMPLES, SPEED, simulation_result, sliding_record


@pytest.fixture(scope="module")
def mannequin() -> Mannequin:
    return build_mannequin(1.75, 75.0)


@pytest.fixture(scope="module")
def record(mannequin: Mannequin) -> TrajectoryRecord:
    """The standing mannequin, its root's velocity forward; the left sole unloads at the end."""
    return sliding_record(mannequin)


def _sole_corners(mannequin: Mannequin, q: np.ndarray, site: str) -> np.ndarray:
    data = mannequin.create_data()
    pin.framesForwardKinematics(mannequin.model, data, q)
    placement = mannequin.site_placement(data, site)
    return np.array([placement.act(c)[:2] for c in mannequin.contact_sites[site].corners()])


def test_measures_split_forces_and_follow_the_loaded_soles(
    mannequin: Mannequin, record: TrajectoryRecord
) -> None:
    """Normal and tangential forces per sole, and a support polygon of the loaded soles only."""
    measures = compute_motion_measures(mannequin, record)
    half = 0.5 * 75.0 * STANDARD_GRAVITY
    np.testing.assert_allclose(measures.normal_forces["l_sole"], [half] * 4 + [0.0])
    np.testing.assert_allclose(measures.tangential_forces["l_sole"], [50.0] * 4 + [0.0])
    np.testing.assert_allclose(measures.tangential_forces["r_sole"], 0.0, atol=1e-12)
    q = record.configuration[0]
    both = convex_hull(
        np.vstack([_sole_corners(mannequin, q, "l_sole"), _sole_corners(mannequin, q, "r_sole")])
    )
    np.testing.assert_allclose(measures.support_polygons[0], both, atol=1e-12)
    right = convex_hull(_sole_corners(mannequin, q, "r_sole"))
    np.testing.assert_allclose(measures.support_polygons[-1], right, atol=1e-12)


def test_margin_of_stability_is_hof_closed_form(
    mannequin: Mannequin, record: TrajectoryRecord
) -> None:
    """ξ = c + ċ/√(g/l) with ċ = root speed and l the CoM height over the soles."""
    measures = compute_motion_measures(mannequin, record)
    np.testing.assert_allclose(measures.com_velocity, [[SPEED, 0.0, 0.0]] * SAMPLES, atol=1e-12)
    length = record.com[0, 2]  # soles at z = 0
    np.testing.assert_allclose(measures.leg_length, record.com[:, 2], atol=1e-9)
    xi = record.com[0, :2] + np.array([SPEED, 0.0]) / np.sqrt(STANDARD_GRAVITY / length)
    expected = signed_distance(measures.support_polygons[0], xi)
    assert measures.margin_of_stability[0] == pytest.approx(expected, abs=1e-12)


def _artist(figure: Figure, gid: str) -> Any:
    found = figure.findobj(lambda artist: artist.get_gid() == gid)
    assert len(found) == 1, gid
    return found[0]


def test_motion_figures_draw_the_record(mannequin: Mannequin, record: TrajectoryRecord) -> None:
    """The figures show the record's CoM path, margins, friction use and the footprints."""
    measures = compute_motion_measures(mannequin, record)
    figures = build_motion_figures(mannequin, record, measures, [], {"l_sole": 0.5, "r_sole": 0.5})
    assert sorted(figures) == ["contact_forces", "ground_trajectories", "joint_torques", "margins"]
    paths = figures["ground_trajectories"]
    np.testing.assert_allclose(_artist(paths, "com_path").get_xydata(), record.com[:, :2])
    assert np.all(np.isnan(_artist(paths, "zmp_path").get_xydata()))
    footprint = _artist(paths, "footprint:0").get_xy()[:4]
    np.testing.assert_allclose(
        footprint, _sole_corners(mannequin, record.configuration[0], "l_sole")
    )
    margins = _artist(
        figures["margins"], "margin:CoM margin (support polygon, or static CoM region)"
    )
    np.testing.assert_allclose(margins.get_ydata(), 50.0)
    # the simulator measures to the static CoM region when the contacts are not coplanar
    assert margins.get_label() == "CoM margin (support polygon, or static CoM region)"
    use = _artist(figures["contact_forces"], "friction_use:l_sole").get_ydata()
    half = 0.5 * 75.0 * STANDARD_GRAVITY
    np.testing.assert_allclose(use[:4], 50.0 / (0.5 * half))
    assert np.isnan(use[4])


def test_motion_scene_samples_the_record(mannequin: Mannequin, record: TrajectoryRecord) -> None:
    """At 10 frames/s the 0.4 s record gives frames at 0, 0.1, …, 0.4 s with its wrenches."""
    measures = compute_motion_measures(mannequin, record)
    scene = build_motion_scene(mannequin, record, measures, {"l_sole": 0.5, "r_sole": 0.5}, 10.0)
    assert [frame["time"] for frame in scene["frames"]] == pytest.approx(record.time.tolist())
    last = scene["frames"][-1]
    assert [arrow["name"] for arrow in last["arrows"]] == ["r_sole"]
    np.testing.assert_allclose(
        last["arrows"][0]["force"], record.contact_wrenches["r_sole"][-1][:3]
    )
    assert all(frame["zmp"] is None for frame in scene["frames"])


def test_motion_scene_draws_only_the_loaded_contacts(
    mannequin: Mannequin, record: TrajectoryRecord
) -> None:
    """The left sole, unloaded in the last sample, loses its surface and cone there only."""
    measures = compute_motion_measures(mannequin, record)
    scene = build_motion_scene(mannequin, record, measures, {"l_sole": 0.5, "r_sole": 0.5}, 10.0)
    first, last = scene["frames"][0], scene["frames"][-1]
    assert [surface["name"] for surface in first["surfaces"]] == ["l_sole", "r_sole"]
    assert [cone["name"] for cone in first["cones"]] == ["l_sole", "r_sole"]
    assert [surface["name"] for surface in last["surfaces"]] == ["r_sole"]
    assert [cone["name"] for cone in last["cones"]] == ["r_sole"]


def test_scene_indices_cover_the_motion_and_end_on_the_last_sample() -> None:
    """Sampling 0..1 s at 4 frames/s picks 0, 0.25, 0.5, 0.75 s and the last sample."""
    times = np.linspace(0.0, 1.0, 101)
    np.testing.assert_array_equal(compute_scene_indices(times, 4.0), [0, 25, 50, 75, 100])


def test_motion_report_is_written(
    mannequin: Mannequin, record: TrajectoryRecord, tmp_path: Path
) -> None:
    """A motion report page is written with the figures and the least-margin row."""
    from poise.report.motion_report import write_motion_report

    result = simulation_result(record)
    written = write_motion_report(
        tmp_path / "motion.html", mannequin, result, {"l_sole": 0.5, "r_sole": 0.5}
    )
    page = written["report"].read_text(encoding="utf-8")
    assert "<th>motion (least margins)</th><td>50.0</td>" in page
    assert page.count("<figure>") == 4


def test_margin_of_stability_agrees_with_the_simulator(mannequin: Mannequin) -> None:
    """Along a simulated reach, the XCoM margin equals the simulator's own, computed apart."""
    from poise.simulate.motions import build_reaching
    from poise.simulate.simulator import simulate

    setup = build_reaching(mannequin)
    result = simulate(
        setup.controller, setup.configuration, setup.velocity, duration=0.3, record_period=0.05
    )
    measures = compute_motion_measures(mannequin, result.record)
    assert np.all(np.isfinite(result.record.xcom_margin))
    np.testing.assert_allclose(measures.margin_of_stability, result.record.xcom_margin, atol=1e-9)


@pytest.fixture(scope="module")
def seated() -> Any:
    """A few steps of seated_work: seat, thighs and soles loaded, not coplanar."""
    from poise.scenario.simulation import run_scenario

    return run_scenario("seated_work", duration=0.02)


def _simulator_friction(seated: Any) -> dict[str, float]:
    """The μ of the simulator's own contacts, which the record's com_margin is measured with."""
    return {
        str(contact.name): float(contact.mu)
        for contact in seated.plan.build_setup().controller.active_contacts()
    }


def test_seated_margin_of_stability_is_to_the_record_static_com_region(seated: Any) -> None:
    """Seated (contacts not coplanar), a still XCoM's margin is the record's CoM margin."""
    import dataclasses

    record = seated.result.record
    friction = _simulator_friction(seated)
    still = dataclasses.replace(record, velocity=np.zeros_like(record.velocity))
    mannequin = seated.plan.built.mannequin
    measures = compute_motion_measures(mannequin, still, tuple(friction), friction=friction)
    assert np.all(np.isfinite(record.com_margin))
    np.testing.assert_allclose(measures.margin_of_stability, record.com_margin, atol=1e-9)
    np.testing.assert_allclose(measures.com_margin, record.com_margin, atol=1e-9)


def test_seated_margin_of_stability_without_friction_is_nan_and_warns(seated: Any) -> None:
    """Seated, without μ the margin of stability is NaN with a warning, never to the hull."""
    with pytest.warns(UserWarning, match="static CoM region"):
        measures = compute_motion_measures(seated.plan.built.mannequin, seated.result.record)
    assert np.all(np.isnan(measures.margin_of_stability))


def test_seated_report_says_when_its_region_is_not_the_record_s(
    seated: Any, tmp_path: Path
) -> None:
    """The margins row says so when the given μ makes a region other than the simulator's."""
    from poise.report.motion_report import write_motion_report

    mannequin = seated.plan.built.mannequin
    matching = _simulator_friction(seated)
    other = {site: 0.5 * mu for site, mu in matching.items()}
    pages = {
        label: write_motion_report(tmp_path / f"{label}.html", mannequin, seated.result, friction)[
            "report"
        ].read_text(encoding="utf-8")
        for label, friction in (("matching", matching), ("other", other))
    }
    assert "off the record" not in pages["matching"]
    assert "off the record" in pages["other"]
