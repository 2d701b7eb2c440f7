"""Exercises of the chapter "Triangle meshes".

=========================  ====================================================================
name                       the reader implements
=========================  ====================================================================
``euler-characteristic``   ``chi(V, F) -> int``: ``V - E + F`` with every edge counted once
``boundary-edges``         ``boundary_edges(F) -> (k, 2) int array``, rows ``(i, j)``, ``i < j``,
                           sorted; ``ValueError`` on an edge with more than two faces
``one-ring``               ``one_ring(topo, v) -> (valence,) int array``: the neighbours of ``v``
                           counter-clockwise, by walking halfedges
``loop-odd-vertex``        ``odd_vertices(V, topo) -> (n_e, 3) array``: Loop's odd (edge) vertices
``closed-mesh-faces``      derivation: the number of faces of a closed mesh with ``V`` vertices and
                           genus ``g``, a function of ``(V, g)`` or a sympy expression in ``V, g``
``loop-beta``              derivation: Loop's weight ``β_k`` of an even vertex of valence ``k``, a
                           function of ``k`` or a sympy expression in ``k``
=========================  ====================================================================

Every check compares with worked examples or with ``ddg``'s own implementation
(:attr:`ddg.Topology.euler_characteristic`, :func:`ddg.inspect_mesh`,
:meth:`ddg.Topology.one_ring`, :func:`ddg.loop_subdivision_matrix`) on generated meshes with
fixed seeds, and raises ``AssertionError`` with a message saying what differs.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import exercise
from .conventions import _compare_derived, _derived

__all__: list[str] = []

CHAPTER = "Triangle meshes"


# ------------------------------------------------------------------------------------------
# Test meshes (built once)
# ------------------------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _mesh(name: str):
    """Read-only ``(V, F)`` of a named test mesh."""
    import ddg

    if name == "triangle":
        V, F = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]])
    elif name == "tetrahedron":
        V, F = ddg.tetrahedron()
    elif name == "octahedron":
        V, F = ddg.octahedron()
    elif name == "icosahedron":
        V, F = ddg.icosahedron()
    elif name == "icosphere":
        V, F = ddg.icosphere(1)
    elif name == "torus":
        V, F = ddg.torus(n_major=8, n_minor=6)
    elif name == "genus2":
        V, F = ddg.genus_surface(2, subdivisions=0)
    elif name == "grid":
        V, F = ddg.grid(4, 3)
    elif name == "cylinder":
        V, F = ddg.cylinder(8, 3)
    elif name == "two-tetrahedra":
        V, F = ddg.tetrahedron()
        V, F = np.vstack([V, V + [3.0, 0, 0]]), np.vstack([F, F + 4])
    elif name == "sphere-2-holes":
        V, F = ddg.icosphere(2)
        # cut out the faces around vertices 0 and 3 (antipodal icosahedron vertices)
        keep = ~np.isin(F, [0, 3]).any(axis=1)
        F = F[keep]
        used = np.unique(F)
        remap = np.full(len(V), -1)
        remap[used] = np.arange(used.size)
        V, F = V[used], remap[F]
    elif name == "three-faces-on-an-edge":
        V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]])
        F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    else:  # pragma: no cover - programming error
        raise KeyError(name)
    V = np.array(V, dtype=float)
    F = np.array(F, dtype=np.int64)
    V.setflags(write=False)
    F.setflags(write=False)
    return V, F


@lru_cache(maxsize=None)
def _topology(name: str):
    import ddg

    V, F = _mesh(name)
    return ddg.Topology(F, len(V))


def _copy(name: str):
    V, F = _mesh(name)
    return V.copy(), F.copy()


def _as_int_array(result, what: str) -> np.ndarray:
    a = np.asarray(result)
    if a.size and not np.issubdtype(a.dtype, np.integer):
        if np.issubdtype(a.dtype, np.floating) and np.all(a == np.round(a)):
            a = a.astype(np.int64)
        else:
            raise AssertionError(f"{what} must hold integer vertex indices, got dtype {a.dtype}.")
    return a.astype(np.int64)


# ------------------------------------------------------------------------------------------
# Euler characteristic
# ------------------------------------------------------------------------------------------

ex = exercise("euler-characteristic", "Euler characteristic V - E + F from (V, F)", CHAPTER)

_EULER_HINT = ("count every undirected edge once: sort the two indices of each of the 3m "
               "edges (F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]) and count the unique rows.")


def _check_chi(fn, name: str, V=None, F=None):
    import ddg

    if V is None:
        V, F = _copy(name)
    topo = ddg.Topology(F, len(V))
    expected = topo.euler_characteristic
    got = fn(V, F)
    if isinstance(got, (bool, np.bool_)) or not isinstance(got, (int, np.integer)):
        raise AssertionError(
            f"{name}: the Euler characteristic is an integer; got {got!r} of type "
            f"{type(got).__name__} (use int(...) or integer arithmetic).")
    if got != expected:
        raise AssertionError(
            f"{name} (V={len(V)}, F={len(F)}, E={topo.n_edges}): expected chi = {expected}, "
            f"got {got}.")


@ex.add("closed surfaces of genus 0: tetrahedron, octahedron, icosphere (chi = 2)",
        hint=_EULER_HINT)
def _(fn):
    for name in ("tetrahedron", "octahedron", "icosphere"):
        _check_chi(fn, name)


@ex.add("closed surfaces of higher genus: torus (chi = 0), genus-2 surface (chi = -2)",
        hint=_EULER_HINT)
def _(fn):
    for name in ("torus", "genus2"):
        _check_chi(fn, name)


@ex.add("surfaces with boundary: one triangle (1), grid (1), cylinder (0), sphere with "
        "two holes (0)",
        hint="boundary edges belong to one face only, so E = 3F/2 does not hold; count the "
             "unique edges.")
def _(fn):
    for name in ("triangle", "grid", "cylinder", "sphere-2-holes"):
        _check_chi(fn, name)


@ex.add("independent of the face order, of rotating the corners of a face and of "
        "reversing the orientation (edges are unordered pairs)", hint=_EULER_HINT)
def _(fn):
    rng = np.random.default_rng(3)
    for name in ("icosphere", "grid"):
        V, F = _copy(name)
        F = F[rng.permutation(len(F))]
        _check_chi(fn, name + " (faces shuffled)", V, np.roll(F, 1, axis=1))
        _check_chi(fn, name + " (orientation reversed)", V, F[:, ::-1].copy())


@ex.add("two disjoint tetrahedra (chi = 4: the Euler characteristic adds over components)",
        hint="V - E + F needs no connectivity assumption; do not hard-code 2 - 2g.")
def _(fn):
    _check_chi(fn, "two-tetrahedra")


# ------------------------------------------------------------------------------------------
# Boundary edges
# ------------------------------------------------------------------------------------------

ex = exercise("boundary-edges", "boundary edges of a triangle mesh from F", CHAPTER)

_BOUNDARY_HINT = ("sort each edge's two indices, find the unique rows with "
                  "np.unique(..., axis=0, return_counts=True) and keep those with count 1.")


def _expected_boundary(F, n):
    import ddg

    return ddg.inspect_mesh(np.zeros((n, 3)), F).boundary_edges


def _check_boundary(fn, name: str, F=None, n=None):
    if F is None:
        V, F = _copy(name)
        n = len(V)
    expected = _expected_boundary(F, n)
    got = _as_int_array(fn(F.copy()), f"{name}: the result")
    if got.ndim != 2 or got.shape[1] != 2:
        raise AssertionError(
            f"{name}: expected an array of shape (k, 2) with k = {len(expected)}, got shape "
            f"{got.shape} (an empty result must still have shape (0, 2)).")
    if len(got) != len(expected):
        raise AssertionError(
            f"{name}: expected {len(expected)} boundary edges, got {len(got)}.")
    if len(got) and np.any(got[:, 0] >= got[:, 1]):
        bad = got[got[:, 0] >= got[:, 1]][0]
        raise AssertionError(
            f"{name}: every row must be (i, j) with i < j; got {tuple(int(x) for x in bad)}.")
    if len(got) > 1:
        order = np.lexsort((got[:, 1], got[:, 0]))
        if np.any(order != np.arange(len(got))):
            raise AssertionError(
                f"{name}: the rows must be sorted lexicographically (by i, then j), e.g. "
                "with np.lexsort or np.unique(..., axis=0).")
    if not np.array_equal(got, expected):
        wrong = [tuple(int(x) for x in r) for r in got if not (expected == r).all(axis=1).any()]
        raise AssertionError(
            f"{name}: {len(wrong)} of the returned edges are not boundary edges, e.g. "
            f"{wrong[:3]}.")


@ex.add("closed meshes (octahedron, torus, genus-2 surface) have none: an empty (0, 2) array",
        hint=_BOUNDARY_HINT)
def _(fn):
    for name in ("octahedron", "torus", "genus2"):
        _check_boundary(fn, name)


@ex.add("a single triangle: [[0, 1], [0, 2], [1, 2]]", hint=_BOUNDARY_HINT)
def _(fn):
    _check_boundary(fn, "triangle")


@ex.add("grid (one loop), cylinder (two loops), sphere with two holes: the boundary edges, "
        "rows (i, j) with i < j, sorted", hint=_BOUNDARY_HINT)
def _(fn):
    for name in ("grid", "cylinder", "sphere-2-holes"):
        _check_boundary(fn, name)


@ex.add("independent of the face order and of the orientation of the faces",
        hint=_BOUNDARY_HINT)
def _(fn):
    rng = np.random.default_rng(5)
    for name in ("grid", "sphere-2-holes"):
        V, F = _copy(name)
        F = F[rng.permutation(len(F))]
        _check_boundary(fn, name + " (faces shuffled, corners rotated)",
                        np.roll(F, 2, axis=1), len(V))
        _check_boundary(fn, name + " (orientation reversed)", F[:, ::-1].copy(), len(V))


@ex.add("raises ValueError when an edge has three faces (a non-manifold edge is neither "
        "a boundary nor an interior edge)",
        hint="the counts of the unique edges must all be 1 or 2; raise ValueError otherwise.")
def _(fn):
    _, F = _copy("three-faces-on-an-edge")
    try:
        result = fn(F)
    except ValueError:
        return
    raise AssertionError(
        f"faces {F.tolist()} share the edge (0, 1) three times; expected ValueError, got "
        f"{np.asarray(result).tolist()!r}.")


# ------------------------------------------------------------------------------------------
# One-ring by halfedge traversal
# ------------------------------------------------------------------------------------------

ex = exercise("one-ring", "counter-clockwise one-ring of a vertex by walking halfedges", CHAPTER)

_RING_HINT = ("start at h = topo.vertex_halfedge[v]; the neighbour is the tip of h, i.e. "
              "topo.halfedge_origin[topo.halfedge_next[h]]; the next outgoing halfedge "
              "counter-clockwise is topo.halfedge_twin[prev(h)] with prev(h) = next(next(h)); "
              "stop when you are back at the start, or when the twin is -1 (boundary: then add "
              "the origin of prev(h) as the last neighbour).")


def _is_rotation(a: np.ndarray, b: np.ndarray) -> bool:
    if len(a) != len(b):
        return False
    if len(a) == 0:
        return True
    starts = np.flatnonzero(b == a[0])
    return any(np.array_equal(np.roll(b, -s), a) for s in starts)


def _check_ring(fn, name: str, vertices=None, exact: bool = False):
    topo = _topology(name)
    vs = range(topo.n_vertices) if vertices is None else vertices
    for v in vs:
        expected = topo.one_ring(int(v))
        got = _as_int_array(fn(topo, int(v)), f"{name}, vertex {v}: the ring").reshape(-1)
        if sorted(got.tolist()) != sorted(expected.tolist()):
            raise AssertionError(
                f"{name}, vertex {v}: expected the neighbours {sorted(expected.tolist())} "
                f"(in some order), got {got.tolist()}.")
        if exact:
            if not np.array_equal(got, expected):
                raise AssertionError(
                    f"{name}, boundary vertex {v}: expected the ring {expected.tolist()}, "
                    f"from the boundary neighbour that vertex_halfedge[v] points to, "
                    f"counter-clockwise to the other boundary neighbour; got {got.tolist()}.")
        elif not _is_rotation(got, expected):
            rev = _is_rotation(got[::-1], expected)
            raise AssertionError(
                f"{name}, vertex {v}: expected the counter-clockwise ring {expected.tolist()} "
                f"(any starting neighbour), got {got.tolist()}"
                + (" — that is the clockwise order." if rev else "."))


@ex.add("octahedron, vertex 0: its 4 neighbours counter-clockwise seen from outside "
        "(any starting neighbour)", hint=_RING_HINT)
def _(fn):
    _check_ring(fn, "octahedron", [0])


@ex.add("every vertex of an icosphere (valences 5 and 6), a torus and a genus-2 surface",
        hint=_RING_HINT)
def _(fn):
    for name in ("icosphere", "torus", "genus2"):
        _check_ring(fn, name)


@ex.add("boundary vertices of a grid and a cylinder: from one boundary neighbour "
        "counter-clockwise to the other, exactly as Topology.one_ring", hint=_RING_HINT)
def _(fn):
    for name in ("grid", "cylinder"):
        topo = _topology(name)
        _check_ring(fn, name, np.flatnonzero(topo.is_boundary_vertex), exact=True)
    _check_ring(fn, "grid", np.flatnonzero(~_topology("grid").is_boundary_vertex))


@ex.add("raises ValueError for a vertex index outside [0, n_vertices)",
        hint="check 0 <= v < topo.n_vertices first: a negative index would silently wrap "
             "around in NumPy.")
def _(fn):
    topo = _topology("octahedron")
    for v in (-1, topo.n_vertices):
        try:
            result = fn(topo, v)
        except ValueError:
            continue
        raise AssertionError(
            f"vertex {v} does not exist in a mesh with {topo.n_vertices} vertices; expected "
            f"ValueError, got {np.asarray(result).tolist()!r}.")


# ------------------------------------------------------------------------------------------
# Loop subdivision: odd vertices
# ------------------------------------------------------------------------------------------

ex = exercise("loop-odd-vertex", "Loop subdivision: positions of the odd (edge) vertices",
              CHAPTER)

_ODD_HINT = ("with (i, j, k, l) = topo.edge_flaps.T: interior edges 3/8 (x_i + x_j) + "
             "1/8 (x_k + x_l); boundary edges (topo.is_boundary_edge, where k or l is -1) "
             "the midpoint (x_i + x_j) / 2.")


def _check_odd(fn, name: str, V=None, label: str | None = None):
    import ddg

    topo = _topology(name)
    name = label or name
    if V is None:
        V = _copy(name)[0]
    S, _ = ddg.loop_subdivision_matrix(topo)
    expected = (S @ V)[topo.n_vertices:]
    got = np.asarray(fn(V.copy(), topo), dtype=float)
    if got.shape != expected.shape:
        raise AssertionError(
            f"{name}: expected one position per edge, shape {expected.shape}, got {got.shape}.")
    err = np.linalg.norm(got - expected, axis=1)
    scale = max(1.0, float(np.abs(V).max()))
    if err.max() > 1e-12 * scale:
        e = int(np.argmax(err))
        i, j, k, l_ = (int(x) for x in topo.edge_flaps[e])
        kind = "boundary" if topo.is_boundary_edge[e] else "interior"
        raise AssertionError(
            f"{name}: odd vertex of {kind} edge {e} = ({i}, {j}) with opposite vertices "
            f"{k}, {l_}: expected {np.round(expected[e], 6).tolist()}, got "
            f"{np.round(got[e], 6).tolist()} ({int((err > 1e-12 * scale).sum())} edges wrong).")


@ex.add("icosahedron: 3/8 (x_i + x_j) + 1/8 (x_k + x_l) for every edge, in the order of "
        "topo.edges", hint=_ODD_HINT)
def _(fn):
    _check_odd(fn, "icosahedron")


@ex.add("random vertex positions on the connectivity of a torus and of a genus-2 surface",
        hint=_ODD_HINT)
def _(fn):
    rng = np.random.default_rng(11)
    for name in ("torus", "genus2"):
        V = _copy(name)[0]
        _check_odd(fn, name, V + rng.normal(scale=0.3, size=V.shape), name + " (random positions)")


@ex.add("boundary edges of a grid and a cylinder: the midpoint (x_i + x_j) / 2",
        hint=_ODD_HINT)
def _(fn):
    rng = np.random.default_rng(12)
    for name in ("grid", "cylinder"):
        V = _copy(name)[0]
        _check_odd(fn, name, V + rng.normal(scale=0.05, size=V.shape))


@ex.add("affine invariance: translating and scaling the mesh moves the odd vertices the "
        "same way (the weights sum to 1)",
        hint="3/8 + 3/8 + 1/8 + 1/8 = 1 and 1/2 + 1/2 = 1.")
def _(fn):
    topo = _topology("icosphere")
    V = _copy("icosphere")[0]
    a = np.asarray(fn(V.copy(), topo), dtype=float)
    shift = np.array([10.0, -4.0, 2.5])
    b = np.asarray(fn(3.0 * V + shift, topo), dtype=float)
    if a.shape != b.shape or not np.allclose(b, 3.0 * a + shift, atol=1e-10):
        raise AssertionError(
            "odd(3 V + t) must equal 3 odd(V) + t for a translation t; the largest "
            f"difference is {np.abs(b - (3.0 * a + shift)).max() if a.shape == b.shape else 'a shape mismatch'}.")


# ------------------------------------------------------------------------------------------
# closed-mesh-faces (derivation)
# ------------------------------------------------------------------------------------------

ex = exercise("closed-mesh-faces", "derivation: the number of faces F of a closed triangle "
              "mesh with V vertices and genus g", CHAPTER)

_FACES_HINT = ("Two facts: Euler's formula V − E + F = χ = 2 − 2g, and 2E = 3F on a closed "
               "triangle mesh (each face has three edges, each edge two faces). Eliminate E.")

_FACES_WRONG = [
    (lambda V, g: 2 * V - 4, "That is the count for genus 0: the genus enters through "
                             "χ = 2 − 2g."),
    (lambda V, g: 2 * V - 4 - 4 * g, "The sign of the genus is wrong: χ = 2 − 2g, and "
                                     "F = 2V − 2χ."),
    (lambda V, g: 2 * V - 2 + 2 * g, "That is 2V − χ: from V − 3F/2 + F = χ it follows that "
                                     "V − F/2 = χ, so F = 2(V − χ)."),
    (lambda V, g: 2 * V, "That is the asymptotic count F ≈ 2V: the constant from χ is "
                         "missing."),
    (lambda V, g: (V - 2 + 2 * g) / 2, "Every edge lies in two faces: the 3F corners of the "
                                       "faces count each edge twice, so E = 3F/2, not 3F."),
    (lambda V, g: 3 * V - 6 + 6 * g, "That is the number of edges E = 3V − 3χ, not of "
                                     "faces."),
]


def _faces_fn(answer):
    return _derived(answer, [("V", "n", "n_V", "v"), ("g",)])


def _faces_truth(V, g):
    return 2 * V - 4 + 4 * g


def _mesh_counts(meshes):
    import ddg

    inputs, table = [], {}
    for V, F in meshes:
        t = ddg.Topology(F, len(V))
        key = (float(t.n_vertices), float(t.genus))
        inputs.append(key)
        table[key] = t.n_faces
    return inputs, (lambda V, g: table[(V, g)])


@ex.add("genus 0: the tetrahedron (V = 4, F = 4), the octahedron (6, 8) and icospheres",
        hint=_FACES_HINT)
def _(fn):
    import ddg

    fn = _faces_fn(fn)
    inputs, truth = _mesh_counts([_mesh("tetrahedron"), _mesh("octahedron")]
                                 + [ddg.icosphere(s) for s in range(4)])
    _compare_derived(fn, inputs, truth, _FACES_WRONG, "genus-0 mesh", atol=1e-9)


@ex.add("genus 1 to 3: tori and the genus-2 and genus-3 surfaces of ddg", hint=_FACES_HINT)
def _(fn):
    import ddg

    fn = _faces_fn(fn)
    inputs, truth = _mesh_counts([ddg.torus(n_major=8, n_minor=6), ddg.torus(),
                                  ddg.genus_surface(2, 0), ddg.genus_surface(2, 1),
                                  ddg.genus_surface(3, 0)])
    _compare_derived(fn, inputs, truth, _FACES_WRONG, "closed mesh of genus ≥ 1", atol=1e-9)


@ex.add("25 random (V, g), V up to 10⁶ and g up to 50 (seed 31): F = 2V − 4 + 4g",
        hint=_FACES_HINT)
def _(fn):
    fn = _faces_fn(fn)
    rng = np.random.default_rng(31)
    inputs = [(float(rng.integers(100, 10 ** 6)), float(rng.integers(0, 51))) for _ in range(25)]
    _compare_derived(fn, inputs, _faces_truth, _FACES_WRONG, "random (V, g)", atol=1e-6)


# ------------------------------------------------------------------------------------------
# loop-beta (derivation)
# ------------------------------------------------------------------------------------------

ex = exercise("loop-beta", "derivation: Loop's weight β_k of an even vertex of valence k",
              CHAPTER)

_BETA_HINT = ("β_k = (1/k)(5/8 − (3/8 + ¼ cos(2π/k))²): Loop chose it so that the "
              "contraction λ_k = 5/8 − kβ_k of the theorem equals μ_k², the square of "
              "μ_k = 3/8 + ¼ cos(2π/k).")


def _loop_truth(k):
    return (5 / 8 - (3 / 8 + np.cos(2 * np.pi / k) / 4) ** 2) / k


def _warren(k):
    return 3 / 16 if k == 3 else 3 / (8 * k)


_BETA_WRONG = [
    (_warren, "That is Warren's simplified weight (β_3 = 3/16, β_k = 3/(8k) for k > 3), a "
              "documented alternative: it agrees with Loop's at k = 3 and k = 6 but not "
              "elsewhere, and with it λ_k = 5/8 − kβ_k is no longer μ_k², so the rates of the "
              "chapter's theorem change. The exercise asks for Loop's β_k."),
    (lambda k: k * _loop_truth(k), "That is kβ_k: the factor 1/k is missing (β_k is the "
                                   "weight of each of the k neighbours)."),
    (lambda k: (5 / 8 - (3 / 8 + np.cos(np.pi / k) / 4) ** 2) / k,
     "The angle is 2π/k (k neighbours around a full turn), not π/k."),
    (lambda k: (5 / 8 - (3 / 8 + np.cos(2 * np.pi / k) / 4)) / k,
     "The bracket 3/8 + ¼ cos(2π/k) is squared in Loop's formula."),
    (lambda k: (5 / 8 - (3 / 8 - np.cos(2 * np.pi / k) / 4) ** 2) / k,
     "It is 3/8 + ¼ cos(2π/k), with a plus: at k = 6 that is μ_6 = 1/2."),
    (lambda k: 1 / 16, "β_k depends on the valence; 1/16 is its value at k = 6 only."),
]


def _beta_fn(answer):
    return _derived(answer, [("k", "n")])


@ex.add("the regular vertex: β_6 = 1/16 (lecture 004); the valence-3 vertex: β_3 = 3/16",
        hint=_BETA_HINT)
def _(fn):
    fn = _beta_fn(fn)
    _compare_derived(fn, [(6.0,), (3.0,)], _loop_truth, _BETA_WRONG, "β_k", rtol=1e-12)


@ex.add("valences 3 to 40: equals ddg.loop_beta(k)", hint=_BETA_HINT)
def _(fn):
    import ddg

    fn = _beta_fn(fn)
    _compare_derived(fn, [(float(k),) for k in range(3, 41)], lambda k: ddg.loop_beta(k),
                     _BETA_WRONG, "β_k", rtol=1e-12)


@ex.add("the contraction at a vertex, λ_k = 5/8 − kβ_k, equals μ_k² for k = 3 to 12 (the "
        "chapter's theorem)", hint=_BETA_HINT)
def _(fn):
    fn = _beta_fn(fn)

    def lam(beta):
        return lambda k: 5 / 8 - k * beta(k)

    _compare_derived(lam(fn), [(float(k),) for k in range(3, 13)],
                     lambda k: (3 / 8 + np.cos(2 * np.pi / k) / 4) ** 2,
                     [(lam(w), msg) for w, msg in _BETA_WRONG], "λ_k", rtol=1e-12)


@ex.add("many neighbours: kβ_k → 3/8 as k grows (k = 10³ to 10⁶)", hint=_BETA_HINT)
def _(fn):
    fn = _beta_fn(fn)

    def times_k(beta):
        return lambda k: k * beta(k)

    _compare_derived(times_k(fn), [(1e3,), (1e4,), (1e6,)], times_k(_loop_truth),
                     [(times_k(w), msg) for w, msg in _BETA_WRONG], "kβ_k", rtol=1e-9)
