r"""A linear program on a reusable HiGHS model.

The program is

.. math::

    \min_x \; c^T x \quad \text{s.t.} \quad
    \ell_x \le x \le u_x, \qquad \ell_A \le A x \le u_A,

with :math:`x \in \mathbb{R}^n`, :math:`A \in \mathbb{R}^{m \times n}`; infinite bounds
are ``±numpy.inf``. :class:`LinearProgram` holds one ``highspy.Highs`` model: costs,
bounds and coefficients can be changed and the program solved again, HiGHS then
starting from the previous basis (a loop of similar LPs costs tens of microseconds
each). Infeasible and unbounded programs are answers (:class:`LinearProgramResult`);
a solver failure raises :class:`~poise.errors.SolverError` carrying HiGHS's status.
HiGHS prints nothing.

**Threads.** HiGHS keeps one task scheduler per calling OS thread, sized by the first
``run()`` on that thread (``threads = 0``, the default, lets HiGHS choose) and kept
until ``highspy.Highs.resetGlobalScheduler``. With ``threads = 0`` every ``run()``
reads the CPU topology from /sys again, about a fifth of a small warm-started solve;
with ``threads`` set to anything but the existing scheduler's size, ``run()`` fails
at once: ``kError``, the model status left as it was (``Notset`` for a new model, the
previous answer's for a solved one). So :class:`LinearProgram` gives HiGHS
its own default size explicitly, and only where that is safe:

1. the default size is measured once per process, in a short-lived thread (a fresh
   scheduler): one ``threads = 0`` run, then the candidate value HiGHS accepts;
2. on each calling thread, once: one ``threads = 0`` run (which creates the scheduler
   exactly as any default model would, or keeps an existing one), then one run with
   the default size. Accepted: that thread's solves pass it. Refused (someone sized
   this thread's scheduler otherwise): its solves keep ``threads = 0``, and the check
   is repeated every ``_RECHECK_INTERVAL`` solves;
3. every ``run()`` is checked: a ``kError`` with ``threads`` set (the scheduler was
   reset or resized meanwhile, or a genuine failure) is run again with
   ``threads = 0``, which answers or fails for its own reasons, and step 2 is redone.

Only 0 or HiGHS's own default is ever passed, so the scheduler HiGHS ends up with is
the one default options give; the answers are the same (the simplex here is serial).
"""

from __future__ import annotations

import os
import sys
import threading
from dataclasses import dataclass
from typing import Final, Literal

import highspy
import numpy as np

from poise.errors import GeometryError, ShapeError, SolverError

__all__ = ["LinearProgram", "LinearProgramResult", "LinearProgramStatus"]

LinearProgramStatus = Literal["optimal", "infeasible", "unbounded"]

_INFINITY: Final[float] = float(highspy.kHighsInf)
_RUN_ERROR: Final = highspy.HighsStatus.kError
_OPTIMAL: Final = highspy.HighsModelStatus.kOptimal
_SIMPLEX_STRATEGIES: Final[dict[str, int]] = {"automatic": 0, "dual": 1, "primal": 4}
_BANNER_LOCK = threading.Lock()
_BANNER_PRINTED = False
_DEFAULT_THREADS: Final[int] = 0  # HiGHS's "threads" option: 0 lets HiGHS choose
_RECHECK_INTERVAL: Final[int] = 1000  # solves between two checks of a foreign scheduler
_SCHEDULER = threading.local()
"""Per OS thread: ``threads`` to pass HiGHS and the solves ``remaining`` before a check."""
_DEFAULT_SIZE_LOCK = threading.Lock()
_DEFAULT_SIZE: int | None = None
_SPARE_MODELS = threading.local()
"""Per OS thread: emptied HiGHS models given back by :meth:`LinearProgram.release`."""
_SPARE_MODEL_COUNT: Final[int] = 4  # spare models kept per thread


def _create_silent_highs() -> highspy.Highs:
    """Create a ``Highs`` object with its output off.

    HiGHS prints a banner on standard output (file descriptor 1) the first time a
    model is created in a process, before any option can be set; that first
    creation happens with descriptor 1 pointed at the null device, so that the
    command-line interface's JSON output stays clean.
    """
    global _BANNER_PRINTED
    with _BANNER_LOCK:
        if _BANNER_PRINTED:
            model = highspy.Highs()
        else:
            sys.stdout.flush()
            saved = os.dup(1)
            null = os.open(os.devnull, os.O_WRONLY)
            try:
                os.dup2(null, 1)
                model = highspy.Highs()
            finally:
                os.dup2(saved, 1)
                os.close(saved)
                os.close(null)
            _BANNER_PRINTED = True
    model.setOptionValue("output_flag", False)
    model.setOptionValue("presolve", "off")
    return model


def _acquire_model() -> tuple[highspy.Highs, int]:
    """A silent, empty HiGHS model and its ``threads`` option: a spare one of this thread
    (:meth:`LinearProgram.release`), else a new one."""
    spare: list[tuple[highspy.Highs, int]] | None = _SPARE_MODELS.__dict__.get("models")
    if spare:
        return spare.pop()
    return _create_silent_highs(), _DEFAULT_THREADS


def _create_probe() -> highspy.Highs:
    """A one-variable, one-row program to see which ``threads`` HiGHS accepts."""
    probe = _create_silent_highs()
    probe.addVars(1, np.zeros(1), np.ones(1))
    probe.addRows(
        1, np.zeros(1), np.ones(1), 1, np.zeros(1, np.int32), np.zeros(1, np.int32), np.ones(1)
    )
    return probe


def _accepts(probe: highspy.Highs, threads: int) -> bool:
    probe.setOptionValue("threads", threads)
    return bool(probe.run() != highspy.HighsStatus.kError)


def _measure_default_threads() -> int:
    """Return the size of the scheduler ``threads = 0`` creates on a fresh thread (0: unknown)."""
    found: list[int] = []

    def measure() -> None:
        probe = _create_probe()
        if probe.run() != highspy.HighsStatus.kOk:
            return
        processors = os.cpu_count() or 1
        candidates = dict.fromkeys([processors, (processors + 1) // 2, *range(1, processors + 1)])
        found.extend(candidate for candidate in candidates if _accepts(probe, candidate))

    worker = threading.Thread(target=measure, name="poise-highs-threads")
    worker.start()
    worker.join()
    return found[0] if len(found) == 1 else _DEFAULT_THREADS


def _default_threads() -> int:
    """HiGHS's default scheduler size in this process, measured once."""
    global _DEFAULT_SIZE
    with _DEFAULT_SIZE_LOCK:
        if _DEFAULT_SIZE is None:
            _DEFAULT_SIZE = _measure_default_threads()
        return _DEFAULT_SIZE


def _scheduler_threads() -> int:
    """Return the ``threads`` value for HiGHS on the calling thread (steps 2–3 above)."""
    state = _SCHEDULER.__dict__
    remaining = state.get("remaining", 0)
    if remaining > 0:
        state["remaining"] = remaining - 1
        return int(state["threads"])
    default = _default_threads()
    threads = _DEFAULT_THREADS
    if default != _DEFAULT_THREADS:
        probe = _create_probe()
        if probe.run() == highspy.HighsStatus.kOk and _accepts(probe, default):
            threads = default
    state["threads"] = threads
    # a verified size holds until a run is refused; a refusal is looked at again later
    state["remaining"] = sys.maxsize if threads else _RECHECK_INTERVAL
    return threads


def _forget_scheduler_threads() -> None:
    """Measure the calling thread's scheduler again on its next solve."""
    _SCHEDULER.__dict__["remaining"] = 0


@dataclass(frozen=True)
class LinearProgramResult:
    """Answer of one solve.

    Attributes:
        status: ``"optimal"``, ``"infeasible"`` or ``"unbounded"``.
        x: optimal point, shape ``(n,)`` (read-only); ``None`` unless optimal.
        objective: optimal value :math:`c^T x`; ``+inf`` when infeasible, ``-inf``
            when unbounded (the program minimizes).
    """

    status: LinearProgramStatus
    x: np.ndarray | None
    objective: float

    @property
    def is_optimal(self) -> bool:
        """True when the program has an optimal solution."""
        return self.status == "optimal"


def _bounds(values: np.ndarray | float | None, size: int, name: str, default: float) -> np.ndarray:
    if values is None:
        return np.full(size, default)
    array = np.asarray(values, dtype=float)
    if array.ndim == 0:
        return np.full(size, float(array))
    if array.shape != (size,):
        raise ShapeError(f"{name} must have shape ({size},), got {array.shape}; give one per entry")
    # capped at HiGHS's infinity (np.clip costs several times more on small arrays)
    return np.minimum(np.maximum(array, -_INFINITY), _INFINITY)


class LinearProgram:
    """A linear program on a HiGHS model that can be modified and solved again.

    Args:
        cost: :math:`c`, shape ``(n,)``.
        A: constraint matrix, shape ``(m, n)`` (``m`` may be 0).
        row_lower, row_upper: :math:`\\ell_A, u_A`, shape ``(m,)`` or scalars;
            default ``-inf`` and ``+inf``.
        lower, upper: :math:`\\ell_x, u_x`, shape ``(n,)`` or scalars; default
            ``-inf`` and ``+inf`` (free variables).
        simplex: HiGHS's simplex variant. ``"primal"`` suits loops that change only
            the cost (the previous optimum stays feasible), ``"dual"`` loops that
            change only bounds.
        iteration_limit: largest number of simplex iterations per solve (None: HiGHS's
            default); reaching it raises :class:`~poise.errors.SolverError`.

    Creating a HiGHS model costs about as much as a warm-started solve of a small
    program; a program built for one task can :meth:`release` its model, which the
    next program created on the same thread then reuses, emptied.
    """

    def __init__(
        self,
        cost: np.ndarray,
        A: np.ndarray,
        row_lower: np.ndarray | float | None = None,
        row_upper: np.ndarray | float | None = None,
        lower: np.ndarray | float | None = None,
        upper: np.ndarray | float | None = None,
        simplex: Literal["automatic", "primal", "dual"] = "automatic",
        iteration_limit: int | None = None,
    ) -> None:
        if simplex not in _SIMPLEX_STRATEGIES:
            raise GeometryError(
                f"simplex must be one of {sorted(_SIMPLEX_STRATEGIES)}, got {simplex!r}"
            )
        cost_array = np.asarray(cost, dtype=float)
        if cost_array.ndim != 1:
            raise ShapeError(f"cost must have shape (n,), got {cost_array.shape}")
        n = cost_array.shape[0]
        matrix = np.asarray(A, dtype=float)
        if matrix.ndim != 2 or matrix.shape[1] != n:
            raise ShapeError(f"A must have shape (m, {n}) to match cost, got {matrix.shape}")
        if not (np.isfinite(matrix).all() and np.isfinite(cost_array).all()):
            raise ShapeError("cost and A must be finite; remove nan/inf entries")
        m = matrix.shape[0]
        self._n = n
        self._m = m
        if iteration_limit is not None and int(iteration_limit) < 0:
            raise GeometryError(f"iteration_limit must be >= 0 or None, got {iteration_limit}")
        self._columns = np.arange(n, dtype=np.int32)
        self._limited = iteration_limit is not None
        self._model, self._threads = _acquire_model()
        self._model.setOptionValue("simplex_strategy", _SIMPLEX_STRATEGIES[simplex])
        if iteration_limit is not None:
            self._model.setOptionValue("simplex_iteration_limit", int(iteration_limit))
        self._model.addVars(
            n, _bounds(lower, n, "lower", -_INFINITY), _bounds(upper, n, "upper", _INFINITY)
        )
        if np.any(cost_array):  # a new column's cost is 0
            self._model.changeColsCost(n, self._columns, cost_array)
        if m:
            self._add_rows(matrix, row_lower, row_upper)

    @property
    def variable_count(self) -> int:
        """Number of variables ``n``."""
        return self._n

    @property
    def row_count(self) -> int:
        """Number of constraint rows ``m``."""
        return self._m

    def _add_rows(
        self,
        matrix: np.ndarray,
        row_lower: np.ndarray | float | None,
        row_upper: np.ndarray | float | None,
    ) -> None:
        m = matrix.shape[0]
        rows, columns = np.nonzero(matrix)
        starts = np.searchsorted(rows, np.arange(m)).astype(np.int32)
        self._model.addRows(
            m,
            _bounds(row_lower, m, "row_lower", -_INFINITY),
            _bounds(row_upper, m, "row_upper", _INFINITY),
            int(rows.size),
            starts,
            columns.astype(np.int32),
            matrix[rows, columns],
        )

    def add_rows(
        self,
        A: np.ndarray,
        row_lower: np.ndarray | float | None = None,
        row_upper: np.ndarray | float | None = None,
    ) -> None:
        """Append constraint rows ``row_lower <= A x <= row_upper`` (A of shape (m', n))."""
        matrix = np.asarray(A, dtype=float)
        if matrix.ndim != 2 or matrix.shape[1] != self._n:
            raise ShapeError(f"A must have shape (m, {self._n}), got {matrix.shape}")
        if matrix.shape[0]:
            self._add_rows(matrix, row_lower, row_upper)
            self._m += matrix.shape[0]

    def set_cost(self, cost: np.ndarray) -> None:
        """Replace the whole cost vector (shape (n,))."""
        array = np.asarray(cost, dtype=float)
        if array.shape != (self._n,):
            raise ShapeError(f"cost must have shape ({self._n},), got {array.shape}")
        self._model.changeColsCost(self._n, self._columns, array)

    def solve_with_cost(self, cost: np.ndarray) -> LinearProgramResult:
        """Replace the whole cost vector (shape (n,)) and solve: :meth:`set_cost`, then
        :meth:`solve`, for loops that change only the cost."""
        self.set_cost(cost)
        return self.solve()

    def set_variable_bounds(self, index: int, lower: float, upper: float) -> None:
        """Change the bounds of variable ``index``."""
        self._model.changeColBounds(int(index), max(lower, -_INFINITY), min(upper, _INFINITY))

    def set_row_bounds(self, index: int, lower: float, upper: float) -> None:
        """Change the bounds of constraint row ``index``."""
        self._model.changeRowBounds(int(index), max(lower, -_INFINITY), min(upper, _INFINITY))

    def set_rows_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """Change the bounds of every constraint row (two arrays of shape (m,))."""
        lower_array = _bounds(lower, self._m, "lower", -_INFINITY)
        upper_array = _bounds(upper, self._m, "upper", _INFINITY)
        for index in range(self._m):
            self._model.changeRowBounds(index, float(lower_array[index]), float(upper_array[index]))

    def set_coefficient(self, row: int, column: int, value: float) -> None:
        """Change one entry ``A[row, column]``."""
        self._model.changeCoeff(int(row), int(column), float(value))

    def solve(self) -> LinearProgramResult:
        """Solve the program as it stands now.

        Raises:
            SolverError: HiGHS failed (its run status and model status are in the
                message), e.g. a numerical breakdown or an iteration limit.
        """
        model = self._model
        run_status = self._run()
        status = model.getModelStatus()
        if run_status == _RUN_ERROR:
            raise SolverError(
                f"HiGHS failed: run status {run_status}, model status "
                f"{model.modelStatusToString(status)}; check the program's scaling"
            )
        if status == _OPTIMAL:
            x = np.array(model.getSolution().col_value, dtype=float)
            x.setflags(write=False)
            return LinearProgramResult("optimal", x, float(model.getObjectiveValue()))
        if status == highspy.HighsModelStatus.kInfeasible:
            return LinearProgramResult("infeasible", None, float("inf"))
        if status == highspy.HighsModelStatus.kUnbounded:
            return LinearProgramResult("unbounded", None, float("-inf"))
        if status == highspy.HighsModelStatus.kUnboundedOrInfeasible:
            return self._separate_unbounded_from_infeasible()
        raise SolverError(
            f"HiGHS returned model status {self._model.modelStatusToString(status)!r} "
            f"(run status {run_status}); expected optimal, infeasible or unbounded"
        )

    def release(self) -> None:
        """Give the HiGHS model back, emptied, for the next program created on this thread.

        The program can no longer be used. A program with an ``iteration_limit`` keeps
        its model (the option would outlive it).
        """
        model = self._model
        del self._model
        if self._limited:
            return
        spare: list[tuple[highspy.Highs, int]] = _SPARE_MODELS.__dict__.setdefault("models", [])
        if len(spare) < _SPARE_MODEL_COUNT:
            model.clearModel()
            spare.append((model, self._threads))

    def _set_threads(self, threads: int) -> None:
        if threads != self._threads:
            self._model.setOptionValue("threads", threads)
            self._threads = threads

    def _run(self) -> highspy.HighsStatus:
        """``run()`` with the calling thread's scheduler size; again with 0 if refused."""
        self._set_threads(_scheduler_threads())
        run_status = self._model.run()
        if run_status == _RUN_ERROR and self._threads != _DEFAULT_THREADS:
            _forget_scheduler_threads()  # the scheduler changed under us
            self._set_threads(_DEFAULT_THREADS)
            run_status = self._model.run()
        return run_status

    def _separate_unbounded_from_infeasible(self) -> LinearProgramResult:
        """Solve the feasibility problem (zero cost) to tell the two answers apart."""
        cost = np.array(self._model.getLp().col_cost_, dtype=float)
        self.set_cost(np.zeros(self._n))
        try:
            self._run()
            feasible = self._model.getModelStatus() == highspy.HighsModelStatus.kOptimal
        finally:
            self.set_cost(cost)
        if feasible:
            return LinearProgramResult("unbounded", None, float("-inf"))
        return LinearProgramResult("infeasible", None, float("inf"))
