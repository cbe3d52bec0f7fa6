"""The engine a scenario creates steps, and is tuned, at the scenario's own time step."""

from __future__ import annotations

import mujoco
import pytest

from poise.scenario.simulation import build_simulation


@pytest.mark.parametrize("name", ["push_recovery", "reaching"])
def test_the_mujoco_engine_is_tuned_for_the_scenario_time_step(name: str) -> None:
    """MuJoCo steps at the file's Δt and its contact planes' time constant is 2 Δt, not 2 ms."""
    plan = build_simulation(name, engine="mujoco")
    engine = plan.create_engine()
    model = engine._mujoco_model  # type: ignore[union-attr]
    assert float(model.opt.timestep) == pytest.approx(plan.time_step)
    planes = [
        index
        for index in range(model.ngeom)
        if str(mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, index)).startswith("plane_")
    ]
    assert planes
    assert model.geom_solref[planes, 0] == pytest.approx(2.0 * plan.time_step)
    assert model.jnt_solref[1:, 0] == pytest.approx(2.0 * plan.time_step)
