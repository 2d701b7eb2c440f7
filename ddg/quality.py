r"""Triangle quality (chapter "Discrete curvatures", lecture 001).

How well a triangle conditions the formulas built on it: the ratio of circumradius to
shortest edge :math:`R/\ell_{\min}` (:math:`1/\sqrt3` for the equilateral triangle, unbounded
for needles and caps), a classification of every face into ``"good"``, ``"needle"`` (a tiny
angle) and ``"cap"`` (an angle near :math:`\pi`), and summary statistics of the corner
angles.

==========================================  =====================================================
``circumradius_to_shortest_edge``           :math:`R/\ell_{\min}` per face
``classify_triangles``                      ``"good"``, ``"needle"``, ``"cap"``
``angle_statistics``                        summary of the corner angles
==========================================  =====================================================
"""

from __future__ import annotations

import numpy as np

from .geometry import corner_angles, face_areas, face_edge_lengths
from .errors import MeshError
from .mesh import _listing, as_mesh

__all__ = [
    "angle_statistics",
    "circumradius_to_shortest_edge",
    "classify_triangles",
    "TRIANGLE_CLASSES",
]


# --------------------------------------------------------------------------------------
# mesh quality (lectures 000 and 001)
# --------------------------------------------------------------------------------------

def circumradius_to_shortest_edge(V, F) -> np.ndarray:
    r"""Ratio of circumradius to shortest edge of every face.

    :math:`\rho_f = R_f/\ell_{\min} = \dfrac{\ell_0\ell_1\ell_2}{4a_f\,\ell_{\min}}
    = \dfrac{1}{2\sin\theta_{\min}}` (law of sines), eq. (dc-radius-edge). Dimensionless,
    scale invariant; :math:`1/\sqrt3 \approx 0.577` for the equilateral triangle (its
    minimum), large for needles and caps alike.

    Returns
    -------
    rho : (m,) float array

    Raises
    ------
    MeshError
        On zero-area faces (infinite circumradius), named.

    Examples
    --------
    >>> import numpy as np
    >>> from ddg import circumradius_to_shortest_edge
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    >>> bool(np.isclose(circumradius_to_shortest_edge(V, [[0, 1, 2]])[0], 1 / np.sqrt(3)))
    True
    """
    V, F, _ = as_mesh(V, F)
    l = face_edge_lengths(V, F)
    a = face_areas(V, F)
    if not (a > 0).all():
        raise MeshError(f"the circumradius is infinite on zero-area faces {_listing(np.flatnonzero(a <= 0))}")
    return l.prod(axis=1) / (4.0 * a * l.min(axis=1))


TRIANGLE_CLASSES = ("good", "needle", "cap")


def classify_triangles(V, F, min_angle: float = 20.0, cap_angle: float = 120.0) -> np.ndarray:
    r"""Sort triangles into ``"good"``, ``"needle"`` and ``"cap"`` by their angles (degrees).

    * ``"cap"``: the largest angle is at least ``cap_angle`` (a vertex close to the opposite
      edge; default 120°);
    * ``"needle"``: not a cap, but the smallest angle is below ``min_angle`` (one short edge;
      default 20°, i.e. :math:`R/\ell_{\min} > 1/(2\sin 20°) \approx 1.46`);
    * ``"good"``: the rest.

    Both bad kinds have a large :func:`circumradius_to_shortest_edge`; only the angles tell
    them apart.

    Returns
    -------
    kind : (m,) array of str, values in ``TRIANGLE_CLASSES``
    """
    min_angle, cap_angle = float(min_angle), float(cap_angle)
    if not (0 < min_angle < 60 and 60 < cap_angle < 180):
        raise ValueError(f"need 0 < min_angle < 60 < cap_angle < 180 (degrees), got "
                         f"{min_angle}, {cap_angle}")
    V, F, _ = as_mesh(V, F)
    theta = np.degrees(corner_angles(V, F))
    kind = np.full(len(F), "good", dtype="<U6")
    kind[theta.min(axis=1) < min_angle] = "needle"
    kind[theta.max(axis=1) >= cap_angle] = "cap"
    return kind


def angle_statistics(V, F) -> dict:
    r"""Summary of the corner angles of a mesh (degrees).

    Returns
    -------
    dict with
        ``min``, ``max``: smallest and largest corner angle; ``mean_min``: mean over faces of
        the smallest angle; ``obtuse``: fraction of faces with an angle > 90°;
        ``below_30``: fraction of faces with an angle < 30°; ``rho_max``: the largest
        :func:`circumradius_to_shortest_edge`.
    """
    V, F, _ = as_mesh(V, F)
    theta = np.degrees(corner_angles(V, F))
    return {
        "min": float(theta.min()),
        "max": float(theta.max()),
        "mean_min": float(theta.min(axis=1).mean()),
        "obtuse": float((theta.max(axis=1) > 90).mean()),
        "below_30": float((theta.min(axis=1) < 30).mean()),
        "rho_max": float(circumradius_to_shortest_edge(V, F).max()),
    }
