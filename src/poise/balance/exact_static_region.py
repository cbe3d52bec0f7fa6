r"""The static CoM region with exact (round) Coulomb cones, by SOCP ray shooting (§3.5).

With the unknowns of :mod:`poise.balance.exact_friction` — each force point's local
force :math:`\ell_p` in its cone :math:`\|\ell_{p,xy}\| \le \mu\, \ell_{p,z}` (3.14), each
soft finger's torsion :math:`|\tau_c| \le \xi\, \ell_{p,z}` (3.15) — and the CoM ground
position relative to the reference point :math:`O`, :math:`z = (x, y)` [m], static
balance per unit weight reads (3.33)

.. math::

    W \begin{bmatrix}\ell \\ \tau\end{bmatrix} + \begin{bmatrix}0 \\ 0 \\ 0 \\ -y \\ x \\ 0
    \end{bmatrix} = e_z, \qquad \ell_p \in \mathcal{L}_{\mu}, \quad
    \xi\, \ell_{p,z} \pm \tau_c \ge 0,

with :math:`W` the wrench map at :math:`O` (rows :math:`f, \tau`): the contact wrench
cancels the unit weight's :math:`(0, 0, -1, -y, x, 0)`. The static CoM region is the
projection of this second-order-cone representable set on :math:`z` (plus
:math:`O`), a convex set with a curved boundary in general. It is computed by
:func:`poise.geometry.conic_projection.project_conic_set`: one Clarabel SOCP per
shot, the inner polygon's vertices on the boundary to the solver's tolerance, the
outer polygon from the supporting lines, stopped when their areas differ by at most
``area_tolerance`` (default :data:`EXACT_REGION_AREA_TOLERANCE`) of the inner one.
It lies between the regions of the inner and outer friction pyramids.

:func:`compute_exact_com_distance` answers membership robustly near the boundary:
the distance from a CoM ground position to the region is one always-feasible SOCP
(:math:`\min r` with :math:`\|z - c\| \le r`), where the feasibility program of a
point just outside may end in a numerical error instead of an infeasibility
certificate.

Normal-force bounds would make the region depend on the weight: they are left out
(the caller warns). An unbounded region is clipped to a square of half-side
``bound`` around :math:`O`, with a warning.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Any, Final

import clarabel
import numpy as np
from scipy import sparse

from poise.balance.exact_friction import build_exact_force_program
from poise.contact.stance import Stance
from poise.errors import ShapeError, SolverError
from poise.geometry.conic_projection import ConicProjectionResult, project_conic_set

__all__ = [
    "EXACT_REGION_AREA_TOLERANCE",
    "compute_exact_com_distance",
    "project_exact_static_region",
]

EXACT_REGION_AREA_TOLERANCE: Final[float] = 1e-5  # [-] (outer area - inner area) / inner area
"""Default relative area gap at which the exact-friction region's ray shooting stops."""

_TORQUE_X, _TORQUE_Y = 3, 4
_UNIT_WEIGHT: Final = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # e_z, force first


def _without_force_bounds(stance: Stance) -> Stance:
    """The stance with its contacts' normal-force bounds removed (the region has no mass)."""
    return Stance(
        [
            dataclasses.replace(contact, min_normal_force=0.0, max_normal_force=math.inf)
            for contact in stance.contacts
        ]
    )


def _balance_rows(
    stance: Stance, reference_point: np.ndarray, keep_force_bounds: bool = False
) -> tuple[Any, ...]:
    """Equality and cone rows over (forces, torsions, z), and the Clarabel cones.

    The stance's normal-force bounds are left out unless ``keep_force_bounds`` (their
    cone offsets are then in newtons).
    """
    kept = stance if keep_force_bounds else _without_force_bounds(stance)
    program = build_exact_force_program(kept, reference_point)
    extra = np.zeros((6, 2))
    extra[_TORQUE_Y, 0] = 1.0  # τ_y of the contacts = -x (per unit weight)
    extra[_TORQUE_X, 1] = -1.0  # τ_x of the contacts = y
    equality = np.hstack([program.wrench_map, extra])
    cone_matrix = np.hstack([program.cone_matrix, np.zeros((program.cone_matrix.shape[0], 2))])
    cone_offset = np.asarray(program.cone_offset, dtype=float)
    return program.variable_count, equality, cone_matrix, cone_offset, list(program.cones)


def compute_exact_com_distance(
    stance: Stance, com_ground: Any, weight: float | None = None
) -> float:
    r"""Return the distance [m] from ``com_ground`` (2,) to the exact-friction region (0 inside).

    One SOCP, :math:`\min r` over the balance set with :math:`\|z - (c - O)\| \le r`,
    feasible whenever the region is not empty (``inf`` when it is). Without
    ``weight`` the normal-force bounds are left out, as for the region; with the
    body's ``weight`` [N] they are kept (per unit weight, :math:`f_{\min}/W \le
    \sum \ell_z \le f_{\max}/W`): the distance to the set of CoM positions that
    the bounded contacts can hold at that weight.
    """
    point = np.asarray(com_ground, dtype=float)
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise ShapeError(f"com_ground must be a finite point of shape (2,) [m], got {point!r}")
    if weight is not None and not (math.isfinite(weight) and weight > 0.0):
        raise ShapeError(f"weight must be a positive finite force [N], got {weight!r}")
    reference_point = np.asarray(stance.compute_contact_points().mean(axis=0))
    count, equality, cone_matrix, cone_offset, cones = _balance_rows(
        stance, reference_point, keep_force_bounds=weight is not None
    )
    if weight is not None:
        cone_offset = cone_offset / weight
    total = count + 3  # forces and torsions, z, r
    rows = np.zeros((3, total))
    rows[0, count + 2] = -1.0  # s = (r, z - c)
    rows[1, count] = -1.0
    rows[2, count + 1] = -1.0
    relative = point - reference_point[:2]
    A = np.vstack(
        [
            np.hstack([equality, np.zeros((6, 1))]),
            np.hstack([cone_matrix, np.zeros((cone_matrix.shape[0], 1))]),
            rows,
        ]
    )
    b = np.concatenate([_UNIT_WEIGHT, cone_offset, [0.0, -relative[0], -relative[1]]])
    cost = np.zeros(total)
    cost[count + 2] = 1.0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solution = clarabel.DefaultSolver(
        sparse.csc_matrix((total, total)),
        cost,
        sparse.csc_matrix(A),
        b,
        [clarabel.ZeroConeT(6), *cones, clarabel.SecondOrderConeT(3)],
        settings,
    ).solve()
    if solution.status in (
        clarabel.SolverStatus.PrimalInfeasible,
        clarabel.SolverStatus.AlmostPrimalInfeasible,
    ):
        return float("inf")
    if solution.status not in (clarabel.SolverStatus.Solved, clarabel.SolverStatus.AlmostSolved):
        raise SolverError(
            f"Clarabel returned status {solution.status} for the CoM distance program; "
            "expected Solved or PrimalInfeasible; check the stance's scale"
        )
    return max(float(solution.obj_val), 0.0)


def project_exact_static_region(
    stance: Stance,
    reference_point: np.ndarray,
    *,
    bound: float,
    area_tolerance: float = EXACT_REGION_AREA_TOLERANCE,
) -> ConicProjectionResult:
    """Return the exact-friction static CoM region of a stance placed in the world.

    ``reference_point`` [m] (3,) is :math:`O`; the polygons are in absolute world
    x–y [m]. ``bound`` [m] is the half-side of the square clipping an unbounded region.
    """
    # columns: forces and torsions, then the CoM ground position z = (x, y) relative to O
    count, equality, cone_matrix, cone_offset, cones = _balance_rows(stance, reference_point)
    projection = np.zeros((2, count + 2))
    projection[0, count] = 1.0
    projection[1, count + 1] = 1.0
    offset = np.asarray(reference_point, dtype=float)[:2]

    def project(box: float | None) -> ConicProjectionResult:
        return project_conic_set(
            projection,
            offset,
            A_eq=equality,
            b_eq=_UNIT_WEIGHT,
            A_cone=cone_matrix,
            b_cone=cone_offset,
            cones=cones,
            bound=box,
            area_tolerance=area_tolerance,
        )

    result = project(None)
    if result.status != "unbounded":
        return result
    warnings.warn(
        f"the static CoM region of this stance is unbounded; it is clipped to a square of "
        f"half-side {bound} m around the contacts",
        stacklevel=4,
    )
    clipped = project(bound)
    return dataclasses.replace(clipped, status="unbounded")
