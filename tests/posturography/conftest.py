"""Fixtures shared by the posturography tests."""

from __future__ import annotations

import pytest

from poise.posturography import EXAMPLE_RECORDING, SwayAnalysis, compute_cop, compute_sway_analysis
from poise.posturography.text_export import read_text_export


@pytest.fixture(scope="module")
def example_analysis() -> SwayAnalysis:
    """The sway analysis of the shipped quiet-standing example recording."""
    return compute_sway_analysis(compute_cop(read_text_export(EXAMPLE_RECORDING)))
