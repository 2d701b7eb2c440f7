"""Compiled loops behind the per-face geometry and the cotan assembly (private).

NumPy evaluates a formula such as :math:`\\tfrac12\\lVert (x_j - x_i)\\times(x_k - x_i)\\rVert`
one array pass at a time (nine gathers, about twenty temporaries) and scatters with a
single-threaded ``bincount``; libigl runs one fused loop. These kernels are that fused
loop, compiled by Numba: one pass over the faces per quantity, no temporaries. They take
validated, C-contiguous ``float64`` positions and ``int64`` faces (the public functions in
:mod:`ddg.geometry` and :mod:`ddg.laplacians` check and convert their input first; the
per-face kernels ``scaled_face_areas`` and ``face_kernel`` check the index range of the
faces themselves, as they read them) and release the GIL, so
:func:`ddg.geometry._face_quantities` runs them on several threads. The loops that read
the corners' rows fetch those of faces a few steps ahead (``_prefetch``).

The formulas are those of the public functions that call them, which document them and
their equation labels. Compiled code is cached next to this file (or in Numba's user
cache when that is read-only), so a new process loads it instead of compiling again.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from llvmlite import ir
from numba.core import cgutils, types
from numba.extending import intrinsic

__all__: list[str] = []


def _jit(fn):
    """Compile ``fn`` lazily, releasing the GIL, with its machine code cached on disk.

    Where Numba finds no writable cache location (neither beside this file nor in the
    user's cache directory) the kernels are compiled in every process instead.
    """
    try:
        return numba.njit(cache=True, nogil=True)(fn)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(nogil=True)(fn)


@intrinsic
def _prefetch(typingctx, arr, i):
    """Ask the processor to fetch the cache line of ``arr[i]`` (row ``i`` of a 2-D array).

    A hint (LLVM's ``prefetch``, for reading and writing, kept in all cache levels), with no
    effect on any value and no bounds check needed: it never faults. The loops that read
    or update rows of ``V`` or of a per-vertex output at the corners of the faces wait on
    one cache miss after another (the vertices of consecutive faces are scattered over
    memory); fetching the rows of the face ``_AHEAD`` faces on while this one is computed
    keeps several misses in flight (measured: about twice as fast on meshes of 10^5 faces
    and more).
    """
    def codegen(context, builder, sig, args):
        aty = sig.args[0]
        ary = context.make_array(aty)(context, builder, args[0])
        zero = context.get_constant(types.intp, 0)
        idx = context.cast(builder, args[1], sig.args[1], types.intp)
        ptr = cgutils.get_item_pointer2(
            context, builder, data=ary.data, shape=cgutils.unpack_tuple(builder, ary.shape),
            strides=cgutils.unpack_tuple(builder, ary.strides), layout=aty.layout,
            inds=[idx] + [zero] * (aty.ndim - 1), wraparound=False, boundscheck=False)
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0i8")
        # rw = 1 (write), locality = 3 (keep), cache type = 1 (data)
        builder.call(fn, [builder.bitcast(ptr, i8p), ir.Constant(i32, 1), ir.Constant(i32, 3),
                          ir.Constant(i32, 1)])
        return context.get_dummy_value()

    if not isinstance(arr, types.Array) or not isinstance(i, types.Integer):
        return None
    return types.void(arr, i), codegen


_AHEAD = 8  # faces: how far ahead _prefetch fetches the rows of the corners


@_jit
def index_bounds(idx):
    """``(idx.min(), idx.max())`` of a non-empty 1-D integer array in one pass."""
    lo = hi = idx[0]
    for t in range(1, idx.shape[0]):
        lo = min(lo, idx[t])  # branch-free: the compiler vectorizes both reductions
        hi = max(hi, idx[t])
    return lo, hi


@_jit
def finite_max_abs(x):
    """``(max |x_t|, all finite)`` of a C-contiguous 1-D float64 array in one pass.

    On the bit patterns: with the sign bit cleared, the patterns of non-negative
    doubles are ordered as the numbers are, and those of NaN and +-inf are the largest
    (all exponent bits set), so an integer maximum finds both answers at once. Integer
    maxima can be reordered freely, so the loop is vectorized (a float maximum and a NaN
    test per entry cannot be: about seven times slower).
    """
    u = x.view(np.uint64)
    magnitude = np.uint64(0x7FFFFFFFFFFFFFFF)
    hi = np.uint64(0)
    for t in range(u.shape[0]):
        hi = max(hi, u[t] & magnitude)
    finite = hi < np.uint64(0x7FF0000000000000)  # exponent bits not all set
    m = np.empty(1, dtype=np.uint64)
    m[0] = hi
    return m.view(np.float64)[0], finite


@_jit
def _edges_and_cross(V, F, f):
    """Edges ``a = x_j - x_i``, ``b = x_k - x_i`` of face ``f = (i, j, k)`` and ``a x b``."""
    i, j, k = F[f, 0], F[f, 1], F[f, 2]
    xi, yi, zi = V[i, 0], V[i, 1], V[i, 2]
    ax, ay, az = V[j, 0] - xi, V[j, 1] - yi, V[j, 2] - zi
    bx, by, bz = V[k, 0] - xi, V[k, 1] - yi, V[k, 2] - zi
    return ax, ay, az, bx, by, bz, ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@_jit
def _out_of_range(F, f, n):
    """Whether face ``f`` has a vertex index outside ``0 .. n-1``."""
    i, j, k = F[f, 0], F[f, 1], F[f, 2]
    return (i | j | k) < 0 or i >= n or j >= n or k >= n


@_jit
def scaled_face_areas(V, F, lo, hi, scale, out):
    """Faces ``lo:hi``: ``out[f] = scale * 2 A_f`` (for :func:`ddg.face_areas`; the
    areas-only case of ``face_kernel``).

    Returns the number of faces with a vertex index outside ``0 .. len(V) - 1``, which are
    skipped (``out[f]`` not written): the index check made while the faces are read, so
    that :func:`ddg.face_areas` needs no pass of its own over ``F`` (checking costs
    nothing measurable here); the caller raises on any.
    """
    n = V.shape[0]
    bad = 0
    for f in range(lo, hi):
        g = f + _AHEAD  # see _prefetch
        if g < hi:
            _prefetch(V, F[g, 0])
            _prefetch(V, F[g, 1])
            _prefetch(V, F[g, 2])
        if _out_of_range(F, f, n):
            bad += 1
            continue
        ax, ay, az, bx, by, bz, nx, ny, nz = _edges_and_cross(V, F, f)
        out[f] = scale * math.sqrt(nx * nx + ny * ny + nz * nz)
    return bad


@_jit
def face_kernel(V, F, lo, hi, unit, dbl, cross, dots, sqlen):
    """Faces ``lo:hi``: ``dbl = 2 A_f`` and, when their arrays are not empty, the rest.

    ``cross[f]`` = :math:`(x_j - x_i)\\times(x_k - x_i)`, divided by ``dbl[f]`` when
    ``unit`` (the face normal; left unscaled on faces with ``dbl[f] == 0``, which the caller
    rejects); ``dots[f, c]`` = dot product of
    the two edges leaving corner ``c``; ``sqlen[f, c]`` = squared length of the edge
    opposite corner ``c`` (see :func:`ddg.geometry._face_quantities`).

    Returns the number of faces with a vertex index outside ``0 .. len(V) - 1``, which are
    skipped (nothing written), as in :func:`scaled_face_areas`; the caller raises on any.
    """
    want_cross = cross.shape[0] > 0
    want_dots = dots.shape[0] > 0
    want_sqlen = sqlen.shape[0] > 0
    n = V.shape[0]
    bad = 0
    for f in range(lo, hi):
        g = f + _AHEAD  # see _prefetch
        if g < hi:
            _prefetch(V, F[g, 0])
            _prefetch(V, F[g, 1])
            _prefetch(V, F[g, 2])
        if _out_of_range(F, f, n):
            bad += 1
            continue
        ax, ay, az, bx, by, bz, nx, ny, nz = _edges_and_cross(V, F, f)
        d = math.sqrt(nx * nx + ny * ny + nz * nz)
        dbl[f] = d
        if want_cross:
            if unit and d > 0.0:
                nx /= d
                ny /= d
                nz /= d
            cross[f, 0], cross[f, 1], cross[f, 2] = nx, ny, nz
        if want_dots or want_sqlen:
            ex, ey, ez = bx - ax, by - ay, bz - az  # x_k - x_j
            if want_dots:
                dots[f, 0] = ax * bx + ay * by + az * bz           # (x_j - x_i).(x_k - x_i)
                dots[f, 1] = -(ax * ex + ay * ey + az * ez)        # (x_k - x_j).(x_i - x_j)
                dots[f, 2] = bx * ex + by * ey + bz * ez           # (x_i - x_k).(x_j - x_k)
            if want_sqlen:
                sqlen[f, 0] = ex * ex + ey * ey + ez * ez
                sqlen[f, 1] = bx * bx + by * by + bz * bz
                sqlen[f, 2] = ax * ax + ay * ay + az * az
    return bad


@_jit
def vertex_normal_sums(V, F, mode, out):
    """``out[v] = sum over faces T at v of alpha_T n_T`` for :func:`ddg.vertex_normals`.

    ``mode`` 0: :math:`\\alpha_T = 1`, ``n_T`` the unit normal; 1: :math:`\\alpha_T = 2|T|`
    (the cross product itself; the factor 2 cancels on normalizing); 2: the angle of ``T``
    at ``v``, ``n_T`` the unit normal. ``out`` (n, 3) must be zero on entry. Returns the
    number of faces with zero (or non-finite) area, which are skipped; the caller raises
    on any.
    """
    bad = 0
    hi = F.shape[0]
    for f in range(hi):
        # written out face by face and corner by corner: through a helper returning the
        # terms and a loop over (corner, weight) pairs this compiles to code about half
        # as fast
        g = f + _AHEAD  # see _prefetch: the rows of V read and of out updated
        if g < hi:
            a, b, c = F[g, 0], F[g, 1], F[g, 2]
            _prefetch(V, a)
            _prefetch(V, b)
            _prefetch(V, c)
            _prefetch(out, a)
            _prefetch(out, b)
            _prefetch(out, c)
        i, j, k = F[f, 0], F[f, 1], F[f, 2]
        xi, yi, zi = V[i, 0], V[i, 1], V[i, 2]
        ax, ay, az = V[j, 0] - xi, V[j, 1] - yi, V[j, 2] - zi
        bx, by, bz = V[k, 0] - xi, V[k, 1] - yi, V[k, 2] - zi
        nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        d = math.sqrt(nx * nx + ny * ny + nz * nz)
        if not d > 0.0:
            bad += 1
            continue
        if mode != 1:
            nx /= d
            ny /= d
            nz /= d
        if mode == 2:
            ex, ey, ez = bx - ax, by - ay, bz - az
            w0 = math.atan2(d, ax * bx + ay * by + az * bz)
            w1 = math.atan2(d, -(ax * ex + ay * ey + az * ez))
            w2 = math.atan2(d, bx * ex + by * ey + bz * ez)
            out[i, 0] += w0 * nx
            out[i, 1] += w0 * ny
            out[i, 2] += w0 * nz
            out[j, 0] += w1 * nx
            out[j, 1] += w1 * ny
            out[j, 2] += w1 * nz
            out[k, 0] += w2 * nx
            out[k, 1] += w2 * ny
            out[k, 2] += w2 * nz
        else:  # weight 1: adding w * n would add the same numbers
            out[i, 0] += nx
            out[i, 1] += ny
            out[i, 2] += nz
            out[j, 0] += nx
            out[j, 1] += ny
            out[j, 2] += nz
            out[k, 0] += nx
            out[k, 1] += ny
            out[k, 2] += nz
    return bad


@_jit
def vertex_area_sums(V, F, mixed, out):
    """``out[v] += `` the Voronoi (``mixed``: Meyer's mixed) area of every corner at ``v``,
    for :func:`ddg.vertex_areas`, in one pass over the faces.

    Per face, with ``dots`` and ``sqlen`` of :func:`face_kernel`: ``lc[c] = sqlen[c] *
    dots[c] / (8 dbl)`` (an eighth of the squared length times the cotangent), corner ``c``
    gets ``lc[c + 1] + lc[c + 2]``; with ``mixed``, in a face with an obtuse corner
    (``dots < 0``) it gets ``dbl / 4`` at that corner and ``dbl / 8`` at the others. The
    terms are added in face order, corner by corner (the order of ``np.bincount``).
    Returns the number of faces with zero (or non-finite) area, which are skipped; the
    caller raises on any.
    """
    hi = F.shape[0]
    bad = 0
    for f in range(hi):
        g = f + _AHEAD  # see _prefetch
        if g < hi:
            _prefetch(V, F[g, 0])
            _prefetch(V, F[g, 1])
            _prefetch(V, F[g, 2])
            _prefetch(out, F[g, 0])
            _prefetch(out, F[g, 1])
            _prefetch(out, F[g, 2])
        i, j, k = F[f, 0], F[f, 1], F[f, 2]
        xi, yi, zi = V[i, 0], V[i, 1], V[i, 2]
        ax, ay, az = V[j, 0] - xi, V[j, 1] - yi, V[j, 2] - zi
        bx, by, bz = V[k, 0] - xi, V[k, 1] - yi, V[k, 2] - zi
        nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        d = math.sqrt(nx * nx + ny * ny + nz * nz)
        if not d > 0.0:
            bad += 1
            continue
        ex, ey, ez = bx - ax, by - ay, bz - az
        d0 = ax * bx + ay * by + az * bz
        d1 = -(ax * ex + ay * ey + az * ez)
        d2 = bx * ex + by * ey + bz * ez
        if mixed and (d0 < 0.0 or d1 < 0.0 or d2 < 0.0):
            qa = 0.125 * d
            w0 = 2.0 * qa if d0 < 0.0 else qa
            w1 = 2.0 * qa if d1 < 0.0 else qa
            w2 = 2.0 * qa if d2 < 0.0 else qa
        else:
            d8 = 8.0 * d
            l0 = (ex * ex + ey * ey + ez * ez) * d0 / d8
            l1 = (bx * bx + by * by + bz * bz) * d1 / d8
            l2 = (ax * ax + ay * ay + az * az) * d2 / d8
            w0 = l1 + l2
            w1 = l2 + l0
            w2 = l0 + l1
        out[i] += w0
        out[j] += w1
        out[k] += w2
    return bad


@_jit
def vertex_normal_terms(V, F, lo, hi, mode, N, W):
    """Faces ``lo:hi`` of :func:`vertex_normal_sums` as separate terms (for threads).

    ``N[f]`` = the unit normal of ``f`` (``mode`` 1: the cross product) and ``W[f, c]`` =
    :math:`\alpha_T` at corner ``c``, computed exactly as ``vertex_normal_sums`` does;
    ``W[f] = 0`` on faces with zero (or non-finite) area, whose number is returned.
    """
    bad = 0
    for f in range(lo, hi):
        g = f + _AHEAD  # see _prefetch
        if g < hi:
            _prefetch(V, F[g, 0])
            _prefetch(V, F[g, 1])
            _prefetch(V, F[g, 2])
        i, j, k = F[f, 0], F[f, 1], F[f, 2]  # written out, as in vertex_normal_sums
        xi, yi, zi = V[i, 0], V[i, 1], V[i, 2]
        ax, ay, az = V[j, 0] - xi, V[j, 1] - yi, V[j, 2] - zi
        bx, by, bz = V[k, 0] - xi, V[k, 1] - yi, V[k, 2] - zi
        nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
        d = math.sqrt(nx * nx + ny * ny + nz * nz)
        if not d > 0.0:
            bad += 1
            N[f, 0] = N[f, 1] = N[f, 2] = 0.0
            W[f, 0] = W[f, 1] = W[f, 2] = 0.0
            continue
        if mode != 1:
            nx /= d
            ny /= d
            nz /= d
        N[f, 0], N[f, 1], N[f, 2] = nx, ny, nz
        if mode == 2:
            ex, ey, ez = bx - ax, by - ay, bz - az
            W[f, 0] = math.atan2(d, ax * bx + ay * by + az * bz)
            W[f, 1] = math.atan2(d, -(ax * ex + ay * ey + az * ez))
            W[f, 2] = math.atan2(d, bx * ex + by * ey + bz * ez)
        else:
            W[f, 0] = W[f, 1] = W[f, 2] = 1.0
    return bad


@_jit
def vertex_normal_gather(F, N, W, vlo, vhi, out):
    """``out[v] += W[f, c] N[f]`` for the corners of vertices ``vlo <= v < vhi``, in face
    order (the order of :func:`vertex_normal_sums`, so the sums are bit-identical)."""
    for f in range(F.shape[0]):
        for c in range(3):
            v = F[f, c]
            if vlo <= v and v < vhi:
                w = W[f, c]
                out[v, 0] += w * N[f, 0]
                out[v, 1] += w * N[f, 1]
                out[v, 2] += w * N[f, 2]


@_jit
def normalize_rows(X):
    """Divide every row of ``X`` (n, 3) by its length in place; return the zero rows' count."""
    bad = 0
    for v in range(X.shape[0]):
        s = math.sqrt(X[v, 0] * X[v, 0] + X[v, 1] * X[v, 1] + X[v, 2] * X[v, 2])
        if not s > 0.0:
            bad += 1
            continue
        X[v, 0] /= s
        X[v, 1] /= s
        X[v, 2] /= s
    return bad


@_jit
def cotan_csr(F, cot, n):
    """CSR arrays of the cotan stiffness matrix from faces and corner cotangents.

    ``cot`` (m, 3) holds :math:`\\cot\\theta` at every corner; corner ``c`` of face ``f``
    adds :math:`\\tfrac12\\cot\\theta` to the entries ``(i, j)`` and ``(j, i)`` of the edge
    opposite it, eq. (lb-cotan); the diagonal is minus the sum of the row's other
    entries, so ``L_w @ 1 = 0`` up to one rounding per row. Every row holds its diagonal;
    column indices are sorted and unique. Returns ``(indptr,
    indices, data)`` as int32, int32, float64 (for :func:`ddg.cotan_laplacian`).
    """
    m = F.shape[0]
    # 1. raw row lengths: two off-diagonal entries per incident face, plus the diagonal
    start = np.zeros(n + 1, dtype=np.int64)
    for f in range(m):
        for c in range(3):
            start[F[f, c] + 1] += 2
    for v in range(n):
        start[v + 1] += start[v] + 1
    # 2. bucket the entries by row; the diagonal's slot goes first in its row
    cols = np.empty(start[n], dtype=np.int32)
    vals = np.empty(start[n])
    fill = start[:n].copy()
    for v in range(n):
        cols[fill[v]] = v
        vals[fill[v]] = 0.0
        fill[v] += 1
    for f in range(m):
        for c in range(3):
            i = F[f, (c + 1) % 3]
            j = F[f, (c + 2) % 3]
            w = 0.5 * cot[f, c]
            cols[fill[i]] = j
            vals[fill[i]] = w
            fill[i] += 1
            cols[fill[j]] = i
            vals[fill[j]] = w
            fill[j] += 1
    # 3. per row: insertion sort by column, sum repeated columns, compact to the front,
    #    then the diagonal = -(sum of the row's off-diagonal entries)
    count = np.empty(n, dtype=np.int64)
    for v in range(n):
        s, e = start[v], start[v + 1]
        for p in range(s + 1, e):
            cp, wp = cols[p], vals[p]
            q = p - 1
            while q >= s and cols[q] > cp:
                cols[q + 1] = cols[q]
                vals[q + 1] = vals[q]
                q -= 1
            cols[q + 1] = cp
            vals[q + 1] = wp
        u = s
        for p in range(s + 1, e):
            if cols[p] == cols[u]:
                vals[u] += vals[p]
            else:
                u += 1
                cols[u] = cols[p]
                vals[u] = vals[p]
        upper = 0.0  # columns > v, then columns < v: the order of the Topology path's
        lower = 0.0  # two bincounts, so both paths give bit-identical diagonals
        at = s
        for p in range(s, u + 1):
            if cols[p] > v:
                upper += vals[p]
            elif cols[p] < v:
                lower += vals[p]
            else:
                at = p
        vals[at] = -(upper + lower)
        count[v] = u - s + 1
    indptr = np.empty(n + 1, dtype=np.int32)
    indptr[0] = 0
    for v in range(n):
        indptr[v + 1] = indptr[v] + count[v]
    nnz = indptr[n]
    indices = np.empty(nnz, dtype=np.int32)
    data = np.empty(nnz)
    for v in range(n):
        s, o = start[v], indptr[v]
        for t in range(count[v]):
            indices[o + t] = cols[s + t]
            data[o + t] = vals[s + t]
    return indptr, indices, data


@_jit
def equal_faces(a, b):
    """Whether the 1-D integer arrays ``a`` and ``b`` (equal lengths, any integer types)
    hold the same numbers; stops at the end of the block of 4096 entries holding the first
    difference (a branch-free loop within each block, which the compiler vectorizes)."""
    size = a.shape[0]
    for lo in range(0, size, 4096):
        differ = False
        for t in range(lo, min(lo + 4096, size)):
            differ |= a[t] != b[t]
        if differ:
            return False
    return True


@_jit
def _find(keys, lo, hi, x):
    """Position of ``x`` in ``keys[lo:hi]`` (a linear scan), or -1."""
    for p in range(lo, hi):
        if keys[p] == x:
            return p
    return -1


@_jit
def connectivity_defect(F, n, corner):
    """0 if ``F`` (indices in range) is an oriented manifold mesh using all ``n`` vertices.

    Otherwise the first defect found: 1 a face with a repeated index, 2 an edge traversed
    twice in the same direction (more than two faces, or two with opposite orientations),
    3 a vertex whose faces form more than one fan, 4 an unreferenced vertex: the
    conditions :class:`ddg.Topology` checks, in one pass over the corners grouped by
    vertex. At vertex ``v`` every face contributes its outgoing halfedge ``v -> t`` and its
    incoming one ``o -> v``; the next face of the fan is the one whose ``o`` is this ``t``.
    ``corner`` is a scratch array of ``3 m`` integers (int32 when ``3 m < 2**31``): the
    corners ``3 f + c``, grouped by vertex; the ``t`` and ``o`` of one vertex at a time
    are copied to two small buffers.
    """
    m = F.shape[0]
    # ptr[v + 1] counts, then (prefix sums) starts; filling moves it to the end of v,
    # which is where v + 1 starts: one array instead of a pointer and a fill cursor
    ptr = np.zeros(n + 2, dtype=np.int64)
    for f in range(m):
        a, b, c = F[f, 0], F[f, 1], F[f, 2]
        if a == b or b == c or c == a:
            return 1
        ptr[a + 2] += 1
        ptr[b + 2] += 1
        ptr[c + 2] += 1
    most = 0
    for v in range(n):
        if ptr[v + 2] == 0:
            return 4
        most = max(most, ptr[v + 2])
        ptr[v + 2] += ptr[v + 1]
    for f in range(m):
        for c in range(3):
            v = F[f, c]
            p = ptr[v + 1]
            ptr[v + 1] = p + 1
            corner[p] = 3 * f + c
    tip = np.empty(most, dtype=np.int64)
    org = np.empty(most, dtype=np.int64)
    for v in range(n):
        s, e = ptr[v], ptr[v + 1]
        d = e - s
        for p in range(d):
            h = corner[s + p]
            f = h // 3
            c = h - 3 * f
            tip[p] = F[f, c + 1 if c < 2 else 0]
            org[p] = F[f, c - 1 if c > 0 else 2]
        if d > 24:  # high valence: sort instead of scanning
            ts = np.sort(tip[:d])
            os_ = np.argsort(org[:d])
            ok = org[:d][os_]
            for p in range(1, d):
                if ts[p] == ts[p - 1] or ok[p] == ok[p - 1]:
                    return 2
            starts = 0
            start = 0
            for p in range(d):
                q = np.searchsorted(ts, org[p])
                if q == d or ts[q] != org[p]:
                    starts += 1
                    start = p
            if starts > 1:
                return 3
            count = 1
            cur = start
            while count <= d:
                q = np.searchsorted(ok, tip[cur])
                if q == d or ok[q] != tip[cur]:
                    break
                cur = os_[q]
                if cur == start:
                    break
                count += 1
            if count != d:
                return 3
            continue
        for p in range(1, d):
            tp, op = tip[p], org[p]
            for q in range(p):
                if tip[q] == tp or org[q] == op:
                    return 2
        starts = 0
        start = 0
        for p in range(d):
            if _find(tip, 0, d, org[p]) < 0:
                starts += 1
                start = p
        if starts > 1:
            return 3
        count = 1
        cur = start
        while count <= d:
            nxt = _find(org, 0, d, tip[cur])
            if nxt < 0 or nxt == start:
                break
            cur = nxt
            count += 1
        if count != d:
            return 3
    return 0


@_jit
def topology_arrays(F, n, buffers):
    """The connectivity of :class:`ddg.Topology`, in one sweep over the vertices.

    Halfedge ``h = 3 f + c`` runs from ``F[f, (c + 1) % 3]`` to ``F[f, (c + 2) % 3]``. The
    corners are grouped by vertex (a counting sort, in face order). At vertex ``v`` the
    corner of face ``f`` carries the outgoing halfedge ``v -> t`` and the incoming one
    ``o -> v``; grouped by the other vertex ``w`` (``t`` or ``o``), they give every edge
    ``(v, w)`` with both its halfedges (``w > v``: the edges are numbered in the order of
    ``(i, j)``, ``i < j``), the twins, and the fan: the ccw successor ``twin(prev(h))`` of
    ``v -> t`` is the outgoing halfedge ``v -> o`` of the same vertex. Everything is read
    from the corners of one vertex at a time, so no pass chases pointers through the mesh.

    Returns ``(status, edges, face_edges, edge_faces, edge_flaps, edge_flap_corners,
    is_boundary_edge, halfedge_origin, halfedge_twin, vertex_halfedge, ring_ptr,
    ring_he)`` with the shapes and meanings of the :class:`ddg.Topology` attributes
    (``face_edges`` flat, of length ``3 m``; ``ring_ptr``, ``ring_he`` the CSR arrays of the
    outgoing halfedges of every vertex in fan order, from ``vertex_halfedge``). ``status``
    is 0 for an oriented manifold mesh using every vertex; otherwise the first of these
    defects (and the arrays are meaningless): 1 a face with a repeated index, 2 an edge
    with more than two halfedges, 3 an edge whose two halfedges run the same way, 4 an
    unreferenced vertex, 5 a vertex whose fan walk does not reach all its faces. The
    per-edge arrays are views of the first ``n_e`` rows of buffers of ``3 m`` rows (rows
    never written take no memory).

    ``buffers`` are the output and scratch arrays, allocated by the caller
    (:func:`topology_buffers`): NumPy asks the kernel for huge pages for large arrays,
    and writing some 70 MB (at 300k faces) into memory allocated here, in pages of 4 kB,
    took about half the time of the whole construction in page faults.
    """
    m = F.shape[0]
    nh = 3 * m
    for f in range(m):
        a, b, c = F[f, 0], F[f, 1], F[f, 2]
        if a == b or b == c or c == a:
            return _no_topology(1)
    origin, corner, edges, efaces, ecorner, flaps, boundary, he_edge, twin, vh, ring_he = buffers
    for f in range(m):
        origin[3 * f], origin[3 * f + 1], origin[3 * f + 2] = F[f, 1], F[f, 2], F[f, 0]
    # corners grouped by vertex: ptr[v + 1] counts, then starts; filling moves it on to
    # the end of v, where v + 1 starts
    ptr = np.zeros(n + 2, dtype=np.int64)
    for f in range(m):
        g = f + _AHEAD  # see _prefetch
        if g < m:
            _prefetch(ptr, F[g, 0] + 2)
            _prefetch(ptr, F[g, 1] + 2)
            _prefetch(ptr, F[g, 2] + 2)
        ptr[F[f, 0] + 2] += 1
        ptr[F[f, 1] + 2] += 1
        ptr[F[f, 2] + 2] += 1
    unreferenced = False
    most = 1
    for v in range(n):
        d = ptr[v + 2]
        if d == 0:
            unreferenced = True
        most = max(most, d)
        ptr[v + 2] += ptr[v + 1]
    for f in range(m):
        g = f + _AHEAD
        if g < m:
            _prefetch(ptr, F[g, 0] + 1)
            _prefetch(ptr, F[g, 1] + 1)
            _prefetch(ptr, F[g, 2] + 1)
        for c in range(3):
            v = F[f, c]
            p = ptr[v + 1]
            corner[p] = 3 * f + c
            ptr[v + 1] = p + 1
    ptr = ptr[:n + 1]
    # per-vertex buffers: corner p has face fc[p], corner index cc[p], tip t[p], origin
    # o[p]; key[] holds (w, p, incoming) packed, sorted by w
    fc = np.empty(most, dtype=np.int64)
    cc = np.empty(most, dtype=np.int64)
    tp = np.empty(most, dtype=np.int64)
    op = np.empty(most, dtype=np.int64)
    succ = np.empty(most, dtype=np.int64)
    bnd = np.empty(most, dtype=np.bool_)
    key = np.empty(2 * most, dtype=np.int64)
    pb = 1  # key = (w << (pb + 1)) | (p << 1) | incoming: shifts, no divisions
    while (1 << pb) < most:
        pb += 1
    pmask = (1 << pb) - 1
    many = False
    same = False
    fan = False
    n_e = 0
    for v in range(n):
        s = ptr[v]
        d = ptr[v + 1] - s
        if d == 0:
            continue
        if v + 2 < n:  # see _prefetch: the faces, halfedge entries of the vertex after next
            for q in range(ptr[v + 2], ptr[v + 3]):
                f3 = corner[q] - corner[q] % 3
                _prefetch(F, f3 // 3)
                _prefetch(he_edge, f3)
                _prefetch(twin, f3)
        for p in range(d):
            h = corner[s + p]
            f = h // 3
            c = h - 3 * f
            fc[p] = f
            cc[p] = c
            tp[p] = F[f, c + 1 if c < 2 else 0]
            op[p] = F[f, c - 1 if c > 0 else 2]
            key[2 * p] = (tp[p] << (pb + 1)) | (p << 1)      # outgoing v -> t
            key[2 * p + 1] = (op[p] << (pb + 1)) | (p << 1) | 1  # incoming o -> v
            succ[p] = -1
            bnd[p] = True
        k2 = 2 * d
        if k2 > 32:
            key[:k2] = np.sort(key[:k2])
        else:
            for p in range(1, k2):
                x = key[p]
                q = p - 1
                while q >= 0 and key[q] > x:
                    key[q + 1] = key[q]
                    q -= 1
                key[q + 1] = x
        r = 0
        while r < k2:
            w = key[r] >> (pb + 1)
            q = r + 1
            while q < k2 and (key[q] >> (pb + 1)) == w:
                q += 1
            n_out = 0
            n_in = 0
            p_out = -1
            p_in = -1
            for t in range(r, q):
                x = key[t]
                if x & 1:
                    n_in += 1
                    p_in = (x >> 1) & pmask
                else:
                    n_out += 1
                    p_out = (x >> 1) & pmask
            if n_out + n_in > 2:
                many = True
            elif n_out == 2 or n_in == 2:
                same = True
            if n_out == 1 and n_in == 1:
                succ[p_in] = p_out  # twin(o -> v) = v -> o is the successor
                bnd[p_out] = False
            if w > v:  # the edge (v, w); its forward halfedge leaves v
                e = n_e
                n_e += 1
                edges[e, 0], edges[e, 1] = v, w
                flaps[e, 0], flaps[e, 1] = v, w
                h_out = -1
                h_in = -1
                if p_out >= 0:  # v -> w, opposite corner c + 2 (vertex o)
                    f, c = fc[p_out], cc[p_out]
                    h_out = 3 * f + (c + 2) % 3
                    efaces[e, 0], ecorner[e, 0], flaps[e, 2] = f, (c + 2) % 3, op[p_out]
                    he_edge[h_out] = e
                else:
                    efaces[e, 0] = ecorner[e, 0] = flaps[e, 2] = -1
                if p_in >= 0:  # w -> v, opposite corner c + 1 (vertex t)
                    f, c = fc[p_in], cc[p_in]
                    h_in = 3 * f + (c + 1) % 3
                    efaces[e, 1], ecorner[e, 1], flaps[e, 3] = f, (c + 1) % 3, tp[p_in]
                    he_edge[h_in] = e
                else:
                    efaces[e, 1] = ecorner[e, 1] = flaps[e, 3] = -1
                if h_out >= 0:
                    twin[h_out] = h_in
                if h_in >= 0:
                    twin[h_in] = h_out
                boundary[e] = h_out < 0 or h_in < 0
            r = q
        # vertex_halfedge: the outgoing boundary halfedge if there is one (the last),
        # else that of the corner in the last column, the last face (as Topology sets it)
        start = -1
        for p in range(d):
            if bnd[p]:
                if start < 0 or fc[p] * 3 + (cc[p] + 2) % 3 > fc[start] * 3 + (cc[start] + 2) % 3:
                    start = p
        if start < 0:
            start = 0
            for p in range(1, d):
                if cc[p] > cc[start] or (cc[p] == cc[start] and fc[p] > fc[start]):
                    start = p
        vh[v] = 3 * fc[start] + (cc[start] + 2) % 3
        cur = start
        k = 0
        while k < d:
            ring_he[s + k] = 3 * fc[cur] + (cc[cur] + 2) % 3
            k += 1
            cur = succ[cur]
            if cur < 0 or cur == start:
                break
        if k != d:
            fan = True
    if many:
        return _no_topology(2)
    if same:
        return _no_topology(3)
    if unreferenced:
        return _no_topology(4)
    if fan:
        return _no_topology(5)
    return (0, edges[:n_e], he_edge, efaces[:n_e], flaps[:n_e], ecorner[:n_e], boundary[:n_e],
            origin, twin, vh, ptr, ring_he)


def topology_buffers(m, n):
    """The ``buffers`` of :func:`topology_arrays` for ``m`` faces and ``n`` vertices:
    ``(origin, corner, edges, edge_faces, edge_flap_corners, edge_flaps, is_boundary_edge,
    halfedge_edge, halfedge_twin, vertex_halfedge, ring_he)``, the per-edge ones with
    ``3 m`` rows (at most one edge per halfedge), all uninitialized."""
    nh = 3 * m
    i8 = np.int64
    return (np.empty(nh, dtype=i8), np.empty(nh, dtype=i8), np.empty((nh, 2), dtype=i8),
            np.empty((nh, 2), dtype=i8), np.empty((nh, 2), dtype=i8), np.empty((nh, 4), dtype=i8),
            np.empty(nh, dtype=np.bool_), np.empty(nh, dtype=i8), np.empty(nh, dtype=i8),
            np.empty(n, dtype=i8), np.empty(nh, dtype=i8))


@_jit
def _no_topology(status):
    """The return value of :func:`topology_arrays` for a mesh with a defect."""
    e2 = np.empty((0, 2), dtype=np.int64)
    e1 = np.empty(0, dtype=np.int64)
    return (status, e2, e1, e2, np.empty((0, 4), dtype=np.int64), e2, np.empty(0, dtype=np.bool_),
            e1, e1, e1, e1, e1)
