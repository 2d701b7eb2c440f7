"""The peers' own tests, translated to ddg calls.

Each test names the test of gpytoolbox (``test/test_*.py``), libigl (``tests/include/igl/*.cpp``)
or pmp-library (``tests/*_test.cpp``) whose assertions it repeats; the assertions are
theirs, with the calls adapted to ddg's conventions (written next to each):

* ddg's cotan matrix ``L_w`` is libigl's ``cotmatrix`` (negative semi-definite); gpytoolbox's
  ``cotangent_laplacian`` and pmp's ``laplace_matrix`` differ by sign or mass, noted where used;
* ddg's gradient ``G`` is ``(3m, n)`` in igl's layout, and ``L_w = -Gᵀ M_F G``;
* ddg takes 3-D positions only, so the peers' 2-D single-triangle cases are run in the plane z = 0.

Where a peer's tolerance is far looser than what ddg reaches (pmp's mass = area to 1e-3), the
tighter bound ddg reaches is asserted and the peer's is named in a comment. The peers
themselves (libigl, gpytoolbox) are pinned test dependencies and are imported, never
skipped: a missing one fails this module.
"""

from __future__ import annotations

import gpytoolbox as gpy
import igl
import numpy as np
import pytest
import scipy.sparse as sp

import ddg
from conftest import all_meshes, closed_meshes, shared_mesh_path

MESHES = all_meshes()
IDS = [name for name, _, _ in MESHES]
SCALES = [1.0, 1e8, 1e-8]


def unit_cube():
    """The unit cube, each square face split along a diagonal (12 right isosceles triangles)."""
    V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    F = np.array([t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))])
    return V, F


def regular_tetrahedron_in_cube():
    """The regular tetrahedron of side sqrt(2) on alternate corners of the unit cube."""
    V = np.array([[0.0, 0, 0], [1, 1, 0], [1, 0, 1], [0, 1, 1]])
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return V, F


def one_ring(n=6, lift=0.0):
    """A vertex and its ring of n neighbours (pmp's ``vertex_onering``): n triangles, one boundary."""
    t = 2 * np.pi * np.arange(n) / n
    V = np.vstack([[0.0, 0, lift], np.c_[np.cos(t), np.sin(t), np.zeros(n)]])
    F = np.c_[np.zeros(n, int), 1 + np.arange(n), 1 + (np.arange(n) + 1) % n]
    return V, F


def real_mesh(name):
    V, F = ddg.load_mesh(shared_mesh_path(name))
    V, F, _ = ddg.remove_unreferenced_vertices(V, F)
    return V, F


# --------------------------------------------------------------------------------------
# cotan Laplacian
# --------------------------------------------------------------------------------------

# libigl tests/include/igl/cotmatrix.cpp, TEST_P(cotmatrix, constant_in_null_space), run
# over all test meshes: ||L 1|| < 1e-12 (here also at the scales 1e8 and 1e-8 of its cube test)
@pytest.mark.parametrize("scale", SCALES)
@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_igl_cotmatrix_constant_in_null_space(name, V, F, scale):
    L = ddg.cotan_laplacian(V * scale, F)
    assert L.shape == (len(V), len(V))
    assert np.linalg.norm(L @ np.ones(len(V))) < 1e-12


# (the real meshes that are manifold: cow.obj, teapot.obj and suzanne.obj have non-manifold
# vertices or edges, which ddg's cotan_laplacian refuses)
@pytest.mark.parametrize("name", ["spot.obj", "fandisk.obj", "stanford-bunny.obj"])
def test_igl_cotmatrix_constant_in_null_space_real_meshes(name):
    V, F = real_mesh(name)
    for scale in SCALES:
        assert np.linalg.norm(ddg.cotan_laplacian(V * scale, F) @ np.ones(len(V))) < 1e-12


# libigl cotmatrix.cpp, TEST(cotmatrix, cube): on the unit cube (and scaled by 1e8 and 1e-8)
# every diagonal entry is -3 and every row and column sums to 0, to 1e-15
@pytest.mark.parametrize("scale", SCALES)
def test_igl_cotmatrix_cube(scale):
    V, F = unit_cube()
    L = ddg.cotan_laplacian(V * scale, F).toarray()
    assert L.shape == (8, 8)
    assert np.abs(np.diag(L) + 3.0).max() <= 1e-15
    assert np.abs(L.sum(axis=1)).max() <= 1e-15 and np.abs(L.sum(axis=0)).max() <= 1e-15


# libigl cotmatrix.cpp, TEST(cotmatrix, tetrahedron): the regular tetrahedron of side sqrt(2)
# has diagonal -3 / tan(60 degrees) and zero row and column sums, to 1e-15, at three scales
@pytest.mark.parametrize("scale", SCALES)
def test_igl_cotmatrix_tetrahedron(scale):
    V, F = regular_tetrahedron_in_cube()
    L = ddg.cotan_laplacian(V * scale, F).toarray()
    assert np.abs(np.diag(L) + 3 / np.tan(np.pi / 3)).max() <= 1e-15
    assert np.abs(L.sum(axis=1)).max() <= 1e-15 and np.abs(L.sum(axis=0)).max() <= 1e-15


# gpytoolbox test/test_cotangent_laplacian.py, test_single_triangle_2d / _3d: the right
# triangle's matrix; gpytoolbox's cotangent_laplacian is positive semi-definite, -L_w here
@pytest.mark.parametrize("V", [np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]),
                               np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 1]])], ids=["2d", "3d"])
def test_gpytoolbox_cotangent_laplacian_single_triangle(V):
    L = ddg.cotan_laplacian(V, [[0, 1, 2]]).toarray()
    assert np.allclose(-L, [[1.0, -0.5, -0.5], [-0.5, 0.5, 0.0], [-0.5, 0.0, 0.5]])


# gpytoolbox test_cotangent_laplacian.py, test_wrt_grad: L = Gᵀ M G with M = diag(A, A, A)
# (norm of the difference / nnz isclose to 0); in ddg's signs L_w = -Gᵀ M_F G
@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_gpytoolbox_laplacian_wrt_grad(name, V, F):
    L = ddg.cotan_laplacian(V, F)
    A = ddg.face_areas(V, F)
    G = ddg.gradient_operator(V, F)
    L_grad = -(G.T @ sp.diags(np.concatenate([A, A, A])) @ G)
    assert np.isclose(sp.linalg.norm(L - L_grad) / L.nnz, 0.0)
    assert sp.linalg.norm(L - L_grad) < 1e-12 * sp.linalg.norm(L)  # what ddg reaches


# pmp-library tests/laplace_test.cpp, TEST(LaplaceTest, matrix_dimensions) and divgrad:
# Laplace = divergence of gradient, ||L - D G|| < 1e-13 on the icosphere
@pytest.mark.parametrize("name, V, F", [("icosphere", *ddg.icosphere(3)), *MESHES],
                         ids=["icosphere", *IDS])
def test_pmp_laplace_is_div_grad(name, V, F):
    L = ddg.cotan_laplacian(V, F)
    G = ddg.gradient_operator(V, F)
    D = ddg.divergence_operator(V, F)
    n, m = len(V), len(F)
    assert L.shape == (n, n) and G.shape == (3 * m, n) and D.shape == (n, 3 * m)
    assert ddg.mass_matrix(V, F).shape == (n, n)
    assert sp.linalg.norm(L - D @ G) < 1e-13


def _planes():
    return [("plane", *ddg.grid(4, 4)), ("plane_jittered", *ddg.grid(8, 8, "jittered", seed=4)),
            ("plane_delaunay", *ddg.grid(8, 8, "delaunay", seed=5))]


# pmp laplace_test.cpp, TEST(LaplaceTest, constant_gradients): the gradient of the coordinate
# functions on a planar mesh is (1, 0, 0) and (0, 1, 0) on every face, error norm < 1e-14 on
# pmp's regular plane; on irregular planes (ddg's addition) 1e-12 per face
@pytest.mark.parametrize("name, V, F", _planes(), ids=[p[0] for p in _planes()])
def test_pmp_constant_gradients(name, V, F):
    G = ddg.gradient_operator(V, F)
    m = len(F)
    GX = (G @ V).reshape(3, m, 3)  # GX[d, f, c] = component d of grad of coordinate c on f
    want = np.zeros_like(GX)
    want[0, :, 0] = want[1, :, 1] = 1.0
    bound = 1e-14 * np.sqrt(m / 32) if name == "plane" else 1e-12 * np.sqrt(m)
    assert np.linalg.norm(GX - want) < bound


# pmp laplace_test.cpp, TEST(LaplaceTest, linear_precision): the Laplacian of a linear function
# vanishes at the interior vertices of a planar mesh, sum of row norms < 1e-14
@pytest.mark.parametrize("name, V, F", _planes(), ids=[p[0] for p in _planes()])
def test_pmp_linear_precision(name, V, F):
    LX = ddg.cotan_laplacian(V, F) @ V
    inner = ~ddg.Topology(F).is_boundary_vertex
    assert np.linalg.norm(LX[inner], axis=1).sum() < 1e-14 * inner.sum() / 9  # pmp: 9 inner


# pmp laplace_test.cpp, eigenvalues_error: exactly one vanishing eigenvalue (connected mesh)
@pytest.mark.parametrize("name, V, F", [("icosphere", *ddg.icosphere(1)), ("plane", *ddg.grid(4, 4)),
                                        ("torus", *ddg.torus(1, 0.4, 10, 6))],
                         ids=["icosphere", "plane", "torus"])
def test_pmp_one_vanishing_eigenvalue(name, V, F):
    ev = np.sort(np.linalg.eigvalsh(ddg.cotan_laplacian(V, F).toarray()))[::-1]
    assert abs(ev[0]) < 1e-12 and ev[1] < -1e-3


# --------------------------------------------------------------------------------------
# mass matrices
# --------------------------------------------------------------------------------------

# pmp laplace_test.cpp, TEST(LaplaceTest, mass_matrix) / mass_matrix_on_triangles: the mass
# matrix sums to the surface area (pmp asserts 1e-3 on the icosphere; ddg reaches rounding);
# libigl tests/include/igl/massmatrix.cpp "massmatrix: full" / "barycentric" over all meshes,
# M.sum() == doublearea.sum() / 2 to 1e-15 (absolute; relative here, the areas differ)
@pytest.mark.parametrize("kind", ["barycentric", "mixed", "full"])
@pytest.mark.parametrize("name, V, F", [("icosphere", *ddg.icosphere(3)), *MESHES],
                         ids=["icosphere", *IDS])
def test_pmp_igl_mass_is_area(name, V, F, kind):
    M = ddg.mass_matrix(V, F, kind)
    assert M.shape == (len(V), len(V))
    area = ddg.surface_area(V, F)
    assert abs(M.sum() - area) < 1e-3  # pmp's bound
    assert M.sum() == pytest.approx(area, rel=1e-14, abs=0)
    assert M.sum() == pytest.approx(igl.doublearea(V, F).sum() / 2, rel=1e-14, abs=0)


# gpytoolbox test/test_massmatrix.py, test_single_triangle_2d / _3d: barycentric diag(1/6),
# Voronoi (= igl's and gpytoolbox's default, ddg's "mixed") diag(1/4, 1/8, 1/8),
# full [[2, 1, 1], [1, 2, 1], [1, 1, 2]] / 24
@pytest.mark.parametrize("V", [np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]),
                               np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 1]])], ids=["2d", "3d"])
def test_gpytoolbox_massmatrix_single_triangle(V):
    F = [[0, 1, 2]]
    assert np.allclose(ddg.mass_matrix(V, F, "barycentric").toarray(), np.eye(3) * 0.5 / 3)
    for kind in ("voronoi", "mixed"):
        assert np.allclose(ddg.mass_matrix(V, F, kind).toarray(), np.diag([0.25, 0.125, 0.125]))
    assert np.allclose(ddg.mass_matrix(V, F, "full").toarray(),
                       np.array([[2.0, 1, 1], [1, 2, 1], [1, 1, 2]]) / 24)


# libigl massmatrix.cpp "massmatrix: cube_barycentric" and "cube_full": all triangles have area
# 0.5; barycentric mass = (adjacent triangles) * 0.5 / 3, full diagonal = (adjacent) * 0.5 / 6,
# full entry of every edge = 0.5 / 6 (two triangles of 0.5 / 12), to 1e-15
def test_igl_massmatrix_cube():
    V, F = unit_cube()
    adj = np.bincount(F.ravel(), minlength=8)
    Mb = ddg.mass_matrix(V, F, "barycentric").toarray()
    assert np.abs(np.diag(Mb) - 0.5 / 3 * adj).max() <= 1e-15
    Mf = ddg.mass_matrix(V, F, "full").toarray()
    assert np.abs(np.diag(Mf) - 0.5 / 6 * adj).max() <= 1e-15
    for i, j in np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]):
        assert abs(Mf[i, j] - 0.5 / 6) <= 1e-15 and abs(Mf[j, i] - 0.5 / 6) <= 1e-15


# --------------------------------------------------------------------------------------
# areas, volume, centroid of the icosphere (pmp tests/differential_geometry_test.cpp)
# --------------------------------------------------------------------------------------

# pmp differential_geometry_test.cpp: area_points / area_face (the unit right triangle has
# area exactly 0.5), area_surface (icosphere(5): 12.57 +- 1e-2), volume (4.18 +- 1e-2),
# centroid (norm < 1e-5)
def test_pmp_areas_volume_centroid():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert ddg.face_areas(V, [[0, 1, 2]])[0] == 0.5
    V, F = ddg.icosphere(5)
    assert ddg.surface_area(V, F) == pytest.approx(12.57, abs=1e-2)
    assert ddg.enclosed_volume(V, F) == pytest.approx(4.18, abs=1e-2)
    A = ddg.face_areas(V, F)
    centroid = (A[:, None] * V[F].mean(axis=1)).sum(axis=0) / A.sum()
    assert np.linalg.norm(centroid) < 1e-5


# --------------------------------------------------------------------------------------
# Loop subdivision
# --------------------------------------------------------------------------------------

# pmp tests/subdivision_test.cpp, loop_subdivision (icosahedron -> 80 faces) and
# loop_with_boundary (vertex one-ring -> 24 faces)
def test_pmp_loop_face_counts():
    assert len(ddg.loop_subdivide(*ddg.icosahedron())[1]) == 80
    assert len(ddg.loop_subdivide(*one_ring())[1]) == 24


def _triangles(V, F):
    """The triangles as sorted tuples of rounded corner coordinates (order-free comparison)."""
    return sorted(tuple(sorted(map(tuple, np.round(V[f], 12)))) for f in F)


# gpytoolbox test/test_subdivide.py, test_single_triangle_2d / _3d, method="loop": corners go
# to 3/4 x + 1/8 (x_a + x_b) (boundary rule), edges to midpoints, four triangles
def test_gpytoolbox_loop_single_triangle():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    V2, F2 = ddg.loop_subdivide(V, [[0, 1, 2]])
    want_V = np.array([[0.125, 0.125, 0], [0.75, 0.125, 0], [0.125, 0.75, 0],
                       [0.5, 0, 0], [0, 0.5, 0], [0.5, 0.5, 0]])
    want_F = np.array([[0, 3, 4], [3, 1, 5], [4, 5, 2], [4, 3, 5]])
    assert np.allclose(V2[:3], want_V[:3])  # even vertices keep their order
    assert sorted(map(tuple, V2[3:])) == sorted(map(tuple, want_V[3:]))
    assert _triangles(V2, F2) == _triangles(want_V, want_F)


# gpytoolbox test_subdivide.py, consistency(): for 0, 1, 2 iterations the positions equal
# S @ V for the subdivision matrix S and the faces agree, on every test mesh
@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_gpytoolbox_loop_consistency(name, V, F):
    W, G = V, F
    for it in range(3):
        V2, F2 = ddg.loop_subdivide(V, F, iterations=it)
        assert np.allclose(V2, W) and np.array_equal(F2, G)
        S, G = ddg.loop_subdivision_matrix(G, len(W))
        W = S @ W


# the same operation computed by gpytoolbox itself (subdivide(method="loop")): equal vertex
# positions (as sets; the odd vertices are numbered differently) and equal triangles where
# all valences are 6. Elsewhere the even vertices differ by convention: ddg uses Loop's
# beta_k = (5/8 - (3/8 + cos(2 pi / k) / 4)^2) / k, gpytoolbox Warren's 3 / (8 k) (equal at k = 6)
@pytest.mark.parametrize("name, V, F", [m for m in MESHES if m[0] in ("icosahedron", "torus", "grid")],
                         ids=["icosahedron", "torus", "grid"])
def test_loop_agrees_with_gpytoolbox(name, V, F):
    V2, F2 = ddg.loop_subdivide(V, F)
    Vg, Fg = gpy.subdivide(V, F, method="loop")
    n = len(V)
    assert sorted(map(tuple, np.round(V2[n:], 12))) == sorted(map(tuple, np.round(Vg[n:], 12)))
    if name == "icosahedron":  # valence 5: beta_5 differs
        assert float(ddg.loop_beta(5)) != pytest.approx(3 / 40)
        ring_mean = (V2[:n] - (1 - 5 * ddg.loop_beta(5)) * V) / (5 * ddg.loop_beta(5))
        assert np.allclose(Vg[:n], (1 - 5 * 3 / 40) * V + 5 * 3 / 40 * ring_mean, atol=1e-13)
        return
    assert np.allclose(V2[:n], Vg[:n], atol=1e-13)
    assert _triangles(V2, F2) == _triangles(Vg, Fg)


# cotan matrix computed by libigl itself: the same matrix (ddg's documented convention)
@pytest.mark.parametrize("name, V, F, genus", closed_meshes(), ids=[m[0] for m in closed_meshes()])
def test_cotan_matrix_agrees_with_igl(name, V, F, genus):
    diff = ddg.cotan_laplacian(V, F) - igl.cotmatrix(V, F)
    assert abs(diff).max() < 1e-13


# --------------------------------------------------------------------------------------
# angle defect
# --------------------------------------------------------------------------------------

# gpytoolbox test/test_angle_defect.py, test_uniform_grid: the angle defect of a regular
# square grid is 0. gpytoolbox sets it to 0 at boundary vertices by convention; ddg's angle
# defect there is 2 pi minus the angle sum (not a curvature, see its docstring), so the
# assertion is made at the interior vertices, and at the boundary through ddg's geodesic
# curvature pi - (angle sum), which is 0 except at the four corners (pi / 2)
def test_gpytoolbox_angle_defect_uniform_grid():
    V, F = ddg.grid(40, 40)
    inner = ~ddg.Topology(F).is_boundary_vertex
    assert np.isclose(ddg.angle_defect(V, F)[inner], 0.0).all()
    kg = ddg.boundary_geodesic_curvature(V, F)
    corner = np.isin(np.arange(len(V)), [0, 40, 41 * 40, 41 * 41 - 1])
    assert np.isclose(kg[~inner & ~corner], 0.0).all() and np.isclose(kg[corner], np.pi / 2).all()
