r"""A stance on a body at a configuration: contact Jacobians and the generalized wrench set.

For contact :math:`i` attached to a body frame :math:`f` of a Pinocchio model, at its
contact-frame origin :math:`p_i` (world) and with world-aligned axes:

.. math::

    v_{c_i} = J_{c_i}(q)\,\nu \quad (3.21), \qquad
    J_{c_i} = \begin{bmatrix} I & -[r_i]_\times \\ 0 & I \end{bmatrix} J_f,
    \quad r_i = p_i - p_f,

with :math:`J_f` the ``LOCAL_WORLD_ALIGNED`` Jacobian of the body frame (twist
:math:`(v, \omega)` [m/s, rad/s], :mod:`poise.model.dynamics`). The chapter's (3.21) is
the relative twist :math:`(\omega, v)` of the body with respect to a fixed environment;
here the order is :math:`(v, \omega)` and the wrench :math:`w_{c_i} = (f, \tau)` [N, N·m] is
the one the environment applies to the body at :math:`p_i`, world axes, so that

.. math::

    \gamma_c = \sum_i J_{c_i}^\top w_{c_i} \quad (3.22), \qquad
    S_i^\top \left(J_{c_i} \dot\nu + \dot J_{c_i} \nu\right) = 0 \quad (3.24),

where the columns of :math:`S_i` span the wrenches contact :math:`i` can transmit (forces
for a point, forces and the normal moment for a soft finger, all six for a surface):
a persistent, non-sliding contact forbids exactly the motions that those wrenches
would work on. For a point this is the chapter's selection of the linear rows.

The generalized wrench set is :math:`\mathcal{G}_c = \bigoplus_i J_{c_i}^\top \mathcal{F}_i`
(3.29–3.30); its projection on the six root coordinates :math:`P_u \mathcal{G}_c` (first six
rows, Pinocchio's free flyer) is the cone of wrenches at the root frame's origin, **root
axes**, that the contacts can apply.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.contact.frame import compute_skew
from poise.contact.stance import Stance
from poise.contact.wrench_cone import ContactWrenchCone
from poise.errors import ContactError, ShapeError
from poise.model import dynamics
from poise.model.configuration import as_configuration

__all__ = ["RANK_TOLERANCE", "StanceKinematics", "build_stance_kinematics"]

RANK_TOLERANCE: Final[float] = 1e-9  # [unitless], relative to the largest singular value
"""Singular values below this share of the largest are taken as zero (wrench-span rank)."""

ROOT_COORDINATES: Final[int] = 6
"""Number of unactuated root coordinates of a free-floating body (3.2)."""


def _compute_wrench_span(generators: np.ndarray) -> np.ndarray:
    """Orthonormal basis (6, r) of the span of the columns of ``generators``."""
    left, singular, _ = np.linalg.svd(generators, full_matrices=False)
    rank = int(np.sum(singular > RANK_TOLERANCE * singular[0]))
    return left[:, :rank].copy()


def _pinocchio_model(model: Any) -> pin.Model:
    inner = getattr(model, "model", model)
    if not isinstance(inner, pin.Model):
        raise ContactError(
            f"model must be a pinocchio.Model or a Mannequin, got {type(model).__name__}"
        )
    return inner


@dataclass(frozen=True, eq=False)
class StanceKinematics:
    """Contact Jacobians, drifts and wrench spans of a stance on a body at ``q`` (and ``v``).

    Attributes:
        stance: the stance placed in the world at ``q`` (contacts in world coordinates).
        q, v: configuration (nq,) and velocity (nv,) used; ``v`` is zero when not given.
        jacobians: :math:`J_{c_i}` (6, nv) per contact, at its origin, world axes (3.21).
        drifts: :math:`\\dot J_{c_i}\\nu` (6,) per contact [m/s², rad/s²].
        wrench_spans: :math:`S_i` (6, r_i) orthonormal, the wrenches contact i transmits.
        root_position, root_rotation: placement of the root joint frame in the world.
        has_free_flyer: whether the first joint is a free flyer (for :meth:`root_wrench_cone`).
    """

    stance: Stance
    q: np.ndarray
    v: np.ndarray
    jacobians: tuple[np.ndarray, ...]
    drifts: tuple[np.ndarray, ...]
    wrench_spans: tuple[np.ndarray, ...]
    root_position: np.ndarray
    root_rotation: np.ndarray
    has_free_flyer: bool

    @property
    def nv(self) -> int:
        """Dimension of the generalized velocity."""
        return int(self.v.shape[0])

    def compute_generalized_contact_force(self, wrenches: Any) -> np.ndarray:
        r"""Return :math:`\gamma_c = \sum_i J_{c_i}^\top w_{c_i}` (nv,) (3.22).

        ``wrenches`` is (m, 6): row i the wrench :math:`(f, \tau)` that the environment
        applies at contact i's origin, world axes [N, N·m].
        """
        matrix = np.asarray(wrenches, dtype=float)
        count = len(self.jacobians)
        if matrix.shape != (count, 6):
            raise ShapeError(
                f"wrenches must have shape ({count}, 6), one (f, τ) row per contact, "
                f"got {matrix.shape}"
            )
        return sum(
            (jacobian.T @ wrench for jacobian, wrench in zip(self.jacobians, matrix, strict=True)),
            np.zeros(self.nv),
        )

    def compute_acceleration_constraints(self) -> tuple[np.ndarray, np.ndarray]:
        r"""Return :math:`(A, b)` with :math:`A \dot\nu = b` the contacts' persistence (3.24).

        :math:`A` stacks :math:`S_i^\top J_{c_i}`, :math:`b` stacks
        :math:`-S_i^\top \dot J_{c_i} \nu`.
        """
        rows = [
            span.T @ jacobian
            for span, jacobian in zip(self.wrench_spans, self.jacobians, strict=True)
        ]
        offsets = [
            -(span.T @ drift) for span, drift in zip(self.wrench_spans, self.drifts, strict=True)
        ]
        return np.vstack(rows), np.concatenate(offsets)

    def compute_generalized_wrench_generators(
        self, edges: int | None = None, approximation: str = "inner"
    ) -> np.ndarray:
        r"""Return generators (nv, K) of the generalized wrench set (3.29–3.30).

        :math:`\mathcal{G}_c = \bigoplus_i J_{c_i}^\top \mathcal{F}_i`.

        Columns in the order of :meth:`Stance.compute_generators`.
        """
        blocks = [
            jacobian.T @ contact.compute_wrench_generators(None, edges, approximation)
            for jacobian, contact in zip(self.jacobians, self.stance.contacts, strict=True)
        ]
        return np.hstack(blocks)

    def root_wrench_cone(
        self, edges: int | None = None, approximation: str = "inner"
    ) -> ContactWrenchCone:
        r"""Return :math:`P_u \mathcal{G}_c` (3.29): contact wrenches at the root origin, root axes.

        Labelled like :meth:`Stance.contact_wrench_cone`; ``expressed_in="root"``.
        """
        if not self.has_free_flyer:
            raise ContactError(
                "root_wrench_cone needs a model whose first joint is a free flyer "
                "(6 unactuated root coordinates), got a fixed-base model; "
                "build the body with a floating root"
            )
        generators = self.compute_generalized_wrench_generators(edges, approximation)
        return ContactWrenchCone.from_rays(
            generators[:ROOT_COORDINATES],
            self.root_position,
            self.stance.compute_label(edges, approximation),
            expressed_in="root",
        )


def build_stance_kinematics(
    model: Any, q: Any, stance: Stance, v: Any = None, data: pin.Data | None = None
) -> StanceKinematics:
    """Place an attached ``stance`` on ``model`` (a Mannequin or a pin.Model) at ``q``.

    Every contact must be attached to a frame of the model (:meth:`Contact.at_site`,
    :meth:`Contact.attached_to`); ``v`` (default zero) gives the drifts.
    """
    body = _pinocchio_model(model)
    work = body.createData() if data is None else data
    configuration = as_configuration(body, q, "q")
    velocity = np.zeros(body.nv) if v is None else np.array(v, dtype=float)
    if velocity.shape != (body.nv,):
        raise ShapeError(f"v must have shape ({body.nv},), got {velocity.shape}")
    if not np.isfinite(velocity).all():
        index = int(np.flatnonzero(~np.isfinite(velocity))[0])
        raise ShapeError(
            f"v must be finite, got {velocity[index]} at index {index}; remove NaN or inf"
        )
    placed, jacobians, drifts, spans = [], [], [], []
    for index, contact in enumerate(stance.contacts):
        if contact.body_frame is None:
            raise ContactError(
                f"stance.contacts[{index}] must be attached to a body frame, got a contact in "
                "world coordinates; use Contact.at_site(mannequin, site, mu) or "
                "contact.attached_to(frame_name)"
            )
        if not body.existFrame(contact.body_frame):
            raise ContactError(
                f"stance.contacts[{index}].body_frame must be a frame of the model, got "
                f"{contact.body_frame!r}; check the name against model.frames"
            )
        placement = dynamics.frame_placement(body, work, configuration, contact.body_frame)
        world = contact.placed(placement.rotation, placement.translation)
        offset = world.frame.position - placement.translation  # r_i [m], world axes
        frame_jacobian = dynamics.frame_jacobian(body, work, configuration, contact.body_frame)
        shift = np.eye(6)
        shift[:3, 3:] = -compute_skew(offset)
        frame_drift = dynamics.frame_drift(body, work, configuration, velocity, contact.body_frame)
        angular_velocity = frame_jacobian[3:] @ velocity
        drift = frame_drift.copy()
        drift[:3] += np.cross(frame_drift[3:], offset) + np.cross(
            angular_velocity, np.cross(angular_velocity, offset)
        )
        placed.append(world)
        jacobians.append(shift @ frame_jacobian)
        drifts.append(drift)
        spans.append(_compute_wrench_span(world.compute_wrench_generators()))
    has_free_flyer = body.njoints > 1 and body.joints[1].shortname() == "JointModelFreeFlyer"
    pin.forwardKinematics(body, work, configuration)
    root = pin.SE3(work.oMi[1]) if body.njoints > 1 else pin.SE3.Identity()
    arrays = [configuration, velocity, *jacobians, *drifts, *spans]
    for array in arrays:
        array.setflags(write=False)
    return StanceKinematics(
        stance=Stance(placed),
        q=configuration,
        v=velocity,
        jacobians=tuple(jacobians),
        drifts=tuple(drifts),
        wrench_spans=tuple(spans),
        root_position=np.array(root.translation),
        root_rotation=np.array(root.rotation),
        has_free_flyer=has_free_flyer,
    )
