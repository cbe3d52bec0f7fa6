r"""The "ideal" engine: integrate the controller's accelerations directly, for previews.

No contact dynamics are simulated: the contacts do exactly what the QP's
constraints (3.24) say, so this mode shows the motion the controller asks for,
not whether a physical body would follow it. Semi-implicit Euler on the
configuration manifold:

.. math::
    \nu_{k+1} = \nu_k + \Delta t\,\dot\nu_k,\qquad
    q_{k+1} = q_k \oplus \Delta t\,\nu_{k+1}

with :math:`\oplus` = ``pin.integrate`` (the free flyer's quaternion stays unit).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from poise.errors import ShapeError, SimulationError

__all__ = ["integrate_ideal", "integrate_ideal_unchecked"]


def integrate_ideal(
    model: pin.Model,
    configuration: np.ndarray,
    velocity: np.ndarray,
    acceleration: np.ndarray,
    time_step: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(q, ν)`` after ``time_step`` [s] of constant acceleration ``ν̇``.

    Raises:
        ShapeError: ``q`` is not ``(nq,)``, ``ν`` or ``ν̇`` not ``(nv,)``, or one is not finite.
        SimulationError: ``time_step`` is not a finite number of seconds > 0.
    """
    try:
        step = float(time_step)
    except (TypeError, ValueError):
        step = math.nan
    if not (math.isfinite(step) and step > 0.0):
        raise SimulationError(
            f"time_step must be a finite number of seconds > 0, got {time_step!r}"
        )
    arrays = {}
    for name, value, size in (
        ("configuration", configuration, model.nq),
        ("velocity", velocity, model.nv),
        ("acceleration", acceleration, model.nv),
    ):
        array = np.asarray(value, dtype=float)
        if array.shape != (size,):
            raise ShapeError(f"{name} must have shape ({size},), got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ShapeError(f"{name} must be finite, got NaN or inf; remove them")
        arrays[name] = array
    return integrate_ideal_unchecked(
        model, arrays["configuration"], arrays["velocity"], arrays["acceleration"], step
    )


def integrate_ideal_unchecked(
    model: pin.Model,
    configuration: np.ndarray,
    velocity: np.ndarray,
    acceleration: np.ndarray,
    time_step: float,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`integrate_ideal` without its checks, for the simulation loop (checked once)."""
    next_velocity = velocity + time_step * acceleration
    next_configuration = pin.integrate(model, configuration, time_step * next_velocity)
    return np.asarray(next_configuration), next_velocity
