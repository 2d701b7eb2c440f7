"""Per-element geometry of triangle meshes (chapters "Triangle meshes" and "Normals
and local averaging").

Every function takes vertex positions ``V`` (n, 3) and either a face array ``F`` (m, 3)
or a :class:`~ddg.Topology` built from it. Passing a ``Topology`` skips the connectivity
work and its validation, which is what loops over changing positions should do. What is
checked where is the validation policy in :mod:`ddg.mesh`: per-face quantities accept any
triangles, vertex and edge quantities need an oriented manifold mesh on either path.

Quantities and where they live
------------------------------
=========================  ==========  ==================================================
function                   lives on    units
=========================  ==========  ==================================================
``face_areas``             faces       length^2 (integrated)
``face_normals``           faces       unit vectors
``corner_angles``          corners     radians
``corner_cotangents``      corners     dimensionless
``edge_lengths``           edges       length
``vertex_normals``         vertices    unit vectors
``dihedral_angles``        edges       radians (exterior angle between face normals)
``vertex_areas``           vertices    length^2 (integrated); they sum to the area
=========================  ==========  ==================================================
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from . import _kernels
from .errors import MeshError
from .mesh import (Topology, _face_array, _listing, _scaled_vertices, _unscale, as_faces, as_mesh,
                   as_scaled_mesh, as_vertices)

__all__ = [
    "closest_points_on_mesh",
    "corner_angles",
    "corner_cotangents",
    "dihedral_angles",
    "edge_lengths",
    "enclosed_volume",
    "face_areas",
    "face_edge_lengths",
    "face_edge_vectors",
    "face_normals",
    "point_triangle_closest",
    "surface_area",
    "vertex_areas",
    "vertex_normals",
]

_PARALLEL_MIN = 65536  # faces; smaller meshes run on one thread


_THREADS: int | None = None  # DDG_NUM_THREADS, read once at the first parallel call


def _threads() -> int:
    """Worker threads for per-face kernels: ``DDG_NUM_THREADS`` or the number of cores.

    The variable is read and checked once, at the first call, and the answer is kept for
    the life of the process (set it before the first large computation).
    """
    global _THREADS
    if _THREADS is None:
        env = os.environ.get("DDG_NUM_THREADS")
        if env:
            workers = int(env) if env.strip().lstrip("+-").isdigit() else 0
            if workers < 1:
                raise ValueError(f"DDG_NUM_THREADS must be a positive integer, got {env!r}")
        else:
            workers = max(1, min(os.cpu_count() or 1, 8))
        _THREADS = workers
    return _THREADS


_POOL: ThreadPoolExecutor | None = None


def _run_blocks(kernel, m: int, n_blocks: int | None = None) -> None:
    """Call ``kernel(lo, hi)`` on contiguous blocks of the ``m`` faces, on several threads.

    The compiled kernels release the GIL, so on a large mesh the blocks run in parallel;
    each writes its own rows of preallocated outputs, so the result does not depend on the
    number of threads. The calling thread works too: it and ``workers - 1`` helpers take
    blocks (about four per thread) from one queue until none is left, so a helper that
    starts late, or a core busy with something else, only means fewer blocks for it, never
    waiting for it. Meshes below ``_PARALLEL_MIN`` faces run in one call. ``n_blocks``
    overrides the number of blocks (at most ``m``).
    """
    global _POOL
    workers = _threads()
    if workers == 1 or m < _PARALLEL_MIN:
        kernel(0, m)
        return
    if n_blocks is None:
        n_blocks = min(4 * workers, -(-m // (_PARALLEL_MIN // 4)))
    n_blocks = max(1, min(int(n_blocks), m))
    cuts = np.linspace(0, m, n_blocks + 1).astype(np.int64).tolist()
    queue = iter(range(n_blocks))
    lock = threading.Lock()
    all_done = threading.Condition(lock)
    state = {"done": 0, "error": None}

    def work():
        while True:
            with lock:
                b = next(queue, None)
            if b is None:
                return
            try:
                kernel(cuts[b], cuts[b + 1])
            except BaseException as exc:  # re-raised in the calling thread
                state["error"] = exc
            with all_done:
                state["done"] += 1
                if state["done"] == n_blocks:
                    all_done.notify_all()

    if _POOL is None or _POOL._max_workers != workers - 1:
        _POOL = ThreadPoolExecutor(max_workers=workers - 1, thread_name_prefix="ddg")
    for _ in range(workers - 1):
        _POOL.submit(work)
    work()
    with all_done:  # only blocks a helper has taken can still be running
        while state["done"] < n_blocks:
            all_done.wait()
    if state["error"] is not None:
        raise state["error"]


_NONE = np.empty((0, 3))


def _face_quantities(V, F, *, cross=False, dots=False, sqlen=False, unit=False):
    r"""Per-face ``2 A_f`` and, on request, the cross product, corner dots, squared lengths.

    One compiled pass over the faces (:func:`ddg._kernels.face_kernel`), split over
    threads on large meshes. ``V`` and ``F`` as returned by :func:`~ddg.mesh.as_mesh`.

    Returns a dict with ``"dbl"`` (m,) = ``2 A_f`` and, as requested, ``"cross"``
    (m, 3) = :math:`(x_j - x_i) \times (x_k - x_i)` (with ``unit``, divided by ``2 A_f``:
    the face normal, except on zero-area faces), ``"dots"`` (m, 3) = the dot product
    of the two edges leaving each corner, ``"sqlen"`` (m, 3) = squared length of the edge
    opposite each corner.
    """
    m = F.shape[0]
    if not (cross or dots or sqlen):
        return {"dbl": _scaled_areas(V, F, 1.0)}
    out = {"dbl": np.empty(m)}
    if cross:
        out["cross"] = np.empty((m, 3))
    if dots:
        out["dots"] = np.empty((m, 3))
    if sqlen:
        out["sqlen"] = np.empty((m, 3))
    args = (out["dbl"], out.get("cross", _NONE), out.get("dots", _NONE), out.get("sqlen", _NONE))

    counts = []

    def kernel(lo, hi):
        counts.append(_kernels.face_kernel(V, F, lo, hi, unit, *args))

    _run_blocks(kernel, m)
    _check_range(F, V, sum(counts))
    return out


def _scaled_areas(V, F, scale: float) -> np.ndarray:
    """``scale * 2 A_f`` for every face, shape (m,); ``V``, ``F`` as returned by
    :func:`_per_face_mesh` or :func:`~ddg.mesh.as_mesh`."""
    out = np.empty(F.shape[0])
    counts = []

    def kernel(lo, hi):
        counts.append(_kernels.scaled_face_areas(V, F, lo, hi, scale, out))

    _run_blocks(kernel, F.shape[0])
    _check_range(F, V, sum(counts))
    return out


def _per_face_mesh(V, F):
    """:func:`~ddg.mesh.as_scaled_mesh` of ``(V, F)`` (``topo`` left out) but for the index
    range of a face array, which the per-face kernels check while they read the faces
    (:func:`_face_quantities`, :func:`_scaled_areas`): one pass over ``F`` less."""
    if isinstance(F, Topology):
        V, F, _, e = as_scaled_mesh(V, F)
        return V, F, e
    V, e = _scaled_vertices(V)
    return V, _face_array(F), e


def _check_range(F, V, bad: int) -> None:
    """Raise the error of :func:`~ddg.mesh.as_faces` if the kernels found ``bad`` faces
    with an index outside ``0 .. len(V) - 1``."""
    if bad:
        as_faces(F, V.shape[0])  # raises, naming the faces
        raise MeshError("F has vertex indices out of range")  # pragma: no cover - both agree


def face_areas(V, F) -> np.ndarray:
    r"""Area of every triangle.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    A : (m,) float array
        :math:`A_f = \tfrac12 \lVert (x_j - x_i) \times (x_k - x_i) \rVert`, eq. (fg-metric-area).
        Integrated quantity (units length²). Degenerate faces get 0.

    Notes
    -----
    ``igl.doublearea`` returns ``2 A_f``.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> ddg.face_areas(V, [[0, 1, 2]])
    array([0.5])
    """
    V, F, e = _per_face_mesh(V, F)
    return _unscale(_scaled_areas(V, F, 0.5), 2, e, "the face areas")


def surface_area(V, F) -> float:
    """Total area ``sum_f A_f`` of the mesh (length²)."""
    V, F, e = _per_face_mesh(V, F)
    return float(_unscale(np.array([_scaled_areas(V, F, 0.5).sum()]), 2, e, "the surface area")[0])


def _zero_area_error(dbl, what: str):
    bad = np.flatnonzero(~(dbl > 0))
    return MeshError(f"{what} is undefined on zero-area faces {_listing(bad)}")


def face_normals(V, F) -> np.ndarray:
    r"""Unit normal of every triangle.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    N : (m, 3) float array
        :math:`n_f = \frac{(x_j - x_i)\times(x_k - x_i)}{\lVert (x_j - x_i)\times(x_k - x_i)\rVert}`
        for ``F[f] = (i, j, k)``, eq. (na-face-normal): the right-hand rule, so counter-clockwise
        faces of a closed surface have outward normals.

    Raises
    ------
    MeshError
        On zero-area faces (named), where the normal is undefined.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> ddg.face_normals(V, [[0, 1, 2]])
    array([[0., 0., 1.]])
    """
    V, F, _ = _per_face_mesh(V, F)
    q = _face_quantities(V, F, cross=True, unit=True)
    if not (q["dbl"] > 0).all():
        raise _zero_area_error(q["dbl"], "the face normal")
    return q["cross"]


def face_edge_vectors(V, F) -> np.ndarray:
    """Edge vectors of every face, opposite each corner.

    Returns
    -------
    E : (m, 3, 3) float array
        ``E[f, c] = x[F[f, (c+2)%3]] - x[F[f, (c+1)%3]]``: the halfedge opposite corner
        ``c``, counter-clockwise, so ``E[f].sum(axis=0) == 0``.
    """
    V, F, _, e = as_scaled_mesh(V, F)
    X = V[F]
    return _unscale(X[:, [2, 0, 1]] - X[:, [1, 2, 0]], 1, e, "the edge vectors")


def face_edge_lengths(V, F) -> np.ndarray:
    """Length of the edge opposite each corner, shape ``(m, 3)``.

    The intrinsic description of the mesh: every quantity of the chapter "Normals and
    local averaging" except normals can be computed from these lengths alone.
    """
    V, F, _, e = as_scaled_mesh(V, F)
    E = face_edge_vectors(V, F)
    return _unscale(np.sqrt(np.einsum("fci,fci->fc", E, E)), 1, e, "the edge lengths")


def edge_lengths(V, F) -> np.ndarray:
    """Length of every unique edge, in the order of ``Topology.edges``, shape ``(n_e,)``."""
    V, _, topo, s = as_scaled_mesh(V, F, need_topology=True)
    e = topo.edges
    d = V[e[:, 1]] - V[e[:, 0]]
    return _unscale(np.sqrt(np.einsum("ei,ei->e", d, d)), 1, s, "the edge lengths")


def corner_angles(V, F) -> np.ndarray:
    r"""Interior angle at every corner.

    Returns
    -------
    theta : (m, 3) float array
        ``theta[f, c]`` is the angle of face ``f`` at vertex ``F[f, c]``, in radians,
        computed as :math:`\operatorname{atan2}(\lVert a\times b\rVert, a\cdot b)` (accurate
        for needles and caps alike). The three angles of a face sum to :math:`\pi`.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> np.degrees(ddg.corner_angles(V, [[0, 1, 2]])).round(6)
    array([[90., 45., 45.]])
    """
    V, F, _ = _per_face_mesh(V, F)
    q = _face_quantities(V, F, dots=True)
    # |a x b| is twice the face area at each of the three corners
    return np.arctan2(q["dbl"][:, None], q["dots"])


def corner_cotangents(V, F) -> np.ndarray:
    r"""Cotangent of the angle at every corner, shape ``(m, 3)``.

    :math:`\cot\theta = \frac{a\cdot b}{\lVert a \times b\rVert}` for the two edges
    ``a, b`` leaving the corner; the cotan weight of the edge opposite corner ``c`` is
    built from ``cot[f, c]``. Negative at obtuse corners.

    Raises
    ------
    MeshError
        On zero-area faces (named), where the cotangent is infinite.
    """
    V, F, _ = _per_face_mesh(V, F)
    q = _face_quantities(V, F, dots=True)
    if not (q["dbl"] > 0).all():
        raise _zero_area_error(q["dbl"], "the corner cotangent")
    cot = q["dots"]
    cot /= q["dbl"][:, None]
    return cot


_WEIGHTINGS = ("uniform", "area", "angle")


def vertex_normals(V, F, weighting: str = "angle") -> np.ndarray:
    r"""Unit vertex normals as weighted averages of the incident face normals.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    weighting : {"uniform", "area", "angle"}
        The weight :math:`\alpha_T` of lecture 000, eq. (na-vertex-normal):
        ``"uniform"`` :math:`\alpha_T = 1`, ``"area"`` :math:`\alpha_T = |T|`,
        ``"angle"`` :math:`\alpha_T = \theta_T` (the angle of ``T`` at the vertex).

    Returns
    -------
    N : (n, 3) float array
        :math:`n(v) = \sum_{T\ni v} \alpha_T n(T) / \lVert \sum_{T \ni v} \alpha_T n(T)\rVert`.

    Raises
    ------
    MeshError
        If a face has zero area, or the weighted sum vanishes at a vertex (both named), or
        ``F`` is not an oriented manifold mesh using every vertex (validation policy of
        :mod:`ddg.mesh`): on an inconsistently oriented mesh the face normals would cancel.

    Notes
    -----
    ``igl.per_vertex_normals`` uses area weights by default; trimesh's vertex normals are
    angle-weighted. Angle weights depend only on the surface, not on how a flat region
    around the vertex is split into triangles (shown in the chapter).
    """
    if weighting not in _WEIGHTINGS:
        raise ValueError(f"weighting must be one of {_WEIGHTINGS}, got {weighting!r}")
    V, F, _, _ = as_scaled_mesh(V, F, connectivity=True)
    out = _vertex_normal_sums(V, F, _WEIGHTINGS.index(weighting))
    if _kernels.normalize_rows(out):
        bad = np.flatnonzero(~(np.abs(out).sum(axis=1) > 0))
        raise MeshError(f"the {weighting}-weighted vertex normal vanishes at vertices {_listing(bad)}")
    return out


def _vertex_normal_sums(V, F, mode: int) -> np.ndarray:
    """``sum_{T ni v} alpha_T n_T`` at every vertex, shape (n, 3); raises on zero-area faces.

    One fused compiled pass on one thread. Angle weights (three ``atan2`` per face: compute
    bound) on large meshes with several threads take two passes instead: the face terms
    in face blocks, then the sums in vertex blocks (each thread reads every face and adds
    those of its own vertices). Both add the terms of a vertex in face order, so the result
    does not depend on the number of threads. Area and uniform weights stay on one thread:
    their pass is bound by memory traffic, which the split doubles (measured: about twice
    the CPU time for the same result), while for angle weights it adds about a tenth.
    """
    n, m = V.shape[0], F.shape[0]
    out = np.zeros((n, 3))
    workers = _threads()
    if workers == 1 or m < _PARALLEL_MIN or mode != 2:
        bad = _kernels.vertex_normal_sums(V, F, mode, out)
    else:
        N = np.empty((m, 3))
        W = np.empty((m, 3))
        counts = []

        def terms(lo, hi):
            counts.append(_kernels.vertex_normal_terms(V, F, lo, hi, mode, N, W))

        _run_blocks(terms, m)
        bad = sum(counts)
        if not bad:
            _run_blocks(lambda lo, hi: _kernels.vertex_normal_gather(F, N, W, lo, hi, out),
                        n, n_blocks=workers)
    if bad:
        raise _zero_area_error(_face_quantities(V, F)["dbl"], "the vertex normal")
    return out


def dihedral_angles(V, F, signed: bool = False) -> np.ndarray:
    r"""Dihedral (bending) angle at every edge: the angle between the two face normals.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    signed : bool
        If False, :math:`\varphi_e = \angle(n_0, n_1) \in [0, \pi]` (lecture 000,
        :math:`\arccos(n_A\cdot n_B)`). If True, :math:`\varphi_e \in (-\pi, \pi]` with the
        sign of :math:`(n_0 \times n_1)\cdot(x_j - x_i)`: positive on a ridge (convex
        edge), negative in a ravine (concave edge), eq. (signed-dihedral).

    Returns
    -------
    phi : (n_e,) float array
        In the order of ``Topology.edges``; ``n_0`` is the normal of ``edge_faces[e, 0]``
        (which traverses ``i -> j``). Zero on boundary edges (no second face: nothing
        bends there; mask them with ``Topology.is_boundary_edge``). 0 means flat; the
        interior angle between the two triangles is :math:`\pi - \varphi_e`.

    Notes
    -----
    Computed as :math:`\operatorname{atan2}(\lVert n_0\times n_1\rVert, n_0\cdot n_1)`, which
    keeps full accuracy for nearly flat edges where ``arccos`` loses half the digits.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.tetrahedron()
    >>> np.degrees(ddg.dihedral_angles(V, F, signed=True)).round(4)  # convex: all positive
    array([109.4712, 109.4712, 109.4712, 109.4712, 109.4712, 109.4712])
    """
    V, F, topo, _ = as_scaled_mesh(V, F, need_topology=True)
    N = face_normals(V, topo)
    ef = topo.edge_faces
    inner = topo.interior_edges
    n0 = N[ef[inner, 0]]
    n1 = N[ef[inner, 1]]
    c = np.cross(n0, n1)
    s = np.sqrt(np.einsum("ei,ei->e", c, c))
    phi_in = np.arctan2(s, np.einsum("ei,ei->e", n0, n1))
    if signed:
        e = topo.edges[inner]
        sign = np.einsum("ei,ei->e", c, V[e[:, 1]] - V[e[:, 0]])
        phi_in = np.where(sign < 0, -phi_in, phi_in)
    phi = np.zeros(topo.n_edges)
    phi[inner] = phi_in
    return phi


_AREA_KINDS = ("barycentric", "voronoi", "mixed")


def vertex_areas(V, F, kind: str = "mixed") -> np.ndarray:
    r"""Area of the local averaging region of every vertex.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    kind : {"barycentric", "voronoi", "mixed"}
        ``"barycentric"``: a third of each incident triangle (cell through edge midpoints
        and barycentres). ``"voronoi"``: the circumcentric cell through edge midpoints and
        circumcentres, per triangle
        :math:`\tfrac18(\lVert x_i - x_k\rVert^2\cot\theta_j + \lVert x_i - x_j\rVert^2\cot\theta_k)`,
        eq. (voronoi-area); its part in an obtuse triangle can be negative. ``"mixed"``:
        Meyer et al.'s cell, the lecture's pseudo-code: the Voronoi part in non-obtuse
        triangles, ``A_T/2`` at an obtuse corner and ``A_T/4`` at the two others.

    Returns
    -------
    A : (n,) float array
        Integrated (length²). For every kind :math:`\sum_i A_i = \sum_T A_T`.

    Raises
    ------
    MeshError
        On zero-area faces (named) for ``"voronoi"`` and ``"mixed"``, and if ``F`` is not
        an oriented manifold mesh using every vertex (validation policy of :mod:`ddg.mesh`).

    Notes
    -----
    ``igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)`` is the mixed area, and
    ``MASSMATRIX_TYPE_BARYCENTRIC`` the barycentric one.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> ddg.vertex_areas(V, [[0, 1, 2]], kind="mixed")
    array([0.25 , 0.125, 0.125])
    """
    if kind not in _AREA_KINDS:
        raise ValueError(f"kind must be one of {_AREA_KINDS}, got {kind!r}")
    V, F, _, e = as_scaled_mesh(V, F, connectivity=True)
    n = V.shape[0]
    what = f"the {kind} vertex areas"
    if kind == "barycentric":
        A = _scaled_areas(V, F, 1.0 / 6.0)  # a third of each face area
        return _unscale(np.bincount(F.reshape(-1), weights=np.repeat(A, 3), minlength=n), 2, e, what)
    # one compiled pass: cot at corner c is dot_c / (2A); corner c gets
    # 1/8 (l2[c+1] cot[c+1] + l2[c+2] cot[c+2]), or A_T/2, A_T/4 in obtuse faces (mixed)
    A = np.zeros(n)
    if _kernels.vertex_area_sums(V, F, kind == "mixed", A):
        raise _zero_area_error(_scaled_areas(V, F, 1.0), "the Voronoi area")
    return _unscale(A, 2, e, what)


# --------------------------------------------------------------------------------------
# Steiner's formula for convex polytopes and two numerical checks of it
# --------------------------------------------------------------------------------------

def enclosed_volume(V, F) -> float:
    r"""Signed volume enclosed by a closed oriented mesh (divergence theorem).

    :math:`\mathrm{vol} = \frac16\sum_f \det(x_i, x_j, x_k)`; positive for outward normals.

    Raises
    ------
    MeshError
        If the mesh has boundary edges (the volume is not defined).
    """
    V, F, topo = as_mesh(V, F, need_topology=True)
    if topo.is_boundary_edge.any():
        raise MeshError(f"the enclosed volume needs a closed mesh; boundary edges "
                        f"{_listing(topo.edges[topo.is_boundary_edge])}")
    X = V[F]
    return float(np.einsum("fi,fi->f", X[:, 0], np.cross(X[:, 1], X[:, 2])).sum() / 6.0)


# --------------------------------------------------------------------------------------
# closest points on a mesh (exact point-triangle distances, a bounding-volume tree)
# --------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------
# point-triangle distances
# --------------------------------------------------------------------------------------

def point_triangle_closest(P, A, B, C) -> np.ndarray:
    r"""Closest point of triangle ``(A[k], B[k], C[k])`` to ``P[k]``, for every ``k``.

    Ericson's region test (Real-Time Collision Detection, §5.1.5): the closest point lies in
    one of seven Voronoi regions of the triangle (three vertices, three edges, the face).
    A triangle of zero area (a repeated corner, collinear corners) is a segment or a
    point; its closest point is taken on the nearest of its three edges, and so is that of
    a sliver with :math:`\sin\theta \le 64\varepsilon` at corner ``A`` (where the
    region test cancels; the triangle is within rounding of its edges).

    This plain NumPy version is the reference of the compiled kernel behind
    :func:`closest_points_on_mesh` (``ddg._bvh.closest_on_triangle``, same formula, one
    point at a time); the tests compare the two.

    Parameters
    ----------
    P, A, B, C : (k, 3) array_like

    Returns
    -------
    Q : (k, 3) float array, the closest points (exact up to rounding).
    """
    P, A, B, C = (np.asarray(x, dtype=float) for x in (P, A, B, C))
    ab, ac, ap = B - A, C - A, P - A
    dot = lambda x, y: np.einsum("ki,ki->k", x, y)  # noqa: E731
    d1, d2 = dot(ab, ap), dot(ac, ap)
    bp = P - B
    d3, d4 = dot(ab, bp), dot(ac, bp)
    cp = P - C
    d5, d6 = dot(ab, cp), dot(ac, cp)
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    with np.errstate(divide="ignore", invalid="ignore"):
        v_ab = d1 / (d1 - d3)
        w_ac = d2 / (d2 - d6)
        w_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        denom = va + vb + vc
        Q = A + ab * (vb / denom)[:, None] + ac * (vc / denom)[:, None]  # inside the face
    regions = [
        (d1 <= 0) & (d2 <= 0), (d3 >= 0) & (d4 <= d3), (vc <= 0) & (d1 >= 0) & (d3 <= 0),
        (d6 >= 0) & (d5 <= d6), (vb <= 0) & (d2 >= 0) & (d6 <= 0),
        (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0),
    ]
    points = [A, B, A + ab * v_ab[:, None], C, A + ac * w_ac[:, None], B + (C - B) * w_bc[:, None]]
    from ._bvh import SLIVER

    degenerate = (np.cross(ab, ac) ** 2).sum(axis=1) <= SLIVER * dot(ab, ab) * dot(ac, ac)
    done = degenerate.copy()
    for mask, pts in zip(regions, points):
        take = mask & ~done
        Q[take] = pts[take]
        done |= take
    edges = degenerate | (~done & ~(denom > 0))  # zero area, or rounding on a sliver
    if edges.any():
        Q[edges] = _nearest_edge_point(P[edges], A[edges], B[edges], C[edges])
    return Q


def _segment_closest(P, A, B):
    """Closest point of the segments ``[A[k], B[k]]`` (possibly points) to ``P[k]``."""
    u = B - A
    uu = np.einsum("ki,ki->k", u, u)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(uu > 0, np.einsum("ki,ki->k", P - A, u) / uu, 0.0)
    return A + np.clip(t, 0.0, 1.0)[:, None] * u


def _nearest_edge_point(P, A, B, C):
    """Closest point to ``P[k]`` on the three edges of triangle ``k`` (first edge on ties)."""
    Q = np.stack([_segment_closest(P, A, B), _segment_closest(P, B, C), _segment_closest(P, C, A)])
    d = ((Q - P) ** 2).sum(axis=2)
    return Q[d.argmin(axis=0), np.arange(len(P))]


def _pow2_exponent(*arrays) -> int:
    """Exponent ``e`` with ``max |x| * 2**-e`` in ``[0.5, 1)`` over all the arrays (0 when
    all are zero). Scaling by a power of two is exact, so distances computed on the scaled
    coordinates and scaled back are the distances of the originals, without the overflow
    (beyond about 1e154) or underflow (below about 1e-154) of squared lengths."""
    m = max(float(np.abs(a).max()) if a.size else 0.0 for a in arrays)
    return int(np.frexp(m)[1]) if m > 0 else 0


class _FaceTree:
    """Bounding-volume hierarchy over the faces of ``(V, F)`` (validated, already scaled)."""

    def __init__(self, V, F):
        from . import _bvh

        X = V[F]
        self.V, self.F = V, F
        self.nodes = _bvh.build(np.ascontiguousarray(X.min(axis=1)), np.ascontiguousarray(X.max(axis=1)))

    def closest(self, P):
        """Closest points, faces and distances of ``P`` (k, 3) on the surface."""
        from . import _bvh

        P = np.ascontiguousarray(P, dtype=np.float64)
        Q = np.empty_like(P)
        face = np.empty(len(P), dtype=np.int64)
        d2 = np.empty(len(P))
        _run_blocks(lambda lo, hi: _bvh.closest_points(P, self.V, self.F, *self.nodes, lo, hi, Q, face, d2),
                    len(P))
        return Q, face, np.sqrt(d2)

    def upper_bounds(self, T, hint):
        """For triangles ``T`` (k, 3, 3): an upper bound of the distance from every point of
        ``T[k]`` to the surface (see ``ddg._bvh.triangle_upper_bounds``); ``hint`` (k, 3)
        are faces to try first (the nearest faces of the corners)."""
        from . import _bvh

        T = np.ascontiguousarray(T, dtype=np.float64)
        hint = np.ascontiguousarray(hint, dtype=np.int64)
        out = np.empty(len(T))
        _run_blocks(lambda lo, hi: _bvh.triangle_upper_bounds(T, hint, self.V, self.F, *self.nodes,
                                                              lo, hi, out), len(T))
        return np.sqrt(out)


def closest_points_on_mesh(P, V, F):
    r"""Exact closest points of the surface ``(V, F)`` to the points ``P``.

    A bounding-volume hierarchy over the faces (``ddg._bvh``: boxes split at the median,
    nearest child first, a subtree skipped once its box is farther than the best face
    found) finds the nearest face of every point by branch and bound; the point–face
    distance is that of :func:`point_triangle_closest`. Time :math:`O((m + k)\log m)` on
    typical meshes, memory :math:`O(m + k)` for ``m`` faces and ``k`` points. Coordinates
    are scaled by a power of two (exact) before squaring, so any finite scale works.

    Parameters
    ----------
    P : (k, 3) array_like
    V : (n, 3) array_like
    F : (m, 3) int array_like or :class:`ddg.Topology`
        Faces may be degenerate (zero area, repeated indices): they count as segments.

    Returns
    -------
    Q : (k, 3) float array, closest points
    face : (k,) int array, the face each one lies on (the first one on exact ties)
    dist : (k,) float array
    """
    V, F, _ = as_mesh(V, F)
    P = as_vertices(P)
    e = _pow2_exponent(V, P)
    Q, face, dist = _FaceTree(np.ldexp(V, -e), F).closest(np.ldexp(P, -e))
    return np.ldexp(Q, e), face, np.ldexp(dist, e)
