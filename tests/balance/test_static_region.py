"""Static CoM region and static balance of any stance (§3.5, Bretl & Lall 2008)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from poise import balance
from poise.balance.static_region import compute_static_com_region
from poise.contact import Contact, Stance
from poise.errors import ContactError, ShapeError
from poise.geometry.polygon import signed_distance

GRAVITY = 9.81  # [m/s²]


def _box_stance(mu: float = 0.5) -> Stance:
    return Stance(
        [Contact.point([x, y, 0.0], [0.0, 0.0, 1.0], mu) for x in (-0.2, 0.2) for y in (-0.1, 0.1)]
    )


def _same_polygon(found: np.ndarray, expected: np.ndarray, tolerance: float) -> None:
    """Both vertex sets match one to one (order-free) within tolerance."""
    assert found.shape == expected.shape, (found, expected)
    for vertex in expected:
        assert np.min(np.linalg.norm(found - vertex, axis=1)) <= tolerance, (found, vertex)


def test_a_box_on_four_points_has_the_support_rectangle_as_region() -> None:
    """A box on four frictional points: static region = support rectangle."""
    stance = _box_stance()
    rectangle = np.array([[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]])
    _same_polygon(balance.static_com_region(stance), rectangle, 1e-9)
    _same_polygon(balance.support_polygon(stance), rectangle, 1e-12)
    assert compute_static_com_region(stance).exact


def test_a_frictionless_wall_adds_nothing_to_frictionless_feet() -> None:
    """Frictionless feet and a frictionless wall: the region stays the feet's hull."""
    feet = [Contact.frictionless([x, y, 0.0], [0, 0, 1]) for x in (-0.1, 0.1) for y in (-0.1, 0.1)]
    wall = Contact.frictionless([0.6, 0.0, 1.0], [-1.0, 0.0, 0.0])
    square = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])
    _same_polygon(balance.static_com_region(Stance([*feet, wall])), square, 1e-9)


@pytest.mark.parametrize("height", [0.8, 1.5])
def test_friction_at_the_feet_lets_a_wall_extend_the_region_like_a_ladder(height: float) -> None:
    """Frictional feet + frictionless wall: the triangle (0, ±0.1), (h μ̃, 0) worked by hand.

    Two foot points at (0, ±0.1, 0), a frictionless wall point at (0.5, 0, h) pushing
    along -x. Per unit weight: f1z + f2z = 1, wall push N = f1x + f2x, zero vertical
    moment forces f1x = f2x ≤ μ̃ min(f1z, f2z); x_c = h N and y_c = 0.1 (f1z - f2z), so
    x_c ≤ h μ̃ (1 - 10 |y_c|). The 4-edge inner pyramid has μ̃ = μ/√2 along x.
    """
    mu = 0.6
    feet = [Contact.point([0.0, y, 0.0], [0, 0, 1], mu) for y in (-0.1, 0.1)]
    wall = Contact.frictionless([0.5, 0.0, height], [-1.0, 0.0, 0.0])
    region = balance.static_com_region(Stance([*feet, wall]), edges=4)
    apex = height * mu / math.sqrt(2.0)
    triangle = np.array([[0.0, -0.1], [apex, 0.0], [0.0, 0.1]])
    _same_polygon(region, triangle, 1e-9)
    # without friction at the feet the wall cannot help: only the feet's segment is left
    frictionless_feet = [Contact.frictionless([0.0, y, 0.0], [0, 0, 1]) for y in (-0.1, 0.1)]
    segment = balance.static_com_region(Stance([*frictionless_feet, wall]))
    assert np.max(np.abs(segment[:, 0])) <= 1e-9


def test_exact_friction_answers_the_ladder_with_mu_itself() -> None:
    """With exact cones the ladder's reach is h μ, and the test decides it on both sides."""
    mu, height = 0.6, 1.0
    feet = [Contact.point([0.0, y, 0.0], [0, 0, 1], mu) for y in (-0.1, 0.1)]
    stance = Stance([*feet, Contact.frictionless([0.5, 0.0, height], [-1.0, 0.0, 0.0])])
    reach = height * mu
    assert balance.is_statically_balanced(stance, 70.0, [reach - 1e-4, 0.0, 1.0], friction="exact")
    assert not balance.is_statically_balanced(
        stance, 70.0, [reach + 1e-4, 0.0, 1.0], friction="exact"
    )
    # the exact region reaches h μ to the solver's tolerance, its outer polygon beyond it
    region = compute_static_com_region(stance, friction="exact")
    assert region.vertices[:, 0].max() == pytest.approx(reach, abs=1e-8)
    assert region.vertices[:, 0].max() <= reach <= region.outer[:, 0].max()


def _independent_lp_feasible(stance: Stance, com: np.ndarray, mass: float) -> bool:
    """Forces f_i in 4-edge inner pyramids (|f_t| ≤ μ/√2 f_n per tangent axis) hold the weight."""
    rows_eq, rows_ub = [], []
    points, frames, mus = [], [], []
    for contact in stance.contacts:
        for point in contact.points:
            points.append(point)
            frames.append(contact.frame.rotation)
            mus.append(0.0 if contact.kind == "frictionless" else contact.mu)
    count = 3 * len(points)
    force_rows = np.zeros((3, count))
    moment_rows = np.zeros((3, count))
    for index, (point, rotation, mu) in enumerate(zip(points, frames, mus, strict=False)):
        block = slice(3 * index, 3 * index + 3)
        force_rows[:, block] = np.eye(3)
        x, y, z = point
        moment_rows[:, block] = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
        tangent, bitangent, normal = rotation[:, 0], rotation[:, 1], rotation[:, 2]
        limit = mu / math.sqrt(2.0)
        for axis in (tangent, bitangent):
            for sign in (1.0, -1.0):
                row = np.zeros(count)
                row[block] = sign * axis - limit * normal
                rows_ub.append(row)
        row = np.zeros(count)
        row[block] = -normal
        rows_ub.append(row)
    weight = mass * GRAVITY
    gravity_force = np.array([0.0, 0.0, -weight])
    rows_eq = np.vstack([force_rows, moment_rows])
    right = -np.concatenate([gravity_force, np.cross(com, gravity_force)])
    result = linprog(
        np.zeros(count),
        A_ub=np.array(rows_ub),
        b_ub=np.zeros(len(rows_ub)),
        A_eq=rows_eq,
        b_eq=right,
        bounds=[(None, None)] * count,
        method="highs",
    )
    return bool(result.status == 0)


def _feet_and_hand() -> Stance:
    feet = [Contact.rectangle([0.0, y, 0.0], [0, 0, 1], 0.12, 0.05, 0.8) for y in (-0.12, 0.12)]
    hand = Contact.point([0.45, 0.2, 1.2], [-1.0, 0.0, 0.0], 0.6, tangent=[0.0, 1.0, 0.0])
    return Stance([*feet, hand])


def test_the_region_matches_a_dense_grid_of_independent_lps_to_a_millimetre() -> None:
    """Feet + a hand on a wall: every grid point farther than 1 mm from the boundary agrees."""
    stance = _feet_and_hand()
    region = balance.static_com_region(stance, edges=4)
    low = region.min(axis=0) - 0.05
    high = region.max(axis=0) + 0.05
    xs = np.linspace(low[0], high[0], 23)
    ys = np.linspace(low[1], high[1], 17)
    checked = 0
    for x in xs:
        for y in ys:
            distance = signed_distance(region, np.array([x, y]))
            if abs(distance) <= 1e-3:
                continue
            feasible = _independent_lp_feasible(stance, np.array([x, y, 1.0]), 70.0)
            assert feasible == (distance > 0.0), (x, y, distance)
            checked += 1
    assert checked > 300


def test_the_region_does_not_depend_on_the_mass_nor_on_the_com_height() -> None:
    """The independent LP gives the same answers at 1 kg and 150 kg, at any height."""
    stance = _feet_and_hand()
    region = balance.static_com_region(stance, edges=4)
    for x, y in [(0.05, 0.0), (0.4, 0.1), (0.7, 0.0), (-0.2, 0.0), (0.3, -0.2)]:
        inside = signed_distance(region, np.array([x, y])) > 0.0
        for mass, height in [(1.0, 0.3), (150.0, 1.7)]:
            assert _independent_lp_feasible(stance, np.array([x, y, height]), mass) == inside
            assert balance.is_statically_balanced(stance, mass, [x, y, height], edges=4) == inside


@settings(max_examples=8)
@given(
    st.floats(min_value=-2.0, max_value=2.0),
    st.floats(min_value=-2.0, max_value=2.0),
    st.floats(min_value=-0.5, max_value=0.5),
    st.floats(min_value=-math.pi, max_value=math.pi),
)
def test_the_region_moves_with_the_stance(dx: float, dy: float, dz: float, yaw: float) -> None:
    """Translating the stance (and turning it about z) moves the region the same way."""
    stance = _feet_and_hand()
    rotation = np.array(
        [[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0], [0, 0, 1.0]]
    )
    moved = stance.moved(rotation, [dx, dy, dz])
    expected = balance.static_com_region(stance, edges=4) @ rotation[:2, :2].T + [dx, dy]
    _same_polygon(balance.static_com_region(moved, edges=4), expected, 1e-7)


@settings(max_examples=30)
@given(st.integers(min_value=0, max_value=9), st.floats(min_value=0.0, max_value=1.0))
def test_margins_change_sign_exactly_at_the_boundary(edge: int, fraction: float) -> None:
    """On an edge the margin is 0; 1 µm inward it is positive and balanced, outward negative."""
    stance = _feet_and_hand()
    region = balance.static_com_region(stance, edges=4)
    start, end = region[edge % len(region)], region[(edge + 1) % len(region)]
    point = start + fraction * (end - start)
    direction = end - start
    inward = np.array([-direction[1], direction[0]]) / np.linalg.norm(direction)
    assert abs(balance.com_margin(stance, [*point, 1.0], edges=4)) <= 1e-12
    inside, outside = point + 1e-6 * inward, point - 1e-6 * inward
    assert balance.com_margin(stance, [*inside, 1.0], edges=4) > 0.0
    assert balance.com_margin(stance, [*outside, 1.0], edges=4) < 0.0
    assert balance.is_statically_balanced(stance, 70.0, [*inside, 1.0], edges=4)
    assert not balance.is_statically_balanced(stance, 70.0, [*outside, 1.0], edges=4)


def test_a_stance_that_cannot_hold_any_weight_has_an_empty_region() -> None:
    """A single frictionless wall contact holds no weight: empty region, -inf margin."""
    stance = Stance([Contact.frictionless([0.5, 0.0, 1.0], [-1.0, 0.0, 0.0])])
    region = compute_static_com_region(stance)
    assert region.is_empty and region.status == "empty"
    assert balance.com_margin(stance, [0.0, 0.0, 1.0]) == -math.inf
    assert not balance.is_statically_balanced(stance, 70.0, [0.0, 0.0, 1.0])


def test_bad_arguments_raise_named_errors() -> None:
    """Bad mass, CoM or friction model raise errors naming the argument."""
    stance = _box_stance()
    with pytest.raises(ShapeError, match="mass"):
        balance.is_statically_balanced(stance, -1.0, [0, 0, 1])
    with pytest.raises(ShapeError, match="com"):
        balance.com_margin(stance, [0.0])
    with pytest.raises(ContactError, match="friction"):
        balance.static_com_region(stance, friction="sticky")
    with pytest.raises(ContactError, match="stance"):
        balance.static_com_region([1, 2, 3])  # type: ignore[arg-type]


def test_the_flat_ground_closed_form_matches_the_projection() -> None:
    """Tilting flat feet by 1 µrad sends them through the LP projection: same hull to 1 µm."""
    feet = [Contact.rectangle([0.0, y, 0.0], [0, 0, 1], 0.12, 0.05, 0.8) for y in (-0.12, 0.12)]
    flat = compute_static_com_region(Stance(feet))
    assert flat.shots == 0
    angle = 1e-6
    tilt = np.array(
        [
            [1.0, 0.0, 0.0],
            [0.0, math.cos(angle), -math.sin(angle)],
            [0.0, math.sin(angle), math.cos(angle)],
        ]
    )
    tilted = compute_static_com_region(Stance(feet).moved(tilt, [0.0, 0.0, 0.0]))
    assert tilted.shots > 0
    _same_polygon(tilted.vertices, flat.vertices, 1e-6)


@pytest.mark.parametrize("friction", ["pyramid", "exact"])
def test_normal_force_bounds_make_the_answer_depend_on_the_mass(friction: str) -> None:
    """Four points bearing at most 100 N each hold 30 kg at the centre, not 50 kg."""
    stance = Stance(
        [
            Contact.point([x, y, 0.0], [0, 0, 1], 0.5, max_normal_force=100.0)
            for x in (-0.2, 0.2)
            for y in (-0.1, 0.1)
        ]
    )
    centre = [0.0, 0.0, 1.0]
    assert balance.is_statically_balanced(stance, 30.0, centre, friction=friction)
    assert not balance.is_statically_balanced(stance, 50.0, centre, friction=friction)
    # 30 kg (294.3 N) near an edge needs more than 2 × 100 N on its two points
    assert not balance.is_statically_balanced(stance, 30.0, [0.19, 0.0, 1.0], friction=friction)


def test_a_two_sided_frictional_grasp_holds_the_weight_anywhere() -> None:
    """Opposed frictional contacts squeeze as hard as needed: unbounded region, warned, clipped."""
    grasp = [Contact.point([0.3, y, 1.0], [-1, 0, 0], 1.0) for y in (-0.2, 0.2)]
    grasp += [Contact.point([-0.3, y, 1.0], [1, 0, 0], 1.0) for y in (-0.2, 0.2)]
    stance = Stance(grasp)
    with pytest.warns(UserWarning, match="unbounded"):
        region = compute_static_com_region(stance)
    assert region.status == "unbounded"
    assert np.max(np.abs(region.vertices)) == pytest.approx(100.0, rel=1e-12)
    # beyond the clipping square the answer still comes from the LP: balanced
    assert balance.is_statically_balanced(stance, 10.0, [150.0, -40.0, 1.0])


def _ramp(slope: float, mu: float) -> Stance:
    """Four point contacts on a ramp rising along x by ``slope`` [rad], 0.4 m × 0.2 m."""
    normal = [-math.sin(slope), 0.0, math.cos(slope)]
    return Stance(
        [
            Contact.point([x, y, x * math.tan(slope)], normal, mu)
            for x in (-0.2, 0.2)
            for y in (-0.1, 0.1)
        ]
    )


@pytest.mark.parametrize("degrees", [5.0, 20.0, 40.0])
def test_a_box_on_a_ramp_holds_exactly_when_mu_reaches_the_slope(degrees: float) -> None:
    """On a ramp of angle θ a body at rest needs μ ≥ tan θ (exact cones): decided on both
    sides of tan θ by 0.1 %; with enough friction the region is the contacts' (x, y) hull.

    The weight has a tangential part m g sin θ and a normal part m g cos θ, and every
    force's tangential part is at most μ times its normal part (Coulomb, eq. 3.14).
    """
    slope = math.radians(degrees)
    com = [0.0, 0.0, 0.8]
    critical = math.tan(slope)
    for friction in ("exact", "pyramid"):
        assert not balance.is_statically_balanced(
            _ramp(slope, 0.999 * critical), 70.0, com, friction=friction
        )
    assert balance.is_statically_balanced(
        _ramp(slope, 1.001 * critical), 70.0, com, friction="exact"
    )
    # the 4-edge inner pyramid, its edges at 45° to the slope, reaches μ/√2 up the ramp
    assert not balance.is_statically_balanced(
        _ramp(slope, 1.001 * critical), 70.0, com, friction="pyramid"
    )
    assert balance.is_statically_balanced(
        _ramp(slope, 1.001 * math.sqrt(2.0) * critical), 70.0, com, friction="pyramid"
    )
    rectangle = np.array([[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]])
    region = compute_static_com_region(_ramp(slope, 2.0 * critical + 0.5))
    assert region.status == "bounded"
    _same_polygon(region.vertices, rectangle, 1e-7)


@pytest.mark.parametrize("friction", ["pyramid", "exact"])
def test_zero_friction_on_a_ramp_holds_nothing_and_on_flat_ground_the_support(
    friction: str,
) -> None:
    """μ = 0: a ramp of 1° gives an empty region; flat ground gives the support rectangle."""
    ramp = compute_static_com_region(_ramp(math.radians(1.0), 0.0), friction=friction)
    assert ramp.status == "empty"
    assert balance.com_margin(_ramp(math.radians(1.0), 0.0), [0.0, 0.0, 1.0]) == -math.inf
    flat = compute_static_com_region(_box_stance(0.0), friction=friction)
    rectangle = np.array([[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]])
    _same_polygon(flat.vertices, rectangle, 1e-9)
    assert balance.com_margin(_box_stance(0.0), [0.05, 0.02, 1.0]) == pytest.approx(0.08, abs=1e-12)


def test_a_com_exactly_above_the_support_boundary_is_balanced_with_zero_margin() -> None:
    """Above an edge or a corner of the box the margin is 0 and the CoM is (just) balanced;
    1 µm outside it is not, whatever the friction model."""
    stance = _box_stance()
    for point in ([0.2, 0.0], [0.0, -0.1], [0.2, 0.1], [-0.2, -0.1]):
        assert balance.com_margin(stance, [*point, 1.0]) == pytest.approx(0.0, abs=1e-12)
        for friction in ("pyramid", "exact"):
            assert balance.is_statically_balanced(stance, 70.0, [*point, 1.0], friction=friction)
            beyond = np.array(point) * (1.0 + 1e-5)
            assert not balance.is_statically_balanced(
                stance, 70.0, [*beyond, 1.0], friction=friction
            )


def test_the_region_boundary_agrees_with_the_independent_lp_a_micrometre_away() -> None:
    """Feet + hand: at each edge's midpoint and quarter points, the independent LP is
    feasible 1 µm inside and infeasible 1 µm outside (the grid test skips 1 mm there)."""
    stance = _feet_and_hand()
    region = balance.static_com_region(stance, edges=4)
    for start, end in zip(region, np.roll(region, -1, axis=0), strict=True):
        edge = end - start
        inward = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        for fraction in (0.25, 0.5, 0.75):
            point = start + fraction * edge
            assert _independent_lp_feasible(stance, np.array([*(point + 1e-6 * inward), 1.0]), 70.0)
            assert not _independent_lp_feasible(
                stance, np.array([*(point - 1e-6 * inward), 1.0]), 70.0
            )


def _feet_and_wall_hand(mu_feet: float, mu_hand: float) -> Stance:
    feet = [Contact.rectangle([0.0, y, 0.0], [0, 0, 1], 0.12, 0.05, mu_feet) for y in (-0.12, 0.12)]
    hand = Contact.point([0.45, 0.2, 1.2], [-1.0, 0.0, 0.0], mu_hand, tangent=[0.0, 1.0, 0.0])
    return Stance([*feet, hand])


@settings(max_examples=10, deadline=None)
@given(
    st.floats(min_value=0.0, max_value=1.2),
    st.floats(min_value=0.0, max_value=1.2),
    st.floats(min_value=1.0, max_value=2.0),
    st.lists(st.tuples(st.floats(-0.3, 1.0), st.floats(-0.4, 0.4)), min_size=5, max_size=5),
)
def test_more_friction_never_shrinks_the_region(
    mu_feet: float, mu_hand: float, factor: float, probes: list[tuple[float, float]]
) -> None:
    """Multiplying every μ by a factor ≥ 1 (from μ = 0 up) gives a region containing the
    first one: its vertices stay inside and no CoM margin decreases."""
    low = _feet_and_wall_hand(mu_feet, mu_hand)
    high = _feet_and_wall_hand(mu_feet * factor, mu_hand * factor)
    small = balance.static_com_region(low, edges=4)
    large = balance.static_com_region(high, edges=4)
    for vertex in small:
        assert signed_distance(large, vertex) >= -1e-7
    for x, y in probes:
        before = balance.com_margin(low, [x, y, 1.0], edges=4)
        assert balance.com_margin(high, [x, y, 1.0], edges=4) >= before - 1e-7


@pytest.mark.parametrize("friction", ["pyramid", "exact"])
def test_a_line_contact_and_a_single_point_hold_a_com_exactly_above_them(friction: str) -> None:
    """Degenerate regions: a line contact's is its segment, a point's is the point. A CoM
    above them is balanced with margin 0; 1 mm beside it is not, margin −1 mm; beyond the
    segment's end the margin is minus the distance to that end."""
    line = Stance([Contact.line((0.0, 0.0, 0.0), (0.4, 0.0, 0.0), (0, 0, 1), 0.6)])
    point = Stance([Contact.point((0.1, 0.2, 0.0), (0, 0, 1), 0.6)])
    _same_polygon(
        compute_static_com_region(line, friction=friction).vertices,
        np.array([[0.0, 0.0], [0.4, 0.0]]),
        1e-9,
    )
    _same_polygon(
        compute_static_com_region(point, friction=friction).vertices, np.array([[0.1, 0.2]]), 1e-9
    )
    for stance, on, beside in ((line, [0.2, 0.0], [0.2, 1e-3]), (point, [0.1, 0.2], [0.1, 0.201])):
        assert balance.com_margin(stance, [*on, 1.0]) == 0.0
        assert balance.is_statically_balanced(stance, 70.0, [*on, 1.0], friction=friction)
        assert balance.com_margin(stance, [*beside, 1.0]) == pytest.approx(-1e-3, rel=1e-12)
        assert not balance.is_statically_balanced(stance, 70.0, [*beside, 1.0], friction=friction)
    assert balance.com_margin(line, [0.7, 0.4, 1.0]) == pytest.approx(-0.5, rel=1e-12)
