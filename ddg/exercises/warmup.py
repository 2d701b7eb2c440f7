"""Warm-up exercises of the chapter "How to use this book".

====================  ==========================================================================
name                  the reader implements
====================  ==========================================================================
``count-elements``    ``fn(F) -> (n_V, n_E, n_F)``: the numbers of vertices, edges and faces
``mesh-area``         ``fn(V, F) -> float``: the total area, the sum of ``½‖(x_j − x_i) × (x_k − x_i)‖``
``edge-lengths``      ``fn(V, F) -> (n_e,)``: the length of every edge, once per edge, in the order
                      of ``Topology(F).edges``
``heron-area``        derivation: the area of a triangle from its edge lengths, a function of
                      ``(a, b, c)`` or a sympy expression in ``a, b, c``
``corner-cotangent``  derivation: ``fn(u, v) -> float``, the cotangent of the angle between
                      two vectors from their dot and cross products
====================  ==========================================================================

The chapter's fourth exercise is ``face-normals`` of the chapter "Normals and local averaging".
Every check compares with a value worked out by hand or with ``ddg``'s own implementation
(:class:`ddg.Topology`, :func:`ddg.surface_area`, :func:`ddg.edge_lengths`).
"""

from __future__ import annotations

import itertools

import numpy as np

from ..geometry import edge_lengths, surface_area
from ..mesh import Topology
from ..shapes import cylinder, genus_surface, grid, icosphere, tetrahedron, torus
from . import exercise
from ._calls import call_on_copies
from ._samples import height_field as _hf
from .conventions import _call_vf, _close, _compare_derived, _derived

__all__: list[str] = []

CHAPTER = "How to use this book"


def _height_field(seed=0, n=8, amplitude=0.3):
    """A delaunay grid lifted to random heights (see :func:`ddg.exercises._samples.height_field`)."""
    return _hf(seed, n, amplitude, kind="delaunay")


# --------------------------------------------------------------------------------------
# count-elements
# --------------------------------------------------------------------------------------

ex = exercise("count-elements", "numbers of vertices, edges and faces (V, E, F) from F", CHAPTER)

_COUNT_HINT = ("n_F = len(F); the vertices are the distinct indices in F; every undirected edge "
               "counts once: sort the two indices of each of the 3m edges and count the unique "
               "rows.")


def _call_count(fn, F):
    out = call_on_copies(fn, F)
    try:
        out = tuple(out)
    except TypeError:
        raise AssertionError(f"return a triple (n_V, n_E, n_F), got {type(out).__name__}.") from None
    if len(out) != 3:
        raise AssertionError(f"return a triple (n_V, n_E, n_F), got {len(out)} values.")
    if not all(np.ndim(x) == 0 and float(x) == int(x) for x in out):
        raise AssertionError(f"the three counts must be integers, got {out!r}.")
    return tuple(int(x) for x in out)


def _expect_counts(fn, F, want, what):
    got = _call_count(fn, F)
    if got != tuple(want):
        raise AssertionError(f"{what}: (n_V, n_E, n_F) = {got}, expected {tuple(want)}.")


def _ddg_counts(F):
    t = Topology(F)
    return t.n_vertices, t.n_edges, t.n_faces


@ex.add("one triangle: (3, 3, 1); the tetrahedron: (4, 6, 4)", hint=_COUNT_HINT)
def _(fn):
    _expect_counts(fn, np.array([[0, 1, 2]]), (3, 3, 1), "one triangle")
    _expect_counts(fn, tetrahedron()[1], (4, 6, 4), "tetrahedron")


@ex.add("closed surfaces: icosphere (162, 480, 320), V − E + F = 2; a torus, V − E + F = 0",
        hint="on a closed surface every edge has two faces, so E = 3F/2.")
def _(fn):
    _expect_counts(fn, icosphere(2)[1], (162, 480, 320), "icosphere(2)")
    F = torus(n_major=10, n_minor=6, diagonal="random", seed=1)[1]
    _expect_counts(fn, F, _ddg_counts(F), "torus")


@ex.add("open surfaces: a grid and a cylinder (boundary edges have one face, still one edge)",
        hint="do not divide 3m by 2: that counts boundary edges as half edges.")
def _(fn):
    for name, F in (("4 x 3 grid", grid(4, 3)[1]), ("cylinder", cylinder(8, 3)[1])):
        _expect_counts(fn, F, _ddg_counts(F), name)


@ex.add("vertices are the indices F uses: a tetrahedron on the vertices 0, 2, 5, 7 has 4",
        hint="count np.unique(F), not F.max() + 1: a vertex no face uses is not part of the "
             "surface.")
def _(fn):
    F = np.array([0, 2, 5, 7])[tetrahedron()[1]]
    _expect_counts(fn, F, (4, 6, 4), "tetrahedron with vertex labels 0, 2, 5, 7")


# --------------------------------------------------------------------------------------
# mesh-area
# --------------------------------------------------------------------------------------

ex = exercise("mesh-area", "total surface area, the sum of ½‖(x_j − x_i) × (x_k − x_i)‖",
              CHAPTER)

_AREA_HINT = "A = Σ_T ½ ‖(x_j − x_i) × (x_k − x_i)‖ over the triangles T = (i, j, k)."


def _call_area(fn, V, F, what):
    out = call_on_copies(fn, V, F)
    if np.ndim(out) != 0:
        raise AssertionError(f"{what}: return one number, got an array of shape {np.shape(out)}.")
    try:
        a = float(out)
    except (TypeError, ValueError):
        raise AssertionError(f"{what}: return a number, got {type(out).__name__}.") from None
    if not np.isfinite(a):
        raise AssertionError(f"{what}: the area is {a}.")
    return a


def _expect_area(fn, V, F, want, what, rtol=1e-12):
    got = _call_area(fn, V, F, what)
    if not abs(got - want) <= rtol * abs(want):
        raise AssertionError(f"{what}: area {got:.12g}, expected {want:.12g}.")


_CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
_CUBE_Q = np.array([[4, 6, 7, 5], [0, 1, 3, 2], [2, 3, 7, 6],
                    [0, 4, 5, 1], [1, 5, 7, 3], [0, 2, 6, 4]])


def _cube(splits):
    F = []
    for q, b in zip(_CUBE_Q, splits):
        F += ([[q[0], q[1], q[2]], [q[0], q[2], q[3]]] if b == 0
              else [[q[0], q[1], q[3]], [q[1], q[2], q[3]]])
    return _CUBE_V.copy(), np.array(F, dtype=np.int64)


@ex.add("one triangle with legs 2 and 1: area 1, whether listed counter-clockwise or clockwise",
        hint="the area is the length of the cross product divided by 2; it is never negative.")
def _(fn):
    V = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])
    _expect_area(fn, V, np.array([[0, 1, 2]]), 1.0, "counter-clockwise triangle")
    _expect_area(fn, V, np.array([[0, 2, 1]]), 1.0, "clockwise triangle")


@ex.add("the unit cube has area 6 for all 64 ways of splitting its squares",
        hint="add the lengths of the cross products, not the cross products themselves (their "
             "sum, the vector area, is 0 on a closed surface).")
def _(fn):
    for splits in itertools.product((0, 1), repeat=6):
        V, F = _cube(splits)
        _expect_area(fn, V, F, 6.0, f"cube with face splits {splits}")


@ex.add("rotating and translating a height field does not change its area",
        hint="use the full 3D cross product, not only its z component (the projected area).")
def _(fn):
    V, F = _height_field(1)
    want = surface_area(V, F)
    c, s = np.cos(0.7), np.sin(0.7)
    R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    _expect_area(fn, V @ R.T + [3.0, -2.0, 5.0], F, want, "rotated and translated height field",
                 rtol=1e-11)


@ex.add("equals ddg.surface_area on a height field, an icosphere (just below 4π) and the "
        "genus-2 surface",
        hint="vectorise: V[F] has shape (m, 3, 3), the corners of every triangle.")
def _(fn):
    for name, (V, F) in (("height field", _height_field(0)), ("icosphere", icosphere(3)),
                         ("genus-2 surface", genus_surface(2, 1))):
        _expect_area(fn, V, F, surface_area(V, F), name)


# --------------------------------------------------------------------------------------
# edge-lengths
# --------------------------------------------------------------------------------------

ex = exercise("edge-lengths", "the length of every edge, once per edge, in ddg's edge order",
              CHAPTER)

_LEN_HINT = ("take the edges of Topology(F).edges, rows (i, j) with i < j sorted by (i, j), "
             "and return ‖x_j − x_i‖ for each.")


def _call_len(fn, V, F):
    return _call_vf(fn, V, F, (Topology(F, len(V)).n_edges,), "edge lengths")


@ex.add("the 3-4-5 triangle: edges (0, 1), (0, 2), (1, 2) have lengths 3, 4, 5 (for F listed "
        "either way round)",
        hint=_LEN_HINT)
def _(fn):
    V = np.array([[0.0, 0, 0], [3, 0, 0], [0, 4, 0]])
    for F in ([[0, 1, 2]], [[2, 1, 0]]):
        _close(_call_len(fn, V, np.array(F)), np.array([3.0, 4, 5]), 1e-14,
               f"edge length for the face {F[0]}")


@ex.add("every edge once: the regular tetrahedron has 6 edges of length √(8/3)",
        hint="the 3m halfedges give every interior edge twice; keep one row per undirected edge.")
def _(fn):
    V, F = tetrahedron()
    _close(_call_len(fn, V, F), np.full(6, np.sqrt(8 / 3)), 1e-14, "edge length")


@ex.add("equals ddg.edge_lengths on a height field and a torus with random diagonals, faces "
        "shuffled",
        hint="the order of the edges depends on the vertex indices only, not on the order of "
             "the faces.")
def _(fn):
    rng = np.random.default_rng(3)
    for name, (V, F) in (("height field", _height_field(2)),
                         ("torus", torus(n_major=9, n_minor=5, diagonal="random", seed=2))):
        F = F[rng.permutation(len(F))]
        _close(_call_len(fn, V, F), edge_lengths(V, F), 1e-13, f"edge length on the {name}")


# --------------------------------------------------------------------------------------
# heron-area (derivation)
# --------------------------------------------------------------------------------------

ex = exercise("heron-area", "derivation: the area of a triangle from its edge lengths a, b, c",
              CHAPTER)

_HERON_HINT = ("A = ½ ab sin γ with cos γ = (a² + b² − c²)/(2ab) (law of cosines); "
               "sin² γ = 1 − cos² γ factors into (a+b+c)(−a+b+c)(a−b+c)(a+b−c)/(4a²b²).")


def _heron_product(a, b, c):
    return (a + b + c) * (-a + b + c) * (a - b + c) * (a + b - c)


def _heron(a, b, c):
    return 0.25 * np.sqrt(max(_heron_product(a, b, c), 0.0))


def _perimeter_s(a, b, c):
    s = a + b + c
    return np.sqrt(s * (s - a) * (s - b) * (s - c))


_HERON_WRONG = [
    (lambda a, b, c: _heron(a, b, c) ** 2, "That is A²: the square root at the end is missing "
                                           "(16 A² is the product of the four factors)."),
    (lambda a, b, c: 4 * _heron(a, b, c), "That is 4A: 16 A² equals the product of the four "
                                          "factors, so A = ¼ √(…) — the ¼ is missing."),
    (lambda a, b, c: 2 * _heron(a, b, c), "That is 2A: the area of a triangle is ½ ab sin γ — "
                                          "the ½ is missing."),
    (_perimeter_s, "Heron's s is the semi-perimeter (a + b + c)/2, not the perimeter."),
    (lambda a, b, c: 0.5 * a * b, "½ ab is the area only when the angle between a and b is a "
                                  "right angle: multiply by sin γ, from the law of cosines."),
]


def _heron_fn(answer):
    return _derived(answer, ["a", "b", "c"])


def _lengths(P):
    return tuple(float(np.linalg.norm(P[i] - P[j])) for i, j in ((1, 2), (2, 0), (0, 1)))


@ex.add("worked examples: the 3-4-5 triangle has area 6, the 5-5-6 triangle 12, the "
        "equilateral triangle of side 1 has √3/4", hint=_HERON_HINT)
def _(fn):
    fn = _heron_fn(fn)
    _compare_derived(fn, [(3.0, 4.0, 5.0), (5.0, 5.0, 6.0), (1.0, 1.0, 1.0)], _heron,
                     _HERON_WRONG, "worked example")


@ex.add("30 random triangles (seed 21): equals ½‖(x_j − x_i) × (x_k − x_i)‖", hint=_HERON_HINT)
def _(fn):
    fn = _heron_fn(fn)
    rng = np.random.default_rng(21)
    inputs, areas = [], []
    for _ in range(30):
        P = rng.standard_normal((3, 3)) * rng.uniform(0.1, 5)
        inputs.append(_lengths(P))
        areas.append(0.5 * np.linalg.norm(np.cross(P[1] - P[0], P[2] - P[0])))
    table = dict(zip(inputs, areas))
    _compare_derived(fn, inputs, lambda a, b, c: table[(a, b, c)], _HERON_WRONG,
                     "random triangle", rtol=1e-8)


@ex.add("degenerate triangles (1, 2, 3) and (2, 2, 4), whose corners lie on a line: area 0",
        hint="when c = a + b the factor (a + b − c) is zero; the area must be 0, not NaN.")
def _(fn):
    fn = _heron_fn(fn)
    _compare_derived(fn, [(1.0, 2.0, 3.0), (2.0, 2.0, 4.0), (3.0, 1.0, 2.0)], _heron,
                     _HERON_WRONG, "degenerate triangle")


@ex.add("symmetric in a, b, c and quadratic in the lengths: A(ta, tb, tc) = t² A(a, b, c)",
        hint="the area cannot depend on which edge is called a; doubling all lengths "
             "multiplies it by 4.")
def _(fn):
    fn = _heron_fn(fn)
    base = (2.0, 3.0, 4.0)
    inputs = [tuple(t * base[p] for p in perm) for t in (1.0, 2.5)
              for perm in itertools.permutations(range(3))]
    _compare_derived(fn, inputs, _heron, _HERON_WRONG, "permuted and scaled 2-3-4 triangle",
                     rtol=1e-10)


# --------------------------------------------------------------------------------------
# corner-cotangent (derivation)
# --------------------------------------------------------------------------------------

ex = exercise("corner-cotangent", "derivation: cot θ of the angle between two vectors, from "
              "their dot and cross products", CHAPTER)

_COT_HINT = ("u · v = ‖u‖‖v‖ cos θ and ‖u × v‖ = ‖u‖‖v‖ sin θ (θ in [0, π], so sin θ ≥ 0); "
             "divide the two: the lengths cancel.")


def _cot(u, v):
    return (u @ v) / np.linalg.norm(np.cross(u, v))


def _cot_via_angle(u, v):
    t = np.arccos(np.clip(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)), -1, 1))
    return np.cos(t) / np.sin(t)


_COT_WRONG = [
    (lambda u, v: u @ v / (np.linalg.norm(u) * np.linalg.norm(v)),
     "That is cos θ: divide by sin θ = ‖u × v‖/(‖u‖‖v‖) as well."),
    (lambda u, v: np.linalg.norm(np.cross(u, v)) / (u @ v),
     "That is tan θ, the reciprocal of cot θ."),
    (lambda u, v: abs(u @ v) / np.linalg.norm(np.cross(u, v)),
     "An obtuse angle has a negative cotangent: keep the sign of u · v."),
    (lambda u, v: -_cot(u, v), "The sign is reversed: cot θ > 0 for an acute angle."),
    (lambda u, v: (u @ v) / np.linalg.norm(np.cross(u, v)) ** 2,
     "Divide by the length ‖u × v‖, not by its square: the result must not change when u "
     "or v is scaled."),
    (_cot_via_angle, "Going through θ = arccos(…) loses digits at small angles (cos θ is "
                     "within 1e-12 of 1): (u · v)/‖u × v‖ needs no angle at all."),
]


def _rotated(theta, seed, lengths=(1.0, 1.0)):
    """Two vectors of the given lengths at the angle theta, in a random plane of R³."""
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    u = lengths[0] * Q[:, 0]
    v = lengths[1] * (np.cos(theta) * Q[:, 0] + np.sin(theta) * Q[:, 1])
    return u, v


def _call_cot(fn):
    return lambda u, v: call_on_copies(fn, u, v)


@ex.add("worked examples: cot 90° = 0, cot 45° = 1, cot 60° = 1/√3, cot 120° = −1/√3",
        hint=_COT_HINT)
def _(fn):
    fn = _call_cot(fn)
    inputs = [(np.array([1.0, 0, 0]), np.array([0.0, 2, 0])),
              (np.array([1.0, 0, 0]), np.array([1.0, 1, 0])),
              (np.array([2.0, 0, 0]), np.array([1.0, np.sqrt(3), 0])),
              (np.array([0.0, 0, 1]), np.array([0.0, np.sqrt(3), -1]))]
    _compare_derived(fn, inputs, _cot, _COT_WRONG, "worked example", rtol=1e-12, atol=1e-15)


@ex.add("20 random pairs of vectors in R³ (seed 22), acute and obtuse angles, any lengths",
        hint=_COT_HINT)
def _(fn):
    fn = _call_cot(fn)
    rng = np.random.default_rng(22)
    inputs = [(rng.standard_normal(3) * rng.uniform(0.1, 10),
               rng.standard_normal(3) * rng.uniform(0.1, 10)) for _ in range(20)]
    _compare_derived(fn, inputs, _cot, _COT_WRONG, "random pair", rtol=1e-10)


@ex.add("scaling u and v does not change the angle: the 40° corner with |u|, |v| from 0.01 "
        "to 100", hint="the lengths of u and v cancel in cot θ.")
def _(fn):
    fn = _call_cot(fn)
    inputs = [_rotated(np.radians(40), 23, (s, t)) for s in (0.01, 1.0, 100.0)
              for t in (0.1, 7.0)]
    _compare_derived(fn, inputs, _cot, _COT_WRONG, "scaled 40° corner", rtol=1e-10)


@ex.add("needle corners, θ = 1e-5 and 1e-7 (and π minus them): full relative accuracy",
        hint="do not compute θ itself; (u · v)/‖u × v‖ is accurate at any angle.")
def _(fn):
    fn = _call_cot(fn)
    inputs = [_rotated(t, 24 + k) for k, t in enumerate((1e-5, 1e-7, np.pi - 1e-5))]
    _compare_derived(fn, inputs, _cot, _COT_WRONG, "needle corner", rtol=1e-6, atol=0.0)
