"""Discrete curvatures: Gauss-Bonnet exactly, libigl agreement, curves, conventions."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from conftest import closed_meshes, open_meshes, shared_mesh_path


@pytest.mark.parametrize("name, V, F, genus", closed_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_gauss_bonnet_closed(name, V, F, genus):
    assert ddg.angle_defect(V, F).sum() == pytest.approx(2 * np.pi * (2 - 2 * genus), abs=1e-11)


@pytest.mark.parametrize("name, V, F, b, genus", open_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_gauss_bonnet_with_boundary(name, V, F, b, genus):
    t = ddg.Topology(F)
    total = ddg.angle_defect(V, F)[~t.is_boundary_vertex].sum() + ddg.boundary_geodesic_curvature(V, F).sum()
    assert total == pytest.approx(2 * np.pi * t.euler_characteristic, abs=1e-12)  # 8.0e-15 measured
    assert np.all(ddg.boundary_geodesic_curvature(V, F)[~t.is_boundary_vertex] == 0)


@pytest.mark.parametrize("mesh", ["spot.obj", "fandisk.obj"])
def test_gauss_bonnet_on_real_meshes_and_libigl(mesh):
    import igl

    V, F = ddg.load_mesh(shared_mesh_path(mesh))
    d = ddg.angle_defect(V, F)
    assert d.sum() == pytest.approx(4 * np.pi, abs=1e-10)
    assert np.abs(d - igl.gaussian_curvature(V, F)).max() < 5e-13  # 2.7e-15 measured


def test_invariance_and_scaling():
    V, F = ddg.torus(1, 0.4, 24, 12, diagonal="random", seed=3)
    rng = np.random.default_rng(1)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    K, H = ddg.gaussian_curvature(V, F), ddg.cotan_mean_curvature(V, F)
    for s in (0.5, 3.0):
        W = s * V @ Q.T + [1.0, -2.0, 0.5]
        # |K| <= 4.2, |H| <= 1.6: errors of 7.9e-14 / s^2, 8.1e-14 / s and 3.6e-15 measured
        assert np.allclose(ddg.gaussian_curvature(W, F), K / s**2, rtol=0, atol=1e-11 / s**2)
        assert np.allclose(ddg.cotan_mean_curvature(W, F), H / s, rtol=0, atol=1e-11 / s)
        assert np.allclose(ddg.angle_defect(W, F), ddg.angle_defect(V, F), rtol=0, atol=5e-13)


def test_sphere_conventions():
    V, F = ddg.icosphere(4, radius=2.0)
    # H = 1/r > 0 outward; O(h^2) on icosphere(4): 8.7e-6 relative measured
    assert np.allclose(ddg.cotan_mean_curvature(V, F), 0.5, rtol=2e-5, atol=0)
    Hn = ddg.mean_curvature_normal(V, F)
    # H n = n / r = x / r^2, up to an O(h) tangential part: 1.9e-3 measured
    assert np.allclose(Hn, V / 4, rtol=0, atol=3e-3)
    assert np.allclose(ddg.gaussian_curvature(V, F), 0.25, rtol=2e-3, atol=0)  # 1.4e-3 measured
    # flipping the orientation flips the sign of H, not of K
    Fr = F[:, [0, 2, 1]]
    # 0 measured
    assert np.allclose(ddg.cotan_mean_curvature(V, Fr), -ddg.cotan_mean_curvature(V, F), rtol=0, atol=1e-15)
    assert np.allclose(ddg.gaussian_curvature(V, Fr), ddg.gaussian_curvature(V, F), rtol=0, atol=1e-15)
    # integrated: -1/2 L_w x (8.7e-19 measured; the entries are at most 1.1e-2)
    assert np.allclose(ddg.mean_curvature_normal(V, F, integrated=True),
                       Hn * ddg.vertex_areas(V, F)[:, None], rtol=0, atol=1e-16)


def test_principal_curvatures_need_an_explicit_choice_where_h2_below_k():
    V, F = ddg.icosphere(3)
    with pytest.raises(ddg.MeshError, match="H\\^2 < K at .* pass clip=True"):
        ddg.principal_curvatures(V, F)
    k1, k2 = ddg.principal_curvatures(V, F, clip=True)
    assert np.allclose(k1, k2, rtol=0, atol=1e-15)  # clipped: equal (0 measured)
    assert np.allclose(k1, 1, rtol=1e-4, atol=0)  # O(h^2) on icosphere(3): 3.5e-5 measured
    Vc, Fc = ddg.torus(1.0, 0.4, 64, 32)
    t = ddg.ExactTorus(1.0, 0.4)
    kmin, kmax = ddg.principal_curvatures(Vc, Fc, clip=True)
    emin, emax = t.principal_curvatures(Vc)
    # discretization errors on the 64 x 32 torus: 5.8e-3, 6.7e-3 measured
    assert np.abs(kmax - emax).max() < 2e-2 and np.abs(kmin - emin).max() < 2e-2
    assert (kmin <= kmax).all()


def test_curves():
    th = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    circle = np.c_[3 * np.cos(th), 3 * np.sin(th)]
    assert ddg.curve_turning_angles(circle).sum() == pytest.approx(2 * np.pi, rel=1e-14, abs=0)  # 0 measured
    assert ddg.curve_turning_angles(circle[::-1]).sum() == pytest.approx(-2 * np.pi, rel=1e-14, abs=0)
    # a regular polygon: kappa = turning angle / side = (2 pi / k) / (2 R sin(pi / k))
    assert np.allclose(ddg.curve_curvature(circle), (2 * np.pi / 40) / (2 * 3 * np.sin(np.pi / 40)),
                       rtol=2e-12, atol=0)  # 1.1e-14 measured
    twice = np.c_[np.cos(2 * th), np.sin(2 * th)]  # winds twice: turning number 2
    assert ddg.curve_turning_angles(twice).sum() == pytest.approx(4 * np.pi, rel=1e-14, abs=0)  # 0 measured
    figure8 = np.c_[np.sin(th), np.sin(th) * np.cos(th)]
    assert ddg.curve_turning_angles(figure8).sum() == pytest.approx(0, abs=5e-14)  # 4.4e-16 measured
    helix = np.c_[np.cos(th), np.sin(th), 0.1 * th]
    k = ddg.curve_curvature(helix, closed=False)
    assert len(k) == 38 and np.allclose(k, k[0], rtol=2e-12, atol=0) and (k > 0).all()  # 1.1e-14 measured
    with pytest.raises(ValueError, match="repeated consecutive points"):
        ddg.curve_curvature(np.array([[0.0, 0], [0, 0], [1, 0], [1, 1]]))
    with pytest.raises(ValueError, match="shape"):
        ddg.curve_curvature(np.zeros((5, 4)))


def test_zero_area_vertices_are_errors_not_nan():
    V = np.array([[0.0, 0, 0], [2, 0, 0], [1, 0.1, 0], [1, -0.1, 0]])
    F = np.array([[0, 3, 1], [0, 1, 2]])
    with pytest.raises(ddg.MeshError, match="non-positive voronoi vertex areas"):
        ddg.gaussian_curvature(V, F, mass="voronoi")
    assert np.isfinite(ddg.gaussian_curvature(V, F)).all()


def test_gauss_bonnet_on_the_cow_pinched_at_a_vertex():
    # closed but pinched at vertex 253: V - E + F = 1, and the angle defects know it
    V, F = ddg.load_mesh(shared_mesh_path("cow.obj"))
    chi = len(V) - len({tuple(sorted(e)) for f in F for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}) + len(F)
    assert chi == 1
    # the angle defect is a curvature of manifold vertices only: refused, naming the pinch
    with pytest.raises(ddg.MeshError, match=r"non-manifold vertices \(more than one fan of faces\): 253$"):
        ddg.angle_defect(V, F)
    # the corner angles (per face) are defined; their defects still add up to 2 pi chi
    defects = 2 * np.pi * len(V) - ddg.corner_angles(V, F).sum()
    assert defects == pytest.approx(2 * np.pi * chi, abs=1e-10)


def test_gauss_bonnet_with_boundary_on_the_bunny():
    V, F = ddg.load_mesh(shared_mesh_path("stanford-bunny.obj"))
    used, F = np.unique(F, return_inverse=True)  # drop the 1113 unreferenced vertices
    V, F = V[used], F.reshape(-1, 3)
    t = ddg.Topology(F)
    assert (t.euler_characteristic, t.n_boundary_components) == (-3, 5)
    total = ddg.angle_defect(V, t)[~t.is_boundary_vertex].sum() + ddg.boundary_geodesic_curvature(V, t).sum()
    assert total == pytest.approx(2 * np.pi * t.euler_characteristic, abs=1e-9)


# --------------------------------------------------------------------------------------
# principal curvatures: rounding tolerance and boundary vertices
# --------------------------------------------------------------------------------------

def _flat_meshes():
    R = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]
    for kind in ("regular", "jittered", "delaunay"):
        V, F = ddg.grid(12, 9, kind, seed=1) if kind != "regular" else ddg.grid(12, 9)
        for scale in (1.0, 1e-6, 1e6):
            yield V * scale, F
        yield V @ R.T + [0.3, 5.0, 1.0], F


def test_principal_curvatures_of_flat_meshes_by_default():
    for V, F in _flat_meshes():
        topo = ddg.Topology(F)
        k1, k2 = ddg.principal_curvatures(V, F)
        assert isinstance(k1, np.ma.MaskedArray) and isinstance(k2, np.ma.MaskedArray)
        assert np.array_equal(k1.mask, topo.is_boundary_vertex)
        assert np.array_equal(k2.mask, topo.is_boundary_vertex)
        scale = 1 / np.sqrt(ddg.vertex_areas(V, F)[~topo.is_boundary_vertex])  # 1/length
        inner_k1, inner_k2 = k1.compressed(), k2.compressed()
        assert (np.abs(inner_k1) < 1e-12 * scale).all() and (np.abs(inner_k2) < 1e-12 * scale).all()
        assert np.isnan(k1.data[topo.is_boundary_vertex]).all()  # hidden, and not a number


def test_strict_check_sees_the_rounding():
    V, F = ddg.grid(12, 9)
    H = ddg.cotan_mean_curvature(V, F)
    K = ddg.gaussian_curvature(V, F)
    inner = ~ddg.Topology(F).is_boundary_vertex
    assert ((H * H - K)[inner] < 0).any()  # rounding makes H^2 - K negative somewhere
    with pytest.raises(ddg.MeshError, match=r"H\^2 < K at"):
        ddg.principal_curvatures(V, F, strict=True)
    with pytest.raises(ddg.MeshError, match=r"H\^2 < K at"):
        ddg.principal_curvatures(V, F, rtol=0)
    k1, k2 = ddg.principal_curvatures(V, F, strict=True, clip=True)
    assert np.abs(k1).max() < 1e-5  # sqrt of rounding: why the default tolerance exists


def test_principal_curvatures_at_boundary_vertices():
    V, F = ddg.grid(4, 4)
    k1, k2 = ddg.principal_curvatures(V, F)  # the example that raised before
    topo = ddg.Topology(F)
    assert k1.mask.sum() == topo.is_boundary_vertex.sum() == 16
    assert np.all(k1.compressed() == 0) and np.all(k2.compressed() == 0)
    with pytest.raises(ddg.MeshError, match="no principal curvatures at the 16 boundary vertices 0, 1, 2"):
        ddg.principal_curvatures(V, F, boundary="raise")
    Vt, Ft = ddg.torus(1.0, 0.4, 32, 16)  # closed: nothing masked, boundary="raise" is fine
    k1, k2 = ddg.principal_curvatures(Vt, Ft, boundary="raise")
    assert not k1.mask.any()
    e1, e2 = ddg.ExactTorus(1.0, 0.4).principal_curvatures(Vt)
    # discretization errors on the 32 x 16 torus: 2.6e-2, 2.3e-2 measured
    assert np.abs(k1 - e1).max() < 5e-2 and np.abs(k2 - e2).max() < 5e-2
    # a curved open patch: the interior vertices are computed, the boundary ones masked
    Vc, Fc = ddg.grid(8, 8)
    Vc = np.column_stack([Vc[:, 0], Vc[:, 1], 0.2 * (Vc[:, 0] ** 2 - Vc[:, 1] ** 2)])
    k1, k2 = ddg.principal_curvatures(Vc, Fc)
    assert (k1.compressed() < 0).all() and (k2.compressed() > 0).all()  # a saddle


@pytest.mark.parametrize("kwargs, text", [
    ({"boundary": "zero"}, "boundary must be one of"),
    ({"rtol": -1.0}, "rtol must be a finite number >= 0"),
    ({"rtol": np.nan}, "rtol must be a finite number >= 0"),
])
def test_principal_curvature_arguments_are_checked(kwargs, text):
    with pytest.raises(ValueError, match=text):
        ddg.principal_curvatures(*ddg.icosphere(1), **kwargs)
