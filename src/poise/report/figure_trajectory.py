"""CoM and ZMP ground trajectories over the footprints, the kind of Fig. 3.7.

World x–y [m]. Phase changes (a contact made or broken, a task switched) are
marked on the CoM trajectory at the position it has at that time (linear
interpolation between samples) and labelled, once per time. The CoM path is
drawn over the wider ZMP path, so that both show where they coincide.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any, Final

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from poise.errors import DataError
from poise.report._arrays import as_matrix, as_path, as_times
from poise.report.canvas import DEFAULT_SIZE, create_figure, finish_ground_axes
from poise.report.palette import COLORS

__all__ = [
    "COM_LINE_WIDTH",
    "PATH_LAYERS",
    "ZMP_LINE_WIDTH",
    "compute_phase_labels",
    "compute_position_at",
    "plot_ground_trajectories",
]

COM_LINE_WIDTH: Final[float] = 1.5  # [pt] drawn over the ZMP path
ZMP_LINE_WIDTH: Final[float] = 4.0  # [pt] wider, so that it borders a CoM path on top of it
PATH_LAYERS: Final[Mapping[str, float]] = MappingProxyType(
    {"zmp": 2.0, "com": 2.1, "phase_changes": 2.2}
)
"""Matplotlib zorder of each path: the CoM over the ZMP, the phase changes over both."""


def compute_position_at(times: Any, positions: Any, time: float) -> np.ndarray:
    """Return the position (2,) at ``time`` [s], interpolated linearly in ``positions`` (n, 2)."""
    samples = as_times(times)
    points = as_matrix("positions", positions, 2)
    if points.shape[0] != samples.shape[0]:
        raise DataError(
            f"positions must have one row per time, got {points.shape[0]} rows for "
            f"{samples.shape[0]} times"
        )
    return np.array([np.interp(time, samples, points[:, axis]) for axis in range(2)])


def compute_phase_labels(
    phase_changes: Sequence[tuple[float, str]], marks: np.ndarray
) -> list[tuple[str, np.ndarray]]:
    """Return one (text, position (2,)) per distinct printed time of ``phase_changes``.

    Changes at the same time (both feet lifting off at once) share one label,
    ``"lift off ×2 (0.56 s)"``, instead of texts printed over each other.
    """
    groups: dict[str, tuple[dict[str, int], np.ndarray]] = {}
    for (time, label), mark in zip(phase_changes, marks, strict=True):
        counts, _ = groups.setdefault(f"{time:.2f}", ({}, mark))
        counts[label] = counts.get(label, 0) + 1
    return [
        (
            ", ".join(
                f"{label} ×{count}" if count > 1 else label for label, count in counts.items()
            )
            + f" ({stamp} s)",
            mark,
        )
        for stamp, (counts, mark) in groups.items()
    ]


def plot_ground_trajectories(
    times: Any,
    com: Any,
    zmp: Any,
    footprints: Sequence[Any],
    *,
    phase_changes: Sequence[tuple[float, str]] = (),
    title: str = "CoM and ZMP over the footprints",
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Figure:
    """Draw the CoM and ZMP ground paths (n, 2) [m] over the footprint polygons (k, 2).

    Args:
        times: sample times (n,) [s], non-decreasing.
        com: CoM ground projection at each time (n, 2) [m].
        zmp: ZMP at each time (n, 2) [m]; a NaN row (no ZMP) leaves a gap.
        footprints: polygons (k, 2) [m] of the contact surfaces on the ground.
        phase_changes: (time [s], label) of each phase change, marked on the CoM path.
        title: the figure's title.
        size: (width, height) [pixel].

    Artists carry gids ``com_path``, ``zmp_path``, ``footprint:<i>`` and
    ``phase_changes`` (one marker per phase change, in the given order).
    """
    samples = as_times(times)
    count = samples.shape[0]
    paths = {"com": as_path("com", com, count, 2), "zmp": as_path("zmp", zmp, count, 2)}
    polygons = [as_matrix(f"footprints[{i}]", item, 2) for i, item in enumerate(footprints)]
    figure = create_figure(size)
    axes = figure.add_subplot()
    for index, polygon in enumerate(polygons):
        patch = Polygon(
            polygon,
            closed=True,
            facecolor=COLORS["footprint"],
            edgecolor="#555555",
            alpha=0.3,
            label="footprints" if index == 0 else None,
        )
        patch.set_gid(f"footprint:{index}")
        axes.add_patch(patch)
    # The CoM path is drawn over the ZMP path, thinner, so that where the two
    # coincide (a body at rest) both stay visible: green inside a purple border.
    for name, label, width, marker_size in (
        ("com", "CoM projection", COM_LINE_WIDTH, 6.0),
        ("zmp", "ZMP", ZMP_LINE_WIDTH, 9.0),
    ):
        (line,) = axes.plot(
            paths[name][:, 0],
            paths[name][:, 1],
            color=COLORS[name],
            linewidth=width,
            marker="o",
            markersize=marker_size,
            markevery=[0],  # the start, so a path that stays put is still seen
            label=f"{label} (o: start)",
            zorder=PATH_LAYERS[name],
        )
        line.set_gid(f"{name}_path")
    if phase_changes:
        known = ~np.isnan(paths["com"]).any(axis=1)
        marks = np.array(
            [compute_position_at(samples[known], paths["com"][known], t) for t, _ in phase_changes]
        )
        (line,) = axes.plot(
            marks[:, 0],
            marks[:, 1],
            linestyle="none",
            marker="o",
            markerfacecolor="white",
            markeredgecolor="black",
            label="phase changes",
            zorder=PATH_LAYERS["phase_changes"],
        )
        line.set_gid("phase_changes")
        for text, mark in compute_phase_labels(phase_changes, marks):
            axes.annotate(
                text,
                (float(mark[0]), float(mark[1])),
                textcoords="offset points",
                xytext=(6, 6),
                fontsize="x-small",
            )
    everything = np.vstack([*paths.values(), *polygons])
    everything = everything[~np.isnan(everything).any(axis=1)]
    finish_ground_axes(axes, everything, title)
    return figure
