"""The sway figures: legends off the data, sizes that fit the report's figure grid."""

from __future__ import annotations

import io

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from poise.posturography import SwayAnalysis
from poise.posturography.figures import (
    FIGURE_NAMES,
    MILLIMETRES_PER_METRE,
    build_statokinesigram_figure,
    render_sway_figures,
)


def test_statokinesigram_legend_hides_no_point_of_the_path(
    example_analysis: SwayAnalysis,
) -> None:
    """No CoP sample nor ellipse point, in pixels, falls inside the legend's box."""
    figure = build_statokinesigram_figure(example_analysis)
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    renderer = canvas.get_renderer()
    (axes,) = figure.axes
    legends = [*figure.legends, *([axes.get_legend()] if axes.get_legend() else [])]
    assert len(legends) == 1
    box = legends[0].get_window_extent(renderer)
    path = example_analysis.points * MILLIMETRES_PER_METRE  # [AP, ML] mm
    ellipse = example_analysis.ellipse.boundary(200) * MILLIMETRES_PER_METRE
    for points in (path, ellipse):
        pixels = axes.transData.transform(points[:, ::-1])  # drawn as (ML, AP)
        inside = (
            (box.x0 <= pixels[:, 0])
            & (pixels[:, 0] <= box.x1)
            & (box.y0 <= pixels[:, 1])
            & (pixels[:, 1] <= box.y1)
        )
        assert not np.any(inside), f"{inside.sum()} points under the legend"
    # and the legend is in the picture, not cut off
    assert figure.bbox.x0 <= box.x0 and box.x1 <= figure.bbox.x1
    assert figure.bbox.y0 <= box.y0 and box.y1 <= figure.bbox.y1


def test_figures_fit_the_report_grid(example_analysis: SwayAnalysis) -> None:
    """The stabilogram spans a report's row (1100 px); the two others fit half of it (560 px)."""
    images = render_sway_figures(example_analysis)
    assert tuple(images) == FIGURE_NAMES
    sizes = {name: Image.open(io.BytesIO(image)).size for name, image in images.items()}
    assert sizes == {
        "stabilogram": (1100, 500),
        "statokinesigram": (560, 620),
        "power_spectrum": (560, 420),
    }
