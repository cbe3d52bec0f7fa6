"""The sections of a sway analysis's HTML page: the recording, the measures, the figures.

The measures are shown in the units of posturography reports (mm, mm², mm/s,
Hz, degrees), one table per unit with the unit in the value column's heading
and a fixed number of decimals per unit; the analysis itself (and the CLI's
JSON) stays in SI. The figures are embedded as base64 PNG ``data:`` URIs, so the
page is one file that opens offline.

This module sits below :mod:`poise.report`, which holds the reports' style
sheet and page (:func:`poise.report.html.render_page`): it returns the page's
sections, and whoever may import both (the CLI) assembles the page. The
sections use the style sheet's classes ``summary``, ``figures`` and ``wide``.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Final

from poise.posturography.cop import Gap
from poise.posturography.sway import SwayAnalysis, SwayMeasure

__all__ = [
    "DISPLAY_UNITS",
    "GAP_DECIMALS",
    "WIDE_FIGURES",
    "DisplayUnit",
    "build_sway_report_sections",
    "describe_plates",
    "format_display_value",
    "format_measure_value",
    "write_sway_report",
]


@dataclass(frozen=True)
class DisplayUnit:
    """How the page shows the measures of one SI unit.

    Attributes:
        unit: the unit shown (in the value column's heading).
        factor: multiplies the SI value into ``unit``.
        decimals: decimal places of every value in that unit.
        title: heading of the unit's table.
    """

    unit: str
    factor: float
    decimals: int
    title: str


DISPLAY_UNITS: Final[Mapping[str, DisplayUnit]] = MappingProxyType(
    {
        # SI unit of the measure: what the page shows (10 µm, 0.01 mm², 0.01 Hz, 0.1°)
        "m": DisplayUnit("mm", 1e3, 2, "Distances and path lengths"),
        "m/s": DisplayUnit("mm/s", 1e3, 2, "Velocities"),
        "m²": DisplayUnit("mm²", 1e6, 2, "Areas and spectral powers"),
        "m²/s": DisplayUnit("mm²/s", 1e6, 2, "Area swept per second"),
        "rad": DisplayUnit("°", 180.0 / math.pi, 1, "Angles"),
        "Hz": DisplayUnit("Hz", 1.0, 2, "Frequencies"),
        "1": DisplayUnit("1", 1.0, 3, "Dimensionless measures"),
    }
)
"""The page's unit, factor and decimals for each SI unit of :class:`SwayMeasure`."""

GAP_DECIMALS: Final[int] = 3  # [decimal places] of the gaps' times in s (1 ms)
SIGNIFICANT_DIGITS: Final[int] = 6  # [-] of a value whose unit has no entry in DISPLAY_UNITS
WIDE_FIGURES: Final[frozenset[str]] = frozenset({"stabilogram"})  # time series span the row

_CAPTIONS = {
    "stabilogram": "Stabilogram: AP and ML centre of pressure over time",
    "statokinesigram": "Statokinesigram with the 95 % prediction ellipse",
    "power_spectrum": "Power spectral density of AP and ML (Welch)",
}


def format_measure_value(value: float) -> str:
    """Return ``value`` with 6 significant digits, or ``"undefined"`` for nan."""
    return "undefined" if math.isnan(value) else f"{value:.{SIGNIFICANT_DIGITS}g}"


def format_display_value(measure: SwayMeasure) -> tuple[str, str]:
    """Return ``(value, unit)`` of ``measure`` as the page shows them (:data:`DISPLAY_UNITS`).

    A unit without an entry is shown as is, with 6 significant digits; nan is
    ``"undefined"``.
    """
    shown = DISPLAY_UNITS.get(measure.unit)
    if shown is None:
        return format_measure_value(measure.value), measure.unit
    if math.isnan(measure.value):
        return "undefined", shown.unit
    return f"{shown.factor * measure.value:.{shown.decimals}f}", shown.unit


def describe_plates(count: int, selected: int | None = None) -> str:
    """Return the plates analysed, by number from 1: ``"1 of 1"``, ``"2 of 3"``, ``"1–3 combined"``.

    Args:
        count: plates in the file.
        selected: the plate chosen (from 1), or None for all of them combined.
    """
    if selected is not None:
        return f"{selected} of {count}"
    if count == 1:
        return "1 of 1"
    return f"1–{count} combined"


def _measures_tables(analysis: SwayAnalysis) -> str:
    groups: dict[str, list[str]] = {}
    for measure in analysis.measures:
        value, unit = format_display_value(measure)
        groups.setdefault(unit, []).append(
            f"<tr><td><code>{html.escape(measure.name)}</code></td>"
            f"<td>{html.escape(value)}</td>"
            f"<td>{html.escape(measure.description)}</td></tr>"
        )
    titles = {shown.unit: shown.title for shown in DISPLAY_UNITS.values()}
    tables = []
    for unit, rows in groups.items():
        heading = "value" if unit == "1" else f"value [{unit}]"
        tables.append(
            f"<h3>{html.escape(titles.get(unit, unit))}</h3>"
            f'<table class="measures"><thead><tr><th>measure</th><th>{html.escape(heading)}'
            f"</th><th>definition</th></tr></thead><tbody>{''.join(rows)}</tbody></table>"
        )
    return "\n".join(tables)


def _figure(name: str, image: bytes) -> str:
    caption = html.escape(_CAPTIONS.get(name, name.replace("_", " ")))
    opening = '<figure class="wide">' if name in WIDE_FIGURES else "<figure>"
    encoded = base64.b64encode(image).decode("ascii")
    return (
        f'{opening}<img alt="{caption}" src="data:image/png;base64,{encoded}">'
        f"<figcaption>{caption}</figcaption></figure>"
    )


def build_sway_report_sections(
    analysis: SwayAnalysis,
    images: Mapping[str, bytes],
    *,
    title: str,
    details: Sequence[tuple[str, str]] = (),
    gaps: Sequence[Gap] = (),
) -> list[str]:
    """Return the page's sections, HTML fragments in order, for a page helper to wrap.

    Args:
        analysis: the measures.
        images: PNG bytes keyed by figure name.
        title: what was analysed (e.g. the file name), shown in the heading.
        details: ``(label, text)`` rows of the recording table (plates, window…).
        gaps: intervals where the CoP was undefined in the recording.
    """
    samples = analysis.time.size
    duration = float(analysis.time[-1] - analysis.time[0]) * samples / (samples - 1)  # N steps
    summary = (
        f"{duration:.2f} s of centre of pressure ({samples} samples), mean "
        "removed; measures of Prieto et al. (1996) in mm, mm², mm/s and Hz."
    )
    gap_text = (
        ", ".join(f"[{gap.start:.{GAP_DECIMALS}f}, {gap.end:.{GAP_DECIMALS}f}] s" for gap in gaps)
        if gaps
        else "none"
    )
    detail_rows = "".join(
        f"<tr><th>{html.escape(label)}</th><td>{html.escape(text)}</td></tr>"
        for label, text in [*details, ("undefined CoP (gaps)", gap_text)]
    )
    sections = [
        f"<h1>Sway analysis: {html.escape(title)}</h1>",
        f'<p class="summary">{html.escape(summary)}</p>',
        f'<section><h2 id="recording">Recording</h2><table id="recording-details">'
        f"<tbody>{detail_rows}</tbody></table></section>",
        f'<section><h2 id="measures">Measures</h2>{_measures_tables(analysis)}</section>',
    ]
    if images:
        figures = "".join(_figure(name, image) for name, image in images.items())
        sections.append(
            f'<section><h2 id="figures">Figures</h2><div class="figures">{figures}</div></section>'
        )
    return sections


def write_sway_report(path: Path, page: str) -> Path:
    """Write ``page`` to ``path`` (UTF-8) and return the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(page, encoding="utf-8")
    return path
