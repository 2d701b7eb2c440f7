r"""Loop subdivision (chapter "Triangle meshes", lecture 004 §1.3).

One step splits every triangle into four at its edge midpoints (topological refinement)
and then moves every vertex (geometric update):

* an *even* (old) interior vertex of valence :math:`k` moves to
  :math:`(1 - k\beta_k)\,x + \beta_k \sum_{j \in N_1} x_j` with Loop's weight
  :math:`\beta_k = \frac1k\bigl(\frac58 - (\frac38 + \frac14\cos\frac{2\pi}{k})^2\bigr)`,
  eq. (loop-beta); :math:`\beta_6 = 1/16`;
* an *odd* (new) vertex on an interior edge :math:`(i, j)` with opposite vertices
  :math:`k, l` is :math:`\frac38(x_i + x_j) + \frac18(x_k + x_l)`;
* on the boundary the curve rule of cubic B-splines: odd vertices at edge midpoints,
  even vertices at :math:`\frac34 x + \frac18(x_a + x_b)` with their two boundary neighbours.

The limit surface is :math:`C^2` except at extraordinary vertices (valence :math:`\ne 6`),
where it is :math:`C^1`. The limit position of a vertex is
:math:`(1 - k\chi_k)\,x + \chi_k\sum_j x_j` with :math:`\chi_k = 1/(\frac{3}{8\beta_k} + k)`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .errors import MeshError
from .mesh import Topology, as_faces, as_vertices

__all__ = ["loop_beta", "loop_limit_positions", "loop_subdivide", "loop_subdivision_matrix"]


def loop_beta(k):
    r"""Loop's even-vertex weight :math:`\beta_k` for valence ``k`` (array-like).

    Examples
    --------
    >>> import ddg
    >>> float(ddg.loop_beta(6)) == 1 / 16
    True
    """
    k = np.asarray(k, dtype=float)
    if np.any(k < 3):
        raise ValueError("Loop's weight needs valence k >= 3")
    return (0.625 - (0.375 + 0.25 * np.cos(2 * np.pi / k)) ** 2) / k


def _topology(V, F):
    if isinstance(F, Topology):
        return as_vertices(V, F.n_vertices), F
    V = as_vertices(V)
    return V, Topology(as_faces(F, len(V)), len(V))


def loop_subdivision_matrix(F, n_vertices: int | None = None):
    """One Loop step as a sparse matrix ``S`` and the refined faces.

    Parameters
    ----------
    F : (m, 3) int array_like or Topology
    n_vertices : int, optional

    Returns
    -------
    S : (n + n_e, n) scipy.sparse.csr_matrix
        ``V_new = S @ V``: rows ``0..n-1`` are the even vertices, row ``n + e`` the odd
        vertex of edge ``e`` (in ``Topology.edges`` order). Every row sums to 1.
    F_new : (4 m, 3) int array
    """
    topo = F if isinstance(F, Topology) else Topology(F, n_vertices)
    n, n_e = topo.n_vertices, topo.n_edges
    valence = topo.valence
    bv = topo.is_boundary_vertex
    if np.any((valence[~bv] < 3)):
        raise MeshError("Loop subdivision needs interior vertices of valence >= 3")
    rows, cols, vals = [], [], []
    # even vertices
    ptr, ring = topo.vertex_ring_ptr, topo.vertex_rings
    owner = np.repeat(np.arange(n), np.diff(ptr))
    beta = np.zeros(n)
    inner = ~bv
    beta[inner] = loop_beta(valence[inner])
    inner_nb = inner[owner]
    rows += [owner[inner_nb]]
    cols += [ring[inner_nb]]
    vals += [beta[owner[inner_nb]]]
    diag = np.where(inner, 1 - valence * beta, 0.75)
    rows += [np.arange(n)]
    cols += [np.arange(n)]
    vals += [diag]
    # boundary even vertices: 1/8 to each boundary neighbour
    be = topo.edges[topo.is_boundary_edge]
    rows += [be[:, 0], be[:, 1]]
    cols += [be[:, 1], be[:, 0]]
    vals += [np.full(len(be), 0.125), np.full(len(be), 0.125)]
    # odd vertices
    flaps = topo.edge_flaps
    e = np.arange(n_e)
    interior = ~topo.is_boundary_edge
    ei = e[interior]
    for c, w in ((0, 0.375), (1, 0.375), (2, 0.125), (3, 0.125)):
        rows.append(n + ei)
        cols.append(flaps[ei, c])
        vals.append(np.full(ei.size, w))
    eb = e[~interior]
    for c in (0, 1):
        rows.append(n + eb)
        cols.append(flaps[eb, c])
        vals.append(np.full(eb.size, 0.5))
    S = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n + n_e, n))
    Fo = topo.F
    mid = n + topo.face_edges  # midpoint opposite each corner
    i, j, k = Fo[:, 0], Fo[:, 1], Fo[:, 2]
    mi, mj, mk = mid[:, 0], mid[:, 1], mid[:, 2]
    F_new = np.concatenate([np.stack([i, mk, mj], 1), np.stack([mk, j, mi], 1),
                            np.stack([mj, mi, k], 1), np.stack([mi, mj, mk], 1)])
    return S, F_new.astype(np.int64)


def loop_subdivide(V, F, iterations: int = 1):
    """Apply ``iterations`` steps of Loop subdivision.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
        An oriented manifold mesh (with or without boundary).
    iterations : int
        Number of steps, >= 0. Each multiplies the number of faces by 4.

    Returns
    -------
    V_new : (n', 3) float array
        The first ``n`` rows are the moved old vertices, then one vertex per edge.
    F_new : (4**iterations m, 3) int array

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.icosahedron()
    >>> V2, F2 = ddg.loop_subdivide(V, F, iterations=2)
    >>> len(V2), len(F2)
    (162, 320)
    """
    if not isinstance(iterations, (int, np.integer)) or iterations < 0:
        raise ValueError(f"iterations must be an integer >= 0, got {iterations!r}")
    V, topo = _topology(V, F)
    Fc = topo.F
    for it in range(int(iterations)):
        S, Fc = loop_subdivision_matrix(topo)
        V = S @ V
        if it + 1 < iterations:
            topo = Topology(Fc, len(V))
    return V, np.array(Fc)


def loop_limit_positions(V, F):
    r"""Positions on the Loop limit surface of the vertices of a control mesh.

    Interior vertices go to :math:`(1 - k\chi_k)\,x + \chi_k\sum_j x_j` with
    :math:`\chi_k = 1/(\frac{3}{8\beta_k} + k)`; boundary vertices follow the cubic B-spline
    curve rule :math:`\frac23 x + \frac16(x_a + x_b)`.

    Returns
    -------
    P : (n, 3) float array
        The limit point of each vertex; every further subdivision step keeps it fixed.
    """
    V, topo = _topology(V, F)
    n = topo.n_vertices
    valence = topo.valence
    bv = topo.is_boundary_vertex
    ptr, ring = topo.vertex_ring_ptr, topo.vertex_rings
    owner = np.repeat(np.arange(n), np.diff(ptr))
    chi = np.zeros(n)
    inner = ~bv
    chi[inner] = 1.0 / (3.0 / (8.0 * loop_beta(valence[inner])) + valence[inner])
    P = (1 - valence * chi)[:, None] * V
    nb = np.zeros((n, 3))
    for d in range(3):
        nb[:, d] = np.bincount(owner, weights=V[ring, d], minlength=n)
    P += chi[:, None] * nb
    if bv.any():
        be = topo.edges[topo.is_boundary_edge]
        bsum = np.zeros((n, 3))
        np.add.at(bsum, be[:, 0], V[be[:, 1]])
        np.add.at(bsum, be[:, 1], V[be[:, 0]])
        P[bv] = (2.0 / 3.0) * V[bv] + bsum[bv] / 6.0
    return P
