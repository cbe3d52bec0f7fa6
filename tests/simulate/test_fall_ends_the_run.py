"""A body that has left balance falls: its QP failure or divergence ends the run as a result."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from poise.errors import SimulationError, SolverError
from poise.model import build_mannequin
from poise.simulate.engines.base import EngineStep
from poise.simulate.engines.pinocchio import PinocchioEngine
from poise.simulate.push_recovery import assess_recovery, build_push_recovery
from poise.simulate.simulator import simulate

TIME_STEP = 2e-3  # [s]
DURATION = 0.05  # [s]
FAILING_STEP = 3  # [-] the controller step (or engine step) that fails
LEAN = 1.2  # [rad] trunk pitched forward at the hips, legs vertical, soles flat


@pytest.fixture(scope="module")
def mannequin():
    """The standard 1.75 m, 75 kg mannequin."""
    return build_mannequin(1.75, 75.0, "male")


def _leaning(mannequin) -> np.ndarray:
    """Return the standing pose bent at the hips: CoM beyond the toes, soles in place."""
    model = mannequin.model
    data = model.createData()
    standing = np.array(mannequin.posture("standing"), dtype=float)
    pin.framesForwardKinematics(model, data, standing)
    sole = model.getFrameId("l_sole")
    target = data.oMf[sole].translation.copy()
    q = standing.copy()
    base = pin.Quaternion(standing[3:7]).matrix()
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, LEAN, 0.0) @ base).coeffs()
    for side in ("l", "r"):
        q[model.joints[model.getJointId(f"{side}_hip_flexion")].idx_q] += LEAN
        q[model.joints[model.getJointId(f"{side}_shoulder_flexion")].idx_q] += 1.5
    pin.framesForwardKinematics(model, data, q)
    q[:3] += target - data.oMf[sole].translation
    return q


def _failing_controller(setup, failing_time: float):
    """Return the setup's controller whose QP fails from ``failing_time`` [s] on."""
    controller = setup.controller
    step = controller.step

    def failing_step(q, v, time):
        if time >= failing_time - 1e-9:
            raise SolverError("QP failed (status: primal infeasible) and so did its relaxation")
        return step(q, v, time)

    controller.step = failing_step  # the instance only
    return controller


class DivergingEngine(PinocchioEngine):
    """The Pinocchio engine whose state blows up from its ``FAILING_STEP``-th step on."""

    steps = 0

    def step(self, torque, time_step, external_wrenches=None):  # type: ignore[override]
        """Step, then return an infinite velocity once ``FAILING_STEP`` steps were taken."""
        result = super().step(torque, time_step, external_wrenches=external_wrenches)
        self.steps += 1
        if self.steps < FAILING_STEP:
            return result
        return EngineStep(result.time, result.q, np.full_like(result.v, np.inf), result.contacts)


def test_a_qp_failure_after_leaving_balance_ends_the_ideal_run_with_its_record(mannequin):
    """Ideal engine, CoM beyond the toes: a QP failure is a counted qp_failure event."""
    setup = build_push_recovery(mannequin, duration=DURATION)
    failing_time = FAILING_STEP * TIME_STEP
    controller = _failing_controller(setup, failing_time)
    result = simulate(
        controller, _leaning(mannequin), duration=DURATION, time_step=TIME_STEP, record_period=None
    )
    failure = result.events[-1]
    assert failure.kind == "qp_failure"
    assert failure.time == pytest.approx(failing_time)
    assert "outside the support polygon" in failure.detail
    assert "so did its relaxation" in failure.detail
    relaxed = sum(event.kind == "qp_relaxed" for event in result.events)
    assert result.qp_failures == relaxed + 1
    assert result.record.time[-1] == pytest.approx(failing_time - TIME_STEP)
    assert result.record.com_margin[0] < 0.0
    summary = result.summary()
    assert summary["events"][-1]["kind"] == "qp_failure"
    assert summary["qp_failures"] == result.qp_failures
    assert not assess_recovery(0.0, result).recovered


def test_a_qp_failure_of_a_standing_body_still_raises(mannequin):
    """Ideal engine, upright standing (CoM inside its soles): the QP failure is an error."""
    setup = build_push_recovery(mannequin, duration=DURATION)
    controller = _failing_controller(setup, FAILING_STEP * TIME_STEP)
    with pytest.raises(SimulationError, match=r"controller failed at t = 0\.0060 s: QP failed"):
        simulate(controller, setup.configuration, duration=DURATION, time_step=TIME_STEP)


def test_a_divergence_after_leaving_balance_is_a_fall_on_the_pinocchio_engine(mannequin):
    """Pinocchio engine, CoM beyond the toes: a diverging state ends the run at a fall event."""
    setup = build_push_recovery(mannequin, duration=DURATION)
    result = simulate(
        setup.controller,
        _leaning(mannequin),
        duration=DURATION,
        time_step=TIME_STEP,
        engine=DivergingEngine(mannequin),
        record_period=None,
    )
    fall = result.events[-1]
    assert fall.kind == "fall"
    assert fall.time == pytest.approx(FAILING_STEP * TIME_STEP)
    assert "outside the support polygon" in fall.detail
    assert "non-finite state" in fall.detail
    assert result.duration == pytest.approx((FAILING_STEP - 1) * TIME_STEP)
    assert np.all(np.isfinite(result.record.velocity))


def test_a_divergence_of_a_standing_body_still_raises_on_the_pinocchio_engine(mannequin):
    """Pinocchio engine, upright standing: a diverging state is a SimulationError with its time."""
    setup = build_push_recovery(mannequin, duration=DURATION)
    with pytest.raises(SimulationError, match=r"diverged at t = 0\.0060 s: non-finite state"):
        simulate(
            setup.controller,
            setup.configuration,
            duration=DURATION,
            time_step=TIME_STEP,
            engine=DivergingEngine(mannequin),
        )
