"""Per-element geometry: worked examples, identities, invariances, libigl agreement."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
from ddg import _reference
from conftest import all_meshes, closed_meshes, random_rotation, shared_mesh_path

RIGHT_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
RIGHT_F = np.array([[0, 1, 2]])


# --------------------------------------------------------------------------------------
# worked by hand
# --------------------------------------------------------------------------------------

def test_one_right_triangle():
    # every value below is reached exactly (0 measured): tolerances of a few rounding units
    assert ddg.face_areas(RIGHT_V, RIGHT_F) == pytest.approx([0.5], rel=1e-15, abs=0)
    assert np.allclose(ddg.face_normals(RIGHT_V, RIGHT_F), [[0, 0, 1]], rtol=0, atol=1e-15)
    assert np.allclose(ddg.corner_angles(RIGHT_V, RIGHT_F), [[np.pi / 2, np.pi / 4, np.pi / 4]],
                       rtol=0, atol=1e-15)
    assert np.allclose(ddg.corner_cotangents(RIGHT_V, RIGHT_F), [[0, 1, 1]], rtol=0, atol=1e-15)
    # the edge opposite corner c, counter-clockwise
    E = ddg.face_edge_vectors(RIGHT_V, RIGHT_F)[0]
    assert np.allclose(E, [[-1, 1, 0], [0, -1, 0], [1, 0, 0]], rtol=0, atol=1e-15)
    assert np.allclose(ddg.face_edge_lengths(RIGHT_V, RIGHT_F), [[np.sqrt(2), 1, 1]], rtol=0, atol=1e-15)
    # right angle: the circumcentre is the midpoint of the hypotenuse, Voronoi = mixed
    assert np.allclose(ddg.vertex_areas(RIGHT_V, RIGHT_F, "voronoi"), [0.25, 0.125, 0.125], rtol=0, atol=1e-15)
    assert np.allclose(ddg.vertex_areas(RIGHT_V, RIGHT_F, "mixed"), [0.25, 0.125, 0.125], rtol=0, atol=1e-15)
    assert np.allclose(ddg.vertex_areas(RIGHT_V, RIGHT_F, "barycentric"), [1 / 6] * 3, rtol=0, atol=1e-15)


def test_obtuse_triangle_areas_by_hand():
    # angle 120 degrees at vertex 0, sides 1, 1
    V = np.array([[0.0, 0, 0], [1, 0, 0], [np.cos(2 * np.pi / 3), np.sin(2 * np.pi / 3), 0]])
    F = np.array([[0, 1, 2]])
    A = np.sqrt(3) / 4
    assert ddg.face_areas(V, F)[0] == pytest.approx(A, rel=1e-14, abs=0)  # 1.3e-16 measured
    assert np.allclose(ddg.vertex_areas(V, F, "mixed"), [A / 2, A / 4, A / 4], rtol=0, atol=5e-15)
    # circumcentric parts: cot(120) = -1/sqrt(3), cot(30) = sqrt(3); |edges|^2 = 1, 1, 3
    c30, c120 = np.sqrt(3), -1 / np.sqrt(3)
    # corner c gets (1/8)(|e_{c+1}|^2 cot_{c+1} + |e_{c+2}|^2 cot_{c+2})
    vor = [(1 * c30 + 1 * c30) / 8, (1 * c30 + 3 * c120) / 8, (3 * c120 + 1 * c30) / 8]
    assert np.allclose(vor, [A, 0, 0], rtol=0, atol=1e-14)  # the circumcentre lies on the far side of edge (1, 2)
    assert np.allclose(ddg.vertex_areas(V, F, "voronoi"), vor, rtol=0, atol=1e-15)


def test_regular_tetrahedron_dihedral_angle():
    V, F = ddg.tetrahedron()
    interior = np.arccos(1 / 3)  # angle between the faces
    assert np.allclose(ddg.dihedral_angles(V, F), np.pi - interior, rtol=0, atol=5e-14)  # 2.2e-16 measured
    assert np.allclose(ddg.dihedral_angles(V, F, signed=True), np.pi - interior, rtol=0, atol=5e-14)


def test_signed_dihedral_ridge_and_ravine():
    # two triangles over the edge (0, 1) along x; the flap vertices bend down (ridge) or up
    for z, sign in ((-0.5, 1), (0.5, -1)):
        V = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 1, z], [0.5, -1, z]])
        F = np.array([[0, 1, 2], [1, 0, 3]])
        t = ddg.Topology(F)
        e = int(np.flatnonzero((t.edges == [0, 1]).all(axis=1))[0])
        phi = ddg.dihedral_angles(V, F, signed=True)
        expected = 2 * np.arctan2(abs(z), 1.0)
        assert phi[e] == pytest.approx(sign * expected, rel=1e-15, abs=0)  # 0 measured
        assert ddg.dihedral_angles(V, F)[e] == pytest.approx(expected, rel=1e-15, abs=0)
        # boundary edges carry zero
        assert np.all(phi[t.is_boundary_edge] == 0)


def test_dihedral_on_a_mesh_with_concave_edges():
    V, F = ddg.genus_surface(2, subdivisions=0)
    phi = ddg.dihedral_angles(V, F, signed=True)
    vals = np.round(phi / (np.pi / 2), 12)
    # a union of cubes: flat (0), convex (+90 deg) and concave (-90 deg) edges only
    assert set(np.unique(vals)) == {-1.0, 0.0, 1.0}
    convex_polytope = ddg.icosphere(2)
    assert (ddg.dihedral_angles(*convex_polytope, signed=True) > 0).all()


def test_flat_dihedral_angle_is_exactly_zero():
    V, F = ddg.grid(5, 5, "jittered", seed=3)
    assert np.abs(ddg.dihedral_angles(V, F, signed=True)).max() == 0.0


# --------------------------------------------------------------------------------------
# identities over families of meshes
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_vertex_areas_sum_to_the_area(name, V, F):
    total = ddg.surface_area(V, F)
    for kind in ("barycentric", "voronoi", "mixed"):
        A = ddg.vertex_areas(V, F, kind)
        assert A.sum() == pytest.approx(total, rel=5e-14, abs=0), kind  # 3.8e-16 measured
    assert (ddg.vertex_areas(V, F, "mixed") > 0).all()


@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_corner_angles_sum_to_pi(name, V, F):
    theta = ddg.corner_angles(V, F)
    assert np.allclose(theta.sum(axis=1), np.pi, rtol=0, atol=1e-13)
    cot = ddg.corner_cotangents(V, F)
    assert np.allclose(cot, 1 / np.tan(theta), rtol=0, atol=2e-13)  # 1.3e-15 measured, |cot| <= 15


def test_mixed_equals_voronoi_without_obtuse_triangles():
    V, F = ddg.icosphere(3)
    assert ddg.corner_angles(V, F).max() < np.pi / 2
    assert np.allclose(ddg.vertex_areas(V, F, "mixed"), ddg.vertex_areas(V, F, "voronoi"), rtol=1e-14, atol=0)


def test_voronoi_parts_go_negative_on_obtuse_meshes():
    V, F = ddg.grid(8, 8, "delaunay", seed=5)
    assert ddg.corner_angles(V, F).max() > np.pi / 2
    # on a non-Delaunay mesh the circumcentric cell of a vertex can be negative
    V = np.array([[0.0, 0, 0], [2, 0, 0], [1, 0.1, 0], [1, -0.1, 0]])
    F = np.array([[0, 3, 1], [0, 1, 2]])  # two flat obtuse triangles: edge (0, 1) is long
    vor = ddg.vertex_areas(V, F, "voronoi")
    mixed = ddg.vertex_areas(V, F, "mixed")
    assert vor.min() < 0 < mixed.min()
    assert vor.sum() == pytest.approx(mixed.sum(), rel=1e-12, abs=0)  # 5.3e-15 measured


@pytest.mark.parametrize("name, V, F, genus", closed_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_closed_meshes_are_outward(name, V, F, genus):
    # divergence theorem: (1/3) sum_f A_f n_f . x_f = enclosed volume > 0
    N = ddg.face_normals(V, F)
    A = ddg.face_areas(V, F)
    vol = np.sum(A * np.einsum("fi,fi->f", N, V[F].mean(axis=1))) / 3
    assert vol > 0
    # the area-weighted normals of a closed surface cancel
    assert np.allclose((A[:, None] * N).sum(axis=0), 0, rtol=0, atol=5e-13)  # 4.8e-15 measured


def _normal_orders(meshes, weighting):
    errs = []
    for V, F in meshes:
        exact = ddg.ExactSphere().normal(V)
        errs.append(np.linalg.norm(ddg.vertex_normals(V, F, weighting) - exact, axis=1).max())
    errs = np.array(errs)
    return np.log2(errs[:-1] / errs[1:])  # h halves from one mesh to the next


# tol: about 2-3 times the measured |order - nominal| of the last refinement
@pytest.mark.parametrize("weighting, order, tol", [
    ("uniform", 1, 1e-2),  # 1.0031 measured
    ("area", 1, 5e-3),     # 1.0022
    ("angle", 2, 5e-3),    # 1.9986
])
def test_vertex_normal_convergence_orders_on_the_uv_sphere(weighting, order, tol):
    # max-norm error of the unit normal under refinement (h -> h/2): measured order
    orders = _normal_orders([ddg.uv_sphere(n, 2 * n) for n in (16, 32, 64, 128)], weighting)
    assert abs(orders[-1] - order) < tol, orders


@pytest.mark.parametrize("weighting, tol", [
    ("uniform", 1e-2),  # 0.9959 measured
    ("area", 1e-5),     # 1.0000049
    ("angle", 2e-4),    # 0.999944
])
def test_vertex_normals_on_the_icosphere_converge_at_first_order(weighting, tol):
    # the icosphere's triangles are not symmetric about their vertices: only O(h)
    orders = _normal_orders([ddg.icosphere(s) for s in (3, 4, 5, 6)], weighting)
    assert abs(orders[-1] - 1) < tol, orders


def test_vertex_normals_on_the_torus_converge_at_second_order():
    torus = ddg.ExactTorus(1.0, 0.4)
    errs = []
    for n in (24, 48, 96):
        V, F = ddg.torus(1.0, 0.4, n, n // 2, diagonal="alternating")
        N = ddg.vertex_normals(V, F, "angle")
        errs.append(np.linalg.norm(N - torus.normal(V), axis=1).max())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(orders - 2) < 0.03), orders  # 1.987, 1.997 measured


def test_angle_weighted_normal_ignores_the_triangulation_of_flat_parts():
    # a cube corner: three flat quadrants meet at the origin; split them differently
    def corner(splits):
        P = [np.zeros(3)]
        F = []
        axes = [(0, 1), (1, 2), (2, 0)]
        for (a, b), k in zip(axes, splits):
            start = len(P)
            for t in np.linspace(0, np.pi / 2, k + 1):
                p = np.zeros(3)
                p[a], p[b] = np.cos(t), np.sin(t)
                P.append(p)
            F += [[0, start + i, start + i + 1] for i in range(k)]
        # the quadrants share their rims on the axes: one fan of faces around the corner
        P, inv = np.unique(np.round(np.array(P), 12), axis=0, return_inverse=True)
        return P, inv.reshape(-1)[np.array(F)]

    normals = {w: [] for w in ("uniform", "area", "angle")}
    for splits in [(1, 1, 1), (3, 1, 2), (5, 4, 1)]:
        V, F = corner(splits)
        o = int(np.flatnonzero((V == 0).all(axis=1))[0])
        for w in normals:
            normals[w].append(ddg.vertex_normals(V, F, w)[o])
    ang = np.array(normals["angle"])
    assert np.allclose(ang, ang[0], rtol=0, atol=1e-15)  # 0 measured
    assert np.allclose(ang[0], np.ones(3) / np.sqrt(3), rtol=0, atol=1e-15)
    # the uniform normals do depend on the splits: they differ by up to 0.42 (measured)
    assert not np.allclose(np.array(normals["uniform"]), normals["uniform"][0], rtol=0, atol=0.2)


# --------------------------------------------------------------------------------------
# invariances
# --------------------------------------------------------------------------------------

def _quantities(V, F):
    return {
        "areas": ddg.face_areas(V, F),
        "angles": ddg.corner_angles(V, F),
        "lengths": ddg.edge_lengths(V, F),
        "dihedral": ddg.dihedral_angles(V, F, signed=True),
        "mixed": ddg.vertex_areas(V, F, "mixed"),
        "voronoi": ddg.vertex_areas(V, F, "voronoi"),
        "fn": ddg.face_normals(V, F),
        "vn_angle": ddg.vertex_normals(V, F, "angle"),
        "vn_area": ddg.vertex_normals(V, F, "area"),
        "vn_uniform": ddg.vertex_normals(V, F, "uniform"),
    }


@pytest.mark.parametrize("mesh", ["torus", "grid"])
def test_rigid_motion_invariance(mesh, rng):
    V, F = ddg.torus(1, 0.4, 16, 8, diagonal="random", seed=1) if mesh == "torus" else ddg.grid(6, 6, "delaunay", seed=4)
    Q = random_rotation(rng)
    b = rng.normal(size=3)
    q0 = _quantities(V, F)
    q1 = _quantities(V @ Q.T + b, F)
    for key in ("areas", "angles", "lengths", "dihedral", "mixed", "voronoi"):
        assert np.allclose(q0[key], q1[key], rtol=0, atol=5e-13), key  # 4.4e-15 measured
    for key in ("fn", "vn_angle", "vn_area", "vn_uniform"):
        assert np.allclose(q0[key] @ Q.T, q1[key], rtol=0, atol=5e-13), key  # 3.8e-15 measured


def test_reflection_flips_the_sign_of_dihedral_angles_only_with_orientation():
    V, F = ddg.torus(1, 0.4, 12, 8)
    phi = ddg.dihedral_angles(V, F, signed=True)
    Vr = V * [1, 1, -1]  # a reflection turns outward normals inward ...
    assert np.allclose(ddg.dihedral_angles(Vr, F, signed=True), -phi, rtol=0, atol=1e-15)  # 0 measured
    Fr = F[:, [0, 2, 1]]  # ... and reversing the faces turns them back
    t, tr = ddg.Topology(F), ddg.Topology(Fr)
    assert np.array_equal(t.edges, tr.edges)
    assert np.allclose(ddg.dihedral_angles(Vr, Fr, signed=True), phi, rtol=0, atol=1e-15)


@pytest.mark.parametrize("s", [1e-6, 0.5, 3.0, 1e6])
def test_scaling(s):
    V, F = ddg.grid(5, 5, "delaunay", seed=9)
    V = V + 0.1 * np.sin(3 * V[:, [1, 2, 0]])
    q0, q1 = _quantities(V, F), _quantities(s * V, F)
    for key, power in [("areas", 2), ("mixed", 2), ("voronoi", 2), ("lengths", 1), ("angles", 0),
                       ("dihedral", 0), ("fn", 0), ("vn_angle", 0), ("vn_area", 0)]:
        # 4.4e-15 * s**power measured (the angles)
        assert np.allclose(q1[key], s**power * q0[key], rtol=0, atol=5e-13 * s**power), key


def test_permutation_of_vertices_and_faces(rng):
    V, F = ddg.torus(1, 0.35, 14, 7, diagonal="random", seed=2)
    pv, pf = rng.permutation(len(V)), rng.permutation(len(F))
    inv = np.argsort(pv)
    V2, F2 = V[pv], inv[F][pf]
    q0, q1 = _quantities(V, F), _quantities(V2, F2)
    # per-face values are the same floating-point operations: 0 measured
    for key in ("areas", "fn"):
        assert np.allclose(q0[key][pf], q1[key], rtol=0, atol=1e-15), key
    assert np.allclose(q0["angles"][pf], q1["angles"], rtol=0, atol=1e-15)
    for key in ("mixed", "voronoi", "vn_angle", "vn_area", "vn_uniform"):
        assert np.allclose(q0[key][pv], q1[key], rtol=0, atol=5e-14), key  # 2.2e-16 measured
    # edges: compare as dictionaries keyed by the (renumbered) vertex pair
    e0 = {tuple(sorted(e)): (l, d) for e, l, d in zip(inv[ddg.Topology(F).edges], q0["lengths"], q0["dihedral"])}
    e1 = {tuple(e): (l, d) for e, l, d in zip(ddg.Topology(F2).edges, q1["lengths"], q1["dihedral"])}
    assert e0.keys() == e1.keys()
    assert all(np.allclose(e0[k], e1[k], rtol=0, atol=1e-15) for k in e0)  # 0 measured


def test_topology_argument_gives_the_same_results():
    V, F = ddg.torus(1, 0.4, 10, 6)
    t = ddg.Topology(F)
    for fn in (ddg.face_areas, ddg.face_normals, ddg.corner_angles, ddg.vertex_areas,
               ddg.vertex_normals, ddg.dihedral_angles, ddg.edge_lengths):
        assert np.array_equal(fn(V, F), fn(V, t)), fn.__name__
    with pytest.raises(ddg.MeshError, match="rows but the mesh has"):
        ddg.face_areas(V[:-1], t)


def _set_threads(monkeypatch, value):
    """Set DDG_NUM_THREADS and forget the value ddg read at its first use."""
    monkeypatch.setenv("DDG_NUM_THREADS", value)
    monkeypatch.setattr(ddg.geometry, "_THREADS", None)


def test_thread_count_is_read_once(monkeypatch):
    _set_threads(monkeypatch, "3")
    assert ddg.geometry._threads() == 3
    monkeypatch.setenv("DDG_NUM_THREADS", "bad")  # not read again: no error, same count
    assert ddg.geometry._threads() == 3
    ddg.face_areas(*ddg.icosphere(1))


@pytest.mark.parametrize("weighting", ["uniform", "area", "angle"])
def test_vertex_normals_use_the_threads_and_match_serial(monkeypatch, weighting):
    import threading

    V, F = ddg.icosphere(4)  # 5120 faces, split over threads below
    monkeypatch.setattr(ddg.geometry, "_PARALLEL_MIN", 1000)
    _set_threads(monkeypatch, "1")
    serial = ddg.vertex_normals(V, F, weighting)
    _set_threads(monkeypatch, "3")
    seen = set()
    gather = ddg._kernels.vertex_normal_gather

    def spy(*args):
        seen.add(threading.current_thread().name)
        return gather(*args)

    monkeypatch.setattr(ddg._kernels, "vertex_normal_gather", spy)
    threaded = ddg.vertex_normals(V, F, weighting)
    assert np.array_equal(serial, threaded)
    assert bool(seen) == (weighting == "angle")  # the threaded path ran where it pays
    _set_threads(monkeypatch, "1")
    seen.clear()
    assert np.array_equal(ddg.vertex_normals(V, F, weighting), serial)
    assert not seen  # DDG_NUM_THREADS=1: never the threaded path
    _set_threads(monkeypatch, "3")
    V0 = V.copy()
    V0[F[7, 1]] = V0[F[7, 0]]  # a zero-area face is named on the threaded path too
    with pytest.raises(ddg.MeshError, match="zero-area faces"):
        ddg.vertex_normals(V0, F, weighting)


def test_threaded_blocks_match_serial(monkeypatch):
    V, F = ddg.icosphere(5)  # 20480 faces: split over threads below
    monkeypatch.setattr(ddg.geometry, "_PARALLEL_MIN", 1000)
    _set_threads(monkeypatch, "1")
    serial = _quantities(V, F)
    _set_threads(monkeypatch, "3")
    threaded = _quantities(V, F)
    for key in serial:
        assert np.array_equal(serial[key], threaded[key]), key


@pytest.mark.parametrize("workers", ["1", "2", "3"])
def test_compiled_kernels_match_the_numpy_formulas(monkeypatch, workers):
    """The compiled per-face loops, split over threads, against their NumPy twins (ddg._reference)."""
    monkeypatch.setattr(ddg.geometry, "_PARALLEL_MIN", 100)
    _set_threads(monkeypatch, workers)
    V, F = ddg.grid(12, 9, "jittered", seed=3)
    V = np.column_stack([V[:, 0], V[:, 1], 0.3 * np.sin(3 * V[:, 0]) * V[:, 1]])
    F = np.random.default_rng(4).permutation(F)
    dbl, npf, dots, sqlen = _reference.face_kernel(V, F, unit=True)
    theta = _reference.vertex_normal_terms(V, F, 2)[1]  # atan2(2A, dots): the corner angles

    # the same floating-point operations as the kernels: 0 measured; a few rounding units
    # allowed (atan2 of NumPy and of the C library may differ in the last bit)
    np.testing.assert_allclose(ddg.face_areas(V, F), dbl / 2, rtol=1e-15, atol=0)
    np.testing.assert_allclose(ddg.face_normals(V, F), npf, rtol=0, atol=1e-15)
    np.testing.assert_allclose(ddg.corner_angles(V, F), theta, rtol=0, atol=2e-15)
    np.testing.assert_allclose(ddg.corner_cotangents(V, F), dots / dbl[:, None], rtol=0, atol=2e-15)
    for mode, weighting in enumerate(("uniform", "area", "angle")):
        want = _reference.normalize_rows(_reference.vertex_normal_sums(V, F, mode)[0])[0]
        np.testing.assert_allclose(ddg.vertex_normals(V, F, weighting), want, rtol=0, atol=1e-15)
    sq = ddg.geometry._face_quantities(V, F, sqlen=True)["sqlen"]
    np.testing.assert_allclose(sq, sqlen, rtol=1e-15, atol=0)


@pytest.mark.parametrize("workers", ["2", "3", "8"])
def test_blocks_cover_every_face_once_and_errors_reach_the_caller(monkeypatch, workers):
    import threading

    monkeypatch.setattr(ddg.geometry, "_PARALLEL_MIN", 64)
    _set_threads(monkeypatch, workers)
    seen = np.zeros(1000, dtype=int)
    names = set()
    lock = threading.Lock()

    def kernel(lo, hi):
        with lock:
            seen[lo:hi] += 1
            names.add(threading.current_thread().name)

    ddg.geometry._run_blocks(kernel, 1000)
    assert (seen == 1).all()

    class HelpersNeverStart:  # a pool whose threads are all busy elsewhere
        _max_workers = int(workers) - 1

        def submit(self, fn):
            pass

    monkeypatch.setattr(ddg.geometry, "_POOL", HelpersNeverStart())
    names.clear()
    ddg.geometry._run_blocks(kernel, 1000)  # the caller does every block, waits for none
    assert (seen == 2).all() and names == {threading.current_thread().name}
    monkeypatch.undo()
    monkeypatch.setattr(ddg.geometry, "_PARALLEL_MIN", 64)
    _set_threads(monkeypatch, workers)

    def failing(lo, hi):
        if lo <= 500 < hi:
            raise RuntimeError("block with face 500")

    with pytest.raises(RuntimeError, match="block with face 500"):
        ddg.geometry._run_blocks(failing, 1000)


def test_kernels_compile_where_no_cache_location_is_writable(monkeypatch):
    from numba.core import caching

    monkeypatch.setattr(caching.CacheImpl, "_locator_classes", [])  # as on a read-only install

    def twice(x):
        return 2 * x

    assert ddg._kernels._jit(twice)(21) == 42


@pytest.mark.parametrize("value", ["0", "-2", "two"])
def test_bad_thread_count_is_named(monkeypatch, value):
    _set_threads(monkeypatch, value)
    with pytest.raises(ValueError, match="DDG_NUM_THREADS must be a positive integer"):
        ddg.face_areas(*ddg.icosphere(1))


# --------------------------------------------------------------------------------------
# error paths
# --------------------------------------------------------------------------------------

DEGENERATE_V = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
DEGENERATE_F = np.array([[0, 1, 3], [1, 0, 2]])  # face 1 has zero area


@pytest.mark.parametrize("fn", [
    ddg.face_normals, ddg.corner_cotangents,
    lambda V, F: ddg.vertex_normals(V, F, "angle"),
    lambda V, F: ddg.vertex_normals(V, F, "area"),
    lambda V, F: ddg.vertex_normals(V, F, "uniform"),
    lambda V, F: ddg.vertex_areas(V, F, "mixed"),
    lambda V, F: ddg.vertex_areas(V, F, "voronoi"),
    ddg.dihedral_angles,
])
def test_zero_area_faces_raise_instead_of_nan(fn):
    with pytest.raises(ddg.MeshError, match=r"zero-area faces 1"):
        fn(DEGENERATE_V, DEGENERATE_F)


def test_quantities_that_stay_finite_on_degenerate_faces():
    assert ddg.face_areas(DEGENERATE_V, DEGENERATE_F)[1] == 0
    assert np.isfinite(ddg.corner_angles(DEGENERATE_V, DEGENERATE_F)).all()
    assert ddg.vertex_areas(DEGENERATE_V, DEGENERATE_F, "barycentric").sum() == pytest.approx(0.5, rel=1e-15, abs=0)


def test_vanishing_vertex_normal_is_named():
    # a sheet folded flat onto itself: consistently oriented, the two normals opposite,
    # so they cancel at the vertices 0 and 1 of the fold
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]])
    F = np.array([[0, 1, 2], [1, 0, 3]])
    for weighting in ("uniform", "area", "angle"):
        with pytest.raises(ddg.MeshError, match=r"vanishes at vertices 0, 1$"):
            ddg.vertex_normals(V, F, weighting)
    # the same two faces inconsistently oriented are refused before any normal is formed
    with pytest.raises(ddg.MeshError, match="inconsistently oriented"):
        ddg.vertex_normals(V, [[0, 1, 2], [0, 1, 3]], "uniform")


@pytest.mark.parametrize("call, text", [
    (lambda: ddg.vertex_normals(RIGHT_V, RIGHT_F, "cotan"), "weighting must be one of"),
    (lambda: ddg.vertex_areas(RIGHT_V, RIGHT_F, "circumcentric"), "kind must be one of"),
    (lambda: ddg.face_areas(RIGHT_V[:2], RIGHT_F), "out of range"),
    (lambda: ddg.face_areas(np.full((3, 3), np.nan), RIGHT_F), "NaN"),
    (lambda: ddg.face_normals(RIGHT_V[:, :2], RIGHT_F), "shape"),
])
def test_bad_arguments(call, text):
    with pytest.raises(ValueError, match=text):
        call()


def test_dihedral_needs_a_manifold():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(ddg.MeshError, match="non-manifold edges"):
        ddg.dihedral_angles(V, F)


# --------------------------------------------------------------------------------------
# libigl agreement (conventions: igl.doublearea is 2A; MASSMATRIX_TYPE_VORONOI is Meyer's
# mixed area; igl.per_vertex_normals defaults to area weights)
# --------------------------------------------------------------------------------------

def _igl_meshes():
    meshes = [("icosphere", *ddg.icosphere(3)),
              ("torus_random", *ddg.torus(1, 0.3, 20, 10, diagonal="random", seed=5)),
              ("delaunay", *ddg.grid(10, 10, "delaunay", seed=7)),
              ("genus2", *ddg.genus_surface(2, 1))]
    V, F = meshes[2][1], meshes[2][2]
    meshes.append(("bumpy_delaunay", V + np.c_[0 * V[:, :2], 0.2 * np.sin(5 * V[:, 0]) * V[:, 1]], F))
    return meshes


def _real_meshes():
    out = []
    for name in ("spot.obj", "fandisk.obj"):
        V, F = ddg.load_mesh(shared_mesh_path(name))
        out.append((name, V, F))
    return out


@pytest.mark.parametrize("which", ["generated", "real"])
def test_agreement_with_libigl(which):
    import igl

    meshes = _igl_meshes() if which == "generated" else _real_meshes()
    for name, V, F in meshes:
        V = np.ascontiguousarray(V, dtype=np.float64)
        F = np.ascontiguousarray(F, dtype=np.int64)
        # relative to the largest entry; at most 4.6e-16 measured (spot, fandisk included)
        rel = lambda a, b: np.abs(a - b).max() / np.abs(b).max()  # noqa: E731
        assert rel(2 * ddg.face_areas(V, F), igl.doublearea(V, F).ravel()) < 5e-14, name
        assert rel(ddg.face_normals(V, F), igl.per_face_normals(V, F, np.zeros(3))) < 5e-14, name
        assert rel(ddg.corner_angles(V, F), igl.internal_angles(V, F)) < 5e-14, name
        for w, t in (("uniform", igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_UNIFORM),
                     ("area", igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA),
                     ("angle", igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_ANGLE)):
            assert rel(ddg.vertex_normals(V, F, w), igl.per_vertex_normals(V, F, t)) < 5e-14, (name, w)
        assert rel(ddg.vertex_normals(V, F, "area"), igl.per_vertex_normals(V, F)) < 5e-14, name
        M_bary = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_BARYCENTRIC).diagonal()
        M_vor = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI).diagonal()
        assert rel(ddg.vertex_areas(V, F, "barycentric"), M_bary) < 5e-14, name
        assert rel(ddg.vertex_areas(V, F, "mixed"), M_vor) < 5e-14, name
        E, _, EF, EI = igl.edge_flaps(F)
        t = ddg.Topology(F, len(V))
        assert t.n_edges == len(E)
        assert {tuple(sorted(e)) for e in E} == {tuple(e) for e in t.edges}
