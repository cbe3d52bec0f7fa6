"""Energy stability margin normalised by weight (Messuri & Klein 1985)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from poise.balance.energy import compute_edge_energy_margins, compute_energy_margin
from poise.errors import GeometryError, ShapeError
from poise.geometry.polygon import convex_hull, signed_distance

SQUARE = np.array([[-0.2, -0.1, 0.0], [0.2, -0.1, 0.0], [0.2, 0.1, 0.0], [-0.2, 0.1, 0.0]])


def _brute_force_rise(start: np.ndarray, end: np.ndarray, com: np.ndarray) -> float:
    """Highest CoM height while rotating the body about the edge, minus its height now."""
    axis = (end - start) / np.linalg.norm(end - start)
    angles = np.linspace(-np.pi, np.pi, 200001)
    offset = com - start
    # Rodrigues rotation of the offset about the axis, for every angle at once
    cross = np.cross(axis, offset)
    along = axis * (axis @ offset)
    rotated = np.outer(np.cos(angles), offset - along) + np.outer(np.sin(angles), cross) + along
    return float(start[2] + rotated[:, 2].max() - com[2])


def _refined_rise(start: np.ndarray, end: np.ndarray, com: np.ndarray) -> float:
    """The same highest height, the best of a 2001-angle grid refined by Brent's method."""
    axis = (end - start) / np.linalg.norm(end - start)
    offset = com - start
    along = axis * (axis @ offset)
    cross = np.cross(axis, offset)

    def height(angle: float) -> float:
        return float(np.cos(angle) * (offset - along)[2] + np.sin(angle) * cross[2] + along[2])

    angles = np.linspace(-np.pi, np.pi, 2001)
    best = float(angles[np.argmax([height(angle) for angle in angles])])
    step = angles[1] - angles[0]
    found = minimize_scalar(
        lambda angle: -height(angle),
        bounds=(best - step, best + step),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return float(start[2] + max(-found.fun, height(best)) - com[2])


def _yaw(angle: float) -> np.ndarray:
    return np.array(
        [[np.cos(angle), -np.sin(angle), 0.0], [np.sin(angle), np.cos(angle), 0.0], [0, 0, 1.0]]
    )


@st.composite
def uneven_supports(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """A convex polygon (seen from above) of 3-8 corners at uneven heights, and a CoM above.

    The corners lie on a plane tilted by up to ~30° plus up to 5 cm of unevenness; the
    CoM projection falls inside, near or beyond the edges.
    """
    rng = np.random.default_rng(draw(st.integers(min_value=0, max_value=2**31 - 1)))
    count = draw(st.integers(min_value=3, max_value=8))
    planar = convex_hull(rng.uniform(-0.3, 0.3, size=(count, 2)))
    slope = rng.uniform(-0.6, 0.6, size=2)
    heights = planar @ slope + rng.uniform(-0.05, 0.05, size=planar.shape[0])
    vertices = np.column_stack([planar, heights])
    com_xy = rng.uniform(-0.4, 0.4, size=2)
    com = np.array([*com_xy, float(com_xy @ slope) + draw(st.floats(0.3, 1.5))])
    return vertices, com


def test_a_centred_box_needs_the_closed_form_energy() -> None:
    """For a CoM at height h above the centre, the margin is √(d² + h²) − h over the near edge."""
    com = np.array([0.0, 0.0, 0.9])
    expected = np.hypot(0.1, 0.9) - 0.9
    assert compute_energy_margin(SQUARE, com) == pytest.approx(expected, abs=1e-15)


def test_each_edge_matches_a_brute_force_rotation() -> None:
    """Per-edge rises equal the highest point found by rotating the CoM about each edge."""
    polygon = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.1], [0.4, 0.4, 0.05], [0.0, 0.3, -0.05]])
    com = np.array([0.2, 0.15, 0.8])
    margins = compute_edge_energy_margins(polygon, com)
    brute = [_brute_force_rise(polygon[i], polygon[(i + 1) % 4], com) for i in range(4)]
    np.testing.assert_allclose(margins, brute, atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(uneven_supports())
def test_every_edge_of_an_uneven_support_matches_the_rotation(support) -> None:
    """Random tilted, uneven polygons: each edge's rise is the brute-force one to 1e-12 m,
    with the sign of the CoM projection's side of that edge."""
    vertices, com = support
    margins = compute_edge_energy_margins(vertices, com)
    count = vertices.shape[0]
    for index in range(count):
        start, end = vertices[index], vertices[(index + 1) % count]
        rise = _refined_rise(start, end, com)
        edge, offset = (end - start)[:2], (com - start)[:2]
        side = 1.0 if edge[0] * offset[1] - edge[1] * offset[0] >= 0.0 else -1.0
        assert margins[index] == pytest.approx(side * rise, abs=1e-12)
    distance = signed_distance(vertices[:, :2], com[:2])
    if abs(distance) > 1e-12:
        assert (compute_energy_margin(vertices, com) > 0.0) == (distance > 0.0)


@settings(max_examples=25, deadline=None)
@given(
    uneven_supports(),
    st.floats(-np.pi, np.pi),
    st.tuples(st.floats(-5.0, 5.0), st.floats(-5.0, 5.0), st.floats(-2.0, 2.0)),
)
def test_the_margin_is_invariant_under_a_yaw_and_a_translation(support, angle, shift) -> None:
    """Turning the whole scene about the vertical and moving it leaves every edge's rise."""
    vertices, com = support
    rotation = _yaw(angle)
    moved = compute_edge_energy_margins(vertices @ rotation.T + shift, rotation @ com + shift)
    np.testing.assert_allclose(
        moved, compute_edge_energy_margins(vertices, com), rtol=0, atol=1e-12
    )


def test_a_line_contact_under_the_com_has_zero_margin() -> None:
    """A segment support (k = 2) with the CoM straight above it: no energy is needed, 0."""
    segment = np.array([[-0.1, 0.0, 0.0], [0.1, 0.0, 0.0]])
    assert compute_energy_margin(segment, np.array([0.03, 0.0, 0.8])) == 0.0
    beside = compute_energy_margin(segment, np.array([0.03, 0.05, 0.8]))
    assert beside == pytest.approx(-(np.hypot(0.05, 0.8) - 0.8), rel=1e-14)


offsets = st.one_of(
    st.just(0.0),
    st.floats(min_value=-0.05, max_value=0.05).filter(lambda value: abs(value) > 1e-100),
)


@given(offsets, st.floats(min_value=0.3, max_value=1.5))
def test_the_margin_changes_sign_exactly_at_the_edge(offset: float, height: float) -> None:
    """Moving the CoM across the edge x = 0.2 flips the margin's sign there and only there."""
    x = 0.2 + offset
    margin = compute_energy_margin(SQUARE, np.array([x, 0.0, height]))
    if x < 0.2:
        assert margin > 0.0
    elif x > 0.2:
        assert margin < 0.0
    else:
        assert margin == 0.0


def test_bad_polygons_are_rejected() -> None:
    """Wrong shapes and polygons without a real edge raise named errors."""
    with pytest.raises(ShapeError, match="vertices must have shape"):
        compute_energy_margin(np.zeros((3, 2)), np.zeros(3))
    with pytest.raises(GeometryError, match="at least one edge"):
        compute_energy_margin(np.zeros((3, 3)), np.zeros(3))


def test_a_clockwise_or_non_convex_order_is_refused() -> None:
    """Clockwise corners (which would flip every edge's sign: −0.022 m for a CoM well
    inside) and a crossed order raise GeometryError naming the vertices and the fix."""
    com = np.array([0.0, 0.0, 0.9])
    with pytest.raises(GeometryError, match="vertices must be convex and counter-clockwise"):
        compute_energy_margin(SQUARE[::-1], com)
    with pytest.raises(GeometryError, match="convex_hull"):
        compute_energy_margin(SQUARE[[0, 2, 1, 3]], com)
    collinear = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.0, 0.0]])
    assert compute_energy_margin(collinear, np.array([0.05, 0.0, 0.9])) == 0.0
