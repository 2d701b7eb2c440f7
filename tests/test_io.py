"""Mesh I/O: exact positions in file order, no silent merging, reported changes."""

from __future__ import annotations

import re
import sys

import numpy as np
import pytest

import ddg
from conftest import shared_mesh_path


@pytest.mark.parametrize("ext", ["obj", "ply", "off"])
def test_exact_round_trip(tmp_path, ext, rng):
    V, F = ddg.torus(1, 0.4, 9, 5, diagonal="random", seed=1)
    V = V + rng.normal(size=V.shape) * 1e-3  # arbitrary float64 digits
    p = tmp_path / f"m.{ext}"
    ddg.save_mesh(p, V, F)
    V2, F2 = ddg.load_mesh(p)
    assert np.array_equal(V2, V) and np.array_equal(F2, F)


def test_stl_is_float32_triangle_soup(tmp_path):
    V, F = ddg.icosphere(1)
    p = tmp_path / "m.stl"
    ddg.save_mesh(p, V, F)
    Vs, Fs = ddg.load_mesh(p)
    assert len(Vs) == 3 * len(F)  # one vertex per corner, as stored
    with pytest.warns(UserWarning, match="merged"):
        Vm, Fm, rep = ddg.load_mesh(p, merge=True, return_report=True)
    assert len(Vm) == len(V) and rep.merged == 3 * len(F) - len(V)
    assert np.array_equal(rep.vertex_map[Fs], Fm)
    # float32 storage: positions agree with the original to single precision only
    assert np.abs(np.sort(Vm, axis=0) - np.sort(V, axis=0)).max() < 1e-7
    assert ddg.Topology(Fm).genus == 0 and np.allclose(np.sort(np.linalg.norm(Vm, axis=1)), 1, atol=1e-7)


def test_obj_keeps_one_vertex_per_v_line_despite_texture_coordinates():
    p = shared_mesh_path("spot.obj")
    V, F, rep = ddg.load_mesh(p, return_report=True)
    lines = [ln.split() for ln in open(p) if ln.startswith("v ")]
    assert np.array_equal(V, np.array([[float(x) for x in ln[1:4]] for ln in lines]))
    assert rep.n_vertices_file == 2930 and rep.merged == 0 and "2930 vertices" in str(rep)


def test_shipped_spot_copy_matches():
    from conftest import BOOK_DATA
    V, F = ddg.load_mesh(BOOK_DATA / "spot.obj")
    assert V.shape == (2930, 3) and ddg.Topology(F).genus == 0


def test_unreferenced_vertices_are_kept_as_in_the_file(tmp_path):
    p = tmp_path / "u.obj"
    p.write_text("v 0 0 0\nv 9 9 9\nv 1 0 0\nv 0 1 0\nf 1 3 4\n")
    V, F = ddg.load_mesh(p)
    assert len(V) == 4 and F.tolist() == [[0, 2, 3]]
    assert list(ddg.inspect_mesh(V, F).unreferenced_vertices) == [1]


def test_polygons_are_fanned_and_duplicates_merged_only_when_asked(tmp_path):
    p = tmp_path / "q.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 0\nf 1 2 3 4\nf 5 3 2\n")
    V, F = ddg.load_mesh(p)
    assert len(V) == 5 and len(F) == 3
    with pytest.warns(UserWarning, match="merged 1 duplicate"):
        V2, F2 = ddg.load_mesh(p, merge=True)
    assert len(V2) == 4 and F2.max() == 3
    # face 3 collapses to (1, 2, 1): merging never removes it, validation reports it
    assert F2[2].tolist() == [1, 2, 1]
    assert list(ddg.inspect_mesh(V2, F2).repeated_index_faces) == [2]


def test_merge_with_tolerance():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1 + 1e-9, 0, 0], [1, 1, 0]])
    F = np.array([[0, 1, 2], [3, 4, 2]])
    V1, F1, vmap = ddg.merge_duplicate_vertices(V, F)
    assert len(V1) == 5
    V2, F2, vmap = ddg.merge_duplicate_vertices(V, F, tol=1e-6)
    assert len(V2) == 4 and vmap.tolist() == [0, 1, 2, 1, 3] and F2.tolist() == [[0, 1, 2], [1, 3, 2]]
    with pytest.raises(ValueError, match="tol"):
        ddg.merge_duplicate_vertices(V, F, tol=-1)


def test_load_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        ddg.load_mesh(tmp_path / "missing.obj")
    p = tmp_path / "m.xyz"
    p.write_text("0 0 0\n")
    with pytest.raises(ValueError, match="unsupported mesh format"):
        ddg.load_mesh(p)
    with pytest.raises(ValueError, match="unsupported mesh format"):
        ddg.save_mesh(tmp_path / "m.gltf", *ddg.tetrahedron())
    e = tmp_path / "empty.obj"
    e.write_text("v 0 0 0\nv 1 0 0\n")
    with pytest.raises((ddg.MeshError, ValueError)):
        ddg.load_mesh(e)
    with pytest.raises(ddg.MeshError, match="out of range"):
        ddg.save_mesh(tmp_path / "bad.obj", np.zeros((2, 3)), [[0, 1, 2]])


# --------------------------------------------------------------------------------------
# the OBJ and STL readers of ddg.io: every defect a MeshError naming the line
# --------------------------------------------------------------------------------------

_BLOCKED = ("PIL", "charset_normalizer", "trimesh")


@pytest.fixture
def base_install(monkeypatch):
    """As without the optional libraries: importing Pillow, charset_normalizer or trimesh fails."""
    for name in _BLOCKED:
        monkeypatch.setitem(sys.modules, name, None)


def test_obj_with_texture_coordinates_and_two_materials(tmp_path, base_install):
    p = tmp_path / "m.obj"
    p.write_text(
        "mtllib m.mtl\no quad\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\ng left\ns off\n"
        "usemtl red\nf 1/1/1 2/2/1 3/3/1  # a comment\nusemtl blue\nf 1//1 3//1 4//1\nf 2/2 3/3 4/4\n")
    V, F = ddg.load_mesh(p)
    assert V.tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]  # one per 'v' line
    assert F.tolist() == [[0, 1, 2], [0, 2, 3], [1, 2, 3]]
    with pytest.raises(ImportError):
        import trimesh  # noqa: F401  (the fixture works: none of it was needed)


def test_spot_with_texture_seams_loads_without_trimesh(base_install):
    V, F = ddg.load_mesh(shared_mesh_path("spot.obj"))
    assert V.shape == (2930, 3) and ddg.Topology(F).genus == 0


def test_negative_obj_indices_count_back_from_the_vertices_read_so_far(tmp_path):
    p = tmp_path / "rel.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\nf 1 -5 -1\n")
    V, F = ddg.load_mesh(p)
    assert F.tolist() == [[0, 1, 2], [3, 4, 5], [0, 1, 5]]


def test_obj_polygon_is_fanned_around_its_first_corner(tmp_path):
    p = tmp_path / "pent.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n")
    assert ddg.load_mesh(p)[1].tolist() == [[0, 1, 2], [0, 2, 3], [0, 3, 4]]


_BAD_OBJ = [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "index 0"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", 4, "index 9 out of range: 3 'v' lines"),
    ("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", 3, "index 3 out of range: 2 'v' lines read so far"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", 4, "index -4 out of range"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n", 5, "at least 3 vertices, got 2"),
    ("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", 2, "got 2 numbers"),
    ("v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", 2, "not a number"),
    ("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", 2, "NaN or infinite"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a/1\n", 4, "'a/1' is not an integer"),
    ("v 0 0 0\ncstype bspline\n", 2, "free-form geometry"),
]


@pytest.mark.parametrize("text, line, what", _BAD_OBJ)
def test_bad_obj_lines_are_named(tmp_path, text, line, what):
    p = tmp_path / "bad.obj"
    p.write_text(text)
    with pytest.raises(ddg.MeshError, match=rf"line {line} .*{re.escape(what)}"):
        ddg.load_mesh(p)


def test_stl_reader_binary_ascii_and_truncated(tmp_path, base_install):
    V, F = ddg.icosphere(1)
    p = tmp_path / "m.stl"
    ddg.save_mesh(p, V, F)
    Vs, Fs = ddg.load_mesh(p)
    assert np.array_equal(Vs, V[F].reshape(-1, 3).astype(np.float32).astype(float))
    cut = tmp_path / "cut.stl"
    cut.write_bytes(p.read_bytes()[:-20])
    with pytest.raises(ddg.MeshError, match=r"announces 80 triangles \(4084 bytes\) but the file has 4064"):
        ddg.load_mesh(cut)
    a = tmp_path / "a.stl"
    facet = ("facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
             " endloop\nendfacet\n")
    a.write_text("solid t\n" + facet + facet.replace("vertex 0 0 0", "vertex 1 1 0") + "endsolid t\n")
    Va, Fa = ddg.load_mesh(a)
    assert Va.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]]
    assert Fa.tolist() == [[0, 1, 2], [3, 4, 5]]
    a.write_text("solid t\n" + facet + " facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n")
    with pytest.raises(ddg.MeshError, match="before 'endsolid'"):
        ddg.load_mesh(a)
    a.write_text("solid t\n" + facet.replace("  vertex 0 1 0\n", "") + "endsolid t\n")
    with pytest.raises(ddg.MeshError, match="line 6: a facet has 2 vertices"):
        ddg.load_mesh(a)


def test_stl_written_by_ddg_reads_the_same_in_trimesh(tmp_path):
    import trimesh

    V, F = ddg.torus(1, 0.4, 8, 5)
    p = tmp_path / "t.stl"
    ddg.save_mesh(p, V, F)
    m = trimesh.load(p, process=False)
    assert np.array_equal(np.asarray(m.vertices), ddg.load_mesh(p)[0])
    assert np.allclose(m.face_normals, ddg.face_normals(V, F), atol=1e-6)


def test_save_refuses_what_the_format_cannot_store(tmp_path):
    V, F = ddg.tetrahedron()
    with pytest.raises(ddg.MeshError, match=r"float32 coordinates: vertices \[0, 1, 2, 3\] exceed"):
        ddg.save_mesh(tmp_path / "big.stl", V * 1e39, F)
    assert not (tmp_path / "big.stl").exists()
    for ext in ("stl", "obj", "ply", "off"):
        with pytest.raises(ddg.MeshError, match="NaN or infinite"):
            ddg.save_mesh(tmp_path / f"inf.{ext}", np.where(V == V.max(), np.inf, V), F)
    ddg.save_mesh(tmp_path / "big.obj", V * 1e300, F)  # float64 formats keep any finite value
    assert np.array_equal(ddg.load_mesh(tmp_path / "big.obj")[0], V * 1e300)


def test_remove_unreferenced_vertices_returns_the_index_map():
    V = np.array([[0.0, 0, 0], [9, 9, 9], [1, 0, 0], [0, 1, 0], [7, 7, 7], [1, 1, 0]])
    F = np.array([[0, 2, 3], [2, 5, 3]])
    V2, F2, old_to_new = ddg.remove_unreferenced_vertices(V, F)
    assert old_to_new.tolist() == [0, -1, 1, 2, -1, 3]
    assert np.array_equal(V2, V[[0, 2, 3, 5]]) and np.array_equal(F2, old_to_new[F])
    assert np.array_equal(V2[F2], V[F])  # the same triangles
    ddg.validate_mesh(V2, F2)
    with pytest.raises(ddg.MeshError, match="unreferenced"):
        ddg.validate_mesh(V, F)
    with pytest.raises(ddg.MeshError, match="out of range"):
        ddg.remove_unreferenced_vertices(V, [[0, 1, 6]])


def test_bunny_without_its_stray_vertices():
    V, F = ddg.load_mesh(shared_mesh_path("stanford-bunny.obj"))
    assert len(ddg.inspect_mesh(V, F).unreferenced_vertices) == 1113
    V2, F2, old_to_new = ddg.remove_unreferenced_vertices(V, F)
    assert len(V2) == len(V) - 1113 and (old_to_new >= 0).sum() == len(V2)
    t = ddg.Topology(F2, len(V2))  # refused before the repair
    assert t.n_vertices == len(V2)
    assert ddg.surface_area(V2, F2) == pytest.approx(ddg.surface_area(V, F), rel=1e-14)
