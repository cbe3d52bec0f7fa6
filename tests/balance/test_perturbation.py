"""Stability against a perturbation polytope and the Zhu 2003 scaling (3.44)."""

from __future__ import annotations

import numpy as np
import pytest
from balance_reference import compute_cdd_scaling
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from poise import balance
from poise.contact import Contact, Stance
from poise.errors import ShapeError

MASS = 20.0  # [kg]
WEIGHT = MASS * 9.81  # [N]
HALF = 0.1  # [m], half side of the square of contacts


def _box(mu: float) -> Stance:
    corners = [(HALF, HALF), (-HALF, HALF), (-HALF, -HALF), (HALF, -HALF)]
    return Stance([Contact.point((x, y, 0.0), (0, 0, 1), mu) for x, y in corners])


def _inside(generators: np.ndarray, wrench: np.ndarray) -> bool:
    """Independent feasibility LP on the stance's generators."""
    result = linprog(
        np.zeros(generators.shape[1]),
        A_eq=generators,
        b_eq=wrench,
        bounds=(0, None),
        method="highs",
    )
    return bool(result.status == 0)


def _bisect_scaling(generators, wrench, vertices, high=1e3, steps=60) -> float:
    """Largest α with every w0 + α v_j inside, by bisection on membership."""
    low = 0.0
    for _ in range(steps):
        middle = 0.5 * (low + high)
        if all(_inside(generators, wrench + middle * vertex) for vertex in vertices):
            low = middle
        else:
            high = middle
    return low


def test_scaling_of_horizontal_pushes_is_the_tipping_or_sliding_limit():
    """±F along x at height h scales to min(m g a / (F h), μ m g / F) (outer pyramid)."""
    height, force = 0.5, 10.0
    point = np.array([0.0, 0.0, height])
    wrench = np.array([0.0, 0.0, WEIGHT, 0.0, 0.0, 0.0])
    vertices = np.array([[force, 0, 0, 0, 0, 0], [-force, 0, 0, 0, 0, 0]], dtype=float)
    for mu in (0.1, 1.5):
        scaling = balance.perturbation_scaling(
            _box(mu), wrench, vertices, point, approximation="outer"
        )
        expected = min(WEIGHT * HALF / (force * height), mu * WEIGHT / force)
        assert scaling == pytest.approx(expected, rel=1e-7)


def test_scaling_matches_bisection_on_a_random_polytope():
    """One ray shot per vertex gives the same scaling as bisection on membership.

    Bisection on HiGHS feasibility (primal tolerance 1e-7 on rows of ~200 N) agrees to
    ~1e-9; cddlib's exact facets give the scaling in closed form, to round-off.
    """
    stance = _box(0.6)
    point = np.array([0.02, -0.01, 0.4])
    wrench = np.array([0.0, 0.0, WEIGHT, 0.0, 0.0, 0.0])
    rng = np.random.default_rng(3)
    vertices = rng.normal(scale=[8, 8, 8, 1, 1, 1], size=(10, 6))
    result = balance.compute_perturbation_scaling(stance, wrench, vertices, point)
    generators = stance.compute_generators(point).wrench_generators
    expected = _bisect_scaling(generators, wrench, vertices)
    assert result.scaling == pytest.approx(expected, rel=1e-8)
    assert result.scaling == pytest.approx(
        compute_cdd_scaling(generators, wrench, vertices), rel=1e-11
    )
    limiting = vertices[result.limiting_vertex]
    assert not _inside(generators, wrench + 1.001 * result.scaling * limiting)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(min_value=0, max_value=2**31 - 1),
    mu=st.floats(0.05, 2.0),
    com_xy=st.tuples(st.floats(-0.09, 0.09), st.floats(-0.09, 0.09)),
    height=st.floats(0.1, 1.2),
    count=st.integers(min_value=1, max_value=12),
)
def test_scaling_is_cddlibs_closed_form_for_any_polytope(seed, mu, com_xy, height, count):
    """Random μ, CoM, moment origin and perturbation vertices: the scaling is the least
    −a·w0 / a·v over cddlib's facets a and vertices v, to 1e-9."""
    rng = np.random.default_rng(seed)
    stance = _box(mu)
    com = np.array([com_xy[0], com_xy[1], height])
    point = com + rng.uniform(-0.3, 0.3, size=3)
    force = np.array([0.0, 0.0, WEIGHT])
    wrench = np.concatenate([force, np.cross(com - point, force)])
    vertices = rng.normal(scale=[8, 8, 8, 1, 1, 1], size=(count, 6))
    result = balance.compute_perturbation_scaling(stance, wrench, vertices, point)
    generators = stance.compute_generators(point).wrench_generators
    expected = compute_cdd_scaling(generators, wrench, vertices)
    assert result.contains_wrench
    assert result.scaling == pytest.approx(expected, rel=1e-9)
    assert result.stable == (expected >= 1.0) or abs(expected - 1.0) < 1e-9


def test_stability_is_a_scaling_of_at_least_one():
    """The stance is stable against the polytope exactly when the scaling reaches 1."""
    stance = _box(0.6)
    point = np.array([0.0, 0.0, 0.4])
    wrench = np.array([0.0, 0.0, WEIGHT, 0.0, 0.0, 0.0])
    small = np.array([[1.0, 0, 0, 0, 0, 0], [-1.0, 0, 0, 0, 0, 0]])
    assert balance.is_stable_against_perturbations(stance, wrench, small, point)
    assert not balance.is_stable_against_perturbations(stance, wrench, 1e3 * small, point)


def test_unbalanced_equilibrium_scales_to_zero():
    """An equilibrium wrench outside the contact wrench cone gives scaling 0, not stable."""
    point = np.array([0.0, 0.0, 0.4])
    wrench = np.array([0.0, 0.0, WEIGHT, 0.0, -WEIGHT * 0.3, 0.0])  # CoM 0.3 m ahead
    vertices = np.array([[1.0, 0, 0, 0, 0, 0]])
    result = balance.compute_perturbation_scaling(_box(0.6), wrench, vertices, point)
    assert result.scaling == 0.0 and not result.contains_wrench and not result.stable


def test_vertices_of_the_wrong_shape_are_refused():
    """Vertices given as 3-vectors raise ShapeError naming perturbation_vertices."""
    with pytest.raises(ShapeError, match="perturbation_vertices"):
        balance.perturbation_scaling(_box(0.5), np.zeros(6), [[1.0, 0.0, 0.0]], np.zeros(3))


SCENARIO = """
version: 1
body: {mass: 20.0, com: [0.0, 0.0, 0.2]}
contacts:
  - {type: point, position: [0.1, 0.1, 0.0], normal: [0, 0, 1], mu: 1.5}
  - {type: point, position: [-0.1, 0.1, 0.0], normal: [0, 0, 1], mu: 1.5}
  - {type: point, position: [-0.1, -0.1, 0.0], normal: [0, 0, 1], mu: 1.5}
  - {type: point, position: [0.1, -0.1, 0.0], normal: [0, 0, 1], mu: 1.5}
friction: {model: pyramid, edges: 4, approximation: outer}
perturbations:
  point: [0.0, 0.0, 0.5]
  vertices: [[10, 0, 0, 0, 0, 0], [-10, 0, 0, 0, 0, 0]]
"""


def test_scenario_perturbations_reach_the_json_report(tmp_path, capsys):
    """`poise analyze --json` reports the Zhu scaling of the scenario's perturbation set."""
    import json

    from poise.cli.main import main

    path = tmp_path / "pushed_box.yaml"
    path.write_text(SCENARIO, encoding="utf-8")
    assert main(["analyze", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    expected = min(WEIGHT * HALF / (10.0 * 0.5), 1.5 * WEIGHT / 10.0)
    assert report["perturbation_scaling"]["scaling"] == pytest.approx(expected, rel=1e-7)
    assert report["perturbation_scaling"]["stable"] is True
    assert report["force_closure"]["holds"] is False
    assert report["form_closure"]["certificate"]["kind"] == "escaping twist"
    assert report["residual_radius"]["length_scale"] == 1.0
    assert report["residual_radius"]["point"] == [0.0, 0.0, 0.2]
    assert report["invariant_residual_radius"]["radius"] > 0.0


def test_scenario_perturbation_vertex_of_five_numbers_names_the_field(tmp_path):
    """A vertex with five components raises ScenarioError naming perturbations.vertices[1]."""
    from poise.errors import ScenarioError
    from poise.scenario.load import load_scenario

    path = tmp_path / "bad.yaml"
    path.write_text(SCENARIO.replace("[-10, 0, 0, 0, 0, 0]", "[-10, 0, 0, 0, 0]"), encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"perturbations\.vertices\[1\]"):
        load_scenario(path)
