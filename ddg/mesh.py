"""Triangle-mesh connectivity and validation (chapter "Triangle meshes").

A mesh is a pair of plain arrays ``(V, F)``: ``V`` of shape ``(n, 3)`` holds vertex
positions, ``F`` of shape ``(m, 3)`` holds vertex indices of counter-clockwise
triangles. Connectivity that depends on ``F`` alone is computed once, in an
immutable :class:`Topology`, and reused for any number of vertex positions.

Conventions (chapter "Notation and conventions")
------------------------------------------------
* Corner ``c`` of face ``f`` is vertex ``F[f, c]``.
* Halfedge ``h = 3 f + c`` is the halfedge of face ``f`` *opposite* corner ``c``: it runs
  from ``F[f, (c + 1) % 3]`` to ``F[f, (c + 2) % 3]``. So ``next(h) = 3 f + (c + 1) % 3``,
  and the corner angle at ``c`` and the edge opposite it share the index ``h``.
* Undirected edges are stored once, as ``(i, j)`` with ``i < j``. ``edge_faces[e, 0]`` is the
  face that traverses the edge as ``i -> j``, ``edge_faces[e, 1]`` the face that traverses it
  as ``j -> i``; ``-1`` marks a missing face (a boundary edge).
* The flap of edge ``e`` is ``(i, j, k, l)``: its vertices and the vertices opposite it in
  ``edge_faces[e, 0]`` (``k``) and ``edge_faces[e, 1]`` (``l``).

Validation policy
-----------------
Every function of :mod:`ddg` that takes a mesh checks its input; what it checks depends on
what its result depends on, and is the same whether ``F`` is a face array or a
:class:`Topology`. Bad input raises :class:`~ddg.MeshError` (a ``ValueError``) naming the
offending elements (the first ten and a count); nothing is repaired silently.

1. *Always* (every function, one pass over the arrays): ``V`` is a real ``(n, 3)`` array of
   finite numbers, ``F`` a non-empty integer ``(m, 3)`` array with every index in
   ``[0, n)``. Coordinates of any magnitude a float64 holds are accepted: beyond about
   ``1e±38`` they are rescaled by an exact power of two before products of coordinate
   differences are formed, and a result that float64 cannot hold (an area of a mesh at
   ``1e300``) is an error, not ``inf`` or 0.
2. *Where the formula divides by it*: faces of zero area (normals, cotangents, Voronoi and
   mixed areas, gradients).
3. *Connectivity*, the conditions :class:`Topology` checks: no face with a repeated index,
   no edge with more than two faces, consistent orientation, one fan of faces at every
   vertex, no unreferenced vertex. Checked by every function whose result combines the
   faces around a vertex or an edge — vertex normals and areas, edge lengths, dihedral
   angles, cotan weights and Laplacians, mass matrices, the divergence and vertex
   gradients, the solvers, angle defect and the curvatures — because there a non-manifold
   or inconsistently oriented mesh gives a number that is no property of a surface.
   Given a face array they run :func:`check_connectivity` (a compiled pass, remembered for
   face arrays seen recently and still equal); given a ``Topology`` nothing, it was
   checked when built. Pass a ``Topology`` in loops that change ``V`` only.
4. *Not checked* where a result is a property of each face alone: face areas, normals,
   corner angles and cotangents, edge vectors, hat-function gradients, the gradient
   operator and barycentric coordinates accept any set of triangles.

:func:`validate_mesh` checks everything at once and :func:`inspect_mesh` lists every defect
without raising.
"""

from __future__ import annotations

import threading
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from . import _kernels
from .errors import MeshError

__all__ = [
    "as_faces",
    "as_mesh",
    "as_scaled_mesh",
    "as_vertices",
    "check_connectivity",
    "flip_edges",
    "inspect_mesh",
    "MeshReport",
    "Topology",
    "validate_mesh",
]

_MAX_LISTED = 10


def _listing(items) -> str:
    """Short text listing of offending elements: the first few and a count.

    Only the shown elements are converted to text, so a listing of millions of offenders
    costs no more than one of ten.
    """
    total = len(items)
    head = [tuple(int(x) for x in np.atleast_1d(it)) if np.ndim(it) else int(it)
            for it in items[:_MAX_LISTED]]
    shown = ", ".join(str(it) for it in head)
    more = total - _MAX_LISTED
    return shown + (f" and {more} more" if more > 0 else "")


# Coordinates whose largest magnitude lies outside [2**-_SAFE_EXP, 2**_SAFE_EXP] are
# rescaled by a power of two before products of coordinate differences are formed: the
# squared cross products (fourth powers of lengths) then neither overflow nor underflow.
_SAFE_EXP = 128


def _vertices_and_exponent(V, n_vertices: int | None = None):
    """:func:`as_vertices` and the power of two ``e`` to divide ``V`` by (0: none needed).

    ``e`` is nonzero only when the largest coordinate magnitude is outside
    ``[2**-128, 2**128]`` (about 3e-39 .. 3e38); then ``V / 2**e`` has its largest magnitude
    in ``[0.5, 1)``. Multiplying by a power of two is exact, so a quantity computed from
    ``V / 2**e`` is the quantity of ``V`` times ``2**(-p e)`` for its power ``p`` of length.
    """
    V = np.asarray(V)
    if V.ndim != 2 or V.shape[1] != 3:
        raise MeshError(f"V must have shape (n, 3), got {V.shape}")
    if not (np.issubdtype(V.dtype, np.floating) or np.issubdtype(V.dtype, np.integer)):
        raise MeshError(f"V must hold real numbers, got dtype {V.dtype}")
    V = np.ascontiguousarray(V, dtype=np.float64)
    if n_vertices is not None and V.shape[0] != n_vertices:
        raise MeshError(f"V has {V.shape[0]} rows but the mesh has {n_vertices} vertices")
    if V.size == 0:
        return V, 0
    amax, finite = _kernels.finite_max_abs(V.reshape(-1))
    if not finite:
        bad = np.flatnonzero(~np.isfinite(V).all(axis=1))
        raise MeshError(f"V has NaN or infinite coordinates at vertices {_listing(bad)}")
    e = 0
    if amax > 0:
        k = int(np.frexp(amax)[1])  # amax = m 2**k, 0.5 <= m < 1
        if not -_SAFE_EXP <= k <= _SAFE_EXP:
            e = k
    return V, e


def _scaled_vertices(V, n_vertices: int | None = None):
    """``(V / 2**e, e)``: checked positions rescaled into the safe range (see above)."""
    V, e = _vertices_and_exponent(V, n_vertices)
    return (np.ldexp(V, -e) if e else V), e


def _unscale(x, power: int, e: int, what: str):
    """``x * 2**(power * e)``, exactly; a quantity that is not representable is an error.

    ``x`` is an array (or a sparse matrix, scaled in its data) computed from ``V / 2**e``;
    ``power`` is its power of length (2 for areas, -1 for curvatures, 0 for angles).
    """
    if e == 0 or power == 0:
        return x
    data = x.data if hasattr(x, "tocsr") else x
    with np.errstate(over="ignore", under="ignore"):
        y = np.ldexp(data, power * e)
    tiny = np.finfo(np.float64).tiny
    over = ~np.isfinite(y) & np.isfinite(data)
    under = (np.abs(y) < tiny) & (data != 0)
    if over.any() or under.any():
        kind = "above the largest" if over.any() else "below the smallest normal"
        raise MeshError(
            f"{what} of this mesh (coordinates up to 2**{e}, about 1e{e * np.log10(2):.0f}) "
            f"would be {kind} float64 number: it scales like length**{power}; rescale the mesh")
    if hasattr(x, "tocsr"):
        x = x.copy()
        x.data = y
        return x
    return y


def as_vertices(V, n_vertices: int | None = None) -> np.ndarray:
    """Check vertex positions and return them as a float64 ``(n, 3)`` array.

    Parameters
    ----------
    V : (n, 3) array_like of real numbers
        Vertex positions.
    n_vertices : int, optional
        Required number of rows (for example ``Topology.n_vertices``).

    Returns
    -------
    V : (n, 3) C-contiguous float64 numpy array
        ``V`` itself when it already is one (no copy).

    Raises
    ------
    MeshError
        If ``V`` is not a real ``(n, 3)`` array, has the wrong number of rows, or holds
        NaN or infinite coordinates (the message names the vertices).
    """
    return _vertices_and_exponent(V, n_vertices)[0]


def as_faces(F, n_vertices: int | None = None) -> np.ndarray:
    """Check a face array and return it as an int64 ``(m, 3)`` array.

    Parameters
    ----------
    F : (m, 3) array_like of integers
        Vertex indices of the triangles.
    n_vertices : int, optional
        Number of vertices; when given, every index must lie in ``[0, n_vertices)``.

    Returns
    -------
    F : (m, 3) C-contiguous int64 numpy array
        ``F`` itself when it already is one (no copy).

    Raises
    ------
    MeshError
        If ``F`` is not an integer ``(m, 3)`` array, is empty, or (with ``n_vertices``)
        holds an index out of range (the message names the faces).
    """
    F = _face_array(F)
    lo, hi = _kernels.index_bounds(F.reshape(-1))  # one pass instead of min() and max()
    if lo < 0 or (n_vertices is not None and hi >= n_vertices):
        bound = n_vertices if n_vertices is not None else "n"
        bad = np.flatnonzero(((F < 0) | (F >= (n_vertices if n_vertices is not None else hi + 1))).any(axis=1))
        raise MeshError(
            f"F has vertex indices out of range [0, {bound}) in faces {_listing(bad)}"
        )
    return F


def _face_array(F) -> np.ndarray:
    """The checks of :func:`as_faces` but the index range, and its conversion."""
    F = np.asarray(F)
    if F.ndim != 2 or F.shape[1] != 3:
        raise MeshError(f"F must have shape (m, 3) (triangles), got {F.shape}")
    if F.shape[0] == 0:
        raise MeshError("F has no faces")
    if not np.issubdtype(F.dtype, np.integer):
        raise MeshError(f"F must hold integer vertex indices, got dtype {F.dtype}")
    return np.ascontiguousarray(F, dtype=np.int64)


def _halfedge_keys(F: np.ndarray):
    """Origins and tips of the 3m halfedges ``h = 3 f + c`` (opposite corner c)."""
    origin = np.empty(F.size, dtype=np.int64)
    tip = np.empty(F.size, dtype=np.int64)
    origin[0::3], origin[1::3], origin[2::3] = F[:, 1], F[:, 2], F[:, 0]
    tip[0::3], tip[1::3], tip[2::3] = F[:, 2], F[:, 0], F[:, 1]
    return origin, tip


def _group_halfedges(F: np.ndarray, n: int):
    """Group the halfedges by undirected edge.

    Returns origins and tips of the halfedges, the halfedges sorted by undirected key
    ``(min, max)`` (ties in halfedge order), the edge id of every halfedge, and per edge
    the first position in the sorted order and the number of halfedges on it.
    """
    origin, tip = _halfedge_keys(F)
    n_h = origin.size
    key = np.minimum(origin, tip)
    key *= n
    key += np.maximum(origin, tip)
    bits = max(int(n_h - 1).bit_length(), 1)
    if n > 0 and (n * n) << bits < 2**63:
        # pack the halfedge index into the low bits of the key: a plain (SIMD) sort
        # instead of an argsort, and shifts instead of divisions to unpack
        key <<= bits
        key |= np.arange(n_h)
        key.sort()
        order = key & ((1 << bits) - 1)
        key >>= bits
        skey = key
    else:  # pragma: no cover - meshes beyond ~2e6 vertices
        order = np.argsort(key, kind="stable")
        skey = key[order]
    first = np.empty(n_h, dtype=bool)
    first[0] = True
    np.not_equal(skey[1:], skey[:-1], out=first[1:])
    starts = np.flatnonzero(first)
    counts = np.diff(np.append(starts, n_h))
    edge_of_sorted = np.cumsum(first) - 1
    he_edge = np.empty(n_h, dtype=np.int64)
    he_edge[order] = edge_of_sorted
    return origin, tip, order, he_edge, starts, counts


def _vertex_fans(n: int, deg: np.ndarray, he_twin: np.ndarray, start: np.ndarray):
    """Walk the fan of every vertex counter-clockwise from ``start``.

    The ccw successor of an outgoing halfedge ``h`` of vertex ``v`` is ``twin(prev(h))``.
    Returns the CSR pointer (by vertex degree), the outgoing halfedges in fan order, the
    number of halfedges each walk reached; ``deg`` are the vertex degrees (incident faces).
    """
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(deg, out=ptr[1:])
    ring_he = np.full(ptr[-1], -1, dtype=np.int64)
    reached = np.zeros(n, dtype=np.int64)
    # succ[h] = twin(prev(h)); prev(3f) = 3f + 2, prev(3f + 1) = 3f, prev(3f + 2) = 3f + 1
    succ = np.empty_like(he_twin)
    succ[0::3], succ[1::3], succ[2::3] = he_twin[2::3], he_twin[0::3], he_twin[1::3]
    active = np.flatnonzero(start >= 0)
    slot = ptr[active]
    cur = start[active]
    first = cur
    k = 0
    limit = int(deg.max()) if deg.size else 0
    while active.size and k < limit:
        ring_he[slot + k] = cur
        cur = succ[cur]
        keep = (cur >= 0) & (cur != first)
        if not keep.all():
            reached[active[~keep]] = k + 1
            active, slot, cur, first = active[keep], slot[keep], cur[keep], first[keep]
        k += 1
    reached[active] = k
    return ptr, ring_he, reached


@dataclass(frozen=True)
class MeshReport:
    """Every defect :func:`inspect_mesh` found in a mesh.

    Each field lists offending elements (empty when there are none). Index arrays refer
    to the rows of ``V`` and ``F`` as given.

    Attributes
    ----------
    n_vertices, n_faces : int
    nonfinite_vertices : (k,) int array
        Vertices with a NaN or infinite coordinate.
    out_of_range_faces : (k,) int array
        Faces with an index outside ``[0, n_vertices)``.
    repeated_index_faces : (k,) int array
        Faces that name the same vertex twice.
    zero_area_faces : (k,) int array
        Faces whose area is at most ``area_rtol`` times their longest edge squared.
    nonmanifold_edges : (k, 2) int array
        Edges ``(i, j)``, ``i < j``, shared by more than two faces.
    inconsistent_edges : (k, 2) int array
        Edges whose two faces traverse them in the same direction (orientation flips).
    nonmanifold_vertices : (k,) int array
        Vertices whose incident faces form more than one fan.
    unreferenced_vertices : (k,) int array
        Vertices no face uses.
    boundary_edges : (k, 2) int array
        Edges with a single incident face (not a defect for open surfaces).
    """

    n_vertices: int
    n_faces: int
    nonfinite_vertices: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    out_of_range_faces: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    repeated_index_faces: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    zero_area_faces: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    nonmanifold_edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2), np.int64))
    inconsistent_edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2), np.int64))
    nonmanifold_vertices: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    unreferenced_vertices: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64))
    boundary_edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2), np.int64))

    _MESSAGES = (
        ("nonfinite_vertices", "NaN or infinite coordinates at vertices"),
        ("out_of_range_faces", "vertex indices out of range in faces"),
        ("repeated_index_faces", "degenerate faces (a repeated vertex index)"),
        ("zero_area_faces", "degenerate faces (zero area)"),
        ("nonmanifold_edges", "non-manifold edges (more than two faces) at vertices"),
        ("inconsistent_edges", "inconsistently oriented faces across edges"),
        ("nonmanifold_vertices", "non-manifold vertices (more than one fan of faces)"),
        ("unreferenced_vertices", "unreferenced vertices"),
        ("boundary_edges", "boundary edges"),
    )

    def problems(self, *, unreferenced: bool = True, boundary: bool = False) -> list[str]:
        """One sentence per kind of defect present, naming the offending elements."""
        out = []
        for name, text in self._MESSAGES:
            if name == "unreferenced_vertices" and not unreferenced:
                continue
            if name == "boundary_edges" and not boundary:
                continue
            items = getattr(self, name)
            if len(items):
                out.append(f"{len(items)} {text}: {_listing(items)}")
                if name == "unreferenced_vertices":
                    out[-1] += " (drop them with ddg.remove_unreferenced_vertices(V, F))"
        return out

    @property
    def is_manifold(self) -> bool:
        """No non-manifold edge and no non-manifold vertex."""
        return not (len(self.nonmanifold_edges) or len(self.nonmanifold_vertices))

    @property
    def is_closed(self) -> bool:
        """No boundary edge."""
        return not len(self.boundary_edges)

    def __str__(self) -> str:
        lines = self.problems(boundary=True)
        head = f"mesh with {self.n_vertices} vertices and {self.n_faces} faces"
        return head + (": " + "; ".join(lines) if lines else ": no defects found")


def inspect_mesh(V, F, *, area_rtol: float = 1e-14) -> MeshReport:
    """List every defect of a triangle mesh without raising.

    Parameters
    ----------
    V : (n, 3) array_like
        Vertex positions.
    F : (m, 3) array_like of int
        Triangles.
    area_rtol : float
        A face counts as zero-area when ``2 A_f <= area_rtol * max_edge_length**2``; a
        finite number ``>= 0``.

    Returns
    -------
    MeshReport
        The defects found; see :class:`MeshReport`. Structural checks (edges, fans,
        orientation) are made only when every index is in range.

    Raises
    ------
    MeshError
        Only if ``V`` or ``F`` do not have the shapes and dtypes of a triangle mesh.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    >>> F = np.array([[0, 1, 2], [2, 1, 3]])
    >>> report = ddg.inspect_mesh(V, F)
    >>> report.is_manifold, report.is_closed, len(report.boundary_edges)
    (True, False, 4)
    """
    if not (isinstance(area_rtol, (int, float, np.integer, np.floating))
            and not isinstance(area_rtol, (bool, np.bool_)) and 0 <= area_rtol < np.inf):
        raise ValueError(f"area_rtol must be a finite number >= 0, got {area_rtol!r}")
    V = np.asarray(V)
    if V.ndim != 2 or V.shape[1] != 3:
        raise MeshError(f"V must have shape (n, 3), got {V.shape}")
    if not (np.issubdtype(V.dtype, np.floating) or np.issubdtype(V.dtype, np.integer)):
        raise MeshError(f"V must hold real numbers, got dtype {V.dtype}")
    V = V.astype(np.float64, copy=False)
    F = as_faces(F)
    n, m = V.shape[0], F.shape[0]
    out = {"n_vertices": n, "n_faces": m}
    out["nonfinite_vertices"] = np.flatnonzero(~np.isfinite(V).all(axis=1))
    out["out_of_range_faces"] = np.flatnonzero(((F < 0) | (F >= n)).any(axis=1))
    if out["out_of_range_faces"].size:
        return MeshReport(**out)
    used = np.zeros(n, dtype=bool)
    used[F.reshape(-1)] = True
    out["unreferenced_vertices"] = np.flatnonzero(~used)
    repeated = (F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 2] == F[:, 0])
    out["repeated_index_faces"] = np.flatnonzero(repeated)
    # the zero-area test is scale-invariant: rescale extreme coordinates (exactly)
    finite_rows = np.isfinite(V).all(axis=1)
    amax = float(np.abs(V[finite_rows]).max()) if finite_rows.any() else 0.0
    k = int(np.frexp(amax)[1]) if amax > 0 else 0
    if not -_SAFE_EXP <= k <= _SAFE_EXP:
        V = np.ldexp(V, -k)
    with np.errstate(invalid="ignore", over="ignore"):
        e1 = V[F[:, 1]] - V[F[:, 0]]
        e2 = V[F[:, 2]] - V[F[:, 0]]
        e3 = V[F[:, 2]] - V[F[:, 1]]
        dbl = np.linalg.norm(np.cross(e1, e2), axis=1)
        lmax2 = np.max(np.stack([(e1 * e1).sum(1), (e2 * e2).sum(1), (e3 * e3).sum(1)]), axis=0)
        zero = (dbl <= area_rtol * lmax2) & ~repeated & np.isfinite(dbl)
    out["zero_area_faces"] = np.flatnonzero(zero)

    # Edges: group the 3m halfedges by undirected edge (faces with a repeated index are
    # left out of the structural checks; they are reported above).
    good = np.flatnonzero(~repeated)
    if good.size:
        Fg = F[good]
        origin, tip, order, he_edge, starts, counts = _group_halfedges(Fg, n)
        lo = np.minimum(origin, tip)[order[starts]]
        hi = np.maximum(origin, tip)[order[starts]]
        edges = np.stack([lo, hi], axis=1)
        out["nonmanifold_edges"] = edges[counts > 2]
        out["boundary_edges"] = edges[counts == 1]
        # orientation: on a two-face edge the two halfedges must run opposite ways
        two = np.flatnonzero(counts == 2)
        ha = order[starts[two]]
        hb = order[starts[two] + 1]
        same = origin[ha] == origin[hb]
        out["inconsistent_edges"] = edges[two[same]]
        # fans: corners at a vertex are linked when their faces share an edge at it
        out["nonmanifold_vertices"] = _count_fans(Fg, n, origin, tip, order, starts, counts)
    return MeshReport(**out)


def _count_fans(F, n, origin, tip, order, starts, counts):
    """Vertices whose incident corners form more than one edge-connected fan."""
    m = F.shape[0]
    # consecutive halfedges of the same undirected edge (chains for non-manifold edges)
    pos = np.arange(order.size)
    group_end = np.repeat(starts + counts, counts)
    has_next = pos + 1 < group_end
    ha = order[pos[has_next]]
    hb = order[pos[has_next] + 1]
    fa, fb = ha // 3, hb // 3
    corner = lambda f, v: 3 * f + np.argmax(F[f] == v[:, None], axis=1)  # noqa: E731
    rows, cols = [], []
    for endpoint in (origin, tip):
        v = endpoint[ha]
        rows.append(corner(fa, v))
        cols.append(corner(fb, v))
    rows = np.concatenate(rows)
    cols = np.concatenate(cols)
    graph = sp.coo_matrix((np.ones(rows.size, np.int8), (rows, cols)), shape=(3 * m, 3 * m))
    _, label = connected_components(graph, directed=False)
    vert = F.reshape(-1)
    # number of distinct labels per vertex
    pairs = np.unique(vert.astype(np.int64) * (3 * m) + label)
    fans = np.bincount(pairs // (3 * m), minlength=n)
    return np.flatnonzero(fans > 1)


def validate_mesh(V, F, *, closed: bool = False, unreferenced: str = "error",
                  area_rtol: float = 1e-14):
    """Check that ``(V, F)`` is a valid oriented 2-manifold triangle mesh.

    Checks, in this order: shapes and dtypes, finite coordinates, indices in range,
    degenerate faces (a repeated index or zero area), non-manifold edges, inconsistent
    orientation, non-manifold vertices, unreferenced vertices and, with ``closed=True``,
    boundary edges.

    Parameters
    ----------
    V : (n, 3) array_like
        Vertex positions.
    F : (m, 3) array_like of int
        Triangles, counter-clockwise seen from the side the normals point to.
    closed : bool
        Also require a closed surface (no boundary edge).
    unreferenced : {"error", "warn", "ignore"}
        What to do with vertices no face uses. The default is an error: such a vertex
        has zero area and every pointwise quantity divided by it would be NaN.
    area_rtol : float
        Relative threshold of the zero-area test, see :func:`inspect_mesh`.

    Returns
    -------
    V : (n, 3) float64 array
    F : (m, 3) int64 array

    Raises
    ------
    MeshError
        Listing every defect found, each with the offending vertices, edges or faces.
        The full :class:`MeshReport` is attached as the exception's ``report``.

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.tetrahedron()
    >>> V, F = ddg.validate_mesh(V, F, closed=True)
    >>> try:
    ...     ddg.validate_mesh(V, F[:3], closed=True)
    ... except ddg.MeshError as err:
    ...     print(err)
    invalid mesh: 3 boundary edges: (1, 2), (1, 3), (2, 3)
    """
    if unreferenced not in ("error", "warn", "ignore"):
        raise ValueError(f"unreferenced must be 'error', 'warn' or 'ignore', got {unreferenced!r}")
    report = inspect_mesh(V, F, area_rtol=area_rtol)
    problems = report.problems(unreferenced=(unreferenced == "error"), boundary=closed)
    if problems:
        err = MeshError("invalid mesh: " + "; ".join(problems))
        err.report = report
        raise err
    if unreferenced == "warn" and len(report.unreferenced_vertices):
        warnings.warn(
            f"{len(report.unreferenced_vertices)} unreferenced vertices: "
            f"{_listing(report.unreferenced_vertices)}",
            stacklevel=2,
        )
    return np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)


# Face arrays that passed check_connectivity, as private copies (most recent first): a
# later call with an equal array (compared element by element, so an edit is always
# seen) skips the check. Bounded in total size.
_CHECKED: list[tuple[int, np.ndarray]] = []
_CHECKED_BYTES = 64 * 2**20
_CHECKED_LOCK = threading.Lock()


def check_connectivity(F, n_vertices: int) -> np.ndarray:
    """Check that ``F`` is an oriented manifold mesh using all ``n_vertices`` vertices.

    The conditions :class:`Topology` checks — no face with a repeated index, no edge with
    more than two faces or with two faces traversing it the same way, every vertex's faces
    one fan, no unreferenced vertex — in one compiled pass, without building the
    connectivity. A face array equal to one checked recently (and still equal: the
    comparison is element by element) is recognised in one pass and not checked again.

    Parameters
    ----------
    F : (m, 3) array_like of int
    n_vertices : int

    Returns
    -------
    F : (m, 3) C-contiguous int64 array (as :func:`as_faces` returns it)

    Raises
    ------
    MeshError
        The error :class:`Topology` raises, naming the offending elements.
    """
    F = _face_array(F)
    n = int(n_vertices)
    flat = F.reshape(-1)
    with _CHECKED_LOCK:  # equal to an array checked with n vertices: its indices are in range
        for k, (nk, Fk) in enumerate(_CHECKED):
            if nk == n and Fk.size == flat.size and _kernels.equal_faces(Fk, flat):
                _CHECKED.insert(0, _CHECKED.pop(k))
                return F
    F = as_faces(F, n)
    small = n < 2**31
    corner = np.empty(F.size, dtype=np.int32 if F.size < 2**31 else np.int64)
    defect = _kernels.connectivity_defect(F, n, corner)
    del corner  # scratch: freed before the copy below is made
    if defect:
        Topology(F, n)  # raises, naming the offending elements
        raise MeshError("not an oriented manifold mesh")  # pragma: no cover - both checks agree
    if F.nbytes <= _CHECKED_BYTES:
        with _CHECKED_LOCK:
            _CHECKED.insert(0, (n, flat.astype(np.int32 if small else np.int64)))  # a copy
            total = 0
            for k, (_, Fk) in enumerate(_CHECKED):
                total += Fk.nbytes
                if total > _CHECKED_BYTES:
                    del _CHECKED[k:]
                    break
    return F


def _readonly(a: np.ndarray) -> np.ndarray:
    """A read-only view (never freezes the caller's array: the flag is set on a view)."""
    v = np.ascontiguousarray(a).view()
    v.setflags(write=False)
    return v


def _topology_numpy(F: np.ndarray, n: int):
    """The arrays of :class:`Topology` (as :func:`ddg._kernels.topology_arrays` returns
    them, without the status) with whole-array NumPy, raising the :class:`MeshError` of
    the first defect; ``F`` a C-contiguous int64 array with indices in range.
    """
    m = F.shape[0]
    repeated = (F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 2] == F[:, 0])
    if repeated.any():
        raise MeshError(f"degenerate faces (a repeated vertex index): {_listing(np.flatnonzero(repeated))}")
    origin, tip, order, he_edge, starts, counts = _group_halfedges(F, n)
    n_e = starts.size
    first_he = order[starts]
    o1, t1 = origin[first_he], tip[first_he]
    edges = np.empty((n_e, 2), dtype=np.int64)
    np.minimum(o1, t1, out=edges[:, 0])
    np.maximum(o1, t1, out=edges[:, 1])
    if counts.max() > 2:
        raise MeshError(f"non-manifold edges (more than two faces) at vertices {_listing(edges[counts > 2])}")
    # pairs of halfedges on interior edges; column 0 runs lo -> hi, column 1 hi -> lo
    two = counts == 2
    ha = first_he[two]
    hb = order[starts[two] + 1]
    fwd = origin < tip
    a_fwd = fwd[ha]
    same = a_fwd == fwd[hb]
    if same.any():
        raise MeshError(
            f"inconsistently oriented faces across edges {_listing(edges[two][same])} "
            "(two faces traverse each of them in the same direction)"
        )
    twin = np.full(3 * m, -1, dtype=np.int64)
    twin[ha] = hb
    twin[hb] = ha
    edge_he = np.full((n_e, 2), -1, dtype=np.int64)
    edge_he[two, 0] = np.where(a_fwd, ha, hb)
    edge_he[two, 1] = np.where(a_fwd, hb, ha)
    one = ~two
    hs = first_he[one]
    s_fwd = fwd[hs]
    edge_he[one, 0] = np.where(s_fwd, hs, -1)
    edge_he[one, 1] = np.where(s_fwd, -1, hs)
    deg = np.bincount(F.reshape(-1), minlength=n)
    if not deg.all():
        raise MeshError(f"unreferenced vertices: {_listing(np.flatnonzero(deg == 0))} "
                        f"(drop them with ddg.remove_unreferenced_vertices(V, F), which "
                        f"also returns the map from old to new vertex indices)")
    # one outgoing halfedge per vertex; boundary vertices take their boundary one
    vh = np.empty(n, dtype=np.int64)
    base = 3 * np.arange(m)
    vh[F[:, 0]] = base + 2  # halfedge 3f + 2 runs F[f, 0] -> F[f, 1]
    vh[F[:, 1]] = base
    vh[F[:, 2]] = base + 1
    bnd = np.flatnonzero(twin < 0)
    vh[origin[bnd]] = bnd
    ptr, ring_he, reached = _vertex_fans(n, deg, twin, vh)
    if (reached != deg).any():
        bad = np.flatnonzero(reached != deg)
        raise MeshError(f"non-manifold vertices (more than one fan of faces): {_listing(bad)}")

    has = edge_he >= 0
    efaces = np.where(has, edge_he // 3, -1)
    ecorner = np.where(has, edge_he % 3, -1)
    flat = F.reshape(-1)
    flaps = np.empty((n_e, 4), dtype=np.int64)
    flaps[:, :2] = edges
    flaps[:, 2] = np.where(has[:, 0], flat[np.maximum(edge_he[:, 0], 0)], -1)
    flaps[:, 3] = np.where(has[:, 1], flat[np.maximum(edge_he[:, 1], 0)], -1)
    return (edges, he_edge, efaces, flaps, ecorner, ~two, origin, twin, vh, ptr, ring_he)


class Topology:
    """Connectivity of an oriented manifold triangle mesh, computed once from ``F``.

    Everything here depends on ``F`` only, so one ``Topology`` serves any number of
    vertex positions (smoothing, shells and shell space change ``V`` and never ``F``).
    All arrays are read-only, and ``F`` is a private copy of the array given (editing that
    array afterwards changes nothing here); the object cannot be modified after construction.

    Parameters
    ----------
    F : (m, 3) array_like of int
        Triangles, consistently oriented.
    n_vertices : int, optional
        Number of vertices (``len(V)``). Defaults to ``F.max() + 1``. Every vertex must
        be used by a face.

    Raises
    ------
    MeshError
        If ``F`` is not an ``(m, 3)`` integer array, has an index out of range or a face
        with a repeated index, an edge with more than two faces, two faces with opposite
        orientations across an edge, a non-manifold vertex, or an unreferenced vertex.
        The message names the offending elements.

    Attributes
    ----------
    F : (m, 3) int64 array
    n_vertices, n_edges, n_faces : int
    edges : (n_e, 2) int64 array
        Unique undirected edges ``(i, j)`` with ``i < j``, sorted.
    face_edges : (m, 3) int64 array
        ``face_edges[f, c]`` is the edge opposite corner ``c`` of face ``f``.
    edge_faces : (n_e, 2) int64 array
        Face traversing the edge ``i -> j`` and face traversing it ``j -> i``; ``-1`` if none.
    edge_flaps : (n_e, 4) int64 array
        ``(i, j, k, l)``; ``k`` (``l``) is opposite the edge in ``edge_faces[:, 0]``
        (``edge_faces[:, 1]``), ``-1`` where that face is missing.
    edge_flap_corners : (n_e, 2) int64 array
        The corner (0, 1, 2) of ``k`` in face ``edge_faces[e, 0]`` and of ``l`` in
        ``edge_faces[e, 1]``; ``-1`` where missing.
    is_boundary_edge : (n_e,) bool array
    halfedge_origin, halfedge_next, halfedge_twin, halfedge_face, halfedge_edge : (3m,) int64 arrays
        Halfedge ``h = 3 f + c`` runs from ``F[f, (c+1)%3]`` to ``F[f, (c+2)%3]``;
        ``halfedge_twin`` is ``-1`` on the boundary.
    vertex_halfedge : (n,) int64 array
        One outgoing halfedge per vertex; on a boundary vertex the outgoing boundary one,
        so that a counter-clockwise walk from it visits the whole fan.

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.octahedron()
    >>> topo = ddg.Topology(F)
    >>> topo.n_vertices, topo.n_edges, topo.n_faces, topo.euler_characteristic, topo.genus
    (6, 12, 8, 2, 0)
    >>> topo.one_ring(4)  # around +z: +x, +y, -x, -y, counter-clockwise seen from outside
    array([3, 0, 2, 1])
    """

    __slots__ = (
        "F", "n_vertices", "n_edges", "n_faces", "edges", "face_edges", "edge_faces",
        "edge_flaps", "edge_flap_corners", "is_boundary_edge", "halfedge_origin",
        "halfedge_twin", "halfedge_edge",
        "vertex_halfedge", "_ring_ptr", "_ring_he", "_frozen", "_cache",
    )

    def __init__(self, F, n_vertices: int | None = None):
        # a private copy: the cached connectivity must not go stale when the caller
        # edits their array afterwards
        F = np.array(as_faces(F, n_vertices), dtype=np.int64, order="C", copy=True)
        n = int(F.max()) + 1 if n_vertices is None else int(n_vertices)
        m = F.shape[0]
        (status, edges, he_edge, efaces, flaps, ecorner, boundary, origin, twin, vh, ptr,
         ring_he) = _kernels.topology_arrays(F, n, _kernels.topology_buffers(m, n))
        if status:
            _topology_numpy(F, n)  # raises, naming the offending elements
            raise MeshError("not an oriented manifold mesh")  # pragma: no cover - both agree
        n_e = edges.shape[0]
        ro = _readonly
        set_ = object.__setattr__
        set_(self, "_frozen", False)
        set_(self, "_cache", {})
        set_(self, "F", ro(F))
        set_(self, "n_vertices", n)
        set_(self, "n_edges", int(n_e))
        set_(self, "n_faces", int(m))
        set_(self, "edges", ro(edges))
        set_(self, "face_edges", ro(he_edge.reshape(m, 3)))
        set_(self, "edge_faces", ro(efaces))
        set_(self, "edge_flaps", ro(flaps))
        set_(self, "edge_flap_corners", ro(ecorner))
        set_(self, "is_boundary_edge", ro(boundary))
        set_(self, "halfedge_origin", ro(origin))
        set_(self, "halfedge_twin", ro(twin))
        set_(self, "halfedge_edge", ro(he_edge))
        set_(self, "vertex_halfedge", ro(vh))
        set_(self, "_ring_ptr", ro(ptr))
        set_(self, "_ring_he", ro(ring_he))
        set_(self, "_frozen", True)

    def __setattr__(self, name, value):
        raise AttributeError("Topology is immutable")

    def __delattr__(self, name):
        raise AttributeError("Topology is immutable")

    def __repr__(self) -> str:
        return (f"Topology(n_vertices={self.n_vertices}, n_edges={self.n_edges}, "
                f"n_faces={self.n_faces}, chi={self.euler_characteristic}, "
                f"boundary_loops={self.n_boundary_components}, genus={self.genus})")

    def _cached(self, key, fn):
        cache = self._cache
        if key not in cache:
            cache[key] = fn()
        return cache[key]

    # -- halfedges ---------------------------------------------------------------
    def _rotated(self, shift: int) -> np.ndarray:
        """``3 f + (c + shift) % 3`` for every halfedge ``3 f + c``."""
        h = np.arange(3 * self.n_faces)
        return _readonly(h - h % 3 + (h % 3 + shift) % 3)

    @property
    def halfedge_next(self) -> np.ndarray:
        """(3m,) next halfedge in the same face: ``3 f + (c + 1) % 3``."""
        return self._cached("next", lambda: self._rotated(1))

    @property
    def halfedge_face(self) -> np.ndarray:
        """(3m,) face of every halfedge: ``h // 3``."""
        return self._cached("face", lambda: _readonly(np.arange(3 * self.n_faces) // 3))

    @property
    def halfedge_prev(self) -> np.ndarray:
        """(3m,) previous halfedge in the same face: ``3 f + (c + 2) % 3``."""
        return self._cached("prev", lambda: self._rotated(2))

    @property
    def halfedge_tip(self) -> np.ndarray:
        """(3m,) vertex each halfedge points to."""
        return self._cached("tip", lambda: _readonly(self.halfedge_origin[self.halfedge_next]))

    # -- vertices ----------------------------------------------------------------
    @property
    def vertex_ring_ptr(self) -> np.ndarray:
        """(n+1,) CSR pointer into :attr:`vertex_rings`."""
        return self._cached("ring", self._make_rings)[0]

    @property
    def vertex_rings(self) -> np.ndarray:
        """Neighbours of every vertex in counter-clockwise order, concatenated (CSR).

        For a boundary vertex the ring starts at the boundary neighbour reached by its
        outgoing boundary halfedge and ends at the other boundary neighbour.
        """
        return self._cached("ring", self._make_rings)[1]

    def _make_rings(self):
        n = self.n_vertices
        ptr, he = self._ring_ptr, self._ring_he
        tips = self.halfedge_tip[he]
        # a boundary vertex has one neighbour more than faces: the origin of prev(last)
        fan_len = np.diff(ptr)
        last = he[ptr[1:] - 1]
        last_prev = self.halfedge_prev[last]
        is_b = self.halfedge_twin[last_prev] < 0
        is_b &= self.halfedge_twin[self.vertex_halfedge] < 0
        counts = fan_len + is_b
        rptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(counts, out=rptr[1:])
        ring = np.empty(rptr[-1], dtype=np.int64)
        slot = np.arange(he.size) + np.repeat(rptr[:-1] - ptr[:-1], fan_len)
        ring[slot] = tips
        bv = np.flatnonzero(is_b)
        ring[rptr[bv + 1] - 1] = self.halfedge_origin[last_prev[bv]]
        return _readonly(rptr), _readonly(ring)

    def one_ring(self, v: int) -> np.ndarray:
        """Neighbours of vertex ``v`` in counter-clockwise order.

        Walks halfedges as in the lecture: outgoing halfedge, then ``twin(prev(h))`` to the
        next outgoing halfedge (the same ring :attr:`vertex_rings` stores).
        """
        v = self._check_vertex(v)
        p = self.vertex_ring_ptr
        return self.vertex_rings[p[v]:p[v + 1]].copy()

    def outgoing_halfedges(self, v: int) -> np.ndarray:
        """Outgoing halfedges of vertex ``v`` in counter-clockwise order."""
        v = self._check_vertex(v)
        return self._ring_he[self._ring_ptr[v]:self._ring_ptr[v + 1]].copy()

    def vertex_faces(self, v: int) -> np.ndarray:
        """Faces around vertex ``v`` in counter-clockwise order."""
        return self.outgoing_halfedges(v) // 3

    @property
    def vertex_face_ptr(self) -> np.ndarray:
        """(n+1,) CSR pointer into :attr:`vertex_face_indices`."""
        return self._ring_ptr

    @property
    def vertex_face_indices(self) -> np.ndarray:
        """Faces around every vertex in counter-clockwise order, concatenated (CSR)."""
        return self._cached("vf", lambda: _readonly(self._ring_he // 3))

    @property
    def vertex_face_adjacency(self) -> sp.csr_matrix:
        """(n, m) sparse 0/1 matrix, entry (v, f) = 1 when face f uses vertex v."""
        def make():
            m = self.n_faces
            rows = self.F.reshape(-1)
            cols = np.repeat(np.arange(m), 3)
            return sp.csr_matrix((np.ones(3 * m), (rows, cols)), shape=(self.n_vertices, m))
        return self._cached("vfadj", make)

    @property
    def vertex_adjacency(self) -> sp.csr_matrix:
        """(n, n) symmetric sparse 0/1 matrix of the edge graph."""
        def make():
            e = self.edges
            n = self.n_vertices
            rows = np.concatenate([e[:, 0], e[:, 1]])
            cols = np.concatenate([e[:, 1], e[:, 0]])
            return sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
        return self._cached("vadj", make)

    @property
    def valence(self) -> np.ndarray:
        """(n,) number of edges at each vertex."""
        return self._cached("valence", lambda: _readonly(np.diff(self.vertex_ring_ptr)))

    @property
    def is_boundary_vertex(self) -> np.ndarray:
        """(n,) True for vertices on a boundary loop."""
        return self._cached(
            "bv", lambda: _readonly(self.halfedge_twin[self.vertex_halfedge] < 0))

    def _check_vertex(self, v) -> int:
        if not (isinstance(v, (int, np.integer)) and 0 <= v < self.n_vertices):
            raise ValueError(f"vertex index must be an integer in [0, {self.n_vertices}), got {v!r}")
        return int(v)

    # -- boundary and global topology -------------------------------------------------
    @property
    def boundary_halfedges(self) -> np.ndarray:
        """Halfedges with no twin (their face lies on the left of the boundary)."""
        return self._cached("bh", lambda: _readonly(np.flatnonzero(self.halfedge_twin < 0)))

    @property
    def boundary_loops(self) -> list[np.ndarray]:
        """Boundary loops as arrays of vertex indices, each in the order of its halfedges.

        Every loop is traversed with the surface on its left (the orientation induced by
        the faces). Loops are sorted by their smallest vertex index and start there.
        """
        def make():
            bh = self.boundary_halfedges
            if bh.size == 0:
                return []
            origin = self.halfedge_origin[bh]
            tip = self.halfedge_tip[bh]
            # at a manifold boundary vertex exactly one boundary halfedge starts
            succ_of_vertex = np.full(self.n_vertices, -1, dtype=np.int64)
            succ_of_vertex[origin] = np.arange(bh.size)
            nxt = succ_of_vertex[tip]
            # label cycles of the permutation nxt
            graph = sp.coo_matrix((np.ones(bh.size), (np.arange(bh.size), nxt)),
                                  shape=(bh.size, bh.size))
            ncomp, label = connected_components(graph, directed=True, connection="weak")
            loops = []
            for c in range(ncomp):
                members = np.flatnonzero(label == c)
                start = members[np.argmin(origin[members])]
                seq = [start]
                cur = nxt[start]
                while cur != start:
                    seq.append(cur)
                    cur = nxt[cur]
                loop = origin[np.array(seq)]
                loop.setflags(write=False)
                loops.append(loop)
            loops.sort(key=lambda lp: int(lp[0]))
            return loops
        return self._cached("loops", make)

    @property
    def n_boundary_components(self) -> int:
        """Number of boundary loops, ``b``."""
        return len(self.boundary_loops)

    @property
    def euler_characteristic(self) -> int:
        """``chi = V - E + F``."""
        return self.n_vertices - self.n_edges + self.n_faces

    @property
    def components(self) -> np.ndarray:
        """(n,) connected-component label of every vertex."""
        def make():
            _, lab = connected_components(self.vertex_adjacency, directed=False)
            return _readonly(lab)
        return self._cached("comp", make)

    @property
    def n_components(self) -> int:
        """Number of connected components, ``c``."""
        return int(self.components.max()) + 1

    @property
    def genus(self) -> int:
        """Total genus, from ``chi = 2 c - 2 g - b`` (orientable surfaces).

        For a connected mesh this is the number of handles of the lecture's Euler formula
        ``V - E + F = 2 - 2g - b``; for several components it is the sum of their genera.
        """
        g2 = 2 * self.n_components - self.euler_characteristic - self.n_boundary_components
        return g2 // 2

    @property
    def interior_edges(self) -> np.ndarray:
        """Indices of the edges with two faces."""
        return self._cached("ie", lambda: _readonly(np.flatnonzero(~self.is_boundary_edge)))


def as_mesh(V, F, need_topology: bool = False):
    """The shared input check of every ``(V, F)`` function: return ``(V, F, topo)``.

    ``F`` may be a face array or a :class:`Topology`. With a face array only the cheap
    checks run (:func:`as_vertices`, :func:`as_faces`: shapes, dtypes, finite
    coordinates, indices in range); a Topology passed its connectivity checks when it
    was built, so only ``V`` is checked against it.

    ``V`` comes back C-contiguous float64 and ``F`` C-contiguous int64 (see
    :func:`~ddg.mesh.as_vertices`, :func:`~ddg.mesh.as_faces`), as the compiled kernels of
    :mod:`ddg._kernels` take them. ``topo`` is the given Topology, a new one when
    ``need_topology``, or ``None``.
    """
    if isinstance(F, Topology):
        topo = F
        return as_vertices(V, topo.n_vertices), topo.F, topo
    V = as_vertices(V)
    F = as_faces(F, V.shape[0])
    topo = Topology(F, V.shape[0]) if need_topology else None
    return V, F, topo


def as_scaled_mesh(V, F, need_topology: bool = False, connectivity: bool = False):
    """:func:`as_mesh` with ``V`` rescaled by an exact power of two: ``(V / 2**e, F, topo, e)``.

    With ``connectivity`` a plain face array must pass :func:`check_connectivity`
    (the checks of :class:`~ddg.Topology`, without building one); a Topology passed them
    when it was built.

    ``e`` is 0 for all but extreme coordinates (beyond about 1e+-38, see
    :func:`_vertices_and_exponent`), where the products of coordinate
    differences the formulas form would overflow or underflow. A quantity computed from
    the returned positions is turned back with :func:`_unscale`.
    """
    if isinstance(F, Topology):
        V, e = _scaled_vertices(V, F.n_vertices)
        return V, F.F, F, e
    V, e = _scaled_vertices(V)
    if need_topology:
        topo = Topology(F, V.shape[0])
        return V, topo.F, topo, e
    F = check_connectivity(F, V.shape[0]) if connectivity else as_faces(F, V.shape[0])
    return V, F, None, e


def flip_edges(F, edges, n_vertices: int | None = None, strict: bool = True) -> np.ndarray:
    r"""Flip interior edges: the two triangles :math:`(i, j, k)` and :math:`(j, i, l)` on the edge
    :math:`ij` become :math:`(i, l, k)` and :math:`(l, j, k)` (orientation kept).

    Parameters
    ----------
    F : (m, 3) int array_like
    edges : (e, 2) int array_like
        Vertex pairs of interior edges; no two of them may lie on a common triangle (an
        independent set), so they can be flipped at once.
    n_vertices : int, optional
    strict : bool
        True (default): raise on an edge that cannot be flipped. False: skip it.

    Returns
    -------
    F_new : (m, 3) int array, the same points triangulated differently.

    Raises
    ------
    ValueError
        If an edge is not an interior edge, two edges share a triangle, or the flipped edge
        ``kl`` already exists.

    Examples
    --------
    >>> import numpy as np
    >>> F = np.array([[0, 1, 2], [1, 0, 3]])
    >>> flip_edges(F, [[0, 1]]).tolist()
    [[0, 3, 2], [3, 1, 2]]
    """
    F = np.array(F, dtype=np.int64)
    topo = Topology(F.copy(), n_vertices)
    E = np.sort(np.atleast_2d(np.asarray(edges, dtype=np.int64)), axis=1)
    index = {tuple(e): k for k, e in enumerate(np.sort(topo.edges, axis=1))}
    existing = set(index)
    used = np.zeros(len(F), dtype=bool)
    for a, b in E:
        k = index.get((a, b))
        if k is None:
            raise ValueError(f"({a}, {b}) is not an edge of the mesh")
        f0, f1 = topo.edge_faces[k]
        if f0 < 0 or f1 < 0:
            if not strict:
                continue
            raise ValueError(f"edge ({a}, {b}) is a boundary edge and cannot be flipped")
        if used[f0] or used[f1]:
            if not strict:
                continue
            raise ValueError(f"edge ({a}, {b}) shares a triangle with another edge to flip")
        # orient: f0 = (i, j, k) cyclically, i -> j the edge's direction in f0
        t = list(F[f0])
        s = t.index(a)
        i, j, kk = (a, b, t[(s + 2) % 3]) if t[(s + 1) % 3] == b else (b, a, t[(s + 1) % 3])
        l = int(np.setdiff1d(F[f1], [i, j])[0])
        if tuple(sorted((kk, l))) in existing:
            if not strict:
                continue
            raise ValueError(f"flipping ({a}, {b}) would duplicate the edge ({kk}, {l})")
        existing.add(tuple(sorted((kk, l))))
        used[[f0, f1]] = True
        F[f0], F[f1] = [i, l, kk], [l, j, kk]
    return F
