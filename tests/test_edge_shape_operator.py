"""The edge shape operator S_E of lecture 004 §3.4 (ddg.edge_shape_operators)."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from conftest import random_rotation


def hinge(h):
    """Edge (0, 1) on the x axis; wings at height h (h < 0: ridge, h > 0: ravine)."""
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, h], [0.5, -1, h]])
    return V, np.array([[0, 1, 2], [1, 0, 3]])


def meshes():
    return {
        "torus": ddg.torus(1, 0.4, 24, 12, diagonal="random", seed=0),
        "genus-2": ddg.genus_surface(2, 1),
        "open cylinder": ddg.cylinder(16, 4, diagonal="random", seed=1),
        "height field": (lambda V, F: (V + np.column_stack([0 * V[:, :2], 0.3 * np.sin(3 * V[:, 0])]), F))(
            *ddg.grid(8, 8, kind="delaunay", seed=0)),
    }


@pytest.mark.parametrize("name", list(meshes()))
def test_symmetric_rank_one_trace_and_kernel(name):
    V, F = meshes()[name]
    topo = ddg.Topology(F)
    S = ddg.edge_shape_operators(V, F)
    assert S.shape == (topo.n_edges, 3, 3)
    np.testing.assert_allclose(S, np.swapaxes(S, 1, 2), atol=1e-15)
    phi = ddg.dihedral_angles(V, F, signed=True)
    np.testing.assert_allclose(np.trace(S, axis1=1, axis2=2), 2 * np.sin(phi / 2), atol=1e-14)
    ev = np.linalg.eigvalsh(S)                          # ascending
    # rank one: two zero eigenvalues, the third is tr S_E
    nonzero = np.where(np.abs(ev[:, 0]) > np.abs(ev[:, 2]), ev[:, 0], ev[:, 2])
    np.testing.assert_allclose(np.sort(np.abs(ev), axis=1)[:, :2], 0, atol=1e-14)
    np.testing.assert_allclose(nonzero, 2 * np.sin(phi / 2), atol=1e-14)
    E = V[topo.edges[:, 1]] - V[topo.edges[:, 0]]
    N_E = ddg.edge_normals(V, F)
    np.testing.assert_allclose(np.einsum("eij,ej->ei", S, E), 0, atol=1e-14)
    np.testing.assert_allclose(np.einsum("eij,ej->ei", S, N_E), 0, atol=1e-14)
    assert np.all(S[topo.is_boundary_edge] == 0)


def test_lecture_printed_factor_one_third_breaks_the_trace():
    # lecture 004 prints S_E = 1/3 H_E (N_E x E)(N_E x E)^T; its trace is |E|^2 H_E / 3
    V, F = ddg.torus(1, 0.4, 24, 12)
    topo = ddg.Topology(F)
    E = V[topo.edges[:, 1]] - V[topo.edges[:, 0]]
    w = np.cross(ddg.edge_normals(V, F), E)
    H_E = np.trace(ddg.edge_shape_operators(V, F), axis1=1, axis2=2)
    printed = H_E[:, None, None] / 3 * w[:, :, None] * w[:, None, :]
    l2 = np.einsum("ei,ei->e", E, E)
    np.testing.assert_allclose(np.trace(printed, axis1=1, axis2=2), l2 * H_E / 3, atol=1e-15)
    bent = np.abs(H_E) > 1e-3
    assert np.abs(np.trace(printed, axis1=1, axis2=2) - H_E)[bent].min() > 0.5 * np.abs(H_E[bent]).min()
    # with 1/|E|^2 instead of 1/3 the trace is H_E
    fixed = H_E[:, None, None] / l2[:, None, None] * w[:, :, None] * w[:, None, :]
    np.testing.assert_allclose(fixed, ddg.edge_shape_operators(V, F), atol=1e-15)


def test_sign_convention_and_direction_on_a_hinge():
    for h in (-0.5, 0.5):                                 # ridge, ravine
        V, F = hinge(h)
        topo = ddg.Topology(F)
        e = topo.interior_edges[0]
        S = ddg.edge_shape_operators(V, F)[e]
        phi = -np.sign(h) * 2 * np.arctan(abs(h))         # signed dihedral angle of the hinge
        np.testing.assert_allclose(np.trace(S), 2 * np.sin(phi / 2), atol=1e-15)
        assert np.sign(np.trace(S)) == -np.sign(h)        # positive on the ridge
        # the eigenvector of the non-zero eigenvalue runs across the edge (here: along y)
        w, U = np.linalg.eigh(S)
        k = np.argmax(np.abs(w))
        np.testing.assert_allclose(np.abs(U[:, k]), [0, 1, 0], atol=1e-14)
    # the unit cube: 2 sin(pi/4) = sqrt 2 on its 12 edges, 0 on the 6 face diagonals
    from ddg.exercises.normals import cube
    V, F = cube()
    tr = np.trace(ddg.edge_shape_operators(V, F), axis1=1, axis2=2)
    assert np.isclose(np.sort(tr)[-12:], np.sqrt(2)).all() and np.allclose(np.sort(tr)[:6], 0)


def test_taylor_step_minus_two_cos_half_theta():
    # -2 cos(Theta/2) = (Theta - pi) - (Theta - pi)^3 / 24 + O(|Theta - pi|^5): the remainder
    # of the first Taylor term falls with slope 3, and its ratio to phi^3 tends to -1/24
    phis, rem = [], []
    for h in (-0.2, -0.1, -0.05, -0.025):
        V, F = hinge(h)
        topo = ddg.Topology(F)
        e = topo.interior_edges[0]
        Theta = np.pi + ddg.dihedral_angles(V, F, signed=True)[e]
        H_E = np.trace(ddg.edge_shape_operators(V, F)[e])
        np.testing.assert_allclose(H_E, -2 * np.cos(Theta / 2), atol=1e-15)
        phis.append(Theta - np.pi)
        rem.append(H_E - (Theta - np.pi))
    phis, rem = np.array(phis), np.array(rem)
    slopes = np.diff(np.log(np.abs(rem))) / np.diff(np.log(phis))
    np.testing.assert_allclose(slopes, 3, atol=0.05)
    np.testing.assert_allclose(rem[-1] / phis[-1] ** 3, -1 / 24, rtol=1e-3)


def test_first_taylor_term_is_the_edge_curvature_tensor():
    V, F = ddg.torus(1, 0.4, 48, 24)
    S = ddg.edge_shape_operators(V, F)
    C = ddg.edge_curvature_tensors(V, F)                  # phi_E w w^T
    phi = ddg.dihedral_angles(V, F, signed=True)
    diff = np.abs(S - C).max(axis=(1, 2))
    assert (diff <= np.abs(phi) ** 3 / 24 + 1e-15).all() and diff.max() > 0


def test_integrated_along_the_edge_matches_crouzeix_raviart():
    V, F = ddg.genus_surface(2, 1)
    l = ddg.edge_lengths(V, F)
    S = ddg.edge_shape_operators(V, F)
    HN = ddg.crouzeix_raviart_mean_curvature(V, F, integrated=True)   # sin(phi/2) |E| N_E
    N_E = ddg.edge_normals(V, F)
    np.testing.assert_allclose(0.5 * l * np.trace(S, axis1=1, axis2=2),
                               np.einsum("ei,ei->e", HN, N_E), atol=1e-14)


def test_rigid_motion_and_scale_invariance():
    rng = np.random.default_rng(3)
    V, F = ddg.torus(1, 0.4, 16, 8, diagonal="random", seed=2)
    R = random_rotation(rng)
    S = ddg.edge_shape_operators(V, F)
    S_moved = ddg.edge_shape_operators(3.7 * V @ R.T + rng.normal(size=3), F)
    np.testing.assert_allclose(S_moved, R @ S @ R.T, atol=1e-13)   # dimensionless: no scale


def test_cylinder_exact_and_total_mean_curvature_converges_with_order_two():
    # cylinder of radius r, height h, n columns: only the vertical edges bend, by 2 pi / n;
    # sum_E |E| tr(S_E)/2 = n h sin(pi/n) -> pi h = int H da (H = 1/(2r)) with order 2
    r, h = 1.5, 2.0
    err = []
    for n in (8, 16, 32, 64):
        V, F = ddg.cylinder(n, 4, radius=r, height=h)
        S = ddg.edge_shape_operators(V, F)
        tr = np.trace(S, axis1=1, axis2=2)
        l = ddg.edge_lengths(V, F)
        bent = np.abs(tr) > 1e-12
        np.testing.assert_allclose(tr[bent], 2 * np.sin(np.pi / n), rtol=1e-12)
        total = 0.5 * (l * tr).sum()
        np.testing.assert_allclose(total, n * h * np.sin(np.pi / n), rtol=1e-12)
        err.append(abs(total - np.pi * h))
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    np.testing.assert_allclose(orders, 2, atol=0.02)


def test_sphere_total_mean_curvature_converges_with_order_two():
    # int H da over the unit sphere is 4 pi (H = 1)
    err = []
    for s in (1, 2, 3, 4):
        V, F = ddg.icosphere(s)
        tr = np.trace(ddg.edge_shape_operators(V, F), axis1=1, axis2=2)
        err.append(abs(0.5 * (ddg.edge_lengths(V, F) * tr).sum() - 4 * np.pi))
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert (orders[1:] > 1.9).all() and abs(orders[-1] - 2) < 0.05


def test_errors():
    V, F = ddg.icosphere(1)
    Vn = V.copy()
    Vn[2, 0] = np.nan
    with pytest.raises(ddg.MeshError, match="NaN"):
        ddg.edge_shape_operators(Vn, F)
    with pytest.raises(ddg.MeshError):
        ddg.edge_shape_operators(V, F + len(V))        # indices out of range
    Vz = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    with pytest.raises(ddg.MeshError):
        ddg.edge_shape_operators(Vz, np.array([[0, 1, 3], [0, 2, 1]]))   # zero-area face
    Vf = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, 1, 1e-17]])
    with pytest.raises(ddg.MeshError, match="fold"):
        ddg.edge_shape_operators(Vf, np.array([[0, 1, 2], [1, 0, 3]]))


@pytest.mark.parametrize("name", ["torus", "genus-2", "open cylinder", "height field"])
def test_triangle_operator_is_the_average_of_the_edge_operators(name):
    # (dc-triangle-from-edges): S_f = 1/(2 a_f) sum_{E in f} |E| H_E t_E t_E^T, t_E = n_f x E/|E|
    V, F = meshes()[name]
    topo = ddg.Topology(F)
    H_E = np.trace(ddg.edge_shape_operators(V, F), axis1=1, axis2=2)
    l = ddg.edge_lengths(V, F)
    fe = topo.face_edges
    t = np.cross(ddg.face_normals(V, F)[:, None, :], ddg.face_edge_vectors(V, F))
    t /= np.linalg.norm(t, axis=2, keepdims=True)
    S = np.einsum("fk,fki,fkj->fij", l[fe] * H_E[fe], t, t) / (2 * ddg.face_areas(V, F))[:, None, None]
    np.testing.assert_allclose(S, ddg.triangle_shape_operators(V, F, frame="ambient"), atol=1e-12)
