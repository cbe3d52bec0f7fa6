"""The static CoM region with exact (round) friction cones, by SOCP ray shooting."""

from __future__ import annotations

import numpy as np
import pytest

from poise import balance
from poise.balance.exact_friction import ExactForceProgram, build_exact_force_program
from poise.balance.exact_static_region import (
    EXACT_REGION_AREA_TOLERANCE,
    compute_exact_com_distance,
)
from poise.balance.static_balance import EXACT_DISTANCE_TOLERANCE
from poise.balance.static_region import EXACT_BRACKET_EDGES, compute_static_com_region
from poise.contact import Contact, Stance
from poise.conventions import STANDARD_GRAVITY
from poise.errors import ShapeError, SolverError
from poise.geometry.polygon import area, convex_hull, signed_distance

VERTEX_TOLERANCE = 1e-7  # [m] a shot point lies on the boundary to this (MEMBERSHIP_TOLERANCE)
CONTAINMENT_TOLERANCE = 1e-7  # [m] a vertex may lie this far outside the containing polygon
OUTSIDE_DISTANCE = 1e-5  # [m] beyond an outer edge, a CoM is certainly not balanced
INSIDE_DISTANCE = 1e-5  # [m] inside an inner edge, a CoM is certainly balanced
LADDER_TOLERANCE = 1e-8  # [m] exact region vs the triangle worked by hand
SOLVER_AGREEMENT = 5e-8  # [m] the feasibility and the distance SOCPs may disagree closer than this


def _feet_and_hand() -> Stance:
    feet = [Contact.rectangle([0.0, y, 0.0], [0, 0, 1], 0.12, 0.05, 0.8) for y in (-0.12, 0.12)]
    hand = Contact.point([0.45, 0.2, 1.2], [-1.0, 0.0, 0.0], 0.6, tangent=[0.0, 1.0, 0.0])
    return Stance([*feet, hand])


def _seated() -> Stance:
    """Feet on the floor and a soft-finger hand on a tilted rail: torsion enters the region."""
    feet = [Contact.point([0.3, y, 0.0], [0, 0, 1], 0.5) for y in (-0.1, 0.1)]
    seat = Contact.rectangle([-0.1, 0.0, 0.45], [0, 0, 1], 0.1, 0.15, 0.4)
    normal = np.array([0.0, -0.6, 0.8])
    hand = Contact.soft_finger([0.1, 0.4, 0.9], normal, 0.6, 0.02)
    return Stance([*feet, seat, hand])


def _balanced(stance: Stance, mass: float, ground: np.ndarray) -> bool:
    """The exact-cone SOCP (Clarabel) per unit weight at the given weight, no region shortcut."""
    program = build_exact_force_program(stance, np.zeros(3))
    wrench = np.array([0.0, 0.0, 1.0, ground[1], -ground[0], 0.0])  # weight's, per unit
    return program.solve(wrench, force_scale=mass * 9.81).status == "optimal"


def _edges(polygon: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Midpoint and unit outward normal of each edge of a ccw polygon."""
    result = []
    for start, end in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        edge = end - start
        result.append((0.5 * (start + end), np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)))
    return result


@pytest.mark.parametrize("make_stance", [_feet_and_hand, _seated])
def test_the_exact_region_lies_between_the_inner_and_outer_pyramid_regions(make_stance) -> None:  # type: ignore[no-untyped-def]
    """Y(inner 16-pyramid) ⊆ exact region ⊆ Y(outer 16-pyramid), polygon by polygon."""
    stance = make_stance()
    exact = compute_static_com_region(stance, friction="exact")
    inner = balance.static_com_region(stance, edges=EXACT_BRACKET_EDGES, approximation="inner")
    outer = balance.static_com_region(stance, edges=EXACT_BRACKET_EDGES, approximation="outer")
    assert exact.status == "bounded" and not exact.exact
    for vertex in inner:
        assert signed_distance(exact.outer, vertex) >= -CONTAINMENT_TOLERANCE
    for vertex in exact.vertices:
        assert signed_distance(outer, vertex) >= -CONTAINMENT_TOLERANCE
    assert area(inner) <= area(exact.vertices) <= area(exact.outer) <= area(outer)
    gap = (area(exact.outer) - area(exact.vertices)) / area(exact.vertices)
    assert exact.area_gap == pytest.approx(gap, rel=1e-12)
    assert exact.area_gap <= EXACT_REGION_AREA_TOLERANCE


def test_inner_vertices_are_balanced_and_points_beyond_the_outer_edges_are_not() -> None:
    """Every shot point (to 0.1 µm) passes the exact SOCP; 10 µm beyond every outer edge fails."""
    stance = _seated()
    region = compute_static_com_region(stance, friction="exact")
    centre = region.vertices.mean(axis=0)
    for vertex in region.vertices:
        inward = (centre - vertex) / np.linalg.norm(centre - vertex)
        assert _balanced(stance, 70.0, vertex + VERTEX_TOLERANCE * inward), vertex
        assert compute_exact_com_distance(stance, vertex) <= VERTEX_TOLERANCE
    # beyond the outer polygon the distance SOCP (always feasible) sees the gap
    for midpoint, normal in _edges(region.outer):
        distance = compute_exact_com_distance(stance, midpoint + OUTSIDE_DISTANCE * normal)
        assert distance >= OUTSIDE_DISTANCE - VERTEX_TOLERANCE, midpoint


@pytest.mark.parametrize("height", [0.8, 1.5])
def test_the_ladder_reaches_h_mu_exactly_with_exact_cones(height: float) -> None:
    """Frictional feet + frictionless wall: the triangle (0, ±0.1), (h μ, 0) worked by hand."""
    mu = 0.6
    feet = [Contact.point([0.0, y, 0.0], [0, 0, 1], mu) for y in (-0.1, 0.1)]
    wall = Contact.frictionless([0.5, 0.0, height], [-1.0, 0.0, 0.0])
    region = compute_static_com_region(Stance([*feet, wall]), friction="exact")
    triangle = np.array([[0.0, -0.1], [height * mu, 0.0], [0.0, 0.1]])
    for polygon in (region.vertices, region.outer):
        for vertex in polygon:
            assert abs(signed_distance(triangle, vertex)) <= LADDER_TOLERANCE, vertex
        for corner in triangle:
            assert np.min(np.linalg.norm(polygon - corner, axis=1)) <= LADDER_TOLERANCE


@pytest.mark.parametrize("mass", [1.0, 150.0])
def test_the_exact_region_does_not_depend_on_the_mass(mass: float) -> None:
    """At 1 kg and 150 kg: 10 µm inside inner edges balanced, 10 µm beyond outer edges not."""
    stance = _feet_and_hand()
    region = compute_static_com_region(stance, friction="exact")
    for midpoint, normal in _edges(region.vertices)[::10]:
        inside = midpoint - INSIDE_DISTANCE * normal
        assert _balanced(stance, mass, inside)
        assert balance.is_statically_balanced(stance, mass, [*inside, 1.0], friction="exact")
    for midpoint, normal in _edges(region.outer)[::10]:
        outside = midpoint + OUTSIDE_DISTANCE * normal
        assert compute_exact_com_distance(stance, outside) >= OUTSIDE_DISTANCE - VERTEX_TOLERANCE
        assert not balance.is_statically_balanced(stance, mass, [*outside, 1.0], friction="exact")


@pytest.mark.parametrize("make_stance", [_feet_and_hand, _seated])
def test_queries_at_the_boundary_answer_and_agree_with_the_distance(make_stance) -> None:  # type: ignore[no-untyped-def]
    """Within 0.2 µm of the boundary the exact test answers, as the distance SOCP does."""
    stance = make_stance()
    vertices = compute_static_com_region(stance, friction="exact").vertices
    rng = np.random.default_rng(7)
    for _ in range(150):
        index = int(rng.integers(len(vertices)))
        start, end = vertices[index], vertices[(index + 1) % len(vertices)]
        edge = end - start
        normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        point = start + rng.random() * edge + rng.uniform(-2e-7, 2e-7) * normal
        balanced = balance.is_statically_balanced(stance, 70.0, [*point, 1.0], friction="exact")
        distance = compute_exact_com_distance(stance, point)
        if distance <= EXACT_DISTANCE_TOLERANCE:
            assert balanced, (point, distance)
        elif distance > SOLVER_AGREEMENT:
            assert not balanced, (point, distance)


def test_a_stalled_feasibility_program_falls_back_on_the_distance(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """When the feasibility SOCP fails near the boundary, the distance SOCP decides."""
    stance = _seated()
    region = compute_static_com_region(stance, friction="exact")
    inner_midpoint, inner_normal = _edges(region.vertices)[0]
    outer_midpoint, outer_normal = _edges(region.outer)[0]

    def stall(*arguments: object, **keywords: object) -> None:
        raise SolverError("Clarabel returned status NumericalError")

    monkeypatch.setattr(ExactForceProgram, "solve", stall)
    # both within MEMBERSHIP_TOLERANCE of a polygon, so the SOCP is asked
    inside = inner_midpoint - 5e-8 * inner_normal
    outside = outer_midpoint + 9e-8 * outer_normal
    assert balance.is_statically_balanced(stance, 70.0, [*inside, 1.0], friction="exact")
    assert not balance.is_statically_balanced(stance, 70.0, [*outside, 1.0], friction="exact")


TRIANGLE = np.array([[0.0, 0.0], [0.5, 0.0], [0.1, 0.4]])  # [m] three floor contacts
BOUNDED_WEIGHT = 700.0  # [N]
LOAD_SHARE = 0.6  # largest normal force of each contact / weight [-]


def _bounded_triangle() -> Stance:
    return Stance(
        [
            Contact.point([x, y, 0.0], [0, 0, 1], 0.7, max_normal_force=LOAD_SHARE * BOUNDED_WEIGHT)
            for x, y in TRIANGLE
        ]
    )


def _capped_triangle() -> np.ndarray:
    """The CoM positions the bounded triangle holds, worked by hand (counter-clockwise).

    On flat ground the forces that hold the weight are vertical, so the CoM is Σλᵢpᵢ with
    λ on the simplex and λᵢ ≤ u = LOAD_SHARE. For u ≥ 1/2 that set is the hexagon of
    the points with one λᵢ = u, another 1 − u and the third 0.
    """
    u = LOAD_SHARE
    points = []
    for i in range(3):
        for j in range(3):
            if i != j:
                weights = np.zeros(3)
                weights[i], weights[j] = u, 1.0 - u
                points.append(weights @ TRIANGLE)
    return convex_hull(np.array(points))


def test_distance_with_normal_force_bounds_is_the_distance_to_the_capped_triangle() -> None:
    """With the weight given, the bounds stay in: the distance to the hexagon worked by hand."""
    stance = _bounded_triangle()
    hexagon = _capped_triangle()
    probes = [TRIANGLE.mean(axis=0), *TRIANGLE, [0.6, 0.3], [-0.2, -0.1], [0.25, -0.05]]
    for probe in probes:
        expected = max(-signed_distance(hexagon, np.asarray(probe)), 0.0)
        distance = compute_exact_com_distance(stance, probe, BOUNDED_WEIGHT)
        assert distance == pytest.approx(expected, abs=1e-7), probe
    # without the weight the bounds are left out: a corner of the triangle is held
    assert compute_exact_com_distance(stance, TRIANGLE[0]) <= 1e-7
    # ten times heavier, the three bounds together cannot hold it: infinitely far
    assert compute_exact_com_distance(stance, TRIANGLE[0], 10 * BOUNDED_WEIGHT) == np.inf
    with pytest.raises(ShapeError, match="weight must be a positive"):
        compute_exact_com_distance(stance, TRIANGLE[0], -1.0)
    # the feasibility program says the same on either side of the hexagon
    mass = BOUNDED_WEIGHT / STANDARD_GRAVITY
    for probe in probes:
        depth = signed_distance(hexagon, np.asarray(probe))
        assert abs(depth) > 1e-6, probe  # every probe is clearly on one side
        held = balance.is_statically_balanced(stance, mass, [*probe, 1.0], friction="exact")
        assert held == (depth > 0.0), probe


def test_a_stalled_program_with_force_bounds_falls_back_on_the_bounded_distance(
    monkeypatch,  # type: ignore[no-untyped-def]
) -> None:
    """Bounded contacts: the fallback keeps the bounds at the body's weight (not a raise)."""
    stance = _bounded_triangle()

    def stall(*arguments: object, **keywords: object) -> None:
        raise SolverError("Clarabel returned status NumericalError")

    monkeypatch.setattr(ExactForceProgram, "solve", stall)
    mass = BOUNDED_WEIGHT / STANDARD_GRAVITY
    centre = TRIANGLE.mean(axis=0)
    assert balance.is_statically_balanced(stance, mass, [*centre, 1.0], friction="exact")
    # a corner needs its contact to carry the whole weight, more than its bound
    corner = TRIANGLE[0] + 0.01 * (centre - TRIANGLE[0])
    assert not balance.is_statically_balanced(stance, mass, [*corner, 1.0], friction="exact")
    # a lighter body is held there
    assert balance.is_statically_balanced(stance, 0.3 * mass, [*corner, 1.0], friction="exact")
