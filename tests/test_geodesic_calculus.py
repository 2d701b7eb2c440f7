"""Geodesic calculus on the sphere and the torus (ddg.geodesic_calculus): the continuous
references against closed forms, the consistency of the local distances (Thm 5.11), Taylor
tests of every derivative, discrete geodesics, LOG, EXP and Schild's ladder with their
measured orders, the holonomy of a geodesic triangle, the plane with a hole."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import ddg.geodesic_calculus as gc
from ddg.surfaces import parametric_sphere, parametric_torus

KINDS = gc.LOCAL_DISTANCES


def slope(h, e):
    """Order of e ~ h^p from a least-squares fit in log-log."""
    return np.polyfit(np.log(h), np.log(e), 1)[0]


@pytest.fixture(scope="module")
def sphere():
    return gc.geodesic_chart("sphere")


@pytest.fixture(scope="module")
def torus():
    return gc.geodesic_chart("torus", R=1.0, r=0.4)


def _unit(x):
    x = np.asarray(x, float)
    return x / np.linalg.norm(x)


# --------------------------------------------------------------------------------------
# Christoffel symbols
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("make", [parametric_sphere, parametric_torus])
def test_christoffel_formula_agrees_with_the_tangential_projection(make):
    S = make()
    G = gc.christoffel_symbols(S)
    H = gc.christoffel_from_embedding(S)
    for k in range(2):
        for i in range(2):
            for j in range(2):
                assert sp.simplify(G[k, i, j] - H[k, i, j]) == 0
                assert sp.simplify(G[k, i, j] - G[k, j, i]) == 0


def test_christoffel_symbols_of_the_sphere_chart_by_hand():
    S = parametric_sphere()
    u, v = S.u, S.v
    G = gc.christoffel_symbols(S)
    assert sp.simplify(G[0, 0, 1] - sp.cos(v) / sp.sin(v)) == 0          # Γ^u_{uv} = cot v
    assert sp.simplify(G[1, 0, 0] + sp.sin(v) * sp.cos(v)) == 0          # Γ^v_{uu} = −sin v cos v
    assert G[0, 0, 0] == 0 and G[1, 1, 1] == 0 and G[1, 0, 1] == 0 and G[0, 1, 1] == 0
    assert u not in sp.Array(G).free_symbols


def test_compiled_fields_match_the_symbols(sphere, torus):
    rng = np.random.default_rng(1)
    xi = np.column_stack([rng.uniform(-3, 3, 20), rng.uniform(0.4, 2.7, 20)])
    J = sphere.jacobian(xi)
    assert np.allclose(sphere.metric(xi), np.swapaxes(J, 1, 2) @ J, atol=1e-14)
    G = sphere.christoffel(xi)
    assert np.allclose(G[:, 0, 0, 1], 1 / np.tan(xi[:, 1]))
    assert np.allclose(G[:, 1, 0, 0], -np.sin(xi[:, 1]) * np.cos(xi[:, 1]))
    R, r = torus.params
    Gt = torus.christoffel(xi)
    assert np.allclose(Gt[:, 0, 0, 1], -r * np.sin(xi[:, 1]) / (R + r * np.cos(xi[:, 1])))
    assert np.allclose(Gt[:, 1, 0, 0], (R + r * np.cos(xi[:, 1])) * np.sin(xi[:, 1]) / r)
    for C in (sphere, torus):
        back = C.coordinates(C.point(xi), near=xi)
        assert np.allclose(back, xi, atol=1e-12)


# --------------------------------------------------------------------------------------
# continuous references
# --------------------------------------------------------------------------------------

def test_geodesic_ode_is_the_great_circle(sphere):
    y0, V = np.array([0.2, 1.3]), np.array([0.9, -0.4])
    t = np.linspace(0, 1, 11)
    Y, Yd = gc.geodesic_ode(sphere, y0, V, t)
    P0, W = sphere.point(y0), sphere.jacobian(y0) @ V
    exact = gc.sphere_exp(np.broadcast_to(P0, (11, 3)), t[:, None] * W)
    assert np.abs(sphere.point(Y) - exact).max() < 1e-11
    speed = np.einsum("ni,nij,nj->n", Yd, sphere.metric(Y), Yd)
    assert np.ptp(speed) < 1e-11                                         # constant speed
    DY = gc.covariant_derivative(sphere.christoffel(Y), Yd,
                                 -np.einsum("nkij,ni,nj->nk", sphere.christoffel(Y), Yd, Yd), Yd)
    assert np.abs(DY).max() < 1e-14


def test_parallel_transport_ode_is_the_rotation(sphere):
    y0, V = np.array([0.2, 1.3]), np.array([0.9, -0.4])
    Y, Yd = gc.geodesic_ode(sphere, y0, V, (0.0, 1.0))
    W0 = np.array([0.3, 0.5])

    def path(s):
        Ys, Yds = gc.geodesic_ode(sphere, y0, V, (0.0, s)) if s > 0 else (y0[None], V[None])
        return Ys[-1], Yds[-1]

    W1 = gc.parallel_transport_ode(sphere, path, W0, (0.0, 1.0), rtol=1e-11, atol=1e-12)[-1]
    P0, P1 = sphere.point(y0), sphere.point(Y[-1])
    exact = gc.sphere_transport(P0, P1, sphere.jacobian(y0) @ W0)
    assert np.abs(sphere.jacobian(Y[-1]) @ W1 - exact).max() < 1e-9
    g0, g1 = sphere.metric(y0), sphere.metric(Y[-1])
    assert abs(W0 @ g0 @ W0 - W1 @ g1 @ W1) < 1e-9


def test_length_and_energy_cauchy_schwarz(sphere):
    y0, V = np.array([0.2, 1.3]), np.array([0.9, -0.4])
    E_exact = V @ sphere.metric(y0) @ V
    # the great circle at constant speed in closed form, and reparametrized by s = t²
    P0, W = sphere.point(y0), sphere.jacobian(y0) @ V
    theta = np.linalg.norm(W)
    n = W / theta

    def circle(s, ds):
        P = np.cos(theta * s)[:, None] * P0 + np.sin(theta * s)[:, None] * n
        dP = theta * ds[:, None] * (-np.sin(theta * s)[:, None] * P0 + np.cos(theta * s)[:, None] * n)
        y = sphere.coordinates(P, near=y0)
        return y, sphere.vector_coordinates(y, dP)

    L1 = gc.curve_length(sphere, lambda t: circle(t, np.ones_like(t)))
    E1 = gc.curve_energy(sphere, lambda t: circle(t, np.ones_like(t)))
    L2 = gc.curve_length(sphere, lambda t: circle(t ** 2, 2 * t))
    E2 = gc.curve_energy(sphere, lambda t: circle(t ** 2, 2 * t))
    assert L1 == pytest.approx(theta, abs=1e-12) and E1 == pytest.approx(theta ** 2, abs=1e-12)
    assert E_exact == pytest.approx(theta ** 2, abs=1e-12)
    assert L2 == pytest.approx(theta, abs=1e-12)                        # L is invariant
    assert E2 == pytest.approx(4 / 3 * theta ** 2, abs=1e-12)           # E is not: ∫(2t)² = 4/3
    assert L2 < np.sqrt(E2) - 0.1
    w = np.array([1.0, 4.0, 9.0])
    assert gc.time_discrete_length(w) == 6.0 and gc.time_discrete_energy(w) == 42.0
    assert gc.time_discrete_length(np.full(4, 0.25)) == pytest.approx(np.sqrt(gc.time_discrete_energy(np.full(4, 0.25))))


# --------------------------------------------------------------------------------------
# local distances: consistency (Thm 5.11), order of w − dist², Taylor tests
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("which", ["sphere", "torus"])
def test_consistency_conditions(kind, which, sphere, torus):
    C = sphere if which == "sphere" else torus
    rng = np.random.default_rng(2)
    y = np.column_stack([rng.uniform(-3, 3, 10), rng.uniform(0.5, 2.6, 10)])
    w, g, H = C.w_derivatives(kind, y, y)
    assert np.abs(w).max() == 0
    assert np.abs(g).max() < 1e-14                                      # w_,1 = w_,2 = 0
    assert np.allclose(H[:, 2:, 2:], 2 * C.metric(y), atol=1e-13)       # w_,22 = 2g
    assert np.allclose(H[:, :2, :2], 2 * C.metric(y), atol=1e-13)


@pytest.mark.parametrize("kind, order", [("chord", 4), ("metric", 3), ("midpoint", 4)])
def test_w_approximates_dist_squared(kind, order, sphere):
    y0, d = np.array([0.3, 1.2]), _unit([0.6, -0.8])
    h = 0.2 * 0.5 ** np.arange(6)
    err = []
    for s in h:
        z = y0 + s * d
        theta = gc.sphere_distance(sphere.point(y0), sphere.point(z))
        err.append(abs(sphere.w(kind, y0, z) - theta ** 2))
    assert slope(h, err) == pytest.approx(order, abs=0.15)


def _taylor(f, df, x, dx, h):
    return [abs(f(x + s * dx) - f(x) - s * df(x, dx)) for s in h]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("which", ["sphere", "torus"])
def test_taylor_w(kind, which, sphere, torus):
    C = sphere if which == "sphere" else torus
    rng = np.random.default_rng(3)
    x = np.array([0.3, 1.1, 0.7, 1.4])
    dx = rng.normal(size=4)
    h = 1e-2 * 0.5 ** np.arange(5)

    def f(x):
        return C.w(kind, x[:2], x[2:])

    def grad(x):
        return C.w_derivatives(kind, x[:2], x[2:])[1]

    def hess(x):
        return C.w_derivatives(kind, x[:2], x[2:])[2]

    r1 = _taylor(f, lambda x, d: grad(x) @ d, x, dx, h)
    r2 = [abs(f(x + s * dx) - f(x) - s * grad(x) @ dx - s * s / 2 * dx @ hess(x) @ dx) for s in h]
    assert slope(h, r1) == pytest.approx(2, abs=0.1)
    assert slope(h, r2) == pytest.approx(3, abs=0.15)
    assert np.allclose(hess(x), hess(x).T)


@pytest.mark.parametrize("kind", KINDS)
def test_taylor_path_energy(kind, torus):
    rng = np.random.default_rng(4)
    K = 5
    Y = np.array([0.1, 0.5]) + np.linspace(0, 1, K + 1)[:, None] * np.array([1.2, 1.5])
    Y[1:-1] += 0.05 * rng.normal(size=(K - 1, 2))
    dz = rng.normal(size=2 * (K - 1))
    _, G, H = gc.chart_path_energy(torus, Y, kind, derivatives=True)

    def f(z):
        Z = Y.copy()
        Z[1:-1] = z.reshape(K - 1, 2)
        return gc.chart_path_energy(torus, Z, kind)

    z = Y[1:-1].ravel()
    h = 1e-2 * 0.5 ** np.arange(5)
    r1 = [abs(f(z + s * dz) - f(z) - s * G @ dz) for s in h]
    r2 = [abs(f(z + s * dz) - f(z) - s * G @ dz - s * s / 2 * dz @ H @ dz) for s in h]
    assert slope(h, r1) == pytest.approx(2, abs=0.1)
    assert slope(h, r2) == pytest.approx(3, abs=0.15)


# --------------------------------------------------------------------------------------
# discrete geodesics
# --------------------------------------------------------------------------------------

P = np.array([1.0, 0.0, 0.0])
Q = np.array([0.0, 0.6, 0.8])


@pytest.mark.parametrize("K", [1, 2, 3, 7, 16, 50])
def test_discrete_sphere_geodesic_closed_form(K):
    theta = gc.sphere_distance(P, Q)
    Y = gc.discrete_sphere_geodesic(P, Q, K)
    w = np.sum(np.diff(Y, axis=0) ** 2, axis=1)
    assert abs(gc.time_discrete_length(w) - 2 * K * np.sin(theta / (2 * K))) < 1e-10
    assert abs(gc.time_discrete_energy(w) - 4 * K ** 2 * np.sin(theta / (2 * K)) ** 2) < 1e-10
    t = np.linspace(0, 1, K + 1)[:, None]
    slerp = gc.sphere_exp(np.broadcast_to(P, (K + 1, 3)), t * gc.sphere_log(P, Q))
    assert np.abs(Y - slerp).max() < 1e-12
    assert np.abs(np.linalg.norm(Y, axis=1) - 1).max() < 1e-14


def test_discrete_sphere_length_and_energy_converge_with_order_two():
    theta = gc.sphere_distance(P, Q)
    Ks = np.array([4, 8, 16, 32])
    eL, eE = [], []
    for K in Ks:
        w = np.sum(np.diff(gc.discrete_sphere_geodesic(P, Q, K), axis=0) ** 2, axis=1)
        eL.append(theta - gc.time_discrete_length(w))
        eE.append(theta ** 2 - gc.time_discrete_energy(w))
    assert np.all(np.array(eL) > 0)
    assert slope(Ks, eL) == pytest.approx(-2, abs=0.02)
    assert slope(Ks, eE) == pytest.approx(-2, abs=0.02)
    assert eL[-1] * Ks[-1] ** 2 == pytest.approx(theta ** 3 / 24, rel=1e-3)


def test_chord_geodesic_in_the_sphere_chart_samples_the_great_circle(sphere):
    y0, y1 = np.array([0.2, 1.3]), np.array([1.1, 1.9])
    K = 12
    Y = gc.chart_discrete_geodesic(sphere, y0, y1, K, "chord")
    exact = gc.discrete_sphere_geodesic(sphere.point(y0), sphere.point(y1), K)
    assert np.abs(sphere.point(Y) - exact).max() < 1e-11
    theta = gc.sphere_distance(sphere.point(y0), sphere.point(y1))
    L = gc.time_discrete_length(sphere.w("chord", Y[:-1], Y[1:]))
    assert abs(L - 2 * K * np.sin(theta / (2 * K))) < 1e-10
    # the necessary conditions (*) of Def. 5.18
    _, G, _ = gc.chart_path_energy(sphere, Y, "chord", derivatives=True)
    assert np.abs(G).max() < 1e-12


@pytest.mark.parametrize("kind, order", [("chord", 2), ("metric", 1), ("midpoint", 2)])
def test_discrete_geodesics_on_the_torus_converge(kind, order, torus):
    y0, V = np.array([0.1, 0.5]), np.array([1.2, 1.5])
    Yx, _ = gc.geodesic_ode(torus, y0, V, np.linspace(0, 1, 33))
    E = V @ torus.metric(y0) @ V
    Ks = np.array([4, 8, 16, 32])
    eY, eL, eE = [], [], []
    for K in Ks:
        Y = gc.chart_discrete_geodesic(torus, y0, Yx[-1], K, kind)
        w = torus.w(kind, Y[:-1], Y[1:])
        eY.append(np.abs(Y - Yx[:: 32 // K]).max())
        eL.append(abs(gc.time_discrete_length(w) - np.sqrt(E)))
        eE.append(abs(gc.time_discrete_energy(w) - E))
    for e in (eY, eL, eE):
        assert slope(Ks, e) == pytest.approx(-order, abs=0.15)


# --------------------------------------------------------------------------------------
# LOG, EXP, Schild's ladder
# --------------------------------------------------------------------------------------

KS = np.array([8, 16, 32, 64])


def test_sphere_log_exp_transport_closed_forms():
    rng = np.random.default_rng(5)
    p = np.array([_unit(x) for x in rng.normal(size=(6, 3))])
    q = np.array([_unit(x) for x in rng.normal(size=(6, 3))])
    assert np.allclose(gc.sphere_exp(p, gc.sphere_log(p, q)), q, atol=1e-13)
    W = rng.normal(size=(6, 3))
    W -= np.sum(W * p, axis=1, keepdims=True) * p
    T = gc.sphere_transport(p, q, W)
    assert np.allclose(np.sum(T * q, axis=1), 0, atol=1e-14)
    assert np.allclose(np.linalg.norm(T, axis=1), np.linalg.norm(W, axis=1))
    # the velocity of the geodesic is transported to the velocity
    v = gc.sphere_log(p, q)
    assert np.allclose(gc.sphere_transport(p, q, v), -gc.sphere_log(q, p), atol=1e-13)


def test_sphere_discrete_log_orders():
    log = gc.sphere_log(P, Q)
    full, tang = [], []
    for K in KS:
        V = K * gc.sphere_discrete_log(P, Q, K)
        full.append(np.linalg.norm(V - log))
        tang.append(np.linalg.norm(V - (V @ P) * P - log))
    assert slope(KS, full) == pytest.approx(-1, abs=0.05)             # the normal part, θ²/2K
    assert slope(KS, tang) == pytest.approx(-2, abs=0.05)             # K sin(θ/K) − θ


def test_sphere_discrete_exp_order_and_consistency():
    V = np.array([0.0, 0.9, -0.5])
    exact = gc.sphere_exp(P, V)
    err = [np.linalg.norm(gc.sphere_discrete_exp(P, gc.sphere_displacement(P, V / K), K)[-1] - exact)
           for K in KS]
    assert slope(KS, err) == pytest.approx(-2, abs=0.05)
    # EXP^K of the discrete LOG is the discrete geodesic (consistency by definition)
    K = 9
    Y = gc.discrete_sphere_geodesic(P, Q, K)
    assert np.abs(gc.sphere_discrete_exp(P, gc.sphere_discrete_log(P, Q, K), K) - Y).max() < 1e-12


def test_sphere_schild_ladder_order():
    W = np.array([0.0, 0.3, 0.5])
    exact = gc.sphere_transport(P, Q, W)
    full, tang = [], []
    for K in KS:
        xi = gc.sphere_schild_ladder(gc.discrete_sphere_geodesic(P, Q, K), gc.sphere_displacement(P, W / K))
        X = K * xi[-1]
        full.append(np.linalg.norm(X - exact))
        tang.append(np.linalg.norm(X - (X @ Q) * Q - exact))
    assert slope(KS, full) == pytest.approx(-1, abs=0.05)
    assert slope(KS, tang) == pytest.approx(-1, abs=0.05)
    # transporting the velocity of the geodesic itself gives the velocity (to the chord error)
    Y = gc.discrete_sphere_geodesic(P, Q, 8)
    xi = gc.sphere_schild_ladder(Y, Y[1] - Y[0])
    assert np.abs(xi[:-1] - (Y[1:] - Y[:-1])).max() < 1e-12


def _triangle():
    return _unit([1, 0.2, 0.1]), _unit([0.1, 1, -0.2]), _unit([0.3, 0.4, 1])


def _girard(A, B, C):
    def angle(X, Y, Z):
        u, v = gc.sphere_log(X, Y), gc.sphere_log(X, Z)
        return np.arccos(u @ v / np.linalg.norm(u) / np.linalg.norm(v))
    return angle(A, B, C) + angle(B, C, A) + angle(C, A, B) - np.pi


def test_holonomy_equals_enclosed_area():
    A, B, C = _triangle()
    area = _girard(A, B, C)
    W0 = _unit(gc.sphere_log(A, B))
    W = gc.sphere_transport(C, A, gc.sphere_transport(B, C, gc.sphere_transport(A, B, W0)))
    rot = np.arctan2(np.cross(W0, W) @ A, W0 @ W)
    assert rot == pytest.approx(area, abs=1e-12)
    Ks, err = np.array([8, 16, 32, 64]), []
    for K in Ks:
        xi = gc.sphere_displacement(A, 0.5 * W0 / K)
        for X, Y in ((A, B), (B, C), (C, A)):
            xi = gc.sphere_schild_ladder(gc.discrete_sphere_geodesic(X, Y, K), xi)[-1]
        Wt = xi - (xi @ A) * A
        err.append(abs(np.arctan2(np.cross(W0, Wt) @ A, W0 @ Wt) - area))
    assert slope(Ks, err) == pytest.approx(-1, abs=0.1)


@pytest.mark.parametrize("kind", KINDS)
def test_chart_log_exp_transport_orders(kind, sphere):
    y0, yq = np.array([0.2, 1.3]), np.array([1.1, 1.9])
    P0, Q0 = sphere.point(y0), sphere.point(yq)
    log = sphere.vector_coordinates(y0, gc.sphere_log(P0, Q0))
    V = np.array([0.7, 0.4])
    exp = sphere.coordinates(gc.sphere_exp(P0, sphere.jacobian(y0) @ V), near=y0)
    W = np.array([0.2, 0.3])
    PT = sphere.vector_coordinates(yq, gc.sphere_transport(P0, Q0, sphere.jacobian(y0) @ W))
    eL, eE, eT = [], [], []
    Ks = np.array([16, 32, 64])
    for K in Ks:
        eL.append(np.linalg.norm(K * gc.chart_discrete_log(sphere, y0, yq, K, kind) - log))
        eE.append(np.linalg.norm(gc.chart_discrete_exp(sphere, y0, V / K, K, kind)[-1] - exp))
        Y = gc.chart_discrete_geodesic(sphere, y0, yq, K, "chord")
        eT.append(np.linalg.norm(K * gc.chart_schild_ladder(sphere, Y, W / K, kind)[-1] - PT))
    for e in (eL, eE, eT):
        assert slope(Ks, e) == pytest.approx(-1, abs=0.1)


def test_chart_exp_continues_the_discrete_geodesic(torus):
    y0, y1 = np.array([0.1, 0.5]), np.array([1.0, 1.6])
    for kind in KINDS:
        Y = gc.chart_discrete_geodesic(torus, y0, y1, 6, kind)
        Z = gc.chart_discrete_exp(torus, y0, Y[1] - Y[0], 6, kind)
        assert np.abs(Z - Y).max() < 1e-9


# --------------------------------------------------------------------------------------
# the plane with a hole
# --------------------------------------------------------------------------------------

def test_annulus_energy_minimizers_go_round_the_hole():
    a, b, r = np.array([-2.0, 0.1]), np.array([2.0, 0.1]), 1.0
    dist = gc.annulus_geodesic_length(a, b, r)
    assert dist == pytest.approx(2 * np.sqrt(4.01 - 1) + (np.pi - np.arccos(1 / np.sqrt(4.01)) * 2
                                 - 2 * np.arctan2(0.1, 2.0)), abs=1e-12)
    Ks, err = np.array([8, 16, 32, 64]), []
    for K in Ks:
        Y = gc.annulus_discrete_path(a, b, K, r, "energy")
        assert np.linalg.norm(Y, axis=1).min() >= r - 1e-12
        assert np.all(Y[1:-1, 1] > 0)                                    # the short way round
        err.append(dist - gc.time_discrete_length(np.sum(np.diff(Y, axis=0) ** 2, axis=1)))
    assert np.all(np.array(err) > 0)
    assert slope(Ks, err) == pytest.approx(-2, abs=0.2)
    # a chain that jumps across the hole attains the lower bound |a − b| of L^K
    K = 8
    Z = np.vstack([np.repeat(a[None], K // 2, 0), np.repeat(b[None], K // 2 + 1, 0)])
    assert gc.time_discrete_length(np.sum(np.diff(Z, axis=0) ** 2, axis=1)) == pytest.approx(4.0)
    assert gc.time_discrete_energy(np.sum(np.diff(Z, axis=0) ** 2, axis=1)) == pytest.approx(K * 16)
    Yl = gc.annulus_discrete_path(a, b, K, r, "length")
    Ll = gc.time_discrete_length(np.sum(np.diff(Yl, axis=0) ** 2, axis=1))
    assert Ll < dist


def test_annulus_straight_segment():
    assert gc.annulus_geodesic_length([2.0, 0.0], [2.0, 3.0], 1.0) == pytest.approx(3.0)


# --------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------

def test_bad_input(sphere):
    with pytest.raises(ValueError, match="surface"):
        gc.geodesic_chart("cube")
    with pytest.raises(ValueError, match="0 < r < R"):
        gc.geodesic_chart("torus", R=0.3, r=0.4)
    with pytest.raises(ValueError, match="kind"):
        sphere.w("half-metric", [0.1, 1.0], [0.2, 1.1])
    with pytest.raises(ValueError, match="NaN"):
        sphere.metric([np.nan, 1.0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 2\)"):
        sphere.metric([0.1, 1.0, 2.0])
    with pytest.raises(ValueError, match="singular"):
        gc.geodesic_ode(sphere, [0.0, 0.0], [1.0, 0.0])
    with pytest.raises(ValueError, match="K must be an integer"):
        gc.discrete_sphere_geodesic(P, Q, 0)
    with pytest.raises(ValueError, match="K must be an integer"):
        gc.chart_discrete_geodesic(sphere, [0.1, 1.0], [0.2, 1.1], 2.5)
    with pytest.raises(ValueError, match="unit sphere"):
        gc.discrete_sphere_geodesic(2 * P, Q, 4)
    with pytest.raises(ValueError, match="antipodal"):
        gc.discrete_sphere_geodesic(P, -P, 4)
    with pytest.raises(ValueError, match="antipodal"):
        gc.sphere_log(P, -P)
    with pytest.raises(ValueError, match="tangent"):
        gc.sphere_exp(P, P)
    with pytest.raises(ValueError, match="< 1"):
        gc.sphere_displacement(P, np.array([0.0, 2.0, 0.0]))
    with pytest.raises(ValueError, match="unit sphere"):
        gc.sphere_discrete_exp(P, np.array([0.0, 0.1, 0.0]), 3)
    with pytest.raises(ValueError, match="non-negative"):
        gc.time_discrete_length([1.0, -1.0])
    with pytest.raises(ValueError, match="non-empty"):
        gc.time_discrete_energy([])
    with pytest.raises(ValueError, match="at least two points"):
        gc.chart_path_energy(sphere, [[0.1, 1.0]])
    with pytest.raises(ValueError, match="GeodesicChart"):
        gc.chart_discrete_log("sphere", [0.1, 1.0], [0.2, 1.1], 3)
    with pytest.raises(ValueError, match="outside"):
        gc.annulus_discrete_path([0.1, 0.0], [2.0, 0.0], 4, 1.0)
    with pytest.raises(ValueError, match="objective"):
        gc.annulus_discrete_path([-2.0, 0.0], [2.0, 0.0], 4, 1.0, "speed")
    with pytest.raises(ValueError, match=r"\(\.\.\., d, d, d\)"):
        gc.covariant_derivative(np.zeros((2, 2, 2)), np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="NaN"):
        gc.curve_length(sphere, lambda t: (np.full((t.size, 2), np.nan), np.ones((t.size, 2))))
    with pytest.raises(ValueError, match="two"):
        gc.curve_energy(sphere, lambda t: (np.ones((3, 2)), np.ones((3, 2))))
    with pytest.raises(ValueError, match="t_eval"):
        gc.geodesic_ode(sphere, [0.1, 1.0], [0.1, 0.0], [0.5, 0.2])


@pytest.mark.parametrize("objective", ["energy", "length"])
def test_taylor_annulus_objective(objective):
    rng = np.random.default_rng(6)
    a, b = np.array([-2.0, 0.1]), np.array([2.0, 0.1])
    z = np.concatenate([rng.uniform(1.0, 1.5, 5), np.linspace(2.8, 0.3, 5)])
    dz = rng.normal(size=10)
    f0, g0 = gc._annulus_objective(a, b, z, objective)
    h = 1e-3 * 0.5 ** np.arange(5)
    r1 = [abs(gc._annulus_objective(a, b, z + s * dz, objective)[0] - f0 - s * g0 @ dz) for s in h]
    assert slope(h, r1) == pytest.approx(2, abs=0.1)


def _rotation(seed):
    Qm, Rm = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    Qm = Qm * np.sign(np.diag(Rm))
    if np.linalg.det(Qm) < 0:
        Qm[:, 0] *= -1
    return Qm


def test_sphere_operators_commute_with_rotations():
    Qm = _rotation(7)
    Y = gc.discrete_sphere_geodesic(P, Q, 6)
    assert np.abs(gc.discrete_sphere_geodesic(Qm @ P, Qm @ Q, 6) - Y @ Qm.T).max() < 1e-13
    V1 = Y[1] - Y[0]
    assert np.abs(gc.sphere_discrete_exp(Qm @ P, Qm @ V1, 6) - Y @ Qm.T).max() < 1e-13
    xi0 = gc.sphere_displacement(P, np.array([0.0, 0.05, -0.03]))
    xi = gc.sphere_schild_ladder(Y, xi0)
    assert np.abs(gc.sphere_schild_ladder(Y @ Qm.T, Qm @ xi0) - xi @ Qm.T).max() < 1e-13
    W = np.array([0.0, 0.3, 0.5])
    assert np.allclose(gc.sphere_transport(Qm @ P, Qm @ Q, Qm @ W), Qm @ gc.sphere_transport(P, Q, W))


def test_schild_ladder_is_linear_to_leading_order():
    """K·P(ξ/K) is nearly linear in ξ: P(2ξ) ≈ 2P(ξ) and the transport keeps |ξ|."""
    Y = gc.discrete_sphere_geodesic(P, Q, 32)
    W = np.array([0.0, 0.3, 0.5])
    one = 32 * gc.sphere_schild_ladder(Y, gc.sphere_displacement(P, W / 32))[-1]
    two = 32 * gc.sphere_schild_ladder(Y, gc.sphere_displacement(P, 2 * W / 32))[-1]
    assert np.linalg.norm(two - 2 * one) < 0.05 * np.linalg.norm(one)
    tang = one - (one @ Q) * Q
    assert abs(np.linalg.norm(tang) - np.linalg.norm(W)) < 1e-2


@pytest.mark.parametrize("kind", KINDS)
def test_torus_exp_and_transport_against_the_odes(kind, torus):
    y0, V = np.array([0.1, 0.5]), np.array([0.8, 1.0])
    Yx, Vx = gc.geodesic_ode(torus, y0, V, np.linspace(0, 1, 65))
    W0 = np.array([0.3, -0.2])
    grid = np.linspace(0, 1, 65)

    def path(s):
        return (np.array([np.interp(s, grid, Yx[:, i]) for i in range(2)]),
                np.array([np.interp(s, grid, Vx[:, i]) for i in range(2)]))

    Wx = gc.parallel_transport_ode(torus, path, W0, (0.0, 1.0), rtol=1e-10, atol=1e-12)[-1]
    Ks = np.array([8, 16, 32])
    eE, eT = [], []
    for K in Ks:
        eE.append(np.linalg.norm(gc.chart_discrete_exp(torus, y0, V / K, K, kind)[-1] - Yx[-1]))
        eT.append(np.linalg.norm(K * gc.chart_schild_ladder(torus, Yx[:: 64 // K], W0 / K, kind)[-1] - Wx))
    assert slope(Ks, eE) == pytest.approx(-1, abs=0.15)
    assert slope(Ks, eT) == pytest.approx(-1, abs=0.2)
    # the transport preserves the length of the vector
    g0, g1 = torus.metric(y0), torus.metric(Yx[-1])
    assert abs(W0 @ g0 @ W0 - Wx @ g1 @ Wx) < 1e-6


def test_chart_is_built_once():
    assert gc.geodesic_chart("torus", R=1.0, r=0.4) is gc.geodesic_chart("torus", R=1.0, r=0.4)
    assert gc.geodesic_chart("sphere") is not gc.geodesic_chart("torus")


def test_transport_round_a_latitude_circle_rotates_by_the_cap_area(sphere):
    """A non-geodesic loop: the ODE transport round v = v0 (increasing u) turns a vector by
    the area of the region on its left, the north cap 4π − 2π(1 − cos v0) (Gauss–Bonnet,
    K = 1), modulo 2π."""
    for v0 in (0.6, 1.0, 2.2):
        def path(s, v0=v0):
            return np.array([2 * np.pi * s, v0]), np.array([2 * np.pi, 0.0])
        W1 = gc.parallel_transport_ode(sphere, path, np.array([0.0, 1.0]), (0.0, 1.0))[-1]
        turn = np.arctan2(-W1[0] * np.sin(v0), W1[1])          # in the frame (x_u/|x_u|, x_v)
        left = 4 * np.pi - 2 * np.pi * (1 - np.cos(v0))
        assert abs(np.angle(np.exp(1j * (turn - left)))) < 1e-9


def test_path_energy_hessian_is_block_tridiagonal(torus):
    K = 7
    Y = np.array([0.1, 0.5]) + np.linspace(0, 1, K + 1)[:, None] * np.array([1.2, 1.5])
    for kind in KINDS:
        _, _, H = gc.chart_path_energy(torus, Y, kind, derivatives=True)
        assert H.shape == (2 * (K - 1), 2 * (K - 1))
        assert np.array_equal(np.triu(H, 4), np.zeros_like(H)) and np.allclose(H, H.T)


def test_long_discrete_geodesic_satisfies_the_euler_lagrange_equations(torus):
    y0, V = np.array([0.1, 0.5]), np.array([1.2, 1.5])
    yK = gc.geodesic_ode(torus, y0, V)[0][-1]
    Y = gc.chart_discrete_geodesic(torus, y0, yK, 200, "midpoint")
    _, G, _ = gc.chart_path_energy(torus, Y, "midpoint", derivatives=True)
    assert np.abs(G).max() < 1e-11
    Ys = gc.discrete_sphere_geodesic(P, Q, 500)
    w = np.sum(np.diff(Ys, axis=0) ** 2, axis=1)
    assert abs(gc.time_discrete_length(w) - 1000 * np.sin(gc.sphere_distance(P, Q) / 1000)) < 1e-10


def test_two_steps_by_hand(sphere):
    """K = 2 with the chord: the middle point minimizes |p − m|² + |m − q|² = 4 − 2m·(p + q)."""
    Y = gc.discrete_sphere_geodesic(P, Q, 2)
    assert np.allclose(Y[1], (P + Q) / np.linalg.norm(P + Q), atol=1e-15)
    y0, y2 = np.array([0.2, 1.3]), np.array([1.1, 1.9])
    m = gc.chart_discrete_geodesic(sphere, y0, y2, 2, "chord")[1]
    s = sphere.point(y0) + sphere.point(y2)
    assert np.allclose(sphere.point(m), s / np.linalg.norm(s), atol=1e-13)
    assert np.allclose(gc.chart_discrete_log(sphere, y0, y2, 1), y2 - y0)


def test_scaling_the_sphere(sphere):
    """Radius 2: the metric scales by 4, the Christoffel symbols not at all, the discrete
    geodesic of the chord keeps its points and doubles its length."""
    big = gc.geodesic_chart("sphere", radius=2.0)
    xi = np.array([[0.3, 1.1], [-1.0, 2.0]])
    assert np.allclose(big.metric(xi), 4 * sphere.metric(xi))
    assert np.allclose(big.christoffel(xi), sphere.christoffel(xi))
    y0, y1 = np.array([0.2, 1.3]), np.array([1.1, 1.9])
    Y1 = gc.chart_discrete_geodesic(sphere, y0, y1, 6, "chord")
    Y2 = gc.chart_discrete_geodesic(big, y0, y1, 6, "chord")
    assert np.abs(Y1 - Y2).max() < 1e-11
    L1 = gc.time_discrete_length(sphere.w("chord", Y1[:-1], Y1[1:]))
    L2 = gc.time_discrete_length(big.w("chord", Y2[:-1], Y2[1:]))
    assert L2 == pytest.approx(2 * L1, rel=1e-13)
    assert np.allclose(big.coordinates(big.point(xi), near=xi), xi)
