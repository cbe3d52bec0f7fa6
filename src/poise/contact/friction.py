r"""Coulomb friction cones: exact (second-order cone) and polyhedral (pyramids).

All forces here are in contact-frame coordinates :math:`f = (f_x, f_y, f_z)` [N],
:math:`z` along the normal (into the body). The exact cone of eq. (3.14) is

.. math::

    \mathcal{F}_\mu = \{ f : \sqrt{f_x^2 + f_y^2} \le \mu f_z \},

a cone of revolution of half-angle :math:`\alpha = \operatorname{atan} \mu`. With
:math:`\mu = 0` it is the ray of pressure forces (the frictionless contact, eq. 3.12).

A polyhedral approximation :math:`\mathcal{F}^*_\mu` with ``edges`` = n ≥ 3 is always
labelled (``conventions.py``):

``"inner"``
    the n edges lie on the exact cone, at angles :math:`\theta_k = (2k + 1)\pi / n`;
    :math:`\mathcal{F}^*_\mu \subset \mathcal{F}_\mu`.
``"outer"``
    the n faces are tangent to the exact cone (edges on the cone of coefficient
    :math:`\mu / \cos(\pi / n)`); :math:`\mathcal{F}_\mu \subset \mathcal{F}^*_\mu`.

With n = 4 the inner pyramid is :math:`|f_x|, |f_y| \le (\mu/\sqrt 2) f_z` and the
outer one :math:`|f_x|, |f_y| \le \mu f_z` (:attr:`FrictionPyramid.pyramid_mu` over √2).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Final, Literal

import numpy as np

from poise.contact._validation import as_nonnegative, as_vector
from poise.errors import ContactError

__all__ = [
    "DEFAULT_EDGES",
    "MEMBERSHIP_TOLERANCE",
    "MINIMUM_EDGES",
    "Approximation",
    "FrictionCone",
    "FrictionPyramid",
    "check_approximation",
    "check_edges",
    "compute_friction_pyramid",
]

Approximation = Literal["inner", "outer"]

DEFAULT_EDGES: Final[int] = 4
"""Edges of the pyramid used when a round cone must be made polyhedral and none is given."""

MINIMUM_EDGES: Final[int] = 3
"""Fewest edges of a polyhedral friction cone (fewer do not span a 3-D cone)."""

MEMBERSHIP_TOLERANCE: Final[float] = 1e-9  # [unitless], relative to the force norm
"""Slack accepted by membership tests, relative to the norm of the tested vector."""


_PYRAMID_CACHE_SIZE: Final[int] = 256
"""Pyramids kept, by (μ, edges, approximation): a stance's contacts share a few."""


def check_edges(edges: Any) -> int:
    """Return ``edges`` as an int ≥ :data:`MINIMUM_EDGES` or raise :class:`ContactError`."""
    if isinstance(edges, bool) or not isinstance(edges, (int, np.integer)) or edges < MINIMUM_EDGES:
        raise ContactError(
            f"edges must be an integer ≥ {MINIMUM_EDGES}, got {edges!r}; "
            "use edges=None for the default 4-sided inner pyramid"
        )
    return int(edges)


def check_approximation(approximation: Any) -> Approximation:
    """Return ``approximation`` if it is ``"inner"`` or ``"outer"``, else raise."""
    if approximation == "inner":
        return "inner"
    if approximation == "outer":
        return "outer"
    raise ContactError(
        f"approximation must be 'inner' or 'outer', got {approximation!r}; "
        "'inner' keeps edges on the cone, 'outer' keeps faces tangent to it"
    )


@dataclass(frozen=True, eq=False)
class FrictionPyramid:
    r"""A polyhedral friction cone in both forms, contact-frame coordinates.

    ``rays`` is :math:`R` (3, n) with unit columns, the cone being :math:`\{R\lambda,
    \lambda \ge 0\}` (3.16); ``halfspaces`` is :math:`A` (m, 3) with unit rows, the
    cone being :math:`\{f : A f \le 0\}` (3.18). Both describe the same set.
    """

    mu: float
    edges: int
    approximation: Approximation
    rays: np.ndarray
    halfspaces: np.ndarray

    @property
    def pyramid_mu(self) -> float:
        """Coefficient μ̃ of the edge directions, ``(μ̃ cos θ, μ̃ sin θ, 1)``."""
        if self.approximation == "inner":
            return self.mu
        return self.mu / math.cos(math.pi / self.edges)

    def contains(self, force: Any, tolerance: float = MEMBERSHIP_TOLERANCE) -> bool:
        """Return whether ``force`` (3,) [N] satisfies ``A f ≤ tolerance ‖f‖``."""
        vector = as_vector("force", force)
        return bool(np.max(self.halfspaces @ vector) <= tolerance * np.linalg.norm(vector))


def compute_friction_pyramid(
    mu: float, edges: int = DEFAULT_EDGES, approximation: Approximation = "inner"
) -> FrictionPyramid:
    r"""Return the n-edge pyramid approximating :math:`\mathcal{F}_\mu` (3.14), inner or outer.

    Edges point along :math:`(\tilde\mu \cos\theta_k, \tilde\mu \sin\theta_k, 1)`, with
    :math:`\theta_k = (2k+1)\pi/n` and :math:`\tilde\mu = \mu` (inner) or
    :math:`\mu/\cos(\pi/n)` (outer). The face between edges k and k+1 has the outward
    normal :math:`(\cos\varphi_k, \sin\varphi_k, -\tilde\mu\cos(\pi/n))`,
    :math:`\varphi_k = 2(k+1)\pi/n`. When μ = 0 every edge is the normal and the
    H-form is the ray :math:`f_x = f_y = 0 \le f_z`.
    """
    mu = as_nonnegative("mu", mu, "(unitless Coulomb coefficient)")
    return _build_friction_pyramid(mu, check_edges(edges), check_approximation(approximation))


@functools.lru_cache(maxsize=_PYRAMID_CACHE_SIZE)
def _build_friction_pyramid(mu: float, count: int, label: Approximation) -> FrictionPyramid:
    """The pyramid of checked arguments; shared, as it is frozen and its arrays read-only."""
    half_step = math.pi / count
    pyramid_mu = mu if label == "inner" else mu / math.cos(half_step)
    edge_angles = (2.0 * np.arange(count) + 1.0) * half_step
    # Unit edge directions: (sin α cos θ, sin α sin θ, cos α), tan α = μ̃; stable for large μ.
    alpha = math.atan(pyramid_mu)
    rays = np.vstack(
        [
            math.sin(alpha) * np.cos(edge_angles),
            math.sin(alpha) * np.sin(edge_angles),
            np.full(count, math.cos(alpha)),
        ]
    )
    face_angles = edge_angles + half_step
    # Face normal (cos φ, sin φ, −μ̃ cos(π/n)), scaled by cos β with tan β = μ̃ cos(π/n).
    beta = math.atan(pyramid_mu * math.cos(half_step))
    halfspaces = np.column_stack(
        [
            math.cos(beta) * np.cos(face_angles),
            math.cos(beta) * np.sin(face_angles),
            np.full(count, -math.sin(beta)),
        ]
    )
    if mu == 0.0:
        rays = np.array([[0.0], [0.0], [1.0]])
        halfspaces = np.array(
            [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
        )
    rays.setflags(write=False)
    halfspaces.setflags(write=False)
    return FrictionPyramid(mu, count, label, rays, halfspaces)


@dataclass(frozen=True)
class FrictionCone:
    r"""The exact Coulomb cone :math:`\mathcal{F}_\mu` of eq. (3.14), in contact-frame coordinates.

    Membership and the Euclidean distance to the cone are computed in closed form:
    with :math:`r = \|f_t\|` and :math:`z = f_z`, the point :math:`(r, z)` of the
    half-plane is inside when :math:`r \le \mu z`, projects on the apex when
    :math:`\mu r \le -z` (the polar cone) and otherwise on the generatrix :math:`r = \mu z`,
    at the distance :math:`(r - \mu z) / \sqrt{1 + \mu^2}`.
    """

    mu: float

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "mu", as_nonnegative("mu", self.mu, "(unitless Coulomb coefficient)")
        )

    def contains(self, force: Any, tolerance: float = MEMBERSHIP_TOLERANCE) -> bool:
        """Return whether ``force`` (3,) [N] is in the cone, up to ``tolerance`` × ‖f‖."""
        vector = as_vector("force", force)
        return self.distance(vector) <= tolerance * float(np.linalg.norm(vector))

    def distance(self, force: Any) -> float:
        """Return the Euclidean distance [N] from ``force`` (3,) to the cone (0 inside)."""
        vector = as_vector("force", force)
        radial = math.hypot(vector[0], vector[1])
        normal = float(vector[2])
        if radial <= self.mu * normal:
            return 0.0
        if self.mu * radial <= -normal:
            return math.hypot(radial, normal)
        return (radial - self.mu * normal) / math.sqrt(1.0 + self.mu * self.mu)

    def signed_distance(self, force: Any) -> float:
        """Return the distance [N] to the cone's boundary, positive inside, negative outside."""
        vector = as_vector("force", force)
        outside = self.distance(vector)
        if outside > 0.0:
            return -outside
        radial = math.hypot(vector[0], vector[1])
        return (self.mu * float(vector[2]) - radial) / math.sqrt(1.0 + self.mu * self.mu)

    def project(self, force: Any) -> np.ndarray:
        """Return the point of the cone nearest to ``force`` (3,) [N] (closed form)."""
        vector = as_vector("force", force)
        radial = math.hypot(vector[0], vector[1])
        normal = float(vector[2])
        if radial <= self.mu * normal:
            return vector
        if self.mu * radial <= -normal:
            return np.zeros(3)
        # Foot of the perpendicular on the generatrix r = μ z in the (r, z) half-plane.
        height = (self.mu * radial + normal) / (1.0 + self.mu * self.mu)
        if radial == 0.0:
            return np.array([0.0, 0.0, height])
        scale = self.mu * height / radial
        return np.array([vector[0] * scale, vector[1] * scale, height])

    def pyramid(
        self, edges: int = DEFAULT_EDGES, approximation: Approximation = "inner"
    ) -> FrictionPyramid:
        """Return the labelled polyhedral approximation (see :func:`compute_friction_pyramid`)."""
        return compute_friction_pyramid(self.mu, edges, approximation)
