"""A short record built by hand, shared by the motion-report tests (closed forms)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from poise.conventions import STANDARD_GRAVITY
from poise.model.mannequin import Mannequin
from poise.simulate.record import TrajectoryRecord
from poise.simulate.simulator import SimulationResult, SimulationTiming

SAMPLES = 5
SPEED = 0.2  # [m/s] of the root along x


def sliding_record(
    mannequin: Mannequin,
    external: dict[str, np.ndarray] | None = None,
    *,
    moving: bool = False,
) -> TrajectoryRecord:
    """The standing mannequin with its root's velocity SPEED along x (its position moving
    too if ``moving``), both soles loaded, the left one unloading at the last sample;
    ``external`` the record's applied wrenches (frame → (SAMPLES, 6) [N, N·m])."""
    standing = mannequin.posture("standing")
    time = np.linspace(0.0, 0.4, SAMPLES)
    configuration = np.tile(standing, (SAMPLES, 1))
    if moving:
        configuration[:, 0] = SPEED * time
    velocity = np.zeros((SAMPLES, mannequin.nv))
    velocity[:, 0] = SPEED  # free-flyer linear velocity, local axes = world for identity
    data = mannequin.create_data()
    com = np.array([pin.centerOfMass(mannequin.model, data, q) for q in configuration])
    weight = 75.0 * STANDARD_GRAVITY
    left = np.tile([30.0, 40.0, 0.5 * weight, 0.0, 0.0, 0.0], (SAMPLES, 1))
    right = np.tile([0.0, 0.0, 0.5 * weight, 0.0, 0.0, 0.0], (SAMPLES, 1))
    left[-1] = 0.0
    right[-1, 2] = weight
    nan = np.full((SAMPLES, 3), np.nan)
    return TrajectoryRecord(
        time=time,
        configuration=configuration,
        velocity=velocity,
        torque=np.zeros((SAMPLES, mannequin.nv - 6)),
        contact_wrenches={"l_sole": left, "r_sole": right},
        com=com,
        cop=nan,
        zmp=nan,
        com_margin=np.full(SAMPLES, 0.05),
        qp_status=("solved",) * SAMPLES,
        external_wrenches=external or {},
    )


def simulation_result(record: TrajectoryRecord) -> SimulationResult:
    """Wrap ``record`` as the result of a 0.4 s ideal run without events."""
    return SimulationResult(
        engine="ideal",
        duration=0.4,
        record=record,
        events=(),
        qp_failures=0,
        max_slip=0.0,
        timing=SimulationTiming(0.1, 0.2, 5.0),
    )
