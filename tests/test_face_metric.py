"""The discrete surface over reference triangles (lecture 004, section 3.1): the differential
DX_f, the per-face first fundamental form G_f = DX_fᵀ DX_f, and the gradient
DX_f G_f⁻¹ ∇(f ∘ X_f) — the third route to the hat gradient."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import ddg


def _noisy_sphere(seed=0, level=2, amplitude=0.05):
    V, F = ddg.icosphere(level)
    rng = np.random.default_rng(seed)
    return V * (1 + amplitude * rng.uniform(-1, 1, (len(V), 1))), F


def _triangle_soup(seed=1, m=300):
    rng = np.random.default_rng(seed)
    return rng.standard_normal((3 * m, 3)), np.arange(3 * m).reshape(m, 3)


MESHES = {
    "noisy icosphere": _noisy_sphere(),
    "torus, random diagonals": ddg.torus(1.0, 0.4, 16, 8, diagonal="random", seed=3),
    "jittered grid": ddg.grid(7, 6, "jittered", seed=4),
    "random triangles": _triangle_soup(),
}


def test_one_triangle_by_hand():
    V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])
    F = [[0, 1, 2]]
    np.testing.assert_array_equal(ddg.face_jacobians(V, F)[0], [[2, 0], [0, 1], [0, 0]])
    np.testing.assert_array_equal(ddg.face_metric(V, F)[0], [[4, 0], [0, 1]])
    # the first corner is the origin of the reference triangle: relabelling changes G_f
    np.testing.assert_array_equal(ddg.face_metric(V, [[1, 2, 0]])[0], [[5, 4], [4, 4]])
    V = np.array([[1.0, 1, 1], [2, 1, 1], [1.5, 1 + np.sqrt(3) / 2, 1]])   # equilateral, side 1
    np.testing.assert_allclose(ddg.face_metric(V, F)[0], [[1, 0.5], [0.5, 1]], atol=1e-15)


@pytest.mark.parametrize("name", MESHES)
def test_metric_is_the_gram_matrix_and_sqrt_det_is_twice_the_area(name):
    V, F = MESHES[name]
    DX = ddg.face_jacobians(V, F)
    X = V[F]
    np.testing.assert_array_equal(DX[:, :, 0], X[:, 1] - X[:, 0])
    np.testing.assert_array_equal(DX[:, :, 1], X[:, 2] - X[:, 0])
    G = ddg.face_metric(V, F)
    assert G.shape == (len(F), 2, 2)
    np.testing.assert_array_equal(G, np.swapaxes(G, 1, 2))                    # symmetric
    assert (np.linalg.eigvalsh(G) > 0).all()                                  # positive definite
    A = ddg.face_areas(V, F)
    rel = np.abs(np.sqrt(np.linalg.det(G)) - 2 * A) / (2 * A)
    assert rel.max() < 1e-12                                                  # (fg-metric-area)
    # the diagonal holds the squared lengths of the two edges at the first corner
    L = ddg.face_edge_lengths(V, F)          # L[f, c]: length of the edge opposite corner c
    np.testing.assert_allclose(G[:, 0, 0], L[:, 2] ** 2, rtol=1e-12)
    np.testing.assert_allclose(G[:, 1, 1], L[:, 1] ** 2, rtol=1e-12)


@pytest.mark.parametrize("name", MESHES)
def test_metric_is_invariant_under_rigid_motions_and_scales_like_length_squared(name):
    V, F = MESHES[name]
    G = ddg.face_metric(V, F)
    scale = np.abs(G).max()
    for seed in range(3):
        R = Rotation.random(random_state=seed).as_matrix()
        t = np.random.default_rng(seed).standard_normal(3) * 10
        for Q in (R, R @ np.diag([1.0, 1.0, -1.0])):                         # and a reflection
            Gm = ddg.face_metric(V @ Q.T + t, F)
            assert np.abs(Gm - G).max() < 1e-12 * max(scale, np.abs(t).max() ** 2)
    for s in (1e-3, 7.0, 1e3):
        np.testing.assert_allclose(ddg.face_metric(s * V, F), s**2 * G, rtol=1e-12,
                                   atol=1e-12 * s**2 * scale)
    # not invariant under a shear: the metric sees lengths and angles
    S = np.array([[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]])
    assert np.abs(ddg.face_metric(V @ S.T, F) - G).max() > 1e-2 * scale


@pytest.mark.parametrize("name", MESHES)
def test_gradient_through_reference_coordinates_equals_the_other_two_routes(name):
    V, F = MESHES[name]
    rng = np.random.default_rng(5)
    u = rng.standard_normal(len(V))
    g = ddg.face_gradient_from_metric(V, F, u)
    g_ref = ddg.face_gradient(V, F, u)
    assert np.abs(g - g_ref).max() <= 1e-12 * np.abs(g_ref).max()
    G = ddg.gradient_operator(V, F)                       # igl's layout: row d * m + f
    g_op = (G @ u).reshape(3, len(F)).T
    assert np.abs(g - g_op).max() <= 1e-12 * np.abs(g_op).max()
    # the hat functions: DX G⁻¹ ∇(B_c ∘ X) with ∇(B ∘ X) ∈ {(−1, −1), (1, 0), (0, 1)}
    gB = ddg.hat_function_gradients(V, F)
    DX, G = ddg.face_jacobians(V, F), ddg.face_metric(V, F)
    ref_grads = np.array([[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]])
    via_metric = np.einsum("fia,fab,cb->fci", DX, np.linalg.inv(G), ref_grads)
    assert np.abs(via_metric - gB).max() <= 1e-12 * np.abs(gB).max()
    # (x_k − x_j)^⊥ / 2A written out
    X = V[F]
    N = ddg.face_normals(V, F)
    A = ddg.face_areas(V, F)
    perp = np.cross(N[:, None, :], X[:, [2, 0, 1]] - X[:, [1, 2, 0]]) / (2 * A[:, None, None])
    assert np.abs(via_metric - perp).max() <= 1e-12 * np.abs(gB).max()


def test_gradient_is_tangent_and_satisfies_the_chain_rule():
    V, F = _noisy_sphere(seed=6)
    u = np.sin(V[:, 0]) + V[:, 1] * V[:, 2]
    g = ddg.face_gradient_from_metric(V, F, u)
    DX = ddg.face_jacobians(V, F)
    d = np.stack([u[F[:, 1]] - u[F[:, 0]], u[F[:, 2]] - u[F[:, 0]]], axis=1)
    np.testing.assert_allclose(np.einsum("fia,fi->fa", DX, g), d, atol=1e-13)   # DXᵀ g = ∇ũ
    N = ddg.face_normals(V, F)
    assert np.abs(np.einsum("fi,fi->f", g, N)).max() < 1e-12 * np.abs(g).max()
    # constants have no gradient; affine functions give the projection of their slope
    assert np.abs(ddg.face_gradient_from_metric(V, F, np.full(len(V), 2.5))).max() == 0
    a = np.array([0.3, -1.0, 0.6])
    np.testing.assert_allclose(ddg.face_gradient_from_metric(V, F, V @ a + 1),
                               a - (N @ a)[:, None] * N, atol=1e-12)


def test_gradient_is_the_same_for_every_labelling_of_the_faces():
    V, F = ddg.torus(1.0, 0.4, 12, 6, diagonal="random", seed=7)
    u = np.random.default_rng(8).standard_normal(len(V))
    g = ddg.face_gradient_from_metric(V, F, u)
    for shift in (1, 2):
        np.testing.assert_allclose(ddg.face_gradient_from_metric(V, np.roll(F, shift, axis=1), u),
                                   g, rtol=0, atol=1e-12 * np.abs(g).max())
    topo = ddg.Topology(F)
    np.testing.assert_allclose(ddg.face_gradient_from_metric(V, topo, u), g, rtol=0, atol=0)


@pytest.mark.parametrize("s", [1e-150, 1e-8, 1e8, 1e150])
def test_gradient_at_extreme_scales(s):
    V, F = _noisy_sphere(seed=9)
    u = V[:, 0] ** 2 - V[:, 1]
    g = ddg.face_gradient_from_metric(V, F, u)
    gs = ddg.face_gradient_from_metric(s * V, F, u)
    assert np.isfinite(gs).all()
    assert np.abs(s * gs - g).max() <= 1e-12 * np.abs(g).max()


def test_errors_name_the_problem():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]])
    F = [[0, 1, 2], [0, 1, 3]]                                   # face 1 is collinear
    for fn in (ddg.face_metric, lambda V, F: ddg.face_gradient_from_metric(V, F, np.zeros(4))):
        with pytest.raises(ddg.MeshError, match=r"zero-area faces 1\b"):
            fn(V, F)
    with pytest.raises(ddg.MeshError, match="zero-area faces 0"):
        ddg.face_metric(np.zeros((3, 3)), [[0, 1, 2]])           # all corners at one point
    good = [[0, 1, 2]]
    with pytest.raises(ValueError, match=r"f must have shape \(4,\)"):
        ddg.face_gradient_from_metric(V, good, np.zeros(3))
    with pytest.raises(ValueError, match="NaN or infinite"):
        ddg.face_gradient_from_metric(V, good, [0.0, np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="overflows on faces 0"):
        ddg.face_metric(1e200 * V, good)
    with pytest.raises(ddg.MeshError, match="shape"):
        ddg.face_jacobians(V[:, :2], good)
    with pytest.raises(ddg.MeshError):
        ddg.face_metric(V, [[0, 1, 7]])                          # index out of range
