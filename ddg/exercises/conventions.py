"""Exercises of the chapter "Notation and conventions".

================================  ===============================================================
name                              the reader implements
================================  ===============================================================
``halfedge-endpoints``            ``fn(F, h) -> (origin, tip)``: the endpoints of the halfedges
                                  ``h = 3 f + c`` (opposite corner ``c``)
``edge-flaps``                    ``fn(F) -> (n_e, 4) int array``: the flaps ``(i, j, k, l)`` in
                                  the order of ``Topology(F).edges``, ``-1`` for a missing face
``consistent-orientation``        ``fn(F) -> bool``: does every interior edge have its two faces
                                  traversing it in opposite directions?
``pointwise-gaussian-curvature``  ``fn(V, F) -> (n,)``: the angle defect divided by the mixed
                                  vertex area
``dihedral-theta``                derivation: lecture 004's bending angle ``Θ_E`` as a function
                                  (or sympy expression) of the signed dihedral angle ``φ_e``
``signed-dihedral-angle``         derivation: ``fn(n0, n1, e) -> float``, the signed dihedral
                                  angle from the two unit normals and the edge vector
================================  ===============================================================

Every check compares with a value worked out by hand or with ``ddg``'s own implementation
(:class:`ddg.Topology`, :func:`ddg.inspect_mesh`, :func:`ddg.gaussian_curvature`) on
generated meshes with fixed seeds, and raises ``AssertionError`` with a message that says
what differed. The derivation exercises compare the reader's formula with the truth on random
inputs and recognise the typical wrong answers (the interior angle π − φ_e, a lost sign, arccos
instead of atan2, ...), naming the step that went wrong.
"""

from __future__ import annotations

import numpy as np

from ..curvature import gaussian_curvature
from ..geometry import dihedral_angles, face_normals
from ..mesh import Topology
from ..shapes import (
    cylinder,
    genus_surface,
    grid,
    icosphere,
    octahedron,
    tetrahedron,
    torus,
)
from . import exercise
from ._derivation import formula, recognise
from ._calls import call_on_copies

__all__: list[str] = []

CHAPTER = "Notation and conventions"


# --------------------------------------------------------------------------------------
# helpers (also used by :mod:`ddg.exercises.warmup`)
# --------------------------------------------------------------------------------------

def _as_array(out, shape, what, integer=False):
    """The reader's result as an array of the expected shape (finite floats or integers)."""
    a = np.asarray(out)
    if a.shape != shape:
        raise AssertionError(f"{what}: expected an array of shape {shape}, got {a.shape}.")
    if integer:
        if a.size and not np.issubdtype(a.dtype, np.integer):
            if np.issubdtype(a.dtype, np.floating) and np.all(a == np.round(a)):
                return a.astype(np.int64)
            raise AssertionError(f"{what} must hold integers, got dtype {a.dtype}.")
        return a.astype(np.int64)
    try:
        a = a.astype(float)
    except (TypeError, ValueError):
        raise AssertionError(f"{what} must hold numbers, got dtype {a.dtype}.") from None
    if not np.isfinite(a).all():
        bad = np.flatnonzero(~np.isfinite(a.reshape(shape[0], -1)).all(axis=1)) if a.ndim else []
        raise AssertionError(f"{what} has NaN or infinite entries (rows {list(bad[:5])}).")
    return a


def _call_vf(fn, V, F, shape, what):
    """Call ``fn(V, F)`` on copies; check the input is unchanged and the result's shape."""
    out = call_on_copies(fn, V, F)
    return _as_array(out, shape, what)


def _close(got, want, tol, what, rel=False):
    got, want = np.atleast_1d(got), np.atleast_1d(want)
    err = np.abs(got - want)
    if rel:
        err = err / np.maximum(np.abs(want), 1.0)  # relative above 1, absolute below
    if not err.max() <= tol:
        r = int(np.unravel_index(np.argmax(err), err.shape)[0])
        raise AssertionError(f"{what}: entry {r} is {np.round(got[r], 8).tolist()}, expected "
                             f"{np.round(want[r], 8).tolist()} (max {'relative ' if rel else ''}"
                             f"error {err.max():.2e}, tolerance {tol:.0e}).")


def _hinge(h=0.3):
    """Two triangles sharing the edge (0, 1): faces (0, 1, 2) and (1, 0, 3)."""
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, h], [0.5, -1, h]])
    F = np.array([[0, 1, 2], [1, 0, 3]], dtype=np.int64)
    return V, F


def _flip(F, faces):
    """``F`` with the faces ``faces`` listed in the opposite order."""
    F = F.copy()
    F[faces] = F[faces][:, [0, 2, 1]]
    return F


def _mobius(n=12):
    """Face array of a Möbius strip: n quads, two triangles each, the last one glued twisted."""
    top = list(range(n)) + [n]          # t_n := b_0
    bot = list(range(n, 2 * n)) + [0]   # b_n := t_0
    F = []
    for k in range(n):
        t0, b0, t1, b1 = top[k], bot[k], top[k + 1], bot[k + 1]
        F += [[t0, b0, b1], [t0, b1, t1]]
    return np.array(F, dtype=np.int64)


# --------------------------------------------------------------------------------------
# halfedge-endpoints
# --------------------------------------------------------------------------------------

ex = exercise("halfedge-endpoints", "origin and tip of halfedge h = 3f + c (opposite corner c)",
              CHAPTER)

_HE_HINT = ("f, c = divmod(h, 3); the halfedge opposite corner c runs from F[f, (c + 1) % 3] "
            "to F[f, (c + 2) % 3].")


def _call_he(fn, F, h):
    out = call_on_copies(fn, F, h)
    if not (isinstance(out, (tuple, list)) and len(out) == 2):
        raise AssertionError("return a pair (origin, tip) of two arrays.")
    return (_as_array(out[0], h.shape, "origin", integer=True),
            _as_array(out[1], h.shape, "tip", integer=True))


def _same_he(got, want, h, what):
    for name, g, w in zip(("origin", "tip"), got, want):
        bad = np.flatnonzero(g != w)
        if bad.size:
            b = bad[0]
            raise AssertionError(f"{what}: the {name} of halfedge {int(h[b])} is {int(g[b])}, "
                                 f"expected {int(w[b])} ({bad.size} of {h.size} halfedges wrong).")


@ex.add("one triangle F = [[10, 20, 30]]: halfedges 0, 1, 2 run 20 → 30, 30 → 10, 10 → 20",
        hint=_HE_HINT)
def _(fn):
    F = np.array([[10, 20, 30]], dtype=np.int64)
    h = np.arange(3)
    _same_he(_call_he(fn, F, h), (np.array([20, 30, 10]), np.array([30, 10, 20])), h,
             "triangle (10, 20, 30)")


@ex.add("any halfedges in any order: h = [5, 0, 3, 3, 1] of the faces (0, 1, 2), (1, 0, 3)",
        hint="return one origin and one tip per entry of h, in the order of h; the face is h // 3.")
def _(fn):
    _, F = _hinge()
    h = np.array([5, 0, 3, 3, 1])
    want = (np.array([1, 1, 0, 0, 2]), np.array([0, 2, 3, 3, 0]))
    _same_he(_call_he(fn, F, h), want, h, "hinge")


@ex.add("equals Topology(F).halfedge_origin and halfedge_tip on a torus with random diagonals",
        hint=_HE_HINT)
def _(fn):
    _, F = torus(n_major=10, n_minor=6, diagonal="random", seed=3)
    topo = Topology(F)
    h = np.arange(3 * len(F))
    _same_he(_call_he(fn, F, h), (topo.halfedge_origin, topo.halfedge_tip), h, "torus")


@ex.add("tip(h) = origin(next(h)) for next(h) = 3f + (c + 1) % 3, and twins run opposite ways "
        "(genus-2 surface)",
        hint="the three halfedges of a face form a cycle h → next(h) → next(next(h)) → h.")
def _(fn):
    _, F = genus_surface(2, 0)
    topo = Topology(F)
    h = np.arange(3 * len(F))
    origin, tip = _call_he(fn, F, h)
    nxt = 3 * (h // 3) + (h % 3 + 1) % 3
    bad = np.flatnonzero(tip != origin[nxt])
    if bad.size:
        b = int(bad[0])
        raise AssertionError(f"halfedge {b} ends at {int(tip[b])} but next({b}) = {int(nxt[b])} "
                             f"starts at {int(origin[nxt[b]])}.")
    tw = topo.halfedge_twin
    bad = np.flatnonzero((origin[tw] != tip) | (tip[tw] != origin))
    if bad.size:
        b = int(bad[0])
        raise AssertionError(f"halfedge {b} runs {int(origin[b])} → {int(tip[b])} but its twin "
                             f"{int(tw[b])} runs {int(origin[tw[b]])} → {int(tip[tw[b]])}.")


# --------------------------------------------------------------------------------------
# edge-flaps
# --------------------------------------------------------------------------------------

ex = exercise("edge-flaps", "edge flaps (i, j, k, l) in ddg's edge order, -1 for a missing face",
              CHAPTER)

_FLAP_HINT = ("one row per undirected edge (i, j), i < j, rows sorted by (i, j); k is the vertex "
              "opposite the edge in the face running i → j, l in the face running j → i, and -1 "
              "where that face does not exist.")


def _call_flaps(fn, F, n_e):
    out = call_on_copies(fn, F)
    return _as_array(out, (n_e, 4), "edge flaps", integer=True)


def _same_flaps(got, want, what):
    bad = np.flatnonzero((got != want).any(axis=1))
    if bad.size:
        r = int(bad[0])
        raise AssertionError(f"{what}: row {r} is {got[r].tolist()}, expected {want[r].tolist()} "
                             f"({bad.size} of {len(want)} rows differ).")


@ex.add("the hinge (0, 1, 2), (1, 0, 3): rows (0,1,2,3), (0,2,-1,1), (0,3,1,-1), (1,2,0,-1), "
        "(1,3,-1,0)",
        hint=_FLAP_HINT)
def _(fn):
    _, F = _hinge()
    want = np.array([[0, 1, 2, 3], [0, 2, -1, 1], [0, 3, 1, -1], [1, 2, 0, -1], [1, 3, -1, 0]])
    _same_flaps(_call_flaps(fn, F, 5), want, "hinge")


@ex.add("closed meshes: equal to Topology(F).edge_flaps on the tetrahedron and a torus with "
        "random diagonals",
        hint="(i, j, k) and (j, i, l) are the two faces of the flap, each in some rotation of "
             "its row of F.")
def _(fn):
    for name, (_, F) in (("tetrahedron", tetrahedron()),
                         ("torus", torus(n_major=9, n_minor=5, diagonal="random", seed=1))):
        topo = Topology(F)
        _same_flaps(_call_flaps(fn, F, topo.n_edges), topo.edge_flaps, name)


@ex.add("open meshes: equal to Topology(F).edge_flaps on a cylinder (two boundary loops) and a "
        "random Delaunay grid, -1 in the right column",
        hint="a boundary edge traversed i → j by its face has l = -1; traversed j → i, k = -1.")
def _(fn):
    for name, (_, F) in (("cylinder", cylinder(8, 3, diagonal="random", seed=2)),
                         ("Delaunay grid", grid(6, 6, kind="delaunay", seed=0))):
        topo = Topology(F)
        _same_flaps(_call_flaps(fn, F, topo.n_edges), topo.edge_flaps, name)


@ex.add("one row per edge, i < j, sorted by (i, j), on the genus-2 surface (faces shuffled)",
        hint="build the keys (min, max) of the 3m halfedges and sort them; np.unique(..., axis=0) "
             "sorts rows lexicographically.")
def _(fn):
    _, F = genus_surface(2, 0)
    F = F[np.random.default_rng(7).permutation(len(F))]
    topo = Topology(F)
    got = _call_flaps(fn, F, topo.n_edges)
    if not (got[:, 0] < got[:, 1]).all():
        r = int(np.flatnonzero(got[:, 0] >= got[:, 1])[0])
        raise AssertionError(f"row {r} is the edge ({got[r, 0]}, {got[r, 1]}): store i < j.")
    _same_flaps(got[:, :2], topo.edges, "edge (i, j) of the flap")
    _same_flaps(got, topo.edge_flaps, "genus-2 surface")


# --------------------------------------------------------------------------------------
# consistent-orientation
# --------------------------------------------------------------------------------------

ex = exercise("consistent-orientation",
              "consistent orientation: the two faces of an edge traverse it in opposite directions",
              CHAPTER)

_ORIENT_HINT = ("collect the 3m directed halfedges (F[:, 0] → F[:, 1], F[:, 1] → F[:, 2], "
                "F[:, 2] → F[:, 0]); the orientation is consistent exactly when no directed "
                "halfedge occurs twice.")


def _call_orient(fn, F, what):
    out = call_on_copies(fn, F)
    if not isinstance(out, (bool, np.bool_)):
        raise AssertionError(f"{what}: return True or False, got {type(out).__name__}.")
    return bool(out)


def _expect(fn, F, want, what):
    got = _call_orient(fn, F, what)
    if got != want:
        raise AssertionError(f"{what}: returned {got}, expected {want}.")


@ex.add("the hinge (0, 1, 2), (1, 0, 3) is consistent; (0, 1, 2), (0, 1, 3) is not",
        hint=_ORIENT_HINT)
def _(fn):
    _, F = _hinge()
    _expect(fn, F, True, "faces (0, 1, 2), (1, 0, 3)")
    _expect(fn, np.array([[0, 1, 2], [0, 1, 3]]), False, "faces (0, 1, 2), (0, 1, 3)")


@ex.add("an icosphere is consistent; flipping one face (0, 17 or 100) makes it inconsistent",
        hint="a single flipped face traverses its three edges in the same direction as its "
             "neighbours.")
def _(fn):
    _, F = icosphere(2)
    _expect(fn, F, True, "icosphere")
    for f in (0, 17, 100):
        _expect(fn, _flip(F, [f]), False, f"icosphere with face {f} flipped")


@ex.add("boundary edges have one face and do not count: an open grid and a cylinder are "
        "consistent, the grid with face 5 flipped is not",
        hint="an open surface is consistently oriented too; only edges with two faces are tested.")
def _(fn):
    _, Fg = grid(4, 3)
    _expect(fn, Fg, True, "4 x 3 grid")
    _expect(fn, cylinder(8, 3, diagonal="random", seed=4)[1], True, "cylinder")
    _expect(fn, _flip(Fg, [5]), False, "grid with face 5 flipped")


@ex.add("flipping every face keeps a mesh consistent (torus; two tetrahedra, one flipped); "
        "a Möbius strip is not orientable",
        hint="consistency compares neighbouring faces with each other, not with a fixed "
             "'outside'.")
def _(fn):
    _, F = torus(n_major=8, n_minor=5, diagonal="random", seed=6)
    _expect(fn, F[:, ::-1].copy(), True, "torus with every face flipped")
    _, Ft = tetrahedron()
    _expect(fn, np.vstack([Ft, Ft[:, ::-1] + 4]), True, "two tetrahedra, the second flipped")
    _expect(fn, _mobius(), False, "Möbius strip")


# --------------------------------------------------------------------------------------
# pointwise-gaussian-curvature
# --------------------------------------------------------------------------------------

ex = exercise("pointwise-gaussian-curvature",
              "pointwise Gaussian curvature K = Ω / A: angle defect over mixed vertex area",
              CHAPTER)


@ex.add("regular octahedron: K = (2π − 4·π/3) / (2/√3) = π/√3 ≈ 1.8138 at every vertex",
        hint="Ω(v) = 2π − Σ θ_v^T; A(v) is the mixed area, for an equilateral triangle a third "
             "of its area per corner.")
def _(fn):
    V, F = octahedron()
    _close(_call_vf(fn, V, F, (6,), "K"), np.full(6, np.pi / np.sqrt(3)), 1e-12,
           "K on the octahedron")


@ex.add("a density: scaling the sphere by r multiplies K by 1/r² (r = 0.5, 2, 10)",
        hint="the angle defect does not change under scaling, the area grows like r²: divide "
             "the defect by A(v).")
def _(fn):
    V, F = icosphere(2)
    K1 = _call_vf(fn, V, F, (len(V),), "K")
    for r in (0.5, 2.0, 10.0):
        _close(_call_vf(fn, r * V, F, (len(V),), "K"), K1 / r**2, 1e-9,
               f"K on the sphere of radius {r} vs (K on the unit sphere) / r²", rel=True)


@ex.add("unit icosphere: K within 3% of 1 at every vertex, and Σ K(v) A(v) = 4π",
        hint="divide by the mixed area A(v) of ddg.vertex_areas(V, F), which sums to the "
             "surface area.")
def _(fn):
    from ..geometry import vertex_areas
    V, F = icosphere(3)
    K = _call_vf(fn, V, F, (len(V),), "K")
    _close(K, np.ones(len(V)), 0.03, "K on the unit icosphere")
    total = float(K @ vertex_areas(V, F, "mixed"))
    if not abs(total - 4 * np.pi) <= 1e-9:
        raise AssertionError(f"Σ K(v) A(v) = {total:.12f}, expected 4π = {4 * np.pi:.12f}.")


@ex.add("equals ddg.gaussian_curvature(V, F) on a noisy icosphere and a torus with random "
        "diagonals (many obtuse triangles)",
        hint="use the mixed (Meyer et al.) areas, not the barycentric ones: they differ on "
             "irregular meshes.")
def _(fn):
    V, F = icosphere(2)
    V = V * (1 + 0.1 * np.random.default_rng(5).uniform(-1, 1, (len(V), 1)))
    Vt, Ft = torus(n_major=14, n_minor=7, diagonal="random", seed=8)
    for name, (V, F) in (("noisy icosphere", (V, F)), ("torus", (Vt, Ft))):
        _close(_call_vf(fn, V, F, (len(V),), "K"), gaussian_curvature(V, F), 1e-9,
               f"K on the {name}", rel=True)


# --------------------------------------------------------------------------------------
# derivation exercises: the answer is a function or a sympy expression
# (helpers also used by :mod:`ddg.exercises.warmup` and :mod:`ddg.exercises.meshes`)
# --------------------------------------------------------------------------------------

def _derived(answer, names):
    """The reader's derived quantity as a function of ``len(names)`` numbers (see
    :func:`~ddg.exercises._derivation.formula`; each name may be a tuple of spellings)."""
    return formula(answer, names)


def _value(fn, args, what):
    """``fn(*args)`` as one finite float."""
    out = fn(*args)
    if np.ndim(out) != 0:
        raise AssertionError(f"{what}: return one number, got an array of shape "
                             f"{np.shape(out)}.")
    try:
        v = complex(out)
    except (TypeError, ValueError):
        raise AssertionError(f"{what}: return a number, got {type(out).__name__}.") from None
    if abs(v.imag) > 1e-12 * max(1.0, abs(v.real)) or not np.isfinite(v.real):
        raise AssertionError(f"{what}: the value at {_fmt_args(args)} is {out} (not a finite "
                             f"real number).")
    return v.real


def _fmt_args(args):
    def one(a):
        if np.ndim(a):
            return np.round(np.asarray(a, float), 4).tolist()
        return f"{float(a):.6g}"
    return "(" + ", ".join(str(one(a)) for a in args) + ")"


def _compare_derived(fn, inputs, truth, wrong, what, rtol=1e-9, atol=1e-12):
    """Compare the reader's ``fn`` with ``truth`` on the argument tuples ``inputs``; name the
    step of the derivation when the values are those of a ``(wrong_fn, explanation)``."""
    got = [_value(fn, a, what) for a in inputs]
    want = [float(truth(*a)) for a in inputs]
    wrongs = [(lambda g=g: [float(g(*a)) for a in inputs], why) for g, why in wrong]
    recognise(got, want, wrongs, what, rtol=rtol, atol=atol, where=lambda k: _fmt_args(inputs[k]))


# --------------------------------------------------------------------------------------
# dihedral-theta (derivation)
# --------------------------------------------------------------------------------------

ex = exercise("dihedral-theta", "lecture 004's bending angle Θ_E in terms of the signed "
              "dihedral angle φ_e", CHAPTER)

_THETA_HINT = ("Θ_E is the angle between the two triangles measured so that a flat hinge "
               "gives π, a ridge (φ_e > 0) more than π and a ravine (φ_e < 0) less than π; "
               "write it with the signed φ_e.")

_THETA_WRONG = [
    (lambda p: np.pi - p, "That is π − φ_e, the interior angle between the two triangles, "
                          "measured inside the solid; Θ_E is measured on the other side, so it "
                          "exceeds π on a ridge (where lecture 004's H_E > 0)."),
    (lambda p: p, "That is φ_e itself: the π is missing (Θ_E = π when the normals are "
                  "parallel)."),
    (lambda p: np.pi + abs(p), "That is π + |φ_e|: the sign was dropped; in a ravine φ_e < 0 "
                               "and Θ_E < π."),
    (lambda p: np.pi - abs(p), "That is π − |φ_e|: it is below π on ridges and ravines alike; "
                               "use the signed φ_e."),
    (lambda p: 2 * np.pi - p, "That is 2π − φ_e: the flat hinge would have Θ_E = 2π."),
]


def _theta_fn(answer):
    return _derived(answer, [("phi", "varphi", "phi_e", "φ", "φ_e")])


def _phis(V, F):
    topo = Topology(F)
    return dihedral_angles(V, topo, signed=True)[topo.interior_edges]


@ex.add("a flat hinge has Θ_E = π; every edge of the convex tetrahedron (φ_e ≈ 109.47°) has "
        "Θ_E > π", hint=_THETA_HINT)
def _(fn):
    fn = _theta_fn(fn)
    _compare_derived(fn, [(0.0,)], lambda p: np.pi + p, _THETA_WRONG, "flat hinge")
    phi = _phis(*tetrahedron())
    _compare_derived(fn, [(float(p),) for p in phi[:2]], lambda p: np.pi + p, _THETA_WRONG,
                     "tetrahedron edge")


@ex.add("a ravine — the hinge of the page folded upwards, φ_e < 0 — has Θ_E < π",
        hint=_THETA_HINT)
def _(fn):
    fn = _theta_fn(fn)
    phis = [float(_phis(*_hinge(h))[0]) for h in (0.1, 0.3, 1.0, 3.0)]
    assert all(p < 0 for p in phis)
    _compare_derived(fn, [(p,) for p in phis], lambda p: np.pi + p, _THETA_WRONG,
                     "ravine hinge")


@ex.add("40 random hinges of both kinds (seed 11): Θ_E = π + φ_e up to rounding",
        hint=_THETA_HINT)
def _(fn):
    fn = _theta_fn(fn)
    phis = np.random.default_rng(11).uniform(-3.1, 3.1, 40)
    _compare_derived(fn, [(float(p),) for p in phis], lambda p: np.pi + p, _THETA_WRONG,
                     "random hinge")


# --------------------------------------------------------------------------------------
# signed-dihedral-angle (derivation)
# --------------------------------------------------------------------------------------

ex = exercise("signed-dihedral-angle", "the signed dihedral angle φ_e from the normals n0, n1 "
              "and the edge vector e = x_j − x_i", CHAPTER)

_SIGNED_HINT = ("n0 · n1 = cos φ_e and (n0 × n1) · e / ‖e‖ = sin φ_e (both normals are "
                "perpendicular to e); φ_e = atan2(sin φ_e, cos φ_e).")


def _signed_truth(n0, n1, e):
    return np.arctan2(np.cross(n0, n1) @ e / np.linalg.norm(e), n0 @ n1)


_SIGNED_WRONG = [
    (lambda n0, n1, e: np.arccos(np.clip(n0 @ n1, -1, 1)),
     "That is the unsigned angle arccos(n0 · n1): give it the sign of (n0 × n1) · e."),
    (lambda n0, n1, e: -_signed_truth(n0, n1, e),
     "The sign is reversed: the convention is (n0 × n1) · (x_j − x_i), with n0 the normal of "
     "the face that runs i → j (not n1 × n0, not x_i − x_j)."),
    (lambda n0, n1, e: np.sign(np.cross(n0, n1) @ e) * np.arccos(np.clip(n0 @ n1, -1, 1)),
     "arccos(n0 · n1) loses about half of the digits when φ_e is small (n0 · n1 is within "
     "1e-14 of 1): combine sine and cosine with atan2 instead."),
    (lambda n0, n1, e: np.arcsin(np.clip(np.cross(n0, n1) @ e / np.linalg.norm(e), -1, 1)),
     "arcsin of the sine only covers (−90°, 90°): a sharp fold needs the cosine as well "
     "(atan2)."),
    (lambda n0, n1, e: np.arctan2(np.cross(n0, n1) @ e, n0 @ n1),
     "(n0 × n1) · e is ‖e‖ sin φ_e: divide by the length of e."),
]


def _hinge_normals(phi, seed):
    """Unit normals n0 ⟂ e and n1 = n0 rotated by phi about e, and e of random length."""
    rng = np.random.default_rng(seed)
    e = rng.standard_normal(3) * rng.uniform(0.2, 3.0)
    u = e / np.linalg.norm(e)
    n0 = np.cross(u, rng.standard_normal(3))
    n0 /= np.linalg.norm(n0)
    n1 = np.cos(phi) * n0 + np.sin(phi) * np.cross(u, n0)
    return n0, n1, e


def _signed_inputs(V, F):
    topo = Topology(F)
    N = face_normals(V, topo)
    inner = topo.interior_edges
    ef, (i, j) = topo.edge_faces[inner], topo.edges[inner].T
    return [(N[a], N[b], V[y] - V[x]) for a, b, x, y in zip(ef[:, 0], ef[:, 1], i, j)]


def _call_signed(fn):
    return lambda n0, n1, e: call_on_copies(fn, n0, n1, e)


@ex.add("the hinges of the page: folded up (a ravine) negative, folded down (a ridge) "
        "positive; the tetrahedron's edges +109.47°", hint=_SIGNED_HINT)
def _(fn):
    fn = _call_signed(fn)
    for h in (0.3, -0.3, 1.5, -1.5):
        _compare_derived(fn, _signed_inputs(*_hinge(h)), _signed_truth, _SIGNED_WRONG,
                         f"hinge with h = {h}")
    _compare_derived(fn, _signed_inputs(*tetrahedron()), _signed_truth, _SIGNED_WRONG,
                     "tetrahedron edge")


@ex.add("random hinges, φ_e from −179° to 179°, edge vectors of any length (seed 12)",
        hint=_SIGNED_HINT)
def _(fn):
    fn = _call_signed(fn)
    phis = np.radians(np.linspace(-179, 179, 15))
    _compare_derived(fn, [_hinge_normals(p, 12 + k) for k, p in enumerate(phis)],
                     _signed_truth, _SIGNED_WRONG, "random hinge", rtol=1e-9)


@ex.add("nearly flat edges, |φ_e| from 1e-5 to 1e-8: full relative accuracy",
        hint=_SIGNED_HINT)
def _(fn):
    fn = _call_signed(fn)
    phis = [1e-5, -3e-6, 1e-7, -2e-8]
    _compare_derived(fn, [_hinge_normals(p, 40 + k) for k, p in enumerate(phis)],
                     _signed_truth, _SIGNED_WRONG, "nearly flat hinge", rtol=1e-6, atol=0.0)


@ex.add("equals ddg.dihedral_angles(V, F, signed=True) on every interior edge of the genus-2 "
        "slab (ridges and ravines) and a noisy icosphere", hint=_SIGNED_HINT)
def _(fn):
    fn = _call_signed(fn)
    Vi, Fi = icosphere(1)
    Vi = Vi * (1 + 0.15 * np.random.default_rng(13).uniform(-1, 1, (len(Vi), 1)))
    for name, (V, F) in (("genus-2 slab", genus_surface(2, 0)), ("noisy icosphere", (Vi, Fi))):
        inputs = _signed_inputs(V, F)
        want = _phis(V, F)
        got = [_value(fn, a, name) for a in inputs]
        bad = np.flatnonzero(np.abs(np.subtract(got, want)) > 1e-9)
        if bad.size:
            _compare_derived(fn, [inputs[b] for b in bad[:5]], _signed_truth, _SIGNED_WRONG,
                             f"{name} ({bad.size} of {len(want)} interior edges differ)")
