"""Force capability: largest resisted force, and what limits it (contacts or joints)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import linprog

from poise import balance
from poise.contact import Contact, Stance, compute_friction_pyramid
from poise.contact.kinematics import build_stance_kinematics
from poise.errors import ShapeError
from poise.model import build_mannequin

MASS = 10.0  # [kg]
WEIGHT = MASS * 9.81  # [N]
HALF = 0.1  # [m]
COM = np.array([0.0, 0.0, 0.2])
NAMES = ("front_left", "back_left", "back_right", "front_right")
CORNERS = [(HALF, HALF), (-HALF, HALF), (-HALF, -HALF), (HALF, -HALF)]


def _box(mu: float, **options) -> Stance:
    return Stance(
        [
            Contact.point((x, y, 0.0), (0, 0, 1), mu, name=name, **options)
            for name, (x, y) in zip(NAMES, CORNERS, strict=True)
        ]
    )


def _independent_capability(stance: Stance, point, direction, approximation="inner") -> float:
    """LP written here: max s with Σ f_k = m e_z·g − s d and moments balanced about the CoM."""
    columns = []
    for contact in stance.contacts:
        rays = compute_friction_pyramid(contact.mu, 4, approximation).rays  # contact axes
        world = contact.frame.rotation @ rays
        for position in contact.points:
            for ray in world.T:
                columns.append(np.concatenate([ray, np.cross(position - COM, ray)]))
    generators = np.array(columns).T
    heading = np.asarray(direction, float) / np.linalg.norm(direction)
    external = np.concatenate([heading, np.cross(np.asarray(point) - COM, heading)])
    matrix = np.hstack([generators, external[:, None]])
    target = np.array([0.0, 0.0, WEIGHT, 0.0, 0.0, 0.0])
    cost = np.zeros(matrix.shape[1])
    cost[-1] = -1.0
    result = linprog(cost, A_eq=matrix, b_eq=target, bounds=(0, None), method="highs")
    if result.status == 3:
        return float("inf")
    assert result.status == 0
    return float(result.x[-1])


def test_tipping_force_is_weight_times_lever_over_height():
    """A horizontal push at height h tips the box at m g · a / h when friction is ample."""
    height = 0.5
    result = balance.max_external_force(_box(2.0), MASS, COM, (0.0, 0.0, height), (1.0, 0.0, 0.0))
    assert result.magnitude == pytest.approx(WEIGHT * HALF / height, rel=1e-9)
    assert {(f.name, f.reason) for f in result.limiting} == {
        ("back_left", "lifts off"),
        ("back_right", "lifts off"),
    }


def test_sliding_force_is_mu_times_weight():
    """With little friction the box slides at μ m g (outer pyramid), μ m g / √2 (inner)."""
    mu, point, direction = 0.1, (0.0, 0.0, 0.5), (1.0, 0.0, 0.0)
    outer = balance.max_external_force(_box(mu), MASS, COM, point, direction, approximation="outer")
    inner = balance.max_external_force(_box(mu), MASS, COM, point, direction)
    assert outer.magnitude == pytest.approx(mu * WEIGHT, rel=1e-9)
    assert inner.magnitude == pytest.approx(mu * WEIGHT / np.sqrt(2.0), rel=1e-9)
    assert {f.reason for f in outer.limiting} == {"slips"} and len(outer.limiting) == 4


def test_frictionless_stance_has_no_horizontal_capability():
    """Without friction no horizontal force is resisted, whatever the point."""
    result = balance.max_external_force(_box(0.0), MASS, COM, (0.05, 0.0, 0.3), (0.0, 1.0, 0.0))
    assert result.magnitude == 0.0 and result.feasible


def test_capability_matches_an_independent_lp():
    """Random points and directions on a tilted stance give the independent LP's answer."""
    stance = Stance(
        [
            Contact.point((0.2, 0.1, 0.0), (0, 0, 1), 0.5, name="a"),
            Contact.point((-0.2, 0.15, 0.05), (0.1, 0, 1), 0.7, name="b"),
            Contact.point((-0.1, -0.2, 0.0), (0, 0.2, 1), 0.4, name="c"),
            Contact.point((0.15, -0.15, 0.1), (-0.3, 0, 1), 0.9, name="d"),
        ]
    )
    rng = np.random.default_rng(7)
    for _ in range(25):
        point = rng.uniform([-0.2, -0.2, 0.0], [0.2, 0.2, 0.8])
        direction = rng.normal(size=3)
        ours = balance.max_external_force(stance, MASS, COM, point, direction).magnitude
        theirs = _independent_capability(stance, point, direction)
        if np.isinf(theirs):
            assert np.isinf(ours)
        else:
            assert ours == pytest.approx(theirs, rel=1e-8, abs=1e-8)


def test_normal_force_bound_limits_a_downward_push():
    """Pressing down on a box whose contacts bear at most F_max each stops at 4 F_max − m g."""
    bound = 40.0  # [N]
    result = balance.max_external_force(
        _box(1.0, max_normal_force=bound), MASS, COM, (0.0, 0.0, 0.3), (0.0, 0.0, -1.0)
    )
    assert result.magnitude == pytest.approx(4 * bound - WEIGHT, rel=1e-7)
    assert {f.reason for f in result.limiting} == {"maximum normal force"}


def test_zero_direction_is_refused():
    """A zero direction raises ShapeError naming direction."""
    with pytest.raises(ShapeError, match="direction"):
        balance.max_external_force(_box(1.0), MASS, COM, (0, 0, 0.3), (0, 0, 0))


# ------------------------------------------------------------------ mannequin


SEATED_SITES = ("l_sole", "r_sole", "l_ischial", "r_ischial", "l_thigh_back", "r_thigh_back")


@pytest.fixture(scope="module")
def seated():
    mannequin = build_mannequin(1.75, 75.0)
    q = mannequin.posture("sitting")
    stance = Stance([Contact.at_site(mannequin, site, 0.6) for site in SEATED_SITES])
    return mannequin, q, stance


def _independent_joint_lp(mannequin, q, stance, frame, direction, limits):
    """Static LP built here from Pinocchio: G(q) = Σ J_kᵀ f_k + J_hᵀ s d + [0; τ], |τ| ≤ limits."""
    model, data = mannequin.model, mannequin.model.createData()
    placed = build_stance_kinematics(mannequin, q, stance).stance
    pin.framesForwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)

    def point_jacobian(frame_name, point):
        frame_id = model.getFrameId(frame_name)
        jacobian = pin.getFrameJacobian(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)
        offset = point - data.oMf[frame_id].translation
        skew = np.array(
            [[0, -offset[2], offset[1]], [offset[2], 0, -offset[0]], [-offset[1], offset[0], 0]]
        )
        return jacobian[:3] - skew @ jacobian[3:]

    columns = []
    for original, contact in zip(stance.contacts, placed.contacts, strict=True):
        rays = contact.frame.rotation @ compute_friction_pyramid(contact.mu, 4, "inner").rays
        for position in contact.points:
            jacobian = point_jacobian(original.body_frame, position)
            columns.extend(jacobian.T @ ray for ray in rays.T)
    hand_frame = mannequin.contact_sites[frame].frame
    hand = data.oMf[model.getFrameId(hand_frame)].translation.copy()
    force_column = point_jacobian(hand_frame, hand).T @ np.asarray(direction, float)
    matrix = np.column_stack([*columns, force_column])
    gravity = pin.computeGeneralizedGravity(model, data, q)
    count = matrix.shape[1]
    cost = np.zeros(count)
    cost[-1] = -1.0
    free = matrix[:6]
    joints = matrix[6:]
    result = linprog(
        cost,
        A_eq=free,
        b_eq=gravity[:6],
        A_ub=np.vstack([joints, -joints]),
        b_ub=np.concatenate([gravity[6:] + limits, limits - gravity[6:]]),
        bounds=(0, None),
        method="highs",
    )
    assert result.status == 0
    return float(result.x[-1])


def test_joint_torque_limits_a_downward_push_on_the_hand(seated):
    """Seated, pressing the right hand down is limited by a named joint (independent LP agrees)."""
    mannequin, q, stance = seated
    direction = (0.0, 0.0, -1.0)
    result = balance.compute_force_capability(mannequin, q, stance, "r_grasp", direction)
    limits = np.array([joint.max_torque for joint in mannequin.joints])
    expected = _independent_joint_lp(mannequin, q, stance, "r_grasp", direction, limits)
    assert result.magnitude == pytest.approx(expected, rel=1e-8)
    assert result.limiting and all(f.kind == "joint" for f in result.limiting)
    names = [joint.name for joint in mannequin.joints]
    for factor in result.limiting:
        relaxed = limits.copy()
        relaxed[names.index(factor.name)] = 1e6
        larger = _independent_joint_lp(mannequin, q, stance, "r_grasp", direction, relaxed)
        assert larger > expected * (1 + 1e-6)
    contacts_only = balance.max_external_force(
        build_stance_kinematics(mannequin, q, stance).stance,
        mannequin.mass,
        pin.centerOfMass(mannequin.model, mannequin.model.createData(), q),
        result.point,
        direction,
    )
    assert contacts_only.magnitude > result.magnitude


def test_strong_joints_leave_the_contacts_limiting(seated):
    """With very large torque limits the capability is the contacts-only one, naming contacts."""
    mannequin, q, stance = seated
    direction = (-1.0, 0.0, 0.0)
    strong = np.full(mannequin.nv - 6, 1e6)
    result = balance.compute_force_capability(
        mannequin, q, stance, "r_grasp", direction, torque_limits=strong
    )
    contacts_only = balance.max_external_force(
        build_stance_kinematics(mannequin, q, stance).stance,
        mannequin.mass,
        pin.centerOfMass(mannequin.model, mannequin.model.createData(), q),
        result.point,
        direction,
    )
    assert result.magnitude == pytest.approx(contacts_only.magnitude, rel=1e-8)
    assert result.limiting and all(f.kind == "contact" for f in result.limiting)


def test_scenario_force_queries_reach_the_json_report(tmp_path, capsys):
    """`poise analyze --json` answers each max_force query with magnitude and limiting contacts."""
    import json

    from poise.cli.main import main

    path = tmp_path / "pushed_box.yaml"
    corners = "\n".join(
        f"  - {{type: point, position: [{x}, {y}, 0.0], normal: [0, 0, 1], mu: 2.0}}"
        for x, y in CORNERS
    )
    path.write_text(
        f"version: 1\nbody: {{mass: {MASS}, com: [0.0, 0.0, 0.2]}}\ncontacts:\n{corners}\n"
        "queries:\n  max_force:\n"
        "    - {point: [0.0, 0.0, 0.5], direction: [1, 0, 0]}\n"
        "    - {point: [0.0, 0.0, 0.5], direction: [0, 0, -1]}\n",
        encoding="utf-8",
    )
    assert main(["analyze", str(path), "--json"]) == 0
    answers = json.loads(capsys.readouterr().out)["max_force"]
    assert answers[0]["magnitude"] == pytest.approx(WEIGHT * HALF / 0.5, rel=1e-9)
    assert {item["name"] for item in answers[0]["limiting"]} == {"contacts[1]", "contacts[2]"}
    assert answers[1]["magnitude"] is None and answers[1]["unbounded"] is True


def test_scenario_query_without_direction_names_the_field(tmp_path):
    """A max_force query without direction raises ScenarioError naming queries.max_force[0]."""
    from poise.errors import ScenarioError
    from poise.scenario.load import load_scenario

    path = tmp_path / "bad.yaml"
    path.write_text(
        "version: 1\nbody: {mass: 10.0, com: [0, 0, 0.2]}\ncontacts:\n"
        "  - {type: point, position: [0, 0, 0], normal: [0, 0, 1], mu: 0.5}\n"
        "queries:\n  max_force: [{point: [0, 0, 0.5]}]\n",
        encoding="utf-8",
    )
    with pytest.raises(ScenarioError, match=r"queries\.max_force\[0\]\.direction"):
        load_scenario(path)


def test_seated_scenario_site_query_names_a_joint(tmp_path, capsys):
    """A mannequin scenario's site query reports the joint that limits the push."""
    import json

    from poise.cli.main import main

    path = tmp_path / "seated.yaml"
    sites = "\n".join(f"  - {{type: site, site: {site}, mu: 0.6}}" for site in SEATED_SITES)
    path.write_text(
        "version: 1\nbody: {mannequin: {stature: 1.75, mass: 75.0}, posture: sitting}\n"
        f"contacts:\n{sites}\n"
        "queries:\n  max_force: [{site: r_grasp, direction: [0, 0, -1]}]\n",
        encoding="utf-8",
    )
    assert main(["analyze", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    answer = report["max_force"][0]
    assert answer["magnitude"] > 0.0
    assert answer["limiting"] and all(item["kind"] == "joint" for item in answer["limiting"])
    assert "body_metric_residual_radius" in report
