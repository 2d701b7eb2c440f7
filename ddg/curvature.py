r"""Discrete curvatures of curves and triangle meshes (chapter "Discrete curvatures").

Conventions (chapter "Notation and conventions")
------------------------------------------------
* Principal curvatures are positive where the surface bends away from its normal: the
  unit sphere with outward normals has :math:`\kappa_1 = \kappa_2 = 1`.
* :math:`H = (\kappa_1 + \kappa_2)/2` and :math:`\Delta x = -2Hn` (lectures 000–003;
  lecture 004 writes :math:`H = \kappa_1 + \kappa_2`).
* *Integrated* quantities (``angle_defect``, ``mean_curvature_normal(...,
  integrated=True)``) belong to a vertex as a whole (units: radians, length);
  *pointwise* ones (``gaussian_curvature``, ``mean_curvature``) are divided by the vertex
  area (units 1/length², 1/length).
"""

from __future__ import annotations

import numpy as np

from .errors import MeshError
from .geometry import corner_angles, vertex_areas, vertex_normals
from .mesh import Topology, _listing, _unscale, as_mesh, as_scaled_mesh
from .operators import cotan_laplacian

__all__ = [
    "angle_defect",
    "boundary_geodesic_curvature",
    "curve_curvature",
    "curve_turning_angles",
    "gaussian_curvature",
    "mean_curvature",
    "mean_curvature_normal",
    "principal_curvatures",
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


def mean_curvature(V, F, mass: str = "mixed") -> np.ndarray:
    r"""Signed pointwise mean curvature :math:`H = \tfrac12\lVert\Delta x\rVert` with the sign of
    :math:`\langle Hn, n_v\rangle` (:math:`n_v` the angle-weighted vertex normal).

    Lecture 003 defines :math:`H(v_i) = \tfrac12\lVert\Delta_S x_i\rVert` (unsigned); the sign
    makes convex regions positive with outward normals. Units 1/length, shape ``(n,)``.
    """
    V, F, topo, e = as_scaled_mesh(V, F, connectivity=True)
    return _unscale(_signed_mean_curvature(V, F if topo is None else topo, mass), -1, e,
                    "the mean curvature")


def _signed_mean_curvature(V, topo, mass):
    """:func:`mean_curvature` of checked (rescaled) positions."""
    Hn = mean_curvature_normal(V, topo, mass)
    N = vertex_normals(V, topo, "angle")
    s = np.sign(np.einsum("vi,vi->v", Hn, N))
    return np.where(s < 0, -1.0, 1.0) * np.linalg.norm(Hn, axis=1)


_BOUNDARY_RULES = ("mask", "raise")


def principal_curvatures(V, F, mass: str = "mixed", clip: bool = False, *,
                         boundary: str = "mask", rtol: float = 1e-12, strict: bool = False):
    r"""Principal curvatures :math:`\kappa_{1,2} = H \mp \sqrt{H^2 - K}` from the discrete
    :math:`H` (:func:`mean_curvature`) and :math:`K` (:func:`gaussian_curvature`), lecture 003.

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
