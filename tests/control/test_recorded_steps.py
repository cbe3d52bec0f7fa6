"""The controller's outputs on a recorded problem stay what they were (to 1e-9).

``data/reach_steps.npz`` holds, for five settings, the bench's reach on the 43-DoF
mannequin (``bench/bench_control.py``: double support, hand 0.3 m forward and up,
CoM held, posture) integrated at 1 kHz: every 25th step's state and the
accelerations ν̇, torques τ and contact wrenches w the controller returned there,
recorded before the controller's step was made faster. Each case is replayed from
the start (the solver is warm-started from step to step, so the history matters)
and must give the same numbers. The strict cases were recorded level by level, so
they replay the cascade with ``strict_shortcut=False``; the shortcut has its own
test (``test_strict_shortcut.py``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from poise.contact.contact import Contact
from poise.control.controller import WholeBodyController
from poise.control.reference import MinimumJerkReference
from poise.control.settings import ControllerSettings
from poise.control.tasks.com_task import CoMTask
from poise.control.tasks.contact_force_task import ContactForceTask
from poise.control.tasks.frame_position_task import FramePositionTask
from poise.control.tasks.posture_task import PostureTask
from poise.model import build_mannequin

RECORD = Path(__file__).parent / "data" / "reach_steps.npz"
CASES = [
    ("rectangles", "weighted", "eliminated", "proxqp"),
    ("rectangles", "strict", "eliminated", "proxqp"),
    ("rectangles", "weighted", "full", "proxqp"),
    ("8 points", "weighted", "eliminated", "daqp"),
    ("8 points", "strict", "eliminated", "daqp"),
]
STEPS, STRIDE = 24, 25
TIME_STEP = 1e-3  # [s]
TOLERANCE = 1e-9  # [m/s², N·m, N]


@pytest.fixture(scope="module")
def mannequin():
    return build_mannequin(1.75, 75.0, "male")


def _contacts(mannequin, model: str) -> list[Contact]:
    contacts = []
    for site_name in ("l_sole", "r_sole"):
        if model == "rectangles":
            contacts.append(Contact.at_site(mannequin, site_name, 0.7))
            continue
        site = mannequin.contact_sites[site_name]
        X, Y = site.half_length, site.half_width
        corners = np.array([[X, Y, 0.0], [-X, Y, 0.0], [-X, -Y, 0.0], [X, -Y, 0.0]])
        surface = Contact.surface(corners, (0, 0, 1), 0.7, tangent=(1, 0, 0), name=site_name)
        contacts.append(surface.attached_to(site.frame))
    return contacts


def _controller(mannequin, model: str, settings: ControllerSettings) -> WholeBodyController:
    q0 = mannequin.posture("standing")
    data = mannequin.model.createData()
    pin.framesForwardKinematics(mannequin.model, data, q0)
    hand = data.oMf[mannequin.model.getFrameId("r_grasp")].translation.copy()
    com = pin.centerOfMass(mannequin.model, data, q0)
    strict = settings.priority != "weighted"
    contacts = _contacts(mannequin, model)
    reach = np.array([0.3, 0.0, 0.3])
    tasks = [
        FramePositionTask("r_grasp", MinimumJerkReference(hand, hand + reach, 0.0, 1.5)),
        CoMTask(com, mask=(True, True, False), level=1 if strict else 0, weight=10.0),
        PostureTask(q0, level=2 if strict else 0, weight=1e-2, stiffness=10.0),
        *(ContactForceTask(contact, level=2 if strict else 0) for contact in contacts),
    ]
    return WholeBodyController.from_mannequin(mannequin, tasks, contacts, settings=settings)


@pytest.mark.parametrize("index", range(len(CASES)), ids=[", ".join(c) for c in CASES])
def test_replayed_reach_gives_the_recorded_steps(mannequin, index):
    model_name, priority, formulation, solver = CASES[index]
    settings = ControllerSettings(
        formulation=formulation, priority=priority, solver=solver, strict_shortcut=False
    )
    controller = _controller(mannequin, model_name, settings)
    with np.load(RECORD) as record:
        expected = {key: record[f"{index}:{key}"] for key in ("q", "v", "time")}
        outputs = {key: record[f"{index}:{key}"] for key in ("acceleration", "torque", "wrenches")}
    model = mannequin.model
    q, v = mannequin.posture("standing"), np.zeros(model.nv)
    for step in range(STEPS * STRIDE):
        result = controller.step(q, v, step * TIME_STEP)
        if step % STRIDE == STRIDE - 1:
            sample = step // STRIDE
            assert result.time == expected["time"][sample]
            np.testing.assert_allclose(q, expected["q"][sample], rtol=0.0, atol=TOLERANCE)
            np.testing.assert_allclose(v, expected["v"][sample], rtol=0.0, atol=TOLERANCE)
            wrenches = np.concatenate(
                [result.contact_wrenches[name] for name in sorted(result.contact_wrenches)]
            )
            for key, value in (
                ("acceleration", result.acceleration),
                ("torque", result.torque),
                ("wrenches", wrenches),
            ):
                np.testing.assert_allclose(
                    value, outputs[key][sample], rtol=0.0, atol=TOLERANCE, err_msg=key
                )
        v = v + TIME_STEP * result.acceleration
        q = pin.integrate(model, q, TIME_STEP * v)
