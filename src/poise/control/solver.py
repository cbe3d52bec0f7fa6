r"""QP solvers behind one workspace object kept across control steps.

:class:`QPWorkspace` solves :math:`\min \tfrac12 x^T H x + g^T x` s.t.
:math:`A x = b`, :math:`l \le C x \le u`. With ``"proxqp"`` (default) it keeps a
ProxSuite dense ProxQP object, re-created only when the problem's size
changes, and warm-starts each solve from the previous result. ``"daqp"`` calls
the DAQP dual active-set solver (equalities as ``sense = 5`` rows), warm-started
from the previous primal solution.

A solution is accepted only if the solver reports success *and* the returned
point satisfies the constraints to :data:`FEASIBILITY_TOLERANCE`; otherwise the
status says ``"failed"`` and the caller must not use ``x``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Final, Literal

import numpy as np
import proxsuite

from poise.errors import SolverError

__all__ = ["FEASIBILITY_TOLERANCE", "SOLVERS", "QPSolution", "QPWorkspace", "SolverName"]

SolverName = Literal["proxqp", "daqp"]
SOLVERS: Final[tuple[str, ...]] = ("proxqp", "daqp")

FEASIBILITY_TOLERANCE: Final[float] = 1e-5
"""Largest accepted constraint violation [N, N·m or m/s², per row] of a returned x."""

SOLVER_ACCURACY: Final[float] = 1e-8
"""Absolute accuracy asked of the solver [residual units]."""

MAX_ITERATIONS: Final[int] = 100
"""ProxQP's outer (proximal) iterations."""

MAX_INNER_ITERATIONS: Final[int] = 100
"""ProxQP's inner iterations per outer one; its default (1500) lets an infeasible
step spin for seconds before it reports, where the relaxed solve is the answer."""

INFEASIBILITY_TOLERANCE: Final[float] = 1e-10
"""ProxQP's infeasibility certificate threshold. Its default (1e-4) declares the
whole-body QP infeasible on scaling alone (a feasible LP in HiGHS); a strict
threshold leaves real infeasibility to the iteration limit and the relaxed solve."""

INFINITE_VALUE: Final[float] = 1e20
"""Bounds beyond this magnitude are treated as infinite."""

_ROW_NORM_FLOOR: Final[float] = 1e-12  # rows of smaller norm are left unscaled


@dataclass(frozen=True)
class QPSolution:
    """What one solve returned; ``x`` is meaningful only when ``status == "solved"``."""

    x: np.ndarray
    status: Literal["solved", "failed"]
    solver_status: str
    iterations: int
    primal_residual: float
    solve_time: float  # [s]


def _primal_residual(
    x: np.ndarray, A: np.ndarray, b: np.ndarray, C: np.ndarray, l: np.ndarray, u: np.ndarray
) -> float:
    """Return the largest constraint violation at ``x`` (inf if ``x`` is not finite)."""
    equality = A @ x
    equality -= b
    value = C @ x
    above = value - u
    np.subtract(l, value, out=value)
    np.maximum(above, value, out=above)
    worst_equality = float(np.abs(equality, out=equality).max(initial=0.0))
    worst_inequality = float(above.max(initial=0.0))
    # A non-finite x gives a nan or an inf here (the matrices are finite).
    if not (math.isfinite(worst_equality) and math.isfinite(worst_inequality)):
        return float("inf")
    return max(worst_equality, worst_inequality)


_PROXQP_SOLVED: Final[Any] = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
_WARM_START: Final[Any] = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT


class QPWorkspace:
    """A QP solver and its warm-start state, reused from one step to the next."""

    def __init__(self, solver: str = "proxqp") -> None:
        if solver not in SOLVERS:
            raise SolverError(f"solver must be one of {SOLVERS}, got {solver!r}")
        self.solver = solver
        self._qp: Any = None
        self._key: tuple[int, int, int] | None = None
        self._previous: np.ndarray | None = None
        self._scale: np.ndarray | None = None
        self._scale_outer = np.zeros((0, 0))
        self._senses: dict[tuple[int, int, int], np.ndarray] = {}
        self._kept: dict[tuple[int, bytes], np.ndarray] = {}
        self.creations = 0
        """How many times the solver object was created (a new size, or a cold retry)."""

    def solve(
        self,
        H: np.ndarray,
        g: np.ndarray,
        A: np.ndarray,
        b: np.ndarray,
        C: np.ndarray,
        l: np.ndarray,
        u: np.ndarray,
        column_scale: np.ndarray | None = None,
        bounds: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> QPSolution:
        r"""Solve the QP; never raises on infeasibility (the status says so).

        ``column_scale`` :math:`d` (n,) solves in :math:`\tilde x = x / d` (e.g. wrenches
        in units of the body weight) so that the solver's absolute tolerances mean
        the same for every block; ``x`` is returned in the original units.
        ``bounds`` ``(rows, columns)`` says that row ``rows[k]`` of C is the unit row
        of variable ``columns[k]`` (a bound on one variable, as the joint limits are):
        DAQP then takes those rows as simple bounds, which its active set handles
        without a dense constraint row; the problem, and its solution, are the same.
        ProxQP ignores it.
        """
        start = time.perf_counter()
        if column_scale is None:
            H_s, g_s, A_s, C_s = H, g, A, C
        else:
            if column_scale is not self._scale:
                self._scale = column_scale
                self._scale_outer = np.outer(column_scale, column_scale)
            H_s = H * self._scale_outer
            g_s, A_s, C_s = g * column_scale, A * column_scale, C * column_scale
        if self.solver == "proxqp":
            x, status, iterations = self._solve_proxqp(H_s, g_s, A_s, b, C_s, l, u)
        else:
            x, status, iterations = self._solve_daqp(
                H_s, g_s, A_s, b, C_s, l, u, bounds, column_scale
            )
        if column_scale is not None:
            x = x * column_scale
        elapsed = time.perf_counter() - start
        residual = _primal_residual(x, A, b, C, l, u)
        success = status in ("PROXQP_SOLVED", "daqp:1") and residual <= FEASIBILITY_TOLERANCE
        if success:
            self._previous = x if column_scale is None else x / column_scale
        return QPSolution(
            x, "solved" if success else "failed", status, iterations, residual, elapsed
        )

    def _solve_proxqp(
        self,
        H: np.ndarray,
        g: np.ndarray,
        A: np.ndarray,
        b: np.ndarray,
        C: np.ndarray,
        l: np.ndarray,
        u: np.ndarray,
    ) -> tuple[np.ndarray, str, int]:
        # Rows mix newtons, metres per s² and unit-norm cone rows; normalising each
        # row keeps ProxQP's infeasibility detection from firing on scaling alone.
        equality_scale = 1.0 / np.maximum(np.sqrt(np.einsum("ij,ij->i", A, A)), _ROW_NORM_FLOOR)
        inequality_scale = 1.0 / np.maximum(np.sqrt(np.einsum("ij,ij->i", C, C)), _ROW_NORM_FLOOR)
        A_scaled = A * equality_scale[:, None]
        b_scaled = b * equality_scale
        C_scaled = C * inequality_scale[:, None]
        l_scaled = np.maximum(l * inequality_scale, -INFINITE_VALUE)
        u_scaled = np.minimum(u * inequality_scale, INFINITE_VALUE)
        key = (H.shape[0], A.shape[0], C.shape[0])
        if self._qp is None or key != self._key:
            qp = self._create_proxqp(key)
            qp.init(H, g, A_scaled, b_scaled, C_scaled, l_scaled, u_scaled)
            self._qp, self._key = qp, key
        else:
            qp = self._qp
            qp.update(H, g, A_scaled, b_scaled, C_scaled, l_scaled, u_scaled)
        qp.solve()
        # Every later solve of this object starts from its previous result (the
        # first one, right after init, from ProxQP's equality-constrained guess).
        qp.settings.initial_guess = _WARM_START
        info = qp.results.info
        iterations = int(info.iter)
        if info.status != _PROXQP_SOLVED:
            # One cold retry without the preconditioner before reporting a failure.
            qp = self._create_proxqp(key)
            qp.init(
                H,
                g,
                A_scaled,
                b_scaled,
                C_scaled,
                l_scaled,
                u_scaled,
                compute_preconditioner=False,
            )
            qp.solve()
            qp.settings.initial_guess = _WARM_START
            self._qp = qp
            info = qp.results.info
            iterations += int(info.iter)
        return np.array(qp.results.x), str(info.status.name), iterations

    def _create_proxqp(self, key: tuple[int, int, int]) -> Any:
        qp = proxsuite.proxqp.dense.QP(*key)
        qp.settings.eps_abs = SOLVER_ACCURACY
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = MAX_ITERATIONS
        qp.settings.max_iter_in = MAX_INNER_ITERATIONS
        qp.settings.eps_primal_inf = INFEASIBILITY_TOLERANCE
        qp.settings.eps_dual_inf = INFEASIBILITY_TOLERANCE
        self.creations += 1
        return qp

    def _solve_daqp(
        self,
        H: np.ndarray,
        g: np.ndarray,
        A: np.ndarray,
        b: np.ndarray,
        C: np.ndarray,
        l: np.ndarray,
        u: np.ndarray,
        bounds: tuple[np.ndarray, np.ndarray] | None = None,
        column_scale: np.ndarray | None = None,
    ) -> tuple[np.ndarray, str, int]:
        import daqp

        equalities = A.shape[0]
        if bounds is not None and len(bounds[0]):
            rows, columns = bounds
            kept = self._kept_rows(C.shape[0], rows)
            count = int(columns.max()) + 1  # DAQP bounds x[0:count]
            unit = 1.0 if column_scale is None else column_scale[columns]
            simple = count
            bound_lower = np.full(count, -INFINITE_VALUE)
            bound_upper = np.full(count, INFINITE_VALUE)
            bound_lower[columns] = l[rows] / unit
            bound_upper[columns] = u[rows] / unit
            C, l, u = C[kept], l[kept], u[kept]
        else:
            simple = 0
            bound_lower = bound_upper = np.zeros(0)
        inequalities = C.shape[0]
        matrix = np.empty((equalities + inequalities, H.shape[0]))
        matrix[:equalities] = A
        matrix[equalities:] = C
        upper = np.concatenate([bound_upper, b, u])
        lower = np.concatenate([bound_lower, b, l])
        key = (simple, equalities, inequalities)
        sense = self._senses.get(key)
        if sense is None:
            sense = np.zeros(simple + equalities + inequalities, dtype=np.intc)
            sense[simple : simple + equalities] = 5
            self._senses[key] = sense
        options = {}
        if self._previous is not None and self._previous.shape == g.shape:
            options["primal_start"] = self._previous
        x, _, flag, info = daqp.solve(
            np.ascontiguousarray(H), g, matrix, upper, lower, sense.copy(), **options
        )
        return np.asarray(x, dtype=float), f"daqp:{int(flag)}", int(info.get("iterations", 0))

    def _kept_rows(self, count: int, removed: np.ndarray) -> np.ndarray:
        """Return the rows of a C of ``count`` rows that are not in ``removed`` (cached)."""
        key = (count, removed.tobytes())
        kept = self._kept.get(key)
        if kept is None:
            mask = np.ones(count, dtype=bool)
            mask[removed] = False
            kept = np.flatnonzero(mask)
            self._kept = {key: kept}
        return kept
