r"""The whole mannequin's admissible perturbations on the root coordinates (§3.6.5, 3.45–3.48).

A generalized perturbation :math:`\gamma_p` adds to (3.1):
:math:`M(\dot\nu - g) + N\nu = [0; \tau] + \gamma_c + \gamma_p` (3.45). Taking the
actuators as unlimited and projecting on the six unactuated root coordinates with
:math:`P_u = [I_6\ 0]`, the perturbations borne at the planned acceleration
:math:`\dot\nu` without lift-off nor slip form (3.48)

.. math::

    \mathcal{P} = w_{\mathrm{gzmp}} - P_u \mathcal{G}_c, \qquad
    w_{\mathrm{gzmp}} = P_u M(\dot\nu - g) + P_u N \nu,

where :math:`w_{\mathrm{gzmp}}` is the **generalized ZMP** wrench (the contact wrench
that the motion requires) and :math:`P_u \mathcal{G}_c` the generalized, 3-D and
frictional support base (3.29). Pinocchio's inverse dynamics gives
:math:`w_{\mathrm{gzmp}} = P_u\,\mathrm{RNEA}(q, \nu, \dot\nu)` in the root frame at the
root origin; here every wrench is moved to **the centre of mass, world axes**, where
:math:`P_u \mathcal{G}_c` is the placed stance's contact wrench cone.

:math:`\mathcal{P}` is a 6-D polyhedron :math:`\{p : -A p \le -A w_{\mathrm{gzmp}}\}`
(:math:`A` the cone's unit facet rows): a translated cone, unbounded since rigid contacts
bound no normal force. It contains the null perturbation when the motion is balanced;
its residual ball is centred there with the radius of
:mod:`poise.balance.residual_radius` (length scale :math:`L`), equal to that of the
ball around :math:`w_{\mathrm{gzmp}}` inside :math:`P_u \mathcal{G}_c`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from poise.balance._result_arrays import freeze_array_fields
from poise.balance.residual_radius import ResidualRadius, compute_residual_radius
from poise.contact.frame import compute_wrench_rotation, compute_wrench_transport
from poise.contact.kinematics import ROOT_COORDINATES, build_stance_kinematics
from poise.contact.stance import Stance
from poise.contact.wrench_cone import ContactWrenchCone
from poise.errors import ModelError, ShapeError
from poise.model import dynamics
from poise.model.configuration import as_configuration

__all__ = [
    "AdmissiblePerturbationSet",
    "compute_admissible_perturbation_set",
    "compute_generalized_zmp_wrench",
]


def _vector(value: Any, size: int, name: str) -> np.ndarray:
    array = np.zeros(size) if value is None else np.array(value, dtype=float)
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise ShapeError(f"{name} must be a finite vector of shape ({size},), got {array.shape}")
    return array


def _model_of(mannequin: Any) -> pin.Model:
    model = getattr(mannequin, "model", None)
    if not isinstance(model, pin.Model):
        raise ModelError(
            f"mannequin must be a Mannequin (with a Pinocchio .model), got "
            f"{type(mannequin).__name__}; build one with poise.build_mannequin"
        )
    return model


def compute_generalized_zmp_wrench(
    mannequin: Any, q: Any, v: Any = None, a: Any = None
) -> tuple[np.ndarray, np.ndarray]:
    r"""Return (:math:`w_{\mathrm{gzmp}}` (6,) at the CoM, world axes [N, N·m]; the CoM [m]).

    :math:`P_u\,\mathrm{RNEA}(q, \nu, \dot\nu)` is the root wrench (root frame, root origin)
    that the contacts must supply; it is rotated to world axes and moved to the CoM.
    At rest it is :math:`(0, 0, m g, 0, 0, 0)`.
    """
    model = _model_of(mannequin)
    if not (model.njoints > 1 and model.joints[1].shortname() == "JointModelFreeFlyer"):
        raise ModelError(
            "mannequin must have a free-flyer root to project on P_u; got a fixed base"
        )
    data = mannequin.create_data()
    configuration = as_configuration(model, q, "q")
    velocity = _vector(v, model.nv, "v")
    acceleration = _vector(a, model.nv, "a")
    generalized = pin.rnea(model, data, configuration, velocity, acceleration)
    root = data.oMi[1]
    in_world = compute_wrench_rotation(np.array(root.rotation)) @ np.array(
        generalized[:ROOT_COORDINATES]
    )
    com = dynamics.com_position(model, data, configuration)
    return compute_wrench_transport(np.array(root.translation), com) @ in_world, com


@dataclass(frozen=True, eq=False)
class AdmissiblePerturbationSet:
    """The set (3.48) at the CoM, world axes: :math:`\\{p : A_p p \\le b_p\\}`.

    Attributes:
        point: the centre of mass [m], world frame.
        generalized_zmp_wrench: :math:`w_{\\mathrm{gzmp}}` (6,) [N, N·m].
        support_cone: :math:`P_u \\mathcal{G}_c` at the CoM (a contact wrench cone).
        halfspaces: :math:`A_p = -A` (m, 6); offsets: :math:`b_p = -A w_{\\mathrm{gzmp}}` (m,).
        residual: the residual ball around the null perturbation.
    """

    point: np.ndarray
    generalized_zmp_wrench: np.ndarray
    support_cone: ContactWrenchCone
    halfspaces: np.ndarray
    offsets: np.ndarray
    residual: ResidualRadius

    def __post_init__(self) -> None:
        freeze_array_fields(self, ("point", "generalized_zmp_wrench", "halfspaces", "offsets"))

    @property
    def balanced(self) -> bool:
        """Whether the null perturbation is admissible (the planned motion is balanced)."""
        return self.residual.contains_wrench

    def contains(self, perturbation: Any, tolerance: float = 1e-9) -> bool:
        """Return whether a root perturbation wrench (6,) at the CoM is borne (3.48)."""
        vector = _vector(perturbation, 6, "perturbation")
        scale = tolerance * max(1.0, float(np.linalg.norm(self.generalized_zmp_wrench)))
        return bool(np.all(self.halfspaces @ vector <= self.offsets + scale))


def compute_admissible_perturbation_set(
    mannequin: Any,
    stance: Stance,
    q: Any,
    v: Any = None,
    a: Any = None,
    length_scale: float = 1.0,
    edges: int | None = None,
    approximation: str = "inner",
) -> AdmissiblePerturbationSet:
    """Return the admissible perturbation set (3.48) of an attached ``stance`` at ``(q, v, a)``."""
    q = as_configuration(_model_of(mannequin), q, "q")
    kinematics = build_stance_kinematics(mannequin, q, stance, v)
    wrench, com = compute_generalized_zmp_wrench(mannequin, q, v, a)
    cone = kinematics.stance.contact_wrench_cone(com, edges, approximation)
    residual = compute_residual_radius(
        kinematics.stance, wrench, com, length_scale, edges, approximation
    )
    halfspaces = -np.array(cone.halfspaces)
    return AdmissiblePerturbationSet(com, wrench, cone, halfspaces, halfspaces @ wrench, residual)
