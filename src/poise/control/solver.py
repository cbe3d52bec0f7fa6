r"""QP solvers behind one workspace object kept across control steps.

:class:`QPWorkspace` solves :math:`\min \tfrac12 x^T H x + g^T x` s.t.
:math:`A x = b`, :math:`l \le C x \le u`. With ``"proxqp"`` (default) it keeps a
ProxSuite dense ProxQP object, re-created only when the problem's size
changes, and warm-starts each solve from the previous result. ``"daqp"`` calls
the DAQP dual active-set solver (equalities as ``sense = 5`` rows), warm-started
from the previous primal solution, on the least-distance form of the QP
(:func:`_least_distance_form`: the Cholesky factor of H taken by LAPACK, the
constraint rows mapped by BLAS, so that DAQP's own set-up — most of its time on
the whole-body QP — has nothing left to factor).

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
from scipy.linalg import lapack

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

EQUALITY_RANK_TOLERANCE: Final[float] = 1e-9
"""Pivots of the equality rows' QR below this fraction of the largest count as zero
[-] (dependent rows: the redundant contact rows, a level's rows already held above)."""

_DAQP_EQUALITY_REDUCTION_OFF: Final[int] = -1
"""DAQP's ``eq_reduction`` setting that keeps the equalities as always-active rows:
given :math:`H = I`, its elimination costs more than the rows it would remove.
Linearly dependent rows (which DAQP's working set cannot hold) are dropped first
(:func:`_independent_rows`); a step whose working set DAQP still finds
overdetermined, or infeasible, is solved again with DAQP's own elimination
(:data:`_DAQP_EQUALITY_REDUCTION_AUTO`)."""
_DAQP_EQUALITY_REDUCTION_AUTO: Final[int] = 0
_DAQP_RETRIED_FLAGS: Final[frozenset[int]] = frozenset({-1, -6})  # infeasible, overdetermined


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


def _least_distance_form(H: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    r"""Return :math:`(R, R^{-1})`, :math:`H = R^T R` (R upper triangular), or None.

    With :math:`y = R x` the QP :math:`\min \tfrac12 x^T H x + g^T x` s.t. rows
    :math:`a^T x` becomes the least-distance problem :math:`\min \tfrac12 \|y\|^2 +
    (R^{-T} g)^T y` s.t. rows :math:`(a^T R^{-1})\, y`, with the same bounds: the
    same problem, whose solution maps back as :math:`x = R^{-1} y`. None when the
    Cholesky factorisation fails (H not numerically positive definite).
    """
    # H is symmetric: its transpose is the same matrix, already in LAPACK's order.
    R, info = lapack.dpotrf(H.T, lower=0, clean=1)
    if info != 0:
        return None
    R_inverse, info = lapack.dtrtri(R, lower=0)
    if info != 0 or not np.isfinite(R_inverse).all():
        return None
    return R, R_inverse


def _independent_rows(E: np.ndarray) -> np.ndarray:
    r"""Return the indices of a maximal set of linearly independent rows of ``E``.

    From the QR factorisation with column pivoting :math:`E^T P = Q R_E` (LAPACK
    ``geqp3``): the first :math:`r` pivots, :math:`r` the diagonal entries of
    :math:`R_E` above :data:`EQUALITY_RANK_TOLERANCE` of the largest. A dropped row is
    a combination of the kept ones, and holds at their solution when the right-hand
    side is consistent — which the caller checks on the returned point.
    """
    count = E.shape[0]
    if count == 0:
        return np.zeros(0, dtype=int)
    factors, pivots, _, _, info = lapack.dgeqp3(E.T)
    diagonal = np.abs(np.diagonal(factors))
    if info != 0 or not diagonal[0] > 0.0:
        return np.zeros(0, dtype=int) if info == 0 else np.arange(count)
    rank = int(np.count_nonzero(diagonal > EQUALITY_RANK_TOLERANCE * diagonal[0]))
    if rank == count:
        return np.arange(count)
    return np.sort(pivots[:rank] - 1)  # geqp3's pivots count from 1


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
        self._identities: dict[int, np.ndarray] = {}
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

        ``column_scale`` :math:`d` (n,) makes ProxQP solve in :math:`\tilde x = x / d`
        (e.g. wrenches in units of the body weight) so that its absolute tolerances
        mean the same for every block; ``x`` is returned in the original units. DAQP's
        least-distance form is the same in any column units and ignores it.
        ``bounds`` ``(rows, columns)`` says that row ``rows[k]`` of C is the unit row
        of variable ``columns[k]`` (a bound on one variable, as the joint limits are):
        DAQP then takes those rows of :math:`R^{-1}` straight from the factor, without
        a product; the problem, and its solution, are the same. ProxQP ignores it.
        """
        start = time.perf_counter()
        if self.solver == "daqp":
            # The least-distance form y = R x is the same in any column units (scaling
            # x by D scales R by D), so DAQP's path needs no column scaling.
            x, status, iterations = self._solve_daqp(H, g, A, b, C, l, u, bounds)
            return self._finish(x, status, iterations, start, A, b, C, l, u, None)
        if column_scale is None:
            H_s, g_s, A_s, C_s = H, g, A, C
        else:
            if column_scale is not self._scale:
                self._scale = column_scale
                self._scale_outer = np.outer(column_scale, column_scale)
            H_s = H * self._scale_outer
            g_s, A_s, C_s = g * column_scale, A * column_scale, C * column_scale
        x, status, iterations = self._solve_proxqp(H_s, g_s, A_s, b, C_s, l, u)
        if column_scale is not None:
            x = x * column_scale
        return self._finish(x, status, iterations, start, A, b, C, l, u, column_scale)

    def _finish(
        self,
        x: np.ndarray,
        status: str,
        iterations: int,
        start: float,
        A: np.ndarray,
        b: np.ndarray,
        C: np.ndarray,
        l: np.ndarray,
        u: np.ndarray,
        column_scale: np.ndarray | None,
    ) -> QPSolution:
        """Check the solver's point against the constraints and keep it for warm starts."""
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
    ) -> tuple[np.ndarray, str, int]:
        r"""Solve with DAQP as a least-distance problem (see :func:`_least_distance_form`).

        DAQP forms :math:`M = [A; C] R^{-1}` itself with plain loops; given
        :math:`H = I` it skips that, and LAPACK's factorisation and BLAS's product do it
        several times faster. A Hessian that is not numerically positive definite (no
        Cholesky factor) is passed to DAQP as it is.
        """
        import daqp

        if bounds is not None and len(bounds[0]):
            rows, columns = bounds
            kept = self._kept_rows(C.shape[0], rows)
            bound_lower, bound_upper = l[rows], u[rows]
            C, l, u = C[kept], l[kept], u[kept]
        else:
            columns = np.zeros(0, dtype=int)
            bound_lower = bound_upper = np.zeros(0)
        equalities, inequalities = A.shape[0], C.shape[0]
        factor = _least_distance_form(H)
        if factor is None:
            return self._solve_daqp_direct(
                daqp, H, g, A, b, C, l, u, columns, bound_lower, bound_upper
            )
        R, R_inverse = factor
        n = H.shape[0]
        bounded = len(columns)
        equality_matrix = A @ R_inverse
        independent = _independent_rows(equality_matrix)
        equalities = len(independent)
        matrix = np.empty((bounded + equalities + inequalities, n))
        # e_jᵀ x = e_jᵀ R⁻¹ y: a bound on x_j is a row of R⁻¹ in y = R x.
        np.take(R_inverse, columns, axis=0, out=matrix[:bounded])
        np.take(equality_matrix, independent, axis=0, out=matrix[bounded : bounded + equalities])
        np.matmul(C, R_inverse, out=matrix[bounded + equalities :])
        kept_b = b[independent]
        upper = np.concatenate([bound_upper, kept_b, u])
        lower = np.concatenate([bound_lower, kept_b, l])
        key = (-bounded, equalities, inequalities)
        sense = self._senses.get(key)
        if sense is None:
            sense = np.zeros(bounded + equalities + inequalities, dtype=np.intc)
            sense[bounded : bounded + equalities] = 5
            self._senses[key] = sense
        identity = self._identities.get(n)
        if identity is None:
            identity = self._identities[n] = np.eye(n)
        options: dict[str, Any] = {}
        if self._previous is not None and self._previous.shape == g.shape:
            options["primal_start"] = R @ self._previous
        linear = R_inverse.T @ g
        y, _, flag, info = daqp.solve(
            identity,
            linear,
            matrix,
            upper,
            lower,
            sense.copy(),
            eq_reduction=_DAQP_EQUALITY_REDUCTION_OFF,
            **options,
        )
        iterations = int(info.get("iterations", 0))
        if flag in _DAQP_RETRIED_FLAGS:
            # Nearly dependent equalities (a pivot of DAQP's working-set factor under
            # its tolerance): DAQP's own elimination of the equalities copes with them.
            y, _, flag, info = daqp.solve(
                identity,
                linear,
                matrix,
                upper,
                lower,
                sense.copy(),
                eq_reduction=_DAQP_EQUALITY_REDUCTION_AUTO,
            )
            iterations += int(info.get("iterations", 0))
        x = R_inverse @ np.asarray(y, dtype=float)
        return x, f"daqp:{int(flag)}", iterations

    def _solve_daqp_direct(
        self,
        daqp: Any,
        H: np.ndarray,
        g: np.ndarray,
        A: np.ndarray,
        b: np.ndarray,
        C: np.ndarray,
        l: np.ndarray,
        u: np.ndarray,
        columns: np.ndarray,
        bound_lower: np.ndarray,
        bound_upper: np.ndarray,
    ) -> tuple[np.ndarray, str, int]:
        """Solve with DAQP on H as given, the bounds on x as DAQP's simple bounds."""
        equalities, inequalities = A.shape[0], C.shape[0]
        simple = int(columns.max()) + 1 if len(columns) else 0  # DAQP bounds x[0:simple]
        lower_simple = np.full(simple, -INFINITE_VALUE)
        upper_simple = np.full(simple, INFINITE_VALUE)
        lower_simple[columns] = bound_lower
        upper_simple[columns] = bound_upper
        matrix = np.empty((equalities + inequalities, H.shape[0]))
        matrix[:equalities] = A
        matrix[equalities:] = C
        upper = np.concatenate([upper_simple, b, u])
        lower = np.concatenate([lower_simple, b, l])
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
