"""Measured convergence of the discrete curvatures against the exact fields.

For each family of meshes (refined by halving h) the max-norm errors of the pointwise
K, H, kappa_1, kappa_2 at the vertices and the weak (integrated) errors

    e_K(phi) = | sum_i Omega_i phi(x_i) - sum_i K(x_i) phi(x_i) A_i |,
    e_H(phi) = | sum_i <(Hn)_i^int, n(x_i)> phi(x_i) - sum_i H(x_i) phi(x_i) A_i |

for the smooth test function phi = 1 + x z + y^2 are measured, and the observed orders
log(e_k / e_{k+1}) / log(h_k / h_{k+1}) asserted. ``study`` is also used by
``benchmarks/curvature_convergence.py``, which writes the full tables.
"""

from __future__ import annotations

import numpy as np
import pytest

import ddg

QUANTITIES = ("K", "H", "k1", "k2", "weak K", "weak H")


def exact_fields(surface, V):
    k1, k2 = surface.principal_curvatures(V)
    return dict(K=surface.gaussian_curvature(V), H=surface.mean_curvature(V), k1=k1, k2=k2,
                n=surface.normal(V))


def errors(V, F, surface):
    e = exact_fields(surface, V)
    A = ddg.vertex_areas(V, F, "mixed")
    K = ddg.gaussian_curvature(V, F)
    H = ddg.cotan_mean_curvature(V, F)
    k1, k2 = ddg.principal_curvatures(V, F, clip=True)
    phi = 1 + V[:, 0] * V[:, 2] + V[:, 1] ** 2
    Om = ddg.angle_defect(V, F)
    HnI = ddg.mean_curvature_normal(V, F, integrated=True)
    weak_K = abs(np.sum(Om * phi) - np.sum(e["K"] * phi * A))
    weak_H = abs(np.sum(np.einsum("vi,vi->v", HnI, e["n"]) * phi) - np.sum(e["H"] * phi * A))
    return dict(h=ddg.edge_lengths(V, F).max(), K=np.abs(K - e["K"]).max(), H=np.abs(H - e["H"]).max(),
                k1=np.abs(k1 - e["k1"]).max(), k2=np.abs(k2 - e["k2"]).max(),
                **{"weak K": weak_K, "weak H": weak_H})


def _sphere_jitter(s, amount, seed):
    V, F = ddg.icosphere(s)
    rng = np.random.default_rng(seed)
    h = ddg.edge_lengths(V, F).mean()
    P = V + amount * h * rng.uniform(-1, 1, V.shape)
    return P / np.linalg.norm(P, axis=1, keepdims=True), F


def _torus_jitter(n, amount, seed, R=1.0, r=0.4):
    T = ddg.ExactTorus(R, r)
    V, F = ddg.torus(R, r, 2 * n, n, diagonal="random", seed=seed)
    rng = np.random.default_rng(seed)
    th, ph = T.angles(V)
    th = th + amount * (2 * np.pi / n) * rng.uniform(-1, 1, len(V))
    ph = ph + amount * (np.pi / n) * rng.uniform(-1, 1, len(V))
    return T.point(th, ph), F


ELLIPSOID = ddg.ExactEllipsoid(1.0, 0.8, 0.6)
TORUS = ddg.ExactTorus(1.0, 0.4)


def families(levels):
    """name -> (surface, list of meshes). ``levels`` refinements each (h halves)."""
    s0, n0 = 2, 12
    ico = [ddg.icosphere(s) for s in range(s0, s0 + levels)]
    return {
        "sphere, icosphere": (ddg.ExactSphere(), ico),
        "sphere, icosphere jittered 0.2h": (ddg.ExactSphere(), [_sphere_jitter(s, 0.2, 1) for s in range(s0, s0 + levels)]),
        "ellipsoid (1, 0.8, 0.6), scaled icosphere": (ELLIPSOID, [(V * [1.0, 0.8, 0.6], F) for V, F in ico]),
        "ellipsoid, scaled jittered icosphere": (
            ELLIPSOID, [(ELLIPSOID.project(_sphere_jitter(s, 0.2, 2)[0] * [1.0, 0.8, 0.6]), ico[s - s0][1])
                        for s in range(s0, s0 + levels)]),
        "torus (1, 0.4), regular diagonals": (TORUS, [ddg.torus(1, 0.4, 2 * n0 * 2**k, n0 * 2**k) for k in range(levels)]),
        "torus, random diagonals": (TORUS, [ddg.torus(1, 0.4, 2 * n0 * 2**k, n0 * 2**k, diagonal="random", seed=1)
                                            for k in range(levels)]),
        "torus, random diagonals, jittered 0.25h": (TORUS, [_torus_jitter(n0 * 2**k, 0.25, 3) for k in range(levels)]),
    }


def study(name, levels):
    surface, meshes = families(levels)[name]
    rows = [errors(V, F, surface) for V, F in meshes]
    h = np.array([r["h"] for r in rows])
    orders = {q: np.log(np.array([r[q] for r in rows[:-1]]) / np.array([r[q] for r in rows[1:]]))
              / np.log(h[:-1] / h[1:]) for q in QUANTITIES}
    return rows, orders


# expected order of the last refinement step, None = no convergence (error does not fall)
EXPECTED = {
    "sphere, icosphere": dict(K=2, H=2, k1=2, k2=2, **{"weak K": 2}),
    "sphere, icosphere jittered 0.2h": dict(K=None, H=None, k1=None, k2=None, **{"weak K": 2}),
    "ellipsoid (1, 0.8, 0.6), scaled icosphere": dict(K=None, H=None, k1=None, k2=None, **{"weak K": 2, "weak H": 2}),
    "ellipsoid, scaled jittered icosphere": dict(K=None, H=None, **{"weak K": 2, "weak H": 2}),
    "torus (1, 0.4), regular diagonals": dict(K=2, H=2, k1=2, k2=2, **{"weak K": 2, "weak H": 2}),
    "torus, random diagonals": dict(K=1, H=1, k1=1, k2=1, **{"weak K": 2, "weak H": 2}),
    "torus, random diagonals, jittered 0.25h": dict(K=None, H=None, k1=None, k2=None, **{"weak K": 2, "weak H": 2}),
}


@pytest.mark.parametrize("name", list(EXPECTED))
def test_measured_orders(name):
    rows, orders = study(name, 5)
    jittered = "jittered" in name
    for q, expected in EXPECTED[name].items():
        o = orders[q][-1]
        err = [r[q] for r in rows]
        if expected is None:  # pointwise convergence fails: the error stalls (or grows)
            assert o < 0.3 and err[-1] > 1e-2, (name, q, err, orders[q])
        else:
            tol = 0.4 if jittered else (0.2 if expected == 1 else 0.15)
            assert abs(o - expected) < tol, (name, q, err, orders[q])


def test_weak_mean_curvature_is_exact_on_inscribed_spheres():
    # <-(1/2) L_w x, x_i> = Voronoi area for every mesh inscribed in the unit sphere
    for V, F in (ddg.icosphere(3), _sphere_jitter(3, 0.2, 4)):
        HnI = ddg.mean_curvature_normal(V, F, integrated=True)
        assert np.allclose(np.einsum("vi,vi->v", HnI, V), ddg.vertex_areas(V, F, "voronoi"),
                           atol=0, rtol=5e-12)
