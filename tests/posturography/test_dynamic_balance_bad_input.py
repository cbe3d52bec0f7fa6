"""Bad motions given to the dynamic-balance measures: named errors, never a NaN centre of mass."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from poise.errors import ModelError, ShapeError
from poise.model import build_mannequin
from poise.posturography import compute_com_trajectory, compute_margin_of_stability_trajectory

MANNEQUIN = build_mannequin(1.75, 75.0, "male")
STANDING = np.array(MANNEQUIN.posture("standing"))
SQUARE = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])  # [m]


@settings(max_examples=20)
@given(row=st.integers(0, 4), column=st.integers(0, STANDING.size - 1))
def test_a_non_finite_configuration_names_its_row(row: int, column: int) -> None:
    """A NaN anywhere in the motion raises ShapeError with its row, not a NaN CoM."""
    motion = np.tile(STANDING, (5, 1))
    motion[row, column] = math.nan
    with pytest.raises(ShapeError, match=f"row {row} holds NaN or inf"):
        compute_com_trajectory(MANNEQUIN, motion)


@pytest.mark.parametrize("scale", [0.0, 0.5, 2.0])
def test_a_row_with_a_quaternion_that_is_not_unit_is_refused(scale: float) -> None:
    """A root quaternion of norm ≠ 1 in row 3 is a ModelError naming the row and its norm."""
    motion = np.tile(STANDING, (5, 1))
    motion[3, 3:7] *= scale
    with pytest.raises(ModelError, match=rf"configurations\[3\] .* has norm {scale:g}"):
        compute_com_trajectory(MANNEQUIN, motion)


def test_a_non_finite_com_sample_is_named() -> None:
    """A NaN CoM sample in the margin-of-stability trajectory names com and its row."""
    com = np.tile([0.0, 0.0, 0.9], (5, 1))
    com[2, 1] = math.nan
    with pytest.raises(ShapeError, match=r"com must be finite, got .* at row 2"):
        compute_margin_of_stability_trajectory(np.arange(5) * 0.01, com, SQUARE, 0.9)
