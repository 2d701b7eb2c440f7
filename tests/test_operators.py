"""Laplacians, mass matrices, gradients: identities, libigl agreement, measured orders."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import ddg
from ddg import _reference
from conftest import all_meshes, closed_meshes, random_rotation, shared_mesh_path


def _dense(A):
    return A.toarray() if sp.issparse(A) else np.asarray(A)


def _canonical(A):
    """Column indices strictly increasing in every row of a CSR matrix: sorted, no repeats.

    Read from the index arrays, not from scipy's ``has_sorted_indices``, which ddg sets
    itself (it trusts the compiled assembly) and scipy then reports back unchecked."""
    row = np.repeat(np.arange(A.shape[0]), np.diff(A.indptr))
    return bool(np.all(np.diff(row * A.shape[1] + A.indices) > 0))


# --------------------------------------------------------------------------------------
# worked by hand
# --------------------------------------------------------------------------------------

def test_cotan_laplacian_of_one_right_triangle():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    L = _dense(ddg.cotan_laplacian(V, [[0, 1, 2]]))
    # angles 90, 45, 45: the edge opposite the right angle gets cot(90)/2 = 0
    expected = np.array([[-1.0, 0.5, 0.5], [0.5, -0.5, 0.0], [0.5, 0.0, -0.5]])
    assert np.allclose(L, expected, rtol=0, atol=1e-15)  # 0 measured


def test_regular_tetrahedron_weights():
    V, F = ddg.tetrahedron()
    w = ddg.cotan_weights(V, F)
    assert np.allclose(w, 1 / np.sqrt(3), rtol=0, atol=2e-14)  # two 60-degree angles: (cot 60 + cot 60) / 2


def test_cotan_assembly_on_awkward_connectivity():
    """Repeated edges (a non-manifold fin), unreferenced vertices, zero weights, boundaries."""
    rng = np.random.default_rng(7)
    V = rng.normal(size=(9, 3))
    V[:3] = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]  # right angle at 0: weight of (1, 2) is 0
    F = np.array([[0, 1, 2], [1, 3, 2], [1, 2, 4], [2, 1, 5], [6, 7, 5]])  # edge (1, 2) in 4 faces
    # the public function refuses such a mesh (it is not a surface) ...
    with pytest.raises(ddg.MeshError, match=r"non-manifold edges .* \(1, 2\)"):
        ddg.cotan_laplacian(V, F)
    # ... the compiled assembly behind it handles it all the same
    indptr, indices, data = ddg._kernels.cotan_csr(F, ddg.corner_cotangents(V, F), len(V))
    L = sp.csr_matrix((data, indices, indptr), shape=(len(V), len(V)))  # vertex 8: a zero row
    assert _canonical(L)
    # against the NumPy twin of the assembly, with cotangents from the twin of the face kernel
    dbl, _, dots, _ = _reference.face_kernel(V, F)
    indptr, indices, data = _reference.cotan_csr(F, dots / dbl[:, None], len(V))
    want = sp.csr_matrix((data, indices, indptr), shape=(len(V), len(V))).toarray()
    np.testing.assert_allclose(L.toarray(), want, rtol=0, atol=2e-15)  # 0 measured
    assert L[8, 8] == 0 and L.indptr[9] - L.indptr[8] == 1
    # the pattern is structural: the right-angle zero and the isolated diagonal are stored
    assert L.nnz == len(V) + 2 * len({tuple(sorted(e)) for f in F for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))})
    # one right triangle: the zero weight is stored, the row sums vanish exactly
    L1 = ddg.cotan_laplacian(V[:3], [[0, 1, 2]])
    assert L1.nnz == 9 and (L1 @ np.ones(3) == 0).all()


def test_full_mass_of_one_triangle():
    V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])
    M = _dense(ddg.mass_matrix(V, [[0, 1, 2]], "full"))
    assert np.allclose(M, (1.0 / 12) * (np.ones((3, 3)) + np.eye(3)), rtol=0, atol=1e-15)  # 0 measured


# --------------------------------------------------------------------------------------
# identities
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_cotan_identities(name, V, F):
    L = ddg.cotan_laplacian(V, F)
    n = len(V)
    assert np.abs(L @ np.ones(n)).max() < 2e-13  # 1.8e-15 measured
    assert abs(L - L.T).max() < 1e-14
    assert L.has_sorted_indices and _canonical(L)  # the flag ddg sets, and what it claims
    G = ddg.gradient_operator(V, F)
    A = ddg.face_areas(V, F)
    # 5.2e-16 * max(1, |L|) measured, both
    assert abs(L + G.T @ sp.diags(np.tile(A, 3)) @ G).max() < 1e-13 * max(1, abs(L).max())
    assert abs(ddg.divergence_operator(V, F) @ G - L).max() < 1e-13 * max(1, abs(L).max())
    # the same matrix through a Topology, and from edge lengths alone
    assert abs(ddg.cotan_laplacian(V, ddg.Topology(F)) - L).max() == 0
    assert abs(ddg.cotan_laplacian_intrinsic(ddg.face_edge_lengths(V, F), F) - L).max() < 1e-12  # 8.0e-15 measured
    # the Dirichlet energy is the quadratic form
    f = np.sin(V @ [1.0, 2.0, 3.0])
    assert ddg.dirichlet_energy(V, F, f) == pytest.approx(-0.5 * f @ (L @ f), rel=5e-13, abs=0)  # 2.8e-15 measured


@pytest.mark.parametrize("name, V, F, genus", closed_meshes()[:6], ids=lambda x: x if isinstance(x, str) else "")
def test_negative_semidefinite_with_one_zero_eigenvalue(name, V, F, genus):
    L = _dense(ddg.cotan_laplacian(V, F))
    w = np.linalg.eigvalsh(L)
    scale = np.abs(w).max()
    # the zero eigenvalue: at most 6.6e-16 * scale measured; the next one at least 6.7e-3 * scale
    assert w.max() < 1e-13 * scale
    assert np.sum(np.abs(w) < 1e-13 * scale) == 1  # connected: only the constants


def test_one_zero_eigenvalue_per_component():
    V1, F1 = ddg.icosphere(1)
    V2, F2 = ddg.octahedron()
    V = np.vstack([V1, V2 + 3])
    F = np.vstack([F1, F2 + len(V1)])
    w = np.linalg.eigvalsh(_dense(ddg.cotan_laplacian(V, F)))
    assert np.sum(np.abs(w) < 2e-13) == 2  # the zeros: 1.8e-16, 1.8e-15 measured; the next 0.56


@pytest.mark.parametrize("kind", ["regular", "jittered", "delaunay"])
def test_linear_precision_of_cotan_on_planar_meshes(kind):
    V, F = ddg.grid(9, 7, kind, seed=12)
    t = ddg.Topology(F)
    inner = ~t.is_boundary_vertex
    L = ddg.cotan_laplacian(V, F)
    u = 0.3 + 1.7 * V[:, 0] - 0.4 * V[:, 1]
    assert np.abs((L @ u)[inner]).max() < 5e-13  # 2.2e-15 measured
    assert np.abs((L @ V)[inner]).max() < 5e-13  # planar: the mean curvature vector vanishes (3.4e-15)
    # the uniform Laplacian fails on irregular meshes
    U = ddg.uniform_laplacian(F)
    err = np.abs((U @ u)[inner]).max()
    if kind == "regular":
        assert err < 5e-14  # 3.1e-16 measured
    else:
        assert err > 2e-2  # 6.0e-2 (jittered), 0.15 (delaunay) measured


def test_uniform_laplacian_conventions():
    V, F = ddg.torus(1, 0.4, 8, 6, diagonal="random", seed=4)
    t = ddg.Topology(F)
    U = ddg.uniform_laplacian(F)
    assert np.allclose(U.diagonal(), -1, rtol=0, atol=1e-15) and np.allclose(U @ np.ones(len(V)), 0, rtol=0, atol=5e-14)
    A = ddg.uniform_laplacian(F, normalized=False)
    assert abs(A - A.T).max() == 0 and np.array_equal(A.diagonal(), -t.valence)
    assert abs(U - sp.diags(1.0 / t.valence) @ A).max() < 1e-15


def test_mass_matrices_sum_to_the_area_and_scale_with_s_squared():
    V, F = ddg.grid(6, 6, "delaunay", seed=3)
    V = V + np.c_[np.zeros((len(V), 2)), 0.3 * np.sin(4 * V[:, 0])]
    area = ddg.surface_area(V, F)
    for kind in ("barycentric", "voronoi", "mixed", "full"):
        M = ddg.mass_matrix(V, F, kind)
        assert M.sum() == pytest.approx(area, rel=2e-14, abs=0)  # 1.7e-16 measured
        assert abs(ddg.mass_matrix(2.5 * V, F, kind) - 6.25 * M).max() < 5e-14  # 4.4e-16 measured
    Mf = ddg.mass_matrix(V, F, "full")
    assert np.allclose(np.asarray(Mf.sum(axis=1)).ravel(), ddg.vertex_areas(V, F, "barycentric"),
                       rtol=0, atol=2e-15)  # 1.4e-17 measured
    assert np.linalg.eigvalsh(_dense(Mf)).min() > 0
    assert abs(Mf - Mf.T).max() == 0


def test_scale_and_rigid_motion_invariance(rng):
    V, F = ddg.torus(1, 0.35, 12, 8, diagonal="random", seed=6)
    L = ddg.cotan_laplacian(V, F)
    Q = random_rotation(rng)
    for W in (3.0 * V, 1e-5 * V, V @ Q.T + [1, 2, 3]):
        assert abs(ddg.cotan_laplacian(W, F) - L).max() < 5e-13  # 5.3e-15 measured
    # pointwise operator scales like 1/s^2
    f = V[:, 2]
    assert np.allclose(ddg.laplace_beltrami(2 * V, F, f), ddg.laplace_beltrami(V, F, f) / 4,
                       rtol=0, atol=1e-15)  # 0 measured


def test_permutation_equivariance(rng):
    V, F = ddg.torus(1, 0.35, 10, 6, diagonal="random", seed=7)
    pv = rng.permutation(len(V))
    inv = np.argsort(pv)
    V2, F2 = V[pv], inv[F][rng.permutation(len(F))]
    L, L2 = ddg.cotan_laplacian(V, F), ddg.cotan_laplacian(V2, F2)
    P = sp.csr_matrix((np.ones(len(V)), (np.arange(len(V)), pv)), shape=(len(V), len(V)))
    assert abs(P @ L @ P.T - L2).max() < 1e-14


def test_negative_weights_exactly_on_non_delaunay_edges():
    V, F = ddg.grid(6, 6, "jittered", jitter=0.45, seed=2)
    t = ddg.Topology(F)
    w = ddg.cotan_weights(V, F)
    theta = ddg.corner_angles(V, F)
    inner = t.interior_edges
    fl, c = t.edge_faces[inner], t.edge_flap_corners[inner]
    opposite = theta[fl[:, 0], c[:, 0]] + theta[fl[:, 1], c[:, 1]]
    assert np.array_equal(w[inner] < 0, opposite > np.pi)
    assert (w[inner] < 0).any()


def test_general_weights_and_distance_weights():
    V, F = ddg.grid(4, 4, "jittered", seed=1)
    t = ddg.Topology(F)
    w = ddg.cotan_weights(V, t)
    assert abs(ddg.laplacian_from_weights(t, w) - ddg.cotan_laplacian(V, t)).max() < 1e-15
    d = ddg.distance_weights(V, t)
    ell = ddg.edge_lengths(V, t)
    assert np.allclose(d, 1 / ell**2, rtol=5e-14, atol=0)  # 2.7e-16 measured
    with pytest.raises(ValueError, match="shape"):
        ddg.laplacian_from_weights(t, w[:-1])


def test_mean_value_weights():
    V, F = ddg.grid(5, 5, "delaunay", seed=8)
    W = ddg.mean_value_weights(V, F)
    assert (W.data > 0).all() and W.diagonal().max() == 0
    Wt = ddg.averaging_operator(W)
    assert np.allclose(np.asarray(Wt.sum(axis=1)).ravel(), 1, rtol=0, atol=5e-14)  # 2.2e-16 measured
    # mean-value coordinates reproduce linear functions at interior vertices (Floater)
    inner = ~ddg.Topology(F).is_boundary_vertex
    assert np.abs((Wt @ V - V)[inner]).max() < 5e-14  # 2.2e-16 measured
    assert abs(W - W.T).max() > 50  # not symmetric: 141 measured


def test_averaging_and_smoothing():
    V, F = ddg.icosphere(2)
    rng = np.random.default_rng(0)
    Vn = V + 0.05 * rng.normal(size=V.shape)
    Wt = ddg.averaging_operator(ddg.Topology(F).vertex_adjacency)
    r = [np.linalg.norm(ddg.smooth(Wt, Vn, k), axis=1).std() for k in (0, 1, 4)]
    assert r[0] > r[1] > r[2]
    with pytest.raises(ValueError, match="non-negative"):
        ddg.averaging_operator(ddg.cotan_laplacian(V, F))
    with pytest.raises(ValueError, match="iterations"):
        ddg.smooth(Wt, V, -1)


def test_crouzeix_raviart():
    V, F = ddg.icosphere(2)
    L, M = ddg.crouzeix_raviart_laplacian(V, F)
    t = ddg.Topology(F)
    assert L.shape == (t.n_edges, t.n_edges)
    assert np.abs(L @ np.ones(t.n_edges)).max() < 1e-13 and abs(L - L.T).max() < 1e-14  # 8.9e-16, 0 measured
    assert M.sum() == pytest.approx(ddg.surface_area(V, F), rel=1e-14, abs=0)  # 0 measured
    # the 4 smallest (0 and the l = 1 cluster) of 9, from a fixed start: a k that ends at the
    # edge of a cluster can let shift-invert Lanczos miss one member for a random start
    w = np.sort(spla.eigsh(-L.tocsc(), k=9, M=M.tocsc(), sigma=-1e-2, which="LM",
                           v0=np.random.default_rng(0).standard_normal(L.shape[0]))[0])[:4]
    assert np.sort(w)[0] == pytest.approx(0, abs=2e-13)  # 1.0e-15 measured
    # the l = 1 eigenvalue of the sphere, 2; O(h^2) on icosphere(2): 2.3e-2 relative measured
    assert np.allclose(np.sort(w)[1:], 2, rtol=5e-2, atol=0)
    # linear precision on a planar mesh: a linear function sampled at edge midpoints
    Vg, Fg = ddg.grid(5, 5, "jittered", seed=3)
    tg = ddg.Topology(Fg)
    Lg, _ = ddg.crouzeix_raviart_laplacian(Vg, Fg)
    mid = Vg[tg.edges].mean(axis=1)
    u = 2 * mid[:, 0] - mid[:, 1]
    inner = ~tg.is_boundary_edge
    assert np.abs((Lg @ u)[inner]).max() < 5e-13  # 2.7e-15 measured


# --------------------------------------------------------------------------------------
# agreement with libigl (igl.cotmatrix: same sign; igl.grad: same (3m, n) layout;
# igl.massmatrix VORONOI = ddg "mixed", FULL = "full")
# --------------------------------------------------------------------------------------

def _meshes_for_igl(which):
    if which == "real":
        return [(name, *ddg.load_mesh(shared_mesh_path(name)))
                for name in ("spot.obj", "fandisk.obj")]
    return [("icosphere", *ddg.icosphere(3)),
            ("delaunay", *ddg.grid(10, 10, "delaunay", seed=7)),
            ("torus_random", *ddg.torus(1, 0.3, 20, 10, diagonal="random", seed=5)),
            ("genus2", *ddg.genus_surface(2, 1))]


@pytest.mark.parametrize("which", ["generated", "real"])
def test_agreement_with_libigl_operators(which):
    import igl

    for name, V, F in _meshes_for_igl(which):
        # relative to the largest entry; at most 5.7e-15, 6.3e-16, 4.6e-16 measured
        rel = lambda a, b: abs(a - b).max() / abs(b).max()  # noqa: E731
        assert rel(ddg.cotan_laplacian(V, F), igl.cotmatrix(V, F)) < 1e-12, name
        assert rel(ddg.gradient_operator(V, F), igl.grad(V, F)) < 1e-13, name
        for kind, t in (("barycentric", igl.MASSMATRIX_TYPE_BARYCENTRIC),
                        ("mixed", igl.MASSMATRIX_TYPE_VORONOI), ("full", igl.MASSMATRIX_TYPE_FULL)):
            assert rel(ddg.mass_matrix(V, F, kind), igl.massmatrix(V, F, t)) < 5e-14, (name, kind)


# --------------------------------------------------------------------------------------
# measured orders of convergence
# --------------------------------------------------------------------------------------

def _orders(errs):
    errs = np.asarray(errs)
    return np.log2(errs[:-1] / errs[1:])


def test_pointwise_laplacian_on_the_uv_sphere_is_second_order():
    errs = []
    for n in (16, 32, 64):
        V, F = ddg.uv_sphere(n, 2 * n)
        errs.append(np.abs(ddg.laplace_beltrami(V, F, V[:, 2]) + 2 * V[:, 2]).max())  # Y_1: -l(l+1) = -2
    assert np.all(np.abs(_orders(errs) - 2) < 0.1), _orders(errs)  # 1.969, 1.985 measured


def test_pointwise_laplacian_on_the_icosphere_first_order_or_none():
    # a known limitation, measured: on the icosphere the max-norm error of M^-1 L_w f is O(h)
    # for f = z with mixed areas, does not decrease for f = xy, and with barycentric areas
    # does not decrease even for f = z
    e_z, e_xy, e_bz = [], [], []
    for s in (3, 4, 5, 6):
        V, F = ddg.icosphere(s)
        x, y, z = V.T
        e_z.append(np.abs(ddg.laplace_beltrami(V, F, z) + 2 * z).max())
        e_xy.append(np.abs(ddg.laplace_beltrami(V, F, x * y) + 6 * x * y).max())
        e_bz.append(np.abs(ddg.laplace_beltrami(V, F, z, mass="barycentric") + 2 * z).max())
    # measured |order - nominal| at most 4.2e-3, 1.5e-2, 5.4e-3
    assert np.all(np.abs(_orders(e_z)[1:] - 1) < 1e-2), _orders(e_z)
    assert np.all(np.abs(_orders(e_xy)[1:]) < 5e-2), _orders(e_xy)
    assert np.all(np.abs(_orders(e_bz)[1:]) < 1e-2), _orders(e_bz)
    assert e_xy[-1] > 0.05 and e_bz[-1] > 0.2


def _torus_laplacian_of_z(V, R, r):
    th, _ = ddg.ExactTorus(R, r).angles(V)
    # Delta_S z = -2 H n_z = -sin(th) (R + 2 r cos th) / (r (R + r cos th))
    return -np.sin(th) * (R + 2 * r * np.cos(th)) / (r * (R + r * np.cos(th)))


# tol: about 2-3 times the measured |order - nominal| of the last refinement
@pytest.mark.parametrize("diagonal, mass, order, tol", [
    ("regular", "mixed", 2, 0.1),        # 1.968 measured
    ("regular", "barycentric", 2, 5e-3),  # 1.9976
    ("alternating", "mixed", 1, 5e-2),    # 1.020
    ("alternating", "barycentric", 0, 5e-3),  # -0.0027
])
def test_pointwise_laplacian_on_the_torus(diagonal, mass, order, tol):
    R, r = 1.0, 0.4
    errs = []
    for n in (16, 32, 64):
        V, F = ddg.torus(R, r, 2 * n, n, diagonal=diagonal)
        errs.append(np.abs(ddg.laplace_beltrami(V, F, V[:, 2], mass=mass) - _torus_laplacian_of_z(V, R, r)).max())
    assert np.abs(_orders(errs)[-1] - order) < tol, _orders(errs)


def test_sphere_eigenvalues_converge_at_second_order():
    lam = []
    for s in (2, 3, 4):
        V, F = ddg.icosphere(s)
        L, M = ddg.cotan_laplacian(V, F), ddg.mass_matrix(V, F, "mixed")
        w = np.sort(spla.eigsh(-L.tocsc(), k=25, M=M.tocsc(), sigma=-1e-3, which="LM",
                               v0=np.random.default_rng(0).standard_normal(L.shape[0]))[0])[:16]
        lam.append(w)
    lam = np.array(lam)
    assert np.allclose(lam[:, 0], 0, rtol=0, atol=1e-12)  # 8.9e-15 measured
    # eigenvalue l(l+1) with multiplicity 2l + 1; O(h^2) on icosphere(4), relative errors
    # 2.8e-8, 1.4e-3, 4.1e-3 measured
    for l, idx, tol in ((1, 1, 1e-7), (2, 4, 5e-3), (3, 9, 1e-2)):
        block = lam[-1, idx:idx + 2 * l + 1]
        assert np.allclose(block, l * (l + 1), rtol=tol, atol=0), (l, block)
    err2 = np.abs(lam[:, 4] - 6)
    assert np.all(np.abs(_orders(err2) - 2) < 0.05), _orders(err2)  # 1.983, 1.996 measured


def test_harmonic_function_with_dirichlet_data_second_order():
    errs = []
    for n in (8, 16, 32):
        V, F = ddg.grid(n, n)
        u_exact = V[:, 0] ** 2 - V[:, 1] ** 2 + V[:, 0] * V[:, 1]
        t = ddg.Topology(F)
        bd = np.flatnonzero(t.is_boundary_vertex)
        u = ddg.solve_poisson(V, t, np.zeros(len(V)), dirichlet=(bd, u_exact[bd]))
        errs.append(np.abs(u - u_exact).max())
    # a quadratic harmonic function is reproduced exactly on a regular grid
    assert max(errs) < 2e-13  # 1.1e-15 measured


def test_poisson_on_the_sphere_with_zero_mean():
    V, F = ddg.icosphere(4)
    z = V[:, 2]
    u = ddg.solve_poisson(V, F, -2 * z)  # Delta u = -2 z has the solution u = z
    assert np.abs(u - z).max() < 1e-4  # O(h^2) on icosphere(4): 4.2e-5 measured
    assert abs(ddg.vertex_areas(V, F) @ u) < 1e-14  # 9.5e-17 measured


# --------------------------------------------------------------------------------------
# solvers
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("solver", ["splu", "cg"])
def test_implicit_diffusion_reuses_one_operator(solver):
    V, F = ddg.icosphere(3)
    z = V[:, 2]
    t = 0.01
    heat = ddg.ImplicitDiffusion(V, F, t, mass="mixed", solver=solver)
    u = heat.step(z, steps=10)
    # Y_1 decays like (1 + 2t)^-k under backward Euler with the discrete eigenvalue ~2
    # the discrete eigenvalue is 2 up to O(h^2): 1.4e-4 measured (both solvers)
    assert np.allclose(u, z / (1 + 2 * t) ** 10, rtol=0, atol=5e-4)
    if solver == "cg":
        assert len(heat.iterations) == 10 and max(heat.iterations) < 100
    mass0 = ddg.vertex_areas(V, F) @ (z + 1)
    assert ddg.vertex_areas(V, F) @ heat.step(z + 1, 5) == pytest.approx(mass0, rel=5e-14, abs=0)  # 3.3e-16 measured


def test_implicit_diffusion_is_stable_where_explicit_euler_blows_up():
    V, F = ddg.icosphere(3)
    rng = np.random.default_rng(1)
    f = rng.normal(size=len(V))
    L, M = ddg.cotan_laplacian(V, F), ddg.vertex_areas(V, F, "mixed")
    t = 0.05  # far above the explicit limit ~ h^2
    u = f.copy()
    for _ in range(20):
        u = u + t * (L @ u) / M
    assert np.abs(u).max() > 1e6
    v = ddg.ImplicitDiffusion(V, F, t, mass="mixed").step(f, 20)
    assert np.abs(v).max() <= np.abs(f).max()


def test_implicit_curvature_flow_shrinks_a_sphere_and_smooths_noise():
    V, F = ddg.icosphere(3)
    rng = np.random.default_rng(2)
    Vn = V * (1 + 0.03 * rng.normal(size=(len(V), 1)))
    r0 = np.linalg.norm(Vn, axis=1)
    rel = [r0.std() / r0.mean()]
    X = Vn
    for _ in range(3):
        X = ddg.implicit_curvature_flow(X, F, 3e-3, steps=2)
        r = np.linalg.norm(X, axis=1)
        rel.append(r.std() / r.mean())
    assert np.all(np.diff(rel) < 0) and rel[-1] < 0.3 * rel[0]  # the noise fades ...
    assert r.mean() < r0.mean()  # ... and the sphere shrinks (dR/dt = -2/R)


# --------------------------------------------------------------------------------------
# error paths
# --------------------------------------------------------------------------------------

def test_errors_never_nan():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    F = np.array([[0, 1, 3], [1, 0, 2]])  # face 1 is degenerate
    for fn in (ddg.cotan_laplacian, ddg.cotan_weights, ddg.gradient_operator, ddg.mean_value_weights,
               lambda V, F: ddg.crouzeix_raviart_laplacian(V, F)):
        with pytest.raises(ddg.MeshError, match="zero-area faces 1"):
            fn(V, F)
    with pytest.raises(ddg.MeshError, match="triangle inequality in faces 0"):
        ddg.cotan_laplacian_intrinsic([[1.0, 1.0, 2.0]], [[0, 1, 2]])
    with pytest.raises(ddg.MeshError, match="positive and finite"):
        ddg.cotan_laplacian_intrinsic([[1.0, np.nan, 1.0]], [[0, 1, 2]])
    with pytest.raises(ValueError, match="kind must be one of"):
        ddg.mass_matrix(*ddg.tetrahedron(), kind="lumped")
    with pytest.raises(ValueError, match="lumped"):
        ddg.laplace_beltrami(*ddg.tetrahedron(), np.ones(4), mass="full")


def test_pointwise_operator_rejects_nonpositive_areas():
    V = np.array([[0.0, 0, 0], [2, 0, 0], [1, 0.1, 0], [1, -0.1, 0]])
    F = np.array([[0, 3, 1], [0, 1, 2]])
    with pytest.raises(ddg.MeshError, match="non-positive voronoi vertex areas"):
        ddg.laplace_beltrami(V, F, V[:, 0], mass="voronoi")
    assert np.isfinite(ddg.laplace_beltrami(V, F, V[:, 0], mass="mixed")).all()


def test_poisson_error_paths():
    V, F = ddg.icosphere(2)
    with pytest.raises(ValueError, match="must integrate to zero.*project=True"):
        ddg.solve_poisson(V, F, np.ones(len(V)))
    # rounding noise only: incompatible by the relative test, fine once projected
    rng = np.random.default_rng(0)
    noise = 1e-16 * rng.normal(size=len(V))
    u = ddg.solve_poisson(V, F, noise, project=True)
    assert np.abs(u).max() < 2e-15  # 1.5e-17 measured
    z = V[:, 2]
    u = ddg.solve_poisson(V, F, -2 * z + 0.3, project=True)  # the constant 0.3 is removed
    assert np.allclose(u, ddg.solve_poisson(V, F, -2 * z), rtol=0, atol=5e-14)  # 3.3e-16 measured
    Vg, Fg = ddg.grid(4, 4)
    with pytest.raises(ValueError, match="give Dirichlet values"):
        ddg.solve_poisson(Vg, Fg, np.zeros(len(Vg)))
    with pytest.raises(ValueError, match="distinct vertex indices"):
        ddg.solve_poisson(Vg, Fg, np.zeros(len(Vg)), dirichlet=([0, 0], [1, 1]))
    V2 = np.vstack([Vg, Vg + 5])
    F2 = np.vstack([Fg, Fg + len(Vg)])
    with pytest.raises(ValueError, match="component has no Dirichlet vertex"):
        ddg.solve_poisson(V2, F2, np.zeros(len(V2)), dirichlet=([0], [1.0]))
    with pytest.raises(ValueError, match="time step"):
        ddg.ImplicitDiffusion(V, F, -1.0)
    with pytest.raises(ValueError, match="solver must be"):
        ddg.ImplicitDiffusion(V, F, 0.1, solver="magic")


def test_gradient_and_interpolation_helpers():
    V, F = ddg.grid(4, 4, "jittered", seed=2)
    u = 2 * V[:, 0] - 3 * V[:, 1] + 1
    g = ddg.face_gradient(V, F, u)
    # at most 1.8e-15 measured in this test
    assert np.allclose(g, [2, -3, 0], rtol=0, atol=2e-13)
    assert np.allclose(ddg.vertex_gradient(V, F, u), [2, -3, 0], rtol=0, atol=1e-13)
    G = ddg.gradient_operator(V, F)
    assert np.allclose((G @ u).reshape(3, -1).T, g, rtol=0, atol=2e-13)
    B = ddg.hat_function_gradients(V, F)
    assert np.allclose(B.sum(axis=1), 0, rtol=0, atol=1e-13)
    t = ddg.Topology(F)
    e = t.edges
    assert np.allclose(ddg.edge_gradient(V, F, u), (u[e[:, 1]] - u[e[:, 0]]) / ddg.edge_lengths(V, F),
                       rtol=0, atol=2e-15)  # 0 measured
    rng = np.random.default_rng(0)
    faces = rng.integers(0, len(F), 20)
    lam = rng.dirichlet([1, 1, 1], 20)
    P = np.einsum("kc,kci->ki", lam, V[F[faces]])
    assert np.allclose(ddg.barycentric_coordinates(V, F, faces, P), lam, rtol=0, atol=1e-13)  # 6.9e-16 measured
    assert np.allclose(ddg.interpolate(F, u, faces, lam), 2 * P[:, 0] - 3 * P[:, 1] + 1,
                       rtol=0, atol=5e-14)  # 4.4e-16 measured
    with pytest.raises(ValueError, match="shape"):
        ddg.face_gradient(V, F, u[:-1])
