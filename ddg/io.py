"""Reading and writing triangle meshes (OBJ, PLY, OFF, STL).

``load_mesh`` keeps the file as written: vertex positions exactly and in file order (for
OBJ one vertex per ``v`` line, even when texture coordinates would make other loaders
split vertices at UV seams or per material), faces in file order (polygons are fanned
into triangles). Nothing is merged, removed or reordered unless asked, and what a merge
changed is reported. OBJ and STL are read and written by this module (NumPy only, every
defect a :class:`~ddg.MeshError` naming the line or triangle); PLY and OFF are read
through trimesh. :func:`remove_unreferenced_vertices` drops the vertices no face uses
and returns the index map.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass

import numpy as np

from .errors import MeshError
from .mesh import as_faces, as_vertices

__all__ = [
    "load_mesh",
    "LoadReport",
    "merge_duplicate_vertices",
    "remove_unreferenced_vertices",
    "save_mesh",
]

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


# statements of free-form geometry (curves, surfaces): geometry this reader cannot triangulate
_OBJ_FREEFORM = frozenset("cstype deg bmat step curv curv2 surf parm trim hole scrv sp end con".split())


def _read_obj(path: str):
    """``(V, F)`` of an OBJ file, one vertex per ``v`` line, faces fanned; see :func:`load_mesh`."""
    with open(path, "rb") as fh:
        text = fh.read().decode("latin-1")  # ASCII in practice; names may use other bytes
    V: list[tuple[float, float, float]] = []
    F: list[int] = []

    def error(lineno: int, raw: str, what: str) -> MeshError:
        shown = raw.strip()
        shown = shown if len(shown) <= 60 else shown[:57] + "..."
        return MeshError(f"{path}, line {lineno} ({shown!r}): {what}")

    for lineno, raw in enumerate(text.splitlines(), 1):
        parts = raw.split("#", 1)[0].split()
        if not parts:
            continue
        key = parts[0]
        if key == "v":
            if len(parts) not in (4, 5, 7):
                raise error(lineno, raw, "a 'v' line holds x y z (and optionally w, or r g b), "
                                         f"got {len(parts) - 1} numbers")
            try:
                x, y, z = float(parts[1]), float(parts[2]), float(parts[3])
                [float(t) for t in parts[4:]]
            except ValueError:
                raise error(lineno, raw, "a coordinate is not a number") from None
            if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
                raise error(lineno, raw, "NaN or infinite coordinate")
            V.append((x, y, z))
        elif key == "f":
            n = len(V)
            idx = []
            for tok in parts[1:]:
                try:
                    k = int(tok.split("/", 1)[0])
                except ValueError:
                    raise error(lineno, raw, f"vertex index {tok!r} is not an integer") from None
                if k == 0:
                    raise error(lineno, raw, "vertex index 0 (OBJ indices start at 1; "
                                             "negative ones count back from the last 'v' line read)")
                if k > n or -k > n:
                    raise error(lineno, raw, f"vertex index {k} out of range: {n} 'v' lines "
                                             "read so far")
                idx.append(k - 1 if k > 0 else n + k)
            if len(idx) < 3:
                raise error(lineno, raw, f"a face needs at least 3 vertices, got {len(idx)} "
                                         "(truncated face?)")
            for t in range(1, len(idx) - 1):
                F.extend((idx[0], idx[t], idx[t + 1]))
        elif key in _OBJ_FREEFORM:
            raise error(lineno, raw, f"free-form geometry ({key!r}) is not read; "
                                     "export the mesh as triangles or polygons")
    if not F:
        raise MeshError(f"{path} holds no triangles")
    return np.array(V, dtype=np.float64).reshape(-1, 3), np.array(F, dtype=np.int64).reshape(-1, 3)


_STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])


def _read_stl(path: str):
    """``(V, F)`` of a binary or ASCII STL file: three vertices per triangle, in order."""
    with open(path, "rb") as fh:
        data = fh.read()
    n = int.from_bytes(data[80:84], "little") if len(data) >= 84 else -1
    if n >= 0 and len(data) == 84 + 50 * n:
        X = np.frombuffer(data, dtype=_STL_RECORD, count=n, offset=84)["corners"]
        X = X.astype(np.float64).reshape(-1, 3)
        bad = np.flatnonzero(~np.isfinite(X).all(axis=1))
        if bad.size:
            raise MeshError(f"{path}: triangle {bad[0] // 3} has a NaN or infinite coordinate")
    elif data.lstrip()[:5].lower() == b"solid":
        X = _read_stl_ascii(path, data.decode("latin-1"))
    else:
        size = f"{84 + 50 * n} bytes" if n >= 0 else "at least 84 bytes"
        raise MeshError(f"{path}: not an ASCII STL (no 'solid' at the start), and not a complete "
                        f"binary STL: its header announces {max(n, 0)} triangles ({size}) but the "
                        f"file has {len(data)} bytes (truncated?)")
    if len(X) == 0:
        raise MeshError(f"{path} holds no triangles")
    return X, np.arange(len(X), dtype=np.int64).reshape(-1, 3)


def _read_stl_ascii(path: str, text: str) -> np.ndarray:
    X: list[tuple[float, float, float]] = []
    in_loop, corners, ended, lineno = False, 0, False, 0
    for lineno, raw in enumerate(text.splitlines(), 1):
        parts = raw.split()
        if not parts:
            continue
        key = parts[0].lower()
        if key == "vertex":
            try:
                if len(parts) != 4:
                    raise ValueError
                xyz = float(parts[1]), float(parts[2]), float(parts[3])
            except ValueError:
                raise MeshError(f"{path}, line {lineno}: a 'vertex' line holds three numbers") from None
            if not (in_loop and all(math.isfinite(c) for c in xyz)):
                raise MeshError(f"{path}, line {lineno}: " + (
                    "NaN or infinite coordinate" if in_loop else "'vertex' outside 'outer loop'"))
            X.append(xyz)
            corners += 1
        elif key == "outer":
            in_loop, corners = True, 0
        elif key == "endloop":
            if corners != 3:
                raise MeshError(f"{path}, line {lineno}: a facet has {corners} vertices, not 3")
            in_loop = False
        elif key == "endsolid":
            ended = True
    if in_loop or not ended:
        raise MeshError(f"{path}: ends at line {lineno} before 'endsolid' (truncated?)")
    return np.array(X, dtype=np.float64).reshape(-1, 3)


def _write_stl(path: str, V: np.ndarray, F: np.ndarray) -> None:
    """Binary STL: float32 unit normals and corners (zero normals on zero-area faces)."""
    big = np.abs(V) > np.finfo(np.float32).max
    if big.any():
        bad = np.flatnonzero(big.any(axis=1))
        raise MeshError(f"STL stores float32 coordinates: vertices {bad[:10].tolist()} exceed "
                        f"{np.finfo(np.float32).max:.4g} (save as OBJ, PLY or OFF instead)")
    X = V[F]
    N = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    length = np.linalg.norm(N, axis=1, keepdims=True)
    N = np.divide(N, length, out=np.zeros_like(N), where=length > 0)
    rec = np.zeros(len(F), dtype=_STL_RECORD)
    rec["normal"] = N
    rec["corners"] = X
    with open(path, "wb") as fh:
        fh.write(b"binary STL written by ddg".ljust(80, b" "))
        fh.write(np.uint32(len(F)).tobytes())
        fh.write(rec.tobytes())


def remove_unreferenced_vertices(V, F):
    """Drop the vertices that no face uses, keeping the others in order.

    :class:`ddg.Topology` and :func:`ddg.validate_mesh` refuse unreferenced vertices
    (stray points of a scan, the 1113 loose vertices of some bunny files): this is the
    explicit repair, returning the index map so that per-vertex data can follow.

    Parameters
    ----------
    V : (n, 3) array_like
    F : (m, 3) int array_like

    Returns
    -------
    V : (n', 3) float array
        The referenced vertices, in their original order.
    F : (m, 3) int array
        The faces, re-indexed (same order).
    old_to_new : (n,) int array
        New index of every old vertex, -1 for the removed ones (so ``V_new[old_to_new[i]]
        == V[i]`` wherever ``old_to_new[i] >= 0``, and ``F_new == old_to_new[F]``).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0.0, 0, 0], [9, 9, 9], [1, 0, 0], [0, 1, 0]])
    >>> V2, F2, old_to_new = ddg.remove_unreferenced_vertices(V, [[0, 2, 3]])
    >>> F2.tolist(), old_to_new.tolist()
    ([[0, 1, 2]], [0, -1, 1, 2])
    """
    V = as_vertices(V)
    F = as_faces(F, len(V))
    used = np.zeros(len(V), dtype=bool)
    used[F.reshape(-1)] = True
    old_to_new = np.full(len(V), -1, dtype=np.int64)
    old_to_new[used] = np.arange(int(used.sum()))
    return V[used].copy(), old_to_new[F], old_to_new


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
        If the file holds no triangles, or (OBJ, STL) a line or record is malformed; the
        message names the line: a ``v`` line without three finite coordinates, a face
        index that is 0, not an integer or beyond the vertices read so far, a face with
        fewer than three vertices, free-form geometry; a binary STL whose size does not
        match its triangle count (truncated), an ASCII STL without ``endsolid``.

    Notes
    -----
    **OBJ** is read by this module: ``v`` lines give the vertices in file order (a fourth
    number ``w`` or three colour numbers are accepted and ignored); ``f`` lines give
    faces, each corner ``v``, ``v/vt``, ``v/vt/vn`` or ``v//vn`` (only ``v`` is used);
    positive indices count from 1, negative ones back from the last ``v`` line read so
    far (``-1`` is the latest vertex); a polygon with ``k > 3`` corners becomes the ``k - 2``
    triangles of the fan around its first corner. ``vt``, ``vn``, ``usemtl``, ``mtllib``,
    ``o``, ``g``, ``s``, line (``l``) and point (``p``) statements and comments are
    ignored, so texture coordinates and materials never split vertices and need no
    image library. **STL** (binary or ASCII) is read by this module too: three vertices
    per triangle, as stored; pass ``merge=True`` to connect them. **PLY** and **OFF** are
    read with trimesh (``process=False, maintain_order=True``, which keeps the vertices
    as stored).
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(path)
    ft = _file_type(path, file_type)
    if ft == "obj":
        V, F = _read_obj(path)
    elif ft == "stl":
        V, F = _read_stl(path)
    else:
        import trimesh

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mesh = trimesh.load(path, file_type=ft, process=False, maintain_order=True,
                                force="mesh", skip_materials=True)
        V = np.asarray(mesh.vertices, dtype=np.float64)
        F = np.asarray(mesh.faces, dtype=np.int64)
        if F.size == 0:
            raise MeshError(f"{path} holds no triangles")
        V = as_vertices(V)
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
    float64 with int32 indices. STL (binary) stores float32 triangle soup: it keeps
    positions only to float32 and loses the shared vertices (read it back with
    ``merge=True``); coordinates beyond the float32 range are refused (they would be
    written as infinities).

    Parameters
    ----------
    path : str or os.PathLike
    V : (n, 3) array_like
    F : (m, 3) int array_like
    file_type : str, optional
        Overrides the extension.

    Raises
    ------
    MeshError
        On NaN or infinite coordinates, indices out of range, or (STL) coordinates beyond
        the float32 range.
    """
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
        _write_stl(path, V, F)
