"""Every compiled kernel (ddg._kernels, ddg._bvh) against its plain NumPy twin (ddg._reference).

The meshes are generated with fixed seeds: icospheres, tori with random diagonals, jittered
grids with a boundary (lifted to a height field, faces shuffled), at scales 1 and 1e+-8, and
the same meshes with degenerate faces added (a repeated index, collinear corners, two
coincident corners, slivers). Where kernel and twin do the same floating-point operations in
the same order the results are compared bit for bit; the angles (``atan2`` of two libraries)
and the closest points (a different order of the operations in the region test) to 1e-13
relative.
"""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from ddg import _bvh, _kernels
from ddg import _reference as ref

RTOL = 1e-13


def _height_grid(nx, ny, seed):
    V, F = ddg.grid(nx, ny, "jittered", seed=seed)
    V = np.column_stack([V[:, 0], V[:, 1], 0.3 * np.sin(3 * V[:, 0]) * V[:, 1]])
    return V, np.random.default_rng(seed).permutation(F)


def _with_degenerate_faces(V, F):
    """``(V, F)`` with six more vertices and six more faces: three of zero area (exactly
    collinear corners, two coincident corners, a repeated index) and three of tiny area
    (corners collinear up to rounding, a sliver)."""
    n = len(V)
    x0, x1, x2 = V[F[0, 0]], V[F[0, 1]], V[F[0, 2]]
    extra = np.array([[3.0, 0.5, 0.25], [4.0, 0.5, 0.25], [6.0, 0.5, 0.25],  # n .. n+2: on a line
                      x0.copy(),                             # n + 3: a copy of a vertex
                      0.5 * (x0 + x1),                       # n + 4: midpoint of an edge
                      x0 + 1e-12 * (x2 - x0)])               # n + 5: almost at x0
    faces = np.array([[n, n + 1, n + 2],                     # zero area: exactly collinear
                      [F[0, 0], n + 3, F[0, 2]],             # zero area: coincident corners
                      [F[0, 0], F[0, 0], F[0, 1]],           # zero area: a repeated index
                      [F[0, 0], F[0, 1], n + 4],             # collinear up to rounding
                      [n + 4, F[0, 1], F[0, 0]],             # the same, other orientation
                      [F[0, 0], F[0, 1], n + 5]])            # a sliver
    return np.vstack([V, extra]), np.vstack([F, faces])


ZERO_AREA = 3  # faces of exactly zero area added by _with_degenerate_faces


def _meshes():
    base = [
        ("icosphere2", *ddg.icosphere(2)),
        ("icosphere3", *ddg.icosphere(3)),
        ("torus_random1", *ddg.torus(1.0, 0.4, 16, 8, diagonal="random", seed=1)),
        ("torus_random5", *ddg.torus(1.0, 0.3, 20, 10, diagonal="random", seed=5)),
        ("grid_jittered", *_height_grid(9, 7, 2)),
        ("grid_jittered_large", *_height_grid(17, 13, 3)),
    ]
    out = []
    for name, V, F in base:
        for scale in (1.0, 1e-8, 1e8):
            out.append((f"{name}@{scale:g}", V * scale, F))
        out.append((f"{name}+degenerate", *_with_degenerate_faces(V, F)))
    return out


MESHES = _meshes()
IDS = [name for name, _, _ in MESHES]
UNIT_SCALE = [mesh for mesh in MESHES if mesh[0].endswith("@1")]
DEGENERATE = [mesh for mesh in MESHES if mesh[0].endswith("+degenerate")]
NONDEGENERATE = [mesh for mesh in MESHES if not mesh[0].endswith("+degenerate")]


def _c(V, F):
    return np.ascontiguousarray(V, dtype=np.float64), np.ascontiguousarray(F, dtype=np.int64)


def _assert_close(got, want, rtol=RTOL):
    """``|got - want| <= rtol * max|want|`` entry by entry (the arrays' own scale)."""
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape
    scale = np.abs(want).max() if want.size else 0.0
    assert np.array_equal(np.isnan(got), np.isnan(want))
    ok = ~np.isnan(want)
    assert (np.abs(got[ok] - want[ok]) <= rtol * scale).all(), np.abs(got[ok] - want[ok]).max() / scale


# --------------------------------------------------------------------------------------
# every kernel has a twin
# --------------------------------------------------------------------------------------

def _kernel_names(module):
    return sorted(name for name, obj in vars(module).items()
                  if not name.startswith("_") and hasattr(obj, "py_func"))


def test_every_compiled_kernel_has_a_numpy_twin():
    kernels = _kernel_names(_kernels) + _kernel_names(_bvh)
    assert len(kernels) >= 12
    missing = [name for name in kernels if not callable(getattr(ref, name, None))]
    assert not missing, f"compiled kernels without a NumPy twin in ddg._reference: {missing}"
    assert set(ref.__all__) == set(kernels)


def test_reference_docstrings_state_shapes():
    for name in ref.__all__:
        doc = getattr(ref, name).__doc__
        assert doc and ("(m" in doc or "(n" in doc or "(k" in doc or "(t" in doc), name


# --------------------------------------------------------------------------------------
# per-face geometry
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
@pytest.mark.parametrize("unit", [False, True])
def test_face_kernel(name, V, F, unit):
    V, F = _c(V, F)
    m = len(F)
    dbl, cross, dots, sqlen = np.empty(m), np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
    cut = m // 3  # two blocks, as on two threads
    for lo, hi in ((0, cut), (cut, m)):
        _kernels.face_kernel(V, F, lo, hi, unit, dbl, cross, dots, sqlen)
    for got, want in zip((dbl, cross, dots, sqlen), ref.face_kernel(V, F, unit)):
        assert np.array_equal(got, want)
    # the areas-only call leaves the other arrays out
    only = np.empty(m)
    _kernels.face_kernel(V, F, 0, m, unit, only, np.empty((0, 3)), np.empty((0, 3)), np.empty((0, 3)))
    assert np.array_equal(only, dbl)


@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_scaled_face_areas(name, V, F):
    V, F = _c(V, F)
    m = len(F)
    for scale in (0.5, 1.0, 2.0**-60):
        out = np.empty(m)
        _kernels.scaled_face_areas(V, F, 0, m // 2, scale, out)
        _kernels.scaled_face_areas(V, F, m // 2, m, scale, out)
        assert np.array_equal(out, ref.scaled_face_areas(V, F, scale))


def test_face_kernels_skip_and_count_faces_with_indices_out_of_range():
    V, F = _c(*ddg.icosphere(2))
    m, n = len(F), len(V)
    G = F.copy()
    G[[3, 40], 1] = n  # one past the end
    G[41, 2] = -1
    G[77] = [-5, n + 3, 2]
    bad = [3, 40, 41, 77]
    good = np.setdiff1d(np.arange(m), bad)
    out = np.full(m, -1.0)
    assert _kernels.scaled_face_areas(V, G, 0, m, 0.5, out) == 4
    assert (out[bad] == -1.0).all()  # skipped: not written
    assert np.array_equal(out[good], ref.scaled_face_areas(V, F, 0.5)[good])
    arrays = np.full(m, -1.0), np.full((m, 3), -1.0), np.full((m, 3), -1.0), np.full((m, 3), -1.0)
    assert _kernels.face_kernel(V, G, 0, m // 2, True, *arrays) + \
        _kernels.face_kernel(V, G, m // 2, m, True, *arrays) == 4
    for got, want in zip(arrays, ref.face_kernel(V, F, True)):
        assert (got[bad] == -1.0).all()
        assert np.array_equal(got[good], want[good])
    assert _kernels.scaled_face_areas(V, F, 0, m, 0.5, out) == 0
    assert _kernels.face_kernel(V, F, 0, m, True, *arrays) == 0


def test_degenerate_faces_have_the_values_the_kernel_defines():
    V, F = _c(*_with_degenerate_faces(*ddg.icosphere(1)))
    dbl, unit, dots, sqlen = ref.face_kernel(V, F, unit=True)
    zero, tiny = slice(len(F) - 6, len(F) - 3), slice(len(F) - 3, None)
    assert (dbl[zero] == 0).all() and (unit[zero] == 0).all()  # normals left unscaled: 0
    assert (dbl[tiny] > 0).all() and (dbl[tiny] < 1e-11).all()
    assert np.allclose(np.linalg.norm(unit[tiny], axis=1), 1.0, rtol=1e-15, atol=0)
    assert np.isfinite(dots).all() and np.isfinite(sqlen).all()
    for got, want in zip(ref.face_kernel(V, F, unit=True), _kernel_face_quantities(V, F, True)):
        assert np.array_equal(got, want)
    _, W, bad = ref.vertex_normal_terms(V, F, 2)
    assert bad == ZERO_AREA and (W[zero] == 0).all() and (W[tiny] > 0).any()


def _kernel_face_quantities(V, F, unit):
    m = len(F)
    out = np.empty(m), np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
    _kernels.face_kernel(V, F, 0, m, unit, *out)
    return out


# --------------------------------------------------------------------------------------
# vertex normals
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
@pytest.mark.parametrize("mixed", [False, True])
def test_vertex_area_sums(name, V, F, mixed):
    V, F = _c(V, F)
    out = np.zeros(len(V))
    bad = _kernels.vertex_area_sums(V, F, mixed, out)
    want, want_bad = ref.vertex_area_sums(V, F, mixed)
    assert bad == want_bad
    assert bad >= ZERO_AREA if "degenerate" in name else bad == 0
    assert np.array_equal(out, want)


@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
@pytest.mark.parametrize("mode", [0, 1, 2])
def test_vertex_normal_sums(name, V, F, mode):
    V, F = _c(V, F)
    out = np.zeros((len(V), 3))
    bad = _kernels.vertex_normal_sums(V, F, mode, out)
    want, want_bad = ref.vertex_normal_sums(V, F, mode)
    assert bad == want_bad
    assert bad >= ZERO_AREA if "degenerate" in name else bad == 0
    if mode == 2:  # corner angles by atan2: NumPy's and the C library's may differ in the last bit
        _assert_close(out, want)
    else:
        assert np.array_equal(out, want)


@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
@pytest.mark.parametrize("mode", [0, 1, 2])
def test_vertex_normal_terms_and_gather(name, V, F, mode):
    V, F = _c(V, F)
    n, m = len(V), len(F)
    N, W = np.empty((m, 3)), np.empty((m, 3))
    cut = (2 * m) // 3
    bad = _kernels.vertex_normal_terms(V, F, 0, cut, mode, N, W)
    bad += _kernels.vertex_normal_terms(V, F, cut, m, mode, N, W)
    N_ref, W_ref, bad_ref = ref.vertex_normal_terms(V, F, mode)
    assert bad == bad_ref
    assert np.array_equal(N, N_ref)
    if mode == 2:
        _assert_close(W, W_ref)
    else:
        assert np.array_equal(W, W_ref)
    # the gather, in two vertex blocks, from the kernel's own terms: bit for bit
    out = np.zeros((n, 3))
    for vlo, vhi in ((0, n // 2), (n // 2, n)):
        _kernels.vertex_normal_gather(F, N, W, vlo, vhi, out)
        block = np.zeros((n, 3))
        _kernels.vertex_normal_gather(F, N, W, vlo, vhi, block)
        assert np.array_equal(block, ref.vertex_normal_gather(F, N, W, n, vlo, vhi))
    assert np.array_equal(out, ref.vertex_normal_gather(F, N, W, n))
    # the threaded route (terms, then gather) gives the fused sums exactly
    fused = np.zeros((n, 3))
    _kernels.vertex_normal_sums(V, F, mode, fused)
    assert np.array_equal(out, fused)


@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_normalize_rows(name, V, F):
    V, F = _c(V, F)
    X, _ = ref.vertex_normal_sums(V, F, 1)
    X[::7] = 0.0  # rows of zero length are counted and left
    want, want_bad = ref.normalize_rows(X)
    got = X.copy()
    assert _kernels.normalize_rows(got) == want_bad >= len(X[::7])
    assert np.array_equal(got, want)


def test_normalize_rows_counts_non_finite_rows():
    # (1e-300)**2 underflows to 0: so short a row counts as zero length (the callers
    # rescale V by a power of two first, see ddg.geometry)
    X = np.array([[3.0, 4, 0], [np.nan, 0, 0], [0, 0, 0], [1e-300, 0, 0], [1e-150, 0, 0]])
    want, bad = ref.normalize_rows(X)
    got = X.copy()
    assert _kernels.normalize_rows(got) == bad == 3
    assert np.array_equal(got, want, equal_nan=True)


# --------------------------------------------------------------------------------------
# the cotan matrix
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F", NONDEGENERATE, ids=[m[0] for m in NONDEGENERATE])
def test_cotan_csr(name, V, F):
    V, F = _c(V, F)
    dbl, _, dots, _ = ref.face_kernel(V, F)
    cot = dots / dbl[:, None]
    got = _kernels.cotan_csr(F, cot, len(V))
    want = ref.cotan_csr(F, cot, len(V))
    for g, w in zip(got, want):
        assert g.dtype == w.dtype
        assert np.array_equal(g, w)


def test_cotan_csr_with_repeated_entries_and_an_isolated_vertex():
    # the kernel also assembles face lists that are not manifold: a face given twice sums
    # its weights, a vertex without faces gets an empty row but for its zero diagonal
    V, F = _c(*ddg.icosphere(1))
    F2 = np.vstack([F, F[:3]])
    cot = np.random.default_rng(0).normal(size=(len(F2), 3))
    for g, w in zip(_kernels.cotan_csr(F2, cot, len(V) + 1), ref.cotan_csr(F2, cot, len(V) + 1)):
        assert np.array_equal(g, w)


# --------------------------------------------------------------------------------------
# input checks
# --------------------------------------------------------------------------------------

def test_index_bounds_equal_faces_and_finite_max_abs():
    rng = np.random.default_rng(7)
    for idx in (rng.integers(-5, 10**6, 1001), np.array([3]), np.arange(10)[::-1]):
        assert tuple(_kernels.index_bounds(idx)) == tuple(ref.index_bounds(idx))
    a = rng.integers(0, 50, 300)
    for b in (a.copy(), a.astype(np.int32)):
        assert _kernels.equal_faces(a, b) is ref.equal_faces(a, b) is True
    b = a.copy()
    b[-1] += 1
    assert _kernels.equal_faces(a, b) is ref.equal_faces(a, b) is False
    for x in (rng.normal(size=500) * 1e200, -np.abs(rng.normal(size=9)), np.zeros(0),
              np.array([1.0, np.inf]), np.array([-np.inf, 2.0]), np.array([np.nan, 1.0])):
        m, finite = _kernels.finite_max_abs(x)
        m_ref, finite_ref = ref.finite_max_abs(x)
        assert finite is finite_ref
        if finite:
            assert m == m_ref


def _defect(F, n):
    F = np.ascontiguousarray(F, dtype=np.int64)
    code = _kernels.connectivity_defect(F, n, np.empty(F.size, np.int64))
    assert _kernels.connectivity_defect(F, n, np.empty(F.size, np.int32)) == code  # the int32 scratch
    return code


_TOPOLOGY_MESHES = [mesh for mesh in UNIT_SCALE] + [("icosphere5", *ddg.icosphere(5)),
                                                     ("octahedron", *ddg.octahedron())]


@pytest.mark.parametrize("name, V, F", _TOPOLOGY_MESHES, ids=[m[0] for m in _TOPOLOGY_MESHES])
def test_topology_arrays(name, V, F):
    F = np.ascontiguousarray(F, dtype=np.int64)
    got = _kernels.topology_arrays(F, len(V), _kernels.topology_buffers(len(F), len(V)))
    want = ref.topology_arrays(F, len(V))
    assert got[0] == want[0] == 0
    for a, b in zip(got[1:], want[1:]):
        assert a.dtype == b.dtype and np.array_equal(a, b)


@pytest.mark.parametrize("name, V, F", UNIT_SCALE, ids=[m[0] for m in UNIT_SCALE])
def test_topology_arrays_on_damaged_meshes(name, V, F):
    """Faces flipped, removed, doubled, vertices merged or dropped: the same first defect."""
    n = len(V)
    rng = np.random.default_rng(12)
    seen = set()
    for trial in range(50):
        G = np.ascontiguousarray(F, dtype=np.int64).copy()
        kind = trial % 5
        size = n
        if kind == 0:
            f = rng.integers(0, len(G), rng.integers(1, 4))
            G[f] = G[f, ::-1]
        elif kind == 1:
            G = np.delete(G, rng.integers(0, len(G), rng.integers(1, 6)), axis=0)
        elif kind == 2:
            G = np.vstack([G, G[rng.integers(0, len(G), 1)][:, [1, 2, 0]]])
        elif kind == 3:  # vertex a merged into b, and removed
            a, b = rng.choice(n, 2, replace=False)
            G = np.where(G == a, b, G)
            G = G - (G > a)
            size = n - 1
        else:
            size = n + 1
            G[rng.integers(0, len(G))] = G[rng.integers(0, len(G)), [0, 0, 1]] if trial % 10 == 4 else G[0]
        G = np.ascontiguousarray(G)
        code = ref.topology_arrays(G, size)[0]
        assert _kernels.topology_arrays(G, size, _kernels.topology_buffers(len(G), size))[0] == code, (trial, kind)
        seen.add(code)
    assert len(seen) >= 3, seen


def _fan(k, lift=0.0):
    """A disk of ``k`` triangles around vertex 0 (valence ``k``), apex lifted by ``lift``."""
    t = 2 * np.pi * np.arange(k) / k
    V = np.vstack([[0, 0, lift], np.column_stack([np.cos(t), np.sin(t), np.zeros(k)])])
    F = np.column_stack([np.zeros(k, int), 1 + np.arange(k), 1 + (np.arange(k) + 1) % k])
    return V, F


def test_connectivity_defect_by_hand():
    for k in (5, 30):  # 30 > 24: the kernel's sorted branch for high valence
        _, F = _fan(k)
        n = k + 1
        assert _defect(F, n) == ref.connectivity_defect(F, n) == 0
        flipped = F.copy()
        flipped[2] = flipped[2, ::-1]
        assert _defect(flipped, n) == ref.connectivity_defect(flipped, n) == 2
        twice = np.vstack([F, F[:1]])
        assert _defect(twice, n) == ref.connectivity_defect(twice, n) == 2
        gap = np.delete(F, [1, 1 + k // 2], axis=0)  # two fans at the centre
        assert _defect(gap, n) == ref.connectivity_defect(gap, n) == 3
        assert _defect(F, n + 1) == ref.connectivity_defect(F, n + 1) == 4
        repeated = np.vstack([F, [[1, 1, 2]]])
        assert _defect(repeated, n + 1) == ref.connectivity_defect(repeated, n + 1) == 1
    # a bowtie: two fans that share only vertex 0
    bowtie = np.array([[0, 1, 2], [0, 3, 4]])
    assert _defect(bowtie, 5) == ref.connectivity_defect(bowtie, 5) == 3


@pytest.mark.parametrize("name, V, F", UNIT_SCALE, ids=[m[0] for m in UNIT_SCALE])
def test_connectivity_defect_on_damaged_meshes(name, V, F):
    """Faces flipped, removed, doubled, vertices merged: kernel and twin name the same defect."""
    n = len(V)
    rng = np.random.default_rng(11)
    assert _defect(F, n) == ref.connectivity_defect(F, n) == 0
    seen = set()
    for trial in range(60):
        G = F.copy()
        kind = trial % 4
        if kind == 0:
            f = rng.integers(0, len(G), rng.integers(1, 4))
            G[f] = G[f, ::-1]
        elif kind == 1:
            G = np.delete(G, rng.integers(0, len(G), rng.integers(1, 6)), axis=0)
        elif kind == 2:
            G = np.vstack([G, G[rng.integers(0, len(G), 1)][:, [1, 2, 0]]])
        else:  # vertex a merged into b, and removed
            a, b = rng.choice(n, 2, replace=False)
            G = np.where(G == a, b, G)
            G = G - (G > a)
        size = n - 1 if kind == 3 else n
        code = ref.connectivity_defect(G, size)
        assert _defect(G, size) == code, (trial, kind)
        seen.add(code)
    assert {2, 3}.issubset(seen)


# --------------------------------------------------------------------------------------
# the bounding-volume hierarchy and closest points
# --------------------------------------------------------------------------------------

def _boxes(V, F):
    X = V[F]
    return np.ascontiguousarray(X.min(axis=1)), np.ascontiguousarray(X.max(axis=1))


def _check_tree(lo, hi, tree):
    """The properties that define the tree of ddg._bvh.build (see ddg._reference.build)."""
    node_lo, node_hi, child, start, end, order = tree
    assert np.array_equal(np.sort(order), np.arange(len(lo)))  # a permutation
    cen = 0.5 * (lo + hi)
    for node in range(len(child)):
        faces = order[start[node]:end[node]]
        assert np.array_equal(node_lo[node], lo[faces].min(axis=0))
        assert np.array_equal(node_hi[node], hi[faces].max(axis=0))
        if child[node] < 0:
            assert 1 <= len(faces) <= _bvh.LEAF_SIZE
            continue
        left, right = child[node], child[node] + 1
        mid = (start[node] + end[node]) // 2
        assert (start[left], end[left], start[right], end[right]) == (start[node], mid, mid, end[node])
        spread = cen[faces].max(axis=0) - cen[faces].min(axis=0)
        axis = int(np.argmax(spread))
        assert cen[order[start[node]:mid], axis].max() <= cen[order[mid:end[node]], axis].min()


@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_tree_is_the_median_split_tree(name, V, F):
    V, F = _c(V, F)
    lo, hi = _boxes(V, F)
    got = _bvh.build(lo, hi)
    want = ref.build(lo, hi, _bvh.LEAF_SIZE)
    for g, w in zip(got[2:5], want[2:5]):  # child, start, end
        assert np.array_equal(g, w)
    assert np.array_equal(got[0][0], want[0][0]) and np.array_equal(got[1][0], want[1][0])
    _check_tree(lo, hi, got)
    _check_tree(lo, hi, want)


def _tree(V, F):
    return _bvh.build(*_boxes(V, F))


def _query_points(V, rng, k=150):
    diam = np.ptp(V, axis=0).max()
    centre = V.mean(axis=0)
    P = centre + diam * rng.uniform(-0.8, 0.8, (k, 3))
    near = V[rng.integers(0, len(V), k // 3)] + 1e-3 * diam * rng.normal(size=(k // 3, 3))
    return np.ascontiguousarray(np.vstack([P, near, V[:10]])), diam


@pytest.mark.parametrize("name, V, F", MESHES, ids=IDS)
def test_closest_points(name, V, F):
    V, F = _c(V, F)
    P, diam = _query_points(V, np.random.default_rng(3))
    k = len(P)
    Q, face, d2 = np.empty((k, 3)), np.empty(k, np.int64), np.empty(k)
    _bvh.closest_points(P, V, F, *_tree(V, F), 0, k, Q, face, d2)
    Q_ref, _, d2_ref = ref.closest_points(P, V, F)
    assert (np.abs(np.sqrt(d2) - np.sqrt(d2_ref)) <= RTOL * diam).all()
    assert (np.abs(Q - Q_ref) <= RTOL * diam).all() or _ties_only(P, V, F, Q, Q_ref, d2_ref, diam)
    # the face found is a nearest one: its own distance is the minimum
    X = V[F[face]]
    own = ((ref.closest_on_triangle(P, X[:, 0], X[:, 1], X[:, 2]) - P) ** 2).sum(axis=1)
    assert (np.abs(np.sqrt(own) - np.sqrt(d2_ref)) <= RTOL * diam).all()


def _ties_only(P, V, F, Q, Q_ref, d2_ref, diam):
    """Where the closest points differ, both must be at the minimal distance (several nearest)."""
    far = np.abs(Q - Q_ref).max(axis=1) > RTOL * diam
    d = np.linalg.norm(Q[far] - P[far], axis=1)
    return bool((np.abs(d - np.sqrt(d2_ref[far])) <= RTOL * diam).all())


@pytest.mark.parametrize("name, V, F", UNIT_SCALE + DEGENERATE, ids=[m[0] for m in UNIT_SCALE + DEGENERATE])
def test_triangle_upper_bounds(name, V, F):
    V, F = _c(V, F)
    rng = np.random.default_rng(8)
    diam = np.ptp(V, axis=0).max()
    centres = V[rng.integers(0, len(V), 30)]
    T = np.ascontiguousarray(centres[:, None] + 0.05 * diam * rng.normal(size=(30, 3, 3)))
    want = ref.triangle_upper_bounds(T, V, F)
    for hint in (np.full((30, 3), -1), rng.integers(0, len(F), (30, 3))):
        out = np.empty(30)
        _bvh.triangle_upper_bounds(T, np.ascontiguousarray(hint, dtype=np.int64), V, F, *_tree(V, F),
                                   0, 30, out)
        assert (np.abs(np.sqrt(out) - np.sqrt(want)) <= RTOL * diam).all()


def _triangle_cases(rng, k=400):
    """Triangles of every kind with points in every region of each."""
    A = rng.normal(size=(k, 3))
    B = A + rng.normal(size=(k, 3))
    C = A + rng.normal(size=(k, 3))
    kind = np.arange(k) % 5
    C[kind == 1] = B[kind == 1]                                          # two equal corners
    C[kind == 2] = A[kind == 2] + 0.3 * (B[kind == 2] - A[kind == 2])    # collinear
    C[kind == 3] = A[kind == 3] + 1e-15 * (C[kind == 3] - A[kind == 3]) + 0.5 * (B[kind == 3] - A[kind == 3])
    B[kind == 4] = A[kind == 4]                                          # a point
    C[kind == 4] = A[kind == 4]
    P = A + 2.0 * rng.normal(size=(k, 3))
    return P, A, B, C


def test_closest_on_triangle_pointwise():
    P, A, B, C = _triangle_cases(np.random.default_rng(12))
    want = ref.closest_on_triangle(P, A, B, C)
    got = np.array([_bvh.closest_on_triangle(*P[t], *A[t], *B[t], *C[t]) for t in range(len(P))])
    scale = np.abs(np.stack([P, A, B, C])).max()
    assert (np.abs(got - want) <= RTOL * scale).all()
