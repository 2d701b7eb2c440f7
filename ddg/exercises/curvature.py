"""Exercises of the chapter "Discrete curvatures".

=========================  ==================================================================
name                       the reader implements
=========================  ==================================================================
``curve-curvature``        ``fn(P) -> (k,)`` signed curvature of a closed planar polygon:
                           turning angle over dual arc length
``angle-defect``           ``fn(V, F) -> (n,)`` the angle defect 2π − Σθ at every vertex
``gauss-bonnet-boundary``  ``fn(V, F) -> (n,)`` geodesic curvature π − Σθ of the boundary at
                           boundary vertices, 0 inside
``mean-curvature-normal``  ``fn(V, F) -> (n, 3)`` pointwise Hn = −½ M⁻¹ L_w x (mixed areas)
``edge-mean-curvature``    ``fn(V, F) -> (n_e,)`` the integrated mean curvature ½ φ_e ‖e‖ of
                           every edge from the signed dihedral angle (Steiner)
``gauss-bonnet-sum``       derivation: ``fn(chi, n_b)`` (or a sympy expression in ``chi``,
                           ``n_b``), the sum of 2π − Σθ over *all* vertices of a mesh with
                           Euler characteristic χ and n_b boundary vertices
``cone-angle-defect``      derivation: ``fn(alpha)`` (or a sympy expression in ``alpha``), the
                           angle defect of the apex of a cone of half-opening angle α
=========================  ==================================================================

Every check compares with a value worked out by hand, an exact identity (Gauss–Bonnet,
Steiner's formula against independent offset-volume bounds), or the reference
implementation in :mod:`ddg.curvature` on generated meshes
with fixed seeds, and raises ``AssertionError`` with a message that says what differed.
"""

from __future__ import annotations

import numpy as np

from ..curvature import (
    angle_defect,
    boundary_geodesic_curvature,
    curve_curvature,
    mean_curvature_normal,
    offset_volume_bounds,
    steiner_edge_mean_curvature,
)
from ..geometry import enclosed_volume, surface_area
from ..mesh import Topology
from ..shapes import (
    convex_hull_mesh,
    cylinder,
    genus_surface,
    grid,
    icosahedron,
    icosphere,
    tetrahedron,
    torus,
)
from . import exercise
from ._derivation import formula, recognise
from .normals import _call, _close, _height_field, _hinge, _noisy_sphere, cube

__all__: list[str] = []

CHAPTER = "Discrete curvatures"


def _polygon(n, r=1.0, turns=1):
    t = 2 * np.pi * turns * np.arange(n) / n
    return r * np.column_stack([np.cos(t), np.sin(t)])


def _figure_eight(n=200):
    t = 2 * np.pi * np.arange(n) / n
    return np.column_stack([np.sin(t), np.sin(t) * np.cos(t)])


def _star(n=15, seed=0):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = 1 + 0.4 * rng.uniform(-1, 1, n)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def _curve_call(fn, P):
    Pc = P.copy()
    out = np.asarray(fn(Pc), dtype=float)
    if not np.array_equal(Pc, P):
        raise AssertionError("your function modified its input P; work on a copy.")
    if out.shape != (len(P),):
        raise AssertionError(f"expected an array of shape {(len(P),)}, got {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError("the result has NaN or infinite entries.")
    return out


def _dual_lengths(P):
    L = np.linalg.norm(np.roll(P, -1, axis=0) - P, axis=1)
    return 0.5 * (L + np.roll(L, 1))


# --------------------------------------------------------------------------------------
# curve-curvature
# --------------------------------------------------------------------------------------

ex = exercise("curve-curvature", "curvature of a closed polygon: turning angle over dual length",
              CHAPTER)


@ex.add("regular n-gons of radius r, counter-clockwise: κ = (2π/n) / (2 r sin(π/n))",
        hint="the turning angle at every vertex is 2π/n and both adjacent edges have length "
             "2 r sin(π/n); divide by their mean.")
def _(fn):
    for n, r in ((3, 1.0), (8, 2.0), (50, 0.5)):
        want = (2 * np.pi / n) / (2 * r * np.sin(np.pi / n))
        _close(_curve_call(fn, _polygon(n, r))[:, None], np.full((n, 1), want), 1e-12,
               f"curvature of the regular {n}-gon of radius {r}")


@ex.add("the same polygon traversed clockwise has negative curvature",
        hint="use the signed angle atan2(a × b, a · b) between consecutive edges a, b.")
def _(fn):
    P = _polygon(12)[::-1].copy()
    want = -(2 * np.pi / 12) / (2 * np.sin(np.pi / 12))
    _close(_curve_call(fn, P)[:, None], np.full((12, 1), want), 1e-12, "clockwise 12-gon")


@ex.add("total curvature Σ κ_i ℓ_i = 2π × turning number: 2π, 4π (a circle run twice "
        "with a shift), 0 (figure eight)",
        hint="κ_i times the dual length is the turning angle; they must add up exactly.")
def _(fn):
    P2 = _polygon(31, turns=2)   # 31 points on a doubly wound circle
    for P, k in ((_star(), 1), (P2, 2), (_figure_eight(), 0)):
        total = float((_curve_call(fn, P) * _dual_lengths(P)).sum())
        if not abs(total - 2 * np.pi * k) < 1e-9:
            raise AssertionError(f"total curvature {total:.12f}, expected {2 * np.pi * k:.12f} "
                                 f"(turning number {k}).")


@ex.add("equals ddg.curve_curvature on a random star polygon, scales like 1/s",
        hint="the dual length of vertex i is (|x_i − x_{i−1}| + |x_{i+1} − x_i|) / 2.")
def _(fn):
    P = _star(23, seed=4)
    for s in (1e-3, 1.0, 1e3):
        _close(s * _curve_call(fn, s * P)[:, None], curve_curvature(P)[:, None], 1e-9,
               f"curvature (times s) at scale s = {s:g}")


# --------------------------------------------------------------------------------------
# angle-defect
# --------------------------------------------------------------------------------------

ex = exercise("angle-defect", "the angle defect 2π − Σθ (integrated Gaussian curvature)", CHAPTER)


@ex.add("cube corners: π/2 for every splitting of the faces",
        hint="three right angles meet at a corner: 2π − 3π/2.")
def _(fn):
    for splits in ((0,) * 6, (1, 0, 1, 0, 1, 1)):
        V, F = cube(splits)
        _close(_call(fn, V, F, (8,))[:, None], np.full((8, 1), np.pi / 2), 1e-12,
               f"angle defect of the cube {splits}")


@ex.add("regular tetrahedron: π at every vertex; icosahedron: π/3",
        hint="sum the corner angles of the faces at each vertex with np.bincount.")
def _(fn):
    V, F = tetrahedron()
    _close(_call(fn, V, F, (4,))[:, None], np.full((4, 1), np.pi), 1e-12, "tetrahedron")
    V, F = icosahedron()
    _close(_call(fn, V, F, (12,))[:, None], np.full((12, 1), np.pi / 3), 1e-12, "icosahedron")


@ex.add("discrete Gauss–Bonnet: Σ Ω = 2πχ exactly on a torus (0) and genus-2 surface (−4π)",
        hint="the identity holds to rounding error on any closed mesh.")
def _(fn):
    for (V, F), chi in ((torus(1, 0.4, 16, 8, diagonal="random", seed=1), 0),
                        (genus_surface(2, 1), -2), (_noisy_sphere(2), 2)):
        total = float(_call(fn, V, F, (len(V),)).sum())
        if not abs(total - 2 * np.pi * chi) < 1e-9:
            raise AssertionError(f"Σ angle defect = {total:.12f}, expected 2πχ = {2 * np.pi * chi:.12f}.")


@ex.add("equals ddg.angle_defect on a noisy sphere and an open height field",
        hint="compute angles with atan2(|a × b|, a · b); at boundary vertices the value is "
             "still 2π − Σθ (not a curvature).")
def _(fn):
    for V, F in (_noisy_sphere(5), _height_field(6)):
        _close(_call(fn, V, F, (len(V),))[:, None], angle_defect(V, F)[:, None], 1e-12,
               "angle defect")


# --------------------------------------------------------------------------------------
# gauss-bonnet-boundary
# --------------------------------------------------------------------------------------

ex = exercise("gauss-bonnet-boundary", "geodesic curvature of the boundary: π − Σθ", CHAPTER)


@ex.add("a flat square grid: π/2 at the four corners, 0 at the other boundary vertices and inside",
        hint="k_g(v) = π − Σθ at boundary vertices, 0 at interior vertices.")
def _(fn):
    V, F = grid(4, 3, size=(2.0, 1.0))
    k = _call(fn, V, F, (len(V),))
    corner = np.isclose(V[:, 0], 0) | np.isclose(V[:, 0], 2)
    corner &= np.isclose(V[:, 1], 0) | np.isclose(V[:, 1], 1)
    _close(k[:, None], np.where(corner, np.pi / 2, 0.0)[:, None], 1e-12, "geodesic curvature")


@ex.add("a fan of n triangles (a flat regular n-gon): 2π/n at every rim vertex",
        hint="the boundary of a convex polygon turns by its exterior angle at each vertex.")
def _(fn):
    n = 7
    V = np.vstack([[0.0, 0, 0], np.column_stack([_polygon(n), np.zeros(n)])])
    F = np.array([[0, 1 + i, 1 + (i + 1) % n] for i in range(n)])
    want = np.r_[0.0, np.full(n, 2 * np.pi / n)]
    _close(_call(fn, V, F, (n + 1,))[:, None], want[:, None], 1e-12, "geodesic curvature")


@ex.add("Gauss–Bonnet with boundary: Σ_interior Ω + Σ_boundary k_g = 2πχ on a cylinder (0), "
        "a height field (2π) and a hemisphere-like cap (2π)",
        hint="only boundary vertices get π − Σθ; the angle defect covers the interior.")
def _(fn):
    V, F = icosphere(2)
    keep = (V[F][:, :, 2] > -0.2).all(axis=1)
    Fc = F[keep]
    used = np.unique(Fc)
    idx = np.full(len(V), -1)
    idx[used] = np.arange(len(used))
    cap = (V[used], idx[Fc])
    for (V, F), chi in ((cylinder(12, 4, diagonal="random", seed=3), 0), (_height_field(7), 1),
                        (cap, 1)):
        topo = Topology(F, len(V))
        k = _call(fn, V, F, (len(V),))
        total = float(angle_defect(V, F)[~topo.is_boundary_vertex].sum() + k.sum())
        if not abs(total - 2 * np.pi * chi) < 1e-9:
            raise AssertionError(f"Σ Ω (interior) + Σ k_g = {total:.12f}, expected 2πχ = "
                                 f"{2 * np.pi * chi:.12f}.")


@ex.add("equals ddg.boundary_geodesic_curvature on an open cylinder and a height field",
        hint="use Topology(F).is_boundary_vertex to tell boundary vertices apart.")
def _(fn):
    for V, F in (cylinder(10, 3, diagonal="alternating"), _height_field(8)):
        _close(_call(fn, V, F, (len(V),))[:, None], boundary_geodesic_curvature(V, F)[:, None],
               1e-12, "geodesic curvature")


# --------------------------------------------------------------------------------------
# mean-curvature-normal
# --------------------------------------------------------------------------------------

ex = exercise("mean-curvature-normal", "mean curvature normal Hn = −½ M⁻¹ L_w x", CHAPTER)


@ex.add("sphere of radius 2 (icosphere(3)): Hn · n = 1/2 at every vertex",
        hint="Hn_i = 1/(4 A_i) Σ_j (cot α_ij + cot β_ij)(x_i − x_j) with the mixed area A_i; "
             "it points outward on a convex surface.")
def _(fn):
    V, F = icosphere(3, radius=2.0)
    Hn = _call(fn, V, F, (len(V), 3))
    normal = np.einsum("vi,vi->v", Hn, V / 2)
    _close(normal[:, None], np.full((len(V), 1), 0.5), 1e-10, "normal part of Hn")


@ex.add("a flat jittered grid: Hn = 0 at interior vertices",
        hint="the cotan Laplacian of a linear function vanishes at interior vertices.")
def _(fn):
    V, F = grid(6, 6, kind="jittered", seed=2)
    inner = ~Topology(F).is_boundary_vertex
    Hn = _call(fn, V, F, (len(V), 3))
    _close(Hn[inner], np.zeros((int(inner.sum()), 3)), 1e-10, "Hn at interior vertices")


@ex.add("scales like 1/s (icosphere scaled by 1e-3 and 1e3)",
        hint="cotangents are scale invariant, areas scale like s².")
def _(fn):
    V, F = icosphere(2)
    base = _call(fn, V, F, (len(V), 3))
    for s in (1e-3, 1e3):
        _close(s * _call(fn, s * V, F, (len(V), 3)), base, 1e-9, f"s · Hn at scale {s:g}")


@ex.add("equals ddg.mean_curvature_normal on a noisy sphere, a random torus and a height field",
        hint="use the mixed areas of the chapter 'Normals and local averaging'; at boundary "
             "vertices just use the one cotangent of each boundary edge.")
def _(fn):
    for V, F in (_noisy_sphere(4), torus(1, 0.4, 16, 8, diagonal="random", seed=6), _height_field(9)):
        _close(_call(fn, V, F, (len(V), 3)), mean_curvature_normal(V, F), 1e-9, "Hn")


# --------------------------------------------------------------------------------------
# edge-mean-curvature
# --------------------------------------------------------------------------------------

ex = exercise("edge-mean-curvature",
              "edge mean curvature ½ φ_e ‖e‖ from the signed dihedral angle (Steiner)", CHAPTER)


def _edge_call(fn, V, F):
    return _call(fn, V, F, (Topology(F, len(V)).n_edges,))


@ex.add("unit cube: π/4 on the 12 cube edges, 0 on the 6 face diagonals",
        hint="½ φ_e ‖e‖ with the signed dihedral angle φ_e (ddg.dihedral_angles(V, F, signed=True)).")
def _(fn):
    V, F = cube()
    topo = Topology(F)
    l = np.linalg.norm(V[topo.edges[:, 1]] - V[topo.edges[:, 0]], axis=1)
    want = np.where(np.isclose(l, 1), np.pi / 4, 0.0)
    _close(_edge_call(fn, V, F)[:, None], want[:, None], 1e-12, "edge mean curvature")


@ex.add("a hinge: negative in a ravine, positive on a ridge, 0 on boundary edges",
        hint="Θ_E − π is the *signed* dihedral angle; boundary edges do not bend.")
def _(fn):
    for h in (0.4, -0.4):
        V, F = _hinge(h)
        topo = Topology(F)
        want = np.zeros(topo.n_edges)
        want[topo.interior_edges] = -np.sign(h) * 2 * np.arctan(abs(h)) * 0.5 * 1.0
        _close(_edge_call(fn, V, F)[:, None], want[:, None], 1e-12, f"hinge with h = {h}")


@ex.add("Steiner: vol + ε·area + ε²·Σ H_E + 4πε³/3 lies within independent bounds of the "
        "ε-offset volume of a random convex polytope",
        hint="the wedge of the offset over an edge has volume ½ φ_e ε² ‖e‖.")
def _(fn):
    V, F = convex_hull_mesh(np.random.default_rng(11).normal(size=(30, 3)))
    eps = 0.4
    lo, hi = offset_volume_bounds(V, F, eps, subdivisions=4)
    est = (enclosed_volume(V, F) + eps * surface_area(V, F)
           + eps**2 * float(_edge_call(fn, V, F).sum()) + 4 / 3 * np.pi * eps**3)
    if not lo <= est <= hi:
        raise AssertionError(f"Steiner's formula with your edge terms gives {est:.6f}, but the "
                             f"offset volume lies in [{lo:.6f}, {hi:.6f}].")


@ex.add("equals ddg.steiner_edge_mean_curvature on a genus-2 surface and a height field",
        hint="order the result like Topology(F).edges.")
def _(fn):
    for V, F in (genus_surface(2, 1), _height_field(10)):
        _close(_edge_call(fn, V, F)[:, None], steiner_edge_mean_curvature(V, F)[:, None], 1e-12,
               "edge mean curvature")


# --------------------------------------------------------------------------------------
# derivation exercises: the reader enters a derived formula (function or sympy expression)
# --------------------------------------------------------------------------------------

def _values(answer, names, *args):
    out = np.asarray(formula(answer, names)(*args), dtype=float)
    if out.shape != np.shape(args[0]):
        out = np.broadcast_to(out, np.shape(args[0])) if out.ndim == 0 else out
    if out.shape != np.shape(args[0]):
        raise AssertionError(f"expected one value per input, shape {np.shape(args[0])}, "
                             f"got {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError("your formula gives NaN or infinite values.")
    return out


def _diagnose(got, want, wrong_forms):
    """AssertionError naming the step when ``got`` matches a typical wrong formula."""
    recognise(got, want, wrong_forms, "your formula", rtol=1e-10, atol=1e-10)


# gauss-bonnet-sum ---------------------------------------------------------------------

ex = exercise("gauss-bonnet-sum",
              "derivation: Σ over all vertices of 2π − Σθ as a function of χ and the number of "
              "boundary vertices", CHAPTER)

_GB_ARGS = ("chi", "n_b")


def _gb_wrong_forms(chi, n_b):
    return [
        (2 * np.pi * chi, "this is the closed-surface result: the boundary term is missing. "
         "Redo the count with 3F = 2E − E_∂ (a boundary edge has one face) and E_∂ = n_b "
         "(a boundary made of loops has as many edges as vertices)."),
        (2 * np.pi * chi - np.pi * n_b, "the boundary term has the wrong sign: the defect "
         "2π − Σθ of a flat boundary vertex is π (its angles add up to π), so each boundary "
         "vertex adds +π."),
        (2 * np.pi * chi + 2 * np.pi * n_b, "each boundary vertex adds π, not 2π: check "
         "πF = 2πE − 2πF − π n_b, from 3F = 2E − n_b."),
        (2 * np.pi * chi + 0.5 * np.pi * n_b, "a factor ½ too small in the boundary term: "
         "solve 3F = 2E − n_b for πF (πF = 2πE − 2πF − π n_b)."),
        (np.pi * chi + np.pi * n_b, "a factor 2 is missing in front of χ: Σ_v 2π = 2πV and "
         "Σ_v Σθ = πF."),
    ]


@ex.add("random χ and numbers of boundary vertices: equals 2πχ + π n_b",
        hint="sum 2π − Σθ over all vertices: 2πV − πF; eliminate F with 3F = 2E − n_b.")
def _(answer):
    rng = np.random.default_rng(5)
    chi = rng.integers(-6, 3, 40).astype(float)
    n_b = rng.integers(0, 60, 40).astype(float)
    got = _values(answer, _GB_ARGS, chi, n_b)
    _diagnose(got, 2 * np.pi * chi + np.pi * n_b, _gb_wrong_forms(chi, n_b))


def _gb_meshes():
    V, F = icosphere(2)
    keep = (V[F][:, :, 2] > -0.2).all(axis=1)
    used, Fc = np.unique(F[keep], return_inverse=True)
    return {"a spherical cap (a disk)": (V[used], Fc.reshape(-1, 3)),
            "an open cylinder": cylinder(12, 3, diagonal="random", seed=4),
            "a height field": _height_field(6),
            "a torus (closed)": torus(1, 0.4, 12, 6)}


@ex.add("on meshes: equals ddg.angle_defect(V, F).sum() on a spherical cap, an open cylinder, "
        "a height field and a torus",
        hint="on a closed mesh n_b = 0; on an open one every boundary vertex counts.")
def _(answer):
    for name, (V, F) in _gb_meshes().items():
        topo = Topology(F)
        chi = np.array([float(topo.euler_characteristic)])
        n_b = np.array([float(topo.is_boundary_vertex.sum())])
        got = _values(answer, _GB_ARGS, chi, n_b)
        want = np.array([angle_defect(V, F).sum()])
        try:
            _diagnose(got, want, _gb_wrong_forms(chi, n_b))
        except AssertionError as err:
            raise AssertionError(f"on {name} (χ = {chi[0]:.0f}, n_b = {n_b[0]:.0f}): {err}") from None


@ex.add("flat fans over regular n-gons (χ = 1, n_b = n = 3, …, 12): the centre has defect 0, "
        "each rim vertex π + 2π/n",
        hint="a boundary vertex's 2π − Σθ is its geodesic curvature π − Σθ plus π.")
def _(answer):
    n_b = np.arange(3, 13, dtype=float)
    chi = np.ones_like(n_b)
    got = _values(answer, _GB_ARGS, chi, n_b)
    want = []
    for n in range(3, 13):
        t = 2 * np.pi * np.arange(n) / n
        V = np.vstack([[0.0, 0, 0], np.column_stack([np.cos(t), np.sin(t), np.zeros(n)])])
        k = np.arange(n)
        F = np.column_stack([np.zeros(n, int), 1 + k, 1 + (k + 1) % n])
        want.append(angle_defect(V, F).sum())
    _diagnose(got, np.array(want), _gb_wrong_forms(chi, n_b))


# cone-angle-defect --------------------------------------------------------------------

ex = exercise("cone-angle-defect",
              "derivation: the angle defect of the apex of a cone of half-opening angle α",
              CHAPTER)


def _cone_wrong_forms(alpha):
    return [
        (2 * np.pi * (1 - np.cos(alpha)), "sine and cosine are swapped: unroll the cone; its "
         "base circle has radius s·sin α for the slant length s (α is measured from the "
         "axis), so the sector angle is 2π sin α."),
        (2 * np.pi * np.sin(alpha), "this is the angle sum Σθ at the apex (the unrolled "
         "sector); the defect is 2π minus it."),
        (np.pi * (1 - np.sin(alpha)), "a factor 2 is missing: the defect is 2π − (sector "
         "angle), and the sector angle is 2π sin α."),
        (2 * np.pi * (1 - np.sin(2 * alpha)), "α is the half-opening angle (axis to side); "
         "2α is the full opening angle."),
        (-2 * np.pi * (1 - np.sin(alpha)), "wrong sign: a cone point is positively curved, "
         "its angles add up to less than 2π."),
    ]


@ex.add("random half-opening angles α ∈ (0, π/2): equals 2π(1 − sin α)",
        hint="unroll the cone into a sector of radius s (the slant length); its arc is the "
             "base circle, of length 2π s sin α.")
def _(answer):
    alpha = np.random.default_rng(8).uniform(0.05, 1.5, 50)
    _diagnose(_values(answer, ("alpha",), alpha), 2 * np.pi * (1 - np.sin(alpha)),
              _cone_wrong_forms(alpha))


def _pyramid(n, alpha):
    """A right pyramid with a regular n-gon base inscribed in the circle of a cone of
    half-opening angle alpha (apex at the origin, slant length 1), with its base fan."""
    t = 2 * np.pi * np.arange(n) / n
    rim = np.column_stack([np.sin(alpha) * np.cos(t), np.sin(alpha) * np.sin(t),
                           np.full(n, -np.cos(alpha))])
    V = np.vstack([[0.0, 0, 0], rim, [0, 0, -np.cos(alpha)]])
    k = np.arange(n)
    F = np.vstack([np.column_stack([np.zeros(n, int), 1 + (k + 1) % n, 1 + k]),
                   np.column_stack([np.full(n, n + 1), 1 + k, 1 + (k + 1) % n])])
    return V, F


@ex.add("the apex of pyramids over regular n-gons inscribed in the cone: the defect "
        "converges to your value (n = 400, 800, 1600), with an error falling like 1/n²",
        hint="the pyramid's apex angles add up to 2n·arcsin(sin α · sin(π/n)), which "
             "tends to the sector angle 2π sin α.")
def _(answer):
    for alpha in (0.3, 0.9, 1.3):
        got = float(_values(answer, ("alpha",), np.array([alpha]))[0])
        errs = []
        for n in (400, 800, 1600):
            V, F = _pyramid(n, alpha)
            errs.append(abs(angle_defect(V, F)[0] - got))
        if not (errs[-1] < 1e-5 and errs[0] / errs[1] > 3.5):
            _diagnose(np.array([got]), np.array([got + 1.0]),      # name the step if known
                      [(f[0], f"for α = {alpha} the pyramids disagree: {f[1]}")
                       for f in _cone_wrong_forms(np.array([alpha]))])
            raise AssertionError(f"for α = {alpha}: the pyramid apex defects differ from your "
                                 f"value by {errs[0]:.2e}, {errs[1]:.2e}, {errs[2]:.2e} "
                                 f"(n = 400, 800, 1600), which does not fall like 1/n².")


@ex.add("limits: 0 for a flat cone (α = π/2) and 2π for a needle (α → 0)",
        hint="at α = π/2 the cone is a plane; at α → 0 the unrolled sector closes up.")
def _(answer):
    got = _values(answer, ("alpha",), np.array([np.pi / 2, 1e-9]))
    if not (abs(got[0]) < 1e-9 and abs(got[1] - 2 * np.pi) < 1e-6):
        raise AssertionError(f"your formula gives {got[0]:.6g} at α = π/2 and {got[1]:.6g} at "
                             f"α → 0; a plane has no defect and a needle the whole 2π.")
