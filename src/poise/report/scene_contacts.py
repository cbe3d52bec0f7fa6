r"""The contact part of a 3-D scene: surfaces, force arrows, friction cones, applied forces.

A contact wrench :math:`w = (f, \tau)` [N, N·m] given at the site origin
:math:`o` (world axes) is drawn as an arrow from its centre of pressure on the
site plane (normal :math:`n`, eq. 3.33–3.36 for one contact),

.. math::

    p = o + \frac{n \times \tau}{n^\top f},

where the moment is parallel to :math:`n`, to :math:`p + \kappa f` with the scale
:math:`\kappa` [m/N]. A force alone (3,) is drawn from :math:`o`. The friction cone
of a site is drawn with its apex at :math:`o`, its axis along :math:`n` and its
half-angle :math:`\arctan \mu` (eq. 3.14).

An external wrench :math:`(f, \tau)` applied to the body at the origin :math:`o`
of a model frame (a push on the thorax, a panel's reaction on a palm; world axes)
is drawn as an arrow of the same scale that *ends* at :math:`o`, from
:math:`o - \kappa f`: as a push is drawn, it comes from where the load comes
from (the pusher behind the back, the panel above the hands) and stays off the
body it loads. The moment is not drawn (the report's figure shows it).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Final

import numpy as np
import pinocchio as pin

from poise.errors import DataError, ShapeError
from poise.model.mannequin import Mannequin
from poise.report._arrays import as_vector
from poise.report.applied_wrenches import APPLIED_FORCE

__all__ = [
    "CONE_HEIGHT",
    "FORCE_SCALE",
    "UNLOADED_NORMAL_FORCE",
    "build_contact_elements",
    "build_external_arrows",
    "compute_site_cop",
]

FORCE_SCALE: Final[float] = 1.0e-3  # [m/N] arrow length per newton (1 m per kN)
CONE_HEIGHT: Final[float] = 0.12  # [m] drawn height of a friction cone
UNLOADED_NORMAL_FORCE: Final[float] = 1e-6  # [N] below it a contact gets no arrow


def compute_site_cop(
    origin: np.ndarray, normal: np.ndarray, force: np.ndarray, moment: np.ndarray
) -> np.ndarray:
    r"""Return the centre of pressure :math:`p = o + n \times \tau / (n^\top f)` [m, world]."""
    return np.asarray(origin + np.cross(normal, moment) / float(normal @ force))


def _wrench(
    site: str, value: Any, what: str = "contact wrench of site"
) -> tuple[np.ndarray, np.ndarray | None]:
    size = int(np.size(value))
    if size not in (3, 6):
        raise ShapeError(
            f"{what} {site!r} must have shape (6,) (f, τ) or (3,) f, got {np.shape(value)}"
        )
    vector = as_vector(f"{what} {site!r}", value, size)
    return vector[:3], (vector[3:] if size == 6 else None)


def build_contact_elements(
    mannequin: Mannequin,
    data: pin.Data,
    sites: list[str],
    wrenches: Mapping[str, Any],
    friction: Mapping[str, float],
    force_scale: float,
) -> dict[str, list[dict[str, Any]]]:
    """Return the surfaces, arrows and cones of one frame (after frame kinematics in ``data``).

    ``sites`` are drawn as surfaces (rectangles as 4 corners, points as one);
    ``wrenches`` {site: (6,) or (3,)} become arrows; ``friction`` {site: μ} cones.
    """
    for site in [*sites, *wrenches, *friction]:
        if site not in mannequin.contact_sites:
            raise DataError(
                f"unknown contact site {site!r}; the mannequin's sites are "
                f"{sorted(mannequin.contact_sites)}"
            )
    surfaces: list[dict[str, Any]] = []
    arrows: list[dict[str, Any]] = []
    cones: list[dict[str, Any]] = []
    for site in dict.fromkeys([*sites, *wrenches]):
        placement = mannequin.site_placement(data, site)
        rotation = np.asarray(placement.rotation)
        origin = np.asarray(placement.translation)
        corners = origin + mannequin.contact_sites[site].corners() @ rotation.T
        surfaces.append({"name": site, "vertices": corners.tolist()})
        if site in friction:
            mu = float(friction[site])
            if not (np.isfinite(mu) and mu >= 0.0):
                raise DataError(f"friction of site {site!r} must be a μ >= 0, got {mu!r}")
            cones.append(
                {
                    "name": site,
                    "apex": origin.tolist(),
                    "axis": rotation[:, 2].tolist(),
                    "half_angle": float(np.arctan(mu)),
                    "height": CONE_HEIGHT,
                }
            )
        if site not in wrenches:
            continue
        force, moment = _wrench(site, wrenches[site])
        normal = rotation[:, 2]
        if float(normal @ force) <= UNLOADED_NORMAL_FORCE:
            continue
        start = origin if moment is None else compute_site_cop(origin, normal, force, moment)
        arrows.append(
            {
                "name": site,
                "origin": start.tolist(),
                "vector": (force_scale * force).tolist(),
                "force": force.tolist(),
            }
        )
    return {"surfaces": surfaces, "arrows": arrows, "cones": cones}


def build_external_arrows(
    mannequin: Mannequin,
    data: pin.Data,
    wrenches: Mapping[str, Any],
    force_scale: float,
) -> list[dict[str, Any]]:
    r"""Return the arrows of the external wrenches {frame: (6,) or (3,)} of one frame.

    After frame kinematics in ``data``. An arrow is drawn only where the force is
    applied (:math:`\|f\|` above :data:`~poise.report.applied_wrenches.APPLIED_FORCE`);
    it ends at the frame's origin ``point`` (module docstring) and keeps the wrench
    (``force``, ``torque``).
    """
    arrows: list[dict[str, Any]] = []
    for frame, value in wrenches.items():
        if not mannequin.model.existFrame(frame):
            raise DataError(
                f"external wrench on unknown frame {frame!r}; name a frame of model "
                f"{mannequin.model.name!r} (a body or a site)"
            )
        force, moment = _wrench(frame, value, "external wrench of frame")
        if float(np.linalg.norm(force)) <= APPLIED_FORCE:
            continue
        point = np.asarray(data.oMf[mannequin.frame_id(frame)].translation)
        vector = force_scale * force
        arrows.append(
            {
                "name": frame,
                "origin": (point - vector).tolist(),
                "vector": vector.tolist(),
                "point": point.tolist(),
                "force": force.tolist(),
                "torque": (np.zeros(3) if moment is None else moment).tolist(),
            }
        )
    return arrows
