r"""Distances between meshes and surfaces and the quantities of convergence theory
(chapter "Convergence of discrete geometry", lecture 004 §3.3).

* exact point–triangle distances (Ericson's region test) and point-to-mesh distances
  accelerated with a :class:`scipy.spatial.cKDTree` over face centroids;
* the Hausdorff distance (Def. 3.10) between meshes, point sets, and a mesh and an
  analytic surface (any object with ``closest_point``, e.g. :class:`ddg.Sphere`);
* normal deviation between a mesh and a surface;
* for a mesh that is a normal graph over a smooth surface (Def. 3.7): the metric distortion
  tensor :math:`A` (Def. 3.8) and the factors :math:`P, Q` of the geometric splitting
  :math:`A = PQ^{-1}P` (Thm. 3.9), per triangle;
* the closed-form area of the Schwarz lantern.
"""

from __future__ import annotations

import numpy as np

from .geometry import _mesh, face_normals
from .mesh import as_vertices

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
    """Closest point of triangle ``(A[k], B[k], C[k])`` to ``P[k]``, for every ``k``.

    Ericson's region test (Real-Time Collision Detection, §5.1.5): the closest point lies in
    one of seven Voronoi regions of the triangle (three vertices, three edges, the face).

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
        denom = 1.0 / (va + vb + vc)
    Q = A + ab * (vb * denom)[:, None] + ac * (vc * denom)[:, None]  # inside the face
    regions = [
        (d1 <= 0) & (d2 <= 0), (d3 >= 0) & (d4 <= d3), (vc <= 0) & (d1 >= 0) & (d3 <= 0),
        (d6 >= 0) & (d5 <= d6), (vb <= 0) & (d2 >= 0) & (d6 <= 0),
        (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0),
    ]
    points = [A, B, A + ab * v_ab[:, None], C, A + ac * w_ac[:, None], B + (C - B) * w_bc[:, None]]
    done = np.zeros(len(P), dtype=bool)
    for mask, pts in zip(regions, points):
        take = mask & ~done
        Q[take] = pts[take]
        done |= take
    return Q


def closest_points_on_mesh(P, V, F, chunk: int = 65536):
    """Exact closest points of the surface ``(V, F)`` to the points ``P``.

    A KD-tree over face centroids gives an upper bound :math:`d_0` (the exact distance to the
    face of the nearest centroid); every face whose centroid lies within :math:`d_0 + r_{\\max}`
    (:math:`r_{\\max}` the largest centroid-to-corner distance) is tested exactly.

    Returns
    -------
    Q : (k, 3) float array, closest points
    face : (k,) int array, the face each one lies on
    dist : (k,) float array
    """
    from scipy.spatial import cKDTree

    V, F, _ = _mesh(V, F)
    P = as_vertices(P)
    X = V[F]
    cen = X.mean(axis=1)
    rmax = np.linalg.norm(X - cen[:, None], axis=2).max()
    tree = cKDTree(cen)
    Q = np.empty_like(P)
    face = np.empty(len(P), dtype=np.int64)
    dist = np.empty(len(P))
    for lo in range(0, len(P), chunk):
        p = P[lo:lo + chunk]
        _, f0 = tree.query(p)
        q0 = point_triangle_closest(p, X[f0, 0], X[f0, 1], X[f0, 2])
        d0 = np.linalg.norm(q0 - p, axis=1)
        cand = tree.query_ball_point(p, d0 + rmax + 1e-12)
        lens = np.fromiter((len(c) for c in cand), dtype=np.int64, count=len(cand))
        pi = np.repeat(np.arange(len(p)), lens)
        fi = np.fromiter((f for c in cand for f in c), dtype=np.int64, count=int(lens.sum()))
        q = point_triangle_closest(p[pi], X[fi, 0], X[fi, 1], X[fi, 2])
        d = np.linalg.norm(q - p[pi], axis=1)
        # minimum per point: sort by (point, distance)
        order = np.lexsort((d, pi))
        first = np.ones(order.size, dtype=bool)
        first[1:] = pi[order][1:] != pi[order][:-1]
        best = order[first]
        Q[lo:lo + chunk] = q[best]
        face[lo:lo + chunk] = fi[best]
        dist[lo:lo + chunk] = d[best]
    return Q, face, dist


def mesh_samples(V, F, per_edge: int = 0) -> np.ndarray:
    """Points on the mesh: the vertices and, with ``per_edge = k > 0``, the points of the
    ``k``-fold regular barycentric subdivision of every face (edges included), ``(s, 3)``.

    The sampling option for Hausdorff distances: the distance from the samples is a lower
    bound of the one-sided distance from the whole surface, converging as ``k`` grows.
    """
    V, F, _ = _mesh(V, F)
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


def _one_sided(A, B, per_edge: int) -> float:
    """sup over (samples of) A of the distance to B."""
    P = mesh_samples(*A, per_edge=per_edge) if _is_mesh(A) else as_vertices(A)
    if _is_mesh(B):
        return float(closest_points_on_mesh(P, *B)[2].max())
    if hasattr(B, "closest_point"):
        return float(np.linalg.norm(P - B.closest_point(P), axis=1).max())
    from scipy.spatial import cKDTree

    return float(cKDTree(as_vertices(B)).query(P)[0].max())


def hausdorff_distance(A, B, *, per_edge: int = 0, surface_samples=None) -> float:
    r"""Hausdorff distance :math:`d_H(A, B) = \max\{\sup_{a}\inf_{b} d, \sup_{b}\inf_{a} d\}`
    (lecture 004, Def. 3.10).

    Parameters
    ----------
    A, B : ``(V, F)`` tuples, ``(k, 3)`` point arrays, or (``B`` only) an analytic surface
        with a ``closest_point`` method (:class:`ddg.Sphere`, :class:`ddg.Cylinder`, ...).
    per_edge : int
        Sampling of meshes on the "sup" side: vertices only (0, exact for point sets and for
        convex configurations whose farthest points are vertices) or ``k`` extra points per
        edge of a regular subdivision of every face (see :func:`mesh_samples`). Distances
        *to* a mesh are always exact point–triangle distances.
    surface_samples : (s, 3) array, optional
        Points on the analytic surface ``B`` for the direction :math:`\sup_{b\in B}\inf_a`
        (required when ``B`` is a surface).

    Returns
    -------
    float (units of length)
    """
    if hasattr(A, "closest_point"):
        raise ValueError("put the analytic surface second: hausdorff_distance(mesh, surface, ...)")
    d_ab = _one_sided(A, B, per_edge)
    if hasattr(B, "closest_point"):
        if surface_samples is None:
            raise ValueError("hausdorff_distance to an analytic surface needs surface_samples")
        S = as_vertices(surface_samples)
        d_ba = _one_sided(S, A, per_edge)
    else:
        d_ba = _one_sided(B, A, per_edge)
    return max(d_ab, d_ba)


# --------------------------------------------------------------------------------------
# normals and the metric distortion tensor
# --------------------------------------------------------------------------------------

def normal_deviation(V, F, surface):
    r"""Angle between every face normal and the surface normal at the closest point of the
    face's centroid, radians, ``(m,)``. ``max`` and area-weighted ``mean`` measure normal
    convergence (Def. 3.11: :math:`\lVert N_n\circ\Phi_n - n\rVert_\infty \to 0`)."""
    V, F, _ = _mesh(V, F)
    N = face_normals(V, F)
    c = V[F].mean(axis=1)
    n = surface.normal(surface.closest_point(c))
    return np.arccos(np.clip(np.einsum("fi,fi->f", N, n), -1.0, 1.0))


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
    V, F, _ = _mesh(V, F)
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
    V, F, _ = _mesh(V, F)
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



