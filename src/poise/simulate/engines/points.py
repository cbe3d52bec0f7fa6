"""The contact points of a body: points fixed in frames of its Pinocchio model.

Engines detect contacts at these points only (the four corners of each sole
rectangle, a point site, any point given explicitly), against the planes of
the environment.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from poise.errors import ContactError, ShapeError
from poise.model.mannequin import Mannequin

__all__ = ["ContactPoint", "compute_site_contact_points"]


@dataclass(frozen=True)
class ContactPoint:
    """A point ``position`` [m] fixed in the frame ``frame`` of the model, called ``name``."""

    name: str
    frame: str
    position: np.ndarray

    def __post_init__(self) -> None:
        position = np.array(self.position, dtype=float)
        if position.shape != (3,) or not np.all(np.isfinite(position)):
            raise ShapeError(
                f"contact point {self.name!r}: position must be a finite 3-vector [m] in frame "
                f"{self.frame!r}, got {self.position!r}"
            )
        position.setflags(write=False)
        object.__setattr__(self, "position", position)


def compute_site_contact_points(
    mannequin: Mannequin, sites: Iterable[str] | None = None
) -> tuple[ContactPoint, ...]:
    """Return the contact points of contact sites: 4 corners per rectangle, 1 per point.

    ``sites`` names contact sites of ``mannequin`` (default: the two soles,
    ``l_sole`` and ``r_sole``, when the mannequin has them, else every site). A
    corner ``k`` (0–3, counter-clockwise seen from the site's +z, from (+l, +w))
    of site ``s`` is called ``"s/k"``; a point site keeps its name.
    """
    available = mannequin.contact_sites
    if sites is None:
        soles = [name for name in ("l_sole", "r_sole") if name in available]
        names = soles if soles else list(available)
    elif isinstance(sites, str):
        raise ContactError(
            f"sites must be a collection of contact-site names, got the string {sites!r}; "
            f"pass ({sites!r},)"
        )
    else:
        names = list(sites)
    points: list[ContactPoint] = []
    for name in names:
        if name not in available:
            raise ContactError(
                f"sites: {name!r} is not a contact site of the mannequin; sites are "
                f"{sorted(available)}"
            )
        site = available[name]
        for index, corner in enumerate(site.corners()):
            label = name if site.shape == "point" else f"{name}/{index}"
            points.append(ContactPoint(label, site.frame, corner))
    return tuple(points)
