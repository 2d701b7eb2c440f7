"""Exercises of the chapter "Functions on meshes and their gradients".

===========================  ====================================================================
name                         the reader implements
===========================  ====================================================================
``barycentric-coordinates``  ``fn(V, F, faces, points) -> (k, 3)``: barycentric coordinates of
                             ``points[r]`` in face ``faces[r]`` as ratios of signed areas
``hat-gradients``            ``fn(V, F) -> (m, 3, 3)``: ``[f, c]`` is the gradient of the hat
                             function of vertex ``F[f, c]`` on face ``f``,
                             :math:`(x_k - x_j)^\\perp / 2A_T`
``face-gradient``            ``fn(V, F, f) -> (m, 3)``: the gradient of the piecewise-linear
                             function with vertex values ``f`` on every face
``gradient-operator``        ``fn(V, F) -> (3m, n)`` sparse matrix ``G`` in igl's layout (row
                             ``d * m + f`` holds component ``d`` on face ``f``)
``dirichlet-energy``         ``fn(V, F, f) -> float``: :math:`\\tfrac12\\int_M |\\nabla f|^2\\,dA`
                             of the piecewise-linear function with vertex values ``f``
===========================  ====================================================================

Every check compares with a value worked out by hand, an identity, or the reference
implementation in :mod:`ddg.operators` on generated meshes with fixed seeds, and raises
``AssertionError`` with a message that says what differed.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..geometry import face_areas, face_normals, surface_area
from ..operators import (
    barycentric_coordinates,
    cotan_laplacian,
    face_gradient,
    hat_function_gradients,
)
from ..shapes import grid, torus
from . import exercise
from ._calls import call_on_copies
from ._samples import height_field as _hf
from ._samples import noisy_sphere as _noisy_sphere

__all__: list[str] = []

CHAPTER = "Functions on meshes and their gradients"


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------

def _as_result(out, shape, what="the result"):
    out = np.asarray(out, dtype=float)
    if out.shape != shape:
        raise AssertionError(f"expected {what} of shape {shape}, got {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError(f"{what} has NaN or infinite entries.")
    return out


def _close(got, want, tol, what, relative=False):
    """Max-norm comparison; ``relative`` scales ``tol`` by the largest entry of ``want``."""
    got = np.asarray(got, dtype=float)
    want = np.asarray(want, dtype=float)
    scale = max(float(np.abs(want).max()), 1e-300) if relative else 1.0
    err = np.abs(got - want)
    if not err.max() <= tol * scale:
        idx = np.unravel_index(int(np.argmax(err)), err.shape)
        r = idx[0] if err.ndim > 1 else idx
        g = got[idx[0]] if err.ndim > 1 else got[idx]
        w = want[idx[0]] if err.ndim > 1 else want[idx]
        raise AssertionError(
            f"{what}: entry {tuple(int(i) for i in np.atleast_1d(r))} is "
            f"{np.round(np.asarray(g), 6).tolist()}, "
            f"expected {np.round(np.asarray(w), 6).tolist()} "
            f"(max error {err.max():.2e}, tolerance {tol * scale:.1e}).")






_TRI = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])   # area 1, counter-clockwise
_RIGHT = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])  # legs 1, area 1/2
_ONE = np.array([[0, 1, 2]])


# --------------------------------------------------------------------------------------
# barycentric-coordinates
# --------------------------------------------------------------------------------------

ex = exercise("barycentric-coordinates", "barycentric coordinates as ratios of signed areas",
              CHAPTER)


def _bary_call(fn, V, F, faces, points):
    out = call_on_copies(fn, V, F, faces, points)
    return _as_result(out, (len(faces), 3), "the coordinates")


@ex.add("the corners of a triangle get (1,0,0), (0,1,0), (0,0,1), its centroid (1/3, 1/3, 1/3)",
        hint="λ_i(p) = A(p, x_j, x_k) / A(x_i, x_j, x_k): the triangle opposite x_i, with p "
             "in place of x_i.")
def _(fn):
    P = np.vstack([_TRI, _TRI.mean(axis=0)])
    lam = _bary_call(fn, _TRI, _ONE, np.zeros(4, dtype=np.int64), P)
    want = np.vstack([np.eye(3), np.full((1, 3), 1 / 3)])
    _close(lam, want, 1e-14, "coordinates of the corners and the centroid")


@ex.add("area ratios by hand in the triangle (0,0), (2,0), (0,1): p = (1/2, 1/4) gives "
        "(1/2, 1/4, 1/4)",
        hint="A(p, x_j, x_k) = ½ ⟨(x_j − p) × (x_k − p), n_T⟩ with the unit normal n_T.")
def _(fn):
    lam = _bary_call(fn, _TRI, _ONE, np.array([0]), np.array([[0.5, 0.25, 0.0]]))
    _close(lam, np.array([[0.5, 0.25, 0.25]]), 1e-14, "coordinates of (1/2, 1/4)")


@ex.add("signed: points outside the triangle get negative coordinates, e.g. (−1, 1/2) gives "
        "(1, −1/2, 1/2)",
        hint="do not take the absolute value (or the norm) of the cross product: project it on "
             "the face normal, which keeps its sign.")
def _(fn):
    P = np.array([[-1.0, 0.5, 0], [3, 0, 0], [1, 1, 0]])
    lam = _bary_call(fn, _TRI, _ONE, np.zeros(3, dtype=np.int64), P)
    want = np.array([[1.0, -0.5, 0.5], [-0.5, 1.5, 0.0], [-0.5, 0.5, 1.0]])
    _close(lam, want, 1e-14, "coordinates of points outside the triangle")


@ex.add("in 3D, on a noisy icosphere: rows sum to 1 and Σ_c λ_c x_c reproduces the point "
        "(points inside and outside the faces, in the faces' planes)",
        hint="measure the signed areas along the normal of each face; vectorise over the rows.")
def _(fn):
    V, F = _noisy_sphere(2)
    rng = np.random.default_rng(3)
    faces = rng.integers(0, len(F), 200)
    lam0 = 1.6 * rng.dirichlet(np.ones(3), 200) - 0.2   # rows sum to 1, some entries < 0
    P = np.einsum("kc,kci->ki", lam0, V[F[faces]])
    lam = _bary_call(fn, V, F, faces, P)
    _close(lam.sum(axis=1), np.ones(200), 1e-12, "sum of the coordinates")
    _close(np.einsum("kc,kci->ki", lam, V[F[faces]]), P, 1e-12, "Σ λ_c x_c")


@ex.add("points off the face's plane are treated as their projection onto it, and the result "
        "equals ddg.barycentric_coordinates on a height field",
        hint="the component of p along n_T drops out of ⟨(x_j − p) × (x_k − p), n_T⟩.")
def _(fn):
    V, F = _height_field(4)
    rng = np.random.default_rng(5)
    faces = rng.integers(0, len(F), 100)
    lam0 = rng.dirichlet(np.ones(3), 100)
    P = np.einsum("kc,kci->ki", lam0, V[F[faces]])
    N = face_normals(V, F)[faces]
    off = P + 0.05 * rng.standard_normal((100, 1)) * N
    _close(_bary_call(fn, V, F, faces, off), lam0, 1e-12, "coordinates of lifted points")
    _close(_bary_call(fn, V, F, faces, P), barycentric_coordinates(V, F, faces, P), 1e-12,
           "coordinates compared with ddg")


# --------------------------------------------------------------------------------------
# hat-gradients
# --------------------------------------------------------------------------------------

ex = exercise("hat-gradients", "gradients of the hat functions, (x_k − x_j)^⊥ / 2A_T", CHAPTER)


def _vf_call(fn, V, F, shape):
    out = call_on_copies(fn, V, F)
    return _as_result(out, shape)


@ex.add("the right triangle (0,0), (1,0), (0,1): ∇B = (−1,−1,0), (1,0,0), (0,1,0)",
        hint="w^⊥ = n_T × w rotates w by +90° in the face plane (counter-clockwise seen from "
             "the side n_T points to).")
def _(fn):
    g = _vf_call(fn, _RIGHT, _ONE, (1, 3, 3))
    want = np.array([[-1.0, -1, 0], [1, 0, 0], [0, 1, 0]])
    _close(g[0], want, 1e-14, "hat gradients of the right triangle (row = corner)")


@ex.add("B_i is one at x_i and zero on the opposite edge: ∇B_c · (x_c − x_{c+1}) = 1 and "
        "∇B_c · (x_{c+2} − x_{c+1}) = 0 on a noisy icosphere",
        hint="the gradient is orthogonal to the opposite edge, has length 1/height and points "
             "towards x_i; check the direction of your rotation.")
def _(fn):
    V, F = _noisy_sphere(4)
    g = _vf_call(fn, V, F, (len(F), 3, 3))
    X = V[F]
    up = np.einsum("fci,fci->fc", g, X - X[:, [1, 2, 0]])
    along = np.einsum("fci,fci->fc", g, X[:, [2, 0, 1]] - X[:, [1, 2, 0]])
    _close(up, np.ones_like(up), 1e-10, "∇B_c · (x_c − x_{c+1})")
    _close(along, np.zeros_like(along), 1e-10, "∇B_c · (x_{c+2} − x_{c+1})")


@ex.add("tangent to the faces, and the three gradients of a face sum to zero "
        "(partition of unity)",
        hint="use n_T × (x_k − x_j): a vector in the face plane.")
def _(fn):
    V, F = _height_field(6)
    g = _vf_call(fn, V, F, (len(F), 3, 3))
    N = face_normals(V, F)
    scale = np.abs(g).max()
    _close(np.einsum("fci,fi->fc", g, N) / scale, np.zeros((len(F), 3)), 1e-12,
           "normal component ∇B · n_T (relative)")
    _close(g.sum(axis=1) / scale, np.zeros((len(F), 3)), 1e-12, "∇B_i + ∇B_j + ∇B_k (relative)")


@ex.add("gradients scale like 1/length: s · fn(s V, F) = fn(V, F) for s = 1e-3 and 1e3",
        hint="divide by 2A_T (twice the area), which scales like length²; the rotated edge "
             "scales like length.")
def _(fn):
    V, F = _noisy_sphere(5, s=1)
    ref = _vf_call(fn, V, F, (len(F), 3, 3))
    for s in (1e-3, 1e3):
        _close(_vf_call(fn, s * V, F, (len(F), 3, 3)) * s, ref, 1e-10,
               f"s · ∇B for the mesh scaled by {s:g}", relative=True)


@ex.add("equals ddg.hat_function_gradients on a torus with random diagonals",
        hint="vectorise: e = X[:, [2, 0, 1]] − X[:, [1, 2, 0]] is the edge opposite each corner.")
def _(fn):
    V, F = torus(1.0, 0.4, 12, 6, diagonal="random", seed=7)
    _close(_vf_call(fn, V, F, (len(F), 3, 3)), hat_function_gradients(V, F), 1e-12,
           "hat gradient", relative=True)


# --------------------------------------------------------------------------------------
# face-gradient
# --------------------------------------------------------------------------------------

ex = exercise("face-gradient", "the gradient of a piecewise-linear function on every face",
              CHAPTER)


def _fg_call(fn, V, F, f):
    out = call_on_copies(fn, V, F, f)
    return _as_result(out, (len(F), 3), "the face gradients")


@ex.add("one triangle by hand: f = (0, 2, 1) on (0,0), (2,0), (0,1) has ∇f = (1, 1, 0)",
        hint="∇f|_T = (f_j − f_i) ∇B_j + (f_k − f_i) ∇B_k.")
def _(fn):
    g = _fg_call(fn, _TRI, _ONE, np.array([0.0, 2.0, 1.0]))
    _close(g, np.array([[1.0, 1.0, 0.0]]), 1e-14, "gradient of f = (0, 2, 1)")


@ex.add("constants have zero gradient and linear functions are exact on a jittered planar grid",
        hint="with the partition of unity Σ ∇B = 0 a constant drops out exactly.")
def _(fn):
    V, F = grid(6, 5, kind="jittered", seed=8)
    _close(_fg_call(fn, V, F, np.full(len(V), 3.7)), np.zeros((len(F), 3)), 1e-12,
           "gradient of a constant")
    a = np.array([0.3, -1.2, 0.0])
    g = _fg_call(fn, V, F, V @ a + 0.5)
    _close(g, np.broadcast_to(a, g.shape), 1e-12, "gradient of x ↦ a·x + 0.5")


@ex.add("an affine function a·x on a curved mesh: the gradient is the projection "
        "a − (a·n_T) n_T onto every face plane",
        hint="the gradient lives in the plane of the face; (x_k − x_j)^⊥ must be rotated "
             "inside that plane, n_T × (x_k − x_j).")
def _(fn):
    V, F = _noisy_sphere(9)
    a = np.array([0.5, -0.25, 1.0])
    N = face_normals(V, F)
    want = a - (N @ a)[:, None] * N
    _close(_fg_call(fn, V, F, V @ a), want, 1e-12, "gradient of a·x")


@ex.add("equals ddg.face_gradient for random values on a torus with random diagonals",
        hint="use the vertex values at the corners, f[F] of shape (m, 3).")
def _(fn):
    V, F = torus(1.0, 0.4, 12, 6, diagonal="random", seed=10)
    u = np.random.default_rng(11).standard_normal(len(V))
    _close(_fg_call(fn, V, F, u), face_gradient(V, F, u), 1e-12, "face gradient", relative=True)


# --------------------------------------------------------------------------------------
# gradient-operator
# --------------------------------------------------------------------------------------

ex = exercise("gradient-operator", "the gradient as a sparse (3m, n) matrix in igl's layout",
              CHAPTER)


def _G_call(fn, V, F):
    G = call_on_copies(fn, V, F)
    if not sp.issparse(G):
        raise AssertionError(f"expected a scipy.sparse matrix, got {type(G).__name__}.")
    G = sp.csr_matrix(G, dtype=float)
    m, n = len(F), len(V)
    if G.shape != (3 * m, n):
        raise AssertionError(f"expected shape (3m, n) = {(3 * m, n)}, got {G.shape}.")
    if not np.isfinite(G.data).all():
        raise AssertionError("the matrix has NaN or infinite entries.")
    return G


@ex.add("shape (3m, n), at most 3 non-zeros per row, and G @ 1 = 0",
        hint="row d·m + f has the d-th components of the three hat gradients of face f, in "
             "the columns F[f, 0], F[f, 1], F[f, 2].")
def _(fn):
    V, F = _noisy_sphere(12)
    G = _G_call(fn, V, F)
    G.eliminate_zeros()
    per_row = np.diff(G.indptr)
    if per_row.max() > 3:
        raise AssertionError(f"a row has {per_row.max()} non-zeros; each row belongs to one face "
                             "and touches only its three vertices.")
    _close(G @ np.ones(len(V)), np.zeros(3 * len(F)), 1e-10, "G @ ones")


@ex.add("igl's layout: (G @ u).reshape(3, m).T equals ddg.face_gradient(V, F, u)",
        hint="row index d * m + f (all x components first, then all y, then all z), not "
             "3 * f + d.")
def _(fn):
    V, F = _height_field(13)
    G = _G_call(fn, V, F)
    u = np.random.default_rng(14).standard_normal(len(V))
    m = len(F)
    want = face_gradient(V, F, u)
    got = (G @ u).reshape(3, m).T
    interleaved = (G @ u).reshape(m, 3)
    if np.allclose(interleaved, want, atol=1e-10) and not np.allclose(got, want, atol=1e-10):
        raise AssertionError("your rows are ordered 3 * f + d (interleaved); igl and ddg use "
                             "d * m + f.")
    _close(got, want, 1e-10, "(G @ u).reshape(3, m).T", relative=True)


@ex.add("−Gᵀ diag(A, A, A) G equals the cotan stiffness matrix on a torus",
        hint="this holds for the exact hat gradients; check the factor 1/(2A_T).")
def _(fn):
    V, F = torus(1.0, 0.4, 10, 5, diagonal="random", seed=15)
    G = _G_call(fn, V, F)
    A = face_areas(V, F)
    K = (-(G.T @ sp.diags(np.tile(A, 3)) @ G)).toarray()
    _close(K, cotan_laplacian(V, F).toarray(), 1e-10, "−Gᵀ M_F G", relative=True)


# --------------------------------------------------------------------------------------
# dirichlet-energy
# --------------------------------------------------------------------------------------

ex = exercise("dirichlet-energy", "the Dirichlet energy ½∫|∇f|² of a piecewise-linear function",
              CHAPTER)


def _E_call(fn, V, F, f):
    out = call_on_copies(fn, V, F, f)
    try:
        e = float(np.asarray(out, dtype=float).reshape(()))
    except (TypeError, ValueError):
        raise AssertionError(f"expected one number, got {np.shape(out)}.") from None
    if not np.isfinite(e):
        raise AssertionError(f"the energy is {e}.")
    return e


def _energy_close(got, want, rtol, what):
    if not abs(got - want) <= rtol * max(abs(want), 1e-300):
        raise AssertionError(f"{what}: got {got:.12g}, expected {want:.12g} "
                             f"(relative error {abs(got - want) / max(abs(want), 1e-300):.1e}).")


@ex.add("one right triangle with legs 1 and f = (0, 1, 0): E = ½ · |T| · |∇f|² = 1/4",
        hint="E(f) = ½ Σ_T A_T |∇f|_T|²: do not forget the ½.")
def _(fn):
    _energy_close(_E_call(fn, _RIGHT, _ONE, np.array([0.0, 1.0, 0.0])), 0.25, 1e-13,
                  "energy of the hat function of vertex 1")


@ex.add("zero for constants; ½ |a|² · area for a·x on a jittered planar grid",
        hint="the gradient of an affine function is exact on a planar mesh.")
def _(fn):
    V, F = grid(7, 6, kind="jittered", seed=16, size=(2.0, 1.5))
    e0 = _E_call(fn, V, F, np.full(len(V), -2.5))
    if not abs(e0) <= 1e-12:
        raise AssertionError(f"the energy of a constant is {e0:.3e}, expected 0.")
    a = np.array([1.5, -0.5, 0.0])
    _energy_close(_E_call(fn, V, F, V @ a), 0.5 * (a @ a) * surface_area(V, F), 1e-12,
                  "energy of a·x")


@ex.add("equals −½ fᵀ L_w f for random f on a noisy icosphere and a height field",
        hint="sum over faces of ½ A_T |∇f|_T|², or the quadratic form with the cotan matrix.")
def _(fn):
    for seed, (V, F) in enumerate((_noisy_sphere(17), _height_field(18))):
        u = np.random.default_rng(19 + seed).standard_normal(len(V))
        want = -0.5 * u @ (cotan_laplacian(V, F) @ u)
        _energy_close(_E_call(fn, V, F, u), want, 1e-11, "Dirichlet energy")


@ex.add("scale invariance on surfaces: fn(s V, F, f) = fn(V, F, f) for s = 1e-3 and 1e3",
        hint="|∇f|² scales like 1/length² and the area like length²; use the true face areas.")
def _(fn):
    V, F = _noisy_sphere(20, s=1)
    u = V[:, 0] ** 2 - V[:, 1] * V[:, 2]
    want = _E_call(fn, V, F, u)
    for s in (1e-3, 1e3):
        _energy_close(_E_call(fn, s * V, F, u), want, 1e-10,
                      f"energy on the mesh scaled by {s:g}")


def _height_field(seed=0, n=8, amplitude=0.3):
    """A jittered grid lifted to random heights (see :func:`ddg.exercises._samples.height_field`)."""
    return _hf(seed, n, amplitude, kind="jittered")
