r"""Fast numerical companions of :mod:`ddg.surfaces` (chapter "Smooth surfaces").

:class:`ddg.surfaces.ParametricSurface` derives every field symbolically. For numbers at
many points it is enough (and much faster) to differentiate the position *once* symbolically
— :math:`x_u, x_v, x_{uu}, x_{uv}, x_{vv}` are small expressions — and to do the rest of
lecture 004 §2 in floating point:

.. math::

    g = Dx^\top Dx, \qquad n = \frac{x_u \times x_v}{\lVert x_u \times x_v \rVert}, \qquad
    h_{ij} = -\langle n, \partial_{ij} x\rangle, \qquad S = g^{-1} h,

:math:`K = \det S`, :math:`H = \tfrac12 \operatorname{tr} S` (the book's convention;
lecture 004 writes :math:`H = \operatorname{tr} S`), :math:`\kappa_1 \le \kappa_2` the
eigenvalues of :math:`S`.

.. autosummary::

    surface_fields
    integrate
    relative_shape_operator

Examples
--------
>>> import numpy as np
>>> from ddg import surfaces
>>> from ddg.surface_tools import integrate, surface_fields
>>> f = surface_fields(surfaces.sphere(2.0, simplify=False), 0.3, 1.0)
>>> bool(np.allclose(f["S"], np.eye(2) / 2))
True
>>> round(integrate(surfaces.torus(1.0, 0.4, simplify=False)) / (4 * np.pi**2 * 0.4), 12)
1.0
"""

from __future__ import annotations

import weakref

import numpy as np

__all__ = ["integrate", "relative_shape_operator", "surface_fields"]

_DERIVATIVES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _check_surface(surface, name="surface"):
    from .surfaces import ParametricSurface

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
    >>> f = surface_fields(surfaces.cylinder(0.5, simplify=False), [0.0, 1.0], [0.0, 0.3])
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
    >>> s = surfaces.sphere(1.0, simplify=False)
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
    >>> from ddg.surfaces import ParametricSurface, plane
    >>> u, v = sp.symbols("u v", real=True)
    >>> bent = ParametricSurface((sp.cos(u), sp.sin(u), v), u, v, simplify=False)
    >>> out = relative_shape_operator(plane(simplify=False), bent, 0.4, 0.2)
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
