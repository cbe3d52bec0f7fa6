"""Contact kinds (3.11–3.15): reference cones and every degenerate input with its error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from contact_reference import contains_all

from poise import Contact, Stance
from poise.contact.frame import ContactFrame
from poise.errors import ContactError, ShapeError


def _same_cone(first, second) -> bool:
    """Mutual containment of two wrench cones: each one's rays satisfy the other's facets."""
    return contains_all(first.halfspaces, second.rays) and contains_all(
        second.halfspaces, first.rays
    )


def test_frictionless_point_cone_is_a_ray_along_the_normal():
    """A frictionless point's cone at the point is the single ray (n, 0) (unit rays)."""
    normal = np.array([0.0, 0.6, 0.8])
    cone = Contact.frictionless((1.0, 2.0, 0.5), normal).wrench_cone()
    assert cone.approximation == "exact"
    assert cone.rays.shape == (6, 1)
    assert np.allclose(cone.rays[:, 0], np.concatenate([normal, np.zeros(3)]), rtol=0.0, atol=1e-12)
    assert cone.contains(np.concatenate([2.0 * normal, np.zeros(3)]))
    assert not cone.contains(np.concatenate([-normal, np.zeros(3)]))
    assert not cone.contains([0.0, 0.8, 0.6, 0.0, 0.0, 0.0])


def test_frictionless_cone_at_another_point_carries_the_moment_arm():
    """At the origin, a unit pressure at p along n has the moment p × n."""
    position, normal = np.array([0.3, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    cone = Contact.frictionless(position, normal).wrench_cone(point=(0, 0, 0))
    expected = np.concatenate([normal, np.cross(position, normal)])
    assert cone.rays.shape == (6, 1)
    assert np.allclose(cone.rays[:, 0], expected / np.linalg.norm(expected), rtol=0.0, atol=1e-12)


def test_zero_friction_coulomb_equals_frictionless():
    """μ = 0 Coulomb and frictionless transmit the same wrenches, labelled exact."""
    coulomb = Contact.point((0.1, 0.2, 0.0), (0, 0, 1), 0.0).wrench_cone(point=(0, 0, 0))
    frictionless = Contact.frictionless((0.1, 0.2, 0.0), (0, 0, 1)).wrench_cone(point=(0, 0, 0))
    assert coulomb.approximation == "exact"
    assert _same_cone(coulomb, frictionless)


def test_coulomb_point_admits_friction_up_to_the_inner_pyramid():
    """A Coulomb point with edges=None admits |f_t| ≤ (μ/√2) f_z per axis and no moment."""
    cone = Contact.point((0, 0, 0), (0, 0, 1), 1.0).wrench_cone()
    assert cone.approximation == "inner"
    assert cone.contains([0.7, 0.0, 1.0, 0.0, 0.0, 0.0])
    assert not cone.contains([0.72, 0.0, 1.0, 0.0, 0.0, 0.0])
    assert not cone.contains([0.0, 0.0, 1.0, 0.0, 0.0, 1e-3])


def test_finer_pyramids_approach_the_exact_cone():
    """With 64 edges the inner and outer pyramids bracket ‖f_t‖ = μ f_z within 0.2 %."""
    contact = Contact.point((0, 0, 0), (0, 0, 1), 0.5)
    inner = contact.wrench_cone(edges=64, approximation="inner")
    outer = contact.wrench_cone(edges=64, approximation="outer")
    angle = 0.3
    on_cone = [0.5 * math.cos(angle), 0.5 * math.sin(angle), 1.0, 0.0, 0.0, 0.0]
    assert outer.contains(on_cone)
    assert inner.contains([0.998 * value for value in on_cone[:2]] + [1.0, 0.0, 0.0, 0.0])
    assert not outer.contains([1.002 * value for value in on_cone[:2]] + [1.0, 0.0, 0.0, 0.0])


def test_soft_finger_bears_torsion_up_to_xi_times_normal_force():
    """Soft finger (3.15): |τ_z| ≤ ξ f_z about the normal, no other moment."""
    xi = 0.02  # [m]
    cone = Contact.soft_finger((0, 0, 0), (0, 0, 1), 0.5, xi).wrench_cone()
    assert cone.contains([0.0, 0.0, 10.0, 0.0, 0.0, 0.2])
    assert cone.contains([0.0, 0.0, 10.0, 0.0, 0.0, -0.2])
    assert not cone.contains([0.0, 0.0, 10.0, 0.0, 0.0, 0.201])
    assert not cone.contains([0.0, 0.0, 10.0, 0.01, 0.0, 0.0])


def test_soft_finger_closed_form_matches_its_generators():
    """The soft finger's closed-form facets equal the geometry layer's facets of its rays."""
    from poise.contact.wrench_cone import ContactWrenchCone

    contact = Contact.soft_finger((0.2, 0.0, 0.1), (0, 1, 1), 0.7, 0.03)
    closed = contact.wrench_cone(point=(0, 0, 0), edges=6)
    general = ContactWrenchCone.from_rays(closed.rays, closed.point, "inner")
    assert _same_cone(closed, general)


def test_table_on_two_legs_and_crate_on_a_line_transmit_the_same_wrenches():
    """Fig. 3.5: two friction points at the ends of a segment equal the line contact on it."""
    length, mu = 0.8, 0.5
    start, end = np.array([-length / 2, 0.0, 0.0]), np.array([length / 2, 0.0, 0.0])
    reference_point = (0.0, 0.0, 0.75 * length)  # the frame 1 of the figure, y = 3l/4
    table = Stance(
        [Contact.point(start, (0, 0, 1), mu), Contact.point(end, (0, 0, 1), mu)]
    ).contact_wrench_cone(reference_point)
    crate = Stance([Contact.line(start, end, (0, 0, 1), mu)]).contact_wrench_cone(reference_point)
    assert _same_cone(table, crate)
    # and it is not a trivial agreement: a single leg transmits strictly less
    one_leg = Stance([Contact.point(start, (0, 0, 1), mu)]).contact_wrench_cone(reference_point)
    assert not contains_all(one_leg.halfspaces, crate.rays)


def test_surface_contact_equals_the_point_contacts_at_its_vertices():
    """A convex pentagon's surface contact equals the stance of Coulomb points at its vertices."""
    angles = np.linspace(0.0, 2.0 * np.pi, 6)[:-1]
    vertices = np.column_stack([0.1 * np.cos(angles), 0.06 * np.sin(angles), np.full(5, 0.02)])
    surface = Contact.surface(vertices, (0, 0, 1), 0.6).wrench_cone(point=(0, 0, 0))
    points = Stance([Contact.point(v, (0, 0, 1), 0.6) for v in vertices])
    assert _same_cone(surface, points.contact_wrench_cone((0, 0, 0)))


def test_rectangle_placed_by_a_frame_follows_its_tangent():
    """A rectangle rotated 90° about its normal admits τ_x up to X f_z instead of Y f_z."""
    along_x = Contact.rectangle((0, 0, 0), (0, 0, 1), 0.1, 0.05, 0.5)
    along_y = Contact.rectangle((0, 0, 0), (0, 0, 1), 0.1, 0.05, 0.5, tangent=(0, 1, 0))
    wrench = [0.0, 0.0, 100.0, 8.0, 0.0, 0.0]  # τ_x = 0.08 m × f_z
    assert not along_x.wrench_cone().contains(wrench)
    assert along_y.wrench_cone().contains(wrench)


def test_contact_frame_from_normal_is_right_handed_with_z_along_the_normal():
    """ContactFrame.from_normal normalises the normal and builds a proper rotation."""
    frame = ContactFrame.from_normal((0, 0, 0), (0.0, 0.0, -2.0), tangent=(1.0, 1.0, 0.0))
    assert np.allclose(frame.normal, [0, 0, -1], rtol=0.0, atol=1e-12)
    assert np.allclose(frame.tangent, [1 / math.sqrt(2), 1 / math.sqrt(2), 0], rtol=0.0, atol=1e-12)
    assert np.linalg.det(frame.rotation) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize(
    ("build", "error", "fragment"),
    [
        (
            lambda: Contact.point((0, 0, 0), (0, 0, 0), 0.5),
            ContactError,
            "normal must be a non-zero",
        ),
        (lambda: Contact.frictionless((0, 0, 0), (0, 0, 1e-12)), ContactError, "normal must"),
        (lambda: Contact.point((0, 0, 0), (0, 0, 1), -0.2), ContactError, "mu must be"),
        (lambda: Contact.point((0, 0, 0), (0, 0, 1), math.inf), ContactError, "mu must be"),
        (
            lambda: Contact.point((0, 0), (0, 0, 1), 0.5),
            ShapeError,
            r"position must have shape \(3,\)",
        ),
        (
            lambda: Contact.point((0, 0, math.nan), (0, 0, 1), 0.5),
            ContactError,
            "position must be finite",
        ),
        (lambda: Contact.soft_finger((0, 0, 0), (0, 0, 1), 0.5, -0.01), ContactError, "torsion"),
        (
            lambda: Contact.point((0, 0, 0), (0, 0, 1), 0.5, tangent=(0, 0, 3)),
            ContactError,
            "tangent must not be parallel",
        ),
        (
            lambda: Contact.surface([[0, 0, 0], [1, 0, 0]], (0, 0, 1), 0.5),
            ContactError,
            "at least 3 points",
        ),
        (
            lambda: Contact.surface([[0, 0, 0], [1, 0, 0], [1, 1, 0.1], [0, 1, 0]], (0, 0, 1), 0.5),
            ContactError,
            "must lie in the plane",
        ),
        (
            lambda: Contact.surface(
                [[0, 0, 0], [2, 0, 0], [1, 0.3, 0], [2, 2, 0], [0, 2, 0]], (0, 0, 1), 0.5
            ),
            ContactError,
            "convex polygon",
        ),
        (
            lambda: Contact.surface([[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]], (0, 0, 1), 0.5),
            ContactError,
            "convex polygon",
        ),
        (
            lambda: Contact.surface([[0, 0, 0], [1, 0, 0], [2, 0, 0]], (0, 0, 1), 0.5),
            ContactError,
            "convex polygon",
        ),
        (
            lambda: Contact.surface([[0, 0, 0], [1, 0, 0], [0, 1, 0]], (0, 0, 1, 0), 0.5),
            ShapeError,
            "normal must have shape",
        ),
        (
            lambda: Contact.line((0, 0, 0), (0, 0, 0), (0, 0, 1), 0.5),
            ContactError,
            "end must differ",
        ),
        (
            lambda: Contact.line((0, 0, 0), (0, 0, 1), (0, 0, 1), 0.5),
            ContactError,
            "tangent must not be parallel",
        ),
        (
            lambda: Contact.point(
                (0, 0, 0), (0, 0, 1), 0.5, min_normal_force=10.0, max_normal_force=5.0
            ),
            ContactError,
            "max_normal_force must be",
        ),
        (lambda: Stance([]), ContactError, "at least one Contact"),
        (lambda: Stance([(0, 0, 0)]), ContactError, r"contacts\[0\] must be a Contact"),
    ],
)
def test_degenerate_input_raises_with_a_message_naming_the_argument(build, error, fragment):
    """Each degenerate contact or stance raises the matching poise error naming the argument."""
    with pytest.raises(error, match=fragment):
        build()


def test_bad_edges_and_approximation_raise():
    """edges < 3 and an unknown approximation label raise ContactError from a stance query."""
    stance = Stance([Contact.point((0, 0, 0), (0, 0, 1), 0.5)])
    with pytest.raises(ContactError, match="edges must be an integer ≥ 3"):
        stance.contact_wrench_cone(edges=2)
    with pytest.raises(ContactError, match="approximation must be 'inner' or 'outer'"):
        stance.contact_wrench_cone(approximation="exact")


@pytest.mark.parametrize(
    "contact",
    [
        Contact.frictionless([0.1, 0.2, 0.3], [0.0, 0.2, 1.0]),
        Contact.point([0.3, -0.1, 0.9], [-1.0, 0.1, 0.2], 0.6),
        Contact.soft_finger([0.2, 0.4, 1.0], [0.0, -1.0, 0.3], 0.5, 0.02),
        Contact.line([0.0, 0.0, 0.2], [0.1, 0.05, 0.2], [0.0, 0.0, 1.0], 0.4),
        Contact.rectangle([0.04, 0.1, 0.0], [0.1, 0.0, 1.0], 0.12, 0.05, 0.8),
        Contact.surface([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0, 0.12, 0]], [0, 0, 1], 0.3),
    ],
)
@pytest.mark.parametrize(("edges", "approximation"), [(None, "inner"), (6, "outer")])
def test_force_generators_are_forces_at_points_and_couples(contact, edges, approximation):
    """(f, (p − o) × f + m) is the wrench generator at o, column for column."""
    point = np.array([0.3, -0.2, 0.5])
    forces, points, couples = contact.compute_force_generators(edges, approximation)
    moments = np.cross(points - point, forces.T).T + couples
    expected = contact.compute_wrench_generators(point, edges, approximation)
    assert np.allclose(np.vstack([forces, moments]), expected, atol=1e-12, rtol=0.0)
    assert np.allclose(np.linalg.norm(forces, axis=0), 1.0, rtol=0.0, atol=1e-12)
    if contact.kind != "soft_finger":
        assert not np.any(couples)
    local = contact.compute_local_generators(edges, approximation)
    assert np.allclose(contact.normal @ forces, local[2], rtol=0.0, atol=1e-12)
