r"""Compiled bounding-volume hierarchy for exact point-to-mesh distances (private).

A binary tree of axis-aligned boxes over the triangles (median split of the box centres
along the longest axis, at most ``LEAF_SIZE`` triangles per leaf) answers "which triangle
is nearest to ``p``" by branch and bound: a subtree is skipped when its box is farther
from ``p`` than the best triangle found so far, and the nearer child is visited first.
Building the tree takes :math:`O(m\log m)` time (a linear-time median selection per
level) and :math:`O(m)` memory; a query visits :math:`O(\log m)` boxes on typical
meshes, never holding more than one candidate.

The point–triangle formula is Ericson's region test (Real-Time Collision Detection,
§5.1.5), the same as :func:`ddg.point_triangle_closest`, whose plain NumPy
version is the reference these kernels are tested against. Triangles of zero area (a
repeated vertex index, collinear corners) are segments or points: their closest point is
taken on the nearest of the three edges. So are slivers whose corner angle at the first
corner has :math:`\sin\theta \le 64\,\varepsilon` (``SLIVER``): the region test's
products cancel there, while the triangle lies within
:math:`64\,\varepsilon\,\lVert x_j - x_i\rVert` of its edges, so the edges give its
distance to rounding.

Inputs are validated, C-contiguous ``float64`` / ``int64`` arrays (see
:mod:`ddg.convergence`). The kernels release the GIL, so blocks of queries run on several
threads.
"""

from __future__ import annotations


import numpy as np

from ._kernels import _jit

__all__: list[str] = []

LEAF_SIZE = 4
SLIVER = (64 * 2.0**-52) ** 2  # sin^2 of the smallest corner angle treated as a triangle
STACK = 256  # > 2 * depth: the median split keeps the depth at ceil(log2(m / LEAF_SIZE)) + 1


@_jit
def _select(order, cen, axis, s, e, k):
    """Reorder ``order[s:e]`` so that ``order[k]`` has the k-th smallest ``cen[:, axis]``,
    none after it smaller and none before it larger (Hoare's quickselect, median-of-three
    pivot): the median split in linear time, without sorting."""
    lo, hi = s, e - 1
    while hi > lo:
        a, b, c = cen[order[lo], axis], cen[order[(lo + hi) // 2], axis], cen[order[hi], axis]
        pivot = max(min(a, b), min(max(a, b), c))
        i, j = lo, hi
        while i <= j:
            while cen[order[i], axis] < pivot:
                i += 1
            while cen[order[j], axis] > pivot:
                j -= 1
            if i <= j:
                order[i], order[j] = order[j], order[i]
                i += 1
                j -= 1
        if k <= j:
            hi = j
        elif k >= i:
            lo = i
        else:
            return


@_jit
def build(box_lo, box_hi):
    """Tree over boxes ``[box_lo[f], box_hi[f]]``; returns the node boxes, the first
    child of each node (the second is ``child + 1``; -1 for a leaf), each node's range
    ``start:end`` in ``order`` and ``order`` (the permutation of the faces)."""
    m = box_lo.shape[0]
    cen = 0.5 * (box_lo + box_hi)
    order = np.arange(m)
    n_max = 2 * m + 1
    node_lo = np.empty((n_max, 3))
    node_hi = np.empty((n_max, 3))
    child = np.full(n_max, -1, dtype=np.int64)
    start = np.empty(n_max, dtype=np.int64)
    end = np.empty(n_max, dtype=np.int64)
    stack = np.empty((STACK, 3), dtype=np.int64)
    stack[0, 0], stack[0, 1], stack[0, 2] = 0, 0, m
    sp = 1
    n_nodes = 1
    while sp > 0:
        sp -= 1
        node, s, e = stack[sp, 0], stack[sp, 1], stack[sp, 2]
        start[node], end[node] = s, e
        clo = np.full(3, np.inf)
        chi = np.full(3, -np.inf)
        for d in range(3):
            lo, hi = np.inf, -np.inf
            for t in range(s, e):
                f = order[t]
                lo = min(lo, box_lo[f, d])
                hi = max(hi, box_hi[f, d])
                clo[d] = min(clo[d], cen[f, d])
                chi[d] = max(chi[d], cen[f, d])
            node_lo[node, d], node_hi[node, d] = lo, hi
        if e - s <= LEAF_SIZE:
            continue
        axis = 0
        for d in range(1, 3):
            if chi[d] - clo[d] > chi[axis] - clo[axis]:
                axis = d
        mid = (s + e) // 2
        _select(order, cen, axis, s, e, mid)
        child[node] = n_nodes
        stack[sp, 0], stack[sp, 1], stack[sp, 2] = n_nodes, s, mid
        stack[sp + 1, 0], stack[sp + 1, 1], stack[sp + 1, 2] = n_nodes + 1, mid, e
        sp += 2
        n_nodes += 2
    return (node_lo[:n_nodes].copy(), node_hi[:n_nodes].copy(), child[:n_nodes].copy(),
            start[:n_nodes].copy(), end[:n_nodes].copy(), order)


@_jit
def _box_d2(node_lo, node_hi, node, px, py, pz):
    """Squared distance from ``p`` to the box of ``node`` (0 inside)."""
    dx = max(node_lo[node, 0] - px, 0.0, px - node_hi[node, 0])
    dy = max(node_lo[node, 1] - py, 0.0, py - node_hi[node, 1])
    dz = max(node_lo[node, 2] - pz, 0.0, pz - node_hi[node, 2])
    return dx * dx + dy * dy + dz * dz


@_jit
def _segment(px, py, pz, ax, ay, az, bx, by, bz):
    """Closest point of the segment ``[a, b]`` (possibly ``a == b``) to ``p``."""
    ux, uy, uz = bx - ax, by - ay, bz - az
    uu = ux * ux + uy * uy + uz * uz
    t = 0.0
    if uu > 0.0:
        t = ((px - ax) * ux + (py - ay) * uy + (pz - az) * uz) / uu
        t = min(max(t, 0.0), 1.0)
    return ax + t * ux, ay + t * uy, az + t * uz


@_jit
def _degenerate(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Closest point of a zero-area triangle: the nearest of its three edges."""
    best, qx, qy, qz = np.inf, ax, ay, az
    for e in range(3):
        if e == 0:
            sx, sy, sz = _segment(px, py, pz, ax, ay, az, bx, by, bz)
        elif e == 1:
            sx, sy, sz = _segment(px, py, pz, bx, by, bz, cx, cy, cz)
        else:
            sx, sy, sz = _segment(px, py, pz, cx, cy, cz, ax, ay, az)
        d2 = (sx - px) ** 2 + (sy - py) ** 2 + (sz - pz) ** 2
        if d2 < best:
            best, qx, qy, qz = d2, sx, sy, sz
    return qx, qy, qz


@_jit
def closest_on_triangle(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Ericson's region test for the closest point of triangle ``abc`` to ``p``."""
    abx, aby, abz = bx - ax, by - ay, bz - az
    acx, acy, acz = cx - ax, cy - ay, cz - az
    nx, ny, nz = aby * acz - abz * acy, abz * acx - abx * acz, abx * acy - aby * acx
    nn = nx * nx + ny * ny + nz * nz
    if nn <= SLIVER * (abx * abx + aby * aby + abz * abz) * (acx * acx + acy * acy + acz * acz):
        return _degenerate(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz)
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return ax, ay, az
    bpx, bpy, bpz = px - bx, py - by, pz - bz
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return bx, by, bz
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return ax + v * abx, ay + v * aby, az + v * abz
    cpx, cpy, cpz = px - cx, py - cy, pz - cz
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return cx, cy, cz
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return ax + w * acx, ay + w * acy, az + w * acz
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return bx + w * (cx - bx), by + w * (cy - by), bz + w * (cz - bz)
    denom = va + vb + vc
    if not denom > 0.0:  # rounding on a sliver: fall back to the edges
        return _degenerate(px, py, pz, ax, ay, az, bx, by, bz, cx, cy, cz)
    v, w = vb / denom, vc / denom
    return ax + abx * v + acx * w, ay + aby * v + acy * w, az + abz * v + acz * w


@_jit
def closest_points(P, V, F, node_lo, node_hi, child, start, end, order, lo, hi, Q, face, d2out):
    """Points ``lo:hi`` of ``P``: closest point ``Q``, its face and squared distance."""
    stack = np.empty(STACK, dtype=np.int64)
    stack_d2 = np.empty(STACK)
    for i in range(lo, hi):
        px, py, pz = P[i, 0], P[i, 1], P[i, 2]
        best, bf, qx, qy, qz = np.inf, -1, 0.0, 0.0, 0.0
        stack[0], stack_d2[0] = 0, 0.0
        sp = 1
        while sp > 0:
            sp -= 1
            node = stack[sp]
            if stack_d2[sp] >= best:
                continue
            c = child[node]
            if c < 0:
                for t in range(start[node], end[node]):
                    f = order[t]
                    a, b, cc = F[f, 0], F[f, 1], F[f, 2]
                    sx, sy, sz = closest_on_triangle(px, py, pz, V[a, 0], V[a, 1], V[a, 2],
                                                     V[b, 0], V[b, 1], V[b, 2],
                                                     V[cc, 0], V[cc, 1], V[cc, 2])
                    d2 = (sx - px) ** 2 + (sy - py) ** 2 + (sz - pz) ** 2
                    if d2 < best:
                        best, bf, qx, qy, qz = d2, f, sx, sy, sz
                continue
            e0 = _box_d2(node_lo, node_hi, c, px, py, pz)
            e1 = _box_d2(node_lo, node_hi, c + 1, px, py, pz)
            near, far, en, ef = c, c + 1, e0, e1
            if e1 < e0:
                near, far, en, ef = c + 1, c, e1, e0
            if ef < best:
                stack[sp], stack_d2[sp] = far, ef
                sp += 1
            if en < best:
                stack[sp], stack_d2[sp] = near, en
                sp += 1
        Q[i, 0], Q[i, 1], Q[i, 2] = qx, qy, qz
        face[i] = bf
        d2out[i] = best


@_jit
def triangle_upper_bounds(T, hint, V, F, node_lo, node_hi, child, start, end, order, lo, hi, out):
    """Triangles ``lo:hi`` of ``T`` (k, 3, 3): ``out = min_g max_c |T_c - g|^2`` over the
    faces ``g`` of the mesh, where ``|x - g|`` is the distance from ``x`` to face ``g``.

    Since the distance to one triangle is a convex function, its largest value on
    triangle ``T`` is at a corner, so ``sqrt(out)`` bounds the distance to the mesh from
    every point of ``T`` from above. A subtree is skipped when its box is farther than
    the best bound from any corner. The faces ``hint[i]`` (the nearest faces of the
    corners, or -1) are tried first, so the search starts from a close bound.
    """
    stack = np.empty(STACK, dtype=np.int64)
    stack_d2 = np.empty(STACK)
    for i in range(lo, hi):
        best = np.inf
        for h in range(hint.shape[1]):
            f = hint[i, h]
            if f < 0:
                continue
            a, b, cc = F[f, 0], F[f, 1], F[f, 2]
            g = 0.0
            for k in range(3):
                px, py, pz = T[i, k, 0], T[i, k, 1], T[i, k, 2]
                sx, sy, sz = closest_on_triangle(px, py, pz, V[a, 0], V[a, 1], V[a, 2],
                                                 V[b, 0], V[b, 1], V[b, 2],
                                                 V[cc, 0], V[cc, 1], V[cc, 2])
                g = max(g, (sx - px) ** 2 + (sy - py) ** 2 + (sz - pz) ** 2)
            best = min(best, g)
        stack[0], stack_d2[0] = 0, 0.0
        sp = 1
        while sp > 0:
            sp -= 1
            node = stack[sp]
            if stack_d2[sp] >= best:
                continue
            c = child[node]
            if c < 0:
                for t in range(start[node], end[node]):
                    f = order[t]
                    a, b, cc = F[f, 0], F[f, 1], F[f, 2]
                    g = 0.0
                    for k in range(3):
                        px, py, pz = T[i, k, 0], T[i, k, 1], T[i, k, 2]
                        sx, sy, sz = closest_on_triangle(px, py, pz, V[a, 0], V[a, 1], V[a, 2],
                                                         V[b, 0], V[b, 1], V[b, 2],
                                                         V[cc, 0], V[cc, 1], V[cc, 2])
                        g = max(g, (sx - px) ** 2 + (sy - py) ** 2 + (sz - pz) ** 2)
                        if g >= best:
                            break
                    best = min(best, g)
                continue
            e0, e1 = 0.0, 0.0
            for k in range(3):
                px, py, pz = T[i, k, 0], T[i, k, 1], T[i, k, 2]
                e0 = max(e0, _box_d2(node_lo, node_hi, c, px, py, pz))
                e1 = max(e1, _box_d2(node_lo, node_hi, c + 1, px, py, pz))
            near, far, en, ef = c, c + 1, e0, e1
            if e1 < e0:
                near, far, en, ef = c + 1, c, e1, e0
            if ef < best:
                stack[sp], stack_d2[sp] = far, ef
                sp += 1
            if en < best:
                stack[sp], stack_d2[sp] = near, en
                sp += 1
        out[i] = best
