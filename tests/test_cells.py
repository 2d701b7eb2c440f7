"""Tests of ddg.cells: cell centres, cell pieces, vertex cells and the shoelace formula."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import Voronoi
from scipy.spatial.transform import Rotation

import ddg
from ddg import cells


def _height_field(seed=0, n=8):
    V, F = ddg.grid(n, n, kind="delaunay", seed=seed)
    V = V.copy()
    V[:, 2] = 0.05 * np.random.default_rng(seed).standard_normal(len(V))
    return V, F


MESHES = {
    "delaunay": ddg.grid(10, 10, kind="delaunay", seed=0),
    "jittered": ddg.grid(6, 5, kind="jittered", seed=1),
    "icosphere": ddg.icosphere(2),
    "torus-random": ddg.torus(n_major=12, n_minor=6, diagonal="random", seed=2),
    "cylinder": ddg.cylinder(10, 3, diagonal="random", seed=3),
    "genus2": ddg.genus_surface(2, 1),
    "height-field": _height_field(4),
}
PLANAR = ["delaunay", "jittered"]


def _random_triangles(k=200, seed=0):
    rng = np.random.default_rng(seed)
    V = rng.standard_normal((3 * k, 3))
    F = np.arange(3 * k).reshape(k, 3)
    return V, F


# --------------------------------------------------------------------------------------
# centres
# --------------------------------------------------------------------------------------

def test_circumcentre_is_equidistant_and_in_the_plane():
    V, F = _random_triangles()
    C = cells.face_circumcenters(V, F)
    d = np.linalg.norm(V[F] - C[:, None, :], axis=2)
    assert np.allclose(d, d[:, :1], rtol=1e-13, atol=0)
    N = ddg.face_normals(V, F)
    off = np.einsum("fi,fi->f", C - V[F[:, 0]], N)
    assert np.abs(off).max() < 2e-14 * d.max()


def test_circumcentre_of_right_and_obtuse_triangles():
    V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 2, 0], [4, 0, 0], [2, 0.5, 0]])
    C = cells.face_circumcenters(V, [[0, 1, 2], [0, 3, 4]])
    assert np.allclose(C[0], [1, 1, 0], atol=1e-15, rtol=5e-14)          # midpoint of the hypotenuse
    # obtuse at (2, 0.5): circumcentre on x = 2, below the longest edge y = 0
    assert np.isclose(C[1, 0], 2, rtol=5e-14, atol=0) and C[1, 1] < 0
    assert np.isclose(np.linalg.norm(C[1] - V[0]), np.linalg.norm(C[1] - V[4]), rtol=5e-14, atol=0)


def test_circumcentre_moves_with_rigid_motions_and_scales():
    V, F = _random_triangles(50, seed=1)
    R = Rotation.from_rotvec([0.3, -1.1, 0.7]).as_matrix()
    t = np.array([5.0, -2, 1])
    C = cells.face_circumcenters(V, F)
    assert np.allclose(cells.face_circumcenters(V @ R.T + t, F), C @ R.T + t, atol=0, rtol=2e-12)
    assert np.allclose(cells.face_circumcenters(1e-6 * V, F), 1e-6 * C, rtol=2e-11, atol=0)


def test_barycentres():
    V, F = _random_triangles(10)
    assert np.allclose(cells.face_barycenters(V, F), V[F].sum(axis=1) / 3, rtol=5e-14, atol=0)
    topo = ddg.Topology(F)
    assert np.array_equal(cells.face_barycenters(V, topo), cells.face_barycenters(V, F))


def test_mixed_centre_is_circumcentre_or_midpoint_of_the_longest_edge():
    V, F = MESHES["delaunay"]
    P = cells.face_cell_centers(V, F, "mixed")
    C = cells.face_circumcenters(V, F)
    theta = ddg.corner_angles(V, F)
    obtuse = theta.max(axis=1) > np.pi / 2
    assert 0 < obtuse.sum() < len(F)
    assert np.array_equal(P[~obtuse], C[~obtuse])
    L = ddg.face_edge_lengths(V, F)
    c = np.argmax(L, axis=1)  # longest edge is opposite the obtuse corner
    f = np.flatnonzero(obtuse)
    mid = 0.5 * (V[F[f, (c[f] + 1) % 3]] + V[F[f, (c[f] + 2) % 3]])
    assert np.allclose(P[f], mid, atol=1e-15, rtol=5e-14)
    # and the mixed centre always lies in the closed triangle (barycentric coords >= 0)
    X = V[F][:, :, :2]
    T = np.stack([X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]], axis=2)
    lam = np.linalg.solve(T, (P[:, :2] - X[:, 0])[..., None])[..., 0]
    assert (lam >= -1e-12).all() and (lam.sum(axis=1) <= 1 + 1e-12).all()


# --------------------------------------------------------------------------------------
# pieces and cells: their areas are ddg.vertex_areas
# --------------------------------------------------------------------------------------

def _piece_areas(V, F, kind):
    Q = cells.corner_cell_pieces(V, F, kind)
    N = ddg.face_normals(V, F)
    return np.array([[cells.polygon_area(Q[f, c], N[f]) for c in range(3)] for f in range(len(F))])


@pytest.mark.parametrize("kind", cells.CELL_KINDS)
@pytest.mark.parametrize("name", list(MESHES))
def test_piece_areas_sum_to_vertex_areas(name, kind):
    V, F = MESHES[name]
    a = _piece_areas(V, F, kind)
    A = np.bincount(F.ravel(), a.ravel(), minlength=len(V))
    ref = ddg.vertex_areas(V, F, kind)
    assert np.allclose(A, ref, rtol=1e-12, atol=0)
    assert np.isclose(A.sum(), ddg.surface_area(V, F), rtol=5e-14, atol=0)


def test_voronoi_piece_is_the_voronoi_formula_and_negative_in_obtuse_triangles():
    V, F = MESHES["delaunay"]
    a = _piece_areas(V, F, "voronoi")
    L2 = ddg.face_edge_lengths(V, F) ** 2     # L2[f, c]: edge opposite corner c
    cot = ddg.corner_cotangents(V, F)
    # corner c: (|x_c - x_{c+2}|^2 cot θ_{c+1} + |x_c - x_{c+1}|^2 cot θ_{c+2}) / 8
    c1, c2 = [1, 2, 0], [2, 0, 1]
    formula = (L2[:, c1] * cot[:, c1] + L2[:, c2] * cot[:, c2]) / 8
    assert np.abs(a - formula).max() < 1e-15
    obtuse = (cot < 0).any(axis=1)
    assert (a[~obtuse] > 0).all() and (a[obtuse] < 0).any()
    assert (_piece_areas(V, F, "mixed") > 0).all()


@pytest.mark.parametrize("kind", cells.CELL_KINDS)
@pytest.mark.parametrize("name", PLANAR)
def test_vertex_cell_polygon_area_is_the_vertex_area(name, kind):
    V, F = MESHES[name]
    topo = ddg.Topology(F)
    ref = ddg.vertex_areas(V, F, kind)
    got = np.array([cells.polygon_area(cells.vertex_cell_polygon(V, topo, v, kind))
                    for v in range(len(V))])
    assert np.abs(got - ref).max() < 1e-15
    # polygon sizes: 2 d for interior vertices, 2 d + 2 at the boundary (d faces)
    v_in = int(np.flatnonzero(~topo.is_boundary_vertex)[0])
    v_bd = int(np.flatnonzero(topo.is_boundary_vertex)[0])
    for v in (v_in, v_bd):
        d = len(topo.vertex_faces(v))
        k = len(cells.vertex_cell_polygon(V, F, v, kind))
        assert k == 2 * d + 2 * bool(topo.is_boundary_vertex[v])


def test_voronoi_areas_of_a_delaunay_triangulation_are_its_voronoi_cells():
    V, F = MESHES["delaunay"]
    topo = ddg.Topology(F)
    A = ddg.vertex_areas(V, F, "voronoi")
    vor = Voronoi(V[:, :2])
    inner = np.flatnonzero(~topo.is_boundary_vertex)
    for i in inner:
        region = vor.regions[vor.point_region[i]]
        assert -1 not in region
        P = vor.vertices[region]
        c = P.mean(axis=0)
        P = P[np.argsort(np.arctan2(P[:, 1] - c[1], P[:, 0] - c[0]))]
        assert abs(cells.polygon_area(P) - A[i]) < 1e-13


def test_mixed_cell_of_an_obtuse_corner_is_half_the_triangle():
    V = np.array([[0.0, 0, 0], [4, 0, 0], [2, 0.5, 0]])
    F = np.array([[0, 1, 2]])
    areas = [cells.polygon_area(cells.vertex_cell_polygon(V, F, v, "mixed")) for v in range(3)]
    assert np.allclose(areas, [0.25, 0.25, 0.5], atol=0, rtol=5e-14)
    vor = [cells.polygon_area(cells.vertex_cell_polygon(V, F, v, "voronoi")) for v in range(3)]
    assert np.allclose(vor, ddg.vertex_areas(V, F, "voronoi"), atol=0, rtol=5e-14)
    assert vor[0] < 0 and vor[1] < 0 and vor[2] > 0.5  # the acute corners go negative


# --------------------------------------------------------------------------------------
# shoelace
# --------------------------------------------------------------------------------------

def test_polygon_area_signs_and_space_polygons():
    sq = np.array([[0.0, 0], [2, 0], [2, 1], [0, 1]])
    assert cells.polygon_area(sq) == 2.0
    assert cells.polygon_area(sq[::-1]) == -2.0
    assert np.isclose(cells.polygon_area(sq + [1e6, -3e6]), 2.0, rtol=5e-14, atol=0)
    R = Rotation.from_rotvec([0.4, 0.2, -0.9]).as_matrix()
    P3 = np.column_stack([sq, np.zeros(4)]) @ R.T
    n = R @ np.array([0.0, 0, 1])
    assert np.isclose(cells.polygon_area(P3, n), 2.0, rtol=5e-14, atol=0)
    assert np.isclose(cells.polygon_area(P3, -n), -2.0, rtol=5e-14, atol=0)
    # a figure eight: the two loops cancel
    eight = np.array([[0.0, 0], [1, 1], [1, 0], [0, 1]])
    assert np.isclose(cells.polygon_area(eight), 0.0, rtol=0, atol=1e-15)


# --------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------

def test_errors():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    with pytest.raises(ddg.MeshError, match="zero-area faces 0"):
        cells.face_circumcenters(V, [[0, 1, 2], [0, 1, 3]])
    with pytest.raises(ddg.MeshError):
        cells.face_cell_centers(V, [[0, 1, 2]], "mixed")
    assert np.allclose(cells.face_cell_centers(V, [[0, 1, 2]], "barycentric"), [[1, 0, 0]],
                       rtol=0, atol=5e-14)
    Vg, Fg = ddg.grid(2, 2)
    with pytest.raises(ValueError, match="kind must be one of"):
        cells.face_cell_centers(Vg, Fg, "circumcentric")
    with pytest.raises(ValueError, match="kind must be one of"):
        cells.vertex_cell_polygon(Vg, Fg, 0, "dual")
    with pytest.raises(ValueError, match="vertex index"):
        cells.vertex_cell_polygon(Vg, Fg, len(Vg), "mixed")
    with pytest.raises(ddg.MeshError):
        cells.vertex_cell_polygon(Vg, np.vstack([Fg, Fg[:1]]), 0, "mixed")  # non-manifold
    with pytest.raises(ddg.MeshError):
        cells.face_barycenters(Vg, Fg + 100)
    with pytest.raises(ValueError, match="polygon"):
        cells.polygon_area([[0, 0], [1, 1]])
    with pytest.raises(ValueError, match="normal"):
        cells.polygon_area(np.zeros((3, 3)), normal=[0, 1])
