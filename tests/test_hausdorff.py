"""Hausdorff distances and exact closest points: hand-made cases, the NumPy reference
against the compiled tree, libigl's ``hausdorff``, degenerate faces, scales, memory."""

from __future__ import annotations

import tracemalloc

import igl
import numpy as np
import pytest

import ddg
from ddg import _bvh
from ddg import _reference
from ddg import convergence as cv


def _triangle(shift=(0.0, 0.0, 0.0)):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]) + shift
    return V, np.array([[0, 1, 2]])


def _disk(n, radius=1.0):
    """Fan of the regular n-gon inscribed in the circle of the given radius."""
    t = 2 * np.pi * np.arange(n) / n
    V = np.vstack([[0.0, 0, 0], np.c_[radius * np.cos(t), radius * np.sin(t), np.zeros(n)]])
    F = np.c_[np.zeros(n, int), 1 + np.arange(n), 1 + (np.arange(n) + 1) % n]
    return V, F


def _quad(h, diagonal):
    """A non-planar quad (two opposite corners lifted by h), split along either diagonal."""
    V = np.array([[0.0, 0, h], [1, 0, 0], [1, 1, h], [0, 1, 0]])
    F = [[0, 1, 2], [0, 2, 3]] if diagonal == 0 else [[0, 1, 3], [1, 2, 3]]
    return V, np.array(F)


def test_kernel_matches_the_numpy_reference_including_degenerate_triangles():
    rng = np.random.default_rng(7)
    A, B, C = rng.normal(size=(3, 400, 3))
    B[:40] = A[:40]  # repeated corner: a segment
    C[40:80] = A[40:80] + 0.3 * (B[40:80] - A[40:80])  # collinear corners
    B[80:100] = C[80:100] = A[80:100]  # a point
    P = 2 * rng.normal(size=(400, 3))
    ref = _reference.closest_on_triangle(P, A, B, C)
    assert np.isfinite(ref).all()
    got = np.array([_bvh.closest_on_triangle(*P[k], *A[k], *B[k], *C[k]) for k in range(400)])
    assert np.abs(got - ref).max() < 1e-14
    # the degenerate ones by hand: nearest point of the segment / the point
    seg = ddg.geometry._segment_closest(P[:40], A[:40], C[:40])
    assert np.abs(ref[:40] - seg).max() < 1e-14
    assert np.array_equal(ref[80:100], A[80:100])


def test_closest_points_on_mesh_match_brute_force_with_degenerate_faces():
    V, F = ddg.torus(1, 0.4, 16, 8, diagonal="random", seed=1)
    F = np.vstack([F, [[0, 5, 5], [3, 3, 3]]])  # a segment face and a point face
    rng = np.random.default_rng(0)
    P = rng.uniform(-1.6, 1.6, (150, 3))
    Q, face, dist = ddg.closest_points_on_mesh(P, V, F)
    assert np.abs(dist - np.sqrt(_reference.closest_points(P, V, F)[2])).max() < 1e-14
    assert np.allclose(np.linalg.norm(Q - P, axis=1), dist, atol=1e-15)
    X = V[F[face]]
    again = ddg.point_triangle_closest(P, X[:, 0], X[:, 1], X[:, 2])
    assert np.abs(again - Q).max() < 1e-14  # Q lies on the face reported


def test_parallel_triangles_by_hand():
    # in-plane shift 0.3, offset 0.4: every corner is sqrt(0.3^2 + 0.4^2) = 0.5 away
    A, B = _triangle(), _triangle((0.3, 0.0, 0.4))
    assert ddg.hausdorff_distance(A, B) == pytest.approx(0.5, abs=1e-15)
    assert ddg.hausdorff_distance(A, B, tol=1e-12) == pytest.approx(0.5, abs=1e-12)
    # straight above: the plane distance
    assert ddg.hausdorff_distance(_triangle(), _triangle((0, 0, 0.25))) == pytest.approx(0.25, abs=1e-15)


@pytest.mark.parametrize("n", [4, 6, 8, 12])
def test_circle_and_inscribed_polygon(n):
    # the disk of a fine 8n-gon against the inscribed n-gon: the gap at an arc's midpoint,
    # r (1 - cos(pi / n)); the n-gon lies inside, so the other direction is 0
    big, small = _disk(8 * n, 2.0), _disk(n, 2.0)
    want = 2.0 * (1 - np.cos(np.pi / n))
    assert ddg.hausdorff_distance(big, small) == pytest.approx(want, rel=1e-13)
    assert ddg.hausdorff_distance(small, big, tol=1e-10) == pytest.approx(want, abs=1e-10)
    assert cv._one_sided(small, big, 0) < 1e-15


def test_two_triangulations_of_a_quad_edge_edge_case():
    # libigl's documented limitation: the vertex-based distance misses the gap between the
    # two diagonals; the surface distance (tol) finds it: h / sqrt(2 h^2 + 1), attained at
    # the midpoint of one diagonal (distance to the planes of the other two triangles)
    h = 0.3
    A, B = _quad(h, 0), _quad(h, 1)
    assert ddg.hausdorff_distance(A, B) == 0.0 == igl.hausdorff(*A, *B)
    want = h / np.sqrt(2 * h**2 + 1)
    d = ddg.hausdorff_distance(A, B, tol=1e-11)
    assert want - 1e-15 <= d + 1e-11 and d <= want + 1e-15
    # every sample is a lower bound; 16 segments per edge hit the diagonal's midpoint
    assert ddg.hausdorff_distance(A, B, per_edge=4) <= d + 1e-15
    assert ddg.hausdorff_distance(A, B, per_edge=15) == pytest.approx(want, abs=1e-15)


def _pairs():
    V4, F4 = ddg.icosphere(4)
    V3, F3 = ddg.icosphere(3)
    Vt, Ft = ddg.torus(1, 0.4, 40, 20, diagonal="random", seed=3)
    rng = np.random.default_rng(11)
    yield (V4, F4), (V3 * 1.02 + 0.01, F3)
    yield (Vt, Ft), (Vt + 0.01 * rng.normal(size=Vt.shape), Ft)
    Vg, Fg = ddg.grid(20, 20, kind="jittered", seed=2)
    yield (Vg, Fg), (Vg + [0.05, -0.02, 0.1] + 0.02 * rng.normal(size=Vg.shape), Fg)
    yield (V4, F4), (Vt * 0.5, Ft)


@pytest.mark.parametrize("k", range(4))
def test_agrees_with_igl_hausdorff(k):
    A, B = list(_pairs())[k]
    d = ddg.hausdorff_distance(A, B)
    assert d == pytest.approx(igl.hausdorff(*A, *B), abs=1e-10)
    assert ddg.hausdorff_distance(B, A) == d  # symmetric
    # the surface distance is at least the vertex distance and symmetric too
    t = ddg.hausdorff_distance(A, B, tol=1e-8)
    assert d <= t + 1e-15
    assert ddg.hausdorff_distance(B, A, tol=1e-8) == pytest.approx(t, abs=1e-8)


def test_grid_plus_one_large_triangle():
    # one large face used to set the search radius of every query (minutes, gigabytes)
    V, F = ddg.grid(60, 60)
    V = np.vstack([V, [[-5.0, -5, 1], [6, -5, 1], [0, 6, 1]]])
    F = np.vstack([F, [[len(V) - 3, len(V) - 2, len(V) - 1]]])
    W = V + [0.004, 0.003, 0.02]
    d = ddg.hausdorff_distance((V, F), (W, F))
    assert d == pytest.approx(igl.hausdorff(V, F, W, F), abs=1e-12)
    rng = np.random.default_rng(1)
    P = rng.uniform(-2, 3, (60, 3))
    assert np.abs(ddg.closest_points_on_mesh(P, V, F)[2] - np.sqrt(_reference.closest_points(P, V, F)[2])).max() < 1e-14


def test_memory_is_linear_on_a_50k_face_pair():
    V, F = ddg.icosphere(5)  # 20 480 faces
    W, G = ddg.torus(1.0, 0.45, 180, 90, diagonal="random", seed=5)  # 32 400 faces
    tracemalloc.start()
    try:
        ddg.hausdorff_distance((V, F), (W, G))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # inputs, face corners and the tree: a few hundred bytes per face, nothing quadratic
    assert peak < 1000 * (len(F) + len(G))


@pytest.mark.parametrize("scale", [1e150, 1e-150, 1e300, 1e-300])
def test_any_finite_scale(scale):
    A, B = _quad(0.3, 0), _quad(0.3, 1)
    B = (B[0] + [0.1, 0.2, 0.05], B[1])
    d1 = ddg.hausdorff_distance(A, B)
    d = ddg.hausdorff_distance((A[0] * scale, A[1]), (B[0] * scale, B[1]))
    assert d == pytest.approx(d1 * scale, rel=1e-13)
    t1 = ddg.hausdorff_distance(A, B, tol=1e-9)
    t = ddg.hausdorff_distance((A[0] * scale, A[1]), (B[0] * scale, B[1]), tol=1e-9 * scale)
    assert t == pytest.approx(t1 * scale, rel=1e-8)
    P = A[0] * scale
    dist = ddg.closest_points_on_mesh(P + [0, 0, scale], B[0] * scale, B[1])[2]
    assert np.allclose(dist / scale, ddg.closest_points_on_mesh(A[0] + [0, 0, 1], *B)[2], rtol=1e-13)


def test_repeated_index_faces_are_segments():
    # a face (c, t, t) is the segment from the grid's centre c up to t = c + (0, 0, 1)
    V, F = ddg.grid(6, 6)
    c = int(np.flatnonzero(np.all(np.isclose(V, [0.5, 0.5, 0]), axis=1))[0])
    Vd = np.vstack([V, [0.5, 0.5, 1.0]])
    Fd = np.vstack([F, [[c, len(V), len(V)]]])
    P = np.array([[0.5, 0.7, 0.6], [0.5, 0.5, 1.5], [0.9, 0.9, 0.05]])
    assert np.allclose(ddg.closest_points_on_mesh(P, Vd, Fd)[2], [0.2, 0.5, 0.05], atol=1e-15)
    # the tip is 1 above the grid, nothing of the grid is farther
    assert ddg.hausdorff_distance((Vd, Fd), (V, F)) == pytest.approx(1.0, abs=1e-15)
    assert ddg.hausdorff_distance((Vd, Fd), (V, F), tol=1e-9) == pytest.approx(1.0, abs=1e-9)
    assert ddg.hausdorff_distance((Vd, Fd), (V, F)) == pytest.approx(igl.hausdorff(Vd, Fd, V, F), abs=1e-15)


def test_hausdorff_errors():
    A, B = _triangle(), _triangle((0, 0, 1))
    for bad in (0, -1, np.nan, np.inf):
        with pytest.raises(ValueError, match="tol must be"):
            ddg.hausdorff_distance(A, B, tol=bad)
    with pytest.raises(ValueError, match="two meshes"):
        ddg.hausdorff_distance(A[0], B, tol=1e-6)
    with pytest.raises(ValueError, match="not both"):
        ddg.hausdorff_distance(A, B, tol=1e-6, per_edge=2)
    with pytest.raises(ddg.MeshError, match="NaN or infinite"):
        ddg.hausdorff_distance((np.full((3, 3), np.inf), A[1]), B)
    with pytest.raises(ddg.MeshError, match="out of range"):
        ddg.hausdorff_distance((A[0], [[0, 1, 3]]), B)
    with pytest.raises(ValueError, match="B holds no points"):
        ddg.hausdorff_distance(A, np.zeros((0, 3)))
    with pytest.raises(ValueError, match="no points to measure from"):
        ddg.hausdorff_distance(A, ddg.ExactSphere(), surface_samples=np.zeros((0, 3)))
    with pytest.raises(OverflowError, match="largest float64"):
        far = np.array([[1.0, 1, 1], [1, 1, 0.9], [1, 0.9, 1]]) * 1.5e308
        ddg.hausdorff_distance((far, A[1]), (-far, A[1]))


def test_triangle_upper_bound_kernel_matches_brute_force():
    # the bound of the surface distance: min over faces g of max over corners of d(corner, g),
    # compiled tree search against its NumPy twin (every face)
    V, F = ddg.torus(1, 0.4, 12, 6, diagonal="random", seed=4)
    rng = np.random.default_rng(2)
    T = rng.uniform(-1.5, 1.5, (40, 1, 3)) + 0.2 * rng.normal(size=(40, 3, 3))
    tree = ddg.geometry._FaceTree(V, F)
    got = tree.upper_bounds(T, np.full((40, 3), -1))
    hinted = tree.upper_bounds(T, rng.integers(0, len(F), (40, 3)))
    want = np.sqrt(_reference.triangle_upper_bounds(T, V, F))
    assert np.abs(got - want).max() < 1e-14 and np.abs(hinted - want).max() < 1e-14
    # and it bounds the distance of every point of the triangle
    lam = rng.dirichlet(np.ones(3), 50)
    for k in range(0, 40, 8):
        P = lam @ T[k]
        assert (ddg.closest_points_on_mesh(P, V, F)[2] <= got[k] + 1e-14).all()
