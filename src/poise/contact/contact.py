r"""Contact kinds: what one contact can transmit (§3.3.2, eq. 3.11–3.15).

A :class:`Contact` is a frozen description placed by a :class:`ContactFrame` in its
parent frame — the world (a point-mass analysis needs nothing else) or a body frame
of a Pinocchio model (``body_frame``), whose placement follows the posture.

Local wrench cones, contact-frame axes, wrench :math:`(f, \tau)` at the frame origin:

``frictionless``
    :math:`f = (0, 0, f_z)`, :math:`f_z \ge 0`, :math:`\tau = 0` (3.12); exact, a ray.
``point``
    Coulomb: :math:`\|f_t\| \le \mu f_z` (3.14), :math:`\tau = 0`. μ = 0 is frictionless.
``soft_finger``
    Coulomb and :math:`|\tau_z| \le \xi f_z`, :math:`\tau_x = \tau_y = 0` (3.15), with the
    torsion coefficient ξ = ``torsion`` [m] (a length: it turns a force into a moment).
``line``, ``surface``, ``rectangle``
    Coulomb forces at the segment's ends / the convex polygon's vertices, summed
    (§3.3.2.3, Fig. 3.5); a rectangle's cone has the closed form of
    :mod:`poise.contact.rectangle`.

Polyhedral approximations. Round Coulomb cones (μ > 0) are not polyhedral;
``edges=None`` gives the **4-sided pyramid** labelled by ``approximation`` —
``"inner"`` by default (edges on the cone, pyramid :math:`|f_x|, |f_y| \le (\mu/\sqrt 2) f_z`,
the cone of Caron et al.'s closed form for a rectangle) — and ``edges=n`` (n ≥ 3) a finer
n-sided inner or outer pyramid. Frictionless contacts and μ = 0 are exact and labelled
``"exact"`` whatever ``edges`` is.

Optional normal-force bounds ``min_normal_force`` ≤ :math:`f_n` ≤ ``max_normal_force``
[N] (total over the contact) are not cones; they are carried for the LPs and QPs of the
layers above (see :meth:`poise.contact.stance.Stance.compute_generators`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Final, Literal

import numpy as np

from poise.contact._validation import as_matrix, as_nonnegative, as_vector
from poise.contact.frame import (
    ContactFrame,
    check_rotation,
    compute_wrench_rotation,
    compute_wrench_transport,
)
from poise.contact.friction import (
    DEFAULT_EDGES,
    FrictionCone,
    check_approximation,
    check_edges,
    compute_friction_pyramid,
)
from poise.contact.rectangle import compute_rectangle_halfspaces
from poise.contact.surface import compute_surface_frame
from poise.contact.wrench_cone import ContactWrenchCone, Label
from poise.errors import ContactError

__all__ = ["KINDS", "Contact", "Kind"]

Kind = Literal["frictionless", "point", "soft_finger", "line", "surface", "rectangle"]

KINDS: Final[tuple[str, ...]] = (
    "frictionless",
    "point",
    "soft_finger",
    "line",
    "surface",
    "rectangle",
)
"""Every contact kind, in order of increasing extent."""

_POINT_KINDS: Final[frozenset[str]] = frozenset({"frictionless", "point", "soft_finger"})


def _unit_rows(matrix: np.ndarray) -> np.ndarray:
    return matrix / np.linalg.norm(matrix, axis=1, keepdims=True)


def _zero_moment_rows(axes: tuple[int, ...]) -> np.ndarray:
    """Rows ±e_(3+i) forcing the moment components ``axes`` to vanish."""
    rows = []
    for axis in axes:
        row = np.zeros(6)
        row[3 + axis] = 1.0
        rows.extend([row, -row])
    return np.array(rows)


@dataclass(frozen=True, eq=False)
class Contact:
    """One contact: its kind, frame, friction and extent (see the module docstring).

    ``vertices`` (k, 2) are the points bearing forces, in the contact plane's (x, y)
    coordinates [m]; build contacts with the class methods rather than directly.
    """

    kind: Kind
    frame: ContactFrame
    mu: float = 0.0
    torsion: float = 0.0
    vertices: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((1, 2)))
    half_length: float = 0.0
    half_width: float = 0.0
    min_normal_force: float = 0.0
    max_normal_force: float = math.inf
    body_frame: str | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ContactError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if not isinstance(self.frame, ContactFrame):
            raise ContactError(
                f"frame must be a ContactFrame, got {type(self.frame).__name__}; "
                "use ContactFrame.from_normal(position, normal, tangent)"
            )
        object.__setattr__(self, "mu", as_nonnegative("mu", self.mu, "(Coulomb coefficient)"))
        object.__setattr__(self, "torsion", as_nonnegative("torsion", self.torsion, "[m]"))
        object.__setattr__(
            self, "half_length", as_nonnegative("half_length", self.half_length, "[m]")
        )
        object.__setattr__(self, "half_width", as_nonnegative("half_width", self.half_width, "[m]"))
        low = as_nonnegative("min_normal_force", self.min_normal_force, "[N]")
        high = float(self.max_normal_force)
        if math.isnan(high) or high < low:
            raise ContactError(
                f"max_normal_force must be ≥ min_normal_force = {low} N, got {high}; "
                "give 0 ≤ min_normal_force ≤ max_normal_force (inf for no bound)"
            )
        object.__setattr__(self, "min_normal_force", low)
        object.__setattr__(self, "max_normal_force", high)
        vertices = as_matrix("vertices", self.vertices, 2)
        expected = {"line": "2", "rectangle": "4", "surface": "≥ 3"}.get(self.kind, "1")
        count = len(vertices)
        if (
            (self.kind in _POINT_KINDS and count != 1)
            or (self.kind in ("line", "rectangle") and count != int(expected))
            or (self.kind == "surface" and count < 3)
        ):
            raise ContactError(
                f"vertices of a {self.kind} contact must number {expected}, got {count}; "
                "build contacts with the Contact class methods"
            )
        vertices.setflags(write=False)
        object.__setattr__(self, "vertices", vertices)

    # ------------------------------------------------------------------ builders

    @classmethod
    def frictionless(cls, position: Any, normal: Any, **options: Any) -> Contact:
        """Frictionless point contact: pressure along ``normal`` only (3.11–3.13)."""
        return cls("frictionless", ContactFrame.from_normal(position, normal), **options)

    @classmethod
    def point(
        cls, position: Any, normal: Any, mu: float, tangent: Any = None, **options: Any
    ) -> Contact:
        """Coulomb point contact of coefficient ``mu`` ≥ 0 (3.14); μ = 0 is frictionless."""
        return cls("point", ContactFrame.from_normal(position, normal, tangent), mu=mu, **options)

    @classmethod
    def soft_finger(
        cls,
        position: Any,
        normal: Any,
        mu: float,
        torsion: float,
        tangent: Any = None,
        **options: Any,
    ) -> Contact:
        """Soft finger: Coulomb and :math:`|\\tau_z| \\le \\xi f_z`, ξ = ``torsion`` [m] (3.15)."""
        frame = ContactFrame.from_normal(position, normal, tangent)
        return cls("soft_finger", frame, mu=mu, torsion=torsion, **options)

    @classmethod
    def line(cls, start: Any, end: Any, normal: Any, mu: float, **options: Any) -> Contact:
        """Line contact: Coulomb forces at the two ends of the segment ``start``–``end``."""
        first, last = as_vector("start", start), as_vector("end", end)
        axis = last - first
        length = float(np.linalg.norm(axis))
        if length == 0.0:
            raise ContactError(
                f"end must differ from start for a line contact, got both {first.tolist()}; "
                "use Contact.point for a single point"
            )
        frame = ContactFrame.from_normal((first + last) / 2.0, normal, axis)
        along = float(axis @ frame.normal)
        if abs(along) > 1e-9 * length:
            raise ContactError(
                f"the segment start–end must be orthogonal to normal, got a normal "
                f"component of {along:.3g} m; give a segment in the contact plane"
            )
        vertices = np.array([[-length / 2.0, 0.0], [length / 2.0, 0.0]])
        return cls("line", frame, mu=mu, vertices=vertices, half_length=length / 2.0, **options)

    @classmethod
    def surface(
        cls, vertices: Any, normal: Any, mu: float, tangent: Any = None, **options: Any
    ) -> Contact:
        """Surface contact on the convex polygon ``vertices`` (k ≥ 3, 3), framed at the centroid."""
        points = as_matrix("vertices", vertices, 3)
        frame, planar = compute_surface_frame(points, as_vector("normal", normal), tangent)
        return cls("surface", frame, mu=mu, vertices=planar, **options)

    @classmethod
    def rectangle(
        cls,
        center: Any,
        normal: Any,
        half_length: float,
        half_width: float,
        mu: float,
        tangent: Any = None,
        **options: Any,
    ) -> Contact:
        """Rectangle: ``half_length`` [m] along ``tangent`` (x), ``half_width`` [m] along y."""
        length = as_nonnegative("half_length", half_length, "[m]")
        width = as_nonnegative("half_width", half_width, "[m]")
        if length == 0.0 or width == 0.0:
            raise ContactError(
                f"half_length and half_width must be > 0 m, got {length} and {width}; "
                "use Contact.line or Contact.point for a degenerate rectangle"
            )
        frame = ContactFrame.from_normal(center, normal, tangent)
        corners = np.array([[length, width], [-length, width], [-length, -width], [length, -width]])
        return cls(
            "rectangle",
            frame,
            mu=mu,
            vertices=corners,
            half_length=length,
            half_width=width,
            **options,
        )

    @classmethod
    def at_site(cls, mannequin: Any, site: str, mu: float, **options: Any) -> Contact:
        """Contact on the mannequin's contact site ``site``, attached to its frame.

        A ``"rectangle"`` site gives a rectangle contact (its x axis along
        ``half_length``), a ``"point"`` site a Coulomb point contact; the contact frame
        is the site frame, whose z axis is the normal into the body.
        """
        sites: Mapping[str, Any] = mannequin.contact_sites
        if site not in sites:
            raise ContactError(
                f"site must be one of the mannequin's contact sites {sorted(sites)}, "
                f"got {site!r}; check the name"
            )
        description = sites[site]
        origin = ContactFrame(np.zeros(3), np.eye(3))
        if description.shape == "rectangle":
            contact = cls.rectangle(
                np.zeros(3),
                (0.0, 0.0, 1.0),
                description.half_length,
                description.half_width,
                mu,
                tangent=(1.0, 0.0, 0.0),
                **options,
            )
        elif description.shape == "point":
            contact = cls("point", origin, mu=mu, **options)
        else:
            raise ContactError(
                f"site {site!r} has shape {description.shape!r}, expected 'rectangle' or 'point'"
            )
        return dataclasses.replace(contact, body_frame=description.frame, name=site)

    # ------------------------------------------------------------------ placement

    @property
    def is_attached(self) -> bool:
        """Whether the contact frame is given in a body frame rather than in the world."""
        return self.body_frame is not None

    @property
    def position(self) -> np.ndarray:
        """Contact-frame origin in the parent frame [m] (a copy)."""
        return self.frame.position.copy()

    @property
    def normal(self) -> np.ndarray:
        """Unit contact normal in parent axes, from the environment into the body (a copy)."""
        return self.frame.normal

    @property
    def points(self) -> np.ndarray:
        """Points bearing the forces in the parent frame, (k, 3) [m] (a new array)."""
        # R (x, y, 0) + p: the vertices' plane is spanned by the frame's first two axes
        return self.vertices @ self.frame.rotation[:, :2].T + self.frame.position

    @property
    def friction_cone(self) -> FrictionCone:
        """The exact Coulomb cone of each force point (3.14), contact-frame coordinates."""
        return FrictionCone(0.0 if self.kind == "frictionless" else self.mu)

    def moved(self, rotation: Any, translation: Any) -> Contact:
        r"""Return the contact after the rigid motion :math:`x \mapsto R x + t` of its parent."""
        return dataclasses.replace(self, frame=self.frame.moved(rotation, translation))

    def placed(self, rotation: Any, translation: Any) -> Contact:
        """Return this attached contact in the world, its body frame being at (R, t)."""
        return dataclasses.replace(
            self, frame=self.frame.moved(check_rotation(rotation), translation), body_frame=None
        )

    def attached_to(self, body_frame: str) -> Contact:
        """Return the same contact with its frame read in the body frame ``body_frame``."""
        return dataclasses.replace(self, body_frame=str(body_frame))

    # ------------------------------------------------------------------ cones

    def compute_label(self, edges: int | None = None, approximation: str = "inner") -> Label:
        """Return ``"exact"`` if the contact's cone is polyhedral, else the approximation."""
        label = check_approximation(approximation)
        if edges is not None:
            check_edges(edges)
        if self.kind == "frictionless" or self.mu == 0.0:
            return "exact"
        return label

    def _compute_pyramid_rays(self, edges: int | None, approximation: str) -> np.ndarray:
        mu = 0.0 if self.kind == "frictionless" else self.mu
        count = DEFAULT_EDGES if edges is None else edges
        return compute_friction_pyramid(mu, count, check_approximation(approximation)).rays

    def compute_local_generators(
        self, edges: int | None = None, approximation: str = "inner"
    ) -> np.ndarray:
        r"""Return wrench generators (6, K), contact-frame axes, at the contact-frame origin.

        Column :math:`(r, p \times r)` for each force point :math:`p` and pyramid edge
        :math:`r`; a soft finger adds :math:`\pm \xi r_z` on :math:`\tau_z`.
        """
        self.compute_label(edges, approximation)
        rays = self._compute_pyramid_rays(edges, approximation)
        if self.kind == "soft_finger":
            twist = np.zeros((3, rays.shape[1]))
            twist[2] = self.torsion * rays[2]
            return np.hstack([np.vstack([rays, twist]), np.vstack([rays, -twist])])
        # p × r for p = (x, y, 0): (y r_z, −x r_z, x r_y − y r_x), every vertex at once;
        # column v·n + k holds vertex v and edge k
        x, y = self.vertices[:, :1], self.vertices[:, 1:]
        generators = np.empty((6, len(self.vertices), rays.shape[1]))
        generators[:3] = rays[:, None, :]
        generators[3] = y * rays[2]
        generators[4] = -x * rays[2]
        generators[5] = x * rays[1] - y * rays[0]
        return generators.reshape(6, -1)

    def compute_force_generators(
        self, edges: int | None = None, approximation: str = "inner"
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r"""Return the generators as forces at points plus pure couples, parent frame.

        Column k of :meth:`compute_wrench_generators` at a point :math:`o` is
        :math:`(f_k,\ (p_k - o) \times f_k + m_k)`; this returns the unit forces
        :math:`f` (3, K), their application points :math:`p` (K, 3) [m] and the couples
        :math:`m` (3, K) (a soft finger's torsion, zero otherwise), in that column order.
        """
        self.compute_label(edges, approximation)
        rays = self._compute_pyramid_rays(edges, approximation)
        rotation = self.frame.rotation
        forces = rotation @ rays
        count = rays.shape[1]
        if self.kind == "soft_finger":
            twist = np.outer(rotation[:, 2], self.torsion * rays[2])  # R (0, 0, ξ r_z)
            points = np.repeat(self.frame.position[None, :], 2 * count, axis=0)
            return (
                np.concatenate([forces, forces], axis=1),
                points,
                np.concatenate([twist, -twist], axis=1),
            )
        forces = np.concatenate([forces] * len(self.vertices), axis=1)
        return forces, self.points.repeat(count, axis=0), np.zeros_like(forces)

    def compute_local_halfspaces(
        self, edges: int | None = None, approximation: str = "inner"
    ) -> np.ndarray | None:
        """Return a closed-form H-form (m, 6) of the local cone, or ``None`` if none is known.

        Closed forms: point kinds (pyramid rows and zero moments) and rectangles with
        4 edges (:func:`~poise.contact.rectangle.compute_rectangle_halfspaces`).
        """
        self.compute_label(edges, approximation)
        mu = 0.0 if self.kind == "frictionless" else self.mu
        count = DEFAULT_EDGES if edges is None else edges
        if self.kind in _POINT_KINDS:
            pyramid = compute_friction_pyramid(mu, count, check_approximation(approximation))
            force_rows = np.hstack([pyramid.halfspaces, np.zeros((len(pyramid.halfspaces), 3))])
            if self.kind != "soft_finger":
                return np.vstack([force_rows, _zero_moment_rows((0, 1, 2))])
            torsion_rows = _unit_rows(
                np.array([[0, 0, -self.torsion, 0, 0, 1.0], [0, 0, -self.torsion, 0, 0, -1.0]])
            )
            return np.vstack([force_rows, _zero_moment_rows((0, 1)), torsion_rows])
        if self.kind == "rectangle" and count == DEFAULT_EDGES:
            pyramid_mu = compute_friction_pyramid(
                mu, count, check_approximation(approximation)
            ).pyramid_mu / math.sqrt(2.0)
            return compute_rectangle_halfspaces(self.half_length, self.half_width, pyramid_mu)
        return None

    def compute_wrench_generators(
        self, point: Any = None, edges: int | None = None, approximation: str = "inner"
    ) -> np.ndarray:
        """Return wrench generators (6, K), parent axes, at ``point`` (default: contact origin)."""
        local = compute_wrench_rotation(self.frame.rotation) @ self.compute_local_generators(
            edges, approximation
        )
        if point is None:
            return local
        return compute_wrench_transport(self.frame.position, point) @ local

    def wrench_cone(
        self, point: Any = None, edges: int | None = None, approximation: str = "inner"
    ) -> ContactWrenchCone:
        """Return this contact's wrench cone at ``point`` (default: its origin), parent axes.

        The H-form is the closed form where one is known, else computed by the
        geometry layer from the generators.
        """
        label = self.compute_label(edges, approximation)
        cone = ContactWrenchCone.from_rays(
            self.compute_local_generators(edges, approximation),
            np.zeros(3),
            label,
            halfspaces=self.compute_local_halfspaces(edges, approximation),
        )
        placed = cone.moved(self.frame.rotation, self.frame.position)
        if point is None:
            return placed
        return placed.transported_to(point)
