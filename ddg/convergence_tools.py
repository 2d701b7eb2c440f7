r"""Tools for the chapter "Convergence of discrete geometry" (lecture 004 §3.3–3.4).

* :func:`triangle_quadrature` — symmetric quadrature rules on a triangle (degree 1, 2, 4);
* :func:`weak_mean_curvature_error` — the discrete :math:`H^{-1}` error of the weak mean
  curvature functional (Def. 3.14, Thm. 3.15–3.16);
* :func:`flip_edges` — flip a set of interior edges (a non-Delaunay triangulation of the same
  points);
* :func:`edge_ball_lengths` — the length :math:`\lVert E\cap B\rVert` of every edge inside a ball
  (the Cohen-Steiner–Morvan estimate, Thm. 3.20).

Conventions: this module follows lecture 004, :math:`\vec H = (\kappa_1 + \kappa_2)\,n =
-\Delta_S\,\mathrm{id}` — twice the book's :math:`H = (\kappa_1 + \kappa_2)/2` of
:func:`ddg.mean_curvature_normal`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from .convergence import geometric_splitting
from .mesh import Topology, as_mesh
from .operators import cotan_laplacian, mass_matrix

__all__ = [
    "edge_ball_lengths",
    "flip_edges",
    "triangle_quadrature",
    "weak_mean_curvature_error",
]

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
        ``principal_curvatures`` (:class:`ddg.Sphere`, :class:`ddg.Torus`, ...)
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
    >>> e = weak_mean_curvature_error(V, F, ddg.Sphere())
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


def flip_edges(F, edges, n_vertices: int | None = None, strict: bool = True) -> np.ndarray:
    r"""Flip interior edges: the two triangles :math:`(i, j, k)` and :math:`(j, i, l)` on the edge
    :math:`ij` become :math:`(i, l, k)` and :math:`(l, j, k)` (orientation kept).

    Parameters
    ----------
    F : (m, 3) int array_like
    edges : (e, 2) int array_like
        Vertex pairs of interior edges; no two of them may lie on a common triangle (an
        independent set), so they can be flipped at once.
    n_vertices : int, optional
    strict : bool
        True (default): raise on an edge that cannot be flipped. False: skip it.

    Returns
    -------
    F_new : (m, 3) int array, the same points triangulated differently.

    Raises
    ------
    ValueError
        If an edge is not an interior edge, two edges share a triangle, or the flipped edge
        ``kl`` already exists.

    Examples
    --------
    >>> import numpy as np
    >>> F = np.array([[0, 1, 2], [1, 0, 3]])
    >>> flip_edges(F, [[0, 1]]).tolist()
    [[0, 3, 2], [3, 1, 2]]
    """
    F = np.array(F, dtype=np.int64)
    topo = Topology(F.copy(), n_vertices)
    E = np.sort(np.atleast_2d(np.asarray(edges, dtype=np.int64)), axis=1)
    index = {tuple(e): k for k, e in enumerate(np.sort(topo.edges, axis=1))}
    existing = set(index)
    used = np.zeros(len(F), dtype=bool)
    for a, b in E:
        k = index.get((a, b))
        if k is None:
            raise ValueError(f"({a}, {b}) is not an edge of the mesh")
        f0, f1 = topo.edge_faces[k]
        if f0 < 0 or f1 < 0:
            if not strict:
                continue
            raise ValueError(f"edge ({a}, {b}) is a boundary edge and cannot be flipped")
        if used[f0] or used[f1]:
            if not strict:
                continue
            raise ValueError(f"edge ({a}, {b}) shares a triangle with another edge to flip")
        # orient: f0 = (i, j, k) cyclically, i -> j the edge's direction in f0
        t = list(F[f0])
        s = t.index(a)
        i, j, kk = (a, b, t[(s + 2) % 3]) if t[(s + 1) % 3] == b else (b, a, t[(s + 1) % 3])
        l = int(np.setdiff1d(F[f1], [i, j])[0])
        if tuple(sorted((kk, l))) in existing:
            if not strict:
                continue
            raise ValueError(f"flipping ({a}, {b}) would duplicate the edge ({kk}, {l})")
        existing.add(tuple(sorted((kk, l))))
        used[[f0, f1]] = True
        F[f0], F[f1] = [i, l, kk], [l, j, kk]
    return F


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
