"""ddg.convergence: quadrature, the weak mean-curvature error, edge lengths in balls; ddg.flip_edges."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from ddg.convergence import edge_ball_lengths, triangle_quadrature, weak_mean_curvature_error
from ddg.mesh import flip_edges


@pytest.mark.parametrize("degree", [1, 2, 4])
def test_quadrature_is_exact_for_its_degree(degree):
    lam, w = triangle_quadrature(degree)
    assert np.isclose(w.sum(), 1, rtol=5e-14, atol=0) and np.allclose(lam.sum(axis=1), 1, rtol=5e-14, atol=0)
    # ∫_T x^a y^b over the reference triangle (0,0),(1,0),(0,1) = a! b! / (a + b + 2)!, area 1/2
    from math import factorial
    for a in range(degree + 1):
        for b in range(degree + 1 - a):
            x, y = lam[:, 1], lam[:, 2]
            exact = factorial(a) * factorial(b) / factorial(a + b + 2)
            assert np.isclose(0.5 * w @ (x**a * y**b), exact, rtol=1e-13, atol=0)


def test_quadrature_rejects_unknown_degree():
    with pytest.raises(ValueError, match="degree"):
        triangle_quadrature(3)


def test_weak_functional_of_the_sphere_and_its_convergence():
    errs = []
    for s in (1, 2, 3):
        V, F = ddg.icosphere(s)
        e = weak_mean_curvature_error(V, F, ddg.ExactSphere())
        # <H|phi_i> sums to ∫_S 2 n da = 0; <H_h|phi_i> = -(L_w x)_i
        assert np.abs(e["H"].sum(axis=0)).max() < 1e-13
        assert np.allclose(e["Hh"], 2 * ddg.mean_curvature_normal(V, F, integrated=True), rtol=0, atol=2e-14)
        # ∫_S <H n, x> = 2 |S| = 8π (Minkowski), with x = Σ x_i φ_i∘Φ up to O(h²)
        errs.append(e["norm"])
    assert errs[0] > errs[1] > errs[2]
    assert np.log2(errs[1] / errs[2]) > 1.7


def test_weak_functional_integrates_the_exact_curvature():
    # Σ_i <H|phi_i>·x_i = ∫_S 2 <n, Φ> da = ∫_S 2 (1 + phi) da = 8π + O(h²)
    errs = []
    for s in (3, 4):
        V, F = ddg.icosphere(s)
        e = weak_mean_curvature_error(V, F, ddg.ExactSphere())
        errs.append(abs(np.einsum("vi,vi->", e["H"], V) - 8 * np.pi))
    assert errs[1] < 1e-3 * 8 * np.pi and 3.5 < errs[0] / errs[1] < 4.5


def test_weak_functional_on_the_open_cylinder_uses_interior_vertices():
    V, F = ddg.criss_cross_cylinder(8)
    e = weak_mean_curvature_error(V, F, ddg.ExactCylinder())
    boundary = ddg.Topology(F).is_boundary_vertex
    assert (e["f"][boundary] == 0).all() and not e["free"][boundary].any()
    e2 = weak_mean_curvature_error(V, F, ddg.ExactCylinder(), dirichlet=np.zeros(len(V), bool) | boundary)
    assert np.isclose(e["norm"], e2["norm"], rtol=5e-14, atol=0)
    with pytest.raises(ValueError, match="shape"):
        weak_mean_curvature_error(V, F, ddg.ExactCylinder(), dirichlet=np.zeros(3, bool))


def test_weak_functional_rejects_a_mesh_that_is_not_a_normal_graph():
    V, F = ddg.icosphere(2)
    with pytest.raises(ValueError, match="normal graph"):
        weak_mean_curvature_error(V, F[:, ::-1], ddg.ExactSphere())


def test_flip_edges_keeps_points_and_orientation():
    V, F = ddg.icosphere(2)
    topo = ddg.Topology(F)
    F2 = flip_edges(F, topo.edges[::7], strict=False)
    assert F2.shape == F.shape
    t2 = ddg.Topology(F2)
    assert t2.euler_characteristic == 2 and len(t2.edges) == len(topo.edges)
    # consistent orientation: the enclosed volume keeps its sign
    from ddg import enclosed_volume
    assert enclosed_volume(V, F2) > 0
    assert not np.array_equal(np.sort(np.sort(F2, 1), 0), np.sort(np.sort(F, 1), 0))


def test_flip_edges_errors():
    F = np.array([[0, 1, 2], [1, 0, 3]])
    with pytest.raises(ValueError, match="boundary"):
        flip_edges(F, [[1, 2]])
    with pytest.raises(ValueError, match="not an edge"):
        flip_edges(F, [[2, 3]])
    V, Fi = ddg.icosphere(1)
    e = ddg.Topology(Fi).edges
    with pytest.raises(ValueError, match="shares a triangle"):
        flip_edges(Fi, [e[0], e[0]])


def test_edge_ball_lengths():
    V = np.array([[-2.0, 0, 0], [2, 0, 0], [0, 0.6, 0], [0, 0.6, 1], [5, 5, 5], [6, 5, 5],
                  [0.1, 0, 0], [0.2, 0, 0]])
    got = edge_ball_lengths(V, [[0, 1], [2, 3], [4, 5], [6, 7]], [0, 0, 0], 1.0)
    assert np.allclose(got, [2.0, 0.8, 0.0, 0.1], rtol=0, atol=5e-14)
    with pytest.raises(ValueError, match="radius"):
        edge_ball_lengths(V, [[0, 1]], [0, 0, 0], 0.0)
