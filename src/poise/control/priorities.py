r"""Task priorities: weighted, strict (a cascade of QPs) and the chapter's null-space form.

``"weighted"``
    One QP; every task contributes its own weight, levels are ignored.
``"strict"`` (default)
    A cascade: level 0 is solved first; level k is then solved with the tasks of
    every level above held at the values they reached, :math:`A_j x = A_j x^*_j`,
    as equalities (at their exact target :math:`b_j` when they reached it to
    :data:`ACHIEVED_TOLERANCE`). This is the lexicographic optimum *under all the QP's
    constraints* (cones, torque bounds, joint limits), for any number of levels.
    If a level cannot keep the levels above exactly (numerically), those rows are
    retried as heavily weighted costs — slack on the task level — and the result
    says so (``"priority:<k>"`` among the blocking constraints).

    The shortcut (``shortcut=True``, :attr:`ControllerSettings.strict_shortcut`, the
    default): when every task above the last level can be held at its target at
    once, each of those levels reaches the least residual there is, zero, and the
    lexicographic optimum is the single QP of the last level with all of them as
    equalities :math:`A_j x = b_j`. That QP is solved first; only when it is
    infeasible does the cascade run (and the shortcut waits
    :data:`SHORTCUT_COOLDOWN` steps before it is tried again). One QP instead of
    one per level. It differs from the cascade in one respect: the cascade holds a
    level above at :math:`A_j x^*_j` when its own optimum missed the target by more
    than :data:`ACHIEVED_TOLERANCE` — the regularisation's pull, a few 1e-4 m/s² for
    a hand — where the shortcut holds it at its target, which is the lexicographic
    optimum without that bias.
``"nullspace"``
    The chapter's single QP (3.52)–(3.53), with each lower task projected in the
    null space of the higher ones. Taken as written, the lower target ignores what
    the higher task does to the lower quantity: with
    :math:`\dot\nu = J_h^+ b_h + P_h z` the CoM acceleration is
    :math:`J_g\dot\nu = J_g J_h^+ b_h + J_g P_h z`, so the lower target must be
    corrected to :math:`b_g - J_g J_h^+ b_h` (``nullspace_correction=True``, the
    default), where :math:`b = \ddot x^{des} - \dot J \nu`. The projector also
    ignores the QP's own equalities; here the contact rows :math:`J_c\dot\nu =
    -\dot J_c\nu` are stacked above the first task, :math:`P_k = I - S_k^+ S_k`,
    :math:`S_k = [J_c; A_0; \dots; A_{k-1}]`, so that the decomposition holds on the
    constraint manifold. The form is exact only while no inequality is active; the
    cascade is, which is why it is the default.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Final, Literal

import numpy as np

from poise.control.constraints import ConstraintSet
from poise.control.objective import Regularisation, TaskRows, build_objective
from poise.control.relaxation import solve_relaxed
from poise.control.solver import QPSolution, QPWorkspace
from poise.errors import SolverError

__all__ = [
    "PRIORITIES",
    "SHORTCUT_COOLDOWN",
    "Priority",
    "PrioritySolution",
    "ShortcutMemo",
    "build_nullspace_rows",
    "solve_prioritized",
]

Priority = Literal["strict", "weighted", "nullspace"]
PRIORITIES: Final[tuple[str, ...]] = ("strict", "weighted", "nullspace")

ACHIEVED_TOLERANCE: Final[float] = 1e-4
"""A task whose residual ‖A x* − b‖ at its level is at most this [task units per s²] is
held at its exact target b by the levels below, not at A x*: the small regularisation
that picks x* would otherwise be frozen into the levels below as a bias (for instance
a body sagging to save contact force, seen as a slow drift of the CoP)."""

PINV_TOLERANCE: Final[float] = 1e-8
"""Relative singular-value cut-off of the pseudo-inverses of the null-space form."""

SHORTCUT_COOLDOWN: Final[int] = 20
"""Steps the strict shortcut waits, after its QP was infeasible, before it is tried again."""


class ShortcutMemo:
    """What the strict shortcut remembers across steps: how long it must still wait."""

    def __init__(self) -> None:
        self.wait = 0
        self.tries = 0
        self.failures = 0
        self.stale_cascade = False
        """Whether the cascade's workspaces hold results older than the last step."""


@dataclass(frozen=True)
class PrioritySolution:
    """The final decision vector and how it was obtained."""

    x: np.ndarray
    status: Literal["solved", "relaxed"]
    blocking: tuple[str, ...]
    iterations: int
    variables: int
    equalities: int
    inequalities: int
    levels: int


def _levels(rows: Sequence[TaskRows]) -> list[list[TaskRows]]:
    grouped: dict[int, list[TaskRows]] = {}
    for task in rows:
        grouped.setdefault(task.level, []).append(task)
    return [grouped[level] for level in sorted(grouped)]


def build_nullspace_rows(
    rows: Sequence[TaskRows], constraints: ConstraintSet, corrected: bool = True
) -> list[TaskRows]:
    r"""Return the rows of the null-space form (3.52)–(3.53), corrected or as written.

    Only the acceleration columns are projected; columns on τ or on the wrenches
    (a force task) are kept as they are.
    """
    nv = constraints.layout.velocity_size
    stack: list[np.ndarray] = []
    targets: list[np.ndarray] = []
    if corrected:
        for block in constraints.equality_blocks:
            if block.name.startswith("contact_acceleration"):
                stack.append(constraints.A[block.start : block.stop, :nv])
                targets.append(constraints.b[block.start : block.stop])
    result: list[TaskRows] = []
    for level in _levels(rows):
        level_rows = []
        if stack:
            S = np.vstack(stack)
            pseudo_inverse = np.linalg.pinv(S, rcond=PINV_TOLERANCE)
            projector = np.eye(nv) - pseudo_inverse @ S
            particular = pseudo_inverse @ np.concatenate(targets)
        for task in level:
            A = task.A.copy()
            b = task.b.copy()
            if stack:
                acceleration = task.A[:, :nv]
                A[:, :nv] = acceleration @ projector
                if corrected:
                    b = b - acceleration @ particular
            level_rows.append(TaskRows(task.name, task.level, A, b, task.weights))
        result.extend(level_rows)
        for task in level:
            stack.append(task.A[:, :nv])
            targets.append(task.b)
    return result


def _solve_one(
    workspace: QPWorkspace,
    relaxed_workspace: QPWorkspace,
    H: np.ndarray,
    g: np.ndarray,
    A: np.ndarray,
    b: np.ndarray,
    constraints: ConstraintSet,
    relaxation_weight: float,
) -> tuple[np.ndarray, QPSolution, tuple[str, ...]]:
    solution = workspace.solve(
        H,
        g,
        A,
        b,
        constraints.C,
        constraints.l,
        constraints.u,
        constraints.column_scale,
        constraints.bounds,
    )
    if solution.status == "solved":
        return solution.x, solution, ()
    relaxed = solve_relaxed(
        relaxed_workspace,
        H,
        g,
        A,
        b,
        constraints.C,
        constraints.l,
        constraints.u,
        constraints.equality_blocks,
        constraints.inequality_blocks,
        relaxation_weight,
        constraints.column_scale,
    )
    if relaxed.solution.status != "solved" and relaxed_workspace.solver != "daqp":
        # The relaxed QP is always feasible; an iterative solver may still stall on
        # its scaling, so the active-set solver gets a second try.
        relaxed = solve_relaxed(
            QPWorkspace("daqp"),
            H,
            g,
            A,
            b,
            constraints.C,
            constraints.l,
            constraints.u,
            constraints.equality_blocks,
            constraints.inequality_blocks,
            relaxation_weight,
            constraints.column_scale,
        )
    if relaxed.solution.status != "solved":
        raise SolverError(
            f"the whole-body QP failed ({solution.solver_status}, primal residual "
            f"{solution.primal_residual:.3g}) and so did its relaxation "
            f"({relaxed.solution.solver_status}, residual "
            f"{relaxed.solution.primal_residual:.3g}); check the contacts and the task targets"
        )
    return relaxed.x, relaxed.solution, relaxed.blocking or ("unidentified",)


def solve_prioritized(
    rows: Sequence[TaskRows],
    constraints: ConstraintSet,
    regularisation: Regularisation,
    priority: str,
    workspaces: dict[str, QPWorkspace],
    solver: str,
    relaxation_weight: float,
    nullspace_correction: bool = True,
    shortcut: ShortcutMemo | None = None,
) -> PrioritySolution:
    """Solve the step's QP (or cascade) under ``priority``; raise only if relaxation fails.

    ``shortcut``, kept by the caller across steps, enables the strict shortcut of the
    module docstring (``None``: the cascade always runs).
    """
    if priority not in PRIORITIES:
        raise SolverError(f"priority must be one of {PRIORITIES}, got {priority!r}")

    def workspace(key: str) -> QPWorkspace:
        if key not in workspaces:
            workspaces[key] = QPWorkspace(solver)
        return workspaces[key]

    A0, b0 = constraints.A, constraints.b
    if priority != "strict" or len({task.level for task in rows}) <= 1:
        used = rows
        if priority == "nullspace":
            used = build_nullspace_rows(rows, constraints, nullspace_correction)
        H, g = build_objective(used, constraints, regularisation)
        x, solution, blocking = _solve_one(
            workspace("single"), workspace("relaxed"), H, g, A0, b0, constraints, relaxation_weight
        )
        return PrioritySolution(
            x,
            "relaxed" if blocking else "solved",
            blocking,
            solution.iterations,
            H.shape[0],
            A0.shape[0],
            constraints.C.shape[0],
            1,
        )
    levels = _levels(rows)
    if shortcut is not None:
        direct = _solve_shortcut(levels, constraints, regularisation, workspace, shortcut)
        if direct is not None:
            shortcut.stale_cascade = True
            return direct
        if shortcut.stale_cascade:
            # The levels' workspaces were last used before the shortcut took over: a
            # warm start from that far back can stall ProxQP, so they start afresh.
            for key in [key for key in workspaces if key.startswith(("level:", "soft:"))]:
                del workspaces[key]
            shortcut.stale_cascade = False
    fixed_A: list[np.ndarray] = []
    fixed_b: list[np.ndarray] = []
    fixed_rows: list[TaskRows] = []
    x = np.zeros(constraints.layout.size)
    iterations = 0
    all_blocking: list[str] = []
    equalities = A0.shape[0]
    for index, level in enumerate(levels):
        H, g = build_objective(level, constraints, regularisation)
        if fixed_A:
            A = np.vstack([A0, *fixed_A])
            b = np.concatenate([b0, *fixed_b])
        else:
            A, b = A0, b0
        equalities = max(equalities, A.shape[0])
        solution = workspace(f"level:{index}").solve(
            H,
            g,
            A,
            b,
            constraints.C,
            constraints.l,
            constraints.u,
            constraints.column_scale,
            constraints.bounds,
        )
        if solution.status == "solved":
            x = solution.x
            iterations += solution.iterations
        elif fixed_A:
            # Slack on the task level: hold the levels above as heavy costs instead.
            held = [
                TaskRows(t.name, t.level, t.A, value, np.full(t.A.shape[0], relaxation_weight))
                for t, value in zip(fixed_rows, fixed_b, strict=True)
            ]
            H, g = build_objective([*held, *level], constraints, regularisation)
            x, relaxed, blocking = _solve_one(
                workspace(f"soft:{index}"),
                workspace("relaxed"),
                H,
                g,
                A0,
                b0,
                constraints,
                relaxation_weight,
            )
            iterations += relaxed.iterations
            all_blocking.extend([f"priority:{index}", *blocking])
        else:
            x, relaxed, blocking = _solve_one(
                workspace(f"level:{index}"),
                workspace("relaxed"),
                H,
                g,
                A,
                b,
                constraints,
                relaxation_weight,
            )
            iterations += relaxed.iterations
            all_blocking.extend(blocking)
        for task in level:
            reached = task.A @ x
            achieved = float(np.linalg.norm(reached - task.b)) <= ACHIEVED_TOLERANCE
            fixed_A.append(task.A)
            fixed_b.append(task.b if achieved else reached)
            fixed_rows.append(task)
    return PrioritySolution(
        x,
        "relaxed" if all_blocking else "solved",
        tuple(dict.fromkeys(all_blocking)),
        iterations,
        constraints.layout.size,
        equalities,
        constraints.C.shape[0],
        len(levels),
    )


def _solve_shortcut(
    levels: list[list[TaskRows]],
    constraints: ConstraintSet,
    regularisation: Regularisation,
    workspace: Callable[[str], QPWorkspace],
    memo: ShortcutMemo,
) -> PrioritySolution | None:
    """The last level's QP with every level above at its target, or ``None`` if infeasible."""
    if memo.wait > 0:
        memo.wait -= 1
        return None
    held = [task for level in levels[:-1] for task in level]
    A = np.vstack([constraints.A, *(task.A for task in held)])
    b = np.concatenate([constraints.b, *(task.b for task in held)])
    H, g = build_objective(levels[-1], constraints, regularisation)
    memo.tries += 1
    solution = workspace("shortcut").solve(
        H,
        g,
        A,
        b,
        constraints.C,
        constraints.l,
        constraints.u,
        constraints.column_scale,
        constraints.bounds,
    )
    if solution.status != "solved":
        memo.failures += 1
        memo.wait = SHORTCUT_COOLDOWN
        return None
    return PrioritySolution(
        solution.x,
        "solved",
        (),
        solution.iterations,
        constraints.layout.size,
        A.shape[0],
        constraints.C.shape[0],
        len(levels),
    )
