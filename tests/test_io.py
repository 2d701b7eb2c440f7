"""Mesh I/O: exact positions in file order, no silent merging, reported changes."""

from __future__ import annotations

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
    if not (BOOK_DATA / "spot.obj").exists():
        pytest.skip("book/data/spot.obj not shipped")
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
