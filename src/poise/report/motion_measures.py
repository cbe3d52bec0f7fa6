r"""Balance measures along a recorded motion, from the record's arrays and Pinocchio.

For each sample :math:`k` of a :class:`~poise.simulate.record.TrajectoryRecord`
(configuration :math:`q_k`, velocity :math:`\nu_k`, contact wrenches
:math:`w_{j,k} = (f, \tau)` at each site origin, world axes):

* the loaded sites, those whose normal force :math:`n_j^\top f_{j,k}` exceeds
  :data:`LOADED_FORCE`, :math:`n_j` the site's z axis (into the body);
* the support polygon, convex hull of the loaded sites' corners on the ground;
* the CoM velocity :math:`\dot c_k = J_c(q_k)\, \nu_k` (Pinocchio), the XCoM
  :math:`\xi_k = c_k + \dot c_k / \omega_0` with :math:`\omega_0 = \sqrt{g/l_k}`
  and :math:`l_k` the CoM height above the lowest loaded contact point at that
  sample (Hof 2005, :func:`poise.balance.xcom.xcom`, as
  :func:`poise.balance.analyze.analyze` takes it), and the margin of stability,
  the signed distance from :math:`\xi_k` to the polygon's boundary (positive
  inside) when the loaded contacts are coplanar
  (:meth:`poise.contact.stance.Stance.support_polygon`); when they are not (a seat,
  the thighs and the soles), the signed distance from :math:`\xi_k` to the static
  CoM region of the loaded contacts, by
  :func:`poise.balance.static_region.com_margin`, the function and the region of the
  record's ``com_margin`` (the simulator's ``_measure``), so that both margins of a
  sample are measured to one region. That needs the μ of each loaded site
  (``friction``); without it the margin is NaN at such a sample, with a warning;
* the CoM margin, the signed distance from :math:`c_k` to that same region, to
  check it against the record's ``com_margin`` (they differ when ``friction`` is not
  the μ the simulator's contacts had);
* per site the normal force :math:`f_n = n^\top f` [N] and the tangential force
  :math:`\|f - f_n n\|` [N] (eq. 3.14).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
import pinocchio as pin

from poise.balance.static_region import com_margin
from poise.balance.xcom import margin_of_stability, xcom
from poise.contact.contact import Contact
from poise.contact.stance import Stance
from poise.errors import ContactError, DataError, GeometryError
from poise.geometry.polygon import convex_hull
from poise.model.mannequin import Mannequin
from poise.simulate.record import TrajectoryRecord

__all__ = ["LOADED_FORCE", "MotionMeasures", "compute_motion_measures"]

LOADED_FORCE: Final[float] = 1.0  # [N] a site pressing harder than this supports the body
_PLANE_FIT_MU: Final[float] = 1.0  # [-] for a site without μ: the plane fit ignores μ


@dataclass(frozen=True, eq=False)
class MotionMeasures:
    """The measures of the module docstring, one entry per recorded sample.

    Attributes:
        time: (n,) [s].
        sites: the record's contact names that are sites of the mannequin.
        support_polygons: per sample the polygon (k, 2) [m] of the loaded sites
            (shape (0, 2) when no site is loaded).
        com_velocity: (n, 3) [m/s]; xcom: (n, 3) [m]; margin_of_stability: (n,) [m]
            to the support polygon, or to the static CoM region when the loaded
            contacts are not coplanar (NaN without support, or without the μ such a
            region needs).
        com_margin: (n,) [m] of the CoM to the region of ``margin_of_stability``
            (NaN where it is).
        normal_forces, tangential_forces: {site: (n,)} [N].
        leg_length: the pendulum length l_k (n,) [m] (NaN without support).
    """

    time: np.ndarray
    sites: tuple[str, ...]
    support_polygons: tuple[np.ndarray, ...]
    com_velocity: np.ndarray
    xcom: np.ndarray
    margin_of_stability: np.ndarray
    normal_forces: dict[str, np.ndarray]
    tangential_forces: dict[str, np.ndarray]
    leg_length: np.ndarray
    com_margin: np.ndarray


def compute_motion_measures(
    mannequin: Mannequin,
    record: TrajectoryRecord,
    sites: Sequence[str] | None = None,
    *,
    friction: Mapping[str, float] | None = None,
) -> MotionMeasures:
    """Return the measures along ``record`` for the contact ``sites`` (default: the record's).

    ``friction`` gives μ per site, for the static CoM region of the samples whose
    loaded contacts are not coplanar (module docstring).
    """
    names = tuple(record.contact_wrenches) if sites is None else tuple(sites)
    unknown = [name for name in names if name not in mannequin.contact_sites]
    if unknown or not names:
        raise DataError(
            f"sites must be contact sites of the mannequin with a recorded wrench, got {names}; "
            f"unknown: {unknown}, the mannequin's are {sorted(mannequin.contact_sites)}"
        )
    missing = [name for name in names if name not in record.contact_wrenches]
    if missing:
        recorded = sorted(record.contact_wrenches)
        raise DataError(f"the record has no wrench for sites {missing}; it has {recorded}")
    model, data = mannequin.model, mannequin.create_data()
    count = record.samples
    normal = {name: np.zeros(count) for name in names}
    tangential = {name: np.zeros(count) for name in names}
    velocities = np.zeros((count, 3))
    polygons: list[np.ndarray] = []
    lengths = np.full(count, np.nan)
    extrapolated = np.full((count, 3), np.nan)
    margins = np.full(count, np.nan)
    com_margins = np.full(count, np.nan)
    mus = dict(friction or {})
    unmeasured: list[float] = []  # [s] samples not coplanar whose loaded sites lack a μ
    for k in range(count):
        q, v = record.configuration[k], record.velocity[k]
        pin.forwardKinematics(model, data, q, v)
        pin.updateFramePlacements(model, data)
        pin.centerOfMass(model, data, q, v, False)
        velocities[k] = data.vcom[0]
        corners: list[np.ndarray] = []
        loaded: list[Contact] = []
        lowest = np.inf
        for name in names:
            placement = mannequin.site_placement(data, name)
            axis = np.asarray(placement.rotation)[:, 2]
            force = np.asarray(record.contact_wrenches[name][k, :3])
            normal[name][k] = float(axis @ force)
            tangential[name][k] = float(np.linalg.norm(force - normal[name][k] * axis))
            points = [placement.act(c) for c in mannequin.contact_sites[name].corners()]
            if normal[name][k] > LOADED_FORCE:
                corners.extend(np.asarray(p)[:2] for p in points)
                lowest = min(lowest, min(float(p[2]) for p in points))
                mu = float(mus.get(name, _PLANE_FIT_MU))
                contact = Contact.at_site(mannequin, name, mu)
                loaded.append(contact.placed(placement.rotation, placement.translation))
        polygon = convex_hull(np.array(corners)) if corners else np.zeros((0, 2))
        polygons.append(polygon)
        height = float(record.com[k, 2]) - lowest
        if polygon.shape[0] and height > 0.0:
            lengths[k] = height
            extrapolated[k] = xcom(np.asarray(record.com[k]), velocities[k], height)
            has_friction = all(str(contact.name) in mus for contact in loaded)
            stance = Stance(loaded)
            margins[k] = _margin(stance, extrapolated[k], polygon, has_friction)
            com_margins[k] = _margin(stance, np.asarray(record.com[k]), polygon, has_friction)
            if np.isnan(margins[k]) and not has_friction:
                unmeasured.append(float(record.time[k]))
    if unmeasured:
        warnings.warn(
            f"{len(unmeasured)} sample(s) from t = {unmeasured[0]:.3f} s have loaded contacts "
            "that are not coplanar: their margin of stability is to the static CoM region, "
            f"which needs the μ of every loaded site, got friction for {sorted(mus)}; pass "
            "friction={site: mu} (their margin is NaN)",
            stacklevel=2,
        )
    return MotionMeasures(
        time=np.array(record.time),
        sites=names,
        support_polygons=tuple(polygons),
        com_velocity=velocities,
        xcom=extrapolated,
        margin_of_stability=margins,
        normal_forces=normal,
        tangential_forces=tangential,
        leg_length=lengths,
        com_margin=com_margins,
    )


def _margin(stance: Stance, point: np.ndarray, polygon: np.ndarray, has_friction: bool) -> float:
    """The signed distance [m] of ``point`` (x, y used) to the region of the record's CoM margin.

    Coplanar loaded contacts: to their support polygon ``polygon`` (the convex hull of
    their corners). Otherwise to their static CoM region, by
    :func:`~poise.balance.static_region.com_margin` as the simulator calls it; NaN
    when a loaded site has no μ (``has_friction`` false) or the region cannot be
    computed, as the record's ``com_margin`` is then.
    """
    try:
        stance.support_polygon()
    except ContactError:
        if not has_friction:
            return float("nan")
        try:
            return com_margin(stance, point)
        except (ContactError, GeometryError):
            return float("nan")
    return margin_of_stability(point, polygon)
