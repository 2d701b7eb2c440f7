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
``criss-cross-lambda``    derivation: λ(h) with ⟨H_n|φ_v⟩ = λ N_v on the criss-cross cylinder
                          of square side h (a function of ``h`` or a sympy expression in ``h``)
``polygon-hausdorff``     derivation: d_H(unit circle, inscribed regular n-gon) as a function of
                          ``n`` (a function or a sympy expression in ``n``)
``lantern-area-limit``    derivation: lim A(C_{c k², k}) for k → ∞ as a function of ``c``
                          (a function or a sympy expression in ``c``)
========================  ===================================================================

The three derivation exercises take the derived quantity itself. Their checks evaluate it on
random inputs (fixed seeds) and compare with the truth; when the answer equals one of the
typical wrong results (a missing factor 2 or ½, the full instead of the half angle, a wrong
sign, ...) the message names the step of the derivation that went wrong.

Every check compares with a closed form (the lantern's area and normals, the criss-cross
cylinder's λ_n), a hand-worked example, an identity, or the reference implementation in
:mod:`ddg` on generated meshes with fixed seeds, and raises ``AssertionError`` with a message
that says what differed.
"""

from __future__ import annotations

import numpy as np

from ..convergence import hausdorff_distance, lantern_area, normal_deviation
from ..geometry import surface_area
from ..mesh import Topology
from ..laplacians import cotan_laplacian
from ..shapes import (
    criss_cross_cylinder,
    icosphere,
    schwarz_lantern,
    torus,
)
from ..surfaces import ExactCylinder, ExactSphere, ExactTorus
from . import exercise
from ._derivation import formula, recognise, wrong_step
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


@ex.add("gives the chapter's values 7.169 (m = n = 8) and 30.45 (m = 64, n = 8)",
        "the first argument is the number of layers m.")
def _(fn):
    for (m, n), want in (((8, 8), "7.169"), ((64, 8), "30.45")):
        got = _scalar(fn, m, n)
        shown = f"{got:.{len(want.split('.')[1])}f}"
        if shown != want:
            raise AssertionError(f"for m = {m}, n = {n} you return {got:.6g}, expected {want}.")


@ex.add("has the limits 2π for m = n → ∞ and 2π √(1 + π⁴/4) for m = n² → ∞",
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
        got = _call(lambda V_, F_: fn(V_, F_, ExactCylinder()), V, F, (len(F),))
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
    for (X, T, S, name) in ((V, F, ExactSphere(), "jittered sphere"), (Vt, Ft, ExactTorus(1.0, 0.4), "torus")):
        got = _call(lambda V_, F_: fn(V_, F_, S), X, T, (len(T),))
        _close(got[:, None], normal_deviation(X, T, S)[:, None], 1e-9, name)


@ex.add("a mesh with reversed orientation has angles π − θ (the sign of ⟨N, n⟩ counts)",
        "use arccos of the (clipped) dot product, not of its absolute value.")
def _(fn):
    V, F = icosphere(2)
    flipped = F[:, ::-1].copy()
    got = _call(lambda V_, F_: fn(V_, F_, ExactSphere()), V, flipped, (len(F),))
    want = np.pi - normal_deviation(V, F, ExactSphere())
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
        want = 2 * (1 - np.cos(np.pi / n)) * ExactCylinder().normal(V)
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


# --------------------------------------------------------------------------------------
# derivation exercises: the answer is a function or a sympy expression
# --------------------------------------------------------------------------------------

def _numeric(answer, names):
    """The reader's answer as a function of float arguments called ``names``, one float out.

    Read by :func:`~ddg.exercises._derivation.formula`; a sympy expression is evaluated in
    17-digit arithmetic (the limits below cancel in floating point).
    """
    f = formula(answer, names, precise=True)
    return lambda *x: _finite(_scalar(f, *x), names, x)


def _finite(val, names, x):
    if not np.isfinite(val):
        raise AssertionError(f"your answer is not finite at {', '.join(names)} = {x}.")
    return float(val)


def _wrongs(samples, wrong):
    return [(lambda g=g: [g(*x) for x in samples], why) for g, why in wrong]


def _diagnose(f, samples, wrong, what):
    """``what``, and the step that went wrong if ``f`` equals a known wrong result on ``samples``."""
    why = wrong_step([f(*x) for x in samples], _wrongs(samples, wrong), rtol=1e-8, atol=1e-14)
    return f"{what} Your answer is {why}" if why else what


def _compare(f, samples, truth, wrong, label, rtol=1e-9):
    recognise([f(*x) for x in samples], [truth(*x) for x in samples], _wrongs(samples, wrong),
              "Your answer", rtol=rtol, atol=1e-15,
              where=lambda k: f"{label} = {', '.join(f'{v:.6g}' for v in samples[k])}")


# --------------------------------------------------------------------------------------
# criss-cross-lambda
# --------------------------------------------------------------------------------------

ex = exercise("criss-cross-lambda",
              "derive λ(h) with ⟨H_n|φ_v⟩ = λ N_v on the criss-cross cylinder", CHAPTER)


def _lam_true(h):
    return h * h


_LAM_WRONG = [
    (lambda h: h, "h, the length of a ring edge: ⟨H_n|φ_v⟩ adds the two ring edge vectors, "
                  "and only their radial parts survive, each h·sin(π/(2n)) = h²/2 long (step: "
                  "project x_{i±1} − x_i onto N_v)."),
    (lambda h: h * h / 2, "h²/2, half the truth: each leg lies in two right isosceles "
                          "triangles, so its weight is cot π/4 + cot π/4 = 2, and both ring "
                          "neighbours contribute h²/2 each (step: the cot weights, or the sum "
                          "over the two ring neighbours)."),
    (lambda h: 2 * h * h, "2h², twice the truth: the cotan formula has the factor ½ in "
                          "−½ Σ_j (cot α_ij + cot β_ij)(x_j − x_i) (step: the prefactor)."),
    (lambda h: -h * h, "−h²: the sign is wrong. x_{i±1} − x_i points inwards, and the formula "
                       "has a minus sign, so ⟨H_n|φ_v⟩ points along the outward N_v."),
    (lambda h: 2 * (1 - np.cos(h)), "2(1 − cos h): h is the chord, not the angle. The angle "
                                    "between ring neighbours is π/n and h = 2 sin(π/(2n)); "
                                    "write 2(1 − cos(π/n)) = 4 sin²(π/(2n)) in terms of h."),
    (lambda h: 1.5 + 0 * h, "3/2, the pointwise value H_n(p_4) = λ_n/m_v at a valence-4 vertex "
                            "after dividing by the lumped mass; the exercise asks for the "
                            "integrated ⟨H_n|φ_v⟩ (no mass)."),
    (lambda h: 0 * h, "0: the two ruling neighbours cancel, the two ring neighbours do not."),
    (lambda h: 1 + 0 * h, "1, the smooth mean curvature κ1 + κ2 of the unit cylinder; the "
                          "integrated ⟨H_n|φ_v⟩ has units of length (it scales like h²)."),
]


@ex.add("⟨H_n|φ_v⟩ = λ(h_n) N_v at every interior vertex of ddg.criss_cross_cylinder(n), "
        "n = 3, 5, 12, with h_n = 2 sin(π/(2n))",
        "sum −½ (cot α + cot β)(x_j − x_i) over the four legs at a valence-4 vertex (weights "
        "cot π/4 + cot π/4) and keep the part along N_v.")
def _(answer):
    f = _numeric(answer, ["h"])
    samples = [(2 * np.sin(np.pi / (2 * n)),) for n in (3, 5, 12)]
    for n in (3, 5, 12):
        V, F = criss_cross_cylinder(n)
        inner = ~Topology(F).is_boundary_vertex
        HN = np.einsum("vi,vi->v", -(cotan_laplacian(V, F) @ V), ExactCylinder().normal(V))[inner]
        h = 2 * np.sin(np.pi / (2 * n))
        got = f(h)
        if not np.allclose(HN, got, rtol=1e-9, atol=1e-14):
            what = (f"for n = {n} (h = {h:.6f}) the cotan formula gives ⟨H_n|φ_v⟩·N_v = "
                    f"{HN.mean():.10f} at the interior vertices; your λ(h) = {got:.10f}.")
            raise AssertionError(_diagnose(f, samples, _LAM_WRONG, what))


@ex.add("equals the derived λ(h) at random h in (0, √2)", "λ_n = 2(1 − cos(π/n)) and "
        "h_n = 2 sin(π/(2n)); a half-angle formula connects them.")
def _(answer):
    f = _numeric(answer, ["h"])
    rng = np.random.default_rng(90)
    _compare(f, [(h,) for h in rng.uniform(0.01, np.sqrt(2), 6)], _lam_true, _LAM_WRONG, "h")


@ex.add("has the right order as h → 0: λ(h)/h² → 1", "⟨H_n|φ_v⟩ is integrated over the "
        "support of φ_v, of area ~ h², so it vanishes like h².")
def _(answer):
    f = _numeric(answer, ["h"])
    got = f(1e-3) / 1e-6
    if not abs(got - 1) < 1e-4:
        what = f"λ(h)/h² at h = 10⁻³ is {got:.6g}, it should tend to 1."
        raise AssertionError(_diagnose(f, [(1e-3,), (0.3,), (1.1,)], _LAM_WRONG, what))


# --------------------------------------------------------------------------------------
# polygon-hausdorff
# --------------------------------------------------------------------------------------

ex = exercise("polygon-hausdorff",
              "derive the Hausdorff distance of the unit circle and its inscribed n-gon", CHAPTER)


def _dh_true(n):
    return 1 - np.cos(np.pi / n)


_DH_WRONG = [
    (lambda n: 1 - np.cos(2 * np.pi / n), "1 − cos(2π/n): 2π/n is the angle of a whole side "
                                          "seen from the centre; the side's midpoint is half a "
                                          "step, π/n, from its ends (step: the half angle)."),
    (lambda n: np.sin(np.pi / n), "sin(π/n), half the side length: that is the distance from "
                                  "the midpoint of a side to its ends, not to the circle "
                                  "(step: the farthest point of the polygon from the circle)."),
    (lambda n: 2 * np.sin(np.pi / n), "2 sin(π/n), the side length (step: the farthest point "
                                      "of the polygon is the midpoint of a side, and its "
                                      "distance to the circle is measured radially)."),
    (lambda n: np.cos(np.pi / n), "cos(π/n), the distance of a side's midpoint from the "
                                  "centre; its distance from the circle is 1 minus that."),
    (lambda n: np.pi**2 / (2 * n * n), "π²/(2n²), the leading term only: the exact distance "
                                       "is 1 − cos(π/n) (step: do not expand the cosine)."),
    (lambda n: 0 * n, "0, the one-sided distance of the polygon's vertices (they lie on the "
                      "circle); the sides are inside (step: sup over all points of both sets)."),
]


@ex.add("the hand values n = 3, 4, 6: 1/2, 1 − 1/√2, 1 − √3/2",
        "the farthest point of the polygon from the circle is the midpoint of a side, at "
        "distance cos(π/n) from the centre.")
def _(answer):
    f = _numeric(answer, ["n"])
    _compare(f, [(3,), (4,), (6,)], _dh_true, _DH_WRONG, "n")


def _polygon_circle_distance(n, M=64):
    """d_H of the unit circle and its inscribed n-gon, measured on samples that contain
    the side midpoints and the arc midpoints (where the two sup's are attained)."""
    from scipy.spatial import cKDTree

    t = np.arange(2 * n * M) * np.pi / (n * M)
    C = np.column_stack([np.cos(t), np.sin(t)])
    P0 = np.column_stack([np.cos(2 * np.pi * np.arange(n) / n), np.sin(2 * np.pi * np.arange(n) / n)])
    s = np.arange(2 * M)[:, None, None] / (2 * M)
    P = ((1 - s) * P0[None] + s * np.roll(P0, -1, axis=0)[None]).reshape(-1, 2)
    return max(cKDTree(C).query(P)[0].max(), cKDTree(P).query(C)[0].max())


@ex.add("agrees with the measured d_H of sampled circles and polygons, n = 5, 7, 17",
        "both one-sided distances: the polygon's side midpoints are the farthest from the "
        "circle, the circle's arc midpoints the farthest from the polygon — the same pairs.")
def _(answer):
    f = _numeric(answer, ["n"])
    samples = [(5,), (7,), (17,)]
    for (n,) in samples:
        got, want = f(n), _polygon_circle_distance(n)
        if not abs(got - want) < 1e-9:
            what = f"for n = {n} the measured d_H is {want:.10f}; your answer is {got:.10f}."
            raise AssertionError(_diagnose(f, samples, _DH_WRONG, what))


@ex.add("equals 1 − cos(π/n) at random n from 3 to 10⁴",
        "cos of the half central angle π/n of a side.")
def _(answer):
    f = _numeric(answer, ["n"])
    rng = np.random.default_rng(91)
    _compare(f, [(int(n),) for n in rng.integers(3, 10_000, 6)], _dh_true, _DH_WRONG, "n")


# --------------------------------------------------------------------------------------
# lantern-area-limit
# --------------------------------------------------------------------------------------

ex = exercise("lantern-area-limit",
              "derive the limit area of the Schwarz lanterns with r = c k²", CHAPTER)


def _limit_true(c):
    return 2 * np.pi * np.sqrt(1 + np.pi**4 * c * c / 4)


_LIMIT_WRONG = [
    (lambda c: 2 * np.pi * np.sqrt(1 + np.pi**4 * c * c),
     "2π √(1 + π⁴c²): 1 − cos(π/k) ≈ π²/(2k²) has a factor ½ (step: the Taylor expansion of "
     "the cosine)."),
    (lambda c: 2 * np.pi * np.sqrt(1 + np.pi**2 * c * c / 4),
     "2π √(1 + π²c²/4): the fold height r(1 − cos(π/k)) ≈ π²c/2 carries π², so its square "
     "carries π⁴ (step: squaring the expansion)."),
    (lambda c: 2 * np.pi * (1 + np.pi**4 * c * c / 8),
     "2π(1 + π⁴c²/8), the first Taylor term of the square root; the limit is the square root "
     "itself (step: do not expand √ in c, which is not small)."),
    (lambda c: np.pi * np.sqrt(1 + np.pi**4 * c * c / 4),
     "half the truth: there are 2kr triangles, not kr (step: every band holds 2k triangles)."),
    (lambda c: 2 * np.pi + 0 * c, "2π, the area of the cylinder: the lanterns converge to it "
                                  "in Hausdorff distance, but their area does not for c > 0."),
    (lambda c: 2 * np.pi * np.sqrt(1 + np.pi**4 * c / 4),
     "2π √(1 + π⁴c/4): r/k² = c enters squared, since (r(1 − cos(π/k)))² ≈ (π²c/2)²."),
]


@ex.add("c = 0 (r/k² → 0) gives the cylinder's area 2π, c = 1 gives 2π √(1 + π⁴/4)",
        "with r = c k², the factor under the root is 1 + (r (1 − cos(π/k)))².")
def _(answer):
    f = _numeric(answer, ["c"])
    _compare(f, [(0.0,), (1.0,)], _limit_true, _LIMIT_WRONG, "c", rtol=1e-9)


@ex.add("equals the derived limit at random c in (0, 5)",
        "A(C_{r,k}) = 2kr sin(π/k) √(1/r² + (1 − cos(π/k))²); put r = c k² and let k → ∞.")
def _(answer):
    f = _numeric(answer, ["c"])
    rng = np.random.default_rng(92)
    _compare(f, [(c,) for c in rng.uniform(0.05, 5, 6)], _limit_true, _LIMIT_WRONG, "c")


@ex.add("matches ddg.lantern_area(c k², k) for k = 2000 (relative 10⁻⁵)",
        "compare with the area of actual lanterns: the limit should be reached up to O(1/k²).")
def _(answer):
    f = _numeric(answer, ["c"])
    k = 2000
    samples = [(0.25,), (1.0,), (3.0,)]
    for (c,) in samples:
        got, want = f(c), lantern_area(int(round(c * k * k)), k)
        if not abs(got - want) < 1e-5 * want:
            what = (f"for c = {c} the lantern C(r = {int(round(c * k * k))}, k = {k}) has area "
                    f"{want:.8f}; your limit is {got:.8f}.")
            raise AssertionError(_diagnose(f, samples, _LIMIT_WRONG, what))
