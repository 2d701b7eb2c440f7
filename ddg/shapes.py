"""Generated triangle meshes (used in every chapter).

Every constructor returns ``(V, F)``: float64 positions ``(n, 3)`` and int64
counter-clockwise triangles ``(m, 3)`` whose normals (right-hand rule) point outward:
the Platonic solids, spheres (icosphere, latitude-longitude), tori, cylinders, planar
grids, the Schwarz lantern and the criss-cross cylinder of the convergence chapter,
surfaces of higher genus, and the convex hull of a point set. The smooth surfaces these
meshes sample, with their exact normals and curvatures, are in :mod:`ddg.surfaces`.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "convex_hull_mesh",
    "criss_cross_cylinder",
    "cylinder",
    "genus_surface",
    "grid",
    "icosahedron",
    "icosphere",
    "octahedron",
    "schwarz_lantern",
    "tetrahedron",
    "torus",
    "uv_sphere",
]


def _check_int(name: str, value, minimum: int) -> int:
    if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _check_positive(name: str, value) -> float:
    value = float(value)
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return value


# --------------------------------------------------------------------------------------
# Platonic solids
# --------------------------------------------------------------------------------------

def tetrahedron():
    """Regular tetrahedron inscribed in the unit sphere (4 vertices, 4 faces).

    Examples
    --------
    >>> import numpy as np, ddg
    >>> V, F = ddg.tetrahedron()
    >>> V.shape, F.shape, np.allclose(np.linalg.norm(V, axis=1), 1)
    ((4, 3), (4, 3), True)
    """
    V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float) / np.sqrt(3)
    F = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], dtype=np.int64)
    return V, F


def octahedron():
    """Regular octahedron with vertices ``±e_x, ±e_y, ±e_z`` (6 vertices, 8 faces)."""
    V = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
    F = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                  [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]], dtype=np.int64)
    return V, F


def icosahedron():
    """Regular icosahedron inscribed in the unit sphere (12 vertices, 20 faces)."""
    t = (1.0 + np.sqrt(5.0)) / 2.0
    V = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0],
                  [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                  [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], dtype=float)
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    F = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
                  [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
                  [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
                  [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]], dtype=np.int64)
    return V, F


def _midpoint_refine(V, F):
    """Split every triangle into four at its edge midpoints (shared midpoints)."""
    n = V.shape[0]
    e = np.concatenate([F[:, [1, 2]], F[:, [2, 0]], F[:, [0, 1]]])
    e.sort(axis=1)
    key = e[:, 0] * n + e[:, 1]
    uniq, inv = np.unique(key, return_inverse=True)
    a, b = uniq // n, uniq % n
    Vn = np.vstack([V, 0.5 * (V[a] + V[b])])
    m = F.shape[0]
    mid = (inv + n).reshape(3, m).T  # mid[:, c] is the midpoint opposite corner c
    i, j, k = F[:, 0], F[:, 1], F[:, 2]
    mi, mj, mk = mid[:, 0], mid[:, 1], mid[:, 2]
    Fn = np.concatenate([np.stack([i, mk, mj], 1), np.stack([mk, j, mi], 1),
                         np.stack([mj, mi, k], 1), np.stack([mi, mj, mk], 1)])
    return Vn, Fn


def icosphere(subdivisions: int = 3, radius: float = 1.0):
    """Sphere from an icosahedron refined ``subdivisions`` times (midpoints projected).

    Parameters
    ----------
    subdivisions : int
        Number of 1-to-4 refinements: ``20 * 4**subdivisions`` faces and
        ``10 * 4**subdivisions + 2`` vertices (5 → 20 480 faces, 7 → 327 680, 8 → 1 310 720).
    radius : float

    Returns
    -------
    V : (10 4^s + 2, 3) float array, on the sphere of that radius
    F : (20 4^s, 3) int array

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.icosphere(2)
    >>> len(V), len(F)
    (162, 320)
    """
    s = _check_int("subdivisions", subdivisions, 0)
    r = _check_positive("radius", radius)
    V, F = icosahedron()
    for _ in range(s):
        V, F = _midpoint_refine(V, F)
        V /= np.linalg.norm(V, axis=1, keepdims=True)
    return V * r, F


def uv_sphere(n_lat: int = 16, n_lon: int = 32, radius: float = 1.0):
    """Latitude–longitude sphere with one vertex at each pole.

    Parameters
    ----------
    n_lat : int
        Number of latitude bands (>= 2); ``n_lat - 1`` rings of vertices.
    n_lon : int
        Vertices per ring (>= 3).
    radius : float

    Returns
    -------
    V : ((n_lat - 1) n_lon + 2, 3) float array
    F : (2 n_lon (n_lat - 1), 3) int array
    """
    n_lat = _check_int("n_lat", n_lat, 2)
    n_lon = _check_int("n_lon", n_lon, 3)
    r = _check_positive("radius", radius)
    theta = np.pi * np.arange(1, n_lat) / n_lat  # polar angle of the rings
    phi = 2 * np.pi * np.arange(n_lon) / n_lon
    T, P = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1).reshape(-1, 3)
    V = np.vstack([[0, 0, 1], ring, [0, 0, -1]]) * r
    north, south = 0, V.shape[0] - 1
    idx = lambda a, b: 1 + a * n_lon + (b % n_lon)  # noqa: E731
    F = []
    b = np.arange(n_lon)
    F.append(np.stack([np.full(n_lon, north), idx(0, b), idx(0, b + 1)], 1))
    for a in range(n_lat - 2):
        F.append(np.stack([idx(a, b), idx(a + 1, b), idx(a + 1, b + 1)], 1))
        F.append(np.stack([idx(a, b), idx(a + 1, b + 1), idx(a, b + 1)], 1))
    last = n_lat - 2
    F.append(np.stack([idx(last, b), np.full(n_lon, south), idx(last, b + 1)], 1))
    return V, np.concatenate(F).astype(np.int64)


# --------------------------------------------------------------------------------------
# Tori, cylinders, grids
# --------------------------------------------------------------------------------------

def _quad_strip(n_u: int, n_v: int, wrap_u: bool, wrap_v: bool, diagonal: str, rng=None):
    """Triangles of an ``n_u x n_v`` grid of quads on (periodic) parameter indices.

    Vertex ``(a, b)`` has index ``a * n_v_pts + b``. ``diagonal`` is ``"regular"`` (every
    quad split along the same diagonal), ``"alternating"`` (checkerboard of diagonals, the
    4–8 "criss-cross" pattern) or ``"random"``.
    """
    n_u_pts = n_u if wrap_u else n_u + 1
    n_v_pts = n_v if wrap_v else n_v + 1
    a, b = np.meshgrid(np.arange(n_u), np.arange(n_v), indexing="ij")
    a, b = a.ravel(), b.ravel()
    a1 = (a + 1) % n_u_pts
    b1 = (b + 1) % n_v_pts
    p00 = a * n_v_pts + b
    p10 = a1 * n_v_pts + b
    p01 = a * n_v_pts + b1
    p11 = a1 * n_v_pts + b1
    if diagonal == "regular":
        flip = np.zeros(a.size, dtype=bool)
    elif diagonal == "alternating":
        flip = (a + b) % 2 == 1
    elif diagonal == "random":
        flip = rng.random(a.size) < 0.5
    else:
        raise ValueError(f"diagonal must be 'regular', 'alternating' or 'random', got {diagonal!r}")
    # diagonal p00-p11 or p10-p01
    t1 = np.where(flip[:, None], np.stack([p00, p10, p01], 1), np.stack([p00, p10, p11], 1))
    t2 = np.where(flip[:, None], np.stack([p10, p11, p01], 1), np.stack([p00, p11, p01], 1))
    return np.concatenate([t1, t2]).astype(np.int64), n_u_pts, n_v_pts


def torus(R: float = 1.0, r: float = 0.4, n_major: int = 48, n_minor: int = 24,
          diagonal: str = "regular", seed: int | None = None):
    """Torus ``f(theta, phi) = ((R + r cos theta) cos phi, (R + r cos theta) sin phi, r sin theta)``.

    The explicit parametrization of lecture 004 §1.1; its implicit form is
    :meth:`Torus.implicit`.

    Parameters
    ----------
    R, r : float
        Major and minor radius, ``0 < r < R``.
    n_major : int
        Vertices around the axis (in ``phi``), >= 3.
    n_minor : int
        Vertices around the tube (in ``theta``), >= 3.
    diagonal : {"regular", "alternating", "random"}
        How each parameter quad is split.
    seed : int, optional
        For ``diagonal="random"``.

    Returns
    -------
    V : (n_major n_minor, 3) float array
    F : (2 n_major n_minor, 3) int array
        Outward normals; genus 1, closed.
    """
    R = _check_positive("R", R)
    r = _check_positive("r", r)
    if r >= R:
        raise ValueError(f"the torus needs r < R, got R={R}, r={r}")
    n_major = _check_int("n_major", n_major, 3)
    n_minor = _check_int("n_minor", n_minor, 3)
    phi = 2 * np.pi * np.arange(n_major) / n_major
    theta = 2 * np.pi * np.arange(n_minor) / n_minor
    P, T = np.meshgrid(phi, theta, indexing="ij")
    V = np.stack([(R + r * np.cos(T)) * np.cos(P), (R + r * np.cos(T)) * np.sin(P),
                  r * np.sin(T)], -1).reshape(-1, 3)
    F, _, _ = _quad_strip(n_major, n_minor, True, True, diagonal, np.random.default_rng(seed))
    return V, F


def cylinder(n_around: int = 32, n_height: int = 8, radius: float = 1.0, height: float = 1.0,
             diagonal: str = "regular", twist: float = 0.0, seed: int | None = None):
    """Open cylinder ``(r cos u, r sin u, v)``, ``v`` in ``[0, height]``, two boundary loops.

    Parameters
    ----------
    n_around : int
        Vertices per ring, >= 3.
    n_height : int
        Number of bands between rings (``n_height + 1`` rings), >= 1.
    radius, height : float
    diagonal : {"regular", "alternating", "random"}
        Split of each quad; ``"alternating"`` gives vertex valences 4 and 8.
    twist : float
        Rotate ring ``j`` by ``j * twist * 2 pi / n_around`` (``0.5`` with
        ``diagonal="regular"`` is a lantern-like staggering).
    seed : int, optional
        For ``diagonal="random"``.

    Returns
    -------
    V : (n_around (n_height + 1), 3) float array
    F : (2 n_around n_height, 3) int array, outward normals
    """
    n_around = _check_int("n_around", n_around, 3)
    n_height = _check_int("n_height", n_height, 1)
    radius = _check_positive("radius", radius)
    height = _check_positive("height", height)
    j = np.arange(n_height + 1)
    i = np.arange(n_around)
    J, I = np.meshgrid(j, i, indexing="ij")
    U = 2 * np.pi * (I + twist * J) / n_around
    V = np.stack([radius * np.cos(U), radius * np.sin(U), height * J / n_height], -1).reshape(-1, 3)
    # quads indexed (ring a, position b): vertex a * n_around + b, wrapping in b
    F, _, _ = _quad_strip(n_height, n_around, False, True, diagonal, np.random.default_rng(seed))
    # the strip's (a -> a+1, b -> b+1) orientation is inward for (ring, angle): flip
    return V, F[:, [0, 2, 1]]


def grid(nx: int = 10, ny: int = 10, kind: str = "regular", jitter: float = 0.25,
         seed: int | None = 0, size=(1.0, 1.0)):
    """Planar triangulation of the rectangle ``[0, size_x] x [0, size_y]`` in ``z = 0``.

    Parameters
    ----------
    nx, ny : int
        Number of cells along x and y (``(nx + 1) (ny + 1)`` vertices for "regular" and
        "jittered"; as many random points for "delaunay").
    kind : {"regular", "jittered", "delaunay"}
        ``"regular"``: every cell split along the same diagonal. ``"jittered"``: the same
        connectivity with interior vertices moved by up to ``jitter`` cell sizes (in each
        direction, uniformly at random). ``"delaunay"``: the boundary vertices of the
        regular grid plus uniformly random interior points, Delaunay-triangulated
        (:class:`scipy.spatial.Delaunay`).
    jitter : float
        Relative jitter, in ``[0, 0.5)`` so that no triangle flips.
    seed : int or None
        Seed of ``numpy.random.default_rng``.
    size : (float, float)

    Returns
    -------
    V : (n, 3) float array, ``V[:, 2] == 0``
    F : (m, 3) int array, normals ``+e_z``

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.grid(4, 3)
    >>> len(V), len(F), ddg.Topology(F).euler_characteristic
    (20, 24, 1)
    """
    nx = _check_int("nx", nx, 1)
    ny = _check_int("ny", ny, 1)
    sx, sy = (_check_positive("size[0]", size[0]), _check_positive("size[1]", size[1]))
    if kind not in ("regular", "jittered", "delaunay"):
        raise ValueError(f"kind must be 'regular', 'jittered' or 'delaunay', got {kind!r}")
    if not 0 <= jitter < 0.5:
        raise ValueError(f"jitter must lie in [0, 0.5), got {jitter}")
    rng = np.random.default_rng(seed)
    X, Y = np.meshgrid(np.linspace(0, sx, nx + 1), np.linspace(0, sy, ny + 1), indexing="ij")
    P = np.stack([X.ravel(), Y.ravel()], 1)
    on_boundary = (np.isclose(P[:, 0], 0) | np.isclose(P[:, 0], sx)
                   | np.isclose(P[:, 1], 0) | np.isclose(P[:, 1], sy))
    if kind == "delaunay":
        from scipy.spatial import Delaunay

        n_inner = (nx - 1) * (ny - 1)
        inner = rng.random((n_inner, 2)) * [sx, sy]
        P = np.vstack([P[on_boundary], inner])
        tri = Delaunay(P)
        F = tri.simplices.astype(np.int64)
        # orient counter-clockwise
        a, b, c = P[F[:, 0]], P[F[:, 1]], P[F[:, 2]]
        det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        F[det < 0] = F[det < 0][:, [0, 2, 1]]
        V = np.column_stack([P, np.zeros(len(P))])
        return V, F
    if kind == "jittered":
        d = (rng.random(P.shape) * 2 - 1) * jitter * np.array([sx / nx, sy / ny])
        P = P + np.where(on_boundary[:, None], 0.0, d)
    F, _, _ = _quad_strip(nx, ny, False, False, "regular")
    V = np.column_stack([P, np.zeros(len(P))])
    return V, F


# --------------------------------------------------------------------------------------
# The meshes of lecture 004 §3.3
# --------------------------------------------------------------------------------------

def schwarz_lantern(m: int, n: int, radius: float = 1.0, height: float = 1.0):
    r"""The Schwarz lantern :math:`C_{m,n}` of lecture 004 §3.3, in the lecture's order.

    A cylinder of the given radius and height sampled on ``m + 1`` rings of ``n``
    vertices; ring ``j`` lies at height ``j * height / m`` and is rotated by
    ``j * pi / n``, so consecutive rings are staggered by half the angular step
    (the lecture's "shift every second row by :math:`\tfrac12 \cdot 2\pi/n`"). All
    ``2 m n`` triangles are congruent isosceles triangles.

    Parameters
    ----------
    m : int
        Number of layers (bands between rings), the lecture's first index; >= 1.
        In the chapter's notation this is ``r``.
    n : int
        Vertices per ring, the lecture's second index; >= 3. In the chapter ``k``.
    radius, height : float

    Returns
    -------
    V : ((m + 1) n, 3) float array
    F : (2 m n, 3) int array, outward normals

    Notes
    -----
    Area (eq. lantern-area, see ``lantern_area``):
    :math:`A = 2 m n \sin(\pi/n) \sqrt{(h/m)^2 + r^2 (1 - \cos(\pi/n))^2}\,` with radius
    ``r`` and height ``h``. The triangle normals approach the cylinder's normals iff
    :math:`m / n^2 \to 0`.

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.schwarz_lantern(8, 8)
    >>> round(ddg.surface_area(V, F), 3)
    7.169
    """
    m = _check_int("m", m, 1)
    n = _check_int("n", n, 3)
    radius = _check_positive("radius", radius)
    height = _check_positive("height", height)
    j = np.arange(m + 1)
    i = np.arange(n)
    J, I = np.meshgrid(j, i, indexing="ij")
    U = (2 * I + J) * np.pi / n
    V = np.stack([radius * np.cos(U), radius * np.sin(U), height * J / m], -1).reshape(-1, 3)
    a, b = np.meshgrid(np.arange(m), np.arange(n), indexing="ij")
    a, b = a.ravel(), b.ravel()
    p = a * n + b
    p_next = a * n + (b + 1) % n
    q = (a + 1) * n + b  # ring a+1, rotated half a step forward: sits between p and p_next
    q_prev = (a + 1) * n + (b - 1) % n
    F = np.concatenate([np.stack([p, p_next, q], 1), np.stack([p, q, q_prev], 1)])
    return V, F.astype(np.int64)


def criss_cross_cylinder(n: int, height: float = 2 * np.pi):
    r"""The criss-cross (valence 4–8) cylinder of lecture 004 §3.3 (the L² counterexample).

    Unit radius; ``2 n`` vertices per ring at angles :math:`u_i = i\pi/n`; rings at heights
    :math:`v_j = j h_n` with :math:`h_n = 2\sin(\pi/(2n))` (the chord between neighbours of
    a ring), for ``j = 0, ..., J`` where ``J = floor(height / h_n)``, so the quads are
    squares of side :math:`h_n`. (The lecture puts its rings at :math:`j h_n` for
    :math:`j < 2n` and its last ring at height :math:`2\pi`, so its last band is *longer* than
    :math:`h_n`, by :math:`2\pi - 2n h_n \approx \pi^3/(12 n^2)`; here every band is square
    and the height is ``J h_n``.)
    Each square is split along a diagonal, alternating in a checkerboard, so interior
    vertices have valence 4 or 8 and every triangle is right isosceles.

    Parameters
    ----------
    n : int
        Half the number of vertices per ring, >= 2.
    height : float
        Upper bound of the height (default :math:`2\pi`, as in the lecture).

    Returns
    -------
    V : (2 n (J + 1), 3) float array
    F : (4 n J, 3) int array, outward normals
    """
    n = _check_int("n", n, 2)
    height = _check_positive("height", height)
    h = 2 * np.sin(np.pi / (2 * n))
    J = int(np.floor(height / h + 1e-12))
    if J < 2:
        raise ValueError(f"height {height} holds fewer than two bands of size {h:.3g}")
    V, F = cylinder(2 * n, J, radius=1.0, height=J * h, diagonal="alternating")
    return V, F


# --------------------------------------------------------------------------------------
# Higher genus
# --------------------------------------------------------------------------------------

def genus_surface(genus: int = 2, subdivisions: int = 2):
    """A closed surface of the given genus: a slab with ``genus`` holes, Loop-smoothed.

    The boundary of the union of unit cubes over a ``3 x (2 genus + 1)`` grid of squares
    with ``genus`` squares removed from its middle row is a closed orientable surface of
    genus ``genus`` (its quads split into triangles); ``subdivisions`` steps of Loop
    subdivision round it.

    Parameters
    ----------
    genus : int
        Number of handles, >= 1.
    subdivisions : int
        Loop subdivision steps, >= 0.

    Returns
    -------
    V, F : the mesh, with outward normals; ``Topology(F).genus == genus``.

    Examples
    --------
    >>> import ddg
    >>> V, F = ddg.genus_surface(2, subdivisions=0)
    >>> t = ddg.Topology(F)
    >>> t.euler_characteristic, t.genus
    (-2, 2)
    """
    from .subdivision import loop_subdivide

    genus = _check_int("genus", genus, 1)
    subdivisions = _check_int("subdivisions", subdivisions, 0)
    nx, ny = 3, 2 * genus + 1
    filled = np.ones((nx, ny, 1), dtype=bool)
    filled[1, 1::2, 0] = False
    V, F = _voxel_boundary(filled)
    V = V - V.mean(axis=0)
    for _ in range(subdivisions):
        V, F = loop_subdivide(V, F)
    return V, F


def _voxel_boundary(filled: np.ndarray):
    """Outward-oriented triangles of the boundary of a union of unit voxels."""
    filled = np.asarray(filled, dtype=bool)
    pad = np.pad(filled, 1)
    quads = []
    for axis in range(3):
        u, w = [np.eye(3)[d] for d in range(3) if d != axis]
        for sign in (1, -1):
            d = sign * np.eye(3)[axis]
            neighbour = np.roll(pad, -sign, axis=axis)
            cells = np.argwhere(pad & ~neighbour) - 1  # unpadded coordinates
            centres = cells + 0.5 + 0.5 * d
            corners = np.stack([centres + 0.5 * (su * u + sw * w)
                                for su, sw in ((-1, -1), (1, -1), (1, 1), (-1, 1))], 1)
            if np.dot(np.cross(u, w), d) < 0:
                corners = corners[:, ::-1]
            quads.append(corners)
    Q = np.concatenate(quads)  # (q, 4, 3)
    uniq, inv = np.unique(Q.reshape(-1, 3), axis=0, return_inverse=True)
    inv = inv.reshape(-1, 4)
    F = np.concatenate([inv[:, [0, 1, 2]], inv[:, [0, 2, 3]]]).astype(np.int64)
    return uniq.astype(float), F


def convex_hull_mesh(points):
    r"""The convex hull of points as a mesh with outward (counter-clockwise) faces.

    Wraps :class:`scipy.spatial.ConvexHull` (qhull), whose triangles come in no consistent
    order: each is flipped so that its right-hand normal agrees with qhull's outward facet
    normal, and the points that are not hull vertices are dropped.

    Parameters
    ----------
    points : (k, 3) array_like, in general position (k >= 4)

    Returns
    -------
    V : (n, 3) float array, the hull vertices
    F : (m, 3) int array, outward normals, a closed genus-0 mesh
    """
    from scipy.spatial import ConvexHull

    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or len(P) < 4 or not np.isfinite(P).all():
        raise ValueError(f"points must be a finite (k, 3) array with k >= 4, got shape {P.shape}")
    hull = ConvexHull(P)
    S = hull.simplices.copy()
    X = P[S]
    n = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
    flip = np.einsum("fi,fi->f", n, hull.equations[:, :3]) < 0
    S[flip] = S[flip][:, [0, 2, 1]]
    used = np.unique(S)
    index = np.full(len(P), -1, dtype=np.int64)
    index[used] = np.arange(len(used))
    return P[used].copy(), index[S].astype(np.int64)
