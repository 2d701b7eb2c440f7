"""ddg.surfaces.surface_fields and integrate: numeric fields agree with the symbolic ones of ddg.surfaces, integrals
match closed forms (areas, Gauss–Bonnet), relative shape operators of isometries."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from ddg import surfaces
from ddg.surfaces import integrate, relative_shape_operator, surface_fields

RNG = np.random.default_rng(0)


def _params(s, k=20):
    (u0, u1), (v0, v1) = s.domain
    du, dv = 0.05 * (u1 - u0), 0.05 * (v1 - v0)
    return RNG.uniform(u0 + du, u1 - du, k), RNG.uniform(v0 + dv, v1 - dv, k)


@pytest.mark.parametrize("make", [
    lambda: surfaces.parametric_sphere(1.5, simplify=False),
    lambda: surfaces.parametric_torus(1.0, 0.4, simplify=False),
    lambda: surfaces.parametric_cylinder(0.7, simplify=False),
    lambda: surfaces.parametric_saddle(0.8, simplify=False),
    lambda: surfaces.parametric_catenoid(simplify=False),
    lambda: surfaces.parametric_helicoid(simplify=False),
], ids=["sphere", "torus", "cylinder", "saddle", "catenoid", "helicoid"])
def test_fields_match_parametric_surface_evaluate(make):
    s = make()
    u, v = _params(s)
    got, want = surface_fields(s, u, v), s.evaluate(u, v)
    for key in ("x", "n", "g", "h", "S", "K", "H", "dA"):
        assert np.allclose(got[key], want[key], rtol=0, atol=5e-13), key
    # k1 <= k2 are the eigenvalues of S. surface_fields takes them from the entries of S and
    # keeps every digit at the sphere's umbilics; the symbolic H -+ sqrt(H^2 - K) of
    # evaluate() loses half of them there (about 1e-8), so the reference here is an
    # eigenvalue solver applied to the exact S.
    eig = np.sort(np.linalg.eigvals(want["S"]).real, axis=-1)
    for key, k in (("k1", eig[..., 0]), ("k2", eig[..., 1])):
        assert np.allclose(got[key], k, rtol=0, atol=5e-13), key
    # identities: n is a unit normal, S is self-adjoint w.r.t. g (g S = h symmetric), k1 <= k2
    assert np.allclose(np.linalg.norm(got["n"], axis=-1), 1, rtol=5e-14, atol=0)
    assert np.allclose(np.einsum("ski,sk->si", got["Dx"], got["n"]), 0, atol=2e-14, rtol=0)
    gS = got["g"] @ got["S"]
    assert np.allclose(gS, np.swapaxes(gS, -1, -2), atol=5e-14, rtol=0)
    assert (got["k1"] <= got["k2"]).all()
    assert np.allclose(got["k1"] * got["k2"], got["K"], atol=1e-13, rtol=0)


def test_ellipsoid_known_gaussian_curvature():
    a, b, c = 1.0, 0.8, 0.6
    s = surfaces.parametric_ellipsoid(a, b, c)
    u, v = _params(s)
    f = surface_fields(s, u, v)
    x, y, z = f["x"].T
    K = 1 / (a * b * c * (x**2 / a**4 + y**2 / b**4 + z**2 / c**4)) ** 2
    assert np.allclose(f["K"], K, rtol=1e-13, atol=0)


def test_broadcasting_and_scalar_input():
    s = surfaces.parametric_sphere(simplify=False)
    f = surface_fields(s, 0.3, 1.0)
    assert f["x"].shape == (3,) and f["S"].shape == (2, 2) and f["K"].shape == ()
    f = surface_fields(s, np.zeros((4, 1)), np.linspace(0.5, 1.5, 3))
    assert f["Dx"].shape == (4, 3, 3, 2) and f["D2x"].shape == (4, 3, 3, 2, 2)


def test_singular_points_raise_or_give_nan():
    s = surfaces.parametric_sphere(simplify=False)
    with pytest.raises(ValueError, match="not regular"):
        surface_fields(s, [0.1, 0.2], [1.0, 0.0])          # the south pole v = 0
    f = surface_fields(s, [0.1, 0.2], [1.0, 0.0], allow_singular=True)
    assert np.isfinite(f["K"][0]) and np.isnan(f["K"][1]) and f["dA"][1] == 0
    with pytest.raises(ValueError, match="NaN"):
        surface_fields(s, np.nan, 1.0)
    with pytest.raises(TypeError, match="ParametricSurface"):
        surface_fields("sphere", 0, 1)


@pytest.mark.parametrize("scale", [1e-4, 1.0, 1e4])
def test_areas_and_gauss_bonnet(scale):
    sph = surfaces.parametric_sphere(scale, simplify=False)
    tor = surfaces.parametric_torus(scale, 0.4 * scale, simplify=False)
    assert np.isclose(integrate(sph), 4 * np.pi * scale**2, rtol=1e-12)
    assert np.isclose(integrate(tor), 4 * np.pi**2 * 0.4 * scale**2, rtol=1e-12)
    assert np.isclose(integrate(sph, "K"), 4 * np.pi, rtol=1e-12, atol=0)      # scale invariant
    assert abs(integrate(tor, "K")) < 1e-12
    assert np.isclose(integrate(surfaces.parametric_ellipsoid(scale, 0.8 * scale, 0.6 * scale), "K"),
                      4 * np.pi, rtol=1e-12, atol=0)


def test_integrate_callable_subdomain_and_errors():
    s = surfaces.parametric_sphere(simplify=False)
    # spherical cap v <= alpha around the south pole: area 2 pi (1 - cos alpha)
    alpha = 0.7
    cap = integrate(s, n=(64, 32), domain=((0, 2 * np.pi), (0, alpha)))
    assert np.isclose(cap, 2 * np.pi * (1 - np.cos(alpha)), rtol=1e-13, atol=0)
    # int z^2 dA = 4 pi / 3 on the unit sphere
    assert np.isclose(integrate(s, lambda f, u, v: f["x"][..., 2] ** 2), 4 * np.pi / 3, rtol=2e-12, atol=0)
    with pytest.raises(ValueError, match="positive"):
        integrate(s, n=0)
    with pytest.raises(ValueError, match="empty"):
        integrate(s, domain=((0, 1), (1, 1)))
    with pytest.raises(ValueError, match="scalar field"):
        integrate(s, "n")


def test_relative_shape_operator_plane_to_cylinder_and_associate_family():
    u, v = sp.symbols("u v", real=True)
    r = sp.Rational(1, 2)
    bent = surfaces.ParametricSurface((r * sp.cos(u / r), r * sp.sin(u / r), v), u, v,
                                      simplify=False)
    out = relative_shape_operator(surfaces.parametric_plane(simplify=False), bent,
                                  RNG.uniform(0, 3, 10), RNG.uniform(0, 1, 10))
    assert np.allclose(out["isometry_defect"], 0, atol=1e-15)
    assert np.allclose(out["S_star"], np.diag([2.0, 0.0]), rtol=0, atol=5e-14)
    assert np.allclose(out["S_rel"], -np.diag([2.0, 0.0]), rtol=0, atol=5e-14)
    # catenoid -> member t of the associate family: isometric, |S_rel| = 2|sin(t/2)| |S|
    cat = surfaces.parametric_catenoid(simplify=False)
    uu, vv = RNG.uniform(0, 6, 10), RNG.uniform(-1, 1, 10)
    for t in (0.0, 0.4, np.pi / 2):
        out = relative_shape_operator(cat, surfaces.parametric_catenoid_helicoid(t, simplify=False), uu, vv)
        assert np.allclose(out["isometry_defect"], 0, atol=1e-14)
        f = surface_fields(cat, uu, vv)
        # norm in a g-orthonormal frame: |A|^2 = tr(A A) for g-self-adjoint A
        nrm = lambda A: np.sqrt(np.einsum("sij,sji->s", A, A))  # noqa: E731
        assert np.allclose(nrm(out["S_rel"]), 2 * abs(np.sin(t / 2)) * nrm(f["S"]), rtol=0, atol=5e-14)
    with pytest.raises(ValueError, match="same parameter symbols"):
        a, b = sp.symbols("a b", real=True)
        other = surfaces.ParametricSurface((a, b, 0 * a), a, b, simplify=False)
        relative_shape_operator(cat, other, 0.0, 0.0)
