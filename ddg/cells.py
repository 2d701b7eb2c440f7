r"""The local averaging cells of a vertex, as polygons (chapter "Normals and local averaging").

:func:`ddg.vertex_areas` gives the *areas* of the barycentric, Voronoi (circumcentric) and
mixed cells; this module gives the cells themselves, for drawing them and for checking
the area formulas against the polygons they measure.

Every cell of vertex ``v`` is the union of one *piece* per incident triangle. The piece of
corner ``c`` of face ``f = (x_c, x_{c+1}, x_{c+2})`` is the quadrilateral

.. math::

    \bigl(x_c,\ \tfrac12(x_c + x_{c+1}),\ p_f,\ \tfrac12(x_c + x_{c+2})\bigr),

with the *cell centre* :math:`p_f` of the face (eq. cell-piece):

=================  ====================================================================
kind               cell centre :math:`p_f`
=================  ====================================================================
``"barycentric"``  the barycentre :math:`\tfrac13(x_i + x_j + x_k)`
``"voronoi"``      the circumcentre (outside the triangle when it is obtuse)
``"mixed"``        the circumcentre if no angle exceeds :math:`\pi/2`, otherwise the
                   midpoint of the edge opposite the obtuse angle
=================  ====================================================================

The signed area of a piece (positive when it runs counter-clockwise seen from the face
normal) is the corner's share in :func:`ddg.vertex_areas`: :math:`A_T/3`, the Voronoi
formula :math:`\tfrac18(\lVert x_i-x_k\rVert^2\cot\theta_j+\lVert x_i-x_j\rVert^2\cot\theta_k)`
(negative for some corners of obtuse triangles), and Meyer et al.'s
:math:`A_T/2` / :math:`A_T/4` split.

====================================  ============================================
function                              returns
====================================  ============================================
:func:`face_barycenters`              ``(m, 3)`` barycentres
:func:`face_circumcenters`            ``(m, 3)`` circumcentres
:func:`face_cell_centers`             ``(m, 3)`` the cell centre of each kind
:func:`corner_cell_pieces`            ``(m, 3, 4, 3)`` the piece of every corner
:func:`vertex_cell_polygon`           ``(k, 3)`` the cell of one vertex, in order
:func:`polygon_area`                  signed area of a planar polygon (shoelace)
====================================  ============================================
"""

from __future__ import annotations

import numpy as np

from .errors import MeshError
from .mesh import Topology, _listing, as_faces, as_mesh, as_vertices

__all__ = [
    "CELL_KINDS",
    "corner_cell_pieces",
    "face_barycenters",
    "face_cell_centers",
    "face_circumcenters",
    "polygon_area",
    "vertex_cell_polygon",
]

#: The three kinds of averaging cell, as accepted by :func:`ddg.vertex_areas`.
CELL_KINDS = ("barycentric", "voronoi", "mixed")


def _check_kind(kind):
    if kind not in CELL_KINDS:
        raise ValueError(f"kind must be one of {CELL_KINDS}, got {kind!r}")


def face_barycenters(V, F) -> np.ndarray:
    r"""Barycentre (centroid) of every triangle.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    B : (m, 3) float array
        :math:`b_f = \tfrac13 (x_i + x_j + x_k)`, a position (units of length).

    Examples
    --------
    >>> import numpy as np, ddg.cells as cells
    >>> V = np.array([[0., 0, 0], [3, 0, 0], [0, 3, 0]])
    >>> cells.face_barycenters(V, [[0, 1, 2]])
    array([[1., 1., 0.]])
    """
    V, F, _ = as_mesh(V, F)
    return V[F].mean(axis=1)


def face_circumcenters(V, F) -> np.ndarray:
    r"""Circumcentre of every triangle: the point equidistant from its three vertices.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    C : (m, 3) float array
        With :math:`a = x_j - x_i`, :math:`b = x_k - x_i` and :math:`w = a \times b`
        (eq. circumcentre),

        .. math::

            c_f = x_i + \frac{\lVert a\rVert^2\, (b \times w) + \lVert b\rVert^2\, (w \times a)}
                             {2 \lVert w\rVert^2}.

        It lies in the plane of the triangle; inside it for acute triangles, at the
        midpoint of the hypotenuse for right triangles and beyond the longest edge for
        obtuse ones.

    Raises
    ------
    MeshError
        On zero-area faces (named), which have no circumcircle.

    Examples
    --------
    >>> import numpy as np, ddg.cells as cells
    >>> V = np.array([[0., 0, 0], [2, 0, 0], [0, 2, 0]])
    >>> cells.face_circumcenters(V, [[0, 1, 2]])  # midpoint of the hypotenuse
    array([[1., 1., 0.]])
    """
    V, F, _ = as_mesh(V, F)
    X = V[F]
    a = X[:, 1] - X[:, 0]
    b = X[:, 2] - X[:, 0]
    w = np.cross(a, b)
    w2 = np.einsum("fi,fi->f", w, w)
    if not (w2 > 0).all():
        raise MeshError(f"the circumcentre is undefined on zero-area faces "
                        f"{_listing(np.flatnonzero(w2 == 0))}")
    a2 = np.einsum("fi,fi->f", a, a)
    b2 = np.einsum("fi,fi->f", b, b)
    num = a2[:, None] * np.cross(b, w) + b2[:, None] * np.cross(w, a)
    return X[:, 0] + num / (2.0 * w2[:, None])


def face_cell_centers(V, F, kind: str = "mixed") -> np.ndarray:
    r"""The point where the pieces of a triangle's three vertex cells meet.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    kind : {"barycentric", "voronoi", "mixed"}

    Returns
    -------
    P : (m, 3) float array
        The barycentre, the circumcentre, or (``"mixed"``) the circumcentre of non-obtuse
        triangles and the midpoint of the edge opposite the obtuse angle of obtuse ones
        (the lecture's "midpoint of opposite edge"; for a right triangle both coincide).

    Raises
    ------
    ValueError
        For an unknown ``kind``.
    MeshError
        On zero-area faces for ``"voronoi"`` and ``"mixed"``.
    """
    _check_kind(kind)
    V, F, _ = as_mesh(V, F)
    if kind == "barycentric":
        return face_barycenters(V, F)
    C = face_circumcenters(V, F)
    if kind == "voronoi":
        return C
    X = V[F]
    # dot product of the two edges leaving each corner: negative at an obtuse corner
    dot = np.einsum("fci,fci->fc", X[:, [1, 2, 0]] - X, X[:, [2, 0, 1]] - X)
    obtuse = dot < 0
    f, c = np.nonzero(obtuse)  # at most one obtuse corner per face
    C[f] = 0.5 * (X[f, (c + 1) % 3] + X[f, (c + 2) % 3])
    return C


def corner_cell_pieces(V, F, kind: str = "mixed") -> np.ndarray:
    r"""The piece of every corner's averaging cell inside its triangle.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    kind : {"barycentric", "voronoi", "mixed"}

    Returns
    -------
    Q : (m, 3, 4, 3) float array
        ``Q[f, c]`` is the quadrilateral
        :math:`(x_c, \tfrac12(x_c + x_{c+1}), p_f, \tfrac12(x_c + x_{c+2}))` of eq.
        (cell-piece), ``p_f`` from :func:`face_cell_centers`; counter-clockwise when
        ``p_f`` lies inside the triangle. Its signed area (:func:`polygon_area` with the
        face normal) is the corner's share of :func:`ddg.vertex_areas` of that ``kind``.
    """
    V, F, _ = as_mesh(V, F)
    P = face_cell_centers(V, F, kind)
    X = V[F]
    Q = np.empty(F.shape + (4, 3))
    Q[:, :, 0] = X
    Q[:, :, 1] = 0.5 * (X + X[:, [1, 2, 0]])
    Q[:, :, 2] = P[:, None, :]
    Q[:, :, 3] = 0.5 * (X + X[:, [2, 0, 1]])
    return Q


def vertex_cell_polygon(V, F, v: int, kind: str = "mixed") -> np.ndarray:
    r"""The averaging cell of vertex ``v`` as one polygon, counter-clockwise about ``v``.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
        A manifold, consistently oriented mesh (a :class:`~ddg.Topology` is built if
        needed).
    v : int
        The vertex.
    kind : {"barycentric", "voronoi", "mixed"}

    Returns
    -------
    P : (k, 3) float array
        For the neighbours :math:`a_0, \dots, a_{d}` of ``v`` in counter-clockwise order
        (:meth:`Topology.one_ring`) and the cell centres :math:`p_t` of the faces between
        them: :math:`(m_0, p_0, m_1, p_1, \dots, p_{d-1})` with the edge midpoints
        :math:`m_t = \tfrac12(x_v + x_{a_t})` for an interior vertex (``k = 2d``), and the
        same followed by :math:`m_d` and :math:`x_v` itself for a boundary vertex. The
        polygon is not simple where a Voronoi piece is negative (obtuse triangles); its
        signed area is still :func:`ddg.vertex_areas` of that ``kind`` when the one-ring
        is planar.

    Raises
    ------
    ValueError
        For an unknown ``kind`` or a vertex index out of range.
    MeshError
        If ``F`` is not a manifold mesh (from :class:`~ddg.Topology`).

    Examples
    --------
    >>> import numpy as np, ddg, ddg.cells as cells
    >>> V, F = ddg.grid(2, 2)
    >>> P = cells.vertex_cell_polygon(V, F, 4, "barycentric")  # the centre vertex
    >>> P.shape, round(cells.polygon_area(P), 12), round(float(ddg.vertex_areas(V, F, "barycentric")[4]), 12)
    ((12, 3), 0.25, 0.25)
    """
    _check_kind(kind)
    topo = F if isinstance(F, Topology) else Topology(as_faces(F), np.asarray(V).shape[0])
    V = as_vertices(V, topo.n_vertices)
    v = topo._check_vertex(v)
    FF = topo.F
    faces = topo.vertex_faces(v)
    P = face_cell_centers(V, FF[faces], kind)
    pts = []
    last = None
    for t, f in enumerate(faces):
        c = int(np.flatnonzero(FF[f] == v)[0])
        a = FF[f, (c + 1) % 3]
        last = FF[f, (c + 2) % 3]
        pts.append(0.5 * (V[v] + V[a]))
        pts.append(P[t])
    if topo.is_boundary_vertex[v]:
        pts.append(0.5 * (V[v] + V[last]))
        pts.append(V[v])
    return np.array(pts)


def polygon_area(P, normal=None) -> float:
    r"""Signed area of a closed planar polygon (the shoelace formula).

    Parameters
    ----------
    P : (k, 2) or (k, 3) array_like
        The corners in order; the last is joined to the first.
    normal : (3,) array_like, optional
        For polygons in space: the unit normal of their plane, which fixes the sign.
        Default: ``+e_z`` (a polygon in the plane ``z = const``, or its projection).

    Returns
    -------
    A : float
        :math:`\tfrac12 \sum_t (p_t \times p_{t+1}) \cdot n` (eq. shoelace), positive when
        the polygon runs counter-clockwise about ``normal``. Units length². For a polygon
        that winds twice around a region that region counts twice; a part traversed
        clockwise counts negatively.

    Raises
    ------
    ValueError
        If ``P`` is not a ``(k, 2)`` or ``(k, 3)`` array with ``k >= 3``.

    Examples
    --------
    >>> from ddg.cells import polygon_area
    >>> polygon_area([[0, 0], [2, 0], [2, 1], [0, 1]])
    2.0
    >>> polygon_area([[0, 0], [0, 1], [2, 1], [2, 0]])  # clockwise
    -2.0
    """
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[1] not in (2, 3) or P.shape[0] < 3:
        raise ValueError(f"a polygon needs shape (k, 2) or (k, 3) with k >= 3, got {P.shape}")
    if P.shape[1] == 2:
        x, y = P[:, 0], P[:, 1]
        return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    n = np.array([0.0, 0.0, 1.0]) if normal is None else np.asarray(normal, dtype=float)
    if n.shape != (3,):
        raise ValueError(f"normal must have shape (3,), got {n.shape}")
    P = P - P[0]  # translation invariance, and smaller round-off
    return 0.5 * float(np.cross(P, np.roll(P, -1, axis=0)).sum(axis=0) @ n)
