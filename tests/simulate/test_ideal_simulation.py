"""The ideal engine: exact free fall, quiet standing at rest, events, divergence, records."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "control"))

from humanoid_model import build_humanoid

from poise.control.controller import WholeBodyController
from poise.control.tasks.posture_task import PostureTask
from poise.errors import DataError, ShapeError, SimulationError
from poise.simulate.ideal import integrate_ideal
from poise.simulate.record import load_record
from poise.simulate.simulator import simulate

TIME_STEP = 1e-3  # [s]
GRAVITY = 9.81  # [m/s²]


@pytest.fixture(scope="module")
def humanoid():
    """The sample humanoid on two rectangular feet (tests/control/humanoid_model.py)."""
    return build_humanoid()


def _standing(humanoid) -> WholeBodyController:
    return WholeBodyController(
        humanoid.model, [PostureTask(humanoid.configuration)], humanoid.contacts
    )


def test_integration_keeps_the_quaternion_unit_and_matches_semi_implicit_euler(humanoid):
    """One step: ν' = ν + Δt ν̇ and q' = q ⊕ Δt ν'; the free-flyer quaternion stays unit."""
    model = humanoid.model
    rng = np.random.default_rng(1)
    v, a = rng.standard_normal(model.nv), rng.standard_normal(model.nv)
    q, v_next = integrate_ideal(model, humanoid.configuration, v, a, 0.01)
    np.testing.assert_allclose(v_next, v + 0.01 * a)
    np.testing.assert_allclose(pin.difference(model, humanoid.configuration, q), 0.01 * v_next)
    assert np.linalg.norm(q[3:7]) == pytest.approx(1.0, abs=1e-12)


def test_body_without_contacts_falls_as_the_closed_form_says(humanoid):
    """No contact, no task: the CoM follows semi-implicit Euler of g, z_n = z_0 − g Δt² n(n+1)/2."""
    controller = WholeBodyController(humanoid.model)
    steps = 200
    result = simulate(
        controller,
        humanoid.configuration,
        duration=steps * TIME_STEP,
        time_step=TIME_STEP,
        record_period=None,
    )
    drop = result.record.com[:, 2] - result.record.com[0, 2]
    n = np.arange(result.record.samples)
    np.testing.assert_allclose(drop, -GRAVITY * TIME_STEP**2 * n * (n + 1) / 2, atol=1e-6)
    assert np.all(np.isnan(result.record.cop))  # nothing presses on the ground


def test_quiet_standing_stays_put_with_cop_equal_to_zmp(humanoid):
    """1 s of quiet standing: CoM fixed, CoP = ZMP = CoM projection, no event, no relaxed step."""
    result = simulate(_standing(humanoid), humanoid.configuration, duration=1.0)
    record = result.record
    com = record.com
    np.testing.assert_allclose(com, np.repeat(com[:1], len(com), axis=0), atol=1e-6)
    np.testing.assert_allclose(record.cop, record.zmp, atol=1e-6)
    np.testing.assert_allclose(record.cop[:, :2], com[:, :2], atol=1e-5)
    assert result.events == ()
    assert result.qp_failures == 0
    assert result.max_slip < 1e-9
    assert set(record.qp_status) == {"solved"}
    assert np.all(record.com_margin > 0.0)


def test_released_foot_gives_a_lift_off_event():
    """Removing the left foot with a 0.1 s ramp lists a lift-off of 'left_foot' during the ramp."""
    humanoid = build_humanoid(foot_half_length=0.2, foot_half_width=0.3)
    controller = _standing(humanoid)
    controller.remove_contact("left_foot", time=0.0, ramp_duration=0.1)
    result = simulate(controller, humanoid.configuration, duration=0.2)
    lift_offs = [event for event in result.events if event.kind == "lift_off"]
    assert len(lift_offs) == 1
    assert "left_foot" in lift_offs[0].detail
    assert 0.0 < lift_offs[0].time <= 0.1 + TIME_STEP
    assert "left_foot" in result.record.contact_wrenches
    np.testing.assert_array_equal(result.record.contact_wrenches["left_foot"][-1], np.zeros(6))


def test_body_let_go_falls_and_the_simulation_stops(humanoid):
    """Without contacts the CoM drops below half its height: a 'fall' event ends the run early."""
    controller = WholeBodyController(humanoid.model)
    result = simulate(controller, humanoid.configuration, duration=1.0, stop_on_fall=True)
    falls = [event for event in result.events if event.kind == "fall"]
    assert len(falls) == 1
    height = result.record.com[0, 2]
    expected = np.sqrt(2 * 0.5 * height / GRAVITY)  # [s] time to fall half the height
    assert falls[0].time == pytest.approx(expected, abs=2 * TIME_STEP)
    assert result.duration == pytest.approx(falls[0].time)


def test_divergent_or_bad_input_raises_simulation_error(humanoid):
    """A runaway state raises SimulationError with the time; a non-finite start is named."""
    controller = _standing(humanoid)
    velocity = np.zeros(humanoid.model.nv)
    velocity[10] = 1e3
    with pytest.raises(SimulationError, match=r"diverged at t = 0.0000 s: velocity coordinate 10"):
        simulate(controller, humanoid.configuration, velocity, duration=0.1)
    for field, index, value in (("v", 3, np.nan), ("v", 20, -np.inf), ("q", 12, np.inf)):
        q, v = humanoid.configuration.copy(), np.zeros(humanoid.model.nv)
        (q if field == "q" else v)[index] = value
        name = "configuration" if field == "q" else "velocity"
        with pytest.raises(ShapeError, match=rf"{name} must be finite, got .* at index {index}"):
            simulate(controller, q, v, duration=0.1)
    with pytest.raises(SimulationError, match="time_step must be in"):
        simulate(controller, humanoid.configuration, duration=0.1, time_step=0.5)
    with pytest.raises(SimulationError, match="engine must be one of"):
        simulate(controller, humanoid.configuration, duration=0.1, engine="bullet")


def test_record_round_trips_through_npz_and_json_and_writes_csv(humanoid, tmp_path):
    """Saved records load back equal (NPZ, JSON); the CSV has one column per scalar."""
    result = simulate(_standing(humanoid), humanoid.configuration, duration=0.05)
    record = result.record
    for suffix in (".npz", ".json"):
        loaded = load_record(record.save(tmp_path / f"record{suffix}"))
        np.testing.assert_array_equal(loaded.configuration, record.configuration)
        np.testing.assert_array_equal(
            loaded.contact_wrenches["right_foot"], record.contact_wrenches["right_foot"]
        )
        assert loaded.qp_status == record.qp_status
    lines = (record.save(tmp_path / "record.csv")).read_text().splitlines()
    header = lines[0].split(",")
    model = humanoid.model
    assert len(header) == 1 + model.nq + model.nv + (model.nv - 6) + 9 + 2 * 6 + 2 + 1
    assert len(lines) == record.samples + 1
    with pytest.raises(DataError, match="path must end in one of"):
        record.save(tmp_path / "record.txt")
