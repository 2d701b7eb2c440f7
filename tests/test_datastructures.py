"""ddg.datastructures: the memory table of lecture 003 and the measured Topology size."""

from __future__ import annotations

import numpy as np
import pytest

import ddg
import ddg.datastructures as ds


def test_lecture_003_table():
    """The numbers of the lecture's slides, from its per-element costs."""
    rows = {r["name"]: r for r in ds.memory_table()}
    expected = {  # name: (B/v, B/f, B/e, B/h, total B/v) as on the slides
        "face set": (0, 36, 0, 0, 72),
        "indexed face set": (12, 12, 0, 0, 36),
        "face-based": (16, 24, 0, 0, 64),
        "edge-based": (16, 4, 32, 0, 120),
        "halfedge": (16, 4, 0, 20, 144),
        "halfedge, reduced": (16, 4, 0, 12, 96),
    }
    for name, (bv, bf, be, bh, total) in expected.items():
        r = rows[name]
        assert (r["vertex"], r["face"], r["edge"], r["halfedge"]) == (bv, bf, be, bh), name
        assert r["per_vertex"] == total, name


def test_double_precision_doubles_everything():
    for a, b in zip(ds.memory_table(), ds.memory_table(float_bytes=8, index_bytes=8)):
        assert b["per_vertex"] == 2 * a["per_vertex"]


def test_total_bytes_matches_per_vertex_on_closed_mesh():
    """On a closed genus-0 mesh F = 2V - 4, E = 3V - 6: total / V -> bytes_per_vertex."""
    V, F = ddg.icosphere(5)
    topo = ddg.Topology(F)
    for cost in ds.LECTURE_DATA_STRUCTURES:
        total = cost.total_bytes(topo.n_vertices, topo.n_faces, topo.n_edges)
        exact = cost.bytes_per_vertex(topo.n_faces / topo.n_vertices,
                                      topo.n_edges / topo.n_vertices) * topo.n_vertices
        assert total == pytest.approx(exact, rel=5e-14, abs=0)
        assert total / topo.n_vertices == pytest.approx(cost.bytes_per_vertex(), rel=1e-3)


def test_indexed_face_set_measured_equals_arrays():
    V, F = ddg.icosphere(3)
    ifs = ds.LECTURE_DATA_STRUCTURES[1]
    assert ifs.total_bytes(len(V), len(F), 0, float_bytes=8, index_bytes=8) == V.nbytes + F.nbytes


def test_topology_nbytes():
    V, F = ddg.icosphere(2)
    topo = ddg.Topology(F)
    sizes = ds.topology_nbytes(topo)
    assert sizes["F"] == F.nbytes
    assert sizes["halfedge_twin"] == 3 * len(F) * 8
    assert "_cache" not in sizes and all(v > 0 for v in sizes.values())
    assert not any(k.startswith("cache:") for k in sizes)
    topo.one_ring(0)
    _ = topo.vertex_adjacency
    cached = ds.topology_nbytes(topo, include_cache=True)
    assert any(k.startswith("cache:") for k in cached)
    assert sum(cached.values()) > sum(sizes.values())


def test_bad_input():
    with pytest.raises(TypeError):
        ds.topology_nbytes(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        ds.memory_table(float_bytes=0)
    with pytest.raises(ValueError):
        ds.DataStructureCost("x", vertex_refs=-1)
    with pytest.raises(ValueError):
        ds.LECTURE_DATA_STRUCTURES[0].bytes_per_vertex(faces_per_vertex=np.nan)
    with pytest.raises(ValueError):
        ds.LECTURE_DATA_STRUCTURES[0].total_bytes(-1, 2, 3)
