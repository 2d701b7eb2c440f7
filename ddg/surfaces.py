r"""Smooth parametric surfaces, symbolically (sympy) and numerically (chapter "Smooth surfaces").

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

The constructors (:func:`sphere`, :func:`ellipsoid`, :func:`torus`, :func:`cylinder`,
:func:`catenoid`, :func:`helicoid`, :func:`saddle`, :func:`catenoid_helicoid`) are the exact
references that the discrete curvature tests compare to.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

__all__ = [
    "ParametricSurface",
    "catenoid",
    "catenoid_helicoid",
    "cylinder",
    "ellipsoid",
    "helicoid",
    "plane",
    "saddle",
    "sphere",
    "torus",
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


def sphere(r: float = 1.0, **kw) -> ParametricSurface:
    """Sphere ``(r sin v cos u, r sin v sin u, -r cos v)``, ``v`` from the south pole, so that
    :math:`x_u \times x_v` points outward: K = 1/r², H = 1/r."""
    sp = _sympy()
    u, v = _symbols()
    r = sp.nsimplify(r)
    x = (r * sp.sin(v) * sp.cos(u), r * sp.sin(v) * sp.sin(u), -r * sp.cos(v))
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, np.pi)), (True, False), "sphere", **kw)


def ellipsoid(a: float = 1.0, b: float = 0.8, c: float = 0.6, **kw) -> ParametricSurface:
    """Ellipsoid ``(a sin v cos u, b sin v sin u, -c cos v)``, outward normal.

    :math:`K = 1/(a^2b^2c^2\\,(x^2/a^4 + y^2/b^4 + z^2/c^4)^2)`.
    """
    sp = _sympy()
    u, v = _symbols()
    a, b, c = (sp.nsimplify(t) for t in (a, b, c))
    x = (a * sp.sin(v) * sp.cos(u), b * sp.sin(v) * sp.sin(u), -c * sp.cos(v))
    kw.setdefault("simplify", False)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, np.pi)), (True, False), "ellipsoid", **kw)


def torus(R: float = 1.0, r: float = 0.4, **kw) -> ParametricSurface:
    """Torus of lecture 004 with ``u = phi`` (around the axis) and ``v = theta`` (around the
    tube), outward normal: :math:`K = \\cos\\theta / (r(R + r\\cos\\theta))`."""
    sp = _sympy()
    u, v = _symbols()
    R, r = sp.nsimplify(R), sp.nsimplify(r)
    x = ((R + r * sp.cos(v)) * sp.cos(u), (R + r * sp.cos(v)) * sp.sin(u), r * sp.sin(v))
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, 2 * np.pi)), (True, True), "torus", **kw)


def cylinder(r: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """Cylinder ``(r cos u, r sin u, v)``, outward normal: K = 0, H = 1/(2r)."""
    sp = _sympy()
    u, v = _symbols()
    r = sp.nsimplify(r)
    x = (r * sp.cos(u), r * sp.sin(u), v)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (0, height)), (True, False), "cylinder", **kw)


def catenoid(c: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """Catenoid ``(c cosh(v/c) cos u, c cosh(v/c) sin u, v)``: a minimal surface, H = 0,
    :math:`K = -1/(c^2\\cosh^4(v/c))`."""
    sp = _sympy()
    u, v = _symbols()
    c = sp.nsimplify(c)
    x = (c * sp.cosh(v / c) * sp.cos(u), c * sp.cosh(v / c) * sp.sin(u), v)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (-height, height)), (True, False), "catenoid", **kw)


def helicoid(c: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
    """Helicoid ``(c sinh(v/c) cos u, c sinh(v/c) sin u, c u)`` in the parametrization
    isometric to :func:`catenoid` (same ``g``): H = 0, same K at the same ``(u, v)``."""
    sp = _sympy()
    u, v = _symbols()
    c = sp.nsimplify(c)
    x = (c * sp.sinh(v / c) * sp.sin(u), -c * sp.sinh(v / c) * sp.cos(u), c * u)
    return ParametricSurface(x, u, v, ((0, 2 * np.pi), (-height, height)), (False, False), "helicoid", **kw)


def catenoid_helicoid(t: float, c: float = 1.0, height: float = 1.0, **kw) -> ParametricSurface:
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


def saddle(a: float = 1.0, size: float = 1.0, **kw) -> ParametricSurface:
    """Monge patch ``(u, v, a (u^2 - v^2) / 2)`` (hyperbolic paraboloid): at the origin
    :math:`\\kappa = \\mp a`, :math:`K = -a^2`, :math:`H = 0`."""
    sp = _sympy()
    u, v = _symbols()
    a = sp.nsimplify(a)
    x = (u, v, a * (u**2 - v**2) / 2)
    return ParametricSurface(x, u, v, ((-size, size), (-size, size)), (False, False), "saddle", **kw)


def plane(**kw) -> ParametricSurface:
    """The plane ``(u, v, 0)``."""
    u, v = _symbols()
    return ParametricSurface((u, v, 0 * u), u, v, ((0, 1), (0, 1)), (False, False), "plane", **kw)
