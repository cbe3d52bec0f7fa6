r"""Thin functions over Pinocchio: the terms of the chapter's equation of motion (3.1).

Every function is ``f(model, data, q[, v[, a]])``: ``model`` is a ``pin.Model``
(never modified), ``data`` its ``pin.Data`` (overwritten), ``q`` (nq,), ``v``
(nv,) and ``a`` (nv,) in Pinocchio's conventions. Returned arrays are copies.
No rigid-body algorithm is written here: each function calls Pinocchio's.

Mapping to the chapter (§3.3.1)
-------------------------------

The chapter writes the equation of motion in quasi-velocities as

.. math::

    M(Q)\,(\dot\nu - g(Q)) + N(Q, \nu)\,\nu = S\tau + \gamma_c          \quad (3.1)

and Pinocchio as :math:`M(q)\dot v + C(q, v)\,v + G(q) = \tau`. Term by term:

* ν is Pinocchio's ``v``, up to the order of the root's two 3-blocks. For the
  free-flyer root the chapter's :math:`{}^1v_{1/0} = (\omega, v)` is the twist of
  the pelvis expressed in the pelvis frame, angular part first; Pinocchio's
  ``v[0:6]`` is the same twist, *linear part first* ``(v, ω)`` (both LOCAL, so
  ``v[0:3]`` is :math:`{}^0R_1^T \dot p`). Swap the blocks with
  :func:`poise.conventions.chapter_to_pinocchio_order` (rows of a Jacobian,
  components of a twist) — the same swap maps the chapter's wrenches (m, f) to
  Pinocchio's (f, τ). Joint coordinates are in the same order in both.
* M(Q) is Pinocchio's joint-space inertia matrix (:func:`mass_matrix`), its rows
  and columns permuted as above.
* N(Q, ν)ν is :func:`coriolis_centrifugal` = C(q, v)v =
  :func:`nonlinear_effects` − :func:`generalized_gravity`.
* g(Q) of (3.8) is gravity *as a generalized acceleration*: the acceleration of
  the root frame that uniform gravity is equivalent to,
  :math:`g(Q) = ({}^0R_1^T g_0, 0, 0, \dots)` (linear part in the root frame, no
  angular part, no joint part). Pinocchio's generalized gravity is a
  generalized *force*: :math:`G(q) = -M(q)\,g(Q)`, which
  :func:`gravity_acceleration` computes as :math:`-M^{-1}G` (valid for any
  floating-base model; tested against the closed form).
* S τ = (0₆, τ) (3.2): the actuated joints are ``v[6:]``.

Frames, Jacobians and drifts
----------------------------

:func:`frame_jacobian` returns the (6, nv) Jacobian in Pinocchio's (v, ω) order
expressed in ``reference`` axes (``LOCAL_WORLD_ALIGNED`` by default: world axes,
at the frame origin). :func:`frame_drift` returns :math:`\dot J \nu`, the
frame's acceleration at :math:`\dot\nu = 0` in the same convention, so that
:math:`\frac{d}{dt}(J\nu) = J\dot\nu + \dot J\nu`; for ``LOCAL_WORLD_ALIGNED``
its linear part is the classical acceleration of the origin (it contains the
:math:`\omega \times v` term), as (3.24) needs for point contacts.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from poise.errors import ModelError, ShapeError
from poise.model.configuration import as_configuration

__all__ = [
    "LOCAL",
    "LOCAL_WORLD_ALIGNED",
    "WORLD",
    "centroidal_momentum",
    "centroidal_momentum_matrix",
    "com_drift",
    "com_jacobian",
    "com_position",
    "coriolis_centrifugal",
    "frame_drift",
    "frame_jacobian",
    "frame_placement",
    "generalized_gravity",
    "gravity_acceleration",
    "mass_matrix",
    "nonlinear_effects",
]

LOCAL = pin.ReferenceFrame.LOCAL
WORLD = pin.ReferenceFrame.WORLD
LOCAL_WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _vector(model: pin.Model, value: np.ndarray, size: int, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ShapeError(
            f"{name} must have shape ({size},) for model {model.name!r}, got {array.shape}"
        )
    return array


def _q(model: pin.Model, q: np.ndarray) -> np.ndarray:
    return as_configuration(model, q, "q")


def _v(model: pin.Model, v: np.ndarray, name: str = "v") -> np.ndarray:
    return _vector(model, v, model.nv, name)


def _frame(model: pin.Model, frame: str | int) -> int:
    if isinstance(frame, str):
        if not model.existFrame(frame):
            raise ModelError(f"unknown frame {frame!r} in model {model.name!r}")
        return int(model.getFrameId(frame))
    if not 0 <= int(frame) < model.nframes:
        raise ModelError(
            f"frame index {frame} outside [0, {model.nframes}) of model {model.name!r}"
        )
    return int(frame)


def mass_matrix(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Return the joint-space inertia matrix M(q), (nv, nv), symmetric [kg, kg·m, kg·m²]."""
    pin.crba(model, data, _q(model, q))
    upper = np.triu(data.M)
    return upper + np.triu(upper, 1).T


def nonlinear_effects(model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return Pinocchio's nonlinear effects C(q, ν)ν + G(q), (nv,) [N, N·m]."""
    return np.array(pin.nonLinearEffects(model, data, _q(model, q), _v(model, v)))


def generalized_gravity(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Return Pinocchio's generalized gravity G(q), (nv,) [N, N·m]: τ = M ν̇ + C ν + G.

    It is the generalized *force* of gravity moved to the left-hand side; the
    chapter's g(Q) (3.8) is :func:`gravity_acceleration`, with G = −M g(Q).
    """
    return np.array(pin.computeGeneralizedGravity(model, data, _q(model, q)))


def coriolis_centrifugal(
    model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray
) -> np.ndarray:
    """Return the chapter's N(Q, ν)ν = C(q, ν)ν, (nv,): nonlinear effects without gravity."""
    q = _q(model, q)
    v = _v(model, v)
    return nonlinear_effects(model, data, q, v) - generalized_gravity(model, data, q)


def gravity_acceleration(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    r"""Return the chapter's g(Q) (3.8), gravity as a generalized acceleration (nv,).

    Units: m/s² for linear, rad/s² for angular and joint coordinates.

    :math:`g(Q) = -M(q)^{-1} G(q)`. For a floating base this is
    :math:`({}^0R_1^T g_0, 0_3, 0, \dots)` in Pinocchio's (v, ω, joints) order.
    """
    q = _q(model, q)
    return np.linalg.solve(mass_matrix(model, data, q), -generalized_gravity(model, data, q))


def frame_placement(model: pin.Model, data: pin.Data, q: np.ndarray, frame: str | int) -> pin.SE3:
    """Return the world placement of ``frame`` at q (a copy)."""
    frame_id = _frame(model, frame)
    pin.framesForwardKinematics(model, data, _q(model, q))
    return pin.SE3(data.oMf[frame_id])


def frame_jacobian(
    model: pin.Model,
    data: pin.Data,
    q: np.ndarray,
    frame: str | int,
    reference: pin.ReferenceFrame = LOCAL_WORLD_ALIGNED,
) -> np.ndarray:
    """Return the (6, nv) Jacobian of ``frame`` in (v, ω) order, in ``reference`` axes.

    ``LOCAL_WORLD_ALIGNED``: velocity of the frame origin and angular velocity, world
    axes; ``LOCAL``: the same in the frame's axes; ``WORLD``: spatial velocity at the
    world origin. Chapter order (ω, v): swap the row blocks
    (:func:`poise.conventions.chapter_to_pinocchio_order`).
    """
    frame_id = _frame(model, frame)
    return np.array(pin.computeFrameJacobian(model, data, _q(model, q), frame_id, reference))


def frame_drift(
    model: pin.Model,
    data: pin.Data,
    q: np.ndarray,
    v: np.ndarray,
    frame: str | int,
    reference: pin.ReferenceFrame = LOCAL_WORLD_ALIGNED,
) -> np.ndarray:
    r"""Return :math:`\dot J \nu` of ``frame``, (6,), the frame's acceleration at ν̇ = 0.

    With :math:`J` from :func:`frame_jacobian` in the same ``reference``,
    :math:`\frac{d}{dt}(J\nu) = J\dot\nu + \dot J\nu`. For ``LOCAL_WORLD_ALIGNED`` the
    linear part is the classical acceleration of the frame origin (world axes)
    [m/s²], the angular part the angular acceleration [rad/s²].
    """
    frame_id = _frame(model, frame)
    q = _q(model, q)
    v = _v(model, v)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    if reference == LOCAL_WORLD_ALIGNED:
        motion = pin.getFrameClassicalAcceleration(model, data, frame_id, reference)
    else:
        motion = pin.getFrameAcceleration(model, data, frame_id, reference)
    return np.array(motion.vector)


def com_position(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Return the whole-body centre of mass in the world frame, (3,) [m]."""
    return np.array(pin.centerOfMass(model, data, _q(model, q)))


def com_jacobian(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Return the (3, nv) Jacobian J_g of the centre of mass, world axes."""
    return np.array(pin.jacobianCenterOfMass(model, data, _q(model, q)))


def com_drift(model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    r"""Return :math:`\dot J_g \nu`, the CoM acceleration at ν̇ = 0, (3,) [m/s²], world axes."""
    pin.centerOfMass(model, data, _q(model, q), _v(model, v), np.zeros(model.nv))
    return np.array(data.acom[0])


def centroidal_momentum(
    model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray
) -> np.ndarray:
    """Return the centroidal momentum h_G = (linear [kg·m/s], angular [kg·m²/s]), (6,).

    Expressed at the centre of mass with world axes, linear part first.
    """
    pin.computeCentroidalMomentum(model, data, _q(model, q), _v(model, v))
    return np.array(data.hg.vector)


def centroidal_momentum_matrix(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """Return the (6, nv) centroidal momentum matrix A_G with h_G = A_G ν (linear rows first)."""
    return np.array(pin.computeCentroidalMap(model, data, _q(model, q)))
