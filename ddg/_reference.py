r"""Plain NumPy twins of the compiled kernels (private: to read and to test against).

:mod:`ddg._kernels` and :mod:`ddg._bvh` compute the per-face geometry, the vertex normals,
the cotan matrix, the connectivity check and the point-to-mesh distances in fused loops
compiled by Numba. A loop over faces with scalar temporaries is fast, but it hides the
formula. This module writes every kernel again as whole-array NumPy, close to the
book's symbols, so that

* a reader can see which formula a kernel computes, next to its derivation in the book
  (the equation labels are given in each docstring);
* the tests (``tests/test_reference_kernels.py``) compare every kernel with its twin on
  generated meshes, degenerate faces included: bit for bit where both do the same
  floating-point operations in the same order, to 1e-13 relative otherwise.

Every twin has its kernel's name. Where a kernel fills the faces ``lo:hi`` of an output
array in place (so that blocks can run on several threads), its twin takes no block
bounds and returns the whole array. Nothing in ``ddg`` calls this module: the twins
allocate many temporaries, scatter on one thread, and the distance twins compare every
point with every face (time and memory :math:`O(k m)`).

Conventions are those of the kernels: positions ``V`` (n, 3) float64, faces ``F`` (m, 3)
int64 with ``F[f] = (i, j, k)`` listed counter-clockwise seen from the side the normal
points to; corner ``c`` of face ``f`` is the vertex ``F[f, c]``; the edge opposite corner
``c`` joins corners ``c + 1`` and ``c + 2`` (mod 3). Lengths are in the units of ``V``.

Examples
--------
>>> import numpy as np, ddg
>>> from ddg import _reference
>>> V, F = ddg.icosphere(1)
>>> dbl, n_T, dots, sqlen = _reference.face_kernel(V, F, unit=True)
>>> bool(np.allclose(dbl / 2, ddg.face_areas(V, F), rtol=1e-15, atol=0))
True
>>> bool(np.allclose(dots / dbl[:, None], ddg.corner_cotangents(V, F), rtol=1e-15, atol=0))
True
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "build",
    "closest_on_triangle",
    "closest_points",
    "connectivity_defect",
    "cotan_csr",
    "equal_faces",
    "face_kernel",
    "finite_max_abs",
    "index_bounds",
    "normalize_rows",
    "scaled_face_areas",
    "topology_arrays",
    "triangle_upper_bounds",
    "vertex_area_sums",
    "vertex_normal_gather",
    "vertex_normal_sums",
    "vertex_normal_terms",
]


# --------------------------------------------------------------------------------------
# reductions used by the input checks (ddg.mesh)
# --------------------------------------------------------------------------------------

def index_bounds(idx):
    """Smallest and largest entry of a non-empty 1-D integer array.

    Parameters
    ----------
    idx : (t,) int array, ``t >= 1``

    Returns
    -------
    lo, hi : int
        ``idx.min()`` and ``idx.max()`` (the kernel finds both in one pass).
    """
    return idx.min(), idx.max()


def finite_max_abs(x):
    r"""Largest absolute value of a 1-D float array, and whether every entry is finite.

    Parameters
    ----------
    x : (t,) float array

    Returns
    -------
    m : float
        :math:`\max_t |x_t|` (0 for an empty array); meaningful only when ``finite``.
    finite : bool
        No NaN and no :math:`\pm\infty` in ``x``.
    """
    finite = bool(np.isfinite(x).all())
    return (float(np.abs(x).max()) if x.size else 0.0), finite


def equal_faces(a, b):
    """Whether two 1-D integer arrays of equal length hold the same numbers.

    Parameters
    ----------
    a, b : (t,) int arrays (any integer types)

    Returns
    -------
    bool
    """
    return bool(np.array_equal(a, b))


# --------------------------------------------------------------------------------------
# per-face geometry (ddg.geometry)
# --------------------------------------------------------------------------------------

def _dot(x, y):
    """Row-wise dot products of two (m, 3) arrays, shape (m,)."""
    return (x * y).sum(axis=1)


def _edges(V, F):
    r"""The edges :math:`a = x_j - x_i`, :math:`b = x_k - x_i` and :math:`e = b - a` of every face.

    ``e`` is :math:`x_k - x_j`, formed as ``b - a`` (as in the kernels, so that the
    rounding is the same). Each has shape (m, 3).
    """
    X = V[F]  # (m, 3 corners, 3 coordinates)
    a = X[:, 1] - X[:, 0]
    b = X[:, 2] - X[:, 0]
    return a, b, b - a


def face_kernel(V, F, unit=False):
    r"""Per-face quantities of every face: twice the area, cross product or normal,
    corner dot products and squared edge lengths.

    Parameters
    ----------
    V : (n, 3) float array
    F : (m, 3) int array
    unit : bool
        Divide the cross products by their lengths (faces of zero area are left as they are).

    Returns
    -------
    dbl : (m,) float array
        :math:`2A_f = \lVert (x_j - x_i)\times(x_k - x_i)\rVert = \sqrt{\det G_f}`,
        eq. (fg-metric-area); units length².
    cross : (m, 3) float array
        :math:`(x_j - x_i)\times(x_k - x_i)` (length²), with ``unit`` the face normal
        :math:`n(T)` of eq. (na-face-normal): right-hand rule, so a face listed
        counter-clockwise seen from outside has its normal pointing outwards.
    dots : (m, 3) float array
        ``dots[f, c]`` = dot product of the two edges leaving corner ``c`` (length²), so that
        :math:`\cot\theta_c = \mathrm{dots}_c / 2A_f` (exercise na-ex-cot) and
        :math:`\theta_c = \operatorname{atan2}(2A_f, \mathrm{dots}_c)`.
    sqlen : (m, 3) float array
        ``sqlen[f, c]`` = squared length of the edge opposite corner ``c`` (length²).

    Notes
    -----
    The indices must lie in ``0 .. n-1``. The kernel also returns the number of faces with
    an index outside that range, which it skips (writing nothing); the twin has no such
    faces to skip.
    """
    a, b, e = _edges(V, F)
    cross = np.cross(a, b)
    dbl = np.sqrt(_dot(cross, cross))
    if unit:
        positive = dbl > 0
        cross[positive] /= dbl[positive, None]
    dots = np.column_stack([_dot(a, b), -_dot(a, e), _dot(b, e)])
    sqlen = np.column_stack([_dot(e, e), _dot(b, b), _dot(a, a)])
    return dbl, cross, dots, sqlen


def scaled_face_areas(V, F, scale):
    r"""``scale`` times twice the area of every face, shape (m,).

    :math:`\mathrm{scale}\cdot 2A_f = \mathrm{scale}\,\lVert (x_j - x_i)\times(x_k - x_i)\rVert`,
    eq. (fg-metric-area); :func:`ddg.face_areas` passes ``scale = 1/2`` (times the power of
    two by which it rescaled ``V``, see :mod:`ddg.geometry`). Indices in ``0 .. n-1``;
    the kernel skips and counts faces with others, as :func:`face_kernel` does.
    """
    return scale * face_kernel(V, F)[0]


# --------------------------------------------------------------------------------------
# vertex normals (ddg.geometry.vertex_normals)
# --------------------------------------------------------------------------------------

def vertex_normal_terms(V, F, mode):
    r"""The face terms :math:`\alpha_T\, n(T)` of the weighted vertex normal, eq. (na-vertex-normal).

    Parameters
    ----------
    V : (n, 3) float array
    F : (m, 3) int array
    mode : {0, 1, 2}
        The weight :math:`\alpha_T` at corner ``c``: 0 uniform (:math:`\alpha_T = 1`),
        1 area (``N`` is then the cross product :math:`2|T|\,n(T)` and ``W = 1``: the factor 2
        cancels when the sum is normalized), 2 angle (:math:`\alpha_T = \theta_c`, radians).

    Returns
    -------
    N : (m, 3) float array
        Unit face normals (mode 1: the cross products); 0 on faces of zero area.
    W : (m, 3) float array
        ``W[f, c]`` = :math:`\alpha_T` at corner ``c``; 0 on faces of zero area.
    bad : int
        The number of faces of zero (or non-finite) area, which contribute nothing.
    """
    dbl, N, dots, _ = face_kernel(V, F, unit=mode != 1)
    W = np.ones((len(F), 3))
    if mode == 2:
        W = np.arctan2(dbl[:, None], dots)  # corner angles theta_c in [0, pi]
    bad = ~(dbl > 0)
    N[bad] = 0.0
    W[bad] = 0.0
    return N, W, int(bad.sum())


def vertex_normal_gather(F, N, W, n, vlo=0, vhi=None):
    r"""Sum the face terms at the corners' vertices: :math:`\sum_{T \ni v} W_{T,v}\, N_T`.

    Parameters
    ----------
    F : (m, 3) int array
    N : (m, 3) float array
    W : (m, 3) float array
        As returned by :func:`vertex_normal_terms`.
    n : int
        Number of vertices.
    vlo, vhi : int
        Only the vertices ``vlo <= v < vhi`` are summed (the kernel's block); the other
        rows of the result are 0.

    Returns
    -------
    out : (n, 3) float array
        The unnormalized vertex normals of eq. (na-vertex-normal). ``np.add.at`` adds the
        terms of each vertex in face order, the order of the kernels.
    """
    vhi = n if vhi is None else vhi
    terms = W[:, :, None] * N[:, None, :]  # (m, 3 corners, 3 coordinates)
    out = np.zeros((n, 3))
    np.add.at(out, F.reshape(-1), terms.reshape(-1, 3))
    out[:vlo] = 0.0
    out[vhi:] = 0.0
    return out


def vertex_area_sums(V, F, mixed):
    r"""Voronoi or mixed area of every vertex, summed from the corners (eq. voronoi-area).

    Parameters
    ----------
    V : (n, 3) float array
    F : (m, 3) int array
    mixed : bool
        Meyer's mixed cell: in a face with an obtuse corner, :math:`A_T/2` at that corner
        and :math:`A_T/4` at the two others instead of the Voronoi parts.

    Returns
    -------
    out : (n,) float array
        :math:`\tfrac18 \sum (\lVert x_i - x_k\rVert^2\cot\theta_j + \lVert x_i -
        x_j\rVert^2\cot\theta_k)` over the faces at each vertex (length²), with
        :math:`\cot\theta_c = \mathrm{dots}_c / 2A_f` written as ``sqlen * dots / (8 dbl)``;
        faces of zero area are skipped.
    bad : int
        The number of faces skipped (the caller raises on any).
    """
    dbl, _, dot, l2 = face_kernel(V, F)
    bad = ~(dbl > 0)
    with np.errstate(divide="ignore", invalid="ignore"):  # zero-area faces: dropped below
        lc = l2 * dot / (8.0 * dbl)[:, None]
        vor = lc[:, [1, 2, 0]] + lc[:, [2, 0, 1]]
    if mixed:
        obtuse_corner = dot < 0
        obtuse_face = obtuse_corner.any(axis=1)
        qa = 0.125 * dbl[obtuse_face, None]
        vor[obtuse_face] = np.where(obtuse_corner[obtuse_face], 2.0 * qa, qa)
    vor[bad] = 0.0
    out = np.zeros(len(V))
    np.add.at(out, F[~bad].reshape(-1), vor[~bad].reshape(-1))  # in face order
    return out, int(bad.sum())


def vertex_normal_sums(V, F, mode):
    r"""Unnormalized weighted vertex normals :math:`\sum_{T\ni v}\alpha_T\, n(T)`, eq. (na-vertex-normal).

    Parameters
    ----------
    V : (n, 3) float array
    F : (m, 3) int array
    mode : {0, 1, 2}
        Uniform, area or angle weights (see :func:`vertex_normal_terms`).

    Returns
    -------
    out : (n, 3) float array
        The sums (mode 1: of the cross products :math:`2|T|\,n(T)`); faces of zero area
        are skipped.
    bad : int
        The number of faces skipped (the caller raises on any).
    """
    N, W, bad = vertex_normal_terms(V, F, mode)
    return vertex_normal_gather(F, N, W, len(V)), bad


def normalize_rows(X):
    r"""Rows of ``X`` divided by their lengths, :math:`x_v / \lVert x_v \rVert`.

    Parameters
    ----------
    X : (n, 3) float array (not changed; the kernel works in place)

    Returns
    -------
    Y : (n, 3) float array
        The unit rows; rows of zero (or non-finite) length are left as they are.
    bad : int
        The number of such rows.
    """
    s = np.sqrt(_dot(X, X))
    good = s > 0
    Y = X.copy()
    Y[good] /= s[good, None]
    return Y, int((~good).sum())


# --------------------------------------------------------------------------------------
# the cotan matrix (ddg.laplacians.cotan_laplacian)
# --------------------------------------------------------------------------------------

def cotan_csr(F, cot, n):
    r"""The cotan stiffness matrix :math:`L_w` in compressed sparse row form.

    Corner ``c`` of face ``f`` adds :math:`\tfrac12\cot\theta_c` to the entries
    :math:`(i, j)` and :math:`(j, i)` of the edge :math:`ij` opposite it, so an interior
    edge collects :math:`\tfrac12(\cot\alpha_{ij} + \cot\beta_{ij})`, eq. (lb-cotan)
    (eq. (fg-stiffness) from the hat functions), a boundary edge its one cotangent. The
    diagonal is minus the sum of the other entries of its row, so :math:`L_w\mathbf 1 = 0`.

    Parameters
    ----------
    F : (m, 3) int array
    cot : (m, 3) float array
        :math:`\cot\theta_c` at every corner (dimensionless).
    n : int
        Number of vertices.

    Returns
    -------
    indptr : (n + 1,) int32 array
    indices : (nnz,) int32 array
        Column indices, sorted and unique within each row; every row holds its diagonal.
    data : (nnz,) float64 array
        Symmetric, negative semi-definite on a mesh with positive weights, same
        convention as ``igl.cotmatrix``. The upper (columns > row) and lower parts of each
        row are summed separately for the diagonal, as in the kernel, so both agree bit
        for bit.
    """
    i = F[:, [1, 2, 0]].reshape(-1)  # the edge opposite corner c joins corners c+1, c+2
    j = F[:, [2, 0, 1]].reshape(-1)
    w = 0.5 * cot.reshape(-1)
    v = np.arange(n)
    # a zero on each diagonal, then (i, j) and (j, i) corner by corner: bincount below adds
    # the repeated entries in this order, the kernel's (which matters where more than two
    # faces share an edge)
    rows = np.concatenate([v, np.column_stack([i, j]).reshape(-1)])
    cols = np.concatenate([v, np.column_stack([j, i]).reshape(-1)])
    vals = np.concatenate([np.zeros(n), np.repeat(w, 2)])
    keys, slot = np.unique(rows * n + cols, return_inverse=True)  # sorted by row, then column
    data = np.bincount(slot.reshape(-1), weights=vals)  # repeated entries summed
    r, c = np.divmod(keys, n)
    upper = np.bincount(r[c > r], weights=data[c > r], minlength=n)
    lower = np.bincount(r[c < r], weights=data[c < r], minlength=n)
    data[r == c] = -(upper + lower)
    indptr = np.searchsorted(r, np.arange(n + 1))
    return indptr.astype(np.int32), c.astype(np.int32), data


# --------------------------------------------------------------------------------------
# the connectivity check (ddg.mesh.check_connectivity)
# --------------------------------------------------------------------------------------

def connectivity_defect(F, n):
    r"""0 if ``F`` is an oriented manifold mesh using all ``n`` vertices, else the first defect.

    The codes: 1 a face with a repeated index; 4 an unreferenced vertex; 2 an edge
    traversed twice in the same direction (more than two faces at the edge, or two faces
    with opposite orientations); 3 a vertex whose faces form more than one fan. Codes 1
    and 4 are checked over the whole mesh first; then the smallest vertex with a defect
    decides between 2 and 3 (2 where it has both), the order in which the kernel finds
    them.

    Every corner of a face at ``v`` carries the halfedges :math:`v \to t` (outgoing) and
    :math:`o \to v` (incoming). A vertex has defect 2 when a halfedge that starts or ends
    at it occurs twice. Its fans are the connected pieces of its corners linked through
    the spokes :math:`(v, w)` they share: the corner with :math:`v \to t` and the one with
    :math:`t \to v` meet at the spoke :math:`(v, t)`.

    Parameters
    ----------
    F : (m, 3) int array, indices in ``0 .. n-1``
    n : int

    Returns
    -------
    int
        0, 1, 2, 3 or 4.
    """
    from scipy import sparse
    from scipy.sparse.csgraph import connected_components

    m = len(F)
    if (F[:, 0] == F[:, 1]).any() or (F[:, 1] == F[:, 2]).any() or (F[:, 2] == F[:, 0]).any():
        return 1
    if n > 0 and np.bincount(F.reshape(-1), minlength=n).min() == 0:
        return 4
    v = F.reshape(-1)                   # corner (f, c) sits at v = F[f, c]
    t = F[:, [1, 2, 0]].reshape(-1)     # its outgoing halfedge v -> t
    o = F[:, [2, 0, 1]].reshape(-1)     # its incoming halfedge o -> v
    # defect 2: a halfedge a -> b used twice, seen at a (outgoing) and at b (incoming)
    keys, count = np.unique(v * n + t, return_counts=True)
    twice = keys[count > 1]
    defect2 = np.zeros(n, dtype=bool)
    defect2[twice // n] = True
    defect2[twice % n] = True
    # defect 3: graph of corners (nodes 0 .. 3m-1) and spokes (v, w) (nodes 3m ...)
    spokes, spoke = np.unique(np.concatenate([v * n + t, v * n + o]), return_inverse=True)
    corner = np.tile(np.arange(3 * m), 2)
    size = 3 * m + len(spokes)
    graph = sparse.coo_matrix((np.ones(6 * m), (corner, 3 * m + spoke.reshape(-1))), shape=(size, size))
    _, piece = connected_components(graph, directed=False)
    fans = np.bincount(np.unique(v * size + piece[:3 * m]) // size, minlength=n)
    defect3 = fans > 1
    first = np.flatnonzero(defect2 | defect3)
    if first.size == 0:
        return 0
    return 2 if defect2[first[0]] else 3


def topology_arrays(F, n, buffers=None):
    r"""The connectivity of :class:`ddg.Topology` with whole-array NumPy.

    The halfedges are grouped by undirected edge with one sort of the keys
    :math:`(\min, \max)` of their endpoints (``ddg.mesh._group_halfedges``), the fans are
    walked for all vertices at once (``ddg.mesh._vertex_fans``): the NumPy construction
    of ``ddg.mesh._topology_numpy``, which also writes the error messages.

    Parameters
    ----------
    F : (m, 3) int array, indices in ``0 .. n-1``
    n : int
    buffers : ignored
        The kernel's preallocated output and scratch arrays; the twin allocates its own.

    Returns
    -------
    tuple
        ``(status, edges, face_edges, edge_faces, edge_flaps, edge_flap_corners,
        is_boundary_edge, halfedge_origin, halfedge_twin, vertex_halfedge, ring_ptr,
        ring_he)`` as the kernel returns them; on a mesh with a defect only ``(status,)``,
        with the kernel's codes (1 repeated index, 2 non-manifold edge, 3 inconsistent
        orientation, 4 unreferenced vertex, 5 non-manifold vertex).
    """
    from .errors import MeshError
    from .mesh import _topology_numpy

    codes = ("repeated vertex index", "non-manifold edges", "inconsistently oriented",
             "unreferenced vertices", "non-manifold vertices")
    try:
        arrays = _topology_numpy(np.ascontiguousarray(F, dtype=np.int64), n)
    except MeshError as err:
        return (1 + next(k for k, text in enumerate(codes) if text in str(err)),)
    return (0, *arrays)


# --------------------------------------------------------------------------------------
# closest points (ddg._bvh, ddg.convergence)
# --------------------------------------------------------------------------------------

def build(box_lo, box_hi, leaf_size=4):
    r"""The bounding-volume hierarchy of ``ddg._bvh.build``.

    Each node holds the faces ``order[start:end]`` and the smallest box containing their
    boxes. A node of more than ``leaf_size`` faces is split at the median: along the axis
    where the centres of its faces' boxes spread most (the first such axis on ties), the
    ``(end - start) // 2`` faces with the smallest centre coordinate go to the first
    child, the others to the second. Nodes are numbered as they are created; the second
    child is processed first (the kernel's stack).

    Here the median is found by a stable sort; the kernel selects it without sorting
    (quickselect). The node numbers and ranges (``child``, ``start``, ``end``) depend only
    on ``m`` and are the same. Which faces go to which child can differ where centres
    tie at a node's median, and ties are common: neighbouring faces share the vertices
    that bound their boxes. So the tests compare the ranges and check both trees for
    the properties above (boxes, leaf sizes, the median split along the widest axis).

    Parameters
    ----------
    box_lo, box_hi : (m, 3) float arrays
        Corners of the faces' boxes (their coordinate-wise minima and maxima).
    leaf_size : int
        ``ddg._bvh.LEAF_SIZE``.

    Returns
    -------
    node_lo, node_hi : (N, 3) float arrays
        The nodes' boxes.
    child : (N,) int array
        First child of each node (the second is ``child + 1``); -1 for a leaf.
    start, end : (N,) int arrays
        Each node's range in ``order``.
    order : (m,) int array
        The faces, leaf by leaf.
    """
    m = len(box_lo)
    centre = 0.5 * (box_lo + box_hi)
    order = np.arange(m)
    nodes = {}  # node -> (lo, hi, child, start, end)
    todo = [(0, 0, m)]
    count = 1
    while todo:
        node, s, e = todo.pop()
        faces = order[s:e].copy()
        child = -1
        if e - s > leaf_size:
            spread = centre[faces].max(axis=0) - centre[faces].min(axis=0)
            axis = int(np.argmax(spread))
            order[s:e] = faces[np.argsort(centre[faces, axis], kind="stable")]
            mid = (s + e) // 2
            child = count
            todo += [(count, s, mid), (count + 1, mid, e)]
            count += 2
        nodes[node] = (box_lo[faces].min(axis=0), box_hi[faces].max(axis=0), child, s, e)
    lo, hi, child, start, end = zip(*(nodes[k] for k in range(count)))
    return np.array(lo), np.array(hi), np.array(child), np.array(start), np.array(end), order


def closest_on_triangle(P, A, B, C):
    r"""Closest point of triangle ``(A[k], B[k], C[k])`` to ``P[k]``, shape (k, 3).

    Ericson's region test (Real-Time Collision Detection, §5.1.5), with faces of zero area
    and slivers handled on their edges: the plain NumPy version is the public
    :func:`ddg.geometry.point_triangle_closest`, which documents it; the kernel
    ``ddg._bvh.closest_on_triangle`` does the same for one point.
    """
    from .geometry import point_triangle_closest

    return point_triangle_closest(P, A, B, C)


def _point_face_pairs(P, V, F):
    """Closest points of every face to every point: ``Q`` (k, m, 3) and squared distances (k, m)."""
    k, m = len(P), len(F)
    X = V[F]
    p = np.repeat(P, m, axis=0)  # point 0 with every face, then point 1, ...
    Q = closest_on_triangle(p, *(np.tile(X[:, c], (k, 1)) for c in range(3)))
    Q = Q.reshape(k, m, 3)
    return Q, ((Q - P[:, None]) ** 2).sum(axis=2)


def closest_points(P, V, F):
    r"""Closest point of the surface ``(V, F)`` to every point, by brute force over all faces.

    The tree search of ``ddg._bvh.closest_points`` only skips faces that cannot be
    nearer; its result is :math:`\min_f \lVert P - q_f(P)\rVert` with :math:`q_f` the closest
    point of face ``f`` (:func:`closest_on_triangle`).

    Parameters
    ----------
    P : (k, 3) float array
    V : (n, 3) float array
    F : (m, 3) int array

    Returns
    -------
    Q : (k, 3) float array
        The closest points.
    face : (k,) int array
        A nearest face (the first in face order; the tree may find another one at the same
        distance where several are nearest, e.g. at a shared vertex).
    d2 : (k,) float array
        Squared distances (length²).
    """
    Q, d2 = _point_face_pairs(P, V, F)
    face = d2.argmin(axis=1)
    rows = np.arange(len(P))
    return Q[rows, face], face, d2[rows, face]


def triangle_upper_bounds(T, V, F):
    r"""For triangles ``T`` (k, 3, 3): :math:`\min_g \max_c \operatorname{dist}(T_c, g)^2`
    over the faces ``g`` of the mesh.

    The distance to one triangle is convex, so its largest value on ``T`` is at a corner,
    and the square root bounds the distance from every point of ``T`` to the surface
    from above. The kernel ``ddg._bvh.triangle_upper_bounds`` finds the same minimum
    with the tree (its ``hint`` faces only start the search closer; they do not change
    the result).

    Parameters
    ----------
    T : (k, 3, 3) float array, corners ``T[i, c]``
    V : (n, 3) float array
    F : (m, 3) int array

    Returns
    -------
    (k,) float array of squared distances (length²).
    """
    d2 = np.stack([_point_face_pairs(T[:, c], V, F)[1] for c in range(3)])  # (3, k, m)
    return d2.max(axis=0).min(axis=1)
