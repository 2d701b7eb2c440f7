"""Distances, Hausdorff, normal deviation, metric distortion and the lantern (lecture 004 §3.3)."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from ddg import _reference
from ddg import convergence as cv


def _brute_force_triangle_distance(p, a, b, c, n=301):
    # an independent check: the nearest of the triangle's points on a grid of n x n samples
    s = np.linspace(0, 1, n)
    u, v = np.meshgrid(s, s)
    keep = u + v <= 1
    pts = a + u[keep][:, None] * (b - a) + v[keep][:, None] * (c - a)
    return np.linalg.norm(pts - p, axis=1).min()


def test_point_triangle_closest_in_every_region():
    rng = np.random.default_rng(3)
    A, B, C = rng.normal(size=(3, 300, 3))
    P = 2 * rng.normal(size=(300, 3))
    Q = ddg.point_triangle_closest(P, A, B, C)
    d = np.linalg.norm(Q - P, axis=1)
    brute = np.array([_brute_force_triangle_distance(P[k], A[k], B[k], C[k]) for k in range(300)])
    assert (d <= brute + 1e-13).all()  # never worse than any sampled point of the triangle (8e-16)
    assert (brute - d).max() < 1e-4  # and the sampling converges to it: 3.3e-5 measured for n = 301
    # Q lies in the triangle: barycentric coordinates in [0, 1]
    lam = ddg.barycentric_coordinates(np.vstack([A, B, C]), np.arange(900).reshape(3, 300).T,
                                      np.arange(300), Q)
    assert lam.min() > -1e-13  # -7.9e-16 measured
    # worked example: the seven regions of the unit right triangle in z = 0
    a, b, c = np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0])
    cases = {(-1, -1, 1): a, (2, -1, 0): b, (-1, 2, 0): c, (0.5, -1, 0): (0.5, 0, 0),
             (-1, 0.5, 3): (0, 0.5, 0), (1, 1, 0): (0.5, 0.5, 0), (0.2, 0.3, -4): (0.2, 0.3, 0)}
    P = np.array(list(cases), dtype=float)
    Q = ddg.point_triangle_closest(P, np.tile(a, (7, 1)), np.tile(b, (7, 1)), np.tile(c, (7, 1)))
    want = np.array([np.asarray(q, float) for q in cases.values()])
    assert np.allclose(Q, want, rtol=0, atol=5e-15)  # 2.8e-17 measured


def test_closest_points_on_mesh_are_exact():
    V, F = ddg.torus(1, 0.4, 16, 8, diagonal="random", seed=1)
    rng = np.random.default_rng(0)
    P = rng.uniform(-1.6, 1.6, (200, 3))
    Q, face, dist = ddg.closest_points_on_mesh(P, V, F)
    # against every face, by the NumPy twin of the tree search
    d2 = _reference.closest_points(P[::7], V, F)[2]
    np.testing.assert_allclose(dist[::7], np.sqrt(d2), rtol=0, atol=1e-14)
    assert np.allclose(np.linalg.norm(Q - P, axis=1), dist, rtol=0, atol=1e-15)  # 0 measured


def test_hausdorff_of_point_sets_and_meshes():
    A = np.array([[0.0, 0, 0], [1, 0, 0]])
    B = np.array([[0.0, 0.5, 0], [1, 0, 0], [3, 0, 0]])
    assert cv.hausdorff_distance(A, B) == pytest.approx(2.0, rel=1e-15, abs=0)  # 0 measured
    V, F = ddg.grid(4, 4)
    W = V + [0, 0, 0.25]
    assert cv.hausdorff_distance((V, F), (W, F)) == pytest.approx(0.25, rel=1e-15, abs=0)
    # symmetric, zero on itself
    assert cv.hausdorff_distance((V, F), (V, F)) == 0
    V2, F2 = ddg.icosphere(2)
    V3, F3 = ddg.icosphere(3)
    assert cv.hausdorff_distance((V2, F2), (V3, F3), per_edge=3) == pytest.approx(
        cv.hausdorff_distance((V3, F3), (V2, F2), per_edge=3), rel=1e-15, abs=0)
    with pytest.raises(ValueError, match="surface_samples"):
        cv.hausdorff_distance((V2, F2), ddg.ExactSphere())
    with pytest.raises(ValueError, match="analytic surface second"):
        cv.hausdorff_distance(ddg.ExactSphere(), (V2, F2))


@pytest.mark.parametrize("m, n", [(8, 8), (64, 8), (3, 16), (40, 6)])
def test_lantern_area_and_hausdorff_distance(m, n):
    V, F = ddg.schwarz_lantern(m, n)
    assert ddg.surface_area(V, F) == pytest.approx(cv.lantern_area(m, n), rel=1e-13, abs=0)  # 6.5e-16 measured
    th, z = np.meshgrid(np.linspace(0, 2 * np.pi, 8 * n, endpoint=False), np.linspace(0, 1, 2 * m + 1))
    S = np.c_[np.cos(th).ravel(), np.sin(th).ravel(), z.ravel()]
    d = cv.hausdorff_distance((V, F), ddg.ExactCylinder(), per_edge=9, surface_samples=S)  # 10 segments: midpoints
    assert d == pytest.approx(cv.lantern_hausdorff_distance(n), rel=1e-12, abs=0)  # 8.5e-15 measured


def test_lantern_numbers_of_the_issue():
    # to the digits quoted (half a unit of the last one)
    assert cv.lantern_area(8, 8) == pytest.approx(7.169, rel=0, abs=5e-4)
    assert cv.lantern_area(64, 8) == pytest.approx(30.45, rel=0, abs=5e-3)
    # the closed formula against the area of the generated mesh it describes
    for m, n in ((8, 8), (64, 8), (3, 17), (32, 3)):
        V, F = ddg.schwarz_lantern(m, n)
        assert ddg.face_areas(V, F).sum() == pytest.approx(cv.lantern_area(m, n), rel=5e-14, abs=0)  # 2.3e-16 measured
    with pytest.raises(ValueError):
        cv.lantern_area(0, 8)


def test_normal_deviation_follows_the_lantern_regimes():
    # r ~ k: normals converge; r = k^2: they do not
    dev_lin = [cv.normal_deviation(*ddg.schwarz_lantern(k, k), ddg.ExactCylinder()).max() for k in (8, 16, 32)]
    dev_sq = [cv.normal_deviation(*ddg.schwarz_lantern(k * k, k), ddg.ExactCylinder()).max() for k in (4, 8, 16)]
    assert dev_lin[0] > dev_lin[1] > dev_lin[2]
    assert np.log2(dev_lin[1] / dev_lin[2]) == pytest.approx(1, abs=0.1)  # 1.036 measured
    assert min(dev_sq) > 0.5  # radians: bounded away from zero


class _Plane:
    """The plane z = 0 with normal e_z, as an analytic surface."""

    def closest_point(self, P):
        return np.asarray(P, float) * [1, 1, 0]

    def normal(self, P):
        return np.tile([0.0, 0, 1], (len(P), 1))


@pytest.mark.parametrize("theta", [1e-9, 1e-12, 3e-5, 0.7])
def test_normal_deviation_keeps_its_digits_at_small_angles(theta):
    # a triangle tilted by theta about the x axis: its normal (0, -tan theta, 1) / |.|
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, np.tan(theta)]])
    F = np.array([[0, 1, 2], [0, 2, 1]])  # and the same with the opposite orientation
    dev = cv.normal_deviation(V, F, _Plane())
    assert dev[0] == pytest.approx(theta, rel=2e-15, abs=0)  # arccos(clip(cos)) gave 0 at 1e-9; 0 measured
    assert dev[1] == pytest.approx(np.pi - theta, abs=1e-15)


@pytest.mark.parametrize("surface, mesh", [
    (ddg.ExactSphere(), lambda: ddg.icosphere(2)),
    (ddg.ExactTorus(1, 0.4), lambda: ddg.torus(1, 0.4, 24, 12, diagonal="random", seed=2)),
    (ddg.ExactEllipsoid(1, 0.8, 0.6), lambda: (ddg.icosphere(3)[0] * [1, 0.8, 0.6], ddg.icosphere(3)[1])),
])
def test_geometric_splitting_triangle_by_triangle(surface, mesh):
    V, F = mesh()
    sp = cv.geometric_splitting(V, F, surface)
    A = cv.metric_distortion(V, F, surface)
    # A = P Q^-1 P, checked with finite differences: 5.7e-10 at most measured
    assert np.abs(sp["A"] - A).max() < 2e-9
    q = np.sort(np.linalg.eigvalsh(sp["Q"]), axis=1)
    assert np.allclose(q[:, 0], sp["cos"] ** 2, rtol=0, atol=2e-13)  # 1.1e-15 measured
    assert np.allclose(q[:, 1], 1, rtol=0, atol=2e-13)
    assert (np.linalg.eigvalsh(sp["P"]) > 0).all()  # within the reach


def test_metric_distortion_tends_to_identity_with_normal_convergence():
    errs = []
    for s in (2, 3, 4):
        V, F = ddg.icosphere(s)
        A = cv.metric_distortion(V, F, ddg.ExactSphere())
        errs.append(np.abs(A - np.eye(2)).max())
    assert errs[0] > errs[1] > errs[2]
    assert np.log2(errs[1] / errs[2]) == pytest.approx(2, abs=2e-2)  # 1.990 measured
    # the lantern with r = k^2 keeps a distorted metric
    A = cv.metric_distortion(*ddg.schwarz_lantern(64, 8), ddg.ExactCylinder())
    assert np.abs(A - np.eye(2)).max() > 10  # 23.7 measured


def test_ellipsoid_closest_point():
    E = ddg.ExactEllipsoid(1, 0.8, 0.6)
    rng = np.random.default_rng(5)
    P0 = E.project(rng.normal(size=(100, 3)))
    n = E.normal(P0)
    P = P0 + 0.05 * rng.uniform(-1, 1, (100, 1)) * n
    assert np.abs(E.closest_point(P) - P0).max() < 5e-14  # 2.2e-16 measured


@pytest.mark.parametrize("n", [4, 8, 16, 32])
def test_criss_cross_l2_counterexample(n):
    # lecture 004 §3.3: <H_n | phi_v> = lambda_n N_v at valence-4 and valence-8 vertices,
    # lambda_n = 2 (1 - cos(pi / n)) = h_n^2, barycentric masses (2/3) h^2 and (4/3) h^2,
    # hence H_n(p4) = 2 H_n(p8): no L^2 convergence
    V, F = ddg.criss_cross_cylinder(n)
    t = ddg.Topology(F)
    inner = ~t.is_boundary_vertex
    h = 2 * np.sin(np.pi / (2 * n))
    lam = 2 * (1 - np.cos(np.pi / n))
    assert lam / h**2 == pytest.approx(1, abs=1e-14)
    N = np.c_[V[:, :2], np.zeros(len(V))]  # outward radial unit normal (unit radius)
    weak = -(ddg.cotan_laplacian(V, t) @ V)  # <H|phi_i> in the lecture's H = kappa1 + kappa2
    assert np.allclose(weak[inner], lam * N[inner], rtol=0, atol=1e-14)  # 5.3e-15 measured
    m = ddg.vertex_areas(V, t, "barycentric")
    val = t.valence
    v4, v8 = inner & (val == 4), inner & (val == 8)
    assert np.allclose(m[v4], 2 / 3 * h**2, rtol=1e-12, atol=0) and np.allclose(m[v8], 4 / 3 * h**2, rtol=1e-12, atol=0)
    Hn = np.linalg.norm(weak / m[:, None], axis=1)
    # 1.8e-13 measured (n = 32)
    assert np.allclose(Hn[v4], 2 * Hn[v8], rtol=0, atol=2e-11) and np.allclose(Hn[v8], 0.75, rtol=0, atol=2e-11)
    # with mixed (= Voronoi: right isosceles) areas both masses are h^2 and H_n = N exactly
    mm = ddg.vertex_areas(V, t, "mixed")
    assert np.allclose(mm[inner], h**2, rtol=1e-12, atol=0)  # 6.3e-15 measured
    assert np.allclose(weak[inner] / mm[inner, None], N[inner], rtol=0, atol=1e-10)  # 5.5e-13 measured


def test_weak_mean_curvature_error_falls_where_pointwise_does_not():
    errs = []
    for n in (4, 8, 16):
        V, F = ddg.criss_cross_cylinder(n)
        errs.append(ddg.weak_mean_curvature_error(V, F, ddg.ExactCylinder())["norm"])
    errs = np.array(errs)
    assert (np.diff(errs) < 0).all()
    assert np.log2(errs[1] / errs[2]) > 0.9  # 0.972 measured
