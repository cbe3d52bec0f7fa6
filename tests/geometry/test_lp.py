"""The HiGHS wrapper: answers, re-solves on a reused model, and silence."""

from __future__ import annotations

import threading

import highspy
import numpy as np
import pytest

from poise.errors import ShapeError, SolverError
from poise.geometry import lp
from poise.geometry.lp import LinearProgram


def test_optimum_of_a_small_lp_and_a_re_solve_with_new_cost() -> None:
    """min -x - y on x + 2y <= 4, x <= 3, x, y >= 0 is (3, 0.5); with cost (0, -1) it is (0, 2)."""
    program = LinearProgram(
        np.array([-1.0, -1.0]), np.array([[1.0, 2.0]]), None, 4.0, 0.0, [3.0, np.inf]
    )
    result = program.solve()
    assert result.status == "optimal"
    assert np.allclose(
        result.x, [3.0, 0.5], rtol=0.0, atol=1e-9
    ) and result.objective == pytest.approx(-3.5, rel=1e-9)
    program.set_cost(np.array([0.0, -1.0]))
    assert np.allclose(program.solve().x, [0.0, 2.0], rtol=0.0, atol=1e-9)
    program.set_row_bounds(0, -np.inf, 6.0)
    assert np.allclose(program.solve().x, [0.0, 3.0], rtol=0.0, atol=1e-9)


def test_infeasible_and_unbounded_are_answers() -> None:
    """x >= 1 with x <= 0 is infeasible; min -x with x >= 0 is unbounded."""
    infeasible = LinearProgram(np.array([1.0]), np.array([[1.0]]), None, 0.0, 1.0, np.inf)
    assert infeasible.solve().status == "infeasible"
    unbounded = LinearProgram(np.array([-1.0]), np.zeros((0, 1)), lower=0.0)
    result = unbounded.solve()
    assert result.status == "unbounded" and result.objective == -np.inf and result.x is None


def test_highs_prints_nothing(capfd: pytest.CaptureFixture[str]) -> None:
    """Building and solving a program writes nothing on standard output or error."""
    LinearProgram(np.array([1.0]), np.zeros((0, 1)), lower=0.0).solve()
    captured = capfd.readouterr()
    assert captured.out == "" and captured.err == ""


def test_bad_shapes_are_rejected() -> None:
    """A cost that is not a vector and a matrix of the wrong width raise ShapeError."""
    with pytest.raises(ShapeError, match="cost must have shape"):
        LinearProgram(np.ones((2, 2)), np.zeros((0, 2)))
    with pytest.raises(ShapeError, match="A must have shape"):
        LinearProgram(np.ones(2), np.ones((1, 3)))


def test_an_iteration_limit_is_a_solver_failure_with_the_status() -> None:
    """A program stopped by its iteration limit raises SolverError naming HiGHS's status."""
    program = LinearProgram(
        np.array([-1.0, -1.0]), np.array([[1.0, 2.0]]), None, 4.0, 0.0, 3.0, iteration_limit=0
    )
    with pytest.raises(SolverError, match="Iteration limit"):
        program.solve()


def test_unbounded_or_infeasible_is_told_apart_by_a_feasibility_solve() -> None:
    """HiGHS's 'unbounded or infeasible' is resolved by a zero-cost solve; the cost is restored."""
    unbounded = LinearProgram(np.array([-1.0, 0.0]), np.array([[1.0, -1.0]]), 0.0, np.inf)
    assert unbounded._separate_unbounded_from_infeasible().status == "unbounded"
    infeasible = LinearProgram(np.array([-1.0, 0.0]), np.array([[0.0, 1.0]]), 1.0, 0.0)
    assert infeasible._separate_unbounded_from_infeasible().status == "infeasible"
    unbounded.add_rows(np.array([[1.0, 0.0]]), -np.inf, 2.0)
    result = unbounded.solve()
    assert result.status == "optimal" and result.objective == pytest.approx(-2.0, rel=1e-9)


def _small_program() -> LinearProgram:
    """min -x - y on x + 2y <= 4, 0 <= x <= 3, y >= 0: optimum (3, 0.5), value -3.5."""
    return LinearProgram(
        np.array([-1.0, -1.0]), np.array([[1.0, 2.0]]), None, 4.0, 0.0, [3.0, np.inf]
    )


def _assert_solves(program: LinearProgram) -> None:
    result = program.solve()
    assert result.status == "optimal" and np.allclose(result.x, [3.0, 0.5], rtol=0.0, atol=1e-9)
    assert result.objective == pytest.approx(-3.5, rel=1e-9)


def _raw_highs_run(threads: int) -> highspy.HighsStatus:
    """Run a one-variable program straight on highspy with the given ``threads`` option."""
    model = lp._create_silent_highs()
    model.setOptionValue("threads", threads)
    model.addVars(1, np.zeros(1), np.ones(1))
    return model.run()


def _restore_default_scheduler() -> None:
    highspy.Highs.resetGlobalScheduler(True)
    assert _raw_highs_run(0) == highspy.HighsStatus.kOk


def test_programs_pass_highs_the_thread_count_of_the_existing_scheduler() -> None:
    """The explicit threads value is HiGHS's default size, and HiGHS accepts it on this thread."""
    program = _small_program()
    _assert_solves(program)
    threads = program._threads
    assert threads == lp._default_threads() and threads > 0
    assert _raw_highs_run(threads) == highspy.HighsStatus.kOk


def test_programs_built_before_and_after_a_resized_scheduler_still_solve() -> None:
    """Another HiGHS user resizing this thread's scheduler: old and new programs still solve."""
    before = _small_program()
    _assert_solves(before)
    size = before._threads
    try:
        highspy.Highs.resetGlobalScheduler(True)
        assert _raw_highs_run(size + 1) == highspy.HighsStatus.kOk  # a foreign size
        assert _raw_highs_run(size) == highspy.HighsStatus.kError  # which refuses ours
        _assert_solves(before)  # refused with `size`, solved again with threads = 0
        after = _small_program()
        _assert_solves(after)
        assert after._threads == 0
        _restore_default_scheduler()
        for _ in range(lp._RECHECK_INTERVAL + 1):  # the foreign scheduler is checked again
            before.solve()
        _assert_solves(before)
        _assert_solves(after)
        assert before._threads == after._threads == size  # the fast path is back
    finally:
        _restore_default_scheduler()


def test_programs_solve_on_a_thread_whose_scheduler_another_user_sized() -> None:
    """A worker thread with a foreign-sized scheduler solves (threads = 0); the caller keeps its."""
    program = _small_program()
    _assert_solves(program)
    size = program._threads
    failures: list[BaseException] = []

    def work() -> None:
        try:
            assert _raw_highs_run(size + 1) == highspy.HighsStatus.kOk  # this thread only
            _assert_solves(program)  # a program built on another thread
            _assert_solves(_small_program())
        except BaseException as error:  # handed to the main thread
            failures.append(error)

    worker = threading.Thread(target=work)
    worker.start()
    worker.join()
    assert not failures, failures
    _assert_solves(program)
    assert program._threads == size


def test_solve_with_cost_is_set_cost_then_solve() -> None:
    """Replacing the cost and solving at once gives the same optimum as the two steps."""
    matrix = np.array([[1.0, 2.0], [3.0, 1.0]])
    first = LinearProgram(np.zeros(2), matrix, None, [4.0, 6.0], 0.0)
    second = LinearProgram(np.zeros(2), matrix, None, [4.0, 6.0], 0.0)
    for cost in ([-1.0, -1.0], [0.0, -1.0], [-1.0, 0.5]):
        first.set_cost(np.array(cost))
        expected = first.solve()
        result = second.solve_with_cost(np.array(cost))
        assert result.status == expected.status == "optimal"
        assert np.array_equal(result.x, expected.x) and result.objective == expected.objective


def test_a_released_model_is_reused_emptied_with_the_same_answers() -> None:
    """The next program on the thread takes the released model and solves as a new one would."""
    matrix = np.array([[1.0, 1.0, 1.0], [1.0, -2.0, 0.5]])
    bounds = np.array([1.0, 0.0])
    costs = [np.array([-1.0, 0.0, 0.2]), np.array([0.3, -1.0, 0.0]), np.array([0.0, 0.1, -1.0])]

    def answers(program: LinearProgram) -> list[np.ndarray]:
        return [np.array(program.solve_with_cost(cost).x) for cost in costs]

    fresh = answers(LinearProgram(np.zeros(3), matrix, bounds, bounds, 0.0, simplex="primal"))
    lp._SPARE_MODELS.__dict__.pop("models", None)  # this thread's spare models: none
    used = LinearProgram(np.zeros(4), np.ones((1, 4)), 1.0, 1.0, 0.0, simplex="primal")
    used.solve_with_cost(np.array([1.0, -1.0, 0.0, 2.0]))
    model = used._model
    used.release()
    with pytest.raises(AttributeError):
        used.solve()
    again = LinearProgram(np.zeros(3), matrix, bounds, bounds, 0.0, simplex="primal")
    assert again._model is model and again.variable_count == 3 and again.row_count == 2
    for expected, result in zip(fresh, answers(again), strict=True):
        assert np.array_equal(expected, result)


def test_a_program_with_an_iteration_limit_keeps_its_model() -> None:
    """The limit is a HiGHS option: a limited model is never handed to another program."""
    limited = LinearProgram(np.array([-1.0]), np.array([[1.0]]), None, 1.0, 0.0, iteration_limit=5)
    model = limited._model
    limited.release()
    other = LinearProgram(np.array([-1.0]), np.array([[1.0]]), None, 1.0, 0.0)
    assert other._model is not model
