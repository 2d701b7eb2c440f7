r"""Memory cost of mesh data structures (chapter "Triangle meshes", lecture 003).

Lecture 003 compares five ways of storing a triangle mesh by their memory per vertex.
Each data structure stores, per vertex, face, edge and halfedge, a fixed number of
floating-point coordinates and of references (indices) to other elements; with the
lecture's assumptions — 4-byte floats, 4-byte indices and, on a large closed mesh,

.. math:: F \approx 2V, \qquad E \approx 3V, \qquad H = 2E \approx 6V

(Euler's formula) — the cost per vertex is

.. math:: \frac{\text{bytes}}{V} = b_v + 2\,b_f + 3\,b_e + 6\,b_h,

with :math:`b_v, b_f, b_e, b_h` the bytes stored per vertex, face, edge and halfedge.
:data:`LECTURE_DATA_STRUCTURES` lists the lecture's structures and
:func:`topology_nbytes` measures what a :class:`ddg.Topology` really holds.

References
----------
M. Botsch, L. Kobbelt, M. Pauly, P. Alliez, B. Lévy, *Polygon Mesh Processing*,
AK Peters 2010, chapter 2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .mesh import Topology

__all__ = [
    "DataStructureCost",
    "LECTURE_DATA_STRUCTURES",
    "memory_table",
    "topology_nbytes",
]


def _check_bytes(name: str, value) -> int:
    if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value <= 0:
        raise ValueError(f"{name} must be a positive integer number of bytes, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class DataStructureCost:
    """What a mesh data structure stores per element, counted in floats and references.

    Attributes
    ----------
    name : str
    vertex_floats, vertex_refs : int
        Coordinates and references stored per vertex (e.g. 3 coordinates and one
        outgoing halfedge).
    face_floats, face_refs : int
        Coordinates (only a face set stores them per face) and references per face.
    edge_refs : int
        References per (undirected) edge.
    halfedge_refs : int
        References per halfedge.
    stores : str
        What the references are, in words.

    Examples
    --------
    >>> import ddg.datastructures as ds
    >>> halfedge = ds.LECTURE_DATA_STRUCTURES[4]
    >>> halfedge.name, halfedge.element_bytes(), halfedge.bytes_per_vertex()
    ('halfedge', {'vertex': 16, 'face': 4, 'edge': 0, 'halfedge': 20}, 144.0)
    """

    name: str
    vertex_floats: int = 0
    vertex_refs: int = 0
    face_floats: int = 0
    face_refs: int = 0
    edge_refs: int = 0
    halfedge_refs: int = 0
    stores: str = ""

    def __post_init__(self):
        for f in ("vertex_floats", "vertex_refs", "face_floats", "face_refs", "edge_refs",
                  "halfedge_refs"):
            v = getattr(self, f)
            if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or v < 0:
                raise ValueError(f"{f} must be a non-negative integer, got {v!r}")

    def element_bytes(self, float_bytes: int = 4, index_bytes: int = 4) -> dict:
        """Bytes stored per vertex, face, edge and halfedge.

        Parameters
        ----------
        float_bytes : int
            Size of one coordinate (4 for float32, as in the lecture; 8 for float64).
        index_bytes : int
            Size of one reference (4 for int32, as in the lecture; 8 for int64).

        Returns
        -------
        dict
            ``{"vertex": b_v, "face": b_f, "edge": b_e, "halfedge": b_h}`` in bytes.
        """
        fb = _check_bytes("float_bytes", float_bytes)
        ib = _check_bytes("index_bytes", index_bytes)
        return {
            "vertex": self.vertex_floats * fb + self.vertex_refs * ib,
            "face": self.face_floats * fb + self.face_refs * ib,
            "edge": self.edge_refs * ib,
            "halfedge": self.halfedge_refs * ib,
        }

    def total_bytes(self, n_vertices: int, n_faces: int, n_edges: int,
                    float_bytes: int = 4, index_bytes: int = 4) -> int:
        """Bytes for a mesh with the given numbers of elements (``2 n_edges`` halfedges).

        Returns
        -------
        int
            :math:`V b_v + F b_f + E b_e + 2E\\, b_h`.
        """
        for name, v in (("n_vertices", n_vertices), ("n_faces", n_faces), ("n_edges", n_edges)):
            if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or v < 0:
                raise ValueError(f"{name} must be a non-negative integer, got {v!r}")
        b = self.element_bytes(float_bytes, index_bytes)
        return int(n_vertices * b["vertex"] + n_faces * b["face"] + n_edges * b["edge"]
                   + 2 * n_edges * b["halfedge"])

    def bytes_per_vertex(self, faces_per_vertex: float = 2.0, edges_per_vertex: float = 3.0,
                         float_bytes: int = 4, index_bytes: int = 4) -> float:
        """Bytes per vertex with ``F = faces_per_vertex V`` and ``E = edges_per_vertex V``.

        The defaults are the lecture's ``F ≈ 2V``, ``E ≈ 3V`` (so ``H ≈ 6V``).

        Returns
        -------
        float
            :math:`b_v + (F/V)\\, b_f + (E/V)\\, b_e + 2 (E/V)\\, b_h` in bytes per vertex.
        """
        fv, ev = float(faces_per_vertex), float(edges_per_vertex)
        if not (np.isfinite(fv) and np.isfinite(ev) and fv >= 0 and ev >= 0):
            raise ValueError("faces_per_vertex and edges_per_vertex must be finite and >= 0")
        b = self.element_bytes(float_bytes, index_bytes)
        return float(b["vertex"] + fv * b["face"] + ev * b["edge"] + 2 * ev * b["halfedge"])


#: The data structures of lecture 003 (and the reduced halfedge structure it mentions),
#: plus the "directed edges" layout ``ddg`` uses, in which halfedge ``h = 3 f + c`` is
#: implicit: its origin is read from ``F`` and only the twin is stored.
LECTURE_DATA_STRUCTURES = (
    DataStructureCost("face set", face_floats=9,
                      stores="per face: the 3 positions of its corners (STL)"),
    DataStructureCost("indexed face set", vertex_floats=3, face_refs=3,
                      stores="per vertex: position; per face: 3 vertex indices (OBJ, OFF)"),
    DataStructureCost("face-based", vertex_floats=3, vertex_refs=1, face_refs=6,
                      stores="per vertex: position, one face; per face: 3 vertices, "
                             "3 neighbouring faces"),
    DataStructureCost("edge-based", vertex_floats=3, vertex_refs=1, face_refs=1, edge_refs=8,
                      stores="per vertex: position, one edge; per face: one edge; per edge: "
                             "2 vertices, 2 faces, 4 edges (next and previous on each side)"),
    DataStructureCost("halfedge", vertex_floats=3, vertex_refs=1, face_refs=1,
                      halfedge_refs=5,
                      stores="per vertex: position, one outgoing halfedge; per face: one "
                             "halfedge; per halfedge: target vertex, face, next, previous, "
                             "opposite"),
    DataStructureCost("halfedge, reduced", vertex_floats=3, vertex_refs=1, face_refs=1,
                      halfedge_refs=3,
                      stores="as halfedge, without the previous halfedge (prev = next∘next "
                             "in a triangle) and with the opposite implicit (halfedges "
                             "stored in pairs 2e, 2e+1)"),
    DataStructureCost("directed edges (ddg's h = 3f + c)", vertex_floats=3, vertex_refs=1,
                      face_refs=3, halfedge_refs=1,
                      stores="indexed face set plus one outgoing halfedge per vertex and "
                             "the twin of every halfedge; next, face and origin are "
                             "arithmetic on h"),
)


def memory_table(float_bytes: int = 4, index_bytes: int = 4, faces_per_vertex: float = 2.0,
                 edges_per_vertex: float = 3.0) -> list[dict]:
    """Rows of the lecture's memory table, one dict per data structure.

    Parameters
    ----------
    float_bytes, index_bytes : int
        Sizes of a coordinate and of a reference (the lecture: 4 and 4).
    faces_per_vertex, edges_per_vertex : float
        ``F / V`` and ``E / V`` (the lecture: 2 and 3).

    Returns
    -------
    list of dict
        Keys ``name``, ``vertex``, ``face``, ``edge``, ``halfedge`` (bytes per element)
        and ``per_vertex`` (bytes per vertex).

    Examples
    --------
    >>> import ddg.datastructures as ds
    >>> [row["per_vertex"] for row in ds.memory_table()][:6]
    [72.0, 36.0, 64.0, 120.0, 144.0, 96.0]
    """
    rows = []
    for ds in LECTURE_DATA_STRUCTURES:
        row = {"name": ds.name, **ds.element_bytes(float_bytes, index_bytes)}
        row["per_vertex"] = ds.bytes_per_vertex(faces_per_vertex, edges_per_vertex,
                                                float_bytes, index_bytes)
        rows.append(row)
    return rows


def topology_nbytes(topo: Topology, include_cache: bool = False) -> dict:
    """Bytes held by each array of a :class:`ddg.Topology`.

    Parameters
    ----------
    topo : Topology
    include_cache : bool
        Also count the arrays computed lazily and cached so far (rings, ``halfedge_prev``,
        sparse adjacency matrices, ...). These exist only after first use.

    Returns
    -------
    dict
        ``{attribute name: nbytes}`` for every NumPy array the object stores (cached
        entries are named ``"cache:<key>"``; a sparse matrix counts its data, index and
        pointer arrays).

    Raises
    ------
    TypeError
        If ``topo`` is not a :class:`ddg.Topology`.

    Examples
    --------
    >>> import ddg, ddg.datastructures as ds
    >>> topo = ddg.Topology(ddg.octahedron()[1])
    >>> sizes = ds.topology_nbytes(topo)
    >>> sizes["F"], sizes["halfedge_twin"]
    (192, 192)
    """
    if not isinstance(topo, Topology):
        raise TypeError(f"topology_nbytes needs a ddg.Topology, got {type(topo).__name__}")
    out = {}
    for name in Topology.__slots__:
        if name in ("_cache", "_frozen"):
            continue
        value = getattr(topo, name, None)
        if isinstance(value, np.ndarray):
            out[name] = int(value.nbytes)
    if include_cache:
        for key, value in topo._cache.items():
            for k, item in enumerate(value if isinstance(value, tuple) else (value,)):
                label = f"cache:{key}" + (f"[{k}]" if isinstance(value, tuple) else "")
                if isinstance(item, np.ndarray):
                    out[label] = int(item.nbytes)
                elif hasattr(item, "indptr"):  # scipy sparse CSR/CSC
                    out[label] = int(item.data.nbytes + item.indices.nbytes + item.indptr.nbytes)
    return out
