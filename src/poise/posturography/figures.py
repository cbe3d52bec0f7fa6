"""Figures of a sway analysis: stabilogram, statokinesigram with the 95 % ellipse, PSD.

Figures are built on :class:`matplotlib.figure.Figure` directly (no pyplot, no
global state, no display needed) and rendered to PNG bytes, at the pixel density
of the other reports' figures (100 dots per inch) and in millimetres. Legends
stand outside the axes, so that they hide none of the data.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Final

from matplotlib.figure import Figure

from poise.posturography.sway import SwayAnalysis

__all__ = [
    "FIGURE_NAMES",
    "build_power_spectrum_figure",
    "build_stabilogram_figure",
    "build_statokinesigram_figure",
    "render_png",
    "render_sway_figures",
]

FIGURE_NAMES: Final[tuple[str, ...]] = ("stabilogram", "statokinesigram", "power_spectrum")
MILLIMETRES_PER_METRE: Final[float] = 1e3  # figures show millimetres, the field's habit
FIGURE_DPI: Final[int] = 100  # [dots per inch], as poise.report's figures
GRID_ALPHA: Final[float] = 0.3  # [-] opacity of the grid lines, as poise.report's figures


def build_stabilogram_figure(analysis: SwayAnalysis) -> Figure:
    """Return AP and ML (mean removed) [mm] against time [s], one panel each."""
    figure = Figure(figsize=(11.0, 5.0))  # 1100 × 500 pixels: spans a report's row
    axes_ap, axes_ml = figure.subplots(2, 1, sharex=True)
    points = analysis.points * MILLIMETRES_PER_METRE
    axes_ap.plot(analysis.time, points[:, 0], linewidth=0.8)
    axes_ap.set_ylabel("AP [mm]")
    axes_ml.plot(analysis.time, points[:, 1], linewidth=0.8, color="tab:orange")
    axes_ml.set_ylabel("ML [mm]")
    axes_ml.set_xlabel("time [s]")
    for axes in (axes_ap, axes_ml):
        axes.grid(True, alpha=GRID_ALPHA)
    axes_ap.set_title("Stabilogram (centre of pressure, mean removed)")
    figure.tight_layout()
    return figure


def build_statokinesigram_figure(analysis: SwayAnalysis) -> Figure:
    """Return the CoP path in the ML–AP plane [mm] with its 95 % prediction ellipse.

    The legend stands under the axes: inside them it would hide part of the path.
    """
    figure = Figure(figsize=(5.6, 6.2), layout="constrained")  # 560 × 620 pixels
    axes = figure.subplots()
    points = analysis.points * MILLIMETRES_PER_METRE
    boundary = analysis.ellipse.boundary(200) * MILLIMETRES_PER_METRE
    axes.plot(points[:, 1], points[:, 0], linewidth=0.6, label="CoP")
    axes.plot(boundary[:, 1], boundary[:, 0], color="tab:red", label="95 % prediction ellipse")
    axes.set_xlabel("ML [mm]")
    axes.set_ylabel("AP [mm]")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(True, alpha=GRID_ALPHA)
    figure.legend(loc="outside lower center", ncols=2, fontsize="small")
    axes.set_title("Statokinesigram")
    return figure


def build_power_spectrum_figure(analysis: SwayAnalysis) -> Figure:
    """Return the Welch PSDs of AP and ML [mm²/Hz] against frequency [Hz], band shaded."""
    figure = Figure(figsize=(5.6, 4.2))  # 560 × 420 pixels: half a report's row
    axes = figure.subplots()
    area = MILLIMETRES_PER_METRE**2
    for axis, label in (("ap", "AP"), ("ml", "ML")):
        spectrum = analysis.spectra[axis]
        positive = spectrum.frequency > 0.0
        axes.loglog(spectrum.frequency[positive], spectrum.density[positive] * area, label=label)
    axes.axvspan(*analysis.band, color="0.9", zorder=0, label="analysis band")
    axes.set_xlabel("frequency [Hz]")
    axes.set_ylabel("PSD [mm²/Hz]")
    axes.grid(True, which="both", alpha=GRID_ALPHA)
    axes.legend(fontsize="small")
    axes.set_title("Power spectral density (Welch)")
    figure.tight_layout()
    return figure


def render_png(figure: Figure) -> bytes:
    """Return ``figure`` as PNG bytes."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=FIGURE_DPI)
    return buffer.getvalue()


def render_sway_figures(analysis: SwayAnalysis, directory: Path | None = None) -> dict[str, bytes]:
    """Return the three figures as PNG bytes keyed by :data:`FIGURE_NAMES`; write them if asked.

    With ``directory``, each is also written as ``<name>.png`` there.
    """
    builders = (build_stabilogram_figure, build_statokinesigram_figure, build_power_spectrum_figure)
    images = {
        name: render_png(build(analysis))
        for name, build in zip(FIGURE_NAMES, builders, strict=True)
    }
    if directory is not None:
        directory.mkdir(parents=True, exist_ok=True)
        for name, image in images.items():
            (directory / f"{name}.png").write_bytes(image)
    return images
