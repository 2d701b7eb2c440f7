"""Exercises of the chapter "Smooth surfaces".

================================  ==============================================================
name                              the reader implements
================================  ==============================================================
``first-fundamental-form``        ``fn(x, u, v) -> (k, 2, 2)`` the matrix ``g = Dxᵀ Dx`` of a
                                  parametrization ``x(u, v)`` given as a NumPy function
``shape-operator``                ``fn(x, u, v) -> (k, 2, 2)`` ``S = g⁻¹ h`` with
                                  ``h_ij = -<n, ∂_ij x>``, ``n = x_u × x_v / |x_u × x_v|``
``principal-curvatures-from-g-h`` ``fn(g, h) -> (k, 2)`` the eigenvalues ``κ1 <= κ2`` of
                                  ``g⁻¹ h``
``normal-curvature``              ``fn(g, h, w) -> (k,)`` ``κ_n(w) = wᵀ h w / wᵀ g w``
``surface-area-by-quadrature``    ``fn(x, domain, n) -> float`` the area
                                  ``∬ sqrt(det g) du dv``
``graph-gaussian-curvature``      derivation: ``K`` of the graph ``z = f(x, y)`` as a formula in
                                  ``f_x, f_y, f_xx, f_xy, f_yy``
``graph-mean-curvature``          derivation: ``H`` of the graph (normal ``x_u × x_v``, the
                                  book's ``H = tr(S) / 2``) in the same five names
``cap-geodesic-curvature``        derivation: the geodesic curvature ``k_g(alpha, rho)`` of the
                                  circle of polar angle ``alpha`` on the sphere of radius ``rho``
================================  ==============================================================

The derivation exercises take a formula: a function of the named arguments or a sympy
expression in symbols with those names (see :mod:`ddg.exercises.laplace`); typical wrong
formulas get a message naming the step that went wrong.

A parametrization ``x`` is a function of two arrays ``u, v`` of one shape ``s`` returning the
points, shape ``s + (3,)``. The references are the exact fields of :mod:`ddg.surfaces`
(evaluated by :func:`ddg.surfaces.surface_fields`) at random parameters with fixed seeds,
and closed-form areas.
"""

from __future__ import annotations

import numpy as np

from .. import surfaces as _surfaces
from ..surfaces import surface_fields
from . import exercise
from ._calls import call_on_copies
from ._derivation import formula, recognise

__all__ = ["ellipsoid_area"]

CHAPTER = "Smooth surfaces"

_SURF: dict = {}


def _surface(name):
    """The reference surfaces, built once (sympy) and reused by every check."""
    if name not in _SURF:
        make = {
            "sphere2": lambda: _surfaces.parametric_sphere(2.0, simplify=False),
            "torus": lambda: _surfaces.parametric_torus(1.0, 0.4, simplify=False),
            "ellipsoid": lambda: _surfaces.parametric_ellipsoid(1.0, 0.8, 0.6),
            "cylinder": lambda: _surfaces.parametric_cylinder(0.5, simplify=False),
            "saddle": lambda: _surfaces.parametric_saddle(0.8, simplify=False),
            "catenoid": lambda: _surfaces.parametric_catenoid(simplify=False),
            "helicoid": lambda: _surfaces.parametric_helicoid(simplify=False),
        }[name]
        _SURF[name] = make()
    return _SURF[name]


def _x(s):
    """The parametrization of a reference surface as a NumPy function (what readers get)."""
    return lambda u, v: s.point(u, v)


def _params(s, k=12, seed=0):
    (u0, u1), (v0, v1) = s.domain
    rng = np.random.default_rng(seed)
    du, dv = 0.1 * (u1 - u0), 0.1 * (v1 - v0)
    return rng.uniform(u0 + du, u1 - du, k), rng.uniform(v0 + dv, v1 - dv, k)


def _call(fn, args, shape, what="the result"):
    out = np.asarray(call_on_copies(fn, *args), dtype=float)
    if out.shape != shape:
        raise AssertionError(f"expected {what} of shape {shape}, got {out.shape}.")
    if not np.isfinite(out).all():
        raise AssertionError(f"{what} has NaN or infinite entries.")
    return out


def _close(got, want, tol, what, rel=True):
    scale = max(1.0, float(np.abs(want).max())) if rel else 1.0
    err = np.abs(got - want)
    if not err.max() <= tol * scale:
        k = int(np.unravel_index(np.argmax(err), err.shape)[0])
        raise AssertionError(f"{what}: entry {k} is {np.round(got[k], 6).tolist()}, expected "
                             f"{np.round(want[k], 6).tolist()} (max error {err.max():.2e}, "
                             f"tolerance {tol * scale:.0e}).")


def ellipsoid_area(a: float, b: float, c: float) -> float:
    r"""Surface area of the ellipsoid with semi-axes ``a, b, c`` (Legendre's formula).

    With :math:`a \ge b \ge c`, :math:`\cos\varphi = c/a` and
    :math:`m = a^2(b^2 - c^2) / (b^2(a^2 - c^2))`,

    .. math::

        A = 2\pi c^2 + \frac{2\pi ab}{\sin\varphi}
            \bigl(E(\varphi, m)\sin^2\varphi + F(\varphi, m)\cos^2\varphi\bigr)

    with the incomplete elliptic integrals :math:`F, E` of the first and second kind.

    Examples
    --------
    >>> round(ellipsoid_area(1, 1, 1 - 1e-12) / (4 * np.pi), 9)
    1.0
    """
    from scipy.special import ellipeinc, ellipkinc

    a, b, c = sorted((float(a), float(b), float(c)), reverse=True)
    if not c > 0:
        raise ValueError("the semi-axes must be positive")
    if a - c < 1e-9 * a:
        return 4 * np.pi * a**2
    phi = np.arccos(c / a)
    m = a**2 * (b**2 - c**2) / (b**2 * (a**2 - c**2))
    return float(2 * np.pi * c**2 + 2 * np.pi * a * b / np.sin(phi)
                 * (ellipeinc(phi, m) * np.sin(phi) ** 2 + ellipkinc(phi, m) * np.cos(phi) ** 2))


# --------------------------------------------------------------------------------------
# first-fundamental-form
# --------------------------------------------------------------------------------------

ex = exercise("first-fundamental-form", "the first fundamental form g = Dxᵀ Dx of a "
              "parametrization, by finite differences", CHAPTER)


@ex.add("an affine plane x = p + u a + v b has g = [[a·a, a·b], [a·b, b·b]] everywhere",
        hint="g_ij = <∂_i x, ∂_j x>; approximate ∂_u x by (x(u + t, v) - x(u - t, v)) / (2t).")
def _(fn):
    p, a, b = np.array([1.0, -2, 0.5]), np.array([1.0, 2, 0]), np.array([0.5, -1, 3])
    x = lambda u, v: p + np.asarray(u)[..., None] * a + np.asarray(v)[..., None] * b  # noqa
    u, v = np.array([0.0, 0.3, -2.0]), np.array([0.0, 1.0, 5.0])
    want = np.broadcast_to(np.array([[a @ a, a @ b], [a @ b, b @ b]]), (3, 2, 2))
    _close(_call(fn, (x, u, v), (3, 2, 2), "g"), want, 1e-6, "g of the affine plane")


@ex.add("sphere of radius 2: g = diag(4 sin² v, 4) at 12 random points",
        hint="return one 2x2 matrix per point, shape (k, 2, 2), and keep the off-diagonal entry "
             "g_12 = g_21 = <x_u, x_v>.")
def _(fn):
    s = _surface("sphere2")
    u, v = _params(s)
    want = np.zeros((len(u), 2, 2))
    want[:, 0, 0], want[:, 1, 1] = 4 * np.sin(v) ** 2, 4.0
    _close(_call(fn, (_x(s), u, v), (len(u), 2, 2), "g"), want, 1e-6, "g of the sphere")


@ex.add("non-orthogonal coordinates: the ellipsoid and the saddle (g_12 ≠ 0)",
        hint="g is symmetric but not diagonal in general: g_12 = <x_u, x_v>.")
def _(fn):
    for name in ("ellipsoid", "saddle"):
        s = _surface(name)
        u, v = _params(s, seed=1)
        want = surface_fields(s, u, v)["g"]
        assert np.abs(want[:, 0, 1]).max() > 0.05
        _close(_call(fn, (_x(s), u, v), (len(u), 2, 2), "g"), want, 1e-6, f"g of the {name}")


@ex.add("scaling the surface by 10 multiplies g by 100 (torus)",
        hint="use central differences with a step of about 1e-5 times the parameter scale; "
             "g is quadratic in x.")
def _(fn):
    s = _surface("torus")
    u, v = _params(s, seed=2)
    want = surface_fields(s, u, v)["g"]
    x10 = lambda u, v: 10 * s.point(u, v)  # noqa: E731
    _close(_call(fn, (_x(s), u, v), (len(u), 2, 2), "g"), want, 1e-6, "g of the torus")
    _close(_call(fn, (x10, u, v), (len(u), 2, 2), "g"), 100 * want, 1e-6,
           "g of the torus scaled by 10")


# --------------------------------------------------------------------------------------
# shape-operator
# --------------------------------------------------------------------------------------

ex = exercise("shape-operator", "the shape operator S = g⁻¹h from a parametrization", CHAPTER)


@ex.add("sphere of radius 2 with its outward normal: S = I / 2",
        hint="n = x_u × x_v / |x_u × x_v|, h_ij = -<n, ∂_ij x>, S = g⁻¹ h (np.linalg.solve(g, h)).")
def _(fn):
    s = _surface("sphere2")
    u, v = _params(s)
    want = np.broadcast_to(np.eye(2) / 2, (len(u), 2, 2))
    _close(_call(fn, (_x(s), u, v), (len(u), 2, 2), "S"), want, 1e-5, "S of the sphere")


@ex.add("cylinder of radius 1/2, x = (r cos u, r sin u, v): S = diag(2, 0)",
        hint="the sign of h comes from the minus sign in h_ij = -<n, ∂_ij x> and from the "
             "order x_u × x_v; the normal (cos u, sin u, 0) points outward.")
def _(fn):
    s = _surface("cylinder")
    u, v = _params(s, seed=3)
    want = np.broadcast_to(np.diag([2.0, 0.0]), (len(u), 2, 2))
    _close(_call(fn, (_x(s), u, v), (len(u), 2, 2), "S"), want, 1e-5, "S of the cylinder")


@ex.add("ellipsoid: S is not symmetric, g S is (S = g⁻¹ h, not h g⁻¹)",
        hint="S_p V_i = Σ_k s_ki V_k gives h = Sᵀ g, hence S = g⁻¹ h; its transpose h g⁻¹ is "
             "a different matrix when g is not a multiple of the identity.")
def _(fn):
    s = _surface("ellipsoid")
    u, v = _params(s, seed=4)
    want = surface_fields(s, u, v)["S"]
    assert np.abs(want[:, 0, 1] - want[:, 1, 0]).max() > 0.05
    _close(_call(fn, (_x(s), u, v), (len(u), 2, 2), "S"), want, 1e-5, "S of the ellipsoid")


@ex.add("torus, saddle and helicoid: S equals the exact shape operator, det S = K",
        hint="second differences: ∂_uu x ≈ (x(u+t) - 2x(u) + x(u-t)) / t², with t ≈ 1e-4; "
             "∂_uv x from the four points (u ± t, v ± t).")
def _(fn):
    for name in ("torus", "saddle", "helicoid"):
        s = _surface(name)
        u, v = _params(s, seed=5)
        f = surface_fields(s, u, v)
        S = _call(fn, (_x(s), u, v), (len(u), 2, 2), "S")
        _close(S, f["S"], 1e-5, f"S of the {name}")
        _close(np.linalg.det(S)[:, None], f["K"][:, None], 1e-5, f"det S = K on the {name}")


# --------------------------------------------------------------------------------------
# principal-curvatures-from-g-h
# --------------------------------------------------------------------------------------

ex = exercise("principal-curvatures-from-g-h", "principal curvatures κ1 ≤ κ2 from the two "
              "fundamental forms", CHAPTER)


def _spd_pairs(k=50, seed=0):
    """Random symmetric positive definite g and symmetric h, shape (k, 2, 2) each."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((k, 2, 2))
    g = A @ np.swapaxes(A, 1, 2) + 0.1 * np.eye(2)
    B = rng.standard_normal((k, 2, 2))
    return g, B + np.swapaxes(B, 1, 2)


def _ref_kappa(g, h):
    k = np.linalg.eigvals(np.linalg.solve(g, h)).real
    return np.sort(k, axis=1)


@ex.add("g = I: the eigenvalues of h, sorted so that κ1 ≤ κ2",
        hint="return an array of shape (k, 2) with column 0 the smaller eigenvalue.")
def _(fn):
    g = np.broadcast_to(np.eye(2), (3, 2, 2)).copy()
    h = np.array([[[3.0, 0], [0, -1]], [[1.0, 2], [2, 1]], [[-2.0, 0], [0, -2]]])
    want = np.array([[-1.0, 3], [-1, 3], [-2, -2]])
    _close(_call(fn, (g, h), (3, 2), "κ"), want, 1e-12, "principal curvatures")


@ex.add("sphere of radius 2 in spherical coordinates: g = diag(4 sin² v, 4), h = g / 2 "
        "→ κ1 = κ2 = 1/2 (not the eigenvalues of h)",
        hint="the principal curvatures are the eigenvalues of S = g⁻¹ h, i.e. the solutions "
             "of det(h - κ g) = 0, not the eigenvalues of h.")
def _(fn):
    v = np.linspace(0.3, 2.8, 6)
    g = np.zeros((6, 2, 2))
    g[:, 0, 0], g[:, 1, 1] = 4 * np.sin(v) ** 2, 4.0
    _close(_call(fn, (g, g / 2), (6, 2), "κ"), np.full((6, 2), 0.5), 1e-12,
           "principal curvatures")


@ex.add("50 random pairs (g symmetric positive definite, h symmetric): eigenvalues of g⁻¹h, "
        "κ1 κ2 = det h / det g, κ1 + κ2 = tr(g⁻¹h)",
        hint="g⁻¹h is self-adjoint w.r.t. g, so its eigenvalues are real: take the real part "
             "of np.linalg.eigvals(np.linalg.solve(g, h)), or use scipy.linalg.eigh(h, g).")
def _(fn):
    g, h = _spd_pairs()
    k = _call(fn, (g, h), (len(g), 2), "κ")
    _close(k, _ref_kappa(g, h), 1e-9, "principal curvatures")
    _close((k[:, 0] * k[:, 1])[:, None], (np.linalg.det(h) / np.linalg.det(g))[:, None], 1e-9,
           "κ1 κ2 against det h / det g")


@ex.add("independent of the coordinates: g → Aᵀ g A, h → Aᵀ h A gives the same κ",
        hint="a change of parameters changes g and h but not the eigenvalues of g⁻¹ h.")
def _(fn):
    g, h = _spd_pairs(seed=1)
    A = np.random.default_rng(2).standard_normal((len(g), 2, 2)) + 2 * np.eye(2)
    At = np.swapaxes(A, 1, 2)
    k0 = _call(fn, (g, h), (len(g), 2), "κ")
    k1 = _call(fn, (At @ g @ A, At @ h @ A), (len(g), 2), "κ")
    _close(k1, k0, 1e-8, "principal curvatures after a change of coordinates")


@ex.add("the exact principal curvatures of the torus and the ellipsoid",
        hint="torus: κ = cos v / (R + r cos v) and 1/r.")
def _(fn):
    for name in ("torus", "ellipsoid"):
        s = _surface(name)
        f = surface_fields(s, *_params(s, seed=6))
        _close(_call(fn, (f["g"], f["h"]), (len(f["g"]), 2), "κ"),
               np.stack([f["k1"], f["k2"]], 1), 1e-10, f"principal curvatures of the {name}")


# --------------------------------------------------------------------------------------
# normal-curvature
# --------------------------------------------------------------------------------------

ex = exercise("normal-curvature", "the normal curvature κ_n(w) = h(w, w) / g(w, w)", CHAPTER)


@ex.add("g = I, h = diag(κ1, κ2): Euler's formula κ_n = κ1 cos²φ + κ2 sin²φ",
        hint="κ_n(w) = wᵀ h w / wᵀ g w for the coordinate vector w; one value per row of w.")
def _(fn):
    phi = np.linspace(0, np.pi, 13)
    w = np.stack([np.cos(phi), np.sin(phi)], 1)
    g = np.broadcast_to(np.eye(2), (13, 2, 2)).copy()
    h = np.broadcast_to(np.diag([-1.0, 2.0]), (13, 2, 2)).copy()
    want = -np.cos(phi) ** 2 + 2 * np.sin(phi) ** 2
    _close(_call(fn, (g, h, w), (13,), "κ_n")[:, None], want[:, None], 1e-12, "κ_n")


@ex.add("depends only on the direction: κ_n(λ w) = κ_n(w) for λ = 1e-3, -2, 1e3",
        hint="divide by g(w, w) = wᵀ g w, not by |w|² and not by 1.")
def _(fn):
    g, h = _spd_pairs(20, seed=3)
    w = np.random.default_rng(4).standard_normal((20, 2))
    k0 = _call(fn, (g, h, w), (20,), "κ_n")
    for lam in (1e-3, -2.0, 1e3):
        _close(_call(fn, (g, h, lam * w), (20,), "κ_n")[:, None], k0[:, None], 1e-10,
               f"κ_n(λw) for λ = {lam:g}")


@ex.add("non-orthonormal coordinates (ellipsoid, torus): values against wᵀhw / wᵀgw and the "
        "extremes over directions are κ1 and κ2",
        hint="with g ≠ I the coordinate vector w = (w1, w2) stands for the tangent vector "
             "w1 x_u + w2 x_v, whose squared length is wᵀ g w.")
def _(fn):
    for name in ("ellipsoid", "torus"):
        s = _surface(name)
        f = surface_fields(s, *_params(s, k=4, seed=7))
        phi = np.linspace(0, np.pi, 721)
        for i in range(4):
            g = np.broadcast_to(f["g"][i], (len(phi), 2, 2)).copy()
            h = np.broadcast_to(f["h"][i], (len(phi), 2, 2)).copy()
            w = np.stack([np.cos(phi), np.sin(phi)], 1)
            kn = _call(fn, (g, h, w), (len(phi),), "κ_n")
            want = np.einsum("si,sij,sj->s", w, h, w) / np.einsum("si,sij,sj->s", w, g, w)
            _close(kn[:, None], want[:, None], 1e-10, f"κ_n on the {name}")
            got = (kn.min(), kn.max())
            if not (abs(got[0] - f["k1"][i]) < 1e-4 and abs(got[1] - f["k2"][i]) < 1e-4):
                raise AssertionError(f"on the {name}, min/max of κ_n over directions are "
                                     f"{got[0]:.6f}, {got[1]:.6f}; expected κ1 = "
                                     f"{f['k1'][i]:.6f}, κ2 = {f['k2'][i]:.6f}.")


# --------------------------------------------------------------------------------------
# surface-area-by-quadrature
# --------------------------------------------------------------------------------------

ex = exercise("surface-area-by-quadrature", "surface area ∬ √det g du dv by quadrature",
              CHAPTER)


def _area(fn, x, domain, n=200):
    out = np.asarray(fn(x, domain, n), dtype=float)
    if out.shape != ():
        raise AssertionError(f"expected one number (the area), got an array of shape {out.shape}.")
    if not np.isfinite(out):
        raise AssertionError("the area is not finite.")
    return float(out)


def _rel(got, want, tol, what):
    if not abs(got - want) <= tol * abs(want):
        raise AssertionError(f"{what}: got {got:.10g}, expected {want:.10g} (relative error "
                             f"{abs(got - want) / abs(want):.1e}, tolerance {tol:.0e}).")


@ex.add("the unit square and a sheared square of area 1 (x = (u + v, v, 0))",
        hint="the area element is √det g = |x_u × x_v|, not |x_u| |x_v|: it accounts for the "
             "angle between x_u and x_v.")
def _(fn):
    sq = lambda u, v: np.stack([u, v, 0 * u], -1)  # noqa: E731
    sh = lambda u, v: np.stack([u + v, v, 0 * u], -1)  # noqa: E731
    _rel(_area(fn, sq, ((0, 1), (0, 1)), 20), 1.0, 1e-8, "area of the unit square")
    _rel(_area(fn, sh, ((0, 1), (0, 1)), 20), 1.0, 1e-8, "area of the sheared square")


@ex.add("sphere of radius 2 (16π) and torus R = 1, r = 0.4 (4π² R r) with n = 200",
        hint="integrate √det g over the domain with a midpoint (or Gauss) rule on n × n cells; "
             "the midpoint rule never evaluates at the poles v = 0, π.")
def _(fn):
    _rel(_area(fn, _x(_surface("sphere2")), ((0, 2 * np.pi), (0, np.pi))), 16 * np.pi, 1e-4,
         "area of the sphere of radius 2")
    _rel(_area(fn, _x(_surface("torus")), ((0, 2 * np.pi), (0, 2 * np.pi))),
         4 * np.pi**2 * 0.4, 1e-4, "area of the torus")


@ex.add("ellipsoid (1, 0.8, 0.6): Legendre's elliptic-integral formula",
        hint="the ellipsoid's coordinate lines are not orthogonal (g_12 ≠ 0).")
def _(fn):
    _rel(_area(fn, _x(_surface("ellipsoid")), ((0, 2 * np.pi), (0, np.pi))),
         ellipsoid_area(1.0, 0.8, 0.6), 1e-4, "area of the ellipsoid")


@ex.add("a catenoid band scaled by 1/1000: the area scales by 1e-6",
        hint="derivatives by finite differences with a step relative to the parameter range "
             "(not to the size of x) keep working at every scale.")
def _(fn):
    s = _surface("catenoid")
    x = lambda u, v: 1e-3 * s.point(u, v)  # noqa: E731
    want = 1e-6 * np.pi * (2 + np.sinh(2.0))     # 2π ∫ cosh² v dv over [-1, 1]
    _rel(_area(fn, x, s.domain), want, 1e-4, "area of the scaled catenoid band")


# --------------------------------------------------------------------------------------
# derivation exercises: curvatures of a graph, geodesic curvature of a circle of latitude
# --------------------------------------------------------------------------------------


_GRAPH_NAMES = ("f_x", "f_y", "f_xx", "f_xy", "f_yy")


def _graph_samples(seed, k=200, critical=False):
    rng = np.random.default_rng(seed)
    d = rng.uniform(-1.5, 1.5, (5, k))
    if critical:
        d[:2] = 0.0
    return d


def _graph_K(fx, fy, fxx, fxy, fyy):
    return (fxx * fyy - fxy**2) / (1 + fx**2 + fy**2) ** 2


def _graph_H(fx, fy, fxx, fxy, fyy):
    return -((1 + fy**2) * fxx - 2 * fx * fy * fxy + (1 + fx**2) * fyy) / (2 * (1 + fx**2 + fy**2) ** 1.5)


def _graph_fields(seed=0):
    """Derivatives of three graphs at random points and their exact K, H (ddg.surfaces.surface_fields)."""
    import sympy

    u, v = sympy.symbols("u v", real=True)
    graphs = [u**2 / 2 + 0.3 * u * v + v**2, 0.8 * (u**2 - v**2) / 2 + 0.2 * u,
              sympy.sin(u) * sympy.cos(0.7 * v) + 0.5 * u * v]
    rng = np.random.default_rng(seed)
    cols, K, H = [], [], []
    for f in graphs:
        s = _surfaces.ParametricSurface((u, v, f), u, v, ((-1, 1), (-1, 1)), (False, False),
                                        "graph", simplify=False)
        uu, vv = rng.uniform(-1, 1, 40), rng.uniform(-1, 1, 40)
        d = [sympy.lambdify((u, v), f.diff(*w), "numpy") for w in ((u,), (v,), (u, u), (u, v), (v, v))]
        cols.append(np.stack([np.broadcast_to(di(uu, vv), uu.shape) for di in d]))
        fields = surface_fields(s, uu, vv)
        K.append(fields["K"])
        H.append(fields["H"])
    return np.concatenate(cols, axis=1), np.concatenate(K), np.concatenate(H)


def _K_candidates(d):
    fx, fy, fxx, fxy, fyy = d
    W2 = 1 + fx**2 + fy**2
    det = fxx * fyy - fxy**2
    return [
        (det, "this is det Hess f, the value at a critical point only: K = det h / det g with "
              "det g = 1 + f_x² + f_y² = W² and h = Hess f / W, so det h = det Hess f / W²."),
        (det / W2, "you divided by det g = W² but not by the W² inside det h: h_ij = f_ij / W "
                  "(n = (−f_x, −f_y, 1) / W), so det h = det Hess f / W²."),
        (det / W2**1.5, "the power of W = √(1 + f_x² + f_y²) is off: K = det h / det g = "
                        "(det Hess f / W²) / W² = det Hess f / W⁴."),
        (-det / W2**2, "wrong sign: det h = det(Hess f)/W² does not depend on the orientation "
                       "of the normal (both entries of h change sign)."),
        ((fxx * fyy + fxy**2) / W2**2, "det Hess f = f_xx f_yy − f_xy², with a minus."),
    ]


def _H_candidates(d):
    fx, fy, fxx, fxy, fyy = d
    W = np.sqrt(1 + fx**2 + fy**2)
    right = _graph_H(fx, fy, fxx, fxy, fyy)
    return [
        (-right, "wrong sign: with n = x_u × x_v / |x_u × x_v| = (−f_x, −f_y, 1) / W (pointing "
                 "up) the second fundamental form is h_ij = −⟨n, ∂_ij x⟩ = −f_ij / W."),
        (2 * right, "this is tr S = κ1 + κ2, lecture 004's H; the book's H is ½ tr S."),
        (-0.5 * (fxx + fyy) + 0 * W, "this is −½ Δf, correct only where ∇f = 0: the metric "
                                     "g = I + ∇f ∇fᵀ enters through S = g⁻¹h."),
        (0.5 * (fxx + fyy) + 0 * W, "this is ½ Δf: the metric g = I + ∇f ∇fᵀ is missing "
                                    "(S = g⁻¹h) and so is the sign of h_ij = −f_ij / W."),
        (-0.5 * (fxx + fyy) / W, "this is ½ tr h, not ½ tr(g⁻¹h): the shape operator is "
                                 "S = g⁻¹h with g⁻¹ = I − ∇f ∇fᵀ / W²."),
        (right * W**2, "the power of W is off: ½ tr(g⁻¹h) with h = −Hess f / W and "
                       "g⁻¹ = (I − ∇f ∇fᵀ / W²) gives W³ in the denominator."),
    ]


# graph-gaussian-curvature ---------------------------------------------------------------

ex = exercise("graph-gaussian-curvature", "derivation: the Gaussian curvature of a graph "
              "z = f(x, y)", CHAPTER)


@ex.add("critical points (f_x = f_y = 0): K = f_xx f_yy − f_xy²",
        hint="at a critical point g = I and h = −Hess f, so K = det h.")
def _(answer):
    d = _graph_samples(31, critical=True)
    got = formula(answer, _GRAPH_NAMES)(*d)
    recognise(got, _graph_K(*d), _K_candidates(d), "K at critical points", atol=1e-9)


@ex.add("200 random values of the five derivatives: K = det h / det g",
        hint="x = (u, v, f): g = I + ∇f ∇fᵀ, det g = 1 + f_x² + f_y², "
             "h_ij = −⟨n, ∂_ij x⟩ with n = (−f_x, −f_y, 1) / √det g.")
def _(answer):
    d = _graph_samples(32)
    got = formula(answer, _GRAPH_NAMES)(*d)
    recognise(got, _graph_K(*d), _K_candidates(d), "K", atol=1e-9)


@ex.add("three graphs (paraboloid, saddle, a sine hill) at random points: the K of "
        "ddg.surfaces.surface_fields",
        hint="your formula is evaluated at the derivatives of each f; it must not use x or y.")
def _(answer):
    d, K, _ = _graph_fields(1)
    got = formula(answer, _GRAPH_NAMES)(*d)
    recognise(got, K, _K_candidates(d), "K of the three graphs", rtol=1e-8, atol=1e-8)


# graph-mean-curvature ---------------------------------------------------------------------

ex = exercise("graph-mean-curvature", "derivation: the mean curvature of a graph z = f(x, y)",
              CHAPTER)


@ex.add("critical points (f_x = f_y = 0): H = −½(f_xx + f_yy) for the upward normal",
        hint="at a critical point g = I, n = (0, 0, 1) and h = −Hess f.")
def _(answer):
    d = _graph_samples(41, critical=True)
    got = formula(answer, _GRAPH_NAMES)(*d)
    recognise(got, _graph_H(*d), _H_candidates(d), "H at critical points", atol=1e-9)


@ex.add("200 random values of the five derivatives: H = ½ tr(g⁻¹h)",
        hint="g⁻¹ = (I − ∇f ∇fᵀ / W²) with W² = 1 + f_x² + f_y² and h = −Hess f / W.")
def _(answer):
    d = _graph_samples(42)
    got = formula(answer, _GRAPH_NAMES)(*d)
    recognise(got, _graph_H(*d), _H_candidates(d), "H", atol=1e-9)


@ex.add("three graphs (paraboloid, saddle, a sine hill) at random points: the H of "
        "ddg.surfaces.surface_fields",
        hint="the book's H = ½(κ1 + κ2) with the normal x_u × x_v / |x_u × x_v|.")
def _(answer):
    d, _, H = _graph_fields(2)
    got = formula(answer, _GRAPH_NAMES)(*d)
    recognise(got, H, _H_candidates(d), "H of the three graphs", rtol=1e-8, atol=1e-8)


# cap-geodesic-curvature -------------------------------------------------------------------

ex = exercise("cap-geodesic-curvature", "derivation: the geodesic curvature of a circle of "
              "latitude on a sphere", CHAPTER)


def _kg_candidates(alpha, rho):
    return [
        (1 / (rho * np.sin(alpha)), "this is the curvature of the circle in space, 1/(ρ sin α). "
                                    "Its component along the conormal η (the unit tangent of the "
                                    "sphere perpendicular to the circle) is the geodesic "
                                    "curvature; the rest is the normal curvature 1/ρ."),
        (np.tan(alpha) / rho, "tan instead of cot: α is the polar angle measured from the "
                              "pole at the cap's centre, so k_g vanishes at α = π/2 and grows "
                              "like 1/(ρα) for small caps."),
        (np.cos(alpha) / np.sin(alpha) + 0 * rho, "the radius is missing: a curvature has the unit "
                                                  "1/length, k_g(α, λρ) = k_g(α, ρ) / λ."),
        (-np.cos(alpha) / (np.sin(alpha) * rho), "wrong sign: with the conormal pointing *into* "
                                                 "the cap a small cap has k_g > 0 (it bends towards "
                                                 "its inside, like a circle in the plane)."),
        (np.cos(alpha) / rho, "the circle's radius is ρ sin α, not ρ: k_g = cos α / (ρ sin α)."),
    ]


@ex.add("the equator (α = π/2) is a great circle: k_g = 0 for every radius",
        hint="a great circle is a geodesic: its acceleration points along the surface normal.")
def _(answer):
    rho = np.array([0.5, 1.0, 3.0])
    alpha = np.full(3, np.pi / 2)
    got = formula(answer, ("alpha", "rho"))(alpha, rho)
    if not np.abs(got).max() < 1e-12:
        raise AssertionError(f"at α = π/2 your formula gives {got.tolist()}, not 0.")


@ex.add("Gauss–Bonnet at 100 random caps: ∫_cap K dA + k_g · length = 2π(1 − cos α) + "
        "k_g · 2πρ sin α = 2π",
        hint="γ(u) = ρ(sin α cos u, sin α sin u, −cos α), k_g = ⟨γ'', η⟩ / |γ'|² with η the unit "
             "conormal pointing into the cap.")
def _(answer):
    rng = np.random.default_rng(51)
    alpha, rho = rng.uniform(0.05, np.pi - 0.05, 100), rng.uniform(0.2, 5.0, 100)
    got = formula(answer, ("alpha", "rho"))(alpha, rho)
    recognise(got, np.cos(alpha) / (np.sin(alpha) * rho), _kg_candidates(alpha, rho),
             "k_g of the circle of latitude", atol=1e-9)


@ex.add("scaling: k_g(α, λρ) = k_g(α, ρ) / λ",
        hint="a curvature has the unit 1/length.")
def _(answer):
    alpha = np.array([0.3, 1.0, 2.0])
    fn = formula(answer, ("alpha", "rho"))
    k1, k10 = fn(alpha, np.ones(3)), fn(alpha, np.full(3, 10.0))
    if not np.allclose(k10 * 10, k1, rtol=1e-10, atol=1e-12):
        raise AssertionError(f"k_g at ρ = 1: {np.round(k1, 6).tolist()}, at ρ = 10: "
                             f"{np.round(k10, 6).tolist()} — not 10 times smaller.")
