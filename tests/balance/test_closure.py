"""Form and force closure by LP, with their certificates (§3.6, eq. 3.39–3.43)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from scipy.spatial.transform import Rotation

from poise import balance
from poise.contact import Contact, Stance
from poise.errors import ContactError

FACES = [(axis, sign) for axis in range(3) for sign in (1.0, -1.0)]
QUADRANTS = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]


def _box_contacts(halves, shares, rotation, translation):
    """Four frictionless contacts per face of a box, one per quadrant of the face."""
    contacts = []
    shares_iter = iter(shares)
    for axis, sign in FACES:
        others = [index for index in range(3) if index != axis]
        for first, second in QUADRANTS:
            local = np.zeros(3)
            local[axis] = sign * halves[axis]
            local[others[0]] = first * next(shares_iter) * halves[others[0]]
            local[others[1]] = second * next(shares_iter) * halves[others[1]]
            normal = np.zeros(3)
            normal[axis] = -sign  # from the environment into the box
            contacts.append(Contact.frictionless(rotation @ local + translation, rotation @ normal))
    return Stance(contacts)


def _is_in_cone(generators: np.ndarray, wrench: np.ndarray) -> bool:
    """Independent feasibility LP: is ``wrench`` a non-negative combination of columns?"""
    result = linprog(
        np.zeros(generators.shape[1]),
        A_eq=generators,
        b_eq=wrench,
        bounds=(0, None),
        method="highs",
    )
    return bool(result.status == 0)


@settings(max_examples=25)
@given(
    halves=st.lists(st.floats(0.05, 0.5), min_size=3, max_size=3),
    shares=st.lists(st.floats(0.1, 0.9), min_size=48, max_size=48),
    angles=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    translation=st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
)
def test_well_spread_frictionless_contacts_close_a_box(halves, shares, angles, translation):
    """One frictionless contact per quadrant of every face of a box gives form and force closure."""
    rotation = Rotation.from_euler("xyz", angles).as_matrix()
    stance = _box_contacts(halves, shares, rotation, np.array(translation))
    form = balance.form_closure(stance)
    force = balance.force_closure(stance)
    assert form.holds and force.holds
    generators = balance.compute_normal_generators(stance, form.point)
    assert np.all(form.multipliers > 0.0)
    np.testing.assert_allclose(generators @ form.multipliers, 0.0, atol=1e-8)


@settings(max_examples=30)
@given(
    points=st.lists(st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)), min_size=1, max_size=6),
    mu=st.floats(0.0, 2.0),
    height=st.floats(-1.0, 1.0),
)
def test_a_planar_stance_on_the_ground_never_closes(points, mu, height):
    """Contacts on one horizontal plane never give closure; the certificate is checked by LP."""
    stance = Stance([Contact.point((x, y, height), (0, 0, 1), mu) for x, y in points])
    force = balance.force_closure(stance)
    form = balance.form_closure(stance)
    assert not force.holds and not form.holds
    generators = stance.compute_generators(force.point).wrench_generators
    assert np.min(generators.T @ force.certificate) >= -1e-9
    assert not _is_in_cone(generators, -force.certificate)
    normals = balance.compute_normal_generators(stance, form.point)
    assert np.min(normals.T @ form.certificate) >= -1e-9
    assert np.linalg.norm(form.certificate) == pytest.approx(1.0, rel=1e-12)


def test_box_on_the_ground_escapes_upward():
    """A box on four frictional points cannot resist an upward pull: the certificate lifts it."""
    stance = Stance(
        [
            Contact.point((x, y, 0.0), (0, 0, 1), 0.6)
            for x, y in [(1, 1), (-1, 1), (-1, -1), (1, -1)]
        ]
    )
    result = balance.force_closure(stance, point=(0.0, 0.0, 0.0))
    assert not result.holds
    assert result.certificate_kind == "unresisted wrench"
    assert result.certificate[2] > 0.0  # an upward force component
    data = result.to_dict()
    assert data["holds"] is False and data["certificate"]["kind"] == "unresisted wrench"


def test_seven_frictionless_contacts_can_close_but_six_cannot():
    """Form closure needs at least seven frictionless contacts in 3-D (rank and positivity)."""
    stance = _box_contacts([0.2, 0.3, 0.4], [0.5] * 48, np.eye(3), np.zeros(3))
    six = Stance(stance.contacts[::4])  # one contact per face
    assert balance.form_closure(stance).holds
    result = balance.form_closure(six)
    assert not result.holds
    normals = balance.compute_normal_generators(six, result.point)
    assert np.min(normals.T @ result.certificate) >= -1e-9


def test_closure_rejects_what_is_not_a_stance():
    """A list of contacts instead of a Stance raises ContactError naming the argument."""
    with pytest.raises(ContactError, match=r"stance must be a poise\.contact\.Stance"):
        balance.force_closure([Contact.point((0, 0, 0), (0, 0, 1), 0.5)])
