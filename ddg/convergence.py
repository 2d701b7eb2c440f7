r"""Distances between meshes and surfaces and the quantities of convergence theory
(chapter "Convergence of discrete geometry", lecture 004 §3.3).

* exact point–triangle distances (Ericson's region test) and point-to-mesh distances
  found with a compiled bounding-volume hierarchy over the faces (``ddg._bvh``);
* the Hausdorff distance (Def. 3.10) between meshes, point sets, and a mesh and an
  analytic surface (any object with ``closest_point``, e.g. :class:`ddg.Sphere`): from
  vertices (libigl's ``hausdorff``), from samples, or between the surfaces to a tolerance;
* normal deviation between a mesh and a surface;
* for a mesh that is a normal graph over a smooth surface (Def. 3.7): the metric distortion
  tensor :math:`A` (Def. 3.8) and the factors :math:`P, Q` of the geometric splitting
  :math:`A = PQ^{-1}P` (Thm. 3.9), per triangle;
* the closed-form area of the Schwarz lantern.
"""

from __future__ import annotations

import numpy as np

from .geometry import face_normals
from .mesh import as_mesh, as_vertices

__all__ = [
    "closest_points_on_mesh",
    "geometric_splitting",
    "hausdorff_distance",
    "lantern_area",
    "lantern_hausdorff_distance",
    "mesh_samples",
    "metric_distortion",
    "normal_deviation",
    "point_triangle_closest",
]


def lantern_area(m: int, n: int, radius: float = 1.0, height: float = 1.0) -> float:
    r"""Area of the Schwarz lantern :math:`C_{m,n}` (same argument order as
    :func:`ddg.schwarz_lantern`: ``m`` layers, ``n`` vertices per ring), eq. (lantern-area):

    .. math:: A = 2mn\sin(\pi/n)\sqrt{(h/m)^2 + r^2(1 - \cos(\pi/n))^2}.

    Examples
    --------
    >>> import ddg
    >>> round(ddg.lantern_area(8, 8), 3), round(ddg.lantern_area(64, 8), 2)
    (7.169, 30.45)
    """
    if m < 1 or n < 3:
        raise ValueError(f"the lantern needs m >= 1 layers and n >= 3 vertices per ring, got {m}, {n}")
    return float(2 * m * n * np.sin(np.pi / n)
                 * np.sqrt((height / m) ** 2 + radius**2 * (1 - np.cos(np.pi / n)) ** 2))


def lantern_hausdorff_distance(n: int, radius: float = 1.0) -> float:
    r"""Hausdorff distance between :math:`C_{m,n}` and its cylinder: :math:`r(1 - \cos(\pi/n))`,
    the gap at the midpoint of a ring edge (independent of ``m``)."""
    return float(radius * (1 - np.cos(np.pi / n)))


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
        from .geometry import _run_blocks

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
        from .geometry import _run_blocks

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


def mesh_samples(V, F, per_edge: int = 0) -> np.ndarray:
    """Points on the mesh: the vertices and, with ``per_edge = k > 0``, the points of the
    ``k``-fold regular barycentric subdivision of every face (edges included), ``(s, 3)``.

    The sampling option for Hausdorff distances: the distance from the samples is a lower
    bound of the one-sided distance from the whole surface, converging as ``k`` grows.
    """
    V, F, _ = as_mesh(V, F)
    if per_edge <= 0:
        return V.copy()
    k = int(per_edge) + 1
    ij = [(i, j) for i in range(k + 1) for j in range(k + 1 - i)]
    lam = np.array([(i / k, j / k, 1 - (i + j) / k) for i, j in ij])
    lam = lam[(lam < 1 - 1e-12).all(axis=1)]  # the corners are the vertices
    pts = np.einsum("sc,fcd->fsd", lam, V[F]).reshape(-1, 3)
    return np.vstack([V, pts])


def _is_mesh(x) -> bool:
    return isinstance(x, tuple) and len(x) == 2


_MAX_ACTIVE = 1 << 21  # triangles kept at one level of the branch and bound (~150 MB)
_MAX_LEVELS = 60


def _directed_surface(VA, FA, tree: _FaceTree, tol: float, low: float) -> float:
    r""":math:`\sup_{a\in A} d(a, B)`, or a value below ``low``, within ``tol``, by branch and
    bound over the faces of A.

    ``low`` is a lower bound of the Hausdorff distance known beforehand (the largest
    vertex distance of both directions): a triangle needs no work once its upper bound
    is within ``tol`` of it. Upper bound of a triangle ``T``:
    :math:`\min_g \max_c d(T_c, g)` over the faces ``g`` of B (convexity of the distance
    to one face). Triangles whose upper bound exceeds the lower bound by more than
    ``tol`` are split in four at their edge midpoints, whose distances raise the lower
    bound; the rest are settled.
    """
    X = VA[FA]
    H = tree.closest(VA)[1][FA]  # nearest faces of the corners: where the bounds start
    for _ in range(_MAX_LEVELS):
        keep = tree.upper_bounds(X, H) > low + tol
        X, H = X[keep], H[keep]
        if len(X) == 0:
            return low
        if 4 * len(X) > _MAX_ACTIVE:
            raise ValueError(
                f"hausdorff_distance: tol={tol:g} (scaled) leaves more than {_MAX_ACTIVE} "
                "triangles unsettled; use a larger tol (surfaces that nearly coincide "
                "over a large area need a tol of the order of their distance)")
        M = 0.5 * (X[:, [0, 1, 2]] + X[:, [1, 2, 0]])  # midpoints of edges 01, 12, 20
        _, hm, dm = tree.closest(M.reshape(-1, 3))
        low = max(low, float(dm.max()))
        hm = hm.reshape(-1, 3)
        x0, x1, x2 = X[:, 0], X[:, 1], X[:, 2]
        m01, m12, m20 = M[:, 0], M[:, 1], M[:, 2]
        X = np.concatenate([np.stack(t, axis=1) for t in
                            ((x0, m01, m20), (m01, x1, m12), (m20, m12, x2), (m01, m12, m20))])
        h0, h1, h2 = H[:, 0], H[:, 1], H[:, 2]
        g01, g12, g20 = hm[:, 0], hm[:, 1], hm[:, 2]
        H = np.concatenate([np.stack(t, axis=1) for t in
                            ((h0, g01, g20), (g01, h1, g12), (g20, g12, h2), (g01, g12, g20))])
    raise ValueError(f"hausdorff_distance: tol={tol:g} not reached after {_MAX_LEVELS} "
                     "subdivision levels; use a larger tol")


def _one_sided(A, B, per_edge: int, scale_exp: int = 0) -> float:
    """sup over (samples of) A of the distance to B."""
    P = mesh_samples(*A, per_edge=per_edge) if _is_mesh(A) else as_vertices(A)
    if _is_mesh(B):
        V, F, _ = as_mesh(*B)
        return float(_FaceTree(np.ldexp(V, -scale_exp), F).closest(np.ldexp(P, -scale_exp))[2].max())
    if hasattr(B, "closest_point"):
        return float(np.linalg.norm(P - B.closest_point(P), axis=1).max())
    from scipy.spatial import cKDTree

    Bv = np.ldexp(as_vertices(B), -scale_exp)
    return float(cKDTree(Bv).query(np.ldexp(P, -scale_exp))[0].max())


def hausdorff_distance(A, B, *, per_edge: int = 0, surface_samples=None, tol=None) -> float:
    r"""Hausdorff distance :math:`d_H(A, B) = \max\{\sup_{a}\inf_{b} d, \sup_{b}\inf_{a} d\}`
    (lecture 004, Def. 3.10).

    What is computed, for two meshes:

    * default (``tol=None``, ``per_edge=0``): :math:`\max\{\max_{a\in V_A} d(a, B),
      \max_{b\in V_B} d(b, A)\}`, the largest *exact* distance from a **vertex** of one
      mesh to the **surface** of the other. This is the quantity ``igl.hausdorff``
      computes (libigl documents it as a known limitation). It is a lower bound of the
      Hausdorff distance of the surfaces and equals it whenever the farthest point of each
      surface from the other is a vertex (for instance when the other surface is convex
      near it), but it misses edge–edge cases: two triangulations of one non-planar quad
      share all vertices and get 0;
    * ``per_edge=k``: the same with the points of the ``k``-fold subdivision of every
      face as samples (:func:`mesh_samples`): a larger lower bound;
    * ``tol=t > 0``: the Hausdorff distance of the two **surfaces**, to within ``t``:
      the value ``d`` returned satisfies :math:`d \le d_H \le d + t` (up to rounding). It is
      found by branch and bound over the triangles of each mesh: a triangle :math:`T` is
      settled once :math:`\min_{g\in B}\max_{c} d(T_c, g)` — an upper bound of the
      distance from every point of :math:`T` to :math:`B`, since the distance to one face
      :math:`g` is convex — is within ``t`` of the largest distance found at a sample
      (vertices and edge midpoints of both meshes); others are split in four. The work
      grows where the nearest face of the other mesh changes at distances close to the
      maximum: two surfaces that nearly coincide over a large area (different
      triangulations of one surface) need a ``tol`` of the order of their distance, and
      a ``ValueError`` says so when more than about two million triangles stay unsettled.

    Distances *to* a mesh are always exact point–triangle distances, found with a
    bounding-volume hierarchy (:func:`closest_points_on_mesh`): time
    :math:`O(n\log n)` on typical meshes and memory linear in the input. Coordinates are
    scaled by a power of two before squaring, so the result is correct at any finite
    scale. Degenerate faces (zero area, repeated indices) count as segments.

    Parameters
    ----------
    A, B : ``(V, F)`` tuples, ``(k, 3)`` point arrays, or (``B`` only) an analytic surface
        with a ``closest_point`` method (:class:`ddg.Sphere`, :class:`ddg.Cylinder`, ...).
    per_edge : int
        Samples on the "sup" side, see above.
    surface_samples : (s, 3) array, optional
        Points on the analytic surface ``B`` for the direction :math:`\sup_{b\in B}\inf_a`
        (required when ``B`` is a surface).
    tol : float, optional
        Absolute tolerance (units of length) of the surface Hausdorff distance; both ``A``
        and ``B`` must be meshes.

    Returns
    -------
    float (units of length)

    Examples
    --------
    Two triangles in parallel planes, one shifted by 0.3 in its plane and 0.4 off it:

    >>> import numpy as np, ddg
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]); F = np.array([[0, 1, 2]])
    >>> round(ddg.hausdorff_distance((V, F), (V + [0.3, 0, 0.4], F)), 12)
    0.5
    """
    if hasattr(A, "closest_point"):
        raise ValueError("put the analytic surface second: hausdorff_distance(mesh, surface, ...)")
    if tol is not None:
        if not (_is_mesh(A) and _is_mesh(B)):
            raise ValueError("hausdorff_distance with tol needs two meshes (V, F)")
        if per_edge:
            raise ValueError("give either tol (surface distance) or per_edge (samples), not both")
        tol = float(tol)
        if not (np.isfinite(tol) and tol > 0):
            raise ValueError(f"tol must be a positive finite length, got {tol}")
        (VA, FA, _), (VB, FB, _) = as_mesh(*A), as_mesh(*B)
        e = _pow2_exponent(VA, VB)
        VA, VB = np.ldexp(VA, -e), np.ldexp(VB, -e)
        t = float(np.ldexp(tol, -e))
        tree_A, tree_B = _FaceTree(VA, FA), _FaceTree(VB, FB)
        low = max(float(tree_B.closest(VA)[2].max()), float(tree_A.closest(VB)[2].max()))
        low = _directed_surface(VA, FA, tree_B, t, low)
        d = _directed_surface(VB, FB, tree_A, t, low)
        return _scaled_back(d, e)
    if hasattr(B, "closest_point"):
        if surface_samples is None:
            raise ValueError("hausdorff_distance to an analytic surface needs surface_samples")
        S = as_vertices(surface_samples)
        if len(S) == 0 or (not _is_mesh(A) and len(as_vertices(A)) == 0):
            raise ValueError("hausdorff_distance: no points to measure from")
        return max(_one_sided(A, B, per_edge), _one_sided(S, A, per_edge))
    arrays = [(as_mesh(*X)[0] if _is_mesh(X) else as_vertices(X)) for X in (A, B)]
    for name, X in zip("AB", arrays):
        if len(X) == 0:
            raise ValueError(f"hausdorff_distance: {name} holds no points")
    e = _pow2_exponent(*arrays)
    d = max(_one_sided(A, B, per_edge, e), _one_sided(B, A, per_edge, e))
    return _scaled_back(d, e)


def _scaled_back(d: float, e: int) -> float:
    with np.errstate(over="ignore"):
        d = float(np.ldexp(d, e))
    if not np.isfinite(d):
        raise OverflowError("the Hausdorff distance exceeds the largest float64")
    return d


# --------------------------------------------------------------------------------------
# normals and the metric distortion tensor
# --------------------------------------------------------------------------------------

def normal_deviation(V, F, surface):
    r"""Angle between every face normal and the surface normal at the closest point of the
    face's centroid, radians in :math:`[0, \pi]`, ``(m,)``: :math:`\operatorname{atan2}(\lVert N\times
    n\rVert, N\cdot n)`, accurate at small angles too. ``max`` and area-weighted ``mean``
    measure normal convergence (Def. 3.11: :math:`\lVert N_n\circ\Phi_n - n\rVert_\infty \to 0`)."""
    V, F, _ = as_mesh(V, F)
    N = face_normals(V, F)
    c = V[F].mean(axis=1)
    n = surface.normal(surface.closest_point(c))
    # atan2(|N x n|, N . n): every digit at every angle; arccos of the dot product loses
    # them near 0 and pi, where its slope is infinite (cos(1e-9) rounds to 1)
    return np.arctan2(np.linalg.norm(np.cross(N, n), axis=1), np.einsum("fi,fi->f", N, n))


def _tangent_basis(n):
    """An orthonormal basis (k, 3, 2) of the plane orthogonal to each unit vector n."""
    a = np.where(np.abs(n[:, [0]]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    return np.stack([e1, e2], axis=2)


def geometric_splitting(V, F, surface, points=None):
    r"""The factors of Thm. 3.9 at one point per triangle (the centroid by default).

    For :math:`p_h` on triangle :math:`T` with closest point :math:`p` on :math:`S`, signed
    distance :math:`\phi = \langle p_h - p, n(p)\rangle` and shape operator :math:`S_p`:

    * :math:`P = \mathrm{Id} + \phi S_p` on :math:`T_pS` (eigenvalues :math:`1 + \phi\kappa_i`);
    * :math:`Q = CC^\top` with :math:`C = \Pi_{T_pS}|_T` the tangential projection from the
      triangle's plane (eigenvalues :math:`\langle n, N\rangle^2` and 1);

    and :math:`A = PQ^{-1}P` (eq. geometric-splitting).

    Returns
    -------
    dict with ``"P"``, ``"Q"``, ``"A"`` (m, 2, 2) in an orthonormal basis ``"basis"``
    (m, 3, 2) of :math:`T_pS`, ``"phi"`` (m,), ``"cos"`` (m,) :math:`\langle n, N\rangle`, and
    ``"C"`` (m, 2, 2) (columns: an orthonormal basis ``"triangle_basis"`` of the triangle).
    """
    V, F, _ = as_mesh(V, F)
    X = V[F]
    ph = X.mean(axis=1) if points is None else np.asarray(points, float)
    p = surface.closest_point(ph)
    n = surface.normal(p)
    phi = np.einsum("fi,fi->f", ph - p, n)
    Sp = surface.shape_operator(p)
    Bs = _tangent_basis(n)
    N = face_normals(V, F)
    Bt = _tangent_basis(N)
    I3 = np.eye(3)
    P = np.einsum("fia,fij,fjb->fab", Bs, I3 + phi[:, None, None] * Sp, Bs)
    C = np.einsum("fia,fib->fab", Bs, Bt)  # Pi restricted to T, in the two bases
    Q = C @ np.swapaxes(C, 1, 2)
    A = P @ np.linalg.solve(Q, P)
    return dict(P=P, Q=Q, A=A, C=C, basis=Bs, triangle_basis=Bt, phi=phi,
                cos=np.einsum("fi,fi->f", n, N))


def metric_distortion(V, F, surface, eps: float = 1e-6, points=None):
    r"""The metric distortion tensor :math:`A` of Def. 3.8, computed directly from the
    closest-point map: :math:`g_A(u, v) = \langle d\Phi\,u, d\Phi\,v\rangle` with
    :math:`\Phi = \Psi^{-1}` and :math:`d\Psi` by central differences of
    ``surface.closest_point`` along the triangle (step ``eps``), so
    :math:`A = (MM^\top)^{-1}` for the matrix :math:`M` of :math:`d\Psi` in orthonormal bases.

    Independent of :func:`geometric_splitting`, which it checks.

    Returns
    -------
    A : (m, 2, 2) float array in the basis ``geometric_splitting(...)["basis"]``.
    """
    V, F, _ = as_mesh(V, F)
    X = V[F]
    ph = X.mean(axis=1) if points is None else np.asarray(points, float)
    split = geometric_splitting(V, F, surface, points=ph)
    Bs, Bt = split["basis"], split["triangle_basis"]
    M = np.empty((len(ph), 2, 2))
    for b in range(2):
        t = Bt[:, :, b]
        d = (surface.closest_point(ph + eps * t) - surface.closest_point(ph - eps * t)) / (2 * eps)
        M[:, :, b] = np.einsum("fia,fi->fa", Bs, d)
    return np.linalg.inv(M @ np.swapaxes(M, 1, 2))



