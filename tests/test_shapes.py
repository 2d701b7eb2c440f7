"""Generated meshes: counts, orientation, exact surfaces, the meshes of lecture 004 §3.3."""

from __future__ import annotations

import numpy as np
import pytest

import ddg


def test_platonic_solids():
    for ctor, n, m, edge_angle in [(ddg.tetrahedron, 4, 4, np.arccos(-1 / 3)),
                                   (ddg.octahedron, 6, 8, np.pi / 2),
                                   (ddg.icosahedron, 12, 20, None)]:
        V, F = ctor()
        assert V.shape == (n, 3) and F.shape == (m, 3)
        assert np.allclose(np.linalg.norm(V, axis=1), 1, rtol=5e-14, atol=0)
        L = ddg.edge_lengths(V, F)
        assert np.allclose(L, L[0], rtol=5e-14, atol=0)  # regular: all edges equal
        if edge_angle is not None:  # angle subtended at the centre by an edge
            assert np.allclose(2 * np.arcsin(L / 2), edge_angle, rtol=5e-14, atol=0)


@pytest.mark.parametrize("s", [0, 1, 2, 4])
def test_icosphere_counts_and_radius(s):
    V, F = ddg.icosphere(s, radius=2.5)
    assert len(F) == 20 * 4**s and len(V) == 10 * 4**s + 2
    assert np.allclose(np.linalg.norm(V, axis=1), 2.5, rtol=5e-14, atol=0)
    ddg.validate_mesh(V, F, closed=True)


def test_uv_sphere():
    V, F = ddg.uv_sphere(6, 9, radius=0.5)
    assert len(V) == 5 * 9 + 2 and len(F) == 2 * 9 * 5
    assert np.allclose(np.linalg.norm(V, axis=1), 0.5, rtol=5e-14, atol=0)
    ddg.validate_mesh(V, F, closed=True)
    assert ddg.Topology(F).valence[[0, -1]].tolist() == [9, 9]


def test_sphere_mesh_area_converges_at_second_order():
    errs = [abs(ddg.surface_area(*ddg.icosphere(s)) - 4 * np.pi) for s in (3, 4, 5, 6)]
    orders = np.log2(np.array(errs[:-1]) / errs[1:])
    assert np.all(np.abs(orders - 2) < 0.05), orders


def test_torus_samples_both_representations():
    R, r = 1.3, 0.5
    V, F = ddg.torus(R, r, 30, 14)
    T = ddg.ExactTorus(R, r)
    assert np.abs(T.implicit(V)).max() < 5e-13
    assert np.allclose(T.project(V), V, rtol=0, atol=5e-14)
    theta, phi = T.angles(V)
    assert np.allclose(T.point(theta, phi), V, rtol=0, atol=5e-14)
    ddg.validate_mesh(V, F, closed=True)
    # outward normals of the mesh agree with the exact normal field to O(h^2)
    N = ddg.vertex_normals(V, F, "angle")
    assert np.einsum("vi,vi->v", N, T.normal(V)).min() > 0.99
    errs = [abs(ddg.surface_area(*ddg.torus(R, r, 2 * n, n)) - T.area) for n in (16, 32, 64)]
    assert np.all(np.abs(np.log2(np.array(errs[:-1]) / errs[1:]) - 2) < 0.1)


def test_exact_curvatures_of_the_analytic_surfaces():
    P = ddg.icosphere(1)[0] * 3.0
    S = ddg.ExactSphere(3.0)
    k1, k2 = S.principal_curvatures(P)
    assert np.allclose([k1, k2], 1 / 3, rtol=5e-14, atol=0)
    assert np.allclose(S.mean_curvature(P), 1 / 3, rtol=5e-14, atol=0)
    assert np.allclose(S.gaussian_curvature(P), 1 / 9, rtol=5e-14, atol=0)
    assert np.allclose(S.normal(P), P / 3, rtol=0, atol=5e-14)
    assert S.area == pytest.approx(36 * np.pi, rel=5e-14, abs=0)
    T = ddg.ExactTorus(2.0, 0.5)
    outer, inner, top = T.point(0, 0)[None], T.point(np.pi, 0)[None], T.point(np.pi / 2, 0)[None]
    assert T.gaussian_curvature(outer)[0] == pytest.approx(1 / (0.5 * 2.5), rel=5e-14, abs=0)
    assert T.gaussian_curvature(inner)[0] == pytest.approx(-1 / (0.5 * 1.5), rel=5e-14, abs=0)
    assert T.gaussian_curvature(top)[0] == pytest.approx(0, abs=1e-15)
    kmin, kmax = T.principal_curvatures(inner)
    assert (kmin[0], kmax[0]) == pytest.approx((-1 / 1.5, 2.0), rel=5e-14, abs=0)
    assert T.mean_curvature(outer)[0] == pytest.approx(0.5 * (2 + 1 / 2.5), rel=5e-14, abs=0)
    C = ddg.ExactCylinder(2.0)
    Pc = np.array([[2.0, 0, 5], [0, -2, 1]])
    assert np.allclose(C.normal(Pc), [[1, 0, 0], [0, -1, 0]], rtol=0, atol=5e-14)
    assert np.allclose(C.mean_curvature(Pc), 0.25, rtol=5e-14, atol=0)
    assert np.allclose(C.gaussian_curvature(Pc), 0, rtol=0, atol=1e-15)
    assert np.allclose(C.project(Pc * [2, 2, 1]), Pc, rtol=0, atol=2e-13)
    # Gauss-Bonnet for the torus: the integral of K vanishes (trapezoidal rule is exact here)
    th = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    P = T.point(th, np.zeros_like(th))
    dA = T.r * (T.R + T.r * np.cos(th)) * (2 * np.pi / 64) * 2 * np.pi
    assert abs(np.sum(T.gaussian_curvature(P) * dA)) < 5e-13


@pytest.mark.parametrize("diagonal", ["regular", "alternating", "random"])
def test_cylinder(diagonal):
    V, F = ddg.cylinder(10, 4, radius=2.0, height=3.0, diagonal=diagonal, seed=0)
    ddg.validate_mesh(V, F)
    assert np.allclose(np.hypot(V[:, 0], V[:, 1]), 2.0, rtol=5e-14, atol=0)
    assert V[:, 2].min() == 0 and V[:, 2].max() == 3.0
    N = ddg.face_normals(V, F)
    centroid_dir = V[F].mean(axis=1) * [1, 1, 0]
    assert (np.einsum("fi,fi->f", N, centroid_dir) > 0).all()  # outward


def test_alternating_cylinder_has_valences_4_and_8():
    V, F = ddg.cylinder(8, 4, diagonal="alternating")
    t = ddg.Topology(F)
    assert set(t.valence[~t.is_boundary_vertex]) == {4, 8}


@pytest.mark.parametrize("kind", ["regular", "jittered", "delaunay"])
def test_grid(kind):
    V, F = ddg.grid(7, 5, kind, seed=3, size=(2.0, 1.0))
    ddg.validate_mesh(V, F)
    assert np.allclose(ddg.face_normals(V, F), [0, 0, 1], rtol=0, atol=5e-14)
    assert ddg.surface_area(V, F) == pytest.approx(2.0, rel=5e-14, abs=0)
    assert V[:, 0].min() == 0 and V[:, 0].max() == 2.0 and V[:, 1].max() == 1.0
    if kind != "delaunay":
        assert len(V) == 8 * 6 and len(F) == 2 * 7 * 5


def test_jittered_grid_is_reproducible_and_moves_only_interior_vertices():
    V1, _ = ddg.grid(6, 6, "jittered", seed=11)
    V2, _ = ddg.grid(6, 6, "jittered", seed=11)
    V0, F = ddg.grid(6, 6)
    assert np.array_equal(V1, V2)
    t = ddg.Topology(F)
    assert np.array_equal(V1[t.is_boundary_vertex], V0[t.is_boundary_vertex])
    assert not np.allclose(V1[~t.is_boundary_vertex], V0[~t.is_boundary_vertex])


def test_delaunay_grid_is_delaunay():
    V, F = ddg.grid(8, 8, "delaunay", seed=4)
    t = ddg.Topology(F)
    cot = ddg.corner_cotangents(V, F)
    inner = t.interior_edges
    fl = t.edge_faces[inner]
    c = t.edge_flap_corners[inner]
    # Delaunay <=> cot alpha + cot beta >= 0 on every interior edge
    assert (cot[fl[:, 0], c[:, 0]] + cot[fl[:, 1], c[:, 1]] > -1e-12).all()


def lantern_area_closed_form(m, n, radius=1.0, height=1.0):
    return 2 * m * n * np.sin(np.pi / n) * np.sqrt((height / m) ** 2 + radius**2 * (1 - np.cos(np.pi / n)) ** 2)


@pytest.mark.parametrize("m, n", [(1, 3), (8, 8), (64, 8), (5, 17), (40, 6)])
def test_schwarz_lantern_area_and_congruent_triangles(m, n):
    V, F = ddg.schwarz_lantern(m, n)
    assert len(V) == (m + 1) * n and len(F) == 2 * m * n
    ddg.validate_mesh(V, F)
    A = ddg.face_areas(V, F)
    assert np.allclose(A, A[0], rtol=1e-12, atol=0)  # all triangles congruent
    assert A.sum() == pytest.approx(lantern_area_closed_form(m, n), rel=1e-13, abs=0)
    assert np.allclose(np.hypot(V[:, 0], V[:, 1]), 1, rtol=5e-14, atol=0)


def test_schwarz_lantern_numbers_of_the_lecture():
    assert ddg.surface_area(*ddg.schwarz_lantern(8, 8)) == pytest.approx(7.169, abs=5e-4)
    assert ddg.surface_area(*ddg.schwarz_lantern(64, 8)) == pytest.approx(30.45, abs=5e-3)
    # m = n^2 tends to 2 pi sqrt(1 + pi^4 / 4)
    n = 60
    assert ddg.surface_area(*ddg.schwarz_lantern(n * n, n)) == pytest.approx(
        2 * np.pi * np.sqrt(1 + np.pi**4 / 4), rel=1e-3)


def test_schwarz_lantern_rings_are_staggered():
    V, F = ddg.schwarz_lantern(3, 6)
    u = np.arctan2(V[:, 1], V[:, 0]).reshape(4, 6)
    du = np.mod(u[1] - u[0], 2 * np.pi)
    assert np.allclose(du, np.pi / 6, rtol=2e-13, atol=0)


@pytest.mark.parametrize("n", [2, 3, 6, 10])
def test_criss_cross_cylinder(n):
    V, F = ddg.criss_cross_cylinder(n)
    ddg.validate_mesh(V, F)
    h = 2 * np.sin(np.pi / (2 * n))
    t = ddg.Topology(F)
    assert np.allclose(ddg.edge_lengths(V, F)[ddg.edge_lengths(V, F) < 1.2 * h], h, rtol=2e-13, atol=0)
    assert set(t.valence[~t.is_boundary_vertex]) == {4, 8}
    theta = np.sort(ddg.corner_angles(V, F), axis=1)
    assert np.allclose(theta, [np.pi / 4, np.pi / 4, np.pi / 2], rtol=5e-13, atol=0)  # right isosceles
    assert np.allclose(ddg.face_areas(V, F), h * h / 2, rtol=5e-13, atol=0)
    assert V[:, 2].max() <= 2 * np.pi + 1e-12
    assert len(V) % (2 * n) == 0


def test_genus_surfaces():
    for g in (1, 2, 3, 4):
        V, F = ddg.genus_surface(g, subdivisions=1)
        t = ddg.Topology(F)
        assert t.genus == g and t.n_boundary_components == 0
        ddg.validate_mesh(V, F, closed=True)
        vol = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
        assert vol > 0
    V, F = ddg.genus_surface(2, 0)
    vol = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    assert vol == pytest.approx(13, rel=5e-14, abs=0)


@pytest.mark.parametrize("call", [
    lambda: ddg.icosphere(-1), lambda: ddg.icosphere(1.5), lambda: ddg.icosphere(2, radius=0),
    lambda: ddg.uv_sphere(1, 5), lambda: ddg.torus(1, 2), lambda: ddg.torus(1, 0.5, 2, 5),
    lambda: ddg.cylinder(2, 1), lambda: ddg.cylinder(5, 2, diagonal="zigzag"),
    lambda: ddg.grid(0, 3), lambda: ddg.grid(3, 3, "hex"), lambda: ddg.grid(3, 3, "jittered", jitter=0.7),
    lambda: ddg.schwarz_lantern(0, 5), lambda: ddg.schwarz_lantern(3, 2), lambda: ddg.criss_cross_cylinder(1),
    lambda: ddg.criss_cross_cylinder(4, height=0.1), lambda: ddg.genus_surface(0), lambda: ddg.torus(np.nan, 0.1),
    lambda: ddg.icosphere(True),
])
def test_bad_parameters(call):
    with pytest.raises(ValueError):
        call()


def test_points_must_be_k_by_3():
    with pytest.raises(ValueError, match="points must have shape"):
        ddg.ExactSphere().normal(np.zeros(3))
