"""Smooth parametric surfaces: symbolic curvature formulas and the exact references."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg
from ddg import surfaces as sf


def test_sphere_symbolic():
    S = sf.parametric_sphere(2)
    assert sp.simplify(S.gaussian_curvature - sp.Rational(1, 4)) == 0
    v = S.v
    # on 0 < v < pi: H = 1/r with the outward normal
    assert sp.simplify(S.mean_curvature.subs(v, sp.pi / 3)) == sp.Rational(1, 2)
    assert sp.simplify(S.area_element - 4 * sp.Abs(sp.sin(v))) == 0
    # spherical harmonic of degree 1: Delta_S z = -2 z / r^2
    z = S.x[2]
    assert sp.simplify((S.laplace_beltrami(z) + 2 * z / 4).subs(v, sp.pi / 5)) == 0


def test_torus_symbolic_and_numeric():
    R, r = sp.Integer(2), sp.Rational(1, 2)
    T = sf.parametric_torus(R, r)
    v = T.v
    assert sp.simplify(T.gaussian_curvature - sp.cos(v) / (r * (R + r * sp.cos(v)))) == 0
    for val in (0, sp.pi / 3, 2):  # around the tube the normal curvature is 1/r
        assert sp.simplify(T.normal_curvature(0, 1).subs(v, val) - 1 / r) == 0
    rng = np.random.default_rng(0)
    uu, vv = rng.uniform(0, 2 * np.pi, (2, 50))
    e = T.evaluate(uu, vv)
    exact = ddg.ExactTorus(2.0, 0.5)
    assert np.allclose(e["n"], exact.normal(e["x"]), rtol=5e-13, atol=0)
    kmin, kmax = exact.principal_curvatures(e["x"])
    assert np.allclose(e["k1"], kmin, rtol=5e-13, atol=0) and np.allclose(e["k2"], kmax, rtol=5e-14, atol=0)
    assert np.allclose(e["K"], exact.gaussian_curvature(e["x"]), rtol=5e-13, atol=0)
    # Delta_S x = -2 H n, component by component
    for d in range(3):
        lap = T.laplace_beltrami_numeric(T.x[d], uu, vv)
        assert np.allclose(lap, -2 * e["H"] * e["n"][:, d], rtol=5e-14, atol=0)


def _midpoint_total_curvature(S, n):
    """The integral of K dA over the parameter domain by the midpoint rule on n x n cells."""
    (u0, u1), (v0, v1) = S.domain
    uu = u0 + (np.arange(n) + 0.5) * (u1 - u0) / n
    vv = v0 + (np.arange(n) + 0.5) * (v1 - v0) / n
    U, W = np.meshgrid(uu, vv, indexing="ij")
    e = S.evaluate(U, W)
    return np.sum(e["K"] * e["dA"]) * (u1 - u0) * (v1 - v0) / n**2


def test_gauss_bonnet_by_quadrature():
    # the torus is periodic in both parameters: the midpoint rule converges faster than any
    # power of h, and the total curvature 2 pi chi = 0 comes out to rounding
    assert abs(_midpoint_total_curvature(sf.parametric_torus(1, 0.4), 100)) < 5e-13
    # the ellipsoid's polar parameter v in [0, pi] is not periodic: second order, 4 pi in the limit
    E = sf.parametric_ellipsoid(1.0, 0.8, 0.6)
    errs = [abs(_midpoint_total_curvature(E, n) - 4 * np.pi) for n in (50, 100)]
    assert errs[1] < 3e-4 and 3.9 < errs[0] / errs[1] < 4.1, errs


def test_ellipsoid_gaussian_curvature_closed_form():
    a, b, c = 1.0, 0.8, 0.6
    E = sf.parametric_ellipsoid(a, b, c)
    rng = np.random.default_rng(1)
    uu, vv = rng.uniform(0, 2 * np.pi, 30), rng.uniform(0.1, np.pi - 0.1, 30)
    e = E.evaluate(uu, vv)
    x, y, z = e["x"].T
    K = 1 / (a * b * c) ** 2 / (x**2 / a**4 + y**2 / b**4 + z**2 / c**4) ** 2
    assert np.allclose(e["K"], K, rtol=1e-13, atol=0)
    assert (e["H"] > 0).all()  # convex, outward normal
    assert np.allclose(e["k1"] * e["k2"], e["K"], rtol=5e-14, atol=0)
    assert np.allclose(e["k1"] + e["k2"], 2 * e["H"], rtol=5e-14, atol=0)


def test_theorema_egregium_catenoid_to_helicoid():
    cat, hel = sf.parametric_catenoid(1), sf.parametric_helicoid(1)
    # the same first fundamental form at the same parameters: an isometry ...
    uu = np.linspace(0.1, 6, 7)
    vv = np.linspace(-0.9, 0.9, 7)
    ec, eh = cat.evaluate(uu, vv), hel.evaluate(uu, vv)
    assert np.allclose(ec["g"], eh["g"], rtol=0, atol=5e-14)  # ... keeps K
    assert np.allclose(ec["K"], eh["K"], rtol=5e-14, atol=0)
    assert np.allclose(ec["H"], 0, rtol=0, atol=1e-15)  # both minimal
    assert np.allclose(eh["H"], 0, rtol=0, atol=1e-15)
    assert not np.allclose(ec["h"], eh["h"])  # but the second fundamental form changes
    mid = sf.parametric_catenoid_helicoid(0.6, simplify=False).evaluate(uu, vv)
    assert np.allclose(mid["g"], ec["g"], rtol=0, atol=5e-14)
    assert np.allclose(mid["K"], ec["K"], rtol=1e-13, atol=0)
    assert np.allclose(mid["H"], 0, rtol=0, atol=2e-14)


def test_plane_to_cylinder_keeps_k_changes_h():
    P, C = sf.parametric_plane(), sf.parametric_cylinder(1.0)
    e, f = P.evaluate(0.3, 0.2), C.evaluate(0.3, 0.2)
    assert np.allclose(e["g"], f["g"], rtol=0, atol=5e-14) and e["K"] == 0 and f["K"] == 0
    assert e["H"] == 0 and f["H"] == pytest.approx(0.5, rel=5e-14, abs=0)


def test_saddle_at_the_origin():
    S = sf.parametric_saddle(1.5)
    e = S.evaluate(0.0, 0.0)
    assert (e["k1"], e["k2"], e["K"], e["H"]) == pytest.approx((-1.5, 1.5, -2.25, 0.0), abs=5e-14)


def test_meshes_of_parametric_surfaces_follow_the_normal():
    for S in (sf.parametric_torus(1, 0.4), sf.parametric_catenoid(1), sf.parametric_saddle(1.0), sf.parametric_cylinder(1.0, 2.0)):
        V, F, UV = S.mesh(24, 12)
        ddg.validate_mesh(V, F)
        N = ddg.vertex_normals(V, F, "angle")
        exact = S.evaluate(UV[:, 0], UV[:, 1])["n"]
        assert np.einsum("vi,vi->v", N, exact).min() > 0.9, S.name
    V, F, _ = sf.parametric_torus(1, 0.4).mesh(24, 12)
    assert ddg.Topology(F).genus == 1
