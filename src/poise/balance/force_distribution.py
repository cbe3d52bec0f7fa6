r"""Least-norm contact forces that transmit a given total wrench (a QP, §3.5).

Given a stance and a total contact wrench :math:`w = (f, \tau)` [N, N·m] at a point
:math:`O` (world axes), the contact forces are not unique as soon as there are more
than the six independent unknowns a rigid body fixes. This module picks the
distribution of least Euclidean norm inside the friction cones:

.. math::

    \min_{\lambda \ge 0} \ \tfrac12 \sum_p \|f_p(\lambda)\|^2
    \quad \text{s.t.} \quad G \lambda = w, \qquad
    f^{\min}_c \le N_c \lambda \le f^{\max}_c,

with :math:`G` (6, K) the stance's stacked wrench generators at :math:`O` (3.16,
3.29), :math:`f_p(\lambda) = \sum_{k \in p} d_k \lambda_k` the force at point
:math:`p` (world axes, N) and :math:`N_c` the normal force of contact :math:`c`.
Polyhedral cones (``friction="pyramid"``) make it a QP solved by ProxSuite; exact
cones (``friction="exact"``) a second-order cone program solved by Clarabel
(:mod:`poise.balance.exact_friction`). Soft-finger torsion is a moment, not a
force: it does not enter the norm. An unreachable wrench is an answer
(``feasible=False``), not an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import proxsuite

from poise.balance._result_arrays import freeze_array_fields
from poise.balance.exact_friction import build_exact_force_program
from poise.contact.stance import Stance
from poise.errors import ContactError, ShapeError, SolverError

__all__ = [
    "DISTRIBUTION_TOLERANCE",
    "RESIDUAL_TOLERANCE",
    "ForceDistribution",
    "solve_force_distribution",
]

DISTRIBUTION_TOLERANCE: Final[float] = 1e-9  # [-], ProxSuite's absolute accuracy per unit weight
"""ProxSuite's primal, dual and duality-gap tolerances on the program scaled by the force
norm. The gap is checked too: the Hessian in the generator weights is only semi-definite,
and without the gap ProxSuite stops with forces up to ~1e-6 of the load off the least
norm; with it they are within ~1e-8 of the load."""
RESIDUAL_TOLERANCE: Final[float] = 1e-6  # [-], wrench residual per unit force accepted as exact


@dataclass(frozen=True)
class ForceDistribution:
    """Contact forces transmitting a wrench, or the answer that none can.

    Attributes:
        feasible: whether forces inside the cones transmit the wrench.
        points: (P, 3) [m] the points bearing forces, world frame.
        forces: (P, 3) [N] the force at each point, world axes (zeros if infeasible).
        moments: (P, 3) [N·m] the free moment at each point (soft-finger torsion about
            the normal), world axes.
        contact_index: (P,) index in the stance of each point's contact.
        wrench: (6,) the requested wrench at :attr:`point`.
        point: (3,) [m] where wrenches are expressed.
        friction: ``"exact"`` or the pyramid's label (``"inner"``, ``"outer"``).
    """

    feasible: bool
    points: np.ndarray
    forces: np.ndarray
    moments: np.ndarray
    contact_index: np.ndarray
    wrench: np.ndarray
    point: np.ndarray
    friction: str

    def __post_init__(self) -> None:
        freeze_array_fields(
            self, ("points", "forces", "moments", "contact_index", "wrench", "point"), dtype=None
        )

    def compute_residual(self) -> float:
        """Return ‖wrench of the forces − requested wrench‖ [N, N·m] (0 when exact)."""
        moment = np.cross(self.points - self.point, self.forces).sum(axis=0)
        moment = moment + self.moments.sum(axis=0)
        total = np.concatenate([self.forces.sum(axis=0), moment])
        return float(np.linalg.norm(total - self.wrench))


def _check_wrench(wrench: Any) -> np.ndarray:
    array = np.asarray(wrench, dtype=float)
    if array.shape != (6,) or not np.all(np.isfinite(array)):
        raise ShapeError(
            f"wrench must be 6 finite numbers (fx, fy, fz, tx, ty, tz), got shape {array.shape}"
        )
    return array


def solve_force_distribution(
    stance: Stance,
    wrench: Any,
    point: Any = (0.0, 0.0, 0.0),
    *,
    friction: str = "pyramid",
    edges: int | None = 8,
    approximation: str = "inner",
) -> ForceDistribution:
    """Return the least-norm contact forces of ``stance`` transmitting ``wrench`` at ``point``.

    ``friction`` is ``"pyramid"`` (``edges``-sided ``approximation`` pyramids, a
    ProxSuite QP) or ``"exact"`` (round cones, a Clarabel SOCP).
    """
    target = _check_wrench(wrench)
    origin = np.asarray(point, dtype=float)
    if origin.shape != (3,):
        raise ShapeError(f"point must have shape (3,), got {origin.shape}")
    scale = max(float(np.linalg.norm(target[:3])), 1.0)  # [N], conditions the program
    if friction == "exact":
        return _solve_exact(stance, target, origin, scale)
    if friction != "pyramid":
        raise ContactError(f"friction must be 'pyramid' or 'exact', got {friction!r}")
    generators = stance.compute_generators(origin, edges, approximation)
    G = generators.wrench_generators
    count = G.shape[1]
    unique_points, point_of_column = np.unique(
        np.round(generators.application_points, 12), axis=0, return_inverse=True
    )
    point_of_column = point_of_column.reshape(-1)
    # H = Σ_p D_pᵀ D_p with D_p the force directions of point p's columns
    directions = generators.force_directions
    H = np.zeros((count, count))
    for index in range(len(unique_points)):
        columns = np.flatnonzero(point_of_column == index)
        block = directions[:, columns]
        H[np.ix_(columns, columns)] = block.T @ block
    normal = generators.normal_force_matrix
    C = np.vstack([np.eye(count), normal])
    lower = np.concatenate([np.zeros(count), generators.min_normal_force / scale])
    upper = np.concatenate(
        [np.full(count, 1e20), np.minimum(generators.max_normal_force / scale, 1e20)]
    )
    qp = proxsuite.proxqp.dense.QP(count, 6, C.shape[0])
    qp.settings.eps_abs = DISTRIBUTION_TOLERANCE
    qp.settings.eps_rel = 0.0
    qp.settings.check_duality_gap = True
    qp.settings.eps_duality_gap_abs = DISTRIBUTION_TOLERANCE
    qp.settings.eps_duality_gap_rel = 0.0
    qp.settings.verbose = False
    qp.init(H, np.zeros(count), G, target / scale, C, lower, upper)
    qp.solve()
    status = qp.results.info.status
    owners = generators.contact_index
    point_owner = np.zeros(len(unique_points), dtype=int)
    point_owner[point_of_column] = owners
    label = generators.approximation
    zeros = np.zeros_like(unique_points)
    if status in (
        proxsuite.proxqp.PROXQP_PRIMAL_INFEASIBLE,
        proxsuite.proxqp.PROXQP_MAX_ITER_REACHED,
    ):
        return ForceDistribution(
            False, unique_points, zeros, zeros, point_owner, target, origin, label
        )
    if status != proxsuite.proxqp.PROXQP_SOLVED:
        raise SolverError(
            f"ProxSuite returned status {status} for the force distribution; expected solved "
            "or primal infeasible; check the stance and the wrench's scale"
        )
    weights = np.maximum(np.asarray(qp.results.x, dtype=float), 0.0) * scale
    forces = np.zeros_like(unique_points)
    np.add.at(forces, point_of_column, (directions * weights).T)
    lever = generators.application_points - origin
    free = G[3:] - np.cross(lever, directions.T).T
    moments = np.zeros_like(unique_points)
    np.add.at(moments, point_of_column, (free * weights).T)
    distribution = ForceDistribution(
        True, unique_points, forces, moments, point_owner, target, origin, label
    )
    if distribution.compute_residual() > RESIDUAL_TOLERANCE * scale:
        return ForceDistribution(
            False, unique_points, zeros, zeros, point_owner, target, origin, label
        )
    return distribution


def _solve_exact(
    stance: Stance, target: np.ndarray, origin: np.ndarray, scale: float
) -> ForceDistribution:
    program = build_exact_force_program(stance, origin)
    owners = np.concatenate(
        [np.full(len(contact.points), index) for index, contact in enumerate(stance.contacts)]
    )
    solution = program.solve(target / scale, least_norm=True, force_scale=scale)
    zeros = np.zeros_like(program.points)
    if solution.status != "optimal" or solution.forces is None or solution.torsions is None:
        return ForceDistribution(
            False, program.points, zeros, zeros, owners, target, origin, "exact"
        )
    moments = np.zeros_like(program.points)
    fingers = [
        index for index, contact in enumerate(stance.contacts) if contact.kind == "soft_finger"
    ]
    for torsion, index in zip(solution.torsions, fingers, strict=False):
        slot = int(np.flatnonzero(owners == index)[0])
        moments[slot] = torsion * scale * stance.contacts[index].normal
    return ForceDistribution(
        True, program.points, solution.forces * scale, moments, owners, target, origin, "exact"
    )
