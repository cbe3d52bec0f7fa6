"""Every figure function on a small case: files, pixel size, and the plotted data read back."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ElementTree
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_hex
from matplotlib.figure import Figure
from PIL import Image

from poise.errors import DataError, GeometryError, ShapeError
from poise.report.canvas import create_figure, save_figure
from poise.report.figure_support import plot_support_region
from poise.report.figure_time_series import (
    plot_contact_forces,
    plot_joint_torques,
    plot_margins,
)
from poise.report.figure_trajectory import plot_ground_trajectories
from poise.report.figure_wrench_section import plot_wrench_section
from poise.report.figure_wrench_sets import TICKS_PER_AXIS, plot_force_and_moment_sets
from poise.report.palette import COLORS

VISIBLE_SHARE = 1e-3  # a drawn quantity covers at least 0.1 % of the figure's pixels
COLOUR_TOLERANCE = 24  # [0-255] per channel: a line's pixels, smoothed at its edges
GAP_SHARE = 1e-4  # a line seen through the dashes of an equal one covers at least 0.01 %
MARKER_SHARE = 1e-5  # a visible marker covers at least 5 of the figure's 480 000 pixels
SQUARE = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])


def _artist(figure: Figure, gid: str) -> Any:
    found = figure.findobj(lambda artist: artist.get_gid() == gid)
    assert len(found) == 1, f"expected one artist with gid {gid!r}, found {len(found)}"
    return found[0]


def _check_files(figure: Figure, tmp_path: Path, size: tuple[int, int]) -> None:
    paths = save_figure(figure, tmp_path / "figure")
    assert sorted(paths) == ["png", "svg"]
    with Image.open(paths["png"]) as image:
        assert image.size == size
    root = ElementTree.parse(paths["svg"]).getroot()
    # 100 pixels per inch, 72 points per inch
    assert root.get("width") == f"{size[0] * 0.72:g}pt"
    assert root.get("height") == f"{size[1] * 0.72:g}pt"


def test_support_region_figure_draws_the_given_points_and_the_margin(tmp_path: Path) -> None:
    """The support figure holds the polygon, the points, and the margin as a distance."""
    region = 0.5 * SQUARE
    figure = plot_support_region(
        SQUARE,
        [0.3, 0.1],
        static_com_region=region,
        cop=[0.2, -0.2],
        zmp=[0.1, 0.4],
        xcom=[0.9, 0.2],
        size=(640, 480),
    )
    _check_files(figure, tmp_path, (640, 480))
    np.testing.assert_allclose(_artist(figure, "support_polygon").get_xy()[:4], SQUARE)
    np.testing.assert_allclose(_artist(figure, "static_com_region").get_xy()[:4], region)
    for gid, point in (("com", [0.3, 0.1]), ("cop", [0.2, -0.2]), ("zmp", [0.1, 0.4])):
        np.testing.assert_allclose(_artist(figure, gid).get_xydata(), [point])
    # CoM (0.3, 0.1) in the square of half side 0.5: nearest edge x = 0.5, distance 0.2 m
    com_margin = _artist(figure, "com_margin")
    np.testing.assert_allclose(com_margin.get_xydata(), [[0.3, 0.1], [0.5, 0.1]], atol=1e-12)
    assert com_margin.get_label() == "CoM margin = 200.0 mm"
    # XCoM (0.9, 0.2) in the square of half side 1: nearest edge x = 1, distance 0.1 m
    xcom_margin = _artist(figure, "xcom_margin")
    np.testing.assert_allclose(xcom_margin.get_xydata(), [[0.9, 0.2], [1.0, 0.2]], atol=1e-12)
    assert xcom_margin.get_label() == "margin of stability (XCoM) = 100.0 mm"


def test_support_region_margin_is_negative_outside(tmp_path: Path) -> None:
    """A CoM outside the polygon gets a negative margin drawn to the nearest corner."""
    figure = plot_support_region(SQUARE, [2.0, 3.0])
    margin = _artist(figure, "com_margin")
    np.testing.assert_allclose(margin.get_xydata(), [[2.0, 3.0], [1.0, 1.0]], atol=1e-12)
    assert margin.get_label() == f"CoM margin = {-1000.0 * np.sqrt(5.0):.1f} mm"


def test_wrench_section_of_a_box_is_the_rectangle_of_its_two_half_widths(tmp_path: Path) -> None:
    """The (fx, τy) section of the box |w_i| ≤ c_i through w0 is [-c_fx, c_fx] × [-c_τy, c_τy]."""
    half_widths = np.array([50.0, 40.0, 800.0, 20.0, 30.0, 5.0])
    A = np.vstack([np.eye(6), -np.eye(6)])
    b = np.concatenate([half_widths, half_widths])
    equilibrium = np.array([10.0, 0.0, 700.0, 1.0, -5.0, 0.0])
    first, second = np.eye(6)[0], np.eye(6)[4]
    figure = plot_wrench_section(
        A,
        b,
        equilibrium,
        first,
        second,
        extent=1000.0,
        residual_radius=3.0,
        axis_labels=("f_x [N]", "τ_y [N·m]"),
        size=(500, 500),
    )
    _check_files(figure, tmp_path, (500, 500))
    vertices = _artist(figure, "wrench_section").get_xy()[:-1]
    expected = {(50.0, 30.0), (-50.0, 30.0), (-50.0, -30.0), (50.0, -30.0)}
    assert {tuple(np.round(vertex, 9)) for vertex in vertices} == expected
    np.testing.assert_allclose(_artist(figure, "equilibrium").get_xydata(), [[10.0, -5.0]])
    disc = _artist(figure, "residual_ball")
    np.testing.assert_allclose(disc.center, [10.0, -5.0])
    assert disc.radius == 3.0


def test_wrench_section_rejects_directions_that_are_not_orthonormal() -> None:
    """Two non-orthogonal section directions raise GeometryError naming them."""
    A = np.vstack([np.eye(3), -np.eye(3)])
    with pytest.raises(GeometryError, match="orthonormal"):
        plot_wrench_section(A, np.ones(6), np.zeros(3), [1, 0, 0], [1, 1, 0], extent=2.0)


def test_force_and_moment_sets_are_the_projections_of_the_wrench_vertices(tmp_path: Path) -> None:
    """For a 6-D box the drawn force and moment hull vertices are the 8 corners of each 3-D box."""
    signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * 6, indexing="ij")).reshape(6, -1).T
    half_widths = np.array([100.0, 80.0, 900.0, 30.0, 20.0, 10.0])
    vertices = signs * half_widths + np.array([0.0, 0.0, 900.0, 0.0, 0.0, 0.0])
    equilibrium = np.array([0.0, 0.0, 735.0, 1.0, 2.0, 0.0])
    figure = plot_force_and_moment_sets(vertices, equilibrium, residual_radius=5.0)
    _check_files(figure, tmp_path, (1200, 600))
    for name, block in (("force", slice(0, 3)), ("moment", slice(3, 6))):
        drawn = np.array(_artist(figure, f"{name}_vertices").get_data_3d()).T
        corners = np.unique(vertices[:, block], axis=0)
        assert corners.shape == (8, 3)
        np.testing.assert_allclose(np.unique(drawn, axis=0), corners)
        centre = np.array(_artist(figure, f"{name}_equilibrium").get_data_3d()).T
        np.testing.assert_allclose(centre, [equilibrium[block]])
        ball = np.concatenate(_artist(figure, f"{name}_residual_ball")._segments3d)
        np.testing.assert_allclose(np.linalg.norm(ball - equilibrium[block], axis=1), 5.0)


def test_force_and_moment_sets_reject_a_flat_set() -> None:
    """Wrench vertices whose forces are coplanar raise GeometryError, not a Qhull traceback."""
    vertices = np.zeros((8, 6))
    vertices[:, 0] = np.arange(8.0)
    vertices[:, 3:] = np.random.default_rng(0).normal(size=(8, 3))
    with pytest.raises(GeometryError, match="force set"):
        plot_force_and_moment_sets(vertices, np.zeros(6))


def test_ground_trajectories_mark_phase_changes_on_the_com_path(tmp_path: Path) -> None:
    """Paths are drawn as given and a phase change sits at the interpolated CoM position."""
    times = np.linspace(0.0, 1.0, 11)
    com = np.column_stack([0.1 * times, 0.2 * times])
    zmp = np.column_stack([0.1 * times**2, np.zeros_like(times)])
    footprints = [SQUARE * 0.1 + [0.0, 0.1], SQUARE * 0.1 - [0.0, 0.1]]
    figure = plot_ground_trajectories(
        times, com, zmp, footprints, phase_changes=[(0.25, "lift"), (0.8, "touch")]
    )
    _check_files(figure, tmp_path, (800, 600))
    np.testing.assert_allclose(_artist(figure, "com_path").get_xydata(), com)
    np.testing.assert_allclose(_artist(figure, "zmp_path").get_xydata(), zmp)
    np.testing.assert_allclose(_artist(figure, "footprint:1").get_xy()[:4], footprints[1])
    marks = _artist(figure, "phase_changes").get_xydata()
    np.testing.assert_allclose(marks, [[0.025, 0.05], [0.08, 0.16]], atol=1e-12)


def test_ground_trajectories_reject_paths_of_the_wrong_length() -> None:
    """A ZMP path with fewer rows than times raises DataError naming zmp."""
    with pytest.raises(ShapeError, match="zmp must have one row per time"):
        plot_ground_trajectories([0.0, 1.0], np.zeros((2, 2)), np.zeros((3, 2)), [SQUARE])


def test_margins_are_drawn_in_millimetres(tmp_path: Path) -> None:
    """Each margin series is drawn against time, converted from m to mm."""
    times = np.linspace(0.0, 2.0, 5)
    margins = {"CoM margin": np.array([0.1, 0.08, 0.05, 0.02, -0.01]), "MoS": np.full(5, 0.03)}
    figure = plot_margins(times, margins, size=(400, 300))
    _check_files(figure, tmp_path, (400, 300))
    for name, series in margins.items():
        line = _artist(figure, f"margin:{name}")
        np.testing.assert_allclose(line.get_xdata(), times)
        np.testing.assert_allclose(line.get_ydata(), 1000.0 * series)


def test_contact_forces_show_the_share_of_friction_used(tmp_path: Path) -> None:
    """The lower axes show |f_t| / (μ f_n), and nothing where the contact carries no load."""
    times = np.array([0.0, 0.5, 1.0])
    normal = {"left": np.array([400.0, 200.0, 0.0]), "right": np.array([300.0, 300.0, 300.0])}
    tangential = {"left": np.array([40.0, 60.0, 0.0]), "right": np.array([0.0, 90.0, 180.0])}
    figure = plot_contact_forces(times, normal, tangential, {"left": 0.5, "right": 0.6})
    _check_files(figure, tmp_path, (800, 600))
    np.testing.assert_allclose(_artist(figure, "normal:left").get_ydata(), normal["left"])
    np.testing.assert_allclose(_artist(figure, "friction_use:left").get_ydata(), [0.2, 0.6, np.nan])
    np.testing.assert_allclose(_artist(figure, "friction_use:right").get_ydata(), [0.0, 0.5, 1.0])
    np.testing.assert_allclose(_artist(figure, "limit").get_ydata(), [1.0, 1.0])


def test_joint_torques_keep_the_most_loaded_joints(tmp_path: Path) -> None:
    """|τ|/τ_max is drawn for the `count` joints with the largest peak ratio, largest first."""
    times = np.array([0.0, 1.0])
    torques = np.array([[10.0, -90.0, 5.0], [-20.0, 30.0, 47.0]])
    limits = np.array([100.0, 100.0, 50.0])
    figure = plot_joint_torques(times, torques, limits, ["hip", "knee", "ankle"], count=2)
    _check_files(figure, tmp_path, (800, 600))
    lines = [line for line in figure.axes[0].lines if line.get_gid().startswith("torque:")]
    assert [line.get_gid() for line in lines] == ["torque:ankle", "torque:knee"]
    np.testing.assert_allclose(lines[0].get_ydata(), [0.1, 0.94])
    np.testing.assert_allclose(lines[1].get_ydata(), [0.9, 0.3])


def test_joint_torques_reject_a_non_positive_limit() -> None:
    """A zero torque limit raises DataError naming limits."""
    with pytest.raises(DataError, match="limits must be positive"):
        plot_joint_torques([0.0], [[1.0]], [0.0], ["hip"])


def test_figure_size_must_be_whole_pixels() -> None:
    """A figure size given in inches-like floats raises ShapeError naming size."""
    with pytest.raises(ShapeError, match="size must be"):
        create_figure((8.0, 6.0))  # type: ignore[arg-type]


def test_support_region_rejects_a_polygon_of_the_wrong_shape() -> None:
    """A (k, 3) support polygon raises ShapeError naming support_polygon."""
    with pytest.raises(ShapeError, match="support_polygon must have shape"):
        plot_support_region(np.zeros((4, 3)), [0.0, 0.0])


def test_ground_trajectories_leave_gaps_where_the_zmp_is_undefined() -> None:
    """A NaN ZMP sample (no normal force) stays NaN in the drawn path, a gap."""
    times = np.array([0.0, 1.0, 2.0])
    zmp = np.array([[0.0, 0.0], [np.nan, np.nan], [0.1, 0.0]])
    figure = plot_ground_trajectories(times, np.zeros((3, 2)), zmp, [SQUARE])
    drawn = _artist(figure, "zmp_path").get_xydata()
    np.testing.assert_array_equal(np.isnan(drawn), np.isnan(zmp))
    np.testing.assert_allclose(drawn[[0, 2]], zmp[[0, 2]])


def test_ground_trajectories_reject_a_partly_missing_sample() -> None:
    """A ZMP row with one NaN coordinate raises DataError: a sample is missing or not."""
    with pytest.raises(DataError, match="partly NaN row"):
        plot_ground_trajectories([0.0], np.zeros((1, 2)), [[0.0, np.nan]], [SQUARE])


def test_save_figure_rejects_an_unknown_format(tmp_path: Path) -> None:
    """Asking for a JPEG raises DataError naming formats and the accepted ones."""
    with pytest.raises(DataError, match=r"formats must be a non-empty subset of \('png', 'svg'\)"):
        save_figure(create_figure(), tmp_path / "figure", ["jpg"])


def _colour_share(figure: Figure, colour: str) -> float:
    """Share of the figure's pixels within a few levels of ``colour`` (#rrggbb)."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    with Image.open(buffer) as image:
        pixels = np.asarray(image.convert("RGB"), dtype=int)
    target = np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)])
    return float(np.mean(np.abs(pixels - target).max(axis=-1) <= COLOUR_TOLERANCE))


def test_ground_trajectories_show_a_com_path_that_lies_on_the_zmp_path() -> None:
    """A body at rest has its CoM and ZMP on one line: both colours stay visible, legend aside."""
    times = np.linspace(0.0, 1.0, 21)
    path = np.column_stack([0.2 * times, np.zeros_like(times)])
    figure = plot_ground_trajectories(times, path, path, [SQUARE * 0.1 + [0.1, 0.2]])
    figure.axes[0].get_legend().remove()
    assert _colour_share(figure, COLORS["com"]) > VISIBLE_SHARE
    assert _colour_share(figure, COLORS["zmp"]) > VISIBLE_SHARE


def test_ground_trajectories_label_simultaneous_phase_changes_once() -> None:
    """Two feet lifting off at one time give one label, not two texts printed over each other."""
    times = np.linspace(0.0, 1.0, 11)
    com = np.column_stack([0.1 * times, np.zeros_like(times)])
    changes = [(0.559, "lift off"), (0.559, "lift off"), (0.8, "touch down")]
    figure = plot_ground_trajectories(times, com, com, [SQUARE * 0.1], phase_changes=changes)
    texts = [text.get_text() for text in figure.axes[0].texts]
    assert texts == ["lift off ×2 (0.56 s)", "touch down (0.80 s)"]
    assert _artist(figure, "phase_changes").get_xydata().shape == (3, 2)


def test_force_and_moment_sets_use_one_scale_and_legible_ticks() -> None:
    """Each 3-D part spans the same length on its three axes, with at most 5 ticks on each."""
    signs = np.array(np.meshgrid(*[[-1.0, 1.0]] * 6, indexing="ij")).reshape(6, -1).T
    half_widths = np.array([540.0, 540.0, 735.0, 900.0, 900.0, 200.0])
    vertices = signs * half_widths + np.array([0.0, 0.0, 735.0, 0.0, 0.0, 0.0])
    figure = plot_force_and_moment_sets(vertices, [0.0, 0.0, 735.0, 0, 0, 0], residual_radius=30.0)
    FigureCanvasAgg(figure).draw()
    assert len(figure.axes) == 2
    for axes in figure.axes:
        limits = (axes.get_xlim(), axes.get_ylim(), axes.get_zlim())
        spans = [np.ptp(limit) for limit in limits]
        np.testing.assert_allclose(spans, spans[0])
        for axis, (low, high) in zip((axes.xaxis, axes.yaxis, axes.zaxis), limits, strict=True):
            shown = [tick for tick in axis.get_ticklocs() if low <= tick <= high]
            assert 2 <= len(shown) <= TICKS_PER_AXIS + 1, (axis.axis_name, shown)


def test_support_region_shows_every_point_of_a_body_at_rest() -> None:
    """CoM projection, CoP, ZMP and XCoM at one place are all seen (nested), legend aside."""
    point = [0.2, 0.1]
    figure = plot_support_region(SQUARE, point, cop=point, zmp=point, xcom=point)
    figure.axes[0].get_legend().remove()
    for name in ("com", "cop", "zmp", "xcom"):
        assert _colour_share(figure, COLORS[name]) > MARKER_SHARE, name


def test_support_region_tells_the_two_margins_apart() -> None:
    """The CoM margin is dashed, the XCoM margin dotted, each named as in the margins table."""
    figure = plot_support_region(SQUARE, [0.3, 0.1], xcom=[0.5, 0.0])
    com_margin, xcom_margin = _artist(figure, "com_margin"), _artist(figure, "xcom_margin")
    assert (com_margin.get_linestyle(), xcom_margin.get_linestyle()) == ("--", ":")
    assert com_margin.get_label().startswith("CoM margin = ")
    assert xcom_margin.get_label().startswith("margin of stability (XCoM) = ")


def test_joint_torques_legend_stays_off_the_curves() -> None:
    """Nine legend entries sit under the axes, inside the figure, never over a curve or limit."""
    times = np.linspace(0.0, 1.0, 11)
    names = [f"joint_{index}" for index in range(8)]
    torques = np.outer(times, np.linspace(10.0, 95.0, 8))  # every ratio reaches 0.1 to 0.95
    figure = plot_joint_torques(times, torques, np.full(8, 100.0), names)
    renderer = FigureCanvasAgg(figure).get_renderer()
    figure.draw(renderer)
    legend = figure.axes[0].get_legend().get_window_extent(renderer)
    assert len(figure.axes[0].get_legend().get_texts()) == 9
    assert not legend.overlaps(figure.axes[0].get_window_extent(renderer))
    assert legend.x0 >= 0.0 and legend.y0 >= 0.0
    assert legend.x1 <= figure.bbox.width and legend.y1 <= figure.bbox.height


def test_contact_forces_show_a_steady_load_as_steady() -> None:
    """Normal forces that vary by 0.03 N are drawn on an axis from 0 N, not blown up to fill it."""
    times = np.linspace(0.0, 0.3, 31)
    steady = 367.875 + 0.03 * np.exp(-50.0 * times)
    figure = plot_contact_forces(times, {"l_sole": steady}, {"l_sole": np.zeros(31)}, 0.7)
    low, high = figure.axes[0].get_ylim()
    assert low == 0.0
    assert steady.max() <= high <= 1.1 * steady.max()


def test_equal_margins_both_stay_visible() -> None:
    """A CoM margin equal to the margin of stability (a body at rest) leaves both colours seen."""
    times = np.linspace(0.0, 3.0, 31)
    equal = np.full(31, 0.0662)
    figure = plot_margins(times, {"CoM margin": equal, "margin of stability": equal})
    colours = [to_hex(line.get_color()) for line in figure.axes[0].lines[:2]]
    figure.axes[0].get_legend().remove()
    for colour in colours:
        assert _colour_share(figure, colour) > VISIBLE_SHARE, colour


def test_equal_contact_forces_and_torques_both_stay_visible() -> None:
    """Left and right soles (or joints) carrying the same load are both seen, not one over one."""
    times = np.linspace(0.0, 0.5, 51)
    load = 368.0 + 50.0 * np.sin(10.0 * times)
    share = 30.0 * times
    forces = plot_contact_forces(
        times, {"l_sole": load, "r_sole": load}, {"l_sole": share, "r_sole": share}, 0.7
    )
    forces.axes[0].get_legend().remove()
    torques = plot_joint_torques(
        times, np.column_stack([load, load]) / 5.0, [100.0, 100.0], ["l_hip", "r_hip"]
    )
    torques.axes[0].get_legend().remove()
    for figure in (forces, torques):
        for line in figure.axes[0].lines[:2]:
            assert _colour_share(figure, to_hex(line.get_color())) > GAP_SHARE, line.get_gid()


@pytest.mark.parametrize("shape", ["tall", "wide"])
def test_ground_figures_keep_the_legend_off_the_axes(shape: str) -> None:
    """The support and trajectory legends stand beside the axes, whole, over no region."""
    region = SQUARE * ([0.13, 0.14] if shape == "tall" else [0.9, 0.4])
    point = [0.0, 0.0]
    times = np.linspace(0.0, 1.0, 11)
    path = np.column_stack([0.05 * times, np.zeros_like(times)])
    figures = [
        plot_support_region(region, point, static_com_region=region, cop=point, xcom=point),
        plot_ground_trajectories(times, path, path, [region], phase_changes=[(0.5, "lift off")]),
    ]
    for figure in figures:
        renderer = FigureCanvasAgg(figure).get_renderer()
        figure.draw(renderer)
        axes = figure.axes[0]
        legend = axes.get_legend().get_window_extent(renderer)
        assert not legend.overlaps(axes.get_window_extent(renderer))
        whole = axes.get_tightbbox(renderer)
        assert whole.x0 >= 0.0 and whole.y0 >= 0.0
        assert whole.x1 <= figure.bbox.width and whole.y1 <= figure.bbox.height
