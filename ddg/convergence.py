r"""Distances between meshes and surfaces and the quantities of convergence theory
(chapter "Convergence of discrete geometry", lecture 004 §3.3–3.4).

* the Hausdorff distance (Def. 3.10) between meshes, point sets, and a mesh and an
  analytic surface (any object with ``closest_point``, e.g. :class:`ddg.ExactSphere`): from
  vertices (libigl's ``hausdorff``), from samples, or between the surfaces to a tolerance,
  with the point-to-mesh queries of :func:`ddg.closest_points_on_mesh`;
* normal deviation between a mesh and a surface;
* for a mesh that is a normal graph over a smooth surface (Def. 3.7): the metric distortion
  tensor :math:`A` (Def. 3.8) and the factors :math:`P, Q` of the geometric splitting
  :math:`A = PQ^{-1}P` (Thm. 3.9), per triangle;
* the closed-form area and Hausdorff distance of the Schwarz lantern;
* symmetric quadrature rules on a triangle (degree 1, 2, 4) and the discrete :math:`H^{-1}`
  error of the weak mean curvature functional (Def. 3.14, Thm. 3.15–3.16);
* the length :math:`\lVert E\cap B\rVert` of every edge inside a ball (the
  Cohen-Steiner–Morvan estimate, Thm. 3.20).

Conventions: :func:`weak_mean_curvature_error` follows lecture 004,
:math:`\vec H = (\kappa_1 + \kappa_2)\,n = -\Delta_S\,\mathrm{id}` — twice the book's
:math:`H = (\kappa_1 + \kappa_2)/2` of :func:`ddg.mean_curvature_normal` (its docstring
says where the factor enters).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from .geometry import _FaceTree, _pow2_exponent, face_normals
from .laplacians import cotan_laplacian, mass_matrix
from .mesh import as_mesh, as_vertices

__all__ = [
    "edge_ball_lengths",
    "geometric_splitting",
    "hausdorff_distance",
    "lantern_area",
    "lantern_hausdorff_distance",
    "mesh_samples",
    "metric_distortion",
    "normal_deviation",
    "triangle_quadrature",
    "weak_mean_curvature_error",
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
        with a ``closest_point`` method (:class:`ddg.ExactSphere`, :class:`ddg.ExactCylinder`, ...).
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


_RULES = {
    1: (np.array([[1 / 3, 1 / 3, 1 / 3]]), np.array([1.0])),
    2: (np.array([[2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3]]),
        np.full(3, 1 / 3)),
}


_a, _b = 0.445948490915965, 0.091576213509771


_wa, _wb = 0.223381589678011, 0.109951743655322


_RULES[4] = (np.array([[1 - 2 * _a, _a, _a], [_a, 1 - 2 * _a, _a], [_a, _a, 1 - 2 * _a],
                       [1 - 2 * _b, _b, _b], [_b, 1 - 2 * _b, _b], [_b, _b, 1 - 2 * _b]]),
             np.array([_wa, _wa, _wa, _wb, _wb, _wb]))


def triangle_quadrature(degree: int = 4):
    r"""A symmetric quadrature rule on a triangle, exact for polynomials of the given degree.

    Parameters
    ----------
    degree : {1, 2, 4}
        1: the centroid; 2: the three points :math:`(2/3, 1/6, 1/6)`; 4: Dunavant's six-point
        rule.

    Returns
    -------
    lam : (q, 3) float array
        Barycentric coordinates of the nodes.
    w : (q,) float array
        Weights, summing to 1 (multiply by the triangle's area).

    Examples
    --------
    >>> lam, w = triangle_quadrature(4)
    >>> lam.shape, round(float(w.sum()), 12)
    ((6, 3), 1.0)
    """
    if degree not in _RULES:
        raise ValueError(f"degree must be one of {sorted(_RULES)}, got {degree!r}")
    lam, w = _RULES[degree]
    w = w / w.sum()
    return lam.copy(), w.copy()


def weak_mean_curvature_error(V, F, surface, *, degree: int = 4, dirichlet=None) -> dict:
    r"""Discrete :math:`H^{-1}` error of the weak mean curvature functional (Thm. 3.16).

    Lecture 004's convention :math:`\vec H = (\kappa_1 + \kappa_2)\,n = -\Delta_S\mathrm{id}`.
    For every hat function :math:`\varphi_i` of the mesh (Thm. 3.15)

    .. math::

       \langle\vec H_h|\varphi_i\rangle = -\tfrac12\sum_j(\cot\alpha_{ij} + \cot\beta_{ij})
       (x_j - x_i) = -(L_w x)_i,

    with :math:`L_w` the cotan matrix of :func:`ddg.cotan_laplacian` (entries
    :math:`\tfrac12(\cot\alpha + \cot\beta)`; the book's :math:`H = (\kappa_1+\kappa_2)/2` gives
    :math:`-\tfrac12 L_w x`), and

    .. math::

       \langle\vec H|\varphi_i\rangle = \int_S (\kappa_1 + \kappa_2)\,n\;\varphi_i\circ\Phi\,da_S
       = \int_{M_h} (\kappa_1 + \kappa_2)(\Psi x)\, n(\Psi x)\,\varphi_i(x)\,
         \frac{da_h}{\sqrt{\det A(\Psi x)}},

    pulled back to the mesh by the closest-point map :math:`\Psi`, with the area element
    :math:`da_S = da_h/\sqrt{\det A}` of the metric distortion tensor,
    :math:`\det A = \prod_i(1 + \phi\kappa_i)^2/\langle n, N\rangle^2` (Thm. 3.9). The integral is
    computed triangle by triangle with :func:`triangle_quadrature` of the given ``degree``
    (default 4, six nodes per triangle; the integrand is smooth on each triangle, so the
    quadrature error is :math:`O(h^{\mathrm{degree}+1})` per unit area).

    With :math:`f_i = \langle\vec H - \vec H_h|\varphi_i\rangle\in\mathbb R^3` the returned norm
    is the dual norm on the finite element space :math:`V_h` (hat functions of the free
    vertices), with the :math:`H^1` norm :math:`\lVert u\rVert_{H^1}^2 = u^\top(K + M)u`:

    .. math::

       \lVert\vec H - \vec H_h\rVert_{-1,h}
       = \sup_{u\in V_h^3}\frac{\langle\vec H - \vec H_h|u\rangle}{\lVert u\rVert_{H^1}}
       = \Bigl(\sum_{c=1}^3 f_c^\top (K + M)^{-1} f_c\Bigr)^{1/2},

    :math:`K = -L_w` the P1 stiffness and :math:`M` the full (consistent) mass matrix, both on
    the mesh (whose metric is uniformly equivalent to that of :math:`S` for a normal graph).

    Parameters
    ----------
    V, F : the mesh, a normal graph over ``surface``
    surface : an analytic surface with ``closest_point``, ``normal``, ``shape_operator`` and
        ``principal_curvatures`` (:class:`ddg.ExactSphere`, :class:`ddg.ExactTorus`, ...)
    degree : {1, 2, 4}
        Quadrature degree.
    dirichlet : (n,) bool array, optional
        Vertices whose hat functions are left out (default: the boundary vertices, so that
        :math:`V_h \subset H^1_0`; none on a closed mesh).

    Returns
    -------
    dict with ``"norm"`` (float, length), ``"f"`` (n, 3) the residual functional (zero rows at
    the ``dirichlet`` vertices), ``"H"`` (n, 3) :math:`\langle\vec H|\varphi_i\rangle`, ``"Hh"``
    (n, 3) :math:`\langle\vec H_h|\varphi_i\rangle`, ``"free"`` (n,) bool.

    Raises
    ------
    ValueError
        If the mesh is not a normal graph at a quadrature node (:math:`\langle n, N\rangle \le 0`
        or :math:`1 + \phi\kappa_i \le 0`), or on an unknown ``degree``.

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.icosphere(3)
    >>> e = weak_mean_curvature_error(V, F, ddg.ExactSphere())
    >>> 0 < e["norm"] < 0.02
    True
    """
    V, F, topo = as_mesh(V, F, need_topology=True)
    lam, w = triangle_quadrature(degree)
    X = V[F]
    area = 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    H = np.zeros((len(V), 3))
    for q in range(len(w)):
        x = np.einsum("c,fcd->fd", lam[q], X)
        split = geometric_splitting(V, F, surface, points=x)
        p = surface.closest_point(x)
        k1, k2 = surface.principal_curvatures(p)
        cos, phi = split["cos"], split["phi"]
        j1, j2 = 1 + phi * k1, 1 + phi * k2
        if (cos <= 0).any() or (j1 <= 0).any() or (j2 <= 0).any():
            raise ValueError("the mesh is not a normal graph over the surface at some "
                             "quadrature node (<n, N> <= 0 or 1 + phi kappa <= 0)")
        jac = np.abs(cos) / (j1 * j2)  # da_S / da_h = 1 / sqrt(det A)
        val = ((k1 + k2) * jac * w[q] * area)[:, None] * surface.normal(p)
        for c in range(3):
            np.add.at(H, F[:, c], lam[q, c] * val)
    L = cotan_laplacian(V, F)
    Hh = -(L @ V)
    if dirichlet is None:
        free = ~topo.is_boundary_vertex
    else:
        dirichlet = np.asarray(dirichlet, dtype=bool)
        if dirichlet.shape != (len(V),):
            raise ValueError(f"dirichlet must have shape {(len(V),)}, got {dirichlet.shape}")
        free = ~dirichlet
    f = np.where(free[:, None], H - Hh, 0.0)
    K = (-L + mass_matrix(V, F, "full")).tocsc()
    idx = np.flatnonzero(free)
    Kff = K[idx][:, idx]
    sol = spla.splu(Kff.tocsc()).solve(f[idx])
    norm = float(np.sqrt(max(np.einsum("ic,ic->", f[idx], sol), 0.0)))
    return dict(norm=norm, f=f, H=H, Hh=Hh, free=free)


def edge_ball_lengths(V, edges, center, radius: float) -> np.ndarray:
    r"""Length :math:`\lVert E\cap B\rVert` of every segment inside the closed ball
    :math:`B = \{x : \lVert x - c\rVert \le \rho\}`.

    Parameters
    ----------
    V : (n, 3) array_like
    edges : (e, 2) int array_like
    center : (3,) array_like
    radius : float, > 0

    Returns
    -------
    (e,) float array

    Examples
    --------
    >>> import numpy as np
    >>> V = np.array([[-2.0, 0, 0], [2, 0, 0], [0, 0.6, 0], [0, 0.6, 1]])
    >>> edge_ball_lengths(V, [[0, 1], [2, 3]], [0, 0, 0], 1.0).round(6).tolist()
    [2.0, 0.8]
    """
    if not radius > 0:
        raise ValueError(f"radius must be positive, got {radius!r}")
    V = np.asarray(V, dtype=float)
    E = np.asarray(edges, dtype=np.int64)
    c = np.asarray(center, dtype=float)
    a, d = V[E[:, 0]] - c, V[E[:, 1]] - V[E[:, 0]]
    A = np.einsum("ei,ei->e", d, d)
    B = 2 * np.einsum("ei,ei->e", a, d)
    C = np.einsum("ei,ei->e", a, a) - radius**2
    disc = B * B - 4 * A * C
    out = np.zeros(len(E))
    ok = (disc > 0) & (A > 0)
    sq = np.sqrt(np.where(ok, disc, 0.0))
    t0 = np.clip((-B - sq) / (2 * np.where(ok, A, 1.0)), 0, 1)
    t1 = np.clip((-B + sq) / (2 * np.where(ok, A, 1.0)), 0, 1)
    out[ok] = ((t1 - t0) * np.sqrt(A))[ok]
    return out
