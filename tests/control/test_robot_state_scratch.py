"""A scratch ``pin.Data`` kept across steps gives the centroidal momentum of a fresh one."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from poise.control.robot_state import RobotState


def test_a_kept_scratch_gives_what_a_fresh_data_gives(humanoid):
    model = humanoid.model
    rng = np.random.default_rng(7)
    scratch = model.createData()
    for _ in range(3):
        q = pin.integrate(model, humanoid.configuration, 0.3 * rng.standard_normal(model.nv))
        v = rng.standard_normal(model.nv)
        kept = RobotState(model, model.createData(), q, v, scratch=scratch)
        fresh = RobotState(model, model.createData(), q, v)
        pairs = zip(kept.centroidal_momentum(), fresh.centroidal_momentum(), strict=True)
        for ours, reference in pairs:
            np.testing.assert_array_equal(ours, reference)
        # Pinocchio's own centroidal momentum, h_g = A_g ν, at the CoM in world axes.
        momentum = pin.computeCentroidalMomentum(model, model.createData(), q, v)
        np.testing.assert_allclose(kept.centroidal_momentum()[0] @ v, momentum.vector, atol=1e-12)
