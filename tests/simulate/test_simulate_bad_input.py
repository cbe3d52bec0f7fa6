"""Bad input to simulate(), integrate_ideal and the trajectory record: precise errors at entry."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "control"))

from humanoid_model import build_humanoid

from poise.control.controller import WholeBodyController
from poise.control.tasks.posture_task import PostureTask
from poise.errors import DataError, ModelError, ShapeError, SimulationError
from poise.simulate.engines import PinocchioEngine, build_box
from poise.simulate.engines.base import EngineStep
from poise.simulate.ideal import integrate_ideal
from poise.simulate.record import TrajectoryRecord, load_record
from poise.simulate.simulator import simulate

TIME_STEP = 1e-3  # [s]
HUMANOID = build_humanoid()
CONTROLLER = WholeBodyController(
    HUMANOID.model, [PostureTask(HUMANOID.configuration)], HUMANOID.contacts
)
NQ, NV = HUMANOID.model.nq, HUMANOID.model.nv


def _run(configuration: np.ndarray | None = None, **options: object) -> object:
    q = HUMANOID.configuration if configuration is None else configuration
    settings: dict[str, object] = {"duration": 2 * TIME_STEP, "time_step": TIME_STEP}
    settings.update(options)
    return simulate(CONTROLLER, q, **settings)  # type: ignore[arg-type]


def test_a_configuration_of_the_wrong_size_is_a_shape_error() -> None:
    """q of nq - 1 entries is named, with both shapes, before Pinocchio sees it."""
    with pytest.raises(
        ShapeError, match=rf"configuration must have shape \({NQ},\), got \({NQ - 1},\)"
    ):
        _run(HUMANOID.configuration[:-1])


@given(index=st.integers(0, NQ - 1), value=st.sampled_from([math.nan, math.inf, -math.inf]))
def test_a_non_finite_configuration_is_named_with_its_index(index: int, value: float) -> None:
    """Any NaN or inf in q is an input error at its index, not a divergence at t = 0."""
    q = np.array(HUMANOID.configuration)
    q[index] = value
    with pytest.raises(ShapeError, match=rf"configuration must be finite, got .* at index {index}"):
        _run(q)


def test_a_non_finite_velocity_is_named() -> None:
    """A NaN in ν is an input error naming velocity."""
    velocity = np.zeros(NV)
    velocity[5] = math.nan
    with pytest.raises(ShapeError, match="velocity must be finite, got nan at index 5"):
        simulate(CONTROLLER, HUMANOID.configuration, velocity, duration=0.01)


@given(scale=st.one_of(st.floats(0.0, 0.99), st.floats(1.01, 100.0)))
def test_a_quaternion_that_is_not_unit_is_refused(scale: float) -> None:
    """A free-flyer quaternion of norm ≠ 1 raises ModelError naming q[3:7] and the fix."""
    q = np.array(HUMANOID.configuration)
    q[3:7] *= scale
    with pytest.raises(
        ModelError, match=r"configuration\[3:7\] \(joint 'root_joint'\).*pinocchio.normalize"
    ):
        _run(q)


@pytest.mark.parametrize("duration", [1e-5, 0.4 * TIME_STEP])
def test_a_duration_shorter_than_a_time_step_is_refused(duration: float) -> None:
    """A duration that holds no time step raises instead of returning a 0 s simulation."""
    with pytest.raises(SimulationError, match="duration must hold at least one time step"):
        _run(duration=duration)


@pytest.mark.parametrize("period", [math.nan, math.inf, 0.0, -0.01])
def test_a_bad_record_period_is_refused(period: float) -> None:
    """record_period NaN, inf, 0 or negative raises SimulationError naming it."""
    with pytest.raises(SimulationError, match=f"record_period must be .*got {period}"):
        _run(record_period=period)


def test_stop_on_events_must_be_a_collection_of_known_kinds() -> None:
    """A bare string, or an unknown kind, is refused with the known kinds."""
    with pytest.raises(SimulationError, match=r"pass a tuple such as \('fall',\)"):
        _run(stop_on_events="fall")
    with pytest.raises(SimulationError, match=r"unknown names \['falls'\].*'fall'"):
        _run(stop_on_events=("falls",))


def test_support_contacts_must_not_be_a_bare_string() -> None:
    """support_contacts="left_sole" would be read letter by letter: it is refused."""
    with pytest.raises(SimulationError, match="support_contacts must be a collection of names"):
        _run(support_contacts="left_sole")


def test_an_external_wrench_on_an_unknown_frame_is_named() -> None:
    """external_wrenches naming a frame the model lacks raises SimulationError, not Pinocchio's."""
    with pytest.raises(SimulationError, match="names frame 'nope', which the model does not have"):
        _run(external_wrenches=lambda time, step: {"nope": np.zeros(6)})


def test_an_external_wrench_of_the_wrong_shape_is_named() -> None:
    """A 3-vector instead of a (6,) wrench raises with the frame and the received value."""
    frame = HUMANOID.model.frames[-1].name
    with pytest.raises(SimulationError, match=rf"\['{frame}'\] must be a finite wrench"):
        _run(external_wrenches=lambda time, step: {frame: np.zeros(3)})


def test_integrate_ideal_checks_its_inputs() -> None:
    """A NaN time step or a short acceleration raises a poise error naming the argument."""
    q, v = HUMANOID.configuration, np.zeros(NV)
    with pytest.raises(SimulationError, match="time_step must be a finite number"):
        integrate_ideal(HUMANOID.model, q, v, v, math.nan)
    with pytest.raises(ShapeError, match=rf"acceleration must have shape \({NV},\)"):
        integrate_ideal(HUMANOID.model, q, v, v[:-1], TIME_STEP)
    with pytest.raises(ShapeError, match="velocity must be finite"):
        integrate_ideal(HUMANOID.model, q, np.full(NV, math.nan), v, TIME_STEP)


@pytest.fixture(scope="module")
def record() -> TrajectoryRecord:
    """A short simulated record."""
    return _run(duration=0.02).record  # type: ignore[attr-defined, no-any-return]


def test_saving_into_a_missing_folder_is_a_data_error(
    record: TrajectoryRecord, tmp_path: Path
) -> None:
    """save() to a folder that does not exist says so, for every format."""
    for suffix in (".csv", ".json", ".npz"):
        with pytest.raises(DataError, match="does not exist; create it first"):
            record.save(tmp_path / "missing" / f"record{suffix}")


def test_loading_a_missing_file_is_a_data_error(tmp_path: Path) -> None:
    """load_record of a path that does not exist names it."""
    for suffix in (".json", ".npz"):
        with pytest.raises(DataError, match="does not exist; check the path"):
            load_record(tmp_path / f"absent{suffix}")


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_loading_a_truncated_record_is_a_data_error(
    record: TrajectoryRecord, tmp_path: Path, suffix: str
) -> None:
    """A record cut in half raises DataError saying it is truncated."""
    path = record.save(tmp_path / f"record{suffix}")
    content = path.read_bytes()
    path.write_bytes(content[: len(content) // 2])
    with pytest.raises(DataError, match=r"is not a readable .* record"):
        load_record(path)


@pytest.mark.parametrize("field", ["qp_status", "configuration", "contact_wrenches"])
def test_loading_a_json_record_without_a_field_names_it(
    record: TrajectoryRecord, tmp_path: Path, field: str
) -> None:
    """A JSON record missing one field raises DataError naming that field."""
    path = record.save(tmp_path / "record.json")
    payload = json.loads(path.read_text(encoding="utf-8"))
    del payload[field]
    path.write_text(json.dumps(payload), encoding="utf-8")
    with pytest.raises(DataError, match=f"lacks the fields \\['{field}'\\]"):
        load_record(path)


def test_loading_an_npz_of_other_arrays_is_a_data_error(tmp_path: Path) -> None:
    """An NPZ that is not a record (no qp_status) raises DataError, not KeyError."""
    path = tmp_path / "other.npz"
    np.savez(path, values=np.zeros(3))
    with pytest.raises(DataError, match="lacks the field 'qp_status'"):
        load_record(path)


def test_a_record_accepts_lists_and_checks_ranks() -> None:
    """TrajectoryRecord converts lists to arrays, and a 1-D configuration is a ShapeError."""
    rows = 2
    columns = {
        "time": [0.0, 0.01],
        "configuration": np.zeros((rows, NQ)).tolist(),
        "velocity": np.zeros((rows, NV)),
        "torque": np.zeros((rows, NV - 6)),
        "contact_wrenches": {"left": np.zeros((rows, 6)).tolist()},
        "com": np.zeros((rows, 3)),
        "cop": np.zeros((rows, 3)),
        "zmp": np.zeros((rows, 3)),
        "com_margin": [0.1, 0.1],
        "qp_status": ("solved", "solved"),
    }
    built = TrajectoryRecord(**columns)  # type: ignore[arg-type]
    assert built.configuration.shape == (rows, NQ)
    assert built.contact_wrenches["left"].shape == (rows, 6)
    columns["configuration"] = [0.0, 0.0]
    with pytest.raises(ShapeError, match=r"configuration must have shape \(2, k\)"):
        TrajectoryRecord(**columns)  # type: ignore[arg-type]


class _NanEngine:
    """An engine whose first step returns a non-finite state."""

    name = "nan"
    time = 0.0

    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        self._q = np.array(q)

    def step(self, tau: np.ndarray, dt: float, external_wrenches: object = None) -> EngineStep:
        return EngineStep(dt, self._q, np.full(NV, math.nan), ())


def test_a_state_that_turns_non_finite_during_the_run_is_a_divergence() -> None:
    """A finite start that an engine makes NaN raises SimulationError with the time."""
    with pytest.raises(SimulationError, match=r"diverged at t = 0.0010 s: non-finite state"):
        _run(engine=_NanEngine())


def test_a_record_without_samples_round_trips_through_json(tmp_path: Path) -> None:
    """A record of zero samples loads back from JSON with its column counts."""
    empty = TrajectoryRecord(
        np.zeros(0),
        np.zeros((0, NQ)),
        np.zeros((0, NV)),
        np.zeros((0, NV - 6)),
        {},
        np.zeros((0, 3)),
        np.zeros((0, 3)),
        np.zeros((0, 3)),
        np.zeros(0),
        (),
    )
    loaded = load_record(empty.save(tmp_path / "empty.json"))
    assert loaded.samples == 0
    assert loaded.configuration.shape == (0, NQ)
    assert loaded.torque.shape == (0, NV - 6)


def test_a_control_period_between_time_steps_is_refused() -> None:
    """control_period 1.5 time steps would silently become 2: it is refused with the fix."""
    with pytest.raises(SimulationError, match=r"whole number of time steps .*use 0.002 s"):
        _run(control_period=1.5 * TIME_STEP)


def test_a_controller_that_is_not_one_is_named() -> None:
    """Passing the model instead of a controller is a SimulationError, not an AttributeError."""
    with pytest.raises(
        SimulationError, match="controller must be a WholeBodyController, got Model"
    ):
        simulate(HUMANOID.model, HUMANOID.configuration, duration=0.01)  # type: ignore[arg-type]


def test_an_engine_of_another_body_is_named() -> None:
    """An engine built for a box cannot run the humanoid's controller: both sizes are given."""
    engine = PinocchioEngine(build_box(10.0, (0.2, 0.1, 0.05)))
    with pytest.raises(
        SimulationError, match=rf"nq = 7, nv = 6, but the controller's has nq = {NQ}"
    ):
        _run(engine=engine)


def test_callbacks_that_are_not_functions_are_named() -> None:
    """A dict of wrenches instead of a function of time is refused with the fix."""
    with pytest.raises(SimulationError, match=r"external_wrenches must be a function .*lambda"):
        _run(external_wrenches={"left_sole": np.zeros(6)})
    with pytest.raises(SimulationError, match="progress must be a function or None, got bool"):
        _run(progress=True)


def test_the_summary_of_a_fall_is_strict_json() -> None:
    """Without contacts the CoM margin is undefined: the summary says null, never NaN."""
    falling = simulate(WholeBodyController(HUMANOID.model), HUMANOID.configuration, duration=0.01)
    summary = falling.summary()
    assert math.isnan(falling.min_com_margin)
    assert summary["min_com_margin"] is None
    assert math.isnan(falling.min_xcom_margin)
    assert summary["min_xcom_margin"] is None
    json.dumps(summary, allow_nan=False)  # raises ValueError on any NaN or inf


def test_a_json_record_is_strict_json_and_keeps_nan_and_inf(tmp_path: Path) -> None:
    """NaN CoPs and an infinite margin are written as strict JSON and read back unchanged."""
    rows = 3
    cop = np.zeros((rows, 3))
    cop[1] = math.nan
    margins = np.array([0.1, -math.inf, math.inf])
    record = TrajectoryRecord(
        np.arange(rows) * 0.01,
        np.zeros((rows, NQ)),
        np.zeros((rows, NV)),
        np.zeros((rows, NV - 6)),
        {"left": np.zeros((rows, 6))},
        np.zeros((rows, 3)),
        cop,
        np.zeros((rows, 3)),
        margins,
        ("solved",) * rows,
    )
    path = record.save(tmp_path / "record.json")

    def refuse(constant: str) -> None:
        raise AssertionError(f"non-standard JSON constant {constant}")

    json.loads(path.read_text(encoding="utf-8"), parse_constant=refuse)
    loaded = load_record(path)
    np.testing.assert_array_equal(loaded.cop, cop)
    np.testing.assert_array_equal(loaded.com_margin, margins)
    np.testing.assert_array_equal(loaded.xcom_margin, np.full(rows, math.nan))
