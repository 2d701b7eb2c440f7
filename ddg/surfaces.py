r"""Smooth surfaces, in one place (chapter "Smooth surfaces"; the exact references of every
later chapter).

A :class:`ParametricSurface` is a map :math:`x(u, v)` into :math:`\mathbb R^3` given by sympy
expressions. From it, following lecture 004 §2:

* the first fundamental form :math:`g = Dx^\top Dx` (lengths, angles, area element
  :math:`\sqrt{\det g}`),
* the unit normal :math:`n = x_u \times x_v / \lVert x_u \times x_v\rVert`,
* the second fundamental form :math:`h_{ij} = -\langle n, \partial_{ij}x\rangle` and the shape
  operator :math:`S = g^{-1}h` (the matrix of :math:`dn`),
* principal curvatures (eigenvalues of :math:`S`), :math:`K = \det S` and
  :math:`H = \tfrac12\operatorname{tr}S` (the book's convention; lecture 004 writes
  :math:`H = \operatorname{tr}S = \kappa_1 + \kappa_2`),
* the Laplace–Beltrami operator
  :math:`\Delta_S f = \frac{1}{\sqrt{\det g}}\partial_i(\sqrt{\det g}\,g^{ij}\partial_j f)`.

With this sign convention the sphere with outward normal has :math:`\kappa_1 = \kappa_2 = 1/r > 0`
and :math:`\Delta_S x = -2Hn`.

Three kinds of objects live here:

1. **Parametrizations, symbolic.** :class:`ParametricSurface` and its constructors
   :func:`parametric_sphere`, :func:`parametric_ellipsoid`, :func:`parametric_torus`,
   :func:`parametric_cylinder`, :func:`parametric_catenoid`, :func:`parametric_helicoid`,
   :func:`parametric_catenoid_helicoid`, :func:`parametric_saddle`, :func:`parametric_plane`
   derive every field above with sympy.
2. **The same fields in floating point, fast.** :func:`surface_fields` differentiates the
   position of a :class:`ParametricSurface` once symbolically (:math:`x_u, x_v, x_{uu},
   x_{uv}, x_{vv}`) and does the rest in NumPy at many parameters at once; :func:`integrate`
   integrates over the parameter domain (Gauss–Legendre, or the trapezoidal rule in periodic
   directions); :func:`relative_shape_operator` compares two parametrizations.
3. **Surfaces as point sets in space.** :class:`ExactSphere`, :class:`ExactEllipsoid`,
   :class:`ExactTorus` and :class:`ExactCylinder` take points of :math:`\mathbb R^3` (mesh
   vertices, say), find their closest points on the surface and give the exact normal,
   shape operator and curvatures there: the references the discrete-curvature and
   convergence tests compare meshes to. The meshes that sample them are generated in
   :mod:`ddg.shapes`.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

__all__ = [
    "ExactCylinder",
    "ExactEllipsoid",
    "ExactSphere",
    "ExactTorus",
    "integrate",
    "parametric_catenoid",
    "parametric_catenoid_helicoid",
    "parametric_cylinder",
    "parametric_ellipsoid",
    "parametric_helicoid",
    "parametric_plane",
    "parametric_saddle",
    "parametric_sphere",
    "parametric_torus",
    "ParametricSurface",
    "relative_shape_operator",
    "surface_fields",
]


def _sympy():
    import sympy

    return sympy


@dataclass(frozen=True, eq=False)
class ParametricSurface:
    """A parametrized surface :math:`x(u, v)`.

    Parameters
    ----------
    x : sequence of three sympy expressions in ``u`` and ``v``
    u, v : sympy.Symbol
    domain : ((u0, u1), (v0, v1))
        The parameter rectangle.
    periodic : (bool, bool)
        Whether ``x`` is periodic in ``u`` / ``v`` over the domain (for meshing).
    name : str
    simplify : bool
        Simplify the curvature expressions symbolically (slower, nicer to print).
    """

    x: tuple
    u: object
    v: object
    domain: tuple = ((0.0, 1.0), (0.0, 1.0))
    periodic: tuple = (False, False)
    name: str = "surface"
    simplify: bool = True
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # -- symbolic --------------------------------------------------------------------
    def _simp(self, e):
        sp = _sympy()
        if not self.simplify:
            return e
        return sp.simplify(e) if not isinstance(e, sp.MatrixBase) else e.applyfunc(sp.simplify)

    @cached_property
    def X(self):
        """The position as a 3x1 sympy matrix."""
        return _sympy().Matrix(list(self.x))

    @cached_property
    def jacobian(self):
        """:math:`Dx = [x_u, x_v]`, 3x2."""
        return self.X.jacobian([self.u, self.v])

    @cached_property
    def first_fundamental_form(self):
        """:math:`g = Dx^\\top Dx`, 2x2 (Def. 2.2)."""
        return self._simp(self.jacobian.T * self.jacobian)

    @cached_property
    def area_element(self):
        """:math:`\\sqrt{\\det g}`."""
        sp = _sympy()
        return self._simp(sp.sqrt(self.first_fundamental_form.det()))

    @cached_property
    def normal(self):
        """:math:`n = x_u \\times x_v / \\lVert x_u \\times x_v\\rVert` (Def. 2.3), 3x1."""
        sp = _sympy()
        J = self.jacobian
        c = J[:, 0].cross(J[:, 1])
        return self._simp(c / sp.sqrt(c.dot(c)))

    @cached_property
    def second_fundamental_form(self):
        """:math:`h_{ij} = -\\langle n, \\partial_{ij} x\\rangle` (Def. 2.5), 2x2."""
        sp = _sympy()
        u, v = self.u, self.v
        n = self.normal
        d = [[self.X.diff(a).diff(b) for b in (u, v)] for a in (u, v)]
        return self._simp(sp.Matrix(2, 2, lambda i, j: -n.dot(d[i][j])))

    @cached_property
    def inverse_metric(self):
        r""":math:`g^{-1} = \operatorname{adj}(g)/\det g` (fast for 2x2, unlike a general inverse)."""
        g = self.first_fundamental_form
        return g.adjugate() / g.det()

    @cached_property
    def shape_operator(self):
        """:math:`S = g^{-1} h` (the matrix of :math:`dn` in the basis :math:`x_u, x_v`)."""
        return self._simp(self.inverse_metric * self.second_fundamental_form)

    @cached_property
    def gaussian_curvature(self):
        """:math:`K = \\det S = \\det h / \\det g`."""
        return self._simp(self.second_fundamental_form.det() / self.first_fundamental_form.det())

    @cached_property
    def mean_curvature(self):
        """:math:`H = \\tfrac12 \\operatorname{tr} S` (book convention)."""
        return self._simp(self.shape_operator.trace() / 2)

    @cached_property
    def principal_curvatures(self):
        """:math:`(\\kappa_1, \\kappa_2) = H \\mp \\sqrt{H^2 - K}` (symbolic)."""
        sp = _sympy()
        H, K = self.mean_curvature, self.gaussian_curvature
        r = sp.sqrt(self._simp(H**2 - K))
        return H - r, H + r

    def laplace_beltrami(self, f):
        """:math:`\\Delta_S f` of a sympy expression ``f(u, v)`` (Def. 2.10)."""
        sp = _sympy()
        g = self.first_fundamental_form
        ginv = self.inverse_metric
        sq = sp.sqrt(g.det())
        p = (self.u, self.v)
        out = sum(sp.diff(sq * sum(ginv[i, j] * sp.diff(f, p[j]) for j in range(2)), p[i]) for i in range(2)) / sq
        return self._simp(out)

    def normal_curvature(self, du, dv):
        """:math:`\\kappa_n(w) = h(w, w) / g(w, w)` for the tangent :math:`w = du\\,x_u + dv\\,x_v`."""
        sp = _sympy()
        w = sp.Matrix([du, dv])
        return self._simp((w.T * self.second_fundamental_form * w)[0] / (w.T * self.first_fundamental_form * w)[0])

    # -- numeric ---------------------------------------------------------------------
    def _fn(self, key, expr):
        if key not in self._cache:
            sp = _sympy()
            self._cache[key] = sp.lambdify((self.u, self.v), expr, modules="numpy")
        return self._cache[key]

    def _eval(self, key, expr, u, v, shape):
        u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
        out = self._fn(key, expr)(u, v)
        if shape == ():
            return np.broadcast_to(np.asarray(out, float), u.shape).copy()

        def flat(o):  # sympy matrices come back as nested lists of arrays or scalars
            return [c for item in o for c in flat(item)] if isinstance(o, (list, tuple)) else [o]
        comps = [np.broadcast_to(np.asarray(c, float), u.shape) for c in flat(out)]
        return np.stack(comps, -1).reshape(u.shape + shape)

    def point(self, u, v):
        """Positions :math:`x(u, v)`, shape ``u.shape + (3,)``."""
        return self._eval("X", list(self.x), u, v, (3,))

    def evaluate(self, u, v) -> dict:
        """Every field at the parameters ``(u, v)`` (arrays of one shape ``s``).

        Returns
        -------
        dict with ``"x"`` (s, 3), ``"n"`` (s, 3), ``"g"``, ``"h"``, ``"S"`` (s, 2, 2),
        ``"K"``, ``"H"``, ``"k1"``, ``"k2"`` (s) — ``k1 <= k2`` — and ``"dA"`` (s) the area
        element.
        """
        out = {
            "x": self.point(u, v),
            "n": self._eval("n", list(self.normal), u, v, (3,)),
            "g": self._eval("g", self.first_fundamental_form.tolist(), u, v, (2, 2)),
            "h": self._eval("h", self.second_fundamental_form.tolist(), u, v, (2, 2)),
            "K": self._eval("K", self.gaussian_curvature, u, v, ()),
            "H": self._eval("H", self.mean_curvature, u, v, ()),
            "dA": self._eval("dA", self.area_element, u, v, ()),
        }
        out["S"] = np.linalg.solve(out["g"], out["h"])
        disc = np.maximum(out["H"] ** 2 - out["K"], 0.0)  # >= 0 up to rounding for real S
        out["k1"] = out["H"] - np.sqrt(disc)
        out["k2"] = out["H"] + np.sqrt(disc)
        return out

    def laplace_beltrami_numeric(self, f, u, v):
        """:math:`\\Delta_S f` evaluated at ``(u, v)`` for a sympy expression ``f``."""
        key = ("lap", f)
        if key not in self._cache:
            self._cache[key] = _sympy().lambdify((self.u, self.v), self.laplace_beltrami(f), "numpy")
        u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
        return np.broadcast_to(np.asarray(self._cache[key](u, v), float), u.shape).copy()

    def mesh(self, n_u: int, n_v: int, diagonal: str = "regular", seed: int | None = None):
        """Triangulate the parameter rectangle on an ``n_u x n_v`` grid of quads.

        Returns
        -------
        V : (n, 3) float array, F : (m, 3) int array, UV : (n, 2) float array
            Periodic directions are wrapped (no duplicate seam vertices). The triangles are
            counter-clockwise in the ``(u, v)`` plane, so their normals follow
            :math:`x_u \\times x_v`. Degenerate rows (poles) are not merged: use meshes of
            closed surfaces from :mod:`ddg.shapes` and :meth:`parameters` instead.
        """
        from .shapes import _check_int, _quad_strip

        n_u = _check_int("n_u", n_u, 1)
        n_v = _check_int("n_v", n_v, 1)
        (u0, u1), (v0, v1) = self.domain
        pu, pv = self.periodic
        us = np.linspace(u0, u1, n_u + 1)[: n_u if pu else n_u + 1]
        vs = np.linspace(v0, v1, n_v + 1)[: n_v if pv else n_v + 1]
        U, W = np.meshgrid(us, vs, indexing="ij")
        F, _, _ = _quad_strip(n_u, n_v, pu, pv, diagonal, np.random.default_rng(seed))
        UV = np.column_stack([U.ravel(), W.ravel()])
        return self.point(UV[:, 0], UV[:, 1]), F, UV


# --------------------------------------------------------------------------------------
# the reference surfaces
# --------------------------------------------------------------------------------------

def _symbols():
    sp = _sympy()
    return sp.symbols("u v", real=True)


def parametric_sphere(r: float = 1.0, **kw) -> ParametricSurface:
    """Sphere ``(r sin v cos u, r sin v sin u, -r cos v)``, ``v`` from the south pole, so that
    :math:`x_u \times x_v` points outward: K = 1/r², H = 1/r."""
    sp = _sympy()
    u, v = _symbols()
    r = sp.nsimplify(r)
    x = (r * sp.sin(v) * sp.cos(u), r * sp.sin(v) * sp.sin(u), -r * sp.cos(v))
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, np.pi)), (True, False), "sphere", **kw)


def parametric_ellipsoid(a: float = 1.0, b: float = 0.8, c: float = 0.6, **kw) -> ParametricSurface:
    """Ellipsoid ``(a sin v cos u, b sin v sin u, -c cos v)``, outward normal.

    :math:`K = 1/(a^2b^2c^2\\,(x^2/a^4 + y^2/b^4 + z^2/c^4)^2)`.
    """
    sp = _sympy()
    u, v = _symbols()
    a, b, c = (sp.nsimplify(t) for t in (a, b, c))
    x = (a * sp.sin(v) * sp.cos(u), b * sp.sin(v) * sp.sin(u), -c * sp.cos(v))
    kw.setdefault("simplify", False)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, np.pi)), (True, False), "ellipsoid", **kw)


def parametric_torus(R: float = 1.0, r: float = 0.4, **kw) -> ParametricSurface:
    """Torus of lecture 004 with ``u = phi`` (around the axis) and ``v = theta`` (around the
    tube), outward normal: :math:`K = \\cos\\theta / (r(R + r\\cos\\theta))`."""
    sp = _sympy()
    u, v = _symbols()
    R, r = sp.nsimplify(R), sp.nsimplify(r)
    x = ((R + r * sp.cos(v)) * sp.cos(u), (R + r * sp.cos(v)) * sp.sin(u), r * sp.sin(v))
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, 2 * np.pi)), (True, True), "torus", **kw)


def parametric_cylinder(r: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """Cylinder ``(r cos u, r sin u, v)``, outward normal: K = 0, H = 1/(2r)."""
    sp = _sympy()
    u, v = _symbols()
    r = sp.nsimplify(r)
    x = (r * sp.cos(u), r * sp.sin(u), v)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, height)), (True, False), "cylinder", **kw)


def parametric_catenoid(c: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """Catenoid ``(c cosh(v/c) cos u, c cosh(v/c) sin u, v)``: a minimal surface, H = 0,
    :math:`K = -1/(c^2\\cosh^4(v/c))`."""
    sp = _sympy()
    u, v = _symbols()
    c = sp.nsimplify(c)
    x = (c * sp.cosh(v / c) * sp.cos(u), c * sp.cosh(v / c) * sp.sin(u), v)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (-height, height)), (True, False), "catenoid", **kw)


def parametric_helicoid(c: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """Helicoid ``(c sinh(v/c) cos u, c sinh(v/c) sin u, c u)`` in the parametrization
    isometric to :func:`catenoid` (same ``g``): H = 0, same K at the same ``(u, v)``."""
    sp = _sympy()
    u, v = _symbols()
    c = sp.nsimplify(c)
    x = (c * sp.sinh(v / c) * sp.sin(u), -c * sp.sinh(v / c) * sp.cos(u), c * u)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (-height, height)), (False, False), "helicoid", **kw)


def parametric_catenoid_helicoid(t: float, c: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """The associate family :math:`x_t = \\cos t\\,x_{\\mathrm{catenoid}} + \\sin t\\,x_{\\mathrm{helicoid}}`:
    every member is minimal and isometric to the catenoid (``t = 0``) and the helicoid
    (``t = pi/2``) — :math:`g` and :math:`K` are kept while the shape changes."""
    sp = _sympy()
    u, v = _symbols()
    c = sp.nsimplify(c)
    t = sp.nsimplify(t, [sp.pi])  # recognise multiples of pi (t = pi/8, not a huge rational)
    cat = (c * sp.cosh(v / c) * sp.cos(u), c * sp.cosh(v / c) * sp.sin(u), v)
    hel = (c * sp.sinh(v / c) * sp.sin(u), -c * sp.sinh(v / c) * sp.cos(u), c * u)
    x = tuple(sp.cos(t) * a + sp.sin(t) * b for a, b in zip(cat, hel))
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (-height, height)), (False, False),
                             f"catenoid-helicoid t={float(t):.3g}", **kw)


def parametric_saddle(a: float = 1.0, size: float = 1.0, **kw) -> ParametricSurface:
    """Monge patch ``(u, v, a (u^2 - v^2) / 2)`` (hyperbolic paraboloid): at the origin
    :math:`\\kappa = \\mp a`, :math:`K = -a^2`, :math:`H = 0`."""
    sp = _sympy()
    u, v = _symbols()
    a = sp.nsimplify(a)
    x = (u, v, a * (u**2 - v**2) / 2)
    return ParametricSurface(x, u, v, ((-size, size), (-size, size)), (False, False), "saddle", **kw)


def parametric_plane(**kw) -> ParametricSurface:
    """The plane ``(u, v, 0)``."""
    u, v = _symbols()
    return ParametricSurface((u, v, 0 * u), u, v, ((0, 1), (0, 1)), (False, False), "plane", **kw)


_DERIVATIVES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _check_surface(surface, name="surface"):
    if not isinstance(surface, ParametricSurface):
        raise TypeError(f"{name} must be a ddg.surfaces.ParametricSurface, "
                        f"got {type(surface).__name__}")


def _derivative_functions(surface):
    """Lambdified ``x``, first and second partial derivatives of ``surface`` (cached)."""
    if surface not in _DERIVATIVES:
        import sympy as sp

        u, v = surface.u, surface.v
        X = sp.Matrix(list(surface.x))
        d1 = [X.diff(a) for a in (u, v)]
        d2 = [[d1[i].diff(b) for b in (u, v)] for i in range(2)]
        exprs = [list(X)] + [list(d) for d in d1] + [list(d2[i][j]) for i in range(2)
                                                      for j in range(2)]
        _DERIVATIVES[surface] = sp.lambdify((u, v), exprs, modules="numpy")
    return _DERIVATIVES[surface]


def surface_fields(surface, u, v, *, allow_singular: bool = False) -> dict:
    r"""Position, frame, fundamental forms and curvatures at the parameters ``(u, v)``.

    Parameters
    ----------
    surface : ddg.surfaces.ParametricSurface
    u, v : array_like
        Parameters, broadcast to a common shape ``s``.
    allow_singular : bool
        Return NaN normals and curvatures where :math:`\operatorname{rank} Dx < 2` instead of
        raising.

    Returns
    -------
    dict
        ``"x"`` (s, 3); ``"Dx"`` (s, 3, 2) with columns :math:`x_u, x_v`; ``"D2x"``
        (s, 3, 2, 2) with ``D2x[..., :, i, j]`` :math:`= \partial_{ij} x`; ``"n"`` (s, 3);
        ``"g"``, ``"h"``, ``"S"`` (s, 2, 2); ``"K"``, ``"H"``, ``"k1"``, ``"k2"``
        (:math:`\kappa_1 \le \kappa_2`) and ``"dA"`` :math:`= \sqrt{\det g}`, each (s,).

    Raises
    ------
    TypeError
        If ``surface`` is not a :class:`~ddg.surfaces.ParametricSurface`.
    ValueError
        If ``u, v`` are not finite, or (unless ``allow_singular``) the parametrization is not
        regular — :math:`\lVert x_u \times x_v \rVert \le 10^{-12} \lVert x_u\rVert
        \lVert x_v \rVert` — at some point; the message names the first such point.

    Notes
    -----
    Only :math:`x` and its first and second partial derivatives are derived symbolically;
    :math:`g, n, h, S = g^{-1}h, K = \det S, H = \tfrac12\operatorname{tr}S` follow in floating
    point (lecture 004, Def. 2.2–2.6). The principal curvatures are
    :math:`H \mp \sqrt{H^2 - K}`, with :math:`H^2 - K = \tfrac14 (S_{11} - S_{22})^2 + S_{12}
    S_{21}` evaluated from the entries of :math:`S` (accurate at umbilics, where
    :math:`H^2 - K` itself would lose half the digits); it is :math:`\ge 0` because :math:`S`
    is self-adjoint with respect to :math:`g`, and rounding below zero is clipped.

    Examples
    --------
    >>> from ddg import surfaces
    >>> f = surface_fields(surfaces.parametric_cylinder(0.5, simplify=False), [0.0, 1.0], [0.0, 0.3])
    >>> f["k1"].tolist(), f["k2"].tolist(), f["K"].tolist()
    ([0.0, 0.0], [2.0, 2.0], [0.0, 0.0])
    """
    _check_surface(surface)
    u, v = np.broadcast_arrays(np.asarray(u, dtype=float), np.asarray(v, dtype=float))
    if not (np.isfinite(u).all() and np.isfinite(v).all()):
        raise ValueError("the parameters u, v contain NaN or infinite values")
    shape = u.shape
    raw = _derivative_functions(surface)(u, v)
    comp = [np.stack([np.broadcast_to(np.asarray(c, dtype=float), shape) for c in vec], -1)
            for vec in raw]
    x, xu, xv, xuu, xuv, xvu, xvv = comp
    Dx = np.stack([xu, xv], -1)
    D2x = np.stack([np.stack([xuu, xuv], -1), np.stack([xvu, xvv], -1)], -1)
    c = np.cross(xu, xv)
    norm_c = np.linalg.norm(c, axis=-1)
    singular = norm_c <= 1e-12 * np.linalg.norm(xu, axis=-1) * np.linalg.norm(xv, axis=-1)
    if singular.any() and not allow_singular:
        k = np.unravel_index(np.flatnonzero(singular.ravel())[0], shape) if shape else ()
        raise ValueError(f"the parametrization of {surface.name!r} is not regular at "
                         f"(u, v) = ({float(u[k]):.6g}, {float(v[k]):.6g}): rank Dx < 2 "
                         "(x_u x x_v = 0), so the normal and the curvatures are undefined there")
    with np.errstate(invalid="ignore", divide="ignore"):
        n = c / norm_c[..., None]
        g = np.einsum("...ki,...kj->...ij", Dx, Dx)
        h = -np.einsum("...k,...kij->...ij", n, D2x)
        S = np.linalg.solve(np.where(singular[..., None, None], np.eye(2), g), h)
        S[singular] = np.nan
        K = np.linalg.det(S)
        H = 0.5 * np.trace(S, axis1=-2, axis2=-1)
        # H^2 - K written through the entries of S: ((S11 - S22)/2)^2 + S12 S21. At an
        # umbilic both terms vanish, so no digits are lost to the cancellation in H^2 - K.
        half_gap = 0.5 * (S[..., 0, 0] - S[..., 1, 1])
        disc = np.sqrt(np.maximum(half_gap**2 + S[..., 0, 1] * S[..., 1, 0], 0.0))
    return {"x": x, "Dx": Dx, "D2x": D2x, "n": n, "g": g, "h": h, "S": S, "K": K, "H": H,
            "k1": H - disc, "k2": H + disc, "dA": norm_c}


def _rule(a: float, b: float, n: int, periodic: bool):
    """Nodes and weights on [a, b]: midpoint rule if periodic (spectral), else Gauss–Legendre."""
    if periodic:
        t = a + (np.arange(n) + 0.5) * (b - a) / n
        return t, np.full(n, (b - a) / n)
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (b - a) * t + 0.5 * (a + b), 0.5 * (b - a) * w


def integrate(surface, f=None, n=(128, 64), *, domain=None) -> float:
    r"""The surface integral :math:`\int f\,\mathrm dA = \iint (f \circ x)\sqrt{\det g}\,du\,dv`.

    Parameters
    ----------
    surface : ddg.surfaces.ParametricSurface
    f : None, str or callable
        ``None`` integrates 1 (the area); a key of :func:`surface_fields` such as ``"K"`` or
        ``"H"``; or a function of ``(fields, u, v)`` returning an array of the shape of ``u``.
    n : int or (int, int)
        Quadrature nodes in ``u`` and ``v``.
    domain : ((u0, u1), (v0, v1)), optional
        A sub-rectangle of the parameter domain (default: ``surface.domain``).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If ``n`` is not positive, the domain is empty, or ``f`` names no field.

    Notes
    -----
    A direction that is periodic over the full domain uses the midpoint rule (exponentially
    accurate for smooth periodic integrands), any other direction Gauss–Legendre nodes, which
    avoid the end points (the poles of a sphere parametrization, where :math:`\det g = 0`).

    Examples
    --------
    >>> from ddg import surfaces
    >>> s = surfaces.parametric_sphere(1.0, simplify=False)
    >>> round(integrate(s, "K") / (4 * np.pi), 12)
    1.0
    """
    _check_surface(surface)
    n_u, n_v = (n, n) if np.isscalar(n) else tuple(n)
    if int(n_u) != n_u or int(n_v) != n_v or n_u < 1 or n_v < 1:
        raise ValueError(f"n must be positive integers, got {n!r}")
    full = domain is None
    (u0, u1), (v0, v1) = surface.domain if full else domain
    if not (u1 > u0 and v1 > v0):
        raise ValueError(f"empty parameter domain (({u0}, {u1}), ({v0}, {v1}))")
    pu, pv = surface.periodic if full else (False, False)
    tu, wu = _rule(float(u0), float(u1), int(n_u), pu)
    tv, wv = _rule(float(v0), float(v1), int(n_v), pv)
    U, W = np.meshgrid(tu, tv, indexing="ij")
    fields = surface_fields(surface, U, W)
    if f is None:
        val = np.ones_like(U)
    elif isinstance(f, str):
        if f not in fields or fields[f].shape != U.shape:
            raise ValueError(f"f={f!r} is not a scalar field; use one of "
                             "'K', 'H', 'k1', 'k2', 'dA' or a function")
        val = fields[f]
    else:
        val = np.broadcast_to(np.asarray(f(fields, U, W), dtype=float), U.shape)
    return float(np.einsum("i,j,ij->", wu, wv, val * fields["dA"]))


def relative_shape_operator(reference, deformed, u, v) -> dict:
    r"""Pulled-back and relative shape operators of a deformation (lecture 004, Def. 2.8–2.9).

    The deformation :math:`\Phi` is given by two parametrizations over the same domain:
    ``reference`` :math:`x` and ``deformed`` :math:`x^\Phi = \Phi \circ x`.

    Parameters
    ----------
    reference, deformed : ddg.surfaces.ParametricSurface
        In the same parameters ``u, v``.
    u, v : array_like
        Parameters, broadcast to a common shape ``s``.

    Returns
    -------
    dict
        ``"S"`` :math:`= g^{-1}h`, ``"S_star"`` :math:`= g^{-1}h^\Phi`, ``"S_rel"``
        :math:`= g^{-1}(h - h^\Phi)`, each (s, 2, 2); ``"g"`` and ``"g_deformed"`` (s, 2, 2),
        equal when :math:`\Phi` is an isometry; ``"isometry_defect"`` (s,) the largest entry
        of :math:`|g^\Phi - g|` relative to :math:`\lVert g \rVert`.

    Raises
    ------
    TypeError, ValueError
        If an argument is not a parametric surface, or the two surfaces use different
        parameter symbols.

    Notes
    -----
    Def. 2.8: :math:`g(S^*[\Phi]\,a, b) = h^\Phi(D\Phi\,a, D\Phi\,b)` for tangent vectors
    :math:`a, b`; in the coordinate basis :math:`h^\Phi_{ij}` is the second fundamental form of
    :math:`x^\Phi`, so :math:`S^* = g^{-1}h^\Phi`. Def. 2.9:
    :math:`S^{\mathrm{rel}}[\Phi] = S - S^*[\Phi]`.

    Examples
    --------
    >>> import sympy as sp
    >>> from ddg.surfaces import ParametricSurface, parametric_plane
    >>> u, v = sp.symbols("u v", real=True)
    >>> bent = ParametricSurface((sp.cos(u), sp.sin(u), v), u, v, simplify=False)
    >>> out = relative_shape_operator(parametric_plane(simplify=False), bent, 0.4, 0.2)
    >>> out["S_rel"].round(12).tolist(), float(out["isometry_defect"])
    ([[-1.0, 0.0], [0.0, 0.0]], 0.0)
    """
    _check_surface(reference, "reference")
    _check_surface(deformed, "deformed")
    if reference.u != deformed.u or reference.v != deformed.v:
        raise ValueError("reference and deformed must use the same parameter symbols, got "
                         f"({reference.u}, {reference.v}) and ({deformed.u}, {deformed.v})")
    a = surface_fields(reference, u, v)
    b = surface_fields(deformed, u, v)
    S_star = np.linalg.solve(a["g"], b["h"])
    scale = np.linalg.norm(a["g"], axis=(-2, -1))
    return {"S": a["S"], "S_star": S_star, "S_rel": a["S"] - S_star, "g": a["g"],
            "g_deformed": b["g"],
            "isometry_defect": np.abs(b["g"] - a["g"]).max(axis=(-2, -1)) / scale}


# --------------------------------------------------------------------------------------
# Analytic surfaces: exact normals and curvatures
# --------------------------------------------------------------------------------------

def _points(P) -> np.ndarray:
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3:
        raise ValueError(f"points must have shape (k, 3), got {P.shape}")
    return P


@dataclass(frozen=True)
class ExactSphere:
    """Sphere of the given radius about the origin, outward normal.

    Exact fields: ``n(x) = x / |x|``, ``kappa_1 = kappa_2 = 1/r``, ``H = 1/r``,
    ``K = 1/r**2``. Points need not lie on the sphere: they are projected radially.
    """

    radius: float = 1.0

    def project(self, P):
        """Closest points on the sphere, shape ``(k, 3)``."""
        P = _points(P)
        return self.radius * P / np.linalg.norm(P, axis=1, keepdims=True)

    def normal(self, P):
        """Unit outward normal at the projection of each point, ``(k, 3)``."""
        P = _points(P)
        return P / np.linalg.norm(P, axis=1, keepdims=True)

    def closest_point(self, P):
        """Closest points on the sphere (the radial projection), ``(k, 3)``."""
        return self.project(P)

    def shape_operator(self, P):
        r"""The shape operator :math:`dn` at the closest points as ``(k, 3, 3)`` tangent maps:
        :math:`(I - nn^\top)/r`."""
        n = self.normal(P)
        return (np.eye(3) - n[:, :, None] * n[:, None, :]) / self.radius

    def principal_curvatures(self, P):
        """``(kappa_min, kappa_max)``, each ``(k,)``."""
        k = np.full(len(_points(P)), 1.0 / self.radius)
        return k, k.copy()

    def mean_curvature(self, P):
        """``H = (kappa_1 + kappa_2) / 2 = 1/r``."""
        return np.full(len(_points(P)), 1.0 / self.radius)

    def gaussian_curvature(self, P):
        """``K = kappa_1 kappa_2 = 1/r**2``."""
        return np.full(len(_points(P)), 1.0 / self.radius**2)

    @property
    def area(self) -> float:
        return 4 * np.pi * self.radius**2


@dataclass(frozen=True)
class ExactEllipsoid:
    r"""Ellipsoid :math:`x^2/a^2 + y^2/b^2 + z^2/c^2 = 1`, outward normal, exact fields from
    the position (valid at every point, the poles included).

    With :math:`q = x^2/a^4 + y^2/b^4 + z^2/c^4`:
    :math:`n = (x/a^2, y/b^2, z/c^2)/\sqrt q`,
    :math:`K = 1/(a^2b^2c^2q^2)`,
    :math:`H = (a^2 + b^2 + c^2 - |x|^2)/(2a^2b^2c^2q^{3/2})` (positive: convex, outward normal).
    An icosphere scaled by ``(a, b, c)`` samples it exactly.
    """

    a: float = 1.0
    b: float = 0.8
    c: float = 0.6

    def _q(self, P):
        P = _points(P)
        return P, (P[:, 0] / self.a**2) ** 2 + (P[:, 1] / self.b**2) ** 2 + (P[:, 2] / self.c**2) ** 2

    def project(self, P):
        """Radial projection (along the ray from the centre) onto the ellipsoid, ``(k, 3)``."""
        P = _points(P)
        s = np.sqrt((P[:, 0] / self.a) ** 2 + (P[:, 1] / self.b) ** 2 + (P[:, 2] / self.c) ** 2)
        return P / s[:, None]

    def implicit(self, P):
        P = _points(P)
        return (P[:, 0] / self.a) ** 2 + (P[:, 1] / self.b) ** 2 + (P[:, 2] / self.c) ** 2 - 1

    def closest_point(self, P, iterations: int = 60):
        r"""Closest points on the ellipsoid (not the radial projection), ``(k, 3)``.

        The closest point is :math:`x_i = p_i a_i^2/(a_i^2 + t)` for the root :math:`t` of
        :math:`\sum_i p_i^2 a_i^2/(a_i^2 + t)^2 = 1` with :math:`t > -\min a_i^2`, found by
        safeguarded Newton iterations (points near the surface, within its reach).
        """
        P = _points(P)
        a2 = np.array([self.a, self.b, self.c]) ** 2
        t = np.zeros(len(P))
        lo = -a2.min() * (1 - 1e-12)
        for _ in range(iterations):
            d = a2 + t[:, None]
            f = np.sum(P**2 * a2 / d**2, axis=1) - 1
            df = -2 * np.sum(P**2 * a2 / d**3, axis=1)
            step = f / df
            t = np.maximum(t - step, 0.5 * (t + lo))
            if np.abs(step).max() < 1e-15 * (1 + np.abs(t).max()):
                break
        return P * a2 / (a2 + t[:, None])

    def normal(self, P):
        P, q = self._q(P)
        g = P / np.array([self.a**2, self.b**2, self.c**2])
        return g / np.sqrt(q)[:, None]

    def gaussian_curvature(self, P):
        _, q = self._q(P)
        return 1.0 / ((self.a * self.b * self.c) ** 2 * q**2)

    def shape_operator(self, P):
        r""":math:`dn = (I - nn^\top) D / \lVert Dx\rVert` on the tangent plane,
        :math:`D = \operatorname{diag}(a^{-2}, b^{-2}, c^{-2})`, at the points ``P`` (on the
        ellipsoid), ``(k, 3, 3)``."""
        P = _points(P)
        D = np.diag(1.0 / np.array([self.a, self.b, self.c]) ** 2)
        g = P @ D
        ng = np.linalg.norm(g, axis=1)
        n = g / ng[:, None]
        Pi = np.eye(3) - n[:, :, None] * n[:, None, :]
        return Pi @ D @ Pi / ng[:, None, None]

    def mean_curvature(self, P):
        P, q = self._q(P)
        r2 = (P**2).sum(1)
        return (self.a**2 + self.b**2 + self.c**2 - r2) / (2 * (self.a * self.b * self.c) ** 2 * q**1.5)

    def principal_curvatures(self, P):
        H, K = self.mean_curvature(P), self.gaussian_curvature(P)
        r = np.sqrt(np.maximum(H * H - K, 0.0))  # H^2 >= K on a real surface
        return H - r, H + r


@dataclass(frozen=True)
class ExactTorus:
    """Torus of major radius ``R`` and minor radius ``r`` about the z axis (lecture 004 §1.1).

    Explicit: ``f(theta, phi) = ((R + r cos theta) cos phi, (R + r cos theta) sin phi, r sin theta)``;
    implicit: ``F(x) = (|x|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2) = 0``. Outward normal
    ``n = (cos theta cos phi, cos theta sin phi, sin theta)``; principal curvatures
    ``1/r`` (around the tube) and ``cos theta / (R + r cos theta)`` (around the axis);
    ``K = cos theta / (r (R + r cos theta))``.
    """

    R: float = 1.0
    r: float = 0.4

    def angles(self, P):
        """``(theta, phi)`` of the closest points, each ``(k,)``."""
        P = _points(P)
        phi = np.arctan2(P[:, 1], P[:, 0])
        rho = np.hypot(P[:, 0], P[:, 1]) - self.R
        theta = np.arctan2(P[:, 2], rho)
        return theta, phi

    def project(self, P):
        theta, phi = self.angles(P)
        return self.point(theta, phi)

    def point(self, theta, phi):
        theta, phi = np.asarray(theta, float), np.asarray(phi, float)
        w = self.R + self.r * np.cos(theta)
        return np.stack([w * np.cos(phi), w * np.sin(phi), self.r * np.sin(theta)], -1)

    def implicit(self, P):
        """The implicit function ``F`` of lecture 004 (zero on the torus), ``(k,)``."""
        P = _points(P)
        s = (P**2).sum(1)
        return (s + self.R**2 - self.r**2) ** 2 - 4 * self.R**2 * (P[:, 0] ** 2 + P[:, 1] ** 2)

    def normal(self, P):
        theta, phi = self.angles(P)
        return np.stack([np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi), np.sin(theta)], -1)

    def closest_point(self, P):
        """Closest points on the torus, ``(k, 3)`` (off the core circle and the axis)."""
        return self.project(P)

    def shape_operator(self, P):
        r""":math:`dn` at the closest points, ``(k, 3, 3)``: :math:`1/r` around the tube,
        :math:`\cos\theta/(R + r\cos\theta)` around the axis."""
        theta, phi = self.angles(P)
        t_tube = np.stack([-np.sin(theta) * np.cos(phi), -np.sin(theta) * np.sin(phi), np.cos(theta)], -1)
        t_axis = np.stack([-np.sin(phi), np.cos(phi), np.zeros_like(phi)], -1)
        k_axis = np.cos(theta) / (self.R + self.r * np.cos(theta))
        return (t_tube[:, :, None] * t_tube[:, None, :] / self.r
                + k_axis[:, None, None] * t_axis[:, :, None] * t_axis[:, None, :])

    def principal_curvatures(self, P):
        """``(kappa_min, kappa_max)``: ``cos theta / (R + r cos theta)`` and ``1/r``."""
        theta, _ = self.angles(P)
        k_axis = np.cos(theta) / (self.R + self.r * np.cos(theta))
        k_tube = np.full_like(k_axis, 1.0 / self.r)
        return np.minimum(k_axis, k_tube), np.maximum(k_axis, k_tube)

    def mean_curvature(self, P):
        k1, k2 = self.principal_curvatures(P)
        return 0.5 * (k1 + k2)

    def gaussian_curvature(self, P):
        k1, k2 = self.principal_curvatures(P)
        return k1 * k2

    @property
    def area(self) -> float:
        return 4 * np.pi**2 * self.R * self.r


@dataclass(frozen=True)
class ExactCylinder:
    """Infinite circular cylinder about the z axis: ``n = (x, y, 0)/|(x, y)|``,
    ``kappa = (0, 1/r)``, ``H = 1/(2 r)``, ``K = 0``."""

    radius: float = 1.0

    def project(self, P):
        P = _points(P)
        rho = np.hypot(P[:, 0], P[:, 1])[:, None]
        return np.column_stack([self.radius * P[:, :2] / rho, P[:, 2]])

    def normal(self, P):
        P = _points(P)
        rho = np.hypot(P[:, 0], P[:, 1])[:, None]
        return np.column_stack([P[:, :2] / rho, np.zeros(len(P))])

    def closest_point(self, P):
        """Closest points on the (infinite) cylinder, ``(k, 3)``."""
        return self.project(P)

    def shape_operator(self, P):
        r""":math:`dn = t t^\top / r` with the horizontal tangent :math:`t`, ``(k, 3, 3)``."""
        n = self.normal(P)
        t = np.column_stack([-n[:, 1], n[:, 0], np.zeros(len(n))])
        return t[:, :, None] * t[:, None, :] / self.radius

    def principal_curvatures(self, P):
        k = len(_points(P))
        return np.zeros(k), np.full(k, 1.0 / self.radius)

    def mean_curvature(self, P):
        return np.full(len(_points(P)), 0.5 / self.radius)

    def gaussian_curvature(self, P):
        return np.zeros(len(_points(P)))
