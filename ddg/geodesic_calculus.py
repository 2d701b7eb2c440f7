r"""Geodesic calculus on manifolds whose answers are known (chapter "Geodesic calculus").

The continuous references (Christoffel symbols from the metric, geodesics and parallel
transport as ODEs) and their time-discrete counterparts (discrete geodesics, LOG, EXP and
Schild's ladder, lecture 004 §5.1–5.3, after Rumpf and Wirth) on the round sphere and the
torus.

Two settings:

1. **The unit sphere in space** :math:`S^2\subset\mathbb R^3` with the squared chord
   :math:`w(y, \tilde y) = |y - \tilde y|^2`: :func:`sphere_exp`, :func:`sphere_log`,
   :func:`sphere_transport` (closed forms), :func:`discrete_sphere_geodesic` (Newton on the
   Lagrangian of the constraints :math:`|y_k|^2 = 1`), :func:`sphere_discrete_log`,
   :func:`sphere_discrete_exp`, :func:`sphere_schild_ladder`. Displacements
   :math:`y_1 - y_0` are chords in :math:`\mathbb R^3`; :func:`sphere_displacement` turns a
   tangent vector into the chord with that tangential part.
2. **A chart** :math:`x:\Omega\subset\mathbb R^2\to M` (the sphere and torus
   parametrizations of :mod:`ddg.surfaces`), :class:`GeodesicChart`, with three local
   approximations of :math:`\operatorname{dist}^2`: the squared chord ``"chord"``
   :math:`|x(\tilde\xi) - x(\xi)|^2`, the lecture's ``"metric"``
   :math:`g_\xi(\tilde\xi - \xi, \tilde\xi - \xi)` and its symmetric variant ``"midpoint"``
   (the metric at :math:`(\xi + \tilde\xi)/2`). Their gradients and Hessians are exact
   (differentiated with sympy, compiled once per chart). Displacements are coordinate
   vectors, i.e. tangent vectors in the basis :math:`x_{,1}, x_{,2}`.

Conventions: a path is ``Y`` of shape ``(K + 1, d)`` (``d = 3`` on the sphere in space,
``d = 2`` in a chart); Christoffel symbols ``Gamma[k, i, j]`` :math:`=\Gamma^k_{ij}`;
:math:`E^K = K\sum_k w(y_{k-1}, y_k)`, :math:`L^K = \sum_k\sqrt{w(y_{k-1}, y_k)}`
(Def. 5.12). The lecture's printed choice :math:`w = \frac12 g_y(\tilde y - y, \tilde y - y)`
violates its own Thm 5.11 (:math:`w_{,22} = 2g`); the factor here is 1.

===================================  ==========================================================
function                             what it computes
===================================  ==========================================================
:func:`christoffel_symbols`          :math:`\Gamma^k_{ij}` from the metric, formula (**)
:func:`christoffel_from_embedding`   :math:`\Gamma^k_{ij}` from :math:`x_{,ij}\cdot x_{,l}`, (*)
:func:`geodesic_chart`               a compiled chart of the sphere or the torus
:func:`covariant_derivative`         :math:`\dot W + \Gamma(W, \dot y)` (Def. 5.6)
:func:`geodesic_ode`                 :math:`\ddot y + \Gamma(\dot y, \dot y) = 0`, solve_ivp
:func:`parallel_transport_ode`       :math:`\dot W + \Gamma(W, \dot y) = 0` along a path
:func:`curve_length`,                :math:`L[y]`, :math:`E[y]` by Gauss–Legendre quadrature
:func:`curve_energy`
:func:`local_distance`               :math:`w` of a kind, with gradient and Hessian
:func:`time_discrete_length`,        :math:`L^K`, :math:`E^K` of a discrete path (Def. 5.12)
:func:`time_discrete_energy`
:func:`chart_path_energy`            :math:`E^K` with gradient and Hessian in the free points
:func:`chart_discrete_geodesic`      minimizer of :math:`E^K` (Newton)
:func:`chart_discrete_log`,          Def. 5.19, 5.20, 5.21 in a chart
:func:`chart_discrete_exp`,
:func:`chart_schild_ladder`
:func:`sphere_exp`,                  closed forms on the unit sphere
:func:`sphere_log`,
:func:`sphere_transport`,
:func:`sphere_distance`
:func:`sphere_displacement`          the chord with a given tangential part
:func:`discrete_sphere_geodesic`     minimizer of :math:`E^K` on :math:`S^2` (Newton, KKT)
:func:`sphere_discrete_log`,         Def. 5.19, 5.20, 5.21 on :math:`S^2` with the chord
:func:`sphere_discrete_exp`,
:func:`sphere_schild_ladder`
:func:`annulus_discrete_path`        minimizers of :math:`E^K` or :math:`L^K` in
                                     :math:`\mathbb R^2\setminus B_r(0)`
:func:`annulus_geodesic_length`      the distance in :math:`\mathbb R^2\setminus B_r(0)`
===================================  ==========================================================

References
----------
Lecture 004 §5.1–5.3; M. Rumpf and B. Wirth, Variational time discretization of geodesic
calculus, IMA J. Numer. Anal. 35 (2015).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .surfaces import parametric_sphere, parametric_torus

__all__ = [
    "annulus_discrete_path",
    "annulus_geodesic_length",
    "chart_discrete_exp",
    "chart_discrete_geodesic",
    "chart_discrete_log",
    "chart_path_energy",
    "chart_schild_ladder",
    "christoffel_from_embedding",
    "christoffel_symbols",
    "covariant_derivative",
    "curve_energy",
    "curve_length",
    "discrete_sphere_geodesic",
    "geodesic_chart",
    "geodesic_ode",
    "GeodesicChart",
    "local_distance",
    "LOCAL_DISTANCES",
    "parallel_transport_ode",
    "sphere_discrete_exp",
    "sphere_discrete_log",
    "sphere_displacement",
    "sphere_distance",
    "sphere_exp",
    "sphere_log",
    "sphere_schild_ladder",
    "sphere_transport",
    "time_discrete_energy",
    "time_discrete_length",
]

LOCAL_DISTANCES = ("chord", "metric", "midpoint")
"""The kinds of :func:`local_distance`."""


# ======================================================================================
# input checks
# ======================================================================================

def _array(x, name, last=None, ndim=None):
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers") from None
    if last is not None and (a.ndim == 0 or a.shape[-1] != last):
        raise ValueError(f"{name} must have shape (..., {last}), got {a.shape}")
    if ndim is not None and a.ndim not in ndim:
        raise ValueError(f"{name} must have {' or '.join(map(str, ndim))} dimensions, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} has NaN or infinite entries")
    return a


def _steps(K, name="K", minimum=1):
    if isinstance(K, bool) or not isinstance(K, (int, np.integer)) or K < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {K!r}")
    return int(K)


def _kind(kind):
    if kind not in LOCAL_DISTANCES:
        raise ValueError(f"kind must be one of {LOCAL_DISTANCES}, got {kind!r}")
    return kind


def _on_sphere(p, name, tol=1e-9):
    p = _array(p, name, last=3)
    bad = np.abs(np.linalg.norm(p, axis=-1) - 1.0) > tol
    if np.any(bad):
        raise ValueError(f"{name} must lie on the unit sphere (|{name}| = 1 to {tol:g}); "
                         f"|{name}| = {np.linalg.norm(p, axis=-1)[bad].ravel()[0]!r}")
    return p


# ======================================================================================
# symbolic: Christoffel symbols
# ======================================================================================

def christoffel_symbols(surface):
    r"""Christoffel symbols of a parametrized surface from its metric, formula (**).

    Parameters
    ----------
    surface : ddg.surfaces.ParametricSurface

    Returns
    -------
    Gamma : sympy.Array of shape (2, 2, 2)
        ``Gamma[k, i, j]`` :math:`=\Gamma^k_{ij}`, symmetric in ``i, j``.

    Notes
    -----
    Prop. 5.4 with its indices restored (the printed formula is garbled):

    .. math:: \Gamma^k_{ij} = \tfrac12\sum_l g^{kl}\,(g_{jl,i} + g_{il,j} - g_{ij,l}).

    It follows from :math:`x_{,ij}\cdot x_{,l} = \sum_m\Gamma^m_{ij}g_{ml}` (*) by
    differentiating :math:`g_{ij} = x_{,i}\cdot x_{,j}` and combining ① − ② + ③ (the
    lecture's "① − ② − ③" has one sign wrong); :func:`christoffel_from_embedding` evaluates
    (*) directly.

    Examples
    --------
    >>> import sympy as sp
    >>> from ddg.surfaces import parametric_sphere
    >>> S = parametric_sphere()
    >>> G = christoffel_symbols(S)
    >>> sp.simplify(G[0, 0, 1] - sp.cot(S.v)), sp.simplify(G[1, 0, 0] + sp.sin(S.v) * sp.cos(S.v))
    (0, 0)
    """
    import sympy as sp

    q = (surface.u, surface.v)
    g = sp.Matrix(surface.first_fundamental_form)
    gi = sp.simplify(g.inv())
    out = [[[0] * 2 for _ in range(2)] for _ in range(2)]
    for k in range(2):
        for i in range(2):
            for j in range(2):
                out[k][i][j] = sp.simplify(sum(
                    gi[k, m] * (sp.diff(g[j, m], q[i]) + sp.diff(g[i, m], q[j]) - sp.diff(g[i, j], q[m]))
                    for m in range(2)) / 2)
    return sp.Array(out)


def christoffel_from_embedding(surface):
    r"""Christoffel symbols from the tangential part of the second derivatives, (*).

    Solves :math:`x_{,ij}\cdot x_{,l} = \sum_m \Gamma^m_{ij} g_{ml}` for :math:`\Gamma`:
    :math:`\Gamma^k_{ij} = \sum_l g^{kl}\,x_{,ij}\cdot x_{,l}`. Same shape and convention as
    :func:`christoffel_symbols`; the two agree (the derivation of Prop. 5.4).
    """
    import sympy as sp

    q = (surface.u, surface.v)
    X = sp.Matrix(surface.X)
    J = X.jacobian(q)
    gi = sp.simplify((J.T * J).inv())
    out = [[[0] * 2 for _ in range(2)] for _ in range(2)]
    for i in range(2):
        for j in range(2):
            xij = X.diff(q[i]).diff(q[j])
            proj = [(xij.T * J[:, m])[0] for m in range(2)]
            for k in range(2):
                out[k][i][j] = sp.simplify(sum(gi[k, m] * proj[m] for m in range(2)))
    return sp.Array(out)


# ======================================================================================
# numeric charts
# ======================================================================================

def _compile(args, exprs, shape):
    """A NumPy function of ``args`` returning the array ``exprs`` (flat list) of ``shape``."""
    import sympy as sp

    f = sp.lambdify(args, list(exprs), modules="numpy", cse=True)

    def run(*arrays):
        arrays = [np.asarray(a, dtype=float) for a in arrays]
        b = np.broadcast_shapes(*(a.shape for a in arrays))
        vals = [v if isinstance(v, np.ndarray) and v.shape == b and v.dtype == float
                else np.broadcast_to(np.asarray(v, dtype=float), b) for v in f(*arrays)]
        return np.stack(vals, axis=-1).reshape(b + shape)
    return run


@dataclass(frozen=True, eq=False)
class GeodesicChart:
    r"""A chart :math:`x(\xi)`, :math:`\xi = (u, v)`, compiled for geodesic calculus.

    Made by :func:`geodesic_chart`. Every method takes coordinates ``xi`` of shape
    ``(..., 2)``.

    Attributes
    ----------
    name : str
        ``"sphere"`` (:func:`ddg.surfaces.parametric_sphere`: ``u`` the longitude, ``v`` the
        polar angle from the south pole, singular at ``v = 0, π``) or ``"torus"``
        (:func:`ddg.surfaces.parametric_torus`: ``u`` around the axis, ``v`` around the tube).
    surface : ddg.surfaces.ParametricSurface
    params : tuple
        ``(radius,)`` or ``(R, r)``.
    """

    name: str
    surface: object
    params: tuple
    _f: dict = field(default_factory=dict, repr=False)

    def _xi(self, xi, name="xi"):
        xi = _array(xi, name, last=2)
        return xi[..., 0], xi[..., 1]

    def point(self, xi):
        """:math:`x(\\xi)`, shape ``(..., 3)``."""
        return self._f["x"](*self._xi(xi))

    def jacobian(self, xi):
        """:math:`[x_{,1}\\; x_{,2}]`, shape ``(..., 3, 2)``."""
        return self._f["J"](*self._xi(xi))

    def metric(self, xi):
        """:math:`g_{ij} = x_{,i}\\cdot x_{,j}`, shape ``(..., 2, 2)``."""
        return self._f["g"](*self._xi(xi))

    def christoffel(self, xi):
        """``Gamma[..., k, i, j]`` :math:`=\\Gamma^k_{ij}(\\xi)`, formula (**), shape ``(..., 2, 2, 2)``."""
        return self._f["Gamma"](*self._xi(xi))

    def coordinates(self, P, near=None):
        r"""Chart coordinates of points ``P`` ``(..., 3)`` on the surface.

        Angles are returned in :math:`(-\pi, \pi]` or, with ``near`` ``(..., 2)``, shifted by
        multiples of :math:`2\pi` to the copy nearest to ``near`` (for paths).
        """
        P = _array(P, "P", last=3)
        u = np.arctan2(P[..., 1], P[..., 0])
        if self.name == "sphere":
            v = np.arccos(np.clip(-P[..., 2] / self.params[0], -1.0, 1.0))
        else:
            R, _ = self.params
            v = np.arctan2(P[..., 2], np.hypot(P[..., 0], P[..., 1]) - R)
        xi = np.stack([u, v], axis=-1)
        if near is not None:
            near = _array(near, "near", last=2)
            periodic = np.array([True, self.name == "torus"])
            shift = np.round((near - xi) / (2 * np.pi)) * 2 * np.pi
            xi = xi + np.where(periodic, shift, 0.0)
        return xi

    def vector_coordinates(self, xi, V):
        r"""Coordinates :math:`g^{-1}J^\top V` of tangent vectors ``V`` ``(..., 3)`` at ``xi``."""
        J = self.jacobian(xi)
        V = _array(V, "V", last=3)
        return np.linalg.solve(np.swapaxes(J, -1, -2) @ J, (np.swapaxes(J, -1, -2) @ V[..., None]))[..., 0]

    def w(self, kind, y, z):
        """The local distance of ``kind`` (see :func:`local_distance`), shape ``(...)``."""
        return self._f["w", _kind(kind)][0](*self._xi(y, "y"), *self._xi(z, "z"))[..., 0]

    def w_derivatives(self, kind, y, z):
        """``(w, grad, hess)`` of :func:`local_distance` in ``(y, z)``: shapes ``(...)``,
        ``(..., 4)``, ``(..., 4, 4)``."""
        fw, fg, fh = self._f["w", _kind(kind)]
        a = (*self._xi(y, "y"), *self._xi(z, "z"))
        return fw(*a)[..., 0], fg(*a), fh(*a)

    def check_regular(self, xi, name="xi"):
        """Raise ``ValueError`` where the chart is singular (:math:`\\det g \\le 10^{-10}`)."""
        d = np.linalg.det(self.metric(xi))
        if np.any(d <= 1e-10):
            raise ValueError(f"{name} reaches a singular point of the {self.name} chart "
                             f"(det g = {d.min():.3g}; the sphere chart is singular at the poles)")


@lru_cache(maxsize=None)
def _chart(name, params):
    import sympy as sp

    surface = parametric_sphere(*params) if name == "sphere" else parametric_torus(*params)
    u, v = surface.u, surface.v
    X = sp.Matrix(surface.X)
    J = X.jacobian([u, v])
    g = J.T * J
    Gamma = christoffel_symbols(surface)
    f = {
        "x": _compile((u, v), list(X), (3,)),
        "J": _compile((u, v), list(J), (3, 2)),
        "g": _compile((u, v), list(g), (2, 2)),
        "Gamma": _compile((u, v), [Gamma[k, i, j] for k in range(2) for i in range(2) for j in range(2)],
                          (2, 2, 2)),
    }
    y1, y2, z1, z2 = sp.symbols("y1 y2 z1 z2", real=True)
    Xy = X.subs({u: y1, v: y2}, simultaneous=True)
    Xz = X.subs({u: z1, v: z2}, simultaneous=True)
    d = sp.Matrix([z1 - y1, z2 - y2])
    for kind in LOCAL_DISTANCES:
        if kind == "chord":
            w = sum((Xz[m] - Xy[m]) ** 2 for m in range(3))
        else:
            at = {u: y1, v: y2} if kind == "metric" else {u: (y1 + z1) / 2, v: (y2 + z2) / 2}
            w = (d.T * g.subs(at, simultaneous=True) * d)[0]
        args = (y1, y2, z1, z2)
        grad = [sp.diff(w, a) for a in args]
        hess = [sp.diff(gr, b) for gr in grad for b in args]
        f["w", kind] = (_compile(args, [w], (1,)), _compile(args, grad, (4,)), _compile(args, hess, (4, 4)))
    return GeodesicChart(name, surface, params, f)


def geodesic_chart(surface="sphere", *, radius=1.0, R=1.0, r=0.4):
    r"""The compiled chart of the sphere (of ``radius``) or the torus (radii ``R > r``).

    Built once per surface and parameters (sympy differentiation and compilation) and cached.

    Examples
    --------
    >>> C = geodesic_chart("sphere")
    >>> bool(np.allclose(C.metric([0.3, 1.0]), np.diag([np.sin(1.0) ** 2, 1.0])))
    True
    """
    if surface == "sphere":
        if not (np.isfinite(radius) and radius > 0):
            raise ValueError(f"radius must be positive, got {radius!r}")
        return _chart("sphere", (float(radius),))
    if surface == "torus":
        if not (np.isfinite(R) and np.isfinite(r) and 0 < r < R):
            raise ValueError(f"the torus needs 0 < r < R, got R = {R!r}, r = {r!r}")
        return _chart("torus", (float(R), float(r)))
    raise ValueError(f"surface must be 'sphere' or 'torus', got {surface!r}")


def _check_chart(chart):
    if not isinstance(chart, GeodesicChart):
        raise ValueError(f"chart must be a GeodesicChart (from geodesic_chart), got {type(chart).__name__}")
    return chart


# ======================================================================================
# continuous references: covariant derivative, geodesics, parallel transport
# ======================================================================================

def covariant_derivative(Gamma, W, dW, ydot):
    r"""The covariant derivative :math:`\frac{D}{dt}W = \dot W + \Gamma(W, \dot y)` (Def. 5.6).

    Parameters
    ----------
    Gamma : (..., d, d, d) array
        :math:`\Gamma^k_{ij}` at :math:`y(t)`, ``Gamma[..., k, i, j]``.
    W, dW, ydot : (..., d) arrays
        Coordinates of the field, of its derivative :math:`\dot w`, and of the velocity.

    Returns
    -------
    DW : (..., d) array
        :math:`\dot w^k + \sum_{ij}\Gamma^k_{ij}w^i\dot y^j`.
    """
    Gamma = _array(Gamma, "Gamma")
    W, dW, ydot = (_array(a, n) for a, n in ((W, "W"), (dW, "dW"), (ydot, "ydot")))
    d = Gamma.shape[-1]
    if Gamma.shape[-3:] != (d, d, d) or W.shape[-1] != d or dW.shape[-1] != d or ydot.shape[-1] != d:
        raise ValueError(f"Gamma must be (..., d, d, d) and W, dW, ydot (..., d); got {Gamma.shape}, "
                         f"{W.shape}, {dW.shape}, {ydot.shape}")
    return dW + np.einsum("...kij,...i,...j->...k", Gamma, W, ydot)


def geodesic_ode(chart, y0, v0, t_eval=(0.0, 1.0), *, rtol=1e-12, atol=1e-13):
    r"""The geodesic :math:`\ddot y^k + \Gamma^k_{ij}\dot y^i\dot y^j = 0` with
    :math:`y(0) = y_0`, :math:`\dot y(0) = v_0` (the geodesic equation; Def. 5.9), by
    ``scipy.integrate.solve_ivp`` (DOP853).

    Parameters
    ----------
    chart : GeodesicChart
    y0, v0 : (2,) arrays
        Start point and velocity in chart coordinates.
    t_eval : (n,) array, increasing, from 0
        Times at which the solution is returned; ``exp_{y0}(v0)`` is ``Y[-1]`` with
        ``t_eval = (0, 1)``.

    Returns
    -------
    Y, Ydot : (n, 2) arrays
    """
    from scipy.integrate import solve_ivp

    chart = _check_chart(chart)
    y0 = _array(y0, "y0", last=2, ndim=(1,))
    v0 = _array(v0, "v0", last=2, ndim=(1,))
    t = _array(t_eval, "t_eval", ndim=(1,))
    if t.size < 1 or t[0] != 0 or np.any(np.diff(t) <= 0):
        raise ValueError("t_eval must start at 0 and increase")
    chart.check_regular(y0, "y0")

    def rhs(_, s):
        y, v = s[:2], s[2:]
        return np.concatenate([v, -np.einsum("kij,i,j->k", chart.christoffel(y), v, v)])

    if t[-1] == 0:
        return y0[None].copy(), v0[None].copy()
    sol = solve_ivp(rhs, (0.0, t[-1]), np.concatenate([y0, v0]), method="DOP853", t_eval=t,
                    rtol=rtol, atol=atol)
    if not sol.success or not np.isfinite(sol.y).all():
        raise ValueError(f"the geodesic ODE failed ({sol.message}); it may run into a chart singularity")
    chart.check_regular(sol.y[:2].T, "the geodesic")
    return sol.y[:2].T, sol.y[2:].T


def parallel_transport_ode(chart, path, W0, t_eval=(0.0, 1.0), *, rtol=1e-12, atol=1e-13):
    r"""Parallel transport :math:`\dot W + \Gamma_{y(t)}(W, \dot y) = 0`, :math:`W(0) = W_0`
    (Prop. 5.7), by ``solve_ivp`` (DOP853).

    Parameters
    ----------
    chart : GeodesicChart
    path : callable
        ``path(t) -> (y, ydot)``, two ``(2,)`` arrays: the curve and its velocity.
    W0 : (2,) array
        The vector at ``y(0)``, in coordinates.
    t_eval : (n,) array, increasing, from 0

    Returns
    -------
    W : (n, 2) array
        The parallel field at the times ``t_eval``.
    """
    from scipy.integrate import solve_ivp

    chart = _check_chart(chart)
    if not callable(path):
        raise ValueError("path must be a callable t -> (y, ydot)")
    W0 = _array(W0, "W0", last=2, ndim=(1,))
    t = _array(t_eval, "t_eval", ndim=(1,))
    if t.size < 1 or t[0] != 0 or np.any(np.diff(t) <= 0):
        raise ValueError("t_eval must start at 0 and increase")

    def rhs(s, W):
        y, yd = path(s)
        return -np.einsum("kij,i,j->k", chart.christoffel(np.asarray(y, float)), W, np.asarray(yd, float))

    if t[-1] == 0:
        return W0[None].copy()
    sol = solve_ivp(rhs, (0.0, t[-1]), W0, method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    if not sol.success or not np.isfinite(sol.y).all():
        raise ValueError(f"the transport ODE failed ({sol.message})")
    return sol.y.T


def _path_samples(path, t):
    if not callable(path):
        raise ValueError("path must be a callable t -> (y, ydot) on arrays of times")
    out = path(t)
    if not isinstance(out, tuple) or len(out) != 2:
        raise ValueError("path(t) must return the pair (y, ydot)")
    y = _array(out[0], "path(t)[0]", last=2)
    yd = _array(out[1], "path(t)[1]", last=2)
    if y.shape != (t.size, 2) or yd.shape != (t.size, 2):
        raise ValueError(f"path(t) must return two ({t.size}, 2) arrays for {t.size} times, got "
                         f"{y.shape} and {yd.shape}")
    return y, yd


def _gauss(n):
    x, wq = np.polynomial.legendre.leggauss(n)
    return (x + 1) / 2, wq / 2


def curve_length(chart, path, n=64):
    r""":math:`L[y] = \int_0^1\sqrt{g_{y}(\dot y, \dot y)}\,dt` by ``n``-point Gauss–Legendre.

    ``path(t)`` takes an array of times ``(n,)`` and returns ``(y, ydot)``, two ``(n, 2)``
    arrays. :math:`L \le \sqrt{E}` (Cauchy–Schwarz), with equality at constant speed.
    """
    chart = _check_chart(chart)
    t, wq = _gauss(_steps(n, "n"))
    y, yd = _path_samples(path, t)
    speed2 = np.einsum("ni,nij,nj->n", yd, chart.metric(y), yd)
    return float(wq @ np.sqrt(speed2))


def curve_energy(chart, path, n=64):
    r""":math:`E[y] = \int_0^1 g_{y}(\dot y, \dot y)\,dt` by ``n``-point Gauss–Legendre (see
    :func:`curve_length`)."""
    chart = _check_chart(chart)
    t, wq = _gauss(_steps(n, "n"))
    y, yd = _path_samples(path, t)
    return float(wq @ np.einsum("ni,nij,nj->n", yd, chart.metric(y), yd))


# ======================================================================================
# local distances and time-discrete length and energy
# ======================================================================================

def local_distance(chart, y, z, kind="chord", *, derivatives=False):
    r"""A local approximation :math:`w(y, z)` of :math:`\operatorname{dist}^2(y, z)` in a chart.

    Parameters
    ----------
    chart : GeodesicChart
    y, z : (..., 2) arrays
        Chart coordinates.
    kind : {"chord", "metric", "midpoint"}
        ``"chord"``: :math:`|x(z) - x(y)|^2` (symmetric); ``"metric"``: the lecture's
        :math:`g_y(z - y, z - y)` (not symmetric); ``"midpoint"``:
        :math:`g_{(y+z)/2}(z - y, z - y)` (symmetric).
    derivatives : bool
        Also return the gradient ``(..., 4)`` and the Hessian ``(..., 4, 4)`` in
        :math:`(y^1, y^2, z^1, z^2)` (exact: differentiated symbolically).

    Notes
    -----
    Each kind satisfies :math:`w = \operatorname{dist}^2 + O(\operatorname{dist}^3)` and so the
    consistency conditions of Thm 5.11: :math:`w(y, y) = 0`, :math:`w_{,2}[y, y] = 0`,
    :math:`w_{,22}[y, y] = 2g_y`. The lecture prints :math:`\frac12 g_y(z - y, z - y)`, whose
    second derivative is :math:`g_y`: a factor 2 too small.
    """
    chart = _check_chart(chart)
    if derivatives:
        return chart.w_derivatives(kind, y, z)
    return chart.w(kind, y, z)


def time_discrete_length(w_steps):
    r""":math:`L^K = \sum_{k=1}^K\sqrt{w(y_{k-1}, y_k)}` from the ``(K,)`` values of ``w`` (Def. 5.12).

    Examples
    --------
    >>> time_discrete_length([1.0, 4.0]), time_discrete_energy([1.0, 4.0])
    (3.0, 10.0)
    """
    w = _array(w_steps, "w_steps", ndim=(1,))
    if w.size == 0 or np.any(w < 0):
        raise ValueError("w_steps must be a non-empty array of non-negative values")
    return float(np.sum(np.sqrt(w)))


def time_discrete_energy(w_steps):
    r""":math:`E^K = K\sum_{k=1}^K w(y_{k-1}, y_k)` from the ``(K,)`` values of ``w`` (Def. 5.12).

    By Cauchy–Schwarz :math:`L^K \le \sqrt{E^K}`, with equality iff all steps have the same
    :math:`w`.
    """
    w = _array(w_steps, "w_steps", ndim=(1,))
    if w.size == 0 or np.any(w < 0):
        raise ValueError("w_steps must be a non-empty array of non-negative values")
    return float(w.size * np.sum(w))


def _path(Y, d, name="Y"):
    Y = _array(Y, name, last=d, ndim=(2,))
    if Y.shape[0] < 2:
        raise ValueError(f"{name} must have at least two points (K >= 1), got shape {Y.shape}")
    return Y


def chart_path_energy(chart, Y, kind="chord", *, derivatives=False):
    r"""The discrete path energy :math:`E^K = K\sum_k w(y_{k-1}, y_k)` in a chart.

    Parameters
    ----------
    chart : GeodesicChart
    Y : (K + 1, 2) array
        The discrete path; ``Y[0]`` and ``Y[K]`` are the fixed end points.
    kind : str
        See :func:`local_distance`.
    derivatives : bool
        Also return the gradient ``(2(K - 1),)`` and the dense Hessian
        ``(2(K - 1), 2(K - 1))`` with respect to the free points ``Y[1:K]`` (flattened row by
        row); block tridiagonal, assembled from the exact derivatives of ``w``.

    Returns
    -------
    E : float
    grad, hess : arrays, with ``derivatives=True``
    """
    chart = _check_chart(chart)
    Y = _path(Y, 2)
    K = Y.shape[0] - 1
    if not derivatives:
        return float(K * np.sum(chart.w(kind, Y[:-1], Y[1:])))
    w, g, H = chart.w_derivatives(kind, Y[:-1], Y[1:])
    n = K + 1
    G = np.zeros((n, 2))
    HH = np.zeros((n, 2, n, 2))
    for k in range(K):
        G[k] += g[k, :2]
        G[k + 1] += g[k, 2:]
        Hk = H[k].reshape(2, 2, 2, 2)           # (a, i, b, j): a, b in {y_{k}, y_{k+1}}
        for a in range(2):
            for b in range(2):
                HH[k + a, :, k + b, :] += Hk[a, :, b, :]
    G, HH = K * G[1:-1].ravel(), K * HH[1:-1, :, 1:-1, :].reshape(2 * (K - 1), 2 * (K - 1))
    return float(K * np.sum(w)), G, HH


def _newton(fun, x0, tol, max_iter, what, bandwidth=3):
    """Damped Newton with a shift when the Hessian is not positive definite.

    The Hessian is factored as a symmetric band matrix of half-bandwidth ``bandwidth``
    (block tridiagonal with 2 × 2 blocks: 3), in O(n). Stops when ``|grad| <= tol`` or when
    a full Newton step (unshifted Hessian) no longer changes ``x`` beyond its rounding (the
    gradient of a long path cannot drop below the rounding of its ``K`` terms)."""
    from scipy.linalg import LinAlgError, cho_solve_banded, cholesky_banded

    def banded(H, shift):
        u = min(bandwidth, len(H) - 1)
        ab = np.zeros((u + 1, len(H)))
        for k in range(u + 1):
            ab[u - k, k:] = np.diagonal(H, k)
        ab[u] += shift
        return ab

    x = x0.copy()
    f, g, H = fun(x)
    for it in range(max_iter):
        gn = np.linalg.norm(g)
        if gn <= tol:
            return x, it
        shift = 0.0
        while True:
            try:
                c = cholesky_banded(banded(H, shift), check_finite=False)
                break
            except LinAlgError:
                shift = max(2 * shift, 1e-8 * max(1.0, np.abs(H).max()))
        dx = -cho_solve_banded((c, False), g, check_finite=False)
        if shift == 0.0 and np.abs(dx).max() <= 8 * np.finfo(float).eps * max(1.0, np.abs(x).max()):
            return x, it                 # the Newton step is below the rounding of x
        s = 1.0
        while s > 1e-12:
            fn, gn_, Hn = fun(x + s * dx)
            if np.isfinite(fn) and fn <= f + 1e-4 * s * (g @ dx) + 1e-14 * abs(f):
                break
            s /= 2
        x, f, g, H = x + s * dx, fn, gn_, Hn
    if np.linalg.norm(g) <= 100 * tol:
        return x, max_iter
    raise ValueError(f"{what}: Newton did not converge in {max_iter} iterations "
                     f"(|grad| = {np.linalg.norm(g):.3g})")


def chart_discrete_geodesic(chart, y0, yK, K, kind="chord", *, Y_init=None, tol=1e-13, max_iter=50):
    r"""A discrete geodesic of order ``K``: the minimizer of :math:`E^K` with fixed end points
    (Def. 5.12), by Newton's method on the ``K − 1`` free points.

    Parameters
    ----------
    chart : GeodesicChart
    y0, yK : (2,) arrays
        End points in chart coordinates (for periodic coordinates, the copy of ``yK`` chosen
        says which way round the path goes).
    K : int >= 1
    kind : str
        See :func:`local_distance`.
    Y_init : (K + 1, 2) array, optional
        Initial path (default: the straight line in the chart).
    tol : float
        Stop when :math:`|\nabla E^K| \le` ``tol`` ·max(1, E^K).

    Returns
    -------
    Y : (K + 1, 2) array
        Satisfies :math:`\partial_2 w[y_{k-1}, y_k] + \partial_1 w[y_k, y_{k+1}] = 0`,
        :math:`k = 1, \dots, K-1` (the necessary conditions (*) of Def. 5.18).
    """
    chart = _check_chart(chart)
    y0 = _array(y0, "y0", last=2, ndim=(1,))
    yK = _array(yK, "yK", last=2, ndim=(1,))
    K = _steps(K)
    _kind(kind)
    if Y_init is None:
        Y = y0 + np.linspace(0, 1, K + 1)[:, None] * (yK - y0)
    else:
        Y = _path(Y_init, 2, "Y_init").copy()
        if Y.shape[0] != K + 1:
            raise ValueError(f"Y_init must have K + 1 = {K + 1} points, got {Y.shape[0]}")
        Y[0], Y[-1] = y0, yK
    chart.check_regular(Y, "the initial path")
    if K == 1:
        return Y

    def fun(z):
        Z = Y.copy()
        Z[1:-1] = z.reshape(K - 1, 2)
        return chart_path_energy(chart, Z, kind, derivatives=True)

    scale = max(1.0, chart_path_energy(chart, Y, kind))
    z, _ = _newton(fun, Y[1:-1].ravel(), tol * scale, max_iter, "chart_discrete_geodesic")
    Y[1:-1] = z.reshape(K - 1, 2)
    chart.check_regular(Y, "the discrete geodesic")
    return Y


def chart_discrete_log(chart, p, q, K, kind="chord"):
    r"""The discrete logarithm :math:`(\frac1K\mathrm{LOG})_p(q) = y_1 - y_0` (Def. 5.19).

    :math:`(y_0, \dots, y_K)` is the discrete geodesic from ``p`` to ``q``
    (:func:`chart_discrete_geodesic`); ``K`` times the result approximates
    :math:`\log_p(q)` (in chart coordinates).

    Returns
    -------
    V : (2,) array
    """
    Y = chart_discrete_geodesic(chart, p, q, K, kind)
    return Y[1] - Y[0]


def _exp2(chart, y0, y1, kind, tol=1e-14, max_iter=50):
    r"""Solve :math:`\partial_2 w[y_0, y_1] + \partial_1 w[y_1, y_2] = 0` for :math:`y_2`
    (Newton; the Jacobian is :math:`w_{,12}[y_1, y_2]`), started at :math:`2y_1 - y_0`."""
    _, g01, _ = chart.w_derivatives(kind, y0, y1)
    y2 = 2 * y1 - y0
    scale = max(1.0, np.abs(g01).max())
    for _ in range(max_iter):
        _, g12, H12 = chart.w_derivatives(kind, y1, y2)
        F = g01[2:] + g12[:2]
        if np.linalg.norm(F) <= tol * scale:
            return y2
        y2 = y2 - np.linalg.solve(H12[:2, 2:], F)
    raise ValueError(f"EXP²: Newton did not converge (residual {np.linalg.norm(F):.3g}); the step "
                     f"y1 − y0 may be too large")


def chart_discrete_exp(chart, y0, V1, K, kind="chord"):
    r"""The discrete exponential map :math:`\mathrm{EXP}^k_{y_0}(V_1)`, :math:`k = 0..K`
    (Def. 5.20).

    :math:`y_1 = y_0 + V_1`; each further point solves
    :math:`\partial_2 w[y_{k-2}, y_{k-1}] + \partial_1 w[y_{k-1}, y_k] = 0`
    (:math:`\mathrm{EXP}^2_{y_{k-2}}(y_{k-1} - y_{k-2})`), so that every three consecutive
    points form a discrete geodesic of order 2. :math:`\mathrm{EXP}^K_{y_0}(V/K) \to
    \exp_{y_0}(V)`.

    Returns
    -------
    Y : (K + 1, 2) array
        ``Y[k]`` :math:`=\mathrm{EXP}^k_{y_0}(V_1)`.
    """
    chart = _check_chart(chart)
    y0 = _array(y0, "y0", last=2, ndim=(1,))
    V1 = _array(V1, "V1", last=2, ndim=(1,))
    K = _steps(K)
    _kind(kind)
    Y = np.empty((K + 1, 2))
    Y[0], Y[1] = y0, y0 + V1
    chart.check_regular(Y[:2], "y0, y0 + V1")
    for k in range(2, K + 1):
        Y[k] = _exp2(chart, Y[k - 2], Y[k - 1], kind)
        chart.check_regular(Y[k], "EXP")
    return Y


def _midpoint(chart, a, b, kind):
    """The middle point of the discrete geodesic of order 2 from a to b."""
    return chart_discrete_geodesic(chart, a, b, 2, kind)[1]


def chart_schild_ladder(chart, Y, xi0, kind="chord"):
    r"""Discrete parallel transport of a displacement along a discrete path by Schild's
    ladder (Def. 5.21), in a chart.

    For :math:`h = 1, \dots, K`, with :math:`y^P_0 = y_0 + \xi_0`:

    .. math::

        y^c_h = y^P_{h-1} + (\tfrac12\mathrm{LOG})_{y^P_{h-1}}(y_h), \qquad
        y^P_h = \mathrm{EXP}^2_{y_{h-1}}(y^c_h - y_{h-1}), \qquad \xi_h = y^P_h - y_h.

    The lecture prints :math:`\mathrm{EXP}^2_{y^c_{h-1}}(y^c_h - y^c_{h-1})`; the rung of the
    ladder starts at :math:`y_{h-1}` (Schild's construction ②; :math:`y^c_0` is not
    defined).

    Parameters
    ----------
    Y : (K + 1, 2) array
        The discrete path.
    xi0 : (2,) array
        A small displacement at ``Y[0]``; :math:`K\,P(\xi/K) \to P(\xi)`.

    Returns
    -------
    xi : (K + 1, 2) array
        The transported displacements :math:`\xi_h`.
    """
    chart = _check_chart(chart)
    Y = _path(Y, 2)
    xi0 = _array(xi0, "xi0", last=2, ndim=(1,))
    _kind(kind)
    chart.check_regular(Y, "Y")
    out = np.empty_like(Y)
    out[0] = xi0
    yP = Y[0] + xi0
    for h in range(1, Y.shape[0]):
        yc = _midpoint(chart, yP, Y[h], kind)
        yP = _exp2(chart, Y[h - 1], yc, kind)
        out[h] = yP - Y[h]
    return out


# ======================================================================================
# the unit sphere in space, squared chord
# ======================================================================================

def sphere_distance(p, q):
    r"""Great-circle distance :math:`\theta = \operatorname{atan2}(|p\times q|, p\cdot q)` on the
    unit sphere; ``p, q`` ``(..., 3)``."""
    p, q = _on_sphere(p, "p"), _on_sphere(q, "q")
    return np.arctan2(np.linalg.norm(np.cross(p, q), axis=-1), np.sum(p * q, axis=-1))


def sphere_exp(p, V):
    r"""The exponential map of the unit sphere, :math:`\exp_p(V) = \cos|V|\,p +
    \sin|V|\,V/|V|`, for tangent ``V`` (:math:`V\cdot p = 0`); ``p, V`` ``(..., 3)``."""
    p = _on_sphere(p, "p")
    V = _array(V, "V", last=3)
    if np.any(np.abs(np.sum(p * V, axis=-1)) > 1e-9 * (1 + np.linalg.norm(V, axis=-1))):
        raise ValueError("V must be tangent at p (V·p = 0)")
    n = np.linalg.norm(V, axis=-1, keepdims=True)
    sinc = np.where(n > 0, np.sin(n) / np.where(n > 0, n, 1.0), 1.0)
    return np.cos(n) * p + sinc * V


def sphere_log(p, q):
    r"""The logarithm of the unit sphere: the tangent vector at ``p`` of length
    :math:`\theta` = :func:`sphere_distance` pointing to ``q``,
    :math:`\log_p(q) = \theta\,(q - (p\cdot q)p)/|q - (p\cdot q)p|`. Undefined at the
    antipode (``ValueError``).

    Examples
    --------
    >>> p, q = np.array([1.0, 0, 0]), np.array([0, 0, 1.0])
    >>> V = sphere_log(p, q)
    >>> bool(np.allclose(V, [0, 0, np.pi / 2]) and np.allclose(sphere_exp(p, V), q))
    True
    >>> bool(np.allclose(sphere_transport(p, q, V), [-np.pi / 2, 0, 0]))
    True
    """
    p, q = _on_sphere(p, "p"), _on_sphere(q, "q")
    theta = sphere_distance(p, q)
    if np.any(theta > np.pi - 1e-8):
        raise ValueError("sphere_log is not defined for antipodal points")
    t = q - np.sum(p * q, axis=-1, keepdims=True) * p
    n = np.linalg.norm(t, axis=-1, keepdims=True)
    return np.where(n > 0, theta[..., None] * t / np.where(n > 0, n, 1.0), 0.0)


def sphere_transport(p, q, W):
    r"""Parallel transport of a tangent vector ``W`` at ``p`` to ``q`` along the shortest
    great circle: the rotation about :math:`p\times q` taking ``p`` to ``q`` (Rodrigues),
    applied to ``W``. ``(..., 3)`` arrays."""
    p, q = _on_sphere(p, "p"), _on_sphere(q, "q")
    W = _array(W, "W", last=3)
    theta = sphere_distance(p, q)
    if np.any(theta > np.pi - 1e-8):
        raise ValueError("sphere_transport is not defined for antipodal points")
    a = np.cross(p, q)
    n = np.linalg.norm(a, axis=-1, keepdims=True)
    k = np.where(n > 0, a / np.where(n > 0, n, 1.0), 0.0)
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    kW = np.sum(k * W, axis=-1, keepdims=True)
    return c * W + s * np.cross(k, W) + (1 - c) * kW * k


def sphere_displacement(p, V):
    r"""The chord :math:`y_1 - p` with :math:`|y_1| = 1` whose tangential part is ``V``:
    :math:`V + (\sqrt{1 - |V|^2} - 1)\,p` (needs :math:`|V| < 1`). The inverse of projecting a
    discrete LOG onto :math:`T_pS^2`."""
    p = _on_sphere(p, "p")
    V = _array(V, "V", last=3)
    n2 = np.sum(V * V, axis=-1, keepdims=True)
    if np.any(n2 >= 1):
        raise ValueError("|V| must be < 1 for a displacement on the unit sphere")
    if np.any(np.abs(np.sum(p * V, axis=-1)) > 1e-9):
        raise ValueError("V must be tangent at p (V·p = 0)")
    return V + (np.sqrt(1 - n2) - 1) * p


def discrete_sphere_geodesic(p, q, K, *, tol=1e-14, max_iter=50):
    r"""The discrete geodesic of order ``K`` on the unit sphere for :math:`w = |y - \tilde y|^2`.

    Minimizes :math:`E^K = K\sum_k|y_k - y_{k-1}|^2` over :math:`y_1, \dots, y_{K-1}` with
    :math:`|y_k|^2 = 1` by Newton's method on the Lagrangian
    :math:`E^K + \sum_k\lambda_k(|y_k|^2 - 1)` (the KKT system with the exact Hessian, a band
    matrix of half-bandwidth 4 when the unknowns are ordered point by point; started from the
    normalized chord). The answer is known: the points are equally spaced on the great
    circle, and :math:`L^K = 2K\sin(\theta/2K)`, :math:`E^K = 4K^2\sin^2(\theta/2K)`.

    Parameters
    ----------
    p, q : (3,) arrays on the unit sphere, not antipodal
    K : int >= 1

    Returns
    -------
    Y : (K + 1, 3) array

    Examples
    --------
    >>> p, q = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    >>> Y = discrete_sphere_geodesic(p, q, 4)
    >>> L = time_discrete_length(np.sum(np.diff(Y, axis=0) ** 2, axis=1))
    >>> bool(abs(L - 8 * np.sin(np.pi / 16)) < 1e-12)
    True
    """
    p, q = _on_sphere(p, "p"), _on_sphere(q, "q")
    if p.shape != (3,) or q.shape != (3,):
        raise ValueError("p and q must have shape (3,)")
    K = _steps(K)
    if float(p @ q) < -1 + 1e-10:
        raise ValueError("p and q are antipodal: the discrete geodesic is not unique")
    t = np.linspace(0, 1, K + 1)[:, None]
    Y = (1 - t) * p + t * q
    Y /= np.linalg.norm(Y, axis=1, keepdims=True)
    if K == 1:
        return Y
    from scipy.linalg import solve_banded

    m = K - 1
    lam = np.full(m, -K * 2 * (1 - np.cos(np.arccos(np.clip(p @ q, -1, 1)) / K)))
    # unknowns interleaved per point, (y_k, lambda_k): the KKT matrix has half-bandwidth 4
    n = 4 * m
    for it in range(max_iter):
        Z = Y[1:-1]
        grad = 2 * K * (2 * Z - Y[:-2] - Y[2:]) + 2 * lam[:, None] * Z
        cons = np.sum(Z * Z, axis=1) - 1
        res = np.concatenate([grad, cons[:, None]], axis=1).ravel()
        if np.abs(res).max() <= tol * max(1.0, K):
            return Y
        ab = np.zeros((9, n))                        # ab[4 + i - j, j] = KKT[i, j]
        idx = 4 * np.arange(m)
        for c in range(3):
            ab[4, idx + c] = 4 * K + 2 * lam          # ∂²/∂y_k²: 2K·2 + 2λ_k
            ab[4 + 3 - c, idx + c] = 2 * Z[:, c]      # row λ_k, column y_k^c
            ab[4 + c - 3, idx + 3] = 2 * Z[:, c]      # row y_k^c, column λ_k
            ab[4 + 4, idx[:-1] + c] = -2 * K          # row y_{k+1}^c, column y_k^c
            ab[4 - 4, idx[1:] + c] = -2 * K           # row y_k^c, column y_{k+1}^c
        d = solve_banded((4, 4), ab, -res, check_finite=False).reshape(m, 4)
        Y[1:-1] += d[:, :3]
        lam = lam + d[:, 3]
    raise ValueError(f"discrete_sphere_geodesic: Newton did not converge (residual {np.abs(res).max():.3g})")


def sphere_discrete_log(p, q, K):
    r"""The discrete logarithm :math:`(\frac1K\mathrm{LOG})_p(q) = y_1 - y_0` on the unit sphere
    (Def. 5.19, squared chord): a chord of :math:`\mathbb R^3`. ``K`` times its tangential part
    approximates :math:`\log_p(q)` with error :math:`O(K^{-2})`; its normal part
    :math:`K(\cos(\theta/K) - 1)\,p = O(K^{-1})`."""
    Y = discrete_sphere_geodesic(p, q, K)
    return Y[1] - Y[0]


def _sphere_exp2(y0, y1):
    r""":math:`\mathrm{EXP}^2_{y_0}(y_1 - y_0)` for the squared chord: the condition
    :math:`2(y_1 - y_0) + 2(y_1 - y_2) \perp T_{y_1}S^2` with :math:`|y_2| = 1` gives
    :math:`y_2 = 2(y_0\cdot y_1)\,y_1 - y_0` (the other root is :math:`-y_0`). Evaluated with
    :math:`y_1/|y_1|`, a reflection, so that rounding errors in :math:`|y_1|` do not grow along
    the recursion (the plain formula gives :math:`|y_2|^2 - 1 = 4c^2(|y_1|^2 - 1)`,
    :math:`c = y_0\cdot y_1 \approx 1`: the error grows by about 4 per step)."""
    u = y1 / np.linalg.norm(y1, axis=-1, keepdims=True)
    return 2 * np.sum(y0 * u, axis=-1, keepdims=True) * u - y0


def sphere_discrete_exp(p, V1, K):
    r"""The discrete exponential map on the unit sphere for the squared chord (Def. 5.20):
    ``Y[k]`` :math:`=\mathrm{EXP}^k_p(V_1)`, ``Y`` ``(K + 1, 3)``.

    ``V1`` is the chord :math:`y_1 - p` (``|p + V1| = 1``; :func:`sphere_displacement` makes
    one from a tangent vector). :math:`\mathrm{EXP}^2` has the closed form
    :math:`y_{k} = 2(y_{k-2}\cdot y_{k-1})\,y_{k-1} - y_{k-2}`: the reflection of
    :math:`y_{k-2}` in the axis through :math:`y_{k-1}`, which continues the great circle with
    the same step.
    """
    p = _on_sphere(p, "p")
    V1 = _array(V1, "V1", last=3, ndim=(1,))
    if p.shape != (3,):
        raise ValueError("p must have shape (3,)")
    K = _steps(K)
    y1 = _on_sphere(p + V1, "p + V1")
    Y = np.empty((K + 1, 3))
    Y[0], Y[1] = p, y1
    for k in range(2, K + 1):
        Y[k] = _sphere_exp2(Y[k - 2], Y[k - 1])
    return Y


def sphere_schild_ladder(Y, xi0):
    r"""Discrete parallel transport by Schild's ladder on the unit sphere, squared chord
    (Def. 5.21; see :func:`chart_schild_ladder` for the corrected printed index).

    For the squared chord both steps are closed forms: the middle point of the discrete
    geodesic of order 2 from :math:`a` to :math:`b` is :math:`(a + b)/|a + b|`, and
    :math:`\mathrm{EXP}^2` is the reflection of :func:`sphere_discrete_exp`:

    .. math::

        y^c_h = \frac{y^P_{h-1} + y_h}{|y^P_{h-1} + y_h|}, \qquad
        y^P_h = 2(y_{h-1}\cdot y^c_h)\,y^c_h - y_{h-1}, \qquad \xi_h = y^P_h - y_h.

    Parameters
    ----------
    Y : (K + 1, 3) array on the unit sphere
        The discrete path.
    xi0 : (3,) array
        A chord displacement at ``Y[0]`` (``|Y[0] + xi0| = 1``).

    Returns
    -------
    xi : (K + 1, 3) array
    """
    Y = _on_sphere(_path(Y, 3), "Y")
    xi0 = _array(xi0, "xi0", last=3, ndim=(1,))
    yP = _on_sphere(Y[0] + xi0, "Y[0] + xi0")
    out = np.empty_like(Y)
    out[0] = xi0
    for h in range(1, Y.shape[0]):
        s = yP + Y[h]
        ns = np.linalg.norm(s)
        if ns < 1e-12:
            raise ValueError(f"Schild's ladder: y^P_{h - 1} and y_{h} are antipodal")
        yc = s / ns
        yP = _sphere_exp2(Y[h - 1], yc)
        out[h] = yP - Y[h]
    return out


# ======================================================================================
# the plane with a hole: minimizers of E^K and L^K
# ======================================================================================

def annulus_geodesic_length(a, b, r):
    r"""The distance of :math:`a, b` in :math:`\mathbb R^2\setminus B_r(0)`: :math:`|a - b|` if
    the segment misses the disk, else the two tangent segments and the arc between them,
    :math:`\sqrt{|a|^2 - r^2} + \sqrt{|b|^2 - r^2} + r(\angle(a, b) - \arccos\frac{r}{|a|} -
    \arccos\frac{r}{|b|})`."""
    a = _array(a, "a", last=2, ndim=(1,))
    b = _array(b, "b", last=2, ndim=(1,))
    r = float(r)
    if not r > 0:
        raise ValueError(f"r must be positive, got {r!r}")
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if na < r or nb < r:
        raise ValueError("a and b must lie outside the open disk B_r(0)")
    d = b - a
    t = np.clip(-(a @ d) / (d @ d), 0, 1) if d @ d > 0 else 0.0
    if np.linalg.norm(a + t * d) >= r:
        return float(np.linalg.norm(d))
    ang = np.arctan2(abs(a[0] * b[1] - a[1] * b[0]), a @ b)
    return float(np.sqrt(na ** 2 - r ** 2) + np.sqrt(nb ** 2 - r ** 2)
                 + r * (ang - np.arccos(r / na) - np.arccos(r / nb)))


def _annulus_objective(a, b, z, objective):
    """E^K or L^K of the chain a, Z, b with Z in polar coordinates z = (rho, phi), and its
    gradient in z (the objective of :func:`annulus_discrete_path`)."""
    m = z.size // 2
    K = m + 1
    rho, phi = z[:m], z[m:]
    Z = np.stack([rho * np.cos(phi), rho * np.sin(phi)], axis=1)
    P = np.vstack([a, Z, b])
    D = P[1:] - P[:-1]
    if objective == "energy":
        f = K * np.sum(D * D)
        gD = 2 * K * D
    else:
        n = np.sqrt(np.sum(D * D, axis=1) + 1e-300)
        f = np.sum(n)
        gD = D / n[:, None]
    gZ = gD[:-1] - gD[1:]
    c, s = np.cos(phi), np.sin(phi)
    grho = gZ[:, 0] * c + gZ[:, 1] * s
    gphi = rho * (-gZ[:, 0] * s + gZ[:, 1] * c)
    return f, np.concatenate([grho, gphi])


def annulus_discrete_path(a, b, K, r, objective="energy", *, Y_init=None, tol=1e-12):
    r"""A minimizer of :math:`E^K` or :math:`L^K` (Def. 5.12) for :math:`w = |y - \tilde y|^2`
    in :math:`M = \mathbb R^2\setminus B_r(0)` with end points ``a``, ``b``.

    The free points are written in polar coordinates :math:`(\rho, \varphi)` with the bound
    :math:`\rho \ge r` and the objective minimized by L-BFGS-B (exact gradients). Only the
    points must lie in :math:`M`, not the segments between them: :math:`L^K \ge |a - b|` by the
    triangle inequality, and any chain along the segment :math:`[a, b]` that steps across the
    hole attains it, so minimizers of :math:`L^K` are not related to geodesics, while a jump of
    length :math:`\ge 2r` costs :math:`E^K \ge 4Kr^2`, so minimizers of :math:`E^K` go round.

    Parameters
    ----------
    a, b : (2,) arrays outside the disk
    K : int >= 1
    r : float > 0
    objective : {"energy", "length"}
    Y_init : (K + 1, 2) array, optional
        Start (default: the spiral round the hole the short way, from ``a`` to ``b``, radius
        and angle interpolated linearly).

    Returns
    -------
    Y : (K + 1, 2) array
    """
    from scipy.optimize import minimize

    a = _array(a, "a", last=2, ndim=(1,))
    b = _array(b, "b", last=2, ndim=(1,))
    K = _steps(K)
    r = float(r)
    if not r > 0:
        raise ValueError(f"r must be positive, got {r!r}")
    if min(np.linalg.norm(a), np.linalg.norm(b)) < r:
        raise ValueError("a and b must lie outside the open disk B_r(0)")
    if objective not in ("energy", "length"):
        raise ValueError(f"objective must be 'energy' or 'length', got {objective!r}")
    if Y_init is None:
        pa = np.arctan2(a[1], a[0])
        pb = pa + np.angle(np.exp(1j * (np.arctan2(b[1], b[0]) - pa)))
        t = np.linspace(0, 1, K + 1)
        rho = (1 - t) * np.linalg.norm(a) + t * np.linalg.norm(b)
        phi = (1 - t) * pa + t * pb
        Y0 = np.stack([rho * np.cos(phi), rho * np.sin(phi)], axis=1)
    else:
        Y0 = _path(Y_init, 2, "Y_init")
        if Y0.shape[0] != K + 1:
            raise ValueError(f"Y_init must have K + 1 = {K + 1} points")
    if K == 1:
        return np.stack([a, b])
    rho0 = np.maximum(np.linalg.norm(Y0[1:-1], axis=1), r)
    phi0 = np.unwrap(np.arctan2(Y0[:, 1], Y0[:, 0]))[1:-1]

    def fun(z):
        return _annulus_objective(a, b, z, objective)

    bounds = [(r, None)] * (K - 1) + [(None, None)] * (K - 1)
    res = minimize(fun, np.concatenate([rho0, phi0]), jac=True, method="L-BFGS-B", bounds=bounds,
                   options={"ftol": tol, "gtol": tol, "maxiter": 20000, "maxcor": 30})
    if res.status == 1:
        raise ValueError(f"annulus_discrete_path: L-BFGS-B reached its iteration limit ({res.message})")
    rho, phi = res.x[:K - 1], res.x[K - 1:]
    return np.vstack([a, np.stack([rho * np.cos(phi), rho * np.sin(phi)], axis=1), b])
