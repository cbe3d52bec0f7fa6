"""Push recovery: timed pushes, the held-contact response, and the bisected largest impulse."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from poise.model import build_mannequin
from poise.simulate.engines.pinocchio import PinocchioEngine
from poise.simulate.motions import FOOT_SITES
from poise.simulate.push_recovery import (
    Push,
    build_push_recovery,
    compute_largest_recoverable_impulse,
    compute_push_wrenches,
)
from poise.simulate.simulator import compute_held_response

TIME_STEP = 2e-3  # [s], 500 Hz
RECOVERY_DURATION = 1.4  # [s]: push at 0.2–0.3 s, then 1.1 s (MINIMUM_OBSERVATION_WINDOW)
LOWER_IMPULSE = 20.0  # [N·s], recovered (a forward push on the thorax)
UPPER_IMPULSE = 60.0  # [N·s], not recovered
HELD_TOLERANCE = 1e-9  # [m/s²], acceleration of a held contact body


@pytest.fixture(scope="module")
def mannequin():
    """The standard 1.75 m, 75 kg mannequin."""
    return build_mannequin(1.75, 75.0, "male")


def test_a_push_delivers_its_impulse_over_its_duration_only():
    """The wrench schedule is the push's force inside [start, start + T) and zero outside."""
    push = Push.from_impulse("thorax", [30.0, 0.0, 0.0], start=0.2, duration=0.1)
    wrenches = compute_push_wrenches([push, Push("thorax", (0.0, 5.0, 0.0), 0.25, 0.1)])
    step = 1e-3  # [s]
    impulse = sum(
        (wrenches(k * step).get("thorax", np.zeros(6))[:3] * step for k in range(1000)),
        np.zeros(3),
    )
    np.testing.assert_allclose(impulse, [30.0, 0.5, 0.0], rtol=1e-9)
    assert wrenches(0.1999) == {}
    np.testing.assert_allclose(wrenches(0.22)["thorax"], [300.0, 0, 0, 0, 0, 0])


def test_the_ideal_push_response_keeps_the_held_feet_still(mannequin):
    """The ideal mode's push response leaves the soles unaccelerated and moves the body."""
    setup = build_push_recovery(mannequin)
    model = mannequin.model
    data = model.createData()
    q = setup.configuration
    response = compute_held_response(
        model,
        data,
        q,
        setup.controller.active_contacts(),
        {"thorax": np.array([300.0, 0, 0, 0, 0, 0])},
    )
    pin.computeJointJacobians(model, data, q)
    for site in FOOT_SITES:
        frame = model.getFrameId(mannequin.contact_sites[site].frame)
        jacobian = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        assert np.max(np.abs(jacobian @ response)) < HELD_TOLERANCE
    assert np.linalg.norm(response) > 1.0


def test_bisection_brackets_the_largest_recoverable_impulse(mannequin):
    """On the Pinocchio engine the bracket's lower impulse is recovered and its upper one is not."""
    bracket = compute_largest_recoverable_impulse(
        lambda: build_push_recovery(mannequin, duration=RECOVERY_DURATION),
        lambda: PinocchioEngine(mannequin),
        lower=LOWER_IMPULSE,
        upper=UPPER_IMPULSE,
        iterations=1,
        time_step=TIME_STEP,
    )
    assert bracket.lower.recovered
    assert not bracket.upper.recovered
    assert LOWER_IMPULSE <= bracket.lower.impulse < bracket.upper.impulse <= UPPER_IMPULSE
    assert bracket.upper.impulse - bracket.lower.impulse == pytest.approx(
        0.5 * (UPPER_IMPULSE - LOWER_IMPULSE)
    )
    assert bracket.lower.max_slip < 1e-3
    assert bracket.lower.final_com_margin > 0.0
    assert "1 mm" in bracket.upper.reason or "fell" in bracket.upper.reason
    assert [outcome.impulse for outcome in bracket.outcomes] == [20.0, 60.0, 40.0]
