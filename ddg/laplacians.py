r"""Laplace–Beltrami operators and what is solved with them (chapter "The Laplace–Beltrami
operator"): edge weights, stiffness and mass matrices, Poisson problems, diffusion and
smoothing, mean curvature flow.

Conventions (chapter "Notation and conventions")
------------------------------------------------
* ``cotan_laplacian`` returns the *stiffness matrix* :math:`L_w` with
  :math:`(L_w)_{ij} = \tfrac12(\cot\alpha_{ij} + \cot\beta_{ij})` for an edge ``(i, j)`` and
  :math:`(L_w)_{ii} = -\sum_{j\ne i}(L_w)_{ij}`: symmetric, negative semi-definite, the same
  convention as ``igl.cotmatrix``. It is an *integrated* operator:
  :math:`(L_w f)_i = \int_{A_i}\Delta f\,dA` for any cell :math:`A_i` that meets the edges of
  the one-ring at their midpoints. Lecture 004 writes the stiffness matrix with the opposite
  sign, :math:`L_{ij} = -\tfrac12(\cot\alpha_{ij} + \cot\beta_{ij})` (positive semi-definite).
* The pointwise Laplace–Beltrami operator is :math:`L = M^{-1}L_w` with a lumped mass
  matrix :math:`M` (``laplace_beltrami``); on a smooth surface :math:`\Delta x = -2H n`.
* ``gradient_operator`` has igl's layout: row ``d * m + f`` holds component ``d`` of the
  gradient on face ``f``, so ``(G @ u).reshape(3, m).T`` is the ``(m, 3)`` field.
* Solvers reuse one factorization for many right-hand sides (``ImplicitDiffusion``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import _kernels
from .errors import MeshError
from .geometry import _face_quantities, _scaled_areas, _zero_area_error, vertex_areas
from .mesh import Topology, _group_halfedges, _listing, _scaled_vertices, _unscale, as_faces, as_mesh, as_scaled_mesh, check_connectivity

__all__ = [
    "averaging_operator",
    "cotan_laplacian",
    "cotan_laplacian_intrinsic",
    "cotan_weights",
    "crouzeix_raviart_laplacian",
    "distance_weights",
    "implicit_curvature_flow",
    "ImplicitDiffusion",
    "laplace_beltrami",
    "laplacian_from_weights",
    "mass_matrix",
    "mean_value_weights",
    "smooth",
    "solve_poisson",
    "uniform_laplacian",
]


# --------------------------------------------------------------------------------------
# the sparsity pattern of an edge-based symmetric operator, cached per topology
# --------------------------------------------------------------------------------------

class _Pattern:
    """CSR pattern of ``sum_e w_e (e_i e_j^T + e_j e_i^T) + diagonal`` and its scatter maps.

    ``slot_up[e]`` / ``slot_lo[e]`` are the positions of entries ``(i, j)`` / ``(j, i)`` of
    edge ``e = (i, j)``, ``i < j``, in the CSR data array; ``slot_diag[v]`` of ``(v, v)``.
    Column indices are sorted within every row.
    """

    __slots__ = ("n", "lo", "hi", "indptr", "indices", "slot_up", "slot_lo", "slot_diag")

    def __init__(self, edges: np.ndarray, n: int):
        lo = np.ascontiguousarray(edges[:, 0])
        hi = np.ascontiguousarray(edges[:, 1])
        n_e = lo.size
        cnt_up = np.bincount(lo, minlength=n)
        cnt_lo = np.bincount(hi, minlength=n)
        indptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(cnt_up + cnt_lo + 1, out=indptr[1:])
        # upper entries: edges are sorted by (lo, hi), so ranks within a row are consecutive
        start_up = np.zeros(n, dtype=np.int64)
        np.cumsum(cnt_up[:-1], out=start_up[1:])
        slot_up = indptr[lo] + cnt_lo[lo] + 1 + (np.arange(n_e) - start_up[lo])
        # lower entries: edges sorted by (hi, lo)
        bits = max(int(n_e - 1).bit_length(), 1)
        if (n * n) << bits < 2**63:
            key = hi * n + lo
            key <<= bits
            key |= np.arange(n_e)
            key.sort()
            order = key & ((1 << bits) - 1)
        else:  # pragma: no cover - very large meshes
            order = np.lexsort((lo, hi))
        start_lo = np.zeros(n, dtype=np.int64)
        np.cumsum(cnt_lo[:-1], out=start_lo[1:])
        hs = hi[order]
        slot_lo = np.empty(n_e, dtype=np.int64)
        slot_lo[order] = indptr[hs] + (np.arange(n_e) - start_lo[hs])
        slot_diag = indptr[:-1] + cnt_lo
        indices = np.empty(indptr[-1], dtype=np.int32 if n < 2**31 else np.int64)
        indices[slot_up] = hi
        indices[slot_lo] = lo
        indices[slot_diag] = np.arange(n)
        self.n, self.lo, self.hi = n, lo, hi
        self.indptr = indptr.astype(indices.dtype)
        self.indices, self.slot_up, self.slot_lo, self.slot_diag = indices, slot_up, slot_lo, slot_diag

    def assemble(self, w: np.ndarray, diag: np.ndarray | None = None) -> sp.csr_matrix:
        """Symmetric matrix with off-diagonal ``w`` and diagonal ``diag`` (default ``-row sums``)."""
        n = self.n
        data = np.empty(self.indices.size)
        data[self.slot_up] = w
        data[self.slot_lo] = w
        if diag is None:
            diag = -(np.bincount(self.lo, weights=w, minlength=n) + np.bincount(self.hi, weights=w, minlength=n))
        data[self.slot_diag] = diag
        A = sp.csr_matrix((data, self.indices, self.indptr), shape=(n, n), copy=False)
        A.has_sorted_indices = True
        return A


def _pattern(topo: Topology) -> _Pattern:
    return topo._cached("laplacian_pattern", lambda: _Pattern(topo.edges, topo.n_vertices))


def _edges_of(V, F):
    """``(V / 2**e, F, edges, halfedge->edge, pattern, topo, e)`` for a face array or a
    Topology (``V`` rescaled as by :func:`ddg.mesh.as_scaled_mesh`)."""
    if isinstance(F, Topology):
        topo = F
        V, e = _scaled_vertices(V, topo.n_vertices)
        return V, topo.F, topo.edges, topo.halfedge_edge, _pattern(topo), topo, e
    V, e = _scaled_vertices(V)
    F = check_connectivity(F, V.shape[0])
    n = V.shape[0]
    origin, tip, order, he_edge, starts, counts = _group_halfedges(F, n)
    first = order[starts]
    edges = np.empty((starts.size, 2), dtype=np.int64)
    np.minimum(origin[first], tip[first], out=edges[:, 0])
    np.maximum(origin[first], tip[first], out=edges[:, 1])
    return V, F, edges, he_edge, _Pattern(edges, n), None, e


# --------------------------------------------------------------------------------------
# cotan weights and Laplacians
# --------------------------------------------------------------------------------------

def _cot_from_quantities(q, what: str) -> np.ndarray:
    dbl = q["dbl"]
    if not (dbl > 0).all():
        raise _zero_area_error(dbl, what)
    cot = q["dots"]
    cot /= dbl[:, None]
    return cot


def cotan_weights(V, F) -> np.ndarray:
    r"""Cotan weight :math:`w_{ij} = \tfrac12(\cot\alpha_{ij} + \cot\beta_{ij})` of every edge.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    w : (n_e,) float array
        In the order of ``Topology(F).edges``; a boundary edge has its one cotangent, halved.
        Negative where :math:`\alpha_{ij} + \beta_{ij} > \pi` (the edge is not Delaunay).
    """
    V, F, edges, he_edge, _, _, _ = _edges_of(V, F)
    cot = _cot_from_quantities(_face_quantities(V, F, dots=True), "the cotan weight")
    return 0.5 * np.bincount(he_edge, weights=cot.reshape(-1), minlength=len(edges))


def cotan_laplacian(V, F) -> sp.csr_matrix:
    r"""The cotan stiffness matrix :math:`L_w`, eq. (lb-cotan).

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
        Pass a :class:`~ddg.Topology` to reuse its cached sparsity pattern when the same
        connectivity is assembled again (smoothing, flows, shells).

    Returns
    -------
    L_w : (n, n) scipy.sparse.csr_matrix
        :math:`(L_w)_{ij} = \tfrac12(\cot\alpha_{ij} + \cot\beta_{ij})` on edges,
        :math:`(L_w)_{ii} = -\sum_{j}(L_w)_{ij}`: symmetric, negative semi-definite,
        ``L_w @ ones == 0``; integrated (units of :math:`f`, not :math:`f`/length²). Same
        convention and values as ``igl.cotmatrix``. Boundary edges carry their one cotangent.

    Raises
    ------
    MeshError
        On zero-area faces (named), whose cotangents are infinite, and, as for every
        vertex quantity, if ``F`` is not an oriented manifold mesh using every vertex
        (the validation policy of :mod:`ddg.mesh`; the same error on both paths).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.grid(3, 3, "jittered", seed=0)
    >>> L = ddg.cotan_laplacian(V, F)
    >>> bool(np.allclose(L @ np.ones(len(V)), 0))
    True
    """
    if isinstance(F, Topology):  # the cached pattern: one scatter per assembly
        V, F, edges, he_edge, pat, _, _ = _edges_of(V, F)
        cot = _cot_from_quantities(_face_quantities(V, F, dots=True), "the cotan Laplacian")
        w = 0.5 * np.bincount(he_edge, weights=cot.reshape(-1), minlength=len(edges))
        return pat.assemble(w)
    V, F, _, _ = as_scaled_mesh(V, F, connectivity=True)
    n = V.shape[0]
    cot = _cot_from_quantities(_face_quantities(V, F, dots=True), "the cotan Laplacian")
    if 6 * F.shape[0] + n >= 2**31:  # pragma: no cover - int32 indices would overflow
        return cotan_laplacian(V, Topology(F, n))
    indptr, indices, data = _kernels.cotan_csr(F, cot, n)
    L = sp.csr_matrix((data, indices, indptr), shape=(n, n), copy=False)
    L.has_sorted_indices = True
    return L


def _kahan_double_area(l):
    """``2 A`` from the three edge lengths by Kahan's stable Heron formula, shape (m,)."""
    s = -np.sort(-l, axis=1)  # a >= b >= c
    a, b, c = s[:, 0], s[:, 1], s[:, 2]
    prod = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c))
    return 0.5 * np.sqrt(np.maximum(prod, 0.0))


def cotan_laplacian_intrinsic(l, F) -> sp.csr_matrix:
    r"""The cotan stiffness matrix from edge lengths alone (the intrinsic version).

    Parameters
    ----------
    l : (m, 3) array_like
        Length of the edge opposite each corner, as :func:`ddg.face_edge_lengths` returns.
        They must satisfy the strict triangle inequality.
    F : (m, 3) int array_like or Topology

    Returns
    -------
    L_w : (n, n) scipy.sparse.csr_matrix
        Same matrix as :func:`cotan_laplacian` of any embedding with these lengths:
        :math:`\cot\theta_c = (l_{c+1}^2 + l_{c+2}^2 - l_c^2) / (4A)`, with :math:`A` from
        Heron's formula in Kahan's stable form.

    Raises
    ------
    MeshError
        If a face violates the triangle inequality or has zero area (named).
    """
    topo = F if isinstance(F, Topology) else Topology(as_faces(F))
    l = np.asarray(l, dtype=float)
    if l.shape != (topo.n_faces, 3):
        raise ValueError(f"l must have shape ({topo.n_faces}, 3), got {l.shape}")
    if not np.isfinite(l).all() or (l <= 0).any():
        raise MeshError("edge lengths must be positive and finite")
    l = np.ldexp(l, -int(np.frexp(l.max())[1]))  # exact; the cotangents are scale-invariant
    s = l.sum(axis=1)
    bad = np.flatnonzero((2 * l.max(axis=1) >= s))
    if bad.size:
        raise MeshError(f"edge lengths violate the strict triangle inequality in faces {_listing(bad)}")
    dbl = _kahan_double_area(l)
    if not (dbl > 0).all():
        raise _zero_area_error(dbl, "the intrinsic cotan Laplacian")
    l2 = l * l
    cot = (l2[:, [1, 2, 0]] + l2[:, [2, 0, 1]] - l2) / (2.0 * dbl[:, None])
    w = 0.5 * np.bincount(topo.halfedge_edge, weights=cot.reshape(-1), minlength=topo.n_edges)
    return _pattern(topo).assemble(w)


def laplacian_from_weights(F, w, n_vertices: int | None = None) -> sp.csr_matrix:
    r"""Stiffness matrix of arbitrary symmetric edge weights (lecture 002's general formula).

    Parameters
    ----------
    F : (m, 3) int array_like or Topology
    w : (n_e,) array_like
        Weight :math:`w_{ij}` of every edge in ``Topology.edges`` order.

    Returns
    -------
    L_w : (n, n) csr_matrix
        :math:`(L_w)_{ij} = w_{ij}`, :math:`(L_w)_{ii} = -\sum_j w_{ij}`. The general
        pointwise operator :math:`\Delta f(v_i) = \frac1{w_i}\sum_j w_{ij}(f_j - f_i)` is
        ``M^{-1} L_w`` with ``M = diag(w_i)``.
    """
    topo = F if isinstance(F, Topology) else Topology(as_faces(F), n_vertices)
    w = np.asarray(w, dtype=float)
    if w.shape != (topo.n_edges,):
        raise ValueError(f"w must have shape ({topo.n_edges},), got {w.shape}")
    if not np.isfinite(w).all():
        raise ValueError("edge weights must be finite")
    return _pattern(topo).assemble(w)


def uniform_laplacian(F, normalized: bool = True, n_vertices: int | None = None) -> sp.csr_matrix:
    r"""The uniform (umbrella) Laplacian, which sees only the connectivity.

    Parameters
    ----------
    F : (m, 3) int array_like or Topology
    normalized : bool
        True (default): lecture 003's
        :math:`\Delta_{\mathrm{uni}} f_i = \frac{1}{|N_1(v_i)|}\sum_{j\in N_1(v_i)}(f_j - f_i)`,
        i.e. :math:`D^{-1}A - I` (rows sum to zero, not symmetric). False: the graph
        Laplacian :math:`A - D` (symmetric, negative semi-definite), with unit edge weights.

    Returns
    -------
    L : (n, n) csr_matrix
    """
    topo = F if isinstance(F, Topology) else Topology(as_faces(F), n_vertices)
    pat = _pattern(topo)
    L = pat.assemble(np.ones(topo.n_edges))
    if normalized:
        L = sp.diags(1.0 / topo.valence) @ L
    return L.tocsr()


def distance_weights(V, F) -> np.ndarray:
    r"""Distance weights :math:`w_{ij} = 1/\lVert x_j - x_i\rVert^2` (lecture 000), per edge."""
    V, F, topo, e = as_scaled_mesh(V, F, need_topology=True)
    d = V[topo.edges[:, 1]] - V[topo.edges[:, 0]]
    l2 = np.einsum("ei,ei->e", d, d)
    if not (l2 > 0).all():
        raise MeshError(f"zero-length edges {_listing(topo.edges[l2 == 0])}")
    return _unscale(1.0 / l2, -2, e, "the distance weights")


def mean_value_weights(V, F) -> sp.csr_matrix:
    r"""Floater's mean-value weights (lecture 000) as a sparse, *non-symmetric* matrix.

    :math:`W_{ij} = \dfrac{\tan(\theta^1_{ij}/2) + \tan(\theta^2_{ij}/2)}{\lVert x_i - x_j\rVert}`
    where :math:`\theta^{1,2}_{ij}` are the angles *at* :math:`v_i` of the two triangles
    adjacent to edge :math:`(i, j)` (one on a boundary edge). Always positive.

    Returns
    -------
    W : (n, n) csr_matrix
        Zero diagonal. Normalize with :func:`averaging_operator`.
    """
    V, F, topo, e = as_scaled_mesh(V, F, need_topology=True)
    q = _face_quantities(V, F, dots=True, sqlen=True)
    theta = np.arctan2(q["dbl"][:, None], q["dots"])
    if not (q["dbl"] > 0).all():
        raise _zero_area_error(q["dbl"], "the mean-value weight")
    t = np.tan(0.5 * theta)
    # corner c of face f contributes tan(theta_c / 2) to the two edges leaving it
    rows, cols, vals = [], [], []
    for c in range(3):
        i = F[:, c]
        for d in (1, 2):
            j = F[:, (c + d) % 3]
            rows.append(i)
            cols.append(j)
            vals.append(t[:, c])
    rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    length = np.linalg.norm(V[rows] - V[cols], axis=1)
    n = len(V)
    return _unscale(sp.csr_matrix((vals / length, (rows, cols)), shape=(n, n)), -1, e,
                    "the mean-value weights")


def averaging_operator(W) -> sp.csr_matrix:
    r"""Normalized local averaging :math:`\tilde W = D^{-1}W`, :math:`d_i = \sum_j w_{ij}`
    (lecture 000, Definition 9): every row sums to one.

    Parameters
    ----------
    W : (n, n) sparse matrix of non-negative weights with zero diagonal
        E.g. ``abs`` of a stiffness matrix's off-diagonal, :func:`mean_value_weights`, or
        the adjacency matrix ``Topology.vertex_adjacency``.

    Raises
    ------
    ValueError
        If a row has no positive weight or a weight is negative (the lecture requires
        :math:`\tilde W \geq 0`).
    """
    W = sp.csr_matrix(W, dtype=float)
    if W.shape[0] != W.shape[1]:
        raise ValueError(f"W must be square, got {W.shape}")
    if W.nnz and W.data.min() < 0:
        raise ValueError("averaging needs non-negative weights (cotan weights can be negative)")
    d = np.asarray(W.sum(axis=1)).ravel()
    if not (d > 0).all():
        raise ValueError(f"rows with no positive weight: {_listing(np.flatnonzero(d <= 0))}")
    return (sp.diags(1.0 / d) @ W).tocsr()


def smooth(Wt, f, iterations: int = 1):
    r"""Iterated averaging :math:`\tilde W^k f` (lecture 000): ``iterations`` applications."""
    if not isinstance(iterations, (int, np.integer)) or iterations < 0:
        raise ValueError(f"iterations must be an integer >= 0, got {iterations!r}")
    f = np.asarray(f, dtype=float)
    for _ in range(int(iterations)):
        f = Wt @ f
    return f


def crouzeix_raviart_laplacian(V, F):
    r"""Stiffness and (diagonal) mass matrices of the Crouzeix–Raviart element (lecture 004).

    The non-conforming element has one basis function :math:`\varphi_E` per edge, affine on
    each face, with :math:`\varphi_E(m_{E'}) = \delta_{EE'}` at edge midpoints. On a face,
    :math:`\varphi_{E_c} = 1 - 2B_c` for the edge opposite corner ``c``, so
    :math:`\int_T \nabla\varphi_{E_a}\cdot\nabla\varphi_{E_b} = -2\cot\theta_c` for ``a != b``
    (the angle between the two edges) — lecture 004's Lemma: :math:`\int\Delta_h u\,\varphi_E
    = 2\sum_{j=1}^{4}\cot\angle(E_j, E)\,(u_{E_j} - u_E)`.

    Returns
    -------
    L_cr : (n_e, n_e) csr_matrix
        Same sign convention as :func:`cotan_laplacian` (negative semi-definite, rows sum
        to zero); indexed like ``Topology.edges``.
    M_cr : (n_e, n_e) csr_matrix, diagonal
        :math:`\int\varphi_E\varphi_{E'} = \delta_{EE'}\,(A_T + A_{T'})/3`: the CR basis is
        orthogonal on every triangle, so this mass matrix is exact, not lumped.
    """
    V, F, topo, e = as_scaled_mesh(V, F, need_topology=True)
    q = _face_quantities(V, F, dots=True)
    cot = _cot_from_quantities(q, "the Crouzeix-Raviart Laplacian")
    E = topo.face_edges  # E[f, c]: edge opposite corner c
    rows, cols, vals = [], [], []
    for c in range(3):
        a, b = E[:, (c + 1) % 3], E[:, (c + 2) % 3]  # the two edges meeting at corner c
        rows += [a, b]
        cols += [b, a]
        vals += [2 * cot[:, c], 2 * cot[:, c]]
    rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    ne = topo.n_edges
    L = sp.csr_matrix((vals, (rows, cols)), shape=(ne, ne))
    L = (L - sp.diags(np.asarray(L.sum(axis=1)).ravel())).tocsr()
    A = 0.5 * q["dbl"]
    m = np.bincount(E.reshape(-1), weights=np.repeat(A / 3.0, 3), minlength=ne)
    return L, _unscale(sp.diags(m).tocsr(), 2, e, "the Crouzeix-Raviart mass")


# --------------------------------------------------------------------------------------
# mass matrices and the pointwise operator
# --------------------------------------------------------------------------------------

_MASS_KINDS = ("barycentric", "voronoi", "mixed", "full")


def mass_matrix(V, F, kind: str = "mixed"):
    r"""Mass matrix of piecewise-linear functions.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    kind : {"barycentric", "voronoi", "mixed", "full"}
        ``"barycentric"``, ``"voronoi"``, ``"mixed"``: lumped, ``diag(vertex_areas(kind))``
        (``igl.massmatrix``'s ``MASSMATRIX_TYPE_VORONOI`` is ``"mixed"``; ``"voronoi"`` is the
        pure circumcentric area, which can be negative on obtuse meshes). ``"full"``: the
        consistent P1 matrix :math:`M_{ij} = \int\varphi_i\varphi_j`, i.e. per triangle
        :math:`A_T/6` on the diagonal and :math:`A_T/12` off it; its row sums are the
        barycentric areas.

    Returns
    -------
    M : (n, n) scipy.sparse.csr_matrix (diagonal for the lumped kinds)
        Integrated (length²): ``ones @ M @ ones`` is the surface area.
    """
    if kind not in _MASS_KINDS:
        raise ValueError(f"kind must be one of {_MASS_KINDS}, got {kind!r}")
    if kind != "full":
        return sp.diags(vertex_areas(V, F, kind)).tocsr()
    V, F, edges, he_edge, pat, _, e = _edges_of(V, F)
    A = _scaled_areas(V, F, 0.5)
    w = np.bincount(he_edge, weights=np.repeat(A / 12.0, 3), minlength=len(edges))
    d = np.bincount(F.reshape(-1), weights=np.repeat(A / 6.0, 3), minlength=len(V))
    return _unscale(pat.assemble(w, d), 2, e, "the full mass matrix")


def _lumped(V, F, mass, n: int):
    """The vertex areas of a lumped mass given by name, as a diagonal matrix or as its
    diagonal ``(n,)``; any other matrix is refused (its diagonal is not a mass)."""
    if isinstance(mass, str):
        if mass == "full":
            raise ValueError("the pointwise operator needs a lumped (diagonal) mass matrix")
        return vertex_areas(V, F, mass)
    if sp.issparse(mass) or (isinstance(mass, np.ndarray) and mass.ndim == 2):
        if mass.shape != (n, n):
            raise ValueError(f"mass must be a ({n}, {n}) diagonal matrix, got shape {mass.shape}")
        off = sp.csr_matrix(mass) - sp.diags(mass.diagonal())
        if off.count_nonzero():
            raise ValueError("mass must be lumped (diagonal); a full mass matrix has no pointwise "
                             "inverse here: pass mass='barycentric', 'voronoi' or 'mixed'")
        return np.asarray(mass.diagonal(), dtype=float)
    m = np.asarray(mass, dtype=float)
    if m.shape != (n,):
        raise ValueError(f"mass must be a name, an ({n},) array of vertex areas or a diagonal "
                         f"matrix, got shape {m.shape}")
    return m


def _count(name: str, value) -> int:
    """``value`` as a non-negative integer count (``bool``, floats and strings refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value}")
    return int(value)


def laplace_beltrami(V, F, f, mass: str = "mixed"):
    r"""Pointwise Laplace–Beltrami :math:`M^{-1}L_w f` of vertex values ``f``.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    f : (n,) or (n, k) array_like
    mass : {"mixed", "barycentric", "voronoi"}
        The lumped mass (vertex areas) that turns the integrated operator into a pointwise
        one: :math:`(\Delta f)_i = \frac{1}{2A_i}\sum_j(\cot\alpha_{ij}+\cot\beta_{ij})(f_j - f_i)`.

    Returns
    -------
    Lf : array shaped like ``f``
        Pointwise (units of ``f`` / length²). For ``f = V`` it approximates
        :math:`\Delta x = -2Hn`.

    Raises
    ------
    MeshError
        If a vertex area is not positive (the pointwise value would be infinite or NaN).
    """
    f = np.asarray(f, dtype=float)
    L = cotan_laplacian(V, F)
    if f.ndim not in (1, 2) or f.shape[0] != L.shape[0]:
        raise ValueError(f"f must have shape ({L.shape[0]},) or ({L.shape[0]}, k), got {f.shape}")
    if isinstance(mass, str):  # computed from rescaled positions: exact at any scale
        Vs, _, _, e = as_scaled_mesh(V, F)
        m = _lumped(Vs, F, mass, L.shape[0])
    else:
        m, e = _lumped(V, F, mass, L.shape[0]), 0
    if not (m > 0).all():
        raise MeshError(f"non-positive {mass if isinstance(mass, str) else 'lumped'} vertex areas "
                        f"at vertices {_listing(np.flatnonzero(~(m > 0)))}")
    Lf = L @ f
    return _unscale(Lf / (m[:, None] if Lf.ndim == 2 else m), -2, e, "the Laplace-Beltrami values")


# --------------------------------------------------------------------------------------
# solvers: Poisson problems, diffusion, curvature flow
# --------------------------------------------------------------------------------------

class _Factor:
    """A reusable solver for a fixed sparse symmetric positive definite matrix."""

    def __init__(self, A: sp.spmatrix, solver: str = "splu", rtol: float = 1e-10):
        self.solver = solver
        self.A = A.tocsr()  # row-major: the faster matrix-vector product for CG
        self.rtol = rtol
        if solver == "splu":
            self._lu = spla.splu(A.tocsc(), permc_spec="COLAMD")
        elif solver == "cg":
            self._lu = None
        else:
            raise ValueError(f"solver must be 'splu' or 'cg', got {solver!r}")
        self.iterations: list[int] = []

    def solve(self, b: np.ndarray, x0=None) -> np.ndarray:
        b = np.asarray(b, dtype=float)
        if self.solver == "splu":
            x = self._lu.solve(b)
        else:
            cols = b.reshape(len(b), -1)
            guess = None if x0 is None else np.asarray(x0, float).reshape(len(b), -1)
            out = np.empty_like(cols)
            for c in range(cols.shape[1]):
                count = [0]

                def cb(_):
                    count[0] += 1
                out[:, c], info = spla.cg(self.A, cols[:, c], x0=None if guess is None else guess[:, c],
                                          rtol=self.rtol, atol=0.0, maxiter=10 * len(b), callback=cb)
                if info != 0:
                    raise RuntimeError(f"conjugate gradients did not converge ({info})")
                self.iterations.append(count[0])
            x = out.reshape(b.shape)
        if not np.isfinite(x).all():
            raise np.linalg.LinAlgError("the linear solve produced non-finite values")
        return x


def solve_poisson(V, F, b, *, dirichlet=None, mass: str = "mixed", solver: str = "splu",
                  project: bool = False):
    r"""Solve the Poisson problem :math:`L_w u = M b` (lecture 002: solve the symmetric system).

    Parameters
    ----------
    V : (n, 3), F : (m, 3) or Topology
    b : (n,) or (n, k) array_like
        Pointwise right-hand side (the desired :math:`\Delta u`).
    dirichlet : (idx, values), optional
        Vertex indices and the values prescribed there. Required unless the mesh is closed.
    mass : {"mixed", "barycentric", "voronoi", "full"}
    solver : {"splu", "cg"}
    project : bool
        Closed meshes only. False (default): a right-hand side that does not integrate to
        zero is an error. True: remove its constant part first, i.e. solve with
        :math:`b - \bar b` where :math:`\bar b = \mathbf 1^\top M b / \mathbf 1^\top M\mathbf 1` —
        for data that is compatible only up to rounding (e.g. the divergence of a
        divergence-free field), an explicit choice.

    Returns
    -------
    u : array shaped like ``b``
        Without Dirichlet data (closed meshes) the solution with zero mean
        :math:`\int u\,dA = 0`.

    Raises
    ------
    ValueError
        If ``dirichlet`` is missing on an open mesh, the system is singular (no Dirichlet
        data on a connected component), or, on a closed mesh, the right-hand side does not
        integrate to zero (:math:`\mathbf 1^\top M b \ne 0`: no solution exists).
    """
    V, F, topo = as_mesh(V, F, need_topology=True)
    b = np.asarray(b, dtype=float)
    n = len(V)
    if b.ndim not in (1, 2) or b.shape[0] != n:
        raise ValueError(f"b must have shape ({n},) or ({n}, k) (one value per vertex), got {b.shape}")
    if not np.isfinite(b).all():
        raise ValueError("b must be finite")
    L = cotan_laplacian(V, topo)
    M = mass_matrix(V, topo, mass)
    rhs = M @ b
    if dirichlet is None:
        if topo.n_boundary_components:
            raise ValueError("the mesh has a boundary: give Dirichlet values (dirichlet=(idx, values))")
        if topo.n_components != 1:
            raise ValueError("singular Poisson system: several components and no Dirichlet data")
        total = rhs.sum(axis=0)
        area_w = np.asarray(M.sum(axis=1)).ravel()
        if project:
            rhs = rhs - np.multiply.outer(area_w, total / area_w.sum()).reshape(rhs.shape)
        else:
            scale = np.abs(rhs).sum(axis=0) + 1e-300
            if np.any(np.abs(total) > 1e-10 * scale):
                raise ValueError("singular Poisson system: on a closed surface the right-hand side must "
                                 f"integrate to zero, but sum(M b) = {total} (project=True removes "
                                 "its constant part)")
        # fix the constant by pinning vertex 0, then shift to zero mean
        keep = np.arange(1, n)
        fac = _Factor(-L[keep][:, keep], solver)
        u = np.zeros_like(b)
        u[keep] = fac.solve(-rhs[keep])
        area = np.asarray(M.sum(axis=1)).ravel()  # integral of every hat function
        mean = (area @ u) / area.sum()
        return u - mean
    try:
        idx, vals = dirichlet
    except (TypeError, ValueError):
        raise ValueError("dirichlet must be a pair (indices, values)") from None
    idx = np.asarray(idx)
    if idx.size and not np.issubdtype(idx.dtype, np.integer):
        raise ValueError(f"dirichlet indices must be integers, got dtype {idx.dtype}")
    idx = idx.astype(np.int64).reshape(-1)
    if idx.size == 0:
        raise ValueError("dirichlet has no vertices")
    if idx.min() < 0 or idx.max() >= n or len(np.unique(idx)) != idx.size:
        raise ValueError(f"dirichlet indices must be distinct vertex indices in [0, {n})")
    vals = np.asarray(vals, dtype=float)
    want = (idx.size,) + b.shape[1:]
    if vals.shape not in ((), want):
        raise ValueError(f"dirichlet values must be a number or have shape {want} (one per "
                         f"index), got shape {vals.shape}")
    if not np.isfinite(vals).all():
        raise ValueError("dirichlet values must be finite")
    vals = np.broadcast_to(vals, want)
    comp_fixed = np.unique(topo.components[idx])
    if comp_fixed.size != topo.n_components:
        raise ValueError("singular Poisson system: a connected component has no Dirichlet vertex")
    free = np.setdiff1d(np.arange(n), idx)
    u = np.empty_like(b)
    u[idx] = vals
    if free.size:
        A = -L[free][:, free]
        r = -(rhs[free] - L[free][:, idx] @ vals)
        u[free] = _Factor(A, solver).solve(r)
    return u


class ImplicitDiffusion:
    r"""Backward-Euler diffusion :math:`(M - tL_w)u_{k+1} = M u_k` with one factorization.

    The operator is assembled and factorized once; every :meth:`step` is one solve, which
    is what heat flow and fixed-operator smoothing do many times.

    Parameters
    ----------
    V, F : mesh (F may be a Topology)
    t : float
        Time step, > 0 (units length²).
    mass : {"barycentric", "mixed", "voronoi", "full"}
    solver : {"splu", "cg"}
        ``"splu"`` (SuperLU, COLAMD ordering) factorizes once; ``"cg"`` iterates on each
        step and warm-starts from the previous state.
    """

    def __init__(self, V, F, t: float, *, mass: str = "barycentric", solver: str = "splu"):
        t = float(t)
        if not (t > 0 and np.isfinite(t)):
            raise ValueError(f"time step must be positive and finite, got {t}")
        V, F, topo = as_mesh(V, F, need_topology=True)
        self.t = t
        self.L = cotan_laplacian(V, topo)
        self.M = mass_matrix(V, topo, mass).tocsr()
        self._factor = _Factor(self.M - t * self.L, solver)

    @property
    def iterations(self) -> list[int]:
        """CG iterations of every solve so far (empty for ``"splu"``)."""
        return self._factor.iterations

    def step(self, u, steps: int = 1):
        """Advance ``steps`` time steps from ``u`` (shape (n,) or (n, k))."""
        steps = _count("steps", steps)
        u = np.asarray(u, dtype=float)
        if u.ndim not in (1, 2) or u.shape[0] != self.M.shape[0]:
            raise ValueError(f"u must have shape ({self.M.shape[0]},) or ({self.M.shape[0]}, k), got {u.shape}")
        for _ in range(steps):
            u = self._factor.solve(self.M @ u, x0=u)
        return u


def implicit_curvature_flow(V, F, t: float, steps: int = 1, *, mass: str = "barycentric",
                            solver: str = "splu"):
    r"""Implicit mean-curvature flow (Desbrun et al. 1999): for every step solve
    :math:`(M_k - tL_{w,k})\,x_{k+1} = M_k x_k` with the operators of the current surface.

    The connectivity is analysed once (one :class:`~ddg.Topology`, its sparsity pattern
    reused); the matrices are re-assembled from the moving positions every step.

    Returns
    -------
    X : (n, 3) float array, the positions after ``steps`` steps.
    """
    steps = _count("steps", steps)
    V, F, topo, e = as_scaled_mesh(V, F, need_topology=True)
    t = float(t)
    if not (t > 0 and np.isfinite(t)):
        raise ValueError(f"time step must be positive and finite, got {t}")
    t_s = float(np.ldexp(t, -2 * e))  # the flow of V / 2**e for the time t / 4**e: exact
    if e and not (t_s > 0 and np.isfinite(t_s)):
        raise ValueError(f"time step {t} is not representable at the mesh's scale (2**{e})")
    X = V.copy()
    for _ in range(steps):
        L = cotan_laplacian(X, topo)
        M = mass_matrix(X, topo, mass).tocsr()
        X = _Factor(M - t_s * L, solver).solve(M @ X)
    return _unscale(X, 1, e, "the flowed positions")
