"""The QP workspace: exact solutions, both solvers agree, the solver object is reused."""

from __future__ import annotations

import numpy as np
import pytest
from _scenes import build_reach_controller
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from poise.control.solver import QPWorkspace
from poise.errors import SolverError

RNG = np.random.default_rng(5)


def _random_qp(n: int = 8, equalities: int = 2, inequalities: int = 6):
    factor = RNG.standard_normal((n, n))
    H = factor @ factor.T + np.eye(n)
    g = RNG.standard_normal(n)
    A = RNG.standard_normal((equalities, n))
    b = RNG.standard_normal(equalities)
    C = RNG.standard_normal((inequalities, n))
    l = np.full(inequalities, -1e20)
    u = 0.1 * np.abs(RNG.standard_normal(inequalities))
    return H, g, A, b, C, l, u


def test_equality_qp_matches_the_kkt_solution():
    """With equalities only, x solves the KKT system [H Aᵀ; A 0] [x; λ] = [−g; b]."""
    H, g, A, b, _, _, _ = _random_qp()
    kkt = np.block([[H, A.T], [A, np.zeros((2, 2))]])
    expected = np.linalg.solve(kkt, np.concatenate([-g, b]))[:8]
    for solver in ("proxqp", "daqp"):
        solution = QPWorkspace(solver).solve(H, g, A, b, np.zeros((0, 8)), np.zeros(0), np.zeros(0))
        assert solution.status == "solved"
        np.testing.assert_allclose(solution.x, expected, atol=1e-6)


def test_inequality_qp_matches_an_independent_solver():
    """ProxQP and DAQP agree with SciPy's SLSQP on a random strictly convex QP."""
    H, g, A, b, C, l, u = _random_qp()
    reference = minimize(
        lambda x: 0.5 * x @ H @ x + g @ x,
        np.zeros(8),
        jac=lambda x: H @ x + g,
        constraints=[
            {"type": "eq", "fun": lambda x: A @ x - b, "jac": lambda x: A},
            {"type": "ineq", "fun": lambda x: u - C @ x, "jac": lambda x: -C},
        ],
        method="SLSQP",
        options={"ftol": 1e-12, "maxiter": 500},
    )
    assert reference.success
    for solver in ("proxqp", "daqp"):
        solution = QPWorkspace(solver).solve(H, g, A, b, C, l, u)
        np.testing.assert_allclose(solution.x, reference.x, atol=1e-5)


def test_infeasible_qp_is_reported_failed_not_solved():
    """x₀ = 1 and x₀ ≤ 0 cannot both hold: the status says 'failed'."""
    H, g = np.eye(2), np.zeros(2)
    A, b = np.array([[1.0, 0.0]]), np.array([1.0])
    C, l, u = np.array([[1.0, 0.0]]), np.array([-1e20]), np.array([0.0])
    for solver in ("proxqp", "daqp"):
        assert QPWorkspace(solver).solve(H, g, A, b, C, l, u).status == "failed"


def test_workspace_is_reused_until_the_size_changes():
    """Steps of one size reuse the ProxQP object; a new size creates one more."""
    workspace = QPWorkspace("proxqp")
    H, g, A, b, C, l, u = _random_qp()
    for _ in range(3):
        workspace.solve(H, g + 0.01 * RNG.standard_normal(8), A, b, C, l, u)
    assert workspace.creations == 1
    workspace.solve(*_random_qp(n=9))
    assert workspace.creations == 2


def test_proxqp_and_daqp_controllers_agree(humanoid):
    """The whole-body step gives the same ν̇ with either solver."""
    q, v = humanoid.configuration, np.zeros(humanoid.model.nv)
    proxqp = build_reach_controller(humanoid, solver="proxqp").step(q, v)
    daqp = build_reach_controller(humanoid, solver="daqp").step(q, v)
    np.testing.assert_allclose(proxqp.acceleration, daqp.acceleration, atol=1e-5)


def test_unknown_solver_is_rejected_with_the_choices():
    """An unknown solver name raises SolverError listing the known ones."""
    with pytest.raises(SolverError, match="solver must be one of"):
        QPWorkspace("gurobi")


def _reference_solution(H, g, A, b, C, l, u):
    """SLSQP's solution of the QP (independent of both solvers)."""
    constraints = [{"type": "ineq", "fun": lambda x: u - C @ x, "jac": lambda x: -C}]
    finite = l > -1e19
    if finite.any():
        constraints.append(
            {"type": "ineq", "fun": lambda x: C[finite] @ x - l[finite], "jac": lambda x: C[finite]}
        )
    if len(b):
        constraints.append({"type": "eq", "fun": lambda x: A @ x - b, "jac": lambda x: A})
    reference = minimize(
        lambda x: 0.5 * x @ H @ x + g @ x,
        np.zeros(H.shape[0]),
        jac=lambda x: H @ x + g,
        constraints=constraints,
        method="SLSQP",
        options={"ftol": 1e-13, "maxiter": 1000},
    )
    assert reference.success
    return reference.x


def test_dependent_equalities_keep_the_solution():
    """A repeated equality row and a sum of two rows (consistent): same x as without them."""
    H, g, A, b, C, l, u = _random_qp()
    dependent_A = np.vstack([A, A[0], A[0] + 2.0 * A[1]])
    dependent_b = np.concatenate([b, b[:1], [b[0] + 2.0 * b[1]]])
    expected = _reference_solution(H, g, A, b, C, l, u)
    for solver in ("proxqp", "daqp"):
        solution = QPWorkspace(solver).solve(H, g, dependent_A, dependent_b, C, l, u)
        assert solution.status == "solved", solver
        np.testing.assert_allclose(solution.x, expected, atol=1e-5)


def test_daqp_inconsistent_dependent_equalities_are_reported_failed():
    """The same row with two right-hand sides has no solution: 'failed', not a made-up x."""
    H, g, A, b, C, l, u = _random_qp()
    A2 = np.vstack([A, A[0]])
    b2 = np.concatenate([b, b[:1] + 0.5])
    assert QPWorkspace("daqp").solve(H, g, A2, b2, C, l, u).status == "failed"


def test_daqp_bound_rows_give_the_same_solution_as_general_rows():
    """Rows declared as bounds on single variables (scaled columns too) change nothing."""
    H, g, A, b, C, _, _ = _random_qp()
    n = H.shape[0]
    columns = np.array([1, 4, 6])
    unit_rows = np.zeros((3, n))
    unit_rows[np.arange(3), columns] = 1.0
    C_all = np.vstack([C, unit_rows])
    l_all = np.concatenate([np.full(C.shape[0], -1e20), [-0.05, -0.1, -0.02]])
    u_all = np.concatenate([0.5 * np.ones(C.shape[0]), [0.05, 0.1, 0.02]])
    expected = _reference_solution(H, g, A, b, C_all, l_all, u_all)
    rows = np.arange(C.shape[0], C.shape[0] + 3)
    scale = np.linspace(1.0, 5.0, n)
    solution = QPWorkspace("daqp").solve(
        H, g, A, b, C_all, l_all, u_all, column_scale=scale, bounds=(rows, columns)
    )
    assert solution.status == "solved"
    np.testing.assert_allclose(solution.x, expected, atol=1e-5)


def test_daqp_solves_a_semidefinite_hessian():
    """H with a zero eigenvalue (no Cholesky factor): DAQP's regularisation still answers."""
    H = np.diag([1.0, 1.0, 0.0])
    g = np.array([-1.0, 0.0, 1.0])
    C, l, u = np.array([[0.0, 0.0, -1.0]]), np.array([-1e20]), np.array([0.0])  # x₂ ≥ 0
    solution = QPWorkspace("daqp").solve(H, g, np.zeros((0, 3)), np.zeros(0), C, l, u)
    assert solution.status == "solved"
    np.testing.assert_allclose(solution.x, [1.0, 0.0, 0.0], atol=1e-6)


def _kkt_violation(H, g, A, b, C, l, u, x, active_tolerance=1e-7):
    """Return the worst KKT violation of x: stationarity on its active set, multiplier signs.

    The active set is read off x (rows within ``active_tolerance`` of a bound); the
    multipliers are the least-squares solution of H x + g + Aᵀλ + C_Wᵀ μ = 0 with the
    sign convention μ ≥ 0 on upper bounds, μ ≤ 0 on lower bounds.
    """
    value = C @ x
    upper = np.abs(value - u) <= active_tolerance
    lower = (np.abs(value - l) <= active_tolerance) & ~upper
    rows = np.vstack([A, C[upper], C[lower]])
    multipliers, *_ = np.linalg.lstsq(rows.T, -(H @ x + g), rcond=None)
    stationarity = np.abs(H @ x + g + rows.T @ multipliers).max()
    equalities = A.shape[0]
    upper_count = int(upper.sum())
    wrong_sign = np.concatenate(
        [
            -multipliers[equalities : equalities + upper_count],
            multipliers[equalities + upper_count :],
            [0.0],
        ]
    ).max()
    return max(float(stationarity), float(wrong_sign))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_daqp_solves_random_qps_exactly(seed):
    """For any strictly convex feasible QP, DAQP returns a KKT point.

    Its x is feasible, stationary on its active set with multipliers of the right
    sign (an optimality certificate independent of the solver), and no worse than
    ProxQP's answer on the objective.
    """
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 12))
    factor = rng.standard_normal((n, n))
    H = factor @ factor.T + 1e-3 * np.eye(n)
    g = rng.standard_normal(n)
    A = rng.standard_normal((int(rng.integers(0, n // 2 + 1)), n))
    feasible = rng.standard_normal(n)
    b = A @ feasible
    C = rng.standard_normal((int(rng.integers(1, 2 * n)), n))
    slack = np.abs(rng.standard_normal(C.shape[0]))
    u = C @ feasible + slack
    l = np.where(rng.random(C.shape[0]) < 0.5, -1e20, C @ feasible - slack)
    daqp = QPWorkspace("daqp").solve(H, g, A, b, C, l, u)
    proxqp = QPWorkspace("proxqp").solve(H, g, A, b, C, l, u)
    assert daqp.status == proxqp.status == "solved"
    assert daqp.primal_residual <= 1e-8
    scale = 1.0 + np.abs(g).max() + np.abs(H).max() * np.abs(daqp.x).max()
    assert _kkt_violation(H, g, A, b, C, l, u, daqp.x) <= 1e-7 * scale

    def objective(x):
        return 0.5 * x @ H @ x + g @ x

    assert objective(daqp.x) <= objective(proxqp.x) + 1e-8 * scale
