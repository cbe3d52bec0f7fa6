"""The sway page's sections: measures in mm, mm², mm/s, Hz and degrees, the units in headings."""

from __future__ import annotations

import math
import re

from poise.posturography import SwayAnalysis
from poise.posturography.sway import SwayMeasure
from poise.posturography.sway_report import (
    DISPLAY_UNITS,
    build_sway_report_sections,
    describe_plates,
    format_display_value,
)


def _tables(page: str) -> dict[str, dict[str, str]]:
    """Return {value column heading: {measure name: value cell}} of the measures tables."""
    found: dict[str, dict[str, str]] = {}
    for table in re.findall(r'<table class="measures">(.*?)</table>', page, flags=re.S):
        heading = re.findall(r"<th>(.*?)</th>", table)[1]
        rows = re.findall(r"<tr><td><code>(\w+)</code></td><td>([^<]*)</td>", table)
        found[heading] = dict(rows)
    return found


def test_every_measure_has_the_unit_of_its_table_heading(example_analysis: SwayAnalysis) -> None:
    """Each measure sits in the table of its display unit, its value converted and rounded."""
    page = "".join(build_sway_report_sections(example_analysis, {}, title="t"))
    tables = _tables(page)
    units = ("mm", "mm/s", "mm²", "mm²/s", "°", "Hz")
    assert sorted(tables) == sorted([*(f"value [{unit}]" for unit in units), "value"])
    shown = {
        name: (heading, value) for heading, rows in tables.items() for name, value in rows.items()
    }
    assert sorted(shown) == sorted(measure.name for measure in example_analysis.measures)
    for measure in example_analysis.measures:
        unit = DISPLAY_UNITS[measure.unit]
        heading, value = shown[measure.name]
        assert heading == ("value" if unit.unit == "1" else f"value [{unit.unit}]")
        assert value == f"{measure.value * unit.factor:.{unit.decimals}f}"
    # the example's RMS AP distance is 4 mm, its ellipse area about 188 mm²
    assert tables["value [mm]"]["rms_distance_ap"] == "4.00"
    assert tables["value [mm²]"]["prediction_ellipse_area"] == "187.73"
    assert tables["value [mm/s]"]["mean_velocity"] == "24.17"


def test_display_values_have_fixed_decimals_per_unit() -> None:
    """Metres become mm to 0.01, radians degrees to 0.1, nan stays undefined."""
    assert format_display_value(SwayMeasure("d", 0.0041077, "m", "")) == ("4.11", "mm")
    assert format_display_value(SwayMeasure("a", 0.000187728, "m²", "")) == ("187.73", "mm²")
    assert format_display_value(SwayMeasure("v", 0.0241663, "m/s", "")) == ("24.17", "mm/s")
    assert format_display_value(SwayMeasure("r", math.pi / 2, "rad", "")) == ("90.0", "°")
    assert format_display_value(SwayMeasure("f", 0.93632, "Hz", "")) == ("0.94", "Hz")
    assert format_display_value(SwayMeasure("q", 1.81697, "1", "")) == ("1.817", "1")
    assert format_display_value(SwayMeasure("n", math.nan, "m", "")) == ("undefined", "mm")
    assert format_display_value(SwayMeasure("x", 1.234567891, "N", "")) == ("1.23457", "N")


def test_plates_are_named_by_number() -> None:
    """The plates row says which plates, by number, out of how many."""
    assert describe_plates(1) == "1 of 1"
    assert describe_plates(3, 2) == "2 of 3"
    assert describe_plates(2) == "1–2 combined"


def test_sections_hold_recording_measures_and_figures(example_analysis: SwayAnalysis) -> None:
    """The title, the recording table with the gaps, the measures and a wide stabilogram."""
    png = b"\x89PNG\r\n\x1a\n"
    sections = build_sway_report_sections(
        example_analysis,
        {"stabilogram": png, "statokinesigram": png},
        title="trial <1>.csv",
        details=[("plates", "1 of 1")],
    )
    page = "\n".join(sections)
    assert sections[0] == "<h1>Sway analysis: trial &lt;1&gt;.csv</h1>"
    assert '<p class="summary">20.00 s of centre of pressure (2000 samples)' in page
    assert "<tr><th>plates</th><td>1 of 1</td></tr>" in page
    assert "<tr><th>undefined CoP (gaps)</th><td>none</td></tr>" in page
    assert '<div class="figures"><figure class="wide"><img alt="Stabilogram' in page
    assert page.count("<figure>") == 1  # the statokinesigram takes half a row
