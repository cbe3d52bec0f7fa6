r"""A planar section of the contact wrench set, the kind of Fig. 3.5(c) and 3.9.

The plane goes through the equilibrium wrench :math:`w_0` (the wrench the
contacts must supply, eq. 3.31) and is spanned by two orthonormal wrench
directions, e.g. :math:`f_x` and :math:`\tau_y`. The section of the set comes
from :func:`poise.report.section.compute_polytope_section`; the residual ball of
radius :math:`r` centred at :math:`w_0` (§3.6, Kirkpatrick 1992) cuts the plane
through its centre in a disc of the same radius :math:`r`. The equilibrium is
robust in this plane when the disc lies inside the polygon.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from poise.errors import GeometryError
from poise.report.canvas import DEFAULT_SIZE, create_figure
from poise.report.palette import COLORS
from poise.report.section import compute_polytope_section

__all__ = ["plot_wrench_section"]


def plot_wrench_section(
    A: Any,
    b: Any,
    equilibrium_wrench: Any,
    first_direction: Any,
    second_direction: Any,
    *,
    extent: float,
    residual_radius: float | None = None,
    axis_labels: Sequence[str] = ("first direction", "second direction"),
    radius_unit: str = "",
    title: str = "Section of the contact wrench set",
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Figure:
    r"""Draw the section of :math:`\{w : A w \le b\}` through ``equilibrium_wrench``.

    Args:
        A, b: H-form of the wrench set, shapes (m, d) and (m,) (b = 0 for a cone).
        equilibrium_wrench: :math:`w_0` (d,), in the units of the set.
        first_direction, second_direction: orthonormal (d,) directions of the plane.
        extent: half side of the drawn square around :math:`w_0` (clips a cone).
        residual_radius: :math:`r \ge 0` of the residual ball, or None.
        axis_labels: labels of the two axes, with their units.
        radius_unit: printed after the radius in the legend, e.g. ``" N (L = 1 m)"``.
        title: the figure's title.
        size: (width, height) [pixel].

    Artists carry gids ``wrench_section`` (polygon, plane coordinates),
    ``equilibrium`` (marker) and ``residual_ball`` (circle).
    """
    section = compute_polytope_section(
        A, b, equilibrium_wrench, first_direction, second_direction, extent
    )
    centre = np.array(
        [
            np.dot(first_direction, equilibrium_wrench),
            np.dot(second_direction, equilibrium_wrench),
        ],
        dtype=float,
    )
    if residual_radius is not None and not (np.isfinite(residual_radius) and residual_radius >= 0):
        raise GeometryError(f"residual_radius must be >= 0 or None, got {residual_radius!r}")
    if len(axis_labels) != 2:
        raise GeometryError(f"axis_labels must name 2 axes, got {len(axis_labels)}")
    figure = create_figure(size)
    axes = figure.add_subplot()
    if section.shape[0] >= 1:
        patch = Polygon(
            section,
            closed=True,
            facecolor=COLORS["wrench_set"],
            edgecolor=COLORS["wrench_set"],
            alpha=0.3,
            linewidth=1.5,
            label="wrench set (section)",
        )
        patch.set_gid("wrench_section")
        axes.add_patch(patch)
    (marker,) = axes.plot(
        [centre[0]],
        [centre[1]],
        linestyle="none",
        marker="x",
        markersize=10,
        markeredgewidth=2,
        color=COLORS["equilibrium"],
        label="equilibrium wrench",
    )
    marker.set_gid("equilibrium")
    if residual_radius is not None:
        disc = Circle(
            (float(centre[0]), float(centre[1])),
            float(residual_radius),
            fill=False,
            edgecolor=COLORS["residual_ball"],
            linewidth=1.5,
            label=f"residual ball, r = {residual_radius:.3g}{radius_unit}",
        )
        disc.set_gid("residual_ball")
        axes.add_patch(disc)
    axes.set_xlim(centre[0] - 1.05 * extent, centre[0] + 1.05 * extent)
    axes.set_ylim(centre[1] - 1.05 * extent, centre[1] + 1.05 * extent)
    axes.set_aspect("equal")
    axes.set_xlabel(axis_labels[0])
    axes.set_ylabel(axis_labels[1])
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best", fontsize="small")
    return figure
