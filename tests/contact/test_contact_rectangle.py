"""The closed-form wrench cone of a rectangle (Caron et al. 2015) against the Minkowski sum."""

from __future__ import annotations

import math

import numpy as np
import pytest
from contact_reference import compute_halfspaces_with_cdd, contains_all

from poise.contact import Contact
from poise.contact.rectangle import compute_rectangle_halfspaces, compute_rectangle_rays

HALF_LENGTH, HALF_WIDTH, MU = 0.11, 0.045, 0.8  # [m], [m], [-]


def _corner_pyramid_generators(pyramid_mu: float) -> np.ndarray:
    """Wrenches at the centre of unit forces on the square pyramids of the four corners."""
    columns = []
    for x in (HALF_LENGTH, -HALF_LENGTH):
        for y in (HALF_WIDTH, -HALF_WIDTH):
            for edge in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                force = np.array([edge[0] * pyramid_mu, edge[1] * pyramid_mu, 1.0])
                columns.append(np.concatenate([force, np.cross([x, y, 0.0], force)]))
    return np.array(columns).T


def _random_wrenches(generators: np.ndarray, count: int, seed: int) -> np.ndarray:
    """Wrenches near the cone: sparse positive combinations plus perturbations of all sizes."""
    rng = np.random.default_rng(seed)
    weights = rng.exponential(size=(generators.shape[1], count))
    weights *= rng.random(size=weights.shape) < 0.4
    inside = (generators @ weights).T
    scale = np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]) * rng.choice([0.01, 0.1, 0.5], size=(count, 1))
    return inside + rng.normal(size=(count, 6)) * scale * np.linalg.norm(inside, axis=1)[:, None]


def test_closed_form_equals_the_minkowski_sum_of_corner_pyramids_on_random_wrenches():
    """On 10,000 random wrenches, the closed form and cddlib's facets of the sum agree."""
    pyramid_mu = MU / math.sqrt(2.0)
    generators = _corner_pyramid_generators(pyramid_mu)
    reference = compute_halfspaces_with_cdd(generators)
    closed_form = compute_rectangle_halfspaces(HALF_LENGTH, HALF_WIDTH, pyramid_mu)
    wrenches = _random_wrenches(generators, 10_000, seed=3)
    reference_slack = (wrenches @ reference.T).max(axis=1)
    closed_slack = (wrenches @ closed_form.T).max(axis=1)
    clear = np.abs(reference_slack) > 1e-9 * np.linalg.norm(wrenches, axis=1)
    assert clear.sum() > 9_900
    inside = reference_slack[clear] <= 0.0
    assert 0.2 < inside.mean() < 0.8  # both answers are exercised
    assert np.array_equal(inside, closed_slack[clear] <= 0.0)


def test_closed_form_has_the_same_sixteen_facets_as_cdd():
    """cddlib finds exactly 16 facets, each one of the closed form's rows."""
    pyramid_mu = MU / math.sqrt(2.0)
    reference = compute_halfspaces_with_cdd(_corner_pyramid_generators(pyramid_mu))
    closed_form = compute_rectangle_halfspaces(HALF_LENGTH, HALF_WIDTH, pyramid_mu)
    assert reference.shape == closed_form.shape == (16, 6)
    assert np.allclose(np.max(reference @ closed_form.T, axis=1), 1.0, atol=1e-9, rtol=0.0)


def test_a_sign_error_in_tau_bounds_would_be_detected():
    """Swapping the ± inside τ_min and τ_max gives a different set on the same wrenches."""
    pyramid_mu = MU / math.sqrt(2.0)
    generators = _corner_pyramid_generators(pyramid_mu)
    wrenches = _random_wrenches(generators, 2_000, seed=5)
    closed_form = compute_rectangle_halfspaces(HALF_LENGTH, HALF_WIDTH, pyramid_mu)
    swapped = closed_form.copy()
    swapped[8:, 3:5] *= -1.0  # flip the sign of μ τ_x and μ τ_y in the τ_z rows
    assert np.any(
        ((wrenches @ closed_form.T).max(axis=1) <= 0) != ((wrenches @ swapped.T).max(axis=1) <= 0)
    )


def test_rays_satisfy_every_closed_form_facet():
    """Every generator of the rectangle's cone satisfies every closed-form facet to 1e-9."""
    rays = compute_rectangle_rays(HALF_LENGTH, HALF_WIDTH, MU)
    assert contains_all(compute_rectangle_halfspaces(HALF_LENGTH, HALF_WIDTH, MU), rays)


def test_rectangle_contact_uses_the_inner_pyramid_by_default():
    """Contact.rectangle with edges=None is the closed form with μ̃ = μ/√2, labelled inner."""
    contact = Contact.rectangle((0, 0, 0), (0, 0, 1), HALF_LENGTH, HALF_WIDTH, MU)
    cone = contact.wrench_cone()
    assert cone.approximation == "inner"
    expected = compute_rectangle_halfspaces(HALF_LENGTH, HALF_WIDTH, MU / math.sqrt(2.0))
    assert np.allclose(cone.halfspaces, expected, rtol=0.0, atol=1e-12)
    outer = contact.wrench_cone(approximation="outer")
    assert outer.approximation == "outer"
    assert np.allclose(
        outer.halfspaces,
        compute_rectangle_halfspaces(HALF_LENGTH, HALF_WIDTH, MU),
        rtol=0.0,
        atol=1e-12,
    )


def test_closed_form_matches_the_general_polygon_path():
    """A surface contact on the same four corners (geometry layer's facets) is the same cone."""
    rectangle = Contact.rectangle((0.3, -0.2, 0.0), (0, 0, 1), HALF_LENGTH, HALF_WIDTH, MU)
    polygon = Contact.surface(rectangle.points, (0, 0, 1), MU, tangent=(1, 0, 0))
    closed = rectangle.wrench_cone(point=(0, 0, 0))
    general = polygon.wrench_cone(point=(0, 0, 0))
    assert contains_all(closed.halfspaces, general.rays)
    assert contains_all(general.halfspaces, closed.rays)


@pytest.mark.parametrize(("half_length", "half_width"), [(0.0, 0.05), (0.1, 0.0), (-0.1, 0.05)])
def test_degenerate_rectangle_raises(half_length, half_width):
    """A zero or negative half-length or half-width raises ContactError naming it."""
    from poise.errors import ContactError

    with pytest.raises(ContactError, match="half_"):
        Contact.rectangle((0, 0, 0), (0, 0, 1), half_length, half_width, MU)
