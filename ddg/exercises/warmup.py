"""Warm-up exercises of the chapter "How to use this book".

==================  ==========================================================================
name                the reader implements
==================  ==========================================================================
``count-elements``  ``fn(F) -> (n_V, n_E, n_F)``: the numbers of vertices, edges and faces
``mesh-area``       ``fn(V, F) -> float``: the total area, the sum of ``½‖(x_j − x_i) × (x_k − x_i)‖``
``edge-lengths``    ``fn(V, F) -> (n_e,)``: the length of every edge, once per edge, in the order
                    of ``Topology(F).edges``
==================  ==========================================================================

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
from .conventions import _call_vf, _close

__all__: list[str] = []

CHAPTER = "How to use this book"


def _height_field(seed=0, n=8, amplitude=0.3):
    V, F = grid(n, n, kind="delaunay", seed=seed)
    V = V.copy()
    V[:, 2] = amplitude * np.random.default_rng(seed + 100).standard_normal(len(V)) / n
    return V, F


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
