r"""Piecewise-linear functions on meshes and their gradients (chapter "Functions on meshes
and their gradients").

A function on a mesh is a vector ``f`` of shape ``(n,)`` of values at the vertices, extended
linearly over each triangle with the hat functions :math:`B_i`
(:math:`f = \sum_i f_i B_i`). This module evaluates such functions (barycentric
coordinates, interpolation), differentiates them (the constant gradient on each face, its
matrix, averages on edges and vertices) and measures them (the Dirichlet energy); it also
gives the per-face first fundamental form :math:`G_f = D X^\top D X` in the parameter
triangle and the gradient written with it, the form the shell chapters use.

Conventions (chapter "Notation and conventions")
------------------------------------------------
* :math:`\nabla B_i = (x_k - x_j)^\perp / (2A_T)`, eq. (fn-hat-gradient), with
  :math:`w^\perp = n_T \times w` and :math:`(i, j, k)` counter-clockwise.
* ``gradient_operator`` has igl's layout: row ``d * m + f`` holds component ``d`` of the
  gradient on face ``f``, so ``(G @ u).reshape(3, m).T`` is the ``(m, 3)`` field; with the
  face-area matrix :math:`M_F`, the divergence is :math:`D = -G^\top M_F` and
  :math:`DG = L_w`, the cotan stiffness matrix of :mod:`ddg.laplacians`.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .errors import MeshError
from .geometry import _scaled_areas, _zero_area_error
from .mesh import _listing, _unscale, as_faces, as_mesh, as_scaled_mesh

__all__ = [
    "barycentric_coordinates",
    "dirichlet_energy",
    "divergence_operator",
    "edge_gradient",
    "face_gradient",
    "face_gradient_from_metric",
    "face_jacobians",
    "face_metric",
    "gradient_operator",
    "hat_function_gradients",
    "interpolate",
    "vertex_gradient",
]


# --------------------------------------------------------------------------------------
# barycentric coordinates, hat functions, gradients
# --------------------------------------------------------------------------------------

def barycentric_coordinates(V, F, faces, points) -> np.ndarray:
    r"""Barycentric coordinates of points in given faces, as area ratios (lecture 000).

    :math:`\lambda_i = A(p, x_j, x_k)/A(x_i, x_j, x_k)` and cyclically, with *signed* areas
    measured along the face normal, so points outside the triangle get negative
    coordinates; points are projected onto the face's plane.

    Parameters
    ----------
    V : (n, 3), F : (m, 3)
    faces : (k,) int array_like
    points : (k, 3) array_like

    Returns
    -------
    lam : (k, 3) float array, rows sum to 1
    """
    V, F, _, e = as_scaled_mesh(V, F)
    faces = np.asarray(faces, dtype=np.int64).reshape(-1)
    P = np.ldexp(np.asarray(points, dtype=float).reshape(-1, 3), -e)  # as V: exact
    if len(P) != len(faces):
        raise ValueError("faces and points must have the same length")
    if faces.size and (faces.min() < 0 or faces.max() >= len(F)):
        raise ValueError("face index out of range")
    X = V[F[faces]]
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    nn = np.einsum("ki,ki->k", n, n)
    if not (nn > 0).all():
        raise MeshError("barycentric coordinates are undefined on zero-area faces")
    lam = np.empty((len(P), 3))
    for c in range(3):
        a, b = X[:, (c + 1) % 3], X[:, (c + 2) % 3]
        lam[:, c] = np.einsum("ki,ki->k", np.cross(a - P, b - P), n) / nn
    return lam


def interpolate(F, f, faces, lam) -> np.ndarray:
    r"""Piecewise-linear interpolation :math:`f(p) = \sum_i f_i B_i(p)` at points given by
    ``(face, barycentric coordinates)``.

    Parameters
    ----------
    F : (m, 3) int array
    f : (n,) or (n, d) vertex values
    faces : (k,) int array
    lam : (k, 3) barycentric coordinates

    Returns
    -------
    (k,) or (k, d) array
    """
    f = np.asarray(f, dtype=float)
    if f.ndim not in (1, 2):
        raise ValueError(f"f must have shape (n,) or (n, d), got {f.shape}")
    F = as_faces(F, f.shape[0])
    faces = np.asarray(faces)
    if faces.size and not np.issubdtype(faces.dtype, np.integer):
        raise ValueError(f"faces must hold integer face indices, got dtype {faces.dtype}")
    faces = faces.astype(np.int64)
    if faces.ndim != 1:
        raise ValueError(f"faces must have shape (k,), got {faces.shape}")
    if faces.size and (faces.min() < 0 or faces.max() >= len(F)):
        bad = np.flatnonzero((faces < 0) | (faces >= len(F)))
        raise ValueError(f"face indices out of range [0, {len(F)}) at positions {_listing(bad)}")
    lam = np.asarray(lam, dtype=float)
    if lam.shape != (len(faces), 3):
        raise ValueError(f"lam must have shape ({len(faces)}, 3), got {lam.shape}")
    vals = f[F[faces]]  # (k, 3[, d])
    return np.einsum("kc,kc...->k...", lam, vals)


def hat_function_gradients(V, F) -> np.ndarray:
    r"""Gradients of the three hat functions on every face, eq. (hat-gradient).

    :math:`\nabla B_i = \frac{(x_k - x_j)^\perp}{2A_T}` where :math:`^\perp` rotates by
    :math:`+90^\circ` in the face plane, :math:`w^\perp = n_T \times w`, and
    :math:`(i, j, k)` runs counter-clockwise. Constant on each face, tangent to it, and
    :math:`\sum_i \nabla B_i = 0` (partition of unity).

    Returns
    -------
    grad : (m, 3, 3) float array
        ``grad[f, c]`` is :math:`\nabla B_{F[f, c]}` on face ``f`` (units 1/length).
    """
    V, F, _, e = as_scaled_mesh(V, F)
    return _unscale(_hat_gradients(V, F), -1, e, "the hat-function gradients")


def _hat_gradients(V, F):
    """:func:`hat_function_gradients` of checked (rescaled) positions."""
    X = V[F]
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])  # 2A n_T
    dbl2 = np.einsum("fi,fi->f", n, n)  # (2A)^2
    if not (dbl2 > 0).all():
        raise _zero_area_error(np.sqrt(dbl2), "the hat-function gradient")
    e = X[:, [2, 0, 1]] - X[:, [1, 2, 0]]  # edge opposite each corner
    # (n_T x e) / 2A = (2A n_T x e) / (2A)^2
    return np.cross(n[:, None, :], e) / dbl2[:, None, None]


def face_gradient(V, F, f) -> np.ndarray:
    r"""Gradient of the piecewise-linear function with vertex values ``f`` on every face.

    :math:`\nabla f|_T = (f_j - f_i)\frac{(x_i - x_k)^\perp}{2A_T} + (f_k - f_i)\frac{(x_j - x_i)^\perp}{2A_T}`
    (lecture 003), eq. (face-gradient).

    Returns
    -------
    g : (m, 3) float array (units of ``f`` per length), tangent to each face.
    """
    V, F, _, e = as_scaled_mesh(V, F)
    f = np.asarray(f, dtype=float)
    if f.shape != (len(V),):
        raise ValueError(f"f must have shape ({len(V)},), got {f.shape}")
    return _unscale(_face_gradient(V, F, f), -1, e, "the gradient")


def _face_gradient(V, F, f):
    """:func:`face_gradient` of checked (rescaled) positions."""
    gB = _hat_gradients(V, F)
    fi = f[F]
    return (fi[:, 1] - fi[:, 0])[:, None] * gB[:, 1] + (fi[:, 2] - fi[:, 0])[:, None] * gB[:, 2]


def gradient_operator(V, F) -> sp.csr_matrix:
    r"""The gradient as a sparse matrix :math:`G` of shape ``(3m, n)`` (igl's layout).

    Row ``d * m + f`` holds component ``d`` of :math:`\nabla f|_f`, so
    ``(G @ u).reshape(3, m).T == face_gradient(V, F, u)``. With the face-area matrix
    :math:`M_F = \operatorname{diag}(A, A, A)`, :math:`L_w = -G^\top M_F G`.
    """
    V, F, _, e = as_scaled_mesh(V, F)
    return _unscale(_gradient_operator(V, F), -1, e, "the gradient operator")


def _gradient_operator(V, F):
    """:func:`gradient_operator` of checked (rescaled) positions."""
    gB = _hat_gradients(V, F)
    m, n = len(F), len(V)
    rows = (np.arange(3)[:, None, None] * m + np.arange(m)[None, :, None]).repeat(3, axis=2)
    cols = np.broadcast_to(F[None, :, :], (3, m, 3))
    vals = np.moveaxis(gB, 2, 0)  # (3 components, m, 3 corners)
    return sp.csr_matrix((vals.reshape(-1), (rows.reshape(-1), cols.reshape(-1))), shape=(3 * m, n))


def divergence_operator(V, F) -> sp.csr_matrix:
    r"""Divergence of face vector fields, :math:`D = -G^\top M_F`, shape ``(n, 3m)``.

    For a field ``X`` of shape ``(m, 3)``, ``D @ X.T.reshape(-1)`` is the *integrated*
    divergence at every vertex (weak form: :math:`\int_M \nabla\varphi_i\cdot X` with a sign),
    and :math:`D G = L_w`.
    """
    V, F, _, e = as_scaled_mesh(V, F, connectivity=True)
    G = _gradient_operator(V, F)
    A = _scaled_areas(V, F, 0.5)
    return _unscale((-(G.T @ sp.diags(np.tile(A, 3)))).tocsr(), 1, e, "the divergence operator")


def edge_gradient(V, F, f) -> np.ndarray:
    r"""Directional derivative along every edge: :math:`(f_j - f_i)/\lVert x_j - x_i\rVert`
    for ``Topology.edges`` ``(i, j)`` (lecture 000's finite difference), shape ``(n_e,)``."""
    V, F, topo, e = as_scaled_mesh(V, F, need_topology=True)
    f = np.asarray(f, dtype=float)
    if f.shape != (len(V),):
        raise ValueError(f"f must have shape ({len(V)},), got {f.shape}")
    i, j = topo.edges[:, 0], topo.edges[:, 1]
    return _unscale((f[j] - f[i]) / np.linalg.norm(V[j] - V[i], axis=1), -1, e, "the edge gradient")


def vertex_gradient(V, F, f) -> np.ndarray:
    r"""Area-weighted average of the face gradients around every vertex, shape ``(n, 3)``:
    :math:`\nabla f(v) = \sum_{T\ni v} A_T\nabla f|_T / \sum_{T\ni v} A_T`."""
    V, F, _, e = as_scaled_mesh(V, F, connectivity=True)
    g = face_gradient(V, F, f)
    A = _scaled_areas(V, F, 0.5)
    n = len(V)
    idx = F.reshape(-1)
    out = np.stack([np.bincount(idx, weights=np.repeat(A * g[:, d], 3), minlength=n) for d in range(3)], 1)
    return _unscale(out / np.bincount(idx, weights=np.repeat(A, 3), minlength=n)[:, None], -1, e,
                    "the vertex gradient")


def dirichlet_energy(V, F, f) -> float:
    r"""Dirichlet energy :math:`E(f) = \tfrac12\int_M\lVert\nabla f\rVert^2 dA = -\tfrac12 f^\top L_w f`."""
    V, F, _, _ = as_scaled_mesh(V, F)  # the energy is scale-invariant
    f = np.asarray(f, dtype=float)
    if f.shape != (len(V),):
        raise ValueError(f"f must have shape ({len(V)},), got {f.shape}")
    g = _face_gradient(V, F, f)
    A = _scaled_areas(V, F, 0.5)
    return 0.5 * float(np.sum(A * np.einsum("fi,fi->f", g, g)))


# --------------------------------------------------------------------------------------
# the discrete surface over reference triangles (lecture 004, section 3.1)
# --------------------------------------------------------------------------------------

def face_jacobians(V, F) -> np.ndarray:
    r"""The constant differential :math:`DX_f` of the affine map of the reference triangle
    onto every face, eq. (fg-reference-map).

    Face ``f = (i, j, k)`` is parametrized over the reference triangle
    :math:`\omega = \{\xi \in \mathbb{R}^2 : \xi_1, \xi_2 \ge 0,\ \xi_1 + \xi_2 \le 1\}` by
    :math:`X_f(\xi) = x_i + \xi_1 (x_j - x_i) + \xi_2 (x_k - x_i)` (lecture 004, section 3.1),
    so :math:`DX_f = [\,x_j - x_i \mid x_k - x_i\,]`.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    DX : (m, 3, 2) float array
        ``DX[f, :, 0] = x_j - x_i`` and ``DX[f, :, 1] = x_k - x_i`` (units: length). The
        first corner ``F[f, 0]`` is the image of the origin of :math:`\omega`; a cyclic
        relabelling of the face gives another (equally valid) parametrization.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])
    >>> ddg.face_jacobians(V, [[0, 1, 2]])[0].tolist()
    [[2.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    V, F, _ = as_mesh(V, F)
    X = V[F]
    return np.stack([X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]], axis=2)


def face_metric(V, F) -> np.ndarray:
    r"""The per-face first fundamental form :math:`G_f = DX_f^\top DX_f`, eq. (fg-face-metric).

    The discrete first fundamental form of lecture 004, section 3.1: the Gram matrix of the
    two edges leaving the first corner of the face,

    .. math::
        G_f = \begin{pmatrix} \lVert x_j - x_i\rVert^2 & \langle x_j - x_i, x_k - x_i\rangle \\
              \langle x_j - x_i, x_k - x_i\rangle & \lVert x_k - x_i\rVert^2 \end{pmatrix},
        \qquad \sqrt{\det G_f} = 2A_f \quad \text{(fg-metric-area)} .

    It is symmetric positive definite on every face of positive area, invariant under rigid
    motions (and reflections) of the mesh, and scales like length².

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology

    Returns
    -------
    G : (m, 2, 2) float array
        In the reference coordinates of :func:`face_jacobians` (units: length²).

    Raises
    ------
    MeshError
        On zero-area faces (named), where :math:`G_f` is singular.
    ValueError
        If the entries of :math:`G_f` overflow (coordinates beyond about 1e154).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])
    >>> G = ddg.face_metric(V, [[0, 1, 2]])
    >>> G[0].tolist(), float(np.sqrt(np.linalg.det(G[0])))    # sqrt(det G) = 2A = 2
    ([[4.0, 0.0], [0.0, 1.0]], 2.0)
    """
    DX = face_jacobians(V, F)
    _unit_jacobians(DX, "the face metric")  # zero-area faces are named here
    G = np.einsum("fia,fib->fab", DX, DX)
    if not np.isfinite(G).all():
        bad = np.flatnonzero(~np.isfinite(G).all(axis=(1, 2)))
        raise ValueError(f"the face metric overflows on faces {_listing(bad[:10])}"
                         f"{' ...' if bad.size > 10 else ''}: the coordinates are too large "
                         "(beyond about 1e154) for squared lengths; rescale the mesh")
    return G


def _unit_jacobians(DX, what: str):
    """``(DX / s, s, G / s², det(G / s²))`` with the per-face scale ``s = max |DX|``.

    Working with the rescaled differential keeps every product representable at any
    coordinate scale; zero-area faces (``det = 0``) raise a :class:`MeshError` naming them.
    """
    s = np.abs(DX).max(axis=(1, 2))
    safe = np.where(s > 0, s, 1.0)
    D = DX / safe[:, None, None]
    G = np.einsum("fia,fib->fab", D, D)
    det = G[:, 0, 0] * G[:, 1, 1] - G[:, 0, 1] * G[:, 1, 0]
    ok = (s > 0) & (det > 0)
    if not ok.all():
        raise _zero_area_error(np.where(ok, 1.0, 0.0), what)
    return D, s, G, det


def face_gradient_from_metric(V, F, f) -> np.ndarray:
    r"""Gradient of a piecewise-linear function through reference coordinates,
    eq. (fg-reference-gradient).

    On face ``f`` the function pulled back to the reference triangle,
    :math:`\tilde f = f \circ X_f`, is affine with gradient
    :math:`\nabla_{\mathbb{R}^2}\tilde f = (f_j - f_i,\ f_k - f_i)^\top`; the surface gradient
    is (lecture 004, section 3.1)

    .. math::
        \nabla_h f|_f = DX_f\, G_f^{-1}\, \nabla_{\mathbb{R}^2} (f \circ X_f) .

    It is the unique tangent vector :math:`g` with :math:`DX_f^\top g = \nabla\tilde f`
    (the chain rule) and equals :func:`face_gradient` and, for the hat functions,
    :math:`(x_k - x_j)^\perp / 2A_f` of :func:`hat_function_gradients`. Computed with the
    per-face rescaled :math:`DX_f` so that it works at any coordinate scale.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like or Topology
    f : (n,) array_like
        Vertex values.

    Returns
    -------
    g : (m, 3) float array
        Tangent to each face (units of ``f`` per length).

    Raises
    ------
    MeshError
        On zero-area faces (named).
    ValueError
        If ``f`` does not have one value per vertex, or holds NaN or infinite values.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])
    >>> ddg.face_gradient_from_metric(V, [[0, 1, 2]], [0.0, 2.0, 1.0]).tolist()
    [[1.0, 1.0, 0.0]]
    """
    V, F, _ = as_mesh(V, F)
    f = np.asarray(f, dtype=float)
    if f.shape != (len(V),):
        raise ValueError(f"f must have shape ({len(V)},), got {f.shape}")
    if not np.isfinite(f).all():
        raise ValueError("f has NaN or infinite values")
    D, s, G, det = _unit_jacobians(face_jacobians(V, F), "the gradient")
    fc = f[F]
    d = np.stack([fc[:, 1] - fc[:, 0], fc[:, 2] - fc[:, 0]], axis=1)  # grad of f o X_f
    # G^{-1} d for the rescaled metric (G / s²), by the 2 x 2 adjugate
    c0 = (G[:, 1, 1] * d[:, 0] - G[:, 0, 1] * d[:, 1]) / det
    c1 = (G[:, 0, 0] * d[:, 1] - G[:, 1, 0] * d[:, 0]) / det
    # DX G^{-1} d = (D s)(G s²)^{-1} d = D (G)^{-1} d / s
    return (D[:, :, 0] * c0[:, None] + D[:, :, 1] * c1[:, None]) / s[:, None]
