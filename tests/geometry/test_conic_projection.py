"""Projection of a second-order-cone representable set by SOCP ray shooting."""

from __future__ import annotations

import math

import clarabel
import numpy as np
import pytest

from poise.errors import GeometryError
from poise.geometry.conic_projection import ConicProjectionResult, project_conic_set
from poise.geometry.polygon import area

RADIUS = 0.7  # [unit of y]
SOLVER_TOLERANCE = 1e-7  # [unit of y] distance of a shot point to the true boundary


def _disc(tolerance: float, radius: float = RADIUS) -> ConicProjectionResult:
    # x in R^2 with (radius, x1, x2) in the second-order cone: s = b - A x
    return project_conic_set(
        np.eye(2),
        np.array([1.0, -2.0]),
        A_eq=np.zeros((0, 2)),
        b_eq=np.zeros(0),
        A_cone=np.array([[0.0, 0.0], [-1.0, 0.0], [0.0, -1.0]]),
        b_cone=np.array([radius, 0.0, 0.0]),
        cones=[clarabel.SecondOrderConeT(3)],
        area_tolerance=tolerance,
    )


@pytest.mark.parametrize("tolerance", [1e-3, 1e-5])
def test_a_disc_is_bracketed_to_the_area_tolerance(tolerance: float) -> None:
    """A disc: shot points on the circle, area(I) ≤ π r² ≤ area(O), gap ≤ the tolerance."""
    result = _disc(tolerance)
    assert result.status == "bounded"
    distances = np.linalg.norm(result.inner_polygon - [1.0, -2.0], axis=1)
    assert np.max(np.abs(distances - RADIUS)) <= SOLVER_TOLERANCE
    inner, outer = area(result.inner_polygon), area(result.outer_polygon)
    assert inner <= math.pi * RADIUS**2 <= outer
    assert result.area_gap == pytest.approx((outer - inner) / inner, rel=1e-12)
    assert result.area_gap <= tolerance
    # a disc needs about π / √tolerance shots, no more than twice that
    assert result.shots <= 2.0 * math.pi / math.sqrt(tolerance)


def test_empty_and_unbounded_sets_are_answers() -> None:
    """A negative radius gives an empty set; a free variable an unbounded projection."""
    assert _disc(1e-3, radius=-1.0).status == "empty"
    free = project_conic_set(
        np.eye(2),
        A_eq=np.zeros((0, 2)),
        b_eq=np.zeros(0),
        A_cone=np.array([[0.0, -1.0]]),
        b_cone=np.zeros(1),
        cones=[clarabel.NonnegativeConeT(1)],
    )
    assert free.status == "unbounded" and free.unbounded_direction is not None


def test_a_zero_area_tolerance_is_refused() -> None:
    """A curved boundary is never closed: area_tolerance 0 raises a named error."""
    with pytest.raises(GeometryError, match="area_tolerance"):
        _disc(0.0)
