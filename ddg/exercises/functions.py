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
``local-mass-matrix``        derivation: ``fn(A) -> (3, 3)`` (or a sympy ``Matrix`` in the
                             symbol ``A``), the entries :math:`\\int_T B_a B_b\\,dA` on a
                             triangle of area ``A``
``reference-gradient``       derivation: ``fn(DX, g) -> (3,)``, the surface gradient
                             :math:`DX\\,G^{-1} g` of a function whose pull-back to the reference
                             triangle has gradient ``g``, for the ``(3, 2)`` differential ``DX``
===========================  ====================================================================

The derivation exercises compare the reader's formula with the truth on random inputs (fixed
seeds) and recognise the typical wrong answers (a forgotten Jacobian, the lumped matrix, a
missing :math:`G^{-1}`, ...), naming the step of the derivation that went wrong.

Every check compares with a value worked out by hand, an identity, or the reference
implementation in :mod:`ddg.functions` on generated meshes with fixed seeds, and raises
``AssertionError`` with a message that says what differed.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..geometry import face_areas, face_normals, surface_area
from ..functions import barycentric_coordinates, face_gradient, hat_function_gradients
from ..laplacians import cotan_laplacian
from ..shapes import grid, torus
from . import exercise
from ._derivation import recognise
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


# --------------------------------------------------------------------------------------
# derivation exercises: the reader's answer is a formula (function or sympy expression)
# --------------------------------------------------------------------------------------

def _recognise(got, want, wrongs, what, tol=1e-10):
    """:func:`~ddg.exercises._derivation.recognise` with the tolerance relative to the largest
    entry of ``want`` (the entries of a gradient or a mass matrix share one scale)."""
    scale = max(float(np.abs(np.asarray(want, dtype=float)).max()), 1e-300)
    recognise(got, want, wrongs, what, rtol=0.0, atol=tol * scale)


# --------------------------------------------------------------------------------------
# local-mass-matrix
# --------------------------------------------------------------------------------------

ex = exercise("local-mass-matrix", "derive the local mass matrix ∫_T B_a B_b dA = A(1 + δ_ab)/12",
              CHAPTER)


def _mass_fn(answer):
    """The reader's answer as a function of the area A returning a (3, 3) array."""
    if callable(answer) and not hasattr(answer, "free_symbols"):
        fn = answer
    else:
        import sympy

        unknown = sorted(str(x) for x in answer.free_symbols if str(x) != "A")
        if unknown:
            raise AssertionError(f"the expression uses the symbols {unknown}; only A is allowed.")
        own = {str(x): x for x in answer.free_symbols}  # keep the reader's assumptions
        fn = sympy.lambdify([own.get("A", sympy.Symbol("A"))], answer, modules="numpy")

    def call(A):
        M = np.asarray(fn(float(A)), dtype=float)
        if M.shape != (3, 3):
            raise AssertionError(f"expected a (3, 3) matrix, got shape {M.shape}.")
        if not np.isfinite(M).all():
            raise AssertionError(f"the matrix for A = {A:g} has NaN or infinite entries.")
        return M
    return call


def _mass_wrongs(A):
    I, J = np.eye(3), np.ones((3, 3))
    return [
        (A / 9 * J, "A/9 everywhere is (∫B_a)(∫B_b)/A: the mean of a product is not the product "
                    "of the means. B_a B_b is quadratic; integrate ξ₁ξ₂ (1/24) and ξ₁² (1/12) "
                    "over the reference triangle."),
        (A / 3 * I, "this is the lumped (barycentric) mass matrix, the row sums of the "
                    "consistent one; the off-diagonal integrals ∫B_a B_b are not zero."),
        ((I + J) / 24, "the Jacobian is missing: dA = √det G_f dξ = 2A dξ, so multiply the "
                       "integrals over the reference triangle by 2A."),
        (A * (I + J) / 24, "the Jacobian is 2A, not A: the reference triangle has area ½, and "
                           "∫_T dA = A needs dA = 2A dξ."),
        (A / 12 * J, "the diagonal is too small: ∫B_a² = 2A/12 = A/6 (∫_ω ξ₁² dξ = 1/12 is "
                     "twice ∫_ω ξ₁ξ₂ dξ = 1/24)."),
        (A / 6 * I, "the off-diagonal integrals ∫B_a B_b = A/12 are missing."),
        (A / 6 * (I + J), "twice too large: ∫_ω ξ₁ξ₂ dξ = 1/24, times the Jacobian 2A gives A/12."),
        (A**2 / 12 * (I + J), "the matrix must scale like A (an integral over T), not like A²."),
    ]


@ex.add("triangles of areas 2.7, 0.5, 1 and 1e-6: M_T = A(1 + δ_ab)/12",
        hint="pull back to the reference triangle: B_a ∘ X_f ∈ {1 − ξ₁ − ξ₂, ξ₁, ξ₂} and "
             "dA = 2A dξ; ∫_ω ξ₁² dξ = 1/12, ∫_ω ξ₁ξ₂ dξ = 1/24.")
def _(answer):
    fn = _mass_fn(answer)
    for A in (2.7, 0.5, 1.0, 1e-6):
        want = A / 12 * (np.eye(3) + np.ones((3, 3)))
        _recognise(fn(A), want, _mass_wrongs(A), f"the matrix for A = {A:g}")


@ex.add("row sums are A/3 and all entries sum to A (since Σ_b B_b = 1)",
        hint="Σ_b ∫B_a B_b dA = ∫B_a dA = A/3 (a pyramid of height 1 over T).")
def _(answer):
    fn = _mass_fn(answer)
    for A in (0.3, 4.0):
        M = fn(A)
        _recognise(M.sum(axis=1), np.full(3, A / 3),
                   [(np.full(3, A / 4), "the rows sum to A/4: the diagonal must be twice the "
                                        "off-diagonal entries (A/6 and A/12)."),
                    (np.full(3, 2 * A / 3), "the rows sum to 2A/3: a factor 2 too much.")],
                   f"row sums for A = {A:g}")
        _recognise(M.sum(), A, [], f"sum of all entries for A = {A:g}")


@ex.add("assembled over a curved mesh, uᵀMv equals ∫_M u v dA of two PL functions "
        "(edge-midpoint quadrature, exact for quadratics)",
        hint="the matrix of one triangle is all you need: M = Σ_T (its 3 × 3 block at the "
             "corners of T), with the area of each face.")
def _(answer):
    fn = _mass_fn(answer)
    V, F = _noisy_sphere(30)
    A = face_areas(V, F)
    rng = np.random.default_rng(31)
    u, v = rng.standard_normal(len(V)), rng.standard_normal(len(V))
    uc, vc = u[F], v[F]
    got = sum(uc[f] @ fn(A[f]) @ vc[f] for f in range(len(F)))
    mid_u = 0.5 * (uc + uc[:, [1, 2, 0]])
    mid_v = 0.5 * (vc + vc[:, [1, 2, 0]])
    want = float(np.sum(A / 3 * np.einsum("fc,fc->f", mid_u, mid_v)))
    _recognise(got, want, [], "uᵀ M v", tol=1e-10)


# --------------------------------------------------------------------------------------
# reference-gradient
# --------------------------------------------------------------------------------------

ex = exercise("reference-gradient", "derive the gradient through reference coordinates, "
              "DX G⁻¹ ∇(f ∘ X)", CHAPTER)


def _rg_values(fn, DXs, gs):
    out = []
    for D, g in zip(DXs, gs):
        v = np.asarray(call_on_copies(fn, D, g), dtype=float)
        if v.shape != (3,):
            raise AssertionError(f"return the gradient as a vector in space, shape (3,); got "
                                 f"shape {v.shape}" + (" — G⁻¹ g are its coordinates in the "
                                                       "basis DX; multiply by DX." if v.shape
                                                       == (2,) else "."))
        out.append(v)
    out = np.array(out)
    if not np.isfinite(out).all():
        raise AssertionError("the result has NaN or infinite entries.")
    return out


def _rg_truth_and_wrongs(DXs, gs):
    G = np.einsum("kia,kib->kab", DXs, DXs)
    Ginv = np.linalg.inv(G)
    sq = np.sqrt(np.linalg.det(G))[:, None]
    want = np.einsum("kia,kab,kb->ki", DXs, Ginv, gs)
    return want, [
        (np.einsum("kia,ka->ki", DXs, gs),
         "DX g is missing G⁻¹: the chain rule says DXᵀ ∇f = g, and DXᵀ (DX g) = G g ≠ g "
         "unless the edges are orthonormal. Solve G c = g for the coordinates c first."),
        (np.einsum("kia,kab,kb->ki", DXs, G, gs),
         "G instead of G⁻¹: the metric converts the reference gradient to coordinates by its "
         "inverse (DXᵀ DX c = g)."),
        (want * sq, "an extra factor √det G = 2A: the gradient has no area factor."),
        (want / sq, "an extra factor 1/√det G = 1/(2A): that belongs to (x_k − x_j)^⊥/2A, "
                    "not to DX G⁻¹ g."),
        (-want, "wrong sign."),
    ]


def _random_jacobians(seed, k):
    rng = np.random.default_rng(seed)
    D = rng.standard_normal((k, 3, 2))
    return D, rng.standard_normal((k, 2))


@ex.add("40 random differentials DX (3 × 2) and reference gradients g: DX (DXᵀDX)⁻¹ g",
        hint="write the gradient as ∇f = DX c (it is tangent), and the chain rule "
             "∇(f ∘ X) = DXᵀ ∇f gives DXᵀDX c = g.")
def _(fn):
    D, g = _random_jacobians(40, 40)
    want, wrongs = _rg_truth_and_wrongs(D, g)
    _recognise(_rg_values(fn, D, g), want, wrongs, "gradient for random DX, g")


@ex.add("the chain rule holds, DXᵀ ∇f = g, and ∇f is tangent (orthogonal to both columns' "
        "cross product) — also for long thin triangles",
        hint="tangent means ∇f is a combination of the two columns of DX.")
def _(fn):
    D, g = _random_jacobians(41, 20)
    D[10:, :, 1] = D[10:, :, 0] + 1e-3 * D[10:, :, 1]                    # nearly degenerate
    got = _rg_values(fn, D, g)
    want, wrongs = _rg_truth_and_wrongs(D, g)
    chain = np.einsum("kia,ki->ka", D, got)
    n = np.cross(D[:, :, 0], D[:, :, 1])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    normal = np.einsum("ki,ki->k", got, n) / np.linalg.norm(got, axis=1)
    if not np.abs(normal).max() <= 1e-9:
        raise AssertionError(f"the result has a normal component (relative {np.abs(normal).max():.1e}); "
                             "the gradient must lie in the span of the columns of DX.")
    _recognise(chain, g, [(np.einsum("kab,kb->ka", np.einsum("kia,kib->kab", D, D), g),
                           "DXᵀ of your result is G g: G⁻¹ is missing.")],
               "DXᵀ ∇f", tol=1e-7)


@ex.add("hat functions: with g ∈ {(−1, −1), (1, 0), (0, 1)} and DX = [x_j − x_i | x_k − x_i] "
        "of 30 random triangles in space, the result is (x_k − x_j)^⊥/2A and cyclically",
        hint="B_i ∘ X = 1 − ξ₁ − ξ₂, B_j ∘ X = ξ₁, B_k ∘ X = ξ₂.")
def _(fn):
    V = np.random.default_rng(42).standard_normal((90, 3))
    F = np.arange(90).reshape(30, 3)
    X = V[F]
    D = np.stack([X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]], axis=2)
    want = hat_function_gradients(V, F)
    for c, gc in enumerate(([-1.0, -1.0], [1.0, 0.0], [0.0, 1.0])):
        g = np.broadcast_to(gc, (30, 2)).copy()
        _, wrongs = _rg_truth_and_wrongs(D, g)
        _recognise(_rg_values(fn, D, g), want[:, c], wrongs, f"hat gradient of corner {c}")


def _height_field(seed=0, n=8, amplitude=0.3):
    """A jittered grid lifted to random heights (see :func:`ddg.exercises._samples.height_field`)."""
    return _hf(seed, n, amplitude, kind="jittered")
