"""Exercises of the chapter "Convergence of discrete geometry".

========================  ===================================================================
name                      the reader implements
========================  ===================================================================
``lantern-area``          ``fn(m, n) -> float`` the area of the Schwarz lantern C_{m,n}
                          (m layers, n vertices per ring, unit radius and height)
``hausdorff-point-sets``  ``fn(A, B) -> float`` the Hausdorff distance of two finite point sets
``normal-deviation``      ``fn(V, F, surface) -> (m,)`` angle between each face normal and the
                          surface normal at the closest point of the face's centroid
``weak-mean-curvature``   ``fn(V, F) -> (n, 3)`` the weak mean curvature ⟨H_h|φ_i⟩ = −(L_w x)_i
                          of lecture 004 (H = κ1 + κ2)
========================  ===================================================================

Every check compares with a closed form (the lantern's area and normals, the criss-cross
cylinder's λ_n), a hand-worked example, an identity, or the reference implementation in
:mod:`ddg` on generated meshes with fixed seeds, and raises ``AssertionError`` with a message
that says what differed.
"""

from __future__ import annotations

import numpy as np

from ..convergence import hausdorff_distance, normal_deviation
from ..geometry import surface_area
from ..mesh import Topology
from ..operators import cotan_laplacian
from ..shapes import (
    Cylinder,
    Sphere,
    Torus,
    criss_cross_cylinder,
    icosphere,
    schwarz_lantern,
    torus,
)
from . import exercise
from .normals import _call, _close

__all__: list[str] = []

CHAPTER = "Convergence of discrete geometry"


def _scalar(fn, *args):
    out = np.asarray(fn(*args), dtype=float)
    if out.shape != ():
        raise AssertionError(f"expected a single number, got an array of shape {out.shape}.")
    if not np.isfinite(out):
        raise AssertionError(f"the result {float(out)} is not finite.")
    return float(out)


# --------------------------------------------------------------------------------------
# lantern-area
# --------------------------------------------------------------------------------------

ex = exercise("lantern-area", "area of the Schwarz lantern C_{m,n} in closed form", CHAPTER)


@ex.add("equals the area of the mesh ddg.schwarz_lantern(m, n) for several (m, n)",
        "m is the number of layers, n the vertices per ring; a triangle has base 2 sin(π/n) and "
        "height sqrt((1/m)² + (1 − cos(π/n))²).")
def _(fn):
    for m, n in ((1, 3), (2, 5), (7, 3), (3, 20), (40, 6)):
        got = _scalar(fn, m, n)
        want = surface_area(*schwarz_lantern(m, n))
        if not abs(got - want) <= 1e-10 * want:
            raise AssertionError(f"for m = {m}, n = {n} you return {got:.10g}, the mesh has area "
                                 f"{want:.10g}.")


@ex.add("gives the lecture's values 7.169 (m = n = 8) and 30.45 (m = 64, n = 8)",
        "the first argument is the number of layers m.")
def _(fn):
    for (m, n), want in (((8, 8), "7.169"), ((64, 8), "30.45")):
        got = _scalar(fn, m, n)
        shown = f"{got:.{len(want.split('.')[1])}f}"
        if shown != want:
            raise AssertionError(f"for m = {m}, n = {n} you return {got:.6g}, expected {want}.")


@ex.add("has the limits 2π for m = n → ∞ and 2π √(1 + π⁴/4) ≈ 31.64 for m = n² → ∞",
        "")
def _(fn):
    got = _scalar(fn, 3000, 3000)
    if not abs(got - 2 * np.pi) < 1e-4:
        raise AssertionError(f"for m = n = 3000 you return {got:.6f}, expected about 2π = 6.283185.")
    got = _scalar(fn, 250_000, 500)
    want = 2 * np.pi * np.sqrt(1 + np.pi**4 / 4)
    if not abs(got - want) < 1e-3:
        raise AssertionError(f"for m = 500², n = 500 you return {got:.5f}, expected about "
                             f"{want:.5f}.")


# --------------------------------------------------------------------------------------
# hausdorff-point-sets
# --------------------------------------------------------------------------------------

ex = exercise("hausdorff-point-sets", "Hausdorff distance of two finite point sets", CHAPTER)


def _point_sets(seed):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(60 + 7 * seed, 3)), 1.5 * rng.random((45 + 3 * seed, 3))


@ex.add("a hand example: A = {0}, B = {0, 10 e_x} has d_H = 10 in both orders",
        "d_H takes the larger of the two one-sided distances sup_a inf_b and sup_b inf_a.")
def _(fn):
    A = np.zeros((1, 3))
    B = np.array([[0.0, 0, 0], [10.0, 0, 0]])
    for X, Y, name in ((A, B, "d_H(A, B)"), (B, A, "d_H(B, A)")):
        got = _scalar(fn, X.copy(), Y.copy())
        if not abs(got - 10) < 1e-12:
            raise AssertionError(f"{name} = {got:.6g}, expected 10 (the point 10 e_x of B is at "
                                 "distance 10 from A).")


@ex.add("agrees with ddg.hausdorff_distance on random point sets",
        "the sup over one set of the distance to the nearest point of the other, both ways.")
def _(fn):
    for seed in range(3):
        A, B = _point_sets(seed)
        got = _scalar(fn, A.copy(), B.copy())
        want = hausdorff_distance(A, B)
        if not abs(got - want) <= 1e-10:
            raise AssertionError(f"random sets (seed {seed}): you return {got:.8f}, expected "
                                 f"{want:.8f}.")


@ex.add("d_H(A, A) = 0, d_H(A, B) = d_H(B, A), and a subset B of A has d_H = sup_a dist(a, B)",
        "")
def _(fn):
    A, B = _point_sets(5)
    if abs(_scalar(fn, A.copy(), A.copy())) > 1e-12:
        raise AssertionError("d_H(A, A) is not 0.")
    if abs(_scalar(fn, A.copy(), B.copy()) - _scalar(fn, B.copy(), A.copy())) > 1e-12:
        raise AssertionError("d_H(A, B) differs from d_H(B, A).")
    sub = A[::4]
    want = max(min(np.linalg.norm(a - s) for s in sub) for a in A)
    got = _scalar(fn, sub.copy(), A.copy())
    if not abs(got - want) < 1e-10:
        raise AssertionError(f"for B = A[::4] ⊂ A you return {got:.8f}, expected {want:.8f} "
                             "(every point of B is in A, but not conversely).")


# --------------------------------------------------------------------------------------
# normal-deviation
# --------------------------------------------------------------------------------------

ex = exercise("normal-deviation", "angle between face normals and the surface normals", CHAPTER)


@ex.add("on the Schwarz lantern every angle is arctan(m (1 − cos(π/n)))",
        "compare the unit face normal with surface.normal(surface.closest_point(centroid)); "
        "return radians.")
def _(fn):
    for m, n in ((4, 8), (64, 8), (10, 30)):
        V, F = schwarz_lantern(m, n)
        got = _call(lambda V_, F_: fn(V_, F_, Cylinder()), V, F, (len(F),))
        want = np.full(len(F), np.arctan(m * (1 - np.cos(np.pi / n))))
        _close(got[:, None], want[:, None], 1e-9, f"lantern m = {m}, n = {n}")


@ex.add("agrees with ddg.normal_deviation on a jittered sphere and a torus",
        "the surface normal is taken at the closest point of the centroid, not at a vertex.")
def _(fn):
    rng = np.random.default_rng(3)
    V, F = icosphere(2)
    V = V * (1 + 0.05 * rng.standard_normal((len(V), 1)))
    Vt, Ft = torus(1.0, 0.4, 24, 12)
    Vt = Vt + 0.01 * rng.standard_normal(Vt.shape)
    for (X, T, S, name) in ((V, F, Sphere(), "jittered sphere"), (Vt, Ft, Torus(1.0, 0.4), "torus")):
        got = _call(lambda V_, F_: fn(V_, F_, S), X, T, (len(T),))
        _close(got[:, None], normal_deviation(X, T, S)[:, None], 1e-9, name)


@ex.add("a mesh with reversed orientation has angles π − θ (the sign of ⟨N, n⟩ counts)",
        "use arccos of the (clipped) dot product, not of its absolute value.")
def _(fn):
    V, F = icosphere(2)
    flipped = F[:, ::-1].copy()
    got = _call(lambda V_, F_: fn(V_, F_, Sphere()), V, flipped, (len(F),))
    want = np.pi - normal_deviation(V, F, Sphere())
    _close(got[:, None], want[:, None], 1e-9, "reversed icosphere")


# --------------------------------------------------------------------------------------
# weak-mean-curvature
# --------------------------------------------------------------------------------------

ex = exercise("weak-mean-curvature", "weak mean curvature ⟨H_h|φ_i⟩ from the cotan formula",
              CHAPTER)


@ex.add("on the criss-cross cylinder ⟨H_n|φ_v⟩ = 2(1 − cos(π/n)) N_v at every interior vertex",
        "lecture 004's convention: −½ Σ_j (cot α_ij + cot β_ij)(x_j − x_i), i.e. −(L_w x)_i.")
def _(fn):
    for n in (3, 6, 10):
        V, F = criss_cross_cylinder(n)
        got = _call(fn, V, F, (len(V), 3))
        inner = ~Topology(F).is_boundary_vertex
        want = 2 * (1 - np.cos(np.pi / n)) * Cylinder().normal(V)
        _close(got[inner], want[inner], 1e-12, f"criss-cross cylinder n = {n}, interior vertices")


@ex.add("agrees with −(L_w x) on a jittered torus (boundary-free, irregular)",
        "the cot of the angle opposite an edge is ⟨a, b⟩ / |a × b| for the two edge vectors at it.")
def _(fn):
    rng = np.random.default_rng(7)
    V, F = torus(1.0, 0.4, 20, 10)
    V = V + 0.02 * rng.standard_normal(V.shape)
    got = _call(fn, V, F, (len(V), 3))
    _close(got, -(cotan_laplacian(V, F) @ V), 1e-10, "jittered torus")


@ex.add("sums to zero over a closed mesh and scales like a length",
        "⟨H_h|φ_i⟩ is integrated (units of length), not divided by a vertex area.")
def _(fn):
    V, F = icosphere(2)
    V = V * [1.0, 0.9, 0.7]
    got = _call(fn, V, F, (len(V), 3))
    if not np.abs(got.sum(axis=0)).max() < 1e-10:
        raise AssertionError(f"the rows sum to {got.sum(axis=0).round(8).tolist()}, expected 0 "
                             "on a closed mesh (each edge adds opposite contributions to its ends).")
    got2 = _call(fn, 3 * V, F, (len(V), 3))
    _close(got2, 3 * got, 1e-9, "scaling the mesh by 3 should scale the result by 3")
