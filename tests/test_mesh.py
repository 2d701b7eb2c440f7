"""Validation and Topology: every error path, the identities of a halfedge mesh, Euler."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ddg
from conftest import all_meshes, closed_meshes, open_meshes, shared_mesh_path

# --------------------------------------------------------------------------------------
# validate_mesh: every defect, on constructed and real meshes
# --------------------------------------------------------------------------------------

SQUARE_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
SQUARE_F = np.array([[0, 1, 2], [2, 1, 3]])


def test_valid_mesh_passes_and_returns_arrays():
    V, F = ddg.validate_mesh(SQUARE_V.astype(np.float32), SQUARE_F.astype(np.int32))
    assert V.dtype == np.float64 and F.dtype == np.int64


@pytest.mark.parametrize("V, F, text", [
    (np.zeros((3, 2)), [[0, 1, 2]], "V must have shape (n, 3)"),
    (np.zeros(9), [[0, 1, 2]], "V must have shape (n, 3)"),
    (np.array([["a", "b", "c"]] * 3), [[0, 1, 2]], "V must hold real numbers"),
    (np.eye(3), [[0, 1]], "F must have shape (m, 3)"),
    (np.eye(3), np.zeros((0, 3), int), "F has no faces"),
    (np.eye(3), [[0.0, 1.0, 2.0]], "F must hold integer vertex indices"),
])
def test_shape_and_dtype_errors(V, F, text):
    with pytest.raises(ddg.MeshError, match=text.replace("(", r"\(").replace(")", r"\)")):
        ddg.validate_mesh(V, F)


def test_index_out_of_range_names_the_face():
    F = np.array([[0, 1, 2], [2, 1, 4]])
    with pytest.raises(ddg.MeshError, match=r"out of range in faces: 1"):
        ddg.validate_mesh(SQUARE_V, F)
    with pytest.raises(ddg.MeshError, match=r"out of range"):
        ddg.validate_mesh(SQUARE_V, [[0, 1, -1]])


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_nonfinite_coordinates_name_the_vertex(value):
    V = SQUARE_V.copy()
    V[3, 1] = value
    with pytest.raises(ddg.MeshError, match=r"NaN or infinite coordinates at vertices: 3"):
        ddg.validate_mesh(V, SQUARE_F)


def test_repeated_index_face():
    F = np.array([[0, 1, 2], [2, 1, 1]])
    with pytest.raises(ddg.MeshError, match=r"repeated vertex index\): 1"):
        ddg.validate_mesh(SQUARE_V, F)


def test_zero_area_face_is_named():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]])
    F = np.array([[0, 3, 1], [1, 3, 2], [0, 1, 2]])  # face 2 is collinear
    with pytest.raises(ddg.MeshError, match=r"zero area\): 2"):
        ddg.validate_mesh(V, F)


def test_nonmanifold_edge_three_faces():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(ddg.MeshError, match=r"non-manifold edges .* \(0, 1\)"):
        ddg.validate_mesh(V, F)
    with pytest.raises(ddg.MeshError, match=r"non-manifold edges .* \(0, 1\)"):
        ddg.Topology(F)


def test_flipped_face_is_an_orientation_error():
    V, F = ddg.octahedron()
    F = F.copy()
    F[3] = F[3, [0, 2, 1]]
    with pytest.raises(ddg.MeshError, match="inconsistently oriented"):
        ddg.validate_mesh(V, F)
    with pytest.raises(ddg.MeshError, match="inconsistently oriented"):
        ddg.Topology(F)
    report = ddg.inspect_mesh(V, F)
    # the flipped face shares each of its three edges with a correctly oriented face
    assert len(report.inconsistent_edges) == 3
    assert {tuple(e) for e in report.inconsistent_edges} == {
        tuple(sorted(e)) for e in [(F[3, 0], F[3, 1]), (F[3, 1], F[3, 2]), (F[3, 2], F[3, 0])]}


def test_two_tetrahedra_sharing_a_vertex_is_nonmanifold():
    V1, F1 = ddg.tetrahedron()
    V2 = V1 + [2.0 / np.sqrt(3), 2 / np.sqrt(3), 2 / np.sqrt(3)]  # vertex 0 of the copy moves
    V = np.vstack([V1, V2[1:]])
    F2 = F1.copy() + 3
    F2[F2 == 3] = 0  # share vertex 0
    V[0] = V1[0]
    F = np.vstack([F1, F2])
    report = ddg.inspect_mesh(V, F)
    assert list(report.nonmanifold_vertices) == [0]
    with pytest.raises(ddg.MeshError, match=r"non-manifold vertices .*: 0"):
        ddg.validate_mesh(V, F)
    with pytest.raises(ddg.MeshError, match=r"non-manifold vertices .*: 0"):
        ddg.Topology(F)


def test_unreferenced_vertex_error_warning_ignore():
    V = np.vstack([SQUARE_V, [[5.0, 5, 5]]])
    with pytest.raises(ddg.MeshError, match=r"unreferenced vertices: 4.*remove_unreferenced_vertices"):
        ddg.validate_mesh(V, SQUARE_F)
    with pytest.warns(UserWarning, match=r"unreferenced vertices: 4"):
        ddg.validate_mesh(V, SQUARE_F, unreferenced="warn")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ddg.validate_mesh(V, SQUARE_F, unreferenced="ignore")
    with pytest.raises(ValueError, match="unreferenced must be"):
        ddg.validate_mesh(V, SQUARE_F, unreferenced="drop")
    with pytest.raises(ddg.MeshError, match=r"unreferenced vertices: 4 .*remove_unreferenced_vertices"):
        ddg.Topology(SQUARE_F, n_vertices=5)


def test_closed_requirement_reports_boundary_edges():
    with pytest.raises(ddg.MeshError, match=r"4 boundary edges: \(0, 1\), \(0, 2\), \(1, 3\), \(2, 3\)"):
        ddg.validate_mesh(SQUARE_V, SQUARE_F, closed=True)
    ddg.validate_mesh(SQUARE_V, SQUARE_F)  # open surfaces are valid by default


def test_error_lists_every_defect_and_carries_report():
    V = np.vstack([SQUARE_V, [[5.0, 5, 5]]])
    V[0, 0] = np.nan
    with pytest.raises(ddg.MeshError) as info:
        ddg.validate_mesh(V, SQUARE_F)
    msg = str(info.value)
    assert "NaN" in msg and "unreferenced" in msg
    assert list(info.value.report.nonfinite_vertices) == [0]
    assert list(info.value.report.unreferenced_vertices) == [4]


def test_long_listings_are_truncated():
    V, F = ddg.grid(30, 30)
    with pytest.raises(ddg.MeshError, match=r"120 boundary edges: .* and 110 more"):
        ddg.validate_mesh(V, F, closed=True)


# -- real meshes -------------------------------------------------------------------------

def test_spot_is_closed_genus_zero_with_2930_vertices():
    V, F = ddg.load_mesh(shared_mesh_path("spot.obj"))
    assert V.shape == (2930, 3) and F.shape == (5856, 3)
    ddg.validate_mesh(V, F, closed=True)
    t = ddg.Topology(F, len(V))
    assert (t.euler_characteristic, t.genus, t.n_boundary_components) == (2, 0, 0)


def test_spot_split_at_uv_seams_reports_its_false_boundary():
    import trimesh

    m = trimesh.load(shared_mesh_path("spot.obj"))
    assert len(m.vertices) == 3225
    report = ddg.inspect_mesh(m.vertices, m.faces)
    assert len(report.boundary_edges) == 576
    with pytest.raises(ddg.MeshError, match=r"576 boundary edges"):
        ddg.validate_mesh(m.vertices, m.faces, closed=True)


def test_cow_names_its_nonmanifold_vertex():
    V, F = ddg.load_mesh(shared_mesh_path("cow.obj"))
    with pytest.raises(ddg.MeshError, match=r"1 non-manifold vertices .*: 253$"):
        ddg.validate_mesh(V, F)
    # V - E + F = 1: the pinch at vertex 253 glues two vertices of a closed genus-0 surface
    assert ddg.inspect_mesh(V, F).is_closed


def test_suzanne_names_its_nonmanifold_edge():
    V, F = ddg.load_mesh(shared_mesh_path("suzanne.obj"))
    with pytest.raises(ddg.MeshError, match=r"1 non-manifold edges .* \(70, 138\)"):
        ddg.validate_mesh(V, F)


def test_bunny_has_holes_and_unreferenced_vertices():
    V, F = ddg.load_mesh(shared_mesh_path("stanford-bunny.obj"))
    r = ddg.inspect_mesh(V, F)
    assert len(r.boundary_edges) == 223 and r.is_manifold
    assert len(V) - len(r.unreferenced_vertices) == 34834
    with pytest.raises(ddg.MeshError, match="unreferenced"):
        ddg.validate_mesh(V, F)


def test_fandisk_is_valid_and_closed():
    V, F = ddg.load_mesh(shared_mesh_path("fandisk.obj"))
    ddg.validate_mesh(V, F, closed=True)
    assert ddg.Topology(F).genus == 0


def test_teapot_patches():
    V, F = ddg.load_mesh(shared_mesh_path("teapot.obj"))
    r = ddg.inspect_mesh(V, F)
    assert len(r.boundary_edges) == 1036
    assert len(r.nonmanifold_vertices) > 0


# --------------------------------------------------------------------------------------
# Topology: identities
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, V, F, genus", closed_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_euler_characteristic_closed(name, V, F, genus):
    t = ddg.Topology(F, len(V))
    assert t.n_vertices - t.n_edges + t.n_faces == t.euler_characteristic == 2 - 2 * genus
    assert t.genus == genus and t.n_boundary_components == 0 and t.n_components == 1
    assert 2 * t.n_edges == 3 * t.n_faces  # closed: every edge has two faces


@pytest.mark.parametrize("name, V, F, b, genus", open_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_euler_characteristic_with_boundary(name, V, F, b, genus):
    t = ddg.Topology(F, len(V))
    assert t.euler_characteristic == 2 - 2 * genus - b
    assert t.n_boundary_components == b and t.genus == genus
    n_bd = int(t.is_boundary_edge.sum())
    assert 2 * t.n_edges == 3 * t.n_faces + n_bd
    assert sum(len(loop) for loop in t.boundary_loops) == n_bd


def test_two_components():
    V1, F1 = ddg.icosphere(1)
    V2, F2 = ddg.torus(2.0, 0.5, 12, 6)
    F = np.vstack([F1, F2 + len(V1)])
    t = ddg.Topology(F)
    assert t.n_components == 2 and t.euler_characteristic == 2 and t.genus == 1


@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_halfedge_identities(name, V, F):
    t = ddg.Topology(F, len(V))
    h = np.arange(3 * t.n_faces)
    nxt, prev, twin = t.halfedge_next, t.halfedge_prev, t.halfedge_twin
    assert np.array_equal(nxt[nxt[nxt]], h)
    assert np.array_equal(prev[nxt], h)
    assert np.array_equal(t.halfedge_face[nxt], t.halfedge_face)
    inner = twin >= 0
    assert np.array_equal(twin[twin[inner]], h[inner])
    assert np.array_equal(t.halfedge_origin[twin[inner]], t.halfedge_tip[inner])
    assert np.array_equal(t.halfedge_edge[twin[inner]], t.halfedge_edge[inner])
    # halfedge h = 3f + c is opposite corner c
    f, c = h // 3, h % 3
    assert np.array_equal(t.halfedge_origin, F[f, (c + 1) % 3])
    assert np.array_equal(t.halfedge_tip, F[f, (c + 2) % 3])
    assert np.array_equal(t.face_edges.reshape(-1), t.halfedge_edge)
    # every vertex halfedge leaves its vertex
    assert np.array_equal(t.halfedge_origin[t.vertex_halfedge], np.arange(t.n_vertices))


@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_edges_faces_and_flaps(name, V, F):
    t = ddg.Topology(F, len(V))
    E = t.edges
    assert (E[:, 0] < E[:, 1]).all()
    assert len(np.unique(E, axis=0)) == t.n_edges
    for side, (a, b) in enumerate([(0, 1), (1, 0)]):
        f = t.edge_faces[:, side]
        has = f >= 0
        corner = t.edge_flap_corners[has, side]
        fa = f[has]
        # the face traverses the edge as E[a] -> E[b]; the flap vertex is at the corner
        assert np.array_equal(F[fa, (corner + 1) % 3], E[has, a])
        assert np.array_equal(F[fa, (corner + 2) % 3], E[has, b])
        assert np.array_equal(t.edge_flaps[has, 2 + side], F[fa, corner])
        assert (t.edge_flaps[~has, 2 + side] == -1).all()
    assert np.array_equal(t.is_boundary_edge, (t.edge_faces < 0).any(axis=1))
    assert not (t.edge_faces < 0).all(axis=1).any()


@pytest.mark.parametrize("name, V, F", all_meshes(), ids=lambda x: x if isinstance(x, str) else "")
def test_one_rings_are_cyclic_and_counterclockwise(name, V, F):
    t = ddg.Topology(F, len(V))
    faces = {tuple(np.roll(f, -np.argmin(f))) for f in F}

    def has_face(a, b, c):
        f = np.array([a, b, c])
        return tuple(np.roll(f, -np.argmin(f))) in faces

    for v in range(0, t.n_vertices, max(1, t.n_vertices // 40)):
        ring = t.one_ring(v)
        assert len(set(ring)) == len(ring) == t.valence[v]
        nbrs = set(t.edges[(t.edges == v).any(axis=1)].ravel()) - {v}
        assert set(ring) == nbrs
        k = len(ring)
        pairs = range(k) if not t.is_boundary_vertex[v] else range(k - 1)
        for i in pairs:  # consecutive neighbours span a ccw face (v, r_i, r_{i+1})
            assert has_face(v, ring[i], ring[(i + 1) % k])
        assert np.array_equal(t.vertex_faces(v), t.outgoing_halfedges(v) // 3)
    assert t.valence.sum() == 2 * t.n_edges


def test_one_ring_by_hand_on_the_octahedron():
    V, F = ddg.octahedron()
    t = ddg.Topology(F)
    # around +z (vertex 4), counter-clockwise seen from outside: +x, +y, -x, -y
    ring = list(t.one_ring(4))
    i = ring.index(0)
    assert ring[i:] + ring[:i] == [0, 2, 1, 3]


def test_boundary_loops_run_with_the_surface_on_the_left():
    V, F = ddg.grid(3, 2)
    t = ddg.Topology(F)
    (loop,) = t.boundary_loops
    P = V[loop, :2]
    signed_area = 0.5 * np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1])
    assert signed_area == pytest.approx(1.0)  # counter-clockwise around the unit square
    V, F = ddg.cylinder(8, 3)
    loops = ddg.Topology(F).boundary_loops
    assert len(loops) == 2 and all(len(lp) == 8 for lp in loops)
    heights = sorted(V[lp, 2].mean() for lp in loops)
    assert heights == pytest.approx([0.0, 1.0])


def test_boundary_vertex_ring_starts_and_ends_on_the_boundary():
    V, F = ddg.grid(2, 2)
    t = ddg.Topology(F)
    for v in np.flatnonzero(t.is_boundary_vertex):
        ring = t.one_ring(v)
        bd = {tuple(e) for e in t.edges[t.is_boundary_edge]}
        assert tuple(sorted((v, ring[0]))) in bd and tuple(sorted((v, ring[-1]))) in bd


def test_topology_is_immutable():
    t = ddg.Topology(ddg.octahedron()[1])
    with pytest.raises(AttributeError):
        t.edges = None
    with pytest.raises(AttributeError):
        t.new_attribute = 1
    with pytest.raises(AttributeError):
        del t.F
    with pytest.raises(ValueError):
        t.edges[0, 0] = 5
    with pytest.raises(ValueError):
        t.vertex_rings[0] = 5


def test_topology_leaves_the_callers_array_writable():
    V, F = ddg.octahedron()
    ddg.Topology(F)
    assert F.flags.writeable
    F[0, 0] = F[0, 0]  # still writable


def test_topology_rejects_bad_vertex_queries():
    t = ddg.Topology(ddg.octahedron()[1])
    for bad in (-1, 6, 1.5, "0"):
        with pytest.raises(ValueError, match="vertex index"):
            t.one_ring(bad)


def test_topology_error_paths():
    with pytest.raises(ddg.MeshError, match="repeated vertex index"):
        ddg.Topology([[0, 1, 1]])
    with pytest.raises(ddg.MeshError, match="out of range"):
        ddg.Topology([[0, 1, 2]], n_vertices=2)
    with pytest.raises(ddg.MeshError, match="F must have shape"):
        ddg.Topology([[0, 1, 2, 3]])


def test_topology_under_permutation(rng):
    V, F = ddg.torus(1.0, 0.4, 10, 6)
    t = ddg.Topology(F)
    pv = rng.permutation(len(V))
    inv = np.argsort(pv)
    pf = rng.permutation(len(F))
    F2 = inv[F][pf]  # vertex v of the old mesh is vertex inv[v] of the new one
    t2 = ddg.Topology(F2)
    assert (t2.n_edges, t2.euler_characteristic, t2.genus) == (t.n_edges, t.euler_characteristic, t.genus)
    old_edges = {tuple(sorted(e)) for e in inv[t.edges]}
    assert old_edges == {tuple(e) for e in t2.edges}
    assert np.array_equal(np.sort(t.valence), np.sort(t2.valence))
    assert np.array_equal(t2.valence[inv], t.valence)


def test_vertex_adjacency_matrices():
    V, F = ddg.icosphere(1)
    t = ddg.Topology(F)
    A = t.vertex_adjacency
    assert (A != A.T).nnz == 0 and A.sum() == 2 * t.n_edges
    VF = t.vertex_face_adjacency
    assert VF.shape == (t.n_vertices, t.n_faces) and VF.sum() == 3 * t.n_faces
    assert np.array_equal(np.asarray(VF.sum(axis=1)).ravel(), np.diff(t.vertex_face_ptr))


@settings(max_examples=25, deadline=None)
@given(st.integers(2, 9), st.integers(2, 9), st.integers(0, 2**31 - 1))
def test_random_delaunay_grids_are_disks(nx, ny, seed):
    V, F = ddg.grid(nx, ny, "delaunay", seed=seed)
    ddg.validate_mesh(V, F)
    t = ddg.Topology(F)
    assert t.euler_characteristic == 1 and t.n_boundary_components == 1 and t.genus == 0
    assert np.allclose(ddg.face_normals(V, F), [0, 0, 1])


@settings(max_examples=20, deadline=None)
@given(st.integers(3, 12), st.integers(3, 12), st.sampled_from(["regular", "alternating", "random"]),
       st.integers(0, 1000))
def test_random_tori_have_genus_one(n_major, n_minor, diagonal, seed):
    V, F = ddg.torus(1.0, 0.3, n_major, n_minor, diagonal=diagonal, seed=seed)
    t = ddg.Topology(F)
    assert t.genus == 1 and t.n_vertices == n_major * n_minor
    assert (t.valence >= 3).all()


# --------------------------------------------------------------------------------------
# Topology owns its faces; error messages stay short however many offenders there are
# --------------------------------------------------------------------------------------

def test_topology_keeps_a_private_copy_of_F():
    V, F = ddg.icosphere(1)
    F = F.copy()
    topo = ddg.Topology(F)
    L_before = ddg.cotan_laplacian(V, topo).toarray()
    F[0] = F[0, [0, 2, 1]]  # the caller edits their array afterwards
    F[1, 0] = 0
    assert not np.shares_memory(topo.F, F)
    assert not np.array_equal(topo.F, F)
    np.testing.assert_array_equal(ddg.cotan_laplacian(V, topo).toarray(), L_before)
    assert not topo.F.flags.writeable


@pytest.mark.parametrize("make", [
    lambda: ddg.Topology([[0, 1, 10**6]]),                               # 10**6 - 1 unreferenced
    lambda: ddg.validate_mesh(np.zeros((10**6, 3)), [[0, 1, 2]]),        # zero area, unreferenced
    lambda: ddg.mesh.as_vertices(np.full((10**6, 3), np.nan)),                # 10**6 NaN vertices
    lambda: ddg.mesh.as_faces(np.full((10**6, 3), -1)),                       # 10**6 faces out of range
])
def test_messages_list_a_bounded_number_of_offenders(make):
    with pytest.raises(ddg.MeshError) as err:
        make()
    text = str(err.value)
    assert len(text) < 400, text
    assert " more" in text


def test_listing_formats_only_what_it_shows():
    from ddg.mesh import _listing

    class Huge:  # a sequence whose elements cannot all be formatted
        def __len__(self):
            return 10**12

        def __getitem__(self, s):
            assert isinstance(s, slice) and s.stop <= 10
            return np.arange(s.stop)

    assert _listing(Huge()) == "0, 1, 2, 3, 4, 5, 6, 7, 8, 9 and 999999999990 more"
