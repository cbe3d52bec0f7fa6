"""Independent references for the balance tests: cddlib's facets of a stance's generators."""

from __future__ import annotations

import cdd
import numpy as np


def compute_cdd_facets(generators: np.ndarray) -> np.ndarray:
    """Facets (m, d), ``a·w ≤ 0``, of the full-dimensional cone pos(G), by cddlib.

    cddlib's double description runs in exact rational arithmetic: no LP, no Qhull, no
    tolerance. A cone with lineality or without interior is refused (assertion).
    """
    rows = np.hstack([np.zeros((generators.shape[1], 1)), generators.T])
    matrix = cdd.matrix_from_array(rows.tolist(), rep_type=cdd.RepType.GENERATOR)
    inequalities = cdd.copy_inequalities(cdd.polyhedron_from_matrix(matrix))
    assert not inequalities.lin_set  # a full-dimensional cone: facets only
    return -np.array(inequalities.array, dtype=float)[:, 1:]  # cdd rows [0, b] mean b·w ≥ 0


def compute_cdd_radius(generators: np.ndarray, wrench: np.ndarray, length_scale: float) -> float:
    """Signed distance from ``wrench`` to the nearest facet of pos(G) in the norm ‖S w‖.

    S = diag(1, 1, 1, 1/L, 1/L, 1/L): the distance from an interior point to the facet
    a·w = 0 is −a·w / ‖S⁻¹ a‖; the least over the facets is the radius of the largest
    ball inside (negative outside).
    """
    facets = compute_cdd_facets(generators)
    inverse = np.array([1.0, 1.0, 1.0, length_scale, length_scale, length_scale])
    return float(np.min(-(facets @ wrench) / np.linalg.norm(facets * inverse, axis=1)))


def compute_cdd_scaling(generators: np.ndarray, wrench: np.ndarray, vertices: np.ndarray) -> float:
    """Largest α with w0 + α v_j in pos(G) for every vertex v_j, from cddlib's facets.

    For w0 inside, facet a bounds α along v by −a·w0 / a·v when a·v > 0 (Zhu 2003).
    """
    facets = compute_cdd_facets(generators)
    slack = -(facets @ wrench)  # ≥ 0 inside
    rates = facets @ vertices.T  # (m, n)
    with np.errstate(divide="ignore"):
        bounds = np.where(rates > 0.0, slack[:, None] / np.where(rates > 0.0, rates, 1.0), np.inf)
    return float(np.min(bounds))
