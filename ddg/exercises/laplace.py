"""Exercises of the chapter "The Laplace–Beltrami operator".

=============================  ================================================================
name                           the reader implements
=============================  ================================================================
``uniform-laplacian``          ``fn(V, F) -> (n, n)`` the normalized uniform Laplacian
                               :math:`D^{-1}A - I` (``V`` is not used: that is the point)
``cotan-weights``              ``fn(V, F) -> (n_e,)`` the cotan weights
                               :math:`\\tfrac12(\\cot\\alpha_{ij} + \\cot\\beta_{ij})` in the
                               order of ``Topology(F).edges``
``cotan-laplacian``            ``fn(V, F) -> (n, n)`` the stiffness matrix :math:`L_w`
                               (negative semi-definite, igl's sign)
``pointwise-laplacian``        ``fn(V, F, f) -> (n,)`` the pointwise Laplace–Beltrami
                               :math:`M^{-1}L_w f` with the mixed vertex areas
``implicit-smoothing-step``    ``fn(V, F, u, t) -> (n,)`` one backward-Euler heat step,
                               :math:`(M - tL_w)u_1 = M u` with the barycentric mass
``cotan-edge-weight``          derivation: the weight of an edge from its two opposite
                               angles, ``fn(alpha, beta)`` or a sympy expression in
                               ``alpha, beta``
``dirichlet-energy-triangle``  derivation: :math:`\\tfrac12\\int_T\\lVert\\nabla f\\rVert^2` of
                               the linear interpolant on one triangle, ``fn(f1, f2, f3,
                               theta1, theta2, theta3)`` or a sympy expression in these names
=============================  ================================================================

Matrices may be returned dense or as SciPy sparse matrices. Every check compares with a value
worked out by hand, an identity, or the reference implementation in :mod:`ddg.laplacians` on
generated meshes with fixed seeds, and raises ``AssertionError`` saying what differed.

The two derivation exercises take a formula: a function of the named arguments (NumPy or
sympy inside) or a sympy expression in symbols with those names. The checks evaluate it at
random arguments (fixed seeds); when the answer equals a typical wrong formula (a missing
½, tangent for cotangent, a swapped angle, the other sign) the message names the step of the
derivation that produced it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..geometry import vertex_areas
from ..mesh import Topology
from ..laplacians import (
    ImplicitDiffusion,
    cotan_laplacian,
    cotan_weights,
    laplace_beltrami,
    uniform_laplacian,
)
from ..shapes import genus_surface, grid, icosphere, torus
from . import exercise
from ._derivation import formula, recognise
from ._calls import call_on_copies
from ._samples import height_field as _hf
from ._samples import noisy_sphere as _noisy_sphere

__all__: list[str] = []

CHAPTER = "The Laplace–Beltrami operator"


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------

def _dense(A, shape, what):
    """The reader's matrix (dense or sparse) as a dense float array of the given shape."""
    A = A.toarray() if sp.issparse(A) else np.asarray(A, dtype=float)
    if A.shape != shape:
        raise AssertionError(f"{what}: expected shape {shape}, got {A.shape}.")
    if not np.isfinite(A).all():
        raise AssertionError(f"{what} has NaN or infinite entries.")
    return A.astype(float)


def _call(fn, *args):
    """Call the reader's function on copies; complain if it modified its inputs."""
    return call_on_copies(fn, *args)


def _vector(out, n, what):
    out = np.asarray(out, dtype=float)
    if out.shape != (n,):
        raise AssertionError(f"{what}: expected an array of shape ({n},), got {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError(f"{what} has NaN or infinite entries.")
    return out


def _close(got, want, tol, what):
    err = np.abs(np.asarray(got) - np.asarray(want))
    if not err.max() <= tol:
        idx = np.unravel_index(np.argmax(err), err.shape)
        raise AssertionError(f"{what}: entry {tuple(int(i) for i in idx)} is {float(np.asarray(got)[idx]):.6g}, "
                             f"expected {float(np.asarray(want)[idx]):.6g} (max error {err.max():.2e}, "
                             f"tolerance {tol:.0e}).")






# a one-ring: vertex 0 in the middle of a regular hexagon, plus one extra vertex 7 attached
# to the outer vertices 1 and 2 (so the valences are 6, 4, 4, 3, 3, 3, 3, 2)
_RING_V = np.vstack([[0.0, 0, 0], [[np.cos(a), np.sin(a), 0] for a in np.arange(6) * np.pi / 3],
                     [[1.2, 1.0, 0]]])
_RING_F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5], [0, 5, 6], [0, 6, 1], [1, 7, 2]])

# a flap whose shared edge (0, 1) is not Delaunay: both opposite angles are 2 atan(5) > 90°
_FLAP_V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 0.1, 0], [0.5, -0.1, 0]])
_FLAP_F = np.array([[0, 1, 2], [1, 0, 3]])


# --------------------------------------------------------------------------------------
# uniform-laplacian
# --------------------------------------------------------------------------------------

ex = exercise("uniform-laplacian", "the normalized uniform (umbrella) Laplacian D⁻¹A − I", CHAPTER)


@ex.add("a hand-worked one-ring: row 0 is −1 on the diagonal and 1/6 at the six neighbours; "
        "vertex 7 (two neighbours) has 1/2",
        hint="(L f)_i = (1/|N(i)|) Σ_j (f_j − f_i): the diagonal is −1, a neighbour gets 1/valence.")
def _(fn):
    L = _dense(_call(fn, _RING_V, _RING_F), (8, 8), "the uniform Laplacian")
    want0 = np.array([-1.0] + [1 / 6] * 6 + [0.0])
    _close(L[0], want0, 1e-14, "row 0 (the centre of the hexagon)")
    want7 = np.zeros(8)
    want7[[1, 2]] = 0.5
    want7[7] = -1.0
    _close(L[7], want7, 1e-14, "row 7 (a boundary vertex with two neighbours)")


@ex.add("rows sum to zero and constants are in the kernel (torus, jittered grid, genus-2 surface)",
        hint="every row: the neighbour weights 1/|N(i)| sum to one, minus one on the diagonal.")
def _(fn):
    for V, F in (torus(1.0, 0.4, 12, 6, diagonal="random", seed=1), grid(5, 4, "jittered"),
                 genus_surface(2, 0)):
        L = _dense(_call(fn, V, F), (len(V), len(V)), "the uniform Laplacian")
        _close(L @ np.ones(len(V)), np.zeros(len(V)), 1e-13, "L @ ones")


@ex.add("it sees only the connectivity: moving the vertices does not change it",
        hint="do not use V at all.")
def _(fn):
    V, F = _noisy_sphere(2)
    L1 = _dense(_call(fn, V, F), (len(V), len(V)), "the uniform Laplacian")
    L2 = _dense(_call(fn, 3.0 * V[:, [2, 0, 1]] + 1.0, F), (len(V), len(V)), "the uniform Laplacian")
    _close(L1, L2, 0.0, "uniform Laplacian after moving the vertices")


@ex.add("equals ddg.uniform_laplacian(F) on a torus with random diagonals and a Delaunay grid "
        "(not symmetric where valences differ)",
        hint="the normalized operator is D⁻¹A − I, not the graph Laplacian A − D.")
def _(fn):
    for V, F in (torus(1.0, 0.4, 10, 6, diagonal="random", seed=3), grid(6, 6, "delaunay", seed=2)):
        _close(_dense(_call(fn, V, F), (len(V), len(V)), "the uniform Laplacian"),
               uniform_laplacian(F, n_vertices=len(V)).toarray(), 1e-14, "uniform Laplacian")


# --------------------------------------------------------------------------------------
# cotan-weights
# --------------------------------------------------------------------------------------

ex = exercise("cotan-weights", "cotan edge weights ½(cot α + cot β)", CHAPTER)


@ex.add("equilateral triangle: every (boundary) edge has ½ cot 60° = 1/(2√3)",
        hint="a boundary edge has only one opposite angle; its weight is ½ cot of that angle.")
def _(fn):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    F = np.array([[0, 1, 2]])
    _close(_vector(_call(fn, V, F), 3, "cotan weights"), np.full(3, 0.5 / np.sqrt(3)), 1e-14,
           "cotan weight of the equilateral triangle")


@ex.add("unit square cut along its diagonal: the diagonal gets 0 (two right angles), the sides ½",
        hint="the angles opposite the diagonal are 90°, cot 90° = 0; the sides see 45° angles.")
def _(fn):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    F = np.array([[0, 1, 2], [0, 2, 3]])
    topo = Topology(F)
    want = np.where((topo.edges == [0, 2]).all(axis=1), 0.0, 0.5)
    _close(_vector(_call(fn, V, F), topo.n_edges, "cotan weights"), want, 1e-14,
           f"cotan weights in the order of Topology(F).edges = {topo.edges.tolist()}")


@ex.add("a non-Delaunay flap: the shared edge gets the negative weight cot(2 atan 5) ≈ −0.96",
        hint="do not take absolute values: cot θ = (a · b) / |a × b| is negative for obtuse θ.")
def _(fn):
    topo = Topology(_FLAP_F)
    w = _vector(_call(fn, _FLAP_V, _FLAP_F), topo.n_edges, "cotan weights")
    e = int(np.flatnonzero((topo.edges == [0, 1]).all(axis=1))[0])
    _close(w[e:e + 1], [1.0 / np.tan(2 * np.arctan(5.0))], 1e-12, "weight of the shared edge (0, 1)")


@ex.add("scale invariant (weights are dimensionless) and equal to ddg.cotan_weights on a noisy "
        "icosphere and a height field",
        hint="one value per edge of Topology(F).edges; accumulate the corner cotangents with "
             "np.bincount over Topology(F).halfedge_edge or an equivalent edge lookup.")
def _(fn):
    for V, F in (_noisy_sphere(4), _height_field(1)):
        want = cotan_weights(V, F)
        n_e = Topology(F).n_edges
        for s in (1e-3, 1.0, 1e3):
            _close(_vector(_call(fn, s * V, F), n_e, "cotan weights"), want, 1e-10,
                   f"cotan weight at scale {s:g}")


# --------------------------------------------------------------------------------------
# cotan-laplacian
# --------------------------------------------------------------------------------------

ex = exercise("cotan-laplacian", "the cotan stiffness matrix L_w", CHAPTER)


@ex.add("symmetric, rows summing to zero, negative semi-definite (igl's sign) on a noisy icosphere",
        hint="(L_w)_ij = +½(cot α_ij + cot β_ij) off the diagonal, (L_w)_ii = −Σ_j (L_w)_ij.")
def _(fn):
    V, F = _noisy_sphere(5)
    L = _dense(_call(fn, V, F), (len(V), len(V)), "L_w")
    _close(L, L.T, 1e-12, "L_w − L_wᵀ (symmetry)")
    _close(L @ np.ones(len(V)), np.zeros(len(V)), 1e-12, "L_w @ ones")
    top = np.linalg.eigvalsh(L)[-1]
    if top > 1e-10:
        raise AssertionError(f"L_w has the positive eigenvalue {top:.3g}: the sign is flipped "
                             "(lecture 004 writes the positive semi-definite −L_w).")


@ex.add("linear precision: L_w x = 0 at the interior vertices of a flat jittered grid",
        hint="this holds for the cotan weights on any planar mesh, not for uniform weights.")
def _(fn):
    V, F = grid(7, 6, "jittered", jitter=0.4, seed=3)
    L = _dense(_call(fn, V, F), (len(V), len(V)), "L_w")
    inner = ~Topology(F).is_boundary_vertex
    _close((L @ V[:, :2])[inner], np.zeros((inner.sum(), 2)), 1e-12,
           "L_w applied to the coordinates at interior vertices")


@ex.add("the ½: −½ fᵀL_w f is the Dirichlet energy, ½ for f = x on the unit square",
        hint="E(f) = ½∫|∇f|² = ½ · area for f = x; a missing ½ in the weights doubles it.")
def _(fn):
    V, F = grid(5, 5, "delaunay", seed=4)
    L = _dense(_call(fn, V, F), (len(V), len(V)), "L_w")
    E = -0.5 * V[:, 0] @ L @ V[:, 0]
    _close(np.array([E]), np.array([0.5]), 1e-12, "Dirichlet energy of f = x")


@ex.add("equals ddg.cotan_laplacian on a genus-2 surface and a height field (boundary edges "
        "carry one cotangent)",
        hint="a boundary edge has one opposite angle; do not double its weight.")
def _(fn):
    for V, F in (genus_surface(2, 1), _height_field(2)):
        _close(_dense(_call(fn, V, F), (len(V), len(V)), "L_w"), cotan_laplacian(V, F).toarray(),
               1e-11, "L_w")


# --------------------------------------------------------------------------------------
# pointwise-laplacian
# --------------------------------------------------------------------------------------

ex = exercise("pointwise-laplacian", "the pointwise Laplace–Beltrami operator M⁻¹L_w f", CHAPTER)


@ex.add("constants have zero Laplacian, linear functions too at interior vertices of a flat grid",
        hint="(Δf)_i = (1 / A_i) Σ_j ½(cot α_ij + cot β_ij)(f_j − f_i).")
def _(fn):
    V, F = _noisy_sphere(6)
    _close(_vector(_call(fn, V, F, np.full(len(V), 2.5)), len(V), "Δf"), np.zeros(len(V)), 1e-10,
           "Laplacian of a constant")
    V, F = grid(6, 6, "delaunay", seed=5)
    inner = ~Topology(F).is_boundary_vertex
    f = 2 * V[:, 0] - 3 * V[:, 1] + 1
    _close(_vector(_call(fn, V, F, f), len(V), "Δf")[inner], np.zeros(inner.sum()), 1e-9,
           "Laplacian of a linear function at interior vertices")


@ex.add("unit sphere: Δz ≈ −2z (l = 1 spherical harmonic) on an icosphere of level 4",
        hint="divide by the mixed vertex area A_i (ddg.vertex_areas(V, F, 'mixed')), not by 2A_i "
             "if your weights already carry the ½.")
def _(fn):
    V, F = icosphere(4)
    _close(_vector(_call(fn, V, F, V[:, 2]), len(V), "Δz"), -2 * V[:, 2], 0.02,
           "Δz on the unit sphere")


@ex.add("equals ddg.laplace_beltrami(V, F, f, 'mixed') on an obtuse height field and a torus with "
        "random diagonals",
        hint="use the mixed areas: barycentric or pure Voronoi areas give other values on obtuse "
             "triangles.")
def _(fn):
    for V, F in (_height_field(3), torus(1.0, 0.4, 12, 6, diagonal="random", seed=2)):
        rng = np.random.default_rng(len(V))
        f = rng.standard_normal(len(V))
        _close(_vector(_call(fn, V, F, f), len(V), "Δf"), laplace_beltrami(V, F, f, "mixed"),
               1e-8 * (1 + np.abs(laplace_beltrami(V, F, f, "mixed")).max()), "pointwise Laplacian")


# --------------------------------------------------------------------------------------
# implicit-smoothing-step
# --------------------------------------------------------------------------------------

ex = exercise("implicit-smoothing-step", "one backward-Euler step of the heat equation", CHAPTER)


@ex.add("keeps constants and the total heat 1ᵀM u (barycentric M) on a noisy icosphere",
        hint="solve (M − t L_w) u_1 = M u; since 1ᵀL_w = 0, 1ᵀM u_1 = 1ᵀM u.")
def _(fn):
    V, F = _noisy_sphere(7)
    n = len(V)
    _close(_vector(_call(fn, V, F, np.ones(n), 0.1), n, "u_1"), np.ones(n), 1e-10, "step of a constant")
    u = np.random.default_rng(0).standard_normal(n)
    m = vertex_areas(V, F, "barycentric")
    u1 = _vector(_call(fn, V, F, u, 0.05), n, "u_1")
    _close(np.array([m @ u1]), np.array([m @ u]), 1e-10, "total heat 1ᵀM u")


@ex.add("smooths: z on the unit icosphere decays by about 1/(1 + 2t), and large steps stay bounded",
        hint="−L_w is positive semi-definite: the sign is M − tL_w, not M + tL_w.")
def _(fn):
    V, F = icosphere(3)
    n = len(V)
    for t in (0.01, 0.1):
        u1 = _vector(_call(fn, V, F, V[:, 2], t), n, "u_1")
        ratio = (u1 @ V[:, 2]) / (V[:, 2] @ V[:, 2])
        if not abs(ratio - 1 / (1 + 2 * t)) < 0.01:
            raise AssertionError(f"after one step with t = {t}, z shrank by the factor {ratio:.4f}, "
                                 f"expected about {1 / (1 + 2 * t):.4f}.")
    u = np.random.default_rng(1).standard_normal(n)
    u1 = _vector(_call(fn, V, F, u, 1e3), n, "u_1")
    if not np.abs(u1).max() <= np.abs(u).max():
        raise AssertionError("a step with t = 1000 grew the function: implicit steps must be stable "
                             "(is it an explicit step u + t M⁻¹L_w u?).")


@ex.add("equals ddg.ImplicitDiffusion(V, F, t, mass='barycentric').step(u) on a genus-2 surface",
        hint="assemble L_w and the lumped barycentric M, then one sparse solve "
             "(scipy.sparse.linalg.spsolve).")
def _(fn):
    V, F = genus_surface(2, 1)
    u = np.sin(3 * V[:, 0]) + V[:, 1]
    for t in (1e-3, 0.2):
        want = ImplicitDiffusion(V, F, t, mass="barycentric").step(u)
        _close(_vector(_call(fn, V, F, u, t), len(V), "u_1"), want, 1e-9, f"step with t = {t}")


def _height_field(seed=0, n=8, amplitude=0.3):
    """A delaunay grid lifted to random heights (see :func:`ddg.exercises._samples.height_field`)."""
    return _hf(seed, n, amplitude, kind="delaunay")


# --------------------------------------------------------------------------------------
# derivation exercises: the answer is a formula (a function or a sympy expression)
# --------------------------------------------------------------------------------------

def _cot(x):
    return np.cos(x) / np.sin(x)


# --------------------------------------------------------------------------------------
# cotan-edge-weight
# --------------------------------------------------------------------------------------

ex = exercise("cotan-edge-weight", "derivation: the cotan weight of an edge from its two "
              "opposite angles", CHAPTER)

_HALF = ("this is cot α + cot β, twice the weight: the ½ is missing. The cell boundary "
         "runs between the edge *midpoints*, so the flux through one triangle is "
         "½ ∇f|_T · (x_j − x_k)^⊥ and each fraction ⟨·,·⟩/(4A_T) is ½ cot θ.")
_TAN = ("this is ½(tan α + tan β): the ratio is upside down. ⟨x_i − x_k, x_j − x_k⟩ = "
        "|a||b| cos θ and 2A_T = |a||b| sin θ, so the fraction is cos θ / sin θ = cot θ.")
_COS = ("this is ½(cos α + cos β): the dot product was divided by the two edge lengths; the "
        "flux divides it by 2A_T = |a||b| sin θ, which leaves cot θ.")
_SIGN = ("this is −½(cot α + cot β), the entry of lecture 004's positive semi-definite "
         "stiffness matrix L = −L_w. The weight (the off-diagonal entry of ddg's L_w) is "
         "+½(cot α + cot β): the flux ∫∇f·ν ds of a function that grows towards v_j is positive.")
_QUARTER = ("this is ¼(cot α + cot β), half the weight: each of the two triangles at the edge "
            "contributes ½ cot of its opposite angle, and the two contributions add up (they "
            "are not averaged).")
_ABS = ("the weight must be negative when α + β > π (a non-Delaunay edge): "
        "cot α + cot β = sin(α + β) / (sin α sin β). Do not take absolute values.")


def _weight_candidates(a, b):
    c = _cot(a) + _cot(b)
    return [(c, _HALF), (0.5 * (np.tan(a) + np.tan(b)), _TAN), (0.5 * (np.cos(a) + np.cos(b)), _COS),
            (-0.5 * c, _SIGN), (0.25 * c, _QUARTER), (np.abs(0.5 * c), _ABS)]


@ex.add("200 random pairs of opposite angles with α + β < π: ½(cot α + cot β)",
        hint="integrate the constant gradient of the linear interpolant over the part of the "
             "cell boundary in each triangle, as in the proof above.")
def _(answer):
    rng = np.random.default_rng(11)
    a = rng.uniform(0.05, np.pi - 0.1, 200)
    b = rng.uniform(0.02, 1.0, 200) * (np.pi - a)
    got = formula(answer, ("alpha", "beta"))(a, b)
    recognise(got, 0.5 * (_cot(a) + _cot(b)), _weight_candidates(a, b), "the edge weight", atol=1e-9)


@ex.add("special edges: the diagonal of a square (two right angles) has weight 0, an edge of "
        "equilateral triangles 1/√3, the diagonal of a rhombus with 45° opposite angles 1",
        hint="cot 90° = 0, cot 60° = 1/√3, cot 45° = 1.")
def _(answer):
    a = np.array([np.pi / 2, np.pi / 3, np.pi / 4])
    got = formula(answer, ("alpha", "beta"))(a, a)
    recognise(got, [0.0, 1 / np.sqrt(3), 1.0], _weight_candidates(a, a),
             "the weights of (90°, 90°), (60°, 60°), (45°, 45°)", rtol=1e-12, atol=1e-12)


@ex.add("non-Delaunay edges: negative when α + β > π, zero when α + β = π",
        hint="cot α + cot β = sin(α + β) / (sin α sin β): the sign is the sign of sin(α + β).")
def _(answer):
    rng = np.random.default_rng(12)
    a = rng.uniform(0.6, 2.9, 100)
    b = np.pi - a + rng.uniform(0.01, 0.2, 100) * a
    b = np.minimum(b, np.pi - 0.02)
    a = np.r_[a, 0.7, 1.9]
    b = np.r_[b, np.pi - 0.7, np.pi - 1.9]
    got = formula(answer, ("alpha", "beta"))(a, b)
    recognise(got, 0.5 * (_cot(a) + _cot(b)), _weight_candidates(a, b),
             "the weight of edges with α + β ≥ π", atol=1e-9)


@ex.add("the off-diagonal entries of ddg.cotan_laplacian on a jittered grid, from the two "
        "opposite angles of every interior edge (ddg.corner_angles)",
        hint="α_ij and β_ij are the angles *opposite* the edge ij, one in each triangle.")
def _(answer):
    from ..geometry import corner_angles

    V, F = grid(6, 5, "jittered", jitter=0.4, seed=5)
    topo = Topology(F)
    theta = corner_angles(V, F).ravel()
    order = np.argsort(topo.halfedge_edge, kind="stable")
    he = topo.halfedge_edge[order]
    interior = np.flatnonzero(np.bincount(he, minlength=topo.n_edges) == 2)
    first = np.searchsorted(he, interior)
    a, b = theta[order[first]], theta[order[first + 1]]
    L = cotan_laplacian(V, F).tocsr()
    E = topo.edges[interior]
    want = np.asarray(L[E[:, 0], E[:, 1]]).ravel()
    got = formula(answer, ("alpha", "beta"))(a, b)
    recognise(got, want, _weight_candidates(a, b), "the weights of the interior edges", atol=1e-9)


# --------------------------------------------------------------------------------------
# dirichlet-energy-triangle
# --------------------------------------------------------------------------------------

ex = exercise("dirichlet-energy-triangle", "derivation: the Dirichlet energy of a linear "
              "function on one triangle", CHAPTER)

_E_NAMES = ("f1", "f2", "f3", "theta1", "theta2", "theta3")


def _random_triangles(k, seed, obtuse=True):
    """``k`` triangles with vertices in the plane: (X (k, 3, 2), angles (k, 3))."""
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((k, 3, 2))
    if not obtuse:  # an acute triangle: perturb an equilateral one a little
        eq = np.array([[0.0, 0], [1, 0], [0.5, np.sqrt(3) / 2]])
        X = eq + 0.12 * rng.standard_normal((k, 3, 2))
    a = np.roll(X, -1, axis=1) - X
    b = np.roll(X, -2, axis=1) - X
    cross = np.abs(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0])
    theta = np.arctan2(cross, np.einsum("kci,kci->kc", a, b))
    return X, theta


def _dirichlet_exact(X, f):
    """½ A_T |∇f|² of the linear interpolant of f (k, 3) on the triangles X (k, 3, 2)."""
    D = np.stack([X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]], axis=1)        # rows: edges from x1
    df = np.stack([f[:, 1] - f[:, 0], f[:, 2] - f[:, 0]], axis=1)
    grad = np.linalg.solve(D, df[..., None])[..., 0]                    # D ∇f = Δf
    area = 0.5 * np.abs(np.linalg.det(D))
    return 0.5 * area * (grad**2).sum(axis=1)


def _energy_candidates(f, t):
    d1, d2, d3 = (f[:, 1] - f[:, 2]) ** 2, (f[:, 2] - f[:, 0]) ** 2, (f[:, 0] - f[:, 1]) ** 2
    c1, c2, c3 = _cot(t[:, 0]), _cot(t[:, 1]), _cot(t[:, 2])
    right = 0.25 * (c1 * d1 + c2 * d2 + c3 * d3)
    swapped = ("the cotangents are paired with the wrong edges: the squared difference "
               "(f_a − f_b)² across the edge ab carries the cotangent of the angle *opposite* "
               "that edge (θ3 for f1 − f2). Pairing an edge with an angle at one of its own "
               "end points is the angle swap in the last line of lecture 004's derivation.")
    return [
        (2 * right, "this is ∫_T |∇f|², twice the Dirichlet energy E = ½∫_T |∇f|² dA."),
        (0.5 * right, "this is half the energy: each of the three terms is ¼ cot θ_c (f_a − f_b)² "
                      "— ½ from E = ½∫|∇f|² and ½ from ⟨·,·⟩/(4A_T) = ½ cot θ; one ½ was "
                      "applied twice."),
        (-right, "wrong sign: the energy is ½∫|∇f|² = −½ fᵀL_w f ≥ 0 with ddg's L_w; "
                 "+½ fᵀL_w f has the other sign."),
        (0.25 * (c2 * d1 + c3 * d2 + c1 * d3), swapped),
        (0.25 * (c3 * d1 + c1 * d2 + c2 * d3), swapped),
        (0.25 * (np.tan(t[:, 0]) * d1 + np.tan(t[:, 1]) * d2 + np.tan(t[:, 2]) * d3),
         "tangent instead of cotangent: ⟨a, b⟩ / (2A_T) = cos θ / sin θ = cot θ."),
        (0.25 * np.abs(c1 * d1 + c2 * d2 + c3 * d3) + 0 * d1, "no absolute values are needed: "
         "the sum is ½A|∇f|² ≥ 0 although one cotangent of an obtuse triangle is negative."),
    ]


@ex.add("300 random triangles (acute and obtuse) and random vertex values: ½ A_T |∇f|²",
        hint="∇f|_T from the three hat gradients, |∇f|² = Σ (f_a − f_b)²-terms, and "
             "⟨x_a − x_c, x_b − x_c⟩ / (2A_T) = cot θ_c.")
def _(answer):
    X, t = _random_triangles(300, 21)
    f = np.random.default_rng(22).standard_normal((300, 3))
    got = formula(answer, _E_NAMES)(f[:, 0], f[:, 1], f[:, 2], t[:, 0], t[:, 1], t[:, 2])
    recognise(got, _dirichlet_exact(X, f), _energy_candidates(f, t), "the energy", rtol=1e-8, atol=1e-8)


@ex.add("depends only on differences: zero for constant f, unchanged when a constant is added",
        hint="∇f does not see constants; write the energy in terms of f_a − f_b.")
def _(answer):
    X, t = _random_triangles(50, 23, obtuse=False)
    f = np.random.default_rng(24).standard_normal((50, 3))
    fn = formula(answer, _E_NAMES)
    c = np.full(50, 1.7)
    zero = fn(c, c, c, t[:, 0], t[:, 1], t[:, 2])
    if not np.abs(zero).max() < 1e-10:
        raise AssertionError(f"the energy of the constant f = 1.7 is {zero[np.argmax(np.abs(zero))]:.3g}, "
                             "not 0.")
    e0 = fn(f[:, 0], f[:, 1], f[:, 2], t[:, 0], t[:, 1], t[:, 2])
    e1 = fn(f[:, 0] + 3.0, f[:, 1] + 3.0, f[:, 2] + 3.0, t[:, 0], t[:, 1], t[:, 2])
    if not np.allclose(e0, e1, rtol=1e-9, atol=1e-12):
        raise AssertionError("adding 3 to all three values changed the energy.")


@ex.add("summed over the faces of a noisy sphere it is −½ fᵀL_w f (ddg.cotan_laplacian), "
        "with the corner angles of ddg.corner_angles",
        hint="the energy of the mesh is the sum of the triangle energies, and −½ fᵀL_w f "
             "collects the same cot terms edge by edge.")
def _(answer):
    from ..geometry import corner_angles

    V, F = _noisy_sphere(3)
    f = np.sin(2 * V[:, 0]) + V[:, 1] * V[:, 2]
    t = corner_angles(V, F)
    fF = f[F]
    got = formula(answer, _E_NAMES)(fF[:, 0], fF[:, 1], fF[:, 2], t[:, 0], t[:, 1], t[:, 2])
    want = -0.5 * f @ (cotan_laplacian(V, F) @ f)
    total = np.array([got.sum()])
    cands = [(np.array([c.sum()]), m) for c, m in _energy_candidates(fF, t)]
    recognise(total, np.array([want]), cands, "the total energy", rtol=1e-9, atol=1e-9)
