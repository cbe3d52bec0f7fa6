r"""The force set and the moment set at the CoM in 3-D, the kind of Fig. 3.10.

A bounded wrench set given by its vertices :math:`w_i = (f_i, \tau_i)` (a
truncated contact wrench cone, eq. 3.29, moments at the CoM, world axes) is
drawn as two convex hulls: the **force set** :math:`\operatorname{conv}(f_i)`
[N] and the **moment set** :math:`\operatorname{conv}(\tau_i)` [N·m] (the
projections of the 6-D set, since the projection of a hull is the hull of the
projections). The equilibrium wrench :math:`w_0` is a point in each, and the
residual ball of radius :math:`r` [N] (in the wrench metric with length scale
:math:`L` = 1 m, :mod:`poise.balance.residual_radius`) projects onto a ball of
radius :math:`r` [N] around :math:`f_0` and :math:`r L` [N·m] around
:math:`\tau_0`. Both parts are drawn at one scale on their three axes, so that
the balls are round and the sets keep their shape.
"""

from __future__ import annotations

from typing import Any, Final

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from scipy.spatial import ConvexHull, QhullError

from poise.errors import GeometryError
from poise.report._arrays import as_matrix, as_vector
from poise.report.canvas import create_figure
from poise.report.palette import COLORS

__all__ = ["TICKS_PER_AXIS", "plot_force_and_moment_sets"]

_SPHERE_SAMPLES = 16  # meridians and parallels of the drawn residual ball
TICKS_PER_AXIS: Final[int] = 4  # at most this many tick intervals on an axis of a 3-D set


def _draw_set(
    axes: Any, points: np.ndarray, centre: np.ndarray, radius: float | None, name: str, unit: str
) -> None:
    try:
        hull = ConvexHull(points)
    except QhullError as error:
        raise GeometryError(
            f"the {name} set must be a full-dimensional polytope in 3-D to be drawn; its "
            f"{points.shape[0]} vertices are flat or too few ({str(error).splitlines()[0]})"
        ) from None
    faces = Poly3DCollection(
        [points[simplex] for simplex in hull.simplices],
        facecolor=COLORS["wrench_set"],
        edgecolor=COLORS["wrench_set"],
        alpha=0.15,
        linewidth=0.3,
    )
    faces.set_gid(f"{name}_faces")
    axes.add_collection3d(faces)
    vertices = points[np.sort(hull.vertices)]
    (line,) = axes.plot(
        vertices[:, 0],
        vertices[:, 1],
        vertices[:, 2],
        linestyle="none",
        marker=".",
        color=COLORS["wrench_set"],
        label=f"{name} set vertices",
    )
    line.set_gid(f"{name}_vertices")
    (marker,) = axes.plot(
        [centre[0]],
        [centre[1]],
        [centre[2]],
        linestyle="none",
        marker="x",
        markersize=9,
        color=COLORS["equilibrium"],
        label="equilibrium",
    )
    marker.set_gid(f"{name}_equilibrium")
    if radius is not None and radius > 0.0:
        u, v = np.meshgrid(
            np.linspace(0.0, 2.0 * np.pi, _SPHERE_SAMPLES),
            np.linspace(0.0, np.pi, _SPHERE_SAMPLES // 2 + 1),
        )
        surface = axes.plot_wireframe(
            centre[0] + radius * np.cos(u) * np.sin(v),
            centre[1] + radius * np.sin(u) * np.sin(v),
            centre[2] + radius * np.cos(v),
            color=COLORS["residual_ball"],
            linewidth=0.6,
            label=f"residual ball, r = {radius:.3g} {unit}",
        )
        surface.set_gid(f"{name}_residual_ball")
    # One scale on the three axes (a cube around the set), so that the ball is
    # drawn round and the set keeps its shape; few ticks, so that they stay legible.
    everything = np.vstack([points, centre])
    low, high = everything.min(axis=0), everything.max(axis=0)
    middle, half = 0.5 * (low + high), 0.5 * float(np.max(high - low))
    axes.set_xlim(middle[0] - half, middle[0] + half)
    axes.set_ylim(middle[1] - half, middle[1] + half)
    axes.set_zlim(middle[2] - half, middle[2] + half)
    axes.set_box_aspect((1.0, 1.0, 1.0))
    for axis in (axes.xaxis, axes.yaxis, axes.zaxis):
        axis.set_major_locator(MaxNLocator(TICKS_PER_AXIS))
    axes.set_xlabel(f"x [{unit}]")
    axes.set_ylabel(f"y [{unit}]")
    axes.set_zlabel(f"z [{unit}]")
    axes.set_title(f"{name} set at the CoM")
    axes.legend(loc="upper left", fontsize="x-small")


def plot_force_and_moment_sets(
    wrench_vertices: Any,
    equilibrium_wrench: Any,
    *,
    residual_radius: float | None = None,
    size: tuple[int, int] = (1200, 600),
) -> Figure:
    r"""Draw the force set (left) and the moment set (right) of a bounded wrench set.

    Args:
        wrench_vertices: vertices (k, 6) ``(f, τ)`` [N, N·m] at the CoM, world axes.
        equilibrium_wrench: :math:`w_0` (6,) [N, N·m], at the same point.
        residual_radius: :math:`r \ge 0` of the residual ball, or None.
        size: (width, height) [pixel].

    Artists carry gids ``force_vertices``, ``moment_vertices`` (the hull vertices),
    ``force_equilibrium``, ``moment_equilibrium``, ``force_residual_ball``,
    ``moment_residual_ball`` and the hull faces ``force_faces``, ``moment_faces``.
    """
    vertices = as_matrix("wrench_vertices", wrench_vertices, 6, minimum_rows=4)
    centre = as_vector("equilibrium_wrench", equilibrium_wrench, 6)
    if residual_radius is not None and not (np.isfinite(residual_radius) and residual_radius >= 0):
        raise GeometryError(f"residual_radius must be >= 0 or None, got {residual_radius!r}")
    figure = create_figure(size)
    force_axes = figure.add_subplot(1, 2, 1, projection="3d")
    _draw_set(force_axes, vertices[:, :3], centre[:3], residual_radius, "force", "N")
    moment_axes = figure.add_subplot(1, 2, 2, projection="3d")
    _draw_set(moment_axes, vertices[:, 3:], centre[3:], residual_radius, "moment", "N·m")
    return figure
