"""The report of a static analysis: figures from its numbers, forces that hold the weight."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.figure import Figure

from poise.balance.residual_radius import residual_radius
from poise.conventions import STANDARD_GRAVITY
from poise.report.analysis_figures import build_static_figures
from poise.report.analysis_report import build_static_scene, write_analysis_report
from poise.scenario.analysis import analyze_scenario
from poise.scenario.build import BuiltScenario, build_scenario
from poise.scenario.load import load_scenario


def _built(name: str) -> BuiltScenario:
    files = resources.files("poise.scenario").joinpath("files")
    return build_scenario(load_scenario(Path(str(files.joinpath(f"{name}.yaml")))))


def _artist(figure: Figure, gid: str) -> Any:
    found = figure.findobj(lambda artist: artist.get_gid() == gid)
    assert len(found) == 1, gid
    return found[0]


@pytest.fixture(scope="module")
def standing() -> tuple[BuiltScenario, Any]:
    built = _built("mannequin_standing")
    return built, analyze_scenario(built)


def test_static_figures_draw_the_report_numbers(standing: tuple[BuiltScenario, Any]) -> None:
    """The support figure shows the report's CoM, CoP and regions; the section its residual ball."""
    built, report = standing
    figures = build_static_figures(
        built.placed_stance, built.mass, built.com, report, built.friction_options
    )
    assert sorted(figures) == ["force_and_moment_sets", "support_region", "wrench_section"]
    support = figures["support_region"]
    np.testing.assert_allclose(_artist(support, "com").get_xydata(), [built.com[:2]])
    np.testing.assert_allclose(_artist(support, "cop").get_xydata(), [report.cop[:2]])
    polygon = np.array(report.support_polygon)
    np.testing.assert_allclose(
        _artist(support, "support_polygon").get_xy()[: len(polygon)], polygon
    )
    section = figures["wrench_section"]
    np.testing.assert_allclose(_artist(section, "equilibrium").get_xydata(), [[0.0, 0.0]])
    weight = np.array([0.0, 0.0, built.mass * STANDARD_GRAVITY, 0.0, 0.0, 0.0])
    expected = residual_radius(built.placed_stance, weight, built.com, 1.0, 8, "inner")
    assert _artist(section, "residual_ball").radius == pytest.approx(expected, rel=1e-12)


def test_static_scene_forces_hold_the_weight(standing: tuple[BuiltScenario, Any]) -> None:
    """The drawn sole forces sum to the weight, and their CoPs average to the report's CoP."""
    built, report = standing
    scene = build_static_scene(built, report)
    arrows = scene["frames"][0]["arrows"]
    assert sorted(arrow["name"] for arrow in arrows) == ["l_sole", "r_sole"]
    forces = np.array([arrow["force"] for arrow in arrows])
    np.testing.assert_allclose(
        forces.sum(axis=0), [0.0, 0.0, built.mass * STANDARD_GRAVITY], atol=1e-6
    )
    origins = np.array([arrow["origin"] for arrow in arrows])
    centre = (forces[:, 2:3] * origins).sum(axis=0) / forces[:, 2].sum()
    np.testing.assert_allclose(centre[:2], report.cop[:2], atol=1e-6)
    assert [cone["half_angle"] for cone in scene["frames"][0]["cones"]] == [np.arctan(0.8)] * 2


def test_point_mass_scene_is_a_sphere_of_water_on_forces_that_hold_it() -> None:
    """A 70 kg box: a sphere of radius (3m/4πρ)^⅓ at the CoM on 4 arrows summing to m g."""
    built = _built("box_on_four_points")
    scene = build_static_scene(built, analyze_scenario(built))
    (solid,) = scene["solids"]
    assert solid["kind"] == "sphere"
    assert solid["sizes"][0] == pytest.approx((3 * 70.0 / (4 * np.pi * 1000.0)) ** (1 / 3))
    frame = scene["frames"][0]
    np.testing.assert_allclose(frame["poses"][0][:3], built.com)
    assert [s["name"] for s in frame["surfaces"]] == [f"contact {i}" for i in range(1, 5)]
    forces = np.array([arrow["force"] for arrow in frame["arrows"]])
    np.testing.assert_allclose(forces.sum(axis=0), [0.0, 0.0, 70.0 * STANDARD_GRAVITY], atol=1e-6)
    points = np.array([arrow["origin"] for arrow in frame["arrows"]])
    np.testing.assert_allclose(points, built.placed_stance.compute_contact_points(), atol=1e-9)


def test_analysis_report_writes_the_page_and_the_figures(
    standing: tuple[BuiltScenario, Any], tmp_path: Path
) -> None:
    """The report page and each figure as PNG and SVG are written where asked."""
    built, report = standing
    written = write_analysis_report(
        tmp_path / "report.html", built, report, figures_folder=tmp_path
    )
    names = {"support_region", "wrench_section", "force_and_moment_sets"}
    assert set(written) == {"report"} | {f"{n}.{k}" for n in names for k in ("png", "svg")}
    assert all(path.is_file() for path in written.values())
    page = written["report"].read_text(encoding="utf-8")
    assert "friction: {model: pyramid, edges: 8, approximation: inner}" in page


def test_static_figures_give_the_residual_radius_with_its_unit(
    standing: tuple[BuiltScenario, Any],
) -> None:
    """The legends print the residual radius in N (length scale 1 m), and in N·m on the moments."""
    built, report = standing
    figures = build_static_figures(
        built.placed_stance, built.mass, built.com, report, built.friction_options
    )
    radius = _artist(figures["wrench_section"], "residual_ball").get_radius()
    assert _artist(figures["wrench_section"], "residual_ball").get_label() == (
        f"residual ball, r = {radius:.3g} N (L = 1 m)"
    )
    sets = figures["force_and_moment_sets"]
    assert _artist(sets, "force_residual_ball").get_label() == f"residual ball, r = {radius:.3g} N"
    assert _artist(sets, "moment_residual_ball").get_label() == (
        f"residual ball, r = {radius:.3g} N·m"
    )


def test_a_world_contact_of_a_mannequin_is_drawn(tmp_path: Path) -> None:
    """A contact given in the world beside the mannequin's soles gets its surface and cone."""
    source = tmp_path / "wall.yaml"
    source.write_text(
        "version: 1\n"
        "body:\n"
        "  mannequin: {stature: 1.75, mass: 75.0, sex: male}\n"
        "  posture: standing\n"
        "contacts:\n"
        "  - {type: site, site: l_sole, mu: 0.8}\n"
        "  - {type: site, site: r_sole, mu: 0.8}\n"
        "  - {type: point, position: [0.45, -0.2, 1.1], normal: [-1, 0, 0], mu: 0.6}\n",
        encoding="utf-8",
    )
    built = build_scenario(load_scenario(source))
    frame = build_static_scene(built, analyze_scenario(built))["frames"][0]
    assert [surface["name"] for surface in frame["surfaces"]] == ["l_sole", "r_sole", "contact 3"]
    wall = frame["cones"][-1]
    assert wall["name"] == "contact 3"
    np.testing.assert_allclose(wall["apex"], [0.45, -0.2, 1.1])
    np.testing.assert_allclose(wall["axis"], [-1.0, 0.0, 0.0])
    assert wall["half_angle"] == pytest.approx(np.arctan(0.6))
    np.testing.assert_allclose(frame["surfaces"][-1]["vertices"], [[0.45, -0.2, 1.1]])
