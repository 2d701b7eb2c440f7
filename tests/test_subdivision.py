"""Loop subdivision: the weights of lecture 004 §1.3, the refinement, the limit surface."""

from __future__ import annotations

import numpy as np
import pytest

import ddg


def test_loop_beta():
    assert float(ddg.loop_beta(6)) == pytest.approx(1 / 16, abs=1e-17)
    assert float(ddg.loop_beta(3)) == pytest.approx(3 / 16, rel=5e-14, abs=0)
    k = np.arange(3, 20)
    b = ddg.loop_beta(k)
    assert np.allclose(b, (5 / 8 - (3 / 8 + np.cos(2 * np.pi / k) / 4) ** 2) / k, rtol=5e-14, atol=0)
    with pytest.raises(ValueError, match="valence"):
        ddg.loop_beta(2)


def test_subdivision_matrix_rows_are_affine_combinations():
    for V, F in (ddg.icosahedron(), ddg.grid(3, 3), ddg.genus_surface(2, 0)):
        S, F1 = ddg.loop_subdivision_matrix(F)
        t = ddg.Topology(F)
        assert S.shape == (t.n_vertices + t.n_edges, t.n_vertices)
        assert np.allclose(np.asarray(S.sum(axis=1)).ravel(), 1, rtol=5e-14, atol=0)
        assert (S.data > 0).all()  # Loop's weights are positive for every valence >= 3
        assert len(F1) == 4 * len(F)
        ddg.validate_mesh(S @ V, F1)


def test_rules_by_hand_on_a_regular_patch():
    V, F = ddg.torus(1, 0.4, 12, 6)  # every vertex has valence 6
    t = ddg.Topology(F)
    V1, _ = ddg.loop_subdivide(V, F)
    v = 7
    ring = t.one_ring(v)
    assert len(ring) == 6
    assert np.allclose(V1[v], (1 - 6 / 16) * V[v] + V[ring].sum(axis=0) / 16, rtol=5e-14, atol=0)
    e = 5
    i, j, k, l = t.edge_flaps[e]
    assert np.allclose(V1[t.n_vertices + e], 3 / 8 * (V[i] + V[j]) + 1 / 8 * (V[k] + V[l]),
                       rtol=5e-14, atol=0)


def test_boundary_rules():
    V, F = ddg.grid(4, 4, "jittered", seed=1)
    t = ddg.Topology(F)
    V1, F1 = ddg.loop_subdivide(V, F)
    assert np.allclose(V1[:, 2], 0, rtol=0, atol=1e-15)  # planar stays planar
    t1 = ddg.Topology(F1)
    assert t1.n_boundary_components == 1 and t1.euler_characteristic == 1
    be = np.flatnonzero(t.is_boundary_edge)
    a, b = t.edges[be[0]]
    assert np.allclose(V1[t.n_vertices + be[0]], (V[a] + V[b]) / 2, rtol=0, atol=5e-15)
    # corners of the square stay put: 3/4 x + 1/8 (two neighbours on the straight sides)
    corner = np.flatnonzero(np.all(np.isclose(V[:, :2], 0), axis=1))[0]
    assert np.allclose(V1[corner], V[corner] + (V[t.one_ring(corner)[[0, -1]]].sum(0) - 2 * V[corner]) / 8,
                       rtol=0, atol=1e-15)


def test_affine_functions_are_reproduced():
    V, F = ddg.grid(4, 4, "delaunay", seed=2)
    V = V.copy()
    V[:, 2] = 0.3 * V[:, 0] - 0.7 * V[:, 1] + 0.2  # a tilted plane
    V2, _ = ddg.loop_subdivide(V, F, iterations=2)
    assert np.allclose(V2[:, 2], 0.3 * V2[:, 0] - 0.7 * V2[:, 1] + 0.2, rtol=5e-12, atol=0)


def test_counts_and_topology_are_kept():
    V, F = ddg.genus_surface(2, 0)
    V2, F2 = ddg.loop_subdivide(V, F, iterations=2)
    t = ddg.Topology(F2)
    assert len(F2) == 16 * len(F) and t.genus == 2
    assert np.array_equal(ddg.loop_subdivide(V, F, iterations=0)[0], V)


def test_limit_positions_are_fixed_by_subdivision_and_converge_at_rate_one_quarter():
    V, F = ddg.icosahedron()
    dist = []
    for _ in range(5):
        L = ddg.loop_limit_positions(V, F)
        dist.append(np.abs(V - L).max())
        V1, F1 = ddg.loop_subdivide(V, F)
        # the old vertices' limit points do not move under further subdivision
        assert np.allclose(ddg.loop_limit_positions(V1, F1)[:len(V)], L, atol=1e-15, rtol=5e-14)
        V, F = V1, F1
    ratios = np.array(dist[1:]) / dist[:-1]
    assert np.allclose(ratios[1:], 0.25, atol=0, rtol=5e-12), ratios


def test_boundary_limit_positions_are_fixed_too():
    V, F = ddg.grid(3, 3, "jittered", seed=5)
    V = V + np.c_[np.zeros((len(V), 2)), np.sin(3 * V[:, 0])]
    L = ddg.loop_limit_positions(V, F)
    V1, F1 = ddg.loop_subdivide(V, F)
    assert np.allclose(ddg.loop_limit_positions(V1, F1)[:len(V)], L, atol=1e-15, rtol=5e-14)


def test_bad_input():
    V, F = ddg.icosahedron()
    with pytest.raises(ValueError, match="iterations"):
        ddg.loop_subdivide(V, F, iterations=-1)
    with pytest.raises(ddg.MeshError, match="non-manifold"):
        ddg.loop_subdivide(np.zeros((5, 3)), [[0, 1, 2], [1, 0, 3], [0, 1, 4]])
