"""The strict shortcut: one QP when every level above the last can be held at its target.

When the tasks above the last level can all be held at their targets at once, the
lexicographic optimum is the last level's QP with them as equalities. The reference
here is the cascade itself, run level by level with every level above held at its
target (``ACHIEVED_TOLERANCE`` lifted): its last QP is then the same problem, reached
through other QPs and other warm starts. When the levels above conflict, the shortcut's
QP is infeasible and the step is the cascade's (to rounding: the same QPs, solved in
arrays that another allocation may align differently).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _scenes import build_reach_controller
from test_priorities import _far_reach_tasks

from poise.control import priorities
from poise.control.controller import WholeBodyController
from poise.control.priorities import SHORTCUT_COOLDOWN
from poise.control.settings import ControllerSettings

TIME_STEP = 2e-3  # [s]
STEPS = 100
SOLVER_AGREEMENT = 1e-6  # [m/s², rad/s², N·m, N] two ProxQP routes to one optimum
RELAXED_AGREEMENT = 1e-4  # [m/s², rad/s², N·m, N] the same, on steps whose cascade relaxes


def _outputs(result) -> np.ndarray:
    wrenches = [result.contact_wrenches[name] for name in sorted(result.contact_wrenches)]
    return np.concatenate([result.acceleration, result.torque, *wrenches])


def test_shortcut_is_the_cascade_with_the_levels_above_at_their_targets(humanoid, monkeypatch):
    shortcut = build_reach_controller(humanoid)
    cascade = build_reach_controller(humanoid, strict_shortcut=False)
    q, v = humanoid.configuration, np.zeros(humanoid.model.nv)
    worst = 0.0
    for step in range(STEPS):
        time = step * TIME_STEP
        fast = shortcut.step(q, v, time)
        with monkeypatch.context() as patch:
            patch.setattr(priorities, "ACHIEVED_TOLERANCE", np.inf)
            reference = cascade.step(q, v, time)
        worst = max(worst, float(np.max(np.abs(_outputs(fast) - _outputs(reference)))))
        # The levels above are held at their targets exactly, as equalities.
        assert fast.levels[0].residual < 1e-7 and fast.levels[1].residual < 1e-7
        assert fast.qp_size.levels == 3 and fast.status == "solved"
        v = v + TIME_STEP * fast.acceleration
        q = pin.integrate(humanoid.model, q, TIME_STEP * v)
    assert worst < SOLVER_AGREEMENT
    assert (shortcut._shortcut.tries, shortcut._shortcut.failures) == (STEPS, 0)


def test_shortcut_differs_from_the_cascade_only_by_the_regularisation_bias(humanoid):
    """The plain cascade holds a level above at A x* when it missed its target by more
    than ACHIEVED_TOLERANCE; the shortcut holds it at its target: the steps differ by
    that bias alone, small beside the step itself."""
    shortcut = build_reach_controller(humanoid)
    cascade = build_reach_controller(humanoid, strict_shortcut=False)
    q, v = humanoid.configuration, np.zeros(humanoid.model.nv)
    fast, plain = shortcut.step(q, v), cascade.step(q, v)
    difference = np.abs(fast.acceleration - plain.acceleration).max()
    assert difference < 1e-2 * np.abs(plain.acceleration).max()
    assert fast.levels[0].residual <= plain.levels[0].residual + 1e-12


def test_conflicting_levels_above_fall_back_to_the_cascade(humanoid):
    """A hand reach the cones cannot give: the shortcut's QP is infeasible, the step is
    the cascade's, and the shortcut waits before it tries again."""
    settings = {"settings": ControllerSettings(strict_shortcut=True)}
    shortcut = WholeBodyController(
        humanoid.model, _far_reach_tasks(humanoid, (0, 1)), humanoid.contacts, **settings
    )
    cascade = WholeBodyController(
        humanoid.model,
        _far_reach_tasks(humanoid, (0, 1)),
        humanoid.contacts,
        settings=ControllerSettings(strict_shortcut=False),
    )
    q, v = humanoid.configuration, np.zeros(humanoid.model.nv)
    for step in range(5):
        fast, plain = shortcut.step(q, v, step * TIME_STEP), cascade.step(q, v, step * TIME_STEP)
        # The same QPs; these steps relax (hundreds of ProxQP iterations on a poorly
        # conditioned cascade), where rounding that depends on the arrays' alignment
        # moves the solution by up to ~2e-5 from one run to the next (measured; two
        # runs of the plain cascade differ as much), the level residuals by ~2e-9.
        assert np.max(np.abs(_outputs(fast) - _outputs(plain))) < RELAXED_AGREEMENT
        for ours, theirs in zip(fast.levels, plain.levels, strict=True):
            assert ours.residual == pytest.approx(theirs.residual, rel=1e-7)
        assert fast.levels[0].residual > 0.1  # the reach is out of the cones' range
        v = v + TIME_STEP * plain.acceleration
        q = pin.integrate(humanoid.model, q, TIME_STEP * v)
    memo = shortcut._shortcut
    assert (memo.tries, memo.failures, memo.wait) == (1, 1, SHORTCUT_COOLDOWN - 4)


@pytest.mark.parametrize("priority", ["weighted", "nullspace"])
def test_shortcut_leaves_the_other_priorities_alone(humanoid, priority):
    controller = build_reach_controller(humanoid, priority=priority)
    controller.step(humanoid.configuration, np.zeros(humanoid.model.nv))
    assert controller._shortcut.tries == 0


def test_the_cascade_after_a_shortcut_run_starts_afresh(humanoid):
    """Levels whose workspaces sat unused while the shortcut ran are solved cold: the
    fallback step is that of a cascade started at that state, not one warm-started
    from results many steps old (which stalled ProxQP into a relaxed step on MuJoCo)."""
    far = _far_reach_tasks(humanoid, (0, 1))
    hand_task = far[0]
    far_target = hand_task.reference.evaluate(0.0).position
    near_target = far_target - np.array([0.58, 0.0, 0.38])  # 2 cm from the hand
    controller = WholeBodyController(humanoid.model, far, humanoid.contacts)
    q, v = humanoid.configuration, np.zeros(humanoid.model.nv)
    controller.step(q, v)  # the shortcut fails, the cascade runs: its workspaces exist
    first = controller._workspaces["level:0"]
    for step in range(1, SHORTCUT_COOLDOWN + 3):
        hand_task.set_reference(near_target if step > SHORTCUT_COOLDOWN else far_target)
        controller.step(q, v, step * TIME_STEP)
    assert controller._shortcut.stale_cascade  # the shortcut solved the near steps
    hand_task.set_reference(far_target)
    fallback = controller.step(q, v, 1.0)
    assert controller._workspaces["level:0"] is not first
    tasks = _far_reach_tasks(humanoid, (0, 1))
    cold = WholeBodyController(humanoid.model, tasks, humanoid.contacts)
    reference = cold.step(q, v, 1.0)  # a relaxed step, as in the test above
    assert np.max(np.abs(_outputs(fallback) - _outputs(reference))) < RELAXED_AGREEMENT
