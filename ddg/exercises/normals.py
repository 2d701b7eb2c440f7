r"""Exercises of the chapter "Normals and local averaging".

=======================  =====================================================================
name                     the reader implements
=======================  =====================================================================
``face-normals``         ``fn(V, F) -> (m, 3)`` unit face normals (right-hand rule)
``vertex-normals-angle`` ``fn(V, F) -> (n, 3)`` angle-weighted unit vertex normals
``barycentric-areas``    ``fn(V, F) -> (n,)`` barycentric vertex areas
``mixed-areas``          ``fn(V, F) -> (n,)`` mixed (Meyer et al.) vertex areas
``signed-dihedral``      ``fn(V, F) -> (n_e,)`` signed dihedral angles, in the order of
                         ``Topology(F).edges``, 0 on boundary edges
``voronoi-corner-area``  derivation: the signed area of the Voronoi piece of corner
                         :math:`x_i`, a function ``fn(l_ij, l_ik, theta_j, theta_k)`` or a
                         sympy expression in the symbols ``l_ij, l_ik, theta_j, theta_k``
``cot-identity``         derivation: ``fn(a, b)``, the cotangent of the angle between two
                         3-vectors, :math:`a \cdot b / \lVert a \times b\rVert`
=======================  =====================================================================

The derivation exercises compare the reader's formula with the truth on random inputs
(fixed seeds) and recognise the typical wrong answers (a missing ½, swapped angles, cos
instead of cot, ...), naming the step of the derivation that went wrong.

Every check compares with a value worked out by hand or with the reference implementation
in :mod:`ddg.geometry` on generated meshes with fixed seeds, and raises ``AssertionError``
with a message that says what differed.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..geometry import (
    dihedral_angles,
    face_normals,
    surface_area,
    vertex_areas,
    vertex_normals,
)
from ..cells import corner_cell_pieces, polygon_area
from ..mesh import Topology
from ..shapes import (
    cylinder,
    genus_surface,
    grid,
    icosphere,
    tetrahedron,
    torus,
)
from ..surfaces import ExactSphere, ExactTorus
from . import exercise
from ._derivation import formula, recognise
from ._calls import call_on_copies
from ._samples import height_field as _hf
from ._samples import noisy_sphere as _noisy_sphere

__all__: list[str] = []

CHAPTER = "Normals and local averaging"


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------

def _call(fn, V, F, shape):
    """Call the reader's function on copies, check the shape and finiteness of the result."""
    out = np.asarray(call_on_copies(fn, V, F), dtype=float)
    if out.shape != shape:
        raise AssertionError(f"expected an array of shape {shape}, got {out.shape}.")
    if not np.isfinite(out).all():
        bad = np.flatnonzero(~np.isfinite(out.reshape(shape[0], -1)).all(axis=1))
        raise AssertionError(f"the result has NaN or infinite entries (rows {bad[:5].tolist()}"
                             f"{' ...' if bad.size > 5 else ''}).")
    return out


def _close(got, want, tol, what):
    err = np.abs(got - want)
    if not err.max() <= tol:
        r = int(np.unravel_index(np.argmax(err), err.shape)[0])
        raise AssertionError(f"{what}: row {r} is {np.round(got[r], 6).tolist()}, expected "
                             f"{np.round(want[r], 6).tolist()} (max error {err.max():.2e}, "
                             f"tolerance {tol:.0e}).")






_CUBE_V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
_CUBE_Q = np.array([[4, 6, 7, 5], [0, 1, 3, 2], [2, 3, 7, 6],
                    [0, 4, 5, 1], [1, 5, 7, 3], [0, 2, 6, 4]])  # ccw seen from outside


def cube(splits=(0, 0, 0, 0, 0, 0)):
    """The unit cube, each square face split along one of its two diagonals.

    ``splits[q] = 0`` cuts face ``q`` along its corners 0–2, ``1`` along 1–3; the 64
    choices are 64 triangulations of the same surface.
    """
    F = []
    for q, b in zip(_CUBE_Q, splits):
        F += ([[q[0], q[1], q[2]], [q[0], q[2], q[3]]] if b == 0
              else [[q[0], q[1], q[3]], [q[1], q[2], q[3]]])
    return _CUBE_V.copy(), np.array(F, dtype=np.int64)


def _hinge(h):
    """Two triangles sharing the edge (0, 1) on the x axis, wings raised to height ``h``.

    ``h > 0`` is a ravine (valley), ``h < 0`` a ridge; the angle between the normals is
    ``2 atan(|h|)``.
    """
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, h], [0.5, -1, h]])
    F = np.array([[0, 1, 2], [1, 0, 3]])
    return V, F


# --------------------------------------------------------------------------------------
# face-normals
# --------------------------------------------------------------------------------------

ex = exercise("face-normals", "unit face normals from the cross product", CHAPTER)

_TRI = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0]])


@ex.add("one counter-clockwise triangle in the xy-plane has normal +e_z",
        hint="n = (x_j - x_i) x (x_k - x_i) / |(x_j - x_i) x (x_k - x_i)| for F[f] = (i, j, k).")
def _(fn):
    N = _call(fn, _TRI, np.array([[0, 1, 2]]), (1, 3))
    _close(N, np.array([[0.0, 0, 1]]), 1e-12, "normal of the ccw triangle")


@ex.add("the same triangle listed clockwise has normal -e_z (right-hand rule)",
        hint="the order of the vertices in F[f] decides the sign; do not sort the indices.")
def _(fn):
    N = _call(fn, _TRI, np.array([[0, 2, 1], [2, 1, 0]]), (2, 3))
    _close(N, np.array([[0.0, 0, -1], [0.0, 0, -1]]), 1e-12, "normal of the cw triangle")


@ex.add("unit length at every scale (a height field scaled by 1e-6 and 1e6)",
        hint="divide the cross product by its own length, per face.")
def _(fn):
    V, F = _height_field(0)
    for s in (1e-6, 1.0, 1e6):
        N = _call(fn, s * V, F, (len(F), 3))
        _close(np.linalg.norm(N, axis=1)[:, None], np.ones((len(F), 1)), 1e-12,
               f"length of the normals at scale {s:g}")


@ex.add("outward on closed meshes (icosphere, torus with random diagonals)",
        hint="ddg's shapes list faces counter-clockwise seen from outside.")
def _(fn):
    V, F = icosphere(2)
    N = _call(fn, V, F, (len(F), 3))
    c = V[F].mean(axis=1)
    if not (np.einsum("fi,fi->f", N, ExactSphere().normal(c)) > 0.9).all():
        raise AssertionError("some icosphere normals point inward (or are not normals).")
    V, F = torus(n_major=16, n_minor=8, diagonal="random", seed=2)
    N = _call(fn, V, F, (len(F), 3))
    c = V[F].mean(axis=1)
    if not (np.einsum("fi,fi->f", N, ExactTorus().normal(c)) > 0.5).all():
        raise AssertionError("some torus normals point inward (or are not normals).")


@ex.add("equals ddg.face_normals on a random Delaunay height field (seed 0)",
        hint="compute one cross product per face, vectorised over all faces.")
def _(fn):
    V, F = _height_field(0)
    _close(_call(fn, V, F, (len(F), 3)), face_normals(V, F), 1e-12, "face normal")


# --------------------------------------------------------------------------------------
# vertex-normals-angle
# --------------------------------------------------------------------------------------

ex = exercise("vertex-normals-angle", "angle-weighted vertex normals", CHAPTER)


@ex.add("cube corners: (±1, ±1, ±1)/√3 for all 64 splittings of the faces",
        hint="weight each face normal by the angle of that face at the vertex, not by 1 "
             "or by the area; a split square still contributes its full 90°.")
def _(fn):
    want = (_CUBE_V - 0.5) / np.linalg.norm(_CUBE_V - 0.5, axis=1, keepdims=True)
    for splits in itertools.product((0, 1), repeat=6):
        V, F = cube(splits)
        _close(_call(fn, V, F, (8, 3)), want, 1e-12, f"cube with face splits {splits}")


@ex.add("unit length and equal to ddg.vertex_normals(V, F, 'angle') on a noisy icosphere",
        hint="θ at corner c of face f is atan2(|a × b|, a · b) for the two edges a, b "
             "leaving that corner; normalise the weighted sum at the end.")
def _(fn):
    V, F = _noisy_sphere()
    _close(_call(fn, V, F, (len(V), 3)), vertex_normals(V, F, "angle"), 1e-10,
           "vertex normal")


@ex.add("boundary vertices: an open cylinder with random diagonals and a height field",
        hint="sum only over the faces that exist; nothing special is needed at the boundary.")
def _(fn):
    for V, F in (cylinder(12, 4, diagonal="random", seed=4), _height_field(3)):
        _close(_call(fn, V, F, (len(V), 3)), vertex_normals(V, F, "angle"), 1e-10,
               "vertex normal")


@ex.add("the same normals for a torus with regular and with random diagonals",
        hint="the quads of ddg.torus are planar; only angle weights ignore how they are split.")
def _(fn):
    V, F1 = torus(n_major=12, n_minor=6, diagonal="regular")
    _, F2 = torus(n_major=12, n_minor=6, diagonal="random", seed=5)
    _close(_call(fn, V, F2, (len(V), 3)), _call(fn, V, F1, (len(V), 3)), 1e-12,
           "normal with random diagonals vs regular diagonals")


# --------------------------------------------------------------------------------------
# barycentric-areas
# --------------------------------------------------------------------------------------

ex = exercise("barycentric-areas", "barycentric vertex areas", CHAPTER)


@ex.add("one triangle of area 1/2: each vertex gets 1/6",
        hint="A_i = sum over the triangles T at i of |T| / 3.")
def _(fn):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    _close(_call(fn, V, np.array([[0, 1, 2]]), (3,))[:, None], np.full((3, 1), 1 / 6), 1e-15,
           "barycentric area")


@ex.add("the areas sum to the surface area (icosphere, open grid, genus-2 surface)",
        hint="every triangle gives a third of its area to each of its three vertices.")
def _(fn):
    for V, F in (icosphere(2), grid(5, 4, kind="jittered"), genus_surface(2, 1)):
        A = _call(fn, V, F, (len(V),))
        total = surface_area(V, F)
        if not abs(A.sum() - total) <= 1e-12 * total:
            raise AssertionError(f"sum of vertex areas {A.sum():.15g} differs from the "
                                 f"surface area {total:.15g}.")


@ex.add("equals ddg.vertex_areas(V, F, 'barycentric') on a height field and a torus",
        hint="accumulate with np.bincount(F.ravel(), weights=..., minlength=len(V)).")
def _(fn):
    for V, F in (_height_field(1), torus(n_major=10, n_minor=5, diagonal="random", seed=1)):
        _close(_call(fn, V, F, (len(V),))[:, None], vertex_areas(V, F, "barycentric")[:, None],
               1e-14, "barycentric area")


# --------------------------------------------------------------------------------------
# mixed-areas
# --------------------------------------------------------------------------------------

ex = exercise("mixed-areas", "mixed (Voronoi-safe) vertex areas of Meyer et al.", CHAPTER)


@ex.add("equilateral triangle (acute): a third of the area at each vertex",
        hint="non-obtuse triangles use the Voronoi formula "
             "(|x_i - x_k|² cot θ_j + |x_i - x_j|² cot θ_k) / 8.")
def _(fn):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    want = np.full((3, 1), np.sqrt(3) / 12)
    _close(_call(fn, V, np.array([[0, 1, 2]]), (3,))[:, None], want, 1e-15, "mixed area")


@ex.add("right triangle with legs 1: the Voronoi formula gives (1/4, 1/8, 1/8)",
        hint="a right angle is not obtuse; at the right-angle corner cot = 0.")
def _(fn):
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    _close(_call(fn, V, np.array([[0, 1, 2]]), (3,))[:, None],
           np.array([[0.25], [0.125], [0.125]]), 1e-15, "mixed area")


@ex.add("obtuse triangle of area 1: 1/2 at the obtuse corner, 1/4 at the others "
        "(in all three rotations of the face)",
        hint="if T is obtuse, add |T|/2 when the obtuse angle is at x and |T|/4 otherwise "
             "— the Voronoi formula would give a negative part here.")
def _(fn):
    V = np.array([[0.0, 0, 0], [4, 0, 0], [2, 0.5, 0]])
    for F in ([[0, 1, 2]], [[1, 2, 0]], [[2, 0, 1]]):
        _close(_call(fn, V, np.array(F), (3,))[:, None], np.array([[0.25], [0.25], [0.5]]),
               1e-15, f"mixed area for the face {F[0]}")


@ex.add("positive, summing to the area, and equal to ddg.vertex_areas(V, F, 'mixed') on a "
        "random Delaunay grid (seed 0, about half of its triangles obtuse)",
        hint="decide obtuse / non-obtuse per triangle, then per corner.")
def _(fn):
    V, F = grid(12, 12, kind="delaunay", seed=0)
    A = _call(fn, V, F, (len(V),))
    if not (A > 0).all():
        raise AssertionError(f"{int((A <= 0).sum())} vertices have a non-positive mixed area.")
    _close(A[:, None], vertex_areas(V, F, "mixed")[:, None], 1e-14, "mixed area")


@ex.add("equals ddg.vertex_areas(V, F, 'mixed') on a height field and a noisy icosphere",
        hint="in 3D use dot products and |a × b| for the cotangents: cot θ = a·b / |a × b|.")
def _(fn):
    for V, F in (_height_field(2), _noisy_sphere(3)):
        _close(_call(fn, V, F, (len(V),))[:, None], vertex_areas(V, F, "mixed")[:, None],
               1e-13, "mixed area")


# --------------------------------------------------------------------------------------
# signed-dihedral
# --------------------------------------------------------------------------------------

ex = exercise("signed-dihedral", "signed dihedral angles: ridges positive, ravines negative",
              CHAPTER)


def _edges_call(fn, V, F):
    return _call(fn, V, F, (Topology(F, len(V)).n_edges,))


@ex.add("regular tetrahedron: every edge is a ridge of 180° − arccos(1/3) ≈ 109.47°",
        hint="φ_e = angle(n_0, n_1) with the sign of (n_0 × n_1) · (x_j − x_i), where n_0 "
             "is the normal of the face that runs i → j (Topology.edge_faces[e, 0]).")
def _(fn):
    V, F = tetrahedron()
    want = np.full((6, 1), np.pi - np.arccos(1 / 3))
    _close(_edges_call(fn, V, F)[:, None], want, 1e-12, "dihedral angle")


@ex.add("a hinge: ravine (wings up) negative, ridge (wings down) positive, "
        "|φ| = 2 atan|h|, boundary edges 0",
        hint="return one value per edge of Topology(F).edges, 0 where edge_faces has -1.")
def _(fn):
    for h in (0.3, -0.3, 2.0, -2.0):
        V, F = _hinge(h)
        topo = Topology(F)
        want = np.zeros((topo.n_edges, 1))
        want[topo.interior_edges] = -np.sign(h) * 2 * np.arctan(abs(h))
        _close(_edges_call(fn, V, F)[:, None], want, 1e-12, f"hinge with h = {h}")


@ex.add("nearly flat hinges (h = 1e-9 ... 1e-5): finite and accurate to 1e-9",
        hint="arccos of a dot product slightly above 1 is NaN: clip it, or use "
             "atan2(|n_0 × n_1|, n_0 · n_1).")
def _(fn):
    for h in (1e-9, -1e-9, 1e-7, 1e-5, -1e-5):
        V, F = _hinge(h)
        topo = Topology(F)
        want = np.zeros((topo.n_edges, 1))
        want[topo.interior_edges] = -np.sign(h) * 2 * np.arctan(abs(h))
        _close(_edges_call(fn, V, F)[:, None], want, 1e-9, f"hinge with h = {h:g}")


@ex.add("genus-2 slab: 52 ridges of +90°, 8 ravines of −90°, 90 flat edges",
        hint="the sign must not depend on which endpoint of the edge is called i.")
def _(fn):
    V, F = genus_surface(2, 0)
    phi = _edges_call(fn, V, F)
    got = [int(np.sum(np.isclose(phi, a, atol=1e-9))) for a in (np.pi / 2, -np.pi / 2, 0.0)]
    if got != [52, 8, 90]:
        raise AssertionError(f"found {got[0]} edges of +90°, {got[1]} of −90° and {got[2]} of 0°, "
                             "expected 52, 8 and 90.")


@ex.add("equals ddg.dihedral_angles(V, F, signed=True) on the smooth genus-2 surface and a "
        "height field",
        hint="order the result like Topology(F).edges.")
def _(fn):
    for V, F in (genus_surface(2, 2), _height_field(4)):
        _close(_edges_call(fn, V, F)[:, None], dihedral_angles(V, F, signed=True)[:, None],
               1e-10, "signed dihedral angle")


# --------------------------------------------------------------------------------------
# derivation exercises: the reader's answer is a formula (function or sympy expression)
# --------------------------------------------------------------------------------------

def _values(fn, *columns):
    """``fn`` applied row by row to the columns (scalars in, one float out per row)."""
    out = np.array([float(np.asarray(fn(*row), dtype=float)) for row in zip(*columns)])
    if not np.isfinite(out).all():
        raise AssertionError("the formula gives NaN or infinite values for some inputs.")
    return out


def _random_triangles(seed, k, obtuse=None):
    """``k`` random planar triangles (x_i, x_j, x_k), shape (k, 3, 3), counter-clockwise.

    ``obtuse=None``: any; ``"acute"``: all angles below 90°; ``"j"``/``"k"``/``"i"``: obtuse
    at that corner.
    """
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < k:
        P = np.column_stack([rng.uniform(-1, 1, (3, 2)), np.zeros(3)])
        if np.cross(P[1] - P[0], P[2] - P[0])[2] < 0:
            P = P[[0, 2, 1]]
        th = _angles(P)
        if th.min() < np.radians(8):                     # keep the inputs well conditioned
            continue
        want = {"acute": th.max() < np.radians(85), "i": th[0] > np.radians(95),
                "j": th[1] > np.radians(95), "k": th[2] > np.radians(95), None: True}[obtuse]
        if want:
            out.append(P)
    return np.array(out)


def _angles(P):
    a, b = np.roll(P, -1, axis=0) - P, np.roll(P, -2, axis=0) - P
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ci,ci->c", a, b))


def _voronoi_inputs(T):
    """``(l_ij, l_ik, theta_j, theta_k)`` for triangles ``T`` of shape (k, 3, 3)."""
    th = np.array([_angles(P) for P in T])
    return (np.linalg.norm(T[:, 1] - T[:, 0], axis=1), np.linalg.norm(T[:, 2] - T[:, 0], axis=1),
            th[:, 1], th[:, 2])


def _voronoi_truth_and_wrongs(l_ij, l_ik, t_j, t_k):
    cot_j, cot_k = 1 / np.tan(t_j), 1 / np.tan(t_k)
    want = (l_ik**2 * cot_j + l_ij**2 * cot_k) / 8
    wrongs = [
        ((l_ij**2 * cot_j + l_ik**2 * cot_k) / 8,
         "the angles are swapped. The right triangle (x_i, m_ij, c) over the edge x_i x_j has "
         "the angle θ_k (opposite that edge) at the circumcentre c, so |x_i − x_j|² goes with "
         "cot θ_k, and |x_i − x_k|² with cot θ_j."),
        (2 * want, "your value is twice the area: a factor ½ is missing. Each of the two right "
                   "triangles has legs ½|x_i − x_j| and ½|x_i − x_j| cot θ_k, so its area is "
                   "½ · ½ℓ · ½ℓ cot θ = ⅛ ℓ² cot θ."),
        (4 * want, "your value is four times the area: both legs of the right triangle are "
                   "halves (the edge midpoint m_ij halves the edge, and the height is ½ℓ cot θ)."),
        (want / 2, "your value is half the area: the piece consists of two right triangles "
                   "with areas ⅛ℓ² cot θ each, not ⅟₁₆."),
        ((l_ik * cot_j + l_ij * cot_k) / 8,
         "the edge lengths must be squared: both legs of the right triangle grow with the edge."),
        ((l_ik**2 * np.tan(t_j) + l_ij**2 * np.tan(t_k)) / 8,
         "tan instead of cot: the leg from m_ij to the circumcentre is ½ℓ cot θ_k (the angle "
         "at c is θ_k, and the leg along the edge is the opposite side)."),
        ((l_ik**2 * np.cos(t_j) + l_ij**2 * np.cos(t_k)) / 8,
         "cos instead of cot: the leg from m_ij to c is ½ℓ · cos θ / sin θ."),
        (np.maximum(want, 0), "the area of the piece is *signed*: when the triangle is obtuse "
                              "at x_j or x_k the circumcentre lies outside and the piece's area "
                              "is negative; do not clamp it."),
        (np.abs(want), "the area of the piece is *signed*: do not take absolute values."),
    ]
    return want, wrongs


ex = exercise("voronoi-corner-area", "derive the area of the Voronoi piece of a triangle corner",
              CHAPTER)
_VOR_NAMES = ("l_ij", "l_ik", "theta_j", "theta_k")


def _voronoi_check(fn, T, what):
    fn = formula(fn, _VOR_NAMES)
    cols = _voronoi_inputs(T)
    got = _values(fn, *cols)
    want, wrongs = _voronoi_truth_and_wrongs(*cols)
    # the truth itself, independently: the shoelace area of the drawn piece
    F = np.arange(3 * len(T)).reshape(-1, 3)
    pieces = corner_cell_pieces(T.reshape(-1, 3), F, "voronoi")[:, 0]
    shoelace = np.array([polygon_area(q) for q in pieces])
    assert np.allclose(want, shoelace, rtol=1e-10, atol=1e-14)
    recognise(got, want, wrongs, what)


@ex.add("40 random acute triangles: the area of (x_i, m_ij, c_T, m_ik), measured by the "
        "shoelace formula",
        hint="cut the piece along x_i c_T into two right triangles (right angles at the edge "
             "midpoints) and use the inscribed angle theorem for the angle at c_T.")
def _(fn):
    _voronoi_check(fn, _random_triangles(11, 40, "acute"), "acute triangles")


@ex.add("30 random triangles obtuse at x_j or at x_k: the signed area (negative when the "
        "circumcentre lies beyond the edge x_i x_j or x_i x_k)",
        hint="the signed distance from m_ij to c_T is ½|x_i − x_j| cot θ_k also when θ_k > 90°.")
def _(fn):
    T = np.concatenate([_random_triangles(12, 15, "j"), _random_triangles(13, 15, "k")])
    _voronoi_check(fn, T, "triangles obtuse at x_j or x_k")


@ex.add("the three pieces of 30 random triangles (any shape) add up to the triangle's area",
        hint="call your formula once per corner with the cyclic relabelling (i, j, k) → "
             "(j, k, i) → (k, i, j); the circumcentre is shared by the three pieces.")
def _(fn):
    fn = formula(fn, _VOR_NAMES)
    T = _random_triangles(14, 30)
    total = np.zeros(len(T))
    for shift in range(3):
        total += _values(fn, *_voronoi_inputs(np.roll(T, -shift, axis=1)))
    area = 0.5 * np.linalg.norm(np.cross(T[:, 1] - T[:, 0], T[:, 2] - T[:, 0]), axis=1)
    wrongs = [(2 * area, "the pieces add up to twice the area: a factor ½ is missing (each right "
                         "triangle has area ½ · ½ℓ · ½ℓ cot θ)."),
              (area / 2, "the pieces add up to half the area: a factor 2 too much in the "
                         "denominator (⅛, not ⅟₁₆).")]
    recognise(total, area, wrongs, "sum of the three pieces")


# --------------------------------------------------------------------------------------
# cot-identity
# --------------------------------------------------------------------------------------

ex = exercise("cot-identity", "derive cot θ = a·b / |a × b| for the angle between two vectors",
              CHAPTER)


def _cot_values(fn, A, B):
    out = []
    for a, b in zip(A, B):
        v = np.asarray(fn(a.copy(), b.copy()), dtype=float)
        if v.shape not in ((), (1,)):
            raise AssertionError(f"return one number per pair of vectors, got shape {v.shape}.")
        out.append(float(v.reshape(())))
    out = np.array(out)
    if not np.isfinite(out).all():
        raise AssertionError("the formula gives NaN or infinite values for some inputs.")
    return out


def _cot_wrongs(A, B):
    dot = np.einsum("ki,ki->k", A, B)
    cross = np.linalg.norm(np.cross(A, B), axis=1)
    na, nb = np.linalg.norm(A, axis=1), np.linalg.norm(B, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return dot / cross, _cot_wrong_list(dot, cross, na, nb)


def _cot_wrong_list(dot, cross, na, nb):
    return [
        (dot / (na * nb), "this is cos θ. Divide it by sin θ = |a × b| / (|a| |b|); the norms "
                          "|a| |b| cancel and leave a·b / |a × b|."),
        (cross / dot, "this is tan θ = sin θ / cos θ; the cotangent is its inverse."),
        (dot / cross**2, "the cross product is squared: sin θ = |a × b| / (|a||b|), so "
                         "cos θ / sin θ = (a·b / |a||b|) · (|a||b| / |a × b|) = a·b / |a × b|."),
        (dot / (cross * na * nb), "extra factor 1/(|a||b|): the norms in cos θ and sin θ cancel."),
        (np.abs(dot) / cross, "the sign got lost: for an obtuse angle cot θ < 0 (a·b < 0)."),
        (-dot / cross, "wrong sign: cot θ > 0 for acute angles, where a·b > 0."),
    ]


@ex.add("40 random pairs of 3-vectors: equals cos θ / sin θ of the angle between them",
        hint="cos θ = a·b / (|a||b|) and sin θ = |a × b| / (|a||b|) for θ ∈ (0, π).")
def _(fn):
    rng = np.random.default_rng(21)
    A, B = rng.standard_normal((40, 3)), rng.standard_normal((40, 3))
    want, wrongs = _cot_wrongs(A, B)
    theta = np.arccos(np.einsum("ki,ki->k", A, B)
                      / (np.linalg.norm(A, axis=1) * np.linalg.norm(B, axis=1)))
    assert np.allclose(want, 1 / np.tan(theta))
    recognise(_cot_values(fn, A, B), want, wrongs, "random vectors")


@ex.add("right angle gives 0, obtuse angles negative values; independent of the lengths "
        "(a → 3a, b → b/5)",
        hint="cot θ depends only on the angle; keep the sign of a·b.")
def _(fn):
    rng = np.random.default_rng(22)
    A = rng.standard_normal((20, 3))
    B = np.cross(A, rng.standard_normal((20, 3)))                     # a ⟂ b
    B[10:] -= 0.7 * A[10:] * (np.linalg.norm(B[10:], axis=1) / np.linalg.norm(A[10:], axis=1))[:, None]
    want, wrongs = _cot_wrongs(A, B)
    recognise(_cot_values(fn, A, B), want, wrongs, "right and obtuse angles")
    recognise(_cot_values(fn, 3 * A, B / 5), want, wrongs, "the vectors rescaled")


@ex.add("nearly parallel and nearly opposite vectors (θ = 1e-7 and π − 1e-7): accurate to 1e-9 "
        "relative",
        hint="avoid arccos: near θ = 0 it loses half of the digits. The identity needs only a "
             "dot product and the length of a cross product.")
def _(fn):
    rng = np.random.default_rng(23)
    A = rng.standard_normal((10, 3))
    P = np.cross(A, rng.standard_normal((10, 3)))
    P *= (np.linalg.norm(A, axis=1) / np.linalg.norm(P, axis=1))[:, None]
    t = np.array([1e-7, -1e-7] * 5)[:, None]
    B = np.where(t > 0, 1.0, -1.0) * A * np.cos(np.abs(t)) + np.sin(np.abs(t)) * P
    want = np.einsum("ki,ki->k", A, B) / np.linalg.norm(np.cross(A, B), axis=1)
    got = _cot_values(fn, A, B)
    err = np.abs(got - want) / np.abs(want)
    if not err.max() <= 1e-9:
        r = int(np.argmax(err))
        raise AssertionError(f"for an angle of {'1e-7' if want[r] > 0 else 'π − 1e-7'} you give "
                             f"{got[r]:.10g}, expected {want[r]:.10g} (relative error "
                             f"{err.max():.1e}).")


def _height_field(seed=0, n=10, amplitude=0.3):
    """A delaunay grid lifted to random heights (see :func:`ddg.exercises._samples.height_field`)."""
    return _hf(seed, n, amplitude, kind="delaunay")
