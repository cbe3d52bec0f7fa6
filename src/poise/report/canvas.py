"""Figures of a fixed size in pixels, and their PNG and SVG files.

Every figure function of :mod:`poise.report` returns a
:class:`matplotlib.figure.Figure` built by :func:`create_figure` (no pyplot, so no
window and no global state) whose size in pixels is exactly ``size`` when saved as
PNG by :func:`save_figure`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, Final

import numpy as np
from matplotlib.figure import Figure

from poise.errors import DataError, ShapeError

__all__ = [
    "DEFAULT_SIZE",
    "DOTS_PER_INCH",
    "FIGURE_FORMATS",
    "GROUND_AXES_LEFT",
    "GROUND_AXES_RIGHT",
    "create_figure",
    "finish_ground_axes",
    "save_figure",
]

DOTS_PER_INCH: Final[int] = 100  # [pixel/inch] of every saved PNG
DEFAULT_SIZE: Final[tuple[int, int]] = (800, 600)  # [pixel] width, height
FIGURE_FORMATS: Final[tuple[str, ...]] = ("png", "svg")
GROUND_AXES_LEFT: Final[float] = 0.12  # [figure width] room for the y ticks and label
GROUND_AXES_RIGHT: Final[float] = 0.62  # [figure width] right edge of ground axes; legend after


def create_figure(size: tuple[int, int] = DEFAULT_SIZE) -> Figure:
    """Return an empty figure of ``size`` = (width, height) [pixel] at :data:`DOTS_PER_INCH`."""
    if (
        len(size) != 2
        or not all(isinstance(value, int) for value in size)
        or min(size) < 50
        or max(size) > 10000
    ):
        raise ShapeError(
            f"size must be (width, height) in whole pixels within [50, 10000], got {size!r}"
        )
    width, height = size
    return Figure(figsize=(width / DOTS_PER_INCH, height / DOTS_PER_INCH), dpi=DOTS_PER_INCH)


def finish_ground_axes(axes: Any, points: np.ndarray, title: str) -> None:
    """Frame ``points`` (k, 2) [m] on equal x–y ground axes; add labels, title, grid, legend.

    The limits are the points' bounding box padded by a tenth of its larger side
    plus 1 cm. The legend stands right of the axes, in the figure's right part
    (:data:`GROUND_AXES_RIGHT`).
    """
    low, high = points.min(axis=0), points.max(axis=0)
    pad = 0.1 * float(np.max(high - low)) + 0.01
    axes.set_xlim(low[0] - pad, high[0] + pad)
    axes.set_ylim(low[1] - pad, high[1] + pad)
    axes.set_aspect("equal", adjustable="box")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    # Beside the axes, not over them: inside, the legend would hide a region's
    # corner or a path. The equal axes keep to the left part, against its right side.
    axes.figure.subplots_adjust(left=GROUND_AXES_LEFT, right=GROUND_AXES_RIGHT)
    axes.set_anchor("E")
    axes.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize="small")


def save_figure(
    figure: Figure, stem: str | Path, formats: Sequence[str] = FIGURE_FORMATS
) -> dict[str, Path]:
    """Write ``figure`` to ``stem.png`` and/or ``stem.svg``; return {format: path}.

    The PNG keeps the figure's exact pixel size (no tight bounding box).
    """
    unknown = [name for name in formats if name not in FIGURE_FORMATS]
    if unknown or not formats:
        raise DataError(f"formats must be a non-empty subset of {FIGURE_FORMATS}, got {formats!r}")
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}
    for name in formats:
        path = stem.with_name(f"{stem.name}.{name}")
        figure.savefig(path, format=name, dpi=DOTS_PER_INCH)
        written[name] = path
    return written
