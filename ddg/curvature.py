r"""Discrete curvatures of curves and triangle meshes (chapter "Discrete curvatures").

Curves: turning angles and curvature of polygons. Surfaces, vertex-based (lectures 000–003):
angle defect and Gauss–Bonnet, the cotan mean curvature normal,
:math:`\kappa = H \pm \sqrt{H^2 - K}`. Edge- and face-based (lectures 000 and 004 §3.4):
edge and vertex curvature tensors, the mean curvature of Steiner's tube formula and the offset
volumes it comes from, the Crouzeix–Raviart mean curvature, the triangle-averaged and edge
shape operators.

Conventions (chapter "Notation and conventions")
------------------------------------------------
* Faces are counter-clockwise seen from outside; principal curvatures are positive where the
  surface bends away from its normal (convex with outward normals): the unit sphere has
  :math:`\kappa_1 = \kappa_2 = 1`.
* :math:`H = (\kappa_1 + \kappa_2)/2` and :math:`\Delta x = -2Hn`, the book's normalization,
  in **every** function of this module. Lecture 004 writes :math:`H = \kappa_1 + \kappa_2`;
  its edge measure :math:`(\Theta_E - \pi)\lVert E\rVert`, its Crouzeix–Raviart vector
  :math:`-2\cos(\Theta_E/2)\lVert E\rVert N_E` and its :math:`\operatorname{tr} S_f` are
  therefore *twice* :func:`steiner_edge_mean_curvature`,
  :func:`crouzeix_raviart_mean_curvature` and :func:`shape_operator_mean_curvature` (each
  docstring repeats this).
* The bending angle of an interior edge is the signed dihedral angle
  :math:`\varphi_E \in (-\pi, \pi]` of :func:`ddg.dihedral_angles` (positive on ridges);
  lecture 004's angle is :math:`\Theta_E = \pi + \varphi_E`, lecture 000's is
  :math:`\beta(e) = \varphi_e`. Boundary edges do not bend: :math:`\varphi_E = 0`.
* *Integrated* quantities (``angle_defect``, ``mean_curvature_normal(...,
  integrated=True)``, ``steiner_edge_mean_curvature``) belong to an element as a whole
  (units: radians, length); *pointwise* ones (``gaussian_curvature``,
  ``cotan_mean_curvature``) are divided by an area (units 1/length², 1/length).

The mean curvatures, by what they are computed from
---------------------------------------------------
==========================================  ==========  =========================================
function                                    lives on    from
==========================================  ==========  =========================================
``mean_curvature_normal``                   vertices    the cotan Laplacian of the positions, :math:`-\tfrac12\Delta x`
``cotan_mean_curvature``                    vertices    its length, signed by the vertex normal
``steiner_edge_mean_curvature``             edges       :math:`\tfrac12\varphi_E\lVert E\rVert` (Steiner's tube formula)
``steiner_vertex_mean_curvature``           vertices    the same measure averaged over vertex cells
``shape_operator_mean_curvature``           faces       :math:`\tfrac12\operatorname{tr}S_f` (triangle shape operator)
``crouzeix_raviart_mean_curvature``         edges       :math:`HN` from the Crouzeix–Raviart Laplacian
==========================================  ==========  =========================================

Other functions
---------------
==========================================  =====================================================
``curve_turning_angles``, ``curve_curvature``  polygons
``angle_defect``, ``gaussian_curvature``    :math:`2\pi - \sum\theta`, and divided by the vertex area
``boundary_geodesic_curvature``             :math:`\pi - \sum\theta` at boundary vertices
``principal_curvatures``                    :math:`H \pm \sqrt{H^2 - K}` at vertices
``edge_normals``                            angle-bisecting unit normals of the edges
``edge_curvature_tensors``                  :math:`\beta(e)\,\hat w_e\hat w_e^{\mathsf T}` (lecture 000)
``vertex_curvature_tensors``                Cohen-Steiner–Morvan vertex tensors
``principal_curvatures_from_tensors``       :math:`\kappa_{\min}, \kappa_{\max}` and directions
``edge_shape_operators``                    :math:`S_E = -2\cos(\Theta_E/2)\,\hat w_E\hat w_E^{\mathsf T}` (lecture 004)
``triangle_shape_operators``                :math:`S_f = G_f^{-1}H_f` (lecture 004)
``offset_volume_convex_polytope``           Steiner's polynomial of a convex polytope
``offset_volume_bounds``                    enclosure of the offset volume (Minkowski hulls)
``offset_volume_monte_carlo``               Monte Carlo estimate of the offset volume
==========================================  =====================================================
"""

from __future__ import annotations

import numpy as np

from .errors import MeshError
from .geometry import (
    closest_points_on_mesh,
    corner_angles,
    dihedral_angles,
    enclosed_volume,
    face_areas,
    face_edge_lengths,
    face_edge_vectors,
    face_normals,
    vertex_areas,
    vertex_normals,
)
from .laplacians import cotan_laplacian
from .mesh import _listing, _unscale, as_mesh, as_scaled_mesh

__all__ = [
    "angle_defect",
    "boundary_geodesic_curvature",
    "cotan_mean_curvature",
    "crouzeix_raviart_mean_curvature",
    "curve_curvature",
    "curve_turning_angles",
    "edge_curvature_tensors",
    "edge_normals",
    "edge_shape_operators",
    "gaussian_curvature",
    "mean_curvature_normal",
    "offset_volume_bounds",
    "offset_volume_convex_polytope",
    "offset_volume_monte_carlo",
    "principal_curvatures",
    "principal_curvatures_from_tensors",
    "shape_operator_mean_curvature",
    "steiner_edge_mean_curvature",
    "steiner_vertex_mean_curvature",
    "triangle_shape_operators",
    "vertex_curvature_tensors",
]


# --------------------------------------------------------------------------------------
# curves
# --------------------------------------------------------------------------------------

def _curve(P, closed: bool):
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[1] not in (2, 3):
        raise ValueError(f"a curve is an array of shape (k, 2) or (k, 3), got {P.shape}")
    if len(P) < 3:  # a closed polygon needs a triangle, an open one an interior vertex
        raise ValueError("a curve needs at least 3 points")
    if not np.isfinite(P).all():
        raise ValueError("curve points must be finite")
    E = (np.roll(P, -1, axis=0) - P) if closed else np.diff(P, axis=0)
    L = np.linalg.norm(E, axis=1)
    if not (L > 0).all():
        raise ValueError(f"repeated consecutive points at {_listing(np.flatnonzero(L == 0))}")
    return P, E, L


def curve_turning_angles(P, closed: bool = True) -> np.ndarray:
    r"""Turning angle :math:`\angle(t_{i-1}, t_i)` of a polygon at each vertex (lecture 000).

    Parameters
    ----------
    P : (k, 2) or (k, 3) array_like
        The vertices in order.
    closed : bool
        A closed polygon (edge from the last vertex back to the first) or an open one.

    Returns
    -------
    theta : (k,) or (k - 2,) float array
        For planar curves (``(k, 2)``) the *signed* angle in :math:`(-\pi, \pi]`, positive
        when turning left (counter-clockwise); for space curves the unsigned angle in
        :math:`[0, \pi]`. Open curves have no turning angle at their two end points.
    """
    P, E, _ = _curve(P, closed)
    a = np.roll(E, 1, axis=0) if closed else E[:-1]
    b = E if closed else E[1:]
    dot = np.einsum("ki,ki->k", a, b)
    if P.shape[1] == 2:
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        return np.arctan2(cross, dot)
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), dot)


def curve_curvature(P, closed: bool = True) -> np.ndarray:
    r"""Pointwise curvature of a polygon: turning angle over the dual arc length.

    :math:`\kappa_i = \dfrac{\angle(t_{i-1}, t_i)}{\tfrac12(\lVert x_i - x_{i-1}\rVert + \lVert x_{i+1} - x_i\rVert)}`,
    the change of the tangent angle divided by the arc length between the edge midpoints
    around :math:`x_i` (lecture 000), eq. (curve-curvature). Signed for planar curves.

    Returns
    -------
    kappa : (k,) or (k - 2,) float array (units 1/length)
    """
    P, E, L = _curve(P, closed)
    theta = curve_turning_angles(P, closed)
    if closed:
        dual = 0.5 * (np.roll(L, 1) + L)
    else:
        dual = 0.5 * (L[:-1] + L[1:])
    return theta / dual


# --------------------------------------------------------------------------------------
# Gaussian curvature: angle defect
# --------------------------------------------------------------------------------------

def _angle_sums(V, F):
    """Sum of the corner angles at every vertex, shape (n,)."""
    V, Fa, _, _ = as_scaled_mesh(V, F, connectivity=True)
    theta = corner_angles(V, Fa)
    return np.bincount(Fa.reshape(-1), weights=theta.reshape(-1), minlength=len(V))


def angle_defect(V, F) -> np.ndarray:
    r"""The angle defect :math:`\Omega_v = 2\pi - \sum_{T\ni v}\theta_v^T` of every vertex.

    The *integrated* Gaussian curvature of a vertex's cell (lecture 003), eq.
    (angle-defect). Discrete Gauss–Bonnet holds exactly: on a closed mesh
    :math:`\sum_v \Omega_v = 2\pi\chi`. At boundary vertices this value is *not* a
    curvature (the cell is a half-disk); use :func:`boundary_geodesic_curvature` there:
    :math:`\sum_{v\ \mathrm{interior}}\Omega_v + \sum_{v\ \mathrm{boundary}} k_g(v) = 2\pi\chi`.

    Returns
    -------
    Omega : (n,) float array, radians. Same as ``igl.gaussian_curvature``.

    Raises
    ------
    MeshError
        If ``F`` is not an oriented manifold mesh using every vertex: at a vertex with two
        fans of faces :math:`2\pi - \sum\theta` is no curvature (validation policy of
        :mod:`ddg.mesh`).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.icosahedron()
    >>> bool(np.isclose(ddg.angle_defect(V, F).sum(), 4 * np.pi))
    True
    """
    return 2 * np.pi - _angle_sums(V, F)


def boundary_geodesic_curvature(V, F) -> np.ndarray:
    r"""Integrated geodesic curvature :math:`k_g(v) = \pi - \sum_{T\ni v}\theta_v^T` of the
    boundary at every boundary vertex (the turning angle of the boundary polygon within the
    surface), zero at interior vertices. Radians, shape ``(n,)``."""
    V, _, topo = as_mesh(V, F, need_topology=True)
    return np.where(topo.is_boundary_vertex, np.pi - _angle_sums(V, topo), 0.0)


def _positive_areas(V, F, mass):
    A = vertex_areas(V, F, mass)
    if not (A > 0).all():
        raise MeshError(f"non-positive {mass} vertex areas at vertices {_listing(np.flatnonzero(A <= 0))}")
    return A


def gaussian_curvature(V, F, mass: str = "mixed") -> np.ndarray:
    r"""Pointwise Gaussian curvature :math:`K_v = \Omega_v / A_v` (lecture 003).

    Parameters
    ----------
    mass : {"mixed", "barycentric", "voronoi"}
        The vertex area :math:`A_v`.

    Returns
    -------
    K : (n,) float array (1/length²); at boundary vertices see :func:`angle_defect`.
    """
    V, F, topo, e = as_scaled_mesh(V, F)
    F = topo if topo is not None else F
    return _unscale(angle_defect(V, F) / _positive_areas(V, F, mass), -2, e, "the Gaussian curvature")


# --------------------------------------------------------------------------------------
# mean curvature: the cotan Laplacian of the position
# --------------------------------------------------------------------------------------

def mean_curvature_normal(V, F, mass: str = "mixed", integrated: bool = False) -> np.ndarray:
    r"""The mean curvature vector :math:`Hn = -\tfrac12\Delta x` at every vertex.

    Parameters
    ----------
    mass : {"mixed", "barycentric", "voronoi"}
        Vertex areas of the pointwise version.
    integrated : bool
        False (default): pointwise, :math:`-\tfrac12 M^{-1}L_w x`
        (:math:`= \frac{1}{4A_i}\sum_j(\cot\alpha_{ij}+\cot\beta_{ij})(x_i - x_j)`), units
        1/length. True: integrated over the vertex's cell, :math:`-\tfrac12 L_w x`, units
        length — the gradient of the surface area with respect to :math:`x_i`, halved.

    Returns
    -------
    Hn : (n, 3) float array
        Points along the outward normal where the surface is convex (sphere: :math:`Hn = n/r`).
        At boundary vertices it also contains the boundary's pull (not a curvature).
    """
    V, Fa, topo, e = as_scaled_mesh(V, F)
    F = topo if topo is not None else Fa
    Hn = cotan_laplacian(V, F) @ V
    Hn *= -0.5
    if integrated:
        return _unscale(Hn, 1, e, "the integrated mean curvature normal")
    return _unscale(Hn / _positive_areas(V, F, mass)[:, None], -1, e, "the mean curvature normal")


def cotan_mean_curvature(V, F, mass: str = "mixed") -> np.ndarray:
    r"""Signed pointwise mean curvature :math:`H = \tfrac12\lVert\Delta x\rVert` with the sign of
    :math:`\langle Hn, n_v\rangle` (:math:`n_v` the angle-weighted vertex normal).

    Lecture 003 defines :math:`H(v_i) = \tfrac12\lVert\Delta_S x_i\rVert` (unsigned); the sign
    makes convex regions positive with outward normals. Units 1/length, shape ``(n,)``.
    """
    V, F, topo, e = as_scaled_mesh(V, F, connectivity=True)
    return _unscale(_signed_mean_curvature(V, F if topo is None else topo, mass), -1, e,
                    "the mean curvature")


def _signed_mean_curvature(V, topo, mass):
    """:func:`cotan_mean_curvature` of checked (rescaled) positions."""
    Hn = mean_curvature_normal(V, topo, mass)
    N = vertex_normals(V, topo, "angle")
    s = np.sign(np.einsum("vi,vi->v", Hn, N))
    return np.where(s < 0, -1.0, 1.0) * np.linalg.norm(Hn, axis=1)


_BOUNDARY_RULES = ("mask", "raise")


def principal_curvatures(V, F, mass: str = "mixed", clip: bool = False, *,
                         boundary: str = "mask", rtol: float = 1e-12, strict: bool = False):
    r"""Principal curvatures :math:`\kappa_{1,2} = H \mp \sqrt{H^2 - K}` from the discrete
    :math:`H` (:func:`cotan_mean_curvature`) and :math:`K` (:func:`gaussian_curvature`), lecture 003.

    The two discretizations are independent, so :math:`H^2 - K` can come out negative
    (most often where the surface is nearly umbilic, e.g. everywhere on a sphere mesh),
    where no real :math:`\kappa` exist.

    Parameters
    ----------
    mass : {"mixed", "barycentric", "voronoi"}
    clip : bool
        False (default): raise where :math:`H^2 - K` is negative beyond rounding (see
        ``rtol``). True: replace :math:`H^2 - K` by 0 wherever it is negative (both
        curvatures equal :math:`H` there), an explicit regularization.
    boundary : {"mask", "raise"}
        The angle defect of a boundary vertex is not a curvature (its cell is cut open), so
        this formula gives no principal curvatures there. ``"mask"`` (default): return
        masked arrays with the boundary vertices masked (their hidden data is NaN, so a
        conversion that drops the mask cannot pass for a curvature); on a closed mesh
        nothing is masked. ``"raise"``: a :class:`~ddg.MeshError` naming the boundary
        vertices, if there are any.
    rtol : float
        Rounding tolerance: at vertex :math:`v`, :math:`|H^2 - K| \le \mathrm{rtol}\,
        (H^2 + |K| + 1/A_v)` is rounding and counts as zero, in both directions (the
        square root would turn a rounding error :math:`\epsilon` into
        :math:`\sqrt\epsilon`). Here :math:`1/A_v` (:math:`A_v` the vertex area) is the
        local curvature scale, the curvature of a vertex whose angle defect is one radian.
        On exactly flat meshes rounding alone gives :math:`|H^2 - K|` of about
        :math:`10^{-15}` of that scale; the default ``1e-12`` leaves a wide margin and is
        far below the discretization errors of curved meshes.
    strict : bool
        True: no tolerance (``rtol = 0``), every negative :math:`H^2 - K` counts.

    Returns
    -------
    kappa_min, kappa_max : (n,) float masked arrays (1/length)
        ``kappa_min <= kappa_max``; the mask is ``Topology(F).is_boundary_vertex``.

    Raises
    ------
    MeshError
        Where :math:`H^2 - K` is negative beyond the tolerance and ``clip`` is False (the
        vertices are named), or at boundary vertices with ``boundary="raise"``.
    """
    if boundary not in _BOUNDARY_RULES:
        raise ValueError(f"boundary must be one of {_BOUNDARY_RULES}, got {boundary!r}")
    if not (isinstance(rtol, (int, float, np.integer, np.floating))
            and not isinstance(rtol, (bool, np.bool_)) and 0 <= rtol < np.inf):
        raise ValueError(f"rtol must be a finite number >= 0, got {rtol!r}")
    V, F, topo, e = as_scaled_mesh(V, F, need_topology=True)
    on_boundary = topo.is_boundary_vertex
    if boundary == "raise" and on_boundary.any():
        raise MeshError(f"no principal curvatures at the {int(on_boundary.sum())} boundary vertices "
                        f"{_listing(np.flatnonzero(on_boundary))} (their angle defect is not a "
                        "curvature); boundary='mask' returns them masked")
    H = _signed_mean_curvature(V, topo, mass)
    A = _positive_areas(V, topo, mass)
    K = angle_defect(V, topo) / A
    disc = H * H - K
    tol = 0.0 if strict else rtol * (H * H + np.abs(K) + 1.0 / A)
    negative = (disc < -tol) & ~on_boundary
    if not clip and negative.any():
        bad = np.flatnonzero(negative)
        raise MeshError(f"H^2 < K at {bad.size} vertices ({_listing(bad)}); min H^2 - K = "
                        f"{disc[bad].min():.3g}: pass clip=True to set kappa_1 = kappa_2 = H there")
    disc[np.abs(disc) <= tol] = 0.0  # rounding decides neither the sign nor sqrt(disc)
    r = np.sqrt(np.maximum(disc, 0.0))
    kmin, kmax = H - r, H + r
    kmin[on_boundary] = np.nan
    kmax[on_boundary] = np.nan
    kmin = _unscale(kmin, -1, e, "the principal curvatures")
    kmax = _unscale(kmax, -1, e, "the principal curvatures")
    mask = on_boundary.copy()
    return np.ma.masked_array(kmin, mask=mask), np.ma.masked_array(kmax, mask=mask.copy())


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------

def _edge_vectors(V, topo):
    e = topo.edges
    d = V[e[:, 1]] - V[e[:, 0]]
    return d, np.sqrt(np.einsum("ei,ei->e", d, d))


def _positive_vertex_areas(V, topo, mass):
    A = vertex_areas(V, topo, mass)
    if not (A > 0).all():
        raise MeshError(f"non-positive {mass} vertex areas at vertices {_listing(np.flatnonzero(A <= 0))}")
    return A


def _scatter_edges(topo, w):
    """``out[v] = sum of w[e] over the edges e at v`` (w of shape (n_e,) or (n_e, ...))."""
    n = topo.n_vertices
    e = topo.edges
    flat = w.reshape(len(w), -1)
    out = np.empty((n, flat.shape[1]))
    for d in range(flat.shape[1]):
        out[:, d] = (np.bincount(e[:, 0], flat[:, d], minlength=n)
                     + np.bincount(e[:, 1], flat[:, d], minlength=n))
    return out.reshape((n,) + w.shape[1:])


def _check_eps(eps) -> float:
    eps = float(eps)
    if not (np.isfinite(eps) and eps > 0):
        raise ValueError(f"the offset distance eps must be a positive finite number, got {eps!r}")
    return eps


# --------------------------------------------------------------------------------------
# edge normals and curvature tensors (lecture 000, Cohen-Steiner & Morvan)
# --------------------------------------------------------------------------------------

def edge_normals(V, F) -> np.ndarray:
    r"""Angle-bisecting unit normal of every edge (lecture 004, :math:`d_e = d_r = \tfrac12`).

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    N_E : (n_e, 3) float array
        :math:`N_E = (n_0 + n_1)/\lVert n_0 + n_1\rVert` for the normals of the two faces of
        the edge, in the order of ``Topology.edges``; on a boundary edge the normal of its
        face. Perpendicular to the edge, and at angle :math:`|\varphi_E|/2` to both faces.

    Raises
    ------
    MeshError
        On zero-area faces, and where :math:`n_0 + n_1 = 0` (a fold by :math:`\pi`; edges named).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.tetrahedron()
    >>> N = ddg.edge_normals(V, F)
    >>> bool(np.allclose(np.linalg.norm(N, axis=1), 1))
    True
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    Nf = face_normals(V, topo)
    ef = topo.edge_faces
    f0 = np.where(ef[:, 0] >= 0, ef[:, 0], ef[:, 1])
    f1 = np.where(ef[:, 1] >= 0, ef[:, 1], ef[:, 0])
    s = Nf[f0] + Nf[f1]
    norm = np.sqrt(np.einsum("ei,ei->e", s, s))
    if not (norm > 1e-12).all():
        bad = np.flatnonzero(norm <= 1e-12)
        raise MeshError(f"the edge normal is undefined where two faces fold onto each other: "
                        f"edges {_listing(topo.edges[bad])}")
    return s / norm[:, None]


def edge_curvature_tensors(V, F) -> np.ndarray:
    r"""Curvature tensor of every edge, lecture 000 (after Cohen-Steiner & Morvan 2003).

    .. math::

       C_e = \beta(e)\,\frac{(n_e \times e)(n_e \times e)^{\mathsf T}}{\lVert n_e \times e\rVert^2}
           = \beta(e)\,\hat w_e \hat w_e^{\mathsf T}, \qquad \text{eq. (dc-edge-tensor)},

    with :math:`\beta(e) = \varphi_e` the signed dihedral angle (positive on ridges) and
    :math:`n_e` the normalized average of the two face normals (:func:`edge_normals`).

    Returns
    -------
    C : (n_e, 3, 3) float array, symmetric
        Eigenvalues :math:`\beta(e)` with eigenvector :math:`\hat w_e = n_e \times \hat e`
        (*across* the edge, the direction in which the mesh bends) and 0 along
        :math:`\hat e` and :math:`n_e`. Units: radians — curvature integrated across the
        edge, per unit length along it. Zero on boundary edges.

    Notes
    -----
    Cohen-Steiner and Morvan write :math:`\beta(e)\,\hat e\hat e^{\mathsf T}` instead; its
    eigenvector for the eigenvalue :math:`\beta` is *along* the edge, so the principal
    directions of their vertex tensors are swapped (the maximal curvature belongs to the
    eigenvector of the minimal eigenvalue). In the tangent plane of :math:`n_e` the two
    versions add up to :math:`\beta(e)(I - n_e n_e^{\mathsf T})`.
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    beta = dihedral_angles(V, topo, signed=True)
    d, _ = _edge_vectors(V, topo)
    w = np.cross(edge_normals(V, topo), d)
    w /= np.linalg.norm(w, axis=1, keepdims=True)
    return beta[:, None, None] * w[:, :, None] * w[:, None, :]


def vertex_curvature_tensors(V, F, mass: str = "mixed") -> np.ndarray:
    r"""Curvature tensor of every vertex: the edge tensors averaged over its cell.

    .. math::

       C(v) = \frac{1}{A_v}\sum_{e \ni v} \frac{\lVert e\rVert}{2}\,\beta(e)\,
              \hat w_e \hat w_e^{\mathsf T}, \qquad \text{eq. (dc-vertex-tensor)},

    Cohen-Steiner and Morvan's :math:`\frac{1}{|B|}\sum_e \beta(e)\,|e \cap B|` with the
    vertex cell :math:`B` of area :math:`A_v`, which contains half of every incident edge
    (:math:`|e \cap B| = \lVert e\rVert/2`). Lecture 000 prints the weight as
    ":math:`|e|^2/2`" (garbled: that is not a curvature, units length instead of 1/length).

    Parameters
    ----------
    mass : {"mixed", "barycentric", "voronoi"}
        The vertex area :math:`A_v` (:func:`ddg.vertex_areas`).

    Returns
    -------
    C : (n, 3, 3) float array, symmetric, pointwise (1/length)
        Its trace is :math:`\kappa_1 + \kappa_2 = 2H`, twice :func:`steiner_vertex_mean_curvature`
        (exactly). At boundary vertices the boundary edges contribute nothing.

    Raises
    ------
    MeshError
        On zero-area faces or non-positive vertex areas (named).
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    C = edge_curvature_tensors(V, topo)
    _, l = _edge_vectors(V, topo)
    A = _positive_vertex_areas(V, topo, mass)
    return _scatter_edges(topo, 0.5 * l[:, None, None] * C) / A[:, None, None]


def _tangent_frames(N):
    """Two unit tangent vectors (k, 3) orthogonal to each unit normal and to each other."""
    a = np.where(np.abs(N[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = a - np.einsum("ki,ki->k", a, N)[:, None] * N
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(N, t1)


def principal_curvatures_from_tensors(V, F, mass: str = "mixed"):
    r"""Principal curvatures and directions from the vertex curvature tensors.

    The tensor :func:`vertex_curvature_tensors` is restricted to the tangent plane of the
    angle-weighted vertex normal :math:`n_v`: with an orthonormal tangent basis
    :math:`(t_1, t_2)`, the symmetric :math:`2\times 2` matrix
    :math:`B_v = [t_1\ t_2]^{\mathsf T} C(v)\,[t_1\ t_2]`; its eigenvalues are the principal
    curvatures and its eigenvectors (mapped back) the principal directions. The normal
    curvature in a tangent direction :math:`w` is :math:`w^{\mathsf T}C(v)w / w^{\mathsf T}w`
    (lecture 000).

    Returns
    -------
    kappa_min, kappa_max : (n,) float arrays (1/length), ``kappa_min <= kappa_max``
    d_min, d_max : (n, 3) float arrays
        Unit principal directions, tangent to :math:`n_v`, orthogonal to each other, each
        defined up to sign. With the lecture's edge tensor :math:`\hat w\hat w^{\mathsf T}`
        the direction of :math:`\kappa_{\max}` on a convex cylinder runs *around* the axis
        (across the edges that bend) and that of :math:`\kappa_{\min} \approx 0` along it.
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    C = vertex_curvature_tensors(V, topo, mass)
    N = vertex_normals(V, topo, "angle")
    t1, t2 = _tangent_frames(N)
    T = np.stack([t1, t2], axis=2)                    # (n, 3, 2)
    B = np.einsum("nia,nij,njb->nab", T, C, T)
    B = 0.5 * (B + np.swapaxes(B, 1, 2))
    w, U = np.linalg.eigh(B)                          # ascending
    D = np.einsum("nia,nab->nib", T, U)
    return w[:, 0], w[:, 1], D[:, :, 0], D[:, :, 1]


# --------------------------------------------------------------------------------------
# mean curvature from Steiner's formula (lecture 004 §3.4)
# --------------------------------------------------------------------------------------

def steiner_edge_mean_curvature(V, F) -> np.ndarray:
    r"""Integrated mean curvature of every edge, from Steiner's tube formula (lecture 004).

    .. math::

       \int_{B_E} H\,da = \tfrac12(\Theta_E - \pi)\,\lVert E\rVert
                        = \tfrac12\,\varphi_E\,\lVert E\rVert, \qquad \text{eq. (dc-edge-H)},

    with :math:`H = (\kappa_1 + \kappa_2)/2` and :math:`\Theta_E - \pi = \varphi_E` the
    signed dihedral angle. Lecture 004 writes :math:`\int_{B_h} H_h\,da = (\Theta_E - \pi)\lVert E\rVert`
    because its :math:`H` is :math:`\kappa_1 + \kappa_2`: the lecture's value is twice this one.

    Returns
    -------
    H_E : (n_e,) float array, integrated (units length), in the order of ``Topology.edges``
        Positive on convex edges (outward normals), negative on concave ones, 0 on boundary
        edges. Derivation: the :math:`\varepsilon`-offset of two triangles adds a wedge of a
        cylinder of radius :math:`\varepsilon`, angle :math:`\varphi_E` and length
        :math:`\lVert E\rVert` to the prism over them, of volume
        :math:`\tfrac12\varphi_E\varepsilon^2\lVert E\rVert`, the
        :math:`\varepsilon^2\int H` term of Steiner's formula.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> from ddg import steiner_edge_mean_curvature
    >>> V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    >>> Q = [[4, 6, 7, 5], [0, 1, 3, 2], [2, 3, 7, 6], [0, 4, 5, 1], [1, 5, 7, 3], [0, 2, 6, 4]]
    >>> F = np.array([t for q in Q for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])])
    >>> H_E = steiner_edge_mean_curvature(V, F)   # 12 cube edges with pi/2 * 1 / 2, 6 flat diagonals
    >>> bool(np.isclose(H_E.sum(), 12 * np.pi / 4)), int((np.abs(H_E) < 1e-12).sum())
    (True, 6)
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    _, l = _edge_vectors(V, topo)
    return 0.5 * dihedral_angles(V, topo, signed=True) * l


def steiner_vertex_mean_curvature(V, F, mass: str = "mixed", integrated: bool = False) -> np.ndarray:
    r"""Edge-based (Steiner / Cohen-Steiner–Morvan) mean curvature at every vertex.

    The cell of a vertex contains half of each incident edge, so it receives half of each
    edge's measure :func:`steiner_edge_mean_curvature`:

    .. math::

       \int_{A_v} H\,da = \tfrac12\sum_{e\ni v} \tfrac12\varphi_e\lVert e\rVert, \qquad
       H_v = \frac{1}{4A_v}\sum_{e \ni v}\varphi_e\lVert e\rVert, \qquad \text{eq. (dc-vertex-H)}.

    (With lecture 004's :math:`H = \kappa_1 + \kappa_2` the integrated value is
    :math:`\tfrac12\sum_e(\Theta_e - \pi)\lVert e\rVert`, twice this.)

    Parameters
    ----------
    mass : {"mixed", "barycentric", "voronoi"}
        :math:`A_v` of the pointwise value.
    integrated : bool
        True: :math:`\int_{A_v} H\,da` (length). False (default): :math:`H_v` (1/length).

    Returns
    -------
    H : (n,) float array, :math:`H = (\kappa_1 + \kappa_2)/2` (the unit sphere gives about 1)
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    h = 0.5 * _scatter_edges(topo, steiner_edge_mean_curvature(V, topo))
    if integrated:
        return h
    return h / _positive_vertex_areas(V, topo, mass)


def _check_convex_polytope(V, F, atol=1e-9):
    V, F, topo = as_mesh(V, F, need_topology=True)
    if topo.is_boundary_edge.any() or topo.n_components != 1 or topo.genus != 0:
        raise MeshError(f"a convex polytope is a closed connected genus-0 mesh; got {topo!r}")
    if enclosed_volume(V, topo) <= 0:
        raise MeshError("the mesh encloses a non-positive volume (inward normals?)")
    phi = dihedral_angles(V, topo, signed=True)
    if (phi < -atol).any():
        bad = np.flatnonzero(phi < -atol)
        raise MeshError(f"the mesh is not convex: concave edges {_listing(topo.edges[bad])} "
                        f"(signed dihedral angles down to {phi.min():.3g})")
    Nf = face_normals(V, topo)
    off = np.einsum("fi,fi->f", Nf, V[F[:, 0]])
    scale = np.ptp(V, axis=0).max()
    for lo in range(0, len(V), 2048):
        s = V[lo:lo + 2048] @ Nf.T - off
        if (s > atol * scale).any():
            raise MeshError("the mesh is not convex: vertices lie outside the planes of faces "
                            f"(by up to {s.max():.3g})")
    return V, F, topo, phi


def offset_volume_convex_polytope(V, F, eps) -> float:
    r"""Exact volume of the :math:`\varepsilon`-offset of a convex polytope (Steiner).

    The set of points at distance at most :math:`\varepsilon` from a convex polytope
    :math:`P` is :math:`P` plus a slab of thickness :math:`\varepsilon` over every face, a
    wedge of a cylinder over every edge, and a sector of a ball at every vertex:

    .. math::

       |P_\varepsilon| = |P| + \varepsilon\,|\partial P|
         + \varepsilon^2 \sum_E \tfrac12\varphi_E\lVert E\rVert + \tfrac43\pi\varepsilon^3,
       \qquad \text{eq. (dc-steiner-polytope)}.

    The wedge over :math:`E` has angle :math:`\varphi_E` (the angle between the two face
    normals), so its volume is :math:`\tfrac12\varphi_E\varepsilon^2\lVert E\rVert`; the
    normal cones of the vertices tile the unit sphere, so the vertex sectors form one ball.
    The coefficients are the smooth ones :math:`|P| + \varepsilon A + \varepsilon^2\int H
    + \tfrac{\varepsilon^3}{3}\int K` with :math:`\int H` = ``steiner_edge_mean_curvature(V, F).sum()``
    and :math:`\int K = 4\pi` (the angle defects).

    Parameters
    ----------
    V, F : a closed convex mesh with outward normals (flat edges allowed)
    eps : float > 0

    Returns
    -------
    float (length³)

    Raises
    ------
    MeshError
        If the mesh is open, not of genus 0, not convex, or inward-oriented.
    ValueError
        If ``eps`` is not positive.
    """
    eps = _check_eps(eps)
    V, F, topo, phi = _check_convex_polytope(V, F)
    vol = enclosed_volume(V, topo)
    area = float(face_areas(V, topo).sum())
    H = float(steiner_edge_mean_curvature(V, topo).sum())
    return vol + eps * area + eps**2 * H + 4.0 / 3.0 * np.pi * eps**3


def offset_volume_bounds(V, F, eps, subdivisions: int = 4):
    r"""Lower and upper bounds of the :math:`\varepsilon`-offset volume of a convex polytope.

    The offset is the Minkowski sum :math:`P \oplus B_\varepsilon`. An icosphere
    :math:`Q_{\mathrm{in}}` with vertices on the sphere of radius :math:`\varepsilon` lies
    inside the ball, and :math:`Q_{\mathrm{out}} = Q_{\mathrm{in}}/d` (with :math:`d\varepsilon`
    the smallest distance from the centre to a face plane of :math:`Q_{\mathrm{in}}`)
    contains it, so

    .. math::

       |P \oplus Q_{\mathrm{in}}| \le |P \oplus B_\varepsilon| \le |P \oplus Q_{\mathrm{out}}|,

    and :math:`P \oplus Q` is the convex hull of all sums of vertices (computed with
    :class:`scipy.spatial.ConvexHull`). No curvature enters: an independent check of
    :func:`offset_volume_convex_polytope`.

    Parameters
    ----------
    subdivisions : int
        Refinement of the icosphere (``10 * 4**s + 2`` points); the relative width of the
        bounds shrinks by about 4 per step.

    Returns
    -------
    lower, upper : float
    """
    from scipy.spatial import ConvexHull

    from .shapes import icosphere

    eps = _check_eps(eps)
    V, F, topo, _ = _check_convex_polytope(V, F)
    S, SF = icosphere(subdivisions)
    Ns = face_normals(S, SF)
    d = float(np.einsum("fi,fi->f", Ns, S[SF[:, 0]]).min())
    P = np.unique(V, axis=0)
    out = []
    for r in (eps, eps / d):
        pts = (P[:, None, :] + r * S[None, :, :]).reshape(-1, 3)
        out.append(float(ConvexHull(pts).volume))
    return out[0], out[1]


def offset_volume_monte_carlo(V, F, eps, n_samples: int = 200_000, seed: int = 0):
    r"""Monte Carlo estimate of the :math:`\varepsilon`-offset volume of a convex polytope.

    Uniform samples in the bounding box grown by :math:`\varepsilon`; a sample counts when
    it lies inside the polytope (all face-plane distances :math:`\le 0`) or within
    :math:`\varepsilon` of a face (exact point–triangle distances, computed only where the
    largest face-plane distance, a lower bound of the distance, is at most
    :math:`\varepsilon`). No curvature enters.

    Parameters
    ----------
    n_samples : int
    seed : int
        Seed of ``numpy.random.default_rng``: the estimate is reproducible.

    Returns
    -------
    estimate, standard_error : float
        The standard error is :math:`|\mathrm{box}|\sqrt{p(1-p)/N}` for the hit fraction
        :math:`p`.
    """
    eps = _check_eps(eps)
    n_samples = int(n_samples)
    if n_samples < 100:
        raise ValueError(f"n_samples must be at least 100, got {n_samples}")
    V, F, topo, _ = _check_convex_polytope(V, F)
    lo, hi = V.min(axis=0) - eps, V.max(axis=0) + eps
    box = float(np.prod(hi - lo))
    rng = np.random.default_rng(seed)
    Nf = face_normals(V, topo)
    off = np.einsum("fi,fi->f", Nf, V[F[:, 0]])
    hits = 0
    chunk = max(256, 2_000_000 // max(len(F), 1))
    for start in range(0, n_samples, chunk):
        k = min(chunk, n_samples - start)
        X = lo + (hi - lo) * rng.random((k, 3))
        # the distance to a convex polytope is at least the largest face-plane distance
        s = (X @ Nf.T - off).max(axis=1)
        inside = s <= 0
        near = np.zeros(k, dtype=bool)
        shell = np.flatnonzero((s > 0) & (s <= eps))
        if shell.size:
            near[shell] = closest_points_on_mesh(X[shell], V, topo)[2] <= eps
        hits += int((inside | near).sum())
    p = hits / n_samples
    return box * p, box * np.sqrt(p * (1 - p) / n_samples)


# --------------------------------------------------------------------------------------
# triangle-averaged shape operator and the Crouzeix-Raviart mean curvature (lecture 004)
# --------------------------------------------------------------------------------------

def _bending_coefficients(V, topo):
    r"""Per face the edge vectors E (m, 3, 3) and :math:`c_i = \langle N_i, E_{i-1}\rangle` (m, 3)."""
    E = face_edge_vectors(V, topo)                    # E[f, i] opposite corner i
    N = edge_normals(V, topo)[topo.face_edges]       # N[f, i] normal of the edge E_i
    c = np.einsum("fci,fci->fc", N, E[:, [2, 0, 1]])   # <N_i, E_{i-1}>
    return E, c


def triangle_shape_operators(V, F, frame: str = "parametric") -> np.ndarray:
    r"""Triangle-averaged discrete shape operator :math:`S_f = G_f^{-1}H_f` (lecture 004).

    For the face :math:`(x_0, x_1, x_2)` with edges :math:`E_i` opposite :math:`x_i`
    (:math:`E_0 = x_2 - x_1`, :math:`E_1 = x_0 - x_2`, :math:`E_2 = x_1 - x_0`) and the
    parametrization with :math:`\partial_1 X = E_2`, :math:`\partial_2 X = -E_1`:

    .. math::

       G_f = \begin{pmatrix} \lVert E_2\rVert^2 & -E_1\cdot E_2 \\ -E_1\cdot E_2 & \lVert E_1\rVert^2\end{pmatrix},
       \qquad
       H_f = 2\sum_{i=0}^{2}\langle N_i, E_{i-1}\rangle M_i
           = -4a_f\sum_{i=0}^{2}\frac{\cos(\Theta_i/2)}{\lVert E_i\rVert}M_i,
       \qquad \text{eq. (dc-triangle-shape-operator)},

    with :math:`M_0 = \begin{pmatrix}1&1\\1&1\end{pmatrix}`,
    :math:`M_1 = \begin{pmatrix}1&0\\0&0\end{pmatrix}`,
    :math:`M_2 = \begin{pmatrix}0&0\\0&1\end{pmatrix}`, :math:`N_i` the angle-bisecting
    normal of :math:`E_i` (:func:`edge_normals`) and :math:`a_f` the area. (Lecture 004
    prints :math:`M_0 = \begin{pmatrix}1&1\\-1&-1\end{pmatrix}`, which is not symmetric; the
    derivation :math:`H_{12} = H_{21} = 2\langle N_0, E_2\rangle` gives the matrix above.)

    Parameters
    ----------
    frame : {"parametric", "ambient"}
        ``"parametric"``: the :math:`2\times2` matrix :math:`G_f^{-1}H_f` of the Weingarten
        map in the basis :math:`(E_2, -E_1)` (not symmetric in general). ``"ambient"``: the
        same operator as a symmetric :math:`3\times3` tensor
        :math:`B G_f^{-1}H_fG_f^{-1}B^{\mathsf T}`, :math:`B = [E_2, -E_1]`, which maps the
        face normal to 0.

    Returns
    -------
    S : (m, 2, 2) or (m, 3, 3) float array, pointwise (1/length)
        Eigenvalues: the face's principal curvatures, positive where convex.
        :math:`\operatorname{tr}S_f = -\sum_i\cos(\Theta_i/2)\lVert E_i\rVert/a_f = \kappa_1+\kappa_2`.

    Notes
    -----
    Boundary edges use the face normal as :math:`N_i` (no bending across them):
    :math:`\langle N_i, E_{i-1}\rangle = 0`. With :math:`\Theta_i = \pi + \varphi_i`,
    :math:`-\cos(\Theta_i/2) = \sin(\varphi_i/2)`. References: Grinspun, Gingold, Reisman and
    Zorin, "Computing discrete shape operators on general meshes" (2006); lecture 004 §3.4.
    """
    if frame not in ("parametric", "ambient"):
        raise ValueError(f"frame must be 'parametric' or 'ambient', got {frame!r}")
    V, _, topo = as_mesh(V, F, need_topology=True)
    E, c = _bending_coefficients(V, topo)
    E1, E2 = E[:, 1], E[:, 2]
    g11 = np.einsum("fi,fi->f", E2, E2)
    g22 = np.einsum("fi,fi->f", E1, E1)
    g12 = -np.einsum("fi,fi->f", E1, E2)
    det = g11 * g22 - g12 * g12
    if not (det > 0).all():
        bad = np.flatnonzero(det <= 0)
        raise MeshError(f"the shape operator is undefined on zero-area faces {_listing(bad)}")
    m = len(E)
    H = np.empty((m, 2, 2))
    H[:, 0, 0] = 2 * (c[:, 0] + c[:, 1])
    H[:, 0, 1] = H[:, 1, 0] = 2 * c[:, 0]
    H[:, 1, 1] = 2 * (c[:, 0] + c[:, 2])
    Ginv = np.empty((m, 2, 2))
    Ginv[:, 0, 0] = g22 / det
    Ginv[:, 1, 1] = g11 / det
    Ginv[:, 0, 1] = Ginv[:, 1, 0] = -g12 / det
    S = Ginv @ H
    if frame == "parametric":
        return S
    B = np.stack([E2, -E1], axis=2)                    # (m, 3, 2)
    S3 = B @ S @ Ginv @ np.swapaxes(B, 1, 2)
    return 0.5 * (S3 + np.swapaxes(S3, 1, 2))


def shape_operator_mean_curvature(V, F) -> np.ndarray:
    r"""Mean curvature of every face from the triangle-averaged shape operator.

    .. math::

       H_f = \tfrac12\operatorname{tr}S_f = -\frac{1}{2a_f}\sum_{i=0}^{2}\cos\frac{\Theta_i}{2}\lVert E_i\rVert
           = \frac{1}{2a_f}\sum_{i=0}^{2}\sin\frac{\varphi_i}{2}\lVert E_i\rVert,
       \qquad \text{eq. (dc-triangle-H)}.

    Lecture 004 (51) calls :math:`\operatorname{tr}S_f` itself the mean curvature (its
    :math:`H = \kappa_1 + \kappa_2`), twice this value. (Its intermediate step
    :math:`\operatorname{tr}(G_f^{-1}M_i) = \lVert E_i\rVert/(4a_f^2)` misses a square:
    it is :math:`\lVert E_i\rVert^2/(4a_f^2)`, which gives the stated result.)

    Returns
    -------
    H_f : (m,) float array, pointwise (1/length), :math:`H = (\kappa_1 + \kappa_2)/2`
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    _, c = _bending_coefficients(V, topo)
    l = face_edge_lengths(V, topo)
    a = face_areas(V, topo)
    if not (a > 0).all():
        raise MeshError(f"the mean curvature is undefined on zero-area faces {_listing(np.flatnonzero(a <= 0))}")
    # <N_i, E_{i-1}> = -2 a cos(Theta_i / 2) / |E_i|  =>  -cos(Theta_i/2) |E_i| = c_i |E_i|^2 / (2a)
    return (c * l * l).sum(axis=1) / (4.0 * a * a)


def crouzeix_raviart_mean_curvature(V, F, integrated: bool = False) -> np.ndarray:
    r"""Mean curvature vector of every edge from the Crouzeix–Raviart Laplacian (lecture 004).

    Testing :math:`-\Delta_h\,\mathrm{id}` with the edge basis function :math:`\varphi_E` of
    the non-conforming element gives, on an interior edge,

    .. math::

       -\tfrac12\int_{M_h}\Delta_h\mathrm{id}\;\varphi_E\,da = -\cos\frac{\Theta_E}{2}\lVert E\rVert\,N_E
       = \sin\frac{\varphi_E}{2}\lVert E\rVert\,N_E, \qquad \text{eq. (dc-cr-H)},

    with :math:`N_E` the angle-bisecting normal. This equals
    ``-0.5 * (L_cr @ midpoints)`` of :func:`ddg.crouzeix_raviart_laplacian`. Lecture 004
    writes :math:`\int_{\omega_E}H_hN\,da = -2\cos(\Theta_E/2)\lVert E\rVert N_E` with its
    :math:`H = \kappa_1 + \kappa_2`: twice this value.

    Parameters
    ----------
    integrated : bool
        True: the vector above (units length). False (default): divided by the CR mass
        :math:`\int\varphi_E\,da = (a_T + a_{T'})/3` (units 1/length), :math:`\approx H N`.

    Returns
    -------
    HN : (n_e, 3) float array, in the order of ``Topology.edges``
        Zero on boundary edges (no bending; there :math:`-\tfrac12 L_{cr}` applied to the
        midpoints would contain the in-plane pull of the boundary, not a curvature).
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    phi = dihedral_angles(V, topo, signed=True)
    _, l = _edge_vectors(V, topo)
    HN = (np.sin(0.5 * phi) * l)[:, None] * edge_normals(V, topo)
    if integrated:
        return HN
    a = face_areas(V, topo)
    if not (a > 0).all():
        raise MeshError(f"zero-area faces {_listing(np.flatnonzero(a <= 0))}")
    mass = np.bincount(topo.face_edges.reshape(-1), np.repeat(a / 3.0, 3), minlength=topo.n_edges)
    return HN / mass[:, None]


# --------------------------------------------------------------------------------------
# edge shape operator (lecture 004 §3.4)
# --------------------------------------------------------------------------------------

def edge_shape_operators(V, F) -> np.ndarray:
    r"""Edge-based shape operator :math:`S_E` of every edge (lecture 004 §3.4).

    .. math::

       S_E = -2\cos\frac{\Theta_E}{2}\;\hat w_E \hat w_E^{\mathsf T}
           = 2\sin\frac{\varphi_E}{2}\;\frac{(N_E \times E)(N_E \times E)^{\mathsf T}}{\lVert E\rVert^2},
       \qquad \text{eq. (dc-edge-shape-operator)},

    with :math:`N_E` the angle-bisecting unit edge normal (:func:`edge_normals`),
    :math:`\hat w_E = N_E \times E/\lVert E\rVert` the unit vector across the edge (a unit
    vector because :math:`N_E \perp E`), :math:`\varphi_E = \Theta_E - \pi` the signed
    dihedral angle (positive on ridges) and :math:`E = x_j - x_i` for the edge
    :math:`(i, j)` of ``Topology.edges`` (the sign of :math:`E` does not matter).

    Returns
    -------
    S_E : (n_e, 3, 3) float array, symmetric, rank at most 1, in the order of ``Topology.edges``
        :math:`S_E E = 0`, :math:`S_E N_E = 0`, and
        :math:`\operatorname{tr} S_E = -2\cos(\Theta_E/2) = 2\sin(\varphi_E/2)`: lecture 004's
        :math:`H_E` for its :math:`H = \kappa_1 + \kappa_2`, twice the book's edge mean
        curvature :math:`\sin(\varphi_E/2)` (:math:`H = (\kappa_1+\kappa_2)/2`). Units: none
        — curvature integrated *across* the edge, per unit length along it (like
        :func:`edge_curvature_tensors`, whose :math:`\varphi_E` is the first Taylor term
        :math:`2\sin(\varphi_E/2) = \varphi_E - \varphi_E^3/24 + O(\varphi_E^5)`).
        Positive on convex edges with outward normals, negative on concave ones, zero on
        boundary edges. ``lengths[:, None, None] * S_E`` integrates it along the edges:
        the trace of that is the Crouzeix–Raviart vector's length ``2 *
        |crouzeix_raviart_mean_curvature(V, F, integrated=True)|`` with its sign.

    Notes
    -----
    Lecture 004 prints :math:`S_E = \tfrac13 H_E (N_E\times E)\otimes(N_E\times E)` and states
    :math:`\operatorname{tr}S_E = H_E`. Since :math:`\lVert N_E\times E\rVert = \lVert E\rVert`,
    the printed operator has trace :math:`\tfrac13\lVert E\rVert^2 H_E`; the factor that
    makes :math:`\operatorname{tr}S_E = H_E` (and :math:`S_E` independent of the units of
    length) is :math:`1/\lVert E\rVert^2`, used here.

    The triangle-averaged operator of :func:`triangle_shape_operators` (``frame="ambient"``)
    is the average of the edge operators turned into the plane of the face,
    :math:`S_f = \frac{1}{2a_f}\sum_{E\subset f}\lVert E\rVert H_E\,t_Et_E^{\mathsf T}` with
    :math:`t_E = n_f \times E/\lVert E\rVert`, eq. (dc-triangle-from-edges).

    Raises
    ------
    MeshError
        On invalid meshes (NaN, indices out of range, ...), zero-area faces, and folds
        where the edge normal is undefined (:func:`edge_normals`).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, -1], [0.5, -1, -1]])   # a ridge
    >>> S = ddg.edge_shape_operators(V, np.array([[0, 1, 2], [1, 0, 3]]))
    >>> phi = np.pi / 2                                                       # 90 degrees
    >>> bool(np.isclose(np.trace(S[ddg.Topology([[0, 1, 2], [1, 0, 3]]).interior_edges][0]),
    ...                 2 * np.sin(phi / 2)))
    True
    """
    V, _, topo = as_mesh(V, F, need_topology=True)
    phi = dihedral_angles(V, topo, signed=True)
    d, l = _edge_vectors(V, topo)
    w = np.cross(edge_normals(V, topo), d) / l[:, None]
    return (2.0 * np.sin(0.5 * phi))[:, None, None] * w[:, :, None] * w[:, None, :]
