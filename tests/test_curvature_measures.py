"""Curvature measures of lecture 000 and lecture 004 §3.4, Steiner's formula, mesh quality."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from conftest import all_meshes, random_rotation

CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
CUBE_Q = np.array([[4, 6, 7, 5], [0, 1, 3, 2], [2, 3, 7, 6],
                   [0, 4, 5, 1], [1, 5, 7, 3], [0, 2, 6, 4]])


def cube(flip=False):
    F = []
    for q in CUBE_Q:
        F += ([[q[0], q[1], q[3]], [q[1], q[2], q[3]]] if flip
              else [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
    return CUBE_V.copy(), np.array(F)


def hinge(h):
    """Edge (0, 1) on the x axis; wings raised to height h (h < 0: ridge, h > 0: ravine)."""
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, h], [0.5, -1, h]])
    return V, np.array([[0, 1, 2], [1, 0, 3]])


def random_hull(seed, n=40):
    return ddg.convex_hull_mesh(np.random.default_rng(seed).normal(size=(n, 3)))


# --------------------------------------------------------------------------------------
# worked examples
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("flip", [False, True])
def test_cube_by_hand(flip):
    V, F = cube(flip)
    topo = ddg.Topology(F)
    l = ddg.edge_lengths(V, F)
    is_cube_edge = np.isclose(l, 1.0)
    # 12 cube edges of pi/2, 6 flat diagonals
    H_E = ddg.steiner_edge_mean_curvature(V, F)
    assert np.allclose(H_E[is_cube_edge], np.pi / 4, rtol=5e-14, atol=0)
    assert np.allclose(H_E[~is_cube_edge], 0, rtol=0, atol=1e-15)
    C = ddg.edge_curvature_tensors(V, F)
    assert np.allclose(np.linalg.eigvalsh(C[is_cube_edge]), [0, 0, np.pi / 2], rtol=0, atol=5e-14)
    # every cube corner: C(v) = (pi/2)(I - n n^T) with n = (x - c)/|x - c|  (mixed area 3/4)
    assert np.allclose(ddg.vertex_areas(V, F), 0.75, rtol=5e-14, atol=0)
    Cv = ddg.vertex_curvature_tensors(V, F)
    n = (V - 0.5) / np.linalg.norm(V - 0.5, axis=1, keepdims=True)
    want = np.pi / 2 * (np.eye(3) - n[:, :, None] * n[:, None, :])
    assert np.allclose(Cv, want, atol=0, rtol=5e-14)
    kmin, kmax, dmin, dmax = ddg.principal_curvatures_from_tensors(V, F)
    assert np.allclose(kmin, np.pi / 2, rtol=5e-14, atol=0)
    assert np.allclose(kmax, np.pi / 2, rtol=5e-14, atol=0)
    assert np.allclose(ddg.steiner_vertex_mean_curvature(V, F), np.pi / 2, rtol=5e-14, atol=0)
    assert topo.n_edges == 18


def test_tetrahedron_by_hand():
    V, F = ddg.tetrahedron()
    l = np.sqrt(8 / 3)
    phi = np.pi - np.arccos(1 / 3)                       # exterior angle 109.47°
    assert np.allclose(ddg.edge_lengths(V, F), l, rtol=5e-14, atol=0)
    assert np.allclose(ddg.steiner_edge_mean_curvature(V, F), 0.5 * phi * l, rtol=5e-14, atol=0)
    vol = 8 / (9 * np.sqrt(3))                           # regular tetrahedron, circumradius 1
    area = 4 * np.sqrt(3) / 4 * l**2
    assert np.isclose(ddg.enclosed_volume(V, F), vol, rtol=5e-14, atol=0)
    eps = 0.25
    want = vol + eps * area + eps**2 * 3 * phi * l + 4 / 3 * np.pi * eps**3
    assert np.isclose(ddg.offset_volume_convex_polytope(V, F, eps), want, rtol=1e-14, atol=0)
    # the triangle operator of a face with three equal bending edges is umbilic
    S = ddg.triangle_shape_operators(V, F, frame="ambient")
    ev = np.linalg.eigvalsh(S)
    k = np.sin(phi / 2) * l * 3 / (2 * ddg.face_areas(V, F)[0])  # tr S / 2 per tangent direction
    assert np.allclose(ev[:, 0], 0, atol=5e-14, rtol=0) and np.allclose(ev[:, 1:], k, rtol=5e-14, atol=0)


def test_cylinder_principal_curvatures_and_directions():
    r = 2.0
    V, F = ddg.cylinder(64, 8, radius=r, height=2.0)
    inner = ~ddg.Topology(F).is_boundary_vertex
    kmin, kmax, dmin, dmax = ddg.principal_curvatures_from_tensors(V, F)
    # the exact value on this mesh: two vertical edges with phi = 2 pi / n, cell area chord * h
    n, h = 64, 2.0 / 8
    exact = 2 * (2 * np.pi / n) * h / 2 / (2 * r * np.sin(np.pi / n) * h)
    assert np.allclose(kmax[inner], exact, rtol=1e-12, atol=0)
    assert abs(exact - 1 / r) < 1e-3 / r
    assert np.allclose(kmin[inner], 0, atol=1e-15, rtol=0)
    # kappa_max across the axis (horizontal, tangent to the circle), kappa_min along the axis
    assert np.allclose(np.abs(dmin[inner, 2]), 1, atol=0, rtol=5e-14)
    tangent = np.column_stack([-V[:, 1], V[:, 0], np.zeros(len(V))]) / r
    assert np.allclose(np.abs(np.einsum("vi,vi->v", dmax, tangent))[inner], 1, atol=0, rtol=5e-14)
    assert np.allclose(np.einsum("vi,vi->v", dmin, dmax), 0, atol=1e-15, rtol=0)
    # the triangle-averaged operator is exact on this mesh: one bending edge per face
    S = ddg.triangle_shape_operators(V, F, frame="ambient")
    ev = np.linalg.eigvalsh(S)
    tri_k = 2 * np.sin(np.pi / n) / (2 * r * np.sin(np.pi / n))  # = 1/r
    assert np.allclose(ev[:, 2], tri_k, rtol=5e-12, atol=0) and np.allclose(ev[:, :2], 0, atol=5e-14, rtol=0)


def test_cohen_steiner_orientation():
    """The two orientations of the edge tensor add up to beta (I - n_e n_e^T)."""
    V, F = ddg.torus(1, 0.4, 16, 8, diagonal="random", seed=0)
    topo = ddg.Topology(F)
    C = ddg.edge_curvature_tensors(V, F)
    beta = ddg.dihedral_angles(V, F, signed=True)
    d = V[topo.edges[:, 1]] - V[topo.edges[:, 0]]
    e = d / np.linalg.norm(d, axis=1, keepdims=True)
    N = ddg.edge_normals(V, F)
    csm = beta[:, None, None] * e[:, :, None] * e[:, None, :]
    assert np.allclose(C + csm, beta[:, None, None] * (np.eye(3) - N[:, :, None] * N[:, None, :]),
                       rtol=0, atol=5e-14)


# --------------------------------------------------------------------------------------
# identities over all test meshes
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_identities(name, V, F):
    topo = ddg.Topology(F)
    phi = ddg.dihedral_angles(V, F, signed=True)
    l = ddg.edge_lengths(V, F)
    # edge measure: (Theta_E - pi) |E| / 2 with the lecture's oriented angle Theta_E
    i, j = topo.edges[:, 0], topo.edges[:, 1]
    Nf = ddg.face_normals(V, F)
    inner = topo.interior_edges
    E = (V[j] - V[i])[inner]
    a = np.cross(Nf[topo.edge_faces[inner, 0]], E)
    b = np.cross(E, Nf[topo.edge_faces[inner, 1]])
    Eh = E / np.linalg.norm(E, axis=1, keepdims=True)
    # Theta_E: the angle from a to b around E, i.e. between the faces measured outside the body
    Theta = np.mod(np.arctan2(np.einsum("ei,ei->e", np.cross(a, b), Eh), np.einsum("ei,ei->e", a, b)),
                   2 * np.pi)
    assert np.allclose(Theta - np.pi, phi[inner], atol=1e-13, rtol=0)
    H_E = ddg.steiner_edge_mean_curvature(V, F)
    assert np.allclose(2 * H_E[inner], (Theta - np.pi) * l[inner], rtol=0, atol=1e-13)
    assert np.all(H_E[topo.is_boundary_edge] == 0)
    # trace of the vertex tensor = 2 H_v (edge-based), and C(v) symmetric
    Cv = ddg.vertex_curvature_tensors(V, F)
    assert np.allclose(np.trace(Cv, axis1=1, axis2=2), 2 * ddg.steiner_vertex_mean_curvature(V, F), rtol=0, atol=2e-13)
    assert np.allclose(Cv, np.swapaxes(Cv, 1, 2), rtol=0, atol=1e-13)
    assert np.isclose(ddg.steiner_vertex_mean_curvature(V, F, integrated=True).sum(), H_E.sum(), rtol=0, atol=2e-12)
    # triangle operator: trace = closed form, ambient version kills the normal
    S = ddg.triangle_shape_operators(V, F)
    closed = -(np.cos((np.pi + phi[topo.face_edges]) / 2) * ddg.face_edge_lengths(V, F)).sum(1) \
        / ddg.face_areas(V, F)
    assert np.allclose(np.trace(S, axis1=1, axis2=2), closed, rtol=0, atol=5e-12)
    assert np.allclose(2 * ddg.shape_operator_mean_curvature(V, F), closed, rtol=0, atol=5e-12)
    S3 = ddg.triangle_shape_operators(V, F, frame="ambient")
    assert np.allclose(np.einsum("fij,fj->fi", S3, Nf), 0, atol=1e-13, rtol=0)
    # Crouzeix-Raviart: -1/2 L_cr applied to the midpoints on interior edges
    L, M = ddg.crouzeix_raviart_laplacian(V, F)
    mid = 0.5 * (V[i] + V[j])
    HN = ddg.crouzeix_raviart_mean_curvature(V, F, integrated=True)
    assert np.allclose((-0.5 * (L @ mid))[inner], HN[inner], atol=5e-13, rtol=0)
    assert np.all(HN[topo.is_boundary_edge] == 0)
    assert np.allclose(ddg.crouzeix_raviart_mean_curvature(V, F), HN / M.diagonal()[:, None],
                       rtol=0, atol=2e-13)


def test_ambient_and_parametric_eigenvalues_agree():
    V, F = ddg.torus(1, 0.4, 20, 10, diagonal="random", seed=4)
    S = ddg.triangle_shape_operators(V, F)
    S3 = ddg.triangle_shape_operators(V, F, frame="ambient")
    N = ddg.face_normals(V, F)
    assert np.allclose(np.einsum("fi,fij,fj->f", N, S3, N), 0, atol=5e-14, rtol=0)
    ev2 = np.sort(np.linalg.eigvals(S).real, axis=1)
    ev3 = np.array([np.linalg.eigvalsh(_tangent_block(S3[f], N[f])) for f in range(len(F))])
    assert np.allclose(ev2, ev3, rtol=0, atol=5e-13)
    assert np.allclose(np.linalg.eigvals(S).imag, 0,
                       rtol=0, atol=1e-15)      # G^-1 H is similar to a symmetric matrix


def _tangent_block(S3, n):
    t1 = np.cross(n, [1.0, 0, 0]) if abs(n[0]) < 0.9 else np.cross(n, [0, 1.0, 0])
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    T = np.column_stack([t1, t2])
    return T.T @ S3 @ T


def test_sphere_values():
    V, F = ddg.icosphere(4)
    assert np.allclose(ddg.steiner_vertex_mean_curvature(V, F), 1, atol=2e-3)
    kmin, kmax, _, _ = ddg.principal_curvatures_from_tensors(V, F)
    assert np.allclose(kmin, 1, atol=0.07) and np.allclose(kmax, 1, atol=0.07)
    assert np.allclose(ddg.shape_operator_mean_curvature(V, F), 1, atol=0.12)
    HN = ddg.crouzeix_raviart_mean_curvature(V, F)
    mid = V[ddg.Topology(F).edges].mean(axis=1)
    n = mid / np.linalg.norm(mid, axis=1, keepdims=True)
    assert np.allclose(np.cross(HN, ddg.edge_normals(V, F)), 0, atol=5e-14, rtol=0)   # along N_E
    cosang = np.einsum("ei,ei->e", HN, n) / np.linalg.norm(HN, axis=1)
    assert cosang.min() > np.cos(np.radians(0.5))                              # nearly radial
    assert (np.einsum("ei,ei->e", HN, n) > 0.7).all()


# --------------------------------------------------------------------------------------
# Steiner's formula against two independent numerical offset volumes
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("make", [ddg.icosahedron, ddg.tetrahedron, ddg.octahedron,
                                  lambda: random_hull(0), lambda: random_hull(7, 25)],
                         ids=["icosahedron", "tetrahedron", "octahedron", "hull40", "hull25"])
@pytest.mark.parametrize("eps", [0.05, 0.3, 1.0])
def test_steiner_formula_in_minkowski_bounds(make, eps):
    V, F = make()
    steiner = ddg.offset_volume_convex_polytope(V, F, eps)
    lo, hi = ddg.offset_volume_bounds(V, F, eps, subdivisions=4)
    assert lo <= steiner <= hi
    assert (hi - lo) / steiner < 3e-3
    # the check has power: dropping the edge term leaves the bounds
    H = ddg.steiner_edge_mean_curvature(V, F).sum()
    assert steiner - eps**2 * H < lo


def test_steiner_bounds_tighten():
    V, F = random_hull(3)
    w = [np.subtract(*ddg.offset_volume_bounds(V, F, 0.3, s)[::-1]) for s in (2, 3, 4)]
    ratios = np.array(w[:-1]) / np.array(w[1:])
    assert np.all((ratios > 3.5) & (ratios < 4.5))           # width ~ h^2: factor 4 per step


@pytest.mark.parametrize("make", [ddg.icosahedron, lambda: random_hull(1)], ids=["ico", "hull"])
def test_steiner_formula_monte_carlo(make):
    V, F = make()
    eps = 0.3
    steiner = ddg.offset_volume_convex_polytope(V, F, eps)
    est, se = ddg.offset_volume_monte_carlo(V, F, eps, n_samples=100_000, seed=0)
    assert abs(est - steiner) < 4 * se
    H = ddg.steiner_edge_mean_curvature(V, F).sum()
    assert abs(est - (steiner - eps**2 * H)) > 10 * se     # the edge term is measurable
    assert ddg.offset_volume_monte_carlo(V, F, eps, 1000, seed=5) == \
        ddg.offset_volume_monte_carlo(V, F, eps, 1000, seed=5)


def test_convex_hull_mesh_orientation():
    V, F = random_hull(2)
    topo = ddg.Topology(F)
    assert topo.genus == 0 and not topo.is_boundary_edge.any()
    assert (ddg.dihedral_angles(V, F, signed=True) > -1e-12).all()
    assert ddg.enclosed_volume(V, F) > 0
    from scipy.spatial import ConvexHull
    assert np.isclose(ddg.enclosed_volume(V, F), ConvexHull(V).volume, rtol=5e-14, atol=0)
    assert np.isclose(ddg.angle_defect(V, F).sum(), 4 * np.pi, rtol=1e-13, atol=0)


# --------------------------------------------------------------------------------------
# invariances
# --------------------------------------------------------------------------------------

def test_rigid_motion_and_scaling(rng):
    V, F = ddg.torus(1, 0.4, 20, 10, diagonal="random", seed=2)
    Q = random_rotation(rng)
    for s in (1e-3, 0.5, 7.0):
        W = s * V @ Q.T + [0.3, -1.0, 2.0]
        # pointwise quantities scale like 1/s: compare s * f(W) with f(V) (flat edges carry
        # rounding noise of size 1e-16 / s after the translation)
        assert np.allclose(ddg.steiner_edge_mean_curvature(W, F) / s, ddg.steiner_edge_mean_curvature(V, F), rtol=0, atol=5e-11)
        assert np.allclose(s * ddg.steiner_vertex_mean_curvature(W, F), ddg.steiner_vertex_mean_curvature(V, F),
                           rtol=0, atol=1e-9)
        assert np.allclose(s * ddg.vertex_curvature_tensors(W, F),
                           Q @ ddg.vertex_curvature_tensors(V, F) @ Q.T, rtol=0, atol=2e-9)
        k0 = ddg.principal_curvatures_from_tensors(V, F)
        k1 = ddg.principal_curvatures_from_tensors(W, F)
        assert np.allclose(s * k1[0], k0[0], rtol=0, atol=2e-9)
        assert np.allclose(s * k1[1], k0[1], rtol=5e-10, atol=0)
        assert np.allclose(np.abs(np.einsum("vi,vi->v", k1[3], k0[3] @ Q.T)), 1, atol=0, rtol=1e-13)
        assert np.allclose(s * ddg.triangle_shape_operators(W, F, "ambient"),
                           Q @ ddg.triangle_shape_operators(V, F, "ambient") @ Q.T, rtol=0, atol=2e-9)
        assert np.allclose(s * ddg.triangle_shape_operators(W, F), ddg.triangle_shape_operators(V, F),
                           rtol=0, atol=5e-9)
        assert np.allclose(s * ddg.crouzeix_raviart_mean_curvature(W, F),
                           ddg.crouzeix_raviart_mean_curvature(V, F) @ Q.T, rtol=0, atol=2e-9)
        assert np.allclose(ddg.circumradius_to_shortest_edge(W, F), ddg.circumradius_to_shortest_edge(V, F),
                           rtol=2e-10, atol=0)
    P, G = random_hull(4)
    v = ddg.offset_volume_convex_polytope(P, G, 0.2)
    assert np.isclose(ddg.offset_volume_convex_polytope(3 * P @ Q.T + 1.0, G, 0.6), 27 * v, rtol=5e-14, atol=0)


def test_orientation_reversal_flips_mean_curvature():
    V, F = ddg.icosphere(2)
    Fr = F[:, [0, 2, 1]]
    assert np.allclose(ddg.steiner_edge_mean_curvature(V, Fr), -ddg.steiner_edge_mean_curvature(V, F),
                       rtol=5e-14, atol=0)  # same edge order
    assert np.allclose(ddg.shape_operator_mean_curvature(V, Fr), -ddg.shape_operator_mean_curvature(V, F),
                       rtol=2e-13, atol=0)
    # the CR vector H N does not change: both H and N flip
    assert np.allclose(ddg.crouzeix_raviart_mean_curvature(V, Fr), ddg.crouzeix_raviart_mean_curvature(V, F),
                       rtol=0, atol=5e-14)


# --------------------------------------------------------------------------------------
# mesh quality
# --------------------------------------------------------------------------------------

def test_quality_measures():
    eq = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    right = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    needle = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.05, 1, 0]])      # angles ~ 87°, 87°, 5.7°
    cap = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 0.05, 0]])        # angle ~ 169° at the apex
    V = np.vstack([eq, right + 2, needle + 4, cap + 6])
    F = np.arange(12).reshape(4, 3)
    rho = ddg.circumradius_to_shortest_edge(V, F)
    assert np.isclose(rho[0], 1 / np.sqrt(3), rtol=5e-14, atol=0)
    assert np.isclose(rho[1], np.sqrt(2) / 2, rtol=5e-14, atol=0)
    theta = ddg.corner_angles(V, F)
    assert np.allclose(rho, 1 / (2 * np.sin(theta.min(axis=1))), rtol=5e-14, atol=0)
    assert ddg.classify_triangles(V, F).tolist() == ["good", "good", "needle", "cap"]
    st = ddg.angle_statistics(V, F)
    assert np.isclose(st["max"], np.degrees(theta.max()), rtol=5e-14, atol=0)
    assert np.isclose(st["obtuse"], 0.25, rtol=5e-14, atol=0)
    assert np.isclose(st["rho_max"], rho.max(), rtol=5e-14, atol=0)
    assert rho.min() >= 1 / np.sqrt(3) - 1e-15
    Vi, Fi = ddg.icosphere(3)
    assert (ddg.classify_triangles(Vi, Fi) == "good").all()


# --------------------------------------------------------------------------------------
# error paths
# --------------------------------------------------------------------------------------

def test_errors():
    V, F = ddg.icosahedron()
    with pytest.raises(ValueError):
        ddg.offset_volume_convex_polytope(V, F, 0.0)
    with pytest.raises(ValueError):
        ddg.offset_volume_convex_polytope(V, F, np.nan)
    Vd = V.copy()
    Vd[0] *= 0.3                                     # a dent: concave edges
    with pytest.raises(ddg.MeshError, match="not convex"):
        ddg.offset_volume_convex_polytope(Vd, F, 0.1)
    with pytest.raises(ddg.MeshError, match="closed connected genus-0"):
        ddg.offset_volume_bounds(*ddg.torus(1, 0.4, 12, 6), 0.1)
    with pytest.raises(ddg.MeshError, match="inward"):
        ddg.offset_volume_convex_polytope(V, F[:, [0, 2, 1]], 0.1)
    with pytest.raises(ddg.MeshError, match="closed mesh"):
        ddg.enclosed_volume(*ddg.grid(2, 2))
    with pytest.raises(ValueError, match="n_samples"):
        ddg.offset_volume_monte_carlo(V, F, 0.1, n_samples=10)
    Vn = V.copy()
    Vn[3, 1] = np.nan
    for fn in (ddg.steiner_edge_mean_curvature, ddg.vertex_curvature_tensors, ddg.triangle_shape_operators,
               ddg.crouzeix_raviart_mean_curvature, ddg.circumradius_to_shortest_edge):
        with pytest.raises(ddg.MeshError, match="NaN"):
            fn(Vn, F)
    # a zero-area face
    Vz = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    Fz = np.array([[0, 1, 3], [0, 2, 1]])
    for fn in (ddg.circumradius_to_shortest_edge, ddg.triangle_shape_operators,
               ddg.shape_operator_mean_curvature, ddg.edge_curvature_tensors):
        with pytest.raises(ddg.MeshError):
            fn(Vz, Fz)
    with pytest.raises(ValueError, match="frame"):
        ddg.triangle_shape_operators(V, F, frame="world")
    with pytest.raises(ValueError, match="min_angle"):
        ddg.classify_triangles(V, F, min_angle=70)
    with pytest.raises(ValueError):
        ddg.convex_hull_mesh(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="kind"):
        ddg.vertex_curvature_tensors(V, F, mass="area")
    # two faces folded onto each other: the bisecting edge normal does not exist
    Vf = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, 1, 1e-17]])
    with pytest.raises(ddg.MeshError, match="fold"):
        ddg.edge_normals(Vf, np.array([[0, 1, 2], [1, 0, 3]]))


def test_no_nan_escapes():
    """Nearly flat and nearly folded hinges give finite values everywhere."""
    for h in (1e-9, -1e-9, 10.0, -10.0):
        V, F = hinge(h)
        for fn in (ddg.steiner_edge_mean_curvature, ddg.edge_curvature_tensors, ddg.triangle_shape_operators,
                   ddg.shape_operator_mean_curvature, ddg.crouzeix_raviart_mean_curvature,
                   ddg.steiner_vertex_mean_curvature, ddg.principal_curvatures_from_tensors):
            out = fn(V, F)
            for o in (out if isinstance(out, tuple) else (out,)):
                assert np.isfinite(o).all()
        assert np.sign(ddg.steiner_edge_mean_curvature(V, F)[ddg.Topology(F).interior_edges][0]) == -np.sign(h)
