"""Support polygon of nearly coplanar contacts: both sides of COPLANARITY_TOLERANCE."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from poise import Contact, Stance
from poise.balance.support import compute_support_margin
from poise.contact.stance import COPLANARITY_TOLERANCE
from poise.errors import ContactError

MU = 0.7  # [-]


def _saddle(height: float) -> Stance:
    """Four point contacts at the corners of a 0.4 m square, alternately ±height [m] off z = 0.

    By symmetry the least-squares plane is z = 0 and every point is ``height`` off it.
    """
    corners = [(0.2, 0.2, 1.0), (-0.2, 0.2, -1.0), (-0.2, -0.2, 1.0), (0.2, -0.2, -1.0)]
    return Stance([Contact.point((x, y, sign * height), (0, 0, 1), MU) for x, y, sign in corners])


def _feet_with_a_tilted_sole(drop: float) -> Stance:
    """Two 0.22 m × 0.1 m soles; the right one rolled so its outer edge is ``drop`` [m] lower."""
    half_width = 0.05  # [m]
    angle = np.arcsin(drop / (2.0 * half_width))
    rolled = (0.0, -np.sin(angle), np.cos(angle))
    return Stance(
        [
            Contact.rectangle((0.0, 0.1, 0.0), (0, 0, 1), 0.11, half_width, MU),
            Contact.rectangle((0.05, -0.1, 0.0), rolled, 0.11, half_width, MU, tangent=(1, 0, 0)),
        ]
    )


def test_the_saddle_is_coplanar_just_below_the_tolerance_and_refused_just_above() -> None:
    """Points 0.999 mm off their plane give the square; 1.001 mm off raise, naming the height."""
    below = _saddle(0.999 * COPLANARITY_TOLERANCE)
    polygon = below.support_polygon()
    assert below.is_coplanar()
    assert polygon.height == pytest.approx(0.999 * COPLANARITY_TOLERANCE, rel=1e-9)
    assert np.allclose(polygon.plane_normal, [0.0, 0.0, 1.0], atol=1e-12, rtol=0.0)
    assert polygon.vertices.tolist() == [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]
    above = _saddle(1.001 * COPLANARITY_TOLERANCE)
    assert not above.is_coplanar()
    with pytest.raises(ContactError, match=r"up to 0\.001 m off their best-fit plane"):
        above.support_polygon()


def test_a_sole_tilted_by_58_micrometres_keeps_its_support_polygon() -> None:
    """A sole rolled by 58 µm: the polygon is the hull of the 8 corners' (x, y), as Qhull finds."""
    stance = _feet_with_a_tilted_sole(58e-6)
    polygon = stance.support_polygon()
    points = stance.compute_contact_points()
    assert 1e-6 < polygon.height <= 58e-6
    ground = points[:, :2]
    qhull = ground[ConvexHull(ground).vertices]
    start = min(range(qhull.shape[0]), key=lambda i: (qhull[i, 1], qhull[i, 0]))
    assert np.allclose(polygon.vertices, np.roll(qhull, -start, axis=0), atol=1e-12, rtol=0.0)
    com = np.array([0.03, 0.0, 0.9])  # [m]
    facets = ConvexHull(ground).equations  # n·x + offset ≤ 0 inside, unit n
    expected = float(np.min(-(facets[:, :2] @ com[:2] + facets[:, 2])))
    assert compute_support_margin(stance, com) == pytest.approx(expected, abs=1e-12)
    with pytest.raises(ContactError, match="coplanar contacts"):
        stance.support_polygon(tolerance=1e-6)  # the former tolerance refused it


def test_a_step_of_a_centimetre_is_not_coplanar() -> None:
    """One foot 1 cm higher than the other: refused, with the advice to use the wrench cone."""
    stance = Stance(
        [
            Contact.rectangle((0.0, 0.1, 0.0), (0, 0, 1), 0.11, 0.05, MU),
            Contact.rectangle((0.05, -0.1, 0.01), (0, 0, 1), 0.11, 0.05, MU),
        ]
    )
    with pytest.raises(ContactError, match="use contact_wrench_cone"):
        stance.support_polygon()


def test_a_ramp_gives_the_hull_of_the_ground_projections_and_its_normal() -> None:
    """Contacts on a 10° ramp: plane normal (−sin, 0, cos), polygon their (x, y) hull."""
    slope = np.radians(10.0)
    normal = np.array([-np.sin(slope), 0.0, np.cos(slope)])
    stance = Stance(
        [
            Contact.point((x, y, x * np.tan(slope)), normal, MU)
            for x, y in [(0.0, 0.0), (0.3, 0.0), (0.3, 0.2), (0.0, 0.2), (0.15, 0.1)]
        ]
    )
    polygon = stance.support_polygon()
    assert np.allclose(polygon.plane_normal, normal, atol=1e-12, rtol=0.0)
    assert polygon.height <= 1e-15
    assert np.allclose(
        polygon.vertices, [[0.0, 0.0], [0.3, 0.0], [0.3, 0.2], [0.0, 0.2]], rtol=0.0, atol=1e-12
    )


def test_a_line_contact_with_a_point_just_above_it_is_a_segment_not_a_vertical_plane() -> None:
    """Points within the tolerance of a line lie in its most horizontal plane: a segment."""
    stance = Stance(
        [
            Contact.line((0.0, 0.0, 0.0), (0.4, 0.0, 0.0), (0, 0, 1), MU),
            Contact.point((0.2, 0.0, 0.5e-3), (0, 0, 1), MU),  # 0.5 mm above the line's middle
        ]
    )
    polygon = stance.support_polygon()
    assert np.allclose(polygon.plane_normal, [0.0, 0.0, 1.0], rtol=0.0, atol=1e-12)
    assert polygon.height == pytest.approx(
        0.5e-3 * 2.0 / 3.0, rel=1e-12
    )  # off the centroid's height
    assert polygon.vertices.tolist() == [[0.0, 0.0], [0.4, 0.0]]


def test_support_polygon_tolerance_must_be_a_non_negative_length() -> None:
    """A negative or nan tolerance raises ContactError naming the argument."""
    stance = _saddle(0.0)
    for bad in (-1e-3, float("nan")):
        with pytest.raises(ContactError, match="tolerance must be a finite number"):
            stance.support_polygon(tolerance=bad)
