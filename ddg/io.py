"""Reading and writing triangle meshes (OBJ, PLY, OFF, STL) through trimesh.

``load_mesh`` keeps the file as written: vertex positions exactly and in file order (for
OBJ one vertex per ``v`` line, even when texture coordinates would make other loaders
split vertices at UV seams), faces in file order (polygons are fanned into triangles).
Nothing is merged, removed or reordered unless asked, and what a merge changed is
reported.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass

import numpy as np

from .errors import MeshError
from .mesh import as_faces, as_vertices

__all__ = ["LoadReport", "load_mesh", "merge_duplicate_vertices", "save_mesh"]

_FORMATS = ("obj", "ply", "off", "stl")


@dataclass(frozen=True)
class LoadReport:
    """What :func:`load_mesh` read and changed.

    Attributes
    ----------
    path : str
    file_type : str
    n_vertices_file, n_faces_file : int
        As stored in the file (faces after fanning polygons into triangles).
    n_vertices, n_faces : int
        As returned.
    merged : int
        Number of vertices removed by merging duplicates (0 unless asked).
    vertex_map : (n_vertices_file,) int array
        Index of every file vertex in the returned ``V``.
    """

    path: str
    file_type: str
    n_vertices_file: int
    n_faces_file: int
    n_vertices: int
    n_faces: int
    merged: int
    vertex_map: np.ndarray

    def __str__(self) -> str:
        s = (f"{os.path.basename(self.path)}: {self.n_vertices_file} vertices, "
             f"{self.n_faces_file} triangles in the file")
        if self.merged:
            s += f"; merged {self.merged} duplicate vertices -> {self.n_vertices} vertices"
        return s


def _file_type(path: str, file_type: str | None) -> str:
    ext = (file_type or os.path.splitext(path)[1].lstrip(".")).lower()
    if ext not in _FORMATS:
        raise ValueError(f"unsupported mesh format {ext!r}; use one of {_FORMATS}")
    return ext


def _count_obj_vertices(path: str) -> int:
    with open(path, "rb") as fh:
        return sum(1 for line in fh if line.startswith(b"v ") or line.startswith(b"v\t"))


def merge_duplicate_vertices(V, F, tol: float = 0.0):
    """Merge vertices at the same position (or closer than ``tol``).

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like
    tol : float
        0 merges exactly equal positions; a positive value merges every cluster of
        vertices connected by distances ``<= tol`` into its first vertex.

    Returns
    -------
    V : (n', 3) float array
        The first vertex of each group, in the order of first occurrence.
    F : (m, 3) int array
        Re-indexed faces (faces are never removed: a face that collapses shows up as a
        degenerate face in :func:`ddg.validate_mesh`).
    vertex_map : (n,) int array
        New index of every old vertex.
    """
    V = as_vertices(V)
    F = as_faces(F, len(V))
    if tol < 0:
        raise ValueError(f"tol must be >= 0, got {tol}")
    n = len(V)
    if tol == 0:
        _, first, inv = np.unique(V, axis=0, return_index=True, return_inverse=True)
        rep = first[inv.reshape(-1)]
    else:
        import scipy.sparse as sp
        from scipy.sparse.csgraph import connected_components
        from scipy.spatial import cKDTree

        pairs = cKDTree(V).query_pairs(tol, output_type="ndarray")
        g = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        _, label = connected_components(g, directed=False)
        first = np.full(label.max() + 1, n)
        np.minimum.at(first, label, np.arange(n))
        rep = first[label]
    keep = np.flatnonzero(rep == np.arange(n))
    new_index = np.full(n, -1, dtype=np.int64)
    new_index[keep] = np.arange(keep.size)
    vertex_map = new_index[rep]
    return V[keep].copy(), vertex_map[F], vertex_map


def load_mesh(path, *, merge: bool = False, merge_tol: float = 0.0,
              file_type: str | None = None, return_report: bool = False):
    """Read a triangle mesh, keeping the file's vertices exactly and in order.

    Parameters
    ----------
    path : str or os.PathLike
        An ``.obj``, ``.ply``, ``.off`` or ``.stl`` file.
    merge : bool
        Merge duplicate vertex positions (within ``merge_tol``), see
        :func:`merge_duplicate_vertices`. Off by default. STL files store each triangle
        with its own three vertices, so they need ``merge=True`` to become connected.
    merge_tol : float
    file_type : str, optional
        Overrides the extension.
    return_report : bool
        Also return a :class:`LoadReport`.

    Returns
    -------
    V : (n, 3) float64 array
    F : (m, 3) int64 array
    report : LoadReport, only with ``return_report=True``

    Raises
    ------
    FileNotFoundError
    ValueError
        On an unsupported format.
    MeshError
        If the file holds no triangles, or the vertices read do not match the file (for
        OBJ, one vertex per ``v`` line).

    Notes
    -----
    trimesh's default ``load`` merges vertices and, for OBJ files with texture
    coordinates, splits them at UV seams (``spot.obj``: 3225 vertices instead of 2930,
    with 576 false boundary edges). This function loads with ``process=False,
    maintain_order=True``, which keeps the ``v`` lines as they are.
    """
    import trimesh

    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(path)
    ft = _file_type(path, file_type)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mesh = trimesh.load(path, file_type=ft, process=False, maintain_order=True,
                            force="mesh", skip_materials=True)
    V = np.asarray(mesh.vertices, dtype=np.float64)
    F = np.asarray(mesh.faces, dtype=np.int64)
    if F.size == 0:
        raise MeshError(f"{path} holds no triangles")
    if ft == "obj":
        n_file = _count_obj_vertices(path)
        if n_file != len(V):
            raise MeshError(
                f"{path}: read {len(V)} vertices but the file has {n_file} 'v' lines")
    F = F.reshape(-1, 3)
    n_file, m_file = len(V), len(F)
    vertex_map = np.arange(n_file)
    if merge:
        V, F, vertex_map = merge_duplicate_vertices(V, F, merge_tol)
    report = LoadReport(path, ft, n_file, m_file, len(V), len(F), n_file - len(V), vertex_map)
    if merge and report.merged:
        warnings.warn(str(report), stacklevel=2)
    V = np.ascontiguousarray(V)
    F = np.ascontiguousarray(F)
    return (V, F, report) if return_report else (V, F)


def save_mesh(path, V, F, *, file_type: str | None = None) -> None:
    """Write a triangle mesh to OBJ, PLY, OFF or STL.

    Positions are written exactly: OBJ and OFF as text with 17 significant digits
    (``%.17g``, which reads back as the same float64), PLY as binary little-endian
    float64 with int32 indices. STL (written by trimesh) stores float32 triangle soup: it
    keeps positions only to float32 and loses the shared vertices (read it back with
    ``merge=True``).

    Parameters
    ----------
    path : str or os.PathLike
    V : (n, 3) array_like
    F : (m, 3) int array_like
    file_type : str, optional
        Overrides the extension.
    """
    import trimesh

    path = os.fspath(path)
    ft = _file_type(path, file_type)
    V = as_vertices(V)
    F = as_faces(F, len(V))
    if ft == "obj":
        with open(path, "w") as fh:
            fh.write("# written by ddg\n")
            np.savetxt(fh, V, fmt="v %.17g %.17g %.17g")
            np.savetxt(fh, F + 1, fmt="f %d %d %d")
    elif ft == "off":
        with open(path, "w") as fh:
            fh.write(f"OFF\n{len(V)} {len(F)} 0\n")
            np.savetxt(fh, V, fmt="%.17g %.17g %.17g")
            np.savetxt(fh, F, fmt="3 %d %d %d")
    elif ft == "ply":
        if F.max() >= 2**31:
            raise MeshError("PLY output stores int32 vertex indices")
        header = (
            "ply\nformat binary_little_endian 1.0\ncomment written by ddg\n"
            f"element vertex {len(V)}\nproperty double x\nproperty double y\nproperty double z\n"
            f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n"
        )
        faces = np.empty(len(F), dtype=[("n", "u1"), ("idx", "<i4", (3,))])
        faces["n"] = 3
        faces["idx"] = F
        with open(path, "wb") as fh:
            fh.write(header.encode("ascii"))
            fh.write(V.astype("<f8").tobytes())
            fh.write(faces.tobytes())
    else:
        from trimesh.exchange.stl import export_stl

        mesh = trimesh.Trimesh(V, F, process=False)
        with open(path, "wb") as fh:
            fh.write(export_stl(mesh))
